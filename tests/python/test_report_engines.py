"""The report's cross-check and causal-ceiling sections on hand-made inputs: what they state is
what the inputs say, a failed check is a missing part (the report command then fails)."""

import json
from pathlib import Path

from mrseat.report.ceiling import ceiling_section
from mrseat.report.document import Doc
from mrseat.report.engines import crosscheck_section
from mrseat.report.inputs import Inputs


def _inputs(tmp_path: Path, **kw) -> Inputs:
    return Inputs(tmp_path, tmp_path, tmp_path, tmp_path, **kw)


def _crosscheck(tmp_path: Path, worst_force: float) -> Path:
    d = tmp_path / "crosscheck"
    d.mkdir()
    tolerance = 1e-5

    def judged(current: float, force: float, horizon: float | None) -> dict:
        checked = {"current": current, "force": force}
        out = {"deviation": checked, "horizon_s": horizon, "checked": checked}
        if horizon is not None:
            out["rms_deviation"] = {"current": 3e-4, "force": 2e-5}
        out["failures"] = [k for k, v in checked.items() if not v <= tolerance]
        return out

    per = {
        "x_mpc_ideal": judged(1e-7, worst_force, None),
        "x_skyhook_ideal": judged(3e-8, 2e-9, 3.25),
    }
    (d / "crosscheck.json").write_text(
        json.dumps(
            {
                "tolerance": tolerance,
                "twin": 1e-13,
                "rms_tolerance": 1e-2,
                "scenarios": list(per),
                "duration_s": 2.0,
                "largest_deviation": {"current": 1e-7, "force": worst_force},
                "per_scenario": per,
                "failures": {n: v["failures"] for n, v in per.items() if v["failures"]},
                "wall_s": {"native": 0.1, "fmpy": 3.0},
            }
        )
    )
    return d


def test_the_crosscheck_section_lists_the_subset_and_each_columns_worst(tmp_path):
    doc = Doc("t")
    crosscheck_section(doc, _inputs(tmp_path, crosscheck=_crosscheck(tmp_path, 4e-6)))
    md = doc.markdown()
    assert "`x_mpc_ideal`, `x_skyhook_ideal`" in md
    assert "| force | 4.00e-06 | x_mpc_ideal |" in md
    assert "| x_skyhook_ideal | 3.250 | 3.00e-08 | 3.00e-04 |" in md
    assert "Every scenario agrees within the tolerances." in md
    assert doc.missing == []


def test_a_column_beyond_the_tolerance_is_a_missing_part(tmp_path):
    doc = Doc("t")
    crosscheck_section(doc, _inputs(tmp_path, crosscheck=_crosscheck(tmp_path, 3e-3)))
    assert doc.missing == ["cross-check: x_mpc_ideal fails in force"]
    assert "**Failed**: x_mpc_ideal: force." in doc.markdown()


def _ceiling(tmp_path: Path, failures: list[str]) -> Path:
    d = tmp_path / "ceiling"
    d.mkdir()
    run = {
        "preview": 0.05,
        "horizon": 0.3,
        "fmu_replay": 0.41,
        "gap_share": 0.52,
        "unconverged": 3,
        "solves": 800,
        "audit": [0.001, 0.012],
    }
    (d / "ceiling.json").write_text(
        json.dumps(
            {
                "seed": 0,
                "span_s": 11.0,
                "drop_s": 3.0,
                "quick": False,
                "roads": {
                    "v1_random": {
                        "optimum": 0.38,
                        "best_constant": 0.44,
                        "best_current": 2.7,
                        "runs": [run],
                    }
                },
                "wall_s": 120.0,
                "failures": failures,
            }
        )
    )
    return d


def test_the_ceiling_section_gives_each_runs_share_and_the_audit(tmp_path):
    doc = Doc("t")
    ceiling_section(doc, _inputs(tmp_path, ceiling=_ceiling(tmp_path, [])))
    md = doc.markdown()
    assert "| v1_random | 50 | 0.3 | 0.4100 | 0.52 | 3 / 800 |" in md
    assert (
        "over 2 audited decisions the fast solver's cost is at most 1.2 % above" in md
    )
    assert "| v1_random | MPC |  |  | not run |  |" in md  # no optimum given
    assert doc.missing == []


def test_a_failed_ceiling_check_is_a_missing_part(tmp_path):
    doc = Doc("t")
    why = "v1_random_s0_P0ms_H0.3s: 0.37 below the full optimum 0.38 of its span"
    ceiling_section(doc, _inputs(tmp_path, ceiling=_ceiling(tmp_path, [why])))
    assert doc.missing == [f"causal ceiling: {why}"]
