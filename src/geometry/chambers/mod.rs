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
//! [`crate::geometry::kinematics::coast_partner`]) joined through the gap. The gap is cut like any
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
//! ([`crate::geometry::kinematics::single_flank_displacement`]: +0.68 % to +0.69 % on the formula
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
//!
//! * [`layout`]: the constant part (cusps, ports, grooves, the tooth bodies of the chain);
//! * [`bore`]: the bore polygons and the lens where the two bores overlap;
//! * [`mesh`]: the dividing curve through the mesh, what it cuts from each gear, the mesh
//!   connections;
//! * [`sectors`]: the chambers between consecutive teeth: areas, port openings, grooves;
//! * [`edges`]: the gear outline edges given to the chambers that wet them (loads, groove
//!   wetted lengths) and the tip lands' sealing lengths;
//! * [`grooves`]: the relief grooves in the plate plane.

mod bore;
mod edges;
mod grooves;
mod layout;
mod mesh;
mod sectors;

pub use grooves::{groove_rectangle, GrooveRect};

use super::gear::GearPair;
use super::poly::P2;
use geo::MultiPolygon;
use mesh::MeshChain;
use sectors::Chambers;
use std::f64::consts::{PI, TAU};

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

impl Layout {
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
}
