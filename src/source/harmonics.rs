//! Harmonic series at one shaft angle, several at once: for complex coefficient rows
//! c_{k,j}, k = 1..K, S_j(x) = sum_k Re(c_{k,j} e^{j k x}) for j = 1..[`SERIES`].
//!
//! e^{j x} is the caller's (the sine and cosine of the angle, exact to rounding at every
//! call: nothing is carried from one call to the next, so nothing drifts over a run); its
//! powers are products in two interleaved chains, e^{j(k+2)x} = e^{j k x} e^{j 2 x}, half
//! the dependency chain of one, with an error growing like k ulp (no cosine per harmonic).
//! Each sum is two: of Re(c) cos(k x) and of Im(c) sin(k x), subtracted at the end.

/// Series evaluated together.
pub const SERIES: usize = 6;

/// One harmonic's coefficients: the real and the imaginary parts of each series apart (so
/// that the sums vectorise as two lanes of the same operation on neighbouring series).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(C, align(16))]
pub struct Row {
    pub re: [f64; SERIES],
    pub im: [f64; SERIES],
}

impl Row {
    /// Series `j` of the row is the complex `c`.
    pub fn set(&mut self, j: usize, c: [f64; 2]) {
        self.re[j] = c[0];
        self.im[j] = c[1];
    }
}

fn cmul(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] * b[0] - a[1] * b[1], a[0] * b[1] + a[1] * b[0]]
}

/// re += Re(c) E_re, im += Im(c) E_im per series: Re(c E) is re - im at the end.
#[inline(always)]
fn accumulate(re: &mut [f64; SERIES], im: &mut [f64; SERIES], row: &Row, e: [f64; 2]) {
    for j in 0..SERIES {
        re[j] += row.re[j] * e[0];
        im[j] += row.im[j] * e[1];
    }
}

/// The sums of the series of `rows` (row k-1 holds harmonic k) at the angle whose
/// e^{j x} = `e` = (cos x, sin x).
pub fn sums(rows: &[Row], e: [f64; 2]) -> [f64; SERIES] {
    let e2 = cmul(e, e);
    let (mut odd, mut even) = (e, e2);
    let (mut re, mut im) = ([0.0; SERIES], [0.0; SERIES]);
    let mut pairs = rows.chunks_exact(2);
    for pair in &mut pairs {
        accumulate(&mut re, &mut im, &pair[0], odd);
        accumulate(&mut re, &mut im, &pair[1], even);
        odd = cmul(odd, e2);
        even = cmul(even, e2);
    }
    if let [last] = pairs.remainder() {
        accumulate(&mut re, &mut im, last, odd);
    }
    let mut out = [0.0; SERIES];
    for (j, o) in out.iter_mut().enumerate() {
        *o = re[j] - im[j];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against the direct formula sum_k (re c cos(k x) - im c sin(k x)), one cosine and
    /// one sine per harmonic, over a million angles x = z n dphi, z = 12, dphi = 2^-6 rad
    /// (a 1e-4 s step at 1490 rev/min) up to 1.9e5 rad (30 000 periods of the
    /// fundamental): chosen so that k x is exact in floating point and the direct formula
    /// is a reference to rounding. K = 1, 2, 7, 12; the error is below 1e-13 of the sum of
    /// the amplitudes at every angle (it does not grow with the angle: nothing is carried
    /// from one angle to the next).
    #[test]
    fn sums_match_the_direct_formula_over_many_revolutions() {
        for k_max in [1usize, 2, 7, 12] {
            let rows: Vec<Row> = (0..k_max)
                .map(|k| {
                    let mut r = Row::default();
                    for j in 0..SERIES {
                        // Amplitudes falling with k, phases spread over the circle.
                        let c = |i: usize| (1.7 * (k * 2 * SERIES + i) as f64).sin();
                        r.set(
                            j,
                            [c(2 * j) / (1.0 + k as f64), c(2 * j + 1) / (1.0 + k as f64)],
                        );
                    }
                    r
                })
                .collect();
            let amplitude: f64 = rows
                .iter()
                .map(|r| {
                    (0..SERIES)
                        .map(|j| r.re[j].hypot(r.im[j]))
                        .fold(0.0, f64::max)
                })
                .sum();
            let mut worst: f64 = 0.0;
            let mut cs = vec![[0.0; 2]; k_max];
            for n in 0..1_000_000u64 {
                let x = (12 * n) as f64 * 2f64.powi(-6);
                for (k, c) in cs.iter_mut().enumerate() {
                    let (s, co) = ((k + 1) as f64 * x).sin_cos();
                    *c = [co, s];
                }
                let got = sums(&rows, cs[0]);
                for (j, g) in got.iter().enumerate() {
                    let direct: f64 = rows
                        .iter()
                        .zip(&cs)
                        .map(|(r, c)| r.re[j] * c[0] - r.im[j] * c[1])
                        .sum();
                    worst = worst.max((g - direct).abs() / amplitude);
                }
            }
            eprintln!("K = {k_max}: largest error {worst:.2e} of the amplitude sum");
            assert!(worst < 1e-13, "K = {k_max}: {worst:e}");
        }
    }
}
