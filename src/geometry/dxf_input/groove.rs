//! The groove contour of a groove drawing, checked against the wear plate it is cut in.

use super::contour::{self_intersection, single_contour};
use super::curves::arc_points;
use super::sheet::{mm, read_sheet};
use super::GAP;
use crate::config::PumpDefinition;
use crate::error::GeometryError;
use crate::geometry::gear::GearPair;
use crate::geometry::poly::{self, P2};
use std::f64::consts::TAU;

/// The closed contour of `grooves[index].dxf` in the plate frame [m], counter-clockwise,
/// checked: closed, not self-intersecting, inside the wear plate (the two bores), clear of
/// both shaft bores.
pub(in crate::geometry) fn drawn_groove(
    pump: &PumpDefinition,
    index: usize,
    pair: &GearPair,
) -> Result<Option<Vec<P2>>, GeometryError> {
    let g = &pump.grooves[index];
    let Some(file) = &g.dxf else {
        return Ok(None);
    };
    let key = |k: &str| format!("grooves[{index}].{k}");
    let sheet = read_sheet(
        file,
        g.layer.as_deref(),
        g.unit,
        &key("dxf"),
        &key("layer"),
        &key("unit"),
    )?;
    let (ring, owner): (Vec<P2>, Vec<usize>) =
        if sheet.curves.is_empty() && sheet.circles.len() == 1 {
            let (h, c, r) = sheet.circles[0];
            let mut pts = arc_points(c, r, 0.0, TAU);
            pts.pop();
            let n = pts.len();
            (pts, vec![h; n])
        } else {
            if !sheet.circles.is_empty() {
                return Err(sheet.err(format!(
                    "CIRCLE {} next to other curves: a groove is one closed contour or one circle",
                    sheet.handles[sheet.circles[0].0]
                )));
            }
            let c = single_contour(&sheet, "groove")?;
            if !c.closed {
                let (s, e) = (c.pts[0], *c.pts.last().unwrap());
                return Err(sheet.err(format!(
                    "the groove contour is open: a gap of {:.4} mm between its ends {} and {} \
                 (joined within {} um)",
                    poly::dist(s, e) * 1e3,
                    sheet.at(&c, 0),
                    sheet.at(&c, c.pts.len() - 1),
                    GAP * 1e6
                )));
            }
            (c.pts, c.owner)
        };
    let (ring, owner) = if poly::ring_area(&ring) < 0.0 {
        (
            ring.into_iter().rev().collect::<Vec<_>>(),
            owner.into_iter().rev().collect::<Vec<_>>(),
        )
    } else {
        (ring, owner)
    };
    let at = |i: usize| format!("{} (entity {})", mm(ring[i]), sheet.handles[owner[i]]);
    if let Some((i, j, x)) = self_intersection(&ring) {
        return Err(sheet.err(format!(
            "the groove contour crosses itself at {} (edges at {} and {})",
            mm(x),
            at(i),
            at(j)
        )));
    }
    let a = pair.center_distance;
    let r = pair.bore_radius;
    let centres = [[0.0, 0.0], [a, 0.0]];
    for (i, &p) in ring.iter().enumerate() {
        if centres.iter().all(|&c| poly::dist(p, c) > r + GAP) {
            return Err(sheet.err(format!(
                "the groove reaches outside the wear plate at {}: the plate's face is the two \
                 bores of radius {:.4} mm about (0, 0) and ({:.4}, 0) mm (plate frame: origin at \
                 the driving gear's centre, x towards the driven gear)",
                at(i),
                r * 1e3,
                a * 1e3
            )));
        }
    }
    let shaft = pump.housing.si().shaft_radius;
    let n = ring.len();
    for &c in &centres {
        let around = poly::point_in_ring(c, &ring);
        for i in 0..n {
            let (d, x, _) = poly::point_segment(c, ring[i], ring[(i + 1) % n]);
            if d < shaft || around {
                return Err(sheet.err(format!(
                    "the groove crosses the shaft bore (diameter {} mm, `housing.shaft_diameter_mm`) \
                     about {} at {} (near {})",
                    pump.housing.shaft_diameter_mm,
                    mm(c),
                    mm(x),
                    at(i)
                )));
            }
        }
    }
    Ok(Some(ring))
}
