//! The FMI 2.0 Co-Simulation state machine through the C ABI of both FMUs: every function that
//! takes an instance, called in every state an instance can reach, with valid and invalid
//! arguments; the status must be the one the standard's state table and the function's
//! definition require, the state afterwards the one the standard defines, and the instance must
//! still initialise and step afterwards. Then the instance-free functions, fmi2Instantiate's
//! refusals, and the states the models never enter through the API.
//!
//! How each state is reached:
//! - instantiated, initializationMode, stepComplete, terminated: the ordinary calling sequence.
//! - stepFailed: MRDamper through a legal but extreme input (a stroke velocity of 1 km/s makes
//!   Eq. 4 so stiff that a 1 s step exhausts the integrator's substep budget → fmi2Discard).
//!   SeatController cannot fail a step: its model only refuses a non-positive step, which the
//!   runtime refuses first with fmi2Error, and every other failure is a held sample with
//!   fmi2Warning. Its stepFailed is reached through a serialized state of its own, forged to say
//!   stepFailed (checksum recomputed), restored with fmi2SetFMUstate.
//! - error: neither model ever reports a model error (`ModelError::Error`), and argument errors
//!   leave the state unchanged by design (README: "nothing is changed and the instance stays
//!   usable"), so error is reached the same way, through a forged state of the instance itself.
//! - fatal: only a panic caught at the ABI boundary enters it; a forged fatal state is refused
//!   (tested below). Not reachable otherwise, so its column is not in the matrix.
//! - stepInProgress and stepCanceled: never (canRunAsynchronuously = false).

#[path = "abi.rs"]
mod abi;

use std::collections::HashMap;
use std::ffi::CString;
use std::ptr::{null, null_mut};

use abi::{
    CStrings, DISCARD, ERROR, Fmu, H, Instance, OK, Phase, Status, Ty, WARNING, status_name,
};
use fmi::fmi2::binding::{self as sys, fmi2FMUstate};
use integration_tests::{Raw, messages};

/// The state table of FMI 2.0.2 §4.2.4 "State Machine of Calling Sequence from Master to Slave"
/// (p. 108), Co-Simulation: `x` where the function may be called. Columns: instantiated,
/// initializationMode, stepComplete, stepFailed, terminated, error (stepInProgress,
/// stepCanceled and fatal are not reachable here; see the module docs). The Modelica
/// Association's Reference FMUs implement the same masks in `src/fmi2Functions.c`
/// (`MASK_fmi2…`, github.com/modelica/Reference-FMUs).
const STANDARD: &str = "
fmi2SetDebugLogging            x x x x x x
fmi2FreeInstance               x x x x x x
fmi2SetupExperiment            x . . . . .
fmi2EnterInitializationMode    x . . . . .
fmi2ExitInitializationMode     . x . . . .
fmi2Terminate                  . . x x . .
fmi2Reset                      x x x x x x
fmi2GetReal                    . x x x x x
fmi2GetInteger                 . x x x x x
fmi2GetBoolean                 . x x x x x
fmi2GetString                  . x x x x x
fmi2SetReal                    x x x . . .
fmi2SetInteger                 x x x . . .
fmi2SetBoolean                 x x x . . .
fmi2SetString                  x x x . . .
fmi2GetFMUstate                x x x x x x
fmi2SetFMUstate                x x x x x x
fmi2FreeFMUstate               x x x x x x
fmi2SerializedFMUstateSize     x x x x x x
fmi2SerializeFMUstate          x x x x x x
fmi2DeSerializeFMUstate        x x x x x x
fmi2GetDirectionalDerivative   . x x x x x
fmi2SetRealInputDerivatives    x x x . . .
fmi2GetRealOutputDerivatives   . . x x x x
fmi2DoStep                     . . x . . .
fmi2CancelStep                 . . . . . .
fmi2GetStatus                  . . x x x .
fmi2GetRealStatus              . . x x x .
fmi2GetIntegerStatus           . . x x x .
fmi2GetBooleanStatus           . . x x x .
fmi2GetStringStatus            . . x x x .
";

/// The 34 functions of FMI 2.0 Co-Simulation: the 31 of the table and these three, which take
/// no instance (fmi2Instantiate only in the state "start/end", the other two in every state).
const INSTANCE_FREE: [&str; 3] = ["fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2Instantiate"];

fn standard_table() -> HashMap<&'static str, [bool; 6]> {
    let mut table = HashMap::new();
    for line in STANDARD.lines().filter(|l| !l.trim().is_empty()) {
        let mut cols = line.split_whitespace();
        let name = cols.next().unwrap();
        let marks: Vec<bool> = cols.map(|c| c == "x").collect();
        assert_eq!(marks.len(), 6, "{name}");
        assert!(
            table.insert(name, marks.try_into().unwrap()).is_none(),
            "{name} twice"
        );
    }
    assert_eq!(table.len() + INSTANCE_FREE.len(), 34);
    table
}

fn allowed(table: &HashMap<&str, [bool; 6]>, func: &str, phase: Phase) -> bool {
    let col = Phase::REACHABLE.iter().position(|p| *p == phase).unwrap();
    table[func][col]
}

/// What an allowed call must return.
#[derive(Clone, Copy)]
enum Expect {
    Success,
    /// fmi2Error with a logged message containing each word.
    Refused(&'static [&'static str]),
    /// This status (fmi2Discard for a status kind this FMU cannot report).
    Returns(Status),
}

/// The state after an allowed call that returned what was expected.
#[derive(Clone, Copy)]
enum After {
    Same,
    To(Phase),
    Freed,
}

/// One argument variant of one function.
struct Variant {
    func: &'static str,
    label: String,
    /// Arguments a correct master could pass (so a refusal must name the state when the table
    /// forbids the call).
    valid: bool,
    expect: Expect,
    after: After,
    call: Box<dyn Fn(&mut Case) -> Status>,
}

/// Objects from elsewhere that calls receive as arguments.
struct Foreign {
    /// A live FMU state of another instance of the same model, in stepComplete at 3 ms.
    other_instance_state: fmi2FMUstate,
    /// A live FMU state of the other model, and its serialized form.
    other_model_state: fmi2FMUstate,
    other_model_bytes: Vec<u8>,
    /// Zeroed memory: a pointer to something that is not an FMU object.
    garbage: Vec<u64>,
}

/// One call: a fresh instance in `phase`.
struct Case<'a> {
    fmu: &'a Fmu,
    inst: Instance<'a>,
    phase: Phase,
    /// The FMU's time in `phase`.
    t: f64,
    foreign: &'a Foreign,
    /// FMU states the call created, freed afterwards.
    created: Vec<fmi2FMUstate>,
}

impl Case<'_> {
    fn lib(&self) -> &sys::Fmi2Binding {
        self.fmu.lib()
    }
    fn c(&self) -> sys::fmi2Component {
        self.inst.c
    }
    fn garbage(&self) -> *mut std::ffi::c_void {
        self.foreign.garbage.as_ptr() as *mut _
    }
    /// A state of this instance taken now.
    fn own_state(&mut self) -> fmi2FMUstate {
        let s = self.inst.get_state();
        self.created.push(s);
        s
    }
    fn own_bytes(&mut self) -> Vec<u8> {
        self.inst.snapshot()
    }
}

/// Time of the instances that reach stepComplete: two steps of 1 ms.
const T_RUNNING: f64 = 2e-3;

/// A fresh instance in `phase` (see the module docs for how each is reached).
fn enter<'a>(fmu: &'a Fmu, name: &str, phase: Phase) -> (Instance<'a>, f64) {
    let i = fmu.instantiate(name);
    let mut t = 0.0;
    if phase != Phase::Instantiated {
        i.ok(i.setup(0.0, None), "fmi2SetupExperiment");
        i.ok(i.enter(), "fmi2EnterInitializationMode");
    }
    if !matches!(phase, Phase::Instantiated | Phase::InitializationMode) {
        i.ok(i.exit(), "fmi2ExitInitializationMode");
        for _ in 0..2 {
            i.ok(i.step(t, H), "fmi2DoStep");
            t += H;
        }
        assert_eq!(t, T_RUNNING);
    }
    match phase {
        Phase::StepFailed if fmu.id == "MRDamper" => fail_damper_step(&i, t),
        Phase::Terminated => i.ok(i.terminate(), "fmi2Terminate"),
        Phase::StepFailed | Phase::Error => i.force_phase(phase),
        _ => {}
    }
    assert_eq!(i.phase(), phase, "{name}");
    (i, t)
}

/// A legal step MRDamper cannot complete: 1 km/s through Eq. 4 for 1 s (see the module docs).
fn fail_damper_step(i: &Instance, t: f64) {
    let v = i.fmu.vr("stroke_velocity");
    i.ok(i.set_real(&[v], &[1e3]), "stroke_velocity = 1 km/s");
    let s = i.step(t, 1.0);
    assert_eq!(s, DISCARD, "{}: {}", status_name(s), i.last_message());
    assert!(
        i.last_message().contains("substeps"),
        "{}",
        i.last_message()
    );
}

/// After the call: bring the instance to stepComplete by the shortest legal path and step it.
fn still_works(i: &Instance) {
    let mut p = i.phase();
    if matches!(p, Phase::StepFailed | Phase::Terminated | Phase::Error) {
        i.ok(i.reset(), "fmi2Reset");
        p = Phase::Instantiated;
    }
    if p == Phase::Instantiated {
        i.ok(i.setup(0.0, None), "fmi2SetupExperiment");
        i.ok(i.enter(), "fmi2EnterInitializationMode");
        p = Phase::InitializationMode;
    }
    if p == Phase::InitializationMode {
        i.ok(i.exit(), "fmi2ExitInitializationMode");
    }
    let s = i.step(i.time(), H);
    assert!(
        s == OK || s == WARNING,
        "step after the call: {} ({})",
        status_name(s),
        i.last_message()
    );
    assert!(i.outputs().iter().all(|x| x.is_finite()));
}

const UNKNOWN_VR: u32 = 4_000_000_000;

/// Values to pass for some variables (their start values).
struct Values {
    vrs: Vec<u32>,
    reals: Vec<f64>,
    ints: Vec<i32>,
    strings: CStrings,
}

impl Values {
    fn of(vars: &[&abi::Var]) -> Values {
        let start = |v: &abi::Var| v.start.unwrap_or(0.0);
        // At least one value, so that a call told nvr = 1 always reads valid memory.
        let n = vars.len().max(1);
        let mut reals: Vec<f64> = vars.iter().map(|v| start(v)).collect();
        reals.resize(n, 0.0);
        Values {
            vrs: vars.iter().map(|v| v.vr).collect(),
            ints: reals.iter().map(|&x| x as i32).collect(),
            reals,
            strings: CStrings::new(&vec![""; n]),
        }
    }
}

/// Calls fmi2Set<ty> with `vr` (NULL when `None`) and the values in `values` (NULL when `None`).
fn set(c: &Case, ty: Ty, vr: Option<&[u32]>, n: usize, values: Option<&Values>) -> Status {
    let vrp = vr.map_or(null(), |v| v.as_ptr());
    let (l, i) = (c.lib(), c.c());
    unsafe {
        match ty {
            Ty::Real => l.fmi2SetReal(i, vrp, n, values.map_or(null(), |v| v.reals.as_ptr())),
            Ty::Integer => l.fmi2SetInteger(i, vrp, n, values.map_or(null(), |v| v.ints.as_ptr())),
            Ty::Boolean => l.fmi2SetBoolean(i, vrp, n, values.map_or(null(), |v| v.ints.as_ptr())),
            Ty::String => l.fmi2SetString(
                i,
                vrp,
                n,
                values.map_or(null(), |v| v.strings.ptrs.as_ptr()),
            ),
        }
    }
}

/// Calls fmi2Get<ty> for `vr` (NULL when `None`) into a buffer (NULL when `null_value`).
fn get(c: &Case, ty: Ty, vr: Option<&[u32]>, n: usize, null_value: bool) -> Status {
    let vrp = vr.map_or(null(), |v| v.as_ptr());
    let mut reals = vec![f64::NAN; n];
    let mut ints = vec![0i32; n];
    let mut strs: Vec<sys::fmi2String> = vec![null(); n];
    let (l, i) = (c.lib(), c.c());
    let s = unsafe {
        match ty {
            Ty::Real => l.fmi2GetReal(i, vrp, n, out(null_value, &mut reals)),
            Ty::Integer => l.fmi2GetInteger(i, vrp, n, out(null_value, &mut ints)),
            Ty::Boolean => l.fmi2GetBoolean(i, vrp, n, out(null_value, &mut ints)),
            Ty::String => l.fmi2GetString(i, vrp, n, out(null_value, &mut strs)),
        }
    };
    if s == OK && !null_value {
        if ty == Ty::Real {
            assert!(reals.iter().all(|x| x.is_finite()), "{reals:?}");
        }
        if ty == Ty::String {
            assert!(strs.iter().all(|p| !p.is_null()));
        }
    }
    s
}

fn out<T>(null_value: bool, buf: &mut [T]) -> *mut T {
    if null_value {
        null_mut()
    } else {
        buf.as_mut_ptr()
    }
}

fn variant(
    func: &'static str,
    label: &str,
    valid: bool,
    expect: Expect,
    after: After,
    call: impl Fn(&mut Case) -> Status + 'static,
) -> Variant {
    Variant {
        func,
        label: label.to_owned(),
        valid,
        expect,
        after,
        call: Box::new(call),
    }
}

const NULL_VR: Expect = Expect::Refused(&["'vr' is NULL"]);
const NULL_VALUE: Expect = Expect::Refused(&["'value' is NULL"]);
const NULL_STATE: Expect = Expect::Refused(&["'FMUstate' is NULL"]);
const ANOTHER_MODEL: Expect = Expect::Refused(&["another model"]);

/// The names of a type's get and set functions, and the message that refuses another type's
/// value reference.
fn type_functions(ty: Ty) -> (&'static str, &'static str, &'static [&'static str]) {
    match ty {
        Ty::Real => ("fmi2GetReal", "fmi2SetReal", &["not a Real variable"]),
        Ty::Integer => (
            "fmi2GetInteger",
            "fmi2SetInteger",
            &["not a Integer variable"],
        ),
        Ty::Boolean => (
            "fmi2GetBoolean",
            "fmi2SetBoolean",
            &["not a Boolean variable"],
        ),
        Ty::String => ("fmi2GetString", "fmi2SetString", &["not a String variable"]),
    }
}

const UNKNOWN: Expect = Expect::Refused(&["value reference 4000000000"]);

fn get_set_variants(fmu: &Fmu, table: &HashMap<&str, [bool; 6]>) -> Vec<Variant> {
    use After::Same;
    use Expect::*;
    let mut out = Vec::new();
    for ty in [Ty::Real, Ty::Integer, Ty::Boolean, Ty::String] {
        let (getter, setter, wrong_type) = type_functions(ty);
        let all: Vec<u32> = fmu.of_type(ty).map(|v| v.vr).collect();
        let some_vr = all.first().copied().unwrap_or(0);
        // A value reference that exists only for Real, the type with the most variables.
        let real_vr = fmu.vr_end(Ty::Real) - 1;
        let one_real = |c: &Case, vr: u32| {
            let mut v = Values::of(&c.fmu.of_type(Ty::Real).take(1).collect::<Vec<_>>());
            v.vrs = vec![vr];
            v
        };

        let vrs = all.clone();
        out.push(variant(
            getter,
            "every variable of the type",
            true,
            Success,
            Same,
            move |c| get(c, ty, Some(&vrs), vrs.len(), false),
        ));
        out.push(variant(
            getter,
            "nvr = 0, NULL arrays",
            true,
            Success,
            Same,
            move |c| get(c, ty, None, 0, true),
        ));
        out.push(variant(
            getter,
            "vr NULL, nvr = 1",
            false,
            NULL_VR,
            Same,
            move |c| get(c, ty, None, 1, false),
        ));
        out.push(variant(
            getter,
            "value NULL, nvr = 1",
            false,
            NULL_VALUE,
            Same,
            move |c| get(c, ty, Some(&[some_vr]), 1, true),
        ));
        out.push(variant(
            getter,
            "an unknown value reference",
            false,
            UNKNOWN,
            Same,
            move |c| get(c, ty, Some(&[UNKNOWN_VR]), 1, false),
        ));
        let mut mixed = all.clone();
        mixed.push(UNKNOWN_VR);
        out.push(variant(
            getter,
            "valid value references and one unknown",
            false,
            UNKNOWN,
            Same,
            move |c| get(c, ty, Some(&mixed), mixed.len(), false),
        ));
        if ty != Ty::Real {
            out.push(variant(
                getter,
                "a Real variable's value reference",
                false,
                Refused(wrong_type),
                Same,
                move |c| get(c, ty, Some(&[real_vr]), 1, false),
            ));
        }

        // The variables the standard lets the master set in the call's state; where the table
        // forbids the call, those a master may set in instantiated (the misuse to refuse).
        let set_allowed = table[setter];
        out.push(variant(
            setter,
            "every settable variable at its start value",
            true,
            Success,
            Same,
            move |c| {
                let col = Phase::REACHABLE.iter().position(|p| *p == c.phase).unwrap();
                let p = if set_allowed[col] {
                    c.phase
                } else {
                    Phase::Instantiated
                };
                let v = Values::of(
                    &c.fmu
                        .of_type(ty)
                        .filter(|v| v.settable_in(p))
                        .collect::<Vec<_>>(),
                );
                set(c, ty, Some(&v.vrs), v.vrs.len(), Some(&v))
            },
        ));
        out.push(variant(
            setter,
            "nvr = 0, NULL arrays",
            true,
            Success,
            Same,
            move |c| set(c, ty, None, 0, None),
        ));
        out.push(variant(
            setter,
            "vr NULL, nvr = 1",
            false,
            NULL_VR,
            Same,
            move |c| {
                let v = one_real(c, some_vr);
                set(c, ty, None, 1, Some(&v))
            },
        ));
        out.push(variant(
            setter,
            "value NULL, nvr = 1",
            false,
            NULL_VALUE,
            Same,
            move |c| set(c, ty, Some(&[some_vr]), 1, None),
        ));
        out.push(variant(
            setter,
            "an unknown value reference",
            false,
            UNKNOWN,
            Same,
            move |c| {
                let v = one_real(c, UNKNOWN_VR);
                set(c, ty, Some(&v.vrs), 1, Some(&v))
            },
        ));
        if ty != Ty::Real {
            out.push(variant(
                setter,
                "a Real variable's value reference",
                false,
                Refused(wrong_type),
                Same,
                move |c| {
                    let v = one_real(c, real_vr);
                    set(c, ty, Some(&v.vrs), 1, Some(&v))
                },
            ));
        }
        match ty {
            Ty::Real => {
                let output = fmu.outputs()[0];
                out.push(variant(
                    setter,
                    "an output",
                    false,
                    Refused(&["is an output"]),
                    Same,
                    move |c| {
                        let v = one_real(c, output);
                        set(c, ty, Some(&v.vrs), 1, Some(&v))
                    },
                ));
            }
            Ty::String => {
                out.push(variant(
                    setter,
                    "value[0] NULL",
                    false,
                    Refused(&["NULL"]),
                    Same,
                    move |c| {
                        let p: [sys::fmi2String; 1] = [null()];
                        unsafe { c.lib().fmi2SetString(c.c(), &some_vr, 1, p.as_ptr()) }
                    },
                ));
                out.push(variant(
                    setter,
                    "value[0] not UTF-8",
                    false,
                    Refused(&["UTF-8"]),
                    Same,
                    move |c| {
                        let bad = CString::new(vec![0xff, 0xfe]).unwrap();
                        let p = [bad.as_ptr()];
                        unsafe { c.lib().fmi2SetString(c.c(), &some_vr, 1, p.as_ptr()) }
                    },
                ));
            }
            _ => {}
        }
    }
    out
}

fn variants(fmu: &Fmu, table: &HashMap<&str, [bool; 6]>) -> Vec<Variant> {
    use After::*;
    use Expect::*;
    let input = fmu.inputs()[0];
    let output = fmu.outputs()[0];
    let mut v = vec![
        // fmi2SetDebugLogging
        variant(
            "fmi2SetDebugLogging",
            "on, every category (nCategories = 0)",
            true,
            Success,
            Same,
            |c| unsafe { c.lib().fmi2SetDebugLogging(c.c(), 1, 0, null()) },
        ),
        variant(
            "fmi2SetDebugLogging",
            "on, two named categories",
            true,
            Success,
            Same,
            |c| {
                let cats = CStrings::new(&["logEvents", "logStatusError"]);
                unsafe { c.lib().fmi2SetDebugLogging(c.c(), 1, 2, cats.ptrs.as_ptr()) }
            },
        ),
        variant(
            "fmi2SetDebugLogging",
            "off",
            true,
            Success,
            Same,
            |c| unsafe { c.lib().fmi2SetDebugLogging(c.c(), 0, 0, null()) },
        ),
        variant(
            "fmi2SetDebugLogging",
            "an unknown category",
            false,
            Refused(&["unknown log category 'logNoSuchThing'"]),
            Same,
            |c| {
                let cats = CStrings::new(&["logNoSuchThing"]);
                unsafe { c.lib().fmi2SetDebugLogging(c.c(), 1, 1, cats.ptrs.as_ptr()) }
            },
        ),
        variant(
            "fmi2SetDebugLogging",
            "categories NULL, nCategories = 1",
            false,
            Refused(&["NULL"]),
            Same,
            |c| unsafe { c.lib().fmi2SetDebugLogging(c.c(), 1, 1, null()) },
        ),
        variant(
            "fmi2SetDebugLogging",
            "categories[0] NULL",
            false,
            Refused(&["NULL"]),
            Same,
            |c| {
                let p: [sys::fmi2String; 1] = [null()];
                unsafe { c.lib().fmi2SetDebugLogging(c.c(), 1, 1, p.as_ptr()) }
            },
        ),
        // fmi2FreeInstance (void: the pseudo-status OK says the call returned)
        variant(
            "fmi2FreeInstance",
            "the instance",
            true,
            Success,
            Freed,
            |c| {
                c.inst.free();
                OK
            },
        ),
        // fmi2SetupExperiment
        variant(
            "fmi2SetupExperiment",
            "start 0, stop 10 s",
            true,
            Success,
            Same,
            |c| unsafe { c.lib().fmi2SetupExperiment(c.c(), 0, 0.0, 0.0, 1, 10.0) },
        ),
        variant(
            "fmi2SetupExperiment",
            "tolerance 1e-6, no stop time",
            true,
            Success,
            Same,
            |c| unsafe { c.lib().fmi2SetupExperiment(c.c(), 1, 1e-6, 0.0, 0, 0.0) },
        ),
        variant(
            "fmi2SetupExperiment",
            "startTime NaN",
            false,
            Refused(&["startTime"]),
            Same,
            |c| unsafe { c.lib().fmi2SetupExperiment(c.c(), 0, 0.0, f64::NAN, 0, 0.0) },
        ),
        variant(
            "fmi2SetupExperiment",
            "stopTime before startTime",
            false,
            Refused(&["stopTime"]),
            Same,
            |c| unsafe { c.lib().fmi2SetupExperiment(c.c(), 0, 0.0, 0.0, 1, -1.0) },
        ),
        variant(
            "fmi2SetupExperiment",
            "tolerance -1",
            false,
            Refused(&["tolerance"]),
            Same,
            |c| unsafe { c.lib().fmi2SetupExperiment(c.c(), 1, -1.0, 0.0, 0, 0.0) },
        ),
        variant(
            "fmi2EnterInitializationMode",
            "the instance",
            true,
            Success,
            To(Phase::InitializationMode),
            |c| unsafe { c.lib().fmi2EnterInitializationMode(c.c()) },
        ),
        variant(
            "fmi2ExitInitializationMode",
            "the instance",
            true,
            Success,
            To(Phase::StepComplete),
            |c| unsafe { c.lib().fmi2ExitInitializationMode(c.c()) },
        ),
        variant(
            "fmi2Terminate",
            "the instance",
            true,
            Success,
            To(Phase::Terminated),
            |c| unsafe { c.lib().fmi2Terminate(c.c()) },
        ),
        variant(
            "fmi2Reset",
            "the instance",
            true,
            Success,
            To(Phase::Instantiated),
            |c| unsafe { c.lib().fmi2Reset(c.c()) },
        ),
        // fmi2GetFMUstate
        variant(
            "fmi2GetFMUstate",
            "*FMUstate NULL (a new state)",
            true,
            Success,
            Same,
            |c| {
                let mut s: fmi2FMUstate = null_mut();
                let st = unsafe { c.lib().fmi2GetFMUstate(c.c(), &mut s) };
                if !s.is_null() {
                    c.created.push(s);
                }
                st
            },
        ),
        variant(
            "fmi2GetFMUstate",
            "*FMUstate a state of this instance (overwritten)",
            true,
            Success,
            Same,
            |c| {
                let mut s = c.own_state();
                let st = unsafe { c.lib().fmi2GetFMUstate(c.c(), &mut s) };
                assert_eq!(s, c.created[0], "the state is updated in place");
                st
            },
        ),
        variant(
            "fmi2GetFMUstate",
            "FMUstate NULL",
            false,
            NULL_STATE,
            Same,
            |c| unsafe { c.lib().fmi2GetFMUstate(c.c(), null_mut()) },
        ),
        variant(
            "fmi2GetFMUstate",
            "*FMUstate points to no state",
            false,
            Refused(&["neither NULL nor a state"]),
            Same,
            |c| {
                let mut s = c.garbage();
                unsafe { c.lib().fmi2GetFMUstate(c.c(), &mut s) }
            },
        ),
        // fmi2SetFMUstate
        variant(
            "fmi2SetFMUstate",
            "a state of this instance",
            true,
            Success,
            Same,
            |c| {
                let s = c.own_state();
                unsafe { c.lib().fmi2SetFMUstate(c.c(), s) }
            },
        ),
        variant(
            "fmi2SetFMUstate",
            "a state of another instance of the model (stepComplete)",
            true,
            Success,
            To(Phase::StepComplete),
            |c| unsafe {
                c.lib()
                    .fmi2SetFMUstate(c.c(), c.foreign.other_instance_state)
            },
        ),
        variant(
            "fmi2SetFMUstate",
            "FMUstate NULL",
            false,
            NULL_STATE,
            Same,
            |c| unsafe { c.lib().fmi2SetFMUstate(c.c(), null_mut()) },
        ),
        variant(
            "fmi2SetFMUstate",
            "a state of the other model",
            false,
            ANOTHER_MODEL,
            Same,
            |c| unsafe { c.lib().fmi2SetFMUstate(c.c(), c.foreign.other_model_state) },
        ),
        variant(
            "fmi2SetFMUstate",
            "a pointer to no state",
            false,
            Refused(&["not a live state"]),
            Same,
            |c| unsafe { c.lib().fmi2SetFMUstate(c.c(), c.garbage()) },
        ),
        // fmi2FreeFMUstate
        variant(
            "fmi2FreeFMUstate",
            "a state of this instance",
            true,
            Success,
            Same,
            |c| {
                let mut s = c.inst.get_state();
                let st = unsafe { c.lib().fmi2FreeFMUstate(c.c(), &mut s) };
                if st == OK {
                    assert!(s.is_null(), "*FMUstate is NULL after it was freed");
                } else {
                    c.created.push(s);
                }
                st
            },
        ),
        variant(
            "fmi2FreeFMUstate",
            "*FMUstate NULL",
            true,
            Success,
            Same,
            |c| {
                let mut s: fmi2FMUstate = null_mut();
                unsafe { c.lib().fmi2FreeFMUstate(c.c(), &mut s) }
            },
        ),
        variant(
            "fmi2FreeFMUstate",
            "FMUstate NULL",
            false,
            NULL_STATE,
            Same,
            |c| unsafe { c.lib().fmi2FreeFMUstate(c.c(), null_mut()) },
        ),
        variant(
            "fmi2FreeFMUstate",
            "*FMUstate points to no state",
            false,
            Refused(&["not a live state"]),
            Same,
            |c| {
                let mut s = c.garbage();
                unsafe { c.lib().fmi2FreeFMUstate(c.c(), &mut s) }
            },
        ),
        // fmi2SerializedFMUstateSize
        variant(
            "fmi2SerializedFMUstateSize",
            "a state of this instance",
            true,
            Success,
            Same,
            |c| {
                let s = c.own_state();
                let mut n = 0usize;
                let st = unsafe { c.lib().fmi2SerializedFMUstateSize(c.c(), s, &mut n) };
                assert!(st != OK || n > 16, "size {n}");
                st
            },
        ),
        variant(
            "fmi2SerializedFMUstateSize",
            "size NULL",
            false,
            Refused(&["'size' is NULL"]),
            Same,
            |c| {
                let s = c.own_state();
                unsafe { c.lib().fmi2SerializedFMUstateSize(c.c(), s, null_mut()) }
            },
        ),
        variant(
            "fmi2SerializedFMUstateSize",
            "FMUstate NULL",
            false,
            NULL_STATE,
            Same,
            |c| {
                let mut n = 0usize;
                unsafe {
                    c.lib()
                        .fmi2SerializedFMUstateSize(c.c(), null_mut(), &mut n)
                }
            },
        ),
        variant(
            "fmi2SerializedFMUstateSize",
            "a state of the other model",
            false,
            ANOTHER_MODEL,
            Same,
            |c| {
                let mut n = 0usize;
                unsafe {
                    c.lib()
                        .fmi2SerializedFMUstateSize(c.c(), c.foreign.other_model_state, &mut n)
                }
            },
        ),
        // fmi2SerializeFMUstate
        variant(
            "fmi2SerializeFMUstate",
            "a buffer of the size asked",
            true,
            Success,
            Same,
            |c| serialize_into(c, 0, false),
        ),
        variant(
            "fmi2SerializeFMUstate",
            "a larger buffer",
            true,
            Success,
            Same,
            |c| serialize_into(c, 100, false),
        ),
        variant(
            "fmi2SerializeFMUstate",
            "a buffer one byte short",
            false,
            Refused(&["smaller than"]),
            Same,
            |c| serialize_into(c, -1, false),
        ),
        variant(
            "fmi2SerializeFMUstate",
            "serializedState NULL",
            false,
            Refused(&["'serializedState' is NULL"]),
            Same,
            |c| serialize_into(c, 0, true),
        ),
        variant(
            "fmi2SerializeFMUstate",
            "FMUstate NULL",
            false,
            NULL_STATE,
            Same,
            |c| {
                let mut buf = vec![0u8; 4096];
                unsafe {
                    c.lib().fmi2SerializeFMUstate(
                        c.c(),
                        null_mut(),
                        buf.as_mut_ptr().cast(),
                        buf.len(),
                    )
                }
            },
        ),
        variant(
            "fmi2SerializeFMUstate",
            "a state of the other model",
            false,
            ANOTHER_MODEL,
            Same,
            |c| {
                let mut buf = vec![0u8; 1 << 16];
                unsafe {
                    c.lib().fmi2SerializeFMUstate(
                        c.c(),
                        c.foreign.other_model_state,
                        buf.as_mut_ptr().cast(),
                        buf.len(),
                    )
                }
            },
        ),
        // fmi2DeSerializeFMUstate
        variant(
            "fmi2DeSerializeFMUstate",
            "this instance's bytes into a new state",
            true,
            Success,
            Same,
            |c| {
                let b = c.own_bytes();
                deserialize(c, &b, false)
            },
        ),
        variant(
            "fmi2DeSerializeFMUstate",
            "this instance's bytes into an existing state",
            true,
            Success,
            Same,
            |c| {
                let b = c.own_bytes();
                deserialize(c, &b, true)
            },
        ),
        variant(
            "fmi2DeSerializeFMUstate",
            "the other model's bytes",
            false,
            ANOTHER_MODEL,
            Same,
            |c| {
                let b = c.foreign.other_model_bytes.clone();
                deserialize(c, &b, false)
            },
        ),
        variant(
            "fmi2DeSerializeFMUstate",
            "truncated by one byte",
            false,
            Refused(&["fmi2DeSerializeFMUstate"]),
            Same,
            |c| {
                let b = c.own_bytes();
                deserialize(c, &b[..b.len() - 1], false)
            },
        ),
        variant(
            "fmi2DeSerializeFMUstate",
            "one bit flipped",
            false,
            Refused(&["checksum"]),
            Same,
            |c| {
                let mut b = c.own_bytes();
                let mid = b.len() / 2;
                b[mid] ^= 0x10;
                deserialize(c, &b, false)
            },
        ),
        variant(
            "fmi2DeSerializeFMUstate",
            "size 0",
            false,
            Refused(&["too short"]),
            Same,
            |c| deserialize(c, &[], false),
        ),
        variant(
            "fmi2DeSerializeFMUstate",
            "serializedState NULL, size 100",
            false,
            Refused(&["'serializedState' is NULL"]),
            Same,
            |c| {
                let mut s: fmi2FMUstate = null_mut();
                unsafe { c.lib().fmi2DeSerializeFMUstate(c.c(), null(), 100, &mut s) }
            },
        ),
        variant(
            "fmi2DeSerializeFMUstate",
            "FMUstate NULL",
            false,
            NULL_STATE,
            Same,
            |c| {
                let b = c.own_bytes();
                unsafe {
                    c.lib()
                        .fmi2DeSerializeFMUstate(c.c(), b.as_ptr().cast(), b.len(), null_mut())
                }
            },
        ),
        // The three functions behind a capability flag this FMU declares false.
        variant(
            "fmi2GetDirectionalDerivative",
            "d output / d input",
            true,
            Refused(&["not supported", "providesDirectionalDerivative"]),
            Same,
            move |c| {
                let (dv, mut du) = (1.0, 0.0);
                unsafe {
                    c.lib()
                        .fmi2GetDirectionalDerivative(c.c(), &output, 1, &input, 1, &dv, &mut du)
                }
            },
        ),
        variant(
            "fmi2SetRealInputDerivatives",
            "first derivative of an input",
            true,
            Refused(&["not supported", "canInterpolateInputs"]),
            Same,
            move |c| unsafe {
                c.lib()
                    .fmi2SetRealInputDerivatives(c.c(), &input, 1, &1, &0.0)
            },
        ),
        variant(
            "fmi2GetRealOutputDerivatives",
            "first derivative of an output",
            true,
            Refused(&["not supported", "maxOutputDerivativeOrder"]),
            Same,
            move |c| {
                let mut d = 0.0;
                unsafe {
                    c.lib()
                        .fmi2GetRealOutputDerivatives(c.c(), &output, 1, &1, &mut d)
                }
            },
        ),
        // fmi2DoStep
        variant(
            "fmi2DoStep",
            "at the FMU's time, h = 1 ms",
            true,
            Success,
            Same,
            |c| unsafe { c.lib().fmi2DoStep(c.c(), c.t, H, 1) },
        ),
        variant(
            "fmi2DoStep",
            "noSetFMUStatePriorToCurrentPoint = false",
            true,
            Success,
            Same,
            |c| unsafe { c.lib().fmi2DoStep(c.c(), c.t, H, 0) },
        ),
        variant(
            "fmi2DoStep",
            "h = 0",
            false,
            Refused(&["communicationStepSize 0"]),
            Same,
            |c| unsafe { c.lib().fmi2DoStep(c.c(), c.t, 0.0, 1) },
        ),
        variant(
            "fmi2DoStep",
            "h < 0",
            false,
            Refused(&["communicationStepSize -0.001"]),
            Same,
            |c| unsafe { c.lib().fmi2DoStep(c.c(), c.t, -H, 1) },
        ),
        variant(
            "fmi2DoStep",
            "h NaN",
            false,
            Refused(&["communicationStepSize NaN"]),
            Same,
            |c| unsafe { c.lib().fmi2DoStep(c.c(), c.t, f64::NAN, 1) },
        ),
        variant(
            "fmi2DoStep",
            "a communication point 1 s ahead of the FMU",
            false,
            Refused(&["does not match the FMU's time"]),
            Same,
            |c| unsafe { c.lib().fmi2DoStep(c.c(), c.t + 1.0, H, 1) },
        ),
        variant(
            "fmi2DoStep",
            "communication point NaN",
            false,
            Refused(&["does not match the FMU's time"]),
            Same,
            |c| unsafe { c.lib().fmi2DoStep(c.c(), f64::NAN, H, 1) },
        ),
        // fmi2CancelStep: no step is ever in progress.
        variant(
            "fmi2CancelStep",
            "the instance",
            true,
            Refused(&["never runs asynchronously"]),
            Same,
            |c| unsafe { c.lib().fmi2CancelStep(c.c()) },
        ),
    ];
    v.extend(status_variants());
    v.extend(get_set_variants(fmu, table));
    v
}

/// fmi2Get*Status: the kinds a synchronous FMU can answer (fmi2LastSuccessfulTime, fmi2Terminated)
/// and fmi2Discard for the others (FMI 2.0.2 §2.1.3: "fmi2Discard is returned also if the
/// slave is not able to return the required status information").
fn status_variants() -> Vec<Variant> {
    use After::Same;
    use Expect::*;
    let k_step = sys::fmi2StatusKind_fmi2DoStepStatus;
    let k_pending = sys::fmi2StatusKind_fmi2PendingStatus;
    let k_time = sys::fmi2StatusKind_fmi2LastSuccessfulTime;
    let k_term = sys::fmi2StatusKind_fmi2Terminated;
    vec![
        variant(
            "fmi2GetStatus",
            "fmi2DoStepStatus",
            true,
            Returns(DISCARD),
            Same,
            move |c| {
                let mut v = 0;
                unsafe { c.lib().fmi2GetStatus(c.c(), k_step, &mut v) }
            },
        ),
        variant(
            "fmi2GetStatus",
            "fmi2PendingStatus",
            true,
            Returns(DISCARD),
            Same,
            move |c| {
                let mut v = 0;
                unsafe { c.lib().fmi2GetStatus(c.c(), k_pending, &mut v) }
            },
        ),
        variant(
            "fmi2GetStatus",
            "value NULL",
            false,
            NULL_VALUE,
            Same,
            move |c| unsafe { c.lib().fmi2GetStatus(c.c(), k_step, null_mut()) },
        ),
        variant(
            "fmi2GetStatus",
            "status kind 99",
            false,
            Refused(&["99 is not an fmi2StatusKind"]),
            Same,
            |c| {
                let mut v = 0;
                unsafe { c.lib().fmi2GetStatus(c.c(), 99, &mut v) }
            },
        ),
        variant(
            "fmi2GetRealStatus",
            "fmi2LastSuccessfulTime",
            true,
            Success,
            Same,
            move |c| {
                let mut v = f64::NAN;
                let s = unsafe { c.lib().fmi2GetRealStatus(c.c(), k_time, &mut v) };
                assert!(
                    s != OK || v == c.t,
                    "last successful time {v}, expected {}",
                    c.t
                );
                s
            },
        ),
        variant(
            "fmi2GetRealStatus",
            "fmi2DoStepStatus",
            true,
            Returns(DISCARD),
            Same,
            move |c| {
                let mut v = 0.0;
                unsafe { c.lib().fmi2GetRealStatus(c.c(), k_step, &mut v) }
            },
        ),
        variant(
            "fmi2GetRealStatus",
            "value NULL",
            false,
            NULL_VALUE,
            Same,
            move |c| unsafe { c.lib().fmi2GetRealStatus(c.c(), k_time, null_mut()) },
        ),
        variant(
            "fmi2GetIntegerStatus",
            "fmi2DoStepStatus",
            true,
            Returns(DISCARD),
            Same,
            move |c| {
                let mut v = 0;
                unsafe { c.lib().fmi2GetIntegerStatus(c.c(), k_step, &mut v) }
            },
        ),
        variant(
            "fmi2GetIntegerStatus",
            "value NULL",
            false,
            NULL_VALUE,
            Same,
            move |c| unsafe { c.lib().fmi2GetIntegerStatus(c.c(), k_step, null_mut()) },
        ),
        variant(
            "fmi2GetBooleanStatus",
            "fmi2Terminated",
            true,
            Success,
            Same,
            move |c| {
                let mut v = 7;
                let s = unsafe { c.lib().fmi2GetBooleanStatus(c.c(), k_term, &mut v) };
                assert!(s != OK || v == 0, "this FMU never asks to terminate");
                s
            },
        ),
        variant(
            "fmi2GetBooleanStatus",
            "fmi2PendingStatus",
            true,
            Returns(DISCARD),
            Same,
            move |c| {
                let mut v = 0;
                unsafe { c.lib().fmi2GetBooleanStatus(c.c(), k_pending, &mut v) }
            },
        ),
        variant(
            "fmi2GetBooleanStatus",
            "value NULL",
            false,
            NULL_VALUE,
            Same,
            move |c| unsafe { c.lib().fmi2GetBooleanStatus(c.c(), k_term, null_mut()) },
        ),
        variant(
            "fmi2GetStringStatus",
            "fmi2PendingStatus",
            true,
            Returns(DISCARD),
            Same,
            move |c| {
                let mut v: sys::fmi2String = null();
                unsafe { c.lib().fmi2GetStringStatus(c.c(), k_pending, &mut v) }
            },
        ),
        variant(
            "fmi2GetStringStatus",
            "value NULL",
            false,
            NULL_VALUE,
            Same,
            move |c| unsafe { c.lib().fmi2GetStringStatus(c.c(), k_pending, null_mut()) },
        ),
    ]
}

/// Serializes a state of this instance into a buffer `extra` bytes larger than asked (or NULL).
fn serialize_into(c: &mut Case, extra: isize, null_buffer: bool) -> Status {
    let s = c.own_state();
    let mut n = 0usize;
    c.inst.ok(
        unsafe { c.lib().fmi2SerializedFMUstateSize(c.c(), s, &mut n) },
        "fmi2SerializedFMUstateSize",
    );
    let size = n.checked_add_signed(extra).unwrap();
    let mut buf = vec![0u8; size];
    let p = if null_buffer {
        null_mut()
    } else {
        buf.as_mut_ptr().cast()
    };
    unsafe { c.lib().fmi2SerializeFMUstate(c.c(), s, p, size) }
}

/// Deserializes `bytes` into a new state, or into an existing state of this instance.
fn deserialize(c: &mut Case, bytes: &[u8], into_existing: bool) -> Status {
    let mut s = if into_existing {
        c.own_state()
    } else {
        null_mut()
    };
    let before = s;
    let st = unsafe {
        c.lib()
            .fmi2DeSerializeFMUstate(c.c(), bytes.as_ptr().cast(), bytes.len(), &mut s)
    };
    if into_existing {
        assert_eq!(s, before, "the existing state is updated in place");
    } else if !s.is_null() {
        c.created.push(s);
    }
    st
}

/// Objects of another instance and of the other model, for the calls that take them.
struct Others<'a> {
    same_model: Instance<'a>,
    other_model: Instance<'a>,
    foreign: Foreign,
}

impl<'a> Others<'a> {
    fn new(fmu: &'a Fmu, other: &'a Fmu) -> Others<'a> {
        let same_model = fmu.running(&format!("{}-other-instance", fmu.id), |_| {});
        for k in 0..3 {
            same_model.ok(same_model.step(k as f64 * H, H), "fmi2DoStep");
        }
        let other_model = other.running(&format!("{}-other-model", fmu.id), |_| {});
        let other_model_state = other_model.get_state();
        Others {
            foreign: Foreign {
                other_instance_state: same_model.get_state(),
                other_model_bytes: other_model.serialize(other_model_state),
                other_model_state,
                garbage: vec![0u64; 1 << 13],
            },
            same_model,
            other_model,
        }
    }
}

impl Drop for Others<'_> {
    fn drop(&mut self) {
        let f = &mut self.foreign;
        self.same_model.free_state(&mut f.other_instance_state);
        self.other_model.free_state(&mut f.other_model_state);
    }
}

/// Counts of one FMU's matrix.
#[derive(Default, Debug)]
struct Tally {
    calls: usize,
    refused_by_state: usize,
}

fn run_matrix(id: &'static str, other_id: &'static str) -> Tally {
    let fmu = Fmu::load(id);
    let other = Fmu::load(other_id);
    let table = standard_table();
    let others = Others::new(&fmu, &other);
    let variants = variants(&fmu, &table);
    let tested: std::collections::HashSet<&str> = variants.iter().map(|v| v.func).collect();
    for func in table.keys() {
        assert!(tested.contains(func), "{func} has no call in the matrix");
    }
    let mut tally = Tally::default();
    for phase in Phase::REACHABLE {
        for (k, v) in variants.iter().enumerate() {
            let name = format!("{id}/{}/{k}/{}", phase.name(), v.func);
            let (inst, t) = enter(&fmu, &name, phase);
            let mut case = Case {
                fmu: &fmu,
                inst,
                phase,
                t,
                foreign: &others.foreign,
                created: Vec::new(),
            };
            let status = (v.call)(&mut case);
            tally.calls += 1;
            let what = format!(
                "{id}: {} ({}) in {}: {} — {:?}",
                v.func,
                v.label,
                phase.name(),
                status_name(status),
                messages(&name).last()
            );
            let after = if allowed(&table, v.func, phase) {
                let expected = match v.expect {
                    Expect::Success => OK,
                    Expect::Refused(_) => ERROR,
                    Expect::Returns(s) => s,
                };
                assert_eq!(
                    status,
                    expected,
                    "{what}: expected {}",
                    status_name(expected)
                );
                if let Expect::Refused(words) = v.expect {
                    let m = case.inst.last_message();
                    for w in words {
                        assert!(m.contains(w), "{what}: the message lacks '{w}'");
                    }
                }
                v.after
            } else {
                tally.refused_by_state += 1;
                assert_eq!(status, ERROR, "{what}: the state table forbids the call");
                if v.valid {
                    let m = case.inst.last_message();
                    let reason = if v.func == "fmi2CancelStep" {
                        "never runs asynchronously".to_owned()
                    } else {
                        format!("{} called in state {}", v.func, phase.name())
                    };
                    assert!(m.contains(&reason), "{what}: the message lacks '{reason}'");
                }
                After::Same
            };
            if !matches!(after, After::Freed) {
                for mut s in case.created.drain(..) {
                    case.inst
                        .ok(case.inst.free_state(&mut s), "fmi2FreeFMUstate");
                }
                let expected = match after {
                    After::To(p) => p,
                    _ => phase,
                };
                assert_eq!(case.inst.phase(), expected, "{what}: the state afterwards");
                still_works(&case.inst);
            }
        }
    }
    println!(
        "{id}: API misuse matrix {} functions × {} states ({} variants each state): {} calls, {} refused by the state table",
        table.len(),
        Phase::REACHABLE.len(),
        variants.len(),
        tally.calls,
        tally.refused_by_state
    );
    tally
}

#[test]
fn state_table_matrix_mr_damper() {
    let t = run_matrix("MRDamper", "SeatController");
    assert!(t.calls > 6 * 31 && t.refused_by_state > 0, "{t:?}");
}

#[test]
fn state_table_matrix_seat_controller() {
    let t = run_matrix("SeatController", "MRDamper");
    assert!(t.calls > 6 * 31 && t.refused_by_state > 0, "{t:?}");
}

/// NULL and a pointer to no instance are refused by every function that takes an instance.
/// fmi2FreeInstance is given only NULL: the runtime (ffi::free_instance) drops any non-NULL
/// pointer whose magic reads zero, so zeroed memory, or an instance freed before, would be
/// "freed" (a crash or a double free).
#[test]
fn no_instance() {
    let fmu = Fmu::load("MRDamper");
    let garbage = vec![0u64; 1 << 13];
    let l = fmu.lib();
    let mut calls = 0;
    for c in [null_mut(), garbage.as_ptr() as sys::fmi2Component] {
        let (mut x, mut n, mut s, mut st, mut b) = (0.0, 0usize, null_mut(), 0u32, 0);
        let mut p: sys::fmi2String = null();
        let statuses = unsafe {
            [
                l.fmi2SetDebugLogging(c, 1, 0, null()),
                l.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
                l.fmi2EnterInitializationMode(c),
                l.fmi2ExitInitializationMode(c),
                l.fmi2Terminate(c),
                l.fmi2Reset(c),
                l.fmi2GetReal(c, &0, 1, &mut x),
                l.fmi2GetInteger(c, null(), 0, null_mut()),
                l.fmi2GetBoolean(c, null(), 0, null_mut()),
                l.fmi2GetString(c, null(), 0, null_mut()),
                l.fmi2SetReal(c, &0, 1, &0.0),
                l.fmi2SetInteger(c, null(), 0, null()),
                l.fmi2SetBoolean(c, null(), 0, null()),
                l.fmi2SetString(c, null(), 0, null()),
                l.fmi2GetFMUstate(c, &mut s),
                l.fmi2SetFMUstate(c, s),
                l.fmi2FreeFMUstate(c, &mut s),
                l.fmi2SerializedFMUstateSize(c, s, &mut n),
                l.fmi2SerializeFMUstate(c, s, null_mut(), 0),
                l.fmi2DeSerializeFMUstate(c, null(), 0, &mut s),
                l.fmi2GetDirectionalDerivative(c, null(), 0, null(), 0, null(), null_mut()),
                l.fmi2SetRealInputDerivatives(c, null(), 0, null(), null()),
                l.fmi2GetRealOutputDerivatives(c, null(), 0, null(), null_mut()),
                l.fmi2DoStep(c, 0.0, H, 1),
                l.fmi2CancelStep(c),
                l.fmi2GetStatus(c, 0, &mut st),
                l.fmi2GetRealStatus(c, 2, &mut x),
                l.fmi2GetIntegerStatus(c, 0, &mut b),
                l.fmi2GetBooleanStatus(c, 3, &mut b),
                l.fmi2GetStringStatus(c, 1, &mut p),
            ]
        };
        assert_eq!(statuses.len(), 30);
        for (k, s) in statuses.iter().enumerate() {
            assert_eq!(*s, ERROR, "call {k} with instance {c:?}");
        }
        assert!(s.is_null(), "no state was made");
        calls += statuses.len();
    }
    unsafe { l.fmi2FreeInstance(null_mut()) };
    println!("no instance: {} calls refused", calls + 1);
}

#[test]
fn instance_free_functions_and_instantiate() {
    let damper = Fmu::load("MRDamper");
    let controller = Fmu::load("SeatController");
    let l = damper.lib();
    unsafe {
        let platform = std::ffi::CStr::from_ptr(l.fmi2GetTypesPlatform());
        assert_eq!(platform.to_bytes(), b"default");
        let version = std::ffi::CStr::from_ptr(l.fmi2GetVersion());
        assert_eq!(version.to_bytes(), b"2.0");
    }
    let cb = Raw::callbacks();
    let inst = |name: &str,
                kind: sys::fmi2Type,
                guid: *const std::ffi::c_char,
                resources: *const std::ffi::c_char,
                cb: *const sys::fmi2CallbackFunctions| {
        let n = CString::new(name).unwrap();
        let p = if name == "<NULL>" { null() } else { n.as_ptr() };
        unsafe { l.fmi2Instantiate(p, kind, guid, resources, cb, 0, 0) }
    };
    let cs = sys::fmi2Type_fmi2CoSimulation;
    let guid = damper.raw.guid.as_ptr();
    let res = damper.raw.resources.as_ptr();
    let refusals: [(
        &str,
        sys::fmi2Type,
        *const std::ffi::c_char,
        *const sys::fmi2CallbackFunctions,
        &str,
    ); 5] = [
        (
            "model-exchange",
            sys::fmi2Type_fmi2ModelExchange,
            guid,
            &cb,
            "Co-Simulation only",
        ),
        (
            "unknown-guid",
            cs,
            c"{00000000-0000-0000-0000-000000000000}".as_ptr(),
            &cb,
            "unknown fmuGUID",
        ),
        ("null-guid", cs, null(), &cb, "fmuGUID is NULL"),
        ("", cs, guid, &cb, "instanceName is NULL or empty"),
        ("<NULL>", cs, guid, &cb, "instanceName is NULL or empty"),
    ];
    for (name, kind, g, cbp, reason) in refusals {
        assert!(inst(name, kind, g, res, cbp).is_null(), "{name}");
        let logged = if name == "<NULL>" { "" } else { name };
        let m = messages(logged).pop().unwrap_or_default();
        assert!(m.contains(reason), "{name}: '{m}' lacks '{reason}'");
    }
    // No callbacks, or no logger: refused silently (there is nowhere to log).
    assert!(inst("no-callbacks", cs, guid, res, null()).is_null());
    let no_logger = sys::fmi2CallbackFunctions {
        logger: None,
        ..Raw::callbacks()
    };
    assert!(inst("no-logger", cs, guid, res, &no_logger).is_null());

    // The controller's GUID through the damper's copy of the binary gives a controller
    // (one binary serves both, picked by GUID): it has the Integer `strategy`.
    let c = inst(
        "controller-by-guid",
        cs,
        controller.raw.guid.as_ptr(),
        controller.raw.resources.as_ptr(),
        &cb,
    );
    assert!(!c.is_null());
    let mut strategy = 0;
    let strategy_vr = controller.vr("strategy");
    unsafe {
        assert_eq!(l.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(l.fmi2EnterInitializationMode(c), OK);
        assert_eq!(l.fmi2GetInteger(c, &strategy_vr, 1, &mut strategy), OK);
        l.fmi2FreeInstance(c);
    }
    // Its start value: the default preset's (tuned) strategy.
    let tuned = seat_controller::ControllerParams::preset(seat_controller::Preset::Tuned);
    assert_eq!(strategy, seat_controller::Choice::code(tuned.strategy));

    // No usable resource location: the damper needs none; the controller's ANFIS strategies
    // fail to initialise with the reason, its exact inverse (strategy 6) does not need one.
    for resources in [null(), c"http://example.invalid/resources".as_ptr()] {
        let d = inst("no-resources-damper", cs, guid, resources, &cb);
        assert!(!d.is_null());
        unsafe { l.fmi2FreeInstance(d) };
        for (strategy, expect) in [(5, ERROR), (6, OK)] {
            let name = format!("no-resources-controller-{strategy}");
            let c = inst(&name, cs, controller.raw.guid.as_ptr(), resources, &cb);
            assert!(!c.is_null());
            unsafe {
                assert_eq!(l.fmi2SetInteger(c, &strategy_vr, 1, &strategy), OK);
                assert_eq!(l.fmi2EnterInitializationMode(c), OK);
                assert_eq!(
                    l.fmi2ExitInitializationMode(c),
                    expect,
                    "strategy {strategy}"
                );
                l.fmi2FreeInstance(c);
            }
            if expect == ERROR {
                let m = messages(&name).pop().unwrap();
                assert!(m.contains("fmuResourceLocation"), "{m}");
            }
        }
    }
}

/// A refused set call changes nothing, even when only its last value is wrong.
#[test]
fn refused_set_calls_change_nothing() {
    for id in ["MRDamper", "SeatController"] {
        let fmu = Fmu::load(id);
        let i = fmu.running(&format!("{id}-atomic"), |_| {});
        let inputs = fmu.inputs();
        let (s, before) = i.get_real(&inputs);
        i.ok(s, "fmi2GetReal");
        let mut vrs = inputs.clone();
        vrs.push(UNKNOWN_VR);
        let values = vec![0.25; vrs.len()];
        assert_eq!(i.set_real(&vrs, &values), ERROR);
        let mut vrs = inputs.clone();
        vrs.push(fmu.outputs()[0]);
        assert_eq!(i.set_real(&vrs, &values), ERROR);
        let (s, after) = i.get_real(&inputs);
        i.ok(s, "fmi2GetReal");
        assert_eq!(before, after, "{id}: nothing was stored");
        still_works(&i);
    }
}

/// The footnotes of the state table: fixed parameters only until initialisation ends, tunable
/// ones and inputs also in stepComplete.
#[test]
fn fixed_and_tunable_parameters_after_initialization() {
    for id in ["MRDamper", "SeatController"] {
        let fmu = Fmu::load(id);
        let i = fmu.running(&format!("{id}-parameters"), |_| {});
        for var in fmu.of_type(Ty::Real).filter(|v| v.start.is_some()) {
            let s = i.set_real(&[var.vr], &[var.start.unwrap()]);
            let expected = if var.settable_in(Phase::StepComplete) {
                OK
            } else {
                ERROR
            };
            assert_eq!(s, expected, "{id}: {} in stepComplete", var.name);
            if s == ERROR {
                assert!(
                    i.last_message().contains("fixed parameter"),
                    "{}",
                    i.last_message()
                );
            }
        }
        still_works(&i);
    }
}

/// fatal is entered only through a panic caught at the ABI boundary; a state forged to say
/// fatal deserializes (the bytes are intact) but fmi2SetFMUstate refuses it.
#[test]
fn fatal_cannot_be_restored() {
    for id in ["MRDamper", "SeatController"] {
        let fmu = Fmu::load(id);
        let i = fmu.running(&format!("{id}-fatal"), |_| {});
        let forged = abi::forge_phase(&i.snapshot(), Phase::Fatal);
        let (s, mut state) = i.deserialize(&forged);
        i.ok(s, "fmi2DeSerializeFMUstate");
        assert_eq!(i.set_state(state), ERROR);
        assert!(i.last_message().contains("fatal"), "{}", i.last_message());
        i.ok(i.free_state(&mut state), "fmi2FreeFMUstate");
        assert_eq!(i.phase(), Phase::StepComplete);
        still_works(&i);
    }
}

/// MRDamper's stepFailed, as the standard describes it: the time stays at the last successful
/// communication point, outputs can be read, and fmi2SetFMUstate, fmi2Terminate or fmi2Reset
/// lead on.
#[test]
fn damper_step_failed_and_recovery() {
    let fmu = Fmu::load("MRDamper");
    let i = fmu.running("damper-step-failed", |_| {});
    i.ok(i.step(0.0, H), "fmi2DoStep");
    let mut good = i.get_state();
    fail_damper_step(&i, H);
    assert_eq!(i.phase(), Phase::StepFailed);
    assert_eq!(i.time(), H, "the last successful time is kept");
    assert!(i.outputs().iter().all(|x| x.is_finite()));
    let mut status = 0;
    let s = unsafe {
        i.lib()
            .fmi2GetStatus(i.c, sys::fmi2StatusKind_fmi2DoStepStatus, &mut status)
    };
    assert_eq!(s, DISCARD);
    // Back to the saved state: the step can be retried with a sane input.
    i.ok(i.set_state(good), "fmi2SetFMUstate");
    assert_eq!(i.phase(), Phase::StepComplete);
    i.ok(i.step(H, H), "fmi2DoStep after the restore");
    fail_damper_step(&i, 2.0 * H);
    i.ok(i.terminate(), "fmi2Terminate from stepFailed");
    assert_eq!(i.phase(), Phase::Terminated);
    i.ok(i.free_state(&mut good), "fmi2FreeFMUstate");
    still_works(&i);
}
