//! GearPump.fmu in TLM mode (`outlet.tlm`, `outlet.c`, `outlet.Zc`), and GearPump.fmu +
//! DeliveryLine.fmu stepped together (the `fmi` crate imports both, `fmu::run_coupled` is
//! the master) against `rig::run_rig`, the same pump and line coupled in Rust at every
//! grid step of the line.
//!
//! The line of the coupled tests: 0.1 m of the default 10 mm bore, 4 reaches, tap at
//! 0.05 m. Why so short: the coupling must be tried at a communication step below the
//! line's wave time L / a and at one above it, and both must still resolve the ripple,
//! whose strongest line is 2 z n = 600 Hz at 1500 rev/min (period 1.67 ms; 4 z n = 1200 Hz
//! carries a third of it). At a = 1213 m/s (bulk modulus at the operating pressure) the
//! wave time of 0.1 m is 82 us and the grid step 21 us, so the two steps are 2 grid steps
//! (41 us = 0.5 L / a, 40 samples per 600 Hz period) and 8 grid steps (165 us = 2 L / a,
//! 10 samples per period). With the default 1 m line (0.82 ms) a step above the wave time
//! would leave two samples per period: the comparison would measure the sampling, not the
//! coupling. Span: 3 revolutions from the steady start, then 2 recorded (80 ms, a whole
//! number of 600 Hz periods for the Fourier amplitudes).

mod common;

use fmi::fmi2::instance::{CoSimulation, Common};
use gearpump::fmu::{run_coupled, CoupledResult, CoupledSettings, Coupling};
use gearpump::geometry::SurfaceTables;
use gearpump::line::LineParams;
use gearpump::model::{Inputs, ModelParameters, OutletCoupling, PumpModel};
use gearpump::rig::{harmonic_amplitude, rig_line, run_rig, RigResult, RigSettings};
use gearpump::variables::vr;
use gearpump::PumpDefinition;
use std::f64::consts::TAU;
use std::path::PathBuf;
use std::sync::{Arc, OnceLock};

const RPM: f64 = 1500.0;
const P_INLET: f64 = 1.12e5;
const P_TANK: f64 = 1.0e5;
const SETTLE_REVS: u32 = 3;
const RECORD_REVS: u32 = 2;

fn omega() -> f64 {
    RPM * TAU / 60.0
}

fn fmus() -> &'static (PathBuf, PathBuf) {
    static FMUS: OnceLock<(PathBuf, PathBuf)> = OnceLock::new();
    FMUS.get_or_init(|| (common::pump_fmu().clone(), common::line_fmu().clone()))
}

fn tables() -> Arc<SurfaceTables> {
    common::reference_tables()
}

fn rig_settings() -> RigSettings {
    RigSettings {
        omega: omega(),
        p_inlet: P_INLET,
        p_tank: P_TANK,
        line: LineParams {
            length_m: 0.1,
            reaches: 4,
            tap_position_m: 0.05,
            ..LineParams::default()
        },
        settle_revolutions: SETTLE_REVS,
        record_revolutions: RECORD_REVS,
        model: ModelParameters::default(),
    }
}

/// The Rust rig on the test line (run once per process).
fn rig() -> &'static RigResult {
    static RIG: OnceLock<RigResult> = OnceLock::new();
    RIG.get_or_init(|| run_rig(&PumpDefinition::reference(), tables(), &rig_settings()).unwrap())
}

/// What a coupled run is compared on.
struct Figures {
    mean_delivery: f64,
    /// Tap-pressure amplitudes at 2 z n and 4 z n [Pa].
    a600: f64,
    a1200: f64,
}

fn figures_of_rig(r: &RigResult) -> Figures {
    Figures {
        mean_delivery: r.mean_delivery_pressure,
        a600: r.harmonics[1],
        a1200: r.harmonics[3],
    }
}

fn figures_of(c: &CoupledResult) -> Figures {
    let mean_tap = CoupledResult::mean(&c.tap_pressure);
    Figures {
        mean_delivery: CoupledResult::mean(&c.pump_pressure),
        a600: harmonic_amplitude(&c.time, &c.tap_pressure, mean_tap, 600.0),
        a1200: harmonic_amplitude(&c.time, &c.tap_pressure, mean_tap, 1200.0),
    }
}

/// The coupled FMUs at a communication step of `grid_steps` line steps.
fn coupled(coupling: Coupling, grid_steps: f64, pump_end_volume: f64) -> CoupledResult {
    let pump = PumpDefinition::reference();
    let (mut line, q0) = rig_line(&pump, &tables(), &rig_settings());
    line.pump_end_volume_m3 = pump_end_volume;
    let dt = line.length_m / (line.reaches as f64 * line.wave_speed_m_s());
    let period = TAU / omega();
    let (pump_fmu, line_fmu) = fmus();
    run_coupled(
        pump_fmu,
        line_fmu,
        &CoupledSettings {
            coupling,
            omega: omega(),
            p_inlet: P_INLET,
            p_tank: P_TANK,
            line,
            initial_flow: q0,
            step: grid_steps * dt,
            settle: SETTLE_REVS as f64 * period,
            record: RECORD_REVS as f64 * period,
        },
    )
    .unwrap()
}

fn wave_time() -> f64 {
    let (line, _) = rig_line(&PumpDefinition::reference(), &tables(), &rig_settings());
    line.length_m / line.wave_speed_m_s()
}

fn report(label: &str, f: &Figures, r: &Figures) -> (f64, f64) {
    let dm = f.mean_delivery / r.mean_delivery - 1.0;
    let da = f.a600 / r.a600 - 1.0;
    eprintln!(
        "{label}: mean delivery {:.3} bar ({:+.4} %), tap ripple at 600 Hz {:.4} bar ({:+.2} %), at 1200 Hz {:.4} bar (rig {:.4})",
        f.mean_delivery / 1e5,
        dm * 100.0,
        f.a600 / 1e5,
        da * 100.0,
        f.a1200 / 1e5,
        r.a1200 / 1e5
    );
    (dm, da)
}

/// The TLM-coupled FMUs agree with the rig at a step below and at a step above the wave
/// time. Measured (14.5 cm3/rev pump): mean delivery pressure within 0.0002 % at both; 600 Hz
/// tap amplitude +0.04 % below and +0.74 % above the wave time (1200 Hz: -0.2 %, +4.7 %); asserted: 1 %
/// and 10 % (the tolerances). And it stays stable far above: at 40 grid steps
/// (10 L / a, 0.82 ms, two samples per 600 Hz period, so the ripple is not resolved) the
/// run completes with the mean within 1 % (measured 0.002 %). Measured between: the 600 Hz
/// amplitude +6 % at 3 L / a, +11 % at 4 L / a, +37 % at 6 L / a (3.4 samples per
/// period). Simpler TLM exchanges fail (see `fmi2::line`).
#[test]
fn tlm_coupled_fmus_agree_with_the_rig_below_and_above_the_wave_time() {
    let r = figures_of_rig(rig());
    let tw = wave_time();
    report("rig", &r, &r);
    for grid_steps in [2.0, 8.0] {
        let c = coupled(Coupling::Tlm, grid_steps, 0.0);
        assert!(c.failure.is_none(), "{:?}", c.failure);
        let h = grid_steps * rig().coupling_step;
        let (dm, da) = report(
            &format!("TLM, h = {h:.3e} s = {:.2} L/a", h / tw),
            &figures_of(&c),
            &r,
        );
        assert!(dm.abs() < 0.01, "mean delivery pressure off by {dm}");
        assert!(da.abs() < 0.10, "tap ripple amplitude off by {da}");
    }
    let c = coupled(Coupling::Tlm, 40.0, 0.0);
    assert!(c.failure.is_none(), "{:?}", c.failure);
    let (dm, _) = report("TLM, 10 L/a", &figures_of(&c), &r);
    assert!(dm.abs() < 0.01, "mean delivery pressure off by {dm}");
}

/// Plain pressure coupling (the pump takes the line's `pump.p` as `outlet.p`). The pump's
/// outlet port is then not in the pump model; the same system as the rig has that 10 cm3
/// volume at the line's pump end (`pumpEnd.V`). Measured on this system: plain coupling
/// is stable and agrees with the rig at both steps too (measured: mean within 0.003 %,
/// 600 Hz amplitude -0.7 % and -3.5 %); it is the case without a compliance between the pump's chambers
/// and the pipe (`pumpEnd.V = 0`: the line's pump.p = c + Zc pump.Q responds at once to the
/// pump's flow, and the pump's flow at once to the pressure) that diverges, and it does so
/// at the SMALL step: the loop gain of the explicit exchange is about Zc C / h (C: the
/// compliance of the chambers open to the outlet), above one for a small h. TLM, whose
/// pump keeps its port volume, has no such limit (the test above).
#[test]
fn plain_coupling_is_stable_with_the_port_volume_in_the_line_and_diverges_without_it() {
    let r = figures_of_rig(rig());
    let tw = wave_time();
    let port_volume = PumpDefinition::reference().ports.outlet_volume_cm3 * 1e-6;
    for grid_steps in [2.0, 8.0] {
        let c = coupled(Coupling::Plain, grid_steps, port_volume);
        assert!(c.failure.is_none(), "{:?}", c.failure);
        let h = grid_steps * rig().coupling_step;
        let (dm, da) = report(
            &format!(
                "plain, port volume in the line, h = {h:.3e} s = {:.2} L/a",
                h / tw
            ),
            &figures_of(&c),
            &r,
        );
        assert!(dm.abs() < 0.01, "mean delivery pressure off by {dm}");
        assert!(da.abs() < 0.10, "tap ripple amplitude off by {da}");
    }
    let c = coupled(Coupling::Plain, 2.0, 0.0);
    eprintln!(
        "plain, no pump-end volume, h = 0.5 L/a: {:?} after {} steps",
        c.failure, c.steps
    );
    let failure = c.failure.expect("the explicit exchange diverges");
    // The line's pressure leaves the physical range within a few revolutions: the line
    // discards its step (outside 1e3..1e9 Pa) before the pump would refuse the value as its
    // outlet pressure.
    assert!(
        failure.contains("line fmi2DoStep") && failure.contains("Discard"),
        "{failure}"
    );
    assert!(c.steps < 2000, "{}", c.steps);
}

/// GearPump.fmu with `outlet.tlm = true` is `PumpModel` built with
/// `OutletCoupling::TransmissionLine` and given the same c, Zc before each step: the same
/// outputs to the last bit. Wrong wave variables are refused with a message.
#[test]
fn pump_fmu_tlm_mode_is_the_models_transmission_line_outlet() {
    let (pump_fmu, _) = fmus();
    let imp: fmi::fmi2::import::Fmi2Import = fmi::import::from_path(pump_fmu).unwrap();
    let mut inst = imp.instantiate_cs("tlm-pump", false, false).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    let zc = 1.2e10;
    let c_of = |k: usize| 250e5 + 3e5 * (k as f64 * 0.3).sin();
    inst.set_boolean(&[vr::OUTLET_TLM], &[1]).unwrap();
    inst.set_real(
        &[
            vr::INLET_P,
            vr::OUTLET_P,
            vr::SHAFT_W,
            vr::OUTLET_C,
            vr::OUTLET_ZC,
        ],
        &[P_INLET, 255e5, omega(), c_of(0), zc],
    )
    .unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let pump = PumpDefinition::reference();
    let parameters = ModelParameters {
        outlet_coupling: OutletCoupling::TransmissionLine,
        ..ModelParameters::default()
    };
    let inputs = Inputs {
        p_inlet: P_INLET,
        p_outlet: 255e5,
        omega: omega(),
    };
    let mut model = PumpModel::with_tables(&pump, tables(), parameters, inputs).unwrap();
    let h = 5e-5;
    let mut q = [0.0; 2];
    // The FMU's time is the sum of the step sizes.
    let mut t_model = 0.0;
    for k in 0..40 {
        let t = k as f64 * h;
        inst.set_real(&[vr::OUTLET_C], &[c_of(k)]).unwrap();
        inst.do_step(t, h, true).unwrap();
        inst.get_real(&[vr::OUTLET_Q, vr::OUTLET_Q_AVG], &mut q)
            .unwrap();
        model.set_inputs(inputs).unwrap();
        model.set_outlet_wave(c_of(k), zc).unwrap();
        t_model += h;
        let o = *model.step_to(t_model).unwrap();
        assert_eq!(q, [o.delivery_flow, o.delivery_flow_avg], "step {k}");
        // The TLM relation: the port discharges (p_port - c) / Zc.
        assert_eq!(o.delivery_flow, (o.outlet_pressure - c_of(k)) / zc);
    }
    assert!(q[1] > 1e-4, "a pump's flow: {q:?}");
    assert!(inst.set_real(&[vr::OUTLET_ZC], &[-1.0]).is_err());
    assert!(inst.set_real(&[vr::OUTLET_C], &[f64::NAN]).is_err());
    // outlet.tlm is fixed: it cannot change once initialised.
    assert!(inst.set_boolean(&[vr::OUTLET_TLM], &[0]).is_err());
    inst.terminate().unwrap();
}
