//! The packed resources of an FMU: the files its table names from `models/`, the trained models
//! among them (the inverses, `mpc_anfis`'s policies) checked against their stamps (and trained with
//! a small budget first when missing).

use std::path::Path;

use anyhow::{Context, Result};
use damper_inverse::explicit_mpc::{self, DaggerPlan, Sensing};
use damper_inverse::stamp;
use damper_inverse::training::{Plan, TRAINERS, execute, stem};

use anfis::Trainer;
use seat_controller::{POLICY_FILES, SENSOR_MODES};

/// The resource files `names` from `models`, training every missing model with
/// [`Plan::default_budget`] (a policy: [`DaggerPlan::quick`], its filter told the noise variances
/// of the start values) first; a model whose
/// stamp says it was produced for other damper parameters, data, teacher or file format is
/// refused (`stamp::check`, `explicit_mpc::check`).
pub fn resources(names: &[&str], models: &Path) -> Result<Vec<export::Entry>> {
    let missing: Vec<Trainer> = TRAINERS
        .into_iter()
        .filter(|&t| {
            let file = format!("{}.json", stem(t));
            names.contains(&file.as_str()) && !models.join(&file).is_file()
        })
        .collect();
    if !missing.is_empty() {
        eprintln!(
            "no trained {} in {}: training with the default budget (the `train` binary sets another)",
            missing
                .iter()
                .map(|&t| stem(t))
                .collect::<Vec<_>>()
                .join(", "),
            models.display()
        );
        execute(
            &Plan {
                trainers: missing,
                ..Plan::default_budget()
            },
            models,
        )?;
    }
    for (policy, mode) in POLICY_FILES.iter().zip(SENSOR_MODES) {
        if names.contains(policy) && !models.join(policy).is_file() {
            eprintln!(
                "no trained {policy} in {}: training it with the small plan (`train mpc-anfis --sensors {mode}` trains the full one)",
                models.display()
            );
            explicit_mpc::train(&DaggerPlan::quick(), Sensing::named(mode)?, models)?;
        }
    }
    names
        .iter()
        .map(|n| {
            let path = models.join(n);
            if TRAINERS.iter().any(|&t| format!("{}.json", stem(t)) == *n) {
                stamp::check(&path)?;
            } else if POLICY_FILES.contains(n) {
                explicit_mpc::check(&path)?;
            }
            let bytes =
                std::fs::read(&path).with_context(|| format!("reading {}", path.display()))?;
            Ok(export::Entry {
                path: (*n).to_owned(),
                bytes,
            })
        })
        .collect()
}
