//! The one table of FMU variables: value reference, name, type, causality, variability,
//! initial, start, unit and description. The FFI layer (`fmi2`) resolves value references
//! through it and checks who may set what when; the modelDescription writer (`fmu`) prints
//! it. Nothing else declares a variable.
//!
//! Parameters ([`PUMP_PARAMETERS`], [`LINE_PARAMETERS`]) carry how they are read from and
//! written to the definition; outputs ([`pump_outputs`]) carry how they are read from the
//! model ([`PumpView`]) and how they are reported ([`Report`]): the FMU's getters,
//! `gearpump simulate`'s summary, `--json` and `map.csv`, the sweep's columns and the runs
//! of the packaged FMU all read them from there.
//!
//! The GearPump table is built from the packaged pump definition: the chamber-pressure
//! arrays `pG[1..z]`, `pN[1..z]` are sized by its tooth count `z`, and the parameters' start
//! values are the definition's values in SI units. The GUID is a UUID v5 of the model name,
//! the crate version and this whole table, so a description and a binary agree exactly
//! when their GUIDs do.
#![forbid(unsafe_code)]

mod dependencies;
mod guid;
mod line;
mod markdown;
mod output_values;
mod pump;
mod pump_outputs;
mod pump_view;
mod report;
mod reported;
mod units;

pub use dependencies::direct_dependencies;
pub use line::*;
pub use markdown::variables_markdown;
pub use output_values::*;
pub use pump::*;
pub use pump_outputs::pump_outputs;
pub use pump_view::*;
pub use report::*;
pub use reported::*;
pub use units::*;

/// FMI 2.0 base types of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
}

impl VarType {
    pub fn xml_name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

impl Causality {
    pub fn xml_name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::Independent => "independent",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

impl Variability {
    pub fn xml_name(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

impl Initial {
    pub fn xml_name(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

/// A start value, of the variable's type.
#[derive(Debug, Clone, PartialEq)]
pub enum Start {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

/// One FMU variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub vr: u32,
    pub name: String,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    /// `None` = the attribute is left out (the default of FMI 2.0 Table 1 applies; inputs
    /// must not carry it).
    pub initial: Option<Initial>,
    pub start: Option<Start>,
    /// Name of a unit of [`UNITS`] (Real only).
    pub unit: Option<&'static str>,
    pub display_unit: Option<&'static str>,
    pub description: String,
}

/// Model-level facts printed into the description and checked at instantiation.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelInfo {
    pub model_name: &'static str,
    pub model_identifier: &'static str,
    pub description: String,
    pub version: &'static str,
    pub variables: Vec<Variable>,
    /// (start, stop, tolerance, step) of the DefaultExperiment.
    pub default_experiment: (f64, f64, f64, f64),
    pub guid: String,
    /// Position in `variables` by (type, value reference), built with the table.
    index: VrIndex,
}

/// Positions in a variable list by (type slot, value reference), built once from the list:
/// a get or set resolves each of its value references at every call, so the lookup is a
/// load from a table indexed by the value reference (value references of this crate are
/// small and dense), not a search. A key beyond [`VrIndex::DENSE`] (none of this crate's)
/// is kept in a sorted list and found by bisection.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct VrIndex {
    /// Per type slot, position + 1 by value reference (0: none).
    dense: Vec<Vec<u32>>,
    /// (slot, value reference, position) of the keys beyond `DENSE`, sorted.
    sparse: Vec<(usize, u32, usize)>,
}

impl VrIndex {
    /// Largest value reference held in the dense table.
    pub const DENSE: u32 = 1 << 16;

    /// From (type slot, value reference, position) triples; a repeated key keeps its first
    /// position.
    pub fn new(entries: impl IntoIterator<Item = (usize, u32, usize)>) -> Self {
        let mut index = VrIndex::default();
        for (slot, vr, position) in entries {
            if vr <= Self::DENSE {
                if index.dense.len() <= slot {
                    index.dense.resize(slot + 1, Vec::new());
                }
                let table = &mut index.dense[slot];
                if table.len() <= vr as usize {
                    table.resize(vr as usize + 1, 0);
                }
                if table[vr as usize] == 0 {
                    table[vr as usize] = position as u32 + 1;
                }
            } else if index.get(slot, vr).is_none() {
                index.sparse.push((slot, vr, position));
                index.sparse.sort_unstable();
            }
        }
        index
    }

    /// The position of (`slot`, `vr`).
    #[inline]
    pub fn get(&self, slot: usize, vr: u32) -> Option<usize> {
        if vr <= Self::DENSE {
            let p = *self.dense.get(slot)?.get(vr as usize)?;
            (p != 0).then(|| p as usize - 1)
        } else {
            self.sparse
                .binary_search_by(|&(s, v, _)| (s, v).cmp(&(slot, vr)))
                .ok()
                .map(|i| self.sparse[i].2)
        }
    }
}

impl VarType {
    /// The slot of the type in a [`VrIndex`].
    pub fn slot(self) -> usize {
        match self {
            VarType::Real => 0,
            VarType::Integer => 1,
            VarType::Boolean => 2,
            VarType::String => 3,
        }
    }
}

/// Log categories, named as FMI 2.0 section 2.2.4 recommends.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logEvents",
        "Instantiation, parameters applied, tables built, revolutions",
    ),
    ("logStatusWarning", "Calls that returned fmi2Warning"),
    (
        "logStatusDiscard",
        "Calls that returned fmi2Discard (a step the solver could not complete)",
    ),
    (
        "logStatusError",
        "Calls that returned fmi2Error (refused calls, invalid values)",
    ),
    (
        "logStatusFatal",
        "Calls that returned fmi2Fatal (internal errors)",
    ),
    ("logAll", "Every message"),
];

impl ModelInfo {
    /// The model's facts and its variable table, indexed by value reference.
    pub fn new(
        model_name: &'static str,
        model_identifier: &'static str,
        description: String,
        version: &'static str,
        variables: Vec<Variable>,
        default_experiment: (f64, f64, f64, f64),
        guid: String,
    ) -> Self {
        let index = VrIndex::new(
            variables
                .iter()
                .enumerate()
                .map(|(i, v)| (v.ty.slot(), v.vr, i)),
        );
        Self {
            model_name,
            model_identifier,
            description,
            version,
            variables,
            default_experiment,
            guid,
            index,
        }
    }

    /// The variable of type `ty` with value reference `vr`.
    #[inline]
    pub fn find(&self, ty: VarType, vr: u32) -> Option<&Variable> {
        self.index.get(ty.slot(), vr).map(|i| &self.variables[i])
    }
}

/// A Real variable with the `initial` attribute its causality takes (FMI 2.0 Table 1).
fn real(
    vr: u32,
    name: impl Into<String>,
    causality: Causality,
    variability: Variability,
    unit: &'static str,
    description: impl Into<String>,
) -> Variable {
    let initial = match causality {
        Causality::Output => Some(Initial::Calculated),
        Causality::Parameter => Some(Initial::Exact),
        _ => None,
    };
    Variable {
        vr,
        name: name.into(),
        ty: VarType::Real,
        causality,
        variability,
        initial,
        start: None,
        unit: Some(unit),
        display_unit: None,
        description: description.into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::PumpDefinition;
    use crate::line::LineParams;
    use crate::model::ModelParameters;
    use std::collections::HashSet;

    #[test]
    fn value_references_and_names_are_unique() {
        let info = pump_model_info(&PumpDefinition::reference());
        check_table(&info);
        check_table(&line_model_info());
        assert_eq!(
            info.variables
                .iter()
                .filter(|v| v.name.starts_with("pG["))
                .count(),
            12
        );
    }

    fn check_table(info: &ModelInfo) {
        let mut refs = HashSet::new();
        let mut names = HashSet::new();
        for v in &info.variables {
            assert!(
                refs.insert((v.ty, v.vr)),
                "duplicate value reference {:?} {}",
                v.ty,
                v.vr
            );
            assert!(names.insert(v.name.clone()), "duplicate name {}", v.name);
            if let Some(u) = v.unit {
                assert!(
                    UNITS.iter().any(|d| d.name == u),
                    "unit {u} of {} undefined",
                    v.name
                );
            }
            if let Some(d) = v.display_unit {
                let unit = UNITS.iter().find(|x| Some(x.name) == v.unit).unwrap();
                assert!(
                    unit.display.iter().any(|x| x.0 == d),
                    "display unit {d} of {}",
                    v.name
                );
            }
        }
    }

    /// The index finds what a search of the list finds, for every variable and for value
    /// references next to them that are not in the table; keys beyond the dense table too.
    #[test]
    fn the_index_finds_what_a_search_finds() {
        for info in [
            pump_model_info(&PumpDefinition::reference()),
            line_model_info(),
        ] {
            let top = info.variables.iter().map(|v| v.vr).max().unwrap();
            for ty in [
                VarType::Real,
                VarType::Integer,
                VarType::Boolean,
                VarType::String,
            ] {
                for vr in 0..top + 3 {
                    let searched = info.variables.iter().find(|v| v.ty == ty && v.vr == vr);
                    assert_eq!(info.find(ty, vr), searched, "{ty:?} {vr}");
                }
                assert_eq!(info.find(ty, u32::MAX), None);
            }
        }
        let far = VrIndex::DENSE + 7;
        let index = VrIndex::new([(0, 3, 0), (1, far, 1), (0, far, 2), (0, 3, 3)]);
        assert_eq!(index.get(0, 3), Some(0));
        assert_eq!(index.get(1, far), Some(1));
        assert_eq!(index.get(0, far), Some(2));
        assert_eq!(index.get(2, far), None);
        assert_eq!(index.get(1, 3), None);
        assert_eq!(index.get(7, 3), None);
    }

    #[test]
    fn line_parameters_round_trip_and_defaults_are_the_start_values() {
        let mut l = LineParams::default();
        let info = line_model_info();
        for p in LINE_PARAMETERS {
            let start = info.find(VarType::Real, p.vr).unwrap().start.clone();
            assert_eq!(start, Some(Start::Real((p.get)(&l))), "{}", p.name);
            let v = (p.get)(&l) * 0.75;
            (p.set)(&mut l, v);
            assert_eq!((p.get)(&l), v, "{}", p.name);
        }
        assert_eq!(info.guid, line_model_info().guid);
        assert_ne!(
            info.guid,
            pump_model_info(&PumpDefinition::reference()).guid
        );
    }

    #[test]
    fn parameters_round_trip_through_the_definition() {
        let mut pump = PumpDefinition::reference();
        let mut mp = ModelParameters::default();
        for p in PUMP_PARAMETERS {
            let v = (p.get)(&pump, &mp) * 1.25;
            (p.set)(&mut pump, &mut mp, v);
            let back = (p.get)(&pump, &mp);
            assert!(
                (back - v).abs() <= 1e-12 * v.abs(),
                "{}: {back} != {v}",
                p.name
            );
        }
    }

    #[test]
    fn guid_follows_the_table() {
        let a = pump_model_info(&PumpDefinition::reference());
        let b = pump_model_info(&PumpDefinition::reference());
        assert_eq!(a.guid, b.guid);
        let mut other = PumpDefinition::reference();
        other.fluid.viscosity_pa_s *= 2.0;
        assert_ne!(a.guid, pump_model_info(&other).guid);
    }
}
