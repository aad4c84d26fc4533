//! Shared test geometries for the Surface Tool tests.
#![allow(dead_code)]

use gearpump::PumpDefinition;

/// A named test pump: the reference pump with its `[gears]` replaced.
pub struct Case {
    pub name: &'static str,
    pub pump: PumpDefinition,
}

#[allow(clippy::too_many_arguments)]
pub fn gears(
    teeth: u32,
    module_mm: f64,
    pressure_angle_deg: f64,
    helix_deg: f64,
    shift: f64,
    width_mm: f64,
    backlash_mm: f64,
) -> PumpDefinition {
    let mut p = PumpDefinition::reference();
    p.gears.teeth = teeth;
    p.gears.normal_module_mm = module_mm;
    p.gears.normal_pressure_angle_deg = pressure_angle_deg;
    p.gears.helix_angle_deg = helix_deg;
    p.gears.profile_shift = shift;
    p.gears.face_width_mm = width_mm;
    p.gears.backlash_mm = backlash_mm;
    p.validate().expect("test geometry is valid");
    p
}

/// The reference pump with a spur (beta = 0) gear of the same transverse section: the
/// "reference spur section" of docs/design.md (geometry oracles) is obtained with `BuildOptions { helical: false }`
/// on the reference pump itself; this is for geometries that must be spur by definition.
pub fn reference() -> Case {
    Case {
        name: "reference (z12 helical 12 deg, x 0.3)",
        pump: PumpDefinition::reference(),
    }
}

/// The reference pump and at least three other geometries: spur and helical, different
/// tooth counts and profile shifts, one with backlash >= 0.05 mm.
pub fn cases() -> Vec<Case> {
    vec![
        reference(),
        Case {
            name: "spur z10 x0.4 m3 a20",
            pump: gears(10, 3.0, 20.0, 0.0, 0.4, 15.0, 0.0),
        },
        Case {
            name: "helical z15 x0.1 m2.5 a20 b20deg backlash 0.08",
            pump: gears(15, 2.5, 20.0, 20.0, 0.1, 20.0, 0.08),
        },
        Case {
            name: "spur z9 x0.25 m4 a25",
            pump: gears(9, 4.0, 25.0, 0.0, 0.25, 12.0, 0.0),
        },
        Case {
            name: "spur z12 x0.3 m3.25 backlash 0.06",
            pump: gears(12, 3.25, 20.0, 0.0, 0.3, 17.47, 0.06),
        },
    ]
}
