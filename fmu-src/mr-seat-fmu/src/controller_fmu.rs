//! `SeatController`: the variable table of the controller FMU and its adapter onto `seat-controller`.
//!
//! The controller samples its measurements at each communication point: after the master sets
//! them, `current` and `force_demand` are the command for the coming step (direct feedthrough,
//! computed on a copy of the state); `fmi2DoStep` commits that sample and holds the command.

use std::path::{Path, PathBuf};

use seat_controller::{
    Choice, ControllerParams, ControllerState, Measurements, Output, ParamError, Preset, Reference,
    SeatController, Sensors, Strategy, tuned_or,
};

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

/// The model files shipped in `resources/`, one per trainer (stable names, docs/design.md).
pub const MODEL_FILES: [&str; 3] = ["anfis.json", "csa_anfis.json", "icsa_anfis.json"];

const fn measurement(name: &'static str, d: &'static str, unit: &'static str) -> Variable {
    fmi2_slave::table::real(name)
        .describe(d)
        .input()
        .unit(unit)
        .start_real(0.0)
        .accept_non_finite()
}

/// A fixed Real parameter whose start value is the tuned preset's (the default), else `paper`.
const fn parameter(
    name: &'static str,
    d: &'static str,
    unit: &'static str,
    paper: f64,
) -> Variable {
    fmi2_slave::table::fixed_real(name, d, unit, tuned_or(name, paper))
}

/// The FMI `<Enumeration>` items of a controller setting, in a `const` table.
const fn items<const N: usize>(from: &'static [seat_controller::Item]) -> [Item; N] {
    let mut out = [Item::new("", 0, ""); N];
    let mut k = 0;
    while k < N {
        out[k] = Item::new(from[k].name, from[k].code, from[k].label);
        k += 1;
    }
    out
}

/// An enumeration type from a controller setting.
macro_rules! simple_type {
    ($name:ident, $items:ident, $ty:ty, $type_name:literal, $description:literal) => {
        static $items: [Item; <$ty as Choice>::ITEMS.len()] = items(<$ty as Choice>::ITEMS);
        static $name: SimpleType = SimpleType {
            name: $type_name,
            description: $description,
            items: &$items,
        };
    };
}
simple_type!(
    STRATEGY_TYPE,
    STRATEGY_ITEMS,
    Strategy,
    "Strategy",
    "How the controller turns its estimates into a current"
);
simple_type!(
    PRESET_TYPE,
    PRESET_ITEMS,
    Preset,
    "Preset",
    "Where the parameters that are not set come from"
);
simple_type!(
    SENSORS_TYPE,
    SENSORS_ITEMS,
    Sensors,
    "Sensors",
    "Which measurements the observation layer uses"
);
simple_type!(
    REFERENCE_TYPE,
    REFERENCE_ITEMS,
    Reference,
    "Reference",
    "The reference r of the PD law (Eq. 22)"
);

/// Defaults of the paper preset, as constants for the static table (a test checks they agree).
const D_OMEGA_C: f64 = 50.0;
const D_M_S: f64 = 10.0;

fmi2_slave::variable_table! {
    /// The controller's variables: value references and typed accessors.
    mod vr, static VARIABLES;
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
        .describe("Damper force asked for after the limiter and the semi-active constraint (strategies other than ADRC: the quasi-static force of their current)")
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
    STRATEGY: i32 = enumeration("strategy", &STRATEGY_TYPE)
        .describe("Control strategy; every row of the comparison in one FMU. Follows the preset unless set: paper = adrc_icsa_anfis (the paper's controller), tuned = the best measured (the start value)")
        .fixed_parameter()
        .start_integer(tuned_or("strategy", Strategy::AdrcIcsaAnfis as i32 as f64) as i32),
    PRESET: i32 = enumeration("preset", &PRESET_TYPE)
        .describe("Values of every parameter not set explicitly: tuned (the default; the start values shown) or paper (the paper's reading, Table 4 reproducible)")
        .fixed_parameter()
        .start_integer(Preset::Tuned as i32),
    SENSORS: i32 = enumeration("sensors", &SENSORS_TYPE)
        .describe("Sensor configuration: ideal (all measurements used) or realistic (seat accelerometer and stroke sensor, optionally a cab accelerometer; every strategy uses the same estimates)")
        .fixed_parameter()
        .start_integer(Sensors::Ideal as i32),
    REFERENCE: i32 = enumeration("reference", &REFERENCE_TYPE)
        .describe("Reference of the PD law: zero (the paper) or washout (low-pass of the seat displacement at washout_cutoff)")
        .fixed_parameter()
        .start_integer(tuned_or("reference", 0.0) as i32),
    OMEGA_C: f64 = parameter("omega_c", "Controller bandwidth; k_p = omega_c^2, k_d = 2 xi omega_c (Eq. 22) unless k_p, k_d are set", "rad/s", D_OMEGA_C).min_real(1e-9),
    OMEGA_O: f64 = parameter("omega_o", "Observer bandwidth; beta = (3 omega_o, 3 omega_o^2, omega_o^3) (Eq. 25)", "rad/s", 4.0 * D_OMEGA_C).min_real(1e-9),
    XI: f64 = real("xi")
        .describe("Damping ratio of the PD law; k_d = 2 xi omega_c unless k_d is set")
        .fixed_parameter()
        .start_real(tuned_or("xi", 1.0))
        .min_real(1e-9),
    K_P: f64 = parameter("k_p", "PD gain on the seat displacement about the reference (Eq. 22); follows omega_c^2 when omega_c or xi is set and k_p is not", "1/s2", D_OMEGA_C * D_OMEGA_C).min_real(0.0),
    K_D: f64 = parameter("k_d", "PD gain on the seat velocity (Eq. 22); k_d/|b0| is the sky-damping in N.s/m; follows 2 xi omega_c when omega_c or xi is set and k_d is not", "1/s", 2.0 * D_OMEGA_C).min_real(0.0),
    DISTURBANCE_GAIN: f64 = parameter("disturbance_gain", "Share g of the estimated disturbance z_3 cancelled: u = (u_0 - g z_3)/b_0 (the paper: 1)", "1", 1.0).min_real(0.0),
    WASHOUT_CUTOFF: f64 = parameter("washout_cutoff", "Cut-off of the washout reference (reference = washout)", "rad/s", 1.0).min_real(1e-9),
    B0: f64 = parameter("b0", "Nominal input gain; follows -1/m_s unless set (Eqs. 17-18; negative: the force acts -F on the seat)", "1/kg", -1.0 / D_M_S),
    I_MAX: f64 = parameter("I_max", "Largest current the controller commands (the on current of the on-off laws)", "A", 3.0).min_real(1e-6),
    M_S: f64 = parameter("m_s", "Seat mass used by the controller (b0 = -1/m_s unless b0 is set; the LQR plant)", "kg", D_M_S).min_real(1e-9),
    I_PASSIVE: f64 = parameter("i_passive", "Current of strategy passive_constant", "A", 1.0).min_real(0.0),
    SH_ADD_CROSSOVER: f64 = parameter("sh_add_crossover", "Crossover alpha of the mixed skyhook-ADD law: skyhook where |d2z_s/dt2| <= alpha |dz_s/dt|, ADD elsewhere", "rad/s", 20.0).min_real(1e-9),
    LQR_M_B: f64 = parameter("lqr_m_b", "Clipped-optimal LQR plant: driver mass (Table 3)", "kg", 80.0).min_real(1e-9),
    LQR_K_B: f64 = parameter("lqr_k_b", "Clipped-optimal LQR plant: driver stiffness", "N/m", 102_000.0).min_real(1e-9),
    LQR_C_B: f64 = parameter("lqr_c_b", "Clipped-optimal LQR plant: driver damping", "N.s/m", 560.0).min_real(0.0),
    LQR_K_S: f64 = parameter("lqr_k_s", "Clipped-optimal LQR plant: seat suspension stiffness", "N/m", 13_160.0).min_real(0.0),
    LQR_Q_STROKE: f64 = parameter("lqr_q_stroke", "Clipped-optimal LQR: weight of the stroke x^2 against the driver acceleration^2", "1/s4", 1e4).min_real(1e-12),
    LQR_R_FORCE: f64 = parameter("lqr_r_force", "Clipped-optimal LQR: weight of the force F^2 against the driver acceleration^2", "1/kg2", 1e-6).min_real(1e-18),
    R_X: f64 = parameter("r_x", "Kalman filter: variance of the seat displacement noise (0 = exact measurement)", "m2", 0.0).min_real(0.0),
    R_V: f64 = parameter("r_v", "Kalman filter: variance of the seat velocity noise", "m2/s2", 0.0).min_real(0.0),
    R_A: f64 = parameter("r_a", "Kalman filter: variance of the seat (and cab) acceleration noise", "m2/s4", 0.0).min_real(0.0),
    Q: f64 = parameter("q", "Kalman filter: intensity of the white-jerk process noise of the seat", "m2/s5", 100.0).min_real(1e-12),
    ACCEL_HIGHPASS: f64 = parameter("accel_highpass", "Realistic sensors: cut-off of the high-pass that removes the accelerometers' bias", "rad/s", 0.3).min_real(1e-9),
    R_STROKE: f64 = parameter("r_stroke", "Realistic sensors: variance of the stroke-sensor noise (> 0)", "m2", 4e-10).min_real(0.0),
    Q_STROKE: f64 = parameter("q_stroke", "Realistic sensors: white-jerk intensity of the stroke's kinematic model", "m2/s5", 100.0).min_real(1e-12),
    PSEUDO_R_X: f64 = parameter("pseudo_r_x", "Realistic sensors: variance of the zero pseudo-measurement that bounds the integrated seat displacement", "m2", 9e-4).min_real(1e-18),
    PSEUDO_R_V: f64 = parameter("pseudo_r_v", "Realistic sensors: variance of the zero pseudo-measurement that bounds the integrated seat velocity", "m2/s2", 4e-2).min_real(1e-18),
    SATURATION_AWARE: bool = boolean("saturation_aware")
        .describe("A demand clipped at a bound commands that bound's current (I_max or 0 A); the inverse is asked only strictly inside the feasible band, an ANFIS model only inside its training ranges (the paper: false)")
        .fixed_parameter()
        .start_boolean(tuned_or("saturation_aware", 0.0) != 0.0),
    CAB_ACCELEROMETER: bool = boolean("cab_accelerometer")
        .describe("Realistic sensors: a cab floor accelerometer is connected to cab_acceleration")
        .fixed_parameter()
        .start_boolean(false),
    INVERSE_MODEL: String = string("inverse_model")
        .describe("Inverse model of the ADRC + ANFIS strategies: empty = the strategy's own (anfis.json, csa_anfis.json, icsa_anfis.json in resources/); else a file name in resources/ or an absolute path")
        .fixed_parameter()
        .start_string(""),
}

static UNITS: [Unit; 19] = [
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
];

static INFO: ModelInfo = ModelInfo {
    identifier: "SeatController",
    description: "Semi-active MR seat controller: ADRC (Kalman-filtered LESO + PD) with a saturation-aware limiter and ANFIS or exact inverse, the semi-active anchor laws (skyhook, ADD, mixed skyhook-ADD, clipped-optimal LQR), ideal or realistic sensors, paper and tuned presets; every comparison strategy in one FMU",
    version: "1.1.0",
    variables: &VARIABLES,
    units: &UNITS,
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 10.0,
        step_size: 0.001,
        tolerance: None,
    },
    documentation_html: include_str!("controller_doc.html"),
    resources: &MODEL_FILES,
};

/// A Real parameter: its value reference, the `ControllerParams` field its errors name, and
/// how its value goes into and comes out of the controller's parameters.
struct RealParam {
    vr: usize,
    field: &'static str,
    get: fn(&ControllerParams) -> f64,
    set: fn(&mut ControllerParams, f64),
}

macro_rules! real_params {
    ($($vr:ident, $field:literal, |$p:ident| $get:expr, |$q:ident, $v:ident| $set:expr;)+) => {
        [$(RealParam {
            vr: vr::$vr.index(),
            field: $field,
            get: |$p| $get,
            set: |$q, $v| $set,
        }),+]
    };
}

static REAL_PARAMS: [RealParam; 27] = real_params![
    OMEGA_C, "omega_c", |p| p.omega_c, |p, v| p.omega_c = v;
    OMEGA_O, "omega_o", |p| p.omega_o, |p, v| p.omega_o = v;
    XI, "xi", |p| p.xi, |p, v| p.xi = v;
    K_P, "k_p", |p| p.gains().0, |p, v| p.k_p = Some(v);
    K_D, "k_d", |p| p.gains().1, |p, v| p.k_d = Some(v);
    DISTURBANCE_GAIN, "disturbance_gain", |p| p.disturbance_gain, |p, v| p.disturbance_gain = v;
    WASHOUT_CUTOFF, "washout_cutoff", |p| p.washout_cutoff, |p, v| p.washout_cutoff = v;
    B0, "b0", |p| p.b0(), |p, v| p.b0 = Some(v);
    I_MAX, "i_max", |p| p.i_max, |p, v| p.i_max = v;
    M_S, "m_s", |p| p.m_s, |p, v| p.m_s = v;
    I_PASSIVE, "i_passive", |p| p.i_passive, |p, v| p.i_passive = v;
    SH_ADD_CROSSOVER, "sh_add_crossover", |p| p.sh_add_crossover, |p, v| p.sh_add_crossover = v;
    LQR_M_B, "lqr.m_b", |p| p.lqr.m_b, |p, v| p.lqr.m_b = v;
    LQR_K_B, "lqr.k_b", |p| p.lqr.k_b, |p, v| p.lqr.k_b = v;
    LQR_C_B, "lqr.c_b", |p| p.lqr.c_b, |p, v| p.lqr.c_b = v;
    LQR_K_S, "lqr.k_s", |p| p.lqr.k_s, |p, v| p.lqr.k_s = v;
    LQR_Q_STROKE, "lqr.q_stroke", |p| p.lqr.q_stroke, |p, v| p.lqr.q_stroke = v;
    LQR_R_FORCE, "lqr.r_force", |p| p.lqr.r_force, |p, v| p.lqr.r_force = v;
    R_X, "kalman.r_x", |p| p.kalman.r_x, |p, v| p.kalman.r_x = v;
    R_V, "kalman.r_v", |p| p.kalman.r_v, |p, v| p.kalman.r_v = v;
    R_A, "kalman.r_a", |p| p.kalman.r_a, |p, v| p.kalman.r_a = v;
    Q, "kalman.q", |p| p.kalman.q, |p, v| p.kalman.q = v;
    ACCEL_HIGHPASS, "sensing.accel_highpass", |p| p.sensing.accel_highpass, |p, v| p.sensing.accel_highpass = v;
    R_STROKE, "sensing.r_stroke", |p| p.sensing.r_stroke, |p, v| p.sensing.r_stroke = v;
    Q_STROKE, "sensing.q_stroke", |p| p.sensing.q_stroke, |p, v| p.sensing.q_stroke = v;
    PSEUDO_R_X, "sensing.pseudo_r_x", |p| p.sensing.pseudo_r_x, |p, v| p.sensing.pseudo_r_x = v;
    PSEUDO_R_V, "sensing.pseudo_r_v", |p| p.sensing.pseudo_r_v, |p, v| p.sensing.pseudo_r_v = v;
];

/// The FMU variable behind a `ControllerParams` field named in an error.
fn variable_of(field: &str) -> &'static str {
    let real = REAL_PARAMS.iter().find(|b| b.field == field).map(|b| {
        VARIABLES
            .iter()
            .find(|v| v.base_type() == BaseType::Real && v.vr as usize == b.vr)
            .map_or("?", |v| v.name)
    });
    let other = ["strategy", "preset", "sensors", "reference"]
        .into_iter()
        .find(|name| *name == field);
    real.or(other).unwrap_or("the damper model's parameters")
}

/// A parameter error, naming the FMU variable.
fn named(e: &ParamError) -> String {
    e.message_for(variable_of(e.field()))
}

/// The controller's parameters: the preset's values, with every parameter the importer set
/// in their place (the strategy, too, is the preset's unless set). `k_p`/`k_d` that are not set follow `omega_c`/`xi` when one of those is;
/// `b0` that is not set follows `m_s`.
fn params(v: &Values) -> Result<ControllerParams, String> {
    let preset = Preset::from_code(vr::PRESET.get(v)).map_err(|e| named(&e))?;
    let mut p = ControllerParams::preset(preset);
    if vr::STRATEGY.is_set(v) {
        p.strategy = Strategy::from_code(vr::STRATEGY.get(v)).map_err(|e| named(&e))?;
    }
    for b in &REAL_PARAMS {
        if v.is_set(BaseType::Real, b.vr) {
            (b.set)(&mut p, v.real[b.vr]);
        }
    }
    let bandwidth = vr::OMEGA_C.is_set(v) || vr::XI.is_set(v);
    if bandwidth && !vr::K_P.is_set(v) {
        p.k_p = None;
    }
    if bandwidth && !vr::K_D.is_set(v) {
        p.k_d = None;
    }
    if !vr::B0.is_set(v) {
        p.b0 = None;
    }
    if vr::SENSORS.is_set(v) {
        p.sensing.sensors = Sensors::from_code(vr::SENSORS.get(v)).map_err(|e| named(&e))?;
    }
    if vr::REFERENCE.is_set(v) {
        p.reference = Reference::from_code(vr::REFERENCE.get(v)).map_err(|e| named(&e))?;
    }
    if vr::SATURATION_AWARE.is_set(v) {
        p.saturation_aware = vr::SATURATION_AWARE.get(v);
    }
    p.sensing.cab_accelerometer = vr::CAB_ACCELEROMETER.get(v);
    p.validate().map_err(|e| named(&e))?;
    Ok(p)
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

fn write(v: &mut Values, o: &Output) {
    vr::CURRENT.set(v, o.current);
    vr::FORCE_DEMAND.set(v, o.force_demand);
    vr::DISTURBANCE.set(v, o.disturbance_estimate);
    vr::FORCE_COMMAND.set(v, o.force_command);
}

/// The model file a strategy uses: `inverse_model` if given (absolute, or relative to resources/).
fn model_path(
    strategy: Strategy,
    name: &str,
    resources: Option<&Path>,
) -> Result<Option<PathBuf>, String> {
    let default = match strategy {
        Strategy::AdrcAnfis => MODEL_FILES[0],
        Strategy::AdrcCsaAnfis => MODEL_FILES[1],
        Strategy::AdrcIcsaAnfis => MODEL_FILES[2],
        _ => return Ok(None),
    };
    let file = if name.is_empty() { default } else { name };
    let p = Path::new(file);
    if p.is_absolute() {
        return Ok(Some(p.to_path_buf()));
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
    /// The step that follows the present sample, for the feedthrough evaluation.
    h: f64,
    /// A sample evaluated for the feedthrough outputs but not yet committed by `fmi2DoStep`.
    pending: Option<Pending>,
    /// The `inverse_model` the controller was built with.
    model_name: String,
}

/// The controller stepped ahead for a sample: what `fmi2DoStep` commits if the sample and the step
/// size are still the same, or rolls back.
struct Pending {
    sample: [u64; 6],
    h: f64,
    committed: ControllerState,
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
        if let Some(p) = self.pending.take() {
            // The state came from this controller a moment ago, so it is valid.
            let _ = self.controller.set_state(p.committed);
        }
    }
}

impl ControllerFmu {
    fn build(v: &Values, resources: Option<&Path>) -> Result<SeatController, String> {
        let p = params(v)?;
        let strategy = p.strategy;
        let inverse = match model_path(strategy, vr::INVERSE_MODEL.get(v), resources)? {
            Some(path) => Some(
                anfis::file::load_expecting(&path, seat_controller::INVERSE_INPUTS)
                    .map_err(|e| format!("inverse_model {}: {e}", path.display()))?
                    .model,
            ),
            None => None,
        };
        SeatController::new(p, inverse).map_err(|e| match e {
            seat_controller::ControllerError::Params(e) => named(&e),
            e => e.to_string(),
        })
    }
}

impl Model for ControllerFmu {
    type State = ControllerState;

    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn instantiate(ctx: &InstanceContext, _: &Values) -> Result<Self, ConfigError> {
        // The trained model is read when initialisation ends, after the parameters are known.
        let passive = ControllerParams {
            strategy: Strategy::PassiveSoft,
            ..ControllerParams::preset(Preset::Paper)
        };
        Ok(ControllerFmu {
            resources: ctx.resource_dir.clone(),
            controller: SeatController::new(passive, None).map_err(|e| e.to_string())?,
            warned: false,
            h: INFO.default_experiment.step_size,
            pending: None,
            model_name: String::new(),
        })
    }

    fn initialize(
        &mut self,
        v: &Values,
        _: &Experiment,
        log: &mut dyn Log,
    ) -> Result<(), ConfigError> {
        self.controller = Self::build(v, self.resources.as_deref())?;
        vr::INVERSE_MODEL.get(v).clone_into(&mut self.model_name);
        self.pending = None;
        let p = self.controller.params();
        let values: Vec<String> = REAL_PARAMS
            .iter()
            .map(|b| format!("{} = {}", variable_of(b.field), (b.get)(p)))
            .collect();
        log.event(&format!(
            "strategy {}, preset {}, sensors {}, reference {}, saturation_aware {}; in use: {}",
            p.strategy.item().name,
            Preset::from_code(vr::PRESET.get(v)).map_or("?", |c| c.item().name),
            p.sensing.sensors.item().name,
            p.reference.item().name,
            p.saturation_aware,
            values.join(", ")
        ));
        Ok(())
    }

    fn parameters_changed(&mut self, _: &Values) -> Result<(), ConfigError> {
        Err("the controller has no tunable parameters".into())
    }

    fn compute_outputs(&mut self, v: &mut Values) {
        // The command for the present sample, stepped ahead; fmi2DoStep commits or rolls it back.
        self.roll_back();
        let m = measurements(v);
        let committed = self.controller.state();
        if let Ok(output) = self.controller.step(&m, self.h) {
            write(v, &output);
            self.pending = Some(Pending {
                sample: bits(&m),
                h: self.h,
                committed,
                output,
            });
        }
    }

    fn do_step(
        &mut self,
        v: &mut Values,
        _t: f64,
        h: f64,
        log: &mut dyn Log,
    ) -> Result<Outcome, ModelError> {
        let m = measurements(v);
        let o = match self.pending.take() {
            Some(p) if p.sample == bits(&m) && p.h == h => p.output,
            p => {
                self.pending = p;
                self.roll_back();
                self.controller
                    .step(&m, h)
                    .map_err(|e| ModelError::Discard(e.to_string()))?
            }
        };
        self.h = h;
        write(v, &o);
        match o.warning {
            Some(w) => {
                if !self.warned {
                    log.warning(&format!(
                        "{w} (logged once until the measurements are good again)"
                    ));
                }
                self.warned = true;
                Ok(Outcome::Warning)
            }
            None => {
                self.warned = false;
                Ok(Outcome::Ok)
            }
        }
    }

    fn state(&self) -> ControllerState {
        match &self.pending {
            Some(p) => p.committed.clone(),
            None => self.controller.state(),
        }
    }

    fn set_state(&mut self, s: ControllerState, v: &Values) -> Result<(), ConfigError> {
        self.pending = None;
        // A state saved under another configuration (e.g. in another instance) brings its own.
        if params(v)? != *self.controller.params() || vr::INVERSE_MODEL.get(v) != self.model_name {
            self.controller = Self::build(v, self.resources.as_deref())?;
            vr::INVERSE_MODEL.get(v).clone_into(&mut self.model_name);
        }
        self.controller
            .set_state(s)
            .map_err(|e| ConfigError::general(e.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn start_values_are_the_tuned_preset() {
        let tuned = ControllerParams::preset(Preset::Tuned);
        let v = fmi2_slave::Values::start(&INFO);
        assert_eq!(params(&v).unwrap(), ControllerParams { b0: None, ..tuned });
        for b in &REAL_PARAMS {
            assert_eq!(v.real[b.vr], (b.get)(&tuned), "{}", variable_of(b.field));
        }
        assert_eq!(vr::STRATEGY.get(&v), tuned.strategy.code());
        assert_eq!(vr::REFERENCE.get(&v), tuned.reference.code());
        assert_eq!(vr::SATURATION_AWARE.get(&v), tuned.saturation_aware);
    }

    #[test]
    fn every_real_parameter_is_bound_once_and_errors_name_the_variable() {
        let parameters: Vec<&Variable> = VARIABLES
            .iter()
            .filter(|v| {
                v.base_type() == BaseType::Real && v.causality == fmi2_slave::Causality::Parameter
            })
            .collect();
        assert_eq!(parameters.len(), REAL_PARAMS.len());
        for var in parameters {
            let b = REAL_PARAMS
                .iter()
                .find(|b| b.vr == var.vr as usize)
                .unwrap();
            assert_eq!(variable_of(b.field), var.name);
            // A value its validation refuses names the FMU variable.
            let mut p = ControllerParams::preset(Preset::Tuned);
            (b.set)(&mut p, f64::NAN);
            let err = p.validate().unwrap_err();
            assert_eq!(variable_of(err.field()), var.name, "{err}");
            assert!(
                named(&err).starts_with(&format!("parameter {} = NaN", var.name)),
                "{}",
                named(&err)
            );
        }
    }

    #[test]
    fn model_file_resolution() {
        let res = Path::new("/r");
        assert_eq!(
            model_path(Strategy::AdrcCsaAnfis, "", Some(res)).unwrap(),
            Some(res.join("csa_anfis.json"))
        );
        assert_eq!(
            model_path(Strategy::AdrcAnfis, "mine.json", Some(res)).unwrap(),
            Some(res.join("mine.json"))
        );
        assert_eq!(
            model_path(Strategy::AdrcIcsaAnfis, "/abs/m.json", None).unwrap(),
            Some(PathBuf::from("/abs/m.json"))
        );
        assert_eq!(model_path(Strategy::AdrcExact, "", None).unwrap(), None);
        assert!(
            model_path(Strategy::AdrcIcsaAnfis, "", None)
                .unwrap_err()
                .contains("fmuResourceLocation")
        );
    }
}
