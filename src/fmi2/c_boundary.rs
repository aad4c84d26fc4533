//! The pieces of the C boundary that both standards' exported functions share
//! (`crate::fmi2::ffi`, `crate::fmi3::ffi`): the panic guard ([`guarded`]), the pointer
//! checks ([`slice`], [`slice_mut`], [`require`]) and C strings.
#![allow(unsafe_code)]
#![allow(clippy::missing_safety_doc)]

use super::{Function, Instance, Status};
use std::ffi::CString;
use std::panic::{catch_unwind, AssertUnwindSafe};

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
