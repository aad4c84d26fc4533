//! The monotone cubic interpolation of the bearing table, its secant extrapolation towards
//! e = 0 and the logit map of the eccentricity ratio.

/// Monotone piecewise-cubic Hermite interpolant (Fritsch & Carlson, SIAM J. Numer. Anal.
/// 17, 1980; the derivative formula of Fritsch & Butland as in Moler, Numerical Computing
/// with MATLAB, `pchip`). Keeps monotone data monotone, so the inverse is unique.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Pchip {
    x: Vec<f64>,
    y: Vec<f64>,
    d: Vec<f64>,
}

impl Pchip {
    pub(super) fn new(x: Vec<f64>, y: Vec<f64>) -> Self {
        let n = x.len();
        let hs: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
        let del: Vec<f64> = (0..n - 1).map(|k| (y[k + 1] - y[k]) / hs[k]).collect();
        let mut d = vec![0.0; n];
        for k in 1..n - 1 {
            if del[k - 1] * del[k] > 0.0 {
                let w1 = 2.0 * hs[k] + hs[k - 1];
                let w2 = hs[k] + 2.0 * hs[k - 1];
                d[k] = (w1 + w2) / (w1 / del[k - 1] + w2 / del[k]);
            }
        }
        let end = |h0: f64, h1: f64, d0: f64, d1: f64| -> f64 {
            let s = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
            if s * d0 <= 0.0 {
                0.0
            } else if d0 * d1 <= 0.0 && s.abs() > 3.0 * d0.abs() {
                3.0 * d0
            } else {
                s
            }
        };
        d[0] = end(hs[0], hs[1], del[0], del[1]);
        d[n - 1] = end(hs[n - 2], hs[n - 3], del[n - 2], del[n - 3]);
        Self { x, y, d }
    }

    /// Value at `t`, `t` within [x0, x_last] (clamped).
    pub(super) fn eval(&self, t: f64) -> f64 {
        let n = self.x.len();
        let t = t.clamp(self.x[0], self.x[n - 1]);
        let k = match self.x.partition_point(|&xi| xi <= t) {
            0 => 0,
            p => (p - 1).min(n - 2),
        };
        let h = self.x[k + 1] - self.x[k];
        let s = (t - self.x[k]) / h;
        let s2 = s * s;
        let s3 = s2 * s;
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = s3 - 2.0 * s2 + s;
        let h01 = -2.0 * s3 + 3.0 * s2;
        let h11 = s3 - s2;
        h00 * self.y[k] + h10 * h * self.d[k] + h01 * self.y[k + 1] + h11 * h * self.d[k + 1]
    }
}

/// The straight line through two points.
#[derive(Debug, Clone, Copy)]
pub(super) struct Secant {
    pub x0: f64,
    pub y0: f64,
    pub slope: f64,
}

impl Secant {
    pub(super) fn new(x0: f64, y0: f64, x1: f64, y1: f64) -> Self {
        Self {
            x0,
            y0,
            slope: (y1 - y0) / (x1 - x0),
        }
    }

    pub(super) fn value(&self, x: f64) -> f64 {
        self.y0 + self.slope * (x - self.x0)
    }
}

pub(super) fn logit(e: f64) -> f64 {
    (e / (1.0 - e)).ln()
}

pub(super) fn inv_logit(x: f64) -> f64 {
    1.0 / (1.0 + (-x).exp())
}
