//! Outputs at one state (flows, loads, pressures) and at the end of a step.

use super::{lock, BoundaryRates, FlowSummary, OutletCoupling, PumpModel};
use crate::mechanics::loads::PumpLoads;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// Flows, loads and pressures at one state.
pub(super) struct PointOutputs {
    pub(super) flows: FlowSummary,
    pub(super) boundary: BoundaryRates,
    pub(super) loads: PumpLoads,
    pub(super) pressures: Vec<f64>,
}

/// Outputs at the end of a step.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct StepOutputs {
    /// Time \[s\].
    pub time: f64,
    /// Driving-shaft angle, accumulated \[rad\].
    pub shaft_angle: f64,
    /// Pressure at the outlet interface \[Pa\]: the input, or with TLM the port volume's.
    pub outlet_pressure: f64,
    /// Delivery flow into the outlet port at the communication point [m3/s] (outlet
    /// density), averaged over the last one to two table steps of shaft rotation: the
    /// delivered volume (a quadrature state) since the latest uniform-angle sample at
    /// least one table step behind, over the time since (0.25-0.5 deg of rotation by
    /// default, 28-56 us at 1500 rev/min). Why not the orifice flow at the instant: a
    /// chamber wide open to a port passes several L/min per kPa of pressure difference, so
    /// the instantaneous orifice flows amplify the integration error of the chamber
    /// pressures (rtol x beta_eff, 13 kPa at rtol 1e-5: a non-uniformity of 10-24 instead
    /// of 0.16 was measured), while the delivered volume is a quadrature whose error stays
    /// within the tolerance. The window spans less than 2 % of a tooth period at the
    /// default table step. Without such a window (start of a run, shaft at rest) it is
    /// the instantaneous orifice flow. With a transmission-line outlet it is the flow into
    /// the line at the instant, (p_port - c) / Zc, a smooth function of the port pressure.
    pub delivery_flow: f64,
    /// Suction flow from the inlet port at the communication point [m3/s] (inlet
    /// density), averaged as [`StepOutputs::delivery_flow`].
    pub suction_flow: f64,
    /// `delivery_flow` and `suction_flow` are window means (true), or the instantaneous
    /// orifice flows at the present pressures (false): at the start of a run, where no
    /// sample lies a table step behind (at t = 0 they reflect the start pressures of
    /// `initial_pressures`: about -78 L/min delivery at 1500 rev/min, 200 bar, against
    /// 22.5 L/min in the first window 1e-4 s later), and with the shaft (nearly) at rest.
    #[serde(default)]
    pub flows_windowed: bool,
    /// Delivery flow averaged over the last step [m3/s].
    pub delivery_flow_avg: f64,
    /// Suction flow averaged over the last step [m3/s].
    pub suction_flow_avg: f64,
    /// Volume delivered since the start \[m3\].
    pub delivered_volume: f64,
    /// Tip, side and radial leakage at the communication point [m3/s].
    pub tip_leakage: f64,
    pub side_leakage: f64,
    pub radial_leakage: f64,
    /// Shaft torque [N m] (Eq. 12-13): pressure, gap friction, bearing and teeth-contact
    /// friction (see `mechanics::loads` for what is neglected).
    pub torque: f64,
    /// Pressure part of the torque [N m].
    pub pressure_torque: f64,
    /// Gear loads at the communication point (instantaneous).
    #[serde(default)]
    pub loads: PumpLoads,
}

impl PumpModel {
    /// Outputs at the end of the last step.
    pub fn outputs(&self) -> &StepOutputs {
        &self.outputs
    }

    /// Flows and torque of the state `y` at time `t`.
    pub(super) fn point_outputs(&self, y: &[f64], t: f64, dy: &mut [f64]) -> PointOutputs {
        let (flows, boundary, inputs, p) = {
            let mut guard = lock(&self.shared);
            let s = &mut *guard;
            // Evaluate in the output scratch, leaving the solver's linearisation in place:
            // the next Jacobian-vector product at the solver's state then needs no new
            // evaluation (an output sample every table step used to cost one).
            s.swap_scratch();
            let solver_point = s.linearised_at.take();
            let solver_rates = (s.flows, s.boundary);
            s.evaluate(y, t, dy);
            let result = (s.flows, s.boundary, s.ramp.at(t), s.pressure.clone());
            s.swap_scratch();
            s.linearised_at = solver_point;
            (s.flows, s.boundary) = solver_rates;
            result
        };
        let mut op = inputs.operating();
        op.p_outlet = boundary.p_outlet;
        let loads = self.loads.evaluate(&self.network, y[0], &p, &op);
        PointOutputs {
            flows,
            boundary,
            loads,
            pressures: p,
        }
    }

    /// Loads and outlet-interface pressure of the state `y` at time `t` for a
    /// uniform-angle sample, with its chamber pressures into `p` (the samples of a
    /// revolution reuse one vector): the pressures alone decide the loads, so the
    /// connection flows of a full evaluation (two thirds of its cost) are not computed.
    /// Also the suction of the sample: the flow from the inlet port into the chambers and
    /// the power dissipated in the openings between them (`Network::suction_dissipation`).
    pub(super) fn sample_loads(
        &self,
        y: &[f64],
        t: f64,
        p: &mut Vec<f64>,
    ) -> (PumpLoads, f64, [f64; 2]) {
        let (inputs, p_outlet, suction) = {
            let mut guard = lock(&self.shared);
            let s = &mut *guard;
            // In the output scratch, as in point_outputs.
            s.swap_scratch();
            let p_outlet = s.pressures(y, t);
            p.clear();
            p.extend_from_slice(&s.pressure);
            let inputs = s.ramp.at(t);
            let suction = (s.network).suction_dissipation(p, &inputs.operating(), &mut s.scratch);
            s.swap_scratch();
            (inputs, p_outlet, suction)
        };
        let mut op = inputs.operating();
        op.p_outlet = p_outlet;
        let loads = self.loads.evaluate(&self.network, y[0], p, &op);
        (loads, p_outlet, suction)
    }

    pub(super) fn instantaneous_outputs(&mut self) -> StepOutputs {
        let t = self.time();
        let y = self.y.clone();
        let mut dy = std::mem::take(&mut self.dy);
        let PointOutputs {
            flows,
            boundary,
            loads,
            ..
        } = self.point_outputs(&y, t, &mut dy);
        self.dy = dy;
        let windowed = self.windowed_flows(t, &y);
        let flows_windowed = windowed.is_some();
        let [mut delivery_flow, suction_flow] =
            windowed.unwrap_or([boundary.delivery, boundary.suction]);
        if matches!(
            self.parameters.outlet_coupling,
            OutletCoupling::TransmissionLine
        ) {
            // With a transmission-line outlet the flow into the line, (p_port - c) / Zc, is
            // a smooth function of the port volume's pressure (no wide-open orifice in
            // between): report it at the instant, as the line receives it.
            delivery_flow = boundary.delivery;
        }
        StepOutputs {
            time: t,
            shaft_angle: y[0],
            outlet_pressure: boundary.p_outlet,
            delivery_flow,
            suction_flow,
            flows_windowed,
            delivery_flow_avg: self.outputs.delivery_flow_avg,
            suction_flow_avg: self.outputs.suction_flow_avg,
            delivered_volume: y[self.q0],
            tip_leakage: flows.tip_leakage,
            side_leakage: flows.side_leakage,
            radial_leakage: flows.radial_leakage,
            torque: loads.shaft_torque,
            pressure_torque: loads.pressure_torque,
            loads,
        }
    }

    /// Delivery and suction flows averaged from the latest uniform-angle sample at least one
    /// table step of rotation behind the state (t, y) (see [`StepOutputs::delivery_flow`]);
    /// None without such a sample or when the window is stale (more than 2.5 table steps
    /// at the present speed: the shaft slowed down or stopped).
    pub(super) fn windowed_flows(&self, t: f64, y: &[f64]) -> Option<[f64; 2]> {
        let dphi_sample = TAU / self.tracker.samples_per_rev as f64;
        let omega = self.inputs_at(t).omega;
        if omega <= 0.0 {
            return None;
        }
        let start = self
            .tracker
            .recent
            .iter()
            .rev()
            .flatten()
            .find(|s| y[0] - s.phi >= dphi_sample * (1.0 - 1e-9))?;
        let dt = t - start.t;
        if !(dt > 0.0 && dt * omega <= 2.5 * dphi_sample) {
            return None;
        }
        let q0 = self.q0;
        Some([
            (y[q0] - start.volumes[0]) / dt,
            (y[q0 + 1] - start.volumes[1]) / dt,
        ])
    }
}
