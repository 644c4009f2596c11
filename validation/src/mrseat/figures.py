"""PNG figures of the validation report (paper Figs. 11–19), drawn with matplotlib's Agg
canvas (`matplotlib.figure.Figure`, no pyplot state: safe in any process or thread).

Each function takes plain arrays, writes one PNG and returns its path. Colours are fixed per
control so that a strategy looks the same in every figure.
"""

from __future__ import annotations

import textwrap
import zlib
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.ticker import FuncFormatter

DPI = 110
BEST_PASSIVE = "best_passive"  # the colour key of the best constant current
#: Colour per strategy (its item name in the FMU's `strategy` enumeration), the best passive
#: current and trainer (model file stem), shared by every figure; a key without one gets a
#: stable colour of `PALETTE` (`colour`), so a new strategy needs no change here.
COLOURS = {
    "passive_soft": "#7f7f7f",
    "passive_constant": "#bcbd22",
    BEST_PASSIVE: "#8c564b",
    "skyhook": "#9467bd",
    "adrc_anfis": "#1f77b4",
    "adrc_csa_anfis": "#ff7f0e",
    "adrc_icsa_anfis": "#2ca02c",
    "adrc_exact": "#d62728",
    "add": "#17becf",
    "sh_add": "#e377c2",
    "lqr_clipped": "#000000",
    "mpc": "#8b0000",
    "anfis": "#1f77b4",
    "csa_anfis": "#ff7f0e",
    "icsa_anfis": "#2ca02c",
}


#: Colours for keys without a fixed one (matplotlib's tab20, darker half first).
PALETTE = (
    "#393b79", "#637939", "#8c6d31", "#843c39", "#7b4173",
    "#3182bd", "#31a354", "#756bb1", "#636363", "#e6550d",
)  # fmt: skip


def colour(key: str) -> str:
    """The key's fixed colour, else one of `PALETTE` chosen by a stable hash of the key."""
    if key in COLOURS:
        return COLOURS[key]
    return PALETTE[zlib.crc32(key.encode()) % len(PALETTE)]


#: Markers of the variants of a control (preset, sensing) in a scatter figure, in order.
MARKERS = ("o", "s", "^", "v", "D", "P", "X", "*", "<", ">")


def variant_markers(variants: Sequence[str]) -> dict[str, str]:
    """A marker per variant, in order of first appearance (at most `MARKERS` of them)."""
    order = list(dict.fromkeys(variants))
    if len(order) > len(MARKERS):
        raise ValueError(f"{len(order)} variants, markers for {len(MARKERS)} only")
    return dict(zip(order, MARKERS, strict=False))


def shared_legend(
    fig: Figure,
    axes: Sequence,
    fontsize: float = 7.0,
    entries: dict[str, object] | None = None,
) -> None:
    """One legend for all ``axes`` (each label once, long ones wrapped), below the panels and
    outside them: a legend per panel covers the data and squeezes the panels when the labels
    are many. As many columns as fit the figure's width, measured. ``entries`` (label →
    handle) are added after the axes' own."""
    handles: dict[str, object] = {}
    for ax in axes:
        for h, label in zip(*ax.get_legend_handles_labels(), strict=True):
            handles.setdefault(textwrap.fill(label, 60), h)
    for label, h in (entries or {}).items():
        handles.setdefault(textwrap.fill(label, 60), h)
    if not handles:
        return
    width, height = fig.get_size_inches()
    canvas = FigureCanvasAgg(fig)
    # Measured without the layout engine: a trial legend too wide for the figure would squeeze
    # the panels to nothing (and warn) before it is refused.
    engine = fig.get_layout_engine()
    fig.set_layout_engine("none")
    for columns in range(min(len(handles), 6), 0, -1):
        legend = fig.legend(
            list(handles.values()),
            list(handles),
            loc="outside lower center",
            ncol=columns,
            fontsize=fontsize,
        )
        canvas.draw()
        box = legend.get_window_extent(canvas.get_renderer())
        if box.width <= 0.98 * fig.bbox.width or columns == 1:
            break
        legend.remove()
    fig.set_layout_engine(engine)
    # Room for the legend below the panels.
    fig.set_size_inches(width, height + box.height / fig.dpi)


def legend_problems(fig: Figure) -> list[str]:
    """What is wrong with the figure's legends once drawn: a legend that extends past the
    figure, or one inside an axes that covers more than a third of it."""
    canvas = FigureCanvasAgg(fig)  # the renderer savefig uses for PNG
    canvas.draw()
    renderer = canvas.get_renderer()
    frame = fig.bbox
    problems = []
    legends = [(None, lg) for lg in fig.legends] + [
        (ax, ax.get_legend()) for ax in fig.axes if ax.get_legend() is not None
    ]
    for ax, lg in legends:
        box = lg.get_window_extent(renderer)
        if (
            box.x0 < frame.x0 - 1
            or box.y0 < frame.y0 - 1
            or box.x1 > frame.x1 + 1
            or box.y1 > frame.y1 + 1
        ):
            problems.append(f"a legend extends past the figure ({box} in {frame})")
        if ax is not None:
            area = ax.get_window_extent(renderer)
            inter_w = max(0.0, min(box.x1, area.x1) - max(box.x0, area.x0))
            inter_h = max(0.0, min(box.y1, area.y1) - max(box.y0, area.y0))
            share = inter_w * inter_h / (area.width * area.height)
            if share > 1 / 3:
                problems.append(
                    f"a legend covers {share:.0%} of its axes {ax.get_title()!r}"
                )
    return problems


def _save(fig: Figure, path: str | Path) -> Path:
    """Writes the figure; a legend past the figure or over a third of its axes is an error."""
    problems = legend_problems(fig)
    if problems:
        raise ValueError(f"{path}: " + "; ".join(problems))
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=DPI)
    return path


@dataclass(frozen=True)
class Curve:
    """One trainer's convergence: best training RMSE of the current after each
    number of fitness evaluations."""

    label: str
    key: str  # COLOURS
    evaluations: np.ndarray
    best_rmse: np.ndarray  # A


def convergence(curves: Sequence[Curve], path: str | Path) -> Path:
    """Fig. 11: best training RMSE of the current against fitness evaluations."""
    fig = Figure(figsize=(7.0, 4.2), layout="constrained")
    ax = fig.add_subplot()
    for c in curves:
        ax.step(
            c.evaluations,
            c.best_rmse,
            where="post",
            label=f"{c.label} (final {c.best_rmse[-1]:.5f} A)",
            color=colour(c.key),
        )
    ax.set_yscale("log")
    plain = FuncFormatter(lambda y, _: f"{y:.4g}")
    ax.yaxis.set_major_formatter(plain)
    low, high = ax.get_ylim()
    if high < 10 * low:  # within a decade the minor ticks carry the labels
        ax.yaxis.set_minor_formatter(plain)
    ax.set_xlabel("fitness evaluations (least-squares fits)")
    ax.set_ylabel("best training RMSE of current [A]")
    ax.set_title("Convergence of the best run (as paper Fig. 11)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    return _save(fig, path)


def prediction(
    t: np.ndarray,
    target: np.ndarray,
    predicted: np.ndarray,
    quantity: str,
    unit: str,
    title: str,
    path: str | Path,
    zoom: float = 2.0,
) -> Path:
    """Figs. 12–15: a record's target and predicted ``quantity`` over the whole record, a
    ``zoom``-second window from its middle, and the error with its RMSE."""
    error = predicted - target
    rmse = float(np.sqrt(np.mean(error**2)))
    fig = Figure(figsize=(8.0, 7.0), layout="constrained")
    full, detail, err = fig.subplots(3, 1)
    mid = 0.5 * (t[0] + t[-1])
    inside = (t >= mid - zoom / 2) & (t <= mid + zoom / 2)
    for ax, mask in ((full, slice(None)), (detail, inside)):
        ax.plot(t[mask], target[mask], lw=0.8, color="black", label="target")
        ax.plot(
            t[mask],
            predicted[mask],
            lw=0.8,
            ls="--",
            color="#2ca02c",
            label="predicted",
        )
        ax.set_ylabel(f"{quantity} [{unit}]")
        ax.grid(True, alpha=0.3)
    full.legend(loc="upper right")
    full.set_title(title)
    detail.set_title(f"detail: {zoom:g} s from the middle of the record", fontsize=9)
    err.plot(t, error, lw=0.6, color="#d62728")
    err.set_ylabel(f"error [{unit}]")
    err.set_xlabel("time [s]")
    err.set_title(f"predicted − target, RMSE {rmse:.4g} {unit}", fontsize=9)
    err.grid(True, alpha=0.3)
    return _save(fig, path)


@dataclass(frozen=True)
class Trace:
    """One run's time series for Figs. 16–19; ``rms`` is the run's rms driver
    acceleration over its evaluated window (for the legend)."""

    label: str
    key: str  # COLOURS
    t: np.ndarray  # s
    driver_acceleration: np.ndarray  # m/s²
    stroke: np.ndarray  # m
    rms: float  # m/s²


def time_series(
    traces: Sequence[Trace],
    title: str,
    path: str | Path,
    window: tuple[float, float] | None = None,
) -> Path:
    """Figs. 16–19: driver acceleration and damper stroke of several controls on one road,
    over ``window`` (s) when given."""
    fig = Figure(figsize=(9.0, 6.0), layout="constrained")
    acc, stroke = fig.subplots(2, 1, sharex=True)
    for tr in traces:
        mask = (
            slice(None) if window is None else (tr.t >= window[0]) & (tr.t <= window[1])
        )
        c = colour(tr.key)
        acc.plot(
            tr.t[mask],
            tr.driver_acceleration[mask],
            lw=0.8,
            color=c,
            label=f"{tr.label}: rms {tr.rms:.3f} m/s²",
        )
        stroke.plot(tr.t[mask], 1e3 * tr.stroke[mask], lw=0.8, color=c)
    acc.set_ylabel("driver acceleration [m/s²]")
    acc.set_title(title)
    acc.legend(fontsize=8, loc="upper right")
    stroke.set_ylabel("damper stroke [mm]")
    stroke.set_xlabel("time [s]")
    for ax in (acc, stroke):
        ax.grid(True, alpha=0.3)
    return _save(fig, path)


@dataclass(frozen=True)
class Bar:
    """One control on one road: mean rms driver acceleration over the seeds, its range,
    and the paper's value where it has one. ``label`` names the strategy (short), ``variant``
    what its run sets (preset, sensing), said once per panel; a bar without a variant (a
    constant current) is drawn in every panel."""

    label: str
    key: str  # COLOURS
    mean: float
    low: float
    high: float
    paper: float | None = None
    variant: str | None = None


def rms_bars(groups: Sequence[tuple[str, Sequence[Bar]]], path: str | Path) -> Path:
    """Bar chart of rms driver acceleration by road (groups) and control (bars), one panel
    per variant, with the seed range as error bars and the paper's Table 4 values as black
    markers."""
    variants = list(
        dict.fromkeys(b.variant for _, bars in groups for b in bars if b.variant)
    ) or [None]
    fig = Figure(figsize=(10.0, 0.6 + 2.6 * len(variants)), layout="constrained")
    axes = fig.subplots(len(variants), 1, squeeze=False, sharex=True)[:, 0]
    top = max(
        [b.high for _, bars in groups for b in bars]
        + [b.paper for _, bars in groups for b in bars if b.paper is not None],
        default=1.0,
    )
    for ax, variant in zip(axes, variants, strict=True):
        mine = [[b for b in bars if b.variant in (variant, None)] for _, bars in groups]
        keys = {b.label: b.key for bars in mine for b in bars}
        width = 0.8 / max(len(keys), 1)
        for j, label in enumerate(keys):
            xs, means, lows, highs = [], [], [], []
            for g, bars in enumerate(mine):
                for b in bars:
                    if b.label != label:
                        continue
                    x = g - 0.4 + (j + 0.5) * width
                    xs.append(x)
                    means.append(b.mean)
                    lows.append(b.mean - b.low)
                    highs.append(b.high - b.mean)
                    if b.paper is not None:
                        ax.plot(x, b.paper, "kx", ms=7, mew=2, label="paper Table 4")
            ax.bar(
                xs,
                means,
                width,
                yerr=[lows, highs],
                capsize=2,
                label=label,
                color=colour(keys[label]),
            )
        ax.set_title(variant or "", fontsize=8)
        ax.set_ylabel("rms driver acc. [m/s²]")
        ax.grid(True, axis="y", alpha=0.3)
        ax.set_ylim(0.0, 1.1 * top)
    axes[-1].set_xticks(range(len(groups)), [name for name, _ in groups])
    fig.suptitle("rms driver acceleration by control and road (bars: seed range)")
    shared_legend(fig, axes, fontsize=8)
    return _save(fig, path)


@dataclass(frozen=True)
class Point:
    """One controller on one road: mean rms driver acceleration and mean rms stroke."""

    label: str
    key: str  # COLOURS
    acceleration: float  # m/s²
    stroke: float  # m
    variant: str = ""  # what the run sets (preset, sensing): its marker


def comfort_travel(
    roads: Sequence[tuple[str, Sequence[Point], Sequence[tuple[float, float, float]]]],
    path: str | Path,
) -> Path:
    """Comfort against travel, one panel per road: rms driver acceleration against rms
    stroke, every controller as a point (colour: strategy, marker: variant), the passive
    constant-current sweep as a curve (``(current, acceleration, stroke)`` in order of
    current)."""
    markers = variant_markers([p.variant for _, points, _ in roads for p in points])
    fig = Figure(figsize=(5.0 * len(roads), 4.2), layout="constrained")
    axes = fig.subplots(1, len(roads), squeeze=False)[0]
    for ax, (title, points, passive) in zip(axes, roads, strict=True):
        if passive:
            i, acc, stroke = (np.array(v) for v in zip(*passive, strict=True))
            ax.plot(
                1e3 * stroke, acc, "-o", color="0.5", ms=3, label="constant current"
            )
            for k in (0, len(i) - 1):
                ax.annotate(f"{i[k]:g} A", (1e3 * stroke[k], acc[k]), fontsize=7)
        for p in points:
            ax.plot(
                1e3 * p.stroke,
                p.acceleration,
                markers[p.variant],
                color=colour(p.key),
                ms=5,
                alpha=0.85,
            )
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("rms stroke [mm]")
        ax.set_ylabel("rms driver acceleration [m/s²]")
        ax.grid(True, alpha=0.3)
    strategies = {p.label: p.key for _, points, _ in roads for p in points}
    entries: dict[str, object] = {
        label: Line2D([], [], ls="", marker="s", ms=7, color=colour(key))
        for label, key in strategies.items()
    }
    if len(markers) > 1:
        entries |= {
            v: Line2D([], [], ls="", marker=m, ms=6, color="0.35")
            for v, m in markers.items()
        }
    shared_legend(fig, axes, entries=entries)
    return _save(fig, path)


@dataclass(frozen=True)
class MassCurve:
    """One control's rms driver acceleration against the driver mass."""

    label: str
    key: str  # COLOURS
    masses: np.ndarray  # kg
    acceleration: np.ndarray  # m/s²
    variant: str = ""  # what the run sets (preset, sensing): its marker


def against_mass(
    panels: Sequence[tuple[str, Sequence[MassCurve]]], path: str | Path
) -> Path:
    """Robustness: rms driver acceleration against the driver mass, one panel per road
    and sensor setting, every control a curve (`mass_figure`)."""
    return _save(mass_figure(panels), path)


def mass_figure(panels: Sequence[tuple[str, Sequence[MassCurve]]]) -> Figure:
    """The figure of `against_mass`: colour the strategy, marker the variant, the best
    constant current dashed without markers; one legend of strategies (a line of their
    colour) and variants (their marker)."""
    markers = variant_markers(
        [c.variant for _, curves in panels for c in curves if c.key != BEST_PASSIVE]
    )
    fig = Figure(figsize=(5.5 * len(panels), 5.2), layout="constrained")
    axes = fig.subplots(1, len(panels), squeeze=False)[0]
    entries: dict[str, object] = {}
    for ax, (title, curves) in zip(axes, panels, strict=True):
        for c in curves:
            dashed = c.key == BEST_PASSIVE
            ls = "--" if dashed else "-"
            marker = "" if dashed else markers[c.variant]
            ax.plot(c.masses, c.acceleration, ls + marker, color=colour(c.key), ms=4)
            entries.setdefault(c.label, Line2D([], [], ls=ls, color=colour(c.key)))
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("driver mass m_b [kg]")
        ax.set_ylabel("rms driver acceleration [m/s²]")
        ax.grid(True, alpha=0.3)
    if len(markers) > 1:
        entries |= {
            v: Line2D([], [], ls="", marker=m, ms=6, color="0.35")
            for v, m in markers.items()
        }
    shared_legend(fig, axes, entries=entries)
    return fig
