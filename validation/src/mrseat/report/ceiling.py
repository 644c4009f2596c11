"""Section: the causal ceiling (`python -m mrseat.optimum.ceiling_matrix`): per road, the gap
share of the receding-horizon optimum with the true state and model against the road preview
``P`` and the horizon ``H``, beside the model predictive controller of the FMU."""

from __future__ import annotations

import numpy as np

from .document import Doc, fmt
from .inputs import Inputs
from .reading import Unavailable, read_json

MPC = "mpc"


def _mpc_shares(inp: Inputs, seed: int) -> dict[str, dict[str, float]]:
    """The MPC's gap share per road and sensing mode on the optimum's runs of ``seed`` (the
    same span and metric as the ceiling's)."""
    if inp.optimum is None:
        return {}
    index = read_json(inp.optimum / "optimum.json")
    out: dict[str, dict[str, float]] = {}
    for r in index["runs"]:
        if r["status"] != "ok" or r["study"] or r["seed"] != seed:
            continue
        summary = read_json(inp.optimum / r["summary"])
        out[r["road"]] = {
            mode: s["gap_share"][MPC]
            for mode, s in summary["sensing"].items()
            if MPC in s["gap_share"]
        }
    return out


def ceiling_section(doc: Doc, inp: Inputs) -> None:
    doc.heading(2, "The causal ceiling")
    if inp.ceiling is None:
        doc.unavailable(
            "no causal ceiling given (`python -m mrseat.report --ceiling DIR`, the output "
            "of `python -m mrseat.optimum.ceiling_matrix`)"
        )
        return
    try:
        c = read_json(inp.ceiling / "ceiling.json")
    except Unavailable as e:
        doc.unavailable(str(e))
        return
    for f in c["failures"]:
        doc.missing.append(f"causal ceiling: {f}")
    doc.para(
        "What a causal law could reach: at every 10 ms the currents of the next `H` s are "
        "optimised with the true state and the true model on the road as a causal law "
        "predicts it (known for the first `P` s, the preview; held at its last height "
        "after that), the first 10 ms applied to the exact plant. `P = 0` is the "
        "model-based causal law with a perfect state; as `P` grows it tends to the full "
        "optimum, which knows the whole road. Road seed "
        f"{c['seed']}, metric over [{c['drop_s']:g}, {c['span_s']:g}] s (the optimum's); "
        "gap share as in the optimum's section, against the full optimum and the best "
        "constant current of this span. The MPC column: `mpc` at the FMU's defaults on the "
        "same road and metric (ideal sensing; with realistic sensing in brackets), which "
        "re-decides every 1 ms rather than every 10 ms and carries a terminal cost, so it "
        "can exceed the short-horizon ceiling."
        + (" (**CI size**)." if c["quick"] else "")
    )
    mpc = _mpc_shares(inp, c["seed"])
    rows, audits = [], []
    for road, r in sorted(c["roads"].items()):
        for x in r["runs"]:
            audits += x["audit"]
            rows.append(
                [
                    road,
                    f"{1e3 * x['preview']:g}",
                    f"{x['horizon']:g}",
                    fmt(x["fmu_replay"], 4),
                    fmt(x["gap_share"], 2),
                    f"{x['unconverged']} / {x['solves']}",
                ]
            )
        shares = mpc.get(road, {})
        modes = list(shares)
        rows.append(
            [
                road,
                "MPC",
                "",
                "",
                (
                    fmt(shares[modes[0]], 2)
                    + (
                        " ("
                        + ", ".join(f"{m}: {fmt(shares[m], 2)}" for m in modes[1:])
                        + ")"
                        if len(modes) > 1
                        else ""
                    )
                )
                if modes
                else "not run",
                "",
            ]
        )
        rows.append(
            [
                road,
                "optimum / best constant",
                "",
                f"{fmt(r['optimum'], 4)} / {fmt(r['best_constant'], 4)}",
                "1 / 0",
                f"at {r['best_current']:.2f} A",
            ]
        )
    doc.table(
        [
            "road",
            "preview P [ms]",
            "horizon H [s]",
            "rms driver acc. [m/s²]",
            "gap share",
            "decisions at the iteration cap",
        ],
        rows,
    )
    audit = (
        f"Every 100th decision is also solved by IPOPT: over {len(audits)} audited "
        f"decisions the fast solver's cost is at most {100 * max(audits):.2g} % above "
        f"IPOPT's (median {100 * float(np.median(audits)):.2g} %; negative: below)."
        if audits
        else "No run is long enough for an IPOPT audit (every 100th decision)."
    )
    doc.para(
        "Checks (the study exits non-zero otherwise): each run's currents replayed through "
        "`MRDamper.fmu` give its exact replay's cost within 1 %, and no ceiling is below "
        f"the full optimum of its span. {audit} Wall time {c['wall_s'] / 60:.1f} min."
    )
