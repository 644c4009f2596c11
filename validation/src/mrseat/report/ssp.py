"""Section: the vehicle-level system `SeatSuspension.ssp` under fmpy's SSP runner, libcosim and
our master (`python -m mrseat.ssp_engines`)."""

from __future__ import annotations

from .document import Doc, part
from .inputs import Inputs
from .reading import Unavailable, read_json

RMS_TOLERANCE = (
    0.005  # the engines' rms against the Table 4 pipeline's (tests/python/test_ssp.py)
)


def agreement(doc: Doc, inp: Inputs) -> None:
    path = inp.ssp / "agreement.json"
    a = read_json(path)
    if not isinstance(a, dict) or not isinstance(a.get("engines"), dict):
        raise Unavailable(f"`{path}` holds no `engines` table")
    doc.para(
        f"`{a['ssp']}` on its nominal scenario (class D, 1 m/s, road seed 0, the controller's "
        f"defaults), {a['stop_time_s']:g} s at {1e3 * a['step_s']:g} ms, rms driver acceleration "
        f"after {a['drop_first_s']:g} s; the Table 4 pipeline gives "
        f"{a['pipeline_rms_driver_acc']:.4f} m/s² for the same run."
    )
    rows = []
    for name, e in a["engines"].items():
        rows.append(
            [
                name,
                f"{e['wall_s']:.2f}",
                f"{e['rms_driver_acc']:.4f}",
                f"{100 * e['vs_master']:+.3f} %",
                f"{e['max_diff_over_rms']:.2e}",
            ]
        )
    doc.table(
        ["engine", "wall [s]", "rms [m/s²]", "vs our master", "max |diff| / rms"], rows
    )
    worst = max(abs(e["vs_master"]) for e in a["engines"].values())
    verdict = "within" if worst <= RMS_TOLERANCE else "**outside**"
    doc.para(
        f"The engines agree with our master {verdict} {100 * RMS_TOLERANCE:g} % in the rms "
        f"(largest {100 * worst:.2f} %). They differ pointwise because they couple in another "
        "order: fmpy's runner and libcosim step every FMU at once (Jacobi), so the command and "
        "the force reach the plant one step later, while our master updates them in order within "
        "a step and holds the force at its step mean — a first-order difference in the step."
    )


def ssp_section(doc: Doc, inp: Inputs) -> None:
    doc.heading(2, "Vehicle-level system (SSP) in other engines")
    part(doc, inp, agreement)
