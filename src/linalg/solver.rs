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
//!   preconditioned by point Jacobi. At small Δt the tangent is dominated by the lumped inertia
//!   M/(β Δt²) and converges in a few iterations.
//! - [`Auto`] (the default): Krylov first, with a capped iteration count; if that fails, the
//!   direct solver takes over for the next factorisations. Small steps get the cheap solve,
//!   large steps the robust one, without a setting to tune.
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
use faer_precond::JacobiPrecond;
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

/// A solver's memory across steps: [`Auto`]'s remaining direct factorisations, and whether
/// [`Direct`] found the current pattern's matrix indefinite (it then goes straight to LU).
/// Without it a resumed run could take another path through the same equations and differ in
/// the last bits.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SolverState {
    pub direct_left: u64,
    pub not_positive_definite: bool,
}

pub fn make_solver(kind: LinearSolverKind) -> Box<dyn LinearSolver> {
    match kind {
        LinearSolverKind::Direct => Box::new(Direct::default()),
        LinearSolverKind::Iterative => Box::new(Iterative::default()),
        LinearSolverKind::Auto => Box::new(Auto::default()),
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
        SolverState { direct_left: 0, not_positive_definite: self.not_spd == Some(generation) }
    }

    fn restore(&mut self, state: SolverState, generation: u64) {
        self.not_spd = state.not_positive_definite.then_some(generation);
    }
}

/// Jacobi-preconditioned Krylov solver (CG or BiCGSTAB).
pub struct Iterative {
    pub rel_tol: f64,
    pub max_iters: usize,
    precond: Option<JacobiPrecond<f64>>,
}

impl Default for Iterative {
    fn default() -> Self {
        Self { rel_tol: 1e-10, max_iters: 5000, precond: None }
    }
}

impl LinearSolver for Iterative {
    fn factor(&mut self, a: SystemMatrix<'_>) -> Result<bool, SolveError> {
        self.precond = Some(JacobiPrecond::try_from_diagonal(&a.diagonal()).map_err(|e| SolveError::Singular(format!("{e:?}")))?);
        Ok(false)
    }

    fn solve(&mut self, a: &SystemMatrix<'_>, b: &[f64], x: &mut [f64]) -> Result<SolveStats, SolveError> {
        let precond = self.precond.as_ref().ok_or_else(|| SolveError::Singular("no matrix factored".into()))?;
        let n = b.len();
        let mat = a.faer();
        // Start from zero. (faer 0.24's CG with `InitialGuessStatus::Zero` leaves its residual
        // uninitialised, so the zero guess is passed as `MaybeNonZero`.)
        x.iter_mut().for_each(|v| *v = 0.0);
        let out = MatMut::from_column_major_slice_mut(x, n, 1);
        let rhs = MatRef::from_column_major_slice(b, n, 1);
        let par = Par::Seq;
        let (iterations, method) = if a.symmetric {
            use faer::matrix_free::conjugate_gradient::*;
            let params = CgParams {
                initial_guess: InitialGuessStatus::MaybeNonZero,
                abs_tolerance: 0.0,
                rel_tolerance: self.rel_tol,
                max_iters: self.max_iters,
                ..Default::default()
            };
            let mut buf = MemBuffer::new(conjugate_gradient_scratch(precond, mat, 1, par));
            match conjugate_gradient(out, precond, mat, rhs, params, |_| {}, par, MemStack::new(&mut buf)) {
                Ok(info) => (info.iter_count, "cg+jacobi"),
                Err(CgError::NoConvergence { rel_residual, .. }) => {
                    return Err(SolveError::NoConvergence { iterations: self.max_iters, residual: rel_residual });
                }
                Err(e) => return Err(SolveError::Singular(format!("{e:?}"))),
            }
        } else {
            use faer::matrix_free::bicgstab::*;
            let params = BicgParams {
                initial_guess: InitialGuessStatus::MaybeNonZero,
                abs_tolerance: 0.0,
                rel_tolerance: self.rel_tol,
                max_iters: self.max_iters,
                ..Default::default()
            };
            let ident = IdentityPrecond { dim: n };
            let mut buf = MemBuffer::new(bicgstab_scratch(&ident, precond, mat, 1, par));
            match bicgstab(out, &ident, precond, mat, rhs, params, |_| {}, par, MemStack::new(&mut buf)) {
                Ok(info) => (info.iter_count, "bicgstab+jacobi"),
                Err(BicgError::NoConvergence { rel_residual, .. }) => {
                    return Err(SolveError::NoConvergence { iterations: self.max_iters, residual: rel_residual });
                }
            }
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

/// Krylov first (at most `krylov_cap` iterations), the direct solver when that fails — and then
/// for the next `direct_for` factorisations before trying Krylov again.
pub struct Auto {
    iterative: Iterative,
    direct: Direct,
    direct_left: usize,
    direct_ready: bool,
    pub krylov_cap: usize,
    pub direct_for: usize,
}

impl Default for Auto {
    fn default() -> Self {
        Self {
            iterative: Iterative { max_iters: 150, ..Default::default() },
            direct: Direct::default(),
            direct_left: 0,
            direct_ready: false,
            krylov_cap: 150,
            direct_for: 25,
        }
    }
}

impl LinearSolver for Auto {
    fn factor(&mut self, a: SystemMatrix<'_>) -> Result<bool, SolveError> {
        self.direct_ready = false;
        if self.direct_left > 0 {
            self.direct_left -= 1;
            self.direct_ready = true;
            return self.direct.factor(a);
        }
        self.iterative.max_iters = self.krylov_cap;
        self.iterative.factor(a)
    }

    fn solve(&mut self, a: &SystemMatrix<'_>, b: &[f64], x: &mut [f64]) -> Result<SolveStats, SolveError> {
        if self.direct_ready {
            return self.direct.solve(a, b, x);
        }
        match self.iterative.solve(a, b, x) {
            Ok(s) => Ok(s),
            Err(SolveError::NoConvergence { .. }) | Err(SolveError::Singular(_)) => {
                self.direct.factor(a.clone())?;
                self.direct_ready = true;
                self.direct_left = self.direct_for;
                let mut s = self.direct.solve(a, b, x)?;
                s.iterations += self.krylov_cap;
                Ok(s)
            }
            Err(e) => Err(e),
        }
    }

    fn name(&self) -> &'static str {
        "auto"
    }

    fn state(&self, generation: u64) -> SolverState {
        SolverState { direct_left: self.direct_left as u64, ..self.direct.state(generation) }
    }

    fn restore(&mut self, state: SolverState, generation: u64) {
        self.direct_left = state.direct_left as usize;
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
        // A Krylov cap too small for the system: Auto must fall back to the direct solver.
        let mut auto = Auto { krylov_cap: 2, ..Default::default() };
        check(&mut auto, true, 0.0);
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
