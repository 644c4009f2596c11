"""ISO 8608 road synthesis: PSD against G_d(n), class-D rms, seeding, bump, bad input."""

import itertools
import math

import numpy as np
import pytest
from mrseat.roads import (
    BUMP_HEIGHT,
    BUMP_LENGTH,
    METHODS,
    N0,
    N_MAX_DEFAULT,
    add_bump,
    bump,
    psd_level,
    road_profile,
    road_psd,
)
from scipy import signal

# 20 bands of 1/3 octave spanning 0.05-5 1/m.
BAND_EDGES = np.geomspace(0.05, 5.0, 21)


def band_psd_ratios(z0, speed, fs):
    """Welch PSD of the road converted to space (n = f/v, G_d = v G_f), integrated over
    each 1/3-octave band and divided by the integral of the ISO 8608 target."""
    f, g_time = signal.welch(z0, fs=fs, nperseg=2**15)
    n, g_space = f / speed, g_time * speed
    ratios = []
    for lo, hi in itertools.pairwise(BAND_EDGES):
        band = (n >= lo) & (n < hi)
        assert np.count_nonzero(band) >= 3
        ratios.append(g_space[band].sum() / road_psd(n[band], "D").sum())
    return np.array(ratios)


def test_class_levels():
    assert psd_level("D") == pytest.approx(1024e-6, rel=1e-15)
    levels = [psd_level(c) for c in "ABCDEFGH"]
    assert levels[0] == pytest.approx(16e-6)
    assert np.allclose(np.diff(np.log(levels)), math.log(4.0))
    assert road_psd(N0, "D") == pytest.approx(1024e-6)
    assert road_psd(2 * N0, "D") == pytest.approx(1024e-6 / 4)  # waviness 2
    assert psd_level("d") == psd_level("D")


# Filtered noise needs a longer road than the harmonic sum (whose amplitudes are
# deterministic) to bring the estimator scatter in the lowest band well below 15 %.
@pytest.mark.parametrize(
    ("method", "speed", "length", "seed"),
    [
        ("harmonic", 1.0, 20_000.0, 11),
        ("harmonic", 2.0, 20_000.0, 12),
        ("filtered", 1.0, 60_000.0, 13),
        ("filtered", 2.0, 60_000.0, 14),
    ],
)
def test_psd_matches_iso8608_in_third_octave_bands(method, speed, length, seed):
    fs = 100.0 * speed  # 0.01 m spacing: spatial Nyquist 50 1/m
    road = road_profile("D", speed, length / speed, fs, seed, method=method)
    ratios = band_psd_ratios(road.z0, speed, fs)
    assert np.all(np.abs(ratios - 1.0) < 0.15), np.round(100 * (ratios - 1.0), 1)


@pytest.mark.parametrize(
    ("method", "expected_mm"),
    [
        (
            "harmonic",
            1e3 * math.sqrt(1024e-6 * N0**2 * (1 / 0.011 - 1 / N_MAX_DEFAULT)),
        ),
        ("filtered", 1e3 * math.sqrt(math.pi * 1024e-6 * N0**2 / (2 * 0.011))),
    ],
)
def test_class_d_rms(method, expected_mm):
    road = road_profile("D", 1.0, 40_000.0, 100.0, 5, method=method)
    rms_mm = 1e3 * np.std(road.z0)  # about the mean: the road is shifted to start at 0
    assert 30.0 <= expected_mm <= 38.5
    assert rms_mm == pytest.approx(expected_mm, rel=0.06)


@pytest.mark.parametrize("method", METHODS)
def test_starts_at_the_plants_rest(method):
    road = road_profile("D", 1.0, 30.0, 1000.0, 0, method=method)
    assert road.z0[0] == 0.0
    assert np.std(road.z0) > 0.005


def test_harmonic_rate_is_the_derivative():
    road = road_profile("C", 1.5, 20.0, 2000.0, 3)  # content up to 10 1/m = 15 Hz
    dt = road.t[1] - road.t[0]
    central = (road.z0[2:] - road.z0[:-2]) / (2 * dt)
    scale = np.sqrt(np.mean(road.z0_dot**2))
    assert np.max(np.abs(central - road.z0_dot[1:-1])) < 0.02 * scale


@pytest.mark.parametrize(("n_min", "n_max"), [(0.05, 2.0), (0.011, None)])
def test_harmonic_band_limits(n_min, n_max):
    speed, fs = 1.0, 200.0
    road = road_profile("D", speed, 2_000.0, fs, 9, n_min=n_min, n_max=n_max)
    upper = N_MAX_DEFAULT if n_max is None else n_max
    f, g = signal.welch(road.z0, fs=fs, nperseg=2**14)
    n = f / speed
    inside = (n > 2 * n_min) & (n < 0.9 * upper)
    outside = n > 1.1 * upper
    assert np.max(g[outside]) < 1e-6 * np.min(g[inside])


def test_seed_reproducibility():
    for method in ("harmonic", "filtered"):
        a = road_profile("D", 2.0, 10.0, 500.0, 42, method=method)
        b = road_profile("D", 2.0, 10.0, 500.0, 42, method=method)
        c = road_profile("D", 2.0, 10.0, 500.0, 43, method=method)
        assert np.array_equal(a.z0, b.z0) and np.array_equal(a.z0_dot, b.z0_dot)
        assert not np.allclose(a.z0, c.z0)


def test_time_axis():
    road = road_profile("B", 1.0, 2.5, 1000.0, 0)
    assert road.t.size == road.z0.size == road.z0_dot.size == 2501
    assert road.t[0] == 0.0 and road.t[-1] == pytest.approx(2.5)


def test_bump_shape_and_defaults():
    assert (BUMP_HEIGHT, BUMP_LENGTH) == (0.05, 0.5)
    t = np.arange(0, 3001) / 1000.0
    speed = 2.0
    z, z_dot = bump(t, speed, 1.0)
    on = (t >= 1.0) & (t <= 1.25)
    assert np.all(z[~on] == 0.0)
    assert np.max(z) == pytest.approx(BUMP_HEIGHT)
    assert t[np.argmax(z)] == pytest.approx(1.125)
    assert np.allclose(np.gradient(z, t)[on][2:-2], z_dot[on][2:-2], atol=2e-3)
    base = np.full_like(t, 0.01)
    assert np.allclose(add_bump(t, base, speed, 1.0) - base, z)
    pothole, _ = bump(t, 1.0, 0.5, height=-0.03, length=0.8)
    assert np.min(pothole) == pytest.approx(-0.03)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"road_class": "I"}, "road_class"),
        ({"road_class": "DD"}, "road_class"),
        ({"speed": 0.0}, "speed"),
        ({"speed": -1.0}, "speed"),
        ({"duration": 0.0}, "duration"),
        ({"duration": float("nan")}, "duration"),
        ({"fs": -10.0}, "fs"),
        ({"fs": float("inf")}, "fs"),
        ({"seed": -1}, "seed"),
        ({"method": "fft"}, "method"),
        ({"n_min": 0.0}, "n_min"),
        ({"n_max": 1e4}, "n_max"),
        ({"n_max": 0.005}, "n_max"),
        ({"method": "filtered", "n_max": 3.0}, "n_max"),
    ],
)
def test_bad_input(kwargs, match):
    args = {"road_class": "D", "speed": 1.0, "duration": 10.0, "fs": 100.0, "seed": 1}
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        road_profile(**args)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"road_class": 4}, "road_class"),
        ({"seed": 1.5}, "seed"),
        ({"speed": "1"}, "speed"),
    ],
)
def test_wrong_types(kwargs, match):
    args = {"road_class": "D", "speed": 1.0, "duration": 10.0, "fs": 100.0, "seed": 1}
    args.update(kwargs)
    with pytest.raises(TypeError, match=match):
        road_profile(**args)


def test_bad_bump_input():
    t = np.arange(0, 1001) / 1000.0
    with pytest.raises(ValueError, match="outside"):
        bump(t, 1.0, 0.8)  # ends at 1.3 s, after the record
    with pytest.raises(ValueError, match="length"):
        bump(t, 1.0, 0.1, length=0.0)
    with pytest.raises(ValueError, match="shape"):
        add_bump(t, np.zeros(10), 1.0, 0.1)
    with pytest.raises(ValueError, match="strictly increasing"):
        bump(t[::-1], 1.0, 0.1)
