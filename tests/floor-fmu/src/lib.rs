//! The floor of the glue benchmarks: an FMI 2.0 Co-Simulation slave that does nothing but move
//! values. `fmi2SetReal`/`fmi2GetReal` copy between the caller's arrays and a fixed store by value
//! reference (an out-of-range reference is skipped, nothing else is checked), `fmi2DoStep` only
//! advances the time, and the other functions answer `fmi2OK` (or `fmi2Error` where they would have
//! to produce something). Packed with a real FMU's modelDescription.xml, it has that FMU's shape, so
//! a bench makes the same calls on both and prints our runtime's cost beside the cheapest the C ABI
//! allows (`tests/rust/glue.rs`).
#![allow(non_snake_case, clippy::missing_safety_doc)]

use std::ffi::c_void;

use fmi_sys::fmi2::*;

const N: usize = 128;

struct Slave {
    real: [f64; N],
    integer: [i32; N],
    boolean: [fmi2Boolean; N],
    time: f64,
}

const OK: fmi2Status = fmi2Status_fmi2OK;
const ERROR: fmi2Status = fmi2Status_fmi2Error;

macro_rules! checked {
    ($name:ident : $ty:ident) => {
        const _: $ty = Some($name);
    };
}

unsafe fn slave<'a>(c: fmi2Component) -> &'a mut Slave {
    unsafe { &mut *c.cast::<Slave>() }
}

/// Copies `n` values from `value` into `store` at the references `vr`.
unsafe fn put<T: Copy>(
    store: &mut [T; N],
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const T,
) {
    for i in 0..n {
        let (r, v) = unsafe { (*vr.add(i) as usize, *value.add(i)) };
        if let Some(s) = store.get_mut(r) {
            *s = v;
        }
    }
}

/// Copies `n` values of `store` at the references `vr` into `value`.
unsafe fn take<T: Copy>(store: &[T; N], vr: *const fmi2ValueReference, n: usize, value: *mut T) {
    for i in 0..n {
        let r = unsafe { *vr.add(i) as usize };
        if let Some(s) = store.get(r) {
            unsafe { *value.add(i) = *s };
        }
    }
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> fmi2String {
    c"default".as_ptr()
}
checked!(fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE);

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> fmi2String {
    c"2.0".as_ptr()
}
checked!(fmi2GetVersion: fmi2GetVersionTYPE);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    _: fmi2Component,
    _: fmi2Boolean,
    _: usize,
    _: *const fmi2String,
) -> fmi2Status {
    OK
}
checked!(fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    _: fmi2String,
    _: fmi2Type,
    _: fmi2String,
    _: fmi2String,
    _: *const fmi2CallbackFunctions,
    _: fmi2Boolean,
    _: fmi2Boolean,
) -> fmi2Component {
    Box::into_raw(Box::new(Slave {
        real: [0.0; N],
        integer: [0; N],
        boolean: [0; N],
        time: 0.0,
    }))
    .cast::<c_void>()
}
checked!(fmi2Instantiate: fmi2InstantiateTYPE);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    if !c.is_null() {
        drop(unsafe { Box::from_raw(c.cast::<Slave>()) });
    }
}
checked!(fmi2FreeInstance: fmi2FreeInstanceTYPE);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    _: fmi2Boolean,
    _: fmi2Real,
    start: fmi2Real,
    _: fmi2Boolean,
    _: fmi2Real,
) -> fmi2Status {
    unsafe { slave(c) }.time = start;
    OK
}
checked!(fmi2SetupExperiment: fmi2SetupExperimentTYPE);

macro_rules! answer_ok {
    ($($name:ident : $ty:ident),* $(,)?) => {$(
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(_: fmi2Component) -> fmi2Status {
            OK
        }
        checked!($name: $ty);
    )*};
}
answer_ok!(
    fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE,
    fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE,
    fmi2Terminate: fmi2TerminateTYPE,
    fmi2Reset: fmi2ResetTYPE,
    fmi2CancelStep: fmi2CancelStepTYPE,
);

macro_rules! values {
    ($get:ident : $get_ty:ident, $set:ident : $set_ty:ident, $t:ty, $field:ident) => {
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $get(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            value: *mut $t,
        ) -> fmi2Status {
            unsafe { take(&slave(c).$field, vr, n, value) };
            OK
        }
        checked!($get: $get_ty);

        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $set(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            value: *const $t,
        ) -> fmi2Status {
            unsafe { put(&mut slave(c).$field, vr, n, value) };
            OK
        }
        checked!($set: $set_ty);
    };
}
values!(fmi2GetReal: fmi2GetRealTYPE, fmi2SetReal: fmi2SetRealTYPE, fmi2Real, real);
values!(fmi2GetInteger: fmi2GetIntegerTYPE, fmi2SetInteger: fmi2SetIntegerTYPE, fmi2Integer, integer);
values!(fmi2GetBoolean: fmi2GetBooleanTYPE, fmi2SetBoolean: fmi2SetBooleanTYPE, fmi2Boolean, boolean);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    _: fmi2Component,
    _: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    for i in 0..n {
        unsafe { *value.add(i) = c"".as_ptr() };
    }
    OK
}
checked!(fmi2GetString: fmi2GetStringTYPE);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    _: fmi2Component,
    _: *const fmi2ValueReference,
    _: usize,
    _: *const fmi2String,
) -> fmi2Status {
    OK
}
checked!(fmi2SetString: fmi2SetStringTYPE);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    t: fmi2Real,
    h: fmi2Real,
    _: fmi2Boolean,
) -> fmi2Status {
    unsafe { slave(c) }.time = t + h;
    OK
}
checked!(fmi2DoStep: fmi2DoStepTYPE);

// What the floor cannot produce: FMU states, derivatives, status values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(_: fmi2Component, _: *mut fmi2FMUstate) -> fmi2Status {
    ERROR
}
checked!(fmi2GetFMUstate: fmi2GetFMUstateTYPE);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(_: fmi2Component, _: fmi2FMUstate) -> fmi2Status {
    ERROR
}
checked!(fmi2SetFMUstate: fmi2SetFMUstateTYPE);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(_: fmi2Component, _: *mut fmi2FMUstate) -> fmi2Status {
    OK
}
checked!(fmi2FreeFMUstate: fmi2FreeFMUstateTYPE);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    _: fmi2Component,
    _: fmi2FMUstate,
    _: *mut usize,
) -> fmi2Status {
    ERROR
}
checked!(fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    _: fmi2Component,
    _: fmi2FMUstate,
    _: *mut fmi2Byte,
    _: usize,
) -> fmi2Status {
    ERROR
}
checked!(fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    _: fmi2Component,
    _: *const fmi2Byte,
    _: usize,
    _: *mut fmi2FMUstate,
) -> fmi2Status {
    ERROR
}
checked!(fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    _: fmi2Component,
    _: *const fmi2ValueReference,
    _: usize,
    _: *const fmi2ValueReference,
    _: usize,
    _: *const fmi2Real,
    _: *mut fmi2Real,
) -> fmi2Status {
    ERROR
}
checked!(fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    _: fmi2Component,
    _: *const fmi2ValueReference,
    _: usize,
    _: *const fmi2Integer,
    _: *const fmi2Real,
) -> fmi2Status {
    ERROR
}
checked!(fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE);

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    _: fmi2Component,
    _: *const fmi2ValueReference,
    _: usize,
    _: *const fmi2Integer,
    _: *mut fmi2Real,
) -> fmi2Status {
    ERROR
}
checked!(fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE);

macro_rules! no_status {
    ($($name:ident : $ty:ident, $t:ty);* $(;)?) => {$(
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            _: fmi2Component,
            _: fmi2StatusKind,
            _: *mut $t,
        ) -> fmi2Status {
            ERROR
        }
        checked!($name: $ty);
    )*};
}
no_status!(
    fmi2GetStatus: fmi2GetStatusTYPE, fmi2Status;
    fmi2GetRealStatus: fmi2GetRealStatusTYPE, fmi2Real;
    fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE, fmi2Integer;
    fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE, fmi2Boolean;
    fmi2GetStringStatus: fmi2GetStringStatusTYPE, fmi2String;
);
