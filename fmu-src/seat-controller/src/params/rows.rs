//! One row per controller parameter: FMU name, type, unit, bounds, what `preset = paper` does,
//! description, and the field of [`ControllerParams`] it reads and writes. The default of every
//! parameter is its field in [`ControllerParams::DEFAULTS`] (the paper's value where the paper
//! gives one); the tuned value, where there is one, comes from `presets/tuned.json` ([`TUNED`]).

use std::borrow::Cow;

use seat_cab::PlantParams;

use super::{
    ControllerParams, KalmanParams, LqrParams, ParamError, Preset, Reference, SENSOR_MODES,
    SensingParams, Sensors, TUNED,
};
use crate::choice::{Choice, Item};
use crate::strategy::Strategy;
use mr_damper::DamperParams;

/// The FMI type of a parameter; enumerations carry their type's name, description and items.
#[derive(Clone, Copy, Debug)]
pub enum Kind {
    Real,
    /// An FMI Integer with the row's `min`/`max` (integral values).
    Integer,
    Boolean,
    Enumeration {
        type_name: &'static str,
        type_description: &'static str,
        items: &'static [Item],
    },
}

/// What `preset = paper` does with a parameter.
#[derive(Clone, Copy)]
pub enum Paper {
    /// Nothing: the written value is used.
    AsWritten,
    /// Its default, the paper's value.
    Default,
    /// A value derived from the written ones, with its formula.
    Derived(fn(&ControllerParams) -> f64, &'static str),
}

/// One parameter. Values of every kind travel as `f64` (enumeration codes, booleans as 0/1).
#[derive(Clone, Copy)]
pub struct Param {
    pub name: &'static str,
    pub kind: Kind,
    /// SI unit (Real only; `""` for none).
    pub unit: &'static str,
    /// Inclusive bounds (Real only), as declared in the modelDescription.
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub paper: Paper,
    pub description: &'static str,
    pub get: fn(&ControllerParams) -> f64,
    pub set: fn(&mut ControllerParams, f64),
}

impl Param {
    /// The default value (the field in [`ControllerParams::DEFAULTS`]).
    pub fn default(&self) -> f64 {
        (self.get)(&ControllerParams::DEFAULTS)
    }

    /// The tuned preset's value for sensor configuration `mode`, if it tunes this parameter.
    pub fn tuned(&self, mode: usize) -> Option<f64> {
        TUNED
            .iter()
            .find(|(n, _)| *n == self.name)
            .map(|(_, v)| v[mode])
    }

    /// The start value: tuned for ideal sensors where tuned, else the default.
    pub fn start(&self) -> f64 {
        self.tuned(0).unwrap_or_else(|| self.default())
    }

    /// Whether some preset overrides this parameter.
    pub fn overridden(&self) -> bool {
        !matches!(self.paper, Paper::AsWritten) || self.tuned(0).is_some()
    }

    /// What the presets do with this parameter, for its description (empty when nothing).
    pub fn preset_note(&self) -> String {
        let paper = match self.paper {
            Paper::AsWritten => None,
            Paper::Default => Some(format!(
                "preset = paper sets {}",
                show(self, self.default())
            )),
            Paper::Derived(_, formula) => Some(format!("preset = paper sets {formula}")),
        };
        let tuned = self.tuned(0).map(|_| {
            let modes: Vec<String> = SENSOR_MODES
                .iter()
                .enumerate()
                .map(|(k, m)| format!("{m} {}", show(self, self.tuned(k).unwrap_or(0.0))))
                .collect();
            format!("preset = tuned sets the tuned value ({})", modes.join(", "))
        });
        match (paper, tuned) {
            (None, None) => String::new(),
            (a, b) => {
                let parts: Vec<String> = a.into_iter().chain(b).collect();
                format!(
                    "Overridden: {}; preset = none uses the value written.",
                    parts.join("; ")
                )
            }
        }
    }

    /// Refuses a value outside the row's type, bounds or items, naming the parameter.
    pub fn check(&self, value: f64) -> Result<(), ParamError> {
        let field = self.name;
        match self.kind {
            Kind::Real => {
                if !value.is_finite() {
                    return Err(ParamError::NonFinite { field, value });
                }
                if let Some(lo) = self.min
                    && value < lo
                {
                    return Err(ParamError::OutOfRange {
                        field,
                        value,
                        requirement: requirement(self.min, self.max),
                    });
                }
                if let Some(hi) = self.max
                    && value > hi
                {
                    return Err(ParamError::OutOfRange {
                        field,
                        value,
                        requirement: requirement(self.min, self.max),
                    });
                }
                Ok(())
            }
            Kind::Integer => {
                if value.fract() != 0.0 || !value.is_finite() {
                    return Err(ParamError::OutOfRange {
                        field,
                        value,
                        requirement: "an integer".into(),
                    });
                }
                let outside =
                    self.min.is_some_and(|lo| value < lo) || self.max.is_some_and(|hi| value > hi);
                if outside {
                    return Err(ParamError::OutOfRange {
                        field,
                        value,
                        requirement: requirement(self.min, self.max),
                    });
                }
                Ok(())
            }
            Kind::Boolean => Ok(()),
            Kind::Enumeration { items, .. } => {
                if items.iter().any(|i| f64::from(i.code) == value) {
                    Ok(())
                } else {
                    Err(ParamError::Choice {
                        field,
                        value: value as i32,
                        allowed: items
                            .iter()
                            .map(|i| format!("{} {}", i.code, i.name))
                            .collect::<Vec<_>>()
                            .join(", "),
                    })
                }
            }
        }
    }
}

/// A value as the user writes it: an item name, true/false, or the number.
fn show(p: &Param, v: f64) -> String {
    match p.kind {
        Kind::Enumeration { items, .. } => items
            .iter()
            .find(|i| f64::from(i.code) == v)
            .map_or(format!("{v}"), |i| i.name.to_owned()),
        Kind::Boolean => (v != 0.0).to_string(),
        Kind::Real | Kind::Integer => format!("{} = {v}", p.name),
    }
}

/// The requirement text of inclusive bounds.
fn requirement(min: Option<f64>, max: Option<f64>) -> Cow<'static, str> {
    match (min, max) {
        (Some(lo), Some(hi)) => format!("in [{lo}, {hi}]").into(),
        (Some(lo), None) => format!(">= {lo}").into(),
        (None, Some(hi)) => format!("<= {hi}").into(),
        (None, None) => "finite".into(),
    }
}

/// The row of parameter `name`.
pub fn row(name: &str) -> Option<&'static Param> {
    ROWS.iter().find(|r| r.name == name)
}

/// Every controller parameter of the FMU, in the order of its modelDescription: the general ones,
/// then each law's own.
pub static ROWS: [Param; GENERAL.len() + crate::laws::mpc::ROWS.len()] =
    concat(GENERAL, crate::laws::mpc::ROWS);

/// `a` then `b`, at compile time.
const fn concat<const N: usize>(a: &[Param], b: &[Param]) -> [Param; N] {
    assert!(a.len() + b.len() == N);
    let mut out = [a[0]; N];
    let mut k = 0;
    while k < N {
        out[k] = if k < a.len() { a[k] } else { b[k - a.len()] };
        k += 1;
    }
    out
}

/// A Real parameter's row, as written under every preset (`.paper(…)` says otherwise).
pub(crate) const fn real(
    name: &'static str,
    unit: &'static str,
    min: Option<f64>,
    description: &'static str,
    get: fn(&ControllerParams) -> f64,
    set: fn(&mut ControllerParams, f64),
) -> Param {
    Param {
        name,
        kind: Kind::Real,
        unit,
        min,
        max: None,
        paper: Paper::AsWritten,
        description,
        get,
        set,
    }
}

const fn boolean(
    name: &'static str,
    description: &'static str,
    get: fn(&ControllerParams) -> f64,
    set: fn(&mut ControllerParams, f64),
) -> Param {
    Param {
        kind: Kind::Boolean,
        ..real(name, "", None, description, get, set)
    }
}

const fn enumeration<C: Choice>(
    type_name: &'static str,
    type_description: &'static str,
    description: &'static str,
    get: fn(&ControllerParams) -> f64,
    set: fn(&mut ControllerParams, f64),
) -> Param {
    Param {
        kind: Kind::Enumeration {
            type_name,
            type_description,
            items: C::ITEMS,
        },
        ..real(C::SETTING, "", None, description, get, set)
    }
}

impl Param {
    const fn paper(self, paper: Paper) -> Self {
        Param { paper, ..self }
    }
}

/// The variant of a code (valid codes only reach the setters: values are checked first).
fn choose<C: Choice>(v: f64) -> C {
    C::from_code(v as i32).unwrap_or(C::ALL[0])
}

fn flag(b: bool) -> f64 {
    if b { 1.0 } else { 0.0 }
}

impl ControllerParams {
    /// Every parameter's default: the paper's values (Table 3 for the plant model, Table 1 for
    /// the damper), and for what the paper leaves open the values the docs give.
    pub const DEFAULTS: ControllerParams = ControllerParams {
        strategy: match Strategy::by_name(super::DEFAULT_STRATEGY) {
            Some(s) => s,
            None => panic!("presets/tuned.json: unknown default_strategy"),
        },
        preset: Preset::Tuned,
        omega_c: 50.0,
        omega_o: 200.0,
        xi: 1.0,
        k_p: 2500.0,
        k_d: 100.0,
        disturbance_gain: 1.0,
        reference: Reference::Zero,
        washout_cutoff: 1.0,
        saturation_aware: false,
        b0: -0.1,
        i_max: 3.0,
        i_passive: 1.0,
        sh_add_crossover: 20.0,
        plant: PlantParams::PAPER,
        lqr: LqrParams::PAPER,
        mpc: crate::laws::mpc::MpcParams::DEFAULT,
        sensing: SensingParams {
            sensors: Sensors::Ideal,
            cab_accelerometer: false,
            accel_highpass: 0.3,
            r_stroke: 4e-10,
            q_stroke: 100.0,
            pseudo_r_x: 9e-4,
            pseudo_r_v: 4e-2,
        },
        kalman: KalmanParams {
            r_x: 0.0,
            r_v: 0.0,
            r_a: 0.0,
            q: 100.0,
        },
        root_tol_current: 1e-7,
        root_tol_force: 1e-3,
        damper: DamperParams::PAPER,
    };
}

/// The parameters of the observation and ADRC layers and of the laws without rows of their own.
const GENERAL: &[Param] = &[
    enumeration::<Strategy>(
        "Strategy",
        "How the controller turns its estimates into a current",
        "Control strategy; every row of the comparison in one FMU. The paper's controller is adrc_icsa_anfis with preset = paper. Never overridden by a preset",
        |p| f64::from(p.strategy.code()),
        |p, v| p.strategy = choose(v),
    ),
    enumeration::<Preset>(
        "Preset",
        "Which parameters a preset overrides, and with what",
        "Preset: tuned (the default) overrides the tuned parameters with the values tuned for the sensor configuration; paper overrides the parameters of the paper's reading (Table 4 reproducible); none uses every parameter as written. Each parameter's description says what a preset does to it",
        |p| f64::from(p.preset.code()),
        |p, v| p.preset = choose(v),
    ),
    enumeration::<Sensors>(
        "Sensors",
        "Which measurements the observation layer uses",
        "Sensor configuration: ideal (all measurements used) or realistic (seat accelerometer and stroke sensor, optionally a cab accelerometer; every strategy uses the same estimates)",
        |p| f64::from(p.sensing.sensors.code()),
        |p, v| p.sensing.sensors = choose(v),
    ),
    boolean(
        "cab_accelerometer",
        "Realistic sensors: a cab floor accelerometer is connected to cab_acceleration",
        |p| flag(p.sensing.cab_accelerometer),
        |p, v| p.sensing.cab_accelerometer = v != 0.0,
    ),
    real("I_max", "A", Some(1e-6), "Largest current the controller commands (the on current of the on-off laws)", |p| p.i_max, |p, v| p.i_max = v)
        .paper(Paper::Default),
    real("i_passive", "A", Some(0.0), "Current of strategy passive_constant", |p| p.i_passive, |p, v| p.i_passive = v),
    enumeration::<Reference>(
        "Reference",
        "The reference r of the PD law (Eq. 22)",
        "Reference of the PD law: zero (the paper) or washout (low-pass of the seat displacement at washout_cutoff)",
        |p| f64::from(p.reference.code()),
        |p, v| p.reference = choose(v),
    )
    .paper(Paper::Default),
    real("omega_c", "rad/s", Some(1e-9), "Controller bandwidth of the paper's parametrisation (Sect. 4.1): with preset = paper, k_p = omega_c^2, k_d = 2 xi omega_c and omega_o = 4 omega_c; unused otherwise", |p| p.omega_c, |p, v| p.omega_c = v),
    real("xi", "1", Some(1e-9), "Damping ratio of the paper's parametrisation: with preset = paper, k_d = 2 xi omega_c; unused otherwise", |p| p.xi, |p, v| p.xi = v),
    real("omega_o", "rad/s", Some(1e-9), "Observer bandwidth; beta = (3 omega_o, 3 omega_o^2, omega_o^3) (Eq. 25)", |p| p.omega_o, |p, v| p.omega_o = v)
        .paper(Paper::Derived(|p| 4.0 * p.omega_c, "omega_o = 4 omega_c")),
    real("k_p", "1/s2", Some(0.0), "PD gain on the seat displacement about the reference (Eq. 22)", |p| p.k_p, |p, v| p.k_p = v)
        .paper(Paper::Derived(|p| p.omega_c * p.omega_c, "k_p = omega_c^2")),
    real("k_d", "1/s", Some(0.0), "PD gain on the seat velocity (Eq. 22); k_d/|b0| is the sky-damping in N.s/m", |p| p.k_d, |p, v| p.k_d = v)
        .paper(Paper::Derived(|p| 2.0 * p.xi * p.omega_c, "k_d = 2 xi omega_c")),
    real("disturbance_gain", "1", Some(0.0), "Share g of the estimated disturbance z_3 cancelled: u = (u_0 - g z_3)/b0 (the paper: 1)", |p| p.disturbance_gain, |p, v| p.disturbance_gain = v)
        .paper(Paper::Default),
    real("washout_cutoff", "rad/s", Some(1e-9), "Cut-off of the washout reference (reference = washout)", |p| p.washout_cutoff, |p, v| p.washout_cutoff = v)
        .paper(Paper::Default),
    boolean(
        "saturation_aware",
        "A demand clipped at a bound commands that bound's current (I_max or 0 A); the inverse is asked only strictly inside the feasible band, an ANFIS model only inside its training ranges (the paper: false)",
        |p| flag(p.saturation_aware),
        |p, v| p.saturation_aware = v != 0.0,
    )
    .paper(Paper::Default),
    real("b0", "1/kg", None, "Nominal input gain of the ADRC (Eqs. 17-18; negative: the force acts -F on the seat); nonzero", |p| p.b0, |p, v| p.b0 = v)
        .paper(Paper::Derived(|p| -1.0 / p.plant.m_s, "b0 = -1/m_s")),
    real("sh_add_crossover", "rad/s", Some(1e-9), "Crossover alpha of the mixed skyhook-ADD law: skyhook where |d2z_s/dt2| <= alpha |dz_s/dt|, ADD elsewhere", |p| p.sh_add_crossover, |p, v| p.sh_add_crossover = v)
        .paper(Paper::Default),
    real("m_b", "kg", Some(1e-9), "Plant model of the model-based laws and b0 (Eq. 1, Table 3): driver mass", |p| p.plant.m_b, |p, v| p.plant.m_b = v),
    real("k_b", "N/m", Some(1e-9), "Plant model: driver (cushion) stiffness", |p| p.plant.k_b, |p, v| p.plant.k_b = v),
    real("c_b", "N.s/m", Some(0.0), "Plant model: driver (cushion) damping", |p| p.plant.c_b, |p, v| p.plant.c_b = v),
    real("m_s", "kg", Some(1e-9), "Plant model: seat mass (with preset = paper also b0 = -1/m_s)", |p| p.plant.m_s, |p, v| p.plant.m_s = v),
    real("k_s", "N/m", Some(0.0), "Plant model: seat suspension stiffness between seat and cab", |p| p.plant.k_s, |p, v| p.plant.k_s = v),
    real("m_c", "kg", Some(1e-9), "Plant model: cab mass", |p| p.plant.m_c, |p, v| p.plant.m_c = v),
    real("k_c", "N/m", Some(1e-9), "Plant model: cab mount stiffness on the road", |p| p.plant.k_c, |p, v| p.plant.k_c = v),
    real("c_c", "N.s/m", Some(0.0), "Plant model: cab mount damping on the road", |p| p.plant.c_c, |p, v| p.plant.c_c = v),
    real("lqr_q_stroke", "1/s4", Some(1e-12), "Clipped-optimal LQR: weight of the stroke x^2 against the driver acceleration^2", |p| p.lqr.q_stroke, |p, v| p.lqr.q_stroke = v)
        .paper(Paper::Default),
    real("lqr_r_force", "1/kg2", Some(1e-18), "Clipped-optimal LQR: weight of the force F^2 against the driver acceleration^2", |p| p.lqr.r_force, |p, v| p.lqr.r_force = v)
        .paper(Paper::Default),
    real("r_x", "m2", Some(0.0), "Kalman filter: variance of the seat displacement noise (0 = exact measurement)", |p| p.kalman.r_x, |p, v| p.kalman.r_x = v),
    real("r_v", "m2/s2", Some(0.0), "Kalman filter: variance of the seat velocity noise", |p| p.kalman.r_v, |p, v| p.kalman.r_v = v),
    real("r_a", "m2/s4", Some(0.0), "Kalman filter: variance of the seat (and cab) acceleration noise", |p| p.kalman.r_a, |p, v| p.kalman.r_a = v),
    real("q", "m2/s5", Some(1e-12), "Kalman filter: intensity of the white-jerk process noise of the seat", |p| p.kalman.q, |p, v| p.kalman.q = v),
    real("accel_highpass", "rad/s", Some(1e-9), "Realistic sensors: cut-off of the high-pass that removes the accelerometers' bias", |p| p.sensing.accel_highpass, |p, v| p.sensing.accel_highpass = v),
    real("r_stroke", "m2", Some(0.0), "Realistic sensors: variance of the stroke-sensor noise (> 0)", |p| p.sensing.r_stroke, |p, v| p.sensing.r_stroke = v),
    real("q_stroke", "m2/s5", Some(1e-12), "Realistic sensors: white-jerk intensity of the stroke's kinematic model", |p| p.sensing.q_stroke, |p, v| p.sensing.q_stroke = v),
    real("pseudo_r_x", "m2", Some(1e-18), "Realistic sensors: variance of the zero pseudo-measurement that bounds the integrated seat displacement", |p| p.sensing.pseudo_r_x, |p, v| p.sensing.pseudo_r_x = v),
    real("pseudo_r_v", "m2/s2", Some(1e-18), "Realistic sensors: variance of the zero pseudo-measurement that bounds the integrated seat velocity", |p| p.sensing.pseudo_r_v, |p, v| p.sensing.pseudo_r_v = v),
];

/// Byte-wise equality, for `const` look-ups by name.
pub(crate) const fn same(a: &[u8], b: &[u8]) -> bool {
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}
