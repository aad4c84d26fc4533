//! The geometric stage of the groove optimisation (issue 11: >= 1e4 designs in <= 10 s on
//! the 2-core machine). `exhaustive_search` is the whole Table 7 grid at 0.25 m_n (3276
//! groove evaluations, 1.13e8 8-parameter designs with the cross-plate constraint);
//! `plate_design` is one plate design evaluated from scratch (4 grooves, both gears), the
//! cost of a design without the search's separability. `simulated_evaluation` is one
//! evaluation of the simulation stage (tables of the design, short-circuit check, one run to
//! periodic steady state at 1500 rev/min, 200 bar).
use criterion::{criterion_group, criterion_main, Criterion};
use gearpump::config::Plate;
use gearpump::optimize::{
    exhaustive_search, Design, Evaluator, MeshWindow, ObjectiveWeights, ParameterSpace,
    SimulationSettings, WindowOptions,
};
use gearpump::PumpDefinition;

fn bench(c: &mut Criterion) {
    let pump = PumpDefinition::reference();
    let space = ParameterSpace::table7(0.25);
    let options = WindowOptions::default();
    let mut g = c.benchmark_group("optimize_geometric");
    g.sample_size(10);
    g.bench_function("mesh_window_setup", |b| {
        b.iter(|| MeshWindow::for_pump(&pump, &space, &options).unwrap())
    });
    let window = MeshWindow::for_pump(&pump, &space, &options).unwrap();
    g.bench_function("exhaustive_search_table7_0.25", |b| {
        b.iter(|| {
            exhaustive_search(&window, &space, &ObjectiveWeights::default(), 0.0, &|_| {}).unwrap()
        })
    });
    let reference = Design::from_pump(&pump).unwrap();
    g.bench_function("plate_design", |b| {
        b.iter(|| window.plate(Plate::Front, &reference.front))
    });
    g.finish();
    let mut g = c.benchmark_group("optimize_simulation");
    g.sample_size(10);
    let evaluator = Evaluator::new(&pump, SimulationSettings::default()).unwrap();
    g.bench_function("simulated_evaluation", |b| {
        b.iter(|| evaluator.evaluate(&reference))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
