//! The one table of FMU variables: value reference, name, type, causality, variability,
//! initial, start, unit and description. The FFI layer (`fmi2`) resolves value references
//! through it and checks who may set what when; the modelDescription writer (`fmu`) prints
//! it. Nothing else declares a variable.
//!
//! Parameters ([`PUMP_PARAMETERS`], [`LINE_PARAMETERS`]) carry how they are read from and
//! written to the definition; outputs ([`pump_outputs`]) carry how they are read from the
//! model ([`PumpView`]): the FMU's getters, `gearpump simulate`'s summary and the runs of
//! the packaged FMU all read them from there.
//!
//! The GearPump table is built from the packaged pump definition: the chamber-pressure
//! arrays `pG[1..z]`, `pN[1..z]` are sized by its tooth count `z`, and the parameters' start
//! values are the definition's values in SI units. The GUID is a UUID v5 of the model name,
//! the crate version and this whole table, so a description and a binary agree exactly
//! when their GUIDs do.
#![forbid(unsafe_code)]

use crate::config::units::{BAR, CM3, DEG, L_PER_MIN, PER_BAR, REV_PER_MIN, UM};
use crate::config::PumpDefinition;
use crate::line::LineParams;
use crate::mechanics::micromotion::{MicromotionReport, BEARINGS_PER_GEAR};
use crate::model::{GearMeanLoads, ModelParameters, PumpModel, RevolutionStats};
use crate::solver::SolverStatistics;
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// FMI 2.0 base types of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
}

impl VarType {
    pub fn xml_name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

impl Causality {
    pub fn xml_name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::Independent => "independent",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

impl Variability {
    pub fn xml_name(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

impl Initial {
    pub fn xml_name(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

/// A start value, of the variable's type.
#[derive(Debug, Clone, PartialEq)]
pub enum Start {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

/// One FMU variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub vr: u32,
    pub name: String,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    /// `None` = the attribute is left out (the default of FMI 2.0 Table 1 applies; inputs
    /// must not carry it).
    pub initial: Option<Initial>,
    pub start: Option<Start>,
    /// Name of a unit of [`UNITS`] (Real only).
    pub unit: Option<&'static str>,
    pub display_unit: Option<&'static str>,
    pub description: String,
}

/// A unit definition: the SI base-unit exponents and its display units.
#[derive(Debug, Clone, PartialEq)]
pub struct UnitDefinition {
    pub name: &'static str,
    /// Exponents of kg, m, s, A, K, mol, cd, rad.
    pub base: [(&'static str, i32); 8],
    /// (name, factor, offset): display = factor * value + offset (FMI 2.0 2.2.2).
    pub display: &'static [(&'static str, f64, f64)],
}

const fn unit(
    name: &'static str,
    kg: i32,
    m: i32,
    s: i32,
    rad: i32,
    display: &'static [(&'static str, f64, f64)],
) -> UnitDefinition {
    UnitDefinition {
        name,
        base: [
            ("kg", kg),
            ("m", m),
            ("s", s),
            ("A", 0),
            ("K", 0),
            ("mol", 0),
            ("cd", 0),
            ("rad", rad),
        ],
        display,
    }
}

/// Every unit the tables use. The display units and their factors are those of
/// [`crate::config::units`] (the same definitions convert the parameters below and the
/// CLI's figures).
pub const UNITS: &[UnitDefinition] = &[
    unit("Pa", 1, -1, -2, 0, &[(BAR.name, BAR.factor, 0.0)]),
    unit(
        "m3/s",
        0,
        3,
        -1,
        0,
        &[(L_PER_MIN.name, L_PER_MIN.factor, 0.0)],
    ),
    unit("m3", 0, 3, 0, 0, &[(CM3.name, CM3.factor, 0.0)]),
    unit(
        "rad/s",
        0,
        0,
        -1,
        1,
        &[(REV_PER_MIN.name, REV_PER_MIN.factor, 0.0)],
    ),
    unit("rad", 0, 0, 0, 1, &[(DEG.name, DEG.factor, 0.0)]),
    unit("N.m", 1, 2, -2, 0, &[]),
    unit("kg/m3", 1, -3, 0, 0, &[]),
    unit("Pa.s", 1, -1, -1, 0, &[]),
    unit("m", 0, 1, 0, 0, &[(UM.name, UM.factor, 0.0)]),
    unit("1/Pa", -1, 1, 2, 0, &[(PER_BAR.name, PER_BAR.factor, 0.0)]),
    unit("1", 0, 0, 0, 0, &[]),
    unit("N", 1, 1, -2, 0, &[]),
    unit("Pa.s/m3", 1, -4, -1, 0, &[]),
    unit("m/s", 0, 1, -1, 0, &[]),
    unit("s", 0, 0, 1, 0, &[]),
];

/// Model-level facts printed into the description and checked at instantiation.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelInfo {
    pub model_name: &'static str,
    pub model_identifier: &'static str,
    pub description: String,
    pub version: &'static str,
    pub variables: Vec<Variable>,
    /// (start, stop, tolerance, step) of the DefaultExperiment.
    pub default_experiment: (f64, f64, f64, f64),
    pub guid: String,
}

/// Log categories, named as FMI 2.0 section 2.2.4 recommends.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logEvents",
        "Instantiation, parameters applied, tables built, revolutions",
    ),
    ("logStatusWarning", "Calls that returned fmi2Warning"),
    (
        "logStatusDiscard",
        "Calls that returned fmi2Discard (a step the solver could not complete)",
    ),
    (
        "logStatusError",
        "Calls that returned fmi2Error (refused calls, invalid values)",
    ),
    (
        "logStatusFatal",
        "Calls that returned fmi2Fatal (internal errors)",
    ),
    ("logAll", "Every message"),
];

/// Namespace of the GUIDs (a fixed random UUID: the GUIDs of this crate never collide with
/// v5 UUIDs of other namespaces).
const GUID_NAMESPACE: uuid::Uuid = uuid::uuid!("6f1c2a4e-93b8-4d1e-a7c5-2f0e8b9d3c11");

impl ModelInfo {
    /// UUID v5 over the identifier, the version and a canonical print of every variable.
    fn compute_guid(model_identifier: &str, version: &str, variables: &[Variable]) -> String {
        let mut text = format!("{model_identifier}\n{version}\n");
        for v in variables {
            let _ = writeln!(
                text,
                "{}|{}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}",
                v.vr,
                v.name,
                v.ty,
                v.causality,
                v.variability,
                v.initial,
                v.start,
                v.unit,
                v.display_unit
            );
        }
        format!(
            "{{{}}}",
            uuid::Uuid::new_v5(&GUID_NAMESPACE, text.as_bytes())
        )
    }

    /// The variable of type `ty` with value reference `vr`.
    pub fn find(&self, ty: VarType, vr: u32) -> Option<&Variable> {
        self.variables.iter().find(|v| v.ty == ty && v.vr == vr)
    }
}

// Value references of the GearPump model (per type).
pub mod vr {
    pub const INLET_P: u32 = 1;
    pub const OUTLET_P: u32 = 2;
    pub const SHAFT_W: u32 = 3;
    pub const OUTLET_Q: u32 = 10;
    pub const INLET_Q: u32 = 11;
    pub const OUTLET_Q_AVG: u32 = 12;
    pub const INLET_Q_AVG: u32 = 13;
    pub const OUTLET_V: u32 = 14;
    pub const SHAFT_TAU: u32 = 15;
    pub const SHAFT_PHI: u32 = 16;
    pub const Q_MEAN: u32 = 20;
    pub const ETA_V: u32 = 21;
    pub const FLOW_NONUNIFORMITY: u32 = 22;
    pub const P_CHAMBER_MAX: u32 = 23;
    /// Released gas of the last completed revolution (`fluid.rs`).
    pub const GAS_FRACTION_MAX: u32 = 24;
    pub const GAS_RELEASE_SPAN: u32 = 25;
    /// `pG[k+1]` has `PG0 + k`, `pN[k+1]` has `PN0 + k` (k < z <= 999).
    pub const PG0: u32 = 1000;
    pub const PN0: u32 = 2000;
    /// Real inputs `outlet.c` and `outlet.Zc`: the transmission-line wave variables of the
    /// line at the pump's outlet, used when `outlet.tlm` is true.
    pub const OUTLET_C: u32 = 4;
    pub const OUTLET_ZC: u32 = 5;
    /// Boolean parameter `inputs.linear`.
    pub const INPUTS_LINEAR: u32 = 1;
    /// Boolean parameter `micromotion`.
    pub const MICROMOTION: u32 = 2;
    /// Boolean parameter `outlet.tlm`: outlet coupled as a transmission line (c, Zc) instead
    /// of the prescribed pressure `outlet.p`.
    pub const OUTLET_TLM: u32 = 3;
    /// String parameter `pumpFile`.
    pub const PUMP_FILE: u32 = 1;

    // Mechanics outputs (Real): instantaneous, at the communication point.
    pub const G_FX: u32 = 30;
    pub const G_FY: u32 = 31;
    pub const N_FX: u32 = 32;
    pub const N_FY: u32 = 33;
    pub const G_FZ: u32 = 34;
    pub const N_FZ: u32 = 35;
    pub const CONTACT_F: u32 = 36;
    pub const SHAFT_TAU_PRESSURE: u32 = 37;
    pub const G_CENTRE_X: u32 = 38;
    pub const G_CENTRE_Y: u32 = 39;
    pub const N_CENTRE_X: u32 = 40;
    pub const N_CENTRE_Y: u32 = 41;
    // Mechanics and flow outputs (Real) of the last completed revolution.
    pub const TAU_MEAN: u32 = 50;
    pub const TAU_PRESSURE_MEAN: u32 = 51;
    pub const TAU_FRICTION_MEAN: u32 = 52;
    pub const ETA_HM: u32 = 53;
    pub const ETA_TOTAL: u32 = 54;
    pub const CONTACT_F_MEAN: u32 = 55;
    pub const Q_SUCTION_MEAN: u32 = 56;
    pub const P_CHAMBER_MIN: u32 = 57;
    pub const MASS_BALANCE_ERROR: u32 = 58;
    pub const DISPLACEMENT: u32 = 59;
    pub const TAU_BEARING_MEAN: u32 = 80;
    pub const TAU_MESH_MEAN: u32 = 81;
    /// Bearing outputs of G: `G_BEARING + k`, of N: `N_BEARING + k`, k one of the
    /// `BEARING_*` offsets.
    pub const G_BEARING: u32 = 60;
    pub const N_BEARING: u32 = 70;
    pub const BEARING_LOAD: u32 = 0;
    pub const BEARING_ANGLE: u32 = 1;
    pub const BEARING_ECCENTRICITY: u32 = 2;
    pub const BEARING_ATTITUDE: u32 = 3;
    pub const BEARING_H_MIN: u32 = 4;
    pub const BEARING_AXIAL_MEAN: u32 = 5;
    // Integer outputs.
    pub const REVOLUTIONS: u32 = 30;
    pub const MICROMOTION_ITERATIONS: u32 = 31;
    pub const SOLVER_STEPS: u32 = 32;
    pub const SOLVER_RHS: u32 = 33;
    pub const SOLVER_JACOBIANS: u32 = 34;
    pub const SOLVER_ERROR_TEST_FAILURES: u32 = 35;
    // Boolean outputs.
    pub const MICROMOTION_CONVERGED: u32 = 30;
    pub const G_BEARING_CARRIED: u32 = 31;
    pub const N_BEARING_CARRIED: u32 = 32;
    pub const FLOWS_WINDOWED: u32 = 33;
}

/// What a Real parameter of the GearPump model sets: the pump definition (engineering
/// units, converted here) or the model parameters (SI).
pub struct PumpParameter {
    pub vr: u32,
    pub name: &'static str,
    pub unit: &'static str,
    pub display_unit: Option<&'static str>,
    pub description: &'static str,
    /// The value \[SI\] in a definition and model parameters.
    pub get: fn(&PumpDefinition, &ModelParameters) -> f64,
    /// Write the value \[SI\] into them.
    pub set: fn(&mut PumpDefinition, &mut ModelParameters, f64),
}

/// The Real parameters of the GearPump model, in one place: name, unit, description and
/// the mapping to the pump definition (whose defaults are the start values).
pub const PUMP_PARAMETERS: &[PumpParameter] = &[
    PumpParameter {
        vr: 100,
        name: "fluid.rho",
        unit: "kg/m3",
        display_unit: None,
        description: "Liquid density at atmospheric pressure",
        get: |d, _| d.fluid.density_kg_m3,
        set: |d, _, v| d.fluid.density_kg_m3 = v,
    },
    PumpParameter {
        vr: 101,
        name: "fluid.mu",
        unit: "Pa.s",
        display_unit: None,
        description: "Dynamic viscosity at atmospheric pressure",
        get: |d, _| d.fluid.viscosity_pa_s,
        set: |d, _, v| d.fluid.viscosity_pa_s = v,
    },
    PumpParameter {
        vr: 102,
        name: "fluid.beta0",
        unit: "Pa",
        display_unit: Some(BAR.name),
        description: "Liquid bulk modulus at zero gauge pressure",
        get: |d, _| BAR.to_si(d.fluid.bulk_modulus_bar),
        set: |d, _, v| d.fluid.bulk_modulus_bar = BAR.from_si(v),
    },
    PumpParameter {
        vr: 103,
        name: "fluid.K_beta",
        unit: "1",
        display_unit: None,
        description: "Bulk-modulus pressure coefficient (beta = beta0 + K_beta p)",
        get: |d, _| d.fluid.bulk_modulus_pressure_coefficient,
        set: |d, _, v| d.fluid.bulk_modulus_pressure_coefficient = v,
    },
    PumpParameter {
        vr: 104,
        name: "fluid.air_fraction",
        unit: "1",
        display_unit: None,
        description: "Volume fraction of undissolved air at atmospheric pressure",
        get: |d, _| d.fluid.air_volume_fraction,
        set: |d, _, v| d.fluid.air_volume_fraction = v,
    },
    PumpParameter {
        vr: 105,
        name: "fluid.p_vapour",
        unit: "Pa",
        display_unit: Some(BAR.name),
        description: "Vapour (saturation) pressure, absolute",
        get: |d, _| BAR.to_si(d.fluid.vapour_pressure_bar),
        set: |d, _, v| d.fluid.vapour_pressure_bar = BAR.from_si(v),
    },
    PumpParameter {
        vr: 106,
        name: "fluid.alpha_mu",
        unit: "1/Pa",
        display_unit: Some(PER_BAR.name),
        description: "Viscosity-pressure coefficient of the Barus law mu = mu0 exp(alpha p)",
        get: |d, _| PER_BAR.to_si(d.fluid.viscosity_pressure_coefficient_per_bar),
        set: |d, _, v| d.fluid.viscosity_pressure_coefficient_per_bar = PER_BAR.from_si(v),
    },
    PumpParameter {
        vr: 107,
        name: "fluid.gas_fraction",
        unit: "1",
        display_unit: None,
        description: "Mass of gas dissolved per mass of oil at saturation, released in equilibrium (Henry's law) below fluid.p_gas_sat",
        get: |d, _| d.fluid.dissolved_gas_mass_fraction,
        set: |d, _, v| d.fluid.dissolved_gas_mass_fraction = v,
    },
    PumpParameter {
        vr: 108,
        name: "fluid.p_gas_sat",
        unit: "Pa",
        display_unit: Some(BAR.name),
        description: "Gas saturation pressure (dissolved-gas reference pressure), absolute",
        get: |d, _| BAR.to_si(d.fluid.dissolved_gas_reference_pressure_bar),
        set: |d, _, v| d.fluid.dissolved_gas_reference_pressure_bar = BAR.from_si(v),
    },
    PumpParameter {
        vr: 110,
        name: "gap.tip",
        unit: "m",
        display_unit: Some(UM.name),
        description: "Radial gap between tooth tips and housing bore, gears centred",
        get: |d, _| UM.to_si(d.housing.tip_gap_um),
        set: |d, _, v| d.housing.tip_gap_um = UM.from_si(v),
    },
    PumpParameter {
        vr: 111,
        name: "gap.lateral",
        unit: "m",
        display_unit: Some(UM.name),
        description: "Axial gap between gear side faces and each wear plate",
        get: |d, _| UM.to_si(d.housing.lateral_gap_um),
        set: |d, _, v| d.housing.lateral_gap_um = UM.from_si(v),
    },
    PumpParameter {
        vr: 120,
        name: "orifice.Cd_max",
        unit: "1",
        display_unit: None,
        description: "Maximum discharge coefficient of the orifice law (Eq. 3)",
        get: |d, _| d.orifice.discharge_coefficient_max,
        set: |d, _, v| d.orifice.discharge_coefficient_max = v,
    },
    PumpParameter {
        vr: 121,
        name: "orifice.lambda_crit",
        unit: "1",
        display_unit: None,
        description: "Critical flow number of the orifice law (Eq. 3)",
        get: |d, _| d.orifice.critical_flow_number,
        set: |d, _, v| d.orifice.critical_flow_number = v,
    },
    PumpParameter {
        vr: 130,
        name: "solver.rtol",
        unit: "1",
        display_unit: None,
        description: "Relative tolerance of the chamber pressures (BDF error control)",
        get: |_, p| p.rtol,
        set: |_, p, v| p.rtol = v,
    },
    PumpParameter {
        vr: 131,
        name: "solver.table_step",
        unit: "rad",
        display_unit: Some(DEG.name),
        description: "Shaft-angle spacing of the surface tables",
        get: |_, p| p.table_step,
        set: |_, p, v| p.table_step = v,
    },
];

/// Model identifier of the pump FMU (the shared library is `GearPump.so`).
pub const PUMP_MODEL_IDENTIFIER: &str = "GearPump";

fn real(
    vr: u32,
    name: impl Into<String>,
    causality: Causality,
    variability: Variability,
    unit: &'static str,
    description: impl Into<String>,
) -> Variable {
    let initial = match causality {
        Causality::Output => Some(Initial::Calculated),
        Causality::Parameter => Some(Initial::Exact),
        _ => None,
    };
    Variable {
        vr,
        name: name.into(),
        ty: VarType::Real,
        causality,
        variability,
        initial,
        start: None,
        unit: Some(unit),
        display_unit: None,
        description: description.into(),
    }
}

// ---- GearPump outputs ----------------------------------------------------------------------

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
type ModelRead = fn(&PumpView) -> f64;
/// Reads a Real output of gear `g` (0 = G, 1 = N) from a view.
type GearRead = fn(&PumpView, usize) -> f64;
/// A row of a group of Real outputs: value reference, name, unit, display unit,
/// description, reader.
type Row<'a, D, R> = (u32, &'a str, &'a str, Option<&'a str>, D, R);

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

/// A statistic of the last completed revolution, 0 before the first.
fn per_rev(v: &PumpView, f: fn(&RevolutionStats) -> f64) -> f64 {
    v.model.last_revolution().map(f).unwrap_or(0.0)
}

/// The revolution-mean loads of gear `g` (0 = G, 1 = N).
fn gear_mean(r: &RevolutionStats, g: usize) -> &GearMeanLoads {
    if g == 0 {
        &r.loads.drive
    } else {
        &r.loads.driven
    }
}

/// A quantity of the last revolution's mean loads of gear `g`, 0 before the first.
fn per_rev_gear(v: &PumpView, g: usize, f: fn(&GearMeanLoads) -> f64) -> f64 {
    v.model
        .last_revolution()
        .map(|r| f(gear_mean(r, g)))
        .unwrap_or(0.0)
}

/// The loads of gear `g` at the communication point.
fn gear_now<'a>(v: &'a PumpView, g: usize) -> &'a crate::mechanics::loads::GearLoads {
    let loads = &v.model.outputs().loads;
    if g == 0 {
        &loads.drive
    } else {
        &loads.driven
    }
}

/// A solver counter since initialisation was left.
fn since_start(v: &PumpView, f: fn(&SolverStatistics) -> u64) -> u64 {
    f(&v.model.statistics()).saturating_sub(f(&v.statistics_base))
}

/// Every output of the GearPump model for a pump of `z` teeth, in the order of the
/// description: the flows and the chamber pressures, then (issue 5 item 4) the mechanics
/// and the per-revolution outputs beyond the flow statistics, with the Integer and Boolean
/// outputs (micromotion, solver statistics).
///
/// The gear forces are given as fixed-frame (x, y) components of the net radial force on
/// each gear (the load its two journal bearings carry together), not as magnitude and
/// angle: components are continuous signals (an angle jumps by 2 pi across -x and is
/// undefined at zero load), add linearly (a housing or structural model sums them) and
/// can be filtered or transformed (FFT) directly. The magnitude and direction of the mean
/// load per bearing are given per revolution, as for the bearing design.
///
/// The bearing operating point (eccentricity, attitude angle, minimum film) is that of the
/// last revolution's mean load: the model places the journals by the steady Reynolds table
/// under the revolution-averaged load (`mechanics::micromotion`), and applying that table to
/// the instantaneous load would give an eccentricity the model's centres do not have
/// (squeeze-film dynamics are not modelled).
pub fn pump_outputs(z: usize) -> Vec<PumpOutput> {
    use Causality::Output;
    use Variability::{Continuous, Discrete};
    let mut v = Vec::new();
    let out = |vr, name: &str, var, unit, display, desc: String, read| PumpOutput {
        variable: Variable {
            display_unit: display,
            ..real(vr, name, Output, var, unit, desc)
        },
        read,
    };
    v.push(out(
        vr::OUTLET_Q,
        "outlet.Q",
        Continuous,
        "m3/s",
        Some(L_PER_MIN.name),
        "Delivery flow into the outlet port at the communication point: volume delivered since the latest table sample at least one table step (solver.table_step of rotation) back, over that time (robust to the solver tolerance; the orifice flow itself with the shaft stopped)".into(),
        Read::Real(|v| v.model.outputs().delivery_flow),
    ));
    v.push(out(
        vr::INLET_Q,
        "inlet.Q",
        Continuous,
        "m3/s",
        Some(L_PER_MIN.name),
        "Suction flow from the inlet port at the communication point: volume sucked since the latest table sample at least one table step back, over that time".into(),
        Read::Real(|v| v.model.outputs().suction_flow),
    ));
    v.push(out(
        vr::OUTLET_Q_AVG,
        "outlet.Q_avg",
        Continuous,
        "m3/s",
        Some(L_PER_MIN.name),
        "Delivery flow averaged over the last communication step".into(),
        Read::Real(|v| v.model.outputs().delivery_flow_avg),
    ));
    v.push(out(
        vr::INLET_Q_AVG,
        "inlet.Q_avg",
        Continuous,
        "m3/s",
        Some(L_PER_MIN.name),
        "Suction flow averaged over the last communication step".into(),
        Read::Real(|v| v.model.outputs().suction_flow_avg),
    ));
    v.push(out(
        vr::OUTLET_V,
        "outlet.V",
        Continuous,
        "m3",
        Some(CM3.name),
        "Volume delivered since the start".into(),
        Read::Real(|v| v.model.outputs().delivered_volume),
    ));
    v.push(out(
        vr::SHAFT_TAU,
        "shaft.tau",
        Continuous,
        "N.m",
        None,
        "Shaft torque (pressure, gap, bearing and teeth-contact friction, Eq. 12-13)".into(),
        Read::Real(|v| v.model.outputs().torque),
    ));
    v.push(out(
        vr::SHAFT_PHI,
        "shaft.phi",
        Continuous,
        "rad",
        Some(DEG.name),
        "Driving-shaft angle, accumulated since the start".into(),
        Read::Real(|v| v.model.outputs().shaft_angle),
    ));
    v.push(out(
        vr::Q_MEAN,
        "Q_mean",
        Discrete,
        "m3/s",
        Some(L_PER_MIN.name),
        "Mean delivery flow of the last completed revolution (0 before the first)".into(),
        Read::Real(|v| per_rev(v, |r| r.mean_delivery_flow)),
    ));
    v.push(out(
        vr::ETA_V,
        "eta_v",
        Discrete,
        "1",
        None,
        "Volumetric efficiency of the last completed revolution (0 before the first)".into(),
        Read::Real(|v| per_rev(v, |r| r.volumetric_efficiency)),
    ));
    v.push(out(
        vr::FLOW_NONUNIFORMITY,
        "flow_nonuniformity",
        Discrete,
        "1",
        None,
        "(max - min) / mean delivery flow over the last completed revolution (0 before the first)"
            .into(),
        Read::Real(|v| per_rev(v, |r| r.flow_nonuniformity)),
    ));
    v.push(out(
        vr::P_CHAMBER_MAX,
        "p_chamber_max",
        Discrete,
        "Pa",
        Some(BAR.name),
        "Highest chamber pressure over the last completed revolution (0 before the first)".into(),
        Read::Real(|v| per_rev(v, |r| r.max_chamber_pressure)),
    ));
    for (g, (array, vr0, long)) in [("pG", vr::PG0, "driving"), ("pN", vr::PN0, "driven")]
        .into_iter()
        .enumerate()
    {
        for k in 0..z {
            v.push(out(
                vr0 + k as u32,
                &format!("{array}[{}]", k + 1),
                Continuous,
                "Pa",
                Some(BAR.name),
                format!(
                    "Pressure of tooth-space volume {} of the {long} gear",
                    k + 1
                ),
                Read::Chamber(g * z + k),
            ));
        }
    }
    let frame = "fixed frame: x along the line of centres from G to N, y towards the outlet";
    let gears = [
        (0, "G", vr::G_FX, vr::G_FY, vr::G_FZ, "driving gear G"),
        (1, "N", vr::N_FX, vr::N_FY, vr::N_FZ, "driven gear N"),
    ];
    for (g, gear, fx, fy, fz, long) in gears {
        let components: [(u32, &str, GearRead); 2] = [
            (fx, "x", |v, g| gear_now(v, g).total_force()[0]),
            (fy, "y", |v, g| gear_now(v, g).total_force()[1]),
        ];
        for (vr, axis, read) in components {
            v.push(out(
                vr,
                &format!("{gear}.F_{axis}"),
                Continuous,
                "N",
                None,
                format!(
                    "Net radial force on the {long}, {axis} component ({frame}), at the communication point: pressure, friction and contact (Eq. 67-68); the load its two journal bearings carry together"
                ),
                Read::GearReal(g, read),
            ));
        }
        v.push(out(
            fz,
            &format!("{gear}.F_z"),
            Continuous,
            "N",
            None,
            format!(
                "Net axial force on the {long} at the communication point (Eq. 69), + towards the rear plate; 0 for spur gears"
            ),
            Read::GearReal(g, |v, g| gear_now(v, g).total_axial()),
        ));
    }
    v.push(out(
        vr::CONTACT_F,
        "contact.F",
        Continuous,
        "N",
        None,
        "Teeth contact force along the transverse line of action at the communication point (Eq. 63), positive when G drives N".into(),
        Read::Real(|v| v.model.outputs().loads.contact_force),
    ));
    v.push(out(
        vr::SHAFT_TAU_PRESSURE,
        "shaft.tau_pressure",
        Continuous,
        "N.m",
        None,
        "Pressure part of the shaft torque at the communication point (Eq. 12-13; shaft.tau minus the friction of the gaps)".into(),
        Read::Real(|v| v.model.outputs().pressure_torque),
    ));
    for (g, gear, cx, cy, long) in [
        (0, "G", vr::G_CENTRE_X, vr::G_CENTRE_Y, "driving gear G"),
        (1, "N", vr::N_CENTRE_X, vr::N_CENTRE_Y, "driven gear N"),
    ] {
        let components: [(u32, &str, GearRead); 2] = [
            (cx, "x", |v, g| v.model.centre_offsets()[g][0]),
            (cy, "y", |v, g| v.model.centre_offsets()[g][1]),
        ];
        for (vr, axis, read) in components {
            v.push(out(
                vr,
                &format!("{gear}.centre.{axis}"),
                Continuous,
                "m",
                Some(UM.name),
                format!(
                    "Offset of the {long}'s centre from its bore centre, {axis} component ({frame}); 0 with fixed centres (micromotion = false)"
                ),
                Read::GearReal(g, read),
            ));
        }
    }
    let per_revolution = "of the last completed revolution (0 before the first)";
    let revolution: [Row<&str, ModelRead>; 13] = [
        (vr::TAU_MEAN, "tau_mean", "N.m", None, "Mean shaft torque (Eq. 12-13: pressure, gap, bearing and teeth-contact friction; neglected: churning, gear inertia)", |v| per_rev(v, |r| r.mean_torque)),
        (vr::TAU_PRESSURE_MEAN, "tau_pressure_mean", "N.m", None, "Mean pressure part of the shaft torque", |v| per_rev(v, |r| r.loads.mean_pressure_torque)),
        (vr::TAU_FRICTION_MEAN, "tau_friction_mean", "N.m", None, "Mean gap-friction part of the shaft torque (tip, side and radial gaps, Eq. 29-41)", |v| per_rev(v, |r| r.loads.mean_friction_torque)),
        (vr::TAU_BEARING_MEAN, "tau_bearing_mean", "N.m", None, "Mean journal-bearing friction part of the shaft torque (M_bear of Eq. 12, four bearings, Reynolds film)", |v| per_rev(v, |r| r.loads.mean_bearing_friction_torque)),
        (vr::TAU_MESH_MEAN, "tau_mesh_mean", "N.m", None, "Mean teeth-contact friction part of the shaft torque (M_EHL of Eq. 12, Benedict-Kelley friction coefficient)", |v| per_rev(v, |r| r.loads.mean_mesh_friction_torque)),
        (vr::ETA_HM, "eta_hm", "1", None, "Hydromechanical efficiency (p_out - p_in) D / (2 pi tau_mean)", |v| per_rev(v, |r| r.loads.hydromechanical_efficiency)),
        (vr::ETA_TOTAL, "eta_total", "1", None, "Total efficiency (p_out - p_in) Q_mean / (tau_mean omega)", |v| per_rev(v, |r| r.loads.total_efficiency)),
        (vr::CONTACT_F_MEAN, "contact.F_mean", "N", None, "Mean teeth contact force along the line of action (Eq. 63)", |v| per_rev(v, |r| r.loads.mean_contact_force)),
        (vr::Q_SUCTION_MEAN, "Q_suction_mean", "m3/s", Some(L_PER_MIN.name), "Mean suction flow", |v| per_rev(v, |r| r.mean_suction_flow)),
        (vr::P_CHAMBER_MIN, "p_chamber_min", "Pa", Some(BAR.name), "Lowest chamber pressure", |v| per_rev(v, |r| r.min_chamber_pressure)),
        (vr::MASS_BALANCE_ERROR, "mass_balance_error", "1", None, "Mass balance (m_in - m_out - m_drain - change of stored mass) / m_out", |v| per_rev(v, |r| r.mass_balance_error)),
        (vr::GAS_FRACTION_MAX, "gas_fraction_max", "1", None, "Largest volume fraction of released gas (dissolved gas out of solution below its saturation pressure, with the vapour in its bubbles) of any chamber", |v| per_rev(v, |r| r.max_released_gas_fraction)),
        (vr::GAS_RELEASE_SPAN, "gas_release_span", "rad", Some(DEG.name), "Longest shaft-angle span over which one chamber holds released gas", |v| per_rev(v, |r| r.released_gas_span)),
    ];
    for (vr, name, unit, display, what, read) in revolution {
        v.push(out(
            vr,
            name,
            Discrete,
            unit,
            display,
            format!("{what}, {per_revolution}"),
            Read::Real(read),
        ));
    }
    v.push(out(
        vr::DISPLACEMENT,
        "displacement",
        Discrete,
        "m3",
        Some(CM3.name),
        "Geometric displacement per revolution of the surface tables (theoretical flow = displacement * shaft.w / (2 pi))".into(),
        Read::Real(|v| v.model.displacement()),
    ));
    for (g, gear, base, long) in [
        (0, "G", vr::G_BEARING, "driving gear G"),
        (1, "N", vr::N_BEARING, "driven gear N"),
    ] {
        let film = "under the mean load (steady Reynolds table); eccentricity 1 and film 0 when no film carries it (bearing.carried = false)";
        let bearing: [Row<String, GearRead>; 6] = [
            (vr::BEARING_LOAD, "bearing.F", "N", None, format!("Mean load on each of the two journal bearings of the {long}"),
                |v, g| per_rev_gear(v, g, |m| m.force[0].hypot(m.force[1]) / BEARINGS_PER_GEAR)),
            (vr::BEARING_ANGLE, "bearing.angle", "rad", Some(DEG.name), format!("Direction of the mean load on the bearings of the {long}, from +x towards +y ({frame})"),
                |v, g| per_rev_gear(v, g, |m| m.force[1].atan2(m.force[0]))),
            // No film carries the load: the journal touches its bearing.
            (vr::BEARING_ECCENTRICITY, "bearing.eccentricity", "1", None, format!("Eccentricity ratio of the bearings of the {long} {film}"),
                |v, g| per_rev_gear(v, g, |m| m.bearing.map_or(1.0, |b| b.eccentricity_ratio))),
            (vr::BEARING_ATTITUDE, "bearing.attitude", "rad", Some(DEG.name), format!("Attitude angle of the bearings of the {long} {film}"),
                |v, g| per_rev_gear(v, g, |m| m.bearing.map_or(0.0, |b| b.attitude_angle))),
            (vr::BEARING_H_MIN, "bearing.h_min", "m", Some(UM.name), format!("Minimum film thickness of the bearings of the {long} {film}"),
                |v, g| per_rev_gear(v, g, |m| m.bearing.map_or(0.0, |b| b.min_film_thickness))),
            (vr::BEARING_AXIAL_MEAN, "F_z_mean", "N", None, format!("Mean axial force on the {long} (Eq. 69), + towards the rear plate"),
                |v, g| per_rev_gear(v, g, |m| m.axial_force)),
        ];
        for (k, name, unit, display, what, read) in bearing {
            v.push(out(
                base + k,
                &format!("{gear}.{name}"),
                Discrete,
                unit,
                display,
                format!("{what}, {per_revolution}"),
                Read::GearReal(g, read),
            ));
        }
    }
    let discrete = |vr, name: &str, ty, desc: String, read| PumpOutput {
        variable: Variable {
            vr,
            name: name.into(),
            ty,
            causality: Output,
            variability: Discrete,
            initial: Some(Initial::Calculated),
            start: None,
            unit: None,
            display_unit: None,
            description: desc,
        },
        read,
    };
    let work = "of this instance since initialisation was left (the micromotion loop of the initialisation not included; not rolled back by fmi2SetFMUstate)";
    type Count = fn(&PumpView) -> u64;
    let counters: [(u32, &str, String, Count); 6] = [
        (vr::REVOLUTIONS, "revolutions", "Completed revolutions since the start (saturates at 2^31 - 1)".to_string(),
            |v| v.model.completed_revolutions()),
        (vr::MICROMOTION_ITERATIONS, "micromotion.iterations", "Centre updates made by the micromotion loop at initialisation (0 with micromotion = false)".to_string(),
            |v| v.micromotion.map_or(0, |r| u64::from(r.iterations))),
        (vr::SOLVER_STEPS, "solver.steps", format!("Accepted BDF steps {work}"),
            |v| since_start(v, |s| s.steps)),
        (vr::SOLVER_RHS, "solver.rhs_evaluations", format!("Right-hand-side evaluations {work}"),
            |v| since_start(v, |s| s.rhs_evaluations)),
        (vr::SOLVER_JACOBIANS, "solver.jacobian_evaluations", format!("Jacobian evaluations {work}"),
            |v| since_start(v, |s| s.jacobian_evaluations)),
        (vr::SOLVER_ERROR_TEST_FAILURES, "solver.error_test_failures", format!("Steps rejected by the error test {work}"),
            |v| since_start(v, |s| s.error_test_failures)),
    ];
    for (vr, name, desc, read) in counters {
        v.push(discrete(
            vr,
            name,
            VarType::Integer,
            desc,
            Read::Integer(read),
        ));
    }
    v.push(discrete(
        vr::MICROMOTION_CONVERGED,
        "micromotion.converged",
        VarType::Boolean,
        "The micromotion loop at initialisation ended with a centre move below 0.1 um (false with micromotion = false)".into(),
        Read::Boolean(|v| v.micromotion.is_some_and(|r| r.converged)),
    ));
    for (g, vr, gear) in [
        (0, vr::G_BEARING_CARRIED, "G"),
        (1, vr::N_BEARING_CARRIED, "N"),
    ] {
        v.push(discrete(
            vr,
            &format!("{gear}.bearing.carried"),
            VarType::Boolean,
            format!("A film carries the mean load of the last completed revolution on the bearings of {gear} (eccentricity ratio <= 0.995); false before the first revolution"),
            Read::GearBoolean(g, |v, g| {
                v.model
                    .last_revolution()
                    .is_some_and(|r| gear_mean(r, g).bearing.is_some())
            }),
        ));
    }
    v.push(discrete(
        vr::FLOWS_WINDOWED,
        "flows.windowed",
        VarType::Boolean,
        "outlet.Q and inlet.Q are means over the last one to two table steps of rotation (true), or the instantaneous orifice flows at the present pressures (false): at t = 0, where they reflect the start pressures (a delivery flow of about -78 L/min at the default inputs), and with the shaft at rest. Skip samples with false when plotting the flow ripple".into(),
        Read::Boolean(|v| v.model.outputs().flows_windowed),
    ));
    v
}

/// The variable table of the GearPump model for a pump definition.
pub fn pump_model_info(pump: &PumpDefinition) -> ModelInfo {
    use Causality::*;
    use Variability::*;
    let parameters = ModelParameters::default();
    let z = pump.gears.teeth as usize;
    let mut v = Vec::new();
    let input = |vr, name: &str, unit, display, start, desc: &str| Variable {
        start: Some(Start::Real(start)),
        display_unit: display,
        ..real(vr, name, Input, Continuous, unit, desc)
    };
    v.push(input(
        vr::INLET_P,
        "inlet.p",
        "Pa",
        Some(BAR.name),
        1.12e5,
        "Inlet port pressure, absolute",
    ));
    v.push(input(
        vr::OUTLET_P,
        "outlet.p",
        "Pa",
        Some(BAR.name),
        2.0e7,
        "Outlet port pressure, absolute",
    ));
    v.push(input(
        vr::SHAFT_W,
        "shaft.w",
        "rad/s",
        Some(REV_PER_MIN.name),
        157.08,
        "Driving-shaft speed, >= 0 (reverse rotation is not modelled)",
    ));
    v.push(input(
        vr::OUTLET_C,
        "outlet.c",
        "Pa",
        Some(BAR.name),
        2.0e7,
        "TLM wave variable of the line at the outlet (used when outlet.tlm): p_port = c + Zc Q",
    ));
    v.push(Variable {
        start: Some(Start::Real(1.2e10)),
        ..real(
            vr::OUTLET_ZC,
            "outlet.Zc",
            Input,
            Continuous,
            "Pa.s/m3",
            "TLM characteristic impedance of the line at the outlet (used when outlet.tlm), > 0",
        )
    });
    v.extend(pump_outputs(z).into_iter().map(|o| o.variable));
    for p in PUMP_PARAMETERS {
        v.push(Variable {
            start: Some(Start::Real((p.get)(pump, &parameters))),
            display_unit: p.display_unit,
            ..real(p.vr, p.name, Parameter, Fixed, p.unit, p.description)
        });
    }
    v.push(Variable {
        vr: vr::INPUTS_LINEAR,
        name: "inputs.linear".into(),
        ty: VarType::Boolean,
        causality: Parameter,
        variability: Fixed,
        initial: Some(Initial::Exact),
        start: Some(Start::Boolean(false)),
        unit: None,
        display_unit: None,
        description: "false: inputs are held over a communication step; true: they move linearly from their previous values to the new ones over the step (one-step lag)".into(),
    });
    v.push(Variable {
        vr: vr::MICROMOTION,
        name: "micromotion".into(),
        ty: VarType::Boolean,
        causality: Parameter,
        variability: Fixed,
        initial: Some(Initial::Exact),
        start: Some(Start::Boolean(false)),
        unit: None,
        display_unit: None,
        description: "false: gear centres fixed at the bore centres; true: fmi2ExitInitializationMode converges the micromotion loop (thesis Figure 8) at the initial inputs, then the centres follow the journal centres under each revolution's mean loads with a first-order lag of one revolution".into(),
    });
    v.push(Variable {
        vr: vr::OUTLET_TLM,
        name: "outlet.tlm".into(),
        ty: VarType::Boolean,
        causality: Parameter,
        variability: Fixed,
        initial: Some(Initial::Exact),
        start: Some(Start::Boolean(false)),
        unit: None,
        display_unit: None,
        description: "false: the outlet port is at the pressure input outlet.p; true: transmission-line coupling, the outlet port is a control volume (initial pressure outlet.p) discharging Q = (p_port - outlet.c) / outlet.Zc into the line".into(),
    });
    v.push(Variable {
        vr: vr::PUMP_FILE,
        name: "pumpFile".into(),
        ty: VarType::String,
        causality: Parameter,
        variability: Fixed,
        initial: Some(Initial::Exact),
        start: Some(Start::String(String::new())),
        unit: None,
        display_unit: None,
        description: format!(
            "Pump definition file (TOML, path or file:// URI); empty = resources/pump.toml. Must have {z} teeth like the packaged pump"
        ),
    });
    let version = env!("CARGO_PKG_VERSION");
    let guid = ModelInfo::compute_guid(PUMP_MODEL_IDENTIFIER, version, &v);
    ModelInfo {
        model_name: "GearPump",
        model_identifier: PUMP_MODEL_IDENTIFIER,
        description: format!(
            "External gear pump, lumped parameters per tooth-space volume: {} (z = {z})",
            pump.name
        ),
        version,
        variables: v,
        default_experiment: (0.0, 0.2, parameters.rtol, 1e-4),
        guid,
    }
}

/// The variable table as a Markdown table (the README's list of variables): one row per
/// variable, the chamber arrays `x[1]`..`x[z]` in one row `x[k]`.
pub fn variables_markdown(info: &ModelInfo) -> String {
    let mut text = String::from(
        "| name | type | causality | variability | unit (display) | start | description |\n|---|---|---|---|---|---|---|\n",
    );
    let mut seen_arrays: Vec<String> = Vec::new();
    for v in &info.variables {
        let (name, description) = match v.name.split_once('[') {
            Some((base, _)) => {
                if seen_arrays.iter().any(|b| b == base) {
                    continue;
                }
                seen_arrays.push(base.to_string());
                let n = info
                    .variables
                    .iter()
                    .filter(|x| x.name.split_once('[').is_some_and(|(b, _)| b == base))
                    .count();
                (
                    format!("{base}[k], k = 1..{n}"),
                    v.description.replacen(" 1 ", " k ", 1),
                )
            }
            None => (v.name.clone(), v.description.clone()),
        };
        let unit = match (v.unit, v.display_unit) {
            (Some(u), Some(d)) => format!("{u} ({d})"),
            (Some(u), None) => u.to_string(),
            _ => String::new(),
        };
        let start = match &v.start {
            Some(Start::Real(x)) => format!("{x}"),
            Some(Start::Integer(x)) => x.to_string(),
            Some(Start::Boolean(x)) => x.to_string(),
            Some(Start::String(x)) if x.is_empty() => "\"\"".to_string(),
            Some(Start::String(x)) => x.clone(),
            None => String::new(),
        };
        let _ = writeln!(
            text,
            "| `{name}` | {} | {} | {} | {unit} | {start} | {} |",
            v.ty.xml_name(),
            v.causality.xml_name(),
            v.variability.xml_name(),
            description.replace('|', "\\|")
        );
    }
    text
}

// ---- DeliveryLine ------------------------------------------------------------------------

/// Value references of the DeliveryLine model (per type).
pub mod line_vr {
    /// Real inputs.
    pub const PUMP_Q: u32 = 1;
    pub const TANK_P: u32 = 2;
    /// Real outputs.
    pub const PUMP_P: u32 = 10;
    pub const TAP_P: u32 = 11;
    pub const ORIFICE_Q: u32 = 12;
    pub const PUMP_C: u32 = 13;
    pub const PUMP_ZC: u32 = 14;
    /// Real calculated parameters: wave speed and MOC time step.
    pub const WAVE_SPEED: u32 = 20;
    pub const TIME_STEP: u32 = 21;
    /// Real parameter `tlm.horizon`.
    pub const TLM_HORIZON: u32 = 111;
    /// Integer parameter `line.reaches`.
    pub const REACHES: u32 = 1;
    /// Boolean parameter `tlm.jacobi`.
    pub const TLM_JACOBI: u32 = 1;
}

/// A Real parameter of the DeliveryLine model: a field of [`LineParams`] (SI).
pub struct LineParameter {
    pub vr: u32,
    pub name: &'static str,
    pub unit: &'static str,
    pub display_unit: Option<&'static str>,
    pub description: &'static str,
    /// The [`LineParams`] field (as named in its validation messages).
    pub field: &'static str,
    pub get: fn(&LineParams) -> f64,
    pub set: fn(&mut LineParams, f64),
}

/// The Real parameters of the DeliveryLine model, in one place. Start values are the
/// [`LineParams`] defaults; the ranges are those of [`LineParams::validate`].
pub const LINE_PARAMETERS: &[LineParameter] = &[
    LineParameter {
        vr: 100,
        name: "line.length",
        unit: "m",
        display_unit: None,
        description: "Line length L, (0, 1e4] m",
        field: "length_m",
        get: |l| l.length_m,
        set: |l, v| l.length_m = v,
    },
    LineParameter {
        vr: 101,
        name: "line.diameter",
        unit: "m",
        display_unit: None,
        description: "Inner (bore) diameter D, (0, 2] m",
        field: "inner_diameter_m",
        get: |l| l.inner_diameter_m,
        set: |l, v| l.inner_diameter_m = v,
    },
    LineParameter {
        vr: 102,
        name: "line.wallThickness",
        unit: "m",
        display_unit: None,
        description: "Wall thickness e (Korteweg wave speed), (0, 1] m",
        field: "wall_thickness_m",
        get: |l| l.wall_thickness_m,
        set: |l, v| l.wall_thickness_m = v,
    },
    LineParameter {
        vr: 103,
        name: "line.E",
        unit: "Pa",
        display_unit: None,
        description: "Young's modulus of the wall, [1e6, 1e13] Pa",
        field: "young_modulus_pa",
        get: |l| l.young_modulus_pa,
        set: |l, v| l.young_modulus_pa = v,
    },
    LineParameter {
        vr: 104,
        name: "fluid.rho",
        unit: "kg/m3",
        display_unit: None,
        description: "Fluid density, [500, 2000] kg/m3",
        field: "density_kg_m3",
        get: |l| l.density_kg_m3,
        set: |l, v| l.density_kg_m3 = v,
    },
    LineParameter {
        vr: 105,
        name: "fluid.mu",
        unit: "Pa.s",
        display_unit: None,
        description: "Dynamic viscosity, (0, 10] Pa.s",
        field: "viscosity_pa_s",
        get: |l| l.viscosity_pa_s,
        set: |l, v| l.viscosity_pa_s = v,
    },
    LineParameter {
        vr: 106,
        name: "fluid.beta",
        unit: "Pa",
        display_unit: Some(BAR.name),
        description: "Effective bulk modulus of the fluid, [1e7, 1e11] Pa",
        field: "bulk_modulus_pa",
        get: |l| l.bulk_modulus_pa,
        set: |l, v| l.bulk_modulus_pa = v,
    },
    LineParameter {
        vr: 107,
        name: "orifice.d",
        unit: "m",
        display_unit: None,
        description: "Diameter of the far-end orifice, (0, line.diameter] m",
        field: "orifice_diameter_m",
        get: |l| l.orifice_diameter_m,
        set: |l, v| l.orifice_diameter_m = v,
    },
    LineParameter {
        vr: 108,
        name: "orifice.Cd",
        unit: "1",
        display_unit: None,
        description: "Discharge coefficient of the far-end orifice, [0.05, 1]",
        field: "discharge_coefficient",
        get: |l| l.discharge_coefficient,
        set: |l, v| l.discharge_coefficient = v,
    },
    LineParameter {
        vr: 109,
        name: "tap.x",
        unit: "m",
        display_unit: None,
        description: "Distance of the pressure tap from the pump end, [0, line.length] m",
        field: "tap_position_m",
        get: |l| l.tap_position_m,
        set: |l, v| l.tap_position_m = v,
    },
    LineParameter {
        vr: 110,
        name: "pumpEnd.V",
        unit: "m3",
        display_unit: Some(CM3.name),
        description: "Lumped volume at the pump end, [0, 1] m3: 0 for TLM coupling (the pump's outlet port is the volume), the pump's outlet-port volume for plain pressure coupling",
        field: "pump_end_volume_m3",
        get: |l| l.pump_end_volume_m3,
        set: |l, v| l.pump_end_volume_m3 = v,
    },
];

/// Model identifier of the line FMU (the shared library is `DeliveryLine.so`).
pub const LINE_MODEL_IDENTIFIER: &str = "DeliveryLine";

/// The variable table of the DeliveryLine model (it does not depend on any resource).
pub fn line_model_info() -> ModelInfo {
    use Causality::*;
    use Variability::*;
    let defaults = LineParams::default();
    let mut v = Vec::new();
    let input = |vr, name: &str, unit, display, start, desc: &str| Variable {
        start: Some(Start::Real(start)),
        display_unit: display,
        ..real(vr, name, Input, Continuous, unit, desc)
    };
    v.push(input(
        line_vr::PUMP_Q,
        "pump.Q",
        "m3/s",
        Some(L_PER_MIN.name),
        0.0,
        "Flow delivered by the pump into the line (held over a step); its value at initialisation sets the initial steady state",
    ));
    v.push(input(
        line_vr::TANK_P,
        "tank.p",
        "Pa",
        Some(BAR.name),
        1.0e5,
        "Pressure downstream of the orifice, absolute",
    ));
    let output = |vr, name: &str, unit, display, desc: &str| Variable {
        display_unit: display,
        ..real(vr, name, Output, Continuous, unit, desc)
    };
    v.push(output(
        line_vr::PUMP_P,
        "pump.p",
        "Pa",
        Some(BAR.name),
        "Pressure at the pump end, absolute",
    ));
    v.push(output(
        line_vr::TAP_P,
        "tap.p",
        "Pa",
        Some(BAR.name),
        "Pressure at the tap (tap.x from the pump end), absolute",
    ));
    v.push(output(
        line_vr::ORIFICE_Q,
        "orifice.Q",
        "m3/s",
        Some(L_PER_MIN.name),
        "Flow through the far-end orifice",
    ));
    v.push(output(
        line_vr::PUMP_C,
        "pump.c",
        "Pa",
        Some(BAR.name),
        "TLM wave variable of the pump end over the next communication step (tlm.horizon): pump.p = pump.c + pump.Zc pump.Q",
    ));
    v.push(output(
        line_vr::PUMP_ZC,
        "pump.Zc",
        "Pa.s/m3",
        None,
        "TLM impedance of the pump end over the next communication step: rho a / A within the wave time, the line's step response beyond",
    ));
    let calculated = |vr, name: &str, unit, desc: &str| Variable {
        initial: Some(Initial::Calculated),
        ..real(vr, name, CalculatedParameter, Fixed, unit, desc)
    };
    v.push(calculated(
        line_vr::WAVE_SPEED,
        "line.a",
        "m/s",
        "Pressure-wave speed (Korteweg)",
    ));
    v.push(calculated(
        line_vr::TIME_STEP,
        "line.dt",
        "s",
        "Time step of the characteristic grid, L / (reaches a)",
    ));
    for p in LINE_PARAMETERS {
        v.push(Variable {
            start: Some(Start::Real((p.get)(&defaults))),
            display_unit: p.display_unit,
            ..real(p.vr, p.name, Parameter, Fixed, p.unit, p.description)
        });
    }
    v.push(Variable {
        start: Some(Start::Real(0.0)),
        ..real(
            line_vr::TLM_HORIZON,
            "tlm.horizon",
            Parameter,
            Fixed,
            "s",
            "Communication step of the master, [0, 1] s: pump.c, pump.Zc relate a flow held over the next such step to the mean pump-end pressure over it (predicted by the line); 0 = the next grid step only",
        )
    });
    v.push(Variable {
        vr: line_vr::REACHES,
        name: "line.reaches".into(),
        ty: VarType::Integer,
        causality: Parameter,
        variability: Fixed,
        initial: Some(Initial::Exact),
        start: Some(Start::Integer(defaults.reaches as i32)),
        unit: None,
        display_unit: None,
        description: "Number of reaches N of the characteristic grid, [1, 100000]".into(),
    });
    v.push(Variable {
        vr: line_vr::TLM_JACOBI,
        name: "tlm.jacobi".into(),
        ty: VarType::Boolean,
        causality: Parameter,
        variability: Fixed,
        initial: Some(Initial::Exact),
        start: Some(Start::Boolean(false)),
        unit: None,
        display_unit: None,
        description: "true for a Jacobi master (every FMU steps from the previous communication point's values, e.g. libcosim): pump.Q is then the previous step's flow and the line runs one communication step behind (outputs of the previous communication point); false for a Gauss-Seidel master (the pump steps first)".into(),
    });
    let version = env!("CARGO_PKG_VERSION");
    let guid = ModelInfo::compute_guid(LINE_MODEL_IDENTIFIER, version, &v);
    ModelInfo {
        model_name: "DeliveryLine",
        model_identifier: LINE_MODEL_IDENTIFIER,
        description: "Delivery line: method of characteristics with Zielke unsteady friction, flow boundary at the pump end, fixed orifice to tank at the far end, pressure tap".into(),
        version,
        variables: v,
        default_experiment: (0.0, 0.1, 1e-6, 1e-4),
        guid,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    #[test]
    fn value_references_and_names_are_unique() {
        let info = pump_model_info(&PumpDefinition::reference());
        check_table(&info);
        check_table(&line_model_info());
        assert_eq!(
            info.variables
                .iter()
                .filter(|v| v.name.starts_with("pG["))
                .count(),
            12
        );
    }

    fn check_table(info: &ModelInfo) {
        let mut refs = HashSet::new();
        let mut names = HashSet::new();
        for v in &info.variables {
            assert!(
                refs.insert((v.ty, v.vr)),
                "duplicate value reference {:?} {}",
                v.ty,
                v.vr
            );
            assert!(names.insert(v.name.clone()), "duplicate name {}", v.name);
            if let Some(u) = v.unit {
                assert!(
                    UNITS.iter().any(|d| d.name == u),
                    "unit {u} of {} undefined",
                    v.name
                );
            }
            if let Some(d) = v.display_unit {
                let unit = UNITS.iter().find(|x| Some(x.name) == v.unit).unwrap();
                assert!(
                    unit.display.iter().any(|x| x.0 == d),
                    "display unit {d} of {}",
                    v.name
                );
            }
        }
    }

    #[test]
    fn line_parameters_round_trip_and_defaults_are_the_start_values() {
        let mut l = LineParams::default();
        let info = line_model_info();
        for p in LINE_PARAMETERS {
            let start = info.find(VarType::Real, p.vr).unwrap().start.clone();
            assert_eq!(start, Some(Start::Real((p.get)(&l))), "{}", p.name);
            let v = (p.get)(&l) * 0.75;
            (p.set)(&mut l, v);
            assert_eq!((p.get)(&l), v, "{}", p.name);
        }
        assert_eq!(info.guid, line_model_info().guid);
        assert_ne!(
            info.guid,
            pump_model_info(&PumpDefinition::reference()).guid
        );
    }

    #[test]
    fn parameters_round_trip_through_the_definition() {
        let mut pump = PumpDefinition::reference();
        let mut mp = ModelParameters::default();
        for p in PUMP_PARAMETERS {
            let v = (p.get)(&pump, &mp) * 1.25;
            (p.set)(&mut pump, &mut mp, v);
            let back = (p.get)(&pump, &mp);
            assert!(
                (back - v).abs() <= 1e-12 * v.abs(),
                "{}: {back} != {v}",
                p.name
            );
        }
    }

    #[test]
    fn guid_follows_the_table() {
        let a = pump_model_info(&PumpDefinition::reference());
        let b = pump_model_info(&PumpDefinition::reference());
        assert_eq!(a.guid, b.guid);
        let mut other = PumpDefinition::reference();
        other.fluid.viscosity_pa_s *= 2.0;
        assert_ne!(a.guid, pump_model_info(&other).guid);
    }
}
