//! Get and set of the GearPump FMU's variables by value reference: inputs, parameters
//! (checked when set), the String and Boolean parameters, and the outputs read from the
//! model as the catalogue says.
#![forbid(unsafe_code)]

use super::PumpFmu;
use crate::fmi2::pump_source::{Fidelity, FIDELITY_VALUES};
use crate::fmi2::FmiError;
use crate::model::{PumpDefinition, TEMPERATURE_RANGE_K, ZERO_CELSIUS};
use crate::variables::{vr, PumpView, Value, VarType, PUMP_PARAMETERS};
use std::path::PathBuf;

impl PumpFmu {
    pub(super) fn get_real(&mut self, vr: u32) -> Result<f64, FmiError> {
        // The source level's outputs first: a master reads them at every step, and at
        // 1e-4 s steps the searches of the parameter and output tables below cost more
        // than the step itself.
        if let Some(level) = &self.source {
            if let Some(x) = level.provided(vr, &self.layer.inputs) {
                return Ok(x);
            }
        }
        match vr {
            vr::INLET_P => Ok(self.layer.inputs.p_inlet),
            vr::OUTLET_P => Ok(self.layer.inputs.p_outlet),
            vr::SHAFT_W => Ok(self.layer.inputs.omega),
            vr::OUTLET_C => Ok(self.layer.wave.0),
            vr::OUTLET_ZC => Ok(self.layer.wave.1),
            vr::FLUID_T => Ok(self.temperature()),
            _ => {
                if let Some(p) = PUMP_PARAMETERS.iter().find(|p| p.vr == vr) {
                    if let Some(s) = self.current_settings() {
                        return Ok((p.get)(&s.pump, &s.parameters));
                    }
                    let s = self.settings_of(&self.layer)?;
                    return Ok((p.get)(&s.pump, &s.parameters));
                }
                match self.output(VarType::Real, vr)? {
                    Value::Real(x) => Ok(x),
                    _ => unreachable!("a Real output reads a Real"),
                }
            }
        }
    }

    pub(super) fn set_real(&mut self, vr: u32, value: f64) -> Result<(), FmiError> {
        match vr {
            vr::INLET_P | vr::OUTLET_P | vr::SHAFT_W => self.set_input(vr, value),
            vr::OUTLET_C | vr::OUTLET_ZC => self.set_wave(vr, value),
            vr::FLUID_T => self.set_temperature(value),
            _ => self.set_parameter(vr, value),
        }
    }

    pub(super) fn get_integer(&mut self, vr: u32) -> Result<i32, FmiError> {
        match self.output(VarType::Integer, vr)? {
            Value::Integer(x) => Ok(x),
            _ => unreachable!("an Integer output reads an Integer"),
        }
    }

    pub(super) fn set_integer(&mut self, vr: u32, _: i32) -> Result<(), FmiError> {
        self.unknown("Integer", vr)
    }

    pub(super) fn get_boolean(&mut self, vr: u32) -> Result<bool, FmiError> {
        match vr {
            vr::INPUTS_LINEAR => Ok(self.layer.linear),
            vr::MICROMOTION => Ok(self.layer.micromotion),
            vr::OUTLET_TLM => Ok(self.layer.tlm),
            _ => match self.output(VarType::Boolean, vr)? {
                Value::Boolean(x) => Ok(x),
                _ => unreachable!("a Boolean output reads a Boolean"),
            },
        }
    }

    pub(super) fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), FmiError> {
        match vr {
            vr::INPUTS_LINEAR => {
                self.layer.linear = value;
                Ok(())
            }
            vr::MICROMOTION => {
                // The model is rebuilt with the new mode (the settings differ).
                self.layer.micromotion = value;
                Ok(())
            }
            vr::OUTLET_TLM => {
                self.layer.tlm = value;
                Ok(())
            }
            _ => self.unknown("Boolean", vr),
        }
    }

    pub(super) fn get_string(&mut self, vr: u32) -> Result<String, FmiError> {
        match vr {
            vr::PUMP_FILE => Ok(self.layer.pump_file.clone()),
            vr::FIDELITY => Ok(self.layer.fidelity.name().to_string()),
            vr::SOURCE_FILE => Ok(self.layer.source_file.clone()),
            _ => self.unknown("String", vr),
        }
    }

    pub(super) fn set_string(&mut self, vr: u32, value: &str) -> Result<(), FmiError> {
        if vr == vr::FIDELITY {
            let Some(f) = Fidelity::parse(value) else {
                return Err(FmiError::Invalid(format!(
                    "parameter `fidelity` = `{}` is refused: allowed are {FIDELITY_VALUES}",
                    value.chars().take(60).collect::<String>()
                )));
            };
            self.layer.fidelity = f;
            self.source = None;
            return Ok(());
        }
        if vr == vr::SOURCE_FILE {
            if value.len() > 4096 {
                let head: String = value.chars().take(60).collect();
                return Err(FmiError::PathTooLong {
                    head,
                    bytes: value.len(),
                });
            }
            self.layer.source_file = value.to_string();
            self.source = None;
            return Ok(());
        }
        if vr != vr::PUMP_FILE {
            return self.unknown("String", vr);
        }
        // A path is at most PATH_MAX (4096) bytes: a longer text is not one, and is not
        // echoed whole into the log.
        if value.len() > 4096 {
            let head: String = value.chars().take(60).collect();
            return Err(FmiError::PathTooLong {
                head,
                bytes: value.len(),
            });
        }
        let def = self.load_pump_file(value)?;
        let mut layer = self.layer.clone();
        layer.pump_file = value.to_string();
        layer.file_definition = def;
        // The parameters already set must still be valid for the new definition.
        self.settings_of(&layer)
            .map_err(|e| FmiError::PumpFileSettings {
                file: value.to_string(),
                reason: Box::new(e),
            })?;
        self.layer = layer;
        Ok(())
    }

    /// The output `vr` of type `ty` at the source level.
    fn source_output(&mut self, ty: VarType, vr: u32) -> Result<Value, FmiError> {
        if !self
            .outputs
            .iter()
            .any(|o| o.variable.ty == ty && o.variable.vr == vr)
        {
            return Err(FmiError::NoOutput {
                ty: ty.xml_name(),
                vr,
            });
        }
        let inputs = self.layer.inputs;
        let level = self.ensure_source()?;
        Ok(match ty {
            VarType::Real => Value::Real(level.real(vr, &inputs)),
            VarType::Integer => Value::Integer(level.integer(vr)),
            _ => Value::Boolean(false),
        })
    }

    /// `fluid.T`: checked as `PumpModel::set_temperature` checks it; before the first step
    /// the model is built afresh at it.
    fn set_temperature(&mut self, value: f64) -> Result<(), FmiError> {
        let (lo, hi) = TEMPERATURE_RANGE_K;
        if !(value.is_finite() && value >= lo && value <= hi) {
            return Err(FmiError::Invalid(format!(
                "fluid.T = {value} K is out of range: a fluid temperature in [{lo}, {hi}] K"
            )));
        }
        let changed = self.layer.temperature != Some(value);
        self.layer.temperature = Some(value);
        if changed && !self.layer.initialized {
            self.model = None;
        }
        Ok(())
    }

    /// The value of `fluid.T` \[K\].
    fn temperature(&self) -> f64 {
        self.layer
            .temperature
            .unwrap_or(self.packaged.fluid.temperature_c + ZERO_CELSIUS)
    }

    fn set_input(&mut self, vr: u32, value: f64) -> Result<(), FmiError> {
        let mut inputs = self.layer.inputs;
        match vr {
            vr::INLET_P => inputs.p_inlet = value,
            vr::OUTLET_P => inputs.p_outlet = value,
            _ => inputs.omega = value,
        }
        inputs.validate()?;
        let changed = inputs != self.layer.inputs;
        self.layer.inputs = inputs;
        if changed && !self.layer.initialized {
            // Before the first step the chambers start from the inputs: build afresh.
            self.model = None;
            self.source = None;
        }
        Ok(())
    }

    /// `outlet.c` / `outlet.Zc`: the same checks as `PumpModel::set_outlet_wave`.
    fn set_wave(&mut self, vr: u32, value: f64) -> Result<(), FmiError> {
        let (name, ok, allowed) = if vr == vr::OUTLET_C {
            (
                "outlet.c",
                value.is_finite() && value.abs() < 1e9,
                "|c| < 1e9 Pa",
            )
        } else {
            ("outlet.Zc", value.is_finite() && value > 0.0, "> 0 Pa.s/m3")
        };
        if !ok {
            return Err(FmiError::Refused {
                what: "input",
                name,
                value,
                allowed: allowed.to_string(),
            });
        }
        if vr == vr::OUTLET_C {
            self.layer.wave.0 = value;
        } else {
            self.layer.wave.1 = value;
        }
        Ok(())
    }

    fn set_parameter(&mut self, vr: u32, value: f64) -> Result<(), FmiError> {
        let p = PUMP_PARAMETERS
            .iter()
            .find(|p| p.vr == vr)
            .expect("checked against the table");
        let mut layer = self.layer.clone();
        layer.overrides.insert(vr, value);
        self.settings_of(&layer).map_err(|e| FmiError::Parameter {
            name: p.name,
            value: format!("{} [{}]", crate::model::number(value), p.unit),
            reason: Box::new(e),
        })?;
        self.layer = layer;
        Ok(())
    }

    fn load_pump_file(&self, value: &str) -> Result<Option<PumpDefinition>, FmiError> {
        if value.is_empty() {
            return Ok(None);
        }
        let path = if value.starts_with("file:") {
            crate::fmi2::resource_uri::resource_dir(value)?
        } else {
            PathBuf::from(value)
        };
        let def = PumpDefinition::from_file(&path).map_err(FmiError::PumpFile)?;
        if def.gears.teeth != self.teeth() {
            return Err(FmiError::PumpFileTeeth {
                file: value.to_string(),
                teeth: def.gears.teeth,
                expected: self.teeth(),
            });
        }
        Ok(Some(def))
    }

    /// The output `vr` of type `ty`, read from the model as the catalogue says
    /// ([`crate::variables::pump_outputs`]).
    fn output(&mut self, ty: VarType, vr: u32) -> Result<Value, FmiError> {
        if self.layer.fidelity != Fidelity::Full {
            return self.source_output(ty, vr);
        }
        let k = self
            .outputs
            .iter()
            .position(|o| o.variable.ty == ty && o.variable.vr == vr)
            .ok_or_else(|| FmiError::NoOutput {
                ty: ty.xml_name(),
                vr,
            })?;
        self.ensure_model()?;
        let view = PumpView {
            model: self.model.as_ref().expect("built above"),
            statistics_base: self.statistics_base,
            micromotion: self.layer.micromotion_report,
        };
        Ok(self.outputs[k].value(&view))
    }

    fn unknown<T>(&self, ty: &'static str, vr: u32) -> Result<T, FmiError> {
        Err(FmiError::Unknown { ty, vr })
    }
}
