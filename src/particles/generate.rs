//! Placing material points inside bodies.
//!
//! A body is meshed on its own, independently of the background grid (as Kratos does with its
//! body mesh), and one point is put at each quadrature point of each body cell with volume =
//! weight × cell volume. The total volume — hence the mass — is exact whatever the body's size,
//! even when it is not a multiple of the grid's cell size (h₀ = 0.15 m on a 0.004 m grid, say).
//!
//! - **Box** (a rectangle in 2D): a structured body mesh of round(w_k/h) cells along each axis
//!   (at least one), of the grid's element kind and split, so that when the body is aligned with
//!   the grid each grid cell receives the requested number of points; otherwise the body cells
//!   are stretched by less than half a cell over the body.
//! - **Polygon** (2D), with holes: each hole is bridged to the boundary ([`with_holes`]), the
//!   resulting polygon triangulated by ear clipping, each triangle split by longest-edge
//!   bisection until no edge exceeds √2 h ([`bisect`]), and a triangle rule in each.
//! - **Cylinder** (3D), or a sector θ₀ ≤ θ ≤ θ₁ of one (a quarter for a model with two symmetry
//!   planes): polar cells (r, θ, z) of about h — n_r = round(R/h) rings, ⌈(θ₁ − θ₀) r/h⌉ sectors
//!   per ring at its mid-radius (at least 4 for a whole cylinder, 1 for a sector), round(H/h)
//!   layers — with an n × n × n Gauss rule in (r, θ, z) weighted by r: the rule integrates r
//!   exactly, so the volume is exactly ½ (θ₁ − θ₀) R² H.

use crate::grid::element::quadrature::{self, Placement, QuadraturePoint};
use crate::grid::element::{ElementKind, ReferenceElement, polygon_area};
use crate::grid::{Diagonal, StructuredGrid};
use crate::particles::mesh_body::MeshBody;
use crate::with_family;

/// The geometric shapes of bodies.
#[derive(Clone, Debug, PartialEq)]
pub enum BodyShape<const D: usize> {
    /// An axis-aligned box (a rectangle in 2D).
    Box { min: [f64; D], max: [f64; D] },
    /// A simple polygon (2D only), vertices in either orientation, with holes (simple polygons
    /// inside it, apart from each other).
    Polygon { vertices: Vec<[f64; 2]>, holes: Vec<Vec<[f64; 2]>> },
    /// A circular cylinder (3D only): centre of its base, axis (0: x, 1: y, 2: z), radius,
    /// height along the axis, and the sector [θ₀, θ₁] it covers (radians, measured from the next
    /// axis after `axis` towards the one after that: from x towards y for a z axis).
    Cylinder { base: [f64; D], axis: usize, radius: f64, height: f64, sector: [f64; 2] },
    /// A meshed body (a Gmsh file), its elements in groups.
    Mesh(std::sync::Arc<MeshBody<D>>),
}

impl<const D: usize> BodyShape<D> {
    /// Area (2D) or volume (3D).
    pub fn measure(&self) -> f64 {
        match self {
            BodyShape::Box { min, max } => (0..D).map(|k| max[k] - min[k]).product(),
            BodyShape::Polygon { vertices, holes } => {
                polygon_area(vertices).abs() - holes.iter().map(|h| polygon_area(h).abs()).sum::<f64>()
            }
            BodyShape::Cylinder { radius, height, sector, .. } => 0.5 * (sector[1] - sector[0]) * radius * radius * height,
            BodyShape::Mesh(m) => m.measure(),
        }
    }

    /// Whether x lies strictly inside the shape (a point on its surface does not: bodies that
    /// touch along a face do not overlap).
    pub fn contains(&self, x: &[f64; D]) -> bool {
        match self {
            BodyShape::Box { min, max } => (0..D).all(|k| x[k] > min[k] && x[k] < max[k]),
            BodyShape::Polygon { vertices, holes } => {
                let x2 = [x[0], x[1.min(D - 1)]];
                inside_polygon(vertices, &x2) && !holes.iter().any(|h| inside_polygon(h, &x2))
            }
            BodyShape::Cylinder { base, axis, radius, height, sector } => {
                let (p, q) = ((axis + 1) % 3, (axis + 2) % 3);
                let s = x[*axis] - base[*axis];
                let (dp, dq) = (x[p] - base[p], x[q] - base[q]);
                let r = dp.hypot(dq);
                let tau = std::f64::consts::TAU;
                // The angle brought into [θ₀, θ₀ + 2π).
                let t = sector[0] + (dq.atan2(dp) - sector[0]).rem_euclid(tau);
                s > 0.0 && s < *height && r < *radius && (t < sector[1] || sector[1] - sector[0] >= tau)
            }
            BodyShape::Mesh(m) => m.contains(x),
        }
    }

    /// Axis-aligned bounding box.
    pub fn bounds(&self) -> ([f64; D], [f64; D]) {
        match self {
            BodyShape::Box { min, max } => (*min, *max),
            BodyShape::Polygon { vertices, .. } => {
                let mut lo = [f64::INFINITY; D];
                let mut hi = [f64::NEG_INFINITY; D];
                for v in vertices {
                    for c in 0..D.min(2) {
                        lo[c] = lo[c].min(v[c]);
                        hi[c] = hi[c].max(v[c]);
                    }
                }
                (lo, hi)
            }
            BodyShape::Cylinder { base, axis, radius, height, sector } => {
                // The sector's extremes: its end angles, the axis directions inside it, the axis.
                let (p, q) = ((axis + 1) % 3, (axis + 2) % 3);
                let quarter = std::f64::consts::FRAC_PI_2;
                let first = (sector[0] / quarter).ceil() as i64;
                let last = (sector[1] / quarter).floor() as i64;
                let angles = sector.iter().cloned().chain((first..=last).map(|k| k as f64 * quarter));
                let (mut lo, mut hi) = (*base, *base);
                for t in angles {
                    for (k, v) in [(p, radius * t.cos()), (q, radius * t.sin())] {
                        lo[k] = lo[k].min(base[k] + v);
                        hi[k] = hi[k].max(base[k] + v);
                    }
                }
                hi[*axis] += height;
                (lo, hi)
            }
            BodyShape::Mesh(m) => m.bounds(),
        }
    }
}

/// A material point to create: position and reference volume.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Seed<const D: usize> {
    pub x: [f64; D],
    pub volume: f64,
}

/// Points of a body: `h` is the target cell size, `count` the points per cell, `kind` and
/// `diagonal` those of the background grid.
pub fn seed_points<const D: usize>(
    shape: &BodyShape<D>,
    h: f64,
    count: usize,
    kind: ElementKind,
    diagonal: Diagonal,
    placement: Placement,
) -> Result<Vec<Seed<D>>, String> {
    match shape {
        BodyShape::Box { min, max } => {
            let cells: [usize; D] = std::array::from_fn(|k| (((max[k] - min[k]) / h).round() as usize).max(1));
            let cell: [f64; D] = std::array::from_fn(|k| (max[k] - min[k]) / cells[k] as f64);
            let body = StructuredGrid { origin: *min, cell, cells, kind, diagonal }.build();
            let rule = kind
                .point_rule_placed(count, placement)
                .ok_or_else(|| format!("{count} points per cell is not a {} rule (use one of {:?})", kind.name(), kind.point_counts()))?;
            let mut out = Vec::with_capacity(body.n_elements() * rule.len());
            with_family!(kind, E => {
                for e in 0..body.n_elements() {
                    let c = body.corners(e);
                    let c = &c[..kind.nodes()];
                    let measure = <E as ReferenceElement<D>>::measure(c);
                    for q in &rule {
                        // Exact for parallelepipeds (constant Jacobian), which all body cells are.
                        out.push(Seed { x: <E as ReferenceElement<D>>::position(q, c), volume: q.weight * measure });
                    }
                }
            });
            Ok(out)
        }
        BodyShape::Polygon { vertices, holes } => {
            if D != 2 {
                return Err("a polygon body needs a 2D grid".into());
            }
            let rule = triangle_rule(count)?;
            let mut out = Vec::new();
            for t in triangulate(&with_holes(vertices, holes)?)? {
                for sub in bisect(t, std::f64::consts::SQRT_2 * h) {
                    triangle_points(&sub, &rule, &mut out);
                }
            }
            Ok(out.into_iter().map(|s| Seed { x: std::array::from_fn(|k| s.x[k.min(1)]), volume: s.volume }).collect())
        }
        BodyShape::Cylinder { base, axis, radius, height, sector } => {
            if D != 3 {
                return Err("a cylinder body needs a 3D grid".into());
            }
            cylinder_points(base, *axis, *radius, *height, *sector, h, count)
        }
        BodyShape::Mesh(m) => Ok(m.seeds(Some(count))?.into_iter().map(|(s, _)| s).collect()),
    }
}

fn cylinder_points<const D: usize>(
    base: &[f64; D],
    axis: usize,
    radius: f64,
    height: f64,
    sector: [f64; 2],
    h: f64,
    count: usize,
) -> Result<Vec<Seed<D>>, String> {
    let n = (1..=4).find(|n: &usize| n.pow(3) == count).ok_or_else(|| {
        format!("{count} points per cell is not a cylinder rule (use one of {:?}: n × n × n in r, θ, z)", quadrature::HEX_COUNTS)
    })?;
    if axis >= D {
        return Err(format!("axis {axis} is not one of 0 (x), 1 (y), 2 (z)"));
    }
    let span = sector[1] - sector[0];
    if !(span > 0.0 && span <= std::f64::consts::TAU * (1.0 + 1e-12)) {
        return Err(format!("the sector [{}, {}] rad is empty or more than a turn", sector[0], sector[1]));
    }
    let whole = span >= std::f64::consts::TAU * (1.0 - 1e-12);
    let (g, w) = quadrature::gauss_legendre(n).ok_or("no Gauss rule")?;
    let (p, q) = ((axis + 1) % 3, (axis + 2) % 3);
    let nr = ((radius / h).round() as usize).max(1);
    let nz = ((height / h).round() as usize).max(1);
    let (dr, dz) = (radius / nr as f64, height / nz as f64);
    let mut out = Vec::new();
    for k in 0..nz {
        for i in 0..nr {
            let r_mid = (i as f64 + 0.5) * dr;
            let nt = ((span * r_mid / h).ceil() as usize).max(if whole { 4 } else { 1 });
            let dt = span / nt as f64;
            for j in 0..nt {
                for (&gz, &wz) in g.iter().zip(&w) {
                    for (&gr, &wr) in g.iter().zip(&w) {
                        for (&gt, &wt) in g.iter().zip(&w) {
                            let r = (i as f64 + 0.5 * (gr + 1.0)) * dr;
                            let t = sector[0] + (j as f64 + 0.5 * (gt + 1.0)) * dt;
                            let z = (k as f64 + 0.5 * (gz + 1.0)) * dz;
                            let mut x = *base;
                            x[axis] += z;
                            x[p] += r * t.cos();
                            x[q] += r * t.sin();
                            out.push(Seed { x, volume: wr * wt * wz / 8.0 * r * dr * dt * dz });
                        }
                    }
                }
            }
        }
    }
    Ok(out)
}

fn triangle_rule(count: usize) -> Result<Vec<QuadraturePoint>, String> {
    quadrature::triangle(count)
        .ok_or_else(|| format!("{count} points per cell is not a triangle rule (use one of {:?})", quadrature::TRIANGLE_COUNTS))
}

fn triangle_points(t: &[[f64; 2]; 3], rule: &[QuadraturePoint], out: &mut Vec<Seed<2>>) {
    let area = polygon_area(t).abs();
    for q in rule {
        let x = [0, 1].map(|c| q.coords[0] * t[0][c] + q.coords[1] * t[1][c] + q.coords[2] * t[2][c]);
        out.push(Seed { x, volume: q.weight * area });
    }
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

/// Split a triangle by longest-edge bisection until no edge is longer than `longest` (√2 h:
/// a grid cell's half, the right triangle of legs h, is left whole). Each split halves the area
/// and the angles stay bounded below by half the smallest of the original (Rosenberg & Stenger
/// 1975), so a sliver of ear clipping becomes ~ its area / h² pieces, not (its length / h)² as a
/// split into similar triangles makes it. Depth first, the first half first: a fixed order.
fn bisect(t: [[f64; 2]; 3], longest: f64) -> Vec<[[f64; 2]; 3]> {
    let mut out = Vec::new();
    let mut stack = vec![t];
    while let Some(t) = stack.pop() {
        let (i, l) = (0..3).map(|i| (i, dist(t[i], t[(i + 1) % 3]))).fold((0, 0.0), |a, b| if b.1 > a.1 + 1e-12 * b.1 { b } else { a });
        if l <= longest * (1.0 + 1e-12) {
            out.push(t);
            continue;
        }
        let (a, b, c) = (t[i], t[(i + 1) % 3], t[(i + 2) % 3]);
        let m = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
        stack.push([m, b, c]);
        stack.push([a, m, c]);
    }
    out
}

/// Even-odd rule: a ray from x along +x crosses the boundary an odd number of times.
fn inside_polygon(vertices: &[[f64; 2]], x: &[f64; 2]) -> bool {
    let mut inside = false;
    let n = vertices.len();
    for i in 0..n {
        let (a, b) = (vertices[i], vertices[(i + 1) % n]);
        if (a[1] > x[1]) != (b[1] > x[1]) {
            let cross = a[0] + (x[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if x[0] < cross {
                inside = !inside;
            }
        }
    }
    inside
}

/// One simple (weakly simple) polygon equal to `outer` less its `holes`: each hole, taken by
/// decreasing rightmost x, is joined to the boundary by a bridge from its rightmost vertex M to a
/// vertex P of the boundary that M sees (Eberly's construction: the ray from M along +x meets the
/// boundary's nearest edge at I; P is that edge's end of larger x unless a reflex vertex lies in
/// the triangle M I P, then the one of those closest in angle to the ray), and the boundary goes
/// P → the hole, reversed, from M round to M → P. Ear clipping then triangulates it.
pub fn with_holes(outer: &[[f64; 2]], holes: &[Vec<[f64; 2]>]) -> Result<Vec<[f64; 2]>, String> {
    let mut poly = outer.to_vec();
    if polygon_area(&poly) < 0.0 {
        poly.reverse();
    }
    for (k, h) in holes.iter().enumerate() {
        if h.len() < 3 || polygon_area(h) == 0.0 {
            return Err(format!("hole {k} needs at least 3 vertices and an area"));
        }
        if !h.iter().all(|v| inside_polygon(outer, v)) {
            return Err(format!("hole {k} is not inside the polygon"));
        }
        for (j, o) in holes.iter().enumerate().take(k) {
            if h.iter().any(|v| inside_polygon(o, v)) || o.iter().any(|v| inside_polygon(h, v)) {
                return Err(format!("holes {j} and {k} overlap"));
            }
        }
    }
    let rightmost = |h: &[[f64; 2]]| (0..h.len()).max_by(|&a, &b| h[a][0].total_cmp(&h[b][0])).unwrap();
    let mut order: Vec<usize> = (0..holes.len()).collect();
    order.sort_by(|&a, &b| holes[b][rightmost(&holes[b])][0].total_cmp(&holes[a][rightmost(&holes[a])][0]));
    let cross = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    for k in order {
        let mut hole = holes[k].clone();
        if polygon_area(&hole) > 0.0 {
            hole.reverse();
        }
        let im = rightmost(&hole);
        let m = hole[im];
        // Nearest crossing of the ray y = m_y, x ≥ m_x with the boundary.
        let n = poly.len();
        let mut best: Option<(f64, usize)> = None;
        for i in 0..n {
            let (a, b) = (poly[i], poly[(i + 1) % n]);
            if (a[1] - m[1]) * (b[1] - m[1]) > 0.0 || a[1] == b[1] {
                continue;
            }
            let x = a[0] + (m[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if x >= m[0] && best.is_none_or(|(bx, _)| x < bx) {
                best = Some((x, i));
            }
        }
        let (ix, edge) = best.ok_or_else(|| format!("hole {k} is not inside the polygon"))?;
        let (ea, eb) = (edge, (edge + 1) % n);
        let mut ip = if poly[ea][0] > poly[eb][0] { ea } else { eb };
        let i_pt = [ix, m[1]];
        let p = poly[ip];
        // Reflex vertices inside the triangle M, I, P block the view: take the one closest in
        // angle to the ray.
        let mut best_angle = f64::INFINITY;
        for j in 0..n {
            let (prev, v, next) = (poly[(j + n - 1) % n], poly[j], poly[(j + 1) % n]);
            if j == ip || cross(prev, v, next) >= 0.0 {
                continue;
            }
            let (s1, s2, s3) = (cross(m, i_pt, v), cross(i_pt, p, v), cross(p, m, v));
            let inside = (s1 >= 0.0 && s2 >= 0.0 && s3 >= 0.0) || (s1 <= 0.0 && s2 <= 0.0 && s3 <= 0.0);
            if inside {
                let angle = (v[1] - m[1]).abs().atan2(v[0] - m[0]);
                if angle < best_angle {
                    best_angle = angle;
                    ip = j;
                }
            }
        }
        let mut spliced = Vec::with_capacity(n + hole.len() + 2);
        spliced.extend_from_slice(&poly[..=ip]);
        spliced.extend((0..=hole.len()).map(|t| hole[(im + t) % hole.len()]));
        spliced.push(poly[ip]);
        spliced.extend_from_slice(&poly[ip + 1..]);
        poly = spliced;
    }
    Ok(poly)
}

/// Ear-clipping triangulation of a simple polygon (counter-clockwise triangles).
pub fn triangulate(vertices: &[[f64; 2]]) -> Result<Vec<[[f64; 2]; 3]>, String> {
    if vertices.len() < 3 {
        return Err(format!("a polygon needs at least 3 vertices, got {}", vertices.len()));
    }
    let mut v: Vec<[f64; 2]> = vertices.to_vec();
    if polygon_area(&v) < 0.0 {
        v.reverse();
    }
    if polygon_area(&v) <= 0.0 {
        return Err("the polygon has zero area".into());
    }
    let cross = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    let mut idx: Vec<usize> = (0..v.len()).collect();
    let mut out = Vec::new();
    while idx.len() > 3 {
        let n = idx.len();
        let ear = (0..n).find(|&k| {
            let (a, b, c) = (v[idx[(k + n - 1) % n]], v[idx[k]], v[idx[(k + 1) % n]]);
            if cross(a, b, c) <= 0.0 {
                return false;
            }
            // No other vertex inside the candidate ear.
            idx.iter().all(|&o| {
                let p = v[o];
                p == a || p == b || p == c || !(cross(a, b, p) >= 0.0 && cross(b, c, p) >= 0.0 && cross(c, a, p) >= 0.0)
            })
        });
        let Some(k) = ear else {
            return Err("the polygon is not simple (self-intersecting or degenerate)".into());
        };
        out.push([v[idx[(k + n - 1) % n]], v[idx[k]], v[idx[(k + 1) % n]]]);
        idx.remove(k);
    }
    out.push([v[idx[0]], v[idx[1]], v[idx[2]]]);
    let total: f64 = out.iter().map(|t| polygon_area(t)).sum();
    if (total - polygon_area(&v)).abs() > 1e-9 * polygon_area(&v) {
        return Err("the polygon is not simple (self-intersecting)".into());
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rectangle_volume_is_exact_when_not_a_multiple_of_the_cell() {
        // Seed geometry: 0.15 m is 37.5 cells of 0.004 m.
        let shape = BodyShape::Box { min: [-0.1, 0.0], max: [0.1, 0.15] };
        for (kind, n) in [(ElementKind::Tri3, 12), (ElementKind::Quad4, 4)] {
            let pts = seed_points(&shape, 0.004, n, kind, Diagonal::Right, Placement::Gauss).unwrap();
            let vol: f64 = pts.iter().map(|s| s.volume).sum();
            // Exact up to the round-off of summing ~10⁵ terms.
            assert!((vol - 0.03).abs() < 1e-12 * 0.03, "{vol}");
            let per_cell = if kind == ElementKind::Tri3 { 2 * n } else { n };
            assert_eq!(pts.len(), 50 * 38 * per_cell);
            assert!(pts.iter().all(|s| s.x[0] > -0.1 && s.x[0] < 0.1 && s.x[1] > 0.0 && s.x[1] < 0.15));
        }
    }

    #[test]
    fn polygon_volume_is_exact() {
        // An L-shape (non-convex) given clockwise.
        let l = vec![[0.0, 0.0], [0.0, 2.0], [1.0, 2.0], [1.0, 1.0], [2.0, 1.0], [2.0, 0.0]];
        let pts = seed_points::<2>(
            &BodyShape::Polygon { vertices: l.clone(), holes: vec![] },
            0.3,
            6,
            ElementKind::Tri3,
            Diagonal::Right,
            Placement::Gauss,
        )
        .unwrap();
        let vol: f64 = pts.iter().map(|s| s.volume).sum();
        assert!((vol - 3.0).abs() < 1e-12);
        assert!(pts.iter().all(|s| !(s.x[0] > 1.0 && s.x[1] > 1.0)), "a point outside the L");
        assert!(triangulate(&[[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]).is_err(), "bow-tie accepted");
    }

    #[test]
    fn every_seed_lies_inside_its_shape_and_outside_a_neighbour() {
        // A body's own points are inside it; a body touching it along a face holds none of them.
        let a = BodyShape::Box { min: [0.0, 0.0], max: [0.3, 0.2] };
        let b = BodyShape::Box { min: [0.3, 0.0], max: [0.5, 0.2] };
        let l = BodyShape::Polygon { vertices: vec![[0.0, 0.2], [0.3, 0.2], [0.3, 0.5], [0.15, 0.35], [0.0, 0.5]], holes: vec![] };
        for (shape, others) in [(&a, [&b, &l]), (&b, [&a, &l]), (&l, [&a, &b])] {
            let seeds = seed_points(shape, 0.05, 6, ElementKind::Tri3, Diagonal::Right, Placement::Gauss).unwrap();
            assert!(seeds.iter().all(|s| shape.contains(&s.x)));
            assert!(others.iter().all(|o| seeds.iter().all(|s| !o.contains(&s.x))));
        }
        // The notch of the polygon (above its re-entrant vertex) is outside it.
        assert!(!l.contains(&[0.15, 0.45]) && l.contains(&[0.15, 0.3]));
        // A quarter cylinder about z: inside radially, axially and in its sector only.
        let c = BodyShape::Cylinder { base: [0.0; 3], axis: 2, radius: 0.1, height: 0.2, sector: [0.0, std::f64::consts::FRAC_PI_2] };
        let seeds = seed_points(&c, 0.02, 8, ElementKind::Hex8, Diagonal::Right, Placement::Gauss).unwrap();
        assert!(seeds.iter().all(|s| c.contains(&s.x)));
        assert!(!c.contains(&[-0.01, 0.05, 0.1]) && !c.contains(&[0.05, 0.05, 0.21]) && !c.contains(&[0.08, 0.08, 0.1]));
        let whole = BodyShape::Cylinder { base: [0.0; 3], axis: 2, radius: 0.1, height: 0.2, sector: [0.0, std::f64::consts::TAU] };
        assert!(whole.contains(&[-0.05, -0.05, 0.1]));
    }

    #[test]
    fn polygons_with_holes_have_exact_volume_and_no_point_in_a_hole() {
        let square = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let octagon = |cx: f64, cy: f64, r: f64| -> Vec<[f64; 2]> {
            (0..8).map(|k| std::f64::consts::FRAC_PI_4 * k as f64).map(|t| [cx + r * t.cos(), cy + r * t.sin()]).collect()
        };
        let cases = [
            vec![vec![[0.4, 0.4], [0.6, 0.4], [0.6, 0.6], [0.4, 0.6]]],
            vec![octagon(0.3, 0.5, 0.15), octagon(0.7, 0.5, 0.15)],
            // Two holes at the same height: the second bridge must see past the first.
            vec![octagon(0.25, 0.3, 0.1), octagon(0.6, 0.3, 0.1), [[0.3, 0.7], [0.8, 0.75], [0.5, 0.85]].to_vec()],
        ];
        for holes in cases {
            let shape = BodyShape::Polygon { vertices: square.clone(), holes: holes.clone() };
            let seeds = seed_points::<2>(&shape, 0.05, 6, ElementKind::Tri3, Diagonal::Right, Placement::Gauss).unwrap();
            let vol: f64 = seeds.iter().map(|s| s.volume).sum();
            // Exact up to the round-off of the triangulation (1e-12).
            assert!((vol - shape.measure()).abs() < 1e-12, "{vol} against {}", shape.measure());
            assert!(shape.measure() < 1.0 - 0.01);
            assert!(seeds.iter().all(|s| shape.contains(&s.x)), "a seed outside the body or in a hole");
            for h in &holes {
                assert!(seeds.iter().all(|s| !inside_polygon(h, &s.x)));
            }
        }
        let outside = BodyShape::Polygon { vertices: square.clone(), holes: vec![vec![[0.9, 0.9], [1.2, 0.9], [1.2, 1.2]]] };
        assert!(
            seed_points::<2>(&outside, 0.05, 6, ElementKind::Tri3, Diagonal::Right, Placement::Gauss).unwrap_err().contains("not inside")
        );
        let overlapping = BodyShape::Polygon { vertices: square, holes: vec![octagon(0.4, 0.5, 0.2), octagon(0.5, 0.5, 0.2)] };
        assert!(
            seed_points::<2>(&overlapping, 0.05, 6, ElementKind::Tri3, Diagonal::Right, Placement::Gauss).unwrap_err().contains("overlap")
        );
    }

    #[test]
    fn box_and_cylinder_volumes_are_exact_in_3d() {
        let shape = BodyShape::Box { min: [-0.1, 0.0, 0.02], max: [0.1, 0.15, 0.1] };
        for (kind, n, per_cell) in [(ElementKind::Tet4, 4, 24), (ElementKind::Hex8, 8, 8), (ElementKind::Hex8, 27, 27)] {
            let pts = seed_points(&shape, 0.01, n, kind, Diagonal::Alternate, Placement::Gauss).unwrap();
            let vol: f64 = pts.iter().map(|s| s.volume).sum();
            assert!((vol - 0.2 * 0.15 * 0.08).abs() < 1e-13, "{kind:?}: {vol}");
            assert_eq!(pts.len(), 20 * 15 * 8 * per_cell);
            assert!(pts.iter().all(|s| s.x[0] > -0.1 && s.x[0] < 0.1 && s.x[1] > 0.0 && s.x[1] < 0.15 && s.x[2] > 0.02 && s.x[2] < 0.1));
        }
        // A cylinder about z, radius 0.1, height 0.07: volume π r² h to round-off.
        let turn = [0.0, std::f64::consts::TAU];
        let cyl = BodyShape::Cylinder { base: [0.5, 0.5, 0.0], axis: 2, radius: 0.1, height: 0.07, sector: turn };
        for n in [1, 8, 27] {
            let pts = seed_points(&cyl, 0.01, n, ElementKind::Hex8, Diagonal::Right, Placement::Gauss).unwrap();
            let vol: f64 = pts.iter().map(|s| s.volume).sum();
            assert!((vol - cyl.measure()).abs() < 1e-13 * cyl.measure(), "{n}: {vol} vs {}", cyl.measure());
            let inside = |s: &Seed<3>| ((s.x[0] - 0.5).powi(2) + (s.x[1] - 0.5).powi(2)).sqrt() < 0.1 && s.x[2] > 0.0 && s.x[2] < 0.07;
            assert!(pts.iter().all(inside));
            // The centre of mass on the axis (the sectors are symmetric).
            let cx: f64 = pts.iter().map(|s| s.volume * s.x[0]).sum::<f64>() / vol;
            assert!((cx - 0.5).abs() < 1e-12);
        }
        assert!(seed_points(&cyl, 0.01, 4, ElementKind::Tet4, Diagonal::Right, Placement::Gauss).is_err());
        let flat = BodyShape::Cylinder { base: [0.0; 2], axis: 1, radius: 0.1, height: 0.1, sector: turn };
        assert!(seed_points::<2>(&flat, 0.01, 8, ElementKind::Quad4, Diagonal::Right, Placement::Gauss).is_err());
        // A quarter about y: a quarter of the volume, inside its bounding box.
        let quarter = [0.0, std::f64::consts::FRAC_PI_2];
        let q = BodyShape::Cylinder { base: [0.0, 0.1, 0.0], axis: 1, radius: 0.1, height: 0.05, sector: quarter };
        let pts = seed_points(&q, 0.01, 8, ElementKind::Hex8, Diagonal::Right, Placement::Gauss).unwrap();
        let vol: f64 = pts.iter().map(|s| s.volume).sum();
        assert!((vol - 0.25 * std::f64::consts::PI * 0.01 * 0.05).abs() < 1e-13 * vol);
        let (lo, hi) = q.bounds();
        // About y the sector runs from z towards x: x, z ∈ [0, 0.1], y ∈ [0.1, 0.15].
        for (got, want) in lo.iter().chain(&hi).zip([0.0, 0.1, 0.0, 0.1, 0.15, 0.1]) {
            assert!((got - want).abs() < 1e-15, "{lo:?} {hi:?}");
        }
        assert!(pts.iter().all(|s| (0..3).all(|k| s.x[k] > lo[k] && s.x[k] < hi[k])));
    }
}
