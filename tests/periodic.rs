//! Periodic boundaries: an infinite elastic layer on a slope, and a block that goes round.
// Index loops mirror the index notation of the mathematics.
#![allow(clippy::needless_range_loop)]

mod common;
use common::*;
use talus::grid::{Diagonal, ElementKind};
use talus::model::{Model, SideCondition};
use talus::particles::Particles;
use talus::step::{Formulation, StepSettings, Stepper, TimeScheme};

/// An elastic layer of depth H = 0.4 m on a rough base (fixed), periodic in x (one period of
/// 0.4 m), under gravity tilted by θ = 20°: returns the top points' displacements (u_x, u_y)
/// and the closed form of the infinite layer, after one quasi-static step.
///
/// Infinite layer, plane strain, small strain: nothing varies with x, so ε_xx = 0 and
/// σ_xy = ρ g sin θ (H − y), σ_yy = −ρ g cos θ (H − y) from equilibrium alone;
/// u_x(H) = ρ g sin θ H² / (2G), u_y(H) = −ρ g cos θ H² / (2 (K + 4G/3)).
fn layer(kind: ElementKind, formulation: Formulation, periodic: bool, h: f64) -> (Vec<[f64; 2]>, [f64; 2]) {
    let (depth, theta, rho): (f64, f64, f64) = (0.4, 20f64.to_radians(), 2000.0);
    let mut mesh = grid([0.0, 0.0], [0.4, 0.5], h, kind, Diagonal::Alternate);
    if periodic {
        mesh.make_periodic(0).unwrap();
    }
    let g = 9.81;
    let mut model = Model::new(mesh, vec![neo_hookean(rho, 1e8, 0.3)], [g * theta.sin(), -g * theta.cos()]);
    constrain(&mut model, &[("bottom", SideCondition::Fixed)]);
    let mut p = Particles::default();
    fill_rectangle(&model, &mut p, [0.0, 0.0], [0.4, depth], h, if kind == ElementKind::Tri3 { 6 } else { 4 }, [0.0; 2]);
    let settings = StepSettings { formulation, scheme: TimeScheme::QuasiStatic, rel_tol: 1e-10, ..Default::default() };
    Stepper::new(settings).step(&model, &mut p, 0.0, 1.0).unwrap();
    let talus::material::Law::NeoHookean(nh) = model.materials[0].law else { unreachable!() };
    let exact = [
        rho * g * theta.sin() * depth * depth / (2.0 * nh.shear),
        -rho * g * theta.cos() * depth * depth / (2.0 * (nh.bulk + 4.0 * nh.shear / 3.0)),
    ];
    // The top row of points, each scaled to the surface by the closed form's depth profile.
    let top = p.x.iter().map(|x| x[1]).fold(0.0, f64::max);
    let at: Vec<[f64; 2]> = (0..p.len())
        .filter(|&i| p.x[i][1] > top - 1e-9 - 1e-4)
        .map(|i| {
            // The closed form at this point's depth, relative to that at the surface.
            let y = p.x[i][1] - p.u[i][1];
            let shape = (depth * y - y * y / 2.0) / (depth * depth / 2.0);
            [p.u[i][0] / shape, p.u[i][1] / shape]
        })
        .collect();
    (at, exact)
}

#[test]
fn an_infinite_layer_on_a_slope_is_one_period_of_the_periodic_grid() {
    // Linear elements interpolate the quadratic profile u(y) ∝ H y − y²/2 with an error of at
    // most (h²/8)|u''| = h²/(4H²) of u(H) (3.9e-3 at h = 0.05 m), falling as h²: the test
    // asserts that bound and an observed order ≥ 1.8 over two meshes. The strain, ρgH/G ≈ 2e-4,
    // adds finite-strain terms of that order. Without the periodic seam the free ends slump
    // and the top moves more than twice the closed form.
    for formulation in [Formulation::Irreducible, Formulation::Mixed] {
        for kind in [ElementKind::Tri3, ElementKind::Quad4] {
            let errors: Vec<f64> = [0.05, 0.025]
                .iter()
                .map(|&h| {
                    let (top, exact) = layer(kind, formulation, true, h);
                    let err = top
                        .iter()
                        .map(|u| ((u[0] - exact[0]) / exact[0]).abs().max(((u[1] - exact[1]) / exact[1]).abs()))
                        .fold(0.0, f64::max);
                    assert!(err < h * h / (4.0 * 0.16) + 2e-4, "{formulation:?} {kind:?} h = {h}: error {err}");
                    err
                })
                .collect();
            let (free, exact) = layer(kind, formulation, false, 0.05);
            let spread = free.iter().map(|u| ((u[0] - exact[0]) / exact[0]).abs()).fold(0.0, f64::max);
            eprintln!(
                "layer {formulation:?} {kind:?}: periodic errors {errors:?} (orders {:.2?}), free-ended {spread:.3e}",
                orders(&errors)
            );
            assert!(orders(&errors)[0] > 1.8, "{formulation:?} {kind:?}: orders {:?}", orders(&errors));
            assert!(spread > 1.0, "free-ended layer: {spread}");
        }
    }
}

/// A block moving uniformly with no gravity through a grid periodic along every axis but the
/// last: after `time` it must be back where it started, as if the grid were endless.
fn round_trip<const D: usize>(kind: ElementKind, formulation: Formulation, transfer: talus::step::Transfer) {
    let h = 0.05;
    let mut mesh = grid([0.0; D], std::array::from_fn(|k| [0.4, 0.4, 0.3][k]), h, kind, Diagonal::Alternate);
    for k in 0..D - 1 {
        mesh.make_periodic(k).unwrap();
    }
    let model = Model::new(mesh, vec![neo_hookean(1000.0, 1e6, 0.3)], [0.0; D]);
    let mut p = Particles::default();
    // Velocities that take the block round once along x and twice along y (3D) in 0.8 s.
    let v: [f64; D] = std::array::from_fn(|k| [0.5, 1.0, 0.0][k] * if k < D - 1 { 1.0 } else { 0.0 });
    fill_box(
        &model,
        &mut p,
        std::array::from_fn(|k| [0.13, 0.07, 0.1][k]),
        std::array::from_fn(|k| [0.32, 0.21, 0.2][k]),
        h / 2.0,
        kind.default_points(),
        v,
    );
    let x0 = p.x.clone();
    let mut st = Stepper::new(StepSettings { formulation, transfer, ..Default::default() });
    for _ in 0..80 {
        st.step(&model, &mut p, 0.0, 0.01).unwrap();
    }
    p.restore_made_order();
    for i in 0..p.len() {
        for c in 0..D {
            // Round-off of 80 increments of 5e-3 m and of the wraps by 0.4 m.
            assert!((p.x[i][c] - x0[i][c]).abs() < 1e-11, "{kind:?} {formulation:?}: point {i} at {:?}, started at {:?}", p.x[i], x0[i]);
            assert!((p.v[i][c] - v[c]).abs() < 1e-12, "{kind:?} velocity {:?}", p.v[i]);
        }
        assert!(p.stress[i].abs().max() < 1e-6, "{kind:?} stress {}", p.stress[i]);
        assert!((p.u[i][0] - 0.4).abs() < 1e-11, "{kind:?} displacement {:?}", p.u[i]);
    }
}

#[test]
fn a_block_goes_round_a_periodic_grid_and_comes_back() {
    use talus::step::Transfer::{Apic, Flip};
    for formulation in [Formulation::Irreducible, Formulation::Mixed] {
        for transfer in [Flip, Apic] {
            round_trip::<2>(ElementKind::Tri3, formulation, transfer);
            round_trip::<2>(ElementKind::Quad4, formulation, transfer);
        }
    }
    round_trip::<3>(ElementKind::Hex8, Formulation::Mixed, Apic);
    round_trip::<3>(ElementKind::Tet4, Formulation::Irreducible, Flip);
}
