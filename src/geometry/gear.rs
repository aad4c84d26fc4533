//! Involute gears as polygons, and the meshing of the pair.
//!
//! Everything downstream of this module works on the polygon ([`GearProfile`]): the
//! involute formulas only build it and give the oracle values. A profile read from CAD
//! would only have to fill a [`GearProfile`] (vertices, tooth centres, tip-land indices).
//!
//! Conventions (see `tables.rs`): gear G (driving) at the origin, gear N (driven) at
//! (a, 0). The shaft angle phi turns G clockwise and N counter-clockwise, so that the tooth
//! spaces carry the fluid round the outside of both gears from the inlet (-y) to the
//! outlet (+y), and the teeth in the mesh travel from the outlet side to the inlet side.
//!
//! Root simplification: the involute runs down to the base circle; below it the flank is
//! radial down to the root circle, where it meets the root arc in a sharp corner (no
//! trochoid, no fillet). The interference check guarantees that the mating tip never
//! reaches below the base circle, so the simplified part is never in contact.

use crate::config::{involute, Gears, PumpDefinition};
use crate::error::GeometryError;
use std::f64::consts::{PI, TAU};

/// Roll-angle steps of each involute flank (uniform in roll angle: chord sag is a fixed
/// fraction of the local radius of curvature, below 0.5 um for the reference pump).
const FLANK_STEPS: usize = 48;
/// Angular step of the tip land and root arcs [rad].
const ARC_STEP: f64 = 0.5 * PI / 180.0;
/// Points of the radial part of the flank below the base circle.
const RADIAL_STEPS: usize = 4;

/// Inverse of the involute function by Newton iteration (inv a = tan a - a), a in (0, pi/2).
pub fn inverse_involute(value: f64) -> f64 {
    // Starting point from the series inv a ~ a^3/3 (good below 0.5 rad), then Newton on a
    // function whose derivative tan^2 a is positive and increasing: converges monotonically.
    let mut a = (3.0 * value).cbrt().min(1.4);
    for _ in 0..60 {
        let f = involute(a) - value;
        let t = a.tan();
        let step = f / (t * t).max(1e-300);
        a -= step;
        if a <= 0.0 {
            a = 1e-6;
        }
        if step.abs() < 1e-15 {
            break;
        }
    }
    a
}

/// One gear outline in its own body frame (centre at the origin), tooth j centred on the
/// ray at body angle `j * pitch`, vertices counter-clockwise with monotonically increasing
/// polar angle (the outline is star-shaped about the centre).
#[derive(Debug, Clone)]
pub struct GearProfile {
    pub teeth: usize,
    /// Outline vertices \[m\], counter-clockwise, not closed (last != first).
    pub vertices: Vec<[f64; 2]>,
    /// Index in `vertices` of the tip-land midpoint of each tooth (on the tooth's centre ray).
    pub tip_mid: Vec<usize>,
    /// Tip radius \[m\] (outermost vertex radius).
    pub tip_radius: f64,
    /// Root radius \[m\] (innermost vertex radius).
    pub root_radius: f64,
    /// Half of the angle the tip land subtends at the centre \[rad\].
    pub tip_half_angle: f64,
    /// Polygon area \[m2\].
    pub area: f64,
}

impl GearProfile {
    pub fn pitch(&self) -> f64 {
        TAU / self.teeth as f64
    }

    /// Vertices of one tooth (j), from the root midpoint before it to the root midpoint
    /// after it, in the body frame.
    pub fn tooth_range(&self, j: usize) -> (usize, usize) {
        let per = self.vertices.len() / self.teeth;
        (j * per, (j + 1) * per)
    }

    /// Tooth thickness (arc length) at radius r, from the outline of tooth 0 \[m\]: the two
    /// flanks are found by scanning the vertices whose radius brackets r.
    pub fn tooth_thickness_at(&self, r: f64) -> f64 {
        let (start, end) = self.tooth_range(0);
        let mut angles = Vec::new();
        for i in start..end {
            let p = self.vertices[i];
            let q = self.vertices[(i + 1) % self.vertices.len()];
            let (rp, rq) = (p[0].hypot(p[1]), q[0].hypot(q[1]));
            if (rp - r) * (rq - r) <= 0.0 && (rp - rq).abs() > 0.0 {
                let t = (r - rp) / (rq - rp);
                let x = p[0] + t * (q[0] - p[0]);
                let y = p[1] + t * (q[1] - p[1]);
                angles.push(y.atan2(x));
            }
        }
        match (
            angles.iter().cloned().reduce(f64::min),
            angles.iter().cloned().reduce(f64::max),
        ) {
            (Some(lo), Some(hi)) => r * (hi - lo),
            _ => 0.0,
        }
    }
}

/// Parameters of the gear pair, transverse section (SI). Built from `[gears]` and
/// `[housing]`; every quantity the tables and the oracles need.
#[derive(Debug, Clone)]
pub struct GearPair {
    pub teeth: usize,
    /// Normal module m_n \[m\].
    pub normal_module: f64,
    /// Transverse module m_t = m_n / cos beta \[m\].
    pub transverse_module: f64,
    /// Transverse pressure angle alpha_t \[rad\].
    pub transverse_pressure_angle: f64,
    /// Helix angle beta \[rad\].
    pub helix_angle: f64,
    pub profile_shift: f64,
    /// Face width b \[m\].
    pub face_width: f64,
    /// Reference pitch radius r = z m_t / 2 \[m\].
    pub pitch_radius: f64,
    /// Base radius r_b = r cos alpha_t \[m\].
    pub base_radius: f64,
    /// Tip radius r_a \[m\].
    pub tip_radius: f64,
    /// Tip shortening r + (h_a* + x) m_n - r_a \[m\] (ISO 21771's k m_n; negative for a
    /// `tip_diameter_mm` beyond the addendum circle).
    pub tip_shortening: f64,
    /// Root radius r_f \[m\].
    pub root_radius: f64,
    /// Working centre distance a_w \[m\].
    pub center_distance: f64,
    /// Working transverse pressure angle alpha_wt \[rad\].
    pub working_pressure_angle: f64,
    /// Circumferential backlash on the working pitch circle \[m\] (from the centre distance).
    pub backlash: f64,
    /// Housing bore radius R = r_a + tip gap \[m\].
    pub bore_radius: f64,
    /// Half tooth angle psi(r) data: transverse reference tooth thickness s_t \[m\].
    pub reference_thickness: f64,
    /// Rotation of N at phi = 0 (body angle of N's tooth 0 measured in the fixed frame) \[rad\].
    pub driven_offset: f64,
    /// Outline shared by both gears (identical gears).
    pub profile: GearProfile,
}

impl GearPair {
    /// Half-angle of the tooth at radius r on the involute (r >= r_b), radial below r_b.
    /// psi(r) = s_t / (2 r_p) + inv alpha_t - inv alpha(r), cos alpha(r) = r_b / r (ISO 21771).
    pub fn half_tooth_angle(&self, r: f64) -> f64 {
        half_tooth_angle(
            self.reference_thickness,
            self.pitch_radius,
            self.base_radius,
            self.transverse_pressure_angle,
            r,
        )
    }

    /// Working pitch radius r_w = a_w / 2 (identical gears) \[m\].
    pub fn working_pitch_radius(&self) -> f64 {
        0.5 * self.center_distance
    }

    /// Transverse base pitch p_bt = 2 pi r_b / z \[m\].
    pub fn base_pitch(&self) -> f64 {
        TAU * self.base_radius / self.teeth as f64
    }

    /// Transverse contact ratio eps_alpha = (2 sqrt(r_a^2 - r_b^2) - a_w sin alpha_wt) / p_bt.
    pub fn transverse_contact_ratio(&self) -> f64 {
        (2.0 * (self.tip_radius.powi(2) - self.base_radius.powi(2)).sqrt()
            - self.center_distance * self.working_pressure_angle.sin())
            / self.base_pitch()
    }

    /// Overlap ratio eps_beta = b sin(beta) / (pi m_n).
    pub fn overlap_ratio(&self) -> f64 {
        self.face_width * self.helix_angle.sin() / (PI * self.normal_module)
    }

    /// Shaft-angle shift of the transverse section across the face width, Delta =
    /// b tan(beta) / r_p (Eq. 9-10: the section at depth z is the front section at
    /// phi + z Delta / b) \[rad\].
    pub fn helix_shift(&self) -> f64 {
        self.face_width * self.helix_angle.tan() / self.pitch_radius
    }

    /// Single-flank displacement formula D = 2 pi b (r_a^2 - r_w^2 - p_bt^2 / 12) [m3/rev]
    /// (Manring & Kasaragadda 2003, identical gears).
    pub fn displacement_single_flank_formula(&self) -> f64 {
        single_flank_displacement(
            self.face_width,
            self.tip_radius,
            self.working_pitch_radius(),
            self.base_pitch(),
        )
    }

    /// Upper bound 2 pi b (r_a^2 - r_w^2) [m3/rev] (the swept annulus between tip and working
    /// pitch circle of both gears).
    pub fn displacement_upper_bound(&self) -> f64 {
        let rw = self.working_pitch_radius();
        TAU * self.face_width * (self.tip_radius.powi(2) - rw * rw)
    }

    /// Single-flank flow non-uniformity (max - min)/mean of Manring & Kasaragadda (2003):
    /// (p_bt^2 / 4) / (r_a^2 - r_w^2 - p_bt^2 / 12).
    pub fn nonuniformity_single_flank_formula(&self) -> f64 {
        let rw = self.working_pitch_radius();
        let pb2 = self.base_pitch().powi(2);
        (pb2 / 4.0) / (self.tip_radius.powi(2) - rw * rw - pb2 / 12.0)
    }

    /// Fixed-frame angle of G's tooth j at shaft angle phi (G turns clockwise).
    #[inline]
    pub fn drive_tooth_angle(&self, j: usize, phi: f64) -> f64 {
        j as f64 * self.profile.pitch() - phi
    }

    /// Fixed-frame angle (about N's centre) of N's tooth j at shaft angle phi (N turns
    /// counter-clockwise; N's tooth j sits at body angle -j pitch so that its chamber
    /// numbering follows the rotation like G's).
    #[inline]
    pub fn driven_tooth_angle(&self, j: usize, phi: f64) -> f64 {
        -(j as f64) * self.profile.pitch() + phi + self.driven_offset
    }

    /// The involute pair of a validated pump definition, N at its symmetric position:
    /// centre distance, profile, interference checks. [`GearPair::from_definition`] adopts
    /// a drawn profile on it and turns N into flank contact.
    pub(super) fn involute(pump: &PumpDefinition) -> Result<Self, GeometryError> {
        let g: &Gears = &pump.gears;
        let z = g.teeth as usize;
        let si = g.si();
        let m_n = si.normal_module;
        let beta = si.helix_angle;
        let m_t = m_n / beta.cos();
        let alpha_n = si.normal_pressure_angle;
        let alpha_t = g.transverse_pressure_angle_rad();
        let r_p = g.pitch_radius_m();
        let r_b = r_p * alpha_t.cos();
        // s_t = m_t (pi/2 + 2 x tan alpha_n) (ISO 21771, transverse, no thickness allowance).
        let s_t = m_t * (PI / 2.0 + 2.0 * g.profile_shift * alpha_n.tan());
        let psi = |r: f64| half_tooth_angle(s_t, r_p, r_b, alpha_t, r);
        let pitch = TAU / z as f64;

        // Circumferential backlash on the working pitch circle at centre distance a:
        // j(a) = p_w - 2 s_w with r_w = a/2, s_w = 2 r_w psi(r_w). j(a_0) = 0 reproduces
        // inv alpha_wt = inv alpha_t + 2 tan alpha_n (x1 + x2)/(z1 + z2)
        let backlash_at = |a: f64| {
            let rw = 0.5 * a;
            pitch * rw - 4.0 * rw * psi(rw)
        };
        let inv_wt =
            involute(alpha_t) + 2.0 * alpha_n.tan() * (2.0 * g.profile_shift) / (2.0 * z as f64);
        let alpha_wt0 = inverse_involute(inv_wt);
        let a_tight = 2.0 * r_p * alpha_t.cos() / alpha_wt0.cos();
        let backlash_target = si.backlash;
        let a_w = match g.center_distance_mm.zip(si.center_distance) {
            Some((a_mm, a)) => {
                if a < a_tight * (1.0 - 1e-9) {
                    return Err(GeometryError::Impossible(format!(
                        "gears.center_distance_mm = {a_mm} is below the tight-mesh centre distance \
                         {:.4} mm for profile shift {}: the teeth would interfere",
                        a_tight * 1e3,
                        g.profile_shift
                    )));
                }
                a
            }
            None => {
                if backlash_target == 0.0 {
                    a_tight
                } else {
                    // j(a) increases with a: bisection on [a_tight, a_tight + 2 j / tan(alpha)].
                    let mut lo = a_tight;
                    let mut hi = a_tight + 4.0 * backlash_target / alpha_t.tan().max(0.1) + 1e-6;
                    while backlash_at(hi) < backlash_target {
                        hi += hi - lo;
                    }
                    for _ in 0..100 {
                        let mid = 0.5 * (lo + hi);
                        if backlash_at(mid) < backlash_target {
                            lo = mid;
                        } else {
                            hi = mid;
                        }
                    }
                    0.5 * (lo + hi)
                }
            }
        };
        let backlash = backlash_at(a_w).max(0.0);
        let alpha_w = (2.0 * r_p * alpha_t.cos() / a_w).clamp(-1.0, 1.0).acos();
        // Root from the tooth depth: r_f = r - (h_f* - x) m_n (ISO 21771).
        let r_f = r_p - (g.dedendum_coefficient - g.profile_shift) * m_n;
        if r_f <= 0.0 {
            return Err(GeometryError::Impossible(format!(
                "root radius {:.4} mm is not positive: the module is too large for {} teeth",
                r_f * 1e3,
                z
            )));
        }
        let tip = Tip::of(g, a_w, r_f);
        let r_a = tip.radius;
        // The tip must clear the mating root at the working centre distance (identical
        // gears: the clearance is a_w - r_a - r_f on both).
        let clearance = a_w - r_a - r_f;
        if clearance <= 0.0 {
            return Err(GeometryError::Impossible(format!(
                "{}: the tip (radius {:.4} mm) reaches the mating gear's root (radius {:.4} mm) \
                 at the centre distance {:.4} mm, leaving a tip clearance of {:.4} mm; \
                 the tip diameter must be below {:.4} mm",
                tip.source(),
                r_a * 1e3,
                r_f * 1e3,
                a_w * 1e3,
                clearance * 1e3,
                2e3 * (a_w - r_f)
            )));
        }
        // A tip thinner than 0.2 m_n is a pointed tooth (ISO/DIN practice: s_a >= 0.2..0.4 m).
        let tip_thickness = 2.0 * r_a * psi(r_a);
        let min_tip = 0.2 * m_n;
        if tip_thickness.is_nan() || tip_thickness < min_tip {
            return Err(GeometryError::Impossible(format!(
                "{}: the transverse tip thickness would be {:.3} mm, below the minimum \
                 0.2 m_n = {:.3} mm (pointed tooth): {}",
                tip.source(),
                tip_thickness * 1e3,
                min_tip * 1e3,
                tip.remedy("lower the profile shift or the addendum coefficient")
            )));
        }
        let bore = r_a + pump.housing.si().tip_gap;
        if 2.0 * bore <= a_w {
            return Err(GeometryError::Impossible(format!(
                "the bores (radius {:.4} mm) do not overlap at centre distance {:.4} mm",
                bore * 1e3,
                a_w * 1e3
            )));
        }

        // Interference: the mating tip's contact must stay on the involute,
        // i.e. the end of the path of contact sqrt(r_a^2 - r_b^2) must not pass the tangent
        // point of the other base circle, a_w sin alpha_wt from it.
        let tip_roll = (r_a * r_a - r_b * r_b).sqrt();
        let interference_limit = a_w * alpha_w.sin();
        if tip_roll > interference_limit {
            return Err(GeometryError::Impossible(format!(
                "interference: the tip of the mating gear reaches below the base circle \
                 (contact path from the tip {:.4} mm > {:.4} mm to the interference point) with \
                 {} teeth, profile shift {}, pressure angle {} deg, {}: {}",
                tip_roll * 1e3,
                interference_limit * 1e3,
                z,
                g.profile_shift,
                g.normal_pressure_angle_deg,
                tip.source(),
                tip.remedy("raise the profile shift or the pressure angle, or lower the addendum")
            )));
        }
        let contact_ratio = (2.0 * tip_roll - a_w * alpha_w.sin()) / (TAU * r_b / z as f64);
        if contact_ratio < 1.0 {
            return Err(GeometryError::Impossible(format!(
                "transverse contact ratio {contact_ratio:.3} is below 1: the pump would not seal \
                 the mesh (raise the addendum or the number of teeth)"
            )));
        }

        let profile = build_profile(z, r_a, r_f, r_b, &psi)?;
        Ok(GearPair {
            teeth: z,
            normal_module: m_n,
            transverse_module: m_t,
            transverse_pressure_angle: alpha_t,
            helix_angle: beta,
            profile_shift: g.profile_shift,
            face_width: si.face_width,
            pitch_radius: r_p,
            base_radius: r_b,
            tip_radius: r_a,
            tip_shortening: g.unshortened_tip_radius_m() - r_a,
            root_radius: r_f,
            center_distance: a_w,
            working_pressure_angle: alpha_w,
            backlash,
            bore_radius: bore,
            reference_thickness: s_t,
            // Symmetric mesh: at phi = 0 G's tooth 0 points at N and N has a space centred
            // on the line of centres (its tooth 0 half a pitch below it).
            driven_offset: PI + 0.5 * pitch,
            profile,
        })
    }

    /// Rotation of N from the symmetric position that closes the drive-side gap (G's
    /// leading flanks on N's trailing flanks), found on the polygons by bisection of their
    /// distance (thesis III.2.2: "finds the rotation angle to obtain teeth contact with zero
    /// gaps"). Zero for dual-flank contact.
    pub(super) fn drive_flank_contact_rotation(&self) -> f64 {
        if self.backlash <= 0.0 {
            return 0.0;
        }
        let rw = self.working_pitch_radius();
        // N turns clockwise (negative) to bring its trailing flanks back onto G's leading
        // flanks; the involute answer is -j / (2 r_w), bracket it generously.
        let guess = -self.backlash / (2.0 * rw);
        let pitch = self.profile.pitch();
        let samples: Vec<f64> = (0..4).map(|i| i as f64 * pitch / 4.0).collect();
        let gap = |delta: f64| -> f64 {
            samples
                .iter()
                .map(|&phi| self.mesh_distance(phi, delta))
                .fold(f64::INFINITY, f64::min)
        };
        let (mut lo, mut hi) = (0.0, 2.0 * guess); // gap(lo) > 0, gap(hi) = 0 (overlap)
        if gap(hi) > 0.0 {
            return guess;
        }
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            if gap(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// Smallest distance between the two outlines near the mesh at shaft angle phi, with N
    /// turned by an extra `delta` [m]; zero when they touch or overlap.
    pub(super) fn mesh_distance(&self, phi: f64, delta: f64) -> f64 {
        let window = 0.8;
        let r = self.bore_radius;
        let a = self.center_distance;
        // Only the outline runs inside the other gear's bore can touch it.
        let runs = |pts: Vec<[f64; 2]>, other: [f64; 2]| -> Vec<Vec<[f64; 2]>> {
            let mut out: Vec<Vec<[f64; 2]>> = Vec::new();
            let mut cur: Vec<[f64; 2]> = Vec::new();
            for p in pts {
                if (p[0] - other[0]).hypot(p[1] - other[1]) < r {
                    cur.push(p);
                } else if !cur.is_empty() {
                    cur.push(p);
                    out.push(std::mem::take(&mut cur));
                }
            }
            if !cur.is_empty() {
                out.push(cur);
            }
            out
        };
        let g = runs(
            self.placed_window(super::Gear::Drive, phi, delta, window),
            [a, 0.0],
        );
        let n = runs(
            self.placed_window(super::Gear::Driven, phi, delta, window),
            [0.0, 0.0],
        );
        let mut best = f64::INFINITY;
        for gr in &g {
            for nr in &n {
                best = best.min(super::poly::chains_distance(gr, nr));
            }
        }
        best
    }

    /// Contiguous run of the outline (fixed frame) covering the teeth whose centre ray is
    /// within `half_window` of the line of centres, as an open polyline.
    pub fn placed_window(
        &self,
        gear: super::Gear,
        phi: f64,
        delta: f64,
        half_window: f64,
    ) -> Vec<[f64; 2]> {
        let z = self.teeth;
        let pitch = self.profile.pitch();
        let (centre, mesh_dir) = match gear {
            super::Gear::Drive => (self.drive_tooth_angle(0, phi), 0.0),
            super::Gear::Driven => (self.driven_tooth_angle(0, phi) + delta, PI),
        };
        // Profile tooth i (body angle i pitch) is at centre + i pitch in the fixed frame.
        let k = ((half_window / pitch).ceil() as i64).min((z as i64 - 1) / 2);
        let j0 = ((mesh_dir - centre) / pitch).round() as i64;
        let all = self.placed_outline(gear, phi, delta);
        let per = (self.profile.vertices.len() / z) as i64;
        let n = all.len() as i64;
        let (first, last) = ((j0 - k) * per, (j0 + k + 1) * per);
        (first..=last)
            .map(|i| all[i.rem_euclid(n) as usize])
            .collect()
    }

    /// The outline of a gear in the fixed frame at shaft angle phi (N turned by an extra
    /// `delta`), closed polygon vertex list.
    pub fn placed_outline(&self, gear: super::Gear, phi: f64, delta: f64) -> Vec<[f64; 2]> {
        let (theta, cx) = match gear {
            super::Gear::Drive => (-phi, 0.0),
            super::Gear::Driven => (phi + self.driven_offset + delta, self.center_distance),
        };
        let (s, c) = theta.sin_cos();
        self.profile
            .vertices
            .iter()
            .map(|p| [cx + c * p[0] - s * p[1], s * p[0] + c * p[1]])
            .collect()
    }
}

/// The tip radius and where it comes from (for the messages that refuse it).
struct Tip {
    radius: f64,
    /// The `tip_diameter_mm` of the pump file, if it gave one.
    drawing: Option<f64>,
}

impl Tip {
    /// `gears.tip_diameter_mm` when given; otherwise the tip that keeps the working
    /// clearance c* m_n to the mating root, r_a = a_w - r_f - c* m_n, where the profile
    /// shifts would eat it (the working centre distance grows by less than (x1 + x2) m_n,
    /// so tips cut at r + (h_a* + x) m_n leave less: ISO 21771 tip shortening k m_n), and
    /// never longer than r + (h_a* + x) m_n.
    fn of(g: &Gears, a_w: f64, r_f: f64) -> Self {
        let si = g.si();
        match g.tip_diameter_mm.zip(si.tip_diameter) {
            Some((d_mm, d)) => Tip {
                radius: 0.5 * d,
                drawing: Some(d_mm),
            },
            None => {
                let full = g.unshortened_tip_radius_m();
                let kept = a_w - r_f - g.tip_clearance_coefficient * si.normal_module;
                Tip {
                    radius: full.min(kept),
                    drawing: None,
                }
            }
        }
    }

    /// The key that set the tip, with its value.
    fn source(&self) -> String {
        match self.drawing {
            Some(d) => format!("gears.tip_diameter_mm = {d}"),
            None => format!(
                "tip radius {:.4} mm from gears.profile_shift, gears.addendum_coefficient, \
                 gears.dedendum_coefficient and gears.tip_clearance_coefficient",
                self.radius * 1e3
            ),
        }
    }

    /// What to change: a smaller drawn tip diameter, or the rule's inputs.
    fn remedy(&self, rule: &str) -> String {
        match self.drawing {
            Some(_) => "give a smaller gears.tip_diameter_mm".to_string(),
            None => rule.to_string(),
        }
    }
}

fn half_tooth_angle(s_t: f64, r_p: f64, r_b: f64, alpha_t: f64, r: f64) -> f64 {
    let alpha_r = (r_b / r.max(r_b)).clamp(-1.0, 1.0).acos();
    s_t / (2.0 * r_p) + involute(alpha_t) - involute(alpha_r)
}

/// Involute tooth outline: root arc, radial flank below the base circle, involute, tip land.
fn build_profile(
    z: usize,
    r_a: f64,
    r_f: f64,
    r_b: f64,
    psi: &dyn Fn(f64) -> f64,
) -> Result<GearProfile, GeometryError> {
    let pitch = TAU / z as f64;
    let psi_a = psi(r_a);
    if psi_a <= 0.0 {
        return Err(GeometryError::Impossible(format!(
            "pointed tooth: the flanks cross below the tip radius {:.4} mm",
            r_a * 1e3
        )));
    }
    let r_start = r_f.max(r_b);
    let psi_root = psi(r_start);
    if 2.0 * psi_root >= pitch {
        return Err(GeometryError::Impossible(format!(
            "no tooth space at the root: the tooth half-angle {:.3} deg at the root exceeds \
             half the pitch {:.3} deg",
            psi_root.to_degrees(),
            (0.5 * pitch).to_degrees()
        )));
    }
    // Lower flank (negative angles) from the root upwards; the upper flank mirrors it.
    let mut flank: Vec<[f64; 2]> = Vec::new(); // (r, half angle) from root to tip
    if r_f < r_b {
        for i in 0..RADIAL_STEPS {
            let r = r_f + (r_b - r_f) * i as f64 / RADIAL_STEPS as f64;
            flank.push([r, psi(r_b)]);
        }
    }
    let eps0 = ((r_start / r_b).powi(2) - 1.0).max(0.0).sqrt();
    let eps1 = ((r_a / r_b).powi(2) - 1.0).sqrt();
    for i in 0..=FLANK_STEPS {
        let eps = eps0 + (eps1 - eps0) * i as f64 / FLANK_STEPS as f64;
        let r = r_b * (1.0 + eps * eps).sqrt();
        flank.push([r, psi(r)]);
    }
    let polar = |r: f64, ang: f64| [r * ang.cos(), r * ang.sin()];
    let mut tooth: Vec<[f64; 2]> = Vec::new();
    // Root arc from the space centre (-pitch/2) to the lower root corner.
    let root_half = 0.5 * pitch - psi_root;
    let n_root = ((root_half / ARC_STEP).ceil() as usize).max(2);
    for i in 0..n_root {
        let ang = -0.5 * pitch + root_half * i as f64 / n_root as f64;
        tooth.push(polar(r_f, ang));
    }
    for &[r, h] in &flank {
        tooth.push(polar(r, -h));
    }
    // Tip land, odd number of points so that its midpoint is a vertex on the centre ray.
    let n_tip = ((2.0 * psi_a / ARC_STEP).ceil() as usize).max(2);
    let n_tip = n_tip + n_tip % 2;
    let tip_mid_local = tooth.len() - 1 + n_tip / 2;
    for i in 1..n_tip {
        let ang = -psi_a + 2.0 * psi_a * i as f64 / n_tip as f64;
        tooth.push(polar(r_a, ang));
    }
    for &[r, h] in flank.iter().rev() {
        tooth.push(polar(r, h));
    }
    for i in 1..n_root {
        let ang = psi_root + root_half * i as f64 / n_root as f64;
        tooth.push(polar(r_f, ang));
    }
    let per = tooth.len();
    let mut vertices = Vec::with_capacity(per * z);
    let mut tip_mid = Vec::with_capacity(z);
    for j in 0..z {
        let (s, c) = (j as f64 * pitch).sin_cos();
        tip_mid.push(j * per + tip_mid_local);
        vertices.extend(
            tooth
                .iter()
                .map(|p| [c * p[0] - s * p[1], s * p[0] + c * p[1]]),
        );
    }
    let area = super::poly::ring_area(&vertices);
    Ok(GearProfile {
        teeth: z,
        vertices,
        tip_mid,
        tip_radius: r_a,
        root_radius: r_f,
        tip_half_angle: psi_a,
        area,
    })
}

/// The single-flank displacement formula D = 2 pi b (r_a^2 - r_w^2 - p_bt^2 / 12) [m3/rev]
/// (Manring & Kasaragadda 2003, identical gears) of face width `b`, tip radius `ra`, working
/// pitch radius `rw` and transverse base pitch `pbt`. It counts the volume between the
/// driving contacts only; with dual-flank contact (no backlash) the chambers also carry the
/// pocket behind the second contact, so the tables' displacement is larger (15.15 against
/// 14.50 cm3/rev on the reference pump).
pub fn single_flank_displacement(b: f64, ra: f64, rw: f64, pbt: f64) -> f64 {
    TAU * b * (ra * ra - rw * rw - pbt * pbt / 12.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_involute_round_trips() {
        for deg in [5.0_f64, 14.5, 20.0, 26.0, 40.0, 60.0] {
            let a = deg.to_radians();
            assert!((inverse_involute(involute(a)) - a).abs() < 1e-12, "{deg}");
        }
    }

    #[test]
    fn profile_is_star_shaped_and_tip_mid_on_centre_ray() {
        let pair = GearPair::from_definition(&PumpDefinition::reference()).unwrap();
        let v = &pair.profile.vertices;
        let mut last = f64::NEG_INFINITY;
        let pitch = pair.profile.pitch();
        for (i, p) in v.iter().enumerate() {
            // unwrap the polar angle relative to the start (-pitch/2)
            let mut ang = p[1].atan2(p[0]);
            while ang < -0.5 * pitch - 1e-12 {
                ang += TAU;
            }
            if i > 0 {
                assert!(ang > last - 1e-12, "vertex {i}");
            }
            last = ang;
        }
        for (j, &k) in pair.profile.tip_mid.iter().enumerate() {
            let p = v[k];
            let ang = j as f64 * pitch;
            assert!((p[1].atan2(p[0]) - ang.sin().atan2(ang.cos())).abs() < 1e-12);
            assert!((p[0].hypot(p[1]) - pair.tip_radius).abs() < 1e-12);
        }
    }
}
