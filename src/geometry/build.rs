//! Assembly of the surface tables from the per-angle decomposition.
//!
//! Speed: chamber k at phi is chamber 0 at phi - k pitch, so one decomposition at phi fills
//! z samples of each reference table; only the n/z angles of one pitch are decomposed.
//! Helical gears (Eq. 9-11): every slice is the front section turned by the helix, so a 3D
//! table is the face-width integral of the spur (per unit width) table over the helix
//! shift window: b/Delta * integral_0^Delta A(phi + s) ds, Delta = b tan(beta) / r_p, done
//! exactly for the piecewise-linear interpolant of the samples (a periodic running mean).
//! Grooves act only on the end faces: front groove tables are the section at phi, rear
//! groove tables the section at phi + Delta.

use super::chambers::{Layout, Snapshot};
use super::gear::GearPair;
use super::tables::*;
use crate::config::{Plate, PumpDefinition};
use crate::error::{ConfigError, GeometryError};
use rayon::prelude::*;
use rustfft::{num_complex::Complex, FftPlanner};
use std::collections::BTreeMap;
use std::f64::consts::TAU;

/// Polygon overlap of the two gears above which the geometry is refused, relative to
/// m_n^2 (the polygons of conjugate involutes touch, their chords overlap by ~1e-12 m_n^2).
const INTERFERENCE_AREA: f64 = 1e-5;

/// Options of the table builder.
#[derive(Debug, Clone, Copy)]
pub struct BuildOptions {
    /// Average over the helix (Eq. 9-11). `false` gives the transverse (spur) section
    /// extruded over the face width, for comparisons.
    pub helical: bool,
}

impl Default for BuildOptions {
    fn default() -> Self {
        Self { helical: true }
    }
}

/// The number of samples per revolution for a requested step: a multiple of 2 z (so that
/// one pitch and half a pitch are whole numbers of samples), as close to 2 pi / dphi as
/// possible. The tables' `dphi` is 2 pi / n.
pub fn sample_count(teeth: usize, dphi_rad: f64) -> usize {
    let unit = 2 * teeth;
    let k = ((TAU / dphi_rad) / unit as f64).round().max(1.0) as usize;
    k * unit
}

/// Build every surface table of the pump at (about) `dphi_rad` (see [`sample_count`]).
pub fn build_tables(pump: &PumpDefinition, dphi_rad: f64) -> Result<SurfaceTables, GeometryError> {
    build_tables_with(pump, dphi_rad, BuildOptions::default())
}

/// The layout (gears, bores, ports, grooves) of a pump, checked.
pub fn layout(pump: &PumpDefinition) -> Result<Layout, GeometryError> {
    pump.validate()?;
    let pair = GearPair::from_definition(pump)?;
    Layout::new(pump, pair)
}

pub fn build_tables_with(
    pump: &PumpDefinition,
    dphi_rad: f64,
    options: BuildOptions,
) -> Result<SurfaceTables, GeometryError> {
    if !(dphi_rad.is_finite() && dphi_rad > 1e-4f64.to_radians() && dphi_rad <= 5f64.to_radians()) {
        return Err(GeometryError::Config(ConfigError::OutOfRange {
            location: String::new(),
            field: "dphi".into(),
            value: format!("{} deg", dphi_rad.to_degrees()),
            allowed: "allowed range is (0.0001, 5] deg".into(),
        }));
    }
    let layout = layout(pump)?;
    let pair = &layout.pair;
    let z = pair.teeth;
    let n = sample_count(z, dphi_rad);
    let h = TAU / n as f64;
    let m = n / z;
    let snaps: Vec<Snapshot> = (0..m)
        .into_par_iter()
        .map(|i| layout.snapshot(i as f64 * h, false))
        .collect();
    let (worst_phi, worst) = snaps
        .iter()
        .map(|s| (s.phi, s.overlap_area))
        .fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
    let limit = INTERFERENCE_AREA * pair.normal_module.powi(2);
    if worst > limit {
        return Err(GeometryError::Impossible(format!(
            "interference: at shaft angle {:.3} deg (and every pitch, {:.3} deg, after it) the \
             tooth outlines overlap by {:.3e} mm2 (allowed {:.1e} mm2), one tooth {:.4} mm deep \
             inside the other; check the centre distance, the profile shift, the addendum{}",
            worst_phi.to_degrees(),
            pair.profile.pitch().to_degrees(),
            worst * 1e6,
            limit * 1e6,
            penetration_depth(pair, worst_phi) * 1e3,
            if pump.gears.profile_dxf.is_some() {
                " and the tooth drawing (`gears.profile_dxf`)"
            } else {
                ""
            }
        )));
    }
    let section = Section::gather(&layout, &snaps, n);
    Ok(assemble(pump, &layout, section, h, options))
}

/// How deep the two gears' outlines reach into each other at shaft angle phi [m]: the
/// largest distance from a vertex of their overlap to the outline it lies inside of (each
/// vertex of the overlap is on one outline and inside the other).
fn penetration_depth(pair: &GearPair, phi: f64) -> f64 {
    use super::poly::{self, P2};
    use geo::BooleanOps;
    let window = 0.8;
    let g = pair.placed_window(super::Gear::Drive, phi, 0.0, window);
    let n = pair.placed_window(super::Gear::Driven, phi, 0.0, window);
    let body = |centre: P2, run: &[P2]| {
        let mut ring = vec![centre];
        ring.extend_from_slice(run);
        geo::MultiPolygon::new(vec![poly::polygon(&ring)])
    };
    let overlap = body([0.0, 0.0], &g).intersection(&body([pair.center_distance, 0.0], &n));
    let to_chain = |p: P2, c: &[P2]| {
        c.windows(2)
            .map(|w| poly::point_segment(p, w[0], w[1]).0)
            .fold(f64::INFINITY, f64::min)
    };
    poly::exteriors(&overlap)
        .iter()
        .flatten()
        .map(|&p| to_chain(p, &g).max(to_chain(p, &n)))
        .fold(0.0, f64::max)
}

/// The reference-chamber tables of the transverse section, per unit face width.
pub(crate) struct Section {
    pub n: usize,
    pub gears: [GearSection; 2],
    /// Mesh connections G chamber 0 -> N chamber `offset`: link length [m].
    pub mesh: BTreeMap<usize, Vec<f64>>,
}

#[derive(Clone)]
pub(crate) struct GearSection {
    pub area: Vec<f64>,
    pub inlet: Vec<f64>,
    pub outlet: Vec<f64>,
    /// per groove: overlap area, overlap perimeter, wetted length
    pub grooves: Vec<[Vec<f64>; 3]>,
    /// load on [G, N] x [Fx, Fy, M]
    pub loads: [[Vec<f64>; 3]; 2],
    pub tip_sealing: Vec<f64>,
}

impl GearSection {
    fn new(n: usize, grooves: usize) -> Self {
        let v = || vec![0.0; n];
        GearSection {
            area: v(),
            inlet: v(),
            outlet: v(),
            grooves: (0..grooves).map(|_| [v(), v(), v()]).collect(),
            loads: [[v(), v(), v()], [v(), v(), v()]],
            tip_sealing: v(),
        }
    }
}

impl Section {
    fn gather(layout: &Layout, snaps: &[Snapshot], n: usize) -> Self {
        let z = layout.pair.teeth;
        let m = n / z;
        let ng = layout.grooves.len();
        let mut gears = [GearSection::new(n, ng), GearSection::new(n, ng)];
        let mut mesh: BTreeMap<usize, Vec<f64>> = BTreeMap::new();
        for (i, s) in snaps.iter().enumerate() {
            for k in 0..z {
                // chamber k at phi_i is chamber 0 at phi_i - k pitch
                let t = (i + n - k * m) % n;
                for (gi, (states, seal)) in [
                    (&s.drive, &s.drive_tip_sealing),
                    (&s.driven, &s.driven_tip_sealing),
                ]
                .into_iter()
                .enumerate()
                {
                    let st = &states[k];
                    let g = &mut gears[gi];
                    g.area[t] = st.area;
                    g.inlet[t] = st.inlet_length;
                    g.outlet[t] = st.outlet_length;
                    for (j, gr) in st.grooves.iter().enumerate() {
                        for (c, value) in gr.iter().enumerate() {
                            g.grooves[j][c][t] = *value;
                        }
                    }
                    for c in 0..3 {
                        g.loads[0][c][t] = st.load_drive[c];
                        g.loads[1][c][t] = st.load_driven[c];
                    }
                    g.tip_sealing[t] = seal[k];
                }
            }
            for l in &s.links {
                let offset = (l.driven + z - l.drive) % z;
                let t = (i + n - l.drive * m) % n;
                mesh.entry(offset).or_insert_with(|| vec![0.0; n])[t] += l.length;
            }
        }
        Section { n, gears, mesh }
    }
}

/// Exact mean of the periodic piecewise-linear interpolant of `v` (spacing h) over
/// [phi_i, phi_i + delta], for every sample i. `delta = 0` returns the samples.
pub fn window_average(v: &[f64], h: f64, delta: f64) -> Vec<f64> {
    if delta == 0.0 {
        return v.to_vec();
    }
    let n = v.len();
    let mut c = vec![0.0; n + 1];
    for j in 0..n {
        c[j + 1] = c[j] + 0.5 * h * (v[j] + v[(j + 1) % n]);
    }
    let total = c[n];
    let period = h * n as f64;
    let prim = |x: f64| {
        let q = (x / period).floor();
        let xr = x - q * period;
        let j = ((xr / h).floor() as usize).min(n - 1);
        let t = xr / h - j as f64;
        let (a, b) = (v[j], v[(j + 1) % n]);
        q * total + c[j] + h * (a * t + 0.5 * (b - a) * t * t)
    };
    (0..n)
        .map(|i| {
            let x = i as f64 * h;
            (prim(x + delta) - prim(x)) / delta
        })
        .collect()
}

/// Linear interpolation of the periodic samples at phi_i + shift.
pub fn shifted(v: &[f64], h: f64, shift: f64) -> Vec<f64> {
    let t = PeriodicTable::new(v.to_vec());
    (0..v.len())
        .map(|i| t.linear(h, i as f64 * h + shift))
        .collect()
}

/// Derivative at the samples of the periodic cubic spline through them: the slopes m_i
/// solve m_{i-1} + 4 m_i + m_{i+1} = 3 (y_{i+1} - y_{i-1}) / h, a circulant system solved
/// with the FFT (eigenvalues 4 + 2 cos(2 pi k / n)).
pub fn spline_derivative(y: &[f64], h: f64) -> Vec<f64> {
    let n = y.len();
    let mut planner = FftPlanner::<f64>::new();
    let fwd = planner.plan_fft_forward(n);
    let inv = planner.plan_fft_inverse(n);
    let mut buf: Vec<Complex<f64>> = (0..n)
        .map(|i| Complex::new(3.0 * (y[(i + 1) % n] - y[(i + n - 1) % n]) / h, 0.0))
        .collect();
    fwd.process(&mut buf);
    for (k, c) in buf.iter_mut().enumerate() {
        *c /= 4.0 + 2.0 * (TAU * k as f64 / n as f64).cos();
    }
    inv.process(&mut buf);
    buf.iter().map(|c| c.re / n as f64).collect()
}

/// D_h = 4 A / P of a slot of length `l` across a face width `b`: 2 b l / (b + l).
fn slot_diameter(b: f64, l: f64) -> f64 {
    if l <= 0.0 {
        0.0
    } else {
        2.0 * b * l / (b + l)
    }
}

fn assemble(
    pump: &PumpDefinition,
    layout: &Layout,
    s: Section,
    h: f64,
    options: BuildOptions,
) -> SurfaceTables {
    let pair = &layout.pair;
    let b = pair.face_width;
    let delta = if options.helical {
        pair.helix_shift()
    } else {
        0.0
    };
    let avg = |v: &[f64]| window_average(v, h, delta);
    let scaled = |v: &[f64]| -> Vec<f64> { avg(v).into_iter().map(|x| x * b).collect() };
    // Axial thrust per unit pressure: F_z = -tau M, tau the teeth twist per unit length as
    // a counter-clockwise angle: the section at depth z is the front one at phi + z Delta/b,
    // so G's teeth twist by -Delta/b and N's by +Delta/b (see chambers/loads docs).
    let twist = delta / b;
    let tables_for = |gs: &GearSection| -> ChamberTables {
        let volume = scaled(&gs.area);
        let dvolume = spline_derivative(&volume, h);
        let orifice = |len: &[f64]| {
            let lbar = avg(len);
            OrificeTable {
                area: PeriodicTable::new(lbar.iter().map(|l| b * l).collect()),
                hydraulic_diameter: PeriodicTable::new(
                    lbar.iter().map(|&l| slot_diameter(b, l)).collect(),
                ),
            }
        };
        let grooves = pump
            .grooves
            .iter()
            .zip(&layout.grooves)
            .enumerate()
            .map(|(j, (g, rect))| {
                let shift = match g.plate {
                    Plate::Front => 0.0,
                    Plate::Rear => delta,
                };
                let [ov, per, wet] = &gs.grooves[j];
                let (ov, per, wet) = (
                    shifted(ov, h, shift),
                    shifted(per, h, shift),
                    shifted(wet, h, shift),
                );
                let d = rect.depth;
                let mut area = Vec::with_capacity(ov.len());
                let mut dh = Vec::with_capacity(ov.len());
                for i in 0..ov.len() {
                    let a_lat = d * wet[i];
                    area.push(ov[i].min(a_lat).max(0.0));
                    let d_ov = if per[i] > 0.0 {
                        4.0 * ov[i] / per[i]
                    } else {
                        0.0
                    };
                    let d_lat = if wet[i] > 0.0 {
                        2.0 * d * wet[i] / (d + wet[i])
                    } else {
                        0.0
                    };
                    dh.push(d_ov.min(d_lat).max(0.0));
                }
                OrificeTable {
                    area: PeriodicTable::new(area),
                    hydraulic_diameter: PeriodicTable::new(dh),
                }
            })
            .collect();
        let load = |gear: usize, sign: f64| {
            let moment = scaled(&gs.loads[gear][2]);
            LoadCoefficients {
                force_x: PeriodicTable::new(scaled(&gs.loads[gear][0])),
                force_y: PeriodicTable::new(scaled(&gs.loads[gear][1])),
                force_axial: PeriodicTable::new(
                    moment.iter().map(|mm| sign * twist * mm).collect(),
                ),
                moment: PeriodicTable::new(moment),
            }
        };
        ChamberTables {
            volume: PeriodicTable::new(volume),
            dvolume_dphi: PeriodicTable::new(dvolume),
            inlet: orifice(&gs.inlet),
            outlet: orifice(&gs.outlet),
            grooves,
            tip_gap: PeriodicTable::new(vec![pair.bore_radius - pair.tip_radius; s.n]),
            tip_sealing_length: PeriodicTable::new(avg(&gs.tip_sealing)),
            // G: tau = -Delta/b -> F_z = +twist M; N: tau = +Delta/b -> F_z = -twist M.
            load_on_drive: load(0, 1.0),
            load_on_driven: load(1, -1.0),
        }
    };
    let drive = tables_for(&s.gears[0]);
    let driven = tables_for(&s.gears[1]);
    let mesh = s
        .mesh
        .iter()
        .map(|(&offset, len)| {
            let lbar = avg(len);
            MeshConnection {
                from: Gear::Drive,
                to: Gear::Driven,
                to_index: offset,
                orifice: OrificeTable {
                    area: PeriodicTable::new(lbar.iter().map(|l| b * l).collect()),
                    hydraulic_diameter: PeriodicTable::new(
                        lbar.iter().map(|&l| slot_diameter(b, l)).collect(),
                    ),
                },
            }
        })
        .collect();
    let zero_load = || LoadCoefficients {
        force_x: PeriodicTable::zeros(s.n),
        force_y: PeriodicTable::zeros(s.n),
        moment: PeriodicTable::zeros(s.n),
        force_axial: PeriodicTable::zeros(s.n),
    };
    let z = pair.teeth as f64;
    let swing = |c: &ChamberTables| c.volume.max() - c.volume.min();
    let displacement_m3 = z * swing(&drive) + z * swing(&driven);
    let prof = &pair.profile;
    let slices = pump.leakage.side_slices as usize;
    let (r_a, r_f) = (prof.tip_radius, prof.root_radius);
    let slice_h = (r_a - r_f) / slices as f64;
    // Eq. 7: sum of b_slice / l_slice over the n slices of the tooth (equal heights, l the
    // tooth thickness at the slice's mid radius).
    let side = (0..slices)
        .map(|i| {
            let r = r_f + (i as f64 + 0.5) * slice_h;
            slice_h / prof.tooth_thickness_at(r)
        })
        .sum();
    // Eq. 8: root arc of one space over (root radius - shaft radius).
    let root_arc = r_f * prof.pitch() - prof.tooth_thickness_at(r_f * (1.0 + 1e-9));
    let shaft_r = pump.housing.si().shaft_radius;
    SurfaceTables {
        dphi: h,
        summary: GearPairSummary {
            teeth: pair.teeth,
            face_width_m: b,
            center_distance_m: pair.center_distance,
            tip_radius_m: r_a,
            root_radius_m: r_f,
            base_radius_m: pair.base_radius,
            working_pitch_radius_m: pair.working_pitch_radius(),
            working_pressure_angle_rad: pair.working_pressure_angle,
            transverse_contact_ratio: pair.transverse_contact_ratio(),
            overlap_ratio: pair.overlap_ratio(),
            bore_radius_m: pair.bore_radius,
            helix_shift_rad: pair.helix_shift(),
            driven_rotation_offset_rad: pair.driven_offset,
            backlash_m: pair.backlash,
        },
        drive,
        driven,
        mesh,
        inlet_load_on_drive: zero_load(),
        inlet_load_on_driven: zero_load(),
        outlet_load_on_drive: zero_load(),
        outlet_load_on_driven: zero_load(),
        leakage: LeakageGeometry {
            tip_land_width: 2.0 * prof.tip_half_angle * r_a,
            side_slices_width_over_length: side,
            radial_width_over_length: root_arc / (r_f - shaft_r),
        },
        displacement_m3,
    }
}
