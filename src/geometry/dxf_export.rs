//! The pump in use drawn as a DXF file (`gearpump tables --dxf DIR`), so that a user can
//! open it in a CAD program, edit it and read it back ([`super::dxf_input`]).
//!
//! `pump.dxf`, in millimetres ($INSUNITS = 4), plate frame (origin at the driving gear's
//! centre, x towards the driven gear, y towards the outlet), at shaft angle phi = 0:
//! * layer `gear_drive`: G's outline (closed LWPOLYLINE, the polygon the tables are built
//!   on) and a POINT at its centre; `gear_driven`: N's, likewise;
//! * layer `housing_bore`: the two bore arcs of radius r_a + tip gap, cusp to cusp;
//! * one layer per groove, named as the groove's table columns (`groove0_front_outlet`, ...):
//!   its outline as a closed LWPOLYLINE.
//!
//! `pump_dxf.toml` next to it is the same pump reading its profile and grooves from
//! `pump.dxf` (`gears.profile_dxf` on layer `gear_drive`, `grooves[].dxf` on each groove's
//! layer): `gearpump tables --pump DIR/pump_dxf.toml` rebuilds the same tables.

use super::chambers::Layout;
use super::poly::P2;
use crate::config::PumpDefinition;
use dxf::entities::{Arc, Entity, EntityType, LwPolyline, ModelPoint};
use dxf::enums::{AcadVersion, Units};
use dxf::tables::Layer;
use dxf::LwPolylineVertex;
use dxf::{Drawing, Point};
use std::path::{Path, PathBuf};

/// Layer of the driving gear's outline.
pub const LAYER_DRIVE: &str = "gear_drive";
/// Layer of the driven gear's outline.
pub const LAYER_DRIVEN: &str = "gear_driven";
/// Layer of the housing bore.
pub const LAYER_BORE: &str = "housing_bore";
/// File names written into the directory.
pub const DRAWING_FILE: &str = "pump.dxf";
pub const PUMP_FILE: &str = "pump_dxf.toml";

/// Name of groove j: its layer, as it stems its table columns.
pub use super::table_files::groove_name;

fn add(d: &mut Drawing, layer: &str, e: EntityType) {
    let mut e = Entity::new(e);
    e.common.layer = layer.to_string();
    d.add_entity(e);
}

fn closed_polyline(pts: &[P2]) -> EntityType {
    let mut p = LwPolyline::default();
    p.set_is_closed(true);
    p.vertices = pts
        .iter()
        .map(|q| LwPolylineVertex {
            x: q[0] * 1e3,
            y: q[1] * 1e3,
            ..Default::default()
        })
        .collect();
    EntityType::LwPolyline(p)
}

/// Write `dir/pump.dxf` and `dir/pump_dxf.toml` for the pump and its layout; returns the
/// paths written.
pub fn write_drawing(
    pump: &PumpDefinition,
    layout: &Layout,
    dir: &Path,
) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create `{}`: {e}", dir.display()))?;
    let pair = &layout.pair;
    let mut d = Drawing::new();
    d.header.version = AcadVersion::R2013;
    d.header.default_drawing_units = Units::Millimeters;
    let groove_layers: Vec<String> = (0..pump.grooves.len())
        .map(|j| groove_name(pump, j))
        .collect();
    for name in [LAYER_DRIVE, LAYER_DRIVEN, LAYER_BORE]
        .into_iter()
        .chain(groove_layers.iter().map(|s| s.as_str()))
    {
        d.add_layer(Layer {
            name: name.to_string(),
            ..Default::default()
        });
    }
    let a = pair.center_distance;
    for (layer, gear, centre) in [
        (LAYER_DRIVE, super::Gear::Drive, 0.0),
        (LAYER_DRIVEN, super::Gear::Driven, a),
    ] {
        add(
            &mut d,
            layer,
            closed_polyline(&pair.placed_outline(gear, 0.0, 0.0)),
        );
        add(
            &mut d,
            layer,
            EntityType::ModelPoint(ModelPoint::new(Point::new(centre * 1e3, 0.0, 0.0))),
        );
    }
    // bores: each circle outside the other one, from cusp to cusp (counter-clockwise)
    let r = pair.bore_radius * 1e3;
    let cusp = (0.5 * a / pair.bore_radius).acos().to_degrees();
    add(
        &mut d,
        LAYER_BORE,
        EntityType::Arc(Arc::new(Point::new(0.0, 0.0, 0.0), r, cusp, 360.0 - cusp)),
    );
    add(
        &mut d,
        LAYER_BORE,
        EntityType::Arc(Arc::new(
            Point::new(a * 1e3, 0.0, 0.0),
            r,
            180.0 + cusp,
            180.0 - cusp,
        )),
    );
    for (g, layer) in layout.grooves.iter().zip(&groove_layers) {
        add(&mut d, layer, closed_polyline(&g.outline()));
    }
    let drawing = dir.join(DRAWING_FILE);
    d.save_file(&drawing)
        .map_err(|e| format!("cannot write `{}`: {e}", drawing.display()))?;

    let mut again = pump.clone();
    again.name = format!("{} (drawn: {DRAWING_FILE})", pump.name);
    again.gears.profile_dxf = Some(DRAWING_FILE.into());
    again.gears.profile_layer = Some(LAYER_DRIVE.into());
    again.gears.profile_unit = None;
    for (g, layer) in again.grooves.iter_mut().zip(&groove_layers) {
        g.width_module = None;
        g.height_module = None;
        g.distance_module = None;
        g.dxf = Some(DRAWING_FILE.into());
        g.layer = Some(layer.clone());
        g.unit = None;
    }
    let toml = dir.join(PUMP_FILE);
    std::fs::write(&toml, again.to_toml_string())
        .map_err(|e| format!("cannot write `{}`: {e}", toml.display()))?;
    Ok(vec![drawing, toml])
}
