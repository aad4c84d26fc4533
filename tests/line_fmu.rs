//! The packaged DeliveryLine.fmu loaded like a master loads it (the `fmi` crate unzips it,
//! parses its modelDescription.xml and dlopens binaries/linux64/DeliveryLine.so, the same
//! library as GearPump.so): its outputs are those of `DeliveryLine` driven directly, to
//! the last bit; `tlm.horizon` makes (`pump.c`, `pump.Zc`) the line's predicted response
//! over the coming communication step; wrong parameters, inputs and states get the documented status and a message;
//! FMU states round-trip.

mod common;

use common::line_fmu as fmu_path;
use common::log_capture::{assert_logged, capture_logs};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::Fmi2Error;
use fmi::traits::FmiStatus;
use gearpump::fmu::{default_library, package_pump_fmu};
use gearpump::line::{DeliveryLine, LineParams};
use gearpump::variables::{line_vr, LINE_PARAMETERS};
use gearpump::PumpDefinition;

const P_TANK: f64 = 1.0e5;
/// 24 L/min, the reference pump's flow at 1500 rev/min.
const Q0: f64 = 4.0e-4;

fn import() -> Fmi2Import {
    fmi::import::from_path(fmu_path()).unwrap()
}

// ---- helpers -----------------------------------------------------------------------------

/// A 2 m line of 20 reaches with the tap at 0.55 m (between nodes: interpolated).
fn params() -> LineParams {
    LineParams {
        length_m: 2.0,
        reaches: 20,
        tap_position_m: 0.55,
        ..LineParams::default()
    }
}

fn start(imp: &Fmi2Import, name: &str, p: &LineParams, horizon: f64) -> InstanceCS {
    let mut inst = imp.instantiate_cs(name, false, true).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    let (vrs, values): (Vec<u32>, Vec<f64>) =
        LINE_PARAMETERS.iter().map(|x| (x.vr, (x.get)(p))).unzip();
    inst.set_real(&vrs, &values).unwrap();
    inst.set_integer(&[line_vr::REACHES], &[p.reaches as i32])
        .unwrap();
    inst.set_real(
        &[line_vr::PUMP_Q, line_vr::TANK_P, line_vr::TLM_HORIZON],
        &[Q0, P_TANK, horizon],
    )
    .unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    inst
}

const OUTPUTS: [u32; 5] = [
    line_vr::PUMP_P,
    line_vr::TAP_P,
    line_vr::ORIFICE_Q,
    line_vr::PUMP_C,
    line_vr::PUMP_ZC,
];

/// The pump's flow of step k: a 600 Hz ripple of 10 % on Q0 and a 20 % step at k = 40.
fn flow(t: f64, k: usize) -> f64 {
    let step = if k >= 40 { 1.2 } else { 1.0 };
    Q0 * step * (1.0 + 0.1 * (std::f64::consts::TAU * 600.0 * t).sin())
}

fn outputs(inst: &mut InstanceCS) -> Vec<f64> {
    let mut v = vec![0.0; OUTPUTS.len()];
    inst.get_real(&OUTPUTS, &mut v).unwrap();
    v
}

/// Step `n` times by `h` from `t0` with the flow of `flow`; outputs after each step.
fn run(inst: &mut InstanceCS, t0: f64, h: f64, k0: usize, n: usize) -> Vec<Vec<f64>> {
    let mut rows = Vec::new();
    for k in k0..k0 + n {
        let t = t0 + (k - k0) as f64 * h;
        inst.set_real(&[line_vr::PUMP_Q], &[flow(t, k)]).unwrap();
        inst.do_step(t, h, true).unwrap();
        rows.push(outputs(inst));
    }
    rows
}

// ---- tests -------------------------------------------------------------------------------

/// The FMU is a thin layer over `DeliveryLine`: with a communication step of 2.37 grid
/// steps (not a multiple) the line keeps its own clock, stepping while
/// t_line + dt/2 <= t_end, and every output is the directly driven line's, bit for bit.
/// With `tlm.horizon` = h, (`pump.c`, `pump.Zc`) is the secant relation between a held
/// flow and the predicted mean pump-end pressure over the next communication step.
#[test]
fn co_simulation_agrees_with_the_line_driven_directly() {
    let imp = import();
    let p = params();
    let mut direct = DeliveryLine::new(p.clone()).unwrap();
    direct.set_steady_state(Q0, P_TANK).unwrap();
    let dt = direct.time_step();
    let h = 2.37 * dt;
    let mut inst = start(&imp, "agree", &p, h);
    let mut dt_fmu = [0.0, 0.0];
    inst.get_real(&[line_vr::TIME_STEP, line_vr::WAVE_SPEED], &mut dt_fmu)
        .unwrap();
    assert_eq!(dt_fmu, [dt, direct.wave_speed()]);
    let rows = run(&mut inst, 0.0, h, 0, 120);
    let mut steps = 0u64;
    let mut stepped = Vec::new();
    for (k, row) in rows.iter().enumerate() {
        let t = k as f64 * h;
        let q = flow(t, k);
        let mut m = 0;
        while (steps as f64 + 0.5) * dt <= t + h {
            direct.step(q, P_TANK).unwrap();
            steps += 1;
            m += 1;
        }
        stepped.push(m);
        // The prediction of (pump.c, pump.Zc): over the grid steps of the next
        // communication step, the mean pump-end pressure for the held flow and for a flow
        // larger by a thousandth; c and Zc from the secant.
        let mut n_next = 0;
        while ((steps + n_next) as f64 + 0.5) * dt <= t + 2.0 * h {
            n_next += 1;
        }
        let mean_pressure = |q: f64| {
            let mut ahead = direct.clone();
            let mut sum = 0.0;
            let mut arriving = 0.0;
            for _ in 0..n_next {
                arriving += ahead.pump_end_wave().c;
                ahead.step(q, P_TANK).unwrap();
                sum += ahead.pump_end_pressure();
            }
            (sum / n_next as f64, arriving / n_next as f64)
        };
        let dq = 1e-3 * q;
        let ((p_a, arriving), (p_b, _)) = (mean_pressure(q), mean_pressure(q + dq));
        let z = (p_b - p_a) / dq;
        let expected = vec![
            direct.pump_end_pressure(),
            direct.tap_pressure(),
            direct.orifice_flow(),
            p_a - z * q,
            z,
        ];
        assert_eq!(row, &expected, "communication step {k}");
        // Within the wave time (3 grid steps of 20) the pump-end pressure is the arriving
        // characteristics plus Zc Q: Zc is the line's rho a / A and c their mean, up to the
        // friction terms (the unsteady wall shear answers a flow change at once: measured
        // Zc 0.9 % above rho a / A); asserted within 2 % and, for c, 0.5 % of the mean
        // arriving characteristic.
        let zc = direct.characteristic_impedance();
        assert!((z / zc - 1.0).abs() < 0.02, "{z} vs {zc}");
        assert!(
            (expected[3] / arriving - 1.0).abs() < 5e-3,
            "{} vs {arriving}",
            expected[3]
        );
    }
    // The line took 2 or 3 grid steps per communication step, and its clock stayed
    // within dt/2 of the master's.
    assert!(stepped.iter().all(|&m| m == 2 || m == 3), "{stepped:?}");
    let t_end = 120.0 * h;
    assert!((steps as f64 * dt - t_end).abs() <= 0.5 * dt);
    // The flow step raised the pressure: the line responds (not a frozen output).
    assert!(rows[119][0] > rows[30][0] + 1e5);

    // tlm.horizon = 0: pump.c is the next grid step's wave variable.
    let mut plain = start(&imp, "agree-h0", &p, 0.0);
    let first = run(&mut plain, 0.0, h, 0, 5);
    let mut again = DeliveryLine::new(p).unwrap();
    again.set_steady_state(Q0, P_TANK).unwrap();
    let mut steps = 0u64;
    for (k, row) in first.iter().enumerate() {
        let t = k as f64 * h;
        while (steps as f64 + 0.5) * dt <= t + h {
            again.step(flow(t, k), P_TANK).unwrap();
            steps += 1;
        }
        assert_eq!(row[3], again.pump_end_wave().c);
    }
}

/// Steady start: after initialisation the line is in the steady state of its inputs, so
/// with the flow held nothing moves and the orifice passes the pump's flow.
#[test]
fn the_initial_state_is_the_steady_state_of_the_inputs() {
    let imp = import();
    let p = params();
    let mut inst = start(&imp, "steady", &p, 0.0);
    let before = outputs(&mut inst);
    let dt = p.length_m / (p.reaches as f64 * p.wave_speed_m_s());
    for k in 0..50 {
        inst.do_step(k as f64 * 4.0 * dt, 4.0 * dt, true).unwrap();
    }
    let after = outputs(&mut inst);
    assert!((after[2] / Q0 - 1.0).abs() < 1e-9, "{}", after[2]);
    for i in [0, 1] {
        assert!(
            (after[i] - before[i]).abs() < 1e-6 * before[i],
            "{before:?} {after:?}"
        );
    }
    // The orifice equation: Q = Cd A sqrt(2 dp / rho).
    let area = std::f64::consts::PI * p.orifice_diameter_m.powi(2) / 4.0;
    let v = Q0 / (p.discharge_coefficient * area);
    let dp_orifice = 0.5 * p.density_kg_m3 * v * v;
    assert!(before[1] > P_TANK + dp_orifice && before[1] < before[0]);
    assert!((before[0] - P_TANK) / dp_orifice - 1.0 < 0.01);
}

/// Wrong values and wrong states: fmi2Error, a message that names the variable, the value
/// and the allowed range, and no effect (the instance then runs normally).
#[test]
fn bad_parameters_inputs_and_states_are_refused_with_a_message() {
    capture_logs();
    let imp = import();
    let name = "refuse";
    let mut inst = imp.instantiate_cs(name, false, true).unwrap();
    let err = |r: Result<fmi::fmi2::Fmi2Res, Fmi2Error>| matches!(r, Err(Fmi2Error::Error));
    let vr_of = |n: &str| LINE_PARAMETERS.iter().find(|p| p.name == n).unwrap().vr;

    assert!(err(inst.do_step(0.0, 1e-4, true)));
    assert_logged(name, &["fmi2DoStep", "not allowed in state Instantiated"]);
    assert!(err(inst.set_real(&[vr_of("line.length")], &[-1.0])));
    assert_logged(name, &["line.length", "-1", "must be > 0"]);
    assert!(err(inst.set_real(&[vr_of("orifice.Cd")], &[1.5])));
    assert_logged(name, &["orifice.Cd", "1.5", "[0.05, 1]"]);
    assert!(err(inst.set_real(&[vr_of("fluid.mu")], &[f64::NAN])));
    assert_logged(name, &["fluid.mu", "NaN"]);
    assert!(err(inst.set_integer(&[line_vr::REACHES], &[0])));
    assert_logged(name, &["line.reaches", "= 0", "[1, 100000]"]);
    assert!(err(inst.set_real(&[line_vr::TLM_HORIZON], &[-1e-3])));
    assert_logged(name, &["tlm.horizon", "[0, 1]"]);
    assert!(err(inst.set_real(&[line_vr::PUMP_Q], &[f64::NAN])));
    assert_logged(name, &["pump.Q", "NaN", "finite"]);
    assert!(err(inst.set_real(&[line_vr::TANK_P], &[-5.0])));
    assert_logged(name, &["tank.p", "-5", "[0, 1000000000]"]);
    let mut out = [0.0];
    assert!(err(inst.set_real(&[line_vr::PUMP_P], &[1e5])));
    assert_logged(name, &["`pump.p`", "cannot be set"]);
    // Refused values had no effect: the parameter reads its start value.
    inst.get_real(&[vr_of("line.length")], &mut out).ok();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.get_real(&[vr_of("line.length")], &mut out).unwrap();
    assert_eq!(out[0], LineParams::default().length_m);

    // A cross-limit (tap beyond the end) is accepted when set, refused at initialisation.
    inst.set_real(&[vr_of("line.length")], &[0.05]).unwrap();
    assert!(err(inst.exit_initialization_mode()));
    assert_logged(
        name,
        &["fmi2ExitInitializationMode", "`tap.x`", "0.1", "[0, 0.05]"],
    );

    // A fresh instance runs; garbage and a GearPump state are not its states.
    let mut ok = start(&imp, "refuse-ok", &params(), 0.0);
    assert!(ok.deserialize_fmu_state(&[2, 1, 2, 3]).is_err());
    assert_logged("refuse-ok", &["fmi2DeSerializeFMUstate", "DeliveryLine"]);
    ok.do_step(0.0, 1e-4, true).unwrap();
    // Wrong GUID: a GearPump state is refused by the line.
    let lib = default_library().unwrap();
    let dir = tempfile::Builder::new()
        .prefix("gearpump-line-fmu-test-")
        .tempdir()
        .unwrap();
    let pump_fmu = package_pump_fmu(&PumpDefinition::reference(), &lib, dir.path()).unwrap();
    let pump_import: Fmi2Import = fmi::import::from_path(&pump_fmu).unwrap();
    let mut pump = pump_import
        .instantiate_cs("refuse-pump", false, false)
        .unwrap();
    pump.setup_experiment(None, 0.0, None).unwrap();
    let pump_state = pump.get_fmu_state().unwrap();
    let bytes = pump.serialize_fmu_state(&pump_state).unwrap();
    assert!(ok.deserialize_fmu_state(&bytes).is_err());
    assert_logged("refuse-ok", &["fmi2DeSerializeFMUstate", "DeliveryLine"]);
}

/// fmi2GetFMUstate / fmi2SetFMUstate roll back bit for bit; a serialized state continues
/// identically in a fresh instance.
#[test]
fn fmu_state_round_trips_in_memory_and_through_bytes() {
    let imp = import();
    let p = params();
    let h = 1e-4;
    let mut inst = start(&imp, "state", &p, h);
    run(&mut inst, 0.0, h, 0, 30);
    let saved = inst.get_fmu_state().unwrap();
    let first = run(&mut inst, 30.0 * h, h, 30, 40);
    inst.set_fmu_state(&saved).ok().unwrap();
    let again = run(&mut inst, 30.0 * h, h, 30, 40);
    assert_eq!(first, again);
    let bytes = inst.serialize_fmu_state(&saved).unwrap();
    let mut fresh = start(&imp, "state-fresh", &p, h);
    run(&mut fresh, 0.0, h, 0, 3);
    let state = fresh.deserialize_fmu_state(&bytes).unwrap();
    fresh.set_fmu_state(&state).ok().unwrap();
    let from_bytes = run(&mut fresh, 30.0 * h, h, 30, 40);
    assert_eq!(first, from_bytes);
}

/// `tlm.jacobi`: the line runs one communication step behind. Fed at each step with the
/// flow of the previous one (what a Jacobi master passes), its pressures and flow after step
/// k are those of the Gauss-Seidel line after step k - 1, bit for bit.
#[test]
fn jacobi_mode_applies_each_flow_over_the_step_it_was_delivered_in() {
    let imp = import();
    let p = params();
    let dt = p.length_m / (p.reaches as f64 * p.wave_speed_m_s());
    let h = 2.37 * dt;
    let mut gauss_seidel = start(&imp, "gs", &p, h);
    let rows = run(&mut gauss_seidel, 0.0, h, 0, 60);
    let mut jacobi = imp.instantiate_cs("jacobi", false, false).unwrap();
    jacobi.setup_experiment(None, 0.0, None).unwrap();
    let (vrs, values): (Vec<u32>, Vec<f64>) =
        LINE_PARAMETERS.iter().map(|x| (x.vr, (x.get)(&p))).unzip();
    jacobi.set_real(&vrs, &values).unwrap();
    jacobi
        .set_integer(&[line_vr::REACHES], &[p.reaches as i32])
        .unwrap();
    jacobi.set_boolean(&[line_vr::TLM_JACOBI], &[1]).unwrap();
    jacobi
        .set_real(&[line_vr::PUMP_Q, line_vr::TANK_P], &[Q0, P_TANK])
        .unwrap();
    jacobi.enter_initialization_mode().unwrap();
    jacobi.exit_initialization_mode().unwrap();
    let initial = outputs(&mut jacobi);
    let mut previous_flow = Q0;
    for k in 0..60 {
        let t = k as f64 * h;
        jacobi
            .set_real(&[line_vr::PUMP_Q], &[previous_flow])
            .unwrap();
        jacobi.do_step(t, h, true).unwrap();
        previous_flow = flow(t, k);
        let row = outputs(&mut jacobi);
        let expected = if k == 0 { &initial } else { &rows[k - 1] };
        for i in [0, 1, 2] {
            assert_eq!(row[i], expected[i], "step {k}, output {i}");
        }
    }
}
