//! The pump definition in SI units: the keys of the pump file in engineering units (mm, um,
//! deg, bar, cm3, 1/bar) converted (`docs/design.md`, "Units"), each with its unit's
//! conversion of [`super::units`]. The view of each declared section (`GearsSi`, ...) is
//! generated from its declaration (`keys.rs`); `[fluid]`'s is written here. Every
//! module reads its dimensions, angles and pressures through these views, never from the
//! `*_mm`, `*_um`, `*_deg`, `*_bar` keys directly.
//!
//! A view is computed from the definition when it is asked for (a few multiplications), so
//! it never goes stale when a parameter of the definition is changed (the FMU's parameters
//! are written into the definition in its own units).

use super::units::{BAR, PER_BAR};
use super::{
    BearingsSi, Fluid, GearsSi, Groove, GrooveSi, HousingSi, LeakageSi, PortsSi, PumpDefinition,
};

/// The pressure-valued keys of `[fluid]` in SI units (the others are SI in the file).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FluidSi {
    /// Bulk modulus at zero gauge pressure beta_0 \[Pa\].
    pub bulk_modulus: f64,
    /// Vapour pressure \[Pa\].
    pub vapour_pressure: f64,
    /// Reference (saturation) pressure of the dissolved gas \[Pa\].
    pub dissolved_gas_reference_pressure: f64,
    /// Pressure coefficient of the viscosity [1/Pa].
    pub viscosity_pressure_coefficient: f64,
}

/// The whole pump definition's unit-carrying keys in SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct PumpSi {
    pub gears: GearsSi,
    pub housing: HousingSi,
    pub ports: PortsSi,
    /// In the order of `grooves`.
    pub grooves: Vec<GrooveSi>,
    pub bearings: BearingsSi,
    pub fluid: FluidSi,
    pub leakage: LeakageSi,
}

impl Fluid {
    pub fn si(&self) -> FluidSi {
        FluidSi {
            bulk_modulus: BAR.to_si(self.bulk_modulus_bar),
            vapour_pressure: BAR.to_si(self.vapour_pressure_bar),
            dissolved_gas_reference_pressure: BAR.to_si(self.dissolved_gas_reference_pressure_bar),
            viscosity_pressure_coefficient: PER_BAR
                .to_si(self.viscosity_pressure_coefficient_per_bar),
        }
    }
}

impl PumpDefinition {
    /// The definition's unit-carrying keys in SI units.
    pub fn si(&self) -> PumpSi {
        PumpSi {
            gears: self.gears.si(),
            housing: self.housing.si(),
            ports: self.ports.si(),
            grooves: self.grooves.iter().map(Groove::si).collect(),
            bearings: self.bearings.si(),
            fluid: self.fluid.si(),
            leakage: self.leakage.si(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reference_pump_in_si_units() {
        let pump = PumpDefinition::reference();
        let si = pump.si();
        // Independent values: the reference pump file's keys in SI.
        let close = |a: f64, b: f64| assert!((a / b - 1.0).abs() < 1e-14, "{a} against {b}");
        close(si.gears.normal_module, 3.25e-3);
        close(si.gears.face_width, 17.47e-3);
        close(si.gears.helix_angle, 12.0 * std::f64::consts::PI / 180.0);
        close(si.housing.tip_gap, 20e-6);
        close(si.housing.lateral_gap, 10e-6);
        close(si.housing.shaft_radius, 11e-3);
        close(si.bearings.radial_clearance, 25e-6);
        close(si.fluid.bulk_modulus, 1.1e9);
        close(si.ports.outlet_volume, 10e-6);
        assert_eq!(si.grooves.len(), pump.grooves.len());
    }
}
