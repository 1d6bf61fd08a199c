//! A plane-strain biaxial test: a block under a lateral pressure p, compressed by a smooth rigid
//! platen until it fails. The state is homogeneous (smooth platen, rollers), so linear elements
//! carry it exactly, and the platen's stress at failure is Mohr-Coulomb's closed form whatever the
//! out-of-plane stress (tension positive; σ₁ = −p the lateral, σ₃ = −q the axial stress):
//!
//! ```text
//!   (σ₁ − σ₃) + (σ₁ + σ₃) sin φ = 2 c cos φ   ⇒   q = (2 c cos φ + p (1 + sin φ)) / (1 − sin φ)
//! ```
//!
//! Drucker-Prager's cone, in this plane-strain state, lands 1.3% off it.

mod common;
use common::simulation;

/// Lateral pressure p (Pa) and friction angle of both tests.
const P: f64 = 2e3;
const PHI_DEG: f64 = 30.0;

/// The soil of both tests: E = 10 MPa, ν = 0.3, φ = 30°, cohesion c.
fn soil(model: &str, c: f64) -> String {
    format!(
        "[materials.soil]\nmodel = \"{model}\"\ndensity = 2000.0\nyoungs_modulus = 1e7\npoisson_ratio = 0.3\nfriction_angle = {PHI_DEG}\ncohesion = {c}\n"
    )
}

/// Quasi-static steps of 5% of the push, solved tightly.
const SOLVER: &str = "[solver]\ntime_scheme = \"quasi_static\"\ndt = 0.05\nend_time = 1.0\nrel_tol = 1e-10\n";

/// Mohr-Coulomb's axial stress at failure under the lateral pressure P.
fn closed_form(c: f64) -> f64 {
    let phi = PHI_DEG.to_radians();
    (2.0 * c * phi.cos() + P * (1.0 + phi.sin())) / (1.0 - phi.sin())
}

/// The platen's mean stress after pushing the block (0.4 × 0.6 m) by `strain`, with the law.
fn biaxial(model: &str, c: f64, strain: f64) -> f64 {
    let (w, h, p) = (0.4, 0.6, P);
    let text = format!(
        r#"
[grid]
min = [0.0, 0.0]
max = [{w}, 0.8]
cell_size = 0.05
element = "quad"

[boundary]
left = "slip"
bottom = "slip"

[loads]
gravity = [0.0, 0.0]

[[loads.tractions]]
side = "right"
traction = [-{p}, 0.0]
min = [{w}, 0.0]
max = [{w}, {h}]

{soil}

[[bodies]]
shape = "rectangle"
material = "soil"
min = [0.0, 0.0]
max = [{w}, {h}]

[[rigid_bodies]]
name = "platen"
min = [0.0, {h}]
max = [{w}, 0.7]
velocity = [0.0, -{v}]
contact = "slip"
normal = "y"

{solver}
"#,
        v = strain * h,
        soil = soil(model, c),
        solver = SOLVER
    );
    let mut sim = simulation::<2>(&text);
    sim.advance_to(1.0, &mut ()).unwrap();
    sim.stepper.body_forces()[0][1] / w
}

#[test]
fn mohr_coulomb_fails_at_the_closed_form_axial_stress() {
    for c in [1e3, 0.0] {
        // Failure near an axial strain of (q − p)(1 − ν²)/E ≤ 7e-4; pushed to 3e-3, the plateau.
        let q = closed_form(c);
        let mc = biaxial("mohr_coulomb", c, 3e-3);
        eprintln!("c = {c}: platen stress {mc:.1} Pa, closed form {q:.1} Pa ({:+.1e})", mc / q - 1.0);
        // Finite strain: the platen's force over the reference width, the dead lateral load
        // over the reference height: O(ε) = 3e-3 relative, the bound (measured: 2.4e-4, 2.8e-4).
        assert!((mc / q - 1.0).abs() < 3e-3, "c = {c}: Mohr-Coulomb {mc} vs {q}");
    }
    // The test tells the laws apart: Drucker-Prager's cone, whose plane-strain strength depends
    // on the out-of-plane stress, lands outside the bound (measured: −1.3%).
    let dp = biaxial("drucker_prager", 0.0, 3e-3);
    eprintln!("Drucker-Prager, c = 0: {dp:.1} Pa ({:+.1e})", dp / closed_form(0.0) - 1.0);
    assert!((dp / closed_form(0.0) - 1.0).abs() > 3e-3, "Drucker-Prager {dp}");
}

/// The same test in 3D: a square prism (0.4 × 0.4 × 0.6 m) under the lateral pressure p on two
/// sides (rollers on the other two and the base), pushed by a smooth platen on top — triaxial
/// compression, σ₁ = σ₂ = −p: the state returns to the hexagon's edge, and the closed form is the
/// same.
fn triaxial(c: f64, strain: f64) -> (f64, usize) {
    let (w, h, p) = (0.4, 0.6, P);
    let text = format!(
        r#"
[grid]
min = [0.0, 0.0, 0.0]
max = [{w}, {w}, 0.8]
cell_size = 0.1
element = "hexahedron"

[boundary]
left = "slip"
front = "slip"
bottom = "slip"

[loads]
gravity = [0.0, 0.0, 0.0]

[[loads.tractions]]
side = "right"
traction = [-{p}, 0.0, 0.0]
min = [{w}, 0.0, 0.0]
max = [{w}, {w}, {h}]

[[loads.tractions]]
side = "back"
traction = [0.0, -{p}, 0.0]
min = [0.0, {w}, 0.0]
max = [{w}, {w}, {h}]

{soil}

[[bodies]]
shape = "box"
material = "soil"
min = [0.0, 0.0, 0.0]
max = [{w}, {w}, {h}]

[[rigid_bodies]]
name = "platen"
min = [0.0, 0.0, {h}]
max = [{w}, {w}, 0.7]
velocity = [0.0, 0.0, -{v}]
contact = "slip"
normal = "z"

{solver}
"#,
        v = strain * h,
        soil = soil("mohr_coulomb", c),
        solver = SOLVER
    );
    let mut sim = simulation::<3>(&text);
    sim.advance_to(1.0, &mut ()).unwrap();
    let on_edge = sim.particles.regime.iter().filter(|&&r| r == talus::material::Regime::Edge as u8).count();
    (sim.stepper.body_forces()[0][2] / (w * w), on_edge)
}

#[test]
fn mohr_coulomb_in_3d_triaxial_compression_fails_at_the_closed_form_stress() {
    for c in [1e3, 0.0] {
        let q = closed_form(c);
        let (mc, on_edge) = triaxial(c, 3e-3);
        eprintln!("3D, c = {c}: platen stress {mc:.1} Pa, closed form {q:.1} Pa ({:+.1e}); {on_edge} points on an edge", mc / q - 1.0);
        // As in plane strain: O(ε) = 3e-3 of finite strain.
        assert!((mc / q - 1.0).abs() < 3e-3, "c = {c}: {mc} vs {q}");
        // Every point flows on the σ₁ = σ₂ edge (the 96 cells' 8 points each).
        assert_eq!(on_edge, 768, "c = {c}");
    }
}
