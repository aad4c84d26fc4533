//! `[fluid]`: the working fluid and its temperature laws (`crate::fluid` evaluates them).
//!
//! The oil is given in one of three ways:
//! - by grade: `grade = "ISO VG 46"` with `viscosity_index` (default 100): the 40 deg C
//!   viscosity is the grade's midpoint (ISO 3448), the 100 deg C one follows from the index
//!   (ASTM D2270);
//! - by data: `kinematic_viscosity_40c_mm2_s` and `kinematic_viscosity_100c_mm2_s`;
//! - by its state at 40 deg C, `viscosity_pa_s` and `density_kg_m3` (the thesis's Table 4
//!   values by default), with `viscosity_index` for the slope of its viscosity, or with
//!   `temperature_dependent = false` for one fixed state at every temperature.
//!
//! Between and beyond the two reference temperatures the viscosity follows the Walther line
//! of ASTM D341; the density a linear thermal expansion from `density_15c_kg_m3` (or from the
//! 40 deg C density); the bulk modulus an exponential decrease with temperature (Bair's form
//! of the Tait equation's K_0(T)). `temperature_c` is the fluid's temperature in the
//! simulation.
//!
//! Each key is declared once below ([`pump_section!`]: name, unit, default, range, meaning,
//! and for the fluid parameters of GearPump.fmu their name and value reference); the rules
//! that tie keys together (one way of giving the oil, not two) follow in
//! [`Fluid::validate`].

use super::keys::{pump_section, Range::Depends, Range::Within};
use super::units::{BAR, PER_BAR};
use crate::error::ConfigError;

pump_section! {
    /// `[fluid]`: the working fluid (defaults: thesis Table 4, near ISO VG 46, at 40 C,
    /// viscosity index 100).
    section Fluid in "[fluid]" at fluid, impl Default {
        /// Liquid density at atmospheric pressure and 40 deg C (thesis Table 4).
        density_kg_m3: f64 [default = 851.0], in "kg/m3", range Within(500.0, 2000.0),
            fmu 100 "fluid.rho";
        /// Or: the liquid density at atmospheric pressure and 15 deg C, instead of
        /// `density_kg_m3`.
        density_15c_kg_m3: Option<f64> [optional = "none"], in "kg/m3",
            range Within(500.0, 2000.0);
        /// Volumetric thermal expansion coefficient alpha of the liquid, rho(T) = rho_15 /
        /// (1 + alpha (T - 15 C)) (mineral oils: 6.5e-4 to 7.5e-4).
        thermal_expansion_per_k: f64 [default = 7e-4], in "1/K", range Within(0.0, 2e-3);
        /// Dynamic viscosity at atmospheric pressure and 40 deg C (Table 4: 44.2 mm2/s with
        /// its density); left out with `grade` or the kinematic viscosities.
        // From light fuels (0.5 mPa s) to heavy gear oils.
        viscosity_pa_s: f64 [default = TABLE4_VISCOSITY_PA_S], in "Pa.s",
            range Within(1e-4, 10.0), fmu 101 "fluid.mu";
        /// Or: an ISO 3448 viscosity grade, e.g. "ISO VG 46" (its midpoint viscosity at 40
        /// deg C), instead of `viscosity_pa_s`.
        grade: Option<String> [optional = "none"];
        /// Viscosity index (ASTM D2270), with `grade` or `viscosity_pa_s`: fixes the 100 deg
        /// C viscosity (the thesis names an ISO VG 46 HL oil and no index).
        viscosity_index: f64 [default = 100.0], range Within(0.0, 400.0);
        /// Or: the kinematic viscosity at 40 deg C, with `kinematic_viscosity_100c_mm2_s`
        /// (the two points of the ASTM D341 line), instead of a grade or `viscosity_pa_s`.
        kinematic_viscosity_40c_mm2_s: Option<f64> [optional = "none"], in "mm2/s",
            range Within(2.0, 1e5);
        /// The kinematic viscosity at 100 deg C, with `kinematic_viscosity_40c_mm2_s`.
        kinematic_viscosity_100c_mm2_s: Option<f64> [optional = "none"], in "mm2/s",
            range Depends(
                |f| (2.0, f.kinematic_viscosity_40c_mm2_s.unwrap_or(1e5)),
                "2 .. kinematic_viscosity_40c_mm2_s"
            );
        /// Whether the properties follow the temperature (true) or are the 40 deg C state
        /// at every temperature (false: one fixed fluid).
        temperature_dependent: bool [default = true];
        /// Fluid temperature: of the liquid and of the released gas (ideal gas,
        /// isothermal; Table 4: 313.15 K).
        temperature_c: f64 [default = 40.0], in "deg C",
            range Within(TEMPERATURE_RANGE_C.0, TEMPERATURE_RANGE_C.1);
        /// Liquid bulk modulus at zero gauge pressure and 40 deg C, beta_0.
        bulk_modulus_bar: f64 [default = 11000.0], unit BAR => bulk_modulus,
            range Within(1000.0, 1e6), fmu 102 "fluid.beta0";
        /// Temperature coefficient beta_K of the bulk modulus, beta_0(T) = beta_0(40 C)
        /// exp(-beta_K (T - 40 C)) (Bair's Tait parameters of mineral oils: 6e-3 to 7e-3).
        bulk_modulus_temperature_coefficient_per_k: f64 [default = 6.5e-3], in "1/K",
            range Within(0.0, 0.02);
        /// Bulk-modulus pressure coefficient K_l (beta = beta_0 + K_l p).
        bulk_modulus_pressure_coefficient: f64 [default = 9.0], range Within(0.0, 20.0),
            fmu 103 "fluid.K_beta";
        /// Volume fraction of undissolved air at atmospheric pressure.
        air_volume_fraction: f64 [default = 1e-3], range Within(0.0, 0.2),
            fmu 104 "fluid.air_fraction";
        /// Vapour (saturation) pressure, absolute (Table 4): the gas bubbles hold saturated
        /// vapour, and the mixture pressure stays above it.
        vapour_pressure_bar: f64 [default = 1e-6], unit BAR => vapour_pressure,
            range Within(0.0, 0.5), fmu 105 "fluid.p_vapour";
        /// Mass of gas dissolved per mass of oil at saturation (Table 4), released in
        /// equilibrium (Henry's law) below the gas saturation pressure.
        dissolved_gas_mass_fraction: f64 [default = 2.94e-5], range Within(0.0, 1e-2),
            fmu 107 "fluid.gas_fraction";
        /// Gas saturation pressure, absolute: the pressure at which that gas content is the
        /// equilibrium one (Table 4's dissolved-gas reference pressure).
        // Above the vapour pressure, so that the gas comes out of solution before the
        // liquid boils.
        dissolved_gas_reference_pressure_bar: f64 [default = 0.25],
            unit BAR => dissolved_gas_reference_pressure,
            range Depends(|f| (f.vapour_pressure_bar, 50.0), "vapour_pressure_bar .. 50"),
            fmu 108 "fluid.p_gas_sat";
        /// Viscosity-pressure coefficient alpha of the Barus law mu = mu_0 exp(alpha p)
        /// (Table 4 gives a constant viscosity).
        viscosity_pressure_coefficient_per_bar: f64 [default = 0.0],
            unit PER_BAR => viscosity_pressure_coefficient, range Within(0.0, 0.01),
            fmu 106 "fluid.alpha_mu";
    }
}

/// `viscosity_pa_s`'s default (Table 4), to tell whether a file sets it beside a grade.
pub const TABLE4_VISCOSITY_PA_S: f64 = 0.03763;

/// Lowest and highest fluid temperature the laws are used at [deg C].
pub const TEMPERATURE_RANGE_C: (f64, f64) = (-40.0, 200.0);

/// How the viscosity's temperature law is given (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ViscositySpec {
    /// Kinematic viscosities at 40 and 100 deg C [mm2/s].
    Kinematic { nu40: f64, nu100: f64 },
    /// The 40 deg C kinematic viscosity [mm2/s] and the viscosity index.
    Index { nu40: f64, vi: f64 },
    /// `viscosity_pa_s` at every temperature.
    Fixed,
}

fn conflict(field: &str, value: String, allowed: &str) -> ConfigError {
    ConfigError::OutOfRange {
        location: String::new(),
        field: field.to_string(),
        value,
        allowed: allowed.to_string(),
    }
}

impl Fluid {
    /// The liquid density at 40 deg C and atmospheric pressure [kg/m3], from whichever of
    /// `density_kg_m3` and `density_15c_kg_m3` is given.
    pub fn density_40c(&self) -> f64 {
        match self.density_15c_kg_m3 {
            Some(rho_15) => rho_15 / (1.0 + self.thermal_expansion_per_k * 25.0),
            None => self.density_kg_m3,
        }
    }

    /// The viscosity's temperature law as the file gives it.
    pub fn viscosity_spec(&self) -> ViscositySpec {
        if !self.temperature_dependent {
            return ViscositySpec::Fixed;
        }
        if let (Some(nu40), Some(nu100)) = (
            self.kinematic_viscosity_40c_mm2_s,
            self.kinematic_viscosity_100c_mm2_s,
        ) {
            return ViscositySpec::Kinematic { nu40, nu100 };
        }
        let nu40 = match &self.grade {
            Some(g) => crate::viscosity::iso_vg(g).unwrap_or(f64::NAN),
            None => self.viscosity_pa_s / self.density_40c() * 1e6,
        };
        ViscositySpec::Index {
            nu40,
            vi: self.viscosity_index,
        }
    }

    /// Every key within its declared range, then the rules between keys: the oil given one
    /// way (a grade, the two kinematic viscosities, or `viscosity_pa_s`), one density, and
    /// an index that some oil of that 40 deg C viscosity has.
    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
        self.check_keys("fluid")?;
        if let Some(rho_15) = self.density_15c_kg_m3 {
            if self.density_kg_m3 != Self::default().density_kg_m3 {
                return Err(conflict(
                    "fluid.density_15c_kg_m3",
                    crate::config::number(rho_15),
                    "give either `density_kg_m3` (at 40 deg C) or `density_15c_kg_m3`, not both",
                ));
            }
        }
        let by_viscosity = self.viscosity_pa_s != TABLE4_VISCOSITY_PA_S;
        let kinematic = (
            self.kinematic_viscosity_40c_mm2_s,
            self.kinematic_viscosity_100c_mm2_s,
        );
        if let Some(g) = &self.grade {
            if crate::viscosity::iso_vg(g).is_none() {
                return Err(conflict(
                    "fluid.grade",
                    format!("\"{g}\""),
                    "an ISO 3448 grade, \"ISO VG 2\" .. \"ISO VG 3200\" (2, 3, 5, 7, 10, 15, 22, \
                     32, 46, 68, 100, 150, 220, 320, 460, 680, 1000, 1500, 2200, 3200)",
                ));
            }
            if by_viscosity || kinematic.0.is_some() || kinematic.1.is_some() {
                return Err(conflict(
                    "fluid.grade",
                    format!("\"{g}\""),
                    "give the oil by one of `grade`, the kinematic viscosities at 40 and 100 deg \
                     C, or `viscosity_pa_s`",
                ));
            }
        }
        match kinematic {
            (Some(_), Some(_)) => {
                if by_viscosity {
                    return Err(conflict(
                        "fluid.viscosity_pa_s",
                        crate::config::number(self.viscosity_pa_s),
                        "give either `viscosity_pa_s` or the kinematic viscosities, not both",
                    ));
                }
            }
            (None, None) => {}
            (Some(v), None) | (None, Some(v)) => {
                let field = if kinematic.0.is_some() {
                    "fluid.kinematic_viscosity_40c_mm2_s"
                } else {
                    "fluid.kinematic_viscosity_100c_mm2_s"
                };
                return Err(conflict(
                    field,
                    crate::config::number(v),
                    "give both kinematic viscosities, at 40 and at 100 deg C",
                ));
            }
        }
        if let ViscositySpec::Index { nu40, vi } = self.viscosity_spec() {
            if crate::viscosity::nu100_from_vi(nu40, vi).is_none() {
                return Err(conflict(
                    "fluid.viscosity_index",
                    crate::config::number(vi),
                    "no oil of this 40 deg C viscosity has this index with at least 2 mm2/s at \
                     100 deg C (ASTM D2270's range)",
                ));
            }
        }
        Ok(())
    }
}
