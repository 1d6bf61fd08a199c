//! The background mesh: linear triangles or quadrilaterals, with point location.
//!
//! The mesh is fixed in space: every step maps the material points onto it, solves on its nodes
//! and then resets it (theory.md §1). It is stored as plain node coordinates and connectivity so
//! that structured and unstructured meshes share one data model; only point location differs
//! (an O(1) index for structured grids, bins otherwise — see [`locate`]).

pub mod element;
pub mod locate;
pub mod structured;

pub use element::{ElementKind, MAX_NODES, Shape};
pub use structured::{Diagonal, StructuredGrid};

use element::{TriGeometry, quad_inside, quad_natural, quad_shape};
use locate::Locator;

/// A named set of boundary nodes with its outward unit normal (used by slip conditions).
#[derive(Clone, Debug)]
pub struct Side {
    pub name: String,
    pub nodes: Vec<u32>,
    pub normal: [f64; 2],
}

#[derive(Clone, Debug)]
pub struct Mesh {
    pub kind: ElementKind,
    pub nodes: Vec<[f64; 2]>,
    conn: Vec<u32>,
    pub sides: Vec<Side>,
    tri: Vec<TriGeometry>,
    locator: Locator,
    /// Structured grid description, when the mesh was generated as one.
    pub structured: Option<StructuredGrid>,
}

impl Mesh {
    /// A mesh from explicit nodes and connectivity (counter-clockwise elements); point location by
    /// bins.
    pub fn from_elements(kind: ElementKind, nodes: Vec<[f64; 2]>, conn: Vec<u32>, sides: Vec<Side>) -> Self {
        let mut m = Self { kind, nodes, conn, sides, tri: Vec::new(), locator: Locator::None, structured: None };
        m.precompute();
        m.locator = Locator::bins(&m);
        m
    }

    fn precompute(&mut self) {
        if self.kind == ElementKind::Tri3 {
            self.tri = (0..self.n_elements()).map(|e| TriGeometry::new(self.coords3(e))).collect();
        }
    }

    pub fn n_elements(&self) -> usize {
        self.conn.len() / self.kind.nodes()
    }

    pub fn n_nodes(&self) -> usize {
        self.nodes.len()
    }

    /// Node ids of element e.
    #[inline]
    pub fn element(&self, e: usize) -> &[u32] {
        let nn = self.kind.nodes();
        &self.conn[e * nn..(e + 1) * nn]
    }

    pub fn connectivity(&self) -> &[u32] {
        &self.conn
    }

    fn coords3(&self, e: usize) -> [[f64; 2]; 3] {
        let n = self.element(e);
        [self.nodes[n[0] as usize], self.nodes[n[1] as usize], self.nodes[n[2] as usize]]
    }

    fn coords4(&self, e: usize) -> [[f64; 2]; 4] {
        let n = self.element(e);
        [0, 1, 2, 3].map(|a| self.nodes[n[a] as usize])
    }

    /// Corner coordinates of element e.
    pub fn element_coords(&self, e: usize) -> Vec<[f64; 2]> {
        self.element(e).iter().map(|&n| self.nodes[n as usize]).collect()
    }

    /// Shape functions of element e at x, if x lies in it.
    #[inline]
    pub fn shape_in(&self, e: usize, x: [f64; 2]) -> Option<Shape> {
        match self.kind {
            ElementKind::Tri3 => {
                let g = &self.tri[e];
                g.contains(x).then(|| g.shape(x))
            }
            ElementKind::Quad4 => {
                let p = self.coords4(e);
                let xi = quad_natural(&p, x)?;
                quad_inside(xi).then(|| quad_shape(&p, xi))
            }
        }
    }

    /// The element containing x and the shape functions there; None outside the mesh.
    #[inline]
    pub fn locate(&self, x: [f64; 2]) -> Option<(u32, Shape)> {
        self.locator.find(self, x)
    }

    pub fn side(&self, name: &str) -> Option<&Side> {
        self.sides.iter().find(|s| s.name == name)
    }

    /// Axis-aligned bounding box (min, max).
    pub fn bounds(&self) -> ([f64; 2], [f64; 2]) {
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        for p in &self.nodes {
            for c in 0..2 {
                lo[c] = lo[c].min(p[c]);
                hi[c] = hi[c].max(p[c]);
            }
        }
        (lo, hi)
    }

    /// Area of element e.
    pub fn element_area(&self, e: usize) -> f64 {
        element::polygon_area(&self.element_coords(e))
    }

    /// A characteristic element size: √(mean element area).
    pub fn characteristic_size(&self) -> f64 {
        let total: f64 = (0..self.n_elements()).map(|e| self.element_area(e)).sum();
        (total / self.n_elements() as f64 * if self.kind == ElementKind::Tri3 { 2.0 } else { 1.0 }).sqrt()
    }
}
