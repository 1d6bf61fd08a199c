//! Bodies' initial velocity fields from case keys: uniform, rigid rotation and linear.

use std::path::Path;
use talus::case::{Case, build};

const DISC_2D: &str = r#"
[grid]
min = [0.0, 0.0]
max = [1.0, 1.0]
cell_size = 0.05

[materials.rubber]
model = "neo_hookean"
density = 1000.0
youngs_modulus = 1e6
poisson_ratio = 0.3

[[bodies]]
shape = "rectangle"
material = "rubber"
min = [0.3, 0.4]
max = [0.7, 0.6]
velocity = [0.5, 0.0]
angular_velocity = [2.0]

[solver]
dt = 1e-4
end_time = 0.01
"#;

#[test]
fn a_rotating_body_starts_with_its_rigid_velocity_field() {
    let case = Case::from_str(DISC_2D, Path::new("case.toml"), &[]).unwrap();
    let b = build::<2>(&case).unwrap();
    let p = &b.particles;
    // About the centre of the box (0.5, 0.5): v = v₀ + ω (−r_y, r_x), to round-off of the
    // positions (1e-15 m × 2 rad/s).
    for (x, v) in p.x.iter().zip(&p.v) {
        let (rx, ry) = (x[0] - 0.5, x[1] - 0.5);
        assert!((v[0] - (0.5 - 2.0 * ry)).abs() < 1e-14 && (v[1] - 2.0 * rx).abs() < 1e-14, "{x:?}: {v:?}");
    }
    // Angular momentum about the centre: ω Σ m r² (the point set is symmetric about it, so the
    // uniform part adds nothing), linear momentum m v₀.
    let (mut l, mut i, mut px) = (0.0, 0.0, 0.0);
    for k in 0..p.len() {
        let (rx, ry) = (p.x[k][0] - 0.5, p.x[k][1] - 0.5);
        l += p.mass[k] * (rx * p.v[k][1] - ry * p.v[k][0]);
        i += p.mass[k] * (rx * rx + ry * ry);
        px += p.mass[k] * p.v[k][0];
    }
    assert!((l - 2.0 * i).abs() < 1e-12 * l.abs(), "L = {l}, ω I = {}", 2.0 * i);
    assert!((px - 0.5 * p.total_mass()).abs() < 1e-12 * px);
}

#[test]
fn a_velocity_gradient_about_a_given_centre_in_3d() {
    let text = r#"
[grid]
min = [0.0, 0.0, 0.0]
max = [0.4, 0.4, 0.4]
cell_size = 0.1
element = "hexahedron"
[materials.rubber]
model = "neo_hookean"
density = 1000.0
youngs_modulus = 1e6
poisson_ratio = 0.3
[[bodies]]
shape = "box"
material = "rubber"
min = [0.1, 0.1, 0.1]
max = [0.3, 0.3, 0.3]
angular_velocity = [0.0, 0.0, 1.0]
velocity_gradient = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, -3.0]]
centre = [0.0, 0.0, 0.0]
[solver]
dt = 1e-4
end_time = 0.01
"#;
    let b = build::<3>(&Case::from_str(text, Path::new("case.toml"), &[]).unwrap()).unwrap();
    for (x, v) in b.particles.x.iter().zip(&b.particles.v) {
        // ω × x = (−x_y, x_x, 0) and L x = (0, 0, −3 x_z) about the origin.
        let want = [-x[1], x[0], -3.0 * x[2]];
        assert!((0..3).all(|k| (v[k] - want[k]).abs() < 1e-14), "{x:?}: {v:?} against {want:?}");
    }
}

#[test]
fn bad_velocity_fields_name_key_and_value() {
    for (set, parts) in [
        ("bodies.0.angular_velocity=[1.0, 2.0]", &["bodies[0].angular_velocity", "1 component in 2D"][..]),
        ("bodies.0.angular_velocity=[nan]", &["bodies[0].angular_velocity", "finite"][..]),
        ("bodies.0.velocity_gradient=[[1.0, 0.0]]", &["bodies[0].velocity_gradient", "2 rows of 2"][..]),
        ("bodies.0.centre=[0.5]", &["bodies[0].centre", "2 components"][..]),
    ] {
        let e = Case::from_str(DISC_2D, Path::new("case.toml"), &[set.to_string()]).and_then(|c| build::<2>(&c).map(|_| ())).unwrap_err();
        let e = e.to_string();
        assert!(e.starts_with("case.toml") || e.starts_with("--set"), "{set}: {e}");
        for p in parts {
            assert!(e.contains(p), "{set}: error lacks {p:?}: {e}");
        }
    }
}
