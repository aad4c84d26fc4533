//! The modelDescription.xml writer (quick-xml).
//!
//! The description is generated from the variable table ([`crate::variables`]): unit
//! definitions with display units, structured names, explicit variability on every
//! variable, `ModelStructure` with every output under `Outputs` (with its direct
//! dependencies on inputs, [`direct_dependencies`]) and, since all outputs are
//! `initial="calculated"`, under `InitialUnknowns` too (FMI 2.0 section 2.2.8), and a
//! `DefaultExperiment`. No generation date is written, so the output is reproducible and
//! `modelDescription/GearPump.xml` and `modelDescription/DeliveryLine.xml` can be compared
//! byte for byte with it.
#![forbid(unsafe_code)]

use crate::config::PumpDefinition;
use crate::variables::{
    direct_dependencies, line_model_info, pump_model_info, Causality, ModelInfo, Start,
    LOG_CATEGORIES, UNITS,
};
use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;
use std::io::Cursor;

pub(super) fn fmt_real(x: f64) -> String {
    // Shortest representation that reads back to the same double.
    format!("{x:?}")
}

/// The modelDescription.xml of a model.
pub fn model_description_xml(info: &ModelInfo) -> String {
    write_description(info).expect("writing XML into memory cannot fail")
}

/// A writer with the XML declaration written, and the attributes of `fmiModelDescription`
/// that both standards write: the version, the model's name, its GUID under `token` (FMI
/// 2.0 `guid`, FMI 3.0 `instantiationToken`), description, version, tool and naming.
pub(super) fn started(
    info: &ModelInfo,
    fmi_version: &'static str,
    token: &'static str,
) -> std::io::Result<(XmlWriter, Vec<(&'static str, String)>)> {
    let mut w = Writer::new_with_indent(Cursor::new(Vec::new()), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let root = vec![
        ("fmiVersion", fmi_version.to_string()),
        ("modelName", info.model_name.to_string()),
        (token, info.guid.clone()),
        ("description", info.description.clone()),
        ("version", info.version.to_string()),
        ("generationTool", format!("gearpump {}", info.version)),
        ("variableNamingConvention", "structured".to_string()),
    ];
    Ok((w, root))
}

fn write_description(info: &ModelInfo) -> std::io::Result<String> {
    let (mut w, mut root) = started(info, "2.0", "guid")?;
    root.push(("numberOfEventIndicators", "0".to_string()));
    w.create_element("fmiModelDescription")
        .with_attributes(root.iter().map(|(k, v)| (*k, v.as_str())))
        .write_inner_content(|w| {
            w.create_element("CoSimulation")
                .with_attributes([
                    ("modelIdentifier", info.model_identifier),
                    ("needsExecutionTool", "false"),
                    ("canHandleVariableCommunicationStepSize", "true"),
                    ("canInterpolateInputs", "false"),
                    ("maxOutputDerivativeOrder", "0"),
                    ("canRunAsynchronuously", "false"),
                    ("canBeInstantiatedOnlyOncePerProcess", "false"),
                    ("canNotUseMemoryManagementFunctions", "true"),
                    ("canGetAndSetFMUstate", "true"),
                    ("canSerializeFMUstate", "true"),
                    ("providesDirectionalDerivative", "false"),
                ])
                .write_empty()?;
            let used: Vec<&str> = info.variables.iter().filter_map(|v| v.unit).collect();
            write_units(w, &used, false)?;
            write_log_categories(w, "fmi2")?;
            write_default_experiment(w, info)?;
            w.create_element("ModelVariables")
                .write_inner_content(|w| {
                    for v in &info.variables {
                        let vr = v.vr.to_string();
                        let mut attrs: Vec<(&str, String)> = vec![
                            ("name", v.name.clone()),
                            ("valueReference", vr),
                            ("description", v.description.clone()),
                            ("causality", v.causality.xml_name().into()),
                            ("variability", v.variability.xml_name().into()),
                        ];
                        if let Some(i) = v.initial {
                            attrs.push(("initial", i.xml_name().into()));
                        }
                        w.create_element("ScalarVariable")
                            .with_attributes(attrs.iter().map(|(k, v)| (*k, v.as_str())))
                            .write_inner_content(|w| {
                                let mut a: Vec<(&str, String)> = Vec::new();
                                if let Some(u) = v.unit {
                                    a.push(("unit", u.into()));
                                }
                                if let Some(d) = v.display_unit {
                                    a.push(("displayUnit", d.into()));
                                }
                                match &v.start {
                                    Some(Start::Real(x)) => a.push(("start", fmt_real(*x))),
                                    Some(Start::Integer(x)) => a.push(("start", x.to_string())),
                                    Some(Start::Boolean(x)) => a.push(("start", x.to_string())),
                                    Some(Start::String(x)) => a.push(("start", x.clone())),
                                    None => {}
                                }
                                w.create_element(v.ty.xml_name())
                                    .with_attributes(a.iter().map(|(k, v)| (*k, v.as_str())))
                                    .write_empty()?;
                                Ok(())
                            })?;
                    }
                    Ok(())
                })?;
            let indices = |keep: &dyn Fn(Causality) -> bool| -> Vec<String> {
                info.variables
                    .iter()
                    .enumerate()
                    .filter(|(_, v)| keep(v.causality))
                    .map(|(i, _)| (i + 1).to_string())
                    .collect()
            };
            let outputs: Vec<(String, String)> = info
                .variables
                .iter()
                .enumerate()
                .filter(|(_, v)| v.causality == Causality::Output)
                .map(|(i, v)| ((i + 1).to_string(), output_dependencies(info, &v.name)))
                .collect();
            // FMI 2.0 section 2.2.8: the initial unknowns of Co-Simulation are the outputs
            // (all initial="calculated" here) and the calculated parameters.
            let initial_unknowns =
                indices(&|c| c == Causality::Output || c == Causality::CalculatedParameter);
            w.create_element("ModelStructure")
                .write_inner_content(|w| {
                    w.create_element("Outputs").write_inner_content(|w| {
                        for (i, dependencies) in &outputs {
                            w.create_element("Unknown")
                                .with_attribute(("index", i.as_str()))
                                .with_attribute(("dependencies", dependencies.as_str()))
                                .write_empty()?;
                        }
                        Ok(())
                    })?;
                    // Initial unknowns without `dependencies`: their values at
                    // initialisation depend on the inputs and parameters set before it.
                    w.create_element("InitialUnknowns")
                        .write_inner_content(|w| {
                            for i in &initial_unknowns {
                                w.create_element("Unknown")
                                    .with_attribute(("index", i.as_str()))
                                    .write_empty()?;
                            }
                            Ok(())
                        })?;
                    Ok(())
                })?;
            Ok(())
        })?;
    let mut text = String::from_utf8(w.into_inner().into_inner()).expect("quick-xml writes UTF-8");
    text.push('\n');
    Ok(text)
}

/// The `dependencies` attribute of an output: the indices of the inputs it depends on
/// directly ("" where it depends on none).
fn output_dependencies(info: &ModelInfo, output: &str) -> String {
    direct_dependencies(info, output)
        .into_iter()
        .map(|input| {
            let i = info
                .variables
                .iter()
                .position(|v| std::ptr::eq(v, input))
                .expect("an input of the model");
            (i + 1).to_string()
        })
        .collect::<Vec<_>>()
        .join(" ")
}

pub(super) type XmlWriter = Writer<Cursor<Vec<u8>>>;

/// `<UnitDefinitions>` with the units of [`UNITS`] named in `used` (the same element in
/// FMI 2.0 and 3.0).
///
/// With `no_base_with_a_or_k` a unit with an exponent of `A` or `K` is written without its
/// `<BaseUnit>` (which the standard makes optional): the FMI 3.0 schema of `fmi-schema`
/// 0.8 (the Rust importer) spells those two attributes `a` and `k` and refuses the
/// standard's `A` and `K`, so `<BaseUnit K="1"/>` would make the FMU unreadable to it.
pub(super) fn write_units(
    w: &mut XmlWriter,
    used: &[&str],
    no_base_with_a_or_k: bool,
) -> std::io::Result<()> {
    w.create_element("UnitDefinitions")
        .write_inner_content(|w| {
            for u in UNITS.iter().filter(|u| used.contains(&u.name)) {
                w.create_element("Unit")
                    .with_attribute(("name", u.name))
                    .write_inner_content(|w| {
                        let exps: Vec<(&str, String)> = u
                            .base
                            .iter()
                            .filter(|(_, e)| *e != 0)
                            .map(|(n, e)| (*n, e.to_string()))
                            .collect();
                        let a_or_k = exps.iter().any(|(n, _)| *n == "A" || *n == "K");
                        if !(no_base_with_a_or_k && a_or_k) {
                            w.create_element("BaseUnit")
                                .with_attributes(exps.iter().map(|(n, e)| (*n, e.as_str())))
                                .write_empty()?;
                        }
                        for (name, factor, offset) in u.display {
                            let (f, o) = (fmt_real(*factor), fmt_real(*offset));
                            let mut e = w
                                .create_element("DisplayUnit")
                                .with_attributes([("name", *name), ("factor", f.as_str())]);
                            if *offset != 0.0 {
                                e = e.with_attribute(("offset", o.as_str()));
                            }
                            e.write_empty()?;
                        }
                        Ok(())
                    })?;
            }
            Ok(())
        })?;
    Ok(())
}

/// `<LogCategories>` of [`LOG_CATEGORIES`], whose descriptions name the statuses of FMI
/// 2.0 (`fmi2Warning`); `prefix` is the standard's prefix of the status names.
pub(super) fn write_log_categories(w: &mut XmlWriter, prefix: &str) -> std::io::Result<()> {
    w.create_element("LogCategories").write_inner_content(|w| {
        for (name, description) in LOG_CATEGORIES {
            let description = description.replace("fmi2", prefix);
            w.create_element("Category")
                .with_attributes([("name", *name), ("description", description.as_str())])
                .write_empty()?;
        }
        Ok(())
    })?;
    Ok(())
}

pub(super) fn write_default_experiment(w: &mut XmlWriter, info: &ModelInfo) -> std::io::Result<()> {
    let (start, stop, tol, step) = info.default_experiment;
    let (start, stop, tol, step) = (
        fmt_real(start),
        fmt_real(stop),
        fmt_real(tol),
        fmt_real(step),
    );
    w.create_element("DefaultExperiment")
        .with_attributes([
            ("startTime", start.as_str()),
            ("stopTime", stop.as_str()),
            ("tolerance", tol.as_str()),
            ("stepSize", step.as_str()),
        ])
        .write_empty()?;
    Ok(())
}

/// The description of the GearPump FMU for a pump definition.
pub fn pump_model_description(pump: &PumpDefinition) -> String {
    model_description_xml(&pump_model_info(pump))
}

/// Where the committed description of the reference pump lives (relative to the crate).
pub const COMMITTED_DESCRIPTION: &str = "modelDescription/GearPump.xml";

/// The description of the DeliveryLine FMU.
pub fn line_model_description() -> String {
    model_description_xml(&line_model_info())
}

/// Where the committed description of the line lives (relative to the crate).
pub const COMMITTED_LINE_DESCRIPTION: &str = "modelDescription/DeliveryLine.xml";
