//! `gearpump simulate`: one operating point to periodic steady state. Its arguments and
//! the run are here; the result ([`PointReport`]), its printed summary and the plots are in
//! the submodules. `gearpump map` runs many points the same way (`crate::map`).

mod plots;
mod report;
mod summary;

pub use report::PointReport;
pub use summary::print_human;

use clap::Args;
use gearpump::config::units::{BAR, L_PER_MIN, REV_PER_MIN};
use gearpump::geometry::{surface_tables, SurfaceTables};
use gearpump::mechanics::micromotion::MicromotionMode;
use gearpump::model::{Inputs, ModelParameters, PumpModel, MAX_SHAFT_SPEED};
use gearpump::PumpDefinition;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use plots::write_plots;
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
    /// Fluid temperature [deg C]: viscosity, density and bulk modulus follow the pump file's
    /// oil (its `fluid` section); default: the file's `fluid.temperature_c`.
    #[arg(long = "temperature-c")]
    pub temperature_c: Option<f64>,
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

/// Check a temperature flag [deg C] against the range of the fluid laws.
pub fn check_temperature(name: &str, t_c: f64) -> Result<(), String> {
    let (lo, hi) = gearpump::config::TEMPERATURE_RANGE_C;
    check_flag(&format!("--{name}"), t_c, lo, hi, "deg C")
}

/// `pump` with its fluid at `t_c` [deg C] (unchanged for None), the flag named `name`.
pub fn at_temperature(
    mut pump: PumpDefinition,
    name: &str,
    t_c: Option<f64>,
) -> Result<PumpDefinition, String> {
    if let Some(t) = t_c {
        check_temperature(name, t)?;
        pump.fluid.temperature_c = t;
    }
    Ok(pump)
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
    pub fn parameters(&self) -> Result<ModelParameters, String> {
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

/// Below this speed [rev/min] the integrator runs at [`LOW_SPEED_RTOL`] at most. At these
/// speeds the leakage through the gaps carries most of the displaced volume and fills a
/// chamber in milliseconds, 1e4-1e6 times faster than a revolution (1-20 s per tooth space
/// at 1-20 rev/min): the problem is extremely stiff, and the long steps a loose tolerance
/// allows are not solved by the BDF corrector. With `simulate --revs 2` on the reference
/// pump at p_out 10-240 bar, rtol 1e-6 fails ("Too many nonlinear solver failures within
/// one step") at 17 of 30 points of 1-20 rev/min and 4 of 9 at 25 rev/min, none from 30
/// rev/min up (30-19000 rev/min, 6 revolutions); rtol 1e-8 runs every point of 1-20 rev/min
/// (2 and 6 revolutions) in about the same wall time (10-19 k steps instead of 4-5 k). Not
/// the gas-release law: no gas is released at 1 rev/min, 200 bar, a point that fails.
pub const LOW_SPEED_RPM: f64 = 50.0;
/// Largest relative tolerance used below [`LOW_SPEED_RPM`].
pub const LOW_SPEED_RTOL: f64 = 1e-8;

/// `simulate` shows its progress once a run has taken longer than this.
const PROGRESS_AFTER: Duration = Duration::from_secs(2);

/// Largest `--speed` [rev/min]: the model's largest shaft speed, whole rev/min.
pub fn max_speed_rpm() -> f64 {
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

pub fn simulate(args: SimulateArgs) -> Result<(), String> {
    let pump = crate::load_pump(args.pump.as_ref())?;
    let pump = at_temperature(pump, "temperature-c", args.solver.temperature_c)?;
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
