//! Harmonic series at one shaft angle, several at once: for complex coefficient rows
//! c_{k,j}, k = 1..K, S_j(x) = sum_k Re(c_{k,j} e^{j k x}) for j = 1..[`SERIES`].
//!
//! e^{j x} is the caller's; its powers are products in two interleaved chains,
//! e^{j(k+2)x} = e^{j k x} e^{j 2 x}, half the dependency chain of one, with an error growing
//! like k ulp (no cosine per harmonic). Each sum is two, of Re(c) cos(k x) and of Im(c)
//! sin(k x), subtracted at the end. A row holds the (re, im) pairs of the series side by
//! side, aligned, three four-lane vectors, so that the accumulation is one
//! vector multiply-add per two series and harmonic where the processor has AVX2 and FMA
//! ([`Kernel`], chosen once at run time: the library is built for the baseline x86-64),
//! and one two-lane multiply and add per series otherwise (SSE2, or any other target).

/// Series evaluated together.
pub const SERIES: usize = 6;

/// Lanes of a row: (re, im) of each series, a whole number of four-lane vectors.
const LANES: usize = 2 * SERIES;
const _: () = assert!(LANES.is_multiple_of(4));

/// One harmonic's coefficients: (re, im) of each series.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(C, align(32))]
pub struct Row([f64; LANES]);

impl Row {
    /// Series `j` of the row is the complex `c`.
    pub fn set(&mut self, j: usize, c: [f64; 2]) {
        self.0[2 * j] = c[0];
        self.0[2 * j + 1] = c[1];
    }

    /// The complex coefficient of series `j`.
    pub fn get(&self, j: usize) -> [f64; 2] {
        [self.0[2 * j], self.0[2 * j + 1]]
    }
}

/// How the sums are computed on this processor: with AVX2 and FMA (x86-64 only, detected
/// at run time) or portably. Both agree with the direct formula to rounding; they differ
/// from each other in the last bits (a fused multiply-add rounds once), so one instance
/// keeps the kernel it was made with and a run replays bit for bit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Kernel {
    /// True only when the processor was found to have AVX2 and FMA (see [`Kernel::detect`]).
    fma: bool,
}

/// A way of computing the sums ([`Portable`] or [`Fused`]).
pub trait Sums: Copy {
    /// The sums of the series of `rows` (row k-1 holds harmonic k) at the angle whose
    /// e^{j x} = `e` = (cos x, sin x).
    fn sums(self, rows: &[Row], e: [f64; 2]) -> [f64; SERIES];

    /// a b, complex.
    fn cmul(self, a: [f64; 2], b: [f64; 2]) -> [f64; 2];
}

/// Two-lane multiplies and adds (SSE2 on x86-64, any target).
#[derive(Debug, Clone, Copy)]
pub struct Portable;

/// Four-lane fused multiply-adds (AVX2 and FMA). A token: one exists only inside
/// [`Kernel::run`] of a kernel that found the features on this processor (the field is
/// private), so holding one proves that they can be used.
#[derive(Debug, Clone, Copy)]
pub struct Fused(());

impl Sums for Portable {
    #[inline(always)]
    fn sums(self, rows: &[Row], e: [f64; 2]) -> [f64; SERIES] {
        let acc = halves(rows, e);
        std::array::from_fn(|j| acc[2 * j] - acc[2 * j + 1])
    }

    #[inline(always)]
    fn cmul(self, a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
        cmul(a, b)
    }
}

impl Sums for Fused {
    #[inline(always)]
    fn sums(self, rows: &[Row], e: [f64; 2]) -> [f64; SERIES] {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `self` exists, so this processor has AVX2 and FMA (see [`Fused`]).
        #[allow(unsafe_code)]
        let acc = unsafe { halves_fma(rows, e) };
        #[cfg(not(target_arch = "x86_64"))]
        let acc = halves_fused(rows, e);
        std::array::from_fn(|j| acc[2 * j] - acc[2 * j + 1])
    }

    #[inline(always)]
    fn cmul(self, a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
        cmul_fused(a, b)
    }
}

/// Work generic in the way the sums are computed, for [`Kernel::run`].
pub trait WithSums {
    type Output;
    /// Mark it `#[inline(always)]`: it is then compiled into [`Kernel::run`]'s AVX2 and
    /// FMA copy, all of it in three-operand vector instructions.
    fn call<S: Sums>(self, sums: S) -> Self::Output;
}

impl Kernel {
    /// The fastest kernel this processor runs.
    pub fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        let fma = std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma");
        #[cfg(not(target_arch = "x86_64"))]
        let fma = false;
        Self { fma }
    }

    /// The portable kernel (two-lane vectors, separate multiply and add).
    pub fn portable() -> Self {
        Self { fma: false }
    }

    /// Whether this is the AVX2 and FMA kernel.
    pub fn is_fma(self) -> bool {
        self.fma
    }

    /// `work` with this kernel's sums: with [`Fused`] in a copy of it compiled for AVX2 and
    /// FMA, or with [`Portable`].
    #[inline(always)]
    pub fn run<W: WithSums>(self, work: W) -> W::Output {
        #[cfg(target_arch = "x86_64")]
        if self.fma {
            // SAFETY: `fma` is true only when `detect` found AVX2 and FMA on this processor,
            // the features `run_fused` is compiled for; the field is private, so no other
            // code can make such a kernel.
            #[allow(unsafe_code)]
            return unsafe { run_fused(work) };
        }
        run_portable(work)
    }

    /// The sums of the series of `rows` at e^{j x} = `e`, with this kernel.
    pub fn sums(self, rows: &[Row], e: [f64; 2]) -> [f64; SERIES] {
        struct Once<'a>(&'a [Row], [f64; 2]);
        impl WithSums for Once<'_> {
            type Output = [f64; SERIES];
            #[inline(always)]
            fn call<S: Sums>(self, sums: S) -> [f64; SERIES] {
                sums.sums(self.0, self.1)
            }
        }
        self.run(Once(rows, e))
    }
}

/// [`WithSums::call`] with [`Portable`], out of line as its fused twin is.
#[inline(never)]
fn run_portable<W: WithSums>(work: W) -> W::Output {
    work.call(Portable)
}

/// [`WithSums::call`] with [`Fused`], compiled for AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn run_fused<W: WithSums>(work: W) -> W::Output {
    work.call(Fused(()))
}

fn cmul(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] * b[0] - a[1] * b[1], a[0] * b[1] + a[1] * b[0]]
}

/// (re c E_re, im c E_im) added per series: one two-lane multiply and add each.
#[inline(always)]
fn accumulate(acc: &mut [f64; LANES], row: &Row, e: [f64; 2]) {
    for (a, c) in acc
        .chunks_exact_mut(2)
        .zip(row.0.chunks_exact(2))
        .take(SERIES)
    {
        a[0] += c[0] * e[0];
        a[1] += c[1] * e[1];
    }
}

/// Per series, the sums of re c_k cos(k x) and of im c_k sin(k x), in the lanes of a row.
/// Kept out of line: with the differences of [`Kernel::sums`] in the same function the
/// compiler regroups the lanes (the real parts of neighbouring series together), which
/// costs a third more instructions.
#[inline(never)]
fn halves(rows: &[Row], e: [f64; 2]) -> [f64; LANES] {
    let e2 = cmul(e, e);
    let (mut odd, mut even) = (e, e2);
    let mut acc = [0.0; LANES];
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

/// a b with one rounding less per part (fused multiply-add).
#[inline(always)]
fn cmul_fused(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [
        a[0].mul_add(b[0], -(a[1] * b[1])),
        a[0].mul_add(b[1], a[1] * b[0]),
    ]
}

/// a b for a = (re, im, re, im) of one complex number in four lanes, b = (re, re, re, re)
/// and s = (-im, im, -im, im) of the other: one swap, one multiply, one fused add.
#[inline(always)]
fn cmul_lanes(a: [f64; 4], b: [f64; 4], s: [f64; 4]) -> [f64; 4] {
    let swapped = [a[1], a[0], a[3], a[2]];
    std::array::from_fn(|l| a[l].mul_add(b[l], swapped[l] * s[l]))
}

/// The lanes of a row times (cos, sin, cos, sin), added with fused multiply-adds: three
/// four-lane operations per row.
#[inline(always)]
fn accumulate_fused(acc: &mut [f64; LANES], row: &Row, e: [f64; 4]) {
    for (a, c) in acc.chunks_exact_mut(4).zip(row.0.chunks_exact(4)) {
        for l in 0..4 {
            a[l] = c[l].mul_add(e[l], a[l]);
        }
    }
}

/// [`halves_fused`] compiled for AVX2 and FMA, out of line for the reason [`halves`] is.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline(never)]
fn halves_fma(rows: &[Row], e: [f64; 2]) -> [f64; LANES] {
    halves_fused(rows, e)
}

/// [`halves`] in four-lane vectors with fused multiply-adds: the powers held in both
/// pairs of lanes, so that a row is three multiply-adds and a power three operations.
#[inline(always)]
fn halves_fused(rows: &[Row], e: [f64; 2]) -> [f64; LANES] {
    let e2 = cmul_fused(e, e);
    let (b, s) = ([e2[0]; 4], [-e2[1], e2[1], -e2[1], e2[1]]);
    let (mut odd, mut even) = ([e[0], e[1], e[0], e[1]], [e2[0], e2[1], e2[0], e2[1]]);
    let mut acc = [0.0; LANES];
    let mut pairs = rows.chunks_exact(2);
    for pair in &mut pairs {
        accumulate_fused(&mut acc, &pair[0], odd);
        accumulate_fused(&mut acc, &pair[1], even);
        odd = cmul_lanes(odd, b, s);
        even = cmul_lanes(even, b, s);
    }
    if let [last] = pairs.remainder() {
        accumulate_fused(&mut acc, last, odd);
    }
    acc
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against the direct formula sum_k (re c cos(k x) - im c sin(k x)), one cosine and
    /// one sine per harmonic, over a million angles x = z n dphi, z = 12, dphi = 2^-6 rad
    /// (a 1e-4 s step at 1490 rev/min) up to 1.9e5 rad (30 000 periods of the
    /// fundamental): chosen so that k x is exact in floating point and the direct formula
    /// is a reference to rounding. K = 1, 2, 7, 12, both kernels (the fused one where the
    /// processor has it); the error is below 1e-13 of the sum of the amplitudes at every
    /// angle (it does not grow with the angle: nothing is carried from one angle to the
    /// next).
    #[test]
    fn sums_match_the_direct_formula_over_many_revolutions() {
        let mut kernels = vec![Kernel::portable()];
        if Kernel::detect().is_fma() {
            kernels.push(Kernel::detect());
        } else {
            eprintln!("this processor has no AVX2 and FMA: the portable kernel only");
        }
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
                        .map(|j| r.get(j)[0].hypot(r.get(j)[1]))
                        .fold(0.0, f64::max)
                })
                .sum();
            let mut worst = vec![0.0f64; kernels.len()];
            let mut cs = vec![[0.0; 2]; k_max];
            for n in 0..1_000_000u64 {
                let x = (12 * n) as f64 * 2f64.powi(-6);
                for (k, c) in cs.iter_mut().enumerate() {
                    let (s, co) = ((k + 1) as f64 * x).sin_cos();
                    *c = [co, s];
                }
                for (kernel, worst) in kernels.iter().zip(worst.iter_mut()) {
                    let got = kernel.sums(&rows, cs[0]);
                    for (j, g) in got.iter().enumerate() {
                        let direct: f64 = rows
                            .iter()
                            .zip(&cs)
                            .map(|(r, c)| r.get(j)[0] * c[0] - r.get(j)[1] * c[1])
                            .sum();
                        *worst = worst.max((g - direct).abs() / amplitude);
                    }
                }
            }
            for (kernel, worst) in kernels.iter().zip(&worst) {
                eprintln!(
                    "K = {k_max}, fused {}: largest error {worst:.2e} of the amplitude sum",
                    kernel.is_fma()
                );
                assert!(*worst < 1e-13, "K = {k_max}: {worst:e}");
            }
        }
    }
}
