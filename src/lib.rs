//! # gearpump
//!
//! Lumped-parameter simulation of external gear pumps (spur or helical involute gears),
//! resolved at the level of each tooth-space volume, after the EgeMATor MP+ approach
//! (the EgeMATor MP+ doctoral thesis on external gear pumps; "Eq. N", "Table N" and
//! "Figure N" in comments refer to its numbering).
//!
//! The crate is layered so that the physics never sees FMI:
//!
//! * [`config`]: the pump definition file (TOML), validated with messages that name the
//!   key, the value and the allowed range.
//! * [`viscosity`]: the oil standards' formulas (ISO 3448 grades, ASTM D341, ASTM D2270),
//!   which `config` checks a pump file with and `fluid` builds on.
//! * [`geometry`]: the Surface Tool: involute gears, meshing, chambers and the surface
//!   tables sampled in shaft angle.
//! * [`fluid`], [`hydraulics`], [`solver`]: the control-volume network and its stiff
//!   integration.
//! * [`mechanics`]: pressure forces, torque, journal bearings.
//! * [`line`](mod@line): a 1D delivery line (method of characteristics).
//! * [`model`]: `PumpModel`, the FMI-agnostic seam driven by both the CLI and the FFI.
//! * [`source`]: the pump as a Norton source (ISO 10767-1): identification from the model,
//!   the `source.json` table and the evaluator of the FMU's fast fidelity levels.
//! * `fmi2`: the FMI 2.0 Co-Simulation layer (the exported C functions in `fmi2::ffi`),
//!   generic over the model and the standard's function tokens.
//! * `fmi3`: FMI 3.0 Co-Simulation on the same layer and models (the FMI 3 view of the
//!   variable catalogue, arrays, the exported C functions in `fmi3::ffi`).
//! * `fmu` (features `package`, `importer`): the modelDescription.xml writer, the `.fmu`
//!   packaging and the importer that runs packaged FMUs; not part of the FMU's library.
//!
//! The oracles the tests assert, the reference pump and the unit convention are stated in
//! `docs/design.md` of the repository; the README's "Layout" section says where each
//! concept lives.

// Safe code everywhere: the exceptions are the C boundaries `fmi2::ffi` and `fmi3::ffi`,
// which allow unsafe code for themselves, and the two calls into the AVX2 and FMA copy of
// `source::harmonics`, made only after the features were detected at run time.
#![deny(unsafe_code)]

pub mod cache;
pub mod config;
pub mod error;
pub mod geometry;
pub mod line;
pub mod mechanics;

pub use config::PumpDefinition;
pub use error::{ConfigError, GeometryError};
pub mod fluid;
pub mod fmi2;
pub mod fmi3;
#[cfg(feature = "package")]
pub mod fmu;
pub mod hydraulics;
pub mod model;
pub mod optimize;
pub mod rig;
pub mod solver;
pub mod source;
pub mod variables;
pub mod viscosity;
