//! The PNG plots of the simulation stage (thesis Figures 38-41): chamber pressures, flow
//! ripple and the grooves on the plates.

use super::OptimizeArgs;
use crate::plot::Series;
use gearpump::config::units::{BAR, L_PER_MIN, MM};
use gearpump::config::{Plate, PortSide};
use gearpump::optimize::{Design, MeshWindow, PointMetrics};
use gearpump::PumpDefinition;
use std::path::PathBuf;

/// Figure 41: pressure of a G and an N chamber about the mesh, reference vs optimized.
pub(super) fn plot_pressures(
    args: &OptimizeArgs,
    window: &MeshWindow,
    reference: &PointMetrics,
    optimized: &PointMetrics,
) -> Result<Vec<PathBuf>, String> {
    let mut out = Vec::new();
    for (g, gear) in [(0, "G"), (1, "N")] {
        let centre = window.chambers[g].phi_min.to_degrees();
        let series = |name: &str, m: &PointMetrics| {
            let points = m
                .angle
                .iter()
                .zip(&m.pressure[g])
                .map(|(a, p)| {
                    // angle relative to the chamber's minimum volume, in (-180, 180]
                    let d = (a.to_degrees() - centre + 540.0).rem_euclid(360.0) - 180.0;
                    (d, BAR.from_si(*p))
                })
                .filter(|(d, _)| d.abs() <= 45.0)
                .collect::<Vec<_>>();
            let mut points = points;
            points.sort_by(|a, b| a.0.total_cmp(&b.0));
            Series {
                name: name.to_string(),
                points,
            }
        };
        let path = args
            .out
            .join(format!("chamber_pressure_{}.png", gear.to_lowercase()));
        crate::plot::line_chart(
            &path,
            &format!(
                "Chamber {gear}0 about the mesh, {}:{} (thesis Fig. 41)",
                reference.point.speed_rpm, reference.point.p_out_bar
            ),
            "shaft angle from the chamber's minimum volume [deg]",
            "chamber pressure [bar]",
            &[
                series("reference grooves", reference),
                series("optimized grooves", optimized),
            ],
        )?;
        out.push(path);
    }
    Ok(out)
}

/// Figure 40: delivery-flow ripple over one tooth pitch, both designs.
pub(super) fn plot_ripple(
    args: &OptimizeArgs,
    pump: &PumpDefinition,
    reference: &PointMetrics,
    optimized: &PointMetrics,
) -> Result<PathBuf, String> {
    let pitch = 360.0 / pump.gears.teeth as f64;
    let series = |name: &str, m: &PointMetrics| {
        // the last whole pitch of the revolution
        let end = m.angle.last().map_or(0.0, |a| a.to_degrees());
        Series {
            name: name.to_string(),
            points: m
                .angle
                .iter()
                .zip(&m.delivery_flow)
                .map(|(a, q)| (a.to_degrees() - (end - pitch), L_PER_MIN.from_si(*q)))
                .filter(|(a, _)| *a >= 0.0)
                .collect(),
        }
    };
    let path = args.out.join("flow_ripple.png");
    crate::plot::line_chart(
        &path,
        &format!(
            "Delivery flow over one pitch, {}:{} (thesis Fig. 40)",
            reference.point.speed_rpm, reference.point.p_out_bar
        ),
        "shaft angle within the pitch [deg]",
        "delivery flow [L/min]",
        &[
            series("reference grooves", reference),
            series("optimized grooves", optimized),
        ],
    )?;
    Ok(path)
}

/// Figures 38-39: front and rear plates, both groove designs over the gear outlines at G's
/// minimum chamber volume (the rear plate sees the section at phi + Delta, the helix).
pub(super) fn plot_plates(
    args: &OptimizeArgs,
    pump: &PumpDefinition,
    window: &MeshWindow,
    reference: &Design,
    optimized: &Design,
) -> Result<PathBuf, String> {
    use gearpump::geometry::chambers::groove_rectangle;
    use gearpump::geometry::Gear;
    use plotters::prelude::*;
    let lay = gearpump::geometry::layout(pump).map_err(|e| e.to_string())?;
    let pair = &lay.pair;
    let tables = gearpump::geometry::surface_tables(pump, 0.25f64.to_radians())
        .map_err(|e| e.to_string())?;
    let delta = tables.summary.helix_shift_rad;
    let phi = window.chambers[0].phi_min;
    let (a, m) = (
        MM.from_si(pair.center_distance),
        MM.from_si(pair.normal_module),
    );
    let path = &args.out.join("grooves.png");
    let err = |e: &dyn std::fmt::Display| format!("cannot draw {}: {e}", path.display());
    let root = BitMapBackend::new(path, (1400, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let panels = root.split_evenly((1, 2));
    for (panel, (plate, section)) in panels
        .iter()
        .zip([(Plate::Front, phi), (Plate::Rear, phi + delta)])
    {
        let (half_x, half_y) = (0.5 * a, 6.5 * m);
        let mut chart = ChartBuilder::on(panel)
            .caption(
                format!(
                    "{plate:?} plate at phi = {:.2} deg (thesis Figs. 38-39): reference grey, \
                     optimized red",
                    phi.to_degrees()
                ),
                ("sans-serif", 16),
            )
            .margin(8)
            .x_label_area_size(30)
            .y_label_area_size(40)
            .build_cartesian_2d((0.5 * a - half_x)..(0.5 * a + half_x), -half_y..half_y)
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc("x [mm] (line of centres)")
            .y_desc("y [mm] (outlet up)")
            .draw()
            .map_err(|e| err(&e))?;
        for gear in [Gear::Drive, Gear::Driven] {
            let mut pts: Vec<(f64, f64)> = pair
                .placed_outline(gear, section, 0.0)
                .iter()
                .map(|p| (MM.from_si(p[0]), MM.from_si(p[1])))
                .collect();
            pts.push(pts[0]);
            chart
                .draw_series(std::iter::once(PathElement::new(
                    pts,
                    BLACK.stroke_width(1),
                )))
                .map_err(|e| err(&e))?;
        }
        for (design, colour, width) in [
            (reference, RGBColor(130, 130, 130), 2),
            (optimized, RGBColor(214, 39, 40), 2),
        ] {
            for port in [PortSide::Outlet, PortSide::Inlet] {
                let r = groove_rectangle(
                    pair.center_distance,
                    pair.normal_module,
                    design.plate(plate).rectangle(port),
                    port,
                );
                let [x0, x1, y0, y1] = r.map(|v| MM.from_si(v));
                let pts = vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)];
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        pts,
                        colour.stroke_width(width),
                    )))
                    .map_err(|e| err(&e))?;
            }
        }
    }
    root.present().map_err(|e| err(&e))?;
    drop(root);
    Ok(path.clone())
}
