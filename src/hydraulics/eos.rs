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
//! Accuracy: the node spacing is halved until the interpolant agrees with the Newton inverse
//! at every interval midpoint (where a cubic Hermite errs most) to [`RELATIVE_ACCURACY`] of
//! the pressure plus [`ABSOLUTE_ACCURACY`]; measured for the Table 4 fluid with 0.1 % air:
//! 4096 nodes, worst midpoint error 2e-12 relative. That is far below the pressure error the
//! integrator allows (rtol x beta_eff, 1 kPa at rtol 1e-6), and the mass balance does not
//! depend on it at all (it is a linear invariant of the mass equations). The interpolant is
//! C1 in rho, so the Jacobian (from the slope) is consistent with the residual.
//! Below the floor density (the density at [`P_FLOOR`], where `fluid.rs` stops the air
//! law) the pressure is the floor and the density state the floor's, as the Newton
//! inversion returns there (after fifty clamped iterations: chambers of the mesh that
//! expand faster than they fill sit there). Above the tabulated range (trial Newton
//! iterates with absurd densities) the exact inversion is used.

use crate::fluid::{DensityState, Fluid, P_FLOOR};

/// Highest tabulated pressure [Pa].
pub const TABLE_MAX_PRESSURE: f64 = 1e9;
/// Required agreement with the exact inverse, relative to the pressure ...
pub const RELATIVE_ACCURACY: f64 = 1e-10;
/// ... plus this absolute part [Pa].
pub const ABSOLUTE_ACCURACY: f64 = 1e-6;

/// p(u), u = ln rho, on a uniform grid of u with the slopes dp/du.
#[derive(Debug, Clone)]
pub struct PressureTable {
    u0: f64,
    du: f64,
    inv_du: f64,
    /// (p, dp/du * du) at each node.
    nodes: Vec<[f64; 2]>,
    /// The floor pressure and the density state there.
    floor: (f64, DensityState),
}

impl PressureTable {
    /// Tabulate the inverse of `fluid`'s density law from the floor pressure to
    /// [`TABLE_MAX_PRESSURE`], refining until [`RELATIVE_ACCURACY`] holds (at most 2^20
    /// nodes; a fluid that needs more keeps the last table, whose midpoint error is then
    /// larger but still bounded, and is reported by [`PressureTable::worst_error`]).
    pub fn new(fluid: &Fluid) -> Self {
        let u_lo = fluid.density(P_FLOOR).rho.ln();
        let u_hi = fluid.density(TABLE_MAX_PRESSURE).rho.ln();
        let mut intervals = 1024;
        loop {
            let table = Self::with_intervals(fluid, u_lo, u_hi, intervals);
            if table.worst_error(fluid) <= 1.0 || intervals >= 1 << 20 {
                return table;
            }
            intervals *= 2;
        }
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
            floor: fluid.pressure_at_density(fluid.density(P_FLOOR).rho),
        }
    }

    /// Largest midpoint error over the table, in units of the required accuracy (<= 1 when
    /// the table meets it).
    pub fn worst_error(&self, fluid: &Fluid) -> f64 {
        (0..self.nodes.len() - 1)
            .map(|i| {
                let rho = (self.u0 + (i as f64 + 0.5) * self.du).exp();
                let exact = fluid.pressure_at_density(rho).0;
                let (p, _) = self.lookup(rho.ln()).expect("a midpoint is inside the table");
                (p - exact).abs() / (RELATIVE_ACCURACY * exact + ABSOLUTE_ACCURACY)
            })
            .fold(0.0, f64::max)
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// (p, dp/du) at u = ln rho, None outside the table.
    #[inline]
    fn lookup(&self, u: f64) -> Option<(f64, f64)> {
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
        Some((p, dp))
    }

    /// The pressure at density `rho` and the density state there, as
    /// [`Fluid::pressure_at_density`] (to the table's accuracy), with d rho / dp from the
    /// interpolant's own slope.
    #[inline]
    pub fn pressure_at_density(&self, fluid: &Fluid, rho: f64) -> (f64, DensityState) {
        if rho > 0.0 {
            let u = rho.ln();
            if u < self.u0 {
                return self.floor;
            }
            if let Some((p, dpdu)) = self.lookup(u) {
                if dpdu > 0.0 {
                    return (
                        p,
                        DensityState {
                            rho,
                            drho_dp: rho / dpdu,
                        },
                    );
                }
            }
        }
        fluid.pressure_at_density(rho)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config;

    #[test]
    fn table_agrees_with_the_newton_inverse() {
        for alpha in [1e-3, 1e-6, 0.0, 0.05] {
            let mut c = config::Fluid::default();
            c.air_volume_fraction = alpha;
            let fluid = Fluid::from_config(&c);
            let table = PressureTable::new(&fluid);
            assert!(table.worst_error(&fluid) <= 1.0, "alpha {alpha}");
            for p in [150.0, 5e3, 9e4, 1.12e5, 1e6, 2e7, 4.7e7, 5e8] {
                let rho = fluid.density(p).rho;
                let (back, d) = table.pressure_at_density(&fluid, rho);
                let exact = fluid.pressure_at_density(rho);
                assert!(
                    (back - exact.0).abs() <= RELATIVE_ACCURACY * p + ABSOLUTE_ACCURACY,
                    "alpha {alpha} p {p}: {back} vs {}",
                    exact.0
                );
                assert!((d.drho_dp / exact.1.drho_dp - 1.0).abs() < 1e-6, "alpha {alpha} p {p}");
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
