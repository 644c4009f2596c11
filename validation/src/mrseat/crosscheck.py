"""The importer cross-check: a fixed subset of scenarios run by both masters — the native one
(`mrseat.native`, the engine of every sweep) and the fmpy one (`mrseat.cosim`) — with every
column of the tables compared.

The subset: every strategy of the controller on one road with ideal sensors, every strategy with
realistic sensors and the master's sensor noise, the default strategy on a shock road at 2 m/s,
and a constant current with the zero-order force hold and a coil lag. The deviation of a column
is ``max |native − fmpy| / max |fmpy|`` over the run.

Tolerance `TOLERANCE` (relative to the column's largest magnitude), not 1e-9: both masters step
the same plant with its exact map, but two implementations of it (SciPy's matrix exponential
through `seat_model`, nalgebra's through `seat_cab`) that agree to about 1e-13 per step, and the
damper FMU integrates Eq. 4 with error control (`rtol` = `atol` = 1e-6): inputs that differ by
1e-13 can take another sequence of substeps, whose results differ at the order of that tolerance.
Measured over the subset at 10 s: up to 6e-7 of a column's peak for a constant current, 1.4e-6
for the MPC's current (its active sets follow). A switching law that switched at another step
would show as a deviation of order 1 and fail the check.

    python -m mrseat.crosscheck --dist dist --out validation/out/crosscheck [--quick]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from mrseat import catalogue, fmu_slaves, interface, native, progress, sweep
from mrseat.scenarios import Scenario

TOLERANCE = 1e-5
DURATION = {"full": 10.0, "quick": 2.0}  # s


def subset(cat: catalogue.Catalogue, duration: float) -> list[Scenario]:
    """The scenarios both masters run (module docstring)."""
    base = {"speed": 1.0, "seed": 0, "duration": duration, "drop_first": 0.0}
    strategies = [i.name for i in cat.strategies]
    default = cat.parameter(catalogue.STRATEGY).start
    default = next(i.name for i in cat.strategies if str(i.value) == str(default))
    told = catalogue.told(cat, True)
    out = [Scenario(name=f"x_{s}_ideal", strategy=s, **base) for s in strategies]
    out += [
        Scenario(
            name=f"x_{s}_realistic_noisy",
            strategy=s,
            controller={catalogue.SENSORS: "realistic", **told},
            sensor_noise=True,
            **base,
        )
        for s in strategies
    ]
    out.append(
        Scenario(
            name=f"x_{default}_shock_v2",
            strategy=default,
            **(base | {"speed": 2.0, "seed": 1}),
            shock=True,
        )
    )
    out.append(
        Scenario(
            name="x_constant_1.5A_zoh_lag",
            current=1.5,
            force_hold="zoh",
            damper={"tau": 0.01},
            **base,
        )
    )
    return out


def deviations(a: dict[str, np.ndarray], b: dict[str, np.ndarray]) -> dict[str, float]:
    """Per column, ``max |a − b| / max |b|`` (0 where both are NaN throughout, NaN where only
    one is)."""
    out = {}
    for c in interface.COLUMNS:
        x, y = np.asarray(a[c]), np.asarray(b[c])
        if x.shape != y.shape:
            raise ValueError(f"column {c}: {x.shape} rows against {y.shape}")
        nan_x, nan_y = np.isnan(x), np.isnan(y)
        if not np.array_equal(nan_x, nan_y):
            out[c] = float("nan")
            continue
        if nan_y.all():
            out[c] = 0.0
            continue
        scale = float(np.max(np.abs(y[~nan_y])))
        diff = float(np.max(np.abs(x[~nan_x] - y[~nan_y])))
        out[c] = diff / scale if scale > 0 else diff
    return out


def run(scenarios: Sequence[Scenario], dist: str | Path) -> dict[str, object]:
    """Both masters on ``scenarios``; the deviations per scenario and the largest per column."""
    damper, controller = fmu_slaves.find_fmus(dist)
    cat = catalogue.read_catalogue(controller)
    start = time.perf_counter()
    runs = native.run_chunk(
        scenarios,
        damper,
        controller,
        controller_values=lambda s: cat.start_values(s.strategy, s.controller),
        threads=0,
    )
    native_s = time.perf_counter() - start
    per_run, fmpy_s = {}, 0.0
    with progress.Bar("cross-check (fmpy master)", len(runs), "runs") as bar:
        for r in runs:
            if r.status != "ok":
                raise native.NativeError(f"the native master failed: {r.error}")
            t = time.perf_counter()
            ref = sweep.simulate_scenario(r.scenario, damper, controller)
            fmpy_s += time.perf_counter() - t
            per_run[r.scenario.name] = deviations(r.table, ref.table)
            bar.update()
    worst = {c: max(d[c] for d in per_run.values()) for c in interface.COLUMNS}
    return {
        "tolerance": TOLERANCE,
        "scenarios": [s.name for s in scenarios],
        "duration_s": scenarios[0].duration,
        "largest_deviation": worst,
        "per_scenario": per_run,
        "wall_s": {"native": native_s, "fmpy": fmpy_s},
    }


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m mrseat.crosscheck", description=__doc__)
    p.add_argument("--dist", default="dist")
    p.add_argument("--out", default="validation/out/crosscheck")
    p.add_argument("--quick", action="store_true", help="2 s runs instead of 10 s")
    a = p.parse_args(argv)
    _, controller = fmu_slaves.find_fmus(a.dist)
    cat = catalogue.read_catalogue(controller)
    scenarios = subset(cat, DURATION["quick" if a.quick else "full"])
    result = run(scenarios, a.dist)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "crosscheck.json").write_text(json.dumps(result, indent=1) + "\n")
    bad = {
        c: d
        for c, d in result["largest_deviation"].items()
        if not (d <= TOLERANCE)  # NaN counts as a failure
    }
    for c, d in result["largest_deviation"].items():
        print(f"  {c:22s} largest deviation {d:.2e}")
    if bad:
        print(
            f"cross-check FAILED: {', '.join(bad)} beyond {TOLERANCE:g} of the column",
            file=sys.stderr,
        )
        return 1
    print(f"cross-check: {len(scenarios)} scenarios agree within {TOLERANCE:g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
