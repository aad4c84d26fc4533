//! Gear loads and shaft torque (thesis III.2.4, Eq. 12-73; DESIGN.md section 5).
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
//!   moment (h/2) dp (r_a^2 - r_f^2) / 2 per face; tangential at the tooth. Couette part:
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
//! # Shaft torque (Eq. 12-13)
//!
//! Moment balance of G with the contact reaction: T = M_p,G + M_f,G - M_p,N - M_f,N, with
//! the friction moments CCW positive (G turns clockwise, so its friction moment is positive,
//! N's negative). Neglected and named in the CLI output: EHL friction of the teeth contact,
//! bearing friction, churning (Eq. 12), and the gears' inertia.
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

use crate::geometry::{Gear, LoadCoefficients, PeriodicTable, SurfaceTables};
use crate::hydraulics::{Network, Operating};
use serde::{Deserialize, Serialize};

/// Teeth per gear the load evaluation keeps its scratch for on the stack (pump definitions
/// allow 6 to 40).
const MAX_TEETH: usize = 40;

/// The loads on one gear at one instant (fixed frame; forces [N], moments [N m] CCW positive
/// about the gear's own centre, axial forces +z towards the rear plate).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct GearLoads {
    /// Pressure force (Eq. 43-50) [N].
    pub pressure_force: [f64; 2],
    /// Pressure moment (Eq. 14-21) [N m].
    pub pressure_moment: f64,
    /// Axial pressure force (Eq. 60-62) [N].
    pub pressure_axial: f64,
    /// Tip friction force (Eq. 51-52) [N] and moment (Eq. 29-31) [N m].
    pub tip_friction_force: [f64; 2],
    pub tip_friction_moment: f64,
    /// Side friction force (Eq. 53-54) [N] and moment (Eq. 33-37) [N m], both plates.
    pub side_friction_force: [f64; 2],
    pub side_friction_moment: f64,
    /// Radial-leakage friction force (Eq. 55-59) [N] and moment (Eq. 38-41) [N m].
    pub radial_friction_force: [f64; 2],
    pub radial_friction_moment: f64,
    /// Teeth contact force on this gear (Eq. 64-65) [N], its moment [N m] and its axial
    /// component (Eq. 66) [N].
    pub contact_force: [f64; 2],
    pub contact_moment: f64,
    pub contact_axial: f64,
}

impl GearLoads {
    /// Friction moment: tip + side + radial [N m].
    pub fn friction_moment(&self) -> f64 {
        self.tip_friction_moment + self.side_friction_moment + self.radial_friction_moment
    }

    /// Net radial (x, y) force on the gear, Eq. 67-68 [N]: what its bearings must carry.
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

    /// Net axial force, Eq. 69 [N] (the thrust the wear plates must carry).
    pub fn total_axial(&self) -> f64 {
        self.pressure_axial + self.contact_axial
    }

    /// Net moment about the gear's own axis [N m] (zero for the driven gear by
    /// construction; minus the shaft torque for the driving gear).
    pub fn total_moment(&self) -> f64 {
        self.pressure_moment + self.friction_moment() + self.contact_moment
    }

    /// Magnitude of the radial force, Eq. 70-71 [N].
    pub fn radial_magnitude(&self) -> f64 {
        let f = self.total_force();
        f[0].hypot(f[1])
    }

    /// Direction of the radial force from +x towards +y, Eq. 70-71 (atan2, all quadrants)
    /// [rad].
    pub fn direction(&self) -> f64 {
        let f = self.total_force();
        f[1].atan2(f[0])
    }

    /// Polar angle of the 3D resultant from the +z axis, Eq. 72-73 (theta = arccot(F_z /
    /// F_radial)) [rad]; pi/2 for spur gears.
    pub fn polar_angle(&self) -> f64 {
        self.radial_magnitude().atan2(self.total_axial())
    }
}

/// The loads on both gears and the shaft torque at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct PumpLoads {
    pub drive: GearLoads,
    pub driven: GearLoads,
    /// Contact force along the transverse line of action [N] (Eq. 63), positive when G
    /// drives N.
    pub contact_force: f64,
    /// Driving-shaft torque, Eq. 12-13 without the neglected terms [N m], positive when the
    /// shaft drives the pump.
    pub shaft_torque: f64,
    /// Pressure part of the shaft torque, M_p,G - M_p,N [N m].
    pub pressure_torque: f64,
    /// Friction part of the shaft torque, M_f,G - M_f,N [N m].
    pub friction_torque: f64,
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
    helix_shift: f64,
    tooth_polar_moment: f64,
    sector_polar_moment: f64,
    sector_area: f64,
    radial_length: f64,
    tooth_radial_extent: f64,
    tooth_r2_extent: f64,
    /// The load coefficients of the reference chamber of G and of N, interleaved per sample
    /// as [on G: fx, fy, M, fz, on N: fx, fy, M, fz] (one cache line per sample), a copy of
    /// the tables' `load_on_drive` / `load_on_driven` for a fast evaluation.
    packed: [Vec<[f64; 8]>; 2],
    /// The tooth pitch in samples when it is a whole number of them (then the chambers'
    /// table positions are one position shifted by whole samples), else `None`.
    pitch_samples: Option<usize>,
}

#[inline]
fn lin(t: &PeriodicTable, (i, j, f): (usize, usize, f64)) -> f64 {
    let v = &t.values;
    v[i] + f * (v[j] - v[i])
}

/// Add p times the load coefficients at `loc` to `g`.
fn pack(on_g: &LoadCoefficients, on_n: &LoadCoefficients) -> Vec<[f64; 8]> {
    (0..on_g.force_x.len())
        .map(|i| {
            [
                on_g.force_x.values[i],
                on_g.force_y.values[i],
                on_g.moment.values[i],
                on_g.force_axial.values[i],
                on_n.force_x.values[i],
                on_n.force_y.values[i],
                on_n.moment.values[i],
                on_n.force_axial.values[i],
            ]
        })
        .collect()
}

/// Add p times the packed coefficients at `loc` to the loads on G and on N.
#[inline]
fn add_packed(
    g: &mut GearLoads,
    n: &mut GearLoads,
    rows: &[[f64; 8]],
    p: f64,
    (i, j, f): (usize, usize, f64),
) {
    let (a, b) = (&rows[i], &rows[j]);
    let v = |c: usize| p * (a[c] + f * (b[c] - a[c]));
    g.pressure_force[0] += v(0);
    g.pressure_force[1] += v(1);
    g.pressure_moment += v(2);
    g.pressure_axial += v(3);
    n.pressure_force[0] += v(4);
    n.pressure_force[1] += v(5);
    n.pressure_moment += v(6);
    n.pressure_axial += v(7);
}

#[inline]
fn add_pressure(g: &mut GearLoads, c: &LoadCoefficients, p: f64, loc: (usize, usize, f64)) {
    g.pressure_force[0] += p * lin(&c.force_x, loc);
    g.pressure_force[1] += p * lin(&c.force_y, loc);
    g.pressure_moment += p * lin(&c.moment, loc);
    g.pressure_axial += p * lin(&c.force_axial, loc);
}

fn median(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

impl LoadModel {
    /// Derive the constants from the network's tables and gaps.
    pub fn new(network: &Network) -> Self {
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
        Self {
            base_radius,
            line_of_action: [alpha.sin(), -alpha.cos()],
            axial_per_transverse: base_radius * twist,
            twist,
            helix_shift: s.helix_shift_rad,
            tooth_polar_moment: tooth_area * 0.5 * (r_a * r_a + r_f * r_f),
            sector_polar_moment: std::f64::consts::TAU / z * (r_f.powi(4) - r_s.powi(4)) / 4.0,
            sector_area: std::f64::consts::PI / z * (r_f * r_f - r_s * r_s),
            radial_length: (r_f - r_s).max(1e-6),
            tooth_radial_extent: r_a - r_f,
            tooth_r2_extent: 0.5 * (r_a * r_a - r_f * r_f),
            pitch_samples: {
                let q = t.pitch() / t.dphi;
                let r = q.round();
                (r >= 1.0 && (q - r).abs() < 1e-9 * r).then_some(r as usize)
            },
            packed: [
                pack(&t.drive.load_on_drive, &t.drive.load_on_driven),
                pack(&t.driven.load_on_drive, &t.driven.load_on_driven),
            ],
        }
    }

    /// Base radius of the working line of action r_b [m].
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

    /// Where chamber `k` reads its tables at shaft angle `phi` (`loc0` is chamber 0's).
    #[inline]
    fn chamber_loc(
        &self,
        t: &SurfaceTables,
        phi: f64,
        loc0: (usize, usize, f64),
        k: usize,
    ) -> (usize, usize, f64) {
        let n = t.samples();
        match self.pitch_samples {
            // Chamber k reads its table k pitches earlier: the same fraction, whole
            // samples back (exact when the pitch is a multiple of the table step).
            Some(q) => {
                let shift = (k * q) % n;
                let i = (loc0.0 + n - shift) % n;
                (i, if i + 1 == n { 0 } else { i + 1 }, loc0.2)
            }
            None => PeriodicTable::locate(n, t.dphi, t.chamber_phase(phi, k)),
        }
    }

    /// All loads at shaft angle `phi` with chamber pressures `p` (G0..G(z-1), N0..N(z-1))
    /// and the boundary conditions `op`. `network` must share the tables this model was
    /// built from (its gaps and gear-centre offsets may differ: they are read at each call).
    pub fn evaluate(&self, network: &Network, phi: f64, p: &[f64], op: &Operating) -> PumpLoads {
        let t = &network.tables;
        let s = &t.summary;
        let n = t.samples();
        let z = network.teeth;
        let pitch = t.pitch();
        let omega = op.omega.abs();
        let fluid = &network.fluid;
        let h = network.lateral_gap;
        let land = t.leakage.tip_land_width.max(f64::MIN_POSITIVE);
        let (mut g, mut nn) = (GearLoads::default(), GearLoads::default());

        let loc = PeriodicTable::locate(n, t.dphi, phi);
        let loc0 = loc;
        for (pb, on_g, on_n) in [
            (op.p_inlet, &t.inlet_load_on_drive, &t.inlet_load_on_driven),
            (
                op.p_outlet,
                &t.outlet_load_on_drive,
                &t.outlet_load_on_driven,
            ),
        ] {
            add_pressure(&mut g, on_g, pb, loc);
            add_pressure(&mut nn, on_n, pb, loc);
        }
        // Friction directions at mid face width (the sections turn by Delta over b). The
        // tooth angles step by one pitch: rotate (cos, sin) instead of calling sin_cos.
        let phi_mid = phi + 0.5 * self.helix_shift;
        let (sp, cp) = pitch.sin_cos();
        let mut rot_g = {
            let (s0, c0) = t.tooth_angle(Gear::Drive, 0, phi_mid).sin_cos();
            [c0, s0]
        };
        let mut rot_n = {
            let (s0, c0) = t.tooth_angle(Gear::Driven, 0, phi_mid).sin_cos();
            [c0, s0]
        };
        // Half-pitch rotation from a tooth to the chamber ahead of it: -pitch/2 for G
        // (which turns clockwise), +pitch/2 for N.
        let (sh, ch_) = (0.5 * pitch).sin_cos();
        let constant_viscosity = fluid.viscosity_pressure_coefficient == 0.0;
        let tip_speed = omega * s.tip_radius_m;
        let inv_fade_length = 1.0 / (0.05 * land);
        let radial_shear_per_pa = 0.5 * h / self.radial_length;
        // Local tip gaps of all teeth at once (one sin_cos per gear, `Network::tip_gaps`).
        // On the stack for the teeth counts a pump definition allows.
        let (mut locs_stack, mut gaps_stack) = ([(0, 0, 0.0); MAX_TEETH], [0.0; 2 * MAX_TEETH]);
        let (mut locs_heap, mut gaps_heap) = (Vec::new(), Vec::new());
        let (locs, gaps): (&mut [(usize, usize, f64)], &mut [f64]) = if z <= MAX_TEETH {
            (&mut locs_stack[..z], &mut gaps_stack[..2 * z])
        } else {
            locs_heap.resize(z, (0, 0, 0.0));
            gaps_heap.resize(2 * z, 0.0);
            (&mut locs_heap, &mut gaps_heap)
        };
        for (k, l) in locs.iter_mut().enumerate() {
            *l = self.chamber_loc(t, phi, loc0, k);
        }
        network.tip_gaps(phi, locs, gaps);
        let mut side_couette = [0.0; 2];
        let mut radial_couette = [0.0; 2];
        for k in 0..z {
            let loc = locs[k];
            // Pressure loads (Eq. 14-28, 43-50, 60-62).
            add_packed(&mut g, &mut nn, &self.packed[0], p[k], loc);
            add_packed(&mut g, &mut nn, &self.packed[1], p[z + k], loc);
            for (gi, gear, offset) in [(0, Gear::Drive, 0), (1, Gear::Driven, z)] {
                let (loads, [ca, sa], motion_sign, resist) = if gi == 0 {
                    (&mut g, rot_g, -1.0, 1.0)
                } else {
                    (&mut nn, rot_n, 1.0, -1.0)
                };
                // Unit vector of the motion of the tooth at fixed-frame angle a; a resisting
                // moment is CCW for G (which turns clockwise), CW for N.
                let motion = [-motion_sign * sa, motion_sign * ca];
                let (ahead, behind) = (p[offset + k], p[offset + (k + 1) % z]);
                // Tip (Eq. 29-31): shear on the covered land, against the motion.
                let seal = network.tip_sealing_length(gear, loc);
                let gap = gaps[gi * z + k];
                if seal > 0.0 && gap > 0.0 {
                    let mu = if constant_viscosity {
                        fluid.mu_0
                    } else {
                        fluid.viscosity(0.5 * (ahead + behind))
                    };
                    // Eq. 29-30: b l_tip (mu u / h + h/2 dp / l_tip). The Poiseuille part,
                    // b h/2 dp, does not depend on the covered length; it fades out below 5 %
                    // of the land as the leakage conductance does (`tip_leakage`), so that a
                    // round-off sliver of cover does not carry the full pressure drop.
                    let fade = (seal * inv_fade_length).min(1.0);
                    // Eq. 29 (`leakage::gap_shear_stress` with u = 0 and with dp = 0, inlined)
                    let couette = mu * tip_speed / gap;
                    let poiseuille = 0.5 * gap * (ahead - behind);
                    let f = s.face_width_m * (couette * seal + poiseuille * fade); // Eq. 30
                    loads.tip_friction_force[0] -= f * motion[0]; // Eq. 51-52
                    loads.tip_friction_force[1] -= f * motion[1];
                    loads.tip_friction_moment += resist * f * s.tip_radius_m; // Eq. 31
                }
                if h > 0.0 {
                    // Side faces (Eq. 33-37), both plates: pressure part per tooth.
                    let dp = ahead - behind;
                    let f = 2.0 * 0.5 * h * dp * self.tooth_radial_extent; // Eq. 34, 36-37
                    loads.side_friction_force[0] -= f * motion[0]; // Eq. 53-54
                    loads.side_friction_force[1] -= f * motion[1];
                    loads.side_friction_moment +=
                        resist * 2.0 * 0.5 * h * dp * self.tooth_r2_extent; // Eq. 35-37
                    side_couette[gi] += if constant_viscosity {
                        fluid.mu_0
                    } else {
                        fluid.viscosity(0.5 * (ahead + behind))
                    };
                    // Radial leakage (Eq. 38-41, 55-59) under chamber k, centred half a
                    // pitch ahead of tooth k.
                    let pc = p[offset + k];
                    radial_couette[gi] += if constant_viscosity {
                        fluid.mu_0
                    } else {
                        fluid.viscosity(0.5 * (pc + network.drain_pressure))
                    };
                    let cc = ca * ch_ - motion_sign * sa * sh;
                    let sc = sa * ch_ + motion_sign * ca * sh;
                    let tau = radial_shear_per_pa * (pc - network.drain_pressure); // Eq. 55
                    let f = 2.0 * tau * self.sector_area; // Eq. 57, both faces
                    loads.radial_friction_force[0] -= f * cc; // Eq. 58-59, inwards
                    loads.radial_friction_force[1] -= f * sc;
                }
            }
            // Next tooth: G's tooth k+1 is one pitch counter-clockwise, N's one clockwise.
            rot_g = [rot_g[0] * cp - rot_g[1] * sp, rot_g[1] * cp + rot_g[0] * sp];
            rot_n = [rot_n[0] * cp + rot_n[1] * sp, rot_n[1] * cp - rot_n[0] * sp];
        }
        if h > 0.0 {
            // Couette parts: sum of mu over the teeth / sectors times the polar moments.
            for (gi, loads, resist) in [(0, &mut g, 1.0), (1, &mut nn, -1.0)] {
                loads.side_friction_moment +=
                    resist * 2.0 * omega / h * side_couette[gi] * self.tooth_polar_moment; // Eq. 33-37
                loads.radial_friction_moment +=
                    resist * 2.0 * omega / h * radial_couette[gi] * self.sector_polar_moment;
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
        let [lx, ly] = self.line_of_action;
        nn.contact_force = [f_t * lx, f_t * ly]; // Eq. 65
        g.contact_force = [-f_t * lx, -f_t * ly]; // Eq. 64
        nn.contact_moment = f_t * self.base_radius;
        g.contact_moment = f_t * self.base_radius;
        // Eq. 66 on the base-cylinder tangent plane: F_z = -tau M_z (tau_G = -Delta/b).
        g.contact_axial = self.twist * g.contact_moment;
        nn.contact_axial = -self.twist * nn.contact_moment;

        let pressure_torque = g.pressure_moment - nn.pressure_moment;
        let friction_torque = g.friction_moment() - nn.friction_moment();
        PumpLoads {
            drive: g,
            driven: nn,
            contact_force: f_t,
            shaft_torque: pressure_torque + friction_torque, // Eq. 12-13
            pressure_torque,
            friction_torque,
        }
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
}
