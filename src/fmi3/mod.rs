//! FMI 3.0 Co-Simulation of the same models, from the same library: GearPump and
//! DeliveryLine as FMI 3 FMUs (`GearPump-fmi3.fmu`, `DeliveryLine-fmi3.fmu`).
//!
//! Nothing model-specific lives here. The models are the FMI 2.0 layer's [`FmuModel`]s,
//! chosen by the instantiation token as by the GUID in FMI 2.0
//! ([`crate::fmi2::registry`]); the instance is the generic layer's [`Instance`], with the
//! FMI 3.0 functions' own tokens of [`Function`] (their names in the messages, their masks
//! of the states in which they may be called); FMU states are the same code and format.
//! What FMI 3.0 adds:
//!
//! * [`catalogue`]: the FMI 3 view of the variable catalogue (types, arrays, value
//!   references unique over all types, the independent variable `time`), which drives the
//!   FMI 3 modelDescription.xml (`fmu::description3`) and the get/set functions;
//! * [`access`]: get and set of arrays and of the FMI 3 types through the layer's checked
//!   get/set of the catalogue's scalars;
//! * [`ffi`]: the exported `fmi3*` functions.
//!
//! Documented behaviour (docs/fmi3.md): as for FMI 2.0, a refused call returns fmi3Error,
//! logs why and has no effect; a step the solver cannot complete returns fmi3Discard with
//! `lastSuccessfulTime` where it stopped (the instance is then in Step Discarded: get,
//! fmi3SetFMUState, fmi3Terminate, fmi3Reset, fmi3FreeInstance); a panic is fmi3Fatal.
//! `earlyReturn`, `eventHandlingNeeded` and `terminateSimulation` are always false.
//!
//! [`FmuModel`]: crate::fmi2::FmuModel
//! [`Instance`]: crate::fmi2::Instance
//! [`Function`]: crate::fmi2::Function
#![deny(unsafe_code)]

pub mod access;
pub mod catalogue;
pub mod ffi;
