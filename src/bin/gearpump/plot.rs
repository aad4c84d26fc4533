//! Line charts as PNG (plotters), shared by the subcommands.

use plotters::prelude::*;
use std::path::Path;

/// One named series of (x, y) points.
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !lo.is_finite() || !hi.is_finite() {
        return (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(hi.abs().max(1e-12) * 1e-6);
    (lo - pad, hi + pad)
}

/// Line colours, in series order: strong, distinct on white (the "tab10" colours without
/// orange, olive and cyan; plotters' Palette99 gives the third series a pale yellow that is
/// hard to see).
const COLOURS: [RGBColor; 7] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(0, 0, 0),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
];

/// Where the legend goes: of the corners and edge middles, the one whose legend-sized box
/// (30 % of the width, 5 % of the height per series plus 5 %) holds the fewest points of
/// the series (ties in the order below): any fixed place covers a curve of some plot
/// (mesh_connections).
fn legend_position(series: &[Series], x: (f64, f64), y: (f64, f64)) -> SeriesLabelPosition {
    use SeriesLabelPosition::*;
    let h = 0.05 * series.len() as f64 + 0.05;
    let (left, centre, right) = ((0.0, 0.3), (0.35, 0.65), (0.7, 1.0));
    let (top, middle, bottom) = ((1.0 - h, 1.0), (0.5 - h / 2.0, 0.5 + h / 2.0), (0.0, h));
    let places = [
        (UpperRight, right, top),
        (UpperLeft, left, top),
        (UpperMiddle, centre, top),
        (LowerRight, right, bottom),
        (LowerLeft, left, bottom),
        (LowerMiddle, centre, bottom),
        (MiddleRight, right, middle),
        (MiddleLeft, left, middle),
    ];
    let frac = |v: f64, (lo, hi): (f64, f64)| (v - lo) / (hi - lo);
    let inside = |v: f64, (lo, hi): (f64, f64)| v >= lo && v <= hi;
    let count = |bx: (f64, f64), by: (f64, f64)| {
        series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(|p| inside(frac(p.0, x), bx) && inside(frac(p.1, y), by))
            .count()
    };
    places
        .into_iter()
        .min_by_key(|&(_, bx, by)| count(bx, by))
        .map(|p| p.0)
        .unwrap_or(UpperRight)
}

/// Draw `series` into a PNG at `path` (800 x 500).
pub fn line_chart(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<(), String> {
    let root = BitMapBackend::new(path, (900, 540)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let (x0, x1) = range(series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
    let (y0, y1) = range(series.iter().flat_map(|s| s.points.iter().map(|p| p.1)));
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(80)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .draw()
        .map_err(|e| e.to_string())?;
    for (i, s) in series.iter().enumerate() {
        let color = COLOURS[i % COLOURS.len()].to_rgba();
        chart
            .draw_series(LineSeries::new(
                s.points.iter().copied(),
                color.stroke_width(2),
            ))
            .map_err(|e| e.to_string())?
            .label(s.name.as_str())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
            });
    }
    if series.len() > 1 {
        chart
            .configure_series_labels()
            .position(legend_position(series, (x0, x1), (y0, y1)))
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| e.to_string())?;
    }
    root.present().map_err(|e| e.to_string())?;
    Ok(())
}
