//! Loads on bodies' boundaries (`[[loads.surface]]`): a dead traction against a follower
//! pressure at finite strain, where their answers differ by the stretch, and a pressurised
//! thick-walled cylinder (a quarter ring, a polygon) against Lamé's solution, converging with h.

mod common;
use common::simulation;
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

#[test]
fn a_pressurised_thick_cylinder_converges_to_lame_s_solution() {
    // Lamé, plane strain: u(r) = (1 + ν)/E [(1 − 2ν) A r + B / r], A = p a²/(b² − a²),
    // B = p a² b²/(b² − a²). p/E = 1e-4, so the finite-strain answer differs from the linear
    // one by ~2e-4 of u (the hoop strain; at p/E = 1e-3 that floor, 3.2e-3, hid the
    // convergence), and the 32 chords per arc move the bore by 1 − cos(π/128) = 3e-4; the load
    // carried a quarter cell inside the bore is an error of first order in h. The
    // volume-weighted RMS error of the points' radial displacement (measured 4.3e-3 at h = 0.05 m,
    // b − a = 10 cells, and 2.2e-3 at 0.025 m) is held to 1% at h = 0.05 m and must fall by more
    // than 1.6× at h/2.
    let (a, b, p, e, nu) = (0.5, 1.0, 1e2, 1e6, 0.3);
    let (ca, cb) = (p * a * a / (b * b - a * a), p * a * a * b * b / (b * b - a * a));
    let exact = |r: f64| (1.0 + nu) / e * ((1.0 - 2.0 * nu) * ca * r + cb / r);
    let mut errors = Vec::new();
    for h in [0.05, 0.025] {
        let mut sim = simulation::<2>(&quarter_ring(h, 32, a, b, p));
        let total: f64 = sim.model.pressures[0].areas.iter().map(|(_, v)| v[0]).sum();
        // Σ N dA over the bore, x component: −(chord sum) ≈ −a.
        assert!((total + a).abs() < 1e-3 * a, "the bore's area vector {total}");
        sim.advance_to(1.0, &mut ()).unwrap();
        let ps = &sim.particles;
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..ps.len() {
            let x0: [f64; 2] = std::array::from_fn(|k| ps.x[i][k] - ps.u[i][k]);
            let r = x0[0].hypot(x0[1]);
            let ur = (ps.u[i][0] * x0[0] + ps.u[i][1] * x0[1]) / r;
            num += ps.volume0[i] * (ur - exact(r)).powi(2);
            den += ps.volume0[i] * exact(r).powi(2);
        }
        let err = (num / den).sqrt();
        eprintln!("h = {h}: {} points, RMS radial displacement error {err:.4e} (u(a) = {:.4e} m)", ps.len(), exact(a));
        errors.push(err);
    }
    assert!(errors[0] < 0.01 && errors[0] / errors[1] > 1.6, "errors {errors:?}");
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
        // cof F (2 × 2 block) · A.
        let cof = [[f[(1, 1)], -f[(1, 0)]], [-f[(0, 1)], f[(0, 0)]]];
        for i in 0..2 {
            load[i] -= 1e5 * (cof[i][0] * a[0] + cof[i][1] * a[1]);
        }
    }
    eprintln!("floor force {floor:?}, pressure resultant {load:?} (dead: −6e4 N/m)");
    assert!(load[1] < -6e4 * (1.0 + 1e-3), "the face must have lengthened: resultant {load:?}");
    assert!((floor[1] - load[1]).abs() < 1e-8 * load[1].abs(), "floor {floor:?} against the load {load:?}");
}
