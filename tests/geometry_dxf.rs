//! CAD input and export (issue 12 part 3): the round trip export -> re-import gives the same
//! tables, and every invalid drawing is refused with a message naming the problem. The
//! drawings of the refusals are written here with the `dxf` crate; drawings of a third-party
//! writer (ezdxf) are tested in fmpy_tests/test_dxf.py.

use dxf::entities::{Circle, Entity, EntityType, LwPolyline};
use dxf::enums::{AcadVersion, Units};
use dxf::{Drawing, LwPolylineVertex, Point};
use gearpump::geometry::gear::GearPair;
use gearpump::geometry::*;
use gearpump::PumpDefinition;
use std::path::Path;

const DPHI_DEG: f64 = 1.0;

/// A directory for one test, removed when dropped (a failing test's too).
fn tmp(name: &str) -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix(&format!("gearpump_dxf_{name}_"))
        .tempdir()
        .unwrap()
}

/// Worst difference of two table sets, relative to the largest magnitude of each table:
/// (volumes and areas, loads), each with the table's name.
fn worst_relative_difference(
    a: &SurfaceTables,
    b: &SurfaceTables,
) -> ((f64, String), (f64, String)) {
    let mut worst = (0.0, String::new());
    let mut worst_load = (0.0, String::new());
    let mut cmp = |name: &str, x: &[f64], y: &[f64]| {
        assert_eq!(x.len(), y.len(), "{name}");
        let m = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        if m == 0.0 {
            assert!(y.iter().all(|v| *v == 0.0), "{name}");
            return;
        }
        let d = x
            .iter()
            .zip(y)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max)
            / m;
        let w = if name.contains(" on ") {
            &mut worst_load
        } else {
            &mut worst
        };
        if d > w.0 {
            *w = (d, name.to_string());
        }
    };
    for (g, ca, cb) in [
        ("drive", &a.drive, &b.drive),
        ("driven", &a.driven, &b.driven),
    ] {
        cmp(&format!("{g} volume"), &ca.volume.values, &cb.volume.values);
        cmp(
            &format!("{g} dV/dphi"),
            &ca.dvolume_dphi.values,
            &cb.dvolume_dphi.values,
        );
        for (k, oa, ob) in [
            ("inlet", &ca.inlet, &cb.inlet),
            ("outlet", &ca.outlet, &cb.outlet),
        ] {
            cmp(&format!("{g} {k} area"), &oa.area.values, &ob.area.values);
            cmp(
                &format!("{g} {k} D_h"),
                &oa.hydraulic_diameter.values,
                &ob.hydraulic_diameter.values,
            );
        }
        assert_eq!(ca.grooves.len(), cb.grooves.len());
        for (j, (oa, ob)) in ca.grooves.iter().zip(&cb.grooves).enumerate() {
            cmp(
                &format!("{g} groove {j} area"),
                &oa.area.values,
                &ob.area.values,
            );
            cmp(
                &format!("{g} groove {j} D_h"),
                &oa.hydraulic_diameter.values,
                &ob.hydraulic_diameter.values,
            );
        }
        cmp(
            &format!("{g} tip sealing"),
            &ca.tip_sealing_length.values,
            &cb.tip_sealing_length.values,
        );
        for (on, la, lb) in [
            ("on G", &ca.load_on_drive, &cb.load_on_drive),
            ("on N", &ca.load_on_driven, &cb.load_on_driven),
        ] {
            cmp(
                &format!("{g} Fx {on}"),
                &la.force_x.values,
                &lb.force_x.values,
            );
            cmp(
                &format!("{g} Fy {on}"),
                &la.force_y.values,
                &lb.force_y.values,
            );
            cmp(&format!("{g} M {on}"), &la.moment.values, &lb.moment.values);
        }
    }
    assert_eq!(a.mesh.len(), b.mesh.len());
    for (ma, mb) in a.mesh.iter().zip(&b.mesh) {
        cmp(
            "mesh area",
            &ma.orifice.area.values,
            &mb.orifice.area.values,
        );
    }
    (worst, worst_load)
}

#[test]
fn round_trip_export_reimport_gives_the_same_tables() {
    let tmp_dir = tmp("round_trip");
    let dir = tmp_dir.path().to_path_buf();
    let pump = PumpDefinition::reference();
    let lay = layout(&pump).unwrap();
    let written = dxf_export::write_drawing(&pump, &lay, &dir).unwrap();
    assert_eq!(written.len(), 2);
    let back = PumpDefinition::from_file(&dir.join(dxf_export::PUMP_FILE)).unwrap();
    assert!(back.gears.profile_dxf.is_some());
    assert!(back.grooves.iter().all(|g| g.dxf.is_some()));
    let a = build_tables(&pump, DPHI_DEG.to_radians()).unwrap();
    let b = build_tables(&back, DPHI_DEG.to_radians()).unwrap();
    let ((worst, name), (worst_load, load)) = worst_relative_difference(&a, &b);
    println!(
        "round trip: worst relative difference {worst:.3e} ({name}), loads {worst_load:.3e} ({load})"
    );
    // measured 4.1e-11 (driven dV/dphi), loads 1.1e-12: the drawing holds 12 decimals of
    // a millimetre
    assert!(worst < 1e-6, "{worst:e} in {name}");
    assert!(worst_load < 1e-6, "{worst_load:e} in {load}");
    assert_eq!(a.summary.backlash_m, b.summary.backlash_m);
    assert!((a.displacement_m3 / b.displacement_m3 - 1.0).abs() < 1e-9);
}

fn drawing(units: Units) -> Drawing {
    let mut d = Drawing::new();
    d.header.version = AcadVersion::R2013;
    d.header.default_drawing_units = units;
    d
}

fn polyline(d: &mut Drawing, layer: &str, pts_mm: &[[f64; 2]], closed: bool) {
    let mut p = LwPolyline::default();
    p.set_is_closed(closed);
    p.vertices = pts_mm
        .iter()
        .map(|q| LwPolylineVertex {
            x: q[0],
            y: q[1],
            ..Default::default()
        })
        .collect();
    let mut e = Entity::new(EntityType::LwPolyline(p));
    e.common.layer = layer.into();
    d.add_entity(e);
}

/// Tooth 0 of the reference profile from space centre to space centre [mm].
fn reference_tooth_mm() -> Vec<[f64; 2]> {
    let pair = GearPair::from_definition(&PumpDefinition::reference()).unwrap();
    let (s, e) = pair.profile.tooth_range(0);
    let mut t: Vec<[f64; 2]> = pair.profile.vertices[s..e]
        .iter()
        .map(|p| [p[0] * 1e3, p[1] * 1e3])
        .collect();
    t.push(pair.profile.vertices[e % pair.profile.vertices.len()].map(|x| x * 1e3));
    t
}

/// The reference pump with its profile (and optionally a groove) read from drawings.
fn pump_with(profile: Option<&Path>, extra: &str) -> Result<PumpDefinition, String> {
    let mut text = std::fs::read_to_string("resources/reference_pump.toml").unwrap();
    if let Some(p) = profile {
        text = text.replace(
            "[housing]",
            &format!("profile_dxf = \"{}\"\n{extra}\n[housing]", p.display()),
        );
    } else {
        text.push_str(extra);
    }
    PumpDefinition::from_toml_str(&text).map_err(|e| e.to_string())
}

fn tables_error(pump: &PumpDefinition) -> String {
    build_tables(pump, 2f64.to_radians())
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default()
}

#[test]
fn one_drawn_tooth_replicated_gives_the_generated_tables() {
    let tmp_dir = tmp("tooth");
    let dir = tmp_dir.path().to_path_buf();
    let mut d = drawing(Units::Millimeters);
    polyline(&mut d, "tooth", &reference_tooth_mm(), false);
    let f = dir.join("tooth.dxf");
    d.save_file(&f).unwrap();
    let pump = pump_with(Some(&f), "").unwrap();
    let a = build_tables(&PumpDefinition::reference(), 1.5f64.to_radians()).unwrap();
    let b = build_tables(&pump, 1.5f64.to_radians()).unwrap();
    let ((worst, name), (worst_load, load)) = worst_relative_difference(&a, &b);
    println!(
        "one tooth: worst relative difference {worst:.3e} ({name}), loads {worst_load:.3e} ({load})"
    );
    assert!(worst < 1e-6, "{worst:e} in {name}");
    // The outline equals the generated one to 7e-16 m, yet one section sample near
    // 330 deg gives its moment to another chamber (an edge attribution that flips under
    // rounding-level changes; measured 2.0e-5 of the largest moment, spread over the helix
    // window): a sensitivity of the chamber decomposition, not of the drawing.
    assert!(worst_load < 1e-4, "{worst_load:e} in {load}");
}

#[test]
fn unitless_drawing_is_refused_unless_the_pump_file_gives_the_unit() {
    let tmp_dir = tmp("unitless");
    let dir = tmp_dir.path().to_path_buf();
    let mut d = drawing(Units::Unitless);
    // the tooth in metres
    let t: Vec<[f64; 2]> = reference_tooth_mm()
        .iter()
        .map(|p| [p[0] * 1e-3, p[1] * 1e-3])
        .collect();
    polyline(&mut d, "0", &t, false);
    let f = dir.join("unitless.dxf");
    d.save_file(&f).unwrap();
    let err = tables_error(&pump_with(Some(&f), "").unwrap());
    assert!(
        err.contains("no unit") && err.contains("gears.profile_unit"),
        "{err}"
    );
    let ok = pump_with(Some(&f), "profile_unit = \"m\"").unwrap();
    build_tables(&ok, 5f64.to_radians()).unwrap();
}

#[test]
fn several_layers_need_a_layer_key() {
    let tmp_dir = tmp("layers");
    let dir = tmp_dir.path().to_path_buf();
    let mut d = drawing(Units::Millimeters);
    polyline(&mut d, "tooth", &reference_tooth_mm(), false);
    polyline(&mut d, "notes", &[[0.0, 0.0], [1.0, 1.0]], false);
    let f = dir.join("layers.dxf");
    d.save_file(&f).unwrap();
    let err = tables_error(&pump_with(Some(&f), "").unwrap());
    assert!(
        err.contains("several layers") && err.contains("gears.profile_layer"),
        "{err}"
    );
    let err = tables_error(&pump_with(Some(&f), "profile_layer = \"nope\"").unwrap());
    assert!(err.contains("\"nope\"") && err.contains("tooth"), "{err}");
    let ok = pump_with(Some(&f), "profile_layer = \"TOOTH\"").unwrap();
    build_tables(&ok, 5f64.to_radians()).unwrap();
}

#[test]
fn open_tooth_is_refused_naming_the_gap() {
    let tmp_dir = tmp("open");
    let dir = tmp_dir.path().to_path_buf();
    let t = reference_tooth_mm();
    let mut d = drawing(Units::Millimeters);
    let k = t.len() / 3;
    // a 0.05 mm gap between the two pieces of the flank
    polyline(&mut d, "0", &t[..k], false);
    let mut rest = t[k..].to_vec();
    rest[0][0] += 0.05;
    polyline(&mut d, "0", &rest, false);
    let f = dir.join("open.dxf");
    d.save_file(&f).unwrap();
    let err = tables_error(&pump_with(Some(&f), "").unwrap());
    assert!(
        err.contains("open contour") && err.contains("entity") && err.contains("mm"),
        "{err}"
    );
}

#[test]
fn tooth_of_the_wrong_tooth_count_is_refused() {
    let tmp_dir = tmp("count");
    let dir = tmp_dir.path().to_path_buf();
    let mut d = drawing(Units::Millimeters);
    polyline(&mut d, "0", &reference_tooth_mm(), false);
    let f = dir.join("tooth.dxf");
    d.save_file(&f).unwrap();
    // a 30-degree tooth in a 13-tooth gear
    let mut pump = pump_with(Some(&f), "").unwrap();
    pump.gears.teeth = 13;
    let err = tables_error(&pump);
    assert!(
        err.contains("does not close into a gear of 13 teeth") && err.contains("27.69"),
        "{err}"
    );
    // a whole outline of 12 teeth in a 13-tooth gear
    let pair = GearPair::from_definition(&PumpDefinition::reference()).unwrap();
    let ring: Vec<[f64; 2]> = pair
        .profile
        .vertices
        .iter()
        .map(|p| [p[0] * 1e3, p[1] * 1e3])
        .collect();
    let mut d = drawing(Units::Millimeters);
    polyline(&mut d, "0", &ring, true);
    let f = dir.join("whole.dxf");
    d.save_file(&f).unwrap();
    let mut pump = pump_with(Some(&f), "").unwrap();
    pump.gears.teeth = 13;
    let err = tables_error(&pump);
    assert!(
        err.contains("the outline has 12 teeth") && err.contains("= 13"),
        "{err}"
    );
}

#[test]
fn interfering_profile_is_refused_naming_angle_and_depth() {
    // teeth drawn for profile shift 0.4 (thicker) in a pump whose centre distance is set
    // by profile shift 0.3
    let tmp_dir = tmp("interference");
    let dir = tmp_dir.path().to_path_buf();
    let mut thick = PumpDefinition::reference();
    thick.gears.profile_shift = 0.4;
    let lay = layout(&thick).unwrap();
    dxf_export::write_drawing(&thick, &lay, &dir).unwrap();
    let f = dir.join(dxf_export::DRAWING_FILE);
    let pump = pump_with(Some(&f), "profile_layer = \"gear_drive\"").unwrap();
    let err = tables_error(&pump);
    assert!(
        err.contains("interference: at shaft angle")
            && err.contains(" deg ")
            && err.contains("mm deep"),
        "{err}"
    );
}

fn groove_pump(f: &Path) -> PumpDefinition {
    let extra = format!(
        "\n[[grooves]]\nplate = \"front\"\nport = \"inlet\"\ndepth_mm = 1.0\ndxf = \"{}\"\n",
        f.display()
    );
    pump_with(None, &extra).unwrap()
}

#[test]
fn invalid_grooves_are_refused() {
    let tmp_dir = tmp("grooves");
    let dir = tmp_dir.path().to_path_buf();
    let save = |name: &str, f: &dyn Fn(&mut Drawing)| {
        let mut d = drawing(Units::Millimeters);
        f(&mut d);
        let p = dir.join(name);
        d.save_file(&p).unwrap();
        p
    };
    // self-intersecting (a bow tie) near the mesh
    let f = save("bowtie.dxf", &|d| {
        polyline(
            d,
            "0",
            &[[19.0, -8.0], [23.0, -4.0], [23.0, -8.0], [19.0, -4.0]],
            true,
        )
    });
    let err = tables_error(&groove_pump(&f));
    assert!(err.contains("crosses itself"), "{err}");
    // open
    let f = save("open.dxf", &|d| {
        polyline(
            d,
            "0",
            &[[19.0, -8.0], [23.0, -8.0], [23.0, -4.0], [19.0, -4.0]],
            false,
        )
    });
    let err = tables_error(&groove_pump(&f));
    assert!(
        err.contains("contour is open") && err.contains("4.0000 mm"),
        "{err}"
    );
    // outside the plate
    let f = save("outside.dxf", &|d| {
        polyline(
            d,
            "0",
            &[[19.0, 20.0], [23.0, 20.0], [23.0, 24.0], [19.0, 24.0]],
            true,
        )
    });
    let err = tables_error(&groove_pump(&f));
    assert!(
        err.contains("outside the wear plate") && err.contains("(19.0000, 20.0000) mm"),
        "{err}"
    );
    // across the shaft bore of the driving gear
    let f = save("shaft.dxf", &|d| {
        let mut e = Entity::new(EntityType::Circle(Circle::new(
            Point::new(12.0, 0.0, 0.0),
            4.0,
        )));
        e.common.layer = "0".into();
        d.add_entity(e);
    });
    let err = tables_error(&groove_pump(&f));
    assert!(err.contains("crosses the shaft bore"), "{err}");
    // a valid circle in a tooth space of G at phi = 0 (space centre at -105 deg): its
    // overlap with the chambers at phi = 0 is its area
    let (c, r) = (
        [
            20.0 * (-105f64).to_radians().cos(),
            20.0 * (-105f64).to_radians().sin(),
        ],
        0.8,
    );
    let f = save("circle.dxf", &|d| {
        let mut e = Entity::new(EntityType::Circle(Circle::new(
            Point::new(c[0], c[1], 0.0),
            r,
        )));
        e.common.layer = "0".into();
        d.add_entity(e);
    });
    let pump = groove_pump(&f);
    let lay = layout(&pump).unwrap();
    let snap = lay.snapshot(0.0, false);
    let j = pump.grooves.len() - 1;
    let open: f64 = snap
        .drive
        .iter()
        .chain(&snap.driven)
        .map(|s| s.grooves[j][0])
        .sum();
    let exact = std::f64::consts::PI * (r * 1e-3_f64).powi(2);
    // the circle becomes an inscribed polygon of chord sag SAG: area short by about
    // (4/3) SAG / r (measured 1.7e-4 for r = 0.8 mm)
    let tol = 2.0 * dxf_input::SAG / (r * 1e-3);
    assert!((open / exact - 1.0).abs() < tol, "{open} vs {exact}");
}
