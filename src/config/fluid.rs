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

use super::check_range;
use crate::error::ConfigError;
use serde::{Deserialize, Serialize};

/// `[fluid]`: the working fluid (defaults: thesis Table 4, near ISO VG 46, at 40 C, viscosity
/// index 100).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Fluid {
    /// Liquid density at atmospheric pressure and 40 deg C [kg/m3]. Default 851 (Table 4).
    pub density_kg_m3: f64,
    /// Liquid density at atmospheric pressure and 15 deg C [kg/m3], instead of
    /// `density_kg_m3`. Default: not given.
    pub density_15c_kg_m3: Option<f64>,
    /// Volumetric thermal expansion coefficient alpha of the liquid, rho(T) = rho_15 / (1 +
    /// alpha (T - 15 C)) [1/K]. Default 7e-4 (mineral oils: 6.5e-4 to 7.5e-4).
    pub thermal_expansion_per_k: f64,
    /// Dynamic viscosity at 40 deg C [Pa s]. Default 0.03763 (Table 4: 44.2 mm2/s with its
    /// density). Leave it out with `grade` or the kinematic viscosities.
    pub viscosity_pa_s: f64,
    /// ISO 3448 viscosity grade, e.g. "ISO VG 46" (its midpoint viscosity at 40 deg C).
    /// Default: not given (the viscosity is `viscosity_pa_s`).
    pub grade: Option<String>,
    /// Viscosity index (ASTM D2270), with `grade` or `viscosity_pa_s`: fixes the 100 deg C
    /// viscosity. Default 100 (the thesis names an ISO VG 46 HL oil and no index).
    pub viscosity_index: f64,
    /// Kinematic viscosity at 40 deg C [mm2/s], with `kinematic_viscosity_100c_mm2_s`
    /// (instead of a grade or `viscosity_pa_s`). Default: not given.
    pub kinematic_viscosity_40c_mm2_s: Option<f64>,
    /// Kinematic viscosity at 100 deg C [mm2/s]. Default: not given.
    pub kinematic_viscosity_100c_mm2_s: Option<f64>,
    /// Whether the properties follow the temperature (true) or are the 40 deg C state at
    /// every temperature (false: one fixed fluid, the former behaviour). Default true.
    pub temperature_dependent: bool,
    /// Fluid temperature [deg C]: of the liquid and of the released gas (ideal gas,
    /// isothermal). Default 40 (Table 4: 313.15 K).
    pub temperature_c: f64,
    /// Liquid bulk modulus at zero gauge pressure and 40 deg C, beta_0 \[bar\]. Default 11000.
    pub bulk_modulus_bar: f64,
    /// Temperature coefficient beta_K of the bulk modulus, beta_0(T) = beta_0(40 C)
    /// exp(-beta_K (T - 40 C)) [1/K]. Default 6.5e-3 (Bair's Tait parameters of mineral
    /// oils: 6e-3 to 7e-3).
    pub bulk_modulus_temperature_coefficient_per_k: f64,
    /// Linear bulk-modulus pressure coefficient K_l (beta = beta_0 + K_l p) [-]. Default 9.
    pub bulk_modulus_pressure_coefficient: f64,
    /// Volume fraction of undissolved air at atmospheric pressure [-]. Default 1e-3.
    pub air_volume_fraction: f64,
    /// Vapour (saturation) pressure, absolute \[bar\]. Default 1e-6 (Table 4). The gas
    /// bubbles hold saturated vapour: the mixture pressure stays above it (`fluid.rs`).
    pub vapour_pressure_bar: f64,
    /// Mass of gas dissolved in the oil per mass of oil when saturated [-]. Default 2.94e-5
    /// (Table 4); released in equilibrium below the saturation pressure (Henry's law).
    pub dissolved_gas_mass_fraction: f64,
    /// Gas saturation pressure: the absolute pressure at which that gas content is the
    /// equilibrium one (Table 4's dissolved-gas reference pressure) \[bar\]. Default 0.25.
    pub dissolved_gas_reference_pressure_bar: f64,
    /// Viscosity-pressure coefficient alpha of the Barus law mu = mu_0 exp(alpha p) [1/bar].
    /// Default 0 (Table 4 gives a constant viscosity).
    pub viscosity_pressure_coefficient_per_bar: f64,
}

/// `viscosity_pa_s`'s default (Table 4), to tell whether a file sets it beside a grade.
pub const TABLE4_VISCOSITY_PA_S: f64 = 0.03763;

impl Default for Fluid {
    fn default() -> Self {
        Self {
            density_kg_m3: 851.0,
            density_15c_kg_m3: None,
            thermal_expansion_per_k: 7e-4,
            viscosity_pa_s: TABLE4_VISCOSITY_PA_S,
            grade: None,
            viscosity_index: 100.0,
            kinematic_viscosity_40c_mm2_s: None,
            kinematic_viscosity_100c_mm2_s: None,
            temperature_dependent: true,
            temperature_c: 40.0,
            bulk_modulus_bar: 11000.0,
            bulk_modulus_temperature_coefficient_per_k: 6.5e-3,
            bulk_modulus_pressure_coefficient: 9.0,
            air_volume_fraction: 1e-3,
            vapour_pressure_bar: 1e-6,
            dissolved_gas_mass_fraction: 2.94e-5,
            dissolved_gas_reference_pressure_bar: 0.25,
            viscosity_pressure_coefficient_per_bar: 0.0,
        }
    }
}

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
            Some(g) => crate::fluid::viscosity::iso_vg(g).unwrap_or(f64::NAN),
            None => self.viscosity_pa_s / self.density_40c() * 1e6,
        };
        ViscositySpec::Index {
            nu40,
            vi: self.viscosity_index,
        }
    }

    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
        check_range("fluid.density_kg_m3", self.density_kg_m3, 500.0, 2000.0)?;
        if let Some(rho_15) = self.density_15c_kg_m3 {
            check_range("fluid.density_15c_kg_m3", rho_15, 500.0, 2000.0)?;
            if self.density_kg_m3 != Self::default().density_kg_m3 {
                return Err(conflict(
                    "fluid.density_15c_kg_m3",
                    crate::config::number(rho_15),
                    "give either `density_kg_m3` (at 40 deg C) or `density_15c_kg_m3`, not both",
                ));
            }
        }
        check_range(
            "fluid.thermal_expansion_per_k",
            self.thermal_expansion_per_k,
            0.0,
            2e-3,
        )?;
        // From light fuels (0.5 mPa s) to heavy gear oils.
        check_range("fluid.viscosity_pa_s", self.viscosity_pa_s, 1e-4, 10.0)?;
        let by_viscosity = self.viscosity_pa_s != TABLE4_VISCOSITY_PA_S;
        let kinematic = (
            self.kinematic_viscosity_40c_mm2_s,
            self.kinematic_viscosity_100c_mm2_s,
        );
        if let Some(g) = &self.grade {
            if crate::fluid::viscosity::iso_vg(g).is_none() {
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
            (Some(nu40), Some(nu100)) => {
                check_range("fluid.kinematic_viscosity_40c_mm2_s", nu40, 2.0, 1e5)?;
                check_range("fluid.kinematic_viscosity_100c_mm2_s", nu100, 2.0, nu40)?;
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
        check_range("fluid.viscosity_index", self.viscosity_index, 0.0, 400.0)?;
        if let ViscositySpec::Index { nu40, vi } = self.viscosity_spec() {
            if crate::fluid::viscosity::nu100_from_vi(nu40, vi).is_none() {
                return Err(conflict(
                    "fluid.viscosity_index",
                    crate::config::number(vi),
                    "no oil of this 40 deg C viscosity has this index with at least 2 mm2/s at \
                     100 deg C (ASTM D2270's range)",
                ));
            }
        }
        check_range(
            "fluid.temperature_c",
            self.temperature_c,
            TEMPERATURE_RANGE_C.0,
            TEMPERATURE_RANGE_C.1,
        )?;
        check_range("fluid.bulk_modulus_bar", self.bulk_modulus_bar, 1000.0, 1e6)?;
        check_range(
            "fluid.bulk_modulus_temperature_coefficient_per_k",
            self.bulk_modulus_temperature_coefficient_per_k,
            0.0,
            0.02,
        )?;
        check_range(
            "fluid.bulk_modulus_pressure_coefficient",
            self.bulk_modulus_pressure_coefficient,
            0.0,
            20.0,
        )?;
        check_range(
            "fluid.air_volume_fraction",
            self.air_volume_fraction,
            0.0,
            0.2,
        )?;
        check_range(
            "fluid.vapour_pressure_bar",
            self.vapour_pressure_bar,
            0.0,
            0.5,
        )?;
        check_range(
            "fluid.dissolved_gas_mass_fraction",
            self.dissolved_gas_mass_fraction,
            0.0,
            1e-2,
        )?;
        // Above the vapour pressure, so that the gas comes out of solution before the
        // liquid boils.
        check_range(
            "fluid.dissolved_gas_reference_pressure_bar",
            self.dissolved_gas_reference_pressure_bar,
            self.vapour_pressure_bar,
            50.0,
        )?;
        check_range(
            "fluid.viscosity_pressure_coefficient_per_bar",
            self.viscosity_pressure_coefficient_per_bar,
            0.0,
            0.01,
        )?;
        Ok(())
    }
}
