"""The judges of the optimum, all through the FMUs: a current schedule replayed through
`MRDamper.fmu` and the best constant current (sweep, then a bounded scalar refinement) on the fmpy
master (`mrseat.cosim`), the controllers of `SeatController.fmu` (every strategy in every sensing
mode) on the native master (`mrseat.native`, the engine of the sweeps, so that a law's figure here
is the one of the sweep on the same road)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

import numpy as np
from scipy import optimize

from mrseat import catalogue, cosim, fmu_slaves, interface, native, scenarios
from mrseat.seat_model import SeatParams

REFINE_XATOL = 0.005  # A, tolerance of the best constant current's refinement


def fmu_metrics(
    road: interface.RoadSamples,
    duration: float,
    dist: Path,
    drop_first: float,
    current: float | Sequence[float],
    seat_params: SeatParams | None = None,
) -> dict[str, object]:
    """`cosim.run_metrics` of a constant current or one current per communication step
    (on Table 3's plant unless ``seat_params``)."""
    image = fmu_slaves.load_fmu(dist / interface.DAMPER_FILE)
    result = cosim.simulate(
        road,
        duration,
        fmu_slaves.FmuDamper(image),
        current=current,
        seat_params=seat_params,
    )
    return result.evaluate(drop_first)


def controllers(
    scenario: scenarios.Scenario,
    dist: Path,
    strategies: Sequence[str] | None = None,
) -> dict[str, dict[str, dict[str, object]]]:
    """Every strategy (or those named) at the FMU's defaults in every sensing mode
    (`catalogue.sensing_modes`) on ``scenario``'s road, metrics after its ``drop_first``:
    ``{mode: {strategy: metrics}}``."""
    damper, controller = fmu_slaves.find_fmus(dist)
    cat = catalogue.read_catalogue(controller)
    modes = catalogue.sensing_modes(cat)
    chosen = [s for s in cat.strategies if strategies is None or s.name in strategies]
    runs = [
        replace(
            scenario,
            name=f"{scenario.name}_{mode.tag}_{s.name}",
            strategy=s.name,
            current=None,
            controller=dict(mode.controller),
            sensor_noise=mode.sensor_noise,
        )
        for mode in modes
        for s in chosen
    ]
    results = iter(
        native.run_chunk(
            runs,
            damper,
            controller,
            controller_values=lambda s: cat.start_values(s.strategy, s.controller),
            threads=0,
        )
    )
    out: dict[str, dict[str, dict[str, object]]] = {}
    for mode in modes:
        out[mode.tag] = {}
        for s in chosen:
            r = next(results)
            if r.status != "ok":
                raise native.NativeError(f"{r.scenario.name}: {r.error}")
            out[mode.tag][s.name] = cosim.run_metrics(
                r.table, scenario.step, scenario.drop_first, True
            )
    return out


def best_constant(
    road: interface.RoadSamples,
    duration: float,
    dist: Path,
    drop_first: float,
    key: str,
    currents: Sequence[float] = scenarios.PASSIVE_CURRENTS,
    seat_params: SeatParams | None = None,
) -> tuple[list[dict[str, float]], float, dict[str, object]]:
    """The sweep ``[{current, key}]``, the best current (refined between the sweep's
    neighbours of the best grid point) and its metrics."""
    cache: dict[float, dict[str, object]] = {}

    def cost(i: float) -> float:
        if i not in cache:
            cache[i] = fmu_metrics(
                road, duration, dist, drop_first, float(i), seat_params
            )
        return float(cache[i][key])

    sweep = [{"current": float(i), key: cost(float(i))} for i in currents]
    grid = np.array([s["current"] for s in sweep])
    k = int(np.argmin([s[key] for s in sweep]))
    lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, grid.size - 1)]
    refined = optimize.minimize_scalar(
        cost, bounds=(lo, hi), method="bounded", options={"xatol": REFINE_XATOL}
    )
    if not refined.success:
        raise RuntimeError(f"best constant current: {refined.message}")
    best = min([grid[k], float(refined.x)], key=cost)
    return sweep, float(best), cache[best]
