//! Plain journal bearings (thesis III.2.5, Eq. 75-86).
//!
//! Three layers:
//!
//! 1. [`solve_reynolds`]: the steady, isoviscous Reynolds equation of a full (360 deg) plain
//!    journal bearing, in the dimensionless Vogelpohl form (Eq. 76-81), discretised by
//!    central differences (Eq. 82-84) and solved by projected successive over-relaxation
//!    (Gauss-Seidel with over-relaxation; the projection `M >= 0` after each node update is
//!    the Reynolds / Swift-Stieber cavitation condition, Christopherson's method).
//! 2. [`BearingTable`]: built once per L/D, Sommerfeld number and attitude angle against
//!    eccentricity ratio, interpolated by monotone cubic Hermite splines.
//! 3. [`BearingTable::operating_point`]: the inverse problem (load, speed, viscosity ->
//!    eccentricity, attitude angle, minimum film, journal centre, Eq. 85-86) by
//!    interpolation only, cheap enough for every time step.
//!
//! ## Conventions
//!
//! * Circumferential coordinate `theta` is measured from the line of maximum film thickness
//!   in the direction of journal rotation; the film is `h = c (1 + e cos theta)`, so the
//!   journal centre lies on the ray `theta = pi` (minimum film) seen from the bearing centre.
//! * The film starts at the line of maximum film thickness (`p = 0` at `theta = 0`, an
//!   axial oil-supply line there), the edges `y = +-L/2` are at ambient pressure, and the
//!   film ruptures wherever the projected solution reaches `p = 0` (which then satisfies
//!   `p = dp/dn = 0` on the rupture front, the Reynolds condition). These are the boundary
//!   conditions of Raimondi & Boyd (ASLE Trans. 1, 1958, full journal bearing), so the
//!   numbers can be checked against their charts.
//! * Pressures are gauge pressures above the cavitation (ambient) pressure.
//! * Entraining velocity: journal surface speed `U = omega R` with a stationary bush, the
//!   `6 U eta dh/dx` of Eq. 75 (U is the sum of the surface speeds; Hamrock, Fundamentals
//!   of Fluid Film Lubrication, 1994, ch. 7).
//! * Dimensionless variables (Eq. 76, read as `x* = x/R = theta`, the thesis prints c/R):
//!   with them Eq. 77 reads `d/dx*(h*^3 dp*/dx*) + (R/L)^2 d/dy*(h*^3 dp*/dy*) = dh*/dx*`;
//!   the `6 U eta` the thesis keeps on its right-hand side is absorbed in `p*`.
//! * Sommerfeld number `S = (R/c)^2 eta N / P`, `N` in rev/s, `P = W / (L D)`.
//!
//! ## Parameters (one place)
//!
//! | name | unit | default | description |
//! |---|---|---|---|
//! | `ReynoldsGrid::n_theta` | - | 180 | circumferential intervals over 360 deg |
//! | `ReynoldsGrid::n_axial` | - | 24 | axial intervals over the half width (mid-plane symmetry) |
//! | `ReynoldsGrid::tolerance` | - | 1e-8 | stop when max abs change of M in a sweep < tolerance * max M |
//! | `ReynoldsGrid::max_sweeps` | - | 200000 | error [`BearingError::NotConverged`] beyond |
//! | `ReynoldsGrid::relaxation` | - | automatic (Young's optimum) | SOR factor, in (0, 2) |
//! | [`L_OVER_D_MIN`], [`L_OVER_D_MAX`] | - | 0.1, 20 | accepted length-to-diameter ratio |
//! | [`TABLE_ECCENTRICITY_MIN`] | - | 0.01 | first table node |
//! | [`MAX_ECCENTRICITY`] | - | 0.995 | last table node; heavier loads are refused |
//! | [`TABLE_NODES`] | - | 48 | table nodes, uniform in logit(e) = ln(e/(1-e)) |
//! | `JournalBearing::diameter` | m | 0.022 (pump file) | journal diameter D |
//! | `JournalBearing::length` | m | 0.022 (pump file) | bearing length L |
//! | `JournalBearing::radial_clearance` | m | 25e-6 (pump file) | radial clearance c |

use std::f64::consts::PI;
use thiserror::Error;

/// Smallest accepted length-to-diameter ratio L/D.
pub const L_OVER_D_MIN: f64 = 0.1;
/// Largest accepted length-to-diameter ratio L/D (beyond, use the long-bearing limit).
pub const L_OVER_D_MAX: f64 = 20.0;
/// First eccentricity ratio node of a [`BearingTable`]. Below it the film problem is linear
/// in the eccentricity and the table continues S e and the attitude angle linearly.
pub const TABLE_ECCENTRICITY_MIN: f64 = 0.01;
/// Largest eccentricity ratio a bearing is allowed to run at; a load that needs more is
/// refused ([`BearingError::Overload`]). At 0.995 the minimum film is 0.5 % of the clearance,
/// about 0.1 um for the reference bearing: of the order of the surface roughness, so a
/// hydrodynamic film is no longer credible beyond it.
pub const MAX_ECCENTRICITY: f64 = 0.995;
/// Number of eccentricity nodes of a [`BearingTable`].
pub const TABLE_NODES: usize = 48;

/// Errors of the bearing model: every message names the quantity, its value and the range.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum BearingError {
    /// An input outside its allowed range.
    #[error("bearing: `{field}` = {value} is out of range: {allowed}")]
    OutOfRange {
        field: &'static str,
        value: f64,
        allowed: String,
    },
    /// The SOR iteration did not reach the tolerance.
    #[error(
        "bearing: Reynolds solver did not converge at L/D = {l_over_d}, eccentricity = \
         {eccentricity}: relative change {change:e} after {sweeps} sweeps (tolerance \
         {tolerance:e}); try a smaller relaxation factor or more sweeps"
    )]
    NotConverged {
        l_over_d: f64,
        eccentricity: f64,
        sweeps: usize,
        change: f64,
        tolerance: f64,
    },
    /// The load needs an eccentricity ratio beyond [`MAX_ECCENTRICITY`].
    #[error(
        "bearing: load {load_n} N cannot be carried at {speed_rad_s} rad/s and viscosity \
         {viscosity_pa_s} Pa s: it needs an eccentricity ratio above {max_eccentricity} \
         (the largest load carried is {max_load_n:.1} N)"
    )]
    Overload {
        load_n: f64,
        speed_rad_s: f64,
        viscosity_pa_s: f64,
        max_eccentricity: f64,
        max_load_n: f64,
    },
}

fn out_of_range(field: &'static str, value: f64, allowed: impl Into<String>) -> BearingError {
    BearingError::OutOfRange {
        field,
        value,
        allowed: allowed.into(),
    }
}

/// Finite-difference grid and iteration controls of [`solve_reynolds`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReynoldsGrid {
    /// Circumferential intervals over 360 deg (>= 16).
    pub n_theta: usize,
    /// Axial intervals over the half width, mid-plane to edge (>= 2).
    pub n_axial: usize,
    /// Convergence: max |change of M| in one sweep < tolerance * max M (in (0, 1e-3]).
    pub tolerance: f64,
    /// Sweeps allowed before [`BearingError::NotConverged`] (>= 1).
    pub max_sweeps: usize,
    /// Over-relaxation factor in (0, 2); `None` picks the optimum of the linear problem
    /// (Young's formula, see [`ReynoldsGrid::relaxation_for`]).
    pub relaxation: Option<f64>,
}

impl Default for ReynoldsGrid {
    fn default() -> Self {
        Self {
            n_theta: 180,
            n_axial: 24,
            tolerance: 1e-8,
            max_sweeps: 200_000,
            relaxation: None,
        }
    }
}

impl ReynoldsGrid {
    /// Check every field against its allowed range.
    pub fn validate(&self) -> Result<(), BearingError> {
        if !(16..=20_000).contains(&self.n_theta) {
            return Err(out_of_range(
                "n_theta",
                self.n_theta as f64,
                "16 ..= 20000 circumferential intervals",
            ));
        }
        if !(2..=5_000).contains(&self.n_axial) {
            return Err(out_of_range(
                "n_axial",
                self.n_axial as f64,
                "2 ..= 5000 axial intervals over the half width",
            ));
        }
        if !(self.tolerance > 0.0 && self.tolerance <= 1e-3) {
            return Err(out_of_range("tolerance", self.tolerance, "(0, 1e-3]"));
        }
        if self.max_sweeps == 0 {
            return Err(out_of_range("max_sweeps", 0.0, ">= 1"));
        }
        if let Some(w) = self.relaxation {
            if !(w > 0.0 && w < 2.0) {
                return Err(out_of_range("relaxation", w, "(0, 2)"));
            }
        }
        Ok(())
    }

    /// The SOR factor used at `l_over_d`: the given one, or Young's optimum
    /// `2 / (1 + sqrt(1 - rho_J^2))` with the Jacobi spectral radius `rho_J` of the
    /// discrete operator of Eq. 83 without F and without cavitation (Dirichlet at the supply
    /// line, symmetric half width): Young, Iterative Solution of Large Linear Systems, 1971.
    pub fn relaxation_for(&self, l_over_d: f64) -> f64 {
        self.relaxation.unwrap_or_else(|| {
            let c1 = (self.n_theta as f64 / (2.0 * PI)).powi(2);
            let c2 = (0.5 / l_over_d).powi(2) * (2.0 * self.n_axial as f64).powi(2);
            let rho = (c1 * (PI / self.n_theta as f64).cos()
                + c2 * (PI / (2.0 * self.n_axial as f64)).cos())
                / (c1 + c2);
            2.0 / (1.0 + (1.0 - rho * rho).sqrt())
        })
    }
}

/// The steady film of one bearing at one eccentricity ratio, dimensionless.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FilmSolution {
    /// Length-to-diameter ratio L/D.
    pub l_over_d: f64,
    /// Eccentricity ratio e/c.
    pub eccentricity: f64,
    /// Load component along the line of centres (towards the minimum film), in units of
    /// `6 U eta R^2 L / c^2` (U = omega R), i.e. `-int int p* cos(theta) dtheta dy*`.
    pub load_along: f64,
    /// Load component normal to the line of centres (in the direction of rotation seen from
    /// the minimum film), `int int p* sin(theta) dtheta dy*`, same unit.
    pub load_normal: f64,
    /// Sommerfeld number `S = (R/c)^2 eta N / P = 1 / (6 pi w*)`, `w*` the load magnitude.
    pub sommerfeld: f64,
    /// Attitude angle \[rad\]: from the load line to the line of centres, in the direction of
    /// rotation.
    pub attitude_angle: f64,
    /// Peak film pressure in units of `6 U eta R / c^2` (Eq. 76).
    pub peak_pressure: f64,
    /// Angle of the peak pressure from the maximum film line \[rad\].
    pub peak_angle: f64,
    /// Mean (projected-area) pressure `P = W/(L D)` over the peak film pressure, the
    /// `P / p_max` of the Raimondi-Boyd charts.
    pub mean_to_peak_pressure_ratio: f64,
    /// Circumferential extent of the pressurised film at the mid-plane \[rad\].
    pub film_extent: f64,
    /// Friction torque on the journal in units of `eta omega R^3 L / c` (see
    /// [`friction_torque_star`]): `int int dtheta dy* / h*` (Couette shear of a full film
    /// over 360 deg) plus `3 e int int p* sin(theta) dtheta dy*` (the pressure-flow shear
    /// `(h/2) dp/dx`, integrated by parts). Tends to Petroff's `2 pi` as e -> 0.
    pub friction_torque: f64,
    /// Raimondi & Boyd's friction variable `(R/c) f = T / (c W) = pi S T*` (f = T / (R W)).
    pub friction_variable: f64,
    /// Flow entering the film at the supply line, `Q / (R c N L)` (Raimondi & Boyd's flow
    /// variable; `pi` at e = 0).
    pub inflow: f64,
    /// Side leakage over the inflow, `Q_s / Q` (both edges).
    pub side_flow_ratio: f64,
    /// SOR sweeps used.
    pub sweeps: usize,
}

/// Solve the dimensionless Reynolds equation at `l_over_d` and `eccentricity` in (0, 1).
pub fn solve_reynolds(
    l_over_d: f64,
    eccentricity: f64,
    grid: &ReynoldsGrid,
) -> Result<FilmSolution, BearingError> {
    solve_reynolds_from(l_over_d, eccentricity, grid, None).map(|(s, _)| s)
}

/// [`solve_reynolds`] with an optional initial Vogelpohl field (from a solve on the same
/// grid), returning the converged field as well: row-major, `n_axial + 1` rows of `n_theta`
/// values, row 0 the mid-plane, column 0 the supply line. Warm-starts a neighbouring solve.
pub fn solve_reynolds_from(
    l_over_d: f64,
    eccentricity: f64,
    grid: &ReynoldsGrid,
    initial: Option<&[f64]>,
) -> Result<(FilmSolution, Vec<f64>), BearingError> {
    grid.validate()?;
    check_l_over_d(l_over_d)?;
    if !(eccentricity > 0.0 && eccentricity < 1.0) {
        return Err(out_of_range("eccentricity", eccentricity, "(0, 1)"));
    }
    let e = eccentricity;
    let nt = grid.n_theta;
    let na = grid.n_axial;
    let row = nt;
    let dtheta = 2.0 * PI / nt as f64;
    // y* = y / L spans [-1/2, 1/2]; the half width [0, 1/2] is solved (Eq. 76).
    let dy = 0.5 / na as f64;
    // (R/L)^2 of Eq. 77, R/L = 1 / (2 L/D).
    let k = (0.5 / l_over_d).powi(2);
    // Eq. 84.
    let c1 = 1.0 / (dtheta * dtheta);
    let c2 = k / (dy * dy);

    // h* = 1 + e cos(theta) depends on theta only: F and G (Eq. 80-81) per column, with the
    // exact derivatives of h*.
    let mut h = vec![0.0; nt];
    let mut f = vec![0.0; nt];
    let mut g = vec![0.0; nt];
    let mut inv_diag = vec![0.0; nt];
    for i in 0..nt {
        let th = i as f64 * dtheta;
        let hi = 1.0 + e * th.cos();
        let dh = -e * th.sin();
        let d2h = -e * th.cos();
        h[i] = hi;
        // Eq. 80 (dh*/dy* = 0 for an aligned journal).
        f[i] = 0.75 * dh * dh / (hi * hi) + 1.5 * d2h / hi;
        // Eq. 81.
        g[i] = dh / hi.powf(1.5);
        // Denominator of Eq. 83. The thesis prints 2 C1 + 2 C2 + F; the (R/L)^2 factor of
        // the axial term belongs to C2 here (c2 = (R/L)^2 / dy*^2), as in its numerator.
        let diag = 2.0 * c1 + 2.0 * c2 + f[i];
        if diag <= 0.0 {
            return Err(out_of_range(
                "n_theta",
                nt as f64,
                "a finer grid: the finite-difference operator is not diagonally dominant",
            ));
        }
        inv_diag[i] = 1.0 / diag;
    }

    let len = (na + 1) * row;
    let mut m = match initial {
        Some(init) if init.len() == len => init.to_vec(),
        _ => vec![0.0; len],
    };
    // Dirichlet nodes: theta = 0 (supply line, the periodic neighbour of i = nt - 1) and the
    // edge row j = na.
    for j in 0..=na {
        m[j * row] = 0.0;
    }
    for i in 0..nt {
        m[na * row + i] = 0.0;
    }

    let omega = grid.relaxation_for(l_over_d);
    let mut sweeps = 0;
    loop {
        sweeps += 1;
        let mut max_change = 0.0_f64;
        let mut max_m = 0.0_f64;
        for j in 0..na {
            // Mid-plane symmetry: M(-dy) = M(+dy).
            let up = (j + 1) * row;
            let down = if j == 0 { row } else { (j - 1) * row };
            let here = j * row;
            for i in 1..nt {
                let east = if i + 1 == nt { 0.0 } else { m[here + i + 1] };
                let west = m[here + i - 1];
                // Eq. 83.
                let gs = (c1 * (east + west) + c2 * (m[up + i] + m[down + i]) - g[i]) * inv_diag[i];
                let old = m[here + i];
                // Over-relaxation, then the Reynolds (Swift-Stieber) condition: p >= 0 is
                // M >= 0 since h* > 0 (Eq. 78).
                let new = (old + omega * (gs - old)).max(0.0);
                m[here + i] = new;
                max_change = max_change.max((new - old).abs());
                max_m = max_m.max(new);
            }
        }
        if !max_change.is_finite() {
            return Err(BearingError::NotConverged {
                l_over_d,
                eccentricity,
                sweeps,
                change: f64::INFINITY,
                tolerance: grid.tolerance,
            });
        }
        if max_m > 0.0 && max_change <= grid.tolerance * max_m {
            break;
        }
        if sweeps >= grid.max_sweeps {
            return Err(BearingError::NotConverged {
                l_over_d,
                eccentricity,
                sweeps,
                change: if max_m > 0.0 {
                    max_change / max_m
                } else {
                    f64::INFINITY
                },
                tolerance: grid.tolerance,
            });
        }
    }

    // Loads: trapezoidal rule over theta (periodic, p = 0 at theta = 0) and over the half
    // width (the edge row is zero, the mid-plane row has half weight), doubled for the
    // full width. p* = M / h*^1.5 (Eq. 78).
    let mut along = 0.0;
    let mut normal = 0.0;
    let mut peak = 0.0_f64;
    let mut peak_i = 0;
    let mut peak_j = 0;
    for j in 0..na {
        let w = if j == 0 { 0.5 } else { 1.0 };
        for i in 1..nt {
            let p = m[j * row + i] / h[i].powf(1.5);
            let th = i as f64 * dtheta;
            along -= w * p * th.cos();
            normal += w * p * th.sin();
            if p > peak {
                peak = p;
                peak_i = i;
                peak_j = j;
            }
        }
    }
    along *= 2.0 * dtheta * dy;
    normal *= 2.0 * dtheta * dy;
    let w_star = along.hypot(normal);
    // Peak: parabola through the largest node and its circumferential neighbours (the
    // maximum is at the mid-plane by symmetry, peak_j = 0 in practice).
    let (peak_pressure, peak_angle) = {
        let p_at = |i: usize| -> f64 {
            if i == 0 || i >= nt {
                0.0
            } else {
                m[peak_j * row + i] / h[i].powf(1.5)
            }
        };
        let (a, b, c) = (p_at(peak_i - 1), p_at(peak_i), p_at(peak_i + 1));
        let denom = a - 2.0 * b + c;
        if denom < 0.0 {
            let s = 0.5 * (a - c) / denom;
            (b - 0.25 * (a - c) * s, (peak_i as f64 + s) * dtheta)
        } else {
            (b, peak_i as f64 * dtheta)
        }
    };
    let film_nodes = (1..nt).filter(|&i| m[i] > 0.0).count();
    let p_star = |i: usize, j: usize| -> f64 {
        if i == 0 || i >= nt || j >= na {
            0.0
        } else {
            m[j * row + i] / h[i].powf(1.5)
        }
    };
    let friction_torque = friction_torque_star(e, normal);
    // Inflow at the supply line (theta = 0, p* = 0 there): per unit width (in units of
    // U c) h*/2 - (h*^3 / 2) dp*/dtheta, the derivative one-sided of second order;
    // Q / (R c N L) = 2 pi x its mean over the width (U = 2 pi N R).
    let mut inflow = 0.0;
    for j in 0..na {
        let w = if j == 0 { 0.5 } else { 1.0 };
        let dp = (4.0 * p_star(1, j) - p_star(2, j)) / (2.0 * dtheta);
        inflow += w * (0.5 * h[0] - 0.5 * h[0].powi(3) * dp);
    }
    // Mean over the full width: the half-width trapezoid sum times dy* over 1/2, and the
    // edge node (j = na, where dp/dtheta = 0) at half weight.
    inflow = 2.0 * PI * 2.0 * dy * (inflow + 0.5 * 0.5 * h[0]);
    // Side leakage, both edges: Q_s / (R c N L) = 2 pi (R/L)^2 int h*^3 (-dp*/dy*) dtheta
    // at y* = 1/2, the derivative one-sided of second order (p* = 0 at the edge).
    let side: f64 = (1..nt)
        .map(|i| h[i].powi(3) * (4.0 * p_star(i, na - 1) - p_star(i, na - 2)) / (2.0 * dy))
        .sum();
    let side_flow = 2.0 * PI * k * side * dtheta;
    // P = W/(L D) = 3 eta omega R^2 w*/c^2 and p_max = 6 eta omega R^2 p*_max / c^2.
    let ratio = if peak_pressure > 0.0 {
        w_star / (2.0 * peak_pressure)
    } else {
        0.0
    };
    Ok((
        FilmSolution {
            l_over_d,
            eccentricity,
            load_along: along,
            load_normal: normal,
            // S = (R/c)^2 eta (omega / 2 pi) / P with P = 3 eta omega R^2 w* / c^2.
            sommerfeld: 1.0 / (6.0 * PI * w_star),
            attitude_angle: normal.atan2(along),
            peak_pressure,
            peak_angle,
            mean_to_peak_pressure_ratio: ratio,
            film_extent: film_nodes as f64 * dtheta,
            friction_torque,
            // (R/c) f = T / (c W) with W = 6 eta omega R^3 L w* / c^2.
            friction_variable: friction_torque / (6.0 * w_star),
            inflow,
            side_flow_ratio: if inflow > 0.0 {
                side_flow / inflow
            } else {
                0.0
            },
            sweeps,
        },
        m,
    ))
}

/// Friction torque on the journal [units of `eta omega R^3 L / c`] at eccentricity ratio
/// `e`, from the normal load component `load_normal` of the film (units of
/// `6 U eta R^2 L / c^2`, [`FilmSolution::load_normal`]).
///
/// The shear on the journal is `eta U / h + (h/2) dp/dx` (Hamrock, Fundamentals of Fluid
/// Film Lubrication, 1994, ch. 8: Couette plus pressure flow). Over the width and the
/// circumference, with `p` periodic and zero at the supply line, the pressure part
/// integrates by parts to `-(1/2) int p dh/dx = (e c / 2R) int p sin(theta)`, so
/// `T* = int int dtheta dy*/h* + 3 e load_normal`. The Couette integral is taken over the
/// whole clearance, `2 pi / sqrt(1 - e^2)`: the cavitated arc (where the pressure solution
/// holds p = 0) is counted as filled with oil, as Raimondi & Boyd (1958) did for their
/// friction variable (their table is reproduced to three digits by this formula, see
/// tests/bearing.rs). In the pump the bearings run flooded with drain oil; a striated film
/// in the cavitated arc would lower the Couette part there by its fill fraction, so this is
/// the upper value of the hydrodynamic friction.
pub fn friction_torque_star(e: f64, load_normal: f64) -> f64 {
    2.0 * PI / (1.0 - e * e).sqrt() + 3.0 * e * load_normal
}

fn check_l_over_d(l_over_d: f64) -> Result<(), BearingError> {
    if !(L_OVER_D_MIN..=L_OVER_D_MAX).contains(&l_over_d) {
        return Err(out_of_range(
            "l_over_d",
            l_over_d,
            format!("[{L_OVER_D_MIN}, {L_OVER_D_MAX}]"),
        ));
    }
    Ok(())
}

/// Monotone piecewise-cubic Hermite interpolant (Fritsch & Carlson, SIAM J. Numer. Anal.
/// 17, 1980; the derivative formula of Fritsch & Butland as in Moler, Numerical Computing
/// with MATLAB, `pchip`). Keeps monotone data monotone, so the inverse is unique.
#[derive(Debug, Clone, PartialEq)]
struct Pchip {
    x: Vec<f64>,
    y: Vec<f64>,
    d: Vec<f64>,
}

impl Pchip {
    fn new(x: Vec<f64>, y: Vec<f64>) -> Self {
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
    fn eval(&self, t: f64) -> f64 {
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
struct Secant {
    x0: f64,
    y0: f64,
    slope: f64,
}

impl Secant {
    fn new(x0: f64, y0: f64, x1: f64, y1: f64) -> Self {
        Self {
            x0,
            y0,
            slope: (y1 - y0) / (x1 - x0),
        }
    }

    fn value(&self, x: f64) -> f64 {
        self.y0 + self.slope * (x - self.x0)
    }
}

fn logit(e: f64) -> f64 {
    (e / (1.0 - e)).ln()
}

fn inv_logit(x: f64) -> f64 {
    1.0 / (1.0 + (-x).exp())
}

/// Sommerfeld number and attitude angle against eccentricity ratio for one L/D, from
/// [`solve_reynolds`] at [`TABLE_NODES`] eccentricities between [`TABLE_ECCENTRICITY_MIN`]
/// and [`MAX_ECCENTRICITY`], uniform in `logit(e) = ln(e/(1-e))` (dense towards e = 1,
/// where the load rises as `(1-e)^-2`, and towards e = 0, where it falls as `e`).
///
/// ln S and the attitude angle are interpolated in logit(e) by monotone cubics; the inverse
/// (S -> e) by the monotone cubic of logit(e) against ln S on the same nodes.
#[derive(Debug, Clone, PartialEq)]
pub struct BearingTable {
    l_over_d: f64,
    grid: ReynoldsGrid,
    /// The nodes, in increasing eccentricity.
    films: Vec<FilmSolution>,
    ln_s_of_x: Pchip,
    phi_of_x: Pchip,
    ratio_of_x: Pchip,
    torque_of_x: Pchip,
    x_of_neg_ln_s: Pchip,
}

impl BearingTable {
    /// Build the table with the default grid.
    pub fn build(l_over_d: f64) -> Result<Self, BearingError> {
        Self::build_with(l_over_d, &ReynoldsGrid::default())
    }

    /// Build the table on `grid`. Each solve is warm-started from the previous node.
    pub fn build_with(l_over_d: f64, grid: &ReynoldsGrid) -> Result<Self, BearingError> {
        grid.validate()?;
        check_l_over_d(l_over_d)?;
        let x0 = logit(TABLE_ECCENTRICITY_MIN);
        let x1 = logit(MAX_ECCENTRICITY);
        let mut films = Vec::with_capacity(TABLE_NODES);
        let mut field: Option<Vec<f64>> = None;
        for k in 0..TABLE_NODES {
            let x = x0 + (x1 - x0) * k as f64 / (TABLE_NODES - 1) as f64;
            let e = if k == TABLE_NODES - 1 {
                MAX_ECCENTRICITY
            } else {
                inv_logit(x)
            };
            let (film, m) = solve_reynolds_from(l_over_d, e, grid, field.as_deref())?;
            films.push(film);
            field = Some(m);
        }
        Self::from_films(l_over_d, grid, films)
    }

    /// The table on nodes solved before (`films`, in increasing eccentricity, as
    /// [`BearingTable::build_with`] solves them; e.g. read back from the on-disk cache of
    /// `bearing_cache`), checked as a fresh build is.
    pub fn from_films(
        l_over_d: f64,
        grid: &ReynoldsGrid,
        films: Vec<FilmSolution>,
    ) -> Result<Self, BearingError> {
        grid.validate()?;
        check_l_over_d(l_over_d)?;
        if films.len() != TABLE_NODES
            || films.iter().any(|f| {
                f.l_over_d != l_over_d || !(f.sommerfeld.is_finite() && f.sommerfeld > 0.0)
            })
        {
            return Err(out_of_range(
                "nodes",
                films.len() as f64,
                format!("{TABLE_NODES} solved nodes of L/D = {l_over_d} with a positive Sommerfeld number"),
            ));
        }
        let xs: Vec<f64> = films.iter().map(|f| logit(f.eccentricity)).collect();
        let ln_s: Vec<f64> = films.iter().map(|f| f.sommerfeld.ln()).collect();
        // S must fall strictly with e for the inverse to be unique; a coarse grid that
        // breaks it is refused rather than interpolated.
        if let Some(k) = (1..ln_s.len()).find(|&k| ln_s[k] >= ln_s[k - 1]) {
            return Err(out_of_range(
                "n_theta",
                grid.n_theta as f64,
                format!(
                    "a finer grid: Sommerfeld number not decreasing with eccentricity at e = {}",
                    films[k].eccentricity
                ),
            ));
        }
        let phi: Vec<f64> = films.iter().map(|f| f.attitude_angle).collect();
        let ratio: Vec<f64> = films
            .iter()
            .map(|f| f.mean_to_peak_pressure_ratio)
            .collect();
        let torque: Vec<f64> = films.iter().map(|f| f.friction_torque).collect();
        let neg_ln_s: Vec<f64> = ln_s.iter().map(|v| -v).collect();
        Ok(Self {
            l_over_d,
            grid: *grid,
            ln_s_of_x: Pchip::new(xs.clone(), ln_s),
            phi_of_x: Pchip::new(xs.clone(), phi),
            ratio_of_x: Pchip::new(xs.clone(), ratio),
            torque_of_x: Pchip::new(xs.clone(), torque),
            x_of_neg_ln_s: Pchip::new(neg_ln_s, xs),
            films,
        })
    }

    /// Length-to-diameter ratio of the table.
    pub fn l_over_d(&self) -> f64 {
        self.l_over_d
    }

    /// The grid the table was built on.
    pub fn grid(&self) -> &ReynoldsGrid {
        &self.grid
    }

    /// The Reynolds solutions at the table nodes, in increasing eccentricity.
    pub fn nodes(&self) -> &[FilmSolution] {
        &self.films
    }

    fn check_e(e: f64) -> Result<(), BearingError> {
        if !(e > 0.0 && e <= MAX_ECCENTRICITY) {
            return Err(out_of_range(
                "eccentricity",
                e,
                format!("(0, {MAX_ECCENTRICITY}]"),
            ));
        }
        Ok(())
    }

    /// Interpolated Sommerfeld number at eccentricity ratio `e` in (0, [`MAX_ECCENTRICITY`]].
    pub fn sommerfeld(&self, e: f64) -> Result<f64, BearingError> {
        Self::check_e(e)?;
        if e < TABLE_ECCENTRICITY_MIN {
            return Ok(self.small_e().0.value(e) / e);
        }
        Ok(self.ln_s_of_x.eval(logit(e)).exp())
    }

    /// Below the first node the film problem is linear in e (p* proportional to e, with a
    /// cavitation boundary that no longer moves): S e and the attitude angle are then
    /// linear in e. Both are continued by the secant through the first two nodes.
    fn small_e(&self) -> (Secant, Secant) {
        let (a, b) = (&self.films[0], &self.films[1]);
        (
            Secant::new(
                a.eccentricity,
                a.sommerfeld * a.eccentricity,
                b.eccentricity,
                b.sommerfeld * b.eccentricity,
            ),
            Secant::new(
                a.eccentricity,
                a.attitude_angle,
                b.eccentricity,
                b.attitude_angle,
            ),
        )
    }

    /// Interpolated attitude angle \[rad\] at `e`. As e -> 0 it tends to a limit that depends
    /// on L/D: 90 deg only for a short bearing; with the Reynolds condition the film spans
    /// more than 180 deg (Raimondi & Boyd: 85 deg at L/D = 1, 70.9 deg at L/D = infinity).
    pub fn attitude_angle(&self, e: f64) -> Result<f64, BearingError> {
        Self::check_e(e)?;
        Ok(self.attitude_unchecked(e))
    }

    fn attitude_unchecked(&self, e: f64) -> f64 {
        if e < TABLE_ECCENTRICITY_MIN {
            return self.small_e().1.value(e);
        }
        self.phi_of_x.eval(logit(e))
    }

    /// Interpolated mean-to-peak pressure ratio P / p_max at `e` (clamped to the first node
    /// below it).
    pub fn mean_to_peak_pressure_ratio(&self, e: f64) -> Result<f64, BearingError> {
        Self::check_e(e)?;
        Ok(self.ratio_of_x.eval(logit(e.max(TABLE_ECCENTRICITY_MIN))))
    }

    /// Interpolated journal friction torque in units of `eta omega R^3 L / c` at `e` in
    /// [0, [`MAX_ECCENTRICITY`]] ([`FilmSolution::friction_torque`]). Below the first node
    /// it is held at the first node's value: T* = 2 pi (1 + O(e^2)), 5e-5 off at e = 0.
    pub fn friction_torque_star(&self, e: f64) -> Result<f64, BearingError> {
        if !(0.0..=MAX_ECCENTRICITY).contains(&e) {
            return Err(out_of_range(
                "eccentricity",
                e,
                format!("[0, {MAX_ECCENTRICITY}]"),
            ));
        }
        Ok(self.torque_of_x.eval(logit(e.max(TABLE_ECCENTRICITY_MIN))))
    }

    /// Friction torque of the film on the journal [N m] under `load` (positive against the
    /// journal's rotation): T* eta omega R^3 L / c at the operating eccentricity; the power
    /// the bearing dissipates is this times the journal speed. A load the film cannot carry
    /// ([`BearingError::Overload`]) is given the torque at [`MAX_ECCENTRICITY`], the
    /// largest hydrodynamic value (the mixed friction beyond it is not modelled), and
    /// `overloaded` is set.
    pub fn friction_torque(
        &self,
        bearing: &JournalBearing,
        load: &BearingLoad,
    ) -> Result<BearingFriction, BearingError> {
        // The eccentricity alone: the attitude angle and the centre are not needed here.
        let (e, overloaded) = match self.eccentricity(bearing, load) {
            Ok((_, e)) => (e, false),
            Err(BearingError::Overload { .. }) => (MAX_ECCENTRICITY, true),
            Err(other) => return Err(other),
        };
        let r = 0.5 * bearing.diameter;
        let scale =
            load.viscosity * load.speed * r.powi(3) * bearing.length / bearing.radial_clearance;
        Ok(BearingFriction {
            eccentricity_ratio: e,
            torque: self.friction_torque_star(e)? * scale,
            overloaded,
        })
    }

    /// Eccentricity ratio for Sommerfeld number `s` (> 0; infinite gives 0). `Ok(None)` when `s` is below the
    /// Sommerfeld number at [`MAX_ECCENTRICITY`] (the load cannot be carried).
    pub fn eccentricity_for_sommerfeld(&self, s: f64) -> Result<Option<f64>, BearingError> {
        if s.is_nan() || s <= 0.0 {
            return Err(out_of_range("sommerfeld_number", s, "> 0"));
        }
        let s_first = self.films[0].sommerfeld;
        let s_last = self.films[self.films.len() - 1].sommerfeld;
        if s < s_last {
            return Ok(None);
        }
        if s >= s_first {
            if s.is_infinite() {
                return Ok(Some(0.0));
            }
            // S e = q0 + k (e - e0) (see `small_e`), solved for e.
            let q = self.small_e().0;
            let e = (q.y0 - q.slope * q.x0) / (s - q.slope);
            return Ok(Some(e.clamp(0.0, TABLE_ECCENTRICITY_MIN)));
        }
        Ok(Some(
            inv_logit(self.x_of_neg_ln_s.eval(-s.ln())).min(MAX_ECCENTRICITY),
        ))
    }

    /// The inverse problem: where the journal runs under `load` (thesis III.2.5 and Eq.
    /// 85-86), by interpolation in the table (no Reynolds solve).
    pub fn operating_point(
        &self,
        bearing: &JournalBearing,
        load: &BearingLoad,
    ) -> Result<BearingOperatingPoint, BearingError> {
        let (sommerfeld, e) = self.eccentricity(bearing, load)?;
        let c = bearing.radial_clearance;
        let phi = self.attitude_unchecked(e);
        // The journal centre is turned from the load line by the attitude angle in the
        // direction of rotation (Eq. 85-86: x = e c cos(beta + alpha)).
        let sense = match load.rotation {
            Rotation::CounterClockwise => 1.0,
            Rotation::Clockwise => -1.0,
        };
        let angle = load.direction + sense * phi;
        Ok(BearingOperatingPoint {
            sommerfeld,
            eccentricity_ratio: e,
            attitude_angle: phi,
            min_film_thickness: c * (1.0 - e),
            centre_angle: angle,
            centre_x: e * c * angle.cos(),
            centre_y: e * c * angle.sin(),
        })
    }

    /// The Sommerfeld number of `load` and the eccentricity ratio it runs at, the part of
    /// [`Self::operating_point`] that [`Self::friction_torque`] needs.
    fn eccentricity(
        &self,
        bearing: &JournalBearing,
        load: &BearingLoad,
    ) -> Result<(f64, f64), BearingError> {
        bearing.validate()?;
        load.validate()?;
        let rel = (bearing.length / bearing.diameter - self.l_over_d).abs() / self.l_over_d;
        if rel > 1e-9 {
            return Err(out_of_range(
                "length / diameter",
                bearing.length / bearing.diameter,
                format!("the L/D of the table, {}", self.l_over_d),
            ));
        }
        let r = 0.5 * bearing.diameter;
        let c = bearing.radial_clearance;
        let revs = load.speed / (2.0 * PI);
        let area = bearing.length * bearing.diameter;
        let mean_pressure = load.magnitude / area;
        let sommerfeld = if load.magnitude > 0.0 {
            (r / c).powi(2) * load.viscosity * revs / mean_pressure
        } else {
            f64::INFINITY
        };
        let e = match self.eccentricity_for_sommerfeld(sommerfeld)? {
            Some(e) => e,
            None => {
                let s_last = self.films[self.films.len() - 1].sommerfeld;
                let max_load = (r / c).powi(2) * load.viscosity * revs * area / s_last;
                return Err(BearingError::Overload {
                    load_n: load.magnitude,
                    speed_rad_s: load.speed,
                    viscosity_pa_s: load.viscosity,
                    max_eccentricity: MAX_ECCENTRICITY,
                    max_load_n: max_load,
                });
            }
        };
        Ok((sommerfeld, e))
    }
}

/// The friction of one bearing: the answer of [`BearingTable::friction_torque`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BearingFriction {
    /// Eccentricity ratio the torque was taken at.
    pub eccentricity_ratio: f64,
    /// Friction torque on the journal [N m], against its rotation.
    pub torque: f64,
    /// The load needed more than [`MAX_ECCENTRICITY`]; the torque is that at it.
    pub overloaded: bool,
}

/// Geometry of one plain journal bearing, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JournalBearing {
    /// Journal diameter D \[m\].
    pub diameter: f64,
    /// Bearing length L \[m\].
    pub length: f64,
    /// Radial clearance c \[m\].
    pub radial_clearance: f64,
}

impl JournalBearing {
    /// From the `[bearings]` section of the pump definition file, through its SI view.
    pub fn from_config(b: &crate::config::Bearings) -> Self {
        let si = b.si();
        Self {
            diameter: si.diameter,
            length: si.length,
            radial_clearance: si.radial_clearance,
        }
    }

    /// Length-to-diameter ratio L/D.
    pub fn l_over_d(&self) -> f64 {
        self.length / self.diameter
    }

    /// Check the geometry: positive, finite, c < R, L/D in range.
    pub fn validate(&self) -> Result<(), BearingError> {
        for (field, v) in [
            ("diameter", self.diameter),
            ("length", self.length),
            ("radial_clearance", self.radial_clearance),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(out_of_range(field, v, "> 0 m, finite"));
            }
        }
        if self.radial_clearance >= 0.05 * self.diameter {
            return Err(out_of_range(
                "radial_clearance",
                self.radial_clearance,
                format!(
                    "< 5 % of the diameter ({} m): a thin film",
                    0.05 * self.diameter
                ),
            ));
        }
        check_l_over_d(self.l_over_d())
    }
}

/// Sense of the journal rotation seen in the fixed (x, y) frame, z towards the viewer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rotation {
    /// Positive about +z.
    CounterClockwise,
    /// Negative about +z.
    Clockwise,
}

/// The load on one bearing and its running conditions, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BearingLoad {
    /// Magnitude of the radial force the journal puts on the film \[N\] (>= 0).
    pub magnitude: f64,
    /// Direction of that force in the fixed frame \[rad\], from +x towards +y.
    pub direction: f64,
    /// Journal speed [rad/s] (> 0); the sense is [`BearingLoad::rotation`].
    pub speed: f64,
    /// Rotation sense of the journal.
    pub rotation: Rotation,
    /// Dynamic viscosity of the film [Pa s] (> 0).
    pub viscosity: f64,
}

impl BearingLoad {
    fn validate(&self) -> Result<(), BearingError> {
        if !(self.magnitude >= 0.0 && self.magnitude.is_finite()) {
            return Err(out_of_range(
                "load magnitude",
                self.magnitude,
                ">= 0 N, finite",
            ));
        }
        if !self.direction.is_finite() {
            return Err(out_of_range(
                "load direction",
                self.direction,
                "finite (rad)",
            ));
        }
        if !(self.speed > 0.0 && self.speed.is_finite()) {
            return Err(out_of_range(
                "journal speed",
                self.speed,
                "> 0 rad/s (a hydrodynamic film needs rotation)",
            ));
        }
        if !(self.viscosity > 0.0 && self.viscosity.is_finite()) {
            return Err(out_of_range("viscosity", self.viscosity, "> 0 Pa s"));
        }
        Ok(())
    }
}

/// Where the journal runs: the answer of [`BearingTable::operating_point`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BearingOperatingPoint {
    /// Sommerfeld number of the load case (infinite at zero load).
    pub sommerfeld: f64,
    /// Eccentricity ratio e/c.
    pub eccentricity_ratio: f64,
    /// Attitude angle \[rad\], from the load line to the line of centres.
    pub attitude_angle: f64,
    /// Minimum film thickness c (1 - e) \[m\].
    pub min_film_thickness: f64,
    /// Direction of the journal centre from the bearing centre \[rad\], fixed frame.
    pub centre_angle: f64,
    /// Journal centre x relative to the bearing centre \[m\] (Eq. 85-86).
    pub centre_x: f64,
    /// Journal centre y relative to the bearing centre \[m\] (Eq. 85-86).
    pub centre_y: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pchip_reproduces_nodes_and_stays_monotone() {
        let x: Vec<f64> = (0..10).map(|k| k as f64 * 0.3).collect();
        let y: Vec<f64> = x.iter().map(|v| (-v).exp()).collect();
        let p = Pchip::new(x.clone(), y.clone());
        for (xi, yi) in x.iter().zip(&y) {
            assert!((p.eval(*xi) - yi).abs() < 1e-14);
        }
        let mut prev = f64::INFINITY;
        for k in 0..=270 {
            let v = p.eval(k as f64 * 0.01);
            assert!(v <= prev);
            assert!((v - (-(k as f64) * 0.01).exp()).abs() < 2e-3);
            prev = v;
        }
    }

    #[test]
    fn grid_and_inputs_are_validated() {
        let g = ReynoldsGrid {
            n_theta: 8,
            ..Default::default()
        };
        assert!(matches!(
            solve_reynolds(1.0, 0.5, &g),
            Err(BearingError::OutOfRange {
                field: "n_theta",
                ..
            })
        ));
        let g = ReynoldsGrid::default();
        assert!(solve_reynolds(1.0, 1.0, &g).is_err());
        assert!(solve_reynolds(0.05, 0.5, &g).is_err());
        let g = ReynoldsGrid {
            max_sweeps: 3,
            ..Default::default()
        };
        assert!(matches!(
            solve_reynolds(1.0, 0.5, &g),
            Err(BearingError::NotConverged { .. })
        ));
    }
}
