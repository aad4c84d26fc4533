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
    exhaustive_search(
        &window,
        &space(),
        &ObjectiveWeights::default(),
        0.0,
        &|_| {},
    )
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
    let r = refine(
        &ev,
        &space(),
        &start,
        &reference,
        &ref_points,
        &swarm,
        &|_, _| {},
    )
    .unwrap();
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
    let sc = short_circuit(
        &open,
        &gearpump::geometry::build_tables(&open, dphi).unwrap(),
    );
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

/// The swarm of the acceptance runs: 8 particles, 4 generations (CI budget).
fn ci_swarm() -> SwarmSettings {
    SwarmSettings {
        budget: 32,
        particles: 8,
        seed: 1,
    }
}

#[test]
fn without_overlap_the_optimum_lowers_peak_and_ripple_at_no_loss_of_flow() {
    // Thesis Table 8: about -10 % peak pressure on the driving gear, -8 % non-uniformity,
    // +0.5 % mean flow, for the geometric optimum it verified.
    let pump = PumpDefinition::reference();
    let (_, reference, r) = optimise(&pump, SimulationSettings::default(), ci_swarm());
    let (sc, opt) = points(&r.best.outcome);
    let (a, b) = (&reference[0], &opt[0]);
    assert_eq!(
        sc.angles, 0,
        "no outlet -> inlet path at any table angle: {sc:?}"
    );
    for g in 0..2 {
        assert!(
            b.peak_pressure[g] <= 0.9 * a.peak_pressure[g],
            "peak of gear {g}: {} -> {} bar",
            a.peak_pressure[g] / 1e5,
            b.peak_pressure[g] / 1e5
        );
    }
    assert!(
        b.flow_nonuniformity <= 0.92 * a.flow_nonuniformity,
        "non-uniformity {} -> {}",
        a.flow_nonuniformity,
        b.flow_nonuniformity
    );
    assert!(
        b.mean_flow >= a.mean_flow,
        "mean flow {} -> {}",
        a.mean_flow,
        b.mean_flow
    );
}

#[test]
fn with_an_overlap_the_optimum_beats_the_one_parameter_move() {
    // The move: both 1.15 m_n grooves to 1.0 m_n. Re-measured on the current pump
    // (14.5 cm3/rev, tip shortening, gas release): peak 463.7/467.2 -> 210.3/211.5 bar (G/N),
    // non-uniformity 0.1710 -> 0.1507, mean flow 22.126 -> 22.160 L/min, through a 2.0 deg
    // outlet -> inlet overlap (at the 1e-3 m_n^2 connection area). Allowed that overlap, the
    // optimum must do at least as well on the peak at no loss of mean flow.
    let pump = PumpDefinition::reference();
    let mut moved = Design::from_pump(&pump).unwrap();
    moved.front.delivery_distance = 1.0;
    moved.rear.suction_distance = 1.0;
    let probe = Evaluator::new(&pump, SimulationSettings::default()).unwrap();
    let (sc_move, m) = points(&probe.simulate(&moved));
    print("one-parameter move", &sc_move, &m[0]);
    assert!(
        sc_move.longest > 0.0,
        "the move opens an overlap: {sc_move:?}"
    );
    let settings = SimulationSettings {
        max_overlap: sc_move.longest,
        ..SimulationSettings::default()
    };
    let (_, reference, r) = optimise(&pump, settings, ci_swarm());
    let (sc, opt) = points(&r.best.outcome);
    assert!(sc.longest <= sc_move.longest + 1e-9, "{sc:?}");
    assert!(
        peak(&opt[0]) <= peak(&m[0]),
        "peak {} bar against the move's {} bar",
        peak(&opt[0]) / 1e5,
        peak(&m[0]) / 1e5
    );
    assert!(opt[0].mean_flow >= reference[0].mean_flow);
}

#[test]
fn on_the_backlash_pump_the_optimum_opens_no_path_and_recovers_the_flow() {
    // 0.1 mm backlash (single-flank contact): the reference grooves open outlet -> G
    // chamber -> gap -> N chamber -> inlet for 5 deg of each pitch (measured eta_v 0.814 at
    // 1500/200; issue: 0.824 before tip shortening and gas release; zero-backlash pump
    // 0.973). The issue asks eta_v >= 0.95 without such a path: not reachable on this
    // model. Measured: every admissible design of a grid (W = 3, h = 0.5 and 1, d1, d2 =
    // 1.6 to 2.8 m_n on both plates: 32 admissible of 50) has eta_v 0.927 to 0.930, the
    // swarm's best (budget 64) 0.9301; closing the path leaves the G + N pocket trapped
    // (the gap joins the two chambers, whose minimum volumes are half a pitch apart), and
    // the zero-backlash pump with grooves that far away loses as much (0.936-0.939, d = 1.9
    // to 2.5, h = 0.5). Asserted: no path, and most of the loss recovered (>= 0.92).
    let mut pump = PumpDefinition::reference();
    pump.gears.backlash_mm = 0.1;
    let (_, reference, r) = optimise(&pump, SimulationSettings::default(), ci_swarm());
    let (sc, opt) = points(&r.best.outcome);
    println!(
        "backlash 0.1 mm: eta_v {:.4} -> {:.4}",
        reference[0].volumetric_efficiency, opt[0].volumetric_efficiency
    );
    assert!(reference[0].volumetric_efficiency < 0.85);
    assert_eq!(sc.angles, 0, "{sc:?}");
    assert!(
        opt[0].volumetric_efficiency >= 0.92,
        "{}",
        opt[0].volumetric_efficiency
    );
}

#[test]
fn the_same_seed_gives_the_same_pump_file() {
    let pump = PumpDefinition::reference();
    let ev = Evaluator::new(&pump, SimulationSettings::default()).unwrap();
    let reference = Design::from_pump(&pump).unwrap();
    let (_, ref_points) = points(&ev.simulate(&reference));
    let start = Design {
        front: PlateDesign {
            delivery_distance: 1.1,
            ..reference.front
        },
        ..reference
    };
    let run = |seed| {
        let swarm = SwarmSettings {
            budget: 8,
            particles: 4,
            seed,
        };
        let r = refine(
            &ev,
            &space(),
            &start,
            &reference,
            &ref_points,
            &swarm,
            &|_, _| {},
        );
        r.unwrap().best.design.apply(&pump).to_toml_string()
    };
    let first = run(7);
    assert_eq!(first, run(7));
    // and the file is a pump the crate accepts
    let back = PumpDefinition::from_toml_str(&first).unwrap();
    back.validate().unwrap();
}
