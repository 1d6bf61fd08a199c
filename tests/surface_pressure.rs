//! Loads on bodies' boundaries (`[[loads.surface]]`): a dead traction against a follower
//! pressure at finite strain, where their answers differ by the stretch, and a pressurised
//! thick-walled cylinder (a quarter ring, a polygon) against Lamé's solution, converging with h.

mod common;
use common::{pressed_mesh_ring, radial_rms, simulation};
use talus::simulation::{Status, StepObserver};
use talus::step::StepReport;

/// Newton's residual history of each step.
#[derive(Default)]
struct Residuals(Vec<Vec<f64>>);

impl StepObserver for Residuals {
    fn step_done(&mut self, _: &Status, r: &StepReport) {
        self.0.push(r.newton.residuals.clone());
    }
}

/// A compressible Neo-Hookean square compressed equally on two faces, smooth at the other two
/// (the grid's left and bottom sides): F = diag(s, s, 1), J = s², τ = K ln J I + G dev b̄.
fn square(h: f64, right: &str, top: &str) -> String {
    format!(
        r#"
[grid]
min = [0.0, 0.0]
max = [0.8, 0.8]
cell_size = {h}
element = "quad"

[boundary]
left = "slip"
bottom = "slip"

[loads]
gravity = [0.0, 0.0]

[[loads.surface]]
body = "block"
side = "right"
{right}
factor = {{ ramp = 1.0 }}

[[loads.surface]]
body = "block"
side = "top"
{top}
factor = {{ ramp = 1.0 }}

[materials.rubber]
model = "neo_hookean"
density = 1000.0
youngs_modulus = 1e6
poisson_ratio = 0.3

[[bodies]]
name = "block"
shape = "rectangle"
material = "rubber"
min = [0.0, 0.0]
max = [0.5, 0.5]

[solver]
time_scheme = "quasi_static"
dt = 1.0
end_time = 1.0
rel_tol = 1e-10
"#
    )
}

/// σ_xx of the plane-strain Neo-Hookean under F = diag(s, s, 1) (E = 1 MPa, ν = 0.3).
fn sigma(s: f64) -> f64 {
    let (e, nu) = (1e6, 0.3);
    let (k, g) = (e / (3.0 * (1.0 - 2.0 * nu)), e / (2.0 * (1.0 + nu)));
    let j: f64 = s * s;
    (k * j.ln() + g * j.powf(-2.0 / 3.0) * (s * s - 1.0) / 3.0) / j
}

/// The stretch s at which `balance(s) = 0`, by bisection on [0.3, 1].
fn stretch(balance: impl Fn(f64) -> f64) -> f64 {
    let (mut lo, mut hi) = (0.3, 1.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if balance(mid) < 0.0 { lo = mid } else { hi = mid }
    }
    0.5 * (lo + hi)
}

#[test]
fn a_follower_pressure_gives_cauchy_stress_minus_p_and_a_dead_traction_minus_p_over_the_stretch() {
    // p = 0.5 MPa compresses the square to s ≈ 0.83, where the two loads' answers differ by 1/s:
    // a pressure on the deformed faces gives σ = −p I; a dead traction, a force p per unit
    // reference length on a face now s times as long, σ = −p/s I. One quasi-static step, so the
    // points stay in their cells and the state is one the bilinear basis holds exactly — but
    // for where the load enters: the points a quarter cell inside the faces carry it, and hand
    // a fifth of it to the nodes a cell inside, so the outer cell row is compressed less and the
    // bulk (points at least a cell from the loaded faces) a little more. That error is local and
    // of first order in h (measured, follower and dead: 1.5 and 1.0% of the compression 1 − s at
    // h = 0.1 m, 0.72 and 0.48% at 0.05 m): the bulk stretch is held to 2% of 1 − s at h = 0.1 m
    // and must fall by more than 1.7× at h/2. The two answers' stretches differ by 14% of 1 − s.
    let p = 5e5;
    let follower = stretch(|s| sigma(s) + p);
    let dead = stretch(|s| sigma(s) * s + p);
    eprintln!("analytic stretch: follower {follower:.6}, dead {dead:.6}");
    assert!(follower - dead > 5.0 * 0.02 * (1.0 - follower), "the test must tell the loads apart: {follower} against {dead}");
    let pressure = format!("pressure = {p}");
    let (right, top) = (format!("traction = [{}, 0.0]", -p), format!("traction = [0.0, {}]", -p));
    for (load, expected) in [("follower pressure", follower), ("dead traction", dead)] {
        let mut errors = Vec::new();
        for h in [0.1, 0.05] {
            let text = if load == "dead traction" { square(h, &right, &top) } else { square(h, &pressure, &pressure) };
            let mut sim = simulation::<2>(&text);
            let mut history = Residuals::default();
            sim.advance_to(1.0, &mut history).unwrap();
            // One step; with the load stiffness Newton converges quadratically: the last
            // reduction takes |r|/F below 1e-6 to below 1e-10 in one iteration (measured,
            // follower at h = 0.1 m: 3.4e-4 → 1.1e-7 → 9.0e-15).
            assert_eq!(history.0.len(), 1);
            let r = &history.0[0];
            eprintln!("{load}, h = {h}: Newton |r|/F {r:?}");
            let n = r.len();
            assert!(n >= 3 && r[n - 2] < 1e-6 && r[n - 1] < r[n - 2].powi(2) * 1e3, "{load}: Newton history {r:?}");
            let ps = &sim.particles;
            let bulk: Vec<usize> = (0..ps.len()).filter(|&i| ps.x[i][0] - ps.u[i][0] < 0.4 && ps.x[i][1] - ps.u[i][1] < 0.4).collect();
            let mean = |f: &dyn Fn(usize) -> f64| bulk.iter().map(|&i| f(i)).sum::<f64>() / bulk.len() as f64;
            let (s_x, s_y) = (mean(&|i| ps.f[i][(0, 0)]), mean(&|i| ps.f[i][(1, 1)]));
            let sxx = mean(&|i| ps.stress[i][(0, 0)]);
            eprintln!("{load}, h = {h}: bulk stretch {s_x:.6} {s_y:.6} (expected {expected:.6}), σ_xx {sxx:.1}");
            assert!((s_x - s_y).abs() < 1e-9, "{load}: the two faces' loads are one load turned by 90°");
            errors.push((s_x - expected).abs() / (1.0 - expected));
        }
        eprintln!("{load}: errors {errors:?} of 1 − s");
        assert!(errors[0] < 0.02 && errors[0] / errors[1] > 1.7, "{load}: bulk stretch errors {errors:?} of the compression");
    }
}

/// A quarter of a thick-walled cylinder, a ≤ r ≤ b, as a polygon of `n` chords per arc, under
/// an inner pressure p, smooth on the symmetry planes x = 0 and y = 0 (the grid's sides).
fn quarter_ring(h: f64, n: usize, a: f64, b: f64, p: f64) -> String {
    let arc = |r: f64, rev: bool| -> Vec<String> {
        (0..=n)
            .map(|k| {
                let k = if rev { n - k } else { k };
                let t = 0.5 * std::f64::consts::PI * k as f64 / n as f64;
                format!("[{:.15}, {:.15}]", r * t.cos(), r * t.sin())
            })
            .collect()
    };
    let mut vertices = arc(b, false);
    vertices.extend(arc(a, true));
    format!(
        r#"
[grid]
min = [0.0, 0.0]
max = [1.2, 1.2]
cell_size = {h}
element = "quad"

[boundary]
left = "slip"
bottom = "slip"

[loads]
gravity = [0.0, 0.0]

[[loads.surface]]
body = "ring"
max = [{a}, {a}]
pressure = {p}

[materials.steel]
model = "neo_hookean"
density = 1000.0
youngs_modulus = 1e6
poisson_ratio = 0.3

[[bodies]]
name = "ring"
shape = "polygon"
material = "steel"
vertices = [{}]

[solver]
time_scheme = "quasi_static"
dt = 1.0
end_time = 1.0
rel_tol = 1e-10
"#,
        vertices.join(", ")
    )
}

/// The same quarter ring as a Gmsh mesh body (`tests/data/ring_tri*.msh`,
/// scripts/make_test_meshes.py), its bore the named physical curve "bore".
fn meshed_ring(h: f64, file: &str, p: f64) -> String {
    let polygon = quarter_ring(h, 4, 0.5, 1.0, p);
    let start = polygon.find("[[bodies]]").unwrap();
    let end = polygon.find("[solver]").unwrap();
    let body = format!("[[bodies]]\nname = \"ring\"\nshape = \"mesh\"\nfile = \"{file}\"\nmaterial = \"steel\"\npoints_per_cell = 12\n\n");
    format!("{}{body}{}", &polygon[..start], &polygon[end..]).replace("max = [0.5, 0.5]\npressure", "group = \"bore\"\npressure")
}

/// Lamé's plane-strain radial displacement of a thick cylinder a ≤ r ≤ b under an inner
/// pressure p (E = 1 MPa, ν = 0.3): u(r) = (1 + ν)/E [(1 − 2ν) A r + B / r], A = p a²/(b² − a²),
/// B = p a² b²/(b² − a²).
fn lame(a: f64, b: f64, p: f64) -> impl Fn(f64) -> f64 {
    let (e, nu) = (1e6, 0.3);
    let (ca, cb) = (p * a * a / (b * b - a * a), p * a * a * b * b / (b * b - a * a));
    move |r| (1.0 + nu) / e * ((1.0 - 2.0 * nu) * ca * r + cb / r)
}

/// The RMS radial error against [`lame`] after one quasi-static step of a case built from
/// `text` (read as if it lay in tests/data), and the number of points.
fn lame_error(text: &str, (a, b, p): (f64, f64, f64)) -> (f64, usize) {
    let case = talus::case::Case::from_str(text, std::path::Path::new("tests/data/ring.toml"), &[]).unwrap();
    let built = talus::case::build::<2>(&case).unwrap_or_else(|e| panic!("{e}"));
    let total: f64 = built.model.pressures[0].areas.iter().map(|(_, v)| v[0]).sum();
    // Σ N dA over the bore, x component: minus its projection on the y axis, −a.
    assert!((total + a).abs() < 1e-12, "the bore's area vector {total}");
    let mut sim = talus::simulation::Simulation::new(built.model, built.particles, built.settings, built.control.step_control());
    sim.advance_to(1.0, &mut ()).unwrap();
    (radial_rms(&sim.particles, &lame(a, b, p)), sim.particles.len())
}

#[test]
fn a_pressurised_thick_cylinder_converges_to_lame_s_solution() {
    // p/E = 1e-4, so the finite-strain answer differs from the linear one by ~2e-4 of u (the
    // hoop strain; at p/E = 1e-3 that floor, 3.2e-3, hid the convergence). The load carried a
    // quarter cell inside the bore is an error of first order in h. The bore is a polygon of 32
    // chords per arc (moving it by 1 − cos(π/128) = 3e-4), or a Gmsh mesh whose physical curve
    // "bore" the load names (elements of about h, 12 points each). The volume-weighted RMS error
    // of the points' radial displacement (measured, polygon: 4.3e-3 at h = 0.05 m, b − a = 10
    // cells, 2.2e-3 at 0.025 m; mesh: 4.5e-3, 7.7e-4) is held to 1% at h = 0.05 m and must fall
    // by more than 1.6× at h/2. With 6 points per mesh element it stalls (3.2e-3, 2.9e-3): the
    // points of an unstructured body mesh integrate the grid's cells unevenly, an error that
    // does not shrink when mesh and grid are refined together.
    let (a, b, p) = (0.5, 1.0, 1e2);
    for (name, texts) in [
        ("polygon", [quarter_ring(0.05, 32, a, b, p), quarter_ring(0.025, 32, a, b, p)]),
        ("mesh", [meshed_ring(0.05, "ring_tri.msh", p), meshed_ring(0.025, "ring_tri_fine.msh", p)]),
    ] {
        let mut errors = Vec::new();
        for (h, text) in [0.05, 0.025].into_iter().zip(&texts) {
            let (err, points) = lame_error(text, (a, b, p));
            eprintln!("{name}, h = {h}: {points} points, RMS radial displacement error {err:.4e}");
            errors.push(err);
        }
        assert!(errors[0] < 0.01 && errors[0] / errors[1] > 1.6, "{name}: errors {errors:?}");
    }
}

#[test]
fn a_rigid_floor_carries_a_follower_pressure_on_the_current_face() {
    // A block one cell thick on a smooth rigid floor against a smooth wall, 100 kPa on its top face: it spreads
    // sideways, the face lengthens, and the pressure's resultant grows with it. Global
    // equilibrium (quasi-static, Newton to 1e-10): the floor's force is the sum of the points'
    // forces p cof(F_p) A_p at the end, to 1e-8 — including the part the loaded points hand to
    // the floor's own nodes, which a reaction from the free equations alone would miss (the
    // block is one cell thick, so every loaded point's support reaches the floor).
    let text = r#"
[grid]
min = [0.0, 0.0]
max = [1.0, 0.5]
cell_size = 0.1
element = "quad"

[boundary]
left = "slip"

[loads]
gravity = [0.0, 0.0]

[[loads.surface]]
body = "block"
side = "top"
pressure = 1e5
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
max = [0.6, 0.2]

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
    sim.advance_to(1.0, &mut ()).unwrap();
    let floor = sim.stepper.body_forces()[0];
    let ps = &sim.particles;
    let mut load = [0.0; 2];
    for &(p, a) in &sim.model.pressures[0].areas {
        let f = &ps.f[p as usize];
        let cof = talus::math::dim::cofactor(&[[f[(0, 0)], f[(0, 1)]], [f[(1, 0)], f[(1, 1)]]]);
        for i in 0..2 {
            load[i] -= 1e5 * (cof[i][0] * a[0] + cof[i][1] * a[1]);
        }
    }
    eprintln!("floor force {floor:?}, pressure resultant {load:?} (dead: −6e4 N/m)");
    assert!(load[1] < -6e4 * (1.0 + 1e-3), "the face must have lengthened: resultant {load:?}");
    assert!((floor[1] - load[1]).abs() < 1e-8 * load[1].abs(), "floor {floor:?} against the load {load:?}");
}

#[test]
fn the_3d_ring_s_bore_takes_a_follower_pressure_from_its_named_faces() {
    // The quarter ring extruded 0.2 m along z as tetrahedra (`tests/data/ring_tet.msh`), smooth
    // on x = 0, y = 0 and both z faces: plane strain, so Lamé's u(r) again. The bore's named
    // surface "bore" is planar triangles on r = 0.5, whose Σ N dA is minus its projections on
    // the coordinate planes, (−a H, −a H, 0), to round-off. On hexahedra of 0.1 m (b − a = 5
    // cells; the tetrahedra 0.1 m, 4 points each) the RMS radial displacement error is held to
    // 3% (measured 1.66%; the 2D ring at 10 cells is at 0.3–0.4%, first order), and the
    // out-of-plane displacement to 1% of u(a) (measured 0.4%: the unstructured tetrahedra are
    // not symmetric about the mid-plane).
    let (a, b, p, depth) = (0.5, 1.0, 1e2, 0.2);
    let text = format!(
        r#"
[grid]
min = [0.0, 0.0, 0.0]
max = [1.2, 1.2, {depth}]
cell_size = 0.1
element = "hexahedron"

[boundary]
left = "slip"
front = "slip"
bottom = "slip"
top = "slip"

{}"#,
        pressed_mesh_ring(3, "ring_tet.msh", p)
    );
    let case = talus::case::Case::from_str(&text, std::path::Path::new("tests/data/ring.toml"), &[]).unwrap();
    let built = talus::case::build::<3>(&case).unwrap_or_else(|e| panic!("{e}"));
    let sum: Vec<f64> = (0..3).map(|k| built.model.pressures[0].areas.iter().map(|(_, v)| v[k]).sum()).collect();
    eprintln!("bore Σ N dA = {sum:?} (against [−{}, −{}, 0])", a * depth, a * depth);
    for k in 0..2 {
        assert!((sum[k] + a * depth).abs() < 1e-12, "Σ N dA = {sum:?}");
    }
    assert!(sum[2].abs() < 1e-12, "Σ N dA = {sum:?}");
    let exact = lame(a, b, p);
    let mut sim = talus::simulation::Simulation::new(built.model, built.particles, built.settings, built.control.step_control());
    sim.advance_to(1.0, &mut ()).unwrap();
    let ps = &sim.particles;
    let err = radial_rms(ps, &exact);
    let uz = ps.u.iter().map(|u| u[2].abs()).fold(0.0, f64::max);
    eprintln!("3D ring: {} points, RMS radial displacement error {err:.4e}, max |u_z| {uz:.2e}", ps.len());
    assert!(err < 0.03 && uz < 1e-2 * exact(a), "error {err}, u_z {uz}");
}

#[test]
fn a_load_s_group_must_be_one_of_the_mesh_s_named_faces() {
    let text = meshed_ring(0.05, "ring_tri.msh", 1e2).replace("group = \"bore\"", "group = \"lining\"");
    let case = talus::case::Case::from_str(&text, std::path::Path::new("tests/data/ring.toml"), &[]).unwrap();
    let Err(e) = talus::case::build::<2>(&case) else { panic!("accepted an unknown group") };
    let e = e.to_string();
    for part in ["ring.toml", "loads.surface[0].group", "\"lining\"", "bore, rim"] {
        assert!(e.contains(part), "'{part}' not in: {e}");
    }
}
