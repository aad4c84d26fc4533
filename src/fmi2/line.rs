//! The DeliveryLine model behind the FMI layer: maps the variable table of
//! [`crate::variables::line_model_info`] onto a [`DeliveryLine`].
//!
//! * The FMU needs no resources: every parameter is an FMI parameter (start values are the
//!   [`LineParams`] defaults) and the GUID depends only on the table. The far end is the
//!   fixed orifice to `tank.p`; the pump end is a flow boundary with an optional lumped
//!   volume `pumpEnd.V`: 0 (default) for a TLM-coupled pump, whose outlet port is its own
//!   control volume; the pump's outlet-port volume for plain coupling, where the pump
//!   sees a prescribed outlet pressure and has no port volume of its own.
//! * Parameters are checked when set: a value outside its own range is refused (fmi2Error,
//!   the message names the variable, the value and the allowed range). Limits that depend
//!   on another parameter (`tap.x <= line.length`, `orifice.d <= line.diameter`) are
//!   checked when initialisation is left, so that the order of the sets does not matter.
//! * Initial state: when initialisation is left the line is put in the steady state of the
//!   inputs at that moment (uniform flow `pump.Q` through the orifice to `tank.p`, the
//!   steady friction gradient upstream). With `pump.Q = 0` it is at rest at `tank.p`.
//! * Time stepping: the characteristic grid has its own step dt = L / (N a) (Courant number
//!   1, fixed by the parameters at initialisation). A communication step [t, t + h] runs
//!   the grid while t_line + dt/2 <= t + h, with the inputs held, so the line's clock stays
//!   within dt/2 of the master's: outputs at a communication point are those of the grid
//!   time nearest to it. When h is a multiple of dt (the advice for coupled runs) the
//!   clocks agree exactly; otherwise the line lags or leads by up to dt/2, a time shift of
//!   the outputs (a phase error of pi f dt at frequency f) and no loss of mass: every grid
//!   step takes the held `pump.Q` for its whole dt.
//! * `pump.c`, `pump.Zc` are the TLM wave variables of the pump end: the pump may take
//!   pump.p = c + Zc Q over its next step. With `tlm.horizon = 0` they are those of the
//!   grid's next step (`DeliveryLine::pump_end_wave`): exact for a master stepping at the
//!   grid step. A master stepping by h > dt sets `tlm.horizon = h`: (c, Zc) is then the
//!   affine relation between a flow held over the next communication step and the mean
//!   pump-end pressure over its m grid steps, predicted on copies of the line for the
//!   present `pump.Q` and for a slightly larger one (the secant gives Zc). Over the first
//!   L / a of the horizon the pump-end pressure is c_j + rho a / A Q, c_j the
//!   characteristics already travelling towards the pump, so there Zc is the line's
//!   characteristic impedance and c the mean of the c_j (exact up to the friction terms);
//!   beyond L / a, c and Zc include the far end's response to the flow, so the pump sees
//!   the line's own step response whatever h. Measured on a 0.1 m line: stable from 0.5 to
//!   10 L / a, the ripple within 0.3 % up to 2 L / a, then degrading as the step stops
//!   resolving it. Two simpler choices fail: c of the first grid step held over the step
//!   makes the reflected wave wrong by twice the drift of c (unstable at 0.8 L / a on a
//!   0.25 m line); the mean of the predicted characteristics with the characteristic
//!   impedance goes unstable beyond about 3 L / a.
//! * `tlm.jacobi = true` is for a master that steps every FMU from the values of the
//!   previous communication point (Jacobi; libcosim's fixed-step algorithm): there
//!   `pump.Q` is the pump's flow of the previous communication step, so the line runs one
//!   communication step behind, applying each flow over the step it was delivered in. Its
//!   outputs are then those of the previous communication point, and (c, Zc) are
//!   predicted from there: the copies are first brought to the present communication
//!   point with the flow held. That catching up is exact only while 2 h <= L / a (measured:
//!   the ripple within 0.03 % at 0.5 L / a, divergent at 2 L / a). Without it a Jacobi
//!   master applies the flow one step late: measured divergent at 0.5 L / a, the ripple
//!   15 % high at 2 L / a.
//! * `fluid.T` (input, K, read at every step): the parameters `fluid.rho`, `fluid.mu` and
//!   `fluid.beta` are the oil's state at 40 deg C; at `fluid.T` the line takes the state of
//!   the temperature laws of the pump file's default oil ([`crate::fluid::ThermalLaw`]: the
//!   Walther line of viscosity index 100 through `fluid.mu`, thermal expansion 7e-4 1/K,
//!   bulk modulus exp(-6.5e-3 (T - 40 C))). A change takes effect from the next grid step
//!   ([`DeliveryLine::set_fluid`]): the nodes stay, the grid step becomes dx / a at the new
//!   wave speed (Courant number 1), pressures and flows carry over. `line.a` and `line.dt`
//!   are those at initialisation; the output `line.a_T` is the present wave speed.
//! * A step that would give a non-finite output is discarded (fmi2Discard): the line goes
//!   back to the last communication point, where the outputs stay.
#![forbid(unsafe_code)]

use super::{FmiError, FmuModel, StepOutcome};
use crate::config::number;
use crate::line::{DeliveryLine, FarEnd, LineError, LineParams};
use crate::model::{TEMPERATURE_RANGE_K, ZERO_CELSIUS};
use crate::variables::{line_vr, ModelInfo, LINE_PARAMETERS};
use serde::{Deserialize, Serialize};
use std::any::Any;

/// What the FMI interface holds and evolves besides the line itself: parameters, inputs
/// and time (part of every FMU state).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct InterfaceState {
    params: LineParams,
    q_in: f64,
    p_tank: f64,
    start_time: f64,
    /// Communication time since `start_time` [s] (the grid runs in it, so a large start
    /// time costs no resolution).
    elapsed: f64,
    /// Grid steps taken since initialisation (the line's clock is start + steps dt).
    steps: u64,
    /// `tlm.horizon` [s] and `tlm.jacobi`.
    horizon: f64,
    #[serde(default)]
    jacobi: bool,
    initialized: bool,
    /// `fluid.T` \[K\]; None until set (then 40 deg C: the parameters' own state).
    #[serde(default)]
    temperature: Option<f64>,
    /// `fluid.T` when initialisation was left (`line.a`, `line.dt` are of it).
    #[serde(default)]
    initial_temperature: Option<f64>,
    /// The line's clock at the last change of its grid step (a change of `fluid.T`): time
    /// since start \[s\] and grid steps; the clock is clock_base + (steps - steps_base) dt.
    #[serde(default)]
    clock_base: f64,
    #[serde(default)]
    steps_base: u64,
}

/// The temperature of the line parameters' fluid state \[K\] (40 deg C).
const PARAMETER_TEMPERATURE: f64 = 40.0 + ZERO_CELSIUS;

/// The line parameters `params` (fluid state at 40 deg C) with the fluid at `t` \[K\] by
/// the default oil's temperature laws; at 40 deg C the parameters themselves, to the bit.
fn params_at(params: &LineParams, t: Option<f64>) -> Result<LineParams, FmiError> {
    let t = match t {
        Some(t) if t != PARAMETER_TEMPERATURE => t,
        _ => return Ok(params.clone()),
    };
    let fluid = crate::config::Fluid {
        density_kg_m3: params.density_kg_m3,
        viscosity_pa_s: params.viscosity_pa_s,
        bulk_modulus_bar: crate::config::units::BAR.from_si(params.bulk_modulus_pa),
        ..crate::config::Fluid::default()
    };
    fluid.validate().map_err(|e| {
        FmiError::Invalid(format!(
            "fluid.T = {t} K: the temperature laws cannot take the line's fluid \
             (fluid.rho, fluid.mu, fluid.beta at 40 deg C): {e}"
        ))
    })?;
    let law = crate::fluid::ThermalLaw::from_config(&fluid);
    let out = LineParams {
        density_kg_m3: law.density(t),
        bulk_modulus_pa: law.bulk_modulus(t),
        viscosity_pa_s: law.viscosity(t),
        ..params.clone()
    };
    out.validate().map_err(|e| {
        FmiError::Invalid(format!(
            "fluid.T = {t} K puts the line's fluid out of range: {e}"
        ))
    })?;
    Ok(out)
}

/// `fluid.T` within the temperatures the laws are used at.
fn check_temperature(t: f64) -> Result<(), FmiError> {
    let (lo, hi) = TEMPERATURE_RANGE_K;
    if t.is_finite() && t >= lo && t <= hi {
        Ok(())
    } else {
        Err(FmiError::Refused {
            what: "input",
            name: "fluid.T",
            value: t,
            allowed: format!("a fluid temperature in [{lo}, {hi}] K (-40 to 200 deg C)"),
        })
    }
}

type Snapshot = super::snapshot::Snapshot<InterfaceState, DeliveryLine>;

const MAGIC: &[u8; 8] = b"GPLFMU1\0";

/// Largest |pump.Q| accepted [m3/s] (60000 L/min: far beyond any pump, catches unit slips).
const Q_MAX: f64 = 1.0;
/// Largest tank pressure accepted [Pa].
const P_MAX: f64 = 1.0e9;
/// Most grid steps of one communication step (some minutes of work): a longer step is
/// discarded (nothing done) instead of hanging the master.
const MAX_GRID_STEPS: u64 = 100_000_000;

pub struct LineFmu {
    info: ModelInfo,
    start: InterfaceState,
    layer: InterfaceState,
    /// The line, built when initialisation is left (or for a get in initialisation mode).
    line: Option<DeliveryLine>,
    events: Vec<String>,
}

fn line_params() -> LineParams {
    LineParams {
        far_end: FarEnd::Orifice,
        ..LineParams::default()
    }
}

impl LineFmu {
    pub fn new(info: ModelInfo) -> Self {
        let start = InterfaceState {
            params: line_params(),
            q_in: super::start_real(&info, line_vr::PUMP_Q),
            p_tank: super::start_real(&info, line_vr::TANK_P),
            start_time: 0.0,
            elapsed: 0.0,
            steps: 0,
            horizon: 0.0,
            jacobi: false,
            initialized: false,
            temperature: None,
            initial_temperature: None,
            clock_base: 0.0,
            steps_base: 0,
        };
        Self {
            info,
            layer: start.clone(),
            start,
            line: None,
            events: Vec::new(),
        }
    }

    /// A line of the layer's parameters in the steady state of its inputs.
    fn steady_line(layer: &InterfaceState) -> Result<DeliveryLine, FmiError> {
        let mut line = DeliveryLine::new(params_at(&layer.params, layer.temperature)?)?;
        line.set_steady_state(layer.q_in, layer.p_tank)?;
        Ok(line)
    }

    fn ensure_line(&mut self) -> Result<&mut DeliveryLine, FmiError> {
        if self.line.is_none() {
            self.line = Some(Self::steady_line(&self.layer)?);
        }
        Ok(self.line.as_mut().expect("built above"))
    }

    /// `fluid.T`: before initialisation the line is rebuilt at it (the steady state of the
    /// inputs); afterwards the running line takes the fluid at it from its next grid step.
    fn set_temperature(&mut self, value: f64) -> Result<(), FmiError> {
        check_temperature(value)?;
        if self.layer.temperature == Some(value) {
            return Ok(());
        }
        let params = params_at(&self.layer.params, Some(value))?;
        if self.layer.initialized {
            let line = self.line.as_mut().ok_or(FmiError::NotBuilt("line"))?;
            let done = self.layer.steps - self.layer.steps_base;
            self.layer.clock_base += done as f64 * line.time_step();
            self.layer.steps_base = self.layer.steps;
            line.set_fluid(
                params.density_kg_m3,
                params.bulk_modulus_pa,
                params.viscosity_pa_s,
            )?;
        } else {
            self.line = None;
        }
        self.layer.temperature = Some(value);
        Ok(())
    }

    /// The value of `fluid.T` \[K\].
    fn temperature(&self) -> f64 {
        self.layer.temperature.unwrap_or(PARAMETER_TEMPERATURE)
    }

    fn set_input(&mut self, vr: u32, value: f64) -> Result<(), FmiError> {
        if vr == line_vr::FLUID_T {
            return self.set_temperature(value);
        }
        let (name, ok, allowed) = match vr {
            line_vr::PUMP_Q => (
                "pump.Q",
                value.is_finite() && value.abs() <= Q_MAX,
                format!("a finite flow in [-{Q_MAX}, {Q_MAX}] m3/s"),
            ),
            _ => (
                "tank.p",
                value.is_finite() && (0.0..=P_MAX).contains(&value),
                format!("an absolute pressure in [0, {P_MAX}] Pa"),
            ),
        };
        if !ok {
            return Err(FmiError::Refused {
                what: "input",
                name,
                value,
                allowed,
            });
        }
        let slot = if vr == line_vr::PUMP_Q {
            &mut self.layer.q_in
        } else {
            &mut self.layer.p_tank
        };
        if *slot != value && !self.layer.initialized {
            // Before the first step the line starts from the steady state of the inputs.
            self.line = None;
        }
        *slot = value;
        Ok(())
    }

    /// Check `candidate` after a change of `field`: an error about that field refuses the
    /// value; an error about another field is a cross-limit, checked at initialisation.
    fn check_parameter(candidate: &LineParams, field: &str) -> Result<(), LineError> {
        match candidate.validate() {
            Err(e @ LineError::OutOfRange { .. }) if error_field(&e) == Some(field) => Err(e),
            _ => Ok(()),
        }
    }

    fn set_parameter(&mut self, vr: u32, value: f64) -> Result<(), FmiError> {
        let p = LINE_PARAMETERS
            .iter()
            .find(|p| p.vr == vr)
            .ok_or(FmiError::NotA {
                vr,
                kind: "a Real parameter",
            })?;
        let mut params = self.layer.params.clone();
        (p.set)(&mut params, value);
        Self::check_parameter(&params, p.field).map_err(|e| FmiError::Parameter {
            name: p.name,
            value: format!("{value} [{}]", p.unit),
            reason: Box::new(e.into()),
        })?;
        self.layer.params = params;
        self.line = None;
        Ok(())
    }

    /// Grid steps from the line's clock to the time `t` since the start (stepping while
    /// t_line + dt/2 <= t): the count in closed form, corrected by at most a step either way
    /// for rounding (bounded work whatever t). The clock counts from its last change of grid
    /// step (`clock_base`, `steps_base`; both 0 while `fluid.T` has not changed).
    fn grid_steps_to(layer: &InterfaceState, dt: f64, t: f64) -> u64 {
        let t = t - layer.clock_base;
        let done = layer.steps - layer.steps_base;
        let reaches = |n: u64| (n as f64 + 0.5) * dt <= t;
        let estimate = ((t / dt - 0.5).floor().max(-1.0) + 1.0).min(u64::MAX as f64) as u64;
        let mut total = estimate.max(done);
        while total > done && !reaches(total - 1) {
            total -= 1;
        }
        if reaches(total) {
            total += 1;
        }
        total - done
    }

    /// `pump.c`, `pump.Zc`: see the module notes (`tlm.horizon`, `tlm.jacobi`). On copies
    /// of the line, first brought to the communication point with `pump.Q` held (with
    /// `tlm.jacobi` the line is one step behind), the mean pump-end pressure over the grid
    /// steps of the next `tlm.horizon` is predicted for the held flow Q and for Q + dQ: its
    /// secant is the impedance Z the pump sees over the step, and c = p_mean(Q) - Z Q.
    /// Within L / a of the line's clock the pump-end pressure is c_j + Zc Q exactly (c_j
    /// the characteristics already in the line), so then Z = Zc (up to the friction terms)
    /// and c is the mean of the c_j; beyond, Z and c include the far end's reflection.
    fn tlm_pair(&mut self) -> Result<(f64, f64), FmiError> {
        let (q_in, p_tank, horizon) = (self.layer.q_in, self.layer.p_tank, self.layer.horizon);
        let layer = self.layer.clone();
        let line = self.ensure_line()?;
        let dt = line.time_step();
        let catch_up = Self::grid_steps_to(&layer, dt, layer.elapsed);
        let m = Self::grid_steps_to(&layer, dt, layer.elapsed + horizon) - catch_up;
        let wave = line.pump_end_wave();
        if catch_up == 0 && m <= 1 {
            return Ok((wave.c, wave.zc));
        }
        let mut ahead = line.clone();
        for _ in 0..catch_up {
            ahead.step(q_in, p_tank)?;
        }
        let m = m.max(1);
        let mean_pressure = |q: f64| -> Result<f64, FmiError> {
            let mut l = ahead.clone();
            let mut sum = 0.0;
            for _ in 0..m {
                l.step(q, p_tank)?;
                sum += l.pump_end_pressure();
            }
            Ok(sum / m as f64)
        };
        // dQ: a thousandth of the flow (the line is linear but for the orifice and the
        // friction terms), at least 1e-3 L/min.
        let dq = (1e-3 * q_in.abs()).max(1.7e-8);
        let (p_a, p_b) = (mean_pressure(q_in)?, mean_pressure(q_in + dq)?);
        let z = (p_b - p_a) / dq;
        if !(z.is_finite() && z > 0.0) {
            return Err(FmiError::Impedance { horizon, z });
        }
        Ok((p_a - z * q_in, z))
    }

    fn output(&mut self, vr: u32) -> Result<f64, FmiError> {
        if vr == line_vr::PUMP_C {
            return Ok(self.tlm_pair()?.0);
        }
        if vr == line_vr::PUMP_ZC {
            return Ok(self.tlm_pair()?.1);
        }
        let line = self.ensure_line()?;
        Ok(match vr {
            line_vr::PUMP_P => line.pump_end_pressure(),
            line_vr::TAP_P => line.tap_pressure(),
            line_vr::ORIFICE_Q => line.orifice_flow(),
            line_vr::WAVE_SPEED_T => line.wave_speed(),
            _ => {
                return Err(FmiError::NotA {
                    vr,
                    kind: "an output",
                })
            }
        })
    }

    /// Why the line's state is outside the physical range, if it is: a pressure output
    /// below the lowest absolute pressure a pump port accepts
    /// ([`crate::model::PORT_PRESSURE_RANGE`], below the vapour pressure), or above the
    /// line's own pressure bound `P_MAX`. Below: the line is linear acoustics without
    /// cavitation, so a flow drop faster than it can follow (a pump stopping against a low
    /// tank pressure, in TLM coupling too) takes it under the vapour pressure, where the
    /// real line would cavitate; a diverging plain coupling (no pump-end volume) ends there
    /// as well. Above: only a diverging coupling gets there; a surge above the pump's
    /// highest outlet pressure is physics (water hammer in TLM coupling), not refused.
    fn outside_physical_range(info: &ModelInfo, line: &DeliveryLine) -> Option<String> {
        let (lo, hi) = (crate::model::PORT_PRESSURE_RANGE.0, P_MAX);
        [
            (line_vr::PUMP_P, line.pump_end_pressure()),
            (line_vr::TAP_P, line.tap_pressure()),
        ]
        .into_iter()
        .find(|&(_, p)| !(lo..=hi).contains(&p))
        .map(|(vr, p)| {
            let name = info
                .variables
                .iter()
                .find(|v| v.vr == vr && v.causality == crate::variables::Causality::Output)
                .map_or("a line pressure", |v| v.name.as_str());
            let why = if p < lo {
                "below the vapour pressure, where the line (no cavitation model) would cavitate: a flow drop too fast for the line (a pump stop against a low tank pressure), or a diverging plain coupling (which needs a pump-end volume; or use the TLM coupling); a shorter step may pass"
            } else {
                "the coupling diverges (a plain coupling needs a pump-end volume, or use the TLM coupling)"
            };
            format!(
                "{name} = {} Pa is outside the physical range [{}, {}] Pa (absolute): {why}",
                crate::model::number(p),
                crate::model::number(lo),
                crate::model::number(hi)
            )
        })
    }

    fn outputs_finite(line: &DeliveryLine) -> bool {
        let w = line.pump_end_wave();
        [
            line.pump_end_pressure(),
            line.tap_pressure(),
            line.orifice_flow(),
            w.c,
            w.zc,
        ]
        .iter()
        .all(|v| v.is_finite())
    }

    fn unknown<T>(&self, ty: &'static str, vr: u32) -> Result<T, FmiError> {
        Err(FmiError::Unknown { ty, vr })
    }

    /// Plausibility of the layer of a deserialized state: parameters that pass their
    /// checks, inputs within the ranges of their setters, a grid clock that matches the
    /// communication time.
    fn check_layer(layer: &InterfaceState) -> Result<(), FmiError> {
        layer.params.validate()?;
        for t in [layer.temperature, layer.initial_temperature]
            .into_iter()
            .flatten()
        {
            check_temperature(t)?;
        }
        let (t0, t) = (layer.start_time, layer.elapsed);
        if !(t0.is_finite() && t.is_finite() && (0.0..=1e9).contains(&t)) {
            return Err(FmiError::Invalid(format!(
                "start time {} s, time since start {} s (need finite, 0 <= t <= 1e9 s)",
                number(t0),
                number(t)
            )));
        }
        let in_range = layer.q_in.is_finite()
            && layer.q_in.abs() <= Q_MAX
            && (0.0..=P_MAX).contains(&layer.p_tank)
            && (0.0..=1.0).contains(&layer.horizon);
        if !in_range {
            return Err(FmiError::Invalid(
                "pump.Q, tank.p or tlm.horizon out of range".into(),
            ));
        }
        let p = params_at(&layer.params, layer.temperature)?;
        let dt = p.length_m / (p.reaches as f64 * p.wave_speed_m_s());
        // Within a grid step of the communication time; with tlm.jacobi up to a
        // communication step behind it.
        if layer.steps < layer.steps_base || !(0.0..=1e9).contains(&layer.clock_base) {
            return Err(FmiError::Invalid(format!(
                "grid clock base {} s at step {} after {} steps",
                layer.clock_base, layer.steps_base, layer.steps
            )));
        }
        let clock = layer.clock_base + (layer.steps - layer.steps_base) as f64 * dt;
        let slack = dt + 1e-9 * t;
        if !(clock <= t + slack && (layer.jacobi || clock >= t - slack)) {
            return Err(FmiError::Invalid(format!(
                "{} grid steps of {dt:e} s ({clock} s) do not match the time since start {t} s",
                layer.steps
            )));
        }
        Ok(())
    }
}

fn error_field(e: &LineError) -> Option<&str> {
    match e {
        LineError::OutOfRange { field, .. } => Some(field.as_str()),
        LineError::BadState(_) => None,
    }
}

impl FmuModel for LineFmu {
    fn info(&self) -> &ModelInfo {
        &self.info
    }

    fn get_real(&mut self, vr: u32) -> Result<f64, FmiError> {
        let params = &self.layer.params;
        // The calculated parameters are fixed: those of fluid.T at initialisation.
        let initial = || {
            let t = if self.layer.initialized {
                self.layer.initial_temperature
            } else {
                self.layer.temperature
            };
            params_at(params, t)
        };
        match vr {
            line_vr::PUMP_Q => Ok(self.layer.q_in),
            line_vr::TANK_P => Ok(self.layer.p_tank),
            line_vr::FLUID_T => Ok(self.temperature()),
            line_vr::TLM_HORIZON => Ok(self.layer.horizon),
            line_vr::WAVE_SPEED => Ok(initial()?.wave_speed_m_s()),
            line_vr::TIME_STEP => {
                let p = initial()?;
                Ok(p.length_m / (p.reaches as f64 * p.wave_speed_m_s()))
            }
            _ => match LINE_PARAMETERS.iter().find(|p| p.vr == vr) {
                Some(p) => Ok((p.get)(params)),
                None => self.output(vr),
            },
        }
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), FmiError> {
        match vr {
            line_vr::PUMP_Q | line_vr::TANK_P | line_vr::FLUID_T => self.set_input(vr, value),
            line_vr::TLM_HORIZON => {
                if !(value.is_finite() && (0.0..=1.0).contains(&value)) {
                    return Err(FmiError::OutOfRange {
                        name: "tlm.horizon",
                        value: format!("{value} [s]"),
                        range: "[0, 1]",
                    });
                }
                self.layer.horizon = value;
                Ok(())
            }
            _ => self.set_parameter(vr, value),
        }
    }

    fn get_integer(&mut self, vr: u32) -> Result<i32, FmiError> {
        match vr {
            line_vr::REACHES => Ok(self.layer.params.reaches as i32),
            _ => self.unknown("Integer", vr),
        }
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), FmiError> {
        if vr != line_vr::REACHES {
            return self.unknown("Integer", vr);
        }
        let refused = || FmiError::OutOfRange {
            name: "line.reaches",
            value: value.to_string(),
            range: "[1, 100000]",
        };
        let reaches = usize::try_from(value).map_err(|_| refused())?;
        let mut params = self.layer.params.clone();
        params.reaches = reaches;
        Self::check_parameter(&params, "reaches").map_err(|_| refused())?;
        self.layer.params = params;
        self.line = None;
        Ok(())
    }

    fn get_boolean(&mut self, vr: u32) -> Result<bool, FmiError> {
        match vr {
            line_vr::TLM_JACOBI => Ok(self.layer.jacobi),
            _ => self.unknown("Boolean", vr),
        }
    }

    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), FmiError> {
        match vr {
            line_vr::TLM_JACOBI => {
                self.layer.jacobi = value;
                Ok(())
            }
            _ => self.unknown("Boolean", vr),
        }
    }

    fn get_string(&mut self, vr: u32) -> Result<String, FmiError> {
        self.unknown("String", vr)
    }

    fn set_string(&mut self, vr: u32, _: &str) -> Result<(), FmiError> {
        self.unknown("String", vr)
    }

    fn setup_experiment(
        &mut self,
        _tolerance: Option<f64>,
        start: f64,
        _stop: Option<f64>,
    ) -> Result<Option<String>, FmiError> {
        self.layer.start_time = start;
        self.layer.elapsed = 0.0;
        Ok(None)
    }

    fn exit_initialization(&mut self) -> Result<(), FmiError> {
        if let Err(e) = self.layer.params.validate() {
            // Name the FMU variable of the field (a limit between two parameters).
            let name = error_field(&e)
                .and_then(|f| LINE_PARAMETERS.iter().find(|p| p.field == f))
                .map_or("line.reaches", |p| p.name);
            return Err(FmiError::ParameterLimit { name, reason: e });
        }
        let line = Self::steady_line(&self.layer)?;
        self.events.push(format!(
            "initialised: fluid.T = {} K, L = {} m, D = {} m, a = {:.1} m/s, wave time {:.4e} s, {} reaches of dt = {:.4e} s, Zc = {:.4e} Pa.s/m3; steady state of pump.Q = {} m3/s to tank.p = {} Pa: pump.p = {} Pa",
            self.temperature(),
            line.params().length_m,
            line.params().inner_diameter_m,
            line.wave_speed(),
            line.params().length_m / line.wave_speed(),
            line.params().reaches,
            line.time_step(),
            line.characteristic_impedance(),
            self.layer.q_in,
            self.layer.p_tank,
            line.pump_end_pressure()
        ));
        self.line = Some(line);
        self.layer.initialized = true;
        self.layer.initial_temperature = self.layer.temperature;
        self.layer.elapsed = 0.0;
        self.layer.steps = 0;
        self.layer.clock_base = 0.0;
        self.layer.steps_base = 0;
        Ok(())
    }

    fn time(&self) -> f64 {
        self.layer.start_time + self.layer.elapsed
    }

    fn do_step(&mut self, h: f64) -> Result<StepOutcome, FmiError> {
        let t_end = self.layer.elapsed + h;
        // With tlm.jacobi, pump.Q is the flow of the previous step: the grid catches up to
        // the start of this step.
        let target = if self.layer.jacobi {
            self.layer.elapsed
        } else {
            t_end
        };
        let (q_in, p_tank) = (self.layer.q_in, self.layer.p_tank);
        let mut steps = self.layer.steps;
        let dt = self
            .line
            .as_ref()
            .ok_or(FmiError::NotBuilt("line"))?
            .time_step();
        let m = Self::grid_steps_to(&self.layer, dt, target);
        if m > MAX_GRID_STEPS {
            // Nothing was done: the master may retry with a shorter step.
            return Ok(StepOutcome::Discarded {
                last_successful_time: self.time(),
                message: format!(
                    "a step of {h} s is {m} grid steps of {dt:e} s (at most {MAX_GRID_STEPS} per communication step)"
                ),
            });
        }
        let line = self.line.as_mut().ok_or(FmiError::NotBuilt("line"))?;
        let backup = line.clone();
        let mut result = Ok(());
        for _ in 0..m {
            result = line.step(q_in, p_tank);
            if result.is_err() {
                break;
            }
            steps += 1;
        }
        let failure = match result {
            Err(e) => Some(e.to_string()),
            Ok(()) if !Self::outputs_finite(line) => {
                Some("non-finite line pressure or flow".into())
            }
            Ok(()) => Self::outside_physical_range(&self.info, line),
        };
        if let Some(message) = failure {
            *line = backup;
            return Ok(StepOutcome::Discarded {
                last_successful_time: self.time(),
                message,
            });
        }
        self.layer.steps = steps;
        self.layer.elapsed = t_end;
        Ok(StepOutcome::Completed)
    }

    fn reset(&mut self) -> Result<(), FmiError> {
        self.layer = self.start.clone();
        self.line = None;
        Ok(())
    }

    fn snapshot(&mut self) -> Result<Box<dyn Any>, FmiError> {
        let line = if self.layer.initialized {
            self.line.clone()
        } else {
            None
        };
        Ok(Box::new(Snapshot {
            layer: self.layer.clone(),
            model: line,
        }))
    }

    fn restore(&mut self, snapshot: &dyn Any) -> Result<(), FmiError> {
        let snap = Snapshot::of(snapshot)?;
        self.layer = snap.layer.clone();
        self.line = snap.model.clone();
        Ok(())
    }

    fn serialize(&mut self, snapshot: &dyn Any) -> Result<Vec<u8>, FmiError> {
        let snap = Snapshot::of(snapshot)?;
        let line = snap.model.as_ref().map(|l| l.save_state());
        super::snapshot::encode(MAGIC, &self.info.guid, &snap.layer, line.as_deref())
    }

    fn deserialize(&mut self, bytes: &[u8]) -> Result<Box<dyn Any>, FmiError> {
        let (layer, line_bytes) = super::snapshot::decode::<InterfaceState>(
            MAGIC,
            "DeliveryLine",
            &self.info.guid,
            bytes,
        )?;
        Self::check_layer(&layer).map_err(|e| FmiError::Implausible(Box::new(e)))?;
        super::snapshot::check_presence(layer.initialized, line_bytes)
            .map_err(|e| FmiError::Implausible(Box::new(e)))?;
        let line = if let Some(line_bytes) = line_bytes {
            let params = params_at(&layer.params, layer.temperature)?;
            let mut line = DeliveryLine::new(params).map_err(FmiError::LineState)?;
            line.restore_state(line_bytes)
                .map_err(FmiError::LineState)?;
            if !Self::outputs_finite(&line) {
                return Err(FmiError::Implausible(Box::new(FmiError::Invalid(
                    "non-finite line pressures".into(),
                ))));
            }
            Some(line)
        } else {
            None
        };
        Ok(Box::new(Snapshot { layer, model: line }))
    }

    fn take_events(&mut self) -> Vec<String> {
        std::mem::take(&mut self.events)
    }

    fn has_events(&self) -> bool {
        !self.events.is_empty()
    }

    fn save_settings(&self) -> Box<dyn Any> {
        Box::new(self.layer.clone())
    }

    fn restore_settings(&mut self, saved: Box<dyn Any>) {
        if let Ok(layer) = saved.downcast::<InterfaceState>() {
            // A set before initialisation may have dropped the line; it is rebuilt from the
            // restored layer when next needed, as it was.
            self.layer = *layer;
        }
    }
}
