//! How the outputs of the GearPump model are read: the view of the model they are read
//! from ([`PumpView`]) and the reader of each output ([`Read`]).
#![forbid(unsafe_code)]

use super::Variable;
use crate::mechanics::micromotion::MicromotionReport;
use crate::model::{GearMeanLoads, PumpModel, RevolutionStats};
use crate::solver::SolverStatistics;

/// What the outputs are read from: the live model and what the FMI layer keeps beside it.
pub struct PumpView<'a> {
    pub model: &'a PumpModel,
    /// Solver statistics when initialisation was left: the `solver.*` counters count from
    /// there (zero outside FMI: the whole run).
    pub statistics_base: SolverStatistics,
    /// What the micromotion loop did (`None`: it was not run).
    pub micromotion: Option<MicromotionReport>,
}

/// Reads a Real output from a view.
pub(super) type ModelRead = fn(&PumpView) -> f64;
/// Reads a Real output of gear `g` (0 = G, 1 = N) from a view.
pub(super) type GearRead = fn(&PumpView, usize) -> f64;

/// How an output's value is read from a [`PumpView`].
#[derive(Clone, Copy)]
pub enum Read {
    Real(ModelRead),
    /// A quantity of gear 0 (G) or 1 (N).
    GearReal(usize, GearRead),
    /// The pressure of chamber `k` of the model's chamber vector (G's z chambers, then N's).
    Chamber(usize),
    /// A counter, saturated to the i32 range.
    Integer(fn(&PumpView) -> u64),
    Boolean(fn(&PumpView) -> bool),
    GearBoolean(usize, fn(&PumpView, usize) -> bool),
}

/// The value of an output.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(untagged)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// One output of the GearPump model: its variable (name, unit, description, causality and
/// variability) and how its value is read from the model.
pub struct PumpOutput {
    pub variable: Variable,
    pub read: Read,
}

impl PumpOutput {
    pub fn value(&self, view: &PumpView) -> Value {
        match self.read {
            Read::Real(f) => Value::Real(f(view)),
            Read::GearReal(g, f) => Value::Real(f(view, g)),
            Read::Chamber(k) => Value::Real(view.model.chamber_pressures()[k]),
            Read::Integer(f) => Value::Integer(i32::try_from(f(view)).unwrap_or(i32::MAX)),
            Read::Boolean(f) => Value::Boolean(f(view)),
            Read::GearBoolean(g, f) => Value::Boolean(f(view, g)),
        }
    }
}

/// A statistic of the last completed revolution, 0 before the first.
pub(super) fn per_rev(v: &PumpView, f: fn(&RevolutionStats) -> f64) -> f64 {
    v.model.last_revolution().map(f).unwrap_or(0.0)
}

/// The revolution-mean loads of gear `g` (0 = G, 1 = N).
pub(super) fn gear_mean(r: &RevolutionStats, g: usize) -> &GearMeanLoads {
    if g == 0 {
        &r.loads.drive
    } else {
        &r.loads.driven
    }
}

/// A quantity of the last revolution's mean loads of gear `g`, 0 before the first.
pub(super) fn per_rev_gear(v: &PumpView, g: usize, f: fn(&GearMeanLoads) -> f64) -> f64 {
    v.model
        .last_revolution()
        .map(|r| f(gear_mean(r, g)))
        .unwrap_or(0.0)
}

/// The loads of gear `g` at the communication point.
pub(super) fn gear_now<'a>(v: &'a PumpView, g: usize) -> &'a crate::mechanics::loads::GearLoads {
    let loads = &v.model.outputs().loads;
    if g == 0 {
        &loads.drive
    } else {
        &loads.driven
    }
}

/// A solver counter since initialisation was left.
pub(super) fn since_start(v: &PumpView, f: fn(&SolverStatistics) -> u64) -> u64 {
    f(&v.model.statistics()).saturating_sub(f(&v.statistics_base))
}
