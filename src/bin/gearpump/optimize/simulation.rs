//! The simulation stage: the particle swarm over `PumpModel` runs at the operating points,
//! the simulated figures of each design against the reference's, and the Table 8 comparison.

use super::geometric::{design_report, print_designs, write_pump, DesignReport};
use super::plots::{plot_plates, plot_pressures, plot_ripple};
use super::{pump_name, write_file, OptimizeArgs};
use gearpump::config::units::{BAR, L_PER_MIN};
use gearpump::optimize::{
    refine, Design, Evaluator, MeshWindow, ObjectiveWeights, Outcome, ParameterSpace, PointMetrics,
    ShortCircuit, SimulationSettings, SwarmSettings,
};
use gearpump::PumpDefinition;
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;

pub(super) fn print_point_rows(designs: &[(&str, &[PointMetrics])]) {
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
pub(super) fn warn_where_worse(
    name: &str,
    reference: &[PointMetrics],
    design: &[PointMetrics],
) -> usize {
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
pub(super) struct PointRow {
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
pub(super) struct Table8Design {
    name: &'static str,
    /// Longest outlet -> inlet path through chambers and backlash pockets [deg] (0: none).
    short_circuit_deg: f64,
    /// The simulated objective (reference = sum of the weights), and TF1/TF2 per plate.
    simulated_objective: f64,
    geometric: DesignReport,
    points: Vec<PointRow>,
}

#[derive(Serialize)]
pub(super) struct SimulationReport {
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

pub(super) fn point_rows(points: &[PointMetrics]) -> Vec<PointRow> {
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
pub(super) fn simulated(
    name: &str,
    outcome: &Outcome,
) -> Result<(ShortCircuit, Vec<PointMetrics>), String> {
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
pub(super) fn simulation_stage(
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

pub(super) fn print_table8(table: &[Table8Design]) {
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

/// The geometric stage judges the grooves by TF1 and TF2 alone: simulate its design and the
/// reference's at the operating points and print both, so that a design the simulation finds
/// worse is not taken for an improvement.
pub(super) fn verify_geometric(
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
