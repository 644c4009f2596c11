//! `fmi2Get…` and `fmi2Set…` for the four value types: the C types converted to the runtime's.

use std::ffi::CStr;

use super::{arrays, arrays_mut, c_str, guarded};
use crate::instance::{Scalar, SetCheck, Status};
use crate::machine::Api;
use crate::sys;

/// A C value type of the `fmi2Get…` functions and the runtime's value type it is read from.
trait Gettable: Copy {
    type Stored: Scalar;
    fn from_stored(x: Self::Stored) -> Self;
}

/// A C value type of the `fmi2Set…` functions: converted to the runtime's value type (the error
/// says why not), then checked and stored by the instance.
trait Settable: Copy {
    type Stored: SetCheck;
    fn to_stored(self) -> Result<Self::Stored, &'static str>;
}

macro_rules! same_type {
    ($($t:ty),*) => {$(
        impl Gettable for $t {
            type Stored = $t;
            fn from_stored(x: $t) -> $t {
                x
            }
        }

        impl Settable for $t {
            type Stored = $t;
            fn to_stored(self) -> Result<$t, &'static str> {
                Ok(self)
            }
        }
    )*};
}
same_type!(f64, i32);

/// `fmi2Boolean` is an `int`: read as 0/1, any non-zero value sets true.
#[derive(Clone, Copy)]
#[repr(transparent)]
struct CBool(sys::fmi2Boolean);

impl Gettable for CBool {
    type Stored = bool;
    fn from_stored(x: bool) -> CBool {
        CBool(sys::fmi2Boolean::from(x))
    }
}

impl Settable for CBool {
    type Stored = bool;
    fn to_stored(self) -> Result<bool, &'static str> {
        Ok(self.0 != 0)
    }
}

/// An `fmi2String` argument: NUL-terminated UTF-8.
#[derive(Clone, Copy)]
#[repr(transparent)]
struct CStringArg(sys::fmi2String);

impl Settable for CStringArg {
    type Stored = String;
    fn to_stored(self) -> Result<String, &'static str> {
        // SAFETY: the importer passes NULL or a NUL-terminated string (FMI 2.0 arguments).
        match unsafe { c_str(self.0) }.map(CStr::to_str) {
            Some(Ok(s)) => Ok(s.to_owned()),
            Some(Err(_)) => Err("is not valid UTF-8"),
            None => Err("is NULL"),
        }
    }
}

/// Every `fmi2Get…` but `fmi2GetString`: the values converted straight into the caller's array.
unsafe fn get_values<C: Gettable>(
    c: sys::fmi2Component,
    api: Api,
    vr: *const sys::fmi2ValueReference,
    n: usize,
    out: *mut C,
) -> sys::fmi2Status {
    unsafe {
        guarded(c, api, |inst| match arrays_mut(inst, api, vr, n, out) {
            Ok((vrs, out)) => inst.get(api.name(), vrs, out, C::from_stored),
            Err(s) => s,
        })
    }
}

/// Every `fmi2Set…`: the values converted, checked and stored by the instance (all or none).
unsafe fn set_values<C: Settable>(
    c: sys::fmi2Component,
    api: Api,
    vr: *const sys::fmi2ValueReference,
    n: usize,
    vals: *const C,
) -> sys::fmi2Status {
    unsafe {
        guarded(c, api, |inst| match arrays(inst, api, vr, n, vals) {
            Ok((vrs, vals)) => inst.set(api.name(), vrs, vals, C::to_stored),
            Err(s) => s,
        })
    }
}

/// # Safety
/// FMI 2.0 arguments: `n` elements at `vr` and `value`.
pub unsafe fn get_real(
    c: sys::fmi2Component,
    vr: *const u32,
    n: usize,
    value: *mut f64,
) -> sys::fmi2Status {
    unsafe { get_values(c, Api::GetReal, vr, n, value) }
}

/// # Safety
/// FMI 2.0 arguments: `n` elements at `vr` and `value`.
pub unsafe fn get_integer(
    c: sys::fmi2Component,
    vr: *const u32,
    n: usize,
    value: *mut i32,
) -> sys::fmi2Status {
    unsafe { get_values(c, Api::GetInteger, vr, n, value) }
}

/// # Safety
/// FMI 2.0 arguments: `n` elements at `vr` and `value`.
pub unsafe fn get_boolean(
    c: sys::fmi2Component,
    vr: *const u32,
    n: usize,
    value: *mut sys::fmi2Boolean,
) -> sys::fmi2Status {
    unsafe { get_values(c, Api::GetBoolean, vr, n, value.cast::<CBool>()) }
}

/// # Safety
/// FMI 2.0 arguments: `n` elements at `vr` and `value`; the strings stay valid until the next call.
pub unsafe fn get_string(
    c: sys::fmi2Component,
    vr: *const u32,
    n: usize,
    value: *mut sys::fmi2String,
) -> sys::fmi2Status {
    unsafe {
        guarded(c, Api::GetString, |inst| {
            let (vrs, out) = match arrays_mut(inst, Api::GetString, vr, n, value) {
                Ok(a) => a,
                Err(s) => return s,
            };
            if let Err(s) = inst.get_strings("fmi2GetString", vrs) {
                return s;
            }
            for (o, s) in out.iter_mut().zip(&inst.string_out) {
                *o = s.as_ptr();
            }
            Status::Ok
        })
    }
}

/// # Safety
/// FMI 2.0 arguments: `n` elements at `vr` and `value`.
pub unsafe fn set_real(
    c: sys::fmi2Component,
    vr: *const u32,
    n: usize,
    value: *const f64,
) -> sys::fmi2Status {
    unsafe { set_values(c, Api::SetReal, vr, n, value) }
}

/// # Safety
/// FMI 2.0 arguments: `n` elements at `vr` and `value`.
pub unsafe fn set_integer(
    c: sys::fmi2Component,
    vr: *const u32,
    n: usize,
    value: *const i32,
) -> sys::fmi2Status {
    unsafe { set_values(c, Api::SetInteger, vr, n, value) }
}

/// # Safety
/// FMI 2.0 arguments: `n` elements at `vr` and `value`.
pub unsafe fn set_boolean(
    c: sys::fmi2Component,
    vr: *const u32,
    n: usize,
    value: *const sys::fmi2Boolean,
) -> sys::fmi2Status {
    unsafe { set_values(c, Api::SetBoolean, vr, n, value.cast::<CBool>()) }
}

/// # Safety
/// FMI 2.0 arguments: `n` elements at `vr` and `value`, each a NUL-terminated string.
pub unsafe fn set_string(
    c: sys::fmi2Component,
    vr: *const u32,
    n: usize,
    value: *const sys::fmi2String,
) -> sys::fmi2Status {
    unsafe { set_values(c, Api::SetString, vr, n, value.cast::<CStringArg>()) }
}
