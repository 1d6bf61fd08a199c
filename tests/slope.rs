//! The undrained slope of Griffiths & Lane (1999, example 4), cases/slope_undrained.toml: gravity
//! raised quasi-statically until the slope fails; for φ = 0 the factor at failure is the factor
//! of safety, F = 1.448 for λ = c_u2/c_u1 = 1 (a deep circle through the foundation).

use std::path::Path;
use talus::case::{Case, build};
use talus::simulation::Simulation;

#[test]
fn an_undrained_slope_fails_at_its_factor_of_safety() {
    // Mixed u-p quadrilaterals of H/10, the case as shipped. F is read at the knee of the
    // load–displacement curve as scripts/slope_study.sh reads it: the factor ending the first
    // load step over which the largest displacement grows 20× faster with the factor than over
    // the first, elastic one. The study measures it 1.46 on H/10 and on H/20 (+0.8%; the toe
    // circle of λ = 2: 2.10, 2.05, +3.3%, +0.9%), converging from above, so the tolerance is the
    // coarse meshes' largest error with a margin, 5%.
    // And the slope must collapse (no equilibrium found) within 10% beyond its knee.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/slope_undrained.toml");
    let case = Case::load(&path, &[]).unwrap();
    let b = build::<2>(&case).unwrap();
    let mut sim = Simulation::new(b.model, b.particles, b.settings, b.control.step_control());
    let max_u = |s: &Simulation<2>| s.particles.u.iter().map(|u| u[0].hypot(u[1])).fold(0.0, f64::max);
    let (mut curve, mut failed) = (vec![(0.0, 0.0)], false);
    for k in 1..=b.control.end_time as usize {
        if sim.advance_to(k as f64, &mut ()).is_err() {
            failed = true;
            break;
        }
        curve.push((sim.model.gravity_factor.at(sim.time), max_u(&sim)));
    }
    let collapse = sim.model.gravity_factor.at(sim.time);
    let elastic = curve[1].1 / curve[1].0;
    let knee = curve.windows(2).skip(1).find(|w| (w[1].1 - w[0].1) / (w[1].0 - w[0].0) > 20.0 * elastic).map(|w| w[1].0);
    eprintln!("knee at {knee:?}, collapse after {collapse:.4} (failed: {failed}); curve {curve:?}");
    let reference = 1.448;
    let knee = knee.expect("no knee in the load–displacement curve");
    assert!((knee / reference - 1.0).abs() < 0.05, "F = {knee} against {reference}");
    assert!(failed && collapse < 1.10 * knee, "collapse after {collapse} (failed: {failed})");
}
