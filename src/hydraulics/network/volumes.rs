//! The geometry of the network at one shaft angle: chamber volumes and their derivatives,
//! tip gaps (with displaced gear centres) and covered tip lands.
#![forbid(unsafe_code)]

use super::{Network, Scratch};
use crate::geometry::{Gear, PeriodicTable};

#[inline]
pub(super) fn hermite(
    v: &PeriodicTable,
    dv: &PeriodicTable,
    dphi: f64,
    (i, j, t): (usize, usize, f64),
) -> (f64, f64) {
    let (y0, y1) = (v.values[i], v.values[j]);
    let (m0, m1) = (dv.values[i] * dphi, dv.values[j] * dphi);
    let t2 = t * t;
    let t3 = t2 * t;
    let value = (2.0 * t3 - 3.0 * t2 + 1.0) * y0
        + (t3 - 2.0 * t2 + t) * m0
        + (-2.0 * t3 + 3.0 * t2) * y1
        + (t3 - t2) * m1;
    let slope = ((6.0 * t2 - 6.0 * t) * y0
        + (3.0 * t2 - 4.0 * t + 1.0) * m0
        + (-6.0 * t2 + 6.0 * t) * y1
        + (3.0 * t2 - 2.0 * t) * m1)
        / dphi;
    (value, slope)
}

impl Network {
    /// Local radial clearance at the tip of tooth k of `gear` \[m\]: the table's (centred)
    /// gap, or with the gear centre displaced, R - |e + r_a u| (`SurfaceTables::
    /// tip_gap_eccentric`). Bounded below by 0.5 um: a tip touching the bore is outside what
    /// the film model describes.
    #[inline]
    pub fn tip_gap(&self, gear: Gear, k: usize, phi: f64, loc: (usize, usize, f64)) -> f64 {
        let e = self.centre_offsets[gear as usize];
        if e == [0.0, 0.0] {
            return self.tips[gear as usize].gap.at(loc);
        }
        self.tables.tip_gap_eccentric(gear, k, phi, e).max(0.5e-6)
    }

    /// Local tip gaps of every tooth at shaft angle `phi`, G's teeth then N's, into `out`
    /// (2 z values), as [`Network::tip_gap`] gives them one by one, with `loc` the located
    /// chamber phases (`prepare_volumes`). With a displaced centre e the gap is
    /// R - |e + r_a u| = R - sqrt(r_a^2 + 2 r_a e.u + |e|^2): the tooth directions u of
    /// successive teeth differ by one pitch, so one `sin_cos` per gear and a rotation per
    /// tooth replace a `sin_cos` and a `hypot` per tooth (the cost of the tip-gap
    /// trigonometry was half of a load evaluation with displaced centres).
    pub fn tip_gaps(&self, phi: f64, loc: &[(usize, usize, f64)], out: &mut [f64]) {
        let z = self.teeth;
        let s = &self.tables.summary;
        let r = s.tip_radius_m;
        for (gi, gear) in [Gear::Drive, Gear::Driven].into_iter().enumerate() {
            let e = self.centre_offsets[gi];
            let out = &mut out[gi * z..(gi + 1) * z];
            if e == [0.0, 0.0] {
                for k in 0..z {
                    out[k] = self.tips[gi].gap.at(loc[k]);
                }
                continue;
            }
            let e2 = e[0] * e[0] + e[1] * e[1];
            let (sb, cb) = match gear {
                Gear::Drive => (-phi).sin_cos(),
                Gear::Driven => (s.driven_rotation_offset_rad + phi).sin_cos(),
            };
            for (k, [ck, sk]) in self.pitch_rotations.iter().enumerate() {
                // Tooth angle a = b + k pitch (G) or b - k pitch (N).
                let (ca, sa) = match gear {
                    Gear::Drive => (cb * ck - sb * sk, sb * ck + cb * sk),
                    Gear::Driven => (cb * ck + sb * sk, sb * ck - cb * sk),
                };
                let reach = (r * r + 2.0 * r * (e[0] * ca + e[1] * sa) + e2).sqrt();
                out[k] = (s.bore_radius_m - reach).max(0.5e-6);
            }
        }
    }

    /// Covered length of the tip land of tooth `k` of `gear` (Eq. 6 l_tip) \[m\], smoothed as
    /// the right-hand side reads it.
    #[inline]
    pub fn tip_sealing_length(&self, gear: Gear, loc: (usize, usize, f64)) -> f64 {
        self.tips[gear as usize].sealing_length.at(loc)
    }

    /// Chamber volumes \[m3\] and dV/dphi [m3/rad] at shaft angle `phi`.
    pub fn volumes(&self, phi: f64, volume: &mut [f64], dvolume: &mut [f64]) {
        let t = &self.tables;
        let n = t.samples();
        for k in 0..self.teeth {
            let loc = PeriodicTable::locate(n, t.dphi, t.chamber_phase(phi, k));
            for (gear, offset) in [(Gear::Drive, 0), (Gear::Driven, self.teeth)] {
                let ch = t.chamber(gear);
                let (v, dv) = hermite(&ch.volume, &ch.dvolume_dphi, t.dphi, loc);
                volume[offset + k] = v;
                dvolume[offset + k] = dv;
            }
        }
    }

    /// Fluid mass stored in the chambers \[kg\].
    pub fn stored_mass(&self, phi: f64, pressures: &[f64]) -> f64 {
        let n = self.chambers();
        let (mut v, mut dv) = (vec![0.0; n], vec![0.0; n]);
        self.volumes(phi, &mut v, &mut dv);
        (0..n)
            .map(|c| self.fluid.density(pressures[c]).rho * v[c])
            .sum()
    }

    /// Chamber volumes and dV/dphi at `phi` into `scratch` (also returned as slices).
    pub fn prepare_volumes(&self, phi: f64, scratch: &mut Scratch) {
        scratch.phi = phi;
        let t = &self.tables;
        let n = t.samples();
        let z = self.teeth;
        for k in 0..z {
            scratch.loc[k] = PeriodicTable::locate(n, t.dphi, t.chamber_phase(phi, k));
        }
        for (gear, offset) in [(Gear::Drive, 0), (Gear::Driven, z)] {
            let ch = t.chamber(gear);
            for k in 0..z {
                let (v, dv) = hermite(&ch.volume, &ch.dvolume_dphi, t.dphi, scratch.loc[k]);
                scratch.volume[offset + k] = v;
                scratch.dvolume[offset + k] = dv;
            }
        }
        self.tip_gaps(phi, &scratch.loc, &mut scratch.tip_gap);
        // Looked up by the first `mass_rates` at this angle: the load samples need the
        // pressures alone.
        scratch.open_valid = false;
    }
}
