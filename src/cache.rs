//! The on-disk cache of work that depends only on its inputs and is done once per machine
//! (the journal-bearing table of an L/D, the surface tables of a pump): later processes
//! read it back instead of recomputing it.
//!
//! Entries are files named by their user after a key that hashes every input (and the
//! source of the code that computes them), so a changed input or a changed program never
//! finds a stale entry. Any failure to read or write the cache falls back to computing: the
//! cache only ever saves time. Writes are atomic (a temporary file renamed into place), so
//! processes running side by side see a whole entry or none.

use std::path::{Path, PathBuf};

/// Environment variable naming the cache folder (overrides the XDG location).
pub const CACHE_DIR_VARIABLE: &str = "GEARPUMP_CACHE_DIR";

/// The cache folder: `$GEARPUMP_CACHE_DIR`, else `$XDG_CACHE_HOME/gearpump`, else
/// `$HOME/.cache/gearpump`; None when none of them is set.
pub fn cache_dir() -> Option<PathBuf> {
    let var = |k: &str| {
        std::env::var_os(k)
            .filter(|v| !v.is_empty())
            .map(PathBuf::from)
    };
    var(CACHE_DIR_VARIABLE)
        .or_else(|| var("XDG_CACHE_HOME").map(|d| d.join("gearpump")))
        .or_else(|| var("HOME").map(|d| d.join(".cache").join("gearpump")))
}

/// 64-bit FNV-1a over the parts, each followed by its length (so that moving bytes from
/// one part to the next changes the key); stable across Rust releases, unlike std's hasher.
pub fn key(parts: &[&[u8]]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |b: u8| {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    };
    for part in parts {
        part.iter().copied().for_each(&mut eat);
        (part.len() as u64)
            .to_le_bytes()
            .into_iter()
            .for_each(&mut eat);
    }
    h
}

/// The bytes of entry `name`, if the cache has it.
pub fn read(name: &str) -> Option<Vec<u8>> {
    std::fs::read(cache_dir()?.join(name)).ok()
}

/// Store entry `name`; then keep only the `keep` newest entries whose names start with
/// `prefix` (a family of entries that could otherwise grow without bound, e.g. the tables
/// of every pump of a tolerance study). Errors are ignored (see the module docs).
pub fn store(name: &str, bytes: &[u8], prefix: &str, keep: usize) {
    let Some(dir) = cache_dir() else {
        return;
    };
    if std::fs::create_dir_all(&dir).is_err() {
        return;
    }
    let path = dir.join(name);
    let tmp = dir.join(format!("{name}.tmp{}", std::process::id()));
    if std::fs::write(&tmp, bytes).is_err() || std::fs::rename(&tmp, &path).is_err() {
        let _ = std::fs::remove_file(&tmp);
        return;
    }
    evict(&dir, prefix, keep);
}

fn evict(dir: &Path, prefix: &str, keep: usize) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut family: Vec<(std::time::SystemTime, PathBuf)> = entries
        .flatten()
        .filter(|e| {
            let name = e.file_name();
            let name = name.to_string_lossy();
            name.starts_with(prefix) && !name.contains(".tmp")
        })
        .filter_map(|e| Some((e.metadata().ok()?.modified().ok()?, e.path())))
        .collect();
    if family.len() <= keep {
        return;
    }
    family.sort();
    for (_, path) in &family[..family.len() - keep] {
        let _ = std::fs::remove_file(path);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_key_depends_on_every_part_and_on_where_parts_end() {
        assert_eq!(key(&[b"ab", b"c"]), key(&[b"ab", b"c"]));
        assert_ne!(key(&[b"ab", b"c"]), key(&[b"a", b"bc"]));
        assert_ne!(key(&[b"ab", b"c"]), key(&[b"ab", b"d"]));
    }

    #[test]
    fn eviction_keeps_the_newest_of_a_family_only() {
        let tmp = tempfile::Builder::new()
            .prefix("gearpump-cache-evict-")
            .tempdir()
            .unwrap();
        let dir = tmp.path().to_path_buf();
        for i in 0..5 {
            std::fs::write(dir.join(format!("fam-{i}")), b"x").unwrap();
            // Distinct modification times, oldest first.
            let t = std::time::SystemTime::UNIX_EPOCH + std::time::Duration::from_secs(1000 + i);
            let f = std::fs::File::options()
                .write(true)
                .open(dir.join(format!("fam-{i}")))
                .unwrap();
            f.set_modified(t).unwrap();
        }
        std::fs::write(dir.join("other-0"), b"x").unwrap();
        evict(&dir, "fam-", 2);
        let mut left: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        left.sort();
        assert_eq!(left, ["fam-3", "fam-4", "other-0"]);
    }
}
