//! Parameters of the implicit step, with the defaults a case file gets when it is silent.

use crate::linalg::{LinearSolverKind, Preconditioner};

/// The two formulations of the seed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Formulation {
    /// Displacement only (seed eq. 5).
    Irreducible,
    /// Displacement and pressure with PPP stabilisation (seed eq. 7-9).
    Mixed,
}

/// Time integration on the nodes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TimeScheme {
    /// Newmark trapezoidal rule, β = 1/4, γ = 1/2: second order, no numerical damping.
    Newmark,
    /// Bossak-Newmark with α_m ≤ 0: β = (1 − α_m)²/4, γ = 1/2 − α_m; damps high frequencies.
    Bossak { alpha_m: f64 },
    /// No inertia: each step solves static equilibrium (velocities and accelerations are zero).
    QuasiStatic,
}

/// Where the PPP stabilisation of the mixed formulation is integrated (see
/// [`crate::formulation::mixed`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PppIntegration {
    /// Over each element's area (default; a GIMP support's over its dual cell).
    Element,
    /// With the element's material points as quadrature points.
    Points,
}

/// How velocities pass between points and grid (see [`super::transfer`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Transfer {
    /// The incremental update v_p += Δt ((1 − γ) a_p + γ Σ N a_I), optionally blended with a
    /// share of the grid velocity (`pic_fraction`).
    #[default]
    Flip,
    /// The affine transfer: the grid's velocity and acceleration with their gradients.
    Apic,
}

/// What the FLIP update does with the momentum a Dirichlet condition takes from the grid (see
/// [`super::g2p`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WallMomentum {
    /// The points keep it: their update sees the fixed components' accelerations (zero) only,
    /// as the seed's (Kratos') incremental update does.
    #[default]
    Kept,
    /// The points lose it: their update includes the jump from the projected velocity of each
    /// fixed component to the prescribed one.
    Removed,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepSettings {
    pub formulation: Formulation,
    pub scheme: TimeScheme,
    /// Newton iterations before a step is declared failed.
    pub max_iterations: usize,
    /// Relative tolerance on the residual norm (relative to the step's force scale).
    pub rel_tol: f64,
    /// Absolute tolerance on the residual norm (N/m).
    pub abs_tol: f64,
    /// PPP stabilisation factor: α = stabilization / G.
    pub stabilization: f64,
    pub ppp: PppIntegration,
    pub linear_solver: LinearSolverKind,
    /// What preconditions the Krylov solves (iterative and auto solvers).
    pub preconditioner: Preconditioner,
    /// Reuse the factored tangent while Newton converges fast (see [`super::newton`]).
    pub reuse_tangent: bool,
    pub transfer: Transfer,
    /// Share λ of the grid (PIC) velocity in the point velocity update, v = (1 − λ) v_FLIP + λ v_PIC
    /// (see [`super::g2p`]); 0 is the incremental update of docs/theory.md §1.5.
    pub pic_fraction: f64,
    /// The FLIP update at the nodes a Dirichlet condition holds.
    pub wall_momentum: WallMomentum,
    /// Commit each step with the points' volume ratio J relaxed towards its projection onto the
    /// grid (see [`super::volume_smoothing`]).
    pub volume_smoothing: bool,
    /// Ghost penalty factor γ on the boundary layer's faces (GIMP: rows; 0: none; see
    /// [`super::ghost`]).
    pub ghost_penalty: f64,
    /// Shear stiffness η (share of G) at the apex points while Newton's active set changes (see
    /// [`super::newton`]; 0: the consistent tangent throughout).
    pub apex_stiffness: f64,
    /// Print every Newton iteration.
    pub verbose: bool,
}

impl Default for StepSettings {
    fn default() -> Self {
        Self {
            formulation: Formulation::Irreducible,
            scheme: TimeScheme::Newmark,
            max_iterations: 20,
            rel_tol: 1e-6,
            abs_tol: 1e-9,
            stabilization: 1.0,
            ppp: PppIntegration::Element,
            linear_solver: LinearSolverKind::Auto,
            preconditioner: Preconditioner::Jacobi,
            reuse_tangent: true,
            transfer: Transfer::Flip,
            pic_fraction: 0.0,
            wall_momentum: WallMomentum::Kept,
            volume_smoothing: false,
            ghost_penalty: 0.0,
            apex_stiffness: 0.0,
            verbose: false,
        }
    }
}
