//! Benchmark: cost of one controller step (tuned preset: ADRC with the ICSA-ANFIS and the exact
//! inverse, and the anchor laws) through SeatController.fmu's native ABI (SetReal of 5
//! measurements + GetReal + DoStep, the `fmi` importer) beside `SeatController::step` called
//! directly in Rust, in the same run, and the glue (ABI step − direct step) beside the floor: the
//! same calls on a slave that only moves values (`tests/floor-fmu`, `glue.rs`). Target: glue within
//! 100 ns of the floor.
//!
//! `cargo run --release -p integration-tests --example controller_abi_bench [-- --quick]` (after
//! packing the FMUs; `--quick` only checks that it runs).

use std::hint::black_box;
use std::time::Instant;

use fmi::fmi2::instance::{CoSimulation, Common};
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

fn sample(k: usize) -> [f64; 5] {
    let t = k as f64 * H;
    let w = 2.0 * std::f64::consts::PI * 2.0;
    let z = 0.01 * (w * t).sin();
    let v = 0.01 * w * (w * t).cos();
    [z, v, -w * w * z, 0.6 * z, 0.6 * v]
}

fn direct(strategy: Strategy, model: Option<anfis::Anfis>, steps: usize) -> f64 {
    let p = ControllerParams::with(Preset::Tuned, strategy);
    let mut c = SeatController::new(p, model).unwrap();
    let start = Instant::now();
    let mut sum = 0.0;
    for k in 0..steps {
        let m = sample(k);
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
    start.elapsed().as_nanos() as f64 / steps as f64
}

fn through_fmi(import: &fmi::fmi2::import::Fmi2Import, strategy: Strategy, steps: usize) -> f64 {
    let md = import.model_description();
    let vr = |n: &str| md.model_variable_by_name(n).unwrap().value_reference;
    let inputs: Vec<u32> = INPUTS.iter().map(|n| vr(n)).collect();
    let current = [vr("current")];
    let mut c = import.instantiate_cs("bench", false, false).unwrap();
    c.setup_experiment(None, 0.0, None).unwrap();
    c.set_integer(&[vr("strategy")], &[strategy.code()])
        .unwrap();
    Common::enter_initialization_mode(&mut c).unwrap();
    Common::exit_initialization_mode(&mut c).unwrap();
    let mut out = [0.0];
    let mut sum = 0.0;
    let start = Instant::now();
    for k in 0..steps {
        c.set_real(&inputs, &black_box(sample(k))).unwrap();
        c.get_real(&current, &mut out).unwrap();
        c.do_step(k as f64 * H, H, true).unwrap();
        sum += out[0];
    }
    black_box(sum);
    start.elapsed().as_nanos() as f64 / steps as f64
}

fn main() {
    integration_tests::capture_logs();
    let import = integration_tests::import("SeatController");
    let model_path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/icsa_anfis.json");
    let model = anfis::file::load_expecting(&model_path, 4)
        .unwrap_or_else(|e| {
            panic!(
                "{}: {e} (run cargo run --release -p export)",
                model_path.display()
            )
        })
        .model;
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    let budget = glue::Budget::from_args(FULL);
    println!(
        "controller step at h = 1 ms, {} steps, best of {} interleaved; load average {}",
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
    let values = sample(7);
    let none = |_: &mut fmi::fmi2::instance::InstanceCS| {};
    let low = glue::calls(&floor, &none, &inputs, &values, &current, H, budget);
    let ours = glue::calls(&import, &none, &inputs, &values, &current, H, budget);
    glue::print_calls(&ours, &low, inputs.len(), 1);
    println!(
        "floor: SetReal + GetReal + DoStep {:.1} ns; target: glue (through FMI - direct) <= floor + 100 ns",
        low.total()
    );
    for strategy in Strategy::ALL.iter().copied().filter(|s| s.code() >= 2) {
        let model = strategy.uses_anfis().then(|| model.clone());
        let label = strategy.item().name;
        // Interleaved, so that a change of machine speed hits both alike.
        let (mut d, mut f) = (f64::INFINITY, f64::INFINITY);
        for _ in 0..budget.reps {
            d = d.min(direct(strategy, model.clone(), budget.steps));
            f = f.min(through_fmi(&import, strategy, budget.steps));
        }
        println!(
            "strategy {label:16} direct {d:8.1} ns   through FMI {f:8.1} ns   ratio {:.2}   glue {:6.1} ns = floor {:+6.1} ns",
            f / d,
            f - d,
            f - d - low.total()
        );
    }
}
