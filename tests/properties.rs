//! Issue 15: property-based tests (proptest, deterministic seed so that CI runs the same
//! cases every time).
//!
//! * The pump-file loader: a random key of the reference file gets a random value (any
//!   magnitude and sign, 0, a text, a Boolean, a whole number). Either the loader refuses,
//!   naming `section.key`, or the pump it accepts simulates one revolution with finite
//!   outputs (what `gearpump simulate` would run): `check` (the loader and the geometric
//!   limits between keys) accepts nothing `simulate` rejects.
//! * Random FMI call sequences on the raw binding of GearPump.so (states, order, values):
//!   no fmi2Fatal (no panic), every call returns within a bounded time, and every status
//!   other than fmi2OK comes with a log message.

mod common;

use fmi::fmi2::binding as b;
use fmi::fmi2::import::Fmi2Import;
use fmi::traits::FmiImport;
use gearpump::config::REFERENCE_PUMP_TOML;
use gearpump::geometry::build_tables;
use gearpump::model::{Inputs, ModelParameters, PumpModel};
use gearpump::variables::{pump_model_info, vr};
use gearpump::PumpDefinition;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use std::ffi::CString;
use std::sync::{Arc, OnceLock};
use std::time::{Duration, Instant};

fn runner(cases: u32) -> TestRunner {
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    TestRunner::new_with_rng(config, TestRng::deterministic_rng(RngAlgorithm::ChaCha))
}

// ---- the pump-file loader ----------------------------------------------------------------

/// (line index, `section.key`) of every `key = value` line of the reference file, the
/// section found independently of the loader (array tables numbered from 0).
fn keys() -> Vec<(usize, String)> {
    let mut section = String::new();
    let mut grooves = 0;
    let mut out = Vec::new();
    for (i, line) in REFERENCE_PUMP_TOML.lines().enumerate() {
        let l = line.split('#').next().unwrap_or("").trim();
        if l == "[[grooves]]" {
            section = format!("grooves[{grooves}]");
            grooves += 1;
        } else if l.starts_with('[') {
            section = l.trim_matches(|c| c == '[' || c == ']').to_string();
        } else if let Some((k, _)) = l.split_once('=') {
            if !section.is_empty() {
                out.push((i, format!("{section}.{}", k.trim())));
            }
        }
    }
    out
}

fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        (-320i32..320, 1.0f64..10.0, any::<bool>()).prop_map(|(e, m, neg)| {
            let x = m * 10f64.powi(e);
            format!("{:e}", if neg { -x } else { x })
        }),
        (0.0f64..100.0).prop_map(|x| format!("{x:?}")),
        Just("0.0".to_string()),
        Just("\"abc\"".to_string()),
        Just("true".to_string()),
        (-5i64..60).prop_map(|n| n.to_string()),
    ]
}

/// One revolution of the pump at 1500 rev/min, 1.12 -> 100 bar, on 1-degree tables.
fn simulates(pump: &PumpDefinition) -> Result<(), String> {
    let parameters = ModelParameters {
        table_step: 1f64.to_radians(),
        ..Default::default()
    };
    let tables = Arc::new(build_tables(pump, parameters.table_step).map_err(|e| e.to_string())?);
    let omega = 1500.0 * std::f64::consts::TAU / 60.0;
    let inputs = Inputs {
        p_inlet: 1.12e5,
        p_outlet: 100e5,
        omega,
    };
    let mut model =
        PumpModel::with_tables(pump, tables, parameters, inputs).map_err(|e| e.to_string())?;
    let out = *model
        .step_to(std::f64::consts::TAU / omega)
        .map_err(|e| e.to_string())?;
    let p = model.chamber_pressures();
    if [out.delivery_flow, out.torque]
        .iter()
        .chain(&p)
        .all(|v| v.is_finite())
    {
        Ok(())
    } else {
        Err("non-finite outputs".into())
    }
}

#[test]
fn a_pump_file_that_passes_the_loader_simulates() {
    let keys = keys();
    assert!(keys.len() > 30, "{}", keys.len());
    let lines: Vec<&str> = REFERENCE_PUMP_TOML.lines().collect();
    let (refused, simulated) = (std::cell::Cell::new(0), std::cell::Cell::new(0));
    let mut run = runner(40);
    run.run(&(0..keys.len(), value()), |(k, v)| {
        let (line, path) = &keys[k];
        let key = path.rsplit('.').next().unwrap();
        let mut text: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
        text[*line] = format!("{key} = {v}");
        // What `gearpump check` runs: the loader, then the geometric limits between keys.
        let checked = PumpDefinition::from_toml_str(&text.join("\n"))
            .map_err(|e| e.to_string())
            .and_then(|p| {
                gearpump::geometry::layout(&p)
                    .map(|_| p)
                    .map_err(|e| e.to_string())
            });
        match checked {
            Err(e) => {
                refused.set(refused.get() + 1);
                prop_assert!(e.contains(path.as_str()), "{path} = {v}: {e}");
            }
            Ok(pump) => {
                simulated.set(simulated.get() + 1);
                let r = simulates(&pump);
                prop_assert!(r.is_ok(), "{path} = {v} passes the loader but: {:?}", r);
            }
        }
        Ok(())
    })
    .unwrap();
    let (refused, simulated) = (refused.get(), simulated.get());
    eprintln!("{refused} mutated files refused, {simulated} accepted and simulated");
    assert!(refused > 0 && simulated > 0);
}

// ---- random FMI call sequences -------------------------------------------------------------

/// The number of messages logged for the instance `name`.
fn logged(name: &str) -> usize {
    common::log_capture::messages(name).len()
}

#[derive(Debug, Clone)]
enum Call {
    Setup(f64, Option<f64>),
    Enter,
    Exit,
    Step(f64),
    SetReal(u32, f64),
    Get(u32),
    GetState,
    SetState(usize),
    FreeState(usize),
    RoundTrip(usize, Option<usize>),
    Terminate,
    Reset,
}

fn call() -> impl Strategy<Value = Call> {
    let vrs = prop_oneof![
        Just(vr::SHAFT_W),
        Just(vr::INLET_P),
        Just(vr::OUTLET_P),
        Just(vr::OUTLET_Q),
        Just(101u32),
        Just(103u32),
        Just(9999u32),
    ];
    let values = prop_oneof![
        Just(f64::NAN),
        Just(-1.0),
        Just(0.0),
        Just(1e-12),
        Just(150.0),
        Just(2e7),
        Just(1e300),
    ];
    let times = prop_oneof![Just(0.0), Just(1e-4), Just(5e-4), Just(-1.0), Just(1e12)];
    prop_oneof![
        (times.clone(), proptest::option::of(times.clone())).prop_map(|(a, b)| Call::Setup(a, b)),
        Just(Call::Enter),
        Just(Call::Exit),
        Just(Call::Exit),
        prop_oneof![Just(1e-4), Just(3e-4), Just(0.0), Just(-1e-4)].prop_map(Call::Step),
        prop_oneof![Just(1e-4), Just(3e-4)].prop_map(Call::Step),
        (vrs.clone(), values).prop_map(|(r, v)| Call::SetReal(r, v)),
        vrs.prop_map(Call::Get),
        Just(Call::GetState),
        (0usize..3).prop_map(Call::SetState),
        (0usize..3).prop_map(Call::FreeState),
        (0usize..3, proptest::option::of(0usize..200)).prop_map(|(i, f)| Call::RoundTrip(i, f)),
        Just(Call::Terminate),
        Just(Call::Reset),
    ]
}

/// The FMU, packaged once per test process, with the log capture installed first.
fn fmu() -> &'static std::path::PathBuf {
    static FMU: OnceLock<std::path::PathBuf> = OnceLock::new();
    FMU.get_or_init(|| {
        common::log_capture::capture_logs();
        common::pump_fmu().clone()
    })
}

#[test]
fn random_fmi_call_sequences_never_panic_or_hang_and_log_every_refusal() {
    // Bounded as a whole: a call that never returns fails the run instead of blocking it
    // (the per-call bound below only sees calls that come back).
    common::within(600, "the random FMI call sequences", || {
        let imp: Fmi2Import = fmi::import::from_path(fmu()).unwrap();
        let lib = imp.binding("GearPump").unwrap();
        let guid = CString::new(pump_model_info(&PumpDefinition::reference()).guid).unwrap();
        let resources = CString::new(imp.canonical_resource_path_string()).unwrap();
        let callbacks = common::raw_callbacks();
        let case = std::cell::Cell::new(0);
        runner(16)
            .run(&proptest::collection::vec(call(), 1..14), |calls| {
                case.set(case.get() + 1);
                let name = format!("seq{}", case.get());
                let cname = CString::new(name.clone()).unwrap();
                let c = unsafe {
                    lib.fmi2Instantiate(
                        cname.as_ptr(),
                        b::fmi2Type_fmi2CoSimulation,
                        guid.as_ptr(),
                        resources.as_ptr(),
                        &callbacks,
                        0,
                        0,
                    )
                };
                prop_assert!(!c.is_null());
                let mut states: Vec<b::fmi2FMUstate> = Vec::new();
                let mut t = 0.0;
                for call in &calls {
                    let before = logged(&name);
                    let started = Instant::now();
                    let status = unsafe {
                        match *call {
                            Call::Setup(start, stop) => {
                                t = start;
                                lib.fmi2SetupExperiment(
                                    c,
                                    0,
                                    0.0,
                                    start,
                                    stop.is_some() as i32,
                                    stop.unwrap_or(0.0),
                                )
                            }
                            Call::Enter => lib.fmi2EnterInitializationMode(c),
                            Call::Exit => lib.fmi2ExitInitializationMode(c),
                            Call::Step(h) => {
                                let s = lib.fmi2DoStep(c, t, h, 1);
                                if s == b::fmi2Status_fmi2OK {
                                    t += h;
                                }
                                s
                            }
                            Call::SetReal(r, v) => lib.fmi2SetReal(c, &r, 1, &v),
                            Call::Get(r) => {
                                let mut v = 0.0;
                                lib.fmi2GetReal(c, &r, 1, &mut v)
                            }
                            Call::GetState => {
                                let mut s = std::ptr::null_mut();
                                let st = lib.fmi2GetFMUstate(c, &mut s);
                                if !s.is_null() {
                                    states.push(s);
                                }
                                st
                            }
                            Call::SetState(i) => match states.get(i) {
                                Some(&s) => lib.fmi2SetFMUstate(c, s),
                                None => continue,
                            },
                            Call::FreeState(i) => {
                                if i >= states.len() {
                                    continue;
                                }
                                let mut s = states.remove(i);
                                lib.fmi2FreeFMUstate(c, &mut s)
                            }
                            Call::RoundTrip(i, flip) => {
                                let Some(&s) = states.get(i) else { continue };
                                let mut n = 0;
                                let st = lib.fmi2SerializedFMUstateSize(c, s, &mut n);
                                if st != b::fmi2Status_fmi2OK {
                                    st
                                } else {
                                    let mut bytes = vec![0 as b::fmi2Byte; n];
                                    let st = lib.fmi2SerializeFMUstate(c, s, bytes.as_mut_ptr(), n);
                                    if let Some(k) = flip {
                                        bytes[k * n / 200] ^= 4;
                                    }
                                    let mut d = std::ptr::null_mut();
                                    let st2 =
                                        lib.fmi2DeSerializeFMUstate(c, bytes.as_ptr(), n, &mut d);
                                    if !d.is_null() {
                                        states.push(d);
                                    }
                                    st.max(st2)
                                }
                            }
                            Call::Terminate => lib.fmi2Terminate(c),
                            Call::Reset => lib.fmi2Reset(c),
                        }
                    };
                    prop_assert!(
                        started.elapsed() < Duration::from_secs(30),
                        "{call:?} took {:?}",
                        started.elapsed()
                    );
                    prop_assert!(status != b::fmi2Status_fmi2Fatal, "{call:?}: fmi2Fatal");
                    if status != b::fmi2Status_fmi2OK {
                        prop_assert!(
                            logged(&name) > before,
                            "{call:?} returned {status} without a log message"
                        );
                    }
                }
                // States left unfreed are the instance's to free.
                unsafe { lib.fmi2FreeInstance(c) };
                Ok(())
            })
            .unwrap();
    });
}
