//! The geometric stage (thesis V.1, Eq. 92-93): the exhaustive search over the Table 7
//! grid for the minimum of TF1 + TF2, its report, and its design verified by simulation.

use super::{pump_name, write_file, OptimizeArgs};
use gearpump::config::Plate;
use gearpump::optimize::{
    exhaustive_search, groove_evaluations, Design, MeshWindow, ObjectiveWeights, ParameterSpace,
    PlateObjectives,
};
use gearpump::PumpDefinition;
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use std::path::PathBuf;

#[derive(Serialize)]
pub(super) struct GrooveReport {
    gear: &'static str,
    /// null when the connection does not close (open) inside the window.
    phi_grv_deg: f64,
    pub tf1_deg: f64,
    pub tf2_mm2: f64,
    chamber_area_mm2: f64,
}

#[derive(Serialize)]
pub(super) struct PlateReport {
    width_module: f64,
    height_module: f64,
    delivery_distance_module: f64,
    suction_distance_module: f64,
    pub delivery: Vec<GrooveReport>,
    pub suction: Vec<GrooveReport>,
}

#[derive(Serialize)]
pub(super) struct DesignReport {
    objective: f64,
    pub front: PlateReport,
    pub rear: PlateReport,
}

#[derive(Serialize)]
pub(super) struct Report {
    pump: String,
    stage: &'static str,
    phi_dc_min_deg: [f64; 2],
    weights: [f64; 2],
    max_overlap_deg: f64,
    groove_evaluations: usize,
    designs: f64,
    search_seconds: f64,
    reference: DesignReport,
    optimized: DesignReport,
}

pub(super) fn plate_report(
    d: &gearpump::optimize::PlateDesign,
    o: &PlateObjectives,
) -> PlateReport {
    let grooves = |g: &[gearpump::optimize::GrooveObjectives; 2]| {
        g.iter()
            .zip(["G", "N"])
            .map(|(x, gear)| GrooveReport {
                gear,
                phi_grv_deg: x.phi_grv.to_degrees(),
                tf1_deg: x.tf1.to_degrees(),
                tf2_mm2: x.tf2 * 1e6,
                chamber_area_mm2: x.area_scale * 1e6,
            })
            .collect()
    };
    PlateReport {
        width_module: d.width,
        height_module: d.height,
        delivery_distance_module: d.delivery_distance,
        suction_distance_module: d.suction_distance,
        delivery: grooves(&o.delivery),
        suction: grooves(&o.suction),
    }
}

pub(super) fn design_report(
    w: &MeshWindow,
    d: &Design,
    weights: &ObjectiveWeights,
) -> DesignReport {
    let f = w.plate(Plate::Front, &d.front);
    let r = w.plate(Plate::Rear, &d.rear);
    DesignReport {
        objective: f.total(weights, w.angle_scale) + r.total(weights, w.angle_scale),
        front: plate_report(&d.front, &f),
        rear: plate_report(&d.rear, &r),
    }
}

/// The exhaustive search; the design and its report.
pub(super) fn geometric_stage(
    args: &OptimizeArgs,
    window: &MeshWindow,
    space: &ParameterSpace,
    weights: &ObjectiveWeights,
    reference: &Design,
) -> Result<(Design, Report), String> {
    let bar = ProgressBar::new(groove_evaluations(space) as u64);
    bar.set_style(
        ProgressStyle::with_template("grooves {pos}/{len} {bar:30} {eta}")
            .expect("a valid template"),
    );
    let t = std::time::Instant::now();
    let result = exhaustive_search(
        window,
        space,
        weights,
        args.max_overlap_deg.to_radians(),
        &|n| bar.inc(n as u64),
    )
    .map_err(|e| e.to_string())?;
    let seconds = t.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let report = Report {
        pump: pump_name(args),
        stage: "geometric",
        phi_dc_min_deg: [0, 1].map(|g| window.chambers[g].phi_min.to_degrees()),
        weights: [weights.tf1, weights.tf2],
        max_overlap_deg: args.max_overlap_deg,
        groove_evaluations: result.groove_evaluations,
        designs: result.designs as f64,
        search_seconds: seconds,
        reference: design_report(window, reference, weights),
        optimized: design_report(window, &result.design, weights),
    };
    println!(
        "geometric stage: searched {:.3e} designs ({} groove evaluations) in {seconds:.2} s",
        report.designs, report.groove_evaluations
    );
    print_designs(&[("reference", reference), ("geometric", &result.design)]);
    println!(
        "objective (TF1/pitch + TF2/A, weighted): reference {:.4}, geometric optimum {:.4}",
        report.reference.objective, report.optimized.objective
    );
    Ok((result.design, report))
}

pub(super) fn print_designs(designs: &[(&str, &Design)]) {
    println!(
        "{:<10} {:>9} {:>9} {:>9} {:>9} {:>10}",
        "design", "plate", "W", "h", "d1", "d2"
    );
    for (name, d) in designs {
        for (plate, p) in [("front", &d.front), ("rear", &d.rear)] {
            println!(
                "{name:<10} {plate:>9} {:>9.3} {:>9.3} {:>9.3} {:>10.3}",
                p.width, p.height, p.delivery_distance, p.suction_distance
            );
        }
    }
}

/// `pump` with `design`'s grooves, checked by the geometry, as DIR/optimized_pump.toml.
pub(super) fn write_pump(
    args: &OptimizeArgs,
    pump: &PumpDefinition,
    design: &Design,
) -> Result<PathBuf, String> {
    let optimized = design.apply(pump);
    gearpump::geometry::layout(&optimized).map_err(|e| e.to_string())?;
    let path = args.out.join("optimized_pump.toml");
    write_file(&path, optimized.to_toml_string().as_bytes())?;
    Ok(path)
}

pub(super) fn write_geometric(
    args: &OptimizeArgs,
    pump: &PumpDefinition,
    design: &Design,
    report: &Report,
) -> Result<(), String> {
    let toml_path = write_pump(args, pump, design)?;
    let json_path = args.out.join("report.json");
    let json = serde_json::to_string_pretty(report).map_err(|e| e.to_string())?;
    write_file(&json_path, json.as_bytes())?;
    println!("wrote {}", toml_path.display());
    println!("wrote {}", json_path.display());
    Ok(())
}
