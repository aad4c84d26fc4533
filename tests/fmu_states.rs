//! FMU states as a master that rolls back uses them (docs/fmu-states.md): a state of any
//! instant restores, taking one changes nothing, a rollback of any number of steps replays
//! bit for bit (in memory and through bytes, in the same and a fresh instance; during a
//! warm-up of `fluid.T` too), forged
//! states are refused at set time with the field named, and a line driven outside the
//! physical range discards instead of returning absurd pressures with fmi2OK.

mod common;

use common::log_capture::{assert_logged, capture_logs, messages as logged};
use common::{first_difference, real_outputs};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::Fmi2Error;
use fmi::traits::FmiStatus;
use gearpump::variables::{line_vr, vr};
use serde_json::Value;

const H: f64 = 1e-4;

fn pump() -> Fmi2Import {
    fmi::import::from_path(common::pump_fmu()).unwrap()
}

fn line() -> Fmi2Import {
    fmi::import::from_path(common::line_fmu()).unwrap()
}

// ---- helpers -----------------------------------------------------------------------------

/// An initialised GearPump instance at shaft.w = `w` rad/s (other inputs their start).
fn started(imp: &Fmi2Import, name: &str, w: f64) -> InstanceCS {
    let mut inst = imp.instantiate_cs(name, false, true).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.set_real(&[vr::SHAFT_W], &[w]).ok().unwrap();
    inst.exit_initialization_mode().unwrap();
    inst
}

/// The bits of every Real output.
fn outputs(inst: &mut InstanceCS, refs: &[u32]) -> Vec<u64> {
    let mut v = vec![0.0; refs.len()];
    inst.get_real(refs, &mut v).ok().unwrap();
    v.iter().map(|x| x.to_bits()).collect()
}

/// `n` steps of H from step index `k0`, with `each` called before every step; the outputs
/// after each step.
fn run(
    inst: &mut InstanceCS,
    refs: &[u32],
    k0: usize,
    n: usize,
    mut each: impl FnMut(&mut InstanceCS),
) -> Vec<Vec<u64>> {
    (k0..k0 + n)
        .map(|k| {
            each(inst);
            inst.do_step(k as f64 * H, H, true).unwrap();
            outputs(inst, refs)
        })
        .collect()
}

// ---- 1: a state of any instant restores --------------------------------------------------

/// Before: a state taken right after initialisation, or while shaft.w = 0, was handed out
/// with fmi2OK, and setting or deserializing it gave fmi2Error ("invalid type: null,
/// expected f64": the revolution's pressure extremes are -inf / +inf until its first
/// sample). Every such state now restores, in memory and from bytes, and the run goes on.
#[test]
fn a_state_of_any_instant_restores() {
    let imp = pump();
    let refs = real_outputs();
    for (name, w, steps_before) in [
        ("any-instant-init", 157.0, 0),
        ("any-instant-still", 0.0, 0),
        ("any-instant-still-stepped", 0.0, 20),
    ] {
        let mut inst = started(&imp, name, w);
        run(&mut inst, &refs, 0, steps_before, |_| {});
        let state = inst.get_fmu_state().unwrap();
        let reference = run(&mut inst, &refs, steps_before, 5, |_| {});
        assert!(
            inst.set_fmu_state(&state).ok().is_ok(),
            "{name}: fmi2SetFMUstate"
        );
        let again = run(&mut inst, &refs, steps_before, 5, |_| {});
        assert_eq!(reference, again, "{name}: after fmi2SetFMUstate");
        let bytes = inst.serialize_fmu_state(&state).unwrap();
        let mut fresh = started(&imp, &format!("{name}-fresh"), 100.0);
        let copy = fresh.deserialize_fmu_state(&bytes).expect("deserialize");
        assert!(
            fresh.set_fmu_state(&copy).ok().is_ok(),
            "{name}: set of the copy"
        );
        let from_bytes = run(&mut fresh, &refs, steps_before, 5, |_| {});
        assert_eq!(
            reference, from_bytes,
            "{name}: from bytes in a fresh instance"
        );
    }
}

// ---- 2 and 3: taking a state changes nothing; rollbacks replay ---------------------------

/// Before: one fmi2GetFMUstate after 50 steps of 1e-4 s changed 39 of the 69 Real outputs
/// at every later step (taking a state restarted BDF at order one). Now the run that takes
/// no state, one that takes a state once and one that takes (and serializes) a state before
/// every step agree bit for bit.
#[test]
fn taking_a_state_changes_nothing() {
    let imp = pump();
    let refs = real_outputs();
    let mut plain = started(&imp, "no-side-effect-plain", 157.0);
    let reference = run(&mut plain, &refs, 0, 80, |_| {});

    let mut once = started(&imp, "no-side-effect-once", 157.0);
    let mut head = run(&mut once, &refs, 0, 50, |_| {});
    let _ = once.get_fmu_state().unwrap();
    head.extend(run(&mut once, &refs, 50, 30, |_| {}));
    assert_eq!(
        first_difference(&reference, &head),
        None,
        "(step, outputs that differ) after one fmi2GetFMUstate at step 50"
    );

    let mut every = started(&imp, "no-side-effect-every", 157.0);
    let state = every.get_fmu_state().unwrap();
    let each = run(&mut every, &refs, 0, 80, |inst| {
        inst.update_fmu_state(&state).ok().unwrap();
        let _ = inst.serialize_fmu_state(&state).unwrap();
    });
    assert_eq!(
        first_difference(&reference, &each),
        None,
        "(step, outputs that differ) with a state taken and serialized before every step"
    );
}

/// Before: get state, fmi2DoStep, fmi2SetFMUstate, fmi2DoStep gave 39 outputs different
/// from the original continuation (inlet.Q 4.4e-5 relative), for ever after. Now a rollback
/// of 1, 2 or 7 steps replays the original run bit for bit: in memory, and through bytes in
/// the same and in a fresh instance.
#[test]
fn a_rollback_of_any_number_of_steps_replays_bit_for_bit() {
    let imp = pump();
    let refs = real_outputs();
    let mut plain = started(&imp, "rollback-plain", 157.0);
    let reference = run(&mut plain, &refs, 0, 70, |_| {});
    let k0 = 50;
    for back in [1usize, 2, 7] {
        let mut inst = started(&imp, &format!("rollback-{back}"), 157.0);
        run(&mut inst, &refs, 0, k0, |_| {});
        let state = inst.get_fmu_state().unwrap();
        let bytes = inst.serialize_fmu_state(&state).unwrap();
        run(&mut inst, &refs, k0, back, |_| {});
        inst.set_fmu_state(&state).ok().unwrap();
        let replay = run(&mut inst, &refs, k0, 20, |_| {});
        assert_eq!(
            first_difference(&reference[k0..], &replay),
            None,
            "(step, outputs that differ) after rolling back {back} steps in memory"
        );
        let copy = inst.deserialize_fmu_state(&bytes).unwrap();
        inst.set_fmu_state(&copy).ok().unwrap();
        let replay = run(&mut inst, &refs, k0, 20, |_| {});
        assert_eq!(
            first_difference(&reference[k0..], &replay),
            None,
            "(step, outputs that differ) after rolling back {back} steps through bytes"
        );
        let mut fresh = started(&imp, &format!("rollback-{back}-fresh"), 157.0);
        let copy = fresh.deserialize_fmu_state(&bytes).unwrap();
        fresh.set_fmu_state(&copy).ok().unwrap();
        let replay = run(&mut fresh, &refs, k0, 20, |_| {});
        assert_eq!(
            first_difference(&reference[k0..], &replay),
            None,
            "(step, outputs that differ) from bytes in a fresh instance, {back} back"
        );
    }
}

// ---- 3b: rollbacks during a warm-up ------------------------------------------------------

/// `fluid.T` at the end of step `k` of a fast warm-up from 40 deg C: 0.2 K per step of 1e-4 s
/// (2000 K/s), so that a run of 70 steps crosses 50 deg C, a node temperature of the inverse
/// equation of state (`src/hydraulics/eos_thermal.rs`).
fn warm_temperature(k: usize) -> f64 {
    313.15 + 0.2 * (k + 1) as f64
}

/// [`run`] with `fluid.T` set before every step to [`warm_temperature`].
fn warm_run(inst: &mut InstanceCS, refs: &[u32], k0: usize, n: usize) -> Vec<Vec<u64>> {
    (k0..k0 + n)
        .map(|k| {
            inst.set_real(&[vr::FLUID_T], &[warm_temperature(k)])
                .ok()
                .unwrap();
            inst.do_step(k as f64 * H, H, true).unwrap();
            outputs(inst, refs)
        })
        .collect()
}

/// Within a step `fluid.T` moves on a straight line from the value of the step before to
/// the new one (docs/fluid.md), so where that line starts is part of the state. A rollback
/// of 1 or 4 steps in the middle of a warm-up (across the node at 50 deg C) replays the
/// original run bit for bit: in memory, and through bytes in a fresh instance; and the
/// warm-up does move the outputs (against the same steps at a fixed 40 deg C).
#[test]
fn a_rollback_during_a_warm_up_replays_bit_for_bit() {
    let imp = pump();
    let refs = real_outputs();
    let mut plain = started(&imp, "warm-plain", 157.0);
    let reference = warm_run(&mut plain, &refs, 0, 70);
    let mut fixed = started(&imp, "warm-fixed", 157.0);
    let held = run(&mut fixed, &refs, 0, 70, |_| {});
    assert!(first_difference(&reference, &held).is_some());
    let k0 = 45;
    for back in [1usize, 4] {
        let mut inst = started(&imp, &format!("warm-rollback-{back}"), 157.0);
        warm_run(&mut inst, &refs, 0, k0);
        let state = inst.get_fmu_state().unwrap();
        let bytes = inst.serialize_fmu_state(&state).unwrap();
        warm_run(&mut inst, &refs, k0, back);
        inst.set_fmu_state(&state).ok().unwrap();
        let replay = warm_run(&mut inst, &refs, k0, 25);
        assert_eq!(
            first_difference(&reference[k0..], &replay),
            None,
            "(step, outputs that differ) after rolling back {back} steps of the warm-up"
        );
        let mut fresh = started(&imp, &format!("warm-rollback-{back}-fresh"), 157.0);
        let copy = fresh.deserialize_fmu_state(&bytes).unwrap();
        fresh.set_fmu_state(&copy).ok().unwrap();
        let replay = warm_run(&mut fresh, &refs, k0, 25);
        assert_eq!(
            first_difference(&reference[k0..], &replay),
            None,
            "(step, outputs that differ) from bytes in a fresh instance, {back} back"
        );
    }
}

// ---- 4: forged states --------------------------------------------------------------------

/// The framed payload of GearPump's serialized state, split into (lifecycle code, header,
/// model JSON), and joined again with a valid frame and checksum (tests/fmu_contract.rs).
fn split(bytes: &[u8]) -> (u8, Value, Value) {
    let payload = &bytes[20..];
    let rest = &payload[1 + 8..];
    let len = u64::from_le_bytes(rest[..8].try_into().unwrap()) as usize;
    let header = serde_json::from_slice(&rest[8..8 + len]).unwrap();
    let model = if rest.len() > 8 + len {
        serde_json::from_slice(&rest[8 + len..]).unwrap()
    } else {
        Value::Null
    };
    (payload[0], header, model)
}

fn join(code: u8, header: &Value, model: Option<&Value>) -> Vec<u8> {
    let h = serde_json::to_vec(header).unwrap();
    let mut p = vec![code];
    p.extend_from_slice(b"GPFMU01\0");
    p.extend_from_slice(&(h.len() as u64).to_le_bytes());
    p.extend_from_slice(&h);
    if let Some(m) = model {
        p.extend_from_slice(&serde_json::to_vec(m).unwrap());
    }
    let mut b = b"GPST".to_vec();
    b.extend_from_slice(&2u32.to_le_bytes());
    b.extend_from_slice(&(p.len() as u64).to_le_bytes());
    b.extend_from_slice(&crc32fast::hash(&p).to_le_bytes());
    b.extend_from_slice(&p);
    b
}

/// Before: a state with `has_model = false` (after initialisation) or `solver.h = 1e300`
/// passed the frame and CRC checks and was accepted; the next fmi2DoStep then failed ("the
/// model was not built") or discarded. Both are refused at deserialization, the field named
/// in the log, and the instance steps on.
#[test]
fn forged_states_are_refused_at_set_time_with_the_field_named() {
    capture_logs();
    let imp = pump();
    let name = "forged";
    let mut inst = started(&imp, name, 157.0);
    for k in 0..10 {
        inst.do_step(k as f64 * H, H, true).unwrap();
    }
    let state = inst.get_fmu_state().unwrap();
    let bytes = inst.serialize_fmu_state(&state).unwrap();
    let (code, header, model) = split(&bytes);
    assert!(inst
        .deserialize_fmu_state(&join(code, &header, Some(&model)))
        .is_ok());

    let mut no_model = header.clone();
    no_model["has_model"] = Value::from(false);
    assert!(matches!(
        inst.deserialize_fmu_state(&join(code, &no_model, None)),
        Err(Fmi2Error::Error)
    ));
    assert_logged(name, &["has_model = false", "initialized = true"]);

    let mut huge_step = model.clone();
    huge_step["solver"]["h"] = Value::from(1e300);
    assert!(matches!(
        inst.deserialize_fmu_state(&join(code, &header, Some(&huge_step))),
        Err(Fmi2Error::Error)
    ));
    assert_logged(name, &["solver.h = 1e300"]);

    // Numbers in exponent form, echoed text cut (before: -1e-300 printed as 300 digits, a
    // 200 kB text echoed whole).
    let mut tiny = header.clone();
    tiny["layer"]["elapsed"] = Value::from(-1e-300);
    assert!(inst
        .deserialize_fmu_state(&join(code, &tiny, Some(&model)))
        .is_err());
    assert_logged(name, &["time since start -1e-300 s"]);
    let mut mass = model.clone();
    mass["solver"]["y"][1] = Value::from(-1e-300);
    assert!(inst
        .deserialize_fmu_state(&join(code, &header, Some(&mass)))
        .is_err());
    assert_logged(name, &["mass is -1e-300 kg"]);
    let mut text = model.clone();
    text["solver"]["h"] = Value::from("x".repeat(200_000));
    assert!(inst
        .deserialize_fmu_state(&join(code, &header, Some(&text)))
        .is_err());
    assert_logged(name, &["(200000 characters)"]);
    assert!(logged(name)
        .iter()
        .all(|m| m.len() < 2000 && !m.contains("0000000000")));

    // The instance is untouched and steps on.
    assert!(inst.do_step(10.0 * H, H, true).is_ok());
}

// ---- 8: a diverging line discards --------------------------------------------------------

/// Before: DeliveryLine.fmu drawn from at 10 L/s (a coupling diverging to such a flow)
/// returned fmi2OK with pump.p far below zero absolute (-1.4e8 Pa). A state outside the
/// physical range is now fmi2Discard, the variable named in the log, the line is left at
/// its last good state, and restored it steps on with a sound flow.
#[test]
fn a_line_driven_outside_the_physical_range_discards() {
    capture_logs();
    let imp = line();
    let name = "diverging-line";
    let mut inst = imp.instantiate_cs(name, false, true).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let good = inst.get_fmu_state().unwrap();
    inst.set_real(&[line_vr::PUMP_Q], &[-1e-2]).ok().unwrap();
    let r = inst.do_step(0.0, 1e-3, true);
    let mut p = [0.0];
    inst.get_real(&[line_vr::PUMP_P], &mut p).ok().unwrap();
    assert!(
        matches!(r, Err(Fmi2Error::Discard)),
        "fmi2DoStep returned {r:?} with pump.p = {:e} Pa",
        p[0]
    );
    assert!(p[0] > 0.0, "pump.p = {:e} Pa after the discard", p[0]);
    assert_logged(name, &["pump.p = ", "outside the physical range"]);
    inst.set_fmu_state(&good).ok().unwrap();
    inst.set_real(&[line_vr::PUMP_Q], &[4e-4]).ok().unwrap();
    assert!(inst.do_step(0.0, 1e-3, true).is_ok());
}
