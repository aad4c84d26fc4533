//! The bore polygons (vertices at fixed angles, so that every region built from them
//! shares the same arcs) and the lens where the two bores overlap.

use super::Layout;
use crate::geometry::poly::P2;
use std::f64::consts::TAU;

/// Angular step of the bore polygons [rad] (0.25 deg: the chord sag is R * 2.4e-6).
pub(super) const BORE_STEP: f64 = TAU / 1440.0;

impl Layout {
    pub(super) fn drive_centre(&self) -> P2 {
        [0.0, 0.0]
    }

    pub(super) fn driven_centre(&self) -> P2 {
        [self.pair.center_distance, 0.0]
    }

    /// The bore polygon of a gear, vertices at angles j * BORE_STEP about its centre.
    pub fn bore_polygon(&self, centre: P2) -> Vec<P2> {
        (0..1440)
            .map(|j| bore_vertex(centre, j as f64 * BORE_STEP, self.pair.bore_radius))
            .collect()
    }

    /// Point of a bore polygon on the ray at angle theta from its centre.
    pub(super) fn bore_point(&self, centre: P2, theta: f64) -> P2 {
        let j = (theta / BORE_STEP).floor();
        let mid = (j + 0.5) * BORE_STEP;
        let rr = self.pair.bore_radius * (0.5 * BORE_STEP).cos() / (theta - mid).cos();
        [centre[0] + rr * theta.cos(), centre[1] + rr * theta.sin()]
    }

    /// Bore arc from angle `from` down to angle `to` (from > to), both ends on the rays.
    pub(super) fn bore_arc_down(&self, centre: P2, from: f64, to: f64, out: &mut Vec<P2>) {
        out.push(self.bore_point(centre, from));
        let mut j = (from / BORE_STEP).ceil() - 1.0;
        while j * BORE_STEP > to {
            if j * BORE_STEP < from {
                out.push(bore_vertex(centre, j * BORE_STEP, self.pair.bore_radius));
            }
            j -= 1.0;
        }
        out.push(self.bore_point(centre, to));
    }

    /// Fan polygon of the bore disk about `centre` covering directions within `half` of
    /// `dir`: contains the whole lens when centred on the other gear.
    pub(super) fn bore_fan(&self, centre: P2, dir: f64, half: f64) -> Vec<P2> {
        let mut ring = vec![centre];
        self.bore_arc_down(centre, dir + half, dir - half, &mut ring);
        ring.reverse();
        ring
    }

    /// Inside a bore polygon (exact for the polygon: radius R cos(d/2) / cos(theta - mid)).
    pub(super) fn in_bore(&self, centre: P2, p: P2) -> bool {
        let (dx, dy) = (p[0] - centre[0], p[1] - centre[1]);
        let theta = dy.atan2(dx);
        let j = (theta / BORE_STEP).floor();
        let mid = (j + 0.5) * BORE_STEP;
        let rr = self.pair.bore_radius * (0.5 * BORE_STEP).cos() / (theta - mid).cos();
        dx.hypot(dy) < rr
    }

    /// The part of segment [a, b] inside the lens (both bores, true circles): its length
    /// and midpoint, or None.
    pub(super) fn clip_to_lens(&self, a: P2, b: P2) -> Option<(f64, P2)> {
        let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
        let d = [b[0] - a[0], b[1] - a[1]];
        let dd = d[0] * d[0] + d[1] * d[1];
        if dd == 0.0 {
            return None;
        }
        let r2 = self.pair.bore_radius.powi(2);
        for c in [self.drive_centre(), self.driven_centre()] {
            let f = [a[0] - c[0], a[1] - c[1]];
            let bq = 2.0 * (f[0] * d[0] + f[1] * d[1]);
            let cq = f[0] * f[0] + f[1] * f[1] - r2;
            let disc = bq * bq - 4.0 * dd * cq;
            if disc <= 0.0 {
                return None;
            }
            let sq = disc.sqrt();
            t0 = t0.max((-bq - sq) / (2.0 * dd));
            t1 = t1.min((-bq + sq) / (2.0 * dd));
        }
        if t1 <= t0 {
            return None;
        }
        let tm = 0.5 * (t0 + t1);
        Some(((t1 - t0) * dd.sqrt(), [a[0] + tm * d[0], a[1] + tm * d[1]]))
    }
}

pub(super) fn bore_vertex(centre: P2, theta: f64, r: f64) -> P2 {
    [centre[0] + r * theta.cos(), centre[1] + r * theta.sin()]
}
