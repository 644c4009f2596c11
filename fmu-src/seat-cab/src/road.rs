//! Seeded ISO 8608 road under a wheel moving at constant speed: the harmonic synthesis
//! `z_0(x) = Σ √(2 ∫G_d dn) cos(2π n_i x + φ_i)` with `G_d(n) = G_d(n_0)(n/n_0)^-2` over
//! `[n_min, n_max]`, harmonics on an FFT grid of a road at least `4/n_min` long, uniform phases from
//! NumPy's PCG64 — the numbers of `roads.road_profile(method="harmonic")` in `validation/` — plus an
//! optional `(H/2)(1 − cos(2π v (t − t_0)/L))` bump.

use serde::{Deserialize, Serialize};

use crate::fft::{self, Complex};
use crate::pcg64::Pcg64;

const N0: f64 = 0.1; // reference spatial frequency, 1/m
const N_MIN: f64 = 0.011; // low cut-off, 1/m (ISO 8608's lowest band edge)
const N_MAX: f64 = 10.0; // upper cut-off, 1/m (0.1 m wavelength, a tyre's contact patch)

/// `G_d(n_0)` (m³) of ISO 8608 class `k` (A = 1 … H = 8): `4^(k-1) · 16e-6`.
pub fn psd_level(class: i32) -> f64 {
    16e-6 * 4f64.powi(class - 1)
}

/// A (1 − cos) bump (negative height: a pothole).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Bump {
    pub height: f64, // m
    pub length: f64, // m
    pub start: f64,  // s
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RoadSpec {
    pub class: i32,    // ISO 8608 class, 1 = A … 8 = H
    pub speed: f64,    // m/s
    pub seed: i32,     // >= 0
    pub duration: f64, // s, the road covers [0, duration]
    pub rate: f64,     // Hz, sampling of the road (linear in between)
    pub bump: Option<Bump>,
}

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{field}: {message}")]
pub struct RoadError {
    pub field: &'static str,
    pub message: String,
}

fn fail<T>(field: &'static str, message: String) -> Result<T, RoadError> {
    Err(RoadError { field, message })
}

impl RoadSpec {
    pub fn validate(&self) -> Result<(), RoadError> {
        if !(1..=8).contains(&self.class) {
            return fail(
                "class",
                format!("{} is not an ISO 8608 class (1 = A … 8 = H)", self.class),
            );
        }
        for (field, v) in [
            ("speed", self.speed),
            ("duration", self.duration),
            ("rate", self.rate),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return fail(field, format!("{v} must be finite and > 0"));
            }
        }
        if self.seed < 0 {
            return fail("seed", format!("{} must be >= 0", self.seed));
        }
        if self.rate * self.duration < 1.0 {
            return fail(
                "duration",
                "rate × duration gives fewer than 2 samples".into(),
            );
        }
        if N_MIN >= self.rate / (2.0 * self.speed) {
            return fail(
                "rate",
                format!(
                    "{} Hz samples too coarsely for n_min = {N_MIN} 1/m at {} m/s",
                    self.rate, self.speed
                ),
            );
        }
        if let Some(b) = self.bump {
            for (field, v) in [
                ("bump_height", b.height),
                ("bump_length", b.length),
                ("bump_time", b.start),
            ] {
                if !v.is_finite() {
                    return fail(field, format!("{v} is not finite"));
                }
            }
            if b.length <= 0.0 {
                return fail("bump_length", format!("{} must be > 0", b.length));
            }
            let end = b.start + b.length / self.speed;
            if b.start < 0.0 || end > self.duration {
                return fail(
                    "bump_time",
                    format!(
                        "the bump [{}, {end}] s leaves the road [0, {}] s",
                        b.start, self.duration
                    ),
                );
            }
        }
        Ok(())
    }
}

/// A generated road, sampled at `rate`.
#[derive(Clone, Debug)]
pub struct Road {
    rate: f64,
    z0: Vec<f64>,
}

impl Road {
    pub fn generate(spec: &RoadSpec) -> Result<Road, RoadError> {
        spec.validate()?;
        let n_samples = (spec.duration * spec.rate).round() as usize + 1;
        let dx = spec.speed / spec.rate;
        let n_max = N_MAX.min(spec.rate / (2.0 * spec.speed));
        let n_fft = fft::next_fast_len(n_samples.max((4.0 / (N_MIN * dx)).ceil() as usize));
        let dn = 1.0 / (n_fft as f64 * dx);
        let g0 = psd_level(spec.class);
        let mut rng = Pcg64::new(spec.seed as u64);
        let mut c = vec![Complex::default(); n_fft];
        for (k, ck) in c.iter_mut().enumerate().take(n_fft.div_ceil(2)).skip(1) {
            let n_k = k as f64 * dn;
            let lo = (n_k - dn / 2.0).clamp(N_MIN, n_max);
            let hi = (n_k + dn / 2.0).clamp(N_MIN, n_max);
            // ∫ G_d dn over the harmonic's band (waviness 2): G_d(n_0) n_0² (1/lo − 1/hi).
            let amplitude = (2.0 * g0 * N0 * N0 * (1.0 / lo - 1.0 / hi)).sqrt();
            let (s, co) = rng.uniform(0.0, 2.0 * std::f64::consts::PI).sin_cos();
            *ck = Complex {
                re: amplitude * co,
                im: amplitude * s,
            };
        }
        let mut z0: Vec<f64> = fft::inverse(&c)[..n_samples].iter().map(|y| y.re).collect();
        // Shifted to start at 0, where the plant starts at rest (a constant shift changes no PSD).
        let start = z0[0];
        z0.iter_mut().for_each(|z| *z -= start);
        if let Some(b) = spec.bump {
            let end = b.start + b.length / spec.speed;
            for (j, z) in z0.iter_mut().enumerate() {
                let t = j as f64 / spec.rate;
                if t >= b.start && t <= end {
                    let arg = 2.0 * std::f64::consts::PI * spec.speed * (t - b.start) / b.length;
                    *z += 0.5 * b.height * (1.0 - arg.cos());
                }
            }
        }
        Ok(Road {
            rate: spec.rate,
            z0,
        })
    }

    /// The end of the road (s).
    pub fn duration(&self) -> f64 {
        (self.z0.len() - 1) as f64 / self.rate
    }

    /// `z_0(t)` (m), linear between samples; None outside `[0, duration]`.
    pub fn at(&self, t: f64) -> Option<f64> {
        let p = t * self.rate;
        let last = (self.z0.len() - 1) as f64;
        if !(-1e-9..=last + 1e-9).contains(&p) {
            return None;
        }
        let nearest = p.round();
        if (p - nearest).abs() <= 1e-9 * nearest.max(1.0) {
            return Some(self.z0[nearest as usize]);
        }
        let j = p.floor() as usize;
        let f = p - j as f64;
        Some(self.z0[j] + f * (self.z0[j + 1] - self.z0[j]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec() -> RoadSpec {
        RoadSpec {
            class: 4,
            speed: 1.0,
            seed: 0,
            duration: 20.0,
            rate: 1000.0,
            bump: None,
        }
    }

    /// Class D, 0.011–10 1/m: rms √(G_d(n_0) n_0² (1/n_min − 1/n_max)) = 30.5 mm for the infinite road;
    /// a 20 m stretch of it holds a fraction of the lowest waves, so only the order is checked here
    /// (the exact numbers are checked against validation/src/mrseat/roads.py in tests/python).
    #[test]
    fn class_d_has_the_expected_scale() {
        let road = Road::generate(&spec()).unwrap();
        let n = road.z0.len() as f64;
        let mean = road.z0.iter().sum::<f64>() / n;
        let rms = (road.z0.iter().map(|z| (z - mean).powi(2)).sum::<f64>() / n).sqrt();
        assert!((0.005..0.06).contains(&rms), "rms {rms}");
    }

    /// The plant starts at rest at 0: so does every road, a shock road's too.
    #[test]
    fn starts_at_the_plants_rest() {
        let bump = Some(Bump {
            height: 0.05,
            length: 0.5,
            start: 0.0,
        });
        for (seed, bump) in (0..5).zip([None, bump, None, bump, None]) {
            let road = Road::generate(&RoadSpec {
                seed,
                bump,
                ..spec()
            })
            .unwrap();
            assert_eq!(road.at(0.0), Some(0.0));
            assert!(road.z0.iter().any(|z| z.abs() > 0.01), "seed {seed}");
        }
    }

    #[test]
    fn refuses_bad_specs() {
        let bad = [
            RoadSpec { class: 9, ..spec() },
            RoadSpec { class: 0, ..spec() },
            RoadSpec {
                speed: -1.0,
                ..spec()
            },
            RoadSpec { seed: -1, ..spec() },
            RoadSpec {
                bump: Some(Bump {
                    height: 0.05,
                    length: 0.5,
                    start: 19.9,
                }),
                ..spec()
            },
        ];
        let fields = ["class", "class", "speed", "seed", "bump_time"];
        for (s, f) in bad.iter().zip(fields) {
            assert_eq!(Road::generate(s).unwrap_err().field, f);
        }
    }

    #[test]
    fn interpolates_between_samples_and_ends_at_the_duration() {
        let road = Road::generate(&spec()).unwrap();
        let mid = road.at(0.0105).unwrap();
        assert!((mid - 0.5 * (road.z0[10] + road.z0[11])).abs() < 1e-15);
        assert_eq!(road.at(20.0), Some(road.z0[20_000]));
        assert_eq!(road.at(20.001), None);
    }
}
