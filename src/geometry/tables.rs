//! The surface tables: every geometric quantity the hydraulic and mechanical models need,
//! sampled in driving-shaft angle phi over one revolution.
//!
//! Conventions (shared by the Surface Tool that fills these tables and by every consumer):
//!
//! * Gear G (driving) has its centre at the origin, gear N (driven) at (a, 0): x runs along
//!   the line of centres, y across it, the outlet on the +y side, the inlet on -y.
//! * phi is the driving-shaft angle, sampled at `phi_i = i * dphi`, `i in 0..n`,
//!   `n * dphi = 2 pi`; every table is periodic with period 2 pi.
//! * Both gears have `teeth` teeth. Chamber k of a gear (k in 0..teeth) is the reference
//!   chamber of that gear delayed by k tooth pitches: `q_k(phi) = q_0(phi - k * 2 pi / z)`.
//!   Chamber k+1 follows chamber k round the gear. The same shift holds for every table
//!   attached to a chamber (areas, force coefficients, mesh connections, the tooth that
//!   leads it).
//! * Tooth k of a gear is the tooth between chamber k and chamber k+1 (mod z) of that gear.
//! * Forces and moments are in the fixed frame: a force coefficient is the force \[N\] (or
//!   moment [N m], counter-clockwise positive, about the gear's own centre) per unit pressure
//!   \[Pa\] in that control volume.
//! * Areas are in m2, volumes in m3, lengths in m, angles in rad.
//! * Rotation directions (chosen by the Surface Tool): phi turns G clockwise and N
//!   counter-clockwise, so that the tooth spaces carry the fluid round the outside of both
//!   gears from the inlet (-y) to the outlet (+y); in the mesh the teeth move from the outlet
//!   side to the inlet side. With theta counter-clockwise, theta_G = -phi, theta_N = +phi, and
//!   a sealed chamber obeys dV/dphi = -M_G + M_N (virtual work).
//! * Helical gears: the transverse section at depth z from the front plate is the front
//!   section at shaft angle phi + z Delta / b (Delta = `helix_shift_rad`). Tables attached to
//!   the whole face width are face-width integrals; groove tables of the front plate are the
//!   front section's, those of the rear plate the rear section's (phi + Delta).
//! * The chambers reach the bore everywhere (their port openings are arcs of the bore), so
//!   no gear surface is wetted by a port directly: the port load tables are zero with the
//!   housing of this model and are kept for housings whose ports reach inside the bore.

use serde::{Deserialize, Serialize};

/// One periodic quantity sampled every `dphi` over one revolution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PeriodicTable {
    /// Samples at `phi_i = i * dphi`.
    pub values: Vec<f64>,
}

/// `x.rem_euclid(n)` for a whole number `n` > 0, bit for bit, without `fmod` (a loop in
/// software, most of the cost of [`PeriodicTable::locate`]) where |x| < 2^52 (every shaft
/// angle of a simulation; the chamber phases are negative for most chambers). `rem_euclid`
/// is fmod(x, n) (exact, with the sign of x) brought into [0, n) by adding n; here fmod is
/// computed on a = |x|: q = trunc(a / n) is floor(a / n) or, when the division rounds up
/// onto a whole number, one more; q n is a whole number below 2^53, so exact; a - q n, a
/// multiple of ulp(a) no larger than a in magnitude, is exact too, as is the correction by
/// n when q was one too many. The remainder is then the exact one, and the rest the
/// operations of `rem_euclid`.
#[inline]
fn periodic_position(x: f64, n: f64) -> f64 {
    const EXACT_BELOW: f64 = 4_503_599_627_370_496.0; // 2^52
    let a = x.abs();
    if a < EXACT_BELOW {
        let q = (a / n) as i64 as f64;
        let r = a - q * n;
        let remainder = if r < 0.0 { r + n } else { r };
        let fmod = remainder.copysign(x);
        if fmod < 0.0 {
            fmod + n
        } else {
            fmod
        }
    } else {
        // Also NaN.
        rem_euclid_out_of_line(x, n)
    }
}

/// `x.rem_euclid(n)` behind a call: inlined, its `fmod` is a pure instruction that the
/// vectoriser evaluated for every lane of `PeriodicTable::locate`'s loops, used or not.
#[cold]
#[inline(never)]
fn rem_euclid_out_of_line(x: f64, n: f64) -> f64 {
    x.rem_euclid(n)
}

impl PeriodicTable {
    pub fn new(values: Vec<f64>) -> Self {
        Self { values }
    }

    pub fn zeros(n: usize) -> Self {
        Self {
            values: vec![0.0; n],
        }
    }

    pub fn len(&self) -> usize {
        self.values.len()
    }

    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// Locate phi: the sample index below it and the fraction towards the next sample.
    #[inline]
    pub fn locate(n: usize, dphi: f64, phi: f64) -> (usize, usize, f64) {
        let x = periodic_position(phi / dphi, n as f64);
        // x >= 0 (or NaN): truncation is the floor, and through i64 both conversions are
        // single instructions (the x86-64 baseline has no `floor` instruction either).
        let i = (x as i64 as usize).min(n - 1);
        let t = x - i as i64 as f64;
        let j = if i + 1 == n { 0 } else { i + 1 };
        (i, j, t)
    }

    /// Linear interpolation: exact at the samples, continuous in between.
    #[inline]
    pub fn linear(&self, dphi: f64, phi: f64) -> f64 {
        let (i, j, t) = Self::locate(self.values.len(), dphi, phi);
        self.values[i] + t * (self.values[j] - self.values[i])
    }

    /// Cubic Hermite interpolation of this table with `slope` as its derivative (per rad)
    /// at the samples; returns the value and the derivative of the interpolant. Used for
    /// V(phi) with dV/dphi so that the volume and its rate seen by the solver are exactly
    /// consistent (the mass balance closes) and exact at the samples.
    #[inline]
    pub fn hermite(&self, slope: &PeriodicTable, dphi: f64, phi: f64) -> (f64, f64) {
        let (i, j, t) = Self::locate(self.values.len(), dphi, phi);
        let (y0, y1) = (self.values[i], self.values[j]);
        let (m0, m1) = (slope.values[i] * dphi, slope.values[j] * dphi);
        let t2 = t * t;
        let t3 = t2 * t;
        let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
        let h10 = t3 - 2.0 * t2 + t;
        let h01 = -2.0 * t3 + 3.0 * t2;
        let h11 = t3 - t2;
        let value = h00 * y0 + h10 * m0 + h01 * y1 + h11 * m1;
        let d00 = 6.0 * t2 - 6.0 * t;
        let d10 = 3.0 * t2 - 4.0 * t + 1.0;
        let d01 = -6.0 * t2 + 6.0 * t;
        let d11 = 3.0 * t2 - 2.0 * t;
        let derivative = (d00 * y0 + d10 * m0 + d01 * y1 + d11 * m1) / dphi;
        (value, derivative)
    }

    /// Slopes (per rad) of the monotone C1 cubic interpolant through the samples: the
    /// periodic Fritsch-Carlson (PCHIP) slopes of a uniform grid, the harmonic mean of the
    /// two neighbouring secants where they have the same sign, zero at a local extremum
    /// or next to a flat interval (F. N. Fritsch and J. Butland, "A method for constructing
    /// local monotone piecewise cubic interpolants", SIAM J. Sci. Stat. Comput. 5(2),
    /// 1984). With these slopes [`PeriodicTable::hermite`] is exact at the samples, C1,
    /// and monotone between samples, so it neither overshoots nor leaves a table's range:
    /// an area that is zero at two neighbouring samples stays exactly zero between them.
    pub fn monotone_slopes(&self, dphi: f64) -> PeriodicTable {
        let n = self.values.len();
        let v = &self.values;
        let secant = |i: usize| (v[(i + 1) % n] - v[i]) / dphi;
        PeriodicTable::new(
            (0..n)
                .map(|i| {
                    let (a, b) = (secant((i + n - 1) % n), secant(i));
                    if a * b > 0.0 {
                        2.0 * a * b / (a + b)
                    } else {
                        0.0
                    }
                })
                .collect(),
        )
    }

    pub fn max(&self) -> f64 {
        self.values
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max)
    }

    pub fn min(&self) -> f64 {
        self.values.iter().copied().fold(f64::INFINITY, f64::min)
    }
}

/// Force and moment coefficients of one control volume on one gear: the load [N, N m] per
/// unit pressure \[Pa\] in that volume.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LoadCoefficients {
    /// Force component along x [N/Pa].
    pub force_x: PeriodicTable,
    /// Force component along y [N/Pa].
    pub force_y: PeriodicTable,
    /// Moment about the gear's own axis, counter-clockwise positive [N m/Pa].
    pub moment: PeriodicTable,
    /// Axial force component (helical gears; zero for spur) [N/Pa], +z towards the rear plate.
    pub force_axial: PeriodicTable,
}

/// An orifice-type connection described by its area and hydraulic diameter (Eq. 2-5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OrificeTable {
    /// Flow area \[m2\].
    pub area: PeriodicTable,
    /// Hydraulic diameter D_h = 4 A / wetted perimeter \[m\] (Eq. 5).
    pub hydraulic_diameter: PeriodicTable,
}

/// Which of the two gears.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Gear {
    /// G, the driving gear.
    Drive,
    /// N, the driven gear.
    Driven,
}

/// The tables of the reference chamber (chamber 0) of one gear, and of its leading tooth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChamberTables {
    /// Chamber volume V(phi) \[m3\] (3D: integrated over the face width, helix included).
    pub volume: PeriodicTable,
    /// dV/dphi [m3/rad], smooth (analytic or from a smooth derivative).
    pub dvolume_dphi: PeriodicTable,
    /// Opening to the inlet port (through the bore opening and the cusp).
    pub inlet: OrificeTable,
    /// Opening to the outlet port.
    pub outlet: OrificeTable,
    /// One entry per groove of the pump definition, in its order.
    pub grooves: Vec<OrificeTable>,
    /// Local radial clearance at the tip of tooth 0 (between chamber 0 and 1) \[m\].
    pub tip_gap: PeriodicTable,
    /// Length of tooth 0's tip land that the bore covers (sealing length l_tip of Eq. 6) \[m\];
    /// zero where the tip faces a port opening.
    pub tip_sealing_length: PeriodicTable,
    /// Load of the pressure in this chamber on gear G.
    pub load_on_drive: LoadCoefficients,
    /// Load of the pressure in this chamber on gear N.
    pub load_on_driven: LoadCoefficients,
}

/// A connection across the mesh between chamber 0 of gear `from` and chamber `to_index` of
/// gear `to`. Its copies for chamber k of `from` and chamber `(to_index + k) mod z` of `to`
/// are the same tables shifted by k pitches.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeshConnection {
    pub from: Gear,
    pub to: Gear,
    pub to_index: usize,
    pub orifice: OrificeTable,
}

/// The constant leakage geometry of one tooth (Eq. 7, 8).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LeakageGeometry {
    /// Tip land width (full length of l_tip of Eq. 6) \[m\].
    pub tip_land_width: f64,
    /// Sum over the n slices of the tooth profile of b_slice / l_slice (Eq. 7, without the
    /// factor 2 for the two plates) [-].
    pub side_slices_width_over_length: f64,
    /// b_rl / l_rl of Eq. 8: root arc length of one tooth space over (root radius - shaft
    /// radius) [-].
    pub radial_width_over_length: f64,
}

/// Scalar facts about the gear pair, reported by `gearpump tables`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GearPairSummary {
    pub teeth: usize,
    pub face_width_m: f64,
    pub center_distance_m: f64,
    pub tip_radius_m: f64,
    pub root_radius_m: f64,
    pub base_radius_m: f64,
    pub working_pitch_radius_m: f64,
    pub working_pressure_angle_rad: f64,
    pub transverse_contact_ratio: f64,
    pub overlap_ratio: f64,
    pub bore_radius_m: f64,
    /// Shaft-angle advance over the face width from the helix, b tan(beta) / r_p \[rad\].
    pub helix_shift_rad: f64,
    /// Fixed-frame angle of N's tooth 0 (about N's centre) at phi = 0 \[rad\]; N's tooth k sits
    /// at `driven_rotation_offset_rad + phi - k pitch`, G's tooth k at `k pitch - phi`.
    pub driven_rotation_offset_rad: f64,
    /// Circumferential backlash on the working pitch circle \[m\].
    pub backlash_m: f64,
}

impl GearPairSummary {
    /// The nominal displacement of the single-flank formula
    /// ([`crate::geometry::gear::single_flank_displacement`]) [m3/rev].
    pub fn displacement_single_flank_formula_m3(&self) -> f64 {
        let base_pitch = std::f64::consts::TAU * self.base_radius_m / self.teeth as f64;
        crate::geometry::gear::single_flank_displacement(
            self.face_width_m,
            self.tip_radius_m,
            self.working_pitch_radius_m,
            base_pitch,
        )
    }
}

/// Everything the hydraulic and mechanical models read, built once by the Surface Tool.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SurfaceTables {
    /// Sample spacing \[rad\].
    pub dphi: f64,
    pub summary: GearPairSummary,
    /// Reference chamber of gear G.
    pub drive: ChamberTables,
    /// Reference chamber of gear N.
    pub driven: ChamberTables,
    /// Connections across the mesh, one entry per distinct (from, to, offset).
    pub mesh: Vec<MeshConnection>,
    /// Load of the inlet port's pressure on the gear surfaces it wets (outside the chambers).
    pub inlet_load_on_drive: LoadCoefficients,
    pub inlet_load_on_driven: LoadCoefficients,
    /// Load of the outlet port's pressure on the gear surfaces it wets.
    pub outlet_load_on_drive: LoadCoefficients,
    pub outlet_load_on_driven: LoadCoefficients,
    /// Constant leakage geometry of a tooth (the same on both gears).
    pub leakage: LeakageGeometry,
    /// Displacement from the tables, z (Vmax - Vmin)_G + z (Vmax - Vmin)_N [m3/rev].
    pub displacement_m3: f64,
}

impl SurfaceTables {
    /// Samples per revolution.
    pub fn samples(&self) -> usize {
        self.drive.volume.len()
    }

    /// Tooth pitch angle 2 pi / z \[rad\].
    pub fn pitch(&self) -> f64 {
        std::f64::consts::TAU / self.summary.teeth as f64
    }

    /// The tables of gear `gear`'s reference chamber.
    pub fn chamber(&self, gear: Gear) -> &ChamberTables {
        match gear {
            Gear::Drive => &self.drive,
            Gear::Driven => &self.driven,
        }
    }

    /// Fixed-frame angle of tooth `k`'s centre about its own gear's centre at shaft angle
    /// `phi` (at the front plate; the section at depth z is turned as phi + z Delta / b).
    pub fn tooth_angle(&self, gear: Gear, k: usize, phi: f64) -> f64 {
        match gear {
            Gear::Drive => k as f64 * self.pitch() - phi,
            Gear::Driven => self.summary.driven_rotation_offset_rad + phi - k as f64 * self.pitch(),
        }
    }

    /// Radial tip gap h_tip of tooth `k` at shaft angle `phi` when the gear's centre is
    /// displaced by `eccentricity` \[m\] (fixed frame) from its bore's centre: the bore radius
    /// minus the distance from the bore centre to the tooth tip, R - |e + r_a u| (the
    /// `tip_gap` table is the centred value R - r_a).
    pub fn tip_gap_eccentric(&self, gear: Gear, k: usize, phi: f64, eccentricity: [f64; 2]) -> f64 {
        let a = self.tooth_angle(gear, k, phi);
        let r = self.summary.tip_radius_m;
        let x = eccentricity[0] + r * a.cos();
        let y = eccentricity[1] + r * a.sin();
        self.summary.bore_radius_m - x.hypot(y)
    }

    /// The angle at which chamber `k` reads its reference table when the shaft is at `phi`.
    #[inline]
    pub fn chamber_phase(&self, phi: f64, k: usize) -> f64 {
        phi - k as f64 * self.pitch()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn periodic_position_is_rem_euclid_bit_for_bit() {
        let reference = |n: usize, dphi: f64, phi: f64| {
            let x = (phi / dphi).rem_euclid(n as f64);
            let i = (x.floor() as usize).min(n - 1);
            (i, if i + 1 == n { 0 } else { i + 1 }, x - i as f64)
        };
        let same = |a: (usize, usize, f64), b: (usize, usize, f64)| {
            a.0 == b.0 && a.1 == b.1 && a.2.to_bits() == b.2.to_bits()
        };
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut uniform = || {
            // xorshift64*: reproducible, no dependency
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            (state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
        };
        for n in [1440usize, 720, 1000, 4096, 7] {
            let dphi = TAU / n as f64;
            let mut angles = vec![0.0, -0.0, 1e-300, -1e-300, TAU, -TAU, 1e9, -1e9, 1e15];
            for k in 0..2000 {
                // On and beside the samples and the periods, over many revolutions.
                let phi = k as f64 * 37.0 * dphi;
                angles.extend([phi, -phi, phi.next_up(), phi.next_down(), -phi.next_up()]);
                let period = (k as f64) * TAU;
                angles.extend([period, period.next_up(), period.next_down()]);
            }
            for _ in 0..20000 {
                angles.push((uniform() - 0.1) * 2000.0 * TAU);
                angles.push(uniform() * 1e-3);
            }
            for &phi in &angles {
                let (got, want) = (PeriodicTable::locate(n, dphi, phi), reference(n, dphi, phi));
                assert!(same(got, want), "n {n} phi {phi:e}: {got:?} vs {want:?}");
            }
            let x = n as f64;
            for y in [
                x,
                x.next_down(),
                x.next_up(),
                2.0 * x,
                (2.0 * x).next_down(),
                0.5,
            ] {
                assert_eq!(periodic_position(y, x).to_bits(), y.rem_euclid(x).to_bits());
            }
            let nan = PeriodicTable::locate(n, dphi, f64::NAN);
            assert!(nan.0 == 0 && nan.2.is_nan());
        }
    }
    use std::f64::consts::TAU;

    #[test]
    fn hermite_is_exact_at_samples_and_reproduces_a_cubic_free_sine_closely() {
        let n = 1440;
        let dphi = TAU / n as f64;
        let v = PeriodicTable::new((0..n).map(|i| (3.0 * i as f64 * dphi).sin()).collect());
        let dv = PeriodicTable::new(
            (0..n)
                .map(|i| 3.0 * (3.0 * i as f64 * dphi).cos())
                .collect(),
        );
        for i in [0, 7, 1439] {
            let (y, _) = v.hermite(&dv, dphi, i as f64 * dphi);
            assert!((y - v.values[i]).abs() < 1e-14);
        }
        for k in 0..1000 {
            let phi = k as f64 * 0.0123;
            let (y, d) = v.hermite(&dv, dphi, phi);
            assert!((y - (3.0 * phi).sin()).abs() < 1e-9);
            assert!((d - 3.0 * (3.0 * phi).cos()).abs() < 1e-5);
        }
    }

    #[test]
    fn monotone_interpolant_is_exact_at_samples_c1_and_does_not_overshoot() {
        let n = 720;
        let dphi = TAU / n as f64;
        // An opening-like area: zero, a ramp with a kink, a plateau, zero again.
        let area = |phi: f64| {
            let x = phi.to_degrees();
            if !(30.0..=200.0).contains(&x) {
                0.0
            } else if x < 60.0 {
                (x - 30.0) * 1e-7
            } else if x < 100.0 {
                3e-6 + (x - 60.0) * 2e-8
            } else {
                3.8e-6
            }
        };
        let t = PeriodicTable::new((0..n).map(|i| area(i as f64 * dphi)).collect());
        let m = t.monotone_slopes(dphi);
        for i in 0..n {
            let (y, _) = t.hermite(&m, dphi, i as f64 * dphi);
            assert!((y - t.values[i]).abs() <= 1e-20);
        }
        for k in 0..20 * n {
            let phi = (k as f64 + 0.5) / 20.0 * dphi;
            let (y, _) = t.hermite(&m, dphi, phi);
            let i = (phi / dphi) as usize;
            let (lo, hi) = (
                t.values[i].min(t.values[(i + 1) % n]),
                t.values[i].max(t.values[(i + 1) % n]),
            );
            let ulp = 1e-12 * hi.abs();
            assert!(y >= lo - ulp && y <= hi + ulp, "overshoot at {phi}");
            // C1: the slope is continuous across the samples.
            let eps = 1e-9 * dphi;
            let s = (i + 1) as f64 * dphi;
            let left = t.hermite(&m, dphi, s - eps).1;
            let right = t.hermite(&m, dphi, s + eps).1;
            assert!(
                (left - right).abs() <= 1e-6 * (left.abs() + right.abs() + 1e-7f64.to_degrees()),
                "slope jump at sample {}: {left} {right}",
                i + 1
            );
        }
    }

    #[test]
    fn interpolation_wraps_periodically() {
        let n = 4;
        let dphi = TAU / 4.0;
        let t = PeriodicTable::new(vec![0.0, 1.0, 2.0, 3.0]);
        assert!((t.linear(dphi, 3.5 * dphi) - 1.5).abs() < 1e-12);
        assert!((t.linear(dphi, -0.5 * dphi) - 1.5).abs() < 1e-12);
        assert!((t.linear(dphi, TAU + dphi) - 1.0).abs() < 1e-12);
        assert_eq!(PeriodicTable::locate(n, dphi, TAU - 1e-15).1, 0);
    }
}
