//! FMI 2.0 Co-Simulation layer, generic over the model (in the manner of
//! modelica/Reference-FMUs): [`FmuModel`] is what a model provides (its variable table,
//! get/set by value reference, initialisation, a communication step, state snapshots);
//! [`Instance`] is the FMI instance around it: the state machine with one mask of allowed
//! states per function, the checks of value references against the table (causality and
//! variability decide who may set what when), status accumulation and logging.
//!
//! Only [`ffi`] is unsafe: it holds the 34 `#[no_mangle] extern "C"` functions, each wrapped
//! in one `ffi_boundary!` that rejects null pointers and catches panics (fmi2Fatal).
//!
//! Documented behaviour (README "FMU"):
//! * A refused call (wrong state, unknown value reference, a value a variable may not take
//!   now, an invalid argument) returns fmi2Error, logs why, and has no effect: the instance
//!   stays in its state. A failure that leaves the model unusable (exit from initialisation
//!   that cannot build the model, a state that cannot be restored) moves it to the Error
//!   state, from which only get, fmi2SetFMUstate, fmi2Reset and fmi2FreeInstance are allowed.
//! * A step the solver cannot complete returns fmi2Discard: the instance goes to StepFailed,
//!   `fmi2LastSuccessfulTime` is the last time the solver reached; the master may restore a
//!   state (fmi2SetFMUstate) or terminate.
//! * A panic anywhere is caught: fmi2Fatal, logged, and every later call but
//!   fmi2FreeInstance returns fmi2Fatal.
//! * Messages of status Warning, Discard, Error and Fatal are always sent to the logger
//!   (categories logStatus*); `loggingOn` / fmi2SetDebugLogging switch logEvents.
#![deny(unsafe_code)]

pub(crate) mod c_boundary;
mod error;
pub mod ffi;
mod fmu_state;
pub(crate) mod free_instance;
mod instance;
pub mod line;
#[cfg(test)]
pub(crate) mod mock;
mod model;
pub mod pump;
pub mod pump_source;
pub mod registry;
mod resource_uri;
mod snapshot;
pub(crate) mod state_handles;
mod state_machine;
mod status;
#[cfg(test)]
mod tests;
mod variable_access;

pub use error::FmiError;
pub use fmu_state::STATE_FORMAT_VERSION;
pub use instance::{FmuState, Instance, Logger};
pub(crate) use model::start_real;
pub use model::{FmuModel, StepOutcome};
pub use state_machine::{mask, Function, State};
pub use status::Status;
