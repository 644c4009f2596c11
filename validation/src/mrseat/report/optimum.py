"""Section: the semi-active optimum (`python -m mrseat.optimum.matrix`) per Table 4 road and
every controller's share of the gap best constant current → optimum."""

from __future__ import annotations

import numpy as np

from .document import Doc, fmt, part
from .inputs import Inputs
from .reading import Unavailable, read_json


def _runs(inp: Inputs) -> tuple[dict, dict[str, list[dict]], list[dict]]:
    """optimum.json, the ok runs' summaries by road, and the failed runs."""
    if inp.optimum is None:
        raise Unavailable(
            "no optimum given (`python -m mrseat.report --optimum DIR`, the output of "
            "`python -m mrseat.optimum.matrix`)"
        )
    index = read_json(inp.optimum / "optimum.json")
    if not isinstance(index, dict) or not isinstance(index.get("runs"), list):
        raise Unavailable(f"`{inp.optimum / 'optimum.json'}` holds no list `runs`")
    by_road: dict[str, list[dict]] = {}
    failed = []
    for r in index["runs"]:
        if r["status"] != "ok":
            failed.append(r)
            continue
        by_road.setdefault(r["road"], []).append(read_json(inp.optimum / r["summary"]))
    return index, by_road, failed


def gap_table(doc: Doc, inp: Inputs) -> None:
    index, by_road, failed = _runs(inp)
    for r in failed:
        doc.missing.append(
            f"optimum on {r['road']} seed {r['seed']} failed: {r['error']}"
        )
        doc.para(f"**Failed:** {r['road']} seed {r['seed']}: {r['error']}.")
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
    names = list(first["gap_share"])
    roads = sorted(by_road)
    rows, shares = [], {n: [] for n in names}
    worst_claim, worst_smooth = 0.0, 0.0
    for road_name in roads:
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
        for n in names:
            shares[n].append(np.mean([x["gap_share"][n] for x in s]))
        worst_claim = max(worst_claim, *(abs(x["optimum"]["fmu_vs_claim"]) for x in s))
        for x in s:
            final = min(x["settings"]["eps_continuation_mm_s"])
            worst_smooth = max(
                worst_smooth,
                *(
                    e["nrms"]
                    for e in x["smoothing_force_nrms"]
                    if e["eps_mm_s"] == final
                ),
            )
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
    doc.table(
        ["controller (gap share)"] + roads,
        [[n] + [fmt(v, 2) for v in shares[n]] for n in names],
    )
    doc.para(
        f"Checks (each run exits non-zero otherwise): the FMU replay gives the cost the NLP "
        f"claims within 1 % (largest difference {100 * worst_claim:.2f} %), and the optimum is "
        "at or below the best constant current and every controller on its road. The "
        "smoothing of the damper's non-smooth terms, at the last continuation stage, changes "
        f"the forward force by at most {100 * worst_smooth:.2g} % (normalised rms, on the "
        "damper test of docs/equations.md at 0, 1.5 and 3 A)."
    )


def optimum_section(doc: Doc, inp: Inputs) -> None:
    doc.heading(2, "The semi-active optimum (the physical limit)")
    part(doc, inp, gap_table)
