//! Gear loads and shaft torque (thesis III.2.4, Eq. 12-73).
//!
//! Evaluated from the chamber pressures at one shaft angle: never inside the right-hand side
//! of the integrator, only at the communication points and at the uniform-angle samples of
//! the revolution tracker (see `model`).
//!
//! # What is computed, per gear (fixed frame of `geometry::tables`, moments CCW positive
//! about the gear's own centre)
//!
//! * Pressure force, moment and axial force (Eq. 14-28, 43-50, 60-62): sums of p times the
//!   coefficient tables of every chamber and port. The tables integrate the pressure over the
//!   real wetted outline (in and out of the meshing zone alike, face-width integrals for
//!   helical gears), so the thesis's projected-area formulas and their cos(beta) factors
//!   are not needed: the x/y components of a pressure load on a helicoid are its transverse
//!   projections already.
//! * Tip friction (Eq. 29-31, forces Eq. 51-52): shear of the Couette-Poiseuille tip flow on
//!   the covered tip land, with the local tip gap of `Network::tip_gap` (so the gear-centre
//!   offsets of the micromotion loop act here too). The force is tangential at the tooth tip,
//!   against the motion when positive. Its Poiseuille part b h/2 dp fades out linearly below
//!   5 % of the land, like the leakage conductance.
//! * Side friction (Eq. 33-37, forces Eq. 53-54): both lateral gaps. Pressure part of Eq. 33
//!   summed over the slices of a tooth: sum_n (h/2) (dp/l_n) l_n b_slice = (h/2) dp (r_a - r_f),
//!   moment (h/2) dp (r_a^2 - r_f^2) / 2 per face; tangential at the tooth. Summed over the
//!   gear's teeth these moments cancel exactly (the chambers' pressure differences telescope
//!   round the gear), so the gear's side moment is the Couette part alone. Couette part:
//!   mu omega / h times the polar moment of the tooth faces, I_tooth = A_tooth (r_a^2 + r_f^2)/2
//!   (exact for an annular sector, an approximation for the tapering tooth; A_tooth from the
//!   chamber volume outside the mesh). Its net force vanishes by symmetry (z equal teeth).
//! * Radial friction (Eq. 38-41, forces Eq. 55-59): Couette part over the annulus from the
//!   drain (shaft) radius r_s to the root radius r_f, integrated exactly,
//!   2 faces x mu omega / h x (2 pi / z) (r_f^4 - r_s^4) / 4 per chamber (Eq. 39-40 take the
//!   mid radius); it has no net force. Poiseuille part: wall shear (h/2) (p_i - p_drain) / L
//!   over the chamber's sector (pi / z)(r_f^2 - r_s^2) on both faces, radially inward (the
//!   direction of the leak). L is the radial length r_f - r_s of the path (Eq. 56 prints an
//!   arc length, which is the path's width in Eq. 8; the pressure gradient is radial).
//! * Teeth contact (Eq. 63-66): the driven gear N is in quasi-static moment balance (gear
//!   inertia neglected: exact at constant speed), so the contact force along the transverse
//!   line of action is F_t = -(M_p,N + M_f,N) / r_b (Eq. 63 with r_b = r_w cos alpha_w, the
//!   working values; positive when G drives N through its drive flanks). Line of action:
//!   through the pitch point (r_w, 0), force on N along (sin alpha_w, -cos alpha_w), on G the
//!   opposite (Eq. 64-65). Helical gears: the flank normal lies on the base-cylinder tangent
//!   plane, so the axial component is F_t tan(beta_b) with tan(beta_b) = r_b Delta / b. The
//!   thesis multiplies the transverse components by cos(beta) (Eq. 64-65), which would leave
//!   the driven gear's moment unbalanced; here F_t is the transverse component itself.
//!   Sign of the axial components: for any load normal to a helicoid of twist rate tau
//!   (section angle = theta_0 + tau z), F_z = -tau M_z; G has tau = -Delta/b, N +Delta/b
//!   (the same relation the Surface Tool uses for the pressure's axial coefficients).
//! * Totals (Eq. 42, 67-73): sums of the above; radial magnitude, direction, and the polar
//!   angle of the 3D resultant.
//!
//! # Cost of an evaluation (benches/loads.rs)
//!
//! The tables are laid out for this use when the pitch is a whole number q of samples
//! (what `build_tables` makes): chamber k reads the reference tables k pitches earlier, at
//! the same fraction as chamber 0, so one `locate` serves every chamber, and the z samples a
//! fraction needs sit in one contiguous row (`Layout::Folded`). Linear interpolation is
//! linear in the samples, so the pressure-weighted sums are formed over the two rows and
//! the fraction applied once; the cross-gear coefficients, zero away from the mesh, are
//! stored only where they are not. One `sin_cos` of the shaft angle gives every tooth
//! direction (rotations by whole pitches, the helix's half shift and N's offset are
//! constants). The tip gaps and sealing lengths are the RHS's own cubic (`SmoothTable`
//! nodes), evaluated with the basis functions shared by all teeth. Results agree with a
//! per-chamber lookup to round-off (unit test); other samplings use that lookup.
//! With [`ShaftLosses`], the contacts of the teeth are found once per evaluation and read
//! by both passes of N's balance (`MeshFriction::at`); what remains per contact and pass
//! is Benedict & Kelley's log10, whose argument depends on the force of the pass. The
//! bearings' friction takes the eccentricity alone (no attitude angle, no load direction).
//!
//! # Shaft torque (Eq. 12-13)
//!
//! Moment balance of G with the contact reaction: T = M_p,G + M_f,G - M_p,N - M_f,N, with
//! the friction moments CCW positive (G turns clockwise, so its friction moment is positive,
//! N's negative). With [`ShaftLosses`] (what `PumpModel` uses) Eq. 12 adds the journal
//! bearings' friction (M_bear, `bearing::BearingTable::friction_torque`, four bearings) and
//! the sliding friction of the teeth contact (M_EHL, `mesh_friction`); the moments of both
//! on N enter N's balance and so the contact force (see `LoadModel::add_losses`).
//!
//! Churning (M_churn of Eq. 12) is left out: the published churning models (Changenet &
//! Velex, J. Mech. Design 129, 2007; Seetharaman & Kahraman, J. Tribol. 131, 2009; the
//! dip-lubrication term of ISO/TR 14179-2) are for gears partly immersed in a sump, fitted
//! with a free surface and immersion depths up to about the pitch radius. The pump's gears
//! run flooded in a sealed housing with gaps of 10-20 um: no free surface, and the drag of
//! the faces and tips on the housing is the gap friction above. Neglected and named in the
//! CLI output: churning, mixed friction of bearings and teeth, the gears' inertia.
//!
//! # Derived constants (one place; all from the surface tables and the pump file)
//!
//! | name | unit | source | description |
//! |---|---|---|---|
//! | `base_radius` | m | r_w cos alpha_w | moment arm of the contact force |
//! | `line_of_action` | - | (sin alpha_w, -cos alpha_w) | direction of the force on N |
//! | `axial_per_transverse` | - | r_b Delta / b | tan(beta_b), axial / transverse contact force |
//! | `twist` | 1/m | Delta / b | shaft-angle twist of the sections per depth |
//! | `tooth_polar_moment` | m^4 | A_tooth (r_a^2 + r_f^2) / 2 | polar moment of one tooth face |
//! | `sector_polar_moment` | m^4 | (2 pi / z)(r_f^4 - r_s^4) / 4 | polar moment of one root sector |
//! | `sector_area` | m2 | (pi / z)(r_f^2 - r_s^2) | area of one root sector |

use super::mesh_friction::{MeshFriction, MeshFrictionMoments};
use super::micromotion::Bearings;
use crate::fluid::Fluid;
use crate::geometry::{Gear, LoadCoefficients, PeriodicTable, SurfaceTables};
use crate::hydraulics::{Network, Operating, SmoothTable};
use serde::{Deserialize, Serialize};

/// Teeth per gear up to which the load evaluation keeps its per-tooth scratch on the stack
/// (pump definitions allow 6 to 40; above this the scratch is allocated). Small because
/// the scratch is zeroed at every call: for 40 teeth that memset was ~6 % of an
/// evaluation of a 12-tooth pump.
const STACK_TEETH: usize = 16;

/// The loads on one gear at one instant (fixed frame; forces \[N\], moments [N m] CCW positive
/// about the gear's own centre, axial forces +z towards the rear plate).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct GearLoads {
    /// Pressure force (Eq. 43-50) \[N\].
    pub pressure_force: [f64; 2],
    /// Pressure moment (Eq. 14-21) [N m].
    pub pressure_moment: f64,
    /// Axial pressure force (Eq. 60-62) \[N\].
    pub pressure_axial: f64,
    /// Tip friction force (Eq. 51-52) \[N\] and moment (Eq. 29-31) [N m].
    pub tip_friction_force: [f64; 2],
    pub tip_friction_moment: f64,
    /// Side friction force (Eq. 53-54) \[N\] and moment (Eq. 33-37) [N m], both plates.
    pub side_friction_force: [f64; 2],
    pub side_friction_moment: f64,
    /// Radial-leakage friction force (Eq. 55-59) \[N\] and moment (Eq. 38-41) [N m].
    pub radial_friction_force: [f64; 2],
    pub radial_friction_moment: f64,
    /// Teeth contact force on this gear (Eq. 64-65) \[N\], its moment [N m] and its axial
    /// component (Eq. 66) \[N\].
    pub contact_force: [f64; 2],
    pub contact_moment: f64,
    pub contact_axial: f64,
    /// Friction moment of the gear's two journal bearings [N m] (`bearing`), against the
    /// rotation; 0 without [`ShaftLosses`].
    #[serde(default)]
    pub bearing_friction_moment: f64,
    /// Moment of the sliding friction of the teeth contact [N m] (`mesh_friction`);
    /// 0 without [`ShaftLosses`].
    #[serde(default)]
    pub mesh_friction_moment: f64,
}

impl GearLoads {
    /// Friction moment: tip + side + radial [N m].
    pub fn friction_moment(&self) -> f64 {
        self.tip_friction_moment + self.side_friction_moment + self.radial_friction_moment
    }

    /// Net radial (x, y) force on the gear, Eq. 67-68 \[N\]: what its bearings must carry.
    pub fn total_force(&self) -> [f64; 2] {
        let mut f = [0.0; 2];
        for part in [
            self.pressure_force,
            self.tip_friction_force,
            self.side_friction_force,
            self.radial_friction_force,
            self.contact_force,
        ] {
            f[0] += part[0];
            f[1] += part[1];
        }
        f
    }

    /// Net axial force, Eq. 69 \[N\] (the thrust the wear plates must carry).
    pub fn total_axial(&self) -> f64 {
        self.pressure_axial + self.contact_axial
    }

    /// Magnitude of the radial force, Eq. 70-71 \[N\].
    pub fn radial_magnitude(&self) -> f64 {
        let f = self.total_force();
        f[0].hypot(f[1])
    }

    /// Direction of the radial force from +x towards +y, Eq. 70-71 (atan2, all quadrants)
    /// \[rad\].
    pub fn direction(&self) -> f64 {
        let f = self.total_force();
        f[1].atan2(f[0])
    }

    /// Polar angle of the 3D resultant from the +z axis, Eq. 72-73 (theta = arccot(F_z /
    /// F_radial)) \[rad\]; pi/2 for spur gears.
    pub fn polar_angle(&self) -> f64 {
        self.radial_magnitude().atan2(self.total_axial())
    }
}

/// The loads on both gears and the shaft torque at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct PumpLoads {
    pub drive: GearLoads,
    pub driven: GearLoads,
    /// Contact force along the transverse line of action \[N\] (Eq. 63), positive when G
    /// drives N.
    pub contact_force: f64,
    /// Driving-shaft torque, Eq. 12-13 without the neglected terms [N m], positive when the
    /// shaft drives the pump.
    pub shaft_torque: f64,
    /// Pressure part of the shaft torque, M_p,G - M_p,N [N m].
    pub pressure_torque: f64,
    /// Friction part of the shaft torque, M_f,G - M_f,N [N m] (tip, side and radial gaps).
    pub friction_torque: f64,
    /// Journal-bearing friction in the shaft torque, M_bear of Eq. 12: the friction
    /// torques of the four bearings [N m] (0 without [`ShaftLosses`]).
    #[serde(default)]
    pub bearing_friction_torque: f64,
    /// Teeth-contact friction in the shaft torque, M_EHL of Eq. 12 [N m]: the dissipation
    /// sum of mu F_n v_s over the contacts divided by the shaft speed (0 without
    /// [`ShaftLosses`]).
    #[serde(default)]
    pub mesh_friction_torque: f64,
}

impl PumpLoads {
    pub fn gear(&self, gear: Gear) -> &GearLoads {
        match gear {
            Gear::Drive => &self.drive,
            Gear::Driven => &self.driven,
        }
    }
}

/// Constants of the load evaluation, derived once from the tables and the network.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadModel {
    base_radius: f64,
    line_of_action: [f64; 2],
    axial_per_transverse: f64,
    twist: f64,
    tooth_polar_moment: f64,
    sector_polar_moment: f64,
    sector_area: f64,
    radial_length: f64,
    tooth_radial_extent: f64,
    /// (cos, sin) of k pitches, k in 0..z: tooth k's direction from tooth 0's.
    pitch_rotations: Vec<[f64; 2]>,
    /// (cos, sin) of the driven gear's rotation offset (N's tooth 0 at phi = 0).
    driven_offset: [f64; 2],
    /// (cos, sin) of half the helix shift: the friction acts at mid face width, where the
    /// sections have turned by Delta / 2.
    half_helix: [f64; 2],
    /// (cos, sin) of half a pitch: from a tooth to the middle of the chamber ahead of it.
    half_pitch: [f64; 2],
    /// Port load coefficients per sample of the revolution: inlet on G, inlet on N, outlet
    /// on G, outlet on N, each (fx, fy, M, fz).
    /// `None` when they are all zero (the reference pump's: the chambers cover the gears).
    ports: Option<Vec<[f64; 16]>>,
    layout: Layout,
    losses: Option<ShaftLosses>,
}

/// The losses of Eq. 12 beyond the pressure and gap-friction moments: the journal bearings
/// (`bearing`) and the sliding friction of the teeth contact (`mesh_friction`). Churning
/// is not modelled (see the module documentation).
#[derive(Debug, Clone)]
pub struct ShaftLosses {
    pub bearings: Bearings,
    pub mesh: MeshFriction,
}

impl PartialEq for ShaftLosses {
    fn eq(&self, other: &Self) -> bool {
        self.bearings.bearing == other.bearings.bearing && self.mesh == other.mesh
    }
}

/// One sample of the chamber tables as the load evaluation reads them: the chamber of G's
/// coefficients on G then on N, each (fx, fy, M, fz), the chamber of N's the same way, then
/// the tip tables' cubic nodes (value, slope x dphi, as `SmoothTable` holds them) of the
/// gaps, (y_G, y_N, m_G, m_N), and of the sealing lengths the same way.
type Block = [f64; 24];
/// Offset of the tip nodes in a [`Block`].
const TIP: usize = 16;

/// A block's own-gear part: chamber of G on G (fx, fy, M, fz), chamber of N on N, then the
/// tip nodes as in [`Block`].
type Own = [f64; 16];
/// Offset of the tip nodes in an [`Own`].
const OWN_TIP: usize = 8;

/// A block's cross terms: its index in the row, chamber of G on N (fx, fy, M, fz), chamber
/// of N on G.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Cross {
    block: usize,
    coefficients: [f64; 8],
}

/// How the chambers' tables are laid out for the evaluation.
#[derive(Debug, Clone, PartialEq)]
enum Layout {
    /// The pitch is `q` samples and the revolution z q samples (what `build_tables` makes),
    /// so chamber k, which reads the reference tables k pitches earlier, reads them at the
    /// same fraction as chamber 0, whole pitches back. Row r (0..=q) holds the z samples
    /// r, q + r, ..., (z - 1) q + r (modulo z q) contiguously: a load evaluation reads rows
    /// r and r + 1 (about 4.6 kB for z = 12), block (m - k) mod z for chamber k when the
    /// shaft is at sample m q + r.
    ///
    /// A chamber loads the other gear only near the mesh (on the reference pump 306 of
    /// 1440 samples): a row holds every block's own-gear part densely ([`Own`]) and the
    /// cross terms of the blocks that have any ([`Cross`], `cross[cross_rows[r]..
    /// cross_rows[r + 1]]`); a zero coefficient adds exactly nothing, so leaving it out
    /// changes no sum.
    Folded {
        q: usize,
        rows: Vec<Own>,
        cross: Vec<Cross>,
        cross_rows: Vec<usize>,
    },
    /// Any other sampling: every chamber locates its own position (the blocks indexed by
    /// sample).
    PerChamber { blocks: Vec<Block> },
}

/// The blocks of every sample of the revolution.
fn blocks(network: &Network) -> Vec<Block> {
    let t = &network.tables;
    let dphi = t.dphi;
    let tip = |table: &PeriodicTable| SmoothTable::new(table, dphi);
    let nodes = [
        tip(&t.drive.tip_gap),
        tip(&t.driven.tip_gap),
        tip(&t.drive.tip_sealing_length),
        tip(&t.driven.tip_sealing_length),
    ];
    let coefficients = [
        &t.drive.load_on_drive,
        &t.drive.load_on_driven,
        &t.driven.load_on_drive,
        &t.driven.load_on_driven,
    ];
    (0..t.samples())
        .map(|i| {
            let mut b = [0.0; 24];
            for (c, l) in coefficients.iter().enumerate() {
                b[4 * c..4 * c + 4].copy_from_slice(&four(l, i));
            }
            for (c, table) in nodes.iter().enumerate() {
                // Values and slopes of G and N side by side: (y_G, y_N, m_G, m_N).
                let [y, m] = table.nodes()[i];
                let o = TIP + 4 * (c / 2) + c % 2;
                (b[o], b[o + 2]) = (y, m);
            }
            b
        })
        .collect()
}

/// (fx, fy, M, fz) at sample `i`.
fn four(c: &LoadCoefficients, i: usize) -> [f64; 4] {
    [
        c.force_x.values[i],
        c.force_y.values[i],
        c.moment.values[i],
        c.force_axial.values[i],
    ]
}

fn median(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

/// What the friction of the teeth needs at one evaluation (constants of the call).
struct ToothFriction<'a> {
    fluid: &'a Fluid,
    constant_viscosity: bool,
    face_width: f64,
    tip_speed: f64,
    inv_fade_length: f64,
    lateral_gap: f64,
    tooth_radial_extent: f64,
    radial_force_per_pa: f64,
    p_drain: f64,
}

/// Sums over one gear's teeth: forces as sum_k f_k (cos k pitch, sin k pitch) (turned into
/// the fixed frame once, in `evaluate`), moments as sums of magnitudes.
#[derive(Debug, Clone, Copy, Default)]
struct FrictionSums {
    tip: [f64; 2],
    side: [f64; 2],
    radial: [f64; 2],
    tip_sum: f64,
    mu_side: f64,
    mu_radial: f64,
}

impl ToothFriction<'_> {
    /// The friction sums of both gears' teeth, computed side by side (G, N) in two lanes:
    /// `rotations` (cos, sin) of k pitches from tooth 0, `p` the pressures of the chambers
    /// ahead of teeth 0..z and again chamber 0 (tooth k's chamber behind is k + 1), `gap`
    /// and `seal` the local tip gaps and covered tip lands, `tip` scratch of z pairs.
    #[inline]
    fn sums(
        &self,
        rotations: &[[f64; 2]],
        p: &[[f64; 2]],
        gap: &[[f64; 2]],
        seal: &[[f64; 2]],
        tip: &mut [[f64; 2]],
    ) -> [FrictionSums; 2] {
        let z = gap.len();
        let (p, seal, tip, rotations) = (&p[..z + 1], &seal[..z], &mut tip[..z], &rotations[..z]);
        // Tip (Eq. 29-31): shear on the covered land, against the motion. The map first (its
        // division vectorises), the sums after.
        let tip_force = |gap: f64, seal: f64, dp: f64, mu: f64| {
            // Eq. 29-30: b l_tip (mu u / h + h/2 dp / l_tip). The Poiseuille part, b h/2 dp,
            // does not depend on the covered length; it fades out below 5 % of the land as
            // the leakage conductance does (`tip_leakage`), so that a round-off sliver of
            // cover does not carry the full pressure drop.
            let fade = (seal * self.inv_fade_length).min(1.0);
            // Eq. 29 (`leakage::gap_shear_stress` with u = 0 and with dp = 0, inlined)
            let couette = mu * self.tip_speed / gap;
            let poiseuille = 0.5 * gap * dp;
            let f = self.face_width * (couette * seal + poiseuille * fade); // Eq. 30
            if seal > 0.0 && gap > 0.0 {
                f
            } else {
                0.0
            }
        };
        for (k, t) in tip.iter_mut().enumerate() {
            for l in 0..2 {
                let (ahead, behind) = (p[k][l], p[k + 1][l]);
                let mu = if self.constant_viscosity {
                    self.fluid.mu_0
                } else {
                    self.fluid.viscosity(0.5 * (ahead + behind))
                };
                t[l] = tip_force(gap[k][l], seal[k][l], ahead - behind, mu);
            }
        }
        let (mut tip_c, mut tip_s, mut tip_sum) = ([0.0; 2], [0.0; 2], [0.0; 2]);
        let (mut side_c, mut side_s, mut radial_c, mut radial_s) =
            ([0.0; 2], [0.0; 2], [0.0; 2], [0.0; 2]);
        for (k, (f, &[ck, sk])) in tip.iter().zip(rotations).enumerate() {
            for l in 0..2 {
                tip_c[l] += f[l] * ck;
                tip_s[l] += f[l] * sk;
                tip_sum[l] += f[l];
                // Side faces (Eq. 33-37, both plates): sum of dp (cos, sin), times
                // h (r_a - r_f) below. Radial leakage (Eq. 38-41, 55-59) under the chamber
                // ahead of the tooth: sum of (p - p_drain) (cos, sin).
                let dp = p[k][l] - p[k + 1][l];
                side_c[l] += dp * ck;
                side_s[l] += dp * sk;
                let dr = p[k][l] - self.p_drain;
                radial_c[l] += dr * ck;
                radial_s[l] += dr * sk;
            }
        }
        // Eq. 34, 36-37: (h/2) dp (r_a - r_f) per face; Eq. 55, 57.
        let side = 2.0 * 0.5 * self.lateral_gap * self.tooth_radial_extent;
        let gear = |l: usize| {
            let (mu_side, mu_radial) = if self.constant_viscosity {
                (z as f64 * self.fluid.mu_0, z as f64 * self.fluid.mu_0)
            } else {
                (0..z).fold((0.0, 0.0), |(s, r), k| {
                    (
                        s + self.fluid.viscosity(0.5 * (p[k][l] + p[k + 1][l])),
                        r + self.fluid.viscosity(0.5 * (p[k][l] + self.p_drain)),
                    )
                })
            };
            FrictionSums {
                tip: [tip_c[l], tip_s[l]],
                side: [side * side_c[l], side * side_s[l]],
                radial: [
                    self.radial_force_per_pa * radial_c[l],
                    self.radial_force_per_pa * radial_s[l],
                ],
                tip_sum: tip_sum[l],
                mu_side,
                mu_radial,
            }
        };
        [gear(0), gear(1)]
    }
}

/// The gears' displaced centres as their tip gaps need them, (G, N) side by side:
/// R - |e + r_a u_k| (as `Network::tip_gaps`, with the tooth directions of the evaluation).
#[derive(Debug, Clone, Copy)]
struct Displaced {
    displaced: [bool; 2],
    /// e.u_0 and sigma e.perp(u_0) [m] (sigma +1 for G, -1 for N), |e|^2 [m2].
    along: [f64; 2],
    across: [f64; 2],
    e2: [f64; 2],
    r_a: f64,
    bore: f64,
}

impl Displaced {
    #[inline]
    fn new(network: &Network, tooth0: [[f64; 2]; 2]) -> Self {
        let s = &network.tables.summary;
        let mut d = Self {
            displaced: [false; 2],
            along: [0.0; 2],
            across: [0.0; 2],
            e2: [0.0; 2],
            r_a: s.tip_radius_m,
            bore: s.bore_radius_m,
        };
        for (l, sigma) in [(0, 1.0), (1, -1.0)] {
            let e = network.centre_offsets[l];
            let [c0, s0] = tooth0[l];
            d.displaced[l] = e != [0.0, 0.0];
            d.along[l] = e[0] * c0 + e[1] * s0;
            d.across[l] = sigma * (e[1] * c0 - e[0] * s0);
            d.e2[l] = e[0] * e[0] + e[1] * e[1];
        }
        d
    }

    /// Replace the centred gaps of the displaced gears by their local gaps.
    #[inline]
    fn apply(&self, rotations: &[[f64; 2]], gap: &mut [[f64; 2]]) {
        if !(self.displaced[0] || self.displaced[1]) {
            return;
        }
        for (g, &[ck, sk]) in gap.iter_mut().zip(rotations) {
            // e.u_k = cos(k pitch) e.u_0 + sigma sin(k pitch) e.perp(u_0).
            let reach2 = |l: usize| {
                self.r_a * self.r_a
                    + 2.0 * self.r_a * (ck * self.along[l] + sk * self.across[l])
                    + self.e2[l]
            };
            let local = [
                (self.bore - reach2(0).sqrt()).max(0.5e-6),
                (self.bore - reach2(1).sqrt()).max(0.5e-6),
            ];
            *g = [
                if self.displaced[0] { local[0] } else { g[0] },
                if self.displaced[1] { local[1] } else { g[1] },
            ];
        }
    }
}

impl LoadModel {
    /// Derive the constants from the network's tables and gaps.
    pub fn new(network: &Network) -> Self {
        Self::with_layout(network, true)
    }

    /// `fold`: use the folded layout when the sampling allows it (false: always locate each
    /// chamber; the tests compare the two).
    fn with_layout(network: &Network, fold: bool) -> Self {
        let t: &SurfaceTables = &network.tables;
        let s = &t.summary;
        let z = s.teeth as f64;
        let alpha = s.working_pressure_angle_rad;
        let base_radius = s.working_pitch_radius_m * alpha.cos();
        let twist = if s.face_width_m > 0.0 {
            s.helix_shift_rad / s.face_width_m
        } else {
            0.0
        };
        let (r_a, r_f, big_r) = (s.tip_radius_m, s.root_radius_m, s.bore_radius_m);
        let r_s = network.shaft_radius.min(r_f);
        // The chamber outside the mesh (most of the revolution: the median of its volume)
        // is the sector between two tooth centres less the gear material in it.
        let space_area = median(&t.drive.volume.values) / s.face_width_m;
        let tooth_area =
            (std::f64::consts::PI / z * (big_r * big_r - r_f * r_f) - space_area).max(0.0);
        let cos_sin = |a: f64| {
            let (s, c) = a.sin_cos();
            [c, s]
        };
        let n = t.samples();
        let pitch_samples = {
            let q = t.pitch() / t.dphi;
            let r = q.round();
            (r >= 1.0 && (q - r).abs() < 1e-9 * r).then_some(r as usize)
        };
        let blocks = blocks(network);
        let layout = match pitch_samples {
            Some(q) if fold && q * network.teeth == n => {
                let (mut rows, mut cross, mut cross_rows) = (Vec::new(), Vec::new(), vec![0]);
                for r in 0..=q {
                    for j in 0..network.teeth {
                        let b = &blocks[(j * q + r) % n];
                        let mut own = [0.0; 16];
                        own[..4].copy_from_slice(&b[..4]);
                        own[4..8].copy_from_slice(&b[12..16]);
                        own[OWN_TIP..].copy_from_slice(&b[TIP..]);
                        rows.push(own);
                        let mut coefficients = [0.0; 8];
                        coefficients.copy_from_slice(&b[4..12]);
                        if coefficients.iter().any(|&c| c != 0.0) {
                            cross.push(Cross {
                                block: j,
                                coefficients,
                            });
                        }
                    }
                    cross_rows.push(cross.len());
                }
                Layout::Folded {
                    q,
                    rows,
                    cross,
                    cross_rows,
                }
            }
            _ => Layout::PerChamber { blocks },
        };
        let ports: Vec<[f64; 16]> = (0..n)
            .map(|i| {
                let mut row = [0.0; 16];
                for (c, l) in [
                    &t.inlet_load_on_drive,
                    &t.inlet_load_on_driven,
                    &t.outlet_load_on_drive,
                    &t.outlet_load_on_driven,
                ]
                .into_iter()
                .enumerate()
                {
                    row[4 * c..4 * c + 4].copy_from_slice(&four(l, i));
                }
                row
            })
            .collect();
        let ports = ports.iter().flatten().any(|&c| c != 0.0).then_some(ports);
        Self {
            base_radius,
            line_of_action: [alpha.sin(), -alpha.cos()],
            axial_per_transverse: base_radius * twist,
            twist,
            tooth_polar_moment: tooth_area * 0.5 * (r_a * r_a + r_f * r_f),
            sector_polar_moment: std::f64::consts::TAU / z * (r_f.powi(4) - r_s.powi(4)) / 4.0,
            sector_area: std::f64::consts::PI / z * (r_f * r_f - r_s * r_s),
            radial_length: (r_f - r_s).max(1e-6),
            tooth_radial_extent: r_a - r_f,
            pitch_rotations: (0..network.teeth)
                .map(|k| cos_sin(k as f64 * t.pitch()))
                .collect(),
            driven_offset: cos_sin(s.driven_rotation_offset_rad),
            half_helix: cos_sin(0.5 * s.helix_shift_rad),
            half_pitch: cos_sin(0.5 * t.pitch()),
            ports,
            layout,
            losses: None,
        }
    }

    /// The same model with the bearing and teeth-contact friction in the torque.
    pub fn with_losses(mut self, losses: ShaftLosses) -> Self {
        self.losses = Some(losses);
        self
    }

    /// Base radius of the working line of action r_b \[m\].
    pub fn base_radius(&self) -> f64 {
        self.base_radius
    }

    /// Direction of the contact force on N, (sin alpha_w, -cos alpha_w).
    pub fn line_of_action(&self) -> [f64; 2] {
        self.line_of_action
    }

    /// tan(beta_b): axial over transverse contact force (0 for spur gears).
    pub fn axial_per_transverse(&self) -> f64 {
        self.axial_per_transverse
    }

    /// Twist of the sections per unit depth Delta / b [rad/m].
    pub fn twist(&self) -> f64 {
        self.twist
    }

    /// The port pressures times their coefficients at sample `i`, (on G, on N) x (fx, fy,
    /// M, fz), added to `acc`.
    #[inline]
    fn add_ports(&self, acc: &mut [f64; 8], i: usize, op: &Operating) {
        let Some(ports) = &self.ports else {
            return;
        };
        let row = &ports[i];
        for c in 0..8 {
            acc[c] += op.p_inlet * row[c] + op.p_outlet * row[8 + c];
        }
    }

    /// Pressure sums (on G, on N) x (fx, fy, M, fz), and the centred tip gaps and covered
    /// tip lands of every tooth (G's then N's) into `gap` and `seal`, with the folded
    /// layout. Linear interpolation is linear in the samples: sum_k p_k (a_k + f (b_k -
    /// a_k)) = A + f (B - A) with A, B the pressure-weighted sums over the two rows, so the
    /// fraction is applied once.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn gather_folded(
        &self,
        (rows, cross, cross_rows): (&[Own], &[Cross], &[usize]),
        q: usize,
        (i, j, f): (usize, usize, f64),
        p: &[f64],
        op: &Operating,
        gap: &mut [[f64; 2]],
        seal: &mut [[f64; 2]],
    ) -> [f64; 8] {
        let z = self.pitch_rotations.len();
        let (m, r) = (i / q, i % q);
        let (row_a, row_b) = (&rows[r * z..(r + 1) * z], &rows[(r + 1) * z..(r + 2) * z]);
        let (p, gap, seal) = (&p[..2 * z], &mut gap[..z], &mut seal[..z]);
        let (mut sa, mut sb) = ([0.0; 8], [0.0; 8]);
        self.add_ports(&mut sa, i, op);
        self.add_ports(&mut sb, j, op);
        // `SmoothTable::at`'s cubic, its basis functions once for all chambers.
        let t2 = f * f;
        let t3 = t2 * f;
        let h01 = 3.0 * t2 - 2.0 * t3;
        let (h10, h11) = (t3 - 2.0 * t2 + f, t3 - t2);
        // Block 0 of a row is read by chamber m, block b by chamber (m - b) mod z. Tooth k
        // reads its tip tables at chamber k's location (`Network::tip_gaps`).
        let mut k = m;
        for (a, b) in row_a.iter().zip(row_b) {
            let (pg, pn) = (p[k], p[z + k]);
            for c in 0..4 {
                sa[c] += pg * a[c];
                sa[4 + c] += pn * a[4 + c];
                sb[c] += pg * b[c];
                sb[4 + c] += pn * b[4 + c];
            }
            // G and N side by side.
            let lane = |o: usize| a[o] + h01 * (b[o] - a[o]) + h10 * a[o + 2] + h11 * b[o + 2];
            let cubic = |o: usize| [lane(o), lane(o + 1)];
            gap[k] = cubic(OWN_TIP);
            seal[k] = cubic(OWN_TIP + 4);
            k = if k == 0 { z - 1 } else { k - 1 };
        }
        // The cross terms of rows r and r + 1: N's chamber on G, G's on N.
        for (row, acc) in [(r, &mut sa), (r + 1, &mut sb)] {
            for x in &cross[cross_rows[row]..cross_rows[row + 1]] {
                let k = if m >= x.block {
                    m - x.block
                } else {
                    m + z - x.block
                };
                let (pg, pn) = (p[k], p[z + k]);
                for c in 0..4 {
                    acc[c] += pn * x.coefficients[4 + c];
                    acc[4 + c] += pg * x.coefficients[c];
                }
            }
        }
        let mut s = [0.0; 8];
        for c in 0..8 {
            s[c] = sa[c] + f * (sb[c] - sa[c]);
        }
        s
    }

    /// As [`Self::gather_folded`] for any sampling: every chamber locates itself; the gaps
    /// with displaced centres too.
    #[allow(clippy::too_many_arguments)]
    fn gather_per_chamber(
        &self,
        blocks: &[Block],
        network: &Network,
        phi: f64,
        (i, j, f): (usize, usize, f64),
        p: &[f64],
        op: &Operating,
        gap: &mut [[f64; 2]],
        seal: &mut [[f64; 2]],
    ) -> [f64; 8] {
        let t = &network.tables;
        let z = network.teeth;
        let (mut sa, mut sb) = ([0.0; 8], [0.0; 8]);
        self.add_ports(&mut sa, i, op);
        self.add_ports(&mut sb, j, op);
        let mut s = [0.0; 8];
        for c in 0..8 {
            s[c] = sa[c] + f * (sb[c] - sa[c]);
        }
        for k in 0..z {
            let loc @ (i, j, f) =
                PeriodicTable::locate(t.samples(), t.dphi, t.chamber_phase(phi, k));
            let (a, b) = (&blocks[i], &blocks[j]);
            let (pg, pn) = (p[k], p[z + k]);
            for c in 0..8 {
                s[c] +=
                    pg * (a[c] + f * (b[c] - a[c])) + pn * (a[8 + c] + f * (b[8 + c] - a[8 + c]));
            }
            for (gi, gear) in [Gear::Drive, Gear::Driven].into_iter().enumerate() {
                gap[k][gi] = network.tip_gap(gear, k, phi, loc);
                seal[k][gi] = network.tip_sealing_length(gear, loc);
            }
        }
        s
    }

    /// All loads at shaft angle `phi` with chamber pressures `p` (G0..G(z-1), N0..N(z-1))
    /// and the boundary conditions `op`. `network` must share the tables this model was
    /// built from (its gaps and gear-centre offsets may differ: they are read at each call).
    pub fn evaluate(&self, network: &Network, phi: f64, p: &[f64], op: &Operating) -> PumpLoads {
        let t = &network.tables;
        let s = &t.summary;
        let z = network.teeth;
        let loc = PeriodicTable::locate(t.samples(), t.dphi, phi);
        // Tooth 0's direction at phi (fixed-frame angle -phi for G, offset + phi for N);
        // tooth k's is k pitches further (counter-clockwise for G, clockwise for N).
        let (sin, cos) = phi.sin_cos();
        let [co, so] = self.driven_offset;
        let tooth0 = [[cos, -sin], [co * cos - so * sin, so * cos + co * sin]];
        // Per-tooth scratch, (G, N) side by side: gaps, covered lands, tip forces (z each),
        // the pressures ahead of the teeth with chamber 0 repeated (z + 1).
        let len = 4 * z + 1;
        let (mut stack, mut heap) = ([[0.0; 2]; 4 * STACK_TEETH + 1], Vec::new());
        let buffer: &mut [[f64; 2]] = if len <= stack.len() {
            &mut stack[..len]
        } else {
            heap.resize(len, [0.0; 2]);
            &mut heap
        };
        let (gap, rest) = buffer.split_at_mut(z);
        let (seal, rest) = rest.split_at_mut(z);
        let (tip, ahead) = rest.split_at_mut(z);
        let pressure = match &self.layout {
            Layout::Folded {
                q,
                rows,
                cross,
                cross_rows,
            } => {
                let sums = self.gather_folded((rows, cross, cross_rows), *q, loc, p, op, gap, seal);
                // Displaced centres: R - |e + r_a u_k| (as `Network::tip_gaps`, with the
                // tooth directions of this evaluation).
                Displaced::new(network, tooth0).apply(&self.pitch_rotations, gap);
                sums
            }
            Layout::PerChamber { blocks } => {
                self.gather_per_chamber(blocks, network, phi, loc, p, op, gap, seal)
            }
        };
        for (k, a) in ahead[..z].iter_mut().enumerate() {
            *a = [p[k], p[z + k]];
        }
        ahead[z] = ahead[0];
        let omega = op.omega.abs();
        let fluid = &network.fluid;
        let h = network.lateral_gap;
        let land = t.leakage.tip_land_width.max(f64::MIN_POSITIVE);
        let friction = ToothFriction {
            fluid,
            constant_viscosity: fluid.viscosity_pressure_coefficient == 0.0,
            face_width: s.face_width_m,
            tip_speed: omega * s.tip_radius_m,
            inv_fade_length: 1.0 / (0.05 * land),
            lateral_gap: h,
            tooth_radial_extent: self.tooth_radial_extent,
            // Eq. 55 and 57: 2 faces x the wall shear (h/2) dp / L over the sector.
            radial_force_per_pa: 2.0 * (0.5 * h / self.radial_length) * self.sector_area,
            p_drain: network.drain_pressure,
        };
        let sums = friction.sums(&self.pitch_rotations, ahead, gap, seal, tip);
        let on = |o: usize| GearLoads {
            pressure_force: [pressure[o], pressure[o + 1]],
            pressure_moment: pressure[o + 2],
            pressure_axial: pressure[o + 3],
            ..Default::default()
        };
        // Pressure loads (Eq. 14-28, 43-50, 60-62).
        let (mut g, mut nn) = (on(0), on(4));

        let [chx, shx] = self.half_helix;
        let [chp, shp] = self.half_pitch;
        for (gi, loads) in [(0, &mut g), (1, &mut nn)] {
            let sums = &sums[gi];
            // G turns clockwise: its tooth k + 1 is one pitch counter-clockwise of tooth k
            // (sigma = 1), its teeth move clockwise, a resisting moment is CCW. N the
            // opposite.
            let (sigma, resist) = if gi == 0 { (1.0, 1.0) } else { (-1.0, -1.0) };
            let motion_sign = -sigma;
            // Friction directions at mid face width (the sections turn by Delta over b).
            let [c, sn] = tooth0[gi];
            let (c0, s0) = (
                c * chx - motion_sign * sn * shx,
                sn * chx + motion_sign * c * shx,
            );
            // sum_k f_k u_k from the sums of f_k (cos k pitch, sin k pitch), with
            // u_k = cos(k pitch) u_0 + sigma sin(k pitch) perp(u_0).
            let fixed = |[cs, ss]: [f64; 2]| [c0 * cs - sigma * s0 * ss, s0 * cs + sigma * c0 * ss];
            // Against the motion, whose direction is motion_sign perp(u_k).
            let against = |v: [f64; 2]| {
                let w = fixed(v);
                [motion_sign * w[1], -motion_sign * w[0]]
            };
            loads.tip_friction_force = against(sums.tip); // Eq. 51-52
            loads.tip_friction_moment = resist * sums.tip_sum * s.tip_radius_m; // Eq. 31
            if h > 0.0 {
                loads.side_friction_force = against(sums.side); // Eq. 53-54
                                                                // Eq. 35-37: the pressure part of a tooth, (h/2) dp (r_a^2 - r_f^2) / 2 per
                                                                // face, sums to zero over the gear (the chambers' pressure differences
                                                                // telescope round the gear); the Couette part is the sum of mu over the
                                                                // teeth times the polar moment of a tooth (Eq. 33-37).
                loads.side_friction_moment =
                    resist * 2.0 * omega / h * sums.mu_side * self.tooth_polar_moment;
                // Inwards, from the middles of the chambers, half a pitch ahead of the teeth
                // (-pitch/2 for G, which turns clockwise, +pitch/2 for N). Eq. 58-59.
                let w = fixed(sums.radial);
                let sp = motion_sign * shp;
                loads.radial_friction_force =
                    [-(w[0] * chp - w[1] * sp), -(w[1] * chp + w[0] * sp)];
                loads.radial_friction_moment =
                    resist * 2.0 * omega / h * sums.mu_radial * self.sector_polar_moment;
                // Eq. 38-41
            }
        }
        if op.omega < 0.0 {
            // Reverse rotation reverses the Couette shear; kept consistent for completeness.
            for l in [&mut g, &mut nn] {
                l.tip_friction_moment = -l.tip_friction_moment;
                l.side_friction_moment = -l.side_friction_moment;
                l.radial_friction_moment = -l.radial_friction_moment;
            }
        }

        // Teeth contact (Eq. 63-66): moment balance of N.
        let f_t = -(nn.pressure_moment + nn.friction_moment()) / self.base_radius; // Eq. 63
        self.set_contact(&mut g, &mut nn, f_t);
        let f_t = match &self.losses {
            Some(losses) => self.add_losses(losses, network, phi, op.omega, &mut g, &mut nn),
            None => f_t,
        };

        let pressure_torque = g.pressure_moment - nn.pressure_moment;
        let friction_torque = g.friction_moment() - nn.friction_moment();
        let bearing_friction_torque = g.bearing_friction_moment - nn.bearing_friction_moment;
        let mesh_friction_torque = g.mesh_friction_moment - nn.mesh_friction_moment;
        PumpLoads {
            drive: g,
            driven: nn,
            contact_force: f_t,
            // Eq. 12-13: G's moment balance, M_p,G + M_f,G + M_bear,G + M_EHL,G + F_t r_b,
            // with F_t r_b from N's.
            shaft_torque: pressure_torque
                + friction_torque
                + bearing_friction_torque
                + mesh_friction_torque,
            pressure_torque,
            friction_torque,
            bearing_friction_torque,
            mesh_friction_torque,
        }
    }

    /// The contact force `f_t` along the line of action on both gears (Eq. 64-66).
    fn set_contact(&self, g: &mut GearLoads, nn: &mut GearLoads, f_t: f64) {
        let [lx, ly] = self.line_of_action;
        nn.contact_force = [f_t * lx, f_t * ly]; // Eq. 65
        g.contact_force = [-f_t * lx, -f_t * ly]; // Eq. 64
        nn.contact_moment = f_t * self.base_radius;
        g.contact_moment = f_t * self.base_radius;
        // Eq. 66 on the base-cylinder tangent plane: F_z = -tau M_z (tau_G = -Delta/b).
        g.contact_axial = self.twist * g.contact_moment;
        nn.contact_axial = -self.twist * nn.contact_moment;
    }

    /// Bearing and teeth-contact friction (Eq. 12) on both gears, and the contact force of
    /// N's moment balance with them, which is returned and set on both gears.
    ///
    /// * Bearings: each gear's two bearings under its net radial force with the contact
    ///   force of the balance without these two losses (their own change of the contact
    ///   force, below 2 % of it, is not fed back into the bearing loads), quasi-static:
    ///   the eccentricity of the steady film under the instantaneous load (the squeeze
    ///   film of a load rippling at the tooth frequency is not modelled). Film viscosity:
    ///   the fluid's at the drain pressure, as for the journal centres (`micromotion`).
    /// * Contact: friction coefficients at the contact force of N's balance with the
    ///   bearings, then at the force that results; the friction moment on N enters that
    ///   balance, which is solved exactly: A + F_t r_b + |F_t| K_N = 0 (A the other moments
    ///   on N, K_N the friction moment per unit contact force), with the loaded flanks
    ///   kept. Viscosity: the
    ///   fluid's at its reference pressure (Benedict & Kelley's inlet viscosity). The
    ///   friction force's own part of the radial loads (mu times the contact force) is not
    ///   added to them.
    fn add_losses(
        &self,
        losses: &ShaftLosses,
        network: &Network,
        phi: f64,
        omega: f64,
        g: &mut GearLoads,
        nn: &mut GearLoads,
    ) -> f64 {
        let mu_bearing = network.fluid.viscosity(network.drain_pressure);
        // Against the rotation: G turns clockwise (a CCW moment resists it), N the other way.
        let sense = omega.signum();
        let bearing = |gear, force| {
            losses
                .bearings
                .friction_torque(gear, force, omega.abs(), mu_bearing)
        };
        g.bearing_friction_moment = sense * bearing(Gear::Drive, g.total_force());
        nn.bearing_friction_moment = -sense * bearing(Gear::Driven, nn.total_force());
        let a = nn.pressure_moment + nn.friction_moment() + nn.bearing_friction_moment;
        // The coefficients depend on the load (logarithmically): taken at the balance
        // without contact friction, then once more at the force that balance gives (the
        // second pass moves F_t by about 1e-5 of itself).
        let mut f_t = -a / self.base_radius;
        let mut m = MeshFrictionMoments::default();
        // Both passes read the same contacts (the shaft angle's), found once.
        let mut mesh = losses.mesh.at(phi);
        for _ in 0..2 {
            let sign = f_t.signum();
            m = mesh.moments(f_t, omega, network.fluid.mu_0);
            f_t = -a / (self.base_radius + sign * m.on_driven);
        }
        g.mesh_friction_moment = f_t.abs() * m.on_drive;
        nn.mesh_friction_moment = f_t.abs() * m.on_driven;
        self.set_contact(g, nn, f_t);
        f_t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resultant_angles() {
        let l = GearLoads {
            pressure_force: [0.0, -100.0],
            pressure_axial: 100.0,
            ..Default::default()
        };
        assert!((l.direction() + std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!((l.polar_angle() - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
        assert_eq!(l.radial_magnitude(), 100.0);
    }

    fn fields(l: &PumpLoads) -> Vec<f64> {
        let mut v = vec![
            l.contact_force,
            l.shaft_torque,
            l.pressure_torque,
            l.friction_torque,
        ];
        for g in [&l.drive, &l.driven] {
            v.extend(g.pressure_force);
            v.extend([g.pressure_moment, g.pressure_axial]);
            v.extend(g.tip_friction_force);
            v.push(g.tip_friction_moment);
            v.extend(g.side_friction_force);
            v.push(g.side_friction_moment);
            v.extend(g.radial_friction_force);
            v.push(g.radial_friction_moment);
            v.extend(g.contact_force);
            v.extend([g.contact_moment, g.contact_axial]);
        }
        v
    }

    /// The folded layout (one located fraction, rows of all chambers, cross terms only near
    /// the mesh, gaps of displaced centres from the evaluation's tooth directions) gives
    /// what every chamber locating its own tables and `Network::tip_gap` give, to round-off,
    /// centred and displaced, at angles between samples and many revolutions on.
    #[test]
    fn folded_layout_agrees_with_per_chamber_lookup() {
        use crate::geometry::build_tables;
        let pump = crate::PumpDefinition::reference();
        let tables = std::sync::Arc::new(build_tables(&pump, 0.25f64.to_radians()).unwrap());
        for offsets in [[[0.0; 2]; 2], [[-22e-6, -7e-6], [19e-6, -13e-6]]] {
            let mut network = Network::new(&pump, tables.clone());
            network.centre_offsets = offsets;
            let folded = LoadModel::new(&network);
            let direct = LoadModel::with_layout(&network, false);
            assert!(matches!(folded.layout, Layout::Folded { .. }));
            assert!(matches!(direct.layout, Layout::PerChamber { .. }));
            let op = Operating {
                p_inlet: 1.12e5,
                p_outlet: 200e5,
                omega: 157.0,
            };
            let (mut worst, mut scale) = (vec![0.0f64; 38], vec![0.0f64; 38]);
            for i in 0..1500 {
                let phi = i as f64 * 0.0123 + if i % 2 == 0 { 0.0 } else { 2e3 };
                let p: Vec<f64> = (0..network.chambers())
                    .map(|c| 1e5 + 2e7 * ((c * 7 + i * 3) % 11) as f64 / 10.0)
                    .collect();
                let a = fields(&folded.evaluate(&network, phi, &p, &op));
                let b = fields(&direct.evaluate(&network, phi, &p, &op));
                for c in 0..38 {
                    worst[c] = worst[c].max((a[c] - b[c]).abs());
                    scale[c] = scale[c].max(b[c].abs());
                }
            }
            for c in 0..38 {
                assert!(
                    worst[c] <= 1e-10 * scale[c],
                    "field {c}: {} of {}",
                    worst[c],
                    scale[c]
                );
            }
            assert!(scale.iter().filter(|&&s| s > 0.0).count() > 30, "{scale:?}");
        }
    }
}
