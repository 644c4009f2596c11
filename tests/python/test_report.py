"""The validation report (`mrseat.report`) on small synthetic inputs written to a tmp dir:
the tables hold the paper's numbers and ours, the reductions are computed as the paper
computes them, missing or broken inputs degrade to 'not available' notes, the figures are
written and linked."""

import csv
import dataclasses
import json
import re
import shutil
import subprocess
import sys
import zipfile
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest
from matplotlib.figure import Figure
from mrseat import catalogue, figures, sweep
from mrseat.interface import (
    COLUMNS,
    CONTROLLER_DESCRIPTION,
    CONTROLLER_FILE,
    CONTROLLER_STRATEGIES,
    METRICS,
    NUMERIC_METRICS,
    STRATEGIES_RESOURCE,
)
from mrseat.report import (
    build,
    names,
    paper,
    paper_figures,
    stats,
    sweep_data,
    table2,
    table4,
)
from mrseat.report.document import Doc
from mrseat.report.inputs import Inputs
from mrseat.scenarios import (
    Scenario,
    ScenarioError,
    scenario_name,
    write_scenarios,
)
from test_scenarios import two_omega_c

ENUMERATIONS = Path(__file__).parent / "data" / "SeatController_enumerations.xml"
#: The FMU's `resources/strategies.json` (a test below keeps it equal to the packed one's).
STRATEGIES = Path(__file__).parent / "data" / "SeatController_strategies.json"
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
DURATION, DROP = 2.0, 0.5  # s, short runs: the series stay small

# rms driver acceleration by road → control → (seed 0, seed 1). On 1 m/s random, ICSA
# beats CSA and ANFIS and the best passive (1 A); on 2 m/s shock, CSA beats ICSA.
RMS = {
    (1.0, False): {
        ("strategy", "adrc_anfis"): (0.50, 0.60),
        ("strategy", "adrc_csa_anfis"): (0.40, 0.50),
        ("strategy", "adrc_icsa_anfis"): (0.36, 0.44),
        ("strategy", "passive_soft"): (0.80, 1.00),
        ("strategy", "passive_constant"): (0.45, 0.55),
        ("strategy", "skyhook"): (0.30, 0.34),
        ("strategy", "adrc_exact"): (0.40, 0.44),
        ("current", 0.0): (0.90, 0.90),
        ("current", 1.0): (0.45, 0.55),
        ("current", 2.0): (0.60, 0.60),
    },
    (2.0, True): {
        ("strategy", "adrc_anfis"): (0.90, 1.00),
        ("strategy", "adrc_csa_anfis"): (0.70, 0.72),
        ("strategy", "adrc_icsa_anfis"): (0.80, 0.84),
        ("current", 0.0): (1.20, 1.30),
        ("current", 1.0): (0.60, 0.64),
    },
}
FAILED = {
    "name": "v1_random_s1_skyhook_extra",
    "error": "scenario 'v1_random_s1_skyhook_extra': CosimError: fmi2DoStep failed",
    "step": 17,
    "time": 0.017,
}


def _scenario(speed: float, shock: bool, seed: int, control: tuple) -> Scenario:
    kind, value = control
    if kind == "strategy":
        label, kw = value, {"strategy": value}
    else:
        label, kw = f"I{value:.2f}A", {"current": value}
    return Scenario(
        name=scenario_name(speed, shock, seed, label),
        speed=speed,
        seed=seed,
        shock=shock,
        duration=DURATION,
        drop_first=DROP,
        **kw,
    )


def _write_sweep(d: Path, series: bool = True) -> None:
    d.mkdir(parents=True)
    header = ["name", "status", "speed", "road_class", "shock", "seed", "duration"]
    header += ["step", "strategy", "current", "control", "wall_s", *METRICS, "error"]
    scenarios = []
    with (d / "metrics.csv").open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for (speed, shock), controls in RMS.items():
            for control, values in controls.items():
                for seed, value in enumerate(values):
                    sc = _scenario(speed, shock, seed, control)
                    scenarios.append(sc)
                    m = dict.fromkeys(METRICS, "")
                    m.update(
                        rms_driver_acc=value,
                        wk_rms_driver=value / 2,
                        vdv_driver=2 * value,
                        seat_pct=50.0,
                        rms_stroke=0.004,
                        peak_stroke=0.012,
                        rms_current=sc.current if sc.current is not None else 1.5,
                        rms_force=30.0,
                        comfort="fine",
                    )
                    if sc.strategy in (*names.ADRC, names.EXACT):
                        m["rms_force_error"] = (
                            5.0 if sc.strategy == names.EXACT else 10.0
                        )
                        m["clipped_share"] = 0.987
                    w.writerow(
                        [sc.name, "ok", speed, "D", shock, seed, DURATION, 0.001]
                        + ["" if sc.strategy is None else sc.strategy]
                        + ["" if sc.current is None else sc.current]
                        + [sc.control_label, 0.1]
                        + [m[k] for k in METRICS]
                        + [""]
                    )
                    if series and seed == 0:
                        t = np.arange(0.0, DURATION + 1e-9, 0.001)
                        table = np.zeros((t.size, len(COLUMNS)))
                        table[:, 0] = t
                        table[:, COLUMNS.index("driver_acceleration")] = value * np.sin(
                            2 * np.pi * 3 * t
                        )
                        table[:, COLUMNS.index("stroke")] = 0.004 * np.sin(
                            2 * np.pi * t
                        )
                        (d / "series").mkdir(exist_ok=True)
                        np.savetxt(
                            d / "series" / f"{sc.name}.csv",
                            table,
                            delimiter=",",
                            header=",".join(COLUMNS),
                            comments="",
                        )
        w.writerow(
            [FAILED["name"], "failed", 1.0, "D", False, 1, DURATION, 0.001, 2, ""]
            + ["skyhook", ""]
            + [""] * len(METRICS)
            + [FAILED["error"]]
        )
    write_scenarios(scenarios, d / "scenarios.json")
    shutil.copyfile(ENUMERATIONS, d / CONTROLLER_DESCRIPTION)
    shutil.copyfile(STRATEGIES, d / CONTROLLER_STRATEGIES)
    counts = {"ok": len(scenarios), "failed": 1, "skipped": 0}
    summary = {"runs": len(scenarios) + 1, "counts": counts, "failed": [FAILED]}
    (d / "summary.json").write_text(json.dumps(summary))


# Our synthetic Table 2: (current_train, force_train) minima per trainer name.
TRAIN = {"hybrid": (0.0131, 0.61), "csa": (0.0125, 0.52), "icsa": (0.0122, 0.47)}


def _scores(current: float, force: float) -> dict[str, float]:
    return {
        "current_train": current,
        "current_validation": 1.01 * current,
        "current_validation2": 5 * current,
        "current_validation3": 6 * current,
        "force_train": force,
        "force_validation": 1.01 * force,
        "force_validation2": 10 * force,
        "force_validation3": 12 * force,
    }


def _write_models(d: Path) -> None:
    d.mkdir(parents=True)
    table2 = {
        "plan": {
            "trainers": list(TRAIN),
            "runs": 2,
            "seed": 1,
            "data_seed": 2024,
            "budget": {"population": 10, "iterations": 20},
            "early_stop": True,
        },
        "data": {
            "duration": 20.0,
            "rate": 500.0,
            "stroke_peak": 0.02,
            "stroke_band": 7.0,
            "current_max": 3.0,
            "current_band": 6.0,
            "substeps": 4,
            "seed": 2024,
        },
        "monotonicity": {
            "samples": 1000,
            "monotonic": 800,
            "increasing_with_velocity_sign": 800,
            "largest_reversal": 12.5,
        },
        "summaries": [
            {
                "trainer": name,
                "runs": 2,
                "min": _scores(*v),
                "median": _scores(1.1 * v[0], 1.1 * v[1]),
                "mean_seconds": 1.0,
            }
            for name, v in TRAIN.items()
        ],
    }
    (d / "table2.json").write_text(json.dumps(table2))
    t = np.arange(200) * 0.002
    for stem, _, name in names.TRAINERS:
        cur, _ = TRAIN[name]
        (d / f"{stem}_history.csv").write_text(
            "iteration,evaluations,best_rmse\n"
            + "".join(f"{k},{10 * k},{cur * (1 + 1 / k)}\n" for k in range(1, 21))
        )
        (d / f"{stem}_runs.csv").write_text(
            "trainer,run,seed,evaluations,iterations_run,seconds,rmse_current_train\n"
            f"{stem},0,2,200,20,1.5,{cur}\n{stem},1,3,180,18,1.4,{1.2 * cur}\n"
        )
        # As `train` writes it: every run with its scores (run 0 is the best).
        (d / f"{stem}_runs.json").write_text(
            json.dumps(
                [
                    {"trainer": name, "run": k, "scores": _scores(*TRAIN[name])}
                    for k in range(2)
                ]
            )
        )
        with (d / f"{stem}_predictions.csv").open("w") as f:
            f.write("record,k,t,stroke,stroke_velocity,current,current_predicted,")
            f.write("force,force_predicted\n")
            for record in ("train", "validation", "validation2", "validation3"):
                for k, tk in enumerate(t):
                    i = 1.5 + np.sin(2 * np.pi * tk)
                    f.write(
                        f"{record},{k},{tk},0,0,{i},{i + 0.01},{40 * i},{40 * i + 1}\n"
                    )


def _write_damper(d: Path) -> None:
    d.mkdir(parents=True)
    summary = {
        "communication_step_s": 0.001,
        "nrmse_limit": 0.005,
        "groups": {"paper_sine": {"worst_nrmse": 0.0001, "passed": True}},
        "paper_peak_anchors": [
            {
                "current_A": 0.0,
                "spec_peak_N": 21.0,
                "ref_peak_N": 21.3,
                "fmu_peak_N": 21.3,
            }
        ],
        "passed": True,
    }
    (d / "summary.json").write_text(json.dumps(summary))
    (d / "peak_forces.md").write_text(
        "| I [A] | F_max FMU [N] |\n|---:|---:|\n| 0.00 | 21.30 |\n"
    )
    fig = Figure(figsize=(2, 2))
    fig.add_subplot().plot([0, 1], [0, 1])
    fig.savefig(d / "hysteresis_loops.png")


@pytest.fixture(scope="module")
def built(tmp_path_factory) -> dict[str, object]:
    root = tmp_path_factory.mktemp("report")
    _write_models(root / "models")
    _write_damper(root / "damper")
    _write_sweep(root / "sweep")
    out = root / "out"
    out.mkdir()
    (out / "timings.json").write_text(
        json.dumps(
            {
                "train": {"wall_s": 12, "cpu_s": 20},
                "sweep": {"wall_s": 30, "cpu_s": 45},
            }
        )
    )
    md, page = build.write_report(root / "models", root / "damper", root / "sweep", out)
    return {"root": root, "out": out, "md": md.read_text(), "html": page.read_text()}


def _rows(md: str, first_cell: str) -> list[list[str]]:
    """Cells of the Markdown table rows whose first cell is ``first_cell``."""
    rows = []
    for line in md.splitlines():
        if line.startswith("| "):
            cells = [c.strip() for c in line.strip("|").split("|")]
            if cells[0] == first_cell:
                rows.append(cells)
    return rows


def test_reduction_is_the_papers_rule():
    # Sect. 5.2: 2 m/s random, ICSA 0.589 against ANFIS 0.877 → 32.9 % as stated.
    assert stats.reduction(0.877, 0.589) == pytest.approx(32.84, abs=0.01)
    assert stats.reduction(0.5, 0.4) == pytest.approx(20.0)
    assert stats.reduction(0.4, 0.5) == pytest.approx(-25.0)


def test_paper_constant_is_consistent_with_itself():
    # Every stated reduction agrees with the paper's Table 4 to rounding but one
    # (13.35 % for 1 m/s random vs CSA, where the table gives 13.99 %).
    off = []
    for key, stated in paper.PAPER["reductions"].items():
        anfis, csa, icsa = paper.PAPER["table4"][key]
        for s, a in zip(stated, (csa, anfis), strict=True):
            if abs(stats.reduction(a, icsa) - s) >= paper.PAPER_ROUNDING:
                off.append((key, s))
    assert off == [((1.0, False), 13.35)]


@pytest.mark.parametrize("source", ["fixture", "dist"])
def test_every_strategy_of_the_fmu_has_a_label_and_a_colour(source, controller_dist):
    path = ENUMERATIONS if source == "fixture" else controller_dist / CONTROLLER_FILE
    cat = catalogue.read_catalogue(path)
    for item in cat.strategies:
        assert item.label, f"{path}: strategy {item.name} has no description (label)"
        assert figures.colour(item.name).startswith("#"), item.name
    for name in names.NAMED:
        cat.strategy(name)


def test_the_strategy_table_fixture_is_the_packed_fmus(controller_dist):
    with zipfile.ZipFile(controller_dist / CONTROLLER_FILE) as z:
        packed = json.loads(z.read(STRATEGIES_RESOURCE))
    assert json.loads(STRATEGIES.read_text(encoding="utf-8")) == packed
    # The synthetic sweeps' catalogue (an older controller's) finds a label for each strategy.
    cat = catalogue.read_catalogue(ENUMERATIONS)
    assert {i.name for i in cat.strategies} <= {r["name"] for r in packed}


def test_a_sweep_without_the_strategy_table_is_refused(tmp_path):
    d = tmp_path / "sweep"
    _write_sweep(d, series=False)
    (d / CONTROLLER_STRATEGIES).unlink()
    with pytest.raises(ScenarioError, match="strategy table"):
        sweep_data.load_sweep(d)


def test_a_strategy_without_a_fixed_colour_gets_a_stable_palette_colour():
    assert figures.colour("skyhook") == figures.COLOURS["skyhook"]
    new = figures.colour("a_new_strategy")
    assert new in figures.PALETTE and figures.colour("a_new_strategy") == new


def test_stats_text_and_pairing():
    a = stats.Stats({0: 0.40, 1: 0.50})
    b = stats.Stats({0: 0.36, 1: 0.44, 2: 9.0})
    assert a.text() == "0.450 ± 0.071 (0.400–0.500)"
    assert stats.Stats({3: 0.5}).text() == "0.500"
    np.testing.assert_allclose(stats.paired_reduction(a, b), [10.0, 12.0])
    np.testing.assert_allclose(stats.paired(a, b), [-0.04, -0.06])


def test_table4_has_the_papers_numbers_beside_ours(built):
    md = built["md"]
    assert "| control | variant | 1 m/s random | paper | 2 m/s shock | paper |" in md
    # Rows by the strategies' short labels, the variant said in its own column.
    head = md.index("| control | variant | 1 m/s random")
    main = _rows_all(md[head : md.index("Ours − paper", head)])[1:]  # past the header
    table = {r[0]: r[2:] for r in main}
    assert {r[1] for r in main} == {"FMU defaults", "—"}
    assert table["ANFIS-ADRC"] == ["0.550 ± 0.071", "0.734", "0.950 ± 0.071", "0.945"]
    assert table["CSA-ANFIS-ADRC"] == [
        "0.450 ± 0.071",
        "0.636",
        "0.710 ± 0.014",
        "0.741",
    ]
    assert table["ICSA-ANFIS-ADRC"] == [
        "0.400 ± 0.057",
        "0.547",
        "0.820 ± 0.028",
        "0.641",
    ]
    # The baselines: best passive with its current; no paper value; a control that did
    # not run on a road is a dash.
    assert table["best passive"] == [
        "0.500 ± 0.071 (1 A)",
        "—",
        "0.620 ± 0.028 (1 A)",
        "—",
    ]
    assert table["Skyhook"] == ["0.320 ± 0.028", "—", "—", "—"]
    assert table["Exact-inverse ADRC"][0] == "0.420 ± 0.028"
    # Each short label said once with what it is.
    assert "- Exact-inverse ADRC: ADRC + exact inverse" in md
    # Ours − paper relative to the paper's value: (0.400 − 0.547) / 0.547.
    diffs = {r[0]: r[1:] for r in _rows_all(md) if len(r) == 3}
    assert diffs["ICSA-ANFIS-ADRC"] == [
        f"{100 * (0.400 - 0.547) / 0.547:+.1f} %",
        f"{100 * (0.820 - 0.641) / 0.641:+.1f} %",
    ]


def test_reductions_computed_on_a_hand_example(built):
    md = built["md"]
    (row,) = [
        r for r in _rows(md, "1 m/s random") if len(r) == 9 and r[1].endswith("%")
    ]
    # ICSA 0.40 vs CSA 0.45: (0.45 − 0.40) / 0.45 = 11.1 %; per seed 10.0 and 12.0 %.
    assert row[1:5] == ["+11.1 %", "+10.0 to +12.0 %", "13.35 %", "13.99 %"]
    # ICSA 0.40 vs ANFIS 0.55: 27.3 %; per seed (0.5 − 0.36)/0.5 = 28 %, 26.7 %.
    assert row[5:9] == ["+27.3 %", "+26.7 to +28.0 %", "25.5 %", "25.48 %"]
    # Against skyhook (0.30, 0.34) and the best constant current, 1 A (0.45, 0.55); 0 A:
    # 0.90, 2 A: 0.60. ICSA (0.36, 0.44): +25 % and -20 %; exact (0.40, 0.44).
    # The sweep of this fixture has no sh_add run: its columns are dashes.
    rows = {
        r[1]: [*r[:2], *r[3:]]
        for r in _rows(md, "1 m/s random")
        if len(r) == 10 and r[2] == "FMU defaults"
    }
    assert rows["ICSA-ANFIS-ADRC"][3:] == [
        "+25.0 %",
        "0/2 seeds below",
        "—",
        "—",
        "-20.0 %",
        "2/2 seeds below",
    ]
    assert rows["Exact-inverse ADRC"][3:] == [
        "+31.3 %",  # (0.42 − 0.32) / 0.32 = 31.25 %
        "0/2 seeds below",
        "—",
        "—",
        "-16.0 %",
        "2/2 seeds below",
    ]
    assert rows["Skyhook"][3:] == [
        "—",
        "—",
        "—",
        "—",
        "-36.0 %",
        "2/2 seeds below",
    ]


def test_per_road_table_lists_every_control_and_metric(built):
    md = built["md"]
    section = md[md.index("#### 1 m/s random") : md.index("#### 2 m/s shock")]
    # Short label, variant, then the metrics.
    rows = {r[0]: [r[0], *r[2:]] for r in _rows_all(section) if len(r) == 12}
    assert "best passive (1 A)" in rows
    soft = rows["Passive 0 A"]
    assert soft[1].startswith("0.900 ± 0.141") and soft[2] == "0.450"
    assert soft[3] == "1.800" and soft[5] == "4.00" and soft[6] == "12.00"
    assert rows["Exact-inverse ADRC"][8] == "5.00"
    assert rows["Exact-inverse ADRC"][9] == "98.7" and soft[9] == "—"


def _rows_all(md: str) -> list[list[str]]:
    return [
        [c.strip() for c in line.strip("|").split("|")]
        for line in md.splitlines()
        if line.startswith("| ")
    ]


def test_table2_budget_and_monotonicity(built):
    md = built["md"]
    (icsa,) = _rows(md, "ICSA-ANFIS")[:1]
    assert icsa[1:6] == ["2", "0.01220 (0.01342)", "0.011736", "0.470 (0.517)", "13.52"]
    (csa,) = _rows(md, "CSA-ANFIS")[:1]
    assert (
        csa[3] == "0.12636 (docs/deviations.md: likely 0.012636)" and csa[5] == "16.22"
    )
    assert _rows(md, "ANFIS")[0][3:6] == ["0.01422", "0.610 (0.671)", "20.48"]
    assert "population × iterations = 10 × 20 (200 fitness evaluations" in md
    assert "2 run(s) per trainer" in md and "ICSA early stop on" in md
    assert "N = 50, K = 500, 20 independent runs" in md
    assert "not monotonic at 20.0 %" in md
    # Every run: two runs, mean evaluations (200 + 180) / 2.
    assert _rows(md, "ICSA-ANFIS")[1][1:4] == ["2", "190", "19.0"]


def test_honesty_section_is_computed(built):
    md = built["md"]
    honesty = md[md.index("Where we differ") : md.index("MR damper")]
    assert "{" not in md and "}" not in md  # every template filled
    # 1 m/s random: ICSA ahead of CSA; 2 m/s shock: behind (0.82 vs 0.71).
    assert "**On our data ICSA-ANFIS-ADRC does not beat CSA-ANFIS-ADRC** on 1 of 2" in (
        honesty
    )
    assert f"2 m/s shock: {stats.reduction(0.71, 0.82):+.1f} %" in honesty
    # ICSA beats ANFIS on both roads: the reductions 27.3 % and 16.8 %.
    assert "beats ANFIS-ADRC on all 2 road(s)" in honesty
    assert f"reduction {stats.reduction(0.95, 0.82):.1f} % to 27.3 %" in honesty
    # An ADRC strategy beats the best passive on 1 m/s random only.
    assert "**No ADRC strategy beats the best passive setting** on 1 of 2" in honesty
    assert (
        "An ADRC strategy beats the best passive setting on 1 of 2 road(s): "
        "1 m/s random (ICSA-ANFIS-ADRC +20.0 %)"
    ) in honesty
    assert "**Skyhook on-off beats every ADRC strategy** on 1 of 1" in honesty
    # Budget 200 of the paper's 25 000 evaluations; 200 of 1000 states not monotonic.
    assert "0.8 % of the paper's N = 50, K = 500" in honesty
    assert "at 20.0 % of the training states (200 of 1000" in honesty
    assert "ICSA-ANFIS is lowest on our data too" in honesty
    assert "The paper states 13.35 %" in honesty and "gives 13.99 %" in honesty
    # ICSA behind CSA somewhere and our trainers closer than the paper's (force RMSE
    # 0.47–0.61 N: 29.8 %; paper 13.52–20.48 N: 51.5 %): the trainer cause is given.
    assert (
        "**Cause we believe in:** on our noise-free training data the three trainers end "
        "within 29.8 % of each other in training force RMSE (0.470–0.610 N; the "
        "paper's spread is 51.5 %)"
    ) in honesty
    # The exact inverse tracks its demand closer (5 N against 10 N) and is no better.
    assert "rms force error 5.0 N against 10.0 N" in honesty


def test_failed_runs_and_timings(built):
    md = built["md"]
    n = sum(len(v) for controls in RMS.values() for v in controls.values())
    (row,) = _rows(md, FAILED["name"])
    assert row[1:] == ["17", "0.017", FAILED["error"]]
    assert f"Runs of the sweep: {n + 1} ({n} ok, 1 failed, 0 skipped)" in md
    assert _rows(md, "train")[0][1:] == ["12", "20", "1.67"]
    assert _rows(md, "**total**")[0][1:] == ["**42**", "**65**", "**1.55**"]


def test_comfort_travel_has_every_controller_and_the_passive_curve(built, monkeypatch):
    drawn = {}

    def record(panels, path):
        drawn["panels"] = panels
        return path

    monkeypatch.setattr(figures, "comfort_travel", record)
    out = built["root"] / "comfort"
    out.mkdir()
    doc = build.Doc("t")
    inp = build.Inputs(
        built["root"] / "models", built["root"] / "damper", built["root"] / "sweep", out
    )
    paper_figures.comfort_travel(doc, inp)
    title, points, passive = drawn["panels"][0]
    assert title == "1 m/s random"
    assert {p.key for p in points} == {
        c[1] for c in RMS[(1.0, False)] if c[0] == "strategy"
    }
    assert [i for i, _, _ in passive] == [0.0, 1.0, 2.0]
    assert passive[1][1] == pytest.approx(0.50) and passive[1][2] == pytest.approx(
        0.004
    )


def test_figures_are_written_and_linked(built):
    out: Path = built["out"]
    expected = [
        "fig05_hysteresis_loops.png",
        "fig11_convergence.png",
        "fig12_current_train.png",
        "fig13_force_train.png",
        "fig14_current_validation2.png",
        "fig15_force_validation2.png",
        "fig16_1_m_s_random.png",
        "fig19_2_m_s_shock.png",
        "rms_driver_acceleration.png",
        "comfort_travel.png",
    ]
    for name in expected:
        path = out / names.FIGURES_DIR / name
        assert path.read_bytes()[:8] == PNG_MAGIC, name
        assert f"]({names.FIGURES_DIR}/{name})" in built["md"]

    class Images(HTMLParser):
        def __init__(self):
            super().__init__()
            self.src = []

        def handle_starttag(self, tag, attrs):
            if tag == "img":
                self.src.append(dict(attrs)["src"])

    parser = Images()
    parser.feed(built["html"])
    assert sorted(Path(s).name for s in parser.src) == sorted(expected)
    assert all((out / s).is_file() for s in parser.src)
    assert "<strong>On our data ICSA-ANFIS-ADRC does not beat" in built["html"]


def test_missing_inputs_are_noted_and_the_command_fails(tmp_path, capsys):
    out = tmp_path / "out"
    code = build.main(
        [
            "--models",
            str(tmp_path / "no_models"),
            "--damper",
            str(tmp_path / "no_damper"),
            "--sweep",
            str(tmp_path / "no_sweep"),
            "--out",
            str(out),
        ]
    )
    assert code == 1, "an incomplete report is written, and the command says it failed"
    assert "the report is incomplete" in capsys.readouterr().err
    md = (out / names.REPORT_MD).read_text()
    assert (out / names.REPORT_HTML).is_file()
    notes = re.findall(r"\*\*Not available:\*\* (.*)", md)
    assert any("no_models/table2.json` does not exist" in n for n in notes)
    assert any("sweep directory" in n and "does not exist" in n for n in notes)
    assert any("no_damper/summary.json` does not exist" in n for n in notes)
    assert any("timings.json` does not exist" in n for n in notes)
    assert "0.734" not in md  # no table without our numbers beside the paper's
    # The report says at its top that it is incomplete, and why.
    top = md.split("\n## ", 1)[0]
    assert "**This report is incomplete:**" in top
    assert "no_models/table2.json` does not exist" in top


def test_a_bug_in_one_section_fails_the_report(built, monkeypatch):
    def broken(doc, inp):
        raise TypeError("injected bug")

    monkeypatch.setattr(table2, "budget", broken)
    root = built["root"]
    args = ["--models", str(root / "models"), "--damper", str(root / "damper")]
    args += ["--sweep", str(root / "sweep"), "--out", str(root / "bug")]
    with pytest.raises(TypeError, match="injected bug"):
        build.main(args)


def test_a_malformed_input_exits_non_zero_with_a_traceback(built, tmp_path):
    root = built["root"]
    models = tmp_path / "models"
    shutil.copytree(root / "models", models)
    (models / "table2.json").write_text(json.dumps({"summaries": [{}]}))
    run = subprocess.run(
        [sys.executable, "-m", "mrseat.report", "--models", str(models)]
        + ["--damper", str(root / "damper"), "--sweep", str(root / "sweep")]
        + ["--out", str(tmp_path / "out")],
        check=False,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode != 0
    assert "Traceback" in run.stderr and "KeyError: 'plan'" in run.stderr


def test_the_report_is_written_without_loading_an_fmu(built, tmp_path):
    # In a fresh interpreter: neither the scenarios nor the report import the master.
    code = (
        "import sys, mrseat.scenarios; assert 'fmpy' not in sys.modules; "
        "from mrseat.report import build; "
        f"build.write_report({str(built['root'] / 'models')!r}, "
        f"{str(built['root'] / 'damper')!r}, {str(built['root'] / 'sweep')!r}, "
        f"{str(tmp_path)!r}); assert 'mrseat.cosim' not in sys.modules"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=300)


def test_broken_inputs_and_missing_series(tmp_path):
    _write_sweep(tmp_path / "sweep", series=False)
    (tmp_path / "models").mkdir()
    (tmp_path / "models" / "table2.json").write_text("{not json")
    md_path, _ = build.write_report(
        tmp_path / "models", tmp_path / "none", tmp_path / "sweep", tmp_path / "out"
    )
    md = md_path.read_text()
    assert "table2.json` cannot be read" in md
    assert "no series of the paper's three ADRC strategies" in md
    # The sweep's tables and the bar chart still come out.
    assert _rows(md, "1 m/s random")
    assert (tmp_path / "out" / "figures" / "rms_driver_acceleration.png").is_file()
    # A table2.json of the wrong shape is not a missing input: the report fails loud.
    (tmp_path / "models" / "table2.json").write_text(json.dumps({"summaries": [{}]}))
    with pytest.raises(KeyError, match="plan"):
        build.write_report(
            tmp_path / "models", tmp_path / "none", tmp_path / "sweep", tmp_path / "out"
        )


def test_cli_rejects_an_unusable_out(tmp_path):
    target = tmp_path / "a_file"
    target.write_text("")
    with pytest.raises(SystemExit) as e:
        build.main(["--out", str(target)])
    assert e.value.code == 2


def test_a_sweep_whose_runs_all_failed_still_lists_them(tmp_path):
    sweep = tmp_path / "sweep"
    sweep.mkdir()
    (sweep / "metrics.csv").write_text(
        "name,status,speed,road_class,shock,seed,duration,step,strategy,current,"
        + ",".join(METRICS)
        + ",error\n"
        + f"{FAILED['name']},failed,1,D,False,1,2,0.001,2,"
        + "," * len(METRICS)
        + "boom\n"
    )
    (sweep / "summary.json").write_text(json.dumps({"failed": [FAILED]}))
    md = build.write_report(tmp_path, tmp_path, sweep, tmp_path / "out")[0].read_text()
    assert "metrics.csv` has no run with status ok" in md
    assert _rows(md, FAILED["name"])[0][3] == FAILED["error"]


def _sweep_of(tmp_path, runs) -> Path:
    """A sweep directory written by `mrseat.sweep.write_outputs` from (scenario, rms)."""
    metrics = dict.fromkeys(NUMERIC_METRICS, 0.01) | {"comfort": "fine"}
    records = [
        sweep.RunRecord(s, "ok", metrics=metrics | {"rms_driver_acc": acc}, wall_s=1.0)
        for s, acc in runs
    ]
    result = sweep.SweepResult(
        records, None, 1.0, ENUMERATIONS.read_bytes(), STRATEGIES.read_bytes()
    )
    return sweep.write_outputs(result, tmp_path / "sw")


def test_scenarios_that_differ_only_in_omega_c_are_two_report_rows(tmp_path):
    a, b = two_omega_c(tmp_path)
    loaded = sweep_data.load_sweep(_sweep_of(tmp_path, [(a, 0.5), (b, 0.7)]))
    (road,) = loaded.roads
    rows = loaded.control_rows(road)
    assert [(label, m["rms_driver_acc"].mean) for label, _, m in rows] == [
        ("ICSA-ANFIS-ADRC (omega_c = 50)", 0.5),
        ("ICSA-ANFIS-ADRC (omega_c = 80)", 0.7),
    ]


def test_two_scenarios_under_one_identity_and_seed_are_an_error(tmp_path):
    a, _ = two_omega_c(tmp_path)
    directory = _sweep_of(
        tmp_path, [(a, 0.5), (dataclasses.replace(a, name="twin"), 0.6)]
    )
    with pytest.raises(ScenarioError, match="are the same scenario"):
        sweep_data.load_sweep(directory)


def test_preset_and_sensor_rows_and_the_paper_comparable_run(tmp_path):
    short = {"speed": 1.0, "seed": 0, "strategy": names.ICSA}
    paper_run = Scenario(
        name="p", controller={"preset": "paper", "sensors": "ideal"}, **short
    )
    tuned = Scenario(
        name="t",
        controller={"preset": "tuned", "sensors": "realistic"},
        sensor_noise=True,
        **short,
    )
    loaded = sweep_data.load_sweep(
        _sweep_of(tmp_path, [(paper_run, 0.5), (tuned, 0.4)])
    )
    (road,) = loaded.roads
    assert loaded.strategy(road, names.ICSA)["rms_driver_acc"].mean == 0.5
    assert [label for label, _, _ in loaded.control_rows(road)] == [
        "ICSA-ANFIS-ADRC (preset = paper, sensors = ideal)",
        "ICSA-ANFIS-ADRC (preset = tuned, sensors = realistic, sensor noise)",
    ]


def test_the_headline_table_shows_the_papers_numbers_on_the_paper_rows(tmp_path):
    """Rows carry their variant (preset, sensing) in a column; the paper's number goes on
    the row that runs the strategy as the paper does, keyed by the control, not the label.
    All twelve of the paper's Table 4 numbers (3 ADRC strategies x 4 roads) appear."""
    runs = []
    for speed in (1.0, 2.0):
        for shock in (False, True):
            for s in (names.ANFIS, names.CSA, names.ICSA):
                for preset, sensors, noise in (
                    ("paper", "ideal", False),
                    ("tuned", "realistic", True),
                ):
                    runs.append(
                        (
                            Scenario(
                                name=f"{speed}_{shock}_{s}_{preset}",
                                speed=speed,
                                seed=0,
                                shock=shock,
                                strategy=s,
                                controller={"preset": preset, "sensors": sensors},
                                sensor_noise=noise,
                            ),
                            0.5,
                        )
                    )
    inp = Inputs(tmp_path, tmp_path, _sweep_of(tmp_path, runs), tmp_path / "out")
    doc = Doc("t")
    table4.main_table(doc, inp)
    rows = {(r[0], r[1]): r[2:] for r in _rows_all(doc.markdown()) if len(r) == 10}
    rows.pop(("control", "variant"))  # the header
    shown = []
    for (_, variant), cells in rows.items():
        papers = cells[1::2]
        if "preset = paper" in variant:
            shown += papers
        else:
            assert set(papers) == {"—"}, variant
    expected = [f"{v:.3f}" for row in paper.PAPER["table4"].values() for v in row]
    assert sorted(shown) == sorted(expected) and len(shown) == 12
