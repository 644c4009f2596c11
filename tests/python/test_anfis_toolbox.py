"""Independent check of the trained inverse models: anfis-toolbox's TSK ANFIS built with the
parameters of our model files gives the same outputs as the Rust forward pass (recorded in
``models/<stem>_predictions.csv`` by ``train``) within rtol 1e-7."""

import csv
import json
import os
from pathlib import Path

import numpy as np
import pytest
from anfis_toolbox.membership import GaussianMF
from anfis_toolbox.model import TSKANFIS

ROOT = Path(__file__).resolve().parents[2]
STEMS = ("anfis", "csa_anfis", "icsa_anfis")


def models_dir() -> Path:
    d = Path(os.environ.get("MR_SEAT_MODELS", ROOT / "models"))
    if not (d / "icsa_anfis.json").is_file():
        pytest.fail(
            f"no trained models in {d}: run `cargo run --release -p export` first"
        )
    return d


def toolbox_model(path: Path) -> tuple[TSKANFIS, list[dict]]:
    m = json.loads(path.read_text())
    names = m["structure"]["input_names"]
    mfs = {
        n: [GaussianMF(c, s) for c, s in zip(cs, ss, strict=True)]
        for n, cs, ss in zip(names, m["centres"], m["sigmas"], strict=True)
    }
    model = TSKANFIS(mfs)
    model.consequent_layer.parameters = np.array(m["consequents"], dtype=float)
    return model, m["scaling"]


def recorded(path: Path, every: int = 7) -> tuple[np.ndarray, np.ndarray]:
    """Inputs (x, v, F, I(k-1)) and the Rust model's output, from the predictions file."""
    rows, out, prev = [], [], {}
    with path.open() as f:
        for i, r in enumerate(csv.DictReader(f)):
            record = "main" if r["record"] in ("train", "validation") else r["record"]
            k = int(r["k"])
            if k > 0 and i % every == 0:
                rows.append(
                    [
                        float(r["stroke"]),
                        float(r["stroke_velocity"]),
                        float(r["force"]),
                        prev[record],
                    ]
                )
                out.append(float(r["current_predicted"]))
            prev[record] = float(r["current"])
    return np.array(rows), np.array(out)


@pytest.mark.parametrize("stem", STEMS)
def test_toolbox_forward_pass_matches_ours(stem: str) -> None:
    d = models_dir()
    model, scaling = toolbox_model(d / f"{stem}.json")
    x, ours = recorded(d / f"{stem}_predictions.csv")
    assert len(ours) > 1000
    lo = np.array([s["min"] for s in scaling])
    hi = np.array([s["max"] for s in scaling])
    z = (x - 0.5 * (lo + hi)) * (20.0 / (hi - lo))
    theirs = model.predict(z).ravel()
    # anfis-toolbox normalises by (sum of firing strengths + 1e-8) (NormalizationLayer); undo that
    # epsilon with the toolbox's own firing strengths so the comparison is of the same formula.
    strength = model.rule_layer.forward(model.membership_layer.forward(z)).sum(axis=1)
    theirs = theirs * (strength + 1e-8) / strength
    np.testing.assert_allclose(theirs, ours, rtol=1e-7, atol=1e-12)
