//! Strategy `mpc_anfis`: the `mpc` law made explicit. An ANFIS policy of the Kalman estimate of
//! the plant's state `s` (module `filter`, the estimate `mpc` keeps; `s` in the order of module
//! `model`) gives the force's place in the damper's band at the present sample ([`in_band`]: 0 the
//! lower bound, 1 the upper), which becomes a current by the rule of `mpc` with the exact inverse.
//! The policy is trained offline on the MPC's own decisions at the states this law visits (DAgger:
//! `damper-inverse`'s `train mpc-anfis`), so a sample costs one forward pass instead of two QP
//! solves. Each sensor configuration has its own policy ([`policy_file`]), trained on the estimates
//! of its own filter with its own tuned teacher. A non-finite estimate or policy output falls back
//! to `sh_add` on the same estimates.

use anfis::Anfis;

use super::filter::{self, ESTIMATE_LEN, Filter};
use crate::error::ControllerError;
use crate::law::{Decision, Fallback, Law, Memory, Situation};
use crate::laws::adrc::Inverse;
use crate::laws::on_off::OnOff;
use crate::params::ControllerParams;

/// The policy's file in the FMU's `resources/` per sensor configuration, in the order of
/// [`crate::SENSOR_MODES`].
pub const POLICY_FILES: [&str; 3] = [
    "mpc_anfis_ideal.json",
    "mpc_anfis_realistic.json",
    "mpc_anfis_realistic_cab_accelerometer.json",
];

/// The parameters whose values a policy was trained for, recorded under these names in its file's
/// training metrics: the noise variances its filter was told (the FMU warns when they differ).
pub const TRAINED_FOR: [&str; 2] = ["r_a", "r_stroke"];

/// The policy of the sensor configuration of `p`.
pub fn policy_file(p: &ControllerParams) -> &'static str {
    POLICY_FILES[p.sensing.mode()]
}

/// The policy's inputs: the plant state `s = (z_b − z_s, x, z_c − z_0, ż_b, ż_s, ż_c)`.
pub const POLICY_INPUTS: usize = 6;

#[derive(Clone, Debug)]
pub(crate) struct MpcAnfis {
    filter: Filter,
    /// `None` only while a teacher drives (training; a teacher that drives decides alone).
    policy: Option<Box<Anfis>>,
    inverse: Inverse,
    fallback: OnOff,
    #[cfg(feature = "teacher")]
    teacher: Option<Box<crate::teacher::Teacher>>,
}

pub(crate) fn model_file(p: &ControllerParams) -> Option<&'static str> {
    Some(policy_file(p))
}

pub(crate) fn build(
    p: &ControllerParams,
    model: Option<Anfis>,
) -> Result<Box<dyn Law>, ControllerError> {
    #[cfg(feature = "teacher")]
    let teacher = crate::teacher::for_law(p)?;
    #[cfg(feature = "teacher")]
    let teacher_drives = teacher.as_ref().is_some_and(|t| t.drives());
    #[cfg(not(feature = "teacher"))]
    let teacher_drives = false;
    if model.is_none() && !teacher_drives {
        return Err(ControllerError::MissingModel {
            strategy: p.strategy,
            file: policy_file(p),
        });
    }
    Ok(Box::new(MpcAnfis {
        filter: Filter::new(p),
        policy: model.map(Box::new),
        inverse: Inverse::of(p, None),
        fallback: OnOff::ShAdd {
            crossover: p.sh_add_crossover,
        },
        #[cfg(feature = "teacher")]
        teacher,
    }))
}

/// The force at the policy's output `u`, its place in the band `[lo, hi]` (0 the lower bound, 1
/// the upper; beyond them the bound).
pub fn in_band(u: f64, lo: f64, hi: f64) -> f64 {
    if u <= 0.0 {
        lo
    } else if u >= 1.0 {
        hi
    } else {
        lo + u * (hi - lo)
    }
}

/// The policy's training target for the expert's force `f` in the band `[lo, hi]`: its place in
/// the band, pushed to `−SATURATED` or `1 + SATURATED` where `f` sits on a bound, so that the fit
/// reaches past the bound there and [`in_band`] gives the bound itself.
pub fn target(f: f64, lo: f64, hi: f64) -> f64 {
    let width = hi - lo;
    if f <= lo || width <= 0.0 {
        -SATURATED
    } else if f >= hi {
        1.0 + SATURATED
    } else {
        (f - lo) / width
    }
}

/// How far past the band a bound's target lies (in band widths).
pub const SATURATED: f64 = 0.5;

impl Law for MpcAnfis {
    fn damper_model(&self) -> bool {
        true
    }

    fn memory_len(&self) -> usize {
        ESTIMATE_LEN
    }

    fn decide(&mut self, s: &Situation, memory: &mut Memory) -> Decision {
        let mem = memory.values_mut();
        #[cfg(feature = "teacher")]
        let previous = mem[filter::APPLIED];
        let estimated = self.filter.advance(s, mem);
        let s0 = filter::state(mem);
        let (lo, hi) = s.damper.force_bounds(s.stroke, s.stroke_velocity);
        #[cfg(feature = "teacher")]
        let taught = self
            .teacher
            .as_mut()
            .and_then(|t| t.teach(s, &s0, previous, estimated, (lo, hi)));
        #[cfg(not(feature = "teacher"))]
        let taught: Option<Result<f64, Fallback>> = None;
        let force = match (taught, &self.policy) {
            (Some(expert), _) => expert,
            (None, _) if !estimated => Err(Fallback::NonFiniteEstimate),
            (None, Some(policy)) => {
                let u = policy.eval(s0.as_slice());
                if u.is_finite() {
                    Ok(in_band(u, lo, hi))
                } else {
                    Err(Fallback::NonFiniteOutput)
                }
            }
            // Not reached: a law is built with a policy unless a teacher drives.
            (None, None) => Err(Fallback::NonFiniteOutput),
        };
        let decision = match force {
            Ok(f) => filter::decision(s, f, lo, hi, &self.inverse),
            Err(cause) => filter::fall_back(s, mem, estimated, cause, &self.fallback),
        };
        filter::applied(s, mem, decision)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_target_maps_back_to_its_force_and_a_bound_to_the_bound_itself() {
        let (lo, hi) = (-120.0, 340.0);
        for f in [-119.5, -50.0, 0.0, 200.0, 339.0] {
            let back = in_band(target(f, lo, hi), lo, hi);
            assert!((back - f).abs() <= 1e-12 * hi, "{f} -> {back}");
        }
        assert_eq!(target(lo, lo, hi), -SATURATED);
        assert_eq!(target(hi, lo, hi), 1.0 + SATURATED);
        // A fit that lands anywhere past a bound gives the bound exactly (its current, not the
        // inverse's).
        for u in [-SATURATED, -1e-9, 0.0] {
            assert_eq!(in_band(u, lo, hi), lo);
        }
        for u in [1.0, 1.0 + 1e-9, 1.0 + SATURATED] {
            assert_eq!(in_band(u, lo, hi), hi);
        }
        // A band of no width (at rest): its one force.
        assert_eq!(target(5.0, 5.0, 5.0), -SATURATED);
        assert_eq!(in_band(0.3, 5.0, 5.0), 5.0);
    }
}
