//! The curves of a sheet chained into contours, and the tests a contour must pass.

use super::sheet::{Curve, Sheet};
use super::GAP;
use crate::error::GeometryError;
use crate::geometry::poly::{self, P2};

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
pub(super) fn single_contour(sheet: &Sheet, what: &str) -> Result<Curve, GeometryError> {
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
pub(super) fn self_intersection(ring: &[P2]) -> Option<(usize, usize, P2)> {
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
