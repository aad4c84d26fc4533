//! Real-time factor of GearPump.fmu: simulated time over wall time when the packaged FMU,
//! imported with the `fmi` crate, is stepped at 1500 rev/min and 200 bar with communication
//! steps of 1e-5, 1e-4 and 1e-3 s. Each iteration restores the FMU state saved after the
//! first revolution (past the start-up transient) and simulates SPAN seconds; criterion
//! reports the wall time per SPAN, and the real-time factor SPAN / wall time is printed.
//! `model_direct` is the same span with `PumpModel` called directly (the cost of the FMI
//! layer is the difference). `source_level_*`: the same FMU at `fidelity = source` and
//! `mean` (a table of 1500 rev/min x 100, 250 bar, 10 harmonics identified first, some
//! 20 s), stepped at 1e-4 s over SOURCE_SPAN; their real-time factor is printed on the wall
//! time and on the stepping thread's CPU time (Linux), the cost on a shared machine.

use criterion::{criterion_group, criterion_main, Criterion};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, FmuState, InstanceCS};
use gearpump::fmu::{default_library, package_pump_fmu, package_pump_fmu_with_source};
use gearpump::geometry::build_tables;
use gearpump::model::{Inputs, ModelParameters, PumpModel};
use gearpump::variables::vr;
use gearpump::PumpDefinition;
use std::f64::consts::TAU;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Simulated span per iteration [s]: a quarter revolution, 3 tooth periods.
const SPAN: f64 = 0.01;
const WARM_UP: f64 = 0.04;
/// Simulated span per iteration of the source levels [s].
const SOURCE_SPAN: f64 = 1.0;

fn rig() -> Inputs {
    Inputs {
        p_inlet: 1.12e5,
        p_outlet: 200e5,
        omega: 1500.0 * TAU / 60.0,
    }
}

/// CPU time of the calling thread \[ns\] (Linux: the first field of
/// /proc/thread-self/schedstat), `None` where there is none. On a shared machine the wall
/// time counts the time the thread waits for a core; the CPU time is the cost.
fn thread_cpu_ns() -> Option<u64> {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

/// The timed loop of every FMU benchmark: `iters` spans of `n` steps of `step` from the
/// state `saved` at time `t0`, one fmi2DoStep and one fmi2GetReal of two outputs per step
/// (what a master does at least); the restores are not timed. The wall time is returned,
/// the thread's CPU time added to `cpu_ns`.
fn time_spans(
    inst: &mut InstanceCS,
    saved: &FmuState,
    t0: f64,
    step: f64,
    n: usize,
    iters: u64,
    cpu_ns: &mut Option<u64>,
) -> Duration {
    let mut q = [0.0; 2];
    let mut elapsed = Duration::ZERO;
    for _ in 0..iters {
        inst.set_fmu_state(saved);
        let cpu = thread_cpu_ns();
        let start = Instant::now();
        let mut t = t0;
        for _ in 0..n {
            inst.do_step(t, step, true).unwrap();
            inst.get_real(&[vr::OUTLET_Q, vr::SHAFT_TAU], &mut q)
                .unwrap();
            t += step;
        }
        elapsed += start.elapsed();
        *cpu_ns = match (*cpu_ns, cpu, thread_cpu_ns()) {
            (Some(total), Some(a), Some(b)) => Some(total + (b - a)),
            _ => None,
        };
    }
    elapsed
}

fn bench(c: &mut Criterion) {
    let lib = default_library().expect("target/release/libgearpump.so: run cargo build --release");
    let dir = std::env::temp_dir().join(format!("gearpump-fmu-bench-{}", std::process::id()));
    let path = package_pump_fmu(&PumpDefinition::reference(), &lib, &dir).unwrap();
    let import: Fmi2Import = fmi::import::from_path(&path).unwrap();
    let mut g = c.benchmark_group("fmu");
    g.sample_size(10);
    g.warm_up_time(Duration::from_secs(1));
    g.measurement_time(Duration::from_secs(8));
    let mut figures = Vec::new();
    for step in [1e-5, 1e-4, 1e-3] {
        let mut inst = import.instantiate_cs("bench", false, false).unwrap();
        inst.setup_experiment(None, 0.0, None).unwrap();
        let i = rig();
        inst.set_real(
            &[vr::INLET_P, vr::OUTLET_P, vr::SHAFT_W],
            &[i.p_inlet, i.p_outlet, i.omega],
        )
        .unwrap();
        inst.enter_initialization_mode().unwrap();
        inst.exit_initialization_mode().unwrap();
        let n_warm = (WARM_UP / step).round() as usize;
        let mut t = 0.0;
        for _ in 0..n_warm {
            inst.do_step(t, step, true).unwrap();
            t += step;
        }
        let saved = inst.get_fmu_state().unwrap();
        let n = (SPAN / step).round() as usize;
        let mut total = Duration::ZERO;
        let mut count = 0u64;
        let mut cpu = Some(0);
        g.bench_function(format!("span_0.01s_step_{step:e}"), |b| {
            b.iter_custom(|iters| {
                let elapsed = time_spans(&mut inst, &saved, t, step, n, iters, &mut cpu);
                total += elapsed;
                count += iters;
                elapsed
            })
        });
        if count > 0 {
            figures.push((step, SPAN / (total.as_secs_f64() / count as f64)));
        }
    }

    let mut source_figures = Vec::new();
    let mut source_cpu_figures = Vec::new();
    {
        let pump = PumpDefinition::reference();
        let tables = Arc::new(build_tables(&pump, ModelParameters::default().table_step).unwrap());
        let settings = gearpump::source::IdentifySettings::default();
        let table = gearpump::source::identify_grid(
            &pump,
            tables,
            &[rig().omega],
            &[100e5, 250e5],
            &settings,
            false,
            &|| {},
        )
        .unwrap();
        // The evaluator alone (no FMI): what the FMI layer adds is the difference.
        let table = Arc::new(table);
        for ripple in [true, false] {
            let mut s = gearpump::source::NortonSource::new(
                table.clone(),
                ripple,
                rig().p_inlet,
                rig().p_outlet,
                rig().omega,
            )
            .unwrap();
            let outlet = gearpump::source::OutletStep::Pressure {
                start: rig().p_outlet,
                end: rig().p_outlet,
            };
            let n = (SOURCE_SPAN / 1e-4).round() as usize;
            let (mut total, mut count) = (Duration::ZERO, 0u64);
            g.bench_function(
                format!("norton_direct_ripple_{ripple}_span_1s_step_1e-4"),
                |b| {
                    b.iter_custom(|iters| {
                        let start = Instant::now();
                        for _ in 0..iters {
                            for _ in 0..n {
                                std::hint::black_box(
                                    s.step(1e-4, rig().omega, rig().p_inlet, outlet).unwrap(),
                                );
                            }
                        }
                        let e = start.elapsed();
                        total += e;
                        count += iters;
                        e
                    })
                },
            );
            if count > 0 {
                source_figures.push((
                    if ripple {
                        "source, evaluator alone"
                    } else {
                        "mean, evaluator alone"
                    },
                    SOURCE_SPAN / (total.as_secs_f64() / count as f64),
                ));
            }
        }
        let table = (*table).clone();
        let dir = dir.join("source");
        let path = package_pump_fmu_with_source(&pump, &lib, &dir, Some(&table)).unwrap();
        let import: Fmi2Import = fmi::import::from_path(&path).unwrap();
        for level in ["source", "mean"] {
            let mut inst = import.instantiate_cs("bench", false, false).unwrap();
            inst.setup_experiment(None, 0.0, None).unwrap();
            let i = rig();
            inst.set_string(&[vr::FIDELITY], &[std::ffi::CString::new(level).unwrap()])
                .unwrap();
            inst.set_real(
                &[vr::INLET_P, vr::OUTLET_P, vr::SHAFT_W],
                &[i.p_inlet, i.p_outlet, i.omega],
            )
            .unwrap();
            inst.enter_initialization_mode().unwrap();
            inst.exit_initialization_mode().unwrap();
            let step = 1e-4;
            let saved = inst.get_fmu_state().unwrap();
            let n = (SOURCE_SPAN / step).round() as usize;
            let (mut total, mut count, mut cpu) = (Duration::ZERO, 0u64, Some(0));
            g.bench_function(format!("source_level_{level}_span_1s_step_1e-4"), |b| {
                b.iter_custom(|iters| {
                    let elapsed = time_spans(&mut inst, &saved, 0.0, step, n, iters, &mut cpu);
                    total += elapsed;
                    count += iters;
                    elapsed
                })
            });
            if count > 0 {
                source_figures.push((level, SOURCE_SPAN / (total.as_secs_f64() / count as f64)));
                if let Some(ns) = cpu {
                    source_cpu_figures
                        .push((level, SOURCE_SPAN / (ns as f64 * 1e-9 / count as f64)));
                }
            }
        }
    }

    let pump = PumpDefinition::reference();
    let parameters = ModelParameters::default();
    let tables = Arc::new(build_tables(&pump, parameters.table_step).unwrap());
    let mut model = PumpModel::with_tables(&pump, tables, parameters, rig()).unwrap();
    let step = 1e-4;
    let mut t = 0.0;
    for _ in 0..(WARM_UP / step).round() as usize {
        t += step;
        model.step_to(t).unwrap();
    }
    let saved = model.save_state();
    let (mut total, mut count) = (Duration::ZERO, 0u64);
    g.bench_function("model_direct_span_0.01s_step_1e-4", |b| {
        b.iter_custom(|iters| {
            let mut elapsed = Duration::ZERO;
            for _ in 0..iters {
                model.restore_state(&saved).unwrap();
                let start = Instant::now();
                let mut tt = t;
                for _ in 0..(SPAN / step).round() as usize {
                    tt += step;
                    model.step_to(tt).unwrap();
                }
                elapsed += start.elapsed();
            }
            total += elapsed;
            count += iters;
            elapsed
        })
    });
    g.finish();
    let cores = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    eprintln!("\nreal-time factor (simulated / wall time), 1500 rev/min, 200 bar, {cores} cores:");
    for (step, rtf) in figures {
        eprintln!("  FMU, communication step {step:e} s: {rtf:.3}");
    }
    for (level, rtf) in source_figures {
        eprintln!("  FMU at fidelity = {level}, communication step 1e-4 s: {rtf:.0}");
    }
    for (level, rtf) in source_cpu_figures {
        eprintln!(
            "  FMU at fidelity = {level}, communication step 1e-4 s, on the thread's CPU time: {rtf:.0}"
        );
    }
    if count > 0 {
        eprintln!(
            "  PumpModel directly, step 1e-4 s: {:.3}",
            SPAN / (total.as_secs_f64() / count as f64)
        );
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
