//! The names of the CSV files of the surface tables and of their columns, in one place:
//! `gearpump tables` writes the files under these names, and `network.json` names the
//! columns each control volume and connection reads.
#![forbid(unsafe_code)]

use super::{Gear, MeshConnection};
use crate::config::PumpDefinition;

/// Shaft angle of a row [deg].
pub const PHI_COLUMN: &str = "phi_deg";
/// Chamber volume [m3].
pub const VOLUME_COLUMN: &str = "volume_m3";
/// dV/dphi [m3/rad].
pub const DVOLUME_COLUMN: &str = "dvolume_dphi_m3_per_rad";
/// Local tip gap [m].
pub const TIP_GAP_COLUMN: &str = "tip_gap_m";
/// Covered length of the tip land [m].
pub const TIP_SEALING_LENGTH_COLUMN: &str = "tip_sealing_length_m";
/// Column stems of a chamber's openings to the ports.
pub const INLET_STEM: &str = "inlet";
pub const OUTLET_STEM: &str = "outlet";
/// The areas and hydraulic diameters of the passages across the mesh.
pub const MESH_FILE: &str = "mesh_connections.csv";

/// A gear as the file and column names spell it.
pub fn gear_name(gear: Gear) -> &'static str {
    match gear {
        Gear::Drive => "drive",
        Gear::Driven => "driven",
    }
}

/// The chamber tables of `gear`'s tooth space 0.
pub fn chamber_file(gear: Gear) -> String {
    format!("chamber_{}.csv", gear_name(gear))
}

/// Name of groove j (its layer in a drawing, and the stem of its table columns).
pub fn groove_name(pump: &PumpDefinition, j: usize) -> String {
    let g = &pump.grooves[j];
    format!("groove{j}_{:?}_{:?}", g.plate, g.port).to_lowercase()
}

/// Column stem of a passage across the mesh: from tooth space 0 of one gear to tooth
/// space `to_index` of the other.
pub fn mesh_stem(mesh: &MeshConnection) -> String {
    format!(
        "{}0_{}{}",
        gear_name(mesh.from),
        gear_name(mesh.to),
        mesh.to_index
    )
}

/// The area column of an orifice of column stem `stem` [m2].
pub fn area_column(stem: &str) -> String {
    format!("{stem}_area_m2")
}

/// The hydraulic-diameter column of an orifice of column stem `stem` [m].
pub fn hydraulic_diameter_column(stem: &str) -> String {
    format!("{stem}_hydraulic_diameter_m")
}

/// The columns of a chamber file, in order, for a chamber with `grooves` grooves.
pub fn chamber_columns(pump: &PumpDefinition, grooves: usize) -> Vec<String> {
    let mut columns = vec![
        PHI_COLUMN.to_string(),
        VOLUME_COLUMN.to_string(),
        DVOLUME_COLUMN.to_string(),
    ];
    let stems = [INLET_STEM.to_string(), OUTLET_STEM.to_string()]
        .into_iter()
        .chain((0..grooves).map(|j| groove_name(pump, j)));
    for stem in stems {
        columns.push(area_column(&stem));
        columns.push(hydraulic_diameter_column(&stem));
    }
    columns.push(TIP_GAP_COLUMN.to_string());
    columns.push(TIP_SEALING_LENGTH_COLUMN.to_string());
    columns
}
