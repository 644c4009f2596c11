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

/// The resource files `names` from `models`, training every missing model first: an inverse with
/// [`Plan::default_budget`], a policy with [`DaggerPlan::quick`] and its filter told the start
/// values' noise variances. A model whose stamp says it was produced for other damper parameters,
/// data, teacher, sensor configuration or file format is refused (`stamp::check`,
/// `explicit_mpc::check`).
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
            let sensing = Sensing::named(mode)?;
            let (r_a, r_stroke) = sensing.variances();
            eprintln!(
                "no trained {policy} in {}: training it with the small plan, its filter told r_a = {r_a}, r_stroke = {r_stroke} (the start values; `train mpc-anfis --sensors {mode}` trains the full one, validation/run for the simulated sensors)",
                models.display()
            );
            explicit_mpc::train(&DaggerPlan::quick(), sensing, models)?;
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
