//! Cost of `SeatController::step`: ns per call for strategy 5 (ADRC + an 81-rule ANFIS with
//! random parameters, built with `anfis::Anfis::new`) and strategy 6 (ADRC + exact inverse),
//! with strategy 0 as the floor (filter, observer, law and limiter only).
//!
//! `cargo run --release -p seat-controller --example controller_bench`
//!
//! Targets: < 1 µs (strategy 5), < 10 µs (strategy 6). Best of seven 20 s runs at 1 ms
//! communication steps on a 1.3 Hz + 4.1 Hz seat motion over a 0.9 Hz cab motion, with the
//! Kalman filter on (noise variances set, so its update is not the pass-through).

use seat_controller::{
    ControllerParams, KalmanParams, Measurements, Preset, SeatController, Strategy,
};
use std::f64::consts::TAU;
use std::hint::black_box;
use std::time::Instant;

const H: f64 = 1e-3;
const STEPS: usize = 20_000;
const REPEATS: usize = 7;

#[path = "../support/random_anfis.rs"]
mod support;
use support::random_anfis;

fn motion(t: f64) -> Measurements {
    let (w1, w2, w3) = (TAU * 1.3, TAU * 4.1, TAU * 0.9);
    let zs = 0.01 * (w1 * t).sin() + 0.003 * (w2 * t).sin();
    let vs = 0.01 * w1 * (w1 * t).cos() + 0.003 * w2 * (w2 * t).cos();
    let a_s = -0.01 * w1 * w1 * (w1 * t).sin() - 0.003 * w2 * w2 * (w2 * t).sin();
    let (zc, vc) = (
        0.02 * (w3 * t + 0.4).sin(),
        0.02 * w3 * (w3 * t + 0.4).cos(),
    );
    Measurements {
        seat_displacement: zs,
        seat_velocity: vs,
        seat_acceleration: a_s,
        stroke: zs - zc,
        stroke_velocity: vs - vc,
        cab_acceleration: 0.0,
    }
}

fn main() {
    let inputs: Vec<Measurements> = (0..STEPS).map(|k| motion(k as f64 * H)).collect();
    println!(
        "strategy                                  ns/step (best of {REPEATS})   mean current [A]"
    );
    for (preset, strategy, name) in [
        (
            Preset::Paper,
            Strategy::PassiveSoft,
            "0 passive soft (floor)",
        ),
        (
            Preset::Paper,
            Strategy::AdrcIcsaAnfis,
            "5 ADRC + ICSA-ANFIS, paper (random)",
        ),
        (
            Preset::Tuned,
            Strategy::AdrcIcsaAnfis,
            "5 ADRC + ICSA-ANFIS, tuned (random)",
        ),
        (
            Preset::Paper,
            Strategy::AdrcExact,
            "6 ADRC + exact inverse, paper",
        ),
        (
            Preset::Tuned,
            Strategy::AdrcExact,
            "6 ADRC + exact inverse, tuned",
        ),
        (Preset::Tuned, Strategy::ShAdd, "8 mixed skyhook-ADD"),
        (Preset::Tuned, Strategy::LqrClipped, "9 clipped-optimal LQR"),
    ] {
        let p = ControllerParams {
            strategy,
            kalman: KalmanParams {
                r_x: 1e-8,
                r_v: 1e-4,
                r_a: 1e-2,
                ..ControllerParams::DEFAULTS.kalman
            },
            ..ControllerParams::with(preset, strategy)
        };
        let mut best = f64::INFINITY;
        let mut mean_current = 0.0;
        for _ in 0..REPEATS {
            let mut c = SeatController::new(p, Some(random_anfis(1))).expect("valid parameters");
            let mut sum = 0.0;
            let start = Instant::now();
            for m in &inputs {
                sum += c.step(black_box(m), H).expect("valid step").current;
            }
            let ns = start.elapsed().as_secs_f64() * 1e9 / STEPS as f64;
            best = best.min(ns);
            mean_current = black_box(sum) / STEPS as f64;
        }
        println!("{name:32} {best:10.0} {mean_current:22.3}");
    }
}
