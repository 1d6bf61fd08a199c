//! Sparse linear algebra: degrees of freedom, sparsity pattern, linear solvers.
//!
//! The unknowns live on the *active* nodes of the background mesh (nodes of elements holding
//! material points). Their sparsity pattern changes only when the set of active elements does,
//! so the pattern, the element scatter maps and the symbolic factorisation are kept and reused
//! while it stays the same (within a step always; across steps usually, at small Δt).

pub mod dofs;
pub mod pattern;
pub mod solver;

pub use dofs::DofMap;
pub use pattern::{Pattern, Scatter};
pub use solver::{LinearSolver, LinearSolverKind, Preconditioner, SolveError, SolveStats, SolverState, SystemMatrix, make_solver};

/// Marker for "no degree of freedom" (fixed or inactive).
pub const NONE: u32 = u32::MAX;
