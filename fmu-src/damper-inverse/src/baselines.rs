//! Baselines every inverse model must beat (docs/deviations.md), scored by the Table 2
//! protocol: the predictor that repeats `I(k−1)`, and a linear least-squares model on the same four
//! inputs `(x(k), ẋ(k), F(k), I(k−1))` fitted on the training rows. Also the measurement noise on
//! the training force.

use anfis::Dataset;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::dataset::{DataError, Series};
use crate::protocol::{Prepared, Scores, score_with};

/// A baseline predictor of `I(k)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Baseline {
    /// `Î(k) = I(k−1)`.
    Repeat,
    /// `Î(k) = w · (x, ẋ, F, I(k−1)) + b`, unclamped.
    Linear { weights: [f64; 4], bias: f64 },
}

impl Baseline {
    pub fn name(&self) -> &'static str {
        match self {
            Baseline::Repeat => "repeat_previous",
            Baseline::Linear { .. } => "linear_least_squares",
        }
    }

    pub fn eval(&self, r: &[f64; 4]) -> f64 {
        match self {
            Baseline::Repeat => r[3],
            Baseline::Linear { weights, bias } => {
                bias + weights.iter().zip(r).map(|(w, x)| w * x).sum::<f64>()
            }
        }
    }

    /// The least-squares linear model on `data`: columns standardised, normal equations solved by
    /// Gaussian elimination with partial pivoting (5 unknowns, well conditioned once scaled).
    pub fn fit_linear(data: &Dataset) -> Result<Baseline, DataError> {
        let n = data.len() as f64;
        let mut mean = [0.0; 4];
        let mut sd = [0.0; 4];
        for row in data.rows() {
            for j in 0..4 {
                mean[j] += row[j] / n;
            }
        }
        for row in data.rows() {
            for j in 0..4 {
                sd[j] += (row[j] - mean[j]).powi(2) / n;
            }
        }
        for (j, s) in sd.iter_mut().enumerate() {
            *s = s.sqrt();
            if s.is_nan() || *s <= 0.0 {
                return Err(DataError::Config(format!(
                    "linear baseline: input {j} is constant"
                )));
            }
        }
        // Augmented normal equations [A | b] of the scaled features (1, z_0..z_3).
        let mut a = [[0.0f64; 6]; 5];
        for (row, &y) in data.rows().zip(data.targets()) {
            let mut z = [1.0; 5];
            for j in 0..4 {
                z[j + 1] = (row[j] - mean[j]) / sd[j];
            }
            for p in 0..5 {
                for q in 0..5 {
                    a[p][q] += z[p] * z[q];
                }
                a[p][5] += z[p] * y;
            }
        }
        let c = solve5(a).ok_or_else(|| {
            DataError::Config("linear baseline: singular normal equations".into())
        })?;
        let mut weights = [0.0; 4];
        let mut bias = c[0];
        for j in 0..4 {
            weights[j] = c[j + 1] / sd[j];
            bias -= weights[j] * mean[j];
        }
        Ok(Baseline::Linear { weights, bias })
    }
}

fn solve5(mut a: [[f64; 6]; 5]) -> Option<[f64; 5]> {
    for col in 0..5 {
        let pivot = (col..5).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        if a[pivot][col].abs() < 1e-12 {
            return None;
        }
        a.swap(col, pivot);
        let p = a[col];
        for r in &mut a[col + 1..] {
            let m = r[col] / p[col];
            for (x, q) in r[col..].iter_mut().zip(&p[col..]) {
                *x -= m * q;
            }
        }
    }
    let mut x = [0.0; 5];
    for row in (0..5).rev() {
        let s: f64 = (row + 1..5).map(|k| a[row][k] * x[k]).sum();
        x[row] = (a[row][5] - s) / a[row][row];
    }
    Some(x)
}

/// Both baselines (the linear one fitted on `p.train`) with their Table 2 scores.
pub fn baseline_scores(p: &Prepared) -> Result<Vec<(Baseline, Scores)>, DataError> {
    [Baseline::Repeat, Baseline::fit_linear(&p.train)?]
        .into_iter()
        .map(|b| {
            let s = score_with(&|r| b.eval(r), p)?;
            Ok((b, s))
        })
        .collect()
}

/// `s` with Gaussian noise of standard deviation `fraction` × rms(F) added to its force (the
/// measured force; current, stroke and damper states unchanged), seeded by `seed`.
pub fn with_force_noise(s: &Series, fraction: f64, seed: u64) -> Series {
    let rms = (s.f.iter().map(|f| f * f).sum::<f64>() / s.f.len() as f64).sqrt();
    let sigma = fraction * rms;
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5EED_F0C3);
    let mut out = s.clone();
    for f in &mut out.f {
        // Box–Muller: one standard normal from two uniforms on (0, 1].
        let (u1, u2): (f64, f64) = (1.0 - rng.r#gen::<f64>(), rng.r#gen::<f64>());
        *f += sigma * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dataset::DataConfig;
    use crate::protocol::prepare_noisy;
    use mr_damper::DamperParams;

    fn short(seed: u64) -> DataConfig {
        DataConfig {
            duration: 2.0,
            ..DataConfig::paper(seed)
        }
    }

    #[test]
    fn linear_fit_recovers_an_exact_linear_law() {
        let rows: Vec<Vec<f64>> = (0..50)
            .map(|k| {
                let t = k as f64;
                vec![t.sin(), (2.0 * t).cos(), 0.1 * t, (0.3 * t).sin()]
            })
            .collect();
        let y: Vec<f64> = rows
            .iter()
            .map(|r| 0.5 + 2.0 * r[0] - r[1] + 0.03 * r[2] + 0.7 * r[3])
            .collect();
        let d = Dataset::from_rows(&rows, y).unwrap();
        let Baseline::Linear { weights, bias } = Baseline::fit_linear(&d).unwrap() else {
            panic!("not linear");
        };
        for (w, e) in weights.iter().zip([2.0, -1.0, 0.03, 0.7]) {
            assert!((w - e).abs() < 1e-9, "{weights:?}");
        }
        assert!((bias - 0.5).abs() < 1e-9);
    }

    #[test]
    fn repeat_scores_the_rms_step_of_the_current_and_linear_beats_it_on_training() {
        let p = prepare_noisy(&short(7), &DamperParams::PAPER, 0.0).unwrap();
        let scores = baseline_scores(&p).unwrap();
        let (_, repeat) = &scores[0];
        let i = &p.main.i;
        let steps: Vec<f64> = (1..i.len()).step_by(2).map(|k| i[k] - i[k - 1]).collect();
        let rms = (steps.iter().map(|d| d * d).sum::<f64>() / steps.len() as f64).sqrt();
        assert!((repeat.current_train - rms).abs() < 1e-12);
        assert!(scores[1].1.current_train <= repeat.current_train);
        assert!(
            scores
                .iter()
                .all(|(_, s)| s.values().iter().all(|v| v.is_finite()))
        );
    }

    #[test]
    fn force_noise_has_the_asked_size_and_reaches_only_the_training_rows() {
        let cfg = short(3);
        let clean = prepare_noisy(&cfg, &DamperParams::PAPER, 0.0).unwrap();
        let noisy = prepare_noisy(&cfg, &DamperParams::PAPER, 0.05).unwrap();
        let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
        let f = |d: &Dataset| d.rows().map(|r| r[2]).collect::<Vec<_>>();
        let diff: Vec<f64> = f(&noisy.train)
            .iter()
            .zip(f(&clean.train))
            .map(|(a, b)| a - b)
            .collect();
        let ratio = rms(&diff) / rms(&clean.main.f);
        assert!((ratio - 0.05).abs() < 0.005, "noise {ratio}");
        assert_eq!(noisy.main.f, clean.main.f);
        assert_eq!(noisy.train.targets(), clean.train.targets());
        assert!(prepare_noisy(&cfg, &DamperParams::PAPER, -0.1).is_err());
    }
}
