//! The human summary of an operating point, printed by `simulate` and `fmu --run`: one line
//! per reported output of the catalogue (`variables::Report`: label, value, unit), by
//! section, the outputs of the two gears side by side, and the run's own lines.

use super::report::TORQUE_TERMS_NEGLECTED;
use super::{PointReport, LOW_SPEED_RPM, LOW_SPEED_RTOL};
use gearpump::variables::{Format, Reported, Section, Value};

/// Width of the label column.
const LABEL: usize = 40;
/// Width of the value column (two values for the lines of G and N).
const VALUE: usize = 17;

/// A reported value as printed (`None`: the reason it is none).
fn shown(r: &Reported) -> String {
    match r.value {
        Some(Value::Real(x)) => match r.report.format {
            Format::Fixed(n) => format!("{x:.n$}"),
            Format::Exp(n) => format!("{x:.n$e}"),
        },
        Some(Value::Integer(x)) => x.to_string(),
        Some(Value::Boolean(x)) => if x { "yes" } else { "no" }.to_string(),
        None => r.report.shown.why_none().to_string(),
    }
}

/// The lines of the reported outputs of `section`: label, value and unit; the outputs of G
/// with the same label as one of N on one line, G's value first.
fn section_lines(r: &PointReport, section: Section) -> Vec<String> {
    let of_section: Vec<&Reported> = r
        .outputs
        .iter()
        .filter(|o| o.report.section == section)
        .collect();
    let mut lines = Vec::new();
    for o in &of_section {
        let value = match o.gear {
            Some(1)
                if of_section
                    .iter()
                    .any(|g| g.gear == Some(0) && g.report.label == o.report.label) =>
            {
                continue
            }
            Some(0) => match of_section
                .iter()
                .find(|n| n.gear == Some(1) && n.report.label == o.report.label)
            {
                Some(n) => format!("{} / {}", shown(o), shown(n)),
                None => shown(o),
            },
            _ => shown(o),
        };
        let unit = if o.value.is_some() { o.unit } else { "" };
        lines.push(format!(
            "{:<LABEL$} {value:>VALUE$} {unit}",
            o.report.label.to_string()
        ));
    }
    lines
}

pub fn print_human(r: &PointReport) {
    println!(
        "operating point: {:.0} rev/min, inlet {:.2} bar, outlet {:.1} bar (absolute), fluid at {:.1} deg C",
        r.speed_rpm, r.p_in_bar, r.p_out_bar, r.temperature_c
    );
    if r.p_out_bar <= r.p_in_bar {
        println!(
            "  warning: the inlet pressure is not below the outlet pressure: the pressure \
             difference drives the gears, the machine is not pumping and its efficiencies \
             do not apply"
        );
    }
    for section in Section::ALL {
        println!("  {}:", section.title());
        for line in section_lines(r, section) {
            println!("    {}", line.trim_end());
        }
        match section {
            Section::Flow => println!(
                "    {:<LABEL$} {:>VALUE$.4} l/min",
                "theoretical flow (D n)", r.theoretical_flow_l_min
            ),
            Section::Torque => println!("    neglected: {TORQUE_TERMS_NEGLECTED}"),
            Section::Bearings => {
                println!(
                    "    gear centres: {}",
                    if r.micromotion == "converged" {
                        "where the bearings carry the mean loads (micromotion loop)"
                    } else {
                        "fixed at the bore centres (no --micromotion)"
                    }
                );
                if let Some(e) = &r.bearing_error {
                    println!("    warning: {e}");
                }
            }
            Section::Pressure => {}
            Section::Solver => println!(
                "    steps per revolution {:.0}, {:.2} RHS per step, wall {:.2} s ({}){}",
                r.steps_per_revolution,
                r.rhs_per_step,
                r.wall_time_s,
                if r.converged {
                    "periodic steady state"
                } else {
                    "not yet periodic: run longer"
                },
                if r.speed_rpm < LOW_SPEED_RPM && r.rtol <= LOW_SPEED_RTOL {
                    format!(
                        ", rtol {:e} (at most {LOW_SPEED_RTOL:e} below {LOW_SPEED_RPM} rev/min)",
                        r.rtol
                    )
                } else {
                    format!(", rtol {:e}", r.rtol)
                }
            ),
        }
    }
}
