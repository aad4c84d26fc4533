//! Parameters of the delivery line, declared in one place, and their validation.
//!
//! Everything is SI. The defaults describe the thesis's pressure-ripple rig (chapter IV.4.2:
//! "a rigid duct with a fixed orifice" of 1.72 mm, high-frequency transducer P3). The thesis
//! does not give the duct's length, bore or wall: the defaults below for those (1 m of
//! 10 mm bore steel tube with a 2 mm wall, transducer 0.1 m from the pump) are assumptions
//! of this project, stated as such in each field's documentation.

use thiserror::Error;

/// An invalid line parameter or an unusable saved state.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum LineError {
    /// A parameter outside its allowed range.
    #[error("delivery line: `{field}` = {value} is out of range: {allowed}")]
    OutOfRange {
        field: String,
        value: String,
        allowed: String,
    },
    /// A byte string that is not a saved state of this line.
    #[error("delivery line: cannot restore state: {0}")]
    BadState(String),
}

/// What terminates the line at the far end (away from the pump).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FarEnd {
    /// A fixed sharp-edged orifice discharging to the tank pressure, turbulent law
    /// Q = Cd A_o sqrt(2 dp / rho) (thesis Eq. 2 with a constant Cd).
    Orifice,
    /// The line opens into a reservoir held at the tank pressure ("open" end).
    Pressure,
    /// A dead end: no flow leaves the line.
    Closed,
}

/// How wall shear is modelled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FrictionModel {
    /// No wall shear (the ideal line of the textbook oracles).
    Frictionless,
    /// Steady-flow friction factor evaluated with the instantaneous velocity.
    QuasiSteady,
    /// Quasi-steady plus the frequency-dependent (Zielke) unsteady term.
    Unsteady,
}

/// Parameters of a [`DeliveryLine`](super::DeliveryLine). All SI; absolute pressures.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LineParams {
    /// Line length L \[m\]. Default 1.0 (assumption: the thesis gives no length).
    pub length_m: f64,
    /// Inner (bore) diameter D \[m\]. Default 0.010 (assumption).
    pub inner_diameter_m: f64,
    /// Wall thickness e \[m\], for the Korteweg wave speed. Default 0.002 (assumption).
    pub wall_thickness_m: f64,
    /// Young's modulus of the wall E \[Pa\]. Default 2.1e11 (steel: "rigid duct").
    pub young_modulus_pa: f64,
    /// Fluid density rho [kg/m3]. Default 851 (thesis Table 4).
    pub density_kg_m3: f64,
    /// Effective bulk modulus of the fluid beta \[Pa\] (including any entrained air).
    /// Default 1.1e9 (11000 bar, thesis Table 4).
    pub bulk_modulus_pa: f64,
    /// Dynamic viscosity mu [Pa s]. Default 0.03763 (thesis Table 4).
    pub viscosity_pa_s: f64,
    /// Far-end orifice diameter \[m\]. Default 1.72e-3 (thesis IV.4.2).
    pub orifice_diameter_m: f64,
    /// Far-end orifice discharge coefficient Cd [-]. Default 0.7 (the thesis's C_d,max).
    pub discharge_coefficient: f64,
    /// Distance of the pressure tap from the pump end \[m\]. Default 0.1 (assumption: the
    /// issue places transducer P3 near the pump).
    pub tap_position_m: f64,
    /// Number of reaches N of the characteristic grid; time step L / (N a). Default 20.
    pub reaches: usize,
    /// Far-end termination. Default [`FarEnd::Orifice`].
    pub far_end: FarEnd,
    /// Lumped volume at the pump end (pump outlet passage) \[m3\]; 0 makes the pump end a
    /// pure flow boundary, which is what a TLM-coupled pump needs. Default 0.
    pub pump_end_volume_m3: f64,
    /// Absolute wall roughness \[m\] for the turbulent (Haaland) friction factor.
    /// Default 1.5e-6 (drawn steel tube).
    pub roughness_m: f64,
    /// Wall-shear model. Default [`FrictionModel::Unsteady`].
    pub friction: FrictionModel,
    /// Uniform initial pressure, absolute \[Pa\]. Default 1e5.
    pub initial_pressure_pa: f64,
}

impl Default for LineParams {
    fn default() -> Self {
        Self {
            length_m: 1.0,
            inner_diameter_m: 0.010,
            wall_thickness_m: 0.002,
            young_modulus_pa: 2.1e11,
            density_kg_m3: 851.0,
            bulk_modulus_pa: 1.1e9,
            viscosity_pa_s: 0.03763,
            orifice_diameter_m: 1.72e-3,
            discharge_coefficient: 0.7,
            tap_position_m: 0.1,
            reaches: 20,
            far_end: FarEnd::Orifice,
            pump_end_volume_m3: 0.0,
            roughness_m: 1.5e-6,
            friction: FrictionModel::Unsteady,
            initial_pressure_pa: 1e5,
        }
    }
}

fn out_of_range(field: &str, value: impl std::fmt::Display, allowed: String) -> LineError {
    LineError::OutOfRange {
        field: field.to_string(),
        value: value.to_string(),
        allowed,
    }
}

/// Finite and within [lo, hi].
fn check_range(field: &str, value: f64, lo: f64, hi: f64) -> Result<(), LineError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(out_of_range(
            field,
            value,
            format!("allowed range is [{lo}, {hi}]"),
        ))
    }
}

/// Finite, strictly positive and at most hi.
fn check_positive(field: &str, value: f64, hi: f64) -> Result<(), LineError> {
    if value.is_finite() && value > 0.0 && value <= hi {
        Ok(())
    } else {
        Err(out_of_range(
            field,
            value,
            format!("must be > 0 and <= {hi}"),
        ))
    }
}

impl LineParams {
    /// Check every field; the error names the field, its value and the allowed range.
    pub fn validate(&self) -> Result<(), LineError> {
        check_positive("length_m", self.length_m, 1.0e4)?;
        check_positive("inner_diameter_m", self.inner_diameter_m, 2.0)?;
        check_positive("wall_thickness_m", self.wall_thickness_m, 1.0)?;
        check_range("young_modulus_pa", self.young_modulus_pa, 1.0e6, 1.0e13)?;
        check_range("density_kg_m3", self.density_kg_m3, 500.0, 2000.0)?;
        check_range("bulk_modulus_pa", self.bulk_modulus_pa, 1.0e7, 1.0e11)?;
        check_positive("viscosity_pa_s", self.viscosity_pa_s, 10.0)?;
        check_positive(
            "orifice_diameter_m",
            self.orifice_diameter_m,
            self.inner_diameter_m,
        )?;
        check_range(
            "discharge_coefficient",
            self.discharge_coefficient,
            0.05,
            1.0,
        )?;
        check_range("tap_position_m", self.tap_position_m, 0.0, self.length_m)?;
        if !(1..=100_000).contains(&self.reaches) {
            return Err(out_of_range(
                "reaches",
                self.reaches,
                "allowed range is [1, 100000]".to_string(),
            ));
        }
        check_range("pump_end_volume_m3", self.pump_end_volume_m3, 0.0, 1.0)?;
        check_range(
            "roughness_m",
            self.roughness_m,
            0.0,
            0.05 * self.inner_diameter_m,
        )?;
        check_range("initial_pressure_pa", self.initial_pressure_pa, 0.0, 1.0e9)?;
        Ok(())
    }

    /// Bore cross-section A \[m2\].
    pub fn area_m2(&self) -> f64 {
        std::f64::consts::PI * 0.25 * self.inner_diameter_m * self.inner_diameter_m
    }

    /// Pressure-wave speed a [m/s] from the fluid bulk modulus and the wall elasticity.
    pub fn wave_speed_m_s(&self) -> f64 {
        // Korteweg (1878), thin-walled pipe with expansion joints (Wylie & Streeter,
        // "Fluid Transients in Systems", 1993, ch. 2, wall-support factor c1 = 1):
        // a^2 = (beta / rho) / (1 + beta D / (E e)).
        let wall = self.bulk_modulus_pa * self.inner_diameter_m
            / (self.young_modulus_pa * self.wall_thickness_m);
        (self.bulk_modulus_pa / self.density_kg_m3 / (1.0 + wall)).sqrt()
    }

    /// Characteristic impedance Zc = rho a / A [Pa s/m3].
    pub fn characteristic_impedance(&self) -> f64 {
        self.density_kg_m3 * self.wave_speed_m_s() / self.area_m2()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid() {
        LineParams::default().validate().unwrap();
    }

    #[test]
    fn errors_name_field_value_and_range() {
        let p = LineParams {
            orifice_diameter_m: 0.02,
            ..LineParams::default()
        };
        let msg = p.validate().unwrap_err().to_string();
        assert!(msg.contains("orifice_diameter_m"), "{msg}");
        assert!(msg.contains("0.02"), "{msg}");
        assert!(msg.contains("<= 0.01"), "{msg}");
        let p = LineParams {
            reaches: 0,
            ..LineParams::default()
        };
        let msg = p.validate().unwrap_err().to_string();
        assert!(
            msg.contains("reaches") && msg.contains("[1, 100000]"),
            "{msg}"
        );
        let p = LineParams {
            tap_position_m: 1.5,
            ..LineParams::default()
        };
        assert!(p
            .validate()
            .unwrap_err()
            .to_string()
            .contains("tap_position_m"));
        let p = LineParams {
            viscosity_pa_s: f64::NAN,
            ..LineParams::default()
        };
        assert!(p.validate().is_err());
    }

    #[test]
    fn korteweg_limits() {
        // A rigid wall gives the fluid's own sound speed sqrt(beta / rho).
        let rigid = LineParams {
            young_modulus_pa: 1e13,
            wall_thickness_m: 1.0,
            ..LineParams::default()
        };
        let a0 = (1.1e9_f64 / 851.0).sqrt();
        assert!((rigid.wave_speed_m_s() / a0 - 1.0).abs() < 1e-5);
        // A wall as compliant as the fluid (E e = beta D) halves a^2.
        let soft = LineParams {
            young_modulus_pa: 1.1e9 * 0.010 / 0.002,
            ..LineParams::default()
        };
        assert!((soft.wave_speed_m_s() / a0 - 0.5_f64.sqrt()).abs() < 1e-12);
    }
}
