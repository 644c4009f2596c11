"""Section: Table 4 (rms driver acceleration) beside the paper's, reductions, per-road tables,
the passive sweep."""

from __future__ import annotations

import dataclasses

import numpy as np

from mrseat.scenarios import Control, Road

from .document import Doc, fmt, part, pct
from .inputs import Inputs
from .names import (
    ADRC,
    ANFIS,
    BEST_PASSIVE,
    CSA,
    ICSA,
    PASSIVE,
    SH_ADD,
    SKYHOOK,
)
from .paper import PAPER, paper_key, paper_row
from .reading import Unavailable
from .stats import Stats, paired, paired_reduction, reduction


def main_table(doc: Doc, inp: Inputs) -> None:
    sweep = inp.sweep()
    roads = sweep.roads
    if not any(sweep.strategy(r, s) for r in roads for s in ADRC):
        raise Unavailable(
            f"the sweep has no run of the paper's ADRC strategies ({', '.join(ADRC)})"
        )
    # Rows keyed by (short label, variant); the paper's numbers beside the row that runs the
    # strategy as the paper does (`Sweep.paper_control`).
    paper_values = {r: dict(zip(ADRC, paper_row(r) or ())) for r in roads}
    paper_controls = {
        r: {
            c: paper_values[r][s]
            for s in paper_values[r]
            if (c := sweep.paper_control(r, s)) is not None
        }
        for r in roads
    }
    cells: dict[tuple[str, str | None], dict[Road, tuple[str, float | None]]] = {}
    for r in roads:
        for row in sweep.rows(r):
            text = row.metrics["rms_driver_acc"].text(minmax=False)
            key = (row.short, row.variant)
            if (
                row.control is None
            ):  # the best constant current: its current in the cell
                text += row.short[len(BEST_PASSIVE) :]
                key = (BEST_PASSIVE, None)
            paper = paper_controls[r].get(row.control) if row.control else None
            cells.setdefault(key, {})[r] = (text, paper)
    rows = [
        [short, variant or "—"]
        + [
            c
            for r in roads
            for c in (
                by_road[r][0] if r in by_road else "—",
                fmt(by_road[r][1]) if r in by_road else "—",
            )
        ]
        for (short, variant), by_road in cells.items()
    ]
    seeds = sorted({k[2] for k in sweep.names})
    doc.para(
        "rms of the driver's vertical acceleration z̈_b [m/s²] over the evaluated "
        f"window: ours as mean ± sample std over {len(seeds)} road seed(s) (min–max "
        "in the per-road tables below), the paper's Table 4 beside it."
    )
    doc.table(
        ["control", "variant"] + [c for r in roads for c in (sweep.label(r), "paper")],
        rows,
    )
    diffs = []
    for s in ADRC:
        row = [sweep.short_label(s)]
        for r in roads:
            m, p = sweep.strategy(r, s), paper_values[r].get(s)
            ok = m is not None and p is not None
            row.append(pct(100 * (m["rms_driver_acc"].mean - p) / p) if ok else "—")
        diffs.append(row)
    doc.para("Ours − paper, relative to the paper's value:")
    doc.table(["control"] + [sweep.label(r) for r in roads], diffs)


def reductions(doc: Doc, inp: Inputs) -> None:
    sweep = inp.sweep()
    rows = []
    for road in sweep.roads:
        m = {s: sweep.strategy(road, s) for s in ADRC}
        if any(v is None for v in m.values()):
            continue
        row = [sweep.label(road)]
        for other in (CSA, ANFIS):
            a, b = m[other]["rms_driver_acc"], m[ICSA]["rms_driver_acc"]
            seeds = paired_reduction(a, b)
            row.append(pct(reduction(a.mean, b.mean)))
            row.append(
                f"{seeds.min():+.1f} to {seeds.max():+.1f} %" if seeds.size else "—"
            )
            key = paper_key(road)
            if key:
                p = PAPER["table4"][key]
                stated = PAPER["reductions"][key][0 if other == CSA else 1]
                row += [
                    f"{stated:g} %",
                    f"{reduction(p[ADRC.index(other)], p[2]):.2f} %",
                ]
            else:
                row += ["—", "—"]
        rows.append(row)
    if not rows:
        raise Unavailable(
            "no road of the sweep has all three of the paper's ADRC strategies"
        )
    doc.para(
        "Reduction of ICSA-ANFIS-ADRC's rms driver acceleration, (a − b)/a with a "
        "the other controller and b ICSA (the paper's Sect. 5.2 rule), from the "
        "means; per seed: the same over paired road seeds; paper: the percentage "
        "its text states, and the one its Table 4 gives."
    )
    doc.table(
        [
            "road",
            "vs CSA: ours",
            "per seed",
            "paper (text)",
            "paper (Table 4)",
            "vs ANFIS: ours",
            "per seed",
            "paper (text)",
            "paper (Table 4)",
        ],
        rows,
    )


def _versus(base: Stats, other: Stats) -> tuple[str, str]:
    """``other`` against ``base``: the mean difference in % of ``base`` and how many
    paired seeds are below it."""
    d = paired(base, other)
    text = pct(100 * (other.mean - base.mean) / base.mean)
    return text, f"{int(np.sum(d < 0))}/{d.size} seeds below" if d.size else "—"


def against_baselines(doc: Doc, inp: Inputs) -> None:
    sweep = inp.sweep()
    rows = []
    for road in sweep.roads:
        bp = sweep.best_passive(road)
        for c in sweep.controllers(road):
            if c.strategy in PASSIVE:
                continue
            acc = sweep.runs[road][c]["rms_driver_acc"]
            row = [
                sweep.label(road),
                sweep.short_label(c.strategy),
                sweep.variant(c),
                acc.text(minmax=False),
            ]
            for anchor in (SKYHOOK, SH_ADD):
                same = sweep.runs[road].get(dataclasses.replace(c, strategy=anchor))
                base = same or sweep.strategy(road, anchor)
                row += (
                    _versus(base["rms_driver_acc"], acc)
                    if base and c.strategy != anchor
                    else ("—", "—")
                )
            row += _versus(bp[1]["rms_driver_acc"], acc) if bp else ("—", "—")
            rows.append(row)
    if not rows:
        raise Unavailable("the sweep has no controller runs")
    doc.para(
        "Each controller against skyhook on-off and the mixed skyhook-ADD law (each with "
        "the same parameters, sensors and noise where the sweep ran it, else the paper's "
        "reading) and against the best constant current of the road: mean difference of the rms driver acceleration in "
        "% of the baseline (negative: better), and on how many paired road seeds the "
        "controller is below the baseline."
    )
    doc.table(
        [
            "road",
            "control",
            "variant",
            "rms driver [m/s²]",
            "vs skyhook",
            "paired seeds",
            "vs sh_add",
            "paired seeds",
            "vs best constant current",
            "paired seeds",
        ],
        rows,
    )


def per_road(doc: Doc, inp: Inputs) -> None:
    sweep = inp.sweep()
    doc.heading(2, "All controls and metrics, per road")
    doc.para(
        "Means over the road seeds; rms driver acceleration also with ± std "
        "(min–max). W_k: ISO 2631-1 weighted rms; VDV in m/s^1.75; SEAT: weighted "
        "seat over cab-floor rms; force error: rms(force − limited demand); clipped "
        "steps: share of steps whose force command (before the limiter) differs from "
        "the force demand (after it)."
    )
    for road in sweep.roads:
        doc.heading(3, sweep.label(road))
        rows = []
        for r in sweep.rows(road):
            m = r.metrics
            rows.append(
                [
                    r.short,
                    r.variant or "—",
                    m["rms_driver_acc"].text(),
                    fmt(m["wk_rms_driver"].mean),
                    fmt(m["vdv_driver"].mean),
                    fmt(m["seat_pct"].mean, 1),
                    fmt(1e3 * m["rms_stroke"].mean, 2),
                    fmt(1e3 * m["peak_stroke"].mean, 2),
                    fmt(m["rms_current"].mean, 3),
                    fmt(m["rms_force_error"].mean, 2),
                    fmt(100 * m["clipped_share"].mean, 1),
                    str(m["rms_driver_acc"].n),
                ]
            )
        doc.table(
            [
                "control",
                "variant",
                "rms driver [m/s²]",
                "W_k rms [m/s²]",
                "VDV",
                "SEAT [%]",
                "rms stroke [mm]",
                "peak stroke [mm]",
                "rms current [A]",
                "force error [N]",
                "clipped steps [%]",
                "seeds",
            ],
            rows,
        )


def passive_sweep(doc: Doc, inp: Inputs) -> None:
    sweep = inp.sweep()
    roads = [r for r in sweep.roads if sweep.best_passive(r) is not None]
    if not roads:
        raise Unavailable("the sweep has no constant-current (passive) runs")
    currents = sorted(
        {c.current for r in roads for c in sweep.runs[r] if c.current is not None}
    )
    rows = []
    for i in currents:
        row = [f"{i:g}"]
        for r in roads:
            m = sweep.runs[r].get(Control(None, i))
            cell = fmt(m["rms_driver_acc"].mean) if m else "—"
            row.append(f"**{cell}**" if sweep.best_passive(r)[0] == i else cell)
        rows.append(row)
    doc.heading(2, "Passive sweep")
    doc.para(
        "Mean rms driver acceleration [m/s²] per constant current (applied by the "
        "master to MRDamper.fmu); the best per road in bold."
    )
    doc.table(["current [A]"] + [sweep.label(r) for r in roads], rows)


def controls(doc: Doc, inp: Inputs) -> None:
    """The short labels of the tables and figures, each said once with what it does."""
    doc.para("Controls in the tables and figures (short label: what it is):")
    doc.items(inp.sweep().strategy_legend())


def table4_section(doc: Doc, inp: Inputs) -> None:
    doc.heading(1, "Table 4: rms driver acceleration (ours beside the paper's)")
    for fn in (
        controls,
        main_table,
        reductions,
        against_baselines,
        per_road,
        passive_sweep,
    ):
        part(doc, inp, fn)
