//! Phase 4: grid to particle, after Newton has converged (docs/theory.md §1.5).
//!
//! ```text
//!   x_p += Σ N_I Δu_I,   a_p ← Σ N_I a_I,   v_p += Δt ((1 − γ) a_p,old + γ a_p,new)
//!   F_p ← f F_p,   (bᵉ, ε_p) ← law.commit(f bᵉ fᵀ, response),   σ_p = τ / det F_p
//! ```
//!
//! At a node that a Dirichlet condition holds, the grid's velocity is the prescribed one, not the
//! points' projected one: the condition takes the difference from the grid. The incremental
//! update sees only the nodes' accelerations (zero at a fixed component), so by default the
//! points keep that momentum — a point on a no-slip floor keeps its sliding velocity forever
//! while the grid holds it still, and feeds it back to the grid at every P2G. With
//! `solver.wall_momentum = "removed"` the update adds Σ N_I (v̄_I − v_I,n) over the fixed
//! components (v̄ prescribed, v_I,n projected): the points lose what the wall took.
//!
//! The velocity update is the incremental (FLIP-like) one of the Kratos implicit MPM. It keeps the
//! part of the point velocities that the grid cannot represent (the null space of P2G): in a
//! deposit at rest the grid velocity vanishes while that part survives, undamped. An optional
//! share λ of the grid velocity, v_p = (1 − λ) v_FLIP + λ Σ N_I v_I,n+1 (`solver.pic_fraction`),
//! removes it at the price of a little dissipation of the resolved motion. Under the affine
//! transfer ([`super::transfer`]) the point takes the grid's velocity, v_p = Σ N_I v_I,n+1, and
//! its gradient (set by the caller). The grid then returns to its initial position (nothing to
//! do: the mesh is never moved).

use super::locate::Located;
use super::settings::Transfer;
use super::time_scheme::Integrator;
use super::volume_smoothing::Smoothing;
use crate::formulation::TrialPoint;
use crate::material::{ConstitutiveLaw, Regime};
use crate::math::tensor::push;
use crate::model::Model;
use crate::particles::Particles;
use rayon::prelude::*;

/// Commit the converged increments `du`, with `trial` each point's trial state at them (the
/// converged assembly's, [`super::assemble::AssemblyBuffers::trial`], indexed by
/// [`Located::slot`]). Returns the longest distance a point travelled (m) and the largest plastic shear
/// increment √2 Δγ of a yielding point.
#[allow(clippy::too_many_arguments)]
pub fn g2p<const D: usize>(
    model: &Model<D>,
    particles: &mut Particles<D>,
    located: &Located<D>,
    du: &[[f64; D]],
    trial: &[TrialPoint],
    a_nodal: &[[f64; D]],
    v_nodal: &[[f64; D]],
    jump: Option<&[[f64; D]]>,
    transfer: Transfer,
    pic: f64,
    integ: &Integrator,
    smoothing: Option<Smoothing<'_>>,
) -> (f64, f64) {
    let mesh = &model.mesh;
    let nne = mesh.support_size();
    let Particles { x, u, v, a, f, history, stress, mean_stress, regime, material, .. } = particles;
    let material = &*material;
    debug_assert_eq!(trial.len(), material.len(), "one trial state per point, from the converged assembly");
    let (travel2, plastic) = (x, u, v, a, f, history, stress, mean_stress, regime)
        .into_par_iter()
        .enumerate()
        .map(|(p, (x, u, v, acc_p, f, h, st, mean, reg))| {
            let e = located.elem[p] as usize;
            let nodes = mesh.support(e);
            let n = &located.values(mesh, p);
            let law = &model.materials[material[p] as usize].law;
            let t = &trial[located.slot[p] as usize];
            let mut d = [0.0; D];
            let mut acc = [0.0; D];
            let mut vg = [0.0; D];
            let mut dv_fixed = [0.0; D];
            for k in 0..nne {
                let i = nodes[k] as usize;
                for c in 0..D {
                    d[c] += n[k] * du[i][c];
                    acc[c] += n[k] * a_nodal[i][c];
                    vg[c] += n[k] * v_nodal[i][c];
                }
            }
            if let (Some(jump), true) = (jump, integ.dynamic) {
                for k in 0..nne {
                    let i = nodes[k] as usize;
                    for c in 0..D {
                        dv_fixed[c] += n[k] * jump[i][c];
                    }
                }
            }
            for c in 0..D {
                x[c] += d[c];
                u[c] += d[c];
                v[c] = match transfer {
                    Transfer::Flip => (1.0 - pic) * (integ.velocity(v[c], acc_p[c], acc[c]) + dv_fixed[c]) + pic * vg[c],
                    Transfer::Apic => vg[c],
                };
                acc_p[c] = if integ.dynamic { acc[c] } else { 0.0 };
            }
            mesh.wrap(x);
            let mut f_new = t.f_inc * *f;
            let mut be_trial = push(&t.f_inc, &h.be);
            let (response, pi) = match smoothing {
                // The step with its volume scaled by s (see [`super::volume_smoothing`]).
                Some(sm) if sm.ratio[p] != 1.0 => {
                    let s = sm.ratio[p];
                    let stretch = s.powf(1.0 / D as f64);
                    for r in 0..D {
                        for c in 0..3 {
                            f_new[(r, c)] *= stretch;
                        }
                    }
                    be_trial *= s.powf(2.0 / 3.0);
                    let r = law.update(&be_trial, h, sm.mixed.then_some(t.mean), integ.dt);
                    (r, if sm.mixed { t.mean } else { r.pi_law })
                }
                _ => (t.response, t.mean),
            };
            *f = f_new;
            *h = law.commit(&be_trial, h, &response);
            *st = response.tau / f_new.determinant();
            *mean = pi;
            *reg = response.regime as u8;
            let yielding = matches!(response.regime, Regime::Plastic | Regime::Edge);
            (crate::math::dim::dot(&d, &d), if yielding { std::f64::consts::SQRT_2 * response.dgamma } else { 0.0 })
        })
        // The largest squared distance and plastic increment: exact in any order, so the same for
        // any thread count.
        .reduce(|| (0.0, 0.0), |a, b| (a.0.max(b.0), a.1.max(b.1)));
    (travel2.sqrt(), plastic)
}
