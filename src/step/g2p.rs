//! Phase 4: grid to particle, after Newton has converged (theory.md §1.5).
//!
//! ```text
//!   x_p += Σ N_I Δu_I,   a_p ← Σ N_I a_I,   v_p += Δt ((1 − γ) a_p,old + γ a_p,new)
//!   F_p ← f F_p,   bᵉ, ε_p ← trial,   σ_p = τ / det F_p
//! ```
//!
//! The velocity update is the incremental (FLIP-like) one of the Kratos implicit MPM; the grid
//! then returns to its initial position (nothing to do: the mesh is never moved).

use super::locate::Located;
use super::time_scheme::Integrator;
use crate::formulation::TrialPoint;
use crate::grid::Mesh;
use crate::particles::Particles;

pub fn g2p(
    mesh: &Mesh,
    particles: &mut Particles,
    located: &Located,
    trial: &[TrialPoint],
    du: &[[f64; 2]],
    a_nodal: &[[f64; 2]],
    integ: &Integrator,
) {
    let nne = mesh.kind.nodes();
    for (s, &p) in located.order.iter().enumerate() {
        let p = p as usize;
        let t = &trial[s];
        let nodes = mesh.element(located.elem[p] as usize);
        let n = &located.shape[p].n;
        let mut d = [0.0; 2];
        let mut acc = [0.0; 2];
        for a in 0..nne {
            let i = nodes[a] as usize;
            for c in 0..2 {
                d[c] += n[a] * du[i][c];
                acc[c] += n[a] * a_nodal[i][c];
            }
        }
        for c in 0..2 {
            particles.x[p][c] += d[c];
            particles.u[p][c] += d[c];
            particles.v[p][c] = integ.velocity(particles.v[p][c], particles.a[p][c], acc[c]);
            particles.a[p][c] = if integ.dynamic { acc[c] } else { 0.0 };
        }
        let f = t.f_inc * particles.f[p];
        particles.f[p] = f;
        particles.history[p] = t.history;
        particles.stress[p] = t.tau / f.determinant();
        particles.mean_stress[p] = t.mean;
        particles.regime[p] = t.regime;
    }
}
