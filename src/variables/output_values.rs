//! The outputs of the GearPump model by name, read from a model or through FMI.
#![forbid(unsafe_code)]

use super::{pump_outputs, PumpView, Value};
use std::collections::BTreeMap;

/// The outputs by name, the chamber arrays left out: read from a model ([`Self::of_model`])
/// or through FMI from a packaged FMU (`fmu::run_fmu`), for the same summary.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct OutputValues(pub BTreeMap<String, Value>);

impl OutputValues {
    /// Every output but the chamber arrays, read from the model as the FMU reads it.
    pub fn of_model(view: &PumpView) -> Self {
        Self(
            pump_outputs(0)
                .iter()
                .map(|o| (o.variable.name.clone(), o.value(view)))
                .collect(),
        )
    }

    fn get(&self, name: &str) -> Value {
        *self
            .0
            .get(name)
            .unwrap_or_else(|| panic!("`{name}` is not an output of the catalogue"))
    }

    /// The Real output `name` (a name of [`pump_outputs`]).
    pub fn real(&self, name: &str) -> f64 {
        match self.get(name) {
            Value::Real(x) => x,
            other => panic!("`{name}` is not a Real output: {other:?}"),
        }
    }

    pub fn integer(&self, name: &str) -> i32 {
        match self.get(name) {
            Value::Integer(x) => x,
            other => panic!("`{name}` is not an Integer output: {other:?}"),
        }
    }

    pub fn boolean(&self, name: &str) -> bool {
        match self.get(name) {
            Value::Boolean(x) => x,
            other => panic!("`{name}` is not a Boolean output: {other:?}"),
        }
    }
}
