//! A body given as a mesh (a Gmsh file's triangles, quadrilaterals, tetrahedra or hexahedra),
//! each element in a group that carries its own material.
//!
//! **Points.** Each element receives the points of a quadrature rule, with volume weight ×
//! |element|: on simplices |element| is exact; on quadrilaterals and hexahedra the volume of a
//! point is w_q 2^D |det J(ξ_q)|, the isoparametric map's Jacobian at the rule point, so the body's
//! volume is exact for any quadrilateral (det J is linear in each ξ_k) and for hexahedra with
//! two or more points per direction.
//!
//! **Geometry.** Inside-tests and vertical rays use the elements split into simplices (a quad into
//! 2 triangles, a hexahedron into 6 tetrahedra about its diagonal 0–6; exact for planar faces),
//! found through a uniform bin index. Along the ray x + s e_a the barycentric coordinates are
//! linear in s, λ_k(s) = λ_k(x) + s ∂λ_k/∂x_a, so the part inside a simplex is the interval where
//! all are ≥ 0 — exact, and summed over the simplices that partition the body.

use super::generate::Seed;
use crate::gmsh::{CellKind, GmshMesh};
use crate::grid::element::{Cube, ElementKind, ReferenceElement, Simplex, SimplexGeometry};

/// One element of the body: kind, corners (first `kind.nodes()` used) and group.
#[derive(Clone, Copy, PartialEq)]
pub struct MeshCell<const D: usize> {
    pub kind: ElementKind,
    pub corners: [[f64; D]; 8],
    pub group: u16,
}

#[derive(Clone, PartialEq)]
struct Piece<const D: usize> {
    geometry: SimplexGeometry<D>,
    lo: [f64; D],
    hi: [f64; D],
    group: u16,
}

/// A meshed body.
#[derive(Clone, PartialEq)]
pub struct MeshBody<const D: usize> {
    pub cells: Vec<MeshCell<D>>,
    /// The groups' names (index = the cells' group).
    pub groups: Vec<String>,
    /// Named groups of faces (the file's physical groups one dimension down: lines in 2D,
    /// triangles and quadrilaterals in 3D), each face its corners in order.
    pub face_groups: Vec<(String, Vec<Vec<[f64; D]>>)>,
    pieces: Vec<Piece<D>>,
    lo: [f64; D],
    hi: [f64; D],
    bin: f64,
    bins: [usize; D],
    /// Pieces per bin (CSR).
    start: Vec<u32>,
    members: Vec<u32>,
}

impl<const D: usize> std::fmt::Debug for MeshBody<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "mesh of {} elements in groups {:?}", self.cells.len(), self.groups)
    }
}

/// Simplices of a cell, by corner index.
fn split(kind: ElementKind) -> &'static [&'static [usize]] {
    match kind {
        ElementKind::Tri3 => &[&[0, 1, 2]],
        ElementKind::Tet4 => &[&[0, 1, 2, 3]],
        ElementKind::Quad4 => &[&[0, 1, 2], &[0, 2, 3]],
        // Six tetrahedra around the diagonal 0–6 (VTK order: 0–3 bottom, 4–7 top).
        ElementKind::Hex8 => &[&[0, 1, 2, 6], &[0, 2, 3, 6], &[0, 3, 7, 6], &[0, 7, 4, 6], &[0, 4, 5, 6], &[0, 5, 1, 6]],
    }
}

impl<const D: usize> MeshBody<D> {
    /// From a Gmsh mesh: `group_of(tag)` gives each element's group index (None: leave the
    /// element out), `names` the groups' names.
    pub fn from_gmsh(mesh: &GmshMesh, group_of: impl Fn(Option<i32>) -> Option<u16>, names: Vec<String>) -> Result<Self, String> {
        let mut cells = Vec::new();
        for (i, c) in mesh.cells.iter().enumerate() {
            let Some(group) = group_of(c.group) else { continue };
            if c.kind.dim() != D {
                continue;
            }
            let kind = match c.kind {
                CellKind::Line => continue,
                CellKind::Triangle => ElementKind::Tri3,
                CellKind::Quad => ElementKind::Quad4,
                CellKind::Tetrahedron => ElementKind::Tet4,
                CellKind::Hexahedron => ElementKind::Hex8,
            };
            let mut corners = [[0.0; D]; 8];
            for (k, n) in c.nodes.iter().enumerate() {
                if D == 2 && n[2].abs() > 1e-9 * (1.0 + n[0].abs().max(n[1].abs())) {
                    return Err(format!("element {} of a 2D mesh has a node off the plane z = 0 (z = {})", i + 1, n[2]));
                }
                corners[k] = std::array::from_fn(|d| n[d]);
            }
            cells.push(MeshCell { kind, corners, group });
        }
        Self::new(cells, names)
    }

    pub fn new(cells: Vec<MeshCell<D>>, groups: Vec<String>) -> Result<Self, String> {
        if cells.is_empty() {
            return Err(format!("has no {D}D elements of the kinds read (triangles, quadrilaterals, tetrahedra, hexahedra)"));
        }
        let mut pieces = Vec::new();
        let (mut lo, mut hi) = ([f64::INFINITY; D], [f64::NEG_INFINITY; D]);
        let mut size = 0.0;
        for (i, c) in cells.iter().enumerate() {
            let v = c.measure();
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("element {} (a {}) has no {}", i + 1, c.kind.name(), if D == 2 { "area" } else { "volume" }));
            }
            size += v.powf(1.0 / D as f64);
            for s in split(c.kind) {
                let p: Vec<[f64; D]> = s.iter().map(|&k| c.corners[k]).collect();
                let (mut plo, mut phi) = ([f64::INFINITY; D], [f64::NEG_INFINITY; D]);
                for x in &p {
                    for d in 0..D {
                        plo[d] = plo[d].min(x[d]);
                        phi[d] = phi[d].max(x[d]);
                    }
                }
                for d in 0..D {
                    lo[d] = lo[d].min(plo[d]);
                    hi[d] = hi[d].max(phi[d]);
                }
                pieces.push(Piece { geometry: SimplexGeometry::new(&p), lo: plo, hi: phi, group: c.group });
            }
        }
        // Bins of about the mean element size, at most ~4 per piece.
        let extent: Vec<f64> = (0..D).map(|d| hi[d] - lo[d]).collect();
        let mut bin = size / cells.len() as f64;
        let count = |b: f64| (0..D).map(|d| (extent[d] / b).ceil().max(1.0)).product::<f64>();
        while count(bin) > 4.0 * pieces.len() as f64 {
            bin *= 1.5;
        }
        let bins: [usize; D] = std::array::from_fn(|d| ((extent[d] / bin).ceil() as usize).max(1));
        let mut body = Self { cells, groups, face_groups: Vec::new(), pieces, lo, hi, bin, bins, start: Vec::new(), members: Vec::new() };
        let nbins: usize = bins.iter().product();
        let mut lists: Vec<Vec<u32>> = vec![Vec::new(); nbins];
        for (k, p) in body.pieces.iter().enumerate() {
            let (a, b) = (body.bin_of(&p.lo), body.bin_of(&p.hi));
            body.each_bin(a, b, |i| lists[i].push(k as u32));
        }
        body.start.push(0);
        for l in lists {
            body.members.extend(l);
            body.start.push(body.members.len() as u32);
        }
        Ok(body)
    }

    fn bin_of(&self, x: &[f64; D]) -> [usize; D] {
        std::array::from_fn(|d| (((x[d] - self.lo[d]) / self.bin).floor().max(0.0) as usize).min(self.bins[d] - 1))
    }

    fn each_bin(&self, a: [usize; D], b: [usize; D], mut f: impl FnMut(usize)) {
        let mut idx = a;
        loop {
            let mut flat = 0;
            for d in (0..D).rev() {
                flat = flat * self.bins[d] + idx[d];
            }
            f(flat);
            let mut d = 0;
            loop {
                if d == D {
                    return;
                }
                if idx[d] < b[d] {
                    idx[d] += 1;
                    break;
                }
                idx[d] = a[d];
                d += 1;
            }
        }
    }

    /// Area (2D) or volume (3D).
    pub fn measure(&self) -> f64 {
        self.cells.iter().map(|c| c.measure()).sum()
    }

    pub fn bounds(&self) -> ([f64; D], [f64; D]) {
        (self.lo, self.hi)
    }

    /// The group of the element x lies strictly inside (by 1e-12 in barycentric terms), if any.
    pub fn group_at(&self, x: &[f64; D]) -> Option<u16> {
        if (0..D).any(|d| x[d] <= self.lo[d] || x[d] >= self.hi[d]) {
            return None;
        }
        let b = self.bin_of(x);
        let mut flat = 0;
        for d in (0..D).rev() {
            flat = flat * self.bins[d] + b[d];
        }
        let (s, e) = (self.start[flat] as usize, self.start[flat + 1] as usize);
        self.members[s..e].iter().map(|&k| &self.pieces[k as usize]).find_map(|p| {
            let l = p.geometry.barycentric(x);
            l[..=D].iter().all(|&v| v > 1e-12).then_some(p.group)
        })
    }

    pub fn contains(&self, x: &[f64; D]) -> bool {
        self.group_at(x).is_some()
    }

    /// Σ over the groups of weight(group) × the length of the ray from x along axis `axis`
    /// (direction `sign`) inside that group's elements.
    pub fn weighted_length_above(&self, x: &[f64; D], axis: usize, sign: f64, weight: impl Fn(u16) -> f64) -> f64 {
        // A line along an edge or face shared by two simplices (a diagonal of a split cell, say)
        // would count in both: move it sideways by 1e-9 of the element size, in a direction no
        // mesh is aligned with. The length changes by that much times a surface's slope.
        let generic = [0.6180339887498949, 0.41421356237309503, 0.7320508075688772];
        let x: [f64; D] = std::array::from_fn(|d| if d == axis { x[d] } else { x[d] + 1e-9 * self.bin * generic[d] });
        let x = &x;
        if (0..D).any(|d| d != axis && (x[d] < self.lo[d] || x[d] > self.hi[d])) {
            return 0.0;
        }
        // The pieces of the column of bins the line crosses (each once).
        let (mut a, mut b) = (self.bin_of(x), self.bin_of(x));
        a[axis] = 0;
        b[axis] = self.bins[axis] - 1;
        let mut column = Vec::new();
        self.each_bin(a, b, |i| column.extend_from_slice(&self.members[self.start[i] as usize..self.start[i + 1] as usize]));
        column.sort_unstable();
        column.dedup();
        let mut total = 0.0;
        for p in column.iter().map(|&k| &self.pieces[k as usize]) {
            if (0..D).any(|d| d != axis && (x[d] < p.lo[d] || x[d] > p.hi[d])) {
                continue;
            }
            let l = p.geometry.barycentric(x);
            // ∂λ_k/∂x_a: row k−1 of the inverse Jacobian; λ₀ = 1 − Σ.
            let mut rate = [0.0; 4];
            for k in 0..D {
                rate[k + 1] = p.geometry.inv[k][axis] * sign;
                rate[0] -= rate[k + 1];
            }
            let (mut from, mut to) = (0.0f64, f64::INFINITY);
            for k in 0..=D {
                if rate[k] > 0.0 {
                    from = from.max(-l[k] / rate[k]);
                } else if rate[k] < 0.0 {
                    to = to.min(-l[k] / rate[k]);
                } else if l[k] < 0.0 {
                    to = -1.0;
                }
            }
            if to > from {
                total += weight(p.group) * (to - from);
            }
        }
        total
    }

    /// The points of every element with `count` per element (None: each kind's default), and the
    /// group of each.
    pub fn seeds(&self, count: Option<usize>) -> Result<Vec<(Seed<D>, u16)>, String> {
        let mut out = Vec::new();
        for c in &self.cells {
            let n = count.unwrap_or(c.kind.default_points());
            let rule = c.kind.point_rule(n).ok_or_else(|| {
                format!("{n} points per element is not a {} rule (use one of {:?})", c.kind.name(), c.kind.point_counts())
            })?;
            let corners = &c.corners[..c.kind.nodes()];
            for q in &rule {
                let (x, volume) = match c.kind {
                    ElementKind::Tri3 | ElementKind::Tet4 => {
                        (<Simplex as ReferenceElement<D>>::position(q, corners), q.weight * c.measure())
                    }
                    _ => {
                        let xi: [f64; D] = std::array::from_fn(|k| q.coords[k]);
                        let reference = (1usize << D) as f64;
                        (<Cube as ReferenceElement<D>>::position(q, corners), q.weight * reference * Cube::det_jacobian(corners, &xi))
                    }
                };
                out.push((Seed { x, volume }, c.group));
            }
        }
        Ok(out)
    }
}

impl<const D: usize> MeshCell<D> {
    /// Area or volume (the Gauss measure of cubes: exact for quads and for hexahedra).
    pub fn measure(&self) -> f64 {
        let c = &self.corners[..self.kind.nodes()];
        match self.kind {
            ElementKind::Tri3 | ElementKind::Tet4 => <Simplex as ReferenceElement<D>>::measure(c),
            _ => <Cube as ReferenceElement<D>>::measure(c).abs(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cell<const D: usize>(kind: ElementKind, p: &[[f64; D]], group: u16) -> MeshCell<D> {
        let mut corners = [[0.0; D]; 8];
        corners[..p.len()].copy_from_slice(p);
        MeshCell { kind, corners, group }
    }

    #[test]
    fn a_distorted_quad_and_a_triangle_weigh_their_area() {
        // Trapezoid (0,0) (2,0) (1.5,1) (0.5,1): area 1.5; a triangle on top, clockwise: 0.5.
        let q = cell(ElementKind::Quad4, &[[0.0, 0.0], [2.0, 0.0], [1.5, 1.0], [0.5, 1.0]], 0);
        let t = cell(ElementKind::Tri3, &[[0.5, 1.0], [1.0, 2.0], [1.5, 1.0]], 1);
        let m = MeshBody::new(vec![q, t], vec!["a".into(), "b".into()]).unwrap();
        assert!((m.measure() - 2.0).abs() < 1e-14);
        // det J is linear in each ξ: every Gauss rule gets the trapezoid's area.
        let alone = MeshBody::new(vec![q], vec!["a".into()]).unwrap();
        for n in [1, 4, 9, 16] {
            let quad: f64 = alone.seeds(Some(n)).unwrap().iter().map(|(s, _)| s.volume).sum();
            assert!((quad - 1.5).abs() < 1e-13, "{n}: {quad}");
        }
        // Default counts per kind: 4 in the quad, 6 in the triangle.
        let s = m.seeds(None).unwrap();
        assert_eq!(s.iter().filter(|(_, g)| *g == 0).count(), 4);
        assert_eq!(s.iter().filter(|(_, g)| *g == 1).count(), 6);
        let tri: f64 = s.iter().filter(|(_, g)| *g == 1).map(|(s, _)| s.volume).sum();
        assert!((tri - 0.5).abs() < 1e-14);
        assert!(s.iter().all(|(p, g)| m.group_at(&p.x) == Some(*g)));
        assert!(m.seeds(Some(5)).is_err());
        assert_eq!(m.group_at(&[1.0, 0.5]), Some(0));
        assert_eq!(m.group_at(&[1.0, 1.5]), Some(1));
        assert_eq!(m.group_at(&[0.1, 0.9]), None);
        // The vertical ray from (1, 0.25): 0.75 in the quad, 1 in the triangle.
        // (x = 1 is the triangle's apex: along a vertex shared by the quad's two halves.)
        let w = m.weighted_length_above(&[1.0, 0.25], 1, 1.0, |g| if g == 0 { 1.0 } else { 10.0 });
        // The sideways shift (1e-9 of the element size) costs slope × shift × weight ≈ 2e-8.
        assert!((w - (0.75 + 10.0)).abs() < 1e-7, "{w}");
        // At x = 0.75 the triangle's part above y = 1 is 0.5 tall.
        let w = m.weighted_length_above(&[0.75, 0.5], 1, 1.0, |_| 1.0);
        assert!((w - 1.0).abs() < 1e-8, "{w}");
    }

    #[test]
    fn a_distorted_hexahedron_weighs_its_volume() {
        // A unit cube with its top face tilted: z = 1 + 0.5 x, volume 1.25 (planar faces).
        let p = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 1.5],
            [1.0, 1.0, 1.5],
            [0.0, 1.0, 1.0],
        ];
        let m = MeshBody::new(vec![cell(ElementKind::Hex8, &p, 0)], vec!["a".into()]).unwrap();
        assert!((m.measure() - 1.25).abs() < 1e-13);
        let v: f64 = m.seeds(Some(8)).unwrap().iter().map(|(s, _)| s.volume).sum();
        assert!((v - 1.25).abs() < 1e-13);
        // Along the diagonal plane x = y of the split (the line lies in faces of two tetrahedra).
        let w = m.weighted_length_above(&[0.5, 0.5, 0.2], 2, 1.0, |_| 1.0);
        assert!((w - 1.05).abs() < 1e-9, "{w}");
        assert!(m.contains(&[0.9, 0.5, 1.4]) && !m.contains(&[0.1, 0.5, 1.1]));
    }
}
