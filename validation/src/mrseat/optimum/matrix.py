"""``python -m mrseat.optimum.matrix --dist dist --out DIR [--quick] [--jobs N]``: the
semi-active optimum (`python -m mrseat.optimum`) on the four Table 4 roads (1 and 2 m/s, random
and shock) for several road seeds, one process per road and seed.

Writes ``DIR/<road>_s<seed>/`` (each run's ``summary.json``, ``currents.csv`` and ``log.txt``)
and ``DIR/optimum.json``: every run with its status (``ok`` or ``failed`` with the reason: the
solver's message, the run's exit code). Every run is attempted; the command exits non-zero when
any failed.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass
from pathlib import Path

from mrseat.scenarios import SPEEDS

SEEDS = (0, 1)
DURATION = 20.0  # s per road and seed
DROP = 4.0  # s dropped before the metrics
# CI: a 0.5 s span in windows of 0.3 s (0.2 s kept), current held over 20 ms, one smoothing
# stage, the NLP not compiled (as tests/python/test_optimum.py).
QUICK = [
    "--duration",
    "0.5",
    "--drop",
    "0",
    "--window",
    "0.3",
    "--keep",
    "0.2",
    "--hold",
    "0.02",
    "--eps",
    "1",
    "--no-jit",
]


@dataclass(frozen=True)
class Run:
    road: str  # v<speed>_<random|shock>
    speed: float
    shock: bool
    seed: int

    @property
    def name(self) -> str:
        return f"{self.road}_s{self.seed}"


def runs(seeds: Sequence[int] = SEEDS) -> list[Run]:
    return [
        Run(f"v{v:g}_{'shock' if shock else 'random'}", v, shock, seed)
        for v in SPEEDS
        for shock in (False, True)
        for seed in seeds
    ]


ROADS = sorted({r.road for r in runs()})


def _solve(run: Run, dist: Path, out: Path, extra: Sequence[str]) -> dict:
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
        *extra,
    ]
    start = time.perf_counter()
    with open(folder / "log.txt", "w", encoding="utf-8") as log:
        # In the run's folder: the NLP compiler's scratch files land there.
        code = subprocess.run(
            cmd, check=False, cwd=folder, stdout=log, stderr=subprocess.STDOUT
        ).returncode
    record = asdict(run) | {"command": cmd[1:], "wall_s": time.perf_counter() - start}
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
    p.add_argument("--seeds", type=int, nargs="+", default=list(SEEDS))
    p.add_argument("--roads", nargs="+", choices=ROADS, default=ROADS)
    p.add_argument("--quick", action="store_true", help="CI size (0.5 s per road)")
    p.add_argument("--jobs", type=int, default=2, help="runs at once")
    a = p.parse_args(argv)
    if a.jobs < 1:
        p.error("--jobs must be >= 1")
    extra = QUICK if a.quick else ["--duration", f"{DURATION:g}", "--drop", f"{DROP:g}"]
    todo = [r for r in runs(a.seeds) if r.road in a.roads]
    a.out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    with ThreadPoolExecutor(a.jobs) as pool:
        done = list(pool.map(lambda r: _solve(r, a.dist, a.out, extra), todo))
    for r in done:
        print(
            f"optimum {r['road']} seed {r['seed']}: {r['status']} {r.get('error', '')}"
        )
    failed = [r for r in done if r["status"] != "ok"]
    (a.out / "optimum.json").write_text(
        json.dumps(
            {
                "quick": a.quick,
                "jobs": a.jobs,
                "wall_s": time.perf_counter() - start,
                "runs": done,
            },
            indent=1,
        )
        + "\n"
    )
    if failed:
        print(f"optimum: {len(failed)} of {len(done)} runs failed", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
