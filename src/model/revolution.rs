//! Revolution bookkeeping: the uniform-angle samples of each revolution, their statistics,
//! the revolution-averaged loads and the mass balance.

use super::{ModelError, PumpModel};
use crate::mechanics::micromotion::BearingReport;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// Statistics of one completed revolution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RevolutionStats {
    /// Index of the revolution (0 = the first).
    pub index: u64,
    /// Duration \[s\].
    pub duration: f64,
    /// Mean delivery flow [m3/s].
    pub mean_delivery_flow: f64,
    /// Mean suction flow [m3/s].
    pub mean_suction_flow: f64,
    /// Delivered volume over the revolution / table displacement [-].
    pub volumetric_efficiency: f64,
    /// (max - min) / mean of the delivery flow over the revolution [-].
    pub flow_nonuniformity: f64,
    /// Highest and lowest chamber pressure over the revolution \[Pa\].
    pub max_chamber_pressure: f64,
    pub min_chamber_pressure: f64,
    /// Largest released-gas (and vapour) volume fraction of any chamber [-], and the
    /// longest shaft-angle span over which one chamber holds released gas \[rad\].
    #[serde(default)]
    pub max_released_gas_fraction: f64,
    #[serde(default)]
    pub released_gas_span: f64,
    /// Mean pressure loss of the suction \[Pa\]: the power dissipated in the openings
    /// between the inlet port and the chambers over the flow through them (uniform-angle
    /// means; see [`crate::hydraulics::network::Network::suction_dissipation`]).
    #[serde(default)]
    pub suction_pressure_loss: f64,
    /// Mean shaft torque [N m].
    pub mean_torque: f64,
    /// Mass balance: (m_in - m_out - m_drain - change of stored mass) / m_out [-].
    pub mass_balance_error: f64,
    /// Revolution-averaged loads, efficiencies and bearing operating points.
    #[serde(default)]
    pub loads: RevolutionLoads,
}

/// Revolution-averaged loads of one gear and its bearings.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct GearMeanLoads {
    /// Mean net radial force on the gear (Eq. 67-68) \[N\].
    pub force: [f64; 2],
    /// Mean axial force on the gear (Eq. 69) \[N\].
    pub axial_force: f64,
    /// Bearings under the mean force; `None` when no film can carry it (see
    /// `RevolutionLoads::bearing_error`) or the speed is zero.
    pub bearing: Option<BearingReport>,
}

/// Revolution-averaged mechanical quantities (uniform-angle means).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RevolutionLoads {
    pub drive: GearMeanLoads,
    pub driven: GearMeanLoads,
    /// Mean pressure and gap-friction parts of the shaft torque [N m].
    pub mean_pressure_torque: f64,
    pub mean_friction_torque: f64,
    /// Mean journal-bearing and teeth-contact friction parts of the shaft torque [N m]
    /// (M_bear and M_EHL of Eq. 12).
    #[serde(default)]
    pub mean_bearing_friction_torque: f64,
    #[serde(default)]
    pub mean_mesh_friction_torque: f64,
    /// Mean contact force along the line of action \[N\].
    pub mean_contact_force: f64,
    /// (p_out - p_in) D / (2 pi T_mean), D the table displacement [-].
    pub hydromechanical_efficiency: f64,
    /// (p_out - p_in) Q_mean / (T_mean omega_mean) [-].
    pub total_efficiency: f64,
    /// Why a bearing operating point is missing (overload), if it is.
    pub bearing_error: Option<String>,
    /// Gear-centre offsets during this revolution \[m\] (G, N).
    pub centre_offsets: [[f64; 2]; 2],
}

/// Samples of one revolution at uniform shaft angle (for ripple plots and the FFT).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RevolutionTrace {
    /// Shaft angle within the revolution \[rad\].
    pub angle: Vec<f64>,
    pub time: Vec<f64>,
    /// Delivery and suction flows averaged over the sample interval that ends at this
    /// sample [m3/s]: delivered (sucked) volume over the interval / its duration, from the
    /// quadrature states. Unlike the orifice flows at an instant, this does not amplify the
    /// error of the chamber pressures (see [`StepOutputs::delivery_flow`](super::StepOutputs::delivery_flow)). The first
    /// sample of a run, which has no interval behind it, holds the instantaneous flow.
    pub delivery_flow: Vec<f64>,
    pub suction_flow: Vec<f64>,
    pub torque: Vec<f64>,
    /// Pressure of chamber G0 \[Pa\].
    pub chamber_pressure: Vec<f64>,
    /// Pressure of chamber N0 \[Pa\].
    #[serde(default)]
    pub driven_chamber_pressure: Vec<f64>,
    /// Pressure at the outlet interface \[Pa\].
    pub outlet_pressure: Vec<f64>,
    /// Pressure part of the torque [N m].
    #[serde(default)]
    pub pressure_torque: Vec<f64>,
    /// Net radial force on G and on N (Eq. 67-68) \[N\].
    #[serde(default)]
    pub drive_force: Vec<[f64; 2]>,
    #[serde(default)]
    pub driven_force: Vec<[f64; 2]>,
    /// Net axial force on G and on N (Eq. 69) \[N\].
    #[serde(default)]
    pub axial_force: Vec<[f64; 2]>,
    /// Contact force along the line of action (Eq. 63) \[N\].
    #[serde(default)]
    pub contact_force: Vec<f64>,
    /// Bearing and teeth-contact friction parts of the torque [N m].
    #[serde(default)]
    pub bearing_friction_torque: Vec<f64>,
    #[serde(default)]
    pub mesh_friction_torque: Vec<f64>,
    /// Volume flow from the inlet port into the chambers [m3/s] and the power dissipated in
    /// the openings between them \[W\], at the sample.
    #[serde(default)]
    pub suction: Vec<[f64; 2]>,
}

/// Buffers of the uniform-angle samples, reused from step to step: the interpolated
/// state, the right-hand side of a sample without a window behind it, and the sample's
/// chamber pressures.
#[derive(Debug, Clone, Default)]
pub(super) struct SampleScratch {
    state: Vec<f64>,
    rhs: Vec<f64>,
    pressures: Vec<f64>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub(super) struct RevolutionTracker {
    pub(super) index: u64,
    pub(super) completed: u64,
    pub(super) start_time: f64,
    pub(super) start_quadratures: [f64; 5],
    /// Anchor of the mass balance: quadratures and stored mass at an accepted step (never
    /// an interpolated point: dense output does not conserve the nonlinear stored mass).
    pub(super) balance_quadratures: [f64; 5],
    pub(super) balance_stored_mass: f64,
    /// Extremes of the chamber pressures so far in this revolution: -inf / +inf before its
    /// first sample, which JSON has no number for.
    #[serde(with = "super::state::any_f64")]
    pub(super) max_p: f64,
    #[serde(with = "super::state::any_f64")]
    pub(super) min_p: f64,
    pub(super) next_sample: u64,
    pub(super) samples_per_rev: u64,
    pub(super) trace: RevolutionTrace,
    /// The last two uniform-angle samples (older first): the windows of the sample-averaged
    /// port flows (see [`StepOutputs::delivery_flow`]).
    #[serde(default)]
    pub(super) recent: [Option<FlowSample>; 2],
    #[serde(default)]
    pub(super) release: crate::hydraulics::release::ReleaseTracker,
}

/// Time, shaft angle and the delivered and sucked volumes (quadrature states) at one
/// uniform-angle sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(super) struct FlowSample {
    pub(super) t: f64,
    pub(super) phi: f64,
    pub(super) volumes: [f64; 2],
}

impl PumpModel {
    /// The last completed revolution, if any.
    pub fn last_revolution(&self) -> Option<&RevolutionStats> {
        self.last.as_ref()
    }

    /// Uniform-angle samples of the last completed revolution.
    pub fn last_revolution_trace(&self) -> &RevolutionTrace {
        &self.last_trace
    }

    /// Revolutions completed since the start.
    pub fn completed_revolutions(&self) -> u64 {
        self.tracker.completed
    }

    /// Bookkeeping after an accepted internal step from (t0, phi0) to t (state in self.y):
    /// pressure extremes, uniform-angle samples, completed revolutions.
    pub(super) fn after_step(&mut self, t0: f64, phi0: f64, t1: f64) -> Result<(), ModelError> {
        if let Some(log) = self.step_log.as_mut() {
            log.push((phi0, t1 - t0));
        }
        // Kept between steps: this runs at every accepted internal step, and two fresh
        // state-sized vectors each time were 0.8 % of the instructions of an FMU run.
        let mut scratch = std::mem::take(&mut self.sample_scratch);
        scratch.state.resize(self.y.len(), 0.0);
        scratch.rhs.resize(self.y.len(), 0.0);
        let SampleScratch {
            state,
            rhs,
            pressures,
        } = &mut scratch;
        let result = self.take_samples(t0, phi0, t1, state, rhs, pressures);
        self.sample_scratch = scratch;
        result
    }

    /// The uniform-angle samples of [`PumpModel::after_step`], interpolated into `buf`
    /// (`dbuf`: right-hand side of a sample without a window behind it; `pressures`: the
    /// sample's chamber pressures).
    fn take_samples(
        &mut self,
        t0: f64,
        phi0: f64,
        t1: f64,
        buf: &mut [f64],
        dbuf: &mut [f64],
        pressures: &mut Vec<f64>,
    ) -> Result<(), ModelError> {
        let phi1 = self.y[0];
        let dphi_sample = TAU / self.tracker.samples_per_rev as f64;
        let mut completed = false;
        loop {
            let rev = self.tracker.index;
            let k = self.tracker.next_sample;
            let phi_s = (rev as f64) * TAU + k as f64 * dphi_sample;
            if phi_s > phi1 || phi1 <= phi0 {
                break;
            }
            // phi is (nearly) linear in t over a step; one secant refinement on the
            // interpolant makes the sample time exact to round-off for constant speed.
            let mut ts = t0 + (t1 - t0) * ((phi_s - phi0) / (phi1 - phi0)).clamp(0.0, 1.0);
            self.integrator.interpolate_into(ts, buf)?;
            let err = buf[0] - phi_s;
            let omega = self.inputs_at(ts).omega;
            if omega > 0.0 && err.abs() > 1e-12 {
                ts = (ts - err / omega).clamp(t0, t1);
                self.integrator.interpolate_into(ts, buf)?;
            }
            if k == 0 && rev > 0 {
                self.complete_revolution(ts, buf);
                completed = true;
            }
            let q0 = self.q0;
            let sample = FlowSample {
                t: ts,
                phi: buf[0],
                volumes: [buf[q0], buf[q0 + 1]],
            };
            let (loads, p_outlet, [delivery, suction], inlet) = match self.tracker.recent[1] {
                Some(prev) if ts > prev.t => {
                    let (loads, p_outlet, inlet) = self.sample_loads(buf, ts, pressures);
                    let flows =
                        [0, 1].map(|i| (sample.volumes[i] - prev.volumes[i]) / (ts - prev.t));
                    (loads, p_outlet, flows, inlet)
                }
                _ => {
                    // No window behind this sample: the flows at the instant.
                    let point = self.point_outputs(buf, ts, dbuf);
                    let b = point.boundary;
                    *pressures = point.pressures;
                    let inlet = self.sample_suction(buf, ts);
                    (point.loads, b.p_outlet, [b.delivery, b.suction], inlet)
                }
            };
            self.tracker.recent = [self.tracker.recent[1], Some(sample)];
            let tr = &mut self.tracker.trace;
            tr.suction.push(inlet);
            tr.angle.push(k as f64 * dphi_sample);
            tr.time.push(ts);
            tr.delivery_flow.push(delivery);
            tr.suction_flow.push(suction);
            tr.outlet_pressure.push(p_outlet);
            let l = &loads;
            tr.torque.push(l.shaft_torque);
            tr.pressure_torque.push(l.pressure_torque);
            tr.drive_force.push(l.drive.total_force());
            tr.driven_force.push(l.driven.total_force());
            tr.axial_force
                .push([l.drive.total_axial(), l.driven.total_axial()]);
            tr.contact_force.push(l.contact_force);
            tr.bearing_friction_torque.push(l.bearing_friction_torque);
            tr.mesh_friction_torque.push(l.mesh_friction_torque);
            tr.chamber_pressure.push(pressures[0]);
            tr.driven_chamber_pressure
                .push(pressures[self.network.teeth]);
            self.tracker.release.observe(&self.network.fluid, pressures);
            for &p in pressures.iter() {
                self.tracker.max_p = self.tracker.max_p.max(p);
                self.tracker.min_p = self.tracker.min_p.min(p);
            }
            self.tracker.next_sample += 1;
            if self.tracker.next_sample == self.tracker.samples_per_rev {
                self.tracker.next_sample = 0;
                self.tracker.index += 1;
            }
        }
        if completed {
            self.close_mass_balance();
        }
        Ok(())
    }

    /// The suction flow and the power dissipated in the inlet openings at the state `y` at
    /// time `t`, for a sample without a window behind it (`sample_loads` gives them for the
    /// others), in the output scratch as there.
    fn sample_suction(&self, y: &[f64], t: f64) -> [f64; 2] {
        let mut guard = super::lock(&self.shared);
        let s = &mut *guard;
        s.swap_scratch();
        s.pressures(y, t);
        let op = s.ramp.at(t).operating();
        let suction = s
            .network
            .suction_dissipation(&s.pressure, &op, &mut s.scratch);
        s.swap_scratch();
        suction
    }

    /// Mass balance from the previous anchor to the present accepted step:
    /// (m_in - m_out - m_drain - change of stored mass) / m_out.
    pub(super) fn close_mass_balance(&mut self) {
        let y = &self.y;
        let q0 = self.q0;
        let q = [y[q0], y[q0 + 1], y[q0 + 2], y[q0 + 3], y[q0 + 4]];
        let stored: f64 = y[1..q0].iter().sum();
        let a = &self.tracker.balance_quadratures;
        let (m_out, m_in, m_drain) = (q[2] - a[2], q[3] - a[3], q[4] - a[4]);
        let error = (m_in - m_out - m_drain - (stored - self.tracker.balance_stored_mass))
            / m_out.abs().max(f64::MIN_POSITIVE);
        if let Some(last) = self.last.as_mut() {
            last.mass_balance_error = error;
        }
        self.tracker.balance_quadratures = q;
        self.tracker.balance_stored_mass = stored;
    }

    /// Close the revolution that ends at time `t` with state `y`.
    pub(super) fn complete_revolution(&mut self, t: f64, y: &[f64]) {
        let sample_angle = TAU / self.tracker.samples_per_rev as f64;
        let (max_gas, gas_span) = self.tracker.release.finish(sample_angle);
        let q0 = self.q0;
        let q: [f64; 5] = [y[q0], y[q0 + 1], y[q0 + 2], y[q0 + 3], y[q0 + 4]];
        let s = &self.tracker;
        let duration = t - s.start_time;
        let delivered = q[0] - s.start_quadratures[0];
        let sucked = q[1] - s.start_quadratures[1];
        let tr = &s.trace;
        let mean_flow = delivered / duration;
        let (qmax, qmin) = tr
            .delivery_flow
            .iter()
            .fold((f64::NEG_INFINITY, f64::INFINITY), |(a, b), &v| {
                (a.max(v), b.min(v))
            });
        let [suction_flow, suction_power] = tr
            .suction
            .iter()
            .fold([0.0; 2], |[q, w], s| [q + s[0], w + s[1]]);
        let mean_torque = if tr.torque.is_empty() {
            0.0
        } else {
            tr.torque.iter().sum::<f64>() / tr.torque.len() as f64
        };
        let stats = RevolutionStats {
            index: s.index - 1,
            duration,
            mean_delivery_flow: mean_flow,
            mean_suction_flow: sucked / duration,
            volumetric_efficiency: delivered / self.network.tables.displacement_m3,
            flow_nonuniformity: (qmax - qmin) / mean_flow,
            max_chamber_pressure: s.max_p,
            min_chamber_pressure: s.min_p,
            max_released_gas_fraction: max_gas,
            released_gas_span: gas_span,
            suction_pressure_loss: if suction_flow > 0.0 {
                suction_power / suction_flow
            } else {
                0.0
            },
            mean_torque,
            // Closed at the first accepted step of the next revolution (see after_step).
            mass_balance_error: f64::NAN,
            loads: self.revolution_loads(t, duration, mean_flow, mean_torque),
        };
        self.last_trace = std::mem::take(&mut self.tracker.trace);
        self.last = Some(stats);
        self.tracker.completed += 1;
        self.tracker.start_time = t;
        self.tracker.start_quadratures = q;
        self.tracker.max_p = f64::NEG_INFINITY;
        self.tracker.min_p = f64::INFINITY;
    }

    /// Uniform-angle means of the loads of the revolution in the tracker, its efficiencies
    /// and the bearing operating points under the mean forces.
    pub(super) fn revolution_loads(
        &self,
        t: f64,
        duration: f64,
        mean_flow: f64,
        mean_torque: f64,
    ) -> RevolutionLoads {
        let tr = &self.tracker.trace;
        let count = tr.drive_force.len().max(1) as f64;
        let mean = |v: &[f64]| v.iter().sum::<f64>() / count;
        let mean2 = |v: &[[f64; 2]]| {
            let mut m = [0.0; 2];
            for f in v {
                m[0] += f[0] / count;
                m[1] += f[1] / count;
            }
            m
        };
        let drive_force = mean2(&tr.drive_force);
        let driven_force = mean2(&tr.driven_force);
        let axial = mean2(&tr.axial_force);
        let mean_pressure_torque = mean(&tr.pressure_torque);
        let mean_bearing_friction_torque = mean(&tr.bearing_friction_torque);
        let mean_mesh_friction_torque = mean(&tr.mesh_friction_torque);
        let inputs = self.inputs_at(t);
        let dp = inputs.p_outlet - inputs.p_inlet;
        let omega = TAU / duration;
        let displacement = self.network.tables.displacement_m3;
        let mut bearing_error = None;
        let viscosity = self.network.fluid.viscosity(self.network.drain_pressure);
        let mut bearing =
            |gear, force| match self.bearings.operating_point(gear, force, omega, viscosity) {
                Ok(b) => Some(b),
                Err(e) => {
                    bearing_error = Some(e.to_string());
                    None
                }
            };
        let drive_bearing = bearing(crate::geometry::Gear::Drive, drive_force);
        let driven_bearing = bearing(crate::geometry::Gear::Driven, driven_force);
        RevolutionLoads {
            drive: GearMeanLoads {
                force: drive_force,
                axial_force: axial[0],
                bearing: drive_bearing,
            },
            driven: GearMeanLoads {
                force: driven_force,
                axial_force: axial[1],
                bearing: driven_bearing,
            },
            mean_pressure_torque,
            mean_friction_torque: mean_torque
                - mean_pressure_torque
                - mean_bearing_friction_torque
                - mean_mesh_friction_torque,
            mean_bearing_friction_torque,
            mean_mesh_friction_torque,
            mean_contact_force: mean(&tr.contact_force),
            hydromechanical_efficiency: dp * displacement / (TAU * mean_torque),
            total_efficiency: dp * mean_flow / (mean_torque * omega),
            bearing_error,
            centre_offsets: self.network.centre_offsets,
        }
    }
}
