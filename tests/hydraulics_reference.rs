//! The hydraulic model on the reference pump (the hydraulic oracles of docs/design.md).

mod common;

use common::{balance, Gaps};
use gearpump::geometry::build_tables;
use gearpump::model::{Inputs, ModelParameters, PumpModel, RevolutionStats};
use gearpump::PumpDefinition;
use std::f64::consts::TAU;
use std::sync::Arc;

fn inputs(rpm: f64, p_in_bar: f64, p_out_bar: f64) -> Inputs {
    Inputs {
        p_inlet: p_in_bar * 1e5,
        p_outlet: p_out_bar * 1e5,
        omega: rpm * TAU / 60.0,
    }
}

/// Run to periodic steady state (at most `revs` revolutions) and return the last revolution.
fn run(
    pump: &PumpDefinition,
    parameters: ModelParameters,
    inputs: Inputs,
    revs: u64,
) -> (RevolutionStats, PumpModel) {
    let tables = Arc::new(build_tables(pump, parameters.table_step).unwrap());
    let mut m = PumpModel::with_tables(pump, tables, parameters, inputs).unwrap();
    m.run_to_periodic_steady_state(revs, 1e-4).unwrap();
    (m.last_revolution().unwrap().clone(), m)
}

/// Compare the model's side and radial leakage with `Gaps::at` at six instants over the
/// next tooth period and return the mean radial (drain) flow [m3/s].
fn leakage_over_a_tooth_period(m: &mut PumpModel, gaps: &Gaps, rev: &RevolutionStats) -> f64 {
    let period = rev.duration / gaps.teeth as f64;
    let (mut side_ratio, mut radial_ratio, mut drain) = (Vec::new(), Vec::new(), 0.0);
    let t0 = m.time();
    for i in 1..=6 {
        let o = *m.step_to(t0 + i as f64 * period / 6.0).unwrap();
        let (side, radial) = gaps.at(&m.chamber_pressures());
        side_ratio.push(o.side_leakage / side);
        radial_ratio.push(o.radial_leakage / radial);
        drain += radial / 6.0;
    }
    eprintln!("model / Poiseuille: side {side_ratio:?}, radial {radial_ratio:?}");
    for r in side_ratio {
        assert!(
            (r - 1.0).abs() < 1e-3,
            "side leakage: model / Poiseuille {r}"
        );
    }
    for r in radial_ratio {
        assert!(
            (r - 1.0).abs() < 1e-6,
            "radial leakage: model / Poiseuille {r}"
        );
    }
    drain
}

#[test]
fn reference_point_mass_balance_and_efficiency() {
    let pump = PumpDefinition::reference();
    let i = inputs(1500.0, 1.12, 200.0);
    let (rev, mut m) = run(&pump, ModelParameters::default(), i, 8);
    eprintln!("1500 rev/min, 200 bar: {rev:?}\n{:?}", m.statistics());
    assert!(
        rev.mass_balance_error.abs() < 1e-6,
        "mass balance {:e}",
        rev.mass_balance_error
    );
    assert!(rev.min_chamber_pressure > 0.0);
    assert!(rev.mean_torque > 0.0);
    let gaps = Gaps::of(&pump);
    let drain = leakage_over_a_tooth_period(&mut m, &gaps, &rev);
    let omega = TAU / rev.duration;
    let (eta, compression, couette, drain) = balance(
        &pump,
        m.tables(),
        &gaps,
        omega,
        i.p_inlet,
        i.p_outlet,
        drain,
    );
    eprintln!(
        "eta_v {} against the balance {eta}: compression {compression:.5}, Couette \
         {couette:.5}, drain {drain:.5} of D n",
        rev.volumetric_efficiency
    );
    // The balance leaves out only losses (the inlet end of the sealed chain, and the
    // displaced volume exchanged across the mesh that the leak-free test below measures,
    // 5e-4 to 2e-3 of D n depending on the fluid's stiffness): the model is below it, by
    // less than 15 % of the loss (measured 2.6e-3 of 2.65e-2).
    let below = eta - rev.volumetric_efficiency;
    assert!(
        below > 0.0 && below < 4e-3,
        "volumetric efficiency {} against the balance {eta}",
        rev.volumetric_efficiency
    );
}

#[test]
fn without_leakage_and_with_a_stiff_fluid_the_flow_tends_to_displacement_times_speed() {
    let mut pump = PumpDefinition::reference();
    pump.housing.tip_gap_um = 0.0;
    pump.housing.lateral_gap_um = 0.0;
    pump.fluid.bulk_modulus_pressure_coefficient = 0.0;
    pump.fluid.air_volume_fraction = 1e-6;
    let mut errors = Vec::new();
    for beta_bar in [1e4, 1e5, 1e6] {
        pump.fluid.bulk_modulus_bar = beta_bar;
        let (rev, m) = run(
            &pump,
            ModelParameters::default(),
            inputs(1000.0, 1.12, 100.0),
            8,
        );
        let ideal = m.displacement() / rev.duration;
        errors.push(rev.mean_delivery_flow / ideal - 1.0);
    }
    eprintln!("leak-free: Q/(D n) - 1 = {errors:?} for beta = 1e4, 1e5, 1e6 bar");
    // What is left is mostly the compression of the delivered fluid (Q is measured at the
    // outlet density), falling with 1/beta; measured -1.3e-2, -2.2e-3, -6.7e-4. The part
    // that does not fall with beta (~5e-4) is displaced volume exchanged across the mesh.
    assert!(errors[2].abs() < 1e-3, "{errors:?}");
    assert!(errors[0].abs() > errors[1].abs() && errors[1].abs() > errors[2].abs());
}

#[test]
fn volumetric_efficiency_falls_with_pressure_and_rises_with_speed() {
    let pump = PumpDefinition::reference();
    let p = ModelParameters::default();
    let eta = |rpm: f64, bar: f64| {
        run(&pump, p.clone(), inputs(rpm, 1.12, bar), 6)
            .0
            .volumetric_efficiency
    };
    let (low, mid, high) = (eta(1500.0, 50.0), eta(1500.0, 150.0), eta(1500.0, 250.0));
    eprintln!("1500 rev/min: eta_v {low} (50 bar) {mid} (150 bar) {high} (250 bar)");
    assert!(low > mid && mid > high);
    let (slow, fast) = (eta(1000.0, 200.0), eta(2200.0, 200.0));
    eprintln!("200 bar: eta_v {slow} (1000 rev/min) {fast} (2200 rev/min)");
    assert!(fast > slow);
}

#[test]
fn starved_inlet_at_high_speed_stays_physical() {
    let pump = PumpDefinition::reference();
    let (rev, mut m) = run(
        &pump,
        ModelParameters::default(),
        inputs(3500.0, 0.8, 200.0),
        4,
    );
    eprintln!("3500 rev/min, 0.8 bar inlet: {rev:?}");
    assert!(rev.min_chamber_pressure > 0.0);
    // The flow: the displaced volume less compression, Couette and drain (`balance`), to
    // within what the starved chambers of the mesh fail to fill.
    let gaps = Gaps::of(&pump);
    let drain = leakage_over_a_tooth_period(&mut m, &gaps, &rev);
    let i = inputs(3500.0, 0.8, 200.0);
    let omega = TAU / rev.duration;
    let (eta, ..) = balance(
        &pump,
        m.tables(),
        &gaps,
        omega,
        i.p_inlet,
        i.p_outlet,
        drain,
    );
    let q = m.displacement() / rev.duration * eta;
    eprintln!("flow {} against the balance {q}", rev.mean_delivery_flow);
    // Below the balance, as at the reference point (measured -3.1e-3).
    let below = 1.0 - rev.mean_delivery_flow / q;
    assert!(
        below > 0.0 && below < 6e-3,
        "{} against {q}",
        rev.mean_delivery_flow
    );
}

#[test]
fn mean_flow_is_independent_of_the_tolerance() {
    let pump = PumpDefinition::reference();
    let at = |rtol: f64| {
        let p = ModelParameters {
            rtol,
            ..Default::default()
        };
        run(&pump, p, inputs(1500.0, 1.12, 200.0), 6).0
    };
    let (coarse, fine) = (at(1e-6), at(1e-7));
    let dq = fine.mean_delivery_flow / coarse.mean_delivery_flow - 1.0;
    let de = fine.volumetric_efficiency - coarse.volumetric_efficiency;
    eprintln!("rtol 1e-6 -> 1e-7: mean flow changes by {dq:e}, eta_v by {de:e}");
    assert!(dq.abs() < 1e-3 && de.abs() < 1e-3);
}

#[test]
fn restoring_a_saved_state_reproduces_the_continuation_exactly() {
    let pump = PumpDefinition::reference();
    let p = ModelParameters::default();
    let tables = Arc::new(build_tables(&pump, p.table_step).unwrap());
    let mut m = PumpModel::with_tables(&pump, tables, p, inputs(1500.0, 1.12, 200.0)).unwrap();
    m.step_to(0.004).unwrap();
    let saved = m.save_state();
    let first: Vec<_> = (1..=20)
        .map(|i| *m.step_to(0.004 + i as f64 * 1e-4).unwrap())
        .collect();
    let pressures = m.chamber_pressures();
    m.restore_state(&saved).unwrap();
    let again: Vec<_> = (1..=20)
        .map(|i| *m.step_to(0.004 + i as f64 * 1e-4).unwrap())
        .collect();
    assert_eq!(first, again);
    assert_eq!(pressures, m.chamber_pressures());
}

#[test]
fn a_serialized_state_continues_identically_in_the_original_and_in_a_fresh_model() {
    let pump = PumpDefinition::reference();
    let p = ModelParameters::default();
    let tables = Arc::new(build_tables(&pump, p.table_step).unwrap());
    let new_model = || {
        PumpModel::with_tables(
            &pump,
            tables.clone(),
            p.clone(),
            inputs(1500.0, 1.12, 200.0),
        )
    };
    let mut original = new_model().unwrap();
    original.step_to(0.004).unwrap();
    let bytes = original.serialize_state();
    let mut fresh = new_model().unwrap();
    fresh.deserialize_state(&bytes).unwrap();
    for i in 1..=50 {
        let t = 0.004 + i as f64 * 1e-4;
        let a = *original.step_to(t).unwrap();
        let b = *fresh.step_to(t).unwrap();
        assert_eq!(a, b, "step {i}");
    }
    assert_eq!(original.chamber_pressures(), fresh.chamber_pressures());
}
