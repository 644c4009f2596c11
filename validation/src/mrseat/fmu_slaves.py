"""The FMUs as components of the co-simulation master (`mrseat.cosim`): each FMU extracted
once per process, one instance per component through fmpy's `FMU2Slave`, the per-step FMI
calls on prebuilt ctypes arrays, and every failure an exception that names the FMU, the call,
the communication step and the FMU's last log messages.
"""

from __future__ import annotations

import contextlib
import ctypes
import shutil
import tempfile
import threading
import time
from collections import deque
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import fmpy
from fmpy import calloc, free
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2CoSimulation,
    fmi2False,
    fmi2True,
)
from fmpy.logging import addLoggerProxy

from . import scratch
from .interface import CONTROLLER_FILE, DAMPER_FILE

BUILD_HINT = "build it with `cargo run --release -p export`"

DAMPER_INPUTS = ("stroke", "stroke_velocity", "current")
DAMPER_OUTPUTS = ("force",)
CONTROLLER_INPUTS = (
    "seat_displacement",
    "seat_velocity",
    "seat_acceleration",
    "stroke",
    "stroke_velocity",
)
CONTROLLER_OUTPUTS = (
    "current",
    "force_demand",
    "disturbance_estimate",
    "force_command",
)
CAB_INPUT = "cab_acceleration"  # optional controller input: the cab floor accelerometer

_FMI_WARNING = 1
_STATUS = ("OK", "Warning", "Discard", "Error", "Fatal", "Pending")


class FmuLoadError(RuntimeError):
    """An FMU file that cannot be read, or lacks a variable of its contract."""


class MissingFmuError(FmuLoadError, FileNotFoundError):
    """The FMU file does not exist."""


class CosimError(RuntimeError):
    """An FMI call failed (or a component diverged) during a run: which call, at which
    communication step and time, and the FMU's last log messages."""

    def __init__(self, message: str, step: int, time_s: float) -> None:
        super().__init__(message)
        self.step = step
        self.time = time_s


# --------------------------------------------------------------------------- FMU images


@dataclass(frozen=True)
class FmuImage:
    """An FMU extracted once per process: its directory, model description and variables
    by name."""

    path: Path
    unzipdir: str
    model_description: object
    variables: Mapping[str, object]

    @property
    def identifier(self) -> str:
        return self.model_description.coSimulation.modelIdentifier

    def require(self, names: Sequence[str], what: str) -> None:
        missing = [n for n in names if n not in self.variables]
        if missing:
            raise FmuLoadError(
                f"{self.path} lacks the {what} variable(s) {', '.join(missing)} "
                f"of its contract"
            )

    def value_reference(self, name: str, kind: str = "Real") -> int:
        variable = self.variables.get(name)
        if variable is None:
            raise FmuLoadError(f"{self.path} has no variable {name!r}")
        if variable.type != kind:
            raise FmuLoadError(
                f"{self.path}: variable {name!r} is {variable.type}, expected {kind}"
            )
        return variable.valueReference


_IMAGES: dict[tuple[str, int, int], FmuImage] = {}
_IMAGES_LOCK = threading.Lock()
_LOAD_LOCK = threading.Lock()  # FMU2Slave() changes the working directory while loading


def load_fmu(path: str | Path) -> FmuImage:
    """The FMU at ``path``, extracted on first use in this process (again if the file
    changed) into its scratch directory (`mrseat.scratch`). A missing file raises `MissingFmuError`, an unreadable
    one `FmuLoadError`, both naming the file."""
    path = Path(path).resolve()
    try:
        st = path.stat()
    except FileNotFoundError:
        raise MissingFmuError(f"{path} not found: {BUILD_HINT}") from None
    if not path.is_file():
        raise FmuLoadError(f"{path} is not a file")
    key = (str(path), st.st_mtime_ns, st.st_size)
    with _IMAGES_LOCK:
        image = _IMAGES.get(key)
        # Extracted again when its folder went (a worker's directory goes with the worker).
        if image is None or not Path(image.unzipdir).is_dir():
            image = _extract(path)
            _IMAGES[key] = image
    return image


def _extract(path: Path) -> FmuImage:
    target = tempfile.mkdtemp(prefix=path.stem + "-", dir=scratch.directory())
    try:
        unzipdir = fmpy.extract(str(path), unzipdir=target)
        md = fmpy.read_model_description(unzipdir)
    except Exception as e:  # a zip or XML problem: say which file
        shutil.rmtree(target, ignore_errors=True)
        raise FmuLoadError(f"cannot read FMU {path}: {e}") from e
    if md.fmiVersion != "2.0" or md.coSimulation is None:
        raise FmuLoadError(f"{path} is not an FMI 2.0 Co-Simulation FMU")
    identifier = md.coSimulation.modelIdentifier
    binary = Path(
        unzipdir, "binaries", fmpy.platform, identifier + fmpy.sharedLibraryExtension
    )
    if not binary.is_file():
        raise FmuLoadError(
            f"{path} has no binary for this platform "
            f"(binaries/{fmpy.platform}/{binary.name})"
        )
    variables = {v.name: v for v in md.modelVariables}
    return FmuImage(path, unzipdir, md, variables)


def find_fmus(dist: str | Path) -> tuple[Path, Path | None]:
    """``(MRDamper.fmu, SeatController.fmu or None)`` in the directory ``dist``; the damper
    is required, the controller optional."""
    dist = Path(dist)
    damper = dist / DAMPER_FILE
    if not damper.is_file():
        raise MissingFmuError(f"{damper} not found: {BUILD_HINT}")
    controller = dist / CONTROLLER_FILE
    return damper, controller if controller.is_file() else None


# --------------------------------------------------------------------------- FMI calls


class CallTimer:
    """Accumulated wall time inside FMI calls (profiling mode)."""

    def __init__(self) -> None:
        self.seconds = 0.0
        self.calls = 0

    def wrap(self, fn: Callable) -> Callable:
        clock = time.perf_counter

        def timed(*args):
            start = clock()
            status = fn(*args)
            self.seconds += clock() - start
            self.calls += 1
            return status

        return timed


class _Port:
    """Prebuilt ctypes arrays for one group of Real variables."""

    __slots__ = ("n", "values", "vrs")

    def __init__(self, vrs: Sequence[int]) -> None:
        self.n = len(vrs)
        self.vrs = (ctypes.c_uint * self.n)(*vrs)
        self.values = (ctypes.c_double * self.n)()


class _Slave:
    """One FMU instance through `FMU2Slave`. Instantiation and set-up go through fmpy's
    wrappers; the per-step calls use the FMI functions of the loaded library directly on
    prebuilt ctypes arrays, and every status above Warning raises `CosimError`."""

    def __init__(
        self, image: FmuImage, instance_name: str, timer: CallTimer | None = None
    ) -> None:
        self.image = image
        self.name = instance_name
        self.log: deque[str] = deque(maxlen=8)
        self.time = 0.0
        self.step_size = 0.0
        self._initialized = False
        self._callbacks = self._make_callbacks()
        with _LOAD_LOCK:
            try:
                fmu = FMU2Slave(
                    guid=image.model_description.guid,
                    unzipDirectory=image.unzipdir,
                    modelIdentifier=image.identifier,
                    instanceName=instance_name,
                )
            except Exception as e:  # noqa: BLE001 - fmpy raises a bare Exception here
                raise FmuLoadError(f"{image.path}: {e}") from None
        fmu.callbacks = self._callbacks
        component = fmu.fmi2Instantiate(
            instance_name.encode(),
            fmi2CoSimulation,
            image.model_description.guid.encode(),
            Path(image.unzipdir, "resources").as_uri().encode(),
            ctypes.byref(self._callbacks),
            fmi2False,
            fmi2False,
        )
        if not component:
            fmu.freeLibrary()
            raise FmuLoadError(
                f"{image.path}: fmi2Instantiate failed{self._log_tail()}"
            )
        fmu.component = component
        self._fmu = fmu
        self._component = component
        real_call = [
            ctypes.c_void_p,
            ctypes.POINTER(ctypes.c_uint),
            ctypes.c_size_t,
            ctypes.POINTER(ctypes.c_double),
        ]
        signatures = {
            "fmi2SetReal": real_call,
            "fmi2GetReal": real_call,
            "fmi2DoStep": [
                ctypes.c_void_p,
                ctypes.c_double,
                ctypes.c_double,
                ctypes.c_int,
            ],
        }
        calls = []
        for fname, argtypes in signatures.items():
            fn = getattr(fmu.dll, fname)
            fn.argtypes = argtypes
            fn.restype = ctypes.c_int
            calls.append(fn if timer is None else timer.wrap(fn))
        self._set, self._get, self._do_step = calls

    def _make_callbacks(self) -> fmi2CallbackFunctions:
        log = self.log

        def logger(env, instance, status, category, message):
            label = _STATUS[status] if 0 <= status < len(_STATUS) else str(status)
            log.append(f"[{label}] {message.decode('utf-8', 'replace')}")

        callbacks = fmi2CallbackFunctions()
        callbacks.logger = fmi2CallbackLoggerTYPE(logger)
        callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(ctypes.byref(callbacks))  # formats the FMU's variadic messages
        return callbacks

    def _log_tail(self) -> str:
        return "; FMU log: " + " | ".join(self.log) if self.log else ""

    def fail(self, function: str, status: int) -> CosimError:
        label = _STATUS[status] if 0 <= status < len(_STATUS) else str(status)
        step = round(self.time / self.step_size) if self.step_size > 0.0 else 0
        return CosimError(
            f"{self.image.path.name} ({self.name}): {function} returned {label} at "
            f"communication step {step} (t = {self.time:.6g} s){self._log_tail()}",
            step,
            self.time,
        )

    def port(self, names: Sequence[str]) -> _Port:
        return _Port([self.image.value_reference(n) for n in names])

    def set_start_values(self, values: Mapping[str, object]) -> None:
        """Parameters and start values by name, each with its declared type."""
        fmu = self._fmu
        setters = {
            "Real": (fmu.setReal, float),
            "Integer": (fmu.setInteger, int),
            "Enumeration": (fmu.setInteger, int),
            "Boolean": (fmu.setBoolean, bool),
            "String": (fmu.setString, str),
        }
        for name, value in values.items():
            variable = self.image.variables.get(name)
            if variable is None:
                raise FmuLoadError(f"{self.image.path} has no variable {name!r}")
            setter, kind = setters[variable.type]
            try:
                setter([variable.valueReference], [kind(value)])
            except FMICallException:
                raise FmuLoadError(
                    f"{self.image.path}: setting {name} = {value!r} failed"
                    f"{self._log_tail()}"
                ) from None

    def enter_initialization(self, stop_time: float, step_size: float) -> None:
        self.step_size = step_size
        try:
            self._fmu.setupExperiment(startTime=0.0, stopTime=stop_time)
            self._fmu.enterInitializationMode()
        except FMICallException:
            raise FmuLoadError(
                f"{self.image.path}: setting up the experiment failed{self._log_tail()}"
            ) from None

    def exit_initialization(self) -> None:
        try:
            self._fmu.exitInitializationMode()
        except FMICallException:
            raise FmuLoadError(
                f"{self.image.path}: fmi2ExitInitializationMode failed{self._log_tail()}"
            ) from None
        self._initialized = True

    def set_real(self, port: _Port) -> None:
        status = self._set(self._component, port.vrs, port.n, port.values)
        if status > _FMI_WARNING:
            raise self.fail("fmi2SetReal", status)

    def get_real(self, port: _Port) -> None:
        status = self._get(self._component, port.vrs, port.n, port.values)
        if status > _FMI_WARNING:
            raise self.fail("fmi2GetReal", status)

    def do_step(self, t: float, h: float) -> None:
        status = self._do_step(self._component, t, h, fmi2True)
        if status > _FMI_WARNING:
            raise self.fail("fmi2DoStep", status)
        self.time = t + h

    def close(self) -> None:
        """Terminate (if initialised) and free the instance; safe after an error."""
        if self._component is None:
            return
        try:
            if self._initialized:
                # After an error the FMU may refuse to terminate; it is freed regardless.
                with contextlib.suppress(FMICallException):
                    self._fmu.terminate()
        finally:
            self._fmu.freeInstance()  # also unloads the library
            self._component = None


# --------------------------------------------------------------------------- components


class FmuDamper:
    """`MRDamper.fmu` as the damper of a run. ``parameters`` are start values by FMU name
    (e.g. ``{"tau": 0.01}``)."""

    def __init__(
        self,
        image: FmuImage,
        parameters: Mapping[str, object] | None = None,
        timer: CallTimer | None = None,
    ) -> None:
        image.require(DAMPER_INPUTS, "input")
        image.require(DAMPER_OUTPUTS, "output")
        self._slave = _Slave(image, "damper", timer)
        try:
            self._slave.set_start_values(parameters or {})
            self._motion = self._slave.port(DAMPER_INPUTS[:2])
            self._current = self._slave.port(DAMPER_INPUTS[2:])
            self._force = self._slave.port(DAMPER_OUTPUTS)
        except BaseException:
            self._slave.close()
            raise

    def start(self, stop_time: float, h: float, x: float, v: float, current: float):
        s = self._slave
        s.enter_initialization(stop_time, h)
        self._motion.values[0], self._motion.values[1] = x, v
        self._current.values[0] = current
        s.set_real(self._motion)
        s.set_real(self._current)
        s.exit_initialization()

    def force(self, x: float, v: float) -> float:
        """Set the stroke and its velocity at the present time; the force with the current
        held over the previous step."""
        values = self._motion.values
        values[0] = x
        values[1] = v
        self._slave.set_real(self._motion)
        self._slave.get_real(self._force)
        return self._force.values[0]

    def command(self, current: float) -> float:
        """Set the command for the next step; the force with it at the present time."""
        self._current.values[0] = current
        self._slave.set_real(self._current)
        self._slave.get_real(self._force)
        return self._force.values[0]

    def step(self, t: float, h: float) -> float:
        """Advance over ``[t, t + h]``; the force predicted at ``t + h``."""
        self._slave.do_step(t, h)
        self._slave.get_real(self._force)
        return self._force.values[0]

    def close(self) -> None:
        self._slave.close()


class FmuController:
    """`SeatController.fmu` as the controller of a run, with ``start_values`` by FMU name
    (the strategy's code among them; `mrseat.catalogue.Catalogue.start_values` makes them
    from a scenario's names)."""

    def __init__(
        self,
        image: FmuImage,
        start_values: Mapping[str, object],
        timer: CallTimer | None = None,
    ) -> None:
        image.require(CONTROLLER_INPUTS, "input")
        image.require(CONTROLLER_OUTPUTS, "output")
        if "strategy" not in start_values:
            raise ValueError("the controller's start values must set its strategy")
        self._slave = _Slave(image, "controller", timer)
        try:
            self._slave.set_start_values(start_values)
            self.has_cab_input = CAB_INPUT in image.variables
            inputs = CONTROLLER_INPUTS + ((CAB_INPUT,) if self.has_cab_input else ())
            self._inputs = self._slave.port(inputs)
            self._outputs = self._slave.port(CONTROLLER_OUTPUTS)
        except BaseException:
            self._slave.close()
            raise

    def start(self, stop_time: float, h: float) -> None:
        self._slave.enter_initialization(stop_time, h)
        self._slave.exit_initialization()

    def measure(
        self, z_s: float, v_s: float, a_s: float, x: float, v: float, a_c: float
    ) -> tuple[float, float, float, float]:
        """Set the measurements at the present time (the cab floor acceleration ``a_c``
        only where the FMU has that input); ``(current, force_demand,
        disturbance_estimate, force_command)`` for the next step."""
        u = self._inputs.values
        u[0], u[1], u[2], u[3], u[4] = z_s, v_s, a_s, x, v
        if self.has_cab_input:
            u[5] = a_c
        self._slave.set_real(self._inputs)
        self._slave.get_real(self._outputs)
        y = self._outputs.values
        return y[0], y[1], y[2], y[3]

    def step(self, t: float, h: float) -> None:
        self._slave.do_step(t, h)

    def close(self) -> None:
        self._slave.close()
