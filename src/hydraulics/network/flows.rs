//! The right-hand side: the connections open at a shaft angle, the flow laws (Eq. 2-8) and
//! the chamber mass rates (Eq. 1 in mass form).
#![forbid(unsafe_code)]

use super::super::leakage::tip_leakage;
use super::{FlowSummary, Kind, Network, Operating, Scratch};
use crate::fluid::{DensityState, ThermalState};
use crate::geometry::PeriodicTable;

/// A connection that can carry flow at the shaft angle of the scratch it is in: its ends
/// (indices into the extended node arrays, as in [`Compiled`]), its index in `connections`
/// and its law with the values its tables have at that angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct OpenConnection {
    pub(super) index: u32,
    pub(super) a: u32,
    pub(super) b: u32,
    pub(super) law: OpenLaw,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum OpenLaw {
    /// Area (> 0) and hydraulic diameter.
    Orifice {
        area: f64,
        dh: f64,
    },
    /// Tip gap and covered land length (> 0) of the tooth.
    Tip {
        gap: f64,
        seal: f64,
    },
    Side(f64),
    Radial(f64),
}

/// Pressure, density and net mass inflow of an extended node, together: a connection
/// reads the first two and updates the third at both its ends, one bounds check per end.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct NodeState {
    pub(super) p: f64,
    pub(super) rho: f64,
    pub(super) net: f64,
}

impl Network {
    /// The candidates of the shaft angle's sample interval (`flow_candidates`) split into
    /// those open at the angle of `scratch`, with their table values (area and hydraulic
    /// diameter of an orifice, gap and covered land of a tip), and those closed (zero area
    /// or no covered land), at the phases and tip gaps `prepare_volumes` left there. These
    /// depend on the angle only: looked up here, they are not looked up again by the
    /// evaluations that repeat the angle (`Shared::prepare_volumes`).
    pub(super) fn open_connections(&self, scratch: &mut Scratch) {
        scratch.open_valid = true;
        let t = &self.tables;
        let shaft = PeriodicTable::locate(t.samples(), t.dphi, scratch.phi).0;
        scratch.open.clear();
        scratch.closed.clear();
        for &index in &self.candidates[shaft] {
            let c = &self.compiled[index as usize];
            let loc = scratch.loc[c.phase as usize];
            let law = match c.kind {
                Kind::Orifice(t) => {
                    let table = &self.orifices[t as usize];
                    let area = table.area.at(loc);
                    if area <= 0.0 {
                        scratch.closed.push(index);
                        continue;
                    }
                    let dh = table.hydraulic_diameter.at(loc);
                    OpenLaw::Orifice { area, dh }
                }
                Kind::Tip(gear) => {
                    let seal = self.tips[gear as usize].sealing_length.at(loc);
                    if seal <= 0.0 {
                        scratch.closed.push(index);
                        continue;
                    }
                    let gap = scratch.tip_gap[gear as usize * self.teeth + c.phase as usize];
                    OpenLaw::Tip { gap, seal }
                }
                Kind::Side(conductance) => OpenLaw::Side(conductance),
                Kind::Radial(conductance) => OpenLaw::Radial(conductance),
            };
            scratch.open.push(OpenConnection {
                index,
                a: c.a,
                b: c.b,
                law,
            });
        }
    }

    /// The pressure at density `rho` \[Pa\] and the density state there (the tabulated
    /// inverse of the fluid's density law, `eos`).
    #[inline(always)]
    pub fn pressure_at_density(&self, rho: f64) -> (f64, DensityState) {
        self.eos.pressure_at_density(rho)
    }

    /// Move the fluid to temperature `t` \[K\]: the viscosity of every flow law, the density
    /// law and its inverse follow (the pressures of the chambers follow their masses through
    /// it). The gaps do not change with temperature (no thermal expansion of the parts).
    pub fn set_temperature(&mut self, t: f64) {
        if t == self.fluid.temperature {
            return;
        }
        self.fluid.set_temperature(t);
        self.eos.set_temperature(&self.fluid);
    }

    /// [`Network::set_temperature`] with the fluid's state at that temperature given (by
    /// [`crate::fluid::Fluid::thermal_state_at`], so the same bits).
    pub fn set_thermal_state(&mut self, s: ThermalState) {
        if s.temperature == self.fluid.temperature {
            return;
        }
        self.fluid.set_thermal_state(s);
        self.eos.set_temperature(&self.fluid);
    }

    /// Chamber pressures from chamber masses at the volumes in `scratch`: p = rho^-1(m / V);
    /// the chamber densities and their pressure derivatives are left in `scratch` for
    /// [`Network::mass_rates`].
    pub fn pressures_from_masses(
        &self,
        masses: &[f64],
        scratch: &mut Scratch,
        pressure: &mut [f64],
    ) {
        let n = self.chambers();
        assert!(masses.len() >= n && pressure.len() >= n);
        let (rho, drho) = (&mut scratch.rho, &mut scratch.drho);
        (self.eos).pressures_at_densities(masses, &scratch.volume, pressure, rho, drho);
    }

    /// dm/dt of every chamber (net mass inflow), the boundary flows, and (in `scratch`) the
    /// linearisation for the Jacobian, at the volumes and densities left in `scratch` by
    /// [`Network::prepare_volumes`] and [`Network::pressures_from_masses`], whose pressures
    /// are `p`.
    pub fn mass_rates(
        &self,
        p: &[f64],
        op: &Operating,
        scratch: &mut Scratch,
        dmdt: &mut [f64],
    ) -> FlowSummary {
        let n = self.chambers();
        let mut flows = FlowSummary::default();
        let boundary = [op.p_inlet, op.p_outlet, self.drain_pressure];
        for (slot, &pb) in boundary.iter().enumerate() {
            let d = scratch.boundary_density(&self.fluid, slot, pb);
            scratch.boundary_state[slot] = d;
            scratch.ext[n + slot] = NodeState {
                p: pb,
                rho: d.rho,
                net: 0.0,
            };
        }
        for ((node, &p), &rho) in scratch.ext[..n].iter_mut().zip(&p[..n]).zip(&scratch.rho) {
            *node = NodeState { p, rho, net: 0.0 };
        }
        scratch.active.clear();
        scratch.incidence_built = false;
        if !scratch.open_valid {
            self.open_connections(scratch);
        }
        let tip_speed = op.omega * self.tables.summary.tip_radius_m;
        let ext = &mut scratch.ext[..];
        let conductance = &mut scratch.conductance[..];
        let (open, active) = (&scratch.open[..], &mut scratch.active);
        // Two copies of the loop, so that the constant viscosity costs no test per connection.
        let connection_flows = if self.fluid.viscosity_pressure_coefficient == 0.0 {
            Self::connection_mass_flows::<true>
        } else {
            Self::connection_mass_flows::<false>
        };
        connection_flows(self, open, ext, conductance, active, tip_speed, &mut flows);
        for &index in &scratch.closed {
            conductance[index as usize] = 0.0;
        }
        flows.mass_from_inlet = -ext[n].net;
        flows.mass_to_outlet = ext[n + 1].net;
        flows.mass_to_drain = ext[n + 2].net;
        // Eq. 1 in mass form.
        for ((rate, net), node) in dmdt[..n].iter_mut().zip(&mut scratch.net_mass).zip(&*ext) {
            (*rate, *net) = (node.net, node.net);
        }
        // dp/dm at fixed volume, for the Jacobian.
        for ((cap, drho), v) in scratch
            .capacity_inv
            .iter_mut()
            .zip(&scratch.drho)
            .zip(&scratch.volume)
        {
            *cap = 1.0 / (drho * v);
        }
        flows
    }

    /// The mass flows of the `open` connections, in their order, into the net inflows of
    /// `ext` (its pressures and densities the state's), their conductances d(mdot)/d(dp)
    /// into `conductance` and the indices of the non-zero ones into `active`; the leakage
    /// totals into `flows`. The arguments are the scratch's fields, apart so that the
    /// compiler knows that they do not overlap (it keeps `active`'s length and the totals in
    /// registers).
    #[inline]
    fn connection_mass_flows<const CONSTANT_VISCOSITY: bool>(
        &self,
        open: &[OpenConnection],
        ext: &mut [NodeState],
        conductance: &mut [f64],
        active: &mut Vec<u32>,
        tip_speed: f64,
        flows: &mut FlowSummary,
    ) {
        let s = &self.tables.summary;
        let land_width = self.tables.leakage.tip_land_width;
        for o in open {
            let (ia, ib) = (o.a as usize, o.b as usize);
            let (node_a, node_b) = (ext[ia], ext[ib]);
            let (pa, pb) = (node_a.p, node_b.p);
            let dp = pa - pb;
            let rho = 0.5 * (node_a.rho + node_b.rho);
            let mu = if CONSTANT_VISCOSITY {
                self.fluid.mu_0
            } else {
                self.fluid.viscosity(0.5 * (pa + pb))
            };
            let (q, dq) = match o.law {
                // Eq. 2-5
                OpenLaw::Orifice { area, dh } => self.law.flow(area, dh, dp, rho, mu / rho),
                OpenLaw::Tip { gap, seal } => {
                    let (q, dq) =
                        tip_leakage(s.face_width_m, gap, seal, land_width, mu, tip_speed, dp); // Eq. 6
                    flows.tip_leakage += q.abs();
                    (q, dq)
                }
                OpenLaw::Side(conductance) => {
                    let g = conductance * self.mu_ref / mu; // Eq. 7
                    flows.side_leakage += (g * dp).abs();
                    (g * dp, g)
                }
                OpenLaw::Radial(conductance) => {
                    let g = conductance * self.mu_ref / mu; // Eq. 8
                    flows.radial_leakage += g * dp;
                    (g * dp, g)
                }
            };
            let (mdot, g) = (rho * q, rho * dq);
            conductance[o.index as usize] = g;
            if g != 0.0 {
                active.push(o.index);
            }
            ext[ia].net -= mdot;
            ext[ib].net += mdot;
        }
    }

    /// The suction at chamber pressures `p` (the volumes, located phases and densities in
    /// `scratch` as for [`Network::connection_flows`]): the volume flow from the inlet port
    /// into the chambers through the openings that join them (the port and the grooves on
    /// the inlet side, Eq. 2-5) [m3/s], and the power dissipated in those openings,
    /// sum Q (p_a - p_b) \[W\]: positive whichever way an opening flows. Their ratio is the
    /// pressure the suction loses between the port and the chambers. Only the inlet
    /// orifices among the candidates of the angle's interval are visited (the others have
    /// no area there), in connection order, as the sums over all connections would be.
    pub fn suction_dissipation(
        &self,
        p: &[f64],
        op: &Operating,
        scratch: &mut Scratch,
    ) -> [f64; 2] {
        let rho_inlet = scratch.boundary_density(&self.fluid, 0, op.p_inlet).rho;
        let t = &self.tables;
        let shaft = PeriodicTable::locate(t.samples(), t.dphi, scratch.phi).0;
        let (mut flow, mut power) = (0.0, 0.0);
        for &index in &self.suction_candidates[shaft] {
            let c = &self.compiled[index as usize];
            let Kind::Orifice(t) = c.kind else { continue };
            let loc = scratch.loc[c.phase as usize];
            let table = &self.orifices[t as usize];
            let area = table.area.at(loc);
            if area <= 0.0 {
                continue;
            }
            let chamber = c.a as usize;
            let (pa, pb) = (p[chamber], op.p_inlet);
            let (dp, rho) = (pa - pb, 0.5 * (scratch.rho[chamber] + rho_inlet));
            let mu = self.fluid.viscosity(0.5 * (pa + pb));
            let dh = table.hydraulic_diameter.at(loc);
            let q = self.law.flow(area, dh, dp, rho, mu / rho).0;
            flow -= q;
            power += q * dp;
        }
        [flow, power]
    }

    /// Volume flow of every connection [m3/s], positive from `a` to `b`, in the order of
    /// `connections`, at chamber pressures `p` and the volumes, located phases, tip gaps and
    /// chamber densities left in `scratch` by [`Network::prepare_volumes`] and
    /// [`Network::pressures_from_masses`]. The same flow laws (Eq. 2-8), mean densities
    /// and viscosities as [`Network::mass_rates`], whose mass flows are rho_ab times these;
    /// read-only and not on the integration path (for energy balances: sum Q dp is the
    /// power dissipated in the connections).
    pub fn connection_flows(&self, p: &[f64], op: &Operating, scratch: &Scratch, q: &mut [f64]) {
        let n = self.chambers();
        let boundary = [op.p_inlet, op.p_outlet, self.drain_pressure];
        let node = |i: usize| {
            if i < n {
                (p[i], scratch.rho[i])
            } else {
                let pb = boundary[i - n];
                (pb, self.fluid.density(pb).rho)
            }
        };
        let s = &self.tables.summary;
        let tip_speed = op.omega * s.tip_radius_m;
        for (out, c) in q.iter_mut().zip(&self.compiled) {
            let loc = scratch.loc[c.phase as usize];
            let ((pa, rho_a), (pb, rho_b)) = (node(c.a as usize), node(c.b as usize));
            let (dp, rho) = (pa - pb, 0.5 * (rho_a + rho_b));
            let mu = self.fluid.viscosity(0.5 * (pa + pb));
            *out = match c.kind {
                Kind::Orifice(t) => {
                    let table = &self.orifices[t as usize];
                    let area = table.area.at(loc);
                    let dh = table.hydraulic_diameter.at(loc);
                    self.law.flow(area, dh, dp, rho, mu / rho).0 // Eq. 2-5
                }
                Kind::Tip(gear) => {
                    let seal = self.tips[gear as usize].sealing_length.at(loc);
                    let gap = scratch.tip_gap[gear as usize * self.teeth + c.phase as usize];
                    let land = self.tables.leakage.tip_land_width;
                    tip_leakage(s.face_width_m, gap, seal, land, mu, tip_speed, dp).0
                    // Eq. 6
                }
                Kind::Side(g) | Kind::Radial(g) => g * self.mu_ref / mu * dp, // Eq. 7, 8
            };
        }
    }
}
