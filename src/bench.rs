//! `talus bench`: time the phases of implicit steps on square grids of n × n cells (linear
//! triangles, 3 points per triangle) or, with `--dim 3`, cubic grids of n × n × n hexahedra
//! (8 points per cell), bottom fixed, gravity, for the Neo-Hookean and the seed's
//! Drucker-Prager sand, with the direct (and optionally the Krylov) solver.
//!
//! Reported per size: unknowns, points, Newton iterations per step, P2G and G2P per step,
//! assembly (residual + tangent) per Newton pass, linear solve per Newton iteration, the whole
//! step, points processed per second by the assembly, and the memory per point: the peak of the
//! heap in use during the measurement (model, points, step buffers, matrix and factorisation)
//! over the points, counted by [`CountingAllocator`] (the `talus` binary's allocator), less the
//! fixed workspace the dense kernels keep after a first solve (printed once). Medians over the
//! timed steps (the first step, which also builds the pattern and the symbolic factorisation, is
//! reported separately).

use crate::grid::element::quadrature::Placement;
use crate::grid::{Diagonal, ElementKind, StructuredGrid};
use crate::linalg::LinearSolverKind;
use crate::material::{DruckerPrager, Law, Material, MohrCoulomb, NeoHookean};
use crate::model::{Model, SideCondition};
use crate::particles::Particles;
use crate::particles::generate::{BodyShape, seed_points};
use crate::step::{StepSettings, Stepper, TimeScheme};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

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
    /// Whole step (all phases).
    pub step_s: f64,
    pub points_per_s: f64,
    /// Peak heap in use during the measurement, per point (bytes; None without the counting
    /// allocator).
    pub bytes_per_point: Option<f64>,
}

/// The system allocator, counting the bytes in use and their peak (one relaxed atomic add per
/// allocation: nothing is allocated per point or per iteration in the hot loops).
pub struct CountingAllocator;

static IN_USE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);
/// Whether the running binary counts (tests and library users use their own allocator).
static COUNTING: AtomicBool = AtomicBool::new(false);

unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        COUNTING.store(true, Ordering::Relaxed);
        let now = IN_USE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
        PEAK.fetch_max(now, Ordering::Relaxed);
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        IN_USE.fetch_sub(layout.size(), Ordering::Relaxed);
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if new_size >= layout.size() {
            let now = IN_USE.fetch_add(new_size - layout.size(), Ordering::Relaxed) + new_size - layout.size();
            PEAK.fetch_max(now, Ordering::Relaxed);
        } else {
            IN_USE.fetch_sub(layout.size() - new_size, Ordering::Relaxed);
        }
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// Highest heap bytes in use since the last [`reset_peak`].
pub fn peak() -> usize {
    PEAK.load(Ordering::Relaxed)
}

/// Heap bytes in use now; the peak is reset to it (None unless the binary counts).
pub fn reset_peak() -> Option<usize> {
    let now = IN_USE.load(Ordering::Relaxed);
    PEAK.store(now, Ordering::Relaxed);
    COUNTING.load(Ordering::Relaxed).then_some(now)
}

pub fn measure<const D: usize>(n: usize, law: &'static str, solver: LinearSolverKind, steps: usize, dt: f64) -> anyhow::Result<BenchRow> {
    Ok(measure_with_points::<D>(n, law, solver, steps, dt)?.0)
}

/// [`measure`], also returning the points at the end of the timed steps.
fn measure_with_points<const D: usize>(
    n: usize,
    law: &'static str,
    solver: LinearSolverKind,
    steps: usize,
    dt: f64,
) -> anyhow::Result<(BenchRow, Particles<D>)> {
    let heap0 = reset_peak();
    let h = 1.0 / n as f64;
    let (kind, ppc) = if D == 2 { (ElementKind::Tri3, 3) } else { (ElementKind::Hex8, 8) };
    let mesh = StructuredGrid { origin: [0.0; D], cell: [h; D], cells: [n; D], kind, diagonal: Diagonal::Right }.build();
    let material = match law {
        "neo_hookean" => Material { name: "elastic".into(), density: 2000.0, law: Law::NeoHookean(NeoHookean::from_youngs(5e6, 0.3)) },
        "mohr_coulomb" => {
            Material { name: "sand".into(), density: 2200.0, law: Law::MohrCoulomb(MohrCoulomb::new(5e6, 0.29, 0.633f64.atan(), 0.0, 0.0)) }
        }
        _ => Material {
            name: "sand".into(),
            density: 2200.0,
            law: Law::DruckerPrager(DruckerPrager::new(5e6, 0.29, 0.633f64.atan(), 0.0, 0.0)),
        },
    };
    let gravity = std::array::from_fn(|k| if k == D - 1 { -9.81 } else { 0.0 });
    let mut model = Model::new(mesh, vec![material], gravity);
    model.constrain("bottom", SideCondition::Fixed).unwrap();
    let mut p = Particles::default();
    let seeds = seed_points(&BodyShape::Box { min: [0.0; D], max: [1.0; D] }, h, ppc, kind, Diagonal::Right, Placement::Gauss).unwrap();
    p.add_body(&seeds, model.materials[0].density, [0.0; D], 0, 0);
    let mut st = Stepper::new(StepSettings { scheme: TimeScheme::Newmark, linear_solver: solver, ..Default::default() });
    let failed = |e| anyhow::anyhow!("benchmark {n}^{D} {law}, dt = {dt:e} s: {e}");
    let first = st.step(&model, &mut p, 0.0, dt).map_err(failed)?;
    let (mut its, mut p2g, mut asm, mut sol, mut g2p, mut pps) = (vec![], vec![], vec![], vec![], vec![], vec![]);
    let mut total = vec![];
    let mut unknowns = first.unknowns;
    for k in 0..steps {
        let r = st.step(&model, &mut p, (k + 1) as f64 * dt, dt).map_err(failed)?;
        let passes = (r.newton.iterations + 1) as f64;
        its.push(r.newton.iterations as f64);
        p2g.push(r.times.p2g + r.times.locate);
        asm.push(r.times.assemble / passes);
        sol.push(r.times.solve / (r.newton.iterations.max(1)) as f64);
        g2p.push(r.times.g2p);
        total.push(r.times.total());
        pps.push(p.len() as f64 * passes / r.times.assemble);
        unknowns = r.unknowns;
    }
    let row = BenchRow {
        n,
        law,
        solver: match solver {
            LinearSolverKind::Direct => "direct",
            LinearSolverKind::Iterative => "iterative",
            LinearSolverKind::Auto => "auto",
        },
        unknowns,
        points: p.len(),
        iterations: median(its),
        first_step_s: first.times.total(),
        p2g_s: median(p2g),
        assemble_s: median(asm),
        solve_s: median(sol),
        g2p_s: median(g2p),
        step_s: median(total),
        points_per_s: median(pps),
        bytes_per_point: heap0.map(|h| (PEAK.load(Ordering::Relaxed) - h) as f64 / p.len() as f64),
    };
    Ok((row, p))
}

/// Milliseconds and bytes per point of one particle snapshot (all fields, Float32) with each
/// compressor: the median of five writes of the points `p` into a temporary folder.
pub fn snapshot_timings<const D: usize>(p: &Particles<D>) -> anyhow::Result<Vec<(&'static str, f64, f64)>> {
    use crate::output::vtk_encoding::Compression;
    use crate::output::vtu::{SnapshotFormat, write_particles};
    let dir = std::env::temp_dir().join(format!("talus-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    let mut rows = Vec::new();
    for (name, compression) in [("zlib", Compression::Zlib), ("lzma", Compression::Lzma)] {
        let path = dir.join(format!("{name}.vtu"));
        let format = SnapshotFormat { compression, ..Default::default() };
        let mut times = Vec::new();
        for _ in 0..5 {
            let clock = std::time::Instant::now();
            write_particles(&path, p, 0.0, &format)?;
            times.push(clock.elapsed().as_secs_f64());
        }
        let bytes = std::fs::metadata(&path)?.len() as f64;
        rows.push((name, median(times) * 1e3, bytes / p.len() as f64));
    }
    std::fs::remove_dir_all(&dir)?;
    Ok(rows)
}

/// Nanoseconds per call of a law's stress update (with and without tangent) at fixed trial
/// states, median of repeated timed loops.
pub fn law_timings() -> Vec<(&'static str, &'static str, f64, f64)> {
    use crate::material::{ConstitutiveLaw, History};
    use crate::math::tensor::{Mat3, embed, push};
    use std::hint::black_box;
    use std::time::Instant;
    let nh = Law::NeoHookean(NeoHookean::from_youngs(200e3, 0.29));
    let dp = Law::DruckerPrager(DruckerPrager::new(200e3, 0.29, 0.633f64.atan(), 0.0, 0.0));
    let mc = Law::MohrCoulomb(MohrCoulomb::new(200e3, 0.29, 0.633f64.atan(), 0.0, 0.0));
    let b = |f: [[f64; 2]; 2]| push(&embed(&f), &Mat3::identity());
    let cases: Vec<(&str, &str, &Law, Mat3, Option<f64>)> = vec![
        ("neo_hookean", "elastic", &nh, b([[0.99, 0.05], [0.0, 0.97]]), None),
        ("drucker_prager", "elastic", &dp, b([[0.99, 0.001], [0.0, 0.98]]), None),
        ("drucker_prager", "plastic", &dp, b([[0.99, 0.15], [0.02, 0.97]]), None),
        ("drucker_prager", "apex", &dp, b([[1.02, 0.05], [0.0, 1.01]]), None),
        ("drucker_prager", "mixed plastic", &dp, b([[0.99, 0.15], [0.02, 0.97]]), Some(-2e3)),
        ("mohr_coulomb", "elastic", &mc, b([[0.99, 0.001], [0.0, 0.98]]), None),
        ("mohr_coulomb", "plastic", &mc, b([[0.99, 0.15], [0.02, 0.97]]), None),
        ("mohr_coulomb", "apex", &mc, b([[1.02, 0.05], [0.0, 1.01]]), None),
        ("mohr_coulomb", "mixed plastic", &mc, b([[0.99, 0.15], [0.02, 0.97]]), Some(-2e3)),
    ];
    let hist = History::virgin();
    let n = 200_000;
    let time = |f: &dyn Fn() -> f64| {
        let mut samples = Vec::new();
        for _ in 0..5 {
            let t = Instant::now();
            let mut acc = 0.0;
            for _ in 0..n {
                acc += f();
            }
            black_box(acc);
            samples.push(t.elapsed().as_secs_f64() * 1e9 / n as f64);
        }
        median(samples)
    };
    cases
        .into_iter()
        .map(|(law, state, l, be, p)| {
            let plain = time(&|| l.update(black_box(&be), &hist, p, 1.0).tau[(0, 1)]);
            let with = time(&|| {
                let mut t = crate::material::PointTangent::<2>::zeros();
                l.update_with_tangent::<2>(black_box(&be), &hist, p, 1.0, &mut t);
                t.dtau.d[0][1][(0, 1)]
            });
            (law, state, plain, with)
        })
        .collect()
}

pub fn run(dim: usize, sizes: &[usize], steps: usize, iterative: bool, dts: &[f64], solvers: &[LinearSolverKind]) -> anyhow::Result<()> {
    anyhow::ensure!(dim == 2 || dim == 3, "--dim {dim}: the dimension is 2 or 3");
    anyhow::ensure!(steps >= 1, "--steps {steps}: time at least one step");
    anyhow::ensure!(!sizes.is_empty() && !dts.is_empty() && !solvers.is_empty(), "--sizes, --dt and --solvers each need a value");
    for &n in sizes {
        anyhow::ensure!(n >= 1, "--sizes {n}: a grid has at least one cell per side");
        // The grids: T3 (two per square, 3 points each) or H8 (8 points each), fully active.
        let cells = (n as f64).powi(dim as i32);
        let (elements, points) = if dim == 2 { (2.0 * cells, 6.0 * cells) } else { (cells, 8.0 * cells) };
        let need = crate::case::footprint::bytes(dim, (n as f64 + 1.0).powi(dim as i32), elements, points, true);
        if let Some(free) = crate::case::footprint::available() {
            anyhow::ensure!(
                need <= free,
                "--sizes {n}: the {n}^{dim} grid needs about {} and this machine has {} free",
                crate::case::footprint::human(need),
                crate::case::footprint::human(free)
            );
        }
    }
    println!("stress update, ns per call (one thread, median of 5 × 2e5 calls):");
    println!("{:>16} {:>14} {:>10} {:>14}", "law", "state", "update", "with tangent");
    for (law, state, a, b) in law_timings() {
        println!("{law:>16} {state:>14} {a:>10.1} {b:>14.1}");
    }
    println!();
    // The first Krylov solve of a thread makes the dense kernels of faer (private-gemm-x86) keep
    // a workspace of twice the L3 cache for the life of the thread: a fixed cost, not one per
    // point. A small warm-up run pays it before the measurements, which then count per point
    // what a size adds.
    let before = reset_peak();
    if dim == 2 {
        measure::<2>(4, "neo_hookean", LinearSolverKind::Iterative, 1, 1e-5)?
    } else {
        measure::<3>(2, "neo_hookean", LinearSolverKind::Iterative, 1, 1e-5)?
    };
    if let (Some(a), Some(b)) = (before, reset_peak()) {
        println!(
            "fixed workspace kept by the linear-algebra kernels after a first solve: {:.1} MB (not counted per point)",
            (b as f64 - a as f64) / 1e6
        );
    }
    let grid = if dim == 2 { "T3 grids with 3 points per triangle, 1 m square" } else { "H8 grids with 8 points per cell, 1 m cube" };
    println!("talus bench — {} threads, Newmark, {grid}, E = 5 MPa", rayon::current_num_threads());
    println!(
        "{:>7} {:>5} {:>14} {:>9} {:>9} {:>8} {:>8} {:>9} {:>11} {:>11} {:>9} {:>7} {:>11} {:>9}",
        "dt s",
        "cells",
        "law",
        "solver",
        "unknowns",
        "points",
        "it/step",
        "p2g ms",
        "asm ms/pass",
        "solve ms/it",
        "g2p ms",
        "step s",
        "points/s",
        "B/point"
    );
    let cells = |n: usize| format!("{n}{}", if dim == 2 { "²" } else { "³" });
    let mut solvers = solvers.to_vec();
    if iterative && !solvers.contains(&LinearSolverKind::Iterative) {
        solvers.push(LinearSolverKind::Iterative);
    }
    for &dt in dts {
        for &n in sizes {
            for law in ["neo_hookean", "drucker_prager", "mohr_coulomb"] {
                for &s in &solvers {
                    let measured = if dim == 2 { measure::<2>(n, law, s, steps, dt) } else { measure::<3>(n, law, s, steps, dt) };
                    // A row that fails (a Newton solve that does not converge at this Δt) is a
                    // result too: say so and go on with the others.
                    let r = match measured {
                        Ok(r) => r,
                        Err(e) => {
                            println!("{dt:>7.0e} {:>5} {law:>14} {:>9}  failed: {e:#}", cells(n), format!("{s:?}").to_lowercase());
                            continue;
                        }
                    };
                    println!(
                        "{:>7.0e} {:>5} {:>14} {:>9} {:>9} {:>8} {:>8.1} {:>9.2} {:>11.2} {:>11.2} {:>9.2} {:>7.3} {:>11.3e} {:>9.0}",
                        dt,
                        cells(n),
                        r.law,
                        r.solver,
                        r.unknowns,
                        r.points,
                        r.iterations,
                        r.p2g_s * 1e3,
                        r.assemble_s * 1e3,
                        r.solve_s * 1e3,
                        r.g2p_s * 1e3,
                        r.step_s,
                        r.points_per_s,
                        r.bytes_per_point.unwrap_or(f64::NAN)
                    );
                }
            }
        }
    }
    println!("(first step, with pattern and symbolic analysis, not included; medians of {steps} steps)");
    // A snapshot of the first size's sand after its steps at the first Δt: fields that vary as
    // a run's do (a state at rest, all fields uniform, would compress to nothing).
    let n = sizes[0];
    let timings = if dim == 2 {
        measure_with_points::<2>(n, "drucker_prager", LinearSolverKind::Direct, steps, dts[0]).map(|(_, p)| snapshot_timings(&p))
    } else {
        measure_with_points::<3>(n, "drucker_prager", LinearSolverKind::Direct, steps, dts[0]).map(|(_, p)| snapshot_timings(&p))
    };
    println!();
    let timings = match timings {
        Ok(t) => t?,
        Err(e) => {
            println!("particle snapshot: not measured ({e:#})");
            return Ok(());
        }
    };
    println!("particle snapshot (all fields, Float32; the {} sand above; median of 5 writes):", cells(n));
    println!("{:>12} {:>10} {:>12}", "compression", "ms", "bytes/point");
    for (name, ms, bytes) in timings {
        println!("{name:>12} {ms:>10.1} {bytes:>12.1}");
    }
    Ok(())
}
