//! The damper as a co-simulation component: SI at the boundary, Eq. 4 inside.

use crate::dopri::{self, Control, ERR_PREV_INIT, Failure, Memory};
use crate::equations::{self, Coefficients};
use crate::params::{DamperParams, ParamError};
use crate::settings::{InputMode, SolverSettings};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Millimetres per metre: Table 1 works in mm (docs/units-and-signs.md).
const MM: f64 = 1000.0;

/// The previous input sample, kept for [`InputMode::Extrapolate`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PreviousSample {
    /// Stroke velocity sampled at the start of the previous step [m/s].
    pub v: f64,
    /// Length of the previous step \[s\].
    pub h: f64,
}

/// Everything a bit-exact restart needs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DamperState {
    /// Internal displacement `y` of Eq. 4 \[mm\].
    pub y: f64,
    /// Hysteretic variable `z` of Eq. 4 \[mm\].
    pub z: f64,
    /// Effective coil current \[A\]: the lag state when `tau > 0`, otherwise the clamped
    /// current of the last step (so that switching the lag on continues from it).
    pub i_eff: f64,
    /// Input sample of the previous step; `None` right after [`MrDamper::initialize`].
    pub previous: Option<PreviousSample>,
    /// The integrator's proposal for its next substep \[s\]; `None` = estimate it.
    pub h_next: Option<f64>,
    /// Error norm of the last accepted substep, the step-size controller's memory \[1\].
    pub err_prev: f64,
}

impl DamperState {
    /// Equilibrium at stroke `x_mm` with effective current `i_eff`, no history.
    fn at_rest(x_mm: f64, i_eff: f64) -> Self {
        Self {
            y: x_mm,
            z: 0.0,
            i_eff,
            previous: None,
            h_next: None,
            err_prev: ERR_PREV_INIT,
        }
    }

    /// Refuses a state that cannot be continued (e.g. a corrupt [`MrDamper::set_state`]).
    fn check(&self) -> Result<(), StepError> {
        // Every step calls this: the common case (all finite, both step sizes positive) first.
        let (pv, ph) = self.previous.map_or((0.0, 1.0), |p| (p.v, p.h));
        let h_next = self.h_next.unwrap_or(1.0);
        let sum = self.y + self.z + self.i_eff + pv + ph + h_next + self.err_prev;
        if sum.is_finite() && ph > 0.0 && h_next > 0.0 {
            return Ok(());
        }
        self.explain()
    }

    /// [`DamperState::check`] field by field, naming the first bad one.
    #[cold]
    fn explain(&self) -> Result<(), StepError> {
        let prev_h = self.previous.map(|p| p.h);
        let scalars = [
            ("y", Some(self.y)),
            ("z", Some(self.z)),
            ("i_eff", Some(self.i_eff)),
            ("previous.v", self.previous.map(|p| p.v)),
            ("previous.h", prev_h),
            ("h_next", self.h_next),
            ("err_prev", Some(self.err_prev)),
        ];
        for (field, value) in scalars {
            if let Some(value) = value.filter(|v| !v.is_finite()) {
                return Err(StepError::NonFiniteState { field, value });
            }
        }
        for (field, value) in [("previous.h", prev_h), ("h_next", self.h_next)] {
            if let Some(value) = value.filter(|h| *h <= 0.0) {
                return Err(StepError::InvalidState { field, value });
            }
        }
        Ok(())
    }
}

/// Work done by one [`MrDamper::step`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct StepReport {
    /// Accepted substeps.
    pub accepted: u32,
    /// Rejected substeps.
    pub rejected: u32,
    /// Evaluations of the right-hand side of Eq. 4.
    pub rhs_evals: u32,
}

/// Why [`MrDamper::step`] refused or failed; the state is then unchanged.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum StepError {
    /// An input (`x`, `v` or `i_cmd`) is NaN or infinite.
    #[error("input {input} = {value} is not finite")]
    NonFiniteInput { input: &'static str, value: f64 },
    /// The communication step is not a finite positive number.
    #[error("communication step size h = {h} s must be finite and > 0")]
    InvalidStepSize { h: f64 },
    /// The error control needed more substeps than allowed.
    #[error(
        "more than {max_substeps} substeps needed (stopped {reached} s into a {h} s step); raise max_substeps or rtol/atol, or shorten the step"
    )]
    TooManySubsteps {
        max_substeps: u32,
        reached: f64,
        h: f64,
    },
    /// The substep shrank below the resolution of the step (the solution is blowing up).
    #[error(
        "substep {h_sub} s too small {reached} s into a {h} s step: the solution is not smooth or diverges"
    )]
    StepSizeUnderflow { h_sub: f64, reached: f64, h: f64 },
    /// A state value is NaN or infinite (before the step or, for the result, after it).
    #[error("state {field} = {value} is not finite")]
    NonFiniteState { field: &'static str, value: f64 },
    /// A step-size entry of the state is not positive.
    #[error("state {field} = {value} must be > 0")]
    InvalidState { field: &'static str, value: f64 },
    /// A restored state lies where the model cannot go ([`MrDamper::restore`]).
    #[error("state {field} = {value} cannot be reached by the model (must be {bound})")]
    UnreachableState {
        field: &'static str,
        value: f64,
        bound: String,
    },
}

/// Relative headroom of the bound on `|z|` that [`MrDamper::restore`] accepts: the integrator's
/// local error (its `rtol` is far smaller) may carry `z` just past the invariant set's edge.
pub const Z_HEADROOM: f64 = 1e-3;

/// The Spencer-type MR damper of Eq. 4 / Table 1 with its integrator.
#[derive(Clone, Debug)]
pub struct MrDamper {
    params: DamperParams,
    settings: SolverSettings,
    state: DamperState,
}

impl MrDamper {
    /// A damper at rest at zero stroke and zero current; both arguments are validated.
    pub fn new(params: DamperParams, settings: SolverSettings) -> Result<Self, ParamError> {
        params.validate()?;
        settings.validate()?;
        Ok(Self {
            params,
            settings,
            state: DamperState::at_rest(0.0, 0.0),
        })
    }

    /// The parameters in use.
    pub fn params(&self) -> &DamperParams {
        &self.params
    }

    /// Replaces the parameters after validating them; the state is kept.
    pub fn set_params(&mut self, p: DamperParams) -> Result<(), ParamError> {
        p.validate()?;
        self.params = p;
        Ok(())
    }

    /// The solver settings in use.
    pub fn settings(&self) -> &SolverSettings {
        &self.settings
    }

    /// Replaces the solver settings after validating them; the state is kept.
    pub fn set_settings(&mut self, s: SolverSettings) -> Result<(), ParamError> {
        s.validate()?;
        self.settings = s;
        Ok(())
    }

    /// The present state.
    pub fn state(&self) -> &DamperState {
        &self.state
    }

    /// Restores a state from [`MrDamper::state`]. It is not checked here: a state that
    /// cannot be continued makes the next [`MrDamper::step`] fail with a named field. A state
    /// from outside (a restored FMU state) goes through [`MrDamper::restore`].
    pub fn set_state(&mut self, s: DamperState) {
        self.state = s;
    }

    /// Restores `s` if the model can reach it with these parameters, else names the first field
    /// that it cannot and leaves the damper unchanged: every value finite, both step sizes
    /// positive, `i_eff` in `[0, i_max]`, and `|z|` within [`DamperParams::z_bound`], with
    /// [`Z_HEADROOM`] for the integrator's error.
    pub fn restore(&mut self, s: DamperState) -> Result<(), StepError> {
        s.check()?;
        let p = &self.params;
        let z_max = p.z_bound() * (1.0 + Z_HEADROOM);
        let unreachable = |field, value, bound: String| StepError::UnreachableState {
            field,
            value,
            bound,
        };
        if s.z.abs() > z_max {
            return Err(unreachable("z", s.z, format!("|z| <= {z_max} mm")));
        }
        if !(0.0..=p.i_max).contains(&s.i_eff) {
            return Err(unreachable(
                "i_eff",
                s.i_eff,
                format!("in [0, {}] A", p.i_max),
            ));
        }
        self.state = s;
        Ok(())
    }

    /// Equilibrium start at stroke `x` \[m\]: `y = x`, `z = 0`, `i_eff = clamp(i_cmd)`, no
    /// input history and no step-size memory.
    pub fn initialize(&mut self, x: f64, i_cmd: f64) {
        self.state = DamperState::at_rest(x * MM, self.params.clamp_current(i_cmd));
    }

    /// The current the coefficients see \[A\]: `i_cmd` clamped to `[0, i_max]`, or with
    /// `tau > 0` the lag state (clamped likewise, should `i_max` have been lowered).
    #[inline]
    pub fn effective_current(&self, i_cmd: f64) -> f64 {
        if self.params.tau > 0.0 {
            self.params.clamp_current(self.state.i_eff)
        } else {
            self.params.clamp_current(i_cmd)
        }
    }

    /// Damper force `F = c1·ẏ + k1(x − x0)` \[N\] (Eq. 4) at the present state for stroke `x`
    /// \[m\], stroke velocity `v` [m/s] and command `i_cmd` \[A\] (direct feedthrough of `x`,
    /// `v`, and of `i_cmd` when `tau = 0`). Non-finite inputs give a non-finite force.
    pub fn force(&self, x: f64, v: f64, i_cmd: f64) -> f64 {
        let k = Coefficients::at(&self.params, self.effective_current(i_cmd));
        equations::force(&self.params, &k, x * MM, v * MM, self.state.y, self.state.z)
    }

    /// Advances the state from `t` to `t + h` \[s\] with the inputs sampled at `t`: stroke `x`
    /// \[m\] and velocity `v` [m/s] continued per [`InputMode`], current `i_cmd` \[A\] held,
    /// clamped and, with `tau > 0`, passed through the exact exponential lag
    /// `i_eff(s) = I + (i_eff(0) − I)·e^(−s/τ)`. On error the state is unchanged.
    pub fn step(&mut self, x: f64, v: f64, i_cmd: f64, h: f64) -> Result<StepReport, StepError> {
        for (input, value) in [("x", x), ("v", v), ("i_cmd", i_cmd)] {
            if !value.is_finite() {
                return Err(StepError::NonFiniteInput { input, value });
            }
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(StepError::InvalidStepSize { h });
        }
        self.state.check()?;

        let p = self.params;
        let st = &self.state;
        let (x_mm, v_mm, a_mm) = (x * MM, v * MM, self.input_acceleration(v) * MM);
        let ctl = Control {
            rtol: self.settings.rtol,
            atol: self.settings.atol,
            max_substeps: self.settings.max_substeps,
        };
        let memory = Memory {
            h_next: st.h_next,
            err_prev: st.err_prev,
        };
        let i_cmd = p.clamp_current(i_cmd);
        let i0 = p.clamp_current(st.i_eff);
        let inputs = move |s: f64| (x_mm + s * (v_mm + 0.5 * a_mm * s), v_mm + a_mm * s);
        let y0 = [st.y, st.z];

        let (result, i_end) = if p.tau > 0.0 {
            let lag = move |s: f64| i_cmd + (i0 - i_cmd) * (-s / p.tau).exp();
            let rhs = |s: f64, y: [f64; 2]| {
                let (xs, vs) = inputs(s);
                equations::rates(&p, &Coefficients::at(&p, lag(s)), xs, vs, y[0], y[1])
            };
            (dopri::integrate(rhs, y0, h, ctl, memory), lag(h))
        } else {
            let k = Coefficients::at(&p, i_cmd);
            let rhs = |s: f64, y: [f64; 2]| {
                let (xs, vs) = inputs(s);
                equations::rates(&p, &k, xs, vs, y[0], y[1])
            };
            (dopri::integrate(rhs, y0, h, ctl, memory), i_cmd)
        };

        let out = result.map_err(|f| match f {
            Failure::TooManySubsteps { reached } => StepError::TooManySubsteps {
                max_substeps: ctl.max_substeps,
                reached,
                h,
            },
            Failure::StepSizeUnderflow { reached, h: h_sub } => {
                StepError::StepSizeUnderflow { h_sub, reached, h }
            }
        })?;
        let next = DamperState {
            y: out.y[0],
            z: out.y[1],
            i_eff: i_end,
            previous: Some(PreviousSample { v, h }),
            h_next: out.memory.h_next,
            err_prev: out.memory.err_prev,
        };
        next.check()?;
        self.state = next;
        Ok(StepReport {
            accepted: out.accepted,
            rejected: out.rejected,
            rhs_evals: out.rhs_evals,
        })
    }

    /// The stroke acceleration \[m/s²\] assumed over the next step for a velocity sample `v`:
    /// `(v − v_prev)/h_prev` with [`InputMode::Extrapolate`] and a previous sample, else 0.
    #[inline]
    fn input_acceleration(&self, v: f64) -> f64 {
        match (self.settings.input_mode, self.state.previous) {
            (InputMode::Extrapolate, Some(prev)) => (v - prev.v) / prev.h,
            _ => 0.0,
        }
    }

    /// Stroke \[m\] and velocity \[m/s\] a time `s` into the next step, as [`MrDamper::step`]
    /// continues the samples `x`, `v` (call it before `step`).
    #[inline]
    pub fn extrapolated_inputs(&self, x: f64, v: f64, s: f64) -> (f64, f64) {
        let a = self.input_acceleration(v);
        (x + s * (v + 0.5 * a * s), v + a * s)
    }

    /// Quasi-static force \[N\] at constant stroke velocity `v` [m/s], stroke `x` \[m\] and
    /// current `i` \[A\] (clamped to `[0, i_max]`): `F_qs = c1(I)·v + k1(x − x0)`, the limit
    /// Eq. 4 approaches when `ẋ = v` is held (derivation in the crate docs).
    pub fn quasi_static_force(&self, x: f64, v: f64, i: f64) -> f64 {
        let c1 = self.params.c1.eval(self.params.clamp_current(i));
        c1 * v * MM + self.params.k1 * (x * MM - self.params.x0)
    }

    /// `(F_min, F_max)` \[N\]: the range of [`MrDamper::quasi_static_force`] over
    /// `I ∈ [0, i_max]` at stroke `x` \[m\] and velocity `v` [m/s], from the exact range of the
    /// quadratic `c1` on that interval. For Table 1 (`c1` increasing) and `v ≥ 0` these are
    /// the forces at 0 A and at `i_max`; for `v < 0` the other way round.
    pub fn force_bounds(&self, x: f64, v: f64) -> (f64, f64) {
        let (c_lo, c_hi) = self.params.c1.range_on(0.0, self.params.i_max);
        let v_mm = v * MM;
        let spring = self.params.k1 * (x * MM - self.params.x0);
        if v_mm >= 0.0 {
            (c_lo * v_mm + spring, c_hi * v_mm + spring)
        } else {
            (c_hi * v_mm + spring, c_lo * v_mm + spring)
        }
    }
}
