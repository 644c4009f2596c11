"""ISO 8608 random road profiles in the time domain, seeded (docs/equations.md, paper Sect. 5.2).

Displacement PSD (one-sided, spatial): ``G_d(n) = G_d(n0) (n / n0)^-w`` with
``n0 = 0.1 m⁻¹`` and waviness ``w = 2``; class ``k`` (A = 1 … H = 8) has the geometric-mean
level ``G_d(n0) = 4^(k-1) · 16e-6 m³`` (class bounds ×0.5 and ×2), e.g. D = 1024e-6 m³.

Two synthesis methods:

- ``'harmonic'``: ``z0(x) = Σ √(2 G_d(n_i) Δn) cos(2π n_i x + φ_i)`` with uniform random
  phases over ``[n_min, n_max]``; each harmonic carries the PSD integrated over its band, so
  the profile variance is exactly ``∫ G_d dn``. The harmonics lie on an FFT grid of a road at
  least ``4 / n_min`` long (so the lowest band is resolved), evaluated exactly by an inverse
  FFT and cropped to the requested length.
- ``'filtered'``: ``ż0 = -2π n00 v z0 + 2π n0 √(G_d(n0) v) w(t)`` (``n00 = n_min``), whose
  PSD is ``G_d(n0) n0² / (n² + n00²)``. ``w`` is white noise of unit ONE-sided intensity
  (autocorrelation ``δ(τ)/2``); the usual ``N(0, 1)/√dt`` samples have twice that and give
  twice the target PSD. The first-order filter is discretised exactly (Ornstein-Uhlenbeck
  transition) and started from its stationary distribution.

Either road is then shifted to start at 0, where the plant starts at rest (a constant shift changes
no PSD).

The rms about its mean of a class-D road is ``√(G_d(n0) n0² (1/n_min - 1/n_max))`` = 30.5 mm (harmonic,
0.011-10 m⁻¹) and ``√(π G_d(n0) n0² / (2 n00))`` = 38.2 mm (filtered, n00 = 0.011): the
low cut-off sets it.
"""

from __future__ import annotations

import argparse
import math
import numbers
from pathlib import Path
from typing import NamedTuple

import numpy as np
from scipy import fft, signal

from .checks import finite, positive

ROAD_CLASSES = "ABCDEFGH"
N0 = 0.1  # reference spatial frequency, 1/m
WAVINESS = 2.0
N_MIN_DEFAULT = 0.011  # 1/m; ISO 8608's lowest band edge, also n00 of the filtered form
# Harmonic upper cut-off, 1/m (0.1 m wavelength): shorter waves are averaged out by a tractor
# tyre's contact patch; a fixed cut-off keeps the road independent of the sampling rate.
N_MAX_DEFAULT = 10.0
METHODS = ("harmonic", "filtered")

# Default shock: a 50 mm high, 0.5 m long field obstacle (a ridge or clod a tractor wheel
# rolls over); at 1-2 m/s it lasts 0.50-0.25 s, i.e. it excites 2-4 Hz, between the cab
# and seat resonances of Table 3.
BUMP_HEIGHT = 0.05  # m
BUMP_LENGTH = 0.5  # m


class RoadProfile(NamedTuple):
    t: np.ndarray  # time, s
    z0: np.ndarray  # road displacement, m
    z0_dot: np.ndarray  # road displacement rate, m/s


def psd_level(road_class: str) -> float:
    """``G_d(n0)`` (m³) of an ISO 8608 class: ``4^(k-1) · 16e-6`` for A = 1 … H = 8."""
    return 16e-6 * 4.0 ** (_class_index(road_class) - 1)


def road_psd(n: np.ndarray | float, road_class: str) -> np.ndarray:
    """ISO 8608 displacement PSD ``G_d(n)`` (m³) at spatial frequencies ``n`` (1/m)."""
    n = np.asarray(n, dtype=float)
    if np.any(~np.isfinite(n)) or np.any(n <= 0.0):
        raise ValueError("spatial frequencies n must be finite and > 0")
    return psd_level(road_class) * (n / N0) ** (-WAVINESS)


def road_profile(
    road_class: str,
    speed: float,
    duration: float,
    fs: float,
    seed: int,
    method: str = "harmonic",
    n_min: float = N_MIN_DEFAULT,
    n_max: float | None = None,
) -> RoadProfile:
    """Road displacement under a wheel moving at ``speed`` (m/s), sampled at ``fs`` (Hz)
    over ``[0, duration]`` (s, both ends included, ``round(duration·fs) + 1`` samples).

    ``n_min`` (1/m) is the low cut-off (harmonic) or the filter's ``n00`` (filtered).
    ``n_max`` (1/m, harmonic only) defaults to ``min(N_MAX_DEFAULT, fs / (2 speed))``.
    The filtered form has no upper cut-off of its own: its content reaches the sampling
    limit, so it changes with ``fs`` (generate it once and interpolate for a finer-step
    run). ``z0_dot`` is exact for the harmonic method; the filtered profile is white-noise
    driven and not differentiable, so its ``z0_dot`` is the finite-difference slope
    ``np.gradient(z0, 1/fs)``.
    """
    g0 = psd_level(road_class)
    speed = positive("speed", speed)
    duration = positive("duration", duration)
    fs = positive("fs", fs)
    n_min = positive("n_min", n_min)
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral):
        raise TypeError(f"seed must be an integer, got {seed!r}")
    if seed < 0:
        raise ValueError(f"seed must be >= 0, got {seed!r}")
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    n_samples = round(duration * fs) + 1
    if n_samples < 2:
        raise ValueError(f"duration·fs = {duration * fs:g} gives fewer than 2 samples")
    nyquist = fs / (2.0 * speed)
    if n_min >= nyquist:
        raise ValueError(
            f"n_min = {n_min:g} 1/m must be below the sampling limit "
            f"fs/(2 speed) = {nyquist:g} 1/m"
        )
    rng = np.random.default_rng(seed)
    t = np.arange(n_samples) / fs
    if method == "harmonic":
        if n_max is None:
            n_max = min(N_MAX_DEFAULT, nyquist)
        n_max = positive("n_max", n_max)
        if not n_min < n_max <= nyquist:
            raise ValueError(
                f"n_max must satisfy n_min < n_max <= fs/(2 speed) = {nyquist:g} 1/m, "
                f"got {n_max!r}"
            )
        z0, z0_dot = _harmonic(g0, speed, fs, n_samples, n_min, n_max, rng)
    else:
        if n_max is not None:
            raise ValueError("n_max applies only to method='harmonic'")
        z0 = _filtered(g0, speed, fs, n_samples, n_min, rng)
        z0_dot = np.gradient(z0, 1.0 / fs)
    # Shifted to start at 0, where the plant starts at rest (a constant shift changes no PSD).
    return RoadProfile(t, z0 - z0[0], z0_dot)


def _harmonic(g0, speed, fs, n_samples, n_min, n_max, rng):
    dx = speed / fs
    n_fft = fft.next_fast_len(max(n_samples, math.ceil(4.0 / (n_min * dx))), real=True)
    dn = 1.0 / (n_fft * dx)
    k = np.arange(1, (n_fft + 1) // 2)  # strictly below the Nyquist bin
    n_k = k * dn
    lo = np.clip(n_k - dn / 2, n_min, n_max)
    hi = np.clip(n_k + dn / 2, n_min, n_max)
    # ∫ G_d dn over each harmonic's band (w = 2): G_d(n0) n0² (1/lo - 1/hi).
    variance = g0 * N0**2 * (1.0 / lo - 1.0 / hi)
    amplitude = np.sqrt(2.0 * variance)
    phase = rng.uniform(0.0, 2.0 * np.pi, k.size)
    # Σ A_k cos(2π n_k x_j + φ_k) = irfft(X) with X_k = (n_fft / 2) A_k e^{iφ_k}.
    spectrum = np.zeros(n_fft // 2 + 1, dtype=complex)
    spectrum[1 : k.size + 1] = 0.5 * n_fft * amplitude * np.exp(1j * phase)
    z0 = fft.irfft(spectrum, n_fft)[:n_samples]
    spectrum[1 : k.size + 1] *= 2j * np.pi * n_k * speed  # d/dt = v d/dx
    z0_dot = fft.irfft(spectrum, n_fft)[:n_samples]
    return z0, z0_dot


def _filtered(g0, speed, fs, n_samples, n00, rng):
    a = 2.0 * np.pi * n00 * speed
    b = 2.0 * np.pi * N0 * math.sqrt(g0 * speed)
    # ż = -a z + b w with E[w(t) w(t+τ)] = δ(τ)/2 (unit one-sided PSD):
    # exact step z_{k+1} = e^{-a dt} z_k + N(0, b² (1 - e^{-2a dt}) / (4a)),
    # stationary variance b² / (4a).
    decay = math.exp(-a / fs)
    step_std = b * math.sqrt(-math.expm1(-2.0 * a / fs) / (4.0 * a))
    z_start = rng.normal(0.0, b / math.sqrt(4.0 * a))
    innovations = rng.normal(0.0, step_std, n_samples - 1)
    rest, _ = signal.lfilter([1.0], [1.0, -decay], innovations, zi=[decay * z_start])
    return np.concatenate([[z_start], rest])


def bump(
    t: np.ndarray,
    speed: float,
    t_start: float,
    height: float = BUMP_HEIGHT,
    length: float = BUMP_LENGTH,
) -> tuple[np.ndarray, np.ndarray]:
    """Displacement and rate of a (1 - cos) bump: ``(H/2)(1 - cos(2π v (t - t0) / L))`` for
    ``t0 <= t <= t0 + L/v``, zero elsewhere. A negative ``height`` makes a pothole."""
    t = _time_axis(t)
    speed = positive("speed", speed)
    length = positive("length", length)
    height = finite("height", height)
    t_start = finite("t_start", t_start)
    t_end = t_start + length / speed
    if t_start < t[0] or t_end > t[-1]:
        raise ValueError(
            f"bump [{t_start:g}, {t_end:g}] s lies outside the time span [{t[0]:g}, {t[-1]:g}] s"
        )
    on = (t >= t_start) & (t <= t_end)
    arg = 2.0 * np.pi * speed * (t[on] - t_start) / length
    z = np.zeros_like(t)
    z_dot = np.zeros_like(t)
    z[on] = 0.5 * height * (1.0 - np.cos(arg))
    z_dot[on] = 0.5 * height * (2.0 * np.pi * speed / length) * np.sin(arg)
    return z, z_dot


def add_bump(
    t: np.ndarray,
    z0: np.ndarray,
    speed: float,
    t_start: float,
    height: float = BUMP_HEIGHT,
    length: float = BUMP_LENGTH,
) -> np.ndarray:
    """``z0`` with a `bump` added (shock variant of the road)."""
    z0 = np.asarray(z0, dtype=float)
    if z0.shape != np.shape(t):
        raise ValueError(f"z0 has shape {z0.shape} but t has shape {np.shape(t)}")
    return z0 + bump(t, speed, t_start, height, length)[0]


def _class_index(road_class: str) -> int:
    if not isinstance(road_class, str):
        raise TypeError(f"road_class must be a string (A-H), got {road_class!r}")
    if len(road_class) != 1 or road_class.upper() not in ROAD_CLASSES:
        raise ValueError(
            f"road_class must be one ISO 8608 class letter A-H, got {road_class!r}"
        )
    return ROAD_CLASSES.index(road_class.upper()) + 1


def _time_axis(t: np.ndarray) -> np.ndarray:
    t = np.asarray(t, dtype=float)
    if (
        t.ndim != 1
        or t.size < 2
        or not np.all(np.isfinite(t))
        or np.any(np.diff(t) <= 0.0)
    ):
        raise ValueError(
            "t must be a finite, strictly increasing 1-D array of at least 2 samples"
        )
    return t


def write_road_file(
    path,
    road_class: str,
    speed: float,
    duration: float,
    fs: float,
    seed: int,
    method: str = "harmonic",
    bump_start: float | None = None,
    bump_height: float = BUMP_HEIGHT,
    bump_length: float = BUMP_LENGTH,
):
    """Write `road_profile` (plus an `add_bump` starting at ``bump_start`` s, if given) as a
    CSV file ``time,z0`` (s, m), every value round-trip exact (``%.17g``): the road series
    the native master (validation/native-master) reads. Returns the path."""
    profile = road_profile(road_class, speed, duration, fs, seed, method)
    z0 = profile.z0
    if bump_start is not None:
        z0 = add_bump(profile.t, z0, speed, bump_start, bump_height, bump_length)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savetxt(
        path,
        np.column_stack([profile.t, z0]),
        delimiter=",",
        header="time,z0",
        comments="",
        fmt="%.17g",
    )
    return path


def main(argv=None) -> None:
    """``python -m mrseat.roads OUT --class D --speed 1 --duration 30 --fs 1000 --seed 0
    [--method harmonic|filtered] [--bump-start T [--bump-height H] [--bump-length L]]``."""
    p = argparse.ArgumentParser(
        prog="python -m mrseat.roads", description=write_road_file.__doc__
    )
    p.add_argument("out")
    p.add_argument("--class", dest="road_class", default="D")
    p.add_argument("--speed", type=float, required=True, help="m/s")
    p.add_argument("--duration", type=float, required=True, help="s")
    p.add_argument("--fs", type=float, default=1000.0, help="sampling rate, Hz")
    p.add_argument("--seed", type=int, required=True)
    p.add_argument("--method", choices=METHODS, default="harmonic")
    p.add_argument("--bump-start", type=float, default=None, help="s")
    p.add_argument("--bump-height", type=float, default=BUMP_HEIGHT, help="m")
    p.add_argument("--bump-length", type=float, default=BUMP_LENGTH, help="m")
    a = p.parse_args(argv)
    out = write_road_file(
        a.out,
        a.road_class,
        a.speed,
        a.duration,
        a.fs,
        a.seed,
        a.method,
        a.bump_start,
        a.bump_height,
        a.bump_length,
    )
    print(out)


if __name__ == "__main__":
    main()
