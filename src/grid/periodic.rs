//! Periodic structured grids: the two sides of an axis are one.
//!
//! A grid periodic along axis k identifies each node on its far side (x_k = max) with the node
//! on its near side (x_k = min) that has the same other coordinates: the elements of the last
//! cell layer take the near node's unknowns, so its displacement, velocity and pressure are the
//! near node's and the nodal sums of P2G and of the assembly add up on it. The far side's nodes
//! keep their coordinates (the seam elements' geometry is unchanged: their corners still sit at
//! x_k = max, through [`Mesh::geometric_connectivity`]) but belong to no element's unknowns, so
//! they never become active. A material point that leaves through one side re-enters through
//! the other ([`Mesh::wrap`]), with its displacement unchanged (it is the total motion).
//!
//! The period L = max − min must be at least two cells, so that no element holds a node and its
//! image.

use super::Mesh;

impl<const D: usize> Mesh<D> {
    /// Make a structured mesh periodic along `axis`; an error says why it cannot be.
    pub fn make_periodic(&mut self, axis: usize) -> Result<(), String> {
        let g = self.structured.ok_or("only a structured grid can be periodic")?;
        if axis >= D {
            return Err(format!("has no axis {axis} in {D}D"));
        }
        if g.cells[axis] < 2 {
            return Err(format!("needs at least two cells along the periodic axis (it has {})", g.cells[axis]));
        }
        if self.periods[axis].is_some() {
            return Err("is already periodic along that axis".into());
        }
        if self.geometry.is_empty() {
            self.geometry = self.conn.clone();
        }
        let n = g.cells[axis];
        // Node id → the id of its image on the near side, for the far side's nodes.
        let stride: u32 = (0..axis).map(|k| g.cells[k] as u32 + 1).product();
        let far = |id: u32| -> bool { (id / stride) % (n as u32 + 1) == n as u32 };
        for c in &mut self.conn {
            if far(*c) {
                *c -= n as u32 * stride;
            }
        }
        if self.images.is_empty() {
            self.images = (0..self.nodes.len() as u32).collect();
        }
        // In increasing order, so that a node already mapped along another axis passes its
        // image on (a doubly periodic corner's image is the first corner).
        for i in 0..self.nodes.len() as u32 {
            if far(i) {
                self.images[i as usize] = self.images[(i - n as u32 * stride) as usize];
            }
        }
        self.periods[axis] = Some(n as f64 * g.cell[axis]);
        Ok(())
    }

    /// Bring a position that left a periodic axis' range back in through the other side.
    #[inline]
    pub fn wrap(&self, x: &mut [f64; D]) {
        if let Some(g) = self.structured {
            for k in 0..D {
                if let Some(l) = self.periods[k] {
                    let lo = g.origin[k];
                    if x[k] >= lo + l {
                        x[k] -= l;
                    } else if x[k] < lo {
                        x[k] += l;
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::grid::{Diagonal, ElementKind, StructuredGrid};

    #[test]
    fn the_far_side_takes_the_near_side_s_nodes_and_keeps_its_geometry() {
        for kind in [ElementKind::Tri3, ElementKind::Quad4] {
            let g = StructuredGrid { origin: [0.0, 0.0], cell: [0.1, 0.2], cells: [4, 3], kind, diagonal: Diagonal::Alternate };
            let plain = g.build();
            let mut m = g.build();
            m.make_periodic(0).unwrap();
            for e in 0..m.n_elements() {
                assert_eq!(m.corners(e), plain.corners(e), "{kind:?}: geometry of element {e}");
                for &i in m.element(e) {
                    assert!(m.nodes[i as usize][0] < 0.4 - 1e-12, "{kind:?}: element {e} holds far node {i}");
                }
            }
            let mut x = [0.4, 0.3];
            m.wrap(&mut x);
            assert_eq!(x, [0.0, 0.3]);
            let mut x = [-0.01, 0.3];
            m.wrap(&mut x);
            assert!((x[0] - 0.39).abs() < 1e-15);
            assert!(m.make_periodic(1).is_ok() && m.periods == [Some(4.0 * 0.1), Some(3.0 * 0.2)]);
            // Doubly periodic: the corner (max, max) is node 0's.
            let top_right = g.node_at([4, 3]);
            assert!(!m.connectivity().contains(&top_right));
            assert!(m.connectivity().contains(&0));
            assert_eq!((m.image(top_right as usize), m.image(g.node_at([4, 1]) as usize)), (0, g.node_at([0, 1]) as usize));
            assert_eq!(m.image(g.node_at([2, 1]) as usize), g.node_at([2, 1]) as usize);
        }
        let g = StructuredGrid { origin: [0.0; 3], cell: [0.1; 3], cells: [1, 2, 2], kind: ElementKind::Hex8, diagonal: Diagonal::Right };
        assert!(g.build().make_periodic(0).unwrap_err().contains("two cells"));
    }
}
