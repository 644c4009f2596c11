//! `cargo run --release -p damper-inverse --bin train -- [OPTIONS]`: train the inverse damper
//! models (ANFIS hybrid, CSA-ANFIS, ICSA-ANFIS) into `--out` (default `models/`, which the packer
//! `export` puts into the controller FMU). Subcommands: `table2` runs the paper-scale Table 2
//! protocol (its time estimate first), `combine` merges runs trained apart (`--only-run K`, the dask
//! tasks of `python -m mrseat.table2_cluster`), `closed-loop` scores the models on the demands of an
//! `adrc_exact` closed-loop run, `mpc-anfis` trains one of strategy mpc_anfis's policies (DAgger on
//! the decisions of the mpc law of its sensor configuration). Relative paths are taken from the
//! workspace root.

use std::path::PathBuf;

use anfis::Trainer;
use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand, ValueEnum};
use damper_inverse::explicit_mpc::{self, DaggerPlan, Sensing};
use damper_inverse::training::{self, Plan};
use damper_inverse::{Budget, closed_loop};

#[derive(Parser)]
#[command(
    about = "Train the inverse damper models of mr-seat-fmu; the Table 2 protocol",
    args_conflicts_with_subcommands = true
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// The trainers to run.
    #[arg(long, value_enum, default_value = "all")]
    trainer: Which,
    #[command(flatten)]
    args: TrainArgs,
}

#[derive(Clone, Copy, ValueEnum)]
enum Which {
    Hybrid,
    Csa,
    Icsa,
    All,
}

#[derive(clap::Args)]
struct TrainArgs {
    /// Independent runs per trainer (seeded); the best by training RMSE is kept.
    #[arg(long, default_value_t = 1)]
    runs: usize,
    /// Base seed of the runs.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Seed of the training record (the two validation records use the next two).
    #[arg(long, default_value_t = 2024)]
    data_seed: u64,
    /// Crows N (CSA/ICSA); the budget is N·K fitness evaluations for every trainer.
    #[arg(long, default_value_t = 50)]
    population: usize,
    /// Iterations K (CSA/ICSA); the hybrid rule gets N·K epochs.
    #[arg(long, default_value_t = 500)]
    iterations: usize,
    /// Switch ICSA's early stop off.
    #[arg(long)]
    no_early_stop: bool,
    /// Measurement noise on the training force: Gaussian, this fraction of its rms (e.g. 0.01);
    /// the scores are taken on the noise-free records.
    #[arg(long, default_value_t = 0.0)]
    force_noise: f64,
    /// Train only run K (0-based) of the `--runs`: one task of a protocol distributed over a
    /// cluster (`python -m mrseat.table2_cluster`); `train combine` merges the folders.
    #[arg(long, value_name = "K")]
    only_run: Option<usize>,
    /// Output folder of models, histories and summaries.
    #[arg(long, default_value = "models")]
    out: PathBuf,
}

#[derive(Subcommand)]
enum Command {
    /// The Table 2 protocol: every trainer, 20 runs at paper scale by default; prints its time estimate first.
    Table2 {
        #[command(flatten)]
        args: TrainArgs,
        /// Only print the time estimate.
        #[arg(long)]
        estimate_only: bool,
    },
    /// Merge run folders of one protocol trained apart (`train --only-run K`) into one, as if
    /// trained at once: the kept models, every run, Table 2.
    Combine {
        /// The run folders.
        #[arg(required = true)]
        runs: Vec<PathBuf>,
        #[arg(long, default_value = "models")]
        out: PathBuf,
        /// Wall time of the whole protocol (s), recorded as its time in table2.json.
        #[arg(long)]
        wall_seconds: f64,
    },
    /// Strategy mpc_anfis's policy of one sensor configuration by DAgger on the decisions of
    /// that configuration's tuned mpc law (class-D roads at 1 and 2 m/s, random and with a
    /// bump): `<out>/mpc_anfis_<sensors>.json`, its stamp and history.
    MpcAnfis {
        #[arg(long, default_value = "models")]
        out: PathBuf,
        /// The sensor configuration: ideal, realistic or realistic_cab_accelerometer.
        #[arg(long, default_value = "ideal")]
        sensors: String,
        /// With realistic sensors, the accelerometers' noise variance the filter is told (the
        /// FMU parameter r_a, m2/s4, >= 0); default its start value. The ideal policy keeps the
        /// start values.
        #[arg(long)]
        r_a: Option<f64>,
        /// With realistic sensors, the stroke sensor's noise variance (r_stroke, m2, > 0); default
        /// its start value.
        #[arg(long)]
        r_stroke: Option<f64>,
        /// A small plan (three training road seeds, 10 s roads, one round after the teacher's).
        #[arg(long)]
        quick: bool,
    },
    /// The inverse models and baselines of `--models` on a closed-loop run table of strategy
    /// adrc_exact (its currents are the exact inverse of the demanded forces); writes
    /// `<models>/closed_loop.json`.
    ClosedLoop {
        /// Run table (CSV with stroke, stroke_velocity, force_demand, current, force).
        #[arg(long)]
        series: PathBuf,
        #[arg(long, default_value = "models")]
        models: PathBuf,
        /// Largest current the controller commands (the predictions are clamped to it); default
        /// the damper model's I_max.
        #[arg(long)]
        i_max: Option<f64>,
    },
}

fn plan(trainers: Vec<Trainer>, a: &TrainArgs) -> Result<Plan> {
    if a.runs == 0 || a.population == 0 || a.iterations == 0 {
        bail!("--runs, --population and --iterations must be at least 1");
    }
    if !(a.force_noise.is_finite() && a.force_noise >= 0.0) {
        bail!(
            "--force-noise must be a fraction >= 0, got {}",
            a.force_noise
        );
    }
    if let Some(k) = a.only_run
        && k >= a.runs
    {
        bail!(
            "--only-run {k}: the runs are 0..{} (--runs {})",
            a.runs,
            a.runs
        );
    }
    Ok(Plan {
        trainers,
        only_run: a.only_run,
        runs: a.runs,
        seed: a.seed,
        data_seed: a.data_seed,
        budget: Budget {
            population: a.population,
            iterations: a.iterations,
        },
        early_stop: !a.no_early_stop,
        force_noise: a.force_noise,
    })
}

fn run_plan(p: &Plan, out: PathBuf) -> Result<()> {
    let out = absolute(out);
    let summaries = training::execute(p, &out)?;
    write_markdown(&summaries, &out)
}

fn write_markdown(summaries: &[damper_inverse::Summary], out: &std::path::Path) -> Result<()> {
    let md = training::table2_markdown(summaries);
    std::fs::write(out.join("table2.md"), &md)?;
    println!("{md}");
    println!("wrote {}", out.display());
    Ok(())
}

fn absolute(p: PathBuf) -> PathBuf {
    if p.is_absolute() {
        p
    } else {
        workspace_root().join(p)
    }
}

/// The workspace root (this crate sits in `fmu-src/damper-inverse`).
fn workspace_root() -> PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .nth(2)
        .expect("fmu-src/damper-inverse sits in the workspace")
        .to_path_buf()
}

fn main() -> Result<()> {
    let cli = Cli::parse();
    match cli.command {
        None => {
            let trainers = match cli.trainer {
                Which::Hybrid => vec![Trainer::Hybrid],
                Which::Csa => vec![Trainer::Csa],
                Which::Icsa => vec![Trainer::Icsa],
                Which::All => training::TRAINERS.to_vec(),
            };
            run_plan(&plan(trainers, &cli.args)?, cli.args.out)
        }
        Some(Command::MpcAnfis {
            out,
            sensors,
            r_a,
            r_stroke,
            quick,
        }) => {
            let plan = if quick {
                DaggerPlan::quick()
            } else {
                DaggerPlan::default_budget()
            };
            let mut sensing = Sensing::named(&sensors)?;
            if r_a.is_some() || r_stroke.is_some() {
                let (a, x) = sensing.variances();
                sensing = sensing
                    .with_variances(r_a.unwrap_or(a), r_stroke.unwrap_or(x))
                    .context("--r-a / --r-stroke")?;
            }
            let out = absolute(out);
            let h = explicit_mpc::train(&plan, sensing, &out)?;
            let (p, t) = (h.held_out_policy, h.held_out_teacher);
            println!(
                "mpc_anfis ({sensors}) on the held-out roads: rms driver acceleration {:.4} / {:.4} m/s2 random / shock against the mpc teacher's {:.4} / {:.4} ({:.0} s); wrote {}",
                p.random,
                p.shock,
                t.random,
                t.shock,
                h.seconds,
                out.join(sensing.model_file()).display()
            );
            Ok(())
        }
        Some(Command::ClosedLoop {
            series,
            models,
            i_max,
        }) => closed_loop::run(
            &series,
            &models,
            i_max.unwrap_or(mr_damper::DamperParams::PAPER.i_max),
        ),
        Some(Command::Combine {
            runs,
            out,
            wall_seconds,
        }) => {
            if !(wall_seconds.is_finite() && wall_seconds >= 0.0) {
                bail!("--wall-seconds must be a time >= 0 s, got {wall_seconds}");
            }
            let out = absolute(out);
            let summaries = training::combine(&runs, &out, wall_seconds)?;
            write_markdown(&summaries, &out)
        }
        Some(Command::Table2 {
            args,
            estimate_only,
        }) => {
            let p = plan(training::TRAINERS.to_vec(), &args)?;
            let each = training::time_one_evaluation()?;
            let total = each * (p.budget.evaluations() * p.runs * p.trainers.len()) as f64;
            println!(
                "Table 2 protocol: {} trainers x {} runs x {} fitness evaluations; one evaluation takes {:.1} ms here \
                 (single-threaded, measured now), so about {:.0} min at most (crow searches run in parallel over the \
                 crows, ICSA may stop early, the hybrid rule may converge sooner)",
                p.trainers.len(),
                p.runs,
                p.budget.evaluations(),
                1e3 * each,
                total / 60.0
            );
            if estimate_only {
                return Ok(());
            }
            run_plan(&p, args.out)
        }
    }
}
