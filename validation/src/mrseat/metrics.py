"""Ride-comfort and control metrics (docs/equations.md): ISO 2631-1 W_k weighting, rms, VDV, crest
factor, SEAT, comfort label, and helpers for the per-run statistics.

W_k (ISO 2631-1 Annex A) is ``H_h · H_l · H_t · H_s`` (band limiting high-pass ``f1`` and
low-pass ``f2``, acceleration-velocity transition ``f3, f4, Q4``, upward step ``f5, Q5, f6,
Q6``). `wk_magnitude` is the analog response. `wk_filter` is a time-domain filter without
warping error: it runs the bilinear-transform sections of `wk_sos` at an internal rate of at
least `INTERNAL_RATE` (the signal is band-limited-interpolated up by an integer factor and
the output taken back at the original instants), where the bilinear residual is below
0.03 % up to 80 Hz; the result follows the analog magnitude and phase.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from scipy import signal

from .checks import finite, positive

# ISO 2631-1 W_k parameters (Hz and quality factors).
WK_F1, WK_F2 = 0.4, 100.0
WK_Q1 = WK_Q2 = 1.0 / math.sqrt(2.0)
WK_F3 = WK_F4 = 12.5
WK_Q4 = 0.63
WK_F5, WK_Q5 = 2.37, 0.91
WK_F6, WK_Q6 = 3.35, 0.91

INTERNAL_RATE = 8000.0  # Hz, minimum rate at which `wk_filter` runs the sections
_INTERPOLATOR_REACH = 16  # input samples, > resample_poly's FIR half-length (10)

# ISO 2631-1 Annex C comfort reactions: (lower limit of the band in m/s², label). The
# standard's bands overlap (0.315-0.63, 0.5-1, 0.8-1.6, 1.25-2.5, > 2); in an overlap the
# more severe reaction is reported, i.e. each band starts at its lower limit. This matches
# the paper's reading (Sect. 5.2: > 0.8 "uncomfortable", 0.5-0.8 "fairly uncomfortable").
COMFORT_BANDS = (
    (0.0, "not uncomfortable"),
    (0.315, "a little uncomfortable"),
    (0.5, "fairly uncomfortable"),
    (0.8, "uncomfortable"),
    (1.25, "very uncomfortable"),
    (2.0, "extremely uncomfortable"),
)


def _wk_sections() -> list[tuple[np.ndarray, np.ndarray, float]]:
    """The four analog second-order sections ``(num, den, ω_ref)`` in rad/s (descending
    powers of s); ``ω_ref`` is where the section's bilinear transform is pre-warped."""
    w = [2.0 * math.pi * f for f in (WK_F1, WK_F2, WK_F3, WK_F4, WK_F5, WK_F6)]
    w1, w2, w3, w4, w5, w6 = w
    return [
        # H_h: s² / (s² + ω1 s / Q1 + ω1²)
        (np.array([1.0, 0.0, 0.0]), np.array([1.0, w1 / WK_Q1, w1**2]), w1),
        # H_l: ω2² / (s² + ω2 s / Q2 + ω2²)
        (np.array([w2**2]), np.array([1.0, w2 / WK_Q2, w2**2]), w2),
        # H_t: (1 + s/ω3) / (1 + s/(Q4 ω4) + s²/ω4²)
        (np.array([w4**2 / w3, w4**2]), np.array([1.0, w4 / WK_Q4, w4**2]), w4),
        # H_s: (s² + ω5 s / Q5 + ω5²) / (s² + ω6 s / Q6 + ω6²)
        (
            np.array([1.0, w5 / WK_Q5, w5**2]),
            np.array([1.0, w6 / WK_Q6, w6**2]),
            math.sqrt(w5 * w6),
        ),
    ]


def wk_zpk() -> tuple[np.ndarray, np.ndarray, float]:
    """Analog W_k as zeros, poles (rad/s) and gain."""
    num = np.array([1.0])
    den = np.array([1.0])
    for b, a, _ in _wk_sections():
        num, den = np.polymul(num, b), np.polymul(den, a)
    return signal.tf2zpk(num, den)


def wk_magnitude(f: np.ndarray | float) -> np.ndarray:
    """Analog ``|W_k(j 2π f)|`` at frequencies ``f`` (Hz)."""
    s = 2j * math.pi * np.asarray(f, dtype=float)
    h = np.ones_like(s)
    for b, a, _ in _wk_sections():
        h = h * np.polyval(b, s) / np.polyval(a, s)
    return np.abs(h)


def wk_sos(fs: float) -> np.ndarray:
    """Digital W_k at sampling rate ``fs`` (Hz) as second-order sections: each analog
    section by the bilinear transform pre-warped at its own corner frequency. Causal and
    usable as a streaming filter; its magnitude error grows as ``(f/fs)²`` (≈ 1.4 % at
    80 Hz for fs = 1 kHz, 0.35 % at 2 kHz); `wk_filter` avoids it."""
    return _wk_sos(positive("fs", fs)).copy()


@functools.lru_cache(maxsize=16)
def _wk_sos(fs: float) -> np.ndarray:
    """`wk_sos`, designed once per rate; shared, so only handed to code that reads it
    (`scipy.signal.sosfilt` wants it writable)."""
    rows = []
    for b, a, w_ref in _wk_sections():
        # Pre-warping: the bilinear map s = K (z-1)/(z+1) with K = ω_ref / tan(ω_ref / 2fs).
        if w_ref >= math.pi * fs:
            raise ValueError(f"fs = {fs:g} Hz is below twice a W_k corner frequency")
        k_fs = w_ref / (2.0 * math.tan(w_ref / (2.0 * fs)))
        bz, az = signal.bilinear(b, a, fs=k_fs)
        rows.append(np.concatenate([np.pad(bz, (3 - bz.size, 0)) / az[0], az / az[0]]))
    return np.array(rows)


def wk_filter(a: np.ndarray, fs: float) -> np.ndarray:
    """W_k-weighted acceleration of ``a`` (m/s², sampled at ``fs`` Hz), filter at rest at
    the first sample. Runs `wk_sos` at ``R·fs >= INTERNAL_RATE`` on the signal interpolated
    by the polyphase FIR of ``scipy.signal.resample_poly`` (zero phase), then keeps every
    R-th output sample. Drop the first seconds (high-pass transient at 0.4 Hz) before
    computing statistics."""
    return wk_filter_rows(_signal("a", a)[np.newaxis, :], fs)[0]


def wk_filter_rows(rows: np.ndarray, fs: float) -> np.ndarray:
    """`wk_filter` of every row of ``rows`` (signals × samples) at once: the same numbers as
    one call per row, in about three quarters of the time."""
    rows = np.asarray(rows, dtype=float)
    if rows.ndim != 2 or rows.shape[1] == 0 or not np.all(np.isfinite(rows)):
        raise ValueError(
            f"rows must be a finite non-empty 2-D array (signals × samples), got shape {rows.shape}"
        )
    fs = positive("fs", fs)
    ratio = max(1, math.ceil(INTERNAL_RATE / fs))
    if ratio == 1:
        return signal.sosfilt(_wk_sos(fs), rows, axis=1)
    # The interpolator reaches 10 input samples ahead; hold the last value there instead
    # of the zeros resample_poly would assume, so the record's end is not distorted.
    held = np.concatenate(
        [rows, np.repeat(rows[:, -1:], _INTERPOLATOR_REACH, axis=1)], axis=1
    )
    up = signal.resample_poly(held, ratio, 1, axis=1)
    out = signal.sosfilt(_wk_sos(fs * ratio), up, axis=1)
    return out[:, ::ratio][:, : rows.shape[1]].copy()


def rms(x: np.ndarray) -> float:
    x = _signal("x", x)
    return float(np.sqrt(np.mean(x**2)))


def peak(x: np.ndarray) -> float:
    """``max |x|``."""
    return float(np.max(np.abs(_signal("x", x))))


def rms_error(x: np.ndarray, reference: np.ndarray) -> float:
    """rms of ``x - reference`` (e.g. the force-tracking error ``F - F_demand``)."""
    x, reference = _signal("x", x), _signal("reference", reference)
    if x.shape != reference.shape:
        raise ValueError(
            f"x has shape {x.shape} but reference has shape {reference.shape}"
        )
    return rms(x - reference)


def weighted_rms(a: np.ndarray, fs: float) -> float:
    """ISO 2631-1 frequency-weighted rms ``a_w`` (m/s²) of the acceleration ``a``."""
    return rms(wk_filter(a, fs))


def vdv(a_w: np.ndarray, fs: float) -> float:
    """Vibration dose value ``(∫ a_w⁴ dt)^¼`` (m/s^1.75) of a weighted acceleration sampled
    at ``fs`` Hz (rectangle rule); not divided by the duration."""
    a_w = _signal("a_w", a_w)
    fs = positive("fs", fs)
    return float((np.sum(a_w**4) / fs) ** 0.25)


def crest_factor(a_w: np.ndarray) -> float:
    """Peak over rms of a weighted acceleration (ISO 2631-1 §6.2.1: basic method valid
    up to 9)."""
    value = rms(a_w)
    if value == 0.0:
        raise ValueError("crest factor is undefined for an all-zero signal")
    return peak(a_w) / value


def seat_value(a_seat: np.ndarray, a_floor: np.ndarray, fs: float) -> float:
    """SEAT (%) = ``100 · a_w,seat / a_w,floor`` with both accelerations W_k-weighted."""
    a_seat, a_floor = _signal("a_seat", a_seat), _signal("a_floor", a_floor)
    if a_seat.shape != a_floor.shape:
        raise ValueError(
            f"a_seat has shape {a_seat.shape} but a_floor has shape {a_floor.shape}"
        )
    floor = weighted_rms(a_floor, fs)
    if floor == 0.0:
        raise ValueError(
            "SEAT is undefined for a floor acceleration without weighted content"
        )
    return 100.0 * weighted_rms(a_seat, fs) / floor


def comfort_label(a_w: float) -> str:
    """ISO 2631-1 comfort reaction to a weighted rms ``a_w`` (m/s²); see `COMFORT_BANDS`."""
    value = finite("a_w", a_w)
    if value < 0.0:
        raise ValueError(f"a_w must be >= 0, got {a_w!r}")
    label = COMFORT_BANDS[0][1]
    for lower, name in COMFORT_BANDS:
        if value >= lower:
            label = name
    return label


def drop_initial(
    t: np.ndarray, x: np.ndarray, seconds: float
) -> tuple[np.ndarray, np.ndarray]:
    """``(t, x)`` without the samples before ``t[0] + seconds`` (start-up transient).
    ``x`` may have further axes; its first one runs along ``t``."""
    t = np.asarray(t, dtype=float)
    x = np.asarray(x)
    if (
        t.ndim != 1
        or t.size == 0
        or not np.all(np.isfinite(t))
        or np.any(np.diff(t) <= 0.0)
    ):
        raise ValueError("t must be a non-empty, finite, strictly increasing 1-D array")
    if x.shape[:1] != t.shape:
        raise ValueError(
            f"x has {x.shape[:1]} samples along its first axis but t has {t.size}"
        )
    seconds = finite("seconds", seconds)
    if seconds < 0.0:
        raise ValueError(f"seconds must be >= 0, got {seconds!r}")
    keep = t >= t[0] + seconds
    if not np.any(keep):
        raise ValueError(
            f"dropping {seconds:g} s leaves nothing of a {t[-1] - t[0]:g} s record"
        )
    return t[keep], x[keep]


def _signal(name: str, x: np.ndarray) -> np.ndarray:
    x = np.asarray(x, dtype=float)
    if x.ndim != 1 or x.size == 0:
        raise ValueError(f"{name} must be a non-empty 1-D array, got shape {x.shape}")
    if not np.all(np.isfinite(x)):
        raise ValueError(f"{name} contains NaN or Inf")
    return x
