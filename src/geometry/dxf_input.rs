//! Tooth profiles and relief grooves read from CAD drawings (DXF), thesis III.2.1: the
//! Surface Tool takes the tooth profile and the wear-plate grooves "extracted directly from
//! the pump's CAD model or from experimental measurements".
//!
//! The file is read with ixmilia's `dxf` crate. Entities used: LINE, ARC, CIRCLE,
//! LWPOLYLINE and POLYLINE (straight or bulged segments), SPLINE (a NURBS curve, evaluated
//! by de Boor's algorithm on homogeneous coordinates: Piegl & Tiller, *The NURBS Book*,
//! 2nd ed., eq. 4.2 and algorithm A2.1) and POINT. Every curve becomes a polyline whose
//! chord sag is below [`SAG`]; curves are chained end to end where their ends meet within
//! [`GAP`]. ARC, CIRCLE, LWPOLYLINE and POLYLINE are given in their object coordinate
//! system: an extrusion direction of -z mirrors x (AutoCAD's arbitrary-axis rule), any
//! direction out of the drawing plane is refused.
//!
//! Units: the pump file's unit key when given, else the drawing's `$INSUNITS`; a unitless
//! drawing without the key is refused. A layer key selects the entities when the drawing
//! holds more than one layer.
//!
//! * A profile (`adopt_drawn_profile`) is one tooth (an open contour whose ends are one
//!   pitch apart about the gear centre; replicated z times) or the whole outline (closed,
//!   z identical teeth). The gear centre is a POINT or the centre of the CIRCLEs of the
//!   layer, else the origin. The outline is turned so that tooth 0 points along +x and cut
//!   on the space-centre rays, as the generated profile is ([`GearProfile`]).
//! * A groove (`drawn_groove`) is a closed contour (or one CIRCLE) in the plate frame.

use super::gear::{GearPair, GearProfile};
use super::poly::{self, P2};
use crate::config::{DrawingUnit, PumpDefinition};
use crate::error::GeometryError;
use dxf::entities::EntityType;
use dxf::enums::Units;
use std::f64::consts::TAU;

/// Largest chord sag of the polylines that replace arcs and splines \[m\] (the generated
/// involute's is below 0.5 um).
pub const SAG: f64 = 0.1e-6;
/// Ends of two entities closer than this are joined; a wider gap is an open contour \[m\].
pub const GAP: f64 = 1e-6;
/// The teeth of a whole outline may differ from tooth 0 by this fraction of the module: the
/// tables take one pitch as the period of the pump, so the teeth must be identical.
const TOOTH_MATCH: f64 = 5e-3;
/// Outline points within this fraction of the module of the tip circle are on the tip
/// land (there the gap to the bore is at most the tip gap + 1e-3 m_n).
const TIP_LAND: f64 = 1e-3;

/// A curve of the drawing as a polyline [m], with the entity handle of each point.
#[derive(Debug, Clone)]
struct Curve {
    pts: Vec<P2>,
    owner: Vec<usize>,
    closed: bool,
}

/// What a layer of a drawing holds.
struct Sheet {
    /// `file` (key), layer: the prefix of every message about it.
    origin: String,
    handles: Vec<String>,
    curves: Vec<Curve>,
    points: Vec<(usize, P2)>,
    circles: Vec<(usize, P2, f64)>,
}

impl Sheet {
    fn err(&self, what: String) -> GeometryError {
        GeometryError::Drawing(format!("{}: {what}", self.origin))
    }

    fn at(&self, c: &Curve, i: usize) -> String {
        format!("{} (entity {})", mm(c.pts[i]), self.handles[c.owner[i]])
    }
}

fn mm(p: P2) -> String {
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

/// Read the entities of one layer of `file`, in metres. `key` is the pump-file key naming
/// the file; `layer_key` and `unit_key` the keys of its layer and unit.
fn read_sheet(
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
        None => match drawing.header.default_drawing_units {
            Units::Unitless => {
                return Err(GeometryError::Drawing(format!(
                    "`{file}` (`{key}`) has no unit ($INSUNITS = 0, unitless): give `{unit_key}` \
                     in the pump file (one of um, mm, cm, m, in)"
                )))
            }
            u => units_metres(u).ok_or_else(|| {
                GeometryError::Drawing(format!(
                    "`{file}` (`{key}`): the drawing unit {u:?} ($INSUNITS) is not supported: \
                     give `{unit_key}` in the pump file (one of um, mm, cm, m, in)"
                ))
            })?,
        },
    };
    let usable = |e: &dxf::entities::Entity| {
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
    };
    let mut layers: Vec<String> = Vec::new();
    for e in drawing.entities().filter(|e| usable(e)) {
        if !layers.contains(&e.common.layer) {
            layers.push(e.common.layer.clone());
        }
    }
    let chosen = match layer {
        Some(l) => layers
            .iter()
            .find(|x| x.eq_ignore_ascii_case(l))
            .cloned()
            .ok_or_else(|| {
                GeometryError::Drawing(format!(
                    "`{file}` (`{layer_key}` = \"{l}\"): no line, arc, circle, polyline or spline \
                     on that layer; the drawing's layers with such entities: {layers:?}"
                ))
            })?,
        None => match layers.len() {
            0 => {
                return Err(GeometryError::Drawing(format!(
                    "`{file}` (`{key}`): the drawing has no line, arc, circle, polyline or spline"
                )))
            }
            1 => layers[0].clone(),
            _ => {
                return Err(GeometryError::Drawing(format!(
                    "`{file}` (`{key}`) holds entities on several layers {layers:?}: name the one \
                     to use with `{layer_key}`"
                )))
            }
        },
    };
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
        let h = sheet.handles.len();
        sheet.handles.push(format!("{:X}", e.common.handle.0));
        let handle = sheet.handles[h].clone();
        let plane = |n: &dxf::Vector| -> Result<f64, GeometryError> {
            if n.x.abs() < 1e-9 && n.y.abs() < 1e-9 && n.z != 0.0 {
                Ok(n.z.signum())
            } else {
                Err(sheet.err(format!(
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
        match &e.specific {
            EntityType::Line(l) => sheet.curves.push(curve(
                vec![
                    [l.p1.x * scale, l.p1.y * scale],
                    [l.p2.x * scale, l.p2.y * scale],
                ],
                false,
            )),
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
                sheet.curves.push(curve(pts, false));
            }
            EntityType::Circle(c) => {
                let s = plane(&c.normal)?;
                sheet.circles.push((
                    h,
                    [s * c.center.x * scale, c.center.y * scale],
                    c.radius * scale,
                ));
            }
            EntityType::ModelPoint(p) => {
                sheet
                    .points
                    .push((h, [p.location.x * scale, p.location.y * scale]));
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
                sheet.curves.push(curve(pts, p.is_closed()));
            }
            EntityType::Polyline(p) => {
                if p.is_3d_polygon_mesh() || p.is_polyface_mesh() {
                    return Err(
                        sheet.err(format!("entity {handle} is a polygon mesh, not a curve"))
                    );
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
                sheet.curves.push(curve(pts, p.is_closed()));
            }
            EntityType::Spline(sp) => {
                let pts = spline_points(sp, scale)
                    .map_err(|m| sheet.err(format!("SPLINE {handle}: {m}")))?;
                let closed = sp.is_closed() && poly::dist(pts[0], pts[pts.len() - 1]) <= GAP;
                let mut pts = pts;
                if closed {
                    pts.pop();
                }
                sheet.curves.push(curve(pts, closed));
            }
            _ => {}
        }
    }
    sheet.curves.retain(|c| c.pts.len() >= 2);
    Ok(sheet)
}

fn mirror(pts: &mut [P2], sign: f64) {
    if sign < 0.0 {
        for p in pts {
            p[0] = -p[0];
        }
    }
}

/// Points of an arc from angle `a0` sweeping `sweep` (signed, counter-clockwise positive),
/// both ends included, with a chord sag below [`SAG`].
fn arc_points(c: P2, r: f64, a0: f64, sweep: f64) -> Vec<P2> {
    // sag = r (1 - cos(step / 2))
    let step = if r > SAG {
        (2.0 * (1.0 - SAG / r).acos()).min(2f64.to_radians())
    } else {
        TAU / 8.0
    };
    let n = ((sweep.abs() / step).ceil() as usize).max(1);
    (0..=n)
        .map(|i| {
            let a = a0 + sweep * i as f64 / n as f64;
            [c[0] + r * a.cos(), c[1] + r * a.sin()]
        })
        .collect()
}

/// The points of a polyline with bulges (bulge b of a vertex: the segment to the next
/// vertex is an arc of included angle 4 atan b, counter-clockwise for b > 0).
fn bulged(v: &[(P2, f64)], closed: bool) -> Vec<P2> {
    let n = v.len();
    let mut out: Vec<P2> = Vec::new();
    let segs = if closed { n } else { n.saturating_sub(1) };
    for i in 0..segs {
        let (p, b) = v[i];
        let q = v[(i + 1) % n].0;
        out.push(p);
        let c = poly::dist(p, q);
        if b.abs() < 1e-12 || c == 0.0 {
            continue;
        }
        let theta = 4.0 * b.atan();
        // centre on the left of p -> q at h = c / (2 tan(theta / 2)) from the chord midpoint
        let d = [(q[0] - p[0]) / c, (q[1] - p[1]) / c];
        let h = 0.5 * c / (0.5 * theta).tan();
        let centre = [
            0.5 * (p[0] + q[0]) - d[1] * h,
            0.5 * (p[1] + q[1]) + d[0] * h,
        ];
        let r = poly::dist(p, centre);
        let a0 = (p[1] - centre[1]).atan2(p[0] - centre[0]);
        let arc = arc_points(centre, r, a0, theta);
        out.extend(&arc[1..arc.len() - 1]);
    }
    if !closed {
        if let Some(last) = v.last() {
            out.push(last.0);
        }
    }
    out
}

/// De Boor's algorithm for a rational B-spline: the point at parameter t of the curve of
/// degree p with homogeneous control points `pw` ([w x, w y, w]) and knots `u`.
fn de_boor(pw: &[[f64; 3]], u: &[f64], p: usize, t: f64) -> P2 {
    let n = pw.len();
    // knot span k: u[k] <= t < u[k+1], p <= k <= n - 1
    let mut k = p;
    while k + 1 < n && u[k + 1] <= t {
        k += 1;
    }
    let mut d: Vec<[f64; 3]> = (0..=p).map(|j| pw[j + k - p]).collect();
    for r in 1..=p {
        for j in (r..=p).rev() {
            let (lo, hi) = (u[j + k - p], u[j + 1 + k - r]);
            let alpha = if hi > lo { (t - lo) / (hi - lo) } else { 0.0 };
            let prev = d[j - 1];
            for (x, q) in d[j].iter_mut().zip(prev) {
                *x = (1.0 - alpha) * q + alpha * *x;
            }
        }
    }
    [d[p][0] / d[p][2], d[p][1] / d[p][2]]
}

/// The SPLINE as a polyline [m]: each knot span subdivided until the chord sag is below
/// [`SAG`] (at least 8 chords per span).
fn spline_points(sp: &dxf::entities::Spline, scale: f64) -> Result<Vec<P2>, String> {
    let p = sp.degree_of_curve.max(1) as usize;
    let n = sp.control_points.len();
    if n == 0 {
        return Err(format!(
            "it has no control points ({} fit points only): save it from the CAD program as a \
             NURBS curve with its control points",
            sp.fit_points.len()
        ));
    }
    let u = &sp.knot_values;
    if u.len() != n + p + 1 || n <= p {
        return Err(format!(
            "{} knots for {n} control points of degree {p} (a NURBS curve needs n + p + 1 = {})",
            u.len(),
            n + p + 1
        ));
    }
    let w: Vec<f64> = if sp.weight_values.len() == n {
        sp.weight_values.clone()
    } else {
        vec![1.0; n]
    };
    if w.iter().any(|x| !(x.is_finite() && *x > 0.0)) {
        return Err("a control point weight is not positive".into());
    }
    let pw: Vec<[f64; 3]> = sp
        .control_points
        .iter()
        .zip(&w)
        .map(|(c, w)| [c.x * scale * w, c.y * scale * w, *w])
        .collect();
    let (t0, t1) = (u[p], u[n]);
    let f = |t: f64| de_boor(&pw, u, p, t.min(t1));
    let mut out = vec![f(t0)];
    let mut spans: Vec<(f64, f64)> = Vec::new();
    for k in p..n {
        if u[k + 1] > u[k] && u[k] >= t0 && u[k + 1] <= t1 {
            spans.push((u[k], u[k + 1]));
        }
    }
    fn refine(
        f: &dyn Fn(f64) -> P2,
        a: f64,
        b: f64,
        pa: P2,
        pb: P2,
        depth: u32,
        out: &mut Vec<P2>,
    ) {
        let m = 0.5 * (a + b);
        let pm = f(m);
        let sag = poly::point_segment(pm, pa, pb).0;
        if depth < 3 || (sag > SAG && depth < 24) {
            refine(f, a, m, pa, pm, depth + 1, out);
            refine(f, m, b, pm, pb, depth + 1, out);
        } else {
            out.push(pb);
        }
    }
    for (a, b) in spans {
        let (pa, pb) = (f(a), f(b));
        refine(&f, a, b, pa, pb, 0, &mut out);
    }
    // the end of a clamped curve is its last control point; t = t1 is evaluated in the
    // last span by the clamp in `f`
    Ok(out)
}

/// Chain the open curves end to end (ends within [`GAP`]); closed curves stay as they are.
fn chain(curves: Vec<Curve>) -> Vec<Curve> {
    let mut out: Vec<Curve> = Vec::new();
    let (closed, mut open): (Vec<Curve>, Vec<Curve>) = curves.into_iter().partition(|c| c.closed);
    out.extend(closed);
    while let Some(mut c) = open.pop() {
        loop {
            let end = *c.pts.last().unwrap();
            let start = c.pts[0];
            let near = |p: P2| {
                open.iter()
                    .enumerate()
                    .flat_map(|(i, o)| {
                        [
                            (poly::dist(o.pts[0], p), i, false),
                            (poly::dist(*o.pts.last().unwrap(), p), i, true),
                        ]
                    })
                    .filter(|x| x.0 <= GAP)
                    .min_by(|a, b| a.0.total_cmp(&b.0))
            };
            if let Some((_, i, rev)) = near(end) {
                let mut o = open.swap_remove(i);
                if rev {
                    o.pts.reverse();
                    o.owner.reverse();
                }
                c.pts.extend(&o.pts[1..]);
                c.owner.extend(&o.owner[1..]);
                continue;
            }
            if let Some((_, i, at_end)) = near(start) {
                let mut o = open.swap_remove(i);
                if !at_end {
                    o.pts.reverse();
                    o.owner.reverse();
                }
                o.pts.pop();
                o.owner.pop();
                o.pts.extend(&c.pts);
                o.owner.extend(&c.owner);
                c.pts = o.pts;
                c.owner = o.owner;
                continue;
            }
            break;
        }
        if c.pts.len() > 2 && poly::dist(c.pts[0], *c.pts.last().unwrap()) <= GAP {
            c.pts.pop();
            c.owner.pop();
            c.closed = true;
        }
        out.push(c);
    }
    out
}

/// The one contour of a sheet, or a message on what is wrong.
fn single_contour(sheet: &Sheet, what: &str) -> Result<Curve, GeometryError> {
    let mut chains = chain(sheet.curves.clone());
    if chains.len() == 1 {
        return Ok(chains.pop().unwrap());
    }
    if chains.is_empty() {
        return Err(sheet.err(format!(
            "no {what} contour (lines, arcs, polylines, splines)"
        )));
    }
    let ends: Vec<String> = chains
        .iter()
        .map(|c| {
            if c.closed {
                format!("a closed contour through {}", sheet.at(c, 0))
            } else {
                format!(
                    "an open contour from {} to {}",
                    sheet.at(c, 0),
                    sheet.at(c, c.pts.len() - 1)
                )
            }
        })
        .collect();
    Err(sheet.err(format!(
        "the {what} must be one contour, the layer holds {} that do not join within {} um \
         (open contours): {}",
        chains.len(),
        GAP * 1e6,
        ends.join("; ")
    )))
}

/// The first crossing of two non-adjacent edges of a closed ring: (edge i, edge j, point).
fn self_intersection(ring: &[P2]) -> Option<(usize, usize, P2)> {
    let n = ring.len();
    let bbox = |i: usize| {
        let (p, q) = (ring[i], ring[(i + 1) % n]);
        [
            p[0].min(q[0]),
            p[0].max(q[0]),
            p[1].min(q[1]),
            p[1].max(q[1]),
        ]
    };
    let boxes: Vec<[f64; 4]> = (0..n).map(bbox).collect();
    for i in 0..n {
        let bi = boxes[i];
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue;
            }
            let bj = boxes[j];
            if bi[1] < bj[0] || bj[1] < bi[0] || bi[3] < bj[2] || bj[3] < bi[2] {
                continue;
            }
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            if let Some((t, _)) = poly::segment_intersection(a, b, ring[j], ring[(j + 1) % n]) {
                return Some((i, j, [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]));
            }
        }
    }
    None
}

fn rotate(p: P2, a: f64) -> P2 {
    let (s, c) = a.sin_cos();
    [c * p[0] - s * p[1], s * p[0] + c * p[1]]
}

/// Crossings of a closed ring with the ray from the origin at angle `a`: (edge, point).
/// Half-open rule, so a vertex on the ray counts once.
fn ray_crossings(ring: &[P2], a: f64) -> Vec<(usize, P2)> {
    let d = [a.cos(), a.sin()];
    let side = |p: P2| d[0] * p[1] - d[1] * p[0];
    let n = ring.len();
    let mut out = Vec::new();
    for i in 0..n {
        let (p, q) = (ring[i], ring[(i + 1) % n]);
        let (sp, sq) = (side(p), side(q));
        if (sp < 0.0) != (sq < 0.0) {
            let t = sp / (sp - sq);
            let x = if sq == 0.0 {
                q
            } else {
                [p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]
            };
            if x[0] * d[0] + x[1] * d[1] > 0.0 {
                out.push((i, x));
            }
        }
    }
    out
}

/// Replace the generated outline by the drawing of `gears.profile_dxf` (no-op without it),
/// and measure on it what the involute formulas gave: tip and root radius, bore, backlash.
pub(super) fn adopt_drawn_profile(
    pair: &mut GearPair,
    pump: &PumpDefinition,
) -> Result<(), GeometryError> {
    let g = &pump.gears;
    let Some(file) = &g.profile_dxf else {
        return Ok(());
    };
    let sheet = read_sheet(
        file,
        g.profile_layer.as_deref(),
        g.profile_unit,
        "gears.profile_dxf",
        "gears.profile_layer",
        "gears.profile_unit",
    )?;
    let profile = drawn_profile(&sheet, pair.teeth, pair.normal_module)?;
    let a = pair.center_distance;
    pair.tip_radius = profile.tip_radius;
    pair.root_radius = profile.root_radius;
    pair.bore_radius = profile.tip_radius + pump.housing.si().tip_gap;
    pair.profile = profile;
    if 2.0 * pair.bore_radius <= a {
        return Err(sheet.err(format!(
            "the drawn tip radius {:.4} mm leaves bores that do not overlap at centre distance \
             {:.4} mm",
            pair.tip_radius * 1e3,
            a * 1e3
        )));
    }
    if pair.tip_radius >= a - pair.root_radius {
        return Err(sheet.err(format!(
            "the drawn tip radius {:.4} mm reaches the mating root circle (radius {:.4} mm at \
             centre distance {:.4} mm): no tip clearance",
            pair.tip_radius * 1e3,
            pair.root_radius * 1e3,
            a * 1e3
        )));
    }
    pair.backlash = measured_backlash(pair);
    Ok(())
}

/// Circumferential backlash on the working pitch circle of the drawn outlines: the free
/// rotation of N between its two flank contacts, times r_w. Zero when the symmetric mesh
/// already touches; below [`GAP`] it is the polygons' chord noise (conjugate flanks drawn as
/// chords of sag up to 0.5 um leave gaps of that order: measured 0.13 um on the reference
/// pump drawn out and read back) and counted as zero, i.e. dual-flank contact as for the
/// generated profile with `backlash_mm = 0`.
fn measured_backlash(pair: &GearPair) -> f64 {
    let pitch = pair.profile.pitch();
    let samples: Vec<f64> = (0..4).map(|i| i as f64 * pitch / 4.0).collect();
    let gap = |delta: f64| {
        samples
            .iter()
            .map(|&phi| pair.mesh_distance(phi, delta))
            .fold(f64::INFINITY, f64::min)
    };
    let rw = pair.working_pitch_radius();
    // closed on both sides within half of GAP each: below the resolution
    if gap(0.0) <= 0.0 || (gap(-0.5 * GAP / rw) <= 0.0 && gap(0.5 * GAP / rw) <= 0.0) {
        return 0.0;
    }
    // half a pitch turns a tooth of N into the place of its space: surely overlapping;
    // bisection down to 1e-3 GAP on the pitch circle
    let free = |sign: f64| {
        let (mut lo, mut hi) = (0.0, 0.5 * sign * pitch);
        while (hi - lo).abs() * rw > 1e-3 * GAP {
            let mid = 0.5 * (lo + hi);
            if gap(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    };
    let b = (free(1.0) - free(-1.0)) * rw;
    if b < GAP {
        0.0
    } else {
        b
    }
}

/// The gear outline of a profile sheet, as [`GearProfile`] (body frame, tooth 0 on +x).
fn drawn_profile(sheet: &Sheet, z: usize, module: f64) -> Result<GearProfile, GeometryError> {
    // gear centre: a POINT, or the common centre of the circles, or the origin
    let mut centre = [0.0, 0.0];
    if sheet.points.len() > 1 {
        return Err(sheet.err(format!(
            "{} POINT entities: at most one (the gear centre)",
            sheet.points.len()
        )));
    }
    if let Some(&(_, p)) = sheet.points.first() {
        centre = p;
    } else if let Some(&(_, c, _)) = sheet.circles.first() {
        centre = c;
    }
    for &(h, c, _) in &sheet.circles {
        if poly::dist(c, centre) > GAP {
            return Err(sheet.err(format!(
                "CIRCLE {} is centred at {}, not at the gear centre {}: circles on a profile \
                 layer mark the gear centre",
                sheet.handles[h],
                mm(c),
                mm(centre)
            )));
        }
    }
    let mut c = single_contour(sheet, "gear profile")?;
    for p in &mut c.pts {
        *p = [p[0] - centre[0], p[1] - centre[1]];
    }
    let pitch = TAU / z as f64;
    let whole = c.closed;
    let (mut ring, owner): (Vec<P2>, Vec<usize>) = if whole {
        (c.pts.clone(), c.owner.clone())
    } else {
        // one tooth: its ends must be one pitch apart about the centre
        let (s, e) = (c.pts[0], *c.pts.last().unwrap());
        let turn = (s[0] * e[1] - s[1] * e[0]).atan2(s[0] * e[0] + s[1] * e[1]);
        let sign = if turn >= 0.0 { 1.0 } else { -1.0 };
        let gap = poly::dist(rotate(s, sign * pitch), e);
        if gap > GAP {
            return Err(sheet.err(format!(
                "the tooth from {} to {} does not close into a gear of {z} teeth (`gears.teeth`) \
                 about the centre {}: its ends are at radii {:.4} and {:.4} mm and {:.4} deg \
                 apart, a {z}-tooth gear needs equal radii and {:.4} deg (the replicated teeth \
                 would leave a gap of {:.4} mm)",
                sheet.at(&c, 0),
                sheet.at(&c, c.pts.len() - 1),
                mm([centre[0], centre[1]]),
                s[0].hypot(s[1]) * 1e3,
                e[0].hypot(e[1]) * 1e3,
                turn.abs().to_degrees(),
                pitch.to_degrees(),
                gap * 1e3
            )));
        }
        if sign < 0.0 {
            c.pts.reverse();
            c.owner.reverse();
        }
        let m = c.pts.len() - 1;
        let mut ring = Vec::with_capacity(m * z);
        let mut owner = Vec::with_capacity(m * z);
        for j in 0..z {
            ring.extend(c.pts[..m].iter().map(|&p| rotate(p, j as f64 * pitch)));
            owner.extend(&c.owner[..m]);
        }
        (ring, owner)
    };
    let (ring, owner) = {
        if poly::ring_area(&ring) < 0.0 {
            ring.reverse();
            let mut o = owner;
            o.reverse();
            (ring, o)
        } else {
            (ring, owner)
        }
    };
    let at = |i: usize| format!("{} (entity {})", mm(ring[i]), sheet.handles[owner[i]]);
    if let Some((i, j, x)) = self_intersection(&ring) {
        return Err(sheet.err(format!(
            "the gear outline crosses itself at {} (edges at {} and {})",
            mm(x),
            at(i),
            at(j)
        )));
    }
    // teeth: up-crossings of the mid radius
    let radius = |p: P2| p[0].hypot(p[1]);
    let (r_max, r_min) = ring.iter().fold((0.0_f64, f64::INFINITY), |(a, b), &p| {
        (a.max(radius(p)), b.min(radius(p)))
    });
    let r_mid = 0.5 * (r_max + r_min);
    let n = ring.len();
    let mut ups: Vec<f64> = Vec::new();
    let mut downs: Vec<f64> = Vec::new();
    for i in 0..n {
        let (p, q) = (ring[i], ring[(i + 1) % n]);
        let (rp, rq) = (radius(p), radius(q));
        if (rp < r_mid) != (rq < r_mid) {
            let t = (r_mid - rp) / (rq - rp);
            let x = [p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])];
            let a = x[1].atan2(x[0]);
            if rq > rp {
                ups.push(a);
            } else {
                downs.push(a);
            }
        }
    }
    if ups.len() != z || downs.len() != z {
        return Err(sheet.err(format!(
            "the outline has {} teeth (it crosses the radius {:.4} mm, halfway between root and \
             tip, {} times) but `gears.teeth` = {z}",
            ups.len(),
            r_mid * 1e3,
            ups.len() + downs.len()
        )));
    }
    // tooth 0: the first up-crossing and the down-crossing that follows it (CCW)
    let a_up = ups[0];
    let a_down = downs
        .iter()
        .map(|&d| (d - a_up).rem_euclid(TAU))
        .fold(f64::INFINITY, f64::min);
    let theta0 = a_up + 0.5 * a_down;
    let ring: Vec<P2> = ring.iter().map(|&p| rotate(p, -theta0)).collect();
    // cut tooth 0 on the space-centre rays -pitch/2 and +pitch/2, vertex on its centre ray
    let once = |a: f64| -> Result<(usize, P2), GeometryError> {
        let x = ray_crossings(&ring, a);
        if x.len() == 1 {
            Ok(x[0])
        } else {
            Err(sheet.err(format!(
                "the outline crosses the ray at {:.3} deg from tooth 0's centre line {} times \
                 (once for a gear tooth: no undercut across a space or tooth centre line)",
                a.to_degrees(),
                x.len()
            )))
        }
    };
    let (e0, x0) = once(-0.5 * pitch)?;
    let (em, xm) = once(0.0)?;
    let (e1, x1) = once(0.5 * pitch)?;
    let close = |a: P2, b: P2| poly::dist(a, b) < 1e-12;
    let mut tooth: Vec<P2> = vec![x0];
    let mut mid = None;
    let mut i = e0;
    loop {
        if i == em {
            if !close(*tooth.last().unwrap(), xm) {
                tooth.push(xm);
            }
            mid = Some(tooth.len() - 1);
        }
        if i == e1 {
            break;
        }
        i = (i + 1) % n;
        let v = ring[i];
        if !close(*tooth.last().unwrap(), v) {
            tooth.push(v);
        }
        if tooth.len() > n + 3 {
            break;
        }
    }
    let _ = x1;
    let mid = mid.ok_or_else(|| {
        sheet.err("tooth 0's centre line is not crossed between its space centres".into())
    })?;
    if tooth.len() > 1 && close(*tooth.last().unwrap(), rotate(x0, pitch)) {
        tooth.pop();
    }
    if whole {
        // the teeth of a whole outline must be tooth 0 turned by j pitches
        let mut reference = tooth.clone();
        reference.push(rotate(x0, pitch));
        let tol = TOOTH_MATCH * module;
        for (i, &p) in ring.iter().enumerate() {
            let k = (p[1].atan2(p[0]) / pitch).round();
            let q = rotate(p, -k * pitch);
            let d = reference
                .windows(2)
                .map(|w| poly::point_segment(q, w[0], w[1]).0)
                .fold(f64::INFINITY, f64::min);
            if d > tol {
                return Err(sheet.err(format!(
                    "the teeth are not identical: the outline at {} lies {:.4} mm off tooth 0 \
                     turned onto it (allowed {:.4} mm = {} m_n): the tables take one pitch as \
                     the period, so draw one tooth or a pattern of identical teeth",
                    at(i),
                    d * 1e3,
                    tol * 1e3,
                    TOOTH_MATCH
                )));
            }
        }
    }
    let per = tooth.len();
    let mut vertices = Vec::with_capacity(per * z);
    let mut tip_mid = Vec::with_capacity(z);
    for j in 0..z {
        tip_mid.push(j * per + mid);
        vertices.extend(tooth.iter().map(|&p| rotate(p, j as f64 * pitch)));
    }
    let tip_radius = tooth.iter().map(|&p| radius(p)).fold(0.0, f64::max);
    let root_radius = tooth
        .iter()
        .map(|&p| radius(p))
        .fold(f64::INFINITY, f64::min);
    // tip land: the run of points about the centre ray within TIP_LAND m_n of the tip circle
    let on_land = |p: P2| radius(p) >= tip_radius - TIP_LAND * module;
    let (mut lo, mut hi) = (mid, mid);
    while lo > 0 && on_land(tooth[lo - 1]) {
        lo -= 1;
    }
    while hi + 1 < per && on_land(tooth[hi + 1]) {
        hi += 1;
    }
    let ang = |p: P2| p[1].atan2(p[0]);
    let tip_half_angle = if on_land(tooth[mid]) {
        0.5 * (ang(tooth[hi]) - ang(tooth[lo]))
    } else {
        0.0
    };
    let area = poly::ring_area(&vertices);
    Ok(GearProfile {
        teeth: z,
        vertices,
        tip_mid,
        tip_radius,
        root_radius,
        tip_half_angle,
        area,
    })
}

/// The closed contour of `grooves[index].dxf` in the plate frame [m], counter-clockwise,
/// checked: closed, not self-intersecting, inside the wear plate (the two bores), clear of
/// both shaft bores.
pub(super) fn drawn_groove(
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rational_quadratic_spline_is_a_quarter_circle() {
        // the exact NURBS quarter circle (Piegl & Tiller, Example 7.1): weights 1, 1/sqrt 2, 1
        let w = std::f64::consts::FRAC_1_SQRT_2;
        let pw = [[1.0, 0.0, 1.0], [w, w, w], [0.0, 1.0, 1.0]];
        let u = [0.0, 0.0, 0.0, 1.0, 1.0, 1.0];
        for i in 0..=20 {
            let p = de_boor(&pw, &u, 2, i as f64 / 20.0);
            assert!((p[0].hypot(p[1]) - 1.0).abs() < 1e-14, "{p:?}");
        }
        assert_eq!(de_boor(&pw, &u, 2, 0.0), [1.0, 0.0]);
    }

    #[test]
    fn bulge_one_is_a_counter_clockwise_semicircle_within_the_sag() {
        let r = 1e-3;
        let pts = bulged(&[([r, 0.0], 1.0), ([-r, 0.0], 0.0)], false);
        assert_eq!(pts.first(), Some(&[r, 0.0]));
        assert_eq!(pts.last(), Some(&[-r, 0.0]));
        for p in &pts {
            assert!((p[0].hypot(p[1]) - r).abs() < 1e-15 && p[1] >= 0.0, "{p:?}");
        }
        for w in pts.windows(2) {
            let m = [0.5 * (w[0][0] + w[1][0]), 0.5 * (w[0][1] + w[1][1])];
            assert!(r - m[0].hypot(m[1]) <= SAG);
        }
    }
}
