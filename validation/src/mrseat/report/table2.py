"""Section: Table 2 (inverse-model prediction error) beside the paper's."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace
from pathlib import Path

import numpy as np

from .document import Doc, part
from .inputs import Inputs
from .names import (
    TRAINERS,
)
from .paper import CSA_DECIMAL_SHIFT, PAPER
from .reading import Unavailable, read_columns, read_json


def _budget_text(plan: Mapping) -> str:
    b = plan["budget"]
    return (
        f"population × iterations = {b['population']} × {b['iterations']} "
        f"({b['population'] * b['iterations']} fitness evaluations; the hybrid rule: as "
        f"many epochs), {plan['runs']} run(s) per trainer from seed {plan['seed']}, "
        f"ICSA early stop {'on' if plan['early_stop'] else 'off'}, data seed "
        f"{plan['data_seed']}"
    )


def budget(doc: Doc, inp: Inputs) -> None:
    t2 = inp.table2()
    pb = PAPER["budget"]
    doc.para(
        f"Budget that produced these numbers: {_budget_text(t2['plan'])}. The paper: "
        f"N = {pb['population']}, K = {pb['iterations']}, {pb['runs']} independent "
        "runs per trainer."
    )
    d = t2.get("data")
    if isinstance(d, dict):
        doc.para(
            f"Training data: {d['duration']:g} s at {d['rate']:g} Hz, stroke ±"
            f"{1e3 * d['stroke_peak']:g} mm in 0–{d['stroke_band']:g} Hz, current "
            f"0–{d['current_max']:g} A in 0–{d['current_band']:g} Hz, forces from the "
            f"forward damper model (seed {d['seed']}; validation records 2 and 3 "
            "from the next seeds); odd samples train, even samples validate."
        )


def table(doc: Doc, inp: Inputs) -> None:
    summaries = inp.summaries()
    rows = []
    for stem, label, _ in TRAINERS:
        s = summaries.get(stem)
        if s is None:
            continue
        mn, md = s["min"], s["median"]
        pi, pf = PAPER["table2"][stem]
        paper_i = f"{pi:g}"
        if stem == "csa_anfis":
            paper_i += f" (docs/deviations.md: likely {pi / CSA_DECIMAL_SHIFT:g})"
        rows.append(
            [
                label,
                str(s["runs"]),
                f"{mn['current_train']:.5f} ({md['current_train']:.5f})",
                paper_i,
                f"{mn['force_train']:.3f} ({md['force_train']:.3f})",
                f"{pf:g}",
                f"{mn['current_validation']:.5f}",
                f"{mn['current_validation2']:.4f} / {mn['current_validation3']:.4f}",
                f"{mn['force_validation2']:.2f} / {mn['force_validation3']:.2f}",
            ]
        )
    doc.para(
        "RMSE over the runs of each trainer: minimum (median). Training: odd "
        "samples; validation: even samples; validation 2/3: independent records. "
        "Force: the predicted current re-computed through the forward model (Fig. 8)."
    )
    doc.table(
        [
            "trainer",
            "runs",
            "current train min (median) [A]",
            "paper min [A]",
            "force train min (median) [N]",
            "paper min [N]",
            "current validation min [A]",
            "current val. 2 / 3 min [A]",
            "force val. 2 / 3 min [N]",
        ],
        rows,
    )


def runs(doc: Doc, inp: Inputs) -> None:
    rows = []
    for stem, label, _ in TRAINERS:
        try:
            r = read_columns(
                inp.models / f"{stem}_runs.csv",
                ("evaluations", "iterations_run", "seconds", "rmse_current_train"),
            )
        except Unavailable as e:
            rows.append([label, f"not available: {e}", "", "", ""])
            continue
        cur = r["rmse_current_train"]
        rows.append(
            [
                label,
                str(cur.size),
                f"{np.mean(r['evaluations']):.0f}",
                f"{np.mean(r['iterations_run']):.1f}",
                f"{cur.min():.5f}–{cur.max():.5f}",
                f"{np.mean(r['seconds']):.2f}",
            ]
        )
    doc.para("Every run (`<stem>_runs.csv`): means over the runs.")
    doc.table(
        [
            "trainer",
            "runs",
            "evaluations",
            "iterations run",
            "current train range [A]",
            "seconds per run",
        ],
        rows,
    )


def monotonicity(doc: Doc, inp: Inputs) -> None:
    m = inp.table2()["monotonicity"]
    share = 100.0 * (m["samples"] - m["monotonic"]) / m["samples"]
    doc.para(
        f"Monotonicity of F(I) over the training states: strictly monotonic in the "
        f"current at {m['monotonic']} of {m['samples']} samples; not monotonic at "
        f"{share:.1f} % (largest reversal {m['largest_reversal']:.2f} N); |F| grows "
        f"with I in the direction of motion at {m['increasing_with_velocity_sign']} "
        "samples."
    )


#: Labels of the baselines of table2.json (`damper_inverse::baselines`), by name.
BASELINES = {
    "repeat_previous": "repeat I(k−1)",
    "linear_least_squares": "linear least squares on (x, ẋ, F, I(k−1))",
}
_SCORE_COLUMNS = (
    "current_train",
    "current_validation2",
    "current_validation3",
    "force_train",
    "force_validation2",
    "force_validation3",
)


def _baseline_rows(t2: Mapping, where: str) -> list[dict]:
    rows = t2.get("baselines")
    if not isinstance(rows, list) or not rows:
        raise Unavailable(
            f"`{where}` has no `baselines` (written by `train` since the "
            "baselines were added; retrain)"
        )
    return rows


def baselines(doc: Doc, inp: Inputs) -> None:
    t2 = inp.table2()
    rows = []
    for b in _baseline_rows(t2, str(inp.models / "table2.json")):
        sc = b["scores"]
        rows.append([BASELINES[b["name"]], *(f"{sc[c]:.5g}" for c in _SCORE_COLUMNS)])
    summaries = inp.summaries()
    for stem, label, _ in TRAINERS:
        if (s := summaries.get(stem)) is not None:
            mn = s["min"]
            rows.append(
                [f"{label} (min over runs)", *(f"{mn[c]:.5g}" for c in _SCORE_COLUMNS)]
            )
    doc.para(
        "Baselines on the same records and the same scoring (current RMSE [A]; force "
        "RMSE [N] re-computed through the forward model): the predictor that repeats "
        "I(k−1), and a linear least-squares model on the same four inputs fitted on the "
        "training samples. The exact inverse scores 0 here by construction (it is the "
        "forward model inverted); it is judged on the closed loop's demands below."
    )
    doc.table(
        [
            "model",
            "current train",
            "current val. 2",
            "current val. 3",
            "force train",
            "force val. 2",
            "force val. 3",
        ],
        rows,
    )
    repeat = next(
        b["scores"] for b in t2["baselines"] if b["name"] == "repeat_previous"
    )
    worse = [
        label
        for stem, label, _ in TRAINERS
        if stem in summaries
        and max(
            summaries[stem]["min"]["current_validation2"],
            summaries[stem]["min"]["current_validation3"],
        )
        > max(repeat["current_validation2"], repeat["current_validation3"])
    ]
    doc.para(
        "On the independent records, "
        + (
            f"{', '.join(worse)} predict(s) the current worse than repeating I(k−1)."
            if worse
            else "every trainer's best run beats repeating I(k−1)."
        )
    )


def closed_loop(doc: Doc, inp: Inputs) -> None:
    path = inp.models / "closed_loop.json"
    cl = read_json(path)
    labels = {stem: label for stem, label, _ in TRAINERS} | BASELINES
    rows = [
        [labels[m["name"]], f"{m['current_rmse']:.5f}"]
        for m in sorted(cl["models"], key=lambda m: m["current_rmse"])
    ]
    doc.para(
        "On what the closed loop asks (`train closed-loop`, from `"
        f"{Path(cl['series']).name}`, {cl['samples']} steps of strategy adrc_exact): each "
        "model predicts from (x, ẋ, F_demand, I(k−1)) the current the exact inverse "
        f"commanded (clamped to [0, {cl['i_max']:g}] A as the controller clamps); "
        f"{100 * cl['outside_training_force']:.1f} % of the demanded forces lie outside "
        "the training record's force range. The exact inverse's own error there is "
        f"the force it could not deliver: rms(F − F_demand) = "
        f"{cl['exact_force_error']:.2f} N."
    )
    doc.table(["model", "current RMSE on the closed loop's demands [A]"], rows)


def _order(t2: Mapping, score: str) -> list[str]:
    by = {s["trainer"]: s["min"][score] for s in t2["summaries"]}
    return sorted(by, key=by.get)


def _order_text(t2: Mapping, score: str) -> str:
    by = {s["trainer"]: s["min"][score] for s in t2["summaries"]}
    return " < ".join(f"{t} {by[t]:.5f}" for t in _order(t2, score))


def _first_runs(models: Path, t2: Mapping, n: int) -> dict:
    """``t2`` restricted to its first ``n`` runs per trainer (their seeds are those of the
    force-noise trainings' runs): the summaries' minima from ``<model>_runs.json``."""
    if n > t2["plan"]["runs"]:
        raise ValueError(f"the force-noise trainings ran {n} runs, the main one fewer")
    summaries = []
    for stem in ("anfis", "csa_anfis", "icsa_anfis"):
        kept = [r for r in read_json(models / f"{stem}_runs.json") if r["run"] < n]
        scores = kept[0]["scores"].keys()
        summaries.append(
            {
                "trainer": kept[0]["trainer"],
                "min": {k: min(r["scores"][k] for r in kept) for k in scores},
            }
        )
    return {"plan": t2["plan"] | {"runs": n}, "summaries": summaries}


def noise(doc: Doc, inp: Inputs) -> None:
    if not inp.noisy_models:
        raise Unavailable(
            "no training with force noise given (`--noisy-models DIR`, the output of "
            "`train --force-noise FRACTION --out DIR`)"
        )
    noisy = [read_json(d / "table2.json") for d in inp.noisy_models]
    runs = {t2["plan"]["runs"] for t2 in noisy}
    if len(runs) != 1:
        raise ValueError(
            f"the force-noise trainings ran {sorted(runs)} runs: one budget"
        )
    sets = [("0 %", _first_runs(inp.models, inp.table2(), runs.pop()))]
    sets += [(f"{100 * t2['plan']['force_noise']:g} %", t2) for t2 in noisy]
    rows = []
    for noise_text, t2 in sets:
        rows.append(
            [
                noise_text,
                _budget_text(t2["plan"]),
                _order_text(t2, "current_train"),
                _order_text(t2, "current_validation2"),
            ]
        )
    clean = _order(sets[0][1], "current_train")
    changed = [n for n, t2 in sets[1:] if _order(t2, "current_train") != clean]
    doc.para(
        "Training with Gaussian measurement noise on the force (a fraction of its rms), "
        "scored on the noise-free records: the trainers ordered by their minimum current "
        "RMSE [A] (best first). The noise-free row is the first runs of `--models` "
        "(as many as the noisy trainings ran, from the same seeds, at the same budget); "
        "read an order change against the run-to-run spread of the runs table below."
    )
    doc.table(["force noise", "budget", "order on training", "order on val. 2"], rows)
    doc.para(
        "The trainers' order on the training samples "
        + (
            f"changes with noise {', '.join(changed)}."
            if changed
            else "does not change with the noise."
        )
    )


def distributed(doc: Doc, inp: Inputs) -> None:
    """How the protocol ran when it ran on dask (`mrseat.table2_cluster`), and the 1 vs 2
    workers timing; absent for a protocol trained by `train` in one process."""
    path = inp.models / "cluster.json"
    if not path.is_file():
        doc.para(
            "These models were trained in one process (`train`); "
            "`python -m mrseat.table2_cluster` runs the protocol on dask and writes "
            "`cluster.json` beside its models."
        )
        return
    c = read_json(path)
    failed = [t for t in c["tasks"] if t["status"] != "ok"]
    doc.para(
        f"Trained on dask (`{c['command']}`): {len(c['tasks'])} runs as tasks on "
        f"{c['workers']} worker(s) "
        + (
            f"of the scheduler `{c['scheduler']}`"
            if c["scheduler"]
            else "(local cluster)"
        )
        + f", wall time {c['wall_s'] / 60:.1f} min."
    )
    for t in failed:
        doc.missing.append(
            f"Table 2: {t['trainer']} run {t['run']} failed: {t['error']}"
        )
        doc.para(f"**Failed:** {t['trainer']} run {t['run']}: {t['error']}.")
    scaling = inp.out / "table2_scaling" / "scaling.json"
    if scaling.is_file():
        sc = read_json(scaling)
        w = sc["wall_s"]
        doc.para(
            f"Shortened protocol ({' '.join(sc['train_args'])}, {len(sc['trainers'])} "
            f"trainers) on local clusters on this {sc['cores']}-core machine: 1 worker "
            f"{w['1']:.1f} s, 2 workers {w['2']:.1f} s (speed-up "
            f"{sc['speed_up_2_vs_1']:.2f}); the two give "
            + ("identical scores." if sc["same_scores"] else "**different scores**.")
        )


def paper_scale(doc: Doc, inp: Inputs) -> None:
    """The paper's protocol (N = 50, K = 500, 20 runs per trainer) on dask, when the main
    job's models were trained at a smaller budget (`validation/run --paper-scale`)."""
    doc.heading(2, "Table 2 at the paper's protocol (dask)")
    if inp.paper_scale is None:
        doc.para(
            "Not run by this job: `validation/run --paper-scale` adds the paper's protocol "
            "(every training run a dask task) beside the main job's models."
        )
        return
    # The main table's parts on the paper-scale models (the baselines are the main table's).
    scaled = replace(inp, models=inp.paper_scale, _cache={})
    for fn in (budget, distributed, table, closed_loop, runs):
        part(doc, scaled, fn)


def table2_section(doc: Doc, inp: Inputs) -> None:
    doc.heading(1, "Table 2: inverse-model prediction error (ours beside the paper's)")
    for fn in (
        budget,
        distributed,
        table,
        baselines,
        closed_loop,
        noise,
        runs,
        monotonicity,
    ):
        part(doc, inp, fn)
    paper_scale(doc, inp)
