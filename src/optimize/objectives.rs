//! The geometric objectives of the groove search, thesis Eq. 92-93.
//!
//! phi_DC_MIN is the shaft angle of minimum volume of G's reference chamber, read from the
//! chamber-volume table of the Surface Tool (helix included) and refined by a parabola
//! through the three samples around the smallest one. A groove acts on the end face of
//! its plate only: the front plate sees the transverse section at phi, the rear plate the
//! section at phi + Delta (Delta the helix shift, as in `geometry::build`).
//!
//! [`MeshWindow`] decomposes the chamber once per pump, on a grid of section angles
//! phi_DC_MIN + j step (|j| <= J) for each plate, and keeps the chamber's region there,
//! cropped to the box every groove of the parameter space lies in. The groove-overlap
//! area A_g of a design at one angle is then the area of that region clipped by the
//! groove's rectangle: the same quantity as the `grooves[].overlap` the table builder
//! computes with a `geo` intersection (checked in the tests), with no decomposition and
//! no table rebuilt per design.
//!
//! * TF1 (Eq. 92) = |phi_DC_MIN - phi_GRV|: for the delivery groove phi_GRV is the angle at
//!   which its overlap with the chamber closes (the last grid angle with an overlap, the
//!   zero of the line through it and the sample before; half a step after it if the
//!   overlap was not falling), for the suction groove the angle
//!   at which it opens (mirror image). A groove whose connection does not close (open)
//!   inside the window has no phi_GRV there: TF1 is infinite and the search excludes the
//!   design. Either it never meets the chamber (it relieves nothing) or it is still open
//!   half a pitch from the minimum, where the neighbouring chamber takes over (with
//!   d = 0 the delivery groove reaches the line of centres and meets the suction side:
//!   counting its TF1 as the window's width would reward exactly the outlet-inlet path
//!   that Eq. 92 exists to rule out). An overlap below 1e-6 m_n^2 does not count as a
//!   connection (see [`MeshWindow::groove`]).
//! * TF2 (Eq. 93) = (1/n) sum_k [A - A_g](phi_DC_MIN -/+ k dphi), k = 1..n, minus for the
//!   delivery groove (before the minimum, still on the delivery side), plus for suction;
//!   A the chamber's area in the plate's section.
//!
//! TF1 is an angle and TF2 an area: the thesis adds them "with an equal weight" without
//! saying how it scales them. Here the sum is taken dimensionless: TF1 over the tooth pitch
//! angle 2 pi / z, TF2 over the mean chamber area at the same n points (so TF2 / A is the
//! fraction of the chamber section the groove leaves uncovered), each multiplied by its
//! weight ([`ObjectiveWeights`], 1 and 1 by default).

use super::parametrisation::{ParameterSpace, PlateDesign};
use super::OptimizeError;
use crate::config::{Plate, PortSide, PumpDefinition};
use crate::geometry::chambers::groove_rectangle;
use crate::geometry::poly::{self, P2};
use crate::geometry::{layout, surface_tables, PeriodicTable};
use rayon::prelude::*;

/// Overlap area [m_n^2] below which a groove (port, mesh link) is not a connection: the
/// decomposition leaves films of 1e-8 to 2e-7 mm2 where a chamber's outline runs along a
/// closed contact (measured on the reference pump), and 1e-6 m_n^2 (1e-5 mm2 there) at
/// 250 bar passes 0.6 A sqrt(2 dp / rho) = 1.5e-9 m3/s, 4e-6 of the pump's flow at
/// 1500 rev/min.
pub const CONNECTION_AREA: f64 = 1e-6;

/// Sampling of the geometric objectives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindowOptions {
    /// Number n of TF2 points (Eq. 93).
    pub points: usize,
    /// Their spacing dphi \[rad\].
    pub spacing: f64,
    /// Grid step of the section angles \[rad\]; `spacing` is rounded to a whole number of it.
    pub step: f64,
    /// Half-width of the angle window about phi_DC_MIN \[rad\]; below half a pitch, where the
    /// next chamber's minimum is.
    pub half_window: f64,
    /// Step of the chamber-volume table phi_DC_MIN is read from \[rad\].
    pub table_step: f64,
}

impl Default for WindowOptions {
    fn default() -> Self {
        WindowOptions {
            points: 5,
            spacing: 1f64.to_radians(),
            step: 0.25f64.to_radians(),
            half_window: 14f64.to_radians(),
            table_step: 0.25f64.to_radians(),
        }
    }
}

/// Weights of TF1 and TF2 in the objective (thesis: equal).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObjectiveWeights {
    pub tf1: f64,
    pub tf2: f64,
}

impl Default for ObjectiveWeights {
    fn default() -> Self {
        ObjectiveWeights { tf1: 1.0, tf2: 1.0 }
    }
}

/// The chamber at one section angle: its area and its region's rings (exteriors with
/// sign +1, holes -1), cropped to the parameter space's box.
#[derive(Debug, Clone)]
pub struct SectionSample {
    pub area: f64,
    pub rings: Vec<(f64, Vec<P2>)>,
}

impl SectionSample {
    /// Area of the chamber inside the rectangle [x0, x1, y0, y1] \[m2\].
    pub fn overlap(&self, rect: [f64; 4]) -> f64 {
        self.rings
            .iter()
            .map(|(sign, r)| sign * poly::ring_area(&poly::clip_ring_to_rect(r, rect)).abs())
            .sum::<f64>()
            .max(0.0)
    }
}

/// One gear's reference chamber around its phi_DC_MIN.
#[derive(Debug, Clone)]
pub struct ChamberWindow {
    /// phi_DC_MIN \[rad\] (shaft angle, the front plate's section angle).
    pub phi_min: f64,
    /// [front, rear] sections.
    pub plates: [Vec<SectionSample>; 2],
}

/// The reference chambers of G and N around their minimum volume on both plates, and what
/// the objectives need to place a design's rectangles. With dual-flank contact the pocket
/// trapped between two contacts is wholly one gear's chamber (chambers.rs), G's and N's in
/// turn: every groove must serve both, so each objective is taken on both chambers.
#[derive(Debug, Clone)]
pub struct MeshWindow {
    /// [G, N].
    pub chambers: [ChamberWindow; 2],
    /// Grid step \[rad\]; sample j of a plate is at phi_min + (j - J) step.
    pub step: f64,
    /// J: samples per plate are 2 J + 1.
    pub half_samples: usize,
    /// TF2 points n and their spacing in grid steps.
    pub points: usize,
    pub spacing_steps: usize,
    /// Centre distance a and normal module m_n \[m\].
    pub center_distance: f64,
    pub module: f64,
    /// Scales of the dimensionless sum: the tooth pitch angle \[rad\].
    pub angle_scale: f64,
}

/// TF1 and TF2 of one groove.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrooveObjectives {
    /// phi_GRV \[rad\].
    pub phi_grv: f64,
    /// TF1 \[rad\].
    pub tf1: f64,
    /// TF2 \[m2\].
    pub tf2: f64,
    /// Mean chamber area at the TF2 points \[m2\] (the scale of TF2).
    pub area_scale: f64,
}

/// The objectives of one plate design, on [G, N]'s chamber.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlateObjectives {
    pub delivery: [GrooveObjectives; 2],
    pub suction: [GrooveObjectives; 2],
}

impl PlateObjectives {
    /// The weighted dimensionless sum minimised by the search (module docs).
    pub fn total(&self, w: &ObjectiveWeights, angle_scale: f64) -> f64 {
        self.delivery
            .iter()
            .chain(&self.suction)
            .map(|g| w.tf1 * g.tf1 / angle_scale + w.tf2 * g.tf2 / g.area_scale)
            .sum()
    }
}

fn plate_index(p: Plate) -> usize {
    match p {
        Plate::Front => 0,
        Plate::Rear => 1,
    }
}

impl MeshWindow {
    /// Decompose `pump`'s chamber around its minimum volume, for designs of `space`.
    pub fn for_pump(
        pump: &PumpDefinition,
        space: &ParameterSpace,
        options: &WindowOptions,
    ) -> Result<Self, OptimizeError> {
        space.validate()?;
        let (half_samples, spacing_steps) = check_options(options)?;
        let tables = surface_tables(pump, options.table_step).map_err(OptimizeError::from)?;
        // The regions do not depend on the grooves: decompose without them.
        let mut bare = pump.clone();
        bare.grooves.clear();
        let lay = layout(&bare).map_err(OptimizeError::from)?;
        let delta = lay.pair.helix_shift();
        let a = lay.pair.center_distance;
        let m = lay.pair.normal_module;
        let [half_w, reach] = space.extent();
        let crop = [
            0.5 * a - half_w * m,
            0.5 * a + half_w * m,
            -reach * m,
            reach * m,
        ];
        let step = options.step;
        let section = |gear: usize, phi_min: f64, offset: f64| -> Vec<SectionSample> {
            (0..=2 * half_samples)
                .into_par_iter()
                .map(|j| {
                    let phi = phi_min + (j as f64 - half_samples as f64) * step + offset;
                    let snap = lay.snapshot(phi, true);
                    let regions = snap.regions.as_ref().expect("regions were requested");
                    let (region, state) = if gear == 0 {
                        (&regions.drive[0], &snap.drive[0])
                    } else {
                        (&regions.driven[0], &snap.driven[0])
                    };
                    let mut rings = Vec::new();
                    for p in region {
                        rings.push((1.0, poly::ring_points(p.exterior())));
                        for h in p.interiors() {
                            rings.push((-1.0, poly::ring_points(h)));
                        }
                    }
                    let rings = rings
                        .into_iter()
                        .map(|(s, r)| (s, poly::clip_ring_to_rect(&r, crop)))
                        .filter(|(_, r)| r.len() >= 3)
                        .collect();
                    SectionSample {
                        area: state.area,
                        rings,
                    }
                })
                .collect()
        };
        let chamber = |gear: usize| {
            let volume = if gear == 0 {
                &tables.drive.volume
            } else {
                &tables.driven.volume
            };
            let phi_min = minimum_angle(volume, tables.dphi);
            ChamberWindow {
                phi_min,
                plates: [section(gear, phi_min, 0.0), section(gear, phi_min, delta)],
            }
        };
        Ok(MeshWindow {
            chambers: [chamber(0), chamber(1)],
            step,
            half_samples,
            points: options.points,
            spacing_steps,
            center_distance: a,
            module: m,
            angle_scale: std::f64::consts::TAU / lay.pair.teeth as f64,
        })
    }

    /// TF1 and TF2 on chamber `gear` (0 G, 1 N) of the groove `rect_modules` ([W, h, d])
    /// cut from `port` in `plate`.
    pub fn groove(
        &self,
        gear: usize,
        plate: Plate,
        port: PortSide,
        rect_modules: [f64; 3],
    ) -> GrooveObjectives {
        let chamber = &self.chambers[gear];
        let samples = &chamber.plates[plate_index(plate)];
        let tiny = CONNECTION_AREA * self.module * self.module;
        let rect = groove_rectangle(self.center_distance, self.module, rect_modules, port);
        let jj = self.half_samples as isize;
        let angle = |j: isize| (j - jj) as f64 * self.step; // relative to phi_min
        let ov = |j: isize| samples[j as usize].overlap(rect);
        let last = 2 * jj;
        // Delivery: scan back from the window's end for the last overlap; suction: forward
        // from its start for the first.
        let (range, dir): (Vec<isize>, isize) = match port {
            PortSide::Outlet => ((0..=last).rev().collect(), -1),
            PortSide::Inlet => ((0..=last).collect(), 1),
        };
        let mut phi_grv = f64::INFINITY;
        let mut seen_zero = false;
        for j in range {
            let a = ov(j);
            if a > tiny {
                phi_grv = if !seen_zero {
                    // overlap all through the window: it never closes (opens) inside it
                    f64::INFINITY
                } else {
                    {
                        // zero of the line through samples j and j + dir (the one before
                        // it in time), kept between j and the zero sample z
                        let k = j + dir;
                        let b = if (0..=last).contains(&k) { ov(k) } else { 0.0 };
                        let t = if b > a {
                            (a / (b - a)).clamp(0.0, 1.0)
                        } else {
                            0.5
                        };
                        angle(j) - dir as f64 * t * self.step
                    }
                };
                break;
            }
            seen_zero = true;
        }
        let tf1 = phi_grv.abs();
        let sign: isize = match port {
            PortSide::Outlet => -1,
            PortSide::Inlet => 1,
        };
        let (mut sum, mut area_sum) = (0.0, 0.0);
        for k in 1..=self.points as isize {
            let j = jj + sign * k * self.spacing_steps as isize;
            let s = &samples[j as usize];
            sum += s.area - s.overlap(rect);
            area_sum += s.area;
        }
        let n = self.points as f64;
        GrooveObjectives {
            phi_grv: chamber.phi_min + phi_grv, // infinite if none
            tf1,
            tf2: sum / n,
            area_scale: area_sum / n,
        }
    }

    /// TF1 and TF2 of both grooves of a plate design.
    pub fn plate(&self, plate: Plate, d: &PlateDesign) -> PlateObjectives {
        let (out, inl) = (d.rectangle(PortSide::Outlet), d.rectangle(PortSide::Inlet));
        PlateObjectives {
            delivery: [0, 1].map(|g| self.groove(g, plate, PortSide::Outlet, out)),
            suction: [0, 1].map(|g| self.groove(g, plate, PortSide::Inlet, inl)),
        }
    }
}

/// Samples per half window and the TF2 spacing in steps, or a clear error.
fn check_options(o: &WindowOptions) -> Result<(usize, usize), OptimizeError> {
    let bad = |field: &str, value: String, allowed: &str| OptimizeError::Option {
        field: field.to_string(),
        value,
        allowed: allowed.into(),
    };
    let deg = |x: f64| format!("{} deg", x.to_degrees());
    if !(o.step.is_finite() && o.step >= 0.01f64.to_radians() && o.step <= 2f64.to_radians()) {
        return Err(bad("step (--angle-step-deg)", deg(o.step), "0.01 to 2 deg"));
    }
    if !(o.spacing.is_finite() && o.spacing >= o.step) {
        return Err(bad(
            "spacing (--spacing-deg)",
            deg(o.spacing),
            "at least the grid step",
        ));
    }
    if o.points == 0 || o.points > 1000 {
        return Err(bad(
            "points (--points)",
            o.points.to_string(),
            "1 to 1000 points",
        ));
    }
    let spacing_steps = (o.spacing / o.step).round() as usize;
    let reach = o.points as f64 * spacing_steps as f64 * o.step;
    if !(o.half_window.is_finite() && o.half_window >= reach && o.half_window <= 45f64.to_radians())
    {
        return Err(bad(
            "half_window (--window-deg)",
            deg(o.half_window),
            &format!(
                "at least points x spacing = {:.3} deg, at most 45 deg",
                reach.to_degrees()
            ),
        ));
    }
    Ok(((o.half_window / o.step).ceil() as usize, spacing_steps))
}

/// Angle of the minimum of a periodic table \[rad\]: the smallest sample refined by the
/// parabola through it and its two neighbours.
pub fn minimum_angle(table: &PeriodicTable, dphi: f64) -> f64 {
    let v = &table.values;
    let n = v.len();
    let i = (0..n)
        .min_by(|&a, &b| v[a].total_cmp(&v[b]))
        .expect("a table has samples");
    let (l, c, r) = (v[(i + n - 1) % n], v[i], v[(i + 1) % n]);
    let curv = l - 2.0 * c + r;
    let shift = if curv > 0.0 {
        (0.5 * (l - r) / curv).clamp(-0.5, 0.5)
    } else {
        0.0
    };
    (i as f64 + shift) * dphi
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A window computed by hand: m_n = 1, a = 0, phi_DC_MIN = 0, step 0.25, J = 12,
    /// TF2 at n = 2 points 0.5 apart, pitch 2; G and N alike. The chamber at relative angle phi is the
    /// rectangle x in [-2, 2], y in [c - 1, c + 1], c = -phi (area 8): it crosses the line
    /// of centres downwards, as the trapped chamber passes from delivery to suction.
    pub(crate) fn sliding_square() -> MeshWindow {
        let samples = (0..=24)
            .map(|j| {
                let c = -((j as f64 - 12.0) * 0.25);
                SectionSample {
                    area: 8.0,
                    rings: vec![(
                        1.0,
                        vec![
                            [-2.0, c - 1.0],
                            [2.0, c - 1.0],
                            [2.0, c + 1.0],
                            [-2.0, c + 1.0],
                        ],
                    )],
                }
            })
            .collect::<Vec<_>>();
        let chamber = ChamberWindow {
            phi_min: 0.0,
            plates: [samples.clone(), samples],
        };
        MeshWindow {
            chambers: [chamber.clone(), chamber],
            step: 0.25,
            half_samples: 12,
            points: 2,
            spacing_steps: 2,
            center_distance: 0.0,
            module: 1.0,
            angle_scale: 2.0,
        }
    }

    #[test]
    fn tf1_and_tf2_of_rectangles_against_a_sliding_chamber_match_the_hand_values() {
        let w = sliding_square();
        // Delivery groove y in [d1, d1 + h]: overlap while c + 1 > d1, closes at phi = 1 - d1.
        // d1 = 1, W = 3, h = 1: closes at 0 (TF1 = 0); at phi = -0.5, -1 the overlap is
        // 3 x 0.5 and 3 x 1, TF2 = ((8 - 1.5) + (8 - 3)) / 2 = 5.75.
        let g = w.groove(0, Plate::Front, PortSide::Outlet, [3.0, 1.0, 1.0]);
        assert!(g.tf1.abs() < 1e-12, "{g:?}");
        assert!((g.tf2 - 5.75).abs() < 1e-12, "{g:?}");
        assert_eq!(g.area_scale, 8.0);
        // d1 = 0.5: closes at 0.5 (between grid angles 0.25 and 0.5: found by the line),
        // overlap 3 x 1 at both points, TF2 = 5.
        let g = w.groove(0, Plate::Rear, PortSide::Outlet, [3.0, 1.0, 0.5]);
        assert!((g.tf1 - 0.5).abs() < 1e-12, "{g:?}");
        assert!((g.tf2 - 5.0).abs() < 1e-12, "{g:?}");
        // Suction groove y in [-(d2 + h), -d2]: overlap once c - 1 < -d2, opens at d2 - 1.
        // d2 = 1.5, W = 2, h = 1: opens at 0.5 (TF1 0.5); at phi = 0.5 no overlap, at
        // phi = 1 (chamber y in [-2, 0]) 2 x 0.5: TF2 = (8 + 7) / 2 = 7.5.
        let g = w.groove(0, Plate::Front, PortSide::Inlet, [2.0, 1.0, 1.5]);
        assert!((g.tf1 - 0.5).abs() < 1e-12, "{g:?}");
        assert!((g.tf2 - 7.5).abs() < 1e-12, "{g:?}");
        // A groove beyond the chamber's reach never opens: no phi_GRV, the design is out.
        let g = w.groove(0, Plate::Front, PortSide::Inlet, [2.0, 1.0, 4.5]);
        assert!(g.tf1.is_infinite(), "{g:?}");
        assert!((g.tf2 - 8.0).abs() < 1e-12, "{g:?}");
        // With d1 = -3 (past the window) the delivery groove never closes: out as well.
        let g = w.groove(0, Plate::Front, PortSide::Outlet, [2.0, 6.0, -3.0]);
        assert!(g.tf1.is_infinite(), "{g:?}");
    }

    #[test]
    fn options_out_of_range_are_refused_with_the_field_named() {
        let o = WindowOptions {
            half_window: 2f64.to_radians(),
            ..WindowOptions::default()
        };
        let e = check_options(&o).unwrap_err().to_string();
        assert!(e.contains("half_window (--window-deg)` = 2 deg"), "{e}");
    }
}
