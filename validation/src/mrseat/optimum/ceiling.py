"""The causal ceiling: the receding-horizon optimum with the true state and the true model but
without (or with a short) preview of the road. At every decision instant (every ``hold``, 10 ms)
the currents of the next ``H`` s are optimised on the road as a causal law would predict it —
known for the first ``P`` (the preview; ``P = 0``: none) and held at its last known height after
that (ISO 8608 with waviness 2: the road velocity is white, its best prediction is zero) — and
only the first interval's current is applied to the exact plant (`windows.Replay`, the
non-smoothed model at 0.1 ms) on the true road; then on to the next instant.

``P = 0`` estimates what a model-based causal law can reach with a perfect state; the share of
the gap best constant current → full optimum rises toward 1 as ``P`` grows (the full optimum
knows the whole road).

The problem of one decision is small and solved 100 times per simulated second, so it is single
shooting (the decision variables are the ``H/hold`` currents, ``0 ≤ I ≤ I_max``; the states
follow by the model's RK4 at 0.5 ms; the Jacobian by the chain rule over the holds, one hold
compiled for every horizon), the damper's ``|·|`` smoothed at ``EPS`` (its force effect
is below 0.05 %, `smoothing.py`; the applied currents are judged by the exact replay), solved by
Levenberg–Marquardt with box QPs (`DecisionSolver`; the cost is a sum of squares) from the
previous plan shifted by one interval. Every `AUDIT_EVERY`-th decision is
also solved by IPOPT (a quasi-Newton interior point, an independent solver): what the faster
solver leaves on the table is measured and reported (`CausalResult.audit`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .jit import options as jit_options
from .model import ROAD_STEP, Model
from .nlp import OptimumError
from .windows import Replay

EPS = 0.1  # mm/s, smoothing width of the decisions' NLP
AUDIT_EVERY = 100  # decisions between two IPOPT audits
HOLD = 0.01  # s
SUBSTEPS = 2  # RK4 steps per 1 ms (0.5 ms)


@dataclass
class CausalResult:
    currents: np.ndarray  # A, the current applied over each hold interval
    acc_exact: np.ndarray  # m/s², z̈_b per 1 ms, exact replay of `currents` from rest
    a_w_exact: np.ndarray  # m/s², W_k-weighted
    solves: int
    iterations: int  # Levenberg–Marquardt iterations in all
    unconverged: int  # solves stopped at the iteration cap (their iterate is used)
    wall_s: float
    hold: float
    audit: list[float]  # per audited decision: cost(ours) / cost(IPOPT) - 1


def predicted_road(
    road_mm: np.ndarray, k0: int, samples: int, preview: int
) -> np.ndarray:
    """The road a causal law sees at sample ``k0`` over the next ``samples`` steps: the true
    road for ``preview`` samples (none beyond the span's end), then its last seen height."""
    seen = road_mm[k0 : min(k0 + preview, road_mm.size - 1) + 1]
    out = np.full(samples + 1, seen[-1])
    out[: seen.size] = seen[: samples + 1]
    return out


def box_qp(h: np.ndarray, g: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """``argmin ½ dᵀHd + gᵀd`` s.t. ``lo ≤ d ≤ hi`` (``H`` positive definite) by projected
    Newton: the variables at a bound that the gradient pushes outward are held, a Newton step
    on the others, repeated until the active set settles."""
    d = np.clip(np.zeros_like(g), lo, hi)
    for _ in range(4 * g.size + 10):
        grad = h @ d + g
        held = ((d <= lo) & (grad > 0)) | ((d >= hi) & (grad < 0))
        free = ~held
        if not free.any():
            return d
        step = np.zeros_like(d)
        step[free] = -np.linalg.solve(h[np.ix_(free, free)], grad[free])
        new = np.clip(d + step, lo, hi)
        if np.max(np.abs(new - d)) <= 1e-12 * (1.0 + np.abs(hi - lo).max()):
            return new
        d = new
    return d


class Evaluator:
    """A CasADi function with dense outputs evaluated on numpy arrays in place (its buffer
    interface), without the conversions of a call (a sixth of a decision's time, measured at
    H = 0.3 s)."""

    def __init__(self, function: ca.Function) -> None:
        self._name = function.name()
        self._buffer, self._eval = function.buffer()
        self._args = [np.zeros(function.nnz_in(k)) for k in range(function.n_in())]
        self._out = []
        for k in range(function.n_out()):
            sparsity = function.sparsity_out(k)
            if not sparsity.is_dense():
                raise ValueError(f"{function.name()}: output {k} is not dense")
            # CasADi is column-major: its output is the transpose of a C-order array.
            rows, cols = sparsity.shape
            self._out.append(np.zeros((cols, rows)))
            self._buffer.set_res(k, memoryview(self._out[-1]))
        for k, a in enumerate(self._args):
            self._buffer.set_arg(k, memoryview(a))

    def __call__(self, *args) -> list[np.ndarray]:
        """The outputs (copies) at ``args`` (vectors or scalars, in the function's order)."""
        for buffer, value in zip(self._args, args, strict=True):
            value = np.asarray(value, dtype=float)
            if value.ndim > 1:
                raise ValueError(f"{self._name}: inputs are vectors, got {value.shape}")
            buffer[:] = value.ravel()
        self._eval()
        if self._buffer.ret() != 0:
            raise RuntimeError(f"{self._name}: the evaluation failed")
        return [out.T.copy() for out in self._out]


_HOLDS: dict[tuple, tuple[ca.Function, ca.Function]] = {}


def _hold_functions(model: Model, jit: bool) -> tuple[ca.Function, ca.Function]:
    """One hold (`HOLD`, the road's ``m + 1`` samples, RK4 at 0.5 ms): ``(s, I, road, eps) ->
    (s_end, r)``, ``r`` the ``m`` residuals (z̈_b, or a_w with W_k); and the same with
    ``A = ∂s_end/∂s``, ``B = ∂s_end/∂I``, ``C = ∂r/∂s``, ``D = ∂r/∂I``. Independent of the
    horizon, so one compilation serves every horizon."""
    m = round(HOLD / ROAD_STEP)
    step = model.road_step(SUBSTEPS, eps_symbolic=True)
    s = ca.MX.sym("s", model.n_x)
    i = ca.MX.sym("I")
    road = ca.MX.sym("road", m + 1)
    eps = ca.MX.sym("eps")
    states, acc, a_w = step.mapaccum("steps", m)(
        s, ca.repmat(i, 1, m), road[:m].T, road[1:].T, ca.repmat(eps, 1, m)
    )
    end = states[:, -1]
    r = (a_w if model.wk else acc).T
    opts = jit_options("-O3") if jit else {}
    hold = ca.Function("hold", [s, i, road, eps], [end, r], opts)
    # One forward sweep of the n_x + 1 directions for both outputs.
    j = ca.jacobian(ca.vertcat(end, r), ca.vertcat(s, i))
    n_x = model.n_x
    hold_jacobian = ca.Function(
        "hold_jacobian",
        [s, i, road, eps],
        [end, r, j[:n_x, :n_x], j[:n_x, n_x], j[n_x:, :n_x], j[n_x:, n_x]],
        opts,
    )
    return hold, hold_jacobian


def hold_functions(model: Model, jit: bool) -> tuple[ca.Function, ca.Function]:
    """`_hold_functions`, compiled once per process (~3 s) for every horizon. The cache
    outlives a `jit.scratch` block in which it compiled: compile inside one that ends with
    the process (the ceiling's workers, the CLIs)."""
    key = (repr(model.seat), repr(model.damper), model.wk, jit)
    if key not in _HOLDS:
        _HOLDS[key] = _hold_functions(model, jit)
    return _HOLDS[key]


class DecisionSolver:
    """One decision over ``n`` holds, single shooting: Levenberg–Marquardt on the sum of squares
    of the predicted driver acceleration (W_k-weighted with ``wk``), each step a box QP on the
    currents, from the previous plan shifted by one hold (measured on 3 s of the 1 m/s road: a
    second start from no current, the better kept, doubles the cost and leaves the closed loop
    0.3 % worse — receding horizons are not monotone in the single decision). The residuals and
    their Jacobian come from a compiled CasADi function of one hold (`hold_functions`) over
    the horizon's holds; `audit` solves the same problem by IPOPT (limited-memory Hessian), to
    measure what the faster solver leaves."""

    MAX_ITERATIONS = 40
    # A solve stops when an accepted step lowers the cost by less than this (relative). Measured
    # on 3 s of the 1 m/s road (300 decisions): 1e-4 costs 23 ms per decision, its audited
    # decisions within 2 % of IPOPT; 1e-5 twice the time for no better closed loop.
    TOLERANCE = 1e-4

    def __init__(self, model: Model, n: int, jit: bool = True) -> None:
        self.model, self.n = model, n
        self.m = round(HOLD / ROAD_STEP)
        hold, hold_jacobian = hold_functions(model, jit)
        s0 = ca.MX.sym("s", model.n_x)
        u = ca.MX.sym("u", n)
        road = ca.MX.sym("road", n * self.m + 1)
        eps = ca.MX.sym("eps")
        # Hold k reads the road's samples k m … (k + 1) m: one column each.
        windows = ca.horzcat(
            *(road[k * self.m : (k + 1) * self.m + 1] for k in range(n))
        )
        _, r = hold.mapaccum("holds", n)(s0, u.T, windows, ca.repmat(eps, 1, n))
        self._residuals = ca.Function(
            "r", [s0, road, eps, u], [ca.reshape(r, n * self.m, 1)]
        )
        # The Jacobian by the chain rule over the holds, hold k with the sensitivity S of its
        # start state to every current (zero for its own and the later ones):
        # rows_k = C_k S + D_k e_kᵀ, S ← A_k S + B_k e_kᵀ. Block lower triangular, which
        # forward AD over all currents at once would not exploit.
        sens = ca.MX.sym("S", model.n_x, n)
        one = ca.MX.sym("e", 1, n)  # e_kᵀ
        s_k, u_k = ca.MX.sym("s_k", model.n_x), ca.MX.sym("u_k")
        road_k = ca.MX.sym("road_k", self.m + 1)
        end, r_k, a, b, c, d = hold_jacobian(s_k, u_k, road_k, eps)
        chain = ca.Function(
            "chain",
            [s_k, sens, u_k, road_k, eps, one],
            [end, a @ sens + b @ one, r_k, c @ sens + d @ one],
        )
        _, _, r, rows = chain.mapaccum("holds", n, 2)(
            s0,
            ca.MX(model.n_x, n),
            u.T,
            windows,
            ca.repmat(eps, 1, n),
            ca.reshape(ca.MX.eye(n), 1, n * n),
        )
        self._jacobian = ca.Function(
            "rj",
            [s0, road, eps, u],
            [
                ca.reshape(r, n * self.m, 1),
                ca.densify(ca.vertcat(*ca.horzsplit(rows, n))),
            ],
        )
        self._residuals_at = Evaluator(self._residuals)
        self._jacobian_at = Evaluator(self._jacobian)
        self._audit = None
        self.i_max = model.damper.I_max
        self.samples = n * self.m

    def cost(self, s0: np.ndarray, road: np.ndarray, u: np.ndarray) -> float:
        return self._mean_square(self._residuals_at(s0, road, EPS, u)[0])

    def _mean_square(self, residuals) -> float:
        """The cost of ``residuals``; inf where they overflow (a diverging start or trial step,
        which the callers refuse)."""
        r = np.asarray(residuals).ravel()
        with np.errstate(over="ignore", invalid="ignore"):
            return float(r @ r) / self.samples

    def _lm(self, args, u: np.ndarray) -> tuple[np.ndarray, float, int, bool]:
        scale = 2.0 / self.samples
        r, j = self._jacobian_at(*args, u)
        r = r.ravel()
        cost = self._mean_square(r)
        if not (np.isfinite(cost) and np.all(np.isfinite(j))):
            return u, np.inf, 0, False  # the model diverges from this start
        mu = 1.0
        for it in range(1, self.MAX_ITERATIONS + 1):
            g = scale * (j.T @ r)
            h = scale * (j.T @ j)
            damped = h + mu * np.diag(np.diag(h) + 1e-12)
            d = box_qp(damped, g, -u, self.i_max - u)
            new = self._mean_square(self._residuals_at(*args, u + d)[0])
            if np.isfinite(new) and new < cost:
                u, mu = u + d, mu * 0.3
                done = cost - new < self.TOLERANCE * cost
                cost = new
                if done:
                    return u, cost, it, True
                r, j = self._jacobian_at(*args, u)
                r = r.ravel()
            else:
                mu *= 10.0
                if mu > 1e8:
                    return u, cost, it, True  # no descent left: a stationary point
        return u, cost, self.MAX_ITERATIONS, False

    def solve(self, s0: np.ndarray, road: np.ndarray, guess: np.ndarray):
        """The optimal currents from the state ``s0`` on ``road`` (mm, ``n m + 1`` samples),
        from ``guess`` (no current where the model diverges from it);
        ``(currents, iterations, converged)``."""
        args = (s0, road, EPS)
        u, cost, iterations, ok = self._lm(args, np.clip(guess, 0.0, self.i_max))
        if not np.isfinite(cost):
            u, cost, its, ok = self._lm(args, np.zeros(self.n))
            iterations += its
        if not np.isfinite(cost):
            raise OptimumError("the decision's model diverges from every start")
        return u, iterations, ok

    def audit(self, s0: np.ndarray, road: np.ndarray, guess: np.ndarray) -> float:
        """The cost IPOPT (L-BFGS, not compiled) reaches on this decision from ``guess``."""
        if self._audit is None:
            x = ca.MX.sym("u", self.n)
            p = ca.MX.sym("p", self.model.n_x + self.samples + 1)
            s0_, road_ = p[: self.model.n_x], p[self.model.n_x :]
            r = self._residuals(s0_, road_, EPS, x)
            self._audit = ca.nlpsol(
                "audit",
                "ipopt",
                {"x": x, "p": p, "f": ca.sumsqr(r) / self.samples},
                {
                    "ipopt.print_level": 0,
                    "print_time": False,
                    "ipopt.sb": "yes",
                    # The exact Hessian of this graph takes minutes to build; L-BFGS seconds.
                    "ipopt.hessian_approximation": "limited-memory",
                    "ipopt.max_iter": 1000,
                },
            )
        res = self._audit(
            x0=np.clip(guess, 0.0, self.i_max),
            p=np.concatenate([s0, road]),
            lbx=0.0,
            ubx=self.i_max,
        )
        return float(res["f"])


def solve_causal(
    seat,
    damper,
    road_mm: np.ndarray,
    horizon: float,
    preview: float,
    guess_current: float = 1.0,
    wk: bool = False,
    jit: bool = True,
    log=print,
) -> CausalResult:
    """The causal receding-horizon optimum on ``road_mm`` (mm at every 1 ms, ``n + 1``
    samples) from rest, re-solved every `HOLD` over ``horizon`` s with ``preview`` s of the true
    road."""
    begin = time.perf_counter()
    model = Model(seat, damper, wk)
    exact = Replay(Model(seat, damper, wk=True))
    m = round(HOLD / ROAD_STEP)
    total = (road_mm.size - 1) // m
    if total * m != road_mm.size - 1:
        raise ValueError(f"the span is not a whole number of {HOLD} s holds")
    n = round(horizon / HOLD)
    if n < 1 or abs(n * HOLD - horizon) > 1e-9:
        raise ValueError(f"horizon {horizon} s is not a whole number of holds")
    solver = DecisionSolver(model, n, jit)
    ahead = round(preview / ROAD_STEP)
    state = exact.model.initial_state()
    plan = np.full(n, guess_current)
    currents, iterations, unconverged, audit = [], 0, 0, []
    for j in range(total):
        k0 = j * m
        road = predicted_road(road_mm, k0, n * m, ahead)
        s0 = state[: model.n_x]
        guess = plan
        plan, its, ok = solver.solve(s0, road, guess)
        if j % AUDIT_EVERY == AUDIT_EVERY // 2:
            audit.append(
                solver.cost(s0, road, plan) / solver.audit(s0, road, guess) - 1.0
            )
        iterations += its
        unconverged += not ok
        u0 = plan[0]
        currents.append(u0)
        states, _, _ = exact.run(state, np.full(m, u0), road_mm[k0 : k0 + m + 1])
        state = states[:, -1]
        plan = np.concatenate([plan[1:], plan[-1:]])
        if (j + 1) % 200 == 0:
            log(
                f"  {(j + 1) * HOLD:.1f} of {total * HOLD:.1f} s: {iterations} "
                f"iterations, {unconverged} at the cap, "
                f"{time.perf_counter() - begin:.0f} s"
            )
    currents = np.asarray(currents)
    _, acc, a_w = exact.run(
        exact.model.initial_state(), np.repeat(currents, m), road_mm
    )
    return CausalResult(
        currents,
        acc,
        a_w,
        total,
        iterations,
        unconverged,
        time.perf_counter() - begin,
        HOLD,
        audit,
    )
