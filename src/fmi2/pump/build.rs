//! What a GearPump model is built from (the pump definition and model parameters with the
//! parameters set through FMI applied) and building it: the full model, or the source
//! level of a `fidelity` other than `full`.
#![forbid(unsafe_code)]

use super::{InterfaceState, PumpFmu};
use crate::fmi2::pump_source::SourceLevel;
use crate::fmi2::FmiError;
use crate::model::{
    Inputs, MicromotionMode, ModelParameters, OutletCoupling, PumpDefinition, PumpModel,
    ZERO_CELSIUS,
};
use crate::variables::PUMP_PARAMETERS;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// What a model is built from: the pump definition and the model parameters, with every
/// parameter set through FMI applied.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Settings {
    pub(super) pump: PumpDefinition,
    pub(super) parameters: ModelParameters,
}

/// The fields of a [`InterfaceState`] that [`PumpFmu::settings_of`] reads (besides the packaged pump,
/// fixed for the instance's life).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct SettingsSource {
    overrides: BTreeMap<u32, f64>,
    file_definition: Option<PumpDefinition>,
    tolerance: Option<f64>,
    tlm: bool,
    micromotion: bool,
}

impl SettingsSource {
    pub(super) fn of(layer: &InterfaceState) -> Self {
        Self {
            overrides: layer.overrides.clone(),
            file_definition: layer.file_definition.clone(),
            tolerance: layer.tolerance,
            tlm: layer.tlm,
            micromotion: layer.micromotion,
        }
    }

    /// Whether `layer` holds these fields (compared in place: this runs at every output
    /// read).
    fn is_of(&self, layer: &InterfaceState) -> bool {
        self.overrides == layer.overrides
            && self.file_definition == layer.file_definition
            && self.tolerance.map(f64::to_bits) == layer.tolerance.map(f64::to_bits)
            && self.tlm == layer.tlm
            && self.micromotion == layer.micromotion
    }
}

impl PumpFmu {
    /// Definition and model parameters that the layer state `layer` gives.
    pub(super) fn settings_of(&self, layer: &InterfaceState) -> Result<Settings, FmiError> {
        let mut def = layer
            .file_definition
            .clone()
            .unwrap_or_else(|| self.packaged.clone());
        let mut mp = ModelParameters {
            micromotion: if layer.micromotion {
                MicromotionMode::Converged
            } else {
                MicromotionMode::FixedCentres
            },
            ..Default::default()
        };
        if layer.tlm {
            mp.outlet_coupling = OutletCoupling::TransmissionLine;
        }
        if let Some(t) = layer.tolerance {
            let candidate = ModelParameters {
                rtol: t,
                ..mp.clone()
            };
            if candidate.validate().is_ok() {
                mp = candidate;
            }
        }
        for p in PUMP_PARAMETERS {
            if let Some(&v) = layer.overrides.get(&p.vr) {
                (p.set)(&mut def, &mut mp, v);
            }
        }
        def.validate()?;
        mp.validate()?;
        Ok(Settings {
            pump: def,
            parameters: mp,
        })
    }

    /// The model of settings `s` at inputs `inputs`, its fluid at the temperature of the
    /// layer's `fluid.T` (the start of its temperature law: a run at a fixed `fluid.T` is the
    /// run of a pump file at that temperature, to the bit).
    pub(super) fn build_model(
        &mut self,
        s: &Settings,
        inputs: Inputs,
    ) -> Result<PumpModel, FmiError> {
        let tables = self.tables_for(s)?;
        let mut pump = s.pump.clone();
        if let Some(t) = self.layer.temperature {
            pump.fluid.temperature_c = t - ZERO_CELSIUS;
        }
        Ok(PumpModel::with_tables(
            &pump,
            tables,
            s.parameters.clone(),
            inputs,
        )?)
    }

    /// The settings of the last build, if the layer fields they came from are still the
    /// layer's (then they are what `settings_of` would give).
    pub(super) fn current_settings(&self) -> Option<&Settings> {
        match (&self.built, &self.built_from) {
            (Some(settings), Some(source)) if source.is_of(&self.layer) => Some(settings),
            _ => None,
        }
    }

    /// Build the live model for the present settings, unless it already is.
    ///
    /// Every output read comes here. The settings are a function of a few layer fields
    /// only, so while those are the ones the live model was built from, neither the
    /// settings nor their validation (a clone and a full check of the pump definition:
    /// measured 11 % of the instructions of a `gearpump fmu --run` that reads its outputs
    /// at every step) are redone.
    pub(super) fn ensure_model(&mut self) -> Result<&mut PumpModel, FmiError> {
        if self.model.is_none() || self.current_settings().is_none() {
            let s = self.settings_of(&self.layer)?;
            if self.model.is_none() || self.built.as_ref() != Some(&s) {
                let model = self.build_model(&s, self.layer.inputs)?;
                self.model = Some(model);
                self.built = Some(s);
            }
            self.built_from = Some(SettingsSource::of(&self.layer));
        }
        Ok(self.model.as_mut().expect("built above"))
    }

    /// Run `f` on a temporary model with the settings of `layer` (the live model is left
    /// untouched: checking a state being deserialized must not change the live run).
    pub(super) fn with_model_for<T>(
        &mut self,
        layer: &InterfaceState,
        f: impl FnOnce(&mut PumpModel) -> Result<T, FmiError>,
    ) -> Result<T, FmiError> {
        let s = self.settings_of(layer)?;
        let mut temporary = self.build_model(&s, layer.inputs)?;
        f(&mut temporary)
    }

    /// The source table file of the layer: `sourceFile`, else the packaged one.
    pub(super) fn source_path(&self, layer: &InterfaceState) -> Result<PathBuf, FmiError> {
        if !layer.source_file.is_empty() {
            return if layer.source_file.starts_with("file:") {
                crate::fmi2::resource_uri::resource_dir(&layer.source_file)
            } else {
                Ok(PathBuf::from(&layer.source_file))
            };
        }
        self.source_resource.clone().ok_or_else(|| {
            FmiError::Invalid(format!(
                "fidelity = {}: this FMU carries no resources/source.json and sourceFile is empty (package one with `gearpump fmu --fidelity source --speeds .. --pressures ..`, or name a source.json of `gearpump source` in sourceFile)",
                layer.fidelity.name()
            ))
        })
    }

    /// Build the source level for the present layer, unless it already is.
    pub(super) fn ensure_source(&mut self) -> Result<&mut SourceLevel, FmiError> {
        if self.source.is_none() {
            let path = self.source_path(&self.layer)?;
            let pump = self.settings_of(&self.layer)?.pump;
            let level = SourceLevel::load(&path, &pump, self.layer.fidelity, self.layer.inputs)?;
            self.events.push(format!(
                "fidelity = {}: Norton source of `{}`",
                self.layer.fidelity.name(),
                path.display()
            ));
            self.source = Some(level);
        }
        Ok(self.source.as_mut().expect("built above"))
    }
}
