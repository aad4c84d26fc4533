//! The result of one operating point ([`PointReport`]): from a model run to its periodic
//! steady state or from a run of the packaged FMU, both from the outputs of the catalogue.

use gearpump::config::units::{BAR, CM3, L_PER_MIN, REV_PER_MIN, UM};
use gearpump::fmu::RunSummary;
use gearpump::mechanics::micromotion::{MicromotionMode, MicromotionReport};
use gearpump::model::{Inputs, ModelParameters, PumpModel, RevolutionStats, SteadyState};
use gearpump::solver::SolverStatistics;
use gearpump::variables::{OutputValues, PumpView};
use serde::Serialize;

/// The terms of the shaft torque that the model leaves out (Eq. 12; `mechanics::loads`).
pub const TORQUE_TERMS_NEGLECTED: &str = "churning losses (Eq. 12: no published drag model \
     fits gears flooded in a sealed housing; their viscous drag is the gap friction), mixed \
     friction of the bearings and teeth, gear inertia";

/// The result of one operating point, as printed by `simulate --json` and one row of `map`;
/// `fmu --run` fills it from the FMU's outputs ([`PointReport::from_fmu`]) and prints it
/// with the same printer.
#[derive(Debug, Clone, Serialize)]
pub struct PointReport {
    pub speed_rpm: f64,
    /// Fluid temperature [deg C].
    pub temperature_c: f64,
    pub p_in_bar: f64,
    pub p_out_bar: f64,
    pub mean_delivery_flow_l_min: f64,
    pub mean_suction_flow_l_min: f64,
    pub theoretical_flow_l_min: f64,
    /// Mean delivery flow / theoretical flow; None (null) when the machine does not deliver
    /// (p_out <= p_in, or the leakage exceeds the displacement: a ratio <= 0).
    pub volumetric_efficiency: Option<f64>,
    pub flow_nonuniformity: f64,
    pub max_chamber_pressure_bar: f64,
    pub min_chamber_pressure_bar: f64,
    /// Largest volume fraction of released gas (and vapour) of any chamber, and the longest
    /// shaft-angle span over which one chamber holds released gas (`fluid.rs`).
    pub max_released_gas_fraction: f64,
    pub released_gas_span_deg: f64,
    /// Mean shaft torque (Eq. 12-13): pressure, gap friction (tip, side and radial), bearing
    /// and teeth-contact friction.
    pub mean_torque_n_m: f64,
    pub mean_pressure_torque_n_m: f64,
    pub mean_friction_torque_n_m: f64,
    /// M_bear and M_EHL of Eq. 12, revolution means [N m].
    pub mean_bearing_friction_torque_n_m: f64,
    pub mean_mesh_friction_torque_n_m: f64,
    /// M_churn of Eq. 12: not modelled, always null (see `torque_terms_neglected`).
    pub mean_churning_torque_n_m: Option<f64>,
    /// (p_out - p_in) D / (2 pi T); None (null) when p_out <= p_in: the machine is then not
    /// pumping and the ratio is no efficiency.
    pub hydromechanical_efficiency: Option<f64>,
    /// (p_out - p_in) Q / (T omega); None as above.
    pub total_efficiency: Option<f64>,
    /// Mean contact force along the line of action [N].
    pub mean_contact_force_n: f64,
    /// Mean load on each of the two journal bearings of G [N], and its direction [deg].
    pub drive_bearing_load_n: f64,
    pub drive_bearing_load_angle_deg: f64,
    pub drive_eccentricity_ratio: Option<f64>,
    pub drive_attitude_angle_deg: Option<f64>,
    pub drive_min_film_thickness_um: Option<f64>,
    /// Mean axial force on G [N] (+ towards the rear plate).
    pub drive_axial_force_n: f64,
    pub driven_bearing_load_n: f64,
    pub driven_bearing_load_angle_deg: f64,
    pub driven_eccentricity_ratio: Option<f64>,
    pub driven_attitude_angle_deg: Option<f64>,
    pub driven_min_film_thickness_um: Option<f64>,
    pub driven_axial_force_n: f64,
    /// Gear-centre offsets from the bore centres [um] (x, y).
    pub drive_centre_offset_um: [f64; 2],
    pub driven_centre_offset_um: [f64; 2],
    /// "fixed_centres" or "converged".
    pub micromotion: &'static str,
    /// Centre updates of the micromotion loop (0 with fixed centres).
    pub micromotion_iterations: u32,
    /// None (null) when the micromotion loop was not run (fixed centres).
    pub micromotion_converged: Option<bool>,
    /// Why a bearing operating point is missing (the load exceeds what the film carries).
    pub bearing_error: Option<String>,
    pub mass_balance_error: f64,
    pub revolutions: u64,
    pub converged: bool,
    pub steps: u64,
    pub steps_per_revolution: f64,
    pub rhs_evaluations: u64,
    pub rhs_per_step: f64,
    pub jacobian_evaluations: u64,
    pub error_test_failures: u64,
    /// Displacement carried by the chambers (the tables), the reference of eta_v.
    pub displacement_cm3: f64,
    /// Nominal displacement of the single-flank formula (the catalogue figure).
    pub displacement_nominal_cm3: f64,
    pub wall_time_s: f64,
    /// Relative tolerance the integrator ran at: `--rtol`, or [`super::LOW_SPEED_RTOL`] below
    /// [`super::LOW_SPEED_RPM`]; for `fmu --run` the FMU's `solver.rtol` (not tightened).
    pub rtol: f64,
    pub torque_terms_neglected: &'static str,
}

/// A value derived from the one given (rev/min from rad/s, bar from Pa) as given: rounded to
/// 12 significant digits, so that `--speed 1000` reports 1000 and not 999.9999999999999.
fn as_given(x: f64) -> f64 {
    format!("{x:.11e}").parse().unwrap_or(x)
}

/// Whether the machine delivers: it pumps against the pressure difference (p_out > p_in)
/// and its mean delivery exceeds the leakage (eta_v > 0).
pub fn delivering(p_in: f64, p_out: f64, eta_v: f64) -> bool {
    p_out > p_in && eta_v > 0.0 && eta_v.is_finite()
}

/// An efficiency only where the machine delivers.
fn pumping(delivers: bool, efficiency: f64) -> Option<f64> {
    (delivers && efficiency.is_finite()).then_some(efficiency)
}

fn micromotion_name(on: bool) -> &'static str {
    if on {
        "converged"
    } else {
        "fixed_centres"
    }
}

/// What the summary takes besides the outputs: the operating point, the settings and the
/// run's own facts.
pub(super) struct RunFacts {
    p_inlet: f64,
    p_outlet: f64,
    omega: f64,
    /// Fluid temperature [K].
    temperature: f64,
    rtol: f64,
    /// Centres placed by the micromotion loop (false: fixed at the bore centres).
    micromotion: bool,
    bearing_error: Option<String>,
    revolutions: u64,
    converged: bool,
    wall: f64,
}

impl PointReport {
    /// The summary of a model run to its periodic steady state (`simulate`, `map`): its
    /// outputs read from the model as the FMU reads them (`variables::pump_outputs`).
    pub(super) fn from_model(
        model: &PumpModel,
        parameters: &ModelParameters,
        inputs: Inputs,
        micromotion: Option<MicromotionReport>,
        steady: SteadyState,
        wall: f64,
    ) -> Result<Self, String> {
        let rev: RevolutionStats = model
            .last_revolution()
            .cloned()
            .ok_or("no revolution was completed")?;
        let outputs = OutputValues::of_model(&PumpView {
            model,
            statistics_base: SolverStatistics::default(),
            micromotion,
        });
        Ok(Self::from_outputs(
            &outputs,
            RunFacts {
                p_inlet: inputs.p_inlet,
                p_outlet: inputs.p_outlet,
                omega: inputs.omega,
                temperature: model.temperature(),
                rtol: parameters.rtol,
                micromotion: parameters.micromotion == MicromotionMode::Converged,
                bearing_error: rev.loads.bearing_error.clone(),
                revolutions: steady.revolutions,
                converged: steady.converged,
                wall,
            },
        ))
    }

    /// The summary of a co-simulation run of the FMU, from its outputs at the end (read
    /// through FMI by [`gearpump::fmu::run_fmu`]). The run is called converged when the
    /// means of its last two revolutions differ by less than `steady_tolerance`.
    pub fn from_fmu(run: &RunSummary, steady_tolerance: f64, wall: f64) -> Result<Self, String> {
        let e = &run.end;
        let o = &e.outputs;
        let revolutions = o.integer("revolutions");
        if revolutions < 1 {
            return Err(
                "the FMU completed no revolution: run it longer (--duration-s) for the per-revolution summary"
                    .into(),
            );
        }
        let converged = match run.revolution_means.as_slice() {
            [.., a, b] => ((b - a) / b).abs() < steady_tolerance,
            _ => false,
        };
        let mut bearing_error = None;
        for gear in ["G", "N"] {
            if !o.boolean(&format!("{gear}.bearing.carried")) && bearing_error.is_none() {
                bearing_error = Some(format!(
                    "journal bearings of gear {gear}: no film carries the mean load of {:.1} N per bearing (eccentricity ratio beyond 0.995)",
                    o.real(&format!("{gear}.bearing.F"))
                ));
            }
        }
        Ok(Self::from_outputs(
            o,
            RunFacts {
                p_inlet: e.p_inlet,
                p_outlet: e.p_outlet,
                omega: e.omega,
                temperature: e.temperature,
                rtol: e.rtol,
                micromotion: e.micromotion,
                bearing_error,
                revolutions: revolutions as u64,
                converged,
                wall,
            },
        ))
    }

    /// The one body of both summaries: the outputs by their names of the catalogue.
    fn from_outputs(o: &OutputValues, run: RunFacts) -> Self {
        let rpm = as_given(REV_PER_MIN.from_si(run.omega));
        let revs = run.revolutions;
        let (p_in, p_out) = (run.p_inlet, run.p_outlet);
        let delivers = delivering(p_in, p_out, o.real("eta_v"));
        // The bearing operating point of gear G or N where a film carries the load.
        let film = |gear: &str, name: &str, scale: fn(f64) -> f64| {
            o.boolean(&format!("{gear}.bearing.carried"))
                .then(|| scale(o.real(&format!("{gear}.{name}"))))
        };
        let um = |gear: &str| {
            [
                UM.from_si(o.real(&format!("{gear}.centre.x"))),
                UM.from_si(o.real(&format!("{gear}.centre.y"))),
            ]
        };
        let count = |name: &str| o.integer(name).max(0) as u64;
        let (steps, rhs) = (count("solver.steps"), count("solver.rhs_evaluations"));
        PointReport {
            speed_rpm: rpm,
            temperature_c: run.temperature - gearpump::model::ZERO_CELSIUS,
            p_in_bar: as_given(BAR.from_si(p_in)),
            p_out_bar: as_given(BAR.from_si(p_out)),
            mean_delivery_flow_l_min: L_PER_MIN.from_si(o.real("Q_mean")),
            mean_suction_flow_l_min: L_PER_MIN.from_si(o.real("Q_suction_mean")),
            theoretical_flow_l_min: o.real("displacement") * rpm * 1e3,
            volumetric_efficiency: pumping(delivers, o.real("eta_v")),
            flow_nonuniformity: o.real("flow_nonuniformity"),
            max_chamber_pressure_bar: BAR.from_si(o.real("p_chamber_max")),
            min_chamber_pressure_bar: BAR.from_si(o.real("p_chamber_min")),
            max_released_gas_fraction: o.real("gas_fraction_max"),
            released_gas_span_deg: o.real("gas_release_span").to_degrees(),
            mean_torque_n_m: o.real("tau_mean"),
            mean_pressure_torque_n_m: o.real("tau_pressure_mean"),
            mean_friction_torque_n_m: o.real("tau_friction_mean"),
            mean_bearing_friction_torque_n_m: o.real("tau_bearing_mean"),
            mean_mesh_friction_torque_n_m: o.real("tau_mesh_mean"),
            mean_churning_torque_n_m: None,
            hydromechanical_efficiency: pumping(delivers, o.real("eta_hm")),
            total_efficiency: pumping(delivers, o.real("eta_total")),
            mean_contact_force_n: o.real("contact.F_mean"),
            drive_bearing_load_n: o.real("G.bearing.F"),
            drive_bearing_load_angle_deg: o.real("G.bearing.angle").to_degrees(),
            drive_eccentricity_ratio: film("G", "bearing.eccentricity", |x| x),
            drive_attitude_angle_deg: film("G", "bearing.attitude", f64::to_degrees),
            drive_min_film_thickness_um: film("G", "bearing.h_min", |x| UM.from_si(x)),
            drive_axial_force_n: o.real("G.F_z_mean"),
            driven_bearing_load_n: o.real("N.bearing.F"),
            driven_bearing_load_angle_deg: o.real("N.bearing.angle").to_degrees(),
            driven_eccentricity_ratio: film("N", "bearing.eccentricity", |x| x),
            driven_attitude_angle_deg: film("N", "bearing.attitude", f64::to_degrees),
            driven_min_film_thickness_um: film("N", "bearing.h_min", |x| UM.from_si(x)),
            driven_axial_force_n: o.real("N.F_z_mean"),
            drive_centre_offset_um: um("G"),
            driven_centre_offset_um: um("N"),
            micromotion: micromotion_name(run.micromotion),
            micromotion_iterations: o.integer("micromotion.iterations").max(0) as u32,
            micromotion_converged: run.micromotion.then(|| o.boolean("micromotion.converged")),
            bearing_error: run.bearing_error,
            mass_balance_error: o.real("mass_balance_error"),
            revolutions: revs,
            converged: run.converged,
            steps,
            steps_per_revolution: steps as f64 / revs as f64,
            rhs_evaluations: rhs,
            rhs_per_step: rhs as f64 / steps.max(1) as f64,
            jacobian_evaluations: count("solver.jacobian_evaluations"),
            error_test_failures: count("solver.error_test_failures"),
            displacement_cm3: CM3.from_si(o.real("displacement")),
            displacement_nominal_cm3: CM3.from_si(o.real("displacement_nominal")),
            wall_time_s: run.wall,
            rtol: run.rtol,
            torque_terms_neglected: TORQUE_TERMS_NEGLECTED,
        }
    }
}
