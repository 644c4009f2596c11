//! A Kalman filter of the plant's state `s` (module `model`) from what the sensor configuration
//! measures, with the damper force of the past step as a known input and white road velocity (and
//! force error) as process noise. The cab's motion is estimated through the model: the seat force
//! moves the cab, and the cab's spring and damper on the road pull it back.

use super::model::{CAB_VELOCITY, DRIVER_VELOCITY, M6, PlantModel, SEAT_VELOCITY, STROKE, V6};
use nalgebra::SMatrix;

/// One scalar measurement `y = c·s + d·F` with variance `r`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Measurement {
    pub c: SMatrix<f64, 1, 6>,
    pub d: f64,
    pub y: f64,
    pub r: f64,
}

impl Measurement {
    /// A state entry measured directly.
    pub fn of_state(k: usize, y: f64, r: f64) -> Self {
        let mut c = SMatrix::<f64, 1, 6>::zeros();
        c[k] = 1.0;
        Measurement { c, d: 0.0, y, r }
    }

    /// The stroke velocity `ż_s − ż_c`.
    pub fn stroke_velocity(y: f64, r: f64) -> Self {
        let mut c = SMatrix::<f64, 1, 6>::zeros();
        c[SEAT_VELOCITY] = 1.0;
        c[CAB_VELOCITY] = -1.0;
        Measurement { c, d: 0.0, y, r }
    }

    /// The acceleration of body `k` (4 seat, 5 cab) of the model.
    pub fn acceleration(model: &PlantModel, k: usize, y: f64, r: f64) -> Self {
        let (c, d) = model.acceleration(k);
        Measurement { c, d, y, r }
    }

    /// The cab's acceleration, whose road-velocity share `e_c ż_0` (the damping of the cab's mount
    /// on the road) the model leaves out: noise of variance `e_c² road_velocity_variance` on top of `r`.
    pub fn cab_acceleration(
        model: &PlantModel,
        y: f64,
        r: f64,
        road_velocity_variance: f64,
    ) -> Self {
        let road = model.e[CAB_VELOCITY].powi(2) * road_velocity_variance;
        Self::acceleration(model, CAB_VELOCITY, y, r + road)
    }
}

/// The estimate and its covariance, read from and written to a law's memory.
pub(crate) struct Estimate<'a> {
    pub s: &'a mut [f64],
    pub p: &'a mut [f64],
}

impl Estimate<'_> {
    pub fn state(&self) -> V6 {
        V6::from_column_slice(self.s)
    }

    fn covariance(&self) -> M6 {
        M6::from_row_slice(self.p)
    }

    fn store(&mut self, s: &V6, p: &M6) {
        self.s.copy_from_slice(s.as_slice());
        let p = (p + p.transpose()) * 0.5;
        for i in 0..6 {
            for j in 0..6 {
                self.p[i * 6 + j] = p[(i, j)];
            }
        }
    }

    /// Started at `s` with a diagonal covariance `prior`.
    pub fn start(&mut self, s: &V6, prior: &V6) {
        self.store(s, &M6::from_diagonal(prior));
    }

    /// Predicted over a step of map `(phi, gamma)` and process noise `q` with the force held.
    pub fn predict(&mut self, phi: &M6, gamma: &V6, q: &M6, force: f64) {
        let s = phi * self.state() + gamma * force;
        let p = phi * self.covariance() * phi.transpose() + q;
        self.store(&s, &p);
    }

    /// Updated with the measurements one at a time (the force `force` of the step that ends now).
    pub fn update(&mut self, measurements: &[Measurement], force: f64) {
        let mut s = self.state();
        let mut p = self.covariance();
        for m in measurements {
            let pc = p * m.c.transpose();
            let innovation_var = (m.c * pc)[0] + m.r;
            if innovation_var.is_nan() || innovation_var <= 0.0 {
                continue;
            }
            let k = pc / innovation_var;
            let residual = m.y - (m.c * s)[0] - m.d * force;
            s += k * residual;
            p -= k * pc.transpose();
        }
        self.store(&s, &p);
    }
}

/// The state of a plant at rest but for the measured stroke and velocities, and how uncertain each
/// entry is \[m², (m/s)²\]: the cab's deflection on the road is not measured.
pub(crate) fn first_guess(stroke: f64, seat_velocity: f64, stroke_velocity: f64) -> (V6, V6) {
    let mut s = V6::zeros();
    s[STROKE] = stroke;
    s[DRIVER_VELOCITY] = seat_velocity;
    s[SEAT_VELOCITY] = seat_velocity;
    s[CAB_VELOCITY] = seat_velocity - stroke_velocity;
    let prior = V6::from_column_slice(&[1e-6, 1e-6, 1e-4, 1e-2, 1e-2, 1e-2]);
    (s, prior)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use seat_cab::PlantParams;

    fn normals(seed: u64) -> impl FnMut() -> f64 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        move || {
            let (a, b): (f64, f64) = (rng.gen_range(1e-12..1.0), rng.gen_range(0.0..1.0));
            (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
        }
    }

    /// The mean normalised estimation error squared of a filter on the stroke and the cab
    /// accelerometer, on the model driven by a road velocity held over each step (as the plant's
    /// road is) that the cab's acceleration carries, told `road_velocity_variance`.
    fn cab_nees(road_velocity_variance: f64) -> f64 {
        let model = PlantModel::new(&PlantParams::PAPER);
        let (h, w_road): (f64, f64) = (1e-3, 4e-4);
        let sigma_road = (w_road / h).sqrt(); // a white velocity of intensity w_road, held over h
        let (phi, g_force, g_road) = model.discrete_with_road(h);
        let q = model.process_noise(h, w_road, 0.0);
        let mut normal = normals(5);
        let (mut truth, mut buf_s, mut buf_p) = (V6::zeros(), [0.0; 6], [0.0; 36]);
        let mut est = Estimate {
            s: &mut buf_s,
            p: &mut buf_p,
        };
        est.start(&V6::zeros(), &V6::from_element(1e-4));
        let (r_acc, mut nees, mut n): (f64, f64, u32) = (1e-4, 0.0, 0);
        for k in 0..50_000 {
            let force = 50.0 * (0.013 * k as f64).sin();
            let road_velocity = sigma_road * normal();
            truth = phi * truth + g_force * force + g_road * road_velocity;
            est.predict(&phi, &g_force, &q, force);
            let (row, d) = model.acceleration(CAB_VELOCITY);
            let cab = (row * truth)[0] + d * force + model.e[CAB_VELOCITY] * road_velocity;
            est.update(
                &[
                    Measurement::of_state(STROKE, truth[STROKE] + 1e-5 * normal(), 1e-10),
                    Measurement::cab_acceleration(
                        &model,
                        cab + r_acc.sqrt() * normal(),
                        r_acc,
                        road_velocity_variance,
                    ),
                ],
                force,
            );
            if k > 2000 {
                let e = truth - est.state();
                let p = M6::from_row_slice(est.p);
                nees += (e.transpose() * p.try_inverse().unwrap() * e)[0];
                n += 1;
            }
        }
        nees / f64::from(n)
    }

    /// Told the road velocity's share of the cab acceleration, the filter's error is what its
    /// covariance claims; told nothing of it, the filter trusts the cab signal and is far off.
    #[test]
    fn the_cab_acceleration_carries_the_road_velocity() {
        let told = cab_nees(4e-4 / 1e-3);
        let untold = cab_nees(0.0);
        eprintln!("NEES told {told}, untold {untold} (6 expected)");
        assert!((4.0..8.0).contains(&told), "{told}");
        assert!(untold > 5.0 * told, "{untold}");
    }

    /// On the model itself driven by white road velocity, the filter's error is what its covariance
    /// claims: the normalised estimation error squared near the state dimension, per state near 1.
    #[test]
    fn the_error_matches_the_claimed_covariance() {
        let model = PlantModel::new(&PlantParams::PAPER);
        let h = 1e-3;
        let (phi, gamma) = model.discrete(h);
        let w_road = 4e-4;
        let q = model.process_noise(h, w_road, 0.0);
        let chol = q.cholesky().unwrap().l();
        let mut normal = normals(3);
        let (mut truth, mut buf_s, mut buf_p) = (V6::zeros(), [0.0; 6], [0.0; 36]);
        let mut est = Estimate {
            s: &mut buf_s,
            p: &mut buf_p,
        };
        est.start(&V6::zeros(), &V6::from_element(1e-4));
        let (mut nees, mut n) = (0.0, 0);
        let mut per = [0.0; 6];
        let r_acc: f64 = 1e-2;
        for k in 0..100_000 {
            let force = 50.0 * (0.013 * k as f64).sin();
            let w = V6::from_fn(|_, _| normal());
            truth = phi * truth + gamma * force + chol * w;
            est.predict(&phi, &gamma, &q, force);
            let (row, d) = model.acceleration(SEAT_VELOCITY);
            let acc = (row * truth)[0] + d * force + r_acc.sqrt() * normal();
            let stroke = truth[STROKE] + 1e-5 * normal();
            est.update(
                &[
                    Measurement::of_state(STROKE, stroke, 1e-10),
                    Measurement::acceleration(&model, SEAT_VELOCITY, acc, r_acc),
                ],
                force,
            );
            if k > 2000 {
                let e = truth - est.state();
                let p = M6::from_row_slice(est.p);
                nees += (e.transpose() * p.try_inverse().unwrap() * e)[0];
                for i in 0..6 {
                    per[i] += e[i] * e[i] / p[(i, i)];
                }
                n += 1;
            }
        }
        let nees = nees / f64::from(n);
        eprintln!(
            "mean normalised estimation error squared: {nees} (6 expected); per state {:?}",
            per.map(|x| x / f64::from(n))
        );
        // The common mode of the absolute velocities is slow (a random walk of the road
        // velocity, weakly observed), so their share scatters more between runs.
        assert!((4.5..7.5).contains(&nees), "{nees}");
        let per = per.map(|x| x / f64::from(n));
        for (i, x) in per.iter().enumerate() {
            let band = if i == 3 || i == 4 {
                0.25..2.0
            } else {
                0.8..1.25
            };
            assert!(band.contains(x), "state {i}: {per:?}");
        }
    }
}
