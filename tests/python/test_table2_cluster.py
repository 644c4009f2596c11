"""The Table 2 protocol on dask (`mrseat.table2_cluster`) at CI size: every run a task on a
local cluster, the runs combined by `train combine`; a run that fails (here: every CSA run, by a
wrapper around the `train` program that exits as a diverging training would) is recorded with
its reason, the others complete and are combined, the command exits non-zero and the report's
Table 2 section names the failures."""

import json

import pytest
from conftest import REPO
from mrseat import table2_cluster
from mrseat.report.document import Doc
from mrseat.report.inputs import Inputs
from mrseat.report.table2 import distributed, paper_scale


@pytest.fixture(scope="module")
def train_program():
    path = REPO / table2_cluster.DEFAULT_TRAIN
    if not path.is_file():
        pytest.fail(
            f"{path} is missing: cargo build --release -p damper-inverse", pytrace=False
        )
    return path


def test_a_failed_run_is_recorded_the_others_are_combined(tmp_path, train_program):
    wrapper = tmp_path / "train"
    wrapper.write_text(
        "#!/bin/sh\n"
        'case "$*" in *"--trainer csa"*) echo "csa run: NaN in the fitness" >&2; exit 3;; esac\n'
        f'exec {train_program} "$@"\n'
    )
    wrapper.chmod(0o755)
    out = tmp_path / "models"
    args = ["--out", str(out), "--runs", "2", "--population", "2", "--iterations", "2"]
    args += ["--trainers", "hybrid", "csa", "--workers", "1", "--train", str(wrapper)]
    assert table2_cluster.main(args) == 1
    record = json.loads((out / "cluster.json").read_text())
    status = {(t["trainer"], t["run"]): t for t in record["tasks"]}
    assert {k: t["status"] for k, t in status.items()} == {
        ("hybrid", 0): "ok",
        ("hybrid", 1): "ok",
        ("csa", 0): "failed",
        ("csa", 1): "failed",
    }
    assert "exit 3: csa run: NaN in the fitness" in status[("csa", 0)]["error"]
    assert (out / "anfis.json").is_file() and not (out / "csa_anfis.json").exists()
    table = json.loads((out / "table2.json").read_text())
    assert [(s["trainer"], s["runs"]) for s in table["summaries"]] == [("hybrid", 2)]
    assert table["plan"]["runs"] == 2 and "only_run" not in table["plan"]
    doc = Doc("t")
    distributed(doc, Inputs(out, tmp_path, tmp_path, tmp_path))
    assert "2 worker" not in doc.markdown() and "1 worker(s)" in doc.markdown()
    assert sorted(doc.missing) == [
        f"Table 2: csa run {k} failed: {status[('csa', k)]['error']}" for k in (0, 1)
    ]
    # The same output as the report's paper-scale part, beside other main-job models.
    doc = Doc("t")
    paper_scale(
        doc, Inputs(tmp_path / "none", tmp_path, tmp_path, tmp_path, paper_scale=out)
    )
    text = doc.markdown()
    assert "Table 2 at the paper's protocol (dask)" in text
    assert "population × iterations = 2 × 2" in text and "1 worker(s)" in text
    assert "| ANFIS | 2 |" in text, text
    assert any("csa run 0 failed" in m for m in doc.missing)
    # Scored on the closed loop's demands (`train closed-loop`, which needs every trainer's
    # model): missing here, so the part says so and the report fails.
    assert any("closed_loop.json` does not exist" in m for m in doc.missing), (
        doc.missing
    )
    (out / "closed_loop.json").write_text(
        json.dumps(
            {
                "series": "v1_random_s0_adrc_exact.csv",
                "samples": 10,
                "i_max": 3.0,
                "outside_training_force": 0.25,
                "exact_force_error": 1.5,
                "models": [{"name": "anfis", "current_rmse": 0.123456}],
            }
        )
    )
    doc = Doc("t")
    paper_scale(
        doc, Inputs(tmp_path / "none", tmp_path, tmp_path, tmp_path, paper_scale=out)
    )
    assert "| ANFIS | 0.12346 |" in doc.markdown(), doc.markdown()
    assert not any("closed_loop" in m for m in doc.missing)
    doc = Doc("t")
    paper_scale(doc, Inputs(out, tmp_path, tmp_path, tmp_path))
    assert "Not run by this job" in doc.markdown() and not doc.missing
