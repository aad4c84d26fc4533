//! The pump definition in SI units: the one place where the keys of the pump file in
//! engineering units (mm, um, deg, bar, cm3, 1/bar) are converted (`docs/design.md`,
//! "Units"), each with its unit's conversion of [`super::units`]. Every
//! module reads its dimensions, angles and pressures through these views, never from the
//! `*_mm`, `*_um`, `*_deg`, `*_bar` keys directly.
//!
//! A view is computed from the definition when it is asked for (a few multiplications), so
//! it never goes stale when a parameter of the definition is changed (the FMU's parameters
//! are written into the definition in its own units).

use super::units::{BAR, CM3, DEG, MM, PER_BAR, UM};
use super::{Bearings, Fluid, Gears, Groove, Housing, Leakage, Ports, PumpDefinition};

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
            normal_module: MM.to_si(self.normal_module_mm),
            normal_pressure_angle: DEG.to_si(self.normal_pressure_angle_deg),
            helix_angle: DEG.to_si(self.helix_angle_deg),
            face_width: MM.to_si(self.face_width_mm),
            backlash: MM.to_si(self.backlash_mm),
            center_distance: self.center_distance_mm.map(|a| MM.to_si(a)),
            tip_diameter: self.tip_diameter_mm.map(|d| MM.to_si(d)),
        }
    }
}

impl Housing {
    pub fn si(&self) -> HousingSi {
        let shaft_diameter = MM.to_si(self.shaft_diameter_mm);
        HousingSi {
            tip_gap: UM.to_si(self.tip_gap_um),
            lateral_gap: UM.to_si(self.lateral_gap_um),
            shaft_diameter,
            shaft_radius: 0.5 * shaft_diameter,
        }
    }
}

impl Ports {
    pub fn si(&self) -> PortsSi {
        PortsSi {
            inlet_opening: DEG.to_si(self.inlet_opening_deg),
            outlet_opening: DEG.to_si(self.outlet_opening_deg),
            inlet_volume: CM3.to_si(self.inlet_volume_cm3),
            outlet_volume: CM3.to_si(self.outlet_volume_cm3),
        }
    }
}

impl Groove {
    pub fn si(&self) -> GrooveSi {
        GrooveSi {
            depth: MM.to_si(self.depth_mm),
        }
    }
}

impl Bearings {
    pub fn si(&self) -> BearingsSi {
        BearingsSi {
            diameter: MM.to_si(self.diameter_mm),
            length: MM.to_si(self.length_mm),
            radial_clearance: UM.to_si(self.radial_clearance_um),
        }
    }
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

impl Leakage {
    pub fn si(&self) -> LeakageSi {
        LeakageSi {
            drain_pressure: BAR.to_si(self.drain_pressure_bar),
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
