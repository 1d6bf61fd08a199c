//! Point location: which element contains a point.
//!
//! Structured grids compute the cell from the coordinates (O(1)). Other meshes use uniform bins
//! over the bounding box, each listing the elements whose bounding box overlaps it; a query
//! tests only the candidates of its bin.

use super::{Mesh, Shape, StructuredGrid};

#[derive(Clone, Debug)]
pub enum Locator {
    None,
    Structured(StructuredGrid),
    Bins(Bins),
}

#[derive(Clone, Debug)]
pub struct Bins {
    origin: [f64; 2],
    size: [f64; 2],
    nx: usize,
    ny: usize,
    start: Vec<u32>,
    items: Vec<u32>,
}

impl Locator {
    pub fn bins(mesh: &Mesh) -> Self {
        let (lo, hi) = mesh.bounds();
        let ne = mesh.n_elements().max(1);
        let nb = (ne as f64).sqrt().ceil() as usize;
        let (w, h) = ((hi[0] - lo[0]).max(1e-300), (hi[1] - lo[1]).max(1e-300));
        let nx = ((nb as f64 * (w / h).sqrt()).ceil() as usize).clamp(1, 4096);
        let ny = ((nb as f64 * (h / w).sqrt()).ceil() as usize).clamp(1, 4096);
        let size = [w / nx as f64, h / ny as f64];
        let mut lists = vec![Vec::new(); nx * ny];
        for e in 0..mesh.n_elements() {
            let c = mesh.element_coords(e);
            let (mut a, mut b) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
            for p in &c {
                for k in 0..2 {
                    a[k] = a[k].min(p[k]);
                    b[k] = b[k].max(p[k]);
                }
            }
            let cell = |v: f64, k: usize, n: usize| (((v - lo[k]) / size[k]).floor().max(0.0) as usize).min(n - 1);
            for j in cell(a[1], 1, ny)..=cell(b[1], 1, ny) {
                for i in cell(a[0], 0, nx)..=cell(b[0], 0, nx) {
                    lists[j * nx + i].push(e as u32);
                }
            }
        }
        let mut start = Vec::with_capacity(nx * ny + 1);
        let mut items = Vec::new();
        start.push(0);
        for l in lists {
            items.extend(l);
            start.push(items.len() as u32);
        }
        Locator::Bins(Bins { origin: lo, size, nx, ny, start, items })
    }

    #[inline]
    pub fn find(&self, mesh: &Mesh, x: [f64; 2]) -> Option<(u32, Shape)> {
        match self {
            Locator::None => None,
            Locator::Structured(g) => {
                let e = g.element_at(x)?;
                mesh.shape_in(e, x).map(|s| (e as u32, s))
            }
            Locator::Bins(b) => {
                let fx = (x[0] - b.origin[0]) / b.size[0];
                let fy = (x[1] - b.origin[1]) / b.size[1];
                let tol = 1e-9;
                if !(fx >= -tol && fy >= -tol && fx <= b.nx as f64 + tol && fy <= b.ny as f64 + tol) {
                    return None;
                }
                let i = (fx.max(0.0) as usize).min(b.nx - 1);
                let j = (fy.max(0.0) as usize).min(b.ny - 1);
                let k = j * b.nx + i;
                b.items[b.start[k] as usize..b.start[k + 1] as usize].iter().find_map(|&e| mesh.shape_in(e as usize, x).map(|s| (e, s)))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{Diagonal, ElementKind};

    #[test]
    fn bins_agree_with_the_structured_index() {
        for kind in [ElementKind::Tri3, ElementKind::Quad4] {
            let g = StructuredGrid { origin: [0.0, 0.0], cell: [0.1, 0.1], nx: 13, ny: 7, kind, diagonal: Diagonal::Alternate };
            let s = g.build();
            let u = Mesh::from_elements(kind, s.nodes.clone(), s.connectivity().to_vec(), s.sides.clone());
            for k in 0..500 {
                let x = [1.3 * ((k * 37) % 499) as f64 / 498.0, 0.7 * ((k * 91) % 499) as f64 / 498.0];
                let (_, a) = s.locate(x).unwrap();
                let (eu, b) = u.locate(x).unwrap();
                // Points on shared edges may land in either neighbour; the interpolant agrees.
                let interp = |m: &Mesh, e: u32, sh: &Shape| -> f64 {
                    m.element(e as usize).iter().enumerate().map(|(i, &n)| sh.n[i] * m.nodes[n as usize][1]).sum()
                };
                let (es, _) = s.locate(x).unwrap();
                assert!((interp(&s, es, &a) - interp(&u, eu, &b)).abs() < 1e-12);
            }
            assert!(u.locate([1.31, 0.2]).is_none());
        }
    }
}
