//! Unstructured background grids from Gmsh (`grid.mesh`) and their named boundary groups
//! (`[boundary.groups]`): the same answer as the structured grid they copy, a column under
//! self-weight on unstructured triangles against the exact solution, and a thick cylinder whose
//! curved rim is a slip group against Lamé's solution.

mod common;
use common::self_weight::{H0, RHO, W, exact_u};
use common::{pressed_mesh_ring, radial_rms};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use talus::gmsh::CellKind;
use talus::simulation::Simulation;

fn built<const D: usize>(text: &str, path: &Path) -> talus::case::Built<D> {
    let case = talus::case::Case::from_str(text, path, &[]).unwrap();
    talus::case::build::<D>(&case).unwrap_or_else(|e| panic!("{e}"))
}

fn run<const D: usize>(b: talus::case::Built<D>, to: f64) -> Simulation<D> {
    let mut sim = Simulation::new(b.model, b.particles, b.settings, b.control.step_control());
    sim.advance_to(to, &mut ()).unwrap();
    // The points in the order they were made, as the callers compare them with their start.
    sim.particles.restore_made_order();
    sim
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("talus-unstructured-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The seed column (quick case) but 0.2 s long, its grid `grid` (a `[grid]` table's keys).
fn column(grid: &str) -> String {
    let text = std::fs::read_to_string("cases/column_collapse_quick.toml").unwrap();
    let start = text.find("[grid]").unwrap();
    let end = text.find("[boundary]").unwrap();
    format!("{}[grid]\n{grid}\n\n{}", &text[..start], &text[end..])
}

#[test]
fn a_structured_grid_written_as_gmsh_elements_gives_the_same_run() {
    // The quick column's grid (0.01 m cells) as its own nodes and elements in a `.msh` file: the
    // same mesh, located by bins instead of the lattice, its sides found from its boundary
    // faces in the box's planes. Drucker-Prager collapse for 0.05 s (50 steps of 1e-3): the
    // points must end where the structured run puts them, to round-off (1e-9 of a cell: the
    // Newton solves stop at a relative residual of 1e-6, so differently ordered round-off could
    // grow to that, but no further).
    for (element, cell, diagonal) in [("quad", CellKind::Quad, "right"), ("triangle", CellKind::Triangle, "alternate")] {
        let dir = scratch(element);
        let box_grid =
            format!("min = [-0.45, 0.0]\nmax = [0.45, 0.2]\ncell_size = 0.01\nelement = \"{element}\"\ndiagonal = \"{diagonal}\"");
        let ppc = if element == "quad" { "points_per_cell = 16" } else { "points_per_cell = 12" };
        let structured = column(&box_grid).replace("end_time = ", "end_time = 0.05 # ").replace("points_per_cell = 12", ppc);
        let b = built::<2>(&structured, &dir.join("box.toml"));
        let m = &b.model.mesh;
        let nodes: BTreeMap<usize, [f64; 3]> = m.nodes.iter().enumerate().map(|(i, x)| (i + 1, [x[0], x[1], 0.0])).collect();
        let elements: Vec<(CellKind, Vec<usize>)> =
            (0..m.n_elements()).map(|e| (cell, m.element(e).iter().map(|&n| n as usize + 1).collect())).collect();
        std::fs::write(dir.join("grid.msh"), talus::gmsh::write_ascii(2, "grid", &nodes, &elements)).unwrap();
        let meshed = structured.replace(&box_grid, &format!("mesh = \"grid.msh\"\ncell_size = 0.01\ndiagonal = \"{diagonal}\""));
        let u = built::<2>(&meshed, &dir.join("mesh.toml"));
        assert!(u.model.mesh.structured.is_none());
        for side in ["left", "right", "bottom", "top"] {
            assert_eq!(u.model.mesh.side(side).unwrap().nodes, m.side(side).unwrap().nodes, "{element}: side {side}");
        }
        assert!(u.particles.x == b.particles.x, "{element}: the points are seeded elsewhere");
        let (a, z) = (run(b, 0.05), run(u, 0.05));
        let moved = a.particles.u.iter().map(|u| u[0].hypot(u[1])).fold(0.0, f64::max);
        let diff = a.particles.x.iter().zip(&z.particles.x).map(|(p, q)| (p[0] - q[0]).hypot(p[1] - q[1])).fold(0.0, f64::max);
        eprintln!("{element}: largest displacement {moved:.3e} m, largest difference {diff:.3e} m");
        assert!(moved > 1e-3, "{element}: the column did not move ({moved})");
        // Quadrilaterals: the same numbers (measured: no difference at all). Triangles: a point
        // within round-off of a shared edge may be given either element by the lattice and by
        // the bins, and the two gradients differ; the Drucker-Prager flow carries such a
        // difference on (measured 7.8e-8 m of 1.0e-2 m): held to 1e-4 of the motion.
        let tol = if element == "quad" { 1e-9 * 0.01 } else { 1e-4 * moved };
        assert!(diff < tol, "{element}: the unstructured copy differs by {diff} m");
        std::fs::remove_dir_all(dir).ok();
    }
}

/// The self-weight column (`cases/column_self_weight.toml`: 0.25 × 1 m, E = 150 kPa, ν = 0.3,
/// 2000 kg/m³, rollers on the base and sides) on the unstructured grid `file` of the box
/// 0.25 × 1.25 m (its physical surfaces "soil" below y = 1 m, "air" above), the base held
/// through its named group "base" (`slip`). The body is the mesh's "soil" elements, points at
/// their quadrature positions (`conforming`), or the case's rectangle seeded on its own
/// lattice of cells of the mesh's size. Returns the largest error of the points' vertical
/// displacement over the top points' exact displacement, and the mesh's characteristic size.
fn self_weight_error(file: &str, conforming: bool) -> (f64, f64) {
    let text = std::fs::read_to_string("cases/column_self_weight.toml").unwrap();
    let start = text.find("[grid]").unwrap();
    let end = text.find("[materials.soft]").unwrap();
    let grid =
        format!("[grid]\nmesh = \"{file}\"\n\n[boundary]\nleft = \"slip\"\nright = \"slip\"\n\n[boundary.groups]\nbase = \"slip\"\n\n");
    let mut text = format!("{}{grid}{}", &text[..start], &text[end..]);
    let body = text.find("[[bodies]]").unwrap();
    let solver = text.find("[solver]").unwrap();
    let seeded = if conforming {
        format!("[[bodies]]\nshape = \"mesh\"\nfile = \"{file}\"\ngroups = [\"soil\"]\nmaterial = \"soft\"\n\n")
    } else {
        text[body..solver].replace("points_per_cell = 4", "points_per_cell = 6")
    };
    text.replace_range(body..solver, &seeded);
    let b = built::<2>(&text, Path::new("tests/data/column.toml"));
    let mass = b.particles.total_mass();
    assert!((mass - RHO * W * H0).abs() < 1e-9 * mass, "{file}: the body weighs {mass} kg/m");
    let h = b.cell_size;
    let (k, g) = match &b.model.materials[0].law {
        talus::material::Law::NeoHookean(nh) => {
            use talus::material::ConstitutiveLaw;
            (nh.bulk_modulus(), nh.shear_modulus())
        }
        _ => unreachable!(),
    };
    let x0 = b.particles.x.clone();
    let sim = run(b, 1.0);
    let top = exact_u(k, g, x0.iter().map(|x| x[1]).fold(0.0, f64::max));
    let err = x0.iter().zip(&sim.particles.u).map(|(x, u)| (u[1] - exact_u(k, g, x[1])).abs()).fold(0.0, f64::max) / top.abs();
    (err, h)
}

#[test]
fn a_column_on_an_unstructured_grid_settles_to_the_exact_self_weight_solution() {
    // Gmsh triangles of about 0.0625, 0.031 and 0.016 m (tests/data/column_grid*.msh,
    // scripts/make_test_meshes.py); one quasi-static step (about 10 % compression at the base).
    // With the points at the grid elements' quadrature positions the step is a finite-element
    // solve of linear triangles: the largest error must fall at each halving of h, below 1 %
    // at the finest mesh, at an overall order above 1.5 (O(h²) expected; the structured
    // triangles of tests/column_self_weight.rs show 1.6). Seeded on a lattice of their own the
    // points integrate the unstructured elements unevenly, an error that refinement does not
    // remove (measured 1.09, 0.99, 1.00 %; the conforming run 0.095, 0.023, 0.0087 %): it is held below 1.5 %, and is the reason to seed a
    // body from the grid's own elements.
    let files = ["column_grid_coarse.msh", "column_grid.msh", "column_grid_fine.msh"];
    for conforming in [true, false] {
        let mut errors = Vec::new();
        for file in files {
            let (err, h) = self_weight_error(file, conforming);
            eprintln!("{file} (conforming: {conforming}): h = {h:.4} m, largest displacement error {err:.3e} of the top's");
            errors.push(err);
        }
        if conforming {
            let order = (errors[0] / errors[2]).log2() / 2.0;
            eprintln!("overall order {order:.2}");
            assert!(errors.windows(2).all(|w| w[1] < w[0]) && errors[2] < 0.01 && order > 1.5, "errors {errors:?}");
        } else {
            assert!(errors.iter().all(|&e| e < 0.015), "errors {errors:?}");
        }
    }
}

/// The quarter ring a = 0.5 ≤ r ≤ b = 1 m (`tests/data/ring_tri*.msh`) as both grid and body
/// (the grid fits the body), under an inner pressure p on the group "bore", smooth on x = 0 and
/// y = 0 (the box's sides), its rim r = b a curved slip group "rim": u_r(b) = 0.
fn held_ring<const D: usize>(file: &str, p: f64) -> String {
    let sides =
        if D == 2 { "left = \"slip\"\nbottom = \"slip\"" } else { "left = \"slip\"\nfront = \"slip\"\nbottom = \"slip\"\ntop = \"slip\"" };
    format!("[grid]\nmesh = \"{file}\"\n\n[boundary]\n{sides}\n\n[boundary.groups]\nrim = \"slip\"\n{}", pressed_mesh_ring(D, file, p))
}

/// The small-strain plane-strain ring a ≤ r ≤ b (E = 1 MPa, ν = 0.3) under an inner pressure p
/// with u(b) = 0: u = A (r − b²/r), A = −p / (2(λ + μ) + 2μ b²/a²) (from σ_rr(a) = −p), and the
/// radial stress at the rim σ_rr(b) = (2λ + 4μ) A.
fn held_lame(a: f64, b: f64, p: f64) -> (impl Fn(f64) -> f64, f64) {
    let (e, nu) = (1e6, 0.3);
    let (lambda, mu) = (e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)), e / (2.0 * (1.0 + nu)));
    let ca = -p / (2.0 * (lambda + mu) + 2.0 * mu * b * b / (a * a));
    (move |r: f64| ca * (r - b * b / r), (2.0 * lambda + 4.0 * mu) * ca)
}

#[test]
fn a_ring_held_on_its_curved_rim_matches_lame_s_solution() {
    // Plane strain, small strain (p/E = 1e-4): u = A r + B/r with u(b) = 0 (B = −A b²) and
    // σ_rr(a) = 2(λ + μ) A − 2 μ B/a² = −p, so A = −p / (2(λ + μ) + 2 μ b²/a²), and the rim
    // carries σ_rr(b) = (2λ + 4μ) A: the material pushes on the quarter rim with
    // F_x = F_y = −σ_rr(b) b per unit thickness. The rim's nodes are held along their normals
    // (mean of the chords meeting there) by the slip penalty.
    let (a, b, p) = (0.5, 1.0, 1e2);
    let (exact, rim_stress) = held_lame(a, b, p);
    let rim_force = -rim_stress * b;
    let mut errors = Vec::new();
    for file in ["ring_tri.msh", "ring_tri_fine.msh"] {
        let built = built::<2>(&held_ring::<2>(file, p), Path::new("tests/data/ring.toml"));
        let surfaces: Vec<&str> = built.model.slip.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(surfaces, ["rim"]);
        let rim = &built.model.slip[0];
        // Every rim node's normal (from the casing into the ring: inwards) is radial to the
        // chords' half angle (π/2 / 32 at most).
        for (&n, normal) in rim.nodes.iter().zip(&rim.normals) {
            let x = built.model.mesh.nodes[n as usize];
            assert!((x[0].hypot(x[1]) - b).abs() < 1e-9);
            let cos = -(normal[0] * x[0] + normal[1] * x[1]) / b;
            assert!(cos > (std::f64::consts::PI / 64.0).cos() - 1e-12, "node {n} at {x:?}: normal {normal:?}");
        }
        let mut sim = Simulation::new(built.model, built.particles, built.settings, built.control.step_control());
        sim.advance_to(1.0, &mut ()).unwrap();
        let ps = &sim.particles;
        let err = radial_rms(ps, &exact);
        let f = sim.stepper.plane_forces()[0];
        eprintln!(
            "{file}: {} points, RMS radial error {err:.3e}; rim force ({:.4}, {:.4}) N/m against {rim_force:.4}",
            ps.len(),
            f[0],
            f[1]
        );
        errors.push(err);
    }
    assert!(errors[0] / errors[1] > 1.6, "errors {errors:?}");
}

#[test]
fn a_3d_ring_on_its_own_tetrahedra_held_on_its_curved_rim_matches_lame_s_solution() {
    // The quarter ring extruded 0.2 m along z (`tests/data/ring_tet.msh`, tetrahedra of about
    // 0.1 m: five across the wall) as grid and body, smooth on its box sides x = 0, y = 0 and
    // both z faces (plane strain), the bore pressed, the curved rim surface "rim" a slip
    // group: the 2D closed form of `a_ring_held_on_its_curved_rim_matches_lame_s_solution`
    // again. The RMS radial error is held to 5 % (the 2D triangles at a similar size, 0.045 m,
    // give 0.75 %; these are twice as coarse and first order at the bore), the rim force
    // (per unit depth) to 5 %, and the out-of-plane displacement to 2 % of the bore's u_r
    // (measured: 2.6 %, 1.6 % low, 1.4 % — the unstructured tetrahedra are not symmetric about
    // the mid-plane).
    let (a, b, p, depth) = (0.5, 1.0, 1e2, 0.2);
    let built = built::<3>(&held_ring::<3>("ring_tet.msh", p), Path::new("tests/data/ring.toml"));
    assert_eq!(built.model.slip.len(), 1);
    let (exact, rim_stress) = held_lame(a, b, p);
    let rim_force = -rim_stress * b * depth;
    let sim = run(built, 1.0);
    let ps = &sim.particles;
    let err = radial_rms(ps, &exact);
    let uz = ps.u.iter().map(|u| u[2].abs()).fold(0.0, f64::max);
    let f = sim.stepper.plane_forces()[0];
    eprintln!(
        "tetrahedra: {} points, RMS radial error {err:.3e}; rim force ({:.4}, {:.4}, {:.2e}) N against {rim_force:.4}; |u_z| {:.2e} of u(a)",
        ps.len(),
        f[0],
        f[1],
        f[2],
        uz / exact(a)
    );
    assert!(err < 0.05, "RMS radial error {err}");
    for k in 0..2 {
        assert!((f[k] - rim_force).abs() < 0.05 * rim_force, "rim force {f:?} against {rim_force}");
    }
    assert!(uz < 0.02 * exact(a), "out-of-plane displacement {uz}");
}

#[test]
fn a_pressure_on_the_grid_s_bore_group_loads_the_ring_at_its_boundary() {
    // The ring of `a_ring_held_on_its_curved_rim_matches_lame_s_solution`, the bore's pressure
    // given on the grid's boundary group "bore" (`[[loads.tractions]] group`, nodal shares of
    // the faces' area vectors: the load at the boundary itself) instead of on the body's faces
    // (carried by the points nearest them, a quarter cell inside: first order). The grid's load
    // must total the bore's projected area, −p (a, a), and its error must fall faster: measured
    // 3.2e-3 → 8.7e-4 (order 1.9) where the body's load gives 7.5e-3 → 2.9e-3 (order 1.4).
    let (a, b, p) = (0.5, 1.0, 1e2);
    let (exact, _) = held_lame(a, b, p);
    let mut errors = Vec::new();
    for file in ["ring_tri.msh", "ring_tri_fine.msh"] {
        let text = held_ring::<2>(file, p).replace("[[loads.surface]]\nbody = \"ring\"\ngroup", "[[loads.tractions]]\ngroup");
        let built = built::<2>(&text, Path::new("tests/data/ring.toml"));
        assert!(built.model.pressures.is_empty());
        let total: Vec<f64> = (0..2).map(|k| built.model.tractions[0].forces.iter().map(|(_, f)| f[k]).sum()).collect();
        // The bore's outward area vectors point into the hole; −p of them pushes outwards.
        assert!(total.iter().all(|&t| (t - p * a).abs() < 1e-9 * p * a), "total load {total:?}");
        let sim = run(built, 1.0);
        let err = radial_rms(&sim.particles, &exact);
        eprintln!("{file}: grid-group pressure, RMS radial error {err:.3e}");
        errors.push(err);
    }
    assert!(errors[0] / errors[1] > 3.0, "errors {errors:?}");
}
