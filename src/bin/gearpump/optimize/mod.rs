//! `gearpump optimize`: the relief-groove search of thesis V. The geometric stage
//! (V.1, Eq. 92-93) and the simulation stage (argmin particle swarm over `PumpModel` runs):
//! writes DIR/optimized_pump.toml and DIR/report.json, and with the simulation stage the
//! Table 8 comparison and the plots of Figures 38-41.
//!
//! * [`geometric`]: the exhaustive search over the Table 7 grid and its report;
//! * [`simulation`]: the particle swarm over simulated designs, the Table 8 comparison;
//! * [`plots`]: the PNG plots of Figures 38-41.

mod geometric;
mod plots;
mod simulation;

use gearpump::config::units::BAR;
use gearpump::optimize::{
    parse_points, Design, MeshWindow, ObjectiveWeights, ParameterSpace, SimulationSettings,
    SimulationWeights, WindowOptions,
};
use std::path::{Path, PathBuf};

use geometric::{geometric_stage, write_geometric};
use simulation::{simulation_stage, verify_geometric};

/// Which stage to run.
#[derive(Clone, Copy, PartialEq, clap::ValueEnum)]
pub enum Stage {
    /// Thesis Eq. 92-93: TF1 + TF2, exhaustive search over the Table 7 grid.
    Geometric,
    /// The particle swarm over simulated designs, from the pump's own grooves.
    Simulation,
    /// The geometric stage, then the particle swarm from its optimum.
    Both,
}

#[derive(clap::Args)]
pub struct OptimizeArgs {
    /// Pump definition (TOML); the embedded reference pump when absent.
    #[arg(long)]
    pub pump: Option<PathBuf>,
    /// Stage to run. `both` (the default) verifies the geometric optimum by simulation and
    /// refines it; `geometric` alone judges the grooves by the geometric objective only, and
    /// its design is still simulated against the reference's grooves afterwards.
    #[arg(long, value_enum, default_value = "both")]
    pub stage: Stage,
    /// Grid step of W, h, d1, d2 over the Table 7 ranges [normal modules].
    #[arg(long, value_name = "MODULES", default_value_t = 0.25)]
    pub grid_step: f64,
    /// Number n of TF2 points (Eq. 93).
    #[arg(long, default_value_t = 5)]
    pub tf2_points: usize,
    /// Spacing dphi of the TF2 points [deg].
    #[arg(long, value_name = "DEG", default_value_t = 1.0)]
    pub spacing_deg: f64,
    /// Angle step of the chamber sections [deg].
    #[arg(long, value_name = "DEG", default_value_t = 0.25)]
    pub angle_step_deg: f64,
    /// Half-width of the angle window about phi_DC_MIN [deg].
    #[arg(long, value_name = "DEG", default_value_t = 14.0)]
    pub window_deg: f64,
    /// Weight of TF1 (over the tooth pitch angle).
    #[arg(long, default_value_t = 1.0)]
    pub weight_tf1: f64,
    /// Weight of TF2 (over the chamber's section area).
    #[arg(long, default_value_t = 1.0)]
    pub weight_tf2: f64,
    /// Allowed overlap of the delivery and suction connections of a chamber [deg]
    /// (simulation stage: longest outlet -> inlet path through chambers and backlash
    /// pockets, in shaft angle).
    #[arg(long, value_name = "DEG", default_value_t = 0.0)]
    pub max_overlap_deg: f64,
    /// Operating points of the simulation stage, SPEED:P_OUT (rev/min : bar absolute).
    #[arg(long, value_name = "LIST", default_value = "1500:200")]
    pub points: String,
    /// Inlet pressure of the operating points, absolute [bar].
    #[arg(long, value_name = "BAR", default_value_t = 1.12)]
    pub p_in: f64,
    /// Evaluations of the simulation stage (each: tables of the design and one run to
    /// periodic steady state per point).
    #[arg(long, default_value_t = 240)]
    pub budget: usize,
    /// Particles of the swarm.
    #[arg(long, default_value_t = 16)]
    pub particles: usize,
    /// Seed of the swarm's random draws: the same seed gives the same design.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Cavitation threshold of the objective, absolute [bar]; default the fluid's gas
    /// saturation pressure (`fluid.dissolved_gas_reference_pressure_bar`).
    #[arg(long, value_name = "BAR")]
    pub cavitation_bar: Option<f64>,
    /// Weights of the simulated objective: peak chamber pressure, flow non-uniformity,
    /// pressure below the cavitation threshold, loss of volumetric efficiency.
    #[arg(long, default_value_t = 1.0)]
    pub weight_peak: f64,
    #[arg(long, default_value_t = 1.0)]
    pub weight_ripple: f64,
    #[arg(long, default_value_t = 0.25)]
    pub weight_cavitation: f64,
    #[arg(long, default_value_t = 1.0)]
    pub weight_leakage: f64,
    /// Output directory.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

fn check_weight(name: &str, v: f64) -> Result<(), String> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(format!("`{name}` = {v}: a weight must be a number >= 0"))
    }
}

fn write_file(path: &Path, bytes: &[u8]) -> Result<(), String> {
    std::fs::write(path, bytes).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

pub fn run(args: OptimizeArgs) -> Result<(), String> {
    let pump = crate::load_pump(args.pump.as_ref())?;
    let reference = Design::from_pump(&pump).map_err(|e| e.to_string())?;
    let space = ParameterSpace::table7(args.grid_step);
    let options = WindowOptions {
        points: args.tf2_points,
        spacing: args.spacing_deg.to_radians(),
        step: args.angle_step_deg.to_radians(),
        half_window: args.window_deg.to_radians(),
        ..WindowOptions::default()
    };
    let weights = ObjectiveWeights {
        tf1: args.weight_tf1,
        tf2: args.weight_tf2,
    };
    for (k, v) in [
        ("--weight-tf1", weights.tf1),
        ("--weight-tf2", weights.tf2),
        ("--weight-peak", args.weight_peak),
        ("--weight-ripple", args.weight_ripple),
        ("--weight-cavitation", args.weight_cavitation),
        ("--weight-leakage", args.weight_leakage),
    ] {
        check_weight(k, v)?;
    }
    if !(args.max_overlap_deg.is_finite() && (0.0..=15.0).contains(&args.max_overlap_deg)) {
        return Err(format!(
            "`--max-overlap-deg` = {}: allowed range is 0 to 15 deg",
            args.max_overlap_deg
        ));
    }
    if !(args.grid_step.is_finite() && args.grid_step >= 0.01) {
        return Err(format!(
            "`--grid-step` = {}: allowed range is at least 0.01 modules",
            args.grid_step
        ));
    }
    let points = parse_points(&args.points).map_err(|e| e.to_string())?;
    crate::simulate::check_flag("--p-in", args.p_in, 0.05, 100.0, "bar (absolute)")?;
    if let Some(c) = args.cavitation_bar {
        crate::simulate::check_flag("--cavitation-bar", c, 0.0, 100.0, "bar (absolute)")?;
    }
    if !(2..=256).contains(&args.particles) {
        return Err(format!(
            "`--particles` = {}: allowed range is 2 to 256",
            args.particles
        ));
    }
    if !(args.particles..=100_000).contains(&args.budget) {
        return Err(format!(
            "`--budget` = {}: allowed range is the swarm's size ({}) to 100000 evaluations",
            args.budget, args.particles
        ));
    }
    println!("decomposing the chambers around their minimum volume ...");
    let window = MeshWindow::for_pump(&pump, &space, &options).map_err(|e| e.to_string())?;
    std::fs::create_dir_all(&args.out)
        .map_err(|e| format!("cannot create {}: {e}", args.out.display()))?;
    let geometric = if args.stage == Stage::Simulation {
        None
    } else {
        Some(geometric_stage(
            &args, &window, &space, &weights, &reference,
        )?)
    };
    let settings = SimulationSettings {
        points,
        p_in_bar: args.p_in,
        cavitation_pressure: args.cavitation_bar.map(|b| BAR.to_si(b)),
        weights: SimulationWeights {
            peak: args.weight_peak,
            nonuniformity: args.weight_ripple,
            cavitation: args.weight_cavitation,
            leakage: args.weight_leakage,
        },
        max_overlap: args.max_overlap_deg.to_radians(),
        ..SimulationSettings::default()
    };
    if args.stage == Stage::Geometric {
        let (design, report) = geometric.expect("run above");
        write_geometric(&args, &pump, &design, &report)?;
        return verify_geometric(&pump, &reference, &design, settings);
    }
    simulation_stage(
        &args,
        &pump,
        &window,
        &weights,
        &space,
        &reference,
        geometric.map(|g| g.0),
        settings,
    )
}

fn pump_name(args: &OptimizeArgs) -> String {
    args.pump
        .as_ref()
        .map_or("reference pump".into(), |p| p.display().to_string())
}
