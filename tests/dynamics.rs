//! Dynamics: rigid translation, free axial vibration of a bar (period and energy), determinism.

mod common;
use common::*;
use talus::grid::{Diagonal, ElementKind};
use talus::model::{Model, SideCondition};
use talus::particles::Particles;
use talus::step::{Formulation, StepSettings, Stepper, TimeScheme};

#[test]
fn rigid_translation_preserves_velocity_exactly_and_creates_no_stress() {
    // No gravity, no conditions: a uniformly moving body crosses several cells. Partition of
    // unity makes Δu_I = Δt v exactly and ∇Δu = 0 up to round-off, so the velocity must be
    // unchanged to machine precision and the stress stay at round-off level.
    for formulation in [Formulation::Irreducible, Formulation::Mixed] {
        for kind in [ElementKind::Tri3, ElementKind::Quad4] {
            let h = 0.1;
            let mesh = grid([0.0, 0.0], [2.0, 1.0], h, kind, Diagonal::Alternate);
            let model = Model::new(mesh, vec![neo_hookean(1000.0, 1e6, 0.3)], [0.0, 0.0]);
            let mut p = Particles::default();
            let v = [3.0, -1.0];
            fill_rectangle(&model, &mut p, [0.23, 0.41], [0.77, 0.83], h, if kind == ElementKind::Tri3 { 6 } else { 4 }, v);
            let x0 = p.x.clone();
            let mut st = Stepper::new(StepSettings { formulation, ..Default::default() });
            let dt = 0.01;
            for _ in 0..30 {
                st.step(&model, &mut p, dt).unwrap();
            }
            for i in 0..p.len() {
                assert!((p.v[i][0] - v[0]).abs() < 1e-12 && (p.v[i][1] - v[1]).abs() < 1e-12, "velocity {:?}", p.v[i]);
                let moved = [p.x[i][0] - x0[i][0], p.x[i][1] - x0[i][1]];
                assert!((moved[0] - 0.9).abs() < 1e-11 && (moved[1] + 0.3).abs() < 1e-11, "moved {moved:?}");
                // Stress of a strain of round-off size: E · 1e-14.
                assert!(p.stress[i].abs().max() < 1e6 * 1e-12, "stress {}", p.stress[i]);
            }
        }
    }
}

/// Free axial vibration of a bar fixed at x = 0 (plane strain, ν = 0: 1D wave speed √(E/ρ)),
/// started in its first mode, v(x) = v₀ sin(πx/2L). Returns (period, energy history).
fn vibrate(n_cells: usize, steps_per_period: usize, periods: usize, formulation: Formulation) -> (f64, f64, Vec<f64>) {
    let (l, e, rho) = (1.0f64, 1e6f64, 1000.0f64);
    let omega = std::f64::consts::PI / (2.0 * l) * (e / rho).sqrt();
    let t1 = 2.0 * std::f64::consts::PI / omega;
    let h = l / n_cells as f64;
    let mesh = grid([0.0, 0.0], [1.25 * l, 2.0 * h], h, ElementKind::Tri3, Diagonal::Right);
    let mut model = Model::new(mesh, vec![neo_hookean(rho, e, 0.0)], [0.0, 0.0]);
    constrain(&mut model, &[("left", SideCondition::Slip), ("bottom", SideCondition::Slip)]);
    let mut p = Particles::default();
    fill_rectangle(&model, &mut p, [0.0, 0.0], [l, 2.0 * h], h, 6, [0.0, 0.0]);
    let v0 = 0.01; // m/s: strain amplitude v₀/c ≈ 3e-4, linear regime
    for i in 0..p.len() {
        p.v[i][0] = v0 * (std::f64::consts::PI * p.x[i][0] / (2.0 * l)).sin();
    }
    let tip: Vec<usize> = (0..p.len()).filter(|&i| p.x[i][0] > l - h / 2.0).collect();
    let mut st = Stepper::new(StepSettings { formulation, rel_tol: 1e-10, ..Default::default() });
    let dt = t1 / steps_per_period as f64;
    let energy = |p: &Particles| {
        let e = talus::measure::energy::energies(&model, p, formulation == Formulation::Mixed);
        e.kinetic + e.strain
    };
    let mut energies = vec![energy(&p)];
    let mut u_prev = 0.0;
    let mut crossings = Vec::new();
    for k in 1..=periods * steps_per_period {
        st.step(&model, &mut p, dt).unwrap();
        let u: f64 = tip.iter().map(|&i| p.u[i][0]).sum::<f64>() / tip.len() as f64;
        if k > 1 && u_prev > 0.0 && u <= 0.0 {
            // Downward zero crossing, linearly interpolated.
            crossings.push((k as f64 - 1.0 + u_prev / (u_prev - u)) * dt);
        }
        u_prev = u;
        energies.push(energy(&p));
    }
    let period = (crossings.last().unwrap() - crossings[0]) / (crossings.len() - 1) as f64;
    (period, t1, energies)
}

#[test]
fn free_vibration_period_and_energy() {
    for formulation in [Formulation::Irreducible, Formulation::Mixed] {
        let (period, t1, e) = vibrate(20, 100, 6, formulation);
        let rel = (period - t1) / t1;
        let e0 = e[0];
        let drift = (e.last().unwrap() - e0) / e0;
        let spread = e.iter().fold(0.0f64, |m, v| m.max((v - e0).abs())) / e0;
        eprintln!(
            "{formulation:?}: period {period:.6} s vs {t1:.6} s ({rel:+.3e}); energy drift over 6 periods {drift:+.3e}, max deviation {spread:.3e}"
        );
        // Period within 2% (issue); measured +1.2e-3 (trapezoidal elongation (ωΔt)²/12 = 3.3e-4,
        // spatial error O((kh)²), crossing detection).
        assert!(rel.abs() < 0.02, "period error {rel}");
        // Energy: the trapezoidal rule conserves the energy of a linear system exactly, so what
        // is lost is the material-point mapping's: P2G projects the particle velocities onto the
        // grid (a least-squares projection that drops their sub-grid part) before every step.
        // For the smooth first mode that is O((kh)²), k = π/2L: bound (kh)²/4 = 1.5e-3 at 20
        // cells (measured 9.2e-4; 3.8e-3, 9.2e-4, 2.3e-4 at 10, 20, 40 cells).
        let kh = std::f64::consts::PI / 2.0 / 20.0;
        assert!(drift.abs() < kh * kh / 4.0, "energy drift {drift}");
        assert!(spread < kh * kh / 4.0, "energy deviation {spread}");
    }
}

#[test]
fn energy_loss_of_the_mapping_is_second_order_in_the_cell_size() {
    let drift = |n| {
        let (_, _, e) = vibrate(n, 100, 6, Formulation::Irreducible);
        (e.last().unwrap() - e[0]).abs() / e[0]
    };
    let (d20, d40) = (drift(20), drift(40));
    // Halving h must cut the loss by ~4 (measured 4.0); 3 leaves room for the time-step part.
    assert!(d20 / d40 > 3.0, "drift {d20:.3e} → {d40:.3e}");
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let h = 0.02;
            let mesh = grid([-0.2, 0.0], [0.2, 0.2], h, ElementKind::Tri3, Diagonal::Right);
            let sand = talus::material::Material {
                name: "sand".into(),
                density: 2200.0,
                law: talus::material::Law::DruckerPrager(talus::material::DruckerPrager::new(200e3, 0.29, 0.633f64.atan(), 0.0, 0.0)),
            };
            let mut model = Model::new(mesh, vec![sand], [0.0, -9.81]);
            constrain(&mut model, &[("bottom", SideCondition::Fixed)]);
            let mut p = Particles::default();
            fill_rectangle(&model, &mut p, [-0.05, 0.0], [0.05, 0.15], h, 6, [0.0, 0.0]);
            let mut st = Stepper::new(StepSettings { formulation: Formulation::Mixed, scheme: TimeScheme::Newmark, ..Default::default() });
            for _ in 0..20 {
                st.step(&model, &mut p, 2e-3).unwrap();
            }
            (p.x, p.stress)
        })
    };
    let (x1, s1) = run(1);
    let (x2, s2) = run(2);
    let (x3, s3) = run(3);
    assert!(x1 == x2 && x1 == x3, "positions differ with the thread count");
    assert!(s1 == s2 && s1 == s3, "stresses differ with the thread count");
}
