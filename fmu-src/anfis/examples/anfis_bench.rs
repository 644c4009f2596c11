//! Performance figures of the anfis crate on paper-scale synthetic data.
//!
//! `cargo run --release -p anfis --example anfis_bench [-- --quick]` (or `ANFIS_BENCH_QUICK=1`):
//! DGEMM and SYRK-shaped reference rates (nalgebra gemm), one least-squares fitness
//! evaluation (5 000 samples × 405 consequents), a hybrid epoch, the single-sample forward
//! pass, and a full ICSA run (N = 50, K = 500, early stop off; `--quick` runs 10 generations
//! and extrapolates).

use std::hint::black_box;
use std::time::Instant;

use anfis::{Dataset, HybridConfig, IcsaConfig, LeastSquares, Structure, train_hybrid, train_icsa};
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn main() {
    let quick = std::env::args().any(|a| a == "--quick")
        || std::env::var("ANFIS_BENCH_QUICK").is_ok_and(|v| v != "0");
    println!(
        "anfis_bench ({}), {} rayon threads",
        if quick { "quick" } else { "full" },
        rayon::current_num_threads()
    );
    println!("load average at start: {}", load_average());

    let dgemm = reference_rate(1000, 1000, 10);
    println!(
        "DGEMM  1000×1000×1000 (nalgebra gemm):          {:8.2} ms  {:6.1} GFLOP/s",
        dgemm.0 * 1e3,
        dgemm.1
    );
    let syrk = reference_rate(5000, 405, 10);
    println!(
        "SYRK-shaped AᵀA, A 5000×405 (nalgebra gemm):    {:8.2} ms  {:6.1} GFLOP/s",
        syrk.0 * 1e3,
        syrk.1
    );

    let (train, _) = synthetic(20.0, 500.0, 7);
    let structure = Structure::paper();
    let (n, p) = (train.len(), structure.n_consequents());

    // One fitness evaluation with a random antecedent vector inside the paper's bounds.
    let mut ls =
        LeastSquares::new(&train, &structure, anfis::DEFAULT_RIDGE).expect("valid problem");
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let ante: Vec<f64> = (0..structure.n_antecedents())
        .map(|q| {
            if q < structure.n_mfs() {
                rng.gen_range(-30.0..30.0)
            } else {
                rng.gen_range(0.1..10.0)
            }
        })
        .collect();
    let reps = if quick { 10 } else { 40 };
    let times: Vec<f64> = (0..reps)
        .map(|_| {
            let t = Instant::now();
            black_box(ls.fit(black_box(&ante)).expect("fit"));
            t.elapsed().as_secs_f64()
        })
        .collect();
    let (t_fit, t_med) = min_median(times);
    // Work actually done: structured Gram (6⁴·15 distinct values), Aᵀy, Cholesky.
    let (rules, np) = (structure.n_rules() as f64, structure.n_regressors() as f64);
    let nf = n as f64;
    let flops = 2.0 * nf * 216.0 * 90.0 + 2.0 * nf * rules * np + (p as f64).powi(3) / 3.0;
    // What a solver forming AᵀA as a symmetric rank-k update would have to do.
    let naive = nf * (p * p) as f64 + (p as f64).powi(3) / 3.0;
    println!(
        "fitness evaluation (LSE, {n} × {p}), min of {reps}: {:6.2} ms (median {:.2} ms)  {:6.1} GFLOP/s done \
         ({:.0} MFLOP), {:6.1} GFLOP/s SYRK-equivalent ({:.0} MFLOP)",
        t_fit * 1e3,
        t_med * 1e3,
        flops / t_fit / 1e9,
        flops / 1e6,
        naive / t_fit / 1e9,
        naive / 1e6
    );
    // Baseline: AᵀA alone by a dense product (the SYRK-shaped line above), before any solve.
    println!(
        "speed-up of the whole structured evaluation over that dense AᵀA alone: {:.2}× (lower bound)",
        syrk.0 / t_fit
    );

    // Hybrid epochs.
    let epochs = if quick { 10 } else { 50 };
    let hcfg = HybridConfig {
        epochs,
        ..HybridConfig::default()
    };
    let t = Instant::now();
    let hybrid = train_hybrid(&train, &structure, &hcfg).expect("hybrid");
    let t_epoch = t.elapsed().as_secs_f64() / epochs as f64;
    println!(
        "hybrid epoch (LSE + gradient), {epochs} epochs:     {:8.2} ms/epoch (best RMSE {:.5})",
        t_epoch * 1e3,
        hybrid.metadata.train_rmse
    );

    // Single-sample forward pass.
    let model = &hybrid.model;
    let samples: Vec<[f64; 4]> = train
        .rows()
        .take(1000)
        .map(|r| [r[0], r[1], r[2], r[3]])
        .collect();
    let batches: Vec<f64> = (0..20)
        .map(|_| {
            let t = Instant::now();
            let mut acc = 0.0;
            for _ in 0..100 {
                for x in &samples {
                    acc += model.eval(black_box(x));
                }
            }
            black_box(acc);
            t.elapsed().as_secs_f64() / (100 * samples.len()) as f64
        })
        .collect();
    let (fmin, fmed) = min_median(batches);
    println!(
        "single-sample forward pass (81 rules): min {:.1} ns, median {:.1} ns (20 batches of 100 000)",
        fmin * 1e9,
        fmed * 1e9
    );

    // ICSA at paper scale, early stop off.
    let generations = if quick { 10 } else { 500 };
    let mut icfg = IcsaConfig {
        early_stop: None,
        ..IcsaConfig::default()
    };
    icfg.csa.iterations = generations;
    icfg.csa.seed = 42;
    let (t, cpu0) = (Instant::now(), cpu_seconds());
    let icsa = train_icsa(&train, &structure, &icfg).expect("icsa");
    let t_run = t.elapsed().as_secs_f64();
    let cpu = cpu_seconds().zip(cpu0).map(|(b, a)| b - a);
    let per_eval = t_run / icsa.metadata.evaluations as f64;
    println!(
        "ICSA N=50 K={generations}: {:7.2} s wall, {} evaluations ({:.2} ms each), best RMSE {:.5}",
        t_run,
        icsa.metadata.evaluations,
        per_eval * 1e3,
        icsa.metadata.train_rmse
    );
    if let Some(cpu) = cpu {
        println!(
            "  process CPU time {cpu:.1} s: {:.2} cores busy on average (of {})",
            cpu / t_run,
            rayon::current_num_threads()
        );
    }
    if quick {
        println!(
            "  extrapolated to K=500 (25 050 evaluations): {:.1} s",
            per_eval * 25_050.0
        );
    }
    println!("load average at end: {}", load_average());
}

/// Best time (of `reps`) and rate of `C = Aᵀ A`-shaped or square products with nalgebra gemm:
/// `rows == cols` gives a square DGEMM, otherwise `Aᵀ(cols × rows) · A(rows × cols)`.
fn reference_rate(rows: usize, cols: usize, reps: usize) -> (f64, f64) {
    let a = DMatrix::<f64>::from_fn(rows, cols, |i, j| ((i * 7 + j * 3) % 11) as f64 * 0.1 - 0.5);
    let at = a.transpose();
    let (lhs, rhs) = if rows == cols { (&a, &at) } else { (&at, &a) };
    let mut c = DMatrix::<f64>::zeros(lhs.nrows(), rhs.ncols());
    c.gemm(1.0, lhs, rhs, 0.0);
    let dt = (0..reps)
        .map(|_| {
            let t = Instant::now();
            c.gemm(1.0, black_box(lhs), black_box(rhs), 0.0);
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min);
    black_box(&c);
    let flops = 2.0 * lhs.nrows() as f64 * lhs.ncols() as f64 * rhs.ncols() as f64;
    (dt, flops / dt / 1e9)
}

/// Inverse-damper-like data: stroke, stroke velocity, a toy damper force and the previous
/// current as inputs, the current as target; band-limited random signals (sums of random
/// sinusoids, stroke 0–7 Hz ±20 mm, current 0–6 Hz in 0–3 A), odd samples train, even
/// samples validate.
fn synthetic(duration: f64, rate: f64, seed: u64) -> (Dataset, Dataset) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut band = |fmax: f64| -> Vec<(f64, f64, f64)> {
        (0..40)
            .map(|_| {
                (
                    rng.gen_range(0.1..fmax),
                    rng.gen_range(0.0..std::f64::consts::TAU),
                    rng.gen_range(0.2..1.0),
                )
            })
            .collect()
    };
    let (xs, is) = (band(7.0), band(6.0));
    let tau = std::f64::consts::TAU;
    let eval = |comps: &[(f64, f64, f64)], t: f64| -> (f64, f64) {
        let norm: f64 = comps.iter().map(|c| c.2).sum();
        let v: f64 = comps
            .iter()
            .map(|&(f, ph, a)| a * (tau * f * t + ph).sin())
            .sum::<f64>()
            / norm;
        let dv: f64 = comps
            .iter()
            .map(|&(f, ph, a)| a * tau * f * (tau * f * t + ph).cos())
            .sum::<f64>()
            / norm;
        (v, dv)
    };
    let n = (duration * rate) as usize;
    let mut rows = Vec::with_capacity(n);
    let mut targets = Vec::with_capacity(n);
    let mut prev_i = 0.0;
    for k in 0..n {
        let t = k as f64 / rate;
        let (xn, dxn) = eval(&xs, t);
        let (x, v) = (20.0 * xn, 20.0 * dxn);
        let current = 1.5 + 1.5 * eval(&is, t).0.clamp(-1.0, 1.0);
        let force =
            (0.4 + 0.9 * current) * v + 0.15 * x + (20.0 + 60.0 * current) * (0.02 * v).tanh();
        rows.push(vec![x, v, force, prev_i]);
        targets.push(current);
        prev_i = current;
    }
    let split = |parity: usize| {
        let idx: Vec<usize> = (0..n).filter(|k| k % 2 == parity).collect();
        let r: Vec<Vec<f64>> = idx.iter().map(|&k| rows[k].clone()).collect();
        Dataset::from_rows(&r, idx.iter().map(|&k| targets[k]).collect()).expect("finite data")
    };
    (split(1), split(0))
}

/// Minimum and median of timings.
fn min_median(mut v: Vec<f64>) -> (f64, f64) {
    v.sort_by(f64::total_cmp);
    (v[0], v[v.len() / 2])
}

/// User + system CPU time of this process (Linux `/proc/self/stat`, 100 ticks per second).
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let fields: Vec<&str> = stat.rsplit_once(')')?.1.split_whitespace().collect();
    let ticks: f64 = fields.get(11)?.parse::<f64>().ok()? + fields.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map_or_else(|_| "unavailable".into(), |s| s.trim().to_owned())
}
