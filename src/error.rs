//! Error enums of the crate. Errors are values: user input never panics.
//!
//! Each error says what was wrong with which field or at which time, so that the CLI and
//! the FMI logger can print it as it is.

use thiserror::Error;

/// An invalid pump definition: a key that cannot be read, is missing, or is out of range.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ConfigError {
    /// The file could not be read from disk.
    #[error("cannot read pump file `{path}`: {reason}")]
    Io { path: String, reason: String },
    /// TOML syntax error, unknown key, missing key or wrong type, as reported by the parser.
    #[error("pump file{location}: {message}")]
    Parse { location: String, message: String },
    /// A value outside its allowed range; `location` names the file and line where the
    /// value was read from one (" `pump.toml` (line 3)"), empty otherwise.
    #[error("pump file{location}: `{field}` = {value} is out of range: {allowed}")]
    OutOfRange {
        location: String,
        field: String,
        value: String,
        allowed: String,
    },
}

/// A geometry the Surface Tool refuses to build (interference, pointed teeth, ...).
#[derive(Debug, Error, Clone, PartialEq)]
pub enum GeometryError {
    /// The pump definition itself was invalid.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// A geometric impossibility, with the quantity that shows it.
    #[error("impossible geometry: {0}")]
    Impossible(String),
    /// A CAD drawing (DXF) that cannot be read or does not describe what its key asks for:
    /// the message names the file, the layer, the entity handle and the coordinates.
    #[error("drawing {0}")]
    Drawing(String),
}
