//! The chambers between consecutive teeth of each gear: areas, port-opening lengths and
//! groove overlaps, the sectors near the mesh clipped by the dividing curve.

use super::{periodic_overlap, ChamberState, Layout};
use crate::geometry::poly::{self, P2};
use geo::{BooleanOps, MultiPolygon};
use std::f64::consts::PI;

/// The chambers of both gears at one shaft angle, with whether each overlaps the lens and
/// its region.
pub(super) struct Chambers {
    pub drive: Vec<ChamberState>,
    pub driven: Vec<ChamberState>,
    pub drive_mesh: Vec<bool>,
    pub driven_mesh: Vec<bool>,
    pub drive_regions: Vec<MultiPolygon<f64>>,
    pub driven_regions: Vec<MultiPolygon<f64>>,
}

impl Layout {
    /// G chamber index of a fluid point at polar angle `theta` about G at shaft angle phi.
    #[inline]
    pub(super) fn drive_sector(&self, theta: f64, phi: f64) -> usize {
        let p = self.pair.profile.pitch();
        let z = self.pair.teeth as i64;
        // chamber k spans body angles ((k-1) p, k p); body = fixed + phi.
        (((theta + phi) / p).floor() as i64 + 1).rem_euclid(z) as usize
    }

    /// N chamber index of a fluid point at polar angle `gamma` about N.
    #[inline]
    pub(super) fn driven_sector(&self, gamma: f64, phi: f64) -> usize {
        let p = self.pair.profile.pitch();
        let z = self.pair.teeth as i64;
        // chamber k spans fixed angles (-k p + c, -(k-1) p + c), c = phi + offset.
        let c = phi + self.pair.driven_offset;
        (((c - gamma) / p).floor() as i64 + 1).rem_euclid(z) as usize
    }

    /// The chambers of both gears: areas, port-opening lengths and groove overlaps.
    pub(super) fn chambers(
        &self,
        phi: f64,
        [g_out, n_out]: [&[P2]; 2],
        [cut_drive, cut_driven]: [&MultiPolygon<f64>; 2],
    ) -> Chambers {
        let pair = &self.pair;
        let z = pair.teeth;
        let pitch = pair.profile.pitch();
        let per = pair.profile.vertices.len() / z;
        let nv = g_out.len();
        let groove_polys: Vec<MultiPolygon<f64>> = self
            .grooves
            .iter()
            .map(|g| MultiPolygon::new(vec![poly::polygon(&g.outline())]))
            .collect();
        let mut out = Chambers {
            drive: Vec::with_capacity(z),
            driven: Vec::with_capacity(z),
            drive_mesh: Vec::with_capacity(z),
            driven_mesh: Vec::with_capacity(z),
            drive_regions: Vec::with_capacity(z),
            driven_regions: Vec::with_capacity(z),
        };
        for k in 0..z {
            // G chamber k: between G's teeth k-1 and k (fixed angles lo < hi).
            let hi = pair.drive_tooth_angle(k, phi);
            let lo = hi - pitch;
            let mut ring: Vec<P2> = Vec::with_capacity(per + 200);
            let start = pair.profile.tip_mid[(k + z - 1) % z];
            for i in 0..=per {
                ring.push(g_out[(start + i) % nv]);
            }
            self.bore_arc_down(self.drive_centre(), hi, lo, &mut ring);
            let (state, mesh, region) = self.chamber(&ring, (lo, hi), cut_drive, &groove_polys);
            out.drive.push(state);
            out.drive_mesh.push(mesh);
            out.drive_regions.push(region);

            // N chamber k: between N's teeth k (fixed angle lo) and k-1 (lo + pitch).
            let lo = pair.driven_tooth_angle(k, phi);
            let hi = lo + pitch;
            let mut ring: Vec<P2> = Vec::with_capacity(per + 200);
            // N tooth k is profile tooth (z - k) mod z.
            let start = pair.profile.tip_mid[(z - k) % z];
            for i in 0..=per {
                ring.push(n_out[(start + i) % nv]);
            }
            self.bore_arc_down(self.driven_centre(), hi, lo, &mut ring);
            // mirrored angles mu = pi - gamma
            let (state, mesh, region) =
                self.chamber(&ring, (PI - hi, PI - lo), cut_driven, &groove_polys);
            out.driven.push(state);
            out.driven_mesh.push(mesh);
            out.driven_regions.push(region);
        }
        out
    }

    /// One chamber from the `ring` of its sector (gear outline and bore arc) spanning the
    /// angles `[lo, hi]` about its gear, measured from the line of centres towards the
    /// outlet: what it sees, whether it overlaps the lens (then `cut` is removed from it)
    /// and its region.
    fn chamber(
        &self,
        ring: &[P2],
        (lo, hi): (f64, f64),
        cut: &MultiPolygon<f64>,
        groove_polys: &[MultiPolygon<f64>],
    ) -> (ChamberState, bool, MultiPolygon<f64>) {
        let theta_c = self.cusp_angle;
        let psi_a = self.pair.profile.tip_half_angle;
        let r_bore = self.pair.bore_radius;
        // Zero-width slivers left where the curve runs along a tooth surface are dropped.
        let tiny = 1e-12 * self.pair.normal_module.powi(2);
        let mesh = periodic_overlap(lo, hi, -theta_c, theta_c) > 0.0;
        let sector = MultiPolygon::new(vec![poly::polygon(ring)]);
        let region = if mesh {
            clean(sector.difference(cut), tiny)
        } else {
            sector
        };
        let area = if mesh {
            poly::mp_area(&region)
        } else {
            poly::ring_area(ring).abs()
        };
        let (a0, a1) = (lo + psi_a, hi - psi_a);
        let state = ChamberState {
            area,
            outlet_length: r_bore * periodic_overlap(a0, a1, theta_c, self.outlet_opening),
            inlet_length: r_bore * periodic_overlap(a0, a1, -self.inlet_opening, -theta_c),
            grooves: self.groove_overlaps(&region, groove_polys),
            ..ChamberState::default()
        };
        (state, mesh, region)
    }
}

/// Drop the parts of a region whose area is below `tiny` (degenerate slivers of the
/// boolean operations along shared edges).
fn clean(m: MultiPolygon<f64>, tiny: f64) -> MultiPolygon<f64> {
    use geo::Area;
    MultiPolygon::new(
        m.0.into_iter()
            .filter(|p| p.unsigned_area() > tiny)
            .collect(),
    )
}
