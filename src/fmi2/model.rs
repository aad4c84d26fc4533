//! What a model provides to the FMI layer ([`FmuModel`]) and the outcome of a step.
#![deny(unsafe_code)]

use super::FmiError;
use crate::variables::{ModelInfo, VarType};
use std::any::Any;

/// The outcome of a communication step.
#[derive(Debug, Clone, PartialEq)]
pub enum StepOutcome {
    Completed,
    /// The solver stopped before the end of the step; the model is at `last_successful_time`.
    Discarded {
        last_successful_time: f64,
        message: String,
    },
}

/// What a model provides to the FMI layer. The layer has already checked, against
/// [`FmuModel::info`], that every value reference exists with the right type and that the
/// variable may be set in the present state; the model checks the values themselves.
/// Errors are [`FmiError`]s, whose messages name the variable, the value and what is
/// allowed.
pub trait FmuModel {
    fn info(&self) -> &ModelInfo;
    fn get_real(&mut self, vr: u32) -> Result<f64, FmiError>;
    /// The value of the Real variable `vr` when it is there to be read, with nothing to
    /// build and nothing that can fail (the outputs of a running model, which a master
    /// reads at every step); `None` sends the read to [`FmuModel::get_real`], which is
    /// the reference: where both answer, they give the same value.
    fn ready_real(&self, _vr: u32) -> Option<f64> {
        None
    }
    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), FmiError>;
    fn get_integer(&mut self, vr: u32) -> Result<i32, FmiError>;
    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), FmiError>;
    fn get_boolean(&mut self, vr: u32) -> Result<bool, FmiError>;
    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), FmiError>;
    fn get_string(&mut self, vr: u32) -> Result<String, FmiError>;
    fn set_string(&mut self, vr: u32, value: &str) -> Result<(), FmiError>;
    /// fmi2SetupExperiment: tolerance (if defined), start time, stop time (if defined).
    /// `Ok(Some(w))`: accepted with a warning (fmi2Warning, logged), e.g. a tolerance the
    /// solver cannot use.
    fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<Option<String>, FmiError>;
    /// Leave initialisation: apply the parameters, build what the model needs.
    fn exit_initialization(&mut self) -> Result<(), FmiError>;
    /// Current communication time \[s\].
    fn time(&self) -> f64;
    /// Advance from `time()` by `h` > 0. `Err` = the model is unusable.
    fn do_step(&mut self, h: f64) -> Result<StepOutcome, FmiError>;
    /// Back to the state after instantiation (start values, no experiment).
    fn reset(&mut self) -> Result<(), FmiError>;
    /// An exact snapshot of everything that evolves (for fmi2GetFMUstate).
    fn snapshot(&mut self) -> Result<Box<dyn Any>, FmiError>;
    fn restore(&mut self, snapshot: &dyn Any) -> Result<(), FmiError>;
    fn serialize(&mut self, snapshot: &dyn Any) -> Result<Vec<u8>, FmiError>;
    /// Rebuild a snapshot from [`FmuModel::serialize`]'s bytes (the layer has checked their
    /// length and checksum). The model checks plausibility: finite values within the
    /// variables' ranges, sizes that fit this model; an error names what is wrong.
    fn deserialize(&mut self, bytes: &[u8]) -> Result<Box<dyn Any>, FmiError>;
    /// What the setters change, saved before an fmi2Set* call and put back by
    /// [`FmuModel::restore_settings`] when one of its values is refused: a refused call has
    /// no effect.
    fn save_settings(&self) -> Box<dyn Any>;
    fn restore_settings(&mut self, saved: Box<dyn Any>);
    /// Informational messages gathered since the last call (sent under logEvents).
    fn take_events(&mut self) -> Vec<String> {
        Vec::new()
    }
    /// Whether [`FmuModel::take_events`] has anything to give: the layer asks after every
    /// step, and a model whose list is usually empty answers without handing over a list.
    fn has_events(&self) -> bool {
        true
    }
}

/// The start value of the Real variable `vr` of a table (the adapters' inputs start there).
pub(crate) fn start_real(info: &ModelInfo, vr: u32) -> f64 {
    match info.find(VarType::Real, vr).and_then(|v| v.start.clone()) {
        Some(crate::variables::Start::Real(x)) => x,
        _ => unreachable!("the input {vr} has a Real start value in the table"),
    }
}
