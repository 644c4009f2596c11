"""The optimum over a whole span by overlapping windows (receding horizon with the road known):
each window is optimised over ``window`` s, its first ``keep`` s of current are kept, and the
next window starts from the state reached by replaying the kept currents through the exact
(non-smoothed, fine-step) model. The last window runs to the end of the span and keeps all.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .model import ROAD_STEP, Model
from .nlp import Settings, WindowSolution, WindowSolver

REPLAY_SUBSTEPS = 10  # RK4 steps per 1 ms in the exact replay (0.1 ms)
WINDOW, KEEP = 5.0, 4.0  # s optimised, s kept per window


class Replay:
    """The exact model (``|·|`` as ``fabs``) by RK4 at ``substeps`` per 1 ms road step."""

    def __init__(self, model: Model, substeps: int = REPLAY_SUBSTEPS) -> None:
        self.model = model
        self._step = model.road_step(substeps, eps_symbolic=False)
        self._runs: dict[int, ca.Function] = {}

    def run(
        self, x_init: np.ndarray, current_ms: np.ndarray, road_mm: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """From ``x_init`` under ``current_ms`` (A, one per 1 ms) on ``road_mm`` (mm, one
        more sample): the states at the ``n + 1`` samples and ``z̈_b``, ``a_w`` at the
        first ``n``."""
        n = current_ms.size
        if road_mm.shape != (n + 1,):
            raise ValueError(f"road needs {n + 1} samples, got {road_mm.shape}")
        if n not in self._runs:
            self._runs[n] = self._step.mapaccum("replay", n)
        states, acc, a_w = self._runs[n](
            x_init, current_ms[None, :], road_mm[None, :-1], road_mm[None, 1:]
        )
        states = np.hstack([x_init[:, None], np.asarray(states)])
        if not np.all(np.isfinite(states)):
            raise FloatingPointError("the exact replay diverged (non-finite state)")
        return states, np.asarray(acc).ravel(), np.asarray(a_w).ravel()


@dataclass
class WindowRecord:
    start_s: float
    end_s: float
    kept_s: float
    cost: float
    wall_s: float
    iterations: int
    eps_reached: float  # mm/s
    stages: list[dict[str, object]]


@dataclass
class SpanResult:
    currents: np.ndarray  # A, one per hold interval over the span
    acc_nlp: np.ndarray  # m/s², z̈_b per 1 ms as the NLPs predicted it (kept parts)
    a_w_nlp: np.ndarray  # m/s², likewise W_k-weighted (zeros without W_k in the NLP)
    acc_exact: np.ndarray  # m/s², z̈_b per 1 ms, exact replay of `currents` from rest
    a_w_exact: np.ndarray  # m/s², W_k-weighted, exact replay (filter at rest at t = 0)
    windows: list[WindowRecord]
    hold: float

    def current_ms(self) -> np.ndarray:
        return np.repeat(self.currents, round(self.hold / ROAD_STEP))


def solve_span(
    seat,
    damper,
    road_mm: np.ndarray,
    settings: Settings,
    window: float,
    keep: float,
    guess_current: float = 1.0,
    log=print,
) -> SpanResult:
    """The optimum on ``road_mm`` (mm at every 1 ms, both ends: ``n + 1`` samples) from rest.
    Raises `nlp.OptimumError` when a window's solve fails."""
    model = Model(seat, damper, settings.wk)
    exact = Replay(Model(seat, damper, wk=True))
    solver = WindowSolver(model, settings)
    m = settings.steps_per_hold
    total = (road_mm.size - 1) // m
    if total * m != road_mm.size - 1:
        raise ValueError(f"the span is not a whole number of {settings.hold} s holds")
    n_window, n_keep = round(window / settings.hold), round(keep / settings.hold)
    if not 0 < n_keep <= n_window:
        raise ValueError(f"need 0 < keep <= window, got keep {keep}, window {window}")
    n_x = model.n_x
    state = exact.model.initial_state()  # exact state: plant, damper and W_k
    currents, acc_nlp, a_w_nlp, records = [], [], [], []
    tail = np.empty(0)  # the previous window's currents beyond its kept part
    start = 0
    while start < total:
        n = min(n_window, total - start)
        n_kept = n if start + n == total else n_keep
        road = road_mm[start * m : (start + n) * m + 1]
        guess = np.concatenate([tail, np.full(max(0, n - tail.size), guess_current)])
        guess = guess[:n]
        guess_states, _, _ = exact.run(state, np.repeat(guess, m), road)
        label = f"window [{start * settings.hold:g}, {(start + n) * settings.hold:g}] s"
        begin = time.perf_counter()
        sol: WindowSolution = solver.solve(
            state[:n_x], road, guess, guess_states[:n_x, ::m], label
        )
        wall = time.perf_counter() - begin
        kept = sol.currents[:n_kept]
        states, _, _ = exact.run(
            state, np.repeat(kept, m), road[: n_kept * m + 1]
        )  # the next window starts from the exactly replayed state
        state = states[:, -1]
        currents.append(kept)
        acc_nlp.append(sol.acc[: n_kept * m])
        a_w_nlp.append(sol.a_w[: n_kept * m])
        tail = sol.currents[n_kept:]
        records.append(
            WindowRecord(
                start * settings.hold,
                (start + n) * settings.hold,
                n_kept * settings.hold,
                sol.cost,
                wall,
                sol.iterations,
                sol.eps_reached,
                [vars(s) for s in sol.stages],
            )
        )
        log(
            f"{label}: cost {sol.cost:.6g}, {sol.iterations} IPOPT iterations, "
            f"{wall:.1f} s ({', '.join(f'{s.eps:g}: {s.iterations}' for s in sol.stages)}; "
            f"smoothing {sol.eps_reached:g} mm/s reached)"
        )
        start += n_kept
    currents = np.concatenate(currents)
    _, acc_exact, a_w_exact = exact.run(
        exact.model.initial_state(), np.repeat(currents, m), road_mm
    )
    return SpanResult(
        currents,
        np.concatenate(acc_nlp),
        np.concatenate(a_w_nlp),
        acc_exact,
        a_w_exact,
        records,
        settings.hold,
    )
