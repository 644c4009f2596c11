//! The C-ABI functions on the lag model: refusals, states, pointers, value checks, stepping,
//! panics and logging.

use super::*;

#[test]
fn instantiate_refuses_what_cannot_work() {
    let cb = callbacks();
    let g = guid();
    let inst = |name: *const std::ffi::c_char,
                kind,
                guid: *const std::ffi::c_char,
                cb: *const sys::fmi2CallbackFunctions| unsafe {
        ffi::instantiate(&MODELS, name, kind, guid, std::ptr::null(), cb, 0, 0)
    };
    let co = sys::fmi2Type_fmi2CoSimulation;
    assert!(inst(c"refuse1".as_ptr(), co, g.as_ptr(), std::ptr::null()).is_null());
    assert!(inst(std::ptr::null(), co, g.as_ptr(), &cb).is_null());
    assert!(inst(c"".as_ptr(), co, g.as_ptr(), &cb).is_null());
    assert!(inst(c"refuse2".as_ptr(), co, c"{wrong}".as_ptr(), &cb).is_null());
    assert!(last_message("refuse2").contains("unknown fmuGUID {wrong}"));
    assert!(
        inst(
            c"refuse3".as_ptr(),
            sys::fmi2Type_fmi2ModelExchange,
            g.as_ptr(),
            &cb
        )
        .is_null()
    );
    assert!(last_message("refuse3").contains("Co-Simulation only"));
    assert!(inst(c"refuse4".as_ptr(), co, std::ptr::null(), &cb).is_null());
    let no_logger = sys::fmi2CallbackFunctions { logger: None, ..cb };
    assert!(inst(c"refuse5".as_ptr(), co, g.as_ptr(), &no_logger).is_null());
}

#[test]
fn wrong_state_is_an_error_and_harmless() {
    let f = Fmu::new("state1");
    f.expect_error(
        f.step(0.0, 0.1),
        &["fmi2DoStep", "instantiated", "stepComplete"],
    );
    f.expect_error(f.get_real(1).0, &["fmi2GetReal", "instantiated"]);
    f.expect_error(
        unsafe { ffi::exit_initialization_mode(f.c) },
        &["fmi2ExitInitializationMode"],
    );
    f.expect_error(
        unsafe { ffi::cancel_step(f.c) },
        &["never runs asynchronously"],
    );
    assert_eq!(unsafe { ffi::enter_initialization_mode(f.c) }, OK);
    assert_eq!(unsafe { ffi::exit_initialization_mode(f.c) }, OK);
    assert_eq!(f.step(0.0, 0.1), OK);
    f.expect_error(
        unsafe { ffi::setup_experiment(f.c, 0, 0.0, 0.0, 0, 0.0) },
        &["stepComplete"],
    );
    assert_eq!(unsafe { ffi::terminate(f.c) }, OK);
    f.expect_error(f.step(0.1, 0.1), &["terminated"]);
    assert_eq!(f.get_real(1).0, OK, "outputs stay readable after terminate");
    assert_eq!(unsafe { ffi::reset(f.c) }, OK);
    assert_eq!(unsafe { ffi::enter_initialization_mode(f.c) }, OK);
}

#[test]
fn null_and_garbage_pointers_are_refused() {
    let f = Fmu::running("null1", 10.0);
    f.expect_error(
        unsafe { ffi::set_real(f.c, std::ptr::null(), 1, &1.0) },
        &["'vr' is NULL"],
    );
    f.expect_error(
        unsafe { ffi::get_real(f.c, &0, 1, std::ptr::null_mut()) },
        &["'value' is NULL"],
    );
    assert_eq!(
        unsafe { ffi::set_real(f.c, std::ptr::null(), 0, std::ptr::null()) },
        OK
    );
    assert_eq!(
        unsafe { ffi::do_step(std::ptr::null_mut(), 0.0, 0.1, 0) },
        ERROR
    );
    let mut garbage = [0u64; 64];
    assert_eq!(
        unsafe { ffi::do_step(garbage.as_mut_ptr().cast(), 0.0, 0.1, 0) },
        ERROR
    );
    f.expect_error(
        unsafe { ffi::get_fmu_state(f.c, std::ptr::null_mut()) },
        &["'FMUstate' is NULL"],
    );
    f.expect_error(
        unsafe { ffi::set_fmu_state(f.c, std::ptr::null_mut()) },
        &["'FMUstate' is NULL"],
    );
    f.expect_error(
        unsafe { ffi::set_fmu_state(f.c, garbage.as_mut_ptr().cast()) },
        &["not a live state"],
    );
    let mut null_state: sys::fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(unsafe { ffi::free_fmu_state(f.c, &mut null_state) }, OK);
    let mut v = 0.0;
    f.expect_error(
        unsafe { ffi::get_real_status(f.c, 99, &mut v) },
        &["not an fmi2StatusKind"],
    );
    assert_eq!(f.step(0.0, 0.1), OK, "still usable");
}

#[test]
fn set_checks_every_value_before_storing_any() {
    let f = Fmu::running("set1", 10.0);
    f.expect_error(f.set_real(0, f64::NAN), &["'u'", "not a finite number"]);
    f.expect_error(f.set_real(0, f64::INFINITY), &["'u'", "not a finite"]);
    f.expect_error(f.set_real(2, 1e-4), &["'T'", "below the minimum 0.001 s"]);
    f.expect_error(
        f.set_real(7, 1.0),
        &["value reference 7", "not a Real variable"],
    );
    f.expect_error(f.set_real(1, 1.0), &["'y' is an output"]);
    let (vrs, vals) = ([0u32, 2], [2.0, -1.0]);
    f.expect_error(
        unsafe { ffi::set_real(f.c, vrs.as_ptr(), 2, vals.as_ptr()) },
        &["'T'"],
    );
    assert_eq!(f.get_real(0).1, 0.0, "nothing stored when one value is bad");
    f.expect_error(
        f.set_real(2, 200.0),
        &[
            "'T': above 100 s is refused by the model",
            "nothing was changed",
        ],
    );
    assert_eq!(f.get_real(2).1, 1.0);
    assert_eq!(f.set_real(2, 2.0), OK, "tunable parameter between steps");
    let mode = 1u32 - 1;
    f.expect_error(
        unsafe { ffi::set_integer(f.c, &mode, 1, &2) },
        &["'mode' is a fixed parameter"],
    );
    let label = 0u32;
    f.expect_error(
        unsafe { ffi::set_string(f.c, &label, 1, &c"x".as_ptr()) },
        &["'label'"],
    );
}

#[test]
fn parameters_checked_before_initialisation() {
    let f = Fmu::new("init1");
    let mode = 0u32;
    f.expect_error(
        unsafe { ffi::set_integer(f.c, &mode, 1, &9) },
        &["'mode'", "outside [0, 3]"],
    );
    assert_eq!(unsafe { ffi::set_integer(f.c, &mode, 1, &3) }, OK);
    let label = 0u32;
    assert_eq!(
        unsafe { ffi::set_string(f.c, &label, 1, &c"".as_ptr()) },
        OK
    );
    let null: sys::fmi2String = std::ptr::null();
    f.expect_error(
        unsafe { ffi::set_string(f.c, &label, 1, &null) },
        &["fmi2SetString: value[0] is NULL"],
    );
    assert_eq!(unsafe { ffi::enter_initialization_mode(f.c) }, OK);
    f.expect_error(
        unsafe { ffi::exit_initialization_mode(f.c) },
        &["'label': must not be empty", "stays in initialization mode"],
    );
    f.expect_error(f.get_real(1).0, &["'label'"]);
    assert_eq!(
        unsafe { ffi::set_string(f.c, &label, 1, &c"ok".as_ptr()) },
        OK
    );
    assert_eq!(unsafe { ffi::exit_initialization_mode(f.c) }, OK);
    let mut s: sys::fmi2String = std::ptr::null();
    assert_eq!(unsafe { ffi::get_string(f.c, &label, 1, &mut s) }, OK);
    assert_eq!(unsafe { CStr::from_ptr(s) }, c"ok");
}

#[test]
fn stepping_matches_the_exact_solution_and_checks_time() {
    let f = Fmu::running("step1", 1.0);
    assert_eq!(f.set_real(0, 1.0), OK);
    assert_eq!(
        f.get_real(1).1,
        0.5,
        "direct feedthrough after setting the input"
    );
    let mut t = 0.0;
    for _ in 0..10 {
        assert_eq!(f.step(t, 0.05), OK);
        t += 0.05;
    }
    let want = 1.0 - (-0.5f64).exp() + FEEDTHROUGH;
    assert!((f.get_real(1).1 - want).abs() < 1e-12);
    f.expect_error(f.step(t, 0.0), &["communicationStepSize 0"]);
    f.expect_error(f.step(t, -0.1), &["communicationStepSize -0.1"]);
    f.expect_error(f.step(t, f64::NAN), &["communicationStepSize NaN"]);
    f.expect_error(f.step(t + 0.1, 0.1), &["does not match the FMU's time"]);
    f.expect_error(f.step(t, 0.6), &["past the stop time 1 s"]);
    assert_eq!(f.step(t, 0.5), OK, "usable after the refusals");
}

#[test]
fn discard_keeps_the_state_and_reports_last_time() {
    let f = Fmu::running("discard1", 10.0);
    assert_eq!(f.step(0.0, 0.1), OK);
    assert_eq!(f.set_real(0, 2e6), OK);
    assert_eq!(f.step(0.1, 0.1), DISCARD);
    assert!(last_message("discard1").contains("input too large"));
    let mut t = 0.0;
    assert_eq!(
        unsafe { ffi::get_real_status(f.c, sys::fmi2StatusKind_fmi2LastSuccessfulTime, &mut t) },
        OK
    );
    assert_eq!(t, 0.1);
    let mut b = 1;
    assert_eq!(
        unsafe { ffi::get_boolean_status(f.c, sys::fmi2StatusKind_fmi2Terminated, &mut b) },
        OK
    );
    assert_eq!(b, 0);
    let mut st = OK;
    assert_eq!(
        unsafe { ffi::get_status(f.c, sys::fmi2StatusKind_fmi2DoStepStatus, &mut st) },
        DISCARD
    );
    f.expect_error(f.step(0.1, 0.1), &["stepFailed"]);
    assert_eq!(unsafe { ffi::terminate(f.c) }, OK);
}

#[test]
fn a_panic_becomes_fatal_and_the_instance_can_be_freed() {
    let f = Fmu::running("panic1", 10.0);
    assert_eq!(f.set_real(0, PANIC_INPUT), OK);
    assert_eq!(f.step(0.0, 0.1), FATAL);
    assert!(last_message("panic1").contains("test panic"));
    f.expect_error(f.get_real(1).0, &["fatal"]);
}

#[test]
fn debug_logging_rejects_unknown_categories() {
    let f = Fmu::new("log1");
    let cats = [c"logEvents".as_ptr(), c"logBogus".as_ptr()];
    f.expect_error(
        unsafe { ffi::set_debug_logging(f.c, 1, 2, cats.as_ptr()) },
        &["logBogus"],
    );
    assert_eq!(
        unsafe { ffi::set_debug_logging(f.c, 1, 1, cats.as_ptr()) },
        OK
    );
    f.expect_error(
        unsafe { ffi::set_debug_logging(f.c, 1, 1, std::ptr::null()) },
        &["'categories' is NULL"],
    );
    assert_eq!(unsafe { ffi::enter_initialization_mode(f.c) }, OK);
    assert_eq!(unsafe { ffi::exit_initialization_mode(f.c) }, OK);
    assert!(
        messages("log1")
            .iter()
            .any(|m| m.contains("initialised at t = 0 s"))
    );
}

#[test]
fn a_non_finite_output_is_an_error_not_a_value() {
    let f = Fmu::running("overflow1", 10.0);
    assert_eq!(f.set_real(0, OVERFLOW_INPUT), OK);
    f.expect_error(f.get_real(1).0, &["output 'y' = inf is not finite"]);
    f.expect_error(
        f.step(0.0, 0.1),
        &["fmi2DoStep at t = 0 s", "output 'y' = inf"],
    );
    f.expect_error(f.step(0.0, 0.1), &["called in state error"]);
    assert_eq!(
        unsafe { ffi::reset(f.c) },
        OK,
        "a reset recovers the instance"
    );
}

#[test]
fn outputs_are_never_negative_zero() {
    let f = Fmu::running("negzero", 10.0);
    assert_eq!(f.set_real(0, NEGATIVE_ZERO_INPUT), OK);
    let (s, y) = f.get_real(1);
    assert_eq!((s, y.to_bits()), (OK, 0.0f64.to_bits()), "feedthrough");
    assert_eq!(f.step(0.0, 0.1), OK);
    assert_eq!(f.get_real(1).1.to_bits(), 0.0f64.to_bits(), "after a step");
}
