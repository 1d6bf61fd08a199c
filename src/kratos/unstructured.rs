//! A Kratos background grid that is not a lattice, translated as an unstructured grid: its
//! elements written as a Gmsh mesh for `grid.mesh`, each constrained sub model part as a named
//! group of the grid's boundary faces (those whose nodes all belong to the part) for
//! `[boundary.groups]`.

use super::mdpa::Mdpa;
use crate::gmsh::CellKind;
use crate::grid::ElementKind;
use crate::grid::faces::local_faces;
use std::collections::{BTreeMap, HashMap};

/// The grid's elements and its boundary faces, by Kratos node ids.
pub struct MeshGrid {
    pub cells: Vec<(CellKind, Vec<usize>)>,
    /// Faces one element alone has, its nodes in that element's order.
    boundary: Vec<(CellKind, Vec<usize>)>,
}

/// The elements of a Kratos grid: one linear kind of the dimension (Element2D3N, 2D4N, 3D4N,
/// 3D8N), or why not.
pub fn mesh_grid(m: &Mdpa, dim: usize) -> Result<MeshGrid, String> {
    let mut cells = Vec::new();
    let mut kinds = std::collections::BTreeSet::new();
    for (id, e) in &m.elements {
        let kind = match (&e.kind[e.kind.len().saturating_sub(4)..], dim) {
            ("2D3N", 2) => CellKind::Triangle,
            ("2D4N", 2) => CellKind::Quad,
            ("3D4N", 3) => CellKind::Tetrahedron,
            ("3D8N", 3) => CellKind::Hexahedron,
            _ => return Err(format!("element {id} is a {}, not a linear {dim}D element talus reads", e.kind)),
        };
        if let Some(n) = e.nodes.iter().find(|n| !m.nodes.contains_key(n)) {
            return Err(format!("element {id} names node {n}, which the file does not hold"));
        }
        kinds.insert(kind.name());
        cells.push((kind, e.nodes.clone()));
    }
    if kinds.len() != 1 {
        return Err(format!("has {} element kinds ({kinds:?}); a grid is of one", kinds.len()));
    }
    let (kind, face_kind) = match cells[0].0 {
        CellKind::Triangle => (ElementKind::Tri3, CellKind::Line),
        CellKind::Quad => (ElementKind::Quad4, CellKind::Line),
        CellKind::Tetrahedron => (ElementKind::Tet4, CellKind::Triangle),
        _ => (ElementKind::Hex8, CellKind::Quad),
    };
    let mut count: HashMap<Vec<usize>, (usize, Vec<usize>)> = HashMap::new();
    for (_, nodes) in &cells {
        for f in local_faces(kind) {
            let ids: Vec<usize> = f.iter().map(|&l| nodes[l]).collect();
            let mut key = ids.clone();
            key.sort_unstable();
            count.entry(key).and_modify(|c| c.0 += 1).or_insert((1, ids));
        }
    }
    let mut boundary: Vec<(CellKind, Vec<usize>)> = count.into_values().filter(|(n, _)| *n == 1).map(|(_, ids)| (face_kind, ids)).collect();
    boundary.sort_by(|a, b| a.1.cmp(&b.1));
    Ok(MeshGrid { cells, boundary })
}

impl MeshGrid {
    /// The boundary faces whose nodes all lie in `nodes`, and the axis along which all their
    /// normals lie, if one does; an error when a node of the set is on none of them.
    pub fn faces_of(&self, m: &Mdpa, nodes: &[usize], dim: usize) -> Result<(Vec<(CellKind, Vec<usize>)>, Option<usize>), String> {
        let set: std::collections::BTreeSet<usize> = nodes.iter().copied().collect();
        let faces: Vec<(CellKind, Vec<usize>)> = self.boundary.iter().filter(|(_, f)| f.iter().all(|n| set.contains(n))).cloned().collect();
        let covered: std::collections::BTreeSet<usize> = faces.iter().flat_map(|(_, f)| f.iter().copied()).collect();
        let left = set.difference(&covered).count();
        if faces.is_empty() || left > 0 {
            return Err(format!("{left} of its {} nodes lie on no boundary face of the grid whose nodes it holds", set.len()));
        }
        let x = |n: &usize| m.nodes[n];
        let mut axes = BTreeMap::new();
        for (_, f) in &faces {
            let d = |a: usize, b: usize| -> [f64; 3] { std::array::from_fn(|k| x(&f[b])[k] - x(&f[a])[k]) };
            let n = if dim == 2 {
                let t = d(0, 1);
                [t[1], -t[0], 0.0]
            } else {
                let (u, v) = (d(0, 1), d(0, f.len() - 1));
                [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
            };
            let len = n.iter().map(|v| v * v).sum::<f64>().sqrt();
            let axis = (0..dim).find(|&k| n[k].abs() > (1.0 - 1e-9) * len);
            *axes.entry(axis).or_insert(0) += 1;
        }
        let axis = if axes.len() == 1 { *axes.keys().next().unwrap() } else { None };
        Ok((faces, axis))
    }
}
