"""What the co-simulation master takes and gives, free of fmpy (the scenarios and the report
use it without loading an FMU): the sampled road, the coupling settings, the file names of
the FMUs, and the columns of a run's table and its metrics (one list for `mrseat.cosim`,
`mrseat.sweep` and `mrseat.report`)."""

import json
from dataclasses import dataclass
from importlib import resources

import numpy as np

DEFAULT_STEP = 1e-3  # s
FORCE_HOLDS = ("trapezoid", "zoh")
DAMPER_FILE = "MRDamper.fmu"
CONTROLLER_FILE = "SeatController.fmu"
#: The controller's modelDescription.xml in a sweep's output (the catalogue the runs used).
CONTROLLER_DESCRIPTION = "SeatController.modelDescription.xml"
#: The controller's strategy table (`resources/strategies.json` of the FMU: each strategy's code,
#: item name, short label, family and description) in a sweep's output.
CONTROLLER_STRATEGIES = "SeatController.strategies.json"
STRATEGIES_RESOURCE = "resources/strategies.json"
#: Columns of a run's table (SI units: s, m, m/s², m/s, A, N): `columns.json`, the one list the
#: fmpy master, the native master (which reads it at build time) and the report share.
COLUMNS = tuple(
    json.loads(resources.files("mrseat").joinpath("columns.json").read_text("utf-8"))
)
#: Keys of a run's metrics, in the order of the sweep's CSV.
METRICS = (
    "rms_driver_acc",
    "rms_seat_acc",
    "wk_rms_driver",
    "wk_rms_seat",
    "wk_rms_cab",
    "vdv_driver",
    "crest_driver",
    "seat_pct",
    "rms_stroke",
    "peak_stroke",
    "rms_current",
    "rms_force",
    "rms_force_error",
    "clipped_share",
    "comfort",
)
#: The metrics that are numbers (the others are labels).
NUMERIC_METRICS = tuple(m for m in METRICS if m != "comfort")


@dataclass(frozen=True)
class RoadSamples:
    """Road displacement ``z0`` (m) sampled at times ``t`` (s); the master evaluates it
    linearly between samples, so a road sampled once serves any communication step."""

    t: np.ndarray
    z0: np.ndarray

    def __post_init__(self) -> None:
        t = np.asarray(self.t, dtype=float)
        z0 = np.asarray(self.z0, dtype=float)
        if t.ndim != 1 or t.size < 2 or z0.shape != t.shape:
            raise ValueError(
                f"road t and z0 must be 1-D arrays of the same length >= 2, got "
                f"{t.shape} and {z0.shape}"
            )
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(z0))):
            raise ValueError("road t and z0 must be finite")
        if np.any(np.diff(t) <= 0.0):
            raise ValueError("road t must be strictly increasing")
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "z0", z0)

    def at(self, times: np.ndarray) -> np.ndarray:
        times = np.asarray(times, dtype=float)
        span = self.t[-1] - self.t[0]
        if (
            times.min() < self.t[0] - 1e-9 * span
            or times.max() > self.t[-1] + 1e-9 * span
        ):
            raise ValueError(
                f"times [{times.min():g}, {times.max():g}] s leave the road's span "
                f"[{self.t[0]:g}, {self.t[-1]:g}] s"
            )
        return np.interp(times, self.t, self.z0)
