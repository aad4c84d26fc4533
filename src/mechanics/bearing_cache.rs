//! The journal-bearing table kept on disk between processes (`crate::cache`).
//!
//! A [`BearingTable`] is dimensionless per L/D: 48 Reynolds solutions that take 0.5-0.8 s
//! to compute, a quarter of a whole `gearpump simulate` process and the same again in
//! every FMU instance. It is computed once per L/D and machine, stored as JSON, and every
//! later process reads it back (a few milliseconds) and checks it as a fresh build is
//! checked ([`BearingTable::from_films`]). The key hashes the L/D, the grid of the solve and
//! the source text of `bearing/`, so a change of the Reynolds solver, its grid or the
//! table layout is never answered from a table of the old code.

use super::bearing::{BearingError, BearingTable, FilmSolution, ReynoldsGrid};
use crate::cache;

/// The solver's source: any edit of it changes the key.
const SOLVER_SOURCES: &[&str] = &[
    include_str!("bearing/interpolation.rs"),
    include_str!("bearing/mod.rs"),
    include_str!("bearing/reynolds.rs"),
    include_str!("bearing/table.rs"),
];
/// File-name prefix of the entries.
const PREFIX: &str = "bearing-table-";
/// Entries kept (one per L/D in use).
const KEEP: usize = 16;

/// File name of the table of `l_over_d` on `grid`.
pub fn file_name(l_over_d: f64, grid: &ReynoldsGrid) -> String {
    let grid_text = format!("{grid:?}");
    let mut parts: Vec<&[u8]> = SOLVER_SOURCES.iter().map(|s| s.as_bytes()).collect();
    let step = l_over_d.to_bits().to_le_bytes();
    parts.push(grid_text.as_bytes());
    parts.push(&step);
    let key = cache::key(&parts);
    format!("{PREFIX}{key:016x}.json")
}

/// The table of `l_over_d` on the default grid, from the cache or built (and stored).
pub fn load_or_build(l_over_d: f64) -> Result<BearingTable, BearingError> {
    let grid = ReynoldsGrid::default();
    let name = file_name(l_over_d, &grid);
    if let Some(table) = cache::read(&name)
        .and_then(|bytes| serde_json::from_slice::<Vec<FilmSolution>>(&bytes).ok())
        .and_then(|films| BearingTable::from_films(l_over_d, &grid, films).ok())
    {
        return Ok(table);
    }
    let table = BearingTable::build_with(l_over_d, &grid)?;
    if let Ok(json) = serde_json::to_vec(table.nodes()) {
        cache::store(&name, &json, PREFIX, KEEP);
    }
    Ok(table)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_table_read_back_from_its_nodes_is_the_table() {
        let grid = ReynoldsGrid {
            n_theta: 48,
            n_axial: 6,
            tolerance: 1e-7,
            ..ReynoldsGrid::default()
        };
        let built = BearingTable::build_with(1.0, &grid).unwrap();
        let json = serde_json::to_vec(built.nodes()).unwrap();
        let films: Vec<FilmSolution> = serde_json::from_slice(&json).unwrap();
        let read = BearingTable::from_films(1.0, &grid, films).unwrap();
        assert_eq!(read, built);
        // Nodes of another L/D are refused rather than used.
        let films: Vec<FilmSolution> = serde_json::from_slice(&json).unwrap();
        assert!(BearingTable::from_films(0.5, &grid, films).is_err());
    }

    #[test]
    fn the_key_changes_with_the_grid_and_the_l_over_d() {
        let g = ReynoldsGrid::default();
        let finer = ReynoldsGrid { n_theta: 360, ..g };
        assert_ne!(file_name(1.0, &g), file_name(1.0, &finer));
        assert_ne!(file_name(1.0, &g), file_name(0.5, &g));
        assert_eq!(file_name(1.0, &g), file_name(1.0, &g));
    }
}
