//! Issue 11, simulation stage: the relief grooves refined by argmin's particle swarm over
//! `PumpModel` runs (reference pump, 1500 rev/min, 1.12 -> 200 bar, `gearpump simulate`'s
//! model settings for every design), its constraints and its determinism.
//!
//! The budgets are small (CI: the file runs in well under 2 minutes on 2 cores); the CLI's
//! default budget is larger. Measured figures are printed (`-- --nocapture`).

use gearpump::optimize::*;
use gearpump::PumpDefinition;

fn space() -> ParameterSpace {
    ParameterSpace::table7(0.25)
}

/// The geometric stage's optimum of `pump` (thesis Eq. 92-93, no overlap).
fn geometric_optimum(pump: &PumpDefinition) -> Design {
    let window = MeshWindow::for_pump(pump, &space(), &WindowOptions::default()).unwrap();
    exhaustive_search(&window, &space(), &ObjectiveWeights::default(), 0.0, &|_| {})
        .unwrap()
        .design
}

fn points(o: &Outcome) -> (ShortCircuit, Vec<PointMetrics>) {
    match o {
        Outcome::Simulated {
            short_circuit,
            points,
        } => (*short_circuit, points.clone()),
        other => panic!("not simulated: {other:?}"),
    }
}

fn peak(p: &PointMetrics) -> f64 {
    p.peak_pressure[0].max(p.peak_pressure[1])
}

fn print(name: &str, sc: &ShortCircuit, p: &PointMetrics) {
    println!(
        "{name:<24} short circuit {:.2} deg, Q {:.4} L/min, eta_v {:.5}, delta {:.4}, peak G {:.1} \
         N {:.1} bar, min {:.3} bar",
        sc.longest.to_degrees(),
        p.mean_flow * 6e4,
        p.volumetric_efficiency,
        p.flow_nonuniformity,
        p.peak_pressure[0] / 1e5,
        p.peak_pressure[1] / 1e5,
        p.min_pressure / 1e5
    );
}

/// Both stages on `pump`: reference and geometric optimum simulated, then the swarm.
fn optimise(
    pump: &PumpDefinition,
    settings: SimulationSettings,
    swarm: SwarmSettings,
) -> (Evaluator, Vec<PointMetrics>, Refinement) {
    let ev = Evaluator::new(pump, settings).unwrap();
    let reference = Design::from_pump(pump).unwrap();
    let (sc, ref_points) = points(&ev.simulate(&reference));
    print("reference grooves", &sc, &ref_points[0]);
    let start = geometric_optimum(pump);
    let (sc, geo) = points(&ev.simulate(&start));
    print("geometric optimum", &sc, &geo[0]);
    println!("  geometric: {start:?}");
    let r = refine(&ev, &space(), &start, &reference, &ref_points, &swarm, &|_, _| {}).unwrap();
    let (sc, opt) = points(&r.best.outcome);
    print("simulation optimum", &sc, &opt[0]);
    println!(
        "  optimized: {:?}\n  {} evaluations, {} simulated, {} rejected, {} failed",
        r.best.design, r.evaluations, r.simulated, r.rejected, r.failed
    );
    (ev, ref_points, r)
}

#[test]
fn the_short_circuit_check_flags_a_path_and_passes_the_reference() {
    let pump = PumpDefinition::reference();
    let dphi = 0.25f64.to_radians();
    let tables = gearpump::geometry::build_tables(&pump, dphi).unwrap();
    let sc = short_circuit(&pump, &tables);
    assert_eq!(sc.angles, 0, "the reference grooves: {sc:?}");
    assert_eq!(sc.intrinsic, 0);
    // Both grooves of both plates reaching the line of centres (d1 = d2 = 0): the delivery
    // groove still feeds the chamber the suction groove already drains.
    let mut d = Design::from_pump(&pump).unwrap();
    for p in [&mut d.front, &mut d.rear] {
        p.delivery_distance = 0.0;
        p.suction_distance = 0.0;
    }
    let open = d.apply(&pump);
    let sc = short_circuit(&open, &gearpump::geometry::build_tables(&open, dphi).unwrap());
    println!("d = 0 grooves: {sc:?}");
    assert!(sc.angles > 0 && sc.longest > 1f64.to_radians(), "{sc:?}");
    // The backlash case: 0.1 mm, reference grooves -> G chamber -> gap -> N chamber.
    let mut b = pump.clone();
    b.gears.backlash_mm = 0.1;
    let sc = short_circuit(&b, &gearpump::geometry::build_tables(&b, dphi).unwrap());
    println!("0.1 mm backlash, reference grooves: {sc:?}");
    assert!(sc.angles > 0, "{sc:?}");
}

#[test]
fn grooves_beyond_the_plate_are_refused_before_any_simulation() {
    let pump = PumpDefinition::reference();
    let ev = Evaluator::new(&pump, SimulationSettings::default()).unwrap();
    let mut d = Design::from_pump(&pump).unwrap();
    assert_eq!(ev.limits.violation(&d), 0.0);
    // 3 + 2 m_n = 16.25 mm from the line of centres; the bores' cusp is at 11.9 mm.
    d.front.delivery_distance = 3.0;
    assert!(ev.limits.violation(&d) > 1.0);
    assert!(matches!(ev.evaluate(&d), Outcome::OutsidePlate(_)));
}
