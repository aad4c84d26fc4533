//! The gear outline of a profile drawing: one tooth replicated or the whole gear, turned
//! and cut as the generated profile is, and the pair's radii and backlash measured on it.

use super::contour::{self_intersection, single_contour};
use super::sheet::{mm, read_sheet, Curve, Sheet};
use super::GAP;
use crate::config::PumpDefinition;
use crate::error::GeometryError;
use crate::geometry::gear::{GearPair, GearProfile};
use crate::geometry::poly::{self, P2};
use std::f64::consts::TAU;

/// The teeth of a whole outline may differ from tooth 0 by this fraction of the module: the
/// tables take one pitch as the period of the pump, so the teeth must be identical.
const TOOTH_MATCH: f64 = 5e-3;
/// Outline points within this fraction of the module of the tip circle are on the tip
/// land (there the gap to the bore is at most the tip gap + 1e-3 m_n).
const TIP_LAND: f64 = 1e-3;

/// Replace the generated outline by the drawing of `gears.profile_dxf` (no-op without it),
/// and measure on it what the involute formulas gave: tip and root radius, bore, backlash.
pub(in crate::geometry) fn adopt_drawn_profile(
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
    let centre = gear_centre(sheet)?;
    let mut c = single_contour(sheet, "gear profile")?;
    for p in &mut c.pts {
        *p = [p[0] - centre[0], p[1] - centre[1]];
    }
    let pitch = TAU / z as f64;
    let whole = c.closed;
    let (ring, owner) = if whole {
        (c.pts, c.owner)
    } else {
        replicated_tooth(sheet, c, centre, z)?
    };
    let (ring, owner) = counter_clockwise(ring, owner);
    let at = |i: usize| format!("{} (entity {})", mm(ring[i]), sheet.handles[owner[i]]);
    if let Some((i, j, x)) = self_intersection(&ring) {
        return Err(sheet.err(format!(
            "the gear outline crosses itself at {} (edges at {} and {})",
            mm(x),
            at(i),
            at(j)
        )));
    }
    let theta0 = tooth_zero_angle(sheet, &ring, z)?;
    let turned: Vec<P2> = ring.iter().map(|&p| rotate(p, -theta0)).collect();
    let (tooth, mid, start) = cut_tooth_zero(sheet, &turned, pitch)?;
    if whole {
        // tooth 0 up to the next space centre
        let mut reference = tooth.clone();
        reference.push(rotate(start, pitch));
        identical_teeth(sheet, &turned, &reference, pitch, module, &at)?;
    }
    Ok(replicated_profile(&tooth, mid, z, pitch, module))
}

/// The gear centre: the POINT, or the common centre of the CIRCLEs, or the origin.
fn gear_centre(sheet: &Sheet) -> Result<P2, GeometryError> {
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
    Ok(centre)
}

/// The whole outline from one drawn tooth `c` (about the gear centre): its ends must be one
/// pitch apart; the tooth turned counter-clockwise z times, with the owner of each point.
fn replicated_tooth(
    sheet: &Sheet,
    mut c: Curve,
    centre: P2,
    z: usize,
) -> Result<(Vec<P2>, Vec<usize>), GeometryError> {
    let pitch = TAU / z as f64;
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
    Ok((ring, owner))
}

/// The ring and its owners in counter-clockwise order.
fn counter_clockwise(mut ring: Vec<P2>, mut owner: Vec<usize>) -> (Vec<P2>, Vec<usize>) {
    if poly::ring_area(&ring) < 0.0 {
        ring.reverse();
        owner.reverse();
    }
    (ring, owner)
}

fn radius(p: P2) -> f64 {
    p[0].hypot(p[1])
}

/// The angle of tooth 0's centre line: halfway between the first up-crossing of the mid
/// radius (between root and tip) and the down-crossing that follows it counter-clockwise.
/// Refused unless the ring has z teeth.
fn tooth_zero_angle(sheet: &Sheet, ring: &[P2], z: usize) -> Result<f64, GeometryError> {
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
    let a_up = ups[0];
    let a_down = downs
        .iter()
        .map(|&d| (d - a_up).rem_euclid(TAU))
        .fold(f64::INFINITY, f64::min);
    Ok(a_up + 0.5 * a_down)
}

/// Tooth 0 of the turned outline `ring`, cut on the space-centre rays -pitch/2 and
/// +pitch/2 with a vertex on its centre ray: (its points from the ray at -pitch/2, the index
/// of the centre-ray vertex, the crossing of the ray at -pitch/2).
fn cut_tooth_zero(
    sheet: &Sheet,
    ring: &[P2],
    pitch: f64,
) -> Result<(Vec<P2>, usize, P2), GeometryError> {
    let once = |a: f64| -> Result<(usize, P2), GeometryError> {
        let x = ray_crossings(ring, a);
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
    let (e1, _) = once(0.5 * pitch)?;
    let n = ring.len();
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
    let mid = mid.ok_or_else(|| {
        sheet.err("tooth 0's centre line is not crossed between its space centres".into())
    })?;
    if tooth.len() > 1 && close(*tooth.last().unwrap(), rotate(x0, pitch)) {
        tooth.pop();
    }
    Ok((tooth, mid, x0))
}

/// Refused unless every point of the turned whole outline `ring` lies within
/// [`TOOTH_MATCH`] m_n of `reference` (tooth 0 from space centre to space centre) turned
/// onto it; `at(i)` names point i of the outline as drawn.
fn identical_teeth(
    sheet: &Sheet,
    ring: &[P2],
    reference: &[P2],
    pitch: f64,
    module: f64,
    at: &dyn Fn(usize) -> String,
) -> Result<(), GeometryError> {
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
    Ok(())
}

/// The profile of z copies of `tooth` (centre-ray vertex `mid`), with its radii and the
/// half angle of the tip land: the run of points about the centre ray within [`TIP_LAND`]
/// m_n of the tip circle.
fn replicated_profile(tooth: &[P2], mid: usize, z: usize, pitch: f64, module: f64) -> GearProfile {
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
    GearProfile {
        teeth: z,
        vertices,
        tip_mid,
        tip_radius,
        root_radius,
        tip_half_angle,
        area,
    }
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
