//! Phase 4: grid to particle, after Newton has converged (docs/theory.md §1.5).
//!
//! ```text
//!   x_p += Σ N_I Δu_I,   a_p ← Σ N_I a_I,   v_p += Δt ((1 − γ) a_p,old + γ a_p,new)
//!   F_p ← f F_p,   (bᵉ, ε_p) ← law.commit(f bᵉ fᵀ, response),   σ_p = τ / det F_p
//! ```
//!
//! The velocity update is the incremental (FLIP-like) one of the Kratos implicit MPM. It keeps the
//! part of the point velocities that the grid cannot represent (the null space of P2G): in a
//! deposit at rest the grid velocity vanishes while that part survives, undamped. An optional
//! share λ of the grid velocity, v_p = (1 − λ) v_FLIP + λ Σ N_I v_I,n+1 (`solver.pic_fraction`),
//! removes it at the price of a little dissipation of the resolved motion. The grid then returns
//! to its initial position (nothing to do: the mesh is never moved).

use super::locate::Located;
use super::time_scheme::Integrator;
use crate::formulation::TrialPoint;
use crate::material::ConstitutiveLaw;
use crate::math::tensor::push;
use crate::model::Model;
use crate::particles::Particles;
use rayon::prelude::*;

/// `slot[p]`: the position of point p in the grouped order (where its trial state is).
pub fn g2p<const D: usize>(
    model: &Model<D>,
    particles: &mut Particles<D>,
    located: &Located<D>,
    slot: &[u32],
    trial: &[TrialPoint],
    du: &[[f64; D]],
    a_nodal: &[[f64; D]],
    v_nodal: &[[f64; D]],
    pic: f64,
    integ: &Integrator,
) {
    let mesh = &model.mesh;
    let nne = mesh.kind.nodes();
    let Particles { x, u, v, a, f, history, stress, mean_stress, regime, material, .. } = particles;
    let material = &*material;
    (x, u, v, a, f, history, stress, mean_stress, regime).into_par_iter().enumerate().for_each(
        |(p, (x, u, v, acc_p, f, h, st, mean, reg))| {
            let t = &trial[slot[p] as usize];
            let nodes = mesh.element(located.elem[p] as usize);
            let n = &located.shape[p].n;
            let mut d = [0.0; D];
            let mut acc = [0.0; D];
            let mut vg = [0.0; D];
            for k in 0..nne {
                let i = nodes[k] as usize;
                for c in 0..D {
                    d[c] += n[k] * du[i][c];
                    acc[c] += n[k] * a_nodal[i][c];
                    vg[c] += n[k] * v_nodal[i][c];
                }
            }
            for c in 0..D {
                x[c] += d[c];
                u[c] += d[c];
                v[c] = (1.0 - pic) * integ.velocity(v[c], acc_p[c], acc[c]) + pic * vg[c];
                acc_p[c] = if integ.dynamic { acc[c] } else { 0.0 };
            }
            let f_new = t.f_inc * *f;
            *f = f_new;
            let be_trial = push(&t.f_inc, &h.be);
            let law = &model.materials[material[p] as usize].law;
            *h = law.commit(&be_trial, h, &t.response);
            *st = t.response.tau / f_new.determinant();
            *mean = t.mean;
            *reg = t.response.regime as u8;
        },
    );
}
