//! `gearpump map`: a grid of operating points in parallel, each run as `simulate` runs one;
//! writes map.csv and a plot of volumetric efficiency against delivery pressure.

use crate::plot::{line_chart, Series};
use crate::simulate::{operating_inputs, run_point, PointReport, SolverArgs};
use clap::Args;
use gearpump::geometry::surface_tables;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::io::Write;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

#[derive(Args, Debug)]
pub struct MapArgs {
    /// Pump definition (TOML); the embedded reference pump when absent.
    #[arg(long)]
    pub pump: Option<PathBuf>,
    /// Speeds [rev/min], comma separated (default: thesis Table 6).
    #[arg(long, value_delimiter = ',', default_value = "1000,1500,1800,2200")]
    pub speeds: Vec<f64>,
    /// Outlet pressures, absolute [bar], comma separated (default: thesis Table 6).
    #[arg(long, value_delimiter = ',', default_value = "20,50,100,150,200,240")]
    pub pressures: Vec<f64>,
    /// Inlet pressure, absolute [bar].
    #[arg(long = "p-in", default_value_t = 1.12)]
    pub p_in_bar: f64,
    /// Fluid temperatures [deg C], comma separated: a third dimension of the map (default:
    /// the one of --temperature-c, else the pump file's).
    #[arg(long, value_delimiter = ',')]
    pub temperatures: Vec<f64>,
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
    // Each value checked under the option the user typed, before the per-point checks
    // (which name `simulate`'s single-point options).
    for &s in &args.speeds {
        crate::simulate::check_flag(
            "--speeds",
            s,
            1.0,
            crate::simulate::max_speed_rpm(),
            "rev/min",
        )?;
    }
    for &p in &args.pressures {
        crate::simulate::check_flag("--pressures", p, 0.05, 1000.0, "bar (absolute)")?;
    }
    if !args.temperatures.is_empty() && args.solver.temperature_c.is_some() {
        return Err("give either `--temperatures` or `--temperature-c`".into());
    }
    let temperatures: Vec<Option<f64>> = if args.temperatures.is_empty() {
        vec![args.solver.temperature_c]
    } else {
        args.temperatures.iter().map(|&t| Some(t)).collect()
    };
    let mut pumps = Vec::new();
    for &t in &temperatures {
        let name = if args.temperatures.is_empty() {
            "temperature-c"
        } else {
            "temperatures"
        };
        pumps.push(crate::simulate::at_temperature(pump.clone(), name, t)?);
    }
    let mut points = Vec::new();
    for (k, _) in temperatures.iter().enumerate() {
        for &s in &args.speeds {
            for &p in &args.pressures {
                points.push((k, s, p, operating_inputs(s, args.p_in_bar, p)?));
            }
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
        .map(|(k, s, p, inputs)| {
            // The surface tables are geometry: one set for every temperature.
            let r = run_point(
                &pumps[*k],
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
        "temperature_c,speed_rpm,p_in_bar,p_out_bar,mean_delivery_flow_l_min,theoretical_flow_l_min,volumetric_efficiency,flow_nonuniformity,max_chamber_pressure_bar,min_chamber_pressure_bar,mean_torque_n_m,revolutions,steps,wall_time_s,hydromechanical_efficiency,mean_pressure_torque_n_m,mean_friction_torque_n_m,mean_bearing_friction_torque_n_m,mean_mesh_friction_torque_n_m"
    )
    .map_err(|e| e.to_string())?;
    for r in &reports {
        writeln!(
            csv,
            "{},{},{},{},{:.6},{:.6},{},{:.6},{:.4},{:.5},{:.5},{},{},{:.3},{},{:.5},{:.5},{:.5},{:.5}",
            r.temperature_c,
            r.speed_rpm,
            r.p_in_bar,
            r.p_out_bar,
            r.mean_delivery_flow_l_min,
            r.theoretical_flow_l_min,
            // Empty where the machine does not deliver: no efficiency.
            r.volumetric_efficiency
                .map_or(String::new(), |e| format!("{e:.6}")),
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
    // One curve per speed (and per temperature, when there are several).
    let several = pumps.len() > 1;
    let series: Vec<Series> = pumps
        .iter()
        .flat_map(|pump| {
            let t = pump.fluid.temperature_c;
            args.speeds.iter().map(move |&s| (t, s))
        })
        .map(|(t, s)| Series {
            name: if several {
                format!("{t:.0} deg C, {s:.0} rev/min")
            } else {
                format!("{s:.0} rev/min")
            },
            points: reports
                .iter()
                .filter(|r| (r.speed_rpm - s).abs() < 1e-6 && (r.temperature_c - t).abs() < 1e-9)
                .filter_map(|r| r.volumetric_efficiency.map(|e| (r.p_out_bar, e)))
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
        "{:>6} {:>8} {:>8} {:>12} {:>8} {:>10} {:>10} {:>8}",
        "deg C", "rev/min", "bar", "Q [L/min]", "eta_v", "(max-min)/mean", "T [N m]", "eta_hm"
    );
    for r in &reports {
        println!(
            "{:6.1} {:8.0} {:8.1} {:12.4} {:>8} {:10.4} {:10.3} {:>8}",
            r.temperature_c,
            r.speed_rpm,
            r.p_out_bar,
            r.mean_delivery_flow_l_min,
            r.volumetric_efficiency
                .map_or("-".to_string(), |e| format!("{e:.5}")),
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
