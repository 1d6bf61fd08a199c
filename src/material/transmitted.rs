//! The mean stress a point transmits in the mixed formulation, for laws with a tension cut-off.
//!
//! Given the nodal pressure π_h interpolated to the point, the cut-off pressure π_cut (the apex
//! of the yield surface) and the point's own trial volume θ_tr = ln Jᵉ_tr,
//!
//! ```text
//!   π_t = min(π_cut, π_h + max(K θ_tr − π_cut, 0))
//! ```
//!
//! For a consistent state (K θ ≈ π_h ≤ π_cut) this is π_h. A point whose own volume has opened
//! beyond the tension cut-off has its transmitted pressure relieved by that opening, down to the
//! cut: otherwise it could go on opening under the compressive pressure interpolated from denser
//! neighbours, doing work π_h dθ that no energy accounts for — the source of the spurious energy
//! seen at the thin toe of a collapsing column on a no-slip base. Continuous (piecewise linear),
//! so Newton keeps converging.

/// (π_t, ∂π_t/∂θ_tr, ∂π_t/∂π_h).
pub fn transmitted_pressure(cut: f64, bulk: f64, theta_trial: f64, pi_h: f64) -> (f64, f64, f64) {
    let opening = bulk * theta_trial - cut;
    let relieved = pi_h + opening.max(0.0);
    if relieved >= cut {
        (cut, 0.0, 0.0)
    } else if opening > 0.0 {
        (relieved, bulk, 1.0)
    } else {
        (pi_h, 0.0, 1.0)
    }
}
