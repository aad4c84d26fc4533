//! The GearPump FMU's experiment setup, initialisation (with the micromotion loop) and
//! communication step.
#![forbid(unsafe_code)]

use super::{PumpFmu, MICROMOTION_REVOLUTIONS, MICROMOTION_STEADY_TOLERANCE};
use crate::fmi2::pump_source::Fidelity;
use crate::fmi2::{FmiError, StepOutcome};
use crate::model::{ModelParameters, PumpModel, SolverStatistics};
use crate::source::SourceError;

impl PumpFmu {
    pub(super) fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        _stop: Option<f64>,
    ) -> Result<Option<String>, FmiError> {
        let mut warning = None;
        if let Some(t) = tolerance {
            let ok = ModelParameters {
                rtol: t,
                ..Default::default()
            }
            .validate()
            .is_ok();
            if !ok {
                warning = Some(format!(
                    "tolerance {} is outside the solver's range (1e-12, 1e-2]: the default rtol is kept",
                    crate::model::number(t)
                ));
            }
        }
        self.layer.tolerance = tolerance;
        self.layer.start_time = start;
        self.layer.elapsed = 0.0;
        Ok(warning)
    }

    pub(super) fn exit_initialization(&mut self) -> Result<(), FmiError> {
        let inputs = self.layer.inputs;
        if self.layer.fidelity != Fidelity::Full {
            self.ensure_source()?;
            self.layer.initialized = true;
            self.layer.elapsed = 0.0;
            self.layer.previous_inputs = Some(inputs);
            self.events.push(format!(
                "initialised: fidelity = {}, inputs {} (inlet.p {} Pa, outlet.p {} Pa, shaft.w {} rad/s)",
                self.layer.fidelity.name(),
                if self.layer.linear { "linear over each step" } else { "held over each step" },
                inputs.p_inlet,
                inputs.p_outlet,
                inputs.omega
            ));
            return Ok(());
        }
        let micromotion = self.layer.micromotion;
        let model = self.ensure_model()?;
        let displacement = model.displacement();
        let rtol = model.parameters().rtol;
        let report = if micromotion {
            let start = std::time::Instant::now();
            let report = model
                .initialise_micromotion(MICROMOTION_REVOLUTIONS, MICROMOTION_STEADY_TOLERANCE)
                .map_err(FmiError::Micromotion)?;
            let um = |e: [f64; 2]| format!("({:.3}, {:.3}) um", e[0] * 1e6, e[1] * 1e6);
            self.events.push(format!(
                "micromotion loop at the initial inputs: {} centre updates, {}, last move {:.3} um, centres G {} and N {}, in {:.1} s",
                report.iterations,
                if report.converged { "converged" } else { "NOT converged" },
                report.last_move * 1e6,
                um(report.centre_offsets[0]),
                um(report.centre_offsets[1]),
                start.elapsed().as_secs_f64()
            ));
            Some(report)
        } else {
            None
        };
        let model = self.model.as_mut().expect("built above");
        self.statistics_base = model.statistics();
        self.layer.micromotion_report = report;
        self.layer.initialized = true;
        self.layer.elapsed = 0.0;
        self.events.push(format!(
            "initialised: z = {}, displacement {:.4} cm3/rev, rtol {rtol:e}, inputs {} (inlet.p {} Pa, outlet.p {} Pa, shaft.w {} rad/s)",
            self.teeth(),
            displacement * 1e6,
            if self.layer.linear { "linear over each step" } else { "held over each step" },
            inputs.p_inlet,
            inputs.p_outlet,
            inputs.omega
        ));
        Ok(())
    }

    pub(super) fn time(&self) -> f64 {
        self.layer.start_time + self.layer.elapsed
    }

    pub(super) fn do_step(&mut self, h: f64) -> Result<StepOutcome, FmiError> {
        if let Some(level) = self.source.as_mut() {
            // The inputs by reference, nothing of the layer copied: at 1e-4 s steps the
            // layer's part of a source step is as large as the source's own.
            let layer = &mut self.layer;
            let previous = layer.previous_inputs.as_ref().unwrap_or(&layer.inputs);
            let tlm = layer.tlm.then_some(layer.wave);
            if let Err(e) = level.step(h, previous, &layer.inputs, layer.linear, tlm) {
                return Ok(Self::source_discarded(layer.start_time + layer.elapsed, e));
            }
            layer.elapsed += h;
            layer.previous_inputs = Some(layer.inputs);
            return Ok(StepOutcome::Completed);
        }
        self.step_full(h)
    }

    /// A step of the tooth-resolved model (apart, so that the source step above does not
    /// carry this one's frame).
    #[inline(never)]
    fn step_full(&mut self, h: f64) -> Result<StepOutcome, FmiError> {
        let start_time = self.layer.start_time;
        let target = self.layer.elapsed + h;
        let (inputs, linear) = (self.layer.inputs, self.layer.linear);
        let (tlm, (c, zc)) = (self.layer.tlm, self.layer.wave);
        let temperature = self.layer.temperature;
        let model = self.model.as_mut().ok_or(FmiError::NotBuilt("model"))?;
        if tlm {
            model.set_outlet_wave(c, zc)?;
        }
        if let Some(t) = temperature {
            // Reached at the end of the step, on a straight line from the last value.
            model.ramp_temperature(t, target)?;
        }
        let applied = if linear {
            model.ramp_inputs(inputs, target)
        } else {
            model.set_inputs(inputs)
        };
        let result = applied.and_then(|_| model.step_to(target).map(|_| ()));
        let discard = |model: &PumpModel, message: String| StepOutcome::Discarded {
            last_successful_time: model.time() + start_time,
            message,
        };
        match result {
            Ok(()) => {
                if model.chamber_pressures().iter().any(|p| !p.is_finite()) {
                    return Ok(discard(model, "non-finite chamber pressure".into()));
                }
                self.layer.elapsed = target;
                Ok(StepOutcome::Completed)
            }
            Err(e) => Ok(discard(model, e.to_string())),
        }
    }

    /// A source-level step refused by the source (its operating point left the table):
    /// discarded at the time it started from.
    #[cold]
    #[inline(never)]
    fn source_discarded(last_successful_time: f64, e: SourceError) -> StepOutcome {
        StepOutcome::Discarded {
            last_successful_time,
            message: FmiError::Source(e).to_string(),
        }
    }

    pub(super) fn reset(&mut self) -> Result<(), FmiError> {
        self.layer = Self::initial_layer(self.start_inputs, self.start_wave);
        self.model = None;
        self.source = None;
        self.built = None;
        self.built_from = None;
        self.statistics_base = SolverStatistics::default();
        Ok(())
    }
}
