//! Kinematic viscosity against temperature: the Walther line of ASTM D341, the viscosity
//! index of ASTM D2270 (ISO 2909), and the ISO 3448 viscosity grades. Formulas of the
//! standards only, with nothing of the crate under them: `config` checks a grade and an
//! index with them, `fluid` builds its temperature law on them.
//!
//! # ASTM D341 (Walther, Ubbelohde-Walther)
//!
//! A mineral oil's kinematic viscosity nu [mm2/s] plots as a straight line on the D341
//! chart: log10 log10 Z = A - B log10 T, T in kelvin, with (D341-09 and later, to 2 mm2/s
//! and below)
//!
//!   Z = nu + 0.7 + exp(-1.47 - 1.84 nu - 0.51 nu^2),
//!   nu = (Z - 0.7) - exp(-0.7487 - 3.295 (Z - 0.7) + 0.6119 (Z - 0.7)^2 - 0.3193 (Z - 0.7)^3).
//!
//! Two points fix the line; here the viscosities at 40 and 100 deg C.
//!
//! # ASTM D2270 viscosity index
//!
//! L(Y) and H(Y) are the 40 deg C viscosities of the oils of VI 0 and VI 100 that have Y at
//! 100 deg C (Table 1, `d2270_table.rs`, linear between rows; above 70 mm2/s the standard's
//! equations). Procedure A (VI <= 100): VI = 100 (L - U) / (L - H); procedure B (VI >= 100):
//! VI = (10^N - 1) / 0.00715 + 100 with N = (log H - log U) / log Y, U the oil's viscosity at
//! 40 deg C. For an oil given by its grade (U) and VI, both are solved for Y: the index
//! grows with Y at a fixed U, so bisection finds the one root.

mod d2270_table;

use d2270_table::TABLE_1;

/// 40 deg C and 100 deg C in kelvin, the reference temperatures of D2270 and ISO 3448.
pub const T40: f64 = 313.15;
pub const T100: f64 = 373.15;

/// The ISO 3448 viscosity grades: the midpoint kinematic viscosity at 40 deg C [mm2/s].
pub const ISO_VG: [u32; 20] = [
    2, 3, 5, 7, 10, 15, 22, 32, 46, 68, 100, 150, 220, 320, 460, 680, 1000, 1500, 2200, 3200,
];

/// The midpoint viscosity at 40 deg C [mm2/s] of an ISO 3448 grade written "ISO VG 46",
/// "VG 46" or "46" (case and spaces do not matter); None for anything else.
pub fn iso_vg(grade: &str) -> Option<f64> {
    let s: String = grade
        .chars()
        .filter(|c| !c.is_whitespace())
        .collect::<String>()
        .to_ascii_uppercase();
    let number = s
        .strip_prefix("ISOVG")
        .or_else(|| s.strip_prefix("VG"))
        .unwrap_or(&s);
    let n: u32 = number.parse().ok()?;
    ISO_VG.contains(&n).then_some(f64::from(n))
}

/// Z of D341 for a kinematic viscosity `nu` [mm2/s].
fn z_of(nu: f64) -> f64 {
    nu + 0.7 + (-1.47 - 1.84 * nu - 0.51 * nu * nu).exp()
}

/// The kinematic viscosity [mm2/s] of D341's Z.
fn nu_of(z: f64) -> f64 {
    let x = z - 0.7;
    x - (-0.7487 - 3.295 * x + 0.6119 * x * x - 0.3193 * x * x * x).exp()
}

/// A straight line on the ASTM D341 chart: log10 log10 Z = a - b log10 T.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Walther {
    a: f64,
    b: f64,
}

impl Walther {
    /// The line through (t1 [K], nu1 [mm2/s]) and (t2, nu2).
    pub fn through(t1: f64, nu1: f64, t2: f64, nu2: f64) -> Self {
        let (y1, y2) = (z_of(nu1).log10().log10(), z_of(nu2).log10().log10());
        let (x1, x2) = (t1.log10(), t2.log10());
        let b = (y1 - y2) / (x2 - x1);
        Self { a: y1 + b * x1, b }
    }

    /// Kinematic viscosity at temperature `t` [K] [mm2/s].
    pub fn nu(&self, t: f64) -> f64 {
        let z = 10f64.powf(10f64.powf(self.a - self.b * t.log10()));
        nu_of(z)
    }

    /// The slope B of the line (ASTM D341's viscosity-temperature slope).
    pub fn slope(&self) -> f64 {
        self.b
    }
}

/// L and H of D2270 at the 100 deg C viscosity `y` [mm2/s] (y >= 2).
pub fn d2270_l_h(y: f64) -> (f64, f64) {
    if y > 70.0 {
        return (
            0.8353 * y * y + 14.67 * y - 216.0,
            0.1684 * y * y + 11.85 * y - 97.0,
        );
    }
    let i = TABLE_1
        .partition_point(|row| row.0 <= y)
        .clamp(1, TABLE_1.len() - 1);
    let (y0, l0, h0) = TABLE_1[i - 1];
    let (y1, l1, h1) = TABLE_1[i];
    let s = (y - y0) / (y1 - y0);
    (l0 + s * (l1 - l0), h0 + s * (h1 - h0))
}

/// The viscosity index of D2270 of an oil of `u` at 40 deg C and `y` at 100 deg C [mm2/s].
pub fn viscosity_index(u: f64, y: f64) -> f64 {
    let (l, h) = d2270_l_h(y);
    if u >= h {
        100.0 * (l - u) / (l - h)
    } else {
        let n = (h.log10() - u.log10()) / y.log10();
        (10f64.powf(n) - 1.0) / 0.00715 + 100.0
    }
}

/// The 100 deg C viscosity [mm2/s] of the oil of `u` [mm2/s] at 40 deg C and viscosity index
/// `vi` (D2270 solved for Y); None if no Y >= 2 mm2/s has that index (the standard's range).
pub fn nu100_from_vi(u: f64, vi: f64) -> Option<f64> {
    // The index grows with Y at a fixed U (an oil that keeps more of its 40 deg C viscosity
    // at 100 deg C thins less with temperature): bisection on VI(U, Y) - vi, Y < U.
    let f = |y: f64| viscosity_index(u, y) - vi;
    let (mut lo, mut hi) = (2.0, u.min(2000.0));
    if !(f(lo) <= 0.0 && f(hi) >= 0.0) {
        return None;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) <= 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-12 * hi {
            break;
        }
    }
    Some(0.5 * (lo + hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grades_parse() {
        assert_eq!(iso_vg("ISO VG 46"), Some(46.0));
        assert_eq!(iso_vg("vg32"), Some(32.0));
        assert_eq!(iso_vg("68"), Some(68.0));
        assert_eq!(iso_vg("ISO VG 47"), None);
        assert_eq!(iso_vg("SAE 30"), None);
    }

    /// The standard's own worked examples (D2270-10, 5.1.4 and 6.1.4).
    #[test]
    fn d2270_worked_examples() {
        // Procedure A: U 73.30, Y 8.86 -> L 119.94, H 69.48, VI 92.43.
        let (l, h) = d2270_l_h(8.86);
        assert!(
            (l - 119.94).abs() < 0.01 && (h - 69.48).abs() < 0.01,
            "{l} {h}"
        );
        assert!((viscosity_index(73.30, 8.86) - 92.43).abs() < 0.01);
        // Procedure B: U 22.83, Y 5.05 -> H 28.97, VI 156.37 (156).
        let (_, h) = d2270_l_h(5.05);
        assert!((h - 28.97).abs() < 0.01, "{h}");
        assert!((viscosity_index(22.83, 5.05) - 156.4).abs() < 0.1);
        // The inverse returns the example's 100 deg C viscosity.
        let y = nu100_from_vi(73.30, viscosity_index(73.30, 8.86)).unwrap();
        assert!((y - 8.86).abs() < 1e-9, "{y}");
    }

    #[test]
    fn walther_line_passes_through_its_points_and_inverts_z() {
        let w = Walther::through(T40, 46.0, T100, 6.76);
        assert!((w.nu(T40) / 46.0 - 1.0).abs() < 1e-12);
        assert!((w.nu(T100) / 6.76 - 1.0).abs() < 1e-12);
        for nu in [2.0, 3.0, 10.0, 1e3] {
            assert!((nu_of(z_of(nu)) / nu - 1.0).abs() < 1e-4, "{nu}");
        }
    }
}
