"""Seeded sensor noise and bias that the co-simulation master adds to what it feeds the
controller (issue 9 item 5; the plant and the recorded table stay exact).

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
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

G = 9.80665  # m/s² per g
ACCEL_NOISE_DENSITY = 75e-6 * G  # m/s²/√Hz, ADXL357 data sheet
ACCEL_BIAS = 0.75e-3 * G * 20.0  # m/s², ADXL357 0 g offset drift × 20 °C
STROKE_NOISE = 10e-6  # m standard deviation (assumed, see the module docstring)


@dataclass(frozen=True)
class SensorNoise:
    """The noise of one run, drawn from ``seed``: per step, the seat and cab accelerometers'
    noise plus bias (m/s²) and the stroke sensor's noise (m)."""

    seat_acceleration: np.ndarray
    cab_acceleration: np.ndarray
    stroke: np.ndarray

    @classmethod
    def draw(cls, seed: int, steps: int, step: float) -> SensorNoise:
        rng = np.random.default_rng([seed, 2631])  # 2631: this stream's own key
        sigma_a = ACCEL_NOISE_DENSITY * math.sqrt(0.5 / step)
        signs = rng.choice((-1.0, 1.0), size=2)
        seat = ACCEL_BIAS * signs[0] + sigma_a * rng.standard_normal(steps)
        cab = ACCEL_BIAS * signs[1] + sigma_a * rng.standard_normal(steps)
        stroke = STROKE_NOISE * rng.standard_normal(steps)
        return cls(seat, cab, stroke)


def filter_variances(step: float) -> dict[str, float]:
    """The noise variances of these sensors at the communication step ``step``, by the
    `SeatController.fmu` parameter that tells its Kalman filters (`r_a`: accelerometer,
    `r_stroke`: stroke sensor); the bias is left to the controller's high-pass."""
    return {
        "r_a": ACCEL_NOISE_DENSITY**2 * 0.5 / step,
        "r_stroke": STROKE_NOISE**2,
    }
