//! Errors of construction, stepping and state restoration, and the step warnings.

use crate::params::ParamError;
use thiserror::Error;

/// [`crate::SeatController::new`] refused its arguments.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum ControllerError {
    /// A parameter is invalid.
    #[error(transparent)]
    Params(#[from] ParamError),
    /// A strategy that reads an ANFIS model was chosen but no model given.
    #[error("strategy {strategy:?} needs an ANFIS inverse model, but none was given")]
    MissingInverse { strategy: crate::Strategy },
    /// A model-based law: its weights and plant model admit no stabilising Riccati solution.
    #[error(
        "the weights (lqr_*, mpc_*) and plant model (m_b ... c_c) admit no stabilising Riccati solution"
    )]
    Riccati,
    /// The ANFIS model does not have the 4 inputs `(x, ẋ, F, I(k−1))`.
    #[error(
        "the ANFIS inverse model has {found} inputs; the controller feeds 4 (stroke [m], stroke velocity [m/s], force [N], previous current [A])"
    )]
    InverseInputs { found: usize },
    /// Strategy `mpc_anfis`'s policy does not have the 6 inputs of the plant state.
    #[error(
        "the ANFIS policy model (mpc_anfis) has {found} inputs; the controller feeds the 6 plant states (z_b - z_s, x, z_c - z_0 [m], dz_b/dt, dz_s/dt, dz_c/dt [m/s])"
    )]
    PolicyInputs { found: usize },
    /// A strategy that reads an ANFIS model other than an inverse was chosen but none given.
    #[error("strategy {strategy:?} needs its ANFIS model ({file}), but none was given")]
    MissingModel {
        strategy: crate::Strategy,
        file: &'static str,
    },
}

/// [`crate::SeatController::step`] refused the call; the controller is unchanged.
#[derive(Clone, Copy, Debug, PartialEq, Error)]
pub enum StepError {
    /// The communication step is not a finite positive number.
    #[error("communication step size h = {h} s must be finite and > 0")]
    InvalidStepSize { h: f64 },
}

/// [`crate::SeatController::set_state`] refused a state; the controller is unchanged.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum StateError {
    /// A value is NaN or infinite.
    #[error("state {field} = {value} is not finite")]
    NonFinite { field: &'static str, value: f64 },
    /// A value is outside its admissible range.
    #[error("state {field} = {value} is out of range (must be {requirement})")]
    OutOfRange {
        field: &'static str,
        value: f64,
        requirement: &'static str,
    },
    /// The controller's damper model cannot reach its part of the state.
    #[error("{0} (the controller's damper model)")]
    Damper(mr_damper::StepError),
}

/// Something a step survived, for the caller to log (once per burst) and report as a
/// warning. The output of that step is still finite and its current in `[0, I_max]`.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum Warning {
    /// A measurement is NaN or infinite: the estimates and the previous command are held.
    #[error(
        "measurement {field} = {value} is not finite; the estimates and the previous current are held"
    )]
    NonFiniteMeasurement { field: &'static str, value: f64 },
    /// The step produced a non-finite value from finite (but absurd) measurements: the
    /// estimates and the previous command are held.
    #[error(
        "{quantity} is not finite (measurements far outside any physical range?); the estimates and the previous current are held"
    )]
    NonFiniteResult { quantity: &'static str },
    /// Strategy 6: the controller's damper-model copy could not be advanced; it was
    /// restarted at rest at the measured stroke.
    #[error(
        "the exact inverse's damper model could not be advanced ({error}); restarted at rest at the measured stroke"
    )]
    DamperModelRestarted { error: mr_damper::StepError },
}
