"""The native Rust master (validation/native-master) against the fmpy master
(`mrseat.cosim.simulate`) on the same road file and parameters: the driver acceleration
series agree to 1e-9 of its peak."""

import json
import subprocess

import numpy as np
import pytest
from conftest import REPO
from mrseat import cosim, fmu_slaves, interface, roads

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


def native(dist, road_file, out, args):
    cmd = ["cargo", "run", "--release", "-q", "-p", "native-master", "--"]
    cmd += ["--damper", str(dist / "MRDamper.fmu"), "--road", str(road_file)]
    cmd += ["--duration", str(DURATION), "--out", str(out), *args]
    run = subprocess.run(cmd, check=False, cwd=REPO, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    return json.loads(run.stdout), np.genfromtxt(out, delimiter=",", names=True)


def fmpy_run(dist, road_file, strategy, current, damper_params):
    data = np.loadtxt(road_file, delimiter=",", skiprows=1)
    road = interface.RoadSamples(data[:, 0], data[:, 1])
    damper = fmu_slaves.FmuDamper(
        fmu_slaves.load_fmu(dist / "MRDamper.fmu"), damper_params
    )
    controller = None
    if strategy is not None:
        image = fmu_slaves.load_fmu(dist / "SeatController.fmu")
        controller = fmu_slaves.FmuController(image, {"strategy": strategy})
    return cosim.simulate(road, DURATION, damper, controller, current=current)


@pytest.mark.parametrize(
    ("strategy", "current", "damper_params"),
    [(5, 0.0, {}), (2, 0.0, {}), (None, 1.5, {"tau": 0.01})],
)
def test_native_master_reproduces_the_fmpy_master(
    dist_dir, road_file, tmp_path, strategy, current, damper_params
):
    args = [f"--damper-set={k}={v}" for k, v in damper_params.items()]
    if strategy is None:
        args += ["--current", str(current)]
    else:
        args += ["--controller", str(dist_dir / "SeatController.fmu")]
        args += ["--set", f"strategy={strategy}"]
    summary, table = native(dist_dir, road_file, tmp_path / "native.csv", args)
    reference = fmpy_run(dist_dir, road_file, strategy, current, damper_params).table
    assert summary["steps"] == len(reference["time"]) == round(DURATION / 1e-3)
    np.testing.assert_array_equal(table["time"], reference["time"])
    np.testing.assert_array_equal(table["z0"], reference["z0"])
    for column in ("driver_acceleration", "stroke", "current"):
        a, b = table[column], reference[column]
        scale = np.max(np.abs(b))
        assert scale > 0.0
        deviation = np.max(np.abs(a - b)) / scale
        assert deviation <= 1e-9, f"{column}: {deviation:.3g} of its peak"
    assert summary["rms_driver_acc"] == pytest.approx(
        np.sqrt(np.mean(reference["driver_acceleration"] ** 2)), rel=1e-9
    )


def test_native_master_refuses_an_unknown_parameter(dist_dir, road_file, tmp_path):
    cmd = ["cargo", "run", "--release", "-q", "-p", "native-master", "--"]
    cmd += ["--damper", str(dist_dir / "MRDamper.fmu"), "--road", str(road_file)]
    cmd += ["--duration", "1", "--damper-set", "no_such_parameter=1"]
    run = subprocess.run(cmd, check=False, cwd=REPO, capture_output=True, text=True)
    assert run.returncode != 0
    assert "no_such_parameter" in run.stderr
