//! The Eq. 1 plant in state space (Eq. 2) and its exact step: the damper force held, the road
//! displacement linear over the step.

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

use crate::expm::Expm;
use crate::params::{ParamError, PlantParams};

type Mat6 = SMatrix<f64, 6, 6>;
type Vec6 = SVector<f64, 6>;
/// `[A B 0; 0 0 I; 0 0 0]` for the inputs `U = [z_0, ż_0, F]`.
type Aug = SMatrix<f64, 12, 12>;

/// State `X = [z_b, z_s, z_c, ż_b, ż_s, ż_c]` (m, m/s) with what the accelerations between steps
/// need: the road at the present time and its slope over the last step, the force held over it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantState {
    pub x: [f64; 6],
    pub z0: f64,
    pub z0_dot: f64,
    pub force: f64,
}

impl PlantState {
    /// The first value that is not finite, by name. The plant is linear, so every finite state
    /// is one some road and force history reaches: finiteness is the whole bound.
    pub fn check(&self) -> Result<(), String> {
        const X: [&str; 6] = ["z_b", "z_s", "z_c", "dz_b", "dz_s", "dz_c"];
        let named = X.iter().zip(self.x).chain([
            (&"z0", self.z0),
            (&"z0_dot", self.z0_dot),
            (&"force", self.force),
        ]);
        match named.into_iter().find(|(_, v)| !v.is_finite()) {
            Some((name, v)) => Err(format!("state {name} = {v} is not finite")),
            None => Ok(()),
        }
    }

    pub const REST: PlantState = PlantState {
        x: [0.0; 6],
        z0: 0.0,
        z0_dot: 0.0,
        force: 0.0,
    };
}

/// The discrete map over one step of length `h`.
#[derive(Clone, Copy, Debug)]
struct StepMap {
    h: f64,
    phi: Mat6,
    g_start: Vec6,
    g_end: Vec6,
    g_force: Vec6,
}

#[derive(Clone, Debug)]
pub struct Plant {
    params: PlantParams,
    a: Mat6,
    b: SMatrix<f64, 6, 3>,
    map: Option<StepMap>,
    state: PlantState,
}

impl Plant {
    pub fn new(params: PlantParams) -> Result<Self, ParamError> {
        params.validate()?;
        let (a, b) = continuous_matrices(&params);
        Ok(Plant {
            params,
            a,
            b,
            map: None,
            state: PlantState::REST,
        })
    }

    pub fn params(&self) -> &PlantParams {
        &self.params
    }

    pub fn state(&self) -> &PlantState {
        &self.state
    }

    pub fn set_state(&mut self, state: PlantState) {
        self.state = state;
    }

    /// Advance by `h` with the damper force `force` (N) held and the road going linearly from
    /// `z0_start` to `z0_end` (m). The step map is recomputed only when `h` changes.
    pub fn step(&mut self, force: f64, z0_start: f64, z0_end: f64, h: f64) {
        let map = match self.map {
            Some(m) if m.h == h => m,
            _ => {
                let m = discretise(&self.a, &self.b, h);
                self.map = Some(m);
                m
            }
        };
        let x = Vec6::from(self.state.x);
        let next = map.phi * x + map.g_start * z0_start + map.g_end * z0_end + map.g_force * force;
        self.state = PlantState {
            x: next.into(),
            z0: z0_end,
            z0_dot: (z0_end - z0_start) / h,
            force,
        };
    }

    /// Damper stroke `x = z_s - z_c` (m), positive in extension.
    pub fn stroke(&self) -> f64 {
        self.state.x[1] - self.state.x[2]
    }

    pub fn stroke_velocity(&self) -> f64 {
        self.state.x[4] - self.state.x[5]
    }

    /// The state's part `A X` of `z̈_b`, `z̈_s`, `z̈_c` (m/s²) of Eq. 1 (the road and the force add
    /// `B U`; the driver's has no such term).
    pub fn state_accelerations(&self) -> [f64; 3] {
        let acc = self.a * Vec6::from(self.state.x);
        [acc[3], acc[4], acc[5]]
    }

    /// `z̈_b`, `z̈_s`, `z̈_c` (m/s²) of Eq. 1 at the present state with the road and the force of the
    /// last step: they depend on the state only, not on the present inputs.
    pub fn accelerations(&self) -> [f64; 3] {
        let s = &self.state;
        let acc =
            self.a * Vec6::from(s.x) + self.b * SVector::<f64, 3>::new(s.z0, s.z0_dot, s.force);
        [acc[3], acc[4], acc[5]]
    }
}

/// Eq. 2: `Ẋ = A X + B U`, `U = [z_0, ż_0, F]`, from Eq. 1 `M q̈ + C q̇ + K q = E u`.
pub fn continuous_matrices(p: &PlantParams) -> (Mat6, SMatrix<f64, 6, 3>) {
    let m = [p.m_b, p.m_s, p.m_c];
    let k = [
        [p.k_b, -p.k_b, 0.0],
        [-p.k_b, p.k_b + p.k_s, -p.k_s],
        [0.0, -p.k_s, p.k_s + p.k_c],
    ];
    let c = [
        [p.c_b, -p.c_b, 0.0],
        [-p.c_b, p.c_b, 0.0],
        [0.0, 0.0, p.c_c],
    ];
    // Columns z_0 (through k_c), ż_0 (through c_c), F (-F on the seat, +F on the cab).
    let e = [[0.0, 0.0, 0.0], [0.0, 0.0, -1.0], [p.k_c, p.c_c, 1.0]];
    let mut a = Mat6::zeros();
    let mut b = SMatrix::<f64, 6, 3>::zeros();
    for i in 0..3 {
        a[(i, i + 3)] = 1.0;
        for j in 0..3 {
            a[(i + 3, j)] = -k[i][j] / m[i];
            a[(i + 3, j + 3)] = -c[i][j] / m[i];
            b[(i + 3, j)] = e[i][j] / m[i];
        }
    }
    (a, b)
}

/// Exact integration of Eq. 2 for `U(τ) = U_0 + W τ` over `[0, h]`: `exp([A B 0; 0 0 I; 0 0 0] h)`
/// holds `Φ = e^{Ah}`, `Γ0 = ∫ e^{A(h-τ)} B dτ` and `Γ1 = ∫ e^{A(h-τ)} B τ dτ`; the road slope
/// `s = (z0_end - z0_start)/h` enters as `U_0 = [z0_start, s, F]`, `W = [s, 0, 0]`.
fn discretise(a: &Mat6, b: &SMatrix<f64, 6, 3>, h: f64) -> StepMap {
    let mut aug = Aug::zeros();
    aug.fixed_view_mut::<6, 6>(0, 0).copy_from(a);
    aug.fixed_view_mut::<6, 3>(0, 6).copy_from(b);
    aug.fixed_view_mut::<3, 3>(6, 9)
        .copy_from(&SMatrix::<f64, 3, 3>::identity());
    let e = (aug * h).expm();
    let phi: Mat6 = e.fixed_view::<6, 6>(0, 0).into();
    let gamma0: SMatrix<f64, 6, 3> = e.fixed_view::<6, 3>(0, 6).into();
    let gamma1: SMatrix<f64, 6, 3> = e.fixed_view::<6, 3>(0, 9).into();
    let g_slope: Vec6 = (gamma0.column(1) + gamma1.column(0)) / h;
    StepMap {
        h,
        phi,
        g_start: gamma0.column(0) - g_slope,
        g_end: g_slope,
        g_force: gamma0.column(2).into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The step of a plant at rest with a constant road offset and no force reaches the static
    /// equilibrium (every body at the road's height) and stays there.
    #[test]
    fn settles_on_a_constant_road() {
        let mut p = Plant::new(PlantParams::PAPER).unwrap();
        for _ in 0..20_000 {
            p.step(0.0, 0.01, 0.01, 1e-3);
        }
        for (i, z) in p.state().x[..3].iter().enumerate() {
            assert!((z - 0.01).abs() < 1e-9, "body {i} at {z}");
        }
        for a in p.accelerations() {
            assert!(a.abs() < 1e-6, "{a}");
        }
    }

    /// A held force over many small steps matches one long step (the map is exact, so it composes).
    #[test]
    fn steps_compose() {
        let mut fine = Plant::new(PlantParams::PAPER).unwrap();
        let mut coarse = fine.clone();
        for k in 0..10 {
            let (z0, z1) = (0.002 * k as f64, 0.002 * (k + 1) as f64);
            fine.step(50.0, z0, z1, 1e-3);
        }
        coarse.step(50.0, 0.0, 0.02, 1e-2);
        for (f, c) in fine.state().x.iter().zip(coarse.state().x) {
            assert!((f - c).abs() <= 1e-12 * c.abs().max(1e-3), "{f} vs {c}");
        }
    }
}
