//! `gearpump tables`: build the surface tables of a pump, print a summary, write
//! `summary.json`, one CSV per table family, and optionally plots and an animation.

use gearpump::config::units::{CM3, MM};
use gearpump::geometry::kinematics::{
    integral, kinematic_flow, kinematic_flow_single_flank, nonuniformity, single_flank_displacement,
};
use gearpump::geometry::*;
use gearpump::PumpDefinition;
use plotters::prelude::*;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Options of the subcommand.
#[derive(clap::Args)]
pub struct Options {
    /// Pump definition (TOML); the embedded reference pump when absent.
    #[arg(long)]
    pub pump: Option<PathBuf>,
    /// Sample step in driving-shaft angle [deg] (rounded so that a revolution holds a
    /// multiple of 2 z samples).
    #[arg(long = "dphi", value_name = "DEG", default_value_t = 0.25)]
    pub dphi_deg: f64,
    /// Output directory.
    #[arg(long, value_name = "DIR", default_value = "out/tables")]
    pub out: PathBuf,
    /// Write PNG plots of the main tables.
    #[arg(long)]
    pub plot: bool,
    /// Write an animated GIF of the meshing gears (meshing.gif).
    #[arg(long)]
    pub animate: bool,
    /// With --animate, also write four frames as PNG files.
    #[arg(long)]
    pub png_frames: bool,
    /// Print summary.json to standard output instead of the human summary.
    #[arg(long)]
    pub json: bool,
    /// Also draw the pump in use into DIR/pump.dxf (gear outlines at phi = 0, housing bore,
    /// grooves, each on its own layer, in mm) and write DIR/pump_dxf.toml, the same pump
    /// reading its profile and grooves from that drawing.
    #[arg(long, value_name = "DIR")]
    pub dxf: Option<PathBuf>,
}

/// The keys of `summary.json`, engineering units named in the keys.
#[derive(Serialize)]
struct Summary {
    pump: String,
    samples: usize,
    dphi_deg: f64,
    displacement_cm3: f64,
    displacement_single_flank_formula_cm3: f64,
    displacement_upper_bound_cm3: f64,
    /// z (Smax - Smin) of the pockets between driving contacts (each G chamber with the N
    /// chamber across its backlash gap): the displacement with an unrestricted gap.
    displacement_single_flank_cm3: f64,
    center_distance_mm: f64,
    backlash_mm: f64,
    tip_radius_mm: f64,
    /// r + (h_a* + x) m_n - r_a: how much the tip is shortened to keep the working clearance
    /// c* m_n (ISO 21771), or by the drawing's `tip_diameter_mm`.
    tip_shortening_mm: f64,
    root_radius_mm: f64,
    base_radius_mm: f64,
    bore_radius_mm: f64,
    working_pressure_angle_deg: f64,
    transverse_contact_ratio: f64,
    overlap_ratio: f64,
    helix_shift_deg: f64,
    chamber_volume_max_mm3: f64,
    chamber_volume_min_mm3: f64,
    kinematic_flow_nonuniformity: f64,
    kinematic_flow_nonuniformity_single_flank_formula: f64,
    /// Non-uniformity of the kinematic delivery of those pockets.
    kinematic_flow_nonuniformity_single_flank: f64,
    kinematic_displacement_cm3: f64,
    /// Per groove: the area of its outline, and the part of it over fluid (the sum of its
    /// overlaps with every chamber) at phi = 0.
    groove_outline_area_mm2: Vec<f64>,
    groove_open_area_phi0_mm2: Vec<f64>,
}

pub fn run(o: Options) -> Result<(), String> {
    let pump = super::load_pump(o.pump.as_ref())?;
    let tables = build_tables(&pump, o.dphi_deg.to_radians()).map_err(|e| e.to_string())?;
    let lay = layout(&pump).map_err(|e| e.to_string())?;
    std::fs::create_dir_all(&o.out)
        .map_err(|e| format!("cannot create `{}`: {e}", o.out.display()))?;
    let q = kinematic_flow(&tables);
    let pair = &lay.pair;
    let s = &tables.summary;
    let vmax = tables.drive.volume.max().max(tables.driven.volume.max());
    let vmin = tables.drive.volume.min().min(tables.driven.volume.min());
    let summary = Summary {
        pump: pump.name.clone(),
        samples: tables.samples(),
        dphi_deg: tables.dphi.to_degrees(),
        displacement_cm3: CM3.from_si(tables.displacement_m3),
        displacement_single_flank_formula_cm3: CM3
            .from_si(pair.displacement_single_flank_formula()),
        displacement_upper_bound_cm3: CM3.from_si(pair.displacement_upper_bound()),
        displacement_single_flank_cm3: CM3.from_si(single_flank_displacement(&tables)),
        center_distance_mm: MM.from_si(s.center_distance_m),
        backlash_mm: MM.from_si(pair.backlash),
        tip_radius_mm: MM.from_si(s.tip_radius_m),
        tip_shortening_mm: MM.from_si(pair.tip_shortening),
        root_radius_mm: MM.from_si(s.root_radius_m),
        base_radius_mm: MM.from_si(s.base_radius_m),
        bore_radius_mm: MM.from_si(s.bore_radius_m),
        working_pressure_angle_deg: s.working_pressure_angle_rad.to_degrees(),
        transverse_contact_ratio: s.transverse_contact_ratio,
        overlap_ratio: s.overlap_ratio,
        helix_shift_deg: s.helix_shift_rad.to_degrees(),
        chamber_volume_max_mm3: vmax * 1e9,
        chamber_volume_min_mm3: vmin * 1e9,
        kinematic_flow_nonuniformity: nonuniformity(&q),
        kinematic_flow_nonuniformity_single_flank_formula: pair
            .nonuniformity_single_flank_formula(),
        kinematic_flow_nonuniformity_single_flank: nonuniformity(&kinematic_flow_single_flank(
            &tables,
        )),
        kinematic_displacement_cm3: CM3.from_si(integral(&q, tables.dphi)),
        groove_outline_area_mm2: lay
            .grooves
            .iter()
            .map(|g| gearpump::geometry::poly::ring_area(&g.outline()).abs() * 1e6)
            .collect(),
        groove_open_area_phi0_mm2: {
            let snap = lay.snapshot(0.0, false);
            (0..lay.grooves.len())
                .map(|j| {
                    snap.drive
                        .iter()
                        .chain(&snap.driven)
                        .map(|c| c.grooves[j][0])
                        .sum::<f64>()
                        * 1e6
                })
                .collect()
        },
    };
    let json = serde_json::to_string_pretty(&summary).expect("summary serialises");
    write(&o.out.join("summary.json"), &(json.clone() + "\n"))?;
    write_csvs(&o.out, &pump, &tables, &q)?;
    // Every control volume and connection, to rebuild the network outside this program.
    let network = gearpump::hydraulics::Network::new(&pump, std::sync::Arc::new(tables.clone()));
    let description =
        serde_json::to_string_pretty(&network.describe()).map_err(|e| e.to_string())?;
    write(&o.out.join("network.json"), &(description + "\n"))?;
    let mut drawn = Vec::new();
    if let Some(dir) = &o.dxf {
        drawn = gearpump::geometry::dxf_export::write_drawing(&pump, &lay, dir)?;
    }
    // Say where every file went (on stderr: stdout may carry the JSON).
    if o.plot {
        let written = plot_tables(&o.out, &pump, &tables, &q).map_err(|e| format!("plot: {e}"))?;
        for path in written {
            eprintln!("wrote {}", path.display());
        }
    }
    if o.animate {
        animate(&o.out, &pump, &lay, o.png_frames).map_err(|e| format!("animation: {e}"))?;
        eprintln!("wrote {}", o.out.join("meshing.gif").display());
    }
    if o.json {
        println!("{json}");
    } else {
        println!("{}", pump.name);
        println!(
            "  {} samples per revolution (dphi = {:.4} deg), written to {}",
            summary.samples,
            summary.dphi_deg,
            o.out.display()
        );
        println!(
            "  displacement {:.4} cm3/rev from the tables ({:+.2} % on the single-flank formula {:.4})",
            summary.displacement_cm3,
            (summary.displacement_cm3 / summary.displacement_single_flank_formula_cm3 - 1.0) * 100.0,
            summary.displacement_single_flank_formula_cm3
        );
        println!(
            "  pockets between driving contacts (single flank): displacement {:.4} cm3/rev ({:+.2} %), kinematic non-uniformity {:.4}",
            summary.displacement_single_flank_cm3,
            (summary.displacement_single_flank_cm3 / summary.displacement_single_flank_formula_cm3 - 1.0) * 100.0,
            summary.kinematic_flow_nonuniformity_single_flank
        );
        println!(
            "  centre distance {:.4} mm, backlash {:.3} mm, tip/root/base radius {:.4}/{:.4}/{:.4} mm (tip shortened by {:.4} mm)",
            summary.center_distance_mm,
            summary.backlash_mm,
            summary.tip_radius_mm,
            summary.root_radius_mm,
            summary.base_radius_mm,
            summary.tip_shortening_mm
        );
        println!(
            "  contact ratio {:.3} (transverse), {:.3} (overlap); helix shift {:.2} deg",
            summary.transverse_contact_ratio, summary.overlap_ratio, summary.helix_shift_deg
        );
        println!(
            "  chamber volume {:.2} .. {:.2} mm3; kinematic flow non-uniformity {:.4} (single-flank formula {:.4})",
            summary.chamber_volume_min_mm3,
            summary.chamber_volume_max_mm3,
            summary.kinematic_flow_nonuniformity,
            summary.kinematic_flow_nonuniformity_single_flank_formula
        );
        for f in &drawn {
            println!("  wrote {}", f.display());
        }
    }
    if o.json {
        for f in &drawn {
            eprintln!("wrote {}", f.display());
        }
    }
    Ok(())
}

/// The PNG files of `--plot` (written by [`plot_tables`]).
const PLOTS: [&str; 4] = [
    "volumes.png",
    "dvolume.png",
    "mesh_connections.png",
    "kinematic_flow.png",
];

fn write(path: &Path, text: &str) -> Result<(), String> {
    std::fs::write(path, text).map_err(|e| format!("cannot write `{}`: {e}", path.display()))
}

fn groove_name(pump: &PumpDefinition, j: usize) -> String {
    table_files::groove_name(pump, j)
}

fn write_csvs(
    out: &Path,
    pump: &PumpDefinition,
    t: &SurfaceTables,
    q: &[f64],
) -> Result<(), String> {
    let n = t.samples();
    let phi = |i: usize| i as f64 * t.dphi.to_degrees();
    for (gear, ch) in [(Gear::Drive, &t.drive), (Gear::Driven, &t.driven)] {
        let name = table_files::gear_name(gear);
        let mut s = table_files::chamber_columns(pump, ch.grooves.len()).join(",");
        s.push('\n');
        for i in 0..n {
            let _ = write!(
                s,
                "{:.4},{:e},{:e},{:e},{:e},{:e},{:e}",
                phi(i),
                ch.volume.values[i],
                ch.dvolume_dphi.values[i],
                ch.inlet.area.values[i],
                ch.inlet.hydraulic_diameter.values[i],
                ch.outlet.area.values[i],
                ch.outlet.hydraulic_diameter.values[i]
            );
            for g in &ch.grooves {
                let _ = write!(
                    s,
                    ",{:e},{:e}",
                    g.area.values[i], g.hydraulic_diameter.values[i]
                );
            }
            let _ = writeln!(
                s,
                ",{:e},{:e}",
                ch.tip_gap.values[i], ch.tip_sealing_length.values[i]
            );
        }
        write(&out.join(table_files::chamber_file(gear)), &s)?;

        let mut s = String::from("phi_deg");
        for on in ["on_drive", "on_driven"] {
            let _ = write!(
                s,
                ",{on}_force_x_n_per_pa,{on}_force_y_n_per_pa,{on}_moment_nm_per_pa,{on}_force_axial_n_per_pa"
            );
        }
        s.push('\n');
        for i in 0..n {
            let _ = write!(s, "{:.4}", phi(i));
            for l in [&ch.load_on_drive, &ch.load_on_driven] {
                write_load_coefficients(&mut s, l, i);
            }
            s.push('\n');
        }
        write(&out.join(format!("loads_{name}.csv")), &s)?;
    }
    let mut s = String::from(table_files::PHI_COLUMN);
    for c in &t.mesh {
        let stem = table_files::mesh_stem(c);
        let _ = write!(
            s,
            ",{},{}",
            table_files::area_column(&stem),
            table_files::hydraulic_diameter_column(&stem)
        );
    }
    s.push('\n');
    for i in 0..n {
        let _ = write!(s, "{:.4}", phi(i));
        for c in &t.mesh {
            let _ = write!(
                s,
                ",{:e},{:e}",
                c.orifice.area.values[i], c.orifice.hydraulic_diameter.values[i]
            );
        }
        s.push('\n');
    }
    write(&out.join(table_files::MESH_FILE), &s)?;
    let mut s = String::from("phi_deg");
    for port in ["inlet", "outlet"] {
        for on in ["on_drive", "on_driven"] {
            let _ = write!(
                s,
                ",{port}_{on}_force_x_n_per_pa,{port}_{on}_force_y_n_per_pa,{port}_{on}_moment_nm_per_pa,{port}_{on}_force_axial_n_per_pa"
            );
        }
    }
    s.push('\n');
    for i in 0..n {
        let _ = write!(s, "{:.4}", phi(i));
        for l in [
            &t.inlet_load_on_drive,
            &t.inlet_load_on_driven,
            &t.outlet_load_on_drive,
            &t.outlet_load_on_driven,
        ] {
            write_load_coefficients(&mut s, l, i);
        }
        s.push('\n');
    }
    write(&out.join("port_loads.csv"), &s)?;
    let mut s = String::from("phi_deg,q_kin_m3_per_rad\n");
    for (i, v) in q.iter().enumerate() {
        let _ = writeln!(s, "{:.4},{:e}", phi(i), v);
    }
    write(&out.join("kinematic_flow.csv"), &s)?;
    let l = &t.leakage;
    write(
        &out.join("leakage.csv"),
        &format!(
            "tip_land_width_m,side_slices_width_over_length,radial_width_over_length\n{:e},{:e},{:e}\n",
            l.tip_land_width, l.side_slices_width_over_length, l.radial_width_over_length
        ),
    )
}

type PlotResult = Result<(), Box<dyn std::error::Error>>;

/// A line chart of several series sampled every `h_deg` of phi, through the shared
/// [`crate::plot::line_chart`] (its colours and legend placement).
fn line_chart(
    path: &Path,
    title: &str,
    y_label: &str,
    h_deg: f64,
    series: &[(String, Vec<f64>)],
) -> PlotResult {
    let series: Vec<crate::plot::Series> = series
        .iter()
        .map(|(name, v)| crate::plot::Series {
            name: name.clone(),
            points: v
                .iter()
                .enumerate()
                .map(|(i, &y)| (i as f64 * h_deg, y))
                .collect(),
        })
        .collect();
    crate::plot::line_chart(
        path,
        title,
        "driving shaft angle phi [deg]",
        y_label,
        &series,
    )?;
    Ok(())
}

/// Draws the `--plot` figures; returns every file written.
fn plot_tables(
    out: &Path,
    pump: &PumpDefinition,
    t: &SurfaceTables,
    q: &[f64],
) -> Result<Vec<std::path::PathBuf>, Box<dyn std::error::Error>> {
    let mut written: Vec<std::path::PathBuf> = PLOTS.iter().map(|n| out.join(n)).collect();
    let h = t.dphi.to_degrees();
    let scale = |v: &[f64], s: f64| v.iter().map(|x| x * s).collect::<Vec<_>>();
    line_chart(
        &out.join(PLOTS[0]),
        "Chamber volumes (reference chambers G0, N0)",
        "volume [mm3]",
        h,
        &[
            ("G0 volume".into(), scale(&t.drive.volume.values, 1e9)),
            ("N0 volume".into(), scale(&t.driven.volume.values, 1e9)),
        ],
    )?;
    line_chart(
        &out.join(PLOTS[1]),
        "dV/dphi (reference chambers)",
        "dV/dphi [mm3/rad]",
        h,
        &[
            ("G0".into(), scale(&t.drive.dvolume_dphi.values, 1e9)),
            ("N0".into(), scale(&t.driven.dvolume_dphi.values, 1e9)),
        ],
    )?;
    for (name, ch) in [("G0", &t.drive), ("N0", &t.driven)] {
        let mut series = vec![
            (
                format!("{name} inlet port"),
                scale(&ch.inlet.area.values, 1e6),
            ),
            (
                format!("{name} outlet port"),
                scale(&ch.outlet.area.values, 1e6),
            ),
        ];
        for (j, g) in ch.grooves.iter().enumerate() {
            series.push((
                format!("{name} {}", groove_name(pump, j)),
                scale(&g.area.values, 1e6),
            ));
        }
        let path = out.join(format!("areas_{}.png", name.to_lowercase()));
        line_chart(
            &path,
            &format!("Port and groove areas of chamber {name} (thesis Figure 10)"),
            "area [mm2]",
            h,
            &series,
        )?;
        written.push(path);
    }
    let mesh: Vec<(String, Vec<f64>)> = t
        .mesh
        .iter()
        .map(|c| {
            (
                format!("G0 - N{}", c.to_index),
                scale(&c.orifice.area.values, 1e6),
            )
        })
        .collect();
    line_chart(
        &out.join(PLOTS[2]),
        "Connections across the mesh",
        "area [mm2]",
        h,
        &mesh,
    )?;
    line_chart(
        &out.join(PLOTS[3]),
        "Kinematic delivery q_kin = sum max(0, -dV/dphi)",
        "q_kin [cm3/rad]",
        h,
        &[("q_kin".into(), scale(q, 1e6))],
    )?;
    Ok(written)
}

/// Colour of chamber k of a gear: G chambers warm, N chambers cool, by identity.
fn chamber_color(gear: usize, k: usize, z: usize) -> RGBColor {
    let hue = (k as f64 / z as f64) * 0.5 + if gear == 0 { 0.0 } else { 0.5 };
    let c = HSLColor(hue, 0.75, 0.55).to_rgba();
    RGBColor(c.0, c.1, c.2)
}

/// Animated GIF of the meshing over one pitch (1 deg per frame), chambers coloured by
/// identity, gear outlines, bores, grooves, the dividing curve and the mesh links.
fn animate(
    out: &Path,
    pump: &PumpDefinition,
    lay: &chambers::Layout,
    png_frames: bool,
) -> PlotResult {
    let pair = &lay.pair;
    let z = pair.teeth;
    let pitch_deg = 360.0 / z as f64;
    let frames = (2.0 * pitch_deg).round() as usize;
    let a = MM.from_si(pair.center_distance);
    let r = MM.from_si(pair.bore_radius);
    let (w, hgt) = (
        1000u32,
        ((2.0 * r + 4.0) / (a + 2.0 * r + 4.0) * 1000.0) as u32,
    );
    let plates: Vec<gearpump::config::Plate> = pump.grooves.iter().map(|g| g.plate).collect();
    let draw_frame = |area: &DrawingArea<BitMapBackend, plotters::coord::Shift>,
                      phi_deg: f64|
     -> PlotResult {
        area.fill(&WHITE)?;
        let s = lay.snapshot(phi_deg.to_radians(), true);
        let reg = s.regions.as_ref().expect("regions requested");
        let mut chart = ChartBuilder::on(area)
            .caption(
                format!("phi = {phi_deg:.1} deg: G (left) clockwise, N counter-clockwise, outlet at top; grooves: front blue, rear green"),
                ("sans-serif", 16),
            )
            .margin(5)
            .build_cartesian_2d((-r - 2.0)..(a + r + 2.0), (-r - 2.0)..(r + 2.0))?;
        let mm = |p: &[f64; 2]| (MM.from_si(p[0]), MM.from_si(p[1]));
        for (gear, regions) in [(0, &reg.drive), (1, &reg.driven)] {
            for (k, mp) in regions.iter().enumerate() {
                let color = chamber_color(gear, k, z);
                for poly in &mp.0 {
                    let pts: Vec<(f64, f64)> = poly
                        .exterior()
                        .0
                        .iter()
                        .map(|c| (MM.from_si(c.x), MM.from_si(c.y)))
                        .collect();
                    chart.draw_series(std::iter::once(Polygon::new(pts, color.filled())))?;
                }
            }
        }
        for outline in [&reg.drive_outline, &reg.driven_outline] {
            let mut pts: Vec<(f64, f64)> = outline.iter().map(mm).collect();
            pts.push(pts[0]);
            chart.draw_series(std::iter::once(PathElement::new(
                pts,
                BLACK.stroke_width(1),
            )))?;
        }
        for c in [[0.0, 0.0], [pair.center_distance, 0.0]] {
            let mut pts: Vec<(f64, f64)> = lay.bore_polygon(c).iter().map(mm).collect();
            pts.push(pts[0]);
            chart.draw_series(std::iter::once(PathElement::new(
                pts,
                RGBColor(90, 90, 90).stroke_width(1),
            )))?;
        }
        for (g, def) in lay.grooves.iter().zip(&plates) {
            let color = match def {
                gearpump::config::Plate::Front => RGBColor(0, 0, 170),
                gearpump::config::Plate::Rear => RGBColor(0, 130, 0),
            };
            let mut pts: Vec<(f64, f64)> = g.outline().iter().map(mm).collect();
            pts.push(pts[0]);
            chart.draw_series(std::iter::once(PathElement::new(
                pts,
                color.stroke_width(1),
            )))?;
        }
        // The dividing curve where it matters: inside the lens (both bores).
        let inside = |p: &[f64; 2]| {
            p[0].hypot(p[1]) < pair.bore_radius
                && (p[0] - pair.center_distance).hypot(p[1]) < pair.bore_radius
        };
        let mut run: Vec<(f64, f64)> = Vec::new();
        for p in reg
            .curve
            .iter()
            .chain(std::iter::once(&[f64::NAN, f64::NAN]))
        {
            if inside(p) {
                run.push(mm(p));
            } else if !run.is_empty() {
                chart.draw_series(std::iter::once(PathElement::new(
                    std::mem::take(&mut run),
                    RED.stroke_width(1),
                )))?;
            }
        }
        for l in &s.links {
            chart.draw_series(std::iter::once(PathElement::new(
                vec![mm(&l.from), mm(&l.to)],
                MAGENTA.stroke_width(3),
            )))?;
        }
        // Port labels (the outlet at the top, the inlet at the bottom, between the gears)
        // and the key of the lines: without them the animation does not say which way the
        // fluid goes.
        let label = ("sans-serif", 18).into_font().color(&BLACK);
        let key = ("sans-serif", 13).into_font().color(&BLACK);
        chart.draw_series([
            Text::new("outlet", (0.5 * a - 4.0, r), label.clone()),
            Text::new("inlet", (0.5 * a - 3.0, -r + 1.5), label),
            Text::new(
                "black: tooth outlines, grey: bores, red: dividing curve, magenta: connections across the mesh",
                (-r - 1.5, -r - 0.5),
                key,
            ),
        ])?;
        Ok(())
    };
    let gif = out.join("meshing.gif");
    let root = BitMapBackend::gif(&gif, (w, hgt), 80)?.into_drawing_area();
    // Some 60 s for the reference pump: show progress (stderr, only on a terminal).
    let progress = indicatif::ProgressBar::new(frames as u64).with_message("meshing.gif");
    progress.set_style(
        indicatif::ProgressStyle::with_template("{msg} frame {pos}/{len} {bar:30} {eta}")
            .expect("a valid template"),
    );
    for f in 0..frames {
        progress.inc(1);
        let phi_deg = f as f64 * 2.0 * pitch_deg / frames as f64;
        draw_frame(&root, phi_deg)?;
        root.present()?;
    }
    progress.finish_and_clear();
    if png_frames {
        for f in [0usize, frames / 4, frames / 2, 3 * frames / 4] {
            let phi_deg = f as f64 * 2.0 * pitch_deg / frames as f64;
            let path = out.join(format!("meshing_frame_{f:03}.png"));
            let root = BitMapBackend::new(&path, (w, hgt)).into_drawing_area();
            draw_frame(&root, phi_deg)?;
            root.present()?;
        }
    }
    Ok(())
}

/// One CSV row segment of a load-coefficient table at sample i: force x, y, moment, axial.
fn write_load_coefficients(s: &mut String, l: &LoadCoefficients, i: usize) {
    let _ = write!(
        s,
        ",{:e},{:e},{:e},{:e}",
        l.force_x.values[i], l.force_y.values[i], l.moment.values[i], l.force_axial.values[i]
    );
}
