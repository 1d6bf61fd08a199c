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

use super::PointTangent;
use super::neo_hookean::{ElasticTrial, ElasticTrialDerivative, NeoHookean};
use crate::math::tensor::{Mat3, ScalarTangent, Tangent, eye};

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

/// The consistent tangent of a law whose deviator returns from the Neo-Hookean trial and whose
/// mean stress is its own (irreducible) or the transmitted pressure π_t (mixed: `transmitted` =
/// (π_t, ∂π_t/∂θ_tr, ∂π_t/∂π_h)). `linearise(δtrial, δπ_t)` is the law's (δs, δπ_law) along one
/// direction; the mixed form's ∂/∂π_h is the same with no trial change.
pub fn tangent<const D: usize>(
    elastic: &NeoHookean,
    trial: &ElasticTrial,
    transmitted: Option<(f64, f64, f64)>,
    linearise: impl Fn(&ElasticTrialDerivative, f64) -> (Mat3, f64),
) -> PointTangent<D> {
    let (dpt_dtheta, dpt_dp) = transmitted.map(|t| (t.1, t.2)).unwrap_or((0.0, 0.0));
    let mut dtau = Tangent::zeros();
    let mut dpi_law = ScalarTangent::zeros();
    for k in 0..D {
        for l in 0..D {
            let d = elastic.trial_derivative_basis(trial, k, l);
            // Mixed: the transmitted pressure moves with the point's own volume (θ).
            let dpt = dpt_dtheta * d.dtheta;
            let (ds, dpi) = linearise(&d, dpt);
            dtau.d[k][l] = if transmitted.is_some() { ds + eye() * dpt } else { ds + eye() * dpi };
            dpi_law.d[k][l] = dpi;
        }
    }
    let (dtau_dp, dpi_law_dp) = match transmitted {
        Some(_) => {
            let none = ElasticTrialDerivative { dtheta: 0.0, ds: Mat3::zeros(), dmu_bar: 0.0 };
            let (ds, dpi) = linearise(&none, dpt_dp);
            (ds + eye() * dpt_dp, dpi)
        }
        None => (Mat3::zeros(), 0.0),
    };
    PointTangent { dtau, dpi_law, dtau_dp, dpi_law_dp }
}
