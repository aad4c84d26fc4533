//! The outputs of the GearPump model by name, read from a model or through FMI, and the
//! outputs that code reads by identity ([`OutputName`]).
#![forbid(unsafe_code)]

use super::report::OutputType;
use super::{pump_outputs, PumpView, Value};
use std::collections::BTreeMap;
use std::marker::PhantomData;

/// An output that code reads by identity, with its type: a misspelt constant is a compile
/// error, and the catalogue entry of each is made with its name, so that the two cannot
/// disagree (the test `names_are_outputs_of_their_type` holds each against the catalogue).
/// Outputs that are only reported need none: the summary iterates over the catalogue.
#[derive(Debug)]
pub struct OutputName<T> {
    pub name: &'static str,
    ty: PhantomData<fn() -> T>,
}

impl<T> Clone for OutputName<T> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<T> Copy for OutputName<T> {}

impl<T> OutputName<T> {
    pub const fn new(name: &'static str) -> Self {
        Self {
            name,
            ty: PhantomData,
        }
    }
}

pub const Q_MEAN: OutputName<f64> = OutputName::new("Q_mean");
pub const ETA_V: OutputName<f64> = OutputName::new("eta_v");
pub const FLOW_NONUNIFORMITY: OutputName<f64> = OutputName::new("flow_nonuniformity");
pub const TAU_MEAN: OutputName<f64> = OutputName::new("tau_mean");
pub const ETA_HM: OutputName<f64> = OutputName::new("eta_hm");
pub const DISPLACEMENT: OutputName<f64> = OutputName::new("displacement");
pub const REVOLUTIONS: OutputName<i32> = OutputName::new("revolutions");
pub const SOLVER_STEPS: OutputName<i32> = OutputName::new("solver.steps");
pub const SOLVER_RHS: OutputName<i32> = OutputName::new("solver.rhs_evaluations");
/// The mean load on each bearing of G and of N.
pub const BEARING_LOAD: [OutputName<f64>; 2] = [
    OutputName::new("G.bearing.F"),
    OutputName::new("N.bearing.F"),
];
/// Whether a film carries the mean load of the bearings of G and of N.
pub const BEARING_CARRIED: [OutputName<bool>; 2] = [
    OutputName::new("G.bearing.carried"),
    OutputName::new("N.bearing.carried"),
];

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

    /// The value of the output `name` of the catalogue (its variables are all read into
    /// `self`).
    pub(super) fn value(&self, name: &str) -> Value {
        *self
            .0
            .get(name)
            .unwrap_or_else(|| panic!("`{name}` is not an output of the catalogue"))
    }

    /// The value of an output read by identity.
    pub fn get<T: OutputType>(&self, output: OutputName<T>) -> T {
        let v = self.value(output.name);
        T::from_value(v).unwrap_or_else(|| {
            panic!(
                "`{}` is not a {} output: {v:?}",
                output.name,
                T::TY.xml_name()
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::VarType;

    fn check<T: OutputType>(o: OutputName<T>) {
        let outputs = pump_outputs(0);
        let v = outputs
            .iter()
            .find(|x| x.variable.name == o.name)
            .unwrap_or_else(|| panic!("`{}` is no output of the catalogue", o.name));
        assert_eq!(v.variable.ty, T::TY, "`{}`", o.name);
    }

    #[test]
    fn names_are_outputs_of_their_type() {
        for o in [
            Q_MEAN,
            ETA_V,
            FLOW_NONUNIFORMITY,
            TAU_MEAN,
            ETA_HM,
            DISPLACEMENT,
        ] {
            check(o);
        }
        for o in BEARING_LOAD {
            check(o);
        }
        for o in [REVOLUTIONS, SOLVER_STEPS, SOLVER_RHS] {
            check(o);
        }
        for o in BEARING_CARRIED {
            check(o);
        }
        assert_eq!(<bool as OutputType>::TY, VarType::Boolean);
    }
}
