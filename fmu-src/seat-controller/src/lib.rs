//! The controller of the SeatController FMU (the paper's Sect. 4, Fig. 10; docs/equations.md). No
//! FMI here: the FMU adapter wraps [`SeatController`].
//!
//! # Structure
//!
//! ```text
//! (z_s, ż_s, z̈_s)      → Kalman filter                         → ẑ_s
//! (ẑ_s, F_d(k−1))      → LESO (Eq. 20)                          → z = (z1, z2, z3)
//! z                    → PD + cancellation (Eqs. 21–22)         → F_c  (force_command)
//! (F_c, x, ẋ)          → limiter to [F_min, F_max](x, ẋ)        → F_d  (force_demand)
//! (x, ẋ, F_d, I(k−1))  → inverse (ANFIS / exact), [0, I_max]    → I_cmd (current)
//! ```
//!
//! * **Signs** (docs/units-and-signs.md): the damper force `F` acts as `−F` on the seat, so with
//!   `u = F` Eq. (17) reads `z̈_s = … − F/m_s`: `b·u = −F/m_s` (Eq. 18), hence `b_0 = −1/m_s`.
//! * **LESO** (Eq. 20) with `β = (3ω_o, 3ω_o², ω_o³)` (Eq. 25), discretised exactly by
//!   zero-order hold in closed form (module `leso`): stable for every `ω_o·h`.
//! * **Control law**: `u0 = k_p(r − z1) − k_d z2` (Eq. 22), `r = 0`, `k_p = ω_c²`,
//!   `k_d = 2ξω_c`, force command `u = (u0 − z3)/b_0` (Eq. 21). Eq. (26) as printed drops
//!   the `1/b_0` on the PD terms; the dimensionally consistent form is used (module `adrc`).
//! * **Kalman filter** on the seat displacement, velocity and acceleration (module `kalman`):
//!   constant-acceleration model with white jerk, exact discretisation per step; with all
//!   noise variances 0 it passes the measurements through exactly.
//! * **Limiter** to the quasi-static bounds `[F_min, F_max]` of the damper model at the
//!   measured stroke and velocity, which also enforces the semi-active constraint
//!   (module `limiter`).
//! * **Inverse**: an ANFIS model `(x, ẋ, F_d, I(k−1)) → I` (strategies 3–5) or the exact
//!   numerical inverse of a damper-model copy (strategy 6, module `inverse`).
//!
//! Strategies 0–2 (passive soft, passive constant current, skyhook on–off) set the current
//! directly; the observer and the ADRC law run in every strategy, so the disturbance
//! estimate and force command are always available.

mod adrc;
mod choice;
mod controller;
mod error;
mod inverse;
mod kalman;
mod law;
mod laws;
mod leso;
mod limiter;
mod params;
#[cfg(feature = "qp-bench")]
pub mod qp_record;
mod root;
mod sensing;
mod strategy;
#[cfg(feature = "teacher")]
pub mod teacher;

pub use controller::{ControllerState, Measurements, Output, SeatController};
pub use law::Fallback;

/// Inputs of the inverse model: stroke [m], stroke velocity [m/s], force [N], previous current [A].
pub const INVERSE_INPUTS: usize = 4;
pub use choice::{Choice, Item};
pub use error::{ControllerError, StateError, StepError, Warning};
pub use laws::mpc::explicit::{
    POLICY_FILES, POLICY_INPUTS, TRAINED_FOR, in_band, policy_file, target as policy_target,
};
pub use params::{
    ControllerParams, DEFAULT_STRATEGY, KalmanParams, Kind, LqrParams, Paper, Param, ParamError,
    Preset, ROWS, Reference, SENSOR_MODES, SensingParams, Sensors, TUNED, row,
};
pub use strategy::{Facts, Family, STRATEGIES, Strategy};
