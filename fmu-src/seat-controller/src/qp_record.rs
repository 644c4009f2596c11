//! The `mpc` law's box QPs as it solves them, for the solver benchmark
//! (`examples/qp_solvers.rs`; feature `qp-bench`, never in the FMU build). Once [`start`]ed on a
//! thread, every solve of the law on that thread is kept: its Hessian, linear term, bounds,
//! stopping rules and warm start.

use std::cell::RefCell;

pub use crate::laws::mpc::qp::{BoxQp, QpFailure, Settings};

/// One solve's data.
#[derive(Clone, Debug)]
pub struct Instance {
    /// Index into [`Record::hessians`].
    pub hessian: usize,
    pub c: Vec<f64>,
    pub lo: Vec<f64>,
    pub hi: Vec<f64>,
    /// The plan the solve started from.
    pub warm: Vec<f64>,
    pub settings: Settings,
}

/// The solves since [`start`], in order.
#[derive(Clone, Debug, Default)]
pub struct Record {
    /// The distinct Hessians (row-major), one per law built.
    pub hessians: Vec<Vec<f64>>,
    pub instances: Vec<Instance>,
}

thread_local! {
    static RECORD: RefCell<Option<Record>> = const { RefCell::new(None) };
}

/// Starts (or restarts) recording on this thread.
pub fn start() {
    RECORD.with(|r| *r.borrow_mut() = Some(Record::default()));
}

/// Stops recording and returns what was recorded (`None` when it was not started).
pub fn take() -> Option<Record> {
    RECORD.with(|r| r.borrow_mut().take())
}

/// Called by the law before each solve.
pub(crate) fn note(
    qp: &BoxQp,
    c: &[f64],
    lo: &[f64],
    hi: &[f64],
    warm: &[f64],
    settings: Settings,
) {
    RECORD.with(|r| {
        if let Some(record) = r.borrow_mut().as_mut() {
            let h = qp.hessian();
            if record.hessians.last() != Some(&h) {
                record.hessians.push(h);
            }
            record.instances.push(Instance {
                hessian: record.hessians.len() - 1,
                c: c.to_vec(),
                lo: lo.to_vec(),
                hi: hi.to_vec(),
                warm: warm.to_vec(),
                settings,
            });
        }
    });
}
