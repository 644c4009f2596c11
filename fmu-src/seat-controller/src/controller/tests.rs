use super::*;
use crate::choice::Choice;
use crate::laws::lqr::Lqr;
use crate::laws::on_off::{Motion, OnOff, clipped_optimal};
use crate::params::{KalmanParams, ParamError, Preset};
use crate::strategy::Strategy;
use anfis::{InputRange, Scaling, Structure};
use mr_damper::DamperParams;
use proptest::prelude::*;
use std::f64::consts::TAU;

#[path = "../../support/random_anfis.rs"]
mod support;
use support::{random_anfis, random_policy};

/// The values of `preset` with strategy `strategy`, written as such (`preset = none`), so that a
/// test's changes to them stick.
fn written(preset: Preset, strategy: Strategy) -> ControllerParams {
    ControllerParams {
        preset: Preset::None,
        ..ControllerParams::with(preset, strategy).in_use()
    }
}

/// The paper preset with strategy `code`.
fn params(code: i32) -> ControllerParams {
    written(Preset::Paper, Strategy::from_code(code).unwrap())
}

fn controller(p: ControllerParams) -> SeatController {
    let model = if p.strategy == Strategy::MpcAnfis {
        random_policy(1)
    } else {
        random_anfis(1)
    };
    SeatController::new(p, Some(model)).unwrap()
}

/// Seat and cab on sinusoids; the measurements at time `t`.
fn motion(t: f64) -> Measurements {
    let (w1, w2, w3) = (TAU * 1.3, TAU * 4.1, TAU * 0.9);
    let zs = 0.01 * (w1 * t).sin() + 0.003 * (w2 * t).sin();
    let vs = 0.01 * w1 * (w1 * t).cos() + 0.003 * w2 * (w2 * t).cos();
    let a_s = -0.01 * w1 * w1 * (w1 * t).sin() - 0.003 * w2 * w2 * (w2 * t).sin();
    let zc = 0.02 * (w3 * t + 0.4).sin();
    let vc = 0.02 * w3 * (w3 * t + 0.4).cos();
    Measurements {
        seat_displacement: zs,
        seat_velocity: vs,
        seat_acceleration: a_s,
        stroke: zs - zc,
        stroke_velocity: vs - vc,
        cab_acceleration: -0.02 * w3 * w3 * (w3 * t + 0.4).sin(),
    }
}

/// Alternating communication steps, to exercise the per-`h` caches.
fn step_size(k: usize) -> f64 {
    if k.is_multiple_of(3) { 5e-4 } else { 1e-3 }
}

fn all_outputs(c: &mut SeatController, ks: std::ops::Range<usize>) -> Vec<Output> {
    let mut t = 0.0;
    let mut out = Vec::new();
    for k in 0..ks.end {
        if k >= ks.start {
            out.push(c.step(&motion(t), step_size(k)).unwrap());
        }
        t += step_size(k);
    }
    out
}

#[test]
fn construction_errors_are_named() {
    for strategy in [3, 4, 5] {
        let err = SeatController::new(params(strategy), None).unwrap_err();
        assert_eq!(
            err,
            ControllerError::MissingInverse {
                strategy: Strategy::from_code(strategy).unwrap()
            }
        );
        assert!(err.to_string().contains("needs an ANFIS inverse model"));
    }
    for strategy in [0, 1, 2, 6, 7, 8, 9] {
        assert!(SeatController::new(params(strategy), None).is_ok());
    }
    let three = Anfis::new(
        Structure::new(3, 2).unwrap(),
        Scaling::new(vec![InputRange { min: 0.0, max: 1.0 }; 3]),
        [vec![0.0; 6], vec![1.0; 6]].concat(),
        vec![0.0; 8 * 4],
    )
    .unwrap();
    let err = SeatController::new(params(5), Some(three)).unwrap_err();
    assert_eq!(err, ControllerError::InverseInputs { found: 3 });
    assert!(err.to_string().contains("has 3 inputs"));
    let err = SeatController::new(
        ControllerParams {
            omega_o: -1.0,
            ..params(6)
        },
        None,
    );
    assert!(matches!(
        err,
        Err(ControllerError::Params(ParamError::OutOfRange {
            field: "omega_o",
            ..
        }))
    ));
}

#[test]
fn noise_free_filter_equals_the_unfiltered_path() {
    for strategy in 0..=9 {
        let mut filtered = controller(params(strategy));
        let mut raw = controller(params(strategy));
        let mut t = 0.0;
        for k in 0..2000 {
            let (m, h) = (motion(t), step_size(k));
            let a = filtered.step(&m, h).unwrap();
            let b = raw.step_unfiltered(&m, h);
            for (x, y) in [
                (a.current, b.current),
                (a.force_demand, b.force_demand),
                (a.force_command, b.force_command),
                (a.disturbance_estimate, b.disturbance_estimate),
            ] {
                assert!(
                    (x - y).abs() <= 1e-9,
                    "strategy {strategy}, step {k}: {x} vs {y}"
                );
            }
            t += h;
        }
    }
    // With noise on the measurement and its variance set, the filter does act (so the
    // comparison above can fail): ±1 mm alternating on the seat displacement.
    let noisy = ControllerParams {
        kalman: KalmanParams {
            r_x: 1e-6,
            ..ControllerParams::DEFAULTS.kalman
        },
        ..params(6)
    };
    let (mut a, mut b) = (controller(noisy), controller(noisy));
    let mut t = 0.0;
    let mut largest = 0.0f64;
    for k in 0..200 {
        let mut m = motion(t);
        m.seat_displacement += if k % 2 == 0 { 1e-3 } else { -1e-3 };
        let h = step_size(k);
        let d = a.step(&m, h).unwrap().force_command - b.step_unfiltered(&m, h).force_command;
        largest = largest.max(d.abs());
        t += h;
    }
    assert!(largest > 1.0, "{largest}");
}

#[test]
fn invalid_step_size_is_an_error_and_changes_nothing() {
    let mut c = controller(params(6));
    all_outputs(&mut c, 0..50);
    let before = c.state();
    for h in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        let err = c.step(&motion(0.05), h).unwrap_err();
        assert!(matches!(err, StepError::InvalidStepSize { h: e } if e.to_bits() == h.to_bits()));
        assert_eq!(c.state(), before);
    }
}

#[test]
fn non_finite_measurements_hold_and_warn_and_a_burst_is_one_long_step() {
    for strategy in [2, 5, 6] {
        let mut c = controller(params(strategy));
        let mut t = 0.0;
        let mut last = None;
        for k in 0..100 {
            last = Some(c.step(&motion(t), step_size(k)).unwrap());
            t += step_size(k);
        }
        let last = last.unwrap();
        let before = c.state();
        // The same history with the burst replaced by one long step.
        let mut reference = controller(params(strategy));
        let mut tr = 0.0;
        for k in 0..99 {
            reference.step(&motion(tr), step_size(k)).unwrap();
            tr += step_size(k);
        }
        let mut long = step_size(99);

        let bad = [
            ("seat_velocity", f64::NAN),
            ("stroke", f64::INFINITY),
            ("seat_acceleration", f64::NEG_INFINITY),
        ];
        for (j, (field, value)) in bad.into_iter().enumerate() {
            let mut m = motion(t);
            match field {
                "seat_velocity" => m.seat_velocity = value,
                "stroke" => m.stroke = value,
                _ => m.seat_acceleration = value,
            }
            let h = step_size(100 + j);
            let out = c.step(&m, h).unwrap();
            assert_eq!(out.current, last.current);
            assert_eq!(out.force_demand, last.force_demand);
            assert_eq!(out.disturbance_estimate, last.disturbance_estimate);
            let w = out.warning.expect("a warning");
            assert!(matches!(w, Warning::NonFiniteMeasurement { field: f, .. } if f == field));
            assert!(w.to_string().contains(field));
            assert_eq!(c.state().estimates, before.estimates);
            t += h;
            long += h;
        }
        reference.step(&motion(tr), long).unwrap();
        let after = c.step(&motion(t), step_size(103)).unwrap();
        assert_eq!(after.warning, None);
        assert!(after.current.is_finite() && (0.0..=3.0).contains(&after.current));
        let expected = reference.step(&motion(t), step_size(103)).unwrap();
        // The same step, but for the running count of held samples.
        assert_eq!(after.warnings, expected.warnings + 3);
        assert_eq!(
            Output {
                warnings: 0,
                ..after
            },
            Output {
                warnings: 0,
                ..expected
            }
        );
    }
    // Bad from the very first call: 0 A until the first good measurement.
    let mut c = controller(params(5));
    let m = Measurements {
        seat_displacement: f64::NAN,
        ..motion(0.0)
    };
    let out = c.step(&m, 1e-3).unwrap();
    assert_eq!((out.current, out.force_demand), (0.0, 0.0));
    assert!(out.warning.is_some());
    assert_eq!(c.step(&motion(1e-3), 1e-3).unwrap().warning, None);
}

#[test]
fn overflowing_measurements_hold_and_warn() {
    for strategy in 0..=9 {
        let mut c = controller(params(strategy));
        let outs = all_outputs(&mut c, 0..20);
        let before = c.state();
        let m = Measurements {
            seat_displacement: f64::MAX / 4.0,
            ..motion(0.02)
        };
        let out = c.step(&m, 1e-3).unwrap();
        assert!(
            matches!(out.warning, Some(Warning::NonFiniteResult { .. })),
            "strategy {strategy}: {:?}",
            out.warning
        );
        assert_eq!(out.current, outs.last().unwrap().current);
        assert_eq!(c.state().estimates, before.estimates);
        assert_eq!(c.state().damper, before.damper);
    }
}

#[test]
fn save_and_restore_continue_bit_exactly() {
    for strategy in [0, 2, 5, 6] {
        let mut a = controller(params(strategy));
        let mut t = 0.0;
        for k in 0..300 {
            a.step(&motion(t), step_size(k)).unwrap();
            t += step_size(k);
        }
        let json = serde_json::to_string(&a.state()).unwrap();
        let mut b = controller(params(strategy));
        b.set_state(serde_json::from_str(&json).unwrap()).unwrap();
        assert_eq!(b.state(), a.state());
        for k in 300..600 {
            let (m, h) = (motion(t), step_size(k));
            assert_eq!(a.step(&m, h).unwrap(), b.step(&m, h).unwrap());
            t += h;
        }
        // Reset is a fresh start.
        a.reset();
        let fresh = controller(params(strategy));
        assert_eq!(a.state(), fresh.state());
    }
}

#[test]
fn a_step_rolled_back_to_its_checkpoint_is_as_if_never_taken() {
    // Every strategy, the MPC (its memory is the longest) and the exact inverse (its damper copy)
    // among them; the sample stepped ahead is another than the one committed.
    for strategy in Strategy::ALL.iter().copied() {
        let p = written(Preset::Tuned, strategy);
        let (mut a, mut b) = (controller(p), controller(p));
        let mut t = 0.0;
        for k in 0..400 {
            let (m, h) = (motion(t), step_size(k));
            if k % 7 == 3 {
                b.checkpoint();
                let odd = Measurements {
                    seat_acceleration: m.seat_acceleration + 3.0,
                    stroke_velocity: -m.stroke_velocity,
                    ..m
                };
                b.step(&odd, h).unwrap();
                assert_eq!(b.checkpointed(), a.state(), "{strategy:?} at step {k}");
                b.roll_back();
                assert_eq!(b.state(), a.state(), "{strategy:?} at step {k}");
            }
            assert_eq!(a.step(&m, h).unwrap(), b.step(&m, h).unwrap());
            t += h;
        }
    }
}

#[test]
fn corrupt_states_are_refused_by_name() {
    let mut c = controller(params(6));
    all_outputs(&mut c, 0..10);
    let good = c.state();
    let mut s = good.clone();
    s.estimates.as_mut().unwrap().leso[2] = f64::NAN;
    assert!(matches!(
        c.set_state(s),
        Err(StateError::NonFinite {
            field: "estimates.leso.z3",
            ..
        })
    ));
    let mut s = good.clone();
    s.current = 4.0;
    assert!(matches!(
        c.set_state(s),
        Err(StateError::OutOfRange {
            field: "current",
            ..
        })
    ));
    let mut s = good.clone();
    s.elapsed = -1.0;
    assert!(matches!(
        c.set_state(s),
        Err(StateError::OutOfRange {
            field: "elapsed",
            ..
        })
    ));
    let mut s = good.clone();
    s.damper.h_next = Some(0.0);
    assert!(matches!(
        c.set_state(s),
        Err(StateError::OutOfRange {
            field: "damper.h_next",
            ..
        })
    ));
    assert_eq!(c.state(), good);
}

#[test]
fn passive_and_skyhook_currents() {
    let i_passive = 1.7;
    let p = |s| ControllerParams {
        i_passive,
        ..params(s)
    };
    let mut soft = controller(p(0));
    let mut constant = controller(p(1));
    let mut sky = controller(p(2));
    let mut t = 0.0;
    let (mut on, mut off) = (0, 0);
    for k in 0..3000 {
        let (m, h) = (motion(t), step_size(k));
        assert_eq!(soft.step(&m, h).unwrap().current, 0.0);
        let c = constant.step(&m, h).unwrap();
        assert_eq!(c.current, i_passive);
        let qs = constant
            .model
            .quasi_static_force(m.stroke, m.stroke_velocity, i_passive);
        assert_eq!(c.force_demand, qs);
        let s = sky.step(&m, h).unwrap().current;
        if m.seat_velocity * m.stroke_velocity > 0.0 {
            assert_eq!(s, 3.0);
            on += 1;
        } else {
            assert_eq!(s, 0.0);
            off += 1;
        }
        t += h;
    }
    assert!(on > 300 && off > 300, "{on} on, {off} off");
}

#[test]
fn exact_inverse_meets_feasible_demands_of_the_running_controller() {
    let mut c = controller(params(6));
    let mut t = 0.0;
    let mut met = 0;
    for k in 0..3000 {
        let (m, h) = (motion(t), step_size(k));
        // The damper-model copy as the step will see it: advanced over the elapsed time.
        let mut model = c.model.clone();
        if let Some(e) = &c.state.estimates {
            model
                .step(
                    e.stroke,
                    e.stroke_velocity,
                    c.state.current,
                    c.state.elapsed,
                )
                .unwrap();
        }
        let out = c.step(&m, h).unwrap();
        let (x, v) = (m.stroke, m.stroke_velocity);
        let (f0, f3) = (model.force(x, v, 0.0), model.force(x, v, 3.0));
        let reachable = (0..=300)
            .map(|j| model.force(x, v, f64::from(j) * 0.01))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), f| {
                (a.min(f), b.max(f))
            });
        if out.force_demand > reachable.0 && out.force_demand < reachable.1 {
            let got = model.force(x, v, out.current);
            assert!(
                (got - out.force_demand).abs() < 0.5,
                "step {k}: F(I_cmd) = {got}, demand {}",
                out.force_demand
            );
            met += 1;
        } else if f0.min(f3) == reachable.0 && f0.max(f3) == reachable.1 {
            // Monotone and out of reach: the nearer end.
            let end = if (f0 - out.force_demand).abs() <= (f3 - out.force_demand).abs() {
                0.0
            } else {
                3.0
            };
            assert_eq!(out.current, end, "step {k}");
        }
        t += h;
    }
    assert!(met > 300, "{met} feasible demands");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn commands_stay_feasible(
        strategy in 0i32..=9,
        seq in prop::collection::vec(
            (-0.05f64..0.05, -1.0f64..1.0, -50.0f64..50.0, -0.04f64..0.04, -1.0f64..1.0),
            1..40,
        ),
    ) {
        let mut c = controller(params(strategy));
        for (zs, vs, a_s, x, v) in seq {
            let m = Measurements {
                seat_displacement: zs,
                seat_velocity: vs,
                seat_acceleration: a_s,
                stroke: x,
                stroke_velocity: v,
                cab_acceleration: 0.0,
            };
            let out = c.step(&m, 1e-3).unwrap();
            prop_assert!(out.warning.is_none());
            prop_assert!((0.0..=3.0).contains(&out.current));
            let (lo, hi) = c.model.force_bounds(x, v);
            let slack = 1e-9 * (1.0 + lo.abs().max(hi.abs()));
            prop_assert!(out.force_demand >= lo - slack && out.force_demand <= hi + slack);
            // The commanded current asks for a force inside the feasible set.
            let asked = c.model.quasi_static_force(x, v, out.current);
            prop_assert!(asked >= lo - slack && asked <= hi + slack);
        }
    }
}

/// Seat (mass `m_s`, spring `k_s`) above a cab moving on a 2 Hz + 5.5 Hz sinusoid, the MR
/// damper model between them: returns the rms seat acceleration over the last half.
fn semi_active_seat(p: ControllerParams) -> f64 {
    let (m_s, k_s, h, sub) = (10.0, 13_160.0, 1e-3, 10);
    let mut c = controller(p);
    let mut plant =
        MrDamper::new(DamperParams::PAPER, SolverSettings::default()).expect("valid damper");
    let cab = |t: f64| {
        let (w1, w2) = (TAU * 2.0, TAU * 5.5);
        (
            0.01 * (w1 * t).sin() + 0.004 * (w2 * t).sin(),
            0.01 * w1 * (w1 * t).cos() + 0.004 * w2 * (w2 * t).cos(),
        )
    };
    let (mut zs, mut vs) = (0.0, 0.0);
    let mut acc = 0.0;
    let (mut sum_sq, mut n) = (0.0, 0);
    let steps = 6000;
    for k in 0..steps {
        let t = k as f64 * h;
        let (zc, vc) = cab(t);
        let m = Measurements {
            seat_displacement: zs,
            seat_velocity: vs,
            seat_acceleration: acc,
            stroke: zs - zc,
            stroke_velocity: vs - vc,
            cab_acceleration: 0.0,
        };
        let i = c.step(&m, h).unwrap().current;
        // Semi-implicit Euler substeps for the seat, the damper model over each substep.
        for j in 0..sub {
            let ts = t + j as f64 * h / f64::from(sub);
            let (zc, vc) = cab(ts);
            let (x, v) = (zs - zc, vs - vc);
            let f = plant.force(x, v, i);
            acc = (-k_s * x - f) / m_s;
            plant.step(x, v, i, h / f64::from(sub)).unwrap();
            vs += acc * h / f64::from(sub);
            zs += vs * h / f64::from(sub);
        }
        if k >= steps / 2 {
            sum_sq += acc * acc;
            n += 1;
        }
    }
    (sum_sq / f64::from(n)).sqrt()
}

#[test]
fn semi_active_loop_needs_the_right_sign_of_b0() {
    let right = semi_active_seat(params(6));
    let flipped = semi_active_seat(ControllerParams {
        b0: 0.1,
        ..params(6)
    });
    let soft = semi_active_seat(params(0));
    let hard = semi_active_seat(ControllerParams {
        i_passive: 3.0,
        ..params(1)
    });
    eprintln!("rms seat acceleration: ADRC {right}, flipped b0 {flipped}, 0 A {soft}, 3 A {hard}");
    assert!(flipped > 1.5 * right, "flipped {flipped} vs right {right}");
}

/// The tuned preset with strategy `strategy`.
fn tuned(strategy: Strategy) -> ControllerParams {
    written(Preset::Tuned, strategy)
}

#[test]
fn saturation_aware_demands_at_a_bound_command_that_bounds_current() {
    for strategy in [Strategy::AdrcIcsaAnfis, Strategy::AdrcExact] {
        let mut c = controller(tuned(strategy));
        let (mut at_max, mut at_zero, mut inside) = (0, 0, 0);
        let mut t = 0.0;
        for k in 0..3000 {
            let (m, h) = (motion(t), step_size(k));
            let out = c.step(&m, h).unwrap();
            let (x, v) = (m.stroke, m.stroke_velocity);
            let (f_off, f_on) = (
                c.model.quasi_static_force(x, v, 0.0),
                c.model.quasi_static_force(x, v, c.params.i_max),
            );
            if out.force_command != out.force_demand && f_off != f_on {
                // Clipped: the demand sits on a bound, and the current is that bound's.
                let near = |f: f64| (out.force_demand - f).abs() <= 1e-9 * (1.0 + f.abs());
                if near(f_on) {
                    assert_eq!(out.current, c.params.i_max, "{strategy:?} step {k}");
                    at_max += 1;
                } else {
                    assert!(near(f_off), "{} vs {f_off}", out.force_demand);
                    assert_eq!(out.current, 0.0, "{strategy:?} step {k}");
                    at_zero += 1;
                }
            } else {
                inside += 1;
            }
            t += h;
        }
        eprintln!("{strategy:?}: {at_max} at I_max, {at_zero} at 0 A, {inside} inside");
        assert!(at_max > 100 && at_zero > 100 && inside > 100);
    }
}

#[test]
fn saturation_aware_anfis_is_asked_only_inside_its_training_ranges() {
    // A model trained on a narrow band: asked outside it, the clamped inputs give the value
    // at the band's edge.
    let mut p = tuned(Strategy::AdrcIcsaAnfis);
    p.k_d = 3.0; // small commands: mostly inside the feasible band
    let narrow = support::random_anfis(3);
    let ranges = narrow.scaling().ranges().to_vec();
    let mut c = SeatController::new(p, Some(narrow.clone())).unwrap();
    let mut paper = SeatController::new(
        ControllerParams {
            saturation_aware: false,
            ..p
        },
        Some(narrow.clone()),
    )
    .unwrap();
    let mut t = 0.0;
    let mut differ = 0;
    for k in 0..2000 {
        let (m, h) = (motion(t), step_size(k));
        let i_prev = c.state.current;
        let out = c.step(&m, h).unwrap();
        let _ = paper.step(&m, h).unwrap();
        if out.force_command == out.force_demand {
            let raw = [m.stroke, m.stroke_velocity, out.force_demand, i_prev];
            let clamped: Vec<f64> = raw
                .iter()
                .zip(&ranges)
                .map(|(u, r)| u.clamp(r.min, r.max))
                .collect();
            assert_eq!(out.current, narrow.eval(&clamped).clamp(0.0, 3.0));
            differ += usize::from(clamped.as_slice() != raw.as_slice());
        }
        t += h;
    }
    assert!(differ > 0, "the motion never left the training ranges");
}

#[test]
fn washout_reference_ignores_a_constant_seat_offset() {
    // A seat held 20 mm off its equilibrium, at rest: the paper (r = 0) keeps pushing back;
    // with the washout the position term fades.
    let offset = Measurements {
        seat_displacement: 0.02,
        ..Measurements::default()
    };
    let command_after = |reference| {
        let p = ControllerParams {
            strategy: Strategy::AdrcExact,
            reference,
            k_p: 400.0,
            washout_cutoff: 2.0,
            ..written(Preset::Paper, Strategy::AdrcExact)
        };
        let mut c = controller(p);
        let mut last = 0.0;
        for _ in 0..6000 {
            last = c.step(&offset, 1e-3).unwrap().force_command;
        }
        last
    };
    let paper = command_after(Reference::Zero);
    let washout = command_after(Reference::Washout);
    eprintln!("force command after 6 s: r = 0 {paper} N, washout {washout} N");
    assert!(paper.abs() > 50.0, "{paper}");
    assert!(washout.abs() < 1e-3 * paper.abs(), "{washout}");
}

#[test]
fn anchor_laws_switch_on_the_estimates() {
    let cases = [
        (Strategy::Skyhook, "skyhook"),
        (Strategy::Add, "add"),
        (Strategy::ShAdd, "sh_add"),
    ];
    for (strategy, name) in cases {
        let mut c = controller(tuned(strategy));
        let law = match strategy {
            Strategy::Skyhook => OnOff::Skyhook,
            Strategy::Add => OnOff::Add,
            _ => OnOff::ShAdd {
                crossover: c.params.sh_add_crossover,
            },
        };
        let mut t = 0.0;
        let mut on = 0;
        for k in 0..3000 {
            let (m, h) = (motion(t), step_size(k));
            let out = c.step(&m, h).unwrap();
            let motion = Motion {
                seat_velocity: m.seat_velocity,
                seat_acceleration: m.seat_acceleration,
                stroke_velocity: m.stroke_velocity,
            };
            let want = if law.on(&motion) { c.params.i_max } else { 0.0 };
            assert_eq!(out.current, want, "{name} step {k}");
            on += usize::from(want > 0.0);
            t += h;
        }
        assert!(on > 300 && on < 2700, "{name}: {on} of 3000 on");
    }
    // The three laws differ on this motion.
    let run = |s| {
        let mut c = controller(tuned(s));
        (0..3000)
            .map(|k| c.step(&motion(k as f64 * 1e-3), 1e-3).unwrap().current)
            .collect::<Vec<_>>()
    };
    let (sky, add, mixed) = (
        run(Strategy::Skyhook),
        run(Strategy::Add),
        run(Strategy::ShAdd),
    );
    assert!(sky != add && mixed != sky && mixed != add);
}

#[test]
fn clipped_lqr_switches_toward_the_optimal_force() {
    let p = tuned(Strategy::LqrClipped);
    let mut c = controller(p);
    let lqr = Lqr::new(&p.lqr, &p.plant).unwrap();
    let (mut on, mut t) = (0, 0.0);
    for k in 0..3000 {
        let (m, h) = (motion(t), step_size(k));
        let i_prev = c.state.current;
        let out = c.step(&m, h).unwrap();
        let d = c.state.law.values();
        let desired = lqr.force(&[d[0], d[1]], m.stroke, m.seat_velocity);
        let present = c
            .model
            .quasi_static_force(m.stroke, m.stroke_velocity, i_prev);
        let want = clipped_optimal(desired, present);
        assert_eq!(
            out.current,
            if want { c.params.i_max } else { 0.0 },
            "step {k}"
        );
        on += usize::from(want);
        t += h;
    }
    assert!(on > 100 && on < 2900, "{on} of 3000 on");
}

/// Seat and cab motion with an accelerometer bias: the measurements a realistic sensor set
/// gives (the other inputs are garbage, to show they are not read) and the truth.
fn biased_sensors(t: f64, bias: f64) -> (Measurements, Measurements) {
    let truth = motion(t);
    let m = Measurements {
        seat_displacement: f64::NAN,
        seat_velocity: f64::NAN,
        stroke_velocity: f64::NAN,
        seat_acceleration: truth.seat_acceleration + bias,
        cab_acceleration: truth.cab_acceleration + bias,
        ..truth
    };
    (m, truth)
}

#[test]
fn realistic_sensing_estimates_the_velocities_without_drift() {
    for cab_accelerometer in [false, true] {
        let p = ControllerParams {
            sensing: crate::params::SensingParams {
                sensors: crate::params::Sensors::Realistic,
                cab_accelerometer,
                ..ControllerParams::DEFAULTS.sensing
            },
            ..tuned(Strategy::Skyhook)
        };
        let mut c = controller(p);
        let (mut err_v, mut err_x_dot, mut rms_v, mut rms_x_dot, mut n) = (0.0, 0.0, 0.0, 0.0, 0);
        let h = 1e-3;
        for k in 0..30_000 {
            let t = k as f64 * h;
            let (m, truth) = biased_sensors(t, 0.25);
            let out = c.step(&m, h).unwrap();
            assert!(out.warning.is_none(), "{:?}", out.warning);
            if t > 10.0 {
                let e = c.state.estimates.unwrap().observation.estimate();
                err_v += (e.seat[1] - truth.seat_velocity).powi(2);
                err_x_dot += (e.stroke_velocity - truth.stroke_velocity).powi(2);
                rms_v += truth.seat_velocity.powi(2);
                rms_x_dot += truth.stroke_velocity.powi(2);
                n += 1;
            }
        }
        let rel_v = (err_v / rms_v).sqrt();
        let rel_x = (err_x_dot / rms_x_dot).sqrt();
        eprintln!(
            "cab accelerometer {cab_accelerometer}: relative rms error of the seat velocity {rel_v:.3}, stroke velocity {rel_x:.4} ({n} samples)"
        );
        assert!(rel_v < 0.1, "{rel_v}");
        assert!(rel_x < 0.02, "{rel_x}");
    }
}

#[test]
fn tuned_adrc_beats_the_paper_on_the_test_seat() {
    let paper = semi_active_seat(params(6));
    let tuned_ = semi_active_seat(tuned(Strategy::AdrcExact));
    eprintln!("rms seat acceleration: paper ADRC {paper}, tuned ADRC {tuned_}");
    assert!(tuned_ < paper, "{tuned_} vs {paper}");
}
