//! The steady film of a full plain journal bearing: the dimensionless Reynolds equation in
//! the Vogelpohl form solved by projected SOR, and the loads, flows and friction of the film.

use super::{check_l_over_d, out_of_range, BearingError};
use std::f64::consts::PI;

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
    let film = Film::new(l_over_d, eccentricity, grid)?;
    let len = (film.na + 1) * film.row;
    let mut m = match initial {
        Some(init) if init.len() == len => init.to_vec(),
        _ => vec![0.0; len],
    };
    // Dirichlet nodes: theta = 0 (supply line, the periodic neighbour of i = nt - 1) and the
    // edge row j = na.
    for j in 0..=film.na {
        m[j * film.row] = 0.0;
    }
    for i in 0..film.nt {
        m[film.na * film.row + i] = 0.0;
    }
    let sweeps = film.relax(&mut m, l_over_d, eccentricity, grid)?;
    Ok((film.solution(&m, l_over_d, eccentricity, sweeps), m))
}

/// The discretised film of one solve: grid steps, the coefficients of Eq. 83-84 and the
/// film thickness per column.
struct Film {
    nt: usize,
    na: usize,
    /// Values per row of the field (`nt`).
    row: usize,
    dtheta: f64,
    dy: f64,
    /// (R/L)^2 of Eq. 77.
    k: f64,
    c1: f64,
    c2: f64,
    /// h* per column.
    h: Vec<f64>,
    /// G of Eq. 81 per column.
    g: Vec<f64>,
    /// 1 / denominator of Eq. 83 per column.
    inv_diag: Vec<f64>,
}

impl Film {
    fn new(l_over_d: f64, e: f64, grid: &ReynoldsGrid) -> Result<Self, BearingError> {
        let nt = grid.n_theta;
        let na = grid.n_axial;
        let dtheta = 2.0 * PI / nt as f64;
        // y* = y / L spans [-1/2, 1/2]; the half width [0, 1/2] is solved (Eq. 76).
        let dy = 0.5 / na as f64;
        // (R/L)^2 of Eq. 77, R/L = 1 / (2 L/D).
        let k = (0.5 / l_over_d).powi(2);
        // Eq. 84.
        let c1 = 1.0 / (dtheta * dtheta);
        let c2 = k / (dy * dy);

        // h* = 1 + e cos(theta) depends on theta only: F and G (Eq. 80-81) per column, with
        // the exact derivatives of h*.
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
            // Denominator of Eq. 83. The thesis prints 2 C1 + 2 C2 + F; the (R/L)^2 factor
            // of the axial term belongs to C2 here (c2 = (R/L)^2 / dy*^2), as in its
            // numerator.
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
        Ok(Film {
            nt,
            na,
            row: nt,
            dtheta,
            dy,
            k,
            c1,
            c2,
            h,
            g,
            inv_diag,
        })
    }

    /// Projected SOR sweeps on the Vogelpohl field `m` until the largest change of a sweep
    /// is below the grid's tolerance times the largest value; the sweeps taken.
    fn relax(
        &self,
        m: &mut [f64],
        l_over_d: f64,
        eccentricity: f64,
        grid: &ReynoldsGrid,
    ) -> Result<usize, BearingError> {
        let (nt, na, row) = (self.nt, self.na, self.row);
        let (c1, c2, g, inv_diag) = (self.c1, self.c2, &self.g, &self.inv_diag);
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
                    let gs =
                        (c1 * (east + west) + c2 * (m[up + i] + m[down + i]) - g[i]) * inv_diag[i];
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
                return Ok(sweeps);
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
    }

    /// p* = M / h*^1.5 (Eq. 78) at node (i, j); zero on the supply line and the edge.
    fn p_star(&self, m: &[f64], i: usize, j: usize) -> f64 {
        if i == 0 || i >= self.nt || j >= self.na {
            0.0
        } else {
            m[j * self.row + i] / self.h[i].powf(1.5)
        }
    }

    /// Load components (along, normal to the line of centres) and the largest node
    /// (p*, i, j). Trapezoidal rule over theta (periodic, p = 0 at theta = 0) and over the
    /// half width (the edge row is zero, the mid-plane row has half weight), doubled for
    /// the full width.
    fn loads(&self, m: &[f64]) -> (f64, f64, (f64, usize, usize)) {
        let (nt, na, row, dtheta, h) = (self.nt, self.na, self.row, self.dtheta, &self.h);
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
        along *= 2.0 * dtheta * self.dy;
        normal *= 2.0 * dtheta * self.dy;
        (along, normal, (peak, peak_i, peak_j))
    }

    /// Peak pressure and its angle: parabola through the largest node (`peak_i`, `peak_j`)
    /// and its circumferential neighbours (the maximum is at the mid-plane by symmetry,
    /// peak_j = 0 in practice).
    fn peak(&self, m: &[f64], peak_i: usize, peak_j: usize) -> (f64, f64) {
        let p_at = |i: usize| -> f64 {
            if i == 0 || i >= self.nt {
                0.0
            } else {
                m[peak_j * self.row + i] / self.h[i].powf(1.5)
            }
        };
        let (a, b, c) = (p_at(peak_i - 1), p_at(peak_i), p_at(peak_i + 1));
        let denom = a - 2.0 * b + c;
        if denom < 0.0 {
            let s = 0.5 * (a - c) / denom;
            (b - 0.25 * (a - c) * s, (peak_i as f64 + s) * self.dtheta)
        } else {
            (b, peak_i as f64 * self.dtheta)
        }
    }

    /// Inflow at the supply line `Q / (R c N L)` and side leakage of both edges, same unit.
    fn flows(&self, m: &[f64]) -> (f64, f64) {
        let (nt, na, dtheta, dy, h) = (self.nt, self.na, self.dtheta, self.dy, &self.h);
        // Inflow at the supply line (theta = 0, p* = 0 there): per unit width (in units of
        // U c) h*/2 - (h*^3 / 2) dp*/dtheta, the derivative one-sided of second order;
        // Q / (R c N L) = 2 pi x its mean over the width (U = 2 pi N R).
        let mut inflow = 0.0;
        for j in 0..na {
            let w = if j == 0 { 0.5 } else { 1.0 };
            let dp = (4.0 * self.p_star(m, 1, j) - self.p_star(m, 2, j)) / (2.0 * dtheta);
            inflow += w * (0.5 * h[0] - 0.5 * h[0].powi(3) * dp);
        }
        // Mean over the full width: the half-width trapezoid sum times dy* over 1/2, and
        // the edge node (j = na, where dp/dtheta = 0) at half weight.
        inflow = 2.0 * PI * 2.0 * dy * (inflow + 0.5 * 0.5 * h[0]);
        // Side leakage, both edges: Q_s / (R c N L) = 2 pi (R/L)^2 int h*^3 (-dp*/dy*)
        // dtheta at y* = 1/2, the derivative one-sided of second order (p* = 0 at the edge).
        let side: f64 = (1..nt)
            .map(|i| {
                h[i].powi(3) * (4.0 * self.p_star(m, i, na - 1) - self.p_star(m, i, na - 2))
                    / (2.0 * dy)
            })
            .sum();
        (inflow, 2.0 * PI * self.k * side * dtheta)
    }

    /// What the converged field `m` gives.
    fn solution(&self, m: &[f64], l_over_d: f64, eccentricity: f64, sweeps: usize) -> FilmSolution {
        let (along, normal, (_, peak_i, peak_j)) = self.loads(m);
        let w_star = along.hypot(normal);
        let (peak_pressure, peak_angle) = self.peak(m, peak_i, peak_j);
        let film_nodes = (1..self.nt).filter(|&i| m[i] > 0.0).count();
        let friction_torque = friction_torque_star(eccentricity, normal);
        let (inflow, side_flow) = self.flows(m);
        // P = W/(L D) = 3 eta omega R^2 w*/c^2 and p_max = 6 eta omega R^2 p*_max / c^2.
        let ratio = if peak_pressure > 0.0 {
            w_star / (2.0 * peak_pressure)
        } else {
            0.0
        };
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
            film_extent: film_nodes as f64 * self.dtheta,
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
        }
    }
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
