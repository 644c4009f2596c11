"""`dist/SeatSuspension.ssp` run by three engines on the nominal scenario it holds (ISO 8608
class D, 1 m/s, road seed 0, the controller at its defaults), each returning the driver acceleration on the grid
``t_k = k h``:

- ``fmpy``: `fmpy.ssp.simulate_ssp`. It does not apply the SSD's parameter bindings itself, so
  they are read here and passed as its ``parameter_set``. Jacobi: every FMU steps from the
  outputs of the others at ``t_k``; the row it records at ``t_k`` holds the outputs after the
  step, i.e. at ``t_{k+1}``.
- ``libcosim``: `libcosimpy` (``CosimExecution.from_ssp_file``), fixed step, also Jacobi.
- ``master``: our fmpy master `mrseat.cosim.simulate` with the Python plant on the same road
  (the Table 4 pipeline, `mrseat.sweep.simulate_scenario`), Gauss–Seidel within a step: the
  controller's command acts in the step it is computed for and the damper force is held as the
  step mean (see `mrseat.cosim`).

An engine that refuses the system (a missing FMU, a connector naming an unknown variable) raises
`EngineRefused` with the engine's own reason.
"""

from __future__ import annotations

import shutil
import tempfile
import time
import zipfile
from dataclasses import dataclass
from pathlib import Path
from xml.etree import ElementTree

import numpy as np

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
}
PLANT = "SeatCab"
SIGNAL = "driver_acceleration"
DROP_FIRST = (
    5.0  # s, the start-up transient dropped before the rms (as the Table 4 pipeline)
)
ENGINES = ("fmpy", "libcosim", "master")


class EngineRefused(RuntimeError):
    """An engine would not load or run the system; the message holds its reason."""

    def __init__(self, engine: str, reason: str) -> None:
        super().__init__(f"{engine} refused the system: {reason}")
        self.engine = engine
        self.reason = reason


@dataclass(frozen=True)
class Run:
    engine: str
    t: np.ndarray  # s
    driver_acceleration: np.ndarray  # m/s², at t
    wall_s: float
    pipeline_rms: float | None = (
        None  # master: rms_driver_acc of `mrseat.cosim.run_metrics`
    )

    def rms(self, drop_first: float = DROP_FIRST) -> float:
        kept = self.driver_acceleration[self.t >= drop_first - 1e-9]
        return float(np.sqrt(np.mean(kept**2)))


def nominal_parameters(ssp: str | Path) -> dict[tuple[str, str], object]:
    """The parameter values bound to each component in the SSD: ``{(component, name): value}``."""
    with zipfile.ZipFile(ssp) as z:
        root = ElementTree.fromstring(z.read("SystemStructure.ssd"))
    values: dict[tuple[str, str], object] = {}
    for comp in root.iterfind(".//ssd:Component", NS):
        for p in comp.iterfind(".//ssv:Parameter", NS):
            (typed,) = list(p)
            kind, raw = typed.tag.split("}")[1], typed.get("value")
            value: object = {
                "Real": float,
                "Integer": int,
                "Boolean": lambda s: s == "true",
            }[kind](raw)
            values[(comp.get("name"), p.get("name"))] = value
    return values


def run_fmpy(ssp: str | Path, stop_time: float, step: float) -> Run:
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import Parameter, ParameterSet

    try:
        bound = ParameterSet(name="nominal")
        for (component, name), value in nominal_parameters(ssp).items():
            p = Parameter(name=f"{component}.{name}")
            p.value = value
            bound.parameters.append(p)
        start = time.perf_counter()
        # It steps while its summed time is below the stop time: half a step less gives n steps.
        rows = simulate_ssp(
            str(ssp),
            stop_time=stop_time - 0.5 * step,
            step_size=step,
            parameter_set=bound,
        )
        wall = time.perf_counter() - start
    except Exception as e:  # any refusal of the engine is reported with its reason
        raise EngineRefused("fmpy", f"{type(e).__name__}: {e}") from e
    # Row k holds the outputs after the step from t_k, i.e. at t_{k+1}.
    t = np.concatenate([[0.0], rows["time"] + step])
    acc = np.concatenate([[0.0], rows[f"{PLANT}.{SIGNAL}"]])
    return Run("fmpy", t, acc, wall)


def run_libcosim(ssp: str | Path, stop_time: float, step: float) -> Run:
    from libcosimpy import CosimEnums
    from libcosimpy._internal import get_last_error_message
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.WARNING)

    def refuse(reason: str) -> EngineRefused:
        return EngineRefused("libcosim", reason)

    ns = round(step * 1e9)
    n = round(stop_time / step)
    # libcosim unpacks an .ssp into a folder next to it; work on a private copy.
    work = Path(tempfile.mkdtemp(prefix="libcosim-"))
    try:
        copy = work / Path(ssp).name
        shutil.copyfile(ssp, copy)
        try:
            execution = CosimExecution.from_ssp_file(str(copy), step_size=ns)
        except AssertionError as e:
            raise refuse(get_last_error_message() or str(e)) from e
        index = execution.slave_index_from_instance_name(PLANT)
        if index is None:
            raise refuse(f"no {PLANT} instance in the system")
        refs = {v.name.decode(): v.reference for v in execution.slave_variables(index)}
        observer = CosimObserver.create_time_series(buffer_size=n + 10)
        execution.add_observer(observer)
        observer.start_time_series(
            index, refs[SIGNAL], CosimEnums.CosimVariableType.REAL
        )
        start = time.perf_counter()
        if not execution.simulate_until(n * ns):
            raise refuse(get_last_error_message())
        wall = time.perf_counter() - start
        times, _, values = observer.time_series_real_samples(
            index, refs[SIGNAL], from_step=0, sample_count=n + 1
        )
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return Run("libcosim", np.asarray(times) * 1e-9, np.asarray(values), wall)


def run_master(dist: str | Path, stop_time: float, step: float) -> Run:
    """The nominal scenario through the Table 4 pipeline (Python plant and road)."""
    from mrseat import catalogue, interface, sweep
    from mrseat.scenarios import Scenario

    dist = Path(dist)
    controller = catalogue.read_catalogue(dist / interface.CONTROLLER_FILE)
    default = controller.parameter(catalogue.STRATEGY)
    scenario = Scenario(
        name="nominal",
        speed=1.0,
        seed=0,
        strategy=next(i.name for i in default.items if str(i.value) == default.start),
        duration=stop_time,
        step=step,
        drop_first=0.0,  # `Run.rms` drops the start
    )
    result = sweep.simulate_scenario(
        scenario, dist / "MRDamper.fmu", dist / interface.CONTROLLER_FILE
    )
    table = result.table
    drop = min(DROP_FIRST, 0.5 * stop_time)
    pipeline = result.evaluate(drop)["rms_driver_acc"]
    return Run("master", table["time"], table[SIGNAL], result.timing.wall_s, pipeline)


def run(engine: str, ssp: str | Path, stop_time: float, step: float) -> Run:
    if engine == "fmpy":
        return run_fmpy(ssp, stop_time, step)
    if engine == "libcosim":
        return run_libcosim(ssp, stop_time, step)
    if engine == "master":
        return run_master(Path(ssp).parent, stop_time, step)
    raise ValueError(f"engine must be one of {ENGINES}, got {engine!r}")


def on_grid(r: Run, step: float, n: int) -> np.ndarray:
    """The run's driver acceleration at ``t_k = k h``, k = 0 … n-1 (exact sample times)."""
    k = np.rint(r.t / step).astype(int)
    if not np.allclose(r.t, k * step, atol=1e-9):
        raise ValueError(f"{r.engine}: samples off the communication grid")
    out = np.full(n, np.nan)
    keep = (k >= 0) & (k < n)
    out[k[keep]] = r.driver_acceleration[keep]
    return out


def agreement(dist: str | Path, stop_time: float, step: float) -> dict[str, object]:
    """`dist/SeatSuspension.ssp` under every engine on the nominal scenario: each engine's wall
    time, rms driver acceleration after `DROP_FIRST`, its difference from our master's and the
    largest pointwise difference relative to the master's rms; and the Table 4 pipeline's rms."""
    ssp = Path(dist) / "SeatSuspension.ssp"
    n = round(stop_time / step)
    runs = {e: run(e, ssp, stop_time, step) for e in ENGINES}
    master = runs["master"]
    reference = on_grid(master, step, n)
    scale = float(np.sqrt(np.mean(reference**2)))
    engines = {}
    for name, r in runs.items():
        diff = on_grid(r, step, n) - reference
        engines[name] = {
            "wall_s": r.wall_s,
            "rms_driver_acc": r.rms(),
            "vs_master": r.rms() / master.rms() - 1.0,
            "max_diff_over_rms": float(np.nanmax(np.abs(diff))) / scale,
        }
    return {
        "ssp": str(ssp),
        "stop_time_s": stop_time,
        "step_s": step,
        "drop_first_s": DROP_FIRST,
        "engines": engines,
        "pipeline_rms_driver_acc": master.pipeline_rms,
    }


def main(argv: list[str] | None = None) -> int:
    import argparse
    import json

    parser = argparse.ArgumentParser(
        prog="python -m mrseat.ssp_engines",
        description="SeatSuspension.ssp under fmpy, libcosim and our master (JSON)",
    )
    parser.add_argument("--dist", type=Path, default=Path("dist"))
    parser.add_argument("--stop-time", type=float, default=60.0)
    parser.add_argument("--step", type=float, default=1e-3)
    parser.add_argument("--json", type=Path, required=True, help="output file")
    args = parser.parse_args(argv)
    result = agreement(args.dist, args.stop_time, args.step)
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(result, indent=1), encoding="utf-8")
    print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
