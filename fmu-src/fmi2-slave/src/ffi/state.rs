//! FMU states: get, set, free, and their serialised form.

use super::{guarded, null_arg, slice};
use crate::instance::{Instance, Status};
use crate::machine::Api;
use crate::snapshot::{LIVE_STATE, StateBox};
use crate::sys;

/// # Safety
/// FMI 2.0 arguments.
pub unsafe fn get_fmu_state(
    c: sys::fmi2Component,
    state: *mut sys::fmi2FMUstate,
) -> sys::fmi2Status {
    unsafe {
        guarded(c, Api::GetFMUstate, |inst| {
            if state.is_null() {
                return null_arg(inst, Api::GetFMUstate, "FMUstate");
            }
            let new = inst.save_state();
            store_state(inst, Api::GetFMUstate, state, new)
        })
    }
}

/// `new` into `*state`: a new state when it is NULL, in place when it is a live state of this FMU.
///
/// # Safety
/// `state` is non-NULL and writable.
unsafe fn store_state(
    inst: &Instance,
    api: Api,
    state: *mut sys::fmi2FMUstate,
    new: StateBox,
) -> Status {
    // SAFETY: per the contract; `*state` is NULL or was created by this module unless the host
    // passes garbage, which the magic catches.
    let existing = unsafe { *state }.cast::<StateBox>();
    if existing.is_null() {
        unsafe { *state = Box::into_raw(Box::new(new)) as sys::fmi2FMUstate };
    } else if unsafe { (*existing).magic } == LIVE_STATE {
        unsafe { *existing = new };
    } else {
        return inst.fail(
            Status::Error,
            &format!(
                "{}: *FMUstate is neither NULL nor a state of this FMU",
                api.name()
            ),
        );
    }
    Status::Ok
}

/// A live state behind `s`, or a logged error.
unsafe fn state_ref<'a>(
    inst: &Instance,
    api: Api,
    s: sys::fmi2FMUstate,
) -> Result<&'a StateBox, Status> {
    if s.is_null() {
        return Err(null_arg(inst, api, "FMUstate"));
    }
    // SAFETY: non-NULL, created by `get_fmu_state`/`deserialize` unless the host passes garbage.
    let st = unsafe { &*(s as *const StateBox) };
    if st.magic != LIVE_STATE {
        return Err(inst.fail(
            Status::Error,
            &format!("{}: FMUstate is not a live state of this FMU", api.name()),
        ));
    }
    Ok(st)
}

/// # Safety
/// FMI 2.0 arguments.
pub unsafe fn set_fmu_state(c: sys::fmi2Component, state: sys::fmi2FMUstate) -> sys::fmi2Status {
    unsafe {
        guarded(c, Api::SetFMUstate, |inst| {
            match state_ref(inst, Api::SetFMUstate, state) {
                Ok(s) => inst.restore_state(s),
                Err(e) => e,
            }
        })
    }
}

/// # Safety
/// FMI 2.0 arguments.
pub unsafe fn free_fmu_state(
    c: sys::fmi2Component,
    state: *mut sys::fmi2FMUstate,
) -> sys::fmi2Status {
    unsafe {
        guarded(c, Api::FreeFMUstate, |inst| {
            if state.is_null() {
                return null_arg(inst, Api::FreeFMUstate, "FMUstate");
            }
            if (*state).is_null() {
                return Status::Ok;
            }
            if let Err(e) = state_ref(inst, Api::FreeFMUstate, *state) {
                return e;
            }
            let mut b = Box::from_raw((*state).cast::<StateBox>());
            b.magic = 0;
            drop(b);
            *state = std::ptr::null_mut();
            Status::Ok
        })
    }
}

/// # Safety
/// FMI 2.0 arguments.
pub unsafe fn serialized_fmu_state_size(
    c: sys::fmi2Component,
    state: sys::fmi2FMUstate,
    size: *mut usize,
) -> sys::fmi2Status {
    unsafe {
        guarded(c, Api::SerializedFMUstateSize, |inst| {
            if size.is_null() {
                return null_arg(inst, Api::SerializedFMUstateSize, "size");
            }
            let s = match state_ref(inst, Api::SerializedFMUstateSize, state) {
                Ok(s) => s,
                Err(e) => return e,
            };
            match inst.serialize_state(s) {
                Ok(bytes) => {
                    *size = bytes.len();
                    Status::Ok
                }
                Err(e) => e,
            }
        })
    }
}

/// # Safety
/// FMI 2.0 arguments: `size` writable bytes at `bytes`.
pub unsafe fn serialize_fmu_state(
    c: sys::fmi2Component,
    state: sys::fmi2FMUstate,
    bytes: *mut sys::fmi2Byte,
    size: usize,
) -> sys::fmi2Status {
    unsafe {
        guarded(c, Api::SerializeFMUstate, |inst| {
            let s = match state_ref(inst, Api::SerializeFMUstate, state) {
                Ok(s) => s,
                Err(e) => return e,
            };
            let data = match inst.serialize_state(s) {
                Ok(d) => d,
                Err(e) => return e,
            };
            if bytes.is_null() {
                return null_arg(inst, Api::SerializeFMUstate, "serializedState");
            }
            if size < data.len() {
                return inst.fail(
                    Status::Error,
                    &format!(
                        "fmi2SerializeFMUstate: buffer of {size} bytes is smaller than the {} bytes needed (ask fmi2SerializedFMUstateSize)",
                        data.len()
                    ),
                );
            }
            std::ptr::copy_nonoverlapping(data.as_ptr(), bytes.cast::<u8>(), data.len());
            Status::Ok
        })
    }
}

/// # Safety
/// FMI 2.0 arguments: `size` readable bytes at `bytes`.
pub unsafe fn deserialize_fmu_state(
    c: sys::fmi2Component,
    bytes: *const sys::fmi2Byte,
    size: usize,
    state: *mut sys::fmi2FMUstate,
) -> sys::fmi2Status {
    unsafe {
        guarded(c, Api::DeSerializeFMUstate, |inst| {
            if state.is_null() {
                return null_arg(inst, Api::DeSerializeFMUstate, "FMUstate");
            }
            let Some(data) = slice(bytes.cast::<u8>(), size) else {
                return null_arg(inst, Api::DeSerializeFMUstate, "serializedState");
            };
            let new = match inst.deserialize_state(data) {
                Ok(s) => s,
                Err(e) => return e,
            };
            store_state(inst, Api::DeSerializeFMUstate, state, new)
        })
    }
}
