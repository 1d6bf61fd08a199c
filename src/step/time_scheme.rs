//! Newmark / Bossak time integration on the grid nodes (docs/theory.md §1.4).
//!
//! With the nodal displacement increment Δu as unknown, and v_n, a_n projected from the points:
//!
//! ```text
//!   a_{n+1} = (Δu − Δt v_n − Δt² (½ − β) a_n) / (β Δt²) = c₀ (Δu − Δt v_n) − c₁ a_n
//!   v_{n+1} = v_n + Δt ((1 − γ) a_n + γ a_{n+1})
//!   inertia = M [(1 − α_m) a_{n+1} + α_m a_n],   ∂inertia/∂Δu = M (1 − α_m) c₀
//! ```
//!
//! with c₀ = 1/(β Δt²), c₁ = (½ − β)/β and the lumped nodal mass M. Newmark: β = ¼, γ = ½,
//! α_m = 0 (trapezoidal, energy conserving for linear systems). Bossak: β = (1 − α_m)²/4,
//! γ = ½ − α_m, unconditionally stable and second order for −⅓ ≤ α_m ≤ 0, with spectral radius
//! at infinite frequency (1 + α_m)/(1 − α_m).

use super::settings::TimeScheme;

#[derive(Clone, Copy, Debug)]
pub struct Integrator {
    pub dt: f64,
    pub beta: f64,
    pub gamma: f64,
    pub alpha_m: f64,
    pub dynamic: bool,
    c0: f64,
    c1: f64,
}

impl Integrator {
    pub fn new(scheme: TimeScheme, dt: f64) -> Self {
        let (beta, gamma, alpha_m, dynamic) = match scheme {
            TimeScheme::Newmark => (0.25, 0.5, 0.0, true),
            TimeScheme::Bossak { alpha_m } => (0.25 * (1.0 - alpha_m).powi(2), 0.5 - alpha_m, alpha_m, true),
            TimeScheme::QuasiStatic => (0.25, 0.5, 0.0, false),
        };
        Self { dt, beta, gamma, alpha_m, dynamic, c0: 1.0 / (beta * dt * dt), c1: (0.5 - beta) / beta }
    }

    /// Constant-acceleration predictor for Δu (so that a_{n+1} = a_n initially).
    #[inline]
    pub fn predictor(&self, v: f64, a: f64) -> f64 {
        if self.dynamic { self.dt * v + 0.5 * self.dt * self.dt * a } else { 0.0 }
    }

    #[inline]
    pub fn acceleration(&self, du: f64, v: f64, a: f64) -> f64 {
        if self.dynamic { self.c0 * (du - self.dt * v) - self.c1 * a } else { 0.0 }
    }

    /// Inertia force of a nodal mass m.
    #[inline]
    pub fn inertia(&self, m: f64, du: f64, v: f64, a: f64) -> f64 {
        if self.dynamic { m * ((1.0 - self.alpha_m) * self.acceleration(du, v, a) + self.alpha_m * a) } else { 0.0 }
    }

    /// ∂inertia/∂Δu.
    #[inline]
    pub fn inertia_stiffness(&self, m: f64) -> f64 {
        if self.dynamic { m * (1.0 - self.alpha_m) * self.c0 } else { 0.0 }
    }

    /// The velocity at the end of the step reached by the increment `du`, and ∂v/∂Δu: Newmark's
    /// v_{n+1} in a dynamic run, Δu/Δt (the pseudo-velocity) in a quasi-static one.
    #[inline]
    pub fn end_velocity(&self, du: f64, v: f64, a: f64) -> (f64, f64) {
        if self.dynamic {
            (self.velocity(v, a, self.acceleration(du, v, a)), self.gamma * self.dt * self.c0)
        } else {
            (du / self.dt, 1.0 / self.dt)
        }
    }

    /// Local truncation error of the displacement update, (β − ⅙) Δt² (a_{n+1} − a_n) (see
    /// [`crate::simulation::step_size`]); zero in a quasi-static step.
    #[inline]
    pub fn local_error(&self, a_old: f64, a_new: f64) -> f64 {
        if self.dynamic { (self.beta - 1.0 / 6.0) * self.dt * self.dt * (a_new - a_old) } else { 0.0 }
    }

    #[inline]
    pub fn velocity(&self, v: f64, a_old: f64, a_new: f64) -> f64 {
        if self.dynamic { v + self.dt * ((1.0 - self.gamma) * a_old + self.gamma * a_new) } else { 0.0 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A single undamped oscillator m ü + k u = 0 integrated with the scheme's formulas.
    fn oscillate(scheme: TimeScheme, steps: usize, dt: f64) -> (f64, f64) {
        let (m, k) = (1.0, 4.0 * std::f64::consts::PI.powi(2)); // period 1
        let it = Integrator::new(scheme, dt);
        let (mut u, mut v, mut a) = (1.0f64, 0.0f64, -k);
        for _ in 0..steps {
            // Solve inertia(du) + k (u + du) = 0 (linear, one Newton step is exact).
            let r0 = it.inertia(m, 0.0, v, a) + k * u;
            let du = -r0 / (it.inertia_stiffness(m) + k);
            let a_new = it.acceleration(du, v, a);
            v = it.velocity(v, a, a_new);
            a = a_new;
            u += du;
        }
        (u, 0.5 * m * v * v + 0.5 * k * u * u)
    }

    #[test]
    fn newmark_conserves_the_energy_of_a_linear_oscillator() {
        let e0 = 0.5 * 4.0 * std::f64::consts::PI.powi(2);
        let (_, e) = oscillate(TimeScheme::Newmark, 1000, 0.01);
        assert!((e - e0).abs() < 1e-10 * e0);
    }

    #[test]
    fn the_local_error_estimate_predicts_the_error_of_a_step() {
        // One step of the oscillator u = sin ωt from (u, v) = (0, ω), where u⃛ = −ω³ ≠ 0: the
        // estimate (β − ⅙) Δt² Δa against the step's true error u_h − sin ωΔt, for two steps. Both are O(Δt³) (ratio 8 when Δt
        // halves) and agree to O(Δt): within 5% at ωΔt ≤ 0.1.
        let (m, k) = (1.0, 4.0 * std::f64::consts::PI.powi(2));
        let w = k.sqrt();
        for scheme in [TimeScheme::Newmark, TimeScheme::Bossak { alpha_m: -0.1 }] {
            let mut errors = Vec::new();
            for dt in [0.1 / w, 0.05 / w] {
                let it = Integrator::new(scheme, dt);
                let (u, v, a) = (0.0f64, w, 0.0f64);
                let r0 = it.inertia(m, 0.0, v, a) + k * u;
                let du = -r0 / (it.inertia_stiffness(m) + k);
                let a_new = it.acceleration(du, v, a);
                let truth = u + du - (w * dt).sin();
                let estimate = it.local_error(a, a_new);
                errors.push(truth);
                if scheme == TimeScheme::Newmark {
                    assert!((estimate / truth - 1.0).abs() < 0.05, "{estimate} vs {truth}");
                } else {
                    // Bossak's displacement error has the same order; its estimate is within 2×.
                    assert!(
                        estimate.signum() == truth.signum() && (estimate / truth).abs().ln().abs() < 2f64.ln(),
                        "{estimate} vs {truth}"
                    );
                }
            }
            let order = (errors[0] / errors[1]).log2();
            assert!(order > 1.9, "{scheme:?}: order {order}");
        }
    }

    #[test]
    fn bossak_damps_high_frequencies() {
        // Δt = 10 periods: trapezoidal keeps the amplitude, Bossak α_m = −0.3 damps it by
        // ρ∞ = 0.7/1.3 per step.
        let (_, e_newmark) = oscillate(TimeScheme::Newmark, 20, 10.0);
        let (_, e_bossak) = oscillate(TimeScheme::Bossak { alpha_m: -0.3 }, 20, 10.0);
        let e0 = 0.5 * 4.0 * std::f64::consts::PI.powi(2);
        assert!((e_newmark - e0).abs() < 1e-8 * e0);
        assert!(e_bossak < 1e-6 * e0, "{e_bossak}");
    }
}
