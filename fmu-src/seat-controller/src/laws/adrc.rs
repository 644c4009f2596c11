//! Strategies 3–6: the ADRC force demand (the controller's ADRC layer, Eqs. 20–22, limited to the
//! damper's band) turned into a current by an inverse damper model: an ANFIS model
//! `(x, ẋ, F_d, I(k−1)) → I` (Sect. 3) or the exact numerical inverse of the damper-model copy.
//!
//! With `saturation_aware`, a demand clipped at a bound commands that bound's current (`I_max` or
//! 0 A), the inverse is asked only strictly inside the feasible band, and an ANFIS model only
//! inside the input ranges it was trained on.

use anfis::Anfis;

use crate::error::ControllerError;
use crate::inverse::{Tolerances, exact_current};
use crate::law::{Decision, Law, Memory, Situation};
use crate::params::ControllerParams;

/// How a force demand becomes a current.
#[derive(Clone, Debug)]
pub(crate) enum Inverse {
    Anfis(Box<Anfis>),
    Exact(Tolerances),
}

impl Inverse {
    /// The ANFIS `model` when given, else the exact inverse to the tolerances of `p`.
    pub fn of(p: &ControllerParams, model: Option<Anfis>) -> Inverse {
        match model {
            Some(m) => Inverse::Anfis(Box::new(m)),
            None => Inverse::Exact(Tolerances {
                current: p.root_tol_current,
                force: p.root_tol_force,
            }),
        }
    }

    /// The current for `demand` at the situation's stroke and velocity (Sect. 4.2); `None` asks
    /// for no current (the caller keeps the bound's).
    pub fn current(&self, s: &Situation, demand: f64) -> f64 {
        match self {
            // Sect. 3: the inverse's inputs are (x, ẋ, F, I(k−1)).
            Inverse::Anfis(anfis) => {
                let mut inputs = [s.stroke, s.stroke_velocity, demand, s.previous_current];
                if s.params.saturation_aware {
                    for (u, r) in inputs.iter_mut().zip(anfis.scaling().ranges()) {
                        *u = u.clamp(r.min, r.max);
                    }
                }
                anfis.eval(&inputs)
            }
            Inverse::Exact(tol) => exact_current(
                s.damper,
                s.stroke,
                s.stroke_velocity,
                demand,
                s.previous_current,
                *tol,
            ),
        }
    }

    pub fn is_exact(&self) -> bool {
        matches!(self, Inverse::Exact(_))
    }
}

/// With `saturation_aware`, the current of the bound a clipped demand sits on: `I_max` for the
/// force reached at `I_max`, 0 A for the one at 0 A (the previous current where the two coincide,
/// at zero stroke velocity); `None` when the command is feasible.
pub(crate) fn bound_current(s: &Situation, command: f64, demand: f64) -> Option<f64> {
    if !s.params.saturation_aware || command == demand {
        return None;
    }
    let i_max = s.params.i_max;
    let (f_off, f_on) = (s.force_at(0.0), s.force_at(i_max));
    Some(if f_off == f_on {
        s.previous_current
    } else if (demand - f_on).abs() <= (demand - f_off).abs() {
        i_max
    } else {
        0.0
    })
}

/// The ADRC demand through an inverse.
#[derive(Clone, Debug)]
pub(crate) struct AdrcLaw {
    inverse: Inverse,
}

pub(crate) fn build(
    p: &ControllerParams,
    model: Option<Anfis>,
) -> Result<Box<dyn Law>, ControllerError> {
    if p.strategy.uses_anfis() && model.is_none() {
        return Err(ControllerError::MissingInverse {
            strategy: p.strategy,
        });
    }
    let model = if p.strategy.uses_anfis() { model } else { None };
    Ok(Box::new(AdrcLaw {
        inverse: Inverse::of(p, model),
    }))
}

impl Law for AdrcLaw {
    fn damper_model(&self) -> bool {
        self.inverse.is_exact()
    }

    fn decide(&mut self, s: &Situation, _: &mut Memory) -> Decision {
        let current = bound_current(s, s.command, s.demand)
            .unwrap_or_else(|| self.inverse.current(s, s.demand));
        Decision {
            current,
            demand: s.demand,
            fallback: None,
        }
    }
}
