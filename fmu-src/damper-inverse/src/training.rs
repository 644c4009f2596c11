//! `train` and `train table2`: the inverse damper models (docs/equations.md) and the Table 2
//! protocol. Each trainer's best run (lowest training RMSE of current) is kept as
//! `<stem>.json` with its convergence history and predictions as CSV; all runs go to
//! `<stem>_runs.csv`.

use std::fmt::Write as _;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::{
    Budget, DataConfig, Prepared, Run, Scores, Summary, baseline_scores, prepare, prepare_noisy,
    summarize,
};
use anfis::Trainer;
use anyhow::{Context, Result};
use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use mr_damper::DamperParams;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// The file stem of each trainer's model (a stable name, docs/design.md: `resources/<stem>.json` in
/// the controller FMU).
pub fn stem(t: Trainer) -> &'static str {
    match t {
        Trainer::Hybrid => "anfis",
        Trainer::Csa => "csa_anfis",
        Trainer::Icsa => "icsa_anfis",
    }
}

pub const TRAINERS: [Trainer; 3] = [Trainer::Hybrid, Trainer::Csa, Trainer::Icsa];

/// What one training session does.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    pub trainers: Vec<Trainer>,
    pub runs: usize,
    /// Run only this one of the `runs` (a task of a distributed protocol, `combine`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub only_run: Option<usize>,
    pub seed: u64,
    pub data_seed: u64,
    pub budget: Budget,
    pub early_stop: bool,
    /// Noise on the training force, as a fraction of its rms (0: none).
    pub force_noise: f64,
}

impl Plan {
    /// The budget `export` trains with when no models are present: small enough for CI.
    pub fn default_budget() -> Plan {
        Plan {
            trainers: TRAINERS.to_vec(),
            runs: 1,
            seed: 1,
            data_seed: 2024,
            budget: Budget {
                population: 10,
                iterations: 20,
            },
            early_stop: true,
            force_noise: 0.0,
            only_run: None,
        }
    }

    /// The runs this session trains.
    fn run_indices(&self) -> std::ops::Range<usize> {
        self.only_run.map_or(0..self.runs, |k| k..k + 1)
    }
}

#[derive(Serialize)]
struct Table2<'a> {
    plan: &'a Plan,
    data: DataConfig,
    monotonicity: crate::Monotonicity,
    summaries: Vec<Summary>,
    baselines: Vec<BaselineRow>,
    /// Smallest and largest force of the training record [N].
    force_range: [f64; 2],
    seconds: f64,
}

/// A baseline's Table 2 row (`crate::baselines`).
#[derive(Serialize)]
struct BaselineRow {
    name: &'static str,
    model: crate::Baseline,
    scores: Scores,
}

fn bar(total: u64, label: String) -> ProgressBar {
    let pb = ProgressBar::new(total);
    pb.set_style(
        ProgressStyle::with_template(
            "{prefix:>18} [{bar:30}] {pos}/{len} evals {msg} ({elapsed}, eta {eta})",
        )
        .expect("valid template")
        .progress_chars("=> "),
    );
    pb.set_prefix(label);
    pb
}

/// Without a terminal (a log), where the bars are hidden: a line per ended run with the count
/// and the time left, estimated from the runs ended so far.
struct RunLog {
    total: usize,
    done: std::sync::atomic::AtomicUsize,
    start: Instant,
    lines: bool,
}

impl RunLog {
    fn new(total: usize) -> Self {
        RunLog {
            total,
            done: 0.into(),
            start: Instant::now(),
            lines: !std::io::stderr().is_terminal(),
        }
    }

    fn run_ended(&self, pb: &ProgressBar, result: &str, seconds: f64) {
        let done = 1 + self.done.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        if !self.lines {
            return;
        }
        let mut line = format!("{}: {result} in {seconds:.0} s", pb.prefix());
        if done < self.total {
            let elapsed = self.start.elapsed().as_secs_f64();
            let left = elapsed * (self.total - done) as f64 / done as f64;
            let _ = write!(
                line,
                "  [{done}/{} runs, ~{} left]",
                self.total,
                duration(left)
            );
        }
        eprintln!("{line}");
    }
}

/// Seconds as a person reads a time left: `45 s`, `12 min`, `1 h 05 min`.
fn duration(seconds: f64) -> String {
    let s = seconds.round() as u64;
    if s < 90 {
        return format!("{s} s");
    }
    let m = (s as f64 / 60.0).round() as u64;
    if m < 60 {
        format!("{m} min")
    } else {
        format!("{} h {:02} min", m / 60, m % 60)
    }
}

fn runs_csv(runs: &[Run]) -> String {
    let mut s = String::from("trainer,run,seed,evaluations,iterations_run,seconds");
    for n in Scores::NAMES {
        let _ = write!(s, ",rmse_{n}");
    }
    s.push('\n');
    for r in runs {
        let _ = write!(
            s,
            "{},{},{},{},{},{:.3}",
            stem(r.trainer),
            r.run,
            r.seed,
            r.evaluations,
            r.iterations_run,
            r.seconds
        );
        for v in r.scores.values() {
            let _ = write!(s, ",{v:e}");
        }
        s.push('\n');
    }
    s
}

fn history_csv(h: &anfis::History) -> String {
    let mut s = String::from("iteration,evaluations,best_rmse\n");
    for r in &h.records {
        let _ = writeln!(s, "{},{},{:e}", r.iteration, r.evaluations, r.best_rmse);
    }
    s
}

fn predictions_csv(model: &anfis::Anfis, p: &Prepared) -> Result<String> {
    let mut s = String::from(
        "record,k,t,stroke,stroke_velocity,current,current_predicted,force,force_predicted\n",
    );
    let records = [
        ("train_validation", &p.main),
        ("validation2", &p.extra[0]),
        ("validation3", &p.extra[1]),
    ];
    for (name, r) in records {
        let (i, f) = crate::protocol::predict(model, r, &p.params)?;
        for k in 0..r.t.len() {
            let set = match (name, k % 2) {
                ("train_validation", 1) => "train",
                ("train_validation", _) => "validation",
                (n, _) => n,
            };
            let _ = writeln!(
                s,
                "{set},{k},{},{:e},{:e},{:e},{:e},{:e},{:e}",
                r.t[k], r.x[k], r.v[k], r.i[k], i[k], r.f[k], f[k]
            );
        }
    }
    Ok(s)
}

fn write(path: PathBuf, text: &str) -> Result<()> {
    std::fs::write(&path, text).with_context(|| format!("writing {}", path.display()))
}

/// The training records of `plan` (with its noise on the force), and the data configuration.
fn records(plan: &Plan) -> Result<(DataConfig, Prepared)> {
    let data = DataConfig::paper(plan.data_seed);
    eprintln!(
        "training data: {} s at {} Hz, seeds {}, {}, {} (forward damper model)",
        data.duration,
        data.rate,
        data.seed,
        data.seed + 1,
        data.seed + 2
    );
    let prepared = prepare_noisy(&data, &DamperParams::PAPER, plan.force_noise)?;
    if plan.force_noise > 0.0 {
        eprintln!(
            "training force with Gaussian noise of {} % of its rms (scores on the noise-free records)",
            100.0 * plan.force_noise
        );
    }
    Ok((data, prepared))
}

/// Index of the run kept: the lowest training RMSE, the first of equals (in run order).
fn best_index(train_rmse: impl IntoIterator<Item = f64>) -> usize {
    let mut best: Option<(usize, f64)> = None;
    for (i, v) in train_rmse.into_iter().enumerate() {
        if best.is_none_or(|(_, b)| v < b) {
            best = Some((i, v));
        }
    }
    best.expect("at least one run").0
}

/// The files `train` writes per trainer beside `<stem>_runs.{csv,json}`: the kept run's
/// model, its stamp, convergence history and predictions.
fn kept_files(trainer: Trainer) -> [String; 4] {
    let s = stem(trainer);
    [
        format!("{s}.json"),
        format!("{s}.stamp.json"),
        format!("{s}_history.csv"),
        format!("{s}_predictions.csv"),
    ]
}

fn write_runs(out: &Path, trainer: Trainer, runs: &[Run]) -> Result<()> {
    write(
        out.join(format!("{}_runs.csv", stem(trainer))),
        &runs_csv(runs),
    )?;
    write(
        out.join(format!("{}_runs.json", stem(trainer))),
        &serde_json::to_string_pretty(runs)?,
    )
}

/// Run `plan`, write models, histories, predictions and the Table 2 summary into `out`.
pub fn execute(plan: &Plan, out: &Path) -> Result<Vec<Summary>> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let start = Instant::now();
    let (data, prepared) = records(plan)?;
    let mut summaries = Vec::new();
    let log = RunLog::new(plan.trainers.len() * plan.runs);
    for &trainer in &plan.trainers {
        // The crow searches parallelise over the crows; the hybrid rule is sequential, so its
        // independent runs go in parallel instead. Each run is reproducible from its seed alone.
        let bars = MultiProgress::new();
        let one = |r: usize| -> Result<(anfis::Trained, Run)> {
            let total = plan.budget.evaluations() as u64;
            let pb = bars.add(bar(
                total,
                format!("{} run {}/{}", stem(trainer), r + 1, plan.runs),
            ));
            let (trained, record) = crate::run(
                &prepared,
                trainer,
                r,
                plan.seed,
                plan.budget,
                plan.early_stop,
                &mut |rec| {
                    pb.set_position(rec.evaluations.min(total));
                    pb.set_message(format!("rmse {:.5} A", rec.best_rmse));
                },
            )
            .map_err(|e| anyhow::anyhow!("{} run {r}: {e}", stem(trainer)))?;
            let result = format!(
                "rmse {:.5} A (validation {:.5} A, force {:.3} N)",
                record.scores.current_train,
                record.scores.current_validation,
                record.scores.force_train
            );
            log.run_ended(&pb, &result, record.seconds);
            pb.finish_with_message(result);
            Ok((trained, record))
        };
        let results: Vec<(anfis::Trained, Run)> = if trainer == Trainer::Hybrid {
            plan.run_indices()
                .into_par_iter()
                .map(one)
                .collect::<Result<_>>()?
        } else {
            plan.run_indices().map(one).collect::<Result<_>>()?
        };
        let (trained, runs): (Vec<_>, Vec<_>) = results.into_iter().unzip();
        let keep = best_index(trained.iter().map(|t| t.metadata.train_rmse));
        let mut best = trained.into_iter().nth(keep).expect("at least one run");
        let s = crate::score(&best.model, &prepared)?;
        for (n, v) in Scores::NAMES.iter().zip(s.values()) {
            best.metadata.metrics.insert(format!("rmse_{n}"), v);
        }
        let [model, _, history, predictions] = kept_files(trainer).map(|f| out.join(f));
        best.save(&model)
            .map_err(|e| anyhow::anyhow!("saving the {} model: {e}", stem(trainer)))?;
        crate::stamp::write(
            &model,
            crate::stamp::current(
                best.model.content_hash(),
                data.clone(),
                stem(trainer),
                plan.runs,
                plan.seed,
                plan.budget,
                plan.early_stop,
            ),
        )?;
        write(history, &history_csv(&best.history))?;
        write(predictions, &predictions_csv(&best.model, &prepared)?)?;
        write_runs(out, trainer, &runs)?;
        summaries.push(summarize(trainer, &runs));
    }
    write_table(
        plan,
        data,
        &prepared,
        summaries.clone(),
        start.elapsed().as_secs_f64(),
        out,
    )?;
    Ok(summaries)
}

/// `table2.json`: the plan, the data, the baselines, the trainers' summaries.
fn write_table(
    plan: &Plan,
    data: DataConfig,
    prepared: &Prepared,
    summaries: Vec<Summary>,
    seconds: f64,
    out: &Path,
) -> Result<()> {
    let baselines: Vec<BaselineRow> = baseline_scores(prepared)?
        .into_iter()
        .map(|(model, scores)| {
            eprintln!(
                "baseline {}: current rmse train {:.5} A, validation 2/3 {:.5} / {:.5} A",
                model.name(),
                scores.current_train,
                scores.current_validation2,
                scores.current_validation3
            );
            BaselineRow {
                name: model.name(),
                model,
                scores,
            }
        })
        .collect();
    let params = DamperParams::PAPER;
    let mono = prepared.main.monotonicity(&params, 30);
    eprintln!(
        "force strictly monotonic in current on [0, {} A] at {} of {} samples ({:.1} %); largest reversal {:.2} N",
        params.i_max,
        mono.monotonic,
        mono.samples,
        100.0 * mono.monotonic as f64 / mono.samples as f64,
        mono.largest_reversal
    );
    let f = &prepared.main.f;
    let table = Table2 {
        plan,
        data,
        monotonicity: mono,
        summaries,
        baselines,
        force_range: [
            f.iter().copied().fold(f64::INFINITY, f64::min),
            f.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        ],
        seconds,
    };
    write(
        out.join("table2.json"),
        &serde_json::to_string_pretty(&table)?,
    )
}

/// One run of a distributed protocol: the folder `train --only-run K` wrote.
struct Part {
    dir: PathBuf,
    plan: Plan,
}

impl Part {
    fn read(dir: &Path) -> Result<Part> {
        #[derive(Deserialize)]
        struct Head {
            plan: Plan,
        }
        let path = dir.join("table2.json");
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("reading {}", path.display()))?;
        let head: Head =
            serde_json::from_str(&text).with_context(|| format!("parsing {}", path.display()))?;
        Ok(Part {
            dir: dir.to_path_buf(),
            plan: head.plan,
        })
    }

    fn runs(&self, trainer: Trainer) -> Result<Vec<Run>> {
        let path = self.dir.join(format!("{}_runs.json", stem(trainer)));
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("reading {}", path.display()))?;
        serde_json::from_str(&text).with_context(|| format!("parsing {}", path.display()))
    }

    /// The training RMSE the kept model's file records (what `execute` keeps by).
    fn train_rmse(&self, trainer: Trainer) -> Result<f64> {
        let path = self.dir.join(format!("{}.json", stem(trainer)));
        let loaded = anfis::file::load(&path)
            .map_err(|e| anyhow::anyhow!("reading {}: {e}", path.display()))?;
        loaded
            .training
            .map(|t| t.train_rmse)
            .with_context(|| format!("{} has no training metadata", path.display()))
    }
}

/// Merge the runs of one protocol trained apart (`train --only-run K`, one folder each)
/// into `out` as one `train` of the whole protocol writes it: per trainer the kept run's
/// files, every run in `<stem>_runs.{csv,json}`, and `table2.json` with `seconds` as its time.
/// The folders must share one plan (but for the run) and hold each run at most once; runs
/// missing from them are missing from the summaries (their count says so).
pub fn combine(dirs: &[PathBuf], out: &Path, seconds: f64) -> Result<Vec<Summary>> {
    anyhow::ensure!(!dirs.is_empty(), "combine: no run folders given");
    let parts = dirs
        .iter()
        .map(|d| Part::read(d))
        .collect::<Result<Vec<_>>>()?;
    let whole = |p: &Plan| Plan {
        trainers: Vec::new(),
        only_run: None,
        ..p.clone()
    };
    let reference = whole(&parts[0].plan);
    for p in &parts {
        anyhow::ensure!(
            whole(&p.plan) == reference,
            "combine: {} was trained with another plan than {}",
            p.dir.display(),
            parts[0].dir.display()
        );
        anyhow::ensure!(
            p.plan.only_run.is_some(),
            "combine: {} holds a whole protocol, not one run (--only-run)",
            p.dir.display()
        );
    }
    let mut trainers: Vec<Trainer> = Vec::new();
    for t in parts.iter().flat_map(|p| p.plan.trainers.iter().copied()) {
        if !trainers.contains(&t) {
            trainers.push(t);
        }
    }
    trainers.sort_by_key(|t| TRAINERS.iter().position(|x| x == t));
    // Everything is checked before anything is written.
    let mut merged = Vec::new();
    for &trainer in &trainers {
        let mut runs: Vec<(Run, &Part)> = Vec::new();
        for p in parts.iter().filter(|p| p.plan.trainers.contains(&trainer)) {
            runs.extend(p.runs(trainer)?.into_iter().map(|r| (r, p)));
        }
        anyhow::ensure!(
            runs.iter().all(|(r, p)| Some(r.run) == p.plan.only_run),
            "combine: a {} folder holds another run than its plan's",
            stem(trainer)
        );
        runs.sort_by_key(|(r, _)| r.run);
        if let Some(w) = runs.windows(2).find(|w| w[0].0.run == w[1].0.run) {
            anyhow::bail!(
                "combine: {} run {} is in both {} and {}",
                stem(trainer),
                w[0].0.run,
                w[0].1.dir.display(),
                w[1].1.dir.display()
            );
        }
        let rmse = runs
            .iter()
            .map(|(_, p)| p.train_rmse(trainer))
            .collect::<Result<Vec<f64>>>()?;
        let kept = runs[best_index(rmse)].1;
        let runs: Vec<Run> = runs.into_iter().map(|(r, _)| r).collect();
        merged.push((trainer, runs, kept));
    }
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let mut summaries = Vec::new();
    for (trainer, runs, kept) in merged {
        for f in kept_files(trainer) {
            let (from, to) = (kept.dir.join(&f), out.join(&f));
            std::fs::copy(&from, &to)
                .with_context(|| format!("copying {} to {}", from.display(), to.display()))?;
        }
        write_runs(out, trainer, &runs)?;
        summaries.push(summarize(trainer, &runs));
    }
    let plan = Plan {
        trainers,
        ..reference
    };
    let (data, prepared) = records(&plan)?;
    write_table(&plan, data, &prepared, summaries.clone(), seconds, out)?;
    Ok(summaries)
}

/// Seconds one paper-sized fitness evaluation takes here, measured.
pub fn time_one_evaluation() -> Result<f64> {
    let p = prepare(&DataConfig::paper(99), &DamperParams::PAPER)?;
    let structure = anfis::Structure::paper();
    let ante = anfis::grid_antecedents(&structure);
    let mut ls = anfis::LeastSquares::new(&p.train, &structure, anfis::DEFAULT_RIDGE)
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    ls.fit(&ante).map_err(|e| anyhow::anyhow!("{e}"))?;
    let n = 5;
    let start = Instant::now();
    for _ in 0..n {
        ls.fit(&ante).map_err(|e| anyhow::anyhow!("{e}"))?;
    }
    Ok(start.elapsed().as_secs_f64() / n as f64)
}

/// A Markdown Table 2: ours (min and median over runs) beside the paper's minimum training RMSE.
pub fn table2_markdown(summaries: &[Summary]) -> String {
    // Paper Table 2 (RMSE_min, training data); docs/deviations.md reads CSA's 0.12636 as a likely
    // 0.012636.
    let paper = |t: Trainer| match t {
        Trainer::Hybrid => (0.01422, 20.48),
        Trainer::Csa => (0.12636, 16.22),
        Trainer::Icsa => (0.011736, 13.52),
    };
    let mut s = String::from(
        "| trainer | runs | current RMSE min (median) [A] | paper | force RMSE min (median) [N] | paper | validation current min [A] | validation force min [N] |\n|---|---|---|---|---|---|---|---|\n",
    );
    for m in summaries {
        let (pi, pf) = paper(m.trainer);
        let _ = writeln!(
            s,
            "| {} | {} | {:.5} ({:.5}) | {pi} | {:.2} ({:.2}) | {pf} | {:.5} | {:.2} |",
            stem(m.trainer),
            m.runs,
            m.min.current_train,
            m.median.current_train,
            m.min.force_train,
            m.median.force_train,
            m.min.current_validation,
            m.min.force_validation
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::duration;

    #[test]
    fn a_time_left_reads_as_a_person_would() {
        assert_eq!(duration(44.6), "45 s");
        assert_eq!(duration(89.0), "89 s");
        assert_eq!(duration(90.0), "2 min");
        assert_eq!(duration(730.0), "12 min");
        assert_eq!(duration(3900.0), "1 h 05 min");
    }
}
