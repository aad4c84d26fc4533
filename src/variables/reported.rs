//! The reported outputs of the catalogue at an operating point: each with its value in its
//! reported unit ([`reported`]), and the two tables generated from them (the docs table of
//! the reported keys, the sweep's catalogue.py). The form of a report is [`super::report`].
#![forbid(unsafe_code)]

use super::report::{Report, Shown};
use super::{pump_outputs, OutputValues, Read, Value, BEARING_CARRIED};
use crate::config::units::DisplayUnit;
use std::fmt::Write as _;
/// The conditions of [`Shown`] that are not outputs: they are the run's inputs and
/// parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ReportConditions {
    /// The machine delivers: p_out > p_in and the mean delivery exceeds the leakage
    /// (eta_v > 0).
    pub pumping: bool,
    /// The micromotion loop ran.
    pub micromotion: bool,
}

/// One reported output with its value in the reported unit (`None`: not a figure of the
/// pump here, see [`Shown`]).
#[derive(Debug, Clone)]
pub struct Reported {
    pub report: Report,
    /// The output's variable name.
    pub name: String,
    /// Its gear (0 = G, 1 = N) for the outputs of one gear.
    pub gear: Option<usize>,
    /// The printed unit: the report's display unit, or the variable's SI unit ("" for 1).
    pub unit: &'static str,
    pub value: Option<Value>,
}

/// Every reported output of the catalogue in its order, its value taken from `outputs` (SI,
/// as the model or the FMU gives them) and converted to its reported unit.
pub fn reported(outputs: &OutputValues, conditions: ReportConditions) -> Vec<Reported> {
    pump_outputs(0)
        .into_iter()
        .filter_map(|o| {
            let report = o.report?;
            let gear = match o.read {
                Read::GearReal(g, _) | Read::GearBoolean(g, _) => Some(g),
                _ => None,
            };
            let name = o.variable.name;
            let shown = match report.shown {
                Shown::Always => true,
                Shown::Pumping => conditions.pumping,
                Shown::Micromotion => conditions.micromotion,
                Shown::FilmCarries => {
                    outputs.get(BEARING_CARRIED[gear.expect("a bearing output has a gear")])
                }
            };
            let value = shown.then(|| match outputs.value(&name) {
                Value::Real(x) => Value::Real(report.unit.map_or(x, |u: DisplayUnit| u.from_si(x))),
                other => other,
            });
            let unit = match (report.unit, o.variable.unit) {
                (Some(u), _) => u.name,
                (None, Some("1")) | (None, None) => "",
                (None, Some(u)) => u,
            };
            Some(Reported {
                report,
                name,
                gear,
                unit,
                value,
            })
        })
        .collect()
}

/// The reported outputs as a Markdown table (docs/model.md): key, output, unit, when it is
/// none, summary line.
pub fn reported_markdown() -> String {
    let mut text = String::from(
        "| key (`--json`, map.csv, sweep) | output | unit | none when | summary line |\n|---|---|---|---|---|\n",
    );
    for o in pump_outputs(0) {
        let Some(r) = o.report else { continue };
        let unit = match (r.unit, o.variable.unit) {
            (Some(u), _) => u.name,
            (None, Some(u)) => u,
            (None, None) => "",
        };
        let none = match r.shown {
            Shown::Always => "",
            Shown::Pumping => "p_out <= p_in",
            Shown::FilmCarries => "no film carries the load",
            Shown::Micromotion => "no micromotion loop",
        };
        let _ = writeln!(
            text,
            "| `{}` | `{}` | {unit} | {none} | {} |",
            r.key,
            o.variable.name,
            r.label.trim()
        );
    }
    text
}

/// The sweep's table of the reported outputs, as the Python module
/// python/gearpump_sweep/src/gearpump_sweep/catalogue.py (a drift test in
/// tests/docs_tables.rs keeps the committed file equal to this): for each, the key, the
/// FMU variable, the factor from SI to the reported unit, its FMI type and when it is none.
pub fn sweep_columns_python() -> String {
    let mut text = String::from(
        "# From the output catalogue (src/variables/pump_outputs.rs) by\n\
         # `gearpump::variables::sweep_columns_python`; do not edit: regenerate with\n\
         # `GEARPUMP_BLESS=1 cargo test --release --test docs_tables`.\n\
         #\n\
         # REPORTED: (key of `gearpump simulate --json`, FMU output variable, factor from the SI\n\
         # value to the key's unit, FMI type, when the value is a figure of the pump: always,\n\
         # pumping (p_out > p_in and eta_v > 0), film (the Boolean output named last), micromotion (the\n\
         # parameter `micromotion`)), in the order of the catalogue.\n\n\
         REPORTED = (\n",
    );
    for o in pump_outputs(0) {
        let Some(r) = o.report else { continue };
        let film = match o.read {
            Read::GearReal(g, _) | Read::GearBoolean(g, _) if r.shown == Shown::FilmCarries => {
                BEARING_CARRIED[g].name
            }
            _ => "",
        };
        let _ = writeln!(
            text,
            "    ({:?}, {:?}, {:?}, {:?}, {:?}, {:?}),",
            r.key,
            o.variable.name,
            r.factor(),
            o.variable.ty.xml_name(),
            r.shown.python_name(),
            film
        );
    }
    text.push_str(")\n");
    let _ = writeln!(
        text,
        "\n# The per-revolution mean flow the steady-state rule compares, and the revolution\n\
         # counter that says a revolution was completed.\nQ_MEAN = {:?}\nREVOLUTIONS = {:?}",
        super::Q_MEAN.name,
        super::REVOLUTIONS.name
    );
    text
}
