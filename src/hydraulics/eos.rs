//! The inverse equation of state p(rho) of the right-hand side, tabulated.
//!
//! The chamber states are masses, so every right-hand-side evaluation needs p = rho^-1(m / V)
//! for every chamber. [`Fluid::pressure_at_density`] inverts the mixture law of `fluid.rs`
//! by Newton's method (three to five iterations of a `powf` and two `exp` each); profiled on
//! the reference pump it was half of the whole integration time. Here the inverse is
//! tabulated once per fluid as a cubic Hermite interpolant in u = ln rho, with the exact
//! pressure and the exact slope dp/du = rho / (d rho / dp) = beta_eff at every node (both
//! from `fluid.rs`: the pressure by its Newton inversion, the slope by the forward law).
//!
//! Accuracy: the interpolant is checked against the Newton inverse at every interval
//! midpoint (where a cubic Hermite errs most). Where it agrees to [`RELATIVE_ACCURACY`] of
//! the pressure plus [`ABSOLUTE_ACCURACY`] (everywhere for the Table 4 fluid with 0.1 % to 5 %
//! air and without air at [`INTERVALS`]; below 1.5 bar with 1e-6 air), the table's value is the answer; in the other intervals (for a
//! fluid whose knee between the air-laden and the liquid range is sharper, p varies by
//! decades over a small change of density there) the interpolated value is only the start of Newton's method on
//! ln rho(p) = ln rho*, iterated to the same accuracy. Either way the result depends on rho
//! alone (bit-for-bit reproducible runs) and is within far less than the pressure error the
//! integrator allows (rtol x beta_eff); the mass balance does not depend on it at all (it
//! is a linear invariant of the mass equations). The interpolant is C1 in rho, and d rho /
//! dp comes from its slope (from the density law where Newton polished the value), so the
//! Jacobian is consistent with the residual.
//!
//! Below the floor density (the density at [`P_FLOOR`], where `fluid.rs` stops the air
//! law) the pressure is the floor and the density state the floor's, as the Newton
//! inversion of `fluid.rs` returns there (after fifty clamped iterations: chambers of the
//! mesh that expand faster than they fill sit there). Above the tabulated range (trial
//! Newton iterates with absurd densities) the Newton inversion of `fluid.rs` is used.

use crate::fluid::{DensityState, Fluid, P_FLOOR};
use std::sync::{Arc, Mutex};

/// Highest tabulated pressure [Pa].
pub const TABLE_MAX_PRESSURE: f64 = 1e9;
/// Required agreement with the exact inverse, relative to the pressure ...
pub const RELATIVE_ACCURACY: f64 = 1e-10;
/// ... plus this absolute part [Pa].
pub const ABSOLUTE_ACCURACY: f64 = 1e-6;
/// Intervals of the table: enough for the Table 4 fluid with up to 5 % air to be answered
/// by the table everywhere (1 MB, built once per fluid and process, see
/// [`PressureTable::shared`]).
pub const INTERVALS: usize = 65536;

/// p(u), u = ln rho, on a uniform grid of u with the slopes dp/du.
#[derive(Debug, Clone)]
pub struct PressureTable {
    u0: f64,
    du: f64,
    inv_du: f64,
    /// (p, dp/du * du) at each node.
    nodes: Vec<[f64; 2]>,
    /// Whether the interpolant is accurate enough on each interval to be the answer.
    accurate: Vec<bool>,
    /// The floor pressure and the density state there.
    floor: (f64, DensityState),
}

impl PressureTable {
    /// Tabulate the inverse of `fluid`'s density law from the floor pressure to
    /// [`TABLE_MAX_PRESSURE`] on [`INTERVALS`] intervals of ln rho.
    pub fn new(fluid: &Fluid) -> Self {
        let u_lo = fluid.density(P_FLOOR).rho.ln();
        let u_hi = fluid.density(TABLE_MAX_PRESSURE).rho.ln();
        let mut table = Self::with_intervals(fluid, u_lo, u_hi, INTERVALS);
        table.accurate = (0..INTERVALS)
            .map(|i| table.midpoint_error(fluid, i) <= 1.0)
            .collect();
        table
    }

    fn with_intervals(fluid: &Fluid, u_lo: f64, u_hi: f64, intervals: usize) -> Self {
        let du = (u_hi - u_lo) / intervals as f64;
        let nodes = (0..=intervals)
            .map(|i| {
                let rho = (u_lo + i as f64 * du).exp();
                let (p, _) = fluid.pressure_at_density(rho);
                let d = fluid.density(p);
                [p, d.rho / d.drho_dp * du]
            })
            .collect();
        Self {
            u0: u_lo,
            du,
            inv_du: 1.0 / du,
            nodes,
            accurate: vec![false; intervals],
            floor: fluid.pressure_at_density(fluid.density(P_FLOOR).rho),
        }
    }

    /// The table of `fluid`, built on first use and shared by every network of the process
    /// with the same density law (building it takes some 0.1 s).
    pub fn shared(fluid: &Fluid) -> Arc<Self> {
        type Key = [u64; 4];
        static CACHE: Mutex<Vec<(Key, Arc<PressureTable>)>> = Mutex::new(Vec::new());
        let key = [fluid.rho_0, fluid.beta_0, fluid.k_l, fluid.alpha_0].map(f64::to_bits);
        let mut cache = CACHE.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, t)) = cache.iter().find(|(k, _)| *k == key) {
            return t.clone();
        }
        let table = Arc::new(Self::new(fluid));
        // A handful of fluids per process at most; keep the newest few.
        if cache.len() >= 8 {
            cache.remove(0);
        }
        cache.push((key, table.clone()));
        table
    }

    /// Midpoint error of the interpolant on interval `i`, in units of the required accuracy.
    fn midpoint_error(&self, fluid: &Fluid, i: usize) -> f64 {
        let rho = (self.u0 + (i as f64 + 0.5) * self.du).exp();
        let exact = fluid.pressure_at_density(rho).0;
        let (p, _, _) = self
            .lookup(rho.ln())
            .expect("a midpoint is inside the table");
        (p - exact).abs() / (RELATIVE_ACCURACY * exact + ABSOLUTE_ACCURACY)
    }

    /// Share of the intervals on which the interpolant is the answer.
    pub fn accurate_share(&self) -> f64 {
        self.accurate.iter().filter(|&&a| a).count() as f64 / self.accurate.len() as f64
    }

    /// The lowest pressure above which every interval is answered by the table [Pa].
    pub fn accurate_above(&self) -> f64 {
        let last_polished = self.accurate.iter().rposition(|a| !a);
        match last_polished {
            None => self.nodes[0][0],
            Some(i) => self.nodes[(i + 1).min(self.nodes.len() - 1)][0],
        }
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// (p, dp/du, interval) at u = ln rho, None outside the table.
    #[inline]
    fn lookup(&self, u: f64) -> Option<(f64, f64, usize)> {
        let x = (u - self.u0) * self.inv_du;
        if !(x >= 0.0 && x <= (self.nodes.len() - 1) as f64) {
            return None;
        }
        let i = (x as usize).min(self.nodes.len() - 2);
        let t = x - i as f64;
        let [y0, m0] = self.nodes[i];
        let [y1, m1] = self.nodes[i + 1];
        let t2 = t * t;
        let t3 = t2 * t;
        let p = (2.0 * t3 - 3.0 * t2 + 1.0) * y0
            + (t3 - 2.0 * t2 + t) * m0
            + (-2.0 * t3 + 3.0 * t2) * y1
            + (t3 - t2) * m1;
        let dp = ((6.0 * t2 - 6.0 * t) * (y0 - y1)
            + (3.0 * t2 - 4.0 * t + 1.0) * m0
            + (3.0 * t2 - 2.0 * t) * m1)
            * self.inv_du;
        Some((p, dp, i))
    }

    /// The pressure at density `rho` and the density state there, as
    /// [`Fluid::pressure_at_density`] (to the table's accuracy).
    #[inline]
    pub fn pressure_at_density(&self, fluid: &Fluid, rho: f64) -> (f64, DensityState) {
        if rho > 0.0 {
            let u = rho.ln();
            if u < self.u0 {
                return self.floor;
            }
            if let Some((p, dpdu, i)) = self.lookup(u) {
                if self.accurate[i] && dpdu > 0.0 {
                    return (
                        p,
                        DensityState {
                            rho,
                            drho_dp: rho / dpdu,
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
            if !(next.is_finite() && next > P_FLOOR) {
                return None;
            }
            p = next;
            if step.abs() <= 1e-6 * p {
                return Some((
                    p,
                    DensityState {
                        rho: u.exp(),
                        drho_dp: d.drho_dp,
                    },
                ));
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config;

    #[test]
    fn table_agrees_with_the_newton_inverse() {
        for alpha in [1e-3, 1e-6, 0.0, 0.05] {
            let fluid = Fluid::from_config(&config::Fluid {
                air_volume_fraction: alpha,
                ..Default::default()
            });
            let table = PressureTable::new(&fluid);
            eprintln!(
                "alpha {alpha}: {:.1} % of the intervals answered by the table, all above {:.3e} Pa",
                100.0 * table.accurate_share(),
                table.accurate_above()
            );
            // Between the samples too, in both kinds of interval.
            for k in 0..997 {
                let p = P_FLOOR * (TABLE_MAX_PRESSURE / P_FLOOR).powf((k as f64 + 0.37) / 997.0);
                let rho = fluid.density(p).rho;
                let (back, _) = table.pressure_at_density(&fluid, rho);
                let exact = fluid.pressure_at_density(rho).0;
                assert!(
                    (back - exact).abs() <= 2.0 * (RELATIVE_ACCURACY * exact + ABSOLUTE_ACCURACY),
                    "alpha {alpha} p {p}: {back} vs {exact}"
                );
            }
            for p in [150.0, 5e3, 9e4, 1.12e5, 1e6, 2e7, 4.7e7, 5e8] {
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
                    "alpha {alpha} p {p}"
                );
            }
            // Below the floor density: the floor, as the Newton inverse.
            let thin = 0.5 * fluid.density(P_FLOOR).rho;
            let (pf, df) = table.pressure_at_density(&fluid, thin);
            let (pe, de) = fluid.pressure_at_density(thin);
            assert!((pf / pe - 1.0).abs() < 1e-12 && (df.rho / de.rho - 1.0).abs() < 1e-12);
            assert!((df.drho_dp / de.drho_dp - 1.0).abs() < 1e-9);
            // Above the table: the exact inverse.
            let huge = fluid.density(3e9).rho;
            assert_eq!(
                table.pressure_at_density(&fluid, huge).0,
                fluid.pressure_at_density(huge).0
            );
        }
    }
}
