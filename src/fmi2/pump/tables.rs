//! The surface tables of the GearPump FMU: built by a [`TableBuilder`] and shared by the
//! instances of a process.
#![forbid(unsafe_code)]

use super::build::Settings;
use super::PumpFmu;
use crate::fmi2::FmiError;
use crate::model::{GeometryError, PumpDefinition, SurfaceTables};
use std::sync::{Arc, Mutex};

/// Builds the surface tables of a pump at a table step \[rad\].
pub type TableBuilder = fn(&PumpDefinition, f64) -> Result<SurfaceTables, GeometryError>;

/// The Surface Tool (`geometry::build_tables`), through the on-disk cache of
/// `geometry::table_cache`.
pub fn surface_tables(pump: &PumpDefinition, dphi: f64) -> Result<SurfaceTables, GeometryError> {
    crate::model::surface_tables(pump, dphi)
}

/// Surface tables shared by the instances of a process (a master with several pumps of the
/// same geometry builds them once): the last few, keyed by builder, geometry and table step.
static TABLES: Mutex<Vec<(String, Arc<SurfaceTables>)>> = Mutex::new(Vec::new());
const TABLES_KEPT: usize = 4;

/// Drop the process's shared surface tables (called when the library is unloaded).
pub fn release_shared_tables() {
    if let Ok(mut cache) = TABLES.try_lock() {
        drop(std::mem::take(&mut *cache));
    }
}

fn cached_tables(key: &str) -> Option<Arc<SurfaceTables>> {
    let cache = TABLES.lock().unwrap_or_else(|e| e.into_inner());
    cache.iter().find(|(k, _)| k == key).map(|(_, t)| t.clone())
}

fn store_tables(key: String, tables: Arc<SurfaceTables>) {
    let mut cache = TABLES.lock().unwrap_or_else(|e| e.into_inner());
    cache.retain(|(k, _)| *k != key);
    cache.push((key, tables));
    if cache.len() > TABLES_KEPT {
        cache.remove(0);
    }
}

impl PumpFmu {
    pub(super) fn tables_for(&mut self, s: &Settings) -> Result<Arc<SurfaceTables>, FmiError> {
        // Fluid and orifice law do not enter the geometry.
        let mut geometry = s.pump.clone();
        geometry.fluid = Default::default();
        geometry.orifice = Default::default();
        let key = format!(
            "{:p}\n{}\n{:e}",
            self.table_builder as *const (),
            geometry.to_toml_string(),
            s.parameters.table_step
        );
        if let Some(t) = cached_tables(&key) {
            return Ok(t);
        }
        let start = std::time::Instant::now();
        let tables = Arc::new(
            (self.table_builder)(&s.pump, s.parameters.table_step).map_err(FmiError::Tables)?,
        );
        self.events.push(format!(
            "surface tables built: {} samples per revolution, displacement {:.4} cm3/rev, in {:.0} ms",
            tables.samples(),
            tables.displacement_m3 * 1e6,
            start.elapsed().as_secs_f64() * 1e3
        ));
        store_tables(key, tables.clone());
        Ok(tables)
    }
}
