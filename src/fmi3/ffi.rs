//! The FMI 3.0 functions, exported with C linkage from the same shared library as the FMI
//! 2.0 ones: the common functions and Co-Simulation implemented on the generic layer
//! ([`Instance`], the same state machine, checks, status accumulation and FMU states as FMI
//! 2.0, each function with its own token of [`Function`]); the functions of Model Exchange,
//! Scheduled Execution, clocks, event mode, configuration mode and the types this FMU has no
//! variable of are exported too (importers resolve every common function by name) and
//! refuse with fmi3Error and a log line saying why.
//!
//! Every function with an instance goes through `boundary!`: a null or foreign instance
//! pointer returns fmi3Error (there is no logger to tell), a panic is caught (fmi3Fatal,
//! logged), pointer arguments are checked before they are read. Each signature is checked
//! at compile time against the fmi-sys function type (`const _: fmi3XxxTYPE = Some(..)`).
#![allow(unsafe_code)]
#![allow(non_snake_case)]
#![allow(clippy::missing_safety_doc)]
#![allow(clippy::too_many_arguments)]

use super::access;
use super::catalogue::Catalogue3;
use crate::fmi2::c_boundary::{c_string, guarded, panic_text, require, slice, slice_mut};
use crate::fmi2::free_instance::free_component;
use crate::fmi2::state_handles as states;
use crate::fmi2::{registry, FmiError, Function, Instance, Status};
use fmi_sys::fmi3::*;
use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

const INSTANCE_MAGIC: u64 = 0x4750_4d50_464d_4933; // "GPMPFMI3"

/// What an fmi3Instance points at: the generic instance and the FMI 3 view of its
/// variables.
struct Component {
    magic: u64,
    instance: Instance,
    catalogue: Catalogue3,
}

impl Component {
    fn parts(&mut self) -> (&mut Instance, &mut u64) {
        (&mut self.instance, &mut self.magic)
    }
}

/// The importer's logMessage callback and environment (FMI 3.0 passes no instance name).
struct ImporterLogger {
    log: unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String),
    environment: fmi3InstanceEnvironment,
}

// The environment pointer is the importer's; calls of an instance are not concurrent,
// which is the importer's duty.
unsafe impl Send for ImporterLogger {}

impl ImporterLogger {
    fn log(&self, status: Status, category: &str, message: &str) {
        let (category, message) = (c_string(category), c_string(message));
        unsafe {
            (self.log)(
                self.environment,
                status as fmi3Status,
                category.as_ptr(),
                message.as_ptr(),
            )
        }
    }
}

unsafe fn component_ptr(c: fmi3Instance) -> Option<*mut Component> {
    if c.is_null() || !(c as usize).is_multiple_of(std::mem::align_of::<Component>()) {
        return None;
    }
    let component = c as *mut Component;
    if unsafe { (*component).magic } != INSTANCE_MAGIC {
        return None;
    }
    Some(component)
}

/// The boundary of every function with an instance: `$f` is its [`Function`] (its name in
/// every message and its state mask), `$inst` the instance and `$cat` the FMI 3 view.
macro_rules! boundary {
    ($function:ident, $c:expr, |$inst:ident, $cat:ident, $f:ident| $body:block) => {{
        let $f = Function::$function;
        match unsafe { component_ptr($c) } {
            None => fmi3Status_fmi3Error,
            Some(ptr) => {
                let $cat: &Catalogue3 = unsafe { &(*ptr).catalogue };
                let instance = unsafe { &raw mut (*ptr).instance };
                let body = |$inst: &mut Instance| -> Status { $body };
                let status = unsafe { guarded(instance, $f, body) };
                status as fmi3Status
            }
        }
    }};
}

// ---------------------------------------------------------------------------------------
// Version, logging, creation and destruction.

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}
const _: fmi3GetVersionTYPE = Some(fmi3GetVersion);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    loggingOn: fmi3Boolean,
    nCategories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    boundary!(fmi3SetDebugLogging, instance, |inst, _cat, f| {
        let list = require!(
            inst,
            f,
            unsafe { slice(categories, nCategories) },
            "categories"
        );
        let mut names = Vec::with_capacity(list.len());
        for &p in list {
            if p.is_null() {
                return inst.refuse(f, "a category is NULL");
            }
            names.push(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned());
        }
        inst.set_debug_logging_as(f, loggingOn, &names)
    })
}
const _: fmi3SetDebugLoggingTYPE = Some(fmi3SetDebugLogging);

fn text(p: fmi3String) -> Option<String> {
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    _earlyReturnAllowed: fmi3Boolean,
    _requiredIntermediateVariables: *const fmi3ValueReference,
    nRequiredIntermediateVariables: usize,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _intermediateUpdate: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let f = "fmi3InstantiateCoSimulation";
    // FMI 3.0 allows logMessage = NULL: then nothing is logged.
    let importer = logMessage.map(|log| ImporterLogger {
        log,
        environment: instanceEnvironment,
    });
    let tell = |status: Status, category: &str, message: &str| {
        if let Some(l) = &importer {
            l.log(status, category, message);
        }
    };
    let name = text(instanceName).unwrap_or_default();
    let result = catch_unwind(AssertUnwindSafe(|| -> Result<Box<Component>, FmiError> {
        if name.trim().is_empty() {
            return Err(FmiError::Argument("instanceName is NULL or empty".into()));
        }
        if eventModeUsed {
            return Err(FmiError::Argument(
                "eventModeUsed = true, but this FMU has no event mode (hasEventMode = false)"
                    .into(),
            ));
        }
        if nRequiredIntermediateVariables > 0 {
            return Err(FmiError::Argument(format!(
                "nRequiredIntermediateVariables = {nRequiredIntermediateVariables}, but this FMU has no intermediate update (providesIntermediateUpdate = false)"
            )));
        }
        let token = text(instantiationToken)
            .ok_or_else(|| FmiError::Argument("instantiationToken is NULL".into()))?;
        // DeliveryLine needs no resources; GearPump does (registry::instantiate says so).
        let dir = match text(resourcePath) {
            Some(p) => Some(registry::resource_dir(&p)?),
            None => None,
        };
        let model = registry::instantiate(&token, dir.as_deref())?;
        let instance = Instance::new(name.clone(), model, Box::new(|_, _, _| {}), loggingOn);
        let catalogue = Catalogue3::of(instance.info());
        Ok(Box::new(Component {
            magic: INSTANCE_MAGIC,
            instance,
            catalogue,
        }))
    }));
    match result {
        Ok(Ok(mut component)) => {
            if let Some(l) = importer {
                component.instance.logger = Box::new(move |s, cat, msg| l.log(s, cat, msg));
            }
            let info = component.instance.info();
            let message = format!(
                "{f}: {} {} for Co-Simulation (FMI 3.0)",
                info.model_identifier, info.guid
            );
            component.instance.log(Status::Ok, &message);
            Box::into_raw(component) as fmi3Instance
        }
        Ok(Err(message)) => {
            tell(Status::Error, "logStatusError", &format!("{f}: {message}"));
            std::ptr::null_mut()
        }
        Err(payload) => {
            tell(
                Status::Fatal,
                "logStatusFatal",
                &format!(
                    "{f}: internal error (panic): {}",
                    panic_text(payload.as_ref())
                ),
            );
            std::ptr::null_mut()
        }
    }
}
const _: fmi3InstantiateCoSimulationTYPE = Some(fmi3InstantiateCoSimulation);

/// The two other interface types: refused (NULL) with a message to the importer's logger.
fn other_interface(
    function: &str,
    environment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
) -> fmi3Instance {
    if let Some(log) = logMessage {
        ImporterLogger { log, environment }.log(
            Status::Error,
            "logStatusError",
            &format!("{function}: this FMU supports Co-Simulation only"),
        );
    }
    std::ptr::null_mut()
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    _instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
) -> fmi3Instance {
    other_interface(
        "fmi3InstantiateModelExchange",
        instanceEnvironment,
        logMessage,
    )
}
const _: fmi3InstantiateModelExchangeTYPE = Some(fmi3InstantiateModelExchange);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    _instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _clockUpdate: fmi3ClockUpdateCallback,
    _lockPreemption: fmi3LockPreemptionCallback,
    _unlockPreemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    other_interface(
        "fmi3InstantiateScheduledExecution",
        instanceEnvironment,
        logMessage,
    )
}
const _: fmi3InstantiateScheduledExecutionTYPE = Some(fmi3InstantiateScheduledExecution);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    let Some(component) = (unsafe { component_ptr(instance) }) else {
        return;
    };
    unsafe { free_component(component, Function::fmi3FreeInstance, Component::parts) };
}
const _: fmi3FreeInstanceTYPE = Some(fmi3FreeInstance);

// ---------------------------------------------------------------------------------------
// Initialisation, termination, reset.

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    toleranceDefined: fmi3Boolean,
    tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> fmi3Status {
    // FMI 3.0 gives the experiment with this call (FMI 2.0: fmi2SetupExperiment): the
    // layer's two steps under the one token.
    boundary!(fmi3EnterInitializationMode, instance, |inst, _cat, f| {
        let setup = inst.setup_experiment_as(
            f,
            toleranceDefined.then_some(tolerance),
            startTime,
            stopTimeDefined.then_some(stopTime),
        );
        if setup > Status::Warning {
            return setup;
        }
        setup.worst(inst.enter_initialization_mode_as(f))
    })
}
const _: fmi3EnterInitializationModeTYPE = Some(fmi3EnterInitializationMode);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    boundary!(fmi3ExitInitializationMode, instance, |inst, _cat, f| {
        inst.exit_initialization_mode_as(f)
    })
}
const _: fmi3ExitInitializationModeTYPE = Some(fmi3ExitInitializationMode);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    boundary!(fmi3Terminate, instance, |inst, _cat, f| {
        inst.terminate_as(f)
    })
}
const _: fmi3TerminateTYPE = Some(fmi3Terminate);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    boundary!(fmi3Reset, instance, |inst, _cat, f| { inst.reset_as(f) })
}
const _: fmi3ResetTYPE = Some(fmi3Reset);

// ---------------------------------------------------------------------------------------
// Getting and setting variable values.

/// Get and set of the types this FMU has variables of: the value references and the values
/// checked (`$slice` reads the values or the array they are written to), then the typed
/// access of `access.rs`. String, whose values are C strings, is written out below.
macro_rules! typed_values {
    ($($function:ident($values:ty) = $slice:ident, $access:path, $signature:ident;)*) => {$(
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $function(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            values: $values,
            nValues: usize,
        ) -> fmi3Status {
            boundary!($function, instance, |inst, cat, f| {
                let vrs = require!(inst, f, unsafe { slice(valueReferences, nValueReferences) }, "valueReferences");
                let values = require!(inst, f, unsafe { $slice(values, nValues) }, "values");
                $access(inst, cat, f, vrs, values)
            })
        }
        const _: $signature = Some($function);
    )*};
}

typed_values! {
    fmi3GetFloat64(*mut fmi3Float64) = slice_mut, access::get_float64, fmi3GetFloat64TYPE;
    fmi3SetFloat64(*const fmi3Float64) = slice, access::set_float64, fmi3SetFloat64TYPE;
    fmi3GetUInt64(*mut fmi3UInt64) = slice_mut, access::get_uint64, fmi3GetUInt64TYPE;
    fmi3SetUInt64(*const fmi3UInt64) = slice, access::set_uint64, fmi3SetUInt64TYPE;
    fmi3GetBoolean(*mut fmi3Boolean) = slice_mut, access::get_boolean, fmi3GetBooleanTYPE;
    fmi3SetBoolean(*const fmi3Boolean) = slice, access::set_boolean, fmi3SetBooleanTYPE;
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetString(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3String,
    nValues: usize,
) -> fmi3Status {
    boundary!(fmi3GetString, instance, |inst, cat, f| {
        let vrs = require!(
            inst,
            f,
            unsafe { slice(valueReferences, nValueReferences) },
            "valueReferences"
        );
        let out = require!(inst, f, unsafe { slice_mut(values, nValues) }, "values");
        let mut strings = vec![String::new(); nValues];
        let status = access::get_string(inst, cat, f, vrs, &mut strings);
        if status <= Status::Warning {
            // Kept alive until the next call of the instance that returns strings.
            inst.string_buffer = strings.iter().map(|s| c_string(s)).collect();
            for (slot, s) in out.iter_mut().zip(&inst.string_buffer) {
                *slot = s.as_ptr();
            }
        }
        status
    })
}
const _: fmi3GetStringTYPE = Some(fmi3GetString);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetString(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3String,
    nValues: usize,
) -> fmi3Status {
    boundary!(fmi3SetString, instance, |inst, cat, f| {
        let vrs = require!(
            inst,
            f,
            unsafe { slice(valueReferences, nValueReferences) },
            "valueReferences"
        );
        let ptrs = require!(inst, f, unsafe { slice(values, nValues) }, "values");
        let mut owned = Vec::with_capacity(nValues);
        for &p in ptrs {
            match text(p) {
                Some(s) => owned.push(s),
                None => return inst.refuse(f, "a value is NULL"),
            }
        }
        let refs: Vec<&str> = owned.iter().map(String::as_str).collect();
        access::set_string(inst, cat, f, vrs, &refs)
    })
}
const _: fmi3SetStringTYPE = Some(fmi3SetString);

/// Get and set of the types this FMU has no variable of: `nValueReferences = 0` is a valid
/// empty call, any value reference is refused (logged, naming what it is).
macro_rules! no_variables {
    ($($function:ident($($value:ty),*) = $type_name:literal, $signature:ident;)*) => {$(
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $function(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            $(_: $value,)*
        ) -> fmi3Status {
            boundary!($function, instance, |inst, cat, f| {
                let vrs = require!(inst, f, unsafe { slice(valueReferences, nValueReferences) }, "valueReferences");
                access::no_variable_of_type(inst, cat, f, $type_name, vrs)
            })
        }
        const _: $signature = Some($function);
    )*};
}

no_variables! {
    fmi3GetFloat32(*mut fmi3Float32, usize) = "Float32", fmi3GetFloat32TYPE;
    fmi3SetFloat32(*const fmi3Float32, usize) = "Float32", fmi3SetFloat32TYPE;
    fmi3GetInt8(*mut fmi3Int8, usize) = "Int8", fmi3GetInt8TYPE;
    fmi3SetInt8(*const fmi3Int8, usize) = "Int8", fmi3SetInt8TYPE;
    fmi3GetUInt8(*mut fmi3UInt8, usize) = "UInt8", fmi3GetUInt8TYPE;
    fmi3SetUInt8(*const fmi3UInt8, usize) = "UInt8", fmi3SetUInt8TYPE;
    fmi3GetInt16(*mut fmi3Int16, usize) = "Int16", fmi3GetInt16TYPE;
    fmi3SetInt16(*const fmi3Int16, usize) = "Int16", fmi3SetInt16TYPE;
    fmi3GetUInt16(*mut fmi3UInt16, usize) = "UInt16", fmi3GetUInt16TYPE;
    fmi3SetUInt16(*const fmi3UInt16, usize) = "UInt16", fmi3SetUInt16TYPE;
    fmi3GetInt32(*mut fmi3Int32, usize) = "Int32", fmi3GetInt32TYPE;
    fmi3SetInt32(*const fmi3Int32, usize) = "Int32", fmi3SetInt32TYPE;
    fmi3GetUInt32(*mut fmi3UInt32, usize) = "UInt32", fmi3GetUInt32TYPE;
    fmi3SetUInt32(*const fmi3UInt32, usize) = "UInt32", fmi3SetUInt32TYPE;
    fmi3GetInt64(*mut fmi3Int64, usize) = "Int64", fmi3GetInt64TYPE;
    fmi3SetInt64(*const fmi3Int64, usize) = "Int64", fmi3SetInt64TYPE;
    fmi3GetBinary(*mut usize, *mut fmi3Binary, usize) = "Binary", fmi3GetBinaryTYPE;
    fmi3SetBinary(*const usize, *const fmi3Binary, usize) = "Binary", fmi3SetBinaryTYPE;
    fmi3GetClock(*mut fmi3Clock) = "Clock", fmi3GetClockTYPE;
    fmi3SetClock(*const fmi3Clock) = "Clock", fmi3SetClockTYPE;
    fmi3GetIntervalDecimal(*mut fmi3Float64, *mut fmi3IntervalQualifier) = "Clock", fmi3GetIntervalDecimalTYPE;
    fmi3GetIntervalFraction(*mut fmi3UInt64, *mut fmi3UInt64, *mut fmi3IntervalQualifier) = "Clock", fmi3GetIntervalFractionTYPE;
    fmi3GetShiftDecimal(*mut fmi3Float64) = "Clock", fmi3GetShiftDecimalTYPE;
    fmi3GetShiftFraction(*mut fmi3UInt64, *mut fmi3UInt64) = "Clock", fmi3GetShiftFractionTYPE;
    fmi3SetIntervalDecimal(*const fmi3Float64) = "Clock", fmi3SetIntervalDecimalTYPE;
    fmi3SetIntervalFraction(*const fmi3UInt64, *const fmi3UInt64) = "Clock", fmi3SetIntervalFractionTYPE;
    fmi3SetShiftDecimal(*const fmi3Float64) = "Clock", fmi3SetShiftDecimalTYPE;
    fmi3SetShiftFraction(*const fmi3UInt64, *const fmi3UInt64) = "Clock", fmi3SetShiftFractionTYPE;
}

// ---------------------------------------------------------------------------------------
// FMU state: the FMI 2.0 implementation (crate::fmi2::state_handles), under FMI 3.0's tokens.

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    boundary!(fmi3GetFMUState, instance, |inst, _cat, f| {
        unsafe { states::get(inst, f, FMUState) }
    })
}
const _: fmi3GetFMUStateTYPE = Some(fmi3GetFMUState);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
) -> fmi3Status {
    boundary!(fmi3SetFMUState, instance, |inst, _cat, f| {
        unsafe { states::set(inst, f, FMUState) }
    })
}
const _: fmi3SetFMUStateTYPE = Some(fmi3SetFMUState);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    boundary!(fmi3FreeFMUState, instance, |inst, _cat, f| {
        unsafe { states::free(inst, f, FMUState) }
    })
}
const _: fmi3FreeFMUStateTYPE = Some(fmi3FreeFMUState);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    boundary!(fmi3SerializedFMUStateSize, instance, |inst, _cat, f| {
        unsafe { states::serialized_size(inst, f, FMUState, size) }
    })
}
const _: fmi3SerializedFMUStateSizeTYPE = Some(fmi3SerializedFMUStateSize);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    boundary!(fmi3SerializeFMUState, instance, |inst, _cat, f| {
        unsafe { states::serialize(inst, f, FMUState, serializedState, size) }
    })
}
const _: fmi3SerializeFMUStateTYPE = Some(fmi3SerializeFMUState);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: usize,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    boundary!(fmi3DeserializeFMUState, instance, |inst, _cat, f| {
        unsafe { states::deserialize(inst, f, serializedState, size, FMUState) }
    })
}
const _: fmi3DeserializeFMUStateTYPE = Some(fmi3DeserializeFMUState);

// ---------------------------------------------------------------------------------------
// Co-Simulation.

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status {
    boundary!(fmi3DoStep, instance, |inst, _cat, f| {
        if let Err(status) = inst.allowed(f) {
            return status;
        }
        for (p, name) in [
            (eventHandlingNeeded, "eventHandlingNeeded"),
            (terminateSimulation, "terminateSimulation"),
            (earlyReturn, "earlyReturn"),
        ] {
            if p.is_null() {
                return inst.refuse(f, format!("{name} is NULL"));
            }
        }
        if lastSuccessfulTime.is_null() {
            return inst.refuse(f, "lastSuccessfulTime is NULL");
        }
        let status = inst.do_step_as(f, currentCommunicationPoint, communicationStepSize);
        // No events, the pump never asks to end the simulation, no early return; the time
        // reached is the end of the step or, after fmi3Discard, where the solver stopped.
        unsafe {
            *eventHandlingNeeded = false;
            *terminateSimulation = false;
            *earlyReturn = false;
            *lastSuccessfulTime = inst.last_successful_time();
        }
        status
    })
}
const _: fmi3DoStepTYPE = Some(fmi3DoStep);

/// Functions of features this FMU does not have: refused with fmi3Error and the reason.
macro_rules! not_provided {
    ($($function:ident($($arg:ty),*) => $why:literal, $signature:ident;)*) => {$(
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $function(instance: fmi3Instance, $(_: $arg),*) -> fmi3Status {
            boundary!($function, instance, |inst, _cat, f| {
                if let Err(status) = inst.allowed(f) {
                    return status;
                }
                inst.refuse(f, $why)
            })
        }
        const _: $signature = Some($function);
    )*};
}

not_provided! {
    fmi3EnterEventMode() => "this FMU has no event mode (hasEventMode = false)", fmi3EnterEventModeTYPE;
    fmi3EnterStepMode() => "this FMU has no event mode (hasEventMode = false): fmi3ExitInitializationMode enters Step Mode", fmi3EnterStepModeTYPE;
    fmi3EvaluateDiscreteStates() => "this FMU has no event mode (providesEvaluateDiscreteStates = false)", fmi3EvaluateDiscreteStatesTYPE;
    fmi3UpdateDiscreteStates(*mut fmi3Boolean, *mut fmi3Boolean, *mut fmi3Boolean, *mut fmi3Boolean, *mut fmi3Boolean, *mut fmi3Float64) => "this FMU has no event mode (hasEventMode = false)", fmi3UpdateDiscreteStatesTYPE;
    fmi3EnterConfigurationMode() => "this FMU has no structural parameters", fmi3EnterConfigurationModeTYPE;
    fmi3ExitConfigurationMode() => "this FMU has no structural parameters", fmi3ExitConfigurationModeTYPE;
    fmi3GetNumberOfVariableDependencies(fmi3ValueReference, *mut usize) => "dependencies are not provided (ModelStructure lists none)", fmi3GetNumberOfVariableDependenciesTYPE;
    fmi3GetVariableDependencies(fmi3ValueReference, *mut usize, *mut fmi3ValueReference, *mut usize, *mut fmi3DependencyKind, usize) => "dependencies are not provided (ModelStructure lists none)", fmi3GetVariableDependenciesTYPE;
    fmi3GetDirectionalDerivative(*const fmi3ValueReference, usize, *const fmi3ValueReference, usize, *const fmi3Float64, usize, *mut fmi3Float64, usize) => "directional derivatives are not provided (providesDirectionalDerivatives = false)", fmi3GetDirectionalDerivativeTYPE;
    fmi3GetAdjointDerivative(*const fmi3ValueReference, usize, *const fmi3ValueReference, usize, *const fmi3Float64, usize, *mut fmi3Float64, usize) => "adjoint derivatives are not provided (providesAdjointDerivatives = false)", fmi3GetAdjointDerivativeTYPE;
    fmi3GetOutputDerivatives(*const fmi3ValueReference, usize, *const fmi3Int32, *mut fmi3Float64, usize) => "output derivatives are not provided (maxOutputDerivativeOrder = 0)", fmi3GetOutputDerivativesTYPE;
    fmi3EnterContinuousTimeMode() => "a Model Exchange function: this FMU supports Co-Simulation only", fmi3EnterContinuousTimeModeTYPE;
    fmi3CompletedIntegratorStep(fmi3Boolean, *mut fmi3Boolean, *mut fmi3Boolean) => "a Model Exchange function: this FMU supports Co-Simulation only", fmi3CompletedIntegratorStepTYPE;
    fmi3SetTime(fmi3Float64) => "a Model Exchange function: this FMU supports Co-Simulation only", fmi3SetTimeTYPE;
    fmi3SetContinuousStates(*const fmi3Float64, usize) => "a Model Exchange function: this FMU supports Co-Simulation only", fmi3SetContinuousStatesTYPE;
    fmi3GetContinuousStateDerivatives(*mut fmi3Float64, usize) => "a Model Exchange function: this FMU supports Co-Simulation only", fmi3GetContinuousStateDerivativesTYPE;
    fmi3GetEventIndicators(*mut fmi3Float64, usize) => "a Model Exchange function: this FMU supports Co-Simulation only", fmi3GetEventIndicatorsTYPE;
    fmi3GetContinuousStates(*mut fmi3Float64, usize) => "a Model Exchange function: this FMU supports Co-Simulation only", fmi3GetContinuousStatesTYPE;
    fmi3GetNominalsOfContinuousStates(*mut fmi3Float64, usize) => "a Model Exchange function: this FMU supports Co-Simulation only", fmi3GetNominalsOfContinuousStatesTYPE;
    fmi3GetNumberOfEventIndicators(*mut usize) => "a Model Exchange function: this FMU supports Co-Simulation only", fmi3GetNumberOfEventIndicatorsTYPE;
    fmi3GetNumberOfContinuousStates(*mut usize) => "a Model Exchange function: this FMU supports Co-Simulation only", fmi3GetNumberOfContinuousStatesTYPE;
    fmi3ActivateModelPartition(fmi3ValueReference, fmi3Float64) => "a Scheduled Execution function: this FMU supports Co-Simulation only", fmi3ActivateModelPartitionTYPE;
}
