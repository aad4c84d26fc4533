//! Small polygon helpers around `geo` (boolean operations stay with `geo`/`i_overlay`):
//! conversions, areas, distances between outlines, ring walks.

use geo::{Area, BooleanOps, Coord, LineString, MultiPolygon, Polygon};

pub type P2 = [f64; 2];

/// Signed shoelace area of a ring (counter-clockwise positive); the ring is implicitly closed.
pub fn ring_area(v: &[P2]) -> f64 {
    let n = v.len();
    let mut s = 0.0;
    for i in 0..n {
        let p = v[i];
        let q = v[(i + 1) % n];
        s += p[0] * q[1] - q[0] * p[1];
    }
    0.5 * s
}

/// geo polygon from a ring (not closed).
pub fn polygon(v: &[P2]) -> Polygon<f64> {
    Polygon::new(
        LineString::from(
            v.iter()
                .map(|p| Coord { x: p[0], y: p[1] })
                .collect::<Vec<_>>(),
        ),
        vec![],
    )
}

pub fn mp_area(m: &MultiPolygon<f64>) -> f64 {
    m.unsigned_area()
}

/// Exterior rings of a multipolygon as vertex lists (closing vertex dropped).
pub fn exteriors(m: &MultiPolygon<f64>) -> Vec<Vec<P2>> {
    m.0.iter()
        .map(|p| ring_points(p.exterior()))
        .filter(|r| r.len() >= 3)
        .collect()
}

pub fn ring_points(ls: &LineString<f64>) -> Vec<P2> {
    let mut v: Vec<P2> = ls.0.iter().map(|c| [c.x, c.y]).collect();
    if v.len() > 1 && v.first() == v.last() {
        v.pop();
    }
    v
}

/// Perimeter of all rings (exterior and holes) of a multipolygon.
pub fn mp_perimeter(m: &MultiPolygon<f64>) -> f64 {
    let ring_len = |ls: &LineString<f64>| {
        ls.0.windows(2)
            .map(|w| (w[1].x - w[0].x).hypot(w[1].y - w[0].y))
            .sum::<f64>()
    };
    m.0.iter()
        .map(|p| ring_len(p.exterior()) + p.interiors().iter().map(ring_len).sum::<f64>())
        .sum()
}

pub fn intersection(a: &MultiPolygon<f64>, b: &MultiPolygon<f64>) -> MultiPolygon<f64> {
    a.intersection(b)
}

#[inline]
pub fn dist(a: P2, b: P2) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Closest point of segment [a, b] to p: (distance, point, parameter t in [0, 1]).
#[inline]
pub fn point_segment(p: P2, a: P2, b: P2) -> (f64, P2, f64) {
    let d = [b[0] - a[0], b[1] - a[1]];
    let l2 = d[0] * d[0] + d[1] * d[1];
    let t = if l2 > 0.0 {
        (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let q = [a[0] + t * d[0], a[1] + t * d[1]];
    (dist(p, q), q, t)
}

/// Proper or touching intersection of segments [a, b] and [c, d]: parameters (t, u).
#[inline]
pub fn segment_intersection(a: P2, b: P2, c: P2, d: P2) -> Option<(f64, f64)> {
    let r = [b[0] - a[0], b[1] - a[1]];
    let s = [d[0] - c[0], d[1] - c[1]];
    let den = r[0] * s[1] - r[1] * s[0];
    if den == 0.0 {
        return None;
    }
    let qp = [c[0] - a[0], c[1] - a[1]];
    let t = (qp[0] * s[1] - qp[1] * s[0]) / den;
    let u = (qp[0] * r[1] - qp[1] * r[0]) / den;
    if (0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u) {
        Some((t, u))
    } else {
        None
    }
}

/// Smallest distance between two open polylines (zero if they cross).
pub fn chains_distance(a: &[P2], b: &[P2]) -> f64 {
    let mut best = f64::INFINITY;
    for i in 0..a.len().saturating_sub(1) {
        let (p, q) = (a[i], a[i + 1]);
        for j in 0..b.len().saturating_sub(1) {
            let (r, s) = (b[j], b[j + 1]);
            if segment_intersection(p, q, r, s).is_some() {
                return 0.0;
            }
        }
    }
    for &p in a {
        for j in 0..b.len().saturating_sub(1) {
            best = best.min(point_segment(p, b[j], b[j + 1]).0);
        }
    }
    for &p in b {
        for i in 0..a.len().saturating_sub(1) {
            best = best.min(point_segment(p, a[i], a[i + 1]).0);
        }
    }
    best
}

/// A point on a closed ring: on edge `edge` (from vertex edge to edge+1) at parameter t.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RingPoint {
    pub edge: usize,
    pub t: f64,
    pub p: P2,
}

/// The link between two bodies: the segment from `a` (on the first) to `b` (on the second).
#[derive(Debug, Clone, Copy)]
pub struct Link {
    pub a: RingPoint,
    pub b: RingPoint,
    pub length: f64,
}

/// A body of the dividing chain: a point (a cusp) or a closed ring (a tooth in the lens).
#[derive(Debug, Clone)]
pub enum Body {
    Point(P2),
    Ring(Vec<P2>),
}

impl Body {
    fn bbox(&self) -> [f64; 4] {
        let pts: &[P2] = match self {
            Body::Point(p) => std::slice::from_ref(p),
            Body::Ring(r) => r,
        };
        let mut b = [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        for p in pts {
            b[0] = b[0].min(p[0]);
            b[1] = b[1].min(p[1]);
            b[2] = b[2].max(p[0]);
            b[3] = b[3].max(p[1]);
        }
        b
    }
}

/// Minimum-distance link between two bodies, with a smooth tie-break: the objective is
/// |ab| + lambda |mid(ab) - bias|. Where the distance is flat (two involute flanks at a
/// constant normal gap, the backlash side) the minimiser would otherwise wander along the
/// gap from sample to sample; the small bias picks the segment nearest `bias` (the pitch
/// point) and so moves continuously. With lambda = 1e-3 the chosen segment is longer than
/// the true minimum by at most lambda times the distance moved (micrometres), and a contact
/// stays a contact to within nanometres.
pub fn link(a: &Body, b: &Body, bias: P2, lambda: f64) -> Link {
    match (a, b) {
        (Body::Point(p), Body::Point(q)) => Link {
            a: lone_point(*p),
            b: lone_point(*q),
            length: dist(*p, *q),
        },
        (Body::Point(p), Body::Ring(r)) => point_ring_link(*p, r, bias, lambda),
        (Body::Ring(r), Body::Point(p)) => {
            let l = point_ring_link(*p, r, bias, lambda);
            Link {
                a: l.b,
                b: l.a,
                length: l.length,
            }
        }
        (Body::Ring(ra), Body::Ring(rb)) => {
            let (ba, bb) = (a.bbox(), b.bbox());
            match contact_link(ra, rb, bb, bias) {
                Some(contact) => contact,
                None => refined(
                    ra,
                    rb,
                    closest_link(ra, rb, ba, bb, bias, lambda),
                    bias,
                    lambda,
                ),
            }
        }
    }
}

/// A point body as the end of a link.
fn lone_point(p: P2) -> RingPoint {
    RingPoint { edge: 0, t: 0.0, p }
}

/// The objective of a candidate segment [p, q]: |pq| + lambda |mid(pq) - bias|.
fn tie_broken_length(p: P2, q: P2, bias: P2, lambda: f64) -> f64 {
    let m = [0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1])];
    dist(p, q) + lambda * dist(m, bias)
}

/// The candidate link of least objective so far (the first of equal ones).
#[derive(Default)]
struct Cheapest(Option<(f64, Link)>);

impl Cheapest {
    fn consider(&mut self, f: f64, l: Link) {
        if self.0.as_ref().is_none_or(|(bf, _)| f < *bf) {
            self.0 = Some((f, l));
        }
    }

    fn link(self) -> Link {
        self.0.expect("bodies are never empty").1
    }
}

/// Within `reach` of the bounding box `bx` ([x0, y0, x1, y1]).
fn near_box(p: P2, bx: [f64; 4], reach: f64) -> bool {
    p[0] >= bx[0] - reach && p[0] <= bx[2] + reach && p[1] >= bx[1] - reach && p[1] <= bx[3] + reach
}

/// From point `p` to its best point on ring `r`.
fn point_ring_link(p: P2, r: &[P2], bias: P2, lambda: f64) -> Link {
    let mut best = Cheapest::default();
    let n = r.len();
    for j in 0..n {
        let (d, q, t) = point_segment(p, r[j], r[(j + 1) % n]);
        let l = Link {
            a: lone_point(p),
            b: RingPoint { edge: j, t, p: q },
            length: d,
        };
        best.consider(tie_broken_length(p, q, bias, lambda), l);
    }
    best.link()
}

/// The contact of two rings that cross (`bb`: the bounding box of `rb`), or None.
///
/// Any crossing makes the distance zero. Two outlines that touch overlap by a hair between
/// two crossings: the contact is the middle of that overlap along the first outline (where
/// the closest approach would be), not either crossing, so that the contact slides
/// continuously between touching and not touching.
fn contact_link(ra: &[P2], rb: &[P2], bb: [f64; 4], bias: P2) -> Option<Link> {
    let (na, nb) = (ra.len(), rb.len());
    let mut crossings: Vec<(f64, P2)> = Vec::new(); // (position along ra, point)
    for i in 0..na {
        let (p, q) = (ra[i], ra[(i + 1) % na]);
        if !near_box(p, bb, 0.0) && !near_box(q, bb, 0.0) {
            continue;
        }
        for j in 0..nb {
            let (r, s) = (rb[j], rb[(j + 1) % nb]);
            if let Some((t, _)) = segment_intersection(p, q, r, s) {
                let x = [p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])];
                crossings.push((i as f64 + t, x));
            }
        }
    }
    let (k0, &(s0, x0)) = crossings
        .iter()
        .enumerate()
        .min_by(|a, b| dist(a.1 .1, bias).total_cmp(&dist(b.1 .1, bias)))?;
    // its partner: the nearest other crossing
    let partner = crossings
        .iter()
        .enumerate()
        .filter(|(k, _)| *k != k0)
        .min_by(|a, b| dist(a.1 .1, x0).total_cmp(&dist(b.1 .1, x0)))
        .map(|(_, c)| *c);
    let s_mid = match partner {
        Some((s1, _)) => {
            let (mut lo, mut hi) = (s0.min(s1), s0.max(s1));
            if hi - lo > 0.5 * na as f64 {
                std::mem::swap(&mut lo, &mut hi);
                hi += na as f64;
            }
            (0.5 * (lo + hi)).rem_euclid(na as f64)
        }
        None => s0,
    };
    let edge = (s_mid.floor() as usize).min(na - 1);
    let t = s_mid - edge as f64;
    let (p, q) = (ra[edge], ra[(edge + 1) % na]);
    let x = [p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])];
    let (_, on_b) = nearest_on_ring(x, rb);
    Some(Link {
        a: RingPoint { edge, t, p: x },
        b: on_b,
        length: 0.0,
    })
}

/// The best link between two rings that do not cross (bounding boxes `ba`, `bb`), on a
/// vertex of one of them: every vertex against every edge of the other within reach.
fn closest_link(ra: &[P2], rb: &[P2], ba: [f64; 4], bb: [f64; 4], bias: P2, lambda: f64) -> Link {
    let (na, nb) = (ra.len(), rb.len());
    // Only the parts of each ring within reach of the other's bounding box matter.
    let gap = (ba[0] - bb[2])
        .max(bb[0] - ba[2])
        .max(ba[1] - bb[3])
        .max(bb[1] - ba[3])
        .max(0.0);
    // Upper bound of the distance: any vertex pair gives one; prune beyond it.
    let mut reach = f64::INFINITY;
    for &p in ra.iter().step_by(8) {
        for &q in rb.iter().step_by(8) {
            reach = reach.min(dist(p, q));
        }
    }
    // The tie-break may prefer a segment longer than the minimum by at most
    // lambda times the size of the bodies: keep those candidates.
    let span = (ba[2].max(bb[2]) - ba[0].min(bb[0])).hypot(ba[3].max(bb[3]) - ba[1].min(bb[1]));
    let reach = reach.max(gap) + 2.0 * lambda * span + 1e-12;
    let mut best = Cheapest::default();
    for (i, &p) in ra.iter().enumerate() {
        if !near_box(p, bb, reach) {
            continue;
        }
        for j in 0..nb {
            let (d, q, t) = point_segment(p, rb[j], rb[(j + 1) % nb]);
            if d > reach {
                continue;
            }
            best.consider(
                tie_broken_length(p, q, bias, lambda),
                Link {
                    a: RingPoint { edge: i, t: 0.0, p },
                    b: RingPoint { edge: j, t, p: q },
                    length: d,
                },
            );
        }
    }
    for (j, &q) in rb.iter().enumerate() {
        if !near_box(q, ba, reach) {
            continue;
        }
        for i in 0..na {
            let (d, p, t) = point_segment(q, ra[i], ra[(i + 1) % na]);
            if d > reach {
                continue;
            }
            best.consider(
                tie_broken_length(p, q, bias, lambda),
                Link {
                    a: RingPoint { edge: i, t, p },
                    b: RingPoint {
                        edge: j,
                        t: 0.0,
                        p: q,
                    },
                    length: d,
                },
            );
        }
    }
    best.link()
}

/// Polygon minimum distances sit on a vertex of one ring, which jumps from vertex to
/// vertex as the bodies turn; refine to a sub-vertex position by a parabola through the
/// objective at the vertex and its two neighbours, so that the link (and the edges it
/// splits) slides continuously along the outline.
fn refined(ra: &[P2], rb: &[P2], best: Link, bias: P2, lambda: f64) -> Link {
    if best.length > 0.0 {
        if best.a.t == 0.0 {
            if let Some((pa, pb, len)) = refine(ra, best.a.edge, rb, bias, lambda) {
                return Link {
                    a: pa,
                    b: pb,
                    length: len,
                };
            }
        } else if best.b.t == 0.0 {
            if let Some((pb, pa, len)) = refine(rb, best.b.edge, ra, bias, lambda) {
                return Link {
                    a: pa,
                    b: pb,
                    length: len,
                };
            }
        }
    }
    best
}

/// Nearest point of a closed ring to p: (distance, ring point).
fn nearest_on_ring(p: P2, r: &[P2]) -> (f64, RingPoint) {
    let n = r.len();
    let mut best = (f64::INFINITY, RingPoint { edge: 0, t: 0.0, p });
    for j in 0..n {
        let (d, q, t) = point_segment(p, r[j], r[(j + 1) % n]);
        if d < best.0 {
            best = (d, RingPoint { edge: j, t, p: q });
        }
    }
    best
}

/// Sub-vertex refinement of a vertex-to-ring minimum (see [`link`]).
fn refine(
    rv: &[P2],
    i: usize,
    other: &[P2],
    bias: P2,
    lambda: f64,
) -> Option<(RingPoint, RingPoint, f64)> {
    let n = rv.len();
    let f = |p: P2| {
        let (d, q) = nearest_on_ring(p, other);
        let m = [0.5 * (p[0] + q.p[0]), 0.5 * (p[1] + q.p[1])];
        d + lambda * dist(m, bias)
    };
    let prev = rv[(i + n - 1) % n];
    let next = rv[(i + 1) % n];
    let (fm, f0, fp) = (f(prev), f(rv[i]), f(next));
    let curv = fm - 2.0 * f0 + fp;
    if curv <= 0.0 {
        return None;
    }
    let s = (0.5 * (fm - fp) / curv).clamp(-0.5, 0.5);
    let (edge, t, p) = if s >= 0.0 {
        (
            i,
            s,
            [
                rv[i][0] + s * (next[0] - rv[i][0]),
                rv[i][1] + s * (next[1] - rv[i][1]),
            ],
        )
    } else {
        let e = (i + n - 1) % n;
        (
            e,
            1.0 + s,
            [
                rv[i][0] - s * (prev[0] - rv[i][0]),
                rv[i][1] - s * (prev[1] - rv[i][1]),
            ],
        )
    };
    let (d, q) = nearest_on_ring(p, other);
    Some((RingPoint { edge, t, p }, q, d))
}

/// The shorter of the two walks along a closed ring from `from` to `to` (both included).
pub fn ring_walk(r: &[P2], from: RingPoint, to: RingPoint) -> Vec<P2> {
    let n = r.len();
    // forward: from.p, vertices from.edge+1 ..= to.edge, to.p
    let fwd_count = if to.edge > from.edge || (to.edge == from.edge && to.t >= from.t) {
        to.edge - from.edge
    } else {
        to.edge + n - from.edge
    };
    // backward: from.p, vertices from.edge, from.edge-1, ..., to.edge+1, to.p
    let bwd_count = if from.edge > to.edge || (from.edge == to.edge && from.t >= to.t) {
        from.edge - to.edge
    } else {
        from.edge + n - to.edge
    };
    let mut out = vec![from.p];
    if fwd_count <= bwd_count {
        for k in 1..=fwd_count {
            out.push(r[(from.edge + k) % n]);
        }
    } else {
        for k in 0..bwd_count {
            out.push(r[(from.edge + n - k) % n]);
        }
    }
    out.push(to.p);
    out
}

/// Even-odd point-in-ring test.
pub fn point_in_ring(p: P2, r: &[P2]) -> bool {
    let n = r.len();
    let mut inside = false;
    let mut j = n - 1;
    for i in 0..n {
        let (a, b) = (r[i], r[j]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            if p[0] < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

/// Length of segment [a, b] inside the axis-aligned rectangle [x0, x1] x [y0, y1]
/// (Liang-Barsky clipping).
pub fn segment_length_in_rect(a: P2, b: P2, rect: [f64; 4]) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    let checks = [
        (-d[0], a[0] - rect[0]),
        (d[0], rect[1] - a[0]),
        (-d[1], a[1] - rect[2]),
        (d[1], rect[3] - a[1]),
    ];
    for (p, q) in checks {
        if p == 0.0 {
            if q < 0.0 {
                return 0.0;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    if t1 > t0 {
        (t1 - t0) * d[0].hypot(d[1])
    } else {
        0.0
    }
}

/// Length of segment [a, b] inside the closed ring `r` (any simple polygon): the segment is
/// cut where it crosses the ring's edges and each piece is tested by its midpoint.
pub fn segment_length_in_ring(a: P2, b: P2, r: &[P2]) -> f64 {
    let n = r.len();
    let mut ts = vec![0.0, 1.0];
    for j in 0..n {
        if let Some((t, _)) = segment_intersection(a, b, r[j], r[(j + 1) % n]) {
            ts.push(t);
        }
    }
    ts.sort_by(f64::total_cmp);
    let len = dist(a, b);
    ts.windows(2)
        .filter(|w| w[1] > w[0])
        .filter(|w| {
            let t = 0.5 * (w[0] + w[1]);
            point_in_ring([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])], r)
        })
        .map(|w| (w[1] - w[0]) * len)
        .sum()
}

/// Ring `v` clipped to the axis-aligned rectangle [x0, x1] x [y0, y1] (Sutherland-Hodgman:
/// exact for any simple ring against a convex window; the result may carry zero-width
/// bridges along the window's edges, which add no area). Used where one chamber outline is
/// intersected with many rectangles and a `geo` boolean operation per pair would dominate
/// (the groove search of `optimize`).
pub fn clip_ring_to_rect(v: &[P2], rect: [f64; 4]) -> Vec<P2> {
    let mut out: Vec<P2> = v.to_vec();
    let mut next: Vec<P2> = Vec::with_capacity(v.len() + 8);
    // (axis, bound, keep the side above the bound)
    for (axis, bound, above) in [
        (0, rect[0], true),
        (0, rect[1], false),
        (1, rect[2], true),
        (1, rect[3], false),
    ] {
        if out.is_empty() {
            break;
        }
        next.clear();
        let inside = |p: &P2| {
            if above {
                p[axis] >= bound
            } else {
                p[axis] <= bound
            }
        };
        let n = out.len();
        for i in 0..n {
            let p = out[i];
            let q = out[(i + 1) % n];
            let (pin, qin) = (inside(&p), inside(&q));
            if pin {
                next.push(p);
            }
            if pin != qin {
                let t = (bound - p[axis]) / (q[axis] - p[axis]);
                next.push([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]);
            }
        }
        std::mem::swap(&mut out, &mut next);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ring_walk_takes_the_short_way() {
        let sq = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let a = RingPoint {
            edge: 0,
            t: 0.5,
            p: [0.5, 0.0],
        };
        let b = RingPoint {
            edge: 1,
            t: 0.5,
            p: [1.0, 0.5],
        };
        assert_eq!(
            ring_walk(&sq, a, b),
            vec![[0.5, 0.0], [1.0, 0.0], [1.0, 0.5]]
        );
        assert_eq!(
            ring_walk(&sq, b, a),
            vec![[1.0, 0.5], [1.0, 0.0], [0.5, 0.0]]
        );
    }

    #[test]
    fn link_between_two_squares_is_their_gap() {
        let a = Body::Ring(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
        let b = Body::Ring(vec![[1.5, 0.2], [2.5, 0.2], [2.5, 1.2], [1.5, 1.2]]);
        let l = link(&a, &b, [1.25, 0.6], 1e-3);
        assert!((l.length - 0.5).abs() < 1e-12);
        // the flat face pair: the bias picks the segment nearest the bias point
        assert!((l.a.p[1] - 0.6).abs() < 1e-9 || (l.b.p[1] - 0.6).abs() < 0.2);
    }

    #[test]
    fn rectangle_clip() {
        let r = [0.0, 1.0, 0.0, 1.0];
        assert!((segment_length_in_rect([-1.0, 0.5], [2.0, 0.5], r) - 1.0).abs() < 1e-12);
        assert_eq!(segment_length_in_rect([-1.0, 2.0], [2.0, 2.0], r), 0.0);
        // the same square as a ring: the general clip agrees
        let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert!((segment_length_in_ring([-1.0, 0.5], [2.0, 0.5], &sq) - 1.0).abs() < 1e-12);
        assert_eq!(segment_length_in_ring([-1.0, 2.0], [2.0, 2.0], &sq), 0.0);
        assert!((segment_length_in_ring([0.25, 0.5], [0.75, 0.5], &sq) - 0.5).abs() < 1e-12);
    }
}
