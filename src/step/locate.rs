//! Phase 1: locate every material point in the background mesh and group the points by element
//! — by the support of the mesh's basis: an element, or a GIMP stencil ([`crate::grid::gimp`]),
//! whose points also get their domain's half-widths here.
//!
//! The grouping is a stable counting sort by element id: within an element the points keep their
//! storage order. Every later loop runs over elements in increasing id and over their points in
//! that order, so all sums are done in one fixed order whatever the thread count.
//!
//! **Storage order.** The assembly reads each point's history in element order and G2P reads the
//! trial states (kept in element order) in storage order, so points whose storage is far from
//! their element order make both jump through memory. When more than a quarter of the points
//! that follow each other in element order do not follow each other in storage
//! ([`Located::scattered`]), the step stores the points in element order
//! ([`crate::particles::Particles::permute`]; each keeps its id). The test looks at the state
//! only, so a resumed run re-sorts where the uninterrupted one did. On the imported wall column
//! (22,800 points, one thread) sorting cut G2P by 17% and a step at Δt = 1e-5 s by 8%
//! (`scripts/kratos_speed.sh`'s case, run side by side).

use crate::grid::{MAX_NODES, Mesh, Shape};
use crate::math::dim::pad;
use crate::particles::Particles;
use rayon::prelude::*;

#[derive(Clone, Debug)]
pub struct Located<const D: usize> {
    /// Element of each point.
    pub elem: Vec<u32>,
    /// Natural coordinates of each point in its element: with the element they give its shape
    /// functions and gradients ([`Mesh::shape`]), which every phase recomputes where it needs
    /// them rather than storing 8 values and 24 gradients per point.
    pub xi: Vec<[f64; D]>,
    /// Half-widths of each point's domain under the GIMP basis (fixed for the step); empty
    /// under the linear basis.
    pub half: Vec<[f64; D]>,
    /// Point ids grouped by element.
    pub order: Vec<u32>,
    /// Elements holding at least one point, in increasing id.
    pub active: Vec<u32>,
    /// Points of active element k: `order[start[k]..start[k + 1]]`.
    pub start: Vec<u32>,
    /// Where each point stands in `order` (the inverse permutation).
    pub slot: Vec<u32>,
}

impl<const D: usize> Default for Located<D> {
    fn default() -> Self {
        Self {
            elem: Vec::new(),
            xi: Vec::new(),
            half: Vec::new(),
            order: Vec::new(),
            active: Vec::new(),
            start: Vec::new(),
            slot: Vec::new(),
        }
    }
}

impl<const D: usize> Located<D> {
    /// Whether the storage order of the points is far from their element order (see the
    /// module notes): more than a quarter of the points consecutive in `order` are not
    /// consecutive in storage.
    pub fn scattered(&self) -> bool {
        let breaks = self.order.windows(2).filter(|w| w[1] != w[0] + 1).count();
        4 * breaks > self.order.len()
    }

    /// Point p's domain half-widths (zero under the linear basis, which has none).
    #[inline]
    pub fn half(&self, p: usize) -> [f64; D] {
        self.half.get(p).copied().unwrap_or([0.0; D])
    }

    /// Point p's shape functions and gradients on its support.
    #[inline]
    pub fn shape(&self, mesh: &Mesh<D>, p: usize) -> Shape<D> {
        mesh.support_shape(self.elem[p] as usize, &self.xi[p], &self.half(p))
    }

    /// Point p's shape function values on its support.
    #[inline]
    pub fn values(&self, mesh: &Mesh<D>, p: usize) -> [f64; MAX_NODES] {
        mesh.support_values(self.elem[p] as usize, &self.xi[p], &self.half(p))
    }

    /// The value of point p's shape function a on its support.
    #[inline]
    pub fn value(&self, mesh: &Mesh<D>, a: usize, p: usize) -> f64 {
        mesh.support_value(self.elem[p] as usize, a, &self.xi[p], &self.half(p))
    }
}

/// A point outside the mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outside {
    pub particle: usize,
    /// Its position (unused components 0).
    pub x: [f64; 3],
}

pub fn locate<const D: usize>(mesh: &Mesh<D>, particles: &Particles<D>, out: &mut Located<D>) -> Result<(), Outside> {
    let x = &particles.x;
    let n = x.len();
    out.elem.resize(n, 0);
    out.xi.resize(n, [0.0; D]);
    let found: Result<(), Outside> =
        out.elem.par_iter_mut().zip(out.xi.par_iter_mut()).enumerate().try_for_each(|(p, (e, s))| match mesh.find_support(x[p]) {
            Some((el, xi)) => {
                *e = el;
                *s = xi;
                Ok(())
            }
            None => Err(Outside { particle: p, x: pad(x[p]) }),
        });
    if found.is_err() {
        // Report the first point (in storage order) that left, whichever thread saw one first.
        let p = (0..n).find(|&p| mesh.find_support(x[p]).is_none()).unwrap_or(0);
        return Err(Outside { particle: p, x: pad(x[p]) });
    }
    out.half.clear();
    if mesh.gimp_domain().is_some() {
        out.half.extend((0..n).map(|p| mesh.half_widths(particles.volume0[p], &particles.f[p])));
    }
    let ne = mesh.n_supports();
    let mut count = vec![0u32; ne + 1];
    for &e in &out.elem {
        count[e as usize + 1] += 1;
    }
    out.active.clear();
    out.start.clear();
    out.start.push(0);
    for e in 0..ne {
        if count[e + 1] > 0 {
            out.active.push(e as u32);
            out.start.push(out.start.last().unwrap() + count[e + 1]);
        }
        count[e + 1] += count[e];
    }
    out.order.resize(n, 0);
    out.slot.resize(n, 0);
    for (p, &e) in out.elem.iter().enumerate() {
        let slot = &mut count[e as usize];
        out.order[*slot as usize] = p as u32;
        out.slot[p] = *slot;
        *slot += 1;
    }
    Ok(())
}
