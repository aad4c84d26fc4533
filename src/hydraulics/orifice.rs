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
//!
//! # Evaluating tanh
//!
//! Eq. 3 is evaluated for every open connection in every right-hand side, and libm's tanh
//! (an `expm1` inside) was 5 % of the integration's instructions. In the reference pump
//! the argument x = 2 lambda / lambda_crit is below 2 for 99.7 % of the evaluations (84 %
//! below 1: connections between chambers at nearly the same pressure). There tanh is the
//! 11th convergent of Lambert's continued fraction
//! tanh x = x / (1 + x^2 / (3 + x^2 / (5 + ...))), a rational function of x^2 with
//! positive integer coefficients (exact in f64, so Horner's scheme is well conditioned);
//! its truncation error is below 2.3e-21 of tanh for x < 1.5 (inlined, it costs less
//! than the call of libm's `exp`). Above, tanh x = 1 - 2 / (e^2x + 1) from one `exp`,
//! without cancellation there (2 / (e^2x + 1) < 0.1), and exactly 1 once that is below
//! half an ulp (x > 19.06, where f64 tanh is 1 too). Both agree with f64 tanh to two ulp
//! (a unit test sweeps the range); the derivative is formed from the same value, so the
//! Jacobian stays consistent with the flow.

/// Below this argument [`tanh`] is the continued-fraction convergent, above it from `exp`.
const CONVERGENT_LIMIT: f64 = 1.5;

/// tanh(x) for x >= 0, to two ulp of f64 tanh, at a fraction of its cost (see the module's
/// doc).
#[inline]
fn tanh(x: f64) -> f64 {
    if x < CONVERGENT_LIMIT {
        // The convergent x P(y) / Q(y), y = x^2, of Lambert's continued fraction truncated
        // after the partial denominator 23 (cleared of fractions), written
        // x - x y D(y) / Q(y) with D = (Q - P) / y: the rounding errors are then those of
        // the small correction x - tanh x.
        let y = x * x;
        let q = (((((y + 3003.0) * y + 1351350.0) * y + 192972780.0) * y + 9820936125.0) * y
            + 151242416325.0)
            * y
            + 316234143225.0;
        let d = ((((y + 2925.0) * y + 1276275.0) * y + 174594420.0) * y + 8249586345.0) * y
            + 105411381075.0;
        x - x * y * d / q
    } else {
        1.0 - 2.0 / ((2.0 * x).exp() + 1.0)
    }
}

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
        let t = tanh(x);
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

    /// Distance of `a` from `b` in units of the last place (of b).
    fn ulps(a: f64, b: f64) -> f64 {
        let ulp = f64::from_bits(b.to_bits() + 1) - b;
        (a - b).abs() / ulp
    }

    #[test]
    fn tanh_agrees_with_f64_tanh_over_the_whole_range() {
        // Densely in the continued fraction's range (where the flows are): log-spaced from
        // far below the series switch of `flow` to 100, linearly around the switch to exp,
        // and the 1000 floats on either side of it.
        let mut worst = (0.0f64, 0.0);
        let mut check = |x: f64| {
            let e = ulps(tanh(x), x.tanh());
            if e > worst.0 {
                worst = (e, x);
            }
        };
        let n = 400_000;
        for k in 0..=n {
            check(1e-6 * (1e8f64).powf(k as f64 / n as f64)); // 1e-6 .. 100
            check(CONVERGENT_LIMIT * (0.5 + k as f64 / n as f64)); // 0.75 .. 2.25
        }
        let bits = CONVERGENT_LIMIT.to_bits();
        for k in 0..1000 {
            check(f64::from_bits(bits - 1 - k));
            check(f64::from_bits(bits + k));
        }
        eprintln!(
            "tanh: at most {:.2} ulp from f64 tanh (at x = {})",
            worst.0, worst.1
        );
        assert!(worst.0 <= 2.0, "{worst:?}");
        // Exactly 1 where f64 tanh is, and beyond the overflow of exp.
        for x in [19.07, 19.1, 20.0, 25.0, 400.0, 1e300, f64::INFINITY] {
            assert_eq!(tanh(x), 1.0, "x={x}");
        }
        assert_eq!(tanh(0.0), 0.0);
    }

    #[test]
    fn derivative_matches_finite_difference_across_the_range_of_tanh() {
        // dp such that x = a s spans both branches of tanh and the switch between them.
        let (area, dh) = (2e-6, 4e-4);
        let a = 2.0 * dh / (NU * 1000.0);
        for x in [2e-4, 0.01, 0.3, 0.9, 1.2, 1.49, 1.51, 2.0, 3.0, 8.0, 15.0] {
            let s = x / a;
            let dp = s * s * RHO / 2.0;
            let (_, dq) = LAW.flow(area, dh, dp, RHO, NU);
            let h = dp * 1e-5;
            let fd = (LAW.flow(area, dh, dp + h, RHO, NU).0
                - LAW.flow(area, dh, dp - h, RHO, NU).0)
                / (2.0 * h);
            assert!((dq / fd - 1.0).abs() < 1e-7, "x={x}: {dq} vs {fd}");
        }
        // The flow is continuous at the switch of tanh (to rounding).
        let s = CONVERGENT_LIMIT / a;
        let dp = s * s * RHO / 2.0;
        let below = LAW.flow(area, dh, dp * (1.0 - 1e-12), RHO, NU);
        let above = LAW.flow(area, dh, dp * (1.0 + 1e-12), RHO, NU);
        assert!((below.0 / above.0 - 1.0).abs() < 1e-11);
        assert!((below.1 / above.1 - 1.0).abs() < 1e-11);
    }
}
