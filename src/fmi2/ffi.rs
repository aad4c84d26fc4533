//! The 34 FMI 2.0 common and Co-Simulation functions, exported with C linkage, and the
//! pieces of the C boundary that FMI 3.0 (`crate::fmi3::ffi`) shares: the panic guard
//! ([`guarded`]), the pointer checks and the FMU-state handles ([`states`]). With
//! `fmi3::ffi`, the only unsafe modules of the crate. Every function with an instance goes through
//! `ffi_boundary!`: a null or foreign component pointer returns fmi2Error (there is no
//! logger to tell), a panic in the body is caught and turned into fmi2Fatal with a log
//! message; pointer arguments are checked before they are read. Each signature is checked
//! at compile time against the fmi-sys function type (`const _: fmi2XxxTYPE = Some(..)`).
#![allow(unsafe_code)]
#![allow(non_snake_case)]
#![allow(clippy::missing_safety_doc)]

use super::{registry, FmiError, FmuState, Function, Instance, Status};
use fmi_sys::fmi2::*;
use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

const COMPONENT_MAGIC: u64 = 0x4750_4d50_464d_4932; // "GPMPFMI2"
const STATE_MAGIC: u64 = 0x4750_4d50_5354_4154; // "GPMPSTAT"

/// What an fmi2Component points at.
struct Component {
    magic: u64,
    instance: Instance,
}

/// What an FMU state handle (fmi2FMUstate, fmi3FMUState) points at.
struct StateBox {
    magic: u64,
    state: FmuState,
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

pub(crate) fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "?")).expect("NUL bytes were replaced")
}

pub(crate) fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".to_string()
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

/// `n` elements at `p`; `None` if `p` is null while `n > 0`.
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

pub(crate) unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

/// The state behind an fmi2FMUstate, if it is one that this instance handed out and has not
/// freed (the pointer is looked up before it is read: a wild pointer is never dereferenced).
unsafe fn state_ref<'a>(inst: &Instance, s: fmi2FMUstate) -> Option<&'a mut StateBox> {
    if s.is_null() || !inst.live_states.contains(&(s as usize)) {
        return None;
    }
    let b = s as *mut StateBox;
    if unsafe { (*b).magic } != STATE_MAGIC {
        return None;
    }
    Some(unsafe { &mut *b })
}

/// Run `body` on the instance at `ptr` as the function `f`, catching a panic: the instance
/// is then Fatal, the panic logged under the function's name, and the status fmi2Fatal (the
/// same value as fmi3Fatal). The boundary of both standards.
pub(crate) unsafe fn guarded(
    ptr: *mut Instance,
    f: Function,
    body: impl FnOnce(&mut Instance) -> Status,
) -> Status {
    let result = catch_unwind(AssertUnwindSafe(|| body(unsafe { &mut *ptr })));
    match result {
        Ok(status) => status,
        Err(payload) => {
            let instance = unsafe { &mut *ptr };
            instance.set_fatal(f, &panic_text(payload.as_ref()));
            Status::Fatal
        }
    }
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

/// Refuse the call `$f` when a pointer argument is null (`$opt` is `None`), naming it.
macro_rules! require {
    ($inst:ident, $f:ident, $opt:expr, $what:literal) => {
        match $opt {
            Some(v) => v,
            None => return $inst.refuse($f, concat!($what, " is NULL")),
        }
    };
}
pub(crate) use require;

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
    let Some(ptr) = (unsafe { instance_ptr(c) }) else {
        return;
    };
    let component = c as *mut Component;
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let inst = unsafe { &mut *ptr };
        if inst.allowed(Function::fmi2FreeInstance).is_ok() {
            // The states the master did not free are the instance's to free.
            unsafe { states::free_all(inst) };
            // Clear the magic first: a second free of the same pointer is then ignored as
            // long as the memory was not reused.
            unsafe { (*component).magic = 0 };
            drop(unsafe { Box::from_raw(component) });
        }
    }));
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

// ---------------------------------------------------------------------------------------
// FMU state.

/// The FMU-state functions of both standards on a handle (fmi2FMUstate = fmi3FMUState =
/// `void*`): `f` is the calling function's token. A handle is looked up among the states
/// the instance handed out before it is read.
pub(crate) mod states {
    use super::{slice, slice_mut, state_ref, Instance, StateBox, Status, STATE_MAGIC};
    use crate::fmi2::Function;
    use std::ffi::c_void;

    type Handle = *mut c_void;

    /// Why a non-NULL state pointer is refused.
    const NOT_OURS: &str = "FMUstate is not a state of this instance (it was taken by \
another instance, or already freed)";

    /// The state behind `handle`, or a refusal that says whether it was NULL or a pointer
    /// this instance did not hand out.
    unsafe fn lookup<'a>(
        inst: &Instance,
        f: Function,
        handle: Handle,
    ) -> Result<&'a mut StateBox, Status> {
        if handle.is_null() {
            return Err(inst.refuse(f, "FMUstate is NULL"));
        }
        match unsafe { state_ref(inst, handle) } {
            Some(b) => Ok(b),
            None => Err(inst.refuse(f, NOT_OURS)),
        }
    }

    /// The existing state behind `*handle` (to overwrite), `None` for a new one, or the
    /// refusal.
    unsafe fn existing<'a>(
        inst: &Instance,
        f: Function,
        handle: *mut Handle,
    ) -> Result<Option<&'a mut StateBox>, Status> {
        if handle.is_null() {
            return Err(inst.refuse(f, "FMUstate is NULL"));
        }
        let existing = unsafe { *handle };
        if existing.is_null() {
            return Ok(None);
        }
        match unsafe { state_ref(inst, existing) } {
            Some(b) => Ok(Some(b)),
            None => Err(inst.refuse(f, format!("*{NOT_OURS}"))),
        }
    }

    /// Store `state` in the old box or a new handle written to `*handle`.
    unsafe fn store(
        inst: &mut Instance,
        old: Option<&mut StateBox>,
        handle: *mut Handle,
        state: super::FmuState,
    ) {
        match old {
            Some(b) => b.state = state,
            None => {
                let p = Box::into_raw(Box::new(StateBox {
                    magic: STATE_MAGIC,
                    state,
                }));
                inst.live_states.insert(p as usize);
                unsafe { *handle = p as Handle };
            }
        }
    }

    pub(crate) unsafe fn get(inst: &mut Instance, f: Function, handle: *mut Handle) -> Status {
        let old = match unsafe { existing(inst, f, handle) } {
            Ok(o) => o,
            Err(s) => return s,
        };
        match inst.get_fmu_state_as(f) {
            Ok(state) => {
                unsafe { store(inst, old, handle, state) };
                Status::Ok
            }
            Err(s) => s,
        }
    }

    pub(crate) unsafe fn set(inst: &mut Instance, f: Function, handle: Handle) -> Status {
        match unsafe { lookup(inst, f, handle) } {
            Ok(b) => inst.set_fmu_state_as(f, &b.state),
            Err(s) => s,
        }
    }

    pub(crate) unsafe fn free(inst: &mut Instance, f: Function, handle: *mut Handle) -> Status {
        if let Err(status) = inst.allowed(f) {
            return status;
        }
        if handle.is_null() {
            return inst.refuse(f, "FMUstate is NULL");
        }
        let s = unsafe { *handle };
        if s.is_null() {
            return Status::Ok; // nothing to free (FMI 2.0 2.1.8, FMI 3.0 2.2.6.4)
        }
        let Some(b) = (unsafe { state_ref(inst, s) }) else {
            return inst.refuse(f, format!("*{NOT_OURS}"));
        };
        if inst
            .serialize_cache
            .as_ref()
            .is_some_and(|(p, _)| *p == s as usize)
        {
            inst.serialize_cache = None;
        }
        b.magic = 0;
        inst.live_states.remove(&(s as usize));
        drop(unsafe { Box::from_raw(s as *mut StateBox) });
        unsafe { *handle = std::ptr::null_mut() };
        Status::Ok
    }

    pub(crate) unsafe fn serialized_size(
        inst: &mut Instance,
        f: Function,
        handle: Handle,
        size: *mut usize,
    ) -> Status {
        let b = match unsafe { lookup(inst, f, handle) } {
            Ok(b) => b,
            Err(s) => return s,
        };
        if size.is_null() {
            return inst.refuse(f, "size is NULL");
        }
        match inst.serialize_fmu_state(f, &b.state) {
            Ok(bytes) => {
                unsafe { *size = bytes.len() };
                inst.serialize_cache = Some((handle as usize, bytes));
                Status::Ok
            }
            Err(s) => s,
        }
    }

    pub(crate) unsafe fn serialize(
        inst: &mut Instance,
        f: Function,
        handle: Handle,
        out: *mut u8,
        size: usize,
    ) -> Status {
        let b = match unsafe { lookup(inst, f, handle) } {
            Ok(b) => b,
            Err(s) => return s,
        };
        let bytes = match inst.serialize_cache.take() {
            Some((p, bytes)) if p == handle as usize => bytes,
            _ => match inst.serialize_fmu_state(f, &b.state) {
                Ok(bytes) => bytes,
                Err(s) => return s,
            },
        };
        if size < bytes.len() {
            let n = bytes.len();
            inst.serialize_cache = Some((handle as usize, bytes));
            return inst.refuse(f, format!("size = {size} is smaller than the serialized state ({n} bytes, see the serialized-state size function)"));
        }
        let Some(out) = (unsafe { slice_mut(out, bytes.len()) }) else {
            return inst.refuse(f, "serializedState is NULL");
        };
        out.copy_from_slice(&bytes);
        Status::Ok
    }

    pub(crate) unsafe fn deserialize(
        inst: &mut Instance,
        f: Function,
        bytes: *const u8,
        size: usize,
        handle: *mut Handle,
    ) -> Status {
        let Some(bytes) = (unsafe { slice(bytes, size) }) else {
            return inst.refuse(f, "serializedState is NULL");
        };
        let old = match unsafe { existing(inst, f, handle) } {
            Ok(o) => o,
            Err(s) => return s,
        };
        match inst.deserialize_fmu_state_as(f, bytes) {
            Ok(state) => {
                unsafe { store(inst, old, handle, state) };
                Status::Ok
            }
            Err(s) => s,
        }
    }

    /// Free the states the importer did not free (with the instance).
    pub(crate) unsafe fn free_all(inst: &mut Instance) {
        for s in std::mem::take(&mut inst.live_states) {
            drop(unsafe { Box::from_raw(s as *mut StateBox) });
        }
    }
}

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
