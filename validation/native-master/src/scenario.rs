//! Runs with the seconds their metrics drop, evaluated in parallel on rayon (fresh FMU instances
//! per run).

use anyhow::{Context, Result};
use rayon::prelude::*;

use crate::cosim::{Master, Run};
use crate::metrics::{Metrics, metrics};

#[derive(Debug, Clone)]
pub struct Scenario {
    pub run: Run,
    /// Seconds dropped before the metrics (start-up transient).
    pub drop_first: f64,
}

impl Master {
    /// The metrics of one scenario.
    pub fn evaluate(&self, s: &Scenario) -> Result<Metrics> {
        let table = self
            .simulate(&s.run)
            .with_context(|| format!("scenario {}", s.run.name))?;
        metrics(&table, s.drop_first).with_context(|| format!("scenario {}", s.run.name))
    }

    /// The metrics of every scenario, in order; runs in parallel. The first error fails all.
    pub fn evaluate_all(&self, scenarios: &[Scenario]) -> Result<Vec<Metrics>> {
        scenarios.par_iter().map(|s| self.evaluate(s)).collect()
    }
}
