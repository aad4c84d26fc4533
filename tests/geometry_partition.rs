//! Partition oracle (docs/design.md, geometry oracles): the chambers tile the fluid exactly, with no overlap.
mod geometry_common;

use gearpump::geometry::poly;
use gearpump::geometry::*;
use geo::{Area, BooleanOps, MultiPolygon};

fn mp(ring: &[[f64; 2]]) -> MultiPolygon<f64> {
    MultiPolygon::new(vec![poly::polygon(ring)])
}

#[test]
fn chambers_tile_the_fluid_exactly_and_never_overlap() {
    for case in geometry_common::cases() {
        let lay = layout(&case.pump).unwrap();
        let pair = &lay.pair;
        let housing = mp(&lay.bore_polygon([0.0, 0.0]))
            .union(&mp(&lay.bore_polygon([pair.center_distance, 0.0])));
        let pitch = pair.profile.pitch();
        let mut worst: f64 = 0.0;
        for i in 0..9 {
            let phi = 0.123 + i as f64 * pitch / 9.0;
            let s = lay.snapshot(phi, true);
            let r = s.regions.as_ref().unwrap();
            let fluid = housing
                .difference(&mp(&r.drive_outline))
                .difference(&mp(&r.driven_outline));
            let expected = fluid.unsigned_area();
            let sum: f64 = s.drive.iter().chain(s.driven.iter()).map(|c| c.area).sum();
            let rel = (sum - expected).abs() / expected;
            worst = worst.max(rel);
            assert!(
                rel < 1e-6,
                "{}: phi {phi}: chambers {sum} vs fluid {expected} (rel {rel:.2e})",
                case.name
            );
            // No fluid counted twice: the chamber regions near the mesh do not overlap.
            let all: Vec<&MultiPolygon<f64>> = r.drive.iter().chain(r.driven.iter()).collect();
            for a in 0..all.len() {
                for b in a + 1..all.len() {
                    let ov = all[a].intersection(all[b]).unsigned_area();
                    assert!(
                        ov < 1e-9 * expected,
                        "{}: phi {phi}: regions {a} and {b} overlap by {ov:e} m2",
                        case.name
                    );
                }
            }
            // Each chamber's area is the area of its region.
            for (c, reg) in s
                .drive
                .iter()
                .zip(&r.drive)
                .chain(s.driven.iter().zip(&r.driven))
            {
                assert!((c.area - reg.unsigned_area()).abs() < 1e-9 * expected);
            }
        }
        println!("{}: worst partition error {worst:.2e}", case.name);
    }
}
