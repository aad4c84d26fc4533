//! The inverse equation of state p(rho) of the right-hand side, tabulated.
//!
//! The chamber states are masses, so every right-hand-side evaluation needs p = rho^-1(m / V)
//! for every chamber. [`Fluid::pressure_at_density`] inverts the mixture law of `fluid.rs`
//! by Newton's method (three to five iterations of a `powf` and two `exp` each); profiled on
//! the reference pump it was half of the whole integration time. Here the inverse is
//! tabulated once per fluid as a cubic Hermite interpolant, with the exact pressure and the
//! exact slope at every node (both from `fluid.rs`: the pressure by its Newton inversion,
//! the slope by the forward law): in u = ln rho where the released gas makes rho span
//! decades (slope dp/du = rho / (d rho / dp) = beta_eff), in rho itself above, where the
//! chambers of a running pump are (slope dp/d rho = 1 / (d rho / dp)). There locating the
//! interval needs no logarithm: `ln` was 7 % of the integration's instructions, called
//! once per chamber and right-hand side.
//!
//! Accuracy: the interpolant is checked against the Newton inverse at every interval
//! midpoint (where a cubic Hermite errs most). Where it agrees to [`RELATIVE_ACCURACY`] of
//! the pressure plus [`ABSOLUTE_ACCURACY`] (everywhere for the Table 4 fluid with 0.1 % to 5 %
//! air and without air at [`INTERVALS`]; below 1.7 bar with 1e-6 air), the table's value is the answer; in the other intervals (for a
//! fluid whose knee between the air-laden and the liquid range is sharper, p varies by
//! decades over a small change of density there) the interpolated value is only the start of Newton's method on
//! ln rho(p) = ln rho*, iterated to the same accuracy. Either way the result depends on rho
//! alone (bit-for-bit reproducible runs) and is within far less than the pressure error the
//! integrator allows (rtol x beta_eff); the mass balance does not depend on it at all (it
//! is a linear invariant of the mass equations). The interpolant is C1 in rho, and d rho /
//! dp comes from its slope (from the density law where Newton polished the value), so the
//! Jacobian is consistent with the residual.
//!
//! The table has two uniform segments: below the density at p_v + p_sat (1 + w) (gas
//! released, `fluid.rs`) a coarse one in u down to a gas pressure of
//! [`TABLE_MIN_GAS_PRESSURE`], above it the fine one in rho up to [`TABLE_MAX_PRESSURE`]
//! that the knee between the air-laden and the liquid range needs (rho grows by some
//! 30 % over it, so its spacing is within that of a grid uniform in u with as many
//! intervals). Outside the table (chambers that expand much faster than
//! they fill, trial Newton iterates with absurd densities) the Newton inversion of
//! `fluid.rs` is used; it gives a pressure above the vapour pressure for every density, so
//! nothing is clamped. Only a liquid with no gas at all has a floor, p_v, where it boils.

use crate::fluid::{DensityState, Fluid, RELEASE_ONSET_HALF_WIDTH};

/// Highest tabulated pressure \[Pa\].
pub const TABLE_MAX_PRESSURE: f64 = 1e9;
/// Lowest tabulated gas pressure p - p_v \[Pa\].
pub const TABLE_MIN_GAS_PRESSURE: f64 = 1e-2;
/// Required agreement with the exact inverse, relative to the pressure ...
pub const RELATIVE_ACCURACY: f64 = 1e-10;
/// ... plus this absolute part \[Pa\].
pub const ABSOLUTE_ACCURACY: f64 = 1e-6;
/// Required relative agreement of the slope d rho / dp (the Jacobian's).
pub const SLOPE_ACCURACY: f64 = 1e-7;
/// Intervals of the upper segment: enough for the Table 4 fluid with up to 5 % air to be
/// answered by the table everywhere (1 MB, built once per fluid and process, see
/// [`PressureTable::shared`]).
pub const INTERVALS: usize = 65536;
/// Intervals of the lower segment (released gas: p(u) is nearly exponential there, except
/// at the rounded onset of release, where Newton polishes a few intervals).
pub const LOW_INTERVALS: usize = 32768;

/// The parameters of `fluid`'s density law (what its table depends on), as bits.
pub(crate) fn density_law_key(fluid: &Fluid) -> [u64; 8] {
    [
        fluid.rho_0,
        fluid.beta_0,
        fluid.k_l,
        fluid.alpha_0,
        fluid.vapour_pressure,
        fluid.gas_mass_fraction,
        fluid.gas_saturation_pressure,
        fluid.temperature,
    ]
    .map(f64::to_bits)
}

/// p(c) on a uniform grid of the coordinate c with the slopes dp/dc; c = ln rho in the
/// released-gas segment (where rho spans decades), c = rho in the liquid-air one (where it
/// varies by a few per cent, and locating rho needs no logarithm).
#[derive(Debug, Clone)]
struct Segment {
    /// Whether c = ln rho (else c = rho).
    log: bool,
    c0: f64,
    dc: f64,
    inv_dc: f64,
    /// The last node's index, as a float (the upper bound of the located position).
    x_max: f64,
    /// (p, dp/dc * dc) at each node.
    nodes: Vec<[f64; 2]>,
    /// Whether the interpolant is accurate enough on each interval to be the answer.
    accurate: Vec<bool>,
}

/// The tabulated inverse: the released-gas segment below, the liquid-air segment above.
#[derive(Debug, Clone)]
pub struct PressureTable {
    low: Segment,
    high: Segment,
    /// A gas-free liquid's boiling point: below this density the pressure is p_v.
    boiling: Option<(f64, (f64, DensityState))>,
}

impl Segment {
    fn new(fluid: &Fluid, log: bool, grid: [f64; 2], intervals: usize) -> Self {
        let mut segment = Self::empty(log, grid, intervals);
        segment.nodes = (0..=intervals).map(|i| segment.node(fluid, i)).collect();
        segment.accurate = (0..intervals)
            .map(|i| segment.midpoint_error(fluid, i) <= 1.0)
            .collect();
        segment
    }

    /// The grid of `intervals` intervals from c0 in steps of dc (`grid`), without nodes.
    fn empty(log: bool, [c0, dc]: [f64; 2], intervals: usize) -> Self {
        Self {
            log,
            c0,
            dc,
            inv_dc: 1.0 / dc,
            x_max: intervals as f64,
            nodes: Vec::new(),
            accurate: vec![false; intervals],
        }
    }

    /// The density at coordinate `c`.
    fn density(&self, c: f64) -> f64 {
        if self.log {
            c.exp()
        } else {
            c
        }
    }

    /// d rho / dp from the slope dp/dc at density `rho`.
    #[inline(always)]
    fn drho_dp(&self, rho: f64, dpdc: f64) -> f64 {
        if self.log {
            rho / dpdc
        } else {
            1.0 / dpdc
        }
    }

    /// Node `i`: the exact pressure and slope dp/dc there (times dc, the Hermite form);
    /// dp/d ln rho = rho / (d rho / dp), dp/d rho = 1 / (d rho / dp).
    fn node(&self, fluid: &Fluid, i: usize) -> [f64; 2] {
        let rho = self.density(self.c0 + i as f64 * self.dc);
        let (p, _) = fluid.pressure_at_density(rho);
        let d = fluid.density(p);
        let dpdc = if self.log {
            d.rho / d.drho_dp
        } else {
            1.0 / d.drho_dp
        };
        [p, dpdc * self.dc]
    }

    /// Error of the interpolant on interval `i`, in units of the required accuracy: of the
    /// value at the midpoint (where a cubic Hermite errs most) and of the slope at
    /// t = 1/2 - 1/(2 sqrt 3) (where its derivative errs most; it is exact to leading order
    /// at the midpoint).
    fn midpoint_error(&self, fluid: &Fluid, i: usize) -> f64 {
        let error_at = |t: f64| {
            let c = self.c0 + (i as f64 + t) * self.dc;
            let rho = self.density(c);
            let (exact, state) = fluid.pressure_at_density(rho);
            let (p, dpdc, _) = self.lookup(c).expect("a point inside the table");
            let value = (p - exact).abs() / (RELATIVE_ACCURACY * exact + ABSOLUTE_ACCURACY);
            let slope = (state.drho_dp / self.drho_dp(rho, dpdc) - 1.0).abs() / SLOPE_ACCURACY;
            (value, slope)
        };
        let (value, _) = error_at(0.5);
        let (_, slope) = error_at(0.5 - 0.5 / 3f64.sqrt());
        value.max(slope)
    }

    /// (p, dp/dc, interval) at the coordinate c, None outside the segment. Inlined into
    /// [`PressureTable::pressure_at_density`]: as a call it returned its Option through
    /// memory.
    #[inline(always)]
    fn lookup(&self, c: f64) -> Option<(f64, f64, usize)> {
        let x = (c - self.c0) * self.inv_dc;
        let (i, t) = self.locate(x)?;
        let (p, dp) = hermite(self.nodes[i], self.nodes[i + 1], t);
        Some((p, dp * self.inv_dc, i))
    }

    /// The interval i and the position t in it of the grid position x (in intervals from
    /// c0), None outside the segment.
    #[inline(always)]
    fn locate(&self, x: f64) -> Option<(usize, f64)> {
        if !(x >= 0.0 && x <= self.x_max) {
            return None;
        }
        // x is in [0, x_max]: through i64 the conversions (both ways) are exact and cheaper
        // than those of usize, which x86-64 has no instruction for.
        let i = (x as i64 as usize).min(self.nodes.len() - 2);
        Some((i, x - i as i64 as f64))
    }

    /// The blend (1 - w) p_a + w p_b of this segment's table and `b`'s (on the same grid)
    /// at the grid position x: the interpolant of the blended nodes, located once; None
    /// outside the segment or on an interval either table does not answer.
    #[inline(always)]
    fn blend(&self, b: &Self, w: f64, x: f64) -> Option<(f64, f64)> {
        let (i, t) = self.locate(x)?;
        if !(self.accurate[i] && b.accurate[i]) {
            return None;
        }
        Some(blend_nodes(&self.nodes, &b.nodes, i, t, w))
    }
}

/// The interpolant on interval i, at t, of the nodes (1 - w) a + w b (p and dp/dx each).
#[inline(always)]
fn blend_nodes(a: &[[f64; 2]], b: &[[f64; 2]], i: usize, t: f64, w: f64) -> (f64, f64) {
    let mix = |k: usize| {
        let ([pa, ma], [pb, mb]) = (a[k], b[k]);
        [pa + w * (pb - pa), ma + w * (mb - ma)]
    };
    hermite(mix(i), mix(i + 1), t)
}

/// The cubic Hermite interpolant between nodes (p, dp/dx) at t in [0, 1] of the interval
/// (x in intervals): p and dp/dx.
#[inline(always)]
fn hermite([y0, m0]: [f64; 2], [y1, m1]: [f64; 2], t: f64) -> (f64, f64) {
    let t2 = t * t;
    let t3 = t2 * t;
    let p = (2.0 * t3 - 3.0 * t2 + 1.0) * y0
        + (t3 - 2.0 * t2 + t) * m0
        + (-2.0 * t3 + 3.0 * t2) * y1
        + (t3 - t2) * m1;
    let dp = (6.0 * t2 - 6.0 * t) * (y0 - y1)
        + (3.0 * t2 - 4.0 * t + 1.0) * m0
        + (3.0 * t2 - 2.0 * t) * m1;
    (p, dp)
}

/// Where the segments of a table lie: (c0, dc) of the lower in u = ln rho and of the upper
/// in rho. A fluid's own grid ([`Grid::of`]) is cheap to compute (a few evaluations of the
/// density law), so a table read back from the disk cache (`eos_cache`) is placed by the
/// same code that places a built one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Grid {
    low: [f64; 2],
    high: [f64; 2],
}

impl Grid {
    /// The grid of `fluid`'s own table: the lower segment from the gas pressure
    /// [`TABLE_MIN_GAS_PRESSURE`] (a gas-free liquid: from p_v) to the knee, the upper from
    /// the knee to [`TABLE_MAX_PRESSURE`].
    pub(crate) fn of(fluid: &Fluid) -> Self {
        let l = Layout::of(fluid);
        Self {
            low: [l.u_lo, (l.u_knee - l.u_lo) / LOW_INTERVALS as f64],
            high: [l.rho_knee, (l.rho_hi - l.rho_knee) / INTERVALS as f64],
        }
    }

    /// This grid with every density times `r`: the grid in reduced density rho / rho_0 of
    /// one fluid, laid on another whose rho_0 is r times as large (`eos_thermal`: the tables
    /// at the node temperatures share the start table's reduced grid, so one located
    /// interval serves both tables of a blend).
    pub(crate) fn scaled(&self, r: f64) -> Self {
        Self {
            low: [self.low[0] + r.ln(), self.low[1]],
            high: [self.high[0] * r, self.high[1] * r],
        }
    }

    /// The grid as bits (what a table on it depends on, besides the density law).
    pub(crate) fn key(&self) -> [u64; 4] {
        [self.low[0], self.low[1], self.high[0], self.high[1]].map(f64::to_bits)
    }
}

/// The bounds of a fluid's own table and a gas-free liquid's boiling point.
struct Layout {
    u_lo: f64,
    u_knee: f64,
    rho_knee: f64,
    rho_hi: f64,
    boiling: Option<(f64, (f64, DensityState))>,
}

impl Layout {
    fn of(fluid: &Fluid) -> Self {
        let p_v = fluid.vapour_pressure;
        // The segments meet where the gas is all dissolved (or at 100 Pa of gas pressure).
        let knee =
            p_v + (fluid.gas_saturation_pressure * (1.0 + RELEASE_ONSET_HALF_WIDTH)).max(100.0);
        let rho_knee = fluid.density(knee).rho;
        let rho_hi = fluid.density(TABLE_MAX_PRESSURE).rho;
        let (u_lo, boiling) = if fluid.is_gas_free() {
            let rho = fluid.density(p_v).rho;
            (rho.ln(), Some((rho.ln(), fluid.pressure_at_density(rho))))
        } else {
            (fluid.density(p_v + TABLE_MIN_GAS_PRESSURE).rho.ln(), None)
        };
        Self {
            u_lo,
            u_knee: rho_knee.ln(),
            rho_knee,
            rho_hi,
            boiling,
        }
    }
}

/// The computed content of a table, as the disk cache stores it: per segment (released
/// gas, then liquid-air) the nodes (p, dp/dc dc) and which intervals the interpolant
/// answers.
pub(crate) type TableContent = [(Vec<[f64; 2]>, Vec<bool>); 2];

impl PressureTable {
    /// Tabulate the inverse of `fluid`'s density law from the gas pressure
    /// [`TABLE_MIN_GAS_PRESSURE`] to [`TABLE_MAX_PRESSURE`].
    pub fn new(fluid: &Fluid) -> Self {
        Self::on_grid(fluid, Grid::of(fluid))
    }

    /// Tabulate the inverse of `fluid`'s density law on `grid` (its own, or another
    /// fluid's scaled by [`Grid::scaled`]).
    pub(crate) fn on_grid(fluid: &Fluid, grid: Grid) -> Self {
        Self {
            low: Segment::new(fluid, true, grid.low, LOW_INTERVALS),
            high: Segment::new(fluid, false, grid.high, INTERVALS),
            boiling: Self::boiling(fluid),
        }
    }

    /// A gas-free liquid's boiling point (ln rho and the state there), None for a fluid
    /// with gas.
    fn boiling(fluid: &Fluid) -> Option<(f64, (f64, DensityState))> {
        if fluid.is_gas_free() {
            Layout::of(fluid).boiling
        } else {
            None
        }
    }

    /// The grid of this table.
    pub(crate) fn grid(&self) -> Grid {
        Grid {
            low: [self.low.c0, self.low.dc],
            high: [self.high.c0, self.high.dc],
        }
    }

    /// The nodes and interval flags of both segments (what `eos_cache` stores).
    pub(crate) fn content(&self) -> TableContent {
        [&self.low, &self.high].map(|s| (s.nodes.clone(), s.accurate.clone()))
    }

    /// The table of `fluid` from stored content, or None when the content does not have
    /// the layout of this code's table for that fluid, or when a node differs from the
    /// density law: every 1024th node of each segment (and its last one) is recomputed
    /// and must agree bit for bit.
    pub(crate) fn from_content(fluid: &Fluid, grid: Grid, content: TableContent) -> Option<Self> {
        let [(low_nodes, low_flags), (high_nodes, high_flags)] = content;
        let segment = |log, grid, intervals: usize, nodes: Vec<[f64; 2]>, flags| {
            if nodes.len() != intervals + 1 {
                return None;
            }
            let segment = Segment {
                nodes,
                accurate: flags,
                ..Segment::empty(log, grid, intervals)
            };
            let checked = (0..=intervals).step_by(1024).chain([intervals]);
            for i in checked {
                if segment.nodes[i] != segment.node(fluid, i) {
                    return None;
                }
            }
            (segment.accurate.len() == intervals).then_some(segment)
        };
        Some(Self {
            low: segment(true, grid.low, LOW_INTERVALS, low_nodes, low_flags)?,
            high: segment(false, grid.high, INTERVALS, high_nodes, high_flags)?,
            boiling: Self::boiling(fluid),
        })
    }

    /// The blend (1 - w) p_a + w p_b of table a (`self`) and table b on the same grid of the
    /// upper segment, at the grid position x (in intervals from its c0): the interpolant of
    /// the blended nodes, located once. p and dp/dx; None outside that segment or on an
    /// interval either table does not answer (then blend the tables' full answers).
    #[inline(always)]
    pub(crate) fn blend_upper(&self, b: &Self, w: f64, x: f64) -> Option<(f64, f64)> {
        self.high.blend(&b.high, w, x)
    }

    /// The upper segments of this table and `b` (on the same grid), for
    /// [`UpperPair::blend`] over many densities: the loop's invariants (the node and flag
    /// slices, their lengths) taken out of it.
    #[inline]
    pub(crate) fn upper_pair<'a>(&'a self, b: &'a Self) -> UpperPair<'a> {
        let intervals = self.high.accurate.len();
        UpperPair {
            a: &self.high.nodes[..=intervals],
            b: &b.high.nodes[..=intervals],
            a_ok: &self.high.accurate[..intervals],
            b_ok: &b.high.accurate[..intervals],
            x_max: self.high.x_max,
        }
    }

    /// [`PressureTable::blend_upper`] on the lower (released-gas) segment, whose grid is in
    /// u = ln rho: p and dp/dx at the grid position x; None outside that segment, on an
    /// interval either table does not answer, or for a gas-free liquid (below its boiling
    /// point the pressure is p_v, not the interpolant).
    #[inline]
    pub(crate) fn blend_lower(&self, b: &Self, w: f64, x: f64) -> Option<(f64, f64)> {
        if self.boiling.is_some() || b.boiling.is_some() {
            return None;
        }
        self.low.blend(&b.low, w, x)
    }

    /// The upper segment's c0 and 1 / dc (a blend's grid position is (rho - c0) / dc).
    pub(crate) fn upper_grid(&self) -> (f64, f64) {
        (self.high.c0, self.high.inv_dc)
    }

    /// The lower segment's c0 and 1 / dc (a blend's grid position there is
    /// (ln rho - c0) / dc).
    pub(crate) fn lower_grid(&self) -> (f64, f64) {
        (self.low.c0, self.low.inv_dc)
    }

    /// Share of the intervals of the upper (liquid-air) segment on which the interpolant
    /// is the answer.
    pub fn accurate_share(&self) -> f64 {
        share(&self.high.accurate)
    }

    /// Share of the intervals of the lower (released-gas) segment answered by the table.
    pub fn accurate_share_released(&self) -> f64 {
        share(&self.low.accurate)
    }

    /// The lowest pressure above which every interval of the upper segment is answered by
    /// the table \[Pa\].
    pub fn accurate_above(&self) -> f64 {
        let h = &self.high;
        match h.accurate.iter().rposition(|a| !a) {
            None => h.nodes[0][0],
            Some(i) => h.nodes[(i + 1).min(h.nodes.len() - 1)][0],
        }
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.low.nodes.len() + self.high.nodes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The pressure at density `rho` and the density state there, as
    /// [`Fluid::pressure_at_density`] (to the table's accuracy).
    ///
    /// The common case (a density inside the table, on an interval the interpolant answers)
    /// here, small enough to be inlined into the loop over the chambers; everything else in
    /// the private `PressureTable::pressure_beyond_interpolant`, which gives the same answer
    /// in the common case too.
    #[inline(always)]
    pub fn pressure_at_density(&self, fluid: &Fluid, rho: f64) -> (f64, DensityState) {
        // The liquid-air segment (nearly every chamber of a running pump) is located by rho
        // itself: no logarithm; above the gas-free boiling point.
        if rho >= self.high.c0 {
            if let Some((p, dpdrho, i)) = self.high.lookup(rho) {
                if self.high.accurate[i] && dpdrho > 0.0 {
                    return (
                        p,
                        DensityState {
                            rho,
                            drho_dp: 1.0 / dpdrho,
                        },
                    );
                }
            }
        }
        self.pressure_beyond_interpolant(fluid, rho)
    }

    /// [`PressureTable::pressure_at_density`] in every case: a boiling liquid, the
    /// intervals that Newton's method polishes, densities outside the table.
    #[cold]
    #[inline(never)]
    fn pressure_beyond_interpolant(&self, fluid: &Fluid, rho: f64) -> (f64, DensityState) {
        if rho > 0.0 {
            let u = rho.ln();
            if let Some((u_boil, state)) = self.boiling {
                if u < u_boil {
                    return (state.0, DensityState { rho, ..state.1 });
                }
            }
            let (segment, c) = if rho >= self.high.c0 {
                (&self.high, rho)
            } else {
                (&self.low, u)
            };
            if let Some((p, dpdc, i)) = segment.lookup(c) {
                if segment.accurate[i] && dpdc > 0.0 {
                    return (
                        p,
                        DensityState {
                            rho,
                            drho_dp: segment.drho_dp(rho, dpdc),
                        },
                    );
                }
                if let Some(polished) = Self::newton(fluid, u, p) {
                    return polished;
                }
            }
        }
        fluid.pressure_at_density(rho)
    }

    /// One step of Newton's method on ln rho(p) = u from the interpolated p (more if that
    /// step is unexpectedly large); None if it fails (then the caller falls back on
    /// `fluid.rs`). Where the table is not accurate enough by itself its midpoint error is
    /// still below 1e-6 of p, so one step leaves an error of order 1e-12:
    /// Newton converges quadratically.
    fn newton(fluid: &Fluid, u: f64, mut p: f64) -> Option<(f64, DensityState)> {
        for _ in 0..8 {
            let d = fluid.density(p);
            // d ln rho / dp = rho' / rho
            let step = (d.rho.ln() - u) * d.rho / d.drho_dp;
            let next = p - step;
            if !(next.is_finite() && next > fluid.vapour_pressure) {
                return None;
            }
            p = next;
            if step.abs() <= 1e-6 * p {
                // The slope at the answer (it varies fast where the table is not enough).
                return Some((
                    p,
                    DensityState {
                        rho: u.exp(),
                        drho_dp: fluid.density(p).drho_dp,
                    },
                ));
            }
        }
        None
    }
}

/// See [`PressureTable::upper_pair`].
pub(crate) struct UpperPair<'a> {
    a: &'a [[f64; 2]],
    b: &'a [[f64; 2]],
    a_ok: &'a [bool],
    b_ok: &'a [bool],
    x_max: f64,
}

impl UpperPair<'_> {
    /// [`PressureTable::blend_upper`] (the same operations, so the same bits).
    #[inline(always)]
    pub(crate) fn blend(&self, w: f64, x: f64) -> Option<(f64, f64)> {
        if !(x >= 0.0 && x <= self.x_max) {
            return None;
        }
        let i = (x as i64 as usize).min(self.a_ok.len() - 1);
        let t = x - i as i64 as f64;
        if !(self.a_ok[i] && self.b_ok[i]) {
            return None;
        }
        Some(blend_nodes(self.a, self.b, i, t, w))
    }
}

fn share(accurate: &[bool]) -> f64 {
    accurate.iter().filter(|&&a| a).count() as f64 / accurate.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config;

    #[test]
    fn table_agrees_with_the_newton_inverse() {
        for (alpha, gas) in [
            (1e-3, 2.94e-5),
            (1e-6, 2.94e-5),
            (0.0, 2.94e-5),
            (0.05, 2.94e-5),
            (1e-3, 0.0),
        ] {
            let fluid = Fluid::from_config(&config::Fluid {
                air_volume_fraction: alpha,
                dissolved_gas_mass_fraction: gas,
                ..Default::default()
            });
            let table = PressureTable::new(&fluid);
            eprintln!(
                "alpha {alpha} gas {gas}: {:.1} % of the liquid-air intervals answered by the table, \
                 all above {:.3e} Pa; {:.1} % of the released-gas intervals",
                100.0 * table.accurate_share(),
                table.accurate_above(),
                100.0 * table.accurate_share_released()
            );
            // Between the samples too, in both kinds of interval, from 0.1 Pa of gas pressure;
            // the worst error printed in units of the required accuracy, and of the slope.
            let lo = fluid.vapour_pressure + 0.1;
            let (mut worst, mut worst_slope) = (0.0f64, 0.0f64);
            for k in 0..19997 {
                let p = lo * (TABLE_MAX_PRESSURE / lo).powf((k as f64 + 0.37) / 19997.0);
                let rho = fluid.density(p).rho;
                let (back, d) = table.pressure_at_density(&fluid, rho);
                let (exact, e) = fluid.pressure_at_density(rho);
                let error = (back - exact).abs() / (RELATIVE_ACCURACY * exact + ABSOLUTE_ACCURACY);
                assert!(error <= 2.0, "alpha {alpha} p {p}: {back} vs {exact}");
                worst = worst.max(error);
                worst_slope = worst_slope.max((d.drho_dp / e.drho_dp - 1.0).abs());
            }
            eprintln!(
                "alpha {alpha} gas {gas}: worst pressure error {worst:.3} of the required \
                 accuracy, worst slope error {worst_slope:.2e}"
            );
            assert!(worst_slope < 10.0 * SLOPE_ACCURACY);
            for p in [
                0.5, 150.0, 5e3, 2.45e4, 2.5e4, 2.55e4, 9e4, 1.12e5, 1e6, 2e7, 4.7e7, 5e8,
            ] {
                let rho = fluid.density(p).rho;
                let (back, d) = table.pressure_at_density(&fluid, rho);
                let exact = fluid.pressure_at_density(rho);
                assert!(
                    (back - exact.0).abs() <= RELATIVE_ACCURACY * p + ABSOLUTE_ACCURACY,
                    "alpha {alpha} p {p}: {back} vs {}",
                    exact.0
                );
                assert!(
                    (d.drho_dp / exact.1.drho_dp - 1.0).abs() < 1e-6,
                    "alpha {alpha} p {p}: {:e} vs {:e}",
                    d.drho_dp,
                    exact.1.drho_dp
                );
            }
            // Below the table: the exact inverse, above the vapour pressure.
            let thin = 0.5
                * fluid
                    .density(fluid.vapour_pressure + TABLE_MIN_GAS_PRESSURE)
                    .rho;
            let (pf, _) = table.pressure_at_density(&fluid, thin);
            assert_eq!(pf, fluid.pressure_at_density(thin).0);
            assert!(pf > fluid.vapour_pressure);
            // Above the table: the exact inverse.
            let huge = fluid.density(3e9).rho;
            assert_eq!(
                table.pressure_at_density(&fluid, huge).0,
                fluid.pressure_at_density(huge).0
            );
        }
    }

    #[test]
    fn a_gas_free_liquid_boils_at_the_vapour_pressure() {
        let fluid = Fluid::from_config(&config::Fluid {
            air_volume_fraction: 0.0,
            dissolved_gas_mass_fraction: 0.0,
            ..Default::default()
        });
        let table = PressureTable::new(&fluid);
        let rho_v = fluid.density(fluid.vapour_pressure).rho;
        let (p, d) = table.pressure_at_density(&fluid, 0.99 * rho_v);
        assert_eq!(p, fluid.vapour_pressure);
        assert!((d.rho / (0.99 * rho_v) - 1.0).abs() < 1e-15);
        let (p, _) = table.pressure_at_density(&fluid, rho_v * (1.0 + 1e-9));
        assert!(p > fluid.vapour_pressure);
    }
}
