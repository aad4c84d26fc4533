//! The variable table as Markdown, for the documentation's generated tables.
#![forbid(unsafe_code)]

use super::{ModelInfo, Start};
use std::fmt::Write as _;

/// The variable table as a Markdown table (the README's list of variables): one row per
/// variable, the chamber arrays `x[1]`..`x[z]` in one row `x[k]`.
pub fn variables_markdown(info: &ModelInfo) -> String {
    let mut text = String::from(
        "| name | type | causality | variability | unit (display) | start | description |\n|---|---|---|---|---|---|---|\n",
    );
    let mut seen_arrays: Vec<String> = Vec::new();
    for v in &info.variables {
        let (name, description) = match v.name.split_once('[') {
            Some((base, _)) => {
                if seen_arrays.iter().any(|b| b == base) {
                    continue;
                }
                seen_arrays.push(base.to_string());
                let n = info
                    .variables
                    .iter()
                    .filter(|x| x.name.split_once('[').is_some_and(|(b, _)| b == base))
                    .count();
                (
                    format!("{base}[k], k = 1..{n}"),
                    v.description.replacen(" 1 ", " k ", 1),
                )
            }
            None => (v.name.clone(), v.description.clone()),
        };
        let unit = match (v.unit, v.display_unit) {
            (Some(u), Some(d)) => format!("{u} ({d})"),
            (Some(u), None) => u.to_string(),
            _ => String::new(),
        };
        let start = match &v.start {
            Some(Start::Real(x)) => format!("{x}"),
            Some(Start::Integer(x)) => x.to_string(),
            Some(Start::Boolean(x)) => x.to_string(),
            Some(Start::String(x)) if x.is_empty() => "\"\"".to_string(),
            Some(Start::String(x)) => x.clone(),
            None => String::new(),
        };
        let _ = writeln!(
            text,
            "| `{name}` | {} | {} | {} | {unit} | {start} | {} |",
            v.ty.xml_name(),
            v.causality.xml_name(),
            v.variability.xml_name(),
            description.replace('|', "\\|")
        );
    }
    text
}
