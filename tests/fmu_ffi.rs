//! The packaged GearPump.fmu loaded like a master loads it: through the `fmi` crate (which
//! unzips it, parses modelDescription.xml and dlopens binaries/linux64/GearPump.so) and,
//! for calls no well-behaved master makes (null pointers, wrong GUID, Model Exchange),
//! through the raw fmi-sys binding of the same shared library. Log messages come back
//! through the importer's logger callback (fmi-sys's C logger, forwarded to the `log`
//! crate) and are captured per instance name.

mod common;

use common::log_capture::{assert_logged, capture_logs};
use common::pump_fmu as fmu_path;
use fmi::fmi2::binding as b;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::Fmi2Error;
use fmi::traits::{FmiImport, FmiStatus};
use gearpump::geometry::build_tables;
use gearpump::model::{Inputs, ModelParameters, PumpModel};
use gearpump::variables::{pump_model_info, vr, PUMP_PARAMETERS};
use gearpump::PumpDefinition;
use std::ffi::CString;
use std::sync::Arc;

const H: f64 = 1e-4;

fn rig() -> Inputs {
    Inputs {
        p_inlet: 1.12e5,
        p_outlet: 200e5,
        omega: 1500.0 * std::f64::consts::TAU / 60.0,
    }
}

fn import() -> Fmi2Import {
    fmi::import::from_path(fmu_path()).unwrap()
}

// ---- helpers -----------------------------------------------------------------------------

fn start(import: &Fmi2Import, name: &str) -> InstanceCS {
    common::started(import, name, rig())
}

fn observed() -> Vec<u32> {
    let mut v = vec![
        vr::OUTLET_Q,
        vr::INLET_Q,
        vr::OUTLET_Q_AVG,
        vr::OUTLET_V,
        vr::SHAFT_TAU,
        vr::SHAFT_PHI,
    ];
    v.extend((0..12).map(|k| vr::PG0 + k));
    v.extend((0..12).map(|k| vr::PN0 + k));
    v
}

/// Step `n` times by H from `t0`, returning the observed values after each step.
fn run(inst: &mut InstanceCS, t0: f64, n: usize) -> (f64, Vec<Vec<f64>>) {
    let vrs = observed();
    let mut t = t0;
    let mut rows = Vec::new();
    for _ in 0..n {
        inst.do_step(t, H, true).unwrap();
        t += H;
        let mut v = vec![0.0; vrs.len()];
        inst.get_real(&vrs, &mut v).unwrap();
        rows.push(v);
    }
    (t, rows)
}

// ---- tests -------------------------------------------------------------------------------

/// The FMU is a thin layer: at the reference operating point its outputs are those of
/// `PumpModel` run directly on the same tables, to the last bit (same code, same inputs,
/// same communication times).
#[test]
fn co_simulation_agrees_with_the_model_run_directly() {
    let imp = import();
    let mut inst = start(&imp, "agree");
    let (_, rows) = run(&mut inst, 0.0, 100);

    let pump = PumpDefinition::reference();
    let parameters = ModelParameters::default();
    let tables = Arc::new(build_tables(&pump, parameters.table_step).unwrap());
    let mut model = PumpModel::with_tables(&pump, tables, parameters, rig()).unwrap();
    let mut t = 0.0;
    for (k, row) in rows.iter().enumerate() {
        t += H;
        model.set_inputs(rig()).unwrap();
        let o = *model.step_to(t).unwrap();
        let p = model.chamber_pressures();
        let mut expected = vec![
            o.delivery_flow,
            o.suction_flow,
            o.delivery_flow_avg,
            o.delivered_volume,
            o.torque,
            o.shaft_angle,
        ];
        expected.extend(p);
        assert_eq!(row, &expected, "step {k}");
    }
    // And the flow is the pump's: over these three tooth periods the displaced volume less
    // compression, Couette flow and the drain at the rows' chamber pressures (the balance
    // of tests/common, which hydraulics_reference.rs checks at periodic steady state;
    // measured -0.73 %, the start transient and the mesh exchange the balance leaves out).
    let i = rig();
    let gaps = common::Gaps::of(&pump);
    let drain = rows.iter().map(|r| gaps.at(&r[6..30]).1).sum::<f64>() / rows.len() as f64;
    let (eta, ..) = common::balance(
        &pump,
        model.tables(),
        &gaps,
        i.omega,
        i.p_inlet,
        i.p_outlet,
        drain,
    );
    let q_balance = eta * model.displacement() * i.omega / std::f64::consts::TAU;
    let q_mean: f64 = rows.iter().map(|r| r[2]).sum::<f64>() / rows.len() as f64;
    eprintln!("first 3 tooth periods: mean flow {q_mean} against the balance {q_balance}");
    assert!(
        (q_mean / q_balance - 1.0).abs() < 0.015,
        "{q_mean} vs {q_balance}"
    );
}

#[test]
fn two_instances_in_parallel_threads_give_identical_results() {
    let path = fmu_path().clone();
    let handles: Vec<_> = (0..2)
        .map(|i| {
            let path = path.clone();
            std::thread::spawn(move || {
                let imp: Fmi2Import = fmi::import::from_path(&path).unwrap();
                let mut inst = start(&imp, &format!("parallel{i}"));
                run(&mut inst, 0.0, 60).1
            })
        })
        .collect();
    let results: Vec<_> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    assert_eq!(results[0], results[1]);
    // Two instances of one import (one shared library) as well.
    let imp = import();
    let mut a = start(&imp, "shared-a");
    let mut b = start(&imp, "shared-b");
    let ra = run(&mut a, 0.0, 30).1;
    let rb = run(&mut b, 0.0, 30).1;
    assert_eq!(ra, rb);
    assert_eq!(ra[..], results[0][..30]);
}

#[test]
fn fmu_state_rolls_back_bit_for_bit_and_serialized_state_restores_in_a_fresh_instance() {
    let imp = import();
    let mut inst = start(&imp, "state");
    let (t1, _) = run(&mut inst, 0.0, 40);
    let saved = inst.get_fmu_state().unwrap();
    let (t2, first) = run(&mut inst, t1, 30);
    inst.set_fmu_state(&saved).ok().unwrap();
    let (t2b, again) = run(&mut inst, t1, 30);
    assert_eq!(t2, t2b);
    assert_eq!(first, again, "continuation after fmi2SetFMUstate");

    // Through bytes: the original instance and a fresh one continue identically from them.
    let bytes = inst.serialize_fmu_state(&saved).unwrap();
    let mut fresh = start(&imp, "state-fresh");
    run(&mut fresh, 0.0, 3); // elsewhere in time: the state must bring it back to t1
    let state = fresh.deserialize_fmu_state(&bytes).unwrap();
    fresh.set_fmu_state(&state).ok().unwrap();
    let (_, from_bytes_fresh) = run(&mut fresh, t1, 30);
    let state = inst.deserialize_fmu_state(&bytes).unwrap();
    inst.set_fmu_state(&state).ok().unwrap();
    let (_, from_bytes_original) = run(&mut inst, t1, 30);
    assert_eq!(from_bytes_fresh, from_bytes_original);

    // fmi2GetFMUstate on an existing state overwrites it: a state taken at t1, updated
    // 10 steps later, brings the run back to that later point. (PumpModel::save_state
    // rebuilds the solver from its checkpoint, so the run after a get is the run after the
    // matching set, not the run without the get: compared with `first` after the get.)
    inst.set_fmu_state(&saved).ok().unwrap();
    let moving = inst.get_fmu_state().unwrap();
    let (ta, prefix) = run(&mut inst, t1, 10);
    assert_eq!(prefix[..], first[..10]);
    inst.update_fmu_state(&moving).ok().unwrap();
    let (_, cont1) = run(&mut inst, ta, 5);
    inst.set_fmu_state(&moving).ok().unwrap();
    let (_, cont2) = run(&mut inst, ta, 5);
    assert_eq!(cont1, cont2);

    // Issue 15, defect 5: the state's bytes continue as the instance that took the state
    // did (outlet.Q was 0.00038430 there against 0.00038425 m3/s in a fresh instance after
    // 50 steps: the in-memory state kept the BDF history, the bytes restart at order one).
    assert_eq!(
        from_bytes_fresh, first,
        "fresh instance from bytes vs the original"
    );

    // The same when the state is serialized and the original goes on from its live state
    // (no fmi2SetFMUstate), and when a state is deserialized in the middle of a run: the
    // check of the bytes leaves the live run alone.
    let mut a = start(&imp, "state-a");
    let (t1, _) = run(&mut a, 0.0, 40);
    let taken = a.get_fmu_state().unwrap();
    let bytes = a.serialize_fmu_state(&taken).unwrap();
    let (_, head) = run(&mut a, t1, 10);
    let _ = a.deserialize_fmu_state(&bytes).unwrap();
    let (_, tail) = run(&mut a, t1 + 10.0 * H, 40);
    let mut b = start(&imp, "state-b");
    let state = b.deserialize_fmu_state(&bytes).unwrap();
    b.set_fmu_state(&state).ok().unwrap();
    let (_, fresh) = run(&mut b, t1, 50);
    assert_eq!(fresh[..10], head[..]);
    assert_eq!(fresh[10..], tail[..]);
}

/// `inputs.linear`: with constant inputs the run is the held one, bit for bit; after a drop
/// of the outlet pressure from 200 to 150 bar the two differ during the change and come
/// together once the inputs are constant again. Measured: chamber pressures 0.77 bar apart
/// at the end of the changing step, 0.015 bar 10 ms later; asserted below 0.15 bar (1e-3 of
/// the outlet pressure) and at least ten times closer than at the change.
#[test]
fn linear_inputs_match_held_inputs_when_constant_and_converge_after_a_change() {
    let imp = import();
    let mut runs = Vec::new();
    for linear in [false, true] {
        let name = format!("linear-{linear}");
        let mut inst = imp.instantiate_cs(&name, false, false).unwrap();
        inst.setup_experiment(None, 0.0, None).unwrap();
        let i = rig();
        inst.set_real(
            &[vr::INLET_P, vr::OUTLET_P, vr::SHAFT_W],
            &[i.p_inlet, i.p_outlet, i.omega],
        )
        .unwrap();
        inst.set_boolean(&[vr::INPUTS_LINEAR], &[linear as i32])
            .unwrap();
        inst.enter_initialization_mode().unwrap();
        inst.exit_initialization_mode().unwrap();
        let (t, before) = run(&mut inst, 0.0, 20);
        inst.set_real(&[vr::OUTLET_P], &[150e5]).unwrap();
        let (_, after) = run(&mut inst, t, 100);
        runs.push((before, after));
    }
    let (held, linear) = (&runs[0], &runs[1]);
    assert_eq!(held.0, linear.0);
    assert_ne!(held.1[0], linear.1[0]);
    let first = held.1[0][6..]
        .iter()
        .zip(&linear.1[0][6..])
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    let last = held.1[99][6..]
        .iter()
        .zip(&linear.1[99][6..])
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "held vs linear chamber pressures: {first:e} Pa after the change, {last:e} Pa 10 ms later"
    );
    assert!(last < 1e-3 * 150e5, "{last:e}");
    assert!(first > 10.0 * last, "{first:e} {last:e}");
}

/// Every wrong call gets its documented status and a log message, and no crash; a refused
/// call has no effect (the instance then steps normally).
#[test]
fn wrong_calls_get_the_documented_status_and_a_message() {
    capture_logs();
    let imp = import();
    let name = "wrong";
    let mut inst = imp.instantiate_cs(name, false, true).unwrap();
    let err = |r: Result<fmi::fmi2::Fmi2Res, Fmi2Error>| matches!(r, Err(Fmi2Error::Error));

    // Wrong state.
    assert!(err(inst.do_step(0.0, H, true)));
    assert_logged(name, &["fmi2DoStep", "not allowed in state Instantiated"]);
    assert!(err(inst.exit_initialization_mode()));
    assert_logged(name, &["fmi2ExitInitializationMode", "not allowed"]);
    let mut x = [0.0];
    assert!(err(inst.get_real(&[vr::OUTLET_Q], &mut x)));
    assert_logged(name, &["fmi2GetReal", "not allowed in state Instantiated"]);

    // Unknown value references, wrong causality.
    assert!(err(inst.set_real(&[9999], &[1.0])));
    assert_logged(name, &["unknown value reference 9999"]);
    assert!(err(inst.set_integer(&[1], &[1])));
    assert_logged(name, &["unknown value reference 1 of type Integer"]);
    assert!(err(inst.set_real(&[vr::OUTLET_Q], &[1.0])));
    assert_logged(name, &["outlet.Q", "cannot be set"]);

    // Invalid values: NaN, reverse rotation, a parameter out of range.
    assert!(err(inst.set_real(&[vr::INLET_P], &[f64::NAN])));
    assert_logged(name, &["inlet.p", "NaN"]);
    assert!(err(inst.set_real(&[vr::SHAFT_W], &[-10.0])));
    assert_logged(
        name,
        &["shaft.w", "-10", "reverse rotation is not modelled"],
    );
    let mu = PUMP_PARAMETERS
        .iter()
        .find(|p| p.name == "fluid.mu")
        .expect("fluid.mu is a parameter of the catalogue")
        .vr;
    assert!(err(inst.set_real(&[mu], &[-1.0])));
    assert_logged(name, &["fluid.mu", "-1"]);

    // A pump file with another tooth count.
    let mut other = PumpDefinition::reference();
    other.gears.teeth = 9;
    let file = tempfile::Builder::new()
        .prefix("gearpump-z9-")
        .suffix(".toml")
        .tempfile()
        .unwrap();
    std::fs::write(file.path(), other.to_toml_string()).unwrap();
    let file_c = CString::new(file.path().to_str().unwrap()).unwrap();
    assert!(matches!(
        inst.set_string(&[vr::PUMP_FILE], &[file_c]),
        Err(Fmi2Error::Error)
    ));
    assert_logged(name, &["pumpFile", "z = 9", "z = 12"]);

    // Refused calls had no effect: the instance initialises and steps at the start values.
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    let mut w = [0.0];
    inst.get_real(&[vr::SHAFT_W], &mut w).unwrap();
    assert_eq!(w[0], 157.08);
    inst.exit_initialization_mode().unwrap();

    // Parameters are fixed after initialisation.
    assert!(err(inst.set_real(&[101], &[0.05])));
    assert_logged(name, &["fluid.mu", "cannot be set in state StepComplete"]);

    // Step sizes and communication points.
    assert!(err(inst.do_step(0.0, 0.0, true)));
    assert_logged(name, &["communicationStepSize = 0", "> 0"]);
    assert!(err(inst.do_step(0.0, -H, true)));
    assert_logged(name, &["communicationStepSize = -0.0001"]);
    assert!(err(inst.do_step(0.0, f64::NAN, true)));
    assert!(err(inst.do_step(1.0, H, true)));
    assert_logged(name, &["currentCommunicationPoint = 1", "differs"]);
    assert!(inst.do_step(0.0, H, true).is_ok());
    assert!((inst.last_successful_time().unwrap() - H).abs() < 1e-15);
    assert!(!inst.terminated().unwrap());

    // Not provided: directional derivatives, input/output derivatives, asynchronous status.
    let mut d = [0.0];
    assert!(err(inst.get_directional_derivative(
        &[vr::OUTLET_Q],
        &[vr::OUTLET_P],
        &[1.0],
        &mut d
    )));
    assert_logged(name, &["fmi2GetDirectionalDerivative", "not provided"]);
    assert!(matches!(inst.do_step_status(), Err(Fmi2Error::Discard)));
    assert_logged(name, &["fmi2GetStatus", "not available"]);
    assert!(err(inst.cancel_step()));
    assert_logged(
        name,
        &["fmi2CancelStep", "not allowed in state StepComplete"],
    );

    inst.terminate().unwrap();
    assert!(err(inst.do_step(H, H, true)));
    assert_logged(name, &["fmi2DoStep", "not allowed in state Terminated"]);
    // Reset brings it back to Instantiated with the start values.
    inst.reset().unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    assert!(inst.do_step(0.0, H, true).is_ok());
}

/// What only a broken master does: null pointers, a wrong GUID, Model Exchange. These go
/// through the raw binding (the `fmi` crate never passes null).
#[test]
fn null_pointers_wrong_guid_and_model_exchange_are_refused_without_a_crash() {
    capture_logs();
    let imp = import();
    let lib = imp.binding("GearPump").unwrap();
    let guid = CString::new(pump_model_info(&PumpDefinition::reference()).guid).unwrap();
    let resources = CString::new(imp.canonical_resource_path_string()).unwrap();
    let callbacks = common::raw_callbacks();
    let nullc: b::fmi2Component = std::ptr::null_mut();
    let inst = |name: &CString,
                ty,
                guid: &CString,
                res: *const i8,
                cb: *const b::fmi2CallbackFunctions| unsafe {
        lib.fmi2Instantiate(name.as_ptr(), ty, guid.as_ptr(), res, cb, 0, 1)
    };
    let cs = b::fmi2Type_fmi2CoSimulation;
    unsafe {
        // Instantiation.
        let n = CString::new("raw-nullcb").unwrap();
        assert!(inst(&n, cs, &guid, resources.as_ptr(), std::ptr::null()).is_null());
        let n = CString::new("raw-guid").unwrap();
        let wrong = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
        assert!(inst(&n, cs, &wrong, resources.as_ptr(), &callbacks).is_null());
        assert_logged("raw-guid", &["fmuGUID", "does not match"]);
        let n = CString::new("raw-me").unwrap();
        assert!(inst(
            &n,
            b::fmi2Type_fmi2ModelExchange,
            &guid,
            resources.as_ptr(),
            &callbacks
        )
        .is_null());
        assert_logged("raw-me", &["fmi2ModelExchange", "Co-Simulation only"]);
        let n = CString::new("raw-nores").unwrap();
        assert!(inst(&n, cs, &guid, std::ptr::null(), &callbacks).is_null());
        assert_logged("raw-nores", &["fmuResourceLocation is NULL"]);
        // The same library serves DeliveryLine, which needs no resources.
        let n = CString::new("raw-line-nores").unwrap();
        let line_guid = CString::new(gearpump::variables::line_model_info().guid).unwrap();
        let line = inst(&n, cs, &line_guid, std::ptr::null(), &callbacks);
        assert!(!line.is_null());
        lib.fmi2FreeInstance(line);
        let empty = CString::new("").unwrap();
        assert!(inst(&empty, cs, &guid, resources.as_ptr(), &callbacks).is_null());

        // Every function with a std::ptr::null() instance: fmi2Error, no crash.
        let e = b::fmi2Status_fmi2Error;
        assert_eq!(lib.fmi2SetDebugLogging(nullc, 1, 0, std::ptr::null()), e);
        assert_eq!(lib.fmi2SetupExperiment(nullc, 0, 0.0, 0.0, 0, 0.0), e);
        assert_eq!(lib.fmi2EnterInitializationMode(nullc), e);
        assert_eq!(lib.fmi2ExitInitializationMode(nullc), e);
        assert_eq!(lib.fmi2Terminate(nullc), e);
        assert_eq!(lib.fmi2Reset(nullc), e);
        assert_eq!(
            lib.fmi2GetReal(nullc, std::ptr::null(), 0, std::ptr::null_mut()),
            e
        );
        assert_eq!(
            lib.fmi2GetInteger(nullc, std::ptr::null(), 0, std::ptr::null_mut()),
            e
        );
        assert_eq!(
            lib.fmi2GetBoolean(nullc, std::ptr::null(), 0, std::ptr::null_mut()),
            e
        );
        assert_eq!(
            lib.fmi2GetString(nullc, std::ptr::null(), 0, std::ptr::null_mut()),
            e
        );
        assert_eq!(
            lib.fmi2SetReal(nullc, std::ptr::null(), 0, std::ptr::null()),
            e
        );
        assert_eq!(
            lib.fmi2SetInteger(nullc, std::ptr::null(), 0, std::ptr::null()),
            e
        );
        assert_eq!(
            lib.fmi2SetBoolean(nullc, std::ptr::null(), 0, std::ptr::null()),
            e
        );
        assert_eq!(
            lib.fmi2SetString(nullc, std::ptr::null(), 0, std::ptr::null()),
            e
        );
        assert_eq!(lib.fmi2GetFMUstate(nullc, std::ptr::null_mut()), e);
        assert_eq!(lib.fmi2SetFMUstate(nullc, std::ptr::null_mut()), e);
        assert_eq!(lib.fmi2FreeFMUstate(nullc, std::ptr::null_mut()), e);
        assert_eq!(
            lib.fmi2SerializedFMUstateSize(nullc, std::ptr::null_mut(), std::ptr::null_mut()),
            e
        );
        assert_eq!(
            lib.fmi2SerializeFMUstate(nullc, std::ptr::null_mut(), std::ptr::null_mut(), 0),
            e
        );
        assert_eq!(
            lib.fmi2DeSerializeFMUstate(nullc, std::ptr::null(), 0, std::ptr::null_mut()),
            e
        );
        assert_eq!(
            lib.fmi2GetDirectionalDerivative(
                nullc,
                std::ptr::null(),
                0,
                std::ptr::null(),
                0,
                std::ptr::null(),
                std::ptr::null_mut()
            ),
            e
        );
        assert_eq!(
            lib.fmi2SetRealInputDerivatives(
                nullc,
                std::ptr::null(),
                0,
                std::ptr::null(),
                std::ptr::null()
            ),
            e
        );
        assert_eq!(
            lib.fmi2GetRealOutputDerivatives(
                nullc,
                std::ptr::null(),
                0,
                std::ptr::null(),
                std::ptr::null_mut()
            ),
            e
        );
        assert_eq!(lib.fmi2DoStep(nullc, 0.0, H, 1), e);
        assert_eq!(lib.fmi2CancelStep(nullc), e);
        assert_eq!(lib.fmi2GetStatus(nullc, 0, std::ptr::null_mut()), e);
        assert_eq!(lib.fmi2GetRealStatus(nullc, 0, std::ptr::null_mut()), e);
        assert_eq!(lib.fmi2GetIntegerStatus(nullc, 0, std::ptr::null_mut()), e);
        assert_eq!(lib.fmi2GetBooleanStatus(nullc, 0, std::ptr::null_mut()), e);
        assert_eq!(lib.fmi2GetStringStatus(nullc, 0, std::ptr::null_mut()), e);
        lib.fmi2FreeInstance(nullc);
        assert_eq!(
            std::ffi::CStr::from_ptr(lib.fmi2GetVersion())
                .to_str()
                .unwrap(),
            "2.0"
        );
        assert_eq!(
            std::ffi::CStr::from_ptr(lib.fmi2GetTypesPlatform())
                .to_str()
                .unwrap(),
            "default"
        );

        // A live instance with std::ptr::null() argument pointers.
        let n = CString::new("raw-args").unwrap();
        let c = inst(&n, cs, &guid, resources.as_ptr(), &callbacks);
        assert!(!c.is_null());
        let vr = [vr::INLET_P];
        assert_eq!(lib.fmi2SetReal(c, vr.as_ptr(), 1, std::ptr::null()), e);
        assert_logged("raw-args", &["fmi2SetReal", "value is NULL"]);
        assert_eq!(lib.fmi2SetReal(c, std::ptr::null(), 1, [1e5].as_ptr()), e);
        assert_logged("raw-args", &["fmi2SetReal", "vr is NULL"]);
        assert_eq!(lib.fmi2GetFMUstate(c, std::ptr::null_mut()), e);
        assert_logged("raw-args", &["fmi2GetFMUstate", "FMUstate is NULL"]);
        // A pointer that is not an FMU state of ours.
        let mut bogus = [0u64; 4];
        assert_eq!(
            lib.fmi2SetFMUstate(c, bogus.as_mut_ptr() as b::fmi2FMUstate),
            e
        );
        // Said which: not NULL, but not one this instance handed out (before: "FMUstate (or
        // not a state of this FMU) is NULL").
        assert_logged(
            "raw-args",
            &[
                "fmi2SetFMUstate",
                "not a state of this instance",
                "another instance",
            ],
        );
        assert_eq!(lib.fmi2SetFMUstate(c, std::ptr::null_mut()), e);
        assert_logged("raw-args", &["fmi2SetFMUstate", "FMUstate is NULL"]);
        let cat = [c"logNoSuchCategory".as_ptr()];
        assert_eq!(lib.fmi2SetDebugLogging(c, 1, 1, cat.as_ptr()), e);
        assert_logged("raw-args", &["unknown log category `logNoSuchCategory`"]);
        let cat = [c"logEvents".as_ptr()];
        assert_eq!(
            lib.fmi2SetDebugLogging(c, 1, 1, cat.as_ptr()),
            b::fmi2Status_fmi2OK
        );
        lib.fmi2FreeInstance(c);
    }
}

/// First use (issue 15): outlet.Q at t = 0 is the instantaneous orifice flow at the start
/// pressures, a backflow of some -78 L/min at the rig's inputs, where the first windowed
/// sample 1e-4 s later is the delivery (22.5 L/min); `flows.windowed` tells the two apart.
#[test]
fn the_start_sample_of_the_flows_is_flagged() {
    let imp = import();
    let mut inst = start(&imp, "first-sample");
    let windowed = |inst: &mut InstanceCS| {
        let mut v = [0];
        inst.get_boolean(&[vr::FLOWS_WINDOWED], &mut v).unwrap();
        v[0] != 0
    };
    let i = rig();
    // The flow of the balance of tests/common (displaced volume less compression, Couette
    // flow and drain) at the rows' chamber pressures, and the ripple about it: a windowed
    // sample lies within the delivery's non-uniformity at this point (0.17 of the mean,
    // hydraulics_reference.rs) of the mean flow. Measured: 0.83 to 1.02 of the balance.
    let pump = PumpDefinition::reference();
    let tables = build_tables(&pump, ModelParameters::default().table_step).unwrap();
    let gaps = common::Gaps::of(&pump);
    let q0 = {
        let mut v = [0.0];
        inst.get_real(&[vr::OUTLET_Q], &mut v).unwrap();
        v[0]
    };
    assert!(!windowed(&mut inst));
    assert!(q0 < 0.0, "outlet.Q at t = 0: {q0}");
    let (_, rows) = run(&mut inst, 0.0, 10);
    assert!(windowed(&mut inst));
    for r in rows {
        let drain = gaps.at(&r[6..30]).1;
        let (eta, ..) =
            common::balance(&pump, &tables, &gaps, i.omega, i.p_inlet, i.p_outlet, drain);
        let q = eta * tables.displacement_m3 * i.omega / std::f64::consts::TAU;
        eprintln!("outlet.Q {} = {} of the balance", r[0], r[0] / q);
        assert!((r[0] / q - 1.0).abs() < 0.2, "{} of {q}", r[0]);
    }
}
