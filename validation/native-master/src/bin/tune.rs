//! `tune`: named FMU parameters tuned by the generic ICSA (`anfis::crow`) through the native
//! co-simulation master (the packed FMUs through the `fmi` importer). Objective: mean rms driver
//! acceleration over the training roads (after `--drop-first`), judged on held-out roads; the
//! result and its provenance go to one JSON file. The tuned parameters are used as written
//! (`preset = none`, set by the tuner).
//!
//! `cargo run --release -p native-master --bin tune -- --param k_d=20..3000 --set strategy=mpc
//! --generate D:1 --generate D:2 --out tuned.json`

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use anfis::crow::{CrowConfig, Improvements, SearchError, Stall, crow_search};
use anyhow::{Context, Result, anyhow, bail};
use clap::Parser;
use native_master::{
    Assignment, Drive, Fmu, ForceHold, Master, NoiseSpec, PlantParams, RoadSource, Run, Samples,
    Scenario, progress::Progress,
};
use serde_json::json;

#[derive(Parser)]
#[command(about = "Tune controller parameters with ICSA through the native master")]
pub struct TuneArgs {
    /// A parameter to tune, `name=lo..hi` in the parameter's unit, or `name=log:lo..hi` searched
    /// on the logarithm (weights spanning decades; `0 < lo`) (repeatable, Real parameters).
    #[arg(long = "param", required = true)]
    params: Vec<String>,
    /// A fixed controller parameter, `name=value` (enumerations by item name or code; repeatable).
    #[arg(long = "set")]
    set: Vec<String>,
    /// Training road file (`time,z0` CSV from `python -m mrseat.roads`; repeatable).
    #[arg(long = "train-road")]
    train_roads: Vec<PathBuf>,
    /// Held-out road file (repeatable).
    #[arg(long = "held-out-road")]
    held_out_roads: Vec<PathBuf>,
    /// Generated roads (`seat_cab`'s ISO 8608 road, as `mrseat.roads`): `CLASS:SPEED` (e.g.
    /// `D:1`; repeatable), one per training and held-out seed.
    #[arg(long = "generate")]
    generate: Vec<String>,
    /// Seeds of the generated training roads.
    #[arg(long, value_delimiter = ',', default_values_t = [0i32, 1, 2])]
    train_seeds: Vec<i32>,
    /// Seeds of the generated held-out roads.
    #[arg(long, value_delimiter = ',', default_values_t = [100i32, 101])]
    held_out_seeds: Vec<i32>,
    /// Simulated time per road (s).
    #[arg(long, default_value_t = 30.0)]
    duration: f64,
    /// Seconds dropped before the metrics.
    #[arg(long, default_value_t = 5.0)]
    drop_first: f64,
    /// Communication step (s).
    #[arg(long, default_value_t = 1e-3)]
    step: f64,
    /// Sensor noise on every road, `SIGMA_A,BIAS,SIGMA_X`: the accelerometers' white noise per step
    /// and bias (m/s2), the stroke sensor's white noise (m) (`mrseat.sensors.noise_levels`); the
    /// noise seed of road k is k.
    #[arg(long, value_parser = parse_noise)]
    noise: Option<[f64; 3]>,
    /// Crows N.
    #[arg(long, default_value_t = 16)]
    population: usize,
    /// Generations K.
    #[arg(long, default_value_t = 20)]
    iterations: usize,
    #[arg(long, default_value_t = 1)]
    seed: u64,
    #[arg(long, default_value = "dist/MRDamper.fmu")]
    damper: PathBuf,
    #[arg(long, default_value = "dist/SeatController.fmu")]
    controller: PathBuf,
    /// The result (JSON); written only when the whole run succeeded.
    #[arg(long)]
    out: PathBuf,
}

/// The controller parameter that selects a preset; tuning runs with `none`.
const PRESET: &str = "preset";

fn parse_noise(text: &str) -> Result<[f64; 3]> {
    let v: Vec<f64> = text
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| anyhow!("--noise {text:?} is not three numbers SIGMA_A,BIAS,SIGMA_X"))?;
    match v[..] {
        [a, b, x] if v.iter().all(|y| y.is_finite() && *y >= 0.0) => Ok([a, b, x]),
        _ => bail!("--noise {text:?} is not three non-negative numbers SIGMA_A,BIAS,SIGMA_X"),
    }
}

/// A tuned parameter and its box.
struct Param {
    name: String,
    lower: f64,
    upper: f64,
    /// Searched on `log10` of the value.
    log: bool,
}

impl Param {
    /// The box the search works in.
    fn search_bounds(&self) -> (f64, f64) {
        if self.log {
            (self.lower.log10(), self.upper.log10())
        } else {
            (self.lower, self.upper)
        }
    }

    /// The parameter's value at a point of the search box.
    fn value(&self, x: f64) -> f64 {
        if self.log { 10f64.powf(x) } else { x }
    }
}

fn parse_param(text: &str) -> Result<Param> {
    let bad = || anyhow!("--param {text:?} is not name=lo..hi or name=log:lo..hi");
    let (name, range) = text.split_once('=').ok_or_else(bad)?;
    let (log, range) = match range.trim().strip_prefix("log:") {
        Some(r) => (true, r),
        None => (false, range),
    };
    let (lo, hi) = range.split_once("..").ok_or_else(bad)?;
    let (lower, upper): (f64, f64) = (
        lo.trim().parse().map_err(|_| bad())?,
        hi.trim().parse().map_err(|_| bad())?,
    );
    if !(lower.is_finite() && upper.is_finite() && lower < upper) {
        bail!("--param {name}: the bounds {lower}..{upper} are not an interval");
    }
    if log && lower <= 0.0 {
        bail!("--param {name}: a logarithmic search needs a positive lower bound, not {lower}");
    }
    Ok(Param {
        name: name.trim().to_owned(),
        lower,
        upper,
        log,
    })
}

/// The packed FMU must be the one this build packs (same GUID: same version and variables).
fn check_version(fmu: &Fmu) -> Result<()> {
    let entry = mr_seat_fmu::MODELS
        .iter()
        .map(|e| (e.info)())
        .find(|i| i.identifier == fmu.model_name())
        .ok_or_else(|| {
            anyhow!(
                "{}: unknown model {}",
                fmu.path().display(),
                fmu.model_name()
            )
        })?;
    let expected = fmi2_slave::guid::of(entry);
    if fmu.guid() != expected {
        bail!(
            "{} is another version of {} (GUID {}, version {:?}; this build packs GUID {expected}, \
             version {:?}): repack it with `cargo run --release -p export`",
            fmu.path().display(),
            entry.identifier,
            fmu.guid(),
            fmu.version(),
            entry.version
        );
    }
    Ok(())
}

/// A training or held-out road: its label (file or spec) and the road.
struct NamedRoad {
    label: String,
    road: Arc<RoadSource>,
}

/// The roads of `CLASS:SPEED` × seeds (`seat_cab`'s generator), each `duration` long.
fn generate_roads(specs: &[String], seeds: &[i32], a: &TuneArgs) -> Result<Vec<NamedRoad>> {
    let mut roads = Vec::new();
    for spec in specs {
        let (class, speed) = spec
            .split_once(':')
            .ok_or_else(|| anyhow!("--generate {spec:?} is not CLASS:SPEED"))?;
        let index = "ABCDEFGH"
            .find(class.trim())
            .filter(|_| class.trim().len() == 1)
            .ok_or_else(|| anyhow!("--generate {spec:?}: the class must be one of A-H"))?;
        let speed: f64 = speed
            .trim()
            .parse()
            .map_err(|_| anyhow!("--generate {spec:?}: the speed is not a number"))?;
        for &seed in seeds {
            let road = RoadSource::generate(&seat_cab::RoadSpec {
                class: index as i32 + 1,
                speed,
                seed,
                duration: a.duration,
                rate: 1.0 / a.step,
                bump: None,
            })
            .with_context(|| format!("--generate {spec}"))?;
            roads.push(NamedRoad {
                label: format!("ISO 8608 class {class}, {speed} m/s, seed {seed}"),
                road: Arc::new(road),
            });
        }
    }
    Ok(roads)
}

fn read_roads(files: &[PathBuf]) -> Result<Vec<NamedRoad>> {
    files
        .iter()
        .map(|f| {
            Ok(NamedRoad {
                label: f.display().to_string(),
                road: Arc::new(RoadSource::Samples(Samples::read(f)?)),
            })
        })
        .collect()
}

fn scenarios(roads: &[NamedRoad], a: &TuneArgs) -> Vec<Scenario> {
    roads
        .iter()
        .enumerate()
        .map(|(k, r)| Scenario {
            run: Run {
                name: format!("road{k}"),
                road: r.road.clone(),
                duration: a.duration,
                step: a.step,
                force_hold: ForceHold::Trapezoid,
                plant: PlantParams::PAPER,
                damper: Vec::new(),
                drive: Drive::Controller(Vec::new()),
                noise: a.noise.map(|[sigma, bias, stroke]| NoiseSpec {
                    seed: k as u32,
                    acceleration_sigma: sigma,
                    acceleration_bias: bias,
                    stroke_sigma: stroke,
                }),
            },
            drop_first: a.drop_first,
        })
        .collect()
}

/// rms driver acceleration of every scenario with the controller `settings`.
fn scores(master: &Master, base: &[Scenario], settings: &[Assignment]) -> Result<Vec<f64>> {
    let runs: Vec<Scenario> = base
        .iter()
        .map(|s| Scenario {
            run: Run {
                drive: Drive::Controller(settings.to_vec()),
                ..s.run.clone()
            },
            drop_first: s.drop_first,
        })
        .collect();
    Ok(master
        .evaluate_all(&runs)?
        .iter()
        .map(|m| m.rms_driver_acc)
        .collect())
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

fn fmu_json(f: &Fmu) -> serde_json::Value {
    json!({"path": f.path(), "model": f.model_name(), "guid": f.guid(), "version": f.version()})
}

fn main() -> Result<()> {
    native_master::warnings::collect();
    run(TuneArgs::parse())
}

fn run(a: TuneArgs) -> Result<()> {
    if a.population == 0 || a.iterations == 0 {
        bail!("the budget must be positive: --population and --iterations at least 1");
    }
    if a.train_roads.is_empty() && (a.generate.is_empty() || a.train_seeds.is_empty()) {
        bail!(
            "the training set is empty: give --train-road files or --generate with --train-seeds"
        );
    }
    if a.held_out_roads.is_empty() && (a.generate.is_empty() || a.held_out_seeds.is_empty()) {
        bail!(
            "the held-out set is empty: give --held-out-road files or --generate with --held-out-seeds"
        );
    }
    let params: Vec<Param> = a
        .params
        .iter()
        .map(|p| parse_param(p))
        .collect::<Result<_>>()?;
    let damper = Fmu::load(&a.damper)?;
    let controller = Fmu::load(&a.controller)?;
    check_version(&damper)?;
    check_version(&controller)?;
    let mut fixed = a
        .set
        .iter()
        .map(|s| {
            let (n, v) = s
                .split_once('=')
                .ok_or_else(|| anyhow!("--set {s:?} is not name=value"))?;
            controller.assignment(n.trim(), v)
        })
        .collect::<Result<Vec<_>>>()?;
    // The tuned parameters are used as written: no preset may override them.
    if controller.variable(PRESET).is_ok() {
        let none = controller.assignment(PRESET, "none")?;
        match fixed.iter().find(|f| f.name == PRESET) {
            Some(f) if *f != none => bail!(
                "--set preset: tuning writes parameters that a preset overrides; tune with preset = none (what tune sets by itself)"
            ),
            Some(_) => {}
            None => fixed.insert(0, none),
        }
    }
    for p in &params {
        controller.real_assignment(&p.name, p.lower)?;
        if fixed.iter().any(|f| f.name == p.name) {
            bail!("{} is both tuned (--param) and fixed (--set)", p.name);
        }
    }
    let mut train_roads = read_roads(&a.train_roads)?;
    let mut held_out_roads = read_roads(&a.held_out_roads)?;
    train_roads.extend(generate_roads(&a.generate, &a.train_seeds, &a)?);
    held_out_roads.extend(generate_roads(&a.generate, &a.held_out_seeds, &a)?);
    let train = scenarios(&train_roads, &a);
    let held_out = scenarios(&held_out_roads, &a);
    let labels = |r: &[NamedRoad]| r.iter().map(|r| r.label.clone()).collect::<Vec<_>>();
    let (train_files, held_out_files) = (labels(&train_roads), labels(&held_out_roads));
    let controller_json = fmu_json(&controller);
    let damper_json = fmu_json(&damper);
    let master = Master::new(damper, Some(controller))?;
    let fmu = master.controller().expect("the master has the controller");
    let settings = |x: &[f64]| -> Result<Vec<Assignment>> {
        let mut s = fixed.clone();
        for (p, &v) in params.iter().zip(x) {
            s.push(fmu.real_assignment(&p.name, p.value(v))?);
        }
        Ok(s)
    };

    let clock = Instant::now();
    let baseline_train = scores(&master, &train, &fixed)?;
    let one_evaluation = clock.elapsed().as_secs_f64();
    println!(
        "one objective evaluation ({} roads x {} s, in parallel): {:.3} s; budget up to {} evaluations",
        train.len(),
        a.duration,
        one_evaluation,
        a.population * (a.iterations + 1)
    );
    let objective = |x: &[f64]| -> Result<(f64, ()), anyhow::Error> {
        let cost = mean(&scores(&master, &train, &settings(x)?)?);
        if !cost.is_finite() {
            bail!("the objective is {cost} at {x:?}");
        }
        Ok((cost, ()))
    };
    let bounds: Vec<(f64, f64)> = params.iter().map(Param::search_bounds).collect();
    let widths: Vec<f64> = bounds.iter().map(|(l, u)| u - l).collect();
    let cfg = CrowConfig {
        bounds,
        population: a.population,
        iterations: a.iterations,
        awareness_probability: 0.1,
        flight_length: 2.0,
        seed: a.seed,
        improved: Some(Improvements {
            mutation_rate_worse: 0.5,
            mutation_rate_better: 0.05,
            segments: std::iter::once(0..params.len()).collect(),
            early_stop: Some(Stall {
                generations: 10,
                tolerance: widths.iter().map(|w| 1e-4 * w).collect(),
            }),
        }),
    };
    let bar = Progress::new("tune", a.iterations + 1, "generations");
    let outcome = crow_search(&Objective(objective), &cfg, &mut |g| {
        bar.set(
            g.iteration + 1,
            &format!(
                "best {:.6} m/s2 after {} evaluations",
                g.best_cost, g.evaluations
            ),
        )
    })
    .map_err(|e| match e {
        SearchError::Config(m) => anyhow!("search settings: {m}"),
        SearchError::Objective(e) => e.context("an objective evaluation failed"),
    })?;
    bar.finish();
    let tuned = settings(&outcome.best)?;
    let train_scores = scores(&master, &train, &tuned)?;
    let held_out_scores = scores(&master, &held_out, &tuned)?;
    let baseline_held_out = scores(&master, &held_out, &fixed)?;
    let elapsed = clock.elapsed().as_secs_f64();
    let set = |files: &[String], tuned: &[f64], base: &[f64]| {
        json!({
            "roads": files,
            "rms_driver_acc": tuned,
            "mean": mean(tuned),
            "baseline_rms_driver_acc": base,
            "baseline_mean": mean(base),
        })
    };
    let report = json!({
        "command": std::env::args().collect::<Vec<_>>(),
        "objective": "mean rms driver acceleration (m/s2) over the training roads after dropping drop_first s; baseline = the FMU's defaults with the fixed settings",
        "fmus": {"damper": damper_json, "controller": controller_json},
        "scenario": {"duration_s": a.duration, "drop_first_s": a.drop_first, "step_s": a.step, "noise": a.noise},
        "fixed": a.set.iter().map(|s| s.split_once('=').map(|(n, v)| (n.trim().to_owned(), json!(v))).expect("checked above")).collect::<serde_json::Map<_, _>>(),
        "parameters": params.iter().map(|p| json!({"name": p.name, "lower": p.lower, "upper": p.upper, "log": p.log})).collect::<Vec<_>>(),
        "tuned": params.iter().zip(&outcome.best).map(|(p, &v)| (p.name.clone(), json!(p.value(v)))).collect::<serde_json::Map<_, _>>(),
        "search": {
            "algorithm": "icsa",
            "population": a.population,
            "iterations": a.iterations,
            "seed": a.seed,
            "evaluations": outcome.evaluations,
            "stop": outcome.stop,
            "best_cost": outcome.best_cost,
        },
        "history": outcome.history,
        "history_note": "points in the search box: log10 of the value for log parameters",
        "train": set(&train_files, &train_scores, &baseline_train),
        "held_out": set(&held_out_files, &held_out_scores, &baseline_held_out),
        "timing": {"one_evaluation_s": one_evaluation, "total_s": elapsed},
    });
    let tmp = a.out.with_extension("json.partial");
    std::fs::write(&tmp, serde_json::to_string_pretty(&report)? + "\n")
        .with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, &a.out).with_context(|| format!("writing {}", a.out.display()))?;
    println!("wrote {} ({:.1} s)", a.out.display(), elapsed);
    Ok(())
}

/// A fallible closure as an objective of the crow search.
struct Objective<F>(F);

impl<F: Fn(&[f64]) -> Result<(f64, ()), anyhow::Error> + Sync> anfis::crow::Objective
    for Objective<F>
{
    type Output = ();
    type Error = anyhow::Error;
    fn evaluate(&self, x: &[f64]) -> Result<(f64, ()), anyhow::Error> {
        (self.0)(x)
    }
}
