//! The GearPump model behind the FMI layer: maps the variable table of
//! [`crate::variables::pump_model_info`] onto a [`PumpModel`].
//!
//! * Parameters are values of the pump definition (fluid, gaps, orifice law) or of the
//!   model parameters (rtol, table step). A parameter that was set overrides the definition
//!   in use (the packaged `resources/pump.toml`, or `pumpFile`); one that was not set reads
//!   the definition's value. They are checked when set (the message names the parameter,
//!   the value and the allowed range) and applied when the model is built: on the first
//!   get of an output in initialisation mode and when leaving it. Surface tables are rebuilt
//!   only when the geometry or the table step changed.
//! * `pumpFile` must define a pump with the packaged pump's tooth count: the chamber
//!   arrays of the description are sized by it. Another count is refused (fmi2Error).
//! * Inputs are held over a communication step (zero-order hold; a change restarts BDF at
//!   the communication point). With `inputs.linear = true` they move linearly from their
//!   previous values to the values set for this step across the step (a one-step lag, but
//!   continuous inputs and no restart).
//! * `outlet.tlm = true` (transmission-line coupling): the outlet port is a control volume
//!   (initial pressure `outlet.p`) discharging Q = (p_port - c) / Zc into the line, with the
//!   wave variables `outlet.c`, `outlet.Zc` of the line held over each communication step
//!   (`PumpModel::set_outlet_wave`); `outlet.p` is then only the initial port pressure.
//! * `fmi2SetupExperiment`'s tolerance sets rtol unless `solver.rtol` was set.
//! * Per-revolution outputs (`Q_mean`, `eta_v`, `flow_nonuniformity`, `p_chamber_max`) are 0
//!   until the first revolution is complete.
//! * After fmi2Discard the outputs keep the values of the last communication point.
//! * `micromotion = true` builds the model with converged micromotion: leaving
//!   initialisation runs the micromotion loop at the initial inputs
//!   ([`PumpModel::initialise_micromotion`]: up to [`MICROMOTION_REVOLUTIONS`] revolutions
//!   per iteration to a periodic steady state within [`MICROMOTION_STEADY_TOLERANCE`], as
//!   `gearpump simulate --micromotion`), which costs wall time but no simulated time; then
//!   the centres follow each completed revolution's mean loads with a first-order lag of one
//!   revolution. It needs shaft.w > 0 at initialisation (else fmi2Error, logged).
//! * Mechanics outputs: the instantaneous loads of the last communication point, the
//!   present gear-centre offsets, and per last revolution the mean torque split,
//!   efficiencies and bearing operating points (see `variables::pump_outputs`).
#![forbid(unsafe_code)]

use super::pump_source::{Fidelity, SourceLevel, FIDELITY_VALUES};
use super::{FmiError, FmuModel, StepOutcome};
use crate::config::number;
use crate::model::{
    GeometryError, Inputs, MicromotionMode, MicromotionReport, ModelParameters, OutletCoupling,
    PumpDefinition, PumpModel, SolverStatistics, SurfaceTables, TEMPERATURE_RANGE_K, ZERO_CELSIUS,
};
use crate::variables::{
    pump_outputs, vr, ModelInfo, PumpOutput, PumpView, Value, VarType, PUMP_PARAMETERS,
};
use serde::{Deserialize, Serialize};
use std::any::Any;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

/// Builds the surface tables of a pump at a table step \[rad\].
pub type TableBuilder = fn(&PumpDefinition, f64) -> Result<SurfaceTables, GeometryError>;

/// The Surface Tool (`geometry::build_tables`), through the on-disk cache of
/// `geometry::table_cache`.
pub fn surface_tables(pump: &PumpDefinition, dphi: f64) -> Result<SurfaceTables, GeometryError> {
    crate::model::surface_tables(pump, dphi)
}

/// What the FMI interface holds and evolves besides the model itself: settings, inputs
/// and time (part of every FMU state).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct InterfaceState {
    overrides: BTreeMap<u32, f64>,
    linear: bool,
    pump_file: String,
    file_definition: Option<PumpDefinition>,
    tolerance: Option<f64>,
    start_time: f64,
    /// Time since `start_time` [s]: the model integrates in it, so a large start time costs
    /// no resolution (in absolute time, startTime = 1e12 loses 22 % of shaft.phi over ten
    /// 1e-4 s steps, and at 1e15 no step advances at all).
    elapsed: f64,
    inputs: Inputs,
    /// `outlet.tlm` and the wave variables (`outlet.c`, `outlet.Zc`) of the line.
    tlm: bool,
    wave: (f64, f64),
    /// Initialisation has been left: the model runs.
    initialized: bool,
    /// The Boolean parameter `micromotion`.
    #[serde(default)]
    micromotion: bool,
    /// What the micromotion loop did when initialisation was left.
    #[serde(default)]
    micromotion_report: Option<MicromotionReport>,
    /// The input `fluid.T` \[K\]; None until set (then the pump definition's).
    #[serde(default)]
    temperature: Option<f64>,
    /// The structural parameter `fidelity` and the String parameter `sourceFile`.
    #[serde(default)]
    fidelity: Fidelity,
    #[serde(default)]
    source_file: String,
    /// The inputs of the previous communication step (the source level's linear inputs).
    #[serde(default)]
    previous_inputs: Option<Inputs>,
}

/// Largest number of revolutions per iteration of the micromotion loop at initialisation
/// (the default `--revs` of `gearpump simulate`).
pub const MICROMOTION_REVOLUTIONS: u64 = 30;
/// Periodic steady state of each iteration: relative change of the revolution-mean
/// delivery flow (the default `--steady-tolerance` of `gearpump simulate`).
pub const MICROMOTION_STEADY_TOLERANCE: f64 = 1e-4;

/// An FMU state. The model part is always the portable (serialized) form of
/// [`PumpModel::serialize_state`], in memory too: taking it restarts the
/// live integrator at order one from the same point, and fmi2SetFMUstate and a deserialized
/// copy restart from that point the same way, so the instance that took the state, one set
/// to it and a fresh one given its bytes continue bit for bit. (An in-memory checkpoint kept
/// the BDF history of the order and step in use, which the serialized form cannot carry:
/// the original instance then continued differently from a fresh one.)
type Snapshot = super::snapshot::Snapshot<InterfaceState, Vec<u8>>;

const MAGIC: &[u8; 8] = b"GPFMU01\0";

/// Surface tables shared by the instances of a process (a master with several pumps of the
/// same geometry builds them once): the last few, keyed by builder, geometry and table step.
static TABLES: Mutex<Vec<(String, Arc<SurfaceTables>)>> = Mutex::new(Vec::new());
const TABLES_KEPT: usize = 4;

/// Drop the process's shared surface tables (called when the library is unloaded).
pub fn release_shared_tables() {
    if let Ok(mut cache) = TABLES.try_lock() {
        drop(std::mem::take(&mut *cache));
    }
}

fn cached_tables(key: &str) -> Option<Arc<SurfaceTables>> {
    let cache = TABLES.lock().unwrap_or_else(|e| e.into_inner());
    cache.iter().find(|(k, _)| k == key).map(|(_, t)| t.clone())
}

fn store_tables(key: String, tables: Arc<SurfaceTables>) {
    let mut cache = TABLES.lock().unwrap_or_else(|e| e.into_inner());
    cache.retain(|(k, _)| *k != key);
    cache.push((key, tables));
    if cache.len() > TABLES_KEPT {
        cache.remove(0);
    }
}

/// What a model is built from: the pump definition and the model parameters, with every
/// parameter set through FMI applied.
#[derive(Debug, Clone, PartialEq)]
struct Settings {
    pump: PumpDefinition,
    parameters: ModelParameters,
}

/// The fields of a [`InterfaceState`] that [`PumpFmu::settings_of`] reads (besides the packaged pump,
/// fixed for the instance's life).
#[derive(Debug, Clone, PartialEq)]
struct SettingsSource {
    overrides: BTreeMap<u32, f64>,
    file_definition: Option<PumpDefinition>,
    tolerance: Option<f64>,
    tlm: bool,
    micromotion: bool,
}

impl SettingsSource {
    fn of(layer: &InterfaceState) -> Self {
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

pub struct PumpFmu {
    info: ModelInfo,
    packaged: PumpDefinition,
    table_builder: TableBuilder,
    start_inputs: Inputs,
    start_wave: (f64, f64),
    layer: InterfaceState,
    model: Option<PumpModel>,
    /// Settings the live model was built with, and the layer fields they were derived
    /// from: while those fields stay the same, the settings do too.
    built: Option<Settings>,
    built_from: Option<SettingsSource>,
    events: Vec<String>,
    /// Solver statistics when initialisation was left (the statistics outputs count from
    /// there).
    statistics_base: SolverStatistics,
    /// The outputs of the table and how each is read from the model.
    outputs: Vec<PumpOutput>,
    /// The packaged source table (`resources/source.json`), if the FMU carries one.
    source_resource: Option<PathBuf>,
    /// The `source` / `mean` level, when `fidelity` is not `full`.
    source: Option<SourceLevel>,
}

impl PumpFmu {
    pub fn new(packaged: PumpDefinition, info: ModelInfo) -> Self {
        Self::with_table_builder(packaged, info, surface_tables)
    }

    /// With another source of tables (tests use analytic tables).
    pub fn with_table_builder(
        packaged: PumpDefinition,
        info: ModelInfo,
        table_builder: TableBuilder,
    ) -> Self {
        let start_inputs = Inputs {
            p_inlet: super::start_real(&info, vr::INLET_P),
            p_outlet: super::start_real(&info, vr::OUTLET_P),
            omega: super::start_real(&info, vr::SHAFT_W),
        };
        let start_wave = (
            super::start_real(&info, vr::OUTLET_C),
            super::start_real(&info, vr::OUTLET_ZC),
        );
        let outputs = pump_outputs(packaged.gears.teeth as usize);
        Self {
            info,
            outputs,
            packaged,
            table_builder,
            start_inputs,
            start_wave,
            layer: Self::initial_layer(start_inputs, start_wave),
            model: None,
            built: None,
            built_from: None,
            events: Vec::new(),
            statistics_base: SolverStatistics::default(),
            source_resource: None,
            source: None,
        }
    }

    /// The FMU's packaged source table, for the `source` and `mean` levels.
    pub fn with_source_resource(mut self, path: Option<PathBuf>) -> Self {
        self.source_resource = path;
        self
    }

    /// The source table file of the layer: `sourceFile`, else the packaged one.
    fn source_path(&self, layer: &InterfaceState) -> Result<PathBuf, FmiError> {
        if !layer.source_file.is_empty() {
            return if layer.source_file.starts_with("file:") {
                super::resource_uri::resource_dir(&layer.source_file)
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
    fn ensure_source(&mut self) -> Result<&mut SourceLevel, FmiError> {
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
            VarType::Real => Value::Real(level.real(vr, inputs)),
            VarType::Integer => Value::Integer(level.integer(vr)),
            _ => Value::Boolean(false),
        })
    }

    fn initial_layer(inputs: Inputs, wave: (f64, f64)) -> InterfaceState {
        InterfaceState {
            overrides: BTreeMap::new(),
            linear: false,
            pump_file: String::new(),
            file_definition: None,
            tolerance: None,
            start_time: 0.0,
            elapsed: 0.0,
            inputs,
            tlm: false,
            wave,
            initialized: false,
            micromotion: false,
            micromotion_report: None,
            temperature: None,
            fidelity: Fidelity::Full,
            source_file: String::new(),
            previous_inputs: None,
        }
    }

    fn teeth(&self) -> u32 {
        self.packaged.gears.teeth
    }

    /// Definition and model parameters that the layer state `layer` gives.
    fn settings_of(&self, layer: &InterfaceState) -> Result<Settings, FmiError> {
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

    fn tables_for(&mut self, s: &Settings) -> Result<Arc<SurfaceTables>, FmiError> {
        // Fluid and orifice law do not enter the geometry.
        let mut geometry = s.pump.clone();
        geometry.fluid = Default::default();
        geometry.orifice = Default::default();
        let key = format!(
            "{:p}\n{}\n{:e}",
            self.table_builder as *const (),
            geometry.to_toml_string(),
            s.parameters.table_step
        );
        if let Some(t) = cached_tables(&key) {
            return Ok(t);
        }
        let start = std::time::Instant::now();
        let tables = Arc::new(
            (self.table_builder)(&s.pump, s.parameters.table_step).map_err(FmiError::Tables)?,
        );
        self.events.push(format!(
            "surface tables built: {} samples per revolution, displacement {:.4} cm3/rev, in {:.0} ms",
            tables.samples(),
            tables.displacement_m3 * 1e6,
            start.elapsed().as_secs_f64() * 1e3
        ));
        store_tables(key, tables.clone());
        Ok(tables)
    }

    /// The model of settings `s` at inputs `inputs`, its fluid at the temperature of the
    /// layer's `fluid.T` (the start of its temperature law: a run at a fixed `fluid.T` is the
    /// run of a pump file at that temperature, to the bit).
    fn build_model(&mut self, s: &Settings, inputs: Inputs) -> Result<PumpModel, FmiError> {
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

    /// The settings of the last build, if the layer fields they came from are still the
    /// layer's (then they are what `settings_of` would give).
    fn current_settings(&self) -> Option<&Settings> {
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
    fn ensure_model(&mut self) -> Result<&mut PumpModel, FmiError> {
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
    fn with_model_for<T>(
        &mut self,
        layer: &InterfaceState,
        f: impl FnOnce(&mut PumpModel) -> Result<T, FmiError>,
    ) -> Result<T, FmiError> {
        let s = self.settings_of(layer)?;
        let mut temporary = self.build_model(&s, layer.inputs)?;
        f(&mut temporary)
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
            super::resource_uri::resource_dir(value)?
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

/// Largest time since the start a serialized state may hold [s] (some 30 years: beyond,
/// a state is corrupted, not simulated).
const MAX_ELAPSED: f64 = 1e9;

impl FmuModel for PumpFmu {
    fn info(&self) -> &ModelInfo {
        &self.info
    }

    fn get_real(&mut self, vr: u32) -> Result<f64, FmiError> {
        // The source level's outputs first: a master reads them at every step, and at
        // 1e-4 s steps the searches of the parameter and output tables below cost more
        // than the step itself.
        if let Some(level) = &self.source {
            if let Some(x) = level.provided(vr, self.layer.inputs) {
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

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), FmiError> {
        match vr {
            vr::INLET_P | vr::OUTLET_P | vr::SHAFT_W => self.set_input(vr, value),
            vr::OUTLET_C | vr::OUTLET_ZC => self.set_wave(vr, value),
            vr::FLUID_T => self.set_temperature(value),
            _ => self.set_parameter(vr, value),
        }
    }

    fn get_integer(&mut self, vr: u32) -> Result<i32, FmiError> {
        match self.output(VarType::Integer, vr)? {
            Value::Integer(x) => Ok(x),
            _ => unreachable!("an Integer output reads an Integer"),
        }
    }

    fn set_integer(&mut self, vr: u32, _: i32) -> Result<(), FmiError> {
        self.unknown("Integer", vr)
    }

    fn get_boolean(&mut self, vr: u32) -> Result<bool, FmiError> {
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

    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), FmiError> {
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

    fn get_string(&mut self, vr: u32) -> Result<String, FmiError> {
        match vr {
            vr::PUMP_FILE => Ok(self.layer.pump_file.clone()),
            vr::FIDELITY => Ok(self.layer.fidelity.name().to_string()),
            vr::SOURCE_FILE => Ok(self.layer.source_file.clone()),
            _ => self.unknown("String", vr),
        }
    }

    fn set_string(&mut self, vr: u32, value: &str) -> Result<(), FmiError> {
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

    fn setup_experiment(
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

    fn exit_initialization(&mut self) -> Result<(), FmiError> {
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

    fn time(&self) -> f64 {
        self.layer.start_time + self.layer.elapsed
    }

    fn do_step(&mut self, h: f64) -> Result<StepOutcome, FmiError> {
        if let Some(level) = self.source.as_mut() {
            let inputs = self.layer.inputs;
            let previous = self.layer.previous_inputs.unwrap_or(inputs);
            let tlm = self.layer.tlm.then_some(self.layer.wave);
            return Ok(
                match level.step(h, previous, inputs, self.layer.linear, tlm) {
                    Ok(()) => {
                        self.layer.elapsed += h;
                        self.layer.previous_inputs = Some(inputs);
                        StepOutcome::Completed
                    }
                    Err(e) => StepOutcome::Discarded {
                        last_successful_time: self.layer.start_time + self.layer.elapsed,
                        message: e.to_string(),
                    },
                },
            );
        }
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

    fn reset(&mut self) -> Result<(), FmiError> {
        self.layer = Self::initial_layer(self.start_inputs, self.start_wave);
        self.model = None;
        self.source = None;
        self.built = None;
        self.built_from = None;
        self.statistics_base = SolverStatistics::default();
        Ok(())
    }

    fn snapshot(&mut self) -> Result<Box<dyn Any>, FmiError> {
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

    fn restore(&mut self, snapshot: &dyn Any) -> Result<(), FmiError> {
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

    fn serialize(&mut self, snapshot: &dyn Any) -> Result<Vec<u8>, FmiError> {
        let snap = Snapshot::of(snapshot)?;
        super::snapshot::encode(MAGIC, &self.info.guid, &snap.layer, snap.model.as_deref())
    }

    fn deserialize(&mut self, bytes: &[u8]) -> Result<Box<dyn Any>, FmiError> {
        let (layer, model_bytes) =
            super::snapshot::decode::<InterfaceState>(MAGIC, "GearPump", &self.info.guid, bytes)?;
        let implausible = |e: FmiError| FmiError::Implausible(Box::new(e));
        self.check_layer(&layer).map_err(implausible)?;
        super::snapshot::check_presence(layer.initialized, model_bytes).map_err(implausible)?;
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

    fn take_events(&mut self) -> Vec<String> {
        std::mem::take(&mut self.events)
    }

    fn save_settings(&self) -> Box<dyn Any> {
        Box::new(self.layer.clone())
    }

    fn restore_settings(&mut self, saved: Box<dyn Any>) {
        if let Ok(layer) = saved.downcast::<InterfaceState>() {
            // A set before initialisation may have dropped the model; it is rebuilt from
            // the restored layer when next needed, as it was.
            self.layer = *layer;
        }
    }
}
