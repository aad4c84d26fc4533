//! The constant part of the decomposition: the cusps, the port openings checked against
//! them, the grooves and the tooth bodies of the dividing chain.

use super::bore::{bore_vertex, BORE_STEP};
use super::grooves::layout_grooves;
use super::Layout;
use crate::config::PumpDefinition;
use crate::error::GeometryError;
use crate::geometry::gear::GearPair;
use crate::geometry::poly::P2;

impl Layout {
    pub fn new(pump: &PumpDefinition, pair: GearPair) -> Result<Self, GeometryError> {
        let a = pair.center_distance;
        let r = pair.bore_radius;
        // Outlet cusp: where G's bore polygon crosses x = a/2 (the N polygon is its mirror
        // image in that line, so the point is on both).
        let theta_true = (0.5 * a / r).acos();
        let j = (theta_true / BORE_STEP).floor();
        let p0 = bore_vertex([0.0, 0.0], j * BORE_STEP, r);
        let p1 = bore_vertex([0.0, 0.0], (j + 1.0) * BORE_STEP, r);
        let t = (0.5 * a - p0[0]) / (p1[0] - p0[0]);
        let yc = p0[1] + t * (p1[1] - p0[1]);
        let outlet_cusp = [0.5 * a, yc];
        let inlet_cusp = [0.5 * a, -yc];
        let cusp_angle = yc.atan2(0.5 * a);
        let si = pump.si();
        let inlet_opening = si.ports.inlet_opening;
        let outlet_opening = si.ports.outlet_opening;
        let min_open = cusp_angle + pair.profile.tip_half_angle;
        for (field, value) in [
            ("ports.inlet_opening_deg", inlet_opening),
            ("ports.outlet_opening_deg", outlet_opening),
        ] {
            if value <= min_open {
                return Err(GeometryError::Impossible(format!(
                    "`{field}` = {} deg must exceed the cusp angle plus half a tip land, {:.2} deg, \
                     for this gear pair",
                    value.to_degrees(),
                    min_open.to_degrees()
                )));
            }
        }
        let shaft_r = si.housing.shaft_radius;
        if shaft_r >= pair.root_radius {
            return Err(GeometryError::Impossible(format!(
                "`housing.shaft_diameter_mm` = {} must be below the root diameter {:.4} mm",
                pump.housing.shaft_diameter_mm,
                2e3 * pair.root_radius
            )));
        }
        let grooves = layout_grooves(pump, &pair, &si.grooves)?;
        let tooth_body = truncated_tooth(&pair, pair.center_distance - r)?;
        Ok(Layout {
            tooth_body,
            pair,
            outlet_cusp,
            inlet_cusp,
            cusp_angle,
            inlet_opening,
            outlet_opening,
            grooves,
            bias: [0.5 * a, 0.0],
        })
    }
}

/// Tooth 0 of the profile above radius `cut` (closed by an arc at `cut` inside the tooth).
fn truncated_tooth(pair: &GearPair, cut: f64) -> Result<Vec<P2>, GeometryError> {
    let prof = &pair.profile;
    if cut <= prof.root_radius {
        return Err(GeometryError::Impossible(format!(
            "the tip gap {:.1} um is not smaller than the tip clearance {:.1} um: a tooth tip would              reach the mating gear's root circle inside the bore (raise `gears.tip_clearance_coefficient`              or lower `housing.tip_gap_um`)",
            (pair.bore_radius - pair.tip_radius) * 1e6,
            (pair.center_distance - pair.tip_radius - prof.root_radius) * 1e6
        )));
    }
    let (start, end) = prof.tooth_range(0);
    let v = &prof.vertices;
    let n = v.len();
    let r = |p: P2| p[0].hypot(p[1]);
    let mut out: Vec<P2> = Vec::new();
    let mut crossings: Vec<P2> = Vec::new();
    for i in start..end {
        let p = v[i % n];
        let q = v[(i + 1) % n];
        let (rp, rq) = (r(p), r(q));
        if (rp - cut) * (rq - cut) < 0.0 {
            // radius along a short edge is monotone enough: bisect for the crossing
            let (mut lo, mut hi) = (0.0, 1.0);
            for _ in 0..60 {
                let t = 0.5 * (lo + hi);
                let x = [p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])];
                if (r(x) - cut) * (rp - cut) > 0.0 {
                    lo = t;
                } else {
                    hi = t;
                }
            }
            let t = 0.5 * (lo + hi);
            let x = [p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])];
            crossings.push(x);
            out.push(x);
        }
        if rq > cut && i + 1 < end {
            out.push(q);
        }
    }
    if crossings.len() != 2 {
        return Err(GeometryError::Impossible(format!(
            "the tooth outline crosses the radius {:.4} mm {} times (expected 2)",
            cut * 1e3,
            crossings.len()
        )));
    }
    // Close along the arc at `cut` from the upper crossing back to the lower one.
    let a0 = crossings[1][1].atan2(crossings[1][0]);
    let a1 = crossings[0][1].atan2(crossings[0][0]);
    let steps = 8;
    for k in 1..steps {
        let a = a0 + (a1 - a0) * k as f64 / steps as f64;
        out.push([cut * a.cos(), cut * a.sin()]);
    }
    Ok(out)
}
