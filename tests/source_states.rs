//! FMU states of GearPump.fmu at `fidelity = source` and `mean` (docs/source.md, "FMU
//! states"): a rollback of 1 and 3 steps replays the original continuation bit for bit, in
//! memory and through bytes, in the same and in a fresh instance, with an outlet pressure
//! that moves from step to step (so the operating-point pressure moves and the cached
//! interpolation of the table is refreshed during the run, as it is in any real circuit).
//!
//! The table: the reference pump at 1500 rev/min, 150 and 250 bar, 4 harmonics (identified
//! once per process, a few seconds).

mod common;

use common::{first_difference, real_outputs};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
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
    let mut inst = imp.instantiate_cs(name, false, true).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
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
