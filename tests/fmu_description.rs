//! The committed modelDescription/GearPump.xml and modelDescription/DeliveryLine.xml are
//! what the code generates (for the reference pump), and they are valid FMI 2.0
//! descriptions for an importer (parsed by fmi-schema, as the `fmi` crate does). Regenerate
//! them with `gearpump fmu --description modelDescription/GearPump.xml
//! --line-description modelDescription/DeliveryLine.xml`.

use gearpump::fmu::{
    line_model_description, pump_model_description, COMMITTED_DESCRIPTION,
    COMMITTED_LINE_DESCRIPTION,
};
use gearpump::variables::{line_model_info, pump_model_info, Causality};
use gearpump::PumpDefinition;
use std::str::FromStr;

#[test]
fn committed_description_is_what_the_code_generates() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(COMMITTED_DESCRIPTION);
    let committed = std::fs::read_to_string(&path).unwrap();
    let generated = pump_model_description(&PumpDefinition::reference());
    assert!(
        committed == generated,
        "{} differs from the generated description: regenerate it with \
         `gearpump fmu --description {COMMITTED_DESCRIPTION}`",
        path.display()
    );
}

#[test]
fn description_parses_as_fmi2_with_the_table_and_model_structure() {
    let pump = PumpDefinition::reference();
    let info = pump_model_info(&pump);
    let xml = pump_model_description(&pump);
    let md = fmi::fmi2::schema::Fmi2ModelDescription::from_str(&xml).unwrap();
    assert_eq!(md.guid, info.guid);
    assert_eq!(md.fmi_version, "2.0");
    let vars = &md.model_variables.variables;
    assert_eq!(vars.len(), info.variables.len());
    let outputs: Vec<usize> = info
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, _)| i + 1)
        .collect();
    // The only outputs that follow the tooth count are the chamber arrays pG[1..z] and
    // pN[1..z]: 2 (12 - 9) more outputs at z = 12 than at z = 9 (the total itself is the
    // catalogue's, not a fact to copy here).
    let mut nine = pump.clone();
    nine.gears.teeth = 9;
    let count = |info: &gearpump::variables::ModelInfo| {
        info.variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .count()
    };
    assert_eq!(outputs.len() - count(&pump_model_info(&nine)), 2 * (12 - 9));
    let listed: Vec<usize> = md
        .model_structure
        .outputs
        .unknowns
        .iter()
        .map(|u| u.index as usize)
        .collect();
    assert_eq!(listed, outputs);
    let initial: Vec<usize> = md
        .model_structure
        .initial_unknowns
        .unknowns
        .iter()
        .map(|u| u.index as usize)
        .collect();
    assert_eq!(initial, outputs);
}

#[test]
fn chamber_arrays_follow_the_packaged_tooth_count() {
    let mut pump = PumpDefinition::reference();
    pump.gears.teeth = 9;
    let info = pump_model_info(&pump);
    let names: Vec<&str> = info
        .variables
        .iter()
        .map(|v| v.name.as_str())
        .filter(|n| n.starts_with("pN["))
        .collect();
    assert_eq!(names.len(), 9);
    assert_eq!(names[8], "pN[9]");
    assert_ne!(
        info.guid,
        pump_model_info(&PumpDefinition::reference()).guid
    );
}

#[test]
fn committed_line_description_is_what_the_code_generates() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(COMMITTED_LINE_DESCRIPTION);
    let committed = std::fs::read_to_string(&path).unwrap();
    assert!(
        committed == line_model_description(),
        "{} differs from the generated description: regenerate it with \
         `gearpump fmu --line-description {COMMITTED_LINE_DESCRIPTION}`",
        path.display()
    );
}

#[test]
fn line_description_parses_with_outputs_and_calculated_parameters_as_initial_unknowns() {
    let info = line_model_info();
    let md = fmi::fmi2::schema::Fmi2ModelDescription::from_str(&line_model_description()).unwrap();
    assert_eq!(md.guid, info.guid);
    assert_eq!(md.model_variables.variables.len(), info.variables.len());
    let index_of = |name: &str| 1 + info.variables.iter().position(|v| v.name == name).unwrap();
    let outputs: Vec<usize> = md
        .model_structure
        .outputs
        .unknowns
        .iter()
        .map(|u| u.index as usize)
        .collect();
    let expected: Vec<usize> = [
        "pump.p",
        "tap.p",
        "orifice.Q",
        "pump.c",
        "pump.Zc",
        "line.a_T",
    ]
    .iter()
    .map(|n| index_of(n))
    .collect();
    assert_eq!(outputs, expected);
    let initial: Vec<usize> = md
        .model_structure
        .initial_unknowns
        .unknowns
        .iter()
        .map(|u| u.index as usize)
        .collect();
    let mut with_calculated = expected.clone();
    with_calculated.extend([index_of("line.a"), index_of("line.dt")]);
    assert_eq!(initial, with_calculated);
    assert!(info
        .variables
        .iter()
        .filter(|v| v.causality == Causality::CalculatedParameter)
        .all(|v| v.name.starts_with("line.")));
}
