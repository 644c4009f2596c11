"""The sensing modes on the native master: a cab accelerometer tells the filters more, so with it
neither sh_add (the observation layer's estimates) nor mpc (its own filter too) does worse than
without it, on a random and a shock road of a seed the presets were not tuned on. (A road step at
the start once made the cab signal cost the MPC up to half its gain: docs/deviations.md.)"""

from dataclasses import replace

import pytest
from mrseat import catalogue, cosim, interface, native
from mrseat.optimum.__main__ import road_scenario

MODES = ("realistic", "realistic_cab_accelerometer")
# A law's rms driver acceleration with the cab accelerometer / without it, at most.
ALLOWED = 1.01
SEED = 7  # the presets are tuned on seeds 0-2, held out on 100-101


def rms_by_mode(dist, strategy: str, shock: bool) -> dict[str, float]:
    controller = dist / interface.CONTROLLER_FILE
    cat = catalogue.read_catalogue(controller)
    modes = {m.tag: m for m in catalogue.sensing_modes(cat)}
    base = road_scenario(1.0, SEED, "D", shock, 11.0, 3.0)
    runs = [
        replace(
            base,
            name=f"{strategy}_{tag}",
            strategy=strategy,
            current=None,
            controller=dict(modes[tag].controller),
            sensor_noise=modes[tag].sensor_noise,
        )
        for tag in MODES
    ]
    results = native.run_chunk(
        runs,
        dist / interface.DAMPER_FILE,
        controller,
        controller_values=lambda s: cat.start_values(s.strategy, s.controller),
        threads=0,
    )
    out = {}
    for tag, r in zip(MODES, results, strict=True):
        assert r.status == "ok", r.error
        m = cosim.run_metrics(r.table, base.step, base.drop_first, True)
        out[tag] = float(m["rms_driver_acc"])
    return out


@pytest.mark.parametrize("shock", [False, True])
@pytest.mark.parametrize("strategy", ["sh_add", "mpc"])
def test_the_cab_accelerometer_costs_nothing(controller_dist, strategy, shock):
    rms = rms_by_mode(controller_dist, strategy, shock)
    print(strategy, shock, rms)
    assert rms[MODES[1]] <= ALLOWED * rms[MODES[0]], rms
