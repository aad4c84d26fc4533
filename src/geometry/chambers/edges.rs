//! The gear outline edges given to the chambers that wet them (probe point just outside
//! the edge): the load coefficients and the groove wetted lengths; the tip lands' sealing
//! lengths.

use super::{periodic_overlap, ChamberState, Layout};
use crate::geometry::poly::{self, P2};
use crate::geometry::Gear;
use std::f64::consts::PI;

impl Layout {
    /// Loads and groove wetted lengths of the chambers from the outline edges.
    pub(super) fn edge_loads(
        &self,
        phi: f64,
        [g_out, n_out]: [&[P2]; 2],
        links: &[poly::Link],
        q_ring: &[P2],
        [drive_mesh, driven_mesh]: [&[bool]; 2],
        [drive, driven]: [&mut [ChamberState]; 2],
    ) {
        let pair = &self.pair;
        let gc = self.drive_centre();
        let nc = self.driven_centre();
        let nv = g_out.len();
        // --- loads and groove wetted lengths from the outline edges ---
        // An edge on which the curve leaves a tooth is split there, so that each part is
        // given to the chamber that wets it (no sample-to-sample steps in the moments).
        let splits: Vec<P2> = links.iter().flat_map(|l| [l.a.p, l.b.p]).collect();
        let eps = 1e-6 * pair.normal_module;
        let mut pieces: Vec<(P2, P2)> = Vec::with_capacity(8);
        for (gear, outline, centre) in [(Gear::Drive, g_out, gc), (Gear::Driven, n_out, nc)] {
            for i in 0..nv {
                let p0 = outline[i];
                let q0 = outline[(i + 1) % nv];
                let mid0 = [0.5 * (p0[0] + q0[0]), 0.5 * (p0[1] + q0[1])];
                let own = (mid0[1] - centre[1]).atan2(mid0[0] - centre[0]);
                let own_sector = match gear {
                    Gear::Drive => self.drive_sector(own, phi),
                    Gear::Driven => self.driven_sector(own, phi),
                };
                let in_mesh = match gear {
                    Gear::Drive => drive_mesh[own_sector],
                    Gear::Driven => driven_mesh[own_sector],
                };
                pieces.clear();
                if in_mesh {
                    split_at(&splits, p0, q0, &mut pieces);
                } else {
                    pieces.push((p0, q0));
                }
                for &(p, q) in &pieces {
                    let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
                    let len = dx.hypot(dy);
                    if len == 0.0 {
                        continue;
                    }
                    let (target_gear, index) = if !in_mesh {
                        (gear, own_sector)
                    } else {
                        let mid = [0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1])];
                        let probe = [mid[0] + eps * dy / len, mid[1] - eps * dx / len];
                        self.chamber_at(probe, q_ring, phi)
                    };
                    // -n ds with n = (dy, -dx)/len outward: force per unit pressure and width.
                    let f = [-dy, dx];
                    let rp = [p[0] - centre[0], p[1] - centre[1]];
                    let rq = [q[0] - centre[0], q[1] - centre[1]];
                    let m =
                        0.5 * ((rq[0] * rq[0] + rq[1] * rq[1]) - (rp[0] * rp[0] + rp[1] * rp[1]));
                    let st = match target_gear {
                        Gear::Drive => &mut drive[index],
                        Gear::Driven => &mut driven[index],
                    };
                    let load = match gear {
                        Gear::Drive => &mut st.load_drive,
                        Gear::Driven => &mut st.load_driven,
                    };
                    load[0] += f[0];
                    load[1] += f[1];
                    load[2] += m;
                    for (gi, g) in self.grooves.iter().enumerate() {
                        let l = g.length_inside(p, q);
                        if l > 0.0 {
                            st.grooves[gi][2] += l;
                        }
                    }
                }
            }
        }
    }

    /// Tip sealing lengths of G's and N's teeth (the tip land not open to a port).
    pub(super) fn tip_sealing(&self, phi: f64) -> (Vec<f64>, Vec<f64>) {
        let pair = &self.pair;
        let z = pair.teeth;
        let psi_a = pair.profile.tip_half_angle;
        // --- tip sealing lengths ---
        let r_a = pair.tip_radius;
        let seal = |centre_angle: f64| {
            let (lo, hi) = (centre_angle - psi_a, centre_angle + psi_a);
            let open = periodic_overlap(lo, hi, -self.inlet_opening, self.outlet_opening);
            r_a * (2.0 * psi_a - open).max(0.0)
        };
        let drive_tip_sealing = (0..z)
            .map(|k| seal(pair.drive_tooth_angle(k, phi)))
            .collect();
        let driven_tip_sealing = (0..z)
            .map(|k| seal(PI - pair.driven_tooth_angle(k, phi)))
            .collect();
        (drive_tip_sealing, driven_tip_sealing)
    }

    /// The chamber a fluid point `p` near the mesh belongs to: its gear by the side of the
    /// dividing curve, its index by the sector of that gear.
    fn chamber_at(&self, p: P2, q_ring: &[P2], phi: f64) -> (Gear, usize) {
        let nc = self.driven_centre();
        match self.side(p, q_ring) {
            Gear::Drive => (Gear::Drive, self.drive_sector(p[1].atan2(p[0]), phi)),
            Gear::Driven => {
                let g = (p[1] - nc[1]).atan2(p[0] - nc[0]);
                (Gear::Driven, self.driven_sector(g, phi))
            }
        }
    }

    /// Which side of the dividing curve a fluid point is on: in the lens the curve decides
    /// (inside `q_ring` is G's side), elsewhere the bore it lies in.
    fn side(&self, p: P2, q_ring: &[P2]) -> Gear {
        let in_g = self.in_bore(self.drive_centre(), p);
        let in_n = self.in_bore(self.driven_centre(), p);
        if in_g && in_n {
            if poly::point_in_ring(p, q_ring) {
                Gear::Drive
            } else {
                Gear::Driven
            }
        } else if in_g {
            Gear::Drive
        } else {
            Gear::Driven
        }
    }
}

/// Edge [p0, q0] cut at the points of `splits` on it (within 1e-10 m), in order from p0.
fn split_at(splits: &[P2], p0: P2, q0: P2, pieces: &mut Vec<(P2, P2)>) {
    let mut ts: Vec<f64> = splits
        .iter()
        .filter_map(|&s| {
            let (d, _, t) = poly::point_segment(s, p0, q0);
            (d < 1e-10 && t > 0.0 && t < 1.0).then_some(t)
        })
        .collect();
    ts.sort_by(f64::total_cmp);
    let mut prev = p0;
    for t in ts {
        let x = [p0[0] + t * (q0[0] - p0[0]), p0[1] + t * (q0[1] - p0[1])];
        pieces.push((prev, x));
        prev = x;
    }
    pieces.push((prev, q0));
}
