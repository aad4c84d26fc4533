//! The outlet port as a control volume coupled to a transmission line (TLM): the port
//! equation that `model` integrates when the outlet is coupled to a line
//! (`OutletCoupling::TransmissionLine`).

use crate::fluid::DensityState;
use serde::{Deserialize, Serialize};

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

impl OutletTlm {
    /// Flow into the line at the port pressure `p` [m3/s]: Q = (p - c) / Zc.
    #[inline]
    pub fn line_flow(&self, p: f64) -> f64 {
        (p - self.c) / self.zc
    }

    /// The port equation at port pressure `p` (fluid state `d`) with the mass flow
    /// `mass_from_chambers` [kg/s] from the chambers into the port: (flow into the line
    /// [m3/s], mass flow into the line [kg/s], rate of the port mass [kg/s]).
    #[inline]
    pub fn rates(&self, p: f64, d: DensityState, mass_from_chambers: f64) -> (f64, f64, f64) {
        let q_line = self.line_flow(p);
        (q_line, d.rho * q_line, mass_from_chambers - d.rho * q_line)
    }

    /// Port-pressure change of a port-mass change `dm` [kg]: dp = dm / (rho' V).
    #[inline]
    pub fn pressure_change(&self, dm: f64, d: DensityState) -> f64 {
        dm / (d.drho_dp * self.volume)
    }

    /// The linearised port equation for a port-pressure change `dp` at `p` (fluid state `d`)
    /// and a change `dmass_from_chambers` of the chambers' mass flow into the port: (change
    /// of the line flow, of the mass flow into the line, of the port-mass rate), with
    /// d(rho Q_line)/dp = rho' Q + rho / Zc.
    #[inline]
    pub fn linearised(
        &self,
        p: f64,
        d: DensityState,
        dp: f64,
        dmass_from_chambers: f64,
    ) -> (f64, f64, f64) {
        let q = self.line_flow(p);
        let dm_line = (d.drho_dp * q + d.rho / self.zc) * dp;
        (dp / self.zc, dm_line, dmass_from_chambers - dm_line)
    }
}
