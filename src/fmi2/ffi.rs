//! The 34 FMI 2.0 common and Co-Simulation functions, exported with C linkage, on the
//! pieces of the C boundary that FMI 3.0 (`crate::fmi3::ffi`) shares: the panic guard and
//! the pointer checks (`c_boundary`), the FMU-state handles (`state_handles`). With those
//! and `fmi3::ffi`, the only unsafe modules of the crate. Every function with an instance goes through
//! `ffi_boundary!`: a null or foreign component pointer returns fmi2Error (there is no
//! logger to tell), a panic in the body is caught and turned into fmi2Fatal with a log
//! message; pointer arguments are checked before they are read. Each signature is checked
//! at compile time against the fmi-sys function type (`const _: fmi2XxxTYPE = Some(..)`).
#![allow(unsafe_code)]
#![allow(non_snake_case)]
#![allow(clippy::missing_safety_doc)]

use super::c_boundary::{c_string, guarded, panic_text, require, slice, slice_mut};
use super::free_instance::free_component;
use super::state_handles as states;
use super::{registry, FmiError, Function, Instance, Status};
use fmi_sys::fmi2::*;
use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

const COMPONENT_MAGIC: u64 = 0x4750_4d50_464d_4932; // "GPMPFMI2"

/// What an fmi2Component points at.
struct Component {
    magic: u64,
    instance: Instance,
}

impl Component {
    fn parts(&mut self) -> (&mut Instance, &mut u64) {
        (&mut self.instance, &mut self.magic)
    }
}

/// The importer's logger and environment; called only from the thread that calls the FMU.
struct ImporterLogger {
    logger: unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    ),
    environment: fmi2ComponentEnvironment,
    name: CString,
}

// The raw environment pointer is the importer's; FMI 2.0 lets an instance move between
// threads as long as calls are not concurrent, which is the importer's duty.
unsafe impl Send for ImporterLogger {}

impl ImporterLogger {
    fn log(&self, status: Status, category: &str, message: &str) {
        let category = c_string(category);
        let message = c_string(message);
        // The message goes as an argument of "%s": the logger's format is printf-like.
        unsafe {
            (self.logger)(
                self.environment,
                self.name.as_ptr(),
                status as fmi2Status,
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            )
        }
    }
}

/// The instance behind a component pointer, if it is one of ours.
unsafe fn instance_ptr(c: fmi2Component) -> Option<*mut Instance> {
    if c.is_null() || !(c as usize).is_multiple_of(std::mem::align_of::<Component>()) {
        return None;
    }
    let component = c as *mut Component;
    if unsafe { (*component).magic } != COMPONENT_MAGIC {
        return None;
    }
    Some(unsafe { &raw mut (*component).instance })
}

/// The boundary of every function that takes an instance, given its identity
/// (`fmi2DoStep`: a [`Function`], whose name and state mask every check takes): the
/// component-pointer check, then with `checked` the state check of the function, the body
/// with `$f` the function, and the panic catch ([`guarded`]).
macro_rules! ffi_boundary {
    ($function:ident, $c:expr, checked |$inst:ident, $f:ident| $body:block) => {
        ffi_boundary!($function, $c, |$inst, $f| {
            if let Err(status) = $inst.allowed($f) {
                return status;
            }
            $body
        })
    };
    ($function:ident, $c:expr, |$inst:ident, $f:ident| $body:block) => {{
        let $f = Function::$function;
        match unsafe { instance_ptr($c) } {
            None => fmi2Status_fmi2Error,
            Some(ptr) => {
                let body = |$inst: &mut Instance| -> Status { $body };
                let status = unsafe { guarded(ptr, $f, body) };
                status as fmi2Status
            }
        }
    }};
}

// ---------------------------------------------------------------------------------------
// Unloading the library.

/// Runs when the library is unloaded (dlclose) or the process exits: the process-wide
/// tables (surface, bearing and equation-of-state tables shared by the instances) are
/// freed, so that a master that loads, uses and unloads the FMU again and again does not
/// leak them (valgrind counted them as definitely lost once the library was unmapped).
#[cfg(target_os = "linux")]
#[used]
#[unsafe(link_section = ".fini_array")]
static RELEASE_AT_UNLOAD: extern "C" fn() = release_at_unload;

#[cfg(target_os = "linux")]
extern "C" fn release_at_unload() {
    crate::fmi2::pump::release_shared_tables();
    crate::mechanics::micromotion::release_shared_tables();
    crate::hydraulics::release_shared_tables();
}

// ---------------------------------------------------------------------------------------
// Inquire version numbers, logging.

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}
const _: fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}
const _: fmi2GetVersionTYPE = Some(fmi2GetVersion);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    ffi_boundary!(fmi2SetDebugLogging, c, |inst, f| {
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
        inst.set_debug_logging(loggingOn != 0, &names)
    })
}
const _: fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);

// ---------------------------------------------------------------------------------------
// Creation and destruction.

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    // Without callbacks or a logger there is nobody to tell: FMI 2.0 requires both.
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    let functions = unsafe { &*functions };
    let Some(logger) = functions.logger else {
        return std::ptr::null_mut();
    };
    let name = if instanceName.is_null() {
        String::new()
    } else {
        unsafe { CStr::from_ptr(instanceName) }
            .to_string_lossy()
            .into_owned()
    };
    let importer = ImporterLogger {
        logger,
        environment: functions.componentEnvironment,
        name: c_string(if name.is_empty() { "GearPump" } else { &name }),
    };
    let result = catch_unwind(AssertUnwindSafe(|| -> Result<Box<Component>, FmiError> {
        if name.is_empty() {
            return Err(FmiError::Argument("instanceName is NULL or empty".into()));
        }
        if fmuType != fmi2Type_fmi2CoSimulation {
            return Err(FmiError::Argument(
                if fmuType == fmi2Type_fmi2ModelExchange {
                    "fmuType = fmi2ModelExchange: this FMU supports Co-Simulation only".into()
                } else {
                    format!("fmuType = {fmuType} is not an FMI 2.0 type (this FMU supports Co-Simulation only)")
                },
            ));
        }
        if fmuGUID.is_null() {
            return Err(FmiError::Argument("fmuGUID is NULL".into()));
        }
        let guid = unsafe { CStr::from_ptr(fmuGUID) }
            .to_string_lossy()
            .into_owned();
        // DeliveryLine needs no resources; GearPump does (registry::instantiate says so).
        let dir = if fmuResourceLocation.is_null() {
            None
        } else {
            let location = unsafe { CStr::from_ptr(fmuResourceLocation) }
                .to_string_lossy()
                .into_owned();
            Some(registry::resource_dir(&location)?)
        };
        let model = registry::instantiate(&guid, dir.as_deref())?;
        Ok(Box::new(Component {
            magic: COMPONENT_MAGIC,
            instance: Instance::new(name.clone(), model, Box::new(|_, _, _| {}), loggingOn != 0),
        }))
    }));
    match result {
        Ok(Ok(mut component)) => {
            component.instance.logger = Box::new(move |s, cat, msg| importer.log(s, cat, msg));
            let (id, guid) = (
                component.instance.info().model_identifier,
                component.instance.info().guid.clone(),
            );
            component.instance.log(
                Status::Ok,
                &format!("fmi2Instantiate: {id} {guid} for Co-Simulation"),
            );
            Box::into_raw(component) as fmi2Component
        }
        Ok(Err(message)) => {
            importer.log(
                Status::Error,
                "logStatusError",
                &format!("fmi2Instantiate: {message}"),
            );
            std::ptr::null_mut()
        }
        Err(payload) => {
            importer.log(
                Status::Fatal,
                "logStatusFatal",
                &format!(
                    "fmi2Instantiate: internal error (panic): {}",
                    panic_text(payload.as_ref())
                ),
            );
            std::ptr::null_mut()
        }
    }
}
const _: fmi2InstantiateTYPE = Some(fmi2Instantiate);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    if unsafe { instance_ptr(c) }.is_none() {
        return;
    }
    unsafe {
        free_component(
            c as *mut Component,
            Function::fmi2FreeInstance,
            Component::parts,
        )
    };
}
const _: fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);

// ---------------------------------------------------------------------------------------
// Initialisation, termination, reset.

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    ffi_boundary!(fmi2SetupExperiment, c, |inst, f| {
        inst.setup_experiment(
            (toleranceDefined != 0).then_some(tolerance),
            startTime,
            (stopTimeDefined != 0).then_some(stopTime),
        )
    })
}
const _: fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    ffi_boundary!(fmi2EnterInitializationMode, c, |inst, f| {
        inst.enter_initialization_mode()
    })
}
const _: fmi2EnterInitializationModeTYPE = Some(fmi2EnterInitializationMode);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    ffi_boundary!(fmi2ExitInitializationMode, c, |inst, f| {
        inst.exit_initialization_mode()
    })
}
const _: fmi2ExitInitializationModeTYPE = Some(fmi2ExitInitializationMode);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    ffi_boundary!(fmi2Terminate, c, |inst, f| { inst.terminate() })
}
const _: fmi2TerminateTYPE = Some(fmi2Terminate);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    ffi_boundary!(fmi2Reset, c, |inst, f| { inst.reset() })
}
const _: fmi2ResetTYPE = Some(fmi2Reset);

// ---------------------------------------------------------------------------------------
// Getting and setting variable values.

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    ffi_boundary!(fmi2GetReal, c, |inst, f| {
        let vrs = require!(inst, f, unsafe { slice(vr, nvr) }, "vr");
        let out = require!(inst, f, unsafe { slice_mut(value, nvr) }, "value");
        inst.get_real(vrs, out)
    })
}
const _: fmi2GetRealTYPE = Some(fmi2GetReal);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    ffi_boundary!(fmi2GetInteger, c, |inst, f| {
        let vrs = require!(inst, f, unsafe { slice(vr, nvr) }, "vr");
        let out = require!(inst, f, unsafe { slice_mut(value, nvr) }, "value");
        inst.get_integer(vrs, out)
    })
}
const _: fmi2GetIntegerTYPE = Some(fmi2GetInteger);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    ffi_boundary!(fmi2GetBoolean, c, |inst, f| {
        let vrs = require!(inst, f, unsafe { slice(vr, nvr) }, "vr");
        let out = require!(inst, f, unsafe { slice_mut(value, nvr) }, "value");
        let mut values: Vec<bool> = out.iter().map(|&b| b != 0).collect();
        let status = inst.get_boolean(vrs, &mut values);
        for (o, v) in out.iter_mut().zip(values) {
            *o = v as fmi2Boolean;
        }
        status
    })
}
const _: fmi2GetBooleanTYPE = Some(fmi2GetBoolean);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    ffi_boundary!(fmi2GetString, c, |inst, f| {
        let vrs = require!(inst, f, unsafe { slice(vr, nvr) }, "vr");
        let out = require!(inst, f, unsafe { slice_mut(value, nvr) }, "value");
        let mut values = vec![String::new(); nvr];
        let status = inst.get_string(vrs, &mut values);
        // The strings stay valid until the next call of this instance (FMI 2.0 2.1.7).
        inst.string_buffer = values.iter().map(|s| c_string(s)).collect();
        if status < Status::Error {
            for (o, s) in out.iter_mut().zip(&inst.string_buffer) {
                *o = s.as_ptr();
            }
        }
        status
    })
}
const _: fmi2GetStringTYPE = Some(fmi2GetString);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    ffi_boundary!(fmi2SetReal, c, |inst, f| {
        let vrs = require!(inst, f, unsafe { slice(vr, nvr) }, "vr");
        let values = require!(inst, f, unsafe { slice(value, nvr) }, "value");
        inst.set_real(vrs, values)
    })
}
const _: fmi2SetRealTYPE = Some(fmi2SetReal);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    ffi_boundary!(fmi2SetInteger, c, |inst, f| {
        let vrs = require!(inst, f, unsafe { slice(vr, nvr) }, "vr");
        let values = require!(inst, f, unsafe { slice(value, nvr) }, "value");
        inst.set_integer(vrs, values)
    })
}
const _: fmi2SetIntegerTYPE = Some(fmi2SetInteger);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    ffi_boundary!(fmi2SetBoolean, c, |inst, f| {
        let vrs = require!(inst, f, unsafe { slice(vr, nvr) }, "vr");
        let values = require!(inst, f, unsafe { slice(value, nvr) }, "value");
        let values: Vec<bool> = values.iter().map(|&b| b != 0).collect();
        inst.set_boolean(vrs, &values)
    })
}
const _: fmi2SetBooleanTYPE = Some(fmi2SetBoolean);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    ffi_boundary!(fmi2SetString, c, |inst, f| {
        let vrs = require!(inst, f, unsafe { slice(vr, nvr) }, "vr");
        let ptrs = require!(inst, f, unsafe { slice(value, nvr) }, "value");
        let mut values = Vec::with_capacity(nvr);
        for &p in ptrs {
            if p.is_null() {
                return inst.refuse(f, "a value is NULL");
            }
            values.push(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned());
        }
        let refs: Vec<&str> = values.iter().map(|s| s.as_str()).collect();
        inst.set_string(vrs, &refs)
    })
}
const _: fmi2SetStringTYPE = Some(fmi2SetString);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    ffi_boundary!(fmi2GetFMUstate, c, |inst, f| {
        unsafe { states::get(inst, f, FMUstate) }
    })
}
const _: fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    ffi_boundary!(fmi2SetFMUstate, c, |inst, f| {
        unsafe { states::set(inst, f, FMUstate) }
    })
}
const _: fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    ffi_boundary!(fmi2FreeFMUstate, c, |inst, f| {
        unsafe { states::free(inst, f, FMUstate) }
    })
}
const _: fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    ffi_boundary!(fmi2SerializedFMUstateSize, c, |inst, f| {
        unsafe { states::serialized_size(inst, f, FMUstate, size) }
    })
}
const _: fmi2SerializedFMUstateSizeTYPE = Some(fmi2SerializedFMUstateSize);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    ffi_boundary!(fmi2SerializeFMUstate, c, |inst, f| {
        unsafe { states::serialize(inst, f, FMUstate, serializedState as *mut u8, size) }
    })
}
const _: fmi2SerializeFMUstateTYPE = Some(fmi2SerializeFMUstate);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    ffi_boundary!(fmi2DeSerializeFMUstate, c, |inst, f| {
        unsafe { states::deserialize(inst, f, serializedState as *const u8, size, FMUstate) }
    })
}
const _: fmi2DeSerializeFMUstateTYPE = Some(fmi2DeSerializeFMUstate);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _vUnknown_ref: *const fmi2ValueReference,
    _nUnknown: usize,
    _vKnown_ref: *const fmi2ValueReference,
    _nKnown: usize,
    _dvKnown: *const fmi2Real,
    _dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    ffi_boundary!(
        fmi2GetDirectionalDerivative,
        c,
        checked | inst,
        f | {
            inst.refuse(
                f,
                "directional derivatives are not provided (providesDirectionalDerivative = false)",
            )
        }
    )
}
const _: fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);

// ---------------------------------------------------------------------------------------
// Co-Simulation.

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    ffi_boundary!(
        fmi2SetRealInputDerivatives,
        c,
        checked | inst,
        f | {
            inst.refuse(f, "input derivatives are not used (canInterpolateInputs = false; see the parameter inputs.linear)")
        }
    )
}
const _: fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    ffi_boundary!(
        fmi2GetRealOutputDerivatives,
        c,
        checked | inst,
        f | {
            inst.refuse(
                f,
                "output derivatives are not provided (maxOutputDerivativeOrder = 0)",
            )
        }
    )
}
const _: fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    ffi_boundary!(fmi2DoStep, c, |inst, f| {
        inst.do_step(currentCommunicationPoint, communicationStepSize)
    })
}
const _: fmi2DoStepTYPE = Some(fmi2DoStep);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    ffi_boundary!(
        fmi2CancelStep,
        c,
        checked | inst,
        f | {
            // Steps are synchronous: there is never a step in progress to cancel.
            Status::Ok
        }
    )
}
const _: fmi2CancelStepTYPE = Some(fmi2CancelStep);

/// Status kinds this FMU does not report (no asynchronous steps): fmi2Discard, logged.
fn unavailable(inst: &Instance, function: Function, kind: fmi2StatusKind) -> Status {
    inst.log(
        Status::Discard,
        &format!(
            "{}: status kind {kind} is not available (steps are synchronous, never pending)",
            function.name()
        ),
    );
    Status::Discard
}

/// One fmi2Get*Status function (the five share this body): the state check, the null check
/// of `value`, then the answer to the status kind when this FMU has one, else fmi2Discard.
macro_rules! get_status {
    ($function:ident, $value:ty, $signature:ident, |$inst:ident, $kind:ident| $answer:expr) => {
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $function(
            c: fmi2Component,
            s: fmi2StatusKind,
            value: *mut $value,
        ) -> fmi2Status {
            ffi_boundary!(
                $function,
                c,
                checked | inst,
                f | {
                    if value.is_null() {
                        return inst.refuse(f, "value is NULL");
                    }
                    let answer: Option<$value> = {
                        let ($inst, $kind): (&Instance, fmi2StatusKind) = (inst, s);
                        $answer
                    };
                    match answer {
                        Some(v) => {
                            unsafe { *value = v };
                            Status::Ok
                        }
                        None => unavailable(inst, f, s),
                    }
                }
            )
        }
        const _: $signature = Some($function);
    };
}

get_status!(
    fmi2GetStatus,
    fmi2Status,
    fmi2GetStatusTYPE,
    |_inst, _kind| None
);
get_status!(
    fmi2GetRealStatus,
    fmi2Real,
    fmi2GetRealStatusTYPE,
    |inst, kind| {
        (kind == fmi2StatusKind_fmi2LastSuccessfulTime).then(|| inst.last_successful_time())
    }
);
get_status!(
    fmi2GetIntegerStatus,
    fmi2Integer,
    fmi2GetIntegerStatusTYPE,
    |_inst, _kind| None
);
// The pump never asks to end the simulation.
get_status!(
    fmi2GetBooleanStatus,
    fmi2Boolean,
    fmi2GetBooleanStatusTYPE,
    |_inst, kind| (kind == fmi2StatusKind_fmi2Terminated).then_some(fmi2False as fmi2Boolean)
);
get_status!(
    fmi2GetStringStatus,
    fmi2String,
    fmi2GetStringStatusTYPE,
    |_inst, _kind| None
);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi2::mock::Mock;

    /// A panic inside a model becomes fmi2Fatal with a log message; the instance then
    /// answers fmi2Fatal to everything but fmi2FreeInstance, which frees it.
    #[test]
    fn a_panic_is_caught_at_the_boundary() {
        let log = std::sync::Arc::new(std::sync::Mutex::new(Vec::<String>::new()));
        let sink = log.clone();
        let instance = Instance::new(
            "p".into(),
            Box::new(Mock::new()),
            Box::new(move |_, c, m| sink.lock().unwrap().push(format!("{c}: {m}"))),
            false,
        );
        let c = Box::into_raw(Box::new(Component {
            magic: COMPONENT_MAGIC,
            instance,
        })) as fmi2Component;
        unsafe {
            assert_eq!(
                fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
                fmi2Status_fmi2OK
            );
            assert_eq!(fmi2EnterInitializationMode(c), fmi2Status_fmi2OK);
            assert_eq!(fmi2ExitInitializationMode(c), fmi2Status_fmi2OK);
            assert_eq!(fmi2DoStep(c, 0.0, 13.0, 1), fmi2Status_fmi2Fatal);
            let vr = [2u32];
            let mut y = [0.0];
            assert_eq!(
                fmi2GetReal(c, vr.as_ptr(), 1, y.as_mut_ptr()),
                fmi2Status_fmi2Fatal
            );
            fmi2FreeInstance(c);
        }
        let log = log.lock().unwrap();
        assert!(
            log.iter().any(|m| m
                .starts_with("logStatusFatal: fmi2DoStep: internal error (panic): mock panics")),
            "{log:?}"
        );
    }
}
