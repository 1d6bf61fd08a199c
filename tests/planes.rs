//! Rigid slip planes of any orientation (`[[boundary.planes]]`): a block released on an
//! inclined plane slides with the acceleration g sin θ, and a plane along a grid side is that
//! side's `slip`.

mod common;
use common::simulation;

/// A 0.3 × 0.1 m elastic block resting on a plane through (0, 0.9) descending at θ to the right,
/// released at rest, on quads of `h`, to T = 0.3 s at Δt = 1e-3 s.
fn incline(theta_deg: f64, h: f64) -> String {
    let th = theta_deg.to_radians();
    let t = [th.cos(), -th.sin()];
    let n = [th.sin(), th.cos()];
    let at = |s: f64, d: f64| [s * t[0] + d * n[0], 0.9 + s * t[1] + d * n[1]];
    let v: Vec<String> =
        [at(0.2, 0.0), at(0.5, 0.0), at(0.5, 0.1), at(0.2, 0.1)].iter().map(|p| format!("[{:.15}, {:.15}]", p[0], p[1])).collect();
    format!(
        r#"
[grid]
min = [0.0, 0.0]
max = [2.0, 1.2]
cell_size = {h}
element = "quad"

[[boundary.planes]]
point = [0.0, 0.9]
normal = [{:.15}, {:.15}]

[materials.rubber]
model = "neo_hookean"
density = 1000.0
youngs_modulus = 1e6
poisson_ratio = 0.3

[[bodies]]
name = "block"
shape = "polygon"
material = "rubber"
vertices = [{}]

[solver]
dt = 1e-3
end_time = 0.3
"#,
        n[0],
        n[1],
        v.join(", ")
    )
}

#[test]
fn a_block_slides_down_a_smooth_inclined_plane_at_g_sin_theta() {
    // The plane's forces are normal to it, so the block's centre of mass moves along the plane
    // as a free particle under g sin θ, whatever its elastic oscillation: ½ g sin θ T² exactly
    // up to the penalty's normal slack (1e-6 of a step's motion) and Newmark's (exact for a
    // constant acceleration). The grid does not align with the plane (its nodes behind the plane
    // form a staircase), which must not add friction: held to 0.1%. Normal to the plane the
    // centre of mass sinks by the block's elastic settlement, ρ g cos θ (1 − ν²) H²/(3E) = 2.8e-5 m
    // at 20° statically, grown by the linear basis' re-mapping drift as the points cross cells
    // (docs/verification.md, settling): measured 9×, 13× (35°) and 8× (h = 0.025 m), and
    // proportional to 1/E (E × 10: 2.7e-5 m at 20°) — held to 15×.
    for (theta, h) in [(20.0f64, 0.05), (35.0, 0.05), (20.0, 0.025)] {
        let th: f64 = theta.to_radians();
        let mut sim = simulation::<2>(&incline(theta, h));
        sim.advance_to(0.3, &mut ()).unwrap();
        let ps = &sim.particles;
        let m: f64 = ps.mass.iter().sum();
        let cm = |k: usize| (0..ps.len()).map(|i| ps.mass[i] * ps.u[i][k]).sum::<f64>() / m;
        let (ux, uy) = (cm(0), cm(1));
        let along = ux * th.cos() - uy * th.sin();
        let normal = ux * th.sin() + uy * th.cos();
        // Newmark (γ = ½, β = ¼) from rest with a₀ = 0, then a constant: u(t) = ½ a t (t − Δt) + ¼ a Δt².
        let (a, t, dt) = (9.81 * th.sin(), 0.3, 1e-3);
        let expected = 0.5 * a * t * (t - dt) + 0.25 * a * dt * dt;
        let vm = |k: usize| (0..ps.len()).map(|i| ps.mass[i] * ps.v[i][k]).sum::<f64>() / m;
        let v_along = vm(0) * th.cos() - vm(1) * th.sin();
        eprintln!("θ = {theta}°: mean velocity along {v_along:.6} (expected {:.6}); points {}", a * (t - 0.5 * dt), ps.len());
        eprintln!("θ = {theta}°, h = {h}: centre of mass along the plane {along:.6} m (expected {expected:.6}), normal {normal:.3e} m");
        assert!((along / expected - 1.0).abs() < 1e-4, "θ = {theta}: {along} against {expected}");
        let settlement = 1000.0 * 9.81 * th.cos() * (1.0 - 0.09) * 0.01 / 3e6;
        assert!(normal < 0.0 && normal.abs() < 15.0 * settlement, "θ = {theta}: normal motion {normal} against {settlement}");
    }
}

/// A block thrown along the grid's floor: held by `bottom = "slip"`, or by a plane through the
/// floor with the bottom free.
fn thrown<const D: usize>(plane: bool) -> String {
    let (grid, body, normal, point, velocity) = if D == 2 {
        (
            "min = [0.0, 0.0]\nmax = [1.0, 0.5]\ncell_size = 0.05",
            "min = [0.1, 0.0]\nmax = [0.4, 0.1]",
            "[0.0, 1.0]",
            "[0.0, 0.0]",
            "[1.0, 0.0]",
        )
    } else {
        (
            "min = [0.0, 0.0, 0.0]\nmax = [1.0, 0.4, 0.5]\ncell_size = 0.1",
            "min = [0.1, 0.1, 0.0]\nmax = [0.4, 0.3, 0.1]",
            "[0.0, 0.0, 1.0]",
            "[0.0, 0.0, 0.0]",
            "[1.0, 0.5, 0.0]",
        )
    };
    let element = if D == 2 { "quad" } else { "hexahedron" };
    let held =
        if plane { format!("[[boundary.planes]]\npoint = {point}\nnormal = {normal}") } else { "[boundary]\nbottom = \"slip\"".into() };
    format!(
        r#"
[grid]
{grid}
element = "{element}"

{held}

[materials.rubber]
model = "neo_hookean"
density = 1000.0
youngs_modulus = 1e6
poisson_ratio = 0.3

[[bodies]]
shape = "box"
material = "rubber"
{body}
velocity = {velocity}

[solver]
dt = 2e-3
end_time = 0.1
rel_tol = 1e-10
"#
    )
}

#[test]
fn a_plane_along_the_floor_is_the_floor_s_slip_in_2d_and_3d() {
    // Through the floor's nodes, the plane holds the same components the side's slip removes from
    // the equations; it does so by a penalty 1e6 × the nodes' diagonal, so the runs agree to
    // ~1e-6 of the motion (round-off in the penalised system; held to 1e-5).
    fn check<const D: usize>() {
        let mut a = simulation::<D>(&thrown::<D>(false));
        let mut b = simulation::<D>(&thrown::<D>(true));
        a.advance_to(0.1, &mut ()).unwrap();
        b.advance_to(0.1, &mut ()).unwrap();
        let (pa, pb) = (&a.particles, &b.particles);
        let scale = pa.u.iter().flat_map(|u| u.iter()).fold(0.0f64, |m, v| m.max(v.abs()));
        let diff = pa.u.iter().zip(&pb.u).flat_map(|(x, y)| (0..D).map(move |k| (x[k] - y[k]).abs())).fold(0.0, f64::max);
        eprintln!("{D}D: largest displacement {scale:.4e} m, plane against slip {diff:.3e} m");
        assert!(diff < 1e-5 * scale, "{D}D: {diff} against {scale}");
    }
    check::<2>();
    check::<3>();
}

#[test]
fn two_planes_carry_a_resting_block_s_weight_by_their_normals() {
    // The 20° block of `incline` stopped by a second plane across the slope at its upper end
    // (normal down the slope), one quasi-static step under its weight. Each plane's force on
    // the material lies along its own normal and together they balance the weight (global
    // equilibrium, Newton to 1e-10), so the force of the block on the incline is m g cos θ
    // along −n and on the stop m g sin θ along the slope, to 1e-8 of m g.
    let th = 20f64.to_radians();
    let (n, t) = ([th.sin(), th.cos()], [th.cos(), -th.sin()]);
    let stop = format!(
        "[[boundary.planes]]\npoint = [{:.15}, {:.15}]\nnormal = [{:.15}, {:.15}]\n\n[materials.rubber]",
        0.2 * t[0],
        0.9 + 0.2 * t[1],
        t[0],
        t[1]
    );
    let text = incline(20.0, 0.05)
        .replacen("[materials.rubber]", &stop, 1)
        .replace("dt = 1e-3\nend_time = 0.3", "time_scheme = \"quasi_static\"\ndt = 1.0\nend_time = 1.0\nrel_tol = 1e-10");
    let mut sim = simulation::<2>(&text);
    sim.advance_to(1.0, &mut ()).unwrap();
    let weight = sim.particles.total_mass() * 9.81;
    let f = sim.stepper.plane_forces();
    eprintln!("incline {:?}, stop {:?}, weight {weight:.4} N/m", f[0], f[1]);
    for k in 0..2 {
        assert!((f[0][k] + weight * th.cos() * n[k]).abs() < 1e-8 * weight, "incline: {:?}", f[0]);
        assert!((f[1][k] - weight * th.sin() * t[k]).abs() < 1e-8 * weight, "stop: {:?}", f[1]);
    }
}
