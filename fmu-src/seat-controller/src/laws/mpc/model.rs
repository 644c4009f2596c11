//! The 3-DOF plant of Eq. 1 (Table 3 constants, the controller's `m_b … c_c`) in the coordinates
//! the MPC predicts in: `s = (z_b − z_s, x, z_c − z_0, ż_b, ż_s, ż_c)` — driver over seat, stroke,
//! cab over road \[m\], absolute velocities \[m/s\]. Only relative positions carry forces, so the
//! road enters through its velocity `ż_0` alone: `ṡ = A s + b F + e ż_0`, with `ż_0` white for an
//! ISO 8608 road of waviness 2 (predicted zero, a process noise for the Kalman filter).

use nalgebra::{SMatrix, SVector};

use seat_cab::Expm;
use seat_cab::PlantParams;

pub(crate) type M6 = SMatrix<f64, 6, 6>;
pub(crate) type V6 = SVector<f64, 6>;

/// `ṡ = A s + b F + e ż_0` (Eq. 1 in relative positions).
#[derive(Clone, Debug)]
pub(crate) struct PlantModel {
    pub a: M6,
    /// Column of the damper force `F` (acting `−F` on the seat, `+F` on the cab).
    pub b: V6,
    /// Column of the road velocity `ż_0`.
    pub e: V6,
}

/// Indices of `s`.
pub(crate) const STROKE: usize = 1;
pub(crate) const DRIVER_VELOCITY: usize = 3;
pub(crate) const SEAT_VELOCITY: usize = 4;
pub(crate) const CAB_VELOCITY: usize = 5;

impl PlantModel {
    /// From the absolute-coordinate matrices of `seat_cab` (Eq. 2) by `s = T X − (0, 0, z_0, 0, 0, 0)`.
    pub fn new(p: &PlantParams) -> Self {
        let (a_abs, b_abs) = seat_cab::continuous_matrices(p);
        let mut t = M6::identity();
        t[(0, 1)] = -1.0;
        t[(1, 2)] = -1.0;
        let mut t_inv = M6::identity();
        t_inv[(0, 1)] = 1.0;
        t_inv[(0, 2)] = 1.0;
        t_inv[(1, 2)] = 1.0;
        let mut e: V6 = t * b_abs.column(1);
        e[2] -= 1.0; // d(z_c − z_0)/dt = ż_c − ż_0
        PlantModel {
            a: t * a_abs * t_inv,
            b: t * b_abs.column(2),
            e,
        }
    }

    /// Row `k` of `A` and entry `k` of `b`: an acceleration (`k` = 3 driver, 4 seat, 5 cab) is
    /// `row · s + b_k F` (the road velocity's share aside).
    pub fn acceleration(&self, k: usize) -> (SMatrix<f64, 1, 6>, f64) {
        (self.a.row(k).into_owned(), self.b[k])
    }

    /// The map over `h` with `F` held and `ż_0 = 0`: `s⁺ = Φ s + Γ F` (exact).
    pub fn discrete(&self, h: f64) -> (M6, V6) {
        let mut aug = SMatrix::<f64, 7, 7>::zeros();
        aug.fixed_view_mut::<6, 6>(0, 0).copy_from(&(self.a * h));
        aug.fixed_view_mut::<6, 1>(0, 6).copy_from(&(self.b * h));
        let m = aug.expm();
        (
            m.fixed_view::<6, 6>(0, 0).into_owned(),
            m.fixed_view::<6, 1>(0, 6).into_owned(),
        )
    }

    /// The map over `h` with `F` and the road velocity `ż_0` held: `s⁺ = Φ s + Γ F + Γ_e ż_0` (the
    /// plant's road is linear over each step; tests drive the model so).
    #[cfg(test)]
    pub fn discrete_with_road(&self, h: f64) -> (M6, V6, V6) {
        let mut aug = SMatrix::<f64, 8, 8>::zeros();
        aug.fixed_view_mut::<6, 6>(0, 0).copy_from(&(self.a * h));
        aug.fixed_view_mut::<6, 1>(0, 6).copy_from(&(self.b * h));
        aug.fixed_view_mut::<6, 1>(0, 7).copy_from(&(self.e * h));
        let m = aug.expm();
        (
            m.fixed_view::<6, 6>(0, 0).into_owned(),
            m.fixed_view::<6, 1>(0, 6).into_owned(),
            m.fixed_view::<6, 1>(0, 7).into_owned(),
        )
    }

    /// The covariance added over `h` by white road velocity of intensity `w_road` \[m²/s\] and white
    /// force error of intensity `w_force` \[N² s\]: `∫₀ʰ e^{Aτ} G Gᵀ e^{Aᵀτ} dτ` (Van Loan 1978).
    pub fn process_noise(&self, h: f64, w_road: f64, w_force: f64) -> M6 {
        let g = self.e * self.e.transpose() * w_road + self.b * self.b.transpose() * w_force;
        let mut m = SMatrix::<f64, 12, 12>::zeros();
        m.fixed_view_mut::<6, 6>(0, 0).copy_from(&(-self.a * h));
        m.fixed_view_mut::<6, 6>(0, 6).copy_from(&(g * h));
        m.fixed_view_mut::<6, 6>(6, 6)
            .copy_from(&(self.a.transpose() * h));
        let e = m.expm();
        let phi_t = e.fixed_view::<6, 6>(6, 6).into_owned();
        let q = phi_t.transpose() * e.fixed_view::<6, 6>(0, 6);
        (q + q.transpose()) * 0.5
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use seat_cab::{Plant, PlantState};

    /// The relative model driven by the road's slope reproduces the absolute plant of `seat_cab`
    /// (a road linear over each step: its velocity is constant there).
    #[test]
    fn matches_the_absolute_plant() {
        let p = PlantParams::PAPER;
        let model = PlantModel::new(&p);
        let mut plant = Plant::new(p).unwrap();
        plant.set_state(PlantState::REST);
        let h = 1e-3;
        let mut s = V6::zeros();
        let (phi, gf, ge) = model.discrete_with_road(h);
        for k in 0..3000 {
            let t = k as f64 * h;
            let z0 = |t: f64| 0.02 * (7.0 * t).sin() + 0.01 * (23.0 * t).sin();
            let force = 80.0 * (11.0 * t).cos();
            let slope = (z0(t + h) - z0(t)) / h;
            plant.step(force, z0(t), z0(t + h), h);
            s = phi * s + gf * force + ge * slope;
            let x = plant.state().x;
            let want = [x[0] - x[1], x[1] - x[2], x[2] - z0(t + h), x[3], x[4], x[5]];
            for (i, w) in want.iter().enumerate() {
                assert!(
                    (s[i] - w).abs() < 1e-9 * (1.0 + w.abs()),
                    "step {k}, state {i}: {} vs {w}",
                    s[i]
                );
            }
        }
    }

    #[test]
    fn discrete_map_and_noise_compose() {
        let model = PlantModel::new(&PlantParams::PAPER);
        let (phi1, g1) = model.discrete(1e-3);
        let (phi2, g2) = model.discrete(2e-3);
        assert!((phi1 * phi1 - phi2).norm() < 1e-12);
        assert!((phi1 * g1 + g1 - g2).norm() < 1e-12 * g2.norm());
        let (q1, q2) = (
            model.process_noise(1e-3, 1e-4, 2.0),
            model.process_noise(2e-3, 1e-4, 2.0),
        );
        let composed = phi1 * q1 * phi1.transpose() + q1;
        assert!(
            (composed - q2).norm() < 1e-9 * q2.norm(),
            "{}",
            (composed - q2).norm()
        );
        assert!(q1.symmetric_eigenvalues().iter().all(|e| *e > -1e-18));
    }
}
