//! The FMI 3.0 modelDescription.xml writer (quick-xml), from the same variable catalogue as
//! the FMI 2.0 one through its FMI 3 view ([`crate::fmi3::catalogue`]): `Float64`, `UInt64`,
//! `Boolean` and `String` variables, the chamber pressures as arrays with a `<Dimension>`,
//! the independent variable `time`, units with display units (through one `Float64Type` of
//! `TypeDefinitions` per unit and display unit, which every importer reads; the `fmi`
//! crate's FMI 3 schema knows no `unit` attribute on a variable), and `ModelStructure` with
//! every output under `Output` (with the inputs it depends on directly,
//! [`direct_dependencies`]) and, all outputs being `initial="calculated"`, under
//! `InitialUnknown` too (FMI 3.0 section 2.4.8). No generation date: the output is
//! reproducible, and `modelDescription/GearPump-fmi3.xml` and
//! `modelDescription/DeliveryLine-fmi3.xml` are compared byte for byte with it.
#![forbid(unsafe_code)]

use super::description::{started, write_default_experiment, write_log_categories, write_units};
use crate::config::PumpDefinition;
use crate::fmi3::catalogue::{start_text, Catalogue3, Variable3};
use crate::variables::{
    direct_dependencies, line_model_info, pump_model_info, Causality, ModelInfo, Start,
};

/// The FMI 3.0 modelDescription.xml of a model.
pub fn model_description3_xml(info: &ModelInfo) -> String {
    write_description(info).expect("writing XML into memory cannot fail")
}

fn attributes(v: &Variable3) -> Vec<(&'static str, String)> {
    let f = &v.first;
    let mut a: Vec<(&'static str, String)> = vec![
        ("name", v.name.clone()),
        ("valueReference", v.vr.to_string()),
        ("description", v.description.clone()),
        ("causality", f.causality.xml_name().into()),
        ("variability", f.variability.xml_name().into()),
    ];
    if let Some(i) = f.initial {
        a.push(("initial", i.xml_name().into()));
    }
    if let Some(t) = declared_type(v) {
        a.push(("declaredType", t));
    }
    // A String's start values are <Start> elements (below); the others an attribute, one
    // value per element of an array.
    match &f.start {
        Some(Start::String(_)) | None => {}
        Some(s) => a.push(("start", vec![start_text(s); v.size()].join(" "))),
    }
    a
}

/// The name of the `Float64Type` of a variable's unit and display unit.
fn declared_type(v: &Variable3) -> Option<String> {
    let unit = v.first.unit?;
    Some(match v.first.display_unit {
        Some(d) => format!("{unit} ({d})"),
        None => unit.to_string(),
    })
}

fn write_description(info: &ModelInfo) -> std::io::Result<String> {
    let catalogue = Catalogue3::of(info);
    let (mut w, root) = started(info, "3.0", "instantiationToken")?;
    w.create_element("fmiModelDescription")
        .with_attributes(root.iter().map(|(k, v)| (*k, v.as_str())))
        .write_inner_content(|w| {
            w.create_element("CoSimulation")
                .with_attributes([
                    ("modelIdentifier", info.model_identifier),
                    ("needsExecutionTool", "false"),
                    ("canBeInstantiatedOnlyOncePerProcess", "false"),
                    ("canGetAndSetFMUState", "true"),
                    ("canSerializeFMUState", "true"),
                    ("providesDirectionalDerivatives", "false"),
                    ("providesAdjointDerivatives", "false"),
                    ("providesPerElementDependencies", "false"),
                    ("canHandleVariableCommunicationStepSize", "true"),
                    ("maxOutputDerivativeOrder", "0"),
                    ("providesIntermediateUpdate", "false"),
                    ("mightReturnEarlyFromDoStep", "false"),
                    ("canReturnEarlyAfterIntermediateUpdate", "false"),
                    ("hasEventMode", "false"),
                    ("providesEvaluateDiscreteStates", "false"),
                ])
                .write_empty()?;
            let used: Vec<&str> = catalogue
                .variables
                .iter()
                .filter_map(|v| v.first.unit)
                .collect();
            write_units(w, &used, true)?;
            let mut types: Vec<(String, &str, Option<&str>)> = Vec::new();
            for v in &catalogue.variables {
                if let (Some(name), Some(unit)) = (declared_type(v), v.first.unit) {
                    if !types.iter().any(|(n, _, _)| *n == name) {
                        types.push((name, unit, v.first.display_unit));
                    }
                }
            }
            w.create_element("TypeDefinitions")
                .write_inner_content(|w| {
                    for (name, unit, display) in &types {
                        let mut e = w
                            .create_element("Float64Type")
                            .with_attributes([("name", name.as_str()), ("unit", *unit)]);
                        if let Some(d) = display {
                            e = e.with_attribute(("displayUnit", *d));
                        }
                        e.write_empty()?;
                    }
                    Ok(())
                })?;
            write_log_categories(w, "fmi3")?;
            write_default_experiment(w, info)?;
            w.create_element("ModelVariables")
                .write_inner_content(|w| {
                    for v in &catalogue.variables {
                        let a = attributes(v);
                        let e = w
                            .create_element(v.ty.xml_name())
                            .with_attributes(a.iter().map(|(k, v)| (*k, v.as_str())));
                        let string_start = match &v.first.start {
                            Some(Start::String(s)) => Some(s.clone()),
                            _ => None,
                        };
                        if v.dimension.is_none() && string_start.is_none() {
                            e.write_empty()?;
                            continue;
                        }
                        e.write_inner_content(|w| {
                            if let Some(s) = &string_start {
                                for _ in 0..v.size() {
                                    w.create_element("Start")
                                        .with_attribute(("value", s.as_str()))
                                        .write_empty()?;
                                }
                            }
                            if let Some(n) = v.dimension {
                                w.create_element("Dimension")
                                    .with_attribute(("start", n.to_string().as_str()))
                                    .write_empty()?;
                            }
                            Ok(())
                        })?;
                    }
                    Ok(())
                })?;
            let refs = |keep: &dyn Fn(Causality) -> bool| -> Vec<String> {
                catalogue
                    .variables
                    .iter()
                    .filter(|v| keep(v.causality()))
                    .map(|v| v.vr.to_string())
                    .collect()
            };
            // Each output with the FMI 3 value references of the inputs it depends on
            // directly (an array's, its first element's).
            let outputs: Vec<(String, String)> = catalogue
                .variables
                .iter()
                .filter(|v| v.causality() == Causality::Output)
                .map(|v| {
                    let inputs: Vec<String> = direct_dependencies(info, &v.first.name)
                        .into_iter()
                        .map(|input| {
                            let input = catalogue
                                .variables
                                .iter()
                                .find(|c| c.first.name == input.name)
                                .expect("an input of the catalogue");
                            input.vr.to_string()
                        })
                        .collect();
                    (v.vr.to_string(), inputs.join(" "))
                })
                .collect();
            // FMI 3.0 section 2.4.8: the initial unknowns of Co-Simulation are the outputs
            // with initial="calculated" (all of them here) and the calculated parameters.
            let initial_unknowns =
                refs(&|c| c == Causality::Output || c == Causality::CalculatedParameter);
            w.create_element("ModelStructure")
                .write_inner_content(|w| {
                    for (vr, dependencies) in &outputs {
                        w.create_element("Output")
                            .with_attributes([
                                ("valueReference", vr.as_str()),
                                ("dependencies", dependencies.as_str()),
                            ])
                            .write_empty()?;
                    }
                    for vr in &initial_unknowns {
                        w.create_element("InitialUnknown")
                            .with_attribute(("valueReference", vr.as_str()))
                            .write_empty()?;
                    }
                    Ok(())
                })?;
            Ok(())
        })?;
    let mut text = String::from_utf8(w.into_inner().into_inner()).expect("quick-xml writes UTF-8");
    text.push('\n');
    // The types are FMI 3.0's: the catalogue's Real/Integer names never reach this file.
    debug_assert!(!text.contains("<Real ") && !text.contains("<Integer "));
    Ok(text)
}

/// The FMI 3.0 description of the GearPump FMU for a pump definition.
pub fn pump_model_description3(pump: &PumpDefinition) -> String {
    model_description3_xml(&pump_model_info(pump))
}

/// The FMI 3.0 description of the DeliveryLine FMU.
pub fn line_model_description3() -> String {
    model_description3_xml(&line_model_info())
}

/// Where the committed FMI 3.0 descriptions live (relative to the crate).
pub const COMMITTED_DESCRIPTION3: &str = "modelDescription/GearPump-fmi3.xml";
pub const COMMITTED_LINE_DESCRIPTION3: &str = "modelDescription/DeliveryLine-fmi3.xml";
