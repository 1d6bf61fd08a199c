//! Volumetric locking (docs/benchmarks.md §Volumetric locking): the irreducible linear triangle locks
//! for nearly incompressible response, the mixed P1-P1 / Q1-Q1 element with PPP does not.
//! All cases are static: one quasi-static step from the reference configuration.

mod common;
use common::*;
use talus::grid::ReferenceElement;
use talus::grid::element::{Cube, ElementKind, quadrature};
use talus::grid::{Diagonal, Domain, Mesh, Side};
use talus::linalg::LinearSolverKind;
use talus::material::{Law, Material, NeoHookean};
use talus::model::{Model, SideCondition};
use talus::particles::Particles;
use talus::step::{Formulation, StepSettings, Stepper, TimeScheme};

/// Static step settings. Near incompressibility the residual cannot go below the round-off of
/// K ln J (K ε_mach ≈ 1e-9 of the stresses per point for K/G = 5000), so the tolerance is 1e-7.
fn settings(formulation: Formulation) -> StepSettings {
    StepSettings {
        formulation,
        scheme: TimeScheme::QuasiStatic,
        rel_tol: 1e-7,
        max_iterations: 40,
        linear_solver: LinearSolverKind::Direct,
        ..Default::default()
    }
}

fn solid(density: f64, bulk: f64, shear: f64) -> Material {
    Material { name: "solid".into(), density, law: Law::NeoHookean(NeoHookean { bulk, shear }) }
}

fn from_young(e: f64, nu: f64) -> (f64, f64) {
    (e / (3.0 * (1.0 - 2.0 * nu)), e / (2.0 * (1.0 + nu)))
}

// ---------------------------------------------------------------------------------------------
// Free-sided column on a frictionless base (half model: symmetry wall at x = 0).
// Small strain, plane strain, σ_xx = 0 away from the base: σ_yy = −ρ g (H − y),
//     ε_yy = σ_yy (1 − ν²)/E,   u_y(H) = −ρ g H² (1 − ν²) / (2E),   p = ρ g (H − y)(1 + ν)/3.
// (The base cannot be exactly uniaxial: the lateral expansion varies with y and u_y = 0 there
// needs shear, so within about one width W of the base the state is two-dimensional — a
// Saint-Venant zone. The top displacement hardly feels it; pressures are compared above it.)
// With ν → ½ the deformation is nearly isochoric and the irreducible element locks.

const H: f64 = 1.0;
const W: f64 = 0.5;

/// (relative error of the top displacement, relative L2 and max errors of the point pressures
/// in the upper half y ≥ H/2).
fn free_column(n: usize, kind: ElementKind, nu: f64, formulation: Formulation, stabilization: f64) -> (f64, f64, f64) {
    free_column_on(n, kind, None, nu, formulation, stabilization)
}

/// [`free_column`] with the GIMP basis when `gimp` names a domain rule.
fn free_column_on(
    n: usize,
    kind: ElementKind,
    gimp: Option<Domain>,
    nu: f64,
    formulation: Formulation,
    stabilization: f64,
) -> (f64, f64, f64) {
    let (rho, g, e) = (1000.0, 9.81, 1e8); // ρ g H / E ≈ 1e-4: small strain
    let h = H / n as f64;
    let mut mesh = grid([0.0, 0.0], [1.5 * W, 1.25 * H], h, kind, Diagonal::Right);
    if let Some(domain) = gimp {
        mesh.use_gimp(domain).unwrap();
    }
    let (k, gm) = from_young(e, nu);
    let mut model = Model::new(mesh, vec![solid(rho, k, gm)], [0.0, -g]);
    constrain(&mut model, &[("left", SideCondition::Slip), ("bottom", SideCondition::Slip)]);
    let mut p = Particles::default();
    fill_rectangle(&model, &mut p, [0.0, 0.0], [W, H], h, if kind == ElementKind::Tri3 { 6 } else { 4 }, [0.0, 0.0]);
    let x0 = p.x.clone();
    let mut st = Stepper::new(StepSettings { stabilization, ..settings(formulation) });
    st.step(&model, &mut p, 0.0, 1.0).unwrap();
    p.restore_made_order();
    let ytop = x0.iter().map(|x| x[1]).fold(0.0, f64::max);
    let top: Vec<usize> = (0..p.len()).filter(|&i| (x0[i][1] - ytop).abs() < 1e-9).collect();
    let u: f64 = top.iter().map(|&i| p.u[i][1]).sum::<f64>() / top.len() as f64;
    let exact = -rho * g * (1.0 - nu * nu) / e * (H * ytop - 0.5 * ytop * ytop);
    let p_base = rho * g * H * (1.0 + nu) / 3.0;
    let (mut e2, mut emax, mut count) = (0.0, 0.0f64, 0);
    for i in (0..p.len()).filter(|&i| x0[i][1] >= 0.5 * H) {
        let d = (-p.stress[i].trace() / 3.0 - rho * g * (H - x0[i][1]) * (1.0 + nu) / 3.0) / p_base;
        e2 += d * d;
        emax = emax.max(d.abs());
        count += 1;
    }
    ((u - exact) / exact, (e2 / count as f64).sqrt(), emax)
}

#[test]
fn nearly_incompressible_free_column_locks_irreducible_elements_but_not_mixed() {
    let nu = 0.4999;
    let mut mixed_u = Vec::new();
    let mut irr_p = Vec::new();
    for n in [8, 16, 32] {
        let (irr, irr_pe, _) = free_column(n, ElementKind::Tri3, nu, Formulation::Irreducible, 1.0);
        let (irq, irq_pe, _) = free_column(n, ElementKind::Quad4, nu, Formulation::Irreducible, 1.0);
        let (mix, mix_pe, mix_pmax) = free_column(n, ElementKind::Tri3, nu, Formulation::Mixed, 1.0);
        let (mixq, mixq_pe, _) = free_column(n, ElementKind::Quad4, nu, Formulation::Mixed, 1.0);
        let (_, bare_pe, _) = free_column(n, ElementKind::Quad4, nu, Formulation::Mixed, 0.0);
        eprintln!(
            "n = {n:2}: top displacement error  T3 irr {irr:+.2e}  T3 mixed {mix:+.2e}  Q4 irr {irq:+.2e}  Q4 mixed {mixq:+.2e}\n         \
             pressure L2 error (y > H/2)  T3 irr {irr_pe:.2e}  T3 mixed {mix_pe:.2e} (max {mix_pmax:.2e})  Q4 irr {irq_pe:.2e}  Q4 mixed {mixq_pe:.2e}  Q4 mixed without PPP {bare_pe:.2e}"
        );
        // Displacement: the irreducible T3 is stiffer (a mild lock here: the vertical stress is
        // statically determined by the weight); the mixed elements are within 2%.
        assert!(irr < 0.0 && irr.abs() > 2.0 * mix.abs(), "{irr} vs {mix}");
        assert!(mix.abs() < 0.02 && mixq.abs() < 0.02, "{mix} {mixq}");
        mixed_u.push(mix.abs());
        // Pressure: locked elements give pressures off by more than the pressure itself; the
        // mixed ones are within 3% above the base zone, and PPP is what makes Q1-Q1 usable.
        assert!(irr_pe > 0.5 && irq_pe > 0.5, "{irr_pe} {irq_pe}");
        assert!(mix_pe < 0.03 && mixq_pe < 0.03, "{mix_pe} {mixq_pe}");
        assert!(bare_pe > 3.0 * mixq_pe, "PPP made no difference: {bare_pe} vs {mixq_pe}");
        irr_p.push(irr_pe);
    }
    // Mixed T3 converges under refinement; the locked pressure does not (it grows).
    assert!(mixed_u.windows(2).all(|w| w[1] < w[0]), "{mixed_u:?}");
    assert!(irr_p.windows(2).all(|w| w[1] > w[0]), "{irr_p:?}");
}

#[test]
fn nearly_incompressible_free_column_on_gimp_mixed_is_locking_free() {
    // The same column on quads with the GIMP basis (9-node supports, PPP over each support's
    // dual cell; measured mixed +3.8e-3 / +2.1e-3 and 1.9 / 1.3 %): the mixed formulation stays locking-free — top displacement within 2%, pressures within 3%
    // above the base zone, as on the linear elements — and converges; the irreducible GIMP
    // pressure is off by more than the pressure itself, as on Q4.
    let nu = 0.4999;
    let mut errors = Vec::new();
    for n in [8, 16] {
        let (mix, mix_pe, _) = free_column_on(n, ElementKind::Quad4, Some(Domain::Deforming), nu, Formulation::Mixed, 1.0);
        let (irr, irr_pe, _) = free_column_on(n, ElementKind::Quad4, Some(Domain::Deforming), nu, Formulation::Irreducible, 1.0);
        eprintln!(
            "GIMP n = {n:2}: top displacement error mixed {mix:+.2e}, irreducible {irr:+.2e}; pressure L2 error mixed {mix_pe:.2e}, irreducible {irr_pe:.2e}"
        );
        assert!(mix.abs() < 0.02 && mix_pe < 0.03, "{mix} {mix_pe}");
        assert!(irr_pe > 0.5, "{irr_pe}");
        errors.push(mix_pe);
    }
    assert!(errors[1] < errors[0], "{errors:?}");
}

#[test]
fn compressible_column_mixed_and_irreducible_agree() {
    // ν = 0.29 (the seed's sand): no locking. Both agree with the analytic displacement to 0.1%
    // and their pressures converge (constant-strain T3 pressures carry an O(h) error: 6.6% at
    // 8 cells, measured).
    let mut prev = (f64::INFINITY, f64::INFINITY);
    for n in [8, 16] {
        let (irr, irr_p, _) = free_column(n, ElementKind::Tri3, 0.29, Formulation::Irreducible, 1.0);
        let (mix, mix_p, _) = free_column(n, ElementKind::Tri3, 0.29, Formulation::Mixed, 1.0);
        eprintln!(
            "ν = 0.29, n = {n}: displacement error irreducible {irr:+.2e}, mixed {mix:+.2e}; pressure error {irr_p:.2e}, {mix_p:.2e}"
        );
        assert!(irr.abs() < 1e-3 && mix.abs() < 1e-3, "{irr} {mix}");
        assert!(irr_p < 0.1 && mix_p < 0.1 && irr_p < prev.0 && mix_p < prev.1, "{irr_p} {mix_p}");
        prev = (irr_p, mix_p);
    }
}

// ---------------------------------------------------------------------------------------------
// Hydrostatic column: rollers on both sides and the base (uniaxial strain), ν = 0.4999, so the
// stress is nearly hydrostatic. Exact small-strain pressure (compression positive):
//     p(y) = ρ g (H − y) (1 + ν) / (3 (1 − ν)).
// The nodal pressure of the mixed formulation must converge to it without checkerboard modes.

fn hydrostatic_pressure_error(n: usize, kind: ElementKind, stabilization: f64) -> f64 {
    let (rho, g, e, nu) = (1000.0, 9.81, 1e8, 0.4999);
    let h = H / n as f64;
    let mesh = grid([0.0, 0.0], [W, 1.25 * H], h, kind, Diagonal::Right);
    let (k, gm) = from_young(e, nu);
    let mut model = Model::new(mesh, vec![solid(rho, k, gm)], [0.0, -g]);
    constrain(&mut model, &[("left", SideCondition::Slip), ("right", SideCondition::Slip), ("bottom", SideCondition::Slip)]);
    let mut p = Particles::default();
    fill_rectangle(&model, &mut p, [0.0, 0.0], [W, H], h, if kind == ElementKind::Tri3 { 6 } else { 4 }, [0.0, 0.0]);
    let mut st = Stepper::new(StepSettings { stabilization, ..settings(Formulation::Mixed) });
    st.step(&model, &mut p, 0.0, 1.0).unwrap();
    let pi = st.nodal_pressure();
    let active = &st.nodal().active;
    // L2 error over the nodes inside the column, relative to the base pressure.
    let p_base = rho * g * H * (1.0 + nu) / (3.0 * (1.0 - nu));
    let (mut e2, mut count) = (0.0, 0);
    for (i, x) in model.mesh.nodes.iter().enumerate() {
        if active[i] && x[1] < H - 1e-9 {
            let exact = rho * g * (H - x[1]) * (1.0 + nu) / (3.0 * (1.0 - nu));
            e2 += (-pi[i] - exact).powi(2);
            count += 1;
        }
    }
    (e2 / count as f64).sqrt() / p_base
}

#[test]
fn hydrostatic_pressure_is_smooth_and_converges() {
    for kind in [ElementKind::Tri3, ElementKind::Quad4] {
        let errs: Vec<f64> = [8, 16, 32].iter().map(|&n| hydrostatic_pressure_error(n, kind, 1.0)).collect();
        eprintln!("{kind:?}: nodal pressure L2 error {errs:?}, orders {:.2?}", orders(&errs));
        // No checkerboard: the error is small on every grid and falls under refinement (a
        // spurious pressure mode would not converge away).
        assert!(errs.iter().all(|&e| e < 0.05), "{errs:?}");
        assert!(errs.windows(2).all(|w| w[1] < 0.8 * w[0]), "{errs:?}");
    }
    // (Here, in one-dimensional uniaxial strain, even unstabilised P1-P1 has no spurious mode:
    // measured 2.0e-4 at 16 cells against 6.1e-3 with PPP, whose projection term is only weakly
    // consistent for a linear pressure. The free column above shows where PPP matters.)
}

// ---------------------------------------------------------------------------------------------
// Cook's membrane (docs/benchmarks.md): corners (0,0), (48,44), (48,60), (0,44) mm, clamped at x = 0,
// shear load F = 100 N (per mm thickness) on x = 48, plane strain; vertical displacement of
// (48, 60). Units: mm, N, MPa.

/// Structured mesh of n × n cells mapped onto the membrane (Q4, or each quad split into T3).
fn cook_mesh(n: usize, kind: ElementKind) -> Mesh<2> {
    let corner = [[0.0, 0.0], [48.0, 44.0], [48.0, 60.0], [0.0, 44.0]];
    let map = |xi: f64, eta: f64| {
        let w = [(1.0 - xi) * (1.0 - eta), xi * (1.0 - eta), xi * eta, (1.0 - xi) * eta];
        [0, 1].map(|c| (0..4).map(|a| w[a] * corner[a][c]).sum::<f64>())
    };
    let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    let mut nodes = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            nodes.push(map(i as f64 / n as f64, j as f64 / n as f64));
        }
    }
    let mut conn = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            match kind {
                ElementKind::Quad4 => conn.extend([a, b, c, d]),
                _ => conn.extend([a, b, c, a, c, d]),
            }
        }
    }
    let sides = vec![
        Side { name: "left".into(), nodes: (0..=n).map(|j| id(0, j)).collect(), normal: [-1.0, 0.0] },
        Side { name: "right".into(), nodes: (0..=n).map(|j| id(n, j)).collect(), normal: [1.0, 0.0] },
    ];
    Mesh::from_elements(kind, nodes, conn, sides)
}

/// Material points at the Gauss points of every element (weights × |det J|): the mesh is the
/// body, so one static step is the finite element solution with these points as quadrature.
fn fill_elements(model: &Model<2>, p: &mut Particles<2>) {
    let mesh = &model.mesh;
    let rho = model.materials[0].density;
    for e in 0..mesh.n_elements() {
        let c = mesh.element_coords(e);
        match mesh.kind {
            ElementKind::Tri3 => {
                let area = talus::grid::element::polygon_area(&c).abs();
                for q in quadrature::triangle(3).unwrap() {
                    let x = [0, 1].map(|k| q.coords[0] * c[0][k] + q.coords[1] * c[1][k] + q.coords[2] * c[2][k]);
                    p.push(x, q.weight * area, rho, [0.0, 0.0], 0, 0);
                }
            }
            _ => {
                for q in quadrature::cube(2, 4).unwrap() {
                    let (n, d) = <Cube as ReferenceElement<2>>::reference(&[q.coords[0], q.coords[1]]);
                    let mut j = [[0.0; 2]; 2];
                    let mut x = [0.0; 2];
                    for a in 0..4 {
                        for r in 0..2 {
                            x[r] += n[a] * c[a][r];
                            for s in 0..2 {
                                j[r][s] += c[a][r] * d[a][s];
                            }
                        }
                    }
                    let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
                    p.push(x, q.weight * 4.0 * det, rho, [0.0, 0.0], 0, 0);
                }
            }
        }
    }
}

/// Tip displacement (mm) of Cook's membrane under load `load` (N per mm).
fn cook(n: usize, kind: ElementKind, formulation: Formulation, material: Material, load: f64, stabilization: f64) -> f64 {
    let mesh = cook_mesh(n, kind);
    let mut model = Model::new(mesh, vec![material], [0.0, 0.0]);
    model.constrain("left", SideCondition::Fixed).unwrap();
    let right = model.mesh.side("right").unwrap().nodes.clone();
    model.add_edge_traction(&right, [0.0, load / 16.0]);
    let mut p = Particles::default();
    fill_elements(&model, &mut p);
    let mut st = Stepper::new(StepSettings { stabilization, ..settings(formulation) });
    st.step(&model, &mut p, 0.0, 1.0).unwrap();
    st.nodal_increment()[*right.last().unwrap() as usize][1]
}

/// Linear elastic reference (Elguedj et al. 2008 set-up): E = 240.565 MPa, ν = 0.4999,
/// locking-free converged tip displacement ≈ 8.00 mm. Our Neo-Hookean law linearises to it;
/// the load is scaled to 1% (strains ~1e-3, so the nonlinear part is ~0.1%) and the result
/// scaled back.
fn cook_linear(n: usize, kind: ElementKind, formulation: Formulation, stabilization: f64) -> f64 {
    let (k, g) = from_young(240.565, 0.4999);
    1e2 * cook(n, kind, formulation, solid(1.0, k, g), 1.0, stabilization)
}

#[test]
fn cooks_membrane_mixed_approaches_the_locking_free_reference() {
    let reference = 8.00;
    let mut rows = Vec::new();
    for n in [4, 8, 16, 32] {
        let row = [
            cook_linear(n, ElementKind::Tri3, Formulation::Irreducible, 1.0),
            cook_linear(n, ElementKind::Tri3, Formulation::Mixed, 1.0),
            cook_linear(n, ElementKind::Quad4, Formulation::Irreducible, 1.0),
            cook_linear(n, ElementKind::Quad4, Formulation::Mixed, 1.0),
        ];
        eprintln!(
            "linear n = {n:2}: T3 irr {:.3}  T3 mixed {:.3}  Q4 irr {:.3}  Q4 mixed {:.3}  (ref {reference})",
            row[0], row[1], row[2], row[3]
        );
        rows.push(row);
    }
    let last = rows.last().unwrap();
    // Regression pin of the plane-strain core across the dimension-generic rewrite (issue #10):
    // the values of the 2D-only code, to round-off (1e-12 relative: a different order of the
    // same floating-point operations moves them by ~1e-15).
    for (got, before) in [(last[1], 7.815178233712436), (last[3], 7.987448407304669)] {
        assert!((got - before).abs() < 1e-12 * before, "{got:.17e} vs {before:.17e} before the 3D core");
    }
    // Mixed within 3% of the locking-free value on the finest mesh, for both elements.
    assert!((last[1] - reference).abs() / reference < 0.03, "T3 mixed {}", last[1]);
    assert!((last[3] - reference).abs() / reference < 0.03, "Q4 mixed {}", last[3]);
    // Approaching it under refinement.
    for col in [1, 3] {
        let e: Vec<f64> = rows.iter().map(|r| (r[col] - reference).abs()).collect();
        assert!(e[3] < e[1], "column {col} not converging: {e:?}");
    }
    // The irreducible elements stay far below: T3 locks completely, plain Q4 (2.87 mm at 30×30
    // in the reference) stays below 50% of the answer.
    assert!(last[0] < 0.3 * reference, "T3 irreducible {}", last[0]);
    assert!(last[2] < 0.5 * reference, "Q4 irreducible {}", last[2]);
}

#[test]
fn cooks_membrane_neo_hookean_large_deformation() {
    // de Souza Neto et al. (1996): K = 40.0942e4 MPa, G = 80.1938 MPa, F = 100 N: ≈ 6.89 mm
    // locking-free (F-bar, 30×30), plain Q4 4.70 mm.
    let m = || solid(1.0, 40.0942e4, 80.1938);
    let q_mixed = cook(32, ElementKind::Quad4, Formulation::Mixed, m(), 100.0, 1.0);
    let t_mixed = cook(32, ElementKind::Tri3, Formulation::Mixed, m(), 100.0, 1.0);
    let q_irr = cook(32, ElementKind::Quad4, Formulation::Irreducible, m(), 100.0, 1.0);
    eprintln!("neo-Hookean 32×32: Q4 mixed {q_mixed:.3}, T3 mixed {t_mixed:.3}, Q4 irreducible {q_irr:.3} (refs 6.89 / 4.70)");
    // The values of the 2D-only code (see the linear test): unchanged to round-off.
    for (got, before) in [(q_mixed, 6.88465754484287), (t_mixed, 6.754447439591853)] {
        assert!((got - before).abs() < 1e-12 * before, "{got:.17e} vs {before:.17e} before the 3D core");
    }
    assert!((q_mixed - 6.89).abs() / 6.89 < 0.03, "{q_mixed}");
    assert!((t_mixed - 6.89).abs() / 6.89 < 0.03, "{t_mixed}");
    assert!(q_irr < 0.8 * 6.89, "{q_irr}");
}

// ---------------------------------------------------------------------------------------------
// 3D: a free-sided block on a frictionless base, quarter model (symmetry planes x = 0, y = 0),
// W × W × H. Small strain, σ_xx = σ_yy = 0 away from the base (uniaxial stress):
//     σ_zz = −ρ g (H − z),   u_z(H) = −ρ g H² / (2E),   p = ρ g (H − z)/3,
// with the same Saint-Venant zone near the base as in 2D.

/// (relative error of the top displacement, relative L2 error of the point pressures for z ≥ H/2).
fn free_block(n: usize, kind: ElementKind, nu: f64, formulation: Formulation) -> (f64, f64) {
    let (rho, g, e) = (1000.0, 9.81, 1e8);
    let h = H / n as f64;
    let mesh = grid([0.0; 3], [0.75 * W, 0.75 * W, 1.25 * H], h, kind, Diagonal::Right);
    let (k, gm) = from_young(e, nu);
    let mut model = Model::new(mesh, vec![solid(rho, k, gm)], [0.0, 0.0, -g]);
    constrain(&mut model, &[("left", SideCondition::Slip), ("front", SideCondition::Slip), ("bottom", SideCondition::Slip)]);
    let mut p = Particles::default();
    fill_box(&model, &mut p, [0.0; 3], [0.5 * W, 0.5 * W, H], h, if kind == ElementKind::Hex8 { 8 } else { 4 }, [0.0; 3]);
    let x0 = p.x.clone();
    let mut st = Stepper::new(settings(formulation));
    st.step(&model, &mut p, 0.0, 1.0).unwrap();
    p.restore_made_order();
    let ztop = x0.iter().map(|x| x[2]).fold(0.0, f64::max);
    let top: Vec<usize> = (0..p.len()).filter(|&i| (x0[i][2] - ztop).abs() < 1e-9).collect();
    let u: f64 = top.iter().map(|&i| p.u[i][2]).sum::<f64>() / top.len() as f64;
    let exact = -rho * g / e * (H * ztop - 0.5 * ztop * ztop);
    let p_base = rho * g * H / 3.0;
    let (mut e2, mut count) = (0.0, 0);
    for i in (0..p.len()).filter(|&i| x0[i][2] >= 0.5 * H) {
        let d = (-p.stress[i].trace() / 3.0 - rho * g * (H - x0[i][2]) / 3.0) / p_base;
        e2 += d * d;
        count += 1;
    }
    ((u - exact) / exact, (e2 / count as f64).sqrt())
}

#[test]
fn nearly_incompressible_free_block_in_3d_locks_irreducible_elements_but_not_mixed() {
    // The 2D test's criteria, in 3D, on both 3D elements (measured: top displacement error
    // irreducible −1.5e-2 / −7.3e-3 (T4), −2.5e-2 / −1.1e-2 (H8) against mixed −3.9e-4 / +4.3e-4,
    // −2.0e-3 / −5.3e-4 at 8 / 16 cells over the height; pressure error irreducible 1.2 / 2.3
    // and 7.2 / 12.8 against mixed 1.7e-2 / 7.2e-3 and 1.2e-2 / 5.4e-3).
    let nu = 0.4999;
    for kind in [ElementKind::Tet4, ElementKind::Hex8] {
        let (mut mixed_p, mut irr_p) = (Vec::new(), Vec::new());
        for n in [8, 16] {
            let (irr, irr_pe) = free_block(n, kind, nu, Formulation::Irreducible);
            let (mix, mix_pe) = free_block(n, kind, nu, Formulation::Mixed);
            eprintln!(
                "3D n = {n:2} {kind:?}: top displacement error irr {irr:+.2e} mixed {mix:+.2e}; pressure L2 error (z > H/2) irr {irr_pe:.2e} mixed {mix_pe:.2e}"
            );
            // Displacement: the irreducible element is stiffer; the mixed one within 2%.
            assert!(irr < 0.0 && irr.abs() > 2.0 * mix.abs(), "{kind:?} n = {n}: {irr} vs {mix}");
            assert!(mix.abs() < 0.02, "{kind:?} n = {n}: {mix}");
            // Pressure: locked elements are off by more than the pressure itself, the mixed
            // one within 3% above the base zone.
            assert!(irr_pe > 0.5 && mix_pe < 0.03, "{kind:?} n = {n}: {irr_pe} {mix_pe}");
            mixed_p.push(mix_pe);
            irr_p.push(irr_pe);
        }
        // The mixed pressure converges; the locked one does not (it grows).
        assert!(mixed_p[1] < mixed_p[0] && irr_p[1] > irr_p[0], "{kind:?}: {mixed_p:?} {irr_p:?}");
    }
}

// ---------------------------------------------------------------------------------------------
// 3D Cook's membrane: the membrane extruded by one hexahedron of thickness t, with the faces
// z = 0 and z = t on slip (u_z = 0): exactly the plane-strain problem, so its published values
// are the references (8.00 mm linear elastic, Elguedj et al. 2008; 6.89 mm Neo-Hookean, de Souza
// Neto et al. 1996). The 3D run must reproduce the 2D one, irreducible hexahedra lock like Q4.

/// Tip displacement (mm) of the extruded membrane, n × n × 1 hexahedra, 2 × 2 × 2 Gauss points.
fn cook_3d(n: usize, formulation: Formulation, material: Material, load: f64) -> f64 {
    let plane = cook_mesh(n, ElementKind::Quad4);
    let t = 1.0;
    let nn = plane.n_nodes() as u32;
    let nodes: Vec<[f64; 3]> = [0.0, t].iter().flat_map(|&z| plane.nodes.iter().map(move |x| [x[0], x[1], z])).collect();
    let conn: Vec<u32> = (0..plane.n_elements())
        .flat_map(|e| {
            let q = plane.element(e);
            [q[0], q[1], q[2], q[3], q[0] + nn, q[1] + nn, q[2] + nn, q[3] + nn]
        })
        .collect();
    let both = |ids: &[u32]| ids.iter().flat_map(|&i| [i, i + nn]).collect::<Vec<u32>>();
    let (left, right) = (plane.side("left").unwrap().nodes.clone(), plane.side("right").unwrap().nodes.clone());
    let sides = vec![
        Side { name: "left".into(), nodes: both(&left), normal: [-1.0, 0.0, 0.0] },
        Side { name: "bottom".into(), nodes: (0..nn).collect(), normal: [0.0, 0.0, -1.0] },
        Side { name: "top".into(), nodes: (nn..2 * nn).collect(), normal: [0.0, 0.0, 1.0] },
    ];
    let mesh = Mesh::from_elements(ElementKind::Hex8, nodes, conn, sides);
    let mut model = Model::new(mesh, vec![material], [0.0; 3]);
    constrain(&mut model, &[("left", SideCondition::Fixed), ("bottom", SideCondition::Slip), ("top", SideCondition::Slip)]);
    // The load per unit thickness on the right edge, times t, as consistent nodal loads of the
    // bilinear faces: a quarter of each face's load to each of its four nodes.
    for w in right.windows(2) {
        let (a, b) = (plane.nodes[w[0] as usize], plane.nodes[w[1] as usize]);
        let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        for &i in &[w[0], w[1], w[0] + nn, w[1] + nn] {
            model.nodal_forces[i as usize][1] += 0.25 * len * t * load / 16.0;
        }
    }
    let mut p = Particles::default();
    let rho = model.materials[0].density;
    for e in 0..model.mesh.n_elements() {
        let c = model.mesh.element_coords(e);
        for q in quadrature::cube(3, 8).unwrap() {
            let (nsh, d) = <Cube as ReferenceElement<3>>::reference(&[q.coords[0], q.coords[1], q.coords[2]]);
            let mut j = [[0.0; 3]; 3];
            let mut x = [0.0; 3];
            for a in 0..8 {
                for r in 0..3 {
                    x[r] += nsh[a] * c[a][r];
                    for s in 0..3 {
                        j[r][s] += c[a][r] * d[a][s];
                    }
                }
            }
            p.push(x, q.weight * 8.0 * talus::math::dim::det(&j), rho, [0.0; 3], 0, 0);
        }
    }
    let mut st = Stepper::new(settings(formulation));
    st.step(&model, &mut p, 0.0, 1.0).unwrap();
    let tip = *right.last().unwrap() as usize;
    // Both layers move alike (plane strain): their mean.
    0.5 * (st.nodal_increment()[tip][1] + st.nodal_increment()[tip + nn as usize][1])
}

#[test]
fn cooks_membrane_extruded_in_3d_matches_plane_strain() {
    let (k, g) = from_young(240.565, 0.4999);
    let linear = |f| 1e2 * cook_3d(16, f, solid(1.0, k, g), 1.0);
    let (mixed, irr) = (linear(Formulation::Mixed), linear(Formulation::Irreducible));
    let (mixed_2d, irr_2d) =
        (cook_linear(16, ElementKind::Quad4, Formulation::Mixed, 1.0), cook_linear(16, ElementKind::Quad4, Formulation::Irreducible, 1.0));
    let nh = cook_3d(16, Formulation::Mixed, solid(1.0, 40.0942e4, 80.1938), 100.0);
    eprintln!(
        "3D Cook 16×16×1: linear mixed {mixed:.4} (2D Q4 {mixed_2d:.4}), irreducible {irr:.4} (2D {irr_2d:.4}); Neo-Hookean mixed {nh:.4} (ref 6.89)"
    );
    // The slab between slip planes is plane strain: H8 = Q4 to the solver tolerance (1e-7 of
    // the force scale) — a check that the 3D element adds nothing spurious out of plane.
    assert!((mixed - mixed_2d).abs() < 1e-5 * mixed_2d && (irr - irr_2d).abs() < 1e-5 * irr_2d, "{mixed} {mixed_2d} {irr} {irr_2d}");
    // Against the published plane-strain values: within 3% at 16 × 16 (the 2D mesh study's
    // 7.88 mm), the irreducible hexahedron locked below half of it.
    assert!((mixed - 8.00).abs() / 8.00 < 0.03, "{mixed}");
    assert!(irr < 0.5 * 8.00, "{irr}");
    assert!((nh - 6.89).abs() / 6.89 < 0.03, "{nh}");
}
