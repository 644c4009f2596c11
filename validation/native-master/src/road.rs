//! The road of a run: the seeded ISO 8608 road of `seat_cab` (the harmonic synthesis of
//! `validation/src/mrseat/roads.py`, the same numbers for the same seed, with its bump), or a
//! series from a file (`time,z0` CSV, e.g. `python -m mrseat.roads` with another method),
//! evaluated linearly between samples exactly as `numpy.interp` does.

use std::path::Path;

use anyhow::{Context, Result, anyhow, bail};

/// Where the road comes from.
#[derive(Debug, Clone)]
pub enum RoadSource {
    Generated(seat_cab::Road),
    Samples(Samples),
}

impl RoadSource {
    /// `z_0(t)` \[m\]; `t` must lie in the road's span.
    pub fn at(&self, t: f64) -> Result<f64> {
        match self {
            RoadSource::Generated(r) => r.at(t).ok_or_else(|| {
                anyhow!("time {t} s leaves the road's span [0, {}] s", r.duration())
            }),
            RoadSource::Samples(s) => s.at(t),
        }
    }

    /// The road of `spec`.
    pub fn generate(spec: &seat_cab::RoadSpec) -> Result<Self> {
        Ok(RoadSource::Generated(
            seat_cab::Road::generate(spec).map_err(|e| anyhow!("road: {e}"))?,
        ))
    }
}

/// A sampled road.
#[derive(Debug, Clone, PartialEq)]
pub struct Samples {
    t: Vec<f64>,
    z0: Vec<f64>,
}

impl Samples {
    /// `t` strictly increasing, both finite, at least 2 samples.
    pub fn new(t: Vec<f64>, z0: Vec<f64>) -> Result<Self> {
        if t.len() < 2 || t.len() != z0.len() {
            bail!(
                "a road needs time and z0 of the same length >= 2, got {} and {}",
                t.len(),
                z0.len()
            );
        }
        if let Some(k) = (0..t.len()).find(|&k| !(t[k].is_finite() && z0[k].is_finite())) {
            bail!(
                "road sample {k} is not finite (t = {}, z0 = {})",
                t[k],
                z0[k]
            );
        }
        if let Some(k) = (1..t.len()).find(|&k| t[k] <= t[k - 1]) {
            bail!("road time is not strictly increasing at sample {k}");
        }
        Ok(Self { t, z0 })
    }

    /// Read a `time,z0` CSV file.
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("reading the road file {}", path.display()))?;
        let mut lines = text.lines();
        if lines.next().map(str::trim) != Some("time,z0") {
            bail!(
                "{}: the first line must be the header `time,z0`",
                path.display()
            );
        }
        let (mut t, mut z0) = (Vec::new(), Vec::new());
        for (k, line) in lines.enumerate().filter(|(_, l)| !l.trim().is_empty()) {
            let parse = |s: Option<&str>| -> Result<f64> {
                let s = s.context("missing column")?.trim();
                s.parse().with_context(|| format!("{s:?} is not a number"))
            };
            let mut cols = line.split(',');
            let row = (parse(cols.next()), parse(cols.next()));
            let (Ok(tk), Ok(zk)) = row else {
                bail!(
                    "{} line {}: expected `time,z0`, got {line:?}",
                    path.display(),
                    k + 2
                );
            };
            t.push(tk);
            z0.push(zk);
        }
        Self::new(t, z0).with_context(|| format!("road file {}", path.display()))
    }

    pub fn start(&self) -> f64 {
        self.t[0]
    }

    pub fn end(&self) -> f64 {
        self.t[self.t.len() - 1]
    }

    /// `numpy.interp(x, t, z0)`; `x` must lie in the road's span (to 1e-9 of it).
    pub fn at(&self, x: f64) -> Result<f64> {
        let (t, z) = (&self.t, &self.z0);
        let slack = 1e-9 * (self.end() - self.start());
        if !(x >= self.start() - slack && x <= self.end() + slack) {
            bail!(
                "time {x} s leaves the road's span [{}, {}] s",
                self.start(),
                self.end()
            );
        }
        let last = t.len() - 1;
        if x >= t[last] {
            return Ok(z[last]);
        }
        if x < t[0] {
            return Ok(z[0]);
        }
        // j with t[j] <= x < t[j+1].
        let j = t.partition_point(|&tk| tk <= x) - 1;
        let slope = (z[j + 1] - z[j]) / (t[j + 1] - t[j]);
        Ok(slope * (x - t[j]) + z[j])
    }
}
