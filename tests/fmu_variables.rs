//! Issue 14: after initialisation every variable of the table answers its get call, in
//! both FMUs (the table, the getters and the output catalogue cannot drift apart). The
//! oracle: inputs and parameters read back their start values of the table; outputs are
//! finite.
mod common;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{Common, InstanceCS};
use fmi::traits::FmiImport;
use gearpump::variables::{line_model_info, pump_model_info, Causality, ModelInfo, Start, VarType};
use gearpump::PumpDefinition;

fn initialised(import: &Fmi2Import, name: &str) -> InstanceCS {
    let mut inst = import.instantiate_cs(name, false, false).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    inst
}

/// Get every variable of `info` one by one; returns how many were read.
fn every_variable_answers(inst: &mut InstanceCS, info: &ModelInfo) -> usize {
    for v in &info.variables {
        let start_kept = matches!(v.causality, Causality::Input | Causality::Parameter);
        match v.ty {
            VarType::Real => {
                let mut x = [f64::NAN];
                inst.get_real(&[v.vr], &mut x)
                    .unwrap_or_else(|e| panic!("fmi2GetReal of `{}`: {e}", v.name));
                assert!(x[0].is_finite(), "`{}` = {}", v.name, x[0]);
                if let (true, Some(Start::Real(s))) = (start_kept, &v.start) {
                    assert_eq!(x[0], *s, "`{}` reads back its start value", v.name);
                }
            }
            VarType::Integer => {
                let mut x = [i32::MIN];
                inst.get_integer(&[v.vr], &mut x)
                    .unwrap_or_else(|e| panic!("fmi2GetInteger of `{}`: {e}", v.name));
                assert!(x[0] >= 0, "`{}` = {}", v.name, x[0]);
                if let (true, Some(Start::Integer(s))) = (start_kept, &v.start) {
                    assert_eq!(x[0], *s, "`{}` reads back its start value", v.name);
                }
            }
            VarType::Boolean => {
                let mut x = [-1];
                inst.get_boolean(&[v.vr], &mut x)
                    .unwrap_or_else(|e| panic!("fmi2GetBoolean of `{}`: {e}", v.name));
                assert!(x[0] == 0 || x[0] == 1, "`{}` = {}", v.name, x[0]);
                if let (true, Some(Start::Boolean(s))) = (start_kept, &v.start) {
                    assert_eq!(x[0] != 0, *s, "`{}` reads back its start value", v.name);
                }
            }
            VarType::String => {
                let mut x = [std::ffi::CString::default()];
                inst.get_string(&[v.vr], &mut x)
                    .unwrap_or_else(|e| panic!("fmi2GetString of `{}`: {e}", v.name));
                if let (true, Some(Start::String(s))) = (start_kept, &v.start) {
                    assert_eq!(x[0].to_str().unwrap(), s, "`{}`", v.name);
                }
            }
        }
    }
    info.variables.len()
}

#[test]
fn every_gear_pump_variable_answers_its_get_after_initialisation() {
    let import: Fmi2Import = fmi::import::from_path(common::pump_fmu()).unwrap();
    let mut inst = initialised(&import, "every-pump-variable");
    let info = pump_model_info(&PumpDefinition::reference());
    // Every variable the packaged archive's own modelDescription.xml declares was read
    // (the values themselves are compared with the in-process model in fmu_ffi.rs and
    // fmu_mechanics.rs).
    assert_eq!(
        every_variable_answers(&mut inst, &info),
        declared(&import),
        "the table and the archive's description disagree"
    );
}

/// Number of ScalarVariables in the imported archive's modelDescription.xml.
fn declared(import: &Fmi2Import) -> usize {
    import.model_description().model_variables.variables.len()
}

#[test]
fn every_delivery_line_variable_answers_its_get_after_initialisation() {
    let import: Fmi2Import = fmi::import::from_path(common::line_fmu()).unwrap();
    let mut inst = initialised(&import, "every-line-variable");
    assert_eq!(
        every_variable_answers(&mut inst, &line_model_info()),
        declared(&import)
    );
}
