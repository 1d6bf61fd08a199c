//! Helpers shared by the integration tests: small models built in code, in 2D or 3D.
#![allow(dead_code)]

use talus::grid::element::quadrature::Placement;
use talus::grid::{Diagonal, ElementKind, Mesh, StructuredGrid};
use talus::material::{Law, Material, NeoHookean};
use talus::model::{Model, SideCondition};
use talus::particles::Particles;
use talus::particles::generate::{BodyShape, seed_points};
use talus::simulation::Simulation;

pub fn grid<const D: usize>(min: [f64; D], max: [f64; D], h: f64, kind: ElementKind, diagonal: Diagonal) -> Mesh<D> {
    let cells: [usize; D] = std::array::from_fn(|k| ((max[k] - min[k]) / h).round() as usize);
    let cell = std::array::from_fn(|k| (max[k] - min[k]) / cells[k] as f64);
    StructuredGrid { origin: min, cell, cells, kind, diagonal }.build()
}

pub fn neo_hookean(density: f64, youngs: f64, poisson: f64) -> Material {
    Material { name: "solid".into(), density, law: Law::NeoHookean(NeoHookean::from_youngs(youngs, poisson)) }
}

/// Points of material 0 in the box [min, max], seeded on body cells of size h.
pub fn fill_box<const D: usize>(
    model: &Model<D>,
    p: &mut Particles<D>,
    min: [f64; D],
    max: [f64; D],
    h: f64,
    ppc: usize,
    velocity: [f64; D],
) {
    let (kind, diagonal) = (model.mesh.kind, model.mesh.structured.map(|g| g.diagonal).unwrap_or(Diagonal::Right));
    // GIMP's point domains tile the box when the points sit at the sub-cell centres.
    let placement = if model.mesh.gimp_domain().is_some() { Placement::Uniform } else { Placement::Gauss };
    let seeds = seed_points(&BodyShape::Box { min, max }, h, ppc, kind, diagonal, placement).unwrap();
    p.add_body(&seeds, model.materials[0].density, velocity, 0, 0);
}

/// The 2D name of [`fill_box`].
pub fn fill_rectangle(model: &Model<2>, p: &mut Particles<2>, min: [f64; 2], max: [f64; 2], h: f64, ppc: usize, velocity: [f64; 2]) {
    fill_box(model, p, min, max, h, ppc, velocity)
}

pub fn constrain<const D: usize>(model: &mut Model<D>, sides: &[(&str, SideCondition)]) {
    for (s, c) in sides {
        model.constrain(s, *c).unwrap();
    }
}

/// Convergence order from successive errors at halved mesh sizes.
pub fn orders(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

/// A small sand column on 0.02 m triangles, run to rest at Δt = 4e-3 s with at most four Newton
/// iterations per step: both formulations cut the step tens of times on the way (about 2 s).
pub const SMALL_COLUMN: &str = r#"
title = "small column"
[grid]
min = [-0.3, 0.0]
max = [0.3, 0.12]
cell_size = 0.02
element = "triangle"
diagonal = "alternate"
[boundary]
bottom = "fixed"
left = "slip"
right = "slip"
[materials.sand]
model = "drucker_prager"
density = 2200.0
youngs_modulus = 200e3
poisson_ratio = 0.29
friction_coefficient = 0.633
[[bodies]]
shape = "rectangle"
material = "sand"
min = [-0.06, 0.0]
max = [0.06, 0.1]
points_per_cell = 3
[solver]
dt = 4e-3
max_iterations = 4
end_time = 1.0
[output]
every = 0.01
[scales]
length = 0.06
height = 0.1
[column]
left_edge = -0.06
right_edge = 0.06
rest_fraction = 1e-3
"#;

/// A simulation of a case given as TOML text (in D dimensions), as `talus run` would build it.
pub fn simulation<const D: usize>(text: &str) -> Simulation<D> {
    let case = talus::case::Case::from_str(text, std::path::Path::new("case.toml"), &[]).unwrap();
    let b = talus::case::build::<D>(&case).unwrap();
    Simulation::new(b.model, b.particles, b.settings, b.control.step_control())
}

/// The two-layer ground of `tests/geostatic.rs` and `tests/gmsh_bodies.rs`: a 1 m wide grid,
/// smooth sides and a fixed base, elastic clay (2000 kg/m³) for 0–0.6 m under cohesionless
/// Drucker-Prager sand (1600 kg/m³, φ = 30°) for 0.6–1.0 m. The case's `[grid]` table ends
/// before this text (it needs the element); bodies and solver follow it.
pub const LAYERED_GROUND: &str = r#"
[boundary]
left = "slip"
right = "slip"
bottom = "fixed"

[materials.clay]
model = "neo_hookean"
density = 2000.0
youngs_modulus = 2e6
poisson_ratio = 0.3

[materials.sand]
model = "drucker_prager"
density = 1600.0
youngs_modulus = 1e6
poisson_ratio = 0.3
friction_angle = 30.0
"#;

/// The overburden of [`LAYERED_GROUND`] at height y (Pa): 1600 g (1 − y) in the sand, plus the
/// sand's weight 1600 g 0.4 on the clay and 2000 g (0.6 − y) within it.
pub fn layered_overburden(y: f64) -> f64 {
    let g = 9.81;
    if y > 0.6 { 1600.0 * g * (1.0 - y) } else { 1600.0 * g * 0.4 + 2000.0 * g * (0.6 - y) }
}

/// The Neo-Hookean column under self-weight with rollers on its base and sides (tests/
/// column_self_weight.rs, tests/unstructured_grid.rs): uniaxial strain, exact in the reference
/// height Y, σ_yy(λ(Y)) = −ρ₀ g (H₀ − Y) with σ_yy = [K ln λ + ⅔ G λ^(−2/3) (λ² − 1)] / λ, and
/// u(Y) = ∫₀^Y (λ − 1) dY'.
pub mod self_weight {
    pub const RHO: f64 = 2000.0;
    pub const G: f64 = 9.81;
    pub const H0: f64 = 1.0;
    pub const W: f64 = 0.25;

    pub fn sigma_yy(k: f64, g: f64, lam: f64) -> f64 {
        (k * lam.ln() + 2.0 / 3.0 * g * lam.powf(-2.0 / 3.0) * (lam * lam - 1.0)) / lam
    }

    /// Stretch at reference height Y (Newton on σ_yy(λ) = −ρ g (H₀ − Y)).
    pub fn stretch(k: f64, g: f64, y: f64) -> f64 {
        let target = -RHO * G * (H0 - y);
        let mut lam = 1.0;
        for _ in 0..100 {
            let h = 1e-7;
            let f = sigma_yy(k, g, lam) - target;
            let df = (sigma_yy(k, g, lam + h) - sigma_yy(k, g, lam - h)) / (2.0 * h);
            lam -= f / df;
            if f.abs() < 1e-12 * RHO * G * H0 {
                break;
            }
        }
        lam
    }

    /// Analytic displacement at reference height Y (Gauss-Legendre, 64 panels of 5 points).
    pub fn exact_u(k: f64, g: f64, y: f64) -> f64 {
        let (x, w) = talus::grid::element::quadrature::gauss_legendre(5).unwrap();
        let panels = 64;
        let hp = y / panels as f64;
        let mut s = 0.0;
        for i in 0..panels {
            for (xi, wi) in x.iter().zip(&w) {
                let yy = (i as f64 + 0.5 * (1.0 + xi)) * hp;
                s += 0.5 * hp * wi * (stretch(k, g, yy) - 1.0);
            }
        }
        s
    }
}

/// What follows a case's `[grid]` and `[boundary]` tables for a quarter ring pressed from its
/// bore (tests/surface_pressure.rs, tests/unstructured_grid.rs): no gravity, the pressure `p` on
/// the physical group "bore" of the Gmsh mesh body `file`, steel of E = 1 MPa, ν = 0.3, one
/// quasi-static step, in D dimensions.
pub fn pressed_mesh_ring(d: usize, file: &str, p: f64) -> String {
    let gravity = vec!["0.0"; d].join(", ");
    format!(
        r#"
[loads]
gravity = [{gravity}]

[[loads.surface]]
body = "ring"
group = "bore"
pressure = {p}

[materials.steel]
model = "neo_hookean"
density = 1000.0
youngs_modulus = 1e6
poisson_ratio = 0.3

[[bodies]]
name = "ring"
shape = "mesh"
file = "{file}"
material = "steel"

[solver]
time_scheme = "quasi_static"
dt = 1.0
end_time = 1.0
rel_tol = 1e-10
"#
    )
}

/// The volume-weighted RMS error of the points' radial displacement (about the z axis) against
/// `exact`, a function of the reference radius.
pub fn radial_rms<const D: usize>(ps: &Particles<D>, exact: &dyn Fn(f64) -> f64) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for i in 0..ps.len() {
        let x0: [f64; D] = std::array::from_fn(|k| ps.x[i][k] - ps.u[i][k]);
        let r = x0[0].hypot(x0[1]);
        let ur = (ps.u[i][0] * x0[0] + ps.u[i][1] * x0[1]) / r;
        num += ps.volume0[i] * (ur - exact(r)).powi(2);
        den += ps.volume0[i] * exact(r).powi(2);
    }
    (num / den).sqrt()
}
