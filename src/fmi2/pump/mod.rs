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
//!
//! The adapter is split by what each part does: `build` (the settings a model is built
//! from, and building it), `tables` (the surface tables shared by a process's instances),
//! `access` (get and set by value reference), `step` (initialisation and the communication
//! step), `state` (FMU state snapshots and their bytes). The [`FmuModel`] impl below only
//! dispatches to them.
#![forbid(unsafe_code)]

mod access;
mod build;
mod state;
mod step;
mod tables;

pub use tables::{release_shared_tables, surface_tables, TableBuilder};

use super::pump_source::{Fidelity, SourceLevel};
use super::{FmiError, FmuModel, StepOutcome};
use crate::model::{Inputs, MicromotionReport, PumpDefinition, PumpModel, SolverStatistics};
use crate::variables::{pump_outputs, vr, ModelInfo, PumpOutput};
use build::{Settings, SettingsSource};
use serde::{Deserialize, Serialize};
use std::any::Any;
use std::collections::BTreeMap;
use std::path::PathBuf;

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
}

impl FmuModel for PumpFmu {
    fn info(&self) -> &ModelInfo {
        &self.info
    }

    fn get_real(&mut self, vr: u32) -> Result<f64, FmiError> {
        PumpFmu::get_real(self, vr)
    }

    fn ready_real(&self, vr: u32) -> Option<f64> {
        self.source.as_ref()?.provided(vr, &self.layer.inputs)
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), FmiError> {
        PumpFmu::set_real(self, vr, value)
    }

    fn get_integer(&mut self, vr: u32) -> Result<i32, FmiError> {
        PumpFmu::get_integer(self, vr)
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), FmiError> {
        PumpFmu::set_integer(self, vr, value)
    }

    fn get_boolean(&mut self, vr: u32) -> Result<bool, FmiError> {
        PumpFmu::get_boolean(self, vr)
    }

    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), FmiError> {
        PumpFmu::set_boolean(self, vr, value)
    }

    fn get_string(&mut self, vr: u32) -> Result<String, FmiError> {
        PumpFmu::get_string(self, vr)
    }

    fn set_string(&mut self, vr: u32, value: &str) -> Result<(), FmiError> {
        PumpFmu::set_string(self, vr, value)
    }

    fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<Option<String>, FmiError> {
        PumpFmu::setup_experiment(self, tolerance, start, stop)
    }

    fn exit_initialization(&mut self) -> Result<(), FmiError> {
        PumpFmu::exit_initialization(self)
    }

    fn time(&self) -> f64 {
        PumpFmu::time(self)
    }

    fn do_step(&mut self, h: f64) -> Result<StepOutcome, FmiError> {
        PumpFmu::do_step(self, h)
    }

    fn reset(&mut self) -> Result<(), FmiError> {
        PumpFmu::reset(self)
    }

    fn snapshot(&mut self) -> Result<Box<dyn Any>, FmiError> {
        PumpFmu::snapshot(self)
    }

    fn restore(&mut self, snapshot: &dyn Any) -> Result<(), FmiError> {
        PumpFmu::restore(self, snapshot)
    }

    fn serialize(&mut self, snapshot: &dyn Any) -> Result<Vec<u8>, FmiError> {
        PumpFmu::serialize(self, snapshot)
    }

    fn deserialize(&mut self, bytes: &[u8]) -> Result<Box<dyn Any>, FmiError> {
        PumpFmu::deserialize(self, bytes)
    }

    fn take_events(&mut self) -> Vec<String> {
        std::mem::take(&mut self.events)
    }

    fn has_events(&self) -> bool {
        !self.events.is_empty()
    }

    fn save_settings(&self) -> Box<dyn Any> {
        PumpFmu::save_settings(self)
    }

    fn restore_settings(&mut self, saved: Box<dyn Any>) {
        PumpFmu::restore_settings(self, saved)
    }
}
