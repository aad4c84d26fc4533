//! The `source` and `mean` fidelity levels of GearPump (parameter `fidelity`): the pump as
//! the Norton source of a source table ([`crate::source::norton`]) instead of the
//! tooth-resolved model, with the same inputs (prescribed outlet pressure or the
//! transmission-line outlet) and the outputs the source defines.
//!
//! * The table is `sourceFile` (a path or file:// URI) or, when that is empty, the FMU's
//!   `resources/source.json` (`gearpump fmu --fidelity source --speeds .. --pressures ..`).
//!   It must have been identified for the pump definition in use (packaged pump or
//!   `pumpFile`, with the parameters set): the table's pump hash is compared.
//! * A speed, pressure rise or inlet pressure outside the table is refused at
//!   initialisation (fmi2Error) or by the step (fmi2Discard), naming the range.
//! * Outputs: flows, torque, shaft angle, delivered volume, the table's means and
//!   efficiencies at the operating point, the completed revolutions. What the source does
//!   not model (chamber pressures, loads, bearings, solver counters) reads NaN (Real),
//!   0 (Integer) or false (Boolean).
//! * Speed over a step: held, or with `inputs.linear` the mean of the previous and the new
//!   value; the outlet pressure: held, or linear over the step.
#![forbid(unsafe_code)]

use super::FmiError;
use crate::config::PumpDefinition;
use crate::model::Inputs;
use crate::source::{
    pump_hash, NortonOutputs, NortonSource, NortonState, OutletStep, SourceError, SourceTable,
};
use crate::variables::vr;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;
use std::path::Path;
use std::sync::Arc;

/// The structural parameter `fidelity`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Fidelity {
    /// The tooth-resolved model.
    #[default]
    Full,
    /// The Norton source of the table with its ripple.
    Source,
    /// The same without ripple.
    Mean,
}

/// The values `fidelity` accepts, for messages.
pub const FIDELITY_VALUES: &str = "full, source or mean";

impl Fidelity {
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "full" => Some(Self::Full),
            "source" => Some(Self::Source),
            "mean" => Some(Self::Mean),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Self::Full => "full",
            Self::Source => "source",
            Self::Mean => "mean",
        }
    }
}

/// The source level of one instance.
pub struct SourceLevel {
    source: NortonSource,
}

/// What a saved state holds of the source level.
#[derive(Serialize, Deserialize)]
struct SavedSource {
    state: NortonState,
    outputs: NortonOutputs,
}

impl SourceLevel {
    /// Read the table at `path`, check it against the pump in use and the initial inputs.
    pub fn load(
        path: &Path,
        pump: &PumpDefinition,
        fidelity: Fidelity,
        inputs: Inputs,
    ) -> Result<Self, FmiError> {
        let table = SourceTable::from_file(path).map_err(FmiError::Source)?;
        let hash = pump_hash(pump);
        if table.pump_hash != hash {
            return Err(FmiError::Invalid(format!(
                "source table `{}` was identified for another pump definition ({}; the pump in use, with the parameters set, is {hash}): identify it for this pump with `gearpump source` or `gearpump fmu --fidelity source`",
                path.display(),
                table.pump_hash
            )));
        }
        let source = NortonSource::new(
            Arc::new(table),
            fidelity == Fidelity::Source,
            inputs.p_inlet,
            inputs.p_outlet,
            inputs.omega,
        )
        .map_err(FmiError::Source)?;
        Ok(Self { source })
    }

    /// One communication step of `h` from the inputs `previous` to `inputs`.
    #[inline]
    pub fn step(
        &mut self,
        h: f64,
        previous: &Inputs,
        inputs: &Inputs,
        linear: bool,
        tlm: Option<(f64, f64)>,
    ) -> Result<(), SourceError> {
        let omega = if linear {
            0.5 * (previous.omega + inputs.omega)
        } else {
            inputs.omega
        };
        let outlet = match tlm {
            Some((c, zc)) => OutletStep::Line { c, zc },
            None => OutletStep::Pressure {
                start: if linear {
                    previous.p_outlet
                } else {
                    inputs.p_outlet
                },
                end: inputs.p_outlet,
            },
        };
        self.source.step(h, omega, inputs.p_inlet, outlet)?;
        Ok(())
    }

    /// A Real output (NaN for what the source does not model).
    pub fn real(&self, vr: u32, inputs: &Inputs) -> f64 {
        self.provided(vr, inputs).unwrap_or(f64::NAN)
    }

    /// A Real output the source models, `None` for any other value reference. Each value
    /// reads only what it needs: a master reads the flows and the torque at every step.
    #[inline(always)]
    pub fn provided(&self, vr: u32, inputs: &Inputs) -> Option<f64> {
        let o = self.source.outputs();
        let d = || self.source.table().displacement_m3;
        let dp = || self.source.state().p_filtered - inputs.p_inlet;
        Some(match vr {
            vr::OUTLET_Q => o.delivery_flow,
            vr::INLET_Q => o.suction_flow,
            vr::OUTLET_Q_AVG => o.delivery_flow_avg,
            vr::INLET_Q_AVG => o.suction_flow_avg,
            vr::OUTLET_V => self.source.state().delivered,
            vr::SHAFT_TAU => o.torque,
            vr::SHAFT_PHI => self.source.state().phi,
            vr::Q_MEAN => o.mean_delivery_flow,
            vr::Q_SUCTION_MEAN => o.mean_suction_flow,
            vr::TAU_MEAN => o.mean_torque,
            vr::ETA_V => o.mean_delivery_flow / (d() * inputs.omega / TAU),
            vr::ETA_HM => dp() * d() / (TAU * o.mean_torque),
            vr::ETA_TOTAL => dp() * o.mean_delivery_flow / (o.mean_torque * inputs.omega),
            vr::DISPLACEMENT => d(),
            _ => return None,
        })
    }

    /// An Integer output: completed revolutions, 0 for the rest.
    pub fn integer(&self, vr: u32) -> i32 {
        match vr {
            vr::REVOLUTIONS => {
                i32::try_from((self.source.state().phi / TAU).floor() as i64).unwrap_or(i32::MAX)
            }
            _ => 0,
        }
    }

    pub fn save(&self) -> Vec<u8> {
        serde_json::to_vec(&SavedSource {
            state: self.source.state(),
            outputs: *self.source.outputs(),
        })
        .expect("a source state serialises")
    }

    /// Parse a saved state (checked before it is installed).
    pub fn parse(bytes: &[u8]) -> Result<(NortonState, NortonOutputs), FmiError> {
        let s: SavedSource = serde_json::from_slice(bytes)
            .map_err(|e| FmiError::Invalid(format!("not a source-level state: {e}")))?;
        let finite = [
            s.state.time,
            s.state.phi,
            s.state.p_outlet,
            s.state.p_filtered,
            s.state.dp_anchor,
        ]
        .iter()
        .all(|v| v.is_finite());
        if !finite {
            return Err(FmiError::Invalid(
                "a source-level state with a value that is not finite".into(),
            ));
        }
        Ok((s.state, s.outputs))
    }

    pub fn restore(&mut self, bytes: &[u8]) -> Result<(), FmiError> {
        let (state, outputs) = Self::parse(bytes)?;
        self.source.restore(state, outputs);
        Ok(())
    }
}
