"""The report's multi-control figures stay readable with every strategy of the FMU under long
labels: no legend past the figure, none over more than a third of an axes (`figures._save`
refuses such a figure), and the check itself catches a legend that covers the data."""

import warnings

import numpy as np
import pytest
from matplotlib.figure import Figure
from mrseat import figures

# A layout that collapses (matplotlib warns, the panels squeezed to nothing) fails a test.
pytestmark = pytest.mark.filterwarnings("error:constrained_layout not applied")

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


def test_variants_of_one_strategy_are_told_apart_by_marker():
    masses = np.array([55.0, 80.0, 110.0])
    curves = [
        figures.MassCurve("MPC", "mpc", masses, 0.4 + 0 * masses, variant)
        for variant in ("sensors = realistic", "sensors = realistic + cab")
    ]
    best = figures.MassCurve(
        "best constant", figures.BEST_PASSIVE, masses, 0.5 + 0 * masses
    )
    fig = figures.mass_figure([("class D, 1 m/s", [*curves, best])])
    markers = [line.get_marker() for line in fig.axes[0].lines]
    assert markers == ["o", "s", "None"]  # the variants' only
    legend = fig.legends[0]
    texts = [t.get_text() for t in legend.get_texts()]
    assert texts == [
        "MPC",
        "best constant",
        "sensors = realistic",
        "sensors = realistic + cab",
    ]
    assert [h.get_marker() for h in legend.legend_handles] == ["None", "None", "o", "s"]
    assert not figures.legend_problems(fig)


def test_a_legend_over_the_data_is_refused(tmp_path):
    # This figure's layout does collapse (the legend is the point), and matplotlib warns.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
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


VARIANTS = [
    "preset = paper, sensors = ideal",
    "preset = tuned, sensors = ideal",
    "preset = tuned, sensors = realistic, r_a = 0.0002705, r_stroke = 1e-10, sensor noise",
]


def _drawn(monkeypatch) -> list[Figure]:
    """The figures the functions under test save, kept for a look at them."""
    seen: list[Figure] = []
    save = figures._save

    def keep(fig, path):
        seen.append(fig)
        return save(fig, path)

    monkeypatch.setattr(figures, "_save", keep)
    return seen


def _legend_texts(fig: Figure) -> list[str]:
    return [
        t.get_text().replace("\n", " ") for lg in fig.legends for t in lg.get_texts()
    ]


def test_variants_are_panels_of_the_bars_with_the_papers_values(tmp_path, monkeypatch):
    seen = _drawn(monkeypatch)
    bars = [
        (
            f"road {r}",
            [figures.Bar("best passive", figures.BEST_PASSIVE, 0.6, 0.55, 0.65)]
            + [
                figures.Bar(k.upper(), k, 0.5, 0.45, 0.55, 0.7 if v == 0 else None, vv)
                for k in KEYS[:4]
                for v, vv in enumerate(VARIANTS)
            ],
        )
        for r in range(2)
    ]
    figures.rms_bars(bars, tmp_path / "b.png")
    (fig,) = seen
    assert [ax.get_title() for ax in fig.axes] == VARIANTS
    texts = _legend_texts(fig)
    # Each strategy once by its short label, the constant current, the paper's crosses.
    assert sorted(texts) == sorted(
        ["best passive", "paper Table 4", *(k.upper() for k in KEYS[:4])]
    )
    # The constant current is in every panel; the paper's values only in the first.
    crosses = [
        sum(1 for line in ax.get_lines() if line.get_label() == "paper Table 4")
        for ax in fig.axes
    ]
    assert crosses == [8, 0, 0]


def test_variants_are_markers_of_the_scatter_said_once(tmp_path, monkeypatch):
    seen = _drawn(monkeypatch)
    roads = [
        (
            f"road {r}",
            [
                figures.Point(k.upper(), k, 0.4 + 0.01 * j, 0.002 + 1e-4 * j, vv)
                for j, k in enumerate(KEYS)
                for vv in VARIANTS
            ],
            [(i, 0.5 + 0.02 * i, 0.003 - 2e-4 * i) for i in range(7)],
        )
        for r in range(4)
    ]
    figures.comfort_travel(roads, tmp_path / "c.png")
    (fig,) = seen
    texts = _legend_texts(fig)
    assert sorted(texts) == sorted(
        ["constant current", *(k.upper() for k in KEYS), *VARIANTS]
    )
    markers = {line.get_marker() for ax in fig.axes for line in ax.get_lines()[1:]}
    assert markers == set(figures.MARKERS[: len(VARIANTS)])
