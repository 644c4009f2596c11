//! What the model-predictive laws (`mpc`, `mpc_anfis`) share: the Kalman estimate of the plant's
//! state (module `estimator`) kept in the law's memory and advanced every sample, and the rule that
//! turns a force inside the damper's band into a current.

use super::estimator::{Estimate, Measurement, first_guess};
use super::model::{M6, PlantModel, SEAT_VELOCITY, STROKE, V6};
use crate::law::{Decision, Fallback, Situation};
use crate::laws::adrc::Inverse;
use crate::laws::on_off::{Motion, OnOff};
use crate::params::{ControllerParams, Sensors};

/// Where the estimate sits in a law's memory: the state, its covariance (row-major), the force the
/// damper model gave for the last command. A law keeps its own values after these.
pub(super) const S: usize = 0;
pub(super) const P: usize = 6;
pub(super) const APPLIED: usize = 42;
pub(super) const ESTIMATE_LEN: usize = 43;

/// The step map and process noise of the Kalman filter for one communication step.
#[derive(Clone, Debug)]
struct StepMap {
    h: f64,
    phi: M6,
    gamma: V6,
    q: M6,
}

/// The filter: the plant model and the step map of the last step size.
#[derive(Clone, Debug)]
pub(super) struct Filter {
    pub model: PlantModel,
    step: Option<StepMap>,
}

impl Filter {
    pub fn new(p: &ControllerParams) -> Self {
        Filter {
            model: PlantModel::new(&p.plant),
            step: None,
        }
    }

    fn step_map(&mut self, h: f64, p: &ControllerParams) -> &StepMap {
        if self
            .step
            .as_ref()
            .is_none_or(|m| m.h.to_bits() != h.to_bits())
        {
            let (phi, gamma) = self.model.discrete(h);
            let q = self
                .model
                .process_noise(h, p.mpc.road_intensity, p.mpc.force_intensity);
            self.step = Some(StepMap { h, phi, gamma, q });
        }
        self.step.as_ref().expect("just set")
    }

    /// The measurements the sensor configuration gives the filter.
    fn measurements(&self, s: &Situation, out: &mut [Measurement; 4]) -> usize {
        let p = s.params;
        let m = &p.mpc;
        let (r_a, r_v) = (p.kalman.r_a + m.r_acceleration, p.kalman.r_v + m.r_velocity);
        match p.sensing.sensors {
            Sensors::Ideal => {
                out[0] = Measurement::of_state(SEAT_VELOCITY, s.seat[1], r_v);
                out[1] = Measurement::of_state(STROKE, s.stroke, m.r_stroke);
                out[2] = Measurement::stroke_velocity(s.stroke_velocity, m.r_velocity);
                out[3] =
                    Measurement::acceleration(&self.model, SEAT_VELOCITY, s.accelerations[0], r_a);
                4
            }
            Sensors::Realistic => {
                out[0] =
                    Measurement::acceleration(&self.model, SEAT_VELOCITY, s.accelerations[0], r_a);
                out[1] = Measurement::of_state(
                    STROKE,
                    s.measured.stroke,
                    p.sensing.r_stroke + m.r_stroke,
                );
                if p.sensing.cab_accelerometer {
                    out[2] = Measurement::cab_acceleration(
                        &self.model,
                        s.accelerations[1],
                        r_a,
                        m.road_velocity_variance,
                    );
                    3
                } else {
                    2
                }
            }
        }
    }

    /// The estimate in `mem` advanced to this sample (predicted over the past step with the
    /// force of the last command, updated with the measurements; started at the first sample);
    /// whether it and its covariance are finite.
    pub fn advance(&mut self, s: &Situation, mem: &mut [f64]) -> bool {
        let p = s.params;
        let previous = mem[APPLIED];
        let mut buf = [Measurement::of_state(0, 0.0, 1.0); 4];
        let count = self.measurements(s, &mut buf);
        let (head, _) = mem.split_at_mut(APPLIED);
        let (sv, pv) = head.split_at_mut(P);
        let mut est = Estimate {
            s: &mut sv[S..],
            p: pv,
        };
        match s.elapsed {
            None => {
                let (s0, prior) = first_guess(s.stroke, s.seat[1], s.stroke_velocity);
                est.start(&s0, &prior);
            }
            Some(h) => {
                let map = self.step_map(h, p);
                let (phi, gamma, q) = (map.phi, map.gamma, map.q);
                est.predict(&phi, &gamma, &q, previous);
            }
        }
        est.update(&buf[..count], previous);
        mem[S..APPLIED].iter().all(|v| v.is_finite())
    }
}

/// The estimated state in `mem`.
pub(super) fn state(mem: &[f64]) -> V6 {
    V6::from_column_slice(&mem[S..S + 6])
}

/// The decision for force `f` in the band `[lo, hi]` at the present sample: a bound's current when
/// `f` sits on a bound, else the inverse's.
pub(super) fn decision(s: &Situation, f: f64, lo: f64, hi: f64, inverse: &Inverse) -> Decision {
    let p = s.params;
    let current = if f <= lo || f >= hi {
        let (off, on) = (s.force_at(0.0), s.force_at(p.i_max));
        if (f - on).abs() <= (f - off).abs() {
            p.i_max
        } else {
            0.0
        }
    } else {
        inverse.current(s, f)
    };
    Decision {
        current,
        demand: f,
        fallback: None,
    }
}

/// `sh_add` on the same estimates for a sample the law could not decide (`cause`); a non-finite
/// estimate starts again from the first guess.
pub(super) fn fall_back(
    s: &Situation,
    mem: &mut [f64],
    estimated: bool,
    cause: Fallback,
    fallback: &OnOff,
) -> Decision {
    if !estimated {
        let (g, prior) = first_guess(s.stroke, s.seat[1], s.stroke_velocity);
        mem[S..S + 6].copy_from_slice(g.as_slice());
        for i in 0..6 {
            for j in 0..6 {
                mem[P + 6 * i + j] = if i == j { prior[i] } else { 0.0 };
            }
        }
    }
    Decision {
        fallback: Some(cause),
        ..s.on_off(fallback.on(&Motion::of(s)))
    }
}

/// Keeps the force the damper model gives for the decision's current (the filter's input next
/// sample) and returns the decision.
pub(super) fn applied(s: &Situation, mem: &mut [f64], decision: Decision) -> Decision {
    let current = decision.current.clamp(0.0, s.params.i_max);
    mem[APPLIED] = s.damper.force(s.stroke, s.stroke_velocity, current);
    decision
}
