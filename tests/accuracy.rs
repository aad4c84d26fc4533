//! Accuracy of the default settings against a reference solution (issue "Faster than real
//! time": the speed work may change how the solver gets there, never what it gets).
//!
//! Reference: the reference pump at 1500 rev/min, 1.12 -> 200 bar, tables at 0.125 deg,
//! rtol 1e-9, run to periodic steady state. Default: tables at 0.25 deg, the default rtol.
//! The default must give the mean delivery flow and the volumetric efficiency within 1e-4
//! of the reference (relative), the flow non-uniformity and the peak chamber pressure
//! within 2 %, the sampled delivery flow of the last revolution within 1 % (RMS, at the
//! angles both traces hold) of the mean flow, and close the mass balance to 1e-9 of the
//! throughput; the same figures, with the same bounds, through GearPump.fmu stepped at
//! 1e-4 s and 1e-3 s.
//! (Measured figures are printed: `cargo test --release --test accuracy -- --nocapture`.)
//!
//! Like with like: the sampled flows are means over the sample interval, one table step
//! (`RevolutionTrace::delivery_flow`), so the reference's own samples are means over
//! 0.125 deg and the default's over 0.25 deg, and the wider window alone lowers the
//! non-uniformity (its extremes are averaged down). Measured: the default tables integrated
//! at rtol 1e-9 read 2.7 % below the reference's own figure, the default settings 2.3 %,
//! though both agree with the reference averaged over the same 0.25 deg windows to 0.4 % and
//! 0.9 %. The reference is therefore compared over the default's windows: each default
//! sample against the mean of the two reference samples of its interval (equal durations
//! at constant speed), for the non-uniformity and the sampled flow alike.

mod common;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use gearpump::geometry::build_tables;
use gearpump::model::{Inputs, ModelParameters, PumpModel, RevolutionStats, RevolutionTrace};
use gearpump::variables::vr;
use gearpump::PumpDefinition;
use std::f64::consts::TAU;
use std::sync::{Arc, OnceLock};

const OMEGA: f64 = 1500.0 * TAU / 60.0;

fn inputs() -> Inputs {
    Inputs {
        p_inlet: 1.12e5,
        p_outlet: 200e5,
        omega: OMEGA,
    }
}

struct Run {
    stats: RevolutionStats,
    trace: RevolutionTrace,
}

fn run(dphi_deg: f64, rtol: f64) -> Run {
    let pump = PumpDefinition::reference();
    let tables = Arc::new(build_tables(&pump, dphi_deg.to_radians()).unwrap());
    let parameters = ModelParameters {
        rtol,
        ..ModelParameters::default()
    };
    let mut model = PumpModel::with_tables(&pump, tables, parameters, inputs()).unwrap();
    let steady = model.run_to_periodic_steady_state(30, 1e-4).unwrap();
    assert!(steady.converged, "rtol {rtol}: no periodic steady state");
    Run {
        stats: model.last_revolution().unwrap().clone(),
        trace: model.last_revolution_trace().clone(),
    }
}

fn reference() -> &'static Run {
    static REFERENCE: OnceLock<Run> = OnceLock::new();
    REFERENCE.get_or_init(|| run(0.125, 1e-9))
}

/// Table step of the default settings and the reference [deg]; the default's sample
/// interval holds `WINDOW_RATIO` of the reference's.
const DEFAULT_STEP_DEG: f64 = 0.25;
const REFERENCE_STEP_DEG: f64 = 0.125;
const WINDOW_RATIO: usize = 2;

/// Samples of the reference's grid per revolution.
const REFERENCE_SAMPLES: i64 = (360.0 / REFERENCE_STEP_DEG) as i64;

/// Key of a sample angle on the reference's grid, within one revolution.
fn grid_key(angle: f64) -> i64 {
    ((angle.to_degrees() / REFERENCE_STEP_DEG).round() as i64).rem_euclid(REFERENCE_SAMPLES)
}

/// The reference's delivery flow averaged over the default's sample windows: for each
/// angle of the reference's trace that is a multiple of the default step, the mean of the
/// reference samples whose intervals make up that window (keyed by `grid_key`).
fn reference_flow_on_default_windows() -> &'static std::collections::HashMap<i64, f64> {
    static WINDOWS: OnceLock<std::collections::HashMap<i64, f64>> = OnceLock::new();
    WINDOWS.get_or_init(|| {
        assert_eq!(
            (DEFAULT_STEP_DEG / REFERENCE_STEP_DEG).round() as usize,
            WINDOW_RATIO
        );
        let r = &reference().trace;
        let by_key: std::collections::HashMap<i64, f64> = r
            .angle
            .iter()
            .zip(&r.delivery_flow)
            .map(|(&a, &q)| (grid_key(a), q))
            .collect();
        assert_eq!(
            by_key.len() as i64,
            REFERENCE_SAMPLES,
            "the reference trace misses samples"
        );
        by_key
            .keys()
            .filter(|k| *k % WINDOW_RATIO as i64 == 0)
            .map(|&k| {
                let sum: f64 = (0..WINDOW_RATIO as i64)
                    .map(|d| by_key[&(k - d).rem_euclid(REFERENCE_SAMPLES)])
                    .sum();
                (k, sum / WINDOW_RATIO as f64)
            })
            .collect()
    })
}

/// The reference's flow non-uniformity over the default's sample windows.
fn reference_nonuniformity() -> f64 {
    let q = reference_flow_on_default_windows().values();
    let (max, min) = q.fold((f64::NEG_INFINITY, f64::INFINITY), |(a, b), &v| {
        (a.max(v), b.min(v))
    });
    (max - min) / reference().stats.mean_delivery_flow
}

/// The per-revolution figures the issue bounds, relative to the reference; the flow
/// non-uniformity (over the default's windows) within `nonuniformity_bound`.
fn check_revolution(label: &str, s: &RevolutionStats, nonuniformity_bound: f64) {
    let r = &reference().stats;
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    let flow = rel(s.mean_delivery_flow, r.mean_delivery_flow);
    let eta = rel(s.volumetric_efficiency, r.volumetric_efficiency);
    let nonuniformity = rel(s.flow_nonuniformity, reference_nonuniformity());
    println!(
        "{label}: non-uniformity {:.4} against the reference's {:.4} over 0.25 deg windows \
         ({:.4} over its own 0.125 deg)",
        s.flow_nonuniformity,
        reference_nonuniformity(),
        r.flow_nonuniformity
    );
    let peak = rel(s.max_chamber_pressure, r.max_chamber_pressure);
    println!(
        "{label}: mean flow {flow:.2e}, eta_v {eta:.2e}, non-uniformity {nonuniformity:.4}, \
         peak {peak:.4}, mass balance {:.1e}",
        s.mass_balance_error
    );
    assert!(flow < 1e-4, "{label}: mean delivery flow off by {flow:e}");
    assert!(eta < 1e-4, "{label}: volumetric efficiency off by {eta:e}");
    assert!(
        nonuniformity < nonuniformity_bound,
        "{label}: non-uniformity off by {nonuniformity}"
    );
    assert!(peak < 0.02, "{label}: peak chamber pressure off by {peak}");
    assert!(
        s.mass_balance_error.abs() < 1e-9,
        "{label}: mass balance {:e}",
        s.mass_balance_error
    );
}

#[test]
fn default_settings_match_the_reference_solution() {
    let default = run(DEFAULT_STEP_DEG, ModelParameters::default().rtol);
    check_revolution("simulate (default)", &default.stats, 0.02);
    // Sampled delivery flow, each default sample against the reference over its window.
    let lookup = reference_flow_on_default_windows();
    let mut sum = 0.0;
    let mut count = 0usize;
    for (&a, &q) in default.trace.angle.iter().zip(&default.trace.delivery_flow) {
        if let Some(&q_ref) = lookup.get(&grid_key(a)) {
            sum += (q - q_ref).powi(2);
            count += 1;
        }
    }
    assert!(count > 1000, "only {count} common samples");
    let rms = (sum / count as f64).sqrt() / reference().stats.mean_delivery_flow;
    println!("sampled delivery flow: RMS difference {rms:.4} of the mean flow ({count} samples)");
    assert!(rms < 0.01, "sampled delivery flow RMS {rms}");
}

#[test]
fn the_fmu_at_1e4_and_1e3_s_steps_matches_the_reference_solution() {
    let import: Fmi2Import = fmi::import::from_path(common::pump_fmu()).unwrap();
    for h in [1e-4, 1e-3] {
        let mut inst = common::started(&import, "accuracy", inputs());
        // Four revolutions: the last is at periodic steady state (simulate needs three).
        let steps = (4.0 * TAU / OMEGA / h).ceil() as usize + 1;
        let mut t = 0.0;
        for _ in 0..steps {
            inst.do_step(t, h, true).unwrap();
            t += h;
        }
        let mut v = [0.0; 5];
        inst.get_real(
            &[
                vr::Q_MEAN,
                vr::ETA_V,
                vr::FLOW_NONUNIFORMITY,
                vr::P_CHAMBER_MAX,
                vr::MASS_BALANCE_ERROR,
            ],
            &mut v,
        )
        .unwrap();
        let stats = RevolutionStats {
            mean_delivery_flow: v[0],
            volumetric_efficiency: v[1],
            flow_nonuniformity: v[2],
            max_chamber_pressure: v[3],
            mass_balance_error: v[4],
            ..reference().stats.clone()
        };
        // The FMU samples its revolution statistics at the same table-step windows.
        check_revolution(&format!("GearPump.fmu at {h:e} s"), &stats, 0.02);
    }
}
