//! A Kratos background grid recognised as a talus structured grid.
//!
//! talus builds its background grids itself (`[grid]`: corners, one cell size, an element kind
//! and, for simplices, the diagonal pattern). A Kratos grid `.mdpa` translates when its nodes are
//! exactly the lattice of such a grid — the same spacing on every axis — and its elements are the
//! lattice's cells: quadrilaterals/hexahedra, or triangles whose diagonals follow one of talus'
//! patterns ("/" everywhere: `right`, "\" everywhere: `left`, or the checkerboard `alternate`).
//! Anything else is an unstructured grid, which talus does not take yet, and is refused with what
//! did not fit.

use super::mdpa::Mdpa;
use crate::grid::Diagonal;

/// The `[grid]` of a recognised lattice.
#[derive(Clone, Debug, PartialEq)]
pub struct Lattice {
    pub min: Vec<f64>,
    pub max: Vec<f64>,
    pub cell_size: f64,
    pub cells: Vec<usize>,
    /// "triangle", "quad", "hexahedron".
    pub element: &'static str,
    pub diagonal: Option<Diagonal>,
}

/// The lattice of the grid's nodes and elements, or why it is not one.
pub fn lattice(m: &Mdpa, dim: usize) -> Result<Lattice, String> {
    if m.nodes.is_empty() {
        return Err("has no nodes".into());
    }
    let mut axes: Vec<Vec<f64>> = vec![Vec::new(); dim];
    for x in m.nodes.values() {
        for (k, axis) in axes.iter_mut().enumerate() {
            axis.push(x[k]);
        }
    }
    let mut min = Vec::new();
    let mut max = Vec::new();
    for axis in &axes {
        min.push(axis.iter().copied().fold(f64::INFINITY, f64::min));
        max.push(axis.iter().copied().fold(f64::NEG_INFINITY, f64::max));
    }
    // The spacing: the smallest positive gap between distinct coordinates on the first axis.
    let mut xs = axes[0].clone();
    xs.sort_by(f64::total_cmp);
    let span = (0..dim).map(|k| max[k] - min[k]).fold(0.0, f64::max);
    let tol = 1e-9 * span;
    let h = xs.windows(2).map(|w| w[1] - w[0]).filter(|&d| d > tol).fold(f64::INFINITY, f64::min);
    if !h.is_finite() {
        return Err("its nodes do not span the domain".into());
    }
    let mut cells = Vec::new();
    for k in 0..dim {
        let n = ((max[k] - min[k]) / h).round();
        if n < 1.0 || ((max[k] - min[k]) - n * h).abs() > 1e-6 * h {
            return Err(format!("is not a uniform lattice: axis {k} spans {} m, not a whole number of cells of {h} m", max[k] - min[k]));
        }
        cells.push(n as usize);
    }
    let index = |x: &[f64; 3]| -> Option<Vec<usize>> {
        (0..dim)
            .map(|k| {
                let f = (x[k] - min[k]) / h;
                let i = f.round();
                ((f - i).abs() <= 1e-6).then_some(i as usize)
            })
            .collect()
    };
    // The spacing as the span over the cell count (exact for the lattice's own numbers).
    let h = (max[0] - min[0]) / cells[0] as f64;
    let expected: usize = cells.iter().map(|n| n + 1).product();
    if m.nodes.len() != expected {
        return Err(format!("is not a uniform lattice: {} nodes where a {cells:?}-cell lattice has {expected}", m.nodes.len()));
    }
    for (id, x) in &m.nodes {
        if index(x).is_none() {
            return Err(format!("is not a uniform lattice: node {id} at {x:?} lies off the {h} m lattice"));
        }
    }
    let kinds: std::collections::BTreeSet<&str> = m.elements.values().map(|e| e.kind.as_str()).collect();
    let total_cells: usize = cells.iter().product();
    let kind = match kinds.iter().next() {
        Some(k) if kinds.len() == 1 => *k,
        None => return Err("has no elements".into()),
        _ => return Err(format!("mixes element types {kinds:?}")),
    };
    let (element, per_cell) = match (dim, &kind[kind.len().saturating_sub(4)..]) {
        (2, "2D3N") => ("triangle", 2),
        (2, "2D4N") => ("quad", 1),
        (3, "3D8N") => ("hexahedron", 1),
        (_, _) => {
            return Err(format!(
                "has elements {kind}, which talus' structured {dim}D grids do not build (Element2D3N, Element2D4N, Element3D8N)"
            ));
        }
    };
    if m.elements.len() != per_cell * total_cells {
        return Err(format!("has {} elements where its lattice has {} {element} cells", m.elements.len(), per_cell * total_cells));
    }
    let mut diagonal = None;
    if element == "triangle" {
        // Each triangle's cell (from its lowest-left node) and whether it holds the "/" diagonal.
        let mut right = vec![None; total_cells];
        for (id, e) in &m.elements {
            let ij: Vec<Vec<usize>> = e.nodes.iter().map(|n| m.nodes.get(n).and_then(index).unwrap_or_default()).collect();
            if ij.iter().any(|v| v.len() != 2) {
                return Err(format!("element {id} names a node the file does not hold"));
            }
            let (i, j) = (ij.iter().map(|v| v[0]).min().unwrap(), ij.iter().map(|v| v[1]).min().unwrap());
            let has = |a: usize, b: usize| ij.iter().any(|v| v[0] == a && v[1] == b);
            let is_right = has(i, j) && has(i + 1, j + 1);
            let is_left = has(i + 1, j) && has(i, j + 1);
            if is_right == is_left || i >= cells[0] || j >= cells[1] {
                return Err(format!("element {id} is not half of one lattice cell"));
            }
            let slot = &mut right[j * cells[0] + i];
            if slot.is_some_and(|r| r != is_right) {
                return Err(format!("cell ({i}, {j}) is split along both diagonals"));
            }
            *slot = Some(is_right);
        }
        diagonal = [Diagonal::Right, Diagonal::Left, Diagonal::Alternate]
            .into_iter()
            .find(|d| (0..cells[1]).all(|j| (0..cells[0]).all(|i| right[j * cells[0] + i] == Some(d.is_right(i, j)))));
        if diagonal.is_none() {
            return Err("its triangles' diagonals follow none of talus' patterns (right \"/\", left \"\\\", alternate)".into());
        }
    }
    Ok(Lattice { min, max, cell_size: h, cells, element, diagonal })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kratos::mdpa::Entity;

    fn grid(n: usize, h: f64, split: impl Fn(usize, usize) -> bool) -> Mdpa {
        let mut m = Mdpa::default();
        let id = |i: usize, j: usize| j * (n + 1) + i + 1;
        for j in 0..=n {
            for i in 0..=n {
                m.nodes.insert(id(i, j), [i as f64 * h, j as f64 * h, 0.0]);
            }
        }
        let mut e = 0;
        for j in 0..n {
            for i in 0..n {
                let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
                let tris = if split(i, j) { [[a, b, c], [a, c, d]] } else { [[a, b, d], [b, c, d]] };
                for t in tris {
                    e += 1;
                    m.elements.insert(e, Entity { kind: "Element2D3N".into(), nodes: t.to_vec() });
                }
            }
        }
        m
    }

    #[test]
    fn recognises_the_diagonal_patterns() {
        let l = lattice(&grid(4, 0.01, |_, _| true), 2).unwrap();
        assert_eq!((l.cells.clone(), l.diagonal, l.element), (vec![4, 4], Some(Diagonal::Right), "triangle"));
        assert!((l.cell_size - 0.01).abs() < 1e-15);
        assert_eq!(lattice(&grid(4, 0.01, |_, _| false), 2).unwrap().diagonal, Some(Diagonal::Left));
        let alt = |i, j| Diagonal::Alternate.is_right(i, j);
        assert_eq!(lattice(&grid(4, 0.01, alt), 2).unwrap().diagonal, Some(Diagonal::Alternate));
        let e = lattice(&grid(4, 0.01, |i, j| i == 1 && j == 2), 2).unwrap_err();
        assert!(e.contains("none of talus' patterns"), "{e}");
    }

    #[test]
    fn refuses_what_is_not_a_lattice() {
        let mut m = grid(3, 0.1, |_, _| true);
        m.nodes.get_mut(&5).unwrap()[1] += 0.03;
        let e = lattice(&m, 2).unwrap_err();
        assert!(e.contains("node 5") && e.contains("off the"), "{e}");
        let mut m = grid(3, 0.1, |_, _| true);
        m.elements.remove(&1);
        assert!(lattice(&m, 2).unwrap_err().contains("17 elements where its lattice has 18"));
    }
}
