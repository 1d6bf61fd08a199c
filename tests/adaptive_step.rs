//! Adaptive time steps (`solver.dt = "auto"`, src/simulation/step_size.rs): a vibrating bar
//! followed to a stated tolerance, the error falling with the tolerance at the rate the
//! integrator's order gives; Newton stopped at a share of the step's error (the default) against
//! Newton to the residual tolerance; a granular column whose answer at the default tolerance matches
//! small fixed steps.

mod common;
use common::*;
use talus::grid::{Diagonal, ElementKind};
use talus::model::{Model, SideCondition};
use talus::particles::Particles;
use talus::simulation::{Adaptive, Reason, Simulation, StepControl};
use talus::step::StepSettings;

/// The bar of tests/dynamics.rs (fixed at x = 0, L = 1 m, E = 1 MPa, ρ = 1000 kg/m³, ν = 0) in
/// its first mode, 20 triangle cells along it. Advances to each of `samples` (s) in turn and
/// returns the tip displacement there, the steps taken, the rejections and the Newton iterations.
fn bar(control: StepControl, samples: &[f64]) -> (Vec<f64>, u64, u64, u64) {
    let (l, e, rho) = (1.0f64, 1e6f64, 1000.0f64);
    let h = l / 20.0;
    let mesh = grid([0.0, 0.0], [1.25 * l, 2.0 * h], h, ElementKind::Tri3, Diagonal::Right);
    let mut model = Model::new(mesh, vec![neo_hookean(rho, e, 0.0)], [0.0; 2]);
    constrain(&mut model, &[("left", SideCondition::Slip), ("bottom", SideCondition::Slip)]);
    let mut p = Particles::default();
    fill_box(&model, &mut p, [0.0; 2], [l, 2.0 * h], h, 6, [0.0; 2]);
    for i in 0..p.len() {
        p.v[i][0] = 0.01 * (std::f64::consts::PI * p.x[i][0] / (2.0 * l)).sin();
    }
    let tip: Vec<usize> = (0..p.len()).filter(|&i| p.x[i][0] > l - h / 2.0).collect();
    let settings = StepSettings { rel_tol: 1e-10, reuse_tangent: false, ..Default::default() };
    let mut sim = Simulation::new(model, p, settings, control);
    let mut u = Vec::new();
    for &t in samples {
        sim.advance_to(t, &mut ()).unwrap();
        // The points are kept in element order: follow the tip's by their ids.
        let index = sim.particles.index_by_id();
        u.push(tip.iter().map(|&i| sim.particles.u[index[i] as usize][0]).sum::<f64>() / tip.len() as f64);
    }
    (u, sim.steps, sim.stats.rejected_steps, sim.stats.newton_iterations)
}

/// The bar's first-mode period and amplitude (s, m), and two periods sampled every eighth.
fn bar_mode() -> (f64, f64, Vec<f64>) {
    let omega = std::f64::consts::PI / 2.0 * (1e6f64 / 1000.0).sqrt();
    let period = 2.0 * std::f64::consts::PI / omega;
    (period, 0.01 / omega, (1..=16).map(|k| k as f64 * period / 8.0).collect())
}

/// Adaptive steps for the bar at `tolerance`, with the absolute floor off (the relative
/// tolerance alone sets the steps).
fn bar_auto(period: f64, tolerance: f64, newton_share: f64) -> StepControl {
    let a = Adaptive {
        tolerance,
        abs_tolerance: 1e-12,
        cell_fraction: 0.5,
        plastic_increment: f64::INFINITY,
        newton_share,
        min: period * 1e-5,
        max: period / 8.0,
        cell: 0.05,
    };
    StepControl { dt: period / 1000.0, max_step_cuts: 5, adaptive: Some(a) }
}

#[test]
fn a_vibrating_bar_is_followed_to_the_tolerance_asked() {
    let (period, amplitude, samples) = bar_mode();
    // Reference: the same bar at 800 fixed steps a period (time error (ωΔt)²/12 ≈ 5e-6 of the
    // phase per radian, far below what is measured here).
    let (reference, ..) = bar(StepControl::fixed(period / 800.0, 0), &samples);
    let auto = |tolerance: f64| {
        let (u, steps, rejected, _) = bar(bar_auto(period, tolerance, talus::step::newton::NEWTON_SHARE), &samples);
        let error = u.iter().zip(&reference).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / amplitude;
        eprintln!("tolerance {tolerance:.1e}: {steps} steps ({rejected} rejected), largest tip error {error:.3e} of the amplitude");
        (error, steps)
    };
    let (coarse, fine) = (auto(1e-2), auto(1e-2 / 8.0));
    // The tolerance bounds each step's error relative to its displacement; the errors add over
    // a distance travelled of 8 amplitudes in two periods, so the global error is at most
    // 8 × tolerance of the amplitude.
    assert!(coarse.0 < 8.0 * 1e-2, "error {:.3e} at tolerance 1e-2", coarse.0);
    assert!(fine.0 < 8.0 * 1e-2 / 8.0, "error {:.3e} at tolerance 1.25e-3", fine.0);
    // Second-order integration: the error per step relative to the motion, e/Δu ∝ Δt², sets
    // Δt ∝ tol^(1/2) and the global error ∝ Δt² ∝ tol: an 8 times smaller tolerance gives an
    // eighth of the error (measured ÷7.0) with √8 = 2.8 times the steps (measured ×2.7; ±20%
    // allowed for steps split to land on the samples).
    let steps = fine.1 as f64 / coarse.1 as f64;
    let gain = coarse.0 / fine.0;
    assert!((2.25..3.4).contains(&steps), "steps ×{steps:.2} for a tolerance /8");
    assert!(gain > 6.0, "error ÷{gain:.2} for a tolerance /8");
}

#[test]
fn newton_stops_at_a_share_of_the_step_s_error() {
    let (period, amplitude, samples) = bar_mode();
    let run = |newton_share: f64| {
        let (u, steps, _, iterations) = bar(bar_auto(period, 1e-2, newton_share), &samples);
        eprintln!("newton_share {newton_share}: {steps} steps, {iterations} Newton iterations");
        (u, iterations)
    };
    // Newton to the residual tolerance (1e-10) against Newton stopped at a tenth of the step's
    // allowed error (the default): measured 105 against 54 iterations in 54 steps each.
    let ((full, full_iterations), (early, early_iterations)) = (run(0.0), run(0.1));
    assert!(early_iterations < full_iterations, "{early_iterations} iterations with the share, {full_iterations} without");
    // Each step's Newton error is at most 0.1 × tolerance of its motion; as the time errors,
    // they add over the 8 amplitudes travelled: the two runs differ by at most
    // 0.1 × 8 × 1e-2 of the amplitude (measured: 3.5e-8).
    let differ = full.iter().zip(&early).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / amplitude;
    eprintln!("tips differ by {differ:.3e} of the amplitude");
    assert!(differ <= 0.1 * 8.0 * 1e-2, "tips differ by {differ:.3e} of the amplitude");
}

#[test]
fn every_attempt_is_logged_with_the_reason_for_the_next_step() {
    // The small column of tests/common at the default tolerance: steps grow from h/c, the
    // error and Newton's effort choose them, failed solves are cut. The log holds one record
    // per attempt; the accepted ones tile the clock.
    let mut sim: Simulation<2> =
        simulation(&SMALL_COLUMN.replace("dt = 4e-3", "dt = \"auto\"").replace("end_time = 1.0", "end_time = 0.2"));
    sim.advance_to(0.2, &mut ()).unwrap();
    let accepted: Vec<_> = sim.log.iter().filter(|r| r.accepted).collect();
    assert_eq!(accepted.len() as u64, sim.steps);
    let mut t = 0.0;
    for r in &accepted {
        assert!((r.time - t).abs() < 1e-12, "a gap in the log at t = {t}");
        t += r.dt;
    }
    assert!((t - 0.2).abs() < 1e-9);
    let failed = sim.log.iter().filter(|r| !r.accepted).count() as u64;
    assert_eq!(failed, sim.stats.step_cuts + sim.stats.rejected_steps);
    // The first step is the elastic wave's time to cross a cell, h / c.
    let c = ((200e3 / (3.0 * (1.0 - 0.58)) + 4.0 / 3.0 * 200e3 / 2.58) / 2200.0f64).sqrt();
    assert!((sim.log[0].dt - 0.02 / c).abs() < 1e-9 * sim.log[0].dt, "{}", sim.log[0].dt);
    // The steps change with the flow: the longest is several times the shortest accepted.
    let (lo, hi) = accepted.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), r| (lo.min(r.dt), hi.max(r.dt)));
    assert!(hi > 4.0 * lo, "steps from {lo:e} to {hi:e} s");
    for r in &sim.log {
        match r.reason {
            Reason::Cut | Reason::Rejected => assert!(!r.accepted && r.next_dt < r.dt),
            Reason::Fixed => panic!("an adaptive run logged a fixed step"),
            _ => assert!(r.accepted),
        }
    }
}
