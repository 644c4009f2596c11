"""The report's multi-control figures stay readable with every strategy of the FMU under long
labels: no legend past the figure, none over more than a third of an axes (`figures._save`
refuses such a figure), and the check itself catches a legend that covers the data."""

import numpy as np
import pytest
from matplotlib.figure import Figure
from mrseat import figures

KEYS = [k for k in figures.COLOURS if k not in ("anfis", "csa_anfis", "icsa_anfis")]
LABELS = [
    f"{k} (preset = tuned, sensors = realistic, cab_accelerometer = true, sensor noise)"
    for k in KEYS
]


def test_comfort_travel_with_every_control_on_four_roads(tmp_path):
    roads = [
        (
            f"road {r}",
            [
                figures.Point(label, key, 0.4 + 0.01 * k, 0.002 + 1e-4 * k)
                for k, (label, key) in enumerate(zip(LABELS, KEYS, strict=True))
            ],
            [(i, 0.5 + 0.02 * i, 0.003 - 2e-4 * i) for i in range(7)],
        )
        for r in range(4)
    ]
    assert figures.comfort_travel(roads, tmp_path / "c.png").is_file()


def test_bars_and_mass_curves_with_every_control(tmp_path):
    bars = [
        (
            f"road {r}",
            [
                figures.Bar(label, key, 0.5, 0.45, 0.55, 0.6 if k < 3 else None)
                for k, (label, key) in enumerate(zip(LABELS, KEYS, strict=True))
            ],
        )
        for r in range(4)
    ]
    assert figures.rms_bars(bars, tmp_path / "b.png").is_file()
    masses = np.array([55.0, 80.0, 110.0])
    panels = [
        (
            f"class D, {v} m/s",
            [
                figures.MassCurve(label, key, masses, 0.4 + 0.01 * k + 0 * masses)
                for k, (label, key) in enumerate(zip(LABELS, KEYS, strict=True))
            ],
        )
        for v in (1, 2)
    ]
    assert figures.against_mass(panels, tmp_path / "m.png").is_file()


def test_a_legend_over_the_data_is_refused(tmp_path):
    fig = Figure(figsize=(3.0, 2.0), layout="constrained")
    ax = fig.add_subplot()
    for label in LABELS:
        ax.plot([0, 1], [0, 1], label=label)
    ax.legend(fontsize=8)
    assert any("covers" in p or "past" in p for p in figures.legend_problems(fig))
    with pytest.raises(ValueError, match="legend"):
        figures._save(fig, tmp_path / "bad.png")


def test_labels_as_long_as_the_reports_fit(tmp_path):
    long = [
        f"{k} (preset = tuned, sensors = realistic, r_a = 0.0002705, r_stroke = 1e-10, "
        "cab_accelerometer = true, sensor noise (seed 3))"
        for k in KEYS
    ]
    bars = [
        (
            f"road {r}",
            [
                figures.Bar(label, key, 0.5, 0.45, 0.55)
                for label, key in zip(long, KEYS, strict=True)
            ],
        )
        for r in range(4)
    ]
    assert figures.rms_bars(bars, tmp_path / "b.png").is_file()
