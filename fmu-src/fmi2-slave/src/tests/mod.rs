//! Runtime tests on a small model (a first-order lag y' = (u − y)/T, exact over a step), through the
//! safe instance layer and through the C-ABI functions of `ffi`.

mod abi;
mod description;
mod fmu_state;

use std::ffi::{CStr, CString};
use std::sync::{Mutex, Once};

use serde::{Deserialize, Serialize};

use crate::ffi;
use crate::model::*;
use crate::registry::{ModelEntry, entry};
use crate::sys;
use crate::variables::*;

const FEEDTHROUGH: f64 = 0.5;
const PANIC_INPUT: f64 = -12345.0;
/// An input for which the lag's output overflows (a model pushed outside its range).
const OVERFLOW_INPUT: f64 = 4242.0;
/// An input for which the model writes `-0` to its output.
const NEGATIVE_ZERO_INPUT: f64 = 2121.0;

struct Lag {
    y: f64,
}

#[derive(Clone, Serialize, Deserialize)]
struct LagState {
    y: f64,
}

static DIRECTION: SimpleType = SimpleType {
    name: "Direction",
    description: "Sign of the input the lag follows",
    items: &[
        Item::new("reverse", -1, "the lag follows -u"),
        Item::new("forward", 1, "the lag follows u"),
    ],
};

static VARS: [Variable; 7] = [
    Variable::real("u", 0)
        .describe("input")
        .input()
        .start_real(0.0)
        .unit("m"),
    Variable::real("y", 1)
        .describe("output")
        .output(&["u"])
        .unit("m"),
    Variable::real("state", 3)
        .describe("the lag state, no direct feedthrough")
        .output(&[])
        .unit("m"),
    Variable::real("T", 2)
        .describe("time constant")
        .tunable_parameter()
        .start_real(1.0)
        .min_real(1e-3)
        .unit("s"),
    Variable::integer("mode", 0)
        .describe("fixed integer")
        .fixed_parameter()
        .start_integer(1)
        .range_integer(0, 3),
    Variable::enumeration("direction", 1, &DIRECTION)
        .describe("which way the lag follows the input")
        .fixed_parameter()
        .start_integer(1),
    Variable::string("label", 0)
        .describe("a string parameter")
        .fixed_parameter()
        .start_string("lag"),
];

static UNITS: [Unit; 3] = [
    Unit::si("m", 0, 1, 0, 0),
    Unit::si("s", 0, 0, 1, 0),
    Unit::si("rad/s", 0, 0, -1, 0).rad(1),
];

static INFO: ModelInfo = ModelInfo {
    identifier: "Lag",
    description: "first-order lag",
    version: "1",
    variables: &VARS,
    units: &UNITS,
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 1.0,
        step_size: 0.01,
        tolerance: None,
    },
    documentation_html: "",
    resources: &[],
};

impl Lag {
    fn write_outputs(&self, v: &mut Values) {
        v.real[1] = self.y + FEEDTHROUGH * input(v);
        v.real[3] = self.y;
        if v.real[0] == OVERFLOW_INPUT {
            v.real[1] = f64::INFINITY;
        }
        if v.real[0] == NEGATIVE_ZERO_INPUT {
            v.real[1] = -0.0;
        }
    }
}

impl Model for Lag {
    type State = LagState;
    fn info() -> &'static ModelInfo {
        &INFO
    }
    fn instantiate(_: &InstanceContext, _: &Values) -> Result<Self, ConfigError> {
        Ok(Lag { y: 0.0 })
    }
    fn initialize(
        &mut self,
        v: &mut Values,
        _: &Experiment,
        _: &mut dyn Log,
    ) -> Result<(), ConfigError> {
        if v.string[0].is_empty() {
            return Err(ConfigError::variable("label", "must not be empty"));
        }
        self.y = 0.0;
        Ok(())
    }
    fn parameters_changed(&mut self, v: &Values) -> Result<(), ConfigError> {
        if v.real[2] > 100.0 {
            return Err(ConfigError::variable(
                "T",
                "above 100 s is refused by the model",
            ));
        }
        Ok(())
    }
    fn compute_outputs(&mut self, v: &mut Values, _: &mut dyn Log) -> Result<Outcome, ModelError> {
        self.write_outputs(v);
        Ok(Outcome::Ok)
    }
    fn do_step(
        &mut self,
        v: &mut Values,
        _: f64,
        h: f64,
        _: &mut dyn Log,
    ) -> Result<Outcome, ModelError> {
        if v.real[0] > 1e6 {
            return Err(ModelError::Discard("input too large".into()));
        }
        if v.real[0] == PANIC_INPUT {
            panic!("test panic");
        }
        let a = (-h / v.real[2]).exp();
        let u = input(v);
        self.y = u + (self.y - u) * a;
        self.write_outputs(v);
        Ok(Outcome::Ok)
    }
    fn state(&self) -> LagState {
        LagState { y: self.y }
    }
    fn set_state(&mut self, s: LagState, _: &Values) -> Result<(), ConfigError> {
        self.y = s.y;
        Ok(())
    }
}

/// The input as the lag follows it: `u` signed by `direction`.
fn input(v: &Values) -> f64 {
    f64::from(v.integer[1]) * v.real[0]
}

static MODELS: [ModelEntry; 1] = [entry::<Lag>()];

/// Messages the FMU logged, captured through fmi-sys' C logger (which formats the variadic call).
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

fn messages(name: &str) -> Vec<String> {
    MESSAGES
        .lock()
        .unwrap()
        .iter()
        .filter(|m| m.0 == name)
        .map(|m| m.1.clone())
        .collect()
}

fn last_message(name: &str) -> String {
    messages(name).pop().unwrap_or_default()
}

const OK: u32 = sys::fmi2Status_fmi2OK;
const DISCARD: u32 = sys::fmi2Status_fmi2Discard;
const ERROR: u32 = sys::fmi2Status_fmi2Error;
const FATAL: u32 = sys::fmi2Status_fmi2Fatal;

fn callbacks() -> sys::fmi2CallbackFunctions {
    static INIT: Once = Once::new();
    INIT.call_once(|| {
        log::set_logger(&Capture).unwrap();
        log::set_max_level(log::LevelFilter::Trace);
    });
    sys::fmi2CallbackFunctions {
        logger: Some(sys::logger::callback_logger_handler),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    }
}

fn guid() -> CString {
    CString::new(crate::guid::of(&INFO)).unwrap()
}

/// An instance of the lag model through the C ABI, freed on drop.
struct Fmu {
    c: sys::fmi2Component,
    name: String,
}

impl Fmu {
    fn new(name: &str) -> Fmu {
        let cb = callbacks();
        let n = CString::new(name).unwrap();
        let c = unsafe {
            ffi::instantiate(
                &MODELS,
                n.as_ptr(),
                sys::fmi2Type_fmi2CoSimulation,
                guid().as_ptr(),
                c"file:///nonexistent".as_ptr(),
                &cb,
                0,
                0,
            )
        };
        assert!(!c.is_null(), "{:?}", messages(name));
        Fmu {
            c,
            name: name.into(),
        }
    }
    /// Instantiated, set up with a stop time, initialised.
    fn running(name: &str, stop: f64) -> Fmu {
        let f = Fmu::new(name);
        assert_eq!(
            unsafe { ffi::setup_experiment(f.c, 0, 0.0, 0.0, 1, stop) },
            OK
        );
        assert_eq!(unsafe { ffi::enter_initialization_mode(f.c) }, OK);
        assert_eq!(unsafe { ffi::exit_initialization_mode(f.c) }, OK);
        f
    }
    fn set_real(&self, vr: u32, x: f64) -> u32 {
        unsafe { ffi::set_real(self.c, &vr, 1, &x) }
    }
    fn get_real(&self, vr: u32) -> (u32, f64) {
        let mut x = f64::NAN;
        let s = unsafe { ffi::get_real(self.c, &vr, 1, &mut x) };
        (s, x)
    }
    fn step(&self, t: f64, h: f64) -> u32 {
        unsafe { ffi::do_step(self.c, t, h, 1) }
    }
    fn expect_error(&self, status: u32, words: &[&str]) {
        assert_eq!(status, ERROR, "{:?}", messages(&self.name));
        let m = last_message(&self.name);
        for w in words {
            assert!(m.contains(w), "message '{m}' lacks '{w}'");
        }
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { ffi::free_instance(self.c) };
    }
}
