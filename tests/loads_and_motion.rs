//! Ramped loads and rigid bodies with prescribed motion, from case keys: a load ramp scales
//! gravity step by step and lets Newton take a large load in steps; the force a body reports is
//! the reaction of the material, checked against global equilibrium and against the
//! plane-strain modulus.

mod common;
use common::simulation;
use std::path::Path;
use talus::case::{Case, build};
use talus::simulation::{Simulation, Status, StepObserver};
use talus::step::StepReport;

const RESTING: &str = r#"
[grid]
min = [0.0, 0.0]
max = [1.0, 1.0]
cell_size = 0.1
element = "quad"

[loads]
gravity = [0.0, -10.0]
gravity_factor = { table = [[0.0, 0.0], [1.0, 1.0], [2.0, 0.5]] }

[materials.rubber]
model = "neo_hookean"
density = 1000.0
youngs_modulus = 1e6
poisson_ratio = 0.3

[[bodies]]
shape = "rectangle"
material = "rubber"
min = [0.2, 0.2]
max = [0.8, 0.6]

[[rigid_bodies]]
name = "floor"
min = [0.0, 0.0]
max = [1.0, 0.2]

[solver]
time_scheme = "quasi_static"
dt = 0.25
end_time = 2.0
rel_tol = 1e-10
"#;

#[test]
fn a_block_on_a_rigid_floor_weighs_the_ramped_gravity() {
    // Quasi-static equilibrium of the whole grid: the internal forces sum to zero (partition of
    // unity), so the floor carries the block's weight at the load of the step's end, λ(t) m g,
    // to the Newton tolerance (1e-10 of the force scale) — whatever the discretisation.
    let mut sim = simulation::<2>(RESTING);
    let m = sim.particles.total_mass();
    for k in 1..=8 {
        let t = 0.25 * k as f64;
        sim.advance_to(t, &mut ()).unwrap();
        let lambda = if t <= 1.0 { t } else { 1.0 - 0.5 * (t - 1.0) };
        let f = sim.stepper.body_forces()[0];
        let w = lambda * m * 10.0;
        eprintln!("t = {t}: floor force {f:?}, weight {w}");
        assert!((f[1] + w).abs() < 1e-8 * m * 10.0, "t = {t}: floor force {f:?}, weight {w}");
        assert!(f[0].abs() < 1e-8 * m * 10.0, "t = {t}: floor force {f:?}");
    }
    // The body does not move: its nodes and the block's base stay put.
    let base = sim.particles.x.iter().map(|x| x[1]).fold(f64::INFINITY, f64::min);
    assert!(base > 0.2 && base < 0.2 + 0.1, "{base}");
}

/// A plane-strain block between a slip floor (grid side) and a smooth platen pressed down by
/// `strain` of its height in `steps` quasi-static steps; returns (platen force, expected).
fn platen(element: &str, strain: f64, steps: usize) -> (f64, f64) {
    let (e, nu, w, h) = (1e6, 0.3, 0.4, 0.6);
    let v = strain * h;
    let text = format!(
        r#"
[grid]
min = [0.0, 0.0]
max = [1.0, 1.0]
cell_size = 0.1
element = "{element}"

[boundary]
left = "slip"
bottom = "slip"

[loads]
gravity = [0.0, 0.0]

[materials.rubber]
model = "neo_hookean"
density = 1000.0
youngs_modulus = {e}
poisson_ratio = {nu}

[[bodies]]
shape = "rectangle"
material = "rubber"
min = [0.0, 0.0]
max = [{w}, {h}]

[[rigid_bodies]]
name = "platen"
min = [0.0, {h}]
max = [1.0, 0.8]
velocity = [0.0, -{v}]
contact = "slip"
normal = "y"

[solver]
time_scheme = "quasi_static"
dt = {dt}
end_time = 1.0
rel_tol = 1e-10
"#,
        dt = 1.0 / steps as f64
    );
    let mut sim = simulation::<2>(&text);
    sim.advance_to(1.0, &mut ()).unwrap();
    let f = sim.stepper.body_forces()[0];
    // Uniaxial stress in the plane, plane strain out of it: σ_yy = E/(1 − ν²) ε_yy; the block
    // presses the platen up.
    (f[1], e / (1.0 - nu * nu) * strain * w)
}

#[test]
fn a_smooth_platen_measures_the_plane_strain_modulus() {
    // The compression is uniform, so linear elements represent it exactly and the only
    // departure from the small-strain modulus is the finite strain: O(ε) relative (ε = 1e-4:
    // the Neo-Hookean secant modulus differs by ~1e-4; bound 1e-3).
    for element in ["quad", "triangle"] {
        for steps in [1, 4] {
            let (f, expect) = platen(element, 1e-4, steps);
            eprintln!("{element}, {steps} steps: platen force {f:.6e}, expected {expect:.6e}, ratio − 1 = {:.2e}", f / expect - 1.0);
            assert!((f / expect - 1.0).abs() < 1e-3, "{element}, {steps} steps: platen force {f}, expected {expect}");
        }
    }
}

#[test]
fn a_stick_body_carries_what_it_covers() {
    // A stick body covering a whole block moves it rigidly: every point by V t (the nodes it
    // covers move by V Δt each step, the shape functions sum to one), and it takes no force
    // without gravity (a rigid motion strains nothing).
    let text = RESTING
        .replace("gravity = [0.0, -10.0]", "gravity = [0.0, 0.0]")
        .replace("min = [0.0, 0.0]\nmax = [1.0, 0.2]", "min = [0.1, 0.1]\nmax = [0.9, 0.7]\nvelocity = [0.1, 0.05]");
    let mut sim = simulation::<2>(&text);
    let x0 = sim.particles.x.clone();
    sim.advance_to(0.5, &mut ()).unwrap();
    sim.particles.restore_made_order();
    for (x, x0) in sim.particles.x.iter().zip(&x0) {
        assert!((x[0] - x0[0] - 0.05).abs() < 1e-12 && (x[1] - x0[1] - 0.025).abs() < 1e-12, "{x0:?} → {x:?}");
    }
    let f = sim.stepper.body_forces()[0];
    assert!(f[0].abs() < 1e-9 && f[1].abs() < 1e-9, "{f:?}");
}

#[test]
fn the_cantilever_loaded_at_once_or_by_a_ramp_converges_within_the_default_cap() {
    // The shipped cantilever loaded statically at once once needed 29 Newton iterations, beyond
    // the default cap of 20: the bending step leaves a large residual in the stiff axial
    // direction (|r| 3.6 → 85 → 3e-3), which the residual-norm line search halved away. With
    // the energy criterion of the irreducible line search (step::newton) it converges in 9.
    // Ramped over five pseudo-time steps, every step takes fewer iterations than that.
    struct Iterations(Vec<usize>);
    impl StepObserver for Iterations {
        fn step_done(&mut self, _: &Status, r: &StepReport) {
            self.0.push(r.newton.iterations);
        }
    }
    let run = |sets: &[&str]| {
        let mut o: Vec<String> = ["solver.time_scheme=\"quasi_static\"", "solver.end_time=1.0"].iter().map(|s| s.to_string()).collect();
        o.extend(sets.iter().map(|s| s.to_string()));
        let case = Case::load(Path::new("cases/cantilever.toml"), &o).unwrap();
        let b = build::<2>(&case).unwrap();
        let mut sim = Simulation::new(b.model, b.particles, b.settings, b.control.step_control());
        let mut its = Iterations(Vec::new());
        sim.advance_to(1.0, &mut its).unwrap();
        assert_eq!(sim.stats.step_cuts, 0, "{sets:?}: a step was cut");
        its.0
    };
    let at_once = run(&["solver.dt=1.0", "solver.max_step_cuts=0"]);
    let ramped = run(&["solver.dt=0.2", "loads.gravity_factor={ramp = 1.0}"]);
    eprintln!("at once: {at_once:?} iterations; ramped over 5 steps: {ramped:?}");
    assert_eq!(at_once.len(), 1);
    assert_eq!(ramped.len(), 5);
    assert!(ramped.iter().all(|&n| n < at_once[0]), "{at_once:?} {ramped:?}");
}

#[test]
fn a_pressure_on_the_top_side_compresses_a_block_at_the_plane_strain_modulus() {
    // The block fills the grid [0, 0.4] × [0, 0.6]; rollers on the left and bottom, a pressure p
    // on the top side ramped over 2 quasi-static steps: uniaxial stress σ_yy = −p (plane strain,
    // p/E = 1e-4: the finite-strain departure is O(1e-4), bound 1e-3). The nodal loads' resultant
    // is p W to round-off.
    let (e, nu, p, w, h) = (1e6, 0.3, 100.0, 0.4, 0.6);
    let text = format!(
        r#"
[grid]
min = [0.0, 0.0]
max = [{w}, {h}]
cell_size = 0.05
element = "triangle"

[boundary]
left = "slip"
bottom = "slip"

[loads]
gravity = [0.0, 0.0]

[[loads.tractions]]
side = "top"
traction = [0.0, -{p}]
factor = {{ ramp = 2.0 }}

[materials.rubber]
model = "neo_hookean"
density = 1000.0
youngs_modulus = {e}
poisson_ratio = {nu}

[[bodies]]
shape = "rectangle"
material = "rubber"
min = [0.0, 0.0]
max = [{w}, {h}]

[solver]
time_scheme = "quasi_static"
dt = 1.0
end_time = 2.0
rel_tol = 1e-10
"#
    );
    // The block fills the grid, so every loaded node touches it; on a grid reaching 0.1 m above
    // the block none does (talus check warns).
    let built = |t: &str| build::<2>(&Case::from_str(t, Path::new("case.toml"), &[]).unwrap()).unwrap();
    let b = built(&text);
    assert_eq!(b.tractions_on_material(), vec![b.model.tractions[0].forces.len()]);
    assert_eq!(built(&text.replace("max = [0.4, 0.6]\ncell_size", "max = [0.4, 0.7]\ncell_size")).tractions_on_material(), vec![0]);
    let mut sim = simulation::<2>(&text);
    let total: f64 = sim.model.tractions[0].forces.iter().map(|(_, f)| f[1]).sum();
    assert!((total + p * w).abs() < 1e-12 * p * w, "resultant {total}");
    sim.advance_to(2.0, &mut ()).unwrap();
    // Uniaxial stress: every point settles in proportion to its height, u_y = −p y (1 − ν²)/E
    // (y its reference height; the points above a tenth of the block).
    let mut worst = 0.0f64;
    for (u, x) in sim.particles.u.iter().zip(&sim.particles.x) {
        let y0 = x[1] - u[1];
        if y0 > 0.1 * h {
            worst = worst.max((u[1] / (-p * y0 * (1.0 - nu * nu) / e) - 1.0).abs());
        }
    }
    eprintln!("largest relative departure from u_y = −p y (1 − ν²)/E: {worst:.3e}");
    assert!(worst < 1e-3, "{worst}");

    // Part of a side: a strip [0, 0.1] of the top carries p over 0.1 m exactly.
    let strip = text.replace("factor = { ramp = 2.0 }", "min = [0.0, 0.6]\nmax = [0.1, 0.6]");
    let sim = simulation::<2>(&strip);
    let total: f64 = sim.model.tractions[0].forces.iter().map(|(_, f)| f[1]).sum();
    assert!((total + p * 0.1).abs() < 1e-12 * p, "strip resultant {total}");

    // 3D: a pressure on a 0.3 × 0.2 m² patch of the top of a 0.4 × 0.4 m² grid (hexahedra and
    // tetrahedra alike) has the resultant p × 0.06 m².
    for element in ["hexahedron", "tetrahedron"] {
        let text = format!(
            r#"
[grid]
min = [0.0, 0.0, 0.0]
max = [0.4, 0.4, 0.2]
cell_size = 0.05
element = "{element}"

[[loads.tractions]]
side = "top"
traction = [0.0, 0.0, -{p}]
min = [0.05, 0.1, 0.2]
max = [0.35, 0.3, 0.2]

[materials.rubber]
model = "neo_hookean"
density = 1000.0
youngs_modulus = 1e6
poisson_ratio = 0.3

[[bodies]]
shape = "box"
material = "rubber"
min = [0.0, 0.0, 0.0]
max = [0.4, 0.4, 0.2]

[solver]
dt = 1e-3
end_time = 1e-3
"#
        );
        let sim = simulation::<3>(&text);
        let total: f64 = sim.model.tractions[0].forces.iter().map(|(_, f)| f[2]).sum();
        assert!((total + p * 0.06).abs() < 1e-12 * p, "{element}: resultant {total}");
    }
}

#[test]
fn a_traction_on_a_body_s_face_is_carried_by_its_points() {
    // A block 0.6 × 0.6 m whose top lies inside the grid (not on a grid side), on a smooth rigid
    // floor against a slip wall, pressed by 1 kPa on its top face. The load is shared by the
    // points nearest the face (the top Gauss row), so its resultant is exact (1e-12) and the floor
    // must carry it (global equilibrium, to the 1e-10 Newton tolerance: 1e-8). Below the loaded
    // row each row of points carries the whole load: its mean σ_yy is −p. Not pointwise: the load
    // enters a quarter of a cell inside the face and the rows expand sideways unequally, a
    // Saint-Venant disturbance of ±5% over the block's width (measured); the row means hold it
    // to 1% (the mean over a row of Gauss points, not the section's exact integral).
    let text = r#"
[grid]
min = [0.0, 0.0]
max = [1.0, 1.0]
cell_size = 0.1
element = "quad"

[boundary]
left = "slip"

[loads]
gravity = [0.0, 0.0]

[[loads.surface]]
body = "block"
side = "top"
traction = [0.0, -1e3]
factor = { ramp = 1.0 }

[materials.rubber]
model = "neo_hookean"
density = 1000.0
youngs_modulus = 1e6
poisson_ratio = 0.3

[[bodies]]
name = "block"
shape = "rectangle"
material = "rubber"
min = [0.0, 0.1]
max = [0.6, 0.7]

[[rigid_bodies]]
name = "floor"
min = [0.0, 0.0]
max = [1.0, 0.1]
contact = "slip"
normal = "y"

[solver]
time_scheme = "quasi_static"
dt = 0.5
end_time = 1.0
rel_tol = 1e-10
"#;
    let mut sim = simulation::<2>(text);
    let load = &sim.model.surface_loads[0];
    let total: f64 = load.forces.iter().map(|(_, f)| f[1]).sum();
    assert!((total + 1e3 * 0.6).abs() < 1e-12 * 600.0, "resultant {total}");
    // The points nearest the face: the top Gauss row of the block's 6 top cells, 2 each.
    assert_eq!(load.forces.len(), 12);
    for (t, lambda) in [(0.5, 0.5), (1.0, 1.0)] {
        sim.advance_to(t, &mut ()).unwrap();
        let f = sim.stepper.body_forces()[0];
        eprintln!("t = {t}: floor force {f:?}");
        assert!((f[1] + lambda * 600.0).abs() < 1e-8 * 600.0, "t = {t}: floor force {f:?}");
    }
    let p = &sim.particles;
    for row in 0..10 {
        // The Gauss rows of the five unloaded cell rows, y₀ = 0.1 + 0.05 (1 ∓ 1/√3) + 0.1 k.
        let y = 0.1 + 0.05 * (1.0 + if row % 2 == 0 { -1.0 } else { 1.0 } / 3f64.sqrt()) + 0.1 * (row / 2) as f64;
        let pts: Vec<usize> = (0..p.len()).filter(|&i| (p.x[i][1] - p.u[i][1] - y).abs() < 1e-6).collect();
        assert_eq!(pts.len(), 12, "row at {y}");
        let mean = pts.iter().map(|&i| p.stress[i][(1, 1)]).sum::<f64>() / 12.0;
        eprintln!("row y₀ = {y:.4}: mean σ_yy {mean:.3} Pa");
        assert!((mean + 1e3).abs() < 1e-2 * 1e3, "row at {y}: mean σ_yy {mean}");
    }
    // Bad surface loads name the key and the value.
    let error = |t: String| match build::<2>(&Case::from_str(&t, Path::new("face.toml"), &[]).unwrap()) {
        Ok(_) => panic!("built"),
        Err(e) => e.to_string(),
    };
    let e = error(text.replace("body = \"block\"", "body = \"brick\""));
    assert!(e.contains("loads.surface[0].body = \"brick\"") && e.contains("no such body"), "{e}");
    let e = error(text.replace("side = \"top\"", "side = \"up\""));
    assert!(e.contains("loads.surface[0].side = \"up\"") && e.contains("must be one of"), "{e}");
    let e = error(text.replace("traction = [0.0, -1e3]", "traction = [-1e3]"));
    assert!(e.contains("loads.surface[0].traction") && e.contains("2 finite components"), "{e}");
    let poly = text.replace(
        "shape = \"rectangle\"\nmaterial = \"rubber\"\nmin = [0.0, 0.1]\nmax = [0.6, 0.7]",
        "shape = \"polygon\"\nmaterial = \"rubber\"\nvertices = [[0.0, 0.1], [0.6, 0.1], [0.6, 0.7], [0.0, 0.7]]",
    );
    let e = error(poly.clone());
    assert!(e.contains("loads.surface[0].side") && e.contains("names a box body's face"), "{e}");
    // The polygon's top edge chosen by a window: the same exact resultant.
    let sim = simulation::<2>(&poly.replace("side = \"top\"", "min = [-1.0, 0.69]"));
    let total: f64 = sim.model.surface_loads[0].forces.iter().map(|(_, f)| f[1]).sum();
    assert!((total + 1e3 * 0.6).abs() < 1e-12 * 600.0, "polygon: resultant {total}");
}
