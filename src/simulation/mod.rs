//! A simulation in time: the model, the particles, the stepper and the clock, with step-size
//! control. A step that fails to converge (or inverts an element, or whose linear solve fails) is
//! discarded and retried at half the time step, up to `max_step_cuts` times in a row. With a
//! fixed Δt the step never goes below Δt / 2^max_step_cuts and grows back (×2) towards the
//! requested Δt after four successful steps; with an adaptive one ([`step_size`]) the error
//! estimate, the points' travel and Newton's effort choose every step within its bounds. A step
//! that still fails stops the run with the step, time, Δt and reason, leaving the last converged
//! state intact. Every attempt is logged ([`StepRecord`]).

pub mod step_size;

pub use step_size::{Adaptive, Reason};

use crate::model::Model;
use crate::particles::Particles;
use crate::step::{PhaseTimes, StepError, StepReport, StepSettings, Stepper, StepperState};

/// Cumulative statistics of a run.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RunStats {
    pub newton_iterations: u64,
    pub step_cuts: u64,
    /// Converged steps rejected by the error control (adaptive Δt).
    pub rejected_steps: u64,
    pub max_unknowns: usize,
    pub times: PhaseTimes,
    /// ‖r‖/F of the last converged step.
    pub last_residual: f64,
    /// Length of the last step taken (s): shorter than the current Δt when it landed on an
    /// output time.
    pub last_step: f64,
}

#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error("step {step} at t = {time:.6e} s (dt = {dt:.3e} s) failed: {error}")]
    StepFailed { step: u64, time: f64, dt: f64, error: StepError },
}

/// The step-size control of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepControl {
    /// The requested time step (s); with `adaptive`, the first step.
    pub dt: f64,
    /// Halvings of a failed step in a row before the run stops.
    pub max_step_cuts: usize,
    /// Adaptive steps with error control (None: a fixed Δt).
    pub adaptive: Option<Adaptive>,
}

impl StepControl {
    pub fn fixed(dt: f64, max_step_cuts: usize) -> Self {
        Self { dt, max_step_cuts, adaptive: None }
    }

    /// The longest step the control may take.
    pub fn max_dt(&self) -> f64 {
        self.adaptive.map_or(self.dt, |a| a.max)
    }
}

/// One attempt at a step (a row of `steps.csv`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepRecord {
    /// Steps completed before the attempt.
    pub step: u64,
    /// Its start time (s).
    pub time: f64,
    pub dt: f64,
    pub accepted: bool,
    /// Newton iterations (0 for a failed solve).
    pub iterations: usize,
    /// RMS local error estimate (m; NaN for a failed solve and where the error is not controlled).
    pub local_error: f64,
    /// Longest point travel in cells (NaN unless accepted).
    pub travel: f64,
    /// The step size after this attempt, and why.
    pub next_dt: f64,
    pub reason: Reason,
}

/// Where a simulation stands, as observers see it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Status {
    pub time: f64,
    pub steps: u64,
    /// Current time step.
    pub dt: f64,
}

/// Everything a simulation carries from one step to the next besides the model and the
/// particles: the clock, the step-size control's memory, the statistics and the stepper's
/// state. With the particles it is the whole state (a checkpoint).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SimulationState {
    pub time: f64,
    pub steps: u64,
    pub dt: f64,
    /// Successful steps since the last cut or growth of Δt.
    pub good_steps: u64,
    pub stats: RunStats,
    pub stepper: StepperState,
}

/// A model and its particles advancing in time, in D dimensions.
pub struct Simulation<const D: usize> {
    pub model: Model<D>,
    pub particles: Particles<D>,
    pub stepper: Stepper<D>,
    pub control: StepControl,
    pub time: f64,
    pub steps: u64,
    /// Current time step (the requested one unless cut).
    pub dt: f64,
    pub stats: RunStats,
    good_steps: usize,
    /// Every attempt so far (for `steps.csv`).
    pub log: Vec<StepRecord>,
    /// The cell size h (m) the travel is measured in.
    cell: f64,
}

/// What the caller hears about while advancing.
pub trait StepObserver {
    fn step_done(&mut self, _at: &Status, _report: &StepReport) {}
    fn step_cut(&mut self, _at: &Status, _dt: f64, _error: &StepError) {}
}

impl StepObserver for () {}

impl<const D: usize> Simulation<D> {
    pub fn new(model: Model<D>, particles: Particles<D>, settings: StepSettings, control: StepControl) -> Self {
        let cell = model.mesh.characteristic_size();
        Self {
            cell,
            log: Vec::new(),
            model,
            particles,
            stepper: Stepper::new(settings),
            control,
            time: 0.0,
            steps: 0,
            dt: control.dt,
            stats: RunStats::default(),
            good_steps: 0,
        }
    }

    pub fn state(&self) -> SimulationState {
        SimulationState {
            time: self.time,
            steps: self.steps,
            dt: self.dt,
            good_steps: self.good_steps as u64,
            stats: self.stats,
            stepper: self.stepper.state(),
        }
    }

    /// Continue from `state` (the particles are restored by the caller).
    pub fn restore(&mut self, state: SimulationState) -> Result<(), String> {
        if !(state.time.is_finite() && state.time >= 0.0) {
            return Err(format!("holds the time {}", state.time));
        }
        let max = self.control.max_dt();
        if !(state.dt.is_finite() && state.dt > 0.0 && state.dt <= max * (1.0 + 1e-12)) {
            return Err(format!("holds the time step {} (the case allows at most {max})", state.dt));
        }
        // The last step started one step length before the clock.
        self.stepper.restore(&self.model, state.stepper, state.time - state.stats.last_step)?;
        self.time = state.time;
        self.steps = state.steps;
        self.dt = state.dt;
        self.good_steps = state.good_steps as usize;
        self.stats = state.stats;
        Ok(())
    }

    pub fn status(&self) -> Status {
        Status { time: self.time, steps: self.steps, dt: self.dt }
    }

    /// Advance exactly to `target` (steps are shortened to land on it).
    pub fn advance_to(&mut self, target: f64, obs: &mut dyn StepObserver) -> Result<(), RunError> {
        self.advance(target, f64::INFINITY, obs)
    }

    /// Advance towards `target` as [`Simulation::advance_to`] does, but stop after the first
    /// step that reaches `halt` (never shortened for it: the steps are those of the run that
    /// does not halt, so a run continued from there is the same run).
    pub fn advance(&mut self, target: f64, halt: f64, obs: &mut dyn StepObserver) -> Result<(), RunError> {
        let mut cuts = 0;
        while target - self.time > 1e-9 * self.dt && halt - self.time > 1e-9 * self.dt {
            let remaining = target - self.time;
            let adaptive = self.control.adaptive;
            let dt = match adaptive {
                // Two equal steps rather than a full one and a sliver to land on the output time.
                Some(_) if remaining > self.dt * (1.0 + 1e-3) && remaining < 2.0 * self.dt => 0.5 * remaining,
                _ => step_size(remaining, self.dt),
            };
            // The smallest step allowed is accepted whatever its error.
            self.stepper.error_tolerance = match adaptive {
                Some(a) if dt > a.min * (1.0 + 1e-9) => Some(a.error_tolerance()),
                _ => None,
            };
            self.stepper.newton_share = adaptive.map_or(0.0, |a| a.newton_share);
            let start = self.time;
            let mut record = StepRecord {
                step: self.steps,
                time: start,
                dt,
                accepted: false,
                iterations: 0,
                local_error: f64::NAN,
                travel: f64::NAN,
                next_dt: dt,
                reason: Reason::Fixed,
            };
            match self.stepper.step(&self.model, &mut self.particles, self.time, dt) {
                Ok(report) => {
                    self.time = if dt == remaining { target } else { self.time + dt };
                    self.steps += 1;
                    self.stats.newton_iterations += report.newton.iterations as u64;
                    self.stats.max_unknowns = self.stats.max_unknowns.max(report.unknowns);
                    self.stats.times += report.times;
                    self.stats.last_residual = *report.newton.residuals.last().unwrap_or(&0.0);
                    self.stats.last_step = dt;
                    cuts = 0;
                    let (next, reason) = match adaptive {
                        Some(a) => a.next(
                            self.dt,
                            &step_size::Outcome {
                                dt,
                                error: report.local_error,
                                increment: report.increment,
                                travel: report.travel,
                                plastic: report.plastic,
                                iterations: report.newton.iterations,
                                max_iterations: self.stepper.settings.max_iterations,
                            },
                        ),
                        None => {
                            self.good_steps += 1;
                            if self.dt < self.control.dt && self.good_steps >= 4 {
                                self.good_steps = 0;
                                ((2.0 * self.dt).min(self.control.dt), Reason::Growth)
                            } else {
                                (self.dt, Reason::Fixed)
                            }
                        }
                    };
                    self.dt = next;
                    record = StepRecord {
                        accepted: true,
                        iterations: report.newton.iterations,
                        local_error: report.local_error,
                        travel: report.travel / self.cell,
                        next_dt: next,
                        reason,
                        ..record
                    };
                    self.log.push(record);
                    obs.step_done(&self.status(), &report);
                }
                Err(StepError::Inaccurate { error, increment, iterations, .. }) if adaptive.is_some() => {
                    let a = adaptive.unwrap();
                    let o = step_size::Outcome { dt, error, increment, travel: 0.0, plastic: 0.0, iterations, max_iterations: 0 };
                    let (next, reason) = a.after_rejection(&o);
                    self.stats.rejected_steps += 1;
                    self.dt = next;
                    self.log.push(StepRecord { iterations, local_error: error, next_dt: next, reason, ..record });
                }
                Err(error) => {
                    // Never below the smallest step allowed, however many cuts succeeded before.
                    let dt_min = match adaptive {
                        Some(a) => a.min,
                        None => self.control.dt / 2f64.powi(self.control.max_step_cuts as i32),
                    };
                    if error.is_recoverable() && cuts < self.control.max_step_cuts && 0.5 * dt >= dt_min * (1.0 - 1e-9) {
                        cuts += 1;
                        self.stats.step_cuts += 1;
                        self.good_steps = 0;
                        self.dt = dt * 0.5;
                        self.log.push(StepRecord { next_dt: self.dt, reason: Reason::Cut, ..record });
                        obs.step_cut(&self.status(), self.dt, &error);
                    } else {
                        self.log.push(StepRecord { reason: Reason::Cut, ..record });
                        return Err(RunError::StepFailed { step: self.steps + 1, time: self.time, dt, error });
                    }
                }
            }
        }
        if target - self.time <= 1e-9 * self.dt {
            self.time = self.time.max(target);
        }
        Ok(())
    }
}

/// The next step towards an output time `remaining` ahead, at the current step `dt`: `dt`, or
/// the whole remainder when it is at most 0.1% longer than `dt`. Summing steps accumulates
/// round-off in the clock (≈ 1e-13 s over a few hundred steps near t = 0.5 s); without the
/// 0.1% allowance that residue became a step of 1e-14 s, whose inertia term M/(β Δt²) swamps
/// the residual in round-off, so Newton could not converge and cutting the step made it worse.
pub fn step_size(remaining: f64, dt: f64) -> f64 {
    if remaining <= dt * (1.0 + 1e-3) { remaining } else { dt }
}

#[cfg(test)]
mod tests {
    use super::step_size;

    #[test]
    fn no_sliver_step_before_an_output_time() {
        // The interval [0.496, 0.504] at Δt = 1e-5 s that once ended in a 1.4e-14 s step.
        for (t0, t1, dt) in [(0.496, 0.504, 1e-5), (0.0, 0.066, 1e-5), (0.3, 0.304125, 1e-5), (1.0, 1.7, 0.1)] {
            let (mut t, mut steps, mut smallest) = (t0, 0, f64::INFINITY);
            while t1 - t > 1e-9 * dt {
                let remaining = t1 - t;
                let h = step_size(remaining, dt);
                smallest = smallest.min(h);
                t = if h == remaining { t1 } else { t + h };
                steps += 1;
            }
            let expect = ((t1 - t0) / dt - 1e-6).ceil() as usize;
            assert_eq!(steps, expect, "[{t0}, {t1}] dt {dt}");
            // Only a genuine fraction of Δt (the half step of 412.5 Δt intervals) may be shorter.
            let fraction = (t1 - t0) / dt - ((t1 - t0) / dt).floor();
            let floor = if fraction < 1e-6 { dt * (1.0 - 1e-3) } else { dt * fraction.clamp(1e-3, 1.0) * (1.0 - 1e-6) };
            assert!(smallest >= floor, "[{t0}, {t1}]: {smallest}");
        }
    }
}
