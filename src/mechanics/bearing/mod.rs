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

//!
//! Files: [`reynolds`] the film solution, [`table`] the table and its inverse,
//! `interpolation` the monotone cubics it interpolates with.

mod interpolation;
mod reynolds;
mod table;

pub use reynolds::{
    friction_torque_star, solve_reynolds, solve_reynolds_from, FilmSolution, ReynoldsGrid,
};
pub use table::BearingTable;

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

pub(super) fn out_of_range(
    field: &'static str,
    value: f64,
    allowed: impl Into<String>,
) -> BearingError {
    BearingError::OutOfRange {
        field,
        value,
        allowed: allowed.into(),
    }
}

pub(super) fn check_l_over_d(l_over_d: f64) -> Result<(), BearingError> {
    if !(L_OVER_D_MIN..=L_OVER_D_MAX).contains(&l_over_d) {
        return Err(out_of_range(
            "l_over_d",
            l_over_d,
            format!("[{L_OVER_D_MIN}, {L_OVER_D_MAX}]"),
        ));
    }
    Ok(())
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
    use super::interpolation::Pchip;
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
