//! The variable table of the DeliveryLine model: its value references, its Real
//! parameters (fields of [`LineParams`]) and the table itself.
#![forbid(unsafe_code)]

use super::{real, Causality, Initial, ModelInfo, Start, VarType, Variability, Variable};
use crate::config::units::{BAR, CM3, L_PER_MIN};
use crate::line::LineParams;

/// Value references of the DeliveryLine model (per type).
pub mod line_vr {
    /// Real inputs.
    pub const PUMP_Q: u32 = 1;
    pub const TANK_P: u32 = 2;
    pub const FLUID_T: u32 = 3;
    /// Real outputs.
    pub const PUMP_P: u32 = 10;
    pub const TAP_P: u32 = 11;
    pub const ORIFICE_Q: u32 = 12;
    pub const PUMP_C: u32 = 13;
    pub const PUMP_ZC: u32 = 14;
    pub const WAVE_SPEED_T: u32 = 15;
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
        description: "Fluid density at 40 deg C, [500, 2000] kg/m3",
        field: "density_kg_m3",
        get: |l| l.density_kg_m3,
        set: |l, v| l.density_kg_m3 = v,
    },
    LineParameter {
        vr: 105,
        name: "fluid.mu",
        unit: "Pa.s",
        display_unit: None,
        description: "Dynamic viscosity at 40 deg C, (0, 10] Pa.s",
        field: "viscosity_pa_s",
        get: |l| l.viscosity_pa_s,
        set: |l, v| l.viscosity_pa_s = v,
    },
    LineParameter {
        vr: 106,
        name: "fluid.beta",
        unit: "Pa",
        display_unit: Some(BAR.name),
        description: "Effective bulk modulus of the fluid at 40 deg C, [1e7, 1e11] Pa",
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
    v.push(input(
        line_vr::FLUID_T,
        "fluid.T",
        "K",
        None,
        313.15,
        "Fluid temperature, read at every step: density, bulk modulus (wave speed) and viscosity (friction) of the oil whose 40 deg C state are fluid.rho, fluid.mu, fluid.beta, by the default oil's laws (viscosity index 100)",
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
    v.push(output(
        line_vr::WAVE_SPEED_T,
        "line.a_T",
        "m/s",
        None,
        "Pressure-wave speed (Korteweg) at the present fluid.T",
    ));
    let calculated = |vr, name: &str, unit, desc: &str| Variable {
        initial: Some(Initial::Calculated),
        ..real(vr, name, CalculatedParameter, Fixed, unit, desc)
    };
    v.push(calculated(
        line_vr::WAVE_SPEED,
        "line.a",
        "m/s",
        "Pressure-wave speed (Korteweg) at fluid.T at initialisation",
    ));
    v.push(calculated(
        line_vr::TIME_STEP,
        "line.dt",
        "s",
        "Time step of the characteristic grid, L / (reaches a), at fluid.T at initialisation",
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
    ModelInfo::new(
        "DeliveryLine",
        LINE_MODEL_IDENTIFIER,
        "Delivery line: method of characteristics with Zielke unsteady friction, flow boundary at the pump end, fixed orifice to tank at the far end, pressure tap".into(),
        version,
        v,
        (0.0, 0.1, 1e-6, 1e-4),
        guid,
    )
}
