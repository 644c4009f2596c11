//! The seeded sensor noise of `mrseat.sensors`, the same stream: `numpy.random.default_rng([seed,
//! 2631])`, two uniforms deciding the accelerometers' bias signs (`u < 0.5`: negative), then per step
//! the seat accelerometer's, the cab accelerometer's and the stroke sensor's white noise, each a
//! Box–Muller normal `√(−2 ln(1 − u₁)) cos(2π u₂)` of two uniforms. The levels come with the run
//! (Python holds the sensor data sheet figures).

use seat_cab::Pcg64;
use serde::Deserialize;

/// The key of the noise stream in its seed sequence.
const STREAM: u32 = 2631;

/// Noise levels and seed of a run.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
pub struct NoiseSpec {
    pub seed: u32,
    /// Standard deviation of each accelerometer's white noise per step \[m/s²\].
    pub acceleration_sigma: f64,
    /// Magnitude of each accelerometer's constant bias \[m/s²\].
    pub acceleration_bias: f64,
    /// Standard deviation of the stroke sensor's white noise \[m\].
    pub stroke_sigma: f64,
}

/// What is added to the seat and cab accelerations and the stroke the controller is fed, per step.
#[derive(Clone, Debug, PartialEq)]
pub struct SensorNoise {
    pub seat_acceleration: Vec<f64>,
    pub cab_acceleration: Vec<f64>,
    pub stroke: Vec<f64>,
}

impl SensorNoise {
    pub fn draw(spec: &NoiseSpec, steps: usize) -> SensorNoise {
        let mut rng = Pcg64::from_words(&[spec.seed, STREAM]);
        let sign = |u: f64| if u < 0.5 { -1.0 } else { 1.0 };
        let (s_seat, s_cab) = (sign(rng.next_f64()), sign(rng.next_f64()));
        let mut normals = |sigma: f64, offset: f64| -> Vec<f64> {
            (0..steps)
                .map(|_| {
                    let (u1, u2) = (rng.next_f64(), rng.next_f64());
                    offset
                        + sigma * (-2.0 * (-u1).ln_1p()).sqrt() * (std::f64::consts::TAU * u2).cos()
                })
                .collect()
        };
        let seat = normals(spec.acceleration_sigma, spec.acceleration_bias * s_seat);
        let cab = normals(spec.acceleration_sigma, spec.acceleration_bias * s_cab);
        let stroke = normals(spec.stroke_sigma, 0.0);
        SensorNoise {
            seat_acceleration: seat,
            cab_acceleration: cab,
            stroke,
        }
    }
}
