//! Benchmark: cost of one controller step of every strategy (tuned preset) through
//! SeatController.fmu's native ABI (SetReal of 5 measurements + GetReal + DoStep, the `fmi`
//! importer) beside `SeatController::step` called directly in Rust, in the same run, and the glue
//! (ABI step − direct step) beside the floor: the same calls on a slave that only moves values
//! (`tests/floor-fmu`, `glue.rs`). The measurements are those of the seat on a class-D road at
//! 1 m/s (`seat_cab`'s plant and road, a 1500 N s/m damper): realistic motion for the laws that
//! iterate (the MPC). Direct steps, ABI steps and the floor's are timed interleaved a chunk at a
//! time (`glue::interleaved`): the figures are medians over the chunks of statistics taken within
//! each chunk, and the mean through the ABI. Targets: glue within 100 ns of the
//! floor; the MPC's step through the ABI at most 20 µs on average and 200 µs at worst (the largest
//! single step is printed).
//!
//! `cargo run --release -p integration-tests --example controller_abi_bench [-- --quick]
//! [--strategy NAME]` (after packing the FMUs; `--quick` only checks that it runs, `--strategy`
//! runs one strategy, e.g. under `perf record`).

use std::hint::black_box;
use std::time::Instant;

use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::FmiImport;
use integration_tests::glue;
use seat_controller::{Choice, ControllerParams, Measurements, Preset, SeatController, Strategy};

const H: f64 = 1e-3;
const FULL: glue::Budget = glue::Budget {
    steps: 100_000,
    reps: 5,
};
const INPUTS: [&str; 5] = [
    "seat_displacement",
    "seat_velocity",
    "seat_acceleration",
    "stroke",
    "stroke_velocity",
];

/// The seat's measurements on a class-D road at 1 m/s with a viscous damper, one per step.
fn road_samples(steps: usize) -> Vec<[f64; 5]> {
    let road = seat_cab::Road::generate(&seat_cab::RoadSpec {
        class: 4,
        speed: 1.0,
        seed: 0,
        duration: (steps + 1) as f64 * H,
        rate: 1.0 / H,
        bump: None,
    })
    .unwrap();
    let mut plant = seat_cab::Plant::new(seat_cab::PlantParams::PAPER).unwrap();
    let mut out = Vec::with_capacity(steps);
    for k in 0..steps {
        let x = plant.state().x;
        let acc = plant.accelerations();
        out.push([x[1], x[4], acc[1], plant.stroke(), plant.stroke_velocity()]);
        let force = 1500.0 * plant.stroke_velocity();
        let t = k as f64 * H;
        plant.step(force, road.at(t).unwrap(), road.at(t + H).unwrap(), H);
    }
    out
}

fn controller(strategy: Strategy, model: Option<anfis::Anfis>) -> SeatController {
    SeatController::new(ControllerParams::with(Preset::Tuned, strategy), model).unwrap()
}

/// The controller alone over the samples `r`.
fn direct(c: &mut SeatController, samples: &[[f64; 5]], r: std::ops::Range<usize>) {
    let mut sum = 0.0;
    for m in &samples[r] {
        let m = Measurements {
            seat_displacement: m[0],
            seat_velocity: m[1],
            seat_acceleration: m[2],
            stroke: m[3],
            stroke_velocity: m[4],
            cab_acceleration: 0.0,
        };
        sum += c.step(black_box(&m), H).unwrap().current;
    }
    black_box(sum);
}

/// An initialised SeatController instance running `strategy`.
fn instance(import: &fmi::fmi2::import::Fmi2Import, strategy: Strategy) -> InstanceCS {
    let md = import.model_description();
    let vr = md
        .model_variable_by_name("strategy")
        .unwrap()
        .value_reference;
    glue::started(import, &|c: &mut InstanceCS| {
        c.set_integer(&[vr], &[strategy.code()]).unwrap();
    })
}

/// The samples `r` through the ABI of `c`, whose inputs and output are `vrs` (5 + `current`).
fn through_fmi(
    c: &mut InstanceCS,
    vrs: &[u32; 6],
    samples: &[[f64; 5]],
    r: std::ops::Range<usize>,
) {
    let mut out = [0.0];
    let mut sum = 0.0;
    for k in r {
        c.set_real(&vrs[..5], black_box(&samples[k])).unwrap();
        c.get_real(&vrs[5..], &mut out).unwrap();
        c.do_step(k as f64 * H, H, true).unwrap();
        sum += out[0];
    }
    black_box(sum);
}

/// The largest single step through the ABI over the samples, each step timed (apart from the
/// interleaved loops, which must not carry two clock reads per step that the direct loop does not
/// make: about 65 ns on the 2-core machine).
fn largest_step(c: &mut InstanceCS, vrs: &[u32; 6], samples: &[[f64; 5]]) -> f64 {
    let mut out = [0.0];
    let mut largest = 0.0f64;
    for (k, m) in samples.iter().enumerate() {
        let t = Instant::now();
        c.set_real(&vrs[..5], black_box(m)).unwrap();
        c.get_real(&vrs[5..], &mut out).unwrap();
        c.do_step(k as f64 * H, H, true).unwrap();
        largest = largest.max(t.elapsed().as_nanos() as f64);
    }
    black_box(out);
    largest
}

fn main() {
    integration_tests::capture_logs();
    let import = integration_tests::import("SeatController");
    // The model a strategy reads (an inverse, mpc_anfis's policy), as packed from models/.
    let model_of = |s: Strategy| {
        let file = (s.facts().model_file)(&ControllerParams::with(Preset::Tuned, s).in_use())?;
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../models")
            .join(file);
        let loaded = anfis::file::load_expecting(&path, s.model_inputs()).unwrap_or_else(|e| {
            panic!(
                "{}: {e} (run cargo run --release -p export)",
                path.display()
            )
        });
        Some(loaded.model)
    };
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    let budget = glue::Budget::from_args(FULL);
    println!(
        "controller step at h = 1 ms, {} steps, {} repetitions; load average {}",
        budget.steps,
        budget.reps,
        load.trim()
    );
    println!(
        "(through the ABI a step is SetReal(5) + GetReal(current, computed for the new sample) + DoStep,"
    );
    println!(" which commits that computation: the command is computed once per sample)");
    let floor = glue::floor("SeatController");
    let md = import.model_description();
    let vr = |n: &str| md.model_variable_by_name(n).unwrap().value_reference;
    let inputs: Vec<u32> = INPUTS.iter().map(|n| vr(n)).collect();
    let current = [vr("current")];
    let samples = road_samples(budget.steps);
    let values = samples[samples.len() / 2];
    let none = |_: &mut fmi::fmi2::instance::InstanceCS| {};
    let low = glue::calls(&floor, &none, &inputs, &values, &current, H, budget);
    let ours = glue::calls(&import, &none, &inputs, &values, &current, H, budget);
    glue::print_calls(&ours, &low, inputs.len(), 1);
    println!(
        "floor: SetReal + GetReal + DoStep {:.1} ns (best of {}); target: glue (through FMI - direct) <= floor + 100 ns",
        low.total(),
        budget.reps
    );
    let only = std::env::args().skip_while(|a| a != "--strategy").nth(1);
    let chosen: Vec<Strategy> = Strategy::ALL
        .iter()
        .copied()
        .filter(|s| s.code() >= 2 && only.as_deref().is_none_or(|o| o == s.item().name))
        .collect();
    assert!(
        !chosen.is_empty(),
        "--strategy {only:?} is not a strategy with a law (try sh_add, mpc, ...)"
    );
    let vrs: [u32; 6] = [
        inputs[0], inputs[1], inputs[2], inputs[3], inputs[4], current[0],
    ];
    // Each repetition runs every strategy once (direct, through the ABI and the same calls on the
    // floor, interleaved a chunk at a time; then a pass for the largest step), so that a slow spell
    // of the machine costs one repetition of several strategies, not every repetition of one.
    let models: Vec<Option<anfis::Anfis>> = chosen.iter().map(|&s| model_of(s)).collect();
    // Per strategy: the interleaved chunks, and the least and the most over the repetitions of a
    // repetition's largest step (a slow spell of the machine shows in the most: on the 2-core VM
    // the cheapest laws, ~0.3 µs a step, have had single steps of 100-300 µs).
    let mut timings = vec![(glue::Interleaved::default(), (f64::INFINITY, 0.0f64)); chosen.len()];
    for _ in 0..budget.reps {
        for ((&strategy, model), (run, worst)) in chosen.iter().zip(&models).zip(&mut timings) {
            let mut c = controller(strategy, model.clone());
            let mut inst = instance(&import, strategy);
            let mut cheapest = glue::started(&floor, &none);
            // Loops 0, 1, 2: direct, through our ABI, the same calls on the floor.
            run.append(glue::interleaved(
                samples.len(),
                &mut [
                    &mut |r| direct(&mut c, &samples, r),
                    &mut |r| through_fmi(&mut inst, &vrs, &samples, r),
                    &mut |r| through_fmi(&mut cheapest, &vrs, &samples, r),
                ],
            ));
            let largest = largest_step(&mut instance(&import, strategy), &vrs, &samples);
            *worst = (worst.0.min(largest), worst.1.max(largest));
        }
    }
    println!(
        "(per strategy medians over {} chunks of up to {} steps, each statistic taken within a chunk; mean over every step; largest step: each repetition's, the least and the most of them)",
        timings[0].0.chunks(),
        glue::CHUNK
    );
    for (strategy, (run, worst)) in chosen.iter().zip(timings) {
        let label = strategy.item().name;
        let [_, ratio, _] = run.quartiles(|t| t[1] / t[0]);
        let [_, glue, _] = run.quartiles(|t| t[1] - t[0]);
        let [lo, over, hi] = run.quartiles(|t| t[1] - t[0] - t[2]);
        println!(
            "strategy {label:16} direct {:8.1} ns   through FMI {:8.1} ns (mean {:8.1}, largest step {:6.1} / {:6.1} µs)   ratio {ratio:.2}   glue {glue:6.1} ns = floor ({:4.1}) {over:+6.1} ns (quartiles {lo:+6.1} .. {hi:+6.1})",
            run.median(0),
            run.median(1),
            run.mean(1),
            worst.0 / 1e3,
            worst.1 / 1e3,
            run.median(2),
        );
    }
}
