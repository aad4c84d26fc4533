//! The declaration of the pump file's keys: each key is declared once, in its section's
//! [`pump_section!`] invocation, with its name, type, unit, default, allowed range, meaning
//! and (for the keys GearPump.fmu exposes) its FMU parameter name and value reference.
//! Everything else derives from that declaration:
//!
//! - the serde struct (its fields, the defaults of absent keys, `impl Default`);
//! - the range check of every key ([`Range`]; `PumpDefinition::from_toml_str` adds the
//!   file and line to the message);
//! - the SI view of the section (`HousingSi`, ...): one field per key with a display unit,
//!   converted by that unit's [`DisplayUnit::to_si`];
//! - the key table of `docs/pump-file.md` ([`KeyDoc`], `pump_keys_markdown`);
//! - the FMU parameters of the keys declared with `fmu` ([`FmuKey`]), which
//!   `variables::PUMP_PARAMETERS` lists.
//!
//! The declaration of one key reads
//!
//! ```text
//! /// Meaning, in plain words (the docs table and the FMU description).
//! tip_gap_um: f64 [default = 20.0], unit UM => tip_gap,
//!     range Range::ZeroOr(0.1, 500.0, "sealed"), fmu 110 "gap.tip";
//! ```
//!
//! `[default = EXPR]` (absent key = EXPR), `[required]` (an absent key is an error naming
//! it) or `[optional = "docs text"]` (an `Option`, absent = none); `unit U => si_name` for a
//! key in the display unit `U` of `units` (the SI view gets the field `si_name`),
//! `in "text"` for a unit the model reads as it is (`"m_n"`, `"kg/m3"`), neither for a
//! dimensionless key; `range` (default [`Range::Any`]); `fmu VR "name"` for a key that is
//! also a Real parameter of GearPump.fmu (SI unit, start value the definition's value).

use super::units::DisplayUnit;
use super::{check_range, check_zero_or_range, number, PumpDefinition};
use crate::error::ConfigError;

/// The allowed values of a numeric key of the section `S`.
#[derive(Clone, Copy)]
pub enum Range<S> {
    /// Not a number (a path, a name, a choice): the parser checks it.
    Any,
    /// `lo <= value <= hi`.
    Within(f64, f64),
    /// Exactly 0 (the limit the model treats exactly, named by the text) or `[lo, hi]`.
    ZeroOr(f64, f64, &'static str),
    /// Bounds that follow from other keys of the section, and the rule in words.
    Depends(fn(&S) -> (f64, f64), &'static str),
}

impl<S> Range<S> {
    /// Check `value` of the key `field` (`section.key` as the messages name it).
    pub fn check(&self, field: &str, value: f64, section: &S) -> Result<(), ConfigError> {
        match *self {
            Range::Any => Ok(()),
            Range::Within(lo, hi) => check_range(field, value, lo, hi),
            Range::ZeroOr(lo, hi, means) => check_zero_or_range(field, value, lo, hi, means),
            Range::Depends(bounds, _) => {
                let (lo, hi) = bounds(section);
                check_range(field, value, lo, hi)
            }
        }
    }

    /// The range in the words of the docs table.
    pub fn text(&self) -> String {
        match *self {
            Range::Any => String::new(),
            Range::Within(lo, hi) => format!("{} .. {}", number(lo), number(hi)),
            Range::ZeroOr(lo, hi, means) => {
                format!("0 ({means}) or {} .. {}", number(lo), number(hi))
            }
            Range::Depends(_, rule) => rule.to_string(),
        }
    }
}

/// What a declared key's value is to the generic code: a number to range-check and to
/// convert, and its text in the docs table.
pub trait KeyValue {
    /// The value as a number, for the range check (None: not a number, or absent).
    fn number(&self) -> Option<f64> {
        None
    }
    /// Whether the value is absent (an unset `Option`): not printed by `check`.
    fn is_absent(&self) -> bool {
        false
    }
    /// The value as the docs table prints a default.
    fn text(&self) -> String;
}

impl KeyValue for f64 {
    fn number(&self) -> Option<f64> {
        Some(*self)
    }
    fn text(&self) -> String {
        number(*self)
    }
}

impl KeyValue for u32 {
    fn number(&self) -> Option<f64> {
        Some(*self as f64)
    }
    fn text(&self) -> String {
        self.to_string()
    }
}

impl KeyValue for bool {
    fn text(&self) -> String {
        self.to_string()
    }
}

impl KeyValue for String {
    fn text(&self) -> String {
        format!("\"{self}\"")
    }
}

impl<T: KeyValue> KeyValue for Option<T> {
    fn number(&self) -> Option<f64> {
        self.as_ref().and_then(T::number)
    }
    fn is_absent(&self) -> bool {
        self.is_none()
    }
    fn text(&self) -> String {
        self.as_ref().map_or("none".to_string(), T::text)
    }
}

/// An enumeration key: its text is its name in the file.
macro_rules! key_value_by_name {
    ($($t:ty),*) => {$(
        impl crate::config::keys::KeyValue for $t {
            fn text(&self) -> String {
                toml::Value::try_from(self)
                    .ok()
                    .and_then(|v| v.as_str().map(|s| format!("\"{s}\"")))
                    .unwrap_or_default()
            }
        }
    )*};
}
pub(crate) use key_value_by_name;

/// A value in SI units from the key's value in its display unit (numbers and `Option`s).
pub trait ToSi {
    fn to_si(self, unit: DisplayUnit) -> Self;
}

impl ToSi for f64 {
    fn to_si(self, unit: DisplayUnit) -> Self {
        unit.to_si(self)
    }
}

impl ToSi for Option<f64> {
    fn to_si(self, unit: DisplayUnit) -> Self {
        self.map(|v| unit.to_si(v))
    }
}

/// One row of the docs table: a declared key as the user reads it.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyDoc {
    /// The section as written in the file, `[housing]` or `[[grooves]]`.
    pub section: &'static str,
    pub key: &'static str,
    /// How an absent key is read: "default", "required" or "optional".
    pub kind: &'static str,
    /// The unit of the value in the file (`-`: a number without unit, or not a number).
    pub unit: &'static str,
    /// The default in the file's units, `required`, or what an absent optional key means.
    pub default: String,
    /// The allowed range in words (empty: any value of the key's type).
    pub range: String,
    /// The meaning, from the declaration's doc comment.
    pub doc: String,
}

/// A declared key that is also a Real parameter of GearPump.fmu (in SI units).
pub struct FmuKey {
    pub vr: u32,
    /// The FMU variable's name (`gap.tip`).
    pub name: &'static str,
    /// The pump file's `section.key` it sets.
    pub key: String,
    /// SI unit of the variable, and the display unit (the file's unit) if any.
    pub unit: &'static str,
    pub display_unit: Option<&'static str>,
    pub description: String,
    /// The value \[SI\] in a definition, and how to write it.
    pub get: fn(&PumpDefinition) -> f64,
    pub set: fn(&mut PumpDefinition, f64),
}

/// The key table of `docs/pump-file.md`: one row per declared key, the section named on its
/// first key.
pub fn keys_markdown(keys: &[KeyDoc]) -> String {
    let cell = |s: &str| s.replace('|', "\\|");
    let mut out = String::from(
        "| section | key | unit | default | allowed | meaning |\n|---|---|---|---|---|---|\n",
    );
    let mut section = "";
    for k in keys {
        let shown = if k.section == section { "" } else { k.section };
        section = k.section;
        let section_cell = if shown.is_empty() {
            "| |".to_string()
        } else {
            format!("| `{shown}` |")
        };
        out += &format!(
            "{section_cell} `{}` | {} | {} | {} | {} |\n",
            k.key,
            cell(k.unit),
            cell(&k.default),
            cell(&k.range),
            cell(&k.doc)
        );
    }
    out
}

/// A doc comment (the lines of `///`) as one line of text.
pub fn doc_line(doc: &str) -> String {
    doc.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
}

/// Declare a section of the pump file (see the module documentation for a key's form):
///
/// ```text
/// pump_section! {
///     /// `[housing]`: ...
///     section Housing in "[housing]" at housing, si HousingSi, impl Default {
///         /// ...
///         tip_gap_um: f64 [default = 20.0], unit UM => tip_gap, range ...;
///     }
/// }
/// ```
///
/// `at housing` is the field of `PumpDefinition` holding the section and the name of the
/// module the declaration expands into (its items are re-exported); `si HousingSi` names
/// the SI view (with `derived { name: type = expr; }` for SI quantities computed from the
/// converted keys, which the expressions name by their SI names); `impl Default` gives the
/// section an `impl Default` of the declared defaults (a section without required keys).
macro_rules! pump_section {
    (
        $(#[doc = $sdoc:literal])*
        section $Section:ident in $written:literal at $path:ident
        $(, si $Si:ident $(derived { $(
            $(#[doc = $ddoc:literal])* $dname:ident : $dty:ty = $dexpr:expr;
        )* })?)?
        $(, impl $Default:ident)?
        {
            $(
                $(#[doc = $doc:literal])*
                $field:ident : $ty:ty [$kind:ident $(= $default:expr)?]
                $(, unit $unit:ident => $si_field:ident)?
                $(, in $unit_text:literal)?
                $(, range $range:expr)?
                $(, fmu $vr:literal $fmu_name:literal)?
                ;
            )*
        }
    ) => {
        pub use $path::$Section;

        mod $path {
            #[allow(unused_imports)]
            use super::*;

            $(#[doc = $sdoc])*
            #[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
            #[serde(from = "File")]
            pub struct $Section {
                $(
                    $(#[doc = $doc])*
                    #[serde(skip_serializing_if = "crate::config::keys::KeyValue::is_absent")]
                    pub $field: $ty,
                )*
            }

            /// The section as the file holds it: a key with a default may be absent.
            #[derive(serde::Deserialize)]
            $(#[derive($Default)])?
            #[serde(deny_unknown_fields)]
            pub struct File {
                $( $field: crate::config::keys::file_type!($kind, $ty), )*
            }

            impl From<File> for $Section {
                fn from(file: File) -> Self {
                    Self {
                        $( $field: crate::config::keys::resolve!(
                            $kind, file.$field $(, $default)?
                        ), )*
                    }
                }
            }

            $(
                impl $Default for $Section {
                    fn default() -> Self {
                        File::default().into()
                    }
                }
            )?

            impl $Section {
                /// The section's name as written in the file.
                pub const WRITTEN: &'static str = $written;

                /// The declared keys, as the docs table lists them.
                pub fn keys() -> Vec<crate::config::keys::KeyDoc> {
                    vec![$(
                        crate::config::keys::KeyDoc {
                            section: $written,
                            key: stringify!($field),
                            kind: stringify!($kind),
                            unit: {
                                #[allow(unused_variables)]
                                let unit = "-";
                                $( let unit = $unit.name; )?
                                $( let unit = $unit_text; )?
                                unit
                            },
                            default: crate::config::keys::default_text!(
                                $kind, $ty $(, $default)?
                            ),
                            range: {
                                #[allow(unused_variables)]
                                let range = crate::config::keys::Range::<$Section>::Any;
                                $( let range: crate::config::keys::Range<$Section> = $range; )?
                                range.text()
                            },
                            doc: crate::config::keys::doc_line(concat!($($doc, "\n"),*)),
                        },
                    )*]
                }

                /// Check every declared key against its range; `at` names the section in
                /// the messages (`housing`, `grooves[1]`).
                pub(crate) fn check_keys(&self, at: &str) -> Result<(), crate::error::ConfigError> {
                    #[allow(unused_imports)]
                    use crate::config::keys::KeyValue;
                    $($(
                        let range: crate::config::keys::Range<$Section> = $range;
                        if let Some(v) = self.$field.number() {
                            range.check(&format!("{at}.{}", stringify!($field)), v, self)?;
                        }
                    )?)*
                    let _ = at;
                    Ok(())
                }

                /// The keys of the section that are parameters of GearPump.fmu.
                pub fn fmu_keys() -> Vec<crate::config::keys::FmuKey> {
                    #[allow(unused_mut)]
                    let mut keys = Vec::new();
                    $(
                        crate::config::keys::fmu_key!(
                            keys; $path $field; [$($doc)*]; [$($unit)?]; [$($unit_text)?];
                            [$($vr $fmu_name)?]
                        );
                    )*
                    keys
                }
            }
        }

        crate::config::keys::si_view! {
            [$($Si)?] $Section $written;
            derived { $($($( [$($ddoc)*] $dname : $dty = $dexpr; )*)?)? }
            $( $field ($ty) [$($si_field $unit)?]; )*
        }
    };
}
pub(crate) use pump_section;

/// One key's FMU parameter, when it is declared with `fmu`.
macro_rules! fmu_key {
    ($keys:ident; $path:ident $field:ident; [$($doc:literal)*]; $u:tt; $t:tt; []) => {};
    (
        $keys:ident; $path:ident $field:ident; [$($doc:literal)*];
        [$($unit:ident)?]; [$($unit_text:literal)?]; [$vr:literal $name:literal]
    ) => {
        #[allow(unused_variables)]
        let (unit, display_unit): (&'static str, Option<&'static str>) = ("1", None);
        $( let (unit, display_unit) = ($unit.si, Some($unit.name)); )?
        $( let (unit, display_unit) = ($unit_text, None); )?
        $keys.push(crate::config::keys::FmuKey {
            vr: $vr,
            name: $name,
            key: format!("{}.{}", stringify!($path), stringify!($field)),
            unit,
            display_unit,
            description: crate::config::keys::doc_line(concat!($($doc, "\n"),*))
                .trim_end_matches('.')
                .to_string(),
            get: |d| {
                let v = d.$path.$field;
                $( let v = $unit.to_si(v); )?
                v
            },
            set: |d, v| {
                $( let v = $unit.from_si(v); )?
                d.$path.$field = v;
            },
        });
    };
}
pub(crate) use fmu_key;

/// The SI view of a section: one field per key with a display unit, and the derived ones.
macro_rules! si_view {
    ([] $($rest:tt)*) => {};
    (
        [$Si:ident] $Section:ident $written:literal;
        derived { $( [$($ddoc:literal)*] $dname:ident : $dty:ty = $dexpr:expr; )* }
        $( $field:ident ($ty:ty) [$($si_field:ident $unit:ident)?]; )*
    ) => {
        #[doc = concat!("`", $written, "` in SI units: each key with a unit, converted.")]
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct $Si {
            $($(
                #[doc = concat!("`", stringify!($field), "` in SI units.")]
                pub $si_field: $ty,
            )?)*
            $( $(#[doc = $ddoc])* pub $dname: $dty, )*
        }

        impl $Section {
            /// The section's unit-carrying keys in SI units.
            pub fn si(&self) -> $Si {
                #[allow(unused_imports)]
                use crate::config::keys::ToSi;
                $($( let $si_field = self.$field.to_si($unit); )?)*
                $( let $dname: $dty = $dexpr; )*
                $Si { $($($si_field,)?)* $($dname,)* }
            }
        }
    };
}
pub(crate) use si_view;

/// The type of a key in the file form: a key with a default may be absent.
macro_rules! file_type {
    (default, $ty:ty) => { Option<$ty> };
    (required, $ty:ty) => { $ty };
    (optional, $ty:ty) => { $ty };
}
pub(crate) use file_type;

/// A key's value from the file form.
macro_rules! resolve {
    (default, $v:expr, $default:expr) => {
        $v.unwrap_or_else(|| $default)
    };
    (required, $v:expr) => {
        $v
    };
    (optional, $v:expr, $meaning:expr) => {
        $v
    };
}
pub(crate) use resolve;

/// A key's default as the docs table prints it.
macro_rules! default_text {
    (default, $ty:ty, $default:expr) => {{
        let d: $ty = $default;
        crate::config::keys::KeyValue::text(&d)
    }};
    (required, $ty:ty) => {
        "required".to_string()
    };
    (optional, $ty:ty, $meaning:expr) => {
        $meaning.to_string()
    };
}
pub(crate) use default_text;
