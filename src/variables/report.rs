//! How an output of the catalogue appears in the summary of an operating point: its line in
//! the printed summary of `gearpump simulate` and `gearpump fmu --run`, its key in their
//! `--json`, its column of `gearpump map`'s map.csv and of a sweep's rows
//! (python/gearpump_sweep, whose table is generated from here by [`sweep_columns_python`]).
//! The summary, the JSON, the CSV and the sweep iterate over the reported outputs of
//! [`super::pump_outputs`]; none of them names an output, so an output reported here is in
//! all of them.
#![forbid(unsafe_code)]

use super::{pump_outputs, OutputValues, Read, Value, VarType, BEARING_CARRIED};
use crate::config::units::DisplayUnit;
use std::fmt::Write as _;

/// The group of lines of the printed summary a reported output is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Section {
    Flow,
    Pressure,
    Torque,
    Bearings,
    Solver,
}

impl Section {
    pub const ALL: [Section; 5] = [
        Section::Flow,
        Section::Pressure,
        Section::Torque,
        Section::Bearings,
        Section::Solver,
    ];

    pub fn title(self) -> &'static str {
        match self {
            Section::Flow => "flow",
            Section::Pressure => "pressure and gas",
            Section::Torque => "torque and efficiency",
            Section::Bearings => "gears and journal bearings (G / N)",
            Section::Solver => "run",
        }
    }
}

/// Where a reported value is a figure of the pump; elsewhere it is reported as none: `null`
/// in the JSON, an empty cell of map.csv, NaN in a sweep, and [`Shown::why_none`] printed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shown {
    Always,
    /// Where the machine delivers (p_out > p_in and eta_v > 0): an efficiency, which is no
    /// efficiency when the pressure difference drives the gears or the leakage exceeds the
    /// displacement.
    Pumping,
    /// Where a film carries the mean load of the bearings of the output's gear (its
    /// `bearing.carried` output): a bearing operating point.
    FilmCarries,
    /// Where the micromotion loop ran (the Boolean parameter `micromotion`).
    Micromotion,
}

impl Shown {
    /// Printed in the summary in place of a value that is none.
    pub fn why_none(self) -> &'static str {
        match self {
            Shown::Always => "none",
            Shown::Pumping => {
                "none: not delivering (p_out <= p_in, or the leakage exceeds the displacement)"
            }
            Shown::FilmCarries => "none (no film carries the load)",
            Shown::Micromotion => "none (centres fixed: no --micromotion)",
        }
    }

    /// The name the sweep's generated table gives the condition.
    fn python_name(self) -> &'static str {
        match self {
            Shown::Always => "always",
            Shown::Pumping => "pumping",
            Shown::FilmCarries => "film",
            Shown::Micromotion => "micromotion",
        }
    }
}

/// How a Real value is printed in the summary (the JSON and CSV carry every digit).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// This many decimals.
    Fixed(usize),
    /// Scientific, this many decimals.
    Exp(usize),
}

/// How one output is reported.
#[derive(Debug, Clone)]
pub struct Report {
    /// The key in `--json`, the column of map.csv and of a sweep: the quantity and its
    /// unit, e.g. `mean_delivery_flow_l_min`. Stable: scripts read them.
    pub key: String,
    /// The line's label in the printed summary; for the outputs of G and N the one line
    /// that prints both.
    pub label: &'static str,
    /// The unit of the reported value: a display unit of the variable's SI unit, or `None`
    /// for the SI unit itself.
    pub unit: Option<DisplayUnit>,
    pub format: Format,
    pub shown: Shown,
    pub section: Section,
}

/// A report of the output, shown always, in the SI unit (`unit`: a display unit to report
/// it in).
pub(super) fn report(
    key: impl Into<String>,
    label: &'static str,
    unit: Option<DisplayUnit>,
    format: Format,
    section: Section,
) -> Report {
    Report {
        key: key.into(),
        label,
        unit,
        format,
        shown: Shown::Always,
        section,
    }
}

impl Report {
    pub(super) fn shown(self, shown: Shown) -> Self {
        Self { shown, ..self }
    }

    /// The factor from the SI value to the reported one (1 for the SI unit).
    pub fn factor(&self) -> f64 {
        self.unit.map_or(1.0, |u| u.factor)
    }
}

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

/// The type of an output read by identity ([`super::OutputName`]).
pub trait OutputType: Sized {
    const TY: VarType;
    fn from_value(v: Value) -> Option<Self>;
}

impl OutputType for f64 {
    const TY: VarType = VarType::Real;
    fn from_value(v: Value) -> Option<Self> {
        match v {
            Value::Real(x) => Some(x),
            _ => None,
        }
    }
}

impl OutputType for i32 {
    const TY: VarType = VarType::Integer;
    fn from_value(v: Value) -> Option<Self> {
        match v {
            Value::Integer(x) => Some(x),
            _ => None,
        }
    }
}

impl OutputType for bool {
    const TY: VarType = VarType::Boolean;
    fn from_value(v: Value) -> Option<Self> {
        match v {
            Value::Boolean(x) => Some(x),
            _ => None,
        }
    }
}
