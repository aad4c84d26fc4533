//! The liquid's properties at atmospheric pressure against temperature: density, dynamic
//! viscosity and bulk modulus, each anchored at its 40 deg C value.
//!
//! - Density: linear volumetric thermal expansion from 15 deg C, rho(T) = rho_15 / (1 +
//!   alpha (T - 15 C)) (the volume correction of ISO 91 / ASTM D1250 to first order).
//! - Kinematic viscosity: the Walther line of ASTM D341 through the 40 and 100 deg C
//!   viscosities (`viscosity.rs`); the dynamic viscosity is rho(T) nu(T).
//! - Bulk modulus: beta_0(T) = beta_0(40 C) exp(-beta_K (T - 40 C)), the temperature law of
//!   the Tait equation's zero-pressure bulk modulus K_0 = K_00 exp(-beta_K T) (S. Bair, High
//!   Pressure Rheology for Quantitative Elastohydrodynamics, Elsevier 2007, ch. 3); its
//!   pressure coefficient K_l does not change with temperature.
//!
//! Each law is evaluated as the anchor value times the law's ratio between T and 40 deg C,
//! so at 40 deg C every property is its anchor value to the bit (the thesis's Table 4 state
//! for the reference pump) whatever rounding the laws carry.

use crate::config::{self, ViscositySpec};
use crate::viscosity::{nu100_from_vi, Walther, T100, T40};

/// 15 deg C in kelvin, the reference temperature of the density.
pub const T15: f64 = 288.15;
/// 0 deg C in kelvin.
pub const ZERO_CELSIUS: f64 = 273.15;

/// The temperature laws of one liquid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThermalLaw {
    /// Density, dynamic viscosity and bulk modulus at 40 deg C (the anchor).
    rho_40: f64,
    mu_40: f64,
    beta_40: f64,
    /// alpha [1/K].
    expansion: f64,
    /// beta_K [1/K].
    bulk_coefficient: f64,
    /// The viscosity's Walther line; None for a viscosity that does not change.
    walther: Option<Walther>,
    /// The line's kinematic viscosity at 40 deg C (the anchor of the ratio; computed once,
    /// the viscosity is evaluated at every step of a warm-up).
    nu_40: f64,
}

impl ThermalLaw {
    /// The laws of a `[fluid]` section (validated: the viscosity index has a solution).
    pub fn from_config(f: &config::Fluid) -> Self {
        let rho_40 = f.density_40c();
        let (mu_40, walther) = match f.viscosity_spec() {
            ViscositySpec::Fixed => (f.viscosity_pa_s, None),
            ViscositySpec::Kinematic { nu40, nu100 } => (
                rho_40 * nu40 * 1e-6,
                Some(Walther::through(T40, nu40, T100, nu100)),
            ),
            ViscositySpec::Index { nu40, vi } => {
                let mu_40 = if f.grade.is_some() {
                    rho_40 * nu40 * 1e-6
                } else {
                    f.viscosity_pa_s
                };
                let walther = nu100_from_vi(nu40, vi).map(|y| Walther::through(T40, nu40, T100, y));
                (mu_40, walther)
            }
        };
        let dependent = f.temperature_dependent;
        Self {
            rho_40,
            mu_40,
            beta_40: config::units::BAR.to_si(f.bulk_modulus_bar),
            expansion: if dependent {
                f.thermal_expansion_per_k
            } else {
                0.0
            },
            bulk_coefficient: if dependent {
                f.bulk_modulus_temperature_coefficient_per_k
            } else {
                0.0
            },
            nu_40: walther.map_or(0.0, |w| w.nu(T40)),
            walther,
        }
    }

    /// Liquid density at atmospheric pressure [kg/m3] at `t` [K].
    pub fn density(&self, t: f64) -> f64 {
        let a = self.expansion;
        self.rho_40 * ((1.0 + a * (T40 - T15)) / (1.0 + a * (t - T15)))
    }

    /// Kinematic viscosity [m2/s] at `t` [K].
    pub fn kinematic_viscosity(&self, t: f64) -> f64 {
        self.viscosity(t) / self.density(t)
    }

    /// Dynamic viscosity at atmospheric pressure [Pa s] at `t` [K].
    pub fn viscosity(&self, t: f64) -> f64 {
        match &self.walther {
            None => self.mu_40 * (self.density(t) / self.rho_40),
            Some(w) => self.mu_40 * ((self.density(t) * w.nu(t)) / (self.rho_40 * self.nu_40)),
        }
    }

    /// Liquid bulk modulus at zero gauge pressure \[Pa\] at `t` [K].
    pub fn bulk_modulus(&self, t: f64) -> f64 {
        self.beta_40 * (-self.bulk_coefficient * (t - T40)).exp()
    }

    /// The Walther line of the viscosity (None when it does not change with temperature).
    pub fn walther(&self) -> Option<&Walther> {
        self.walther.as_ref()
    }
}
