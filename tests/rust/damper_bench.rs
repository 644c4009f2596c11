//! Benchmark: ns per communication step of the damper at h = 1 ms on the paper's 15 mm / 2 Hz test
//! at 1.5 A, through the native FMI ABI of MRDamper.fmu (the `fmi` importer) beside the same model
//! stepped directly in Rust, in the same run. The direct path does the model work of the FMU's
//! step (the step, then its outputs at the step's end: the force at the inputs as continued over
//! the step, the effective current), so that the glue (ABI step − direct step) is what the ABI
//! adds; it is printed beside the floor, the same calls on a slave that only moves values
//! (`tests/floor-fmu`, `glue.rs`). The three loops run interleaved over the same steps, a chunk of
//! each in turn (`glue::interleaved`). Target: ABI step within 10 % of the direct step.
//!
//! `cargo run --release -p integration-tests --example damper_bench [-- --quick]` (after packing the
//! FMUs; `--quick` only checks that it runs).

use std::hint::black_box;

use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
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

/// The model alone: the work of the FMU's step over the steps `r`.
fn direct(d: &mut MrDamper, samples: &[(f64, f64)], r: std::ops::Range<usize>) {
    let mut sum = 0.0;
    for &(x, v) in &samples[r] {
        let (x_end, v_end) = d.extrapolated_inputs(x, v, H);
        let i = black_box(CURRENT);
        d.step(black_box(x), black_box(v), i, H).unwrap();
        sum += d.force(x_end, v_end, i) + d.effective_current(i);
    }
    black_box(sum);
}

/// The steps `r` through the ABI; with `step = false` only the SetReal/GetReal exchange.
fn through_fmi(
    inst: &mut InstanceCS,
    vrs: [u32; 3],
    step: bool,
    samples: &[(f64, f64)],
    r: std::ops::Range<usize>,
) {
    let mut out = [0.0];
    let mut sum = 0.0;
    for k in r {
        let (x, v) = samples[k];
        inst.set_real(&vrs[..2], &[black_box(x), black_box(v)])
            .unwrap();
        if step {
            inst.do_step(k as f64 * H, H, true).unwrap();
        }
        inst.get_real(&vrs[2..], &mut out).unwrap();
        sum += out[0];
    }
    black_box(sum);
}

fn main() {
    integration_tests::capture_logs();
    let import = integration_tests::import("MRDamper");
    let floor = glue::floor("MRDamper");
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    let budget = glue::Budget::from_args(FULL);
    let steps = budget.steps * budget.reps;
    println!(
        "damper step, h = 1 ms, paper test at {CURRENT} A, {steps} steps in interleaved chunks of up to {}",
        glue::CHUNK
    );
    println!(
        "machine: {} cores, load average {}",
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(0),
        load.trim()
    );
    let mut d = MrDamper::new(DamperParams::PAPER, SolverSettings::default()).unwrap();
    d.initialize(0.0, CURRENT);
    // The excitation computed ahead, so that no loop carries its sine and cosine (the floor's loop
    // would be half that).
    let samples: Vec<(f64, f64)> = (0..steps).map(excitation).collect();
    let md = import.model_description();
    let vr = |n: &str| md.model_variable_by_name(n).unwrap().value_reference;
    let (inputs, force) = ([vr("stroke"), vr("stroke_velocity")], [vr("force")]);
    let vrs = [inputs[0], inputs[1], force[0]];
    let set_current = |inst: &mut InstanceCS| {
        inst.set_real(&[vr("current")], &[CURRENT]).unwrap();
    };
    // The floor carries the damper's modelDescription.xml: the same value references.
    let (mut ours, mut cheapest) = (
        glue::started(&import, &set_current),
        glue::started(&floor, &set_current),
    );
    // Loops 0, 1, 2: direct, through our ABI, the same calls on the floor.
    let run = glue::interleaved(
        steps,
        &mut [
            &mut |r| direct(&mut d, &samples, r),
            &mut |r| through_fmi(&mut ours, vrs, true, &samples, r),
            &mut |r| through_fmi(&mut cheapest, vrs, true, &samples, r),
        ],
    );
    let mut alone = glue::started(&import, &set_current);
    let exchange = glue::best(budget.reps, budget.steps, |n| {
        through_fmi(&mut alone, vrs, false, &samples, 0..n)
    });
    let values = [0.01, 0.05];
    let per_call = glue::calls(&import, &set_current, &inputs, &values, &force, H, budget);
    let low = glue::calls(&floor, &set_current, &inputs, &values, &force, H, budget);
    let [g_lo, g, g_hi] = run.quartiles(|t| t[1] - t[0]);
    let [o_lo, o, o_hi] = run.quartiles(|t| t[1] - t[0] - t[2]);
    let [r_lo, r, r_hi] = run.quartiles(|t| t[1] / t[0]);
    println!(
        "(medians over {} chunks, each statistic taken within a chunk; the exchange without a step and the per-call times best of {})",
        run.chunks(),
        budget.reps
    );
    println!(
        "direct Rust (step + outputs at its end):       {:8.1} ns/step",
        run.median(0)
    );
    println!(
        "through FMI ABI (SetReal + DoStep + GetReal):  {:8.1} ns/step",
        run.median(1)
    );
    println!(
        "the same calls on the floor:                   {:8.1} ns/step",
        run.median(2)
    );
    println!(
        "SetReal + GetReal without a step (GetReal recomputes the outputs): {exchange:.1} ns/step"
    );
    println!(
        "glue (ABI - direct) {g:.1} ns (quartiles {g_lo:.1} .. {g_hi:.1}) = floor + {o:.1} ns (quartiles {o_lo:.1} .. {o_hi:.1})"
    );
    glue::print_calls(&per_call, &low, 2, 1);
    println!(
        "ratio FMI / direct: {r:.3}, quartiles {r_lo:.3} .. {r_hi:.3}  (glue overhead {:+.1} %; target <= +10 %)",
        100.0 * (r - 1.0)
    );
}
