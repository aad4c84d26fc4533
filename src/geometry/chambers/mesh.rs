//! The dividing curve through the mesh: the chain of teeth from the outlet cusp to the
//! inlet cusp joined by their links, what it cuts from each gear's sectors, and the mesh
//! connections between G and N chambers.

use super::{wrap_pi, Layout, MeshLink};
use crate::geometry::poly::{self, Body, RingPoint, P2};
use crate::geometry::Gear;
use geo::{BooleanOps, MultiPolygon};
use std::f64::consts::PI;

/// Weight of the tie-break in the link objective (see [`poly::link`]).
const LINK_TIE_BREAK: f64 = 1e-3;

/// The chain of teeth along the mesh at one shaft angle (see [`Layout::snapshot`]).
pub(super) struct MeshChain {
    pub links: Vec<poly::Link>,
    /// The dividing curve from the outlet cusp to the inlet cusp.
    pub curve: Vec<P2>,
    /// The curve closed far on G's side: G's side of the lens is inside.
    pub q_ring: Vec<P2>,
    pub q_poly: MultiPolygon<f64>,
}

impl Layout {
    /// The chain of teeth along the mesh, its links and the dividing curve from the outlet
    /// cusp to the inlet cusp, closed into `q_ring` (G's side of the lens is inside it).
    pub(super) fn mesh_chain(&self, phi: f64) -> MeshChain {
        let pair = &self.pair;
        let z = pair.teeth;
        let pitch = pair.profile.pitch();
        let gc = self.drive_centre();
        let nc = self.driven_centre();
        let r_bore = pair.bore_radius;
        let theta_c = self.cusp_angle;
        let psi_a = pair.profile.tip_half_angle;
        // --- the chain of teeth along the mesh ---
        // Every tooth whose centre is within `window` of the line of centres, cut below the
        // radius a - R (nothing below it ever enters the other bore, and the cut keeps the
        // roots out of the links). The window is wide enough that a tooth joins or leaves
        // the chain only far outside the lens, where the curve does not matter: inside the
        // lens the curve then moves continuously with the teeth.
        let window = theta_c + 1.5 * pitch + psi_a;
        let mut bodies: Vec<(f64, Vec<P2>)> = Vec::new();
        let place = |ring: &[P2], centre: P2, angle: f64| -> Vec<P2> {
            let (s, c) = angle.sin_cos();
            ring.iter()
                .map(|p| {
                    [
                        centre[0] + c * p[0] - s * p[1],
                        centre[1] + s * p[0] + c * p[1],
                    ]
                })
                .collect()
        };
        for j in 0..z {
            let beta = wrap_pi(pair.drive_tooth_angle(j, phi));
            if beta.abs() < window {
                bodies.push((beta, place(&self.tooth_body, gc, beta)));
            }
            let gamma = j as f64 * pitch + phi + pair.driven_offset;
            let mu = wrap_pi(PI - gamma);
            if mu.abs() < window {
                bodies.push((mu, place(&self.tooth_body, nc, gamma)));
            }
        }
        // Top (outlet side) first.
        bodies.sort_by(|a, b| b.0.total_cmp(&a.0));
        let chain: Vec<Body> = bodies.into_iter().map(|b| Body::Ring(b.1)).collect();
        let links: Vec<poly::Link> = chain
            .windows(2)
            .map(|w| poly::link(&w[0], &w[1], self.bias, LINK_TIE_BREAK))
            .collect();
        let mut curve: Vec<P2> = Vec::new();
        for (i, body) in chain.iter().enumerate() {
            if let Body::Ring(r) = body {
                if i == 0 {
                    curve.push(links[0].a.p);
                } else if i + 1 == chain.len() {
                    curve.push(links[i - 1].b.p);
                } else {
                    let entry: RingPoint = links[i - 1].b;
                    let exit: RingPoint = links[i].a;
                    curve.extend(poly::ring_walk(r, entry, exit));
                }
            }
        }
        let far = 4.0 * r_bore + pair.center_distance;
        let first = curve[0];
        let last = *curve.last().unwrap();
        let mut q_ring = vec![[first[0], far]];
        q_ring.extend(curve.iter().copied());
        q_ring.push([last[0], -far]);
        q_ring.push([-far, -far]);
        q_ring.push([-far, far]);
        let q_poly = MultiPolygon::new(vec![poly::polygon(&q_ring)]);
        MeshChain {
            links,
            curve,
            q_ring,
            q_poly,
        }
    }

    /// What is cut from each gear's sectors near the mesh (the other gear's side of the lens
    /// and its teeth inside the bore), and the area where the two gears' materials overlap.
    pub(super) fn mesh_cuts(
        &self,
        phi: f64,
        q_poly: &MultiPolygon<f64>,
    ) -> (MultiPolygon<f64>, MultiPolygon<f64>, f64) {
        let pair = &self.pair;
        let pitch = pair.profile.pitch();
        let gc = self.drive_centre();
        let nc = self.driven_centre();
        let theta_c = self.cusp_angle;
        // --- the other gear's material and far side inside each bore, near the mesh ---
        let fan_half = theta_c + 0.3;
        let n_fan = MultiPolygon::new(vec![poly::polygon(&self.bore_fan(nc, PI, fan_half))]);
        let g_fan = MultiPolygon::new(vec![poly::polygon(&self.bore_fan(gc, 0.0, fan_half))]);
        let local = |gear: Gear, centre: P2| {
            let mut ring = vec![centre];
            ring.extend(pair.placed_window(gear, phi, 0.0, fan_half + pitch));
            MultiPolygon::new(vec![poly::polygon(&ring)])
        };
        let drive_mat = local(Gear::Drive, gc).intersection(&n_fan);
        let driven_mat = local(Gear::Driven, nc).intersection(&g_fan);
        let overlap_area = poly::mp_area(&drive_mat.intersection(&driven_mat));
        // Removed from G's sectors: N's side of the lens and N's teeth in G's bore.
        let cut_drive = n_fan.difference(q_poly).union(&driven_mat);
        let cut_driven = g_fan.intersection(q_poly).union(&drive_mat);
        (cut_drive, cut_driven, overlap_area)
    }

    /// Mesh connections: the part of each link inside the lens separates a G chamber from
    /// an N chamber.
    pub(super) fn mesh_links(
        &self,
        phi: f64,
        links: &[poly::Link],
        q_ring: &[P2],
    ) -> Vec<MeshLink> {
        let gc = self.drive_centre();
        let nc = self.driven_centre();
        let eps = 1e-6 * self.pair.normal_module;
        // --- mesh connections: the part of each link inside the lens separates a G
        // chamber from an N chamber ---
        let mut mesh_links = Vec::with_capacity(links.len());
        for l in links {
            let (a, b) = (l.a.p, l.b.p);
            let (length, mid) = if l.length == 0.0 {
                if !(self.in_bore(gc, a) && self.in_bore(nc, a)) {
                    continue;
                }
                (0.0, a)
            } else {
                match self.clip_to_lens(a, b) {
                    Some(x) => x,
                    None => continue,
                }
            };
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let len = dx.hypot(dy);
            let (nx, ny) = if len > 0.0 {
                (-dy / len, dx / len)
            } else {
                (1.0, 0.0)
            };
            let p1 = [mid[0] + eps * nx, mid[1] + eps * ny];
            let p2 = [mid[0] - eps * nx, mid[1] - eps * ny];
            let (pg, pn) = if poly::point_in_ring(p1, q_ring) {
                (p1, p2)
            } else {
                (p2, p1)
            };
            mesh_links.push(MeshLink {
                drive: self.drive_sector(pg[1].atan2(pg[0]), phi),
                driven: self.driven_sector((pn[1] - nc[1]).atan2(pn[0] - nc[0]), phi),
                length,
                from: a,
                to: b,
            });
        }
        mesh_links
    }
}
