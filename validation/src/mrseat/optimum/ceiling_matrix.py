"""``python -m mrseat.optimum.ceiling_matrix --dist dist --optimum DIR --out DIR [--quick]
[--full] [--roads ROAD...] [--jobs N]``: the causal ceiling (`ceiling.solve_causal`) on the
optimum's roads (``--roads``: those of them) at its first seed, beside the full optimum and the
best constant current on the same span.

Every road: the preview ``P`` = 0, 50, 100 and 200 ms at the horizon ``H`` = 0.3 s; the horizon
0.6 and 1 s at ``P`` = 0 on the 1 m/s random road (``--full``: on every road). The road is the
optimum run's road (read from its ``summary.json``: a shock road's bump sits where the
optimum's dropped time put it), over the optimum's span (`SPAN` s), its metric over
``[DROP, SPAN]`` s, as the optimum's; the full
optimum on that span is its currents (``DIR/<road>_s<seed>/currents.csv``) replayed through
`MRDamper.fmu`, the best constant current is searched on it again. The longest runs (the longest
horizon) go first, so that the workers end together.

Checked like the optimum: each run's currents replayed through `MRDamper.fmu` give the exact
replay's cost within 1 %, and no ceiling is below the full optimum of its span (a causal law
cannot beat full knowledge of the road). Writes ``DIR/ceiling.json`` (every run with its figures,
and per road the gap share best constant → full optimum of every run); exits non-zero when a
check fails.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from mrseat import bouc_wen_ref, metrics, progress, scenarios
from mrseat.seat_model import SeatParams

from . import baselines, ceiling
from .__main__ import road_scenario
from .jit import scratch as jit_scratch
from .matrix import DROP, ROADS
from .matrix import DURATION as SPAN
from .model import MM, ROAD_STEP

PREVIEWS = (0.0, 0.05, 0.1, 0.2)  # s
HORIZON = 0.3  # s, of the preview study
HORIZONS = (0.6, 1.0)  # s, the horizon study (at P = 0)
HORIZON_ROAD = "v1_random"
# CI: the optimum's 0.5 s span, metric over [0.2, 0.5] s, the horizon 0.1 s, not compiled.
QUICK = {"span": 0.5, "drop": 0.2, "horizon": 0.1, "horizons": (0.2,), "jit": False}
REPLAY_TOLERANCE = 0.01


@dataclass(frozen=True)
class Run:
    road: str
    seed: int
    preview: float
    horizon: float

    @property
    def name(self) -> str:
        return f"{self.road}_s{self.seed}_P{1e3 * self.preview:g}ms_H{self.horizon:g}s"


def plan(
    seed: int,
    full: bool,
    horizon: float = HORIZON,
    horizons=HORIZONS,
    roads: Sequence[str] = ROADS,
) -> list[Run]:
    out = [Run(r, seed, p, horizon) for r in roads for p in PREVIEWS]
    out += [
        Run(r, seed, 0.0, h)
        for r in roads
        if full or r == HORIZON_ROAD
        for h in horizons
    ]
    return out


# A run's seconds by its horizon in the main job's ceiling (fresh clone, 2-core machine, two
# workers): the IPOPT audits, hundreds of L-BFGS iterations each, grow fastest with the horizon.
MEASURED_S = ((0.3, 25.0), (0.6, 158.0), (1.0, 207.0))


def expected_work(run: Run) -> float:
    """A run's cost relative to the others, for the time left: `MEASURED_S` interpolated in
    the horizon (held beyond its ends)."""
    h, seconds = zip(*MEASURED_S, strict=True)
    return float(np.interp(run.horizon, h, seconds))


def road_of(road: str, seed: int, optimum: Path, span: float) -> scenarios.Scenario:
    """The road of the optimum's run ``<road>_s<seed>`` in ``optimum``, as its summary gives it
    (its duration and dropped time place a shock road's bump), of which the ceiling uses the
    first ``span`` s."""
    r = json.loads((optimum / f"{road}_s{seed}" / "summary.json").read_text())["road"]
    if span > r["duration"]:
        raise ValueError(
            f"the ceiling's span {span:g} s is longer than the optimum's road {road} "
            f"({r['duration']:g} s)"
        )
    return road_scenario(
        r["speed"], r["seed"], r["class"], r["shock"], r["duration"], r["drop_first"]
    )


def _rms_after(signal: np.ndarray, drop: float) -> float:
    return metrics.rms(signal[round(drop / ROAD_STEP) :])


def replayed(
    road,
    span: float,
    drop: float,
    horizon: float,
    preview: float,
    dist: Path,
    jit: bool,
    seat: SeatParams | None = None,
    log=lambda _: None,
) -> tuple[ceiling.CausalResult, float, float]:
    """The ceiling on ``road`` (`interface.RoadSamples`) over ``[0, span]`` s on ``seat``
    (Table 3's plant unless given): its result and the rms driver acceleration over
    ``[drop, span]`` of its currents' exact and `MRDamper.fmu` replays."""
    seat = SeatParams() if seat is None else seat
    n = round(span / ROAD_STEP)
    road_mm = MM * road.at(np.arange(n + 1) * ROAD_STEP)
    result = ceiling.solve_causal(
        seat,
        bouc_wen_ref.DamperParams(),
        road_mm,
        horizon,
        preview,
        guess_current=2.7,
        jit=jit,
        log=log,
    )
    m = round(result.hold / ROAD_STEP)
    fmu = baselines.fmu_metrics(
        road, span, dist, drop, np.repeat(result.currents, m).tolist(), seat
    )
    return result, _rms_after(result.acc_exact, drop), float(fmu["rms_driver_acc"])


def solve(
    run: Run, dist: Path, optimum: Path, span: float, drop: float, jit: bool
) -> dict:
    """One ceiling run: its currents' exact and FMU replays over ``[drop, span]``."""
    start = time.perf_counter()
    road = road_of(run.road, run.seed, optimum, span).samples()
    result, exact, fmu = replayed(road, span, drop, run.horizon, run.preview, dist, jit)
    return asdict(run) | {
        "name": run.name,
        "exact_replay": exact,
        "fmu_replay": fmu,
        "solves": result.solves,
        "iterations": result.iterations,
        "unconverged": result.unconverged,
        "audit": result.audit,
        "wall_s": result.wall_s,
        "task_s": time.perf_counter() - start,  # with the road and the FMU replay
    }


def references(
    road: str, seed: int, optimum: Path, dist: Path, span: float, drop: float
):
    """The full optimum's and the best constant current's rms driver acceleration over
    ``[drop, span]`` of this road."""
    s = road_of(road, seed, optimum, span).samples()
    data = np.loadtxt(
        optimum / f"{road}_s{seed}" / "currents.csv", delimiter=",", skiprows=1
    )
    hold = data[1, 0] - data[0, 0]
    m = round(hold / ROAD_STEP)
    kept = data[: round(span / hold), 1]
    opt = baselines.fmu_metrics(s, span, dist, drop, np.repeat(kept, m).tolist())
    _, i_best, best = baselines.best_constant(s, span, dist, drop, "rms_driver_acc")
    return float(opt["rms_driver_acc"]), i_best, float(best["rms_driver_acc"])


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="python -m mrseat.optimum.ceiling_matrix", description=__doc__
    )
    p.add_argument("--dist", type=Path, default=Path("dist"))
    p.add_argument(
        "--optimum", type=Path, required=True, help="the optimum matrix's DIR"
    )
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--quick", action="store_true")
    p.add_argument(
        "--full", action="store_true", help="the horizon study on every road"
    )
    p.add_argument("--roads", nargs="+", choices=ROADS, default=ROADS)
    p.add_argument("--jobs", type=int, default=2)
    a = p.parse_args(argv)
    a.roads = list(dict.fromkeys(a.roads))
    start = time.perf_counter()
    if a.quick:
        span, drop, jit = QUICK["span"], QUICK["drop"], QUICK["jit"]
        runs = plan(a.seed, a.full, QUICK["horizon"], QUICK["horizons"], a.roads)
    else:
        span, drop, jit = SPAN, DROP, True
        runs = plan(a.seed, a.full, roads=a.roads)
    a.out.mkdir(parents=True, exist_ok=True)
    records = {}
    longest_first = sorted(runs, key=lambda r: -r.horizon)
    with (
        jit_scratch(),
        ProcessPoolExecutor(a.jobs) as pool,
        progress.Bar(
            "ceiling",
            len(runs),
            "runs",
            [expected_work(r) for r in longest_first],
            workers=min(a.jobs, len(runs)),
        ) as bar,
    ):
        futures = {
            pool.submit(solve, r, a.dist, a.optimum, span, drop, jit): r
            for r in longest_first
        }
        refs = {
            road: pool.submit(references, road, a.seed, a.optimum, a.dist, span, drop)
            for road in a.roads
        }
        for future in as_completed(futures):
            r = future.result()
            records[r["name"]] = r
            bar.update(work=expected_work(futures[future]), busy=r["task_s"])
            bar.write(
                f"ceiling {r['name']}: {r['fmu_replay']:.4f} m/s2 ({r['wall_s']:.0f} s)"
            )
        references_ = {road: f.result() for road, f in refs.items()}
    failures = []
    roads = {}
    for road, (opt, i_best, best) in references_.items():
        rows = [records[r.name] for r in runs if r.road == road]
        for row in rows:
            row["gap_share"] = (best - row["fmu_replay"]) / (best - opt)
            if abs(row["fmu_replay"] / row["exact_replay"] - 1.0) > REPLAY_TOLERANCE:
                failures.append(f"{row['name']}: the FMU replay misses the exact one")
            if row["fmu_replay"] < opt:
                failures.append(
                    f"{row['name']}: {row['fmu_replay']:.6g} below the full optimum "
                    f"{opt:.6g} of its span"
                )
        roads[road] = {
            "optimum": opt,
            "best_constant": best,
            "best_current": i_best,
            "runs": sorted(rows, key=lambda x: (x["horizon"], x["preview"])),
        }
    summary = {
        "seed": a.seed,
        "span_s": span,
        "drop_s": drop,
        "quick": a.quick,
        "roads": roads,
        "wall_s": time.perf_counter() - start,
        "failures": failures,
    }
    (a.out / "ceiling.json").write_text(json.dumps(summary, indent=1) + "\n")
    for road, r in roads.items():
        shares = ", ".join(
            f"P {1e3 * x['preview']:g} ms H {x['horizon']:g} s: {x['gap_share']:.2f}"
            for x in r["runs"]
        )
        print(f"{road}: {shares}")
    for f in failures:
        print(f"ceiling: {f}", file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
