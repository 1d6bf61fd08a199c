//! Geostatic initial stress from `[initial_stress] k0`: a layered ground confined sideways
//! starts in equilibrium with gravity, so it stays at rest and keeps its stress, whatever K0;
//! without it the same ground settles. A gravity stage solves the same state (ν/(1−ν) for the
//! elastic layer) and the run from it stays still. Errors name the key and the value.
#![allow(clippy::needless_range_loop)]

mod common;
use common::{LAYERED_GROUND, layered_overburden, simulation};
use std::path::Path;
use talus::case::{Case, build};

/// Two layers filling a 1 m wide grid with smooth sides and a fixed base: elastic clay
/// (0–0.6 m, 2000 kg/m³) under cohesionless Drucker-Prager sand (0.6–1.0 m, 1600 kg/m³).
fn ground(element: &str, formulation: &str, k0: &str) -> String {
    format!(
        r#"
[grid]
min = [0.0, 0.0]
max = [1.0, 1.2]
cell_size = 0.1
element = "{element}"

{LAYERED_GROUND}
[[bodies]]
shape = "rectangle"
material = "clay"
min = [0.0, 0.0]
max = [1.0, 0.6]

[[bodies]]
shape = "rectangle"
material = "sand"
min = [0.0, 0.6]
max = [1.0, 1.0]

{k0}

[solver]
formulation = "{formulation}"
dt = 2e-3
end_time = 0.04
rel_tol = 1e-10
"#
    )
}

/// Largest |u| after 20 dynamic steps, and the scale of the settlement without initial stress:
/// ρ g H² / (2M) with the clay's constrained modulus M = E(1−ν)/((1+ν)(1−2ν)) and H = 1.
fn settle(text: &str) -> (f64, f64, talus::simulation::Simulation<2>) {
    let mut sim = simulation::<2>(text);
    sim.advance_to(0.04, &mut ()).unwrap();
    let u = sim.particles.u.iter().map(|u| u[0].hypot(u[1])).fold(0.0, f64::max);
    let m = 2e6 * 0.7 / (1.3 * 0.4);
    (u, 2000.0 * 9.81 / (2.0 * m), sim)
}

#[test]
fn a_k0_ground_starts_in_equilibrium_and_stays_at_rest() {
    // The points sit at the Gauss points of the grid's cells (the layers are whole cells), so the
    // discrete internal force of the exact (linear in y) stress is its exact integral, which
    // balances the exact integral of the weight: the residual at u = 0 is round-off and the ground
    // must not move (1e-9 of the settlement scale, far below the 1e-10 Newton tolerance times it).
    // Any K0 does so (nothing varies sideways): 0.5 (Jaky's 1 − sin 30°) and 0.8.
    for k0 in ["0.5", "{ clay = 0.8, sand = 0.5 }"] {
        let (u, scale, sim) = settle(&ground("quad", "irreducible", &format!("[initial_stress]\nk0 = {k0}")));
        eprintln!("k0 = {k0}: max |u| {u:.3e} m against the settlement scale {scale:.3e} m");
        assert!(u < 1e-9 * scale, "k0 = {k0}: max |u| = {u:e} m");
        // The stress is the overburden, to the same round-off.
        let p = &sim.particles;
        for i in 0..p.len() {
            let (y, s) = (p.x[i][1], p.stress[i]);
            let kx = if k0 == "0.5" || y > 0.6 { 0.5 } else { 0.8 };
            let sv = layered_overburden(y);
            assert!((s[(1, 1)] + sv).abs() < 1e-9 * layered_overburden(0.0), "y = {y}: σyy = {} vs −{sv}", s[(1, 1)]);
            assert!((s[(0, 0)] + kx * sv).abs() < 1e-9 * layered_overburden(0.0), "y = {y}: σxx = {}", s[(0, 0)]);
            assert!((s[(2, 2)] + kx * sv).abs() < 1e-9 * layered_overburden(0.0), "y = {y}: σzz = {}", s[(2, 2)]);
        }
    }
    // Without it the same ground settles by the order of the scale (the test can fail).
    let (u, scale, _) = settle(&ground("quad", "irreducible", ""));
    eprintln!("no initial stress: max |u| {u:.3e} m, scale {scale:.3e} m");
    assert!(u > 0.3 * scale, "{u} vs {scale}");
}

#[test]
fn a_k0_ground_stays_at_rest_on_triangles_and_in_the_mixed_formulation() {
    // Triangles: the default rule is exact for the linear stress and the weight too: round-off.
    let (u, scale, _) = settle(&ground("triangle", "irreducible", "[initial_stress]\nk0 = 0.5"));
    eprintln!("triangles: max |u| {u:.3e} m, scale {scale:.3e} m");
    assert!(u < 1e-9 * scale, "{u:e}");
    // Mixed: the nodal pressure solves for the linear K θ field, which linear elements hold
    // exactly, but the PPP stabilization penalises its variation within each cell. Without it the
    // ground stays at rest to round-off; with it, it moves by an amount proportional to the
    // stabilization factor (measured: 3.1e-6, 2.8e-5, 2.3e-4 m on quads for 0.1, 1, 10) — the
    // consistency error of the PPP term, small against the settlement at the default 1.
    for element in ["quad", "triangle"] {
        let mixed = |stab: f64| {
            let text = ground(element, "mixed", "[initial_stress]\nk0 = 0.5");
            settle(&text.replace("rel_tol = 1e-10", &format!("rel_tol = 1e-10\nstabilization = {stab}")))
        };
        let (u0, scale, _) = mixed(0.0);
        let (u1, _, _) = mixed(0.1);
        let (u2, _, _) = mixed(1.0);
        eprintln!("mixed {element}: max |u| {u0:.3e} / {u1:.3e} / {u2:.3e} m at stabilization 0 / 0.1 / 1, scale {scale:.3e} m");
        assert!(u0 < 1e-9 * scale, "{element}: {u0:e}");
        // Proportional to first order; the term also stiffens the pressure block, so the growth is
        // somewhat less than tenfold (u ∝ s/(1 + c s); measured 9.2): between 8 and 10.
        assert!(u2 / u1 > 8.0 && u2 / u1 < 10.0 + 1e-6, "{element}: {u1:e} → {u2:e}");
        assert!(u2 < 2e-2 * scale, "{element}: {u2:e}");
    }
}

fn error_of(text: &str) -> String {
    let case = Case::from_str(text, Path::new("ground.toml"), &[]).unwrap();
    match build::<2>(&case) {
        Ok(_) => panic!("built"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_initial_stress_names_key_and_value() {
    // A K0 far below the active limit puts the sand outside its cone: the error says where and
    // gives the smallest admissible K0 (between Rankine's active 1/3 of Mohr-Coulomb at 30° and 1).
    let e = error_of(&ground("quad", "irreducible", "[initial_stress]\nk0 = 0.1"));
    assert!(e.contains("initial_stress.k0 (sand) = 0.1") && e.contains("outside the yield surface"), "{e}");
    let k: f64 = e.rsplit("≈ ").next().unwrap().trim().parse().unwrap();
    assert!(k > 0.1 && k < 1.0, "{e}");
    // That K0 is accepted (bisection to 1e-4 from the admissible side).
    let text = ground("quad", "irreducible", &format!("[initial_stress]\nk0 = {{ clay = 0.1, sand = {k} }}"));
    let case = Case::from_str(&text, Path::new("ground.toml"), &[]).unwrap();
    assert!(build::<2>(&case).is_ok());
    let e = error_of(&ground("quad", "irreducible", "[initial_stress]\nk0 = { clay = 0.5 }"));
    assert!(e.contains("initial_stress.k0") && e.contains("no K0 for material \"sand\""), "{e}");
    let e = error_of(&ground("quad", "irreducible", "[initial_stress]\nk0 = { clay = 0.5, sand = 0.5, silt = 0.5 }"));
    assert!(e.contains("\"silt\"") && e.contains("no such material"), "{e}");
    let e = error_of(&ground("quad", "irreducible", "[initial_stress]\nk0 = -0.5"));
    assert!(e.contains("initial_stress.k0 (clay) = -0.5") && e.contains("positive"), "{e}");
    let e = error_of(&ground("quad", "irreducible", "[loads]\ngravity = [1.0, -9.81]\n[initial_stress]\nk0 = 0.5"));
    assert!(e.contains("gravity along one axis"), "{e}");
    let e = error_of(&ground("quad", "irreducible", "[loads]\ngravity_factor = { ramp = 1.0 }\n[initial_stress]\nk0 = 0.5"));
    assert!(e.contains("initial_stress.k0 = 0.5") && e.contains("zero at t = 0"), "{e}");
    let e = error_of(&ground("quad", "irreducible", "[initial_stress]\nk0 = 0.5\ngravity_steps = 2"));
    assert!(e.contains("initial_stress.k0 = 0.5") && e.contains("not both"), "{e}");
    let e = error_of(&ground("quad", "irreducible", "[initial_stress]\ngravity_steps = 0"));
    assert!(e.contains("initial_stress.gravity_steps = 0"), "{e}");
    let e = error_of(&ground("quad", "irreducible", "[initial_stress]\n"));
    assert!(e.contains("initial_stress") && e.contains("gravity_steps"), "{e}");
}

#[test]
fn a_gravity_stage_solves_the_ground_s_own_stress() {
    // The stage settles the ground quasi-statically and makes that the reference: the dynamic
    // run then starts from u = v = 0 in equilibrium. Laterally confined elastic clay carries
    // σ_xx = ν/(1−ν) σ_yy (0.4286) and σ_yy = the overburden of the point's original height.
    // Bounds: linear elements make the strain constant over each cell, so in one load step a
    // point's σ_yy is its cell's mean, off the linear field by ρ g h/(2√3) at the Gauss rows
    // (measured: exactly that, 566.4 Pa); in more steps the points carry the stress of earlier
    // steps across the distance u they move within their cells: up to ρ g u more.
    let scale = 2000.0 * 9.81 / (2.0 * (2e6 * 0.7 / (1.3 * 0.4)));
    for steps in [1usize, 2] {
        let text = ground("quad", "irreducible", &format!("[initial_stress]\ngravity_steps = {steps}"));
        let case = Case::from_str(&text, Path::new("ground.toml"), &[]).unwrap();
        let b = build::<2>(&case).unwrap();
        assert_eq!(b.gravity_stage, Some(steps));
        let y0: Vec<f64> = b.particles.x.iter().map(|x| x[1]).collect();
        let mut p = b.particles;
        let r = talus::gravity_stage::settle(&b.model, &mut p, &b.settings, steps, 5, &mut ()).unwrap();
        // Each point against its own start (the steps may store the points in another order).
        p.restore_made_order();
        eprintln!("stage of {steps}: {r:?}, settlement scale {scale:.3e} m");
        assert_eq!(r.steps, steps as u64);
        assert!(r.max_displacement > 0.3 * scale && r.max_displacement < 3.0 * scale, "{r:?}");
        assert!(p.u.iter().chain(&p.v).all(|u| u == &[0.0, 0.0]) && p.f.iter().all(|f| f == &talus::math::tensor::eye()));
        let remap = if steps == 1 { 0.0 } else { r.max_displacement };
        let bound = 2000.0 * 9.81 * (0.1 / (2.0 * 3f64.sqrt()) + remap);
        let (mut worst_v, mut worst_ratio) = (0.0f64, 0.0f64);
        for i in 0..p.len() {
            let s = p.stress[i];
            worst_v = worst_v.max((s[(1, 1)] + layered_overburden(y0[i])).abs());
            if y0[i] < 0.6 {
                worst_ratio = worst_ratio.max((s[(0, 0)] / s[(1, 1)] - 0.3 / 0.7).abs());
            }
        }
        eprintln!("σ_yy off the overburden by {worst_v:.1} Pa (bound {bound:.1}); clay σxx/σyy off ν/(1−ν) by {worst_ratio:.2e}");
        // 1e-3 beyond the bound for finite strain (strains ≈ 7e-3 change σ by O(ε²) here).
        assert!(worst_v < 1.001 * bound, "{worst_v}");
        // Finite strain: the ratio is linear-elastic to O(strain) = 7e-3.
        assert!(worst_ratio < 7e-3, "{worst_ratio}");
        // The dynamic run from there stays nearly still: what moves it is the re-mapping of the
        // settled points onto the reset grid (O(strain) of the settlement).
        let mut sim = talus::simulation::Simulation::new(b.model, p, b.settings, b.control.step_control());
        sim.advance_to(0.04, &mut ()).unwrap();
        let u = sim.particles.u.iter().map(|u| u[0].hypot(u[1])).fold(0.0, f64::max);
        eprintln!("dynamic after the stage: max |u| {u:.3e} m");
        assert!(u < 7e-3 * scale, "{u:e}");
    }
}
