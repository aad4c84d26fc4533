//! Display units: the one definition of each engineering unit the pump file, the FMU's
//! `DisplayUnit`s and the CLI use (bar, l/min, cm3, rev/min, deg, um, mm, 1/bar).
//!
//! Each unit carries its name, the SI unit it displays, the FMI 2.0 `factor`
//! (display = factor * SI, FMI 2.0 section 2.2.2; printed into modelDescription.xml by
//! `variables::UNITS`) and the two conversions as the exact floating-point operations the
//! code performs. They are written out, not derived from `factor`, because the two are not
//! the same in doubles: `v / 1e5` (bar) is not always `v * 1e-5`, and
//! `1.0 / 1e-5 = 99999.99999999999`. Whoever converts to or from a display unit calls
//! [`DisplayUnit::from_si`] / [`DisplayUnit::to_si`] of the unit here, nothing else.
#![forbid(unsafe_code)]

use std::f64::consts::TAU;

/// One display unit of an SI quantity.
#[derive(Debug, Clone, Copy)]
pub struct DisplayUnit {
    /// Name, as in modelDescription.xml's `DisplayUnit name` and the `_bar`, `_l_min`...
    /// suffixes of the CLI's keys.
    pub name: &'static str,
    /// The SI unit it displays (a `Unit name` of the modelDescription).
    pub si: &'static str,
    /// display = factor * SI: the FMI 2.0 `DisplayUnit factor`.
    pub factor: f64,
    si_to_display: fn(f64) -> f64,
    display_to_si: fn(f64) -> f64,
}

impl DisplayUnit {
    /// The SI value `v` in this unit.
    #[inline]
    pub fn from_si(&self, v: f64) -> f64 {
        (self.si_to_display)(v)
    }

    /// The value `v` given in this unit, in SI.
    #[inline]
    pub fn to_si(&self, v: f64) -> f64 {
        (self.display_to_si)(v)
    }
}

/// Bar: 1 bar = 1e5 Pa.
pub const BAR: DisplayUnit = DisplayUnit {
    name: "bar",
    si: "Pa",
    factor: 1e-5,
    si_to_display: |v| v / 1e5,
    display_to_si: |v| v * 1e5,
};

/// Per bar (a pressure coefficient): 1 1/bar = 1e-5 1/Pa.
pub const PER_BAR: DisplayUnit = DisplayUnit {
    name: "1/bar",
    si: "1/Pa",
    factor: 1e5,
    si_to_display: |v| v * 1e5,
    display_to_si: |v| v * 1e-5,
};

/// Litres per minute: 1 m3/s = 60000 l/min.
pub const L_PER_MIN: DisplayUnit = DisplayUnit {
    name: "l/min",
    si: "m3/s",
    factor: 60000.0,
    si_to_display: |v| v * 6e4,
    display_to_si: |v| v / 6e4,
};

/// Cubic centimetres: 1 m3 = 1e6 cm3.
pub const CM3: DisplayUnit = DisplayUnit {
    name: "cm3",
    si: "m3",
    factor: 1e6,
    si_to_display: |v| v * 1e6,
    display_to_si: |v| v * 1e-6,
};

/// Revolutions per minute: 1 rev/min = 2 pi / 60 rad/s.
pub const REV_PER_MIN: DisplayUnit = DisplayUnit {
    name: "rev/min",
    si: "rad/s",
    factor: 60.0 / TAU,
    si_to_display: |v| v * 60.0 / TAU,
    display_to_si: |v| v * TAU / 60.0,
};

/// Degrees: 1 rad = 360 / 2 pi deg (`f64::to_degrees` multiplies by the same double,
/// 180 / pi).
pub const DEG: DisplayUnit = DisplayUnit {
    name: "deg",
    si: "rad",
    factor: 360.0 / TAU,
    si_to_display: f64::to_degrees,
    display_to_si: f64::to_radians,
};

/// Micrometres: 1 m = 1e6 um.
pub const UM: DisplayUnit = DisplayUnit {
    name: "um",
    si: "m",
    factor: 1e6,
    si_to_display: |v| v * 1e6,
    display_to_si: |v| v * 1e-6,
};

/// Millimetres: 1 m = 1e3 mm (the pump file's lengths; no FMU variable displays it).
pub const MM: DisplayUnit = DisplayUnit {
    name: "mm",
    si: "m",
    factor: 1e3,
    si_to_display: |v| v * 1e3,
    display_to_si: |v| v * 1e-3,
};

#[cfg(test)]
mod tests {
    use super::*;

    /// Oracle: the definitions of the units (1 bar = 1e5 Pa, 1 l = 1e-3 m3, 1 min = 60 s,
    /// 1 rev = 2 pi rad, 1 um = 1e-6 m), independently of the operations chosen above:
    /// each conversion agrees with `factor` and its inverse to round-off.
    #[test]
    fn conversions_agree_with_the_factor_and_each_other() {
        let cases = [
            (BAR, 1e5, 1.0),
            (PER_BAR, 1e-5, 1.0),
            (L_PER_MIN, 1e-3 / 60.0, 1.0),
            (CM3, 1e-6, 1.0),
            (REV_PER_MIN, TAU / 60.0, 1.0),
            (DEG, TAU / 360.0, 1.0),
            (UM, 1e-6, 1.0),
            (MM, 1e-3, 1.0),
        ];
        for (u, si_of_one, one) in cases {
            let close = |a: f64, b: f64| (a - b).abs() <= 4.0 * f64::EPSILON * b.abs();
            assert!(close(u.to_si(one), si_of_one), "{}", u.name);
            assert!(close(u.from_si(si_of_one), one), "{}", u.name);
            assert!(close(u.factor * si_of_one, one), "{}", u.name);
            for v in [1.0, 0.3, 1500.0, 2.5e-7, 1.1e9] {
                assert!(close(u.from_si(u.to_si(v)), v), "{} round trip {v}", u.name);
            }
        }
    }
}
