"""The semi-active optimum (mrseat.optimum) at CI size: one 0.5 s window from rest, current held
over 20 ms, the NLP not compiled. The optimum must not lose to the best constant current or to
skyhook on the same window, and its current schedule replayed through the FMUs must give the
cost the NLP claims within 1 %."""

import dataclasses
import json
from concurrent.futures import ProcessPoolExecutor

import casadi as ca
import numpy as np
import pytest
from mrseat import (
    bouc_wen_ref,
    catalogue,
    cosim,
    fmu_slaves,
    interface,
    native,
    roads,
    scenarios,
)
from mrseat.optimum import __main__ as cli
from mrseat.optimum import baselines, jit, smoothing
from mrseat.optimum.model import MM, ROAD_STEP
from mrseat.optimum.nlp import OptimumError, Settings
from mrseat.optimum.windows import solve_span
from mrseat.seat_model import SeatParams

DURATION = 0.5
CI = {"hold": 0.02, "eps": (1.0,), "jit": False}


@pytest.fixture(scope="module")
def controller_fmu_path(dist_dir):
    """`SeatController.fmu` (skyhook); a missing file fails: the comparison needs it."""
    path = dist_dir / interface.CONTROLLER_FILE
    if not path.is_file():
        pytest.fail(f"{path} is missing: {fmu_slaves.BUILD_HINT}", pytrace=False)
    return path


def _road(speed: float = 1.0, seed: int = 0) -> interface.RoadSamples:
    profile = roads.road_profile("D", speed, DURATION, 1.0 / ROAD_STEP, seed)
    return interface.RoadSamples(profile.t, profile.z0)


def _road_mm(road: interface.RoadSamples) -> np.ndarray:
    return MM * road.at(np.arange(round(DURATION / ROAD_STEP) + 1) * ROAD_STEP)


def test_eq4_rk4_matches_the_reference_and_smoothing_moves_the_force_below_1_percent():
    rows = smoothing.force_errors(bouc_wen_ref.DamperParams(), (None, 0.05, 1.0))
    for row in rows:
        limit = 1e-5 if row["eps_mm_s"] is None else 1e-2
        assert row["nrms"] < limit, row


@pytest.mark.parametrize("wk", [False, True], ids=["rms", "wk"])
def test_one_window_beats_constant_and_skyhook_and_replays_within_1_percent(
    wk, dist_dir, damper_fmu_path, controller_fmu_path
):
    road = _road()
    key = "wk_rms_driver" if wk else "rms_driver_acc"
    _, i_best, best = baselines.best_constant(
        road, DURATION, dist_dir, 0.0, key, scenarios.QUICK_CURRENTS
    )
    span = solve_span(
        SeatParams(),
        bouc_wen_ref.DamperParams(),
        _road_mm(road),
        Settings(wk=wk, **CI),
        window=DURATION,
        keep=DURATION,
        guess_current=i_best,
        log=lambda _: None,
    )
    assert span.currents.shape == (round(DURATION / CI["hold"]),)
    assert np.all((span.currents >= 0.0) & (span.currents <= 3.0))
    claimed = np.sqrt(np.mean((span.a_w_nlp if wk else span.acc_nlp) ** 2))
    replay = baselines.fmu_metrics(
        road, DURATION, dist_dir, 0.0, span.current_ms().tolist()
    )
    assert replay[key] == pytest.approx(claimed, rel=0.01)
    scenario = scenarios.Scenario(
        name="t", speed=1.0, seed=0, duration=DURATION, drop_first=0.0,
        road_rate=1.0 / ROAD_STEP, current=0.0,
    )  # fmt: skip
    np.testing.assert_array_equal(scenario.samples().z0, road.z0)  # the same road
    by_mode = baselines.controllers(scenario, dist_dir)
    assert replay[key] <= best[key]
    for mode, laws in by_mode.items():
        assert set(laws) >= {"skyhook", "sh_add", "mpc"}, mode
        for name, m in laws.items():
            assert replay[key] <= m[key], (mode, name)
    # The best constant current is no better than any swept one (the refinement works).
    for i in scenarios.QUICK_CURRENTS:
        assert best[key] <= baselines.fmu_metrics(road, DURATION, dist_dir, 0.0, i)[key]
    assert 0.0 <= i_best <= 3.0


def test_a_solve_that_does_not_converge_is_an_error_naming_the_window():
    settings = Settings(max_iter=2, **CI)
    with pytest.raises(OptimumError, match=r"window \[0, 0.5\] s: IPOPT stopped with"):
        solve_span(
            SeatParams(),
            bouc_wen_ref.DamperParams(),
            _road_mm(_road()),
            settings,
            window=DURATION,
            keep=DURATION,
            log=lambda _: None,
        )


class _FailsNarrow:
    """An IPOPT solver that reports non-convergence at every width below 1 mm/s."""

    def __init__(self, real):
        self.real, self.narrow = real, False

    def __call__(self, **args):
        self.narrow = args["p"][0] < 1.0
        return self.real(**args)

    def stats(self):
        stats = dict(self.real.stats())
        if self.narrow:
            stats["return_status"] = "Maximum_Iterations_Exceeded"
        return stats


def test_a_narrower_stage_that_does_not_converge_keeps_the_last_converged_one(
    monkeypatch,
):
    from mrseat.optimum import nlp

    real = nlp.WindowSolver._solver

    def failing(self, n, warm):
        solver, outputs = real(self, n, warm)
        return _FailsNarrow(solver), outputs

    road = _road_mm(_road())
    kwargs = {"window": DURATION, "keep": DURATION, "log": lambda _: None}
    wide = solve_span(
        SeatParams(), bouc_wen_ref.DamperParams(), road, Settings(**CI), **kwargs
    )
    monkeypatch.setattr(nlp.WindowSolver, "_solver", failing)
    settings = Settings(**(CI | {"eps": (1.0, 0.3)}))
    span = solve_span(
        SeatParams(), bouc_wen_ref.DamperParams(), road, settings, **kwargs
    )
    (window,) = span.windows
    assert window.eps_reached == 1.0
    # The 0.3 stage was tried warm, then cold, and both failed.
    assert [(s["eps"], s["status"]) for s in window.stages] == [
        (1.0, "Solve_Succeeded"),
        (0.3, "Maximum_Iterations_Exceeded"),
        (0.3, "Maximum_Iterations_Exceeded"),
    ]
    np.testing.assert_array_equal(span.currents, wide.currents)
    assert window.cost == pytest.approx(wide.windows[0].cost, rel=1e-12)


def test_the_cli_leaves_no_compiler_file_in_its_working_directory(
    tmp_path, monkeypatch, dist_dir
):
    """Compiled (as in the main job): CasADi writes a copy of each NLP's C source into the
    working directory, which the CLI keeps in a scratch directory; ``--out`` relative to the
    caller's."""
    monkeypatch.chdir(tmp_path)
    args = ["--speed", "1", "--seed", "1", "--duration", "0.3", "--out", "opt"]
    args += ["--drop", "0", "--window", "0.3", "--keep", "0.3", "--hold", "0.02"]
    args += ["--eps", "1", "--dist", str(dist_dir)]
    assert cli.main(args) == 0
    assert [p.name for p in tmp_path.iterdir()] == ["opt"]
    assert sorted(p.name for p in (tmp_path / "opt").iterdir()) == [
        "currents.csv",
        "summary.json",
    ]


def test_cli_writes_the_schedule_and_the_metrics(
    tmp_path, dist_dir, controller_fmu_path
):
    out = tmp_path / "opt"
    args = ["--speed", "1", "--seed", "1", "--duration", "0.5", "--out", str(out)]
    args += ["--drop", "0", "--window", "0.3", "--keep", "0.2", "--hold", "0.02"]
    args += ["--eps", "1", "--no-jit", "--dist", str(dist_dir)]
    assert cli.main(args) == 0
    schedule = np.loadtxt(out / "currents.csv", delimiter=",", skiprows=1)
    assert schedule.shape == (25, 2)
    summary = json.loads((out / "summary.json").read_text())
    assert [w["start_s"] for w in summary["windows"]] == pytest.approx([0.0, 0.2])
    opt = summary["optimum"]["fmu_replay"]["rms_driver_acc"]
    assert abs(summary["optimum"]["fmu_vs_claim"]) < 0.01
    assert opt <= summary["best_constant"]["metrics"]["rms_driver_acc"]
    assert set(summary["controllers"]) == {
        s.name
        for s in catalogue.read_catalogue(
            dist_dir / interface.CONTROLLER_FILE
        ).strategies
    }
    for name, metrics in summary["controllers"].items():
        assert opt <= metrics["rms_driver_acc"], name
        assert summary["gap_share"][name] <= 1.0


def test_matrix_marks_a_failed_run_completes_the_others_and_the_report_says_so(
    tmp_path, dist_dir, controller_fmu_path
):
    """Two runs on the 1 m/s shock road, one with an impossible road seed: that run is
    failed with its reason, the other completes, the command exits non-zero, and the
    report's optimum section shows the completed run's gap shares and the failure."""
    from mrseat.optimum import matrix
    from mrseat.report.document import Doc
    from mrseat.report.inputs import Inputs
    from mrseat.report.optimum import optimum_section

    out = tmp_path / "optimum"
    args = ["--dist", str(dist_dir), "--out", str(out), "--quick", "--studies"]
    args += ["--roads", "v1_shock", "--seeds", "0", "-1", "--jobs", "2"]
    assert matrix.main(args) == 1
    index = json.loads((out / "optimum.json").read_text())
    by_name = {r["name"]: r for r in index["runs"]}
    assert set(by_name) == {"v1_shock_s0", "v1_shock_s-1", "v1_shock_s0_wk"}
    assert by_name["v1_shock_s0"]["status"] == "ok", by_name["v1_shock_s0"]
    assert by_name["v1_shock_s-1"]["status"] == "failed"
    assert "seed must be an integer >= 0" in by_name["v1_shock_s-1"]["error"]
    summary = json.loads((out / by_name["v1_shock_s0"]["summary"]).read_text())
    assert summary["road"]["shock"] is True and summary["objective"] == "rms_driver_acc"
    wk = json.loads((out / by_name["v1_shock_s0_wk"]["summary"]).read_text())
    assert wk["objective"] == "wk_rms_driver"
    doc = Doc("t")
    optimum_section(doc, Inputs(tmp_path, tmp_path, tmp_path, tmp_path, optimum=out))
    text = doc.markdown()
    assert "| v1_shock | 1 |" in text and "| sh_add |" in text
    assert "optimum W_k" in text
    assert any("v1_shock_s-1 failed" in m for m in doc.missing)
    # No longer-window run on this road: that part says so.
    assert any("longer-window" in m for m in doc.missing)
    # Running the failed run again replaces its entry and keeps the others.
    assert matrix.main(args + ["--only", "v1_shock_s-1"]) == 1
    again = json.loads((out / "optimum.json").read_text())
    assert again["reran"] == ["v1_shock_s-1"]
    assert [r["name"] for r in again["runs"]] == [r["name"] for r in index["runs"]]
    assert again["runs"][0] == index["runs"][0]
    with pytest.raises(SystemExit):
        matrix.main(args + ["--only", "v2_shock_s0"])  # not in this matrix


def _solved(run) -> dict:
    """What `matrix._solve` returns for a run that ended well (its stand-in in the tests)."""
    return {
        "name": run.name,
        "road": run.road,
        "status": "ok",
        "summary": "x",
        "wall_s": 1.0,
    }


def test_an_interrupted_matrix_keeps_the_finished_runs_and_names_the_rest(
    tmp_path, monkeypatch
):
    from mrseat.optimum import matrix

    def solve(run, dist, out, size):
        if run.seed == 1:
            raise KeyboardInterrupt
        return _solved(run)

    monkeypatch.setattr(matrix, "_solve", solve)
    args = ["--out", str(tmp_path), "--roads", "v1_random", "--seeds", "0", "1"]
    with pytest.raises(KeyboardInterrupt):
        matrix.main([*args, "--jobs", "1"])
    index = json.loads((tmp_path / "optimum.json").read_text())
    status = {r["name"]: r["status"] for r in index["runs"]}
    assert status["v1_random_s0"] == "ok" and status["v1_random_s1"] == "pending"


def test_only_keeps_runs_of_other_seeds(tmp_path, monkeypatch):
    from mrseat.optimum import matrix

    def solve(run, dist, out, size):
        return _solved(run)

    monkeypatch.setattr(matrix, "_solve", solve)
    args = ["--out", str(tmp_path), "--roads", "v1_random"]
    assert matrix.main([*args, "--seeds", "0", "1"]) == 0
    first = json.loads((tmp_path / "optimum.json").read_text())["runs"]
    assert matrix.main([*args, "--seeds", "0", "--only", "v1_random_s0"]) == 0
    again = json.loads((tmp_path / "optimum.json").read_text())["runs"]
    assert sorted(r["name"] for r in again) == sorted(r["name"] for r in first)


def test_a_run_killed_by_a_signal_says_so(tmp_path, monkeypatch):
    import subprocess

    from mrseat.optimum import matrix

    def killed(cmd, **kwargs):
        return subprocess.CompletedProcess(cmd, -9)

    monkeypatch.setattr(matrix.subprocess, "run", killed)
    run = matrix.runs((0,))[0]
    record = matrix._solve(run, tmp_path, tmp_path, matrix.QUICK)
    assert record["status"] == "failed"
    assert record["error"] == "exit -9: killed by SIGKILL"


def test_matrix_runs_every_road_and_seed_then_the_studies_at_the_first_seed():
    from mrseat.optimum import matrix

    assert [r.name for r in matrix.runs()] == [f"{r}_s0" for r in matrix.ROADS]
    names = [r.name for r in matrix.runs((3, 4), studies=True)]
    nominal = [f"{r}_s{s}" for r in matrix.ROADS for s in (3, 4)]
    assert sorted(names[: len(nominal)]) == sorted(nominal)
    assert sorted(names[len(nominal) :]) == sorted(
        [f"{r}_s3_wk" for r in matrix.ROADS] + [f"{matrix.LONG_ROAD}_s3_long"]
    )
    long = next(r for r in matrix.runs((3,), studies=True) if r.study == "long")
    assert long.args(matrix.STUDIES)[-4:] == ["--keep", "6", "--objective", "rms"]
    window = long.args(matrix.STUDIES).index("--window")
    assert long.args(matrix.STUDIES)[window + 1] == "8"
    assert long.args(matrix.STUDIES)[:2] == ["--duration", "20"]


def test_shock_road_is_the_scenarios_bump(tmp_path, dist_dir, controller_fmu_path):
    """``--shock`` puts the shock scenarios' bump (centred in the kept span) on the road the
    optimum and its baselines see."""
    road = scenarios.Scenario(
        name="r",
        speed=1.0,
        seed=0,
        shock=True,
        duration=2.0,
        drop_first=0.5,
        road_rate=1.0 / ROAD_STEP,
        current=0.0,
    ).samples()
    plain = roads.road_profile("D", 1.0, 2.0, 1.0 / ROAD_STEP, 0)
    bump = road.z0 - plain.z0
    assert bump.max() == pytest.approx(roads.BUMP_HEIGHT, rel=1e-3)
    centre = road.t[np.argmax(bump)]
    assert centre == pytest.approx(0.5 + 0.5 * (2.0 - 0.5), abs=2e-3)


# --------------------------------------------------------------------------- the causal ceiling


def test_the_predicted_road_is_seen_for_the_preview_then_held():
    from mrseat.optimum import ceiling

    road = np.arange(10.0)
    np.testing.assert_array_equal(
        ceiling.predicted_road(road, 2, 4, 0), [2.0, 2.0, 2.0, 2.0, 2.0]
    )
    np.testing.assert_array_equal(
        ceiling.predicted_road(road, 2, 4, 2), [2.0, 3.0, 4.0, 4.0, 4.0]
    )
    # Beyond the span's end: held at its last sample.
    np.testing.assert_array_equal(
        ceiling.predicted_road(road, 7, 4, 9), [7.0, 8.0, 9.0, 9.0, 9.0]
    )


def test_the_box_qp_meets_the_bounds_and_the_optimality_conditions():
    from mrseat.optimum import ceiling

    rng = np.random.default_rng(5)
    for _ in range(50):
        a = rng.normal(size=(6, 6))
        h = a @ a.T + 0.1 * np.eye(6)
        g = rng.normal(size=6)
        lo, hi = -rng.uniform(0.1, 1.0, 6), rng.uniform(0.1, 1.0, 6)
        d = ceiling.box_qp(h, g, lo, hi)
        assert np.all(d >= lo - 1e-12) and np.all(d <= hi + 1e-12)
        grad = h @ d + g
        free = (d > lo + 1e-9) & (d < hi - 1e-9)
        assert np.all(np.abs(grad[free]) < 1e-8)
        assert np.all(grad[d <= lo + 1e-9] >= -1e-8)
        assert np.all(grad[d >= hi - 1e-9] <= 1e-8)


def test_a_decision_reaches_the_cost_ipopt_finds_with_the_exact_hessian():
    """The Levenberg–Marquardt decision against IPOPT (exact Hessian) on the same NLP, from
    the same start: within 2 % of its cost (independent check of the ceiling's solver; its
    stopping tolerance trades the last percent of one decision for speed, which the
    receding horizon does not feel: `ceiling.DecisionSolver.TOLERANCE`)."""
    import casadi as ca
    from mrseat.optimum import ceiling
    from mrseat.optimum.model import Model
    from mrseat.optimum.windows import Replay

    road_mm = _road_mm(_road(2.0, 1))
    params = (SeatParams(), bouc_wen_ref.DamperParams())
    model = Model(*params, wk=False)
    exact = Replay(Model(*params, wk=True))
    states, _, _ = exact.run(
        exact.model.initial_state(), np.full(300, 2.7), road_mm[:301]
    )
    s0 = states[: model.n_x, -1]
    n = 10
    solver = ceiling.DecisionSolver(model, n, jit=False)
    road = ceiling.predicted_road(road_mm, 300, n * 10, 0)
    guess = np.full(n, 2.7)
    u, _, ok = solver.solve(s0, road, guess)
    assert ok
    r = np.asarray(solver._residuals(s0, road, ceiling.EPS, u)).ravel()
    ours = float(r @ r) / r.size
    x = ca.MX.sym("u", n)
    rx = solver._residuals(s0, road, ceiling.EPS, x)
    ipopt = ca.nlpsol(
        "check",
        "ipopt",
        {"x": x, "f": ca.sumsqr(rx) / (n * 10)},
        {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes"},
    )
    best = float(ipopt(x0=guess, lbx=0.0, ubx=3.0)["f"])
    assert ours <= best * 1.02, (ours, best)


@pytest.mark.parametrize("wk", [False, True])
def test_a_decisions_jacobian_is_the_ad_jacobian_of_its_residuals(wk):
    """The chain rule over the holds against CasADi's forward AD of the residuals over every
    current at once (the Jacobian it replaced), at a random state, road and plan; a hold's
    residuals do not depend on later holds' currents."""
    from mrseat.optimum import ceiling
    from mrseat.optimum.model import Model

    model = Model(SeatParams(), bouc_wen_ref.DamperParams(), wk=wk)
    n, m = 7, 10
    solver = ceiling.DecisionSolver(model, n, jit=False)
    rng = np.random.default_rng(3)
    s0 = 5.0 * rng.normal(size=model.n_x)
    road = np.cumsum(rng.normal(size=n * m + 1))
    u = rng.uniform(0.0, 3.0, n)
    x = ca.MX.sym("u", n)
    ad = ca.Function("ad", [x], [ca.jacobian(solver._residuals(s0, road, 0.1, x), x)])
    expected = np.asarray(ad(u))
    r, jac = solver._jacobian_at(s0, road, 0.1, u)
    assert jac.shape == (n * m, n)
    np.testing.assert_allclose(
        jac, expected, rtol=0.0, atol=1e-12 * np.abs(expected).max()
    )
    np.testing.assert_array_equal(
        r.ravel(), np.asarray(solver._residuals(s0, road, 0.1, u)).ravel()
    )
    # The residuals in time order: the model's road steps one after the other, each hold's
    # current over its m steps.
    step = model.road_step(ceiling.SUBSTEPS, eps_symbolic=True)
    _, acc, a_w = step.mapaccum("steps", n * m)(
        s0, np.repeat(u, m)[None, :], road[None, :-1], road[None, 1:], 0.1
    )
    plain = np.asarray(a_w if wk else acc).ravel()
    np.testing.assert_allclose(
        r.ravel(), plain, rtol=1e-12, atol=1e-12 * np.abs(plain).max()
    )
    for k in range(n):
        assert not jac[k * m : (k + 1) * m, k + 1 :].any()
        # Its own current moves every residual of the hold after its first sample.
        assert jac[k * m + 1 : (k + 1) * m, k].all()


def test_the_evaluator_gives_what_a_call_gives_and_refuses_sparse_outputs():
    from mrseat.optimum import ceiling

    x = ca.MX.sym("x", 3)
    y = ca.MX.sym("y")
    f = ca.Function(
        "f",
        [x, y],
        [ca.densify(ca.vertcat(x * y, ca.sumsqr(x))), ca.horzcat(x, 2.0 * x + y)],
    )
    evaluate = ceiling.Evaluator(f)
    a = np.array([1.0, -2.0, 0.5])
    first, wide = evaluate(a, 3.0)
    np.testing.assert_array_equal(first, np.asarray(f(a, 3.0)[0]))
    np.testing.assert_array_equal(wide, np.column_stack([a, 2.0 * a + 3.0]))
    assert evaluate(2.0 * a, 1.0)[0][3, 0] == 4.0 * 5.25  # the buffers take new values
    with pytest.raises(ValueError, match="inputs are vectors"):
        evaluate(np.ones((3, 1)), 1.0)
    with pytest.raises(ValueError, match="not dense"):
        ceiling.Evaluator(ca.Function("g", [x], [ca.jacobian(x * x, x)]))


def test_the_ceiling_matrix_checks_its_runs_against_the_optimum(tmp_path, dist_dir):
    """CI size: the optimum matrix's quick run on the road of the horizon study, then the
    ceiling's, with its checks (every road: `validation/run --quick`, which `.ci/run` runs)."""
    from mrseat.optimum import ceiling_matrix, matrix

    optimum = tmp_path / "optimum"
    only = ["--roads", ceiling_matrix.HORIZON_ROAD]
    assert (
        matrix.main(
            ["--dist", str(dist_dir), "--out", str(optimum), "--quick", "--seeds", "0"]
            + only
        )
        == 0
    )
    out = tmp_path / "ceiling"
    code = ceiling_matrix.main(
        [
            "--dist",
            str(dist_dir),
            "--optimum",
            str(optimum),
            "--out",
            str(out),
            "--quick",
        ]
        + only
    )
    summary = json.loads((out / "ceiling.json").read_text())
    assert code == 0, summary["failures"]
    assert list(summary["roads"]) == only[1:]
    for road in summary["roads"].values():
        previews = sorted(r["preview"] for r in road["runs"] if r["horizon"] == 0.1)
        assert previews == list(ceiling_matrix.PREVIEWS)
        horizons = [r["horizon"] for r in road["runs"] if r["horizon"] != 0.1]
        assert horizons == list(ceiling_matrix.QUICK["horizons"])
        for run in road["runs"]:
            assert np.isfinite(run["gap_share"])
            assert run["fmu_replay"] >= road["optimum"]


def test_the_ceiling_of_a_robustness_case(tmp_path, dist_dir):
    """CI size: the ceiling on the light driver's case of the robustness matrix (its road and
    plant), beside that case's best constant current, both through the FMU."""
    from mrseat.optimum import ceiling_case

    case = ceiling_case.case_scenario(55.0, "D", 0.5, 0, 1.5, 0.5)
    matrix = scenarios.robustness_matrix(
        ["mpc"],
        masses=(55.0,),
        classes=("D",),
        speeds=(0.5,),
        duration=1.5,
        drop_first=0.5,
    )
    assert {s.road for s in matrix} == {case.road}
    assert case.seat_params.m_b == 55.0
    out = tmp_path / "case.json"
    args = ["--mass", "55", "--road-class", "D", "--speed", "0.5", "--duration", "1.5"]
    args += ["--drop", "0.5", "--horizon", "0.1", "--no-jit", "--dist", str(dist_dir)]
    assert ceiling_case.main([*args, "--out", str(out)]) == 0
    r = json.loads(out.read_text())
    assert r["case"]["name"] == "m55_D_v0.5_s0"
    best = r["best_constant"]
    assert 0.0 <= best["current"] <= 3.0
    # The reference the matrix judges by: that case's constant current, as the sweep runs it.
    damper, controller = fmu_slaves.find_fmus(dist_dir)
    (run,) = native.run_chunk(
        [dataclasses.replace(case, name="best", current=best["current"])],
        damper,
        controller,
        threads=0,
    )
    assert run.status == "ok", run.error
    at_best = cosim.run_metrics(run.table, case.step, case.drop_first, True)
    assert at_best["rms_driver_acc"] == pytest.approx(best["rms_driver_acc"], rel=1e-6)
    ceiling_rms = r["ceiling"]["fmu_replay"]
    assert ceiling_rms == pytest.approx(r["ceiling"]["exact_replay"], rel=0.01)
    # The case's plant is the light driver's, not Table 3's.
    light, table3 = (
        baselines.fmu_metrics(case.samples(), 1.5, dist_dir, 0.5, 2.0, seat)
        for seat in (case.seat_params, None)
    )
    assert light["rms_driver_acc"] != table3["rms_driver_acc"]


def test_the_ceiling_runs_on_the_optimums_road(tmp_path):
    """The ceiling reads the optimum run's road from its summary: on a shock road the bump is
    where the optimum's dropped time centred it (full size: 11 s, 3 s dropped, bump at 7 s)."""
    from mrseat.optimum import ceiling_matrix

    run = tmp_path / "v1_shock_s0"
    run.mkdir()
    road = {"class": "D", "speed": 1.0, "seed": 0, "shock": True}
    road |= {"duration": 11.0, "drop_first": 3.0}
    (run / "summary.json").write_text(json.dumps({"road": road}))
    ceiling_road = ceiling_matrix.road_of("v1_shock", 0, tmp_path, 11.0).samples()
    optimum_road = cli.road_scenario(1.0, 0, "D", True, 11.0, 3.0).samples()
    np.testing.assert_array_equal(ceiling_road.z0, optimum_road.z0)
    plain = roads.road_profile("D", 1.0, 11.0, 1.0 / ROAD_STEP, 0)
    bump = ceiling_road.z0 - plain.z0
    assert ceiling_road.t[np.argmax(bump)] == pytest.approx(7.0, abs=2e-3)
    with pytest.raises(ValueError, match="longer than the optimum's road"):
        ceiling_matrix.road_of("v1_shock", 0, tmp_path, 12.0)


_KEPT = []  # a worker's compiled functions, alive until it ends (as the ceiling's solvers)


def _compiled_in_a_worker() -> float:
    """A compiled function built and evaluated in a pool's worker, kept as the ceiling's are."""
    x = ca.MX.sym("x")
    _KEPT.append(ca.Function("f", [x], [x * x], jit.options("-O1")))
    return float(_KEPT[-1](3.0))


def test_compiled_functions_leave_no_file_behind(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with jit.scratch() as scratch:
        with ProcessPoolExecutor(1) as pool:
            assert pool.submit(_compiled_in_a_worker).result() == 9.0
        assert any(scratch.iterdir())  # the compiler's files went here
    assert not scratch.exists()
    assert list(tmp_path.iterdir()) == []
