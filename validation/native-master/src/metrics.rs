//! The tuner's objective figures as `mrseat.cosim.run_metrics` computes them: the samples at
//! `t >= t_0 + drop_first` (`mrseat.metrics.drop_initial`), then `rms = sqrt(mean(x²))`.

use anyhow::{Result, bail};
use serde::Serialize;

use crate::table::Table;

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Metrics {
    /// rms driver acceleration `z̈_b` (m/s²).
    pub rms_driver_acc: f64,
    /// rms damper stroke (m).
    pub rms_stroke: f64,
}

pub fn metrics(table: &Table, drop_first: f64) -> Result<Metrics> {
    if !(drop_first.is_finite() && drop_first >= 0.0) {
        bail!("drop_first must be >= 0 s, got {drop_first}");
    }
    let t = table.column("time")?;
    let t0 = t.first().copied().unwrap_or(0.0);
    let kept: Vec<usize> = (0..t.len()).filter(|&k| t[k] >= t0 + drop_first).collect();
    if kept.is_empty() {
        bail!("dropping {drop_first} s leaves nothing of the run");
    }
    let rms =
        |x: &[f64]| (kept.iter().map(|&k| x[k] * x[k]).sum::<f64>() / kept.len() as f64).sqrt();
    Ok(Metrics {
        rms_driver_acc: rms(&table.column("driver_acceleration")?),
        rms_stroke: rms(&table.column("stroke")?),
    })
}
