//! The boundary of a body as small facets, each with its centre and outward area vector
//! N dA (reference configuration): what a surface load on the body is integrated over.
//!
//! - a box: its 2D faces, split into pieces no larger than the requested size along each of the
//!   face's axes (area vector ± (Π lengths) e_axis);
//! - a polygon: the edges of its outer ring taken counter-clockwise and of its holes clockwise,
//!   so that the body lies to the left of every edge and its outward normal is (d_y, −d_x) for an
//!   edge d: Σ N dA = 0 over the whole boundary (a closed curve);
//! - a mesh body: the element faces that no other element shares (matched by their corners'
//!   coordinates, which Gmsh gives once per node), oriented away from their element: segments
//!   in 2D, triangles and quadrilaterals in 3D, split into pieces (a segment into n, a triangle
//!   into n² similar ones, a quadrilateral into n × n bilinear pieces whose area vector is
//!   ½ (c − a) × (d − b), exact for planar pieces).
//!
//! Cylinders have no facets yet.

use super::generate::BodyShape;
use super::mesh_body::{MeshBody, MeshCell};
use crate::grid::faces::local_faces;
use crate::math::dim::{Vector, dot};
use std::collections::HashMap;

/// A piece of a body's boundary: its centre and outward area vector (length: its area, or its
/// length per unit thickness in 2D).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Facet<const D: usize> {
    pub centre: Vector<D>,
    pub area: Vector<D>,
}

/// The facets of a body's boundary, none longer than `size` along any edge.
pub fn facets<const D: usize>(shape: &BodyShape<D>, size: f64) -> Result<Vec<Facet<D>>, String> {
    let mut out = Vec::new();
    match shape {
        BodyShape::Box { min, max } => {
            for axis in 0..D {
                for (face, sign) in [(min[axis], -1.0), (max[axis], 1.0)] {
                    box_face(min, max, axis, face, sign, size, &mut out);
                }
            }
        }
        BodyShape::Polygon { vertices, holes } => {
            ring(vertices, true, size, &mut out);
            for h in holes {
                ring(h, false, size, &mut out);
            }
        }
        BodyShape::Cylinder { .. } => return Err("surface loads on cylinders are not supported yet".into()),
        BodyShape::Mesh(m) => {
            let free = free_faces(m);
            for (i, lf) in free.order.iter().filter_map(|k| free.open.get(k)) {
                let c = &m.cells[*i];
                let corners: Vec<Vector<D>> = local_faces(c.kind)[*lf].iter().map(|&l| c.corners[l]).collect();
                mesh_face(&corners, &centroid(c), size, &mut out);
            }
        }
    }
    Ok(out)
}

/// The facets of a mesh body's named group of faces (a physical group one dimension down in its
/// Gmsh file), each oriented away from the element it bounds; an error when the group is not
/// known or a face of it is not on the body's boundary.
pub fn group_facets<const D: usize>(m: &MeshBody<D>, name: &str, size: f64) -> Result<Vec<Facet<D>>, String> {
    let known: Vec<&str> = m.face_groups.iter().map(|(n, _)| n.as_str()).collect();
    let (_, faces) = m.face_groups.iter().find(|(n, _)| n == name).ok_or_else(|| {
        format!(
            "no such group of {} in the body's mesh (it has: {})",
            if D == 2 { "lines" } else { "faces" },
            if known.is_empty() { "none".to_string() } else { known.join(", ") }
        )
    })?;
    let free = free_faces(m);
    let mut out = Vec::new();
    for f in faces {
        let Some(&(i, _)) = free.open.get(&key(f)) else {
            return Err(format!("has a face at {:?} that is not on the body's boundary", f[0]));
        };
        mesh_face(f, &centroid(&m.cells[i]), size, &mut out);
    }
    Ok(out)
}

/// A face's key: its corners' coordinates, sorted (Gmsh gives each node's once).
fn key<const D: usize>(corners: &[Vector<D>]) -> Vec<[u64; D]> {
    let mut k: Vec<[u64; D]> = corners.iter().map(|c| c.map(f64::to_bits)).collect();
    k.sort_unstable();
    k
}

/// The faces of a mesh body that one element alone holds: key → (element, local face), and
/// their keys in the elements' order.
struct FreeFaces<const D: usize> {
    open: HashMap<Vec<[u64; D]>, (usize, usize)>,
    order: Vec<Vec<[u64; D]>>,
}

fn free_faces<const D: usize>(m: &MeshBody<D>) -> FreeFaces<D> {
    let mut open = HashMap::new();
    let mut order = Vec::new();
    for (i, c) in m.cells.iter().enumerate() {
        for (lf, f) in local_faces(c.kind).iter().enumerate() {
            let corners: Vec<Vector<D>> = f.iter().map(|&l| c.corners[l]).collect();
            let k = key(&corners);
            // A second holder removes it.
            if open.remove(&k).is_none() {
                open.insert(k.clone(), (i, lf));
                order.push(k);
            }
        }
    }
    FreeFaces { open, order }
}

fn centroid<const D: usize>(c: &MeshCell<D>) -> Vector<D> {
    let n = c.kind.nodes();
    std::array::from_fn(|d| c.corners[..n].iter().map(|p| p[d]).sum::<f64>() / n as f64)
}

fn pieces(length: f64, size: f64) -> usize {
    ((length / size).ceil() as usize).max(1)
}

fn box_face<const D: usize>(min: &Vector<D>, max: &Vector<D>, axis: usize, face: f64, sign: f64, size: f64, out: &mut Vec<Facet<D>>) {
    let others: Vec<usize> = (0..D).filter(|&k| k != axis).collect();
    let n: Vec<usize> = others.iter().map(|&k| pieces(max[k] - min[k], size)).collect();
    let step: Vec<f64> = others.iter().zip(&n).map(|(&k, &m)| (max[k] - min[k]) / m as f64).collect();
    let area = sign * step.iter().product::<f64>();
    let total: usize = n.iter().product();
    for idx in 0..total {
        let mut centre = [0.0; D];
        centre[axis] = face;
        let mut rest = idx;
        for (j, &k) in others.iter().enumerate() {
            let i = rest % n[j];
            rest /= n[j];
            centre[k] = min[k] + (i as f64 + 0.5) * step[j];
        }
        let mut a = [0.0; D];
        a[axis] = area;
        out.push(Facet { centre, area: a });
    }
}

/// The edges of a closed polygon, oriented so that the body lies to their left: `outer` rings
/// counter-clockwise, holes clockwise.
fn ring<const D: usize>(vertices: &[[f64; 2]], outer: bool, size: f64, out: &mut Vec<Facet<D>>) {
    let ccw = crate::grid::element::polygon_area(vertices) > 0.0;
    let flip = ccw != outer;
    let n = vertices.len();
    for i in 0..n {
        let (mut a, mut b) = (vertices[i], vertices[(i + 1) % n]);
        if flip {
            std::mem::swap(&mut a, &mut b);
        }
        segment(&[a[0], a[1]], &[b[0], b[1]], size, out);
    }
}

/// A straight edge from a to b with the body on its left, in pieces.
fn segment<const D: usize>(a: &[f64; 2], b: &[f64; 2], size: f64, out: &mut Vec<Facet<D>>) {
    let d = [b[0] - a[0], b[1] - a[1]];
    let m = pieces(d[0].hypot(d[1]), size);
    for i in 0..m {
        let s = (i as f64 + 0.5) / m as f64;
        let mut centre = [0.0; D];
        let mut area = [0.0; D];
        centre[0] = a[0] + s * d[0];
        centre[1] = a[1] + s * d[1];
        area[0] = d[1] / m as f64;
        area[1] = -d[0] / m as f64;
        out.push(Facet { centre, area });
    }
}

fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn lerp<const D: usize>(a: &Vector<D>, b: &Vector<D>, s: f64) -> Vector<D> {
    std::array::from_fn(|k| a[k] + s * (b[k] - a[k]))
}

/// A free face of a mesh element (corners in cyclic order), oriented away from the element's
/// centroid, in pieces.
fn mesh_face<const D: usize>(corners: &[Vector<D>], centroid: &Vector<D>, size: f64, out: &mut Vec<Facet<D>>) {
    let start = out.len();
    let longest =
        (0..corners.len()).map(|i| crate::math::dim::distance(&corners[i], &corners[(i + 1) % corners.len()])).fold(0.0, f64::max);
    let m = pieces(longest, size);
    let to3 = |p: &Vector<D>| -> [f64; 3] { std::array::from_fn(|k| if k < D { p[k] } else { 0.0 }) };
    let mut push = |centre: Vector<D>, a3: [f64; 3]| out.push(Facet { centre, area: std::array::from_fn(|k| a3[k]) });
    match (D, corners.len()) {
        (2, _) => {
            let (a, b) = (corners[0], corners[1]);
            for i in 0..m {
                let (p, q) = (lerp(&a, &b, i as f64 / m as f64), lerp(&a, &b, (i + 1) as f64 / m as f64));
                push(lerp(&p, &q, 0.5), [q[1] - p[1], -(q[0] - p[0]), 0.0]);
            }
        }
        (3, 3) => {
            // n² similar triangles on the barycentric lattice: n(n+1)/2 upright, n(n−1)/2 inverted.
            let (a, b, c) = (corners[0], corners[1], corners[2]);
            let at = |i: usize, j: usize| -> Vector<D> {
                let (s, t) = (i as f64 / m as f64, j as f64 / m as f64);
                std::array::from_fn(|k| a[k] + s * (b[k] - a[k]) + t * (c[k] - a[k]))
            };
            let mut tri = |p: Vector<D>, q: Vector<D>, r: Vector<D>| {
                let centre = std::array::from_fn(|k| (p[k] + q[k] + r[k]) / 3.0);
                let (u, v) = (to3(&p), to3(&q));
                let w = to3(&r);
                let n = cross(&[v[0] - u[0], v[1] - u[1], v[2] - u[2]], &[w[0] - u[0], w[1] - u[1], w[2] - u[2]]);
                push(centre, n.map(|x| 0.5 * x));
            };
            for i in 0..m {
                for j in 0..m - i {
                    tri(at(i, j), at(i + 1, j), at(i, j + 1));
                    if i + j + 1 < m {
                        tri(at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
                    }
                }
            }
        }
        _ => {
            // A quadrilateral, bilinear in (s, t).
            let q = |s: f64, t: f64| -> Vector<D> {
                std::array::from_fn(|k| {
                    (1.0 - s) * (1.0 - t) * corners[0][k]
                        + s * (1.0 - t) * corners[1][k]
                        + s * t * corners[2][k]
                        + (1.0 - s) * t * corners[3][k]
                })
            };
            let h = 1.0 / m as f64;
            for i in 0..m {
                for j in 0..m {
                    let (s0, t0) = (i as f64 * h, j as f64 * h);
                    let (a, b, c, d) = (q(s0, t0), q(s0 + h, t0), q(s0 + h, t0 + h), q(s0, t0 + h));
                    let (a3, b3, c3, d3) = (to3(&a), to3(&b), to3(&c), to3(&d));
                    let n = cross(&[c3[0] - a3[0], c3[1] - a3[1], c3[2] - a3[2]], &[d3[0] - b3[0], d3[1] - b3[1], d3[2] - b3[2]]);
                    push(q(s0 + 0.5 * h, t0 + 0.5 * h), n.map(|x| 0.5 * x));
                }
            }
        }
    }
    // Away from the element: the face's total area vector points from the centroid outwards.
    let total: Vector<D> = std::array::from_fn(|k| out[start..].iter().map(|f| f.area[k]).sum());
    let outward: Vector<D> = std::array::from_fn(|k| corners.iter().map(|p| p[k]).sum::<f64>() / corners.len() as f64 - centroid[k]);
    if dot(&total, &outward) < 0.0 {
        for f in &mut out[start..] {
            f.area = f.area.map(|x| -x);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::ElementKind;
    use std::sync::Arc;

    fn sum<const D: usize>(f: &[Facet<D>]) -> Vector<D> {
        std::array::from_fn(|k| f.iter().map(|x| x.area[k]).sum())
    }

    /// Σ x·(N dA) over a closed boundary is D × the enclosed measure (the divergence theorem
    /// for the field x); Σ N dA = 0.
    fn check_closed<const D: usize>(f: &[Facet<D>], measure: f64) {
        let s = sum(f);
        assert!(s.iter().all(|v| v.abs() < 1e-12), "Σ N dA = {s:?}");
        let flux: f64 = f.iter().map(|x| dot(&x.centre, &x.area)).sum();
        assert!((flux - D as f64 * measure).abs() < 1e-12 * measure.max(1.0), "Σ x·N dA = {flux} for measure {measure}");
    }

    #[test]
    fn box_polygon_and_mesh_boundaries_are_closed_and_outward() {
        let b = BodyShape::<2>::Box { min: [0.0, 0.0], max: [0.3, 0.2] };
        let f = facets(&b, 0.05).unwrap();
        assert_eq!(f.len(), 2 * (4 + 6));
        check_closed(&f, b.measure());
        let b3 = BodyShape::<3>::Box { min: [0.0, 0.0, 0.0], max: [0.3, 0.2, 0.1] };
        check_closed(&facets(&b3, 0.05).unwrap(), b3.measure());
        // A clockwise square with a counter-clockwise hole: orientations are the function's.
        let poly = BodyShape::<2>::Polygon {
            vertices: vec![[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]],
            holes: vec![vec![[0.25, 0.25], [0.75, 0.25], [0.75, 0.5], [0.25, 0.5]]],
        };
        let f = facets(&poly, 0.1).unwrap();
        check_closed(&f, poly.measure());
        // The hole's bottom edge (y = 0.25) faces up, into the hole.
        let bottom: Vec<_> = f.iter().filter(|x| (x.centre[1] - 0.25).abs() < 1e-12 && (x.centre[0] - 0.5).abs() < 0.25).collect();
        assert!(bottom.len() == 5 && bottom.iter().all(|x| x.area[1] > 0.0), "{bottom:?}");
        // Two quads and a triangle in 2D; a hexahedron beside a tetrahedron-free block in 3D.
        let cell2 = |kind: ElementKind, p: &[[f64; 2]]| {
            let mut corners = [[0.0; 2]; 8];
            corners[..p.len()].copy_from_slice(p);
            MeshCell { kind, corners, group: 0 }
        };
        let m = MeshBody::new(
            vec![
                cell2(ElementKind::Quad4, &[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]),
                cell2(ElementKind::Quad4, &[[1.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 1.0]]),
                cell2(ElementKind::Tri3, &[[0.0, 1.0], [2.0, 1.0], [1.0, 2.0]]),
            ],
            vec!["all".into()],
        )
        .unwrap();
        let shape = BodyShape::Mesh(Arc::new(m));
        let f = facets(&shape, 0.3).unwrap();
        check_closed(&f, shape.measure());
        // The shared edges x = 1 (between the quads) are not boundary: no facet centre there
        // below y = 1.
        assert!(f.iter().all(|x| !((x.centre[0] - 1.0).abs() < 1e-12 && x.centre[1] < 1.0)));
        let cell3 = |kind: ElementKind, p: &[[f64; 3]]| {
            let mut corners = [[0.0; 3]; 8];
            corners[..p.len()].copy_from_slice(p);
            MeshCell { kind, corners, group: 0 }
        };
        let cube = |x0: f64| -> Vec<[f64; 3]> {
            vec![
                [x0, 0.0, 0.0],
                [x0 + 1.0, 0.0, 0.0],
                [x0 + 1.0, 1.0, 0.0],
                [x0, 1.0, 0.0],
                [x0, 0.0, 1.0],
                [x0 + 1.0, 0.0, 1.0],
                [x0 + 1.0, 1.0, 1.0],
                [x0, 1.0, 1.0],
            ]
        };
        let m3 = MeshBody::new(
            vec![
                cell3(ElementKind::Hex8, &cube(0.0)),
                cell3(ElementKind::Hex8, &cube(1.0)),
                cell3(ElementKind::Tet4, &[[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [0.0, 1.0, 1.0], [0.0, 0.0, 2.0]]),
            ],
            vec!["all".into()],
        )
        .unwrap();
        // The tetrahedron sits on half of the first cube's top face: that half stays a boundary
        // of both, with opposite normals — the body is still closed.
        let shape3 = BodyShape::Mesh(Arc::new(m3));
        check_closed(&facets(&shape3, 0.4).unwrap(), shape3.measure());
    }
}
