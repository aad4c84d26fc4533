//! The pump definition in SI units: the one place where the engineering units of the pump
//! file (mm, um, deg, bar, cm3, 1/bar) are converted (`docs/design.md`, "Units"). Every
//! module reads its dimensions, angles and pressures through these views, never from the
//! `*_mm`, `*_um`, `*_deg`, `*_bar` keys directly.
//!
//! A view is computed from the definition when it is asked for (a few multiplications), so
//! it never goes stale when a parameter of the definition is changed (the FMU's parameters
//! are written into the definition in its own units).

use super::{Bearings, Fluid, Gears, Groove, Housing, Leakage, Ports, PumpDefinition};

/// Metres per millimetre.
const MM: f64 = 1e-3;
/// Metres per micrometre.
const UM: f64 = 1e-6;
/// Cubic metres per cubic centimetre.
const CM3: f64 = 1e-6;
/// Pascals per bar.
const BAR: f64 = 1e5;
/// Bars per pascal (a coefficient per bar times this is per pascal).
const PER_BAR: f64 = 1e-5;

/// `[gears]` in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearsSi {
    /// Normal module m_n \[m\].
    pub normal_module: f64,
    /// Normal pressure angle alpha_n \[rad\].
    pub normal_pressure_angle: f64,
    /// Helix angle beta \[rad\] (0 = spur).
    pub helix_angle: f64,
    /// Face width b \[m\].
    pub face_width: f64,
    /// Circumferential backlash on the working pitch circle \[m\].
    pub backlash: f64,
    /// Prescribed centre distance \[m\], if any.
    pub center_distance: Option<f64>,
    /// Prescribed tip diameter \[m\], if any.
    pub tip_diameter: Option<f64>,
}

/// `[housing]` in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HousingSi {
    /// Radial gap between tooth tip and bore \[m\].
    pub tip_gap: f64,
    /// Axial gap between gear face and plate \[m\].
    pub lateral_gap: f64,
    /// Shaft diameter \[m\].
    pub shaft_diameter: f64,
    /// Shaft radius \[m\] (half the diameter).
    pub shaft_radius: f64,
}

/// `[ports]` in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PortsSi {
    /// Angular extent of the inlet and outlet openings from the line of centres \[rad\].
    pub inlet_opening: f64,
    pub outlet_opening: f64,
    /// Port volumes \[m3\].
    pub inlet_volume: f64,
    pub outlet_volume: f64,
}

/// One `[[grooves]]` entry's dimension in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrooveSi {
    /// Groove depth \[m\].
    pub depth: f64,
}

/// `[bearings]` in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BearingsSi {
    /// Journal diameter D \[m\].
    pub diameter: f64,
    /// Bearing length L \[m\].
    pub length: f64,
    /// Radial clearance c \[m\].
    pub radial_clearance: f64,
}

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

/// `[leakage]` in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeakageSi {
    /// Pressure of the bearing drain \[Pa\].
    pub drain_pressure: f64,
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

impl Gears {
    pub fn si(&self) -> GearsSi {
        GearsSi {
            normal_module: self.normal_module_mm * MM,
            normal_pressure_angle: self.normal_pressure_angle_deg.to_radians(),
            helix_angle: self.helix_angle_deg.to_radians(),
            face_width: self.face_width_mm * MM,
            backlash: self.backlash_mm * MM,
            center_distance: self.center_distance_mm.map(|a| a * MM),
            tip_diameter: self.tip_diameter_mm.map(|d| d * MM),
        }
    }
}

impl Housing {
    pub fn si(&self) -> HousingSi {
        let shaft_diameter = self.shaft_diameter_mm * MM;
        HousingSi {
            tip_gap: self.tip_gap_um * UM,
            lateral_gap: self.lateral_gap_um * UM,
            shaft_diameter,
            shaft_radius: 0.5 * shaft_diameter,
        }
    }
}

impl Ports {
    pub fn si(&self) -> PortsSi {
        PortsSi {
            inlet_opening: self.inlet_opening_deg.to_radians(),
            outlet_opening: self.outlet_opening_deg.to_radians(),
            inlet_volume: self.inlet_volume_cm3 * CM3,
            outlet_volume: self.outlet_volume_cm3 * CM3,
        }
    }
}

impl Groove {
    pub fn si(&self) -> GrooveSi {
        GrooveSi {
            depth: self.depth_mm * MM,
        }
    }
}

impl Bearings {
    pub fn si(&self) -> BearingsSi {
        BearingsSi {
            diameter: self.diameter_mm * MM,
            length: self.length_mm * MM,
            radial_clearance: self.radial_clearance_um * UM,
        }
    }
}

impl Fluid {
    pub fn si(&self) -> FluidSi {
        FluidSi {
            bulk_modulus: self.bulk_modulus_bar * BAR,
            vapour_pressure: self.vapour_pressure_bar * BAR,
            dissolved_gas_reference_pressure: self.dissolved_gas_reference_pressure_bar * BAR,
            viscosity_pressure_coefficient: self.viscosity_pressure_coefficient_per_bar * PER_BAR,
        }
    }
}

impl Leakage {
    pub fn si(&self) -> LeakageSi {
        LeakageSi {
            drain_pressure: self.drain_pressure_bar * BAR,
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
