"""Section: the semi-active optimum (`python -m mrseat.optimum.matrix`) per Table 4 road and
every controller's share of the gap best constant current → optimum."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .document import Doc, fmt, part
from .inputs import Inputs
from .reading import Unavailable, read_json


@dataclass(frozen=True)
class Runs:
    index: dict  # optimum.json
    by_study: dict[str, dict[str, list[dict]]]  # ok runs' summaries by study and road
    failed: list[dict]  # the index's entries of the runs that are not ok


def _runs(inp: Inputs) -> Runs:
    """optimum.json and the summaries it names, read once for the section; studies are
    "" (nominal), "wk" and "long"."""
    if inp.optimum is None:
        raise Unavailable(
            "no optimum given (`python -m mrseat.report --optimum DIR`, the output of "
            "`python -m mrseat.optimum.matrix`)"
        )
    index = read_json(inp.optimum / "optimum.json")
    if not isinstance(index, dict) or not isinstance(index.get("runs"), list):
        raise Unavailable(f"`{inp.optimum / 'optimum.json'}` holds no list `runs`")
    by_study: dict[str, dict[str, list[dict]]] = {}
    failed = []
    for r in index["runs"]:
        if r["status"] != "ok":
            failed.append(r)
            continue
        summary = read_json(inp.optimum / r["summary"])
        by_study.setdefault(r["study"], {}).setdefault(r["road"], []).append(summary)
    return Runs(index, by_study, failed)


def _shares(doc: Doc, by_road: dict[str, list[dict]], mode: str | None = None) -> None:
    """Every controller's gap share per road (mean over the seeds), in sensing ``mode``
    (``None``: the FMU's defaults, ideal sensing)."""
    roads = sorted(by_road)

    def shares(x: dict) -> dict[str, float]:
        return x["gap_share"] if mode is None else x["sensing"][mode]["gap_share"]

    names = list(shares(next(iter(by_road.values()))[0]))
    doc.table(
        ["controller (gap share)"] + roads,
        [
            [n] + [fmt(np.mean([shares(x)[n] for x in by_road[r]]), 2) for r in roads]
            for n in names
        ],
    )


def sensing_shares(doc: Doc, runs: Runs) -> None:
    """The gap shares with realistic sensing (the master's sensor noise on)."""
    by_road = runs.by_study.get("", {})
    if not by_road:
        raise Unavailable("no optimum run succeeded")
    modes = list(next(iter(by_road.values()))[0]["sensing"])[1:]
    for mode in modes:
        doc.para(
            f"Gap shares with sensing `{mode}`: the controller's estimates from the "
            "realistic sensor set (accelerometers with noise and bias, a noisy stroke "
            "sensor"
            + (", the cab floor accelerometer" if "cab" in mode else "")
            + "; the master's seeded noise, the filters told its variances) against the "
            "same optimum and best constant current:"
        )
        _shares(doc, by_road, mode)


def _smoothing(by_road: dict[str, list[dict]]) -> str:
    """What the smoothing of ``|·|`` did to these runs' windows, in a sentence."""
    worst, short, windows = 0.0, 0, 0
    for x in (x for s in by_road.values() for x in s):
        widths = [w["eps_reached"] for w in x["windows"]]
        short += sum(wd > min(x["settings"]["eps_continuation_mm_s"]) for wd in widths)
        windows += len(widths)
        worst = max(
            worst,
            *(
                e["nrms"]
                for e in x["smoothing_force_nrms"]
                if e["eps_mm_s"] == max(widths)
            ),
        )
    return (
        "The smoothing of the damper's non-smooth terms, at the narrowest width each "
        f"window's continuation reached, changes the forward force by at most "
        f"{100 * worst:.2g} % (normalised rms, on the damper test of docs/equations.md at "
        f"0, 1.5 and 3 A); {short} of {windows} windows kept a wider width than the "
        "continuation's last because IPOPT did not converge at the narrower one."
    )


def gap_table(doc: Doc, runs: Runs) -> None:
    index = runs.index
    for r in runs.failed:
        why = (
            r["error"]
            if r["status"] == "failed"
            else f"did not finish (status {r['status']}: the matrix was interrupted)"
        )
        doc.missing.append(f"optimum run {r['name']} failed: {why}")
        doc.para(f"**Failed:** {r['name']}: {why}.")
    by_road = runs.by_study.get("", {})
    if not by_road:
        raise Unavailable("no optimum run succeeded")
    first = next(iter(by_road.values()))[0]
    key, road, st = first["objective"], first["road"], first["settings"]
    doc.para(
        f"Offline optimal control of the coil current with the whole road known (CasADi + "
        f"IPOPT, `mrseat.optimum`): the same 3-DOF plant and Eq. 4 damper, `0 ≤ I ≤ I_max`, "
        f"objective the mean square of the driver acceleration over "
        f"[{road['drop_first']:g}, {road['duration']:g}] s; windows of {st['window_s']:g} s "
        f"of which {st['keep_s']:g} s are kept (receding, overlapping), current held over "
        f"{1e3 * st['hold_s']:g} ms. The optimum's cost is its current sequence replayed "
        "through `MRDamper.fmu`; every controller runs at the FMU's defaults (the tuned "
        "preset) with its strategy set. Gap share: (best constant − controller) / (best "
        "constant − optimum), mean over the seeds"
        + (" (**CI size**)." if index.get("quick") else ".")
    )
    rows = []
    worst_claim = 0.0
    for road_name in sorted(by_road):
        s = by_road[road_name]
        rows.append(
            [
                road_name,
                str(len(s)),
                fmt(np.mean([x["optimum"]["fmu_replay"][key] for x in s]), 4),
                fmt(np.mean([x["best_constant"]["metrics"][key] for x in s]), 4),
                fmt(np.mean([x["best_constant"]["current"] for x in s]), 2),
                f"{100 * np.mean([x['optimum']['interior_share'] for x in s]):.0f} %",
            ]
        )
        worst_claim = max(worst_claim, *(abs(x["optimum"]["fmu_vs_claim"]) for x in s))
    doc.table(
        [
            "road",
            "seeds",
            f"optimum {key} [m/s²]",
            "best constant [m/s²]",
            "at [A]",
            "optimum's current inside (0, I_max)",
        ],
        rows,
    )
    _shares(doc, by_road)
    doc.para(
        f"Checks (each run exits non-zero otherwise): the FMU replay gives the cost the NLP "
        f"claims within 1 % (largest difference {100 * worst_claim:.2f} %), and the optimum is "
        "at or below the best constant current and every controller on its road. "
        + _smoothing(by_road)
    )


def wk_table(doc: Doc, runs: Runs) -> None:
    """The W_k-weighted objective (ISO 2631-1), first seed of every road."""
    by_road = runs.by_study.get("wk")
    if not by_road:
        raise Unavailable("no W_k-weighted optimum run (the matrix's `wk` study)")
    doc.para(
        "The same optimum for the W_k-weighted driver acceleration (ISO 2631-1, the "
        "comfort weighting of vertical vibration): objective, best constant current and "
        "gap shares all in W_k-weighted rms."
    )
    rows = []
    for road_name in sorted(by_road):
        s = by_road[road_name]
        rows.append(
            [
                road_name,
                str(len(s)),
                fmt(
                    np.mean([x["optimum"]["fmu_replay"]["wk_rms_driver"] for x in s]), 4
                ),
                fmt(
                    np.mean(
                        [x["best_constant"]["metrics"]["wk_rms_driver"] for x in s]
                    ),
                    4,
                ),
                fmt(np.mean([x["best_constant"]["current"] for x in s]), 2),
            ]
        )
    doc.table(
        ["road", "seeds", "optimum W_k [m/s²]", "best constant W_k [m/s²]", "at [A]"],
        rows,
    )
    _shares(doc, by_road)
    doc.para(_smoothing(by_road))


def window_study(doc: Doc, runs: Runs) -> None:
    """Longer windows (more kept) on the same road and seed: the edges' effect."""
    by_study = runs.by_study
    long = by_study.get("long")
    if not long:
        raise Unavailable("no longer-window optimum run (the matrix's `long` study)")
    rows = []
    for road_name, long_runs in sorted(long.items()):
        for x in long_runs:
            seed = x["road"]["seed"]
            same = [
                n
                for n in by_study.get("", {}).get(road_name, [])
                if n["road"]["seed"] == seed
            ]
            if not same:
                raise Unavailable(f"no nominal optimum on {road_name} seed {seed}")
            nominal, key = same[0], x["objective"]
            a = nominal["optimum"]["fmu_replay"][key]
            b = x["optimum"]["fmu_replay"][key]
            rows.append(
                [
                    f"{road_name} seed {seed}",
                    f"{nominal['settings']['window_s']:g} / {nominal['settings']['keep_s']:g}",
                    fmt(a, 4),
                    f"{x['settings']['window_s']:g} / {x['settings']['keep_s']:g}",
                    fmt(b, 4),
                    f"{100 * (b / a - 1):+.2f} %",
                ]
            )
    doc.para(
        "Window edges: each window looks only its own length ahead, so its last seconds are "
        "optimised as if the ride ended there; only the first part is kept and the next "
        "window overlaps the rest. The same road solved with longer windows (and more kept) "
        "gives nearly the same optimum when the edges do not matter:"
    )
    doc.table(
        [
            "road",
            "window / kept [s]",
            "optimum",
            "longer window / kept [s]",
            "optimum",
            "change",
        ],
        rows,
    )


def optimum_section(doc: Doc, inp: Inputs) -> None:
    doc.heading(2, "The semi-active optimum (the physical limit)")
    try:
        runs = _runs(inp)
    except Unavailable as e:
        doc.unavailable(str(e))
        return
    for fn in (gap_table, sensing_shares):
        part(doc, inp, lambda d, _, fn=fn: fn(d, runs))
    if not runs.index.get("studies"):
        doc.para(
            "The optimum's studies (a second road seed, the W_k-weighted objective on "
            "every road, longer windows on the 2 m/s shock road, all at 20 s per road) are "
            "not part of this run: `validation/run --studies` adds them."
        )
        return
    for fn in (wk_table, window_study):
        part(doc, inp, lambda d, _, fn=fn: fn(d, runs))
