//! FMU states of the GearPump FMU: snapshots, their restore, their bytes and the
//! plausibility check of a deserialized one; and the settings a refused set puts back.
#![forbid(unsafe_code)]

use super::{InterfaceState, PumpFmu};
use crate::config::number;
use crate::fmi2::pump_source::{Fidelity, SourceLevel};
use crate::fmi2::FmiError;
use crate::model::TEMPERATURE_RANGE_K;
use std::any::Any;

/// An FMU state. The model part is always the portable (serialized) form of
/// [`PumpModel::serialize_state`], in memory too: taking it restarts the
/// live integrator at order one from the same point, and fmi2SetFMUstate and a deserialized
/// copy restart from that point the same way, so the instance that took the state, one set
/// to it and a fresh one given its bytes continue bit for bit. (An in-memory checkpoint kept
/// the BDF history of the order and step in use, which the serialized form cannot carry:
/// the original instance then continued differently from a fresh one.)
type Snapshot = crate::fmi2::snapshot::Snapshot<InterfaceState, Vec<u8>>;

const MAGIC: &[u8; 8] = b"GPFMU01\0";

/// Largest time since the start a serialized state may hold [s] (some 30 years: beyond,
/// a state is corrupted, not simulated).
const MAX_ELAPSED: f64 = 1e9;

impl PumpFmu {
    pub(super) fn snapshot(&mut self) -> Result<Box<dyn Any>, FmiError> {
        let model = match (&mut self.model, &self.source, self.layer.initialized) {
            (_, Some(s), true) => Some(s.save()),
            (Some(m), _, true) => Some(m.serialize_state()),
            _ => None,
        };
        Ok(Box::new(Snapshot {
            layer: self.layer.clone(),
            model,
        }))
    }

    pub(super) fn restore(&mut self, snapshot: &dyn Any) -> Result<(), FmiError> {
        let snap = Snapshot::of(snapshot)?;
        self.layer = snap.layer.clone();
        if snap.layer.fidelity != Fidelity::Full {
            self.source = None;
            if let Some(state) = &snap.model {
                self.ensure_source()?.restore(state)?;
            }
            return Ok(());
        }
        match &snap.model {
            Some(state) => {
                let model = self.ensure_model()?;
                model.deserialize_state(state)?;
            }
            None => self.model = None,
        }
        Ok(())
    }

    pub(super) fn serialize(&mut self, snapshot: &dyn Any) -> Result<Vec<u8>, FmiError> {
        let snap = Snapshot::of(snapshot)?;
        crate::fmi2::snapshot::encode(MAGIC, &self.info.guid, &snap.layer, snap.model.as_deref())
    }

    pub(super) fn deserialize(&mut self, bytes: &[u8]) -> Result<Box<dyn Any>, FmiError> {
        let (layer, model_bytes) = crate::fmi2::snapshot::decode::<InterfaceState>(
            MAGIC,
            "GearPump",
            &self.info.guid,
            bytes,
        )?;
        let implausible = |e: FmiError| FmiError::Implausible(Box::new(e));
        self.check_layer(&layer).map_err(implausible)?;
        crate::fmi2::snapshot::check_presence(layer.initialized, model_bytes)
            .map_err(implausible)?;
        let elapsed = layer.elapsed;
        if layer.fidelity != Fidelity::Full {
            let model = match model_bytes {
                Some(b) => {
                    SourceLevel::parse(b).map_err(implausible)?;
                    Some(b.to_vec())
                }
                None => None,
            };
            return Ok(Box::new(Snapshot { layer, model }));
        }
        let model = match model_bytes {
            Some(model_bytes) => Some(
                self.with_model_for(&layer, |m| {
                    m.deserialize_state(model_bytes)?;
                    // The model's clock is the layer's, or ahead of it within the step
                    // that was discarded.
                    let t = m.time();
                    if !(t >= elapsed - 1e-9 * elapsed.max(1e-3) && t <= MAX_ELAPSED) {
                        return Err(FmiError::Invalid(format!(
                            "the model's time {} s does not match the time since start {} s",
                            number(t),
                            number(elapsed)
                        )));
                    }
                    Ok(model_bytes.to_vec())
                })
                .map_err(implausible)?,
            ),
            None => None,
        };
        Ok(Box::new(Snapshot { layer, model }))
    }

    pub(super) fn save_settings(&self) -> Box<dyn Any> {
        Box::new(self.layer.clone())
    }

    pub(super) fn restore_settings(&mut self, saved: Box<dyn Any>) {
        if let Ok(layer) = saved.downcast::<InterfaceState>() {
            // A set before initialisation may have dropped the model; it is rebuilt from
            // the restored layer when next needed, as it was.
            self.layer = *layer;
        }
    }

    /// Plausibility of the layer of a deserialized state: finite times, inputs and wave
    /// variables within the ranges their setters allow, a pump of this FMU's tooth count,
    /// parameters that pass their checks.
    fn check_layer(&self, layer: &InterfaceState) -> Result<(), FmiError> {
        let t = (layer.start_time, layer.elapsed);
        if !(t.0.is_finite() && t.1.is_finite() && t.1 >= 0.0 && t.1 <= MAX_ELAPSED) {
            return Err(FmiError::Invalid(format!(
                "start time {} s and time since start {} s: need finite times, 0 <= time since start <= {MAX_ELAPSED:e} s",
                number(t.0),
                number(t.1)
            )));
        }
        layer.inputs.validate()?;
        if let Some(t) = layer.temperature {
            let (lo, hi) = TEMPERATURE_RANGE_K;
            if !(t.is_finite() && t >= lo && t <= hi) {
                return Err(FmiError::Invalid(format!(
                    "fluid.T = {t} K: need a fluid temperature in [{lo}, {hi}] K"
                )));
            }
        }
        let (c, zc) = layer.wave;
        if !(c.is_finite() && c.abs() < 1e9 && zc.is_finite() && zc > 0.0) {
            return Err(FmiError::Invalid(format!(
                "outlet.c = {} Pa, outlet.Zc = {} Pa.s/m3: need |c| < 1e9, Zc > 0",
                number(c),
                number(zc)
            )));
        }
        if let Some(def) = &layer.file_definition {
            if def.gears.teeth != self.teeth() {
                return Err(FmiError::Invalid(format!(
                    "the state's pump has z = {} teeth, this FMU z = {}",
                    def.gears.teeth,
                    self.teeth()
                )));
            }
        }
        if layer.tolerance.is_some_and(|t| !(t.is_finite() && t > 0.0)) {
            return Err(FmiError::Invalid("tolerance must be finite and > 0".into()));
        }
        self.settings_of(layer).map(|_| ())
    }
}
