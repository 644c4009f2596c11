//! Determinism of every packed FMU in the closed loop (`abi::Loop`: the plant on its seeded road,
//! the controller, the damper, wired as `SeatSuspension.ssp` wires them): the same run twice is
//! bit-identical; FMU states taken mid-run and restored replay the rest bit-identically; and
//! serialized states deserialized into new instances continue bit-identically, also when those
//! instances were set up with other parameters (an FMU state is the complete state of the
//! instance, FMI 2.0.2 §2.1.8).

#[path = "abi.rs"]
mod abi;

use abi::{Fmu, Loop, Sample, Setting, bits};
use export::ssp::Value;

const STEPS: usize = 1000;
const MID: usize = 500;

/// Strategies with different code paths: skyhook, ADRC + ICSA-ANFIS, ADRC + exact inverse.
const STRATEGIES: [i32; 3] = [2, 5, 6];

fn settings(strategy: i32) -> [Setting; 1] {
    [("SeatController", "strategy", Value::Integer(strategy))]
}

fn assert_identical(a: &[Sample], b: &[Sample], what: &str) {
    assert_eq!(a.len(), b.len());
    if let Some(k) = bits(a).iter().zip(bits(b)).position(|(x, y)| *x != y) {
        panic!(
            "{what}: first difference at step {k}: {:?} vs {:?}",
            a[k], b[k]
        );
    }
}

#[test]
fn the_same_run_twice_is_bit_identical() {
    let fmus = Fmu::all();
    for strategy in STRATEGIES {
        let run = |n: &str| {
            let mut l = Loop::new(&fmus, n, &settings(strategy));
            (l.run(STEPS), l.spans())
        };
        let (a, spans) = run(&format!("twice-a-{strategy}"));
        let (b, _) = run(&format!("twice-b-{strategy}"));
        assert!(
            a.iter().flatten().all(|x| x.is_finite()),
            "strategy {strategy}: finite run"
        );
        // The run is not trivial: every FMU's outputs change.
        for (id, span) in spans {
            assert!(
                a.iter().any(|s| s[span.clone()] != a[0][span.clone()]),
                "strategy {strategy}: the outputs of {id} never change"
            );
        }
        assert_identical(&a, &b, &format!("strategy {strategy}: run twice"));
    }
}

#[test]
fn a_state_restored_mid_run_replays_bit_identically() {
    let fmus = Fmu::all();
    for strategy in STRATEGIES {
        let mut l = Loop::new(&fmus, &format!("replay-{strategy}"), &settings(strategy));
        l.run(MID);
        let states = l.get_states();
        let first = l.run(STEPS - MID);
        l.set_states(&states, MID);
        let replay = l.run(STEPS - MID);
        assert_identical(
            &first,
            &replay,
            &format!("strategy {strategy}: restored replay"),
        );
        // The states are kept, not consumed: a second restore replays the same again.
        l.set_states(&states, MID);
        let again = l.run(STEPS - MID);
        assert_identical(
            &first,
            &again,
            &format!("strategy {strategy}: second replay"),
        );
        l.free_states(states);
    }
}

#[test]
fn a_serialized_state_continues_bit_identically_in_new_instances() {
    let fmus = Fmu::all();
    for strategy in STRATEGIES {
        let mut l = Loop::new(&fmus, &format!("ser-{strategy}"), &settings(strategy));
        l.run(MID);
        let bytes = l.snapshots();
        let first = l.run(STEPS - MID);
        let mut fresh = Loop::new(&fmus, &format!("ser-new-{strategy}"), &settings(strategy));
        fresh.load(&bytes, MID);
        let continued = fresh.run(STEPS - MID);
        assert_identical(
            &first,
            &continued,
            &format!("strategy {strategy}: deserialized"),
        );
    }
}

/// New instances set up with other parameters (another strategy for the controller, a coil lag
/// for the damper, another road and seat spring for the plant) take the deserialized states
/// whole, parameters included.
#[test]
fn a_serialized_state_carries_the_parameters() {
    let fmus = Fmu::all();
    for strategy in STRATEGIES {
        let mut l = Loop::new(&fmus, &format!("par-{strategy}"), &settings(strategy));
        l.run(MID);
        let bytes = l.snapshots();
        let first = l.run(STEPS - MID);
        let other = if strategy == 5 { 6 } else { 5 };
        let mut fresh = Loop::new(
            &fmus,
            &format!("par-new-{strategy}"),
            &[
                settings(other)[0],
                ("MRDamper", "tau", Value::Real(0.02)),
                ("SeatCab", "road_seed", Value::Integer(7)),
                ("SeatCab", "road_class", Value::Integer(6)),
                ("SeatCab", "k_s", Value::Real(20_000.0)),
            ],
        );
        fresh.load(&bytes, MID);
        let continued = fresh.run(STEPS - MID);
        assert_identical(
            &first,
            &continued,
            &format!(
                "strategy {strategy} deserialized into instances set up with strategy {other}, \
                 another damper lag, road and seat spring"
            ),
        );
    }
}
