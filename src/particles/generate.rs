//! Placing material points inside bodies.
//!
//! A body is meshed on its own, independently of the background grid (as Kratos does with its
//! body mesh), and one point is put at each quadrature point of each body cell with volume =
//! weight × cell area. The total volume — hence the mass — is exact whatever the body's size,
//! even when it is not a multiple of the grid's cell size (h₀ = 0.15 m on a 0.004 m grid, say).
//!
//! - **Rectangle**: a structured body mesh of round(w/h) × round(h_b/h) cells (at least one),
//!   of the grid's element kind and diagonal pattern, so that when the body is aligned with the
//!   grid each grid cell receives the requested number of points; otherwise the body cells are
//!   stretched by less than half a cell over the body.
//! - **Polygon**: ear-clipping triangulation, each triangle split into m² similar triangles with
//!   m = ⌈longest edge / h⌉, and a triangle rule in each.

use super::quadrature::{self, QuadraturePoint};
use crate::grid::element::{polygon_area, quad_shape};
use crate::grid::{Diagonal, ElementKind, StructuredGrid};

/// The geometric shapes of bodies.
#[derive(Clone, Debug, PartialEq)]
pub enum BodyShape {
    Rectangle {
        min: [f64; 2],
        max: [f64; 2],
    },
    /// Simple polygon, vertices in either orientation.
    Polygon {
        vertices: Vec<[f64; 2]>,
    },
}

impl BodyShape {
    pub fn area(&self) -> f64 {
        match self {
            BodyShape::Rectangle { min, max } => (max[0] - min[0]) * (max[1] - min[1]),
            BodyShape::Polygon { vertices } => polygon_area(vertices).abs(),
        }
    }

    /// Axis-aligned bounding box.
    pub fn bounds(&self) -> ([f64; 2], [f64; 2]) {
        match self {
            BodyShape::Rectangle { min, max } => (*min, *max),
            BodyShape::Polygon { vertices } => {
                let mut lo = [f64::INFINITY; 2];
                let mut hi = [f64::NEG_INFINITY; 2];
                for v in vertices {
                    for c in 0..2 {
                        lo[c] = lo[c].min(v[c]);
                        hi[c] = hi[c].max(v[c]);
                    }
                }
                (lo, hi)
            }
        }
    }
}

/// A material point to create: position and reference volume.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Seed {
    pub x: [f64; 2],
    pub volume: f64,
}

/// Points of a body: `h` is the target cell size, `count` the points per cell, `kind` and
/// `diagonal` those of the background grid.
pub fn seed_points(shape: &BodyShape, h: f64, count: usize, kind: ElementKind, diagonal: Diagonal) -> Result<Vec<Seed>, String> {
    match shape {
        BodyShape::Rectangle { min, max } => {
            let (w, ht) = (max[0] - min[0], max[1] - min[1]);
            let nx = ((w / h).round() as usize).max(1);
            let ny = ((ht / h).round() as usize).max(1);
            let body = StructuredGrid { origin: *min, cell: [w / nx as f64, ht / ny as f64], nx, ny, kind, diagonal }.build();
            let mut out = Vec::new();
            match kind {
                ElementKind::Tri3 => {
                    let rule = triangle_rule(count)?;
                    for e in 0..body.n_elements() {
                        let c = body.element_coords(e);
                        triangle_points(&[c[0], c[1], c[2]], &rule, &mut out);
                    }
                }
                ElementKind::Quad4 => {
                    let rule = quadrature::quad(count).ok_or_else(|| {
                        format!("{count} points per cell is not a quadrilateral rule (use one of {:?})", quadrature::QUAD_COUNTS)
                    })?;
                    for e in 0..body.n_elements() {
                        let c = body.element_coords(e);
                        let p = [c[0], c[1], c[2], c[3]];
                        let area = polygon_area(&c);
                        for q in &rule {
                            let s = quad_shape(&p, [q.coords[0], q.coords[1]]);
                            let x = (0..4).fold([0.0; 2], |acc, a| [acc[0] + s.n[a] * p[a][0], acc[1] + s.n[a] * p[a][1]]);
                            // Exact for parallelograms (constant Jacobian), which all body cells are.
                            out.push(Seed { x, volume: q.weight * area });
                        }
                    }
                }
            }
            Ok(out)
        }
        BodyShape::Polygon { vertices } => {
            let rule = triangle_rule(count)?;
            let mut out = Vec::new();
            for t in triangulate(vertices)? {
                let longest = (0..3).map(|i| dist(t[i], t[(i + 1) % 3])).fold(0.0, f64::max);
                let m = ((longest / h).ceil() as usize).max(1);
                for sub in subdivide(&t, m) {
                    triangle_points(&sub, &rule, &mut out);
                }
            }
            Ok(out)
        }
    }
}

fn triangle_rule(count: usize) -> Result<Vec<QuadraturePoint>, String> {
    quadrature::triangle(count)
        .ok_or_else(|| format!("{count} points per cell is not a triangle rule (use one of {:?})", quadrature::TRIANGLE_COUNTS))
}

fn triangle_points(t: &[[f64; 2]; 3], rule: &[QuadraturePoint], out: &mut Vec<Seed>) {
    let area = polygon_area(t).abs();
    for q in rule {
        let x = [0, 1].map(|c| q.coords[0] * t[0][c] + q.coords[1] * t[1][c] + q.coords[2] * t[2][c]);
        out.push(Seed { x, volume: q.weight * area });
    }
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

/// Split a triangle into m² similar triangles.
fn subdivide(t: &[[f64; 2]; 3], m: usize) -> Vec<[[f64; 2]; 3]> {
    let p = |i: usize, j: usize| {
        let (a, b) = (i as f64 / m as f64, j as f64 / m as f64);
        [0, 1].map(|c| t[0][c] + a * (t[1][c] - t[0][c]) + b * (t[2][c] - t[0][c]))
    };
    let mut out = Vec::with_capacity(m * m);
    for j in 0..m {
        for i in 0..m - j {
            out.push([p(i, j), p(i + 1, j), p(i, j + 1)]);
            if i + j + 2 <= m {
                out.push([p(i + 1, j), p(i + 1, j + 1), p(i, j + 1)]);
            }
        }
    }
    out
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
        let shape = BodyShape::Rectangle { min: [-0.1, 0.0], max: [0.1, 0.15] };
        for (kind, n) in [(ElementKind::Tri3, 12), (ElementKind::Quad4, 4)] {
            let pts = seed_points(&shape, 0.004, n, kind, Diagonal::Right).unwrap();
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
        let pts = seed_points(&BodyShape::Polygon { vertices: l.clone() }, 0.3, 6, ElementKind::Tri3, Diagonal::Right).unwrap();
        let vol: f64 = pts.iter().map(|s| s.volume).sum();
        assert!((vol - 3.0).abs() < 1e-12);
        assert!(pts.iter().all(|s| !(s.x[0] > 1.0 && s.x[1] > 1.0)), "a point outside the L");
        assert!(triangulate(&[[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]).is_err(), "bow-tie accepted");
    }
}
