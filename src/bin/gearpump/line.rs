//! `gearpump line`: the delivery line alone, after a step of inlet flow. Prints the wave
//! speed and the first three natural frequencies found in the spectrum of the pump-end
//! pressure, beside the ideal values n a / (2 L) or (2n - 1) a / (4 L).

use clap::{Args, ValueEnum};
use gearpump::config::units::{BAR, L_PER_MIN, MM};
use gearpump::line::{spectral_peaks, DeliveryLine, FarEnd, LineParams};

/// End conditions for the natural-frequency run. The pump end is a flow boundary (no lumped
/// volume): once the flow step has been applied it is a closed end for the waves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Ends {
    /// Pump end and far end closed: f_n = n a / (2 L).
    ClosedClosed,
    /// Pump end closed, far end open to a constant pressure: f_n = (2n - 1) a / (4 L).
    ClosedOpen,
}

/// Simulate the delivery line alone after a step of inlet flow and report its wave speed
/// and natural frequencies. Defaults: the thesis rig's fluid (ISO VG 46 at 40 C, Table 4);
/// the duct geometry is an assumption (1 m of 10 mm bore steel tube with a 2 mm wall), the
/// thesis does not give it.
#[derive(Args, Debug)]
pub struct LineArgs {
    /// Line length [m].
    #[arg(long, default_value_t = 1.0)]
    pub length_m: f64,
    /// Inner diameter [mm].
    #[arg(long, default_value_t = 10.0)]
    pub diameter_mm: f64,
    /// Wall thickness [mm].
    #[arg(long, default_value_t = 2.0)]
    pub wall_mm: f64,
    /// Young's modulus of the wall [GPa] (steel 210).
    #[arg(long, default_value_t = 210.0)]
    pub young_modulus_gpa: f64,
    /// End conditions.
    #[arg(long, value_enum, default_value_t = Ends::ClosedClosed)]
    pub ends: Ends,
    /// Number of reaches of the characteristic grid.
    #[arg(long, default_value_t = 40)]
    pub reaches: usize,
    /// Fluid density [kg/m3].
    #[arg(long, default_value_t = 851.0)]
    pub density_kg_m3: f64,
    /// Fluid dynamic viscosity [Pa s].
    #[arg(long, default_value_t = 0.03763)]
    pub viscosity_pa_s: f64,
    /// Fluid effective bulk modulus [bar].
    #[arg(long, default_value_t = 11000.0)]
    pub bulk_modulus_bar: f64,
    /// Size of the inlet-flow step [L/min].
    #[arg(long, default_value_t = 1.0)]
    pub flow_step_l_min: f64,
    /// Initial pressure, and the far-end pressure of an open end, absolute [bar].
    #[arg(long, default_value_t = 10.0)]
    pub pressure_bar: f64,
    /// Simulated duration in wave round trips 2 L / a (sets the spectral resolution).
    #[arg(long, default_value_t = 60.0)]
    pub round_trips: f64,
    /// Print the result as JSON.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: LineArgs) -> Result<(), String> {
    if !(args.round_trips.is_finite() && (4.0..=10_000.0).contains(&args.round_trips)) {
        return Err(format!(
            "--round-trips = {} is out of range: allowed range is [4, 10000]",
            args.round_trips
        ));
    }
    let q_step = L_PER_MIN.to_si(args.flow_step_l_min);
    if !(q_step.is_finite() && q_step != 0.0 && q_step.abs() <= 1.0) {
        return Err(format!(
            "--flow-step-l-min = {} is out of range: must be non-zero and at most 60000 in magnitude",
            args.flow_step_l_min
        ));
    }
    let p0 = BAR.to_si(args.pressure_bar);
    let params = LineParams {
        length_m: args.length_m,
        inner_diameter_m: MM.to_si(args.diameter_mm),
        wall_thickness_m: MM.to_si(args.wall_mm),
        young_modulus_pa: args.young_modulus_gpa * 1e9,
        density_kg_m3: args.density_kg_m3,
        viscosity_pa_s: args.viscosity_pa_s,
        bulk_modulus_pa: BAR.to_si(args.bulk_modulus_bar),
        reaches: args.reaches,
        far_end: match args.ends {
            Ends::ClosedClosed => FarEnd::Closed,
            Ends::ClosedOpen => FarEnd::Pressure,
        },
        pump_end_volume_m3: 0.0,
        initial_pressure_pa: p0,
        tap_position_m: 0.0,
        // The orifice is not used by these ends; keep it valid for any bore.
        orifice_diameter_m: (MM.to_si(args.diameter_mm)).min(1.72e-3),
        ..LineParams::default()
    };
    let mut line = DeliveryLine::new(params.clone()).map_err(|e| {
        // Name the CLI flags rather than the SI fields where they differ.
        e.to_string()
            .replace(
                "`inner_diameter_m`",
                "`inner_diameter_m` (--diameter-mm, in m)",
            )
            .replace("`wall_thickness_m`", "`wall_thickness_m` (--wall-mm, in m)")
            .replace(
                "`young_modulus_pa`",
                "`young_modulus_pa` (--young-modulus-gpa, in Pa)",
            )
            .replace(
                "`bulk_modulus_pa`",
                "`bulk_modulus_pa` (--bulk-modulus-bar, in Pa)",
            )
    })?;
    let a = line.wave_speed();
    let l = params.length_m;
    let steps = (args.round_trips * 2.0 * l / a / line.time_step()).round() as usize;
    let mut signal = Vec::with_capacity(steps);
    for _ in 0..steps {
        line.step(q_step, p0).map_err(|e| e.to_string())?;
        signal.push(line.pump_end_pressure());
    }
    let found = spectral_peaks(&signal, line.time_step(), 3);
    let ideal: Vec<f64> = (1..=3)
        .map(|n| match args.ends {
            Ends::ClosedClosed => n as f64 * a / (2.0 * l),
            Ends::ClosedOpen => (2 * n - 1) as f64 * a / (4.0 * l),
        })
        .collect();
    let ends = match args.ends {
        Ends::ClosedClosed => "closed-closed",
        Ends::ClosedOpen => "closed-open",
    };
    if args.json {
        let out = serde_json::json!({
            "ends": ends,
            "length_m": l,
            "reaches": params.reaches,
            "time_step_s": line.time_step(),
            "simulated_time_s": line.time(),
            "wave_speed_m_s": a,
            "characteristic_impedance_pa_s_m3": line.characteristic_impedance(),
            "natural_frequencies_hz": found,
            "ideal_frequencies_hz": ideal,
        });
        println!(
            "{}",
            serde_json::to_string_pretty(&out).map_err(|e| e.to_string())?
        );
    } else {
        println!(
            "delivery line, {ends}, L = {l} m, {} reaches",
            params.reaches
        );
        println!("wave speed            {a:.1} m/s");
        println!("time step             {:.3e} s", line.time_step());
        println!(
            "simulated             {:.4} s after a {} L/min step",
            line.time(),
            args.flow_step_l_min
        );
        println!("mode   spectrum [Hz]   ideal [Hz]   deviation");
        for (k, f_ideal) in ideal.iter().enumerate() {
            match found.get(k) {
                Some(f) => println!(
                    "{:>4}   {f:>13.2}   {f_ideal:>10.2}   {:+.2} %",
                    k + 1,
                    100.0 * (f / f_ideal - 1.0)
                ),
                None => println!("{:>4}   {:>13}   {f_ideal:>10.2}", k + 1, "not found"),
            }
        }
        println!(
            "(ideal: frictionless line; the spectrum carries the fluid's viscous dispersion, \
             which lowers the frequencies of a laminar line)"
        );
    }
    if found.len() < 3 {
        return Err(format!(
            "only {} resonance peak(s) found in the spectrum (too much damping or too short a run: try --round-trips)",
            found.len()
        ));
    }
    Ok(())
}
