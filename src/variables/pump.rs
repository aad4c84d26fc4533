//! The variable table of the GearPump model: its value references, its Real parameters
//! (how each is read from and written to the pump definition) and the table itself, built
//! from the packaged pump definition.
#![forbid(unsafe_code)]

use super::{
    pump_outputs, real, Causality, Initial, ModelInfo, Start, VarType, Variability, Variable,
};
use crate::config::units::{BAR, CM3, DEG, REV_PER_MIN};
use crate::config::PumpDefinition;
use crate::model::ModelParameters;

/// Value references of the GearPump model (per type) that code outside the catalogue names
/// (the FFI layer, the importer, the tests); an output that none names takes its number in
/// its entry of `pump_outputs.rs`, and `value_references_and_names_are_unique` holds them
/// all apart.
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
    /// Real input `fluid.T`: the fluid temperature, reached on a straight line across each step.
    pub const FLUID_T: u32 = 6;
    /// Boolean parameter `inputs.linear`.
    pub const INPUTS_LINEAR: u32 = 1;
    /// Boolean parameter `micromotion`.
    pub const MICROMOTION: u32 = 2;
    /// Boolean parameter `outlet.tlm`: outlet coupled as a transmission line (c, Zc) instead
    /// of the prescribed pressure `outlet.p`.
    pub const OUTLET_TLM: u32 = 3;
    /// String parameter `pumpFile`.
    pub const PUMP_FILE: u32 = 1;
    /// String parameters `fidelity` (full, source, mean) and `sourceFile`.
    pub const FIDELITY: u32 = 2;
    pub const SOURCE_FILE: u32 = 3;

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
    pub const DISPLACEMENT_NOMINAL: u32 = 89;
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

/// How a Real parameter is read: its value \[SI\] in a definition and model parameters.
pub type ParameterGet = Box<dyn Fn(&PumpDefinition, &ModelParameters) -> f64 + Send + Sync>;
/// How a Real parameter is written: the value \[SI\] into them.
pub type ParameterSet = Box<dyn Fn(&mut PumpDefinition, &mut ModelParameters, f64) + Send + Sync>;

/// What a Real parameter of the GearPump model sets: the pump definition (engineering
/// units, converted here) or the model parameters (SI).
pub struct PumpParameter {
    pub vr: u32,
    pub name: &'static str,
    pub unit: &'static str,
    pub display_unit: Option<&'static str>,
    pub description: String,
    /// The value \[SI\] in a definition and model parameters.
    pub get: ParameterGet,
    /// Write the value \[SI\] into them.
    pub set: ParameterSet,
}

/// The Real parameters of the GearPump model, in the order of their value references:
/// every pump-file key declared with an FMU name (`config::keys`: name, unit and
/// description come from the key's declaration), the `[fluid]` keys (written below until
/// their section is declared) and the solver's parameters. Iterate it (`for p in
/// PUMP_PARAMETERS`) or use it as a slice.
pub const PUMP_PARAMETERS: PumpParameters = PumpParameters;

/// The list behind [`PUMP_PARAMETERS`], built once.
#[derive(Debug, Clone, Copy)]
pub struct PumpParameters;

static PUMP_PARAMETER_LIST: std::sync::LazyLock<Vec<PumpParameter>> =
    std::sync::LazyLock::new(pump_parameters);

impl std::ops::Deref for PumpParameters {
    type Target = [PumpParameter];
    fn deref(&self) -> &[PumpParameter] {
        &PUMP_PARAMETER_LIST
    }
}

impl IntoIterator for PumpParameters {
    type Item = &'static PumpParameter;
    type IntoIter = std::slice::Iter<'static, PumpParameter>;
    fn into_iter(self) -> Self::IntoIter {
        PUMP_PARAMETER_LIST.iter()
    }
}

impl std::fmt::Debug for PumpParameter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PumpParameter")
            .field("vr", &self.vr)
            .field("name", &self.name)
            .finish_non_exhaustive()
    }
}

fn pump_parameters() -> Vec<PumpParameter> {
    type Get = fn(&PumpDefinition, &ModelParameters) -> f64;
    type Set = fn(&mut PumpDefinition, &mut ModelParameters, f64);
    let written =
        |vr, name, unit, display_unit, description: &str, get: Get, set: Set| PumpParameter {
            vr,
            name,
            unit,
            display_unit,
            description: description.to_string(),
            get: Box::new(get),
            set: Box::new(set),
        };
    let mut list: Vec<PumpParameter> = PumpDefinition::fmu_keys()
        .into_iter()
        .map(|k| {
            let (get, set) = (k.get, k.set);
            PumpParameter {
                vr: k.vr,
                name: k.name,
                unit: k.unit,
                display_unit: k.display_unit,
                description: k.description,
                get: Box::new(move |d, _| get(d)),
                set: Box::new(move |d, _, v| set(d, v)),
            }
        })
        .collect();
    list.extend([
        written(
            130,
            "solver.rtol",
            "1",
            None,
            "Relative tolerance of the chamber pressures (BDF error control)",
            |_, p| p.rtol,
            |_, p, v| p.rtol = v,
        ),
        written(
            131,
            "solver.table_step",
            "rad",
            Some(DEG.name),
            "Shaft-angle spacing of the surface tables",
            |_, p| p.table_step,
            |_, p, v| p.table_step = v,
        ),
    ]);
    list.sort_by_key(|p| p.vr);
    list
}

/// Model identifier of the pump FMU (the shared library is `GearPump.so`).
pub const PUMP_MODEL_IDENTIFIER: &str = "GearPump";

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
    v.push(input(
        vr::FLUID_T,
        "fluid.T",
        "K",
        None,
        pump.fluid.temperature_c + crate::model::ZERO_CELSIUS,
        "Fluid temperature, reached at the end of each step on a straight line from the \
         previous value (a one-step lag): viscosity, density and bulk modulus follow (no heat \
         balance of the pump is modelled)",
    ));
    v.extend(pump_outputs(z).into_iter().map(|o| o.variable));
    for p in PUMP_PARAMETERS {
        v.push(Variable {
            start: Some(Start::Real((p.get)(pump, &parameters))),
            display_unit: p.display_unit,
            ..real(
                p.vr,
                p.name,
                Parameter,
                Fixed,
                p.unit,
                p.description.as_str(),
            )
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
    v.push(Variable {
        vr: vr::FIDELITY,
        name: "fidelity".into(),
        ty: VarType::String,
        causality: Parameter,
        variability: Fixed,
        initial: Some(Initial::Exact),
        start: Some(Start::String("full".into())),
        unit: None,
        display_unit: None,
        description: "Structural, set before initialisation: full = the tooth-resolved model; source = the Norton source of the source table (mean flows, torque and their ripple interpolated in speed and pressure, behind the source impedance; docs/source.md); mean = the same without ripple. A point outside the table is refused".into(),
    });
    v.push(Variable {
        vr: vr::SOURCE_FILE,
        name: "sourceFile".into(),
        ty: VarType::String,
        causality: Parameter,
        variability: Fixed,
        initial: Some(Initial::Exact),
        start: Some(Start::String(String::new())),
        unit: None,
        display_unit: None,
        description: "Source table of fidelity = source / mean (source.json of gearpump source; path or file:// URI); empty = resources/source.json".into(),
    });
    let version = env!("CARGO_PKG_VERSION");
    let guid = ModelInfo::compute_guid(PUMP_MODEL_IDENTIFIER, version, &v);
    ModelInfo::new(
        "GearPump",
        PUMP_MODEL_IDENTIFIER,
        format!(
            "External gear pump, lumped parameters per tooth-space volume: {} (z = {z}{})",
            pump.name,
            crate::geometry::layout(pump).map_or(String::new(), |lay| format!(
                "; nominal displacement {:.2} cm3/rev by the single-flank formula; in \
                 dual-flank contact the chambers carry more, the output `displacement`, \
                 against which eta_v is taken",
                CM3.from_si(lay.pair.displacement_single_flank_formula())
            )),
        ),
        version,
        v,
        (0.0, 0.2, parameters.rtol, 1e-4),
        guid,
    )
}
