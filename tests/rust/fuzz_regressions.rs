//! The shrunk cases the API fuzz (`fuzz_api.rs`) found, each a named test: they run on every
//! `cargo test`, whatever seed the fuzz draws.

#[path = "abi.rs"]
mod abi;

use abi::{ERROR, Fmu, OK};

/// Regression (seed 20261217, shrunk): `preset = paper` with an on-off law commanded the paper's
/// 3 A while `I_max` read the tuned bound. The bound in use reads 3 and holds.
#[test]
fn paper_preset_reads_the_current_bound_it_uses() {
    let fmu = Fmu::load("SeatController");
    let i = fmu.running("paper-on-off", |i| {
        i.set_value("preset", export::ssp::Value::Enumeration("paper"));
        i.set_value("strategy", export::ssp::Value::Enumeration("skyhook"));
    });
    let (s, bound) = i.get_real(&[fmu.vr("I_max_in_use")]);
    i.ok(s, "fmi2GetReal(I_max_in_use)");
    assert_eq!(bound, [3.0]);
    let (inputs, current) = (fmu.inputs(), fmu.vr("current"));
    let mut peak = 0.0_f64;
    for k in 0..200 {
        let t = k as f64 * 1e-3;
        let wave: Vec<f64> = (0..inputs.len())
            .map(|n| (40.0 * t + n as f64).sin())
            .collect();
        i.ok(i.set_real(&inputs, &wave), "fmi2SetReal(inputs)");
        i.ok(i.step(t, 1e-3), "fmi2DoStep");
        let (s, c) = i.get_real(&[current]);
        i.ok(s, "fmi2GetReal(current)");
        assert!((0.0..=3.0).contains(&c[0]), "step {k}: current {}", c[0]);
        peak = peak.max(c[0]);
    }
    assert_eq!(peak, 3.0, "the on current is the paper's bound");
}

/// Regression (seed 20261217, shrunk): an MRDamper state with the Bouc–Wen variable edited far
/// outside its bound passed the checksum, was restored with fmi2OK and stepped to a force of
/// −∞. Restoring it is refused, naming `z`, and the instance keeps its state.
#[test]
fn edited_unreachable_damper_state_is_refused() {
    let fmu = Fmu::load("MRDamper");
    let stroke = 0.0123;
    let i = fmu.running("edited-z", |i| {
        i.ok(
            i.set_real(&[fmu.vr("stroke")], &[stroke]),
            "fmi2SetReal(stroke)",
        );
    });
    let before = i.outputs();
    let original = i.snapshot();
    // At the equilibrium start y (mm) is the stroke and z, the next field of the state, is 0.
    let at = original
        .windows(16)
        .position(|w| {
            let y = f64::from_le_bytes(w[..8].try_into().unwrap());
            (y - stroke * 1e3).abs() < 1e-9 && w[8..] == [0; 8]
        })
        .expect("y, z in the serialized state");
    let edited = abi::with_checksum(original.clone(), |b| {
        b[at + 8..at + 16].copy_from_slice(&1e30_f64.to_le_bytes());
    });
    let (s, mut state) = i.deserialize(&edited);
    if s == OK {
        let set = i.set_state(state);
        assert_eq!(set, ERROR, "an unreachable z was restored");
        i.ok(i.free_state(&mut state), "fmi2FreeFMUstate");
    } else {
        assert_eq!(s, ERROR);
    }
    let message = i.last_message();
    assert!(message.contains("z = 1"), "{message}");
    assert_eq!(i.outputs(), before, "a refused state changed the instance");
}

/// Regression (seed 31415926, shrunk): five bytes edited in a running SeatCab state (checksum
/// recomputed, as `checksummed_edited_states` makes them) gave parameters whose exact
/// discretisation made nalgebra's matrix exponential panic (a singular Padé denominator): the
/// next fmi2DoStep was fmi2Fatal. The state is refused, or restored and its step refused or
/// finite; never fmi2Fatal.
#[test]
fn seatcab_state_edited_into_a_singular_exponential_is_not_fatal() {
    let fmu = Fmu::load("SeatCab");
    let i = fmu.running("SeatCab-edited", |_| {});
    for k in 0..5 {
        i.ok(i.step(k as f64 * 1e-3, 1e-3), "fmi2DoStep");
    }
    let original = i.snapshot();
    let header_len = 12 + u16::from_le_bytes([original[10], original[11]]) as usize;
    let edits: [(usize, u8); 5] = [
        (12622069762489055213, 5),
        (17048121792898256143, 89),
        (1248723475843969646, 76),
        (10207571718688241895, 70),
        (16242832341170927306, 242),
    ];
    let edited = abi::with_checksum(original, |body| {
        let n = body.len() - header_len;
        for (at, byte) in edits {
            body[header_len + at % n] = byte;
        }
    });
    let (s, mut state) = i.deserialize(&edited);
    if s != OK {
        assert_eq!(s, ERROR, "{}", i.last_message());
        return;
    }
    let set = i.set_state(state);
    i.ok(i.free_state(&mut state), "fmi2FreeFMUstate");
    if set != OK {
        assert_eq!(set, ERROR, "{}", i.last_message());
        return;
    }
    let step = i.step(5e-3, 1e-3);
    assert!(
        step == OK || step == ERROR,
        "fmi2DoStep {step}: {}",
        i.last_message()
    );
    if step == OK {
        assert!(i.outputs().iter().all(|x| x.is_finite()));
    }
}
