"""The Table 2 protocol on a dask cluster: every independent training run (trainer × run) is one
dask task, merged by `train combine` into what one `train` of the whole protocol writes
(bit-identical models, tested in fmu-src/damper-inverse/tests/combine.rs).

    python -m mrseat.table2_cluster --out models [--runs 20 --population 50 --iterations 500]
        [--workers N | --scheduler ADDRESS] [--train target/release/train]
    python -m mrseat.table2_cluster --out DIR --scaling [--runs 4 --population 10 ...]

``--scaling`` runs the given (shortened) protocol on local clusters of 1 and of 2 workers and
writes their wall times to ``DIR/scaling.json`` (the runs into ``DIR/workers_<n>/``).

Each task runs ``train --trainer T --only-run K`` on a worker. The client ships the
`train` program's bytes with the tasks (`cluster.ShippedFile`: no shared file system; the
workers must run the client's platform and `mrseat` version) and gets the run's files back,
into ``OUT/runs/<trainer>_r<K>/``. A task that fails (a training error such as a NaN, a worker
that dies) is recorded with its reason in ``OUT/cluster.json``; the other runs complete and are
combined, and the command exits non-zero.
"""

from __future__ import annotations

import argparse
import json
import os
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path

from mrseat import cluster, scratch

TRAINERS = ("hybrid", "csa", "icsa")
PAPER = {"runs": 20, "population": 50, "iterations": 500}
DEFAULT_TRAIN = Path("target/release/train")


def train_run(
    program: cluster.ShippedFile, trainer: str, run: int, args: Sequence[str]
) -> dict:
    """One training run on this worker: its output files (name → bytes), or the reason it
    failed."""
    exe = program.local_path(executable=True)
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="train-", dir=scratch.directory()) as tmp:
        out = Path(tmp, "out")
        cmd = [str(exe), "--trainer", trainer, "--only-run", str(run), *args]
        done = subprocess.run(
            [*cmd, "--out", str(out)], capture_output=True, text=True, check=False
        )
        record = {
            "trainer": trainer,
            "run": run,
            "host": socket.gethostname(),
            "pid": os.getpid(),
            "wall_s": time.perf_counter() - start,
        }
        if done.returncode != 0:
            tail = done.stderr.strip().splitlines()[-3:]
            return record | {
                "status": "failed",
                "error": f"exit {done.returncode}: {' / '.join(tail) or 'no output'}",
            }
        files = {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()}
        return record | {"status": "ok", "files": files}


def run_protocol(
    out: Path,
    program: Path,
    train_args: Sequence[str],
    runs: int,
    trainers: Sequence[str] = TRAINERS,
    scheduler: str | None = None,
    workers: int | None = None,
    progress=print,
    command: str = "python -m mrseat.table2_cluster",
) -> dict:
    """Every (trainer, run) as a task; the parts written under ``out/runs``, combined into
    ``out``; the record of the whole (also in ``out/cluster.json``)."""
    from distributed import as_completed

    shipped = cluster.ShippedFile.read(program)
    parts = out / "runs"
    parts.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    client, local = cluster.client(scheduler, workers)
    tasks = []
    try:
        n_workers = cluster.check_workers(client)
        program_f = client.scatter(shipped, broadcast=True, hash=False)
        futures = {
            client.submit(train_run, program_f, t, k, list(train_args), pure=False): (
                t,
                k,
            )
            for t in trainers
            for k in range(runs)
        }
        for i, future in enumerate(as_completed(futures), 1):
            t, k = futures[future]
            try:
                rec = future.result()
            except Exception as e:  # noqa: BLE001 - a worker died or the task was lost
                rec = {"trainer": t, "run": k, "status": "failed"}
                rec["error"] = f"{type(e).__name__}: {e}"
            if rec["status"] == "ok":
                folder = parts / f"{t}_r{k}"
                folder.mkdir(exist_ok=True)
                for name, data in rec.pop("files").items():
                    (folder / name).write_bytes(data)
                rec["folder"] = str(folder.relative_to(out))
            tasks.append(rec)
            progress(
                f"[{i}/{len(futures)}] {t} run {k}: {rec['status']}"
                + (f" ({rec['wall_s']:.1f} s)" if "wall_s" in rec else "")
                + (f" {rec['error']}" if "error" in rec else "")
            )
            future.release()
    finally:
        client.close()
        if local is not None:
            local.close()
    wall = time.perf_counter() - start
    ok = sorted(
        (r for r in tasks if r["status"] == "ok"),
        key=lambda r: (r["trainer"], r["run"]),
    )
    record = {
        "command": command,
        "scheduler": scheduler,
        "workers": n_workers,
        "wall_s": wall,
        "runs_per_trainer": runs,
        "train_args": list(train_args),
        "tasks": sorted(tasks, key=lambda r: (r["trainer"], r["run"])),
    }
    if ok:
        combine = [
            str(program),
            "combine",
            "--out",
            str(out),
            "--wall-seconds",
            f"{wall}",
        ]
        subprocess.run([*combine, *(str(out / r["folder"]) for r in ok)], check=True)
    (out / "cluster.json").write_text(json.dumps(record, indent=1) + "\n")
    return record


def scaling(
    out: Path,
    program: Path,
    train_args: Sequence[str],
    runs: int,
    trainers: Sequence[str],
) -> int:
    """The protocol on 1 and on 2 local workers: wall times and speed-up, in
    ``out/scaling.json``; non-zero when a run failed or the two disagree."""
    walls = {}
    for n in (1, 2):
        rec = run_protocol(
            out / f"workers_{n}", program, train_args, runs, trainers, None, n
        )
        if any(t["status"] != "ok" for t in rec["tasks"]):
            print(f"scaling: a run failed on {n} worker(s)", file=sys.stderr)
            return 1
        walls[n] = rec["wall_s"]
    a, b = (
        json.loads((out / f"workers_{n}" / "table2.json").read_text()) for n in (1, 2)
    )

    def timeless(t: dict) -> list[dict]:
        return [
            {k: v for k, v in x.items() if k != "mean_seconds"} for x in t["summaries"]
        ]

    same = timeless(a) == timeless(b)
    result = {
        "train_args": list(train_args),
        "runs_per_trainer": runs,
        "trainers": list(trainers),
        "cores": os.cpu_count(),
        "wall_s": {str(n): w for n, w in walls.items()},
        "speed_up_2_vs_1": walls[1] / walls[2],
        "same_scores": same,
    }
    (out / "scaling.json").write_text(json.dumps(result, indent=1) + "\n")
    print(
        f"Table 2 protocol ({' '.join(train_args)}, {len(trainers)} trainers): 1 worker "
        f"{walls[1]:.1f} s, 2 workers {walls[2]:.1f} s, speed-up {walls[1] / walls[2]:.2f}; "
        f"scores {'identical' if same else 'DIFFER'}"
    )
    return 0 if same else 1


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="python -m mrseat.table2_cluster",
        description=__doc__.split("\n\n")[0],
    )
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--runs", type=int, default=PAPER["runs"])
    p.add_argument("--population", type=int, default=PAPER["population"])
    p.add_argument("--iterations", type=int, default=PAPER["iterations"])
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--trainers", nargs="+", choices=TRAINERS, default=list(TRAINERS))
    p.add_argument("--scheduler", metavar="ADDRESS")
    p.add_argument("--workers", type=int, help="local cluster size (default: cores)")
    p.add_argument("--train", type=Path, default=DEFAULT_TRAIN, help="the program")
    p.add_argument(
        "--scaling", action="store_true", help="time the protocol on 1 and 2 workers"
    )
    a = p.parse_args(argv)
    if a.runs < 1 or a.population < 1 or a.iterations < 1:
        p.error("--runs, --population and --iterations must be at least 1")
    if a.workers is not None and a.workers < 1:
        p.error("--workers must be at least 1")
    if not a.train.is_file():
        p.error(
            f"{a.train} is missing: build it with `cargo build --release -p damper-inverse`"
        )
    train_args = ["--runs", str(a.runs), "--population", str(a.population)]
    train_args += ["--iterations", str(a.iterations), "--seed", str(a.seed)]
    if a.scaling:
        return scaling(a.out, a.train, train_args, a.runs, a.trainers)
    argv = sys.argv[1:] if argv is None else list(argv)
    try:
        rec = run_protocol(
            a.out,
            a.train,
            train_args,
            a.runs,
            a.trainers,
            a.scheduler,
            a.workers,
            command=" ".join(["python -m mrseat.table2_cluster", *argv]),
        )
    except cluster.VersionMismatchError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    failed = [t for t in rec["tasks"] if t["status"] != "ok"]
    print(
        f"Table 2 protocol: {len(rec['tasks'])} runs on {rec['workers']} worker(s) in "
        f"{rec['wall_s']:.1f} s; {len(failed)} failed; wrote {a.out}"
    )
    for t in failed:
        print(f"failed: {t['trainer']} run {t['run']}: {t['error']}", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
