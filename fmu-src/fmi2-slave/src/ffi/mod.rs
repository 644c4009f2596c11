//! The C ABI: argument checks on raw pointers, the state-machine guard, and `catch_unwind` around
//! every call, so that a panic becomes `fmi2Fatal` with a message and never unwinds into the host.
//! The `export_fmi2!` macro wraps these functions into the 34 exported symbols.

mod lifecycle;
mod state;
mod status;
mod values;

pub use lifecycle::*;
pub use state::*;
pub use status::*;
pub use values::*;

use std::ffi::{CStr, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

use crate::instance::{Instance, LIVE_INSTANCE, Status};
use crate::logger::Category;
use crate::machine::{Api, Phase};
use crate::sys;

pub const TYPES_PLATFORM: &CStr = c"default";
pub const VERSION: &CStr = c"2.0";

fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(ToString::to_string)
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Resolve `c` to a live instance, check the state machine, run `f` under `catch_unwind`.
///
/// # Safety
/// `c` must be NULL or a pointer returned by `instantiate` and not yet freed.
unsafe fn guarded(
    c: sys::fmi2Component,
    api: Api,
    f: impl FnOnce(&mut Instance) -> Status,
) -> sys::fmi2Status {
    if c.is_null() {
        return Status::Error.raw();
    }
    // SAFETY: per the contract above; the magic catches most stale or foreign pointers.
    let inst = unsafe { &mut *c.cast::<Instance>() };
    if inst.magic != LIVE_INSTANCE {
        return Status::Error.raw();
    }
    if !api.allowed_in(inst.phase) {
        let allowed = api.allowed_states();
        let msg = if allowed.is_empty() {
            format!(
                "{} is not supported: this FMU never runs asynchronously",
                api.name()
            )
        } else {
            format!(
                "{} called in state {}; allowed in: {}",
                api.name(),
                inst.phase.standard_name(),
                allowed.join(", ")
            )
        };
        return inst.fail(Status::Error, &msg).raw();
    }
    if api != Api::DoStep {
        // fmi2DoStep traces itself, with its arguments.
        inst.trace(|| api.name().to_string());
    }
    match catch_unwind(AssertUnwindSafe(|| f(inst))) {
        Ok(status) => status.raw(),
        Err(payload) => {
            inst.phase = Phase::Fatal;
            let msg = format!(
                "{}: internal error (panic: {}); the instance can only be freed",
                api.name(),
                panic_text(payload.as_ref())
            );
            inst.log
                .log(sys::fmi2Status_fmi2Fatal, Category::Fatal, &msg);
            Status::Fatal.raw()
        }
    }
}

/// A slice from a C array; `n == 0` accepts NULL.
unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: the caller guarantees `n` readable elements at `p`.
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: the caller guarantees `n` writable elements at `p`.
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

/// The value-reference and value arrays of a get/set call, or the logged NULL-argument error.
unsafe fn arrays<'a, T>(
    inst: &Instance,
    api: Api,
    vr: *const u32,
    n: usize,
    value: *const T,
) -> Result<(&'a [u32], &'a [T]), Status> {
    let vrs = unsafe { slice(vr, n) }.ok_or_else(|| null_arg(inst, api, "vr"))?;
    let vals = unsafe { slice(value, n) }.ok_or_else(|| null_arg(inst, api, "value"))?;
    Ok((vrs, vals))
}

/// As [`arrays`], for the output array of a get call.
unsafe fn arrays_mut<'a, T>(
    inst: &Instance,
    api: Api,
    vr: *const u32,
    n: usize,
    value: *mut T,
) -> Result<(&'a [u32], &'a mut [T]), Status> {
    let vrs = unsafe { slice(vr, n) }.ok_or_else(|| null_arg(inst, api, "vr"))?;
    let vals = unsafe { slice_mut(value, n) }.ok_or_else(|| null_arg(inst, api, "value"))?;
    Ok((vrs, vals))
}

fn null_arg(inst: &Instance, api: Api, what: &str) -> Status {
    inst.fail(
        Status::Error,
        &format!("{}: argument '{what}' is NULL", api.name()),
    )
}

unsafe fn c_str<'a>(p: *const c_char) -> Option<&'a CStr> {
    // SAFETY: the caller passes NULL or a NUL-terminated string.
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) })
}
