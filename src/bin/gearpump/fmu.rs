//! `gearpump fmu`: package the Co-Simulation FMUs, FMI 2.0 (GearPump.fmu and
//! DeliveryLine.fmu) and FMI 3.0 (GearPump-fmi3.fmu and DeliveryLine-fmi3.fmu), all with the
//! same shared library under two model identifiers, and optionally run the FMI 2.0 pump
//! once through the FMI interface (the `fmi` crate imports it like any master would).

use crate::simulate::{print_human, PointReport, DEFAULT_STEADY_TOLERANCE};
use clap::{Args, ValueEnum};
use gearpump::config::units::{BAR, CM3, L_PER_MIN, REV_PER_MIN};
use gearpump::fmu::{
    default_library, package_line_fmu_as, package_pump_fmu_with_source_as, run_fmu, FmiVersion,
    RunSettings,
};
use gearpump::model::ZERO_CELSIUS;
use std::path::PathBuf;

/// Which standard's FMUs to write.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Standards {
    /// FMI 2.0: GearPump.fmu, DeliveryLine.fmu.
    #[value(name = "2")]
    Fmi2,
    /// FMI 3.0: GearPump-fmi3.fmu, DeliveryLine-fmi3.fmu.
    #[value(name = "3")]
    Fmi3,
    /// Both, side by side.
    Both,
}

impl Standards {
    fn versions(self) -> &'static [FmiVersion] {
        match self {
            Standards::Fmi2 => &[FmiVersion::Fmi2],
            Standards::Fmi3 => &[FmiVersion::Fmi3],
            Standards::Both => &[FmiVersion::Fmi2, FmiVersion::Fmi3],
        }
    }
}

#[derive(Args)]
pub struct FmuArgs {
    /// Pump definition (TOML) to package in resources/pump.toml; the embedded reference
    /// pump when absent. The chamber-pressure arrays of the FMU are sized by its teeth.
    #[arg(long, value_name = "FILE")]
    pump: Option<PathBuf>,
    /// Output directory; the FMUs are written to DIR/GearPump.fmu and DIR/DeliveryLine.fmu
    /// (FMI 2.0) and DIR/GearPump-fmi3.fmu and DIR/DeliveryLine-fmi3.fmu (FMI 3.0).
    #[arg(long, value_name = "DIR", default_value = "out/fmu")]
    out: PathBuf,
    /// The FMI standard of the FMUs: 2, 3 or both.
    #[arg(long, value_enum, default_value = "both")]
    fmi: Standards,
    /// The cdylib to package as binaries/linux64/GearPump.so [default: libgearpump.so next
    /// to this executable, i.e. target/release after `cargo build --release`].
    #[arg(long, value_name = "PATH")]
    library: Option<PathBuf>,
    /// Also write the generated modelDescription.xml of GearPump to this file.
    #[arg(long, value_name = "FILE")]
    description: Option<PathBuf>,
    /// Also write the generated modelDescription.xml of DeliveryLine to this file.
    #[arg(long, value_name = "FILE")]
    line_description: Option<PathBuf>,
    /// After packaging, import the FMU and run it once in Co-Simulation.
    #[arg(long)]
    run: bool,
    /// Shaft speed of the run [rev/min].
    #[arg(long, default_value_t = 1500.0)]
    speed_rpm: f64,
    /// Outlet pressure of the run, absolute [bar].
    #[arg(long, default_value_t = 200.0)]
    outlet_bar: f64,
    /// Inlet pressure of the run, absolute [bar].
    #[arg(long, default_value_t = 1.12)]
    inlet_bar: f64,
    /// Simulated time of the run [s].
    #[arg(long, default_value_t = 0.2)]
    duration_s: f64,
    /// Communication step of the run [s].
    #[arg(long, default_value_t = 1e-4)]
    step_s: f64,
    /// Fluid temperature of the run [deg C] (`fluid.T`; default: the pump file's).
    #[arg(long = "temperature-c")]
    temperature_c: Option<f64>,
    /// With --temperature-c: the fluid temperature at the end of the run [deg C], reached
    /// on a straight line from --temperature-c (a warm-up; `fluid.T` is set at every step).
    #[arg(long = "temperature-end-c", requires = "temperature_c")]
    temperature_end_c: Option<f64>,
    /// Set the FMU's parameter `micromotion`: the micromotion loop converges at
    /// initialisation and the gear centres follow the mean loads (as `simulate --micromotion`).
    #[arg(long)]
    micromotion: bool,
    /// Package a source table as resources/source.json for the FMU's `source` and `mean`
    /// fidelity levels (parameter `fidelity`): `source` or `mean` identifies it from the
    /// full model over --speeds x --pressures (as `gearpump source`); `full` packages none.
    #[arg(long, default_value = "full", value_parser = ["full", "source", "mean"])]
    fidelity: String,
    /// With --fidelity source|mean: package this source.json instead of identifying one.
    #[arg(long, value_name = "FILE")]
    source_table: Option<PathBuf>,
    /// With --fidelity source|mean: grid speeds [rev/min] and outlet pressures [bar abs]
    /// of the identification, harmonics K.
    #[arg(long, value_delimiter = ',', default_values_t = vec![1000.0, 1500.0, 2000.0])]
    speeds: Vec<f64>,
    #[arg(long, value_delimiter = ',', default_values_t = vec![50.0, 100.0, 200.0])]
    pressures: Vec<f64>,
    #[arg(long, default_value_t = 10)]
    harmonics: u32,
    /// Print the run's summary as JSON: the keys of `gearpump simulate --json`, plus the
    /// run's own (fmu, duration_s, step_s, run means, wall times, real-time factor).
    #[arg(long)]
    json: bool,
}

pub fn run(args: FmuArgs) -> Result<(), String> {
    let pump = crate::load_pump(args.pump.as_ref())?;
    let library = match args.library {
        Some(l) => l,
        None => default_library().ok_or(
            "libgearpump.so not found next to the gearpump executable: run `cargo build --release` or pass --library",
        )?,
    };
    if let Some(path) = &args.description {
        std::fs::write(path, gearpump::fmu::pump_model_description(&pump))
            .map_err(|e| format!("cannot write `{}`: {e}", path.display()))?;
        println!("wrote {}", path.display());
    }
    if let Some(path) = &args.line_description {
        std::fs::write(path, gearpump::fmu::line_model_description())
            .map_err(|e| format!("cannot write `{}`: {e}", path.display()))?;
        println!("wrote {}", path.display());
    }
    let table = match (args.fidelity.as_str(), &args.source_table) {
        ("full", _) => None,
        (_, Some(file)) => {
            Some(gearpump::source::SourceTable::from_file(file).map_err(|e| e.to_string())?)
        }
        _ => Some(crate::source::identify_table(
            &pump,
            &args.speeds,
            &args.pressures,
            args.inlet_bar,
            args.harmonics,
            1e-6,
            true,
        )?),
    };
    if let Some(t) = &table {
        if t.pump_hash != gearpump::source::pump_hash(&pump) {
            return Err("--source-table was identified for another pump definition than --pump (its pump_hash differs)".into());
        }
    }
    if args.run && args.fmi == Standards::Fmi3 {
        return Err(
            "--run imports the FMI 2.0 GearPump.fmu: use it with --fmi 2 or --fmi both".into(),
        );
    }
    let mut written = serde_json::Map::new();
    let mut fmu = None;
    for &version in args.fmi.versions() {
        let pump_fmu =
            package_pump_fmu_with_source_as(version, &pump, &library, &args.out, table.as_ref())
                .map_err(|e| e.to_string())?;
        let line_fmu =
            package_line_fmu_as(version, &library, &args.out).map_err(|e| e.to_string())?;
        let suffix = if version == FmiVersion::Fmi3 {
            "_fmi3"
        } else {
            ""
        };
        for (key, path) in [("fmu", &pump_fmu), ("line_fmu", &line_fmu)] {
            written.insert(format!("{key}{suffix}"), path.display().to_string().into());
            if !args.json {
                println!("wrote {}", path.display());
            }
        }
        if version == FmiVersion::Fmi2 {
            fmu = Some(pump_fmu);
        }
    }
    if table.is_some() {
        println!(
            "packaged the source table as resources/source.json: set the parameter fidelity = {} (or source / mean)",
            args.fidelity
        );
    }
    if !args.run {
        if args.json {
            println!("{}", serde_json::Value::Object(written));
        }
        return Ok(());
    }
    let fmu = fmu.expect("--run is refused above without the FMI 2.0 FMU");
    let positive = |name: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(format!("--{name} = {v} must be > 0"))
        }
    };
    positive("duration-s", args.duration_s)?;
    positive("step-s", args.step_s)?;
    let settings = RunSettings {
        p_inlet: BAR.to_si(args.inlet_bar),
        p_outlet: BAR.to_si(args.outlet_bar),
        omega: REV_PER_MIN.to_si(args.speed_rpm),
        duration: args.duration_s,
        step: args.step_s,
        micromotion: args.micromotion,
        temperature: match args.temperature_c {
            Some(t0) => {
                let t1 = args.temperature_end_c.unwrap_or(t0);
                for (name, t) in [("temperature-c", t0), ("temperature-end-c", t1)] {
                    crate::simulate::check_temperature(name, t)?;
                }
                Some((t0 + ZERO_CELSIUS, t1 + ZERO_CELSIUS))
            }
            None => None,
        },
    };
    let s = run_fmu(&fmu, &settings).map_err(|e| e.to_string())?;
    let wall = s.init_wall_time_s + s.wall_time_s;
    // The same summary as `gearpump simulate`, filled from the FMU's outputs.
    let report = PointReport::from_fmu(&s, DEFAULT_STEADY_TOLERANCE, wall)?;
    let rtf = args.duration_s / s.wall_time_s;
    if args.json {
        let mut v = serde_json::to_value(&report).map_err(|e| e.to_string())?;
        let run = serde_json::json!({
            "fmu": fmu.display().to_string(),
            "duration_s": args.duration_s,
            "step_s": args.step_s,
            "run_mean_delivery_flow_l_min": L_PER_MIN.from_si(s.run_mean_delivery_flow),
            "delivered_volume_cm3": CM3.from_si(s.delivered_volume),
            "init_wall_time_s": s.init_wall_time_s,
            "step_wall_time_s": s.wall_time_s,
            "real_time_factor": rtf,
        });
        if let (Some(o), serde_json::Value::Object(extra)) = (v.as_object_mut(), run) {
            o.extend(extra);
            // Every FMU written (the line's too), under the keys of `fmu` without `--run`.
            o.extend(written);
        }
        println!(
            "{}",
            serde_json::to_string_pretty(&v).map_err(|e| e.to_string())?
        );
    } else {
        println!(
            "ran {} through FMI 2.0 Co-Simulation: {} s in steps of {} s; the summary below is read from the FMU's outputs",
            fmu.display(), args.duration_s, args.step_s
        );
        print_human(&report);
        println!(
            "  whole run: mean delivery flow {:.4} L/min, delivered volume {:.3} cm3",
            L_PER_MIN.from_si(s.run_mean_delivery_flow),
            CM3.from_si(s.delivered_volume)
        );
        println!(
            "  wall time: initialisation {:.3} s, steps {:.3} s: real-time factor (simulated / wall time of the steps) {:.3}",
            s.init_wall_time_s, s.wall_time_s, rtf
        );
    }
    Ok(())
}
