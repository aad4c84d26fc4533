//! FMU states of GearPump.fmu at `fidelity = source` and `mean` (docs/source.md, "FMU
//! states"): a rollback of 1 and 3 steps replays the original continuation bit for bit, in
//! memory and through bytes, in the same and in a fresh instance, with an outlet pressure
//! that moves from step to step (so the operating-point pressure moves and the cached
//! interpolation of the table is refreshed during the run, as it is in any real circuit).
//!
//! The table: the reference pump at 1500 rev/min, 150 and 250 bar, 4 harmonics (identified
//! once per process, a few seconds).

mod common;

use common::log_capture::{assert_logged, capture_logs};
use common::{first_difference, real_outputs};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::Fmi2Error;
use fmi::traits::FmiStatus;
use gearpump::fmu::package_pump_fmu_with_source;
use gearpump::geometry::build_tables;
use gearpump::model::ModelParameters;
use gearpump::source::{identify_grid, IdentifySettings};
use gearpump::variables::vr;
use gearpump::PumpDefinition;
use std::f64::consts::TAU;
use std::ffi::CString;
use std::sync::{Arc, OnceLock};

const H: f64 = 1e-4;
const P_INLET: f64 = 1.12e5;
const OMEGA: f64 = 1500.0 * TAU / 60.0;

/// GearPump.fmu with the table as resources/source.json, packaged once per process.
fn fmu() -> &'static std::path::PathBuf {
    static FMU: OnceLock<std::path::PathBuf> = OnceLock::new();
    FMU.get_or_init(|| {
        let pump = PumpDefinition::reference();
        let tables = Arc::new(build_tables(&pump, ModelParameters::default().table_step).unwrap());
        let settings = IdentifySettings {
            p_inlet: P_INLET,
            harmonics: 4,
            ..IdentifySettings::default()
        };
        let start = std::time::Instant::now();
        let table = identify_grid(
            &pump,
            tables,
            &[OMEGA],
            &[150e5, 250e5],
            &settings,
            false,
            &|| {},
        )
        .unwrap();
        eprintln!(
            "identified 2 nodes in {:.1} s",
            start.elapsed().as_secs_f64()
        );
        let lib = gearpump::fmu::default_library().expect("cargo test --release builds it");
        let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("test-fmus-source-states");
        package_pump_fmu_with_source(&pump, &lib, &dir, Some(&table)).unwrap()
    })
}

/// The outlet pressure of step `k`: 200 bar and a 20 bar sine of 8 ms period, so that the
/// operating-point pressure (a lag of one revolution, 40 ms) drifts by more than the
/// refresh threshold of the interpolated coefficients between refreshes.
fn p_outlet(k: usize) -> f64 {
    200e5 + 20e5 * (TAU * k as f64 / 80.0).sin()
}

/// An initialised instance at `fidelity = level`.
fn started(imp: &Fmi2Import, name: &str, level: &str) -> InstanceCS {
    started_until(imp, name, level, None)
}

/// The same with the experiment's stop time.
fn started_until(imp: &Fmi2Import, name: &str, level: &str, stop: Option<f64>) -> InstanceCS {
    let mut inst = imp.instantiate_cs(name, false, true).unwrap();
    inst.setup_experiment(None, 0.0, stop).unwrap();
    inst.set_string(&[vr::FIDELITY], &[CString::new(level).unwrap()])
        .ok()
        .unwrap();
    inst.set_real(
        &[vr::INLET_P, vr::OUTLET_P, vr::SHAFT_W],
        &[P_INLET, p_outlet(0), OMEGA],
    )
    .ok()
    .unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    inst
}

/// `n` steps of H from step index `k0` (the outlet pressure of each step set before it);
/// the bits of every Real output after each step.
fn run(inst: &mut InstanceCS, refs: &[u32], k0: usize, n: usize) -> Vec<Vec<u64>> {
    (k0..k0 + n)
        .map(|k| {
            inst.set_real(&[vr::OUTLET_P], &[p_outlet(k + 1)])
                .ok()
                .unwrap();
            inst.do_step(k as f64 * H, H, true).ok().unwrap();
            let mut v = vec![0.0; refs.len()];
            inst.get_real(refs, &mut v).ok().unwrap();
            v.iter().map(|x| x.to_bits()).collect()
        })
        .collect()
}

#[test]
fn a_rollback_at_the_source_and_mean_levels_replays_bit_for_bit() {
    let imp: Fmi2Import = fmi::import::from_path(fmu()).unwrap();
    let refs = real_outputs();
    let (k0, replayed) = (50, 30);
    for level in ["source", "mean"] {
        let mut plain = started(&imp, &format!("{level}-plain"), level);
        let reference = run(&mut plain, &refs, 0, k0 + replayed);
        // The run must exercise the refresh: the outputs move from step to step.
        assert_ne!(reference[k0], reference[k0 + 1], "{level}: a constant run");
        for back in [1usize, 3] {
            let mut inst = started(&imp, &format!("{level}-rollback-{back}"), level);
            run(&mut inst, &refs, 0, k0);
            let state = inst.get_fmu_state().unwrap();
            let bytes = inst.serialize_fmu_state(&state).unwrap();
            run(&mut inst, &refs, k0, back);
            inst.set_fmu_state(&state).ok().unwrap();
            let replay = run(&mut inst, &refs, k0, replayed);
            assert_eq!(
                first_difference(&reference[k0..], &replay),
                None,
                "{level}: (step, outputs that differ) after rolling back {back} steps in memory"
            );
            run(&mut inst, &refs, k0 + replayed, back);
            let copy = inst.deserialize_fmu_state(&bytes).unwrap();
            inst.set_fmu_state(&copy).ok().unwrap();
            let replay = run(&mut inst, &refs, k0, replayed);
            assert_eq!(
                first_difference(&reference[k0..], &replay),
                None,
                "{level}: (step, outputs that differ) after rolling back through bytes"
            );
            let mut fresh = started(&imp, &format!("{level}-rollback-{back}-fresh"), level);
            let copy = fresh.deserialize_fmu_state(&bytes).unwrap();
            fresh.set_fmu_state(&copy).ok().unwrap();
            let replay = run(&mut fresh, &refs, k0, replayed);
            assert_eq!(
                first_difference(&reference[k0..], &replay),
                None,
                "{level}: (step, outputs that differ) from bytes in a fresh instance, {back} back"
            );
        }
    }
}

/// The FMI layer's checks at the source level, where a step and the reads of its outputs
/// take the layer's fast path: every wrong call is still fmi2Error (a step the table cannot
/// serve fmi2Discard) with its reason in the log, a refused step has no effect, and a read
/// with an unknown value reference among known ones still delivers the known values.
#[test]
fn wrong_calls_at_the_source_level_are_refused_with_the_reason() {
    capture_logs();
    let imp: Fmi2Import = fmi::import::from_path(fmu()).unwrap();
    let err = |r: Result<fmi::fmi2::Fmi2Res, Fmi2Error>| matches!(r, Err(Fmi2Error::Error));
    for level in ["source", "mean"] {
        let name = format!("{level}-wrong");
        let mut inst = started_until(&imp, &name, level, Some(3.5 * H));
        let mut reference = started(&imp, &format!("{level}-right"), level);
        let refs = [vr::OUTLET_Q, vr::SHAFT_TAU];

        // Step sizes, communication points, the stop time: refused, nothing stepped.
        for (current, h, said) in [
            (0.0, 0.0, "communicationStepSize = 0 must be finite and > 0"),
            (0.0, -H, "communicationStepSize = -0.0001"),
            (0.0, f64::NAN, "communicationStepSize = NaN"),
            (0.0, f64::INFINITY, "communicationStepSize = inf"),
            (
                1.0,
                H,
                "currentCommunicationPoint = 1 differs from the FMU's time 0",
            ),
            (f64::NAN, H, "currentCommunicationPoint = NaN differs"),
            (0.0, 4.0 * H, "past stopTime = 0.00035"),
        ] {
            assert!(err(inst.do_step(current, h, true)), "{level}: {said}");
            assert_logged(&name, &["fmi2DoStep", said]);
        }
        for k in 0..3 {
            inst.do_step(k as f64 * H, H, true).unwrap();
            reference.do_step(k as f64 * H, H, true).unwrap();
        }
        let (mut y, mut y_ref) = ([0.0; 2], [0.0; 2]);
        inst.get_real(&refs, &mut y).unwrap();
        reference.get_real(&refs, &mut y_ref).unwrap();
        assert_eq!(
            y.map(f64::to_bits),
            y_ref.map(f64::to_bits),
            "{level}: the refused steps changed the run"
        );
        assert!(y[0] > 0.0 && y[1] > 0.0, "{level}: {y:?}");

        // An unknown value reference among the outputs: fmi2Error, the others read.
        for (vrs, known) in [([vr::OUTLET_Q, 9999], 0), ([9999, vr::SHAFT_TAU], 1)] {
            let mut v = [f64::NAN; 2];
            assert!(err(inst.get_real(&vrs, &mut v)), "{level}: {vrs:?}");
            assert_eq!(v[known].to_bits(), y[known].to_bits(), "{level}: {vrs:?}");
            assert_logged(
                &name,
                &["fmi2GetReal", "unknown value reference 9999 of type Real"],
            );
        }

        // A speed the table does not hold: the step is discarded, naming the range, and
        // the instance then refuses to step.
        inst.set_real(&[vr::SHAFT_W], &[1.2 * OMEGA]).unwrap();
        assert!(matches!(
            inst.do_step(3.0 * H, 0.5 * H, true),
            Err(Fmi2Error::Discard)
        ));
        assert_logged(&name, &["fmi2DoStep", "discarded", "shaft.w", "range"]);
        assert!(err(inst.do_step(3.0 * H, 0.5 * H, true)));
        assert_logged(&name, &["fmi2DoStep", "not allowed in state StepFailed"]);
    }
}
