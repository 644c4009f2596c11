"""ISO 2631-1 W_k weighting against the standard's table, and the metrics on signals with
known answers."""

import math

import numpy as np
import pytest
from mrseat.metrics import (
    comfort_label,
    crest_factor,
    drop_initial,
    peak,
    rms,
    rms_error,
    seat_value,
    vdv,
    weighted_rms,
    wk_filter,
    wk_filter_rows,
    wk_magnitude,
    wk_sos,
    wk_zpk,
)
from scipy import signal

# ISO 2631-1:1997 Table 3, W_k (factor, not ×1000) at the nominal 1/3-octave frequencies.
WK_TABLE = {
    0.5: 0.418, 0.63: 0.459, 0.8: 0.477, 1.0: 0.482, 1.25: 0.484, 1.6: 0.494,
    2.0: 0.531, 2.5: 0.631, 3.15: 0.804, 4.0: 0.967, 5.0: 1.039, 6.3: 1.054,
    8.0: 1.036, 10.0: 0.988, 12.5: 0.902, 16.0: 0.768, 20.0: 0.636, 25.0: 0.513,
    31.5: 0.405, 40.0: 0.314, 50.0: 0.246, 63.0: 0.186, 80.0: 0.132,
}  # fmt: skip
F_TABLE = np.array(list(WK_TABLE))
W_TABLE = np.array(list(WK_TABLE.values()))


def test_analog_wk_matches_iso_table():
    dev = wk_magnitude(F_TABLE) / W_TABLE - 1.0
    assert np.max(np.abs(dev)) < 0.02, dict(
        zip(F_TABLE, np.round(100 * dev, 2), strict=True)
    )


def test_zpk_is_the_same_filter():
    z, p, k = wk_zpk()
    _, h = signal.freqs_zpk(z, p, k, worN=2 * np.pi * F_TABLE)
    assert np.allclose(np.abs(h), wk_magnitude(F_TABLE), rtol=1e-12)
    assert np.all(np.real(p) < 0.0)


def _sine_response(fs, f_hz):
    """Complex steady-state gain of `wk_filter` for a unit sine at ``f_hz``."""
    settle = 12.0  # s; the slowest W_k pole decays as exp(-1.78 t)
    periods = max(4, math.ceil(2.0 * f_hz))
    t = np.arange(round((settle + periods / f_hz) * fs)) / fs
    y = wk_filter(np.sin(2 * np.pi * f_hz * t), fs)
    keep = t >= t[-1] - periods / f_hz + 0.5 / fs
    w = 2 * np.pi * f_hz
    basis = np.stack([np.cos(w * t[keep]), np.sin(w * t[keep])], axis=1)
    (c, s), *_ = np.linalg.lstsq(basis, y[keep], rcond=None)
    return (c - 1j * s) / -1j


@pytest.mark.parametrize("fs", [1000.0, 500.0])
def test_digital_wk_matches_iso_table_and_analog(fs):
    z, p, k = wk_zpk()
    _, analog = signal.freqs_zpk(z, p, k, worN=2 * np.pi * F_TABLE)
    got = np.array([_sine_response(fs, f) for f in F_TABLE])
    table_dev = np.abs(got) / W_TABLE - 1.0
    assert np.max(np.abs(table_dev)) < 0.02
    assert np.max(np.abs(np.abs(got) / np.abs(analog) - 1.0)) < 2e-3
    assert np.max(np.abs(np.angle(got / analog))) < 2e-3


def test_sections_close_to_analog():
    z, p, k = wk_zpk()
    _, analog = signal.freqs_zpk(z, p, k, worN=2 * np.pi * F_TABLE)
    for fs, tol in [(8000.0, 3e-4), (1000.0, 0.015)]:
        _, digital = signal.sosfreqz(wk_sos(fs), worN=F_TABLE, fs=fs)
        assert np.max(np.abs(np.abs(digital) / np.abs(analog) - 1.0)) < tol
    with pytest.raises(ValueError, match="fs"):
        wk_sos(150.0)


def test_weighting_removes_dc_and_scales_a_sine():
    fs = 1000.0
    t = np.arange(30_000) / fs
    assert rms(drop_initial(t, wk_filter(np.full_like(t, 9.81), fs), 20.0)[1]) < 1e-6
    a = 2.0 * np.sin(2 * np.pi * 6.3 * t)
    _, a_w = drop_initial(t, wk_filter(a, fs), 15.0)
    assert rms(a_w) == pytest.approx(2.0 / math.sqrt(2) * wk_magnitude(6.3), rel=1e-3)
    assert weighted_rms(a, fs) == pytest.approx(rms(wk_filter(a, fs)))


def test_rows_filter_as_one_call_per_signal():
    # The matrix's metrics filter three signals in one call: the same numbers, bit for bit,
    # at the rates that interpolate (1 kHz, 500 Hz) and at one that does not (8 kHz); the
    # shared sections are not the caller's to change.
    rng = np.random.default_rng(3)
    for fs in (1000.0, 500.0, 8000.0):
        rows = rng.standard_normal((3, 4_000))
        together = wk_filter_rows(rows, fs)
        assert together.shape == rows.shape
        for row, out in zip(rows, together, strict=True):
            assert np.array_equal(out, wk_filter(row, fs))
    sos = wk_sos(1000.0)
    sos[:] = 0.0
    assert np.array_equal(wk_sos(1000.0), wk_sos(1000.0)) and wk_sos(1000.0).any()
    with pytest.raises(ValueError, match="finite non-empty 2-D"):
        wk_filter_rows(np.array([[0.0, np.nan]]), 1000.0)


def test_sine_rms_peak_and_crest_factor():
    fs, f = 1000.0, 2.5  # 400 samples per period: the samples hit the crests
    t = np.arange(4000) / fs
    x = 0.7 * np.sin(2 * np.pi * f * t)
    assert rms(x) == pytest.approx(0.7 / math.sqrt(2), rel=1e-12)
    assert peak(x) == pytest.approx(0.7, rel=1e-12)
    assert crest_factor(x) == pytest.approx(math.sqrt(2), rel=1e-12)
    square = np.sign(np.sin(2 * np.pi * f * t + 0.1))
    assert crest_factor(square) == pytest.approx(1.0)


def test_vdv_of_a_sine():
    # ∫₀ᵀ (A sin ωt)⁴ dt = 3 A⁴ T / 8 over whole periods.
    fs, f, amplitude, duration = 1000.0, 4.0, 1.3, 10.0
    t = np.arange(round(duration * fs)) / fs
    x = amplitude * np.sin(2 * np.pi * f * t)
    assert vdv(x, fs) == pytest.approx(
        amplitude * (3 * duration / 8) ** 0.25, rel=1e-12
    )
    # Not normalised by T: four times the duration multiplies it by 4^(1/4) = √2.
    t4 = np.arange(round(4 * duration * fs)) / fs
    x4 = amplitude * np.sin(2 * np.pi * f * t4)
    assert vdv(x4, fs) == pytest.approx(math.sqrt(2) * vdv(x, fs), rel=1e-12)


def test_seat_value():
    fs = 1000.0
    rng = np.random.default_rng(0)
    floor = rng.normal(0.0, 1.0, 20_000)
    assert seat_value(floor, floor, fs) == pytest.approx(100.0, rel=1e-12)
    assert seat_value(0.4 * floor, floor, fs) == pytest.approx(40.0, rel=1e-12)
    with pytest.raises(ValueError, match="floor"):
        seat_value(floor, np.zeros_like(floor), fs)


def test_rms_error():
    a = np.array([1.0, 2.0, 3.0, 4.0])
    assert rms_error(a, a) == 0.0
    assert rms_error(a + 3.0, a) == pytest.approx(3.0)
    with pytest.raises(ValueError, match="shape"):
        rms_error(a, a[:3])


@pytest.mark.parametrize(
    ("a_w", "label"),
    [
        (0.0, "not uncomfortable"),
        (0.314, "not uncomfortable"),
        (0.315, "a little uncomfortable"),
        (0.45, "a little uncomfortable"),
        (0.55, "fairly uncomfortable"),  # 0.5-0.63 overlap: the more severe label
        (0.734, "fairly uncomfortable"),
        (0.877, "uncomfortable"),  # 0.8-1.0 overlap
        (1.3, "very uncomfortable"),  # 1.25-1.6 overlap
        (2.2, "extremely uncomfortable"),  # 2.0-2.5 overlap
        (10.0, "extremely uncomfortable"),
    ],
)
def test_comfort_label(a_w, label):
    assert comfort_label(a_w) == label


def test_drop_initial():
    t = np.arange(0, 1001) / 100.0  # 0-10 s
    x = np.stack([t, -t], axis=1)
    t2, x2 = drop_initial(t, x, 2.0)
    assert t2[0] == pytest.approx(2.0) and t2[-1] == 10.0
    assert x2.shape == (801, 2) and np.array_equal(x2[:, 0], t2)
    t3, _ = drop_initial(t, t, 0.0)
    assert t3.size == t.size
    with pytest.raises(ValueError, match="leaves nothing"):
        drop_initial(t, t, 11.0)
    with pytest.raises(ValueError, match="seconds"):
        drop_initial(t, t, -1.0)
    with pytest.raises(ValueError, match="samples"):
        drop_initial(t, t[:-1], 1.0)


def test_bad_input():
    with pytest.raises(ValueError, match="NaN"):
        rms(np.array([1.0, np.nan]))
    with pytest.raises(ValueError, match="1-D"):
        rms(np.array([]))
    with pytest.raises(ValueError, match="fs"):
        vdv(np.ones(10), 0.0)
    with pytest.raises(ValueError, match="fs"):
        wk_filter(np.ones(10), -1.0)
    with pytest.raises(ValueError, match="all-zero"):
        crest_factor(np.zeros(10))
    with pytest.raises(ValueError, match="a_w"):
        comfort_label(-0.1)
    with pytest.raises(ValueError, match="a_w"):
        comfort_label(float("nan"))
    with pytest.raises(TypeError, match="a_w"):
        comfort_label("0.5")
