//! The turbulent orifice of ports, relief grooves and mesh connections (thesis Eq. 2-5).
//!
//! Q = C_d A sqrt(2 |dp| / rho) sign(dp)                          (Eq. 2)
//! C_d = C_d,max tanh(2 lambda / lambda_crit)                     (Eq. 3)
//! lambda = D_h / nu sqrt(2 |dp| / rho)                           (Eq. 4)
//!
//! # Regularisation at dp = 0
//!
//! Eq. 3 is itself the regularisation: with s = sqrt(2|dp|/rho) and a = 2 D_h/(nu lambda_crit),
//! Q = C_d,max A tanh(a s) s sign(dp). For small s, tanh(a s) s = a s^2 - a^3 s^4 / 3 + ...,
//! so Q = (2 a C_d,max A / rho) dp + O(dp |dp|): the law is laminar near zero, C1 in dp,
//! and its slope dQ/d(dp) = 2 a C_d,max A / rho = 4 C_d,max A D_h / (lambda_crit mu) is
//! finite. The Jacobian therefore never sees the infinite slope of a bare square root, and
//! no artificial transition pressure is needed. The derivative below uses the series for
//! a s < 1e-4 to avoid 0/0.

/// Parameters of Eq. 3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrificeLaw {
    pub discharge_coefficient_max: f64,
    pub critical_flow_number: f64,
}

impl OrificeLaw {
    /// Volumetric flow from a to b [m3/s] and its derivative with respect to
    /// dp = p_a - p_b [m3/s/Pa], for area `area` \[m2\], hydraulic diameter `dh` \[m\],
    /// density `rho` [kg/m3] and kinematic viscosity `nu` [m2/s].
    #[inline]
    pub fn flow(&self, area: f64, dh: f64, dp: f64, rho: f64, nu: f64) -> (f64, f64) {
        if area <= 0.0 || dh <= 0.0 {
            return (0.0, 0.0);
        }
        let a = 2.0 * dh / (nu * self.critical_flow_number);
        let k = self.discharge_coefficient_max * area;
        let s = (2.0 * dp.abs() / rho).sqrt();
        let x = a * s;
        if x < 1e-4 {
            // tanh(x) s ~ a s^2 (1 - x^2/3)
            let q = k * a * s * s * (1.0 - x * x / 3.0);
            let dq = k * a * 2.0 / rho * (1.0 - 2.0 * x * x / 3.0);
            return (q.copysign(dp), dq);
        }
        let t = x.tanh();
        let q = k * t * s;
        // dQ/d|dp| = k (a sech^2(x) s + tanh(x)) ds/d|dp|, ds/d|dp| = 1/(rho s)
        let sech2 = 1.0 - t * t;
        let dq = k * (a * sech2 * s + t) / (rho * s);
        (q.copysign(dp), dq)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LAW: OrificeLaw = OrificeLaw {
        discharge_coefficient_max: 0.7,
        critical_flow_number: 1000.0,
    };
    const RHO: f64 = 851.0;
    const NU: f64 = 0.03763 / 851.0;

    #[test]
    fn turbulent_limit_is_the_square_root_law() {
        // Large flow number: C_d -> C_d,max.
        let (a, dh, dp) = (1e-5, 5e-3, 100e5);
        let (q, _) = LAW.flow(a, dh, dp, RHO, NU);
        let ideal = 0.7 * a * (2.0 * dp / RHO).sqrt();
        assert!((q / ideal - 1.0).abs() < 1e-6);
    }

    #[test]
    fn laminar_limit_is_linear_with_the_documented_slope() {
        let (a, dh) = (1e-5, 1e-3);
        let slope = 4.0 * 0.7 * a * dh / (1000.0 * NU * RHO);
        for dp in [1e-6, 1e-3, 1.0] {
            let (q, dq) = LAW.flow(a, dh, dp, RHO, NU);
            assert!((q / (slope * dp) - 1.0).abs() < 1e-3, "dp={dp}");
            assert!((dq / slope - 1.0).abs() < 1e-3);
        }
        assert_eq!(LAW.flow(a, dh, 0.0, RHO, NU), (0.0, slope));
    }

    #[test]
    fn antisymmetric_and_derivative_matches_finite_difference() {
        let (a, dh) = (2e-6, 4e-4);
        for dp in [3.0, 300.0, 3e4, 3e6] {
            let (qp, dqp) = LAW.flow(a, dh, dp, RHO, NU);
            let (qm, dqm) = LAW.flow(a, dh, -dp, RHO, NU);
            assert_eq!(qp, -qm);
            assert_eq!(dqp, dqm);
            let h = dp * 1e-6;
            let fd = (LAW.flow(a, dh, dp + h, RHO, NU).0 - LAW.flow(a, dh, dp - h, RHO, NU).0)
                / (2.0 * h);
            assert!((dqp / fd - 1.0).abs() < 1e-5, "dp={dp}");
        }
        // Continuity of the series switch.
        let x_switch = 1e-4;
        let s = x_switch * NU * 1000.0 / (2.0 * dh);
        let dp = s * s * RHO / 2.0;
        let below = LAW.flow(a, dh, dp * (1.0 - 1e-9), RHO, NU);
        let above = LAW.flow(a, dh, dp * (1.0 + 1e-9), RHO, NU);
        assert!((below.0 / above.0 - 1.0).abs() < 1e-7);
        assert!((below.1 / above.1 - 1.0).abs() < 1e-7);
    }
}
