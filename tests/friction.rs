//! Coulomb friction on the grid's sides (`boundary.bottom = { friction = μ }`): a block sliding
//! down a tilted floor accelerates at g (sin θ − μ cos θ) or sticks when tan θ < μ; a block
//! pushed along a rough floor by a rigid pusher needs exactly μ m g.

mod common;
use common::simulation;
use talus::simulation::Simulation;

/// An elastic block 0.4 × 0.2 m (80 kg/m) on a floor of friction μ, gravity ramped up over
/// `ramp` seconds (a block dropped under full gravity would ring on the floor, and a bilateral
/// floor that holds a ringing block in tension and compression alike presses harder on average
/// where it pushes: Σ max(0, N_I) exceeds the weight).
fn block(mu: f64, gravity: [f64; 2], ramp: f64, scheme: &str, extra: &str) -> String {
    format!(
        r#"
[grid]
min = [0.0, 0.0]
max = [2.0, 0.5]
cell_size = 0.05
element = "quad"

[boundary]
bottom = {{ friction = {mu} }}

[loads]
gravity = [{gx}, {gy}]
gravity_factor = {{ ramp = {ramp} }}

[materials.rubber]
model = "neo_hookean"
density = 1000.0
youngs_modulus = 1e8
poisson_ratio = 0.3

[[bodies]]
shape = "rectangle"
material = "rubber"
min = [0.2, 0.0]
max = [0.6, 0.2]

{extra}

[solver]
time_scheme = "{scheme}"
dt = 1e-3
end_time = 1.0
rel_tol = 1e-9
"#,
        gx = gravity[0],
        gy = gravity[1]
    )
}

/// Mean x of the points (they have equal masses).
fn mean_x(sim: &Simulation<2>) -> f64 {
    sim.particles.x.iter().map(|x| x[0]).sum::<f64>() / sim.particles.len() as f64
}

#[test]
fn a_block_slides_down_a_tilted_floor_at_coulombs_rate_or_sticks() {
    // Gravity at θ = 30° to the floor's normal, ramped over T_r = 0.05 s: sliding starts at once
    // (tan θ > μ) and x(t) = a (t²/2 − T_r t/2 + T_r²/6) with a = g (sin θ − μ cos θ) after the
    // ramp; for tan θ < μ the block sticks. Bossak damps the block's ringing (its period,
    // 2.5 ms, is 2.5 steps).
    let (g, theta, ramp) = (9.81f64, 30f64.to_radians(), 0.05);
    let gravity = [g * theta.sin(), -g * theta.cos()];
    let t = 0.2;
    for mu in [0.0, 0.3, 0.7] {
        let mut sim = simulation::<2>(&block(mu, gravity, ramp, "bossak", ""));
        let x0 = mean_x(&sim);
        sim.advance_to(t, &mut ()).unwrap();
        let moved = mean_x(&sim) - x0;
        let a = (g * (theta.sin() - mu * theta.cos())).max(0.0);
        let expect = a * (0.5 * t * t - 0.5 * ramp * t + ramp * ramp / 6.0);
        eprintln!("μ = {mu}: moved {moved:.6e} m, Coulomb {expect:.6e} m");
        if a > 0.0 {
            assert!((moved / expect - 1.0).abs() < 0.01, "μ = {mu}: {moved} vs {expect}");
        } else {
            // Stick: it creeps at v_ε r/√(1 − r²), r = tan θ / μ the share of the friction it
            // needs (v_ε = 1e-4 m/s: 1.4e-4 m/s here), plus its elastic shear (≈ 1e-6 m).
            let r = theta.tan() / mu;
            let creep = talus::model::friction::SLIP_VELOCITY * r / (1.0 - r * r).sqrt();
            assert!(moved.abs() < creep * t + 1e-5, "μ = {mu}: moved {moved}, creep bound {}", creep * t);
        }
    }
}

#[test]
fn pushing_a_block_along_a_rough_floor_takes_mu_m_g() {
    // Quasi-static: a smooth rigid pusher moves the block's left face at 1 cm per step (from
    // the second node up: a floor node it moved would slide without friction); the floor
    // resists with μ N = μ m g, which the pusher reads (to v/√(v² + v_ε²) = 1 − 5e-5 of
    // Coulomb's force at this pseudo-velocity, and the Newton tolerance). Gravity is ramped
    // over the first step.
    let (mu, g) = (0.4, 9.81);
    let pusher = r#"
[[rigid_bodies]]
name = "pusher"
min = [0.2, 0.05]
max = [0.2, 0.5]
velocity = [0.01, 0.0]
contact = "slip"
normal = "x"
"#;
    let text = block(mu, [0.0, -g], 1.0, "quasi_static", pusher).replace("dt = 1e-3", "dt = 1.0");
    let mut sim = simulation::<2>(&text);
    let m = sim.particles.total_mass();
    for k in 2..=4 {
        sim.advance_to(k as f64, &mut ()).unwrap();
        let f = sim.stepper.body_forces()[0];
        eprintln!("step {k}: pusher force {f:?}, μ m g = {}", mu * m * g);
        // The material pushes back on the pusher: −x.
        assert!((f[0] + mu * m * g).abs() < 1e-3 * mu * m * g, "step {k}: {f:?} vs {}", mu * m * g);
    }
}
