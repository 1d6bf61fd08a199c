//! Hencky elasticity in principal logarithmic strains, and the spectral calculus of isotropic
//! functions of bᵉ that principal-space return mappings need.
//!
//! With bᵉ = Σₐ λₐ nₐ⊗nₐ, the logarithmic elastic strains are εₐ = ½ ln λₐ, θ = Σ εₐ = ln Jᵉ, and
//! the stored energy and Kirchhoff stress are
//!
//! ```text
//!   ψ = ½ K θ² + G Σₐ eₐ²,        eₐ = εₐ − θ/3
//!   τ = Σₐ τₐ nₐ⊗nₐ,               τₐ = K θ + 2 G eₐ      (τₐ = Σ_b Dₐ_b ε_b)
//! ```
//!
//! with the principal elasticity D = K 1⊗1 + 2G (I − ⅓ 1⊗1). The volumetric part is the
//! Neo-Hookean one (π = K ln Jᵉ); the deviatoric part is linear in log strains, which makes the
//! Mohr-Coulomb return of Simo (1992) and de Souza Neto et al. (2008, ch. 8) closed-form.
//!
//! **Tangent of an isotropic function.** Let τ(bᵉ) = Σ τₐ(ε) nₐ⊗nₐ with Cₐ_b = ∂τₐ/∂ε_b (any
//! return mapping in principal space). Along a spatial velocity gradient l, δbᵉ = l bᵉ + bᵉ lᵀ;
//! in the eigenbasis (hats: components on nₐ) the derivative is
//!
//! ```text
//!   δτ̂ₐₐ = Σ_b Cₐ_b δb̂_bb / (2 λ_b)
//!   δτ̂ₐ_b = (τₐ − τ_b) / (λₐ − λ_b) · δb̂ₐ_b          (a ≠ b)
//! ```
//!
//! the second from the rotation of the eigenvectors, δnₐ = Σ_{b≠a} δb̂_bₐ/(λₐ − λ_b) n_b. For
//! (nearly) equal λₐ = λ_b the quotient is replaced by its limit (Cₐₐ − C_bₐ)/(2λₐ).

use crate::math::tensor::{Mat3, ScalarTangent, Tangent, sym};

/// Hencky elastic law (bulk modulus K, shear modulus G, both in Pa).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hencky {
    pub bulk: f64,
    pub shear: f64,
}

/// The spectral decomposition bᵉ = Q diag(λ) Qᵀ with the principal log strains.
#[derive(Clone, Copy, Debug)]
pub struct Spectral {
    pub lambda: [f64; 3],
    /// Eigenvectors as columns.
    pub q: Mat3,
    /// εₐ = ½ ln λₐ.
    pub eps: [f64; 3],
    /// Whether bᵉ has no out-of-plane shear (plane strain): then Q rotates the plane only and
    /// the third eigenvector is e₃.
    plane: bool,
}

impl Spectral {
    pub fn of(b: &Mat3) -> Self {
        let b = sym(b);
        let plane = b[(0, 2)].abs() + b[(1, 2)].abs() == 0.0;
        let (lambda, q) = if plane { plane_eigen(&b) } else { general_eigen(&b) };
        Self { lambda, q, eps: lambda.map(|l| 0.5 * l.ln()), plane }
    }

    /// θ = ln Jᵉ = Σ εₐ.
    pub fn theta(&self) -> f64 {
        self.eps.iter().sum()
    }

    /// Σ vₐ nₐ⊗nₐ.
    pub fn assemble(&self, v: [f64; 3]) -> Mat3 {
        if v[0] == v[1] && v[1] == v[2] {
            return Mat3::identity() * v[0];
        }
        if self.plane {
            // R diag(v₀, v₁) Rᵀ with R the in-plane block of Q, and v₂ on e₃.
            let q = &self.q;
            let (r00, r01, r10, r11) = (q[(0, 0)], q[(0, 1)], q[(1, 0)], q[(1, 1)]);
            let m00 = r00 * v[0] * r00 + r01 * v[1] * r01;
            let m01 = r00 * v[0] * r10 + r01 * v[1] * r11;
            let m11 = r10 * v[0] * r10 + r11 * v[1] * r11;
            return Mat3::new(m00, m01, 0.0, m01, m11, 0.0, 0.0, 0.0, v[2]);
        }
        self.q * Mat3::from_diagonal(&nalgebra::Vector3::from(v)) * self.q.transpose()
    }

    /// δτ of the isotropic function τ = Σ τₐ nₐ⊗nₐ along l = e_k ⊗ e_l (see the module notes),
    /// together with the principal strain increments δεₐ. With L̂ = Qᵀ l Q (L̂ₐ_b = Q_kₐ Q_l_b)
    /// and bᵉ Q = Q Λ, δb̂ = L̂ Λ + Λ L̂ᵀ.
    ///
    /// In plane strain along an in-plane direction (k, l < 2) L̂ has no third row or column:
    /// δε₃ = 0, δτ̂ has the in-plane block and δτ̂₃₃ only, and Q acts as a 2×2 rotation.
    pub fn derivative(&self, tau: &[f64; 3], c: &[[f64; 3]; 3], k: usize, l: usize) -> (Mat3, [f64; 3]) {
        if self.plane && k < 2 && l < 2 {
            return self.plane_derivative(tau, c, k, l);
        }
        let q = &self.q;
        let lh = |a: usize, b: usize| q[(k, a)] * q[(l, b)];
        let db = |a: usize, b: usize| lh(a, b) * self.lambda[b] + self.lambda[a] * lh(b, a);
        let deps: [f64; 3] = std::array::from_fn(|a| db(a, a) / (2.0 * self.lambda[a]));
        let mut dt = Mat3::zeros();
        for a in 0..3 {
            dt[(a, a)] = (0..3).map(|b| c[a][b] * deps[b]).sum();
            for b in a + 1..3 {
                let v = self.rotation_factor(tau, c, a, b) * db(a, b);
                dt[(a, b)] = v;
                dt[(b, a)] = v;
            }
        }
        (q * dt * q.transpose(), deps)
    }

    /// [`Self::derivative`] for a plane state along an in-plane direction.
    fn plane_derivative(&self, tau: &[f64; 3], c: &[[f64; 3]; 3], k: usize, l: usize) -> (Mat3, [f64; 3]) {
        self.plane_direction(self.rotation_factor(tau, c, 0, 1), c, k, l)
    }

    /// The plane derivative along e_k ⊗ e_l with the in-plane rotation factor `rf` given. There
    /// δb̂ₐₐ = 2 λₐ L̂ₐₐ, so δεₐ = L̂ₐₐ = Q_kₐ Q_lₐ exactly.
    #[inline]
    fn plane_direction(&self, rf: f64, c: &[[f64; 3]; 3], k: usize, l: usize) -> (Mat3, [f64; 3]) {
        let q = &self.q;
        let lam = &self.lambda;
        let deps = [q[(k, 0)] * q[(l, 0)], q[(k, 1)] * q[(l, 1)], 0.0];
        let d = |a: usize| c[a][0] * deps[0] + c[a][1] * deps[1];
        let (d00, d11, d22) = (d(0), d(1), d(2));
        let d01 = rf * (q[(k, 0)] * q[(l, 1)] * lam[1] + lam[0] * q[(k, 1)] * q[(l, 0)]);
        // R D Rᵀ with R the in-plane block of Q.
        let (r00, r01, r10, r11) = (q[(0, 0)], q[(0, 1)], q[(1, 0)], q[(1, 1)]);
        let (a00, a01, a10, a11) = (r00 * d00 + r01 * d01, r00 * d01 + r01 * d11, r10 * d00 + r11 * d01, r10 * d01 + r11 * d11);
        let m00 = a00 * r00 + a01 * r01;
        let m01 = a00 * r10 + a01 * r11;
        let m11 = a10 * r10 + a11 * r11;
        (Mat3::new(m00, m01, 0.0, m01, m11, 0.0, 0.0, 0.0, d22), deps)
    }

    /// The whole spatial tangent of τ = Σ τₐ nₐ⊗nₐ over the D directions of the kinematics, and
    /// of a scalar s(ε) with ∂s/∂ε_b = `ds`: [`Self::derivative`] along every e_k ⊗ e_l, with
    /// what the directions share (the rotation factor of a plane state) formed once; written
    /// into `dtau` and `dscalar`.
    pub fn tangent<const D: usize>(
        &self,
        tau: &[f64; 3],
        c: &[[f64; 3]; 3],
        ds: &[f64; 3],
        dtau: &mut Tangent<D>,
        dscalar: &mut ScalarTangent<D>,
    ) {
        let rf = self.plane.then(|| self.rotation_factor(tau, c, 0, 1));
        for k in 0..D {
            for l in 0..D {
                let (dt, deps) = match rf {
                    Some(rf) if k < 2 && l < 2 => self.plane_direction(rf, c, k, l),
                    _ => self.derivative(tau, c, k, l),
                };
                dtau.d[k][l] = dt;
                dscalar.d[k][l] = ds[0] * deps[0] + ds[1] * deps[1] + ds[2] * deps[2];
            }
        }
    }

    /// (τₐ − τ_b)/(λₐ − λ_b), or its limit for equal eigenvalues.
    fn rotation_factor(&self, tau: &[f64; 3], c: &[[f64; 3]; 3], a: usize, b: usize) -> f64 {
        let (la, lb) = (self.lambda[a], self.lambda[b]);
        if (la - lb).abs() <= 1e-9 * la.abs().max(lb.abs()) { (c[a][a] - c[b][a]) / (2.0 * la) } else { (tau[a] - tau[b]) / (la - lb) }
    }
}

/// Eigen-decomposition of a symmetric tensor without out-of-plane shear (plane strain): the
/// in-plane 2×2 block in closed form, the out-of-plane eigenvalue b₃₃.
fn plane_eigen(b: &Mat3) -> ([f64; 3], Mat3) {
    let (a, c, d) = (b[(0, 0)], b[(0, 1)], b[(1, 1)]);
    if c == 0.0 {
        return ([a, d, b[(2, 2)]], Mat3::identity());
    }
    let m = 0.5 * (a + d);
    let r = (0.25 * (a - d) * (a - d) + c * c).sqrt();
    let l1 = m + r;
    // The smaller root from the determinant: no cancellation.
    let l2 = (a * d - c * c) / l1;
    // The eigenvector of l1 from the better-conditioned row, l1 − d = (a − d)/2 + r ≥ r (or
    // l1 − a) formed without cancellation; hypot only where the squares could under- or overflow.
    let (x, y) = if a >= d { (0.5 * (a - d) + r, c) } else { (c, 0.5 * (d - a) + r) };
    let n2 = x * x + y * y;
    let n = if n2 > 1e-300 && n2 < 1e300 { n2.sqrt() } else { x.hypot(y) };
    let (x, y) = (x / n, y / n);
    ([l1, l2, b[(2, 2)]], Mat3::new(x, -y, 0.0, y, x, 0.0, 0.0, 0.0, 1.0))
}

fn general_eigen(b: &Mat3) -> ([f64; 3], Mat3) {
    let e = nalgebra::SymmetricEigen::new(*b);
    ([e.eigenvalues[0], e.eigenvalues[1], e.eigenvalues[2]], e.eigenvectors)
}

impl Hencky {
    pub fn from_youngs(youngs: f64, poisson: f64) -> Self {
        let (bulk, shear) = super::moduli(youngs, poisson);
        Self { bulk, shear }
    }

    /// The principal elasticity D (τ = D ε), or its deviatoric part 2G (I − ⅓ 1⊗1) when the
    /// mean stress is given (mixed formulation).
    pub fn principal_stiffness(&self, deviatoric_only: bool) -> [[f64; 3]; 3] {
        let k = if deviatoric_only { 0.0 } else { self.bulk };
        std::array::from_fn(|a| std::array::from_fn(|b| k + 2.0 * self.shear * (if a == b { 1.0 } else { 0.0 } - 1.0 / 3.0)))
    }

    /// Deviatoric principal stresses sₐ = 2G eₐ at principal log strains ε.
    pub fn deviator(&self, eps: &[f64; 3]) -> [f64; 3] {
        let mean = eps.iter().sum::<f64>() / 3.0;
        eps.map(|e| 2.0 * self.shear * (e - mean))
    }

    /// The elastic left Cauchy-Green tensor whose Kirchhoff stress is τ: εₐ = π/(3K) + sₐ/(2G).
    pub fn left_cauchy_green_for(&self, tau: &Mat3) -> Mat3 {
        let e = nalgebra::SymmetricEigen::new(sym(tau));
        let mean = e.eigenvalues.sum() / 3.0;
        let lambda = e.eigenvalues.map(|t| (2.0 * (mean / (3.0 * self.bulk) + (t - mean) / (2.0 * self.shear))).exp());
        e.eigenvectors * Mat3::from_diagonal(&lambda) * e.eigenvectors.transpose()
    }

    /// The deviatoric stored energy G Σ eₐ² at principal log strains ε.
    pub fn deviatoric_energy(&self, eps: &[f64; 3]) -> f64 {
        let mean = eps.iter().sum::<f64>() / 3.0;
        self.shear * eps.iter().map(|e| (e - mean) * (e - mean)).sum::<f64>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::tensor::{basis, embed, eye, perturb, push};

    fn hencky_tau(h: &Hencky, b: &Mat3) -> Mat3 {
        let s = Spectral::of(b);
        let d = h.principal_stiffness(false);
        s.assemble(std::array::from_fn(|a| (0..3).map(|c| d[a][c] * s.eps[c]).sum()))
    }

    #[test]
    fn spectral_derivative_matches_finite_differences() {
        // The elastic Hencky stress, an isotropic function with C = D, differentiated along all
        // nine directions at a general state and at b = I (all eigenvalues equal: the limit
        // branch); central differences with h = 1e-6 agree to O(h²) ≈ 1e-10 relative.
        let h = Hencky::from_youngs(200e3, 0.29);
        let d = h.principal_stiffness(false);
        // A plane-strain state (no out-of-plane shear) takes the plane branch along in-plane
        // directions.
        let plane = push(&embed(&[[1.02, 0.05, 0.0], [-0.03, 0.97, 0.0], [0.0, 0.0, 1.01]]), &eye());
        let states = [eye(), push(&embed(&[[1.02, 0.05, 0.01], [0.0, 0.97, 0.03], [0.02, 0.0, 1.01]]), &eye()), plane];
        for b in states {
            let s = Spectral::of(&b);
            let tau: [f64; 3] = std::array::from_fn(|a| (0..3).map(|c| d[a][c] * s.eps[c]).sum());
            for k in 0..3 {
                for l in 0..3 {
                    let e = basis(k, l);
                    let fd = (hencky_tau(&h, &perturb(&b, &e, 1e-6)) - hencky_tau(&h, &perturb(&b, &e, -1e-6))) / 2e-6;
                    let (an, _) = s.derivative(&tau, &d, k, l);
                    assert!((fd - an).norm() < 1e-6 * h.shear, "({k},{l}): {}", (fd - an).norm());
                }
            }
        }
    }

    #[test]
    fn inverse_round_trip() {
        let h = Hencky::from_youngs(200e3, 0.29);
        let b = push(&embed(&[[1.02, 0.05, 0.01], [0.0, 0.97, 0.03], [0.02, 0.0, 1.01]]), &eye());
        let tau = hencky_tau(&h, &b);
        assert!((h.left_cauchy_green_for(&tau) - b).norm() < 1e-12);
    }
}
