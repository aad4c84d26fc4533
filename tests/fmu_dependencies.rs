//! The `dependencies` of `ModelStructure/Outputs` against the FMUs' behaviour: after some
//! steps each Real input is perturbed in turn (no step in between), and every output that
//! changes must be declared to depend on that input. Every output carries the attribute
//! (without it a master must assume every output depends on every input, and finds an
//! algebraic loop in every coupling of the pump and the line).

mod common;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::FmiStatus;
use gearpump::fmu::{line_model_description, pump_model_description};
use gearpump::variables::{line_model_info, pump_model_info, Causality, ModelInfo, VarType};
use gearpump::PumpDefinition;
use quick_xml::events::Event;
use std::collections::{BTreeMap, BTreeSet};

/// Output index -> declared input indices, from the `Outputs` of a description; panics if
/// an output has no `dependencies` attribute.
fn declared(xml: &str) -> BTreeMap<usize, BTreeSet<usize>> {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut in_outputs = false;
    let mut out = BTreeMap::new();
    loop {
        match reader.read_event().unwrap() {
            Event::Start(e) if e.name().as_ref() == b"Outputs" => in_outputs = true,
            Event::End(e) if e.name().as_ref() == b"Outputs" => in_outputs = false,
            Event::Empty(e) if in_outputs && e.name().as_ref() == b"Unknown" => {
                let attr = |k: &[u8]| {
                    e.attributes()
                        .map(|a| a.unwrap())
                        .find(|a| a.key.as_ref() == k)
                        .map(|a| String::from_utf8(a.value.to_vec()).unwrap())
                };
                let index: usize = attr(b"index").unwrap().parse().unwrap();
                let deps = attr(b"dependencies")
                    .unwrap_or_else(|| panic!("output {index} has no dependencies attribute"));
                let deps = deps
                    .split_whitespace()
                    .map(|d| d.parse().unwrap())
                    .collect();
                out.insert(index, deps);
            }
            Event::Eof => break,
            _ => {}
        }
    }
    out
}

/// (output index, input index) pairs whose output changes when the input is perturbed.
fn measured(
    info: &ModelInfo,
    imp: &Fmi2Import,
    booleans: &[(u32, bool)],
) -> BTreeSet<(usize, usize)> {
    let index = |vr: u32, c: Causality| {
        1 + info
            .variables
            .iter()
            .position(|v| v.vr == vr && v.causality == c && v.ty == VarType::Real)
            .unwrap()
    };
    let outputs: Vec<u32> = info
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output && v.ty == VarType::Real)
        .map(|v| v.vr)
        .collect();
    let inputs: Vec<u32> = info
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Input && v.ty == VarType::Real)
        .map(|v| v.vr)
        .collect();
    let mut inst: InstanceCS = imp.instantiate_cs("dependencies", false, false).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    for &(vr, b) in booleans {
        inst.set_boolean(&[vr], &[b as i32]).ok().unwrap();
    }
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    for k in 0..20 {
        inst.do_step(k as f64 * 1e-4, 1e-4, true).unwrap();
    }
    let read = |inst: &mut InstanceCS| {
        let mut v = vec![0.0; outputs.len()];
        inst.get_real(&outputs, &mut v).ok().unwrap();
        v
    };
    let base = read(&mut inst);
    let mut pairs = BTreeSet::new();
    for &i in &inputs {
        let mut x = [0.0];
        inst.get_real(&[i], &mut x).ok().unwrap();
        inst.set_real(&[i], &[x[0] * 1.1 + 1e-3]).ok().unwrap();
        let now = read(&mut inst);
        for (k, (a, b)) in base.iter().zip(&now).enumerate() {
            if a.to_bits() != b.to_bits() {
                pairs.insert((
                    index(outputs[k], Causality::Output),
                    index(i, Causality::Input),
                ));
            }
        }
        inst.set_real(&[i], &x).ok().unwrap();
    }
    pairs
}

fn check(info: &ModelInfo, xml: &str, imp: &Fmi2Import, modes: &[&[(u32, bool)]]) -> usize {
    let declared = declared(xml);
    let outputs = info
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .count();
    assert_eq!(declared.len(), outputs, "every output is listed");
    let mut found = 0;
    for mode in modes {
        for (o, i) in measured(info, imp, mode) {
            found += 1;
            assert!(
                declared[&o].contains(&i),
                "{}: output {} changes with input {} (mode {mode:?}) but does not declare it",
                info.model_name,
                info.variables[o - 1].name,
                info.variables[i - 1].name
            );
        }
    }
    found
}

#[test]
fn declared_output_dependencies_cover_every_direct_dependence() {
    let pump = PumpDefinition::reference();
    let imp = fmi::import::from_path(common::pump_fmu()).unwrap();
    let tlm = gearpump::variables::vr::OUTLET_TLM;
    let found = check(
        &pump_model_info(&pump),
        &pump_model_description(&pump),
        &imp,
        &[&[], &[(tlm, true)]],
    );
    assert_eq!(found, 0, "GearPump: no output depends directly on an input");

    let imp = fmi::import::from_path(common::line_fmu()).unwrap();
    let jacobi = gearpump::variables::line_vr::TLM_JACOBI;
    let found = check(
        &line_model_info(),
        &line_model_description(),
        &imp,
        &[&[], &[(jacobi, true)]],
    );
    // With tlm.jacobi, pump.c and pump.Zc follow the flow set for the next step.
    assert_eq!(found, 2, "DeliveryLine: pump.c and pump.Zc on pump.Q");
}
