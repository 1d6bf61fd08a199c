//! Adaptive time steps with error control (`solver.dt = "auto"`).
//!
//! **Local error of the time integrator.** Newmark's displacement update with the parameter β
//! differs from the Taylor series of the exact motion by the third-order term
//! (β − ⅙) Δt³ u⃛ (Zienkiewicz & Xie 1991, Int. J. Earthq. Eng. Struct. Dyn. 20). With u⃛ ≈
//! (a_{n+1} − a_n)/Δt the estimate on each node is
//!
//! ```text
//!   e_I = (β − ⅙) Δt² (a_{I,n+1} − a_{I,n})
//! ```
//!
//! — Δt²/12 Δa for the trapezoidal rule, which integrates a constant acceleration exactly. (For
//! Bossak the same form is used with its β; the scheme is second order, so the estimate scales
//! as the error does.) It is evaluated on the material points, where the state lives: e_p with
//! a_{p,n+1} = Σ N_I a_{I,n+1} against the point's a_{p,n} — the change of its acceleration
//! along its path. (On the nodes, against the a_n that P2G projects, the estimate also holds
//! the projection's noise, a part of Δa that does not shrink with Δt: a vibrating bar then took
//! ×3.7 the steps for a tolerance ÷8 where √8 = 2.8 is the order's, and 31 rejections.) The
//! step's error |e| is the mass-weighted root mean square of |e_p|, measured against the points'
//! motion in the step, |Δu| (the same mean), with a floor for a body at rest — a fraction of the
//! cell size h, the length the grid resolves:
//!
//! ```text
//!   η = |e| / (tolerance · |Δu| + abs_tolerance · h).
//! ```
//!
//! Errors of successive steps add, so `tolerance` bounds the time integration's share of the
//! displacement error relative to the distance travelled.
//! A converged step with η > 1 is rejected (the points are untouched) and retried.
//!
//! **The next step.** e ∝ Δt³ and, in motion, Δu ∝ Δt: η grows as Δt^p with p = 3 − w, where
//! w = tolerance |Δu| / (tolerance |Δu| + abs_tolerance h) is the share of the motion in the
//! allowed error (p = 2 in motion, 3 at rest). The step that would meet the tolerance is
//! Δt η^(−1/p), and the controller proposes the smallest of
//! - 0.9 Δt η^(−1/p) (the error; 0.9 is a safety factor against rejections),
//! - `cell_fraction` · h / d_max, with d_max the longest distance a material point travelled in
//!   the step (the cells): a point that crosses several cells in one step moves through a grid
//!   that the step's linearisation never saw,
//! - `plastic_increment` · Δt / γ_p,max, with γ_p,max = √2 Δγ the largest plastic shear increment
//!   of a point in the step (off unless set): the return takes a step's whole shear as one
//!   elastic trial, and its stress direction errs by O(γ_p) — first order, which a
//!   rate-dependent law turns into an error of the flow (docs/verification.md, μ(I)),
//! - 0.7 Δt when Newton needed more than ⌈0.6 n_max⌉ iterations, Δt when more than ⌈0.4 n_max⌉
//!   (Newton: a step that nearly fails is the step before a cut),
//! - 2 Δt (growth), and `max`;
//!
//! and never less than `min` or 0.2 Δt. A step whose Newton solve fails is halved, as with a
//! fixed Δt. The reason for each change is logged with the step (`steps.csv`). The controller has
//! no memory beyond the current Δt, which the checkpoint holds, so a resumed run takes the same
//! steps.

/// Settings of the adaptive step (seconds; `abs_tolerance` and `cell_fraction` in cells).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Adaptive {
    /// Local error per step allowed, relative to the step's displacement increment.
    pub tolerance: f64,
    /// The floor of the allowed error, as a fraction of the cell size.
    pub abs_tolerance: f64,
    /// Longest travel of a point per step, in cells.
    pub cell_fraction: f64,
    /// Largest plastic shear increment √2 Δγ of a point per step (∞: no limit).
    pub plastic_increment: f64,
    /// Share of the allowed error left to Newton's own error: Newton stops once its iterate is
    /// that close (0: every step is solved to the residual tolerance; see
    /// [`crate::step::newton`]).
    pub newton_share: f64,
    pub min: f64,
    pub max: f64,
    /// Cell size h (m).
    pub cell: f64,
}

/// Why the step size changed (or did not).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reason {
    /// The local error estimate set the next step.
    Error,
    /// The points' travel in cells set it.
    Cells,
    /// The largest plastic shear increment set it.
    Plastic,
    /// Newton needed many iterations.
    Newton,
    /// The growth cap (×2 per step) set it: every estimate allowed more.
    Growth,
    /// The upper bound `max`.
    Max,
    /// The lower bound `min` (the error estimate asked for less).
    Min,
    /// The step was rejected: its error estimate exceeded the tolerance.
    Rejected,
    /// Newton failed (or an element inverted): the step is halved.
    Cut,
    /// A fixed Δt: unchanged.
    Fixed,
}

impl Reason {
    pub fn name(self) -> &'static str {
        match self {
            Reason::Error => "error",
            Reason::Cells => "cells",
            Reason::Plastic => "plastic",
            Reason::Newton => "newton",
            Reason::Growth => "growth",
            Reason::Max => "max",
            Reason::Min => "min",
            Reason::Rejected => "rejected",
            Reason::Cut => "cut",
            Reason::Fixed => "fixed",
        }
    }
}

/// What a converged step tells the controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outcome {
    /// The step taken (s).
    pub dt: f64,
    /// Root-mean-square local error estimate and displacement increment (m).
    pub error: f64,
    pub increment: f64,
    /// Longest point travel (m).
    pub travel: f64,
    /// Largest plastic shear increment √2 Δγ of a point.
    pub plastic: f64,
    pub iterations: usize,
    pub max_iterations: usize,
}

const SAFETY: f64 = 0.9;
const GROWTH: f64 = 2.0;
const SHRINK: f64 = 0.2;

impl Adaptive {
    /// The allowed error (relative, absolute in m): |e| ≤ relative × |Δu| + absolute.
    pub fn error_tolerance(&self) -> (f64, f64) {
        (self.tolerance, self.abs_tolerance * self.cell)
    }

    /// η of a step: its error estimate over the allowed error.
    pub fn ratio(&self, o: &Outcome) -> f64 {
        let (rel, abs) = self.error_tolerance();
        o.error / (rel * o.increment + abs)
    }

    /// The factor on Δt that brings η to 1: η^(−1/p), p = 3 − (share of the motion).
    fn error_factor(&self, o: &Outcome) -> f64 {
        let (rel, abs) = self.error_tolerance();
        let w = rel * o.increment / (rel * o.increment + abs);
        self.ratio(o).powf(-1.0 / (3.0 - w))
    }

    /// Whether a converged step is accepted: within the tolerance, or already at the smallest
    /// step allowed.
    pub fn accepts(&self, o: &Outcome) -> bool {
        self.ratio(o) <= 1.0 || o.dt <= self.min * (1.0 + 1e-9)
    }

    /// The step after a rejected one.
    pub fn after_rejection(&self, o: &Outcome) -> (f64, Reason) {
        let factor = (SAFETY * self.error_factor(o)).clamp(SHRINK, 1.0);
        ((o.dt * factor).max(self.min), Reason::Rejected)
    }

    /// The step after an accepted one `o`, given the current step `current` (the accepted one
    /// may have been shortened to land on an output time; the controller then grows from the
    /// longer of the two).
    pub fn next(&self, current: f64, o: &Outcome) -> (f64, Reason) {
        let base = current.max(o.dt);
        let eta = self.ratio(o);
        let mut candidates = vec![(o.dt * GROWTH, Reason::Growth)];
        if eta > 0.0 {
            candidates.push((o.dt * SAFETY * self.error_factor(o), Reason::Error));
        }
        if o.travel > 0.0 {
            candidates.push((o.dt * self.cell_fraction * self.cell / o.travel, Reason::Cells));
        }
        if o.plastic > 0.0 && self.plastic_increment.is_finite() {
            candidates.push((o.dt * self.plastic_increment / o.plastic, Reason::Plastic));
        }
        let (n, max) = (o.iterations as f64, o.max_iterations as f64);
        if n > (0.6 * max).ceil() {
            candidates.push((base * 0.7, Reason::Newton));
        } else if n > (0.4 * max).ceil() {
            candidates.push((base, Reason::Newton));
        }
        let (mut dt, mut why) = candidates.into_iter().fold((f64::INFINITY, Reason::Growth), |b, c| if c.0 < b.0 { c } else { b });
        // A step shortened for an output time does not limit the next one by its length alone.
        if why == Reason::Growth {
            dt = dt.max(base);
        }
        if dt > self.max {
            (dt, why) = (self.max, Reason::Max);
        }
        let floor = (SHRINK * o.dt).max(self.min);
        if dt < floor {
            (dt, why) = (floor, if floor == self.min { Reason::Min } else { why });
        }
        (dt, why)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn control() -> Adaptive {
        Adaptive {
            tolerance: 1e-2,
            abs_tolerance: 1e-3,
            cell_fraction: 0.5,
            plastic_increment: 0.02,
            newton_share: 0.1,
            min: 1e-6,
            max: 1e-2,
            cell: 0.01,
        }
    }

    /// A step of increment 1 mm and error `error` (m); allowed: 1e-2 × 1e-3 + 1e-3 × 0.01 = 2e-5 m.
    fn outcome(dt: f64, error: f64) -> Outcome {
        Outcome { dt, error, increment: 1e-3, travel: 0.0, plastic: 0.0, iterations: 3, max_iterations: 20 }
    }

    const ALLOWED: f64 = 2e-5;

    #[test]
    fn the_error_sets_the_step_by_its_order() {
        let c = control();
        // At rest (no increment) η ∝ Δt³: η = 1/8 allows twice the step; with the safety factor 1.8×.
        let rest = Outcome { increment: 0.0, ..outcome(1e-3, 1e-5 / 8.0) };
        let (dt, why) = c.next(1e-3, &rest);
        assert_eq!(why, Reason::Error);
        assert!((dt - 1.8e-3).abs() < 1e-15, "{dt}");
        // In motion dominated by the relative part η ∝ Δt²: η = 1/4 allows twice the step.
        let moving = Outcome { increment: 1.0, ..outcome(1e-3, (1e-2 + 1e-5) / 4.0) };
        let w = 1e-2 / (1e-2 + 1e-5);
        let expect = 1e-3 * 0.9 * 4f64.powf(1.0 / (3.0 - w));
        assert!((c.next(1e-3, &moving).0 - expect).abs() < 1e-15);
        // A negligible error: growth is capped at ×2.
        let (dt, why) = c.next(1e-3, &outcome(1e-3, 1e-20));
        assert_eq!((dt, why), (2e-3, Reason::Growth));
    }

    #[test]
    fn a_step_over_the_tolerance_is_rejected_and_shortened() {
        let c = control();
        let o = outcome(1e-3, 8.0 * ALLOWED);
        assert!(!c.accepts(&o));
        let (dt, why) = c.after_rejection(&o);
        assert_eq!(why, Reason::Rejected);
        // Half the allowed error from the motion: p = 2.5.
        assert!((dt - 1e-3 * 0.9 * 8f64.powf(-1.0 / 2.5)).abs() < 1e-15, "{dt}");
        // At the smallest step allowed a step is accepted whatever its error.
        assert!(c.accepts(&outcome(c.min, 8.0 * ALLOWED)));
        // The allowed error grows with the step's motion: 100 times the increment, 50 times the
        // error allowed.
        assert!(c.accepts(&Outcome { increment: 0.1, ..outcome(1e-3, 8.0 * ALLOWED) }));
        assert!((c.ratio(&outcome(1e-3, ALLOWED)) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn travel_newton_and_bounds_limit_the_step() {
        let c = control();
        // A point travelled one cell: the next step moves it half a cell.
        let o = Outcome { travel: 0.01, ..outcome(1e-3, 0.0) };
        assert_eq!(c.next(1e-3, &o), (0.5e-3, Reason::Cells));
        // A point sheared plastically by 0.05: the next step shears it by 0.02.
        let o = Outcome { plastic: 0.05, ..outcome(1e-3, 0.0) };
        assert_eq!(c.next(1e-3, &o), (0.4e-3, Reason::Plastic));
        let off = Adaptive { plastic_increment: f64::INFINITY, ..control() };
        assert_eq!(off.next(1e-3, &o).1, Reason::Growth);
        let o = Outcome { iterations: 13, ..outcome(1e-3, 0.0) };
        assert_eq!(c.next(1e-3, &o).1, Reason::Newton);
        assert!((c.next(1e-3, &o).0 - 0.7e-3).abs() < 1e-15);
        let o = Outcome { iterations: 9, ..outcome(1e-3, 0.0) };
        assert_eq!(c.next(1e-3, &o), (1e-3, Reason::Newton));
        assert_eq!(c.next(8e-3, &outcome(8e-3, 0.0)), (1e-2, Reason::Max));
        let tiny = Adaptive { min: 5e-4, ..c };
        assert_eq!(tiny.next(1e-3, &Outcome { travel: 1.0, ..outcome(1e-3, 0.0) }), (5e-4, Reason::Min));
        // Never below a fifth of the step in one go.
        assert_eq!(c.next(1e-3, &Outcome { travel: 1.0, ..outcome(1e-3, 0.0) }).0, 0.2e-3);
    }

    #[test]
    fn a_step_shortened_for_an_output_time_does_not_shrink_the_next() {
        let c = control();
        // The current step is 1e-3 s; a sliver of 1e-5 s landed on an output time.
        assert_eq!(c.next(1e-3, &outcome(1e-5, 0.0)), (1e-3, Reason::Growth));
    }
}
