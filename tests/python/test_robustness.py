"""The robustness matrix: the builder, the plant parameters in the scenario
identity, and the report section on a tiny synthetic matrix (ratios checked by hand)."""

import csv
import dataclasses
import re
import shutil
from pathlib import Path

import pytest
from mrseat import catalogue, sweep
from mrseat.interface import CONTROLLER_DESCRIPTION, CONTROLLER_STRATEGIES, METRICS
from mrseat.report import build, names
from mrseat.scenarios import (
    PASSIVE_CURRENTS,
    ROBUST_TINY,
    Scenario,
    ScenarioError,
    load_scenarios,
    robustness_matrix,
    tiny_robustness_matrix,
    write_scenarios,
)
from mrseat.seat_model import SeatParams

ENUMERATIONS = Path(__file__).parent / "data" / "SeatController_enumerations.xml"


def _cat():
    return catalogue.read_catalogue(ENUMERATIONS)


def test_the_matrix_covers_every_case_strategy_and_noise_setting():
    cat = _cat()
    strategies = [i.name for i in cat.strategies]
    noise = catalogue.noise_variants(cat)
    assert [(v.tag, dict(v.controller), v.sensor_noise) for v in noise] == [
        ("", {}, False),
        ("noisy_realistic", {"sensors": "realistic"}, True),
    ]
    full = robustness_matrix(strategies, noise=noise)
    cases = 3 * 3 * 4  # masses × classes × speeds
    # strategies × noise off/on, the Table 4 passive sweep's currents (0-3 A by 0.25 A)
    per_case = 2 * len(strategies) + 13
    assert len(full) == cases * per_case
    assert {s.current for s in full if s.current is not None} == set(PASSIVE_CURRENTS)
    assert len({s.name for s in full}) == len(full)
    sweep.check_unique(full)
    assert {s.seat["m_b"] for s in full} == {55.0, 80.0, 110.0}
    assert {(s.road_class, s.speed) for s in full} == {
        (c, v) for c in "CDE" for v in (0.5, 1.0, 2.0, 3.0)
    }
    assert all(not s.shock for s in full)
    assert all(s.controller == {} for s in full if not s.sensor_noise)
    assert all(s.controller == {"sensors": "realistic"} for s in full if s.sensor_noise)
    assert len({s.road for s in full}) == cases  # a case is a road (mass included)
    tiny = tiny_robustness_matrix(strategies, noise)
    assert len(tiny) == len(ROBUST_TINY["masses"]) * (
        2 * len(strategies) + len(ROBUST_TINY["currents"])
    )
    assert {s.duration for s in tiny} == {ROBUST_TINY["duration"]}
    sweep.check_scenarios(
        [s for s in tiny if s.strategy is not None],
        catalogue.read_catalogue(ENUMERATIONS),
        cat,
    )


def test_the_plant_parameters_enter_the_identity_and_round_trip(tmp_path):
    base = {"name": "a", "speed": 1.0, "seed": 0, "current": 1.0}
    light = Scenario(**base, seat={"m_b": 55})
    assert light.seat == {"m_b": 55.0} and isinstance(light.seat["m_b"], float)
    assert light.seat_params == dataclasses.replace(SeatParams(), m_b=55.0)
    assert Scenario(**base).seat_params == SeatParams()
    assert light.identity != Scenario(**base).identity
    assert light.road != Scenario(**base, seat={"m_b": 110.0}).road
    hash(light)
    sweep.check_unique([light, Scenario(**{**base, "name": "b"})])
    back = load_scenarios(write_scenarios([light], tmp_path / "s.json"))[0]
    assert back == light and back.identity == light.identity
    assert "seat" not in Scenario(**base).to_dict()
    for seat, message in (
        ({"mass": 55.0}, "seat has no parameter 'mass'"),
        ({"m_b": -1.0}, "SeatParams.m_b must be > 0"),
        ({"m_b": "heavy"}, "seat parameter m_b must be a real number"),
    ):
        with pytest.raises(ScenarioError, match="scenario 'a': " + message):
            Scenario(**base, seat=seat)


# rms driver acceleration per driver mass: constant currents, then strategies (off, on).
CURRENTS = {55.0: {0.0: 1.0, 1.0: 0.5, 2.0: 0.6}, 110.0: {0.0: 0.8, 1.0: 0.5, 2.0: 0.4}}
STRATEGIES = {
    55.0: {("skyhook", False): 0.45, ("skyhook", True): 0.55},
    110.0: {("skyhook", False): 0.36, ("skyhook", True): 0.48},
}


def _write(d: Path) -> None:
    d.mkdir()
    noise = catalogue.noise_variants(_cat())
    scenarios = robustness_matrix(
        ["skyhook"],
        masses=(55.0, 110.0),
        classes=("D",),
        speeds=(1.0,),
        currents=(0.0, 1.0, 2.0),
        noise=noise,
        duration=2.0,
        drop_first=0.5,
    )
    with (d / "metrics.csv").open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["name", "status", *METRICS])
        for s in scenarios:
            m = s.seat["m_b"]
            if s.current is not None:
                value = CURRENTS[m][s.current]
            else:
                value = STRATEGIES[m][(s.strategy, s.sensor_noise)]
            row = dict.fromkeys(METRICS, "")
            row["rms_driver_acc"] = value
            w.writerow([s.name, "ok", *row.values()])
    write_scenarios(scenarios, d / "scenarios.json")
    shutil.copyfile(ENUMERATIONS, d / CONTROLLER_DESCRIPTION)
    shutil.copyfile(
        ENUMERATIONS.with_name("SeatController_strategies.json"),
        d / CONTROLLER_STRATEGIES,
    )


def test_the_section_states_worst_and_median_ratios_and_draws_the_figure(tmp_path):
    _write(tmp_path / "rob")
    md, _ = build.write_report(
        tmp_path / "m",
        tmp_path / "d",
        tmp_path / "s",
        tmp_path / "out",
        tmp_path / "rob",
    )
    text = md.read_text()
    section = text.split("## Robustness", 1)[1].split("\n## ", 1)[0]
    # Rows by short label and variant.
    rows = {
        r[1]: [r[0], *r[2:]]
        for r in (
            [c.strip() for c in line.strip("|").split("|")]
            for line in section.splitlines()
            if line.startswith("| Skyhook |")
        )
    }
    off = rows["FMU defaults"]
    on = rows["sensors = realistic, sensor noise"]
    # off: 0.45/0.5 = 0.9 (55 kg), 0.36/0.4 = 0.9 (110 kg); on: 1.1 and 1.2
    assert off[1:4] == ["2", "0.900", "0.900"]
    assert on[1:6] == ["2", "1.150", "1.200", "110 kg, class D, 1 m/s random", "0 / 2"]
    assert "2 / 2" in off
    assert (tmp_path / "out" / names.FIGURES_DIR / "robustness_mass.png").is_file()
    assert "figures/robustness_mass.png" in section
    assert not re.search(r"\*\*Not available:\*\*", section)


def test_without_a_robustness_sweep_the_report_says_so_at_its_top(tmp_path):
    md, _ = build.write_report(
        tmp_path / "m", tmp_path / "d", tmp_path / "s", tmp_path / "out"
    )
    top = md.read_text().split("\n## ", 1)[0]
    assert "no robustness sweep given" in top


def test_the_tiny_matrix_runs_through_the_sweep_cli_and_the_report(
    tmp_path, controller_dist
):
    out = tmp_path / "rob"
    code = sweep.main(
        ["--robustness", "--quick", "--dist", str(controller_dist), "--out", str(out)]
        + ["--workers", "2"]
    )
    assert code == 0
    ran = load_scenarios(out / "scenarios.json")
    cat = catalogue.read_catalogue(controller_dist / "SeatController.fmu")
    assert len(ran) == len(
        tiny_robustness_matrix(
            [i.name for i in cat.strategies], catalogue.noise_variants(cat)
        )
    )
    md, _ = build.write_report(
        tmp_path / "m", tmp_path / "d", tmp_path / "s", tmp_path / "o", out
    )
    section = md.read_text().split("## Robustness", 1)[1].split("\n## ", 1)[0]
    assert "Not available" not in section
    # A row per strategy and sensor setting, each over the two cases.
    rows = len(catalogue.noise_variants(cat)) * len(cat.strategies)
    assert section.count("| 2 |") == rows
