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

#[path = "../abi.rs"]
mod abi;
mod calls;
mod case;
mod matrix;
mod state_table;
mod variants;

use std::collections::HashMap;
use std::ffi::CString;
use std::ptr::{null, null_mut};

use abi::{
    CStrings, DISCARD, ERROR, Fmu, H, Instance, OK, Phase, Status, Ty, WARNING, status_name,
};
use fmi::fmi2::binding::{self as sys, fmi2FMUstate};
use integration_tests::{Raw, messages};

use calls::*;
use case::*;
use matrix::run_matrix;
use state_table::*;
use variants::variants;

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
    // Its start value: the default strategy.
    let tuned = seat_controller::ControllerParams::start();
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
