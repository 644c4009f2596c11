"""The fmpy co-simulation master (`mrseat.cosim`): convergence in the communication step, the
monolithic cross-check against the Python damper reference, closed-loop runs per strategy,
passive damper physics, the plant coupling and the error paths (docs/equations.md, docs/design.md).

Needs `MRDamper.fmu` and `SeatController.fmu` (a missing one fails).
"""

import itertools
import math
import zipfile

import numpy as np
import pytest
from mrseat import catalogue, cosim, fmu_slaves, interface, roads, sensors
from mrseat.seat_model import SeatModel, SeatParams, continuous_matrices


@pytest.fixture(scope="module")
def damper_image(damper_fmu_path):
    return fmu_slaves.load_fmu(damper_fmu_path)


def _road(speed, duration, fs, seed):
    profile = roads.road_profile("D", speed, duration, fs, seed)
    return interface.RoadSamples(profile.t, profile.z0)


def _run(image, road, duration, current, **kw):
    return cosim.simulate(
        road, duration, fmu_slaves.FmuDamper(image), current=current, **kw
    )


def test_convergence_1ms_against_0_1ms(damper_image):
    # One road, generated once at 10 kHz (harmonic, 10 1/m cut-off), serves both steps.
    road = _road(2.0, 8.0, 10_000.0, seed=11)
    errors = cosim.convergence_study(
        road,
        8.0,
        damper_image,
        current=1.0,
        steps=[1e-3],
        reference_step=1e-4,
        drop_first=2.0,
    )
    assert errors["trapezoid"][1e-3] < 0.02, errors
    # The default hold of the force converges faster than a ZOH of the force at t_k.
    assert errors["trapezoid"][1e-3] < 0.25 * errors["zoh"][1e-3], errors


def _square_current(n, h, levels=(0.0, 1.5, 3.0, 0.5), period=0.25):
    k = (np.arange(n) * h / period).astype(int) % len(levels)
    return np.asarray(levels)[k]


def test_fmu_loop_matches_the_python_reference_damper(damper_image):
    duration, h = 4.0, 1e-3
    road = _road(1.0, duration, 1000.0, seed=5)
    current = _square_current(round(duration / h), h)
    fmu = cosim.simulate(
        road, duration, fmu_slaves.FmuDamper(damper_image), current=current
    )
    ref = cosim.simulate(road, duration, cosim.ReferenceDamper(), current=current)
    a, b = fmu.evaluate(1.0), ref.evaluate(1.0)
    assert abs(a["rms_driver_acc"] / b["rms_driver_acc"] - 1.0) < 0.01
    force_error = np.sqrt(np.mean((fmu.table["force"] - ref.table["force"]) ** 2))
    assert force_error / np.sqrt(np.mean(ref.table["force"] ** 2)) < 0.005


def _check_bounded(table, i_max):
    for column in interface.COLUMNS:
        values = table[column]
        if column in ("force_demand", "disturbance_estimate", "force_command"):
            continue
        assert np.all(np.isfinite(values)), column
    assert np.all((table["current"] >= 0.0) & (table["current"] <= i_max))


def test_constant_current_run_without_controller(damper_image, tmp_path):
    road = _road(1.0, 3.0, 1000.0, seed=2)
    result = _run(damper_image, road, 3.0, current=1.25)
    _check_bounded(result.table, 3.0)
    assert np.all(result.table["current"] == 1.25)
    assert np.all(np.isnan(result.table["force_demand"]))
    m = result.evaluate(1.0)
    assert set(m) == set(interface.METRICS)
    assert m["rms_force_error"] is None
    assert m["rms_current"] == pytest.approx(1.25)
    assert isinstance(m["comfort"], str)
    csv = result.write_csv(tmp_path / "run.csv")
    lines = csv.read_text().splitlines()
    assert lines[0] == ",".join(interface.COLUMNS)
    assert len(lines) == 1 + 3000


def _controller(dist, strategy, **parameters):
    path = dist / interface.CONTROLLER_FILE
    cat = catalogue.read_catalogue(path)
    return fmu_slaves.FmuController(
        fmu_slaves.load_fmu(path), cat.start_values(strategy, parameters)
    )


def test_closed_loop_every_strategy(controller_dist, damper_image):
    names = [
        i.name
        for i in catalogue.read_catalogue(
            controller_dist / interface.CONTROLLER_FILE
        ).strategies
    ]
    assert names
    road = _road(1.0, 3.0, 1000.0, seed=4)
    for strategy in names:
        controller = _controller(controller_dist, strategy)
        result = cosim.simulate(
            road, 3.0, fmu_slaves.FmuDamper(damper_image), controller
        )
        _check_bounded(result.table, 3.0)
        assert np.all(np.isfinite(result.table["force_demand"])), strategy
        assert math.isfinite(result.evaluate(1.0)["rms_driver_acc"]), strategy


@pytest.mark.parametrize(
    ("strategy", "current"), [("passive_soft", 0.0), ("passive_constant", 1.25)]
)
def test_passive_strategies_match_the_masters_constant_current(
    strategy, current, controller_dist, damper_image
):
    # The passive strategies of the controller FMU command a constant current: the loop
    # through the controller must reproduce the master's own constant-current run exactly.
    road = _road(1.0, 3.0, 1000.0, seed=6)
    controller = _controller(controller_dist, strategy, i_passive=current)
    via_fmu = cosim.simulate(road, 3.0, fmu_slaves.FmuDamper(damper_image), controller)
    direct = _run(damper_image, road, 3.0, current=current)
    np.testing.assert_array_equal(via_fmu.table["current"], current)
    for column in ("z_b", "z_s", "z_c", "force", "driver_acceleration"):
        np.testing.assert_array_equal(
            via_fmu.table[column], direct.table[column], column
        )


def test_more_current_less_stroke(damper_image):
    road = _road(2.0, 6.0, 1000.0, seed=8)
    strokes = [
        _run(damper_image, road, 6.0, current=i).evaluate(1.0)["rms_stroke"]
        for i in (0.0, 1.0, 2.0, 3.0)
    ]
    assert all(b < a for a, b in itertools.pairwise(strokes)), strokes


def test_plant_follows_seat_model_with_the_recorded_force(damper_image):
    # With a ZOH of the force the held force is the recorded one: replaying SeatModel with
    # it reproduces the states, and Eq. (1) the recorded accelerations.
    duration, h = 1.0, 1e-3
    road = _road(1.0, duration, 1000.0, seed=1)
    t = _run(damper_image, road, duration, 2.0, force_hold="zoh").table
    z0 = road.at(np.arange(round(duration / h) + 1) * h)
    model = SeatModel(SeatParams(), h)
    a, b = continuous_matrices(SeatParams())
    for k in range(t["time"].size):
        x = model.get_state().x
        assert (t["z_b"][k], t["z_s"][k], t["z_c"][k]) == pytest.approx(
            x[:3], abs=1e-12
        )
        assert t["stroke"][k] == pytest.approx(x[1] - x[2], abs=1e-12)
        assert t["driver_acceleration"][k] == pytest.approx(a[3] @ x, abs=1e-9)
        f = t["force"][k]
        assert t["seat_acceleration"][k] == pytest.approx(
            a[4] @ x + b[4, 2] * f, abs=1e-9
        )
        slope = (z0[k + 1] - z0[k]) / h
        cab = a[5] @ x + b[5] @ [z0[k], slope, f]
        assert t["cab_acceleration"][k] == pytest.approx(cab, abs=1e-9)
        model.step(f, z0[k], z0[k + 1])


def test_missing_and_broken_fmus_are_reported(tmp_path, damper_fmu_path):
    with pytest.raises(fmu_slaves.MissingFmuError, match="MRDamper.fmu not found"):
        fmu_slaves.find_fmus(tmp_path)
    (tmp_path / interface.DAMPER_FILE).write_bytes(damper_fmu_path.read_bytes())
    damper, controller = fmu_slaves.find_fmus(tmp_path)
    assert controller is None and damper.name == interface.DAMPER_FILE
    broken = tmp_path / "broken.fmu"
    broken.write_text("not a zip")
    with pytest.raises(fmu_slaves.FmuLoadError, match="cannot read FMU .*broken.fmu"):
        fmu_slaves.load_fmu(broken)
    no_binary = tmp_path / "nobinary.fmu"
    with (
        zipfile.ZipFile(damper_fmu_path) as src,
        zipfile.ZipFile(no_binary, "w") as dst,
    ):
        for item in src.infolist():
            if not item.filename.startswith("binaries/"):
                dst.writestr(item, src.read(item))
    with pytest.raises(fmu_slaves.FmuLoadError, match="no binary for this platform"):
        fmu_slaves.load_fmu(no_binary)


def test_bad_damper_parameters_name_the_variable(damper_image):
    road = _road(1.0, 1.0, 1000.0, seed=0)
    with pytest.raises(fmu_slaves.FmuLoadError, match="no variable 'bogus'"):
        fmu_slaves.FmuDamper(damper_image, {"bogus": 1.0})
    with pytest.raises(fmu_slaves.FmuLoadError, match="tau = -1.0 failed.*minimum"):
        fmu_slaves.FmuDamper(damper_image, {"tau": -1.0})
    with pytest.raises(fmu_slaves.FmuLoadError, match="ExitInitializationMode.*alpha"):
        cosim.simulate(road, 1.0, fmu_slaves.FmuDamper(damper_image, {"I_max": 5.0}))


def test_error_mid_run_names_step_and_time(damper_image):
    # 20 ms is far beyond the stable step of the trapezoidal force hold at 3 A: the loop
    # oscillates until the damper's error control gives up.
    h = 0.02
    road = _road(2.0, 4.0, 1000.0, seed=3)
    with pytest.raises(fmu_slaves.CosimError) as caught:
        _run(damper_image, road, 4.0, current=3.0, step=h)
    e = caught.value
    assert 0 < e.step < round(4.0 / h)
    assert e.time == pytest.approx(e.step * h)
    assert f"communication step {e.step} (t = " in str(e)
    assert "MRDamper.fmu" in str(e)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"duration": 1.0005}, "whole number of steps"),
        ({"force_hold": "foh"}, "force_hold"),
        ({"current": -0.5}, "must be finite and >= 0"),
        ({"current": [1.0, 2.0]}, "one value per step"),
        ({"step": 0.0}, "step must be > 0"),
    ],
)
def test_bad_run_arguments(damper_image, kwargs, message):
    road = _road(1.0, 2.0, 1000.0, seed=0)
    args = {"duration": 1.0, "current": 1.0} | kwargs
    with pytest.raises(ValueError, match=message):
        cosim.simulate(
            road, args.pop("duration"), fmu_slaves.FmuDamper(damper_image), **args
        )


def test_road_outside_its_span_is_refused(damper_image):
    road = _road(1.0, 1.0, 1000.0, seed=0)
    with pytest.raises(ValueError, match="leave the road's span"):
        _run(damper_image, road, 2.0, current=0.0)


def test_sensor_noise_has_the_datasheet_figures_and_is_seeded():
    h, n = 1e-3, 200_000
    a = sensors.SensorNoise.draw(3, n, h)
    b = sensors.SensorNoise.draw(3, n, h)
    np.testing.assert_array_equal(a.seat_acceleration, b.seat_acceleration)
    assert not np.array_equal(
        a.seat_acceleration, sensors.SensorNoise.draw(4, n, h).seat_acceleration
    )
    sigma = sensors.ACCEL_NOISE_DENSITY * math.sqrt(0.5 / h)
    for accel in (a.seat_acceleration, a.cab_acceleration):
        assert abs(abs(np.mean(accel)) / sensors.ACCEL_BIAS - 1.0) < 0.01
        assert np.std(accel) == pytest.approx(sigma, rel=0.01)
    assert np.std(a.stroke) == pytest.approx(sensors.STROKE_NOISE, rel=0.01)
    assert abs(np.mean(a.stroke)) < 1e-7


def test_noise_reaches_the_controller_only(controller_dist, damper_image):
    # The passive strategy ignores its measurements: noise leaves its run unchanged (the
    # plant and the recorded table are exact); the ADRC (its Kalman filter takes the seat
    # acceleration) acts on them: its run changes.
    road = _road(1.0, 2.0, 1000.0, seed=2)
    noise = sensors.SensorNoise.draw(0, 2000, 1e-3)
    for strategy, same in (("passive_constant", True), ("adrc_exact", False)):
        runs = [
            cosim.simulate(
                road,
                2.0,
                fmu_slaves.FmuDamper(damper_image),
                _controller(controller_dist, strategy),
                noise=n,
            ).table["driver_acceleration"]
            for n in (None, noise)
        ]
        assert np.array_equal(runs[0], runs[1]) == same, strategy
