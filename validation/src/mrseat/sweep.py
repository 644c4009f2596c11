"""Run a list of scenarios through dask and collect their metrics (docs/equations.md).

The scenarios go in chunks (`CHUNK` each), a chunk is one dask task run by the native master
(`mrseat.native`: ``native-master --spec`` on the packed FMUs), whose tables the task turns into
metrics (`cosim.run_metrics`). Each run is isolated: an FMI call that returns an error mid-run
becomes a failure record naming the scenario and where it stopped, the other runs complete; a
chunk the master refuses or a worker that dies fails the runs of that chunk. A scenario that
needs `SeatController.fmu` while the directory has none is recorded as skipped. What the FMUs
logged with status warning or error is kept per run (`warnings.json`).

By default the chunks go to a `distributed.LocalCluster` with one single-threaded worker
process per core; ``--scheduler ADDRESS`` connects to a running cluster instead. No shared file
system is assumed: the client reads the FMU files and the native master's binary and sends their
bytes to every worker (`cluster.ShippedFile`), which writes them once into its own temporary
directory. Every worker must have `mrseat` installed at the client's version
(`cluster.check_workers`), else the sweep stops before any run.

Outputs in ``--out``: ``metrics.csv`` (a row per scenario: status, scenario fields,
metrics, error), ``summary.json`` (counts, the failed and skipped runs, the best passive
current), ``passive.csv`` (rms driver acceleration per constant current over the seeds),
``best_passive.csv``, ``strategies.csv`` (per speed, road and control: mean over seeds),
``scenarios.json`` (the scenario list, loadable with ``--scenario-file``), ``warnings.json``,
``SeatController.modelDescription.xml`` and ``SeatController.strategies.json`` (the catalogue
and the strategy table of the controller that ran) and, for the scenarios matched by ``--series GLOB``, ``series/<name>.csv``.

Run (``pip install -e ./validation`` provides `mrseat`)::

    python -m mrseat.sweep --dist dist \\
        --out validation/out/sweep [--quick] [--scheduler ADDR] [--scenario-file F]
"""

from __future__ import annotations

import argparse
import csv
import fnmatch
import json
import math
import os
import re
import sys
import time
import zipfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mrseat import catalogue, cluster, cosim, fmu_slaves, interface, native, progress
from mrseat.scenarios import (
    Control,
    Road,
    Scenario,
    ScenarioError,
    Variant,
    default_matrix,
    load_scenarios,
    robustness_matrix,
    tiny_robustness_matrix,
    write_scenarios,
)
from mrseat.sensors import SensorNoise

STATUSES = ("ok", "failed", "skipped")
#: Scenarios per dask task (one native-master call).
CHUNK = 8
#: Where a run stopped, in the native master's message.
_STOPPED = re.compile(r"communication step (\d+) \(t = ([-+.\deE]+) s\)")
SCENARIO_COLUMNS = (
    "speed",
    "road_class",
    "shock",
    "seed",
    "duration",
    "step",
    "strategy",
    "current",
)


@dataclass
class RunRecord:
    """The outcome of one scenario. ``failed_step`` / ``failed_time`` say where a
    co-simulation stopped (None when it failed before the first step)."""

    scenario: Scenario
    status: str
    metrics: dict[str, object] | None = None
    error: str | None = None
    wall_s: float | None = None
    failed_step: int | None = None
    failed_time: float | None = None
    series: dict[str, np.ndarray] | None = None
    warnings: list[str] | None = None

    @property
    def name(self) -> str:
        return self.scenario.name


def simulate_scenario(
    scenario: Scenario,
    damper_fmu: str | Path,
    controller_fmu: str | Path | None = None,
    timer: fmu_slaves.CallTimer | None = None,
) -> cosim.CosimResult:
    """One scenario through `cosim.simulate` with fresh FMU instances (metrics not yet
    evaluated). ``controller_fmu`` is needed by a strategy scenario only."""
    damper_image = fmu_slaves.load_fmu(damper_fmu)
    controller_image = None
    if scenario.uses_controller:
        if controller_fmu is None:
            raise fmu_slaves.MissingFmuError(
                f"strategy {scenario.strategy} needs {interface.CONTROLLER_FILE}"
            )
        controller_image = fmu_slaves.load_fmu(controller_fmu)
    road = scenario.samples()
    damper = fmu_slaves.FmuDamper(damper_image, dict(scenario.damper), timer)
    controller = None
    if controller_image is not None:
        try:
            cat = catalogue.from_model_description(
                controller_image.model_description, str(controller_image.path)
            )
            controller = fmu_slaves.FmuController(
                controller_image,
                cat.start_values(scenario.strategy, scenario.controller),
                timer,
            )
        except BaseException:
            damper.close()
            raise
    noise = None
    if scenario.sensor_noise:
        steps = round(scenario.duration / scenario.step)
        noise = SensorNoise.draw(scenario.effective_noise_seed, steps, scenario.step)
    return cosim.simulate(
        road,
        scenario.duration,
        damper,
        controller,
        current=scenario.current if scenario.current is not None else 0.0,
        step=scenario.step,
        force_hold=scenario.force_hold,
        seat_params=scenario.seat_params,
        timer=timer,
        noise=noise,
    )


def run_chunk(
    scenarios: Sequence[Scenario],
    damper_fmu: str | Path | cluster.ShippedFile,
    controller_fmu: str | Path | cluster.ShippedFile | None,
    binary: str | Path | cluster.ShippedFile | None = None,
    keep_series: Sequence[str] = (),
) -> list[RunRecord]:
    """Run the scenarios with the native master and evaluate them; never raises: an error
    becomes ``failed`` records, a strategy scenario without a controller FMU a ``skipped``
    one. The FMUs and the binary are paths or `cluster.ShippedFile`s (a worker's copy);
    ``keep_series``: names of the scenarios whose tables are kept."""
    if isinstance(damper_fmu, cluster.ShippedFile):
        damper_fmu = damper_fmu.local_path()
    if isinstance(controller_fmu, cluster.ShippedFile):
        controller_fmu = controller_fmu.local_path()
    if isinstance(binary, cluster.ShippedFile):
        binary = binary.local_path(executable=True)
    has_controller = controller_fmu is not None and Path(controller_fmu).is_file()
    records: dict[str, RunRecord] = {}
    for s in scenarios:
        if s.uses_controller and not has_controller:
            records[s.name] = RunRecord(
                s,
                "skipped",
                error=f"scenario {s.name!r}: strategy {s.strategy} needs "
                f"{interface.CONTROLLER_FILE}, which is not in the FMU directory",
            )
    to_run = [s for s in scenarios if s.name not in records]
    try:
        cat = catalogue.read_catalogue(controller_fmu) if has_controller else None
        runs = native.run_chunk(
            to_run,
            Path(damper_fmu),
            Path(controller_fmu) if has_controller else None,
            None if binary is None else Path(binary),
            controller_values=lambda s: cat.start_values(s.strategy, s.controller),
        )
    except Exception as e:  # noqa: BLE001 - isolation: the chunk's runs fail with the reason
        for s in to_run:
            records[s.name] = RunRecord(
                s, "failed", error=f"scenario {s.name!r}: {type(e).__name__}: {e}"
            )
        return [records[s.name] for s in scenarios]
    for r in runs:
        s = r.scenario
        if r.status != "ok":
            where = _STOPPED.search(r.error or "")
            records[s.name] = RunRecord(
                s,
                "failed",
                error=f"scenario {s.name!r}: {r.error}",
                wall_s=r.wall_s,
                failed_step=int(where[1]) if where else None,
                failed_time=float(where[2]) if where else None,
                warnings=r.warnings,
            )
            continue
        try:
            metrics = cosim.run_metrics(
                r.table, s.step, s.drop_first, s.uses_controller
            )
        except Exception as e:  # noqa: BLE001 - isolation, as above
            records[s.name] = RunRecord(
                s, "failed", error=f"scenario {s.name!r}: {type(e).__name__}: {e}"
            )
            continue
        records[s.name] = RunRecord(
            s,
            "ok",
            metrics=metrics,
            wall_s=r.wall_s,
            series=r.table if s.name in keep_series else None,
            warnings=r.warnings,
        )
    return [records[s.name] for s in scenarios]


@dataclass
class SweepResult:
    """The records, and the modelDescription.xml and strategy table of the controller they ran
    (the report's catalogue of strategies and labels)."""

    records: list[RunRecord]
    out: Path | None
    wall_s: float
    controller_description: bytes | None = None
    controller_strategies: bytes | None = None

    def by_status(self, status: str) -> list[RunRecord]:
        return [r for r in self.records if r.status == status]

    @property
    def failed(self) -> list[RunRecord]:
        return self.by_status("failed")

    @property
    def skipped(self) -> list[RunRecord]:
        return self.by_status("skipped")

    @property
    def ok(self) -> list[RunRecord]:
        return self.by_status("ok")


def _fmu_file(fmu: Path, name: str) -> bytes:
    with zipfile.ZipFile(fmu) as z:
        return z.read(name)


def road_key(s: Scenario) -> tuple:
    """What the road of ``s`` is made of: scenarios with one key run on the same road."""
    r = s.road
    return (
        r.road_method,
        r.road_class,
        r.speed,
        r.shock,
        r.bump,
        s.duration,
        r.road_rate,
        s.seed,
    )


def run_sweep(
    scenarios: Sequence[Scenario],
    dist: str | Path,
    out: str | Path | None = None,
    scheduler: str | None = None,
    workers: int | None = None,
    series: Sequence[str] = (),
    binary: str | Path | None = None,
) -> SweepResult:
    """Run ``scenarios`` with the FMUs in ``dist`` through dask in chunks of `CHUNK`, with a
    progress bar (one line at the end when the output is not a terminal); write the outputs
    to ``out`` (when given). ``series`` are glob patterns of scenario names whose time series
    are kept; ``binary``: the native master (default `native.binary_path`)."""
    from distributed import as_completed

    check_unique(scenarios)
    names = [s.name for s in scenarios]
    damper_path, controller_path = fmu_slaves.find_fmus(dist)
    damper = cluster.ShippedFile.read(damper_path)
    controller = cluster.ShippedFile.read(controller_path) if controller_path else None
    program = cluster.ShippedFile.read(
        native.binary_path() if binary is None else Path(binary)
    )
    check_scenarios(
        scenarios,
        catalogue.read_catalogue(damper_path),
        catalogue.read_catalogue(controller_path) if controller_path else None,
    )
    keep = [
        s.name for s in scenarios if any(fnmatch.fnmatchcase(s.name, p) for p in series)
    ]
    # Chunk-mates share roads: a chunk generates each of its distinct roads once (the Table 4
    # matrix: 1040 generations of its 20 roads in the given order, 215 sorted).
    ordered = sorted(scenarios, key=road_key)
    chunks = [ordered[i : i + CHUNK] for i in range(0, len(ordered), CHUNK)]
    start = time.perf_counter()
    client, local = cluster.client(scheduler, workers)
    records: dict[str, RunRecord] = {}
    try:
        cluster.check_workers(client)
        damper_f, controller_f, program_f = (
            None if f is None else client.scatter(f, broadcast=True, hash=False)
            for f in (damper, controller, program)
        )
        futures = {
            client.submit(
                run_chunk, c, damper_f, controller_f, program_f, keep, pure=False
            ): c
            for c in chunks
        }
        with progress.Bar("sweep", len(scenarios), "runs") as bar:
            for future in as_completed(futures):
                chunk = futures[future]
                try:
                    done = future.result()
                except Exception as e:  # noqa: BLE001 - a worker died or the task was lost
                    done = [
                        RunRecord(
                            s,
                            "failed",
                            error=f"scenario {s.name!r}: {type(e).__name__}: {e}",
                        )
                        for s in chunk
                    ]
                for record in done:
                    records[record.name] = record
                    if record.status != "ok":
                        bar.write(_line(record))
                bar.update(len(done))
                future.release()
    finally:
        client.close()
        if local is not None:
            local.close()
    result = SweepResult(
        [records[n] for n in names],
        None,
        time.perf_counter() - start,
        *(
            (_fmu_file(controller_path, f) if controller_path else None)
            for f in ("modelDescription.xml", interface.STRATEGIES_RESOURCE)
        ),
    )
    if out is not None:
        result.out = write_outputs(result, out)
    return result


def _line(r: RunRecord) -> str:
    if r.status == "ok":
        m = r.metrics
        return (
            f"{r.name}: ok, rms driver {m['rms_driver_acc']:.3f} m/s², W_k "
            f"{m['wk_rms_driver']:.3f} m/s², peak stroke {1e3 * m['peak_stroke']:.1f} mm "
            f"({r.wall_s:.1f} s)"
        )
    return f"{r.name}: {r.status.upper()}: {r.error}"


def _cell(value: object) -> object:
    if value is None:
        return ""
    if isinstance(value, float):
        return "" if math.isnan(value) else f"{value:.9g}"
    return value


def write_outputs(result: SweepResult, out: str | Path) -> Path:
    """Write the sweep's files (module docstring) into ``out``."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    header = [
        "name",
        "status",
        *SCENARIO_COLUMNS,
        "control",
        "wall_s",
        *interface.METRICS,
    ] + ["failed_step", "failed_time", "error"]
    with (out / "metrics.csv").open("w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(header)
        for r in result.records:
            s = r.scenario
            m = r.metrics or {}
            w.writerow(
                [r.name, r.status]
                + [_cell(getattr(s, c)) for c in SCENARIO_COLUMNS]
                + [s.control_label, _cell(r.wall_s)]
                + [_cell(m.get(k)) for k in interface.METRICS]
                + [_cell(r.failed_step), _cell(r.failed_time), _cell(r.error)]
            )
    best = best_passive(result.records)
    _write_rows(out / "passive.csv", passive_table(result.records))
    _write_rows(out / "best_passive.csv", best)
    _write_rows(out / "strategies.csv", strategy_table(result.records))
    write_scenarios([r.scenario for r in result.records], out / "scenarios.json")
    for name, data in (
        (interface.CONTROLLER_DESCRIPTION, result.controller_description),
        (interface.CONTROLLER_STRATEGIES, result.controller_strategies),
    ):
        if data is not None:
            (out / name).write_bytes(data)
    for r in result.records:
        if r.series is not None:
            cosim.write_table(r.series, out / "series" / f"{r.name}.csv")
    warned = {r.name: r.warnings for r in result.records if r.warnings}
    (out / "warnings.json").write_text(
        json.dumps(warned, indent=1) + "\n", encoding="utf-8"
    )
    summary = {
        "runs": len(result.records),
        "counts": {status: len(result.by_status(status)) for status in STATUSES},
        "wall_s": result.wall_s,
        "failed": [
            {
                "name": r.name,
                "error": r.error,
                "step": r.failed_step,
                "time": r.failed_time,
            }
            for r in result.failed
        ],
        "skipped": [{"name": r.name, "reason": r.error} for r in result.skipped],
        "best_passive": best,
    }
    (out / "summary.json").write_text(
        json.dumps(summary, indent=1) + "\n", encoding="utf-8"
    )
    return out


def _write_rows(path: Path, rows: list[dict[str, object]]) -> None:
    with path.open("w", newline="", encoding="utf-8") as f:
        if not rows:
            return
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows({k: _cell(v) for k, v in row.items()} for row in rows)


def check_scenarios(
    scenarios: Sequence[Scenario],
    damper: catalogue.Catalogue,
    controller: catalogue.Catalogue | None,
) -> None:
    """`ScenarioError` naming the scenario for a strategy or parameter that the
    controller's modelDescription does not have (or a value outside its range), or a
    constant current above the damper's ``I_max`` (the scenario's, else the FMU's start)."""
    for s in scenarios:
        try:
            if s.strategy is not None and controller is not None:
                controller.start_values(s.strategy, s.controller)
            elif s.current is not None:
                i_max = s.damper.get("I_max", float(damper.parameter("I_max").start))
                if s.current > i_max:
                    raise catalogue.CatalogueError(
                        f"current {s.current:g} A is above I_max = {i_max:g} A"
                    )
        except catalogue.CatalogueError as e:
            raise ScenarioError(f"scenario {s.name!r}: {e}") from None


def check_unique(scenarios: Sequence[Scenario]) -> None:
    """`ScenarioError` for two scenarios under one name, or two runs of one identity and
    road seed (the same run twice under different names)."""
    names = [s.name for s in scenarios]
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise ScenarioError(f"duplicate scenario name(s) {', '.join(duplicates)}")
    seen: dict[tuple, str] = {}
    for s in scenarios:
        key = (s.identity, s.seed)
        if key in seen:
            raise ScenarioError(
                f"scenarios {seen[key]!r} and {s.name!r} are the same run (one identity "
                f"and road seed {s.seed})"
            )
        seen[key] = s.name


def _grouped(records: Sequence[RunRecord], wanted: Callable[[Scenario], bool]):
    groups: dict[tuple[Road, Control], list[RunRecord]] = {}
    for r in records:
        if r.status == "ok" and wanted(r.scenario):
            groups.setdefault(r.scenario.identity, []).append(r)
    return groups


def _sorted(groups: dict[tuple[Road, Control], list[RunRecord]]):
    return sorted(groups, key=lambda k: (k[0], k[1].sort_key()))


def _summary(road: Road, runs: list[RunRecord]) -> dict[str, object]:
    acc = np.array([r.metrics["rms_driver_acc"] for r in runs])
    stroke = np.array([r.metrics["rms_stroke"] for r in runs])
    return {
        "speed": road.speed,
        "road_class": road.road_class,
        "road": road.kind,
        "seat": " ".join(f"{k}={v:g}" for k, v in road.seat),
        "duration": road.duration,
        "step": road.step,
        "control": runs[0].scenario.control_label,
        "seeds": len(runs),
        "rms_driver_acc_mean": float(acc.mean()),
        "rms_driver_acc_min": float(acc.min()),
        "rms_driver_acc_max": float(acc.max()),
        "wk_rms_driver_mean": float(
            np.mean([r.metrics["wk_rms_driver"] for r in runs])
        ),
        "rms_stroke_mean": float(stroke.mean()),
    }


def passive_table(records: Sequence[RunRecord]) -> list[dict[str, object]]:
    """Per road (speed, class, random/shock) and constant current: rms driver
    acceleration over the seeds that ran."""
    groups = _grouped(records, lambda s: s.current is not None)
    return [
        {**_summary(k[0], groups[k]), "current": k[1].current} for k in _sorted(groups)
    ]


def best_passive(records: Sequence[RunRecord]) -> list[dict[str, object]]:
    """Per road (`Road`), the `passive_table` row of the constant current with the lowest
    mean rms driver acceleration."""
    groups = _grouped(records, lambda s: s.current is not None)
    best: dict[Road, tuple[Control, float]] = {}
    for road, control in groups:
        mean = float(
            np.mean([r.metrics["rms_driver_acc"] for r in groups[(road, control)]])
        )
        if road not in best or mean < best[road][1]:
            best[road] = (control, mean)
    return [
        {
            **_summary(road, groups[(road, best[road][0])]),
            "current": best[road][0].current,
        }
        for road in sorted(best)
    ]


def strategy_table(records: Sequence[RunRecord]) -> list[dict[str, object]]:
    """Per road and controller strategy: rms driver acceleration over the seeds."""
    groups = _grouped(records, lambda s: s.strategy is not None)
    return [
        {**_summary(k[0], groups[k]), "strategy": k[1].strategy}
        for k in _sorted(groups)
    ]


def benchmark(scenario: Scenario, dist: str | Path) -> dict[str, object]:
    """Time ``scenario`` through fmpy in this process, twice: plain (wall time per
    simulated second) and with timers around every FMI call (the share of the wall time
    spent inside the FMUs; the rest is Python: the plant, the loop, the ctypes marshalling
    outside the calls)."""
    damper, controller = fmu_slaves.find_fmus(dist)
    if scenario.uses_controller and controller is None:
        raise fmu_slaves.MissingFmuError(
            f"{Path(dist) / interface.CONTROLLER_FILE} not found: {fmu_slaves.BUILD_HINT}"
        )
    plain = simulate_scenario(scenario, damper, controller).timing
    timer = fmu_slaves.CallTimer()
    profiled = simulate_scenario(scenario, damper, controller, timer).timing
    return {"plain": plain, "profiled": profiled}


def benchmark_scenario(dist: str | Path, quick: bool = False) -> Scenario:
    """The benchmark's scenario: 60 s (quick: 20 s) at 1 m/s, class D, 1 ms, closed loop
    with ADRC + ICSA-ANFIS when `SeatController.fmu` exists, else 1 A
    constant."""
    has_controller = (Path(dist) / interface.CONTROLLER_FILE).is_file()
    return Scenario(
        name="benchmark",
        speed=1.0,
        seed=0,
        duration=20.0 if quick else 60.0,
        strategy="adrc_icsa_anfis" if has_controller else None,
        current=None if has_controller else 1.0,
    )


def _print_benchmark(scenario: Scenario, figures: dict[str, object]) -> None:
    plain, prof = figures["plain"], figures["profiled"]
    control = (
        f"{interface.CONTROLLER_FILE} strategy {scenario.strategy} ({scenario.control_label})"
        if scenario.uses_controller
        else f"constant {scenario.current:g} A from the master"
    )
    load = ", ".join(f"{v:.2f}" for v in os.getloadavg())
    print(
        f"benchmark {scenario.name}: {scenario.duration:g} s at {1e3 * scenario.step:g} ms "
        f"({plain.steps} steps), {scenario.speed:g} m/s class {scenario.road_class}, "
        f"{control}"
    )
    print(
        f"  plain:    {plain.wall_s:.3f} s wall = "
        f"{1e3 * plain.wall_per_simulated_s:.2f} ms per simulated second"
    )
    print(
        f"  profiled: {prof.wall_s:.3f} s wall; {prof.fmu_calls} FMI calls (ctypes "
        f"marshalling included) took "
        f"{prof.fmu_s:.3f} s ({100 * prof.fmu_share:.0f} %), Python the other "
        f"{100 * (1 - prof.fmu_share):.0f} %"
    )
    print(f"  machine: {os.cpu_count()} cores, load average {load} (1, 5, 15 min)")


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m mrseat.sweep",
        description="Run the scenario matrix (or a scenario file) through dask.",
    )
    parser.add_argument("--dist", default="dist", help="directory of the packed FMUs")
    parser.add_argument(
        "--out", default="validation/out/sweep", help="output directory"
    )
    parser.add_argument(
        "--quick",
        action="store_true",
        help="2 seeds, 20 s runs, currents 0-3 A by 0.5 A",
    )
    parser.add_argument(
        "--scheduler", metavar="ADDR", help="address of a dask scheduler"
    )
    parser.add_argument(
        "--workers", type=int, help="local worker processes (default: cores)"
    )
    parser.add_argument(
        "--scenario-file", metavar="F", help="JSON or TOML scenario file"
    )
    parser.add_argument(
        "--robustness",
        action="store_true",
        help="instead of the default matrix, the robustness matrix: driver masses × road "
        "classes × speeds × sensor noise off/on, every strategy and the constant "
        "currents (--quick: its tiny CI version)",
    )
    parser.add_argument(
        "--series",
        metavar="GLOB",
        action="append",
        default=[],
        help="keep the time series of the scenarios whose name matches (repeatable)",
    )
    parser.add_argument(
        "--benchmark",
        action="store_true",
        help="instead of the sweep, time one closed-loop scenario in this process (the "
        "first of --scenario-file, else a default) and print the figures",
    )
    args = parser.parse_args(argv)
    if args.workers is not None and args.workers < 1:
        parser.error("--workers must be >= 1")
    try:
        fmu_slaves.find_fmus(args.dist)
        damper, controller = fmu_slaves.find_fmus(args.dist)
        cat = catalogue.read_catalogue(controller) if controller else None
        if args.scenario_file:
            scenarios = load_scenarios(args.scenario_file)
        elif args.benchmark:
            scenarios = [benchmark_scenario(args.dist, args.quick)]
        elif args.robustness:
            if cat is None:
                raise fmu_slaves.MissingFmuError(
                    f"--robustness needs {interface.CONTROLLER_FILE} in {args.dist}"
                )
            names = [i.name for i in cat.strategies]
            noise = catalogue.noise_variants(cat)
            scenarios = (
                tiny_robustness_matrix(names, noise)
                if args.quick
                else robustness_matrix(names, noise=noise)
            )
        else:
            names = [i.name for i in cat.strategies] if cat else []
            variants = (
                catalogue.matrix_variants(cat, args.quick) if cat else [Variant()]
            )
            scenarios = default_matrix(names, args.quick, variants)
        check_scenarios(scenarios, catalogue.read_catalogue(damper), cat)
        if args.benchmark:
            _print_benchmark(scenarios[0], benchmark(scenarios[0], args.dist))
            return 0
    except (
        fmu_slaves.FmuLoadError,
        fmu_slaves.CosimError,
        ScenarioError,
        catalogue.CatalogueError,
    ) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    if not (Path(args.dist) / interface.CONTROLLER_FILE).is_file():
        print(
            f"note: no {interface.CONTROLLER_FILE} in {args.dist}: the controller scenarios are "
            "skipped, the constant-current ones run"
        )
    where = (
        args.scheduler or f"a local cluster ({args.workers or os.cpu_count()} workers)"
    )
    print(f"{len(scenarios)} scenarios on {where}")
    try:
        result = run_sweep(
            scenarios, args.dist, args.out, args.scheduler, args.workers, args.series
        )
    except cluster.VersionMismatchError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(
        f"done in {result.wall_s:.1f} s: {len(result.ok)} ok, {len(result.failed)} failed, "
        f"{len(result.skipped)} skipped; outputs in {result.out}"
    )
    for r in result.failed:
        print(f"FAILED {r.name}: {r.error}")
    for row in best_passive(result.records):
        print(
            f"best passive current, {row['speed']:g} m/s {row['road']} (class "
            f"{row['road_class']}{', ' + row['seat'] if row['seat'] else ''}): "
            f"{row['current']:g} A, rms driver acceleration "
            f"{row['rms_driver_acc_mean']:.3f} m/s² (mean of {row['seeds']} seeds)"
        )
    return 1 if result.failed else 0


if __name__ == "__main__":
    sys.exit(main())
