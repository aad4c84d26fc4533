//! The scratch space of the right-hand side: what one evaluation leaves for the next and
//! for the Jacobian, reused so that the right-hand side allocates nothing.
#![forbid(unsafe_code)]

use super::flows::{NodeState, OpenConnection};
use super::Network;
use crate::fluid::{AirVolume, DensityState, Fluid, ThermalSpan};

/// Scratch space reused by every evaluation (no allocation in the right-hand side).
#[derive(Debug, Clone)]
pub struct Scratch {
    pub(super) phi: f64,
    pub(super) loc: Vec<(usize, usize, f64)>,
    pub(super) volume: Vec<f64>,
    pub(super) dvolume: Vec<f64>,
    pub(super) rho: Vec<f64>,
    pub(super) drho: Vec<f64>,
    pub(super) net_mass: Vec<f64>,
    /// d(mdot)/d(p_a - p_b) of each connection, for the Jacobian.
    pub conductance: Vec<f64>,
    /// dp_i/dm_i = 1 / (rho'_i V_i).
    pub capacity_inv: Vec<f64>,
    /// Tip gaps of every tooth at `phi` (G's then N's), from [`Network::tip_gaps`].
    pub(super) tip_gap: Vec<f64>,
    /// The connections that can carry flow at `phi`, with their table values there, in
    /// connection order, and the candidates of `phi`'s interval that are closed there
    /// (from [`Network::open_connections`]); valid when `open_valid`.
    pub(super) open: Vec<OpenConnection>,
    pub(super) closed: Vec<u32>,
    pub(super) open_valid: bool,
    /// The connections with a non-zero conductance at the last evaluation: the
    /// Jacobian-vector products (n of them per Jacobian) visit only these (most orifices
    /// are closed at any angle).
    pub(super) active: Vec<u32>,
    /// The active connections at each extended node, in `active` order (CSR: those of
    /// node i are `incident[incident_start[i]..incident_start[i + 1]]`), built on the first
    /// Jacobian-vector product after an evaluation: the Jacobian is assembled from unit
    /// vectors, and a unit vector moves only the connections at its node.
    pub(super) incident_start: Vec<u32>,
    pub(super) incident: Vec<u32>,
    pub(super) incidence_built: bool,
    /// The extended nodes (chambers, then inlet, outlet, drain) at the last evaluation.
    pub(super) ext: Vec<NodeState>,
    /// Densities of the boundaries (inlet, outlet, drain) at the pressures and fluid
    /// temperatures they were last evaluated at: the boundary pressures change only with the
    /// inputs, and the density law costs a `powf`, an `exp` and a `ln_1p`; and the entrained
    /// air's part at that pressure (the `powf`), which does not change with the temperature
    /// (a warm-up moves the temperature at every evaluation); on a [`ThermalSpan`] the
    /// densities at its two ends.
    pub(super) boundary_density: [BoundaryDensity; 3],
    /// The boundary densities of the last [`Network::mass_rates`] (inlet, outlet, drain).
    pub(super) boundary_state: [DensityState; 3],
}

/// A memoised boundary density, see [`Scratch::boundary_density`].
#[derive(Debug, Clone, Copy)]
pub(crate) struct BoundaryDensity {
    /// (p, T) of `density`.
    key: [f64; 2],
    density: DensityState,
    /// p of `air`.
    air_at: f64,
    air: AirVolume,
    /// (p, T at both ends) of `ends`: the densities at the ends of a [`ThermalSpan`].
    ends_key: [f64; 3],
    ends: [DensityState; 2],
}

impl Default for BoundaryDensity {
    fn default() -> Self {
        Self {
            key: [f64::NAN; 2],
            density: DensityState {
                rho: f64::NAN,
                drho_dp: f64::NAN,
            },
            air_at: f64::NAN,
            air: AirVolume {
                volume: f64::NAN,
                derivative: f64::NAN,
            },
            ends_key: [f64::NAN; 3],
            ends: [DensityState {
                rho: f64::NAN,
                drho_dp: f64::NAN,
            }; 2],
        }
    }
}

impl Scratch {
    /// The density of boundary `slot` (0 inlet, 1 outlet, 2 drain) at the last
    /// [`Network::mass_rates`] in this scratch: [`Scratch::boundary_density`] at its
    /// boundary pressures, without asking again.
    #[inline]
    pub fn boundary_state(&self, slot: usize) -> DensityState {
        self.boundary_state[slot]
    }

    /// Forget the memoised boundary densities.
    pub fn forget_boundary_densities(&mut self) {
        self.boundary_density = Default::default();
    }

    /// Density of boundary `slot` (0 inlet, 1 outlet, 2 drain) at pressure `p`, memoised
    /// with the fluid's temperature. A warm-up moves the temperature at every evaluation,
    /// on a [`ThermalSpan`] over each step: there the densities at the span's two ends are
    /// memoised and the answer is read on the straight line between them, as the fluid's
    /// own rho_0 and beta_0 are (within 1e-12 of the law over the 3 mK of a step of a
    /// 30 K/s warm-up: the law's curvature in T is that of rho_0's thermal expansion).
    #[inline]
    pub fn boundary_density(&mut self, fluid: &Fluid, slot: usize, p: f64) -> DensityState {
        if let Some(span) = fluid.span() {
            return self.boundary_density_on_span(fluid, span, slot, p);
        }
        let b = &mut self.boundary_density[slot];
        let now = [p, fluid.temperature];
        if b.key != now {
            if b.air_at != p {
                b.air_at = p;
                b.air = fluid.air_volume(p);
            }
            b.key = now;
            b.density = fluid.density_with_air(p, b.air);
        }
        b.density
    }

    /// [`Scratch::boundary_density`] on a span.
    #[inline]
    fn boundary_density_on_span(
        &mut self,
        fluid: &Fluid,
        span: &ThermalSpan,
        slot: usize,
        p: f64,
    ) -> DensityState {
        let b = &mut self.boundary_density[slot];
        let [a, z] = &span.ends;
        let now = [p, a.temperature, z.temperature];
        if b.ends_key != now {
            if b.air_at != p {
                b.air_at = p;
                b.air = fluid.air_volume(p);
            }
            // A span that starts where the last one ended (the next step of a warm-up)
            // starts at that one's end density (a pure function of p and T: the same bits).
            let start = if b.ends_key[0] == p && b.ends_key[2] == a.temperature {
                b.ends[1]
            } else {
                fluid.density_with_air_at(a, p, b.air)
            };
            b.ends_key = now;
            b.ends = [start, fluid.density_with_air_at(z, p, b.air)];
        }
        let s = span.fraction;
        let [d0, d1] = b.ends;
        if s <= 0.0 {
            return d0;
        }
        if s >= 1.0 {
            return d1;
        }
        DensityState {
            rho: d0.rho + s * (d1.rho - d0.rho),
            drho_dp: d0.drho_dp + s * (d1.drho_dp - d0.drho_dp),
        }
    }
}

impl Network {
    pub fn scratch(&self) -> Scratch {
        let n = self.chambers();
        Scratch {
            phi: 0.0,
            loc: vec![(0, 0, 0.0); self.teeth],
            volume: vec![0.0; n],
            dvolume: vec![0.0; n],
            rho: vec![0.0; n],
            drho: vec![0.0; n],
            net_mass: vec![0.0; n],
            conductance: vec![0.0; self.connections.len()],
            capacity_inv: vec![0.0; n],
            tip_gap: vec![0.0; n],
            open: Vec::with_capacity(self.connections.len()),
            closed: Vec::with_capacity(self.connections.len()),
            open_valid: false,
            active: Vec::with_capacity(self.connections.len()),
            incident_start: vec![0; n + 4],
            incident: Vec::with_capacity(2 * self.connections.len()),
            incidence_built: false,
            ext: vec![NodeState::default(); n + 3],
            boundary_density: Default::default(),
            boundary_state: [DensityState {
                rho: f64::NAN,
                drho_dp: f64::NAN,
            }; 3],
        }
    }
}
