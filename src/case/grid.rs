//! `[grid]`: the background mesh — a structured box of cubic cells (`min`, `max`,
//! `cell_size`, `element`, `diagonal`) or an unstructured Gmsh mesh (`mesh`), periodic axes and
//! the basis the points see.

use super::CaseError;
use super::build::Checker;
use super::footprint;
use super::schema::{BasisName, ElementName, GridSpec};
use crate::gmsh::CellKind;
use crate::grid::{Diagonal, Domain, ElementKind, Family, Mesh, StructuredGrid};
use crate::math::dim::AXES;
use std::collections::BTreeMap;
use std::path::Path;

/// The grid and what seeding and checks need of it.
pub(super) struct Grid<const D: usize> {
    pub mesh: Mesh<D>,
    /// The cell size h that bodies are seeded at (a mesh's characteristic size by default).
    pub h: f64,
    /// The bounding box.
    pub lo: [f64; D],
    pub hi: [f64; D],
    pub kind: ElementKind,
    pub diagonal: Diagonal,
    pub periodic: [bool; D],
}

/// The dimension of a `grid.mesh` file: 3 when it holds 3D elements, else 2.
pub(super) fn mesh_dimension(c: &Checker, dir: &Path, file: &str) -> Result<usize, CaseError> {
    let path = dir.join(file);
    let three = crate::gmsh::read(&path, 3).map_err(|m| c.err("grid.mesh", file, format!("{}: {m}", path.display())))?;
    Ok(if three.cells.is_empty() && three.skipped.is_empty() { 2 } else { 3 })
}

pub(super) fn grid<const D: usize>(c: &Checker, g: &GridSpec, periodic_axes: &[String], dir: &Path) -> Result<Grid<D>, CaseError> {
    let mut grid = match &g.mesh {
        Some(file) => unstructured(c, g, dir, file)?,
        None => structured(c, g)?,
    };
    for (i, axis) in periodic_axes.iter().enumerate() {
        let key = format!("boundary.periodic[{i}]");
        let k = AXES[..D].iter().position(|a| a == axis);
        let k = k.ok_or_else(|| c.err(&key, axis, format!("is not an axis of this {D}D grid (one of {:?})", &AXES[..D])))?;
        c.require(!grid.periodic[k], &key, axis, "is named twice")?;
        grid.mesh.make_periodic(k).map_err(|m| c.err(&key, axis, m))?;
        grid.periodic[k] = true;
    }
    let domain = match g.basis {
        BasisName::Linear => None,
        BasisName::Gimp => Some(Domain::Undeformed),
        BasisName::Cpgimp => Some(Domain::Deforming),
    };
    if let Some(domain) = domain {
        grid.mesh.use_gimp(domain).map_err(|m| c.err("grid.basis", g.basis, m))?;
    }
    Ok(grid)
}

/// The memory check of a run on a grid of `nodes` and `elements` with up to `points` material
/// points.
pub(super) fn fits(
    c: &Checker,
    key: &str,
    value: &dyn std::fmt::Debug,
    d: usize,
    nodes: f64,
    elements: f64,
    points: f64,
) -> Result<(), CaseError> {
    // (Without the CG scratch: a fixed 80 MB does not decide whether a case fits.)
    let memory = footprint::bytes(d, nodes, elements, points, false);
    match footprint::available() {
        Some(free) if memory > free => Err(c.err(
            key,
            value,
            format!(
                "needs about {} ({elements} elements{}), more than the {} this machine has free",
                footprint::human(memory),
                if points > 0.0 { format!(", up to {points:.3e} points") } else { String::new() },
                footprint::human(free)
            ),
        )),
        _ => Ok(()),
    }
}

fn structured<const D: usize>(c: &Checker, g: &GridSpec) -> Result<Grid<D>, CaseError> {
    let gmin: [f64; D] = c.vector("grid.min", &g.min)?;
    let gmax: [f64; D] = c.vector("grid.max", &g.max)?;
    let h = g.cell_size.ok_or_else(|| c.err("grid.cell_size", "missing", "a box grid needs its cell size (m)"))?;
    c.positive("grid.cell_size", h)?;
    for k in 0..D {
        c.require(gmax[k] > gmin[k], "grid.max", &g.max, &format!("must exceed grid.min in {}", AXES[k]))?;
    }
    let mut cells = [0usize; D];
    for k in 0..D {
        let n = (gmax[k] - gmin[k]) / h;
        c.require(
            (n - n.round()).abs() < 1e-6 * n.max(1.0) && n.round() >= 1.0,
            "grid.cell_size",
            h,
            &format!("does not divide the grid's {} extent {} m ({n:.4} cells)", AXES[k], gmax[k] - gmin[k]),
        )?;
        cells[k] = n.round() as usize;
    }
    let total_cells = cells.iter().map(|&n| n as f64).product::<f64>();
    c.require(total_cells <= 5e7, "grid.cell_size", h, "gives more than 5e7 cells")?;
    let family = match g.element {
        None | Some(ElementName::Triangle) | Some(ElementName::Tetrahedron) => Family::Simplex,
        Some(ElementName::Quad) | Some(ElementName::Hexahedron) => Family::Cube,
    };
    let kind = ElementKind::of(family, D);
    if let Some(e) = g.element {
        let dim_of = match e {
            ElementName::Triangle | ElementName::Quad => 2,
            _ => 3,
        };
        c.require(dim_of == D, "grid.element", e, &format!("is a {dim_of}D element; this grid is {D}D (use {:?})", kind.name()))?;
    }
    let elements = total_cells * kind.elements_per_cell() as f64;
    let nodes = cells.iter().map(|&n| n as f64 + 1.0).product::<f64>();
    fits(c, "grid.cell_size", &h, D, nodes, elements, 0.0)?;
    let diagonal = g.diagonal;
    let mesh = StructuredGrid { origin: gmin, cell: [h; D], cells, kind, diagonal }.build();
    Ok(Grid { mesh, h, lo: gmin, hi: gmax, kind, diagonal, periodic: [false; D] })
}

fn unstructured<const D: usize>(c: &Checker, g: &GridSpec, dir: &Path, file: &str) -> Result<Grid<D>, CaseError> {
    let only = "takes the grid from the mesh: give either `mesh` or the box `min`, `max`";
    c.require(g.min.is_empty(), "grid.min", &g.min, only)?;
    c.require(g.max.is_empty(), "grid.max", &g.max, only)?;
    c.require(g.element.is_none(), "grid.element", g.element, "comes from the mesh's elements (leave it out with `mesh`)")?;
    let path = dir.join(file);
    let at = |m: String| c.err("grid.mesh", file, format!("{}: {m}", path.display()));
    let cells = crate::gmsh::read(&path, D).map_err(at)?;
    if let Some((t, n)) = cells.skipped.iter().next() {
        return Err(at(format!(
            "holds {n} {D}D elements of Gmsh type {t}; a grid is linear triangles, quadrilaterals, tetrahedra or hexahedra (mesh with order 1)"
        )));
    }
    let mut kinds: Vec<CellKind> = cells.cells.iter().map(|e| e.kind).collect();
    kinds.sort_by_key(|k| k.nodes());
    kinds.dedup();
    let [cell_kind] = kinds[..] else {
        let names: Vec<&str> = kinds.iter().map(|k| k.name()).collect();
        return Err(at(if names.is_empty() {
            format!("has no {D}D elements")
        } else {
            format!("mixes {} elements; a grid is of one kind (Gmsh: Mesh.RecombineAll for quadrilaterals only)", names.join(" and "))
        }));
    };
    let kind = match cell_kind {
        CellKind::Triangle => ElementKind::Tri3,
        CellKind::Quad => ElementKind::Quad4,
        CellKind::Tetrahedron => ElementKind::Tet4,
        CellKind::Hexahedron => ElementKind::Hex8,
        CellKind::Line => unreachable!("read as {D}D elements"),
    };
    // Nodes numbered in the order of their Gmsh tags.
    let mut index: BTreeMap<u64, [f64; 3]> = BTreeMap::new();
    for e in &cells.cells {
        for (t, x) in e.tags.iter().zip(&e.nodes) {
            index.insert(*t, *x);
        }
    }
    let mut nodes = Vec::with_capacity(index.len());
    for x in index.values() {
        if D == 2 && x[2].abs() > 1e-9 * (1.0 + x[0].abs().max(x[1].abs())) {
            return Err(at(format!("is a 2D mesh with a node off the plane z = 0 (at {x:?})")));
        }
        nodes.push(std::array::from_fn(|k| x[k]));
    }
    let id: BTreeMap<u64, u32> = index.keys().enumerate().map(|(i, &t)| (t, i as u32)).collect();
    let conn: Vec<u32> = cells.cells.iter().flat_map(|e| e.tags.iter().map(|t| id[t])).collect();
    // The physical groups of faces, by name (or tag when unnamed).
    let faces = crate::gmsh::read(&path, D - 1).map_err(at)?;
    let mut groups: BTreeMap<i32, Vec<Vec<u32>>> = BTreeMap::new();
    for f in &faces.cells {
        let Some(t) = f.group else { continue };
        let ids = f.tags.iter().map(|t| id.get(t).copied()).collect::<Option<Vec<u32>>>();
        let ids = ids.ok_or_else(|| at(format!("physical group {t} has a face on nodes no {D}D element has")))?;
        groups.entry(t).or_default().push(ids);
    }
    let named: Vec<(String, Vec<Vec<u32>>)> =
        groups.into_iter().map(|(t, f)| (faces.names.get(&((D - 1) as i32, t)).cloned().unwrap_or_else(|| t.to_string()), f)).collect();
    fits(c, "grid.mesh", &file, D, nodes.len() as f64, (conn.len() / kind.nodes()) as f64, 0.0)?;
    let mesh = crate::grid::unstructured::mesh::<D>(kind, nodes, conn, &named).map_err(at)?;
    let h = match g.cell_size {
        Some(h) => {
            c.positive("grid.cell_size", h)?;
            h
        }
        None => mesh.characteristic_size(),
    };
    let (lo, hi) = mesh.bounds();
    Ok(Grid { mesh, h, lo, hi, kind, diagonal: g.diagonal, periodic: [false; D] })
}
