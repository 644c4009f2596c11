//! The floor of the glue benchmarks: `tests/floor-fmu` (a slave that only moves values) packed with a
//! real FMU's modelDescription.xml, and per-call timings of the calls a master makes each step, on
//! our FMU and on the floor in the same run; and interleaved timing of several loops over the same
//! steps.

use std::hint::black_box;
use std::io::{Cursor, Read, Write};
use std::ops::Range;
use std::path::PathBuf;
use std::time::Instant;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};

/// The floor's shared library, built once per process (`cargo build --release -p fmi-floor`).
fn floor_library() -> PathBuf {
    static LIB: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    LIB.get_or_init(|| {
        let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let status = std::process::Command::new(cargo)
            .args(["build", "--release", "-q", "-p", "fmi-floor"])
            .current_dir(&root)
            .status()
            .expect("running cargo build -p fmi-floor");
        assert!(status.success(), "building the floor FMU failed ({status})");
        let target =
            std::env::var_os("CARGO_TARGET_DIR").map_or(root.join("target"), PathBuf::from);
        target.join("release/libfmi_floor.so")
    })
    .clone()
}

/// The floor with the shape of the packed FMU `id`: its modelDescription.xml, the floor's library.
pub fn floor(id: &str) -> Fmi2Import {
    let mut real = zip::ZipArchive::new(std::fs::File::open(crate::fmu_path(id)).unwrap()).unwrap();
    let mut description = String::new();
    real.by_name("modelDescription.xml")
        .unwrap()
        .read_to_string(&mut description)
        .unwrap();
    let library = std::fs::read(floor_library()).expect("the floor library was built");
    let mut bytes = Vec::new();
    {
        let mut out = zip::ZipWriter::new(Cursor::new(&mut bytes));
        let opts = zip::write::SimpleFileOptions::default();
        out.start_file("modelDescription.xml", opts).unwrap();
        out.write_all(description.as_bytes()).unwrap();
        out.start_file(format!("binaries/linux64/{id}.so"), opts)
            .unwrap();
        out.write_all(&library).unwrap();
        out.finish().unwrap();
    }
    fmi::import::new(Cursor::new(bytes)).expect("the fmi crate imports the floor FMU")
}

/// Loop length and repetitions of a bench: `--quick` (or `MR_SEAT_BENCH_QUICK=1`) only checks that it
/// runs, as `tests/run` does; its figures mean nothing.
#[derive(Clone, Copy, Debug)]
pub struct Budget {
    pub steps: usize,
    pub reps: usize,
}

impl Budget {
    /// `full` unless the bench was asked to be quick.
    pub fn from_args(full: Budget) -> Budget {
        let quick = std::env::args().any(|a| a == "--quick")
            || std::env::var("MR_SEAT_BENCH_QUICK").is_ok_and(|v| v != "0");
        if quick {
            Budget {
                steps: 500,
                reps: 1,
            }
        } else {
            full
        }
    }
}

/// Nanoseconds per call of one master call, repeated.
#[derive(Clone, Copy, Debug)]
pub struct Calls {
    /// `fmi2SetReal` of the inputs.
    pub set: f64,
    /// `fmi2GetReal` of the outputs, nothing changed since the last read.
    pub get: f64,
    /// `fmi2DoStep` (on our FMU this includes the model's step).
    pub step: f64,
}

impl Calls {
    /// Set + get + step.
    pub fn total(&self) -> f64 {
        self.set + self.get + self.step
    }
}

/// Best of `reps` timings of `f` (which runs `n` calls), in ns per call.
pub fn best(reps: usize, n: usize, mut f: impl FnMut(usize)) -> f64 {
    (0..reps)
        .map(|_| {
            let start = Instant::now();
            f(n);
            start.elapsed().as_nanos() as f64 / n as f64
        })
        .fold(f64::INFINITY, f64::min)
}

/// An initialised instance of `import` with `configure` applied before initialisation.
pub fn started(import: &Fmi2Import, configure: &dyn Fn(&mut InstanceCS)) -> InstanceCS {
    let mut inst = import.instantiate_cs("glue", false, false).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    configure(&mut inst);
    Common::enter_initialization_mode(&mut inst).unwrap();
    Common::exit_initialization_mode(&mut inst).unwrap();
    inst
}

/// Per-call times of `fmi2SetReal(inputs, values)`, `fmi2GetReal(outputs)` and `fmi2DoStep(h)`,
/// each timed alone in a loop of `budget.steps` calls (best of `budget.reps`).
pub fn calls(
    import: &Fmi2Import,
    configure: &dyn Fn(&mut InstanceCS),
    inputs: &[u32],
    values: &[f64],
    outputs: &[u32],
    h: f64,
    budget: Budget,
) -> Calls {
    let (n, reps) = (budget.steps, budget.reps);
    let mut inst = started(import, configure);
    let mut out = vec![0.0; outputs.len()];
    let set = best(reps, n, |n| {
        for _ in 0..n {
            inst.set_real(inputs, black_box(values)).unwrap();
        }
    });
    inst.get_real(outputs, &mut out).unwrap();
    let get = best(reps, n, |n| {
        for _ in 0..n {
            inst.get_real(outputs, &mut out).unwrap();
            black_box(&out);
        }
    });
    let mut t = 0.0;
    let step = best(reps, n, |n| {
        for _ in 0..n {
            inst.do_step(t, h, true).unwrap();
            t += h;
        }
    });
    Calls { set, get, step }
}

/// Prints the per-call table of our FMU beside the floor.
pub fn print_calls(ours: &Calls, floor: &Calls, n_in: usize, n_out: usize) {
    println!("per call (ns)                             ours     floor");
    println!(
        "  fmi2SetReal ({n_in} values)          {:9.1} {:9.1}",
        ours.set, floor.set
    );
    println!(
        "  fmi2GetReal ({n_out} values)          {:9.1} {:9.1}",
        ours.get, floor.get
    );
    println!(
        "  fmi2DoStep (ours: with the model) {:9.1} {:9.1}",
        ours.step, floor.step
    );
}

/// Chunk length of [`interleaved`]: ~0.5 ms of damper steps, short beside the machine's slow
/// spells and long beside the two clock reads per chunk.
pub const CHUNK: usize = 1000;

/// Per-chunk ns/step of several loops over the same steps (say the direct path, the ABI and the
/// floor), timed in turn one chunk at a time (the order rotating from chunk to chunk), so that a
/// change of machine speed — seconds long on a shared VM, where best-of-N over whole loops moved
/// the damper's ratio by ±7 % and the controller's glue by ±50 ns from run to run — hits every
/// loop of a chunk alike. Statistics of a chunk (a ratio, a difference) are taken within the
/// chunk, then their median over the chunks.
#[derive(Clone, Debug, Default)]
pub struct Interleaved {
    /// `times[k][c]`: ns/step of loop `k` in chunk `c`.
    pub times: Vec<Vec<f64>>,
    /// Steps of each chunk (the last of a run may be short).
    pub steps: Vec<usize>,
}

/// Runs each of `loops` over `0..steps` in chunks of [`CHUNK`] (each closure keeps its own state).
pub fn interleaved(steps: usize, loops: &mut [&mut dyn FnMut(Range<usize>)]) -> Interleaved {
    let n = loops.len();
    let mut out = Interleaved {
        times: vec![Vec::new(); n],
        steps: Vec::new(),
    };
    for (c, start) in (0..steps).step_by(CHUNK).enumerate() {
        let r = start..(start + CHUNK).min(steps);
        out.steps.push(r.len());
        let mut chunk = vec![0.0; n];
        for j in 0..n {
            let k = (c + j) % n;
            let t = Instant::now();
            loops[k](r.clone());
            chunk[k] = t.elapsed().as_nanos() as f64 / r.len() as f64;
        }
        for (times, t) in out.times.iter_mut().zip(chunk) {
            times.push(t);
        }
    }
    out
}

/// The quartiles (first, median, third) of `x`, linear between the order statistics (the median
/// of an even count is the mean of the middle two).
fn quartiles(mut x: Vec<f64>) -> [f64; 3] {
    assert!(!x.is_empty(), "no chunk was timed");
    x.sort_by(f64::total_cmp);
    [0.25, 0.5, 0.75].map(|q| {
        let at = (x.len() - 1) as f64 * q;
        let (lo, hi) = (at.floor() as usize, at.ceil() as usize);
        x[lo] + (at - lo as f64) * (x[hi] - x[lo])
    })
}

impl Interleaved {
    /// The chunks of `other` after these (the same loops).
    pub fn append(&mut self, other: Interleaved) {
        if self.times.is_empty() {
            *self = other;
            return;
        }
        assert_eq!(self.times.len(), other.times.len(), "other loops");
        for (a, b) in self.times.iter_mut().zip(other.times) {
            a.extend(b);
        }
        self.steps.extend(other.steps);
    }

    pub fn chunks(&self) -> usize {
        self.steps.len()
    }

    /// Median ns/step of loop `k` over the chunks.
    pub fn median(&self, k: usize) -> f64 {
        quartiles(self.times[k].clone())[1]
    }

    /// Mean ns/step of loop `k` over every step.
    pub fn mean(&self, k: usize) -> f64 {
        let total: f64 = self.times[k]
            .iter()
            .zip(&self.steps)
            .map(|(t, &n)| t * n as f64)
            .sum();
        total / self.steps.iter().sum::<usize>() as f64
    }

    /// Quartiles (first, median, third) over the chunks of `f` of a chunk's times (one per loop).
    pub fn quartiles(&self, f: impl Fn(&[f64]) -> f64) -> [f64; 3] {
        quartiles(
            (0..self.chunks())
                .map(|c| f(&self.times.iter().map(|t| t[c]).collect::<Vec<_>>()))
                .collect(),
        )
    }
}
