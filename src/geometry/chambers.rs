//! The chamber decomposition at one shaft angle, continuous by construction.
//!
//! * Housing: the union of the two bore disks (radius R = r_a + tip gap), as polygons with
//!   vertices at fixed angles (so that every region built from them shares the same arcs and
//!   the partition is exact to rounding).
//! * The lens (the overlap of the two disks) is split by a dividing curve from the outlet
//!   cusp to the inlet cusp. The curve is a chain of bodies ordered along the mesh: the
//!   outlet cusp, every tooth portion inside the other gear's bore (G and N alternating),
//!   the inlet cusp. Consecutive bodies are joined by their minimum-distance segment (the
//!   "link"), and the curve crosses each tooth portion through its material. A link is zero
//!   at a contact, so a pocket sealed by two contacts lies wholly on one side of the curve.
//!   A tooth portion is born at a cusp as a sliver (the tooth tip crossing the other bore
//!   next to the cusp) and dies the same way at the other cusp, so adding or removing its
//!   links moves the curve continuously: there is no distance threshold anywhere.
//! * Fluid on G's side of the curve (which includes G's bore disk outside the lens) is split
//!   into G's chambers by the rays through G's tooth centres; N's side likewise. Chambers
//!   whose sector does not reach the lens are built directly (gear outline + bore arc);
//!   the few that do are clipped with `geo` boolean operations.
//! * Every gear outline edge is attributed to the chamber that wets it (probe point just
//!   outside the edge), which gives the force and moment coefficients, and the groove
//!   wetted lengths.
//!
//! Backlash (single-flank contact). G drives, so the N tooth inside a G tooth space
//! touches G on its outlet side and faces the next G tooth across the backlash gap on its
//! inlet side; the links of the chain alternate driving contact, gap, driving contact, ...
//! The region between two driving contacts is G chamber k and N chamber k + o (o from
//! [`super::kinematics::coast_partner`]) joined through the gap. The gap is cut like any
//! other link, at its throat: between two involute coast flanks the minimum-distance
//! segment lies on the coast line of action and its length is the normal backlash
//! j cos(alpha_wt) (asserted in tests/geometry_backlash.rs). That is where the cut belongs:
//! with rigid walls and incompressible fluid the flow through the throat is minus the rate
//! of change of the volume bounded by the walls and the throat, so the lumped model
//! throttles the exchange at the right place and with the right area.
//!
//! Derivation of what the tables then give (equal gears, per unit width, per radian): a
//! gear surface sweeps (rho_2^2 - rho_1^2)/2 between two of its points at radii rho_1,
//! rho_2, and for a point at distance s from the pitch point rho_G^2 + rho_N^2 =
//! 2 (r_w^2 + s^2). So the pocket between driving contacts at s1 and s2 = s1 - p_bt
//! changes at the rate s1^2 - s2^2 (up to sign), G chamber k alone (driving contact at s1,
//! throat at the coast point c) at s1^2 - c^2, N chamber k + o at c^2 - s2^2. The pocket is
//! smallest with the contacts at +-p_bt/2 (the throat then at the pitch point), G chamber k
//! at |s1| = |c|, N chamber k + o at |s2| = |c|: the three minima fall at different angles,
//! so z (Vmax - Vmin)_G + z (Vmax - Vmin)_N exceeds z (Smax - Smin), S the pocket volume,
//! by about as much as with dual-flank contact (reference spur section +4.85 % on the
//! formula at zero backlash, +5.03 % at 0.05 mm, +5.61 % at 0.2 mm).
//! The single-flank formula 2 pi b (r_a^2 - r_w^2 - p_bt^2/12) is z (Smax - Smin): the
//! pocket vented as one volume at its own minimum, i.e. a gap that offers no resistance
//! ([`super::kinematics::single_flank_displacement`]: +0.68 % to +0.69 % on the formula
//! from 0 to 0.2 mm). For the chamber minima to coincide with the pocket's, the boundary between
//! the two chambers would have to pass fluid at the rate r_w^2 + (p_bt/2)^2 when the
//! pocket is smallest, like a cut p_bt/2 from the pitch point, while the throat sits at
//! the pitch point: such a boundary lies far outside the gap, cannot become the contact as
//! j -> 0 without a blend on the gap width, and would tell the hydraulics that no fluid
//! crosses the throat while b omega p_bt^2/4 does (about 60 cm3/s at 1500 rev/min on the
//! reference section: of order 50 bar across a 0.05 mm gap if nothing else vented it). The
//! hydraulic model with these tables decides how single-flank the pump behaves: at 2 bar
//! and 1500 rev/min the simulated delivery per revolution of the reference pump made spur
//! (beta = 0) is 16.14 cm3 at zero backlash (D of the tables 16.21), 15.98 at 0.05 mm,
//! 15.29 at 0.2 mm (single-flank displacement 15.13, formula 15.02). Pockets are never
//! merged: that would need a switch on the gap width, a discontinuity of the tables in the
//! shaft angle, which the integrator cannot step over cheaply.

use super::gear::GearPair;
use super::poly::{self, Body, RingPoint, P2};
use crate::config::{PortSide, PumpDefinition};
use crate::error::GeometryError;
use geo::{BooleanOps, BoundingRect, MultiPolygon};
use std::f64::consts::{PI, TAU};

/// Angular step of the bore polygons [rad] (0.25 deg: the chord sag is R * 2.4e-6).
const BORE_STEP: f64 = TAU / 1440.0;
/// Weight of the tie-break in the link objective (see [`poly::link`]).
const LINK_TIE_BREAK: f64 = 1e-3;

/// A relief groove in the plate plane, fixed frame \[m\]: a rectangle of the pump file or a
/// contour drawn in CAD.
#[derive(Debug, Clone)]
pub struct GrooveRect {
    /// Bounding box [x0, x1, y0, y1] (the groove itself when `drawn` is None).
    pub rect: [f64; 4],
    /// The drawn contour, counter-clockwise (`grooves[].dxf`).
    pub drawn: Option<Vec<P2>>,
    pub depth: f64,
    pub port: PortSide,
}

impl GrooveRect {
    /// The groove's outline, counter-clockwise.
    pub fn outline(&self) -> Vec<P2> {
        match &self.drawn {
            Some(r) => r.clone(),
            None => {
                let [x0, x1, y0, y1] = self.rect;
                vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
            }
        }
    }

    /// Length of segment [p, q] inside the groove.
    fn length_inside(&self, p: P2, q: P2) -> f64 {
        match &self.drawn {
            Some(r) => poly::segment_length_in_ring(p, q, r),
            None => poly::segment_length_in_rect(p, q, self.rect),
        }
    }
}

/// The plate-frame rectangle [x0, x1, y0, y1] \[m\] of a `[[grooves]]` rectangle given in
/// modules `[width, height, distance]` (thesis Table 7 W, h, d): centred on the midpoint
/// a/2 of the line of centres, from `distance` off it out to `distance + height`, on the
/// side of its port (outlet y > 0).
pub fn groove_rectangle(
    center_distance: f64,
    module: f64,
    wh_d: [f64; 3],
    port: PortSide,
) -> [f64; 4] {
    let [w, h, d] = wh_d;
    let (y0, y1) = (d * module, (d + h) * module);
    let half_w = 0.5 * w * module;
    let (y0, y1) = match port {
        PortSide::Outlet => (y0, y1),
        PortSide::Inlet => (-y1, -y0),
    };
    let mid = 0.5 * center_distance;
    [mid - half_w, mid + half_w, y0, y1]
}

/// The constant part of the decomposition: gears, bores, cusps, ports, grooves.
#[derive(Debug, Clone)]
pub struct Layout {
    pub pair: GearPair,
    pub outlet_cusp: P2,
    pub inlet_cusp: P2,
    /// Polar angle of the outlet cusp seen from G's centre \[rad\].
    pub cusp_angle: f64,
    pub inlet_opening: f64,
    pub outlet_opening: f64,
    pub grooves: Vec<GrooveRect>,
    /// Pitch point (a/2, 0): the tie-break reference of the links.
    pub bias: P2,
    /// Tooth 0 (body frame, centred on the +x axis) above the radius a - R, below which
    /// nothing of it ever enters the other bore: the bodies of the dividing chain.
    pub tooth_body: Vec<P2>,
}

/// What one chamber sees at one shaft angle (2D, per unit face width).
#[derive(Debug, Clone, Default)]
pub struct ChamberState {
    /// Fluid area \[m2\].
    pub area: f64,
    /// Bore arc length open to the inlet / outlet port, tip lands excluded \[m\].
    pub inlet_length: f64,
    pub outlet_length: f64,
    /// Per groove: (overlap area \[m2\], overlap perimeter \[m\], wetted gear-edge length inside
    /// the groove \[m\]).
    pub grooves: Vec<[f64; 3]>,
    /// Load per unit pressure per unit width on G: [Fx, Fy, M] [N/(Pa m), N m/(Pa m)].
    pub load_drive: [f64; 3],
    /// Same on N.
    pub load_driven: [f64; 3],
}

/// A mesh connection at one angle: the link between G chamber `drive` and N chamber
/// `driven`, of the given length \[m\].
#[derive(Debug, Clone, Copy)]
pub struct MeshLink {
    pub drive: usize,
    pub driven: usize,
    pub length: f64,
    pub from: P2,
    pub to: P2,
}

/// The decomposition at one shaft angle.
#[derive(Debug, Clone)]
pub struct Snapshot {
    pub phi: f64,
    pub drive: Vec<ChamberState>,
    pub driven: Vec<ChamberState>,
    /// Covered (sealing) length of each tooth's tip land, per gear \[m\].
    pub drive_tip_sealing: Vec<f64>,
    pub driven_tip_sealing: Vec<f64>,
    pub links: Vec<MeshLink>,
    /// Load of port pressures on gear surfaces outside every chamber [G, N] x [Fx, Fy, M]:
    /// zero with this housing (the chambers reach the bore everywhere), kept for the tables.
    pub inlet_load: [[f64; 3]; 2],
    pub outlet_load: [[f64; 3]; 2],
    /// Area where the two gear outlines overlap (interference check) \[m2\].
    pub overlap_area: f64,
    /// Regions of the chambers, when requested (for drawing and tests).
    pub regions: Option<Regions>,
}

/// Polygons of one snapshot, for drawing and for the partition test.
#[derive(Debug, Clone)]
pub struct Regions {
    pub drive: Vec<MultiPolygon<f64>>,
    pub driven: Vec<MultiPolygon<f64>>,
    pub drive_outline: Vec<P2>,
    pub driven_outline: Vec<P2>,
    /// The dividing curve from the outlet cusp to the inlet cusp.
    pub curve: Vec<P2>,
}

#[inline]
fn wrap_pi(a: f64) -> f64 {
    let x = (a + PI).rem_euclid(TAU) - PI;
    if x <= -PI {
        x + TAU
    } else {
        x
    }
}

/// Length of the overlap of [lo, hi] (any real numbers, hi >= lo, hi - lo < 2 pi) with
/// [a, b] taken modulo 2 pi.
fn periodic_overlap(lo: f64, hi: f64, a: f64, b: f64) -> f64 {
    if hi <= lo || b <= a {
        return 0.0;
    }
    let mut total = 0.0;
    let shift = ((lo - a) / TAU).floor();
    for k in -1..=2 {
        let s = (shift + k as f64) * TAU;
        let (x0, x1) = (a + s, b + s);
        total += (hi.min(x1) - lo.max(x0)).max(0.0);
    }
    total
}

/// The chain of teeth along the mesh at one shaft angle (see [`Layout::snapshot`]).
struct MeshChain {
    links: Vec<poly::Link>,
    /// The dividing curve from the outlet cusp to the inlet cusp.
    curve: Vec<P2>,
    /// The curve closed far on G's side: G's side of the lens is inside.
    q_ring: Vec<P2>,
    q_poly: MultiPolygon<f64>,
}

/// The chambers of both gears at one shaft angle, with whether each overlaps the lens and
/// its region.
struct Chambers {
    drive: Vec<ChamberState>,
    driven: Vec<ChamberState>,
    drive_mesh: Vec<bool>,
    driven_mesh: Vec<bool>,
    drive_regions: Vec<MultiPolygon<f64>>,
    driven_regions: Vec<MultiPolygon<f64>>,
}

impl Layout {
    pub fn new(pump: &PumpDefinition, pair: GearPair) -> Result<Self, GeometryError> {
        let a = pair.center_distance;
        let r = pair.bore_radius;
        // Outlet cusp: where G's bore polygon crosses x = a/2 (the N polygon is its mirror
        // image in that line, so the point is on both).
        let theta_true = (0.5 * a / r).acos();
        let j = (theta_true / BORE_STEP).floor();
        let p0 = bore_vertex([0.0, 0.0], j * BORE_STEP, r);
        let p1 = bore_vertex([0.0, 0.0], (j + 1.0) * BORE_STEP, r);
        let t = (0.5 * a - p0[0]) / (p1[0] - p0[0]);
        let yc = p0[1] + t * (p1[1] - p0[1]);
        let outlet_cusp = [0.5 * a, yc];
        let inlet_cusp = [0.5 * a, -yc];
        let cusp_angle = yc.atan2(0.5 * a);
        let si = pump.si();
        let inlet_opening = si.ports.inlet_opening;
        let outlet_opening = si.ports.outlet_opening;
        let min_open = cusp_angle + pair.profile.tip_half_angle;
        for (field, value) in [
            ("ports.inlet_opening_deg", inlet_opening),
            ("ports.outlet_opening_deg", outlet_opening),
        ] {
            if value <= min_open {
                return Err(GeometryError::Impossible(format!(
                    "`{field}` = {} deg must exceed the cusp angle plus half a tip land, {:.2} deg, \
                     for this gear pair",
                    value.to_degrees(),
                    min_open.to_degrees()
                )));
            }
        }
        let shaft_r = si.housing.shaft_radius;
        if shaft_r >= pair.root_radius {
            return Err(GeometryError::Impossible(format!(
                "`housing.shaft_diameter_mm` = {} must be below the root diameter {:.4} mm",
                pump.housing.shaft_diameter_mm,
                2e3 * pair.root_radius
            )));
        }
        let m = pair.normal_module;
        let mut grooves = Vec::with_capacity(pump.grooves.len());
        for (index, g) in pump.grooves.iter().enumerate() {
            let (rect, drawn) = match super::dxf_input::drawn_groove(pump, index, &pair)? {
                Some(ring) => {
                    let mut b = [
                        f64::INFINITY,
                        f64::NEG_INFINITY,
                        f64::INFINITY,
                        f64::NEG_INFINITY,
                    ];
                    for p in &ring {
                        b = [
                            b[0].min(p[0]),
                            b[1].max(p[0]),
                            b[2].min(p[1]),
                            b[3].max(p[1]),
                        ];
                    }
                    (b, Some(ring))
                }
                None => {
                    let [w, h, d] = g.rectangle_modules().ok_or_else(|| {
                        GeometryError::Impossible(format!(
                            "grooves[{index}] is neither a rectangle nor a drawing"
                        ))
                    })?;
                    (groove_rectangle(a, m, [w, h, d], g.port), None)
                }
            };
            grooves.push(GrooveRect {
                rect,
                drawn,
                depth: si.grooves[index].depth,
                port: g.port,
            });
        }
        let tooth_body = truncated_tooth(&pair, pair.center_distance - r)?;
        Ok(Layout {
            tooth_body,
            pair,
            outlet_cusp,
            inlet_cusp,
            cusp_angle,
            inlet_opening,
            outlet_opening,
            grooves,
            bias: [0.5 * a, 0.0],
        })
    }

    fn drive_centre(&self) -> P2 {
        [0.0, 0.0]
    }

    fn driven_centre(&self) -> P2 {
        [self.pair.center_distance, 0.0]
    }

    /// The bore polygon of a gear, vertices at angles j * BORE_STEP about its centre.
    pub fn bore_polygon(&self, centre: P2) -> Vec<P2> {
        (0..1440)
            .map(|j| bore_vertex(centre, j as f64 * BORE_STEP, self.pair.bore_radius))
            .collect()
    }

    /// Point of a bore polygon on the ray at angle theta from its centre.
    fn bore_point(&self, centre: P2, theta: f64) -> P2 {
        let j = (theta / BORE_STEP).floor();
        let mid = (j + 0.5) * BORE_STEP;
        let rr = self.pair.bore_radius * (0.5 * BORE_STEP).cos() / (theta - mid).cos();
        [centre[0] + rr * theta.cos(), centre[1] + rr * theta.sin()]
    }

    /// Bore arc from angle `from` down to angle `to` (from > to), both ends on the rays.
    fn bore_arc_down(&self, centre: P2, from: f64, to: f64, out: &mut Vec<P2>) {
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
    fn bore_fan(&self, centre: P2, dir: f64, half: f64) -> Vec<P2> {
        let mut ring = vec![centre];
        self.bore_arc_down(centre, dir + half, dir - half, &mut ring);
        ring.reverse();
        ring
    }

    /// G chamber index of a fluid point at polar angle `theta` about G at shaft angle phi.
    #[inline]
    fn drive_sector(&self, theta: f64, phi: f64) -> usize {
        let p = self.pair.profile.pitch();
        let z = self.pair.teeth as i64;
        // chamber k spans body angles ((k-1) p, k p); body = fixed + phi.
        (((theta + phi) / p).floor() as i64 + 1).rem_euclid(z) as usize
    }

    /// N chamber index of a fluid point at polar angle `gamma` about N.
    #[inline]
    fn driven_sector(&self, gamma: f64, phi: f64) -> usize {
        let p = self.pair.profile.pitch();
        let z = self.pair.teeth as i64;
        // chamber k spans fixed angles (-k p + c, -(k-1) p + c), c = phi + offset.
        let c = phi + self.pair.driven_offset;
        (((c - gamma) / p).floor() as i64 + 1).rem_euclid(z) as usize
    }

    /// Which side of the dividing curve a fluid point is on: in the lens the curve decides
    /// (inside `q_ring` is G's side), elsewhere the bore it lies in.
    fn side(&self, p: P2, q_ring: &[P2]) -> super::Gear {
        let in_g = self.in_bore(self.drive_centre(), p);
        let in_n = self.in_bore(self.driven_centre(), p);
        if in_g && in_n {
            if poly::point_in_ring(p, q_ring) {
                super::Gear::Drive
            } else {
                super::Gear::Driven
            }
        } else if in_g {
            super::Gear::Drive
        } else {
            super::Gear::Driven
        }
    }

    /// Inside a bore polygon (exact for the polygon: radius R cos(d/2) / cos(theta - mid)).
    fn in_bore(&self, centre: P2, p: P2) -> bool {
        let (dx, dy) = (p[0] - centre[0], p[1] - centre[1]);
        let theta = dy.atan2(dx);
        let j = (theta / BORE_STEP).floor();
        let mid = (j + 0.5) * BORE_STEP;
        let rr = self.pair.bore_radius * (0.5 * BORE_STEP).cos() / (theta - mid).cos();
        dx.hypot(dy) < rr
    }

    /// The part of segment [a, b] inside the lens (both bores, true circles): its length
    /// and midpoint, or None.
    fn clip_to_lens(&self, a: P2, b: P2) -> Option<(f64, P2)> {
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

    /// The decomposition at shaft angle phi. `keep_regions` keeps the polygons.
    pub fn snapshot(&self, phi: f64, keep_regions: bool) -> Snapshot {
        let pair = &self.pair;
        let g_out = pair.placed_outline(super::Gear::Drive, phi, 0.0);
        let n_out = pair.placed_outline(super::Gear::Driven, phi, 0.0);
        let MeshChain {
            links,
            curve,
            q_ring,
            q_poly,
        } = self.mesh_chain(phi);
        let (cut_drive, cut_driven, overlap_area) = self.mesh_cuts(phi, &q_poly);
        let Chambers {
            mut drive,
            mut driven,
            drive_mesh,
            driven_mesh,
            drive_regions,
            driven_regions,
        } = self.chambers(phi, [&g_out, &n_out], [&cut_drive, &cut_driven]);
        self.edge_loads(
            phi,
            [&g_out, &n_out],
            &links,
            &q_ring,
            [&drive_mesh, &driven_mesh],
            [&mut drive, &mut driven],
        );
        let (drive_tip_sealing, driven_tip_sealing) = self.tip_sealing(phi);
        let mesh_links = self.mesh_links(phi, &links, &q_ring);
        let regions = keep_regions.then(|| Regions {
            drive: drive_regions,
            driven: driven_regions,
            drive_outline: g_out.clone(),
            driven_outline: n_out.clone(),
            curve,
        });
        Snapshot {
            phi,
            drive,
            driven,
            drive_tip_sealing,
            driven_tip_sealing,
            links: mesh_links,
            inlet_load: [[0.0; 3]; 2],
            outlet_load: [[0.0; 3]; 2],
            overlap_area,
            regions,
        }
    }

    /// The chain of teeth along the mesh, its links and the dividing curve from the outlet
    /// cusp to the inlet cusp, closed into `q_ring` (G's side of the lens is inside it).
    fn mesh_chain(&self, phi: f64) -> MeshChain {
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
    fn mesh_cuts(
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
        let local = |gear: super::Gear, centre: P2| {
            let mut ring = vec![centre];
            ring.extend(pair.placed_window(gear, phi, 0.0, fan_half + pitch));
            MultiPolygon::new(vec![poly::polygon(&ring)])
        };
        let drive_mat = local(super::Gear::Drive, gc).intersection(&n_fan);
        let driven_mat = local(super::Gear::Driven, nc).intersection(&g_fan);
        let overlap_area = poly::mp_area(&drive_mat.intersection(&driven_mat));
        // Removed from G's sectors: N's side of the lens and N's teeth in G's bore.
        let cut_drive = n_fan.difference(q_poly).union(&driven_mat);
        let cut_driven = g_fan.intersection(q_poly).union(&drive_mat);
        (cut_drive, cut_driven, overlap_area)
    }

    /// The chambers of both gears: areas, port-opening lengths and groove overlaps.
    fn chambers(
        &self,
        phi: f64,
        [g_out, n_out]: [&[P2]; 2],
        [cut_drive, cut_driven]: [&MultiPolygon<f64>; 2],
    ) -> Chambers {
        let pair = &self.pair;
        let z = pair.teeth;
        let pitch = pair.profile.pitch();
        let per = pair.profile.vertices.len() / z;
        let gc = self.drive_centre();
        let nc = self.driven_centre();
        let r_bore = pair.bore_radius;
        let theta_c = self.cusp_angle;
        let psi_a = pair.profile.tip_half_angle;
        let nv = g_out.len();
        // --- chambers ---
        // Zero-width slivers left where the curve runs along a tooth surface are dropped.
        let tiny = 1e-12 * pair.normal_module.powi(2);
        let lens_overlap = |lo: f64, hi: f64| periodic_overlap(lo, hi, -theta_c, theta_c) > 0.0;
        let mut drive: Vec<ChamberState> = vec![ChamberState::default(); z];
        let mut driven: Vec<ChamberState> = vec![ChamberState::default(); z];
        let mut drive_mesh = vec![false; z];
        let mut driven_mesh = vec![false; z];
        let mut drive_regions: Vec<MultiPolygon<f64>> = Vec::with_capacity(z);
        let mut driven_regions: Vec<MultiPolygon<f64>> = Vec::with_capacity(z);
        let groove_polys: Vec<MultiPolygon<f64>> = self
            .grooves
            .iter()
            .map(|g| MultiPolygon::new(vec![poly::polygon(&g.outline())]))
            .collect();
        for k in 0..z {
            // G chamber k: between G's teeth k-1 and k (fixed angles lo < hi).
            let hi = pair.drive_tooth_angle(k, phi);
            let lo = hi - pitch;
            let mut ring: Vec<P2> = Vec::with_capacity(per + 200);
            let start = pair.profile.tip_mid[(k + z - 1) % z];
            for i in 0..=per {
                ring.push(g_out[(start + i) % nv]);
            }
            self.bore_arc_down(gc, hi, lo, &mut ring);
            let mesh = lens_overlap(lo, hi);
            drive_mesh[k] = mesh;
            let sector = MultiPolygon::new(vec![poly::polygon(&ring)]);
            let region = if mesh {
                clean(sector.difference(cut_drive), tiny)
            } else {
                sector
            };
            let st = &mut drive[k];
            st.area = if mesh {
                poly::mp_area(&region)
            } else {
                poly::ring_area(&ring).abs()
            };
            let (a0, a1) = (lo + psi_a, hi - psi_a);
            st.outlet_length = r_bore * periodic_overlap(a0, a1, theta_c, self.outlet_opening);
            st.inlet_length = r_bore * periodic_overlap(a0, a1, -self.inlet_opening, -theta_c);
            st.grooves = self.groove_overlaps(&region, &groove_polys);
            drive_regions.push(region);

            // N chamber k: between N's teeth k (fixed angle lo) and k-1 (lo + pitch).
            let lo = pair.driven_tooth_angle(k, phi);
            let hi = lo + pitch;
            let mut ring: Vec<P2> = Vec::with_capacity(per + 200);
            // N tooth k is profile tooth (z - k) mod z.
            let start = pair.profile.tip_mid[(z - k) % z];
            for i in 0..=per {
                ring.push(n_out[(start + i) % nv]);
            }
            self.bore_arc_down(nc, hi, lo, &mut ring);
            // mirrored angles mu = pi - gamma
            let (mlo, mhi) = (PI - hi, PI - lo);
            let mesh = lens_overlap(mlo, mhi);
            driven_mesh[k] = mesh;
            let sector = MultiPolygon::new(vec![poly::polygon(&ring)]);
            let region = if mesh {
                clean(sector.difference(cut_driven), tiny)
            } else {
                sector
            };
            let st = &mut driven[k];
            st.area = if mesh {
                poly::mp_area(&region)
            } else {
                poly::ring_area(&ring).abs()
            };
            let (a0, a1) = (mlo + psi_a, mhi - psi_a);
            st.outlet_length = r_bore * periodic_overlap(a0, a1, theta_c, self.outlet_opening);
            st.inlet_length = r_bore * periodic_overlap(a0, a1, -self.inlet_opening, -theta_c);
            st.grooves = self.groove_overlaps(&region, &groove_polys);
            driven_regions.push(region);
        }
        Chambers {
            drive,
            driven,
            drive_mesh,
            driven_mesh,
            drive_regions,
            driven_regions,
        }
    }

    /// Loads and groove wetted lengths of the chambers from the outline edges.
    fn edge_loads(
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
        for (gear, outline, centre) in [
            (super::Gear::Drive, g_out, gc),
            (super::Gear::Driven, n_out, nc),
        ] {
            for i in 0..nv {
                let p0 = outline[i];
                let q0 = outline[(i + 1) % nv];
                let mid0 = [0.5 * (p0[0] + q0[0]), 0.5 * (p0[1] + q0[1])];
                let own = (mid0[1] - centre[1]).atan2(mid0[0] - centre[0]);
                let own_sector = match gear {
                    super::Gear::Drive => self.drive_sector(own, phi),
                    super::Gear::Driven => self.driven_sector(own, phi),
                };
                let in_mesh = match gear {
                    super::Gear::Drive => drive_mesh[own_sector],
                    super::Gear::Driven => driven_mesh[own_sector],
                };
                pieces.clear();
                if in_mesh {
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
                        match self.side(probe, q_ring) {
                            super::Gear::Drive => (
                                super::Gear::Drive,
                                self.drive_sector(probe[1].atan2(probe[0]), phi),
                            ),
                            super::Gear::Driven => {
                                let g = (probe[1] - nc[1]).atan2(probe[0] - nc[0]);
                                (super::Gear::Driven, self.driven_sector(g, phi))
                            }
                        }
                    };
                    // -n ds with n = (dy, -dx)/len outward: force per unit pressure and width.
                    let f = [-dy, dx];
                    let rp = [p[0] - centre[0], p[1] - centre[1]];
                    let rq = [q[0] - centre[0], q[1] - centre[1]];
                    let m =
                        0.5 * ((rq[0] * rq[0] + rq[1] * rq[1]) - (rp[0] * rp[0] + rp[1] * rp[1]));
                    let st = match target_gear {
                        super::Gear::Drive => &mut drive[index],
                        super::Gear::Driven => &mut driven[index],
                    };
                    let load = match gear {
                        super::Gear::Drive => &mut st.load_drive,
                        super::Gear::Driven => &mut st.load_driven,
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
    fn tip_sealing(&self, phi: f64) -> (Vec<f64>, Vec<f64>) {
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

    /// Mesh connections: the part of each link inside the lens separates a G chamber from
    /// an N chamber.
    fn mesh_links(&self, phi: f64, links: &[poly::Link], q_ring: &[P2]) -> Vec<MeshLink> {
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

    fn groove_overlaps(
        &self,
        region: &MultiPolygon<f64>,
        grooves: &[MultiPolygon<f64>],
    ) -> Vec<[f64; 3]> {
        let bb = region.bounding_rect();
        self.grooves
            .iter()
            .zip(grooves)
            .map(|(g, gp)| {
                let [x0, x1, y0, y1] = g.rect;
                let touches = bb.is_some_and(|b| {
                    b.min().x < x1 && b.max().x > x0 && b.min().y < y1 && b.max().y > y0
                });
                if !touches {
                    return [0.0; 3];
                }
                let ov = region.intersection(gp);
                [poly::mp_area(&ov), poly::mp_perimeter(&ov), 0.0]
            })
            .collect()
    }
}

/// Tooth 0 of the profile above radius `cut` (closed by an arc at `cut` inside the tooth).
fn truncated_tooth(pair: &GearPair, cut: f64) -> Result<Vec<P2>, GeometryError> {
    let prof = &pair.profile;
    if cut <= prof.root_radius {
        return Err(GeometryError::Impossible(format!(
            "the tip gap {:.1} um is not smaller than the tip clearance {:.1} um: a tooth tip would              reach the mating gear's root circle inside the bore (raise `gears.tip_clearance_coefficient`              or lower `housing.tip_gap_um`)",
            (pair.bore_radius - pair.tip_radius) * 1e6,
            (pair.center_distance - pair.tip_radius - prof.root_radius) * 1e6
        )));
    }
    let (start, end) = prof.tooth_range(0);
    let v = &prof.vertices;
    let n = v.len();
    let r = |p: P2| p[0].hypot(p[1]);
    let mut out: Vec<P2> = Vec::new();
    let mut crossings: Vec<P2> = Vec::new();
    for i in start..end {
        let p = v[i % n];
        let q = v[(i + 1) % n];
        let (rp, rq) = (r(p), r(q));
        if (rp - cut) * (rq - cut) < 0.0 {
            // radius along a short edge is monotone enough: bisect for the crossing
            let (mut lo, mut hi) = (0.0, 1.0);
            for _ in 0..60 {
                let t = 0.5 * (lo + hi);
                let x = [p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])];
                if (r(x) - cut) * (rp - cut) > 0.0 {
                    lo = t;
                } else {
                    hi = t;
                }
            }
            let t = 0.5 * (lo + hi);
            let x = [p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])];
            crossings.push(x);
            out.push(x);
        }
        if rq > cut && i + 1 < end {
            out.push(q);
        }
    }
    if crossings.len() != 2 {
        return Err(GeometryError::Impossible(format!(
            "the tooth outline crosses the radius {:.4} mm {} times (expected 2)",
            cut * 1e3,
            crossings.len()
        )));
    }
    // Close along the arc at `cut` from the upper crossing back to the lower one.
    let a0 = crossings[1][1].atan2(crossings[1][0]);
    let a1 = crossings[0][1].atan2(crossings[0][0]);
    let steps = 8;
    for k in 1..steps {
        let a = a0 + (a1 - a0) * k as f64 / steps as f64;
        out.push([cut * a.cos(), cut * a.sin()]);
    }
    Ok(out)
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

fn bore_vertex(centre: P2, theta: f64, r: f64) -> P2 {
    [centre[0] + r * theta.cos(), centre[1] + r * theta.sin()]
}
