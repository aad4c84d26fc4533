//! The relief grooves in the plate plane and the chambers' overlaps with them.

use super::Layout;
use crate::config::GrooveSi;
use crate::config::{PortSide, PumpDefinition};
use crate::error::GeometryError;
use crate::geometry::gear::GearPair;
use crate::geometry::poly::{self, P2};
use geo::{BooleanOps, BoundingRect, MultiPolygon};

/// A relief groove in the plate plane, fixed frame \[m\]: a rectangle of the pump file or a
/// contour drawn in CAD.
#[derive(Debug, Clone)]
pub struct GrooveRect {
    /// Bounding box [x0, x1, y0, y1] (the groove itself when `drawn` is None).
    pub rect: [f64; 4],
    /// The drawn contour, counter-clockwise (`grooves[].dxf`).
    pub drawn: Option<Vec<P2>>,
    pub depth: f64,
    pub port: PortSide,
}

impl GrooveRect {
    /// The groove's outline, counter-clockwise.
    pub fn outline(&self) -> Vec<P2> {
        match &self.drawn {
            Some(r) => r.clone(),
            None => {
                let [x0, x1, y0, y1] = self.rect;
                vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
            }
        }
    }

    /// Length of segment [p, q] inside the groove.
    pub(super) fn length_inside(&self, p: P2, q: P2) -> f64 {
        match &self.drawn {
            Some(r) => poly::segment_length_in_ring(p, q, r),
            None => poly::segment_length_in_rect(p, q, self.rect),
        }
    }
}

/// The plate-frame rectangle [x0, x1, y0, y1] \[m\] of a `[[grooves]]` rectangle given in
/// modules `[width, height, distance]` (thesis Table 7 W, h, d): centred on the midpoint
/// a/2 of the line of centres, from `distance` off it out to `distance + height`, on the
/// side of its port (outlet y > 0).
pub fn groove_rectangle(
    center_distance: f64,
    module: f64,
    wh_d: [f64; 3],
    port: PortSide,
) -> [f64; 4] {
    let [w, h, d] = wh_d;
    let (y0, y1) = (d * module, (d + h) * module);
    let half_w = 0.5 * w * module;
    let (y0, y1) = match port {
        PortSide::Outlet => (y0, y1),
        PortSide::Inlet => (-y1, -y0),
    };
    let mid = 0.5 * center_distance;
    [mid - half_w, mid + half_w, y0, y1]
}

/// The grooves of `pump` in the plate frame: its drawn contours (with their bounding
/// boxes) and its rectangles; `depth` in the order of `pump.grooves`.
pub(super) fn layout_grooves(
    pump: &PumpDefinition,
    pair: &GearPair,
    depth: &[GrooveSi],
) -> Result<Vec<GrooveRect>, GeometryError> {
    let a = pair.center_distance;
    let m = pair.normal_module;
    let mut grooves = Vec::with_capacity(pump.grooves.len());
    for (index, g) in pump.grooves.iter().enumerate() {
        let (rect, drawn) = match crate::geometry::dxf_input::drawn_groove(pump, index, pair)? {
            Some(ring) => {
                let mut b = [
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                ];
                for p in &ring {
                    b = [
                        b[0].min(p[0]),
                        b[1].max(p[0]),
                        b[2].min(p[1]),
                        b[3].max(p[1]),
                    ];
                }
                (b, Some(ring))
            }
            None => {
                let [w, h, d] = g.rectangle_modules().ok_or_else(|| {
                    GeometryError::Impossible(format!(
                        "grooves[{index}] is neither a rectangle nor a drawing"
                    ))
                })?;
                (groove_rectangle(a, m, [w, h, d], g.port), None)
            }
        };
        grooves.push(GrooveRect {
            rect,
            drawn,
            depth: depth[index].depth,
            port: g.port,
        });
    }
    Ok(grooves)
}

impl Layout {
    /// Per groove: the area and perimeter of its overlap with `region` (zero unless their
    /// bounding boxes meet); the wetted edge length is added by the edges.
    pub(super) fn groove_overlaps(
        &self,
        region: &MultiPolygon<f64>,
        grooves: &[MultiPolygon<f64>],
    ) -> Vec<[f64; 3]> {
        let bb = region.bounding_rect();
        self.grooves
            .iter()
            .zip(grooves)
            .map(|(g, gp)| {
                let [x0, x1, y0, y1] = g.rect;
                let touches = bb.is_some_and(|b| {
                    b.min().x < x1 && b.max().x > x0 && b.min().y < y1 && b.max().y > y0
                });
                if !touches {
                    return [0.0; 3];
                }
                let ov = region.intersection(gp);
                [poly::mp_area(&ov), poly::mp_perimeter(&ov), 0.0]
            })
            .collect()
    }
}
