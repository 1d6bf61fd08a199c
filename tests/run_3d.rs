//! A 3D case from the case file to ParaView output, on hexahedra and tetrahedra, both
//! formulations: the grid VTU has the 3D cells, the particle VTU every point, the mass is exact,
//! and the dropped block has fallen the free-fall distance before it lands.

use std::path::{Path, PathBuf};
use talus::case::Case;
use talus::run::{RunOptions, run};
use vtkio::model::{CellType, DataSet, Piece, VertexNumbers};

const CASE: &str = r#"
title = "small elastic block dropped in 3D"
[grid]
min = [0.0, 0.0, 0.0]
max = [0.3, 0.2, 0.4]
cell_size = 0.05
element = "hexahedron"
[boundary]
bottom = "fixed"
front = "slip"
[materials.soft]
model = "neo_hookean"
density = 1000.0
youngs_modulus = 5e4
poisson_ratio = 0.3
[[bodies]]
shape = "box"
material = "soft"
min = [0.1, 0.0, 0.2]
max = [0.2, 0.1, 0.3]
[solver]
dt = 2e-3
end_time = 0.1
[output]
every = 0.05
"#;

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("talus-test3d-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn piece(path: &Path) -> vtkio::model::UnstructuredGridPiece {
    let v = talus::output::vtk_encoding::import(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let DataSet::UnstructuredGrid { pieces, .. } = v.data else { panic!("not an unstructured grid") };
    let Piece::Inline(p) = pieces.into_iter().next().unwrap() else { panic!("not inline") };
    *p
}

#[test]
fn a_3d_case_runs_to_paraview_output_on_hexahedra_and_tetrahedra() {
    for (element, cell, nodes, per_cell) in [("hexahedron", CellType::Hexahedron, 8, 8), ("tetrahedron", CellType::Tetra, 4, 24)] {
        for formulation in ["irreducible", "mixed"] {
            let o = vec![format!("grid.element={element}"), format!("solver.formulation={formulation}")];
            let case = Case::from_str(CASE, Path::new("drop3d.toml"), &o).unwrap();
            let dir = tmp(&format!("{element}-{formulation}"));
            let s = run(&case, &RunOptions { out_dir: dir.clone(), ..Default::default() }, &mut ()).unwrap();
            assert!(s.finished, "{element} {formulation}: {:?}", s.error);
            // The block is 2 × 2 × 2 cells: 8 cells of 8 points (hexahedra) or 48 tetrahedra of 4.
            assert_eq!(s.particles, 8 * per_cell, "{element}");
            // Mass ρ V = 1000 × 0.001 kg, exact to round-off (3D: kg, not kg/m).
            assert!((s.mass - 1.0).abs() < 1e-12, "mass {}", s.mass);
            let grid = piece(&dir.join("grid.vtu"));
            let VertexNumbers::XML { connectivity, offsets } = &grid.cells.cell_verts else { panic!("not XML cells") };
            let cells = 6 * 4 * 8 * if cell == CellType::Tetra { 6 } else { 1 };
            assert_eq!(grid.cells.types.len(), cells);
            assert!(grid.cells.types.iter().all(|&t| t == cell), "{element}: cell types");
            assert_eq!(offsets.len(), cells);
            assert_eq!(connectivity.len(), cells * nodes);
            assert_eq!(grid.num_points(), 7 * 5 * 9);
            // After 0.1 s (landing happens at √(2 × 0.2 / 9.81) = 0.20 s) the block is in free
            // fall, stress-free. The trapezoidal rule started from a₀ = 0 (the points' initial
            // acceleration) moves it by u_N = g Δt² (N (N − 1)/2 + 1/4) after N steps (a₁ = g on):
            // 0.048079 m at N = 50, against ½ g t² = 0.04905 m. Tolerance: Newton's 1e-6.
            let (n_steps, dt) = (50.0, 2e-3);
            let fall = 9.81 * dt * dt * (n_steps * (n_steps - 1.0) / 2.0 + 0.25);
            let last = piece(&dir.join("particles_00002.vtu"));
            assert_eq!(last.num_points(), s.particles);
            let u = last.data.point.iter().find(|a| a.name() == "displacement").expect("displacement");
            let vtkio::model::Attribute::DataArray(d) = u else { panic!() };
            let u: Vec<f64> = d.data.clone().cast_into().unwrap();
            let uz = u.chunks(3).map(|c| c[2]).sum::<f64>() / s.particles as f64;
            let ux = u.chunks(3).map(|c| c[0].abs()).fold(0.0, f64::max);
            assert!((uz + fall).abs() < 1e-6 * fall, "{element} {formulation}: mean fall {uz} vs {fall}");
            // Nothing pushes sideways: the lateral motion is the solves' error, Newton's residual
            // test and its Krylov solves (both to 1e-6 relative) bound it at ~1e-6 of the fall.
            assert!(ux < 1e-6 * fall, "{element} {formulation}: lateral motion {ux}");
            // `talus plot` reads a 3D snapshot as its side view (x, z) and draws the run.
            let snap = talus::output::read::read_snapshot(&dir.join("particles_00000.vtu"), 0.0).unwrap();
            assert!(snap.three_d);
            assert!(snap.x.iter().all(|x| x[0] > 0.1 && x[0] < 0.2 && x[1] > 0.2 && x[1] < 0.3), "not the (x, z) side view");
            let figures = talus::plot::report::plot_run(&dir, Some(&[0.0, 0.05])).unwrap();
            assert!(!figures.is_empty() && figures.iter().all(|f| f.exists()), "{figures:?}");
            std::fs::remove_dir_all(&dir).ok();
        }
    }
}
