//! The surface tables of a pump kept on disk between processes (`crate::cache`).
//!
//! Building the tables of the reference pump (1440 samples of the chamber decomposition
//! and its polygon clipping) is about a third of a whole `gearpump simulate` process and
//! the start of every FMU instance; they depend only on the pump definition, the drawings it
//! reads and the table step. [`surface_tables`] reads them back when a process has built
//! them before on this machine. The key hashes the definition (serialised with every
//! default filled in), the bytes of every DXF drawing it reads, the table step, the source
//! of the geometry and configuration modules and `Cargo.lock` (the polygon library's
//! version), so any change of an input or of the code that computes the tables misses the
//! cache. The JSON round trip is exact (`serde_json` with `float_roundtrip`): cached and
//! freshly built tables are equal bit for bit (`tests/geometry_cache.rs`).

use super::{build_tables, SurfaceTables};
use crate::cache;
use crate::config::PumpDefinition;
use crate::error::GeometryError;

/// The code the tables come from: any edit of it changes the key.
const SOURCES: &[&str] = &[
    include_str!("build.rs"),
    include_str!("chambers/bore.rs"),
    include_str!("chambers/edges.rs"),
    include_str!("chambers/grooves.rs"),
    include_str!("chambers/layout.rs"),
    include_str!("chambers/mesh.rs"),
    include_str!("chambers/mod.rs"),
    include_str!("chambers/sectors.rs"),
    include_str!("dxf_input/contour.rs"),
    include_str!("dxf_input/curves.rs"),
    include_str!("dxf_input/groove.rs"),
    include_str!("dxf_input/mod.rs"),
    include_str!("dxf_input/profile.rs"),
    include_str!("dxf_input/sheet.rs"),
    include_str!("gear.rs"),
    include_str!("kinematics.rs"),
    include_str!("mod.rs"),
    include_str!("pair.rs"),
    include_str!("poly.rs"),
    include_str!("tables.rs"),
    include_str!("../config/mod.rs"),
    include_str!("../config/sections.rs"),
    include_str!("../config/si.rs"),
    include_str!("../config/units.rs"),
    include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.lock")),
];
/// File-name prefix of the entries.
const PREFIX: &str = "surface-tables-";
/// Entries kept: the pumps in recent use (a tolerance study of many geometries would
/// otherwise fill the disk at about 2 MB a pump).
const KEEP: usize = 16;

/// File name of the tables of `pump` at table step `dphi` \[rad\]; None when a drawing the
/// definition reads cannot be read (the build then reports it).
pub fn file_name(pump: &PumpDefinition, dphi: f64) -> Option<String> {
    let definition = serde_json::to_vec(pump).ok()?;
    let mut drawings = Vec::new();
    let mut pump = pump.clone();
    for path in pump.drawings_mut() {
        drawings.push(std::fs::read(path.as_str()).ok()?);
    }
    let mut parts: Vec<&[u8]> = SOURCES.iter().map(|s| s.as_bytes()).collect();
    let step = dphi.to_bits().to_le_bytes();
    parts.push(&definition);
    parts.push(&step);
    parts.extend(drawings.iter().map(Vec::as_slice));
    Some(format!("{PREFIX}{:016x}.json", cache::key(&parts)))
}

/// The surface tables of `pump` at `dphi` \[rad\]: from the cache, or built by
/// [`build_tables`] and stored.
pub fn surface_tables(pump: &PumpDefinition, dphi: f64) -> Result<SurfaceTables, GeometryError> {
    let name = file_name(pump, dphi);
    if let Some(tables) = name
        .as_deref()
        .and_then(cache::read)
        .and_then(|bytes| serde_json::from_slice::<SurfaceTables>(&bytes).ok())
    {
        return Ok(tables);
    }
    let tables = build_tables(pump, dphi)?;
    if let (Some(name), Ok(json)) = (name, serde_json::to_vec(&tables)) {
        cache::store(&name, &json, PREFIX, KEEP);
    }
    Ok(tables)
}
