"""Section: the robustness matrix (docs/equations.md). Every controller, at the FMU's
defaults (tuned for 80 kg on class D), against each case's own best constant current: the
ratio of their rms driver accelerations, worst case and median over the cases, and the rms
driver acceleration against the driver mass."""

from __future__ import annotations

import numpy as np

from mrseat import figures
from mrseat.scenarios import Control, Road
from mrseat.seat_model import SeatParams

from .document import Doc, fmt, part
from .inputs import Inputs
from .sweep_data import Sweep

NOMINAL = ("D", 1.0)  # road class and speed of the mass figure when the matrix has it


def mass(road: Road) -> float:
    """The driver mass of a case: the scenario's ``m_b``, else Table 3's."""
    return float(dict(road.seat).get("m_b", SeatParams().m_b))


def case_label(road: Road) -> str:
    return f"{mass(road):g} kg, class {road.road_class}, {road.speed:g} m/s {road.kind}"


def _key(c: Control) -> tuple:
    """A controller row: its strategy, parameters and sensor noise (not the seed)."""
    return c.strategy, c.controller, c.sensor_noise


def ratios(sw: Sweep) -> tuple[dict[tuple, list[tuple[float, Road]]], list[Road]]:
    """Per controller row: (ratio to the case's best constant current, case) over the
    cases; and the cases without a constant-current run (not judged)."""
    out: dict[tuple, list[tuple[float, Road]]] = {}
    unjudged = []
    for road in sw.roads:
        bp = sw.best_passive(road)
        if bp is None:
            unjudged.append(road)
            continue
        ref = bp[1]["rms_driver_acc"].mean
        for c in sw.controllers(road):
            value = sw.runs[road][c]["rms_driver_acc"].mean
            out.setdefault(_key(c), []).append((value / ref, road))
    return out, unjudged


def _labels(sw: Sweep) -> dict[tuple, tuple[str, str]]:
    """Each row's short label and variant."""
    return {
        _key(c): (sw.short_label(c.strategy), sw.variant(c))
        for road in sw.roads
        for c in sw.controllers(road)
    }


def _order(sw: Sweep) -> dict[str, int]:
    return {item.name: k for k, item in enumerate(sw.catalogue.strategies)}


def setup(doc: Doc, inp: Inputs) -> None:
    sw = inp.robustness()
    roads = sw.roads
    seeds = sorted({s.seed for s in sw.scenarios.values()})
    doc.para(
        f"Cases: driver mass {', '.join(f'{m:g}' for m in sorted({mass(r) for r in roads}))}"
        f" kg × road class {', '.join(sorted({r.road_class for r in roads}))} × "
        f"{', '.join(f'{v:g}' for v in sorted({r.speed for r in roads}))} m/s "
        f"({len(roads)} cases, random roads, {roads[0].duration:g} s runs, first "
        f"{roads[0].drop_first:g} s dropped, road seed(s) {seeds}); every strategy at the "
        "FMU's defaults (the tuned preset, tuned on 80 kg, class D), with ideal sensing "
        "and noise-free signals, and with the FMU's other sensor settings fed the "
        "master's noisy signals; against each case's best constant current of the "
        f"passive sweep (`{sw.directory}`: {_grid(sw)})."
    )


def _grid(sw: Sweep) -> str:
    """The constant currents of the robustness sweep's constant-current runs, as a grid when
    they are one."""
    currents = sorted(
        {s.current for s in sw.scenarios.values() if s.current is not None}
    )
    steps = np.diff(currents)
    if len(currents) > 2 and np.allclose(steps, steps[0]):
        return f"{currents[0]:g} … {currents[-1]:g} A by {steps[0]:g} A"
    return ", ".join(f"{i:g}" for i in currents) + " A"


def table(doc: Doc, inp: Inputs) -> None:
    sw = inp.robustness()
    by_row, unjudged = ratios(sw)
    labels = _labels(sw)
    rows = []
    order = _order(sw)
    for key in sorted(by_row, key=lambda k: (k[2], order[k[0]], labels[k])):
        values = np.array([r for r, _ in by_row[key]])
        worst = max(by_row[key], key=lambda x: x[0])
        rows.append(
            [
                *labels[key],
                str(values.size),
                fmt(float(np.median(values))),
                fmt(worst[0]),
                case_label(worst[1]),
                f"{int(np.sum(values < 1.0))} / {values.size}",
            ]
        )
    doc.para(
        "Ratio = controller's rms driver acceleration / the case's best constant "
        "current's (mean over the road seeds; below 1: the controller wins)."
    )
    doc.table(
        [
            "controller",
            "variant",
            "cases",
            "median ratio",
            "worst ratio",
            "worst case",
            "cases below 1",
        ],
        rows,
    )
    if unjudged:
        doc.para(
            "**Not judged** (no constant-current run ok): "
            + "; ".join(case_label(r) for r in unjudged)
        )


def _panel_road(sw: Sweep) -> tuple[str, float]:
    kinds = sorted({(r.road_class, r.speed) for r in sw.roads})
    return NOMINAL if NOMINAL in kinds else kinds[0]


def mass_figure(doc: Doc, inp: Inputs) -> None:
    sw = inp.robustness()
    cls, speed = _panel_road(sw)
    roads = sorted(
        (r for r in sw.roads if (r.road_class, r.speed) == (cls, speed)), key=mass
    )
    labels = _labels(sw)
    panels = []
    for noisy in sorted({k[2] for k in labels}):
        curves: dict[tuple, list[tuple[float, float]]] = {}
        best = []
        for road in roads:
            for c in sw.controllers(road):
                if c.sensor_noise == noisy:
                    acc = sw.runs[road][c]["rms_driver_acc"].mean
                    curves.setdefault(_key(c), []).append((mass(road), acc))
            if (bp := sw.best_passive(road)) is not None:
                best.append((mass(road), bp[1]["rms_driver_acc"].mean))
        lines = []
        for k, v in curves.items():
            label, variant = labels[k]
            masses, acc = map(np.array, zip(*v, strict=True))
            lines.append(figures.MassCurve(label, k[0], masses, acc, variant))
        if best:
            lines.append(
                figures.MassCurve(
                    "best constant current (per case)",
                    figures.BEST_PASSIVE,
                    *map(np.array, zip(*best, strict=True)),
                )
            )
        title = f"class {cls}, {speed:g} m/s, sensor noise {'on' if noisy else 'off'}"
        panels.append((title, lines))
    out = figures.against_mass(panels, inp.figures / "robustness_mass.png")
    doc.image(
        inp.figure_src(out),
        f"Robustness: rms driver acceleration against the driver mass, class {cls} at "
        f"{speed:g} m/s (mean over the road seeds); controllers at the FMU's defaults, "
        "the best constant current chosen per mass.",
    )


def robustness_section(doc: Doc, inp: Inputs) -> None:
    doc.heading(1, "Robustness: driver mass, road class, speed, sensor noise")
    for fn in (setup, table, mass_figure):
        part(doc, inp, fn)
