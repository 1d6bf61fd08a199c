//! Structured box grids: n₁ × … × n_D rectangular cells, each one cube element (Q4, H8) or split
//! into simplices (2 triangles, 6 tetrahedra).
//!
//! Nodes are numbered with the first axis fastest: node(i, j[, k]) = (k (n₂ + 1) + j)(n₁ + 1) + i.
//! Cell c = (k n₂ + j) n₁ + i holds element c (cubes), 2c and 2c + 1 (triangles: lower, upper)
//! or 6c … 6c + 5 (tetrahedra).
//!
//! **Simplex splits.** A square is cut along a diagonal: "/" ([`Diagonal::Right`]), "\"
//! ([`Diagonal::Left`]), or the two alternating in a checkerboard ([`Diagonal::Alternate`]). A
//! cube is cut into the six tetrahedra of the Kuhn (Freudenthal) split, which share its main
//! diagonal from the corner (0, 0, 0) to (1, 1, 1): tetrahedron σ, for each ordering σ of the
//! three axes, has the vertices 0, e_σ₁, e_σ₁ + e_σ₂, (1, 1, 1). Every face is split along the
//! diagonal through the face's lowest and highest corner, so the same split in every cell is
//! conforming; it is symmetric under any permutation of the axes. `Left` mirrors it in x
//! (the diagonal from (1, 0, 0) to (0, 1, 1)); `Alternate` mirrors cell (i, j, k) in each axis
//! whose index is odd, which keeps faces matching (a face's split depends only on the parity of
//! the indices along it) and makes the mesh symmetric under reflection in every other grid plane
//! — the 3D counterpart of the 2D checkerboard.
//!
//! Sides: in 2D `left`, `right` (x), `bottom`, `top` (y); in 3D `left`, `right` (x), `front`,
//! `back` (y), `bottom`, `top` (z).

use super::{ElementKind, Family, Mesh, Side};
use crate::math::dim::side_names;

/// How a square or cube cell is split into simplices.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Diagonal {
    /// Along (0, 0)–(1, 1), "/"; in 3D the Kuhn split along (0, 0, 0)–(1, 1, 1).
    Right,
    /// Along (1, 0)–(0, 1), "\"; in 3D the Kuhn split mirrored in x.
    Left,
    /// Mirrored in every axis with an odd cell index: a checkerboard of right and left.
    Alternate,
}

impl Diagonal {
    /// Whether square cell (i, j) uses the "/" diagonal.
    #[inline]
    pub fn is_right(self, i: usize, j: usize) -> bool {
        match self {
            Diagonal::Right => true,
            Diagonal::Left => false,
            Diagonal::Alternate => (i + j).is_multiple_of(2),
        }
    }

    /// The axes in which cell `idx` is mirrored (bit k: axis k).
    #[inline]
    fn mirror<const D: usize>(self, idx: &[usize; D]) -> usize {
        match self {
            Diagonal::Right => 0,
            Diagonal::Left => 1,
            Diagonal::Alternate => (0..D).filter(|&k| idx[k] % 2 == 1).fold(0, |m, k| m | 1 << k),
        }
    }
}

/// The six orderings of the axes, in the order of the tetrahedra of a cell.
const PERMUTATIONS: [[usize; 3]; 6] = [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]];

/// Description of a structured grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StructuredGrid<const D: usize> {
    pub origin: [f64; D],
    pub cell: [f64; D],
    pub cells: [usize; D],
    pub kind: ElementKind,
    pub diagonal: Diagonal,
}

impl<const D: usize> StructuredGrid<D> {
    /// Node id of grid point `idx`.
    #[inline]
    pub fn node_at(&self, idx: [usize; D]) -> u32 {
        let mut id = 0;
        for k in (0..D).rev() {
            id = id * (self.cells[k] + 1) + idx[k];
        }
        id as u32
    }

    fn n_cells(&self) -> usize {
        self.cells.iter().product()
    }

    fn n_grid_nodes(&self) -> usize {
        self.cells.iter().map(|n| n + 1).product()
    }

    /// Node id of corner `bits` (bit k: +1 in axis k) of cell `idx`, mirrored by `mirror`.
    fn corner(&self, idx: &[usize; D], bits: usize, mirror: usize) -> u32 {
        let mut at = *idx;
        for k in 0..D {
            if (bits ^ mirror) >> k & 1 == 1 {
                at[k] += 1;
            }
        }
        self.node_at(at)
    }

    /// Build the mesh.
    pub fn build(self) -> Mesh<D> {
        assert_eq!(self.kind.dim(), D, "a {} grid in {D} dimensions", self.kind.name());
        let mut nodes = Vec::with_capacity(self.n_grid_nodes());
        for id in 0..self.n_grid_nodes() {
            let idx = self.unflatten(id, |k| self.cells[k] + 1);
            nodes.push(std::array::from_fn(|k| self.origin[k] + idx[k] as f64 * self.cell[k]));
        }
        let mut conn = Vec::with_capacity(self.n_cells() * self.kind.nodes() * if self.kind == ElementKind::Tet4 { 6 } else { 1 });
        for c in 0..self.n_cells() {
            let idx = self.unflatten(c, |k| self.cells[k]);
            self.cell_elements(&idx, &mut conn);
        }
        let mut sides = Vec::new();
        for (k, (lo, hi)) in side_names(D).iter().enumerate() {
            for (name, at, sign) in [(lo, 0, -1.0), (hi, self.cells[k], 1.0)] {
                let mut normal = [0.0; D];
                normal[k] = sign;
                let ids =
                    (0..self.n_grid_nodes()).filter(|&id| self.unflatten(id, |a| self.cells[a] + 1)[k] == at).map(|id| id as u32).collect();
                sides.push(Side { name: name.to_string(), nodes: ids, normal });
            }
        }
        Mesh::with(self.kind, nodes, conn, sides, Some(self))
    }

    /// Multi-index of a flat id with extents `n(k)` (first axis fastest).
    fn unflatten(&self, mut id: usize, n: impl Fn(usize) -> usize) -> [usize; D] {
        let mut idx = [0; D];
        for k in 0..D {
            idx[k] = id % n(k);
            id /= n(k);
        }
        idx
    }

    /// The elements of one cell, appended to `conn` (positively oriented, VTK node order).
    fn cell_elements(&self, idx: &[usize; D], conn: &mut Vec<u32>) {
        let corner = |bits: usize, mirror: usize| self.corner(idx, bits, mirror);
        match (self.kind, D) {
            (ElementKind::Quad4, _) => conn.extend([0b00, 0b01, 0b11, 0b10].map(|b| corner(b, 0))),
            (ElementKind::Hex8, _) => conn.extend([0b000, 0b001, 0b011, 0b010, 0b100, 0b101, 0b111, 0b110].map(|b| corner(b, 0))),
            (ElementKind::Tri3, _) => {
                let (n00, n10, n11, n01) = (corner(0b00, 0), corner(0b01, 0), corner(0b11, 0), corner(0b10, 0));
                if self.diagonal.is_right(idx[0], idx[1 % D]) {
                    conn.extend([n00, n10, n11, n00, n11, n01]);
                } else {
                    conn.extend([n00, n10, n01, n10, n11, n01]);
                }
            }
            (ElementKind::Tet4, _) => {
                let mirror = self.diagonal.mirror(idx);
                // An odd number of mirrors reverses the orientation: swap two vertices.
                let flip = mirror.count_ones() % 2 == 1;
                for p in PERMUTATIONS {
                    let b1 = 1 << p[0];
                    let b2 = b1 | 1 << p[1];
                    let mut t = [corner(0, mirror), corner(b1, mirror), corner(b2, mirror), corner(0b111, mirror)];
                    // Vertices 0, e_σ₁, e_σ₁ + e_σ₂, (1,1,1) are positively oriented for an even σ.
                    let even = matches!(p, [0, 1, 2] | [1, 2, 0] | [2, 0, 1]);
                    if even == flip {
                        t.swap(1, 2);
                    }
                    conn.extend(t);
                }
            }
        }
    }

    /// Candidate element containing x (None outside the grid).
    #[inline]
    pub fn element_at(&self, x: [f64; D]) -> Option<usize> {
        let tol = 1e-9;
        let mut f = [0.0; D];
        let mut idx = [0usize; D];
        for k in 0..D {
            f[k] = (x[k] - self.origin[k]) / self.cell[k];
            if f[k] < -tol || f[k] > self.cells[k] as f64 + tol || !f[k].is_finite() {
                return None;
            }
            idx[k] = (f[k].floor().max(0.0) as usize).min(self.cells[k] - 1);
        }
        let mut c = 0;
        for k in (0..D).rev() {
            c = c * self.cells[k] + idx[k];
        }
        Some(match self.kind.family() {
            Family::Cube => c,
            Family::Simplex if D == 2 => {
                let (xi, eta) = (f[0] - idx[0] as f64, f[1 % D] - idx[1 % D] as f64);
                let upper = if self.diagonal.is_right(idx[0], idx[1 % D]) { eta > xi } else { xi + eta > 1.0 };
                2 * c + upper as usize
            }
            Family::Simplex => {
                // In the (un-mirrored) unit cube, tetrahedron σ holds the points whose local
                // coordinates decrease along σ: sort the axes by coordinate.
                let mirror = self.diagonal.mirror(&idx);
                let mut local = [0.0; 3];
                for k in 0..D.min(3) {
                    let l = f[k] - idx[k] as f64;
                    local[k] = if mirror >> k & 1 == 1 { 1.0 - l } else { l };
                }
                let mut order = [0usize, 1, 2];
                order.sort_by(|&a, &b| local[b].partial_cmp(&local[a]).unwrap_or(std::cmp::Ordering::Equal));
                let t = PERMUTATIONS.iter().position(|p| *p == order).unwrap_or(0);
                6 * c + t
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_point_is_found_in_its_element() {
        for kind in [ElementKind::Tri3, ElementKind::Quad4] {
            for diagonal in [Diagonal::Right, Diagonal::Left, Diagonal::Alternate] {
                let g = StructuredGrid { origin: [-1.0, 0.5], cell: [0.25, 0.2], cells: [8, 5], kind, diagonal };
                let m = g.build();
                let total: f64 = (0..m.n_elements()).map(|e| m.element_measure(e)).sum();
                assert!((total - 2.0 * 1.0).abs() < 1e-12, "area {total}");
                for k in 0..997 {
                    let x = [-1.0 + 2.0 * ((k * 37) % 997) as f64 / 996.0, 0.5 + ((k * 91) % 997) as f64 / 996.0];
                    let (e, s) = m.locate(x).expect("inside");
                    // The structured index agrees with a brute-force search.
                    assert!(m.shape_in(e as usize, x).is_some());
                    let xr: f64 = m.element(e as usize).iter().enumerate().map(|(a, &n)| s.n[a] * m.nodes[n as usize][0]).sum();
                    assert!((xr - x[0]).abs() < 1e-12);
                }
                assert!(m.locate([1.01, 1.0]).is_none());
                assert!(m.locate([0.0, 0.49]).is_none());
                assert!(m.locate([1.0, 1.5]).is_some(), "the far corner belongs to the grid");
            }
        }
    }

    #[test]
    fn tetrahedra_and_hexahedra_fill_the_box_conformingly() {
        for kind in [ElementKind::Tet4, ElementKind::Hex8] {
            for diagonal in [Diagonal::Right, Diagonal::Left, Diagonal::Alternate] {
                let g = StructuredGrid { origin: [-1.0, 0.5, 0.0], cell: [0.25, 0.2, 0.5], cells: [4, 3, 2], kind, diagonal };
                let m = g.build();
                assert_eq!(m.n_elements(), 24 * if kind == ElementKind::Tet4 { 6 } else { 1 });
                assert_eq!(m.n_nodes(), 5 * 4 * 3);
                // Every element positively oriented and the volumes add up to the box's.
                let mut total = 0.0;
                for e in 0..m.n_elements() {
                    let c = m.element_coords(e);
                    // Edges from node 0: to nodes 1, 2, 3 (tet) or along x, y, z (hex: 1, 3, 4).
                    let edge = if kind == ElementKind::Tet4 { [1, 2, 3] } else { [1, 3, 4] };
                    let j: [[f64; 3]; 3] = std::array::from_fn(|r| std::array::from_fn(|k| c[edge[k]][r] - c[0][r]));
                    let det = crate::math::dim::det(&j);
                    assert!(det > 0.0, "{kind:?} {diagonal:?} element {e}: det {det}");
                    total += m.element_measure(e);
                }
                assert!((total - 1.0 * 0.6 * 1.0).abs() < 1e-12, "volume {total}");
                // Conforming: every interior face is shared by exactly two elements.
                if kind == ElementKind::Tet4 {
                    let mut faces = std::collections::HashMap::new();
                    for e in 0..m.n_elements() {
                        let n = m.element(e);
                        for skip in 0..4 {
                            let mut f: Vec<u32> = (0..4).filter(|&a| a != skip).map(|a| n[a]).collect();
                            f.sort();
                            *faces.entry(f).or_insert(0) += 1;
                        }
                    }
                    let boundary = faces.values().filter(|&&c| c == 1).count();
                    assert!(faces.values().all(|&c| c <= 2));
                    // Two triangles on each of the 2 (4·3 + 4·2 + 3·2) = 52 boundary squares.
                    assert_eq!(boundary, 2 * (4 * 3 + 4 * 2 + 3 * 2) * 2, "{diagonal:?}");
                }
                for k in 0..499 {
                    let x = [
                        -1.0 + ((k * 37) % 499) as f64 / 498.0,
                        0.5 + 0.6 * ((k * 91) % 499) as f64 / 498.0,
                        ((k * 53) % 499) as f64 / 498.0,
                    ];
                    let (e, s) = m.locate(x).expect("inside");
                    assert!(m.shape_in(e as usize, x).is_some());
                    for c in 0..3 {
                        let xr: f64 = m.element(e as usize).iter().enumerate().map(|(a, &n)| s.n[a] * m.nodes[n as usize][c]).sum();
                        assert!((xr - x[c]).abs() < 1e-12);
                    }
                }
                assert!(m.locate([0.01, 0.6, 1.01]).is_none());
                assert_eq!(
                    m.sides.iter().map(|s| s.name.as_str()).collect::<Vec<_>>(),
                    ["left", "right", "front", "back", "bottom", "top"]
                );
                assert_eq!(m.side("top").unwrap().nodes.len(), 5 * 4);
            }
        }
    }
}
