"""The report's SSP section (`mrseat.report.ssp`) from a `python -m mrseat.ssp_engines` output:
every engine's wall time and agreement on `nominal`, and every other parameter set per engine,
an engine's refusal with its reason."""

import json

from mrseat.report.document import Doc
from mrseat.report.inputs import Inputs
from mrseat.report.ssp import ssp_section


def _row(rms, vs_master, nominal=None):
    row = {
        "wall_s": 0.5,
        "rms_driver_acc": rms,
        "vs_master": vs_master,
        "max_diff_over_rms": 0.2,
    }
    if nominal is not None:
        row["vs_nominal"] = nominal
    return row


def _agreement(with_sets=True):
    a = {
        "ssp": "dist/SeatSuspension.ssp",
        "stop_time_s": 10.0,
        "step_s": 1e-3,
        "drop_first_s": 5.0,
        "engines": {
            "fmpy": _row(0.4383, 0.0023),
            "libcosim": _row(0.4383, 0.0024),
            "ecos": _row(0.4383, 0.0023),
            "master": _row(0.4373, 0.0),
        },
        "pipeline_rms_driver_acc": 0.4373,
        "nominal_values": {"SeatCab.road_class": "D"},
    }
    if with_sets:
        a["parameter_sets"] = {
            "paper": {
                "values": {
                    "SeatCab.road_class": "D",
                    "SeatController.preset": "paper",
                },
                "engines": {
                    "fmpy": _row(0.4422, 0.0033, 0.0089),
                    "libcosim": {"refused": "SeatController.preset is an Enumeration"},
                    "ecos": {"refused": "SeatController.preset is an Enumeration"},
                    "master": _row(0.4407, 0.0, 0.0078),
                },
            }
        }
    return a


def _render(tmp_path, a):
    (tmp_path / "agreement.json").write_text(json.dumps(a), encoding="utf-8")
    doc = Doc("t")
    ssp_section(doc, Inputs(tmp_path, tmp_path, tmp_path, tmp_path, ssp=tmp_path))
    return doc


def test_section_shows_every_engine_and_set(tmp_path):
    doc = _render(tmp_path, _agreement())
    md = doc.markdown()
    assert not doc.missing, doc.missing
    for engine in ("fmpy", "libcosim", "ecos", "master"):
        assert f"| {engine} |" in md, engine
    assert "(fmpy, libcosim, ecos)" in md
    assert "`paper`: `nominal` with `SeatController.preset = paper`" in md
    assert "libcosim refused `paper`: SeatController.preset is an Enumeration" in md
    assert "+0.890 %" in md  # fmpy's paper run against its nominal run
    assert "within 0.5 %" in md


def test_an_older_output_without_sets_is_a_note(tmp_path):
    doc = _render(tmp_path, _agreement(with_sets=False))
    assert len(doc.missing) == 1 and "parameter_sets" in doc.missing[0]
