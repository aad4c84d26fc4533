//! Saved states: in memory (exact) and serialized (JSON, checked before it is installed).

use super::inputs::{InputRamp, TemperatureRamp};
use super::revolution::{RevolutionStats, RevolutionTrace, RevolutionTracker};
use super::{lock, ModelError, OutletTlm, PumpModel, StepOutputs};
use crate::config::{number, readable};
use crate::solver::{Checkpoint, PortableState};
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// A saved model state (in memory, exact).
#[derive(Clone)]
pub struct PumpState {
    checkpoint: Checkpoint,
    rest: Bookkeeping,
}

/// Everything of a saved state besides the solver's: the same for the in-memory and the
/// serialized forms.
#[derive(Clone, Serialize, Deserialize)]
struct Bookkeeping {
    ramp: InputRamp,
    tlm: Option<OutletTlm>,
    tracker: RevolutionTracker,
    last: Option<RevolutionStats>,
    last_trace: RevolutionTrace,
    outputs: StepOutputs,
    step_start: [f64; 2],
    #[serde(default)]
    centre_offsets: [[f64; 2]; 2],
    /// The fluid temperature over the step (None in a state of a model without it: the
    /// temperature stays the model's).
    #[serde(default)]
    temperature: Option<TemperatureRamp>,
}

/// Format of [`PortablePumpState`]: 2 holds the whole BDF state (1 held only its solution).
const STATE_VERSION: u32 = 2;

#[derive(Serialize, Deserialize)]
struct PortablePumpState {
    version: u32,
    nstates: usize,
    solver: PortableState,
    rest: Bookkeeping,
}

impl PumpModel {
    /// The model's part of a saved state (the solver's is taken apart).
    fn bookkeeping(&self) -> Bookkeeping {
        // One lock for both: a guard lives to the end of its statement, and the mutex is not
        // re-entrant.
        let (ramp, tlm, temperature) = {
            let s = lock(&self.shared);
            (s.ramp, s.tlm, s.temperature)
        };
        Bookkeeping {
            ramp,
            tlm,
            tracker: self.tracker.clone(),
            last: self.last.clone(),
            last_trace: self.last_trace.clone(),
            outputs: self.outputs,
            step_start: self.step_start,
            centre_offsets: self.network.centre_offsets,
            temperature: Some(temperature),
        }
    }

    /// Install the model's part of a saved state, after the solver's has been restored.
    fn install(&mut self, rest: Bookkeeping) {
        self.install_offsets(rest.centre_offsets);
        {
            let mut s = lock(&self.shared);
            s.ramp = rest.ramp;
            s.tlm = rest.tlm;
            if let Some(temperature) = rest.temperature {
                s.temperature = temperature;
            }
            s.linearised_at = None;
        }
        if let Some(temperature) = rest.temperature {
            self.move_network_to(temperature.end);
        }
        self.tracker = rest.tracker;
        self.last = rest.last;
        self.last_trace = rest.last_trace;
        self.outputs = rest.outputs;
        self.step_start = rest.step_start;
        self.integrator.solution_into(&mut self.y);
    }

    /// Save the whole state in memory (nothing of the live run changes); restoring it
    /// reproduces the continuation bit for bit.
    pub fn save_state(&self) -> PumpState {
        let rest = self.bookkeeping();
        PumpState {
            checkpoint: self.integrator.checkpoint(),
            rest,
        }
    }

    /// Restore a state saved from this model.
    pub fn restore_state(&mut self, state: &PumpState) -> Result<(), ModelError> {
        self.integrator.restore(&state.checkpoint)?;
        self.install(state.rest.clone());
        Ok(())
    }

    /// Serialize the state to bytes (JSON). Nothing of the live run changes; a model
    /// restored from the bytes continues as this one does, bit for bit.
    pub fn serialize_state(&self) -> Vec<u8> {
        let portable = PortablePumpState {
            version: STATE_VERSION,
            nstates: self.integrator.nstates(),
            solver: self.integrator.portable(),
            rest: self.bookkeeping(),
        };
        serde_json::to_vec(&portable).expect("the model state always serialises")
    }

    /// Restore a state serialized by [`PumpModel::serialize_state`] of a model of the same pump.
    pub fn deserialize_state(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        let portable: PortablePumpState = serde_json::from_slice(bytes)
            .map_err(|e| ModelError::State(readable(&e.to_string())))?;
        if portable.version != STATE_VERSION || portable.nstates != self.integrator.nstates() {
            return Err(ModelError::State(format!(
                "state of version {} with {} states does not fit this model ({} states)",
                portable.version,
                portable.nstates,
                self.integrator.nstates()
            )));
        }
        self.check_portable(&portable).map_err(ModelError::State)?;
        self.integrator.restore_portable(&portable.solver)?;
        self.install(portable.rest);
        Ok(())
    }

    /// Plausibility of a deserialized state: a corrupted or forged state is
    /// refused instead of integrated. An absurd shaft angle or sample count made the
    /// uniform-angle sample loop of `after_step` spin; negative masses stepped to negative
    /// flows; offsets beyond the bearing clearance put the gears through the housing.
    fn check_portable(&self, p: &PortablePumpState) -> Result<(), String> {
        let s = &p.solver;
        if !(s.is_finite() && s.t >= 0.0) {
            return Err(
                "solver: non-finite solution, history or step size, or a negative time".into(),
            );
        }
        if !(s.h > 0.0 && s.h <= MAX_SOLVER_STEP) {
            return Err(format!(
                "solver.h = {:e} s: the BDF step size must be > 0 and <= {MAX_SOLVER_STEP:e} s",
                s.h
            ));
        }
        if !(1..=5).contains(&s.order) {
            return Err(format!("solver.order = {}: BDF orders are 1 to 5", s.order));
        }
        if s.y.len() != self.y.len() {
            return Err(format!(
                "{} states, the model has {}",
                s.y.len(),
                self.y.len()
            ));
        }
        if let Some(m) = s.y[1..self.q0].iter().find(|&&m| m <= 0.0) {
            return Err(format!(
                "a chamber or port mass is {} kg (must be > 0)",
                number(*m)
            ));
        }
        let tr = &p.rest.tracker;
        let revolutions = s.y[0] / TAU;
        if !(0.0..1e9).contains(&revolutions) || (tr.index as f64 - revolutions).abs() > 1.0 {
            return Err(format!(
                "shaft angle of {} revolutions with revolution counter {} (need 0 <= angle < 1e9 revolutions, matching)",
                number(revolutions),
                tr.index
            ));
        }
        if tr.samples_per_rev != self.tracker.samples_per_rev
            || tr.next_sample > tr.samples_per_rev
            || tr.completed > tr.index
            || tr.trace.time.len() as u64 > tr.samples_per_rev + 1
            || !(tr.start_time.is_finite() && tr.start_time <= s.t)
        {
            return Err(format!(
                "revolution tracker of {} samples per revolution at sample {}, {} revolutions completed of {} (this pump: {} samples per revolution)",
                tr.samples_per_rev,
                tr.next_sample,
                tr.completed,
                tr.index,
                self.tracker.samples_per_rev
            ));
        }
        let c = self.bearings.bearing.radial_clearance;
        for e in p.rest.centre_offsets {
            let r = e[0].hypot(e[1]);
            if r.is_nan() || r > c {
                return Err(format!(
                    "gear-centre offset ({}, {}) m beyond the bearings' radial clearance {} m",
                    number(e[0]),
                    number(e[1]),
                    number(c)
                ));
            }
        }
        let r = &p.rest.ramp;
        if !(r.t0.is_finite() && r.t1.is_finite()) {
            return Err("non-finite input ramp times".into());
        }
        r.start.validate().map_err(|e| e.to_string())?;
        r.end.validate().map_err(|e| e.to_string())?;
        if let Some(t) = &p.rest.temperature {
            t.validate().map_err(|e| e.to_string())?;
        }
        if let Some(t) = &p.rest.tlm {
            let sound = t.volume.is_finite() && t.c.is_finite() && t.zc.is_finite();
            if !(sound && t.volume > 0.0 && t.zc > 0.0) {
                return Err("outlet port of the transmission-line coupling out of range".into());
            }
        }
        Ok(())
    }
}

/// Largest BDF step size a saved state may hold \[s\]. The pump's fastest time constants
/// are microseconds and a communication interval clips the step; a longer step is a
/// corrupted state, which the next step would discard.
const MAX_SOLVER_STEP: f64 = 1.0;

/// Serde of an `f64` that may be infinite or NaN (JSON has no number for them): finite
/// values as numbers, the others as the strings "inf", "-inf", "NaN".
pub(super) mod any_f64 {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    #[derive(Serialize, Deserialize)]
    #[serde(untagged)]
    enum Repr {
        Number(f64),
        Text(String),
    }

    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        match *v {
            v if v.is_finite() => Repr::Number(v),
            v if v.is_nan() => Repr::Text("NaN".into()),
            v if v > 0.0 => Repr::Text("inf".into()),
            _ => Repr::Text("-inf".into()),
        }
        .serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        match Repr::deserialize(d)? {
            Repr::Number(v) => Ok(v),
            Repr::Text(t) => match t.as_str() {
                "inf" => Ok(f64::INFINITY),
                "-inf" => Ok(f64::NEG_INFINITY),
                "NaN" => Ok(f64::NAN),
                _ => Err(serde::de::Error::custom(format!(
                    "expected a number, \"inf\", \"-inf\" or \"NaN\", found the text {:?}",
                    crate::model::clip_text(&t)
                ))),
            },
        }
    }
}
