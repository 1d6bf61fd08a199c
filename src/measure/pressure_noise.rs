//! Pressure noise of a point cloud: the volumetric-locking signature in a flow.
//!
//! A locking discretisation shows up in the pressure long before it shows in the shape: the
//! pressure of neighbouring points oscillates (checkerboards from element to element). The
//! measure is the mass-weighted RMS deviation of the point pressures from the mass-weighted mean
//! of their bin,
//!
//!   noise = √( Σ_b Σ_{p∈b} m_p (p_p − p̄_b)² / Σ_b Σ_{p∈b} m_p ),   p̄_b = Σ_{p∈b} m_p p_p / Σ_{p∈b} m_p,
//!
//! on square bins of side `bin` (two grid cells: large enough to hold points of several
//! elements, small enough that the smooth lithostatic gradient ρ g · bin contributes little).
//! Bins with fewer than 4 points (the spray at a front) are skipped. A smooth field gives
//! noise ≈ ρ g bin/√12 from the gradient alone; an element-by-element checkerboard of amplitude A
//! gives ≈ A.

use std::collections::BTreeMap;

/// The noise (same unit as `pressure`) of points at `x` with `pressure` and `mass`.
pub fn pressure_noise(x: &[[f64; 2]], pressure: &[f64], mass: &[f64], bin: f64) -> f64 {
    let mut bins: BTreeMap<(i64, i64), Vec<usize>> = BTreeMap::new();
    for (i, p) in x.iter().enumerate() {
        bins.entry(((p[0] / bin).floor() as i64, (p[1] / bin).floor() as i64)).or_default().push(i);
    }
    let (mut num, mut den) = (0.0, 0.0);
    for members in bins.values().filter(|m| m.len() >= 4) {
        let w: f64 = members.iter().map(|&i| mass[i]).sum();
        if w <= 0.0 {
            continue;
        }
        let mean = members.iter().map(|&i| mass[i] * pressure[i]).sum::<f64>() / w;
        num += members.iter().map(|&i| mass[i] * (pressure[i] - mean).powi(2)).sum::<f64>();
        den += w;
    }
    if den > 0.0 { (num / den).sqrt() } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Points on a regular lattice of spacing `s` over [0, 1]².
    fn lattice(s: f64) -> Vec<[f64; 2]> {
        let n = (1.0 / s) as usize;
        (0..n).flat_map(|i| (0..n).map(move |j| [(i as f64 + 0.5) * s, (j as f64 + 0.5) * s])).collect()
    }

    #[test]
    fn a_linear_field_gives_the_gradient_term_only() {
        // p = G y: within a bin of side b the deviation is uniform over ±G b/2, RMS G b/√12
        // (exact in the limit of many points per bin; 16 × 16 points per bin here: 0.4% off).
        let x = lattice(1.0 / 160.0);
        let g = 1000.0;
        let p: Vec<f64> = x.iter().map(|q| g * q[1]).collect();
        let m = vec![1.0; x.len()];
        let b = 0.1;
        let noise = pressure_noise(&x, &p, &m, b);
        let expect = g * b / 12f64.sqrt();
        assert!((noise / expect - 1.0).abs() < 0.01, "{noise} vs {expect}");
    }

    #[test]
    fn a_checkerboard_gives_its_amplitude() {
        // ±A alternating between cells of side 0.05 (4 cells per bin, balanced): noise = A exactly.
        let x = lattice(1.0 / 160.0);
        let a = 250.0;
        let p: Vec<f64> = x.iter().map(|q| if ((q[0] / 0.05) as i64 + (q[1] / 0.05) as i64) % 2 == 0 { a } else { -a }).collect();
        let m = vec![2.0; x.len()];
        let noise = pressure_noise(&x, &p, &m, 0.1);
        assert!((noise - a).abs() < 1e-9 * a, "{noise}");
    }

    #[test]
    fn sparse_bins_are_skipped() {
        let x = [[0.01, 0.01], [0.02, 0.01], [0.55, 0.55]];
        assert_eq!(pressure_noise(&x, &[1.0, -1.0, 5.0], &[1.0; 3], 0.1), 0.0);
    }
}
