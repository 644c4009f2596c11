//! State save/restore, serde, initialisation, input continuation and the coil lag.

mod common;

use common::{multisine, sines_rate, sines_value};
use mr_damper::{DamperParams, DamperState, InputMode, MrDamper, SolverSettings};
use proptest::prelude::*;

const P: DamperParams = DamperParams::PAPER;

fn damper(params: DamperParams) -> MrDamper {
    MrDamper::new(params, SolverSettings::default()).expect("valid parameters")
}

/// Inputs `(x, v, i_cmd)` at step `k` of a 1 ms multi-sine run, with a varying step size.
fn inputs(k: usize) -> (f64, f64, f64, f64) {
    let comps = multisine(3, 5, 0.5, 5.0, 0.02);
    let t = k as f64 * 1e-3;
    let h = if k % 7 == 3 { 2.5e-3 } else { 1e-3 };
    let i = 1.5 + 1.5 * (2.0 * std::f64::consts::PI * 0.7 * t).sin();
    (sines_value(&comps, t), sines_rate(&comps, t), i, h)
}

/// Runs steps `range`, returning the force bits after each.
fn run(d: &mut MrDamper, range: std::ops::Range<usize>) -> Vec<u64> {
    range
        .map(|k| {
            let (x, v, i, h) = inputs(k);
            d.step(x, v, i, h).expect("step");
            d.force(x, v, i).to_bits()
        })
        .collect()
}

#[test]
fn restored_state_continues_bit_identically() {
    for tau in [0.0, 4e-3] {
        let params = DamperParams { tau, ..P };
        let mut d = damper(params);
        d.initialize(inputs(0).0, inputs(0).2);
        run(&mut d, 0..300);
        let snapshot = d.state().clone();
        let reference = run(&mut d, 300..600);
        let end = d.state().clone();

        // Same instance, rewound.
        d.set_state(snapshot.clone());
        assert_eq!(run(&mut d, 300..600), reference);
        assert_eq!(*d.state(), end);
        // Fresh instance, restored through JSON (what the FMU's serialised state carries).
        let json = serde_json::to_string(&snapshot).unwrap();
        let mut fresh = damper(params);
        fresh.set_state(serde_json::from_str(&json).unwrap());
        assert_eq!(run(&mut fresh, 300..600), reference);
        assert_eq!(*fresh.state(), end);
    }
}

#[test]
fn state_serde_round_trip() {
    let mut d = damper(P);
    let fresh = d.state().clone(); // no history, no step-size memory
    run(&mut d, 0..50);
    for state in [fresh, d.state().clone()] {
        let back: DamperState =
            serde_json::from_str(&serde_json::to_string(&state).unwrap()).unwrap();
        assert_eq!(back, state);
    }
    assert!(d.state().previous.is_some() && d.state().h_next.is_some());
}

#[test]
fn initialize_sets_equilibrium_without_history() {
    let mut d = damper(P);
    run(&mut d, 0..20);
    d.initialize(0.012, 5.0);
    let s = d.state();
    assert_eq!((s.y, s.z, s.i_eff), (12.0, 0.0, 3.0)); // mm, mm, A clamped to i_max
    assert_eq!((s.previous, s.h_next), (None, None));
    // At rest the force is the accumulator spring alone: k1·x = 1.26 N/mm · 12 mm.
    assert!((d.force(0.012, 0.0, 3.0) - 1.26 * 12.0).abs() < 1e-12);
    assert_eq!(*damper(P).state(), {
        let mut z = damper(P);
        z.initialize(0.0, 0.0);
        z.state().clone()
    });
}

#[test]
fn extrapolation_starts_as_hold_then_differs() {
    let mode = |m| SolverSettings {
        input_mode: m,
        ..SolverSettings::default()
    };
    let mut hold = MrDamper::new(P, mode(InputMode::Hold)).unwrap();
    let mut extra = MrDamper::new(P, mode(InputMode::Extrapolate)).unwrap();
    hold.step(0.0, 0.1, 1.0, 1e-3).unwrap();
    extra.step(0.0, 0.1, 1.0, 1e-3).unwrap();
    assert_eq!(hold.state(), extra.state());
    hold.step(1e-4, 0.2, 1.0, 1e-3).unwrap();
    extra.step(1e-4, 0.2, 1.0, 1e-3).unwrap();
    assert_ne!(hold.state().y, extra.state().y);
    // With an unchanged velocity sample the extrapolated acceleration is zero.
    let mut a = MrDamper::new(P, mode(InputMode::Hold)).unwrap();
    let mut b = MrDamper::new(P, mode(InputMode::Extrapolate)).unwrap();
    for k in 0..3 {
        let x = 1e-4 * f64::from(k);
        a.step(x, 0.1, 1.0, 1e-3).unwrap();
        b.step(x, 0.1, 1.0, 1e-3).unwrap();
    }
    assert_eq!(a.state().y, b.state().y);
}

#[test]
fn coil_lag_follows_the_exponential() {
    let tau = 0.02;
    let mut d = damper(DamperParams { tau, ..P });
    d.initialize(0.0, 0.5);
    let mut t = 0.0;
    for k in 0..80 {
        // Command 2 A for 40 steps of varying length, then 9 A (clamped to 3 A).
        let (cmd, target) = if k < 40 { (2.0, 2.0) } else { (9.0, 3.0) };
        let h = if k % 3 == 0 { 2e-3 } else { 1e-3 };
        let start = d.effective_current(cmd);
        d.step(0.0, 0.0, cmd, h).unwrap();
        t += h;
        let expected = target + (start - target) * (-h / tau).exp();
        assert!((d.state().i_eff - expected).abs() < 1e-14, "step {k}");
        // The lagged current, not the command, sets the force.
        assert_eq!(d.effective_current(cmd), d.state().i_eff);
        assert_eq!(d.force(0.0, 0.1, cmd), d.force(0.0, 0.1, 0.0));
        if k == 39 {
            let analytic = 2.0 + (0.5 - 2.0) * (-t / tau).exp();
            assert!((d.state().i_eff - analytic).abs() < 1e-13, "after 40 steps");
        }
    }
    // Without lag the clamped command acts at once, and i_eff tracks it for a later switch-on.
    let mut d = damper(P);
    assert_eq!(d.effective_current(-1.0), 0.0);
    assert_eq!(d.effective_current(4.0), 3.0);
    d.step(0.0, 0.0, 1.2, 1e-3).unwrap();
    assert_eq!(d.state().i_eff, 1.2);
    d.set_params(DamperParams { tau, ..P }).unwrap();
    assert_eq!(d.effective_current(0.0), 1.2);
    // Lowering i_max clamps the lag state where it is used.
    d.set_params(DamperParams {
        tau,
        i_max: 1.0,
        ..P
    })
    .unwrap();
    assert_eq!(d.effective_current(0.0), 1.0);
}

#[test]
fn clone_is_independent() {
    let mut a = damper(P);
    run(&mut a, 0..10);
    let mut b = a.clone();
    assert_eq!(run(&mut a, 10..20), run(&mut b, 10..20));
    b.initialize(0.0, 0.0);
    assert_ne!(a.state(), b.state());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Random finite inputs within a wide physical envelope (±0.1 m, ±2 m/s, −1…5 A,
    /// steps 0.1–20 ms, either input mode, optional lag): every step succeeds and the force
    /// stays finite.
    #[test]
    fn force_stays_finite(
        seq in prop::collection::vec(
            (-0.1f64..0.1, -2.0f64..2.0, -1.0f64..5.0, 1e-4f64..2e-2), 1..20),
        extrapolate in any::<bool>(),
        tau in prop_oneof![Just(0.0), 1e-4f64..0.05],
    ) {
        let mode = if extrapolate { InputMode::Extrapolate } else { InputMode::Hold };
        let settings = SolverSettings { input_mode: mode, ..SolverSettings::default() };
        let mut d = MrDamper::new(DamperParams { tau, ..P }, settings).unwrap();
        d.initialize(seq[0].0, seq[0].2);
        for &(x, v, i, h) in &seq {
            prop_assert!(d.force(x, v, i).is_finite());
            let r = d.step(x, v, i, h);
            prop_assert!(r.is_ok(), "{:?}", r);
            prop_assert!(d.force(x, v, i).is_finite());
            let (lo, hi) = d.force_bounds(x, v);
            prop_assert!(lo.is_finite() && hi.is_finite() && lo <= hi);
        }
    }
}

/// Every state a hard excitation visits (strokes at 1.3 m/s, steps up to 20 ms, the current
/// switching between its bounds) is one that `restore` accepts: `Z_HEADROOM` covers the
/// integrator's overshoot of the invariant set.
#[test]
fn restore_accepts_every_visited_state() {
    for h in [1e-4, 1e-3, 5e-3, 2e-2] {
        let mut d = damper(P);
        let mut probe = damper(P);
        d.initialize(0.0, 0.0);
        let mut z_peak = 0.0_f64;
        for k in 0..(4.0 / h) as usize {
            let t = k as f64 * h;
            let w = 2.0 * std::f64::consts::PI * 10.0;
            let (x, v) = (0.02 * (w * t).sin(), 0.02 * w * (w * t).cos());
            let i = if ((t * 7.0) as usize).is_multiple_of(2) {
                0.0
            } else {
                P.i_max
            };
            d.step(x, v, i, h).expect("step");
            z_peak = z_peak.max(d.state().z.abs());
            probe
                .restore(d.state().clone())
                .unwrap_or_else(|e| panic!("h = {h}, step {k}: {e}"));
        }
        let z_edge = P.z_bound();
        assert!(
            z_peak > 0.9 * z_edge,
            "h = {h}: z never neared its bound ({z_peak} of {z_edge})"
        );
    }
}

#[test]
fn restore_refuses_unreachable_states_and_keeps_the_old_one() {
    let z_edge = P.z_bound();
    let mut d = damper(P);
    d.initialize(0.01, 1.0);
    let before = d.state().clone();
    let cases = [
        (
            "z",
            DamperState {
                z: 2.0 * z_edge,
                ..before.clone()
            },
        ),
        (
            "z",
            DamperState {
                z: -1e300,
                ..before.clone()
            },
        ),
        (
            "i_eff",
            DamperState {
                i_eff: P.i_max * 1.5,
                ..before.clone()
            },
        ),
        (
            "i_eff",
            DamperState {
                i_eff: -0.1,
                ..before.clone()
            },
        ),
        (
            "y",
            DamperState {
                y: f64::NAN,
                ..before.clone()
            },
        ),
    ];
    for (field, s) in cases {
        let e = d.restore(s).expect_err(field).to_string();
        assert!(e.contains(field), "{field}: {e}");
        assert_eq!(
            *d.state(),
            before,
            "{field}: a refused state changed the damper"
        );
    }
    let edge = DamperState {
        z: -z_edge,
        ..before
    };
    d.restore(edge.clone())
        .expect("the invariant set's edge is reachable");
    assert_eq!(*d.state(), edge);
}
