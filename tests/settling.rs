//! Settling to the static equilibrium (issue #11): a Neo-Hookean cantilever of the kind of
//! `cases/cantilever.toml` (L = 1 m, depth t = 0.1 m, E = 10 MPa, ν = 0.3, ρ = 1000 kg/m³,
//! clamped on the grid's left side, plane strain, quads with 4 points per cell) under gravity.
//! Its static tip deflection from one quasi-static step converges with h (0.1301, 0.1320,
//! 0.1326 m at 0.025 / 0.0125 / 0.00625 m cells on cpGIMP; the large-deflection Timoshenko
//! estimate is 0.1338 m: q L⁴ / 8 E' I = 0.1339 m less 1.2% for the finite rotation, plus
//! 1.1% of shear). What the tests measure is what re-mapping and the dynamic path do to it.

mod common;
use common::*;
use talus::grid::{Diagonal, Domain, ElementKind};
use talus::model::{Model, SideCondition};
use talus::particles::Particles;
use talus::step::{StepSettings, Stepper, TimeScheme, Transfer};

/// The mean vertical displacement of the tip points (those at the largest x) after `steps`
/// steps: quasi-static steps of the whole load (each from where the last left the points), or
/// Bossak (α_m = −0.3) steps of Δt = `dt` from rest.
fn tip(h: f64, gimp: Option<Domain>, dynamic: Option<f64>, steps: usize) -> f64 {
    tip_with(h, gimp, dynamic, steps, 4, Transfer::Flip, 0.0, 0.0)
}

/// [`tip`] with the ghost penalty γ given.
fn tip_ghost(h: f64, gimp: Option<Domain>, dynamic: Option<f64>, steps: usize, ghost_penalty: f64) -> f64 {
    tip_with(h, gimp, dynamic, steps, 4, Transfer::Flip, 0.0, ghost_penalty)
}

/// [`tip`] with `ppc` points per cell, the velocity transfer, PIC share and ghost penalty given.
#[allow(clippy::too_many_arguments)]
fn tip_with(
    h: f64,
    gimp: Option<Domain>,
    dynamic: Option<f64>,
    steps: usize,
    ppc: usize,
    transfer: Transfer,
    pic_fraction: f64,
    ghost_penalty: f64,
) -> f64 {
    let mut mesh = grid([0.0, -0.6], [1.2, 0.2], h, ElementKind::Quad4, Diagonal::Right);
    if let Some(d) = gimp {
        mesh.use_gimp(d).unwrap();
    }
    let mut model = Model::new(mesh, vec![neo_hookean(1000.0, 10e6, 0.3)], [0.0, -9.81]);
    model.constrain("left", SideCondition::Fixed).unwrap();
    let mut p = Particles::default();
    fill_box(&model, &mut p, [0.0, 0.0], [1.0, 0.1], h, ppc, [0.0, 0.0]);
    if transfer == Transfer::Apic {
        p.affine = vec![Default::default(); p.len()];
    }
    let xmax = p.x.iter().map(|x| x[0]).fold(0.0, f64::max);
    let tips: Vec<usize> = (0..p.len()).filter(|&i| (p.x[i][0] - xmax).abs() < 1e-9).collect();
    let (scheme, dt) = match dynamic {
        Some(dt) => (TimeScheme::Bossak { alpha_m: -0.3 }, dt),
        None => (TimeScheme::QuasiStatic, 1.0),
    };
    let mut st = Stepper::new(StepSettings {
        scheme,
        rel_tol: 1e-8,
        max_iterations: 60,
        transfer,
        pic_fraction,
        ghost_penalty,
        ..Default::default()
    });
    for k in 0..steps {
        st.step(&model, &mut p, k as f64 * dt, dt).unwrap_or_else(|e| panic!("{gimp:?} h = {h}, step {k}: {e}"));
    }
    p.restore_made_order();
    tips.iter().map(|&i| p.u[i][1]).sum::<f64>() / tips.len() as f64
}

#[test]
fn re_mapped_static_steps_converge_on_gimp() {
    // Five quasi-static steps, each re-mapping the points the last one moved: the drift from
    // the one-step answer is the quadrature change of the moved points (the 2nd step makes all
    // of it; the 3rd to 20th change nothing, measured). Measured drift on cpGIMP 1.44, 0.57,
    // 0.27% at 0.025, 0.0125, 0.00625 m cells (first order); on the linear basis 1.76, 0.93,
    // 0.78% (stalling: the cell-crossing error). Asserted: cpGIMP's drift falls by 1.6× per
    // halving at least (first order less a margin) to below 0.5% — and the linear basis' last
    // halving gains less than 1.5× (the contrast GIMP removes).
    let drift = |gimp: Option<Domain>, h: f64| tip(h, gimp, None, 5) / tip(h, gimp, None, 1) - 1.0;
    let hs = [0.025, 0.0125, 0.00625];
    let gimp: Vec<f64> = hs.iter().map(|&h| drift(Some(Domain::Deforming), h)).collect();
    let linear: Vec<f64> = hs[1..].iter().map(|&h| drift(None, h)).collect();
    eprintln!("re-mapped drift: cpGIMP {gimp:?}, linear (last two) {linear:?}");
    assert!(gimp.windows(2).all(|w| w[1] > 0.0 && w[0] / w[1] > 1.6), "{gimp:?}");
    assert!(gimp[2] < 0.005, "{gimp:?}");
    assert!(linear[0] / linear[1] < 1.5, "{linear:?}");
}

#[test]
fn a_cantilever_damped_to_rest_settles_at_its_static_answer_on_gimp_with_the_ghost_penalty() {
    // Released from rest and damped by Bossak at Δt = 0.1 s (ωΔt ≈ 0.9 for the first mode) for
    // 30 s, 300 steps: the tip has stopped (30 s and 60 s agree to 5 digits, measured). On
    // cpGIMP with a ghost penalty γ = 0.01 the rest state converges to the static one (of the
    // same discretisation): measured +1.25, +0.42, +0.14% at 0.025, 0.0125, 0.00625 m cells.
    // Without the penalty the GIMP nodes that the points' boxes barely reach are nearly free,
    // and the same runs rest at +5.3, +3.2, +3.25% (no convergence); on the linear basis at
    // 0.025 m, +18% (the cell-crossing error: see the re-mapping test below). Asserted: below
    // 1% at 0.0125 m, faster than 2× over the halving (measured 3.0×, twice), and the penalty's
    // share — without it at 0.025 m more than twice the excess.
    let cp = Some(Domain::Deforming);
    let excess = |h: f64, ghost: f64| tip_ghost(h, cp, Some(0.1), 300, ghost) / tip_ghost(h, cp, None, 1, ghost) - 1.0;
    let (coarse, fine) = (excess(0.025, 0.01), excess(0.0125, 0.01));
    let bare = excess(0.025, 0.0);
    eprintln!(
        "rest vs static on cpGIMP: {:+.2} / {:+.2} % with the ghost penalty, {:+.2} % without (0.025 m)",
        100.0 * coarse,
        100.0 * fine,
        100.0 * bare
    );
    assert!(fine.abs() < 0.01, "{fine}");
    assert!(coarse.abs() > 2.0 * fine.abs(), "{coarse} {fine}");
    assert!(bare > 2.0 * coarse.abs(), "{bare} vs {coarse}");
}

#[test]
#[ignore = "study, about 5 minutes: the settling table of docs/verification.md"]
fn settling_study() {
    // cargo test --release --test settling settling_study -- --ignored --nocapture
    let cp = Some(Domain::Deforming);
    let pct = |a: f64, b: f64| 100.0 * (a / b - 1.0);
    let mut excess = Vec::new();
    for h in [0.025, 0.0125, 0.00625] {
        let (s_lin, s_cp) = (tip(h, None, None, 1), tip(h, cp, None, 1));
        let (r_lin, r_cp) = (tip(h, None, None, 5), tip(h, cp, None, 5));
        let d_cp = tip(h, cp, Some(0.1), 300);
        eprintln!(
            "h = {h}: static linear {s_lin:.5}, cpGIMP {s_cp:.5}; 5 re-mapped {:+.2} / {:+.2} %; Bossak Δt 0.1 s to rest, cpGIMP {:+.2} %",
            pct(r_lin, s_lin),
            pct(r_cp, s_cp),
            pct(d_cp, s_cp)
        );
        excess.push((pct(d_cp, s_cp), pct(r_cp, s_cp)));
    }
    let h = 0.025;
    let s_cp = tip(h, cp, None, 1);
    let at = |dt: f64| pct(tip(h, cp, Some(dt), (30.0 / dt) as usize), s_cp);
    let (slow, fast) = (at(0.2), at(0.05));
    let linear = pct(tip(h, None, Some(0.1), 300), tip(h, None, None, 1));
    let ugimp = pct(tip(h, Some(Domain::Undeformed), Some(0.1), 300), tip(h, Some(Domain::Undeformed), None, 1));
    let apic = pct(tip_with(h, cp, Some(0.1), 300, 4, Transfer::Apic, 0.0, 0.0), s_cp);
    let pic = pct(tip_with(h, cp, Some(0.1), 300, 4, Transfer::Flip, 1.0, 0.0), s_cp);
    eprintln!(
        "h = {h}, to rest: Δt 0.2 s {slow:+.2} %, 0.05 s {fast:+.2} %; linear {linear:+.2} %, uGIMP {ugimp:+.2} %, APIC {apic:+.2} %, PIC {pic:+.2} %"
    );
    // The fix: cpGIMP with the ghost penalty, at every h and at other steps.
    for h in [0.025, 0.0125, 0.00625] {
        let rest = pct(tip_ghost(h, cp, Some(0.1), 300, 0.01), tip_ghost(h, cp, None, 1, 0.01));
        eprintln!("h = {h}: cpGIMP with the ghost penalty 0.01, Bossak Δt 0.1 s to rest {rest:+.2} %");
    }
    let h = 0.025;
    let s_g = tip_ghost(h, cp, None, 1, 0.01);
    let at_g = |dt: f64| pct(tip_ghost(h, cp, Some(dt), (30.0 / dt) as usize, 0.01), s_g);
    eprintln!("h = {h}, cpGIMP with the ghost penalty, to rest: Δt 0.2 s {:+.2} %, 0.05 s {:+.2} %", at_g(0.2), at_g(0.05));
    let h = 0.0125;
    let nine = |g: Option<Domain>| {
        pct(tip_with(h, g, Some(0.1), 300, 9, Transfer::Flip, 0.0, 0.0), tip_with(h, g, None, 1, 9, Transfer::Flip, 0.0, 0.0))
    };
    eprintln!("h = {h}, 9 points per cell, to rest: cpGIMP {:+.2} %, linear {:+.2} %", nine(cp), nine(None));
    // What the table shows: the rest state sags beyond the re-mapped static one at every h,
    // and the more so the more steps the motion takes.
    assert!(excess.iter().all(|&(d, r)| d > r && r > 0.0), "{excess:?}");
    assert!(slow < excess[0].0 && excess[0].0 < fast, "{slow} {excess:?} {fast}");
}

/// The cantilever's weight applied quasi-statically along the load factors `lam` (one step
/// each, each from where the last left the points) with ghost penalty `ghost`: the tip after each
/// step and the most Newton iterations a step took, or the first failure.
fn loaded(h: f64, ppc: usize, ghost: f64, lam: &[f64]) -> Result<(Vec<f64>, usize), String> {
    loaded_beam(h, ppc, ghost, lam, 10e6, None)
}

/// [`loaded`] with Young's modulus `youngs` (Pa), on the GIMP basis if given.
fn loaded_beam(h: f64, ppc: usize, ghost: f64, lam: &[f64], youngs: f64, gimp: Option<Domain>) -> Result<(Vec<f64>, usize), String> {
    use talus::model::TimeFunction;
    let mut mesh = grid([0.0, -0.6], [1.2, 0.6], h, ElementKind::Quad4, Diagonal::Right);
    if let Some(d) = gimp {
        mesh.use_gimp(d).unwrap();
    }
    let mut model = Model::new(mesh, vec![neo_hookean(1000.0, youngs, 0.3)], [0.0, -9.81]);
    model.constrain("left", SideCondition::Fixed).unwrap();
    model.gravity_factor = TimeFunction::Table(lam.iter().enumerate().map(|(k, &l)| [(k + 1) as f64, l]).collect());
    let mut p = Particles::default();
    fill_box(&model, &mut p, [0.0, 0.0], [1.0, 0.1], h, ppc, [0.0, 0.0]);
    let xmax = p.x.iter().map(|x| x[0]).fold(0.0, f64::max);
    let tips: Vec<usize> = (0..p.len()).filter(|&i| (p.x[i][0] - xmax).abs() < 1e-9).collect();
    let settings =
        StepSettings { scheme: TimeScheme::QuasiStatic, rel_tol: 1e-8, max_iterations: 60, ghost_penalty: ghost, ..Default::default() };
    let mut st = Stepper::new(settings);
    let (mut tip, mut most) = (Vec::new(), 0);
    for (k, l) in lam.iter().enumerate() {
        let r = st.step(&model, &mut p, k as f64, 1.0).map_err(|e| format!("step {k} (λ = {l}): {e}"))?;
        most = most.max(r.newton.iterations);
        // The tip's points by id (the steps may store the points in another order).
        let index = p.index_by_id();
        tip.push(tips.iter().map(|&i| p.u[index[i] as usize][1]).sum::<f64>() / tips.len() as f64);
    }
    Ok((tip, most))
}

/// λ = 1, then `cycles` times 1 → 1.5 → 0.5 → 1 in steps of 0.125 (16 steps a cycle).
fn cycles(cycles: usize) -> Vec<f64> {
    let mut lam = vec![1.0];
    for _ in 0..cycles {
        lam.extend((1..=4).map(|s| 1.0 + 0.125 * s as f64));
        lam.extend((1..=8).map(|s| 1.5 - 0.125 * s as f64));
        lam.extend((1..=4).map(|s| 0.5 + 0.125 * s as f64));
    }
    lam
}

#[test]
fn quasi_static_load_cycles_converge_with_the_ghost_penalty() {
    // Cycling the weight between 0.5 and 1.5 quasi-statically on the linear basis: without a
    // ghost penalty Newton fails in the first unloading steps (measured: at λ = 1.375 or 0.625
    // on 0.0125 and 0.00625 m cells, |r|/F stalling at 3e-3 to 1e-2 after 60 iterations — a node
    // reached by a single point at its support's edge, mass 4e-5 of a full node's, took a
    // 12.6 m correction). With γ = 0.01 every step converges, in at most 6 iterations
    // (measured). The penalty's own effect on the one-step answer is O(γ h²): measured 2e-4.
    let h = 0.0125;
    let (tip, most) = loaded(h, 4, 0.01, &cycles(2)).unwrap_or_else(|e| panic!("{e}"));
    eprintln!("two load cycles with the ghost penalty: at most {most} Newton iterations a step; tip {:.5} → {:.5}", tip[0], tip[32]);
    assert!(most <= 10, "{most}");
    let plain = loaded(h, 4, 0.0, &[1.0]).unwrap().0[0];
    assert!((tip[0] / plain - 1.0).abs() < 1e-3, "{} vs {plain}", tip[0]);
}

#[test]
fn the_re_mapping_drift_grows_with_the_steps_on_the_linear_basis_and_converges_on_gimp() {
    // The cause of the linear basis' settling excess, measured: the same weight
    // ramped quasi-statically in more steps sags more — on 0.0125 m cells, 4 points per cell,
    // +0.71, +2.05, +4.03 % beyond the one-step answer in 4, 16, 64 steps (9 points per cell:
    // +0.45, +0.89, +1.57 %; 0.025 m: +1.5, +2.4, +3.1 %; 0.00625 m: +0.41, +1.35, +3.8 %),
    // and 1 → 1.5 → 0.5 → 1 load cycles add +3 to +4 % each, more with more steps per cycle and
    // about as much at half the amplitude. Unloaded in one step, the beam keeps a set of
    // 0.7 mm after the one-step load and 5.2 mm after 64 steps. Each re-mapped step leaves
    // part of its grid map's kinks in the points' F (the composed map is exact at the points,
    // but its sub-grid kinks are what the next grid cannot undo); a ghost penalty on every
    // face does not change it. Asserted: the drift grows with the steps on the linear basis.
    let h = 0.0125;
    let one = loaded(h, 4, 0.01, &[1.0]).unwrap().0[0];
    let drift = |n: usize| {
        let lam: Vec<f64> = (1..=n).map(|k| k as f64 / n as f64).collect();
        loaded(h, 4, 0.01, &lam).unwrap_or_else(|e| panic!("{e}")).0[n - 1] / one - 1.0
    };
    let (four, sixteen) = (drift(4), drift(16));
    // On cpGIMP (with the penalty, without which its quasi-static ramp fails in Newton) the
    // drift converges with the steps: measured +0.41, +0.45, +0.47% in 4, 16, 64 steps.
    let cp = Some(Domain::Deforming);
    let one_cp = loaded_beam(h, 4, 0.01, &[1.0], 10e6, cp).unwrap().0[0];
    let drift_cp = |n: usize| {
        let lam: Vec<f64> = (1..=n).map(|k| k as f64 / n as f64).collect();
        loaded_beam(h, 4, 0.01, &lam, 10e6, cp).unwrap_or_else(|e| panic!("{e}")).0[n - 1] / one_cp - 1.0
    };
    let (four_cp, sixteen_cp) = (drift_cp(4), drift_cp(16));
    eprintln!(
        "ramped in 4 / 16 steps: linear {:+.2} / {:+.2} %, cpGIMP {:+.2} / {:+.2} %",
        100.0 * four,
        100.0 * sixteen,
        100.0 * four_cp,
        100.0 * sixteen_cp
    );
    assert!(four > 0.003 && sixteen > four + 0.005, "{four} {sixteen}");
    assert!((sixteen_cp - four_cp).abs() < 0.002 && sixteen_cp.abs() < 0.01, "{four_cp} {sixteen_cp}");
}

#[test]
#[ignore = "study, about 2 minutes: the re-mapping drift of docs/verification.md"]
fn re_mapping_study() {
    // cargo test --release --test settling re_mapping_study -- --ignored --nocapture
    let ramp = |n: usize| -> Vec<f64> { (1..=n).map(|k| k as f64 / n as f64).collect() };
    for (h, ppc) in [(0.025, 4), (0.0125, 4), (0.00625, 4), (0.0125, 9)] {
        let one = loaded(h, ppc, 0.01, &[1.0]).unwrap().0[0];
        let drifts: Vec<String> = [4, 16, 64]
            .iter()
            .map(|&n| match loaded(h, ppc, 0.01, &ramp(n)) {
                Ok((tip, _)) => format!("{:+.2} %", 100.0 * (tip[n - 1] / one - 1.0)),
                Err(e) => e,
            })
            .collect();
        eprintln!("h = {h}, {ppc} points per cell: ramped in 4 / 16 / 64 steps {drifts:?}");
    }
    let h = 0.0125;
    for gimp in [Domain::Undeformed, Domain::Deforming] {
        let ghost = 0.01;
        let one = loaded_beam(h, 4, ghost, &[1.0], 10e6, Some(gimp)).unwrap().0[0];
        let drifts: Vec<String> = [4, 16, 64]
            .iter()
            .map(|&n| match loaded_beam(h, 4, ghost, &ramp(n), 10e6, Some(gimp)) {
                Ok((tip, _)) => format!("{:+.2} %", 100.0 * (tip[n - 1] / one - 1.0)),
                Err(e) => e,
            })
            .collect();
        eprintln!("h = {h}, {gimp:?} GIMP, ghost penalty {ghost}: ramped in 4 / 16 / 64 steps {drifts:?}");
    }
    let youngs = 100e6;
    let one = loaded_beam(h, 4, 0.01, &[1.0], youngs, None).unwrap().0[0];
    let drifts: Vec<String> = [4, 16, 64]
        .iter()
        .map(|&n| match loaded_beam(h, 4, 0.01, &ramp(n), youngs, None) {
            Ok((tip, _)) => format!("{:+.3} %", 100.0 * (tip[n - 1] / one - 1.0)),
            Err(e) => e,
        })
        .collect();
    eprintln!("h = {h}, E = {youngs:e} Pa (tip {one:.2e} m): ramped in 4 / 16 / 64 steps {drifts:?}");
    for n in [1, 64] {
        let mut lam = ramp(n);
        lam.push(0.0);
        let tip = loaded(h, 4, 0.01, &lam).unwrap().0;
        eprintln!("h = {h}: loaded in {n} steps, unloaded in one: tip {:.2e} m (loaded {:.5} m)", tip[n], tip[n - 1]);
    }
    let (tip, _) = loaded(h, 4, 0.01, &cycles(3)).unwrap();
    let after: Vec<String> = (1..=3).map(|c| format!("{:+.2} %", 100.0 * (tip[16 * c] / tip[0] - 1.0))).collect();
    eprintln!("h = {h}: after 1, 2, 3 load cycles 1 → 1.5 → 0.5 → 1 {after:?}");
}
