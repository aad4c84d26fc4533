//! Freeing an instance at the C boundary, shared by fmi2FreeInstance and fmi3FreeInstance.
#![allow(unsafe_code)]
#![allow(clippy::missing_safety_doc)]

use super::state_handles::free_all;
use super::{Function, Instance};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// fmi2FreeInstance and fmi3FreeInstance, given the component and how to reach its
/// instance and magic number: unless the instance's state forbids the call, free the states
/// the importer did not free, clear the magic (a second free of the same pointer is then
/// ignored while the memory is not reused) and drop the component. A panic is caught: the
/// function returns no status to report it by.
pub(crate) unsafe fn free_component<C>(
    component: *mut C,
    function: Function,
    parts: fn(&mut C) -> (&mut Instance, &mut u64),
) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let (inst, magic) = parts(unsafe { &mut *component });
        if inst.allowed(function).is_ok() {
            unsafe { free_all(inst) };
            *magic = 0;
            drop(unsafe { Box::from_raw(component) });
        }
    }));
}
