//! The sections of the pump definition file. Each field carries its unit in its name; the
//! doc comment gives its meaning and default. Ranges are checked in `validate`.

use super::{check_range, check_zero_or_range};
use crate::error::ConfigError;
use serde::{Deserialize, Serialize};

/// `[gears]`: both gears are identical (same tooth count, same profile shift), as in the
/// reference pump. Involute teeth; `helix_angle_deg = 0` is a spur gear.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gears {
    /// Number of teeth of each gear, 6..=40.
    pub teeth: u32,
    /// Normal module m_n \[mm\].
    pub normal_module_mm: f64,
    /// Normal pressure angle alpha_n \[deg\], 14.5..=30.
    pub normal_pressure_angle_deg: f64,
    /// Helix angle beta \[deg\], 0 (spur) ..= 30.
    pub helix_angle_deg: f64,
    /// Profile shift coefficient x, the same on both gears.
    pub profile_shift: f64,
    /// Face width b \[mm\].
    pub face_width_mm: f64,
    /// Addendum coefficient h_a* (addendum = h_a* m_n before shift).
    #[serde(default = "one")]
    pub addendum_coefficient: f64,
    /// Dedendum coefficient h_f* (dedendum = h_f* m_n before shift).
    #[serde(default = "dedendum_default")]
    pub dedendum_coefficient: f64,
    /// Tip clearance coefficient c*: the working clearance between each tip and the mating
    /// gear's root, c* m_n. The tip radius keeps it: r_a = a_w - r_f - c* m_n where the
    /// profile shifts would eat it (ISO 21771 tip shortening), never longer than
    /// r + (h_a* + x) m_n. Not used when `tip_diameter_mm` is given.
    #[serde(default = "tip_clearance_default")]
    pub tip_clearance_coefficient: f64,
    /// Circumferential backlash \[mm\] on the working pitch circle; 0 = dual-flank contact.
    #[serde(default)]
    pub backlash_mm: f64,
    /// Centre distance \[mm\]; computed from the profile shift (and backlash) when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub center_distance_mm: Option<f64>,
    /// Tip diameter d_a \[mm\] from the gear drawing; overrides the tip-shortening rule of
    /// `tip_clearance_coefficient` when present.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tip_diameter_mm: Option<f64>,
    /// Tooth outline from a CAD drawing (DXF) instead of the generated involute: one tooth
    /// (replicated `teeth` times about the gear centre) or the whole gear outline. The
    /// other `[gears]` keys still give the centre distance, the helix and the formula
    /// figures. A relative path is relative to the pump file's folder (README "CAD input").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profile_dxf: Option<String>,
    /// Layer of `profile_dxf` holding the outline; needed when the drawing has several.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profile_layer: Option<String>,
    /// Unit of `profile_dxf`'s coordinates; overrides the drawing's `$INSUNITS` (needed when
    /// the drawing is unitless).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profile_unit: Option<DrawingUnit>,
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

fn one() -> f64 {
    1.0
}
fn dedendum_default() -> f64 {
    1.25
}
fn tip_clearance_default() -> f64 {
    0.25
}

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

    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
        check_range("gears.teeth", self.teeth as f64, 6.0, 40.0)?;
        // Physical ranges on every key: a file that passes `check` simulates.
        // Modules of fine-pitch gears start at 0.1 mm.
        check_range("gears.normal_module_mm", self.normal_module_mm, 0.1, 50.0)?;
        check_range(
            "gears.normal_pressure_angle_deg",
            self.normal_pressure_angle_deg,
            14.5,
            30.0,
        )?;
        check_zero_or_range(
            "gears.helix_angle_deg",
            self.helix_angle_deg,
            0.5,
            30.0,
            "a spur gear",
        )?;
        check_range("gears.profile_shift", self.profile_shift, -0.5, 1.0)?;
        check_range("gears.face_width_mm", self.face_width_mm, 1.0, 500.0)?;
        check_range(
            "gears.addendum_coefficient",
            self.addendum_coefficient,
            0.5,
            1.5,
        )?;
        check_range(
            "gears.dedendum_coefficient",
            self.dedendum_coefficient,
            0.8,
            1.8,
        )?;
        check_range(
            "gears.tip_clearance_coefficient",
            self.tip_clearance_coefficient,
            0.05,
            0.6,
        )?;
        check_range(
            "gears.backlash_mm",
            self.backlash_mm,
            0.0,
            0.5 * self.normal_module_mm,
        )?;
        if let Some(a) = self.center_distance_mm {
            let two_r = 2e3 * self.pitch_radius_m();
            check_range("gears.center_distance_mm", a, 0.8 * two_r, 1.2 * two_r)?;
        }
        // The geometry refuses a pointed, interfering or clearance-less tip (gear.rs).
        if let Some(d) = self.tip_diameter_mm {
            // From the reference diameter to the largest addendum the ranges above allow.
            let d_ref = 2e3 * self.pitch_radius_m();
            check_range(
                "gears.tip_diameter_mm",
                d,
                d_ref,
                d_ref + 6.0 * self.normal_module_mm,
            )?;
        }
        Ok(())
    }
}

/// `[housing]`: clearances of the gears in the housing and on the wear plates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Housing {
    /// Radial gap between the tooth tips and the bore, gears centred \[um\]. Default 20.
    pub tip_gap_um: f64,
    /// Axial gap between the gear side faces and each wear plate \[um\]. Default 10.
    pub lateral_gap_um: f64,
    /// Shaft diameter under the gear \[mm\], inner end of the radial leakage path (Eq. 8).
    /// Default 22 (the journal diameter).
    pub shaft_diameter_mm: f64,
}

impl Default for Housing {
    fn default() -> Self {
        Self {
            tip_gap_um: 20.0,
            lateral_gap_um: 10.0,
            shaft_diameter_mm: 22.0,
        }
    }
}

impl Housing {
    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
        // Below 0.1 um a gap is within the surface roughness: either sealed (0) or a film.
        check_zero_or_range("housing.tip_gap_um", self.tip_gap_um, 0.1, 500.0, "sealed")?;
        check_zero_or_range(
            "housing.lateral_gap_um",
            self.lateral_gap_um,
            0.1,
            200.0,
            "sealed",
        )?;
        check_range(
            "housing.shaft_diameter_mm",
            self.shaft_diameter_mm,
            0.5,
            500.0,
        )?;
        Ok(())
    }
}

/// `[ports]`: the inlet and outlet openings of the housing bore. Angles are measured at
/// each gear centre from the line of centres; the bore is cut away from the cusp (where the
/// two bores meet) out to this angle, and seals the tooth tips beyond it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Ports {
    /// Angular extent of the inlet opening on each gear, from the line of centres \[deg\].
    pub inlet_opening_deg: f64,
    /// Angular extent of the outlet opening on each gear, from the line of centres \[deg\].
    pub outlet_opening_deg: f64,
    /// Volume of the inlet port control volume \[cm3\].
    pub inlet_volume_cm3: f64,
    /// Volume of the outlet port control volume \[cm3\].
    pub outlet_volume_cm3: f64,
}

impl Default for Ports {
    fn default() -> Self {
        Self {
            inlet_opening_deg: 75.0,
            outlet_opening_deg: 60.0,
            inlet_volume_cm3: 20.0,
            outlet_volume_cm3: 10.0,
        }
    }
}

impl Ports {
    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
        check_range(
            "ports.inlet_opening_deg",
            self.inlet_opening_deg,
            20.0,
            150.0,
        )?;
        check_range(
            "ports.outlet_opening_deg",
            self.outlet_opening_deg,
            20.0,
            150.0,
        )?;
        check_range("ports.inlet_volume_cm3", self.inlet_volume_cm3, 0.01, 1e4)?;
        check_range("ports.outlet_volume_cm3", self.outlet_volume_cm3, 0.01, 1e4)?;
        Ok(())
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

/// `[[grooves]]`: a relief groove in a wear plate: a rectangle in module units (thesis
/// Table 7), or any closed contour drawn in CAD (`dxf`). x runs along the line of centres,
/// y across it (outlet side positive). The rectangle spans `width_module` in x centred on
/// the midpoint between the gear centres and runs from `distance_module` off the line of
/// centres (its inner edge, d1 or d2 of Table 7) out to `distance_module + height_module`,
/// on the side of its port. A drawn groove is in the plate frame: origin at the driving
/// gear's centre, x towards the driven gear, y towards the outlet (both plates seen from
/// the front).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Groove {
    pub plate: Plate,
    pub port: PortSide,
    /// Extent along the line of centres, in normal modules (Table 7 W: 1..3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width_module: Option<f64>,
    /// Extent across the line of centres, in normal modules (Table 7 h: 0.5..2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height_module: Option<f64>,
    /// Distance of the inner edge from the line of centres, in normal modules (Table 7 d: 0..3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub distance_module: Option<f64>,
    /// Groove depth into the plate \[mm\].
    pub depth_mm: f64,
    /// The groove's outline from a CAD drawing (DXF), a closed contour in the plate frame,
    /// instead of the rectangle keys. A relative path is relative to the pump file's folder.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dxf: Option<String>,
    /// Layer of `dxf` holding the contour; needed when the drawing has several.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub layer: Option<String>,
    /// Unit of `dxf`'s coordinates; overrides the drawing's `$INSUNITS`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unit: Option<DrawingUnit>,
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

    pub(crate) fn validate(&self, index: usize) -> Result<(), ConfigError> {
        let f = |k: &str| format!("grooves[{index}].{k}");
        // Shallower than 0.05 mm a groove is a gap, not a relief (1e-300 mm gave 6096 bar).
        check_range(&f("depth_mm"), self.depth_mm, 0.05, 20.0)?;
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
        for (k, v) in keys {
            let Some(v) = v else {
                return Err(ConfigError::Parse {
                    location: String::new(),
                    message: format!(
                        "`{}` is missing: a rectangular groove needs `width_module`, \
                         `height_module` and `distance_module` (or give `dxf` for a drawn one)",
                        f(k)
                    ),
                });
            };
            let (lo, hi) = match k {
                "distance_module" => (0.0, 4.0),
                _ => (0.1, 6.0),
            };
            check_range(&f(k), v, lo, hi)?;
        }
        Ok(())
    }
}

/// `[bearings]`: the plain journal bearings (one pair per gear, identical).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Bearings {
    /// Journal diameter D \[mm\]. Default 22.
    pub diameter_mm: f64,
    /// Bearing length L \[mm\]. Default 22.
    pub length_mm: f64,
    /// Radial clearance c \[um\]. Default 25.
    pub radial_clearance_um: f64,
}

impl Default for Bearings {
    fn default() -> Self {
        Self {
            diameter_mm: 22.0,
            length_mm: 22.0,
            radial_clearance_um: 25.0,
        }
    }
}

impl Bearings {
    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
        check_range("bearings.diameter_mm", self.diameter_mm, 1.0, 500.0)?;
        check_range("bearings.length_mm", self.length_mm, 1.0, 500.0)?;
        check_range(
            "bearings.radial_clearance_um",
            self.radial_clearance_um,
            1.0,
            1000.0,
        )?;
        Ok(())
    }
}

/// `[orifice]`: the turbulent orifice law of ports, grooves and mesh connections
/// (Eq. 2-5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Orifice {
    /// Maximum discharge coefficient C_d,max (Eq. 3). Default 0.7.
    pub discharge_coefficient_max: f64,
    /// Critical flow number lambda_crit (Eq. 3). Default 1000 (Amesim's default).
    pub critical_flow_number: f64,
}

impl Default for Orifice {
    fn default() -> Self {
        Self {
            discharge_coefficient_max: 0.7,
            critical_flow_number: 1000.0,
        }
    }
}

impl Orifice {
    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
        check_range(
            "orifice.discharge_coefficient_max",
            self.discharge_coefficient_max,
            0.05,
            1.0,
        )?;
        check_range(
            "orifice.critical_flow_number",
            self.critical_flow_number,
            1.0,
            1e5,
        )?;
        Ok(())
    }
}

/// `[leakage]`: the laminar leakage paths (Eq. 6-8).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Leakage {
    /// Number of slices of the tooth profile for side leakage, Eq. 7 (thesis: 5-10). Default 8.
    pub side_slices: u32,
    /// Pressure of the bearing drain that radial leakage (Eq. 8) flows to, absolute \[bar\].
    /// Default 1.12 (drained to the inlet).
    pub drain_pressure_bar: f64,
}

impl Default for Leakage {
    fn default() -> Self {
        Self {
            side_slices: 8,
            drain_pressure_bar: 1.12,
        }
    }
}

impl Leakage {
    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
        check_range("leakage.side_slices", self.side_slices as f64, 1.0, 50.0)?;
        check_range(
            "leakage.drain_pressure_bar",
            self.drain_pressure_bar,
            0.0,
            500.0,
        )?;
        Ok(())
    }
}
