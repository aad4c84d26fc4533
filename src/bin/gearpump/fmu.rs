//! `gearpump fmu`: package the FMI 2.0 Co-Simulation FMUs (GearPump.fmu and
//! DeliveryLine.fmu, the same shared library under two model identifiers), and optionally
//! run the pump once through the FMI interface (the `fmi` crate imports it like any master
//! would).

use clap::Args;
use gearpump::fmu::{default_library, package_line_fmu, package_pump_fmu, run_fmu, RunSettings};
use std::f64::consts::TAU;
use std::path::PathBuf;

#[derive(Args)]
pub struct FmuArgs {
    /// Pump definition (TOML) to package in resources/pump.toml; the embedded reference
    /// pump when absent. The chamber-pressure arrays of the FMU are sized by its teeth.
    #[arg(long, value_name = "FILE")]
    pump: Option<PathBuf>,
    /// Output directory; the FMUs are written to DIR/GearPump.fmu and DIR/DeliveryLine.fmu.
    #[arg(long, value_name = "DIR", default_value = "out/fmu")]
    out: PathBuf,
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
    /// Print the run's summary as JSON (SI units, keys with the unit).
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
    }
    if let Some(path) = &args.line_description {
        std::fs::write(path, gearpump::fmu::line_model_description())
            .map_err(|e| format!("cannot write `{}`: {e}", path.display()))?;
    }
    let fmu = package_pump_fmu(&pump, &library, &args.out).map_err(|e| e.to_string())?;
    let line_fmu = package_line_fmu(&library, &args.out).map_err(|e| e.to_string())?;
    if !args.run {
        if args.json {
            println!(
                "{}",
                serde_json::json!({
                    "fmu": fmu.display().to_string(),
                    "line_fmu": line_fmu.display().to_string(),
                })
            );
        } else {
            println!("wrote {}", fmu.display());
            println!("wrote {}", line_fmu.display());
        }
        return Ok(());
    }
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
        p_inlet: args.inlet_bar * 1e5,
        p_outlet: args.outlet_bar * 1e5,
        omega: args.speed_rpm * TAU / 60.0,
        duration: args.duration_s,
        step: args.step_s,
    };
    let s = run_fmu(&fmu, &settings)?;
    let rtf = args.duration_s / s.wall_time_s;
    if args.json {
        let v = serde_json::json!({
            "fmu": fmu.display().to_string(),
            "speed_rpm": args.speed_rpm,
            "p_inlet_pa": settings.p_inlet,
            "p_outlet_pa": settings.p_outlet,
            "duration_s": args.duration_s,
            "step_s": args.step_s,
            "mean_delivery_flow_m3_s": s.mean_delivery_flow,
            "run_mean_delivery_flow_m3_s": s.run_mean_delivery_flow,
            "volumetric_efficiency": s.volumetric_efficiency,
            "flow_nonuniformity": s.flow_nonuniformity,
            "max_chamber_pressure_pa": s.max_chamber_pressure,
            "delivered_volume_m3": s.delivered_volume,
            "wall_time_s": s.wall_time_s,
            "real_time_factor": rtf,
        });
        println!(
            "{}",
            serde_json::to_string_pretty(&v).expect("JSON of numbers")
        );
    } else {
        println!("wrote {}", fmu.display());
        println!(
            "ran it through FMI 2.0 Co-Simulation: {} rev/min, {} -> {} bar, {} s in steps of {} s",
            args.speed_rpm, args.inlet_bar, args.outlet_bar, args.duration_s, args.step_s
        );
        println!("  last revolution: mean delivery flow {:.4} L/min, volumetric efficiency {:.4}, flow non-uniformity {:.4}, peak chamber pressure {:.2} bar",
            s.mean_delivery_flow * 60000.0, s.volumetric_efficiency, s.flow_nonuniformity, s.max_chamber_pressure * 1e-5);
        println!(
            "  whole run: mean delivery flow {:.4} L/min, delivered volume {:.3} cm3",
            s.run_mean_delivery_flow * 60000.0,
            s.delivered_volume * 1e6
        );
        println!(
            "  wall time {:.3} s: real-time factor (simulated / wall time) {:.3}",
            s.wall_time_s, rtf
        );
    }
    Ok(())
}
