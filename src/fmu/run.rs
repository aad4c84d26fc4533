//! The FMU importer side: the packaged FMUs run through the FMI interface with the `fmi`
//! crate, as any master would (`gearpump fmu --run`, the rig benchmark, the FMU tests).
//! Behind the `importer` feature: the FMU's own shared library does not carry it.
#![forbid(unsafe_code)]

use crate::variables::{OutputValues, Value, VarType};
use std::path::{Path, PathBuf};

/// Why a run through the FMI interface stopped: the FMU could not be imported or
/// instantiated, or an FMI call was refused (`call` names it, with the time for a step).
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error("cannot import {}: {error}", path.display())]
    Import { path: PathBuf, error: fmi::Error },
    #[error("{call}: {error}")]
    Instantiate {
        call: &'static str,
        error: fmi::Error,
    },
    #[error("{call}: {error}")]
    Call {
        call: String,
        error: fmi::fmi2::Fmi2Error,
    },
    #[error("{0}")]
    Argument(String),
}

/// A run of a packaged FMU through the FMI interface (imported with the `fmi` crate).
#[derive(Debug, Clone, PartialEq)]
pub struct RunSettings {
    /// Inlet and outlet pressure \[Pa\], shaft speed \[rad/s\].
    pub p_inlet: f64,
    pub p_outlet: f64,
    pub omega: f64,
    /// Simulated time \[s\] and communication step \[s\].
    pub duration: f64,
    pub step: f64,
    /// The FMU's Boolean parameter `micromotion`.
    pub micromotion: bool,
    /// `fluid.T` at the start and at the end of the run \[K\], set before every step on the
    /// straight line between them (None: the FMU's start value throughout).
    pub temperature: Option<(f64, f64)>,
}

/// The FMU's variables at the end of a run, read through fmi2GetReal/Integer/Boolean (SI
/// units): the inputs read back, the parameters the summary names, and every output of the
/// catalogue but the chamber arrays ([`crate::variables::pump_outputs`]).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct EndValues {
    pub p_inlet: f64,
    pub p_outlet: f64,
    pub omega: f64,
    /// `fluid.T` \[K\].
    pub temperature: f64,
    /// The Boolean parameter `micromotion`.
    pub micromotion: bool,
    /// The parameter `solver.rtol` (the tolerance the run integrated at).
    pub rtol: f64,
    pub outputs: OutputValues,
}

/// What a run reports: the outputs at the end, the mean of each completed revolution, and
/// the time series of `outlet.Q` and `shaft.tau` at the communication points.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RunSummary {
    pub steps: usize,
    pub end: EndValues,
    /// `Q_mean` after each completed revolution, in order [m3/s].
    pub revolution_means: Vec<f64>,
    /// Mean of `outlet.Q_avg` (the exact step average) over the whole run [m3/s].
    pub run_mean_delivery_flow: f64,
    /// `outlet.V` at the end \[m3\].
    pub delivered_volume: f64,
    /// Wall time of instantiation and initialisation (surface tables, micromotion loop) and
    /// of the steps \[s\].
    pub init_wall_time_s: f64,
    pub wall_time_s: f64,
    #[serde(skip)]
    pub time: Vec<f64>,
    #[serde(skip)]
    pub outlet_flow: Vec<f64>,
    #[serde(skip)]
    pub torque: Vec<f64>,
}

/// Import `fmu_path` with the `fmi` crate and run it once in Co-Simulation.
pub fn run_fmu(fmu_path: &Path, s: &RunSettings) -> Result<RunSummary, RunError> {
    use crate::variables::vr;
    use fmi::fmi2::import::Fmi2Import;
    use fmi::fmi2::instance::{CoSimulation, Common};
    let started = std::time::Instant::now();
    let import: Fmi2Import =
        fmi::import::from_path(fmu_path).map_err(|error| RunError::Import {
            path: fmu_path.to_path_buf(),
            error,
        })?;
    let mut inst = import
        .instantiate_cs("gearpump-run", false, false)
        .map_err(|error| RunError::Instantiate {
            call: "fmi2Instantiate failed",
            error,
        })?;
    let fail = |what: &str, error: fmi::fmi2::Fmi2Error| RunError::Call {
        call: what.to_string(),
        error,
    };
    let n = (s.duration / s.step).round().max(1.0) as usize;
    // Whole steps: the stop time is where they end (FMI 2.0: no step past stopTime).
    inst.setup_experiment(None, 0.0, Some(n as f64 * s.step))
        .map_err(|e| fail("fmi2SetupExperiment", e))?;
    inst.set_real(
        &[vr::INLET_P, vr::OUTLET_P, vr::SHAFT_W],
        &[s.p_inlet, s.p_outlet, s.omega],
    )
    .map_err(|e| fail("fmi2SetReal", e))?;
    inst.set_boolean(&[vr::MICROMOTION], &[i32::from(s.micromotion)])
        .map_err(|e| fail("fmi2SetBoolean", e))?;
    if let Some((t0, _)) = s.temperature {
        inst.set_real(&[vr::FLUID_T], &[t0])
            .map_err(|e| fail("fmi2SetReal (fluid.T)", e))?;
    }
    inst.enter_initialization_mode()
        .map_err(|e| fail("fmi2EnterInitializationMode", e))?;
    inst.exit_initialization_mode()
        .map_err(|e| fail("fmi2ExitInitializationMode", e))?;
    let init_wall_time_s = started.elapsed().as_secs_f64();
    let outs = [
        vr::OUTLET_Q,
        vr::OUTLET_Q_AVG,
        vr::SHAFT_TAU,
        vr::OUTLET_V,
        vr::Q_MEAN,
    ];
    let mut values = [0.0; 5];
    let mut revolutions = [0];
    let mut summary = RunSummary {
        steps: n,
        end: EndValues::default(),
        revolution_means: Vec::new(),
        run_mean_delivery_flow: 0.0,
        delivered_volume: 0.0,
        init_wall_time_s,
        wall_time_s: 0.0,
        time: Vec::with_capacity(n),
        outlet_flow: Vec::with_capacity(n),
        torque: Vec::with_capacity(n),
    };
    let start = std::time::Instant::now();
    let mut sum_avg = 0.0;
    for i in 0..n {
        let t = i as f64 * s.step;
        if let Some((t0, t1)) = s.temperature {
            let temperature = t0 + (t1 - t0) * (i as f64 / n as f64);
            inst.set_real(&[vr::FLUID_T], &[temperature])
                .map_err(|e| fail(&format!("fmi2SetReal (fluid.T) at t = {t}"), e))?;
        }
        inst.do_step(t, s.step, true)
            .map_err(|e| fail(&format!("fmi2DoStep at t = {t}"), e))?;
        inst.get_real(&outs, &mut values)
            .map_err(|e| fail("fmi2GetReal", e))?;
        inst.get_integer(&[vr::REVOLUTIONS], &mut revolutions)
            .map_err(|e| fail("fmi2GetInteger", e))?;
        if revolutions[0] as usize > summary.revolution_means.len() {
            summary.revolution_means.push(values[4]);
        }
        summary.time.push(t + s.step);
        summary.outlet_flow.push(values[0]);
        summary.torque.push(values[2]);
        sum_avg += values[1];
    }
    summary.wall_time_s = start.elapsed().as_secs_f64();
    summary.run_mean_delivery_flow = sum_avg / n as f64;
    summary.delivered_volume = values[3];

    let rtol_vr = crate::variables::PUMP_PARAMETERS
        .iter()
        .find(|p| p.name == "solver.rtol")
        .expect("the parameter table has solver.rtol")
        .vr;
    let mut r = [0.0; 5];
    inst.get_real(
        &[vr::INLET_P, vr::OUTLET_P, vr::SHAFT_W, rtol_vr, vr::FLUID_T],
        &mut r,
    )
    .map_err(|e| fail("fmi2GetReal", e))?;
    let mut micromotion = [0];
    inst.get_boolean(&[vr::MICROMOTION], &mut micromotion)
        .map_err(|e| fail("fmi2GetBoolean", e))?;
    let mut outputs = OutputValues::default();
    for o in crate::variables::pump_outputs(0) {
        let v = &o.variable;
        let value = match v.ty {
            VarType::Real => {
                let mut x = [0.0];
                inst.get_real(&[v.vr], &mut x).map(|_| Value::Real(x[0]))
            }
            VarType::Integer => {
                let mut x = [0];
                inst.get_integer(&[v.vr], &mut x)
                    .map(|_| Value::Integer(x[0]))
            }
            VarType::Boolean => {
                let mut x = [0];
                inst.get_boolean(&[v.vr], &mut x)
                    .map(|_| Value::Boolean(x[0] != 0))
            }
            VarType::String => unreachable!("the pump has no String output"),
        }
        .map_err(|e| fail(&format!("fmi2Get{} of `{}`", v.ty.xml_name(), v.name), e))?;
        outputs.0.insert(v.name.clone(), value);
    }
    summary.end = EndValues {
        p_inlet: r[0],
        p_outlet: r[1],
        omega: r[2],
        temperature: r[4],
        micromotion: micromotion[0] != 0,
        rtol: r[3],
        outputs,
    };
    inst.terminate().map_err(|e| fail("fmi2Terminate", e))?;
    Ok(summary)
}

/// How the coupled run exchanges the pump's outlet with the line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Coupling {
    /// The pump takes the line's `pump.p` as its `outlet.p` (held over the step).
    Plain,
    /// The pump takes the line's `pump.c`, `pump.Zc` (`outlet.tlm = true`).
    Tlm,
}

/// A run of GearPump.fmu and DeliveryLine.fmu stepped together (both imported with the
/// `fmi` crate). Each communication step is Gauss-Seidel, as the Rust rig is: the pump
/// steps first with the line's outputs at the communication point, then the line steps
/// with the pump's `outlet.Q_avg` of that same step (the flow it delivered over it, so the
/// line receives exactly the pump's volume). With TLM the line's `tlm.horizon` is set to
/// the communication step.
#[derive(Debug, Clone)]
pub struct CoupledSettings {
    pub coupling: Coupling,
    /// Shaft speed [rad/s], inlet and tank pressure \[Pa\].
    pub omega: f64,
    pub p_inlet: f64,
    pub p_tank: f64,
    /// The line (its FMU parameters; far end: the orifice) and its initial steady flow
    /// [m3/s] (the master sets `pump.Q` to it before initialisation). For plain coupling
    /// `pump_end_volume_m3` should be the pump's outlet-port volume (in TLM mode the pump
    /// has that volume itself and the line's must be 0).
    pub line: crate::line::LineParams,
    pub initial_flow: f64,
    /// Communication step \[s\].
    pub step: f64,
    /// Time run before recording \[s\] and recorded time \[s\].
    pub settle: f64,
    pub record: f64,
}

/// What a coupled run gives: the recorded traces at the communication points, or how far
/// it got.
#[derive(Debug, Clone, Default)]
pub struct CoupledResult {
    pub time: Vec<f64>,
    pub tap_pressure: Vec<f64>,
    pub pump_pressure: Vec<f64>,
    pub delivery_flow: Vec<f64>,
    /// The first failure (a step refused or discarded, a non-finite or absurd output),
    /// with the time it happened; the traces stop there.
    pub failure: Option<String>,
    pub steps: usize,
    pub wall_time_s: f64,
}

impl CoupledResult {
    pub fn mean(x: &[f64]) -> f64 {
        x.iter().sum::<f64>() / x.len() as f64
    }
}

/// Import both FMUs and run them coupled.
pub fn run_coupled(
    pump_fmu: &Path,
    line_fmu: &Path,
    s: &CoupledSettings,
) -> Result<CoupledResult, RunError> {
    run_coupled_with(pump_fmu, line_fmu, s, &[])
}

/// [`run_coupled`] with String parameters of the pump set before initialisation (value
/// reference, value), e.g. `fidelity`.
pub fn run_coupled_with(
    pump_fmu: &Path,
    line_fmu: &Path,
    s: &CoupledSettings,
    pump_strings: &[(u32, &str)],
) -> Result<CoupledResult, RunError> {
    use crate::variables::{line_vr, vr, LINE_PARAMETERS};
    use fmi::fmi2::import::Fmi2Import;
    use fmi::fmi2::instance::{CoSimulation, Common};
    let import = |p: &Path| -> Result<Fmi2Import, RunError> {
        fmi::import::from_path(p).map_err(|error| RunError::Import {
            path: p.to_path_buf(),
            error,
        })
    };
    let (pump_import, line_import) = (import(pump_fmu)?, import(line_fmu)?);
    let fail = |what: &str, error: fmi::fmi2::Fmi2Error| RunError::Call {
        call: what.to_string(),
        error,
    };
    let instantiate = |call: &'static str| move |error| RunError::Instantiate { call, error };
    let mut line = line_import
        .instantiate_cs("line", false, false)
        .map_err(instantiate("fmi2Instantiate (line)"))?;
    let mut pump = pump_import
        .instantiate_cs("pump", false, false)
        .map_err(instantiate("fmi2Instantiate (pump)"))?;
    let n_settle = (s.settle / s.step).round() as usize;
    let n = n_settle + (s.record / s.step).round() as usize;
    // The stop time is where the steps end (whole steps: rounding may pass settle + record,
    // and FMI 2.0 forbids a step past a defined stopTime).
    let stop = n as f64 * s.step;
    line.setup_experiment(None, 0.0, Some(stop))
        .map_err(|e| fail("line fmi2SetupExperiment", e))?;
    pump.setup_experiment(None, 0.0, Some(stop))
        .map_err(|e| fail("pump fmi2SetupExperiment", e))?;
    let (vrs, values): (Vec<u32>, Vec<f64>) = LINE_PARAMETERS
        .iter()
        .map(|p| (p.vr, (p.get)(&s.line)))
        .unzip();
    line.set_real(&vrs, &values)
        .map_err(|e| fail("line fmi2SetReal (parameters)", e))?;
    line.set_integer(&[line_vr::REACHES], &[s.line.reaches as i32])
        .map_err(|e| fail("line fmi2SetInteger", e))?;
    let tlm = s.coupling == Coupling::Tlm;
    if tlm {
        // pump.c: the line's mean wave variable over each communication step.
        line.set_real(&[line_vr::TLM_HORIZON], &[s.step])
            .map_err(|e| fail("line fmi2SetReal (tlm.horizon)", e))?;
    }
    line.set_real(
        &[line_vr::PUMP_Q, line_vr::TANK_P],
        &[s.initial_flow, s.p_tank],
    )
    .map_err(|e| fail("line fmi2SetReal (inputs)", e))?;
    line.enter_initialization_mode()
        .map_err(|e| fail("line fmi2EnterInitializationMode", e))?;
    line.exit_initialization_mode()
        .map_err(|e| fail("line fmi2ExitInitializationMode", e))?;
    let line_out = [
        line_vr::PUMP_P,
        line_vr::TAP_P,
        line_vr::PUMP_C,
        line_vr::PUMP_ZC,
    ];
    let mut lo = [0.0; 4];
    line.get_real(&line_out, &mut lo)
        .map_err(|e| fail("line fmi2GetReal", e))?;
    pump.set_boolean(&[vr::OUTLET_TLM], &[tlm as i32])
        .map_err(|e| fail("pump fmi2SetBoolean", e))?;
    for &(vr, value) in pump_strings {
        let value = std::ffi::CString::new(value).map_err(|_| {
            RunError::Argument(format!("the String parameter {vr} holds a NUL byte"))
        })?;
        pump.set_string(&[vr], &[value])
            .map_err(|e| fail("pump fmi2SetString", e))?;
    }
    // The pump starts at the line's steady pump-end pressure (with TLM: its port does).
    pump.set_real(
        &[
            vr::INLET_P,
            vr::OUTLET_P,
            vr::SHAFT_W,
            vr::OUTLET_C,
            vr::OUTLET_ZC,
        ],
        &[s.p_inlet, lo[0], s.omega, lo[2], lo[3]],
    )
    .map_err(|e| fail("pump fmi2SetReal", e))?;
    pump.enter_initialization_mode()
        .map_err(|e| fail("pump fmi2EnterInitializationMode", e))?;
    pump.exit_initialization_mode()
        .map_err(|e| fail("pump fmi2ExitInitializationMode", e))?;
    let mut r = CoupledResult::default();
    let wall = std::time::Instant::now();
    let mut q = [0.0];
    for k in 0..n {
        let t = k as f64 * s.step;
        let at = |what: &str, error: fmi::fmi2::Fmi2Error| RunError::Call {
            call: format!("{what} at t = {t:.6} s"),
            error,
        };
        let outcome = (|| -> Result<(), RunError> {
            if tlm {
                pump.set_real(&[vr::OUTLET_C, vr::OUTLET_ZC], &[lo[2], lo[3]])
                    .map_err(|e| at("pump fmi2SetReal", e))?;
            } else {
                pump.set_real(&[vr::OUTLET_P], &[lo[0]])
                    .map_err(|e| at("pump fmi2SetReal", e))?;
            }
            pump.do_step(t, s.step, true)
                .map_err(|e| at("pump fmi2DoStep", e))?;
            pump.get_real(&[vr::OUTLET_Q_AVG], &mut q)
                .map_err(|e| at("pump fmi2GetReal", e))?;
            line.set_real(&[line_vr::PUMP_Q], &q)
                .map_err(|e| at("line fmi2SetReal", e))?;
            line.do_step(t, s.step, true)
                .map_err(|e| at("line fmi2DoStep", e))?;
            line.get_real(&line_out, &mut lo)
                .map_err(|e| at("line fmi2GetReal", e))?;
            Ok(())
        })();
        r.steps = k + 1;
        if let Err(e) = outcome {
            r.failure = Some(e.to_string());
            break;
        }
        if k >= n_settle {
            r.time.push(t + s.step);
            r.pump_pressure.push(lo[0]);
            r.tap_pressure.push(lo[1]);
            r.delivery_flow.push(q[0]);
        }
    }
    r.wall_time_s = wall.elapsed().as_secs_f64();
    Ok(r)
}
