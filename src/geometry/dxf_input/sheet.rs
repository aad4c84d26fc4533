//! The entities of one layer of a drawing, in metres: the curves as polylines, the POINTs
//! and the CIRCLEs, each with the handle of its entity for the messages.

use super::curves::{arc_points, bulged, mirror, spline_points};
use super::GAP;
use crate::config::DrawingUnit;
use crate::error::GeometryError;
use crate::geometry::poly::{self, P2};
use dxf::entities::{Entity, EntityType};
use dxf::enums::Units;
use std::f64::consts::TAU;

/// A curve of the drawing as a polyline [m], with the entity handle of each point.
#[derive(Debug, Clone)]
pub(super) struct Curve {
    pub pts: Vec<P2>,
    pub owner: Vec<usize>,
    pub closed: bool,
}

/// What a layer of a drawing holds.
pub(super) struct Sheet {
    /// `file` (key), layer: the prefix of every message about it.
    origin: String,
    pub handles: Vec<String>,
    pub curves: Vec<Curve>,
    pub points: Vec<(usize, P2)>,
    pub circles: Vec<(usize, P2, f64)>,
}

impl Sheet {
    pub fn err(&self, what: String) -> GeometryError {
        GeometryError::Drawing(format!("{}: {what}", self.origin))
    }

    pub fn at(&self, c: &Curve, i: usize) -> String {
        format!("{} (entity {})", mm(c.pts[i]), self.handles[c.owner[i]])
    }

    /// Add entity `e`, its coordinates times `scale` [m per drawing unit].
    fn add(&mut self, e: &Entity, scale: f64) -> Result<(), GeometryError> {
        let h = self.handles.len();
        self.handles.push(format!("{:X}", e.common.handle.0));
        let handle = self.handles[h].clone();
        let plane = |n: &dxf::Vector| -> Result<f64, GeometryError> {
            if n.x.abs() < 1e-9 && n.y.abs() < 1e-9 && n.z != 0.0 {
                Ok(n.z.signum())
            } else {
                Err(self.err(format!(
                    "entity {handle} is not in the drawing plane (extrusion direction ({}, {}, {}))",
                    n.x, n.y, n.z
                )))
            }
        };
        let curve = |pts: Vec<P2>, closed: bool| Curve {
            owner: vec![h; pts.len()],
            pts,
            closed,
        };
        let new_curve = match &e.specific {
            EntityType::Line(l) => curve(
                vec![
                    [l.p1.x * scale, l.p1.y * scale],
                    [l.p2.x * scale, l.p2.y * scale],
                ],
                false,
            ),
            EntityType::Arc(a) => {
                let s = plane(&a.normal)?;
                let (a0, a1) = (a.start_angle.to_radians(), a.end_angle.to_radians());
                let sweep = (a1 - a0).rem_euclid(TAU);
                let sweep = if sweep == 0.0 { TAU } else { sweep };
                let mut pts = arc_points(
                    [a.center.x * scale, a.center.y * scale],
                    a.radius * scale,
                    a0,
                    sweep,
                );
                mirror(&mut pts, s);
                curve(pts, false)
            }
            EntityType::Circle(c) => {
                let s = plane(&c.normal)?;
                self.circles.push((
                    h,
                    [s * c.center.x * scale, c.center.y * scale],
                    c.radius * scale,
                ));
                return Ok(());
            }
            EntityType::ModelPoint(p) => {
                self.points
                    .push((h, [p.location.x * scale, p.location.y * scale]));
                return Ok(());
            }
            EntityType::LwPolyline(p) => {
                let s = plane(&p.extrusion_direction)?;
                let v: Vec<(P2, f64)> = p
                    .vertices
                    .iter()
                    .map(|v| ([v.x * scale, v.y * scale], v.bulge))
                    .collect();
                let mut pts = bulged(&v, p.is_closed());
                mirror(&mut pts, s);
                curve(pts, p.is_closed())
            }
            EntityType::Polyline(p) => {
                if p.is_3d_polygon_mesh() || p.is_polyface_mesh() {
                    return Err(self.err(format!("entity {handle} is a polygon mesh, not a curve")));
                }
                let s = if p.is_3d_polyline() {
                    1.0
                } else {
                    plane(&p.normal)?
                };
                let v: Vec<(P2, f64)> = p
                    .vertices()
                    .filter(|v| !v.is_spline_frame_control_point())
                    .map(|v| ([v.location.x * scale, v.location.y * scale], v.bulge))
                    .collect();
                let mut pts = bulged(&v, p.is_closed());
                mirror(&mut pts, s);
                curve(pts, p.is_closed())
            }
            EntityType::Spline(sp) => {
                let mut pts = spline_points(sp, scale)
                    .map_err(|m| self.err(format!("SPLINE {handle}: {m}")))?;
                let closed = sp.is_closed() && poly::dist(pts[0], pts[pts.len() - 1]) <= GAP;
                if closed {
                    pts.pop();
                }
                curve(pts, closed)
            }
            _ => return Ok(()),
        };
        self.curves.push(new_curve);
        Ok(())
    }
}

pub(super) fn mm(p: P2) -> String {
    format!("({:.4}, {:.4}) mm", p[0] * 1e3, p[1] * 1e3)
}

fn units_metres(u: Units) -> Option<f64> {
    Some(match u {
        Units::Inches => 0.0254,
        Units::Feet => 0.3048,
        Units::Millimeters => 1e-3,
        Units::Centimeters => 1e-2,
        Units::Meters => 1.0,
        Units::Microns => 1e-6,
        Units::Decimeters => 0.1,
        Units::Mils => 25.4e-6,
        Units::Microinches => 25.4e-9,
        Units::Nanometers => 1e-9,
        _ => return None,
    })
}

/// The entity kinds a sheet reads.
fn usable(e: &Entity) -> bool {
    matches!(
        e.specific,
        EntityType::Line(_)
            | EntityType::Arc(_)
            | EntityType::Circle(_)
            | EntityType::LwPolyline(_)
            | EntityType::Polyline(_)
            | EntityType::Spline(_)
            | EntityType::ModelPoint(_)
    )
}

/// Read the entities of one layer of `file`, in metres. `key` is the pump-file key naming
/// the file; `layer_key` and `unit_key` the keys of its layer and unit.
pub(super) fn read_sheet(
    file: &str,
    layer: Option<&str>,
    unit: Option<DrawingUnit>,
    key: &str,
    layer_key: &str,
    unit_key: &str,
) -> Result<Sheet, GeometryError> {
    let drawing = dxf::Drawing::load_file(file)
        .map_err(|e| GeometryError::Drawing(format!("`{file}` (`{key}`) cannot be read: {e}")))?;
    let scale = match unit {
        Some(u) => u.metres(),
        None => drawing_unit_metres(&drawing, file, key, unit_key)?,
    };
    let chosen = chosen_layer(&drawing, layer, file, key, layer_key)?;
    let mut sheet = Sheet {
        origin: format!("`{file}` layer \"{chosen}\""),
        handles: Vec::new(),
        curves: Vec::new(),
        points: Vec::new(),
        circles: Vec::new(),
    };
    for e in drawing
        .entities()
        .filter(|e| usable(e) && e.common.layer == chosen)
    {
        sheet.add(e, scale)?;
    }
    sheet.curves.retain(|c| c.pts.len() >= 2);
    Ok(sheet)
}

/// Metres per drawing unit from the drawing's `$INSUNITS`, when the pump file gives none.
fn drawing_unit_metres(
    drawing: &dxf::Drawing,
    file: &str,
    key: &str,
    unit_key: &str,
) -> Result<f64, GeometryError> {
    match drawing.header.default_drawing_units {
        Units::Unitless => Err(GeometryError::Drawing(format!(
            "`{file}` (`{key}`) has no unit ($INSUNITS = 0, unitless): give `{unit_key}` \
             in the pump file (one of um, mm, cm, m, in)"
        ))),
        u => units_metres(u).ok_or_else(|| {
            GeometryError::Drawing(format!(
                "`{file}` (`{key}`): the drawing unit {u:?} ($INSUNITS) is not supported: \
                 give `{unit_key}` in the pump file (one of um, mm, cm, m, in)"
            ))
        }),
    }
}

/// The layer to read: the one `layer` names (case-insensitive), else the drawing's only
/// layer with usable entities.
fn chosen_layer(
    drawing: &dxf::Drawing,
    layer: Option<&str>,
    file: &str,
    key: &str,
    layer_key: &str,
) -> Result<String, GeometryError> {
    let mut layers: Vec<String> = Vec::new();
    for e in drawing.entities().filter(|e| usable(e)) {
        if !layers.contains(&e.common.layer) {
            layers.push(e.common.layer.clone());
        }
    }
    match layer {
        Some(l) => layers
            .iter()
            .find(|x| x.eq_ignore_ascii_case(l))
            .cloned()
            .ok_or_else(|| {
                GeometryError::Drawing(format!(
                    "`{file}` (`{layer_key}` = \"{l}\"): no line, arc, circle, polyline or spline \
                     on that layer; the drawing's layers with such entities: {layers:?}"
                ))
            }),
        None => match layers.len() {
            0 => Err(GeometryError::Drawing(format!(
                "`{file}` (`{key}`): the drawing has no line, arc, circle, polyline or spline"
            ))),
            1 => Ok(layers[0].clone()),
            _ => Err(GeometryError::Drawing(format!(
                "`{file}` (`{key}`) holds entities on several layers {layers:?}: name the one \
                 to use with `{layer_key}`"
            ))),
        },
    }
}
