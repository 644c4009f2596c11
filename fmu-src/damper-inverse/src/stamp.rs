//! Stamps of trained model files: `<stem>.stamp.json` beside `<stem>.json` records what produced the
//! model (damper parameters, data configuration, trainer settings, file format) and the model's
//! content hash, with a SHA-256 over all of it. Packing refuses a model whose stamp is missing,
//! edited, or names other damper parameters, data or format than the code has now.

use std::path::{Path, PathBuf};

use crate::{Budget, DataConfig};
use anyhow::{Context, Result, bail};
use mr_damper::DamperParams;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

/// Version of the stamp's own layout.
const STAMP_VERSION: u32 = 1;

/// What produced a model file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Producer {
    pub stamp_version: u32,
    pub model_format_version: u32,
    /// The model's content hash (`anfis` verifies it on load).
    pub model_hash: String,
    pub damper: DamperParams,
    pub data: DataConfig,
    pub trainer: String,
    pub runs: usize,
    pub seed: u64,
    pub budget: Budget,
    pub early_stop: bool,
}

#[derive(Debug, Serialize, Deserialize)]
struct Stamp<P> {
    produced_by: P,
    hash: String,
}

fn digest<P: Serialize>(p: &P) -> Result<String> {
    let text = serde_json::to_string(p)?;
    let d = Sha256::digest(text.as_bytes());
    Ok(format!(
        "sha256:{}",
        d.iter().map(|b| format!("{b:02x}")).collect::<String>()
    ))
}

/// The stamp file of model file `model`.
pub fn path_of(model: &Path) -> PathBuf {
    model.with_extension("stamp.json")
}

/// A producer with the code's current damper parameters and format, for the given trainer settings.
#[allow(clippy::too_many_arguments)]
pub fn current(
    model_hash: String,
    data: DataConfig,
    trainer: &str,
    runs: usize,
    seed: u64,
    budget: Budget,
    early_stop: bool,
) -> Producer {
    Producer {
        stamp_version: STAMP_VERSION,
        model_format_version: anfis::file::VERSION,
        model_hash,
        damper: DamperParams::PAPER,
        data,
        trainer: trainer.to_owned(),
        runs,
        seed,
        budget,
        early_stop,
    }
}

/// Write the stamp of `model`.
pub fn write(model: &Path, producer: Producer) -> Result<()> {
    write_record(model, producer)
}

/// Write the stamp of `model` with the record `producer` of what produced it (any model kind).
pub fn write_record<P: Serialize>(model: &Path, producer: P) -> Result<()> {
    let stamp = Stamp {
        hash: digest(&producer)?,
        produced_by: producer,
    };
    let path = path_of(model);
    std::fs::write(&path, serde_json::to_string_pretty(&stamp)? + "\n")
        .with_context(|| format!("writing {}", path.display()))
}

/// Check that `model` was produced by what the code would use now; the error names the file and
/// every field that differs.
pub fn check(model: &Path) -> Result<()> {
    let retrain = "retrain it: cargo run --release -p damper-inverse --bin train (or delete it to train with the default budget)";
    check_record(model, retrain, |found: &Producer, model_hash| Producer {
        model_hash,
        data: DataConfig::paper(found.data.seed),
        ..current(
            String::new(),
            found.data.clone(),
            &found.trainer,
            found.runs,
            found.seed,
            found.budget,
            found.early_stop,
        )
    })
}

/// Check `model`'s stamp (a record of type `P`) against `want(found, hash)`: the record the code
/// would write now for the stamped one `found` and the model's content hash `hash`. The error
/// names the file and every field that differs, and ends with `retrain`.
pub fn check_record<P: Serialize + DeserializeOwned>(
    model: &Path,
    retrain: &str,
    want: impl FnOnce(&P, String) -> P,
) -> Result<()> {
    let path = path_of(model);
    let text = std::fs::read_to_string(&path).with_context(|| {
        format!(
            "{} has no readable stamp {}; {retrain}",
            model.display(),
            path.display()
        )
    })?;
    let stamp: Stamp<P> = serde_json::from_str(&text).with_context(|| {
        format!(
            "{} is not a stamp of this code's layout (another version, or not a stamp); {retrain}",
            path.display()
        )
    })?;
    if digest(&stamp.produced_by)? != stamp.hash {
        bail!(
            "{}: the stamp's hash does not match its content (edited?); {retrain}",
            path.display()
        );
    }
    let found = &stamp.produced_by;
    let loaded = anfis::file::load(model).map_err(|e| anyhow::anyhow!("{e}"))?;
    let want = want(found, loaded.hash);
    let (a, b) = (serde_json::to_value(&want)?, serde_json::to_value(found)?);
    let differs: Vec<String> = a
        .as_object()
        .into_iter()
        .flatten()
        .filter(|(k, v)| b.get(k.as_str()) != Some(v))
        .map(|(k, v)| {
            format!(
                "{k}: stamped {}, now {v}",
                b.get(k.as_str())
                    .map_or("nothing".into(), ToString::to_string)
            )
        })
        .collect();
    if !differs.is_empty() {
        bail!(
            "{} is stale ({}); {retrain}",
            model.display(),
            differs.join("; ")
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trained(dir: &Path) -> PathBuf {
        let structure = anfis::Structure::new(2, 2).unwrap();
        let scaling = anfis::Scaling::new(vec![
            anfis::InputRange {
                min: -1.0,
                max: 1.0
            };
            2
        ]);
        let ante = anfis::grid_antecedents(&structure);
        let model = anfis::Anfis::new(
            structure.clone(),
            scaling,
            ante,
            vec![0.5; structure.n_consequents()],
        )
        .unwrap();
        let path = dir.join("anfis.json");
        anfis::file::save(&path, &model, None).unwrap();
        let budget = Budget {
            population: 2,
            iterations: 3,
        };
        let p = current(
            model.content_hash(),
            DataConfig::paper(7),
            "anfis",
            1,
            1,
            budget,
            true,
        );
        write(&path, p).unwrap();
        path
    }

    fn edit(path: &Path, f: impl FnOnce(&mut Producer)) {
        let stamp_path = path_of(path);
        let mut s: Stamp<Producer> =
            serde_json::from_str(&std::fs::read_to_string(&stamp_path).unwrap()).unwrap();
        f(&mut s.produced_by);
        write(path, s.produced_by).unwrap();
    }

    #[test]
    fn a_fresh_stamp_passes_and_stale_ones_are_named() {
        let dir = tempfile::tempdir().unwrap();
        let path = trained(dir.path());
        check(&path).unwrap();

        edit(&path, |p| p.damper.k0 = 2.0);
        let e = check(&path).unwrap_err().to_string();
        assert!(
            e.contains("anfis.json is stale") && e.contains("damper: stamped"),
            "{e}"
        );
        assert!(e.contains("\"k0\":2.0"), "{e}");

        let path = trained(dir.path());
        edit(&path, |p| p.data.duration = 1.0);
        let e = check(&path).unwrap_err().to_string();
        assert!(
            e.contains("data: stamped") && !e.contains("damper: stamped"),
            "{e}"
        );

        let path = trained(dir.path());
        let mut text = std::fs::read_to_string(path_of(&path)).unwrap();
        text = text.replace("\"runs\": 1", "\"runs\": 2");
        std::fs::write(path_of(&path), text).unwrap();
        let e = check(&path).unwrap_err().to_string();
        assert!(e.contains("does not match its content"), "{e}");

        std::fs::remove_file(path_of(&path)).unwrap();
        let e = check(&path).unwrap_err().to_string();
        assert!(e.contains("has no readable stamp"), "{e}");
    }
}
