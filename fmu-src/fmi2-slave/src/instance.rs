//! One FMU instance: the runtime's bookkeeping around a model, in safe Rust. The C ABI layer
//! (`ffi`) turns pointers into slices and calls these methods after the state-machine check.

use std::any::Any;
use std::ffi::CString;

use crate::logger::{Category, Logger, ModelLog};
use crate::machine::Phase;
use crate::model::{Experiment, InstanceContext, ModelError, Outcome, Values};
use crate::registry::{DynModel, ModelEntry};
use crate::snapshot::{Frame, LIVE_STATE, StateBox};
use crate::sys;
use crate::variables::{BaseType, Causality, Kind, ModelInfo, Variability, Variable};

/// FMI status codes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
}

impl Status {
    pub fn raw(self) -> sys::fmi2Status {
        match self {
            Status::Ok => sys::fmi2Status_fmi2OK,
            Status::Warning => sys::fmi2Status_fmi2Warning,
            Status::Discard => sys::fmi2Status_fmi2Discard,
            Status::Error => sys::fmi2Status_fmi2Error,
            Status::Fatal => sys::fmi2Status_fmi2Fatal,
        }
    }
}

/// Marks a live instance; cleared by `fmi2FreeInstance`.
pub(crate) const LIVE_INSTANCE: u64 = 0x4d52_5345_4154_494e;

/// Relative tolerance when comparing the master's communication point with the FMU's time.
const TIME_EPS: f64 = 1e-9;

pub struct Instance {
    pub(crate) magic: u64,
    pub(crate) log: Logger,
    pub(crate) phase: Phase,
    entry: &'static ModelEntry,
    info: &'static ModelInfo,
    guid: String,
    ctx: InstanceContext,
    model: Box<dyn DynModel>,
    values: Values,
    experiment: Experiment,
    time: f64,
    last_successful_time: f64,
    /// Inputs or parameters changed since the outputs were last computed.
    outputs_stale: bool,
    /// Storage behind the pointers `fmi2GetString` hands out (valid until the next call).
    pub(crate) string_out: Vec<CString>,
    /// The variables of each base type indexed by value reference (contiguous: `ModelInfo::check`).
    by_vr: [Vec<&'static Variable>; 4],
    /// The value references of the Real outputs, checked for finiteness whenever the model
    /// computed them.
    real_outputs: Vec<u32>,
}

fn index_by_vr(info: &'static ModelInfo) -> [Vec<&'static Variable>; 4] {
    let mut by_vr: [Vec<&'static Variable>; 4] = Default::default();
    for v in info.variables {
        by_vr[v.base_type() as usize].push(v);
    }
    for list in &mut by_vr {
        list.sort_by_key(|v| v.vr);
    }
    by_vr
}

/// The value type of one of the four `fmi2Get/Set…` families.
pub(crate) trait Scalar: Copy {
    const TYPE: BaseType;
    fn store(v: &mut Values) -> &mut Vec<Self>;
    /// Checks a value against the variable's declaration; the error says why.
    fn check(var: &Variable, value: Self) -> Result<(), String>;
    /// Whether the value is a finite number (every Integer and Boolean is).
    fn finite(self) -> bool {
        true
    }
}

impl Scalar for f64 {
    const TYPE: BaseType = BaseType::Real;
    fn store(v: &mut Values) -> &mut Vec<Self> {
        &mut v.real
    }
    #[inline]
    fn check(var: &Variable, value: f64) -> Result<(), String> {
        let ok = if value.is_finite() {
            match var.kind {
                Kind::Real { min, max, .. } => {
                    min.is_none_or(|lo| value >= lo) && max.is_none_or(|hi| value <= hi)
                }
                _ => true,
            }
        } else {
            var.non_finite_ok
        };
        if ok {
            Ok(())
        } else {
            Err(real_refusal(var, value))
        }
    }
    #[inline]
    fn finite(self) -> bool {
        self.is_finite()
    }
}

/// Why [`Scalar::check`] refused the Real `value` of `var`.
#[cold]
fn real_refusal(var: &Variable, value: f64) -> String {
    if !value.is_finite() {
        return format!("{value} is not a finite number");
    }
    let Kind::Real { min, max, unit, .. } = var.kind else {
        return format!("{value} is refused");
    };
    let u = unit.map(|u| format!(" {u}")).unwrap_or_default();
    match (min, max) {
        (Some(lo), _) if value < lo => format!("{value}{u} is below the minimum {lo}{u}"),
        (_, Some(hi)) if value > hi => format!("{value}{u} is above the maximum {hi}{u}"),
        _ => format!("{value}{u} is refused"),
    }
}

impl Scalar for i32 {
    const TYPE: BaseType = BaseType::Integer;
    fn store(v: &mut Values) -> &mut Vec<Self> {
        &mut v.integer
    }
    fn check(var: &Variable, value: i32) -> Result<(), String> {
        match var.kind {
            Kind::Integer { min, max, .. }
                if min.is_some_and(|lo| value < lo) || max.is_some_and(|hi| value > hi) =>
            {
                Err(format!(
                    "{value} is outside [{}, {}]",
                    min.unwrap_or(i32::MIN),
                    max.unwrap_or(i32::MAX)
                ))
            }
            Kind::Enumeration { ty, .. } if ty.item(value).is_none() => Err(format!(
                "{value} is not an item of {}: {}",
                ty.name,
                ty.item_list()
            )),
            _ => Ok(()),
        }
    }
}

impl Scalar for bool {
    const TYPE: BaseType = BaseType::Boolean;
    fn store(v: &mut Values) -> &mut Vec<Self> {
        &mut v.boolean
    }
    fn check(_: &Variable, _: bool) -> Result<(), String> {
        Ok(())
    }
}

impl Instance {
    pub(crate) fn new(
        entry: &'static ModelEntry,
        guid: String,
        ctx: InstanceContext,
        log: Logger,
    ) -> Result<Box<Instance>, (Logger, String)> {
        let info = (entry.info)();
        let values = Values::start(info);
        let model = match (entry.instantiate)(&ctx, &values) {
            Ok(m) => m,
            Err(e) => return Err((log, e.to_string())),
        };
        Ok(Box::new(Instance {
            magic: LIVE_INSTANCE,
            log,
            phase: Phase::Instantiated,
            entry,
            info,
            guid,
            ctx,
            model,
            values,
            experiment: Experiment {
                tolerance: None,
                start_time: 0.0,
                stop_time: None,
            },
            time: 0.0,
            last_successful_time: 0.0,
            outputs_stale: true,
            string_out: Vec::new(),
            by_vr: index_by_vr(info),
            real_outputs: info
                .variables
                .iter()
                .filter(|v| v.causality == Causality::Output && v.base_type() == BaseType::Real)
                .map(|v| v.vr)
                .collect(),
        }))
    }

    /// Log `message` with `status` and return the status.
    pub(crate) fn fail(&self, status: Status, message: &str) -> Status {
        self.log.log(status.raw(), Category::Error, message);
        status
    }

    pub(crate) fn event(&self, message: &str) {
        self.log
            .log(sys::fmi2Status_fmi2OK, Category::Events, message);
    }

    #[inline]
    pub(crate) fn trace(&self, message: impl FnOnce() -> String) {
        if self.log.wants(Category::Calls) {
            self.log
                .log(sys::fmi2Status_fmi2OK, Category::Calls, &message());
        }
    }

    #[cfg(test)]
    pub(crate) fn values(&self) -> &Values {
        &self.values
    }

    fn variable(&self, t: BaseType, vr: u32) -> Option<&'static Variable> {
        self.by_vr[t as usize].get(vr as usize).copied()
    }

    pub(crate) fn setup_experiment(&mut self, e: Experiment) -> Status {
        if !e.start_time.is_finite() {
            return self.fail(
                Status::Error,
                "fmi2SetupExperiment: startTime is not finite",
            );
        }
        if let Some(tol) = e.tolerance
            && !(tol.is_finite() && tol > 0.0)
        {
            return self.fail(
                Status::Error,
                &format!("fmi2SetupExperiment: tolerance {tol} must be a positive number"),
            );
        }
        if let Some(stop) = e.stop_time
            && !(stop.is_finite() && stop >= e.start_time)
        {
            return self.fail(
                Status::Error,
                &format!(
                    "fmi2SetupExperiment: stopTime {stop} is not a finite time at or after startTime {}",
                    e.start_time
                ),
            );
        }
        self.experiment = e;
        self.time = e.start_time;
        self.last_successful_time = e.start_time;
        Status::Ok
    }

    pub(crate) fn enter_initialization_mode(&mut self) -> Status {
        self.phase = Phase::InitializationMode;
        self.outputs_stale = true;
        Status::Ok
    }

    /// Make the Real outputs presentable: `-0` becomes `0`; then the first the model left NaN or
    /// infinite, as an error message.
    #[inline]
    fn check_outputs(&mut self) -> Result<(), String> {
        let mut bad = None;
        for &vr in &self.real_outputs {
            let x = &mut self.values.real[vr as usize];
            *x += 0.0; // -0 + 0 = +0; every other value, NaN included, is unchanged
            if bad.is_none() && !x.is_finite() {
                bad = Some(vr);
            }
        }
        match bad {
            Some(vr) => Err(self.non_finite_output(vr)),
            None => Ok(()),
        }
    }

    #[cold]
    fn non_finite_output(&self, vr: u32) -> String {
        let name = self.variable(BaseType::Real, vr).map_or("?", |v| v.name);
        format!(
            "output '{name}' = {} is not finite: inputs or parameters outside the model's range?",
            self.values.real[vr as usize]
        )
    }

    /// Configure the model from the current values (initialisation), or say which value is wrong;
    /// `Ok(true)` when something was warned about.
    fn configure(&mut self) -> Result<bool, String> {
        let mut log = ModelLog {
            logger: &self.log,
            warned: false,
        };
        self.model
            .initialize(&mut self.values, &self.experiment, &mut log)
            .map_err(|e| e.to_string())?;
        let outcome = self
            .model
            .compute_outputs(&mut self.values, &mut log)
            .map_err(|e| e.message().to_owned())?;
        let warned = log.warned || outcome == Outcome::Warning;
        self.check_outputs()?;
        self.outputs_stale = false;
        Ok(warned)
    }

    /// The outputs for the present inputs (direct feedthrough); `Ok(true)` when the model warned.
    fn compute_outputs(&mut self) -> Result<bool, String> {
        let mut log = ModelLog {
            logger: &self.log,
            warned: false,
        };
        let outcome = self
            .model
            .compute_outputs(&mut self.values, &mut log)
            .map_err(|e| e.message().to_owned())?;
        let warned = log.warned || outcome == Outcome::Warning;
        self.check_outputs()?;
        self.outputs_stale = false;
        Ok(warned)
    }

    pub(crate) fn exit_initialization_mode(&mut self) -> Status {
        match self.configure() {
            Ok(warned) => {
                self.phase = Phase::StepComplete;
                self.event(&format!(
                    "initialised at t = {} s{}",
                    self.time,
                    self.experiment
                        .stop_time
                        .map(|s| format!(", stop time {s} s"))
                        .unwrap_or_default()
                ));
                if warned { Status::Warning } else { Status::Ok }
            }
            Err(e) => self.fail(
                Status::Error,
                &format!(
                    "fmi2ExitInitializationMode: {e}; the instance stays in initialization mode"
                ),
            ),
        }
    }

    pub(crate) fn terminate(&mut self) -> Status {
        self.phase = Phase::Terminated;
        Status::Ok
    }

    pub(crate) fn reset(&mut self) -> Status {
        let values = Values::start(self.info);
        match (self.entry.instantiate)(&self.ctx, &values) {
            Ok(model) => {
                self.model = model;
                self.values = values;
                self.phase = Phase::Instantiated;
                self.experiment = Experiment {
                    tolerance: None,
                    start_time: 0.0,
                    stop_time: None,
                };
                self.time = 0.0;
                self.last_successful_time = 0.0;
                self.outputs_stale = true;
                Status::Ok
            }
            Err(e) => {
                self.phase = Phase::Error;
                self.fail(Status::Error, &format!("fmi2Reset: {e}"))
            }
        }
    }

    /// Recompute outputs when inputs changed since the last computation (direct feedthrough);
    /// `Ok(true)` when the model warned.
    #[inline]
    fn refresh_outputs(&mut self) -> Result<bool, String> {
        if self.outputs_stale {
            self.refresh_stale_outputs()
        } else {
            Ok(false)
        }
    }

    fn refresh_stale_outputs(&mut self) -> Result<bool, String> {
        match self.phase {
            Phase::InitializationMode => self.configure(),
            Phase::StepComplete | Phase::StepFailed | Phase::Terminated => self.compute_outputs(),
            _ => Ok(false),
        }
    }

    fn check_vrs(&self, api: &str, t: BaseType, vrs: &[u32]) -> Result<(), String> {
        for &vr in vrs {
            if self.variable(t, vr).is_none() {
                return Err(format!(
                    "{api}: value reference {vr} is not a {t:?} variable of {}",
                    self.info.identifier
                ));
            }
        }
        Ok(())
    }

    /// The values of `vrs` into `out`, each converted by `to` (no allocation).
    pub(crate) fn get<T: Scalar, C>(
        &mut self,
        api: &str,
        vrs: &[u32],
        out: &mut [C],
        to: impl Fn(T) -> C,
    ) -> Status {
        if let Err(e) = self.check_vrs(api, T::TYPE, vrs) {
            return self.fail(Status::Error, &e);
        }
        let warned = match self.refresh_outputs() {
            Ok(w) => w,
            Err(e) => return self.fail(Status::Error, &format!("{api}: {e}")),
        };
        let store = T::store(&mut self.values);
        let mut finite = true;
        for (o, &vr) in out.iter_mut().zip(vrs) {
            let x = store[vr as usize];
            finite &= x.finite();
            *o = to(x);
        }
        if !finite && let Some(e) = self.non_finite_read::<T>(api, vrs) {
            return self.fail(Status::Error, &e);
        }
        if warned { Status::Warning } else { Status::Ok }
    }

    /// The first value of `vrs` that is not finite and not an input written so (after a step
    /// that failed its output check, the model's values are not a state it can continue from).
    #[cold]
    fn non_finite_read<T: Scalar>(&mut self, api: &str, vrs: &[u32]) -> Option<String> {
        let written = |v: &Variable| v.causality == Causality::Input && v.non_finite_ok;
        let by_vr = &self.by_vr[T::TYPE as usize];
        let store = T::store(&mut self.values);
        let vr = *vrs.iter().find(|&&vr| {
            !store[vr as usize].finite() && !by_vr.get(vr as usize).is_some_and(|v| written(v))
        })?;
        let name = self.variable(T::TYPE, vr).map_or("?", |v| v.name);
        Some(format!(
            "{api}: '{name}' is not finite (phase {}); reset the instance or restore an FMU state",
            self.phase.standard_name()
        ))
    }

    pub(crate) fn get_strings(&mut self, api: &str, vrs: &[u32]) -> Result<(), Status> {
        self.check_vrs(api, BaseType::String, vrs)
            .map_err(|e| self.fail(Status::Error, &e))?;
        self.string_out = vrs
            .iter()
            .map(|&vr| crate::logger::c_string(&self.values.string[vr as usize]))
            .collect();
        Ok(())
    }

    /// May this variable be set now? (FMI 2.0 §4.2.4; inputs are also accepted while instantiated.)
    #[inline]
    fn settable(&self, var: &Variable) -> bool {
        match (var.causality, self.phase) {
            (
                Causality::Input,
                Phase::Instantiated | Phase::InitializationMode | Phase::StepComplete,
            ) => true,
            (Causality::Parameter, Phase::Instantiated | Phase::InitializationMode) => true,
            (Causality::Parameter, Phase::StepComplete) => var.variability == Variability::Tunable,
            _ => false,
        }
    }

    /// Why [`Instance::settable`] refused `var`.
    #[cold]
    fn not_settable(&self, var: &Variable) -> String {
        let what = match (var.causality, var.variability) {
            (Causality::Parameter, Variability::Fixed) => {
                "a fixed parameter (set it before fmi2ExitInitializationMode)"
            }
            (Causality::Output, _) => "an output",
            (Causality::CalculatedParameter, _) => "a calculated parameter",
            (Causality::Local, _) => "a local variable",
            _ => "this variable",
        };
        format!(
            "'{}' is {what} and cannot be set in state {}",
            var.name,
            self.phase.standard_name()
        )
    }

    /// Set the values `vals` converted by `to`, after checking every one of them; nothing is
    /// stored unless all are acceptable (no allocation but a tunable change's candidate values).
    pub(crate) fn set<C: Copy, T: SetCheck>(
        &mut self,
        api: &str,
        vrs: &[u32],
        vals: &[C],
        to: impl Fn(C) -> Result<T, &'static str>,
    ) -> Status {
        // The arguments first (a NULL or malformed value), then the variables they are set to.
        for (i, &val) in vals.iter().enumerate() {
            if let Err(why) = to(val) {
                return self.fail(Status::Error, &format!("{api}: value[{i}] {why}"));
            }
        }
        let mut tunable = false;
        for (&vr, &val) in vrs.iter().zip(vals) {
            let Some(var) = self.variable(T::TYPE, vr) else {
                return self.fail(
                    Status::Error,
                    &format!(
                        "{api}: value reference {vr} is not a {:?} variable of {}",
                        T::TYPE,
                        self.info.identifier
                    ),
                );
            };
            let checked = match to(val) {
                Ok(x) if self.settable(var) => x.check(var),
                _ => Err(self.not_settable(var)),
            };
            if let Err(e) = checked {
                return self.fail(Status::Error, &format!("{api}: '{}': {e}", var.name));
            }
            tunable |= var.causality == Causality::Parameter;
        }
        let store = |values: &mut Values| {
            for (&vr, &val) in vrs.iter().zip(vals) {
                if let Ok(x) = to(val) {
                    x.put(values, vr as usize);
                }
            }
        };
        if tunable && self.phase == Phase::StepComplete {
            // A tunable parameter during simulation: let the model accept or refuse the new set whole.
            let mut candidate = self.values.clone();
            store(&mut candidate);
            if let Err(e) = self.model.parameters_changed(&candidate) {
                return self.fail(Status::Error, &format!("{api}: {e}; nothing was changed"));
            }
            self.values = candidate;
            self.event(&format!(
                "{api}: tunable parameters changed at t = {} s",
                self.time
            ));
        } else {
            store(&mut self.values);
        }
        self.outputs_stale = true;
        Status::Ok
    }

    pub(crate) fn do_step(&mut self, t: f64, h: f64) -> Status {
        if !(h.is_finite() && h > 0.0) {
            return self.fail(
                Status::Error,
                &format!("fmi2DoStep: communicationStepSize {h} must be a positive finite number"),
            );
        }
        if !t.is_finite() || (t - self.time).abs() > TIME_EPS * self.time.abs().max(1.0) {
            return self.fail(
                Status::Error,
                &format!(
                    "fmi2DoStep: currentCommunicationPoint {t} s does not match the FMU's time {} s",
                    self.time
                ),
            );
        }
        if let Some(stop) = self.experiment.stop_time
            && t + h > stop + TIME_EPS * stop.abs().max(1.0)
        {
            return self.fail(
                Status::Error,
                &format!(
                    "fmi2DoStep: a step to {} s goes past the stop time {stop} s",
                    t + h
                ),
            );
        }
        let mut log = ModelLog {
            logger: &self.log,
            warned: false,
        };
        match self.model.do_step(&mut self.values, t, h, &mut log) {
            Ok(outcome) => {
                let warned = log.warned || outcome == Outcome::Warning;
                if let Err(e) = self.check_outputs() {
                    self.phase = Phase::Error;
                    return self.fail(
                        Status::Error,
                        &format!("fmi2DoStep at t = {t} s, h = {h} s: {e}"),
                    );
                }
                self.time = t + h;
                self.last_successful_time = self.time;
                self.outputs_stale = false;
                if warned { Status::Warning } else { Status::Ok }
            }
            Err(ModelError::Discard(e)) => {
                self.phase = Phase::StepFailed;
                self.fail(
                    Status::Discard,
                    &format!(
                        "fmi2DoStep at t = {t} s, h = {h} s: {e}; the state is as at t = {t} s"
                    ),
                )
            }
            Err(ModelError::Error(e)) => {
                self.phase = Phase::Error;
                self.fail(
                    Status::Error,
                    &format!("fmi2DoStep at t = {t} s, h = {h} s: {e}"),
                )
            }
        }
    }

    pub(crate) fn last_successful_time(&self) -> f64 {
        self.last_successful_time
    }

    pub(crate) fn save_state(&self) -> StateBox {
        StateBox {
            magic: LIVE_STATE,
            guid: self.guid.clone(),
            frame: Frame {
                phase: self.phase,
                time: self.time,
                last_successful_time: self.last_successful_time,
                values: self.values.clone(),
                experiment: self.experiment,
            },
            model: self.model.save(),
        }
    }

    pub(crate) fn restore_state(&mut self, s: &StateBox) -> Status {
        if s.guid != self.guid {
            return self.fail(
                Status::Error,
                &format!(
                    "fmi2SetFMUstate: the state belongs to another model ({})",
                    s.guid
                ),
            );
        }
        let v = &s.frame.values;
        if BaseType::ALL
            .iter()
            .any(|&t| v.len(t) != self.info.count(t))
        {
            return self.fail(
                Status::Error,
                "fmi2SetFMUstate: the state's variable counts do not match this model",
            );
        }
        // What the importer can write is checked; outputs and calculated parameters are the model's.
        let written = |v: &Variable| {
            !matches!(
                v.causality,
                Causality::Output | Causality::CalculatedParameter
            )
        };
        for var in self.info.variables.iter().filter(|v| written(v)) {
            let i = var.vr as usize;
            let bad = match var.kind {
                Kind::Real { .. } => <f64 as Scalar>::check(var, v.real[i]).err(),
                Kind::Integer { .. } | Kind::Enumeration { .. } => {
                    <i32 as Scalar>::check(var, v.integer[i]).err()
                }
                _ => None,
            };
            if let Some(e) = bad {
                return self.fail(
                    Status::Error,
                    &format!(
                        "fmi2SetFMUstate: the state's '{}' is invalid: {e}",
                        var.name
                    ),
                );
            }
        }
        if matches!(s.frame.phase, Phase::Fatal) {
            return self.fail(
                Status::Error,
                "fmi2SetFMUstate: cannot restore a fatal state",
            );
        }
        if let Err(e) = self.model.restore(s.model.as_ref() as &(dyn Any + Send), v) {
            return self.fail(Status::Error, &format!("fmi2SetFMUstate: {e}"));
        }
        self.values = v.clone();
        self.phase = s.frame.phase;
        self.time = s.frame.time;
        self.last_successful_time = s.frame.last_successful_time;
        self.experiment = s.frame.experiment;
        self.outputs_stale = true;
        Status::Ok
    }

    pub(crate) fn serialize_state(&self, s: &StateBox) -> Result<Vec<u8>, Status> {
        crate::snapshot::encode(s, self.model.as_ref())
            .map_err(|e| self.fail(Status::Error, &format!("fmi2SerializeFMUstate: {e}")))
    }

    pub(crate) fn deserialize_state(&self, bytes: &[u8]) -> Result<StateBox, Status> {
        crate::snapshot::decode(bytes, &self.guid, self.model.as_ref())
            .map_err(|e| self.fail(Status::Error, &format!("fmi2DeSerializeFMUstate: {e}")))
    }
}

/// The per-value check of a set call (strings: no declared bounds) and where the value goes.
pub(crate) trait SetCheck {
    const TYPE: BaseType;
    fn check(&self, var: &Variable) -> Result<(), String>;
    fn put(self, v: &mut Values, vr: usize);
}

impl<T: Scalar> SetCheck for T {
    const TYPE: BaseType = <T as Scalar>::TYPE;
    fn check(&self, var: &Variable) -> Result<(), String> {
        <T as Scalar>::check(var, *self)
    }
    fn put(self, v: &mut Values, vr: usize) {
        T::store(v)[vr] = self;
    }
}

impl SetCheck for String {
    const TYPE: BaseType = BaseType::String;
    fn check(&self, _: &Variable) -> Result<(), String> {
        Ok(())
    }
    fn put(self, v: &mut Values, vr: usize) {
        v.string[vr] = self;
    }
}
