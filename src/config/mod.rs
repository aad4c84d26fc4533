//! The pump definition file.
//!
//! A TOML file in engineering units, with the unit in every key (`face_width_mm`,
//! `tip_gap_um`, ...). [`PumpDefinition::from_toml_str`] parses it (unknown keys and missing
//! required keys are errors that name the key) and [`PumpDefinition::validate`] checks each
//! value against its allowed range. The reference pump (the thesis's Table 1 pump, `resources/reference_pump.toml`) is embedded
//! in the binary ([`PumpDefinition::reference`]).
//!
//! Conversion to SI happens once, here: [`PumpDefinition::si`] (and `si()` of each section)
//! gives the unit-carrying keys in SI units (module `si`), and every other module reads
//! those; the file itself stays in engineering units.

mod display_copy;
mod fluid;
pub mod keys;
mod sections;
mod si;
pub mod units;

pub use fluid::*;
pub use sections::*;
pub use si::*;

use crate::error::ConfigError;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The reference pump definition, embedded from `resources/reference_pump.toml`.
pub const REFERENCE_PUMP_TOML: &str = include_str!("../../resources/reference_pump.toml");

/// A complete pump definition: gears, housing, ports, relief grooves, bearings, fluid and
/// the laws of the connections.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PumpDefinition {
    /// Free text naming the pump, copied into outputs.
    #[serde(default = "default_name")]
    pub name: String,
    pub gears: Gears,
    #[serde(default)]
    pub housing: Housing,
    #[serde(default)]
    pub ports: Ports,
    /// Relief grooves of the front and rear wear plates. Absent = the reference design.
    #[serde(default = "default_grooves")]
    pub grooves: Vec<Groove>,
    #[serde(default)]
    pub bearings: Bearings,
    #[serde(default)]
    pub fluid: Fluid,
    #[serde(default)]
    pub orifice: Orifice,
    #[serde(default)]
    pub leakage: Leakage,
}

fn default_name() -> String {
    "unnamed pump".to_string()
}

impl PumpDefinition {
    /// The embedded reference pump (`resources/reference_pump.toml`).
    pub fn reference() -> Self {
        Self::from_toml_str(REFERENCE_PUMP_TOML)
            .expect("the embedded reference pump definition is valid (checked by tests)")
    }

    /// Parse and validate a definition from TOML text.
    pub fn from_toml_str(text: &str) -> Result<Self, ConfigError> {
        let definition: PumpDefinition = toml::from_str(text).map_err(|e| {
            let (location, message) = parse_error_in_words(text, e.span(), e.message());
            ConfigError::Parse { location, message }
        })?;
        definition.validate().map_err(|e| match e {
            ConfigError::OutOfRange {
                field,
                value,
                allowed,
                ..
            } => ConfigError::OutOfRange {
                location: field_line(text, &field)
                    .map_or(String::new(), |line| format!(" (line {line})")),
                field,
                value,
                allowed,
            },
            other => other,
        })?;
        Ok(definition)
    }

    /// Read, parse and validate a definition file.
    pub fn from_file(path: &Path) -> Result<Self, ConfigError> {
        let text = std::fs::read_to_string(path).map_err(|e| ConfigError::Io {
            path: path.display().to_string(),
            reason: e.to_string(),
        })?;
        let mut definition = Self::from_toml_str(&text).map_err(|e| match e {
            ConfigError::Parse { location, message } => ConfigError::Parse {
                location: format!(" `{}`{}", path.display(), location),
                message,
            },
            ConfigError::OutOfRange {
                location,
                field,
                value,
                allowed,
            } => ConfigError::OutOfRange {
                location: format!(" `{}`{}", path.display(), location),
                field,
                value,
                allowed,
            },
            other => other,
        })?;
        definition.resolve_drawings(path.parent().unwrap_or(Path::new("")));
        Ok(definition)
    }

    /// The CAD drawings the definition reads (`gears.profile_dxf`, `grooves[].dxf`).
    pub fn drawings_mut(&mut self) -> impl Iterator<Item = &mut String> {
        self.gears
            .profile_dxf
            .iter_mut()
            .chain(self.grooves.iter_mut().filter_map(|g| g.dxf.as_mut()))
    }

    /// Make the relative drawing paths relative to `dir` (the pump file's folder).
    fn resolve_drawings(&mut self, dir: &Path) {
        for p in self.drawings_mut() {
            if Path::new(p.as_str()).is_relative() && !dir.as_os_str().is_empty() {
                *p = dir.join(p.as_str()).display().to_string();
            }
        }
    }

    /// The definition as TOML text (what `gearpump fmu` packages into `resources/`).
    pub fn to_toml_string(&self) -> String {
        toml::to_string_pretty(self).expect("a pump definition always serialises")
    }

    /// Every declared key, section by section in the order of the file (the top-level
    /// `name` is written out in this struct and in `docs/pump-file.md`).
    pub fn declared_keys() -> Vec<keys::KeyDoc> {
        [
            Gears::keys(),
            Housing::keys(),
            Ports::keys(),
            Groove::keys(),
            Bearings::keys(),
            Fluid::keys(),
            Orifice::keys(),
            Leakage::keys(),
        ]
        .concat()
    }

    /// The declared keys that are Real parameters of GearPump.fmu.
    pub fn fmu_keys() -> Vec<keys::FmuKey> {
        [
            Gears::fmu_keys(),
            Housing::fmu_keys(),
            Ports::fmu_keys(),
            Groove::fmu_keys(),
            Bearings::fmu_keys(),
            Fluid::fmu_keys(),
            Orifice::fmu_keys(),
            Leakage::fmu_keys(),
        ]
        .into_iter()
        .flatten()
        .collect()
    }

    /// Check every value against its allowed range.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.gears.check_keys("gears")?;
        self.housing.check_keys("housing")?;
        self.ports.check_keys("ports")?;
        for (index, groove) in self.grooves.iter().enumerate() {
            groove.check_shape(index)?;
            groove.check_keys(&format!("grooves[{index}]"))?;
        }
        self.bearings.check_keys("bearings")?;
        self.fluid.validate()?;
        self.orifice.check_keys("orifice")?;
        self.leakage.check_keys("leakage")?;
        Ok(())
    }
}

/// The parser's error in the words of the file: the `section.key` it is about,
/// the line of the key (counted from 1 at the first character of the span; a span at the
/// start of a line is on that line, not the one before), and the expected type named in
/// plain words instead of Rust's (`u32`, `f64`).
fn parse_error_in_words(
    text: &str,
    span: Option<std::ops::Range<usize>>,
    message: &str,
) -> (String, String) {
    let plain = |m: &str| {
        readable(
            &m.replace("expected u32", "expected a whole number >= 0")
                .replace("expected f64", "expected a number")
                .replace("expected i64", "expected a whole number")
                .replace("expected a boolean", "expected true or false")
                .replace("expected a string", "expected a quoted text"),
        )
    };
    let Some(span) = span else {
        return (String::new(), plain(message));
    };
    let start = span.start.min(text.len());
    // The first non-blank line of the span (a table's span may start on a blank line).
    let skipped = text[start..].len() - text[start..].trim_start().len();
    let at = (start + skipped).min(text.len());
    let line_no = text[..at].matches('\n').count() + 1;
    // The section: the last table header at or above that line ([name] or [[name]], the
    // latter numbered from 0 as in the range messages).
    let mut section = String::new();
    let mut arrays: std::collections::BTreeMap<String, usize> = Default::default();
    for line in text.lines().take(line_no) {
        let l = line.trim();
        if let Some(name) = l.strip_prefix("[[").and_then(|r| r.split("]]").next()) {
            let n = arrays.entry(name.trim().to_string()).or_insert(0);
            section = format!("{}[{}]", name.trim(), *n);
            *n += 1;
        } else if let Some(name) = l.strip_prefix('[').and_then(|r| r.split(']').next()) {
            section = name.trim().to_string();
        }
    }
    let line = text.lines().nth(line_no - 1).unwrap_or("").trim();
    let key = if line.starts_with('[') {
        None
    } else {
        line.split_once('=').map(|(k, _)| k.trim().to_string())
    };
    // A missing key is named by the parser ("missing field `x`"); else the key on the line.
    let missing = message
        .strip_prefix("missing field `")
        .and_then(|r| r.split('`').next());
    let path = |k: &str| {
        if section.is_empty() {
            k.to_string()
        } else {
            format!("{section}.{k}")
        }
    };
    match (missing, key) {
        (Some(k), _) => (
            String::new(),
            format!("`{}` is missing: it is required", path(k)),
        ),
        (None, Some(k)) => (
            format!(" (line {line_no})"),
            format!("`{}`: {}", path(&k), plain(message)),
        ),
        (None, None) => (format!(" (line {line_no})"), plain(message)),
    }
}

/// The line (from 1) of the value of `field` in `text`, for a field named as the range checks
/// name it: dotted keys, array elements by index (`gears.teeth`, `grooves[1].width_module`).
/// None for a value the file does not hold (a default) or a name of another form.
fn field_line(text: &str, field: &str) -> Option<usize> {
    use toml::de::{DeTable, DeValue};
    let root = DeTable::parse(text).ok()?;
    let mut table = root.get_ref();
    let mut span = None;
    let mut parts = field.split('.').peekable();
    while let Some(part) = parts.next() {
        let (key, indices) = part.split_once('[').map_or((part, ""), |(k, i)| (k, i));
        let (_, mut value) = table.iter().find(|(k, _)| k.get_ref() == key)?;
        for index in indices.split('[').filter(|i| !i.is_empty()) {
            let i: usize = index.trim_end_matches(']').parse().ok()?;
            match value.get_ref() {
                DeValue::Array(items) => value = items.get(i)?,
                _ => return None,
            }
        }
        span = Some(value.span());
        if parts.peek().is_some() {
            match value.get_ref() {
                DeValue::Table(t) => table = t,
                _ => return None,
            }
        }
    }
    let start = span?.start.min(text.len());
    Some(text[..start].matches('\n').count() + 1)
}

/// A number as people write it: plain for ordinary magnitudes, in exponent form beyond
/// (1e300 is not printed as its 301 digits).
pub fn number(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-4..1e7).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// A parser's message made readable: a quoted text longer than [`ECHO_CHARS`] is cut
/// ([`clip_text`]), a number the parser printed in full (serde writes 1e-300 as its 300
/// digits) is in exponent form ([`number`]).
pub fn readable(message: &str) -> String {
    let mut out = String::new();
    let mut quoted = message.split('"');
    out.push_str(quoted.next().unwrap_or_default());
    for (k, part) in quoted.enumerate() {
        out.push('"');
        // Odd pieces are inside quotes.
        out.push_str(&if k % 2 == 0 {
            clip_text(part)
        } else {
            part.to_string()
        });
    }
    // Numbers between backticks (serde: "invalid type: floating point `0.000...1`").
    let mut result = String::new();
    for (k, part) in out.split('`').enumerate() {
        if k > 0 {
            result.push('`');
        }
        match part.parse::<f64>() {
            Ok(x) if k % 2 == 1 && part.len() > 20 => result.push_str(&number(x)),
            _ => result.push_str(part),
        }
    }
    result
}

/// Longest echoed text in a message, in characters.
pub const ECHO_CHARS: usize = 80;

/// A text as a message echoes it: whole up to [`ECHO_CHARS`] characters, else its head and
/// its length (a 200 kB value is not printed whole).
pub fn clip_text(text: &str) -> String {
    let n = text.chars().count();
    if n <= ECHO_CHARS {
        text.to_string()
    } else {
        let head: String = text.chars().take(ECHO_CHARS).collect();
        format!("{head}... ({n} characters)")
    }
}

/// Range check used by every section: `lo <= value <= hi` (and finite).
pub(crate) fn check_range(field: &str, value: f64, lo: f64, hi: f64) -> Result<(), ConfigError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(ConfigError::OutOfRange {
            location: String::new(),
            field: field.to_string(),
            value: number(value),
            allowed: format!("allowed range is [{}, {}]", number(lo), number(hi)),
        })
    }
}

/// Exactly 0 (the limit the model treats exactly: a sealed gap, a spur gear) or within
/// `[lo, hi]`: values between 0 and `lo` are outside what the model resolves (a value
/// such as 1e-300 would pass `check` and fail in `simulate`).
pub(crate) fn check_zero_or_range(
    field: &str,
    value: f64,
    lo: f64,
    hi: f64,
    zero_means: &str,
) -> Result<(), ConfigError> {
    if value == 0.0 || (value.is_finite() && value >= lo && value <= hi) {
        Ok(())
    } else {
        Err(ConfigError::OutOfRange {
            location: String::new(),
            field: field.to_string(),
            value: number(value),
            allowed: format!(
                "allowed are 0 ({zero_means}) or the range [{}, {}]",
                number(lo),
                number(hi)
            ),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_pump_parses_and_validates() {
        let pump = PumpDefinition::reference();
        assert_eq!(pump.gears.teeth, 12);
        assert!((pump.gears.face_width_mm - 17.47).abs() < 1e-12);
    }

    /// The reference file is written by hand (its comments explain the design); wherever it
    /// sets a key that has a declared default, it sets that default: the file with those
    /// keys left out reads the same.
    #[test]
    fn reference_file_agrees_with_the_declared_defaults() {
        let reference: toml::Table = toml::from_str(REFERENCE_PUMP_TOML).unwrap();
        let declared = PumpDefinition::declared_keys();
        let defaulted = |section: &str, key: &str| {
            declared.iter().any(|k| {
                k.section.trim_matches(|c| c == '[' || c == ']') == section
                    && k.key == key
                    && k.kind == "default"
            })
        };
        let tables = |table: &toml::Table| -> Vec<(String, toml::Table)> {
            let mut out = Vec::new();
            for (name, value) in table {
                match value {
                    toml::Value::Table(t) => out.push((name.clone(), t.clone())),
                    toml::Value::Array(a) => out.extend(
                        a.iter()
                            .filter_map(toml::Value::as_table)
                            .map(|t| (name.clone(), t.clone())),
                    ),
                    _ => {}
                }
            }
            out
        };
        let mut minimal = reference.clone();
        for (name, value) in minimal.iter_mut() {
            let keep = |t: &mut toml::Table| t.retain(|k, _| !defaulted(name, k));
            match value {
                toml::Value::Table(t) => keep(t),
                toml::Value::Array(a) => a
                    .iter_mut()
                    .filter_map(toml::Value::as_table_mut)
                    .for_each(keep),
                _ => {}
            }
        }
        let filled: PumpDefinition = toml::from_str(&toml::to_string(&minimal).unwrap()).unwrap();
        let filled: toml::Table = toml::from_str(&filled.to_toml_string()).unwrap();
        let (set, read) = (tables(&reference), tables(&filled));
        assert_eq!(
            set.iter().map(|t| &t.0).collect::<Vec<_>>(),
            read.iter().map(|t| &t.0).collect::<Vec<_>>()
        );
        let mut compared = 0;
        for ((name, set), (_, read)) in set.iter().zip(read.iter()) {
            for (key, value) in set.iter().filter(|(k, _)| defaulted(name, k)) {
                assert_eq!(Some(value), read.get(key), "{name}.{key}");
                compared += 1;
            }
        }
        assert!(compared >= 15, "{compared}");
        // And its grooves are the default grooves.
        assert_eq!(PumpDefinition::reference().grooves, default_grooves());
    }

    #[test]
    fn round_trip_through_toml_is_lossless() {
        let pump = PumpDefinition::reference();
        let again = PumpDefinition::from_toml_str(&pump.to_toml_string()).unwrap();
        assert_eq!(pump, again);
    }

    #[test]
    fn out_of_range_value_names_its_file_and_line() {
        let text = REFERENCE_PUMP_TOML.replacen("teeth = 12", "teeth = 50", 1);
        let line = text
            .lines()
            .position(|l| l.starts_with("teeth = 50"))
            .unwrap()
            + 1;
        let err = PumpDefinition::from_toml_str(&text)
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with(&format!("pump file (line {line}): `gears.teeth` = 50")),
            "{err}"
        );
        let path = std::env::temp_dir().join(format!("gearpump-range-{}.toml", std::process::id()));
        std::fs::write(&path, &text).unwrap();
        let err = PumpDefinition::from_file(&path).unwrap_err().to_string();
        std::fs::remove_file(&path).unwrap();
        let want = format!(
            "pump file `{}` (line {line}): `gears.teeth`",
            path.display()
        );
        assert!(err.starts_with(&want), "{err}");
        // An element of an array of tables is found by its index.
        assert_eq!(
            field_line("[[a]]\nx = 1\n[[a]]\nx = 2\n", "a[1].x"),
            Some(4)
        );
        assert_eq!(field_line("[a]\nx = 1\n", "a.y"), None);
    }

    /// A declared key's range is checked with the file's line: the new key as an example,
    /// and a range that follows from another key (`Depends`).
    #[test]
    fn declared_ranges_name_the_key_its_line_and_range() {
        let text = REFERENCE_PUMP_TOML.replace("[gears]", "[gears]\nflank_roughness_um = 2.0");
        let line = text.lines().position(|l| l.starts_with("flank_")).unwrap() + 1;
        let err = PumpDefinition::from_toml_str(&text)
            .unwrap_err()
            .to_string();
        assert_eq!(
            err,
            format!(
                "pump file (line {line}): `gears.flank_roughness_um` = 2 is out of range: \
                 allowed range is [0, 1]"
            )
        );
        let text = REFERENCE_PUMP_TOML.replace("backlash_mm = 0.0", "backlash_mm = 2.0");
        let err = PumpDefinition::from_toml_str(&text)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("`gears.backlash_mm` = 2 is out of range: allowed range is [0, 1.625]"),
            "{err}"
        );
    }

    #[test]
    fn unknown_key_is_named() {
        let text = REFERENCE_PUMP_TOML.replace("[gears]", "[gears]\nteeth_count = 3");
        let err = PumpDefinition::from_toml_str(&text)
            .unwrap_err()
            .to_string();
        assert!(err.contains("teeth_count"), "{err}");
    }

    #[test]
    fn missing_required_key_is_named() {
        let text: String = REFERENCE_PUMP_TOML
            .lines()
            .filter(|l| !l.trim_start().starts_with("normal_module_mm"))
            .collect::<Vec<_>>()
            .join("\n");
        let err = PumpDefinition::from_toml_str(&text)
            .unwrap_err()
            .to_string();
        assert!(err.contains("`gears.normal_module_mm` is missing"), "{err}");
    }

    /// A wrong type names `section.key` and its line, in plain words;
    /// an unknown key is on its own line; a missing key is named with its section; huge
    /// values are printed in exponent form.
    #[test]
    fn parse_errors_name_the_key_and_its_line_in_plain_words() {
        let line_of = |needle: &str| {
            REFERENCE_PUMP_TOML
                .lines()
                .position(|l| l.starts_with(needle))
                .unwrap()
                + 1
        };
        let text = REFERENCE_PUMP_TOML.replace("teeth = 12", "teeth = \"abc\"");
        let err = PumpDefinition::from_toml_str(&text)
            .unwrap_err()
            .to_string();
        assert!(err.contains("`gears.teeth`"), "{err}");
        assert!(
            err.contains(&format!("(line {})", line_of("teeth"))),
            "{err}"
        );
        assert!(
            err.contains("a whole number") && !err.contains("u32"),
            "{err}"
        );
        let text = REFERENCE_PUMP_TOML.replace("depth_mm = 1.0", "depth_mm = true");
        let err = PumpDefinition::from_toml_str(&text)
            .unwrap_err()
            .to_string();
        assert!(err.contains("`grooves[0].depth_mm`"), "{err}");
        assert!(
            err.contains("expected a number") && !err.contains("f64"),
            "{err}"
        );
        let text = REFERENCE_PUMP_TOML.replace("[housing]", "[housing]\nbore_um = 3");
        let err = PumpDefinition::from_toml_str(&text)
            .unwrap_err()
            .to_string();
        assert!(err.contains("bore_um"), "{err}");
        assert!(
            err.contains(&format!("(line {})", line_of("[housing]") + 1)),
            "{err}"
        );
        let text = REFERENCE_PUMP_TOML.replace("face_width_mm = 17.47", "face_width_mm = 1e300");
        let err = PumpDefinition::from_toml_str(&text)
            .unwrap_err()
            .to_string();
        assert!(err.contains("= 1e300"), "{err}");
    }

    #[test]
    fn out_of_range_names_field_value_and_range() {
        let text = REFERENCE_PUMP_TOML.replace("teeth = 12", "teeth = 4");
        let err = PumpDefinition::from_toml_str(&text)
            .unwrap_err()
            .to_string();
        assert!(err.contains("gears.teeth"), "{err}");
        assert!(err.contains('4'), "{err}");
        assert!(err.contains("[6, "), "{err}");

        let text = REFERENCE_PUMP_TOML.replace("face_width_mm = 17.47", "face_width_mm = -1.0");
        let err = PumpDefinition::from_toml_str(&text)
            .unwrap_err()
            .to_string();
        assert!(err.contains("gears.face_width_mm"), "{err}");
    }
}
