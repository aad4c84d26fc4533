//! `gearpump optimize`: the relief-groove search of thesis V. The geometric stage
//! (V.1, Eq. 92-93) and the simulation stage (argmin particle swarm over `PumpModel` runs):
//! writes DIR/optimized_pump.toml and DIR/report.json, and with the simulation stage the
//! Table 8 comparison and the plots of Figures 38-41.

use crate::plot::Series;
use gearpump::config::units::{BAR, L_PER_MIN, MM};
use gearpump::config::{Plate, PortSide};
use gearpump::optimize::{
    exhaustive_search, groove_evaluations, parse_points, refine, Design, Evaluator, MeshWindow,
    ObjectiveWeights, Outcome, ParameterSpace, PlateObjectives, PointMetrics, ShortCircuit,
    SimulationSettings, SimulationWeights, SwarmSettings, WindowOptions,
};
use gearpump::PumpDefinition;
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use std::path::{Path, PathBuf};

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

#[derive(Serialize)]
struct GrooveReport {
    gear: &'static str,
    /// null when the connection does not close (open) inside the window.
    phi_grv_deg: f64,
    tf1_deg: f64,
    tf2_mm2: f64,
    chamber_area_mm2: f64,
}

#[derive(Serialize)]
struct PlateReport {
    width_module: f64,
    height_module: f64,
    delivery_distance_module: f64,
    suction_distance_module: f64,
    delivery: Vec<GrooveReport>,
    suction: Vec<GrooveReport>,
}

#[derive(Serialize)]
struct DesignReport {
    objective: f64,
    front: PlateReport,
    rear: PlateReport,
}

#[derive(Serialize)]
struct Report {
    pump: String,
    stage: &'static str,
    phi_dc_min_deg: [f64; 2],
    weights: [f64; 2],
    max_overlap_deg: f64,
    groove_evaluations: usize,
    designs: f64,
    search_seconds: f64,
    reference: DesignReport,
    optimized: DesignReport,
}

fn plate_report(d: &gearpump::optimize::PlateDesign, o: &PlateObjectives) -> PlateReport {
    let grooves = |g: &[gearpump::optimize::GrooveObjectives; 2]| {
        g.iter()
            .zip(["G", "N"])
            .map(|(x, gear)| GrooveReport {
                gear,
                phi_grv_deg: x.phi_grv.to_degrees(),
                tf1_deg: x.tf1.to_degrees(),
                tf2_mm2: x.tf2 * 1e6,
                chamber_area_mm2: x.area_scale * 1e6,
            })
            .collect()
    };
    PlateReport {
        width_module: d.width,
        height_module: d.height,
        delivery_distance_module: d.delivery_distance,
        suction_distance_module: d.suction_distance,
        delivery: grooves(&o.delivery),
        suction: grooves(&o.suction),
    }
}

fn design_report(w: &MeshWindow, d: &Design, weights: &ObjectiveWeights) -> DesignReport {
    let f = w.plate(Plate::Front, &d.front);
    let r = w.plate(Plate::Rear, &d.rear);
    DesignReport {
        objective: f.total(weights, w.angle_scale) + r.total(weights, w.angle_scale),
        front: plate_report(&d.front, &f),
        rear: plate_report(&d.rear, &r),
    }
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

/// The exhaustive search; the design and its report.
fn geometric_stage(
    args: &OptimizeArgs,
    window: &MeshWindow,
    space: &ParameterSpace,
    weights: &ObjectiveWeights,
    reference: &Design,
) -> Result<(Design, Report), String> {
    let bar = ProgressBar::new(groove_evaluations(space) as u64);
    bar.set_style(
        ProgressStyle::with_template("grooves {pos}/{len} {bar:30} {eta}")
            .expect("a valid template"),
    );
    let t = std::time::Instant::now();
    let result = exhaustive_search(
        window,
        space,
        weights,
        args.max_overlap_deg.to_radians(),
        &|n| bar.inc(n as u64),
    )
    .map_err(|e| e.to_string())?;
    let seconds = t.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let report = Report {
        pump: pump_name(args),
        stage: "geometric",
        phi_dc_min_deg: [0, 1].map(|g| window.chambers[g].phi_min.to_degrees()),
        weights: [weights.tf1, weights.tf2],
        max_overlap_deg: args.max_overlap_deg,
        groove_evaluations: result.groove_evaluations,
        designs: result.designs as f64,
        search_seconds: seconds,
        reference: design_report(window, reference, weights),
        optimized: design_report(window, &result.design, weights),
    };
    println!(
        "geometric stage: searched {:.3e} designs ({} groove evaluations) in {seconds:.2} s",
        report.designs, report.groove_evaluations
    );
    print_designs(&[("reference", reference), ("geometric", &result.design)]);
    println!(
        "objective (TF1/pitch + TF2/A, weighted): reference {:.4}, geometric optimum {:.4}",
        report.reference.objective, report.optimized.objective
    );
    Ok((result.design, report))
}

fn pump_name(args: &OptimizeArgs) -> String {
    args.pump
        .as_ref()
        .map_or("reference pump".into(), |p| p.display().to_string())
}

fn print_designs(designs: &[(&str, &Design)]) {
    println!(
        "{:<10} {:>9} {:>9} {:>9} {:>9} {:>10}",
        "design", "plate", "W", "h", "d1", "d2"
    );
    for (name, d) in designs {
        for (plate, p) in [("front", &d.front), ("rear", &d.rear)] {
            println!(
                "{name:<10} {plate:>9} {:>9.3} {:>9.3} {:>9.3} {:>10.3}",
                p.width, p.height, p.delivery_distance, p.suction_distance
            );
        }
    }
}

/// `pump` with `design`'s grooves, checked by the geometry, as DIR/optimized_pump.toml.
fn write_pump(
    args: &OptimizeArgs,
    pump: &PumpDefinition,
    design: &Design,
) -> Result<PathBuf, String> {
    let optimized = design.apply(pump);
    gearpump::geometry::layout(&optimized).map_err(|e| e.to_string())?;
    let path = args.out.join("optimized_pump.toml");
    write_file(&path, optimized.to_toml_string().as_bytes())?;
    Ok(path)
}

fn write_geometric(
    args: &OptimizeArgs,
    pump: &PumpDefinition,
    design: &Design,
    report: &Report,
) -> Result<(), String> {
    let toml_path = write_pump(args, pump, design)?;
    let json_path = args.out.join("report.json");
    let json = serde_json::to_string_pretty(report).map_err(|e| e.to_string())?;
    write_file(&json_path, json.as_bytes())?;
    println!("wrote {}", toml_path.display());
    println!("wrote {}", json_path.display());
    Ok(())
}

/// The geometric stage judges the grooves by TF1 and TF2 alone: simulate its design and the
/// reference's at the operating points and print both, so that a design the simulation finds
/// worse is not taken for an improvement.
fn verify_geometric(
    pump: &PumpDefinition,
    reference: &Design,
    design: &Design,
    settings: SimulationSettings,
) -> Result<(), String> {
    let evaluator = Evaluator::new(pump, settings).map_err(|e| e.to_string())?;
    println!(
        "simulating the reference and the geometric grooves at {} operating point(s) ...",
        evaluator.settings.points.len()
    );
    let (_, ref_points) = simulated("reference", &evaluator.simulate(reference))?;
    let (_, geo_points) = simulated("geometric", &evaluator.simulate(design))?;
    print_point_rows(&[("reference", &ref_points), ("geometric", &geo_points)]);
    if warn_where_worse("geometric", &ref_points, &geo_points) > 0 {
        println!(
            "the geometric stage does not simulate its designs: `--stage both` (the default) \
             refines them by simulation"
        );
    }
    Ok(())
}

fn print_point_rows(designs: &[(&str, &[PointMetrics])]) {
    println!(
        "{:<10} {:>9} {:>10} {:>8} {:>8} {:>9} {:>9} {:>8}",
        "design", "point", "Q L/min", "eta_v", "delta", "pG bar", "pN bar", "pmin bar"
    );
    for (name, points) in designs {
        for p in point_rows(points) {
            println!(
                "{:<10} {:>9} {:>10.4} {:>8.5} {:>8.4} {:>9.1} {:>9.1} {:>8.3}",
                name,
                format!("{}:{}", p.speed_rpm, p.p_out_bar),
                p.mean_flow_l_min,
                p.volumetric_efficiency,
                p.flow_nonuniformity,
                p.peak_pressure_g_bar,
                p.peak_pressure_n_bar,
                p.min_pressure_bar,
            );
        }
    }
}

/// Prints a warning for every simulated figure in which `design` is worse than the reference
/// (higher peak pressure or non-uniformity, lower mean flow or minimum pressure); returns
/// how many.
fn warn_where_worse(name: &str, reference: &[PointMetrics], design: &[PointMetrics]) -> usize {
    let mut warnings = 0;
    for (r, d) in reference.iter().zip(design) {
        let point = format!("{}:{}", r.point.speed_rpm, r.point.p_out_bar);
        let (flow, bar) = (|q| L_PER_MIN.from_si(q), |p| BAR.from_si(p));
        // (figure, unit, reference, design, +1 where higher is better, -1 where lower is)
        let figures = [
            (
                "mean delivery flow",
                "L/min",
                flow(r.mean_flow),
                flow(d.mean_flow),
                1.0,
            ),
            (
                "flow non-uniformity",
                "",
                r.flow_nonuniformity,
                d.flow_nonuniformity,
                -1.0,
            ),
            (
                "peak G-chamber pressure",
                "bar",
                bar(r.peak_pressure[0]),
                bar(d.peak_pressure[0]),
                -1.0,
            ),
            (
                "peak N-chamber pressure",
                "bar",
                bar(r.peak_pressure[1]),
                bar(d.peak_pressure[1]),
                -1.0,
            ),
            (
                "lowest chamber pressure",
                "bar",
                bar(r.min_pressure),
                bar(d.min_pressure),
                1.0,
            ),
        ];
        for (figure, unit, a, b, sense) in figures {
            if sense * (b - a) < 0.0 {
                warnings += 1;
                println!(
                    "warning: the {name} design is worse than the reference at {point}: {figure} \
                     {a:.4} -> {b:.4} {unit} ({:+.2} %)",
                    100.0 * (b - a) / a.abs()
                );
            }
        }
    }
    warnings
}

/// One design's simulated figures at one operating point (Table 8 columns).
#[derive(Serialize)]
struct PointRow {
    speed_rpm: f64,
    p_out_bar: f64,
    mean_flow_l_min: f64,
    volumetric_efficiency: f64,
    flow_nonuniformity: f64,
    peak_pressure_g_bar: f64,
    peak_pressure_n_bar: f64,
    min_pressure_bar: f64,
    revolutions: u64,
    periodic_steady_state: bool,
}

/// One design of the Table 8 comparison.
#[derive(Serialize)]
struct Table8Design {
    name: &'static str,
    /// Longest outlet -> inlet path through chambers and backlash pockets [deg] (0: none).
    short_circuit_deg: f64,
    /// The simulated objective (reference = sum of the weights), and TF1/TF2 per plate.
    simulated_objective: f64,
    geometric: DesignReport,
    points: Vec<PointRow>,
}

#[derive(Serialize)]
struct SimulationReport {
    pump: String,
    stage: &'static str,
    solver: &'static str,
    seed: u64,
    particles: usize,
    budget: usize,
    evaluations: usize,
    simulated: usize,
    rejected_by_constraints: usize,
    failed: usize,
    max_overlap_deg: f64,
    cavitation_threshold_bar: f64,
    /// Weights of peak pressure, non-uniformity, cavitation, leakage.
    weights: [f64; 4],
    seconds: f64,
    /// Table 8: reference, geometric-only (with `--stage both`), optimized.
    designs: Vec<Table8Design>,
}

fn point_rows(points: &[PointMetrics]) -> Vec<PointRow> {
    points
        .iter()
        .map(|m| PointRow {
            speed_rpm: m.point.speed_rpm,
            p_out_bar: m.point.p_out_bar,
            mean_flow_l_min: L_PER_MIN.from_si(m.mean_flow),
            volumetric_efficiency: m.volumetric_efficiency,
            flow_nonuniformity: m.flow_nonuniformity,
            peak_pressure_g_bar: BAR.from_si(m.peak_pressure[0]),
            peak_pressure_n_bar: BAR.from_si(m.peak_pressure[1]),
            min_pressure_bar: BAR.from_si(m.min_pressure),
            revolutions: m.revolutions,
            periodic_steady_state: m.converged,
        })
        .collect()
}

/// The simulated figures of a design judged by `outcome`, or why there are none.
fn simulated(name: &str, outcome: &Outcome) -> Result<(ShortCircuit, Vec<PointMetrics>), String> {
    match outcome {
        Outcome::Simulated {
            short_circuit,
            points,
        } => Ok((*short_circuit, points.clone())),
        Outcome::Failed(e) => Err(format!("the {name} design could not be simulated: {e}")),
        other => Err(format!("the {name} design was not simulated: {other:?}")),
    }
}

#[allow(clippy::too_many_arguments)]
fn simulation_stage(
    args: &OptimizeArgs,
    pump: &PumpDefinition,
    window: &MeshWindow,
    weights: &ObjectiveWeights,
    space: &ParameterSpace,
    reference: &Design,
    geometric: Option<Design>,
    settings: SimulationSettings,
) -> Result<(), String> {
    let t = std::time::Instant::now();
    let evaluator = Evaluator::new(pump, settings).map_err(|e| e.to_string())?;
    println!(
        "simulating the reference grooves at {} operating point(s) ...",
        evaluator.settings.points.len()
    );
    let (ref_sc, ref_points) = simulated("reference", &evaluator.simulate(reference))?;
    let geo = match &geometric {
        Some(d) => Some(simulated("geometric", &evaluator.simulate(d))?),
        None => None,
    };
    let start = geometric.unwrap_or(*reference);
    let swarm = SwarmSettings {
        budget: args.budget,
        particles: args.particles,
        seed: args.seed,
    };
    let total = (args.budget / args.particles) * args.particles;
    let bar = ProgressBar::new(total as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "evaluations {pos}/{len} {bar:30} best objective {msg} [{elapsed_precise}, ETA {eta}]",
        )
        .expect("a valid template"),
    );
    let result = refine(
        &evaluator,
        space,
        &start,
        reference,
        &ref_points,
        &swarm,
        &|n, best| {
            bar.set_position(n as u64);
            bar.set_message(format!("{best:.4}"));
        },
    )
    .map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    let (opt_sc, opt_points) = simulated("optimized", &result.best.outcome)?;
    let seconds = t.elapsed().as_secs_f64();
    println!(
        "simulation stage: {} evaluations ({} simulated, {} rejected by the constraints, {} \
         failed) in {seconds:.1} s, particle swarm, seed {}",
        result.evaluations, result.simulated, result.rejected, result.failed, args.seed
    );
    let mut rows: Vec<(&'static str, Design, ShortCircuit, Vec<PointMetrics>)> =
        vec![("reference", *reference, ref_sc, ref_points.clone())];
    if let (Some(d), Some((sc, p))) = (geometric, geo) {
        rows.push(("geometric", d, sc, p));
    }
    rows.push(("optimized", result.best.design, opt_sc, opt_points));
    let designs: Vec<(&str, &Design)> = rows.iter().map(|r| (r.0, &r.1)).collect();
    print_designs(&designs);
    let table: Vec<Table8Design> = rows
        .iter()
        .map(|(name, d, sc, p)| Table8Design {
            name,
            short_circuit_deg: sc.longest.to_degrees(),
            simulated_objective: evaluator.objective(p, &ref_points),
            geometric: design_report(window, d, weights),
            points: point_rows(p),
        })
        .collect();
    print_table8(&table);
    let optimized = &rows.last().expect("optimized row").3;
    warn_where_worse("optimized", &ref_points, optimized);
    let w = &evaluator.settings.weights;
    let report = SimulationReport {
        pump: pump_name(args),
        stage: if geometric.is_some() {
            "both"
        } else {
            "simulation"
        },
        solver: "argmin particle swarm",
        seed: args.seed,
        particles: args.particles,
        budget: args.budget,
        evaluations: result.evaluations,
        simulated: result.simulated,
        rejected_by_constraints: result.rejected,
        failed: result.failed,
        max_overlap_deg: args.max_overlap_deg,
        cavitation_threshold_bar: BAR.from_si(evaluator.cavitation_pressure),
        weights: [w.peak, w.nonuniformity, w.cavitation, w.leakage],
        seconds,
        designs: table,
    };
    let mut written = vec![write_pump(args, pump, &result.best.design)?];
    let json_path = args.out.join("report.json");
    let json = serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?;
    write_file(&json_path, json.as_bytes())?;
    written.push(json_path);
    let first = |r: &(&str, Design, ShortCircuit, Vec<PointMetrics>)| r.3[0].clone();
    let (ref0, opt0) = (first(&rows[0]), first(rows.last().expect("optimized row")));
    written.extend(plot_pressures(args, window, &ref0, &opt0)?);
    written.push(plot_ripple(args, pump, &ref0, &opt0)?);
    written.push(plot_plates(
        args,
        pump,
        window,
        reference,
        &result.best.design,
    )?);
    for p in written {
        println!("wrote {}", p.display());
    }
    Ok(())
}

fn print_table8(table: &[Table8Design]) {
    println!(
        "{:<10} {:>9} {:>10} {:>8} {:>8} {:>9} {:>9} {:>8} {:>8} {:>8}",
        "design",
        "point",
        "Q L/min",
        "eta_v",
        "delta",
        "pG bar",
        "pN bar",
        "pmin bar",
        "short",
        "J"
    );
    for d in table {
        for p in &d.points {
            println!(
                "{:<10} {:>9} {:>10.4} {:>8.5} {:>8.4} {:>9.1} {:>9.1} {:>8.3} {:>7.2}d {:>8.4}",
                d.name,
                format!("{}:{}", p.speed_rpm, p.p_out_bar),
                p.mean_flow_l_min,
                p.volumetric_efficiency,
                p.flow_nonuniformity,
                p.peak_pressure_g_bar,
                p.peak_pressure_n_bar,
                p.min_pressure_bar,
                d.short_circuit_deg,
                d.simulated_objective
            );
        }
    }
    println!(
        "{:<10} {:>9} {:>12} {:>12} {:>12} {:>12}",
        "design", "plate", "TF1 G deg", "TF1 N deg", "TF2 G mm2", "TF2 N mm2"
    );
    for d in table {
        for (plate, p) in [("front", &d.geometric.front), ("rear", &d.geometric.rear)] {
            // TF1, TF2 of the plate: sum of its delivery and suction grooves, per gear.
            let tf = |g: usize| {
                (
                    p.delivery[g].tf1_deg + p.suction[g].tf1_deg,
                    p.delivery[g].tf2_mm2 + p.suction[g].tf2_mm2,
                )
            };
            let (g, n) = (tf(0), tf(1));
            println!(
                "{:<10} {:>9} {:>12.3} {:>12.3} {:>12.3} {:>12.3}",
                d.name, plate, g.0, n.0, g.1, n.1
            );
        }
    }
}

/// Figure 41: pressure of a G and an N chamber about the mesh, reference vs optimized.
fn plot_pressures(
    args: &OptimizeArgs,
    window: &MeshWindow,
    reference: &PointMetrics,
    optimized: &PointMetrics,
) -> Result<Vec<PathBuf>, String> {
    let mut out = Vec::new();
    for (g, gear) in [(0, "G"), (1, "N")] {
        let centre = window.chambers[g].phi_min.to_degrees();
        let series = |name: &str, m: &PointMetrics| {
            let points = m
                .angle
                .iter()
                .zip(&m.pressure[g])
                .map(|(a, p)| {
                    // angle relative to the chamber's minimum volume, in (-180, 180]
                    let d = (a.to_degrees() - centre + 540.0).rem_euclid(360.0) - 180.0;
                    (d, BAR.from_si(*p))
                })
                .filter(|(d, _)| d.abs() <= 45.0)
                .collect::<Vec<_>>();
            let mut points = points;
            points.sort_by(|a, b| a.0.total_cmp(&b.0));
            Series {
                name: name.to_string(),
                points,
            }
        };
        let path = args
            .out
            .join(format!("chamber_pressure_{}.png", gear.to_lowercase()));
        crate::plot::line_chart(
            &path,
            &format!(
                "Chamber {gear}0 about the mesh, {}:{} (thesis Fig. 41)",
                reference.point.speed_rpm, reference.point.p_out_bar
            ),
            "shaft angle from the chamber's minimum volume [deg]",
            "chamber pressure [bar]",
            &[
                series("reference grooves", reference),
                series("optimized grooves", optimized),
            ],
        )?;
        out.push(path);
    }
    Ok(out)
}

/// Figure 40: delivery-flow ripple over one tooth pitch, both designs.
fn plot_ripple(
    args: &OptimizeArgs,
    pump: &PumpDefinition,
    reference: &PointMetrics,
    optimized: &PointMetrics,
) -> Result<PathBuf, String> {
    let pitch = 360.0 / pump.gears.teeth as f64;
    let series = |name: &str, m: &PointMetrics| {
        // the last whole pitch of the revolution
        let end = m.angle.last().map_or(0.0, |a| a.to_degrees());
        Series {
            name: name.to_string(),
            points: m
                .angle
                .iter()
                .zip(&m.delivery_flow)
                .map(|(a, q)| (a.to_degrees() - (end - pitch), L_PER_MIN.from_si(*q)))
                .filter(|(a, _)| *a >= 0.0)
                .collect(),
        }
    };
    let path = args.out.join("flow_ripple.png");
    crate::plot::line_chart(
        &path,
        &format!(
            "Delivery flow over one pitch, {}:{} (thesis Fig. 40)",
            reference.point.speed_rpm, reference.point.p_out_bar
        ),
        "shaft angle within the pitch [deg]",
        "delivery flow [L/min]",
        &[
            series("reference grooves", reference),
            series("optimized grooves", optimized),
        ],
    )?;
    Ok(path)
}

/// Figures 38-39: front and rear plates, both groove designs over the gear outlines at G's
/// minimum chamber volume (the rear plate sees the section at phi + Delta, the helix).
fn plot_plates(
    args: &OptimizeArgs,
    pump: &PumpDefinition,
    window: &MeshWindow,
    reference: &Design,
    optimized: &Design,
) -> Result<PathBuf, String> {
    use gearpump::geometry::chambers::groove_rectangle;
    use gearpump::geometry::Gear;
    use plotters::prelude::*;
    let lay = gearpump::geometry::layout(pump).map_err(|e| e.to_string())?;
    let pair = &lay.pair;
    let tables = gearpump::geometry::surface_tables(pump, 0.25f64.to_radians())
        .map_err(|e| e.to_string())?;
    let delta = tables.summary.helix_shift_rad;
    let phi = window.chambers[0].phi_min;
    let (a, m) = (
        MM.from_si(pair.center_distance),
        MM.from_si(pair.normal_module),
    );
    let path = &args.out.join("grooves.png");
    let err = |e: &dyn std::fmt::Display| format!("cannot draw {}: {e}", path.display());
    let root = BitMapBackend::new(path, (1400, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let panels = root.split_evenly((1, 2));
    for (panel, (plate, section)) in panels
        .iter()
        .zip([(Plate::Front, phi), (Plate::Rear, phi + delta)])
    {
        let (half_x, half_y) = (0.5 * a, 6.5 * m);
        let mut chart = ChartBuilder::on(panel)
            .caption(
                format!(
                    "{plate:?} plate at phi = {:.2} deg (thesis Figs. 38-39): reference grey, \
                     optimized red",
                    phi.to_degrees()
                ),
                ("sans-serif", 16),
            )
            .margin(8)
            .x_label_area_size(30)
            .y_label_area_size(40)
            .build_cartesian_2d((0.5 * a - half_x)..(0.5 * a + half_x), -half_y..half_y)
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc("x [mm] (line of centres)")
            .y_desc("y [mm] (outlet up)")
            .draw()
            .map_err(|e| err(&e))?;
        for gear in [Gear::Drive, Gear::Driven] {
            let mut pts: Vec<(f64, f64)> = pair
                .placed_outline(gear, section, 0.0)
                .iter()
                .map(|p| (MM.from_si(p[0]), MM.from_si(p[1])))
                .collect();
            pts.push(pts[0]);
            chart
                .draw_series(std::iter::once(PathElement::new(
                    pts,
                    BLACK.stroke_width(1),
                )))
                .map_err(|e| err(&e))?;
        }
        for (design, colour, width) in [
            (reference, RGBColor(130, 130, 130), 2),
            (optimized, RGBColor(214, 39, 40), 2),
        ] {
            for port in [PortSide::Outlet, PortSide::Inlet] {
                let r = groove_rectangle(
                    pair.center_distance,
                    pair.normal_module,
                    design.plate(plate).rectangle(port),
                    port,
                );
                let [x0, x1, y0, y1] = r.map(|v| MM.from_si(v));
                let pts = vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)];
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        pts,
                        colour.stroke_width(width),
                    )))
                    .map_err(|e| err(&e))?;
            }
        }
    }
    root.present().map_err(|e| err(&e))?;
    drop(root);
    Ok(path.clone())
}
