//! Strategy `mpc`: model predictive control of the damper force on the 3-DOF plant (module
//! `model`), from a Kalman estimate of the plant's state (module `estimator`), the road velocity
//! predicted zero (ISO 8608, waviness 2: white).
//!
//! Every sample: the estimate is advanced over the past step with the force the damper model
//! gave for the last command and updated with the measurements; then the forces `F_0 … F_{N−1}`,
//! each held over an interval `Δ` (`mpc_interval`, `N = mpc_horizon/Δ`), minimise
//!
//! ```text
//! Σ_{j=1..N−1} (z̈_b,j² + q_x x_j²) + s_Nᵀ P s_N + Σ_j (r_F F_j² + r_Δ (F_j − F_{j−1})²)
//! ```
//!
//! (`P` the unconstrained infinite-horizon cost-to-go, a discrete Riccati solution), subject to the
//! semi-active constraint as the damper's quasi-static force band at the predicted stroke and stroke
//! velocity (`mr_damper`'s `force_bounds`; at the present sample the observation layer's). The band
//! depends on the prediction, so the box QP (module `qp`, projected Newton, warm started from the
//! previous plan) is solved twice, the second time with the band of the first solution's
//! trajectory. `F_0` becomes a current by the bound's current when it sits on a bound, else by the
//! inverse of `mpc_inverse` (the exact one of the damper-model copy, or an ANFIS model). A
//! non-finite estimate or a failed QP falls back to `sh_add` on the same estimates for that sample.
//! Horizon one is clipped-optimal LQR on the plant (Giorgetti et al. 2006).

mod estimator;
pub(crate) mod explicit;
mod filter;
mod model;
pub(crate) mod qp;

use anfis::Anfis;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::choice::{Choice, choice};
use crate::error::ControllerError;
use crate::law::{Decision, Fallback, Law, Memory, Situation};
use crate::laws::adrc::Inverse;
use crate::laws::on_off::OnOff;
use crate::params::{ControllerParams, Kind, Paper, Param, real};
use filter::{ESTIMATE_LEN, Filter};
use model::{CAB_VELOCITY, DRIVER_VELOCITY, M6, PlantModel, SEAT_VELOCITY, STROKE, V6};
use qp::{BoxQp, QpFailure, Settings};

choice! {
    /// How the MPC's force becomes a current.
    MpcInverse, "mpc_inverse" {
        /// The exact numerical inverse of the damper-model copy.
        Exact = 0, "exact", "The exact numerical inverse of the damper model";
        /// The hybrid-trained ANFIS inverse.
        Anfis = 1, "anfis", "The ANFIS inverse (hybrid-trained, anfis.json)";
        /// The CSA-trained ANFIS inverse.
        CsaAnfis = 2, "csa_anfis", "The CSA-ANFIS inverse (csa_anfis.json)";
        /// The ICSA-trained ANFIS inverse.
        IcsaAnfis = 3, "icsa_anfis", "The ICSA-ANFIS inverse (icsa_anfis.json)";
    }
}

/// The MPC's settings (rows below).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MpcParams {
    /// Prediction horizon \[s\].
    pub horizon: f64,
    /// Interval over which each predicted force is held \[s\].
    pub interval: f64,
    /// Weight of the stroke `x²` against the driver acceleration² [1/s⁴].
    pub q_stroke: f64,
    /// Weight of the force `F²` [1/kg²].
    pub r_force: f64,
    /// Weight of the force change between intervals `(ΔF)²` [1/kg²].
    pub r_rate: f64,
    /// Kalman filter: intensity of the white road velocity \[m²/s\].
    pub road_intensity: f64,
    /// Kalman filter: intensity of the white error of the damper force \[N² s\].
    pub force_intensity: f64,
    /// Kalman filter: variance of the road velocity \[m²/s²\], whose share of the cab's
    /// acceleration (tyre damping × `ż_0` / cab mass) the model's output leaves out.
    pub road_velocity_variance: f64,
    /// Kalman filter: least variance of an acceleration, a velocity, the stroke (added to the
    /// measurement noise the sensor configuration declares).
    pub r_acceleration: f64,
    pub r_velocity: f64,
    pub r_stroke: f64,
    pub inverse: MpcInverse,
    /// The QP's iteration cap per solve: a solve that reaches it falls back to `sh_add`.
    pub max_iterations: u32,
}

impl MpcParams {
    pub const DEFAULT: MpcParams = MpcParams {
        horizon: 0.3,
        interval: 0.01,
        q_stroke: 1e4,
        r_force: 1e-7,
        r_rate: 1e-7,
        road_intensity: 4e-4,
        force_intensity: 4.0,
        road_velocity_variance: 1e-3,
        r_acceleration: 1e-4,
        r_velocity: 1e-8,
        r_stroke: 1e-10,
        inverse: MpcInverse::Exact,
        max_iterations: 30,
    };
}

/// The estimated plant state `s` of module `model`.
#[cfg(feature = "teacher")]
pub(crate) type State = V6;

/// The longest horizon in intervals (the memory holds the plan).
pub(crate) const MAX_INTERVALS: usize = 100;

/// The MPC's parameters.
pub(crate) const ROWS: &[Param] = &[
    real(
        "mpc_horizon",
        "s",
        Some(1e-3),
        "MPC: prediction horizon (at most 100 intervals)",
        |p| p.mpc.horizon,
        |p, v| p.mpc.horizon = v,
    ),
    real(
        "mpc_interval",
        "s",
        Some(1e-4),
        "MPC: interval over which each predicted force is held",
        |p| p.mpc.interval,
        |p, v| p.mpc.interval = v,
    ),
    real(
        "mpc_q_stroke",
        "1/s4",
        Some(0.0),
        "MPC: weight of the stroke x^2 against the driver acceleration^2",
        |p| p.mpc.q_stroke,
        |p, v| p.mpc.q_stroke = v,
    ),
    real(
        "mpc_r_force",
        "1/kg2",
        Some(1e-15),
        "MPC: weight of the force F^2 against the driver acceleration^2",
        |p| p.mpc.r_force,
        |p, v| p.mpc.r_force = v,
    ),
    real(
        "mpc_r_rate",
        "1/kg2",
        Some(0.0),
        "MPC: weight of the change of force between intervals (dF)^2 against the driver acceleration^2",
        |p| p.mpc.r_rate,
        |p, v| p.mpc.r_rate = v,
    ),
    real(
        "mpc_road_intensity",
        "m2/s",
        Some(1e-12),
        "MPC's Kalman filter: intensity of the white road velocity (ISO 8608 class D at 1 m/s: about 2e-4)",
        |p| p.mpc.road_intensity,
        |p, v| p.mpc.road_intensity = v,
    ),
    real(
        "mpc_force_intensity",
        "N2.s",
        Some(0.0),
        "MPC's Kalman filter: intensity of the white error of the damper force it assumes",
        |p| p.mpc.force_intensity,
        |p, v| p.mpc.force_intensity = v,
    ),
    real(
        "mpc_road_velocity_variance",
        "m2/s2",
        Some(0.0),
        "MPC's Kalman filter: variance of the road velocity, whose share of the cab acceleration (c_c/m_c times it) the model leaves out, used with the cab accelerometer (the road velocity of ISO 8608 class D has about 4e-3 at 1 m/s, 1.6e-2 at 2 m/s; 1e-3 did best on both, being correlated in time)",
        |p| p.mpc.road_velocity_variance,
        |p, v| p.mpc.road_velocity_variance = v,
    ),
    real(
        "mpc_r_acceleration",
        "m2/s4",
        Some(1e-12),
        "MPC's Kalman filter: least variance of a measured acceleration (r_a is added)",
        |p| p.mpc.r_acceleration,
        |p, v| p.mpc.r_acceleration = v,
    ),
    real(
        "mpc_r_velocity",
        "m2/s2",
        Some(1e-16),
        "MPC's Kalman filter: least variance of a measured velocity (r_v is added)",
        |p| p.mpc.r_velocity,
        |p, v| p.mpc.r_velocity = v,
    ),
    real(
        "mpc_r_stroke",
        "m2",
        Some(1e-16),
        "MPC's Kalman filter: least variance of the measured stroke (r_stroke is added with realistic sensors)",
        |p| p.mpc.r_stroke,
        |p, v| p.mpc.r_stroke = v,
    ),
    Param {
        name: "mpc_max_iterations",
        kind: Kind::Integer,
        unit: "",
        min: Some(1.0),
        max: Some(1000.0),
        paper: Paper::AsWritten,
        description: "MPC: iteration cap of each QP solve; a solve that reaches it uses sh_add for that sample (counted in fallback_count)",
        get: |p| f64::from(p.mpc.max_iterations),
        set: |p, v| p.mpc.max_iterations = v as u32,
    },
    Param {
        name: <MpcInverse as Choice>::SETTING,
        kind: Kind::Enumeration {
            type_name: "MpcInverse",
            type_description: "How the MPC's force becomes a current",
            items: <MpcInverse as Choice>::ITEMS,
        },
        unit: "",
        min: None,
        max: None,
        paper: Paper::AsWritten,
        description: "MPC: the inverse that turns its force into a current (exact, or an ANFIS model of resources/)",
        get: |p| f64::from(p.mpc.inverse.code()),
        set: |p, v| p.mpc.inverse = MpcInverse::from_code(v as i32).unwrap_or(MpcInverse::Exact),
    },
];

/// The ANFIS file of the inverse chosen (`None`: the exact inverse).
pub(crate) fn model_file(p: &ControllerParams) -> Option<&'static str> {
    match p.mpc.inverse {
        MpcInverse::Exact => None,
        MpcInverse::Anfis => Some("anfis.json"),
        MpcInverse::CsaAnfis => Some("csa_anfis.json"),
        MpcInverse::IcsaAnfis => Some("icsa_anfis.json"),
    }
}

/// Where the law keeps its plan in its memory (after the estimate).
const PLAN: usize = ESTIMATE_LEN;

/// The condensed prediction over the horizon, built once.
#[derive(Clone, Debug)]
struct Horizon {
    n: usize,
    /// `½ FᵀHF + (G s + r) ᵀF` is the cost: `G` (`n × 6`) here, `H` in the QP solver.
    gradient: DMatrix<f64>,
    /// Stroke and stroke velocity at the start of interval `j`: `x_j = X s + Xu F` (likewise `v`).
    x_of_s: DMatrix<f64>,
    x_of_u: DMatrix<f64>,
    v_of_s: DMatrix<f64>,
    v_of_u: DMatrix<f64>,
}

impl Horizon {
    /// The prediction and the cost's Hessian `H` (row-major `n × n`).
    fn new(model: &PlantModel, p: &ControllerParams) -> Result<(Self, Vec<f64>), ControllerError> {
        let m = &p.mpc;
        let n = ((m.horizon / m.interval).round() as usize).clamp(1, MAX_INTERVALS);
        let (phi, gamma) = model.discrete(m.interval);
        let (c_a, _) = model.acceleration(DRIVER_VELOCITY);
        let mut w = c_a.transpose() * c_a;
        w[(STROKE, STROKE)] += m.q_stroke;
        let terminal = riccati(&phi, &gamma, &w, m.r_force).ok_or(ControllerError::Riccati)?;
        // Ψ_j = Φ^j and Θ_j (6 × n) for j = 0..=n.
        let mut psi = vec![M6::identity()];
        let mut theta = vec![DMatrix::<f64>::zeros(6, n)];
        for j in 1..=n {
            psi.push(phi * psi[j - 1]);
            let mut t = &DMatrix::from_column_slice(6, 6, phi.as_slice()) * &theta[j - 1];
            t.column_mut(j - 1).copy_from_slice(gamma.as_slice());
            theta.push(t);
        }
        let mut h = DMatrix::<f64>::zeros(n, n);
        let mut g = DMatrix::<f64>::zeros(n, 6);
        for j in 1..=n {
            let wj = DMatrix::from_column_slice(
                6,
                6,
                if j == n {
                    terminal.as_slice()
                } else {
                    w.as_slice()
                },
            );
            let tw = theta[j].transpose() * &wj;
            h += &tw * &theta[j] * 2.0;
            g += &tw * DMatrix::from_column_slice(6, 6, psi[j].as_slice()) * 2.0;
        }
        for j in 0..n {
            h[(j, j)] += 2.0 * m.r_force + 2.0 * m.r_rate * if j + 1 < n { 2.0 } else { 1.0 };
            if j + 1 < n {
                h[(j, j + 1)] -= 2.0 * m.r_rate;
                h[(j + 1, j)] -= 2.0 * m.r_rate;
            }
        }
        let (x_of_s, x_of_u) = linear_rows(&psi, &theta, n, &|e| e[STROKE]);
        let (v_of_s, v_of_u) =
            linear_rows(&psi, &theta, n, &|e| e[SEAT_VELOCITY] - e[CAB_VELOCITY]);
        let mut hessian = vec![0.0; n * n];
        for a in 0..n {
            for b in 0..n {
                hessian[a * n + b] = h[(a, b)];
            }
        }
        let horizon = Horizon {
            n,
            gradient: g,
            x_of_s,
            x_of_u,
            v_of_s,
            v_of_u,
        };
        Ok((horizon, hessian))
    }
}

/// A linear function `k` of the state at the start of every interval `j < n`, as matrices of the
/// present state and the plan: `k(s_j) = (of_s s + of_u F)_j`.
fn linear_rows(
    psi: &[M6],
    theta: &[DMatrix<f64>],
    n: usize,
    k: &dyn Fn(&V6) -> f64,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let mut of_s = DMatrix::<f64>::zeros(n, 6);
    let mut of_u = DMatrix::<f64>::zeros(n, n);
    for j in 0..n {
        for c in 0..6 {
            of_s[(j, c)] = k(&psi[j].column(c).into_owned());
        }
        for i in 0..n {
            of_u[(j, i)] = k(&V6::from_fn(|r, _| theta[j][(r, i)]));
        }
    }
    (of_s, of_u)
}

/// The stabilising solution of the discrete Riccati equation of `(Φ, Γ)` with weights `W`, `r`, by
/// iterating the Riccati recursion to its fixed point; `None` when it does not converge.
fn riccati(phi: &M6, gamma: &V6, w: &M6, r: f64) -> Option<M6> {
    let mut p = *w;
    for _ in 0..100_000 {
        let pg = p * gamma;
        let denom = r + (gamma.transpose() * pg)[0];
        let next = w + phi.transpose() * (p - pg * pg.transpose() / denom) * phi;
        let change = (next - p).norm();
        p = (next + next.transpose()) * 0.5;
        if !change.is_finite() {
            return None;
        }
        if change <= 1e-12 * p.norm() {
            return Some(p);
        }
    }
    None
}

#[derive(Clone, Debug)]
pub(crate) struct Mpc {
    filter: Filter,
    horizon: Horizon,
    qp: BoxQp,
    inverse: Inverse,
    fallback: OnOff,
    // Workspace of `decide`.
    linear: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    plan: Vec<f64>,
}

pub(crate) fn build(
    p: &ControllerParams,
    model: Option<Anfis>,
) -> Result<Box<dyn Law>, ControllerError> {
    let model = if model_file(p).is_some() {
        Some(model.ok_or(ControllerError::MissingInverse {
            strategy: p.strategy,
        })?)
    } else {
        None
    };
    Ok(Box::new(Mpc::new(p, Inverse::of(p, model))?))
}

impl Mpc {
    /// The law of `p` with the inverse `inverse`.
    pub(crate) fn new(p: &ControllerParams, inverse: Inverse) -> Result<Mpc, ControllerError> {
        let filter = Filter::new(p);
        let (horizon, hessian) = Horizon::new(&filter.model, p)?;
        let n = horizon.n;
        Ok(Mpc {
            filter,
            qp: BoxQp::new(n, hessian),
            inverse,
            fallback: OnOff::ShAdd {
                crossover: p.sh_add_crossover,
            },
            linear: vec![0.0; n],
            lo: vec![0.0; n],
            hi: vec![0.0; n],
            plan: vec![0.0; n],
            horizon,
        })
    }

    /// The band of every interval for the plan in `self.plan` from state `s0`; interval 0 at the
    /// observation layer's stroke and velocity.
    fn bands(&mut self, s: &Situation, s0: &V6) {
        let h = &self.horizon;
        for j in 0..h.n {
            let (x, v) = if j == 0 {
                (s.stroke, s.stroke_velocity)
            } else {
                let mut x = 0.0;
                let mut v = 0.0;
                for c in 0..6 {
                    x += h.x_of_s[(j, c)] * s0[c];
                    v += h.v_of_s[(j, c)] * s0[c];
                }
                for i in 0..j {
                    x += h.x_of_u[(j, i)] * self.plan[i];
                    v += h.v_of_u[(j, i)] * self.plan[i];
                }
                (x, v)
            };
            let (lo, hi) = s.damper.force_bounds(x, v);
            self.lo[j] = lo;
            self.hi[j] = hi;
        }
    }

    /// The force for the coming interval, or why the QP failed.
    pub(crate) fn optimal_force(
        &mut self,
        s: &Situation,
        s0: &V6,
        previous: f64,
    ) -> Result<f64, Fallback> {
        let n = self.horizon.n;
        let r_rate = s.params.mpc.r_rate;
        for j in 0..n {
            let mut c = 0.0;
            for k in 0..6 {
                c += self.horizon.gradient[(j, k)] * s0[k];
            }
            self.linear[j] = c;
        }
        self.linear[0] -= 2.0 * r_rate * previous;
        let scale = self.qp.diagonal().fold(0.0f64, f64::max);
        let settings = Settings {
            max_iterations: s.params.mpc.max_iterations as usize,
            tolerance: 1e-9 * scale * 100.0 + 1e-15,
        };
        for _ in 0..2 {
            self.bands(s, s0);
            #[cfg(feature = "qp-bench")]
            crate::qp_record::note(
                &self.qp,
                &self.linear,
                &self.lo,
                &self.hi,
                &self.plan,
                settings,
            );
            self.qp
                .solve(&self.linear, &self.lo, &self.hi, &mut self.plan, settings)
                .map_err(|e| match e {
                    QpFailure::IterationCap => Fallback::IterationCap,
                    QpFailure::Numerical => Fallback::Numerical,
                    QpFailure::Infeasible => Fallback::Infeasible,
                })?;
        }
        if self.plan[0].is_finite() {
            Ok(self.plan[0])
        } else {
            Err(Fallback::Numerical)
        }
    }
}

impl Mpc {
    /// After a decision of [`Mpc::optimal_force`] outside the law's own step (`mpc_anfis`'s
    /// teacher, which keeps the plan here instead of in a memory): the plan stays the next warm
    /// start when it succeeded, else the next solve starts from zero, as the law's does.
    #[cfg(feature = "teacher")]
    pub(crate) fn keep_plan(&mut self, solved: bool) {
        if !solved {
            self.plan.iter_mut().for_each(|u| *u = 0.0);
        }
    }
}

impl Law for Mpc {
    fn damper_model(&self) -> bool {
        true
    }

    fn memory_len(&self) -> usize {
        PLAN + self.horizon.n
    }

    fn decide(&mut self, s: &Situation, memory: &mut Memory) -> Decision {
        let mem = memory.values_mut();
        let previous = mem[filter::APPLIED];
        let estimated = self.filter.advance(s, mem);
        let s0 = filter::state(mem);
        self.plan.copy_from_slice(&mem[PLAN..PLAN + self.horizon.n]);
        let force = if estimated {
            self.optimal_force(s, &s0, previous)
        } else {
            Err(Fallback::NonFiniteEstimate)
        };
        let decision = match force {
            Ok(f) => {
                mem[PLAN..PLAN + self.horizon.n].copy_from_slice(&self.plan);
                filter::decision(s, f, self.lo[0], self.hi[0], &self.inverse)
            }
            Err(cause) => {
                // A failed estimate or QP: sh_add on the same estimates, and a fresh plan next time.
                mem[PLAN..PLAN + self.horizon.n]
                    .iter_mut()
                    .for_each(|u| *u = 0.0);
                filter::fall_back(s, mem, estimated, cause, &self.fallback)
            }
        };
        filter::applied(s, mem, decision)
    }
}
