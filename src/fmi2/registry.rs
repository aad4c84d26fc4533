//! The models this shared library serves, chosen in fmi2Instantiate by the GUID. Each
//! model's GUID is computed from the description it would generate, so the binary accepts
//! exactly the modelDescription.xml packaged with it:
//!
//! * DeliveryLine: its table depends on nothing (every parameter is an FMI parameter), so
//!   its GUID is a constant of the build and its FMU carries no resources.
//! * GearPump: its table depends on the packaged pump definition (`resources/pump.toml`,
//!   which sizes the chamber arrays), so the GUID is computed from that file.
#![forbid(unsafe_code)]

use super::line::LineFmu;
use super::pump::PumpFmu;
pub use super::resource_uri::resource_dir;
use super::{FmiError, FmuModel};
use crate::config::PumpDefinition;
use std::path::Path;

/// Name of the packaged pump definition in the FMU's `resources/`.
pub const PUMP_RESOURCE: &str = "pump.toml";

/// Name of the packaged source table (the `source` and `mean` fidelity levels).
pub const SOURCE_RESOURCE: &str = "source.json";

/// Build the model whose GUID is `guid` from the resources in `resources` (None: the
/// importer passed no fmuResourceLocation, which only DeliveryLine can do without).
pub fn instantiate(guid: &str, resources: Option<&Path>) -> Result<Box<dyn FmuModel>, FmiError> {
    let line = crate::variables::line_model_info();
    if line.guid == guid {
        return Ok(Box::new(LineFmu::new(line)));
    }
    let Some(resources) = resources else {
        return Err(FmiError::NoResources {
            guid: guid.to_string(),
            line_guid: line.guid,
        });
    };
    let pump_file = resources.join(PUMP_RESOURCE);
    if pump_file.is_file() {
        let pump = PumpDefinition::from_file(&pump_file)?;
        let info = crate::variables::pump_model_info(&pump);
        if info.guid == guid {
            let source = resources.join(SOURCE_RESOURCE);
            let source = source.is_file().then_some(source);
            return Ok(Box::new(
                PumpFmu::new(pump, info).with_source_resource(source),
            ));
        }
        return Err(FmiError::GuidMismatch {
            guid: guid.to_string(),
            file: pump_file,
            actual: info.guid,
        });
    }
    Err(FmiError::NoModel {
        guid: guid.to_string(),
        line_guid: line.guid,
        pump_file,
    })
}
