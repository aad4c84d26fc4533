//! The surface tables read back from the on-disk cache are the tables built, bit for bit,
//! and a changed definition or table step misses the cache.

use gearpump::geometry::{build_tables, surface_tables, table_cache};
use gearpump::PumpDefinition;

#[test]
fn cached_tables_are_the_built_tables_and_a_changed_key_misses() {
    let tmp = tempfile::Builder::new()
        .prefix("gearpump-table-cache-")
        .tempdir()
        .unwrap();
    let dir = tmp.path().to_path_buf();
    std::env::set_var(gearpump::cache::CACHE_DIR_VARIABLE, &dir);
    let pump = PumpDefinition::reference();
    let dphi = 1.0f64.to_radians();
    let built = build_tables(&pump, dphi).unwrap();
    let first = surface_tables(&pump, dphi).unwrap(); // builds and stores
    let name = table_cache::file_name(&pump, dphi).unwrap();
    assert!(dir.join(&name).is_file(), "no entry {name} written");
    let second = surface_tables(&pump, dphi).unwrap(); // reads back
    assert_eq!(first, built);
    assert_eq!(second, built);
    // Another table step, another gap: other keys.
    assert_ne!(
        table_cache::file_name(&pump, 0.5f64.to_radians()).unwrap(),
        name
    );
    let mut wider = pump.clone();
    wider.housing.tip_gap_um += 1.0;
    assert_ne!(table_cache::file_name(&wider, dphi).unwrap(), name);
    // A corrupt entry is rebuilt, not used.
    std::fs::write(dir.join(&name), b"{not json").unwrap();
    assert_eq!(surface_tables(&pump, dphi).unwrap(), built);
}
