//! Curves of the drawing as polylines whose chord sag is below [`SAG`]: arcs, polylines
//! with bulges and NURBS splines.

use super::SAG;
use crate::geometry::poly::{self, P2};
use std::f64::consts::TAU;

/// Mirror x where the entity's extrusion direction is -z (`sign` < 0).
pub(super) fn mirror(pts: &mut [P2], sign: f64) {
    if sign < 0.0 {
        for p in pts {
            p[0] = -p[0];
        }
    }
}

/// Points of an arc from angle `a0` sweeping `sweep` (signed, counter-clockwise positive),
/// both ends included, with a chord sag below [`SAG`].
pub(super) fn arc_points(c: P2, r: f64, a0: f64, sweep: f64) -> Vec<P2> {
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
pub(super) fn bulged(v: &[(P2, f64)], closed: bool) -> Vec<P2> {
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
pub(super) fn spline_points(sp: &dxf::entities::Spline, scale: f64) -> Result<Vec<P2>, String> {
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
