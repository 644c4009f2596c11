//! `cargo run --release -p export`: build the cdylib (portable: cargo-zigbuild against glibc 2.17 when
//! available) and pack every FMU and `SeatSuspension.ssp` into `dist/`.
//! `--update-model-descriptions` instead rewrites the reviewed copies in `modelDescription/` (a test
//! fails while they differ from the code). `export train` trains inverse damper models; `export
//! table2` runs the paper-scale Table 2 protocol. (Tuning the controller is `tune` of the native
//! master, `validation/native-master`.)

use std::path::PathBuf;

use anfis::Trainer;
use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand, ValueEnum};
use damper_inverse::Budget;

mod closed_loop;
mod crosscheck;
mod stamp;
mod train;

use train::Plan;

#[derive(Parser)]
#[command(about = "Build and pack the mr-seat-fmu FMUs; train the inverse damper models")]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// Output folder of the FMUs.
    #[arg(long, default_value = "dist")]
    out: PathBuf,
    /// Pack this linux64 cdylib as given instead of building one (e.g. a debug build for valgrind).
    #[arg(long)]
    library: Option<PathBuf>,
    /// Also pack the binaries of other platforms built elsewhere: DIR/<platform>/<library>
    /// (win64/*.dll, darwin64/*.dylib, …) becomes binaries/<platform>/<modelIdentifier>.<ext>.
    #[arg(long)]
    binaries: Option<PathBuf>,
    /// Folder of the trained inverse models packed as resources; missing ones are trained there
    /// with the default (CI-sized) budget first.
    #[arg(long, default_value = "models")]
    models: PathBuf,
    /// Only rewrite `modelDescription/*.xml` from the code (after reviewing the difference).
    #[arg(long)]
    update_model_descriptions: bool,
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
    /// cluster (`python -m mrseat.table2_cluster`); `export combine` merges the folders.
    #[arg(long, value_name = "K")]
    only_run: Option<usize>,
    /// Output folder of models, histories and summaries.
    #[arg(long, default_value = "models")]
    out: PathBuf,
}

#[derive(Subcommand)]
enum Command {
    /// Train inverse models of the damper (ANFIS hybrid, CSA-ANFIS, ICSA-ANFIS).
    Train {
        #[arg(long, value_enum, default_value = "all")]
        trainer: Which,
        #[command(flatten)]
        args: TrainArgs,
    },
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
    let summaries = train::execute(p, &out)?;
    write_markdown(&summaries, &out)
}

fn write_markdown(summaries: &[damper_inverse::Summary], out: &std::path::Path) -> Result<()> {
    let md = train::table2_markdown(summaries);
    std::fs::write(out.join("table2.md"), &md)?;
    println!("{md}");
    println!("wrote {}", out.display());
    Ok(())
}

fn absolute(p: PathBuf) -> PathBuf {
    if p.is_absolute() {
        p
    } else {
        export::workspace_root().join(p)
    }
}

/// Rewrites `modelDescription/<id>.xml` and the variable tables of the README (each the table
/// that follows the heading `## <id> variables`) from the code.
fn update_model_descriptions() -> Result<()> {
    let root = export::workspace_root();
    let readme_path = root.join("README.md");
    let mut readme = std::fs::read_to_string(&readme_path).context("reading README.md")?;
    for entry in &mr_seat_fmu::MODELS {
        let info = (entry.info)();
        let md = root
            .join("modelDescription")
            .join(format!("{}.xml", info.identifier));
        std::fs::write(&md, export::model_description(info))
            .with_context(|| format!("writing {}", md.display()))?;
        println!("wrote {}", md.display());
        readme = replace_table(
            &readme,
            info.identifier,
            &fmi2_slave::docs::variables_markdown(info),
        )?;
    }
    std::fs::write(&readme_path, readme).context("writing README.md")?;
    println!("wrote {}", readme_path.display());
    Ok(())
}

/// `readme` with the table after `## <id> variables` replaced by `table`.
fn replace_table(readme: &str, id: &str, table: &str) -> Result<String> {
    let heading = format!("## {id} variables\n");
    let at = readme
        .find(&heading)
        .with_context(|| format!("README.md has no heading '## {id} variables'"))?;
    let start = at
        + readme[at..]
            .find("\n| name |")
            .with_context(|| format!("README.md: no variable table under '## {id} variables'"))?
        + 1;
    let len = readme[start..]
        .split_inclusive('\n')
        .take_while(|l| l.starts_with('|'))
        .map(str::len)
        .sum::<usize>();
    Ok(format!(
        "{}{table}{}",
        &readme[..start],
        &readme[start + len..]
    ))
}

fn pack(cli: Cli) -> Result<()> {
    let root = export::workspace_root();
    let lib_path = match cli.library {
        Some(p) => {
            println!("linux64 binary: {} (as given)", p.display());
            p
        }
        None => {
            let built = export::portable::build(&root)?;
            println!("linux64 binary: {} ({})", built.path.display(), built.how);
            built.path
        }
    };
    let library =
        std::fs::read(&lib_path).with_context(|| format!("reading {}", lib_path.display()))?;
    let others = match &cli.binaries {
        Some(dir) => export::platforms::read(dir)?,
        None => Vec::new(),
    };
    for b in &others {
        println!(
            "{} binary from {}",
            b.platform,
            cli.binaries.as_ref().unwrap().display()
        );
    }
    let mut packed = Vec::new();
    let out = absolute(cli.out);
    let models = absolute(cli.models);
    for entry in &mr_seat_fmu::MODELS {
        let info = (entry.info)();
        let fmu = out.join(format!("{}.fmu", info.identifier));
        let mut resources = train::resources(info.resources, &models)?;
        resources.extend(
            mr_seat_fmu::generated_resources(info.identifier)
                .into_iter()
                .map(|(path, bytes)| export::Entry {
                    path: path.to_owned(),
                    bytes,
                }),
        );
        let mut files = export::entries(info, &library, resources);
        files.extend(export::platforms::entries(info.identifier, &others));
        export::write_fmu(&fmu, &files)?;
        packed.push(export::Entry {
            path: format!("{}.fmu", info.identifier),
            bytes: std::fs::read(&fmu)?,
        });
        crosscheck::write(info, &fmu, &out.join("crosscheck"))?;
        println!("wrote {} ({})", fmu.display(), fmi2_slave::guid::of(info));
    }
    let infos: Vec<_> = mr_seat_fmu::MODELS.iter().map(|e| (e.info)()).collect();
    let ssp = out.join("SeatSuspension.ssp");
    export::write_fmu(
        &ssp,
        &export::ssp::entries(&infos, packed, export::TOOL_VERSION)?,
    )?;
    println!("wrote {}", ssp.display());
    Ok(())
}

fn main() -> Result<()> {
    let cli = Cli::parse();
    match cli.command {
        None if cli.update_model_descriptions => update_model_descriptions(),
        None => pack(cli),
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
            let summaries = train::combine(&runs, &out, wall_seconds)?;
            write_markdown(&summaries, &out)
        }
        Some(Command::Train { trainer, args }) => {
            let trainers = match trainer {
                Which::Hybrid => vec![Trainer::Hybrid],
                Which::Csa => vec![Trainer::Csa],
                Which::Icsa => vec![Trainer::Icsa],
                Which::All => train::TRAINERS.to_vec(),
            };
            run_plan(&plan(trainers, &args)?, args.out)
        }
        Some(Command::Table2 {
            args,
            estimate_only,
        }) => {
            let p = plan(train::TRAINERS.to_vec(), &args)?;
            let each = train::time_one_evaluation()?;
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
