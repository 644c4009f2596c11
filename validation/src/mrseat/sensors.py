"""Seeded sensor noise and bias that the co-simulation master adds to what it feeds the
controller (the plant and the recorded table stay exact).

Accelerometers (seat and cab floor, one part each): Analog Devices ADXL357 (low-noise 3-axis
MEMS accelerometer), data sheet Rev. A: noise spectral density 75 µg/√Hz (all axes), 0 g
offset against temperature 0.75 mg/°C maximum. Per communication step ``h`` the white noise
has the standard deviation ``75 µg/√Hz · √(1/(2h))`` (its band up to the Nyquist frequency:
0.0164 m/s² at 1 ms). The bias is the offset drift over a 20 °C departure from the
calibration temperature, 0.75 mg/°C · 20 °C = 15 mg = 0.147 m/s², constant over a run, its
sign drawn from the seed (independently for each accelerometer).

Stroke sensor (LVDT or magnetostrictive): white noise of 10 µm standard deviation. This figure
is our assumption for a signal-conditioned output, not taken from a data sheet (an LVDT's
resolution is set by its conditioner's noise); it is the one figure here still to be checked
against a named part.

``python -m mrseat.sensors --trainer-args`` prints the policy trainer's options for these
sensors at the default communication step (``train mpc-anfis --sensors realistic ...``).
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from . import interface

G = 9.80665  # m/s² per g
ACCEL_NOISE_DENSITY = 75e-6 * G  # m/s²/√Hz, ADXL357 data sheet
ACCEL_BIAS = 0.75e-3 * G * 20.0  # m/s², ADXL357 0 g offset drift × 20 °C
STROKE_NOISE = 10e-6  # m standard deviation (assumed, see the module docstring)


#: The key of the noise stream in its seed sequence: ``default_rng([seed, STREAM])``.
STREAM = 2631


def _normals(rng: np.random.Generator, n: int) -> np.ndarray:
    """``n`` standard normals, each by Box–Muller from two uniforms of ``rng`` (the stream the
    native master draws too: `validation/native-master/src/noise.rs`)."""
    u = rng.random(2 * n)
    return np.sqrt(-2.0 * np.log1p(-u[0::2])) * np.cos(2 * np.pi * u[1::2])


@dataclass(frozen=True)
class SensorNoise:
    """The noise of one run, drawn from ``seed``: per step, the seat and cab accelerometers'
    noise plus bias (m/s²) and the stroke sensor's noise (m). The stream: two uniforms for
    the bias signs (below 0.5: negative), then the seat's, the cab's and the stroke's normals
    (`_normals`)."""

    seat_acceleration: np.ndarray
    cab_acceleration: np.ndarray
    stroke: np.ndarray

    @classmethod
    def draw(cls, seed: int, steps: int, step: float) -> SensorNoise:
        levels = noise_levels(step)
        rng = np.random.default_rng([seed, STREAM])
        signs = np.where(rng.random(2) < 0.5, -1.0, 1.0)
        sigma_a, bias = levels["acceleration_sigma"], levels["acceleration_bias"]
        seat = bias * signs[0] + sigma_a * _normals(rng, steps)
        cab = bias * signs[1] + sigma_a * _normals(rng, steps)
        stroke = levels["stroke_sigma"] * _normals(rng, steps)
        return cls(seat, cab, stroke)


def noise_levels(step: float) -> dict[str, float]:
    """The levels at the communication step ``step``: the accelerometers' noise standard
    deviation per step and bias (m/s²), the stroke sensor's standard deviation (m)."""
    return {
        "acceleration_sigma": ACCEL_NOISE_DENSITY * math.sqrt(0.5 / step),
        "acceleration_bias": ACCEL_BIAS,
        "stroke_sigma": STROKE_NOISE,
    }


def filter_variances(step: float) -> dict[str, float]:
    """The noise variances of these sensors at the communication step ``step``, by the
    `SeatController.fmu` parameter that tells its Kalman filters (`r_a`: accelerometer,
    `r_stroke`: stroke sensor); the bias is left to the controller's high-pass."""
    return {
        "r_a": ACCEL_NOISE_DENSITY**2 * 0.5 / step,
        "r_stroke": STROKE_NOISE**2,
    }


def trainer_args(step: float = interface.DEFAULT_STEP) -> list[str]:
    """The options of ``train mpc-anfis`` that tell a realistic policy's filter these sensors'
    noise variances (`filter_variances`)."""
    v = filter_variances(step)
    return ["--r-a", repr(v["r_a"]), "--r-stroke", repr(v["r_stroke"])]


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m mrseat.sensors", description=__doc__)
    p.add_argument(
        "--trainer-args",
        action="store_true",
        required=True,
        help="print the policy trainer's options for these sensors",
    )
    p.parse_args(argv)
    print(" ".join(trainer_args()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
