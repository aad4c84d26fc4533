//! The groove parametrisation of thesis Table 7 and its mapping onto `[[grooves]]`.
//!
//! Per plate: the delivery (outlet) groove and the suction (inlet) groove are rectangles of
//! the same width W (Table 7: "delivery groove width", 1-3 m_n) and height h ("suction
//! groove height", 0.5-2 m_n), at distances d1 (delivery) and d2 (suction) from the line
//! of centres (0-3 m_n). Table 7 names W on the delivery groove and h on the suction one;
//! Figure 38a draws both grooves with both extents, and the pump file needs both, so each
//! plate shares W and h between its two grooves (as the reference design does: W = 3,
//! h = 2 on every groove). Front and rear plates are independent (the thesis's optimum is
//! asymmetric, Figure 39): 8 parameters.

use super::OptimizeError;
use crate::config::{Groove, Plate, PortSide, PumpDefinition};
use crate::error::ConfigError;

/// One parameter's grid: `count` values evenly from `min` to `max` (one value if
/// `count` = 1: `min`), in normal modules.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParameterRange {
    pub min: f64,
    pub max: f64,
    pub count: usize,
}

impl ParameterRange {
    /// The range [min, max] at a grid step of about `step` (the count rounds to the nearest
    /// whole number of steps).
    pub fn with_step(min: f64, max: f64, step: f64) -> Self {
        let count = if max > min && step > 0.0 {
            ((max - min) / step).round() as usize + 1
        } else {
            1
        };
        ParameterRange { min, max, count }
    }

    pub fn value(&self, i: usize) -> f64 {
        if self.count <= 1 {
            self.min
        } else {
            self.min + (self.max - self.min) * i as f64 / (self.count - 1) as f64
        }
    }

    pub fn values(&self) -> Vec<f64> {
        (0..self.count).map(|i| self.value(i)).collect()
    }

    fn validate(&self, name: &str) -> Result<(), OptimizeError> {
        let ok = self.min.is_finite()
            && self.max.is_finite()
            && self.min >= 0.0
            && self.max >= self.min
            && self.count >= 1
            && self.count <= 10_000;
        if ok {
            Ok(())
        } else {
            Err(OptimizeError::Option {
                field: name.to_string(),
                value: format!("{}..{} modules, {} values", self.min, self.max, self.count),
                allowed: "0 <= min <= max (normal modules) and 1 to 10000 grid values".into(),
            })
        }
    }
}

/// The grid of one plate's design (the same for both plates).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParameterSpace {
    /// Groove width W \[m_n\].
    pub width: ParameterRange,
    /// Groove height h \[m_n\].
    pub height: ParameterRange,
    /// Delivery groove distance d1 \[m_n\].
    pub delivery_distance: ParameterRange,
    /// Suction groove distance d2 \[m_n\].
    pub suction_distance: ParameterRange,
}

impl ParameterSpace {
    /// Thesis Table 7 ranges at a grid step of `step` modules.
    pub fn table7(step: f64) -> Self {
        ParameterSpace {
            width: ParameterRange::with_step(1.0, 3.0, step),
            height: ParameterRange::with_step(0.5, 2.0, step),
            delivery_distance: ParameterRange::with_step(0.0, 3.0, step),
            suction_distance: ParameterRange::with_step(0.0, 3.0, step),
        }
    }

    pub fn validate(&self) -> Result<(), OptimizeError> {
        self.width.validate("width")?;
        self.height.validate("height")?;
        self.delivery_distance.validate("delivery_distance")?;
        self.suction_distance.validate("suction_distance")?;
        // Each plate's designs are tabulated (40 bytes each) and paired: keep it in memory.
        if self.plate_designs() > 1_000_000 {
            return Err(OptimizeError::Option {
                field: "grid (--grid-step)".into(),
                value: format!("{} designs per plate", self.plate_designs()),
                allowed: "at most 1e6 designs per plate (a coarser step)".into(),
            });
        }
        if self.width.min <= 0.0 || self.height.min <= 0.0 {
            return Err(OptimizeError::Option {
                field: "width / height".into(),
                value: format!("{} / {} modules", self.width.min, self.height.min),
                allowed: "a groove needs a width and a height above 0".into(),
            });
        }
        Ok(())
    }

    /// Number of designs of one plate.
    pub fn plate_designs(&self) -> usize {
        self.width.count
            * self.height.count
            * self.delivery_distance.count
            * self.suction_distance.count
    }

    /// The plate design of flat index `i` (< [`Self::plate_designs`]), d2 fastest.
    pub fn plate_design(&self, i: usize) -> PlateDesign {
        let s = self.suction_distance.count;
        let d = self.delivery_distance.count;
        let h = self.height.count;
        PlateDesign {
            width: self.width.value(i / (s * d * h)),
            height: self.height.value((i / (s * d)) % h),
            delivery_distance: self.delivery_distance.value((i / s) % d),
            suction_distance: self.suction_distance.value(i % s),
        }
    }

    /// Largest extents of any groove of the space, in modules: [half width, distance +
    /// height] (the rectangle every groove of the space lies in, on either side).
    pub fn extent(&self) -> [f64; 2] {
        let d = self.delivery_distance.max.max(self.suction_distance.max);
        [0.5 * self.width.max, d + self.height.max]
    }
}

/// The grooves of one plate, in normal modules.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlateDesign {
    pub width: f64,
    pub height: f64,
    pub delivery_distance: f64,
    pub suction_distance: f64,
}

impl PlateDesign {
    /// [width, height, distance] of the groove cut from `port`.
    pub fn rectangle(&self, port: PortSide) -> [f64; 3] {
        let d = match port {
            PortSide::Outlet => self.delivery_distance,
            PortSide::Inlet => self.suction_distance,
        };
        [self.width, self.height, d]
    }
}

/// The 8 parameters: both plates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Design {
    pub front: PlateDesign,
    pub rear: PlateDesign,
}

impl Design {
    pub fn plate(&self, plate: Plate) -> &PlateDesign {
        match plate {
            Plate::Front => &self.front,
            Plate::Rear => &self.rear,
        }
    }

    /// The design of a pump's grooves: one rectangular outlet and one inlet groove on each
    /// plate, sharing their width and height on a plate. Anything else is an error that
    /// names the groove.
    pub fn from_pump(pump: &PumpDefinition) -> Result<Self, ConfigError> {
        let mut found: [[Option<[f64; 3]>; 2]; 2] = [[None; 2]; 2];
        for (i, g) in pump.grooves.iter().enumerate() {
            let field = |k: &str| format!("grooves[{i}].{k}");
            let Some(r) = g.rectangle_modules() else {
                return Err(ConfigError::OutOfRange {
                    location: String::new(),
                    field: field("dxf"),
                    value: g.dxf.clone().unwrap_or_default(),
                    allowed: "the groove optimisation works on rectangular grooves \
                              (width_module, height_module, distance_module) only"
                        .into(),
                });
            };
            let slot = &mut found[plate_index(g.plate)][port_index(g.port)];
            if slot.is_some() {
                return Err(ConfigError::OutOfRange {
                    location: String::new(),
                    field: field("port"),
                    value: format!("{:?} on the {:?} plate", g.port, g.plate).to_lowercase(),
                    allowed: "one outlet and one inlet groove per plate".into(),
                });
            }
            *slot = Some(r);
        }
        let mut plates = [None, None];
        for (pi, plate) in [Plate::Front, Plate::Rear].into_iter().enumerate() {
            let [Some(out), Some(inl)] = found[pi] else {
                return Err(ConfigError::OutOfRange {
                    location: String::new(),
                    field: "grooves".into(),
                    value: format!("{plate:?} plate").to_lowercase(),
                    allowed: "one rectangular outlet and one inlet groove on each plate".into(),
                });
            };
            if (out[0] - inl[0]).abs() > 1e-12 || (out[1] - inl[1]).abs() > 1e-12 {
                return Err(ConfigError::OutOfRange {
                    location: String::new(),
                    field: "grooves.width_module / grooves.height_module".into(),
                    value: format!(
                        "{plate:?} plate: outlet {} x {}, inlet {} x {}",
                        out[0], out[1], inl[0], inl[1]
                    )
                    .to_lowercase(),
                    allowed: "the two grooves of a plate share their width and height \
                              (thesis Table 7)"
                        .into(),
                });
            }
            plates[pi] = Some(PlateDesign {
                width: out[0],
                height: out[1],
                delivery_distance: out[2],
                suction_distance: inl[2],
            });
        }
        Ok(Design {
            front: plates[0].expect("set above"),
            rear: plates[1].expect("set above"),
        })
    }

    /// `pump` with its grooves replaced by this design's four rectangles (front outlet,
    /// front inlet, rear outlet, rear inlet); each keeps the depth of the pump's groove of
    /// the same plate and port (1 mm if it had none).
    pub fn apply(&self, pump: &PumpDefinition) -> PumpDefinition {
        let mut out = pump.clone();
        let depth = |plate, port| {
            pump.grooves
                .iter()
                .find(|g| g.plate == plate && g.port == port)
                .map_or(1.0, |g| g.depth_mm)
        };
        out.grooves = [Plate::Front, Plate::Rear]
            .into_iter()
            .flat_map(|plate| [PortSide::Outlet, PortSide::Inlet].map(move |port| (plate, port)))
            .map(|(plate, port)| {
                let [w, h, d] = self.plate(plate).rectangle(port);
                Groove {
                    plate,
                    port,
                    width_module: Some(w),
                    height_module: Some(h),
                    distance_module: Some(d),
                    depth_mm: depth(plate, port),
                    dxf: None,
                    layer: None,
                    unit: None,
                }
            })
            .collect();
        out
    }
}

fn plate_index(p: Plate) -> usize {
    match p {
        Plate::Front => 0,
        Plate::Rear => 1,
    }
}

fn port_index(p: PortSide) -> usize {
    match p {
        PortSide::Outlet => 0,
        PortSide::Inlet => 1,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reference_grooves_are_a_design_and_apply_round_trips() {
        let pump = PumpDefinition::reference();
        let d = Design::from_pump(&pump).unwrap();
        assert_eq!(d.front.delivery_distance, 1.15);
        assert_eq!(d.rear.suction_distance, 1.15);
        let back = d.apply(&pump);
        back.validate().unwrap();
        assert_eq!(Design::from_pump(&back).unwrap(), d);
    }

    #[test]
    fn the_grid_enumerates_every_combination_once() {
        let s = ParameterSpace::table7(0.5);
        assert_eq!(s.plate_designs(), 5 * 4 * 7 * 7);
        let mut seen = std::collections::HashSet::new();
        for i in 0..s.plate_designs() {
            let p = s.plate_design(i);
            seen.insert(
                [p.width, p.height, p.delivery_distance, p.suction_distance].map(f64::to_bits),
            );
        }
        assert_eq!(seen.len(), s.plate_designs());
    }
}
