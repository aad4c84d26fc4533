//! Criterion benches of the hydraulic model on the reference pump at 1500 rev/min,
//! 1.12 -> 200 bar: one revolution from a periodic steady state, and one operating point
//! from the start to periodic steady state (the figure `gearpump simulate` reports).
//!
//! Before timing, it prints where the steps go: a histogram of the accepted internal steps
//! against the shaft angle folded into one tooth pitch (every chamber repeats the same
//! events one pitch later), over one revolution at periodic steady state, at the default
//! tolerance and at the tolerances listed in `GEARPUMP_HISTOGRAM_RTOL` (comma-separated).

use criterion::{criterion_group, criterion_main, Criterion};
use gearpump::geometry::{build_tables, SurfaceTables};
use gearpump::model::{Inputs, ModelParameters, PumpModel};
use gearpump::PumpDefinition;
use std::f64::consts::TAU;
use std::sync::Arc;
use std::time::Duration;

fn reference_inputs() -> Inputs {
    Inputs {
        p_inlet: 1.12e5,
        p_outlet: 200e5,
        omega: 1500.0 * TAU / 60.0,
    }
}

/// Steps per bin of shaft angle folded into one pitch, with their mean and smallest size.
fn step_histogram(pump: &PumpDefinition, tables: Arc<SurfaceTables>, parameters: ModelParameters) {
    let rtol = parameters.rtol;
    let mut model =
        PumpModel::with_tables(pump, tables.clone(), parameters, reference_inputs()).unwrap();
    model.run_to_periodic_steady_state(20, 1e-4).unwrap();
    let before = model.statistics();
    model.record_steps(true);
    let period = TAU / reference_inputs().omega;
    let t = model.time() + period;
    model.step_to(t).unwrap();
    let after = model.statistics();
    let log = model.step_log();
    let pitch = tables.pitch();
    const BINS: usize = 30;
    let mut count = [0usize; BINS];
    let mut sum = [0.0; BINS];
    let mut smallest = [f64::INFINITY; BINS];
    for &(phi, h) in log {
        let b = ((phi.rem_euclid(pitch) / pitch * BINS as f64) as usize).min(BINS - 1);
        count[b] += 1;
        sum[b] += h;
        smallest[b] = smallest[b].min(h);
    }
    let steps = (after.steps - before.steps) as f64;
    let rhs = (after.rhs_evaluations - before.rhs_evaluations) as f64;
    eprintln!(
        "\nrtol {rtol:e}: {} steps in one revolution, {:.2} RHS/step, {} Jacobians, {} error-test failures",
        log.len(),
        rhs / steps,
        after.jacobian_evaluations - before.jacobian_evaluations,
        after.error_test_failures - before.error_test_failures
    );
    // Where the steps fall within a table interval: evenly if the tables' interpolation is
    // not what limits them.
    let mut within = [0usize; 10];
    for &(phi, _) in log {
        let f = (phi / tables.dphi).rem_euclid(1.0);
        within[((f * 10.0) as usize).min(9)] += 1;
    }
    eprintln!("  steps by position within a table interval (tenths): {within:?}");
    eprintln!("  phase in pitch [deg]   steps   share   mean h [s]   min h [s]");
    for b in 0..BINS {
        let lo = (b as f64 / BINS as f64 * pitch).to_degrees();
        let hi = ((b + 1) as f64 / BINS as f64 * pitch).to_degrees();
        eprintln!(
            "  {lo:6.2} - {hi:6.2}       {:6}   {:5.1} %   {:.2e}    {:.2e}",
            count[b],
            100.0 * count[b] as f64 / log.len() as f64,
            if count[b] > 0 {
                sum[b] / count[b] as f64
            } else {
                0.0
            },
            smallest[b]
        );
    }
}

fn benches(c: &mut Criterion) {
    let pump = PumpDefinition::reference();
    let parameters = ModelParameters::default();
    let tables = Arc::new(build_tables(&pump, parameters.table_step).unwrap());
    let mut rtols = vec![parameters.rtol];
    if let Ok(list) = std::env::var("GEARPUMP_HISTOGRAM_RTOL") {
        rtols.extend(list.split(',').filter_map(|r| r.trim().parse::<f64>().ok()));
    }
    for rtol in rtols {
        let p = ModelParameters {
            rtol,
            ..parameters.clone()
        };
        step_histogram(&pump, tables.clone(), p);
    }
    let mut group = c.benchmark_group("reference pump 1500 rev/min 200 bar");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(20));

    let mut model = PumpModel::with_tables(
        &pump,
        tables.clone(),
        parameters.clone(),
        reference_inputs(),
    )
    .unwrap();
    model.run_to_periodic_steady_state(20, 1e-4).unwrap();
    let period = TAU / reference_inputs().omega;
    group.bench_function("one revolution at periodic steady state", |b| {
        b.iter(|| {
            let t = model.time() + period;
            model.step_to(t).unwrap();
        })
    });
    group.bench_function("operating point to periodic steady state", |b| {
        b.iter(|| {
            let mut m = PumpModel::with_tables(
                &pump,
                tables.clone(),
                parameters.clone(),
                reference_inputs(),
            )
            .unwrap();
            m.run_to_periodic_steady_state(30, 1e-4).unwrap()
        })
    });
    group.finish();
}

criterion_group!(simulate, benches);
criterion_main!(simulate);
