//! Reference elements of the background mesh and of body meshes: the linear simplex (3-node
//! triangle T3, 4-node tetrahedron T4) and the multilinear cube (4-node quadrilateral Q4, 8-node
//! hexahedron H8), behind one trait, [`ReferenceElement`].
//!
//! Each *family* is one file whose shape functions are written once for any dimension D —
//! [`simplex`] (P1: the barycentric coordinates) and [`cube`] (Q1: products of 1D hat
//! functions) — so tri3/tet4 and quad4/hex8 share their code rather than being copied twins. The
//! per-kind parts (node count, VTK cell type, the point-placement rules of [`quadrature`]) hang off
//! [`ElementKind`].
//!
//! A point's shape functions and spatial gradients are a [`Shape`]: arrays sized for the largest
//! support ([`MAX_NODES`] = 27, the 3D GIMP stencil), of which the first `kind.nodes()` entries (or
//! the support's node count) are used.

pub mod cube;
pub mod quadrature;
pub mod simplex;

pub use cube::Cube;
pub use quadrature::QuadraturePoint;
pub use simplex::{Simplex, SimplexGeometry};

/// Largest number of nodes a point's shape functions reach: the 27-node support of the GIMP
/// basis in 3D (an element has 8 at most, the hexahedron).
pub const MAX_NODES: usize = 27;

/// Tolerance on natural coordinates for "inside" tests (points on faces belong to both sides).
pub const INSIDE_TOL: f64 = 1e-10;

/// The element kinds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ElementKind {
    Tri3,
    Quad4,
    Tet4,
    Hex8,
}

/// The two element families.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    /// Linear simplices (T3, T4).
    Simplex,
    /// Multilinear cubes (Q4, H8).
    Cube,
}

impl ElementKind {
    /// Elements of this kind in one cell of the structured grid (a square into 2 triangles, a
    /// cube into 6 tetrahedra).
    pub fn elements_per_cell(self) -> usize {
        match self {
            ElementKind::Tri3 => 2,
            ElementKind::Tet4 => 6,
            ElementKind::Quad4 | ElementKind::Hex8 => 1,
        }
    }

    /// The simplex or cube of dimension `dim`.
    pub const fn of(family: Family, dim: usize) -> Self {
        match (family, dim) {
            (Family::Simplex, 2) => ElementKind::Tri3,
            (Family::Simplex, _) => ElementKind::Tet4,
            (Family::Cube, 2) => ElementKind::Quad4,
            (Family::Cube, _) => ElementKind::Hex8,
        }
    }

    pub const fn family(self) -> Family {
        match self {
            ElementKind::Tri3 | ElementKind::Tet4 => Family::Simplex,
            ElementKind::Quad4 | ElementKind::Hex8 => Family::Cube,
        }
    }

    pub const fn dim(self) -> usize {
        match self {
            ElementKind::Tri3 | ElementKind::Quad4 => 2,
            ElementKind::Tet4 | ElementKind::Hex8 => 3,
        }
    }

    pub const fn nodes(self) -> usize {
        match self {
            ElementKind::Tri3 => 3,
            ElementKind::Quad4 | ElementKind::Tet4 => 4,
            ElementKind::Hex8 => 8,
        }
    }

    /// The name people use.
    pub const fn name(self) -> &'static str {
        match self {
            ElementKind::Tri3 => "triangle",
            ElementKind::Quad4 => "quadrilateral",
            ElementKind::Tet4 => "tetrahedron",
            ElementKind::Hex8 => "hexahedron",
        }
    }

    /// VTK cell type (node orders here are VTK's).
    pub const fn vtk_cell(self) -> vtkio::model::CellType {
        use vtkio::model::CellType;
        match self {
            ElementKind::Tri3 => CellType::Triangle,
            ElementKind::Quad4 => CellType::Quad,
            ElementKind::Tet4 => CellType::Tetra,
            ElementKind::Hex8 => CellType::Hexahedron,
        }
    }

    /// Material points per cell that a body of this kind can be seeded with.
    pub const fn point_counts(self) -> &'static [usize] {
        match self {
            ElementKind::Tri3 => &quadrature::TRIANGLE_COUNTS,
            ElementKind::Quad4 => &quadrature::QUAD_COUNTS,
            ElementKind::Tet4 => &quadrature::TETRAHEDRON_COUNTS,
            ElementKind::Hex8 => &quadrature::HEX_COUNTS,
        }
    }

    /// The default points per cell (the seed's 6 per triangle; 4 per quad, tet; 8 per hex).
    pub const fn default_points(self) -> usize {
        match self {
            ElementKind::Tri3 => 6,
            ElementKind::Quad4 | ElementKind::Tet4 => 4,
            ElementKind::Hex8 => 8,
        }
    }

    /// The point-placement rule with `count` points (None if this kind has none).
    pub fn point_rule(self, count: usize) -> Option<Vec<QuadraturePoint>> {
        self.point_rule_placed(count, quadrature::Placement::Gauss)
    }

    /// The rule with `count` points placed as `placement` says (cubes; simplices have Gauss
    /// rules only, None otherwise).
    pub fn point_rule_placed(self, count: usize, placement: quadrature::Placement) -> Option<Vec<QuadraturePoint>> {
        match (self, placement) {
            (ElementKind::Tri3, quadrature::Placement::Gauss) => quadrature::triangle(count),
            (ElementKind::Tet4, quadrature::Placement::Gauss) => quadrature::tetrahedron(count),
            (ElementKind::Quad4, _) => quadrature::cube_placed(2, count, placement),
            (ElementKind::Hex8, _) => quadrature::cube_placed(3, count, placement),
            _ => None,
        }
    }
}

/// Shape functions and their spatial gradients at a point of an element.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shape<const D: usize> {
    pub n: [f64; MAX_NODES],
    pub grad: [[f64; D]; MAX_NODES],
}

impl<const D: usize> Default for Shape<D> {
    fn default() -> Self {
        Self { n: [0.0; MAX_NODES], grad: [[0.0; D]; MAX_NODES] }
    }
}

/// A reference element of some family in D dimensions.
pub trait ReferenceElement<const D: usize> {
    /// Node count.
    const NODES: usize;
    /// The element kind of this family in D dimensions.
    const KIND: ElementKind;

    /// Shape functions and their derivatives with respect to the natural coordinates ξ.
    fn reference(xi: &[f64; D]) -> ([f64; MAX_NODES], [[f64; D]; MAX_NODES]);

    /// Whether natural coordinates lie in the reference cell (with [`INSIDE_TOL`]).
    fn inside(xi: &[f64; D]) -> bool;

    /// Shape functions and spatial gradients at x in the element with these corners, if x lies
    /// in it.
    fn shape_at(corners: &[[f64; D]], x: &[f64; D]) -> Option<Shape<D>>;

    /// The physical position of a rule point in the element with these corners.
    fn position(q: &QuadraturePoint, corners: &[[f64; D]]) -> [f64; D];

    /// Area (2D) or volume (3D) of the element with these corners.
    fn measure(corners: &[[f64; D]]) -> f64;

    /// S_ab = ∫_e (N_a − N̄_a)(N_b − N̄_b) dV with N̄_a = ∫_e N_a dV / V_e: the projection matrix
    /// of the PPP stabilisation (see [`crate::formulation::mixed`]).
    fn centred_mass(corners: &[[f64; D]]) -> [[f64; MAX_NODES]; MAX_NODES];
}

/// Area of a polygon given counter-clockwise (shoelace formula).
pub fn polygon_area(p: &[[f64; 2]]) -> f64 {
    planar_area(p)
}

/// Area of a planar polygon given as D-vectors (their first two components; shoelace).
pub fn planar_area<const D: usize>(p: &[[f64; D]]) -> f64 {
    let n = p.len();
    (0..n).map(|i| p[i][0] * p[(i + 1) % n][1] - p[(i + 1) % n][0] * p[i][1]).sum::<f64>() * 0.5
}

/// Dispatch on the family of a kind: `with_family!(kind, E => expr)` evaluates `expr` with `E`
/// the [`Simplex`] or [`Cube`] type.
#[macro_export]
macro_rules! with_family {
    ($kind:expr, $e:ident => $body:expr) => {
        match $kind.family() {
            $crate::grid::element::Family::Simplex => {
                type $e = $crate::grid::element::Simplex;
                $body
            }
            $crate::grid::element::Family::Cube => {
                type $e = $crate::grid::element::Cube;
                $body
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Partition of unity and linear completeness: Σ N_a = 1, Σ N_a x_a = x, Σ x_a ⊗ ∇N_a = I.
    pub(super) fn check_linear_completeness<const D: usize>(s: &Shape<D>, nn: usize, x: [f64; D], nodes: &[[f64; D]]) {
        let sum: f64 = s.n[..nn].iter().sum();
        assert!((sum - 1.0).abs() < 1e-14);
        for c in 0..D {
            let xr: f64 = (0..nn).map(|a| s.n[a] * nodes[a][c]).sum();
            assert!((xr - x[c]).abs() < 1e-13);
            for d in 0..D {
                let g: f64 = (0..nn).map(|a| s.grad[a][d] * nodes[a][c]).sum();
                assert!((g - if c == d { 1.0 } else { 0.0 }).abs() < 1e-12);
            }
        }
    }

    fn check_family<const D: usize, E: ReferenceElement<D>>(corners: &[[f64; D]], inside: [f64; D], outside: [f64; D], measure: f64) {
        let s = E::shape_at(corners, &inside).expect("inside");
        check_linear_completeness(&s, E::NODES, inside, corners);
        assert!(E::shape_at(corners, &outside).is_none());
        assert!((E::measure(corners) - measure).abs() < 1e-13 * measure, "{} vs {measure}", E::measure(corners));
        // The projection kills constants (rows sum to zero) and is symmetric positive semidefinite
        // with trace ∫ Σ (N_a − N̄_a)² > 0.
        let s = E::centred_mass(corners);
        let nn = E::NODES;
        for a in 0..nn {
            assert!(s[a][..nn].iter().sum::<f64>().abs() < 1e-14 * measure);
            for b in 0..nn {
                assert!((s[a][b] - s[b][a]).abs() < 1e-15 * measure);
            }
        }
        assert!((0..nn).map(|a| s[a][a]).sum::<f64>() > 0.0);
        // Every point rule places its points inside and integrates the volume exactly.
        for &count in E::KIND.point_counts() {
            let rule = E::KIND.point_rule(count).unwrap();
            assert_eq!(rule.len(), count);
            let v: f64 = rule.iter().map(|q| q.weight * E::measure(corners)).sum();
            assert!((v - measure).abs() < 1e-13 * measure);
            for q in &rule {
                assert!(E::shape_at(corners, &E::position(q, corners)).is_some(), "{count}-point rule point outside");
            }
        }
    }

    #[test]
    fn every_family_reproduces_linear_fields_in_2d_and_3d() {
        let tri = [[0.1, 0.2], [1.3, 0.1], [0.4, 0.9]];
        check_family::<2, Simplex>(&tri, [0.5, 0.4], [2.0, 2.0], polygon_area(&tri));
        let quad = [[0.0, 0.0], [1.2, 0.1], [1.0, 1.1], [-0.1, 0.9]];
        check_family::<2, Cube>(&quad, [0.4, 0.5], [1.3, 0.5], polygon_area(&quad));
        let tet = [[0.1, 0.0, 0.05], [1.2, 0.1, 0.0], [0.2, 1.1, 0.1], [0.0, 0.2, 0.9]];
        // |det [p₁ − p₀, p₂ − p₀, p₃ − p₀]| / 6.
        let vol = crate::math::dim::det(&[[1.1, 0.1, -0.1], [0.1, 1.1, 0.2], [-0.05, 0.05, 0.85]]).abs() / 6.0;
        check_family::<3, Simplex>(&tet, [0.3, 0.3, 0.2], [1.0, 1.0, 1.0], vol);
        // A brick [0, 2] × [0, 1] × [0, 0.5] with its top face sheared by 0.3 in x: volume 1.
        let hex = [
            [0.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [2.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.3, 0.0, 0.5],
            [2.3, 0.0, 0.5],
            [2.3, 1.0, 0.5],
            [0.3, 1.0, 0.5],
        ];
        check_family::<3, Cube>(&hex, [1.0, 0.5, 0.25], [2.5, 0.5, 0.1], 1.0);
    }

    #[test]
    fn shoelace_area() {
        assert!((polygon_area(&[[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]]) - 2.0).abs() < 1e-15);
    }
}
