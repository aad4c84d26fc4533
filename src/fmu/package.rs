//! The `.fmu` packaging (zip): the description, the shared library under the model
//! identifier and the resources (the pump definition and the drawings it reads), for FMI
//! 2.0 (`GearPump.fmu`) or FMI 3.0 (`GearPump-fmi3.fmu`): the same shared library exports
//! both standards' functions.
#![forbid(unsafe_code)]

use super::description::model_description_xml;
use super::description3::model_description3_xml;
use crate::config::PumpDefinition;
use crate::fmi2::registry::{PUMP_RESOURCE, SOURCE_RESOURCE};
use crate::variables::{line_model_info, pump_model_info, ModelInfo};
use std::io::Write;
use std::path::{Path, PathBuf};
use thiserror::Error;

#[derive(Debug, Error)]
pub enum FmuError {
    #[error("cannot read the FMU shared library `{path}`: {reason} (build it with `cargo build --release`, or name it with --library)")]
    Library { path: String, reason: String },
    #[error("cannot write `{path}`: {reason}")]
    Write { path: String, reason: String },
    #[error("cannot read the drawing `{path}` named by `{key}` to package it: {reason}")]
    Drawing {
        path: String,
        key: String,
        reason: String,
    },
}

/// The FMI standard an archive is packaged for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmiVersion {
    Fmi2,
    Fmi3,
}

impl FmiVersion {
    fn description(self, info: &ModelInfo) -> String {
        match self {
            FmiVersion::Fmi2 => model_description_xml(info),
            FmiVersion::Fmi3 => model_description3_xml(info),
        }
    }

    /// The platform folder of the binary (FMI 2.0 section 2.3, FMI 3.0 section 2.5.1.1).
    fn binary_dir(self) -> &'static str {
        match self {
            FmiVersion::Fmi2 => "binaries/linux64",
            FmiVersion::Fmi3 => "binaries/x86_64-linux",
        }
    }

    /// The archive's file name: the FMI 3 archive sits next to the FMI 2 one.
    pub fn archive_name(self, model_identifier: &str) -> String {
        match self {
            FmiVersion::Fmi2 => format!("{model_identifier}.fmu"),
            FmiVersion::Fmi3 => format!("{model_identifier}-fmi3.fmu"),
        }
    }
}

/// Build `out_dir/GearPump.fmu` (FMI 2.0) from the pump definition and the cdylib
/// `library`. Returns the path of the archive.
pub fn package_pump_fmu(
    pump: &PumpDefinition,
    library: &Path,
    out_dir: &Path,
) -> Result<PathBuf, FmuError> {
    package_pump_fmu_as(FmiVersion::Fmi2, pump, library, out_dir)
}

/// Build `out_dir/GearPump.fmu` or `out_dir/GearPump-fmi3.fmu` for the standard `version`.
pub fn package_pump_fmu_as(
    version: FmiVersion,
    pump: &PumpDefinition,
    library: &Path,
    out_dir: &Path,
) -> Result<PathBuf, FmuError> {
    package_pump_fmu_with_source_as(version, pump, library, out_dir, None)
}

/// [`package_pump_fmu`], with a source table as `resources/source.json` (the `source` and
/// `mean` fidelity levels) when one is given.
pub fn package_pump_fmu_with_source(
    pump: &PumpDefinition,
    library: &Path,
    out_dir: &Path,
    source: Option<&crate::source::SourceTable>,
) -> Result<PathBuf, FmuError> {
    package_pump_fmu_with_source_as(FmiVersion::Fmi2, pump, library, out_dir, source)
}

/// [`package_pump_fmu_as`] with the source table of [`package_pump_fmu_with_source`].
pub fn package_pump_fmu_with_source_as(
    version: FmiVersion,
    pump: &PumpDefinition,
    library: &Path,
    out_dir: &Path,
    source: Option<&crate::source::SourceTable>,
) -> Result<PathBuf, FmuError> {
    // The CAD drawings the pump reads go into resources/dxf/, and the packaged pump file
    // names them relative to itself, so that the FMU is self-contained and a `pumpFile`
    // pointing at resources/pump.toml resolves them too.
    let mut packaged = pump.clone();
    let mut resources = Vec::new();
    let mut names: Vec<(String, String)> = Vec::new(); // (source path, resource name)
    for path in packaged.drawings_mut() {
        let name = match names.iter().find(|(p, _)| p == path) {
            Some((_, n)) => n.clone(),
            None => {
                let bytes = std::fs::read(path.as_str()).map_err(|e| FmuError::Drawing {
                    path: path.clone(),
                    key: "gears.profile_dxf / grooves[].dxf".into(),
                    reason: e.to_string(),
                })?;
                let base = Path::new(path.as_str())
                    .file_name()
                    .map(|f| f.to_string_lossy().into_owned())
                    .unwrap_or_else(|| "drawing.dxf".into());
                let n = format!("dxf/{}_{base}", names.len());
                resources.push((format!("resources/{n}"), bytes));
                names.push((path.clone(), n.clone()));
                n
            }
        };
        *path = name;
    }
    resources.push((
        format!("resources/{PUMP_RESOURCE}"),
        packaged.to_toml_string().into_bytes(),
    ));
    if let Some(table) = source {
        resources.push((
            format!("resources/{SOURCE_RESOURCE}"),
            serde_json::to_vec_pretty(table).expect("a source table serialises"),
        ));
    }
    package(version, &pump_model_info(pump), library, out_dir, resources)
}

/// Build `out_dir/DeliveryLine.fmu` from the same cdylib (packaged as
/// `binaries/linux64/DeliveryLine.so`; it serves both models, chosen by GUID). The line
/// needs no resources. Returns the path of the archive.
pub fn package_line_fmu(library: &Path, out_dir: &Path) -> Result<PathBuf, FmuError> {
    package_line_fmu_as(FmiVersion::Fmi2, library, out_dir)
}

/// Build `out_dir/DeliveryLine.fmu` or `out_dir/DeliveryLine-fmi3.fmu`.
pub fn package_line_fmu_as(
    version: FmiVersion,
    library: &Path,
    out_dir: &Path,
) -> Result<PathBuf, FmuError> {
    package(version, &line_model_info(), library, out_dir, Vec::new())
}

/// Write `out_dir/<modelIdentifier>.fmu` (`-fmi3.fmu` for FMI 3.0): the description, the
/// library under the model identifier, and the resources (name in the archive, bytes).
fn package(
    version: FmiVersion,
    info: &ModelInfo,
    library: &Path,
    out_dir: &Path,
    resources: Vec<(String, Vec<u8>)>,
) -> Result<PathBuf, FmuError> {
    let binary = std::fs::read(library).map_err(|e| FmuError::Library {
        path: library.display().to_string(),
        reason: e.to_string(),
    })?;
    let werr = |path: &Path| {
        let path = path.display().to_string();
        move |e: &dyn std::fmt::Display| FmuError::Write {
            path: path.clone(),
            reason: e.to_string(),
        }
    };
    std::fs::create_dir_all(out_dir).map_err(|e| werr(out_dir)(&e))?;
    let target = out_dir.join(version.archive_name(info.model_identifier));
    let err = werr(&target);
    let file = std::fs::File::create(&target).map_err(|e| err(&e))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    let mut entries: Vec<(String, Vec<u8>, u32)> = vec![
        (
            "modelDescription.xml".into(),
            version.description(info).into_bytes(),
            0o644,
        ),
        (
            format!("{}/{}.so", version.binary_dir(), info.model_identifier),
            binary,
            0o755,
        ),
    ];
    entries.extend(resources.into_iter().map(|(n, b)| (n, b, 0o644)));
    for (name, bytes, mode) in entries {
        zip.start_file(name, options.unix_permissions(mode))
            .map_err(|e| err(&e))?;
        zip.write_all(&bytes).map_err(|e| err(&e))?;
    }
    zip.finish().map_err(|e| err(&e))?;
    Ok(target)
}

/// The cdylib built with the running executable: the newest `libgearpump.so` next to it,
/// one level up (test and bench executables live in `deps/`) or in `deps/` (where cargo
/// leaves it when only the binary was asked for).
pub fn default_library() -> Option<PathBuf> {
    let exe = std::env::current_exe().ok()?;
    let dir = exe.parent()?;
    [
        dir.join("libgearpump.so"),
        dir.join("../libgearpump.so"),
        dir.join("deps/libgearpump.so"),
    ]
    .into_iter()
    .filter_map(|p| {
        let modified = std::fs::metadata(&p).ok()?.modified().ok()?;
        Some((modified, p))
    })
    .max_by_key(|(m, _)| *m)
    .map(|(_, p)| p)
}
