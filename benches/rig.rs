//! Real-time factor (simulated time over wall time) of the coupled rig at 1500 rev/min:
//! the reference pump delivering into the default delivery line (1 m, 10 mm bore, 20
//! reaches, 1.72 mm orifice; grid step 41 us, wave time 0.82 ms), one revolution (40 ms)
//! from the steady start per iteration.
//!
//! * `rust_rig`: `rig::run_rig`, pump and line coupled in Rust at every grid step.
//! * `fmus_tlm_step_*`: GearPump.fmu + DeliveryLine.fmu imported with the `fmi` crate and
//!   stepped by `fmu::run_coupled` in TLM mode at 1 and 8 grid steps per communication step
//!   Each iteration imports both FMUs afresh (unzip, dlopen of a new copy of the library,
//!   whose surface-table cache is therefore empty: the pump builds its tables at
//!   initialisation); criterion's time includes that, the "stepping" figure printed at the
//!   end is the coupled stepping loop alone (`CoupledResult::wall_time_s`).
//!
//! Run: `cargo bench --bench rig`; the real-time factors are printed at the end.

use criterion::{criterion_group, criterion_main, Criterion};
use gearpump::fmu::{default_library, package_line_fmu, package_pump_fmu, run_coupled};
use gearpump::fmu::{CoupledSettings, Coupling};
use gearpump::geometry::build_tables;
use gearpump::line::LineParams;
use gearpump::model::ModelParameters;
use gearpump::rig::{rig_line, run_rig, RigSettings};
use gearpump::PumpDefinition;
use std::f64::consts::TAU;
use std::sync::Arc;
use std::time::{Duration, Instant};

fn bench(c: &mut Criterion) {
    let pump = PumpDefinition::reference();
    let parameters = ModelParameters::default();
    let tables = Arc::new(build_tables(&pump, parameters.table_step).unwrap());
    let omega = 1500.0 * TAU / 60.0;
    let period = TAU / omega;
    let settings = RigSettings {
        omega,
        p_inlet: 1.12e5,
        p_tank: 1e5,
        line: LineParams::default(),
        settle_revolutions: 0,
        record_revolutions: 1,
        model: parameters,
    };
    let lib = default_library().expect("target/release/libgearpump.so: run cargo build --release");
    let dir = std::env::temp_dir().join(format!("gearpump-rig-bench-{}", std::process::id()));
    let pump_fmu = package_pump_fmu(&pump, &lib, &dir).unwrap();
    let line_fmu = package_line_fmu(&lib, &dir).unwrap();
    let (line, q0) = rig_line(&pump, &tables, &settings);
    let dt = line.length_m / (line.reaches as f64 * line.wave_speed_m_s());

    let mut g = c.benchmark_group("rig");
    g.sample_size(10);
    g.warm_up_time(Duration::from_secs(1));
    g.measurement_time(Duration::from_secs(10));
    let mut figures = Vec::new();
    // `run` returns the wall time of its stepping loop [s].
    let mut timed =
        |name: String, g: &mut criterion::BenchmarkGroup<_>, run: &mut dyn FnMut() -> f64| {
            let (mut total, mut count, mut stepping) = (Duration::ZERO, 0u32, 0.0);
            g.bench_function(&name, |b| {
                b.iter_custom(|iters| {
                    let start = Instant::now();
                    for _ in 0..iters {
                        stepping += run();
                    }
                    let e = start.elapsed();
                    total += e;
                    count += iters as u32;
                    e
                })
            });
            let n = count as f64;
            figures.push((
                name,
                period / (total.as_secs_f64() / n),
                period / (stepping / n),
            ));
        };
    timed("rust_rig".into(), &mut g, &mut || {
        run_rig(&pump, tables.clone(), &settings)
            .unwrap()
            .wall_time_s
    });
    for grid_steps in [1.0, 8.0] {
        let s = CoupledSettings {
            coupling: Coupling::Tlm,
            omega,
            p_inlet: 1.12e5,
            p_tank: 1e5,
            line: line.clone(),
            initial_flow: q0,
            step: grid_steps * dt,
            settle: 0.0,
            record: period,
        };
        timed(format!("fmus_tlm_step_{grid_steps}dt"), &mut g, &mut || {
            let r = run_coupled(&pump_fmu, &line_fmu, &s).unwrap();
            assert!(r.failure.is_none(), "{:?}", r.failure);
            r.wall_time_s
        });
    }
    g.finish();
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    for (name, whole, stepping) in figures {
        println!(
            "{name}: real-time factor (simulated / wall time, {cores} cores) {whole:.4} per iteration, {stepping:.4} stepping only"
        );
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
