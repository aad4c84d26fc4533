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

//!
//! Files: [`layout`] the tables laid out for the evaluation and their gathering, [`friction`]
//! the gap friction of the teeth, [`losses`] the bearings' and the teeth contact's friction.

mod friction;
mod layout;
mod losses;

pub use losses::ShaftLosses;

use crate::geometry::{Gear, PeriodicTable, SurfaceTables};
use crate::hydraulics::{Network, Operating};
use friction::ToothFriction;
use layout::{port_rows, Displaced, Layout};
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

fn median(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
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
        let layout = Layout::of(network, fold);
        let ports = port_rows(t);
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

        for (gi, loads) in [(0, &mut g), (1, &mut nn)] {
            self.add_gap_friction(loads, gi, &sums[gi], tooth0[gi], omega, h, s.tip_radius_m);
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
