//! Linear element shape functions: the 3-node triangle (T3) and the 4-node quadrilateral (Q4).
//!
//! T3: N_a are the barycentric coordinates. With the Jacobian J = [x₁−x₀, x₂−x₀] (columns),
//! (λ₁, λ₂) = J⁻¹ (x − x₀), λ₀ = 1 − λ₁ − λ₂, and ∇λ₁, ∇λ₂ are the rows of J⁻¹; the gradients
//! are constant over the element.
//!
//! Q4: N_a = ¼ (1 + ξ_a ξ)(1 + η_a η) on the reference square [−1, 1]², nodes counter-clockwise
//! from (−1, −1). The natural coordinates of a point are found by Newton on x(ξ) = x (exact after
//! one iteration for parallelograms), and ∇N = J⁻ᵀ ∇_ξ N.

/// The element families of the background mesh.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ElementKind {
    Tri3,
    Quad4,
}

/// Largest number of nodes per element.
pub const MAX_NODES: usize = 4;

impl ElementKind {
    pub const fn nodes(self) -> usize {
        match self {
            ElementKind::Tri3 => 3,
            ElementKind::Quad4 => 4,
        }
    }

    /// VTK cell type id.
    pub const fn vtk_type(self) -> u8 {
        match self {
            ElementKind::Tri3 => 5,
            ElementKind::Quad4 => 9,
        }
    }
}

/// Shape functions and their spatial gradients at a point of an element.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Shape {
    pub n: [f64; MAX_NODES],
    pub grad: [[f64; 2]; MAX_NODES],
}

/// Tolerance on natural coordinates for "inside" tests (points on edges belong to both sides).
pub const INSIDE_TOL: f64 = 1e-10;

/// Precomputed geometry of a T3: origin and inverse Jacobian (row-major).
#[derive(Clone, Copy, Debug)]
pub struct TriGeometry {
    pub origin: [f64; 2],
    pub inv: [[f64; 2]; 2],
}

impl TriGeometry {
    pub fn new(p: [[f64; 2]; 3]) -> Self {
        let j = [[p[1][0] - p[0][0], p[2][0] - p[0][0]], [p[1][1] - p[0][1], p[2][1] - p[0][1]]];
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        let inv = [[j[1][1] / det, -j[0][1] / det], [-j[1][0] / det, j[0][0] / det]];
        Self { origin: p[0], inv }
    }

    /// Barycentric coordinates (λ₀, λ₁, λ₂).
    #[inline]
    pub fn barycentric(&self, x: [f64; 2]) -> [f64; 3] {
        let d = [x[0] - self.origin[0], x[1] - self.origin[1]];
        let l1 = self.inv[0][0] * d[0] + self.inv[0][1] * d[1];
        let l2 = self.inv[1][0] * d[0] + self.inv[1][1] * d[1];
        [1.0 - l1 - l2, l1, l2]
    }

    #[inline]
    pub fn shape(&self, x: [f64; 2]) -> Shape {
        let l = self.barycentric(x);
        let g1 = self.inv[0];
        let g2 = self.inv[1];
        Shape { n: [l[0], l[1], l[2], 0.0], grad: [[-g1[0] - g2[0], -g1[1] - g2[1]], g1, g2, [0.0, 0.0]] }
    }

    #[inline]
    pub fn contains(&self, x: [f64; 2]) -> bool {
        self.barycentric(x).iter().all(|&l| l >= -INSIDE_TOL)
    }
}

const QUAD_XI: [[f64; 2]; 4] = [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]];

/// Q4 shape functions and their derivatives with respect to (ξ, η).
#[inline]
pub fn quad_reference(xi: [f64; 2]) -> ([f64; 4], [[f64; 2]; 4]) {
    let mut n = [0.0; 4];
    let mut d = [[0.0; 2]; 4];
    for a in 0..4 {
        let (xa, ya) = (QUAD_XI[a][0], QUAD_XI[a][1]);
        n[a] = 0.25 * (1.0 + xa * xi[0]) * (1.0 + ya * xi[1]);
        d[a] = [0.25 * xa * (1.0 + ya * xi[1]), 0.25 * ya * (1.0 + xa * xi[0])];
    }
    (n, d)
}

/// Jacobian ∂x/∂ξ of a Q4 at ξ (row-major, rows x and y).
#[inline]
fn quad_jacobian(p: &[[f64; 2]; 4], d: &[[f64; 2]; 4]) -> [[f64; 2]; 2] {
    let mut j = [[0.0; 2]; 2];
    for a in 0..4 {
        for r in 0..2 {
            for c in 0..2 {
                j[r][c] += p[a][r] * d[a][c];
            }
        }
    }
    j
}

/// Natural coordinates of x in a Q4 by Newton iteration (None if it does not converge).
pub fn quad_natural(p: &[[f64; 2]; 4], x: [f64; 2]) -> Option<[f64; 2]> {
    let mut xi = [0.0, 0.0];
    for _ in 0..20 {
        let (n, d) = quad_reference(xi);
        let mut r = [-x[0], -x[1]];
        for a in 0..4 {
            r[0] += n[a] * p[a][0];
            r[1] += n[a] * p[a][1];
        }
        let j = quad_jacobian(p, &d);
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        let dxi = [(j[1][1] * r[0] - j[0][1] * r[1]) / det, (-j[1][0] * r[0] + j[0][0] * r[1]) / det];
        xi[0] -= dxi[0];
        xi[1] -= dxi[1];
        // Natural coordinates are O(1): 1e-12 is round-off for any element size.
        if dxi[0].abs() + dxi[1].abs() < 1e-12 {
            return Some(xi);
        }
    }
    None
}

/// Q4 shape functions and spatial gradients at natural coordinates ξ.
pub fn quad_shape(p: &[[f64; 2]; 4], xi: [f64; 2]) -> Shape {
    let (n, d) = quad_reference(xi);
    let j = quad_jacobian(p, &d);
    let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
    // ∇N = J⁻ᵀ ∇_ξ N
    let inv = [[j[1][1] / det, -j[0][1] / det], [-j[1][0] / det, j[0][0] / det]];
    let mut grad = [[0.0; 2]; 4];
    for a in 0..4 {
        grad[a] = [inv[0][0] * d[a][0] + inv[1][0] * d[a][1], inv[0][1] * d[a][0] + inv[1][1] * d[a][1]];
    }
    Shape { n, grad }
}

/// Whether natural coordinates lie in the reference square (with tolerance).
#[inline]
pub fn quad_inside(xi: [f64; 2]) -> bool {
    xi[0].abs() <= 1.0 + INSIDE_TOL && xi[1].abs() <= 1.0 + INSIDE_TOL
}

/// Area of a polygon given counter-clockwise (shoelace formula).
pub fn polygon_area(p: &[[f64; 2]]) -> f64 {
    let n = p.len();
    (0..n).map(|i| p[i][0] * p[(i + 1) % n][1] - p[(i + 1) % n][0] * p[i][1]).sum::<f64>() * 0.5
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_partition_of_unity(s: &Shape, nn: usize, x: [f64; 2], nodes: &[[f64; 2]]) {
        let sum: f64 = s.n[..nn].iter().sum();
        assert!((sum - 1.0).abs() < 1e-14);
        // Linear completeness: Σ N_a x_a = x and Σ ∇N_a ⊗ x_a = I.
        for c in 0..2 {
            let xr: f64 = (0..nn).map(|a| s.n[a] * nodes[a][c]).sum();
            assert!((xr - x[c]).abs() < 1e-13);
            for d in 0..2 {
                let g: f64 = (0..nn).map(|a| s.grad[a][d] * nodes[a][c]).sum();
                assert!((g - if c == d { 1.0 } else { 0.0 }).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn triangle_reproduces_linear_fields() {
        let p = [[0.1, 0.2], [1.3, 0.1], [0.4, 0.9]];
        let g = TriGeometry::new(p);
        let x = [0.5, 0.4];
        assert!(g.contains(x));
        check_partition_of_unity(&g.shape(x), 3, x, &p);
        assert!(!g.contains([2.0, 2.0]));
    }

    #[test]
    fn quad_reproduces_linear_fields() {
        let p = [[0.0, 0.0], [1.2, 0.1], [1.0, 1.1], [-0.1, 0.9]];
        let x = [0.4, 0.5];
        let xi = quad_natural(&p, x).unwrap();
        assert!(quad_inside(xi));
        check_partition_of_unity(&quad_shape(&p, xi), 4, x, &p);
    }

    #[test]
    fn shoelace_area() {
        assert!((polygon_area(&[[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]]) - 2.0).abs() < 1e-15);
    }
}
