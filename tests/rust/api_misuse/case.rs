//! One call of the matrix: an instance brought to a state, what the call must return and
//! leave, the foreign objects it may be given, and the check that the instance still works.

use super::*;

/// What an allowed call must return.
#[derive(Clone, Copy)]
pub(crate) enum Expect {
    Success,
    /// fmi2Error with a logged message containing each word.
    Refused(&'static [&'static str]),
    /// This status (fmi2Discard for a status kind this FMU cannot report).
    Returns(Status),
}

/// The state after an allowed call that returned what was expected.
#[derive(Clone, Copy)]
pub(crate) enum After {
    Same,
    To(Phase),
    Freed,
}

/// One argument variant of one function.
pub(crate) struct Variant {
    pub(crate) func: &'static str,
    pub(crate) label: String,
    /// Arguments a correct master could pass (so a refusal must name the state when the table
    /// forbids the call).
    pub(crate) valid: bool,
    pub(crate) expect: Expect,
    pub(crate) after: After,
    pub(crate) call: Box<dyn Fn(&mut Case) -> Status>,
}

/// Objects from elsewhere that calls receive as arguments.
pub(crate) struct Foreign {
    /// A live FMU state of another instance of the same model, in stepComplete at 3 ms.
    pub(crate) other_instance_state: fmi2FMUstate,
    /// A live FMU state of each other packed model, and its serialized form, in the order of
    /// `fmus()` without this one.
    pub(crate) other_models: Vec<OtherModel>,
    /// Zeroed memory: a pointer to something that is not an FMU object.
    pub(crate) garbage: Vec<u64>,
}

pub(crate) struct OtherModel {
    pub(crate) state: fmi2FMUstate,
    pub(crate) bytes: Vec<u8>,
}

/// One call: a fresh instance in `phase`.
pub(crate) struct Case<'a> {
    pub(crate) fmu: &'a Fmu,
    pub(crate) inst: Instance<'a>,
    pub(crate) phase: Phase,
    /// The FMU's time in `phase`.
    pub(crate) t: f64,
    pub(crate) foreign: &'a Foreign,
    /// FMU states the call created, freed afterwards.
    pub(crate) created: Vec<fmi2FMUstate>,
}

impl Case<'_> {
    pub(crate) fn lib(&self) -> &sys::Fmi2Binding {
        self.fmu.lib()
    }
    pub(crate) fn c(&self) -> sys::fmi2Component {
        self.inst.c
    }
    pub(crate) fn garbage(&self) -> *mut std::ffi::c_void {
        self.foreign.garbage.as_ptr() as *mut _
    }
    /// A state of this instance taken now.
    pub(crate) fn own_state(&mut self) -> fmi2FMUstate {
        let s = self.inst.get_state();
        self.created.push(s);
        s
    }
    pub(crate) fn own_bytes(&mut self) -> Vec<u8> {
        self.inst.snapshot()
    }
}

/// Time of the instances that reach stepComplete: two steps of 1 ms.
pub(crate) const T_RUNNING: f64 = 2e-3;

/// A fresh instance in `phase` (see the module docs for how each is reached).
pub(crate) fn enter<'a>(fmu: &'a Fmu, name: &str, phase: Phase) -> (Instance<'a>, f64) {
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
    match (phase, facts(fmu.id).failing_step) {
        (Phase::StepFailed, Some(failing)) => fail_step(&i, t, &failing),
        (Phase::Terminated, _) => i.ok(i.terminate(), "fmi2Terminate"),
        (Phase::StepFailed | Phase::Error, _) => i.force_phase(phase),
        _ => {}
    }
    assert_eq!(i.phase(), phase, "{name}");
    (i, t)
}

/// A legal step the model cannot complete (`integration_tests::FACTS`; see the module docs).
pub(crate) fn fail_step(i: &Instance, t: f64, failing: &FailingStep) {
    let v = i.fmu.vr(failing.input);
    i.ok(
        i.set_real(&[v], &[failing.value]),
        &format!("{} = {}", failing.input, failing.value),
    );
    let s = i.step(t, failing.h);
    assert_eq!(
        s,
        DISCARD,
        "{}: {}: {}",
        i.fmu.id,
        status_name(s),
        i.last_message()
    );
    assert!(
        i.last_message().contains(failing.message),
        "{}: {}",
        i.fmu.id,
        i.last_message()
    );
}

/// After the call: bring the instance to stepComplete by the shortest legal path and step it.
pub(crate) fn still_works(i: &Instance) {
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

/// Objects of another instance and of every other model, for the calls that take them.
pub(crate) struct Others<'a> {
    pub(crate) same_model: Instance<'a>,
    pub(crate) other_models: Vec<Instance<'a>>,
    pub(crate) foreign: Foreign,
}

impl<'a> Others<'a> {
    /// `others`: every packed FMU but `fmu`.
    pub(crate) fn new(fmu: &'a Fmu, others: &'a [Fmu]) -> Others<'a> {
        let same_model = fmu.running(&format!("{}-other-instance", fmu.id), |_| {});
        for k in 0..3 {
            same_model.ok(same_model.step(k as f64 * H, H), "fmi2DoStep");
        }
        let other_models: Vec<Instance> = others
            .iter()
            .map(|o| o.running(&format!("{}-other-model-{}", fmu.id, o.id), |_| {}))
            .collect();
        let states = other_models
            .iter()
            .map(|i| {
                let state = i.get_state();
                OtherModel {
                    state,
                    bytes: i.serialize(state),
                }
            })
            .collect();
        Others {
            foreign: Foreign {
                other_instance_state: same_model.get_state(),
                other_models: states,
                garbage: vec![0u64; 1 << 13],
            },
            same_model,
            other_models,
        }
    }
}

impl Drop for Others<'_> {
    fn drop(&mut self) {
        let f = &mut self.foreign;
        self.same_model.free_state(&mut f.other_instance_state);
        for (i, o) in self.other_models.iter().zip(&mut f.other_models) {
            i.free_state(&mut o.state);
        }
    }
}
