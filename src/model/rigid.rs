//! Rigid bodies with prescribed motion, acting on the material through the grid.
//!
//! A rigid body is an axis-aligned box moving at a constant velocity V: at time t it occupies
//! [min + V t, max + V t]. At every step the grid nodes inside it or within half a cell of it
//! (at the start of the step) follow it — so its faces act on the nearest node planes, within
//! half a cell of where they are, as they move through the grid (a footing's base that only
//! acted on the nodes inside it would lose its grip on the soil as the base moved towards the
//! next plane down, and the load would drop). They follow it: their increment is prescribed,
//! Δu_I = V Δt, their velocity is V and their acceleration 0 — in every component (`stick`:
//! a rough body, the material it touches moves with it) or only along one axis (`slip`: a
//! smooth body, the material slides along it freely). A prescribed node counts for the body
//! even where a grid side also constrains it.
//!
//! The body's load is the force the material exerts on it, the reaction of the prescribed
//! components at the converged step,
//!
//! ```text
//!   F_body = − Σ_{I ∈ body} [f_int,I − f_ext,I + M_I ((1 − α_m) a_I,n+1 + α_m a_I,n)]
//! ```
//!
//! (inertia vanishes: a node moving with the body does not accelerate). This is the force a
//! load cell on the footing or gate would measure (per metre of thickness in plane strain).

/// A moving box whose nodes follow it.
#[derive(Clone, Debug, PartialEq)]
pub struct RigidBody<const D: usize> {
    pub name: String,
    /// Corners at t = 0 (m).
    pub min: [f64; D],
    pub max: [f64; D],
    /// Velocity (m/s).
    pub velocity: [f64; D],
    /// Components of its nodes' motion that follow it: all (stick) or one axis (slip).
    pub follows: [bool; D],
}

impl<const D: usize> RigidBody<D> {
    /// Displacement at time t.
    pub fn displacement(&self, t: f64) -> [f64; D] {
        std::array::from_fn(|k| self.velocity[k] * t)
    }

    /// Whether x lies in the body at time t, its faces moved out by `tol`.
    pub fn covers(&self, x: &[f64; D], t: f64, tol: f64) -> bool {
        (0..D).all(|k| {
            let s = self.velocity[k] * t;
            x[k] >= self.min[k] + s - tol && x[k] <= self.max[k] + s + tol
        })
    }
}

/// The Dirichlet conditions of one step: which components are prescribed, at which velocity,
/// and which rigid body (if any) prescribes each node.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Constraints<const D: usize> {
    pub fixed: Vec<[bool; D]>,
    /// Prescribed velocity of the fixed components (0 on the grid's sides).
    pub velocity: Vec<[f64; D]>,
    /// Index of the rigid body that prescribes each node, or [`crate::linalg::NONE`].
    pub body: Vec<u32>,
}
