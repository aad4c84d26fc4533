//! The FMI 3.0 view of the variable catalogue ([`crate::variables`]): the same variables,
//! typed and addressed as FMI 3.0 wants them. Nothing here declares a variable: a variable
//! added to the catalogue appears in the FMI 3 description and behind the FMI 3 functions
//! without a change here.
//!
//! * Types: Real is `Float64`, Boolean and String keep their names, and Integer is `UInt64`:
//!   every Integer of the catalogue is a count (revolutions, solver statistics, line
//!   reaches), which FMI 3.0 can type as unsigned.
//! * Arrays: the catalogue's structured elements `pG[1]`..`pG[z]` (same type, causality,
//!   variability and unit, consecutive value references) become one array variable `pG`
//!   with a `<Dimension start="z"/>`, addressed by the value reference of its first element.
//! * Value references: FMI 3.0 wants them unique over all types, FMI 2.0 per type, so the
//!   FMI 3 value reference is the catalogue's plus an offset per type ([`vr_of`]).
//! * `time` (value reference [`TIME_VR`]) is the independent variable FMI 3.0 requires.
#![forbid(unsafe_code)]

use crate::variables::{Causality, ModelInfo, Start, VarType, Variability, Variable, VrIndex};

/// The FMI 3.0 types the catalogue maps to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Type3 {
    Float64,
    UInt64,
    Boolean,
    String,
}

impl Type3 {
    pub fn of(ty: VarType) -> Type3 {
        match ty {
            VarType::Real => Type3::Float64,
            VarType::Integer => Type3::UInt64,
            VarType::Boolean => Type3::Boolean,
            VarType::String => Type3::String,
        }
    }

    /// The element name of the type in modelDescription.xml (and in `fmi3Get<Type>`).
    pub fn xml_name(self) -> &'static str {
        match self {
            Type3::Float64 => "Float64",
            Type3::UInt64 => "UInt64",
            Type3::Boolean => "Boolean",
            Type3::String => "String",
        }
    }
}

/// Value reference of the independent variable `time`.
pub const TIME_VR: u32 = 0;

/// Offset of the FMI 3 value references of each catalogue type: the catalogue's value
/// references of one type stay below it (checked by [`Catalogue3::of`]'s test).
pub const TYPE_OFFSET: u32 = 100_000;

/// The FMI 3 value reference of the catalogue variable (`ty`, `vr`).
pub const fn vr_of(ty: VarType, vr: u32) -> u32 {
    let k = match ty {
        VarType::Real => 0,
        VarType::Integer => 1,
        VarType::Boolean => 2,
        VarType::String => 3,
    };
    k * TYPE_OFFSET + vr
}

/// One FMI 3.0 variable: a scalar of the catalogue, an array of its elements, or `time`.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable3 {
    pub vr: u32,
    pub name: String,
    pub ty: Type3,
    /// The catalogue type of the elements (Real for `time`).
    pub catalogue_type: VarType,
    /// The catalogue value references of the elements, in order (one for a scalar, none
    /// for `time`, which the layer reads from the instance).
    pub elements: Vec<u32>,
    /// `Some(n)`: an array of `n` elements (`<Dimension start="n"/>`).
    pub dimension: Option<usize>,
    /// The first element: causality, variability, initial, start, unit, display unit.
    pub first: Variable,
    pub description: String,
}

impl Variable3 {
    /// Number of values a get or set of this variable reads or writes.
    pub fn size(&self) -> usize {
        self.dimension.unwrap_or(1)
    }

    pub fn causality(&self) -> Causality {
        self.first.causality
    }

    pub fn is_time(&self) -> bool {
        self.vr == TIME_VR
    }
}

/// The FMI 3.0 variables of a model, in catalogue order after `time`.
#[derive(Debug, Clone, PartialEq)]
pub struct Catalogue3 {
    pub variables: Vec<Variable3>,
    /// Position in `variables` by value reference (type slot vr / TYPE_OFFSET, then
    /// vr % TYPE_OFFSET), built with the list.
    index: VrIndex,
}

/// The key of an FMI 3 value reference in a [`VrIndex`].
fn key(vr: u32) -> (usize, u32) {
    ((vr / TYPE_OFFSET) as usize, vr % TYPE_OFFSET)
}

/// The array a structured element name `base[k]` belongs to, with `k` (1-based).
fn array_element(name: &str) -> Option<(&str, usize)> {
    let (base, rest) = name.split_once('[')?;
    let k = rest.strip_suffix(']')?.parse().ok()?;
    Some((base, k))
}

impl Catalogue3 {
    pub fn of(info: &ModelInfo) -> Catalogue3 {
        let mut variables = vec![time_variable()];
        let mut i = 0;
        let all = &info.variables;
        while i < all.len() {
            let v = &all[i];
            let Some((base, 1)) = array_element(&v.name) else {
                variables.push(scalar(v));
                i += 1;
                continue;
            };
            // The run of elements base[1], base[2], ... with consecutive value references
            // and the attributes of the first.
            let mut n = 1;
            while let Some(next) = all.get(i + n) {
                let same = array_element(&next.name) == Some((base, n + 1))
                    && next.vr == v.vr + n as u32
                    && next.ty == v.ty
                    && next.causality == v.causality
                    && next.variability == v.variability
                    && next.unit == v.unit
                    && next.display_unit == v.display_unit
                    && next.start == v.start;
                if !same {
                    break;
                }
                n += 1;
            }
            variables.push(Variable3 {
                vr: vr_of(v.ty, v.vr),
                name: base.to_string(),
                ty: Type3::of(v.ty),
                catalogue_type: v.ty,
                elements: (v.vr..v.vr + n as u32).collect(),
                dimension: Some(n),
                first: v.clone(),
                description: format!(
                    "{} (element k of the array, k = 1..{n})",
                    v.description.replacen(" 1 ", " k ", 1)
                ),
            });
            i += n;
        }
        let index = VrIndex::new(variables.iter().enumerate().map(|(i, v)| {
            let (slot, vr) = key(v.vr);
            (slot, vr, i)
        }));
        Catalogue3 { variables, index }
    }

    /// The variable of FMI 3 value reference `vr`.
    #[inline]
    pub fn find(&self, vr: u32) -> Option<&Variable3> {
        let (slot, vr) = key(vr);
        self.index.get(slot, vr).map(|i| &self.variables[i])
    }
}

fn scalar(v: &Variable) -> Variable3 {
    Variable3 {
        vr: vr_of(v.ty, v.vr),
        name: v.name.clone(),
        ty: Type3::of(v.ty),
        catalogue_type: v.ty,
        elements: vec![v.vr],
        dimension: None,
        first: v.clone(),
        description: v.description.clone(),
    }
}

fn time_variable() -> Variable3 {
    let first = Variable {
        vr: TIME_VR,
        name: "time".into(),
        ty: VarType::Real,
        causality: Causality::Independent,
        variability: Variability::Continuous,
        initial: None,
        start: None,
        unit: Some("s"),
        display_unit: None,
        description: "Simulation time".into(),
    };
    Variable3 {
        vr: TIME_VR,
        name: first.name.clone(),
        ty: Type3::Float64,
        catalogue_type: VarType::Real,
        elements: Vec::new(),
        dimension: None,
        description: first.description.clone(),
        first,
    }
}

/// The start value of a variable as modelDescription.xml prints it (FMI 3.0: Booleans
/// `true`/`false`, reals in their shortest round-trip form).
pub fn start_text(start: &Start) -> String {
    match start {
        Start::Real(x) => format!("{x:?}"),
        Start::Integer(x) => x.to_string(),
        Start::Boolean(x) => x.to_string(),
        Start::String(x) => x.clone(),
    }
}

/// The variable table of docs/fmi3.md: one row per FMI 3 variable.
pub fn markdown(catalogue: &Catalogue3) -> String {
    use std::fmt::Write as _;
    let mut text = String::from(
        "| name | type | valueReference | causality | variability | unit (display) | start | description |\n|---|---|---|---|---|---|---|---|\n",
    );
    for v in &catalogue.variables {
        let f = &v.first;
        let name = match v.dimension {
            Some(n) => format!("{}[{n}]", v.name),
            None => v.name.clone(),
        };
        let unit = match (f.unit, f.display_unit) {
            (Some(u), Some(d)) => format!("{u} ({d})"),
            (Some(u), None) => u.to_string(),
            _ => String::new(),
        };
        let start = match &f.start {
            Some(Start::String(x)) if x.is_empty() => "\"\"".to_string(),
            Some(s) => start_text(s),
            None => String::new(),
        };
        let _ = writeln!(
            text,
            "| `{name}` | {} | {} | {} | {} | {unit} | {start} | {} |",
            v.ty.xml_name(),
            v.vr,
            f.causality.xml_name(),
            f.variability.xml_name(),
            v.description.replace('|', "\\|")
        );
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::{line_model_info, pump_model_info};
    use crate::PumpDefinition;
    use std::collections::BTreeSet;

    #[test]
    fn every_catalogue_variable_is_in_the_fmi3_view_once_with_unique_value_references() {
        for info in [
            pump_model_info(&PumpDefinition::reference()),
            line_model_info(),
        ] {
            for v in &info.variables {
                assert!(
                    v.vr < TYPE_OFFSET,
                    "`{}`: vr {} >= {TYPE_OFFSET}",
                    v.name,
                    v.vr
                );
            }
            let view = Catalogue3::of(&info);
            let elements: Vec<(VarType, u32)> = view
                .variables
                .iter()
                .flat_map(|v| v.elements.iter().map(|e| (v.catalogue_type, *e)))
                .collect();
            let catalogue: Vec<(VarType, u32)> =
                info.variables.iter().map(|v| (v.ty, v.vr)).collect();
            assert_eq!(elements, catalogue, "{}", info.model_name);
            let vrs: BTreeSet<u32> = view.variables.iter().map(|v| v.vr).collect();
            assert_eq!(vrs.len(), view.variables.len(), "{}", info.model_name);
            // The index finds what a search finds, the value references of the view and
            // their neighbours that are none.
            let top = info.variables.iter().map(|v| v.vr).max().unwrap();
            for base in (0..4).map(|k| k * TYPE_OFFSET) {
                for vr in base..base + top + 3 {
                    let searched = view.variables.iter().find(|v| v.vr == vr);
                    assert_eq!(view.find(vr), searched, "{} {vr}", info.model_name);
                }
            }
            assert_eq!(view.find(u32::MAX), None);
            assert_eq!(
                view.variables
                    .iter()
                    .filter(|v| v.first.causality == Causality::Independent)
                    .count(),
                1
            );
        }
    }

    #[test]
    fn the_chamber_pressures_are_two_arrays_of_z_elements() {
        let pump = PumpDefinition::reference();
        let z = pump.gears.teeth as usize;
        let view = Catalogue3::of(&pump_model_info(&pump));
        for (name, vr0) in [
            ("pG", crate::variables::vr::PG0),
            ("pN", crate::variables::vr::PN0),
        ] {
            let a = view.variables.iter().find(|v| v.name == name).unwrap();
            assert_eq!(a.dimension, Some(z));
            assert_eq!(a.vr, vr0);
            assert_eq!(a.elements, (vr0..vr0 + z as u32).collect::<Vec<_>>());
            assert_eq!(a.ty, Type3::Float64);
        }
        assert!(!view.variables.iter().any(|v| v.name.contains('[')));
    }

    /// Integer is mapped to UInt64 because every Integer of the catalogue is a count: a new
    /// Integer variable must be one too (or get its own FMI 3 type here).
    #[test]
    fn every_integer_of_the_catalogue_is_a_count() {
        let counts = [
            "revolutions",
            "micromotion.iterations",
            "solver.steps",
            "solver.rhs_evaluations",
            "solver.jacobian_evaluations",
            "solver.error_test_failures",
            "line.reaches",
        ];
        for info in [
            pump_model_info(&PumpDefinition::reference()),
            line_model_info(),
        ] {
            for v in info.variables.iter().filter(|v| v.ty == VarType::Integer) {
                assert!(
                    counts.contains(&v.name.as_str()),
                    "`{}` is an Integer that is not a known count: decide its FMI 3 type in fmi3::catalogue",
                    v.name
                );
                if let Some(Start::Integer(s)) = v.start {
                    assert!(s >= 0);
                }
            }
        }
    }
}
