//! `fmi2Get…Status`: which status kinds this FMU answers, and from which function.

use super::{guarded, null_arg};
use crate::instance::{Instance, Status};
use crate::machine::Api;
use crate::sys;

/// Status kinds of `fmi2Get*Status`.
fn status_kind_name(kind: sys::fmi2StatusKind) -> Option<&'static str> {
    match kind {
        sys::fmi2StatusKind_fmi2DoStepStatus => Some("fmi2DoStepStatus"),
        sys::fmi2StatusKind_fmi2PendingStatus => Some("fmi2PendingStatus"),
        sys::fmi2StatusKind_fmi2LastSuccessfulTime => Some("fmi2LastSuccessfulTime"),
        sys::fmi2StatusKind_fmi2Terminated => Some("fmi2Terminated"),
        _ => None,
    }
}

/// `value` is written only when the status kind is available from this function.
unsafe fn get_typed_status<T>(
    c: sys::fmi2Component,
    api: Api,
    kind: sys::fmi2StatusKind,
    value: *mut T,
    answer: impl FnOnce(&Instance, sys::fmi2StatusKind) -> Option<T>,
) -> sys::fmi2Status {
    unsafe {
        guarded(c, api, |inst| {
            if value.is_null() {
                return null_arg(inst, api, "value");
            }
            let Some(kind_name) = status_kind_name(kind) else {
                return inst.fail(
                    Status::Error,
                    &format!("{}: {kind} is not an fmi2StatusKind", api.name()),
                );
            };
            match answer(inst, kind) {
                Some(v) => {
                    *value = v;
                    Status::Ok
                }
                None => inst.fail(
                    Status::Discard,
                    &format!(
                        "{}: {kind_name} is not available from this function (this FMU never returns fmi2Pending)",
                        api.name()
                    ),
                ),
            }
        })
    }
}

/// # Safety
/// FMI 2.0 arguments.
pub unsafe fn get_status(
    c: sys::fmi2Component,
    kind: sys::fmi2StatusKind,
    value: *mut sys::fmi2Status,
) -> sys::fmi2Status {
    unsafe { get_typed_status(c, Api::GetStatus, kind, value, |_, _| None) }
}

/// # Safety
/// FMI 2.0 arguments.
pub unsafe fn get_real_status(
    c: sys::fmi2Component,
    kind: sys::fmi2StatusKind,
    value: *mut f64,
) -> sys::fmi2Status {
    unsafe {
        get_typed_status(c, Api::GetRealStatus, kind, value, |inst, k| {
            (k == sys::fmi2StatusKind_fmi2LastSuccessfulTime).then(|| inst.last_successful_time())
        })
    }
}

/// # Safety
/// FMI 2.0 arguments.
pub unsafe fn get_integer_status(
    c: sys::fmi2Component,
    kind: sys::fmi2StatusKind,
    value: *mut i32,
) -> sys::fmi2Status {
    unsafe { get_typed_status(c, Api::GetIntegerStatus, kind, value, |_, _| None) }
}

/// # Safety
/// FMI 2.0 arguments.
pub unsafe fn get_boolean_status(
    c: sys::fmi2Component,
    kind: sys::fmi2StatusKind,
    value: *mut sys::fmi2Boolean,
) -> sys::fmi2Status {
    // This FMU never asks the master to end the simulation.
    unsafe {
        get_typed_status(c, Api::GetBooleanStatus, kind, value, |_, k| {
            (k == sys::fmi2StatusKind_fmi2Terminated).then_some(0)
        })
    }
}

/// # Safety
/// FMI 2.0 arguments.
pub unsafe fn get_string_status(
    c: sys::fmi2Component,
    kind: sys::fmi2StatusKind,
    value: *mut sys::fmi2String,
) -> sys::fmi2Status {
    unsafe { get_typed_status(c, Api::GetStringStatus, kind, value, |_, _| None) }
}
