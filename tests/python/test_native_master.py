"""The native Rust master (validation/native-master), the engine of the sweeps, against the fmpy
master (`mrseat.cosim.simulate`): the importer cross-check of `mrseat.crosscheck` at CI size
(every column of every run of the subset within its tolerance), the single-run command on a road
file, and bad input."""

import dataclasses
import json
import subprocess

import numpy as np
import pytest
from conftest import REPO
from mrseat import (
    catalogue,
    cosim,
    crosscheck,
    fmu_slaves,
    interface,
    native,
    roads,
    seat_model,
)
from mrseat.scenarios import Scenario

DURATION = 3.0  # s


@pytest.fixture(scope="module")
def road_file(tmp_path_factory):
    return roads.write_road_file(
        tmp_path_factory.mktemp("road") / "road.csv",
        "D",
        1.0,
        DURATION + 0.5,
        1000.0,
        3,
    )


def native_cli(dist, road_file, out, args):
    cmd = ["cargo", "run", "--release", "-q", "-p", "native-master", "--bin"]
    cmd += ["native-master", "--", "--damper", str(dist / "MRDamper.fmu")]
    cmd += ["--road", str(road_file), "--duration", str(DURATION), "--out", str(out)]
    run = subprocess.run(
        [*cmd, *args], check=False, cwd=REPO, capture_output=True, text=True
    )
    assert run.returncode == 0, run.stderr
    return json.loads(run.stdout), np.genfromtxt(out, delimiter=",", names=True)


def test_the_cross_check_subset_agrees_in_every_column(dist_dir):
    cat = catalogue.read_catalogue(dist_dir / interface.CONTROLLER_FILE)
    scenarios = crosscheck.subset(cat, crosscheck.DURATION["quick"])
    names = {s.name for s in scenarios}
    assert {f"x_{i.name}_ideal" for i in cat.strategies} <= names
    assert {f"x_{i.name}_realistic_noisy" for i in cat.strategies} <= names
    assert any(s.shock for s in scenarios) and any(s.current for s in scenarios)
    result = crosscheck.run(scenarios, dist_dir)
    worst = result["largest_deviation"]
    assert set(worst) == set(interface.COLUMNS)
    assert result["failures"] == {}
    bad = {c: d for c, d in worst.items() if not d <= crosscheck.TOLERANCE}
    assert not bad, bad


def _tables(n: int = 400) -> dict[str, np.ndarray]:
    t = np.arange(n) * 1e-3
    return {c: np.sin(7.0 * t + j) + 2.0 for j, c in enumerate(interface.COLUMNS)}


def _parted(base: dict[str, np.ndarray], at: int, by: float) -> dict[str, np.ndarray]:
    """``base`` with the current shifted by ``by`` from sample ``at`` on."""
    out = {c: v.copy() for c, v in base.items()}
    out["current"][at:] += by
    return out


def test_a_scenario_whose_twins_agree_is_judged_over_the_whole_run():
    base = _tables()
    twins = [_parted(base, 0, 1e-9), _parted(base, 0, -1e-9)]
    assert crosscheck.horizon(base, twins) is None
    assert (
        crosscheck.judge(base, _parted(base, 390, 1e-9), twins, 1e-3)["failures"] == []
    )
    late_fault = crosscheck.judge(base, _parted(base, 390, 1e-3), twins, 1e-3)
    assert late_fault["failures"] == ["current"] and late_fault["horizon_s"] is None


def test_past_the_twins_horizon_the_rms_decides_and_before_it_the_samples():
    base = _tables()
    # The twins part at sample 200 (beyond TOLERANCE/10 of the column's peak, 3).
    twins = [_parted(base, 200, 1e-5), _parted(base, 250, -1.0)]
    assert crosscheck.horizon(base, twins) == 200
    # Another run that parts after the horizon with the same rms (the samples reordered).
    other = {c: v.copy() for c, v in base.items()}
    other["current"][300:] = base["current"][300:][::-1]
    judged = crosscheck.judge(base, other, twins, 1e-3)
    assert judged["failures"] == [] and judged["horizon_s"] == pytest.approx(0.2)
    assert judged["deviation"]["current"] > 0.1 and judged["checked"]["current"] == 0.0
    # A fault before the horizon, and one after it that moves the rms by 5 %.
    assert crosscheck.judge(base, _parted(base, 150, 1e-3), twins, 1e-3)[
        "failures"
    ] == ["current"]
    moved = {c: v.copy() for c, v in base.items()}
    moved["current"][300:] *= 1.1
    assert crosscheck.judge(base, moved, twins, 1e-3)["failures"] == ["current (rms)"]


def test_twins_change_only_the_seat_spring_and_carry_their_own_names():
    s = Scenario(name="x", speed=1.0, seed=0, current=1.0, seat={"m_b": 55.0})
    a, b = crosscheck.twins(s)
    assert {a.name, b.name, s.name} == {"x.twin+1", "x.twin-1", "x"}
    k_s = seat_model.SeatParams().k_s
    assert dict(a.seat) == {"m_b": 55.0, "k_s": k_s * (1 + crosscheck.TWIN)}
    assert dict(b.seat)["k_s"] == k_s * (1 - crosscheck.TWIN)
    assert dataclasses.replace(a, name="x", seat=s.seat) == s


def test_deviations_flag_a_difference_and_a_nan_mismatch():
    a = {c: np.array([1.0, 2.0, np.nan]) for c in interface.COLUMNS}
    b = {c: v.copy() for c, v in a.items()}
    b["force"] = np.array([1.0, 2.5, np.nan])
    b["stroke"] = np.array([1.0, 2.0, 3.0])
    d = crosscheck.deviations(a, b)
    assert d["time"] == 0.0 and d["force"] == pytest.approx(0.2)
    assert np.isnan(d["stroke"])


@pytest.mark.parametrize(
    ("strategy", "current", "damper_params"),
    [("adrc_icsa_anfis", 0.0, {}), ("skyhook", 0.0, {}), (None, 1.5, {"tau": 0.01})],
)
def test_the_single_run_command_reproduces_the_fmpy_master(
    dist_dir, road_file, tmp_path, strategy, current, damper_params
):
    args = [f"--damper-set={k}={v}" for k, v in damper_params.items()]
    if strategy is None:
        args += ["--current", str(current)]
    else:
        args += ["--controller", str(dist_dir / "SeatController.fmu")]
        args += ["--set", f"strategy={strategy}"]
    summary, table = native_cli(dist_dir, road_file, tmp_path / "native.csv", args)
    data = np.loadtxt(road_file, delimiter=",", skiprows=1)
    road = interface.RoadSamples(data[:, 0], data[:, 1])
    damper = fmu_slaves.FmuDamper(
        fmu_slaves.load_fmu(dist_dir / "MRDamper.fmu"), damper_params
    )
    controller = None
    if strategy is not None:
        image = fmu_slaves.load_fmu(dist_dir / "SeatController.fmu")
        cat = catalogue.from_model_description(image.model_description, "fmu")
        controller = fmu_slaves.FmuController(image, cat.start_values(strategy, {}))
    reference = cosim.simulate(road, DURATION, damper, controller, current=current)
    assert summary["steps"] == len(reference.table["time"]) == round(DURATION / 1e-3)
    native = {c: table[c] for c in interface.COLUMNS}
    worst = crosscheck.deviations(native, reference.table)
    assert all(d <= crosscheck.TOLERANCE for d in worst.values()), worst
    assert summary["rms_driver_acc"] == pytest.approx(
        np.sqrt(np.mean(reference.table["driver_acceleration"] ** 2)), rel=1e-6
    )


def test_native_master_refuses_an_unknown_parameter(dist_dir, road_file, tmp_path):
    cmd = ["cargo", "run", "--release", "-q", "-p", "native-master", "--bin"]
    cmd += ["native-master", "--", "--damper", str(dist_dir / "MRDamper.fmu")]
    cmd += ["--road", str(road_file), "--duration", "1"]
    cmd += ["--damper-set", "no_such_parameter=1"]
    run = subprocess.run(cmd, check=False, cwd=REPO, capture_output=True, text=True)
    assert run.returncode != 0
    assert "no_such_parameter" in run.stderr


def test_a_chunk_with_a_name_twice_is_refused(dist_dir):
    # Each run's files and outcome are keyed by name: a second run of a name would read the first's.
    s = Scenario(name="x", speed=1.0, seed=0, current=1.0)
    with pytest.raises(ValueError, match="unique in a chunk: x"):
        native.run_chunk(
            [s, dataclasses.replace(s, seed=1)], dist_dir / "MRDamper.fmu", None
        )
