//! `PumpModel`: the FMI-agnostic seam. Built from a pump definition and parameters, driven
//! by inputs (inlet pressure, outlet pressure, shaft speed), stepped with `step_to(t)`, it
//! reports outputs at the end of each step and per completed revolution, and its state can
//! be saved and restored exactly. The CLI and the FMU layer both drive it; it knows nothing
//! of FMI.
//!
//! State vector: [phi, m_G0..m_G(z-1), m_N0..m_N(z-1), V_delivered, V_suction, m_out, m_in,
//! m_drain]: the fluid mass of every chamber (see `hydraulics::network` for why masses),
//! then quadratures of the boundary flows, integrated by the same solver so that
//! step-averaged flows and the mass balance come from one discretisation.
//!
//! Tolerances: every state has an absolute tolerance in its own unit (the solver's
//! relative tolerance is zero). A chamber mass may err by rtol x m_cap, m_cap the mass of
//! the largest tooth-space volume at the inlet density: what the delivered flow and the
//! ripple feel is the absolute mass a chamber holds too much or too little, so a chamber
//! near its minimum volume in the mesh is not held to a tighter absolute error than a full
//! one (with the former rtol (|m| + m_ref), m_ref the smallest chamber's mass, it was held
//! to about a fifth of it, and those chambers limited two thirds of the steps). The
//! quadratures may err by rtol x the displacement (volume) or its mass. A relative mass
//! error e of a full chamber is a pressure error of e beta_eff (about 1.3 kPa at 200 bar
//! for rtol 1e-6). The instantaneous orifice flow of a chamber wide open to a port
//! amplifies that error (several L/min per kPa), so the reported port flows are
//! sample-window averages of the delivered and sucked volumes (quadrature states; see
//! [`StepOutputs::delivery_flow`] and [`RevolutionTrace::delivery_flow`]), which stay
//! within the tolerance. The default 1e-6 is chosen from measurements on the reference
//! pump at 1500 rev/min, 200 bar, against a reference at rtol 1e-9 and table step 0.125
//! deg (`tests/accuracy.rs`, 14.5 cm3/rev pump with the gas-release fluid): mean flow
//! within 2.2e-5, peak chamber pressure 0.2 %, flow non-uniformity 1.7 % (its bound is 2 %:
//! the extremes of the sampled flow are the most sensitive figure), sampled delivery flow
//! 0.34 % RMS of the mean flow, with 3025 steps per revolution (on the former 16.4 cm3 pump
//! 2970, against 4420 with the former scaling and 7800 at
//! rtol 1e-7); at rtol 1e-5 single sampled flows were off by 1 L/min and the
//! non-uniformity by 30 %.
//! Measured before settling on masses: pressure states with an absolute tolerance of 10 Pa
//! gave 1e-3 mass-balance errors per revolution in air-laden (soft) chambers, log-pressure
//! states 8e-6; masses close it to round-off because the balance is then a linear
//! invariant of the equations.
//!
//! Mechanics (`mechanics::loads`, `mechanics::micromotion`): the gear loads and the shaft
//! torque are evaluated at the communication points and at the uniform-angle samples of the
//! revolution tracker only (never in the right-hand side); each completed revolution
//! averages them (`RevolutionStats::loads`) and places the journals of both gears in their
//! bearings under the mean loads. With [`MicromotionMode::Converged`] the gear centres are
//! moved there: [`PumpModel::converge_micromotion`] iterates to convergence (call it at
//! initialisation), and while running the centres follow each revolution's target with a
//! first-order lag whose time constant is one revolution, applied at the communication
//! point that ends the revolution (a restart of the integrator, as for an input step).

use crate::config::PumpDefinition;
use crate::error::GeometryError;
use crate::geometry::SurfaceTables;
use crate::hydraulics::{FlowSummary, Network, Operating, Scratch};
use crate::mechanics::bearing::BearingError;
use crate::mechanics::loads::{LoadModel, PumpLoads, ShaftLosses};
use crate::mechanics::mesh_friction::MeshFriction;
use crate::mechanics::micromotion::{
    lagged, largest_move, BearingReport, Bearings, MicromotionMode, MicromotionReport,
    CENTRE_TOLERANCE, MAX_ITERATIONS,
};
use crate::solver::{
    Checkpoint, JvpFn, PortableState, RhsFn, SolverError, SolverSettings, SolverStatistics,
    StiffIntegrator,
};
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;
use std::sync::{Arc, Mutex};
use thiserror::Error;

/// Internal steps over which [`PumpModel::step_to`] checks that the integration advances.
pub const STALL_WINDOW_STEPS: u32 = 100_000;
/// Smallest mean internal step over such a window [s]: a run below it has stalled. Normal
/// runs take 1e-6 s (20000 rev/min) to 1e-4 s per step; a stalled one took 1e-12 s.
pub const STALL_MEAN_STEP: f64 = 1e-10;

/// Errors of the model. Solver errors carry the time at which they happened.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    #[error(transparent)]
    Solver(#[from] SolverError),
    #[error(transparent)]
    Bearing(#[from] BearingError),
    #[error("journal bearings of gear {gear}: {source}")]
    GearBearing {
        gear: &'static str,
        source: BearingError,
    },
    #[error("input `{name}` = {} is invalid: {allowed}", crate::config::number(*.value))]
    InvalidInput {
        name: &'static str,
        value: f64,
        allowed: &'static str,
    },
    #[error("parameter `{name}` = {} is out of range: {allowed}", crate::config::number(*.value))]
    InvalidParameter {
        name: &'static str,
        value: f64,
        allowed: &'static str,
    },
    #[error("cannot restore the state: {0}")]
    State(String),
}

/// Parameters of a simulation (the FMU's parameters), SI units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelParameters {
    /// Relative tolerance of the chamber masses (a pressure error of rtol x bulk modulus).
    /// Default 1e-6 (see the module documentation for the measurements behind it).
    pub rtol: f64,
    /// Sample spacing of the surface tables [rad]. Default 0.25 deg.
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

/// Largest shaft speed the model accepts [rad/s] (19098 rev/min): `shaft.w` and the CLI's
/// `--speed` are checked against it.
pub const MAX_SHAFT_SPEED: f64 = 2000.0;

/// The inputs at one instant, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// Inlet port pressure, absolute [Pa].
    pub p_inlet: f64,
    /// Outlet port pressure, absolute [Pa].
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
            self.p_inlet >= 1e3 && self.p_inlet <= 1e8,
            "absolute pressure in [1e3, 1e8] Pa",
        )?;
        check(
            "outlet.p",
            self.p_outlet,
            self.p_outlet >= 1e3 && self.p_outlet <= 1e8,
            "absolute pressure in [1e3, 1e8] Pa",
        )?;
        check(
            "shaft.w",
            self.omega,
            (0.0..=MAX_SHAFT_SPEED).contains(&self.omega),
            "shaft speed in [0, 2000] rad/s (reverse rotation is not modelled)",
        )
    }

    fn operating(&self) -> Operating {
        Operating {
            p_inlet: self.p_inlet,
            p_outlet: self.p_outlet,
            omega: self.omega,
        }
    }
}

/// Inputs over a step: held, or varying linearly from `start` at `t0` to `end` at `t1`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct InputRamp {
    t0: f64,
    t1: f64,
    start: Inputs,
    end: Inputs,
}

impl InputRamp {
    fn held(t: f64, inputs: Inputs) -> Self {
        Self {
            t0: t,
            t1: t,
            start: inputs,
            end: inputs,
        }
    }

    #[inline]
    fn at(&self, t: f64) -> Inputs {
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

/// What the solver's closures share with the model.
struct Shared {
    network: Arc<Network>,
    ramp: InputRamp,
    scratch: Scratch,
    /// The (t, y) at which `scratch` holds the linearisation.
    linearised_at: Option<(f64, Vec<f64>)>,
    flows: FlowSummary,
    pressure: Vec<f64>,
    /// Transmission-line coupling of the outlet, when the model was built with it.
    tlm: Option<OutletTlm>,
    /// Rates of the boundary quadratures at the last evaluation.
    boundary: BoundaryRates,
    /// Right-hand side written by a Jacobian-vector product that had to re-linearise.
    dy_buffer: Vec<f64>,
    /// Scratch of the output evaluations (`PumpModel::point_outputs`), kept apart from the
    /// solver's linearisation in `scratch`.
    output_scratch: Scratch,
    /// The shaft angle (bits) at which `scratch` / `output_scratch` hold the chamber
    /// volumes, tip gaps and table locations of `Network::prepare_volumes`: these depend
    /// on phi only, and dphi/dt = omega is linear, so phi often repeats bit for bit between
    /// Newton iterates (measured: 40 % of the lookups skipped at the reference point; the
    /// pivoted LU leaves round-off in the others). Keyed on the exact bits, so the skip
    /// never changes a value. None after the network changed.
    volumes_phi: Option<u64>,
    output_volumes_phi: Option<u64>,
}

/// The outlet port as a control volume coupled to a transmission line (TLM, as in Hopsan
/// and OMSimulator): the line gives, for its pump end, the wave variable c and the
/// characteristic impedance Zc, and the flow into the line is Q = (p_port - c) / Zc, i.e.
/// p_port = c + Zc Q at the interface, solved within every step of the pump.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OutletTlm {
    /// Volume of the outlet port [m3] (`ports.outlet_volume_cm3`).
    pub volume: f64,
    /// Wave variable c [Pa].
    pub c: f64,
    /// Characteristic impedance Zc [Pa s/m3].
    pub zc: f64,
}

/// Volume and mass rates through the boundaries.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct BoundaryRates {
    /// Volumetric delivery flow out of the pump (at the outlet-port density) [m3/s].
    delivery: f64,
    /// Volumetric suction flow (at the inlet density) [m3/s].
    suction: f64,
    mass_out: f64,
    mass_in: f64,
    mass_drain: f64,
    /// Pressure at the outlet interface [Pa].
    p_outlet: f64,
}

impl Shared {
    /// `Network::prepare_volumes` into `scratch` unless it already holds that angle.
    fn prepare_volumes(&mut self, phi: f64) {
        if self.volumes_phi != Some(phi.to_bits()) {
            self.network.prepare_volumes(phi, &mut self.scratch);
            self.volumes_phi = Some(phi.to_bits());
        }
    }

    /// Swap the solver's and the output evaluations' scratch (with their volume keys).
    fn swap_scratch(&mut self) {
        std::mem::swap(&mut self.scratch, &mut self.output_scratch);
        std::mem::swap(&mut self.volumes_phi, &mut self.output_volumes_phi);
    }

    /// Index of the first quadrature in the state vector.
    fn quadrature_start(&self) -> usize {
        1 + self.network.chambers() + usize::from(self.tlm.is_some())
    }

    /// The chamber pressures (into `pressure`) and the outlet-interface pressure of the
    /// state (t, y), without the connection flows: the part of [`Shared::evaluate`] that
    /// the loads need, with the same operations so that the values are identical.
    fn pressures(&mut self, y: &[f64], t: f64) -> f64 {
        self.prepare_volumes(y[0]);
        let n = self.network.chambers();
        let network = &self.network;
        network.pressures_from_masses(&y[1..1 + n], &mut self.scratch, &mut self.pressure);
        match self.tlm {
            Some(tlm) => network.pressure_at_density(y[1 + n] / tlm.volume).0,
            None => self.ramp.at(t).p_outlet,
        }
    }

    fn evaluate(&mut self, y: &[f64], t: f64, dy: &mut [f64]) {
        self.prepare_volumes(y[0]);
        let n = self.network.chambers();
        let q0 = self.quadrature_start();
        let inputs = self.ramp.at(t);
        let mut op = inputs.operating();
        let network = &self.network;
        let fluid = &network.fluid;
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
        // The boundary densities memoised by mass_rates at these pressures.
        let rho_out = self.scratch.boundary_density(fluid, 1, op.p_outlet).rho;
        let rho_in = self.scratch.boundary_density(fluid, 0, inputs.p_inlet).rho;
        let (delivery, mass_out) = match port {
            Some((tlm, p, d)) => {
                let q_line = (p - tlm.c) / tlm.zc;
                dy[1 + n] = flows.mass_to_outlet - d.rho * q_line;
                (q_line, d.rho * q_line)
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

    fn jvp(&mut self, y: &[f64], t: f64, v: &[f64], out: &mut [f64]) {
        let n = self.network.chambers();
        let fresh = matches!(&self.linearised_at, Some((tt, yy)) if *tt == t && yy.as_slice() == y);
        if !fresh {
            let mut dy = std::mem::take(&mut self.dy_buffer);
            dy.resize(y.len(), 0.0);
            self.evaluate(y, t, &mut dy);
            self.dy_buffer = dy;
        }
        out[0] = 0.0;
        let q0 = self.quadrature_start();
        let fluid = &self.network.fluid;
        // With TLM: the outlet pressure moves with the port mass, dp = dm / (rho' V).
        let port = match self.tlm {
            Some(tlm) => {
                let p = self.boundary.p_outlet;
                let d = self.scratch.boundary_density(fluid, 1, p);
                Some((tlm, p, d, v[1 + n] / (d.drho_dp * tlm.volume)))
            }
            None => None,
        };
        let outlet_dp = port.map_or(0.0, |(.., dp)| dp);
        let b = self
            .network
            .jvp(&self.scratch, &v[1..1 + n], &mut out[1..1 + n], outlet_dp);
        let inputs = self.ramp.at(t);
        let rho_in = self.scratch.boundary_density(fluid, 0, inputs.p_inlet).rho;
        // The quadrature rows, so that the linear invariant (mass) holds for every Newton
        // iterate, not only at convergence.
        let (delivery, mass_out) = match port {
            Some((tlm, p, d, dp)) => {
                // d(rho Q_line)/dp = rho' Q + rho / Zc
                let q = (p - tlm.c) / tlm.zc;
                let dm_line = (d.drho_dp * q + d.rho / tlm.zc) * dp;
                out[1 + n] = b[0] - dm_line;
                (dp / tlm.zc, dm_line)
            }
            None => (
                b[0] / self.scratch.boundary_density(fluid, 1, inputs.p_outlet).rho,
                b[0],
            ),
        };
        out[q0..q0 + 5].copy_from_slice(&[delivery, b[1] / rho_in, mass_out, b[1], b[2]]);
    }
}

/// Flows, loads and pressures at one state.
struct PointOutputs {
    flows: FlowSummary,
    boundary: BoundaryRates,
    loads: PumpLoads,
    pressures: Vec<f64>,
}

/// Outputs at the end of a step.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct StepOutputs {
    /// Time [s].
    pub time: f64,
    /// Driving-shaft angle, accumulated [rad].
    pub shaft_angle: f64,
    /// Pressure at the outlet interface [Pa]: the input, or with TLM the port volume's.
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
    /// Volume delivered since the start [m3].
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

/// Statistics of one completed revolution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RevolutionStats {
    /// Index of the revolution (0 = the first).
    pub index: u64,
    /// Duration [s].
    pub duration: f64,
    /// Mean delivery flow [m3/s].
    pub mean_delivery_flow: f64,
    /// Mean suction flow [m3/s].
    pub mean_suction_flow: f64,
    /// Delivered volume over the revolution / table displacement [-].
    pub volumetric_efficiency: f64,
    /// (max - min) / mean of the delivery flow over the revolution [-].
    pub flow_nonuniformity: f64,
    /// Highest and lowest chamber pressure over the revolution [Pa].
    pub max_chamber_pressure: f64,
    pub min_chamber_pressure: f64,
    /// Largest released-gas (and vapour) volume fraction of any chamber [-], and the
    /// longest shaft-angle span over which one chamber holds released gas [rad].
    #[serde(default)]
    pub max_released_gas_fraction: f64,
    #[serde(default)]
    pub released_gas_span: f64,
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
    /// Mean net radial force on the gear (Eq. 67-68) [N].
    pub force: [f64; 2],
    /// Mean axial force on the gear (Eq. 69) [N].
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
    /// Mean contact force along the line of action [N].
    pub mean_contact_force: f64,
    /// (p_out - p_in) D / (2 pi T_mean), D the table displacement [-].
    pub hydromechanical_efficiency: f64,
    /// (p_out - p_in) Q_mean / (T_mean omega_mean) [-].
    pub total_efficiency: f64,
    /// Why a bearing operating point is missing (overload), if it is.
    pub bearing_error: Option<String>,
    /// Gear-centre offsets during this revolution [m] (G, N).
    pub centre_offsets: [[f64; 2]; 2],
}

/// Samples of one revolution at uniform shaft angle (for ripple plots and the FFT).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RevolutionTrace {
    /// Shaft angle within the revolution [rad].
    pub angle: Vec<f64>,
    pub time: Vec<f64>,
    /// Delivery and suction flows averaged over the sample interval that ends at this
    /// sample [m3/s]: delivered (sucked) volume over the interval / its duration, from the
    /// quadrature states. Unlike the orifice flows at an instant, this does not amplify the
    /// error of the chamber pressures (see [`StepOutputs::delivery_flow`]). The first
    /// sample of a run, which has no interval behind it, holds the instantaneous flow.
    pub delivery_flow: Vec<f64>,
    pub suction_flow: Vec<f64>,
    pub torque: Vec<f64>,
    /// Pressure of chamber G0 [Pa].
    pub chamber_pressure: Vec<f64>,
    /// Pressure of chamber N0 [Pa].
    #[serde(default)]
    pub driven_chamber_pressure: Vec<f64>,
    /// Pressure at the outlet interface [Pa].
    pub outlet_pressure: Vec<f64>,
    /// Pressure part of the torque [N m].
    #[serde(default)]
    pub pressure_torque: Vec<f64>,
    /// Net radial force on G and on N (Eq. 67-68) [N].
    #[serde(default)]
    pub drive_force: Vec<[f64; 2]>,
    #[serde(default)]
    pub driven_force: Vec<[f64; 2]>,
    /// Net axial force on G and on N (Eq. 69) [N].
    #[serde(default)]
    pub axial_force: Vec<[f64; 2]>,
    /// Contact force along the line of action (Eq. 63) [N].
    #[serde(default)]
    pub contact_force: Vec<f64>,
    /// Bearing and teeth-contact friction parts of the torque [N m].
    #[serde(default)]
    pub bearing_friction_torque: Vec<f64>,
    #[serde(default)]
    pub mesh_friction_torque: Vec<f64>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
struct RevolutionTracker {
    index: u64,
    completed: u64,
    start_time: f64,
    start_quadratures: [f64; 5],
    /// Anchor of the mass balance: quadratures and stored mass at an accepted step (never
    /// an interpolated point: dense output does not conserve the nonlinear stored mass).
    balance_quadratures: [f64; 5],
    balance_stored_mass: f64,
    max_p: f64,
    min_p: f64,
    next_sample: u64,
    samples_per_rev: u64,
    trace: RevolutionTrace,
    /// The last two uniform-angle samples (older first): the windows of the sample-averaged
    /// port flows (see [`StepOutputs::delivery_flow`]).
    #[serde(default)]
    recent: [Option<FlowSample>; 2],
    #[serde(default)]
    release: crate::hydraulics::release::ReleaseTracker,
}

/// Time, shaft angle and the delivered and sucked volumes (quadrature states) at one
/// uniform-angle sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct FlowSample {
    t: f64,
    phi: f64,
    volumes: [f64; 2],
}

/// A saved model state (in memory, exact).
#[derive(Clone)]
pub struct PumpState {
    checkpoint: Checkpoint,
    rest: Bookkeeping,
}

/// Everything of a saved state besides the solver's: the same for the in-memory and the
/// serialized forms.
#[derive(Clone, Serialize, Deserialize)]
struct Bookkeeping {
    ramp: InputRamp,
    tlm: Option<OutletTlm>,
    tracker: RevolutionTracker,
    last: Option<RevolutionStats>,
    last_trace: RevolutionTrace,
    outputs: StepOutputs,
    step_start: [f64; 2],
    #[serde(default)]
    centre_offsets: [[f64; 2]; 2],
}

#[derive(Serialize, Deserialize)]
struct PortablePumpState {
    version: u32,
    nstates: usize,
    solver: PortableState,
    rest: Bookkeeping,
}

/// The pump model.
pub struct PumpModel {
    shared: Arc<Mutex<Shared>>,
    network: Arc<Network>,
    integrator: StiffIntegrator,
    parameters: ModelParameters,
    tracker: RevolutionTracker,
    last: Option<RevolutionStats>,
    last_trace: RevolutionTrace,
    outputs: StepOutputs,
    /// Delivered and suction volume at the start of the current step.
    step_start: [f64; 2],
    y: Vec<f64>,
    dy: Vec<f64>,
    /// Index of the first quadrature in the state vector.
    q0: usize,
    loads: LoadModel,
    bearings: Bearings,
    /// Whether the centres follow the mean loads with a lag: with
    /// [`MicromotionMode::Converged`], except inside [`PumpModel::converge_micromotion`].
    follow_loads: bool,
    /// Debug record of the accepted internal steps, (shaft angle at the start, step size),
    /// when switched on by [`PumpModel::record_steps`].
    step_log: Option<Vec<(f64, f64)>>,
}

fn lock(shared: &Mutex<Shared>) -> std::sync::MutexGuard<'_, Shared> {
    // A panic inside the RHS poisons the lock; the data are plain numbers, still usable.
    shared.lock().unwrap_or_else(|e| e.into_inner())
}

impl PumpModel {
    /// Build the model on tables already built (e.g. shared by the runs of a map).
    pub fn with_tables(
        pump: &PumpDefinition,
        tables: Arc<SurfaceTables>,
        parameters: ModelParameters,
        inputs: Inputs,
    ) -> Result<Self, ModelError> {
        parameters.validate()?;
        inputs.validate()?;
        let parameters_micromotion = parameters.micromotion;
        let network = Arc::new(Network::new(pump, tables));
        let bearings = Bearings::from_pump(pump)?;
        let loads = LoadModel::new(&network).with_losses(ShaftLosses {
            bearings: bearings.clone(),
            mesh: MeshFriction::new(pump)?,
        });
        let n = network.chambers();
        let tlm = match parameters.outlet_coupling {
            OutletCoupling::Pressure => None,
            OutletCoupling::TransmissionLine => Some(OutletTlm {
                volume: pump.ports.outlet_volume_cm3 * 1e-6,
                c: inputs.p_outlet,
                // Until the line supplies it: the impedance of a 10 mm bore of oil.
                zc: 1.4e10,
            }),
        };
        let q0 = 1 + n + usize::from(tlm.is_some());
        let nstates = q0 + 5;
        let mut y0 = vec![0.0; nstates];
        Self::initial_pressures(&network, &inputs, &mut y0[1..1 + n]);
        let (mut volume, mut dvolume) = (vec![0.0; n], vec![0.0; n]);
        network.volumes(0.0, &mut volume, &mut dvolume);
        let p0: Vec<f64> = y0[1..1 + n].to_vec();
        for c in 0..n {
            y0[1 + c] = network.fluid.density(p0[c]).rho * volume[c];
        }
        if let Some(t) = &tlm {
            y0[1 + n] = network.fluid.density(inputs.p_outlet).rho * t.volume;
        }
        let v_max = network
            .tables
            .drive
            .volume
            .max()
            .max(network.tables.driven.volume.max());
        let rho_in = network.fluid.density(inputs.p_inlet).rho;
        let m_cap = rho_in * v_max.max(1e-12);
        let shared = Arc::new(Mutex::new(Shared {
            network: network.clone(),
            ramp: InputRamp::held(0.0, inputs),
            scratch: network.scratch(),
            linearised_at: None,
            flows: FlowSummary::default(),
            pressure: vec![0.0; n],
            tlm,
            boundary: BoundaryRates::default(),
            dy_buffer: Vec::new(),
            output_scratch: network.scratch(),
            volumes_phi: None,
            output_volumes_phi: None,
        }));
        let (s1, s2) = (shared.clone(), shared.clone());
        let rhs: RhsFn = Box::new(move |y, t, dy| lock(&s1).evaluate(y, t, dy));
        let jvp: JvpFn = Box::new(move |y, t, v, out| lock(&s2).jvp(y, t, v, out));
        // Absolute tolerances only (see the module docs, "Tolerances").
        let mut atol = vec![parameters.rtol * m_cap; nstates];
        atol[0] = 1e-9;
        if let Some(t) = &tlm {
            atol[1 + n] = parameters.rtol * rho_in * t.volume;
        }
        let displacement = network.tables.displacement_m3;
        let rho = network.fluid.rho_0;
        for (i, a) in atol.iter_mut().enumerate().skip(q0) {
            // Quadratures: errors bounded relative to one revolution's throughput.
            let scale = if i < q0 + 2 {
                displacement
            } else {
                rho * displacement
            };
            *a = parameters.rtol * scale;
        }
        let settings = SolverSettings {
            rtol: 0.0,
            atol,
            initial_step: 1e-7,
        };
        let integrator = StiffIntegrator::new(rhs, jvp, y0.clone(), 0.0, &settings)?;
        let samples_per_rev = network.tables.samples() as u64;
        let stored: f64 = y0[1..q0].iter().sum();
        let mut model = Self {
            shared,
            network,
            integrator,
            parameters,
            tracker: RevolutionTracker {
                index: 0,
                completed: 0,
                start_time: 0.0,
                start_quadratures: [0.0; 5],
                balance_quadratures: [0.0; 5],
                balance_stored_mass: stored,
                max_p: f64::NEG_INFINITY,
                min_p: f64::INFINITY,
                next_sample: 0,
                samples_per_rev,
                trace: RevolutionTrace::default(),
                recent: [None; 2],
                release: Default::default(),
            },
            last: None,
            last_trace: RevolutionTrace::default(),
            outputs: StepOutputs::default(),
            step_start: [0.0; 2],
            y: y0,
            dy: vec![0.0; nstates],
            q0,
            loads,
            bearings,
            follow_loads: parameters_micromotion == MicromotionMode::Converged,
            step_log: None,
        };
        model.outputs = model.instantaneous_outputs();
        Ok(model)
    }

    /// Chambers open to the outlet start at the outlet pressure, the others at the inlet's.
    fn initial_pressures(network: &Network, inputs: &Inputs, p: &mut [f64]) {
        let t = &network.tables;
        let z = network.teeth;
        for (offset, ch) in [(0, &t.drive), (z, &t.driven)] {
            for k in 0..z {
                let phase = t.chamber_phase(0.0, k);
                let out = ch.outlet.area.linear(t.dphi, phase);
                let inl = ch.inlet.area.linear(t.dphi, phase);
                p[offset + k] = if out > inl {
                    inputs.p_outlet
                } else {
                    inputs.p_inlet
                };
            }
        }
    }

    pub fn network(&self) -> &Network {
        &self.network
    }

    pub fn tables(&self) -> &SurfaceTables {
        &self.network.tables
    }

    pub fn parameters(&self) -> &ModelParameters {
        &self.parameters
    }

    /// Displacement from the tables [m3/rev].
    pub fn displacement(&self) -> f64 {
        self.network.tables.displacement_m3
    }

    pub fn time(&self) -> f64 {
        self.integrator.time()
    }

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
    /// wave variable c [Pa] and the characteristic impedance Zc [Pa s/m3] of the line at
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

    /// Chamber pressures [Pa]: G0..G(z-1), N0..N(z-1).
    pub fn chamber_pressures(&self) -> Vec<f64> {
        self.pressures_of(&self.y)
    }

    /// Chamber pressures [Pa] of a state vector: p = rho^-1(m / V(phi)).
    fn pressures_of(&self, y: &[f64]) -> Vec<f64> {
        let n = self.network.chambers();
        let (mut volume, mut dvolume) = (vec![0.0; n], vec![0.0; n]);
        self.network.volumes(y[0], &mut volume, &mut dvolume);
        (0..n)
            .map(|c| self.network.pressure_at_density(y[1 + c] / volume[c]).0)
            .collect()
    }

    /// Outputs at the end of the last step.
    pub fn outputs(&self) -> &StepOutputs {
        &self.outputs
    }

    /// The last completed revolution, if any.
    pub fn last_revolution(&self) -> Option<&RevolutionStats> {
        self.last.as_ref()
    }

    /// Uniform-angle samples of the last completed revolution.
    pub fn last_revolution_trace(&self) -> &RevolutionTrace {
        &self.last_trace
    }

    pub fn statistics(&self) -> SolverStatistics {
        self.integrator.statistics()
    }

    /// Debug option: record every accepted internal step as (driving-shaft angle at its
    /// start [rad], step size [s]) from now on (`on = false` stops and clears the record).
    /// For the step-size histograms of the simulate bench; not part of a saved state.
    pub fn record_steps(&mut self, on: bool) {
        self.step_log = on.then(Vec::new);
    }

    /// The steps recorded since [`PumpModel::record_steps`] was switched on.
    pub fn step_log(&self) -> &[(f64, f64)] {
        self.step_log.as_deref().unwrap_or(&[])
    }

    /// Flows and torque of the state `y` at time `t`.
    fn point_outputs(&self, y: &[f64], t: f64, dy: &mut [f64]) -> PointOutputs {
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

    /// Loads, chamber pressures and outlet-interface pressure of the state `y` at time `t`
    /// for a uniform-angle sample: the pressures alone decide them, so the connection
    /// flows of a full evaluation (two thirds of its cost) are not computed.
    fn sample_loads(&self, y: &[f64], t: f64) -> (PumpLoads, Vec<f64>, f64) {
        let (inputs, p_outlet, p) = {
            let mut guard = lock(&self.shared);
            let s = &mut *guard;
            // In the output scratch, as in point_outputs.
            s.swap_scratch();
            let p_outlet = s.pressures(y, t);
            let result = (s.ramp.at(t), p_outlet, s.pressure.clone());
            s.swap_scratch();
            result
        };
        let mut op = inputs.operating();
        op.p_outlet = p_outlet;
        let loads = self.loads.evaluate(&self.network, y[0], &p, &op);
        (loads, p, p_outlet)
    }

    fn instantaneous_outputs(&mut self) -> StepOutputs {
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
    fn windowed_flows(&self, t: f64, y: &[f64]) -> Option<[f64; 2]> {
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

    /// Integrate to `t_end`. On error the model stays at the last accepted internal step
    /// (its time is the last successful time) and the error carries the failure time.
    pub fn step_to(&mut self, t_end: f64) -> Result<&StepOutputs, ModelError> {
        let t_start = self.time();
        if !t_end.is_finite() || t_end < t_start {
            return Err(SolverError::BackwardStep {
                time: t_start,
                target: t_end,
            }
            .into());
        }
        self.integrator.solution_into(&mut self.y);
        let q0 = self.q0;
        self.step_start = [self.y[q0], self.y[q0 + 1]];
        let completed_before = self.tracker.completed;
        let mut prev_t = t_start;
        let mut prev_phi = self.y[0];
        // No input may make a call hang (issue 15): a run whose internal steps stop
        // advancing the time is refused within a bounded amount of work.
        let mut window = (0u32, t_start);
        loop {
            let (t, reached) = self.integrator.step_towards(t_end)?;
            window.0 += 1;
            if window.0 == STALL_WINDOW_STEPS {
                if t - window.1 < STALL_WINDOW_STEPS as f64 * STALL_MEAN_STEP {
                    return Err(SolverError::StepFailed {
                        time: t,
                        reason: format!(
                            "the integration makes no progress: {STALL_WINDOW_STEPS} internal \
                             steps advanced the time by only {:.3e} s",
                            t - window.1
                        ),
                    }
                    .into());
                }
                window = (0, t);
            }
            if t > prev_t {
                self.integrator.solution_into(&mut self.y);
                self.after_step(prev_t, prev_phi, t)?;
                prev_t = t;
                prev_phi = self.y[0];
            }
            if reached {
                break;
            }
        }
        self.integrator.solution_into(&mut self.y);
        if self.follow_loads && self.tracker.completed > completed_before {
            // Converged micromotion in a running co-simulation: the centres follow the last
            // revolution's target with a first-order lag of one revolution (time constant =
            // that revolution's duration), updated at this communication point.
            if let (Some(target), Some(rev)) = (self.target_offsets()?, self.last.as_ref()) {
                let revs = (self.tracker.completed - completed_before) as f64;
                let next = lagged(
                    self.network.centre_offsets,
                    target,
                    revs * rev.duration,
                    rev.duration,
                );
                self.set_centre_offsets(next)?;
            }
        }
        let mut out = self.instantaneous_outputs();
        let h = self.time() - t_start;
        if h > 0.0 {
            out.delivery_flow_avg = (self.y[q0] - self.step_start[0]) / h;
            out.suction_flow_avg = (self.y[q0 + 1] - self.step_start[1]) / h;
        }
        let finite = [
            out.delivery_flow,
            out.suction_flow,
            out.delivery_flow_avg,
            out.torque,
        ]
        .iter()
        .all(|v| v.is_finite())
            && self.y.iter().all(|v| v.is_finite());
        if !finite {
            return Err(SolverError::NonFinite { time: self.time() }.into());
        }
        self.outputs = out;
        Ok(&self.outputs)
    }

    /// Bookkeeping after an accepted internal step from (t0, phi0) to t (state in self.y):
    /// pressure extremes, uniform-angle samples, completed revolutions.
    fn after_step(&mut self, t0: f64, phi0: f64, t1: f64) -> Result<(), ModelError> {
        let phi1 = self.y[0];
        if let Some(log) = self.step_log.as_mut() {
            log.push((phi0, t1 - t0));
        }
        let dphi_sample = TAU / self.tracker.samples_per_rev as f64;
        let mut buf = vec![0.0; self.y.len()];
        let mut dbuf = vec![0.0; self.y.len()];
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
            self.integrator.interpolate_into(ts, &mut buf)?;
            let err = buf[0] - phi_s;
            let omega = self.inputs_at(ts).omega;
            if omega > 0.0 && err.abs() > 1e-12 {
                ts = (ts - err / omega).clamp(t0, t1);
                self.integrator.interpolate_into(ts, &mut buf)?;
            }
            if k == 0 && rev > 0 {
                self.complete_revolution(ts, &buf);
                completed = true;
            }
            let q0 = self.q0;
            let sample = FlowSample {
                t: ts,
                phi: buf[0],
                volumes: [buf[q0], buf[q0 + 1]],
            };
            let (loads, pressures, p_outlet, [delivery, suction]) = match self.tracker.recent[1] {
                Some(prev) if ts > prev.t => {
                    let (loads, pressures, p_outlet) = self.sample_loads(&buf, ts);
                    let flows =
                        [0, 1].map(|i| (sample.volumes[i] - prev.volumes[i]) / (ts - prev.t));
                    (loads, pressures, p_outlet, flows)
                }
                _ => {
                    // No window behind this sample: the flows at the instant.
                    let point = self.point_outputs(&buf, ts, &mut dbuf);
                    let b = point.boundary;
                    (
                        point.loads,
                        point.pressures,
                        b.p_outlet,
                        [b.delivery, b.suction],
                    )
                }
            };
            self.tracker.recent = [self.tracker.recent[1], Some(sample)];
            let tr = &mut self.tracker.trace;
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
            self.tracker
                .release
                .observe(&self.network.fluid, &pressures);
            for p in pressures {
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

    /// Mass balance from the previous anchor to the present accepted step:
    /// (m_in - m_out - m_drain - change of stored mass) / m_out.
    fn close_mass_balance(&mut self) {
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

    fn inputs_at(&self, t: f64) -> Inputs {
        lock(&self.shared).ramp.at(t)
    }

    /// Close the revolution that ends at time `t` with state `y`.
    fn complete_revolution(&mut self, t: f64, y: &[f64]) {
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
    fn revolution_loads(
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

    /// Revolutions completed since the start.
    pub fn completed_revolutions(&self) -> u64 {
        self.tracker.completed
    }

    /// Present gear-centre offsets from the bore centres [m] (G, N).
    pub fn centre_offsets(&self) -> [[f64; 2]; 2] {
        self.network.centre_offsets
    }

    /// Gear loads at the end of the last step (instantaneous).
    pub fn loads(&self) -> &PumpLoads {
        &self.outputs.loads
    }

    /// Constants of the load evaluation (base radius, line of action, helix).
    pub fn load_model(&self) -> &LoadModel {
        &self.loads
    }

    /// Install new gear-centre offsets in the network (no restart).
    fn install_offsets(&mut self, offsets: [[f64; 2]; 2]) {
        if offsets == self.network.centre_offsets {
            return;
        }
        let mut network = (*self.network).clone();
        network.centre_offsets = offsets;
        self.network = Arc::new(network);
        let mut s = lock(&self.shared);
        s.network = self.network.clone();
        s.linearised_at = None;
        s.volumes_phi = None;
        s.output_volumes_phi = None;
    }

    /// Displace the gear centres from their bore centres by `offsets` [m] (G, N), which
    /// changes the local tip gaps from now on. Offsets beyond the bearings' radial clearance
    /// are refused. A change is a discontinuity of the right-hand side: the integrator is
    /// restarted from the current state.
    pub fn set_centre_offsets(&mut self, offsets: [[f64; 2]; 2]) -> Result<(), ModelError> {
        let c = self.bearings.bearing.radial_clearance;
        for e in offsets.iter() {
            let r = e[0].hypot(e[1]);
            if !(r.is_finite() && r <= c) {
                return Err(ModelError::InvalidParameter {
                    name: "centre_offsets",
                    value: r,
                    allowed: "gear-centre offset within the bearings' radial clearance",
                });
            }
        }
        if offsets == self.network.centre_offsets {
            return Ok(());
        }
        self.install_offsets(offsets);
        let t = self.time();
        self.integrator.solution_into(&mut self.y);
        lock(&self.shared).evaluate(&self.y, t, &mut self.dy);
        self.integrator.restart(&self.y, &self.dy)?;
        Ok(())
    }

    /// Target offsets of the last completed revolution: the journal centres under its mean
    /// loads, or an error when a bearing cannot carry its load.
    fn target_offsets(&self) -> Result<Option<[[f64; 2]; 2]>, ModelError> {
        let Some(rev) = self.last.as_ref() else {
            return Ok(None);
        };
        let omega = TAU / rev.duration;
        let viscosity = self.network.fluid.viscosity(self.network.drain_pressure);
        let centre = |gear, name, force| {
            self.bearings
                .operating_point(gear, force, omega, viscosity)
                .map(|b| b.centre)
                .map_err(|source| ModelError::GearBearing { gear: name, source })
        };
        Ok(Some([
            centre(crate::geometry::Gear::Drive, "G", rev.loads.drive.force)?,
            centre(crate::geometry::Gear::Driven, "N", rev.loads.driven.force)?,
        ]))
    }

    /// The micromotion loop (thesis Figure 8): run to periodic steady state, place the gear
    /// centres at the journal centres under the revolution-averaged loads, and repeat until
    /// the centres move less than 0.1 um ([`CENTRE_TOLERANCE`]) or [`MAX_ITERATIONS`]
    /// updates were made. Afterwards, with [`MicromotionMode::Converged`], the centres follow
    /// the mean loads of each revolution with a lag of one revolution (see [`PumpModel::step_to`]).
    pub fn converge_micromotion(
        &mut self,
        max_revolutions: u64,
        tolerance: f64,
    ) -> Result<MicromotionReport, ModelError> {
        self.follow_loads = false;
        let mut iterations = 0;
        let (last_move, converged) = loop {
            self.run_to_periodic_steady_state(max_revolutions, tolerance)?;
            let target = self
                .target_offsets()?
                .ok_or(ModelError::State("no revolution was completed".into()))?;
            let moved = largest_move(&target, &self.network.centre_offsets);
            if moved < CENTRE_TOLERANCE {
                break (moved, true);
            }
            if iterations == MAX_ITERATIONS {
                break (moved, false);
            }
            self.set_centre_offsets(target)?;
            iterations += 1;
        };
        self.follow_loads = self.parameters.micromotion == MicromotionMode::Converged;
        Ok(MicromotionReport {
            iterations,
            converged,
            last_move,
            centre_offsets: self.network.centre_offsets,
        })
    }

    /// The micromotion loop for a co-simulation's initialisation: converge at the present
    /// inputs (as [`PumpModel::converge_micromotion`], on a saved copy of the state), then go
    /// back to the present time and state with the converged gear centres installed. The
    /// model's time does not advance; the loop costs its revolutions in wall time.
    pub fn initialise_micromotion(
        &mut self,
        max_revolutions: u64,
        tolerance: f64,
    ) -> Result<MicromotionReport, ModelError> {
        let saved = self.save_state();
        let result = self.converge_micromotion(max_revolutions, tolerance);
        self.restore_state(&saved)?;
        let report = result?;
        self.set_centre_offsets(report.centre_offsets)?;
        self.follow_loads = self.parameters.micromotion == MicromotionMode::Converged;
        Ok(report)
    }

    /// The model's part of a saved state (the solver's is taken apart).
    fn bookkeeping(&self) -> Bookkeeping {
        // One lock for both: a guard lives to the end of its statement, and the mutex is not
        // re-entrant.
        let (ramp, tlm) = {
            let s = lock(&self.shared);
            (s.ramp, s.tlm)
        };
        Bookkeeping {
            ramp,
            tlm,
            tracker: self.tracker.clone(),
            last: self.last.clone(),
            last_trace: self.last_trace.clone(),
            outputs: self.outputs,
            step_start: self.step_start,
            centre_offsets: self.network.centre_offsets,
        }
    }

    /// Install the model's part of a saved state, after the solver's has been restored.
    fn install(&mut self, rest: Bookkeeping) {
        self.install_offsets(rest.centre_offsets);
        {
            let mut s = lock(&self.shared);
            s.ramp = rest.ramp;
            s.tlm = rest.tlm;
            s.linearised_at = None;
        }
        self.tracker = rest.tracker;
        self.last = rest.last;
        self.last_trace = rest.last_trace;
        self.outputs = rest.outputs;
        self.step_start = rest.step_start;
        self.integrator.solution_into(&mut self.y);
    }

    /// Save the whole state in memory; restoring it reproduces the continuation bit for bit.
    pub fn save_state(&mut self) -> PumpState {
        let rest = self.bookkeeping();
        PumpState {
            checkpoint: self.integrator.checkpoint(),
            rest,
        }
    }

    /// Restore a state saved from this model.
    pub fn restore_state(&mut self, state: &PumpState) -> Result<(), ModelError> {
        self.integrator.restore(&state.checkpoint)?;
        self.install(state.rest.clone());
        Ok(())
    }

    /// Serialize the state to bytes (JSON). The live solver is restarted from the same point
    /// so that this run and one restored from the bytes continue identically.
    pub fn serialize_state(&mut self) -> Vec<u8> {
        let solver = self.integrator.make_portable();
        lock(&self.shared).linearised_at = None;
        let portable = PortablePumpState {
            version: 1,
            nstates: self.integrator.nstates(),
            solver,
            rest: self.bookkeeping(),
        };
        serde_json::to_vec(&portable).expect("the model state always serialises")
    }

    /// Restore a state serialized by [`PumpModel::serialize_state`] of a model of the same pump.
    pub fn deserialize_state(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        let portable: PortablePumpState =
            serde_json::from_slice(bytes).map_err(|e| ModelError::State(e.to_string()))?;
        if portable.version != 1 || portable.nstates != self.integrator.nstates() {
            return Err(ModelError::State(format!(
                "state of version {} with {} states does not fit this model ({} states)",
                portable.version,
                portable.nstates,
                self.integrator.nstates()
            )));
        }
        self.check_portable(&portable).map_err(ModelError::State)?;
        self.integrator.restore_portable(&portable.solver)?;
        self.install(portable.rest);
        Ok(())
    }

    /// Plausibility of a deserialized state (issue 15): a corrupted or forged state is
    /// refused instead of integrated. An absurd shaft angle or sample count made the
    /// uniform-angle sample loop of `after_step` spin; negative masses stepped to negative
    /// flows; offsets beyond the bearing clearance put the gears through the housing.
    fn check_portable(&self, p: &PortablePumpState) -> Result<(), String> {
        let s = &p.solver;
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        let sound = finite(&s.y) && finite(&s.dy) && s.t.is_finite() && s.t >= 0.0;
        if !(sound && s.h.is_finite() && s.h > 0.0) {
            return Err("non-finite solution, negative time or a step size that is not > 0".into());
        }
        if s.y.len() != self.y.len() {
            return Err(format!(
                "{} states, the model has {}",
                s.y.len(),
                self.y.len()
            ));
        }
        if let Some(m) = s.y[1..self.q0].iter().find(|&&m| m <= 0.0) {
            return Err(format!("a chamber or port mass is {m} kg (must be > 0)"));
        }
        let tr = &p.rest.tracker;
        let revolutions = s.y[0] / TAU;
        if !(0.0..1e9).contains(&revolutions) || (tr.index as f64 - revolutions).abs() > 1.0 {
            return Err(format!(
                "shaft angle of {revolutions} revolutions with revolution counter {} (need 0 <= angle < 1e9 revolutions, matching)",
                tr.index
            ));
        }
        if tr.samples_per_rev != self.tracker.samples_per_rev
            || tr.next_sample > tr.samples_per_rev
            || tr.completed > tr.index
            || tr.trace.time.len() as u64 > tr.samples_per_rev + 1
            || !(tr.start_time.is_finite() && tr.start_time <= s.t)
        {
            return Err(format!(
                "revolution tracker of {} samples per revolution at sample {}, {} revolutions completed of {} (this pump: {} samples per revolution)",
                tr.samples_per_rev,
                tr.next_sample,
                tr.completed,
                tr.index,
                self.tracker.samples_per_rev
            ));
        }
        let c = self.bearings.bearing.radial_clearance;
        for e in p.rest.centre_offsets {
            let r = e[0].hypot(e[1]);
            if r.is_nan() || r > c {
                return Err(format!(
                    "gear-centre offset ({}, {}) m beyond the bearings' radial clearance {c} m",
                    e[0], e[1]
                ));
            }
        }
        let r = &p.rest.ramp;
        if !(r.t0.is_finite() && r.t1.is_finite()) {
            return Err("non-finite input ramp times".into());
        }
        r.start.validate().map_err(|e| e.to_string())?;
        r.end.validate().map_err(|e| e.to_string())?;
        if let Some(t) = &p.rest.tlm {
            let sound = t.volume.is_finite() && t.c.is_finite() && t.zc.is_finite();
            if !(sound && t.volume > 0.0 && t.zc > 0.0) {
                return Err("outlet port of the transmission-line coupling out of range".into());
            }
        }
        Ok(())
    }

    /// Run whole revolutions until the mean delivery flow of two consecutive revolutions
    /// differs by less than `tolerance` (relative), or `max_revolutions` are done.
    pub fn run_to_periodic_steady_state(
        &mut self,
        max_revolutions: u64,
        tolerance: f64,
    ) -> Result<SteadyState, ModelError> {
        self.run_to_periodic_steady_state_with(max_revolutions, tolerance, |_, _| {})
    }

    /// [`PumpModel::run_to_periodic_steady_state`], calling `on_revolution(done, mean
    /// delivery flow)` after each completed revolution (progress of the CLI).
    pub fn run_to_periodic_steady_state_with(
        &mut self,
        max_revolutions: u64,
        tolerance: f64,
        mut on_revolution: impl FnMut(u64, f64),
    ) -> Result<SteadyState, ModelError> {
        let omega = self.inputs().omega;
        if omega <= 0.0 {
            return Err(ModelError::InvalidInput {
                name: "shaft.w",
                value: omega,
                allowed: "a periodic steady state needs a positive shaft speed",
            });
        }
        let period = TAU / omega;
        let mut previous: Option<f64> = None;
        let mut converged = false;
        let start_rev = self.tracker.completed;
        while self.tracker.completed - start_rev < max_revolutions {
            let target_rev = self.tracker.completed + 1;
            while self.tracker.completed < target_rev {
                let t = self.time() + period / 8.0;
                self.step_to(t)?;
            }
            let q = self
                .last
                .as_ref()
                .map(|r| r.mean_delivery_flow)
                .unwrap_or(0.0);
            on_revolution(self.tracker.completed - start_rev, q);
            if let Some(prev) = previous {
                if ((q - prev) / q).abs() < tolerance {
                    converged = true;
                    break;
                }
            }
            previous = Some(q);
        }
        Ok(SteadyState {
            revolutions: self.tracker.completed - start_rev,
            converged,
        })
    }
}

/// How a run to periodic steady state ended.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SteadyState {
    pub revolutions: u64,
    pub converged: bool,
}
