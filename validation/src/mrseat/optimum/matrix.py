"""``python -m mrseat.optimum.matrix --dist dist --out DIR [--quick] [--studies] [--jobs N]``: the
semi-active optimum (`python -m mrseat.optimum`) on the four Table 4 roads (1 and 2 m/s, random
and shock) at road seed 0, `DURATION` s each, one process per road. ``--studies`` adds a second
seed and, at the first, the W_k-weighted objective on every road and longer windows on the 2 m/s
shock road (the window edges must not matter), at `STUDY_DURATION` s.

Writes ``DIR/<run>/`` (each run's ``summary.json``, ``currents.csv`` and ``log.txt``; ``<run>``
is ``<road>_s<seed>``, with ``_wk`` or ``_long`` for the studies) and ``DIR/optimum.json``:
every run with its status (``ok`` or ``failed`` with the reason: the solver's message, the
run's exit code). Every run is attempted; the command exits non-zero when any failed.
``optimum.json`` lists every planned run from the start (status ``pending`` until it ends) and
is rewritten as each ends, so an interrupted matrix keeps what finished. ``--only NAME...`` runs
just those runs (e.g. the failed ones again) and replaces their entries in an existing
``DIR/optimum.json``, keeping the others.
"""

from __future__ import annotations

import argparse
import json
import signal
import subprocess
import sys
import time
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import asdict, dataclass, replace
from pathlib import Path

from mrseat import progress
from mrseat.scenarios import SPEEDS

from .windows import KEEP, WINDOW

SEEDS = (0,)
STUDY_SEEDS = (0, 1)
# s per road: the metric's 8 s after the first 3 s (the plant from rest settles in about 2 s)
# in three windows; the studies at the earlier 20 s (dropping 4 s).
DURATION, DROP = 11.0, 3.0
STUDY_DURATION, STUDY_DROP = 20.0, 4.0
LONG_ROAD = "v2_shock"  # the window study's road: the bump is where edges could matter


@dataclass(frozen=True)
class Size:
    args: tuple[str, ...]
    window: tuple[float, float]  # s optimised, s kept
    long_window: tuple[float, float]  # the window study's


FULL = Size(
    ("--duration", f"{DURATION:g}", "--drop", f"{DROP:g}"), (WINDOW, KEEP), (8.0, 6.0)
)
STUDIES = Size(
    ("--duration", f"{STUDY_DURATION:g}", "--drop", f"{STUDY_DROP:g}"),
    (WINDOW, KEEP),
    (8.0, 6.0),
)
# CI: a 0.5 s span in windows of 0.3 s (0.2 s kept), current held over 20 ms, one smoothing
# stage, the NLP not compiled (as tests/python/test_optimum.py).
QUICK = Size(
    ("--duration", "0.5", "--drop", "0", "--hold", "0.02", "--eps", "1", "--no-jit"),
    (0.3, 0.2),
    (0.5, 0.4),
)


@dataclass(frozen=True)
class Run:
    road: str  # v<speed>_<random|shock>
    speed: float
    shock: bool
    seed: int
    study: str = ""  # "" (nominal), "wk" (W_k objective) or "long" (longer windows)

    @property
    def name(self) -> str:
        return f"{self.road}_s{self.seed}" + (f"_{self.study}" if self.study else "")

    def args(self, size: Size) -> list[str]:
        window, keep = size.long_window if self.study == "long" else size.window
        objective = "wk" if self.study == "wk" else "rms"
        return [*size.args, "--window", f"{window:g}", "--keep", f"{keep:g}"] + [
            "--objective",
            objective,
        ]


def runs(seeds: Sequence[int] = SEEDS, studies: bool = False) -> list[Run]:
    """Every road at every seed, then (``studies``) the studies at the first seed."""
    nominal = [
        Run(f"v{v:g}_{'shock' if shock else 'random'}", v, shock, seed)
        for v in SPEEDS
        for shock in (False, True)
        for seed in seeds
    ]
    if not studies:
        return nominal
    first = [r for r in nominal if r.seed == seeds[0]]
    return (
        nominal
        + [replace(r, study="wk") for r in first]
        + [replace(r, study="long") for r in first if r.road == LONG_ROAD]
    )


ROADS = sorted({r.road for r in runs()})


def _solve(run: Run, dist: Path, out: Path, size: Size) -> dict:
    folder = out / run.name
    folder.mkdir(parents=True, exist_ok=True)
    cmd = [
        sys.executable,
        "-m",
        "mrseat.optimum",
        "--speed",
        f"{run.speed:g}",
        "--seed",
        str(run.seed),
        "--dist",
        str(dist.resolve()),
        "--out",
        str(folder.resolve()),
        *(["--shock"] if run.shock else []),
        *run.args(size),
    ]
    start = time.perf_counter()
    with open(folder / "log.txt", "w", encoding="utf-8") as log:
        code = subprocess.run(
            cmd, check=False, cwd=folder, stdout=log, stderr=subprocess.STDOUT
        ).returncode
    record = asdict(run) | {
        "name": run.name,
        "command": cmd[1:],
        "wall_s": time.perf_counter() - start,
    }
    if code < 0:  # the solver's log says nothing of who stopped it
        why = f"killed by {signal.Signals(-code).name}"
        return record | {"status": "failed", "error": f"exit {code}: {why}"}
    if code != 0:
        lines = (folder / "log.txt").read_text(encoding="utf-8").strip().splitlines()
        ours = [
            ln for ln in lines if ln.startswith("optimum: ")
        ]  # the CLI's own reasons
        reason = (ours or lines or ["no output"])[-1]
        return record | {"status": "failed", "error": f"exit {code}: {reason}"}
    return record | {"status": "ok", "summary": f"{run.name}/summary.json"}


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="python -m mrseat.optimum.matrix", description=__doc__
    )
    p.add_argument("--dist", type=Path, default=Path("dist"))
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--seeds", type=int, nargs="+", help="default: 0 (--studies: 0 1)")
    p.add_argument(
        "--studies",
        action="store_true",
        help=f"{STUDY_DURATION:g} s roads, a second seed, W_k and long windows",
    )
    p.add_argument("--roads", nargs="+", choices=ROADS, default=ROADS)
    p.add_argument("--quick", action="store_true", help="CI size (0.5 s per road)")
    p.add_argument("--jobs", type=int, default=2, help="runs at once")
    p.add_argument("--only", nargs="+", metavar="NAME", help="run just these, update")
    a = p.parse_args(argv)
    if a.jobs < 1:
        p.error("--jobs must be >= 1")
    size = QUICK if a.quick else STUDIES if a.studies else FULL
    seeds = a.seeds or (STUDY_SEEDS if a.studies else SEEDS)
    todo = [r for r in runs(seeds, a.studies) if r.road in a.roads]
    index = a.out / "optimum.json"
    kept: list[dict] = []
    if a.only:
        unknown = sorted(set(a.only) - {r.name for r in todo})
        if unknown:
            p.error(f"--only: no run {', '.join(unknown)} in this matrix")
        if not index.is_file():
            p.error(f"--only updates {index}, which is missing")
        old = json.loads(index.read_text())
        for key in ("quick", "studies"):
            if old.get(key, False) != getattr(a, key):
                p.error(
                    f"--only: {index} has {key} = {old.get(key)}, this run the other"
                )
        todo = [r for r in todo if r.name in a.only]
        kept = [r for r in old["runs"] if r["name"] not in a.only]
    a.out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    order = {r.name: k for k, r in enumerate(runs(seeds, a.studies))}
    # Every planned run is in the index from the start ("pending" until it ends), and the index
    # is rewritten as each run ends: an interrupted matrix keeps what finished and names the rest.
    records = {r["name"]: r for r in kept}
    records |= {r.name: asdict(r) | {"name": r.name, "status": "pending"} for r in todo}

    def write_index() -> None:
        record = {
            "quick": a.quick,
            "studies": a.studies,
            "jobs": a.jobs,
            "wall_s": time.perf_counter() - start,  # of this invocation
            # Kept runs this matrix does not plan (other --seeds) go last.
            "runs": sorted(
                records.values(), key=lambda r: order.get(r["name"], len(order))
            ),
        }
        if a.only:
            record["reran"] = sorted(a.only)
        index.write_text(json.dumps(record, indent=1) + "\n")

    write_index()
    with (
        ThreadPoolExecutor(a.jobs) as pool,
        progress.Bar(
            "optimum", len(todo), "runs", workers=max(1, min(a.jobs, len(todo)))
        ) as bar,
    ):
        futures = [pool.submit(_solve, r, a.dist, a.out, size) for r in todo]
        for future in as_completed(futures):
            r = future.result()
            records[r["name"]] = r
            write_index()
            bar.update(busy=r["wall_s"])
            why = f" {r['error']}" if "error" in r else ""
            bar.write(f"optimum {r['name']}: {r['status']}{why}")
    failed = [r for r in records.values() if r["status"] != "ok"]
    if failed:
        print(f"optimum: {len(failed)} of {len(records)} runs failed", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
