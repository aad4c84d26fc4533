//! Tip shortening (ISO 21771): the tip keeps the working clearance c* m_n to the mating
//! root, so the reference pump is the thesis's 14.5 cm3/rev pump (Table 1); the drawn tip
//! `gears.tip_diameter_mm` overrides the rule and is refused when it is pointed, interferes
//! or leaves no clearance.
mod geometry_common;

use gearpump::geometry::*;
use gearpump::PumpDefinition;
use std::f64::consts::PI;

const DPHI: f64 = 0.25 * PI / 180.0;

#[test]
fn reference_pump_displaces_the_thesis_14_5_cm3() {
    let pump = PumpDefinition::reference();
    let pair = layout(&pump).unwrap().pair;
    let formula = pair.displacement_single_flank_formula();
    let upper = pair.displacement_upper_bound();
    println!(
        "tip radius {:.4} mm (shortened by {:.4} mm = {:.4} m_n), formula {:.4} cm3, upper {:.4} cm3",
        pair.tip_radius * 1e3,
        pair.tip_shortening * 1e3,
        pair.tip_shortening / pair.normal_module,
        formula * 1e6,
        upper * 1e6
    );
    // The gear pair by hand from the pump file (ISO 21771): transverse module and pressure
    // angle, the zero-backlash working pressure angle from inv a_w = inv a_t + 2 (x1 + x2)
    // tan a_n / (z1 + z2), and the tip shortening k m_n = a - a_d - (x1 + x2) m_n.
    let g = &pump.gears;
    let inv = |a: f64| a.tan() - a;
    let (m_n, beta, alpha_n) = (
        g.normal_module_mm * 1e-3,
        g.helix_angle_deg.to_radians(),
        g.normal_pressure_angle_deg.to_radians(),
    );
    let z = g.teeth as f64;
    let alpha_t = (alpha_n.tan() / beta.cos()).atan();
    let r = z * m_n / beta.cos() / 2.0;
    let r_b = r * alpha_t.cos();
    let inv_w = inv(alpha_t) + 2.0 * (2.0 * g.profile_shift) * alpha_n.tan() / (2.0 * z);
    let mut alpha_w = alpha_t;
    for _ in 0..50 {
        alpha_w -= (inv(alpha_w) - inv_w) / alpha_w.tan().powi(2);
    }
    let a = 2.0 * r_b / alpha_w.cos();
    let k = (a - 2.0 * r) / m_n - 2.0 * g.profile_shift;
    let r_a = r + (g.addendum_coefficient + g.profile_shift + k) * m_n;
    println!(
        "by hand: a {:.5} mm, k {k:.5}, tip radius {:.5} mm",
        a * 1e3,
        r_a * 1e3
    );
    assert!(
        (pair.center_distance - a).abs() < 1e-9,
        "{}",
        pair.center_distance
    );
    assert!((pair.tip_radius - r_a).abs() < 1e-9, "{}", pair.tip_radius);
    assert!(
        (pair.tip_shortening + k * m_n).abs() < 1e-9,
        "{}",
        pair.tip_shortening
    );
    // The single-flank displacement 2 pi b (r_a^2 - r_w^2 - p_b^2 / 12), p_b = 2 pi r_b / z.
    let p_b = std::f64::consts::TAU * r_b / z;
    let r_w = a / 2.0;
    let by_hand =
        std::f64::consts::TAU * g.face_width_mm * 1e-3 * (r_a * r_a - r_w * r_w - p_b * p_b / 12.0);
    assert!(
        (formula / by_hand - 1.0).abs() < 1e-9,
        "{formula:e} vs {by_hand:e}"
    );
    // The face width is chosen for thesis Table 1's nominal 14.5 cm3/rev (a design
    // choice, not an oracle).
    assert!((formula / 14.5e-6 - 1.0).abs() < 1e-3, "{formula:e}");
    // The chamber swings (3D and the transverse section) stay within the bounds of docs/design.md (geometry oracles).
    for helical in [true, false] {
        let t = build_tables_with(&pump, DPHI, BuildOptions { helical }).unwrap();
        let d = t.displacement_m3;
        println!("helical {helical}: chamber displacement {:.4} cm3", d * 1e6);
        assert!(
            d > formula && d < upper,
            "{d:e} outside [{formula:e}, {upper:e}]"
        );
    }
    // The working clearance is c* m_n exactly, with the root from the dedendum.
    let g = &pump.gears;
    let m_n = g.normal_module_mm * 1e-3;
    let clearance = pair.center_distance - pair.tip_radius - pair.root_radius;
    assert!((clearance / (g.tip_clearance_coefficient * m_n) - 1.0).abs() < 1e-12);
    let root = pair.pitch_radius - (g.dedendum_coefficient - g.profile_shift) * m_n;
    assert!((pair.root_radius - root).abs() < 1e-15);
    // Positive profile shifts eat the clearance: the tip is shortened.
    assert!(pair.tip_shortening > 0.05 * m_n && pair.tip_shortening < 0.1 * m_n);
}

#[test]
fn without_profile_shift_the_tip_is_the_addendum_circle() {
    // x = 0, no backlash: a_w = 2 r and the full tip leaves (h_f* - h_a*) m_n = c* m_n.
    let pump = geometry_common::gears(15, 2.5, 20.0, 20.0, 0.0, 20.0, 0.0);
    let pair = layout(&pump).unwrap().pair;
    let full = pair.pitch_radius + pair.normal_module;
    assert!(
        pair.tip_shortening.abs() < 1e-15,
        "{:e}",
        pair.tip_shortening
    );
    assert!((pair.tip_radius - full).abs() < 1e-15);
    // A wider centre distance opens the clearance: never a tip beyond the addendum circle.
    let mut wide = pump.clone();
    wide.gears.center_distance_mm = Some(2e3 * pair.pitch_radius + 0.2);
    let pair = layout(&wide).unwrap().pair;
    assert!((pair.tip_radius - full).abs() < 1e-15);
}

#[test]
fn drawn_tip_diameter_overrides_the_rule() {
    let reference = PumpDefinition::reference();
    let rule = build_tables(&reference, DPHI).unwrap();
    // The rule's own tip, given as a drawing value: the same tables.
    let mut drawn = reference.clone();
    drawn.gears.tip_diameter_mm = Some(2e3 * rule.summary.tip_radius_m);
    drawn.validate().unwrap();
    let same = build_tables(&drawn, DPHI).unwrap();
    assert!((same.displacement_m3 / rule.displacement_m3 - 1.0).abs() < 1e-12);
    // The addendum circle r + (h_a* + x) m_n (the tip before this rule): more displacement,
    // a shortening of zero, and the clearance reduced to 0.18 m_n.
    let pair = layout(&reference).unwrap().pair;
    let full = pair.tip_radius + pair.tip_shortening;
    drawn.gears.tip_diameter_mm = Some(2e3 * full);
    let long = layout(&drawn).unwrap().pair;
    assert!(long.tip_shortening.abs() < 1e-15);
    let clearance =
        (long.center_distance - long.tip_radius - long.root_radius) / long.normal_module;
    assert!((0.17..0.19).contains(&clearance), "{clearance}");
    assert!(
        long.displacement_single_flank_formula() > 1.08 * pair.displacement_single_flank_formula()
    );
    // Through the pump file, unchanged by a round trip.
    let text = drawn.to_toml_string();
    assert!(text.contains("tip_diameter_mm"), "{text}");
    assert_eq!(PumpDefinition::from_toml_str(&text).unwrap(), drawn);
}

#[test]
fn drawn_tip_without_clearance_is_refused_naming_key_and_values() {
    let mut p = PumpDefinition::reference();
    let pair = layout(&p).unwrap().pair;
    let limit = 2e3 * (pair.center_distance - pair.root_radius);
    p.gears.tip_diameter_mm = Some(limit + 0.01);
    let err = build_tables(&p, DPHI).unwrap_err().to_string();
    assert!(
        err.contains("gears.tip_diameter_mm")
            && err.contains(&format!("{}", limit + 0.01))
            && err.contains("clearance")
            && err.contains(&format!("{limit:.4}")),
        "{err}"
    );
}

#[test]
fn drawn_tip_that_is_pointed_or_interferes_is_refused() {
    // The rule's tip: the longest addendum with a deep root and a small clearance.
    let mut p = PumpDefinition::reference();
    p.gears.addendum_coefficient = 1.5;
    p.gears.dedendum_coefficient = 1.8;
    p.gears.tip_clearance_coefficient = 0.05;
    p.validate().unwrap();
    let err = build_tables(&p, DPHI).unwrap_err().to_string();
    assert!(
        err.contains("gears.addendum_coefficient") && err.contains("pointed"),
        "{err}"
    );
    // A drawn tip on the reference gears just short of the mating root: thinner than
    // 0.2 m_n (0.18 m_n).
    let mut p = PumpDefinition::reference();
    let pair = layout(&p).unwrap().pair;
    let d = 2e3 * (pair.center_distance - pair.root_radius) - 0.01;
    p.gears.tip_diameter_mm = Some(d);
    let err = build_tables(&p, DPHI).unwrap_err().to_string();
    assert!(
        err.contains(&format!("gears.tip_diameter_mm = {d}")) && err.contains("pointed"),
        "{err}"
    );
    // 8 teeth without profile shift interfere; the message names the drawn tip.
    let mut p = PumpDefinition::reference();
    p.gears.teeth = 8;
    p.gears.profile_shift = 0.0;
    p.gears.helix_angle_deg = 0.0;
    let d = 2e3 * (p.gears.pitch_radius_m() + p.gears.normal_module_mm * 1e-3);
    p.gears.tip_diameter_mm = Some(d);
    p.validate().unwrap();
    let err = build_tables(&p, DPHI).unwrap_err().to_string();
    assert!(
        err.contains("interference") && err.contains(&format!("gears.tip_diameter_mm = {d}")),
        "{err}"
    );
}

#[test]
fn tip_diameter_out_of_range_is_refused_by_the_file_check() {
    let text = gearpump::config::REFERENCE_PUMP_TOML.replace(
        "backlash_mm = 0.0",
        "backlash_mm = 0.0\ntip_diameter_mm = 20.0",
    );
    let err = PumpDefinition::from_toml_str(&text)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("gears.tip_diameter_mm")
            && err.contains("20")
            && err.contains("allowed range"),
        "{err}"
    );
}
