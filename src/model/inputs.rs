//! Parameters of a simulation, the inputs at an instant and their ramps over a step, and
//! the calls that set them.

use super::{lock, ModelError, PumpModel};
use crate::fluid::{Fluid, ThermalState};
use crate::hydraulics::Operating;
use crate::mechanics::micromotion::MicromotionMode;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Parameters of a simulation (the FMU's parameters), SI units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelParameters {
    /// Relative tolerance of the chamber masses (a pressure error of rtol x bulk modulus).
    /// Default 1e-6 (see the module documentation for the measurements behind it).
    pub rtol: f64,
    /// Sample spacing of the surface tables \[rad\]. Default 0.25 deg.
    pub table_step: f64,
    /// Gear centres fixed at the bore centres (default) or placed by the journal bearings
    /// under the revolution-averaged loads (`mechanics::micromotion`).
    #[serde(default)]
    pub micromotion: MicromotionMode,
    /// How the outlet is coupled to the system: a prescribed pressure (default) or a
    /// transmission line (TLM: the outlet port becomes a control volume, the line supplies
    /// c and Zc through [`PumpModel::set_outlet_wave`]).
    #[serde(default)]
    pub outlet_coupling: OutletCoupling,
}

/// See [`ModelParameters::outlet_coupling`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum OutletCoupling {
    #[default]
    Pressure,
    TransmissionLine,
}

impl Default for ModelParameters {
    fn default() -> Self {
        Self {
            rtol: 1e-6,
            table_step: 0.25f64.to_radians(),
            outlet_coupling: OutletCoupling::Pressure,
            micromotion: MicromotionMode::FixedCentres,
        }
    }
}

impl ModelParameters {
    pub fn validate(&self) -> Result<(), ModelError> {
        let bad = |name, value, allowed| {
            Err(ModelError::InvalidParameter {
                name,
                value,
                allowed,
            })
        };
        if !(self.rtol > 1e-12 && self.rtol <= 1e-2) {
            return bad("rtol", self.rtol, "must be in (1e-12, 1e-2]");
        }
        let deg = self.table_step.to_degrees();
        if !(0.01..=2.0).contains(&deg) {
            return bad(
                "table_step",
                self.table_step,
                "must be between 0.01 and 2 deg",
            );
        }
        Ok(())
    }
}

/// Range of the absolute port pressures the model accepts (`inlet.p`, `outlet.p`) \[Pa\]:
/// 0.01 bar (a port below it holds vapour and released gas, not a pressure a pump is fed
/// or loaded with) to 1000 bar.
pub const PORT_PRESSURE_RANGE: (f64, f64) = (1e3, 1e8);

/// 0 deg C in kelvin.
pub const ZERO_CELSIUS: f64 = crate::fluid::temperature::ZERO_CELSIUS;
/// The fluid temperatures the model accepts \[K\] (`fluid.temperature_c`'s range).
pub const TEMPERATURE_RANGE_K: (f64, f64) = (
    crate::config::TEMPERATURE_RANGE_C.0 + ZERO_CELSIUS,
    crate::config::TEMPERATURE_RANGE_C.1 + ZERO_CELSIUS,
);

/// Largest shaft speed the model accepts [rad/s] (19098 rev/min): `shaft.w` and the CLI's
/// `--speed` are checked against it.
pub const MAX_SHAFT_SPEED: f64 = 2000.0;

/// The inputs at one instant, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// Inlet port pressure, absolute \[Pa\].
    pub p_inlet: f64,
    /// Outlet port pressure, absolute \[Pa\].
    pub p_outlet: f64,
    /// Driving-shaft speed [rad/s], >= 0 (reverse rotation is not modelled).
    pub omega: f64,
}

impl Inputs {
    /// Check the inputs: finite, pressures above 1 kPa absolute, speed >= 0.
    pub fn validate(&self) -> Result<(), ModelError> {
        let check = |name, value: f64, ok: bool, allowed| {
            if value.is_finite() && ok {
                Ok(())
            } else {
                Err(ModelError::InvalidInput {
                    name,
                    value,
                    allowed,
                })
            }
        };
        check(
            "inlet.p",
            self.p_inlet,
            (PORT_PRESSURE_RANGE.0..=PORT_PRESSURE_RANGE.1).contains(&self.p_inlet),
            "absolute pressure in [1e3, 1e8] Pa",
        )?;
        check(
            "outlet.p",
            self.p_outlet,
            (PORT_PRESSURE_RANGE.0..=PORT_PRESSURE_RANGE.1).contains(&self.p_outlet),
            "absolute pressure in [1e3, 1e8] Pa",
        )?;
        check(
            "shaft.w",
            self.omega,
            (0.0..=MAX_SHAFT_SPEED).contains(&self.omega),
            "shaft speed in [0, 2000] rad/s (reverse rotation is not modelled)",
        )
    }

    pub(super) fn operating(&self) -> Operating {
        Operating {
            p_inlet: self.p_inlet,
            p_outlet: self.p_outlet,
            omega: self.omega,
        }
    }
}

/// Inputs over a step: held, or varying linearly from `start` at `t0` to `end` at `t1`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(super) struct InputRamp {
    pub(super) t0: f64,
    pub(super) t1: f64,
    pub(super) start: Inputs,
    pub(super) end: Inputs,
}

impl InputRamp {
    pub(super) fn held(t: f64, inputs: Inputs) -> Self {
        Self {
            t0: t,
            t1: t,
            start: inputs,
            end: inputs,
        }
    }

    #[inline]
    pub(super) fn at(&self, t: f64) -> Inputs {
        if self.t1 <= self.t0 || t >= self.t1 {
            return self.end;
        }
        let s = ((t - self.t0) / (self.t1 - self.t0)).clamp(0.0, 1.0);
        let mix = |a: f64, b: f64| a + s * (b - a);
        Inputs {
            p_inlet: mix(self.start.p_inlet, self.end.p_inlet),
            p_outlet: mix(self.start.p_outlet, self.end.p_outlet),
            omega: mix(self.start.omega, self.end.omega),
        }
    }
}

/// The fluid temperature over a step \[K\]: held, or varying linearly from `start` at `t0` to
/// `end` at `t1` (and held after). A master samples its fluid temperature at the
/// communication points; between them the fluid's temperature is the straight line through
/// the samples, continuous in time, so a warm-up is no discontinuity of the right-hand side
/// at each communication point (with the temperature held over each step and jumping at its
/// end, BDF took some 9 % more steps after every jump).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(super) struct TemperatureRamp {
    pub(super) t0: f64,
    pub(super) t1: f64,
    pub(super) start: f64,
    pub(super) end: f64,
}

impl TemperatureRamp {
    pub(super) fn held(t: f64, temperature: f64) -> Self {
        Self {
            t0: t,
            t1: t,
            start: temperature,
            end: temperature,
        }
    }

    /// The fraction of the ramp done at time `t`, in [0, 1] (1 when held).
    #[inline]
    pub(super) fn fraction(&self, t: f64) -> f64 {
        if self.t1 <= self.t0 || t >= self.t1 {
            return 1.0;
        }
        ((t - self.t0) / (self.t1 - self.t0)).clamp(0.0, 1.0)
    }

    /// The temperature at time `t` (exactly `end` when held: start = end).
    #[inline]
    pub(super) fn at(&self, t: f64) -> f64 {
        let s = self.fraction(t);
        if s >= 1.0 {
            return self.end;
        }
        self.start + s * (self.end - self.start)
    }

    /// The fluid's states at the start and the end of the ramp by the laws of `fluid`,
    /// memoised in `memo` with the ramp (`Shared::thermal_ends`); the start of a ramp that
    /// begins where the last one ended is that one's end (the laws are pure functions of the
    /// temperature: the same bits, one evaluation of them fewer per step of a warm-up).
    pub(super) fn thermal_ends(
        self,
        memo: &mut Option<(TemperatureRamp, [ThermalState; 2])>,
        fluid: &Fluid,
    ) -> [ThermalState; 2] {
        match *memo {
            Some((r, ends)) if r == self => ends,
            last => {
                let at = |t: f64| match last {
                    Some((r, [_, e])) if r.end == t => e,
                    _ => fluid.thermal_state_at(t),
                };
                let ends = [at(self.start), at(self.end)];
                *memo = Some((self, ends));
                ends
            }
        }
    }

    /// Check a ramp of a deserialized state: finite times, temperatures in range.
    pub(super) fn validate(&self) -> Result<(), ModelError> {
        if !(self.t0.is_finite() && self.t1.is_finite()) {
            return Err(ModelError::State(
                "non-finite times of the fluid-temperature ramp".into(),
            ));
        }
        check_temperature(self.start)?;
        check_temperature(self.end)
    }
}

/// `fluid.T` within [`TEMPERATURE_RANGE_K`].
fn check_temperature(t: f64) -> Result<(), ModelError> {
    let (lo, hi) = TEMPERATURE_RANGE_K;
    if t.is_finite() && t >= lo && t <= hi {
        Ok(())
    } else {
        Err(ModelError::InvalidInput {
            name: "fluid.T",
            value: t,
            allowed: "a fluid temperature in [233.15, 473.15] K (-40 to 200 deg C)",
        })
    }
}

impl PumpModel {
    /// The inputs at the current time.
    pub fn inputs(&self) -> Inputs {
        lock(&self.shared).ramp.at(self.time())
    }

    /// Hold `inputs` from now on. A change is a discontinuity of the right-hand side: BDF is
    /// restarted at order one from the current state with the derivative of the new inputs.
    pub fn set_inputs(&mut self, inputs: Inputs) -> Result<(), ModelError> {
        inputs.validate()?;
        let t = self.time();
        let changed = {
            let mut s = lock(&self.shared);
            let changed = s.ramp.at(t) != inputs || s.ramp.t1 > t;
            s.ramp = InputRamp::held(t, inputs);
            changed
        };
        if changed {
            self.integrator.solution_into(&mut self.y);
            lock(&self.shared).evaluate(&self.y, t, &mut self.dy);
            self.integrator.restart(&self.y, &self.dy)?;
        }
        Ok(())
    }

    /// Let the inputs vary linearly from their present values to `end` at `t_end` (and hold
    /// them after); no discontinuity, no restart.
    pub fn ramp_inputs(&mut self, end: Inputs, t_end: f64) -> Result<(), ModelError> {
        end.validate()?;
        let t = self.time();
        let mut s = lock(&self.shared);
        let start = s.ramp.at(t);
        s.ramp = InputRamp {
            t0: t,
            t1: t_end.max(t),
            start,
            end,
        };
        Ok(())
    }

    /// Set the transmission-line variables of the outlet (held until the next call): the
    /// wave variable c \[Pa\] and the characteristic impedance Zc [Pa s/m3] of the line at
    /// its pump end. Only for a model built with `OutletCoupling::TransmissionLine`.
    pub fn set_outlet_wave(&mut self, c: f64, zc: f64) -> Result<(), ModelError> {
        if !(c.is_finite() && c.abs() < 1e9) {
            return Err(ModelError::InvalidInput {
                name: "outlet.c",
                value: c,
                allowed: "a finite wave variable, |c| < 1e9 Pa",
            });
        }
        if !(zc.is_finite() && zc > 0.0) {
            return Err(ModelError::InvalidInput {
                name: "outlet.Zc",
                value: zc,
                allowed: "a positive characteristic impedance [Pa s/m3]",
            });
        }
        let mut s = lock(&self.shared);
        {
            let Some(tlm) = s.tlm.as_mut() else {
                return Err(ModelError::InvalidInput {
                    name: "outlet.c",
                    value: c,
                    allowed: "the model was built with a prescribed outlet pressure \
                              (outlet_coupling = Pressure)",
                });
            };
            // No BDF restart: the line's c moves by small amounts every coupling step (a
            // restart at order one each time would cost more than the error control does).
            tlm.c = c;
            tlm.zc = zc;
        }
        s.linearised_at = None;
        Ok(())
    }

    /// The fluid temperature \[K\] at the current time.
    pub fn temperature(&self) -> f64 {
        lock(&self.shared).temperature.at(self.time())
    }

    /// Set the fluid temperature \[K\], held from now on until the next call: viscosity,
    /// density and bulk modulus follow (`Network::set_temperature`). The states are masses,
    /// so the chamber pressures move with the density law and the integrator is not
    /// restarted.
    pub fn set_temperature(&mut self, t: f64) -> Result<(), ModelError> {
        check_temperature(t)?;
        let now = self.time();
        let mut s = lock(&self.shared);
        if s.temperature.at(now) == t && s.temperature.t1 <= now {
            return Ok(());
        }
        s.temperature = TemperatureRamp::held(now, t);
        // The linearisation at the current (t, y) was at the old temperature.
        s.linearised_at = None;
        drop(s);
        self.move_network_to(t);
        Ok(())
    }

    /// Let the fluid temperature vary linearly from its present value to `end` \[K\] at
    /// `t_end` (and hold it after): the temperature of every evaluation of the right-hand
    /// side is that of its time (`Shared::follow_temperature`), continuous, no restart.
    pub fn ramp_temperature(&mut self, end: f64, t_end: f64) -> Result<(), ModelError> {
        check_temperature(end)?;
        let now = self.time();
        let mut guard = lock(&self.shared);
        let s = &mut *guard;
        if s.temperature.t1 <= now && s.temperature.end == end {
            // Held at `end` already: nothing changes (a run at a fixed temperature).
            return Ok(());
        }
        s.temperature = TemperatureRamp {
            t0: now,
            t1: t_end.max(now),
            start: s.temperature.at(now),
            end,
        };
        let [_, end_state] = s
            .temperature
            .thermal_ends(&mut s.thermal_ends, &self.network.fluid);
        drop(guard);
        // The model's own network (outputs, loads, the revolution's samples) is at the
        // temperature the step ends at (the laws' state there, as `move_network_to` gives
        // it); the solver's follows the ramp.
        if end != self.network.fluid.temperature {
            Arc::make_mut(&mut self.network).set_thermal_state(end_state);
        }
        Ok(())
    }

    /// The model's network at temperature `t` (cloned only while it is shared with the
    /// solver's).
    pub(super) fn move_network_to(&mut self, t: f64) {
        if t != self.network.fluid.temperature {
            Arc::make_mut(&mut self.network).set_temperature(t);
        }
    }

    pub(super) fn inputs_at(&self, t: f64) -> Inputs {
        lock(&self.shared).ramp.at(t)
    }
}
