//! Structured rectangular grids: nx × ny square (or rectangular) cells, each a Q4 or split into
//! two T3 along a diagonal.
//!
//! Nodes are numbered row by row, node(i, j) = j (nx + 1) + i. Elements of cell (i, j) are
//! numbered c = j nx + i (quads) or 2c (lower triangle) and 2c + 1 (upper triangle). The four
//! grid sides are named `left`, `right`, `bottom`, `top`.

use super::{ElementKind, Mesh, Side, locate::Locator};

/// How a square cell is split into two triangles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Diagonal {
    /// Along (i, j)–(i+1, j+1), "/".
    Right,
    /// Along (i+1, j)–(i, j+1), "\".
    Left,
    /// Right and left in a checkerboard.
    Alternate,
}

impl Diagonal {
    /// Whether cell (i, j) uses the "/" diagonal.
    #[inline]
    pub fn is_right(self, i: usize, j: usize) -> bool {
        match self {
            Diagonal::Right => true,
            Diagonal::Left => false,
            Diagonal::Alternate => (i + j) % 2 == 0,
        }
    }
}

/// Description of a structured grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StructuredGrid {
    pub origin: [f64; 2],
    pub cell: [f64; 2],
    pub nx: usize,
    pub ny: usize,
    pub kind: ElementKind,
    pub diagonal: Diagonal,
}

impl StructuredGrid {
    pub fn node(&self, i: usize, j: usize) -> u32 {
        (j * (self.nx + 1) + i) as u32
    }

    /// Build the mesh.
    pub fn build(self) -> Mesh {
        let mut nodes = Vec::with_capacity((self.nx + 1) * (self.ny + 1));
        for j in 0..=self.ny {
            for i in 0..=self.nx {
                nodes.push([self.origin[0] + i as f64 * self.cell[0], self.origin[1] + j as f64 * self.cell[1]]);
            }
        }
        let mut conn = Vec::new();
        for j in 0..self.ny {
            for i in 0..self.nx {
                let (n00, n10, n11, n01) = (self.node(i, j), self.node(i + 1, j), self.node(i + 1, j + 1), self.node(i, j + 1));
                match self.kind {
                    ElementKind::Quad4 => conn.extend([n00, n10, n11, n01]),
                    ElementKind::Tri3 if self.diagonal.is_right(i, j) => conn.extend([n00, n10, n11, n00, n11, n01]),
                    ElementKind::Tri3 => conn.extend([n00, n10, n01, n10, n11, n01]),
                }
            }
        }
        let side = |name: &str, normal: [f64; 2], nodes: Vec<u32>| Side { name: name.into(), nodes, normal };
        let sides = vec![
            side("left", [-1.0, 0.0], (0..=self.ny).map(|j| self.node(0, j)).collect()),
            side("right", [1.0, 0.0], (0..=self.ny).map(|j| self.node(self.nx, j)).collect()),
            side("bottom", [0.0, -1.0], (0..=self.nx).map(|i| self.node(i, 0)).collect()),
            side("top", [0.0, 1.0], (0..=self.nx).map(|i| self.node(i, self.ny)).collect()),
        ];
        let mut m =
            Mesh { kind: self.kind, nodes, conn, sides, tri: Vec::new(), locator: Locator::Structured(self), structured: Some(self) };
        m.precompute();
        m
    }

    /// Candidate element containing x (None outside the grid).
    #[inline]
    pub fn element_at(&self, x: [f64; 2]) -> Option<usize> {
        let fx = (x[0] - self.origin[0]) / self.cell[0];
        let fy = (x[1] - self.origin[1]) / self.cell[1];
        let tol = 1e-9;
        if fx < -tol || fy < -tol || fx > self.nx as f64 + tol || fy > self.ny as f64 + tol || !fx.is_finite() || !fy.is_finite() {
            return None;
        }
        let i = (fx.floor().max(0.0) as usize).min(self.nx - 1);
        let j = (fy.floor().max(0.0) as usize).min(self.ny - 1);
        let c = j * self.nx + i;
        Some(match self.kind {
            ElementKind::Quad4 => c,
            ElementKind::Tri3 => {
                let (xi, eta) = (fx - i as f64, fy - j as f64);
                let upper = if self.diagonal.is_right(i, j) { eta > xi } else { xi + eta > 1.0 };
                2 * c + upper as usize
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
                let g = StructuredGrid { origin: [-1.0, 0.5], cell: [0.25, 0.2], nx: 8, ny: 5, kind, diagonal };
                let m = g.build();
                let total: f64 = (0..m.n_elements()).map(|e| m.element_area(e)).sum();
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
}
