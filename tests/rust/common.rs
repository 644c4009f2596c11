//! Shared helpers of the integration tests: where the packed FMUs are, an importer-side logger
//! that captures what the FMU logged, and raw access to the C ABI of an extracted FMU.

use std::ffi::CString;
use std::path::PathBuf;
use std::sync::{Mutex, Once, OnceLock};

pub mod glue;

use fmi::fmi2::binding::{self, Fmi2Binding};
use fmi::fmi2::import::Fmi2Import;
use fmi::traits::FmiImport;

/// The packed FMUs: `$MR_SEAT_DIST` when set (a folder packed beforehand, e.g. by `tests/run`), else
/// packed from the current code once per test process into `target/test-dist/` by
/// `cargo run --release -p export -- --out target/test-dist`.
pub fn dist_dir() -> PathBuf {
    static DIST: OnceLock<PathBuf> = OnceLock::new();
    DIST.get_or_init(|| {
        if let Some(d) = std::env::var_os("MR_SEAT_DIST") {
            return PathBuf::from(d);
        }
        let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
        let out = root.join("target/test-dist");
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let status = std::process::Command::new(cargo)
            .args(["run", "--release", "-q", "-p", "export", "--", "--out"])
            .arg(&out)
            .current_dir(&root)
            .status()
            .expect("running cargo run -p export");
        assert!(status.success(), "packing the FMUs failed ({status})");
        out
    })
    .clone()
}

/// The model identifiers of every FMU `export` packs, in the order of `mr_seat_fmu::MODELS` (one
/// FMU per entry): the list the guard suites (api_misuse, fuzz_api, threads, determinism, the
/// memory example under valgrind) run over, so that a model added to `MODELS` joins them. Each
/// is loaded through [`fmu_path`], so a dist without one of them fails.
pub fn fmus() -> Vec<&'static str> {
    mr_seat_fmu::MODELS
        .iter()
        .map(|e| (e.info)().identifier)
        .collect()
}

/// A legal input and step size that the model cannot complete: `fmi2DoStep` returns fmi2Discard
/// with a message containing `message`, and the instance is in stepFailed.
#[derive(Clone, Copy, Debug)]
pub struct FailingStep {
    pub input: &'static str,
    pub value: f64,
    pub h: f64,
    pub message: &'static str,
}

/// What the guard suites need to know about an FMU beyond its modelDescription.xml. An FMU that
/// [`FACTS`] does not list has none of these (a new FMU joins the suites with that default).
#[derive(Clone, Copy, Debug, Default)]
pub struct Facts {
    /// How to reach stepFailed through the API, when the model can fail a step at all.
    pub failing_step: Option<FailingStep>,
    /// Outputs bounded by a variable: `(output, lower bound, variable holding the upper bound)`.
    pub bounded_outputs: &'static [(&'static str, f64, &'static str)],
    /// Real parameters that make a run of a few steps cheap, for the checks that make many short
    /// runs (the memory check under valgrind): `(parameter, value)`.
    pub short_run: &'static [(&'static str, f64)],
}

/// The per-FMU facts, in one place.
/// - MRDamper: a stroke velocity of 1 km/s makes Eq. 4 so stiff that a 1 s step exhausts the
///   integrator's substep budget (fmi2Discard). It is the only model that can fail a step:
///   SeatController only refuses a non-positive step (which the runtime refuses first) and holds
///   its sample with fmi2Warning otherwise; SeatCab's step is exact and its only step failure, a
///   step past the generated road, is a model error (fmi2Error), not stepFailed.
/// - SeatController: the commanded current stays in [0, I_max in use].
/// - SeatCab: a generated road of 1 s sampled at 100 Hz instead of 60 s at 1 kHz (the FFT of the
///   generator spans at least 4 / (n_min dx) samples, dx = speed / rate: 60 ms at 1 kHz, valgrind's
///   memcheck ~40 times that).
pub const FACTS: &[(&str, Facts)] = &[
    (
        "MRDamper",
        Facts {
            failing_step: Some(FailingStep {
                input: "stroke_velocity",
                value: 1e3,
                h: 1.0,
                message: "substeps",
            }),
            bounded_outputs: &[],
            short_run: &[],
        },
    ),
    (
        "SeatController",
        Facts {
            failing_step: None,
            bounded_outputs: &[("current", 0.0, "I_max_in_use")],
            short_run: &[],
        },
    ),
    (
        "SeatCab",
        Facts {
            failing_step: None,
            bounded_outputs: &[],
            short_run: &[("road_duration", 1.0), ("road_rate", 100.0)],
        },
    ),
];

/// The facts of the FMU `id` (the default when [`FACTS`] does not list it); every FMU [`FACTS`]
/// lists must be packed.
pub fn facts(id: &str) -> Facts {
    let packed = fmus();
    for (listed, _) in FACTS {
        assert!(
            packed.contains(listed),
            "FACTS lists {listed}, which is not a packed FMU ({packed:?})"
        );
    }
    FACTS
        .iter()
        .find(|f| f.0 == id)
        .map_or_else(Facts::default, |f| f.1)
}

/// The packed FMU of `id`.
pub fn fmu_path(id: &str) -> PathBuf {
    let p = dist_dir().join(format!("{id}.fmu"));
    assert!(p.is_file(), "{} is missing", p.display());
    p
}

/// Import (unzip and parse) the FMU of `id` with the `fmi` crate.
pub fn import(id: &str) -> Fmi2Import {
    fmi::import::from_path(fmu_path(id)).expect("the fmi crate imports the FMU")
}

static MESSAGES: Mutex<Vec<(String, String)>> = Mutex::new(Vec::new());

struct Capture;

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, r: &log::Record) {
        MESSAGES
            .lock()
            .unwrap()
            .push((r.target().to_string(), r.args().to_string()));
    }
    fn flush(&self) {}
}

/// Route what FMUs log (through fmi-sys' C logger and the `log` crate) into a buffer.
pub fn capture_logs() {
    static INIT: Once = Once::new();
    INIT.call_once(|| {
        log::set_logger(&Capture).expect("one logger per test binary");
        log::set_max_level(log::LevelFilter::Trace);
    });
}

/// Messages logged by the instance called `name` (the FMU logs with its instance name).
pub fn messages(name: &str) -> Vec<String> {
    MESSAGES
        .lock()
        .unwrap()
        .iter()
        .filter(|m| m.0 == name)
        .map(|m| m.1.clone())
        .collect()
}

/// An FMU's shared library loaded directly, for calls the importer API does not allow.
pub struct Raw {
    pub lib: Fmi2Binding,
    pub guid: CString,
    pub resources: CString,
    _import: Fmi2Import,
}

impl Raw {
    pub fn load(id: &str) -> Raw {
        capture_logs();
        let import = import(id);
        let lib = import.binding(id).expect("the shared library loads");
        Raw {
            lib,
            guid: CString::new(import.model_description().guid.clone()).unwrap(),
            resources: CString::new(import.canonical_resource_path_string()).unwrap(),
            _import: import,
        }
    }

    pub fn callbacks() -> binding::fmi2CallbackFunctions {
        binding::fmi2CallbackFunctions {
            logger: Some(binding::logger::callback_logger_handler),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        }
    }

    /// `fmi2Instantiate` as Co-Simulation with this FMU's GUID; NULL on refusal.
    pub fn instantiate(&self, name: &str) -> binding::fmi2Component {
        let cb = Self::callbacks();
        let n = CString::new(name).unwrap();
        unsafe {
            self.lib.fmi2Instantiate(
                n.as_ptr(),
                binding::fmi2Type_fmi2CoSimulation,
                self.guid.as_ptr(),
                self.resources.as_ptr(),
                &cb,
                0,
                0,
            )
        }
    }
}

/// An instance on the raw C ABI, freed on drop, with the calls the bad-input tests share.
pub struct Instance {
    pub raw: Raw,
    pub c: binding::fmi2Component,
    pub name: String,
}

impl Instance {
    /// An instance of `id`'s FMU called `name` (the name the captured log is read by).
    pub fn new(id: &str, name: &str) -> Instance {
        let raw = Raw::load(id);
        let c = raw.instantiate(name);
        assert!(!c.is_null(), "{:?}", messages(name));
        Instance {
            raw,
            c,
            name: name.into(),
        }
    }

    /// `fmi2SetReal` of one variable.
    pub fn set(&self, vr: u32, x: f64) -> u32 {
        unsafe { self.raw.lib.fmi2SetReal(self.c, &vr, 1, &x) }
    }

    /// The call returned fmi2Error and the last logged message contains every word.
    pub fn expect_error(&self, status: u32, words: &[&str]) {
        assert_eq!(
            status,
            binding::fmi2Status_fmi2Error,
            "{:?}",
            messages(&self.name)
        );
        let m = messages(&self.name).pop().unwrap_or_default();
        for w in words {
            assert!(m.contains(w), "message '{m}' lacks '{w}'");
        }
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        unsafe { self.raw.lib.fmi2FreeInstance(self.c) };
    }
}
