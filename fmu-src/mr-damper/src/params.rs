//! Model parameters (Table 1) and their validation.
//!
//! All parameters are in the units of the paper's Table 1, which is millimetre based
//! (docs/units-and-signs.md): Eq. 4 evaluated with `x` in mm and `ẋ` in mm/s gives the force in N.

use serde::{Deserialize, Serialize};
use std::ops::Add;
use thiserror::Error;

use crate::check::RangeError;

/// A quadratic polynomial in the coil current, `a2·I² + a1·I + a0` (Table 1's form for
/// `c0`, `c1` and `α`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Quadratic {
    /// Coefficient of `I²`.
    pub a2: f64,
    /// Coefficient of `I`.
    pub a1: f64,
    /// Constant term.
    pub a0: f64,
}

impl Quadratic {
    /// The polynomial `a2·I² + a1·I + a0`.
    pub const fn new(a2: f64, a1: f64, a0: f64) -> Self {
        Self { a2, a1, a0 }
    }

    /// Value at current `i` (Horner form).
    #[inline]
    pub fn eval(&self, i: f64) -> f64 {
        (self.a2 * i + self.a1) * i + self.a0
    }

    /// `(min, max)` of the polynomial over `[lo, hi]` (the bounds may come in either order).
    /// Exact for any quadratic: the end points and, if it lies inside, the vertex.
    pub fn range_on(&self, lo: f64, hi: f64) -> (f64, f64) {
        (self.min_on(lo, hi).1, self.max_on(lo, hi).1)
    }

    /// `(I, value)` where the polynomial is smallest on `[lo, hi]`.
    pub fn min_on(&self, lo: f64, hi: f64) -> (f64, f64) {
        self.candidates(lo, hi)
            .into_iter()
            .flatten()
            .map(|i| (i, self.eval(i)))
            .fold((f64::NAN, f64::INFINITY), |best, c| {
                if c.1 < best.1 { c } else { best }
            })
    }

    /// `(I, value)` where the polynomial is largest on `[lo, hi]`.
    pub fn max_on(&self, lo: f64, hi: f64) -> (f64, f64) {
        self.candidates(lo, hi)
            .into_iter()
            .flatten()
            .map(|i| (i, self.eval(i)))
            .fold((f64::NAN, f64::NEG_INFINITY), |best, c| {
                if c.1 > best.1 { c } else { best }
            })
    }

    /// The points where an extremum on `[lo, hi]` can lie: both ends and the vertex.
    fn candidates(&self, lo: f64, hi: f64) -> [Option<f64>; 3] {
        let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        let vertex = if self.a2 != 0.0 {
            let v = -self.a1 / (2.0 * self.a2);
            (v > lo && v < hi).then_some(v)
        } else {
            None
        };
        [Some(lo), Some(hi), vertex]
    }
}

impl Add for Quadratic {
    type Output = Quadratic;
    fn add(self, o: Quadratic) -> Quadratic {
        Quadratic::new(self.a2 + o.a2, self.a1 + o.a1, self.a0 + o.a0)
    }
}

/// Parameters of the improved (Spencer-type) Bouc–Wen damper, Eq. 4, in Table 1 units.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DamperParams {
    /// Viscous coefficient `c0(I)` [N·s/mm] (damper in parallel with the Bouc–Wen element).
    pub c0: Quadratic,
    /// Viscous coefficient `c1(I)` [N·s/mm] (the series damper whose rate `ẏ` gives the force).
    pub c1: Quadratic,
    /// Hysteresis scale `α(I)` [N/mm].
    pub alpha: Quadratic,
    /// Bouc–Wen `β` [mm^-n].
    pub beta: f64,
    /// Bouc–Wen `γ` [mm^-n].
    pub gamma: f64,
    /// Bouc–Wen `A` \[1\].
    pub a: f64,
    /// Bouc–Wen exponent `n` \[1\], ≥ 1.
    pub n: f64,
    /// Stiffness `k0` [N/mm] (in parallel with the Bouc–Wen element).
    pub k0: f64,
    /// Stiffness `k1` [N/mm] (accumulator).
    pub k1: f64,
    /// Offset `x0` of the accumulator spring \[mm\].
    pub x0: f64,
    /// Upper bound of the coil current \[A\]; the command is clamped to `[0, i_max]`.
    pub i_max: f64,
    /// Time constant of the first-order coil/field lag \[s\]; 0 = none (the paper).
    pub tau: f64,
}

impl DamperParams {
    /// Edge of the invariant set of Eq. 4's third line: from `|z| ≤` it `z` never leaves,
    /// `(A/(γ+β))^(1/n)` \[mm\] (finite for parameters that [`DamperParams::validate`] accepts).
    pub fn z_bound(&self) -> f64 {
        (self.a / (self.gamma + self.beta)).powf(1.0 / self.n)
    }

    /// Table 1 of the paper, with the `+` in `c0` (docs/units-and-signs.md), `I_max = 3 A` and no
    /// coil lag.
    pub const PAPER: DamperParams = DamperParams {
        c0: Quadratic::new(0.0206, 0.941, 0.1093),
        c1: Quadratic::new(0.0145, 0.362, 0.052),
        alpha: Quadratic::new(-29.64, 87.63, 9.32),
        beta: 0.006,
        gamma: 2.92,
        a: 51.432,
        n: 1.0,
        k0: 1.005,
        k1: 1.26,
        x0: 0.0,
        i_max: 3.0,
        tau: 0.0,
    };

    /// Checks that the parameters describe a well-posed, passive damper:
    ///
    /// * every field finite;
    /// * `i_max > 0`, `tau ≥ 0`, `n ≥ 1`;
    /// * `A > 0`, `γ ≥ 0`, `γ + β > 0`: then `|z|ⁿ ≤ A/(γ+β)` is invariant and the factor
    ///   `A − (γ·sgn(u z) + β)|z|ⁿ` in `ż = u·[…]` is non-negative on it (see the crate docs),
    ///   so the hysteretic variable stays bounded and the element is dissipative;
    /// * `k0 > 0` (without it `y` has no equilibrium and the quasi-static force does not
    ///   exist), `k1 ≥ 0`;
    /// * on `[0, i_max]`: `c0(I) ≥ 0`, `c1(I) ≥ 0`, `α(I) ≥ 0` and `c0(I) + c1(I) > 0`
    ///   (the `ẏ` equation divides by it). A violation names the current where it happens.
    pub fn validate(&self) -> Result<(), ParamError> {
        ParamError::finite(&self.fields())?;
        ParamError::require(self.i_max > 0.0, "i_max", self.i_max, "> 0 A")?;
        ParamError::require(self.tau >= 0.0, "tau", self.tau, ">= 0 s")?;
        ParamError::require(self.n >= 1.0, "n", self.n, ">= 1")?;
        ParamError::require(self.a > 0.0, "a", self.a, "> 0")?;
        ParamError::require(self.gamma >= 0.0, "gamma", self.gamma, ">= 0 mm^-n")?;
        ParamError::require(self.k0 > 0.0, "k0", self.k0, "> 0 N/mm")?;
        ParamError::require(self.k1 >= 0.0, "k1", self.k1, ">= 0 N/mm")?;
        if self.gamma + self.beta <= 0.0 {
            return Err(ParamError::UnboundedHysteresis {
                beta: self.beta,
                gamma: self.gamma,
            });
        }
        for (name, q) in [("c0", self.c0), ("c1", self.c1), ("alpha", self.alpha)] {
            let (current, value) = q.min_on(0.0, self.i_max);
            if value < 0.0 {
                return Err(ParamError::NegativeCoefficient {
                    coefficient: name,
                    current,
                    value,
                });
            }
        }
        let (current, value) = (self.c0 + self.c1).min_on(0.0, self.i_max);
        if value <= 0.0 {
            return Err(ParamError::NoDamping { current, value });
        }
        Ok(())
    }

    /// Every scalar with the name an error reports for it.
    fn fields(&self) -> [(&'static str, f64); 18] {
        [
            ("c0.a2", self.c0.a2),
            ("c0.a1", self.c0.a1),
            ("c0.a0", self.c0.a0),
            ("c1.a2", self.c1.a2),
            ("c1.a1", self.c1.a1),
            ("c1.a0", self.c1.a0),
            ("alpha.a2", self.alpha.a2),
            ("alpha.a1", self.alpha.a1),
            ("alpha.a0", self.alpha.a0),
            ("beta", self.beta),
            ("gamma", self.gamma),
            ("a", self.a),
            ("n", self.n),
            ("k0", self.k0),
            ("k1", self.k1),
            ("x0", self.x0),
            ("i_max", self.i_max),
            ("tau", self.tau),
        ]
    }

    /// Clamps a commanded current to `[0, i_max]` (a NaN stays NaN).
    #[inline]
    pub fn clamp_current(&self, i: f64) -> f64 {
        i.clamp(0.0, self.i_max)
    }
}

impl Default for DamperParams {
    fn default() -> Self {
        Self::PAPER
    }
}

/// Why a parameter set or solver setting was refused. Field names are those of
/// [`DamperParams`] / [`crate::SolverSettings`] (`"c0.a1"` is `c0`'s coefficient of `I`).
#[derive(Clone, Debug, PartialEq, Error)]
pub enum ParamError {
    /// A field is NaN or infinite.
    #[error("parameter {field} = {value} is not finite")]
    NonFinite { field: &'static str, value: f64 },
    /// A field is outside its admissible range.
    #[error("parameter {field} = {value} is out of range (must be {requirement})")]
    OutOfRange {
        field: &'static str,
        value: f64,
        requirement: &'static str,
    },
    /// `γ + β ≤ 0`: the hysteretic variable `z` has no bound.
    #[error(
        "parameters beta = {beta} and gamma = {gamma}: beta + gamma must be > 0, else the hysteretic variable z is unbounded"
    )]
    UnboundedHysteresis { beta: f64, gamma: f64 },
    /// `c0`, `c1` or `α` is negative somewhere on `[0, i_max]`.
    #[error(
        "parameter {coefficient}(I) = {value} < 0 at I = {current} A (must be >= 0 on [0, i_max])"
    )]
    NegativeCoefficient {
        coefficient: &'static str,
        current: f64,
        value: f64,
    },
    /// `c0 + c1 ≤ 0` somewhere on `[0, i_max]`.
    #[error(
        "c0(I) + c1(I) = {value} N*s/mm <= 0 at I = {current} A (must be > 0 on [0, i_max]: the y equation divides by it)"
    )]
    NoDamping { current: f64, value: f64 },
}

impl RangeError for ParamError {
    fn non_finite(field: &'static str, value: f64) -> Self {
        ParamError::NonFinite { field, value }
    }
    fn out_of_range(field: &'static str, value: f64, requirement: &'static str) -> Self {
        ParamError::OutOfRange {
            field,
            value,
            requirement,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quadratic_range_covers_vertex_and_ends() {
        let q = Quadratic::new(-29.64, 87.63, 9.32);
        let vertex = 87.63 / (2.0 * 29.64);
        let (lo, hi) = q.range_on(0.0, 3.0);
        assert_eq!(hi, q.eval(vertex));
        assert_eq!(lo, q.eval(3.0).min(q.eval(0.0)));
        assert_eq!(q.range_on(3.0, 0.0), (lo, hi));
        // Vertex outside the interval: only the ends count.
        assert_eq!(q.range_on(0.0, 1.0), (q.eval(0.0), q.eval(1.0)));
        // Convex and linear cases.
        let convex = Quadratic::new(1.0, -2.0, 0.0);
        assert_eq!(convex.min_on(-1.0, 4.0), (1.0, -1.0));
        assert_eq!(convex.max_on(-1.0, 4.0), (4.0, 8.0));
        let linear = Quadratic::new(0.0, -1.0, 2.0);
        assert_eq!(linear.range_on(0.0, 2.0), (0.0, 2.0));
        // A brute-force scan never leaves the range.
        for k in 0..=3000 {
            let i = f64::from(k) * 1e-3;
            assert!(q.eval(i) >= lo && q.eval(i) <= hi);
        }
    }

    #[test]
    fn paper_parameters_are_valid() {
        assert_eq!(DamperParams::PAPER.validate(), Ok(()));
        assert_eq!(DamperParams::default(), DamperParams::PAPER);
    }
}
