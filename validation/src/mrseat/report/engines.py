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
    failed = [k for k, d in worst.items() if not d <= c["tolerance"]]
    for k in failed:
        doc.missing.append(f"cross-check: column {k} deviates by {worst[k]:.3g}")
    doc.para(
        "Every sweep of this report runs on the native master (Rust, the FMUs through the "
        "`fmi` importer). The fmpy master runs a fixed subset of "
        f"{len(c['scenarios'])} scenarios of {c['duration_s']:g} s beside it, and every "
        "recorded column is compared (deviation: the largest difference over the run "
        f"relative to the column's largest magnitude; tolerance {c['tolerance']:g}, which "
        "the damper's error-controlled integration sets, see `mrseat.crosscheck`). Wall "
        f"time: native {c['wall_s']['native']:.1f} s, fmpy {c['wall_s']['fmpy']:.1f} s. "
        "The subset: " + ", ".join(f"`{s}`" for s in c["scenarios"]) + "."
    )
    doc.table(
        ["column", "largest deviation", "scenario"],
        [
            [
                k,
                f"{d:.2e}",
                max(c["per_scenario"], key=lambda s, k=k: c["per_scenario"][s][k]),
            ]
            for k, d in worst.items()
        ],
    )
    doc.para(
        "**Failed**: " + ", ".join(failed) + "."
        if failed
        else "Every column agrees within the tolerance."
    )
