//! Issue 15: the FMI contract points that misuse and stress found broken, each reproduced
//! through the packaged GearPump.fmu (the `fmi` crate dlopens its shared library). Calls
//! that could hang run in a thread under a bounded timeout, so a regression fails instead
//! of blocking the test run.

mod common;

use common::pump_fmu as fmu_path;
use common::within;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::Fmi2Error;
use fmi::traits::FmiStatus;
use gearpump::fmu::default_library;
use gearpump::variables::vr;
use serde_json::Value;

const H: f64 = 1e-4;

fn import() -> Fmi2Import {
    fmi::import::from_path(fmu_path()).unwrap()
}

fn instantiate(imp: &Fmi2Import, name: &str) -> InstanceCS {
    imp.instantiate_cs(name, false, false).unwrap()
}

fn initialise(inst: &mut InstanceCS, start: f64, stop: Option<f64>) {
    inst.setup_experiment(None, start, stop).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
}

fn real(inst: &mut InstanceCS, r: u32) -> f64 {
    let mut v = [f64::NAN];
    inst.get_real(&[r], &mut v).unwrap();
    v[0]
}

fn is_error(r: Result<fmi::fmi2::Fmi2Res, Fmi2Error>) -> bool {
    matches!(r, Err(Fmi2Error::Error))
}

/// Defect 1: fluid.K_beta = 1e-12 (> 0 but tiny) hung the first fmi2DoStep. The step must
/// return, and with the exponential law (K -> 0) it gives what K_beta = 0 gives.
#[test]
fn a_tiny_bulk_modulus_coefficient_steps_in_bounded_time() {
    let flows = within(120, "fmi2DoStep with fluid.K_beta = 1e-12", || {
        let imp = import();
        [1e-12, 0.0].map(|k| {
            let mut inst = instantiate(&imp, "tiny-k");
            inst.set_real(&[103], &[k]).unwrap();
            initialise(&mut inst, 0.0, None);
            let mut t = 0.0;
            for _ in 0..5 {
                inst.do_step(t, H, true).unwrap();
                t += H;
            }
            real(&mut inst, vr::OUTLET_V)
        })
    });
    // K u^2 / 2 ~ 1e-16 relative: the two laws agree far below the tolerance.
    assert!((flows[0] / flows[1] - 1.0).abs() < 1e-6, "{flows:?}");
}

/// Defect 4: a refused fmi2SetReal set nothing, in any order of its value references.
#[test]
fn a_refused_set_has_no_effect() {
    let imp = import();
    let mut inst = instantiate(&imp, "atomic");
    let w0 = {
        inst.setup_experiment(None, 0.0, None).unwrap();
        inst.enter_initialization_mode().unwrap();
        real(&mut inst, vr::SHAFT_W)
    };
    for (vrs, values) in [
        (vec![vr::SHAFT_W, 9999], vec![50.0, 1.0]),
        (vec![9999, vr::SHAFT_W], vec![1.0, 50.0]),
        (vec![vr::SHAFT_W, vr::INLET_P], vec![50.0, f64::NAN]),
        (vec![vr::INLET_P, vr::SHAFT_W], vec![f64::NAN, 50.0]),
        (vec![vr::SHAFT_W, vr::OUTLET_Q], vec![50.0, 1.0]),
    ] {
        assert!(is_error(inst.set_real(&vrs, &values)), "{vrs:?}");
        assert_eq!(real(&mut inst, vr::SHAFT_W), w0, "{vrs:?}");
    }
    assert!(inst.set_real(&[vr::SHAFT_W], &[50.0]).is_ok());
    assert_eq!(real(&mut inst, vr::SHAFT_W), 50.0);
}

/// Defect 6: with stopTimeDefined a step past stopTime is fmi2Error and has no effect.
#[test]
fn a_step_past_the_stop_time_is_refused() {
    let imp = import();
    let mut inst = instantiate(&imp, "stop");
    initialise(&mut inst, 0.0, Some(2.5 * H));
    inst.do_step(0.0, H, true).unwrap();
    inst.do_step(H, H, true).unwrap();
    assert!(is_error(inst.do_step(2.0 * H, H, true)));
    // The instance is still at 2 H and may step to the stop time.
    assert!(inst.do_step(2.0 * H, 0.5 * H, true).is_ok());
}

/// Defect 3: at startTime = 1e12 (and 1e15, where no step progressed) the FMU integrates
/// in the time since the start: the outputs are those of a run started at 0, bit for bit.
#[test]
fn a_large_start_time_gives_the_run_started_at_zero() {
    let phi = within(120, "steps at a large start time", || {
        let imp = import();
        [0.0, 1e9, 1e12, 1e15].map(|t0| {
            let mut inst = instantiate(&imp, "start-time");
            initialise(&mut inst, t0, None);
            let mut t = t0;
            for _ in 0..10 {
                inst.do_step(t, H, true).unwrap();
                t += H;
            }
            [
                real(&mut inst, vr::SHAFT_PHI),
                real(&mut inst, vr::OUTLET_V),
            ]
        })
    });
    assert!(phi[0][0] > 0.0);
    for p in &phi[1..] {
        assert_eq!(p, &phi[0]);
    }
}

// ---- serialized states ----------------------------------------------------------------

/// The frame of a serialized state (README "Behaviour at the FMI interface"): "GPST",
/// version u32, payload length u64, CRC-32 u32 (all little-endian), then the payload.
fn unframe(bytes: &[u8]) -> Vec<u8> {
    assert_eq!(&bytes[..4], b"GPST");
    bytes[20..].to_vec()
}

fn frame(payload: &[u8]) -> Vec<u8> {
    let mut b = b"GPST".to_vec();
    b.extend_from_slice(&2u32.to_le_bytes());
    b.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    b.extend_from_slice(&crc32fast::hash(payload).to_le_bytes());
    b.extend_from_slice(payload);
    b
}

/// GearPump's payload: lifecycle code, "GPFMU01\0", header length u64, header JSON, model
/// JSON. Returns (code, header, model).
fn split(payload: &[u8]) -> (u8, Value, Value) {
    let rest = &payload[1 + 8..];
    let len = u64::from_le_bytes(rest[..8].try_into().unwrap()) as usize;
    let header = serde_json::from_slice(&rest[8..8 + len]).unwrap();
    let model = serde_json::from_slice(&rest[8 + len..]).unwrap();
    (payload[0], header, model)
}

fn join(code: u8, header: &Value, model: &Value) -> Vec<u8> {
    let h = serde_json::to_vec(header).unwrap();
    let mut p = vec![code];
    p.extend_from_slice(b"GPFMU01\0");
    p.extend_from_slice(&(h.len() as u64).to_le_bytes());
    p.extend_from_slice(&h);
    p.extend_from_slice(&serde_json::to_vec(model).unwrap());
    frame(&p)
}

/// Defect 2: corrupted bytes are refused by the frame (length, checksum); states that are
/// well formed but absurd (a sample count of 1e18, a time of 1e300, negative masses, gear
/// centres 1 m off) are refused by the plausibility checks instead of hanging or stepping
/// to nonsense. A state that was re-framed unchanged is accepted (the forgery is sound).
#[test]
fn corrupted_and_implausible_serialized_states_are_refused() {
    within(120, "deserializing corrupted states", || {
        let imp = import();
        let mut inst = instantiate(&imp, "corrupt");
        initialise(&mut inst, 0.0, None);
        let mut t = 0.0;
        for _ in 0..20 {
            inst.do_step(t, H, true).unwrap();
            t += H;
        }
        let state = inst.get_fmu_state().unwrap();
        let bytes = inst.serialize_fmu_state(&state).unwrap();
        let payload = unframe(&bytes);
        for i in [3, 10, 17, bytes.len() / 2, bytes.len() - 1] {
            let mut b = bytes.clone();
            b[i] ^= 0x10;
            assert!(inst.deserialize_fmu_state(&b).is_err(), "byte {i} flipped");
        }
        assert!(inst
            .deserialize_fmu_state(&bytes[..bytes.len() - 3])
            .is_err());

        let (code, header, model) = split(&payload);
        assert!(inst
            .deserialize_fmu_state(&join(code, &header, &model))
            .is_ok());
        type Edit = fn(&mut Value, &mut Value);
        let edits: [(&str, Edit); 5] = [
            ("sample count 1e18", |_, m| {
                m["rest"]["tracker"]["samples_per_rev"] = Value::from(1_000_000_000_000_000_000u64)
            }),
            ("time 1e300", |h, m| {
                h["layer"]["elapsed"] = Value::from(1e300);
                m["solver"]["t"] = Value::from(1e300);
            }),
            ("negative masses", |_, m| {
                let y = m["solver"]["y"].as_array_mut().unwrap();
                for v in y[1..25].iter_mut() {
                    *v = Value::from(-v.as_f64().unwrap());
                }
            }),
            ("centre 1 m off", |_, m| {
                m["rest"]["centre_offsets"] = serde_json::json!([[1.0, 0.0], [0.0, 0.0]])
            }),
            ("shaft angle 1e18 rad", |_, m| {
                m["solver"]["y"][0] = Value::from(1e18)
            }),
        ];
        for (what, edit) in edits {
            let (mut h, mut m) = (header.clone(), model.clone());
            edit(&mut h, &mut m);
            assert!(
                inst.deserialize_fmu_state(&join(code, &h, &m)).is_err(),
                "{what} was accepted"
            );
        }
        // The instance is untouched and steps on.
        assert!(inst.do_step(t, H, true).is_ok());
    });
}

/// The delivery line bounds its work per communication step: a step of 1e5 s (some 1e9
/// grid steps) is discarded at once, and the line still steps normally afterwards from a
/// restored state.
#[test]
fn the_line_discards_an_unbounded_step_at_once() {
    within(60, "DeliveryLine fmi2DoStep of 1e5 s", || {
        let lib = default_library().unwrap();
        let dir = tempfile::Builder::new()
            .prefix("gearpump-contract-line-")
            .tempdir()
            .unwrap();
        let path = gearpump::fmu::package_line_fmu(&lib, dir.path()).unwrap();
        let imp: Fmi2Import = fmi::import::from_path(&path).unwrap();
        let mut inst = instantiate(&imp, "line-long");
        initialise(&mut inst, 0.0, None);
        let state = inst.get_fmu_state().unwrap();
        assert!(matches!(
            inst.do_step(0.0, 1e5, true),
            Err(Fmi2Error::Discard)
        ));
        inst.set_fmu_state(&state).ok().unwrap();
        assert!(inst.do_step(0.0, 1e-3, true).is_ok());
    });
}
