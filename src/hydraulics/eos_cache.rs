//! The inverse equation of state kept between uses: in memory for the process (one table
//! per density law, shared by every network) and on disk between processes
//! (`crate::cache`).
//!
//! A [`PressureTable`] holds ~98 000 nodes, each an exact Newton inversion of the density
//! law (`fluid.rs`), and checks the interpolant on every interval: 0.2 s of CPU, measured
//! as a quarter of a whole `gearpump simulate` process to periodic steady state, and the
//! same again in every process that loads GearPump.fmu. It depends only on the density
//! law's parameters, so it is computed once per fluid and machine and read back later
//! (1.5 MB, a few milliseconds). The key hashes those parameters, the table's grid (a
//! fluid's own, or another's scaled: `eos_thermal`) and the source text of
//! `eos.rs` and `fluid.rs`, so a change of the law or of the table's layout is never
//! answered from a table of the old code; a table read back is spot-checked against the
//! density law ([`PressureTable::from_content`]) and rebuilt if anything disagrees.
//!
//! Format: little-endian, the magic `GPEOS2\0\0`, then per segment the node count n (u64),
//! 2n f64 (p and dp/dc dc of each node, c = ln rho below the knee and rho above) and n - 1 bytes (1 where the interpolant answers).

use super::eos::{density_law_key, Grid, PressureTable, TableContent};
use crate::cache;
use crate::fluid::Fluid;
use std::sync::{Arc, Mutex};

/// The tables of the process, keyed by the density law's parameters and the grid (see
/// [`PressureTable::shared`]).
static SHARED: Mutex<Vec<([u64; 12], Arc<PressureTable>)>> = Mutex::new(Vec::new());

/// Drop the process's shared tables (the FMU library calls it when it is unloaded, so that
/// a master that loads and unloads it does not leak them).
pub fn release_shared_tables() {
    if let Ok(mut cache) = SHARED.try_lock() {
        drop(std::mem::take(&mut *cache));
    }
}

impl PressureTable {
    /// The table of `fluid`, built on first use and shared by every network of the process
    /// with the same density law (building it takes some 0.2 s; later processes read it from
    /// the disk cache).
    pub fn shared(fluid: &Fluid) -> Arc<Self> {
        Self::shared_on_grid(fluid, Grid::of(fluid))
    }

    /// [`PressureTable::shared`] on `grid` (another table's, see [`Grid::scaled`]).
    pub(crate) fn shared_on_grid(fluid: &Fluid, grid: Grid) -> Arc<Self> {
        let key = cache_key(fluid, &grid);
        let mut cache = SHARED.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, t)) = cache.iter().find(|(k, _)| *k == key) {
            return t.clone();
        }
        let table = Arc::new(load_or_build(fluid, grid));
        // A handful of fluids per process at most (a warm-up adds one per 10 K of its
        // span); keep the newest few.
        if cache.len() >= 16 {
            cache.remove(0);
        }
        cache.push((key, table.clone()));
        table
    }
}

/// The code that computes the table: any edit of it changes the key.
const SOURCES: [&str; 2] = [include_str!("eos.rs"), include_str!("../fluid.rs")];
const PREFIX: &str = "eos-table-";
/// Entries kept (one per fluid in use).
const KEEP: usize = 16;
/// Version 2: the liquid-air segment uniform in rho (version 1: in ln rho).
const MAGIC: &[u8; 8] = b"GPEOS2\0\0";

/// What a table depends on: its fluid's density law and its grid, as bits.
fn cache_key(fluid: &Fluid, grid: &Grid) -> [u64; 12] {
    let mut key = [0; 12];
    key[..8].copy_from_slice(&density_law_key(fluid));
    key[8..].copy_from_slice(&grid.key());
    key
}

fn file_name(fluid: &Fluid, grid: &Grid) -> String {
    let law: Vec<u8> = cache_key(fluid, grid)
        .iter()
        .flat_map(|b| b.to_le_bytes())
        .collect();
    let key = cache::key(&[SOURCES[0].as_bytes(), SOURCES[1].as_bytes(), &law]);
    format!("{PREFIX}{key:016x}.bin")
}

/// The table of `fluid` on `grid`, from the cache or built (and stored).
pub(crate) fn load_or_build(fluid: &Fluid, grid: Grid) -> PressureTable {
    let name = file_name(fluid, &grid);
    if let Some(table) = cache::read(&name)
        .and_then(|bytes| decode(&bytes))
        .and_then(|content| PressureTable::from_content(fluid, grid, content))
    {
        return table;
    }
    let table = PressureTable::on_grid(fluid, grid);
    cache::store(&name, &encode(&table.content()), PREFIX, KEEP);
    table
}

fn encode(content: &TableContent) -> Vec<u8> {
    let mut out = MAGIC.to_vec();
    for (nodes, flags) in content {
        out.extend((nodes.len() as u64).to_le_bytes());
        for v in nodes.iter().flatten() {
            out.extend(v.to_le_bytes());
        }
        out.extend(flags.iter().map(|&a| u8::from(a)));
    }
    out
}

fn decode(bytes: &[u8]) -> Option<TableContent> {
    let mut rest = bytes.strip_prefix(MAGIC.as_slice())?;
    let mut take = |n: usize| -> Option<&[u8]> {
        let (head, tail) = (rest.get(..n)?, rest.get(n..)?);
        rest = tail;
        Some(head)
    };
    let mut segment = || -> Option<(Vec<[f64; 2]>, Vec<bool>)> {
        let n = usize::try_from(u64::from_le_bytes(take(8)?.try_into().ok()?)).ok()?;
        if n < 2 {
            return None;
        }
        let raw = take(n.checked_mul(16)?)?;
        let value = |b: &[u8]| f64::from_le_bytes(b.try_into().unwrap());
        let nodes = raw
            .chunks_exact(16)
            .map(|c| [value(&c[..8]), value(&c[8..])])
            .collect();
        let flags = take(n - 1)?.iter().map(|&b| b == 1).collect();
        Some((nodes, flags))
    };
    let content = [segment()?, segment()?];
    rest.is_empty().then_some(content)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config;

    fn fluid(air: f64) -> Fluid {
        Fluid::from_config(&config::Fluid {
            air_volume_fraction: air,
            ..Default::default()
        })
    }

    #[test]
    fn a_table_read_back_from_its_bytes_is_the_table() {
        let fluid = fluid(0.01);
        let built = PressureTable::new(&fluid);
        let bytes = encode(&built.content());
        let grid = Grid::of(&fluid);
        let read = PressureTable::from_content(&fluid, grid, decode(&bytes).unwrap()).unwrap();
        assert_eq!(read.content(), built.content());
        for rho in [700.0, 840.0, 851.0, 880.0, 950.0] {
            let (a, b) = (
                read.pressure_at_density(&fluid, rho),
                built.pressure_at_density(&fluid, rho),
            );
            assert_eq!((a.0, a.1.rho, a.1.drho_dp), (b.0, b.1.rho, b.1.drho_dp));
        }
        // A file of the version-1 layout (uniform in ln rho throughout) is refused.
        let mut old = bytes.clone();
        old[..8].copy_from_slice(b"GPEOS1\0\0");
        assert!(decode(&old).is_none());
        // Truncated or trailing bytes are refused.
        assert!(decode(&bytes[..bytes.len() - 1]).is_none());
        let mut longer = bytes.clone();
        longer.push(0);
        assert!(decode(&longer).is_none());
    }

    #[test]
    fn a_table_of_another_fluid_or_a_corrupted_node_is_refused() {
        let (fluid, other) = (fluid(0.01), fluid(0.02));
        let grid = Grid::of(&fluid);
        let content = PressureTable::new(&fluid).content();
        assert!(PressureTable::from_content(&other, grid, content.clone()).is_none());
        // The same nodes on another grid (the density law's values at other densities).
        let shifted = grid.scaled(1.0 + 1e-6);
        assert!(PressureTable::from_content(&fluid, shifted, content.clone()).is_none());
        let mut corrupted = content;
        corrupted[1].0[2048][0] *= 1.0 + 1e-12;
        assert!(PressureTable::from_content(&fluid, grid, corrupted).is_none());
        assert_ne!(file_name(&fluid, &grid), file_name(&other, &grid));
        assert_ne!(file_name(&fluid, &grid), file_name(&fluid, &shifted));
    }
}
