//! The pump as a Norton source (`gearpump::source`) against the full model.
//!
//! One small table is identified per process (2 speeds x 2 pressures, 6 harmonics, the
//! cell centre checked): 1200 and 1800 rev/min, 60 and 230 bar. Circuits the
//! identification never saw (it holds the outlet at constant pressure): the rig's pump
//! coupled in TLM to a 3 m line with a 2 mm orifice at 1200 rev/min (a grid speed, about
//! 75 bar), and the thesis rig (1 m, 1.72 mm) at 1500 rev/min (between the nodes in speed
//! and pressure, about 200 bar). The full pump (`rig::run_rig`) and the source pump
//! (`rig::run_rig_norton`) run the same coupling loop.

mod common;

use gearpump::fmu::{package_pump_fmu_with_source, run_coupled_with, CoupledSettings, Coupling};
use gearpump::geometry::{build_tables, SurfaceTables};
use gearpump::line::LineParams;
use gearpump::model::ModelParameters;
use gearpump::rig::rig_line;
use gearpump::rig::{harmonic_phasor, run_rig, run_rig_norton, RigResult, RigSettings};
use gearpump::source::identify::{full_means, transmission_line_admittance};
use gearpump::source::{
    identify_grid, IdentifySettings, NortonSource, OutletStep, SourceError, SourceTable,
};
use gearpump::variables::vr;
use gearpump::PumpDefinition;
use std::f64::consts::TAU;
use std::sync::{Arc, OnceLock};

const P_INLET: f64 = 1.12e5;
const HARMONICS: u32 = 6;

fn rpm(n: f64) -> f64 {
    n * TAU / 60.0
}

fn tables() -> Arc<SurfaceTables> {
    common::reference_tables()
}

fn settings() -> IdentifySettings {
    IdentifySettings {
        p_inlet: P_INLET,
        harmonics: HARMONICS,
        ..IdentifySettings::default()
    }
}

fn table() -> Arc<SourceTable> {
    static TABLE: OnceLock<Arc<SourceTable>> = OnceLock::new();
    TABLE
        .get_or_init(|| {
            let start = std::time::Instant::now();
            let t = identify_grid(
                &PumpDefinition::reference(),
                tables(),
                &[rpm(1200.0), rpm(1800.0)],
                &[60e5, 230e5],
                &settings(),
                true,
                &|| {},
            )
            .unwrap();
            eprintln!(
                "identified 4 nodes and 1 cell centre in {:.1} s",
                start.elapsed().as_secs_f64()
            );
            for p in &t.points {
                eprintln!(
                    "  {:.0} rev/min {:.0} bar: Q {:.4} L/min, T {:.3} N m, C {:.3e} m3/Pa (residual {:.3}), G {:.3e} / G_static {:.3e}",
                    p.speed_rad_s * 60.0 / TAU,
                    p.p_outlet_pa / 1e5,
                    p.delivery_flow_m3_s * 6e4,
                    p.torque_n_m,
                    p.fit.compliance,
                    p.fit.residual,
                    p.fit.conductance,
                    p.fit.static_conductance
                );
            }
            Arc::new(t)
        })
        .clone()
}

fn rig_settings(speed_rpm: f64, length: f64, orifice: f64) -> RigSettings {
    RigSettings {
        omega: rpm(speed_rpm),
        p_inlet: P_INLET,
        p_tank: 1e5,
        line: LineParams {
            length_m: length,
            orifice_diameter_m: orifice,
            tap_position_m: 0.1,
            reaches: (20.0 * length).round() as usize,
            ..LineParams::default()
        },
        settle_revolutions: 4,
        record_revolutions: 2,
        model: ModelParameters::default(),
    }
}

/// Tap-pressure lines at k z n, k = 1..K: (k, phasor).
fn lines(r: &RigResult) -> Vec<(u32, [f64; 2])> {
    let mean = r.mean_tap_pressure;
    (1..=HARMONICS)
        .map(|k| {
            let f = r.tooth_passing_frequency * k as f64;
            (k, harmonic_phasor(&r.time, &r.tap_pressure, mean, f))
        })
        .collect()
}

/// The Rust rig's record as a RigResult-like view of a coupled FMU run.
fn from_coupled(c: &gearpump::fmu::CoupledResult, tooth: f64) -> RigResult {
    let n = c.tap_pressure.len() as f64;
    RigResult {
        mean_delivery_pressure: c.pump_pressure.iter().sum::<f64>() / n,
        mean_flow: c.delivery_flow.iter().sum::<f64>() / n,
        mean_tap_pressure: c.tap_pressure.iter().sum::<f64>() / n,
        tap_ripple_peak_to_peak: 0.0,
        ripple_fundamental: f64::NAN,
        tooth_passing_frequency: tooth,
        harmonics: [0.0; 5],
        time: c.time.clone(),
        tap_pressure: c.tap_pressure.clone(),
        coupling_step: 0.0,
        wall_time_s: c.wall_time_s,
        simulated_time: 0.0,
        line: LineParams::default(),
        initial_flow: 0.0,
    }
}

fn compare(label: &str, full: &RigResult, source: &RigResult) {
    let dm = source.mean_delivery_pressure / full.mean_delivery_pressure - 1.0;
    let dt = source.mean_tap_pressure / full.mean_tap_pressure - 1.0;
    eprintln!(
        "{label}: mean delivery pressure full {:.3} bar, source {:.3} bar ({:+.3} %), tap {:+.3} %",
        full.mean_delivery_pressure / 1e5,
        source.mean_delivery_pressure / 1e5,
        dm * 100.0,
        dt * 100.0
    );
    let mut f = lines(full);
    let s = lines(source);
    f.sort_by(|a, b| b.1[0].hypot(b.1[1]).total_cmp(&a.1[0].hypot(a.1[1])));
    let mut worst: (f64, f64) = (0.0, 0.0);
    for &(k, zf) in f.iter().take(3) {
        let zs = s[k as usize - 1].1;
        let (af, as_) = (zf[0].hypot(zf[1]), zs[0].hypot(zs[1]));
        let da = as_ / af - 1.0;
        let mut dphi = (zs[1].atan2(zs[0]) - zf[1].atan2(zf[0])).to_degrees();
        dphi = (dphi + 540.0).rem_euclid(360.0) - 180.0;
        eprintln!(
            "  line {k} z n: full {:.4} bar, source {:.4} bar ({:+.2} %), phase {:+.2} deg",
            af / 1e5,
            as_ / 1e5,
            da * 100.0,
            dphi
        );
        worst = (worst.0.max(da.abs()), worst.1.max(dphi.abs()));
    }
    assert!(
        dm.abs() < 0.01,
        "{label}: mean pressure off by {:.3} %",
        dm * 100.0
    );
    assert!(
        dt.abs() < 0.01,
        "{label}: mean tap pressure off by {:.3} %",
        dt * 100.0
    );
    assert!(
        worst.0 < 0.10,
        "{label}: a line's amplitude off by {:.1} %",
        worst.0 * 100.0
    );
    assert!(
        worst.1 < 10.0,
        "{label}: a line's phase off by {:.1} deg",
        worst.1
    );
}

#[test]
fn source_pump_matches_full_pump_on_circuits_it_never_saw() {
    let pump = PumpDefinition::reference();
    let table = table();
    for (label, speed, length, orifice) in [
        ("3 m line, 2 mm orifice, 1200 rev/min", 1200.0, 3.0, 2.0e-3),
        (
            "rig 1 m, 1.72 mm, 1500 rev/min (between nodes)",
            1500.0,
            1.0,
            1.72e-3,
        ),
    ] {
        let s = rig_settings(speed, length, orifice);
        let t0 = std::time::Instant::now();
        let full = run_rig(&pump, tables(), &s).unwrap();
        let t1 = std::time::Instant::now();
        let source = run_rig_norton(&pump, tables(), table.clone(), true, &s).unwrap();
        eprintln!(
            "{label}: full {:.2} s, source {:.4} s wall for {:.3} s",
            (t1 - t0).as_secs_f64(),
            t1.elapsed().as_secs_f64(),
            full.simulated_time
        );
        compare(label, &full, &source);
    }
}

/// Mean delivery flow and torque of the evaluator over one revolution at constant outlet
/// pressure (ripple on or off).
fn evaluator_means(table: &Arc<SourceTable>, ripple: bool, omega: f64, p: f64) -> (f64, f64) {
    let mut s = NortonSource::new(table.clone(), ripple, P_INLET, p, omega).unwrap();
    let steps = 4000;
    let h = TAU / omega / steps as f64;
    let (mut q, mut t) = (0.0, 0.0);
    for _ in 0..steps {
        let o = s
            .step(h, omega, P_INLET, OutletStep::Pressure { start: p, end: p })
            .unwrap();
        q += o.delivery_flow_avg;
        t += o.torque;
    }
    (q / steps as f64, t / steps as f64)
}

#[test]
fn mean_and_source_levels_keep_the_full_models_means() {
    let table = table();
    let pump = PumpDefinition::reference();
    // A grid node, against an independent full-model run there.
    let (omega, p) = (rpm(1800.0), 60e5);
    let (qf, tf, _) = full_means(&pump, tables(), omega, p, &settings()).unwrap();
    for ripple in [false, true] {
        let (q, t) = evaluator_means(&table, ripple, omega, p);
        eprintln!(
            "node, ripple {ripple}: flow {:+.2e}, torque {:+.2e}",
            q / qf - 1.0,
            t / tf - 1.0
        );
        assert!((q / qf - 1.0).abs() < 1e-3 && (t / tf - 1.0).abs() < 1e-3);
    }
    // The cell centre: within the table's measured interpolation error there (the centre
    // check of the identification), plus 1e-4 for the evaluator's own averaging.
    let c = table.centre_checks[0];
    let (omega, p) = (c.speed_rad_s, c.pressure_rise_pa + P_INLET);
    let (qf, tf, _) = full_means(&pump, tables(), omega, p, &settings()).unwrap();
    let (q, t) = evaluator_means(&table, true, omega, p);
    eprintln!(
        "cell centre: flow {:+.2e} (table says {:+.2e}), torque {:+.2e} (table says {:+.2e})",
        q / qf - 1.0,
        c.delivery_flow_error,
        t / tf - 1.0,
        c.torque_error
    );
    assert!((q / qf - 1.0).abs() <= c.delivery_flow_error.abs() + 1e-4);
    assert!((t / tf - 1.0).abs() <= c.torque_error.abs() + 1e-4);
    // The documented bound of docs/source.md for this grid.
    assert!(c.delivery_flow_error.abs() < 5e-3 && c.torque_error.abs() < 5e-3);
}

#[test]
fn outside_the_table_is_refused_with_its_range() {
    let table = table();
    let e = NortonSource::new(table.clone(), true, P_INLET, 100e5, rpm(2500.0)).unwrap_err();
    assert!(matches!(e, SourceError::OutOfRange { .. }));
    let msg = e.to_string();
    assert!(msg.contains("shaft.w") && msg.contains("range"), "{msg}");
    let e = NortonSource::new(table.clone(), true, P_INLET, 300e5, rpm(1500.0)).unwrap_err();
    assert!(e.to_string().contains("pressure rise"), "{e}");
    // A step that drives the operating point out is refused, the state unchanged.
    let mut s = NortonSource::new(table.clone(), true, P_INLET, 220e5, rpm(1500.0)).unwrap();
    let before = s.state();
    let omega = rpm(1500.0);
    let mut refused = false;
    for _ in 0..2000 {
        let step = s.step(
            1e-3,
            omega,
            P_INLET,
            OutletStep::Pressure {
                start: 300e5,
                end: 300e5,
            },
        );
        if let Err(e) = step {
            assert!(e.to_string().contains("pressure rise"), "{e}");
            refused = true;
            break;
        }
    }
    assert!(refused && s.state().time > before.time);
    // The JSON round trip keeps the table.
    let text = serde_json::to_string(&*table).unwrap();
    assert_eq!(SourceTable::from_json(&text, "x").unwrap(), *table);
}

/// The known answer: with the leakages off (gaps sealed) the outlet port volume's
/// compliance is the difference of the admittance seen with the port as a control volume
/// (TLM outlet) and without it (prescribed outlet pressure): j omega V rho'/rho.
#[test]
fn impedance_identification_finds_the_outlet_volumes_compliance() {
    let mut pump = PumpDefinition::reference();
    pump.housing.tip_gap_um = 0.0;
    pump.housing.lateral_gap_um = 0.0;
    pump.ports.outlet_volume_cm3 = 20.0;
    let tables = Arc::new(build_tables(&pump, ModelParameters::default().table_step).unwrap());
    let omega = rpm(2000.0);
    let p = 150e5;
    let settings = IdentifySettings {
        harmonics: 3,
        ..settings()
    };
    let point =
        gearpump::source::identify_point(&pump, tables.clone(), omega, p, &settings, &|| {})
            .unwrap();
    let y_tlm = transmission_line_admittance(&pump, tables, omega, p, 2e10, &settings).unwrap();
    let c_port = gearpump::source::identify::port_compliance(&pump, p);
    for (z, yt) in point.impedance.iter().zip(&y_tlm) {
        let d = z.re * z.re + z.im * z.im;
        let yp = [z.re / d, -z.im / d];
        let w = TAU * z.frequency_hz;
        let diff = [yt[0] - yp[0], yt[1] - yp[1]];
        let expected = w * c_port;
        eprintln!(
            "k = {}: Y_tlm - Y = {:.4e} + j {:.4e}, j omega C_port = j {:.4e} ({:+.2} %); |Y| without the port {:.3e}",
            z.k,
            diff[0],
            diff[1],
            expected,
            (diff[1] / expected - 1.0) * 100.0,
            yp[0].hypot(yp[1])
        );
        assert!((diff[1] / expected - 1.0).abs() < 0.03);
        assert!(diff[0].abs() < 0.03 * expected);
    }
}

/// GearPump.fmu with `fidelity = source` (the table packaged as resources/source.json)
/// coupled in TLM to DeliveryLine.fmu, one communication step per line step, against the
/// full pump on the same circuit (the Rust rig), on the 3 m / 2 mm circuit.
#[test]
fn source_fmu_coupled_to_the_line_fmu_matches_the_full_pump() {
    let pump = PumpDefinition::reference();
    let table = table();
    let lib = gearpump::fmu::default_library().expect("cargo test --release builds the cdylib");
    let dir = std::env::temp_dir().join(format!("gearpump-source-fmu-{}", std::process::id()));
    let fmu = package_pump_fmu_with_source(&pump, &lib, &dir, Some(&table)).unwrap();
    let s = rig_settings(1200.0, 3.0, 2.0e-3);
    let full = run_rig(&pump, tables(), &s).unwrap();
    let (line, q0) = rig_line(&pump, &tables(), &s);
    let dt = line.length_m / (line.reaches as f64 * line.wave_speed_m_s());
    let period = TAU / s.omega;
    let c = run_coupled_with(
        &fmu,
        common::line_fmu(),
        &CoupledSettings {
            coupling: Coupling::Tlm,
            omega: s.omega,
            p_inlet: P_INLET,
            p_tank: s.p_tank,
            line,
            initial_flow: q0,
            step: dt,
            settle: s.settle_revolutions as f64 * period,
            record: s.record_revolutions as f64 * period,
        },
        &[(vr::FIDELITY, "source")],
    )
    .unwrap();
    assert!(c.failure.is_none(), "{:?}", c.failure);
    eprintln!(
        "source FMU + line FMU: {} steps in {:.3} s wall",
        c.steps, c.wall_time_s
    );
    compare(
        "FMUs, 3 m line, 2 mm orifice, 1200 rev/min",
        &full,
        &from_coupled(&c, full.tooth_passing_frequency),
    );
}
