"""The judges of the optimum, all through the FMUs on `mrseat.cosim`: a current schedule replayed
through `MRDamper.fmu`, the best constant current (sweep, then a bounded scalar refinement) and
the controllers of `SeatController.fmu` (skyhook and every other strategy)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
from scipy import optimize

from mrseat import catalogue, cosim, fmu_slaves, interface, scenarios

REFINE_XATOL = 0.005  # A, tolerance of the best constant current's refinement


def fmu_metrics(
    road: interface.RoadSamples,
    duration: float,
    dist: Path,
    drop_first: float,
    current: float | Sequence[float],
) -> dict[str, object]:
    """`cosim.run_metrics` of a constant current or one current per communication step."""
    image = fmu_slaves.load_fmu(dist / interface.DAMPER_FILE)
    result = cosim.simulate(
        road, duration, fmu_slaves.FmuDamper(image), current=current
    )
    return result.evaluate(drop_first)


def controller_metrics(
    road: interface.RoadSamples,
    duration: float,
    dist: Path,
    drop_first: float,
    strategy: int,
) -> dict[str, object]:
    """A `SeatController.fmu` strategy (its enumeration code) at the FMU's defaults."""
    damper = fmu_slaves.FmuDamper(fmu_slaves.load_fmu(dist / interface.DAMPER_FILE))
    controller = fmu_slaves.FmuController(
        fmu_slaves.load_fmu(dist / interface.CONTROLLER_FILE), {"strategy": strategy}
    )
    result = cosim.simulate(road, duration, damper, controller)
    return result.evaluate(drop_first)


def skyhook_metrics(
    road: interface.RoadSamples, duration: float, dist: Path, drop_first: float
) -> dict[str, object]:
    cat = catalogue.read_catalogue(dist / interface.CONTROLLER_FILE)
    strategy = cat.strategy("skyhook").value
    return controller_metrics(road, duration, dist, drop_first, strategy)


def best_constant(
    road: interface.RoadSamples,
    duration: float,
    dist: Path,
    drop_first: float,
    key: str,
    currents: Sequence[float] = scenarios.PASSIVE_CURRENTS,
) -> tuple[list[dict[str, float]], float, dict[str, object]]:
    """The sweep ``[{current, key}]``, the best current (refined between the sweep's
    neighbours of the best grid point) and its metrics."""
    cache: dict[float, dict[str, object]] = {}

    def cost(i: float) -> float:
        if i not in cache:
            cache[i] = fmu_metrics(road, duration, dist, drop_first, float(i))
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
