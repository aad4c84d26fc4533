//! The C masters of tests/c_master/: built with the system's C compiler and run under
//! valgrind (scripts/setup.sh installs both).

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::Command;

/// A program on PATH.
pub fn tool(name: &str) -> PathBuf {
    let found = std::env::var_os("PATH")
        .into_iter()
        .flat_map(|p| std::env::split_paths(&p).collect::<Vec<_>>())
        .map(|d| d.join(name))
        .find(|p| p.is_file());
    found.unwrap_or_else(|| panic!("`{name}` not found on PATH: bash scripts/setup.sh installs it"))
}

/// Compile tests/c_master/`source` into `dir`/`exe` (warnings are errors).
pub fn build(dir: &Path, source: &str, exe: &str) -> PathBuf {
    let exe = dir.join(exe);
    let source = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/c_master")
        .join(source);
    let status = Command::new(tool("cc"))
        .args(["-O1", "-g", "-Wall", "-Werror", "-o"])
        .arg(&exe)
        .arg(&source)
        .arg("-ldl")
        .status()
        .unwrap();
    assert!(status.success(), "cc failed on {}", source.display());
    exe
}

/// Run `exe` with `args` under valgrind, where an invalid access, an uninitialised read or
/// a definite leak fails the run; its output is printed, its success asserted, its
/// standard output and standard error returned.
pub fn run_under_valgrind<S: AsRef<OsStr>>(
    exe: &Path,
    args: impl IntoIterator<Item = S>,
) -> (String, String) {
    let output = Command::new(tool("valgrind"))
        .args([
            "--error-exitcode=1",
            "--leak-check=full",
            "--errors-for-leak-kinds=definite",
            "--quiet",
        ])
        .arg(exe)
        .args(args)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    eprintln!("{stdout}{stderr}");
    assert!(
        output.status.success(),
        "valgrind or the master failed: {stderr}"
    );
    (stdout, stderr)
}
