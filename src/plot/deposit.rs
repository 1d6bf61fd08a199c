//! Figures of an axisymmetric (3D) column's deposit: the top view coloured by height, and the
//! radial profile of the free surface — over the whole model and per sector of azimuth, whose
//! spread shows how axisymmetric the deposit stayed.
//!
//! The profile: the points at radius r = |(x, y) − axis| are binned in rings of width `dr`; the
//! surface height of a ring is the highest point centre in it (the material's top lies half a
//! point spacing above). Sectors split the modelled range of azimuth into equal parts.

use crate::output::read::Snapshot;
use std::f64::consts::PI;

/// Surface height (m) of each ring [k dr, (k + 1) dr) that holds points: (ring centre, height).
/// `sector`: only points with azimuth θ ∈ [θ₀, θ₁) (radians, atan2 of y − ay over x − ax).
pub fn radial_profile(s: &Snapshot, axis: [f64; 2], dr: f64, sector: Option<(f64, f64)>) -> Vec<(f64, f64)> {
    if s.depth.len() != s.x.len() || !(dr > 0.0) {
        return Vec::new();
    }
    let mut top: Vec<f64> = Vec::new();
    for (p, &y) in s.x.iter().zip(&s.depth) {
        let (dx, dy) = (p[0] - axis[0], y - axis[1]);
        if let Some((t0, t1)) = sector {
            let t = dy.atan2(dx);
            if !(t >= t0 && t < t1) {
                continue;
            }
        }
        let k = ((dx * dx + dy * dy).sqrt() / dr) as usize;
        if k >= top.len() {
            top.resize(k + 1, f64::NEG_INFINITY);
        }
        top[k] = top[k].max(p[1]);
    }
    top.iter().enumerate().filter(|(_, h)| h.is_finite()).map(|(k, &h)| ((k as f64 + 0.5) * dr, h)).collect()
}

/// The range of azimuth (radians) the points cover, rounded out to multiples of 90° (a quarter
/// model covers [0, π/2), a whole cylinder [−π, π)).
pub fn azimuth_range(s: &Snapshot, axis: [f64; 2]) -> (f64, f64) {
    let q = PI / 2.0;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (p, &y) in s.x.iter().zip(&s.depth) {
        let t = (y - axis[1]).atan2(p[0] - axis[0]);
        (lo, hi) = (lo.min(t), hi.max(t));
    }
    if !(hi >= lo) {
        return (-PI, PI);
    }
    // A point on the plane θ = 0 (or π/2) belongs to the sector it bounds: round with a margin.
    ((lo / q + 1e-6).floor() * q, ((hi / q - 1e-6).ceil() * q).max((lo / q + 1e-6).floor() * q + q))
}

/// The top view: the points' (x, y), coloured by their height z (field "height", m), ordered
/// from the lowest up so that the surface is what is drawn last, and seen.
pub fn top_view(s: &Snapshot) -> Snapshot {
    let mut order: Vec<usize> = (0..s.x.len()).collect();
    order.sort_by(|&a, &b| s.x[a][1].total_cmp(&s.x[b][1]));
    let mut fields: std::collections::BTreeMap<String, Vec<f64>> =
        s.fields.iter().map(|(k, v)| (k.clone(), order.iter().map(|&i| v[i]).collect())).collect();
    fields.insert("height".into(), order.iter().map(|&i| s.x[i][1]).collect());
    let x = order.iter().map(|&i| [s.x[i][0], s.depth.get(i).copied().unwrap_or(0.0)]).collect();
    Snapshot { time: s.time, x, three_d: false, depth: Vec::new(), dimension: s.dimension, fields }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Points on a lattice of spacing h filling a quarter cylinder of radius r0 and height h0.
    fn quarter_cylinder(r0: f64, h0: f64, h: f64) -> Snapshot {
        let mut s = Snapshot { three_d: true, dimension: 3, ..Default::default() };
        let n = (r0 / h).ceil() as usize;
        let m = (h0 / h).round() as usize;
        for i in 0..n {
            for j in 0..n {
                for k in 0..m {
                    let (x, y, z) = ((i as f64 + 0.5) * h, (j as f64 + 0.5) * h, (k as f64 + 0.5) * h);
                    if x.hypot(y) < r0 {
                        s.x.push([x, z]);
                        s.depth.push(y);
                    }
                }
            }
        }
        s
    }

    #[test]
    fn the_profile_of_a_cylinder_is_flat_to_its_radius() {
        let (r0, h0, h) = (0.1, 0.06, 0.005);
        let s = quarter_cylinder(r0, h0, h);
        let prof = radial_profile(&s, [0.0, 0.0], 0.01, None);
        // Every ring inside r0 is full height: the top point centres at h0 − h/2.
        assert_eq!(prof.len(), 10, "{prof:?}");
        assert!(prof.iter().all(|&(_, z)| (z - (h0 - h / 2.0)).abs() < 1e-12), "{prof:?}");
        assert!(prof.iter().all(|&(r, _)| r < r0));
        // Each of three sectors of the quarter sees the same flat top.
        let (t0, t1) = azimuth_range(&s, [0.0, 0.0]);
        assert!((t0 - 0.0).abs() < 1e-12 && (t1 - PI / 2.0).abs() < 1e-12, "{t0} {t1}");
        for k in 0..3 {
            let w = (t1 - t0) / 3.0;
            let p = radial_profile(&s, [0.0, 0.0], 0.01, Some((t0 + k as f64 * w, t0 + (k + 1) as f64 * w)));
            assert!(p.len() >= 9 && p.iter().all(|&(_, z)| (z - (h0 - h / 2.0)).abs() < 1e-12), "sector {k}: {p:?}");
        }
        // Moved off the axis, the rings count from the new axis.
        assert!(radial_profile(&s, [-1.0, 0.0], 0.01, None).iter().all(|&(r, _)| r > 0.99));
        // The top view colours by height.
        let top = top_view(&s);
        assert_eq!(top.fields["height"].len(), s.x.len());
        assert!(top.fields["height"].windows(2).all(|w| w[0] <= w[1]), "not drawn from the lowest up");
        let k = s.x.iter().position(|p| p[1] == top.fields["height"][0]).unwrap();
        assert_eq!(top.x[0], [s.x[k][0], s.depth[k]]);
    }
}
