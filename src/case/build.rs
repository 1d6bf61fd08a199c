//! From a validated case to the objects of a run: model, particles, step settings, run control.
//! Every check names the key and the offending value.

use super::schema::*;
use super::{Case, CaseError};
use crate::grid::{Diagonal, ElementKind, StructuredGrid};
use crate::linalg::LinearSolverKind;
use crate::material::drucker_prager::{DruckerPrager, LinearHardening};
use crate::material::{Law, Material, NeoHookean};
use crate::measure::column::ColumnGeometry;
use crate::model::{Model, SideCondition};
use crate::particles::Particles;
use crate::particles::generate::{BodyShape, seed_points};
use crate::particles::quadrature::{QUAD_COUNTS, TRIANGLE_COUNTS};
use crate::step::{Formulation, PppIntegration, StepSettings, TimeScheme};

/// Time control of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunControl {
    pub dt: f64,
    pub end_time: f64,
    pub max_step_cuts: usize,
    pub output_every: f64,
    pub vtu: bool,
    pub checkpoint: bool,
    pub threads: usize,
}

/// Reference scales of the dimensionless time T = t √(g h₀) / l₀.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scales {
    pub length: f64,
    pub height: f64,
    pub gravity: f64,
}

impl Scales {
    pub fn dimensionless_time(&self, t: f64) -> f64 {
        t * (self.gravity * self.height).sqrt() / self.length
    }
}

/// Everything a run needs.
#[derive(Clone, Debug)]
pub struct Built {
    pub model: Model,
    pub particles: Particles,
    pub settings: StepSettings,
    pub control: RunControl,
    pub scales: Option<Scales>,
    pub column: Option<ColumnGeometry>,
    pub body_names: Vec<String>,
}

struct Checker<'a> {
    file: &'a str,
}

impl Checker<'_> {
    fn err(&self, key: impl Into<String>, value: impl std::fmt::Debug, message: impl Into<String>) -> CaseError {
        CaseError::Invalid { file: self.file.to_string(), key: key.into(), value: format!("{value:?}"), message: message.into() }
    }

    fn require(&self, ok: bool, key: &str, value: impl std::fmt::Debug, message: &str) -> Result<(), CaseError> {
        if ok { Ok(()) } else { Err(self.err(key, value, message)) }
    }

    fn positive(&self, key: &str, v: f64) -> Result<(), CaseError> {
        self.require(v.is_finite() && v > 0.0, key, v, "must be a positive number")
    }

    fn finite(&self, key: &str, v: &[f64]) -> Result<(), CaseError> {
        self.require(v.iter().all(|x| x.is_finite()), key, v, "must be finite")
    }
}

/// Build a run from a case.
pub fn build(case: &Case) -> Result<Built, CaseError> {
    let file = case.file();
    let c = Checker { file: &file };
    let s = &case.spec;

    // Grid.
    let g = &s.grid;
    c.finite("grid.min", &g.min)?;
    c.finite("grid.max", &g.max)?;
    c.positive("grid.cell_size", g.cell_size)?;
    for (k, name) in ["x", "y"].iter().enumerate() {
        c.require(g.max[k] > g.min[k], "grid.max", g.max, &format!("must exceed grid.min in {name}"))?;
    }
    let mut cells = [0usize; 2];
    for k in 0..2 {
        let n = (g.max[k] - g.min[k]) / g.cell_size;
        c.require(
            (n - n.round()).abs() < 1e-6 * n.max(1.0) && n.round() >= 1.0,
            "grid.cell_size",
            g.cell_size,
            &format!("does not divide the grid {} {} m ({n:.4} cells)", ["width", "height"][k], g.max[k] - g.min[k]),
        )?;
        cells[k] = n.round() as usize;
    }
    c.require(cells[0] * cells[1] <= 50_000_000, "grid.cell_size", g.cell_size, "gives more than 5e7 cells")?;
    let kind = match g.element {
        ElementName::Triangle => ElementKind::Tri3,
        ElementName::Quad => ElementKind::Quad4,
    };
    let diagonal = match g.diagonal {
        DiagonalName::Right => Diagonal::Right,
        DiagonalName::Left => Diagonal::Left,
        DiagonalName::Alternate => Diagonal::Alternate,
    };
    let mesh = StructuredGrid { origin: g.min, cell: [g.cell_size; 2], nx: cells[0], ny: cells[1], kind, diagonal }.build();

    // Materials.
    c.require(!s.materials.is_empty(), "materials", "{}", "define at least one material")?;
    let mut materials = Vec::new();
    let mut names = Vec::new();
    for (name, m) in &s.materials {
        let key = |k: &str| format!("materials.{name}.{k}");
        let (density, youngs, poisson) = match m {
            MaterialSpec::NeoHookean { density, youngs_modulus, poisson_ratio } => (*density, *youngs_modulus, *poisson_ratio),
            MaterialSpec::DruckerPrager { density, youngs_modulus, poisson_ratio, .. } => (*density, *youngs_modulus, *poisson_ratio),
        };
        c.positive(&key("density"), density)?;
        c.positive(&key("youngs_modulus"), youngs)?;
        c.require(poisson.is_finite() && poisson > -1.0 && poisson < 0.5, &key("poisson_ratio"), poisson, "must lie in (-1, 0.5)")?;
        let law = match m {
            MaterialSpec::NeoHookean { .. } => Law::NeoHookean(NeoHookean::from_youngs(youngs, poisson)),
            MaterialSpec::DruckerPrager { friction_angle, friction_coefficient, dilatancy_angle, cohesion, hardening_modulus, .. } => {
                let phi = match (friction_angle, friction_coefficient) {
                    (Some(a), None) => {
                        c.require(a.is_finite() && *a >= 0.0 && *a < 90.0, &key("friction_angle"), a, "must lie in [0, 90) degrees")?;
                        a.to_radians()
                    }
                    (None, Some(mu)) => {
                        c.require(mu.is_finite() && *mu >= 0.0, &key("friction_coefficient"), mu, "must be ≥ 0 (it is tan φ)")?;
                        mu.atan()
                    }
                    (Some(a), Some(_)) => {
                        return Err(c.err(key("friction_angle"), a, "give either friction_angle or friction_coefficient, not both"));
                    }
                    (None, None) => {
                        return Err(c.err(
                            key("friction_angle"),
                            "missing",
                            "a drucker_prager material needs friction_angle (degrees) or friction_coefficient (tan φ)",
                        ));
                    }
                };
                c.require(
                    dilatancy_angle.is_finite() && *dilatancy_angle >= 0.0 && dilatancy_angle.to_radians() <= phi + 1e-12,
                    &key("dilatancy_angle"),
                    dilatancy_angle,
                    "must lie in [0, friction angle] degrees",
                )?;
                c.require(cohesion.is_finite() && *cohesion >= 0.0, &key("cohesion"), cohesion, "must be ≥ 0")?;
                c.require(hardening_modulus.is_finite(), &key("hardening_modulus"), hardening_modulus, "must be finite")?;
                c.require(
                    phi > 0.0 || *cohesion > 0.0,
                    &key("cohesion"),
                    cohesion,
                    "a material with no friction needs a positive cohesion",
                )?;
                let mut dp = DruckerPrager::new(youngs, poisson, phi, dilatancy_angle.to_radians(), *cohesion);
                dp.hardening = LinearHardening { kappa0: *cohesion, modulus: *hardening_modulus };
                Law::DruckerPrager(dp)
            }
        };
        materials.push(Material { name: name.clone(), density, law });
        names.push(name.clone());
    }

    // Model and boundary conditions.
    let gravity = s.loads.gravity;
    c.finite("loads.gravity", &gravity)?;
    let mut model = Model::new(mesh, materials, gravity);
    for (side, cond) in [("left", s.boundary.left), ("right", s.boundary.right), ("bottom", s.boundary.bottom), ("top", s.boundary.top)] {
        let cond = match cond {
            SideName::Free => SideCondition::Free,
            SideName::Fixed => SideCondition::Fixed,
            SideName::Slip => SideCondition::Slip,
        };
        model.constrain(side, cond).map_err(|m| c.err(format!("boundary.{side}"), cond, m))?;
    }

    // Bodies.
    c.require(!s.bodies.is_empty(), "bodies", "[]", "define at least one body")?;
    let mut particles = Particles::default();
    let mut body_names = Vec::new();
    for (i, b) in s.bodies.iter().enumerate() {
        let key = |k: &str| format!("bodies[{i}].{k}");
        let (name, material, shape, ppc, velocity) = match b {
            BodySpec::Rectangle { name, material, min, max, points_per_cell, velocity } => {
                c.finite(&key("min"), min)?;
                c.finite(&key("max"), max)?;
                c.require(max[0] > min[0] && max[1] > min[1], &key("max"), max, "must exceed min in x and y")?;
                (name, material, BodyShape::Rectangle { min: *min, max: *max }, points_per_cell, velocity)
            }
            BodySpec::Polygon { name, material, vertices, points_per_cell, velocity } => {
                c.require(vertices.iter().all(|v| v.iter().all(|x| x.is_finite())), &key("vertices"), vertices, "must be finite")?;
                (name, material, BodyShape::Polygon { vertices: vertices.clone() }, points_per_cell, velocity)
            }
        };
        c.finite(&key("velocity"), velocity)?;
        let mi = names
            .iter()
            .position(|n| n == material)
            .ok_or_else(|| c.err(key("material"), material, format!("no such material (defined: {})", names.join(", "))))?;
        let (lo, hi) = shape.bounds();
        let tol = 1e-9 * g.cell_size;
        let inside_lo = lo[0] >= g.min[0] - tol && lo[1] >= g.min[1] - tol;
        let inside_hi = hi[0] <= g.max[0] + tol && hi[1] <= g.max[1] + tol;
        let outside = format!("leaves the grid [{:?}, {:?}]", g.min, g.max);
        match b {
            BodySpec::Rectangle { min, max, .. } => {
                c.require(inside_lo, &key("min"), min, &outside)?;
                c.require(inside_hi, &key("max"), max, &outside)?;
            }
            BodySpec::Polygon { vertices, .. } => {
                c.require(inside_lo && inside_hi, &key("vertices"), vertices, &format!("a vertex {outside}"))?
            }
        }
        let (allowed, default): (&[usize], usize) = match kind {
            ElementKind::Tri3 => (&TRIANGLE_COUNTS, 6),
            ElementKind::Quad4 => (&QUAD_COUNTS, 4),
        };
        let ppc = ppc.unwrap_or(default);
        let polygon = matches!(shape, BodyShape::Polygon { .. });
        let allowed = if polygon { &TRIANGLE_COUNTS[..] } else { allowed };
        c.require(allowed.contains(&ppc), &key("points_per_cell"), ppc, &format!("must be one of {allowed:?} for this body and element"))?;
        let seeds = seed_points(&shape, g.cell_size, ppc, kind, diagonal).map_err(|m| c.err(key("shape"), &shape, m))?;
        c.require(particles.len() + seeds.len() <= u32::MAX as usize / 2, &key("points_per_cell"), ppc, "too many material points")?;
        let density = model.materials[mi].density;
        particles.add_body(&seeds, density, *velocity, mi as u16, i as u16);
        body_names.push(if name.is_empty() { format!("body{i}") } else { name.clone() });
    }

    // Solver.
    let sv = &s.solver;
    c.positive("solver.dt", sv.dt)?;
    c.positive("solver.end_time", sv.end_time)?;
    c.require(sv.dt <= sv.end_time, "solver.dt", sv.dt, "exceeds solver.end_time")?;
    c.require(sv.end_time / sv.dt <= 1e9, "solver.dt", sv.dt, "gives more than 1e9 steps")?;
    c.require(sv.max_iterations >= 1, "solver.max_iterations", sv.max_iterations, "must be ≥ 1")?;
    c.positive("solver.rel_tol", sv.rel_tol)?;
    c.require(sv.rel_tol < 1.0, "solver.rel_tol", sv.rel_tol, "must be < 1")?;
    c.positive("solver.abs_tol", sv.abs_tol)?;
    c.require(sv.stabilization.is_finite() && sv.stabilization >= 0.0, "solver.stabilization", sv.stabilization, "must be ≥ 0")?;
    c.require((0.0..=1.0).contains(&sv.pic_fraction), "solver.pic_fraction", sv.pic_fraction, "must lie in [0, 1]")?;
    let scheme = match sv.time_scheme {
        SchemeName::Newmark => TimeScheme::Newmark,
        SchemeName::QuasiStatic => TimeScheme::QuasiStatic,
        SchemeName::Bossak => {
            c.require(
                (-1.0 / 3.0 - 1e-12..=0.0).contains(&sv.bossak_alpha),
                "solver.bossak_alpha",
                sv.bossak_alpha,
                "must lie in [-1/3, 0] (unconditional stability, second order)",
            )?;
            TimeScheme::Bossak { alpha_m: sv.bossak_alpha }
        }
    };
    let settings = StepSettings {
        formulation: match sv.formulation {
            FormulationName::Irreducible => Formulation::Irreducible,
            FormulationName::Mixed => Formulation::Mixed,
        },
        scheme,
        max_iterations: sv.max_iterations,
        rel_tol: sv.rel_tol,
        abs_tol: sv.abs_tol,
        stabilization: sv.stabilization,
        ppp: match sv.ppp {
            PppName::Element => PppIntegration::Element,
            PppName::Points => PppIntegration::Points,
        },
        linear_solver: match sv.linear_solver {
            LinearSolverName::Direct => LinearSolverKind::Direct,
            LinearSolverName::Iterative => LinearSolverKind::Iterative,
            LinearSolverName::Auto => LinearSolverKind::Auto,
        },
        reuse_tangent: sv.newton == NewtonName::Adaptive,
        pic_fraction: sv.pic_fraction,
        verbose: false,
    };

    // Output and scales.
    let every = s.output.every.unwrap_or(sv.end_time / 20.0);
    c.positive("output.every", every)?;
    let control = RunControl {
        dt: sv.dt,
        end_time: sv.end_time,
        max_step_cuts: sv.max_step_cuts,
        output_every: every,
        vtu: s.output.vtu,
        checkpoint: s.output.checkpoint,
        threads: sv.threads,
    };
    let scales = match &s.scales {
        Some(sc) => {
            c.positive("scales.length", sc.length)?;
            c.positive("scales.height", sc.height)?;
            let gn = (gravity[0].powi(2) + gravity[1].powi(2)).sqrt();
            c.require(gn > 0.0, "loads.gravity", gravity, "dimensionless time needs gravity")?;
            Some(Scales { length: sc.length, height: sc.height, gravity: gn })
        }
        None => None,
    };
    let column = match &s.column {
        None => None,
        Some(col) => {
            let sc = scales.ok_or_else(|| c.err("column", "[column]", "needs [scales] (length = l0, height = h0)"))?;
            for (k, v) in [("column.left_edge", col.left_edge), ("column.right_edge", col.right_edge)] {
                if let Some(v) = v {
                    c.require(v.is_finite() && v >= g.min[0] && v <= g.max[0], k, v, "must lie inside the grid")?;
                }
            }
            c.require(col.left_edge.is_some() || col.right_edge.is_some(), "column.right_edge", "missing", "give at least one free edge")?;
            c.require(col.rest_fraction.is_finite() && col.rest_fraction >= 0.0, "column.rest_fraction", col.rest_fraction, "must be ≥ 0")?;
            let corners = col.corners.clone().unwrap_or_else(|| [col.left_edge, col.right_edge].into_iter().flatten().collect());
            Some(ColumnGeometry {
                left_edge: col.left_edge,
                right_edge: col.right_edge,
                corners,
                base: col.base,
                height: sc.height,
                length: sc.length,
                bin: 0.5 * g.cell_size,
                rest_fraction: col.rest_fraction,
                corner_points: Vec::new(),
                cell: g.cell_size,
            })
        }
    };
    let mut column = column;
    if let Some(col) = column.as_mut() {
        col.track_corners(&particles);
    }
    Ok(Built { model, particles, settings, control, scales, column, body_names })
}
