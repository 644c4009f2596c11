"""Section: the importer cross-check (`python -m mrseat.crosscheck`): the subset of scenarios
both masters ran and the largest deviation of every column."""

from __future__ import annotations

from .document import Doc
from .inputs import Inputs
from .reading import Unavailable, read_json


def crosscheck_section(doc: Doc, inp: Inputs) -> None:
    doc.heading(2, "Importer cross-check: the native master against fmpy")
    if inp.crosscheck is None:
        doc.unavailable(
            "no cross-check given (`python -m mrseat.report --crosscheck DIR`, the output "
            "of `python -m mrseat.crosscheck`)"
        )
        return
    try:
        c = read_json(inp.crosscheck / "crosscheck.json")
    except Unavailable as e:
        doc.unavailable(str(e))
        return
    worst = c["largest_deviation"]
    for name, f in c["failures"].items():
        doc.missing.append(f"cross-check: {name} fails in {', '.join(f)}")
    doc.para(
        "Every sweep of this report runs on the native master (Rust, the FMUs through the "
        "`fmi` importer). The fmpy master runs a fixed subset of "
        f"{len(c['scenarios'])} scenarios of {c['duration_s']:g} s beside it, and every "
        "recorded column is compared (deviation: the largest difference relative to the "
        f"column's largest magnitude; tolerance {c['tolerance']:g}, which the damper's "
        "error-controlled integration sets, see `mrseat.crosscheck`). Wall "
        f"time: native {c['wall_s']['native']:.1f} s, fmpy {c['wall_s']['fmpy']:.1f} s. "
        "The subset: " + ", ".join(f"`{s}`" for s in c["scenarios"]) + "."
    )
    doc.table(
        ["column", "largest deviation", "scenario"],
        [
            [
                k,
                f"{d:.2e}",
                max(
                    c["per_scenario"],
                    key=lambda s, k=k: c["per_scenario"][s]["checked"][k],
                ),
            ]
            for k, d in worst.items()
        ],
    )
    parted = {n: d for n, d in c["per_scenario"].items() if d["horizon_s"] is not None}
    if parted:
        doc.para(
            "In these scenarios the loop amplifies differences far below the masters' "
            f"agreement: the native master's own twins (the plant's k_s changed by "
            f"±{c['twin']:g}) part from it at the time given. Their columns are compared "
            "sample by sample before it, and by their rms over the whole run after it "
            f"(tolerance {c['rms_tolerance']:g})."
        )
        doc.table(
            [
                "scenario",
                "twins part at (s)",
                "largest deviation before",
                "largest rms deviation",
            ],
            [
                [
                    n,
                    f"{d['horizon_s']:.3f}",
                    f"{max(d['checked'].values()):.2e}",
                    f"{max(d['rms_deviation'].values()):.2e}",
                ]
                for n, d in parted.items()
            ],
        )
    doc.para(
        "**Failed**: "
        + "; ".join(f"{n}: {', '.join(f)}" for n, f in c["failures"].items())
        + "."
        if c["failures"]
        else "Every scenario agrees within the tolerances."
    )
