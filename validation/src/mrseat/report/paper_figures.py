"""Section: the figures as the paper's Figs. 11-19."""

from __future__ import annotations

import math
import re

import numpy as np

from mrseat import figures
from mrseat.scenarios import Control, Road

from .document import Doc, part
from .inputs import Inputs
from .names import (
    ADRC,
    BEST_PASSIVE,
    SERIES_FIGURES,
    SERIES_WINDOW,
    TRAINERS,
)
from .paper import paper_key, paper_row
from .reading import Unavailable, read_columns, read_rows


def _window(road: Road) -> tuple[float, float]:
    """`SERIES_WINDOW` seconds of the evaluated window: from its start on a random road,
    centred on the bump on a shock road."""
    start, end = road.drop_first, road.duration
    if road.bump is not None:
        _, length, bump_start = road.bump
        start = max(start, bump_start + 0.5 * length / road.speed - 0.5 * SERIES_WINDOW)
    return start, min(end, start + SERIES_WINDOW)


def convergence(doc: Doc, inp: Inputs) -> None:
    curves, missing = [], []
    for stem, label, _ in TRAINERS:
        try:
            h = read_columns(
                inp.models / f"{stem}_history.csv", ("evaluations", "best_rmse")
            )
        except Unavailable as e:
            missing.append(str(e))
            continue
        curves.append(figures.Curve(label, stem, h["evaluations"], h["best_rmse"]))
    if not curves:
        raise Unavailable("; ".join(missing))
    path = figures.convergence(curves, inp.figures / "fig11_convergence.png")
    doc.image(
        inp.figure_src(path),
        "Best training RMSE of current against fitness evaluations of the best run "
        "of each trainer (as paper Fig. 11).",
    )
    for m in missing:
        doc.unavailable(m)


def predictions(doc: Doc, inp: Inputs) -> None:
    path = inp.models / "icsa_anfis_predictions.csv"
    rows = read_rows(path)
    by_record: dict[str, list[dict[str, str]]] = {}
    for r in rows:
        by_record.setdefault(r["record"], []).append(r)
    specs = (
        (12, "train", "current", "A", "training"),
        (13, "train", "force", "N", "training"),
        (14, "validation2", "current", "A", "independent validation record 2"),
        (15, "validation2", "force", "N", "independent validation record 2"),
    )
    for number, record, quantity, unit, what in specs:
        rec = by_record.get(record)
        if not rec:
            doc.unavailable(f"`{path}` has no record `{record}` (Fig. {number})")
            continue
        t = np.array([float(r["t"]) for r in rec])
        target = np.array([float(r[quantity]) for r in rec])
        predicted = np.array([float(r[f"{quantity}_predicted"]) for r in rec])
        name = "current" if quantity == "current" else "damping force"
        out = figures.prediction(
            t,
            target,
            predicted,
            name,
            unit,
            f"ICSA-ANFIS inverse model: {name}, {what}",
            inp.figures / f"fig{number}_{quantity}_{record}.png",
        )
        doc.image(
            inp.figure_src(out),
            f"ICSA-ANFIS: predicted against target {name} on the {what} data "
            f"(as paper Fig. {number}).",
        )


def series(doc: Doc, inp: Inputs) -> None:
    sweep = inp.sweep()
    drawn = 0
    order = sorted(
        sweep.roads, key=lambda r: (SERIES_FIGURES.get(paper_key(r), math.inf), r)
    )
    for road in order:
        controls: list[tuple[str, str, Control]] = [
            (sweep.label_of(s), s, sweep.paper_control(road, s) or Control(s, None))
            for s in ADRC
        ]
        bp = sweep.best_passive(road)
        if bp is not None:
            controls.append(
                (
                    f"{BEST_PASSIVE} ({bp[0]:g} A)",
                    figures.BEST_PASSIVE,
                    Control(None, bp[0]),
                )
            )
        seeds = sorted({k[2] for k in sweep.names if k[0] == road})
        seed = next(
            (
                s
                for s in seeds
                if all(sweep.series_path(road, c, s) for _, _, c in controls[:3])
            ),
            None,
        )
        if seed is None:
            continue
        traces, left_out = [], []
        for label, key, c in controls:
            path = sweep.series_path(road, c, seed)
            if path is None:
                left_out.append(label)
                continue
            cols = read_columns(path, ("time", "driver_acceleration", "stroke"))
            stats = sweep.runs[road][c]["rms_driver_acc"]
            traces.append(
                figures.Trace(
                    label,
                    key,
                    cols["time"],
                    cols["driver_acceleration"],
                    cols["stroke"],
                    stats.by_seed[seed],
                )
            )
        window = _window(road)
        number = SERIES_FIGURES.get(paper_key(road))
        slug = re.sub(r"[^A-Za-z0-9.]+", "_", sweep.label(road)).strip("_")
        stem = (f"fig{number}_" if number else "series_") + slug
        as_paper = f" (as paper Fig. {number})" if number else ""
        out = figures.time_series(
            traces,
            f"{sweep.label(road)}, road seed {seed}{as_paper}",
            inp.figures / f"{stem}.png",
            window,
        )
        caption = (
            f"Driver acceleration and damper stroke, {sweep.label(road)}, road seed "
            f"{seed}, {window[0]:g}–{window[1]:g} s{as_paper}; legend: rms over the "
            "evaluated window of this seed."
        )
        if left_out:
            caption += f" Not drawn (series not kept): {', '.join(left_out)}."
        doc.image(inp.figure_src(out), caption)
        drawn += 1
    if drawn == 0:
        raise Unavailable(
            f"no series of the paper's three ADRC strategies for a common seed in "
            f"`{sweep.directory / 'series'}` (run the sweep with e.g. "
            "`--series 'v*_s0_*'`)"
        )


def bars(doc: Doc, inp: Inputs) -> None:
    sweep = inp.sweep()
    groups, currents = [], []
    for road in sweep.roads:
        # The paper's values beside the runs that count as the paper's method.
        paper_of = {
            sweep.paper_control(road, s): v
            for s, v in zip(ADRC, paper_row(road) or (), strict=False)
        }
        row = []
        for r in sweep.rows(road):
            s = r.metrics["rms_driver_acc"]
            short = BEST_PASSIVE if r.control is None else r.short
            paper = paper_of.get(r.control) if r.control is not None else None
            row.append(figures.Bar(short, r.key, s.mean, s.lo, s.hi, paper, r.variant))
        groups.append((sweep.label(road), row))
        if (bp := sweep.best_passive(road)) is not None:
            currents.append(f"{bp[0]:g} A on {sweep.label(road)}")
    out = figures.rms_bars(groups, inp.figures / "rms_driver_acceleration.png")
    doc.image(
        inp.figure_src(out),
        "rms driver acceleration by control and road: mean over the road seeds, "
        "bars the seed range, crosses the paper's Table 4"
        + (f"; best passive: {', '.join(currents)}." if currents else "."),
    )


def comfort_travel(doc: Doc, inp: Inputs) -> None:
    sweep = inp.sweep()
    panels = []
    for road in sweep.roads:
        runs = sweep.runs[road]
        points = [
            figures.Point(
                sweep.short_label(c.strategy),
                c.strategy,
                runs[c]["rms_driver_acc"].mean,
                runs[c]["rms_stroke"].mean,
                sweep.variant(c),
            )
            for c in sweep.controllers(road)
        ]
        passive = [
            (c.current, runs[c]["rms_driver_acc"].mean, runs[c]["rms_stroke"].mean)
            for c in sorted(
                (c for c in runs if c.current is not None), key=lambda c: c.current
            )
        ]
        panels.append((sweep.label(road), points, passive))
    out = figures.comfort_travel(panels, inp.figures / "comfort_travel.png")
    doc.image(
        inp.figure_src(out),
        "Comfort against travel per road: rms driver acceleration against rms damper "
        "stroke, means over the road seeds; every controller a point, the constant "
        "currents of the passive sweep a curve.",
    )


def figures_section(doc: Doc, inp: Inputs) -> None:
    doc.heading(1, "Figures")
    for fn in (convergence, predictions, series, bars, comfort_travel):
        part(doc, inp, fn)
