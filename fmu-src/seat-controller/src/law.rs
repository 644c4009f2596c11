//! What a control law sees and decides each step, and the memory it keeps between steps.
//!
//! A law is built once per parameter set ([`crate::strategy::Facts::build`]); its constant data and
//! scratch space live in the law object, everything a bit-exact continuation needs in its
//! [`Memory`], which the controller saves, restores and rolls back with its own state.

use mr_damper::MrDamper;
use serde::{Deserialize, Serialize};

use crate::controller::Measurements;
use crate::params::ControllerParams;

/// The controller's estimates and the ADRC layer's command at one sample.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Situation<'a> {
    pub params: &'a ControllerParams,
    /// The measurements of this sample (as given).
    pub measured: &'a Measurements,
    /// Time since the previous good sample \[s\]; `None` at the first one.
    pub elapsed: Option<f64>,
    /// Estimated seat displacement, velocity, acceleration \[m, m/s, m/s²\].
    pub seat: [f64; 3],
    /// The measured seat and cab accelerations \[m/s²\] without the accelerometers' bias
    /// (realistic sensors: high-passed; the cab's 0 unless a cab accelerometer is connected).
    pub accelerations: [f64; 2],
    /// Estimated stroke \[m\] and stroke velocity \[m/s\].
    pub stroke: f64,
    pub stroke_velocity: f64,
    /// The ADRC force command (Eqs. 21–22) and the same limited to the damper's band \[N\].
    pub command: f64,
    pub demand: f64,
    /// The previous step's current \[A\].
    pub previous_current: f64,
    /// The controller's damper model: quasi-static forces and bounds, and — for a law that asked
    /// for it ([`Law::damper_model`]) — advanced to the present sample.
    pub damper: &'a MrDamper,
}

impl Situation<'_> {
    /// The quasi-static force at current `i` and the present stroke and velocity \[N\].
    pub fn force_at(&self, i: f64) -> f64 {
        self.damper
            .quasi_static_force(self.stroke, self.stroke_velocity, i)
    }

    /// `(i, force_at(i))`.
    pub fn constant(&self, i: f64) -> Decision {
        Decision {
            current: i,
            demand: self.force_at(i),
            fallback: None,
        }
    }

    /// `I_max` when `on`, else 0 A, with its quasi-static force.
    pub fn on_off(&self, on: bool) -> Decision {
        self.constant(if on { self.params.i_max } else { 0.0 })
    }
}

/// A law's decision for the step to come.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Decision {
    /// Coil current \[A\] (clamped to `[0, I_max]` by the controller).
    pub current: f64,
    /// The force the law asks of the damper \[N\].
    pub demand: f64,
    /// Why the law could not decide as designed and fell back (counted, warned once per run).
    pub fallback: Option<Fallback>,
}

/// Why a law fell back to its fallback law for a sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fallback {
    /// The law's state estimate is not finite.
    NonFiniteEstimate,
    /// The law's QP reached its iteration cap.
    IterationCap,
    /// The law's QP met a non-finite number or a Hessian that is not positive definite.
    Numerical,
    /// The law's QP had a lower bound above its upper bound.
    Infeasible,
    /// The law's model gave a non-finite output.
    NonFiniteOutput,
}

impl std::fmt::Display for Fallback {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Fallback::NonFiniteEstimate => "its state estimate is not finite",
            Fallback::IterationCap => "its QP reached the iteration cap",
            Fallback::Numerical => "its QP met a non-finite number or a non-positive pivot",
            Fallback::Infeasible => "its QP's bounds cross",
            Fallback::NonFiniteOutput => "its model's output is not finite",
        })
    }
}

/// A control law.
pub(crate) trait Law: std::fmt::Debug + Send + LawClone {
    /// Whether the controller's damper model must follow the damper (advanced every step with
    /// the previous stroke estimates and command): the exact inverse needs it.
    fn damper_model(&self) -> bool {
        false
    }

    /// The number of values of the law's [`Memory`].
    fn memory_len(&self) -> usize {
        0
    }

    /// The decision at this sample; `memory` is this law's (zeros before the first sample).
    fn decide(&mut self, s: &Situation, memory: &mut Memory) -> Decision;
}

/// `Clone` for boxed laws.
pub(crate) trait LawClone {
    fn clone_box(&self) -> Box<dyn Law>;
}

impl<T: Law + Clone + 'static> LawClone for T {
    fn clone_box(&self) -> Box<dyn Law> {
        Box::new(self.clone())
    }
}

impl Clone for Box<dyn Law> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}

/// Capacity of a law's memory (values).
pub(crate) const MEMORY: usize = 160;

/// A law's state between steps: a fixed number of values (no allocation when copied), serialized
/// as the used prefix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Memory {
    values: [f64; MEMORY],
    len: usize,
}

impl Memory {
    /// `len` zeros.
    pub(crate) fn zeros(len: usize) -> Self {
        assert!(
            len <= MEMORY,
            "a law's memory holds at most {MEMORY} values"
        );
        Memory {
            values: [0.0; MEMORY],
            len,
        }
    }

    pub(crate) fn values(&self) -> &[f64] {
        &self.values[..self.len]
    }

    pub(crate) fn values_mut(&mut self) -> &mut [f64] {
        &mut self.values[..self.len]
    }

    /// Becomes a copy of `other`, copying its used prefix only (a whole copy moves every value).
    pub(crate) fn copy_from(&mut self, other: &Memory) {
        self.values[..other.len].copy_from_slice(other.values());
        self.len = other.len;
    }
}

impl Serialize for Memory {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.values().serialize(s)
    }
}

impl<'de> Deserialize<'de> for Memory {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = Vec::<f64>::deserialize(d)?;
        if v.len() > MEMORY {
            return Err(serde::de::Error::custom(format!(
                "a law's memory holds at most {MEMORY} values, got {}",
                v.len()
            )));
        }
        let mut m = Memory::zeros(v.len());
        m.values_mut().copy_from_slice(&v);
        Ok(m)
    }
}
