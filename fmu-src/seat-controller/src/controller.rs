//! The seat controller: observation layer, ADRC, limiter and inverse, one call per
//! communication step.

use crate::adrc::{Adrc, washout};
use crate::error::{ControllerError, StateError, StepError, Warning};
use crate::law::{Fallback, Law, Memory, Situation};
use crate::leso::Leso;
use crate::limiter::limit;
use crate::params::{ControllerParams, Reference, Sensors};
use crate::sensing::{Estimate, Observation, first_non_finite, observe};
use crate::strategy::Strategy;
use anfis::Anfis;
use mr_damper::{DamperState, MrDamper, SolverSettings};
use serde::{Deserialize, Serialize};

/// The measured signals at one communication point (SI).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Measurements {
    /// Seat displacement `z_s` about static equilibrium \[m\].
    pub seat_displacement: f64,
    /// Seat velocity `ż_s` [m/s].
    pub seat_velocity: f64,
    /// Seat acceleration `z̈_s` [m/s²].
    pub seat_acceleration: f64,
    /// Damper stroke `x = z_s − z_c` \[m\] (docs/units-and-signs.md).
    pub stroke: f64,
    /// Stroke velocity `ẋ = ż_s − ż_c` [m/s].
    pub stroke_velocity: f64,
    /// Cab (floor) acceleration `z̈_c` [m/s²]; read only with realistic sensors and a cab
    /// accelerometer.
    pub cab_acceleration: f64,
}

/// What one step commands, to be held over the communication step.
#[derive(Clone, Debug, PartialEq)]
pub struct Output {
    /// Coil current command \[A\], in `[0, I_max]`.
    pub current: f64,
    /// The force the strategy asks of the damper \[N\]: for ADRC strategies the force
    /// command after the limiter; for strategies 0–2 the quasi-static force at `current`.
    pub force_demand: f64,
    /// The ADRC force command `u = (u0 − z3)/b0` \[N\] before limiting (computed in every
    /// strategy).
    pub force_command: f64,
    /// The LESO's total-disturbance estimate `z3` [m/s²] (Eq. 20).
    pub disturbance_estimate: f64,
    /// Set when the step had to hold or restart something; see [`Warning`].
    pub warning: Option<Warning>,
    /// Why the law fell back to its simpler rule at this sample, if it did.
    pub fallback: Option<Fallback>,
    /// Samples at which the law fell back to its simpler rule since the start (a running count).
    pub fallbacks: u64,
    /// Samples that came with a [`Warning`] since the start, this one included.
    pub warnings: u64,
}

/// Filter and observer estimates after a good measurement.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct Estimates {
    observation: Observation,
    /// LESO state `(z1, z2, z3)`: seat displacement \[m\], velocity [m/s], disturbance [m/s²].
    leso: [f64; 3],
    /// The washout reference `r` \[m\] (follows `z1` whatever the reference in use).
    reference: f64,
    /// Estimated stroke \[m\] and stroke velocity [m/s] of that measurement (the damper-model
    /// copy is advanced from them at the next good step).
    stroke: f64,
    stroke_velocity: f64,
}

/// Everything a bit-exact continuation needs (serialise it with serde).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerState {
    /// `None` until the first good measurement.
    estimates: Option<Estimates>,
    /// Time since the estimates were last updated \[s\]: the step over which the next good
    /// call advances them.
    elapsed: f64,
    /// The last command (held while measurements are bad).
    current: f64,
    force_demand: f64,
    force_command: f64,
    /// The exact inverse's damper-model copy.
    damper: DamperState,
    /// The law's own state.
    law: Memory,
    /// Samples at which the law fell back, and samples with a warning (running counts).
    fallbacks: u64,
    warnings: u64,
}

impl ControllerState {
    /// Becomes a copy of `other`; the law's memory by its used prefix.
    fn copy_from(&mut self, other: &ControllerState) {
        let ControllerState {
            estimates,
            elapsed,
            current,
            force_demand,
            force_command,
            damper,
            law,
            fallbacks,
            warnings,
        } = other;
        self.estimates = *estimates;
        self.elapsed = *elapsed;
        self.current = *current;
        self.force_demand = *force_demand;
        self.force_command = *force_command;
        self.damper.clone_from(damper);
        self.law.copy_from(law);
        self.fallbacks = *fallbacks;
        self.warnings = *warnings;
    }
}

/// The controller of the SeatController FMU (the paper's Sect. 4, Fig. 10).
///
/// One [`SeatController::step`] per communication point `t_k`, with the measurements at
/// `t_k` and the step `h_k` that follows. The estimates are advanced over the time since the
/// previous good call (normally `h_{k−1}`), when the new measurement is available:
///
/// 1. Observation layer (module `sensing`): the Kalman filters predict over that interval
///    and update with the measurements the sensor configuration uses.
/// 2. LESO (Eq. 20) over that interval, with `y` = the estimated seat displacement and `u` =
///    the previous step's `force_demand`, both held. `u` is the force the controller asked
///    the damper for over that interval after the semi-active limiter — the best available
///    value of the force that acted. Feeding the unlimited command instead would make the
///    LESO read every clipped demand as a disturbance, and `z3` would wind up against the
///    constraint. The remaining gap (inverse-model error, hysteresis) is left for `z3` to
///    absorb, which is what it is for. `y(t_k)`, the newest sample, is held over the interval
///    that ends at it, so the command reacts to it in the same call; both holds are exact
///    solutions of Eq. (20) for their piecewise-constant signals, with the same transition
///    matrix. The washout reference (module `adrc`) follows `z1` the same way.
/// 3. ADRC force command (Eqs. 21–22), limiter to the quasi-static bounds at the estimated
///    stroke and velocity, then the strategy's current. With `saturation_aware`, a demand
///    clipped at a bound commands that bound's current (`I_max` or 0 A), and the inverse is
///    asked only strictly inside the feasible band, an ANFIS inverse only inside its
///    training ranges.
///
/// The current is clamped to `[0, I_max]`; the previous command is the ANFIS input
/// `I(k−1)`. `step` does not allocate.
#[derive(Clone, Debug)]
pub struct SeatController {
    params: ControllerParams,
    b0: f64,
    law: Box<dyn Law>,
    leso: Leso,
    adrc: Adrc,
    /// Bounds for the limiter, quasi-static forces and, for a law that asks for it, the model copy.
    model: MrDamper,
    state: ControllerState,
    /// Saved by [`SeatController::checkpoint`] (allocated once, copied into by prefix).
    checkpoint: ControllerState,
    /// The law's memory before its decision, put back when the step's result is not finite.
    law_before: Memory,
}

impl SeatController {
    /// A controller at rest with the parameters `written` (the preset applied, [`ControllerParams::in_use`]).
    /// `inverse` is the ANFIS model of a strategy that reads one (required there, ignored
    /// otherwise) with the strategy's [`crate::Strategy::model_inputs`]: an inverse's 4, for
    /// `mpc_anfis` its policy of the 6 plant states.
    pub fn new(written: ControllerParams, inverse: Option<Anfis>) -> Result<Self, ControllerError> {
        let params = written.in_use();
        params.validate()?;
        if let Some(model) = &inverse {
            let found = model.structure().n_inputs();
            if found != params.strategy.model_inputs() {
                return Err(if params.strategy == crate::Strategy::MpcAnfis {
                    ControllerError::PolicyInputs { found }
                } else {
                    ControllerError::InverseInputs { found }
                });
            }
        }
        let law = (params.strategy.facts().build)(&params, inverse)?;
        let damper = params.damper_params();
        // The coil lag is not compensated: the inverse solves for the coefficient current.
        let model_params = mr_damper::DamperParams { tau: 0.0, ..damper };
        let model = MrDamper::new(model_params, SolverSettings::default())
            .map_err(crate::params::ParamError::Damper)?;
        let b0 = params.b0;
        let state = ControllerState {
            estimates: None,
            elapsed: 0.0,
            current: 0.0,
            force_demand: 0.0,
            force_command: 0.0,
            damper: model.state().clone(),
            law: Memory::zeros(law.memory_len()),
            fallbacks: 0,
            warnings: 0,
        };
        Ok(Self {
            params,
            b0,
            leso: Leso::new(params.omega_o, b0),
            adrc: Adrc::new((params.k_p, params.k_d), params.disturbance_gain, b0),
            law,
            model,
            checkpoint: state.clone(),
            law_before: state.law,
            state,
        })
    }

    /// The parameters in use (the preset applied).
    pub fn params(&self) -> &ControllerParams {
        &self.params
    }

    /// The strategy in use.
    pub fn strategy(&self) -> Strategy {
        self.params.strategy
    }

    /// Back to the state of [`SeatController::new`].
    pub fn reset(&mut self) {
        self.model.initialize(0.0, 0.0);
        self.state = ControllerState {
            estimates: None,
            elapsed: 0.0,
            current: 0.0,
            force_demand: 0.0,
            force_command: 0.0,
            damper: self.model.state().clone(),
            law: Memory::zeros(self.law.memory_len()),
            fallbacks: 0,
            warnings: 0,
        };
    }

    /// A snapshot for save/restore.
    pub fn state(&self) -> ControllerState {
        ControllerState {
            damper: self.model.state().clone(),
            ..self.state.clone()
        }
    }

    /// Saves the present state (and the damper-model copy's) for [`SeatController::roll_back`]:
    /// a step taken ahead that may be undone. Cheaper than [`SeatController::state`] (no
    /// allocation, the law's memory copied by its used prefix).
    pub fn checkpoint(&mut self) {
        self.checkpoint.copy_from(&self.state);
        self.checkpoint.damper.clone_from(self.model.state());
    }

    /// Back to the last [`SeatController::checkpoint`].
    pub fn roll_back(&mut self) {
        self.state.copy_from(&self.checkpoint);
        self.model.set_state(self.checkpoint.damper.clone());
    }

    /// The state of the last [`SeatController::checkpoint`], as [`SeatController::state`] gives it.
    pub fn checkpointed(&self) -> ControllerState {
        self.checkpoint.clone()
    }

    /// Restores a snapshot from [`SeatController::state`] (possibly of another instance with
    /// the same parameters); the continuation is bit-exact. A snapshot with a non-finite or
    /// out-of-range value is refused, naming it, and the controller is unchanged.
    pub fn set_state(&mut self, s: ControllerState) -> Result<(), StateError> {
        check_state(&s, self.params.i_max, self.law.memory_len())?;
        // Last check: a refusal leaves the model (and the rest) unchanged.
        self.model
            .restore(s.damper.clone())
            .map_err(StateError::Damper)?;
        self.state = s;
        Ok(())
    }

    /// One control step: the measurements `m` at the present communication point and the
    /// step `h` \[s\] that follows (over which the returned current is to be held).
    ///
    /// Non-finite measurements (of those the sensor configuration uses), or a step whose
    /// arithmetic overflows, hold the estimates and the previous command and return it with
    /// a [`Warning`]; only an invalid `h` is an error (the controller is then unchanged).
    pub fn step(&mut self, m: &Measurements, h: f64) -> Result<Output, StepError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(StepError::InvalidStepSize { h });
        }
        if let Some((field, value)) = first_non_finite(m, &self.params) {
            return Ok(self.hold(h, Warning::NonFiniteMeasurement { field, value }));
        }
        let previous = self.state.estimates.as_ref().map(|e| &e.observation);
        let observation = observe(previous, m, self.state.elapsed, &self.params);
        Ok(self.control(h, observation, m))
    }

    /// Steps 2–3 of the type docs on the observation.
    fn control(&mut self, h: f64, observation: Observation, m: &Measurements) -> Output {
        let Estimate {
            seat: [zs, zs_dot, zs_ddot],
            stroke: x,
            stroke_velocity: v,
        } = observation.estimate();
        let elapsed = self.state.elapsed;
        let (z, reference) = self.observer([zs, zs_dot, zs_ddot]);
        let r = match self.params.reference {
            Reference::Zero => (0.0, 0.0),
            Reference::Washout => reference,
        };
        let command = self.adrc.force_command(&z, r);
        let demand = limit(command, self.model.force_bounds(x, v));
        let mut saved_model = None;
        let mut warning = None;
        if self.law.damper_model() {
            saved_model = Some(self.model.state().clone());
            warning = self.advance_model(x);
        }
        self.law_before.copy_from(&self.state.law);
        let accelerations = self.law_accelerations(m, &observation);
        let situation = Situation {
            params: &self.params,
            measured: m,
            elapsed: self.state.estimates.is_some().then_some(elapsed),
            seat: [zs, zs_dot, zs_ddot],
            accelerations,
            stroke: x,
            stroke_velocity: v,
            command,
            demand,
            previous_current: self.state.current,
            damper: &self.model,
        };
        let decision = self.law.decide(&situation, &mut self.state.law);

        let finite = |s: &[f64]| s.iter().all(|v| v.is_finite());
        let results = [
            (
                "the Kalman estimate",
                observation.values().all(|(_, v)| v.is_finite()),
            ),
            ("the LESO state", finite(&z)),
            ("the law's state", finite(self.state.law.values())),
            ("the washout reference", reference.0.is_finite()),
            ("the force command", command.is_finite()),
            ("the force demand", decision.demand.is_finite()),
            ("the current", decision.current.is_finite()),
        ];
        if let Some((quantity, _)) = results.into_iter().find(|(_, ok)| !ok) {
            if let Some(saved) = saved_model {
                self.model.set_state(saved);
            }
            self.state.law.copy_from(&self.law_before);
            return self.hold(h, Warning::NonFiniteResult { quantity });
        }
        let current = decision.current.clamp(0.0, self.params.i_max);
        self.state.estimates = Some(Estimates {
            observation,
            leso: z,
            reference: reference.0,
            stroke: x,
            stroke_velocity: v,
        });
        self.state.elapsed = h;
        self.state.current = current;
        self.state.force_demand = decision.demand;
        self.state.force_command = command;
        self.state.fallbacks += u64::from(decision.fallback.is_some());
        self.state.warnings += u64::from(warning.is_some());
        Output {
            current,
            force_demand: decision.demand,
            force_command: command,
            disturbance_estimate: z[2],
            warning,
            fallback: decision.fallback,
            fallbacks: self.state.fallbacks,
            warnings: self.state.warnings,
        }
    }

    /// The LESO state and the washout reference `(r, ṙ)` at the new seat estimate (Eq. 20 over
    /// the elapsed time, with the previous demand held).
    fn observer(&mut self, [zs, zs_dot, zs_ddot]: [f64; 3]) -> ([f64; 3], (f64, f64)) {
        let (elapsed, u_prev) = (self.state.elapsed, self.state.force_demand);
        match &self.state.estimates {
            // Start on the measured motion; z3 = ÿ − b0·u is the total disturbance (Eq. 19).
            None => ([zs, zs_dot, zs_ddot - self.b0 * u_prev], (zs, 0.0)),
            Some(e) => {
                let mut z = e.leso;
                self.leso.advance(&mut z, elapsed, u_prev, zs);
                let r = washout(e.reference, z[0], self.params.washout_cutoff, elapsed);
                (z, r)
            }
        }
    }

    /// The seat and cab accelerations a law reads: as measured (ideal sensors), or with the
    /// filters' low-passed bias removed (realistic; the cab's only with its accelerometer).
    fn law_accelerations(&self, m: &Measurements, observation: &Observation) -> [f64; 2] {
        match self.params.sensing.sensors {
            Sensors::Ideal => [m.seat_acceleration, 0.0],
            Sensors::Realistic => {
                let lp = observation.accel_lowpass;
                let cab = if self.params.sensing.cab_accelerometer {
                    m.cab_acceleration - lp[1]
                } else {
                    0.0
                };
                [m.seat_acceleration - lp[0], cab]
            }
        }
    }

    /// Brings the damper-model copy to the present, driven over the elapsed time by the
    /// previous stroke estimates and command (or starts it at rest at stroke `x`).
    fn advance_model(&mut self, x: f64) -> Option<Warning> {
        let Some(e) = &self.state.estimates else {
            self.model.initialize(x, self.state.current);
            return None;
        };
        let (x_prev, v, i, h) = (
            e.stroke,
            e.stroke_velocity,
            self.state.current,
            self.state.elapsed,
        );
        match self.model.step(x_prev, v, i, h) {
            Ok(_) => None,
            Err(error) => {
                self.model.initialize(x, self.state.current);
                Some(Warning::DamperModelRestarted { error })
            }
        }
    }

    /// The previous command again, the estimates untouched, `h` added to the elapsed time.
    fn hold(&mut self, h: f64, warning: Warning) -> Output {
        self.state.elapsed += h;
        self.state.warnings += 1;
        let s = &self.state;
        Output {
            current: s.current,
            force_demand: s.force_demand,
            force_command: s.force_command,
            disturbance_estimate: s.estimates.map_or(0.0, |e| e.leso[2]),
            warning: Some(warning),
            fallback: None,
            fallbacks: s.fallbacks,
            warnings: s.warnings,
        }
    }

    /// The unfiltered path: the same step with the raw seat signals in place of the
    /// Kalman estimate (ideal sensors).
    #[cfg(test)]
    fn step_unfiltered(&mut self, m: &Measurements, h: f64) -> Output {
        let raw = ControllerParams {
            kalman: crate::params::KalmanParams {
                r_x: 0.0,
                r_v: 0.0,
                r_a: 0.0,
                ..self.params.kalman
            },
            ..self.params
        };
        let previous = self.state.estimates.as_ref().map(|e| &e.observation);
        let observation = observe(previous, m, self.state.elapsed, &raw);
        self.control(h, observation, m)
    }
}

/// Finite values and ranges of a snapshot, naming the first bad one.
fn check_state(s: &ControllerState, i_max: f64, law_len: usize) -> Result<(), StateError> {
    let d = &s.damper;
    let mut scalars = vec![
        ("elapsed", s.elapsed),
        ("current", s.current),
        ("force_demand", s.force_demand),
        ("force_command", s.force_command),
        ("damper.y", d.y),
        ("damper.z", d.z),
        ("damper.i_eff", d.i_eff),
        ("damper.err_prev", d.err_prev),
    ];
    if let Some(p) = d.previous {
        scalars.extend([("damper.previous.v", p.v), ("damper.previous.h", p.h)]);
    }
    if let Some(h) = d.h_next {
        scalars.push(("damper.h_next", h));
    }
    if let Some(e) = &s.estimates {
        scalars.extend([
            ("estimates.stroke", e.stroke),
            ("estimates.stroke_velocity", e.stroke_velocity),
            ("estimates.reference", e.reference),
        ]);
        let names = [
            "estimates.leso.z1",
            "estimates.leso.z2",
            "estimates.leso.z3",
        ];
        scalars.extend(names.into_iter().zip(e.leso));
        scalars.extend(e.observation.values());
    }
    scalars.extend(s.law.values().iter().map(|&v| ("law", v)));
    if let Some(&(field, value)) = scalars.iter().find(|(_, v)| !v.is_finite()) {
        return Err(StateError::NonFinite { field, value });
    }
    let out = |field, value, requirement| StateError::OutOfRange {
        field,
        value,
        requirement,
    };
    if s.elapsed < 0.0 || (s.estimates.is_some() && s.elapsed == 0.0) {
        return Err(out(
            "elapsed",
            s.elapsed,
            "> 0 s once started, >= 0 s before",
        ));
    }
    if s.law.values().len() != law_len {
        return Err(out(
            "law",
            s.law.values().len() as f64,
            "as many values as the strategy keeps",
        ));
    }
    if !(0.0..=i_max).contains(&s.current) {
        return Err(out("current", s.current, "in [0, i_max]"));
    }
    for (field, h) in [
        ("damper.previous.h", d.previous.map(|p| p.h)),
        ("damper.h_next", d.h_next),
    ] {
        if let Some(h) = h.filter(|h| *h <= 0.0) {
            return Err(out(field, h, "> 0 s"));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests;
