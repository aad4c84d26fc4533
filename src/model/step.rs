//! Stepping: `step_to` with its stall guard, and the run to periodic steady state.

use super::{ModelError, PumpModel, StepOutputs};
use crate::mechanics::micromotion::lagged;
use crate::solver::SolverError;
use serde::Serialize;
use std::f64::consts::TAU;

/// Internal steps over which [`PumpModel::step_to`] checks that the integration advances.
pub const STALL_WINDOW_STEPS: u32 = 100_000;

/// Smallest mean internal step over such a window \[s\]: a run below it has stalled. Normal
/// runs take 1e-6 s (20000 rev/min) to 1e-4 s per step; a stalled one took 1e-12 s.
pub const STALL_MEAN_STEP: f64 = 1e-10;

impl PumpModel {
    /// Integrate to `t_end`. On error the model stays at the last accepted internal step
    /// (its time is the last successful time) and the error carries the failure time.
    pub fn step_to(&mut self, t_end: f64) -> Result<&StepOutputs, ModelError> {
        let t_start = self.time();
        if !t_end.is_finite() || t_end < t_start {
            return Err(SolverError::BackwardStep {
                time: t_start,
                target: t_end,
            }
            .into());
        }
        // Every interval starts from a solver rebuilt from its BDF state, as a restored one
        // does: taking a state then changes nothing, and restoring one replays exactly.
        self.integrator.begin_interval()?;
        self.integrator.solution_into(&mut self.y);
        let q0 = self.q0;
        self.step_start = [self.y[q0], self.y[q0 + 1]];
        let completed_before = self.tracker.completed;
        let mut prev_t = t_start;
        let mut prev_phi = self.y[0];
        // No input may make a call hang: a run whose internal steps stop
        // advancing the time is refused within a bounded amount of work.
        let mut window = (0u32, t_start);
        loop {
            let (t, reached) = self.integrator.step_towards(t_end)?;
            window.0 += 1;
            if window.0 == STALL_WINDOW_STEPS {
                if t - window.1 < STALL_WINDOW_STEPS as f64 * STALL_MEAN_STEP {
                    return Err(SolverError::StepFailed {
                        time: t,
                        reason: format!(
                            "the integration makes no progress: {STALL_WINDOW_STEPS} internal \
                             steps advanced the time by only {:.3e} s",
                            t - window.1
                        ),
                    }
                    .into());
                }
                window = (0, t);
            }
            if t > prev_t {
                self.integrator.solution_into(&mut self.y);
                self.after_step(prev_t, prev_phi, t)?;
                prev_t = t;
                prev_phi = self.y[0];
            }
            if reached {
                break;
            }
        }
        self.integrator.solution_into(&mut self.y);
        if self.follow_loads && self.tracker.completed > completed_before {
            // Converged micromotion in a running co-simulation: the centres follow the last
            // revolution's target with a first-order lag of one revolution (time constant =
            // that revolution's duration), updated at this communication point.
            if let (Some(target), Some(rev)) = (self.target_offsets()?, self.last.as_ref()) {
                let revs = (self.tracker.completed - completed_before) as f64;
                let next = lagged(
                    self.network.centre_offsets,
                    target,
                    revs * rev.duration,
                    rev.duration,
                );
                self.set_centre_offsets(next)?;
            }
        }
        let mut out = self.instantaneous_outputs();
        let h = self.time() - t_start;
        if h > 0.0 {
            out.delivery_flow_avg = (self.y[q0] - self.step_start[0]) / h;
            out.suction_flow_avg = (self.y[q0 + 1] - self.step_start[1]) / h;
        }
        let finite = [
            out.delivery_flow,
            out.suction_flow,
            out.delivery_flow_avg,
            out.torque,
        ]
        .iter()
        .all(|v| v.is_finite())
            && self.y.iter().all(|v| v.is_finite());
        if !finite {
            return Err(SolverError::NonFinite { time: self.time() }.into());
        }
        self.outputs = out;
        Ok(&self.outputs)
    }

    /// Run whole revolutions until the mean delivery flow of two consecutive revolutions
    /// differs by less than `tolerance` (relative), or `max_revolutions` are done.
    pub fn run_to_periodic_steady_state(
        &mut self,
        max_revolutions: u64,
        tolerance: f64,
    ) -> Result<SteadyState, ModelError> {
        self.run_to_periodic_steady_state_with(max_revolutions, tolerance, |_, _| {})
    }

    /// [`PumpModel::run_to_periodic_steady_state`], calling `on_revolution(done, mean
    /// delivery flow)` after each completed revolution (progress of the CLI).
    pub fn run_to_periodic_steady_state_with(
        &mut self,
        max_revolutions: u64,
        tolerance: f64,
        mut on_revolution: impl FnMut(u64, f64),
    ) -> Result<SteadyState, ModelError> {
        let omega = self.inputs().omega;
        if omega <= 0.0 {
            return Err(ModelError::InvalidInput {
                name: "shaft.w",
                value: omega,
                allowed: "a periodic steady state needs a positive shaft speed",
            });
        }
        let period = TAU / omega;
        let mut previous: Option<f64> = None;
        let mut converged = false;
        let start_rev = self.tracker.completed;
        while self.tracker.completed - start_rev < max_revolutions {
            let target_rev = self.tracker.completed + 1;
            while self.tracker.completed < target_rev {
                let t = self.time() + period / 8.0;
                self.step_to(t)?;
            }
            let q = self
                .last
                .as_ref()
                .map(|r| r.mean_delivery_flow)
                .unwrap_or(0.0);
            on_revolution(self.tracker.completed - start_rev, q);
            if let Some(prev) = previous {
                if ((q - prev) / q).abs() < tolerance {
                    converged = true;
                    break;
                }
            }
            previous = Some(q);
        }
        Ok(SteadyState {
            revolutions: self.tracker.completed - start_rev,
            converged,
        })
    }
}

/// How a run to periodic steady state ended.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SteadyState {
    pub revolutions: u64,
    pub converged: bool,
}
