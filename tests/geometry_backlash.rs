//! Single-flank contact (docs/design.md, geometry oracles: displacement): the pockets between two
//! driving contacts (a G chamber and the N chamber across its backlash gap) reproduce the
//! single-flank formula and the Manring & Kasaragadda non-uniformity; the gap is cut at its
//! throat, whose length is the normal backlash. See the `Backlash` paragraph of
//! src/geometry/chambers.rs for why the per-chamber swings stay above the formula.
mod geometry_common;

use gearpump::geometry::kinematics::*;
use gearpump::geometry::*;
use std::f64::consts::PI;

const DPHI: f64 = 0.25 * PI / 180.0;

fn spur_section(pump: &gearpump::PumpDefinition) -> SurfaceTables {
    build_tables_with(pump, DPHI, BuildOptions { helical: false }).unwrap()
}

fn with_backlash(mut pump: gearpump::PumpDefinition, j_mm: f64) -> gearpump::PumpDefinition {
    pump.gears.backlash_mm = j_mm;
    pump.validate().unwrap();
    pump
}

#[test]
fn single_flank_pockets_reproduce_the_formula_at_every_backlash() {
    // The reference spur section (the reference pump's transverse section) and the spur
    // z10 geometry of the common cases.
    let bases = [
        ("reference spur section", geometry_common::reference().pump),
        (
            "spur z10 x0.4 m3 a20",
            geometry_common::gears(10, 3.0, 20.0, 0.0, 0.4, 15.0, 0.0),
        ),
    ];
    for (name, base) in bases {
        for j in [0.0, 0.02, 0.05, 0.1, 0.2] {
            let pump = with_backlash(base.clone(), j);
            let pair = layout(&pump).unwrap().pair;
            let t = spur_section(&pump);
            let formula = pair.displacement_single_flank_formula();
            let upper = pair.displacement_upper_bound();
            let d = t.displacement_m3;
            let dsf = single_flank_displacement(&t);
            let q = kinematic_flow_single_flank(&t);
            let delta = nonuniformity(&q);
            let mk = pair.nonuniformity_single_flank_formula();
            println!(
                "{name}, backlash {j} mm: chambers D {:+.2} %, single-flank pockets {:+.2} % on the \
                 formula; non-uniformity {delta:.4} vs Manring-Kasaragadda {mk:.4}",
                (d / formula - 1.0) * 100.0,
                (dsf / formula - 1.0) * 100.0
            );
            assert!(
                (dsf / formula - 1.0).abs() < 0.015,
                "{name} {j}: single-flank displacement {dsf:e} vs formula {formula:e}"
            );
            // The chambers' own swings include what crosses the throat: above the pockets',
            // inside the bounds of docs/design.md (geometry oracles).
            assert!(d > dsf && d > formula && d < upper, "{name} {j}: D {d:e}");
            // The pocket delivery integrates to the pocket displacement (one minimum each).
            let total = integral(&q, t.dphi);
            assert!(
                (total / dsf - 1.0).abs() < 0.005,
                "{name} {j}: integral {total:e} vs {dsf:e}"
            );
            // b (r_a^2 - r_w^2 - s^2) per radian: (max - min)/mean of the formula.
            assert!(
                (delta / mk - 1.0).abs() < 0.05,
                "{name} {j}: non-uniformity {delta} vs {mk}"
            );
        }
    }
}

#[test]
fn single_flank_displacement_of_every_geometry() {
    // The transverse section of every test geometry is within 1.5 % of the formula. The 3D
    // tables of a helical pump average each pocket over the helix window, which lifts its
    // minimum and lowers its swing (printed, bounded by the section's; equal for spur).
    for case in geometry_common::cases() {
        let pair = layout(&case.pump).unwrap().pair;
        let formula = pair.displacement_single_flank_formula();
        let section = spur_section(&case.pump);
        let full = build_tables(&case.pump, DPHI).unwrap();
        let (d2, d3) = (
            single_flank_displacement(&section),
            single_flank_displacement(&full),
        );
        println!(
            "{}: single-flank pockets {:+.2} % (section), {:+.2} % (3D) on the formula",
            case.name,
            (d2 / formula - 1.0) * 100.0,
            (d3 / formula - 1.0) * 100.0
        );
        assert!(
            (d2 / formula - 1.0).abs() < 0.015,
            "{}: {d2:e} vs {formula:e}",
            case.name
        );
        assert!(d2 <= section.displacement_m3 && d3 <= full.displacement_m3);
        assert!(d3 <= d2 * (1.0 + 1e-12));
        if case.pump.gears.helix_angle_deg == 0.0 {
            assert!((d3 / d2 - 1.0).abs() < 1e-12);
        }
    }
}

#[test]
fn backlash_gap_is_cut_at_its_throat() {
    // Between two involute coast flanks the shortest segment lies on the coast line of
    // action and is the normal backlash j cos(alpha_wt): while both coast flanks face each
    // other in the lens the mesh connection of a chamber to its coast partner has that
    // length (the median over its open samples; the ends, where a tip or the bore clips
    // the gap, are shorter or longer). Tolerance: 1 um (chords of the flank polygons and
    // the link tie-break) plus 1 %.
    let base = geometry_common::reference().pump;
    let mut cases: Vec<(String, gearpump::PumpDefinition)> = [0.02, 0.05, 0.2]
        .into_iter()
        .map(|j| {
            (
                format!("reference section, {j} mm"),
                with_backlash(base.clone(), j),
            )
        })
        .collect();
    cases.push((
        "spur z12 backlash 0.06".into(),
        geometry_common::cases()[4].pump.clone(),
    ));
    for (name, pump) in cases {
        let pair = layout(&pump).unwrap().pair;
        let t = spur_section(&pump);
        let b = t.summary.face_width_m;
        let o = coast_partner(&t);
        let gap = t
            .mesh
            .iter()
            .find(|c| c.to_index == o)
            .expect("a connection to the coast partner");
        let mut lengths: Vec<f64> = gap
            .orifice
            .area
            .values
            .iter()
            .map(|a| a / b)
            .filter(|&l| l > 0.0)
            .collect();
        lengths.sort_by(|x, y| x.partial_cmp(y).unwrap());
        let median = lengths[lengths.len() / 2];
        let jn = pair.backlash * pair.working_pressure_angle.cos();
        println!(
            "{name}: throat {:.3} um, normal backlash {:.3} um",
            median * 1e6,
            jn * 1e6
        );
        assert!(
            (median - jn).abs() < 1e-6 + 0.01 * jn,
            "{name}: throat {median:e} vs j_n {jn:e}"
        );
        // The partner is the chamber across the gap, not across the driving contact: its
        // connection carries the largest length-time integral.
        let integral_of = |c: &MeshConnection| c.orifice.area.values.iter().sum::<f64>();
        let widest = t
            .mesh
            .iter()
            .max_by(|x, y| integral_of(x).partial_cmp(&integral_of(y)).unwrap())
            .unwrap();
        assert_eq!(widest.to_index, o, "{name}");
    }
}
