//! Benchmark: ns per communication step of the damper at h = 1 ms on the paper's 15 mm / 2 Hz test
//! at 1.5 A, through the native FMI ABI of MRDamper.fmu (the `fmi` importer) beside the same model
//! stepped directly in Rust, in the same run. The direct path does the model work of the FMU's
//! step (the step, then its outputs at the step's end: the force at the inputs as continued over
//! the step, the effective current), so that the glue (ABI step − direct step) is what the ABI
//! adds; it is printed beside the floor, the same calls on a slave that only moves values
//! (`tests/floor-fmu`, `glue.rs`). Target: ABI step within 10 % of the direct step.
//!
//! `cargo run --release -p integration-tests --example damper_bench [-- --quick]` (after packing the
//! FMUs; `--quick` only checks that it runs).

use std::hint::black_box;
use std::time::Instant;

use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::FmiImport;
use integration_tests::glue;
use mr_damper::{DamperParams, MrDamper, SolverSettings};

const H: f64 = 1e-3;
const FULL: glue::Budget = glue::Budget {
    steps: 200_000,
    reps: 7,
};
const CURRENT: f64 = 1.5;

fn excitation(k: usize) -> (f64, f64) {
    let w = 2.0 * std::f64::consts::PI * 2.0;
    let t = k as f64 * H;
    (0.015 * (w * t).sin(), 0.015 * w * (w * t).cos())
}

fn direct(steps: usize) -> f64 {
    let mut d = MrDamper::new(DamperParams::PAPER, SolverSettings::default()).unwrap();
    d.initialize(0.0, CURRENT);
    let start = Instant::now();
    let mut sum = 0.0;
    for k in 0..steps {
        let (x, v) = excitation(k);
        let (x_end, v_end) = d.extrapolated_inputs(x, v, H);
        d.step(black_box(x), black_box(v), CURRENT, H).unwrap();
        sum += d.force(x_end, v_end, CURRENT) + d.effective_current(CURRENT);
    }
    black_box(sum);
    start.elapsed().as_nanos() as f64 / steps as f64
}

/// Time per step through the ABI; with `step = false` only the SetReal/GetReal exchange (glue alone).
fn through_fmi(import: &fmi::fmi2::import::Fmi2Import, step: bool, steps: usize) -> f64 {
    let md = import.model_description();
    let vr = |n: &str| md.model_variable_by_name(n).unwrap().value_reference;
    let inputs = [vr("stroke"), vr("stroke_velocity"), vr("current")];
    let force = [vr("force")];
    let mut inst = import.instantiate_cs("bench", false, false).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    Common::enter_initialization_mode(&mut inst).unwrap();
    inst.set_real(&inputs[2..], &[CURRENT]).unwrap();
    Common::exit_initialization_mode(&mut inst).unwrap();
    let mut out = [0.0];
    let mut sum = 0.0;
    let start = Instant::now();
    for k in 0..steps {
        let (x, v) = excitation(k);
        inst.set_real(&inputs[..2], &[black_box(x), black_box(v)])
            .unwrap();
        if step {
            inst.do_step(k as f64 * H, H, true).unwrap();
        }
        inst.get_real(&force, &mut out).unwrap();
        sum += out[0];
    }
    black_box(sum);
    start.elapsed().as_nanos() as f64 / steps as f64
}

fn main() {
    integration_tests::capture_logs();
    let import = integration_tests::import("MRDamper");
    let floor = glue::floor("MRDamper");
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    let budget = glue::Budget::from_args(FULL);
    println!(
        "damper step, h = 1 ms, paper test at {CURRENT} A, {} steps, best of {} interleaved",
        budget.steps, budget.reps
    );
    println!(
        "machine: {} cores, load average {}",
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(0),
        load.trim()
    );
    // Interleaved, so that a change of machine speed hits both alike.
    let (mut d, mut f, mut g) = (f64::INFINITY, f64::INFINITY, f64::INFINITY);
    for _ in 0..budget.reps {
        d = d.min(direct(budget.steps));
        f = f.min(through_fmi(&import, true, budget.steps));
        g = g.min(through_fmi(&import, false, budget.steps));
    }
    let md = import.model_description();
    let vr = |n: &str| md.model_variable_by_name(n).unwrap().value_reference;
    let (inputs, force) = ([vr("stroke"), vr("stroke_velocity")], [vr("force")]);
    let set_current = |inst: &mut fmi::fmi2::instance::InstanceCS| {
        inst.set_real(&[vr("current")], &[CURRENT]).unwrap();
    };
    let values = [0.01, 0.05];
    let ours = glue::calls(&import, &set_current, &inputs, &values, &force, H, budget);
    let low = glue::calls(&floor, &set_current, &inputs, &values, &force, H, budget);
    println!("direct Rust (step + outputs at its end):           {d:8.1} ns/step");
    println!("through FMI ABI (SetReal + DoStep + GetReal):      {f:8.1} ns/step");
    println!("  of which SetReal + GetReal alone (no step):      {g:8.1} ns/step");
    println!(
        "glue (ABI - direct) {:.1} ns beside the floor's SetReal + DoStep + GetReal {:.1} ns",
        f - d,
        low.total()
    );
    glue::print_calls(&ours, &low, 2, 1);
    println!(
        "ratio FMI / direct: {:.3}  (glue overhead {:+.1} %; target <= +10 %)",
        f / d,
        100.0 * (f / d - 1.0)
    );
}
