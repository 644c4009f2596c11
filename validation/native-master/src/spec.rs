//! A chunk of runs described in JSON (what `mrseat.native` writes): the FMUs, and per run its
//! road, time grid, coupling, plant, damper settings, control, sensor noise and where its table
//! goes. Every run is resolved against the FMUs before any runs, so a bad parameter fails the
//! chunk at once naming the run; a run that fails while running is reported as failed, and the
//! others go on.
//!
//! ```json
//! {"damper": "dist/MRDamper.fmu", "controller": "dist/SeatController.fmu", "out": "tables",
//!  "runs": [{"name": "v1_random_s0_sh_add",
//!            "road": {"generated": {"class": 4, "speed": 1.0, "seed": 0, "duration": 60.0,
//!                                   "rate": 1000.0, "bump": null}},
//!            "duration": 60.0, "step": 0.001, "force_hold": "trapezoid",
//!            "plant": {"m_b": 80.0, "k_b": 102000.0, "c_b": 560.0, "m_s": 10.0,
//!                      "k_s": 13160.0, "m_c": 205.0, "k_c": 20135.0, "c_c": 1750.0},
//!            "damper": {}, "controller": {"strategy": "sh_add"}, "current": null,
//!            "noise": null, "table": "v1_random_s0_sh_add.npy"}]}
//! ```

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use anyhow::{Context, Result, anyhow, bail};
use rayon::prelude::*;
use seat_cab::{Bump, PlantParams, RoadSpec};
use serde::{Deserialize, Serialize};

use crate::cosim::{Drive, ForceHold, Master, Run};
use crate::fmu::{Assignment, Fmu};
use crate::noise::NoiseSpec;
use crate::road::{RoadSource, Samples};

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChunkSpec {
    pub damper: PathBuf,
    pub controller: Option<PathBuf>,
    /// The folder the tables are written to.
    pub out: PathBuf,
    pub runs: Vec<RunSpec>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    pub name: String,
    pub road: RoadSpecJson,
    pub duration: f64,
    pub step: f64,
    #[serde(default)]
    pub force_hold: ForceHold,
    pub plant: PlantParams,
    #[serde(default)]
    pub damper: BTreeMap<String, serde_json::Value>,
    /// Controller parameters by FMU name (a run with a controller), or `null`.
    pub controller: Option<BTreeMap<String, serde_json::Value>>,
    /// The constant current of a run without a controller.
    pub current: Option<f64>,
    pub noise: Option<NoiseSpec>,
    /// The table's file name in `out` (`.npy`); none: not written.
    pub table: Option<String>,
}

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum RoadSpecJson {
    Generated(GeneratedRoad),
    File(PathBuf),
}

#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct GeneratedRoad {
    /// ISO 8608 class, 1 = A … 8 = H.
    pub class: i32,
    pub speed: f64,
    pub seed: i32,
    pub duration: f64,
    pub rate: f64,
    pub bump: Option<BumpJson>,
}

#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BumpJson {
    pub height: f64,
    pub length: f64,
    pub start: f64,
}

/// What became of one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Outcome {
    pub name: String,
    /// `ok` or `failed`.
    pub status: &'static str,
    pub error: Option<String>,
    pub wall_s: f64,
    pub cpu_s: f64,
    pub steps: usize,
    /// What the FMUs logged with status warning or error.
    pub warnings: Vec<String>,
    pub table: Option<PathBuf>,
}

/// A JSON value as the text `Fmu::assignment` parses.
fn text(v: &serde_json::Value) -> Result<String> {
    Ok(match v {
        serde_json::Value::String(s) => s.clone(),
        serde_json::Value::Bool(b) => b.to_string(),
        serde_json::Value::Number(n) => n.to_string(),
        other => bail!("{other} is not a number, a boolean or a string"),
    })
}

fn assignments(fmu: &Fmu, values: &BTreeMap<String, serde_json::Value>) -> Result<Vec<Assignment>> {
    values
        .iter()
        .map(|(name, v)| fmu.assignment(name, &text(v).with_context(|| name.clone())?))
        .collect()
}

fn road(spec: &RoadSpecJson) -> Result<RoadSource> {
    match spec {
        RoadSpecJson::Generated(g) => RoadSource::generate(&RoadSpec {
            class: g.class,
            speed: g.speed,
            seed: g.seed,
            duration: g.duration,
            rate: g.rate,
            bump: g.bump.map(|b| Bump {
                height: b.height,
                length: b.length,
                start: b.start,
            }),
        }),
        RoadSpecJson::File(path) => Ok(RoadSource::Samples(Samples::read(path)?)),
    }
}

/// The chunk's runs resolved against its FMUs (roads generated once per distinct road).
pub fn resolve(master: &Master, runs: &[RunSpec]) -> Result<Vec<Run>> {
    let mut roads: HashMap<String, Arc<RoadSource>> = HashMap::new();
    runs.iter()
        .map(|r| -> Result<Run> {
            let key = serde_json::to_string(&r.road)?;
            let road = match roads.get(&key) {
                Some(road) => road.clone(),
                None => {
                    let road = Arc::new(road(&r.road)?);
                    roads.insert(key, road.clone());
                    road
                }
            };
            let drive = match (&r.controller, r.current, master.controller()) {
                (Some(values), None, Some(c)) => Drive::Controller(assignments(c, values)?),
                (Some(_), None, None) => bail!("it needs a controller FMU and the chunk has none"),
                (None, Some(i), _) => Drive::Current(i),
                _ => bail!("give exactly one of controller and current"),
            };
            Ok(Run {
                name: r.name.clone(),
                road,
                duration: r.duration,
                step: r.step,
                force_hold: r.force_hold,
                plant: r.plant,
                damper: assignments(master.damper(), &r.damper)?,
                drive,
                noise: r.noise,
            })
        })
        .enumerate()
        .map(|(k, run)| run.with_context(|| format!("run {:?}", runs[k].name)))
        .collect()
}

/// CPU time of this thread (s): a run's cost on a machine shared with other jobs.
pub fn thread_cpu_seconds() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID) failed");
    ts.tv_sec as f64 + 1e-9 * ts.tv_nsec as f64
}

/// Every run of the chunk (in parallel on the current rayon pool), in order; `done` is told each
/// outcome as it comes.
pub fn run_chunk(spec: &ChunkSpec, done: &(dyn Fn(&Outcome) + Sync)) -> Result<Vec<Outcome>> {
    let damper = Fmu::load(&spec.damper)?;
    let controller = spec.controller.as_deref().map(Fmu::load).transpose()?;
    let master = Master::new(damper, controller)?;
    let runs = resolve(&master, &spec.runs)?;
    std::fs::create_dir_all(&spec.out)
        .with_context(|| format!("creating {}", spec.out.display()))?;
    let outcomes = runs
        .par_iter()
        .zip(&spec.runs)
        .map(|(run, rs)| {
            let outcome = run_one(&master, run, rs.table.as_deref().map(|t| spec.out.join(t)));
            done(&outcome);
            outcome
        })
        .collect();
    Ok(outcomes)
}

fn run_one(master: &Master, run: &Run, table: Option<PathBuf>) -> Outcome {
    let (start, cpu) = (Instant::now(), thread_cpu_seconds());
    let result = master.simulate(run).and_then(|t| {
        if let Some(path) = &table {
            write_atomically(path, &t.to_npy())?;
        }
        Ok(t.rows())
    });
    let (wall_s, cpu_s) = (start.elapsed().as_secs_f64(), thread_cpu_seconds() - cpu);
    let warnings = crate::warnings::take(&run.name);
    match result {
        Ok(steps) => Outcome {
            name: run.name.clone(),
            status: "ok",
            error: None,
            wall_s,
            cpu_s,
            steps,
            warnings,
            table,
        },
        Err(e) => Outcome {
            name: run.name.clone(),
            status: "failed",
            error: Some(if warnings.is_empty() {
                format!("{e:#}")
            } else {
                format!("{e:#} (the FMUs logged: {})", warnings.join("; "))
            }),
            wall_s,
            cpu_s,
            steps: 0,
            warnings,
            table: None,
        },
    }
}

fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    let partial = path.with_extension("npy.partial");
    std::fs::write(&partial, bytes).with_context(|| format!("writing {}", partial.display()))?;
    std::fs::rename(&partial, path).map_err(|e| anyhow!("writing {}: {e}", path.display()))
}
