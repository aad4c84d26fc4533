//! `gearpump`: the command-line tool. It drives the library directly (never the FFI).
//! Each subcommand lives in its own module of this directory.
#![forbid(unsafe_code)]

mod bearing;
mod fmu;
mod line;
mod map;
mod optimize;
mod plot;
mod rig;
mod simulate;
mod source;
mod tables;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// External gear pump simulation: surface tables, operating points, maps and FMU packaging.
///
/// Pressures at the command line are absolute, in bar; speeds in rev/min. Every command
/// that takes --pump uses the embedded reference pump when the flag is absent.
#[derive(Parser)]
#[command(name = "gearpump", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Check a pump definition file and print it with every default filled in.
    Check {
        /// Pump definition (TOML); the embedded reference pump when absent.
        #[arg(long)]
        pump: Option<PathBuf>,
    },
    /// Plain journal bearing: Sommerfeld number, attitude angle and P/p_max at one
    /// eccentricity ratio (Raimondi-Boyd check), or the table used by the simulation.
    ///
    /// Finite differences on the Vogelpohl form of the Reynolds equation (thesis Eq.
    /// 75-84), projected SOR with the Reynolds (Swift-Stieber) cavitation condition, the
    /// film starting at the maximum film thickness and ambient pressure at both edges: the
    /// conditions of the Raimondi-Boyd (1958) full-bearing charts.
    ///
    /// Prints the Sommerfeld number S = (R/c)^2 mu N / P (N in rev/s, P = W/(L D)), the
    /// attitude angle from the load line to the line of centres in degrees, and
    /// mean_to_peak_pressure_ratio = P / p_max: the mean projected-area pressure over the
    /// peak film pressure, as in the Raimondi-Boyd charts. Default grid: S within 0.5 % of
    /// the grid-converged value up to e = 0.9; refine --n-theta / --n-axial towards e -> 1.
    // Negative numbers are values (then refused with the allowed range), not flags.
    #[command(allow_negative_numbers = true)]
    Bearing(bearing::BearingArgs),
    /// Package the FMI 2.0 Co-Simulation FMU: DIR/GearPump.fmu with modelDescription.xml,
    /// binaries/linux64/GearPump.so (a copy of the release cdylib libgearpump.so) and
    /// resources/pump.toml. With --run, import it and run it once through the FMI interface.
    Fmu(fmu::FmuArgs),
    /// Simulate the delivery line alone after a step of inlet flow: wave speed and the
    /// first three natural frequencies from the spectrum of the response.
    ///
    /// Fluid defaults: thesis Table 4 (ISO VG 46 at 40 C). The duct's length, bore and wall
    /// are assumptions (1 m of 10 mm bore steel tube, 2 mm wall): the thesis gives only the
    /// 1.72 mm orifice at its end.
    // Negative numbers are values (then refused with the allowed range), not flags.
    #[command(allow_negative_numbers = true)]
    Line(line::LineArgs),
    /// Relief-groove optimisation (thesis V): the geometric stage searches the Table 7
    /// grid of rectangular grooves, front and rear plates independent, for the minimum of
    /// TF1 + TF2 (Eq. 92-93) without an outlet-inlet path through a chamber; the
    /// simulation stage (`--stage simulation|both`) refines the grooves with a particle
    /// swarm over `PumpModel` runs at `--points`; writes DIR/optimized_pump.toml,
    /// DIR/report.json and, with the simulation stage, the PNG plots of Figures 38-41.
    Optimize(optimize::OptimizeArgs),
    /// Simulate one operating point to periodic steady state and print the summary
    /// (mean delivery flow, volumetric efficiency, flow non-uniformity, chamber pressure
    /// extremes, torque, solver statistics).
    // Negative numbers are values (then refused with the allowed range), not flags.
    #[command(allow_negative_numbers = true)]
    Simulate(simulate::SimulateArgs),
    /// Run a grid of operating points (default: thesis Table 6) in parallel; writes
    /// map.csv and a PNG of volumetric efficiency against delivery pressure.
    // Negative numbers are values (then refused with the allowed range), not flags.
    #[command(allow_negative_numbers = true)]
    Map(map::MapArgs),
    /// The thesis's test rig: the pump coupled (transmission-line modelling) to a delivery
    /// line ending in a fixed orifice; mean delivery pressure, tap-pressure ripple and its
    /// harmonics.
    // Negative numbers are values (then refused with the allowed range), not flags.
    #[command(allow_negative_numbers = true)]
    Rig(rig::RigArgs),
    /// The pump as a fluid-borne noise source (ISO 10767-1), from the full model at each
    /// node of a speed x pressure grid: mean flows, torque, efficiencies, the source flow
    /// ripple Q_s(k z n) with the outlet at constant pressure, the source impedance Z_s from
    /// a two-phase outlet-pressure modulation at each k z n and its fit (compliance and
    /// leakage conductance); writes DIR/source.json (docs/source.md: schema), source.csv and
    /// the plots of |Q_s| and |Z_s|. The table is what `gearpump fmu --fidelity source` packages.
    // Negative numbers are values (then refused with the allowed range), not flags.
    #[command(allow_negative_numbers = true)]
    Source(source::SourceArgs),
    /// Build the surface tables (volumes, port/groove/mesh areas, loads) and write them.
    ///
    /// Prints a summary, writes DIR/summary.json, one CSV per table family (phi_deg first,
    /// SI units in the header) including kinematic_flow.csv; --plot adds PNG plots and
    /// --animate an animated GIF of the meshing with the chambers coloured by identity.
    Tables(tables::Options),
}

/// Load the pump definition named by `--pump`, or the embedded reference pump.
pub fn load_pump(path: Option<&PathBuf>) -> Result<gearpump::PumpDefinition, String> {
    match path {
        Some(p) => gearpump::PumpDefinition::from_file(p).map_err(|e| e.to_string()),
        None => Ok(gearpump::PumpDefinition::reference()),
    }
}

/// Exit code of an output that cannot be written (sysexits EX_IOERR).
const EXIT_IO: i32 = 74;

/// `print!` panics when stdout is gone (a closed pipe: `gearpump simulate --json | head -c
/// 10`) or full (`> /dev/full`). That is not a bug of the program but of its output: say so
/// in one line and exit with EX_IOERR instead of a panic message and exit 101.
fn report_output_errors() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let payload = info.payload();
        let text = payload
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| payload.downcast_ref::<&str>().copied())
            .unwrap_or("");
        if let Some(reason) = text.strip_prefix("failed printing to stdout: ") {
            let hint = if reason.contains("Broken pipe") {
                " (the reading end of the pipe was closed)"
            } else {
                ""
            };
            eprintln!("error: cannot write to standard output: {reason}{hint}");
            std::process::exit(EXIT_IO);
        }
        default(info);
    }));
}

fn main() -> ExitCode {
    report_output_errors();
    let cli = Cli::parse();
    let result = match cli.command {
        // The key ranges and the geometric limits between keys (tooth against bore, shaft
        // against root, port openings against the cusp): what passes `check` simulates.
        Command::Check { pump } => load_pump(pump.as_ref())
            .and_then(|p| {
                gearpump::geometry::layout(&p)
                    .map(|_| p)
                    .map_err(|e| e.to_string())
            })
            .map(|p| {
                print!("{}", p.to_display_toml());
                // The last line may still sit in the buffer: a failed flush is an output error.
                if let Err(e) = std::io::Write::flush(&mut std::io::stdout()) {
                    eprintln!("error: cannot write to standard output: {e}");
                    std::process::exit(EXIT_IO);
                }
            }),
        Command::Bearing(args) => bearing::run(args),
        Command::Fmu(args) => fmu::run(args),
        Command::Line(args) => line::run(args),
        Command::Optimize(args) => optimize::run(args),
        Command::Simulate(args) => simulate::simulate(args),
        Command::Map(args) => map::map(args),
        Command::Rig(args) => rig::run(args),
        Command::Source(args) => source::run(args),
        Command::Tables(options) => tables::run(options),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
    }
}
