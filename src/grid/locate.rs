//! Point location: which element contains a point.
//!
//! Structured grids compute the cell from the coordinates (O(1)). Other meshes use uniform bins
//! over the bounding box (about one element per bin), each listing the elements whose bounding
//! box overlaps it; a query tests only the candidates of its bin.

use super::{Mesh, StructuredGrid};

#[derive(Clone, Debug)]
pub enum Locator<const D: usize> {
    None,
    Structured(StructuredGrid<D>),
    Bins(Bins<D>),
}

#[derive(Clone, Debug)]
pub struct Bins<const D: usize> {
    origin: [f64; D],
    size: [f64; D],
    n: [usize; D],
    start: Vec<u32>,
    items: Vec<u32>,
}

impl<const D: usize> Bins<D> {
    /// Flat bin index of per-axis indices.
    fn flat(&self, idx: &[usize; D]) -> usize {
        let mut k = 0;
        for a in (0..D).rev() {
            k = k * self.n[a] + idx[a];
        }
        k
    }
}

impl<const D: usize> Locator<D> {
    pub fn bins(mesh: &Mesh<D>) -> Self {
        let (lo, hi) = mesh.bounds();
        let ne = mesh.n_elements().max(1) as f64;
        let w: [f64; D] = std::array::from_fn(|k| (hi[k] - lo[k]).max(1e-300));
        // About one element per bin, bins as close to cubes as the box allows.
        let mean = w.iter().map(|v| v.ln()).sum::<f64>() / D as f64;
        let per_axis = ne.powf(1.0 / D as f64);
        let n: [usize; D] = std::array::from_fn(|k| ((per_axis * (w[k].ln() - mean).exp()).ceil() as usize).clamp(1, 4096));
        let size: [f64; D] = std::array::from_fn(|k| w[k] / n[k] as f64);
        let mut b = Bins { origin: lo, size, n, start: Vec::new(), items: Vec::new() };
        let total: usize = n.iter().product();
        let mut lists = vec![Vec::new(); total];
        for e in 0..mesh.n_elements() {
            let c = mesh.element_coords(e);
            let (mut a, mut z) = ([f64::INFINITY; D], [f64::NEG_INFINITY; D]);
            for p in &c {
                for k in 0..D {
                    a[k] = a[k].min(p[k]);
                    z[k] = z[k].max(p[k]);
                }
            }
            let cell = |v: f64, k: usize| (((v - lo[k]) / size[k]).floor().max(0.0) as usize).min(n[k] - 1);
            let first: [usize; D] = std::array::from_fn(|k| cell(a[k], k));
            let last: [usize; D] = std::array::from_fn(|k| cell(z[k], k));
            // Every bin in the box first..=last.
            let mut idx = first;
            loop {
                lists[b.flat(&idx)].push(e as u32);
                let mut k = 0;
                while k < D {
                    if idx[k] < last[k] {
                        idx[k] += 1;
                        break;
                    }
                    idx[k] = first[k];
                    k += 1;
                }
                if k == D {
                    break;
                }
            }
        }
        b.start.reserve(total + 1);
        b.start.push(0);
        for l in lists {
            b.items.extend(l);
            b.start.push(b.items.len() as u32);
        }
        Locator::Bins(b)
    }

    #[inline]
    pub fn find(&self, mesh: &Mesh<D>, x: [f64; D]) -> Option<(u32, [f64; D])> {
        match self {
            Locator::None => None,
            Locator::Structured(g) => {
                let e = g.element_at(x)?;
                mesh.natural_in(e, x).map(|xi| (e as u32, xi))
            }
            Locator::Bins(b) => {
                let tol = 1e-9;
                let mut idx = [0; D];
                for k in 0..D {
                    let f = (x[k] - b.origin[k]) / b.size[k];
                    if !(f >= -tol && f <= b.n[k] as f64 + tol) {
                        return None;
                    }
                    idx[k] = (f.max(0.0) as usize).min(b.n[k] - 1);
                }
                let k = b.flat(&idx);
                // The first candidate that holds x strictly, else the one x is least outside of
                // (within the tolerance of `natural_in`): a point on or a hair outside a shared
                // face gets the element the lattice would give it, whose gradients differ.
                let mut best: Option<(u32, [f64; D], f64)> = None;
                for &e in &b.items[b.start[k] as usize..b.start[k + 1] as usize] {
                    if let Some(xi) = mesh.natural_in(e as usize, x) {
                        let margin = mesh.inside_margin(&xi);
                        if margin >= 0.0 {
                            return Some((e, xi));
                        }
                        if best.is_none_or(|(_, _, m)| margin > m) {
                            best = Some((e, xi, margin));
                        }
                    }
                }
                best.map(|(e, xi, _)| (e, xi))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{Diagonal, ElementKind, Shape};

    fn agree<const D: usize>(s: &Mesh<D>, points: impl Iterator<Item = [f64; D]>, outside: [f64; D]) {
        let u = Mesh::from_elements(s.kind, s.nodes.clone(), s.connectivity().to_vec(), s.sides.clone());
        for x in points {
            let (es, a) = s.locate(x).unwrap();
            let (eu, b) = u.locate(x).unwrap();
            // Points on shared faces may land in either neighbour; the interpolant agrees.
            let interp = |m: &Mesh<D>, e: u32, sh: &Shape<D>| -> f64 {
                m.element(e as usize).iter().enumerate().map(|(i, &n)| sh.n[i] * m.nodes[n as usize][D - 1]).sum()
            };
            assert!((interp(s, es, &a) - interp(&u, eu, &b)).abs() < 1e-12);
        }
        assert!(u.locate(outside).is_none());
    }

    #[test]
    fn bins_agree_with_the_structured_index() {
        for kind in [ElementKind::Tri3, ElementKind::Quad4] {
            let g = StructuredGrid { origin: [0.0, 0.0], cell: [0.1, 0.1], cells: [13, 7], kind, diagonal: Diagonal::Alternate };
            let pts = (0..500).map(|k| [1.3 * ((k * 37) % 499) as f64 / 498.0, 0.7 * ((k * 91) % 499) as f64 / 498.0]);
            agree(&g.build(), pts, [1.31, 0.2]);
        }
        for kind in [ElementKind::Tet4, ElementKind::Hex8] {
            let g =
                StructuredGrid { origin: [0.0, 0.0, -0.2], cell: [0.1, 0.1, 0.1], cells: [5, 3, 4], kind, diagonal: Diagonal::Alternate };
            let pts = (0..300).map(|k| {
                [0.5 * ((k * 37) % 299) as f64 / 298.0, 0.3 * ((k * 91) % 299) as f64 / 298.0, -0.2 + 0.4 * ((k * 53) % 299) as f64 / 298.0]
            });
            agree(&g.build(), pts, [0.2, 0.31, 0.0]);
        }
    }
}
