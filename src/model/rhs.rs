//! The right-hand side of the model and its Jacobian-vector product, with the scratch the
//! solver's closures share with the model.

use super::inputs::{InputRamp, TemperatureRamp};
use crate::fluid::{DensityState, ThermalState};
use crate::hydraulics::outlet_tlm::OutletTlm;
use crate::hydraulics::{FlowSummary, Network, Scratch};
use std::sync::{Arc, Mutex};

/// What the solver's closures share with the model.
pub(super) struct Shared {
    /// The network at the fluid temperature of the last evaluation (its own copy once the
    /// temperature moved: the model's is at the temperature its step ends at).
    pub(super) network: Arc<Network>,
    pub(super) ramp: InputRamp,
    /// The fluid temperature over the step.
    pub(super) temperature: TemperatureRamp,
    /// The fluid's state at the start and the end of `temperature` (by its laws), for the
    /// ramp they were computed for.
    pub(super) thermal_ends: Option<(TemperatureRamp, [ThermalState; 2])>,
    pub(super) scratch: Scratch,
    /// The (t, y) at which `scratch` holds the linearisation.
    pub(super) linearised_at: Option<(f64, Vec<f64>)>,
    pub(super) flows: FlowSummary,
    pub(super) pressure: Vec<f64>,
    /// Transmission-line coupling of the outlet, when the model was built with it.
    pub(super) tlm: Option<OutletTlm>,
    /// Rates of the boundary quadratures at the last evaluation.
    pub(super) boundary: BoundaryRates,
    /// Right-hand side written by a Jacobian-vector product that had to re-linearise.
    pub(super) dy_buffer: Vec<f64>,
    /// Scratch of the output evaluations (`PumpModel::point_outputs`), kept apart from the
    /// solver's linearisation in `scratch`.
    pub(super) output_scratch: Scratch,
    /// The shaft angle (bits) at which `scratch` / `output_scratch` hold the chamber
    /// volumes, tip gaps, table locations and open connections (with their table values)
    /// of `Network::prepare_volumes`: these depend
    /// on phi only, and dphi/dt = omega is linear, so phi often repeats bit for bit between
    /// Newton iterates (measured: 40 % of the lookups skipped at the reference point; the
    /// pivoted LU leaves round-off in the others). Keyed on the exact bits, so the skip
    /// never changes a value. None after the network changed.
    pub(super) volumes_phi: Option<u64>,
    pub(super) output_volumes_phi: Option<u64>,
}

/// Volume and mass rates through the boundaries.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct BoundaryRates {
    /// Volumetric delivery flow out of the pump (at the outlet-port density) [m3/s].
    pub(super) delivery: f64,
    /// Volumetric suction flow (at the inlet density) [m3/s].
    pub(super) suction: f64,
    pub(super) mass_out: f64,
    pub(super) mass_in: f64,
    pub(super) mass_drain: f64,
    /// Pressure at the outlet interface [Pa].
    pub(super) p_outlet: f64,
    /// The boundary densities of the evaluation, and d rho / dp at the outlet: the
    /// Jacobian-vector products at its linearisation read them here (n of them per
    /// Jacobian) instead of asking the memo again.
    pub(super) rho_in: f64,
    pub(super) rho_out: f64,
    pub(super) drho_dp_out: f64,
}

pub(super) fn lock(shared: &Mutex<Shared>) -> std::sync::MutexGuard<'_, Shared> {
    // A panic inside the RHS poisons the lock; the data are plain numbers, still usable.
    shared.lock().unwrap_or_else(|e| e.into_inner())
}

impl Shared {
    /// `Network::prepare_volumes` into `scratch` unless it already holds that angle.
    pub(super) fn prepare_volumes(&mut self, phi: f64) {
        if self.volumes_phi != Some(phi.to_bits()) {
            self.network.prepare_volumes(phi, &mut self.scratch);
            self.volumes_phi = Some(phi.to_bits());
        }
    }

    /// Swap the solver's and the output evaluations' scratch (with their volume keys).
    pub(super) fn swap_scratch(&mut self) {
        std::mem::swap(&mut self.scratch, &mut self.output_scratch);
        std::mem::swap(&mut self.volumes_phi, &mut self.output_volumes_phi);
    }

    /// Move the network to the fluid temperature of time `t` (nothing at a fixed
    /// temperature): temperature, density, viscosity and bulk modulus each on a straight
    /// line in time from their values at the ramp's start to those at its end (the laws are
    /// evaluated there only, not at every evaluation), and the inverse equation of state at
    /// that state. The flow laws read the viscosity from the fluid, the boundary densities
    /// are memoised at the ramp's ends and read on the same line (`Scratch::boundary_density`
    /// on the fluid's `ThermalSpan`), and the volumes do not depend on it.
    #[inline(always)]
    pub(super) fn follow_temperature(&mut self, t: f64) {
        let ramp = &self.temperature;
        // Held (every run at a fixed temperature): only this test.
        if ramp.t1 <= ramp.t0 && ramp.end == self.network.fluid.temperature {
            return;
        }
        if ramp.at(t) != self.network.fluid.temperature {
            self.move_temperature(t);
        }
    }

    /// [`Shared::follow_temperature`]'s move.
    #[inline(never)]
    fn move_temperature(&mut self, t: f64) {
        let ramp = self.temperature;
        let [start, end] = ramp.thermal_ends(&mut self.thermal_ends, &self.network.fluid);
        let network = Arc::make_mut(&mut self.network);
        network
            .fluid
            .set_thermal_span([start, end], ramp.fraction(t));
        network.eos.set_temperature(&network.fluid);
    }

    /// Index of the first quadrature in the state vector.
    pub(super) fn quadrature_start(&self) -> usize {
        1 + self.network.chambers() + usize::from(self.tlm.is_some())
    }

    /// The chamber pressures (into `pressure`) and the outlet-interface pressure of the
    /// state (t, y), without the connection flows: the part of [`Shared::evaluate`] that
    /// the loads need, with the same operations so that the values are identical.
    pub(super) fn pressures(&mut self, y: &[f64], t: f64) -> f64 {
        self.follow_temperature(t);
        self.prepare_volumes(y[0]);
        let n = self.network.chambers();
        let network = &self.network;
        network.pressures_from_masses(&y[1..1 + n], &mut self.scratch, &mut self.pressure);
        match self.tlm {
            Some(tlm) => network.pressure_at_density(y[1 + n] / tlm.volume).0,
            None => self.ramp.at(t).p_outlet,
        }
    }

    pub(super) fn evaluate(&mut self, y: &[f64], t: f64, dy: &mut [f64]) {
        self.follow_temperature(t);
        self.prepare_volumes(y[0]);
        let n = self.network.chambers();
        let q0 = self.quadrature_start();
        let inputs = self.ramp.at(t);
        let mut op = inputs.operating();
        let network = &self.network;
        // With TLM the outlet pressure is the port volume's, from its mass.
        let port = self.tlm.map(|tlm| {
            let (p, d) = network.pressure_at_density(y[1 + n] / tlm.volume);
            (tlm, p, d)
        });
        if let Some((_, p, _)) = port {
            op.p_outlet = p;
        }
        network.pressures_from_masses(&y[1..1 + n], &mut self.scratch, &mut self.pressure);
        let flows = network.mass_rates(&self.pressure, &op, &mut self.scratch, &mut dy[1..1 + n]);
        dy[0] = inputs.omega;
        // The boundary densities mass_rates found at these pressures.
        let outlet = self.scratch.boundary_state(1);
        let rho_out = outlet.rho;
        let rho_in = self.scratch.boundary_state(0).rho;
        let (delivery, mass_out) = match port {
            Some((tlm, p, d)) => {
                let (q_line, mass_line, port_rate) = tlm.rates(p, d, flows.mass_to_outlet);
                dy[1 + n] = port_rate;
                (q_line, mass_line)
            }
            None => (flows.mass_to_outlet / rho_out, flows.mass_to_outlet),
        };
        self.boundary = BoundaryRates {
            delivery,
            suction: flows.mass_from_inlet / rho_in,
            mass_out,
            mass_in: flows.mass_from_inlet,
            mass_drain: flows.mass_to_drain,
            p_outlet: op.p_outlet,
            rho_in,
            rho_out,
            drho_dp_out: outlet.drho_dp,
        };
        let b = &self.boundary;
        dy[q0..q0 + 5].copy_from_slice(&[
            b.delivery,
            b.suction,
            b.mass_out,
            b.mass_in,
            b.mass_drain,
        ]);
        self.flows = flows;
        match &mut self.linearised_at {
            Some((tt, yy)) => {
                *tt = t;
                yy.copy_from_slice(y);
            }
            None => self.linearised_at = Some((t, y.to_vec())),
        }
    }

    // Called through the solver's boxed closure (n times per Jacobian, 6.5 times per step):
    // inlined there, as `evaluate` is not (its body is the larger).
    #[inline]
    pub(super) fn jvp(&mut self, y: &[f64], t: f64, v: &[f64], out: &mut [f64]) {
        let n = self.network.chambers();
        let fresh = matches!(&self.linearised_at, Some((tt, yy)) if *tt == t && yy.as_slice() == y);
        if !fresh {
            let mut dy = std::mem::take(&mut self.dy_buffer);
            dy.resize(y.len(), 0.0);
            self.evaluate(y, t, &mut dy);
            self.dy_buffer = dy;
        }
        // Everything below is the linearisation's (its scratch and its boundary densities),
        // whatever temperature a call of `pressures` at another time left the network at.
        out[0] = 0.0;
        let q0 = self.quadrature_start();
        let rates = self.boundary;
        // With TLM: the outlet pressure moves with the port mass, dp = dm / (rho' V).
        let port = match self.tlm {
            Some(tlm) => {
                let p = rates.p_outlet;
                let d = DensityState {
                    rho: rates.rho_out,
                    drho_dp: rates.drho_dp_out,
                };
                Some((tlm, p, d, tlm.pressure_change(v[1 + n], d)))
            }
            None => None,
        };
        let outlet_dp = port.map_or(0.0, |(.., dp)| dp);
        let b = self.network.jvp(
            &mut self.scratch,
            &v[1..1 + n],
            &mut out[1..1 + n],
            outlet_dp,
        );
        let rho_in = rates.rho_in;
        // The quadrature rows, so that the linear invariant (mass) holds for every Newton
        // iterate, not only at convergence.
        let (delivery, mass_out) = match port {
            Some((tlm, p, d, dp)) => {
                let (dq_line, dm_line, dport_rate) = tlm.linearised(p, d, dp, b[0]);
                out[1 + n] = dport_rate;
                (dq_line, dm_line)
            }
            None => (b[0] / rates.rho_out, b[0]),
        };
        out[q0..q0 + 5].copy_from_slice(&[delivery, b[1] / rho_in, mass_out, b[1], b[2]]);
    }
}
