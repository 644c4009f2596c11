//! Controller parameters: the enumerated settings, the parameter struct, the presets and
//! validation. Every parameter is one row of [`ROWS`] (its FMU name, type, unit, bounds,
//! default, what `preset = paper` does with it, description, and the field it feeds); the FMU's
//! variable table, the checks, the presets and the docs are all read from there.
//!
//! A parameter's value is what was written (or its start value); `preset` then overrides the
//! parameters it names: `paper` with the paper's reading (derived values such as `k_p = ω_c²`
//! from the written `omega_c`), `tuned` with the values tuned for the sensor configuration
//! (`presets/tuned.json`), `none` with nothing. Which values were written never matters.

mod rows;

use std::borrow::Cow;

use mr_damper::DamperParams;
use mr_damper::check::RangeError;
use seat_cab::PlantParams;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::choice::choice;
use crate::laws::mpc::MpcParams;
use crate::strategy::Strategy;

pub use rows::{Kind, Paper, Param, ROWS, row};
pub(crate) use rows::{real, same};

choice! {
    /// Which parameters a preset overrides, and with what.
    Preset, "preset" {
        /// The paper's reading, kept so that its Table 4 stays reproducible.
        Paper = 0, "paper", "The paper's reading overrides the parameters that say so: r = 0, k_p = omega_c^2, k_d = 2 xi omega_c, omega_o = 4 omega_c, b0 = -1/m_s, the inverse asked for every demand";
        /// Found by measurement on the reference plant, per sensor configuration.
        Tuned = 1, "tuned", "The values tuned for the sensor configuration (presets/tuned.json) override the parameters that say so (the default)";
        /// Every parameter as written.
        None = 2, "none", "Every parameter as written (their start values are the tuned values for ideal sensors)";
    }
}

choice! {
    /// Which measurements the observation layer uses.
    Sensors, "sensors" {
        /// All five measurements, as given.
        Ideal = 0, "ideal", "All five measurements used as given";
        /// A seat accelerometer and a stroke sensor (optionally a cab accelerometer).
        Realistic = 1, "realistic", "Only seat_acceleration and stroke (and cab_acceleration with cab_accelerometer): the Kalman filters estimate velocities and position";
    }
}

choice! {
    /// The reference `r` of the PD law (Eq. 22).
    Reference, "reference" {
        /// `r = 0`: hold the absolute seat position (the paper).
        Zero = 0, "zero", "r = 0: hold the absolute seat position (the paper)";
        /// `r` = first-order low-pass of `z1`: regulate only the seat's fast motion.
        Washout = 1, "washout", "r = first-order low-pass of the seat displacement at washout_cutoff: regulate its fast part only";
    }
}

/// Noise model of the Kalman filter on the seat signals.
///
/// Measurements: seat displacement, velocity and acceleration with independent white noise
/// of variances `r_x`, `r_v`, `r_a`. Process: a constant-acceleration kinematic chain
/// driven by white jerk of intensity `q`. A variance of 0 declares that measurement exact:
/// the filter then passes it through unchanged (all three 0: no filtering at all). With
/// realistic sensors only `r_a` and `q` apply (see [`SensingParams`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct KalmanParams {
    /// Variance of the seat-displacement noise \[m²\], ≥ 0.
    pub r_x: f64,
    /// Variance of the seat-velocity noise [(m/s)²], ≥ 0.
    pub r_v: f64,
    /// Variance of the seat-acceleration noise [(m/s²)²], ≥ 0.
    pub r_a: f64,
    /// Intensity of the white jerk driving the kinematic model [m²/s⁵], > 0.
    pub q: f64,
}

/// The observation layer with realistic sensors (module `sensing`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SensingParams {
    pub sensors: Sensors,
    /// A cab (floor) accelerometer is connected: `ẍ = z̈_s − z̈_c` is measured too.
    pub cab_accelerometer: bool,
    /// Cut-off of the high-pass that removes the accelerometers' bias [rad/s], > 0.
    pub accel_highpass: f64,
    /// Variance of the stroke-sensor noise \[m²\], > 0 with realistic sensors.
    pub r_stroke: f64,
    /// Jerk intensity of the stroke's kinematic model [m²/s⁵], > 0.
    pub q_stroke: f64,
    /// Variance of the zero pseudo-measurement of the seat displacement \[m²\], > 0: how far
    /// the estimate may drift from 0 (it bounds the integrated accelerometer).
    pub pseudo_r_x: f64,
    /// Variance of the zero pseudo-measurement of the seat velocity [(m/s)²], > 0.
    pub pseudo_r_v: f64,
}

/// The weights of the clipped-optimal LQR (module `laws::lqr`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LqrParams {
    /// Weight of the stroke `x²` against the driver acceleration² [1/s⁴], > 0 (it makes the
    /// seat-and-driver mode on `k_s` observable in the cost).
    pub q_stroke: f64,
    /// Weight of the force `F²` [1/kg²], > 0.
    pub r_force: f64,
}

impl LqrParams {
    /// Weights that keep the stroke within the damper's travel.
    pub const PAPER: LqrParams = LqrParams {
        q_stroke: 1e4,
        r_force: 1e-6,
    };
}

/// Every parameter of [`crate::SeatController`] (SI units throughout); the rows of [`ROWS`]
/// read and write them.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerParams {
    pub strategy: Strategy,
    pub preset: Preset,
    /// Controller bandwidth `ω_c` [rad/s] of the paper's parametrisation (Sect. 4.1).
    pub omega_c: f64,
    /// Observer bandwidth `ω_o` [rad/s]: `β = (3ω_o, 3ω_o², ω_o³)` (Eq. 25).
    pub omega_o: f64,
    /// Damping ratio `ξ` of the closed loop, Eq. (23) \[1\].
    pub xi: f64,
    /// PD gains `k_p` [1/s²] and `k_d` [1/s] of Eq. (22).
    pub k_p: f64,
    pub k_d: f64,
    /// Share of the estimated disturbance `z3` that the command cancels (Eq. 21: 1).
    pub disturbance_gain: f64,
    pub reference: Reference,
    /// Cut-off of the washout reference [rad/s], > 0.
    pub washout_cutoff: f64,
    /// A demand clipped at a bound commands that bound's current, the inverse is asked only
    /// strictly inside the feasible band and an ANFIS inverse only inside its training ranges.
    pub saturation_aware: bool,
    /// Nominal input gain `b_0` [1/kg] of `ÿ = f + b_0·u` with `u` the damper force (Eqs.
    /// 17–18: `−1/m_s`, the force acts as `−F` on the seat, docs/units-and-signs.md).
    pub b0: f64,
    /// Largest coil current \[A\]: commands are clamped to `[0, i_max]`, the on-off laws
    /// switch to it, and the limiter bounds and the exact inverse use the damper model with
    /// this range (it replaces `damper.i_max`).
    pub i_max: f64,
    /// Current of the passive constant-current strategy \[A\], in `[0, i_max]`.
    pub i_passive: f64,
    /// Crossover `α` of the mixed skyhook–ADD law [rad/s], > 0.
    pub sh_add_crossover: f64,
    /// The 3-DOF plant model (Eq. 1) of the model-based laws; `m_s` also the paper's `b_0`.
    pub plant: PlantParams,
    pub lqr: LqrParams,
    pub mpc: MpcParams,
    pub sensing: SensingParams,
    pub kalman: KalmanParams,
    /// Exact inverse: stop when the current bracket is narrower than this \[A\], > 0.
    pub root_tol_current: f64,
    /// Exact inverse: stop when the force residual is at most this \[N\], ≥ 0.
    pub root_tol_force: f64,
    /// The damper model (Table 1 units, see `mr_damper`) behind the limiter bounds and the
    /// exact inverse. Its coil lag `tau` is not compensated: the inverse solves for the
    /// current the coefficients see.
    pub damper: DamperParams,
}

// The tuned preset's values and the default strategy, generated by build.rs from
// presets/tuned.json (`export tune`): `TUNED`, `DEFAULT_STRATEGY`.
include!(concat!(env!("OUT_DIR"), "/tuned.rs"));

/// The sensor configurations the tuned preset has a value set for, in the order of [`TUNED`].
pub const SENSOR_MODES: [&str; 3] = ["ideal", "realistic", "realistic_cab_accelerometer"];

impl SensingParams {
    /// The index of this configuration in [`SENSOR_MODES`].
    pub fn mode(&self) -> usize {
        match (self.sensors, self.cab_accelerometer) {
            (Sensors::Ideal, _) => 0,
            (Sensors::Realistic, false) => 1,
            (Sensors::Realistic, true) => 2,
        }
    }

    /// These parameters with the sensors of configuration `mode` (an index of [`SENSOR_MODES`]).
    pub fn with_mode(self, mode: usize) -> Self {
        assert!(mode < SENSOR_MODES.len(), "no sensor configuration {mode}");
        SensingParams {
            sensors: if mode == 0 {
                Sensors::Ideal
            } else {
                Sensors::Realistic
            },
            cab_accelerometer: mode == 2,
            ..self
        }
    }
}

impl ControllerParams {
    /// Every parameter at its start value: the tuned value for ideal sensors where the tuned
    /// preset has one, else the row's default (the paper's value where the paper gives one).
    pub fn start() -> Self {
        let mut p = Self::DEFAULTS;
        for r in ROWS.iter() {
            (r.set)(&mut p, r.start());
        }
        p
    }

    /// The start values with `preset` and `strategy` written.
    pub fn with(preset: Preset, strategy: Strategy) -> Self {
        Self {
            preset,
            strategy,
            ..Self::start()
        }
    }

    /// The parameters in use: the written values with the preset's overrides applied.
    pub fn in_use(&self) -> Self {
        let mut p = *self;
        match self.preset {
            Preset::None => {}
            Preset::Paper => {
                for r in ROWS.iter() {
                    match r.paper {
                        Paper::AsWritten => {}
                        Paper::Default => (r.set)(&mut p, r.default()),
                        Paper::Derived(f, _) => (r.set)(&mut p, f(self)),
                    }
                }
            }
            Preset::Tuned => {
                let mode = self.sensing.mode();
                for (name, values) in TUNED {
                    if let Some(r) = row(name) {
                        (r.set)(&mut p, values[mode]);
                    }
                }
            }
        }
        p
    }

    /// The damper model's parameters with the controller's current range.
    pub fn damper_params(&self) -> DamperParams {
        DamperParams {
            i_max: self.i_max,
            ..self.damper
        }
    }

    /// Checks every parameter against its row's bounds and the cross-checks; the error names
    /// the first offending FMU variable.
    pub fn validate(&self) -> Result<(), ParamError> {
        for r in ROWS.iter() {
            r.check((r.get)(self))?;
        }
        ParamError::require(
            self.b0 != 0.0,
            "b0",
            self.b0,
            "!= 0 1/kg (the paper: -1/m_s)",
        )?;
        ParamError::require(
            self.i_passive <= self.i_max,
            "i_passive",
            self.i_passive,
            "in [0, I_max]",
        )?;
        let s = &self.sensing;
        ParamError::require(
            s.sensors == Sensors::Ideal || s.r_stroke > 0.0,
            "r_stroke",
            s.r_stroke,
            "> 0 with realistic sensors (the stroke velocity is estimated from it)",
        )?;
        self.damper_params().validate().map_err(ParamError::Damper)
    }
}

impl RangeError for ParamError {
    fn non_finite(field: &'static str, value: f64) -> Self {
        ParamError::NonFinite { field, value }
    }
    fn out_of_range(field: &'static str, value: f64, requirement: &'static str) -> Self {
        ParamError::OutOfRange {
            field,
            value,
            requirement: requirement.into(),
        }
    }
}

/// Why a parameter set was refused; `field` is the FMU variable (the row's name).
#[derive(Clone, Debug, PartialEq, Error)]
pub enum ParamError {
    /// An enumerated setting has an unknown code.
    #[error("parameter {field} = {value} is not one of its values ({allowed})")]
    Choice {
        field: &'static str,
        value: i32,
        allowed: String,
    },
    /// A value is NaN or infinite.
    #[error("parameter {field} = {value} is not finite")]
    NonFinite { field: &'static str, value: f64 },
    /// A value is outside its admissible range.
    #[error("parameter {field} = {value} is out of range (must be {requirement})")]
    OutOfRange {
        field: &'static str,
        value: f64,
        requirement: Cow<'static, str>,
    },
    /// The damper model's parameters are invalid (fields of `damper`, with `I_max`).
    #[error("damper model: {0}")]
    Damper(mr_damper::ParamError),
}

impl ParamError {
    /// The FMU variable the error names (`None` for the damper model's own fields, which the
    /// controller FMU does not expose).
    pub fn variable(&self) -> Option<&'static str> {
        match self {
            ParamError::Choice { field, .. }
            | ParamError::NonFinite { field, .. }
            | ParamError::OutOfRange { field, .. } => Some(field),
            ParamError::Damper(_) => None,
        }
    }
}

#[cfg(test)]
mod tests;
