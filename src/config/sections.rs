//! The sections of the pump definition file, each declared once by [`pump_section!`]
//! (`keys.rs`): a key's name, type, unit, default, allowed range and meaning are written
//! here and nowhere else. Rules that tie several keys together (a groove is a drawing or a
//! rectangle) follow their section.

use super::keys::{key_value_by_name, pump_section, Range::Depends, Range::Within, Range::ZeroOr};
use super::units::{BAR, CM3, DEG, MM, UM};
use crate::error::ConfigError;
use serde::{Deserialize, Serialize};

pump_section! {
    /// `[gears]`: both gears are identical (same tooth count, same profile shift), as in the
    /// reference pump. Involute teeth; `helix_angle_deg = 0` is a spur gear.
    section Gears in "[gears]" at gears, si GearsSi {
        /// Teeth of each gear (both gears alike).
        teeth: u32 [required], range Within(6.0, 40.0);
        /// Normal module m_n.
        // Modules of fine-pitch gears start at 0.1 mm.
        normal_module_mm: f64 [required], unit MM => normal_module, range Within(0.1, 50.0);
        /// Normal pressure angle alpha_n.
        normal_pressure_angle_deg: f64 [required], unit DEG => normal_pressure_angle,
            range Within(14.5, 30.0);
        /// Helix angle beta; 0 = spur.
        helix_angle_deg: f64 [required], unit DEG => helix_angle,
            range ZeroOr(0.5, 30.0, "a spur gear");
        /// Profile shift coefficient x, the same on both gears; a pointed tip is refused.
        profile_shift: f64 [required], range Within(-0.5, 1.0);
        /// Face width b.
        face_width_mm: f64 [required], unit MM => face_width, range Within(1.0, 500.0);
        /// Addendum coefficient h_a* (addendum = h_a* m_n before shift).
        addendum_coefficient: f64 [default = 1.0], range Within(0.5, 1.5);
        /// Dedendum coefficient h_f* (dedendum = h_f* m_n before shift).
        dedendum_coefficient: f64 [default = 1.25], range Within(0.8, 1.8);
        /// Tip clearance coefficient c*: the working clearance c* m_n between each tip and
        /// the mating gear's root. The tip radius keeps it, r_a = a_w - r_f - c* m_n (ISO
        /// 21771 tip shortening where the profile shifts would eat it), never longer than
        /// r + (h_a* + x) m_n; `tables` reports `tip_radius_mm` and `tip_shortening_mm`.
        /// Not used when `tip_diameter_mm` is given.
        tip_clearance_coefficient: f64 [default = 0.25], range Within(0.05, 0.6);
        /// Circumferential backlash on the working pitch circle; 0 = dual-flank contact.
        backlash_mm: f64 [default = 0.0], unit MM => backlash,
            range Depends(|g| (0.0, 0.5 * g.normal_module_mm), "0 .. 0.5 normal_module_mm");
        /// RMS surface roughness of the tooth flanks: the roughness factor C_R = 50 / (50 -
        /// S) of Benedict & Kelley's contact friction (S in micro-inch; 1.27 um is its
        /// pole) scales the friction coefficient. 0 = smooth flanks (C_R = 1); a ground
        /// finish of 0.4 um raises the friction by 1.46.
        flank_roughness_um: f64 [default = 0.0], unit UM => flank_roughness,
            range Within(0.0, 1.0), fmu 140 "gears.flank_roughness";
        /// Working centre distance; computed from the profile shift (and backlash) when
        /// absent.
        center_distance_mm: Option<f64> [optional = "from the profile shift"],
            unit MM => center_distance,
            range Depends(
                |g| {
                    let two_r = 2e3 * g.pitch_radius_m();
                    (0.8 * two_r, 1.2 * two_r)
                },
                "0.8 .. 1.2 x the reference centre distance z m_t"
            );
        /// Tip diameter d_a from the gear drawing; overrides the rule of
        /// `tip_clearance_coefficient`. A tip that is pointed (thinner than 0.2 m_n),
        /// interferes or leaves no clearance to the mating root is refused.
        tip_diameter_mm: Option<f64> [optional = "from c*"], unit MM => tip_diameter,
            // From the reference diameter to the largest addendum the ranges above allow.
            range Depends(
                |g| {
                    let d_ref = 2e3 * g.pitch_radius_m();
                    (d_ref, d_ref + 6.0 * g.normal_module_mm)
                },
                "the reference diameter z m_t .. that + 6 normal_module_mm"
            );
        /// Tooth outline from a CAD drawing (DXF) instead of the generated involute: one
        /// tooth (replicated `teeth` times about the gear centre) or the whole gear
        /// outline. The other `[gears]` keys still give the centre distance, the helix and
        /// the formula figures. A relative path is relative to the pump file's folder
        /// (see [CAD input](cad.md)).
        profile_dxf: Option<String> [optional = "none"];
        /// Layer of `profile_dxf` holding the outline; needed when the drawing has several.
        profile_layer: Option<String> [optional = "none"];
        /// Unit of `profile_dxf`'s coordinates (um, mm, cm, m, in); overrides the drawing's
        /// `$INSUNITS` (needed when the drawing is unitless).
        profile_unit: Option<DrawingUnit> [optional = "the drawing's $INSUNITS"];
    }
}

/// Length unit of a DXF drawing's coordinates (`profile_unit`, `grooves[].unit`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DrawingUnit {
    Um,
    Mm,
    Cm,
    M,
    In,
}

impl DrawingUnit {
    /// Metres per drawing unit.
    pub fn metres(self) -> f64 {
        match self {
            DrawingUnit::Um => 1e-6,
            DrawingUnit::Mm => 1e-3,
            DrawingUnit::Cm => 1e-2,
            DrawingUnit::M => 1.0,
            DrawingUnit::In => 0.0254,
        }
    }
}

key_value_by_name!(DrawingUnit, Plate, PortSide);

/// Involute function inv(a) = tan a - a.
pub fn involute(alpha: f64) -> f64 {
    alpha.tan() - alpha
}

impl Gears {
    /// Transverse module m_t = m_n / cos beta \[m\].
    pub fn transverse_module_m(&self) -> f64 {
        let si = self.si();
        si.normal_module / si.helix_angle.cos()
    }

    /// Transverse pressure angle, tan alpha_t = tan alpha_n / cos beta \[rad\].
    pub fn transverse_pressure_angle_rad(&self) -> f64 {
        let si = self.si();
        (si.normal_pressure_angle.tan() / si.helix_angle.cos()).atan()
    }

    /// Reference pitch radius r = z m_t / 2 \[m\].
    pub fn pitch_radius_m(&self) -> f64 {
        self.teeth as f64 * self.transverse_module_m() / 2.0
    }

    /// Tip radius before tip shortening, r + (h_a* + x) m_n \[m\] (the geometry shortens it
    /// to keep the working tip clearance: `geometry::gear`).
    pub fn unshortened_tip_radius_m(&self) -> f64 {
        self.pitch_radius_m()
            + (self.addendum_coefficient + self.profile_shift) * self.si().normal_module
    }
}

pump_section! {
    /// `[housing]`: clearances of the gears in the housing and on the wear plates.
    section Housing in "[housing]" at housing, si HousingSi derived {
        /// Shaft radius \[m\] (half the diameter).
        shaft_radius: f64 = 0.5 * shaft_diameter;
    }, impl Default {
        /// Radial gap between the tooth tips and the housing bore, gears centred.
        // Below 0.1 um a gap is within the surface roughness: either sealed (0) or a film.
        tip_gap_um: f64 [default = 20.0], unit UM => tip_gap,
            range ZeroOr(0.1, 500.0, "sealed"), fmu 110 "gap.tip";
        /// Axial gap between the gear side faces and each wear plate.
        lateral_gap_um: f64 [default = 10.0], unit UM => lateral_gap,
            range ZeroOr(0.1, 200.0, "sealed"), fmu 111 "gap.lateral";
        /// Shaft diameter under the gear, the inner end of the radial leakage path (Eq. 8).
        shaft_diameter_mm: f64 [default = 22.0], unit MM => shaft_diameter,
            range Within(0.5, 500.0);
    }
}

pump_section! {
    /// `[ports]`: the inlet and outlet openings of the housing bore. Angles are measured at
    /// each gear centre from the line of centres; the bore is cut away from the cusp (where
    /// the two bores meet) out to this angle, and seals the tooth tips beyond it.
    section Ports in "[ports]" at ports, si PortsSi, impl Default {
        /// Angular extent of the inlet opening on each gear, from the line of centres.
        inlet_opening_deg: f64 [default = 75.0], unit DEG => inlet_opening,
            range Within(20.0, 150.0);
        /// Angular extent of the outlet opening on each gear, from the line of centres.
        outlet_opening_deg: f64 [default = 60.0], unit DEG => outlet_opening,
            range Within(20.0, 150.0);
        /// Volume of the inlet port control volume.
        inlet_volume_cm3: f64 [default = 20.0], unit CM3 => inlet_volume,
            range Within(0.01, 1e4);
        /// Volume of the outlet port control volume.
        outlet_volume_cm3: f64 [default = 10.0], unit CM3 => outlet_volume,
            range Within(0.01, 1e4);
    }
}

/// Which wear plate a groove is cut into.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Plate {
    Front,
    Rear,
}

/// Which port a groove is cut from (and so at which pressure it sits).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PortSide {
    Inlet,
    Outlet,
}

pump_section! {
    /// `[[grooves]]`: a relief groove in a wear plate: a rectangle in module units (thesis
    /// Table 7), or any closed contour drawn in CAD (`dxf`). x runs along the line of
    /// centres, y across it (outlet side positive). The rectangle spans `width_module` in x
    /// centred on the midpoint between the gear centres and runs from `distance_module` off
    /// the line of centres (its inner edge, d1 or d2 of Table 7) out to `distance_module +
    /// height_module`, on the side of its port. A drawn groove is in the plate frame: origin
    /// at the driving gear's centre, x towards the driven gear, y towards the outlet (both
    /// plates seen from the front).
    section Groove in "[[grooves]]" at grooves, si GrooveSi {
        /// The wear plate the groove is cut into: "front" or "rear".
        plate: Plate [required];
        /// The port the groove is cut from (and so its pressure): "inlet" or "outlet".
        port: PortSide [required];
        /// Extent along the line of centres, in normal modules (Table 7 W: 1..3).
        width_module: Option<f64> [optional = "none (a rectangle needs all three)"],
            in "m_n", range Within(0.1, 6.0);
        /// Extent across the line of centres, in normal modules (Table 7 h: 0.5..2).
        height_module: Option<f64> [optional = "none"], in "m_n", range Within(0.1, 6.0);
        /// Distance of the inner edge from the line of centres, in normal modules (Table 7
        /// d: 0..3).
        distance_module: Option<f64> [optional = "none"], in "m_n", range Within(0.0, 4.0);
        /// Groove depth into the plate.
        // Shallower than 0.05 mm a groove is a gap, not a relief (1e-300 mm gave 6096 bar).
        depth_mm: f64 [required], unit MM => depth, range Within(0.05, 20.0);
        /// Or the groove's closed contour from a CAD drawing (DXF), in the plate frame,
        /// instead of the rectangle keys (see [CAD input](cad.md)). A relative path is
        /// relative to the pump file's folder.
        dxf: Option<String> [optional = "none"];
        /// Layer of `dxf` holding the contour; needed when the drawing has several.
        layer: Option<String> [optional = "none"];
        /// Unit of `dxf`'s coordinates (um, mm, cm, m, in); overrides the drawing's
        /// `$INSUNITS`.
        unit: Option<DrawingUnit> [optional = "the drawing's $INSUNITS"];
    }
}

/// The reference design (see `resources/reference_pump.toml`): on each plate the outlet
/// groove closes and the inlet groove opens where the reference pump's helical chamber
/// volume is minimum; front and rear differ because the helix shifts the two end sections by
/// 10.7 deg. Symmetric under (y -> -y, front <-> rear) and between the gears.
pub fn default_grooves() -> Vec<Groove> {
    let groove = |plate, port, distance_module| Groove {
        plate,
        port,
        width_module: Some(3.0),
        height_module: Some(2.0),
        distance_module: Some(distance_module),
        depth_mm: 1.0,
        dxf: None,
        layer: None,
        unit: None,
    };
    vec![
        groove(Plate::Front, PortSide::Outlet, 1.15),
        groove(Plate::Front, PortSide::Inlet, 0.6),
        groove(Plate::Rear, PortSide::Outlet, 0.6),
        groove(Plate::Rear, PortSide::Inlet, 1.15),
    ]
}

impl Groove {
    /// The rectangle [width, height, distance] in modules, when the groove is one.
    pub fn rectangle_modules(&self) -> Option<[f64; 3]> {
        match (self.width_module, self.height_module, self.distance_module) {
            (Some(w), Some(h), Some(d)) if self.dxf.is_none() => Some([w, h, d]),
            _ => None,
        }
    }

    /// A groove is a drawing or a complete rectangle, not both: the rule across its keys
    /// (each key's own range is declared above).
    pub(crate) fn check_shape(&self, index: usize) -> Result<(), ConfigError> {
        let f = |k: &str| format!("grooves[{index}].{k}");
        let keys = [
            ("width_module", self.width_module),
            ("height_module", self.height_module),
            ("distance_module", self.distance_module),
        ];
        if self.dxf.is_some() {
            if let Some((k, v)) = keys.iter().find(|(_, v)| v.is_some()) {
                return Err(ConfigError::OutOfRange {
                    location: String::new(),
                    field: f(k),
                    value: format!("{}", v.unwrap_or_default()),
                    allowed: "a groove is either a drawing (`dxf`) or a rectangle \
                              (`width_module`, `height_module`, `distance_module`), not both"
                        .into(),
                });
            }
            return Ok(());
        }
        if let Some((k, _)) = keys.iter().find(|(_, v)| v.is_none()) {
            return Err(ConfigError::Parse {
                location: String::new(),
                message: format!(
                    "`{}` is missing: a rectangular groove needs `width_module`, \
                     `height_module` and `distance_module` (or give `dxf` for a drawn one)",
                    f(k)
                ),
            });
        }
        Ok(())
    }
}

pump_section! {
    /// `[bearings]`: the plain journal bearings (one pair per gear, identical).
    section Bearings in "[bearings]" at bearings, si BearingsSi, impl Default {
        /// Journal diameter D.
        diameter_mm: f64 [default = 22.0], unit MM => diameter, range Within(1.0, 500.0);
        /// Bearing length L.
        length_mm: f64 [default = 22.0], unit MM => length, range Within(1.0, 500.0);
        /// Radial clearance c of the journal bearings.
        radial_clearance_um: f64 [default = 25.0], unit UM => radial_clearance,
            range Within(1.0, 1000.0);
    }
}

pump_section! {
    /// `[orifice]`: the turbulent orifice law of ports, grooves and mesh connections
    /// (Eq. 2-5).
    section Orifice in "[orifice]" at orifice, impl Default {
        /// Maximum discharge coefficient of the orifice law, C_d,max (Eq. 3).
        discharge_coefficient_max: f64 [default = 0.7], range Within(0.05, 1.0),
            fmu 120 "orifice.Cd_max";
        /// Critical flow number of the orifice law, lambda_crit (Eq. 3; 1000 is Amesim's
        /// default).
        critical_flow_number: f64 [default = 1000.0], range Within(1.0, 1e5),
            fmu 121 "orifice.lambda_crit";
    }
}

pump_section! {
    /// `[leakage]`: the laminar leakage paths (Eq. 6-8).
    section Leakage in "[leakage]" at leakage, si LeakageSi, impl Default {
        /// Slices of the tooth profile for side leakage, Eq. 7 (thesis: 5-10).
        side_slices: u32 [default = 8], range Within(1.0, 50.0);
        /// Pressure of the bearing drain that radial leakage (Eq. 8) flows to, absolute
        /// (1.12 bar: drained to the inlet).
        drain_pressure_bar: f64 [default = 1.12], unit BAR => drain_pressure,
            range Within(0.0, 500.0);
    }
}
