//! `gearpump rig`: the pump coupled to the thesis's delivery line and fixed orifice.

use crate::plot::{line_chart, Series};
use crate::simulate::check_flag;
use clap::Args;
use gearpump::config::units::{BAR, L_PER_MIN, MM, REV_PER_MIN};
use gearpump::geometry::surface_tables;
use gearpump::line::LineParams;
use gearpump::model::ModelParameters;
use gearpump::rig::{run_rig, RigSettings};
use serde::Serialize;
use std::path::PathBuf;
use std::sync::Arc;

#[derive(Args, Debug)]
pub struct RigArgs {
    /// Pump definition (TOML); the embedded reference pump when absent.
    #[arg(long)]
    pub pump: Option<PathBuf>,
    /// Shaft speed [rev/min].
    #[arg(long = "speed", default_value_t = 1500.0)]
    pub speed_rpm: f64,
    /// Inlet pressure, absolute [bar].
    #[arg(long = "p-in", default_value_t = 1.12)]
    pub p_in_bar: f64,
    /// Pressure downstream of the orifice, absolute [bar].
    #[arg(long = "p-tank", default_value_t = 1.0)]
    pub p_tank_bar: f64,
    /// Orifice diameter [mm] (thesis rig: 1.72).
    #[arg(long = "orifice-mm", default_value_t = 1.72)]
    pub orifice_mm: f64,
    /// Line length [m] (assumed: the thesis gives none).
    #[arg(long = "line-length-m", default_value_t = 1.0)]
    pub length_m: f64,
    /// Line bore [mm] (assumed).
    #[arg(long = "diameter-mm", default_value_t = 10.0)]
    pub diameter_mm: f64,
    /// Pressure tap distance from the pump [m].
    #[arg(long = "tap-m", default_value_t = 0.1)]
    pub tap_m: f64,
    /// Number of reaches of the line.
    #[arg(long, default_value_t = 20)]
    pub reaches: usize,
    /// Revolutions run before recording.
    #[arg(long, default_value_t = 4)]
    pub settle_revs: u32,
    /// Revolutions recorded.
    #[arg(long, default_value_t = 2)]
    pub record_revs: u32,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Fluid temperature [deg C] of the pump and the line (default: the pump file's
    /// `fluid.temperature_c`).
    #[arg(long = "temperature-c")]
    pub temperature_c: Option<f64>,
    /// Write a PNG of the tap pressure over the recorded revolutions into this directory.
    #[arg(long, num_args = 0..=1, default_missing_value = "out/rig")]
    pub plot: Option<PathBuf>,
}

#[derive(Serialize)]
struct RigReport {
    speed_rpm: f64,
    orifice_mm: f64,
    mean_delivery_pressure_bar: f64,
    mean_flow_l_min: f64,
    mean_tap_pressure_bar: f64,
    tap_ripple_peak_to_peak_bar: f64,
    ripple_fundamental_hz: f64,
    tooth_passing_frequency_hz: f64,
    harmonics_bar: [f64; 5],
    coupling_step_s: f64,
    simulated_time_s: f64,
    wall_time_s: f64,
    /// The rig's line as DeliveryLine.fmu start values (FMI variable names, SI units).
    line_fmu_start_values: std::collections::BTreeMap<String, f64>,
}

pub fn run(args: RigArgs) -> Result<(), String> {
    let pump = crate::load_pump(args.pump.as_ref())?;
    let pump = crate::simulate::at_temperature(pump, "temperature-c", args.temperature_c)?;
    check_flag("--speed", args.speed_rpm, 100.0, 6000.0, "rev/min")?;
    check_flag("--p-in", args.p_in_bar, 0.05, 50.0, "bar (absolute)")?;
    check_flag("--p-tank", args.p_tank_bar, 0.05, 500.0, "bar (absolute)")?;
    check_flag("--orifice-mm", args.orifice_mm, 0.2, 50.0, "mm")?;
    check_flag(
        "--record-revs",
        args.record_revs as f64,
        1.0,
        100.0,
        "revolutions",
    )?;
    let line = LineParams {
        length_m: args.length_m,
        inner_diameter_m: MM.to_si(args.diameter_mm),
        orifice_diameter_m: MM.to_si(args.orifice_mm),
        tap_position_m: args.tap_m,
        reaches: args.reaches,
        ..LineParams::default()
    };
    line.validate().map_err(|e| e.to_string())?;
    let model = ModelParameters::default();
    let tables = Arc::new(surface_tables(&pump, model.table_step).map_err(|e| e.to_string())?);
    let settings = RigSettings {
        omega: REV_PER_MIN.to_si(args.speed_rpm),
        p_inlet: BAR.to_si(args.p_in_bar),
        p_tank: BAR.to_si(args.p_tank_bar),
        line,
        settle_revolutions: args.settle_revs,
        record_revolutions: args.record_revs,
        model,
    };
    let r = run_rig(&pump, tables, &settings).map_err(|e| e.to_string())?;
    let report = RigReport {
        speed_rpm: args.speed_rpm,
        orifice_mm: args.orifice_mm,
        mean_delivery_pressure_bar: BAR.from_si(r.mean_delivery_pressure),
        mean_flow_l_min: L_PER_MIN.from_si(r.mean_flow),
        mean_tap_pressure_bar: BAR.from_si(r.mean_tap_pressure),
        tap_ripple_peak_to_peak_bar: BAR.from_si(r.tap_ripple_peak_to_peak),
        ripple_fundamental_hz: r.ripple_fundamental,
        tooth_passing_frequency_hz: r.tooth_passing_frequency,
        harmonics_bar: r.harmonics.map(|h| BAR.from_si(h)),
        coupling_step_s: r.coupling_step,
        simulated_time_s: r.simulated_time,
        wall_time_s: r.wall_time_s,
        line_fmu_start_values: gearpump::variables::LINE_PARAMETERS
            .iter()
            .map(|p| (p.name.to_string(), (p.get)(&r.line)))
            .chain([
                ("line.reaches".to_string(), r.line.reaches as f64),
                ("pump.Q".to_string(), r.initial_flow),
            ])
            .collect(),
    };
    if let Some(dir) = &args.plot {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create `{}`: {e}", dir.display()))?;
        let t0 = r.time.first().copied().unwrap_or(0.0);
        // The whole record, and its last four tooth periods: the recorded revolutions hold
        // z ripple periods each, so at 80 ms the whole record is a solid band.
        let t_end = r.time.last().copied().unwrap_or(0.0);
        for (file, title, from) in [
            (
                "tap_pressure.png",
                "Pressure at the tap over the recorded revolutions (thesis Fig. 35-36)".to_string(),
                f64::NEG_INFINITY,
            ),
            (
                "tap_pressure_periods.png",
                format!(
                    "Pressure at the tap over the last four tooth periods (z n = {:.0} Hz)",
                    r.tooth_passing_frequency
                ),
                t_end - 4.0 / r.tooth_passing_frequency,
            ),
        ] {
            let png = dir.join(file);
            line_chart(
                &png,
                &title,
                "time [ms]",
                "tap pressure [bar]",
                &[Series {
                    name: "tap".into(),
                    points: r
                        .time
                        .iter()
                        .zip(&r.tap_pressure)
                        .filter(|(t, _)| **t >= from)
                        .map(|(t, p)| ((t - t0) * 1e3, BAR.from_si(*p)))
                        .collect(),
                }],
            )?;
            eprintln!("wrote {}", png.display());
        }
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?
        );
    } else {
        println!(
            "rig: {:.0} rev/min into {:.2} m x {:.1} mm line and a {:.2} mm orifice",
            args.speed_rpm, args.length_m, args.diameter_mm, args.orifice_mm
        );
        println!(
            "  mean delivery pressure   {:9.2} bar",
            report.mean_delivery_pressure_bar
        );
        println!(
            "  mean flow                {:9.3} L/min",
            report.mean_flow_l_min
        );
        println!(
            "  tap ripple peak-to-peak  {:9.3} bar",
            report.tap_ripple_peak_to_peak_bar
        );
        println!(
            "  ripple fundamental       {:9.1} Hz (tooth passing {:.1} Hz)",
            report.ripple_fundamental_hz, report.tooth_passing_frequency_hz
        );
        println!(
            "  harmonics 1-5            {:?} bar",
            report.harmonics_bar.map(|h| (h * 1000.0).round() / 1000.0)
        );
        println!(
            "  simulated {:.3} s in {:.2} s wall (coupling step {:.2e} s)",
            report.simulated_time_s, report.wall_time_s, report.coupling_step_s
        );
    }
    Ok(())
}
