//! The inverse damper model's data and training protocol: records simulated on the forward damper
//! model (docs/equations.md, paper Sect. 5.1) and the Table 2 protocol over the three trainers of
//! the `anfis` crate. Neither the damper nor the ANFIS crate knows of the other; this crate joins
//! them. The `train` binary trains the models, runs the Table 2 protocol and scores models on a
//! closed loop's demands; `stamp` records what produced a model file, for the packer to check.
//! `explicit_mpc` trains strategy `mpc_anfis`'s policies, one per sensor configuration, on the
//! `mpc` law's decisions (DAgger).

pub mod baselines;
pub mod closed_loop;
pub mod dataset;
pub mod excitation;
pub mod explicit_mpc;
pub mod protocol;
pub mod stamp;
pub mod training;

pub use baselines::{Baseline, baseline_scores};
pub use dataset::{DataConfig, DataError, INPUT_NAMES, Monotonicity, Series, simulate};
pub use protocol::{
    Budget, Prepared, Run, Scores, Summary, prepare, prepare_noisy, run, score, score_with,
    summarize,
};
