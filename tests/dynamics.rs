//! Dynamics: rigid translation and rotation, free axial vibration of a bar (period and energy),
//! determinism — in plane strain and in 3D.
// Index loops mirror the index notation of the mathematics.
#![allow(clippy::needless_range_loop)]

mod common;
use common::*;
use talus::grid::element::quadrature::Placement;
use talus::grid::{Diagonal, Domain, ElementKind};
use talus::model::{Model, SideCondition};
use talus::particles::generate::{BodyShape, seed_points};
use talus::particles::{Affine, Particles};
use talus::step::transfer::angular_momentum;
use talus::step::{Formulation, StepSettings, Stepper, TimeScheme, Transfer};

/// Points per cell for a kind.
fn ppc(kind: ElementKind) -> usize {
    match kind {
        ElementKind::Tri3 => 6,
        ElementKind::Hex8 => 8,
        _ => 4,
    }
}

/// No gravity, no conditions: a uniformly moving body crosses several cells. Partition of
/// unity makes Δu_I = Δt v exactly and ∇Δu = 0 up to round-off, so the velocity must be
/// unchanged to machine precision and the stress stay at round-off level.
fn translate<const D: usize>(kind: ElementKind, formulation: Formulation) {
    let h = 0.1;
    let mesh = grid([0.0; D], std::array::from_fn(|k| [2.0, 1.0, 0.6][k]), h, kind, Diagonal::Alternate);
    let model = Model::new(mesh, vec![neo_hookean(1000.0, 1e6, 0.3)], [0.0; D]);
    let mut p = Particles::default();
    let v: [f64; D] = std::array::from_fn(|k| [3.0, -1.0, 0.5][k]);
    fill_box(
        &model,
        &mut p,
        std::array::from_fn(|k| [0.23, 0.41, 0.12][k]),
        std::array::from_fn(|k| [0.77, 0.83, 0.38][k]),
        h,
        ppc(kind),
        v,
    );
    let x0 = p.x.clone();
    let mut st = Stepper::new(StepSettings { formulation, ..Default::default() });
    let dt = 0.01;
    for _ in 0..30 {
        st.step(&model, &mut p, 0.0, dt).unwrap();
    }
    p.restore_made_order();
    for i in 0..p.len() {
        for c in 0..D {
            assert!((p.v[i][c] - v[c]).abs() < 1e-12, "{kind:?} velocity {:?}", p.v[i]);
            let moved = p.x[i][c] - x0[i][c];
            assert!((moved - 30.0 * dt * v[c]).abs() < 1e-11, "{kind:?} moved {moved} along {c}");
        }
        // Stress of a strain of round-off size: E · 1e-14.
        assert!(p.stress[i].abs().max() < 1e6 * 1e-12, "{kind:?} stress {}", p.stress[i]);
    }
}

#[test]
fn rigid_translation_preserves_velocity_exactly_and_creates_no_stress() {
    for formulation in [Formulation::Irreducible, Formulation::Mixed] {
        for kind in [ElementKind::Tri3, ElementKind::Quad4] {
            translate::<2>(kind, formulation);
        }
    }
}

#[test]
fn rigid_translation_in_3d() {
    for formulation in [Formulation::Irreducible, Formulation::Mixed] {
        for kind in [ElementKind::Tet4, ElementKind::Hex8] {
            translate::<3>(kind, formulation);
        }
    }
}

/// Free axial vibration of a bar fixed at x = 0 (ν = 0: 1D wave speed √(E/ρ), in plane strain
/// and in 3D alike), started in its first mode, v(x) = v₀ sin(πx/2L). Returns (period, exact
/// period, energy history).
fn vibrate_in<const D: usize>(
    kind: ElementKind,
    n_cells: usize,
    steps_per_period: usize,
    periods: usize,
    formulation: Formulation,
) -> (f64, f64, Vec<f64>) {
    let (l, e, rho) = (1.0f64, 1e6f64, 1000.0f64);
    let omega = std::f64::consts::PI / (2.0 * l) * (e / rho).sqrt();
    let t1 = 2.0 * std::f64::consts::PI / omega;
    let h = l / n_cells as f64;
    let mesh = grid([0.0; D], std::array::from_fn(|k| if k == 0 { 1.25 * l } else { 2.0 * h }), h, kind, Diagonal::Right);
    let mut model = Model::new(mesh, vec![neo_hookean(rho, e, 0.0)], [0.0; D]);
    constrain(&mut model, &[("left", SideCondition::Slip), ("bottom", SideCondition::Slip)]);
    if D == 3 {
        constrain(&mut model, &[("front", SideCondition::Slip)]);
    }
    let mut p = Particles::default();
    fill_box(&model, &mut p, [0.0; D], std::array::from_fn(|k| if k == 0 { l } else { 2.0 * h }), h, ppc(kind), [0.0; D]);
    let v0 = 0.01; // m/s: strain amplitude v₀/c ≈ 3e-4, linear regime
    for i in 0..p.len() {
        p.v[i][0] = v0 * (std::f64::consts::PI * p.x[i][0] / (2.0 * l)).sin();
    }
    let tip: Vec<usize> = (0..p.len()).filter(|&i| p.x[i][0] > l - h / 2.0).collect();
    let mut st = Stepper::new(StepSettings { formulation, rel_tol: 1e-10, ..Default::default() });
    let dt = t1 / steps_per_period as f64;
    let energy = |p: &Particles<D>| {
        let e = talus::measure::energy::energies(&model, p, formulation == Formulation::Mixed);
        e.kinetic + e.strain
    };
    let mut energies = vec![energy(&p)];
    let mut u_prev = 0.0;
    let mut crossings = Vec::new();
    for k in 1..=periods * steps_per_period {
        st.step(&model, &mut p, 0.0, dt).unwrap();
        // The tip's points by id (the steps may store the points in another order).
        let index = p.index_by_id();
        let u: f64 = tip.iter().map(|&i| p.u[index[i] as usize][0]).sum::<f64>() / tip.len() as f64;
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

fn vibrate(n_cells: usize, steps_per_period: usize, periods: usize, formulation: Formulation) -> (f64, f64, Vec<f64>) {
    vibrate_in::<2>(ElementKind::Tri3, n_cells, steps_per_period, periods, formulation)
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
fn free_vibration_period_and_energy_in_3d() {
    // The same bar in 3D, on hexahedra and tetrahedra, with the 2D bounds (the 1D mode is the
    // same; the bounds are its discretisation errors).
    for kind in [ElementKind::Hex8, ElementKind::Tet4] {
        for formulation in [Formulation::Irreducible, Formulation::Mixed] {
            let (period, t1, e) = vibrate_in::<3>(kind, 20, 100, 6, formulation);
            let rel = (period - t1) / t1;
            let drift = (e.last().unwrap() - e[0]) / e[0];
            eprintln!("3D {kind:?} {formulation:?}: period {period:.6} s vs {t1:.6} s ({rel:+.3e}); energy drift {drift:+.3e}");
            assert!(rel.abs() < 0.02, "{kind:?}: period error {rel}");
            let kh = std::f64::consts::PI / 2.0 / 20.0;
            assert!(drift.abs() < kh * kh / 4.0, "{kind:?}: energy drift {drift}");
        }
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
    // The seed's triangles, and quads with the GIMP basis (9-node supports).
    for gimp in [None, Some(Domain::Deforming)] {
        same_with_any_thread_count(gimp);
    }
}

fn same_with_any_thread_count(gimp: Option<Domain>) {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let h = 0.02;
            let kind = if gimp.is_some() { ElementKind::Quad4 } else { ElementKind::Tri3 };
            let mut mesh = grid([-0.2, 0.0], [0.2, 0.2], h, kind, Diagonal::Right);
            if let Some(domain) = gimp {
                mesh.use_gimp(domain).unwrap();
            }
            let sand = talus::material::Material {
                name: "sand".into(),
                density: 2200.0,
                law: talus::material::Law::DruckerPrager(talus::material::DruckerPrager::new(200e3, 0.29, 0.633f64.atan(), 0.0, 0.0)),
            };
            let mut model = Model::new(mesh, vec![sand], [0.0, -9.81]);
            constrain(&mut model, &[("bottom", SideCondition::Fixed)]);
            let mut p = Particles::default();
            fill_rectangle(&model, &mut p, [-0.05, 0.0], [0.05, 0.15], h, if gimp.is_some() { 4 } else { 6 }, [0.0, 0.0]);
            let mut st = Stepper::new(StepSettings { formulation: Formulation::Mixed, scheme: TimeScheme::Newmark, ..Default::default() });
            for _ in 0..20 {
                st.step(&model, &mut p, 0.0, 2e-3).unwrap();
            }
            (p.x, p.stress)
        })
    };
    let (x1, s1) = run(1);
    let (x2, s2) = run(2);
    let (x3, s3) = run(3);
    assert!(x1 == x2 && x1 == x3, "{gimp:?}: positions differ with the thread count");
    assert!(s1 == s2 && s1 == s3, "{gimp:?}: stresses differ with the thread count");
}

/// A stiff square (2D) or square prism (3D, in plane strain between slip planes) spinning about the z axis through its centre, no gravity, for a quarter turn:
/// returns (largest position error / half-side, relative change of the angular momentum,
/// largest |J − 1|).
fn spin<const D: usize>(kind: ElementKind, formulation: Formulation, steps: usize) -> (f64, f64, f64) {
    let h = 0.05;
    let mesh = grid([0.0; D], std::array::from_fn(|k| [0.6, 0.6, 0.3][k]), h, kind, Diagonal::Alternate);
    // c = √(E/ρ) = 100 m/s; the centrifugal strain ρ ω² a² / E ≈ 8e-6 is negligible.
    let mut model = Model::new(mesh, vec![neo_hookean(1000.0, 1e7, 0.3)], [0.0; D]);
    // In 3D the cube fills the grid's height between slip planes: plane strain, as in 2D.
    if D == 3 {
        constrain(&mut model, &[("bottom", SideCondition::Slip), ("top", SideCondition::Slip)]);
    }
    let mut p = Particles::default();
    let (c, a, omega) = ([0.3, 0.3, 0.15], 0.1, 2.0);
    fill_box(
        &model,
        &mut p,
        std::array::from_fn(|k| [0.2, 0.2, 0.0][k]),
        std::array::from_fn(|k| [0.4, 0.4, 0.3][k]),
        h / 2.0,
        ppc(kind),
        [0.0; D],
    );
    for i in 0..p.len() {
        p.v[i][0] = -omega * (p.x[i][1] - c[1]);
        p.v[i][1] = omega * (p.x[i][0] - c[0]);
    }
    let lz = |p: &Particles<D>| -> f64 {
        (0..p.len()).map(|i| p.mass[i] * ((p.x[i][0] - c[0]) * p.v[i][1] - (p.x[i][1] - c[1]) * p.v[i][0])).sum()
    };
    let (x0, l0) = (p.x.clone(), lz(&p));
    let turn = std::f64::consts::FRAC_PI_2 / omega;
    let dt = turn / steps as f64;
    // A direct solver, so that 2D and 3D differ only by the round-off of their factorisations.
    let settings =
        StepSettings { formulation, rel_tol: 1e-10, linear_solver: talus::linalg::LinearSolverKind::Direct, ..Default::default() };
    let mut st = Stepper::new(settings);
    for _ in 0..steps {
        st.step(&model, &mut p, 0.0, dt).unwrap();
    }
    p.restore_made_order();
    let mut err: f64 = 0.0;
    for i in 0..p.len() {
        // A quarter turn about z: (x, y) − c → (−(y − c_y), x − c_x).
        let mut exact = x0[i];
        exact[0] = c[0] - (x0[i][1] - c[1]);
        exact[1] = c[1] + (x0[i][0] - c[0]);
        err = err.max(talus::math::dim::distance(&p.x[i], &exact) / a);
    }
    let jmax = p.f.iter().map(|f| (f.determinant() - 1.0).abs()).fold(0.0, f64::max);
    (err, (lz(&p) - l0) / l0, jmax)
}

#[test]
fn rigid_rotation_in_3d() {
    // A rotation about z is uniform along z, so the hexahedral run must be the quadrilateral run
    // extruded: the same numbers to round-off (the dimension-generic core adds nothing in z).
    // The rotation itself is not exact: the FLIP-type transfer on a linear basis loses angular
    // momentum at the partly filled cells of the body's edges (measured −5.4%, −5.5%, −5.7% at
    // 40, 80, 160 steps per quarter turn: a spatial error, not a time-step one), the known
    // defect that the affine transfer removes (a_spinning_disc_keeps_its_angular_momentum…). Bounds: the measured loss with
    // a margin of 2×, and |J − 1| at the centrifugal strain's order (8e-6 → 1e-4): a rigid
    // rotation is volume-preserving whatever the transfer does.
    for formulation in [Formulation::Irreducible, Formulation::Mixed] {
        let (e2, dl2, j2) = spin::<2>(ElementKind::Quad4, formulation, 40);
        let (e3, dl3, j3) = spin::<3>(ElementKind::Hex8, formulation, 40);
        eprintln!("rotation {formulation:?}: Q4 error {e2:.3e} ΔL/L {dl2:+.3e} |J−1| {j2:.1e}; H8 {e3:.3e} {dl3:+.3e} {j3:.1e}");
        // Newton stops at 1e-10 of the force scale in both: the answers agree to ~1e-8.
        assert!((e2 - e3).abs() < 1e-8 && (dl2 - dl3).abs() < 1e-8, "3D differs from 2D: {e2} {e3}, {dl2} {dl3}");
        assert!(dl3 < 0.0 && dl3.abs() < 0.11, "angular momentum change {dl3}");
        assert!(j3 < 1e-4, "|J − 1| = {j3}");
        let (_, dlt, jt) = spin::<3>(ElementKind::Tet4, formulation, 40);
        assert!(dlt.abs() < 0.25 && jt < 1e-4, "Tet4: ΔL/L {dlt}, |J − 1| {jt}");
    }
}

/// A stiff disc (radius 0.15 m, three cells) spinning at ω = 2 rad/s about its centre, which
/// sits off the grid's nodes, no gravity, for one revolution in `steps` steps — in 3D a disc
/// two cells thick between slip planes (plane strain, as in 2D): returns the relative change of
/// the angular momentum about z (the points' own plus, under the affine transfer, their affine
/// fields') and of the kinetic energy of the points' velocities.
fn spin_disc<const D: usize>(kind: ElementKind, formulation: Formulation, transfer: Transfer, pic: f64, steps: usize) -> (f64, f64) {
    spin_disc_on::<D>(kind, None, formulation, transfer, pic, steps)
}

/// [`spin_disc`] with the GIMP basis when `gimp` names a domain rule (points at sub-cell
/// centres).
fn spin_disc_on<const D: usize>(
    kind: ElementKind,
    gimp: Option<Domain>,
    formulation: Formulation,
    transfer: Transfer,
    pic: f64,
    steps: usize,
) -> (f64, f64) {
    let h = 0.05;
    let mut mesh = grid([0.0; D], std::array::from_fn(|k| [0.6, 0.6, 0.1][k]), h, kind, Diagonal::Alternate);
    if let Some(domain) = gimp {
        mesh.use_gimp(domain).unwrap();
    }
    let mut model = Model::new(mesh, vec![neo_hookean(1000.0, 1e7, 0.3)], [0.0; D]);
    if D == 3 {
        constrain(&mut model, &[("bottom", SideCondition::Slip), ("top", SideCondition::Slip)]);
    }
    let (c, r, omega): ([f64; D], f64, f64) = (std::array::from_fn(|k| [0.31, 0.29, 0.05][k]), 0.15, 2.0);
    let (lo, hi) =
        (std::array::from_fn(|k| if k < 2 { c[k] - r } else { 0.0 }), std::array::from_fn(|k| if k < 2 { c[k] + r } else { 0.1 }));
    let seeds = seed_points(
        &BodyShape::Box { min: lo, max: hi },
        h / 2.0,
        ppc(kind),
        kind,
        Diagonal::Alternate,
        if gimp.is_some() { Placement::Uniform } else { Placement::Gauss },
    )
    .unwrap()
    .into_iter()
    .filter(|s| (s.x[0] - c[0]).hypot(s.x[1] - c[1]) < r)
    .collect::<Vec<_>>();
    let mut p = Particles::default();
    p.add_body(&seeds, 1000.0, [0.0; D], 0, 0);
    let w2 = omega * omega;
    for i in 0..p.len() {
        let r = [p.x[i][0] - c[0], p.x[i][1] - c[1]];
        p.v[i][0] = -omega * r[1];
        p.v[i][1] = omega * r[0];
        // The centripetal acceleration, so that the disc starts in its steady rotation.
        p.a[i][0] = -w2 * r[0];
        p.a[i][1] = -w2 * r[1];
    }
    if transfer == Transfer::Apic {
        let mut aff = Affine::<D>::default();
        (aff.v[0][1], aff.v[1][0], aff.a[0][0], aff.a[1][1]) = (-omega, omega, -w2, -w2);
        p.affine = vec![aff; p.len()];
    }
    let kinetic = |p: &Particles<D>| -> f64 { (0..p.len()).map(|i| 0.5 * p.mass[i] * p.v[i].iter().map(|v| v * v).sum::<f64>()).sum() };
    let (l0, k0) = (angular_momentum(&model.mesh, &p, c)[2], kinetic(&p));
    let dt = std::f64::consts::TAU / omega / steps as f64;
    // Full Newton: the adaptive reuse of the tangent stalls above this tolerance on the
    // triangles under FLIP (issue #13).
    let settings = StepSettings {
        formulation,
        transfer,
        pic_fraction: pic,
        rel_tol: 1e-10,
        reuse_tangent: false,
        linear_solver: talus::linalg::LinearSolverKind::Direct,
        ..Default::default()
    };
    let mut st = Stepper::new(settings);
    for n in 0..steps {
        if let Err(e) = st.step(&model, &mut p, 0.0, dt) {
            panic!("{kind:?} {formulation:?} {transfer:?} λ = {pic}, step {n} of {steps}: {e}");
        }
    }
    // The disc's centre does not move (zero linear momentum), so L about c stays L about it.
    ((angular_momentum(&model.mesh, &p, c)[2] - l0) / l0, (kinetic(&p) - k0) / k0)
}

#[test]
fn a_spinning_disc_keeps_its_angular_momentum_under_the_affine_transfer() {
    // One revolution in 160 steps (ωΔt = 0.039), full Newton to 1e-10 of the force scale.
    // APIC: the transfers conserve L exactly on simplices, nearly on quadrilaterals
    // (src/step/transfer.rs); what is left is the time integrator's and Newton's error, measured
    // 7e-8 to 1.0e-6 here (1e-7 to 1.4e-6 at 320 steps, 1.9e-4 at 80): bound 1e-5. The points'
    // kinetic energy leaves out the affine fields' share, which changes as the points cross
    // cells (measured 3e-6 to 5e-6): bound 1e-4. FLIP loses 15% (triangles) and 6.7%
    // (quadrilaterals) at 80, 160 and 320 steps alike — a spatial error of the projection at
    // the disc's partly filled rim cells; PIC stops the disc (−99.8% after 80 steps).
    let steps = 160;
    for formulation in [Formulation::Irreducible, Formulation::Mixed] {
        for kind in [ElementKind::Tri3, ElementKind::Quad4] {
            let (dl, dk) = spin_disc::<2>(kind, formulation, Transfer::Apic, 0.0, steps);
            eprintln!("disc {formulation:?} {kind:?}: APIC ΔL/L {dl:+.3e} ΔK/K {dk:+.3e}");
            assert!(dl.abs() < 1e-5 && dk.abs() < 1e-4, "APIC {formulation:?} {kind:?}: ΔL/L {dl}, ΔK/K {dk}");
        }
    }
    for kind in [ElementKind::Tri3, ElementKind::Quad4] {
        let (flip, _) = spin_disc::<2>(kind, Formulation::Irreducible, Transfer::Flip, 0.0, steps);
        let (pic, _) = spin_disc::<2>(kind, Formulation::Irreducible, Transfer::Flip, 1.0, steps);
        eprintln!("disc {kind:?}: FLIP ΔL/L {flip:+.3e}, PIC {pic:+.3e}");
        // The two references the affine transfer is measured against: both lose, FLIP percents
        // (bound: half the measured loss), PIC nearly all of it.
        assert!(flip < -0.03, "FLIP {kind:?}: ΔL/L {flip}");
        assert!(pic < -0.9, "PIC {kind:?}: ΔL/L {pic}");
    }
}

#[test]
fn a_spinning_disc_on_gimp_keeps_its_angular_momentum_under_the_affine_transfer() {
    // The same revolution on the GIMP basis (uGIMP and cpGIMP, points at sub-cell centres):
    // APIC keeps L to the 2D test's bound (measured 6e-8 to 2e-7); FLIP loses as on the linear
    // basis (measured 7.0%, against 6.7% on Q4): its loss is the projection's at the disc's
    // partly filled rim, which a smoother basis does not remove. Bound: half the loss.
    for gimp in [Domain::Undeformed, Domain::Deforming] {
        for formulation in [Formulation::Irreducible, Formulation::Mixed] {
            let (dl, dk) = spin_disc_on::<2>(ElementKind::Quad4, Some(gimp), formulation, Transfer::Apic, 0.0, 160);
            eprintln!("disc {gimp:?} {formulation:?}: APIC ΔL/L {dl:+.3e} ΔK/K {dk:+.3e}");
            assert!(dl.abs() < 1e-5 && dk.abs() < 1e-4, "APIC {gimp:?} {formulation:?}: ΔL/L {dl}, ΔK/K {dk}");
        }
        let (flip, _) = spin_disc_on::<2>(ElementKind::Quad4, Some(gimp), Formulation::Irreducible, Transfer::Flip, 0.0, 160);
        eprintln!("disc {gimp:?}: FLIP ΔL/L {flip:+.3e}");
        assert!(flip < -0.03, "FLIP {gimp:?}: ΔL/L {flip}");
    }
}

#[test]
fn the_affine_transfer_in_3d() {
    // The disc between slip planes is uniform along z: the hexahedral run must be the
    // quadrilateral run extruded (Newton stops at 1e-10 of the force scale in both: ~1e-8).
    // Tetrahedra: the bound of the 2D test (transfers exact on simplices).
    for formulation in [Formulation::Irreducible, Formulation::Mixed] {
        let (q, _) = spin_disc::<2>(ElementKind::Quad4, formulation, Transfer::Apic, 0.0, 160);
        let (hx, _) = spin_disc::<3>(ElementKind::Hex8, formulation, Transfer::Apic, 0.0, 160);
        eprintln!("disc 3D {formulation:?}: ΔL/L Q4 {q:+.3e} H8 {hx:+.3e}");
        assert!((q - hx).abs() < 1e-8, "H8 {hx} vs Q4 {q}");
    }
    let (t, _) = spin_disc::<3>(ElementKind::Tet4, Formulation::Mixed, Transfer::Apic, 0.0, 160);
    eprintln!("disc 3D Mixed: ΔL/L T4 {t:+.3e}");
    assert!(t.abs() < 1e-5, "T4 {t}");
}
