//! The pump coupled to the thesis's delivery line and 1.72 mm orifice (issue 6 item 4).

use gearpump::geometry::build_tables;
use gearpump::line::LineParams;
use gearpump::model::ModelParameters;
use gearpump::rig::{orifice_upstream_pressure, run_rig, RigSettings};
use gearpump::PumpDefinition;
use std::f64::consts::TAU;
use std::sync::Arc;

#[test]
fn rig_mean_pressure_follows_the_orifice_and_the_ripple_is_at_tooth_passing() {
    let pump = PumpDefinition::reference();
    let parameters = ModelParameters::default();
    let tables = Arc::new(build_tables(&pump, parameters.table_step).unwrap());
    let settings = RigSettings {
        omega: 1500.0 * TAU / 60.0,
        p_inlet: 1.12e5,
        p_tank: 1.0e5,
        line: LineParams::default(),
        settle_revolutions: 4,
        record_revolutions: 2,
        model: parameters,
    };
    let r = run_rig(&pump, tables, &settings).unwrap();
    let line = &settings.line;
    let rho = gearpump::fluid::Fluid::from_config(&pump.fluid)
        .density(r.mean_delivery_pressure)
        .rho;
    let expected = orifice_upstream_pressure(
        r.mean_flow,
        line.orifice_diameter_m,
        line.discharge_coefficient,
        rho,
        settings.p_tank,
    );
    eprintln!(
        "rig: mean delivery {:.2} bar (orifice equation {:.2} bar), flow {:.3} L/min, tap ripple {:.2} bar p-p, \
         fundamental {:.1} Hz (z n = {:.1} Hz), harmonics {:?} bar, wall {:.1} s",
        r.mean_delivery_pressure / 1e5,
        expected / 1e5,
        r.mean_flow * 6e4,
        r.tap_ripple_peak_to_peak / 1e5,
        r.ripple_fundamental,
        r.tooth_passing_frequency,
        r.harmonics.map(|h| (h / 1e1).round() / 1e4),
        r.wall_time_s
    );
    assert!((r.mean_delivery_pressure / expected - 1.0).abs() < 0.02);
    // The ripple is a harmonic series of the tooth-passing frequency z n. With identical
    // gears and zero backlash (dual-flank contact) the model is symmetric under G <-> N with
    // half a pitch of rotation, so the odd harmonics cancel and the fundamental is 2 z n.
    assert!(
        (r.ripple_fundamental / (2.0 * r.tooth_passing_frequency) - 1.0).abs() < 0.02,
        "{} Hz against 2 z n = {} Hz",
        r.ripple_fundamental,
        2.0 * r.tooth_passing_frequency
    );
    assert!(r.harmonics[1] > 10.0 * r.harmonics[0], "{:?}", r.harmonics);
    // Measured: 0.0005 bar at z n against 3.37 bar at 2 z n.
    assert!(r.harmonics[0] < 0.01 * r.harmonics[1], "{:?}", r.harmonics);
    // Peak to peak against the harmonics: a signal within a band pp wide has no Fourier
    // amplitude above (4 / pi) pp / 2 (the square wave's), so pp >= (pi / 2) max a_k; and a
    // harmonic series of z n is within 2 sum a_k peak to peak (what the five harmonics
    // leave out and the line's own transients are the margin).
    let pp = r.tap_ripple_peak_to_peak;
    let (largest, sum) = (
        r.harmonics.iter().cloned().fold(0.0, f64::max),
        r.harmonics.iter().sum::<f64>(),
    );
    eprintln!(
        "rig: peak to peak {pp:.0} Pa, (pi / 2) max a_k {:.0} Pa, 2 sum a_k {:.0} Pa",
        std::f64::consts::FRAC_PI_2 * largest,
        2.0 * sum
    );
    assert!(
        pp >= std::f64::consts::FRAC_PI_2 * largest,
        "{pp} vs {:?}",
        r.harmonics
    );
    assert!(pp <= 1.2 * 2.0 * sum, "{pp} vs {:?}", r.harmonics);
}

/// With backlash (0.1 mm on the reference pump: single-flank contact) the G <-> N symmetry
/// of the dual-flank pump is broken: the tap ripple has its fundamental at z n, and that
/// line is the strongest of the harmonic series.
#[test]
fn rig_ripple_of_a_pump_with_backlash_has_its_fundamental_at_tooth_passing() {
    let mut pump = PumpDefinition::reference();
    pump.gears.backlash_mm = 0.1;
    let parameters = ModelParameters::default();
    let tables = Arc::new(build_tables(&pump, parameters.table_step).unwrap());
    let settings = RigSettings {
        omega: 1500.0 * TAU / 60.0,
        p_inlet: 1.12e5,
        p_tank: 1.0e5,
        line: LineParams::default(),
        settle_revolutions: 4,
        record_revolutions: 2,
        model: parameters,
    };
    let r = run_rig(&pump, tables, &settings).unwrap();
    eprintln!(
        "rig, backlash 0.1 mm: mean delivery {:.2} bar, flow {:.3} L/min, tap ripple {:.2} bar p-p, \
         fundamental {:.1} Hz (z n = {:.1} Hz), harmonics {:?} bar, wall {:.1} s",
        r.mean_delivery_pressure / 1e5,
        r.mean_flow * 6e4,
        r.tap_ripple_peak_to_peak / 1e5,
        r.ripple_fundamental,
        r.tooth_passing_frequency,
        r.harmonics.map(|h| (h / 1e1).round() / 1e4),
        r.wall_time_s
    );
    assert!(
        (r.ripple_fundamental / r.tooth_passing_frequency - 1.0).abs() < 0.02,
        "{} Hz vs z n = {} Hz",
        r.ripple_fundamental,
        r.tooth_passing_frequency
    );
    // The line at z n is a real line, not leakage of the others: above a fifth of the
    // strongest (2 z n, which the line's response favours at the tap) and above 5 % of the
    // peak-to-peak ripple (measured 2.62 bar at z n, 7.89 bar at 2 z n, 21.3 bar p-p). The
    // dual-flank reference pump has below 1 % of its 2 z n line at z n.
    let strongest = r.harmonics.iter().cloned().fold(0.0, f64::max);
    assert!(r.harmonics[0] > 0.2 * strongest, "{:?}", r.harmonics);
    assert!(
        r.harmonics[0] > 0.05 * r.tap_ripple_peak_to_peak,
        "{} vs {} p-p",
        r.harmonics[0],
        r.tap_ripple_peak_to_peak
    );
}
