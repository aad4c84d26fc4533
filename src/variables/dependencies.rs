//! Which outputs depend directly on which inputs at a communication point (a change of the
//! input changes the output without a step). One declaration for both standards: the FMI 2.0
//! description writes it as `Outputs/Unknown dependencies` (indices), the FMI 3.0 one as
//! `Output dependencies` (value references).
//!
//! Measured by perturbing each input after some steps (tests/fmu_dependencies.rs, both FMI
//! versions): GearPump's outputs are all values of its state at the last communication
//! point, so none depends directly on an input, with either outlet coupling; DeliveryLine's
//! wave variables of the pump end are, with `tlm.jacobi`, the line's prediction for the flow
//! `pump.Q` set for the next step, and its wave speed `line.a_T` and the impedance `pump.Zc`
//! follow `fluid.T` as it is set.
#![forbid(unsafe_code)]

use super::{Causality, ModelInfo, Variable};

/// (model name, output, the inputs it depends on directly); an output not listed depends
/// directly on no input.
const DIRECT_DEPENDENCIES: &[(&str, &str, &[&str])] = &[
    ("DeliveryLine", "pump.c", &["pump.Q"]),
    ("DeliveryLine", "pump.Zc", &["pump.Q", "fluid.T"]),
    // The wave speed at the present temperature is read from fluid.T as it is set (and
    // with it the impedance rho a / A).
    ("DeliveryLine", "line.a_T", &["fluid.T"]),
];

/// The inputs of `info` that the output named `output` depends on directly (empty where it
/// depends on none).
pub fn direct_dependencies<'a>(info: &'a ModelInfo, output: &str) -> Vec<&'a Variable> {
    DIRECT_DEPENDENCIES
        .iter()
        .filter(|(model, o, _)| *model == info.model_name && *o == output)
        .flat_map(|(_, _, inputs)| inputs.iter())
        .map(|name| {
            info.variables
                .iter()
                .find(|v| v.name == *name && v.causality == Causality::Input)
                .expect("a declared dependency is an input of the model")
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::{line_model_info, pump_model_info};

    #[test]
    fn every_declared_dependency_names_an_output_and_inputs_of_its_model() {
        let pump = crate::config::PumpDefinition::reference();
        let models = [pump_model_info(&pump), line_model_info()];
        for (model, output, inputs) in DIRECT_DEPENDENCIES {
            let info = models.iter().find(|m| m.model_name == *model).unwrap();
            assert!(info
                .variables
                .iter()
                .any(|v| v.name == *output && v.causality == Causality::Output));
            assert_eq!(direct_dependencies(info, output).len(), inputs.len());
        }
    }
}
