//! The background mesh in D dimensions: linear simplices or multilinear cubes (triangles and
//! quadrilaterals in 2D, tetrahedra and hexahedra in 3D), with point location.
//!
//! The mesh is fixed in space: every step maps the material points onto it, solves on its nodes
//! and then resets it (docs/theory.md §1). It is stored as plain node coordinates and
//! connectivity so that structured and unstructured meshes share one data model; only point
//! location differs (an O(1) index for structured grids, bins otherwise — see [`locate`]).

pub mod element;
pub mod faces;
pub mod gimp;
pub mod locate;
pub mod periodic;
pub mod structured;
pub mod unstructured;

pub use element::{ElementKind, Family, MAX_NODES, ReferenceElement, Shape};
pub use structured::{Diagonal, StructuredGrid};

use element::simplex::SimplexGeometry;
use element::{Cube, Simplex};
use gimp::Gimp;
use locate::Locator;

/// A named set of boundary nodes with its outward unit normal (used by slip conditions).
#[derive(Clone, Debug)]
pub struct Side<const D: usize> {
    pub name: String,
    pub nodes: Vec<u32>,
    pub normal: [f64; D],
}

#[derive(Clone, Debug)]
pub struct Mesh<const D: usize> {
    pub kind: ElementKind,
    pub nodes: Vec<[f64; D]>,
    conn: Vec<u32>,
    /// The connectivity whose nodes carry each corner's coordinates, where it differs from
    /// `conn` (a periodic mesh: see [`periodic`]); empty otherwise.
    geometry: Vec<u32>,
    /// Each node's image, the node whose unknowns it shares (itself but on a periodic mesh's
    /// far sides); empty when every node is its own.
    images: Vec<u32>,
    /// The period along each axis (a periodic mesh's length along it), or None.
    pub periods: [Option<f64>; D],
    pub sides: Vec<Side<D>>,
    /// Named groups of boundary nodes with their normals (an unstructured mesh's; see
    /// [`unstructured`]).
    pub groups: Vec<unstructured::NodeGroup<D>>,
    /// Each node's local cell size, the largest of its elements' (an unstructured mesh's; empty
    /// on a structured grid, whose cells are all [`Self::characteristic_size`]).
    node_size: Vec<f64>,
    simplex: Vec<SimplexGeometry<D>>,
    locator: Locator<D>,
    /// Structured grid description, when the mesh was generated as one.
    pub structured: Option<StructuredGrid<D>>,
    /// The GIMP supports and domain rule, when the mesh interpolates with that basis
    /// ([`Self::use_gimp`]); None: each element's own shape functions.
    gimp: Option<(Gimp<D>, Domain)>,
    /// [`Self::characteristic_size`], formed once (the elements never move).
    characteristic: f64,
}

/// How a GIMP point's domain is sized (see [`gimp`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Domain {
    /// The undeformed half-spacing ½ V₀^(1/D) along every axis (uGIMP).
    Undeformed,
    /// Stretched along each axis k by the norm r_k of row k of F (the spatial extent of a
    /// material box's axis fibres), scaled by (J / Π r_k)^(1/D) so that the box keeps the
    /// point's current volume (cpGIMP).
    Deforming,
}

impl<const D: usize> Mesh<D> {
    /// A mesh from explicit nodes and connectivity (positively oriented elements, VTK node
    /// order); point location by bins.
    pub fn from_elements(kind: ElementKind, nodes: Vec<[f64; D]>, conn: Vec<u32>, sides: Vec<Side<D>>) -> Self {
        assert_eq!(kind.dim(), D, "a {} mesh in {D} dimensions", kind.name());
        let mut m = Self::with(kind, nodes, conn, sides, None);
        m.locator = Locator::bins(&m);
        let mut size = vec![0.0f64; m.n_nodes()];
        for e in 0..m.n_elements() {
            let s = m.cell_size_of(e);
            for &n in m.element(e) {
                size[n as usize] = size[n as usize].max(s);
            }
        }
        m.node_size = size;
        m
    }

    /// A mesh of these parts, not periodic, its simplices' geometry computed; located by the
    /// structured index when `structured` is given (else the caller sets the locator).
    fn with(kind: ElementKind, nodes: Vec<[f64; D]>, conn: Vec<u32>, sides: Vec<Side<D>>, structured: Option<StructuredGrid<D>>) -> Self {
        let mut m = Self {
            kind,
            nodes,
            conn,
            geometry: Vec::new(),
            images: Vec::new(),
            periods: [None; D],
            sides,
            groups: Vec::new(),
            node_size: Vec::new(),
            simplex: Vec::new(),
            locator: structured.map_or(Locator::None, Locator::Structured),
            structured,
            gimp: None,
            characteristic: f64::NAN,
        };
        m.precompute();
        m
    }

    fn precompute(&mut self) {
        if self.kind.family() == Family::Simplex {
            self.simplex = (0..self.n_elements()).map(|e| SimplexGeometry::new(&self.corners(e)[..D + 1])).collect();
        }
        let total: f64 = (0..self.n_elements()).map(|e| self.element_measure(e)).sum();
        let mean = total / self.n_elements() as f64 * self.elements_per_cell();
        self.characteristic = if D == 2 { mean.sqrt() } else { mean.cbrt() };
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

    /// The connectivity of the elements' corner positions: [`Self::connectivity`] but for a
    /// periodic mesh, whose elements at the seam take their positions from the far side's
    /// nodes (what a picture of the mesh draws).
    pub fn geometric_connectivity(&self) -> &[u32] {
        if self.geometry.is_empty() { &self.conn } else { &self.geometry }
    }

    /// The node whose unknowns node i shares: i itself, or on a periodic mesh's far side the
    /// near side's node.
    #[inline]
    pub fn image(&self, i: usize) -> usize {
        self.images.get(i).map_or(i, |&j| j as usize)
    }

    /// The nodes whose coordinates element e's corners have.
    #[inline]
    fn corner_nodes(&self, e: usize) -> &[u32] {
        let nn = self.kind.nodes();
        &self.geometric_connectivity()[e * nn..(e + 1) * nn]
    }

    /// Position of corner `a` of element e.
    #[inline]
    pub fn corner(&self, e: usize, a: usize) -> [f64; D] {
        self.nodes[self.corner_nodes(e)[a] as usize]
    }

    /// Corner coordinates of element e (the first `kind.nodes()` entries).
    #[inline]
    pub fn corners(&self, e: usize) -> [[f64; D]; MAX_NODES] {
        let mut c = [[0.0; D]; MAX_NODES];
        for (a, &n) in self.corner_nodes(e).iter().enumerate() {
            c[a] = self.nodes[n as usize];
        }
        c
    }

    /// Corner coordinates of element e.
    pub fn element_coords(&self, e: usize) -> Vec<[f64; D]> {
        self.corner_nodes(e).iter().map(|&n| self.nodes[n as usize]).collect()
    }

    /// Natural coordinates ξ of x in element e, if x lies in it (simplex: (λ₁, …, λ_D); cube:
    /// ξ ∈ [−1, 1]^D). A point's ξ and its element determine its shape functions
    /// ([`Self::shape`]), so they are what a located point stores.
    #[inline]
    pub fn natural_in(&self, e: usize, x: [f64; D]) -> Option<[f64; D]> {
        match self.kind.family() {
            Family::Simplex => self.simplex[e].natural_inside(&x),
            Family::Cube => {
                let c = self.corners(e);
                let xi = Cube::natural(&c[..1 << D], &x)?;
                <Cube as ReferenceElement<D>>::inside(&xi).then_some(xi)
            }
        }
    }

    /// How far natural coordinates ξ lie inside their element: the smallest barycentric
    /// coordinate (simplex) or 1 − max |ξ_k| (cube); negative outside.
    #[inline]
    pub fn inside_margin(&self, xi: &[f64; D]) -> f64 {
        match self.kind.family() {
            Family::Simplex => xi.iter().fold(1.0 - xi.iter().sum::<f64>(), |m, &v| m.min(v)),
            Family::Cube => 1.0 - xi.iter().fold(0.0f64, |m, v| m.max(v.abs())),
        }
    }

    /// Shape functions and spatial gradients in element e at natural coordinates ξ.
    #[inline]
    pub fn shape(&self, e: usize, xi: &[f64; D]) -> Shape<D> {
        match self.kind.family() {
            Family::Simplex => self.simplex[e].shape_natural(xi),
            Family::Cube => {
                let c = self.corners(e);
                Cube::shape(&c[..1 << D], xi)
            }
        }
    }

    /// Shape function values at natural coordinates ξ (the same numbers as [`Self::shape`]'s).
    #[inline]
    pub fn values(&self, xi: &[f64; D]) -> [f64; MAX_NODES] {
        match self.kind.family() {
            Family::Simplex => SimplexGeometry::values(xi),
            Family::Cube => Cube::values(xi),
        }
    }

    /// The value of shape function `a` at natural coordinates ξ (the same number as
    /// [`Self::values`]' entry a).
    #[inline]
    pub fn value(&self, a: usize, xi: &[f64; D]) -> f64 {
        match self.kind.family() {
            Family::Simplex => SimplexGeometry::value(a, xi),
            Family::Cube => Cube::value(a, xi),
        }
    }

    /// Shape functions of element e at x, wherever x lies: the element's (multi)linear
    /// functions continued beyond it (None only where a cube's map cannot be inverted at x).
    pub fn shape_extended(&self, e: usize, x: [f64; D]) -> Option<Shape<D>> {
        match self.kind.family() {
            Family::Simplex => Some(self.simplex[e].shape(&x)),
            Family::Cube => {
                let c = self.corners(e);
                Cube::natural(&c[..1 << D], &x).map(|xi| Cube::shape(&c[..1 << D], &xi))
            }
        }
    }

    /// Shape functions of element e at x, if x lies in it.
    #[inline]
    pub fn shape_in(&self, e: usize, x: [f64; D]) -> Option<Shape<D>> {
        self.natural_in(e, x).map(|xi| self.shape(e, &xi))
    }

    /// The element containing x and x's natural coordinates there; None outside the mesh.
    #[inline]
    pub fn find(&self, x: [f64; D]) -> Option<(u32, [f64; D])> {
        self.locator.find(self, x)
    }

    /// The element containing x and the shape functions there; None outside the mesh.
    pub fn locate(&self, x: [f64; D]) -> Option<(u32, Shape<D>)> {
        self.find(x).map(|(e, xi)| (e, self.shape(e as usize, &xi)))
    }

    /// Interpolate with the GIMP basis from now on: points are grouped by their 3^D-node
    /// supports instead of elements. Needs a structured grid of squares or cubes (periodic axes
    /// set before), two cells at least along each axis.
    pub fn use_gimp(&mut self, domain: Domain) -> Result<(), String> {
        let g = self.structured.ok_or("needs a structured grid")?;
        if self.kind.family() != Family::Cube {
            return Err(format!("needs square or cube cells, not {}s", self.kind.name()));
        }
        self.gimp = Some((Gimp::new(g, std::array::from_fn(|k| self.periods[k].is_some()))?, domain));
        Ok(())
    }

    /// The GIMP domain rule, if the mesh interpolates with that basis.
    /// The GIMP supports, when the mesh interpolates with that basis.
    pub fn gimp(&self) -> Option<&Gimp<D>> {
        self.gimp.as_ref().map(|g| &g.0)
    }

    pub fn gimp_domain(&self) -> Option<Domain> {
        self.gimp.as_ref().map(|g| g.1)
    }

    /// Whether every point of a support has the same shape function gradients: linear
    /// simplices under the linear basis (not GIMP, whose stencils' gradients vary).
    pub fn constant_gradients(&self) -> bool {
        self.gimp.is_none() && self.kind.family() == Family::Simplex
    }

    /// Supports of the basis: the elements, or the GIMP stencils. A point belongs to one support
    /// and its shape functions are nonzero on that support's nodes only.
    pub fn n_supports(&self) -> usize {
        self.gimp.as_ref().map_or_else(|| self.n_elements(), |g| g.0.n_supports())
    }

    /// Nodes per support.
    pub fn support_size(&self) -> usize {
        if self.gimp.is_some() { Gimp::<D>::nodes_per_support() } else { self.kind.nodes() }
    }

    /// Node ids of support s.
    #[inline]
    pub fn support(&self, s: usize) -> &[u32] {
        match &self.gimp {
            Some((g, _)) => g.support(s),
            None => self.element(s),
        }
    }

    /// The position of local node a of support s (an element's corner; across a periodic seam
    /// the one next to the support's other nodes).
    #[inline]
    pub fn support_node(&self, s: usize, a: usize) -> [f64; D] {
        match &self.gimp {
            Some((g, _)) => g.node_position(s, a),
            None => self.corner(s, a),
        }
    }

    /// The half-widths of a point's GIMP domain from its reference volume and deformation
    /// gradient (rows and columns beyond D unused); zero under the linear basis.
    pub fn half_widths(&self, volume0: f64, f: &crate::math::tensor::Mat3) -> [f64; D] {
        let Some((_, domain)) = &self.gimp else { return [0.0; D] };
        let l0 = 0.5 * volume0.powf(1.0 / D as f64);
        match domain {
            Domain::Undeformed => [l0; D],
            Domain::Deforming => {
                let r: [f64; D] = std::array::from_fn(|k| (0..D).map(|j| f[(k, j)] * f[(k, j)]).sum::<f64>().sqrt());
                let block: [[f64; D]; D] = std::array::from_fn(|i| std::array::from_fn(|j| f[(i, j)]));
                let scale = (crate::math::dim::det(&block).abs() / r.iter().product::<f64>()).powf(1.0 / D as f64);
                r.map(|rk| l0 * rk * scale)
            }
        }
    }

    /// The PPP projection matrix of GIMP support s for points of half-widths `half` (see
    /// [`Gimp::centred_mass`]); None under the linear basis (its elements have their own).
    pub fn support_centred_mass(&self, s: usize, half: &[f64; D]) -> Option<[[f64; MAX_NODES]; MAX_NODES]> {
        self.gimp.as_ref().map(|(g, _)| g.centred_mass(s, half))
    }

    /// The support holding x and x's local coordinates there; None outside the mesh.
    #[inline]
    pub fn find_support(&self, x: [f64; D]) -> Option<(u32, [f64; D])> {
        match &self.gimp {
            Some((g, _)) => g.find(x),
            None => self.find(x),
        }
    }

    /// Shape functions and spatial gradients on support s at local coordinates ξ, for a point
    /// of domain half-widths `half` (GIMP only).
    #[inline]
    pub fn support_shape(&self, s: usize, xi: &[f64; D], half: &[f64; D]) -> Shape<D> {
        match &self.gimp {
            Some((g, _)) => g.shape(s, xi, half),
            None => self.shape(s, xi),
        }
    }

    /// Shape function values on support s (the same numbers as [`Self::support_shape`]'s).
    #[inline]
    pub fn support_values(&self, s: usize, xi: &[f64; D], half: &[f64; D]) -> [f64; MAX_NODES] {
        match &self.gimp {
            Some((g, _)) => g.values(s, xi, half),
            None => self.values(xi),
        }
    }

    /// The value of shape function `a` on support s (the same number as
    /// [`Self::support_values`]' entry a).
    #[inline]
    pub fn support_value(&self, s: usize, a: usize, xi: &[f64; D], half: &[f64; D]) -> f64 {
        match &self.gimp {
            Some((g, _)) => g.value(s, a, xi, half),
            None => self.value(a, xi),
        }
    }

    pub fn side(&self, name: &str) -> Option<&Side<D>> {
        self.sides.iter().find(|s| s.name == name)
    }

    /// The named boundary group, if the mesh has it.
    pub fn group(&self, name: &str) -> Option<&unstructured::NodeGroup<D>> {
        self.groups.iter().find(|g| g.name == name)
    }

    /// Axis-aligned bounding box (min, max).
    pub fn bounds(&self) -> ([f64; D], [f64; D]) {
        let mut lo = [f64::INFINITY; D];
        let mut hi = [f64::NEG_INFINITY; D];
        for p in &self.nodes {
            for c in 0..D {
                lo[c] = lo[c].min(p[c]);
                hi[c] = hi[c].max(p[c]);
            }
        }
        (lo, hi)
    }

    /// Area (2D) or volume (3D) of element e.
    pub fn element_measure(&self, e: usize) -> f64 {
        let c = self.corners(e);
        let c = &c[..self.kind.nodes()];
        match self.kind.family() {
            Family::Simplex => <Simplex as ReferenceElement<D>>::measure(c),
            Family::Cube => <Cube as ReferenceElement<D>>::measure(c),
        }
    }

    /// A characteristic element size: the side of the cube (square) of the mean cell volume,
    /// counting a split cube's simplices as one cell (2 triangles, 6 tetrahedra).
    pub fn characteristic_size(&self) -> f64 {
        self.characteristic
    }

    /// Elements of the kind that make one square or cube cell (2 triangles, 6 tetrahedra).
    fn elements_per_cell(&self) -> f64 {
        match self.kind {
            ElementKind::Tri3 => 2.0,
            ElementKind::Tet4 => 6.0,
            _ => 1.0,
        }
    }

    /// Element e's cell size: the side of the square or cube of its measure times
    /// [`Self::elements_per_cell`].
    fn cell_size_of(&self, e: usize) -> f64 {
        (self.element_measure(e) * self.elements_per_cell()).powf(1.0 / D as f64)
    }

    /// The cell size around node i: the largest of its elements' on an unstructured mesh (a
    /// graded mesh's local size), [`Self::characteristic_size`] on a structured grid.
    pub fn local_size(&self, i: usize) -> f64 {
        self.node_size.get(i).copied().unwrap_or_else(|| self.characteristic_size())
    }
}
