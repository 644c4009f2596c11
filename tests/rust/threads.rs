//! Every packed FMU from 8 threads at once: each thread runs its own instances of all of them in
//! the closed loop (`abi::Loop`: the plant on its seeded road, the controller, the damper, wired
//! as `SeatSuspension.ssp` wires them), with its own strategy and road; the results must be
//! bit-identical to the same runs done one after another.
//! (canBeInstantiatedOnlyOncePerProcess = false: instances share nothing.)

#[path = "abi.rs"]
mod abi;

use std::sync::Barrier;

use abi::{Fmu, Loop, bits};
use export::ssp::Value;

const THREADS: usize = 8;
const STEPS: usize = 10_000;

/// The run of thread `k`: strategies 0–6 and back to 5, road seeds 0–7; it starts stepping when
/// `start` lets it (every thread at once).
fn run(fmus: &[Fmu], k: usize, tag: &str, start: &Barrier) -> Vec<Vec<u64>> {
    let strategy = [0, 1, 2, 3, 4, 5, 6, 5][k];
    let mut l = Loop::new(
        fmus,
        &format!("{tag}-{k}"),
        &[
            ("SeatController", "strategy", Value::Integer(strategy)),
            ("SeatCab", "road_seed", Value::Integer(k as i32)),
        ],
    );
    start.wait();
    bits(&l.run(STEPS))
}

#[test]
fn eight_threads_match_the_sequential_runs() {
    let fmus = Fmu::all();
    let alone = Barrier::new(1);
    let sequential: Vec<_> = (0..THREADS)
        .map(|k| run(&fmus, k, "sequential", &alone))
        .collect();
    let together = Barrier::new(THREADS);
    let parallel: Vec<_> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..THREADS)
            .map(|k| {
                let (f, b) = (&fmus, &together);
                s.spawn(move || run(f, k, "thread", b))
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for k in 0..THREADS {
        assert_eq!(
            sequential[k].len(),
            STEPS,
            "thread {k}: every step recorded"
        );
        if let Some(step) = sequential[k]
            .iter()
            .zip(&parallel[k])
            .position(|(a, b)| a != b)
        {
            panic!("thread {k}: the threaded run differs from the sequential one at step {step}");
        }
    }
    // The runs differ from each other, so a mix-up between threads would show.
    for k in 1..THREADS {
        assert_ne!(sequential[k], sequential[0], "run {k} is its own");
    }
}
