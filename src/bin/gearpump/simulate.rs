//! `gearpump simulate`: one operating point to periodic steady state, and `gearpump map`:
//! a grid of operating points in parallel.

use crate::plot::{line_chart, Series};
use clap::Args;
use gearpump::config::units::{BAR, CM3, L_PER_MIN, REV_PER_MIN, UM};
use gearpump::fmu::RunSummary;
use gearpump::geometry::{surface_tables, SurfaceTables};
use gearpump::mechanics::micromotion::{MicromotionMode, MicromotionReport};
use gearpump::model::{
    Inputs, ModelParameters, PumpModel, RevolutionStats, SteadyState, MAX_SHAFT_SPEED,
};
use gearpump::solver::SolverStatistics;
use gearpump::variables::{OutputValues, PumpView};
use gearpump::PumpDefinition;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use serde::Serialize;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Solver and table settings shared by `simulate` and `map`.
#[derive(Args, Clone, Debug)]
pub struct SolverArgs {
    /// Relative tolerance of the integrator on the chamber masses (a pressure error of
    /// rtol x bulk modulus: about 1.3 kPa at 200 bar for the default).
    #[arg(long, default_value_t = 1e-6)]
    pub rtol: f64,
    /// Sample spacing of the surface tables [deg].
    #[arg(long = "dphi", default_value_t = 0.25)]
    pub dphi_deg: f64,
    /// Stop when the mean delivery flow of two consecutive revolutions differs by less than
    /// this (relative).
    #[arg(long, default_value_t = DEFAULT_STEADY_TOLERANCE)]
    pub steady_tolerance: f64,
    /// Place the gear centres where the journal bearings carry the revolution-averaged
    /// loads and iterate until they move less than 0.1 um (thesis Figure 8); without it the
    /// centres stay at the bore centres (the bearing operating points are still reported).
    #[arg(long)]
    pub micromotion: bool,
}

#[derive(Args, Debug)]
pub struct SimulateArgs {
    /// Pump definition (TOML); the embedded reference pump when absent.
    #[arg(long)]
    pub pump: Option<PathBuf>,
    /// Driving-shaft speed [rev/min].
    #[arg(long = "speed")]
    pub speed_rpm: f64,
    /// Inlet pressure, absolute [bar].
    #[arg(long = "p-in", default_value_t = 1.12)]
    pub p_in_bar: f64,
    /// Outlet pressure, absolute [bar].
    #[arg(long = "p-out")]
    pub p_out_bar: f64,
    /// Largest number of revolutions to run (fewer when the periodic steady state is reached).
    #[arg(long, default_value_t = 30)]
    pub revs: u64,
    /// Print one JSON object instead of the human summary.
    #[arg(long)]
    pub json: bool,
    /// Write the last revolution, sampled every table step, to this CSV file.
    #[arg(long)]
    pub trace: Option<PathBuf>,
    /// Write PNG plots (delivery-flow ripple, chamber pressure against shaft angle, torque
    /// ripple, bearing-load locus of both gears) into this directory.
    #[arg(long, num_args = 0..=1, default_missing_value = "out/simulate")]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub solver: SolverArgs,
}

/// Default of `--steady-tolerance`; `fmu --run` calls its run converged on the same test.
pub const DEFAULT_STEADY_TOLERANCE: f64 = 1e-4;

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
    pub p_in_bar: f64,
    pub p_out_bar: f64,
    pub mean_delivery_flow_l_min: f64,
    pub mean_suction_flow_l_min: f64,
    pub theoretical_flow_l_min: f64,
    pub volumetric_efficiency: f64,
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
    pub displacement_cm3: f64,
    pub wall_time_s: f64,
    /// Relative tolerance the integrator ran at: `--rtol`, or [`LOW_SPEED_RTOL`] below
    /// [`LOW_SPEED_RPM`]; for `fmu --run` the FMU's `solver.rtol` (not tightened).
    pub rtol: f64,
    pub torque_terms_neglected: &'static str,
}

pub fn check_flag(name: &str, value: f64, lo: f64, hi: f64, unit: &str) -> Result<(), String> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(format!(
            "`{name}` = {} is out of range: allowed [{lo}, {hi}] {unit}",
            gearpump::config::number(value)
        ))
    }
}

impl SolverArgs {
    fn parameters(&self) -> Result<ModelParameters, String> {
        check_flag("--rtol", self.rtol, 1e-10, 1e-2, "")?;
        check_flag("--dphi", self.dphi_deg, 0.01, 2.0, "deg")?;
        check_flag("--steady-tolerance", self.steady_tolerance, 0.0, 0.1, "")?;
        Ok(ModelParameters {
            rtol: self.rtol,
            table_step: self.dphi_deg.to_radians(),
            micromotion: if self.micromotion {
                MicromotionMode::Converged
            } else {
                MicromotionMode::FixedCentres
            },
            ..Default::default()
        })
    }
}

/// Below this speed [rev/min] the integrator runs at [`LOW_SPEED_RTOL`] at most. Measured
/// (issue 15, defect 7; `simulate --revs 2`, reference pump, p_out 10-240 bar): at the default
/// rtol 1e-6 the BDF corrector failed ("Too many nonlinear solver failures within one
/// step") at 17 of 30 points of 1-20 rev/min and 4 of 9 at 25 rev/min, none from 30 rev/min
/// up (30-19000 rev/min, 6 revolutions); at rtol 1e-8 every point of 1-20 rev/min ran
/// (2 and 6 revolutions) in about the same wall time (10-19 k steps instead of 4-5 k). At
/// these speeds the leakage through the gaps carries most of the displaced volume and fills a
/// chamber in milliseconds, 1e4-1e6 times faster than a revolution (1-20 s per tooth space
/// at 1-20 rev/min): the problem is then extremely stiff and the long steps a loose
/// tolerance allows are not solved by the corrector. Not the gas-release law: no gas is
/// released at 1 rev/min, 200 bar, a point that failed.
pub const LOW_SPEED_RPM: f64 = 50.0;
/// Largest relative tolerance used below [`LOW_SPEED_RPM`].
pub const LOW_SPEED_RTOL: f64 = 1e-8;

/// `simulate` shows its progress once a run has taken longer than this.
const PROGRESS_AFTER: Duration = Duration::from_secs(2);

/// Largest `--speed` [rev/min]: the model's largest shaft speed, whole rev/min.
fn max_speed_rpm() -> f64 {
    (REV_PER_MIN.from_si(MAX_SHAFT_SPEED)).floor()
}

/// The model parameters for an operating point: `--rtol` tightened to [`LOW_SPEED_RTOL`]
/// below [`LOW_SPEED_RPM`].
pub fn parameters_for(parameters: &ModelParameters, inputs: Inputs) -> ModelParameters {
    let mut p = parameters.clone();
    if REV_PER_MIN.from_si(inputs.omega) < LOW_SPEED_RPM {
        p.rtol = p.rtol.min(LOW_SPEED_RTOL);
    }
    p
}

pub fn operating_inputs(speed_rpm: f64, p_in_bar: f64, p_out_bar: f64) -> Result<Inputs, String> {
    check_flag("--speed", speed_rpm, 1.0, max_speed_rpm(), "rev/min")?;
    check_flag("--p-in", p_in_bar, 0.05, 1000.0, "bar (absolute)")?;
    check_flag("--p-out", p_out_bar, 0.05, 1000.0, "bar (absolute)")?;
    Ok(Inputs {
        p_inlet: BAR.to_si(p_in_bar),
        p_outlet: BAR.to_si(p_out_bar),
        omega: REV_PER_MIN.to_si(speed_rpm),
    })
}

/// Run one operating point to periodic steady state on prepared tables.
pub fn run_point(
    pump: &PumpDefinition,
    tables: Arc<SurfaceTables>,
    parameters: &ModelParameters,
    inputs: Inputs,
    max_revs: u64,
    steady_tolerance: f64,
    progress: bool,
) -> Result<(PointReport, PumpModel), String> {
    let start = Instant::now();
    let parameters = &parameters_for(parameters, inputs);
    let mut model = PumpModel::with_tables(pump, tables, parameters.clone(), inputs)
        .map_err(|e| e.to_string())?;
    // A bar on stderr once the run has taken more than PROGRESS_AFTER (`map` has its own).
    let bar = ProgressBar::with_draw_target(Some(max_revs.max(2)), ProgressDrawTarget::hidden());
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} revolutions at most, {msg}",
        )
        .map_err(|e| e.to_string())?,
    );
    let mut shown = false;
    let steady =
        model.run_to_periodic_steady_state_with(max_revs.max(2), steady_tolerance, |done, q| {
            if progress && !shown && start.elapsed() > PROGRESS_AFTER {
                bar.set_draw_target(ProgressDrawTarget::stderr());
                shown = true;
            }
            bar.set_position(done);
            bar.set_message(format!(
                "mean delivery flow {:.4} L/min",
                L_PER_MIN.from_si(q)
            ));
        });
    bar.finish_and_clear();
    let mut steady = steady.map_err(|e| e.to_string())?;
    let mut micromotion = None;
    if parameters.micromotion == MicromotionMode::Converged {
        let report = model
            .converge_micromotion(max_revs.max(2), steady_tolerance)
            .map_err(|e| e.to_string())?;
        // All revolutions run, loop included, for the per-revolution statistics.
        steady.revolutions = model.completed_revolutions();
        micromotion = Some(report);
    }
    let wall = start.elapsed().as_secs_f64();
    let report = PointReport::from_model(&model, parameters, inputs, micromotion, steady, wall)?;
    Ok((report, model))
}

/// A value derived from the one given (rev/min from rad/s, bar from Pa) as given: rounded to
/// 12 significant digits, so that `--speed 1000` reports 1000 and not 999.9999999999999.
fn as_given(x: f64) -> f64 {
    format!("{x:.11e}").parse().unwrap_or(x)
}

/// An efficiency only where the machine pumps (p_out > p_in).
fn pumping(inputs_p_in: f64, inputs_p_out: f64, efficiency: f64) -> Option<f64> {
    (inputs_p_out > inputs_p_in && efficiency.is_finite()).then_some(efficiency)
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
struct RunFacts {
    p_inlet: f64,
    p_outlet: f64,
    omega: f64,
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
    fn from_model(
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
            p_in_bar: as_given(BAR.from_si(p_in)),
            p_out_bar: as_given(BAR.from_si(p_out)),
            mean_delivery_flow_l_min: L_PER_MIN.from_si(o.real("Q_mean")),
            mean_suction_flow_l_min: L_PER_MIN.from_si(o.real("Q_suction_mean")),
            theoretical_flow_l_min: o.real("displacement") * rpm * 1e3,
            volumetric_efficiency: o.real("eta_v"),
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
            hydromechanical_efficiency: pumping(p_in, p_out, o.real("eta_hm")),
            total_efficiency: pumping(p_in, p_out, o.real("eta_total")),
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
            wall_time_s: run.wall,
            rtol: run.rtol,
            torque_terms_neglected: TORQUE_TERMS_NEGLECTED,
        }
    }
}

fn write_trace(path: &Path, model: &PumpModel) -> Result<(), String> {
    let tr = model.last_revolution_trace();
    let mut text = String::from("phi_deg,time_s,delivery_flow_m3_per_s,suction_flow_m3_per_s,torque_n_m,chamber_g0_pressure_pa\n");
    for i in 0..tr.angle.len() {
        text.push_str(&format!(
            "{},{},{},{},{},{}\n",
            tr.angle[i].to_degrees(),
            tr.time[i],
            tr.delivery_flow[i],
            tr.suction_flow[i],
            tr.torque[i],
            tr.chamber_pressure[i]
        ));
    }
    if let Some(dir) = path.parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir)
                .map_err(|e| format!("cannot create `{}`: {e}", dir.display()))?;
        }
    }
    std::fs::write(path, text).map_err(|e| format!("cannot write `{}`: {e}", path.display()))
}

fn write_plots(dir: &Path, model: &PumpModel) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create `{}`: {e}", dir.display()))?;
    let tr = model.last_revolution_trace();
    let flow = dir.join("delivery_flow.png");
    line_chart(
        &flow,
        "Delivery flow over one revolution (thesis Fig. 37)",
        "shaft angle [deg]",
        "delivery flow [L/min]",
        &[Series {
            name: "outlet.Q".into(),
            points: tr
                .angle
                .iter()
                .zip(&tr.delivery_flow)
                .map(|(a, q)| (a.to_degrees(), L_PER_MIN.from_si(*q)))
                .collect(),
        }],
    )?;
    let pressure = dir.join("chamber_pressure.png");
    line_chart(
        &pressure,
        "Pressure of chamber G0 (tooth space 0 of the driving gear G) against shaft angle (thesis Fig. 40)",
        "shaft angle [deg]",
        "pressure [bar]",
        &[
            Series {
                name: "G0: tooth space 0 of the driving gear G".into(),
                points: tr
                    .angle
                    .iter()
                    .zip(&tr.chamber_pressure)
                    .map(|(a, p)| (a.to_degrees(), BAR.from_si(*p)))
                    .collect(),
            },
            // The angles at which G0 holds released gas (below the gas saturation pressure).
            Series {
                name: match model.last_revolution() {
                    Some(r) => format!(
                        "G0 with released gas (largest fraction of any chamber {:.4}, over {:.2} deg)",
                        r.max_released_gas_fraction,
                        r.released_gas_span.to_degrees()
                    ),
                    None => "G0 with released gas".into(),
                },
                points: tr
                    .angle
                    .iter()
                    .zip(&tr.chamber_pressure)
                    .filter(|(_, &p)| model.network().fluid.released_gas_fraction(p) > 0.0)
                    .map(|(a, p)| (a.to_degrees(), BAR.from_si(*p)))
                    .collect(),
            },
        ],
    )?;
    let torque = dir.join("torque.png");
    let along = |v: &[f64]| -> Vec<(f64, f64)> {
        tr.angle
            .iter()
            .zip(v)
            .map(|(a, t)| (a.to_degrees(), *t))
            .collect()
    };
    line_chart(
        &torque,
        "Shaft torque ripple over one revolution (Eq. 12-13)",
        "shaft angle [deg]",
        "torque [N m]",
        &[
            Series {
                name: "total (pressure + friction)".into(),
                points: along(&tr.torque),
            },
            Series {
                name: "pressure part".into(),
                points: along(&tr.pressure_torque),
            },
        ],
    )?;
    // The load each of a gear's two bearings carries, as a locus in the fixed frame (the
    // polar diagram of the bearing load over one revolution), with the mean load vector.
    let bearing = dir.join("bearing_load.png");
    let half = gearpump::mechanics::micromotion::BEARINGS_PER_GEAR;
    let mut series = Vec::new();
    for (name, forces) in [("G", &tr.drive_force), ("N", &tr.driven_force)] {
        let points: Vec<(f64, f64)> = forces.iter().map(|f| (f[0] / half, f[1] / half)).collect();
        let n = points.len().max(1) as f64;
        let mean = points
            .iter()
            .fold((0.0, 0.0), |m, p| (m.0 + p.0 / n, m.1 + p.1 / n));
        series.push(Series {
            name: format!("bearing load of {name} over the revolution"),
            points,
        });
        series.push(Series {
            name: format!("mean load of {name}"),
            points: vec![(0.0, 0.0), mean],
        });
    }
    line_chart(
        &bearing,
        "Load on each journal bearing over one revolution (fixed frame)",
        "F_x [N]",
        "F_y [N]",
        &series,
    )?;
    Ok(vec![flow, pressure, torque, bearing])
}

pub fn print_human(r: &PointReport) {
    println!(
        "operating point: {:.0} rev/min, inlet {:.2} bar, outlet {:.1} bar (absolute)",
        r.speed_rpm, r.p_in_bar, r.p_out_bar
    );
    println!(
        "  displacement (tables)      {:10.4} cm3/rev",
        r.displacement_cm3
    );
    println!(
        "  mean delivery flow         {:10.4} L/min",
        r.mean_delivery_flow_l_min
    );
    println!(
        "  theoretical flow (D n)     {:10.4} L/min",
        r.theoretical_flow_l_min
    );
    println!(
        "  volumetric efficiency      {:10.5}",
        r.volumetric_efficiency
    );
    println!(
        "  flow non-uniformity        {:10.5}  ((max-min)/mean, last revolution)",
        r.flow_nonuniformity
    );
    println!(
        "  chamber pressure max/min   {:10.2} / {:.3} bar",
        r.max_chamber_pressure_bar, r.min_chamber_pressure_bar
    );
    println!(
        "  released gas               {:10.5}  (largest volume fraction of a chamber, for {:.2} deg of shaft angle)",
        r.max_released_gas_fraction, r.released_gas_span_deg
    );
    println!(
        "  mean shaft torque          {:10.3} N m  (Eq. 12-13)",
        r.mean_torque_n_m
    );
    let share = |t: f64| 100.0 * t / r.mean_torque_n_m;
    for (what, t) in [
        ("pressure          ", r.mean_pressure_torque_n_m),
        ("gap friction      ", r.mean_friction_torque_n_m),
        ("bearing friction  ", r.mean_bearing_friction_torque_n_m),
        ("teeth friction    ", r.mean_mesh_friction_torque_n_m),
    ] {
        println!("    {what}       {t:10.3} N m  ({:.2} %)", share(t));
    }
    println!("    (gap friction: tip, side and radial gaps, Eq. 29-41; bearing friction: four");
    println!("    journal bearings, Reynolds film; teeth friction: Benedict-Kelley EHL contact)");
    println!("    neglected: {}", r.torque_terms_neglected);
    match (r.hydromechanical_efficiency, r.total_efficiency) {
        (Some(hm), Some(total)) => {
            println!("  efficiency hydromech./total {hm:9.4} / {total:.4}")
        }
        _ => println!(
            "  efficiency                 none: p_out <= p_in, the machine is not pumping (driven by the pressure difference)"
        ),
    }
    println!(
        "  mean contact force         {:10.1} N  (along the line of action, Eq. 63)",
        r.mean_contact_force_n
    );
    for (name, load, angle, e, h, axial, offset) in [
        (
            "G",
            r.drive_bearing_load_n,
            r.drive_bearing_load_angle_deg,
            r.drive_eccentricity_ratio,
            r.drive_min_film_thickness_um,
            r.drive_axial_force_n,
            r.drive_centre_offset_um,
        ),
        (
            "N",
            r.driven_bearing_load_n,
            r.driven_bearing_load_angle_deg,
            r.driven_eccentricity_ratio,
            r.driven_min_film_thickness_um,
            r.driven_axial_force_n,
            r.driven_centre_offset_um,
        ),
    ] {
        let film = match (e, h) {
            (Some(e), Some(h)) => format!("eccentricity {e:.4}, h_min {h:.2} um"),
            _ => "no film carries this load".to_string(),
        };
        println!(
            "  gear {name}: bearing load {load:8.1} N at {angle:7.1} deg (each of 2), {film}, \
             axial {axial:.1} N, centre ({:.2}, {:.2}) um",
            offset[0], offset[1]
        );
    }
    println!(
        "  gear centres               {}",
        match r.micromotion_converged {
            Some(converged) => format!(
                "where the bearings carry the mean loads, after {} micromotion iterations{}",
                r.micromotion_iterations,
                if converged { "" } else { " (not converged)" }
            ),
            None => "fixed at the bore centres (no --micromotion)".to_string(),
        }
    );
    if let Some(e) = &r.bearing_error {
        println!("  warning: {e}");
    }
    println!(
        "  mass balance error         {:10.2e}  (per revolution, of the throughput)",
        r.mass_balance_error
    );
    println!(
        "  revolutions {} ({}), steps {} ({:.0}/rev), RHS {} ({:.2}/step), wall {:.2} s{}",
        r.revolutions,
        if r.converged {
            "periodic steady state"
        } else {
            "not yet periodic: run longer"
        },
        r.steps,
        r.steps_per_revolution,
        r.rhs_evaluations,
        r.rhs_per_step,
        r.wall_time_s,
        if r.speed_rpm < LOW_SPEED_RPM && r.rtol <= LOW_SPEED_RTOL {
            format!(
                ", rtol {:e} (at most {LOW_SPEED_RTOL:e} below {LOW_SPEED_RPM} rev/min)",
                r.rtol
            )
        } else {
            format!(", rtol {:e}", r.rtol)
        }
    );
}

pub fn simulate(args: SimulateArgs) -> Result<(), String> {
    let pump = crate::load_pump(args.pump.as_ref())?;
    let parameters = args.solver.parameters()?;
    let inputs = operating_inputs(args.speed_rpm, args.p_in_bar, args.p_out_bar)?;
    check_flag("--revs", args.revs as f64, 2.0, 10000.0, "revolutions")?;
    let tables = Arc::new(surface_tables(&pump, parameters.table_step).map_err(|e| e.to_string())?);
    let (report, model) = run_point(
        &pump,
        tables,
        &parameters,
        inputs,
        args.revs,
        args.solver.steady_tolerance,
        true,
    )?;
    if let Some(path) = &args.trace {
        write_trace(path, &model)?;
    }
    let plots = match &args.plot {
        Some(dir) => write_plots(dir, &model)?,
        None => vec![],
    };
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?
        );
    } else {
        print_human(&report);
        if let Some(path) = &args.trace {
            println!("  trace written to {}", path.display());
        }
        for p in plots {
            println!("  plot written to {}", p.display());
        }
    }
    Ok(())
}

#[derive(Args, Debug)]
pub struct MapArgs {
    /// Pump definition (TOML); the embedded reference pump when absent.
    #[arg(long)]
    pub pump: Option<PathBuf>,
    /// Speeds [rev/min], comma separated (default: thesis Table 6).
    #[arg(long, value_delimiter = ',', default_values_t = vec![1000.0, 1500.0, 1800.0, 2200.0])]
    pub speeds: Vec<f64>,
    /// Outlet pressures, absolute [bar], comma separated (default: thesis Table 6).
    #[arg(long, value_delimiter = ',', default_values_t = vec![20.0, 50.0, 100.0, 150.0, 200.0, 240.0])]
    pub pressures: Vec<f64>,
    /// Inlet pressure, absolute [bar].
    #[arg(long = "p-in", default_value_t = 1.12)]
    pub p_in_bar: f64,
    /// Largest number of revolutions per point.
    #[arg(long, default_value_t = 30)]
    pub revs: u64,
    /// Output directory for map.csv and volumetric_efficiency.png.
    #[arg(long, default_value = "out/map")]
    pub out: PathBuf,
    #[command(flatten)]
    pub solver: SolverArgs,
}

pub fn map(args: MapArgs) -> Result<(), String> {
    let pump = crate::load_pump(args.pump.as_ref())?;
    let parameters = args.solver.parameters()?;
    if args.speeds.is_empty() || args.pressures.is_empty() {
        return Err("`--speeds` and `--pressures` need at least one value each".into());
    }
    let mut points = Vec::new();
    for &s in &args.speeds {
        for &p in &args.pressures {
            points.push((s, p, operating_inputs(s, args.p_in_bar, p)?));
        }
    }
    let tables = Arc::new(surface_tables(&pump, parameters.table_step).map_err(|e| e.to_string())?);
    let bar = ProgressBar::new(points.len() as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} operating points {msg}",
        )
        .map_err(|e| e.to_string())?,
    );
    let start = Instant::now();
    let results: Vec<Result<PointReport, String>> = points
        .par_iter()
        .map(|(s, p, inputs)| {
            let r = run_point(
                &pump,
                tables.clone(),
                &parameters,
                *inputs,
                args.revs,
                args.solver.steady_tolerance,
                false,
            )
            .map(|(r, _)| r)
            .map_err(|e| format!("{s} rev/min, {p} bar: {e}"));
            bar.inc(1);
            r
        })
        .collect();
    bar.finish_and_clear();
    let reports: Vec<PointReport> = results.into_iter().collect::<Result<_, _>>()?;
    std::fs::create_dir_all(&args.out)
        .map_err(|e| format!("cannot create `{}`: {e}", args.out.display()))?;
    let csv_path = args.out.join("map.csv");
    let mut csv = std::fs::File::create(&csv_path).map_err(|e| e.to_string())?;
    writeln!(
        csv,
        "speed_rpm,p_in_bar,p_out_bar,mean_delivery_flow_l_min,theoretical_flow_l_min,volumetric_efficiency,flow_nonuniformity,max_chamber_pressure_bar,min_chamber_pressure_bar,mean_torque_n_m,revolutions,steps,wall_time_s,hydromechanical_efficiency,mean_pressure_torque_n_m,mean_friction_torque_n_m,mean_bearing_friction_torque_n_m,mean_mesh_friction_torque_n_m"
    )
    .map_err(|e| e.to_string())?;
    for r in &reports {
        writeln!(
            csv,
            "{},{},{},{:.6},{:.6},{:.6},{:.6},{:.4},{:.5},{:.5},{},{},{:.3},{},{:.5},{:.5},{:.5},{:.5}",
            r.speed_rpm,
            r.p_in_bar,
            r.p_out_bar,
            r.mean_delivery_flow_l_min,
            r.theoretical_flow_l_min,
            r.volumetric_efficiency,
            r.flow_nonuniformity,
            r.max_chamber_pressure_bar,
            r.min_chamber_pressure_bar,
            r.mean_torque_n_m,
            r.revolutions,
            r.steps,
            r.wall_time_s,
            // Empty where the machine is not pumping (p_out <= p_in): no efficiency.
            r.hydromechanical_efficiency
                .map_or(String::new(), |e| format!("{e:.6}")),
            r.mean_pressure_torque_n_m,
            r.mean_friction_torque_n_m,
            r.mean_bearing_friction_torque_n_m,
            r.mean_mesh_friction_torque_n_m
        )
        .map_err(|e| e.to_string())?;
    }
    let series: Vec<Series> = args
        .speeds
        .iter()
        .map(|&s| Series {
            name: format!("{s:.0} rev/min"),
            points: reports
                .iter()
                .filter(|r| (r.speed_rpm - s).abs() < 1e-6)
                .map(|r| (r.p_out_bar, r.volumetric_efficiency))
                .collect(),
        })
        .collect();
    let png = args.out.join("volumetric_efficiency.png");
    line_chart(
        &png,
        "Volumetric efficiency against delivery pressure (thesis Fig. 34)",
        "delivery pressure [bar abs]",
        "volumetric efficiency [-]",
        &series,
    )?;
    println!(
        "{:>8} {:>8} {:>12} {:>8} {:>10} {:>10} {:>8}",
        "rev/min", "bar", "Q [L/min]", "eta_v", "(max-min)/mean", "T [N m]", "eta_hm"
    );
    for r in &reports {
        println!(
            "{:8.0} {:8.1} {:12.4} {:8.5} {:10.4} {:10.3} {:>8}",
            r.speed_rpm,
            r.p_out_bar,
            r.mean_delivery_flow_l_min,
            r.volumetric_efficiency,
            r.flow_nonuniformity,
            r.mean_torque_n_m,
            r.hydromechanical_efficiency
                .map_or("-".to_string(), |e| format!("{e:.5}"))
        );
    }
    println!(
        "{} points in {:.1} s on {} threads; wrote {} and {}",
        reports.len(),
        start.elapsed().as_secs_f64(),
        rayon::current_num_threads(),
        csv_path.display(),
        png.display()
    );
    Ok(())
}
