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
//! one (a tolerance relative to each chamber's own mass holds those to about a fifth of it,
//! and they then limit two thirds of the steps: about 4420 steps per revolution instead of
//! 2970). The quadratures may err by rtol x the displacement (volume) or its mass. A
//! relative mass error e of a full chamber is a pressure error of e beta_eff (about 1.3 kPa
//! at 200 bar for rtol 1e-6). The instantaneous orifice flow of a chamber wide open to a
//! port amplifies that error (several L/min per kPa), so the reported port flows are
//! sample-window averages of the delivered and sucked volumes (quadrature states; see
//! [`StepOutputs::delivery_flow`] and [`RevolutionTrace::delivery_flow`]), which stay
//! within the tolerance.
//!
//! The default rtol 1e-6 is what meets the accuracy of `tests/accuracy.rs` (reference pump
//! at 1500 rev/min, 200 bar, against rtol 1e-9 and table step 0.125 deg taken over the
//! default's 0.25 deg sample windows): mean flow within 2e-5, peak chamber pressure 0.6 %,
//! flow non-uniformity 0.8 % (bound 2 %: the extremes of the sampled flow are the most
//! sensitive figure), sampled delivery flow 0.05 % RMS of the mean flow, at 2900-3000 steps
//! per revolution (7800 at rtol 1e-7). At rtol 1e-5 single sampled flows are off by
//! 1 L/min and the non-uniformity by 30 %.
//!
//! Why masses as states: with pressure states (absolute tolerance 10 Pa) the mass balance
//! errs by 1e-3 per revolution in air-laden (soft) chambers, with log-pressure states by
//! 8e-6; on masses the balance is a linear invariant of the equations, which BDF keeps to
//! round-off.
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
//!
//! Files: `inputs` (parameters, inputs and their ramps), `rhs` (the right-hand side and
//! its Jacobian-vector product, with their scratch), `outputs` (outputs at a state and at
//! the end of a step), `step` (stepping, stall guard, periodic steady state),
//! `revolution` (uniform-angle samples and the per-revolution bookkeeping), `state`
//! (save, restore, serialize), `micromotion` (the gear-centre iteration); the outlet's
//! transmission-line port equation is `hydraulics::outlet_tlm`.

mod inputs;
mod micromotion;
mod outputs;
mod revolution;
mod rhs;
mod state;
mod step;

pub use crate::hydraulics::outlet_tlm::OutletTlm;
pub use inputs::{
    Inputs, ModelParameters, OutletCoupling, MAX_SHAFT_SPEED, PORT_PRESSURE_RANGE,
    TEMPERATURE_RANGE_K, ZERO_CELSIUS,
};
pub use outputs::StepOutputs;
pub use revolution::{GearMeanLoads, RevolutionLoads, RevolutionStats, RevolutionTrace};
pub use state::PumpState;
pub use step::{SteadyState, STALL_MEAN_STEP, STALL_WINDOW_STEPS};

// What the layers above (the FMI layer) use from below the model: they import `model`
// and `variables` only.
pub use crate::config::{clip_text, number, PumpDefinition};
pub use crate::error::GeometryError;
pub use crate::geometry::{surface_tables, SurfaceTables};
pub use crate::mechanics::micromotion::{MicromotionMode, MicromotionReport, BEARINGS_PER_GEAR};
pub use crate::solver::SolverStatistics;

use crate::hydraulics::{FlowSummary, Network};
use crate::mechanics::bearing::BearingError;
use crate::mechanics::loads::{LoadModel, PumpLoads, ShaftLosses};
use crate::mechanics::mesh_friction::MeshFriction;
use crate::mechanics::micromotion::Bearings;
use crate::solver::{JvpFn, RhsFn, SolverError, SolverSettings, StiffIntegrator};
use inputs::{InputRamp, TemperatureRamp};
use revolution::RevolutionTracker;
use rhs::{lock, BoundaryRates, Shared};
use std::sync::{Arc, Mutex};
use thiserror::Error;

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
    /// Scratch of the uniform-angle samples (`after_step`). No part of the model's state.
    sample_scratch: revolution::SampleScratch,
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
                volume: pump.ports.si().outlet_volume,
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
            temperature: TemperatureRamp::held(0.0, network.fluid.temperature),
            thermal_ends: None,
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
            sample_scratch: Default::default(),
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
    pub(super) fn initial_pressures(network: &Network, inputs: &Inputs, p: &mut [f64]) {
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

    /// Displacement from the tables [m3/rev]: what the chambers carry, the volumetric
    /// efficiency's reference.
    pub fn displacement(&self) -> f64 {
        self.network.tables.displacement_m3
    }

    /// Nominal displacement of the single-flank formula [m3/rev], the figure a catalogue
    /// quotes; smaller than [`Self::displacement`] in dual-flank contact.
    pub fn displacement_nominal(&self) -> f64 {
        self.network
            .tables
            .summary
            .displacement_single_flank_formula_m3()
    }

    pub fn time(&self) -> f64 {
        self.integrator.time()
    }

    /// Chamber pressures \[Pa\]: G0..G(z-1), N0..N(z-1).
    pub fn chamber_pressures(&self) -> Vec<f64> {
        self.pressures_of(&self.y)
    }

    /// Chamber pressures [Pa] of a state vector: p = rho^-1(m / V(phi)).
    pub(super) fn pressures_of(&self, y: &[f64]) -> Vec<f64> {
        let n = self.network.chambers();
        let (mut volume, mut dvolume) = (vec![0.0; n], vec![0.0; n]);
        self.network.volumes(y[0], &mut volume, &mut dvolume);
        (0..n)
            .map(|c| self.network.pressure_at_density(y[1 + c] / volume[c]).0)
            .collect()
    }

    pub fn statistics(&self) -> SolverStatistics {
        self.integrator.statistics()
    }

    /// Debug option: record every accepted internal step as (driving-shaft angle at its
    /// start \[rad\], step size \[s\]) from now on (`on = false` stops and clears the record).
    /// For the step-size histograms of the simulate bench; not part of a saved state.
    pub fn record_steps(&mut self, on: bool) {
        self.step_log = on.then(Vec::new);
    }

    /// The steps recorded since [`PumpModel::record_steps`] was switched on.
    pub fn step_log(&self) -> &[(f64, f64)] {
        self.step_log.as_deref().unwrap_or(&[])
    }

    /// Gear loads at the end of the last step (instantaneous).
    pub fn loads(&self) -> &PumpLoads {
        &self.outputs.loads
    }
}
