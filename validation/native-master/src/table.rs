//! A run's table: one row per communication step, the columns of `validation/src/mrseat/columns.json`
//! (the one list the fmpy master, this master and the report share), in that order.

use std::sync::LazyLock;

use anyhow::{Context, Result, anyhow, bail};

/// What a column records.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Field {
    Time,
    Z0,
    Zb,
    Zs,
    Zc,
    DriverAcceleration,
    SeatAcceleration,
    CabAcceleration,
    Stroke,
    StrokeVelocity,
    Current,
    Force,
    ForceDemand,
    Disturbance,
    ForceCommand,
}

impl Field {
    fn of(name: &str) -> Option<Field> {
        Some(match name {
            "time" => Field::Time,
            "z0" => Field::Z0,
            "z_b" => Field::Zb,
            "z_s" => Field::Zs,
            "z_c" => Field::Zc,
            "driver_acceleration" => Field::DriverAcceleration,
            "seat_acceleration" => Field::SeatAcceleration,
            "cab_acceleration" => Field::CabAcceleration,
            "stroke" => Field::Stroke,
            "stroke_velocity" => Field::StrokeVelocity,
            "current" => Field::Current,
            "force" => Field::Force,
            "force_demand" => Field::ForceDemand,
            "disturbance_estimate" => Field::Disturbance,
            "force_command" => Field::ForceCommand,
            _ => return None,
        })
    }
}

/// The columns in order, with what each records.
pub(crate) struct Layout {
    pub names: Vec<String>,
    pub fields: Vec<Field>,
}

fn layout() -> Result<Layout> {
    let names: Vec<String> = serde_json::from_str(include_str!("../../src/mrseat/columns.json"))
        .context("validation/src/mrseat/columns.json is a JSON list of names")?;
    let fields = names
        .iter()
        .map(|n| {
            Field::of(n).ok_or_else(|| anyhow!("columns.json: this master does not record {n:?}"))
        })
        .collect::<Result<Vec<_>>>()?;
    for f in [Field::Time, Field::DriverAcceleration, Field::Stroke] {
        if !fields.contains(&f) {
            bail!("columns.json lacks a column the metrics need ({f:?})");
        }
    }
    Ok(Layout { names, fields })
}

/// The layout of every table (from `columns.json`; a bad list fails the first run loudly).
pub(crate) static LAYOUT: LazyLock<Result<Layout, String>> =
    LazyLock::new(|| layout().map_err(|e| format!("{e:#}")));

pub(crate) fn the_layout() -> Result<&'static Layout> {
    LAYOUT.as_ref().map_err(|e| anyhow!("{e}"))
}

/// The column names of a table, in order.
pub fn columns() -> Result<Vec<String>> {
    Ok(the_layout()?.names.clone())
}

/// One row per communication step (row `k` at `t_k⁺`, as the fmpy master records it).
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    pub step: f64,
    pub(crate) width: usize,
    pub(crate) data: Vec<f64>,
}

impl Table {
    pub(crate) fn with_capacity(step: f64, rows: usize) -> Result<Self> {
        let width = the_layout()?.names.len();
        Ok(Table {
            step,
            width,
            data: Vec::with_capacity(rows * width),
        })
    }

    pub fn rows(&self) -> usize {
        self.data.len() / self.width
    }

    pub fn row(&self, k: usize) -> &[f64] {
        &self.data[k * self.width..(k + 1) * self.width]
    }

    pub fn column(&self, name: &str) -> Result<Vec<f64>> {
        let j = the_layout()?
            .names
            .iter()
            .position(|c| c == name)
            .ok_or_else(|| anyhow!("no column {name:?}"))?;
        Ok((0..self.rows())
            .map(|k| self.data[k * self.width + j])
            .collect())
    }

    /// CSV with a header line, every value round-trip exact.
    pub fn to_csv(&self) -> Result<String> {
        let mut s = the_layout()?.names.join(",");
        s.push('\n');
        for k in 0..self.rows() {
            let line: Vec<String> = self.row(k).iter().map(|v| format!("{v:?}")).collect();
            s.push_str(&line.join(","));
            s.push('\n');
        }
        Ok(s)
    }

    /// NumPy's `.npy` (format 1.0, little-endian float64, C order, rows × columns).
    pub fn to_npy(&self) -> Vec<u8> {
        let mut header = format!(
            "{{'descr': '<f8', 'fortran_order': False, 'shape': ({}, {}), }}",
            self.rows(),
            self.width
        );
        // Magic (6) + version (2) + header length (2) + header, padded to 64 bytes with '\n' last.
        let total = 10 + header.len() + 1;
        header.push_str(&" ".repeat((64 - total % 64) % 64));
        header.push('\n');
        let mut out = Vec::with_capacity(10 + header.len() + 8 * self.data.len());
        out.extend_from_slice(b"\x93NUMPY\x01\x00");
        out.extend_from_slice(&(header.len() as u16).to_le_bytes());
        out.extend_from_slice(header.as_bytes());
        for v in &self.data {
            out.extend_from_slice(&v.to_le_bytes());
        }
        out
    }
}
