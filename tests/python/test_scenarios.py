"""Scenarios (`mrseat.scenarios`) and the dask sweep (`mrseat.sweep`): validation with clear
errors, the matrices, scenario files, the best passive current, and the isolation of failing
runs (docs/equations.md)."""

import csv
import dataclasses
import json
import pickle
import shutil
import textwrap
from pathlib import Path

import numpy as np
import pytest
from mrseat import catalogue, interface, native, roads, scenarios, sweep
from mrseat.scenarios import (
    PASSIVE_CURRENTS,
    Scenario,
    ScenarioError,
    default_matrix,
    load_scenarios,
    paper_matrix,
    passive_sweep,
    write_scenarios,
)

ENUMERATIONS = Path(__file__).parent / "data" / "SeatController_enumerations.xml"
BASE = {"name": "case", "speed": 1.0, "seed": 0, "current": 1.0}


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"strategy": 7, "current": None}, "strategy must be the name"),
        ({"strategy": True, "current": None}, "strategy must be the name"),
        ({"speed": -1.0}, "speed must be > 0"),
        ({"road_class": "I"}, "road_class must be one ISO 8608 class letter A-H"),
        ({"road_class": "DD"}, "road_class"),
        ({"duration": 1.0, "step": 2.0, "drop_first": 0.5}, "larger than the duration"),
        ({"duration": 10.0, "drop_first": 10.0}, "drop_first must be in"),
        ({"duration": 10.0, "step": 0.003}, "whole number of steps"),
        ({"step": 0.0}, "step must be > 0"),
        ({"seed": -1}, "seed must be an integer >= 0"),
        ({"seed": 1.5}, "seed must be an integer >= 0"),
        ({"strategy": "skyhook"}, "exactly one of strategy"),
        ({"current": None}, "exactly one of strategy"),
        ({"current": -0.1}, "current must be >= 0 A"),
        ({"road_method": "spline"}, "road_method"),
        ({"force_hold": "foh"}, "force_hold"),
        ({"speed": float("nan")}, "speed must be finite"),
        ({"shock": True, "bump_time": 59.9}, "does not fit"),
        ({"shock": True, "duration": 0.4, "drop_first": 0.0}, "does not fit"),
        ({"bump_length": 0.0}, "bump_length must be > 0"),
        ({"name": "a b"}, "name must start"),
        ({"controller": {"omega_c": 40.0}}, "runs a constant current"),
        ({"sensor_noise": True}, "sensor_noise is on but the scenario runs a constant"),
        ({"sensor_noise": 1}, "sensor_noise must be true or false"),
        ({"noise_seed": -2}, "noise_seed must be an integer >= 0"),
        (
            {"strategy": "skyhook", "current": None, "controller": {"xi": [1]}},
            "controller parameter xi must be a real number",
        ),
        ({"damper": {"tau": "x"}}, "damper parameter tau must be a real number"),
    ],
)
def test_invalid_scenarios_raise_naming_the_scenario(changes, message):
    with pytest.raises(ScenarioError, match=message) as caught:
        Scenario(**(BASE | changes))
    assert repr((BASE | changes)["name"]) in str(caught.value)


def test_scenario_normalises_and_is_hashable_and_picklable():
    s = Scenario(
        name="n", speed=2, seed=3, road_class="d", current=0, damper={"tau": 0.01}
    )
    assert s.road_class == "D" and isinstance(s.speed, float) and s.current == 0.0
    assert dict(s.damper) == {"tau": 0.01}
    assert pickle.loads(pickle.dumps(s)) == s
    assert hash(s) == hash(pickle.loads(pickle.dumps(s)))
    with pytest.raises(TypeError):
        s.damper["tau"] = 1.0
    assert s.control_label == "constant_0A" and not s.uses_controller


def test_current_limit_follows_the_damper_i_max(damper_fmu_path):
    damper = catalogue.read_catalogue(damper_fmu_path)
    default = float(damper.parameter("I_max").start)
    ok = Scenario(**(BASE | {"current": 2.5, "damper": {"I_max": 2.5}}))
    sweep.check_scenarios([ok], damper, None)
    for bad, limit in (
        (Scenario(**(BASE | {"current": 2.5, "damper": {"I_max": 2.0}})), 2.0),
        (Scenario(**(BASE | {"current": default + 0.5})), default),
    ):
        with pytest.raises(ScenarioError, match=f"above I_max = {limit:g} A"):
            sweep.check_scenarios([bad], damper, None)


def test_paper_matrix_and_passive_sweep():
    names = [i.name for i in catalogue.read_catalogue(ENUMERATIONS).strategies]
    matrix = paper_matrix(names)
    assert len(matrix) == 2 * 2 * len(names) * 5
    assert {s.speed for s in matrix} == {1.0, 2.0}
    assert {s.shock for s in matrix} == {False, True}
    assert {s.strategy for s in matrix} == set(names)
    assert {s.seed for s in matrix} == set(range(5))
    assert all(s.duration >= 60.0 and s.road_class == "D" for s in matrix)
    passive = passive_sweep()
    assert PASSIVE_CURRENTS == pytest.approx(np.arange(0.0, 3.01, 0.25))
    assert len(passive) == 2 * 2 * len(PASSIVE_CURRENTS) * 5
    assert all(s.current is not None for s in passive)
    everything = default_matrix(names)
    assert len({s.name for s in everything}) == len(everything)
    quick = default_matrix(names, quick=True)
    assert len({s.name for s in quick}) == len(quick) < len(everything)


def test_road_is_independent_of_the_step_and_shock_adds_the_bump():
    fine = Scenario(**(BASE | {"duration": 10.0, "drop_first": 2.0, "step": 1e-4}))
    coarse = Scenario(**(BASE | {"duration": 10.0, "drop_first": 2.0}))
    np.testing.assert_array_equal(fine.samples().z0, coarse.samples().z0)
    shock = Scenario(**(BASE | {"duration": 10.0, "drop_first": 2.0, "shock": True}))
    road, plain = shock.samples(), coarse.samples()
    bump, _ = roads.bump(
        road.t, 1.0, shock.bump_start, roads.BUMP_HEIGHT, roads.BUMP_LENGTH
    )
    np.testing.assert_allclose(road.z0 - plain.z0, bump, atol=1e-15)
    # Centred in the kept window [2, 10] s.
    assert shock.bump_start + 0.5 * roads.BUMP_LENGTH / 1.0 == pytest.approx(6.0)


TOML = """
[defaults]
duration = 12.0
drop_first = 2.0

[[scenarios]]
name = "toml_ctl"
speed = 2.0
seed = 4
strategy = "adrc_icsa_anfis"
shock = true
[scenarios.controller]
omega_c = 40.0
inverse_model = "icsa_anfis.json"

[[scenarios]]
name = "toml_passive"
speed = 1
seed = 1
current = 0.75
[scenarios.damper]
tau = 0.005
"""


def test_scenario_files_round_trip(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text(TOML)
    ctl, passive = load_scenarios(path)
    assert ctl.duration == 12.0 and ctl.strategy == "adrc_icsa_anfis" and ctl.shock
    assert ctl.controller == {"omega_c": 40.0, "inverse_model": "icsa_anfis.json"}
    assert passive.current == 0.75 and dict(passive.damper) == {"tau": 0.005}
    again = load_scenarios(write_scenarios([ctl, passive], tmp_path / "s.json"))
    assert again == [ctl, passive]


@pytest.mark.parametrize(
    ("text", "suffix", "message"),
    [
        (
            '{"scenarios": [{"name": "x", "speed": 1, "seed": 0, "current": 1, "sped": 2}]}',
            ".json",
            "scenario 'x': unknown key",
        ),
        (
            '{"scenarios": [{"name": "x", "seed": 0, "current": 1}]}',
            ".json",
            "scenario 'x': missing speed",
        ),
        (
            '{"scenarios": [{"name": "x", "speed": 1, "seed": 0, "strategy": 9}]}',
            ".json",
            "strategy must be the name",
        ),
        (
            (
                '{"scenarios": [{"name": "x", "speed": 1, "seed": 0, "current": 1},'
                ' {"name": "x", "speed": 2, "seed": 0, "current": 1}]}'
            ),
            ".json",
            "duplicate scenario name",
        ),
        ('{"scenarios": []}', ".json", "non-empty list"),
        ('{"scenario": []}', ".json", "unknown top-level key"),
        ("[[scenarios]\nname=", ".toml", "scenario file"),
        ("{}", ".yaml", "unknown format"),
    ],
)
def test_bad_scenario_files(tmp_path, text, suffix, message):
    path = tmp_path / f"bad{suffix}"
    path.write_text(text)
    with pytest.raises(ScenarioError, match=message):
        load_scenarios(path)


def test_missing_scenario_file(tmp_path):
    with pytest.raises(ScenarioError, match="nope.toml"):
        load_scenarios(tmp_path / "nope.toml")


def _record(speed, shock, seed, current, acc):
    s = Scenario(
        name=f"r{speed:g}{shock}{seed}{current:g}",
        speed=speed,
        seed=seed,
        shock=shock,
        current=current,
    )
    return sweep.RunRecord(
        s,
        "ok",
        metrics={"rms_driver_acc": acc, "rms_stroke": 0.01, "wk_rms_driver": acc / 2},
    )


def test_best_passive_picks_the_lowest_mean_over_seeds():
    records = [
        _record(1.0, False, 0, 0.0, 1.0),
        _record(1.0, False, 1, 0.0, 1.2),
        _record(1.0, False, 0, 1.0, 0.7),
        _record(1.0, False, 1, 1.0, 0.9),  # mean 0.8: best on this road
        _record(1.0, False, 0, 2.0, 0.6),
        _record(1.0, False, 1, 2.0, 1.3),  # mean 0.95
        _record(2.0, True, 0, 3.0, 0.5),
        sweep.RunRecord(
            Scenario(name="f", speed=2.0, seed=0, shock=True, current=0.0),
            "failed",
            error="x",
        ),
    ]
    passive = sweep.passive_table(records)
    assert len(passive) == 4
    best = sweep.best_passive(records)
    assert [(b["speed"], b["road"], b["current"]) for b in best] == [
        (1.0, "random", 1.0),
        (2.0, "shock", 3.0),
    ]
    assert best[0]["rms_driver_acc_mean"] == pytest.approx(0.8)
    assert best[0]["seeds"] == 2


def test_run_chunk_records_a_broken_fmu(tmp_path):
    broken = tmp_path / interface.DAMPER_FILE
    broken.write_text("not an FMU")
    [record] = sweep.run_chunk(
        [Scenario(**(BASE | {"duration": 2.0, "drop_first": 0.5}))], broken, None
    )
    assert record.status == "failed"
    assert "scenario 'case'" in record.error and str(broken) in record.error


def test_sweep_isolates_failures(tmp_path, damper_fmu_path, capsys):
    dist = tmp_path / "dist"
    dist.mkdir()
    shutil.copy(
        damper_fmu_path, dist / interface.DAMPER_FILE
    )  # no SeatController.fmu here
    short = {"speed": 2.0, "seed": 3, "duration": 2.0, "drop_first": 0.5}
    scenarios = [
        # Another road: sorted by road, it runs last.
        Scenario(name="good", current=1.0, **(short | {"seed": 4})),
        Scenario(name="diverges", current=3.0, step=0.02, **short),
        Scenario(
            name="refused", current=1.0, damper={"I_max": 2.9, "tau": -1.0}, **short
        ),
        Scenario(name="no_controller", strategy="adrc_icsa_anfis", **short),
        Scenario(name="good_too", current=2.0, **short),
    ]
    result = sweep.run_sweep(
        scenarios, dist, tmp_path / "out", workers=2, series=["good*"]
    )
    # Chunked by road, reported in the given order.
    assert [r.name for r in result.records] == [s.name for s in scenarios]
    status = {r.name: r.status for r in result.records}
    assert status == {
        "good": "ok",
        "diverges": "failed",
        "refused": "failed",
        "no_controller": "skipped",
        "good_too": "ok",
    }
    failed = {r.name: r for r in result.failed}
    mid_run = failed["diverges"]
    assert (
        "scenario 'diverges'" in mid_run.error and "communication step" in mid_run.error
    )
    assert mid_run.failed_step > 0
    assert mid_run.failed_time == pytest.approx(mid_run.failed_step * 0.02)
    assert "tau" in failed["refused"].error
    out = tmp_path / "out"
    summary = json.loads((out / "summary.json").read_text())
    assert summary["counts"] == {"ok": 2, "failed": 2, "skipped": 1}
    assert {f["name"] for f in summary["failed"]} == {"diverges", "refused"}
    with (out / "metrics.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert [r["name"] for r in rows] == [s.name for s in scenarios]
    assert float(rows[0]["rms_driver_acc"]) > 0 and rows[1]["error"]
    assert sorted(p.name for p in (out / "series").iterdir()) == [
        "good.csv",
        "good_too.csv",
    ]
    assert load_scenarios(out / "scenarios.json") == scenarios
    best = list(csv.DictReader((out / "best_passive.csv").open()))
    assert [float(b["current"]) for b in best] in ([1.0], [2.0])
    printed = capsys.readouterr().out
    assert "sweep: 5 of 5 runs in" in printed
    assert "diverges: FAILED" in printed and "refused: FAILED" in printed


def test_cli_on_a_running_scheduler_and_a_missing_dist(tmp_path, dist_dir, capsys):
    from distributed import LocalCluster

    path = tmp_path / "one.json"
    one = Scenario(
        name="cli", speed=1.0, seed=0, duration=2.0, drop_first=0.5, current=0.5
    )
    write_scenarios([one], path)
    out = tmp_path / "out"
    with LocalCluster(
        n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        args = [
            "--dist",
            str(dist_dir),
            "--out",
            str(out),
            "--scenario-file",
            str(path),
        ]
        code = sweep.main([*args, "--scheduler", cluster.scheduler_address])
    assert code == 0
    printed = capsys.readouterr().out
    assert f"1 scenarios on {cluster.scheduler_address}" in printed
    assert "1 ok, 0 failed" in printed
    assert (out / "metrics.csv").is_file()
    assert sweep.main(["--dist", str(tmp_path / "nowhere"), "--out", str(out)]) == 2
    assert "MRDamper.fmu not found" in capsys.readouterr().err


def docstring_example() -> str:
    """The scenario file of `mrseat.scenarios`' docstring (ICSA at omega_c = 50 rad/s)."""
    return textwrap.dedent(scenarios.__doc__.split("::\n", 1)[1])


def two_omega_c(tmp_path) -> list[Scenario]:
    """The docstring's scenario and a copy that differs only in omega_c."""
    text = docstring_example()
    other = text.split("[[scenarios]]", 1)[1]
    other = other.replace('"v1_random_s0_icsa"', '"v1_random_s0_icsa_fast"')
    path = tmp_path / "two.toml"
    path.write_text(text + "[[scenarios]]" + other.replace("50.0", "80.0"))
    return load_scenarios(path)


def test_scenarios_that_differ_only_in_omega_c_are_two_rows(tmp_path):
    a, b = two_omega_c(tmp_path)
    assert a.controller["omega_c"] == 50.0 and b.controller["omega_c"] == 80.0
    assert a.road == b.road and a.identity != b.identity
    records = [
        sweep.RunRecord(
            s,
            "ok",
            metrics={"rms_driver_acc": acc, "rms_stroke": 0.01, "wk_rms_driver": acc},
        )
        for s, acc in ((a, 0.5), (b, 0.7))
    ]
    rows = sweep.strategy_table(records)
    assert [r["rms_driver_acc_mean"] for r in rows] == [0.5, 0.7]


def test_one_run_twice_under_two_names_is_an_error(tmp_path):
    a, _ = two_omega_c(tmp_path)
    twin = dataclasses.replace(a, name="twin")
    with pytest.raises(
        ScenarioError, match="'v1_random_s0_icsa' and 'twin' are the same"
    ):
        sweep.check_unique([a, twin])
    sweep.check_unique([a, dataclasses.replace(a, name="next_seed", seed=1)])


def test_scenarios_are_checked_against_the_modelDescription():
    cat = catalogue.read_catalogue(ENUMERATIONS)
    short = {"speed": 1.0, "seed": 0}
    good = Scenario(
        name="ok",
        strategy="adrc_icsa_anfis",
        controller={"preset": "paper", "sensors": "realistic", "omega_c": 80.0},
        **short,
    )
    damper = catalogue.read_catalogue(ENUMERATIONS)  # no current scenario: unused
    sweep.check_scenarios([good], damper, cat)
    for controller, strategy, message in (
        ({}, "adrc_icsa", "strategy = 'adrc_icsa' is not a value of its enumeration"),
        ({"omega": 1.0}, "skyhook", "has no parameter 'omega'"),
        ({"preset": "fast"}, "skyhook", "preset = 'fast' is not a value"),
        ({"xi": 11.0}, "skyhook", r"xi = 11.0 is outside its range \[0, 10\]"),
        ({"sensors": 1}, "skyhook", "sensors = 1 is not a value"),
        ({"strategy": "add"}, "skyhook", "not as a parameter"),
    ):
        bad = Scenario(name="bad", strategy=strategy, controller=controller, **short)
        with pytest.raises(ScenarioError, match="scenario 'bad': .*" + message):
            sweep.check_scenarios([bad], damper, cat)


def test_sensor_noise_is_part_of_the_identity():
    base = {"name": "a", "speed": 1.0, "seed": 0, "strategy": "skyhook"}
    quiet, noisy = Scenario(**base), Scenario(**base, sensor_noise=True)
    assert quiet.road == noisy.road and quiet.identity != noisy.identity
    assert noisy.effective_noise_seed == 0
    assert Scenario(**base, sensor_noise=True, noise_seed=7).effective_noise_seed == 7
    sweep.check_unique([quiet, dataclasses.replace(noisy, name="b")])


def test_the_default_matrix_runs_every_preset_and_sensor_mode_of_the_fmu():
    cat = catalogue.read_catalogue(ENUMERATIONS)
    names = [i.name for i in cat.strategies]
    full = catalogue.matrix_variants(cat, quick=False)
    assert [(v.tag, dict(v.controller), v.sensor_noise) for v in full] == [
        ("paper_ideal", {"preset": "paper", "sensors": "ideal"}, False),
        ("paper_realistic", {"preset": "paper", "sensors": "realistic"}, True),
        ("tuned_ideal", {"preset": "tuned", "sensors": "ideal"}, False),
        ("tuned_realistic", {"preset": "tuned", "sensors": "realistic"}, True),
    ]
    quick = catalogue.matrix_variants(cat, quick=True)
    assert [v.tag for v in quick] == ["paper_ideal"]
    matrix = default_matrix(names, False, full)
    controlled = [s for s in matrix if s.strategy is not None]
    assert len(controlled) == 4 * len(paper_matrix(names))
    assert len({s.name for s in matrix}) == len(matrix)
    sweep.check_scenarios(
        [s for s in matrix if s.strategy is not None],
        catalogue.Catalogue("-", {}, (), ()),
        cat,
    )
    sweep.check_unique(matrix)
    assert all(
        s.sensor_noise == (s.controller["sensors"] != "ideal") for s in controlled
    )
    # The sweep chunks by road: one key per road the native master generates.
    generated = {}
    for sc in matrix:
        generated.setdefault(sweep.road_key(sc), set()).add(
            json.dumps(native._road(sc, Path("unused")), sort_keys=True)
        )
    assert all(len(v) == 1 for v in generated.values())
    assert len({next(iter(v)) for v in generated.values()}) == len(generated) == 20
    # An FMU without these parameters: one plain variant.
    plain = catalogue.Catalogue("no enumerations", {}, (), ())
    assert catalogue.matrix_variants(plain, quick=False) == [scenarios.Variant()]


def test_the_sensing_modes_are_the_tuned_presets_sets(dist_dir):
    """The modes the sweeps and the optimum run are the sets `mrseat.presets` tunes (and the
    FMU's preset holds), the cab accelerometer only in the last."""
    from mrseat import interface, presets

    cat = catalogue.read_catalogue(dist_dir / interface.CONTROLLER_FILE)
    modes = catalogue.sensing_modes(cat)
    assert [m.tag for m in modes] == list(presets.MODES)
    assert [m.sensor_noise for m in modes] == [False, True, True]
    assert [m.controller.get(catalogue.CAB) for m in modes] == [None, False, True]


def test_noisy_variants_tell_the_controller_the_noise_the_master_adds(dist_dir):
    """With the master's sensor noise on, the controller's filters get its variances
    (`sensors.filter_variances`), and those are the variances of the noise drawn."""
    from mrseat import interface, sensors

    cat = catalogue.read_catalogue(dist_dir / interface.CONTROLLER_FILE)
    told = sensors.filter_variances(interface.DEFAULT_STEP)
    noisy = [
        v
        for v in catalogue.matrix_variants(cat, False) + catalogue.noise_variants(cat)
        if v.sensor_noise
    ]
    # (paper, tuned) x (realistic, realistic with the cab accelerometer), and the two modes in
    # the robustness matrix.
    assert len(noisy) == 6
    for v in noisy:
        assert {k: v.controller[k] for k in told} == told, v.tag
    for v in catalogue.matrix_variants(cat, False):
        assert v.sensor_noise or "r_a" not in v.controller
    drawn = sensors.SensorNoise.draw(3, 200_000, interface.DEFAULT_STEP)
    accel = drawn.seat_acceleration - drawn.seat_acceleration.mean()
    assert np.var(accel) == pytest.approx(told["r_a"], rel=0.02)
    assert np.var(drawn.stroke) == pytest.approx(told["r_stroke"], rel=0.02)
