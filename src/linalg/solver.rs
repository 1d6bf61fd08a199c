//! Linear solvers for the Newton correction K δ = −r, behind one small trait that separates
//! taking a matrix (`factor`: numeric factorisation, or preconditioner set-up) from solving with
//! it (`solve`), so Newton can reuse a factorisation over several iterations.
//!
//! - [`Direct`]: faer's sparse Cholesky (LLᵀ) for symmetric systems, falling back to sparse LU
//!   when the matrix is not positive definite, and LU for unsymmetric ones (non-associative
//!   plasticity, the mixed u-p system). The symbolic analysis is cached per pattern generation and
//!   reused across Newton iterations and across steps while the pattern is unchanged; the numeric
//!   factors and the work space are kept and overwritten. Both factorisations are the
//!   supernodal ones: faer's automatic choice takes its simplicial kernels for the systems of a
//!   step here, which are 3.5× slower for LU (n = 1,953 unknowns of Kratos' wall column at Δt =
//!   2e-3 s, a non-associative Mohr-Coulomb tangent: 15.2 ms against 4.1–5.0 ms) and 1.8× for
//!   LLᵀ (3.0 against 1.6 ms). A solve is followed by iterative refinement when its residual is
//!   not small (the near-incompressible mixed system).
//! - [`Iterative`]: faer's matrix-free conjugate gradient (symmetric) or BiCGSTAB (unsymmetric),
//!   preconditioned by point Jacobi or by the zero-fill incomplete factorisation (faer-precond's
//!   IC(0) for CG, ILU(0) for BiCGSTAB, refactored in place while the pattern stays). At small
//!   Δt the tangent is dominated by the lumped inertia M/(β Δt²) and Jacobi converges in a few
//!   iterations; at large Δt the stiffness couples the nodes and Jacobi needs hundreds.
//! - [`Auto`] (the default): Krylov with Jacobi first, capped; then Krylov with the incomplete
//!   factorisation for the next factorisations; then the direct solver for the next
//!   factorisations. Small steps get the cheap solve, large steps the robust one, without a
//!   setting to tune. Measured on the seed wall column (22,800 points, n ≈ 2,000 unknowns,
//!   Drucker-Prager's unsymmetric tangent; Krylov to 1e-10): Jacobi needs 2.2, 4.9 and 30
//!   BiCGSTAB iterations per solve at Δt = 1e-5, 1e-4 and 1e-3 s, ILU(0) 1, 2 and 5.5; run to
//!   rest with `dt = "auto"` (steps of 0.4–4 ms) the solves took 6.2 s with Jacobi (falling
//!   back to LU: 5.9 s with LU alone) and 3.2 s with ILU(0) (11 iterations per solve).
//!
//! Factorisations run on one thread (`Par::Seq`): the systems of a step are small, and this keeps
//! every result bit-for-bit independent of the thread count.

use super::Pattern;
use faer::Par;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::matrix_free::{IdentityPrecond, InitialGuessStatus};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::cholesky::{CholeskySymbolicParams, LltRef, SymbolicCholesky, SymmetricOrdering, factorize_symbolic_cholesky};
use faer::sparse::linalg::lu::{LuRef, LuSymbolicParams, NumericLu, SymbolicLu, factorize_symbolic_lu};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, MatRef, Side};
use faer_precond::{Ic0, Ilu0, JacobiPrecond, SymbolicIc0, SymbolicIlu0};
use std::sync::Arc;

/// Which solver a case asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LinearSolverKind {
    Direct,
    Iterative,
    Auto,
}

/// A square sparse matrix over a [`Pattern`].
#[derive(Clone, Debug)]
pub struct SystemMatrix<'a> {
    pub pattern: &'a Arc<Pattern>,
    pub values: &'a [f64],
    /// Whether the matrix is known to be symmetric.
    pub symmetric: bool,
}

impl SystemMatrix<'_> {
    fn faer(&self) -> SparseColMatRef<'_, u32, f64> {
        let p = self.pattern;
        let sym = SymbolicSparseColMatRef::new_checked(p.n, p.n, &p.col_ptr, None, &p.row_idx);
        SparseColMatRef::new(sym, self.values)
    }

    /// y = A x.
    pub fn apply(&self, x: &[f64], y: &mut [f64]) {
        y.iter_mut().for_each(|v| *v = 0.0);
        let p = self.pattern;
        for j in 0..p.n {
            for k in p.col_ptr[j] as usize..p.col_ptr[j + 1] as usize {
                y[p.row_idx[k] as usize] += self.values[k] * x[j];
            }
        }
    }

    pub fn diagonal(&self) -> Vec<f64> {
        self.pattern.diag.iter().map(|&k| self.values[k as usize]).collect()
    }
}

/// What a solve did.
#[derive(Clone, Copy, Debug, Default)]
pub struct SolveStats {
    pub method: &'static str,
    /// Krylov iterations, or refinement steps of a direct solve.
    pub iterations: usize,
    /// Whether a symbolic analysis was computed (pattern changed).
    pub analysed: bool,
    /// ‖b − A x‖ / ‖b‖.
    pub relative_residual: f64,
}

#[derive(Debug, thiserror::Error)]
pub enum SolveError {
    #[error("the tangent matrix is singular ({0})")]
    Singular(String),
    #[error("the Krylov solver did not converge in {iterations} iterations (relative residual {residual:.3e})")]
    NoConvergence { iterations: usize, residual: f64 },
    #[error("the linear solve produced non-finite values")]
    NonFinite,
}

pub trait LinearSolver: Send {
    /// Take `a` as the matrix of the following solves. Returns whether a symbolic analysis was
    /// computed (the pattern changed).
    fn factor(&mut self, a: SystemMatrix<'_>) -> Result<bool, SolveError>;
    /// Solve A x = b with the last factored matrix; `a` is that matrix, unchanged since
    /// (the solver keeps no copy of it).
    fn solve(&mut self, a: &SystemMatrix<'_>, b: &[f64], x: &mut [f64]) -> Result<SolveStats, SolveError>;
    fn name(&self) -> &'static str;
    /// What this solver carries from one step to the next that changes its answers, with
    /// `generation` the pattern of the current equation system (a checkpoint keeps it).
    fn state(&self, _generation: u64) -> SolverState {
        SolverState::default()
    }
    /// Take up `state`, with `generation` the pattern that stands for the saved one.
    fn restore(&mut self, _state: SolverState, _generation: u64) {}
}

/// A solver's memory across steps: [`Auto`]'s remaining direct and incomplete factorisations, and whether
/// [`Direct`] found the current pattern's matrix indefinite (it then goes straight to LU).
/// Without it a resumed run could take another path through the same equations and differ in
/// the last bits.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SolverState {
    pub direct_left: u64,
    pub not_positive_definite: bool,
    /// [`Auto`]'s remaining factorisations to start with the incomplete factorisation.
    pub incomplete_left: u64,
}

/// The relative residual ‖b − A x‖/‖b‖ to which Newton's corrections are solved by Krylov
/// iterations (an inexact Newton method's forcing term, held constant). Newton's own residual
/// falls by 1e-1 to 1e-2 per iteration at the large steps of a granular flow, so a correction
/// solved to 1e-6 moves the iterates by far less than their own error; solving to 1e-10 took
/// the seed wall column to rest with 11 ILU(0)-BiCGSTAB iterations per solve instead of 6.4,
/// and the same Newton iterations (1,193 against 1,178).
pub const NEWTON_KRYLOV_TOLERANCE: f64 = 1e-6;

pub fn make_solver(kind: LinearSolverKind, preconditioner: Preconditioner) -> Box<dyn LinearSolver> {
    let tol = NEWTON_KRYLOV_TOLERANCE;
    match kind {
        LinearSolverKind::Direct => Box::new(Direct::default()),
        LinearSolverKind::Iterative => Box::new(Iterative { rel_tol: tol, ..Iterative::with(preconditioner) }),
        LinearSolverKind::Auto => Box::new(Auto::with_tolerance(tol)),
    }
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn relative_residual(a: &SystemMatrix<'_>, b: &[f64], x: &[f64], r: &mut Vec<f64>) -> f64 {
    r.resize(b.len(), 0.0);
    a.apply(x, r);
    r.iter_mut().zip(b).for_each(|(ri, bi)| *ri = bi - *ri);
    norm(r) / norm(b).max(f64::MIN_POSITIVE)
}

/// Sparse direct solver with cached symbolic analyses and reused numeric storage.
#[derive(Default)]
pub struct Direct {
    llt: Option<(u64, SymbolicCholesky<u32>)>,
    lu: Option<(u64, SymbolicLu<u32>)>,
    /// Pattern generation whose matrix was found not positive definite.
    not_spd: Option<u64>,
    /// Which factors hold the last factored matrix.
    factor: Option<Factor>,
    l_values: Vec<f64>,
    lu_values: NumericLu<u32, f64>,
    work: Option<MemBuffer>,
    scratch: Vec<f64>,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Factor {
    Llt,
    Lu,
}

impl Direct {
    /// A work space of at least `req`, kept for the next factorisations and solves.
    fn stack(work: &mut Option<MemBuffer>, req: faer::dyn_stack::StackReq) -> &mut MemStack {
        let fits = work.as_ref().is_some_and(|w| w.len() >= req.unaligned_bytes_required());
        if !fits {
            *work = Some(MemBuffer::new(req));
        }
        MemStack::new(work.as_mut().unwrap())
    }

    fn solve_in_place(&mut self, x: &mut [f64]) {
        let n = x.len();
        let m = MatMut::from_column_major_slice_mut(x, n, 1);
        match self.factor {
            Some(Factor::Llt) => {
                let sym = &self.llt.as_ref().unwrap().1;
                let stack = Self::stack(&mut self.work, sym.solve_in_place_scratch::<f64>(1, Par::Seq));
                LltRef::new(sym, &self.l_values).solve_in_place_with_conj(Conj::No, m, Par::Seq, stack);
            }
            Some(Factor::Lu) => {
                let sym = &self.lu.as_ref().unwrap().1;
                let stack = Self::stack(&mut self.work, sym.solve_in_place_scratch::<f64>(1, Par::Seq));
                // The numeric factors were made from this symbolic structure in `factor`.
                LuRef::new_unchecked(sym, &self.lu_values).solve_in_place_with_conj(Conj::No, m, Par::Seq, stack);
            }
            None => {}
        }
    }
}

impl LinearSolver for Direct {
    fn factor(&mut self, a: SystemMatrix<'_>) -> Result<bool, SolveError> {
        faer::set_global_parallelism(Par::Seq);
        let generation = a.pattern.generation;
        let mat = a.faer();
        let singular = |e: &dyn std::fmt::Debug| SolveError::Singular(format!("{e:?}"));
        let mut analysed = false;
        self.factor = None;
        if a.symmetric && self.not_spd != Some(generation) {
            if self.llt.as_ref().map(|(g, _)| *g) != Some(generation) {
                // Supernodal kernels whatever the size (see the module notes).
                let params =
                    CholeskySymbolicParams { supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL, ..Default::default() };
                let s =
                    factorize_symbolic_cholesky(mat.symbolic(), Side::Lower, SymmetricOrdering::Amd, params).map_err(|e| singular(&e))?;
                self.llt = Some((generation, s));
                analysed = true;
            }
            let sym = &self.llt.as_ref().unwrap().1;
            self.l_values.resize(sym.len_val(), 0.0);
            let stack = Self::stack(&mut self.work, sym.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default()));
            match sym.factorize_numeric_llt(&mut self.l_values, mat, Side::Lower, Default::default(), Par::Seq, stack, Default::default()) {
                Ok(_) => self.factor = Some(Factor::Llt),
                Err(_) => self.not_spd = Some(generation),
            }
        }
        if self.factor.is_none() {
            if self.lu.as_ref().map(|(g, _)| *g) != Some(generation) {
                let params =
                    LuSymbolicParams { supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL, ..Default::default() };
                let s = factorize_symbolic_lu(mat.symbolic(), params).map_err(|e| singular(&e))?;
                self.lu = Some((generation, s));
                analysed = true;
            }
            let sym = &self.lu.as_ref().unwrap().1;
            let stack = Self::stack(&mut self.work, sym.factorize_numeric_lu_scratch::<f64>(Par::Seq, Default::default()));
            sym.factorize_numeric_lu(&mut self.lu_values, mat, Par::Seq, stack, Default::default()).map_err(|e| singular(&e))?;
            self.factor = Some(Factor::Lu);
        }
        Ok(analysed)
    }

    fn solve(&mut self, a: &SystemMatrix<'_>, b: &[f64], x: &mut [f64]) -> Result<SolveStats, SolveError> {
        let method = match self.factor {
            Some(Factor::Llt) => "cholesky",
            Some(Factor::Lu) => "lu",
            None => return Err(SolveError::Singular("no matrix factored".into())),
        };
        x.copy_from_slice(b);
        self.solve_in_place(x);
        let mut scratch = std::mem::take(&mut self.scratch);
        let mut rel = relative_residual(a, b, x, &mut scratch);
        let mut steps = 0;
        // Iterative refinement: a saddle-point LU near the incompressible limit can lose digits.
        while rel > 1e-12 && rel.is_finite() && steps < 3 {
            self.solve_in_place(&mut scratch);
            x.iter_mut().zip(&scratch).for_each(|(xi, di)| *xi += di);
            rel = relative_residual(a, b, x, &mut scratch);
            steps += 1;
        }
        self.scratch = scratch;
        if !x.iter().all(|v| v.is_finite()) {
            return Err(SolveError::NonFinite);
        }
        Ok(SolveStats { method, iterations: steps, analysed: false, relative_residual: rel })
    }

    fn name(&self) -> &'static str {
        "direct"
    }

    fn state(&self, generation: u64) -> SolverState {
        SolverState { not_positive_definite: self.not_spd == Some(generation), ..Default::default() }
    }

    fn restore(&mut self, state: SolverState, generation: u64) {
        self.not_spd = state.not_positive_definite.then_some(generation);
    }
}

/// What preconditions the Krylov solver.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Preconditioner {
    /// Point Jacobi: the diagonal.
    #[default]
    Jacobi,
    /// The zero-fill incomplete factorisation on the matrix's own pattern: IC(0) for a
    /// symmetric matrix (with CG), ILU(0) otherwise (with BiCGSTAB); point Jacobi where it
    /// breaks down (a non-positive or zero pivot).
    Incomplete,
}

/// The preconditioner built for the last factored matrix.
enum Built {
    Jacobi(JacobiPrecond<f64>),
    /// IC(0) of the pattern generation it was analysed for.
    Ic(u64, Ic0<u32, f64>),
    Ilu(u64, Ilu0<u32, f64>),
}

/// Preconditioned Krylov solver (CG or BiCGSTAB).
pub struct Iterative {
    pub rel_tol: f64,
    pub max_iters: usize,
    pub preconditioner: Preconditioner,
    built: Option<Built>,
    /// The incomplete factors of earlier patterns, kept to be refactored in place.
    ic: Option<(u64, Ic0<u32, f64>)>,
    ilu: Option<(u64, Ilu0<u32, f64>)>,
}

impl Default for Iterative {
    fn default() -> Self {
        Self { rel_tol: 1e-10, max_iters: 5000, preconditioner: Preconditioner::Jacobi, built: None, ic: None, ilu: None }
    }
}

impl Iterative {
    pub fn with(preconditioner: Preconditioner) -> Self {
        Self { preconditioner, ..Default::default() }
    }

    /// Put the last matrix's incomplete factors back where the next factorisation finds them.
    fn keep(&mut self) {
        match self.built.take() {
            Some(Built::Ic(g, f)) => self.ic = Some((g, f)),
            Some(Built::Ilu(g, f)) => self.ilu = Some((g, f)),
            other => self.built = other,
        }
    }

    /// IC(0) of a symmetric matrix, refactored in place while the pattern stays.
    fn incomplete_cholesky(&mut self, a: &SystemMatrix<'_>) -> Option<Built> {
        let mat = a.faer();
        let made = || SymbolicIc0::try_new(mat.symbolic()).ok().map(Ic0::new_with_symbolic);
        let factored = |f: &mut Ic0<u32, f64>| f.refactorize(mat).is_ok() && f.l_view().val().iter().all(|v| v.is_finite());
        refactored(&mut self.ic, a.pattern.generation, made, factored).map(|(g, f)| Built::Ic(g, f))
    }

    /// ILU(0), refactored in place while the pattern stays.
    fn incomplete_lu(&mut self, a: &SystemMatrix<'_>) -> Option<Built> {
        let mat = a.faer();
        let made = || SymbolicIlu0::try_new(mat.symbolic()).ok().map(Ilu0::new_with_symbolic);
        let factored = |f: &mut Ilu0<u32, f64>| f.refactorize(mat).is_ok() && f.u_view().val().iter().all(|v| v.is_finite());
        refactored(&mut self.ilu, a.pattern.generation, made, factored).map(|(g, f)| Built::Ilu(g, f))
    }
}

/// The factors kept in `slot` if they are of pattern `generation`, else newly `made`, refactored
/// by `factored`; None (and the factors kept in `slot`) where that broke down.
fn refactored<F>(
    slot: &mut Option<(u64, F)>,
    generation: u64,
    made: impl FnOnce() -> Option<F>,
    factored: impl FnOnce(&mut F) -> bool,
) -> Option<(u64, F)> {
    let mut f = match slot.take() {
        Some((g, f)) if g == generation => f,
        _ => made()?,
    };
    if factored(&mut f) {
        Some((generation, f))
    } else {
        *slot = Some((generation, f));
        None
    }
}

impl LinearSolver for Iterative {
    fn factor(&mut self, a: SystemMatrix<'_>) -> Result<bool, SolveError> {
        self.keep();
        let incomplete = match self.preconditioner {
            Preconditioner::Jacobi => None,
            Preconditioner::Incomplete if a.symmetric => self.incomplete_cholesky(&a),
            Preconditioner::Incomplete => self.incomplete_lu(&a),
        };
        self.built = Some(match incomplete {
            Some(b) => b,
            None => Built::Jacobi(JacobiPrecond::try_from_diagonal(&a.diagonal()).map_err(|e| SolveError::Singular(format!("{e:?}")))?),
        });
        Ok(false)
    }

    fn solve(&mut self, a: &SystemMatrix<'_>, b: &[f64], x: &mut [f64]) -> Result<SolveStats, SolveError> {
        let built = self.built.as_ref().ok_or_else(|| SolveError::Singular("no matrix factored".into()))?;
        let (iterations, method) = match built {
            Built::Jacobi(p) if a.symmetric => (self.krylov(a, p, b, x, true)?, "cg+jacobi"),
            Built::Jacobi(p) => (self.krylov(a, p, b, x, false)?, "bicgstab+jacobi"),
            Built::Ic(_, p) => (self.krylov(a, p, b, x, true)?, "cg+ic0"),
            Built::Ilu(_, p) => (self.krylov(a, p, b, x, false)?, "bicgstab+ilu0"),
        };
        if !x.iter().all(|v| v.is_finite()) {
            return Err(SolveError::NonFinite);
        }
        let mut r = Vec::new();
        let rel = relative_residual(a, b, x, &mut r);
        Ok(SolveStats { method, iterations, analysed: false, relative_residual: rel })
    }

    fn name(&self) -> &'static str {
        "iterative"
    }
}

impl Iterative {
    /// Conjugate gradients (`cg`: `p` symmetric positive definite) or BiCGSTAB (right-
    /// preconditioned by `p`) from zero; the iterations taken.
    fn krylov(
        &self,
        a: &SystemMatrix<'_>,
        p: &impl faer::matrix_free::Precond<f64>,
        b: &[f64],
        x: &mut [f64],
        cg: bool,
    ) -> Result<usize, SolveError> {
        use faer::matrix_free::{bicgstab::*, conjugate_gradient::*};
        let n = b.len();
        // Start from zero. (faer 0.24's CG with `InitialGuessStatus::Zero` leaves its residual
        // uninitialised, so the zero guess is passed as `MaybeNonZero`.)
        x.iter_mut().for_each(|v| *v = 0.0);
        let (guess, tol, max_iters) = (InitialGuessStatus::MaybeNonZero, self.rel_tol, self.max_iters);
        let mat = a.faer();
        let out = MatMut::from_column_major_slice_mut(x, n, 1);
        let rhs = MatRef::from_column_major_slice(b, n, 1);
        let failed = |residual| SolveError::NoConvergence { iterations: max_iters, residual };
        if cg {
            let params = CgParams { initial_guess: guess, abs_tolerance: 0.0, rel_tolerance: tol, max_iters, ..Default::default() };
            let mut buf = MemBuffer::new(conjugate_gradient_scratch(p, mat, 1, Par::Seq));
            return match conjugate_gradient(out, p, mat, rhs, params, |_| {}, Par::Seq, MemStack::new(&mut buf)) {
                Ok(info) => Ok(info.iter_count),
                Err(CgError::NoConvergence { rel_residual, .. }) => Err(failed(rel_residual)),
                Err(e) => Err(SolveError::Singular(format!("{e:?}"))),
            };
        }
        let params = BicgParams { initial_guess: guess, abs_tolerance: 0.0, rel_tolerance: tol, max_iters, ..Default::default() };
        let ident = IdentityPrecond { dim: n };
        let mut buf = MemBuffer::new(bicgstab_scratch(&ident, p, mat, 1, Par::Seq));
        match bicgstab(out, &ident, p, mat, rhs, params, |_| {}, Par::Seq, MemStack::new(&mut buf)) {
            Ok(info) => Ok(info.iter_count),
            Err(BicgError::NoConvergence { rel_residual, .. }) => Err(failed(rel_residual)),
        }
    }
}

/// Krylov with point Jacobi first (at most `jacobi_cap` iterations); where that fails, Krylov
/// with the incomplete factorisation (at most `krylov_cap`), for the next `incomplete_for`
/// factorisations before trying Jacobi again; where that fails too, the direct solver — for the
/// next `direct_for` factorisations before trying Krylov again.
pub struct Auto {
    jacobi: Iterative,
    incomplete: Iterative,
    direct: Direct,
    direct_left: usize,
    /// Factorisations left to start with the incomplete factorisation.
    incomplete_left: usize,
    ready: Ready,
    pub jacobi_cap: usize,
    pub krylov_cap: usize,
    pub incomplete_for: usize,
    pub direct_for: usize,
}

/// Which of [`Auto`]'s solvers holds the factored matrix.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Ready {
    Jacobi,
    Incomplete,
    Direct,
}

impl Default for Auto {
    fn default() -> Self {
        Self {
            jacobi: Iterative { max_iters: 20, ..Iterative::with(Preconditioner::Jacobi) },
            incomplete: Iterative { max_iters: 150, ..Iterative::with(Preconditioner::Incomplete) },
            direct: Direct::default(),
            direct_left: 0,
            incomplete_left: 0,
            ready: Ready::Jacobi,
            jacobi_cap: 20,
            krylov_cap: 150,
            incomplete_for: 25,
            direct_for: 25,
        }
    }
}

impl Auto {
    /// Krylov solves to the relative residual `rel_tol`.
    pub fn with_tolerance(rel_tol: f64) -> Self {
        let mut a = Self::default();
        a.jacobi.rel_tol = rel_tol;
        a.incomplete.rel_tol = rel_tol;
        a
    }

    /// The direct solver for this matrix and the next `direct_for` factorisations.
    fn fall_back(&mut self, a: &SystemMatrix<'_>, b: &[f64], x: &mut [f64], spent: usize) -> Result<SolveStats, SolveError> {
        self.direct.factor(a.clone())?;
        self.ready = Ready::Direct;
        self.direct_left = self.direct_for;
        let mut s = self.direct.solve(a, b, x)?;
        s.iterations += spent;
        Ok(s)
    }
}

impl LinearSolver for Auto {
    fn factor(&mut self, a: SystemMatrix<'_>) -> Result<bool, SolveError> {
        self.jacobi.max_iters = self.jacobi_cap;
        self.incomplete.max_iters = self.krylov_cap;
        if self.direct_left > 0 {
            self.direct_left -= 1;
            self.ready = Ready::Direct;
            return self.direct.factor(a);
        }
        let prepared = if self.incomplete_left > 0 {
            self.incomplete_left -= 1;
            self.ready = Ready::Incomplete;
            self.incomplete.factor(a.clone())
        } else {
            self.ready = Ready::Jacobi;
            self.jacobi.factor(a.clone())
        };
        if prepared.is_err() {
            // No preconditioner (a zero diagonal): the direct solver for this matrix.
            self.ready = Ready::Direct;
            return self.direct.factor(a);
        }
        prepared
    }

    fn solve(&mut self, a: &SystemMatrix<'_>, b: &[f64], x: &mut [f64]) -> Result<SolveStats, SolveError> {
        let mut spent = 0;
        if self.ready == Ready::Jacobi {
            match self.jacobi.solve(a, b, x) {
                Ok(s) => return Ok(s),
                Err(SolveError::NoConvergence { .. }) => {
                    spent = self.jacobi_cap;
                    if self.incomplete.factor(a.clone()).is_err() {
                        return self.fall_back(a, b, x, spent);
                    }
                    self.ready = Ready::Incomplete;
                    self.incomplete_left = self.incomplete_for;
                }
                Err(SolveError::Singular(_)) => return self.fall_back(a, b, x, 0),
                Err(e) => return Err(e),
            }
        }
        if self.ready == Ready::Incomplete {
            return match self.incomplete.solve(a, b, x) {
                Ok(mut s) => {
                    s.iterations += spent;
                    Ok(s)
                }
                Err(SolveError::NoConvergence { .. }) | Err(SolveError::Singular(_)) => self.fall_back(a, b, x, spent + self.krylov_cap),
                Err(e) => Err(e),
            };
        }
        self.direct.solve(a, b, x)
    }

    fn name(&self) -> &'static str {
        "auto"
    }

    fn state(&self, generation: u64) -> SolverState {
        SolverState { direct_left: self.direct_left as u64, incomplete_left: self.incomplete_left as u64, ..self.direct.state(generation) }
    }

    fn restore(&mut self, state: SolverState, generation: u64) {
        self.direct_left = state.direct_left as usize;
        self.incomplete_left = state.incomplete_left as usize;
        self.direct.restore(state, generation);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::DofMap;

    /// 1D chain of springs plus a diagonal shift, as a 2-dof-per-node pattern.
    fn chain(n_nodes: usize, shift: f64, skew: f64) -> (Pattern, Vec<f64>) {
        let elems: Vec<[u32; 2]> = (0..n_nodes as u32 - 1).map(|i| [i, i + 1]).collect();
        let dofs = DofMap::new(2, &vec![true; n_nodes], &vec![[false; 2]; n_nodes]);
        let (p, s) = Pattern::build(elems.iter().map(|e| &e[..]), 2, &dofs);
        let mut v = vec![0.0; p.nnz()];
        for e in 0..elems.len() {
            for a in 0..4 {
                for b in 0..4 {
                    let k = s.position(&p, e, a, b).unwrap();
                    let same = (a % 2) == (b % 2);
                    let sign = if (a / 2) == (b / 2) { 1.0 } else { -1.0 };
                    if same {
                        v[k] += sign + if a < b { skew } else { 0.0 };
                    }
                }
            }
        }
        for &d in &p.diag {
            v[d as usize] += shift;
        }
        (p, v)
    }

    fn check(solver: &mut dyn LinearSolver, symmetric: bool, skew: f64) {
        let (p, v) = chain(40, 0.1, skew);
        let p = Arc::new(p);
        let a = SystemMatrix { pattern: &p, values: &v, symmetric };
        let x_true: Vec<f64> = (0..p.n).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut b = vec![0.0; p.n];
        a.apply(&x_true, &mut b);
        let mut x = vec![0.0; p.n];
        solver.factor(a.clone()).unwrap();
        let stats = solver.solve(&a, &b, &mut x).unwrap();
        let err = x.iter().zip(&x_true).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(err < 1e-8, "{}: error {err}", stats.method);
    }

    #[test]
    fn direct_and_iterative_solve_symmetric_and_unsymmetric_systems() {
        check(&mut Direct::default(), true, 0.0);
        check(&mut Direct::default(), false, 0.05);
        check(&mut Iterative::default(), true, 0.0);
        check(&mut Iterative::default(), false, 0.05);
        check(&mut Auto::default(), true, 0.0);
        check(&mut Auto::default(), false, 0.05);
        check(&mut Iterative::with(Preconditioner::Incomplete), true, 0.0);
        check(&mut Iterative::with(Preconditioner::Incomplete), false, 0.05);
        // A Krylov cap too small for the system: Auto must fall back to the direct solver.
        let mut auto = Auto { jacobi_cap: 2, krylov_cap: 2, ..Default::default() };
        check(&mut auto, true, 0.0);
    }

    #[test]
    fn auto_turns_to_the_incomplete_factorisation_where_jacobi_is_slow_and_tries_jacobi_again_later() {
        // A weakly shifted chain (a large step's stiffness, little inertia): Jacobi needs far more
        // than 20 iterations; the incomplete factorisation of a chain is its exact LU (no fill).
        let (p, v) = chain(200, 1e-3, 0.0);
        let p = Arc::new(p);
        let a = SystemMatrix { pattern: &p, values: &v, symmetric: true };
        let b: Vec<f64> = (0..p.n).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut x = vec![0.0; p.n];
        let mut auto = Auto::with_tolerance(1e-10);
        auto.factor(a.clone()).unwrap();
        let s = auto.solve(&a, &b, &mut x).unwrap();
        assert_eq!(s.method, "cg+ic0");
        assert!(s.relative_residual < 1e-10, "{s:?}");
        // The next `incomplete_for` factorisations start with it, then Jacobi is tried again:
        // a strongly shifted chain (small Δt: the inertia dominates) is then Jacobi's again.
        let (q, w) = chain(200, 10.0, 0.0);
        let q = Arc::new(q);
        let c = SystemMatrix { pattern: &q, values: &w, symmetric: true };
        for k in 0..auto.incomplete_for {
            assert_eq!(auto.state(p.generation).incomplete_left as usize, auto.incomplete_for - k);
            auto.factor(c.clone()).unwrap();
            assert_eq!(auto.solve(&c, &b, &mut x).unwrap().method, "cg+ic0");
        }
        auto.factor(c.clone()).unwrap();
        assert_eq!(auto.solve(&c, &b, &mut x).unwrap().method, "cg+jacobi");
    }

    #[test]
    fn an_incomplete_factorisation_that_breaks_down_leaves_point_jacobi() {
        // IC(0) of an indefinite matrix meets a negative pivot: the solver keeps Jacobi (and CG
        // then fails to converge, which Auto answers with the direct solver).
        let (p, mut v) = chain(10, 0.1, 0.0);
        v[p.diag[3] as usize] = -5.0;
        let p = Arc::new(p);
        let a = SystemMatrix { pattern: &p, values: &v, symmetric: true };
        let b: Vec<f64> = (0..p.n).map(|i| i as f64).collect();
        let mut x = vec![0.0; p.n];
        let mut it = Iterative { max_iters: 3, ..Iterative::with(Preconditioner::Incomplete) };
        it.factor(a.clone()).unwrap();
        match it.solve(&a, &b, &mut x) {
            Ok(s) => assert_eq!(s.method, "cg+jacobi"),
            Err(e) => assert!(matches!(e, SolveError::NoConvergence { .. } | SolveError::Singular(_)), "{e}"),
        }
        let mut auto = Auto::with_tolerance(1e-10);
        auto.factor(a.clone()).unwrap();
        let s = auto.solve(&a, &b, &mut x).unwrap();
        assert!(s.relative_residual < 1e-10, "{s:?}");
    }

    #[test]
    fn indefinite_symmetric_falls_back_to_lu() {
        let (p, mut v) = chain(10, 0.1, 0.0);
        v[p.diag[3] as usize] = -5.0;
        let p = Arc::new(p);
        let a = SystemMatrix { pattern: &p, values: &v, symmetric: true };
        let b: Vec<f64> = (0..p.n).map(|i| i as f64).collect();
        let mut x = vec![0.0; p.n];
        let mut d = Direct::default();
        d.factor(a.clone()).unwrap();
        let st = d.solve(&a, &b, &mut x).unwrap();
        assert_eq!(st.method, "lu");
        assert!(st.relative_residual < 1e-12);
    }
}
