//! The errors of the FMI layer and its model adapters. Each is logged by
//! [`super::Instance::refuse`] as `function: message`, so the message names the FMI variable
//! (or the argument, or the part of a serialized state), the value and what is allowed, in
//! plain words (README "Behaviour at the FMI interface"). The physics' own errors
//! ([`ConfigError`], [`ModelError`], [`LineError`], [`GeometryError`]) pass through with their
//! messages.
#![forbid(unsafe_code)]

use crate::error::{ConfigError, GeometryError};
use crate::line::LineError;
use crate::model::ModelError;
use std::path::PathBuf;
use thiserror::Error;

#[derive(Debug, Error)]
pub enum FmiError {
    /// An input (or wave variable) outside what its setter allows; `value` as given.
    #[error("{what} `{name}` = {value} is refused: allowed is {allowed}")]
    Refused {
        what: &'static str,
        name: &'static str,
        value: f64,
        allowed: String,
    },
    /// A parameter outside its range: `value` is the value as the message shows it (with
    /// its unit where it has one).
    #[error("parameter `{name}` = {value} is refused: allowed range is {range}")]
    OutOfRange {
        name: &'static str,
        value: String,
        range: &'static str,
    },
    /// A parameter whose value makes the definition or the model parameters invalid:
    /// `value` with its unit, `reason` the check that failed.
    #[error("parameter `{name}` = {value} is refused: {reason}")]
    Parameter {
        name: &'static str,
        value: String,
        reason: Box<FmiError>,
    },
    /// A limit between parameters, found when leaving initialisation.
    #[error("parameter `{name}` is refused: {reason}")]
    ParameterLimit {
        name: &'static str,
        reason: LineError,
    },
    /// A value reference the model has no variable of type `ty` for.
    #[error("no {ty} variable with value reference {vr}")]
    Unknown { ty: &'static str, vr: u32 },
    /// A value reference that is not an output of type `ty` of the catalogue.
    #[error("no {ty} output with value reference {vr}")]
    NoOutput { ty: &'static str, vr: u32 },
    /// A value reference that is not of the kind `kind` ("a Real parameter", "an output").
    #[error("value reference {vr} is not {kind}")]
    NotA { vr: u32, kind: &'static str },

    /// `pumpFile`: a text too long to be a path (`head`: its first characters).
    #[error(
        "pumpFile = \"{head}...\" ({bytes} bytes) is refused: a file path has at most 4096 bytes"
    )]
    PathTooLong { head: String, bytes: usize },
    /// `pumpFile`: the file cannot be read as a pump definition.
    #[error("{0}")]
    Source(crate::source::SourceError),
    #[error("pumpFile: {0}")]
    PumpFile(ConfigError),
    /// `pumpFile`: a pump of another tooth count than the chamber arrays are sized for.
    #[error("pumpFile `{file}` defines z = {teeth} teeth; this FMU's chamber arrays are sized for z = {expected} (package that pump with `gearpump fmu --pump FILE` instead)")]
    PumpFileTeeth {
        file: String,
        teeth: u32,
        expected: u32,
    },
    /// `pumpFile`: a definition the parameters already set do not fit.
    #[error("pumpFile `{file}`: {reason}")]
    PumpFileSettings { file: String, reason: Box<FmiError> },

    /// `fmuResourceLocation` that is not a local file URI (`supported`: what is).
    #[error("fmuResourceLocation `{location}`: only {supported} are supported")]
    ResourceUri {
        location: String,
        supported: &'static str,
    },
    /// A percent escape (`%xx`) that is not two hex digits.
    #[error("bad percent escape in `{0}`")]
    PercentEscape(String),
    /// A location whose decoded bytes are not UTF-8.
    #[error("`{0}` is not UTF-8 once decoded")]
    NotUtf8(String),
    /// fmi2Instantiate without resources for a GUID that is not DeliveryLine's.
    #[error("fmuResourceLocation is NULL: fmuGUID {guid} is not DeliveryLine's ({line_guid}), and GearPump needs its resources (the pump definition)")]
    NoResources { guid: String, line_guid: String },
    /// The GUID of the packaged pump differs from the one the importer gives.
    #[error("fmuGUID {guid} does not match this FMU: the pump packaged in {} gives {actual}", file.display())]
    GuidMismatch {
        guid: String,
        file: PathBuf,
        actual: String,
    },
    /// No model of the library has the GUID.
    #[error("no model of this library matches fmuGUID {guid}: it is not DeliveryLine's ({line_guid}) and {} is not found (is fmuResourceLocation the FMU's resources directory?)", pump_file.display())]
    NoModel {
        guid: String,
        line_guid: String,
        pump_file: PathBuf,
    },
    /// An argument of fmi2Instantiate the FMU cannot take (the message says which and why).
    #[error("{0}")]
    Argument(String),

    /// An FMU state handed to a model that did not make it.
    #[error("the FMU state was not made by this model")]
    ForeignState,
    /// Bytes that are not a framed serialized state (no GPST header).
    #[error("the {len} bytes are not a serialized state of this FMU (no GPST header)")]
    NotFramed { len: usize },
    /// A framed state of another format version.
    #[error(
        "serialized state of format version {version}; this FMU reads version {}",
        super::STATE_FORMAT_VERSION
    )]
    FormatVersion { version: u32 },
    /// A frame whose length field differs from the bytes that follow.
    #[error("serialized state announces {announced} bytes of data but {actual} follow (truncated or padded)")]
    Truncated { announced: u64, actual: usize },
    /// A frame whose checksum differs from its data's.
    #[error("serialized state is corrupted: CRC-32 {actual:08x} of its data, {stored:08x} stored")]
    Corrupted { actual: u32, stored: u32 },
    /// An adapter's header that cannot be read (`model`: whose header was expected).
    #[error("not a serialized state of {model} (bad header)")]
    BadHeader { model: &'static str },
    /// An adapter's header whose JSON cannot be read.
    #[error("not a serialized state of {model} (bad header): {}", crate::config::readable(&.json.to_string()))]
    HeaderJson {
        model: &'static str,
        json: serde_json::Error,
    },
    /// A serialized state of another FMU (by GUID).
    #[error("the serialized state belongs to the FMU {}, not to this one ({ours})", crate::config::clip_text(.theirs))]
    OtherFmu { theirs: String, ours: String },
    /// The layer of a state cannot be written as JSON.
    #[error(transparent)]
    Encode(serde_json::Error),
    /// A deserialized state that fails a plausibility check.
    #[error("implausible serialized state: {0}")]
    Implausible(Box<FmiError>),
    /// A field of a deserialized state (not an FMI variable) out of its range or
    /// inconsistent with another: the message names the fields, their values and what is
    /// allowed.
    #[error("{0}")]
    Invalid(String),
    /// A saved line state that the line cannot take back.
    #[error("serialized state: {0}")]
    LineState(LineError),

    /// A step or a get before the model was built (`what`: "model", "line").
    #[error("the {0} was not built")]
    NotBuilt(&'static str),
    /// The geometry stage failed to build the surface tables.
    #[error("cannot build the surface tables: {0}")]
    Tables(GeometryError),
    /// The micromotion loop at initialisation failed.
    #[error("micromotion loop at the initial inputs: {0}")]
    Micromotion(ModelError),
    /// The line's prediction for the transmission-line coupling is not a positive impedance.
    #[error("the line's predicted impedance over tlm.horizon = {horizon} s is {z} Pa.s/m3 (must be > 0)")]
    Impedance { horizon: f64, z: f64 },

    #[error(transparent)]
    Config(#[from] ConfigError),
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error(transparent)]
    Line(#[from] LineError),
    #[error(transparent)]
    Geometry(#[from] GeometryError),
}
