//! Clipped-optimal LQR (Dyke et al. 1996) on the linearised seat–driver plant (Eq. 1 without
//! the cab, whose motion enters as a disturbance through the stroke).
//!
//! State `s = (z_b − z_s, x, ż_b, ż_s)`, input the damper force `F` (acting `−F` on the seat):
//!
//! ```text
//! ė₁ = ż_b − ż_s,   ẋ = ż_s − ż_c,
//! m_b z̈_b = −k_b e₁ − c_b (ż_b − ż_s),
//! m_s z̈_s = k_b e₁ + c_b (ż_b − ż_s) − k_s x − F,
//! ```
//!
//! cost `∫ z̈_b² + q_x x² + r F² dt`, gains `F = −K s` from the continuous algebraic Riccati
//! equation, solved once at construction by the matrix-sign-function method. The driver's
//! states are not measured: `(e₁, ż_b)` come from the driver sub-model driven by the estimated
//! seat velocity, integrated exactly (a stable open-loop observer: its error decays with
//! `c_b/(2 m_b)`, 3.5 s⁻¹ for Table 3).

use anfis::Anfis;
use nalgebra::{Matrix2, Matrix3, SMatrix, Vector2, Vector4};
use seat_cab::PlantParams;

use crate::error::ControllerError;
use crate::law::{Decision, Law, Memory, Situation};
use crate::laws::on_off::clipped_optimal;
use crate::params::{ControllerParams, LqrParams};
use seat_cab::Expm;

type M4 = SMatrix<f64, 4, 4>;
type M8 = SMatrix<f64, 8, 8>;

/// The LQR gains and the driver observer's discretisation for one step size.
#[derive(Clone, Debug)]
pub(crate) struct Lqr {
    k: Vector4<f64>,
    /// Driver sub-model `(e₁, ż_b)' = A_d (e₁, ż_b) + b_d ż_s`.
    a_d: Matrix2<f64>,
    b_d: Vector2<f64>,
    h: f64,
    phi: Matrix2<f64>,
    gamma: Vector2<f64>,
}

/// Why the Riccati solve failed (the parameters admit no stabilising gain).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RiccatiError;

pub(crate) fn build(
    p: &ControllerParams,
    _: Option<Anfis>,
) -> Result<Box<dyn Law>, ControllerError> {
    let lqr = Lqr::new(&p.lqr, &p.plant).map_err(|_| ControllerError::Riccati)?;
    Ok(Box::new(lqr))
}

impl Law for Lqr {
    /// The driver estimate `(e₁, ż_b)`.
    fn memory_len(&self) -> usize {
        2
    }

    fn decide(&mut self, s: &Situation, memory: &mut Memory) -> Decision {
        let zs_dot = s.seat[1];
        let d = memory.values_mut();
        let mut driver = [d[0], d[1]];
        match s.elapsed {
            None => driver = [0.0, zs_dot],
            Some(h) => self.advance_driver(&mut driver, h, zs_dot),
        }
        d.copy_from_slice(&driver);
        let desired = self.force(&driver, s.stroke, zs_dot);
        let present = s.force_at(s.previous_current);
        s.on_off(clipped_optimal(desired, present))
    }
}

impl Lqr {
    /// Gains for the weights `w` on the plant model `p` (its driver and seat constants).
    pub fn new(w: &LqrParams, p: &PlantParams) -> Result<Self, RiccatiError> {
        let (a, b) = plant(p);
        let c = a.row(2).transpose(); // z̈_b = C s
        let mut q = c * c.transpose();
        q[(1, 1)] += w.q_stroke;
        let x = care(&a, &(b * b.transpose() / w.r_force), &q).ok_or(RiccatiError)?;
        let k = x * b / w.r_force;
        let a_d = Matrix2::new(0.0, 1.0, -p.k_b / p.m_b, -p.c_b / p.m_b);
        let b_d = Vector2::new(-1.0, p.c_b / p.m_b);
        Ok(Self {
            k,
            a_d,
            b_d,
            h: f64::NAN,
            phi: Matrix2::zeros(),
            gamma: Vector2::zeros(),
        })
    }

    /// `K` of `F = −K s`.
    #[cfg(test)]
    pub fn gains(&self) -> &Vector4<f64> {
        &self.k
    }

    /// Advances the driver estimate `(e₁, ż_b)` over `h` with the seat velocity held (exact).
    pub fn advance_driver(&mut self, driver: &mut [f64; 2], h: f64, seat_velocity: f64) {
        if h.to_bits() != self.h.to_bits() {
            let mut aug = Matrix3::zeros();
            aug.fixed_view_mut::<2, 2>(0, 0).copy_from(&(self.a_d * h));
            aug.fixed_view_mut::<2, 1>(0, 2).copy_from(&(self.b_d * h));
            let e = aug.expm();
            self.phi = e.fixed_view::<2, 2>(0, 0).into_owned();
            self.gamma = e.fixed_view::<2, 1>(0, 2).into_owned();
            self.h = h;
        }
        *driver = (self.phi * Vector2::from(*driver) + self.gamma * seat_velocity).into();
    }

    /// The optimal force `−K s` \[N\] for driver estimate `(e₁, ż_b)`, stroke `x` and seat
    /// velocity `ż_s`.
    pub fn force(&self, driver: &[f64; 2], stroke: f64, seat_velocity: f64) -> f64 {
        -self
            .k
            .dot(&Vector4::new(driver[0], stroke, driver[1], seat_velocity))
    }
}

/// `(A, B)` of the module docs.
fn plant(p: &PlantParams) -> (M4, Vector4<f64>) {
    let (kb, cb, mb, m_s) = (p.k_b, p.c_b, p.m_b, p.m_s);
    #[rustfmt::skip]
    let a = M4::new(
        0.0, 0.0, 1.0, -1.0,
        0.0, 0.0, 0.0, 1.0,
        -kb / mb, 0.0, -cb / mb, cb / mb,
        kb / m_s, -p.k_s / m_s, cb / m_s, -cb / m_s,
    );
    (a, Vector4::new(0.0, 0.0, 0.0, -1.0 / m_s))
}

/// The stabilising solution of `AᵀX + XA − XGX + Q = 0` (`G = B R⁻¹ Bᵀ`), or `None`.
///
/// The stable invariant subspace of `H = [[A, −G], [−Q, −Aᵀ]]` is spanned by `[I; X]`, and
/// `W = sign(H)` maps it to its negative: `(W + I)[I; X] = 0`, solved for `X` by least
/// squares. `sign(H)` by Newton's iteration with determinant scaling (Byers 1987).
fn care(a: &M4, g: &M4, q: &M4) -> Option<M4> {
    let mut h = M8::zeros();
    h.fixed_view_mut::<4, 4>(0, 0).copy_from(a);
    h.fixed_view_mut::<4, 4>(0, 4).copy_from(&-g);
    h.fixed_view_mut::<4, 4>(4, 0).copy_from(&-q);
    h.fixed_view_mut::<4, 4>(4, 4).copy_from(&-a.transpose());
    let mut w = h;
    for _ in 0..100 {
        let inv = w.try_inverse()?;
        let scale = w.determinant().abs().powf(-1.0 / 8.0);
        let next = (w * scale + inv / scale) * 0.5;
        let change = (next - w).norm();
        w = next;
        if !change.is_finite() {
            return None;
        }
        if change <= 1e-13 * w.norm() {
            break;
        }
    }
    let eye = M4::identity();
    let mut lhs = SMatrix::<f64, 8, 4>::zeros();
    lhs.fixed_view_mut::<4, 4>(0, 0)
        .copy_from(&w.fixed_view::<4, 4>(0, 4));
    lhs.fixed_view_mut::<4, 4>(4, 0)
        .copy_from(&(w.fixed_view::<4, 4>(4, 4) + eye));
    let mut rhs = SMatrix::<f64, 8, 4>::zeros();
    rhs.fixed_view_mut::<4, 4>(0, 0)
        .copy_from(&-(w.fixed_view::<4, 4>(0, 0) + eye));
    rhs.fixed_view_mut::<4, 4>(4, 0)
        .copy_from(&-w.fixed_view::<4, 4>(4, 0));
    let x = (lhs.transpose() * lhs).try_inverse()? * lhs.transpose() * rhs;
    let x = (x + x.transpose()) * 0.5;
    x.iter().all(|v| v.is_finite()).then_some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn riccati_solution_satisfies_the_equation_and_stabilises() {
        let (w, p) = (LqrParams::PAPER, PlantParams::PAPER);
        let lqr = Lqr::new(&w, &p).unwrap();
        let (a, b) = plant(&p);
        let c = a.row(2).transpose();
        let mut q = c * c.transpose();
        q[(1, 1)] += w.q_stroke;
        let g = b * b.transpose() / w.r_force;
        let x = care(&a, &g, &q).unwrap();
        let residual = a.transpose() * x + x * a - x * g * x + q;
        let scale = (a.transpose() * x).norm() + q.norm();
        assert!(
            residual.norm() <= 1e-8 * scale,
            "{}",
            residual.norm() / scale
        );
        let slowest = |m: &M4| {
            m.complex_eigenvalues()
                .iter()
                .map(|e| e.re)
                .fold(f64::MIN, f64::max)
        };
        // Seat and driver moving nearly together on k_s: a lightly damped open-loop mode,
        // which the optimal force damps far better.
        let (open, closed) = (slowest(&a), slowest(&(a - b * lqr.gains().transpose())));
        eprintln!("slowest decay rate: open loop {open}, LQR {closed}");
        assert!(open < 0.0 && closed < 10.0 * open, "{open} vs {closed}");
    }

    #[test]
    fn scalar_case_matches_the_closed_form() {
        // ẋ = a x + u, cost q x² + r u²: X = r (a + √(a² + q/r)).
        let (a0, q0, r0) = (0.7, 3.0, 0.5);
        let mut a = M4::identity() * -1.0;
        a[(0, 0)] = a0;
        let mut g = M4::zeros();
        g[(0, 0)] = 1.0 / r0;
        let mut q = M4::identity();
        q[(0, 0)] = q0;
        let x = care(&a, &g, &q).unwrap();
        let exact = r0 * (a0 + (a0 * a0 + q0 / r0).sqrt());
        assert!(
            (x[(0, 0)] - exact).abs() <= 1e-10 * exact,
            "{} vs {exact}",
            x[(0, 0)]
        );
    }

    #[test]
    fn driver_observer_is_the_exact_solution() {
        let mut lqr = Lqr::new(&LqrParams::PAPER, &PlantParams::PAPER).unwrap();
        // Seat at constant velocity from rest: compare with a fine RK4 of the sub-model.
        let (v, h) = (0.05, 2e-3);
        let mut d = [0.0, 0.0];
        for _ in 0..200 {
            lqr.advance_driver(&mut d, h, v);
        }
        let mut r = Vector2::new(0.0, 0.0);
        let f = |s: Vector2<f64>| lqr.a_d * s + lqr.b_d * v;
        let dt = 1e-5;
        for _ in 0..40_000 {
            let k1 = f(r);
            let k2 = f(r + k1 * (dt / 2.0));
            let k3 = f(r + k2 * (dt / 2.0));
            let k4 = f(r + k3 * dt);
            r += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
        }
        assert!(
            (d[0] - r[0]).abs() < 1e-10 && (d[1] - r[1]).abs() < 1e-9,
            "{d:?} vs {r}"
        );
    }
}
