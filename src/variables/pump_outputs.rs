//! The outputs of the GearPump model, in the order of the description: each output's
//! variable and how its value is read from the model ([`super::PumpView`]).
//!
//! The gear forces are given as fixed-frame (x, y) components of the net radial force on
//! each gear (the load its two journal bearings carry together), not as magnitude and
//! angle: components are continuous signals (an angle jumps by 2 pi across -x and is
//! undefined at zero load), add linearly (a housing or structural model sums them) and
//! can be filtered or transformed (FFT) directly. The magnitude and direction of the mean
//! load per bearing are given per revolution, as for the bearing design.
//!
//! The bearing operating point (eccentricity, attitude angle, minimum film) is that of the
//! last revolution's mean load: the model places the journals by the steady Reynolds table
//! under the revolution-averaged load (`mechanics::micromotion`), and applying that table to
//! the instantaneous load would give an eccentricity the model's centres do not have
//! (squeeze-film dynamics are not modelled).
#![forbid(unsafe_code)]

use super::pump_view::{
    gear_mean, gear_now, per_rev, per_rev_gear, since_start, GearRead, ModelRead,
};
use super::report::{report, Format, Report, Section, Shown};
use super::{real, vr, Causality, Initial, PumpOutput, PumpView, Read, VarType, Variability};
use super::{Variable, BEARING_CARRIED, BEARING_LOAD, DISPLACEMENT, ETA_HM, ETA_V};
use super::{FLOW_NONUNIFORMITY, Q_MEAN, REVOLUTIONS, SOLVER_RHS, SOLVER_STEPS, TAU_MEAN};
use crate::config::units::{BAR, CM3, DEG, L_PER_MIN, UM};
use crate::mechanics::micromotion::BEARINGS_PER_GEAR;
use Format::{Exp, Fixed};
use Section::{Bearings, Flow, Pressure, Solver, Torque};
use Variability::{Continuous, Discrete};

/// The frame of the force and position components.
const FRAME: &str = "fixed frame: x along the line of centres from G to N, y towards the outlet";
/// The end of the description of a statistic of the last completed revolution.
const PER_REVOLUTION: &str = "of the last completed revolution (0 before the first)";

/// One Real output of a group that shares its variability and the end of its description.
struct OutputRow<D, R> {
    vr: u32,
    name: &'static str,
    unit: &'static str,
    display_unit: Option<&'static str>,
    /// The description, without the group's common end.
    what: D,
    read: R,
    report: Report,
}

impl PumpOutput {
    /// The output, reported in the summary of an operating point as `r` says.
    fn reported(self, r: Report) -> Self {
        Self {
            report: Some(r),
            ..self
        }
    }
}

/// Every output of the GearPump model for a pump of `z` teeth, in the order of the
/// description: the flows and the chamber pressures, then the mechanics and the
/// per-revolution outputs beyond the flow statistics, with the Integer and Boolean outputs
/// (micromotion, solver statistics).
pub fn pump_outputs(z: usize) -> Vec<PumpOutput> {
    let mut v = flow_outputs();
    v.extend(chamber_pressure_outputs(z));
    v.extend(force_outputs());
    v.extend(centre_outputs());
    v.extend(revolution_outputs());
    v.extend(bearing_outputs());
    v.extend(counter_outputs());
    v.extend(flag_outputs());
    v
}

/// A Real output.
fn output(
    vr: u32,
    name: &str,
    variability: Variability,
    unit: &'static str,
    display_unit: Option<&'static str>,
    description: String,
    read: Read,
) -> PumpOutput {
    PumpOutput {
        variable: Variable {
            display_unit,
            ..real(vr, name, Causality::Output, variability, unit, description)
        },
        read,
        report: None,
    }
}

/// A discrete Integer or Boolean output.
fn discrete_output(
    vr: u32,
    name: &str,
    ty: VarType,
    description: String,
    read: Read,
) -> PumpOutput {
    PumpOutput {
        variable: Variable {
            vr,
            name: name.into(),
            ty,
            causality: Causality::Output,
            variability: Discrete,
            initial: Some(Initial::Calculated),
            start: None,
            unit: None,
            display_unit: None,
            description,
        },
        read,
        report: None,
    }
}

/// The port flows and the shaft at the communication point, and the flow statistics of the
/// last revolution.
fn flow_outputs() -> Vec<PumpOutput> {
    vec![
        output(
            vr::OUTLET_Q,
            "outlet.Q",
            Continuous,
            "m3/s",
            Some(L_PER_MIN.name),
            "Delivery flow into the outlet port at the communication point: volume delivered since the latest table sample at least one table step (solver.table_step of rotation) back, over that time (robust to the solver tolerance; the orifice flow itself with the shaft stopped)".into(),
            Read::Real(|v| v.model.outputs().delivery_flow),
        ),
        output(
            vr::INLET_Q,
            "inlet.Q",
            Continuous,
            "m3/s",
            Some(L_PER_MIN.name),
            "Suction flow from the inlet port at the communication point: volume sucked since the latest table sample at least one table step back, over that time".into(),
            Read::Real(|v| v.model.outputs().suction_flow),
        ),
        output(
            vr::OUTLET_Q_AVG,
            "outlet.Q_avg",
            Continuous,
            "m3/s",
            Some(L_PER_MIN.name),
            "Delivery flow averaged over the last communication step".into(),
            Read::Real(|v| v.model.outputs().delivery_flow_avg),
        ),
        output(
            vr::INLET_Q_AVG,
            "inlet.Q_avg",
            Continuous,
            "m3/s",
            Some(L_PER_MIN.name),
            "Suction flow averaged over the last communication step".into(),
            Read::Real(|v| v.model.outputs().suction_flow_avg),
        ),
        output(
            vr::OUTLET_V,
            "outlet.V",
            Continuous,
            "m3",
            Some(CM3.name),
            "Volume delivered since the start".into(),
            Read::Real(|v| v.model.outputs().delivered_volume),
        ),
        output(
            vr::SHAFT_TAU,
            "shaft.tau",
            Continuous,
            "N.m",
            None,
            "Shaft torque (pressure, gap, bearing and teeth-contact friction, Eq. 12-13)".into(),
            Read::Real(|v| v.model.outputs().torque),
        ),
        output(
            vr::SHAFT_PHI,
            "shaft.phi",
            Continuous,
            "rad",
            Some(DEG.name),
            "Driving-shaft angle, accumulated since the start".into(),
            Read::Real(|v| v.model.outputs().shaft_angle),
        ),
        output(
            vr::Q_MEAN,
            Q_MEAN.name,
            Discrete,
            "m3/s",
            Some(L_PER_MIN.name),
            "Mean delivery flow of the last completed revolution (0 before the first)".into(),
            Read::Real(|v| per_rev(v, |r| r.mean_delivery_flow)),
        )
        .reported(report("mean_delivery_flow_l_min", "mean delivery flow", Some(L_PER_MIN), Fixed(4), Flow)),
        output(
            vr::ETA_V,
            ETA_V.name,
            Discrete,
            "1",
            None,
            "Volumetric efficiency of the last completed revolution (0 before the first)".into(),
            Read::Real(|v| per_rev(v, |r| r.volumetric_efficiency)),
        )
        .reported(report("volumetric_efficiency", "volumetric efficiency", None, Fixed(5), Flow).shown(Shown::Pumping)),
        output(
            vr::FLOW_NONUNIFORMITY,
            FLOW_NONUNIFORMITY.name,
            Discrete,
            "1",
            None,
            "(max - min) / mean delivery flow over the last completed revolution (0 before the first)"
                .into(),
            Read::Real(|v| per_rev(v, |r| r.flow_nonuniformity)),
        )
        .reported(report("flow_nonuniformity", "flow non-uniformity (max-min)/mean", None, Fixed(5), Flow)),
        output(
            vr::P_CHAMBER_MAX,
            "p_chamber_max",
            Discrete,
            "Pa",
            Some(BAR.name),
            "Highest chamber pressure over the last completed revolution (0 before the first)".into(),
            Read::Real(|v| per_rev(v, |r| r.max_chamber_pressure)),
        )
        .reported(report("max_chamber_pressure_bar", "highest chamber pressure", Some(BAR), Fixed(2), Pressure)),
    ]
}

/// The chamber-pressure arrays `pG[1..z]` and `pN[1..z]`.
fn chamber_pressure_outputs(z: usize) -> Vec<PumpOutput> {
    let mut v = Vec::new();
    for (g, (array, vr0, long)) in [("pG", vr::PG0, "driving"), ("pN", vr::PN0, "driven")]
        .into_iter()
        .enumerate()
    {
        for k in 0..z {
            v.push(output(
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
    v
}

/// The forces on the gears, the teeth contact force and the pressure torque at the
/// communication point.
fn force_outputs() -> Vec<PumpOutput> {
    let mut v = Vec::new();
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
            v.push(output(
                vr,
                &format!("{gear}.F_{axis}"),
                Continuous,
                "N",
                None,
                format!(
                    "Net radial force on the {long}, {axis} component ({FRAME}), at the communication point: pressure, friction and contact (Eq. 67-68); the load its two journal bearings carry together"
                ),
                Read::GearReal(g, read),
            ));
        }
        v.push(output(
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
    v.push(output(
        vr::CONTACT_F,
        "contact.F",
        Continuous,
        "N",
        None,
        "Teeth contact force along the transverse line of action at the communication point (Eq. 63), positive when G drives N".into(),
        Read::Real(|v| v.model.outputs().loads.contact_force),
    ));
    v.push(output(
        vr::SHAFT_TAU_PRESSURE,
        "shaft.tau_pressure",
        Continuous,
        "N.m",
        None,
        "Pressure part of the shaft torque at the communication point (Eq. 12-13; shaft.tau minus the friction of the gaps)".into(),
        Read::Real(|v| v.model.outputs().pressure_torque),
    ));
    v
}

/// The offsets of the gear centres from the bore centres.
fn centre_outputs() -> Vec<PumpOutput> {
    let mut v = Vec::new();
    for (g, gear, cx, cy, long, key) in [
        (
            0,
            "G",
            vr::G_CENTRE_X,
            vr::G_CENTRE_Y,
            "driving gear G",
            "drive",
        ),
        (
            1,
            "N",
            vr::N_CENTRE_X,
            vr::N_CENTRE_Y,
            "driven gear N",
            "driven",
        ),
    ] {
        let components: [(u32, &str, GearRead, &'static str); 2] = [
            (
                cx,
                "x",
                |v, g| v.model.centre_offsets()[g][0],
                "centre offset from the bore, x",
            ),
            (
                cy,
                "y",
                |v, g| v.model.centre_offsets()[g][1],
                "centre offset from the bore, y",
            ),
        ];
        for (vr, axis, read, label) in components {
            let key = format!("{key}_centre_offset_{axis}_um");
            v.push(
                output(
                    vr,
                    &format!("{gear}.centre.{axis}"),
                    Continuous,
                    "m",
                    Some(UM.name),
                    format!(
                        "Offset of the {long}'s centre from its bore centre, {axis} component ({FRAME}); 0 with fixed centres (micromotion = false)"
                    ),
                    Read::GearReal(g, read),
                )
                .reported(report(key, label, Some(UM), Fixed(2), Bearings)),
            );
        }
    }
    v
}

/// The torque, efficiency, pressure, mass-balance and gas statistics of the last completed
/// revolution, and the displacement.
fn revolution_outputs() -> Vec<PumpOutput> {
    let row = |vr, name, unit, display_unit, what, read: ModelRead, report| OutputRow {
        vr,
        name,
        unit,
        display_unit,
        what,
        read,
        report,
    };
    let revolution: [OutputRow<&str, ModelRead>; 14] = [
        row(vr::TAU_MEAN, TAU_MEAN.name, "N.m", None, "Mean shaft torque (Eq. 12-13: pressure, gap, bearing and teeth-contact friction; neglected: churning, gear inertia)", |v| per_rev(v, |r| r.mean_torque),
            report("mean_torque_n_m", "mean shaft torque (Eq. 12-13)", None, Fixed(3), Torque)),
        row(vr::TAU_PRESSURE_MEAN, "tau_pressure_mean", "N.m", None, "Mean pressure part of the shaft torque", |v| per_rev(v, |r| r.loads.mean_pressure_torque),
            report("mean_pressure_torque_n_m", "  of which pressure", None, Fixed(3), Torque)),
        row(vr::TAU_FRICTION_MEAN, "tau_friction_mean", "N.m", None, "Mean gap-friction part of the shaft torque (tip, side and radial gaps, Eq. 29-41)", |v| per_rev(v, |r| r.loads.mean_friction_torque),
            report("mean_friction_torque_n_m", "  gap friction (Eq. 29-41)", None, Fixed(3), Torque)),
        row(vr::TAU_BEARING_MEAN, "tau_bearing_mean", "N.m", None, "Mean journal-bearing friction part of the shaft torque (M_bear of Eq. 12, four bearings, Reynolds film)", |v| per_rev(v, |r| r.loads.mean_bearing_friction_torque),
            report("mean_bearing_friction_torque_n_m", "  bearing friction (Reynolds)", None, Fixed(3), Torque)),
        row(vr::TAU_MESH_MEAN, "tau_mesh_mean", "N.m", None, "Mean teeth-contact friction part of the shaft torque (M_EHL of Eq. 12, Benedict-Kelley friction coefficient)", |v| per_rev(v, |r| r.loads.mean_mesh_friction_torque),
            report("mean_mesh_friction_torque_n_m", "  teeth friction (EHL)", None, Fixed(3), Torque)),
        row(vr::ETA_HM, ETA_HM.name, "1", None, "Hydromechanical efficiency (p_out - p_in) D / (2 pi tau_mean)", |v| per_rev(v, |r| r.loads.hydromechanical_efficiency),
            report("hydromechanical_efficiency", "hydromechanical efficiency", None, Fixed(4), Torque).shown(Shown::Pumping)),
        row(vr::ETA_TOTAL, "eta_total", "1", None, "Total efficiency (p_out - p_in) Q_mean / (tau_mean omega)", |v| per_rev(v, |r| r.loads.total_efficiency),
            report("total_efficiency", "total efficiency", None, Fixed(4), Torque).shown(Shown::Pumping)),
        row(vr::CONTACT_F_MEAN, "contact.F_mean", "N", None, "Mean teeth contact force along the line of action (Eq. 63)", |v| per_rev(v, |r| r.loads.mean_contact_force),
            report("mean_contact_force_n", "mean contact force (line of action)", None, Fixed(1), Torque)),
        row(vr::Q_SUCTION_MEAN, "Q_suction_mean", "m3/s", Some(L_PER_MIN.name), "Mean suction flow", |v| per_rev(v, |r| r.mean_suction_flow),
            report("mean_suction_flow_l_min", "mean suction flow", Some(L_PER_MIN), Fixed(4), Flow)),
        row(vr::P_CHAMBER_MIN, "p_chamber_min", "Pa", Some(BAR.name), "Lowest chamber pressure", |v| per_rev(v, |r| r.min_chamber_pressure),
            report("min_chamber_pressure_bar", "lowest chamber pressure", Some(BAR), Fixed(3), Pressure)),
        row(vr::MASS_BALANCE_ERROR, "mass_balance_error", "1", None, "Mass balance (m_in - m_out - m_drain - change of stored mass) / m_out", |v| per_rev(v, |r| r.mass_balance_error),
            report("mass_balance_error", "mass balance error (of the throughput)", None, Exp(2), Solver)),
        row(vr::GAS_FRACTION_MAX, "gas_fraction_max", "1", None, "Largest volume fraction of released gas (dissolved gas out of solution below its saturation pressure, with the vapour in its bubbles) of any chamber", |v| per_rev(v, |r| r.max_released_gas_fraction),
            report("max_released_gas_fraction", "largest released-gas fraction", None, Fixed(5), Pressure)),
        row(90, "dp_suction_mean", "Pa", Some(BAR.name), "Mean pressure loss of the suction between the inlet port and the chambers: the power dissipated in the openings that join them (port and inlet-side grooves, Eq. 2-5) over the flow through them", |v| per_rev(v, |r| r.suction_pressure_loss),
            report("mean_suction_pressure_loss_bar", "suction pressure loss (port to chambers)", Some(BAR), Fixed(4), Pressure)),
        row(vr::GAS_RELEASE_SPAN, "gas_release_span", "rad", Some(DEG.name), "Longest shaft-angle span over which one chamber holds released gas", |v| per_rev(v, |r| r.released_gas_span),
            report("released_gas_span_deg", "longest span holding released gas", Some(DEG), Fixed(2), Pressure)),
    ];
    let mut v: Vec<PumpOutput> = revolution
        .into_iter()
        .map(|r| {
            output(
                r.vr,
                r.name,
                Discrete,
                r.unit,
                r.display_unit,
                format!("{}, {PER_REVOLUTION}", r.what),
                Read::Real(r.read),
            )
            .reported(r.report)
        })
        .collect();
    v.push(output(
        vr::DISPLACEMENT,
        DISPLACEMENT.name,
        Discrete,
        "m3",
        Some(CM3.name),
        "Displacement per revolution carried by the chambers (surface tables; theoretical flow = displacement * shaft.w / (2 pi), the reference of eta_v)".into(),
        Read::Real(|v| v.model.displacement()),
    )
    .reported(report("displacement_cm3", "displacement per rev (chambers, of eta_v)", Some(CM3), Fixed(4), Flow)));
    v.push(output(
        vr::DISPLACEMENT_NOMINAL,
        "displacement_nominal",
        Discrete,
        "m3",
        Some(CM3.name),
        "Nominal displacement of the single-flank formula 2 pi b (r_a^2 - r_w^2 - p_bt^2/12), the catalogue figure; smaller than `displacement` in dual-flank contact, whose chambers also carry the pocket behind the second contact".into(),
        Read::Real(|v| v.model.displacement_nominal()),
    )
    .reported(report("displacement_nominal_cm3", "displacement per rev (nominal formula)", Some(CM3), Fixed(4), Flow)));
    v
}

/// The journal-bearing operating points and the mean axial force of each gear over the last
/// completed revolution.
fn bearing_outputs() -> Vec<PumpOutput> {
    let mut v = Vec::new();
    let row = |vr, name, unit, display_unit, what, read: GearRead, report| OutputRow {
        vr,
        name,
        unit,
        display_unit,
        what,
        read,
        report,
    };
    for (g, gear, base, long, key) in [
        (0, "G", vr::G_BEARING, "driving gear G", "drive"),
        (1, "N", vr::N_BEARING, "driven gear N", "driven"),
    ] {
        let rep = |name: &str, label, unit, format| {
            report(format!("{key}_{name}"), label, unit, format, Bearings)
        };
        let film = "under the mean load (steady Reynolds table); eccentricity 1 and film 0 when no film carries it (bearing.carried = false)";
        let bearing: [OutputRow<String, GearRead>; 6] = [
            row(vr::BEARING_LOAD, "bearing.F", "N", None, format!("Mean load on each of the two journal bearings of the {long}"),
                |v, g| per_rev_gear(v, g, |m| m.force[0].hypot(m.force[1]) / BEARINGS_PER_GEAR),
                rep("bearing_load_n", "mean load on each of 2 bearings", None, Fixed(1))),
            row(vr::BEARING_ANGLE, "bearing.angle", "rad", Some(DEG.name), format!("Direction of the mean load on the bearings of the {long}, from +x towards +y ({FRAME})"),
                |v, g| per_rev_gear(v, g, |m| m.force[1].atan2(m.force[0])),
                rep("bearing_load_angle_deg", "direction of the mean load", Some(DEG), Fixed(1))),
            // No film carries the load: the journal touches its bearing.
            row(vr::BEARING_ECCENTRICITY, "bearing.eccentricity", "1", None, format!("Eccentricity ratio of the bearings of the {long} {film}"),
                |v, g| per_rev_gear(v, g, |m| m.bearing.map_or(1.0, |b| b.eccentricity_ratio)),
                rep("eccentricity_ratio", "eccentricity ratio", None, Fixed(4)).shown(Shown::FilmCarries)),
            row(vr::BEARING_ATTITUDE, "bearing.attitude", "rad", Some(DEG.name), format!("Attitude angle of the bearings of the {long} {film}"),
                |v, g| per_rev_gear(v, g, |m| m.bearing.map_or(0.0, |b| b.attitude_angle)),
                rep("attitude_angle_deg", "attitude angle", Some(DEG), Fixed(1)).shown(Shown::FilmCarries)),
            row(vr::BEARING_H_MIN, "bearing.h_min", "m", Some(UM.name), format!("Minimum film thickness of the bearings of the {long} {film}"),
                |v, g| per_rev_gear(v, g, |m| m.bearing.map_or(0.0, |b| b.min_film_thickness)),
                rep("min_film_thickness_um", "minimum film thickness", Some(UM), Fixed(2)).shown(Shown::FilmCarries)),
            row(vr::BEARING_AXIAL_MEAN, "F_z_mean", "N", None, format!("Mean axial force on the {long} (Eq. 69), + towards the rear plate"),
                |v, g| per_rev_gear(v, g, |m| m.axial_force),
                rep("axial_force_n", "mean axial force (+ towards rear plate)", None, Fixed(1))),
        ];
        for r in bearing {
            let name = match r.vr {
                vr::BEARING_LOAD => BEARING_LOAD[g].name.to_string(),
                _ => format!("{gear}.{}", r.name),
            };
            v.push(
                output(
                    base + r.vr,
                    &name,
                    Discrete,
                    r.unit,
                    r.display_unit,
                    format!("{}, {PER_REVOLUTION}", r.what),
                    Read::GearReal(g, r.read),
                )
                .reported(r.report),
            );
        }
    }
    v
}

/// The Integer outputs: revolutions, micromotion iterations and solver counters.
fn counter_outputs() -> Vec<PumpOutput> {
    let work = "of this instance since initialisation was left (the micromotion loop of the initialisation not included; not rolled back by fmi2SetFMUstate)";
    type Count = fn(&PumpView) -> u64;
    let rep = |key, label| report(key, label, None, Fixed(0), Solver);
    let counters: [(u32, &str, String, Count, Report); 6] = [
        (vr::REVOLUTIONS, REVOLUTIONS.name, "Completed revolutions since the start (saturates at 2^31 - 1)".to_string(),
            |v| v.model.completed_revolutions(), rep("revolutions", "revolutions")),
        (vr::MICROMOTION_ITERATIONS, "micromotion.iterations", "Centre updates made by the micromotion loop at initialisation (0 with micromotion = false)".to_string(),
            |v| v.micromotion.map_or(0, |r| u64::from(r.iterations)), rep("micromotion_iterations", "micromotion iterations")),
        (vr::SOLVER_STEPS, SOLVER_STEPS.name, format!("Accepted BDF steps {work}"),
            |v| since_start(v, |s| s.steps), rep("steps", "solver steps")),
        (vr::SOLVER_RHS, SOLVER_RHS.name, format!("Right-hand-side evaluations {work}"),
            |v| since_start(v, |s| s.rhs_evaluations), rep("rhs_evaluations", "right-hand-side evaluations")),
        (vr::SOLVER_JACOBIANS, "solver.jacobian_evaluations", format!("Jacobian evaluations {work}"),
            |v| since_start(v, |s| s.jacobian_evaluations), rep("jacobian_evaluations", "Jacobian evaluations")),
        (vr::SOLVER_ERROR_TEST_FAILURES, "solver.error_test_failures", format!("Steps rejected by the error test {work}"),
            |v| since_start(v, |s| s.error_test_failures), rep("error_test_failures", "steps rejected by the error test")),
    ];
    counters
        .into_iter()
        .map(|(vr, name, desc, read, r)| {
            discrete_output(vr, name, VarType::Integer, desc, Read::Integer(read)).reported(r)
        })
        .collect()
}

/// The Boolean outputs: micromotion converged, bearings carried, flows windowed.
fn flag_outputs() -> Vec<PumpOutput> {
    let mut v = vec![discrete_output(
        vr::MICROMOTION_CONVERGED,
        "micromotion.converged",
        VarType::Boolean,
        "The micromotion loop at initialisation ended with a centre move below 0.1 um (false with micromotion = false)".into(),
        Read::Boolean(|v| v.micromotion.is_some_and(|r| r.converged)),
    )
    .reported(
        report("micromotion_converged", "micromotion converged", None, Fixed(0), Solver)
            .shown(Shown::Micromotion),
    )];
    for (g, vr, gear) in [
        (0, vr::G_BEARING_CARRIED, "G"),
        (1, vr::N_BEARING_CARRIED, "N"),
    ] {
        v.push(discrete_output(
            vr,
            BEARING_CARRIED[g].name,
            VarType::Boolean,
            format!("A film carries the mean load of the last completed revolution on the bearings of {gear} (eccentricity ratio <= 0.995); false before the first revolution"),
            Read::GearBoolean(g, |v, g| {
                v.model
                    .last_revolution()
                    .is_some_and(|r| gear_mean(r, g).bearing.is_some())
            }),
        ));
    }
    v.push(discrete_output(
        vr::FLOWS_WINDOWED,
        "flows.windowed",
        VarType::Boolean,
        "outlet.Q and inlet.Q are means over the last one to two table steps of rotation (true), or the instantaneous orifice flows at the present pressures (false): at t = 0, where they reflect the start pressures (a delivery flow of about -78 L/min at the default inputs), and with the shaft at rest. Skip samples with false when plotting the flow ripple".into(),
        Read::Boolean(|v| v.model.outputs().flows_windowed),
    ));
    v
}
