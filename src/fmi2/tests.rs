//! The generic FMI layer on the test model [`super::mock::Mock`].

use super::*;
use std::sync::{Arc, Mutex};

type Log = Arc<Mutex<Vec<(Status, String, String)>>>;

fn instance(logging_on: bool) -> (Instance, Log) {
    let log: Log = Arc::default();
    let sink = log.clone();
    let logger: Logger =
        Box::new(move |s, c, m| sink.lock().unwrap().push((s, c.to_string(), m.to_string())));
    (
        Instance::new("t".into(), Box::new(mock::Mock::new()), logger, logging_on),
        log,
    )
}

fn initialised(logging_on: bool) -> (Instance, Log) {
    let (mut i, log) = instance(logging_on);
    assert_eq!(i.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    (i, log)
}

#[test]
fn a_step_the_model_cannot_complete_is_discarded_and_can_be_rolled_back() {
    let (mut i, log) = initialised(false);
    let saved = i.get_fmu_state().unwrap();
    let mut m = mock::Mock::new();
    m.fail_after = 0.25;
    i.model = Box::new(m);
    assert_eq!(i.do_step(0.0, 0.5), Status::Discard);
    assert_eq!(i.state(), State::StepFailed);
    assert_eq!(i.last_successful_time(), 0.25);
    assert!(log
        .lock()
        .unwrap()
        .iter()
        .any(|(s, c, m)| *s == Status::Discard
            && c == "logStatusDiscard"
            && m.contains("discarded at t = 0.25")));
    // Outputs may still be read; stepping on is refused; a restored state steps again.
    let mut y = [f64::NAN];
    assert_eq!(i.get_real(&[2], &mut y), Status::Ok);
    assert_eq!(y[0], 0.5); // k x t = 2 * 1 * 0.25
    assert_eq!(i.do_step(0.25, 0.1), Status::Error);
    assert_eq!(i.set_fmu_state(&saved), Status::Ok);
    assert_eq!(i.state(), State::StepComplete);
    assert_eq!(i.do_step(0.0, 0.2), Status::Ok);
}

#[test]
fn status_is_the_worst_of_the_parts_good_gets_are_done_and_sets_are_atomic() {
    let (mut i, log) = initialised(false);
    let mut out = [f64::NAN, f64::NAN];
    assert_eq!(i.get_real(&[2, 77], &mut out), Status::Error);
    assert_eq!(out[0], 0.0);
    assert!(out[1].is_nan());
    // A set is atomic: vr 2 may not be set, so x is not set either,
    // in either order, and a refused value leaves the values before it unset.
    let mut x = [0.0];
    for (vrs, values) in [([1, 2], [3.0, 4.0]), ([2, 1], [4.0, 3.0])] {
        assert_eq!(i.set_real(&vrs, &values), Status::Error);
        assert_eq!(i.get_real(&[1], &mut x), Status::Ok);
        assert_eq!(x[0], 1.0);
    }
    assert_eq!(i.set_real(&[1, 1], &[3.0, f64::NAN]), Status::Error);
    assert_eq!(i.get_real(&[1], &mut x), Status::Ok);
    assert_eq!(x[0], 1.0);
    assert_eq!(i.set_real(&[1], &[3.0]), Status::Ok);
    assert_eq!(Status::Warning.worst(Status::Discard), Status::Discard);
    assert_eq!(Status::Fatal.worst(Status::Ok), Status::Fatal);
    let msgs = log.lock().unwrap();
    assert!(msgs.iter().any(|(s, c, m)| *s == Status::Error
        && c == "logStatusError"
        && m.contains("unknown value reference 77")));
    assert!(msgs.iter().any(
        |(_, _, m)| m.contains("`y` (causality output, variability continuous) cannot be set")
    ));
}

#[test]
fn events_follow_logging_on_and_set_debug_logging_errors_always_go_out() {
    let (mut i, log) = initialised(false);
    assert!(log.lock().unwrap().is_empty());
    let (_, log_on) = initialised(true);
    assert!(log_on
        .lock()
        .unwrap()
        .iter()
        .any(|(s, c, m)| *s == Status::Ok && c == "logEvents" && m == "mock initialised"));
    assert_eq!(i.set_debug_logging(false, &[]), Status::Ok);
    assert_eq!(i.set_real(&[1], &[f64::NAN]), Status::Error);
    assert!(log
        .lock()
        .unwrap()
        .iter()
        .any(|(_, _, m)| m.contains("`x` = NaN must be finite")));
    assert_eq!(
        i.set_debug_logging(true, &["logBogus".into()]),
        Status::Error
    );
}

#[test]
fn serialized_state_round_trips_and_keeps_the_lifecycle_state() {
    let (mut i, _) = initialised(false);
    assert_eq!(i.do_step(0.0, 0.5), Status::Ok);
    let s = i.get_fmu_state().unwrap();
    let bytes = i.serialize_fmu_state("fmi2SerializeFMUstate", &s).unwrap();
    let (mut j, _) = initialised(false);
    let s2 = j.deserialize_fmu_state(&bytes).unwrap();
    assert_eq!(j.set_fmu_state(&s2), Status::Ok);
    let (mut a, mut b) = ([0.0], [0.0]);
    i.get_real(&[2], &mut a);
    j.get_real(&[2], &mut b);
    assert_eq!(a, b);
    assert_eq!(j.model.time(), 0.5);
    assert!(j.deserialize_fmu_state(&bytes[..5]).is_err());
    assert!(j.deserialize_fmu_state(&[]).is_err());
    // Every flipped bit, a truncation and an appended byte are refused
    // by the frame (length, CRC-32), before the model reads anything.
    for bit in 0..8 * bytes.len() {
        let mut b = bytes.clone();
        b[bit / 8] ^= 1 << (bit % 8);
        assert!(j.deserialize_fmu_state(&b).is_err(), "bit {bit}");
    }
    assert!(j.deserialize_fmu_state(&bytes[..bytes.len() - 1]).is_err());
    let mut longer = bytes.clone();
    longer.push(0);
    assert!(j.deserialize_fmu_state(&longer).is_err());
}

/// With stopTimeDefined a step past stopTime is refused (fmi2Error,
/// logged, no effect); one that ends at it (up to the master's rounding) is not.
#[test]
fn no_step_past_a_defined_stop_time() {
    let (mut i, log) = instance(false);
    assert_eq!(i.setup_experiment(None, 0.0, Some(0.3)), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.do_step(0.0, 0.5), Status::Error);
    assert!(log
        .lock()
        .unwrap()
        .iter()
        .any(|(_, _, m)| m.contains("past stopTime = 0.3")));
    assert_eq!(i.state(), State::StepComplete);
    assert_eq!(i.model.time(), 0.0);
    let mut t = 0.0;
    for _ in 0..3 {
        assert_eq!(i.do_step(t, 0.1), Status::Ok);
        t += 0.1; // 0.30000000000000004
    }
    assert_eq!(i.do_step(t, 0.1), Status::Error);
    // Reset forgets the stop time.
    assert_eq!(i.reset(), Status::Ok);
    let (mut k, _) = initialised(false);
    assert_eq!(k.do_step(0.0, 0.5), Status::Ok);
}
