//! The `mpc` law's QP solver (projected Newton, `laws/mpc/qp.rs`) against `clarabel` (a pure-Rust
//! interior-point conic solver) on the very QPs the law solves in closed loop: the tuned `mpc`
//! with ideal sensing on the 3-DOF plant, the damper model and ISO 8608 class-D roads at 1 and
//! 2 m/s (seed 0), every solve recorded with its warm start (feature `qp-bench`).
//!
//! `cargo run --release -p seat-controller --features qp-bench --example qp_solvers [-- --quick]`
//!
//! Each recorded QP is solved by every solver in turn (the order rotating), each as the law would
//! use it: ours from the recorded warm start with the law's stopping rule; clarabel persistent
//! (built once per Hessian with `[I; −I]` and the first QP's data, so that its equilibration sees
//! the cost; then `q` and `b` updated per solve; an interior-point method has no warm start) at
//! its default tolerances and at tolerances 100 times looser. Printed: time per solve (median,
//! mean, 99th percentile, largest), allocations per solve, iterations, how far the answers are
//! apart and how far clarabel's leave the box. A QP ours does not solve is one where the law falls
//! back to `sh_add`: counted, timed, not compared. Fails (non-zero exit) when clarabel does not
//! solve a QP (reduced accuracy is counted, not failed) or when our objective is above clarabel's
//! (its answer clipped to the box) by more than 1e-9 of the objective's scale.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT,
    SolverStatus,
};
use seat_cab::{Road, RoadSpec};
use seat_controller::qp_record::{self, BoxQp, Instance, Record};
use seat_controller::teacher;
use seat_controller::{ControllerParams, Preset, SeatController, Strategy};
use std::error::Error;
use std::hint::black_box;
use std::time::Instant;

#[path = "../../mr-damper/support/counting_alloc.rs"]
mod counting_alloc;
use counting_alloc::allocations;

const H: f64 = 1e-3;

/// The law's QPs over `duration` seconds of a class-D road at `speed`.
fn record(speed: f64, duration: f64) -> Result<Record, Box<dyn Error>> {
    let p = ControllerParams::with(Preset::Tuned, Strategy::Mpc);
    let mut controller = SeatController::new(p, None)?;
    let road = Road::generate(&RoadSpec {
        class: 4,
        speed,
        seed: 0,
        duration: duration + 2.0 * H,
        rate: 1000.0,
        bump: None,
    })?;
    qp_record::start();
    teacher::closed_loop(&mut controller, &road, duration, H)?;
    Ok(qp_record::take().expect("recording was started"))
}

/// `½ uᵀHu + cᵀu` (`h` row-major), the same sum for both solvers' answers.
fn objective(h: &[f64], c: &[f64], u: &[f64]) -> f64 {
    let n = c.len();
    (0..n)
        .map(|i| {
            let hu: f64 = (0..n).map(|j| h[i * n + j] * u[j]).sum();
            u[i] * (0.5 * hu + c[i])
        })
        .sum()
}

/// One solver's figures over all QPs.
struct Tally {
    nanos: Vec<f64>,
    allocations: usize,
    iterations: usize,
    /// QPs not solved to full accuracy (ours: where the law falls back; clarabel: reduced
    /// accuracy).
    unsolved: usize,
    /// Over the QPs compared: the largest excess of our objective over this solver's (of the
    /// objective's scale), the largest difference of the answers and the farthest this solver's
    /// answer left the box (both of the largest bound).
    our_excess: f64,
    difference: f64,
    outside: f64,
}

impl Tally {
    fn new() -> Self {
        Tally {
            nanos: Vec::new(),
            allocations: 0,
            iterations: 0,
            unsolved: 0,
            our_excess: f64::NEG_INFINITY,
            difference: 0.0,
            outside: 0.0,
        }
    }

    /// The `f`-quantile of the solve times (`nanos` sorted) \[ns\].
    fn quantile(&self, f: f64) -> f64 {
        self.nanos[((self.nanos.len() - 1) as f64 * f).round() as usize]
    }

    fn mean(&self) -> f64 {
        self.nanos.iter().sum::<f64>() / self.nanos.len() as f64
    }

    fn row(&self, name: &str) {
        let n = self.nanos.len();
        let q = |f: f64| self.quantile(f) / 1e3;
        println!(
            "{name:<34} {:>8.2} {:>8.2} {:>8.2} {:>9.1} {:>8.2} {:>8.2} {:>9}",
            q(0.5),
            self.mean() / 1e3,
            q(0.99),
            q(1.0),
            self.allocations as f64 / n as f64,
            self.iterations as f64 / n as f64,
            self.unsolved,
        );
    }
}

/// A persistent clarabel solver of `min ½ uᵀHu + cᵀu, lo ≤ u ≤ hi` for one Hessian.
struct Clarabel {
    solver: DefaultSolver<f64>,
    b: Vec<f64>,
}

impl Clarabel {
    /// At clarabel's default tolerances scaled by `loosen`, set up on the data of `first`.
    fn new(h: &[f64], first: &Instance, loosen: f64) -> Result<Self, Box<dyn Error>> {
        let n = first.c.len();
        // The upper triangle of H by columns, every entry kept (data updates need the pattern).
        let (mut colptr, mut rowval, mut nzval) = (vec![0], Vec::new(), Vec::new());
        for j in 0..n {
            for i in 0..=j {
                rowval.push(i);
                nzval.push(h[i * n + j]);
            }
            colptr.push(rowval.len());
        }
        let p = CscMatrix::new(n, n, colptr, rowval, nzval);
        // [I; −I].
        let a = CscMatrix::new(
            2 * n,
            n,
            (0..=n).map(|j| 2 * j).collect(),
            (0..n).flat_map(|j| [j, n + j]).collect(),
            (0..n).flat_map(|_| [1.0, -1.0]).collect(),
        );
        let d = DefaultSettings::<f64>::default();
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .presolve_enable(false)
            .input_sparse_dropzeros(false)
            .tol_gap_abs(d.tol_gap_abs * loosen)
            .tol_gap_rel(d.tol_gap_rel * loosen)
            .tol_feas(d.tol_feas * loosen)
            .tol_ktratio(d.tol_ktratio * loosen)
            .build()?;
        let mut b = vec![0.0; 2 * n];
        box_rhs(first, &mut b);
        let cones = [NonnegativeConeT(2 * n)];
        let solver = DefaultSolver::new(&p, &first.c, &a, &b, &cones, settings)?;
        Ok(Clarabel { solver, b })
    }

    /// Solves `q` into `u`: its iterations and whether the accuracy was reduced.
    fn solve(&mut self, q: &Instance, u: &mut [f64]) -> Result<(usize, bool), String> {
        box_rhs(q, &mut self.b);
        self.solver.update_q(&q.c).map_err(|e| e.to_string())?;
        self.solver.update_b(&self.b).map_err(|e| e.to_string())?;
        self.solver.solve();
        let solution = &self.solver.solution;
        let reduced = match solution.status {
            SolverStatus::Solved => false,
            SolverStatus::AlmostSolved => true,
            status => return Err(format!("{status:?}")),
        };
        u.copy_from_slice(&solution.x);
        Ok((solution.iterations as usize, reduced))
    }
}

/// `b = [hi; −lo]`: `u + s = hi`, `−u + s = −lo`, `s ≥ 0`.
fn box_rhs(q: &Instance, b: &mut [f64]) {
    let n = q.c.len();
    b[..n].copy_from_slice(&q.hi);
    for (b, lo) in b[n..].iter_mut().zip(&q.lo) {
        *b = -lo;
    }
}

/// The solvers compared, each with the Hessians of the recording.
enum Solver {
    Ours(Vec<BoxQp>),
    Clarabel(Vec<Clarabel>),
}

/// How a solve ended.
enum Outcome {
    Solved {
        iterations: usize,
    },
    /// Clarabel: solved to reduced accuracy.
    Reduced {
        iterations: usize,
    },
    /// Ours: where the law falls back to `sh_add` (iteration cap, numerical failure).
    LawFallsBack,
}

impl Solver {
    fn solve(&mut self, q: &Instance, u: &mut [f64]) -> Result<Outcome, String> {
        match self {
            Solver::Ours(qp) => {
                u.copy_from_slice(&q.warm);
                Ok(
                    match qp[q.hessian].solve(&q.c, &q.lo, &q.hi, u, q.settings) {
                        Ok(iterations) => Outcome::Solved { iterations },
                        Err(_) => Outcome::LawFallsBack,
                    },
                )
            }
            Solver::Clarabel(c) => Ok(match c[q.hessian].solve(q, u)? {
                (iterations, false) => Outcome::Solved { iterations },
                (iterations, true) => Outcome::Reduced { iterations },
            }),
        }
    }
}

const NAMES: [&str; 3] = [
    "projected Newton (ours)",
    "clarabel 0.11",
    "clarabel 0.11, tolerances x100",
];

fn main() -> Result<(), Box<dyn Error>> {
    let quick = std::env::args().any(|a| a == "--quick");
    let duration = if quick { 1.0 } else { 20.0 };
    let mut tallies: Vec<Tally> = NAMES.iter().map(|_| Tally::new()).collect();
    let (mut count, mut size) = (0, 0);
    for speed in [1.0, 2.0] {
        let record = record(speed, duration)?;
        let (hessians, instances) = (&record.hessians, &record.instances);
        let n = instances.first().ok_or("the law solved no QP")?.c.len();
        size = n;
        let clarabel = |loosen| -> Result<Solver, Box<dyn Error>> {
            let solvers = hessians.iter().enumerate().map(|(k, h)| {
                let first = instances.iter().find(|q| q.hessian == k).expect("recorded");
                Clarabel::new(h, first, loosen)
            });
            Ok(Solver::Clarabel(solvers.collect::<Result<_, _>>()?))
        };
        let mut solvers = [
            Solver::Ours(hessians.iter().map(|h| BoxQp::new(n, h.clone())).collect()),
            clarabel(1.0)?,
            clarabel(100.0)?,
        ];
        let mut answers = vec![vec![0.0; n]; solvers.len()];
        for (k, q) in instances.iter().enumerate() {
            let mut ours_solved = true;
            // Each in turn, the order rotating from one QP to the next.
            for r in 0..solvers.len() {
                let s = (k + r) % solvers.len();
                let tally = &mut tallies[s];
                let before = allocations();
                let start = Instant::now();
                let outcome = black_box(solvers[s].solve(q, &mut answers[s]));
                tally.nanos.push(start.elapsed().as_nanos() as f64);
                tally.allocations += allocations() - before;
                match outcome.map_err(|e| format!("{}, QP {k} at {speed} m/s: {e}", NAMES[s]))? {
                    Outcome::Solved { iterations } => tally.iterations += iterations,
                    Outcome::Reduced { iterations } => {
                        tally.iterations += iterations;
                        tally.unsolved += 1;
                    }
                    Outcome::LawFallsBack => {
                        tally.unsolved += 1;
                        ours_solved = false;
                    }
                }
            }
            count += 1;
            if !ours_solved {
                continue;
            }
            let h = &hessians[q.hessian];
            let f_ours = objective(h, &q.c, &answers[0]);
            // The objective's scale: its size at the bounds' largest force, by H's largest
            // diagonal entry (as the law scales its stopping rule).
            // (At rest the band may be a point: every answer 0.)
            let force =
                q.lo.iter()
                    .chain(&q.hi)
                    .fold(f64::MIN_POSITIVE, |m, v| m.max(v.abs()));
            let diagonal = (0..n).fold(0.0f64, |m, i| m.max(h[i * n + i]));
            let scale = (diagonal * force * force)
                .max(f_ours.abs())
                .max(f64::MIN_POSITIVE);
            let (mine, theirs) = answers.split_at_mut(1);
            for (tally, u) in tallies[1..].iter_mut().zip(theirs) {
                let mut outside = 0.0f64;
                for ((x, lo), hi) in u.iter_mut().zip(&q.lo).zip(&q.hi) {
                    outside = outside.max(*lo - *x).max(*x - *hi);
                    *x = x.clamp(*lo, *hi);
                }
                let excess = (f_ours - objective(h, &q.c, u)) / scale;
                if !excess.is_finite() {
                    return Err(format!("QP {k} at {speed} m/s: objectives not finite").into());
                }
                let difference = mine[0]
                    .iter()
                    .zip(u.iter())
                    .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
                tally.our_excess = tally.our_excess.max(excess);
                tally.difference = tally.difference.max(difference / force);
                tally.outside = tally.outside.max(outside / force);
            }
        }
    }
    println!(
        "{count} QPs of the tuned mpc law ({size} variables), {duration} s each at 1 and 2 m/s, class D"
    );
    println!(
        "solver                    µs per solve: median     mean      p99  largest   allocs    iters  unsolved"
    );
    for (tally, name) in tallies.iter_mut().zip(NAMES) {
        tally.nanos.sort_by(f64::total_cmp);
        tally.row(name);
    }
    let ours = &tallies[0];
    for (tally, name) in tallies.iter().zip(NAMES).skip(1) {
        println!(
            "{name} / ours: median {:.1}x, mean {:.1}x; our objective minus its at most \
             {:.1e} of the objective's scale, answers apart by at most {:.1e} and outside the box \
             by at most {:.1e} of the largest bound",
            tally.quantile(0.5) / ours.quantile(0.5),
            tally.mean() / ours.mean(),
            tally.our_excess,
            tally.difference,
            tally.outside,
        );
        if tally.our_excess > 1e-9 {
            return Err(format!(
                "our objective is above {name}'s by {:.2e} of its scale",
                tally.our_excess
            )
            .into());
        }
    }
    Ok(())
}
