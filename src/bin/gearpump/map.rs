//! `gearpump map`: a grid of operating points in parallel, each run as `simulate` runs one;
//! writes map.csv and a plot of volumetric efficiency against delivery pressure. A row of
//! map.csv is the point's entry of `simulate --json` (`PointReport::entries`) without its
//! texts: every reported output of the catalogue is a column.

use crate::plot::{line_chart, Series};
use crate::simulate::{operating_inputs, run_point, PointReport, SolverArgs};
use clap::Args;
use gearpump::geometry::surface_tables;
use gearpump::variables::{ETA_HM, ETA_V, FLOW_NONUNIFORMITY, Q_MEAN, TAU_MEAN};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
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
    std::fs::write(&csv_path, map_csv(&reports))
        .map_err(|e| format!("cannot write `{}`: {e}", csv_path.display()))?;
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
                .filter_map(|r| Some((r.p_out_bar, r.real(ETA_V)?)))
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
    let figure = |r: &PointReport, o, digits: usize| {
        r.real(o)
            .map_or("-".to_string(), |x| format!("{x:.digits$}"))
    };
    for r in &reports {
        println!(
            "{:6.1} {:8.0} {:8.1} {:>12} {:>8} {:>10} {:>10} {:>8}",
            r.temperature_c,
            r.speed_rpm,
            r.p_out_bar,
            figure(r, Q_MEAN, 4),
            figure(r, ETA_V, 5),
            figure(r, FLOW_NONUNIFORMITY, 4),
            figure(r, TAU_MEAN, 3),
            figure(r, ETA_HM, 5),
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

/// map.csv: a header of the keys of `simulate --json` that are numbers or flags, and one row
/// per point (every digit; empty where a value is none, as `null` in the JSON).
fn map_csv(reports: &[PointReport]) -> String {
    let mut text = String::new();
    for (i, r) in reports.iter().enumerate() {
        let entries: Vec<_> = r.entries().into_iter().filter(|e| e.csv).collect();
        if i == 0 {
            let keys: Vec<&str> = entries.iter().map(|e| e.key.as_str()).collect();
            text.push_str(&keys.join(","));
            text.push('\n');
        }
        let cells: Vec<String> = entries.iter().map(|e| e.value.cell()).collect();
        text.push_str(&cells.join(","));
        text.push('\n');
    }
    text
}
