//! `train closed-loop`: the inverse models on what the closed loop really asks.
//! The run table of an `adrc_exact` co-simulation gives, per communication step, the stroke, its
//! velocity, the force the controller asked for and the current the exact inverse of the damper
//! model commanded for it. Each model predicts that current from `(x(k), ẋ(k), F_demand(k), I(k−1))`
//! (its output clamped to `[0, I_max]`, as the controller clamps its command); the exact inverse's
//! own error there is the force it could not deliver, `rms(force − force_demand)`.

use std::path::Path;

use anyhow::{Context, Result, bail};
use serde::Serialize;

use crate::Baseline;
use crate::training::{TRAINERS, stem};

/// The run-table columns read, by their names in the table's header.
const COLUMNS: [&str; 5] = [
    "stroke",
    "stroke_velocity",
    "force_demand",
    "current",
    "force",
];

/// A predictor of `I(k)` from `(x(k), ẋ(k), F(k), I(k−1))`.
type Predictor = Box<dyn Fn(&[f64; 4]) -> f64>;

#[derive(Serialize)]
struct Row {
    name: String,
    current_rmse: f64,
}

#[derive(Serialize)]
struct Report {
    series: String,
    samples: usize,
    i_max: f64,
    /// Share of samples whose demanded force lies outside the training record's force range.
    outside_training_force: f64,
    /// The exact inverse: rms of the delivered minus the demanded force [N].
    exact_force_error: f64,
    models: Vec<Row>,
}

fn read_table(path: &Path) -> Result<Vec<[f64; 5]>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let idx = COLUMNS.map(|c| header.iter().position(|h| h.trim() == c));
    if let Some(k) = idx.iter().position(Option::is_none) {
        bail!("{}: no column {:?}", path.display(), COLUMNS[k]);
    }
    let idx = idx.map(Option::unwrap);
    lines
        .enumerate()
        .map(|(n, line)| {
            let cells: Vec<&str> = line.split(',').collect();
            let mut row = [0.0; 5];
            for (r, &j) in row.iter_mut().zip(&idx) {
                *r = cells
                    .get(j)
                    .and_then(|c| c.trim().parse::<f64>().ok())
                    .filter(|v| v.is_finite())
                    .with_context(|| format!("{}: line {}: bad number", path.display(), n + 2))?;
            }
            Ok(row)
        })
        .collect()
}

/// Score every model of `models` and the baselines of its `table2.json` on the series; write
/// `closed_loop.json` into `models`.
pub fn run(series: &Path, models: &Path, i_max: f64) -> Result<()> {
    let rows = read_table(series)?;
    if rows.len() < 2 {
        bail!("{}: fewer than two samples", series.display());
    }
    let t2: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(models.join("table2.json"))
            .with_context(|| format!("reading {}", models.join("table2.json").display()))?,
    )?;
    let mut predictors: Vec<(String, Predictor)> = Vec::new();
    for t in TRAINERS {
        let path = models.join(format!("{}.json", stem(t)));
        let m = anfis::file::load(&path)
            .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?
            .model;
        predictors.push((stem(t).into(), Box::new(move |r| m.eval(r))));
    }
    let baselines = t2["baselines"]
        .as_array()
        .context("table2.json has no baselines (retrain with the `train` binary)")?;
    for b in baselines {
        let model: Baseline = serde_json::from_value(b["model"].clone())?;
        predictors.push((model.name().into(), Box::new(move |r| model.eval(r))));
    }
    let (f_lo, f_hi) = training_force_range(&t2)?;
    let n = rows.len() - 1;
    let models_out = predictors
        .iter()
        .map(|(name, f)| {
            let sum: f64 = (1..rows.len())
                .map(|k| {
                    let r = &rows[k];
                    let p = f(&[r[0], r[1], r[2], rows[k - 1][3]]).clamp(0.0, i_max);
                    (p - r[3]).powi(2)
                })
                .sum();
            Row {
                name: name.clone(),
                current_rmse: (sum / n as f64).sqrt(),
            }
        })
        .collect();
    let outside = rows[1..]
        .iter()
        .filter(|r| r[2] < f_lo || r[2] > f_hi)
        .count() as f64
        / n as f64;
    let exact = (rows[1..].iter().map(|r| (r[4] - r[2]).powi(2)).sum::<f64>() / n as f64).sqrt();
    let report = Report {
        series: series.display().to_string(),
        samples: n,
        i_max,
        outside_training_force: outside,
        exact_force_error: exact,
        models: models_out,
    };
    for m in &report.models {
        println!(
            "{}: current rmse {:.5} A on the closed loop's demands",
            m.name, m.current_rmse
        );
    }
    println!(
        "exact inverse: rms(force - force_demand) {exact:.3} N; {:.1} % of the demands outside the training force range",
        100.0 * outside
    );
    let out = models.join("closed_loop.json");
    std::fs::write(&out, serde_json::to_string_pretty(&report)?)
        .with_context(|| format!("writing {}", out.display()))?;
    println!("wrote {}", out.display());
    Ok(())
}

/// The training record's force range [N], as `train` recorded it.
fn training_force_range(t2: &serde_json::Value) -> Result<(f64, f64)> {
    let r = &t2["force_range"];
    match (r[0].as_f64(), r[1].as_f64()) {
        (Some(lo), Some(hi)) => Ok((lo, hi)),
        _ => bail!("table2.json has no force_range (retrain with the `train` binary)"),
    }
}
