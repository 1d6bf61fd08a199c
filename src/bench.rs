//! `talus bench`: time the phases of implicit steps on square grids of n × n cells (linear
//! triangles, 3 points per triangle, bottom fixed, gravity), for the Neo-Hookean and the seed's
//! Drucker-Prager sand, with the direct (and optionally the Krylov) solver.
//!
//! Reported per size: unknowns, points, Newton iterations per step, P2G and G2P per step,
//! assembly (residual + tangent) per Newton pass, linear solve per Newton iteration, and points
//! processed per second by the assembly. Medians over the timed steps (the first step, which
//! also builds the pattern and the symbolic factorisation, is reported separately).

use crate::grid::{Diagonal, ElementKind, StructuredGrid};
use crate::linalg::LinearSolverKind;
use crate::material::{DruckerPrager, Law, Material, NeoHookean};
use crate::model::{Model, SideCondition};
use crate::particles::Particles;
use crate::particles::generate::{BodyShape, seed_points};
use crate::step::{StepSettings, Stepper, TimeScheme};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    if v.is_empty() { f64::NAN } else { v[v.len() / 2] }
}

pub struct BenchRow {
    pub n: usize,
    pub law: &'static str,
    pub solver: &'static str,
    pub unknowns: usize,
    pub points: usize,
    pub iterations: f64,
    pub first_step_s: f64,
    pub p2g_s: f64,
    pub assemble_s: f64,
    pub solve_s: f64,
    pub g2p_s: f64,
    pub points_per_s: f64,
}

pub fn measure(n: usize, law: &'static str, solver: LinearSolverKind, steps: usize) -> BenchRow {
    let h = 1.0 / n as f64;
    let mesh =
        StructuredGrid { origin: [0.0, 0.0], cell: [h, h], nx: n, ny: n, kind: ElementKind::Tri3, diagonal: Diagonal::Right }.build();
    let material = match law {
        "neo_hookean" => Material { name: "elastic".into(), density: 2000.0, law: Law::NeoHookean(NeoHookean::from_youngs(5e6, 0.3)) },
        _ => Material {
            name: "sand".into(),
            density: 2200.0,
            law: Law::DruckerPrager(DruckerPrager::new(5e6, 0.29, 0.633f64.atan(), 0.0, 0.0)),
        },
    };
    let mut model = Model::new(mesh, vec![material], [0.0, -9.81]);
    model.constrain("bottom", SideCondition::Fixed).unwrap();
    let mut p = Particles::default();
    let seeds = seed_points(&BodyShape::Rectangle { min: [0.0, 0.0], max: [1.0, 1.0] }, h, 3, ElementKind::Tri3, Diagonal::Right).unwrap();
    p.add_body(&seeds, model.materials[0].density, [0.0, 0.0], 0, 0);
    let mut st = Stepper::new(StepSettings { scheme: TimeScheme::Newmark, linear_solver: solver, ..Default::default() });
    let dt = 2e-3;
    let first = st.step(&model, &mut p, dt).expect("benchmark step");
    let (mut its, mut p2g, mut asm, mut sol, mut g2p, mut pps) = (vec![], vec![], vec![], vec![], vec![], vec![]);
    let mut unknowns = first.unknowns;
    for _ in 0..steps {
        let r = st.step(&model, &mut p, dt).expect("benchmark step");
        let passes = (r.newton.iterations + 1) as f64;
        its.push(r.newton.iterations as f64);
        p2g.push(r.times.p2g + r.times.locate);
        asm.push(r.times.assemble / passes);
        sol.push(r.times.solve / (r.newton.iterations.max(1)) as f64);
        g2p.push(r.times.g2p);
        pps.push(p.len() as f64 * passes / r.times.assemble);
        unknowns = r.unknowns;
    }
    BenchRow {
        n,
        law,
        solver: if solver == LinearSolverKind::Direct { "direct" } else { "iterative" },
        unknowns,
        points: p.len(),
        iterations: median(its),
        first_step_s: first.times.total(),
        p2g_s: median(p2g),
        assemble_s: median(asm),
        solve_s: median(sol),
        g2p_s: median(g2p),
        points_per_s: median(pps),
    }
}

pub fn run(sizes: &[usize], steps: usize, iterative: bool) -> anyhow::Result<()> {
    println!("talus bench — {} threads, Newmark Δt = 2e-3 s, T3 grids with 3 points per triangle", rayon::current_num_threads());
    println!(
        "{:>5} {:>12} {:>9} {:>9} {:>8} {:>8} {:>9} {:>10} {:>10} {:>9} {:>11}",
        "cells", "law", "solver", "unknowns", "points", "it/step", "p2g ms", "asm ms/it", "solve ms/it", "g2p ms", "points/s"
    );
    let mut solvers = vec![LinearSolverKind::Direct];
    if iterative {
        solvers.push(LinearSolverKind::Iterative);
    }
    for &n in sizes {
        for law in ["neo_hookean", "drucker_prager"] {
            for &s in &solvers {
                let r = measure(n, law, s, steps);
                println!(
                    "{:>5} {:>12} {:>9} {:>9} {:>8} {:>8.1} {:>9.2} {:>10.2} {:>10.2} {:>9.2} {:>11.3e}",
                    format!("{n}²"),
                    r.law,
                    r.solver,
                    r.unknowns,
                    r.points,
                    r.iterations,
                    r.p2g_s * 1e3,
                    r.assemble_s * 1e3,
                    r.solve_s * 1e3,
                    r.g2p_s * 1e3,
                    r.points_per_s
                );
            }
        }
    }
    println!("(first step, with pattern and symbolic analysis, not included; medians of {steps} steps)");
    Ok(())
}
