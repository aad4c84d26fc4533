//! The `.fmu` side of the crate, outside the FMU's shared library: the modelDescription.xml
//! writers ([`description`] for FMI 2.0, [`description3`] for FMI 3.0, quick-xml), the packaging ([`package`], zip) and the importer
//! that runs a packaged FMU through the FMI interface ([`run`], the `fmi` crate).
//!
//! Features: `package` (the description and the packaging) and `importer` (the runs, with
//! `package`); the command-line program (`cli`, default) needs both. The FMU's shared
//! library needs neither: `cargo build --release --lib --no-default-features` builds it
//! with the model and the FMI layer only.
#![forbid(unsafe_code)]

pub mod description;
pub mod description3;
pub mod package;
#[cfg(feature = "importer")]
pub mod run;

pub use description::{
    line_model_description, model_description_xml, pump_model_description, COMMITTED_DESCRIPTION,
    COMMITTED_LINE_DESCRIPTION,
};
pub use description3::{
    line_model_description3, model_description3_xml, pump_model_description3,
    COMMITTED_DESCRIPTION3, COMMITTED_LINE_DESCRIPTION3,
};
pub use package::{
    default_library, package_line_fmu, package_line_fmu_as, package_pump_fmu, package_pump_fmu_as,
    package_pump_fmu_with_source, package_pump_fmu_with_source_as, FmiVersion, FmuError,
};
#[cfg(feature = "importer")]
pub use run::{
    run_coupled, run_coupled_with, run_fmu, CoupledResult, CoupledSettings, Coupling, EndValues,
    RunError, RunSettings, RunSummary,
};
