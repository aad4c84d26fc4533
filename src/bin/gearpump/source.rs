//! `gearpump source`: the pump as a fluid-borne noise source (ISO 10767-1) from the full
//! model: source.json, source.csv and the plots of |Q_s| and |Z_s|.

use crate::plot::{line_chart, Series};
use crate::simulate::check_flag;
use clap::Args;
use gearpump::config::units::{BAR, L_PER_MIN, REV_PER_MIN};
use gearpump::geometry::surface_tables;
use gearpump::model::ModelParameters;
use gearpump::source::identify::{finish_table, grid_work};
use gearpump::source::{identify_grid, IdentifySettings, SourceTable};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

#[derive(Args, Debug)]
pub struct SourceArgs {
    /// Pump definition (TOML); the embedded reference pump when absent.
    #[arg(long)]
    pub pump: Option<PathBuf>,
    /// Shaft speeds of the grid [rev/min], comma separated.
    #[arg(long, value_delimiter = ',', default_values_t = vec![1000.0, 1500.0, 2000.0])]
    pub speeds: Vec<f64>,
    /// Outlet pressures of the grid, absolute [bar], comma separated.
    #[arg(long, value_delimiter = ',', default_values_t = vec![50.0, 100.0, 200.0])]
    pub pressures: Vec<f64>,
    /// Inlet pressure, absolute [bar].
    #[arg(long = "p-in", default_value_t = 1.12)]
    pub p_in_bar: f64,
    /// Harmonics K of the tooth-passing frequency z n.
    #[arg(long, default_value_t = 10)]
    pub harmonics: u32,
    /// Relative tolerance of the full model.
    #[arg(long, default_value_t = 1e-6)]
    pub rtol: f64,
    /// Do not check the interpolation against the full model at the cell centres.
    #[arg(long)]
    pub no_centre_check: bool,
    /// Merge these source.json files (disjoint nodes of one grid, e.g. from a Dask sweep)
    /// into one table instead of identifying (comma separated).
    #[arg(long, value_delimiter = ',')]
    pub merge: Vec<PathBuf>,
    /// Output directory.
    #[arg(long, default_value = "out/source")]
    pub out: PathBuf,
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> String + '_ {
    move |e| format!("cannot write `{}`: {e}", path.display())
}

pub fn run(args: SourceArgs) -> Result<(), String> {
    let start = Instant::now();
    let table = if args.merge.is_empty() {
        identify(&args)?
    } else {
        merge(&args.merge)?
    };
    std::fs::create_dir_all(&args.out)
        .map_err(|e| format!("cannot create `{}`: {e}", args.out.display()))?;
    let json = args.out.join("source.json");
    std::fs::write(
        &json,
        serde_json::to_string_pretty(&table).map_err(|e| e.to_string())?,
    )
    .map_err(io(&json))?;
    let csv = args.out.join("source.csv");
    write_csv(&csv, &table)?;
    let q_png = args.out.join("source_flow_ripple.png");
    let z_png = args.out.join("source_impedance.png");
    plots(&table, &q_png, &z_png)?;
    print_summary(&table);
    for c in &table.centre_checks {
        println!(
            "  cell centre {:.0} rev/min, {:.2} bar rise: interpolation error of mean flow {:+.2e}, torque {:+.2e}, largest ripple line {:+.2e}",
            REV_PER_MIN.from_si(c.speed_rad_s),
            BAR.from_si(c.pressure_rise_pa),
            c.delivery_flow_error,
            c.torque_error,
            c.ripple_error
        );
    }
    println!(
        "{} nodes in {:.1} s; wrote {}, {}, {} and {}",
        table.points.len(),
        start.elapsed().as_secs_f64(),
        json.display(),
        csv.display(),
        q_png.display(),
        z_png.display()
    );
    Ok(())
}

fn identify(args: &SourceArgs) -> Result<SourceTable, String> {
    let pump = crate::load_pump(args.pump.as_ref())?;
    identify_table(
        &pump,
        &args.speeds,
        &args.pressures,
        args.p_in_bar,
        args.harmonics,
        args.rtol,
        !args.no_centre_check,
    )
}

/// Identify the table over `speeds` [rev/min] x `pressures` [bar abs] with a progress bar
/// (also `gearpump fmu --fidelity source`).
pub fn identify_table(
    pump: &gearpump::PumpDefinition,
    speeds: &[f64],
    pressures: &[f64],
    p_in_bar: f64,
    harmonics: u32,
    rtol: f64,
    centres: bool,
) -> Result<SourceTable, String> {
    if speeds.is_empty() || pressures.is_empty() {
        return Err("`--speeds` and `--pressures` need at least one value each".into());
    }
    for &s in speeds {
        check_flag("--speeds", s, 100.0, 6000.0, "rev/min")?;
    }
    check_flag("--p-in", p_in_bar, 0.05, 50.0, "bar (absolute)")?;
    for &p in pressures {
        check_flag(
            "--pressures",
            p,
            p_in_bar + 0.1,
            500.0,
            "bar (absolute, above --p-in)",
        )?;
    }
    check_flag("--harmonics", harmonics as f64, 1.0, 50.0, "")?;
    check_flag("--rtol", rtol, 1e-10, 1e-3, "")?;
    let model = ModelParameters {
        rtol,
        ..ModelParameters::default()
    };
    let settings = IdentifySettings {
        p_inlet: BAR.to_si(p_in_bar),
        harmonics,
        model,
        ..IdentifySettings::default()
    };
    let tables =
        Arc::new(surface_tables(pump, settings.model.table_step).map_err(|e| e.to_string())?);
    let work = grid_work(speeds.len(), pressures.len(), &settings, centres);
    let bar = ProgressBar::new(work);
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} runs (steady state, blocked, 2 per harmonic; cell centres) {eta}",
        )
        .map_err(|e| e.to_string())?,
    );
    let speeds: Vec<f64> = speeds.iter().map(|&s| REV_PER_MIN.to_si(s)).collect();
    let pressures: Vec<f64> = pressures.iter().map(|&p| BAR.to_si(p)).collect();
    let tick = || bar.inc(1);
    let table = identify_grid(pump, tables, &speeds, &pressures, &settings, centres, &tick)
        .map_err(|e| e.to_string());
    bar.finish_and_clear();
    table
}

fn merge(files: &[PathBuf]) -> Result<SourceTable, String> {
    let mut tables = files
        .iter()
        .map(|f| SourceTable::from_file(f).map_err(|e| e.to_string()));
    let mut first = tables.next().expect("--merge holds at least one file")?;
    for (t, file) in tables.zip(&files[1..]) {
        let t = t?;
        if t.pump_hash != first.pump_hash
            || t.harmonics != first.harmonics
            || (t.p_inlet_pa - first.p_inlet_pa).abs() > 1.0
            || t.identification != first.identification
        {
            return Err(format!(
                "`{}` was identified for another pump, inlet pressure, number of harmonics or settings than `{}`",
                file.display(),
                files[0].display()
            ));
        }
        first.points.extend(t.points);
        first.centre_checks.extend(t.centre_checks);
    }
    finish_table(first).map_err(|e| e.to_string())
}

fn write_csv(path: &Path, t: &SourceTable) -> Result<(), String> {
    let mut f = std::fs::File::create(path).map_err(io(path))?;
    let mut header = String::from(
        "speed_rad_s,p_outlet_pa,pressure_rise_pa,delivery_flow_m3_s,suction_flow_m3_s,torque_n_m,volumetric_efficiency,hydromechanical_efficiency,conductance_m3_s_pa,compliance_m3_pa,fit_residual,static_conductance_m3_s_pa,port_compliance_m3_pa",
    );
    for k in 1..=t.harmonics {
        header.push_str(&format!(
            ",q{k}_amplitude_m3_s,q{k}_phase_rad,z{k}_re_pa_s_m3,z{k}_im_pa_s_m3"
        ));
    }
    writeln!(f, "{header}").map_err(io(path))?;
    for p in &t.points {
        let mut row = format!(
            "{},{},{},{:e},{:e},{},{},{},{:e},{:e},{:e},{:e},{:e}",
            p.speed_rad_s,
            p.p_outlet_pa,
            p.pressure_rise_pa,
            p.delivery_flow_m3_s,
            p.suction_flow_m3_s,
            p.torque_n_m,
            p.volumetric_efficiency,
            p.hydromechanical_efficiency,
            p.fit.conductance,
            p.fit.compliance,
            p.fit.residual,
            p.fit.static_conductance,
            p.port_compliance
        );
        for (q, z) in p.delivery_ripple.iter().zip(&p.impedance) {
            row.push_str(&format!(
                ",{:e},{},{:e},{:e}",
                q.amplitude, q.phase_rad, z.re, z.im
            ));
        }
        writeln!(f, "{row}").map_err(io(path))?;
    }
    Ok(())
}

fn plots(t: &SourceTable, q_png: &Path, z_png: &Path) -> Result<(), String> {
    let label = |p: &gearpump::source::table::SourcePoint| {
        format!(
            "{:.0} rev/min, {:.0} bar",
            REV_PER_MIN.from_si(p.speed_rad_s),
            BAR.from_si(p.p_outlet_pa)
        )
    };
    let q: Vec<Series> = t
        .points
        .iter()
        .map(|p| Series {
            name: label(p),
            points: p
                .delivery_ripple
                .iter()
                .map(|h| (h.k as f64, L_PER_MIN.from_si(h.amplitude).max(1e-9).log10()))
                .collect(),
        })
        .collect();
    line_chart(
        q_png,
        "Source flow ripple |Q_s| at k z n (outlet at constant pressure)",
        "harmonic k of the tooth-passing frequency",
        "log10 |Q_s| [L/min]",
        &q,
    )?;
    let z: Vec<Series> = t
        .points
        .iter()
        .map(|p| Series {
            name: label(p),
            points: p
                .impedance
                .iter()
                .map(|z| (z.frequency_hz, z.magnitude().log10()))
                .collect(),
        })
        .collect();
    line_chart(
        z_png,
        "Source impedance |Z_s| (two-phase outlet-pressure modulation)",
        "frequency [Hz]",
        "log10 |Z_s| [Pa s/m3]",
        &z,
    )
}

fn print_summary(t: &SourceTable) {
    println!(
        "{:>8} {:>8} {:>11} {:>8} {:>9} {:>8} {:>11} {:>11} {:>9} {:>9}",
        "rev/min",
        "bar",
        "Q [L/min]",
        "eta_v",
        "T [N m]",
        "eta_hm",
        "|Q_s| max",
        "C [m3/Pa]",
        "G/G_fit",
        "residual"
    );
    for p in &t.points {
        let largest = p
            .delivery_ripple
            .iter()
            .map(|h| h.amplitude)
            .fold(0.0, f64::max);
        println!(
            "{:8.0} {:8.2} {:11.4} {:8.5} {:9.3} {:8.5} {:11.4} {:11.3e} {:9.3} {:9.3}",
            REV_PER_MIN.from_si(p.speed_rad_s),
            BAR.from_si(p.p_outlet_pa),
            L_PER_MIN.from_si(p.delivery_flow_m3_s),
            p.volumetric_efficiency,
            p.torque_n_m,
            p.hydromechanical_efficiency,
            L_PER_MIN.from_si(largest),
            p.fit.compliance,
            p.fit.static_conductance / p.fit.conductance,
            p.fit.residual
        );
    }
}
