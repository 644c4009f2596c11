//! `native-master`: co-simulation runs of the packed FMUs.
//!
//! * `--spec CHUNK.json [--threads N]`: every run of a chunk (`native_master::spec`), each
//!   outcome printed as a JSON line as it ends (name, status, error, wall and CPU time, steps,
//!   what the FMUs warned about, the table's `.npy`); exits 3 when a run failed.
//! * otherwise one run on a road file (`time,z0` CSV) or a generated road, its table written as
//!   CSV (`--out`) and its metrics, wall and CPU time printed as JSON.

use std::io::Write;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use clap::Parser;
use native_master::spec::{ChunkSpec, thread_cpu_seconds};
use native_master::{
    Drive, Fmu, ForceHold, Master, PlantParams, RoadSource, Run, Samples, metrics, warnings,
};

#[derive(Parser)]
struct Cli {
    /// Run the chunk of this JSON file instead of one run.
    #[arg(long)]
    spec: Option<PathBuf>,
    /// Threads for the runs of a chunk (default: one per core).
    #[arg(long)]
    threads: Option<usize>,
    #[arg(long, default_value = "dist/MRDamper.fmu")]
    damper: PathBuf,
    /// Controller FMU; without it the damper runs at `--current`.
    #[arg(long)]
    controller: Option<PathBuf>,
    /// Road file (`time,z0` CSV from `python -m mrseat.roads`); without it a generated road.
    #[arg(long)]
    road: Option<PathBuf>,
    /// Generated road: ISO 8608 class (1 = A … 8 = H), speed (m/s) and seed.
    #[arg(long, default_value_t = 4)]
    class: i32,
    #[arg(long, default_value_t = 1.0)]
    speed: f64,
    #[arg(long, default_value_t = 0)]
    seed: i32,
    /// Simulated time (s).
    #[arg(long)]
    duration: Option<f64>,
    /// Communication step (s).
    #[arg(long, default_value_t = 1e-3)]
    step: f64,
    /// Seconds dropped before the metrics.
    #[arg(long, default_value_t = 0.0)]
    drop_first: f64,
    /// Controller parameter `name=value` (repeatable).
    #[arg(long = "set")]
    set: Vec<String>,
    /// Damper parameter `name=value` (repeatable).
    #[arg(long = "damper-set")]
    damper_set: Vec<String>,
    /// Constant current (A) when there is no controller.
    #[arg(long, default_value_t = 0.0)]
    current: f64,
    /// Write the run's table here (CSV).
    #[arg(long)]
    out: Option<PathBuf>,
}

fn split(setting: &str) -> Result<(&str, &str)> {
    setting
        .split_once('=')
        .with_context(|| format!("{setting:?} is not name=value"))
}

fn chunk(path: &PathBuf, threads: Option<usize>) -> Result<bool> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let spec: ChunkSpec = serde_json::from_str(&text)
        .with_context(|| format!("{}: not a chunk spec", path.display()))?;
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        pool = pool.num_threads(n);
    }
    let pool = pool.build()?;
    let stdout = Mutex::new(std::io::stdout());
    let outcomes = pool.install(|| {
        native_master::spec::run_chunk(&spec, &|o| {
            let line = serde_json::to_string(o).expect("an outcome serializes");
            let mut out = stdout.lock().unwrap_or_else(|e| e.into_inner());
            let _ = writeln!(out, "{line}");
            let _ = out.flush();
        })
    })?;
    Ok(outcomes.iter().all(|o| o.status == "ok"))
}

fn main() -> Result<()> {
    let cli = Cli::parse();
    warnings::collect();
    if let Some(spec) = &cli.spec {
        if !chunk(spec, cli.threads)? {
            std::process::exit(3);
        }
        return Ok(());
    }
    let Some(duration) = cli.duration else {
        bail!("--duration is needed for a single run (or give --spec)");
    };
    let damper = Fmu::load(&cli.damper)?;
    let damper_settings = cli
        .damper_set
        .iter()
        .map(|s| split(s).and_then(|(n, v)| damper.assignment(n, v)))
        .collect::<Result<Vec<_>>>()?;
    let controller = cli.controller.as_deref().map(Fmu::load).transpose()?;
    let drive = match &controller {
        Some(c) => Drive::Controller(
            cli.set
                .iter()
                .map(|s| split(s).and_then(|(n, v)| c.assignment(n, v)))
                .collect::<Result<Vec<_>>>()?,
        ),
        None if !cli.set.is_empty() => bail!("--set needs --controller"),
        None => Drive::Current(cli.current),
    };
    let road = match &cli.road {
        Some(path) => RoadSource::Samples(Samples::read(path)?),
        None => RoadSource::generate(&seat_cab::RoadSpec {
            class: cli.class,
            speed: cli.speed,
            seed: cli.seed,
            duration,
            rate: 1.0 / cli.step,
            bump: None,
        })?,
    };
    let master = Master::new(damper, controller)?;
    let run = Run {
        name: "run".into(),
        road: Arc::new(road),
        duration,
        step: cli.step,
        force_hold: ForceHold::Trapezoid,
        plant: PlantParams::PAPER,
        damper: damper_settings,
        drive,
        noise: None,
    };
    let (start, cpu_start) = (Instant::now(), thread_cpu_seconds());
    let table = master.simulate(&run)?;
    let (wall, cpu) = (
        start.elapsed().as_secs_f64(),
        thread_cpu_seconds() - cpu_start,
    );
    let m = metrics(&table, cli.drop_first)?;
    if let Some(out) = &cli.out {
        std::fs::write(out, table.to_csv()?)
            .with_context(|| format!("writing {}", out.display()))?;
    }
    println!(
        "{}",
        serde_json::json!({
            "wall_s": wall,
            "cpu_s": cpu,
            "steps": table.rows(),
            "rms_driver_acc": m.rms_driver_acc,
            "rms_stroke": m.rms_stroke,
            "warnings": warnings::take("run"),
        })
    );
    Ok(())
}
