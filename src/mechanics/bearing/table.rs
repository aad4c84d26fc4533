//! The bearing table of one L/D: Sommerfeld number and attitude angle against eccentricity
//! ratio, and its inverse for the operating point.

use super::interpolation::{inv_logit, logit, Pchip, Secant};
use super::reynolds::{solve_reynolds_from, FilmSolution, ReynoldsGrid};
use super::*;
use std::f64::consts::PI;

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
