//! The FMU-state handles of both C boundaries (fmi2FMUstate = fmi3FMUState = `void*`):
//! the state functions of both standards on a handle, `f` the calling function's token.
//! A handle is looked up among the states the instance handed out before it is read (a
//! wild pointer is never dereferenced); the instance frees the states its importer did not.
#![allow(unsafe_code)]
#![allow(clippy::missing_safety_doc)]

use super::c_boundary::{slice, slice_mut};
use super::{FmuState, Function, Instance, Status};
use std::ffi::c_void;

type Handle = *mut c_void;

const STATE_MAGIC: u64 = 0x4750_4d50_5354_4154; // "GPMPSTAT"

/// What an FMU state handle (fmi2FMUstate, fmi3FMUState) points at.
struct StateBox {
    magic: u64,
    state: FmuState,
}

/// The state behind a handle, if it is one that this instance handed out and has not
/// freed (the pointer is looked up before it is read: a wild pointer is never dereferenced).
unsafe fn state_ref<'a>(inst: &Instance, s: Handle) -> Option<&'a mut StateBox> {
    if s.is_null() || !inst.live_states.contains(&(s as usize)) {
        return None;
    }
    let b = s as *mut StateBox;
    if unsafe { (*b).magic } != STATE_MAGIC {
        return None;
    }
    Some(unsafe { &mut *b })
}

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
    state: FmuState,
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
