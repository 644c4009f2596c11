"""One window of the semi-active optimum: direct multiple shooting on the coil current, held
over ``hold`` s, of the smoothed model (`model.Model`), solved by IPOPT with a continuation in
the smoothing width ε, each stage started from the previous stage's solution. The first stage
must converge; when a later (narrower) one does not, the window keeps the last converged
stage's solution and records the width it reached (`WindowSolution.eps_reached`): every width
of the continuation changes the damper force by far less than 1 % (`smoothing.py`), and the
span's cost is the exact model's replay of the kept currents either way.

Decision variables: the state at every hold node and the current of every hold interval,
``0 ≤ I ≤ I_max``; constraints: the RK4 shooting map's continuity, the first node fixed to the
window's initial state. Cost: the mean square of the driver acceleration (or of its W_k
weighted value) over the window's 1 ms samples, as `mrseat.cosim` records them.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from . import jit
from .model import ROAD_STEP, Model

EPS_CONTINUATION = (1.0, 0.3, 0.1, 0.05)  # mm/s; a small width at once stalls IPOPT
SOLVED = ("Solve_Succeeded", "Solved_To_Acceptable_Level")


class OptimumError(RuntimeError):
    """An NLP solve that did not converge; the message names the window, stage and status."""


@dataclass(frozen=True)
class Settings:
    hold: float = 0.01  # s, the current is held over this
    substeps: int = (
        2  # RK4 steps per 1 ms road step (0.5 ms: docs/equations.md's limit)
    )
    eps: tuple[float, ...] = EPS_CONTINUATION
    wk: bool = False  # objective: W_k-weighted instead of plain driver acceleration
    max_iter: int = (
        3000  # per continuation stage; a shock window may need more than 1000
    )
    tol: float = 1e-7
    jit: bool = True  # compile the NLP (gcc): ~25 s per build, ~3x faster solves

    @property
    def steps_per_hold(self) -> int:
        m = round(self.hold / ROAD_STEP)
        if m < 1 or abs(m * ROAD_STEP - self.hold) > 1e-12:
            raise ValueError(f"hold {self.hold} s must be a multiple of {ROAD_STEP} s")
        return m


@dataclass
class Stage:
    eps: float
    status: str
    iterations: int
    cost: float
    wall_s: float


@dataclass
class WindowSolution:
    currents: np.ndarray  # A, one per hold interval
    states: np.ndarray  # (n_x, N + 1) at the hold nodes
    acc: np.ndarray  # m/s², z̈_b at the 1 ms samples, predicted by the NLP
    a_w: np.ndarray  # m/s², W_k-weighted (zeros without W_k)
    cost: float
    eps_reached: float  # mm/s, the narrowest smoothing width whose stage converged
    stages: list[Stage] = field(default_factory=list)

    @property
    def wall_s(self) -> float:
        return sum(s.wall_s for s in self.stages)

    @property
    def iterations(self) -> int:
        return sum(s.iterations for s in self.stages)


class WindowSolver:
    """IPOPT solvers for windows of ``n`` hold intervals (built once per length)."""

    def __init__(self, model: Model, settings: Settings) -> None:
        if model.wk != settings.wk:
            raise ValueError("model.wk and settings.wk must agree")
        self.model = model
        self.settings = settings
        self._interval = self._interval_function()
        self._solvers: dict[tuple[int, bool], tuple[ca.Function, ca.Function]] = {}

    def _interval_function(self) -> ca.Function:
        """One hold interval: ``(s, I, z0[m + 1], eps) -> (s_end, z̈_b[m], a_w[m])``."""
        m = self.settings.steps_per_hold
        step = self.model.road_step(self.settings.substeps, eps_symbolic=True)
        steps = step.mapaccum("steps", m)
        s0 = ca.MX.sym("s", self.model.n_x)
        i = ca.MX.sym("I")
        z0 = ca.MX.sym("z0", m + 1)
        eps = ca.MX.sym("eps")
        s, accs, aws = steps(
            s0, ca.repmat(i, 1, m), z0[:m].T, z0[1:].T, ca.repmat(eps, 1, m)
        )
        return ca.Function("interval", [s0, i, z0, eps], [s[:, -1], accs.T, aws.T])

    def _solver(self, n: int, warm: bool) -> tuple[ca.Function, ca.Function]:
        key = (n, warm)
        if key in self._solvers:
            return self._solvers[key]
        nx, m = self.model.n_x, self.settings.steps_per_hold
        xs = ca.MX.sym("X", nx, n + 1)
        us = ca.MX.sym("U", 1, n)
        z0 = ca.MX.sym("Z0", m + 1, n)
        eps = ca.MX.sym("eps")
        ends, accs, aws = self._interval.map(n)(xs[:, :n], us, z0, ca.repmat(eps, 1, n))
        signal = aws if self.settings.wk else accs
        cost = ca.sumsqr(signal) / (n * m)
        w = ca.vertcat(ca.vec(xs), ca.vec(us))
        p = ca.vertcat(eps, ca.vec(z0))
        opts = {
            "ipopt.print_level": 0,
            "ipopt.sb": "yes",
            "print_time": False,
            "ipopt.max_iter": self.settings.max_iter,
            "ipopt.tol": self.settings.tol,
        }
        if self.settings.jit:
            # Compiled derivatives: the Hessian of the mapped RK4 steps dominates else.
            opts.update(jit.options("-O1"))
        if warm:
            opts.update(
                {
                    "ipopt.warm_start_init_point": "yes",
                    "ipopt.mu_init": 1e-4,
                    "ipopt.warm_start_bound_push": 1e-6,
                    "ipopt.warm_start_mult_bound_push": 1e-6,
                }
            )
        nlp = {"x": w, "p": p, "f": cost, "g": ca.vec(ends - xs[:, 1:])}
        solver = ca.nlpsol("window", "ipopt", nlp, opts)
        outputs = ca.Function("outputs", [w, p], [ca.vec(accs), ca.vec(aws), cost])
        self._solvers[key] = (solver, outputs)
        return self._solvers[key]

    def solve(
        self,
        x_init: np.ndarray,
        road_mm: np.ndarray,
        current_guess: np.ndarray,
        state_guess: np.ndarray,
        label: str,
    ) -> WindowSolution:
        """``road_mm``: the road (mm) at the window's ``n m + 1`` samples of 1 ms;
        ``state_guess``: (n_x, n + 1) at the hold nodes. Raises `OptimumError`."""
        nx, m = self.model.n_x, self.settings.steps_per_hold
        n = current_guess.size
        if road_mm.shape != (n * m + 1,) or state_guess.shape != (nx, n + 1):
            raise ValueError(
                f"{label}: road {road_mm.shape} / states {state_guess.shape} do not fit "
                f"{n} intervals of {m} road steps and {nx} states"
            )
        z0 = np.stack([road_mm[k * m : k * m + m + 1] for k in range(n)], axis=1)
        i_max = self.model.damper.I_max
        lbx = np.concatenate([np.full(nx * (n + 1), -np.inf), np.zeros(n)])
        ubx = np.concatenate([np.full(nx * (n + 1), np.inf), np.full(n, i_max)])
        lbx[:nx] = ubx[:nx] = x_init
        w = np.concatenate([state_guess.T.ravel(), current_guess])
        lam_x = lam_g = None
        stages: list[Stage] = []
        reached = None
        for k, eps in enumerate(self.settings.eps):
            p = np.concatenate([[eps], z0.T.ravel()])
            args = {"x0": w, "p": p, "lbx": lbx, "ubx": ubx, "lbg": 0.0, "ubg": 0.0}
            # A warm start (multipliers carried, small barrier) from the previous stage; if
            # it fails, a cold start from the same point.
            attempts = [True, False] if k > 0 else [False]
            for warm in attempts:
                solver = self._solver(n, warm)[0]
                if warm:
                    args.update(lam_x0=lam_x, lam_g0=lam_g)
                else:
                    args.pop("lam_x0", None)
                    args.pop("lam_g0", None)
                start = time.perf_counter()
                result = solver(**args)
                stats = solver.stats()
                status = stats["return_status"]
                stages.append(
                    Stage(
                        eps,
                        status,
                        int(stats["iter_count"]),
                        float(result["f"]),
                        time.perf_counter() - start,
                    )
                )
                if status in SOLVED:
                    break
            else:
                if reached is None:
                    raise OptimumError(
                        f"{label}: IPOPT stopped with {status} after "
                        f"{stats['iter_count']} iterations at eps = {eps} mm/s"
                    )
                break  # keep the last converged stage
            w = np.asarray(result["x"]).ravel()
            lam_x, lam_g = result["lam_x"], result["lam_g"]
            reached = eps
        p = np.concatenate([[reached], z0.T.ravel()])
        acc, a_w, cost = self._solver(n, False)[1](w, p)
        return WindowSolution(
            currents=np.clip(w[nx * (n + 1) :], 0.0, i_max),
            states=w[: nx * (n + 1)].reshape(n + 1, nx).T,
            acc=np.asarray(acc).ravel(),
            a_w=np.asarray(a_w).ravel(),
            cost=float(cost),
            eps_reached=reached,
            stages=stages,
        )
