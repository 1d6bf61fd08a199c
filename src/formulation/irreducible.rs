//! Irreducible (displacement-only) formulation: seed eq. 5-6.
//!
//! The only nodal unknowns are the displacement increments; the law supplies both the deviatoric
//! and the volumetric stress. With linear triangles and a (nearly) incompressible response —
//! elastic with ν → ½ or plastic flow with zero dilatancy — the element locks volumetrically: a
//! T3 mesh has too few deformation modes that keep every element's volume.

use super::{Inverted, Local, PointInput, TrialPoint, add_displacement_block, add_internal_force, kinematics};
use crate::material::ConstitutiveLaw;
use crate::math::tensor::push;

/// Add the residual (and tangent, if `tangent`) of one point; returns its trial state.
#[inline]
pub fn add_point<const D: usize>(p: &PointInput<'_, D>, tangent: bool, local: &mut Local<'_>) -> Result<TrialPoint, Inverted> {
    let kin = kinematics(p)?;
    let be_tr = push(&kin.f, &p.history.be);
    let r = if tangent {
        let (r, t) = p.law.update_with_tangent::<D>(&be_tr, p.history, None, p.dt);
        add_displacement_block(local, D, p.nn, p.volume0, &kin, &r.tau, &t.dtau);
        r
    } else {
        p.law.update(&be_tr, p.history, None, p.dt)
    };
    add_internal_force(local, D, p.nn, p.volume0, &kin, &r.tau);
    Ok(TrialPoint { f_inc: kin.f, response: r, mean: r.pi_law })
}
