//! The `dependencies` of the outputs in both FMI versions' descriptions against the FMUs'
//! behaviour: after some steps each Float64/Real input is perturbed in turn (no step in
//! between), and every output that changes must be declared to depend on that input. Every
//! output carries the attribute (without it a master must assume every output depends on
//! every input, and finds an algebraic loop in every coupling of the pump and the line), and
//! FMI 2.0 and FMI 3.0 declare the same dependencies (one declaration in the catalogue,
//! `gearpump::variables::direct_dependencies`).

mod common;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation as _, Common as _, Fmi3Model, GetSet};
use gearpump::fmi3::catalogue::{vr_of, Catalogue3, Type3};
use gearpump::fmu::{
    default_library, line_model_description, line_model_description3, package_line_fmu_as,
    package_pump_fmu_as, pump_model_description, pump_model_description3, FmiVersion,
};
use gearpump::variables::{line_model_info, pump_model_info, Causality, ModelInfo, VarType};
use gearpump::PumpDefinition;
use quick_xml::events::Event;
use std::collections::{BTreeMap, BTreeSet};

/// Output name -> the input names it declares, per output.
type Declared = BTreeMap<String, BTreeSet<String>>;

/// The (key, dependencies) attributes of the `element` elements of `ModelStructure`'s
/// outputs (FMI 2.0: `Unknown` under `Outputs`; FMI 3.0: `Output`); panics if an output has
/// no `dependencies` attribute.
fn attributes(xml: &str, fmi3: bool, key: &[u8]) -> Vec<(u32, Vec<u32>)> {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut in_outputs = false;
    let mut out = Vec::new();
    loop {
        match reader.read_event().unwrap() {
            Event::Start(e) if e.name().as_ref() == b"Outputs" => in_outputs = true,
            Event::End(e) if e.name().as_ref() == b"Outputs" => in_outputs = false,
            Event::Empty(e)
                if (fmi3 && e.name().as_ref() == b"Output")
                    || (!fmi3 && in_outputs && e.name().as_ref() == b"Unknown") =>
            {
                let attr = |k: &[u8]| {
                    e.attributes()
                        .map(|a| a.unwrap())
                        .find(|a| a.key.as_ref() == k)
                        .map(|a| String::from_utf8(a.value.to_vec()).unwrap())
                };
                let id: u32 = attr(key).unwrap().parse().unwrap();
                let deps = attr(b"dependencies")
                    .unwrap_or_else(|| panic!("output {id} has no dependencies attribute"));
                let deps = deps
                    .split_whitespace()
                    .map(|d| d.parse().unwrap())
                    .collect();
                out.push((id, deps));
            }
            Event::Eof => break,
            _ => {}
        }
    }
    out
}

/// FMI 2.0: indices (1-based) into the catalogue.
fn declared2(info: &ModelInfo, xml: &str) -> Declared {
    let name = |i: u32| info.variables[i as usize - 1].name.clone();
    attributes(xml, false, b"index")
        .into_iter()
        .map(|(o, deps)| (name(o), deps.into_iter().map(name).collect()))
        .collect()
}

/// FMI 3.0: value references of the FMI 3 catalogue (an array by its name).
fn declared3(cat: &Catalogue3, xml: &str) -> Declared {
    let name = |vr: u32| {
        cat.variables
            .iter()
            .find(|v| v.vr == vr)
            .unwrap()
            .name
            .clone()
    };
    attributes(xml, true, b"valueReference")
        .into_iter()
        .map(|(o, deps)| (name(o), deps.into_iter().map(name).collect()))
        .collect()
}

/// (output, input) names whose output changes when the input is perturbed, measured
/// through FMI 2.0 after 20 steps of 1e-4 s with the Booleans `booleans` set.
fn measured2(
    info: &ModelInfo,
    imp: &Fmi2Import,
    booleans: &[(u32, bool)],
) -> BTreeSet<(String, String)> {
    let of = |c: Causality| -> Vec<&gearpump::variables::Variable> {
        info.variables
            .iter()
            .filter(|v| v.causality == c && v.ty == VarType::Real)
            .collect()
    };
    let (outputs, inputs) = (of(Causality::Output), of(Causality::Input));
    let out_vrs: Vec<u32> = outputs.iter().map(|v| v.vr).collect();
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
        let mut v = vec![0.0; out_vrs.len()];
        inst.get_real(&out_vrs, &mut v).ok().unwrap();
        v
    };
    let base = read(&mut inst);
    let mut pairs = BTreeSet::new();
    for input in &inputs {
        let mut x = [0.0];
        inst.get_real(&[input.vr], &mut x).ok().unwrap();
        inst.set_real(&[input.vr], &[x[0] * 1.1 + 1e-3])
            .ok()
            .unwrap();
        let now = read(&mut inst);
        for (k, (a, b)) in base.iter().zip(&now).enumerate() {
            if a.to_bits() != b.to_bits() {
                pairs.insert((outputs[k].name.clone(), input.name.clone()));
            }
        }
        inst.set_real(&[input.vr], &x).ok().unwrap();
    }
    pairs
}

/// The same measurement through FMI 3.0 (arrays read whole, named by the array).
fn measured3(
    cat: &Catalogue3,
    imp: &Fmi3Import,
    booleans: &[(u32, bool)],
) -> BTreeSet<(String, String)> {
    let of = |c: Causality| -> Vec<&gearpump::fmi3::catalogue::Variable3> {
        cat.variables
            .iter()
            .filter(|v| v.causality() == c && v.ty == Type3::Float64)
            .collect()
    };
    let (outputs, inputs) = (of(Causality::Output), of(Causality::Input));
    let mut inst = imp
        .instantiate_cs("dependencies3", false, false, false, false, &[])
        .unwrap();
    for &(vr, b) in booleans {
        inst.set_boolean(&[vr_of(VarType::Boolean, vr)], &[b])
            .unwrap();
    }
    inst.enter_initialization_mode(None, 0.0, None).unwrap();
    inst.exit_initialization_mode().unwrap();
    let (mut event, mut stop, mut early, mut reached) = (false, false, false, 0.0);
    for k in 0..20 {
        inst.do_step(
            k as f64 * 1e-4,
            1e-4,
            true,
            &mut event,
            &mut stop,
            &mut early,
            &mut reached,
        )
        .unwrap();
    }
    let read = |inst: &mut <Fmi3Import as Fmi3Model>::InstanceCS| -> Vec<Vec<f64>> {
        outputs
            .iter()
            .map(|v| {
                let mut x = vec![0.0; v.size()];
                inst.get_float64(&[v.vr], &mut x).unwrap();
                x
            })
            .collect()
    };
    let base = read(&mut inst);
    let mut pairs = BTreeSet::new();
    for input in &inputs {
        let mut x = [0.0];
        inst.get_float64(&[input.vr], &mut x).unwrap();
        inst.set_float64(&[input.vr], &[x[0] * 1.1 + 1e-3]).unwrap();
        let now = read(&mut inst);
        for (k, (a, b)) in base.iter().zip(&now).enumerate() {
            if a.iter().zip(b).any(|(p, q)| p.to_bits() != q.to_bits()) {
                pairs.insert((outputs[k].name.clone(), input.name.clone()));
            }
        }
        inst.set_float64(&[input.vr], &x).unwrap();
    }
    pairs
}

/// Every measured pair is declared; the number of pairs found.
fn check(
    model: &str,
    declared: &Declared,
    measured: &BTreeSet<(String, String)>,
    mode: &str,
) -> usize {
    for (o, i) in measured {
        assert!(
            declared[o].contains(i),
            "{model}: output {o} changes with input {i} ({mode}) but does not declare it"
        );
    }
    measured.len()
}

/// Both versions' declarations of a model agree (an FMI 3 array as its first element's).
fn agree(info: &ModelInfo, d2: &Declared, d3: &Declared) {
    let cat = Catalogue3::of(info);
    let outputs: Vec<_> = cat
        .variables
        .iter()
        .filter(|v| v.causality() == Causality::Output)
        .collect();
    assert_eq!(
        d3.len(),
        outputs.len(),
        "{}: every FMI 3 output is listed",
        info.model_name
    );
    for v in outputs {
        let from3: BTreeSet<&String> = d3[&v.name].iter().collect();
        let from2: BTreeSet<&String> = d2[&v.first.name].iter().collect();
        assert_eq!(
            from2, from3,
            "{}: output {} in FMI 2.0 and 3.0",
            info.model_name, v.name
        );
    }
}

#[test]
fn declared_output_dependencies_cover_every_direct_dependence_in_both_fmi_versions() {
    let pump = PumpDefinition::reference();
    let lib = default_library().expect("target/release/libgearpump.so (cargo test --release)");
    let dir = tempfile::tempdir().unwrap();
    let pump3 = package_pump_fmu_as(FmiVersion::Fmi3, &pump, &lib, dir.path()).unwrap();
    let line3 = package_line_fmu_as(FmiVersion::Fmi3, &lib, dir.path()).unwrap();
    let tlm = gearpump::variables::vr::OUTLET_TLM;
    let jacobi = gearpump::variables::line_vr::TLM_JACOBI;
    // (model, its FMI 2 and FMI 3 FMUs and descriptions, the Boolean modes, the pairs found)
    let cases = [
        (
            pump_model_info(&pump),
            common::pump_fmu().clone(),
            pump3,
            pump_model_description(&pump),
            pump_model_description3(&pump),
            tlm,
            0,
        ),
        (
            line_model_info(),
            common::line_fmu().clone(),
            line3,
            line_model_description(),
            line_model_description3(),
            jacobi,
            // With tlm.jacobi, pump.c and pump.Zc follow the flow set for the next step;
            // line.a_T and pump.Zc (rho a / A) follow fluid.T.
            4,
        ),
    ];
    for (info, fmu2, fmu3, xml2, xml3, flag, expected) in cases {
        let model = info.model_name;
        let cat = Catalogue3::of(&info);
        let (d2, d3) = (declared2(&info, &xml2), declared3(&cat, &xml3));
        let outputs = info
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .count();
        assert_eq!(d2.len(), outputs, "{model}: every FMI 2 output is listed");
        agree(&info, &d2, &d3);
        let imp2: Fmi2Import = fmi::import::from_path(&fmu2).unwrap();
        let imp3: Fmi3Import = fmi::import::from_path(&fmu3).unwrap();
        let (mut all2, mut all3) = (BTreeSet::new(), BTreeSet::new());
        for mode in [&[][..], &[(flag, true)][..]] {
            let m = format!("{mode:?}");
            let (p2, p3) = (measured2(&info, &imp2, mode), measured3(&cat, &imp3, mode));
            check(model, &d2, &p2, &format!("FMI 2.0, {m}"));
            check(model, &d3, &p3, &format!("FMI 3.0, {m}"));
            all2.extend(p2);
            all3.extend(p3);
        }
        // Nothing is declared that no perturbation shows (in either mode).
        let pairs = |d: &Declared| -> BTreeSet<(String, String)> {
            d.iter()
                .flat_map(|(o, ins)| ins.iter().map(|i| (o.clone(), i.clone())))
                .collect()
        };
        assert_eq!(pairs(&d2), all2, "{model}: declared and measured, FMI 2.0");
        assert_eq!(pairs(&d3), all3, "{model}: declared and measured, FMI 3.0");
        assert_eq!(all2.len(), expected, "{model}: pairs measured");
    }
}
