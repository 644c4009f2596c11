//! The classic semi-active comfort laws, each an on–off decision between `I_max` and 0 A on
//! the estimated motion (docs/equations.md: the anchors every ADRC row is judged against).
//!
//! Signs: stroke velocity `ẋ = ż_s − ż_c` (positive in extension); the damper force resists
//! `ẋ`. Switching on helps when the force the damper would add opposes the seat's motion.

use anfis::Anfis;

use crate::error::ControllerError;
use crate::law::{Decision, Law, Memory, Situation};
use crate::params::ControllerParams;
use crate::strategy::Strategy;

/// The estimated seat motion and stroke velocity an on–off law reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Motion {
    /// Seat velocity `ż_s` [m/s].
    pub seat_velocity: f64,
    /// Seat acceleration `z̈_s` [m/s²].
    pub seat_acceleration: f64,
    /// Stroke velocity `ẋ` [m/s].
    pub stroke_velocity: f64,
}

/// An on–off law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum OnOff {
    /// Skyhook (Karnopp et al. 1974): on when `ż_s·ẋ > 0`.
    Skyhook,
    /// Acceleration-driven damper (Savaresi, Silani, Bittanti 2005): on when `z̈_s·ẋ > 0`.
    Add,
    /// Mixed skyhook–ADD (Savaresi & Spelta 2007) with crossover `α` [rad/s]: skyhook where
    /// `z̈_s² ≤ α²ż_s²` (slow motion), ADD elsewhere.
    ShAdd { crossover: f64 },
}

pub(crate) fn build(
    p: &ControllerParams,
    _: Option<Anfis>,
) -> Result<Box<dyn Law>, ControllerError> {
    Ok(Box::new(match p.strategy {
        Strategy::Skyhook => OnOff::Skyhook,
        Strategy::Add => OnOff::Add,
        _ => OnOff::ShAdd {
            crossover: p.sh_add_crossover,
        },
    }))
}

impl Law for OnOff {
    fn decide(&mut self, s: &Situation, _: &mut Memory) -> Decision {
        s.on_off(self.on(&Motion::of(s)))
    }
}

impl Motion {
    /// The estimated motion of a situation.
    pub fn of(s: &Situation) -> Motion {
        Motion {
            seat_velocity: s.seat[1],
            seat_acceleration: s.seat[2],
            stroke_velocity: s.stroke_velocity,
        }
    }
}

impl OnOff {
    /// Whether the damper is switched to `I_max`.
    pub fn on(self, m: &Motion) -> bool {
        let (v, a, x_dot) = (m.seat_velocity, m.seat_acceleration, m.stroke_velocity);
        match self {
            OnOff::Skyhook => v * x_dot > 0.0,
            OnOff::Add => a * x_dot > 0.0,
            OnOff::ShAdd { crossover } => {
                if a * a - crossover * crossover * v * v <= 0.0 {
                    v * x_dot > 0.0
                } else {
                    a * x_dot > 0.0
                }
            }
        }
    }
}

/// Clipped-optimal switching (Dyke et al. 1996): on when the desired force `f_desired` \[N\]
/// exceeds the present force `f` in magnitude with the same sign, `(f_desired − f)·f > 0`.
pub(crate) fn clipped_optimal(f_desired: f64, f: f64) -> bool {
    (f_desired - f) * f > 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn motion(seat_velocity: f64, seat_acceleration: f64, stroke_velocity: f64) -> Motion {
        Motion {
            seat_velocity,
            seat_acceleration,
            stroke_velocity,
        }
    }

    #[test]
    fn skyhook_and_add_follow_their_products() {
        assert!(OnOff::Skyhook.on(&motion(0.1, -5.0, 0.2)));
        assert!(!OnOff::Skyhook.on(&motion(-0.1, 5.0, 0.2)));
        assert!(OnOff::Add.on(&motion(-0.1, 5.0, 0.2)));
        assert!(!OnOff::Add.on(&motion(0.1, -5.0, 0.2)));
    }

    #[test]
    fn mixed_law_is_skyhook_below_and_add_above_the_crossover() {
        let law = OnOff::ShAdd { crossover: 20.0 };
        // |a| < α|v|: skyhook's decision; |a| > α|v|: ADD's.
        for m in [motion(0.1, -1.0, 0.3), motion(-0.1, 1.0, 0.3)] {
            assert_eq!(law.on(&m), OnOff::Skyhook.on(&m));
            assert_ne!(law.on(&m), OnOff::Add.on(&m));
        }
        for m in [motion(0.01, -5.0, 0.3), motion(-0.01, 5.0, 0.3)] {
            assert_eq!(law.on(&m), OnOff::Add.on(&m));
            assert_ne!(law.on(&m), OnOff::Skyhook.on(&m));
        }
    }

    #[test]
    fn clipped_optimal_raises_the_force_only_toward_the_desired_one() {
        assert!(clipped_optimal(100.0, 40.0));
        assert!(clipped_optimal(-100.0, -40.0));
        assert!(!clipped_optimal(30.0, 40.0));
        assert!(!clipped_optimal(-100.0, 40.0));
    }
}
