//! Follower pressures in the Newton iteration ([`crate::model::PressureLoad`]).
//!
//! A loaded point p carries the reference area vector A_p of its part of the boundary. At the
//! step's iterate its deformation gradient is F = f F_n with f = I + Σ_b Δu_b ⊗ ∇N_b(x_p)
//! (gradients in the start-of-step configuration, as the formulations take them), so by
//! Nanson's formula its current area vector is
//!
//! ```text
//!   a_p = cof(F) A_p = cof(f) w_p,     w_p = cof(F_n) A_p     (cof(AB) = cof A cof B)
//! ```
//!
//! and the load is f_p = −λ p a_p, spread to the nodes by N_a(x_p). Summing the loads of one
//! point first, w_p = Σ_l λ_l p_l cof(F_n) A_{l,p} once per step ([`prepare`]). In the residual
//! r = f_int − f_ext − f_p the load enters as +N_a cof(f) w_p, and its derivative is
//!
//! ```text
//!   ∂r_{a,i} / ∂Δu_{b,k} = N_a [D cof(f)[e_k ⊗ ∇N_b] w_p]_i
//! ```
//!
//! (D cof: [`crate::math::dim::cofactor_derivative`]). This "load stiffness" is not symmetric
//! for an open boundary, so a step with follower pressures takes the general solver and the
//! residual line search.

use super::locate::Located;
use crate::grid::{Mesh, Shape};
use crate::linalg::{DofMap, NONE, Pattern};
use crate::math::dim::{Matrix, cofactor, cofactor_derivative};
use crate::model::Model;
use crate::particles::Particles;

/// Each loaded point with its w_p = Σ_l λ_l(t) p_l cof(F_n) A_{l,p} (into `out`, by point id).
pub fn prepare<const D: usize>(model: &Model<D>, particles: &Particles<D>, t: f64, out: &mut Vec<(u32, [f64; D])>) {
    out.clear();
    if model.pressures.is_empty() {
        return;
    }
    let mut w = std::collections::BTreeMap::<u32, [f64; D]>::new();
    for load in &model.pressures {
        let scale = load.factor.at(t) * load.pressure;
        for &(p, area) in &load.areas {
            let f = &particles.f[p as usize];
            let fn_: Matrix<D> = std::array::from_fn(|i| std::array::from_fn(|j| f[(i, j)]));
            let c = cofactor(&fn_);
            let e = w.entry(p).or_insert([0.0; D]);
            for i in 0..D {
                for j in 0..D {
                    e[i] += scale * c[i][j] * area[j];
                }
            }
        }
    }
    out.extend(w);
}

/// The current area vector cof(f) w and its derivatives ∂a_i/∂f_kl.
pub fn area_and_derivative<const D: usize>(f: &Matrix<D>, w: &[f64; D]) -> ([f64; D], [[[f64; D]; D]; D]) {
    let c = cofactor(f);
    let a = std::array::from_fn(|i| (0..D).map(|j| c[i][j] * w[j]).sum());
    let mut da = [[[0.0; D]; D]; D];
    for k in 0..D {
        for l in 0..D {
            let mut h = [[0.0; D]; D];
            h[k][l] = 1.0;
            let dc = cofactor_derivative(f, &h);
            for i in 0..D {
                da[i][k][l] = (0..D).map(|j| dc[i][j] * w[j]).sum();
            }
        }
    }
    (a, da)
}

/// Point p's shape functions, its support's nodes, and its current area vector cof(f) w with
/// the derivatives ∂a_i/∂f_kl, at the increments `du`.
fn at_point<'m, const D: usize>(
    mesh: &'m Mesh<D>,
    located: &Located<D>,
    du: &[[f64; D]],
    p: usize,
    w: &[f64; D],
) -> (Shape<D>, &'m [u32], [f64; D], [[[f64; D]; D]; D]) {
    let shape = located.shape(mesh, p);
    let nodes = mesh.support(located.elem[p] as usize);
    let mut f = [[0.0; D]; D];
    for (i, row) in f.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    for (a, &n) in nodes.iter().enumerate() {
        for i in 0..D {
            for j in 0..D {
                f[i][j] += du[n as usize][i] * shape.grad[a][j];
            }
        }
    }
    let (area, da) = area_and_derivative(&f, w);
    (shape, nodes, area, da)
}

/// Add the loads' nodal forces −N_a cof(f) w_p to `f_ext` (per free equation) and, with
/// `values`, their derivative to the tangent (see the module's formulas).
#[allow(clippy::too_many_arguments)]
pub fn add<const D: usize>(
    loaded: &[(u32, [f64; D])],
    mesh: &Mesh<D>,
    located: &Located<D>,
    du: &[[f64; D]],
    dofs: &DofMap,
    pattern: &Pattern,
    f_ext: &mut [f64],
    mut values: Option<&mut [f64]>,
) {
    for &(p, w) in loaded {
        let (shape, nodes, area, da) = at_point(mesh, located, du, p as usize, &w);
        for (a, &na) in nodes.iter().enumerate() {
            let n_a = shape.n[a];
            if n_a == 0.0 {
                continue;
            }
            for i in 0..D {
                let g = dofs.get(na, i);
                if g == NONE {
                    continue;
                }
                f_ext[g as usize] -= n_a * area[i];
                let Some(values) = values.as_deref_mut() else { continue };
                for (b, &nb) in nodes.iter().enumerate() {
                    for k in 0..D {
                        let col = dofs.get(nb, k);
                        if col == NONE {
                            continue;
                        }
                        let d: f64 = (0..D).map(|l| da[i][k][l] * shape.grad[b][l]).sum();
                        if d != 0.0 {
                            let at = pattern.find(g, col).expect("the nodes of a point's support are coupled");
                            values[at] += n_a * d;
                        }
                    }
                }
            }
        }
    }
}

/// The loads' forces on every mesh node, free or prescribed, at the increments `du` (into
/// `out`, all nodes; for the reactions of prescribed nodes).
pub fn nodal_forces<const D: usize>(
    loaded: &[(u32, [f64; D])],
    mesh: &Mesh<D>,
    located: &Located<D>,
    du: &[[f64; D]],
    out: &mut Vec<[f64; D]>,
) {
    out.clear();
    out.resize(mesh.n_nodes(), [0.0; D]);
    for &(p, w) in loaded {
        let (shape, nodes, area, _) = at_point(mesh, located, du, p as usize, &w);
        for (a, &na) in nodes.iter().enumerate() {
            for i in 0..D {
                out[na as usize][i] -= shape.n[a] * area[i];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_area_derivative_matches_differences_and_a_stretch_scales_the_area() {
        fn check<const D: usize>(f: Matrix<D>, w: [f64; D]) {
            let (_, da) = area_and_derivative(&f, &w);
            let eps = 1e-7;
            for k in 0..D {
                for l in 0..D {
                    let mut fp = f;
                    let mut fm = f;
                    fp[k][l] += eps;
                    fm[k][l] -= eps;
                    let (ap, _) = area_and_derivative(&fp, &w);
                    let (am, _) = area_and_derivative(&fm, &w);
                    for i in 0..D {
                        // Central differences of a polynomial of degree ≤ 2: rounding only.
                        let fd = (ap[i] - am[i]) / (2.0 * eps);
                        assert!((da[i][k][l] - fd).abs() < 1e-7, "∂a_{i}/∂f_{k}{l}: {} vs {fd}", da[i][k][l]);
                    }
                }
            }
        }
        check::<2>([[1.1, 0.3], [-0.2, 0.8]], [0.4, -1.3]);
        check::<3>([[1.1, 0.3, 0.1], [-0.2, 0.8, 0.05], [0.3, -0.1, 1.2]], [0.4, -1.3, 0.7]);
        // A face of normal e_y stretched by 2 along x (plane strain): its length doubles and its
        // normal stays. Sheared, x += γ y: that face keeps its normal and length, and a face of
        // normal e_x (x = c, now x − γ y = c) turns to (1, −γ).
        let (a, _) = area_and_derivative(&[[2.0, 0.0], [0.0, 1.0]], &[0.0, 1.0]);
        assert_eq!(a, [0.0, 2.0]);
        let (a, _) = area_and_derivative(&[[1.0, 0.5], [0.0, 1.0]], &[0.0, 1.0]);
        assert_eq!(a, [0.0, 1.0]);
        let (a, _) = area_and_derivative(&[[1.0, 0.5], [0.0, 1.0]], &[1.0, 0.0]);
        assert_eq!(a, [1.0, -0.5]);
    }
}
