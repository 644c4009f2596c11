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
    /// A live FMU state of the other model, and its serialized form.
    pub(crate) other_model_state: fmi2FMUstate,
    pub(crate) other_model_bytes: Vec<u8>,
    /// Zeroed memory: a pointer to something that is not an FMU object.
    pub(crate) garbage: Vec<u64>,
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
pub(crate) fn fail_damper_step(i: &Instance, t: f64) {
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

/// Objects of another instance and of the other model, for the calls that take them.
pub(crate) struct Others<'a> {
    pub(crate) same_model: Instance<'a>,
    pub(crate) other_model: Instance<'a>,
    pub(crate) foreign: Foreign,
}

impl<'a> Others<'a> {
    pub(crate) fn new(fmu: &'a Fmu, other: &'a Fmu) -> Others<'a> {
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
