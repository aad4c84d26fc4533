//! The mechanics outputs of GearPump.fmu and its `micromotion` parameter, through the FMI
//! interface (the packaged FMU imported with the `fmi` crate, as a master imports it).

mod common;

use common::pump_fmu as fmu_path;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::FmiStatus;
use gearpump::geometry::build_tables;
use gearpump::mechanics::micromotion::BEARINGS_PER_GEAR;
use gearpump::model::{Inputs, ModelParameters, PumpModel};
use gearpump::variables::vr;
use gearpump::PumpDefinition;
use std::f64::consts::TAU;
use std::process::Command;
use std::sync::Arc;

const H: f64 = 1e-4;
const OMEGA: f64 = 1500.0 * TAU / 60.0;

fn inputs(p_outlet: f64) -> Inputs {
    Inputs {
        p_inlet: 1.12e5,
        p_outlet,
        omega: OMEGA,
    }
}

fn start(import: &Fmi2Import, name: &str, micromotion: bool, i: Inputs) -> InstanceCS {
    let mut inst = import.instantiate_cs(name, false, true).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.set_real(
        &[vr::INLET_P, vr::OUTLET_P, vr::SHAFT_W],
        &[i.p_inlet, i.p_outlet, i.omega],
    )
    .unwrap();
    inst.set_boolean(&[vr::MICROMOTION], &[i32::from(micromotion)])
        .unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    inst
}

fn reals(inst: &mut InstanceCS, vrs: &[u32]) -> Vec<f64> {
    let mut v = vec![0.0; vrs.len()];
    inst.get_real(vrs, &mut v).unwrap();
    v
}

fn integers(inst: &mut InstanceCS, vrs: &[u32]) -> Vec<i32> {
    let mut v = vec![0; vrs.len()];
    inst.get_integer(vrs, &mut v).unwrap();
    v
}

fn booleans(inst: &mut InstanceCS, vrs: &[u32]) -> Vec<bool> {
    let mut v = vec![0; vrs.len()];
    inst.get_boolean(vrs, &mut v).unwrap();
    v.into_iter().map(|b| b != 0).collect()
}

fn centres(inst: &mut InstanceCS) -> [[f64; 2]; 2] {
    let c = reals(
        inst,
        &[
            vr::G_CENTRE_X,
            vr::G_CENTRE_Y,
            vr::N_CENTRE_X,
            vr::N_CENTRE_Y,
        ],
    );
    [[c[0], c[1]], [c[2], c[3]]]
}

const INSTANT: [u32; 8] = [
    vr::G_FX,
    vr::G_FY,
    vr::N_FX,
    vr::N_FY,
    vr::G_FZ,
    vr::N_FZ,
    vr::CONTACT_F,
    vr::SHAFT_TAU_PRESSURE,
];

/// With fixed centres the FMU's mechanics outputs are those of `PumpModel` run directly at
/// the same communication points, to the last bit: the instantaneous loads at every point,
/// the revolution means, bearing operating points and solver counters at the end. And they
/// obey the model's identities: efficiencies from the torque and displacement outputs,
/// torque = pressure + gap-friction + bearing-friction + teeth-friction parts.
#[test]
fn mechanics_outputs_are_the_models_at_every_communication_point() {
    let import: Fmi2Import = fmi::import::from_path(fmu_path()).unwrap();
    let i = inputs(200e5);
    let mut inst = start(&import, "mech-fixed", false, i);
    let pump = PumpDefinition::reference();
    let parameters = ModelParameters::default();
    let tables = Arc::new(build_tables(&pump, parameters.table_step).unwrap());
    let mut model = PumpModel::with_tables(&pump, tables, parameters, i).unwrap();
    // The counters start when initialisation is left (after the model's construction).
    let base = model.statistics();
    // Before any step: the loads of the initial state; no revolution yet.
    let before = reals(&mut inst, &[vr::G_FX, vr::TAU_MEAN, vr::G_BEARING]);
    assert_eq!(before[0], model.loads().drive.total_force()[0]);
    assert_eq!(&before[1..], &[0.0, 0.0]);
    assert_eq!(
        booleans(&mut inst, &[vr::G_BEARING_CARRIED, vr::N_BEARING_CARRIED]),
        [false, false]
    );
    // Two revolutions and a bit.
    let n = (2.2 * TAU / OMEGA / H).round() as usize;
    let mut t = 0.0;
    for k in 0..n {
        inst.do_step(t, H, true).unwrap();
        t += H;
        model.set_inputs(i).unwrap();
        let o = *model.step_to(t).unwrap();
        let l = &o.loads;
        let expected = [
            l.drive.total_force()[0],
            l.drive.total_force()[1],
            l.driven.total_force()[0],
            l.driven.total_force()[1],
            l.drive.total_axial(),
            l.driven.total_axial(),
            l.contact_force,
            o.pressure_torque,
        ];
        assert_eq!(reals(&mut inst, &INSTANT), expected, "step {k}");
    }
    let rev = model.last_revolution().unwrap().clone();
    let r = reals(
        &mut inst,
        &[
            vr::TAU_MEAN,
            vr::TAU_PRESSURE_MEAN,
            vr::TAU_FRICTION_MEAN,
            vr::ETA_HM,
            vr::ETA_TOTAL,
            vr::CONTACT_F_MEAN,
            vr::Q_SUCTION_MEAN,
            vr::P_CHAMBER_MIN,
            vr::MASS_BALANCE_ERROR,
            vr::DISPLACEMENT,
            vr::Q_MEAN,
            vr::TAU_BEARING_MEAN,
            vr::TAU_MESH_MEAN,
        ],
    );
    let l = &rev.loads;
    assert_eq!(
        r,
        [
            rev.mean_torque,
            l.mean_pressure_torque,
            l.mean_friction_torque,
            l.hydromechanical_efficiency,
            l.total_efficiency,
            l.mean_contact_force,
            rev.mean_suction_flow,
            rev.min_chamber_pressure,
            rev.mass_balance_error,
            model.displacement(),
            rev.mean_delivery_flow,
            l.mean_bearing_friction_torque,
            l.mean_mesh_friction_torque,
        ]
    );
    let (tau, tau_p, tau_f, eta_hm, eta_total, d, q) = (r[0], r[1], r[2], r[3], r[4], r[9], r[10]);
    let dp = i.p_outlet - i.p_inlet;
    let (tau_b, tau_m) = (r[11], r[12]);
    assert!(tau_b > 0.0 && tau_m > 0.0, "{r:?}");
    // The sum of the parts and the two efficiencies are definitions (RevolutionLoads); the
    // FMU passes the model's figures through (compared above). The physics: by virtual
    // work the pressure torque of a revolution is the indicator work over 2 pi, the swept
    // volume D between the two port pressures, (p_out - p_in) D / (2 pi); what the chambers'
    // compression and the throttling at the ports add is small (measured -0.16 %).
    let virtual_work = dp * d / TAU;
    eprintln!(
        "T {tau} = pressure {tau_p} (virtual work {virtual_work}) + gap {tau_f} + bearings \
         {tau_b} + mesh {tau_m} N m; eta_hm {eta_hm}, eta {eta_total}, Q {q}"
    );
    assert!(
        (tau_p / virtual_work - 1.0).abs() < 5e-3,
        "pressure torque {tau_p} against (p_out - p_in) D / (2 pi) = {virtual_work}"
    );
    assert!(eta_hm > 0.9 && eta_hm < 1.0 && eta_total < eta_hm, "{r:?}");
    for (base, gear) in [(vr::G_BEARING, &l.drive), (vr::N_BEARING, &l.driven)] {
        let b = reals(
            &mut inst,
            &(0..=vr::BEARING_AXIAL_MEAN)
                .map(|k| base + k)
                .collect::<Vec<_>>(),
        );
        let film = gear.bearing.unwrap();
        let load = gear.force[0].hypot(gear.force[1]) / BEARINGS_PER_GEAR;
        assert_eq!(
            b,
            [
                load,
                gear.force[1].atan2(gear.force[0]),
                film.eccentricity_ratio,
                film.attitude_angle,
                film.min_film_thickness,
                gear.axial_force
            ]
        );
        assert!(b[2] > 0.0 && b[2] < 0.995 && b[4] > 0.0, "{b:?}");
    }
    assert_eq!(
        booleans(
            &mut inst,
            &[
                vr::G_BEARING_CARRIED,
                vr::N_BEARING_CARRIED,
                vr::MICROMOTION,
                vr::MICROMOTION_CONVERGED
            ]
        ),
        [true, true, false, false]
    );
    assert_eq!(centres(&mut inst), [[0.0; 2]; 2]);
    let stats = model.statistics();
    let counts = integers(
        &mut inst,
        &[
            vr::REVOLUTIONS,
            vr::MICROMOTION_ITERATIONS,
            vr::SOLVER_STEPS,
            vr::SOLVER_RHS,
            vr::SOLVER_JACOBIANS,
            vr::SOLVER_ERROR_TEST_FAILURES,
        ],
    );
    assert_eq!(
        counts,
        [
            2,
            0,
            (stats.steps - base.steps) as i32,
            (stats.rhs_evaluations - base.rhs_evaluations) as i32,
            (stats.jacobian_evaluations - base.jacobian_evaluations) as i32,
            (stats.error_test_failures - base.error_test_failures) as i32
        ]
    );
    inst.terminate().unwrap();
}

/// `gearpump simulate --micromotion --json` at an outlet pressure [bar]: the converged
/// gear-centre offsets [m] and the number of micromotion iterations.
fn simulate_micromotion(p_out_bar: f64) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_gearpump"))
        .args(["simulate", "--speed", "1500", "--micromotion", "--json"])
        .args(["--p-out", &p_out_bar.to_string()])
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap()
}

fn converged_centres(child: std::process::Child) -> ([[f64; 2]; 2], u64) {
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let c = |key: &str| {
        let a = v[key].as_array().unwrap();
        [a[0].as_f64().unwrap() * 1e-6, a[1].as_f64().unwrap() * 1e-6]
    };
    assert_eq!(v["micromotion_converged"], true);
    (
        [c("drive_centre_offset_um"), c("driven_centre_offset_um")],
        v["micromotion_iterations"].as_u64().unwrap(),
    )
}

fn distance(a: &[[f64; 2]; 2], b: &[[f64; 2]; 2]) -> f64 {
    (0..2)
        .map(|g| (a[g][0] - b[g][0]).hypot(a[g][1] - b[g][1]))
        .fold(0.0, f64::max)
}

/// micromotion = true: leaving initialisation converges the loop at the initial inputs
/// (the centres agree with `gearpump simulate --micromotion` to 0.2 um, against offsets of
/// about 20 um, and no simulated time passes); a master that lowers outlet.p then sees the
/// centres move towards those converged at the new pressure, closer after every
/// revolution. The approach is slower than the lag's e^-1 per revolution because the
/// target moves with the centres (the loads depend on the tip gaps the centres set: the
/// fixed point the loop at initialisation iterates to): measured 7.8, 5.8, 4.2, 3.0 um from
/// the 100 bar centres after 0, 1, 2, 3 revolutions (14.5 cm3/rev pump); asserted: decreasing, and below half
/// the initial distance after three.
#[test]
fn micromotion_converges_at_initialisation_and_follows_the_outlet_pressure() {
    let at_200 = simulate_micromotion(200.0);
    let at_100 = simulate_micromotion(100.0);
    let import: Fmi2Import = fmi::import::from_path(fmu_path()).unwrap();
    let mut inst = start(&import, "mech-micromotion", true, inputs(200e5));
    let fmu_200 = centres(&mut inst);
    let (cli_200, cli_iterations) = converged_centres(at_200);
    let iterations = integers(&mut inst, &[vr::MICROMOTION_ITERATIONS])[0];
    let converged = booleans(&mut inst, &[vr::MICROMOTION, vr::MICROMOTION_CONVERGED]);
    eprintln!(
        "FMU centres at 200 bar {fmu_200:?} m after {iterations} iterations; simulate --micromotion {cli_200:?} m after {cli_iterations}"
    );
    assert_eq!(converged, [true, true]);
    assert!((1..=10).contains(&iterations));
    for (g, c) in fmu_200.iter().enumerate() {
        let r = c[0].hypot(c[1]);
        assert!(r > 5e-6, "gear {g} offset {r} m");
    }
    assert!(
        distance(&fmu_200, &cli_200) < 0.2e-6,
        "{fmu_200:?} vs {cli_200:?}"
    );
    // Initialisation costs no simulated time: the shaft is at its start.
    assert_eq!(reals(&mut inst, &[vr::SHAFT_PHI])[0], 0.0);
    assert_eq!(integers(&mut inst, &[vr::REVOLUTIONS])[0], 0);

    // One revolution at 200 bar: the centres stay where they converged.
    let period = TAU / OMEGA;
    let steps = |revs: f64| (revs * period / H).round() as usize;
    let mut t = 0.0;
    for _ in 0..steps(1.05) {
        inst.do_step(t, H, true).unwrap();
        t += H;
    }
    let moved = distance(&centres(&mut inst), &fmu_200);
    eprintln!("after one revolution at 200 bar the centres moved {moved:e} m");
    assert!(moved < 0.2e-6, "moved {moved:e} m");
    // Then 100 bar for three revolutions (from a saved state, replayed below).
    let saved = inst.get_fmu_state().unwrap();
    let t_saved = t;
    inst.set_real(&[vr::OUTLET_P], &[100e5]).unwrap();
    let mut history = vec![centres(&mut inst)];
    for _ in 0..3 {
        for _ in 0..steps(1.0) {
            inst.do_step(t, H, true).unwrap();
            t += H;
        }
        history.push(centres(&mut inst));
    }
    let (cli_100, _) = converged_centres(at_100);
    let gap: Vec<f64> = history.iter().map(|c| distance(c, &cli_100)).collect();
    eprintln!(
        "distance to the 100 bar centres of simulate --micromotion after each revolution: {:?} um",
        gap.iter().map(|d| d * 1e6).collect::<Vec<_>>()
    );
    assert!(distance(&fmu_200, &cli_100) > 2e-6, "the test needs a move");
    assert!(gap[1] < gap[0] && gap[2] < gap[1], "{gap:?}");
    assert!(gap[3] < 0.5 * gap[0] && gap[3] < gap[2], "{gap:?}");

    // The FMU state carries the centres and the micromotion mode: rolled back, the first
    // revolution at 100 bar is replayed bit for bit; serialized and restored in a fresh
    // instance (instantiated without micromotion), it continues with micromotion and the
    // loop's report.
    inst.set_fmu_state(&saved).ok().unwrap();
    let bytes = inst.serialize_fmu_state(&saved).unwrap();
    inst.set_real(&[vr::OUTLET_P], &[100e5]).unwrap();
    let mut t = t_saved;
    for _ in 0..steps(1.0) {
        inst.do_step(t, H, true).unwrap();
        t += H;
    }
    assert_eq!(centres(&mut inst), history[1]);
    let mut fresh = start(&import, "mech-micromotion-fresh", false, inputs(100e5));
    let state = fresh.deserialize_fmu_state(&bytes).unwrap();
    fresh.set_fmu_state(&state).ok().unwrap();
    assert_eq!(centres(&mut fresh), history[0]);
    assert_eq!(
        booleans(&mut fresh, &[vr::MICROMOTION, vr::MICROMOTION_CONVERGED]),
        [true, true]
    );
    assert_eq!(
        integers(&mut fresh, &[vr::MICROMOTION_ITERATIONS])[0],
        iterations
    );
    fresh.set_real(&[vr::OUTLET_P], &[100e5]).unwrap();
    let mut t = t_saved;
    for _ in 0..steps(1.0) {
        fresh.do_step(t, H, true).unwrap();
        t += H;
    }
    // A serialized state restarts the integrator: the same continuation to integration
    // error (docs/fmu.md), here within 0.05 um of the in-memory one.
    assert!(distance(&centres(&mut fresh), &history[1]) < 0.05e-6);
    inst.terminate().unwrap();
}

/// The loop needs a turning shaft: micromotion at shaft.w = 0 is refused when leaving
/// initialisation (fmi2Error), not a hang or a crash.
#[test]
fn micromotion_at_standstill_is_refused_at_initialisation() {
    let import: Fmi2Import = fmi::import::from_path(fmu_path()).unwrap();
    let mut inst = import
        .instantiate_cs("mech-standstill", false, true)
        .unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.set_real(&[vr::SHAFT_W], &[0.0]).unwrap();
    inst.set_boolean(&[vr::MICROMOTION], &[1]).unwrap();
    inst.enter_initialization_mode().unwrap();
    assert!(inst.exit_initialization_mode().is_err());
}
