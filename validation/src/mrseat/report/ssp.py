"""Section: the vehicle-level system `SeatSuspension.ssp` under fmpy's SSP runner, libcosim, Ecos
and our master (`python -m mrseat.ssp_engines`), on its nominal parameter set and on the others
(the controller's presets)."""

from __future__ import annotations

from .document import Doc, part
from .inputs import Inputs
from .reading import Unavailable, read_json

RMS_TOLERANCE = (
    0.005  # the engines' rms against the Table 4 pipeline's (tests/python/test_ssp.py)
)


def _agreement(inp: Inputs) -> dict:
    path = inp.ssp / "agreement.json"
    a = read_json(path)
    if not isinstance(a, dict) or not isinstance(a.get("engines"), dict):
        raise Unavailable(f"`{path}` holds no `engines` table")
    return a


def agreement(doc: Doc, inp: Inputs) -> None:
    a = _agreement(inp)
    doc.para(
        f"`{a['ssp']}` on its parameter set `nominal` (class D, 1 m/s, road seed 0, the "
        f"controller's defaults), {a['stop_time_s']:g} s at {1e3 * a['step_s']:g} ms, rms driver "
        f"acceleration after {a['drop_first_s']:g} s; the Table 4 pipeline gives "
        f"{a['pipeline_rms_driver_acc']:.4f} m/s² for the same run. Wall time: loading and "
        "initialising the FMUs included, the SSP's unpacking not."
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
    others = [n for n in a["engines"] if n != "master"]
    doc.para(
        f"The engines ({', '.join(others)}) agree with our master {verdict} "
        f"{100 * RMS_TOLERANCE:g} % in the rms (largest {100 * worst:.2f} %). They differ "
        "pointwise because they couple in another order: the SSP engines step every FMU at "
        "once (Jacobi), so the command and the force reach the plant one step later, while our "
        "master updates them in order within a step and holds the force at its step mean — a "
        "first-order difference in the step."
    )


def parameter_sets(doc: Doc, inp: Inputs) -> None:
    a = _agreement(inp)
    sets = a.get("parameter_sets")
    if not isinstance(sets, dict) or not sets:
        raise Unavailable(
            f"`{inp.ssp / 'agreement.json'}` holds no `parameter_sets` (an older run)"
        )
    doc.para(
        "The other parameter sets of the SSP, each the nominal scenario with other values "
        "(below), under every engine beside our master on the same set: an engine applies a set "
        "when its run follows the master's on that set (as on `nominal`) and moves from its own "
        "nominal run as the master's does. libcosim and Ecos drop FMI 2.0 Enumeration variables "
        "when they load an FMU, so they cannot apply a set whose Enumeration values differ from "
        "the FMUs' start values; such a run is refused, with the reason, rather than run as "
        "another system."
    )
    nominal = a.get("nominal_values", {})
    doc.items(
        f"`{name}`: `nominal` with "
        + ", ".join(
            f"`{k} = {v}`" for k, v in s["values"].items() if nominal.get(k) != v
        )
        for name, s in sets.items()
    )
    rows = []
    refused: list[str] = []
    worst = 0.0
    for name, s in sets.items():
        for engine, e in s["engines"].items():
            if "refused" in e:
                refused.append(f"{engine} refused `{name}`: {e['refused']}")
                rows.append([f"`{name}`", engine, "—", "—", "—", "refused (below)"])
                continue
            if engine != "master":
                worst = max(worst, abs(e["vs_master"]))
            rows.append(
                [
                    f"`{name}`",
                    engine,
                    f"{e['wall_s']:.2f}",
                    f"{e['rms_driver_acc']:.4f}",
                    f"{100 * e['vs_master']:+.3f} %",
                    f"{100 * e['vs_nominal']:+.3f} %",
                ]
            )
    doc.table(
        [
            "set",
            "engine",
            "wall [s]",
            "rms [m/s²]",
            "vs our master (same set)",
            "vs its nominal run",
        ],
        rows,
    )
    doc.items(refused)
    verdict = "within" if worst <= RMS_TOLERANCE else "**outside**"
    doc.para(
        f"The engines that ran a set agree with our master on it {verdict} "
        f"{100 * RMS_TOLERANCE:g} % in the rms (largest {100 * worst:.2f} %)."
    )


def ssp_section(doc: Doc, inp: Inputs) -> None:
    doc.heading(2, "Vehicle-level system (SSP) in other engines")
    part(doc, inp, agreement)
    part(doc, inp, parameter_sets)
