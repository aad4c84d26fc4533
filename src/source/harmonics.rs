//! Harmonic series at one shaft angle, several at once: for complex coefficient rows
//! c_{k,j}, k = 1..K, S_j(x) = sum_k Re(c_{k,j} e^{j k x}) for j = 1..[`SERIES`].
//!
//! e^{j x} is the caller's (the sine and cosine of the angle, exact to rounding at every
//! call: nothing is carried from one call to the next, so nothing drifts over a run); its
//! powers are products in two interleaved chains, e^{j(k+2)x} = e^{j k x} e^{j 2 x}, half
//! the dependency chain of one, with an error growing like k ulp (no cosine per harmonic).
//! Each sum is two, of Re(c) cos(k x) and of Im(c) sin(k x), subtracted at the end: the
//! two lanes of one vector operation per series and harmonic (SSE2).

/// Series evaluated together.
pub const SERIES: usize = 5;

/// One harmonic's coefficients: (re, im) of each series.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Row(pub [[f64; 2]; SERIES]);

impl Row {
    /// Series `j` of the row is the complex `c`.
    pub fn set(&mut self, j: usize, c: [f64; 2]) {
        self.0[j] = c;
    }
}

fn cmul(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] * b[0] - a[1] * b[1], a[0] * b[1] + a[1] * b[0]]
}

/// (re c E_re, im c E_im) added per series: one two-lane multiply and add each.
#[inline(always)]
fn accumulate(acc: &mut [[f64; 2]; SERIES], row: &Row, e: [f64; 2]) {
    for (a, c) in acc.iter_mut().zip(&row.0) {
        a[0] += c[0] * e[0];
        a[1] += c[1] * e[1];
    }
}

/// Per series, the sums of re c_k cos(k x) and of im c_k sin(k x). Kept out of line: with
/// the differences below in the same function the compiler regroups the lanes (the real
/// parts of neighbouring series together), which costs a third more instructions.
#[inline(never)]
fn halves(rows: &[Row], e: [f64; 2]) -> [[f64; 2]; SERIES] {
    let e2 = cmul(e, e);
    let (mut odd, mut even) = (e, e2);
    let mut acc = [[0.0; 2]; SERIES];
    let mut pairs = rows.chunks_exact(2);
    for pair in &mut pairs {
        accumulate(&mut acc, &pair[0], odd);
        accumulate(&mut acc, &pair[1], even);
        odd = cmul(odd, e2);
        even = cmul(even, e2);
    }
    if let [last] = pairs.remainder() {
        accumulate(&mut acc, last, odd);
    }
    acc
}

/// The sums of the series of `rows` (row k-1 holds harmonic k) at the angle whose
/// e^{j x} = `e` = (cos x, sin x).
#[inline]
pub fn sums(rows: &[Row], e: [f64; 2]) -> [f64; SERIES] {
    halves(rows, e).map(|[re, im]| re - im)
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
                        .map(|j| r.0[j][0].hypot(r.0[j][1]))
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
                        .map(|(r, c)| r.0[j][0] * c[0] - r.0[j][1] * c[1])
                        .sum();
                    worst = worst.max((g - direct).abs() / amplitude);
                }
            }
            eprintln!("K = {k_max}: largest error {worst:.2e} of the amplitude sum");
            assert!(worst < 1e-13, "K = {k_max}: {worst:e}");
        }
    }
}
