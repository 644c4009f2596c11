"""Co-simulation master: `MRDamper.fmu` and, optionally, `SeatController.fmu` through fmpy
(`fmpy.fmi2.FMU2Slave`) on the Python reference seat model (docs/equations.md; paper Sect. 2.1).

Coupling, fixed communication step ``h`` (default 1 ms), ``t_k = k h``, Gauss–Seidel in this
order within step ``k`` (the plant state ``X_k`` is exact at ``t_k``):

1. Plant outputs at ``t_k``: stroke ``x_k = z_s - z_c``, its velocity ``v_k``, ``z_s``, ``ż_s``.
2. Damper: set ``stroke = x_k``, ``stroke_velocity = v_k``; the current input still holds the
   command of the previous step, so ``force`` reads ``F_k⁻`` (direct feedthrough).
3. Seat accelerometer: ``z̈_s(t_k⁻)`` from Eq. (1) with ``F_k⁻``. This breaks the algebraic
   loop seat acceleration → controller → current → force → seat acceleration: the sensor sees
   the force of the current held over the previous step, i.e. the sample is taken just before
   the new command acts.
4. Controller (when present): set the five measurements, read ``current`` ``I_k`` (the
   command for ``[t_k, t_k+1)``), ``force_demand`` and ``disturbance_estimate`` (direct
   feedthrough), then ``doStep``. Without a controller FMU the master applies a constant
   current.
5. Damper: set ``current = I_k``, read ``F_k⁺``, then ``doStep``: the FMU integrates Eq. (4)
   over the step with ``I_k`` held and the stroke continued from ``(x_k, v_k)`` (second
   order); its ``force`` output afterwards is its prediction ``F̂_{k+1}`` at ``t_{k+1}``.
6. Plant: `SeatModel`'s exact map of Eq. (1) over the step for a held force and the road
   ``z_0`` linear from ``z_0(t_k)`` to ``z_0(t_{k+1})``. The held force is, by ``force_hold``:
   ``"trapezoid"`` (default) ``(F_k⁺ + F̂_{k+1}) / 2``, the step mean of the damper force to
   second order, or ``"zoh"`` ``F_k⁺``, the force at ``t_k`` (first order).
   `convergence_study` measures both against a finer step. Measured on class-D roads at
   1 and 2 m/s and 0–3 A (relative error of the rms driver acceleration at 1 ms against a
   0.05 ms run): trapezoid 1e-5 to 3e-5, ZOH 0.9e-3 to 3.2e-3 (halving with the step,
   first order). The price is stability: the trapezoidal
   hold extrapolates the force like Adams–Bashforth 2, and at 3 A it ran stably up to an
   8 ms step but diverged at 10 ms, where the ZOH still ran.

Recorded per step (row ``k``, at ``t_k⁺``): the plant state, the road, the accelerations
(driver: state only; seat and cab floor with ``F_k⁺``), the command ``I_k`` and the force
``F_k⁺`` with the controller's outputs. The seat acceleration that the controller measured
(with ``F_k⁻``) differs from the recorded one only where the command jumps.
"""

from __future__ import annotations

import contextlib
import math
import numbers
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

from mrseat import bouc_wen_ref, metrics
from mrseat.seat_model import (
    N_STATES,
    SeatModel,
    SeatParams,
    SeatState,
    continuous_matrices,
)

from .checks import positive
from .fmu_slaves import CallTimer, CosimError, FmuController, FmuDamper, FmuImage
from .interface import (
    COLUMNS,
    DEFAULT_STEP,
    FORCE_HOLDS,
    RoadSamples,
)
from .sensors import SensorNoise

# --------------------------------------------------------------------------- the reference damper


class ReferenceDamper:
    """The damper of Eq. (4) from `mrseat.bouc_wen_ref`, stepped like the FMU: current held
    (clamped, coil lag exact), stroke continued from ``(x, v)`` with the acceleration
    estimated from the previous velocity sample, tight-tolerance `solve_ivp` per step. For
    the monolithic cross-check of the FMU loop."""

    def __init__(
        self,
        params: bouc_wen_ref.DamperParams | None = None,
        method: str = "LSODA",
        rtol: float = 1e-9,
        atol: float = 1e-9,
    ) -> None:
        self.p = bouc_wen_ref.DamperParams() if params is None else params
        self._solver = {"method": method, "rtol": rtol, "atol": atol}

    def start(self, stop_time: float, h: float, x: float, v: float, current: float):
        mm = bouc_wen_ref.M_TO_MM
        self._state = np.array([x * mm, 0.0])  # y = x, z = 0 (equilibrium start)
        self._i_eff = self._clamp(current)
        self._i_cmd = self._i_eff
        self._x, self._v = x, v
        self._previous: tuple[float, float] | None = None  # (v, h) of the last step

    def _clamp(self, current: float) -> float:
        return min(max(current, 0.0), self.p.I_max)

    def _interval(self, t0: float, accel: float) -> bouc_wen_ref._HeldInterval:
        mm = bouc_wen_ref.M_TO_MM
        x, v = self._x, self._v

        def x_mm(t):
            s = t - t0
            return mm * (x + s * (v + 0.5 * accel * s))

        def v_mm(t):
            return mm * (v + accel * (t - t0))

        return bouc_wen_ref._HeldInterval(
            self.p, x_mm, v_mm, t0, self._i_eff, self._i_cmd
        )

    def _force_at(self, interval, t: float) -> float:
        y, z = self._state
        return float(interval.force(np.array([t]), np.array([y]), np.array([z]))[0])

    def force(self, x: float, v: float) -> float:
        self._x, self._v = x, v
        return self._force_at(self._interval(0.0, 0.0), 0.0)

    def command(self, current: float) -> float:
        self._i_cmd = self._clamp(current)
        if self.p.tau == 0.0:
            self._i_eff = self._i_cmd
        return self._force_at(self._interval(0.0, 0.0), 0.0)

    def step(self, t: float, h: float) -> float:
        accel = 0.0  # the FMU's estimate: from the previous velocity sample, if any
        if self._previous is not None:
            v_prev, h_prev = self._previous
            accel = (self._v - v_prev) / h_prev
        seg = self._interval(t, accel)
        sol = solve_ivp(
            seg.rhs, (t, t + h), self._state, jac=seg.jacobian, **self._solver
        )
        if not sol.success:
            raise CosimError(
                f"reference damper: {sol.message} on [{t:.6g}, {t + h:.6g}] s",
                round(t / h),
                t,
            )
        self._state = sol.y[:, -1].copy()
        self._i_eff = float(seg.current(t + h))
        self._previous = (self._v, h)
        return self._force_at(seg, t + h)

    def close(self) -> None:
        pass


# --------------------------------------------------------------------------- the master


@dataclass(frozen=True)
class Timing:
    """Wall time of a run; ``fmu_s`` (time inside FMI calls) only in profiling mode."""

    wall_s: float
    steps: int
    simulated_s: float
    fmu_s: float | None = None
    fmu_calls: int | None = None

    @property
    def wall_per_simulated_s(self) -> float:
        return self.wall_s / self.simulated_s

    @property
    def fmu_share(self) -> float | None:
        return None if self.fmu_s is None else self.fmu_s / self.wall_s


@dataclass
class CosimResult:
    """One run: the table (`COLUMNS`, one row per communication step) and its timing."""

    table: dict[str, np.ndarray]
    step: float
    has_controller: bool
    timing: Timing
    force_hold: str
    metrics: dict[str, object] = field(default_factory=dict)

    def evaluate(self, drop_first: float) -> dict[str, object]:
        """`run_metrics` after dropping the first ``drop_first`` s; kept in ``metrics``."""
        self.metrics = run_metrics(
            self.table, self.step, drop_first, self.has_controller
        )
        return self.metrics

    def write_csv(self, path: str | Path) -> Path:
        return write_table(self.table, path)


def write_table(table: Mapping[str, np.ndarray], path: str | Path) -> Path:
    """A run's table as CSV, one column per `COLUMNS` entry (NaN where not applicable)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    data = np.column_stack([table[c] for c in COLUMNS])
    np.savetxt(
        path, data, delimiter=",", header=",".join(COLUMNS), comments="", fmt="%.9g"
    )
    return path


def _plant_map(params: SeatParams, h: float) -> np.ndarray:
    """``E``: `SeatModel`'s exact map over one step, read out through its public API
    (the plant is linear, so unit probes give its matrices exactly), stacked with the
    outputs at the new state: ``E @ [X_k, z0_k, z0_{k+1}, F] = [X_{k+1}, O @ X_{k+1}]`` with
    ``O X = [x, v, z̈_b, A_4 X, A_5 X]`` (stroke, stroke velocity, driver acceleration, and
    the state parts of the seat and cab accelerations of Eq. 1)."""
    model = SeatModel(params, h)
    step_map = np.empty((N_STATES, N_STATES + 3))
    for j in range(N_STATES + 3):
        x = np.zeros(N_STATES)
        inputs = [0.0, 0.0, 0.0]  # force, z0_start, z0_end
        if j < N_STATES:
            x[j] = 1.0
        else:
            inputs[(j - N_STATES + 1) % 3] = 1.0
        model.set_state(SeatState(x))
        model.step(*inputs)
        step_map[:, j] = model.get_state().x
    a, _ = continuous_matrices(params)
    out = np.zeros((5, N_STATES))
    out[0, 1], out[0, 2] = 1.0, -1.0  # stroke z_s - z_c
    out[1, 4], out[1, 5] = 1.0, -1.0  # stroke velocity
    out[2:] = a[3:]  # Eq. (1): z̈_b, and the state parts of z̈_s and z̈_c
    return np.vstack([step_map, out @ step_map])


def simulate(
    road: RoadSamples,
    duration: float,
    damper: FmuDamper | ReferenceDamper,
    controller: FmuController | None = None,
    current: float | Sequence[float] = 0.0,
    step: float = DEFAULT_STEP,
    seat_params: SeatParams | None = None,
    force_hold: str = "trapezoid",
    timer: CallTimer | None = None,
    noise: SensorNoise | None = None,
) -> CosimResult:
    """Run the coupled loop from rest over ``[0, duration]`` (module docstring). Without
    ``controller`` the master commands ``current`` (A): a constant, or one value per
    communication step (held over it). The components must be fresh; they are closed
    (instances freed) at the end, also on error. ``timer`` (profiling) is the `CallTimer`
    the FMU components were built with. ``noise`` (`mrseat.sensors`, one value per step) is
    added to the seat and cab accelerations and the stroke that the controller is fed; the
    plant and the recorded table stay exact."""
    with contextlib.ExitStack() as stack:
        stack.callback(damper.close)
        if controller is not None:
            stack.callback(controller.close)
        return _simulate(
            road,
            duration,
            damper,
            controller,
            current,
            step,
            seat_params,
            force_hold,
            timer,
            noise,
        )


def _simulate(
    road, duration, damper, controller, current, h, seat_params, hold, timer, noise
):
    h = positive("step", h)
    duration = positive("duration", duration)
    n = round(duration / h)
    if n < 1 or abs(n * h - duration) > 1e-9 * duration:
        raise ValueError(
            f"duration {duration:g} s is not a whole number of steps of {h:g} s"
        )
    if hold not in FORCE_HOLDS:
        raise ValueError(f"force_hold must be one of {FORCE_HOLDS}, got {hold!r}")
    schedule = _current_schedule(current, n)
    if noise is not None and controller is None:
        raise ValueError("sensor noise needs a controller to feed")
    if noise is None:
        noise_a = noise_c = noise_x = [0.0] * n
    else:
        noise_a, noise_c, noise_x = (
            np.broadcast_to(a, (n,)).tolist()
            for a in (noise.seat_acceleration, noise.cab_acceleration, noise.stroke)
        )
    params = SeatParams() if seat_params is None else seat_params
    ext = _plant_map(params, h)
    _, b = continuous_matrices(params)
    b_seat_f = float(b[4, 2])
    b_cab_z0, b_cab_z0dot, b_cab_f = (float(v) for v in b[5])
    t_grid = np.arange(n + 1) * h
    z0 = road.at(t_grid).tolist()
    trapezoid = hold == "trapezoid"

    rows = np.empty((n, len(COLUMNS)))
    u = np.zeros(N_STATES + 3)  # [X_k, z0_k, z0_{k+1}, F]
    r = np.zeros(ext.shape[0])
    zb = zs = zc = vs = x = v = ab = a_s = a_c = 0.0  # rest, Eq. (1) at 0
    nan = math.nan
    i_cmd, f_demand, disturbance, f_command = schedule[0], nan, nan, nan

    start = time.perf_counter()
    damper.start(n * h, h, x, v, 0.0 if controller is not None else i_cmd)
    if controller is not None:
        controller.start(n * h, h)
        measure, ctrl_step = controller.measure, controller.step
    force, command, damper_step = damper.force, damper.command, damper.step
    dot = np.dot
    for k in range(n):
        t = k * h
        f_minus = force(x, v)
        z0_k, z0_next = z0[k], z0[k + 1]
        # Eq. (1): cab floor acceleration at t_k without the new command's force (the
        # road's slope over the step is the ż_0 the plant sees).
        a_cab = a_c + b_cab_z0 * z0_k + b_cab_z0dot * (z0_next - z0_k) / h
        if controller is not None:
            i_cmd, f_demand, disturbance, f_command = measure(
                zs,
                vs,
                a_s + b_seat_f * f_minus + noise_a[k],
                x + noise_x[k],
                v,
                a_cab + b_cab_f * f_minus + noise_c[k],
            )
            ctrl_step(t, h)
        else:
            i_cmd = schedule[k]
        f_plus = command(i_cmd)
        f_end = damper_step(t, h)
        # Eq. (1): seat and cab floor accelerations at t_k with F_k⁺.
        rows[k] = (
            t,
            z0_k,
            zb,
            zs,
            zc,
            ab,
            a_s + b_seat_f * f_plus,
            a_cab + b_cab_f * f_plus,
            x,
            v,
            i_cmd,
            f_plus,
            f_demand,
            disturbance,
            f_command,
        )
        u[N_STATES] = z0_k
        u[N_STATES + 1] = z0_next
        u[N_STATES + 2] = 0.5 * (f_plus + f_end) if trapezoid else f_plus
        dot(ext, u, out=r)
        u[:N_STATES] = r[:N_STATES]
        zb, zs, zc, _, vs, _, x, v, ab, a_s, a_c = r.tolist()
        if not math.isfinite(x + v):
            raise CosimError(
                f"the plant diverged at communication step {k + 1} (t = {t + h:.6g} s): "
                f"stroke {x!r} m, velocity {v!r} m/s (step {h:g} s too large for the "
                f"coupling?)",
                k + 1,
                t + h,
            )
    wall = time.perf_counter() - start
    table = {c: rows[:, j].copy() for j, c in enumerate(COLUMNS)}
    timing = Timing(
        wall,
        n,
        n * h,
        None if timer is None else timer.seconds,
        None if timer is None else timer.calls,
    )
    return CosimResult(table, h, controller is not None, timing, hold)


def _current_schedule(current: float | Sequence[float], n: int) -> list[float]:
    if isinstance(current, numbers.Real) and not isinstance(current, bool):
        values = np.full(n, float(current))
    else:
        values = np.asarray(current, dtype=float)
        if values.shape != (n,):
            raise ValueError(
                f"a current schedule needs one value per step ({n}), got shape {values.shape}"
            )
    bad = np.flatnonzero(~np.isfinite(values) | (values < 0.0))
    if bad.size:
        raise ValueError(
            f"current[{bad[0]}] = {values[bad[0]]!r} must be finite and >= 0 A"
        )
    return values.tolist()


def run_metrics(
    table: Mapping[str, np.ndarray],
    step: float,
    drop_first: float,
    has_controller: bool,
) -> dict[str, object]:
    """Ride-comfort and control metrics (docs/equations.md) of a run's table after dropping the first
    ``drop_first`` s. W_k filters run over the whole record and are evaluated after the
    drop (their 0.4 Hz high-pass transient is dropped with it). ``rms_force_error`` is
    ``rms(force - force_demand)`` with a controller whose demand is finite, else None;
    ``seat_pct`` is SEAT (%) of the seat against the cab floor; ``clipped_share`` is the
    fraction of steps whose ``force_command`` (before the limiter) differs from the
    ``force_demand`` (after it), over the steps where both are finite (None without a
    controller); ``comfort`` is the ISO 2631-1 label of the weighted driver acceleration."""
    fs = 1.0 / positive("step", step)
    t = np.asarray(table["time"])
    weighted = metrics.wk_filter_rows(
        np.stack(
            [np.asarray(table[f"{n}_acceleration"]) for n in ("driver", "seat", "cab")]
        ),
        fs,
    )
    stacked = np.column_stack([np.asarray(table[c]) for c in COLUMNS] + list(weighted))
    _, kept = metrics.drop_initial(t, stacked, drop_first)
    col = {c: kept[:, j] for j, c in enumerate(COLUMNS)}
    aw_driver, aw_seat, aw_cab = kept[:, -3], kept[:, -2], kept[:, -1]
    wk_driver = metrics.rms(aw_driver)
    demand = col["force_demand"]
    tracking = (
        metrics.rms_error(col["force"], demand)
        if has_controller and np.all(np.isfinite(demand))
        else None
    )
    cab_w = metrics.rms(aw_cab)
    commanded = col["force_command"]
    both = np.isfinite(commanded) & np.isfinite(demand)
    clipped = (
        float(np.mean(commanded[both] != demand[both]))
        if has_controller and np.any(both)
        else None
    )
    return {
        "rms_driver_acc": metrics.rms(col["driver_acceleration"]),
        "rms_seat_acc": metrics.rms(col["seat_acceleration"]),
        "wk_rms_driver": wk_driver,
        "wk_rms_seat": metrics.rms(aw_seat),
        "wk_rms_cab": cab_w,
        "vdv_driver": metrics.vdv(aw_driver, fs),
        "crest_driver": metrics.crest_factor(aw_driver) if wk_driver > 0 else None,
        "seat_pct": 100.0 * metrics.rms(aw_seat) / cab_w if cab_w > 0 else None,
        "rms_stroke": metrics.rms(col["stroke"]),
        "peak_stroke": metrics.peak(col["stroke"]),
        "rms_current": metrics.rms(col["current"]),
        "rms_force": metrics.rms(col["force"]),
        "rms_force_error": tracking,
        "clipped_share": clipped,
        "comfort": metrics.comfort_label(wk_driver),
    }


def convergence_study(
    road: RoadSamples,
    duration: float,
    damper_image: FmuImage,
    current: float,
    steps: Sequence[float],
    reference_step: float,
    drop_first: float,
    force_holds: Sequence[str] = FORCE_HOLDS,
) -> dict[str, dict[float, float]]:
    """Relative error of the rms driver acceleration at each step against a run at
    ``reference_step`` (with the default force hold), per force hold: ``{hold: {h: err}}``."""

    def rms_driver(h: float, hold: str) -> float:
        result = simulate(
            road,
            duration,
            FmuDamper(damper_image),
            current=current,
            step=h,
            force_hold=hold,
        )
        return result.evaluate(drop_first)["rms_driver_acc"]

    reference = rms_driver(reference_step, FORCE_HOLDS[0])
    return {
        hold: {h: abs(rms_driver(h, hold) / reference - 1.0) for h in steps}
        for hold in force_holds
    }
