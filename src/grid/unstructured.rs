//! Unstructured background meshes (from Gmsh: [`crate::case`] reads the file), with their named
//! boundary groups.
//!
//! The elements are one linear kind (triangles, quadrilaterals, tetrahedra or hexahedra), their
//! nodes renumbered 0…n−1 and each element turned positively oriented (a mirrored corner order
//! reversed: triangle 0 2 1, quadrilateral 0 3 2 1, tetrahedron 0 2 1 3, hexahedron
//! 0 3 2 1 4 7 6 5), so that the shape functions' Jacobians are positive. Points are located by
//! the bins of [`super::locate`].
//!
//! **Boundary.** A face (an edge in 2D) is on the mesh's boundary when one element alone has it.
//! The boundary faces that lie in a plane of the bounding box form the box's sides (`left`,
//! `right`, … as on a structured grid, with the box's outward normals), so a box meshed
//! unstructured takes the same side conditions. A **group** is a named set of boundary faces (a
//! physical group of lines in 2D, of surfaces in 3D): its nodes, and at each node the unit
//! normal n_I = Σ_f A_f / |Σ_f A_f| summed over the group's faces f at the node, A_f the face's
//! outward area vector (pointing away from its element). On a straight group the normal is the
//! face normal; on a curved one it is the area-weighted mean of the faces meeting at the node,
//! which is the normal of the curve to O(h²) for a smooth curve of faces of equal size.

use super::element::ElementKind;
use super::faces::local_faces;
use super::{Mesh, Side};
use crate::math::dim::side_names;
use std::collections::HashMap;

/// A named group of boundary nodes, each with its outward unit normal and its share of the
/// group's faces: Σ_f A_f / n_f over the faces f at the node (A_f the outward area vector, n_f
/// the face's node count) — the consistent nodal load of a uniform pressure on linear faces
/// (exact for lines and triangles, and for quadrilaterals that are parallelograms) — and the
/// scalar Σ_f |A_f| / n_f, that of a uniform traction.
#[derive(Clone, Debug, PartialEq)]
pub struct NodeGroup<const D: usize> {
    pub name: String,
    pub nodes: Vec<u32>,
    pub normals: Vec<[f64; D]>,
    pub shares: Vec<[f64; D]>,
    pub areas: Vec<f64>,
}

impl<const D: usize> NodeGroup<D> {
    /// The axis and outward sign of a node's normal, when it lies along one (to 1e-9).
    pub fn axis_of(normal: &[f64; D]) -> Option<(usize, f64)> {
        (0..D).find(|&k| normal[k].abs() > 1.0 - 1e-9).map(|k| (k, normal[k].signum()))
    }
}

/// Corner orders that mirror an element of each kind.
fn mirrored(kind: ElementKind) -> &'static [usize] {
    match kind {
        ElementKind::Tri3 => &[0, 2, 1],
        ElementKind::Quad4 => &[0, 3, 2, 1],
        ElementKind::Tet4 => &[0, 2, 1, 3],
        ElementKind::Hex8 => &[0, 3, 2, 1, 4, 7, 6, 5],
    }
}

fn sub<const D: usize>(a: &[f64; D], b: &[f64; D]) -> [f64; 3] {
    let mut d = [0.0; 3];
    for k in 0..D {
        d[k] = a[k] - b[k];
    }
    d
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn dot3(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The orientation of an element: the sign of its Jacobian at the centre (times a positive
/// factor).
fn orientation<const D: usize>(kind: ElementKind, x: &[[f64; D]]) -> f64 {
    match kind {
        ElementKind::Tri3 => cross(sub(&x[1], &x[0]), sub(&x[2], &x[0]))[2],
        ElementKind::Quad4 => cross(sub(&x[2], &x[0]), sub(&x[3], &x[1]))[2],
        ElementKind::Tet4 => dot3(cross(sub(&x[1], &x[0]), sub(&x[2], &x[0])), sub(&x[3], &x[0])),
        ElementKind::Hex8 => {
            // ∂x/∂ξ, ∂x/∂η, ∂x/∂ζ at the centre, each a mean of four edges.
            let edge = |pairs: [(usize, usize); 4]| {
                let mut d = [0.0; 3];
                for (a, b) in pairs {
                    let e = sub(&x[b], &x[a]);
                    for k in 0..3 {
                        d[k] += e[k];
                    }
                }
                d
            };
            let g1 = edge([(0, 1), (3, 2), (4, 5), (7, 6)]);
            let g2 = edge([(0, 3), (1, 2), (4, 7), (5, 6)]);
            let g3 = edge([(0, 4), (1, 5), (2, 6), (3, 7)]);
            dot3(cross(g1, g2), g3)
        }
    }
}

/// The area vector of a face (its nodes in cyclic order), up to its sign: length × in-plane
/// normal in 2D, ½ of the diagonals' cross product in 3D.
fn area_vector<const D: usize>(x: &[[f64; D]]) -> [f64; D] {
    let v = match x.len() {
        2 => {
            let t = sub(&x[1], &x[0]);
            [t[1], -t[0], 0.0]
        }
        3 => cross(sub(&x[1], &x[0]), sub(&x[2], &x[0])).map(|v| 0.5 * v),
        _ => cross(sub(&x[2], &x[0]), sub(&x[3], &x[1])).map(|v| 0.5 * v),
    };
    std::array::from_fn(|k| v[k])
}

fn key(nodes: &[u32]) -> [u32; 4] {
    let mut k = [u32::MAX; 4];
    k[..nodes.len()].copy_from_slice(nodes);
    k[..nodes.len()].sort_unstable();
    k
}

/// A mesh of `kind` elements on `nodes` with connectivity `conn` (any orientation), its box
/// sides found and its `groups` — (name, faces as node lists) — given their nodes' normals.
/// Errors say which element or face is at fault (1-based, in the order given).
pub fn mesh<const D: usize>(
    kind: ElementKind,
    nodes: Vec<[f64; D]>,
    mut conn: Vec<u32>,
    groups: &[(String, Vec<Vec<u32>>)],
) -> Result<Mesh<D>, String> {
    let nn = kind.nodes();
    if conn.is_empty() {
        return Err(format!("has no {D}D elements"));
    }
    let (mut lo, mut hi) = ([f64::INFINITY; D], [f64::NEG_INFINITY; D]);
    for x in &nodes {
        for k in 0..D {
            lo[k] = lo[k].min(x[k]);
            hi[k] = hi[k].max(x[k]);
        }
    }
    let span = (0..D).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
    // Orientation: a mirrored element has its corners reversed; a flat one is refused.
    let n_elements = conn.len() / nn;
    for e in 0..n_elements {
        let x: Vec<[f64; D]> = conn[e * nn..(e + 1) * nn].iter().map(|&n| nodes[n as usize]).collect();
        let s = orientation(kind, &x);
        if !(s.abs() > 1e-12 * span.powi(D as i32)) {
            return Err(format!("element {} (a {}) has no {}", e + 1, kind.name(), if D == 2 { "area" } else { "volume" }));
        }
        if s < 0.0 {
            let old: Vec<u32> = conn[e * nn..(e + 1) * nn].to_vec();
            for (a, &m) in mirrored(kind).iter().enumerate() {
                conn[e * nn + a] = old[m];
            }
        }
    }
    // Boundary faces: those one element alone has, with that element and its local face.
    let faces = local_faces(kind);
    let mut count: HashMap<[u32; 4], (u32, usize, u32)> = HashMap::new();
    for e in 0..n_elements {
        for (lf, f) in faces.iter().enumerate() {
            let ids: Vec<u32> = f.iter().map(|&l| conn[e * nn + l]).collect();
            count.entry(key(&ids)).and_modify(|c| c.2 += 1).or_insert((e as u32, lf, 1));
        }
    }
    if let Some((_, &(e, _, n))) = count.iter().find(|(_, c)| c.2 > 2) {
        return Err(format!("is not a conforming mesh: a face of element {} is shared by {n} elements", e + 1));
    }
    // Each boundary face's node ids (as its element orders them) and outward area vector.
    let outward = |e: u32, lf: usize| -> (Vec<u32>, [f64; D]) {
        let e = e as usize;
        let ids: Vec<u32> = faces[lf].iter().map(|&l| conn[e * nn + l]).collect();
        let x: Vec<[f64; D]> = ids.iter().map(|&n| nodes[n as usize]).collect();
        let mut a = area_vector(&x);
        let centre = |pts: &mut dyn Iterator<Item = [f64; D]>, m: usize| {
            let mut c = [0.0; D];
            for p in pts {
                for k in 0..D {
                    c[k] += p[k] / m as f64;
                }
            }
            c
        };
        let fc = centre(&mut x.iter().copied(), x.len());
        let ec = centre(&mut conn[e * nn..(e + 1) * nn].iter().map(|&n| nodes[n as usize]), nn);
        if (0..D).map(|k| a[k] * (fc[k] - ec[k])).sum::<f64>() < 0.0 {
            a = a.map(|v| -v);
        }
        (ids, a)
    };
    let mut boundary: Vec<([u32; 4], u32, usize)> = count.iter().filter(|(_, c)| c.2 == 1).map(|(k, c)| (*k, c.0, c.1)).collect();
    boundary.sort_unstable();

    // The bounding box's sides: the boundary faces whose nodes all lie in one of its planes.
    let tol = 1e-9 * span;
    let boundary_ids: Vec<Vec<u32>> =
        boundary.iter().map(|(_, e, lf)| faces[*lf].iter().map(|&l| conn[*e as usize * nn + l]).collect()).collect();
    let mut sides = Vec::new();
    for (k, &(low, high)) in side_names(D).iter().enumerate() {
        for (name, plane, sign) in [(low, lo[k], -1.0), (high, hi[k], 1.0)] {
            let mut on: Vec<u32> = Vec::new();
            for ids in &boundary_ids {
                if ids.iter().all(|&n| (nodes[n as usize][k] - plane).abs() <= tol) {
                    on.extend(ids);
                }
            }
            on.sort_unstable();
            on.dedup();
            let mut normal = [0.0; D];
            normal[k] = sign;
            sides.push(Side { name: name.to_string(), nodes: on, normal });
        }
    }

    // The named groups.
    let mut named = Vec::new();
    for (name, group) in groups {
        let mut sum: std::collections::BTreeMap<u32, ([f64; D], f64)> = Default::default();
        for (i, f) in group.iter().enumerate() {
            let Some(&(e, lf, 1)) = count.get(&key(f)) else {
                let at: Vec<String> = f.iter().map(|&n| format!("{:?}", nodes[n as usize])).collect();
                return Err(format!("group `{name}`: its face {} (nodes at {}) is not on the mesh's boundary", i + 1, at.join(", ")));
            };
            let (ids, a) = outward(e, lf);
            let (m, len) = (ids.len() as f64, a.iter().map(|v| v * v).sum::<f64>().sqrt());
            for n in ids {
                let s = sum.entry(n).or_insert(([0.0; D], 0.0));
                for k in 0..D {
                    s.0[k] += a[k] / m;
                }
                s.1 += len / m;
            }
        }
        let mut g = NodeGroup { name: name.clone(), nodes: Vec::new(), normals: Vec::new(), shares: Vec::new(), areas: Vec::new() };
        for (n, (share, area)) in sum {
            let len = share.iter().map(|v| v * v).sum::<f64>().sqrt();
            g.nodes.push(n);
            g.normals.push(share.map(|v| v / len));
            g.shares.push(share);
            g.areas.push(area);
        }
        named.push(g);
    }
    let mut mesh = Mesh::from_elements(kind, nodes, conn, sides);
    mesh.groups = named;
    for e in 0..mesh.n_elements() {
        if !(mesh.element_measure(e) > 0.0) {
            return Err(format!("element {} (a {}) is inverted or degenerate (its corners cross)", e + 1, kind.name()));
        }
    }
    Ok(mesh)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two triangles of the unit square, one given clockwise; the group "base" is the bottom
    /// edge, "slope" the diagonal-free right edge and top edge together.
    #[test]
    fn orients_elements_finds_sides_and_group_normals() {
        let nodes = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let conn = vec![0, 1, 2, 0, 3, 2]; // the second clockwise
        let groups = vec![("base".to_string(), vec![vec![1, 0]]), ("corner".to_string(), vec![vec![1, 2], vec![2, 3]])];
        let m = mesh::<2>(ElementKind::Tri3, nodes, conn, &groups).unwrap();
        assert_eq!(m.element(1), &[0, 2, 3]);
        assert!((0..2).all(|e| (m.element_measure(e) - 0.5).abs() < 1e-15));
        let side = |n: &str| m.side(n).unwrap().nodes.clone();
        assert_eq!((side("left"), side("right"), side("bottom"), side("top")), (vec![0, 3], vec![1, 2], vec![0, 1], vec![2, 3]));
        assert_eq!(m.groups[0].nodes, vec![0, 1]);
        assert_eq!(m.groups[0].normals, vec![[0.0, -1.0]; 2]);
        // At the corner node 2 the right and top edges' normals meet: (1, 1)/√2.
        let g = &m.groups[1];
        assert_eq!(g.nodes, vec![1, 2, 3]);
        // Each edge of length 1 hands half its area vector to each end.
        assert_eq!(g.shares, vec![[0.5, 0.0], [0.5, 0.5], [0.0, 0.5]]);
        assert_eq!(g.areas, vec![0.5, 1.0, 0.5]);
        let r = 0.5f64.sqrt();
        assert!((g.normals[1][0] - r).abs() < 1e-15 && (g.normals[1][1] - r).abs() < 1e-15);
        assert_eq!((g.normals[0], g.normals[2]), ([1.0, 0.0], [0.0, 1.0]));
        assert_eq!(NodeGroup::<2>::axis_of(&g.normals[0]), Some((0, 1.0)));
        assert_eq!(NodeGroup::<2>::axis_of(&g.normals[1]), None);
        // Each node's local cell size: two triangles of a unit square make a cell of 1 m; a 2 m
        // × 1 m rectangle beside it, split likewise, cells of √2 m (its nodes and the shared ones).
        assert!((0..4).all(|i| (m.local_size(i) - 1.0).abs() < 1e-15));
        let wide = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [3.0, 0.0], [3.0, 1.0]];
        let g = mesh::<2>(ElementKind::Tri3, wide, vec![0, 1, 2, 0, 2, 3, 1, 4, 5, 1, 5, 2], &[]).unwrap();
        let sizes: Vec<f64> = (0..6).map(|i| g.local_size(i)).collect();
        let r2 = 2f64.sqrt();
        assert!(sizes.iter().zip([1.0, r2, r2, 1.0, r2, r2]).all(|(a, b)| (a - b).abs() < 1e-15), "{sizes:?}");
        // A face inside the mesh, and a flat element, are refused.
        let inner = vec![("inner".to_string(), vec![vec![0, 2]])];
        let e = mesh::<2>(ElementKind::Tri3, m.nodes.clone(), vec![0, 1, 2, 0, 2, 3], &inner).unwrap_err();
        assert!(e.contains("group `inner`") && e.contains("not on the mesh's boundary"), "{e}");
        let e = mesh::<2>(ElementKind::Tri3, vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]], vec![0, 1, 2], &[]).unwrap_err();
        assert!(e.contains("element 1") && e.contains("no area"), "{e}");
    }

    /// A unit cube as one hexahedron given mirrored (top face first): reoriented, its volume 1,
    /// its six sides of four nodes each, a group of its top face with normal +z.
    #[test]
    fn a_mirrored_hexahedron_is_turned_and_its_faces_point_out() {
        let c = |i: usize| [(i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64];
        // VTK order 0 1 3 2 / 4 5 7 6 on the lattice corners, then top and bottom swapped.
        let order = [4usize, 5, 7, 6, 0, 1, 3, 2];
        let nodes: Vec<[f64; 3]> = (0..8).map(c).collect();
        let conn: Vec<u32> = order.iter().map(|&i| i as u32).collect();
        let groups = vec![("lid".to_string(), vec![vec![4, 5, 7, 6]])];
        let m = mesh::<3>(ElementKind::Hex8, nodes, conn, &groups).unwrap();
        assert!((m.element_measure(0) - 1.0).abs() < 1e-14);
        for s in &m.sides {
            assert_eq!(s.nodes.len(), 4, "{}", s.name);
        }
        assert_eq!(m.side("top").unwrap().nodes, vec![4, 5, 6, 7]);
        assert_eq!(m.groups[0].normals, vec![[0.0, 0.0, 1.0]; 4]);
    }
}
