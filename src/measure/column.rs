//! Granular-column observables: runout fronts, heights, the free surface at the original upper
//! corners, and rest.
//!
//! Definitions (every quantity from the material points, per output step):
//! - **thickness profile**: the points are binned in x (bins of half a grid cell); the local
//!   thickness of a bin is its mass / (ρ₀ × bin width) — the height the material would have at
//!   its reference density, insensitive to scattered points;
//! - **front** (right or left): starting from the column's initial edge, the outermost bin edge
//!   reached through bins of thickness ≥ `t_min` = 1% of h₀ without a gap — a toe thinner than
//!   1.5 mm (for h₀ = 0.15 m) or material detached ahead of it does not count;
//! - **maximum height**: the highest point above the base;
//! - **corner height**: the top of the material (highest point) in the bin just inside each
//!   original upper corner (the bin ending at a right corner, starting at a left one) — the seed's
//!   locking signature: a corner that survives keeps its height there; it falls as the corner is
//!   eroded (0 when no material is left there);
//! - **rest**: the grid's kinetic energy Σ ½ m_I |v_I|² (the resolved motion; the points can keep
//!   velocity the grid does not see, see [`crate::step::g2p`]) has fallen below `rest_fraction` ×
//!   the potential energy released
//!   so far, at two consecutive snapshots, once a front has moved by more than 5% of l₀ (so the
//!   turning points of the initial elastic settlement, where the kinetic energy passes through
//!   zero, are not taken for rest).

use crate::particles::Particles;

/// The geometry a column's measurements refer to.
#[derive(Clone, Debug, PartialEq)]
pub struct ColumnGeometry {
    /// Initial left and right edges (None: that side is a wall).
    pub left_edge: Option<f64>,
    pub right_edge: Option<f64>,
    /// Abscissae of the original upper corners.
    pub corners: Vec<f64>,
    /// Base level.
    pub base: f64,
    /// h₀: the initial height.
    pub height: f64,
    /// l₀: the reference length (half-width of a free column, length of a wall column).
    pub length: f64,
    /// Reference density ρ₀ for the thickness profile.
    pub density: f64,
    /// Bin width (half the grid cell).
    pub bin: f64,
    /// Stop when kinetic energy < rest_fraction × released potential energy (0: never).
    pub rest_fraction: f64,
}

/// Measurements at one instant.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ColumnState {
    pub front_right: Option<f64>,
    pub front_left: Option<f64>,
    pub max_height: f64,
    pub corner_heights: Vec<f64>,
}

impl ColumnGeometry {
    /// Relative runout (L_f − l₀)/l₀ of a front measured from its initial edge.
    pub fn runout(&self, front: f64, edge: f64) -> f64 {
        (front - edge).abs() / self.length
    }

    pub fn measure(&self, p: &Particles) -> ColumnState {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for x in &p.x {
            lo = lo.min(x[0]);
            hi = hi.max(x[0]);
        }
        if !lo.is_finite() {
            return ColumnState::default();
        }
        // Bins aligned on the origin of x.
        let first = (lo / self.bin).floor() as i64 - 1;
        let last = (hi / self.bin).floor() as i64 + 1;
        let nb = (last - first + 1) as usize;
        let mut mass = vec![0.0; nb];
        let mut top = vec![f64::NEG_INFINITY; nb];
        let bin_of = |x: f64| ((x / self.bin).floor() as i64 - first) as usize;
        let mut max_height = 0.0f64;
        for i in 0..p.len() {
            let b = bin_of(p.x[i][0]);
            mass[b] += p.mass[i];
            top[b] = top[b].max(p.x[i][1]);
            max_height = max_height.max(p.x[i][1] - self.base);
        }
        let t_min = 0.01 * self.height;
        let thick = |b: usize| mass[b] / (self.density * self.bin) >= t_min;
        let edge_x = |b: usize| (b as i64 + first) as f64 * self.bin;
        let walk = |start: f64, dir: i64| -> Option<f64> {
            let mut b = bin_of(start.clamp(lo, hi)) as i64;
            // Move inward to the first thick bin, then outward while bins stay thick.
            let mut guard = 0;
            while (b < 0 || b >= nb as i64 || !thick(b as usize)) && guard < 8 {
                b -= dir;
                guard += 1;
            }
            if b < 0 || b >= nb as i64 || !thick(b as usize) {
                return None;
            }
            while b + dir >= 0 && b + dir < nb as i64 && thick((b + dir) as usize) {
                b += dir;
            }
            Some(if dir > 0 { edge_x(b as usize + 1) } else { edge_x(b as usize) })
        };
        let centre = match (self.left_edge, self.right_edge) {
            (Some(l), Some(r)) => 0.5 * (l + r),
            (None, Some(r)) => r - self.length,
            (Some(l), None) => l + self.length,
            (None, None) => 0.0,
        };
        let corner_heights = self
            .corners
            .iter()
            .map(|&c| {
                let c = if c >= centre { c - 0.5 * self.bin } else { c + 0.5 * self.bin };
                if c < lo || c > hi {
                    return 0.0;
                }
                let t = top[bin_of(c)];
                if t.is_finite() { (t - self.base).max(0.0) } else { 0.0 }
            })
            .collect();
        ColumnState {
            front_right: self.right_edge.and_then(|e| walk(e, 1)),
            front_left: self.left_edge.and_then(|e| walk(e, -1)),
            max_height,
            corner_heights,
        }
    }

    /// Whether the flow is quiet at this instant (see the module notes; the caller asks for two
    /// quiet snapshots in a row).
    pub fn quiet(&self, state: &ColumnState, kinetic: f64, released: f64) -> bool {
        let moved = |f: Option<f64>, e: Option<f64>| f.zip(e).is_some_and(|(f, e)| (f - e).abs() > 0.05 * self.length);
        let started = moved(state.front_right, self.right_edge) || moved(state.front_left, self.left_edge);
        self.rest_fraction > 0.0 && started && released > 0.0 && kinetic < self.rest_fraction * released
    }
}

/// Mirror asymmetry of the thickness profile about x = `centre`: ∫|t(x) − t(2c − x)| dx / ∫ t dx
/// (0 for a symmetric deposit).
pub fn asymmetry(p: &Particles, centre: f64, bin: f64) -> f64 {
    let mut left = std::collections::BTreeMap::<i64, f64>::new();
    let mut right = std::collections::BTreeMap::<i64, f64>::new();
    let mut total = 0.0;
    for i in 0..p.len() {
        let d = p.x[i][0] - centre;
        let k = (d.abs() / bin).floor() as i64;
        let side = if d < 0.0 { &mut left } else { &mut right };
        *side.entry(k).or_insert(0.0) += p.mass[i];
        total += p.mass[i];
    }
    let keys: std::collections::BTreeSet<i64> = left.keys().chain(right.keys()).cloned().collect();
    let diff: f64 = keys.iter().map(|k| (left.get(k).unwrap_or(&0.0) - right.get(k).unwrap_or(&0.0)).abs()).sum();
    diff / total
}

#[cfg(test)]
mod tests {
    use super::*;

    fn strip(x0: f64, x1: f64, height: f64, n: usize) -> Particles {
        let mut p = Particles::default();
        for i in 0..n {
            for j in 0..(n / 4) {
                let x = x0 + (x1 - x0) * (i as f64 + 0.5) / n as f64;
                let y = height * (j as f64 + 0.5) / (n / 4) as f64;
                p.push([x, y], (x1 - x0) / n as f64 * height / (n / 4) as f64, 1000.0, [0.0, 0.0], 0, 0);
            }
        }
        p
    }

    #[test]
    fn fronts_heights_and_corners_of_a_rectangle() {
        let geo = ColumnGeometry {
            left_edge: Some(-0.1),
            right_edge: Some(0.1),
            corners: vec![-0.2, 0.0, 0.3],
            base: 0.0,
            height: 0.15,
            length: 0.1,
            density: 1000.0,
            bin: 0.002,
            rest_fraction: 1e-3,
        };
        let mut p = strip(-0.2, 0.25, 0.05, 400);
        // A detached clump far ahead must not move the front.
        p.push([0.4, 0.01], 1e-4, 1000.0, [0.0, 0.0], 0, 0);
        let m = geo.measure(&p);
        assert!((m.front_right.unwrap() - 0.25).abs() <= 0.002 + 1e-12, "{:?}", m.front_right);
        assert!((m.front_left.unwrap() + 0.2).abs() <= 0.002 + 1e-12, "{:?}", m.front_left);
        assert!((m.max_height - 0.05).abs() < 0.002);
        assert!((m.corner_heights[0] - 0.05).abs() < 0.002, "the corner at the very edge is sampled inside");
        assert!((m.corner_heights[1] - 0.05).abs() < 0.002 && m.corner_heights[2] == 0.0);
        assert!((geo.runout(0.28, 0.1) - 1.8).abs() < 1e-12);
        assert!(asymmetry(&strip(-0.2, 0.2, 0.05, 400), 0.0, 0.004) < 1e-9);
        assert!(asymmetry(&p, 0.0, 0.004) > 0.05);
        assert!(geo.quiet(&m, 1e-4, 1.0) && !geo.quiet(&m, 1e-2, 1.0) && !geo.quiet(&m, 0.0, 0.0));
        let still = geo.measure(&strip(-0.1, 0.1, 0.15, 200));
        assert!(!geo.quiet(&still, 0.0, 1.0), "an unmoved column is not at rest, it has not started");
    }
}
