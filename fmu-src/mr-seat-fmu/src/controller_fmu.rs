//! `SeatController`: the controller FMU's variables and its adapter onto `seat-controller`.
//!
//! The inputs and outputs are a `variable_table!`; every parameter is a row of
//! `seat_controller::ROWS` and becomes a variable here (the same order, its value reference the
//! next of its base type), with — for a parameter a preset can override — a calculated parameter
//! `<name>_in_use` that shows the value in use. The controller samples its measurements at each
//! communication point: after the master sets them, `current` and `force_demand` are the command
//! for the coming step (direct feedthrough, computed on a copy of the state); `fmi2DoStep` commits
//! that sample and holds the command.

use std::path::{Path, PathBuf};
use std::sync::LazyLock;

use anfis::TrainingMetadata;
use seat_controller::{
    Choice, ControllerParams, ControllerState, Kind, Measurements, Output, Param, Preset, ROWS,
    STRATEGIES, SeatController, Strategy, TRAINED_FOR,
};

use fmi2_slave::library::{keep, keep_slice, keep_str};
use fmi2_slave::{
    BaseType, ConfigError, DefaultExperiment, Experiment, InstanceContext, Item, Log, Model,
    ModelError, ModelInfo, Outcome, SimpleType, Unit, Values, Variable,
};

const MEASUREMENTS: &[&str] = &[
    "seat_displacement",
    "seat_velocity",
    "seat_acceleration",
    "stroke",
    "stroke_velocity",
    "cab_acceleration",
];
const SEAT_SIGNALS: &[&str] = &[
    "seat_displacement",
    "seat_velocity",
    "seat_acceleration",
    "stroke",
    "cab_acceleration",
];

/// The ANFIS model files shipped in `resources/` (stable names, docs/design.md): every file a
/// strategy row names.
pub fn model_files() -> Vec<&'static str> {
    let mut files: Vec<&'static str> = Vec::new();
    let p = ControllerParams::start();
    for f in STRATEGIES {
        let q = ControllerParams {
            strategy: Strategy::ALL[f.code as usize],
            ..p
        };
        for file in f.model_file_per_mode(&q).into_iter().flatten() {
            if !files.contains(&file) {
                files.push(file);
            }
        }
    }
    files
}

/// The file in `resources/` that lists the strategies with their facts (the report's labels,
/// families and default colours come from it).
pub const STRATEGY_CATALOGUE: &str = "strategies.json";

/// `resources/strategies.json`: every strategy's code, item name, short label, family and
/// description, from the strategy table.
pub fn strategy_catalogue() -> String {
    let rows: Vec<serde_json::Value> = STRATEGIES
        .iter()
        .map(|f| {
            serde_json::json!({
                "code": f.code,
                "name": f.name,
                "label": f.label,
                "family": f.family.name(),
                "description": f.description,
            })
        })
        .collect();
    serde_json::to_string_pretty(&rows).expect("the catalogue serializes") + "\n"
}

const fn measurement(name: &'static str, d: &'static str, unit: &'static str) -> Variable {
    fmi2_slave::table::real(name)
        .describe(d)
        .input()
        .unit(unit)
        .start_real(0.0)
        .accept_non_finite()
}

fmi2_slave::variable_table! {
    /// The controller's inputs and outputs: value references and typed accessors.
    mod vr, static SIGNALS;
    SEAT_DISPLACEMENT: f64 = measurement("seat_displacement", "Measured seat displacement z_s about static equilibrium (NaN/Inf: a failed sample, the estimates are held); not read with sensors = realistic", "m"),
    SEAT_VELOCITY: f64 = measurement("seat_velocity", "Measured seat velocity dz_s/dt; not read with sensors = realistic", "m/s"),
    SEAT_ACCELERATION: f64 = measurement("seat_acceleration", "Measured seat acceleration d2z_s/dt2 (the seat accelerometer)", "m/s2"),
    STROKE: f64 = measurement("stroke", "Measured damper stroke x = z_s - z_c (the stroke sensor)", "m"),
    STROKE_VELOCITY: f64 = measurement("stroke_velocity", "Measured stroke velocity dx/dt; not read with sensors = realistic", "m/s"),
    CAB_ACCELERATION: f64 = measurement("cab_acceleration", "Measured cab floor acceleration d2z_c/dt2; read only with sensors = realistic and cab_accelerometer", "m/s2"),
    CURRENT: f64 = real("current")
        .describe("Commanded damper coil current for the coming step, in [0, I_max]")
        .output(MEASUREMENTS)
        .unit("A"),
    FORCE_DEMAND: f64 = real("force_demand")
        .describe("Damper force asked for after the limiter and the semi-active constraint (on-off and passive strategies: the quasi-static force of their current)")
        .output(MEASUREMENTS)
        .unit("N"),
    DISTURBANCE: f64 = real("disturbance_estimate")
        .describe("Total disturbance z_3 estimated by the extended state observer (Eq. 20)")
        .output(SEAT_SIGNALS)
        .unit("m/s2"),
    FORCE_COMMAND: f64 = real("force_command")
        .describe("ADRC force command u = (u_0 - g z_3)/b_0 before the limiter (Eqs. 21-22, 26); it differs from force_demand exactly when the limiter clips")
        .output(SEAT_SIGNALS)
        .unit("N"),
    FALLBACK_COUNT: i32 = integer("fallback_count")
        .describe("Samples since the start at which the strategy could not decide as designed and used its fallback (the model-based laws: sh_add on the same estimates)")
        .output(MEASUREMENTS),
    WARNING_COUNT: i32 = integer("warning_count")
        .describe("Samples since the start that were held with a warning (a non-finite measurement or result); each run of them is logged once")
        .output(MEASUREMENTS),
}

static UNITS: [Unit; 22] = [
    Unit::si("m", 0, 1, 0, 0),
    Unit::si("m/s", 0, 1, -1, 0),
    Unit::si("m/s2", 0, 1, -2, 0),
    Unit::si("A", 0, 0, 0, 1),
    Unit::si("N", 1, 1, -2, 0),
    Unit::si("rad/s", 0, 0, -1, 0).rad(1),
    Unit::si("1/kg", -1, 0, 0, 0),
    Unit::si("kg", 1, 0, 0, 0),
    Unit::si("m2", 0, 2, 0, 0),
    Unit::si("m2/s2", 0, 2, -2, 0),
    Unit::si("m2/s4", 0, 2, -4, 0),
    Unit::si("m2/s5", 0, 2, -5, 0),
    Unit::si("1/s", 0, 0, -1, 0),
    Unit::si("1/s2", 0, 0, -2, 0),
    Unit::si("1/s4", 0, 0, -4, 0),
    Unit::si("1/kg2", -2, 0, 0, 0),
    Unit::si("N/m", 1, 0, -2, 0),
    Unit::si("N.s/m", 1, 0, -1, 0),
    Unit::si("1", 0, 0, 0, 0),
    Unit::si("s", 0, 0, 1, 0),
    Unit::si("m2/s", 0, 2, -1, 0),
    Unit::si("N2.s", 2, 2, -3, 0),
];

/// Where a parameter row lives in the values.
#[derive(Clone, Copy)]
struct Slot {
    row: &'static Param,
    ty: BaseType,
    vr: usize,
}

impl Slot {
    fn read(&self, v: &Values) -> f64 {
        match self.ty {
            BaseType::Real => v.real[self.vr],
            BaseType::Integer => f64::from(v.integer[self.vr]),
            _ => f64::from(u8::from(v.boolean[self.vr])),
        }
    }

    fn write(&self, v: &mut Values, x: f64) {
        match self.ty {
            BaseType::Real => v.real[self.vr] = x,
            BaseType::Integer => v.integer[self.vr] = x as i32,
            _ => v.boolean[self.vr] = x != 0.0,
        }
    }
}

/// The variable table built from the rows once, with where each row's value and in-use value are.
struct Table {
    info: ModelInfo,
    params: Vec<Slot>,
    in_use: Vec<Slot>,
    inverse_model: usize,
}

/// Kept until the library is unloaded (`fmi2_slave::library`).
static TABLE: LazyLock<&'static Table> = LazyLock::new(|| keep(table()));

/// The enumeration type of a row.
fn simple_type(
    type_name: &'static str,
    type_description: &'static str,
    items: &'static [seat_controller::Item],
) -> &'static SimpleType {
    let items: Vec<Item> = items
        .iter()
        .map(|i| Item::new(i.name, i.code, i.label))
        .collect();
    keep(SimpleType {
        name: type_name,
        description: type_description,
        items: keep_slice(items),
    })
}

/// The variable of a row (a parameter, or with `in_use` its calculated value in use).
fn variable(r: &'static Param, next: &mut [u32; 4], in_use: bool) -> (Variable, BaseType) {
    let name = if in_use {
        keep_str(format!("{}_in_use", r.name))
    } else {
        r.name
    };
    let description = if in_use {
        keep_str(format!(
            "The value of {} in use: as written, or as the preset overrides it",
            r.name
        ))
    } else {
        let note = r.preset_note();
        if note.is_empty() {
            r.description
        } else {
            keep_str(format!("{}. {note}", r.description))
        }
    };
    let start = r.start();
    let (v, ty) = match r.kind {
        Kind::Real => {
            let mut v = fmi2_slave::table::real(name);
            if !r.unit.is_empty() {
                v = v.unit(r.unit);
            }
            if let Some(lo) = r.min {
                v = v.min_real(lo);
            }
            if let Some(hi) = r.max {
                v = v.max_real(hi);
            }
            if !in_use {
                v = v.start_real(start);
            }
            (v, BaseType::Real)
        }
        Kind::Integer => {
            let mut v = fmi2_slave::table::integer(name);
            if let (Some(lo), Some(hi)) = (r.min, r.max) {
                v = v.range_integer(lo as i32, hi as i32);
            }
            if !in_use {
                v = v.start_integer(start as i32);
            }
            (v, BaseType::Integer)
        }
        Kind::Boolean => {
            let v = fmi2_slave::table::boolean(name);
            let v = if in_use {
                v
            } else {
                v.start_boolean(start != 0.0)
            };
            (v, BaseType::Boolean)
        }
        Kind::Enumeration {
            type_name,
            type_description,
            items,
        } => {
            let v = fmi2_slave::table::enumeration(
                name,
                simple_type(type_name, type_description, items),
            );
            let v = if in_use {
                v
            } else {
                v.start_integer(start as i32)
            };
            (v, BaseType::Integer)
        }
    };
    let mut v = v.describe(description);
    v = if in_use {
        v.calculated_parameter()
    } else {
        v.fixed_parameter()
    };
    v.vr = next[ty as usize];
    next[ty as usize] += 1;
    (v, ty)
}

fn table() -> Table {
    let mut vars: Vec<Variable> = SIGNALS.to_vec();
    let mut next = [0u32; 4];
    for v in &vars {
        next[v.base_type() as usize] = next[v.base_type() as usize].max(v.vr + 1);
    }
    let mut params = Vec::new();
    for r in ROWS.iter() {
        let (v, ty) = variable(r, &mut next, false);
        params.push(Slot {
            row: r,
            ty,
            vr: v.vr as usize,
        });
        vars.push(v);
    }
    let inverse = fmi2_slave::table::string("inverse_model")
        .describe("ANFIS model of a strategy that reads one (an inverse; for mpc_anfis its policy): empty = the strategy's own (anfis.json, csa_anfis.json, icsa_anfis.json; mpc_anfis_ideal.json, mpc_anfis_realistic.json or mpc_anfis_realistic_cab_accelerometer.json by the sensors, in resources/); else a file name in resources/ or an absolute path")
        .fixed_parameter()
        .start_string("");
    let inverse_model = next[BaseType::String as usize] as usize;
    vars.push(Variable {
        vr: inverse_model as u32,
        ..inverse
    });
    next[BaseType::String as usize] += 1;
    let mut in_use = Vec::new();
    for r in ROWS.iter().filter(|r| r.overridden()) {
        let (v, ty) = variable(r, &mut next, true);
        in_use.push(Slot {
            row: r,
            ty,
            vr: v.vr as usize,
        });
        vars.push(v);
    }
    let files = model_files();
    Table {
        info: ModelInfo {
            identifier: "SeatController",
            description: "Semi-active MR seat controller: ADRC (Kalman-filtered LESO + PD) with a saturation-aware limiter and ANFIS or exact inverse, the semi-active anchor laws (skyhook, ADD, mixed skyhook-ADD, clipped-optimal LQR), ideal or realistic sensors, paper and tuned presets; every comparison strategy in one FMU",
            version: "1.3.0",
            variables: keep_slice(vars),
            units: &UNITS,
            default_experiment: DefaultExperiment {
                start_time: 0.0,
                stop_time: 10.0,
                step_size: 0.001,
                tolerance: None,
            },
            documentation_html: keep_str(crate::controller_doc::html()),
            resources: keep_slice(files),
        },
        params,
        in_use,
        inverse_model,
    }
}

/// The parameters as written (or at their start values), each checked against its row.
fn written(v: &Values) -> Result<ControllerParams, ConfigError> {
    let mut p = ControllerParams::DEFAULTS;
    for s in &TABLE.params {
        let x = s.read(v);
        s.row
            .check(x)
            .map_err(|e| ConfigError::variable(s.row.name, e.to_string()))?;
        (s.row.set)(&mut p, x);
    }
    Ok(p)
}

fn inverse_model(v: &Values) -> &str {
    &v.string[TABLE.inverse_model]
}

fn measurements(v: &Values) -> Measurements {
    Measurements {
        seat_displacement: vr::SEAT_DISPLACEMENT.get(v),
        seat_velocity: vr::SEAT_VELOCITY.get(v),
        seat_acceleration: vr::SEAT_ACCELERATION.get(v),
        stroke: vr::STROKE.get(v),
        stroke_velocity: vr::STROKE_VELOCITY.get(v),
        cab_acceleration: vr::CAB_ACCELERATION.get(v),
    }
}

/// The model file of the parameters in use: `inverse_model` if given (absolute, or relative to
/// resources/), else the strategy's own.
fn model_path(
    p: &ControllerParams,
    name: &str,
    resources: Option<&Path>,
) -> Result<Option<PathBuf>, String> {
    let Some(default) = (p.strategy.facts().model_file)(p) else {
        return Ok(None);
    };
    let file = if name.is_empty() { default } else { name };
    let path = Path::new(file);
    if path.is_absolute() {
        return Ok(Some(path.to_path_buf()));
    }
    let dir = resources.ok_or_else(|| {
        format!("the importer gave no usable fmuResourceLocation, so resources/{file} cannot be read (set inverse_model to an absolute path)")
    })?;
    Ok(Some(dir.join(file)))
}

pub struct ControllerFmu {
    resources: Option<PathBuf>,
    controller: SeatController,
    /// Inside a run of bad measurements (log once per run).
    warned: bool,
    /// Fallbacks since the start (committed), and whether the last step was one (log once per run).
    fallbacks: u64,
    falling_back: bool,
    /// The step that follows the present sample, for the feedthrough evaluation.
    h: f64,
    /// A sample evaluated for the feedthrough outputs but not yet committed by `fmi2DoStep`.
    pending: Option<Pending>,
    /// The parameters as written and the `inverse_model` `controller` was built with (`None`: the
    /// placeholder before initialisation).
    built_from: Option<(ControllerParams, String)>,
}

/// The controller stepped ahead for a sample (from its checkpoint): what `fmi2DoStep` commits if
/// the sample and the step size are still the same, or rolls back.
struct Pending {
    sample: [u64; 6],
    h: f64,
    output: Output,
}

fn bits(m: &Measurements) -> [u64; 6] {
    [
        m.seat_displacement.to_bits(),
        m.seat_velocity.to_bits(),
        m.seat_acceleration.to_bits(),
        m.stroke.to_bits(),
        m.stroke_velocity.to_bits(),
        m.cab_acceleration.to_bits(),
    ]
}

impl ControllerFmu {
    /// Undo a feedthrough evaluation that was not committed.
    fn roll_back(&mut self) {
        if self.pending.take().is_some() {
            self.controller.roll_back();
        }
    }

    /// The controller of the parameters `v`, and what the model it read says about the values it
    /// was trained for where they differ from these ([`trained_for_other`]).
    fn build(
        v: &Values,
        resources: Option<&Path>,
    ) -> Result<(SeatController, Option<String>), ConfigError> {
        let p = written(v)?;
        let in_use = p.in_use();
        let (inverse, note) = match model_path(&in_use, inverse_model(v), resources)? {
            Some(path) => {
                let loaded = anfis::file::load_expecting(&path, in_use.strategy.model_inputs())
                    .map_err(|e| {
                        ConfigError::variable("inverse_model", format!("{}: {e}", path.display()))
                    })?;
                let note = trained_for_other(&in_use, loaded.training.as_ref())
                    .map(|d| format!("{} was trained for {d}", path.display()));
                (Some(loaded.model), note)
            }
            None => (None, None),
        };
        let controller = SeatController::new(p, inverse).map_err(|e| match e {
            seat_controller::ControllerError::Params(e) => match e.variable() {
                Some(name) => ConfigError::variable(name, e.to_string()),
                None => ConfigError::general(e.to_string()),
            },
            e => ConfigError::general(e.to_string()),
        })?;
        Ok((controller, note))
    }

    /// The outputs of a step.
    fn write_outputs(&self, v: &mut Values, o: &Output) {
        vr::CURRENT.set(v, o.current);
        vr::FORCE_DEMAND.set(v, o.force_demand);
        vr::DISTURBANCE.set(v, o.disturbance_estimate);
        vr::FORCE_COMMAND.set(v, o.force_command);
        vr::FALLBACK_COUNT.set(v, i32::try_from(o.fallbacks).unwrap_or(i32::MAX));
        vr::WARNING_COUNT.set(v, i32::try_from(o.warnings).unwrap_or(i32::MAX));
    }

    /// A committed step's warnings to the log, each run of them once, and counted.
    fn report(&mut self, o: &Output, log: &mut dyn Log) -> Outcome {
        let fell_back = o.fallbacks > self.fallbacks;
        self.fallbacks = o.fallbacks;
        if let (Some(cause), false) = (o.fallback, self.falling_back) {
            log.warning(&format!(
                "strategy {} fell back to sh_add: {cause} ({} samples so far; logged once per run of them, counted in fallback_count)",
                self.controller.strategy().facts().name,
                o.fallbacks
            ));
        }
        self.falling_back = fell_back;
        match &o.warning {
            Some(w) => {
                if !self.warned {
                    log.warning(&format!(
                        "{w} (logged once until the measurements are good again; counted in warning_count)"
                    ));
                }
                self.warned = true;
                Outcome::Warning
            }
            None => {
                self.warned = false;
                if fell_back {
                    Outcome::Warning
                } else {
                    Outcome::Ok
                }
            }
        }
    }
}

/// For `mpc_anfis`, the parameters of [`TRAINED_FOR`] whose value in `p` differs from the one its
/// policy's file records (`r_a = <trained> (this instance: <p's>), ...`); `None` when they agree,
/// for another strategy, or for a file that records none.
fn trained_for_other(p: &ControllerParams, training: Option<&TrainingMetadata>) -> Option<String> {
    if p.strategy != Strategy::MpcAnfis {
        return None;
    }
    let metrics = &training?.metrics;
    let differs: Vec<String> = TRAINED_FOR
        .iter()
        .filter_map(|&name| {
            let trained = *metrics.get(name)?;
            let now = (seat_controller::row(name)?.get)(p);
            (trained != now).then(|| format!("{name} = {trained} (this instance: {now})"))
        })
        .collect();
    (!differs.is_empty()).then(|| differs.join(", "))
}

/// An FMU state: the controller's, and whether it was the placeholder's (saved before
/// initialisation), so that restoring it rebuilds the right controller.
#[derive(Clone, serde::Serialize, serde::Deserialize)]
pub struct SavedState {
    placeholder: bool,
    controller: ControllerState,
}

/// The controller an instance runs before initialisation ends: passive, no trained model.
fn placeholder() -> Result<SeatController, ConfigError> {
    let passive = ControllerParams::with(Preset::None, Strategy::PassiveSoft);
    SeatController::new(passive, None).map_err(|e| ConfigError::general(e.to_string()))
}

impl Model for ControllerFmu {
    type State = SavedState;

    fn info() -> &'static ModelInfo {
        &TABLE.info
    }

    fn instantiate(ctx: &InstanceContext, _: &Values) -> Result<Self, ConfigError> {
        // The trained model is read when initialisation ends, after the parameters are known.
        Ok(ControllerFmu {
            resources: ctx.resource_dir.clone(),
            controller: placeholder()?,
            warned: false,
            fallbacks: 0,
            falling_back: false,
            h: TABLE.info.default_experiment.step_size,
            pending: None,
            built_from: None,
        })
    }

    fn initialize(
        &mut self,
        v: &mut Values,
        _: &Experiment,
        log: &mut dyn Log,
    ) -> Result<(), ConfigError> {
        let (controller, note) = Self::build(v, self.resources.as_deref())?;
        self.controller = controller;
        if let Some(note) = note {
            log.warning(&format!(
                "strategy {}: {note}; it runs as it is (set those values, or train a policy for yours: train mpc-anfis)",
                self.controller.strategy().facts().name
            ));
        }
        let written = written(v)?;
        self.built_from = Some((written, inverse_model(v).to_owned()));
        self.pending = None;
        let p = *self.controller.params();
        for s in &TABLE.in_use {
            s.write(v, (s.row.get)(&p));
        }
        for s in TABLE.in_use.iter() {
            let (w, used) = ((s.row.get)(&written), (s.row.get)(&p));
            if w != used && w != s.row.start() {
                log.warning(&format!(
                    "{} = {w} is overridden by preset = {} ({used} in use); set preset = none to use it",
                    s.row.name,
                    p.preset.item().name
                ));
            }
        }
        let values: Vec<String> = TABLE
            .params
            .iter()
            .map(|s| format!("{} = {}", s.row.name, (s.row.get)(&p)))
            .collect();
        log.event(&format!("in use: {}", values.join(", ")));
        Ok(())
    }

    fn parameters_changed(&mut self, _: &Values) -> Result<(), ConfigError> {
        Err("the controller has no tunable parameters".into())
    }

    fn compute_outputs(&mut self, v: &mut Values, _: &mut dyn Log) -> Result<Outcome, ModelError> {
        // The command for the present sample, stepped ahead; fmi2DoStep commits or rolls it back.
        self.roll_back();
        let m = measurements(v);
        self.controller.checkpoint();
        let output = self
            .controller
            .step(&m, self.h)
            .map_err(|e| ModelError::Error(e.to_string()))?;
        self.write_outputs(v, &output);
        self.pending = Some(Pending {
            sample: bits(&m),
            h: self.h,
            output,
        });
        Ok(Outcome::Ok)
    }

    fn do_step(
        &mut self,
        v: &mut Values,
        _t: f64,
        h: f64,
        log: &mut dyn Log,
    ) -> Result<Outcome, ModelError> {
        let m = measurements(v);
        let sample = bits(&m);
        // Bit for bit, without a call to memcmp.
        let same = |p: &Pending| p.sample.iter().zip(&sample).all(|(a, b)| a == b) && p.h == h;
        let o = match self.pending.take() {
            // Its outputs are written already.
            Some(p) if same(&p) => p.output,
            p => {
                self.pending = p;
                self.roll_back();
                let o = self
                    .controller
                    .step(&m, h)
                    .map_err(|e| ModelError::Discard(e.to_string()))?;
                self.write_outputs(v, &o);
                o
            }
        };
        self.h = h;
        Ok(self.report(&o, log))
    }

    fn state(&self) -> SavedState {
        let controller = match &self.pending {
            Some(_) => self.controller.checkpointed(),
            None => self.controller.state(),
        };
        SavedState {
            placeholder: self.built_from.is_none(),
            controller,
        }
    }

    fn set_state(&mut self, s: SavedState, v: &Values) -> Result<(), ConfigError> {
        self.pending = None;
        // A state saved under another configuration (e.g. in another instance) brings its own.
        let now = if s.placeholder {
            None
        } else {
            Some((written(v)?, inverse_model(v).to_owned()))
        };
        if self.built_from != now {
            self.controller = match now {
                None => placeholder()?,
                Some(_) => Self::build(v, self.resources.as_deref())?.0,
            };
            self.built_from = now;
        }
        self.controller
            .set_state(s.controller)
            .map_err(|e| ConfigError::general(e.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn start_values_are_the_start_parameters() {
        let v = fmi2_slave::Values::start(&TABLE.info);
        assert_eq!(written(&v).unwrap(), ControllerParams::start());
        for s in &TABLE.params {
            assert_eq!(s.read(&v), s.row.start(), "{}", s.row.name);
        }
    }

    #[test]
    fn every_row_is_a_variable_and_errors_name_it() {
        for s in &TABLE.params {
            let var = TABLE.info.find(s.row.name).unwrap();
            assert_eq!(var.vr as usize, s.vr);
            assert_eq!(var.causality, fmi2_slave::Causality::Parameter);
            if matches!(s.row.kind, Kind::Real) {
                let mut v = fmi2_slave::Values::start(&TABLE.info);
                s.write(&mut v, f64::NAN);
                let e = written(&v).unwrap_err();
                assert_eq!(e.variable_name(), Some(s.row.name), "{e}");
            }
        }
        for s in &TABLE.in_use {
            let var = TABLE.info.find(&format!("{}_in_use", s.row.name)).unwrap();
            assert_eq!(var.causality, fmi2_slave::Causality::CalculatedParameter);
        }
    }

    #[test]
    fn a_policy_trained_for_other_filter_variances_is_named() {
        let mut p = ControllerParams::with(Preset::Tuned, Strategy::MpcAnfis);
        p.sensing = p.sensing.with_mode(1);
        let p = p.in_use();
        let meta = |r_a: f64| anfis::TrainingMetadata {
            trainer: anfis::Trainer::Hybrid,
            seed: 0,
            population: 1,
            iterations: 1,
            iterations_run: 1,
            evaluations: 1,
            samples: 1,
            train_rmse: 0.0,
            stop: anfis::StopReason::Budget,
            metrics: [
                ("r_a".to_owned(), r_a),
                ("r_stroke".to_owned(), p.sensing.r_stroke),
            ]
            .into_iter()
            .collect(),
        };
        let note = trained_for_other(&p, Some(&meta(2.5e-4))).unwrap();
        assert_eq!(
            note,
            format!("r_a = 0.00025 (this instance: {})", p.kalman.r_a)
        );
        assert_eq!(trained_for_other(&p, Some(&meta(p.kalman.r_a))), None);
        assert_eq!(trained_for_other(&p, None), None);
        let other = ControllerParams {
            strategy: Strategy::AdrcIcsaAnfis,
            ..p
        };
        assert_eq!(trained_for_other(&other, Some(&meta(2.5e-4))), None);
    }

    #[test]
    fn model_file_resolution() {
        let res = Path::new("/r");
        let p = |s| ControllerParams::with(Preset::Tuned, s).in_use();
        assert_eq!(
            model_path(&p(Strategy::AdrcCsaAnfis), "", Some(res)).unwrap(),
            Some(res.join("csa_anfis.json"))
        );
        // mpc_anfis reads the policy of its sensor configuration.
        for (mode, file) in seat_controller::POLICY_FILES.iter().enumerate() {
            let mut q = ControllerParams::with(Preset::Tuned, Strategy::MpcAnfis);
            q.sensing = q.sensing.with_mode(mode);
            assert_eq!(
                model_path(&q.in_use(), "", Some(res)).unwrap(),
                Some(res.join(file))
            );
        }
        assert_eq!(
            model_path(&p(Strategy::AdrcAnfis), "mine.json", Some(res)).unwrap(),
            Some(res.join("mine.json"))
        );
        assert_eq!(
            model_path(&p(Strategy::AdrcIcsaAnfis), "/abs/m.json", None).unwrap(),
            Some(PathBuf::from("/abs/m.json"))
        );
        assert_eq!(model_path(&p(Strategy::AdrcExact), "", None).unwrap(), None);
        assert!(
            model_path(&p(Strategy::AdrcIcsaAnfis), "", None)
                .unwrap_err()
                .contains("fmuResourceLocation")
        );
        assert_eq!(
            model_files(),
            [
                "anfis.json",
                "csa_anfis.json",
                "icsa_anfis.json",
                "mpc_anfis_ideal.json",
                "mpc_anfis_realistic.json",
                "mpc_anfis_realistic_cab_accelerometer.json"
            ]
        );
    }
}
