//! `talus import kratos`: the seed column as Kratos MPM 10.4.4 runs it (tests/data/kratos_column,
//! written by ../shared/anchors/kratos/make_case.py --h 0.025 --Ly 0.175 --dt 1e-3 --form U
//! --tend_T 0.8) becomes a talus case that builds the same grid, body, law and conditions as the
//! same case written by hand — and runs the same: the imported mesh body seeds the 12-point rule
//! in the same triangles as a rectangle body on the grid. Whatever does not translate is refused
//! with the file and key.

use std::path::{Path, PathBuf};
use talus::case::{Case, build};
use talus::material::Law;
use talus::simulation::Simulation;

fn data() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/kratos_column")
}

/// A scratch folder holding a copy of the Kratos case, with ProjectParameters.json or the
/// materials JSON edited by `edit`.
fn scratch(name: &str, edit: impl Fn(&str, String) -> String) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("talus_kratos_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for f in std::fs::read_dir(data()).unwrap() {
        let f = f.unwrap().path();
        let file = f.file_name().unwrap().to_str().unwrap().to_string();
        let text = std::fs::read_to_string(&f).unwrap();
        std::fs::write(dir.join(&file), edit(&file, text)).unwrap();
    }
    dir
}

/// The same case written by hand: grid, wall column, Mohr-Coulomb sand of the Kratos case.
const BY_HAND: &str = r#"
[grid]
min = [0.0, 0.0]
max = [0.4, 0.175]
cell_size = 0.025
element = "triangle"
diagonal = "right"

[boundary]
left = "slip"
right = "free"
bottom = "fixed"
top = "free"

[loads]
gravity = [0.0, -9.81]

[materials.sand]
model = "mohr_coulomb"
density = 2200.0
youngs_modulus = 200e3
poisson_ratio = 0.29
friction_coefficient = 0.633

[[bodies]]
name = "column"
shape = "rectangle"
material = "sand"
min = [0.0, 0.0]
max = [0.1, 0.15]
points_per_cell = 12

[solver]
dt = 1e-3
end_time = 0.02
rel_tol = 1e-4            # Kratos' residual_relative_tolerance
"#;

#[test]
fn the_kratos_column_imports_as_the_same_case() {
    let imported = talus::kratos::translate(&data().join("ProjectParameters.json")).unwrap_or_else(|e| panic!("{e}"));
    assert!(imported.notes.is_empty(), "{:?}", imported.notes);
    let out = std::env::temp_dir().join(format!("talus_kratos_import_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let path = talus::kratos::write(&imported, &out).unwrap();
    // A second import into the same folder is refused (the first case stays).
    assert!(talus::kratos::write(&imported, &out).unwrap_err().contains("exists"));

    let case = Case::load(&path, &["solver.end_time=0.02".into()]).unwrap_or_else(|e| panic!("{e}"));
    let a = build::<2>(&case).unwrap_or_else(|e| panic!("{e}"));
    let hand = Case::from_str(BY_HAND, Path::new("hand.toml"), &[]).unwrap();
    let b = build::<2>(&hand).unwrap();
    // The grid (20 × 7 cells of 0.025 m, "/" diagonals), the conditions and the law.
    assert_eq!(a.model.mesh.structured, b.model.mesh.structured);
    assert_eq!(a.model.fixed, b.model.fixed);
    assert_eq!(a.model.gravity, b.model.gravity);
    assert_eq!(format!("{:?}", a.settings), format!("{:?}", b.settings));
    assert_eq!(a.control.dt, b.control.dt);
    match (&a.model.materials[0].law, &b.model.materials[0].law) {
        (Law::MohrCoulomb(x), Law::MohrCoulomb(y)) => {
            // φ from Kratos' radians (printed with 17 digits) and from tan φ = 0.633.
            assert!((x.hexagon.sin_phi - y.hexagon.sin_phi).abs() < 1e-15);
            assert_eq!((x.elastic, x.hexagon.cohesion, x.hexagon.sin_psi), (y.elastic, 0.0, 0.0));
        }
        other => panic!("laws {other:?}"),
    }
    // The body: 48 triangles × 12 points, mass ρ l₀ h₀ = 33 kg/m to round-off, the same points.
    let (pa, pb) = (&a.particles, &b.particles);
    assert_eq!((pa.len(), pb.len()), (576, 576));
    let mass: f64 = pa.mass.iter().sum();
    assert!((mass - 33.0).abs() < 1e-12 * 33.0, "{mass}");
    let key = |p: &talus::particles::Particles<2>| {
        let mut v: Vec<[i64; 2]> = p.x.iter().map(|x| [(x[0] * 1e12).round() as i64, (x[1] * 1e12).round() as i64]).collect();
        v.sort();
        v
    };
    assert_eq!(key(pa), key(pb), "the imported body seeds other points than the rectangle");

    // Twenty steps of the collapse: the same motion (to the round-off of a different point order).
    let run = |b: talus::case::Built<2>| {
        let mut sim = Simulation::new(b.model, b.particles, b.settings, b.control.step_control());
        sim.advance_to(0.02, &mut ()).unwrap();
        let p = &sim.particles;
        let mut u: Vec<[f64; 4]> = (0..p.len()).map(|i| [p.x[i][0] - p.u[i][0], p.x[i][1] - p.u[i][1], p.u[i][0], p.u[i][1]]).collect();
        // By the starting point, rounded to a nanometre (x − u differs in the last bits).
        u.sort_by_key(|a| [(a[0] * 1e9).round() as i64, (a[1] * 1e9).round() as i64]);
        u
    };
    let (ua, ub) = (run(a), run(b));
    let scale = ub.iter().map(|u| u[2].hypot(u[3])).fold(0.0, f64::max);
    let diff = ua.iter().zip(&ub).map(|(x, y)| (x[2] - y[2]).hypot(x[3] - y[3])).fold(0.0, f64::max);
    eprintln!("max |u| {scale:.3e} m, imported − by hand {diff:.2e} m");
    assert!(scale > 1e-4 && diff < 1e-9 * scale, "{diff} of {scale}");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn what_does_not_translate_is_named() {
    let error = |name: &str, edit: &dyn Fn(&str, String) -> String| {
        let dir = scratch(name, edit);
        let e = talus::kratos::translate(&dir.join("ProjectParameters.json")).unwrap_err();
        let _ = std::fs::remove_dir_all(&dir);
        e
    };
    let in_file = |f: &'static str, from: &'static str, to: &'static str| {
        move |file: &str, t: String| if file == f { t.replace(from, to) } else { t }
    };
    let e = error("law", &in_file("column_materials.json", "HenckyMCPlasticPlaneStrain2DLaw", "JohnsonCookThermalPlastic2DLaw"));
    assert!(
        e.contains("column_materials.json") && e.contains("properties[0].Material.constitutive_law.name") && e.contains("JohnsonCook"),
        "{e}"
    );
    let e = error("var", &in_file("column_materials.json", "\"COHESION\"", "\"COHESION_RESIDUAL\""));
    assert!(e.contains("Material.Variables.COHESION_RESIDUAL"), "{e}");
    let e = error(
        "load",
        &in_file(
            "ProjectParameters.json",
            "\"loads_process_list\": []",
            "\"loads_process_list\": [{\"python_module\": \"assign_vector_by_direction_to_condition_process\"}]",
        ),
    );
    assert!(e.contains("processes.loads_process_list[0].python_module") && e.contains("assign_vector_by_direction"), "{e}");
    // A grid of elements talus does not take (quadratic triangles), named with its file.
    let e = error("grid", &in_file("column_Grid.mdpa", "Begin Elements Element2D3N", "Begin Elements Element2D6N"));
    assert!(e.contains("column_Grid.mdpa") && e.contains("Element2D6N") && e.contains("not an unstructured grid talus takes"), "{e}");
    // A constraint on part of a side.
    let e = error("side", &|file: &str, t: String| {
        if file == "column_Grid.mdpa" { t.replacen("Begin SubModelPartNodes\n        1\n", "Begin SubModelPartNodes\n", 3) } else { t }
    });
    assert!(e.contains("constraints_process_list") && e.contains("whole side"), "{e}");
}

#[test]
fn the_command_writes_the_case_and_says_what_it_approximated() {
    // The explicit variant of the Kratos case: talus runs it implicitly, and says so.
    let dir = scratch("cli", |file: &str, t: String| {
        if file == "ProjectParameters.json" {
            t.replace("\"time_integration_method\": \"implicit\"", "\"time_integration_method\": \"explicit\"")
        } else {
            t
        }
    });
    let out = dir.join("imported");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_talus"))
        .args(["import", "kratos"])
        .arg(dir.join("ProjectParameters.json"))
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{stdout}{}", String::from_utf8_lossy(&o.stderr));
    assert!(stdout.contains("note: solver_settings.time_integration_method = \"explicit\""), "{stdout}");
    let case = std::fs::read_to_string(out.join("case.toml")).unwrap();
    assert!(case.contains("# note: solver_settings.time_integration_method"), "{case}");
    assert!(out.join("Parts_Column.msh").exists());
    let check = std::process::Command::new(env!("CARGO_BIN_EXE_talus")).arg("check").arg(out.join("case.toml")).output().unwrap();
    assert!(check.status.success(), "{}", String::from_utf8_lossy(&check.stderr));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_kratos_grid_that_is_no_lattice_imports_as_an_unstructured_grid() {
    // The seed column's grid with one floor node moved 1 mm along the floor (4 % of a cell):
    // no lattice, so the grid is written as a Gmsh mesh (`grid.mesh`) and the constrained sub
    // model parts as named groups of its boundary faces. The same nodes are held as on the
    // lattice import, the body seeds the same points, and twenty steps of the collapse move the
    // points by less than the node was moved from where the lattice run puts them (a grid
    // perturbed by δ changes the answer by O(δ)).
    let dir = scratch("unstructured", |file: &str, t: String| {
        if file == "column_Grid.mdpa" { t.replace("  2 0.0250000000 0.0000000000 0.0", "  2 0.0260000000 0.0000000000 0.0") } else { t }
    });
    let imported = talus::kratos::translate(&dir.join("ProjectParameters.json")).unwrap_or_else(|e| panic!("{e}"));
    assert!(imported.case.contains("mesh = \"background_grid.msh\""), "{}", imported.case);
    assert!(
        imported.case.contains("\"DISPLACEMENT_Bottom\" = \"fixed\"") && imported.case.contains("\"DISPLACEMENT_LeftWall\" = \"slip\"")
    );
    let out = dir.join("imported");
    let path = talus::kratos::write(&imported, &out).unwrap();
    let overrides = ["solver.end_time=0.02".to_string()];
    let a = build::<2>(&Case::load(&path, &overrides).unwrap()).unwrap_or_else(|e| panic!("{e}"));
    let lattice = talus::kratos::translate(&data().join("ProjectParameters.json")).unwrap();
    let lattice_path = talus::kratos::write(&lattice, &dir.join("lattice")).unwrap();
    let b = build::<2>(&Case::load(&lattice_path, &overrides).unwrap()).unwrap();
    assert!(a.model.mesh.structured.is_none() && b.model.mesh.structured.is_some());
    assert_eq!((a.model.mesh.n_nodes(), a.model.mesh.n_elements()), (b.model.mesh.n_nodes(), b.model.mesh.n_elements()));
    assert_eq!(a.model.mesh.nodes[1], [0.026, 0.0]);
    assert_eq!(a.model.fixed, b.model.fixed);
    assert!(a.particles.x == b.particles.x);
    let run = |b: talus::case::Built<2>| {
        let mut sim = Simulation::new(b.model, b.particles, b.settings, b.control.step_control());
        sim.advance_to(0.02, &mut ()).unwrap();
        sim.particles
    };
    let (pa, pb) = (run(a), run(b));
    let moved = pb.u.iter().map(|u| u[0].hypot(u[1])).fold(0.0, f64::max);
    let diff = pa.x.iter().zip(&pb.x).map(|(p, q)| (p[0] - q[0]).hypot(p[1] - q[1])).fold(0.0, f64::max);
    eprintln!("largest displacement {moved:.3e} m; unstructured − lattice {diff:.3e} m");
    assert!(moved > 1e-4 && diff < 1e-3, "{diff} m");
    let _ = std::fs::remove_dir_all(&dir);
}
