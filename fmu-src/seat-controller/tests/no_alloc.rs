//! `SeatController::step` does not allocate, in any strategy and on the warning paths (the
//! FMU calls it every communication step).

use anfis::{Anfis, InputRange, Scaling, Structure};
use seat_controller::{
    Choice, ControllerParams, Measurements, Preset, SeatController, SensingParams, Sensors,
    Strategy,
};

#[path = "../../mr-damper/support/counting_alloc.rs"]
mod counting_alloc;
use counting_alloc::allocations;

/// An 81-rule model with smooth, varying parameters (the values do not matter here).
fn anfis() -> Anfis {
    let s = Structure::paper();
    let ranges = [(-0.025, 0.025), (-0.6, 0.6), (-1500.0, 1500.0), (0.0, 3.0)];
    let scaling = Scaling::new(ranges.map(|(min, max)| InputRange { min, max }).to_vec());
    let mut antecedents: Vec<f64> = (0..s.n_mfs())
        .map(|k| -10.0 + 10.0 * (k % 3) as f64)
        .collect();
    antecedents.extend((0..s.n_mfs()).map(|k| 4.0 + (k % 5) as f64 * 0.5));
    let consequents = (0..s.n_consequents())
        .map(|k| {
            if k % 5 == 4 {
                1.5
            } else {
                0.01 * ((k % 7) as f64 - 3.0)
            }
        })
        .collect();
    Anfis::new(s, scaling, antecedents, consequents).unwrap()
}

/// A policy of `mpc_anfis` (the 6 plant states, 2 MFs each) with varying parameters.
fn policy() -> Anfis {
    let s = Structure::new(6, 2).unwrap();
    let scaling = Scaling::new(vec![
        InputRange {
            min: -0.5,
            max: 0.5
        };
        6
    ]);
    let mut antecedents: Vec<f64> = (0..s.n_mfs())
        .map(|k| -5.0 + 10.0 * (k % 2) as f64)
        .collect();
    antecedents.extend((0..s.n_mfs()).map(|k| 4.0 + (k % 3) as f64));
    let consequents = (0..s.n_consequents())
        .map(|k| 0.05 * ((k % 9) as f64 - 4.0))
        .collect();
    Anfis::new(s, scaling, antecedents, consequents).unwrap()
}

#[test]
fn step_does_not_allocate() {
    let realistic = SensingParams {
        sensors: Sensors::Realistic,
        cab_accelerometer: true,
        ..ControllerParams::DEFAULTS.sensing
    };
    let cases = Strategy::ALL.iter().flat_map(|&strategy| {
        [Preset::Paper, Preset::Tuned].map(|preset| ControllerParams::with(preset, strategy))
    });
    for p in cases.chain([ControllerParams {
        sensing: realistic,
        ..ControllerParams::start()
    }]) {
        let strategy = p.strategy;
        let model = if strategy == Strategy::MpcAnfis {
            policy()
        } else {
            anfis()
        };
        let mut c = SeatController::new(p, Some(model)).unwrap();
        let before = allocations();
        let mut sum = 0.0;
        for k in 0..2000 {
            let t = k as f64 * 1e-3;
            let w = std::f64::consts::TAU * 1.7;
            let mut m = Measurements {
                seat_displacement: 0.01 * (w * t).sin(),
                seat_velocity: 0.01 * w * (w * t).cos(),
                seat_acceleration: -0.01 * w * w * (w * t).sin(),
                stroke: 0.015 * (w * t + 1.0).sin(),
                stroke_velocity: 0.015 * w * (w * t + 1.0).cos(),
                cab_acceleration: 0.02 * (w * t).cos(),
            };
            if k % 100 == 7 {
                m.stroke = f64::NAN; // the warning path
            }
            if k % 100 == 9 {
                m.seat_acceleration = f64::MAX / 4.0; // the overflow path
            }
            let h = if k % 5 == 0 { 5e-4 } else { 1e-3 };
            let out = c.step(&m, h).unwrap();
            sum += out.current;
            assert!(c.step(&m, -1.0).is_err());
        }
        assert!(sum.is_finite());
        assert_eq!(allocations(), before, "{strategy:?}");
    }
}
