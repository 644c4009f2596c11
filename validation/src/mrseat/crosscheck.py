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

Some closed loops amplify any difference that small until the runs part: the exact inverse with
realistic sensors and noise works where the force barely depends on the current (near the top
of its range, dI/dF reaches ~20 A/N), and a difference of 1e-12 N in the demand becomes 1e-8 A,
then a full swing of the current seconds later. No comparison of two implementations can demand agreement there, and the
native master does not agree with itself either. So each scenario is also run by the native
master as two *twins*, the plant's seat spring k_s changed by ±`TWIN` (1e-13, below the
masters' agreement per step). The *horizon* of a scenario is the first sample at which a twin
departs from it by more than `TOLERANCE`/10 in any column (none for most: the loop forgets
such differences). Before the horizon every column must agree within `TOLERANCE`, as for
every other scenario over the whole run; from it on the loop decides nothing sample by sample,
and the rms of every column over the run must agree within `RMS_TOLERANCE` instead (measured
on that run at 10 s: 1e-3 for the current, 9e-5 for the driver acceleration). An interface fault
shows before the horizon or moves the rms by more.

    python -m mrseat.crosscheck --dist dist --out validation/out/crosscheck [--quick]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from mrseat import catalogue, fmu_slaves, interface, native, progress, sweep
from mrseat.scenarios import Scenario

TOLERANCE = 1e-5
TWIN = 1e-13  # relative change of the plant's k_s in a sensitivity twin
RMS_TOLERANCE = 1e-2  # relative, on a column's rms over a run past its horizon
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


def deviations(
    a: dict[str, np.ndarray], b: dict[str, np.ndarray], upto: int | None = None
) -> dict[str, float]:
    """Per column, ``max |a − b| / max |b|`` over the samples before ``upto`` (all if None;
    the scale always from the whole of ``b``); 0 where both are NaN throughout, NaN where only
    one is."""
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
        ok = ~nan_y
        if upto is not None:
            ok[upto:] = False
        diff = float(np.max(np.abs(x[ok] - y[ok]), initial=0.0))
        out[c] = diff / scale if scale > 0 else diff
    return out


def rms_deviations(
    a: dict[str, np.ndarray], b: dict[str, np.ndarray]
) -> dict[str, float]:
    """Per column, ``|rms a − rms b| / rms b`` over the run (NaN samples left out)."""
    out = {}
    for c in interface.COLUMNS:
        ra, rb = (float(np.sqrt(np.nanmean(np.square(t[c])))) for t in (a, b))
        out[c] = abs(ra - rb) / rb if rb > 0 else abs(ra - rb)
    return out


def twins(s: Scenario) -> list[Scenario]:
    """The scenario with the plant's seat spring changed by ±`TWIN` (module docstring)."""
    k_s = s.seat_params.k_s
    return [
        dataclasses.replace(
            s,
            name=f"{s.name}.twin{sign:+d}",
            seat={**s.seat, "k_s": k_s * (1 + sign * TWIN)},
        )
        for sign in (1, -1)
    ]


def horizon(
    base: dict[str, np.ndarray], twin_tables: Sequence[dict[str, np.ndarray]]
) -> int | None:
    """The first sample at which a twin departs from ``base`` by more than `TOLERANCE`/10 of a
    column's largest magnitude, in any column; None if none does."""
    first = None
    for t in twin_tables:
        for c in interface.COLUMNS:
            x, y = np.asarray(t[c]), np.asarray(base[c])
            scale = float(np.nanmax(np.abs(y), initial=0.0)) or 1.0
            apart = np.flatnonzero(
                ~(np.abs(x - y) <= TOLERANCE / 10 * scale)
                & ~(np.isnan(x) & np.isnan(y))
            )
            if apart.size and (first is None or apart[0] < first):
                first = int(apart[0])
    return first


def judge(native_table, fmpy_table, twin_tables, step: float) -> dict[str, object]:
    """The comparison of one scenario (module docstring): its deviations over the run, its
    horizon, the deviations it is judged by and the columns that fail."""
    k = horizon(native_table, twin_tables)
    checked = deviations(native_table, fmpy_table, upto=k)
    failures = [c for c, d in checked.items() if not d <= TOLERANCE]  # NaN fails
    out: dict[str, object] = {
        "deviation": deviations(native_table, fmpy_table),
        "horizon_s": None if k is None else k * step,
        "checked": checked,
    }
    if k is not None:
        rms = rms_deviations(native_table, fmpy_table)
        out["rms_deviation"] = rms
        failures += [f"{c} (rms)" for c, d in rms.items() if not d <= RMS_TOLERANCE]
    out["failures"] = failures
    return out


def run(scenarios: Sequence[Scenario], dist: str | Path) -> dict[str, object]:
    """Both masters on ``scenarios`` (the native one with each scenario's twins too); the
    verdict per scenario and the largest checked deviation per column."""
    damper, controller = fmu_slaves.find_fmus(dist)
    cat = catalogue.read_catalogue(controller)
    start = time.perf_counter()
    runs = native.run_chunk(
        [x for s in scenarios for x in (s, *twins(s))],
        damper,
        controller,
        controller_values=lambda s: cat.start_values(s.strategy, s.controller),
        threads=0,
    )
    native_s = time.perf_counter() - start
    for r in runs:
        if r.status != "ok":
            raise native.NativeError(
                f"the native master failed on {r.scenario.name}: {r.error}"
            )
    per_run, fmpy_s = {}, 0.0
    with progress.Bar("cross-check (fmpy master)", len(scenarios), "runs") as bar:
        for j, s in enumerate(scenarios):
            base, *twin_runs = runs[3 * j : 3 * j + 3]
            t = time.perf_counter()
            ref = sweep.simulate_scenario(s, damper, controller)
            fmpy_s += time.perf_counter() - t
            per_run[s.name] = judge(
                base.table, ref.table, [r.table for r in twin_runs], s.step
            )
            bar.update()
    worst = {
        c: max(d["checked"][c] for d in per_run.values()) for c in interface.COLUMNS
    }
    return {
        "tolerance": TOLERANCE,
        "twin": TWIN,
        "rms_tolerance": RMS_TOLERANCE,
        "scenarios": [s.name for s in scenarios],
        "duration_s": scenarios[0].duration,
        "largest_deviation": worst,
        "per_scenario": per_run,
        "failures": {n: d["failures"] for n, d in per_run.items() if d["failures"]},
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
    for c, d in result["largest_deviation"].items():
        print(f"  {c:22s} largest deviation {d:.2e}")
    for n, d in result["per_scenario"].items():
        if d["horizon_s"] is not None:
            rms = max(d["rms_deviation"].values())
            print(
                f"  {n}: twins part at {d['horizon_s']:.3f} s; checked before it, "
                f"rms over the run within {rms:.1e}"
            )
    if result["failures"]:
        for n, f in result["failures"].items():
            print(f"cross-check FAILED: {n}: {', '.join(f)}", file=sys.stderr)
        return 1
    print(f"cross-check: {len(scenarios)} scenarios agree within {TOLERANCE:g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
