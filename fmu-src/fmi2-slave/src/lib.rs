//! A model-agnostic FMI 2.0 Co-Simulation slave runtime.
//!
//! A model implements [`Model`] (its variable table, start values, `do_step`, its state as serde
//! data); a cdylib lists its models in a registry and invokes [`export_fmi2!`], which exports all 34
//! FMI 2.0 common and co-simulation functions, each checked at compile time against its
//! `fmi2…TYPE` typedef from `fmi-sys`. The runtime owns instance creation (the model is picked by
//! `fmuGUID`), the standard's state machine, logging, value-reference dispatch with range checks,
//! FMU state get/set/serialize, `fmi2Reset`, the status getters and `catch_unwind` at every entry.
//! [`xml::model_description`] and [`docs::index_html`] generate the modelDescription.xml and the
//! documentation from the same table. [`variable_table!`] builds such a table from one list, numbering
//! the value references and defining a typed [`Var`] per variable; enumerated variables use a
//! [`SimpleType`]; a model sees values only (never which were written), and refuses
//! values with a [`ConfigError`] naming the FMU variable.

pub mod docs;
pub mod ffi;
pub mod guid;
mod instance;
pub mod library;
pub mod logger;
pub mod machine;
pub mod model;
mod registry;
mod snapshot;
pub mod table;
pub mod variables;
pub mod xml;

#[cfg(test)]
mod tests;

pub use fmi_sys::fmi2 as sys;
pub use instance::Status;
pub use model::{
    ConfigError, Experiment, InstanceContext, Log, Model, ModelError, Outcome, Values,
};
pub use registry::{ModelEntry, entry};
pub use table::Var;
pub use variables::{
    BaseType, Causality, DefaultExperiment, Initial, Item, Kind, ModelInfo, SimpleType, Unit,
    Variability, Variable,
};

/// Export the FMI 2.0 Co-Simulation API from this cdylib for the models in `$models`
/// (a `static [ModelEntry]`).
#[macro_export]
macro_rules! export_fmi2 {
    ($models:ident) => {
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        mod fmi2_exports {
            use $crate::ffi;
            use $crate::machine::Api;
            use $crate::sys::*;

            macro_rules! checked {
                ($name:ident : $ty:ident) => {
                    const _: $ty = Some($name);
                };
            }

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetTypesPlatform() -> fmi2String {
                ffi::TYPES_PLATFORM.as_ptr()
            }
            checked!(fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE);

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetVersion() -> fmi2String {
                ffi::VERSION.as_ptr()
            }
            checked!(fmi2GetVersion: fmi2GetVersionTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                on: fmi2Boolean,
                n: usize,
                cats: *const fmi2String,
            ) -> fmi2Status {
                unsafe { ffi::set_debug_logging(c, on, n, cats) }
            }
            checked!(fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: fmi2String,
                kind: fmi2Type,
                guid: fmi2String,
                resources: fmi2String,
                functions: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                logging_on: fmi2Boolean,
            ) -> fmi2Component {
                unsafe {
                    ffi::instantiate(
                        &super::$models,
                        name,
                        kind,
                        guid,
                        resources,
                        functions,
                        visible,
                        logging_on,
                    )
                }
            }
            checked!(fmi2Instantiate: fmi2InstantiateTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                unsafe { ffi::free_instance(c) }
            }
            checked!(fmi2FreeInstance: fmi2FreeInstanceTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                tol_defined: fmi2Boolean,
                tol: fmi2Real,
                start: fmi2Real,
                stop_defined: fmi2Boolean,
                stop: fmi2Real,
            ) -> fmi2Status {
                unsafe { ffi::setup_experiment(c, tol_defined, tol, start, stop_defined, stop) }
            }
            checked!(fmi2SetupExperiment: fmi2SetupExperimentTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                unsafe { ffi::enter_initialization_mode(c) }
            }
            checked!(fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                unsafe { ffi::exit_initialization_mode(c) }
            }
            checked!(fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                unsafe { ffi::terminate(c) }
            }
            checked!(fmi2Terminate: fmi2TerminateTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                unsafe { ffi::reset(c) }
            }
            checked!(fmi2Reset: fmi2ResetTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { ffi::get_real(c, vr, n, v) }
            }
            checked!(fmi2GetReal: fmi2GetRealTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                unsafe { ffi::get_integer(c, vr, n, v) }
            }
            checked!(fmi2GetInteger: fmi2GetIntegerTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                unsafe { ffi::get_boolean(c, vr, n, v) }
            }
            checked!(fmi2GetBoolean: fmi2GetBooleanTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2String,
            ) -> fmi2Status {
                unsafe { ffi::get_string(c, vr, n, v) }
            }
            checked!(fmi2GetString: fmi2GetStringTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Real,
            ) -> fmi2Status {
                unsafe { ffi::set_real(c, vr, n, v) }
            }
            checked!(fmi2SetReal: fmi2SetRealTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Integer,
            ) -> fmi2Status {
                unsafe { ffi::set_integer(c, vr, n, v) }
            }
            checked!(fmi2SetInteger: fmi2SetIntegerTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Boolean,
            ) -> fmi2Status {
                unsafe { ffi::set_boolean(c, vr, n, v) }
            }
            checked!(fmi2SetBoolean: fmi2SetBooleanTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2String,
            ) -> fmi2Status {
                unsafe { ffi::set_string(c, vr, n, v) }
            }
            checked!(fmi2SetString: fmi2SetStringTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: fmi2Component,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { ffi::get_fmu_state(c, s) }
            }
            checked!(fmi2GetFMUstate: fmi2GetFMUstateTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status {
                unsafe { ffi::set_fmu_state(c, s) }
            }
            checked!(fmi2SetFMUstate: fmi2SetFMUstateTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: fmi2Component,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { ffi::free_fmu_state(c, s) }
            }
            checked!(fmi2FreeFMUstate: fmi2FreeFMUstateTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                s: fmi2FMUstate,
                size: *mut usize,
            ) -> fmi2Status {
                unsafe { ffi::serialized_fmu_state_size(c, s, size) }
            }
            checked!(fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
                bytes: *mut fmi2Byte,
                size: usize,
            ) -> fmi2Status {
                unsafe { ffi::serialize_fmu_state(c, s, bytes, size) }
            }
            checked!(fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                bytes: *const fmi2Byte,
                size: usize,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { ffi::deserialize_fmu_state(c, bytes, size, s) }
            }
            checked!(fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                _unknown: *const fmi2ValueReference,
                _n_unknown: usize,
                _known: *const fmi2ValueReference,
                _n_known: usize,
                _dv_known: *const fmi2Real,
                _dv_unknown: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe {
                    ffi::unsupported(
                        c,
                        Api::GetDirectionalDerivative,
                        "providesDirectionalDerivative=false",
                    )
                }
            }
            checked!(fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _order: *const fmi2Integer,
                _v: *const fmi2Real,
            ) -> fmi2Status {
                unsafe { ffi::unsupported(c, Api::SetRealInputDerivatives, "canInterpolateInputs=false") }
            }
            checked!(fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _order: *const fmi2Integer,
                _v: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { ffi::unsupported(c, Api::GetRealOutputDerivatives, "maxOutputDerivativeOrder=0") }
            }
            checked!(fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                t: fmi2Real,
                h: fmi2Real,
                no_set_prior: fmi2Boolean,
            ) -> fmi2Status {
                unsafe { ffi::do_step(c, t, h, no_set_prior) }
            }
            checked!(fmi2DoStep: fmi2DoStepTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                unsafe { ffi::cancel_step(c) }
            }
            checked!(fmi2CancelStep: fmi2CancelStepTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Status,
            ) -> fmi2Status {
                unsafe { ffi::get_status(c, k, v) }
            }
            checked!(fmi2GetStatus: fmi2GetStatusTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { ffi::get_real_status(c, k, v) }
            }
            checked!(fmi2GetRealStatus: fmi2GetRealStatusTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                unsafe { ffi::get_integer_status(c, k, v) }
            }
            checked!(fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                unsafe { ffi::get_boolean_status(c, k, v) }
            }
            checked!(fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE);

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2String,
            ) -> fmi2Status {
                unsafe { ffi::get_string_status(c, k, v) }
            }
            checked!(fmi2GetStringStatus: fmi2GetStringStatusTYPE);

            /// Frees what the models kept for the library's life when it is unloaded
            /// (`$crate::library`).
            extern "C" fn release_at_unload() {
                // Nothing may unwind out of a finaliser.
                let _ = std::panic::catch_unwind($crate::library::release);
            }
            #[cfg(target_os = "linux")]
            #[used]
            #[unsafe(link_section = ".fini_array")]
            static RELEASE_AT_UNLOAD: extern "C" fn() = release_at_unload;
        }
    };
}

/// The 34 exported function names, for tests and documentation.
pub const EXPORTED_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];
