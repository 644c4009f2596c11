"""The sensing modes on the native master: a cab accelerometer tells the filters more, so with it
neither sh_add (the observation layer's estimates) nor mpc (its own filter too) does worse than
without it, on a random and a shock road of a seed the presets were not tuned on. (A road step at
the start once made the cab signal cost the MPC up to half its gain: docs/deviations.md.)"""

import json
import zipfile

import pytest
from mrseat import catalogue, sensors
from mrseat.optimum import baselines
from mrseat.optimum.__main__ import road_scenario

MODES = ("realistic", "realistic_cab_accelerometer")
# A law's rms driver acceleration with the cab accelerometer / without it, at most.
ALLOWED = 1.01
SEED = 7  # the presets are tuned on seeds 0-2, held out on 100-101


@pytest.mark.parametrize("shock", [False, True])
@pytest.mark.parametrize("strategy", ["sh_add", "mpc"])
def test_the_cab_accelerometer_costs_nothing(controller_dist, strategy, shock):
    road = road_scenario(1.0, SEED, "D", shock, 11.0, 3.0)
    by_mode = baselines.controllers(road, controller_dist, strategies=(strategy,))
    rms = {m: float(by_mode[m][strategy]["rms_driver_acc"]) for m in MODES}
    print(strategy, shock, rms)
    assert rms[MODES[1]] <= ALLOWED * rms[MODES[0]], rms


def test_the_trainer_is_told_a_noisy_scenarios_variances_and_each_policy_records_its_own(
    controller_dist,
):
    """`validation/run` gives mpc_anfis's realistic policies' trainer (`--r-a`, `--r-stroke`) the
    variances a noisy scenario tells the controller; the packed FMU has a policy per sensor
    configuration, each recording the variances its filter was told (the FMU warns when an
    instance's differ)."""
    fmu = controller_dist / "SeatController.fmu"
    cat = catalogue.read_catalogue(fmu)
    args = sensors.trainer_args()
    given = {args[0]: float(args[1]), args[2]: float(args[3])}
    told = catalogue.told(cat, True)
    assert given == {"--r-a": told["r_a"], "--r-stroke": told["r_stroke"]}
    with zipfile.ZipFile(fmu) as z:
        for mode in ("ideal", "realistic", "realistic_cab_accelerometer"):
            policy = json.loads(z.read(f"resources/mpc_anfis_{mode}.json"))
            recorded = policy["training"]["metrics"]
            assert set(recorded) >= {"r_a", "r_stroke"}, (mode, recorded)
            assert recorded["r_a"] >= 0 and recorded["r_stroke"] > 0, (mode, recorded)
