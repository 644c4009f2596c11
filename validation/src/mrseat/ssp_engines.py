"""`dist/SeatSuspension.ssp` run by three SSP engines and our master on a parameter set it holds
(`nominal`: ISO 8608 class D, 1 m/s, road seed 0, the controller at its defaults; `paper`: the
same with the paper's controller, ``strategy`` = adrc_icsa_anfis and ``preset`` = paper; `tuned`:
the default strategy with ``preset`` = tuned), each returning the driver
acceleration on the grid ``t_k = k h``:

- ``fmpy``: `fmpy.ssp.simulate_ssp`. It does not apply the SSD's parameter bindings itself, so
  the chosen set is read here and passed as its ``parameter_set`` (an Enumeration by the value of
  its item). Jacobi: every FMU steps from the outputs of the others at ``t_k``; the row it
  records at ``t_k`` holds the outputs after the step, i.e. at ``t_{k+1}``.
- ``libcosim``: `libcosimpy` (``CosimExecution.from_ssp_file``), fixed step, also Jacobi. It
  applies each component's first parameter binding (libcosimc has no way to name another).
- ``ecos``: `ecospy` (``EcosSimulation(ssp_path=…)``, ``init(parameter_set=name)``), fixed
  step, Jacobi. It applies the set named at initialisation only (none if none is named).
- ``master``: our fmpy master `mrseat.cosim.simulate` with the Python plant on the same road
  (the Table 4 pipeline, `mrseat.sweep.simulate_scenario`), the set's values mapped onto the
  scenario, Gauss–Seidel within a step: the controller's command acts in the step it is computed
  for and the damper force is held as the step mean (see `mrseat.cosim`).

libcosim and Ecos drop FMI 2.0 Enumeration variables when they load an FMU, so they cannot set
the controller's ``preset`` nor SeatCab's ``road_class``; the SSP binds Enumeration values to the
system (hierarchical names), which they do not read (see export/src/ssp.rs). A set that they
cannot apply as written, one whose Enumeration values differ from the FMUs' start values (``paper``),
is refused with that reason (`EngineRefused`) instead of running another system. So is a system
an engine will not load (a missing FMU, a connector naming an unknown variable), with the
engine's own reason.
"""

from __future__ import annotations

import ctypes
import io
import shutil
import sys
import tempfile
import time
import zipfile
from dataclasses import dataclass
from pathlib import Path, PurePosixPath
from xml.etree import ElementTree

import numpy as np

NS = {
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
}
SSD = "SystemStructure.ssd"
PLANT = "SeatCab"
CONTROLLER = "SeatController"
DAMPER = "MRDamper"
SIGNAL = "driver_acceleration"
NOMINAL = "nominal"
DROP_FIRST = (
    5.0  # s, the start-up transient dropped before the rms (as the Table 4 pipeline)
)
SSP_ENGINES = ("fmpy", "libcosim", "ecos")
ENGINES = (*SSP_ENGINES, "master")
# Engines that load FMUs without their FMI 2.0 Enumeration variables (see the module docstring).
NO_ENUMERATIONS = ("libcosim", "ecos")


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
    parameter_set: str = NOMINAL

    def rms(self, drop_first: float = DROP_FIRST) -> float:
        kept = self.driver_acceleration[self.t >= drop_first - 1e-9]
        return float(np.sqrt(np.mean(kept**2)))


# --- what the SSP binds ---------------------------------------------------------------------


@dataclass(frozen=True)
class Value:
    """A bound value as written: its SSV type (``Real``, ``Integer``, ``Boolean``, ``String``,
    ``Enumeration``) and its text (an Enumeration: the item name)."""

    type: str
    text: str

    def python(self) -> object:
        """float, int, bool or str (an Enumeration: its item name)."""
        if self.type == "Real":
            return float(self.text)
        if self.type == "Integer":
            return int(self.text)
        if self.type == "Boolean":
            if self.text not in ("true", "false", "1", "0"):
                raise ValueError(f"not an xs:boolean: {self.text!r}")
            return self.text in ("true", "1")
        return self.text


@dataclass(frozen=True)
class Binding:
    """One ssd:ParameterBinding: the element it is attached to (a component's name, or None for
    the system), the name of its parameter set and its values by ``(component, variable)``."""

    element: str | None
    set_name: str
    values: dict[tuple[str, str], Value]


@dataclass(frozen=True)
class FmuVariable:
    """A variable of a component's FMU: FMI type, causality, start text and, for an Enumeration,
    its items ``{name: value}``."""

    type: str
    causality: str
    start: str | None
    items: dict[str, int]

    def start_item(self) -> str | None:
        """An Enumeration's start value as its item name."""
        if self.start is None:
            return None
        return next((n for n, v in self.items.items() if v == int(self.start)), None)


def _typed(parameter: ElementTree.Element, where: str) -> Value:
    typed = [e for e in parameter if e.tag.startswith("{" + NS["ssv"] + "}")]
    if len(typed) != 1:
        raise ValueError(f"{where}: ssv:Parameter needs exactly one typed value")
    kind = typed[0].tag.split("}")[1]
    if kind == "Binary":
        raise ValueError(f"{where}: ssv:Binary values are not supported here")
    return Value(kind, typed[0].get("value", ""))


def _parameter_set(
    root: ElementTree.Element,
    element: str | None,
    components: list[str],
    prefix: str = "",
) -> tuple[str, dict[tuple[str, str], Value]]:
    """The name and values of an ssv:ParameterSet bound to `element` (names relative to it,
    after the binding's `prefix`; a name without the prefix is not for this element)."""
    name = root.get("name", "")
    values = {}
    for p in root.iterfind("ssv:Parameters/ssv:Parameter", NS):
        pname = p.get("name", "")
        where = f"parameter set {name!r}, {pname!r}"
        if not pname.startswith(prefix):
            continue
        pname = pname[len(prefix) :]
        if element is not None:
            key = (element, pname)
        else:
            owner = next((c for c in components if pname.startswith(c + ".")), None)
            if owner is None:
                raise ValueError(f"{where}: the system has no component of that name")
            key = (owner, pname[len(owner) + 1 :])
        values[key] = _typed(p, where)
    return name, values


def bindings(ssp: str | Path) -> list[Binding]:
    """Every parameter binding of the SSD, components' first (in document order), then the
    system's; inline sets and ``source`` .ssv files alike."""
    with zipfile.ZipFile(ssp) as z:
        root = ElementTree.fromstring(z.read(SSD))
        system = root.find("ssd:System", NS)
        if system is None:
            raise ValueError(f"{ssp}: no ssd:System")
        elements = system.findall("ssd:Elements/ssd:Component", NS)
        components = [c.get("name", "") for c in elements]
        owners = [(c.get("name", ""), c) for c in elements] + [(None, system)]
        out = []
        for owner, node in owners:
            for b in node.iterfind("ssd:ParameterBindings/ssd:ParameterBinding", NS):
                source = b.get("source")
                if source:
                    path = str(PurePosixPath(SSD).parent / source)
                    sets = [ElementTree.fromstring(z.read(path))]
                else:
                    sets = b.findall("ssd:ParameterValues/ssv:ParameterSet", NS)
                prefix = b.get("prefix", "")
                for s in sets:
                    name, values = _parameter_set(s, owner, components, prefix)
                    out.append(Binding(owner, name, values))
    return out


def set_names(ssp: str | Path) -> list[str]:
    """The parameter sets of the SSP, in order of first appearance."""
    return list(dict.fromkeys(b.set_name for b in bindings(ssp)))


def parameter_set(ssp: str | Path, name: str = NOMINAL) -> dict[tuple[str, str], Value]:
    """The values of parameter set `name`: its component bindings, then its system bindings,
    which take precedence (SSP 1.0)."""
    chosen = [b for b in bindings(ssp) if b.set_name == name]
    if not chosen:
        raise ValueError(
            f"{ssp} has no parameter set {name!r} (it has {set_names(ssp)})"
        )
    values: dict[tuple[str, str], Value] = {}
    for b in sorted(chosen, key=lambda b: b.element is None):
        values.update(b.values)
    return values


def nominal_parameters(ssp: str | Path) -> dict[tuple[str, str], object]:
    """The nominal set's values: ``{(component, name): value}`` (an Enumeration: item name)."""
    return {k: v.python() for k, v in parameter_set(ssp, NOMINAL).items()}


def fmu_variables(ssp: str | Path) -> dict[tuple[str, str], FmuVariable]:
    """Every variable of every component's FMU, read from the modelDescription.xml in the SSP
    (none of a component whose FMU is missing)."""
    out = {}
    with zipfile.ZipFile(ssp) as z:
        system = ElementTree.fromstring(z.read(SSD)).find("ssd:System", NS)
        for c in system.iterfind("ssd:Elements/ssd:Component", NS):
            component, source = c.get("name", ""), c.get("source", "")
            path = str(PurePosixPath(SSD).parent / source)
            if path not in z.namelist():
                continue  # a missing FMU is the engines' to report
            with zipfile.ZipFile(io.BytesIO(z.read(path))) as fmu:
                md = ElementTree.fromstring(fmu.read("modelDescription.xml"))
            types = {
                t.get("name"): {
                    i.get("name"): int(i.get("value"))
                    for i in t.iterfind("Enumeration/Item")
                }
                for t in md.iterfind("TypeDefinitions/SimpleType")
            }
            for v in md.iterfind("ModelVariables/ScalarVariable"):
                (typed,) = [
                    e
                    for e in v
                    if e.tag in ("Real", "Integer", "Boolean", "String", "Enumeration")
                ]
                items = (
                    types.get(typed.get("declaredType"), {})
                    if typed.tag == "Enumeration"
                    else {}
                )
                out[(component, v.get("name"))] = FmuVariable(
                    typed.tag, v.get("causality", "local"), typed.get("start"), items
                )
    return out


def _fmu_value(key: tuple[str, str], value: Value, var: FmuVariable) -> object:
    """The value to set through FMI: an Enumeration item by its integer value."""
    if value.type != var.type:
        raise ValueError(
            f"{key[0]}.{key[1]} has type {var.type}, bound as ssv:{value.type}"
        )
    if var.type == "Enumeration":
        if value.text not in var.items:
            raise ValueError(
                f"{key[0]}.{key[1]}: no item {value.text!r} (items {list(var.items)})"
            )
        return var.items[value.text]
    return value.python()


def applied_by(engine: str, ssp: str | Path, name: str) -> dict[tuple[str, str], Value]:
    """What `engine` itself applies when it runs the SSP with parameter set `name`:
    libcosim each component's first binding, Ecos the component bindings of that name, both
    without Enumeration values (they do not read system bindings)."""
    component = [b for b in bindings(ssp) if b.element is not None]
    if engine == "libcosim":
        first: dict[str, Binding] = {}
        for b in component:
            first.setdefault(b.element, b)
        chosen = list(first.values())
    elif engine == "ecos":
        chosen = [b for b in component if b.set_name == name]
    else:
        raise ValueError(f"{engine} applies the set it is given")
    values: dict[tuple[str, str], Value] = {}
    for b in chosen:
        values.update({k: v for k, v in b.values.items() if v.type != "Enumeration"})
    return values


def unapplied(engine: str, ssp: str | Path, name: str) -> list[str]:
    """Why `engine` would not run parameter set `name` as written (empty: it would): a value it
    would not set, or would set otherwise, compared with what the FMU holds without it."""
    wanted = parameter_set(ssp, name)
    got = applied_by(engine, ssp, name)
    variables = fmu_variables(ssp)
    reasons = []
    for key in sorted(set(wanted) | set(got)):
        var = variables.get(key)
        label = f"{key[0]}.{key[1]}"
        if key in got and key not in wanted:
            reasons.append(f"it also applies {label} = {got[key].text} (another set's)")
        elif key in got and got[key] != wanted[key]:
            reasons.append(
                f"it applies {label} = {got[key].text}, not {wanted[key].text}"
            )
        elif key not in got:
            value = wanted[key]
            if var is None or var.type != "Enumeration":
                reasons.append(f"it does not apply {label} = {value.text}")
            elif var.start_item() != value.text:
                reasons.append(
                    f"{label} = {value.text} is an FMI 2.0 Enumeration, which {engine} drops "
                    f"when it loads the FMU (it would run {label} = {var.start_item()}, the "
                    "start value)"
                )
            # else the FMU's start value holds it without the engine
    return reasons


def _check_applicable(engine: str, ssp: str | Path, name: str) -> None:
    reasons = unapplied(engine, ssp, name)
    if reasons:
        raise EngineRefused(
            engine,
            f"cannot apply parameter set {name!r} as written: " + "; ".join(reasons),
        )


# --- the engines ----------------------------------------------------------------------------


def run_fmpy(
    ssp: str | Path, stop_time: float, step: float, name: str = NOMINAL
) -> Run:
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import Parameter, ParameterSet

    try:
        variables = fmu_variables(ssp)
        bound = ParameterSet(name=name)
        packed = {c for c, _ in variables}
        for key, value in parameter_set(ssp, name).items():
            if key[0] not in packed:
                continue  # its FMU is missing: simulate_ssp says so
            if key not in variables:
                raise ValueError(f"{key[0]} has no variable {key[1]}")
            p = Parameter(name=f"{key[0]}.{key[1]}")
            p.value = _fmu_value(key, value, variables[key])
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
    return Run("fmpy", t, acc, wall, parameter_set=name)


def run_libcosim(
    ssp: str | Path, stop_time: float, step: float, name: str = NOMINAL
) -> Run:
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
        _check_applicable("libcosim", ssp, name)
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
    t = np.asarray(times) * 1e-9
    return Run("libcosim", t, np.asarray(values), wall, parameter_set=name)


def _load_ecospy():
    """`ecospy`, with the libtbb.so.12 its libecosc.so needs: the `tbb` wheel installs it into
    ``<prefix>/lib``, which is not on the loader's path, so it is loaded here by its full path
    (RTLD_GLOBAL) before ecospy loads libecosc.so, and the loader finds it by its soname."""
    if sys.platform.startswith("linux"):
        from importlib import metadata

        try:
            files = metadata.distribution("tbb").files or []
        except metadata.PackageNotFoundError as e:
            raise EngineRefused(
                "ecos", "the `tbb` package (libtbb.so.12) is not installed"
            ) from e
        lib = next((f for f in files if f.name == "libtbb.so.12"), None)
        if lib is None:
            raise EngineRefused("ecos", "the `tbb` package holds no libtbb.so.12")
        ctypes.CDLL(str(lib.locate()), mode=ctypes.RTLD_GLOBAL)
    import ecospy

    return ecospy


def run_ecos(
    ssp: str | Path, stop_time: float, step: float, name: str = NOMINAL
) -> Run:
    ecospy = _load_ecospy()
    ecospy.EcosLib.set_log_level("warn")
    n = round(stop_time / step)
    identifier = f"{PLANT}::{SIGNAL}"
    try:
        sim = ecospy.EcosSimulation(ssp_path=str(ssp), step_size=step)
    except Exception as e:  # ecospy raises a bare Exception with Ecos' last error
        raise EngineRefused("ecos", str(e)) from e
    try:
        _check_applicable("ecos", ssp, name)
        acc = np.empty(n + 1)
        start = time.perf_counter()
        try:
            if not sim.init(parameter_set=name):
                raise EngineRefused("ecos", ecospy.EcosLib.get_last_error())
            acc[0] = sim.get_real(identifier)
            for k in range(n):
                sim.step(1)
                acc[k + 1] = sim.get_real(identifier)
        except EngineRefused:
            raise
        except Exception as e:
            raise EngineRefused("ecos", str(e)) from e
        wall = time.perf_counter() - start
        sim.terminate()
    finally:
        sim.free()
    return Run("ecos", np.arange(n + 1) * step, acc, wall, parameter_set=name)


def run_master(
    dist: str | Path, stop_time: float, step: float, name: str = NOMINAL
) -> Run:
    """Parameter set `name` of `dist/SeatSuspension.ssp` through the Table 4 pipeline (Python
    plant and road): SeatCab's road values make the scenario's road, SeatController's values
    its strategy and controller parameters, MRDamper's its damper start values."""
    from mrseat import catalogue, interface, sweep
    from mrseat.scenarios import Scenario

    dist = Path(dist)
    values = {
        k: v.python()
        for k, v in parameter_set(dist / "SeatSuspension.ssp", name).items()
    }
    road = {
        "road_speed": "speed",
        "road_seed": "seed",
        "road_class": "road_class",
        "road_rate": "road_rate",
    }
    fields: dict[str, object] = {}
    controller_values: dict[str, object] = {}
    damper_values: dict[str, object] = {}
    for (component, var), value in values.items():
        if component == PLANT:
            if var == "road_generator":
                if value is not True:
                    raise ValueError(
                        f"set {name!r}: the master runs the generated road only"
                    )
            elif var == "road_duration":
                if value < stop_time:
                    raise ValueError(f"set {name!r}: the road ends at {value} s")
            elif var in road:
                fields[road[var]] = value
            else:
                raise ValueError(
                    f"set {name!r}: the master has no counterpart of {PLANT}.{var}"
                )
        elif component == CONTROLLER:
            controller_values[var] = value
        elif component == DAMPER:
            damper_values[var] = value
        else:
            raise ValueError(f"set {name!r}: the master has no component {component}")
    controller = catalogue.read_catalogue(dist / interface.CONTROLLER_FILE)
    default = controller.parameter(catalogue.STRATEGY)
    strategy = controller_values.pop(
        catalogue.STRATEGY,
        next(i.name for i in default.items if str(i.value) == default.start),
    )
    scenario = Scenario(
        name=name,
        strategy=strategy,
        controller=controller_values,
        damper=damper_values,
        duration=stop_time,
        step=step,
        drop_first=0.0,  # `Run.rms` drops the start
        **fields,
    )
    result = sweep.simulate_scenario(
        scenario, dist / "MRDamper.fmu", dist / interface.CONTROLLER_FILE
    )
    table = result.table
    drop = min(DROP_FIRST, 0.5 * stop_time)
    pipeline = result.evaluate(drop)["rms_driver_acc"]
    return Run(
        "master", table["time"], table[SIGNAL], result.timing.wall_s, pipeline, name
    )


def run(
    engine: str,
    ssp: str | Path,
    stop_time: float,
    step: float,
    parameter_set: str = NOMINAL,
) -> Run:
    """`ssp` under `engine` with the parameter set of that name."""
    if engine == "fmpy":
        return run_fmpy(ssp, stop_time, step, parameter_set)
    if engine == "libcosim":
        return run_libcosim(ssp, stop_time, step, parameter_set)
    if engine == "ecos":
        return run_ecos(ssp, stop_time, step, parameter_set)
    if engine == "master":
        return run_master(Path(ssp).parent, stop_time, step, parameter_set)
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


def _compare(r: Run, reference: Run, step: float, n: int) -> dict[str, float]:
    ref = on_grid(reference, step, n)
    scale = float(np.sqrt(np.mean(ref**2)))
    diff = on_grid(r, step, n) - ref
    return {
        "wall_s": r.wall_s,
        "rms_driver_acc": r.rms(),
        "vs_master": r.rms() / reference.rms() - 1.0,
        "max_diff_over_rms": float(np.nanmax(np.abs(diff))) / scale,
    }


def agreement(dist: str | Path, stop_time: float, step: float) -> dict[str, object]:
    """`dist/SeatSuspension.ssp` under every engine: on the nominal set each engine's wall
    time, rms driver acceleration after `DROP_FIRST`, its difference from our master's and the
    largest pointwise difference relative to the master's rms, and the Table 4 pipeline's rms;
    then every other parameter set under every engine beside the master on the same set (an
    engine that cannot apply a set as written: its reason), with the change of the rms from the
    nominal set."""
    ssp = Path(dist) / "SeatSuspension.ssp"
    n = round(stop_time / step)
    runs = {e: run(e, ssp, stop_time, step) for e in ENGINES}
    master = runs["master"]
    engines = {name: _compare(r, master, step, n) for name, r in runs.items()}
    sets: dict[str, dict[str, object]] = {}
    for name in set_names(ssp):
        if name == NOMINAL:
            continue
        set_master = run("master", ssp, stop_time, step, name)
        rows: dict[str, object] = {}
        for e in ENGINES:
            try:
                r = set_master if e == "master" else run(e, ssp, stop_time, step, name)
            except EngineRefused as refused:
                rows[e] = {"refused": refused.reason}
                continue
            row = _compare(r, set_master, step, n)
            row["vs_nominal"] = r.rms() / runs[e].rms() - 1.0
            rows[e] = row
        sets[name] = {
            "values": {
                f"{c}.{v}": x.text for (c, v), x in parameter_set(ssp, name).items()
            },
            "engines": rows,
        }
    return {
        "ssp": str(ssp),
        "stop_time_s": stop_time,
        "step_s": step,
        "drop_first_s": DROP_FIRST,
        "engines": engines,
        "pipeline_rms_driver_acc": master.pipeline_rms,
        "nominal_values": {
            f"{c}.{v}": x.text for (c, v), x in parameter_set(ssp, NOMINAL).items()
        },
        "parameter_sets": sets,
    }


def main(argv: list[str] | None = None) -> int:
    import argparse
    import json

    parser = argparse.ArgumentParser(
        prog="python -m mrseat.ssp_engines",
        description="SeatSuspension.ssp under fmpy, libcosim, Ecos and our master (JSON)",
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
