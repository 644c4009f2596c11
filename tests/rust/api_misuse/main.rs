//! The FMI 2.0 Co-Simulation state machine through the C ABI of every packed FMU
//! (`integration_tests::fmus`): every function that takes an instance, called in every state an
//! instance can reach, with valid and invalid arguments (among them a state of each other model);
//! the status must be the one the standard's state table and the function's definition require,
//! the state afterwards the one the standard defines, and the instance must still initialise and
//! step afterwards. Then the instance-free functions, fmi2Instantiate's refusals and every model
//! through every FMU's copy of the binary, and the states the models never enter through the API.
//!
//! How each state is reached:
//! - instantiated, initializationMode, stepComplete, terminated: the ordinary calling sequence.
//! - stepFailed: through a legal but extreme input where the model can fail a step
//!   (`integration_tests::FACTS`: MRDamper, a stroke velocity of 1 km/s makes Eq. 4 so stiff that
//!   a 1 s step exhausts the integrator's substep budget → fmi2Discard). The other models cannot
//!   fail a step (SeatController only refuses a non-positive step, which the runtime refuses
//!   first with fmi2Error, and holds its sample with fmi2Warning otherwise; SeatCab's exact step
//!   fails only past its generated road, with fmi2Error). Their stepFailed is reached through a
//!   serialized state of their own, forged to say stepFailed (checksum recomputed), restored
//!   with fmi2SetFMUstate.
//! - error: argument errors leave the state unchanged by design (README: "nothing is changed and
//!   the instance stays usable"), and only SeatCab reports a model error (`ModelError::Error`, a
//!   step past its generated road), so error is reached the same way for every FMU, through a
//!   forged state of the instance itself.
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
use integration_tests::{FailingStep, Raw, facts, fmus, messages};

use calls::*;
use case::*;
use matrix::run_matrix;
use state_table::*;
use variants::variants;

/// The matrix of every packed FMU, each in its own thread.
#[test]
fn state_table_matrix() {
    let ids = fmus();
    std::thread::scope(|s| {
        let handles: Vec<_> = ids
            .iter()
            .map(|&id| (id, s.spawn(move || run_matrix(id))))
            .collect();
        for (id, h) in handles {
            match h.join() {
                Ok(t) => assert!(t.calls > 6 * 31 && t.refused_by_state > 0, "{id}: {t:?}"),
                Err(panic) => {
                    eprintln!("the matrix of {id} failed");
                    std::panic::resume_unwind(panic)
                }
            }
        }
    });
}

/// NULL and a pointer to no instance are refused by every function that takes an instance.
/// fmi2FreeInstance is given only NULL: the runtime (ffi::free_instance) drops any non-NULL
/// pointer whose magic reads zero, so zeroed memory, or an instance freed before, would be
/// "freed" (a crash or a double free).
#[test]
fn no_instance() {
    for fmu in Fmu::all() {
        no_instance_through(&fmu);
    }
}

/// `no_instance` through one FMU's copy of the binary.
fn no_instance_through(fmu: &Fmu) {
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
            assert_eq!(*s, ERROR, "{}: call {k} with instance {c:?}", fmu.id);
        }
        assert!(s.is_null(), "no state was made");
        calls += statuses.len();
    }
    unsafe { l.fmi2FreeInstance(null_mut()) };
    println!("no instance: {} calls refused by {}", calls + 1, fmu.id);
}

#[test]
fn instance_free_functions_and_instantiate() {
    let all = Fmu::all();
    for fmu in &all {
        instantiate_through(fmu, &all);
    }
}

/// The instance-free functions and fmi2Instantiate through `fmu`'s copy of the binary: the
/// refusals, every model of `all` by its GUID, and every model without a usable resource
/// location.
fn instantiate_through(fmu: &Fmu, all: &[Fmu]) {
    let id = fmu.id;
    let l = fmu.lib();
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
    let guid = fmu.raw.guid.as_ptr();
    let res = fmu.raw.resources.as_ptr();
    let (model_exchange, unknown, null_guid) = (
        format!("{id}-model-exchange"),
        format!("{id}-unknown-guid"),
        format!("{id}-null-guid"),
    );
    let refusals: [(
        &str,
        sys::fmi2Type,
        *const std::ffi::c_char,
        *const sys::fmi2CallbackFunctions,
        &str,
    ); 5] = [
        (
            &model_exchange,
            sys::fmi2Type_fmi2ModelExchange,
            guid,
            &cb,
            "Co-Simulation only",
        ),
        (
            &unknown,
            cs,
            c"{00000000-0000-0000-0000-000000000000}".as_ptr(),
            &cb,
            "unknown fmuGUID",
        ),
        (&null_guid, cs, null(), &cb, "fmuGUID is NULL"),
        ("", cs, guid, &cb, "instanceName is NULL or empty"),
        ("<NULL>", cs, guid, &cb, "instanceName is NULL or empty"),
    ];
    for (name, kind, g, cbp, reason) in refusals {
        assert!(inst(name, kind, g, res, cbp).is_null(), "{id}: {name}");
        let logged = if name == "<NULL>" { "" } else { name };
        let m = messages(logged).pop().unwrap_or_default();
        assert!(m.contains(reason), "{id}: {name}: '{m}' lacks '{reason}'");
    }
    // No callbacks, or no logger: refused silently (there is nowhere to log).
    assert!(inst(&format!("{id}-no-callbacks"), cs, guid, res, null()).is_null());
    let no_logger = sys::fmi2CallbackFunctions {
        logger: None,
        ..Raw::callbacks()
    };
    assert!(inst(&format!("{id}-no-logger"), cs, guid, res, &no_logger).is_null());

    // One binary serves every model, picked by GUID: each model's GUID through this FMU's copy
    // of the binary gives an instance of that model (its FMU state names that GUID) that
    // initialises and steps.
    for other in all {
        let name = format!("{}-by-guid-through-{id}", other.id);
        let c = inst(
            &name,
            cs,
            other.raw.guid.as_ptr(),
            other.raw.resources.as_ptr(),
            &cb,
        );
        assert!(!c.is_null(), "{name}: {:?}", messages(&name));
        let ok = |s: Status, what: &str| {
            assert_eq!(s, OK, "{name}: {what}: {:?}", messages(&name).pop());
        };
        unsafe {
            ok(l.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), "setup");
            ok(l.fmi2EnterInitializationMode(c), "enter");
            ok(l.fmi2ExitInitializationMode(c), "exit");
            ok(l.fmi2DoStep(c, 0.0, H, 1), "step");
            let mut state = null_mut();
            ok(l.fmi2GetFMUstate(c, &mut state), "fmi2GetFMUstate");
            let mut n = 0usize;
            ok(l.fmi2SerializedFMUstateSize(c, state, &mut n), "size");
            let mut bytes = vec![0u8; n];
            ok(
                l.fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr().cast(), n),
                "serialize",
            );
            ok(l.fmi2FreeFMUstate(c, &mut state), "fmi2FreeFMUstate");
            assert_eq!(
                abi::serialized_guid(&bytes).as_bytes(),
                other.raw.guid.to_bytes(),
                "{name}: an instance of {}",
                other.id
            );
            l.fmi2FreeInstance(c);
        }
    }

    // No usable resource location: every model instantiates; one whose FMU packs no resources
    // also initialises (the controller's strategies that need them: below).
    for resources in [null(), c"http://example.invalid/resources".as_ptr()] {
        let name = format!("{id}-no-resources");
        let c = inst(&name, cs, guid, resources, &cb);
        assert!(!c.is_null(), "{name}: {:?}", messages(&name));
        if packed_resources(id).is_empty() {
            unsafe {
                assert_eq!(l.fmi2EnterInitializationMode(c), OK, "{name}");
                assert_eq!(l.fmi2ExitInitializationMode(c), OK, "{name}");
                assert_eq!(l.fmi2DoStep(c, 0.0, H, 1), OK, "{name}");
            }
        }
        unsafe { l.fmi2FreeInstance(c) };
    }
}

/// The files under `resources/` of the packed FMU `id`.
fn packed_resources(id: &str) -> Vec<String> {
    let file = std::fs::File::open(integration_tests::fmu_path(id)).unwrap();
    let zip = zip::ZipArchive::new(file).unwrap();
    zip.file_names()
        .filter(|n| n.starts_with("resources/") && !n.ends_with('/'))
        .map(str::to_owned)
        .collect()
}

/// Without a usable resource location the controller's ANFIS strategies fail to initialise with
/// the reason; its exact inverse (strategy 6) does not need one.
#[test]
fn controller_strategies_without_resources() {
    let controller = Fmu::load("SeatController");
    let l = controller.lib();
    let cb = Raw::callbacks();
    let strategy_vr = controller.vr("strategy");
    // Its start value: the default strategy.
    let i = controller.running("controller-default-strategy", |_| {});
    let mut strategy = 0;
    unsafe {
        i.ok(
            l.fmi2GetInteger(i.c, &strategy_vr, 1, &mut strategy),
            "fmi2GetInteger",
        );
    }
    let tuned = seat_controller::ControllerParams::start();
    assert_eq!(strategy, seat_controller::Choice::code(tuned.strategy));
    for resources in [null(), c"http://example.invalid/resources".as_ptr()] {
        for (strategy, expect) in [(5, ERROR), (6, OK)] {
            let name = format!("no-resources-controller-{strategy}");
            let n = CString::new(name.as_str()).unwrap();
            let c = unsafe {
                l.fmi2Instantiate(
                    n.as_ptr(),
                    sys::fmi2Type_fmi2CoSimulation,
                    controller.raw.guid.as_ptr(),
                    resources,
                    &cb,
                    0,
                    0,
                )
            };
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
    for id in fmus() {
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
    for id in fmus() {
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
    for id in fmus() {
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

/// stepFailed as the standard describes it, for every FMU that can fail a step
/// (`integration_tests::FACTS`): the time stays at the last successful communication point,
/// outputs can be read, and fmi2SetFMUstate, fmi2Terminate or fmi2Reset lead on.
#[test]
fn step_failed_and_recovery() {
    let failing: Vec<(&str, FailingStep)> = fmus()
        .into_iter()
        .filter_map(|id| facts(id).failing_step.map(|f| (id, f)))
        .collect();
    assert!(!failing.is_empty(), "no FMU can fail a step");
    for (id, f) in failing {
        step_failed_and_recovery_of(&Fmu::load(id), &f);
    }
}

fn step_failed_and_recovery_of(fmu: &Fmu, failing: &FailingStep) {
    let i = fmu.running(&format!("{}-step-failed", fmu.id), |_| {});
    i.ok(i.step(0.0, H), "fmi2DoStep");
    let mut good = i.get_state();
    fail_step(&i, H, failing);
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
    fail_step(&i, 2.0 * H, failing);
    i.ok(i.terminate(), "fmi2Terminate from stepFailed");
    assert_eq!(i.phase(), Phase::Terminated);
    i.ok(i.free_state(&mut good), "fmi2FreeFMUstate");
    still_works(&i);
}
