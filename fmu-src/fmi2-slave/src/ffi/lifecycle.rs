//! Instance life cycle: `fmi2Instantiate` (model picked by GUID), `fmi2FreeInstance`, logging,
//! experiment set-up, the mode changes, `fmi2DoStep` and the refused optional functions.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

use super::{c_str, guarded, null_arg, panic_text, slice};
use crate::instance::{Instance, Status};
use crate::logger::{Category, Logger};
use crate::machine::Api;
use crate::model::{Experiment, InstanceContext};
use crate::registry::ModelEntry;
use crate::sys;

/// The folder of a `file:` resource URI (`file:///a/b`, `file:/a/b`, percent-escapes decoded).
fn resource_dir(uri: &str) -> Option<PathBuf> {
    let rest = uri
        .strip_prefix("file://")
        .or_else(|| uri.strip_prefix("file:"))?;
    let path = rest.strip_prefix("localhost").unwrap_or(rest);
    let bytes = path.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            let hex = std::str::from_utf8(&bytes[i + 1..i + 3]).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    let dir = PathBuf::from(String::from_utf8(out).ok()?);
    dir.is_dir().then_some(dir)
}

/// `fmi2Instantiate`: pick the model by GUID, refuse what cannot work, log why.
///
/// # Safety
/// Arguments as in the FMI 2.0 standard; strings NUL-terminated or NULL.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate(
    models: &'static [ModelEntry],
    instance_name: sys::fmi2String,
    fmu_type: sys::fmi2Type,
    guid: sys::fmi2String,
    resource_location: sys::fmi2String,
    functions: *const sys::fmi2CallbackFunctions,
    _visible: sys::fmi2Boolean,
    logging_on: sys::fmi2Boolean,
) -> sys::fmi2Component {
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    // SAFETY: non-NULL, points to the importer's callback struct; copied, not kept.
    let cb = unsafe { *functions };
    let name = unsafe { c_str(instance_name) }
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let log = Logger::new(cb.logger, cb.componentEnvironment, &name, logging_on != 0);
    let refuse = |log: &Logger, msg: &str| {
        log.log(
            sys::fmi2Status_fmi2Error,
            Category::Error,
            &format!("fmi2Instantiate: {msg}"),
        );
        std::ptr::null_mut()
    };
    if cb.logger.is_none() {
        return std::ptr::null_mut();
    }
    if name.is_empty() {
        return refuse(&log, "instanceName is NULL or empty");
    }
    if fmu_type != sys::fmi2Type_fmi2CoSimulation {
        return refuse(
            &log,
            "this FMU supports Co-Simulation only (fmuType must be fmi2CoSimulation)",
        );
    }
    let Some(guid) = (unsafe { c_str(guid) }).and_then(|g| g.to_str().ok()) else {
        return refuse(&log, "fmuGUID is NULL or not UTF-8");
    };
    if crate::library::released() {
        return refuse(&log, "the library is being unloaded");
    }
    let result = catch_unwind(AssertUnwindSafe(|| {
        let Some(entry) = models.iter().find(|e| crate::guid::of((e.info)()) == guid) else {
            let known: Vec<String> = models
                .iter()
                .map(|e| format!("{} {}", (e.info)().identifier, crate::guid::of((e.info)())))
                .collect();
            return Err((
                log,
                format!(
                    "unknown fmuGUID {guid}: this binary serves {}; is the modelDescription.xml from another build?",
                    known.join(", ")
                ),
            ));
        };
        if let Err(e) = (entry.info)().check() {
            return Err((
                log,
                format!("the model's variable table is inconsistent: {e}"),
            ));
        }
        let resource_dir = unsafe { c_str(resource_location) }
            .and_then(|s| s.to_str().ok())
            .and_then(resource_dir);
        let ctx = InstanceContext {
            instance_name: name.clone(),
            resource_dir,
        };
        Instance::new(entry, guid.to_owned(), ctx, log)
    }));
    match result {
        Ok(Ok(inst)) => {
            crate::library::instance_created();
            inst.event(&format!("instantiated ({guid})"));
            Box::into_raw(inst) as sys::fmi2Component
        }
        Ok(Err((log, msg))) => refuse(&log, &msg),
        Err(payload) => {
            let log = Logger::new(cb.logger, cb.componentEnvironment, &name, true);
            log.log(
                sys::fmi2Status_fmi2Fatal,
                Category::Fatal,
                &format!(
                    "fmi2Instantiate: internal error (panic: {})",
                    panic_text(payload.as_ref())
                ),
            );
            std::ptr::null_mut()
        }
    }
}

/// # Safety
/// `c` is NULL or a live instance; after the call it is dangling.
pub unsafe fn free_instance(c: sys::fmi2Component) {
    let mut freed = false;
    let _ = unsafe {
        guarded(c, Api::FreeInstance, |inst| {
            inst.magic = 0;
            freed = true;
            Status::Ok
        })
    };
    if freed {
        // SAFETY: `guarded` found this a live instance (and this call retired it), so it came from
        // `Box::into_raw` in `instantiate` and is freed exactly once.
        drop(unsafe { Box::from_raw(c.cast::<Instance>()) });
        crate::library::instance_freed();
    }
}

/// # Safety
/// FMI 2.0 arguments.
pub unsafe fn set_debug_logging(
    c: sys::fmi2Component,
    on: sys::fmi2Boolean,
    n: usize,
    categories: *const sys::fmi2String,
) -> sys::fmi2Status {
    unsafe {
        guarded(c, Api::SetDebugLogging, |inst| {
            let Some(cats) = slice(categories, n) else {
                return null_arg(inst, Api::SetDebugLogging, "categories");
            };
            let mut names = Vec::with_capacity(n);
            for &p in cats {
                match c_str(p).and_then(|s| s.to_str().ok()) {
                    Some(s) => names.push(s),
                    None => return null_arg(inst, Api::SetDebugLogging, "categories[i]"),
                }
            }
            match inst.log.set_debug_logging(on != 0, &names) {
                Ok(()) => Status::Ok,
                Err(e) => inst.fail(Status::Error, &format!("fmi2SetDebugLogging: {e}")),
            }
        })
    }
}

/// # Safety
/// FMI 2.0 arguments.
pub unsafe fn setup_experiment(
    c: sys::fmi2Component,
    tolerance_defined: sys::fmi2Boolean,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: sys::fmi2Boolean,
    stop_time: f64,
) -> sys::fmi2Status {
    unsafe {
        guarded(c, Api::SetupExperiment, |inst| {
            inst.setup_experiment(Experiment {
                tolerance: (tolerance_defined != 0).then_some(tolerance),
                start_time,
                stop_time: (stop_time_defined != 0).then_some(stop_time),
            })
        })
    }
}

macro_rules! simple {
    ($(#[$m:meta])* $fn:ident, $api:ident, $method:ident) => {
        $(#[$m])*
        /// # Safety
        /// `c` is NULL or a live instance.
        pub unsafe fn $fn(c: sys::fmi2Component) -> sys::fmi2Status {
            unsafe { guarded(c, Api::$api, |inst| inst.$method()) }
        }
    };
}

simple!(
    enter_initialization_mode,
    EnterInitializationMode,
    enter_initialization_mode
);
simple!(
    exit_initialization_mode,
    ExitInitializationMode,
    exit_initialization_mode
);
simple!(terminate, Terminate, terminate);
simple!(reset, Reset, reset);

/// # Safety
/// FMI 2.0 arguments.
pub unsafe fn do_step(
    c: sys::fmi2Component,
    t: f64,
    h: f64,
    _no_set_prior: sys::fmi2Boolean,
) -> sys::fmi2Status {
    unsafe {
        guarded(c, Api::DoStep, |inst| {
            inst.trace(|| format!("fmi2DoStep(t = {t}, h = {h})"));
            inst.do_step(t, h)
        })
    }
}

/// # Safety
/// `c` is NULL or a live instance.
pub unsafe fn cancel_step(c: sys::fmi2Component) -> sys::fmi2Status {
    // The state table allows it in no state this FMU can be in.
    unsafe { guarded(c, Api::CancelStep, |_| Status::Error) }
}

/// Functions whose capability flag is false: the state is checked, then a clear refusal.
///
/// # Safety
/// `c` is NULL or a live instance.
pub unsafe fn unsupported(c: sys::fmi2Component, api: Api, flag: &str) -> sys::fmi2Status {
    unsafe {
        guarded(c, api, |inst| {
            inst.fail(
                Status::Error,
                &format!("{} is not supported by this FMU ({flag})", api.name()),
            )
        })
    }
}
