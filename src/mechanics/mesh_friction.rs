//! Sliding friction of the teeth contact, M_EHL of the thesis's Eq. 12.
//!
//! # Kinematics (involute gears, transverse section; frame of `geometry::tables`)
//!
//! G's centre is at the origin, N's at (a_w, 0), the pitch point P at (r_w, 0). A contact on
//! the drive flanks lies on the line of action through P with direction
//! u = (sin alpha_w, -cos alpha_w), at signed distance s from P (s > 0 towards the inlet,
//! -y); the coast flanks (dual-flank contact) touch on the mirrored line
//! (-sin alpha_w, -cos alpha_w). The distances from the contact to the two base tangent
//! points, the involutes' radii of curvature, are rho_G = r_w sin alpha_w + s and
//! rho_N = r_w sin alpha_w - s on the drive line, swapped on the coast line. Both profiles
//! move along the common tangent at omega rho (equal gears, equal speeds), so the sliding
//! speed is v_s = omega |rho_G - rho_N| = 2 omega |s| and the sum (entraining) speed
//! v_sum = omega (rho_G + rho_N) = 2 omega r_w sin alpha_w. Sliding changes sign at the pitch
//! point, where it vanishes.
//!
//! Where the contacts are: the contact on a flank of G moves along its line at r_b omega
//! (the involute rolls off the base circle), and the contacts of consecutive teeth are one
//! base pitch p_bt = r_b 2 pi / z apart. A drive contact is at P when a drive flank of G
//! (the clockwise side of a tooth at centre angle k pitch - phi) passes through P, i.e.
//! when k pitch - phi - psi(r_w) = 0 with psi the half tooth angle (`GearPair::
//! half_tooth_angle`); hence s_j = r_b (phi + psi(r_w) - j pitch), and on the coast line
//! s_j = r_b (phi - psi(r_w) - j pitch). Contacts exist where |s| <= g =
//! sqrt(r_a^2 - r_b^2) - r_w sin alpha_w (the path of contact between the tip circles).
//! Helical gears: the section at depth z is the front section at phi + z Delta / b
//! (Eq. 9-10); the face is cut into [`HELICAL_SLICES`] slices.
//!
//! # Load
//!
//! The transverse contact force F_t is the one of the moment balance of N (Eq. 63), the
//! normal force F_t / cos(beta_b). Which flanks carry it: the drive flanks when F_t > 0, the
//! coast flanks when F_t < 0 (N ahead of G). The load is shared among the contacts of the
//! loaded line in proportion to their length of contact line (equal per slice and contact:
//! a uniform load per unit length of the contact lines, the usual rigid-tooth assumption,
//! e.g. ISO 6336-1's mean load; tooth stiffness and load-sharing ramps are not modelled).
//!
//! # Friction coefficient: Benedict & Kelley (1961)
//!
//! Benedict, G. H. and Kelley, B. W., "Instantaneous coefficients of gear tooth friction",
//! ASLE Transactions 4 (1961) 59-70, fitted to disc-machine tests of gear steels with
//! mineral oils: mu = 0.0127 C_R log10(3.17e8 W / (nu v_s v_sum^2)) with W the normal load
//! per unit face width [lbf/in], nu the oil's absolute viscosity at the inlet temperature
//! \[cP\], v_s, v_sum the sliding and sum speeds [in/s]. In SI (W [N/m], speeds [m/s],
//! viscosity [mPa s]) the constant is 3.17e8 / (175.127 x 39.37^3) = 29.66. The roughness
//! factor C_R = 50 / (50 - S) (S the mean rms roughness of the flanks in micro-inch) is
//! [`roughness_factor`] of `gears.flank_roughness_um`: 1 for smooth flanks (the default), 1.46
//! for a ground finish of 0.4 um = 15.7 micro-inch. The correlation diverges as v_s -> 0
//! at the pitch point; mu is limited to [`MAX_FRICTION_COEFFICIENT`] (boundary friction of
//! lubricated steel) and to >= 0. The dissipation mu F v_s vanishes at the pitch point all
//! the same.
//!
//! # Moments and torque
//!
//! The friction force mu F_n on G opposes G's sliding relative to N, so its moment about
//! G's centre in G's sense of rotation is -mu F_n sgn(rho_G - rho_N) rho_G; on N, in N's
//! sense, +mu F_n sgn(rho_G - rho_N) rho_N. Their powers sum to -mu F_n v_s, the
//! dissipation, whichever gear drives. In the CCW-positive convention of `loads` (G turns
//! clockwise, N counter-clockwise) both are +mu F_n sgn(rho_G - rho_N) rho.
//!
//! | name | unit | value | description |
//! |---|---|---|---|
//! | [`BENEDICT_KELLEY_SLOPE`] | - | 0.0127 | factor of the log |
//! | [`BENEDICT_KELLEY_SI`] | - | 29.66 | constant of the log argument, SI units with viscosity in mPa s |
//! | [`MAX_FRICTION_COEFFICIENT`] | - | 0.1 | upper limit of mu |
//! | [`HELICAL_SLICES`] | - | 16 | slices over the face width of a helical pair |

use crate::config::PumpDefinition;
use crate::error::GeometryError;
use crate::geometry::GearPair;
use std::f64::consts::TAU;

/// Factor of the log in Benedict & Kelley's correlation.
pub const BENEDICT_KELLEY_SLOPE: f64 = 0.0127;
/// Constant of the log argument of Benedict & Kelley's correlation with the load per unit
/// width in N/m, speeds in m/s and viscosity in mPa s (3.17e8 in lbf/in, in/s, cP).
pub const BENEDICT_KELLEY_SI: f64 = 29.66;
/// Upper limit of the friction coefficient: boundary friction of lubricated steel
/// (0.08-0.12), where the correlation's log diverges near the pitch point.
pub const MAX_FRICTION_COEFFICIENT: f64 = 0.1;
/// Slices over the face width of a helical pair (one for spur gears).
pub const HELICAL_SLICES: usize = 16;

/// Metres per micro-inch, the unit of Benedict & Kelley's roughness S.
pub const MICRO_INCH: f64 = 25.4e-9;

/// Benedict & Kelley's roughness factor C_R = 50 / (50 - S) of the rms flank roughness
/// `roughness` \[m\] (S in micro-inch): 1 for smooth flanks.
pub fn roughness_factor(roughness: f64) -> f64 {
    50.0 / (50.0 - roughness / MICRO_INCH)
}

/// Benedict & Kelley's friction coefficient of smooth flanks (C_R = 1) at normal load per
/// unit face width `w` [N/m], sliding speed `v_s` and sum speed `v_sum` [m/s], viscosity
/// `viscosity` [Pa s], within [0, [`MAX_FRICTION_COEFFICIENT`]].
pub fn benedict_kelley(w: f64, v_s: f64, v_sum: f64, viscosity: f64) -> f64 {
    benedict_kelley_rough(w, v_s, v_sum, viscosity, 1.0)
}

/// [`benedict_kelley`] of flanks of roughness factor `c_r` ([`roughness_factor`]).
pub fn benedict_kelley_rough(w: f64, v_s: f64, v_sum: f64, viscosity: f64, c_r: f64) -> f64 {
    let denominator = viscosity * 1e3 * v_s.abs() * v_sum * v_sum;
    if w.is_nan() || w <= 0.0 {
        return 0.0;
    }
    if denominator.is_nan() || denominator <= 0.0 {
        return MAX_FRICTION_COEFFICIENT;
    }
    let arg = BENEDICT_KELLEY_SI * w / denominator;
    (BENEDICT_KELLEY_SLOPE * c_r * arg.log10()).clamp(0.0, MAX_FRICTION_COEFFICIENT)
}

/// `y.round()` (halves away from zero) by truncation: the baseline x86-64 target has no
/// rounding instruction (SSE4.1), so `f64::round` is a library call, once per slice and
/// contact search. The same value for every finite |y| < 2^63 (y - trunc(y) is exact, and
/// beyond 2^52 every y is whole), but for the sign of a zero; -0.0 and 0.0 give the same
/// contacts. Not finite: no contact either way (the distances are not finite).
fn round_half_away_from_zero(y: f64) -> f64 {
    let whole = (y as i64) as f64;
    let fraction = y - whole;
    if fraction >= 0.5 {
        whole + 1.0
    } else if fraction <= -0.5 {
        whole - 1.0
    } else {
        whole
    }
}

/// Which line of action carries the contact force.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flank {
    /// G's drive flanks (F_t > 0: G drives N).
    Drive,
    /// G's coast flanks (F_t < 0: dual-flank contact, N ahead of G).
    Coast,
}

/// One contact of the loaded line in one slice of the face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Signed distance from the pitch point along the line (> 0 towards the inlet) \[m\].
    pub s: f64,
    /// Radii of curvature of G's and N's involutes at the contact \[m\].
    pub rho_drive: f64,
    pub rho_driven: f64,
    /// The contact point in the fixed frame \[m\].
    pub point: [f64; 2],
    /// Share of the transverse contact force carried here (the shares sum to 1).
    pub share: f64,
}

/// The friction of the contacts at one instant, per unit transverse contact force.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct MeshFrictionMoments {
    /// Friction moment on G, CCW positive, per newton of |F_t| \[m\].
    pub on_drive: f64,
    /// Friction moment on N, CCW positive, per newton of |F_t| \[m\].
    pub on_driven: f64,
}

/// Contacts per slice of the face at most: the teeth next to the one nearest the section's
/// pitch point and that one ([`MeshFriction::contact_set`] looks at no others).
const CANDIDATES_PER_SLICE: usize = 3;
/// Contacts of one line at one instant at most.
const MAX_CONTACTS: usize = HELICAL_SLICES * CANDIDATES_PER_SLICE;

impl Flank {
    /// The flanks a transverse contact force `f_t` loads: the drive flanks when it is
    /// positive, the coast flanks otherwise.
    pub fn loaded_by(f_t: f64) -> Self {
        if f_t > 0.0 {
            Flank::Drive
        } else {
            Flank::Coast
        }
    }
}

/// The contacts of one line of action at one shaft angle: their signed distances from the
/// pitch point, slice after slice. What the shaft angle alone fixes of the contact friction,
/// found once and read by every pass that needs it (the two passes of the force balance in
/// `loads`, whose contact forces differ but whose contacts do not).
#[derive(Debug, Clone, Copy)]
struct ContactSet {
    flank: Flank,
    len: usize,
    s: [f64; MAX_CONTACTS],
}

impl ContactSet {
    fn empty(flank: Flank) -> Self {
        Self {
            flank,
            len: 0,
            s: [0.0; MAX_CONTACTS],
        }
    }

    /// Share of the transverse contact force each contact carries (equal shares).
    fn share(&self) -> f64 {
        1.0 / self.len.max(1) as f64
    }

    /// The contacts' distances s from the pitch point \[m\].
    fn distances(&self) -> &[f64] {
        &self.s[..self.len]
    }
}

/// The contact friction at one shaft angle, asked for at several contact forces (the
/// passes of the force balance in `loads`): the contacts of a flank are found at the first
/// call that loads it and kept for the next, the forces changing the friction coefficients
/// but not where the teeth touch.
#[derive(Debug, Clone)]
pub struct MeshAt<'a> {
    mesh: &'a MeshFriction,
    phi: f64,
    contacts: ContactSet,
    /// Whether `contacts` holds the contacts of its flank at `phi` yet.
    found: bool,
}

impl MeshAt<'_> {
    /// [`MeshFriction::moments`] at this shaft angle.
    pub fn moments(&mut self, f_t: f64, omega: f64, viscosity: f64) -> MeshFrictionMoments {
        if f_t == 0.0 || omega == 0.0 {
            return MeshFrictionMoments::default();
        }
        let flank = Flank::loaded_by(f_t);
        if !self.found || self.contacts.flank != flank {
            // Filled in place: the set is a few hundred bytes.
            self.mesh.find_contacts(self.phi, flank, &mut self.contacts);
            self.found = true;
        }
        self.mesh.moments_of(&self.contacts, f_t, omega, viscosity)
    }
}

/// Constants of the contact friction, from the gear pair.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshFriction {
    base_radius: f64,
    pitch_point: f64,
    /// r_w sin(alpha_w): distance from the pitch point to either base tangent point [m].
    rolling_arm: f64,
    sin_alpha: f64,
    cos_alpha: f64,
    /// Half length of the path of contact g [m] (equal gears: symmetric about P).
    half_path: f64,
    pitch: f64,
    /// psi(r_w): half tooth angle of G at the working pitch radius [rad].
    half_tooth: f64,
    face_width: f64,
    cos_base_helix: f64,
    slices: usize,
    /// Benedict & Kelley's roughness factor C_R of the flanks.
    roughness_factor: f64,
    /// Shaft-angle shift of slice k's section, (k + 1/2) / n Delta [rad] (the first
    /// `slices` entries): a constant of the geometry, not recomputed per contact search.
    slice_shifts: [f64; HELICAL_SLICES],
}

impl MeshFriction {
    /// From the pump definition (the involute pair of `geometry::GearPair`).
    pub fn new(pump: &PumpDefinition) -> Result<Self, GeometryError> {
        let pair = GearPair::from_definition(pump)?;
        let r_w = pair.working_pitch_radius();
        let alpha = pair.working_pressure_angle;
        let r_b = pair.base_radius;
        let helix_shift = pair.helix_shift();
        // tan(beta_b) = tan(beta) cos(alpha_t).
        let base_helix = (pair.helix_angle.tan() * pair.transverse_pressure_angle.cos()).atan();
        let slices = if helix_shift == 0.0 {
            1
        } else {
            HELICAL_SLICES
        };
        let mut slice_shifts = [0.0; HELICAL_SLICES];
        for (k, shift) in slice_shifts[..slices].iter_mut().enumerate() {
            *shift = (k as f64 + 0.5) / slices as f64 * helix_shift;
        }
        Ok(Self {
            base_radius: r_b,
            pitch_point: r_w,
            rolling_arm: r_w * alpha.sin(),
            sin_alpha: alpha.sin(),
            cos_alpha: alpha.cos(),
            half_path: (pair.tip_radius.powi(2) - r_b * r_b).sqrt() - r_w * alpha.sin(),
            pitch: TAU / pair.teeth as f64,
            half_tooth: pair.half_tooth_angle(r_w),
            face_width: pair.face_width,
            cos_base_helix: base_helix.cos(),
            slices,
            roughness_factor: roughness_factor(pump.gears.si().flank_roughness),
            slice_shifts,
        })
    }

    /// Sum (entraining) speed of the profiles 2 omega r_w sin(alpha_w) [m/s].
    pub fn sum_speed(&self, omega: f64) -> f64 {
        2.0 * omega.abs() * self.rolling_arm
    }

    /// Half length of the path of contact \[m\].
    pub fn half_path(&self) -> f64 {
        self.half_path
    }

    /// cos(beta_b): transverse over normal contact force.
    pub fn cos_base_helix(&self) -> f64 {
        self.cos_base_helix
    }

    /// The contacts of `flank` at shaft angle `phi` over all slices of the face.
    fn contact_set(&self, phi: f64, flank: Flank) -> ContactSet {
        let mut set = ContactSet::empty(flank);
        self.find_contacts(phi, flank, &mut set);
        set
    }

    /// [`Self::contact_set`] into `set`.
    fn find_contacts(&self, phi: f64, flank: Flank, set: &mut ContactSet) {
        let offset = match flank {
            Flank::Drive => self.half_tooth,
            Flank::Coast => -self.half_tooth,
        };
        set.flank = flank;
        set.len = 0;
        for shift in &self.slice_shifts[..self.slices] {
            // s_j = r_b (phi + offset - j pitch) for the teeth near the mesh.
            let x = (phi + shift) + offset;
            let j0 = round_half_away_from_zero(x / self.pitch);
            for dj in [-1.0, 0.0, 1.0] {
                let s = self.base_radius * (x - (j0 + dj) * self.pitch);
                if s.abs() <= self.half_path {
                    set.s[set.len] = s;
                    set.len += 1;
                }
            }
        }
    }

    /// Radii of curvature (rho_G, rho_N) of the involutes at distance `s` on `flank`'s line.
    fn radii(&self, flank: Flank, s: f64) -> (f64, f64) {
        match flank {
            Flank::Drive => (self.rolling_arm + s, self.rolling_arm - s),
            Flank::Coast => (self.rolling_arm - s, self.rolling_arm + s),
        }
    }

    /// Calls `f` for every contact of `flank` at shaft angle `phi` over all slices of the
    /// face, with its share of the load.
    fn visit(&self, phi: f64, flank: Flank, f: &mut dyn FnMut(Contact)) {
        let set = self.contact_set(phi, flank);
        let share = set.share();
        let mirror = match flank {
            Flank::Drive => 1.0,
            Flank::Coast => -1.0,
        };
        for &s in set.distances() {
            let (rho_drive, rho_driven) = self.radii(flank, s);
            f(Contact {
                s,
                rho_drive,
                rho_driven,
                point: [
                    self.pitch_point + mirror * s * self.sin_alpha,
                    -s * self.cos_alpha,
                ],
                share,
            })
        }
    }

    /// The contacts of `flank` at shaft angle `phi`, over all slices of the face.
    pub fn contacts(&self, phi: f64, flank: Flank) -> Vec<Contact> {
        let mut out = Vec::new();
        self.visit(phi, flank, &mut |c| out.push(c));
        out
    }

    /// Normal load per unit length of contact line of a contact with `share` of the transverse
    /// force `f_t` [N/m]: its share of F_t / cos(beta_b) over its slice's contact line
    /// (b / n) / cos(beta_b).
    fn line_load(&self, share: f64, f_t: f64) -> f64 {
        share * f_t.abs() * self.slices as f64 / self.face_width
    }

    /// Friction moments per unit transverse contact force at shaft angle `phi`, shaft
    /// speed `omega`, viscosity `viscosity` [Pa s], with the friction coefficients taken at
    /// the transverse contact force `f_t` \[N\] (its sign picks the loaded flanks).
    pub fn moments(&self, phi: f64, f_t: f64, omega: f64, viscosity: f64) -> MeshFrictionMoments {
        self.at(phi).moments(f_t, omega, viscosity)
    }

    /// The contact friction at shaft angle `phi`, for several contact forces (see
    /// [`MeshAt`]).
    pub fn at(&self, phi: f64) -> MeshAt<'_> {
        MeshAt {
            mesh: self,
            phi,
            contacts: ContactSet::empty(Flank::Drive),
            found: false,
        }
    }

    /// [`Self::moments`] over the contacts `contacts`, those of the flank `f_t` loads.
    fn moments_of(
        &self,
        contacts: &ContactSet,
        f_t: f64,
        omega: f64,
        viscosity: f64,
    ) -> MeshFrictionMoments {
        let mut m = MeshFrictionMoments::default();
        let v_sum = self.sum_speed(omega);
        // Equal shares: one line load for all the contacts.
        let share = contacts.share();
        let line_load = self.line_load(share, f_t);
        for &s in contacts.distances() {
            let (rho_drive, rho_driven) = self.radii(contacts.flank, s);
            let diff = rho_drive - rho_driven;
            let mu = benedict_kelley_rough(
                line_load,
                omega.abs() * diff.abs(),
                v_sum,
                viscosity,
                self.roughness_factor,
            );
            let per = mu * share / self.cos_base_helix * diff.signum();
            m.on_drive += per * rho_drive;
            m.on_driven += per * rho_driven;
        }
        // Reverse rotation reverses the sliding.
        if omega < 0.0 {
            m.on_drive = -m.on_drive;
            m.on_driven = -m.on_driven;
        }
        m
    }

    /// The power the contact friction dissipates \[W\] at shaft angle `phi` under the
    /// transverse contact force `f_t` (coefficients at `f_t` too): the sum of mu F_n v_s
    /// over the contacts, v_s from the rigid-body velocities of the two gears at each
    /// contact point (independent of the moment arms [`Self::moments`] uses).
    pub fn dissipation(&self, phi: f64, f_t: f64, omega: f64, viscosity: f64) -> f64 {
        if f_t == 0.0 || omega == 0.0 {
            return 0.0;
        }
        let flank = Flank::loaded_by(f_t);
        let v_sum = self.sum_speed(omega);
        let a = 2.0 * self.pitch_point;
        let mut power = 0.0;
        self.visit(phi, flank, &mut |c| {
            let [x, y] = c.point;
            // G turns clockwise about (0, 0), N counter-clockwise about (a, 0).
            let v_g = [omega * y, -omega * x];
            let v_n = [-omega * y, omega * (x - a)];
            let v_s = (v_g[0] - v_n[0]).hypot(v_g[1] - v_n[1]);
            let diff = c.rho_drive - c.rho_driven;
            let mu = benedict_kelley_rough(
                self.line_load(c.share, f_t),
                omega.abs() * diff.abs(),
                v_sum,
                viscosity,
                self.roughness_factor,
            );
            power += mu * c.share * f_t.abs() / self.cos_base_helix * v_s;
        });
        power
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The truncation rounding is `f64::round` on whole numbers, halves, their neighbours,
    /// small and large magnitudes of both signs (zeros compared by value).
    #[test]
    fn rounding_by_truncation_is_round() {
        let mut ys = vec![0.0, -0.0, 0.49999999999999994, 0.5, 2.5, -2.5, 1e15 + 0.5];
        ys.extend([4503599627370495.5, 4503599627370497.0, 9.2e18, -9.2e18]);
        for k in -2000..=2000 {
            let y = k as f64 * 0.25;
            ys.extend([y, y.next_up(), y.next_down(), y * 1e-3, y * 977.0 + 0.123]);
        }
        for y in ys {
            assert_eq!(round_half_away_from_zero(y), y.round(), "{y:e}");
        }
    }
}
