//! Residual and tangent contributions of one material point, per formulation.
//!
//! Updated Lagrangian on a reset grid (theory.md §1): within a step the grid nodes move with the
//! unknown increments Δu from the configuration at t_n. At a point with shape functions N_a and
//! reference-grid gradients ∇_X N_a,
//!
//! ```text
//!   f = I + Σ_a Δu_a ⊗ ∇_X N_a          incremental deformation gradient, F_{n+1} = f F_n
//!   ∇_x N_a = f⁻ᵀ ∇_X N_a              gradients in the current configuration
//!   bᵉ_tr = f bᵉ_n fᵀ                   elastic trial state handed to the law
//! ```
//!
//! The internal force of seed eq. 5 is integrated with the points as quadrature points. Written
//! with the Kirchhoff stress τ = J σ over the reference volume V₀ (∫ σ:∇w dv = ∫ τ:∇_x w dV₀):
//!
//! ```text
//!   r_a,i = Σ_p V₀ τ_ij (∇_x N_a)_j
//! ```
//!
//! Its linearisation, with the law's tangent A_ijkl = ∂τ_ij/∂l_kl (l = ∇_x δu: the *total*
//! derivative of τ along (I + ε l) F, see [`crate::tensor`]) and the change of the spatial
//! gradients, δ(∇_x N_a)_j = −(∇_x N_a)_m l_mj, is
//!
//! ```text
//!   K_ab,ik = Σ_p V₀ [ A_ijkl (∇_x N_a)_j (∇_x N_b)_l  −  (τ ∇_x N_b)_i (∇_x N_a)_k ]
//! ```
//!
//! For a hyperelastic law A l = c : sym l + l τ + τ lᵀ (c: the spatial elasticity tensor of the
//! Lie derivative of τ); the τ lᵀ part cancels the second term and l τ gives the classical
//! geometric stiffness δ_ik ∇N_a·τ·∇N_b, so this is the usual material + geometric tangent.
//! Both are tested against finite differences of the assembled residual. The inertia
//! terms are added per node by [`crate::step::time_scheme`].

pub mod irreducible;
pub mod mixed;

use crate::grid::{MAX_NODES, Shape};
use crate::material::{History, Response};
use crate::tensor::{Mat3, plane};

/// Largest element-local system: 4 nodes × (2 displacements + 1 pressure).
pub const MAX_LOCAL: usize = MAX_NODES * 3;

/// Element-local residual and tangent, row-major `k[a * ndof + b]`, written in place into the
/// assembly buffers (`k` is empty when only the residual is assembled).
pub struct Local<'a> {
    pub ndof: usize,
    pub r: &'a mut [f64],
    pub k: &'a mut [f64],
}

/// What a point contributes from: its shape functions, the nodal unknowns of its element, its
/// history and volume, and its law.
pub struct PointInput<'a> {
    pub nn: usize,
    pub shape: &'a Shape,
    /// Δu of the element's nodes.
    pub du: &'a [[f64; 2]; MAX_NODES],
    /// Nodal Kirchhoff pressure π of the element's nodes (mixed formulation).
    pub pi: &'a [f64; MAX_NODES],
    pub history: &'a History,
    pub volume0: f64,
    pub law: &'a crate::material::Law,
}

/// The trial state of a point at the current iterate, committed after convergence (the history
/// is then formed by the law from f, bᵉ_n and the response, see [`crate::material::Response`]).
#[derive(Clone, Copy, Debug)]
pub struct TrialPoint {
    /// Incremental deformation gradient f.
    pub f_inc: Mat3,
    /// The stress update's response (Kirchhoff stress, π_law, Δγ, regime).
    pub response: Response,
    /// Kirchhoff mean stress carried by the point (π_h in the mixed formulation, π_law otherwise).
    pub mean: f64,
}

impl Default for TrialPoint {
    fn default() -> Self {
        let response = Response { tau: Mat3::zeros(), pi_law: 0.0, dgamma: 0.0, regime: crate::material::Regime::Elastic };
        Self { f_inc: Mat3::identity(), response, mean: 0.0 }
    }
}

/// A point whose incremental deformation gradient is not invertible (det f ≤ 0): the element
/// has inverted, the step must be cut.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inverted {
    pub det: f64,
}

/// Incremental kinematics at a point.
pub struct Kinematics {
    pub f: Mat3,
    /// ∇_x N_a.
    pub grad: [[f64; 2]; MAX_NODES],
}

#[inline]
pub fn kinematics(p: &PointInput<'_>) -> Result<Kinematics, Inverted> {
    let mut h = [[0.0; 2]; 2];
    for a in 0..p.nn {
        for i in 0..2 {
            for j in 0..2 {
                h[i][j] += p.du[a][i] * p.shape.grad[a][j];
            }
        }
    }
    let f2 = [[1.0 + h[0][0], h[0][1]], [h[1][0], 1.0 + h[1][1]]];
    let det = f2[0][0] * f2[1][1] - f2[0][1] * f2[1][0];
    if !(det > 0.0) {
        return Err(Inverted { det });
    }
    let inv = [[f2[1][1] / det, -f2[0][1] / det], [-f2[1][0] / det, f2[0][0] / det]];
    let mut grad = [[0.0; 2]; MAX_NODES];
    for a in 0..p.nn {
        let g = p.shape.grad[a];
        // (f⁻ᵀ g)_j = Σ_m inv[m][j] g_m
        grad[a] = [inv[0][0] * g[0] + inv[1][0] * g[1], inv[0][1] * g[0] + inv[1][1] * g[1]];
    }
    Ok(Kinematics { f: plane(f2), grad })
}

/// Add the displacement-displacement block of one point into `local` (node stride `ndn`).
#[inline]
pub fn add_displacement_block(
    local: &mut Local<'_>,
    ndn: usize,
    nn: usize,
    v0: f64,
    kin: &Kinematics,
    tau: &Mat3,
    dtau: &crate::tensor::Tangent,
) {
    let nd = local.ndof;
    // w[a][k][l] = A_·jkl g_a,j (in-plane 2-vector over i)
    let mut w = [[[[0.0; 2]; 2]; 2]; MAX_NODES];
    for a in 0..nn {
        let g = kin.grad[a];
        for k in 0..2 {
            for l in 0..2 {
                let d = &dtau.d[k][l];
                w[a][k][l] = [d[(0, 0)] * g[0] + d[(0, 1)] * g[1], d[(1, 0)] * g[0] + d[(1, 1)] * g[1]];
            }
        }
    }
    for b in 0..nn {
        let gb = kin.grad[b];
        // τ ∇_x N_b (in-plane)
        let tg = [tau[(0, 0)] * gb[0] + tau[(0, 1)] * gb[1], tau[(1, 0)] * gb[0] + tau[(1, 1)] * gb[1]];
        for a in 0..nn {
            let ga = kin.grad[a];
            for i in 0..2 {
                let row = (a * ndn + i) * nd + b * ndn;
                for k in 0..2 {
                    let mat = w[a][k][0][i] * gb[0] + w[a][k][1][i] * gb[1];
                    local.k[row + k] += v0 * (mat - tg[i] * ga[k]);
                }
            }
        }
    }
}

/// Add the internal force of one point.
#[inline]
pub fn add_internal_force(local: &mut Local<'_>, ndn: usize, nn: usize, v0: f64, kin: &Kinematics, tau: &Mat3) {
    for a in 0..nn {
        let g = kin.grad[a];
        local.r[a * ndn] += v0 * (tau[(0, 0)] * g[0] + tau[(0, 1)] * g[1]);
        local.r[a * ndn + 1] += v0 * (tau[(1, 0)] * g[0] + tau[(1, 1)] * g[1]);
    }
}
