"""Section: the sweep runs that failed or were skipped, and the wall time of each stage."""

from __future__ import annotations

from .document import Doc, part
from .inputs import Inputs
from .reading import Unavailable, read_json


def failed(doc: Doc, inp: Inputs) -> None:
    path = inp.sweep_dir / "summary.json"
    summary = read_json(path)
    if not isinstance(summary, dict):
        raise Unavailable(f"`{path}` is not a JSON object")
    counts = summary.get("counts")
    if isinstance(counts, dict):
        doc.para(
            f"Runs of the sweep: {summary.get('runs', sum(counts.values()))} ("
            + ", ".join(f"{n} {status}" for status, n in counts.items())
            + ")."
        )
    fails = summary.get("failed") or []
    skips = summary.get("skipped") or []
    if not fails and not skips:
        doc.para("No run failed or was skipped.")
    if fails:
        doc.table(
            ["failed run", "step", "time [s]", "message"],
            [
                [
                    str(f.get("name")),
                    "—" if f.get("step") is None else str(f["step"]),
                    "—" if f.get("time") is None else f"{f['time']:g}",
                    str(f.get("error")),
                ]
                for f in fails
            ],
        )
    if skips:
        doc.table(
            ["skipped run", "reason"],
            [[str(s.get("name")), str(s.get("reason"))] for s in skips],
        )


def timings(doc: Doc, inp: Inputs) -> None:
    path = inp.out / "timings.json"
    data = read_json(path)

    def number(x) -> bool:
        return isinstance(x, (int, float)) and not isinstance(x, bool)

    if not isinstance(data, dict) or not all(
        isinstance(v, dict) and number(v.get("wall_s")) and number(v.get("cpu_s"))
        for v in data.values()
    ):
        raise Unavailable(
            f"`{path}` is not an object of stage: {{wall_s, cpu_s}} (seconds)"
        )
    rows = [
        [
            str(k),
            f"{v['wall_s']:.0f}",
            f"{v['cpu_s']:.0f}",
            f"{v['cpu_s'] / max(v['wall_s'], 1):.2f}",
        ]
        for k, v in data.items()
    ]
    wall = sum(v["wall_s"] for v in data.values())
    cpu = sum(v["cpu_s"] for v in data.values())
    rows.append(
        [
            "**total**",
            f"**{wall:.0f}**",
            f"**{cpu:.0f}**",
            f"**{cpu / max(wall, 1):.2f}**",
        ]
    )
    doc.table(["stage", "wall time [s]", "CPU time [s]", "cores busy"], rows)
    doc.para(
        "CPU time is user + system time of the stage's processes (bash's `times`); "
        "cores busy = CPU / wall (the machine's cores bound it)."
    )


def runs_section(doc: Doc, inp: Inputs) -> None:
    doc.heading(1, "Sweep runs that failed or were skipped")
    part(doc, inp, failed)
    doc.heading(1, "Wall and CPU time of each stage")
    part(doc, inp, timings)
