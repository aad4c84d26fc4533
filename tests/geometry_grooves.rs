//! The reference pump's default relief grooves: a chamber is never connected to the inlet
//! and the outlet at the same time, and the trapped volume is vented while it shrinks (to
//! the outlet side) and while it grows (to the inlet side); plus the rejection of impossible
//! geometries with messages that name the problem.
use gearpump::config::{default_grooves, PortSide};
use gearpump::geometry::*;
use gearpump::PumpDefinition;
use std::f64::consts::PI;

/// Direct connections (port opening + grooves of that port) of a chamber at sample i.
fn direct(p: &PumpDefinition, ch: &ChamberTables, i: usize) -> (f64, f64) {
    let mut o = ch.outlet.area.values[i];
    let mut inl = ch.inlet.area.values[i];
    for (g, tab) in p.grooves.iter().zip(&ch.grooves) {
        match g.port {
            PortSide::Outlet => o += tab.area.values[i],
            PortSide::Inlet => inl += tab.area.values[i],
        }
    }
    (o, inl)
}

#[test]
fn reference_grooves_never_bridge_and_always_vent() {
    let p = PumpDefinition::reference();
    assert_eq!(
        p.grooves,
        default_grooves(),
        "the file and the built-in defaults agree"
    );
    // The plates are designed for the helical chamber (its two end sections reach their
    // minimum 10.7 deg apart): the transverse section alone with the same plates is not a
    // pump anyone builds, so only the real (helical) chambers are checked.
    let helical = true;
    let t = build_tables_with(&p, 0.25 * PI / 180.0, BuildOptions { helical }).unwrap();
    let n = t.samples();
    let z = t.summary.teeth;
    let m = n / z;
    for (gi, ch) in [&t.drive, &t.driven].into_iter().enumerate() {
        let other = if gi == 0 { &t.driven } else { &t.drive };
        let scale = max_rate(ch);
        let (mut shrink, mut grow) = (0, 0);
        for i in 0..n {
            let (o, inl) = direct(&p, ch, i);
            assert!(
                !(o > 0.0 && inl > 0.0),
                "helical {helical} gear {gi} sample {i}: outlet {o:e} and inlet {inl:e} at once"
            );
            // Vented: directly, or through a mesh connection to a chamber of the other
            // gear that is itself connected (the connection is then the narrower one).
            let (mut vo, mut vi) = (o, inl);
            for c in &t.mesh {
                let (a, j) = if gi == 0 {
                    (c.orifice.area.values[i], (i + n - c.to_index * m) % n)
                } else {
                    let k = (z - c.to_index) % z;
                    (
                        c.orifice.area.values[(i + n - k * m) % n],
                        (i + n - k * m) % n,
                    )
                };
                let (no, ni) = direct(&p, other, j);
                vo += a.min(no);
                vi += a.min(ni);
            }
            let d = ch.dvolume_dphi.values[i];
            if d < -0.02 * scale {
                shrink += 1;
                assert!(vo > 0.0, "helical {helical} gear {gi} sample {i}: shrinking (dV/dphi {d:e}) without an outlet path");
            }
            if d > 0.02 * scale {
                grow += 1;
                assert!(vi > 0.0, "helical {helical} gear {gi} sample {i}: growing (dV/dphi {d:e}) without an inlet path");
            }
        }
        assert!(shrink > 50 && grow > 50);
        // The grooves do take part: some samples are vented by a groove only.
        let groove_only = (0..n)
            .filter(|&i| ch.outlet.area.values[i] == 0.0 && ch.inlet.area.values[i] == 0.0)
            .filter(|&i| ch.grooves.iter().any(|g| g.area.values[i] > 0.0))
            .count();
        assert!(groove_only > 10, "grooves vent only {groove_only} samples");
    }
}

fn max_rate(ch: &ChamberTables) -> f64 {
    ch.dvolume_dphi.max().max(-ch.dvolume_dphi.min())
}

#[test]
fn interference_is_refused_with_a_clear_message() {
    // 8 teeth without profile shift: the mating tip reaches below the base circle.
    let mut p = PumpDefinition::reference();
    p.gears.teeth = 8;
    p.gears.profile_shift = 0.0;
    p.gears.helix_angle_deg = 0.0;
    p.validate().unwrap();
    let err = build_tables(&p, 0.01).unwrap_err().to_string();
    assert!(
        err.contains("interference") && err.contains("8 teeth"),
        "{err}"
    );
}

#[test]
fn too_small_centre_distance_is_refused() {
    let mut p = PumpDefinition::reference();
    p.gears.center_distance_mm = Some(41.0);
    let err = build_tables(&p, 0.01).unwrap_err().to_string();
    assert!(
        err.contains("center_distance_mm") && err.contains("interfere"),
        "{err}"
    );
}

#[test]
fn pointed_tooth_is_refused_naming_the_profile_shift() {
    // Tip shortening thickens the tips of shifted gears (the reference gears are not
    // pointed at any shift up to 1): a long addendum over a deep root is.
    let mut p = PumpDefinition::reference();
    p.gears.addendum_coefficient = 1.5;
    p.gears.dedendum_coefficient = 1.8;
    p.gears.tip_clearance_coefficient = 0.05;
    let err = build_tables(&p, 0.01).unwrap_err().to_string();
    assert!(
        err.contains("gears.profile_shift") && err.contains("pointed"),
        "{err}"
    );
}

#[test]
fn port_opening_inside_the_lens_is_refused() {
    let mut p = PumpDefinition::reference();
    p.ports.outlet_opening_deg = 25.0;
    let err = build_tables(&p, 0.01).unwrap_err().to_string();
    assert!(
        err.contains("ports.outlet_opening_deg") && err.contains("25"),
        "{err}"
    );
}

#[test]
fn bad_step_is_refused() {
    let err = build_tables(&PumpDefinition::reference(), 0.0)
        .unwrap_err()
        .to_string();
    assert!(err.contains("dphi"), "{err}");
}

#[test]
fn backlash_opens_the_centre_distance_and_turns_n_onto_the_drive_flanks() {
    let mut p = PumpDefinition::reference();
    p.gears.backlash_mm = 0.08;
    let tight = layout(&PumpDefinition::reference()).unwrap().pair;
    let loose = layout(&p).unwrap().pair;
    assert!((loose.backlash - 0.08e-3).abs() < 1e-9);
    // j = 2 (a' - a) tan(alpha_w) to first order.
    let da = loose.center_distance - tight.center_distance;
    let j = 2.0 * da * tight.working_pressure_angle.tan();
    assert!((j / 0.08e-3 - 1.0).abs() < 0.02, "{j:e}");
    // N turned clockwise by about j / (2 r_w) from the symmetric position.
    let pitch = loose.profile.pitch();
    let turn = loose.driven_offset - (PI + 0.5 * pitch);
    let expected = -0.08e-3 / (2.0 * loose.working_pitch_radius());
    assert!(
        (turn / expected - 1.0).abs() < 0.02,
        "{turn:e} vs {expected:e}"
    );
}

#[test]
fn eccentric_tip_gap_reduces_to_the_table_and_closes_towards_the_offset() {
    let t = build_tables(&PumpDefinition::reference(), 0.01).unwrap();
    let h0 = t.drive.tip_gap.values[0];
    for gear in [Gear::Drive, Gear::Driven] {
        for k in 0..t.summary.teeth {
            let phi = 0.3;
            assert!((t.tip_gap_eccentric(gear, k, phi, [0.0, 0.0]) - h0).abs() < 1e-15);
            // a small offset towards the tooth closes its gap by the offset
            let a = t.tooth_angle(gear, k, phi);
            let e = 5e-6;
            let h = t.tip_gap_eccentric(gear, k, phi, [e * a.cos(), e * a.sin()]);
            assert!((h - (h0 - e)).abs() < 1e-12, "{h} vs {}", h0 - e);
        }
    }
}
