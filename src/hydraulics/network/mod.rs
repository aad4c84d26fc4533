//! The control-volume network of the pump (thesis III.1, Figure 7).
//!
//! Nodes: one control volume per tooth space of each gear (chambers G_0..G_{z-1} and
//! N_0..N_{z-1}), and three boundaries at prescribed pressure: the inlet port, the outlet
//! port and the bearing drain. The port volumes are boundaries rather than states: with the
//! port pressure prescribed by the system around the pump (the FMU's inputs), a port volume
//! has no dynamics of its own. Relief grooves are cut from a port and sit at its pressure,
//! so a chamber-groove overlap is an orifice from the chamber to that port.
//!
//! Connections (each with two ends a -> b and a flow law):
//! - chamber-inlet and chamber-outlet openings, chamber-groove overlaps, chamber-chamber
//!   passages across the mesh: turbulent orifice, Eq. 2-5 (see `orifice`);
//! - tip leakage between neighbouring chambers of a gear across the tooth between them, Eq. 6;
//! - side leakage across the same tooth over both wear plates, Eq. 7;
//! - radial leakage of every chamber to the drain, Eq. 8.
//!
//! # Pressure equation
//!
//! Eq. 1 in mass-conservative form. The state of a chamber is its fluid mass m; with mass
//! flows mdot = rho_ab Q_ab (rho_ab the mean density of the two ends, as Eq. 2 prescribes),
//!
//!   dm/dt = sum mdot,   p = rho^-1(m / V(phi)),
//!
//! which is Eq. 1 in other variables: differentiating m = rho(p) V gives
//! dp/dt = beta_eff / V (sum mdot / rho - dV/dt) with beta_eff = rho / rho'. Written on the
//! masses, the total of stored mass and boundary throughputs is a linear invariant of the
//! equations, which BDF preserves exactly (to the Newton tolerance): the mass balance closes
//! to round-off whatever the time step, instead of to the integration error.

mod build;
mod describe;
mod flows;
mod jacobian;
mod scratch;
mod smooth;
mod volumes;

pub use describe::{ConnectionDescription, NetworkDescription, VolumeDescription};
pub use scratch::Scratch;
pub use smooth::SmoothTable;

use super::orifice::OrificeLaw;
use crate::fluid::Fluid;
use crate::geometry::{Gear, SurfaceTables};
use serde::Serialize;
use smooth::{SmoothOrifice, SmoothTip};
use std::sync::Arc;

/// An end of a connection.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Node {
    /// Chamber index c: 0..z are G_0..G_{z-1}, z..2z are N_0..N_{z-1}.
    Chamber(usize),
    Inlet,
    Outlet,
    Drain,
}

/// Which table an orifice connection reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum OrificeSource {
    Inlet(Gear),
    Outlet(Gear),
    Groove(Gear, usize),
    Mesh(usize),
}

/// The flow law of a connection.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Law {
    /// Eq. 2-5 with the area and hydraulic diameter tables of `source`.
    Orifice { source: OrificeSource },
    /// Eq. 6 across tooth `phase` of `gear` (a = the chamber ahead of the tooth).
    TipLeakage { gear: Gear },
    /// Eq. 7, constant conductance [m3/s/Pa].
    SideLeakage { conductance: f64 },
    /// Eq. 8, constant conductance [m3/s/Pa].
    RadialLeakage { conductance: f64 },
}

/// One connection: flow is positive from `a` to `b`. Its tables are read at the phase of
/// chamber index `phase` (phi - phase * pitch).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Connection {
    pub a: Node,
    pub b: Node,
    pub phase: usize,
    pub law: Law,
}

/// Boundary conditions and speed at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Operating {
    /// Inlet port pressure, absolute \[Pa\].
    pub p_inlet: f64,
    /// Outlet port pressure, absolute \[Pa\].
    pub p_outlet: f64,
    /// Driving-shaft speed [rad/s].
    pub omega: f64,
}

/// Flows through the boundaries and the leakage paths at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct FlowSummary {
    /// Mass flow from the chambers into the outlet port [kg/s].
    pub mass_to_outlet: f64,
    /// Mass flow from the inlet port into the chambers [kg/s].
    pub mass_from_inlet: f64,
    /// Mass flow from the chambers into the drain [kg/s].
    pub mass_to_drain: f64,
    /// Tip leakage, sum of |Q| over all teeth [m3/s].
    pub tip_leakage: f64,
    /// Side leakage, sum of |Q| over all teeth [m3/s].
    pub side_leakage: f64,
    /// Radial leakage to the drain, net [m3/s].
    pub radial_leakage: f64,
}

/// The network: its connections, the tables and the fluid.
#[derive(Debug, Clone)]
pub struct Network {
    pub tables: Arc<SurfaceTables>,
    pub fluid: Fluid,
    /// The tabulated inverse of the fluid's density law at its temperature (see `eos`,
    /// `eos_thermal`).
    pub eos: super::eos_thermal::ThermalEos,
    /// The viscosity at which the side and radial conductances were computed [Pa s] (the
    /// fluid's at the start temperature); they scale with mu_ref / mu.
    pub(super) mu_ref: f64,
    pub law: OrificeLaw,
    pub connections: Vec<Connection>,
    pub teeth: usize,
    pub drain_pressure: f64,
    pub lateral_gap: f64,
    pub shaft_radius: f64,
    /// Displacement of each gear's centre from its bore centre \[m\] (G, N), from the
    /// journal bearings (micromotion, thesis Eq. 85-86). It changes the local tip gaps.
    pub centre_offsets: [[f64; 2]; 2],
    /// Column stem of each groove in the tables' CSV files (`groove{i}_{plate}_{port}`).
    groove_labels: Vec<String>,
    /// The smoothed orifice tables, and for each connection the index of its table (orifices
    /// only).
    orifices: Arc<Vec<SmoothOrifice>>,
    /// The connections as the right-hand side reads them, in the order of `connections`.
    compiled: Vec<Compiled>,
    /// The smoothed tip tables of G and N.
    tips: Arc<[SmoothTip; 2]>,
    /// (cos, sin) of k pitches, k in 0..z, for the eccentric tip gaps.
    pitch_rotations: Vec<[f64; 2]>,
    /// For each sample interval of the shaft angle, the connections that can carry flow
    /// there, in connection order (see [`Network::flow_candidates`]).
    candidates: Arc<Vec<Vec<u32>>>,
    /// Of those, the orifices between a chamber and the inlet port.
    suction_candidates: Arc<Vec<Vec<u32>>>,
}

/// A connection laid out for the right-hand side: ends as indices into the extended node
/// arrays (chambers 0..2z, then inlet, outlet, drain), its table phase and its law.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Compiled {
    a: u32,
    b: u32,
    phase: u32,
    kind: Kind,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    /// Index of the smoothed orifice table.
    Orifice(u32),
    /// Tip leakage of gear 0 (G) or 1 (N).
    Tip(u32),
    Side(f64),
    Radial(f64),
}

impl Network {
    /// Number of chambers (2 z).
    pub fn chambers(&self) -> usize {
        2 * self.teeth
    }
}
