"""``python -m mrseat.optimum --speed 1 --seed 0 --duration 20 [--shock] --out DIR``: the
semi-active optimum on one ISO 8608 road (with ``--shock``, the scenarios' bump centred in the
kept span), replayed through `MRDamper.fmu`, beside the best constant current
and skyhook on the same road and span.

Writes ``DIR/currents.csv`` (the optimal current per hold interval) and ``DIR/summary.json``
(settings, per-window solver figures, the optimum's cost as the NLP claims it, by the exact
replay and through the FMU, the constant-current sweep, every strategy of `SeatController.fmu`
with its share of the gap best constant current → optimum, the share of
time strictly inside ``(0, I_max)`` and the smoothing's effect on the damper force). Exits
non-zero when a solve fails, when the FMU replay misses the claimed cost by more than 1 %, or
when the optimum is above the best constant current or any controller strategy.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import sys
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from mrseat import bouc_wen_ref, metrics, scenarios
from mrseat.seat_model import SeatParams

from . import baselines, jit, smoothing
from .model import MM, ROAD_STEP
from .nlp import EPS_CONTINUATION, OptimumError, Settings
from .windows import KEEP, WINDOW, solve_span

REPLAY_TOLERANCE = 0.01  # the FMU replay must give the claimed cost within 1 %
INTERIOR_MARGIN = 1e-3  # × I_max: "strictly inside" is this far from both bounds


def parse_args(argv: Sequence[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(
        prog="python -m mrseat.optimum", description=__doc__
    )
    parser.add_argument("--speed", type=float, required=True, help="m/s")
    parser.add_argument("--seed", type=int, required=True, help="road seed")
    parser.add_argument("--duration", type=float, required=True, help="s")
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--road-class", default="D")
    parser.add_argument(
        "--shock", action="store_true", help="add the bump of the shock scenarios"
    )
    parser.add_argument("--drop", type=float, default=4.0, help="s dropped (metrics)")
    parser.add_argument("--objective", choices=("rms", "wk"), default="rms")
    parser.add_argument("--window", type=float, default=WINDOW, help="s optimised")
    parser.add_argument("--keep", type=float, default=KEEP, help="s kept per window")
    parser.add_argument("--hold", type=float, default=0.01, help="s, current held")
    parser.add_argument("--substeps", type=int, default=2, help="RK4 steps per 1 ms")
    parser.add_argument(
        "--eps",
        type=lambda s: tuple(float(v) for v in s.split(",")),
        default=EPS_CONTINUATION,
        help="smoothing continuation, mm/s (comma-separated)",
    )
    parser.add_argument(
        "--no-jit", action="store_true", help="do not compile the NLP (small runs)"
    )
    parser.add_argument("--dist", type=Path, default=Path("dist"), help="FMU folder")
    return parser.parse_args(argv)


def _rms_after(signal: np.ndarray, drop: float) -> float:
    return metrics.rms(signal[round(drop / ROAD_STEP) :])


def road_scenario(
    speed: float, seed: int, road_class: str, shock: bool, duration: float, drop: float
) -> scenarios.Scenario:
    """The scenario whose road the optimum runs on (a shock road's bump is centred in
    ``[drop, duration]``)."""
    return scenarios.Scenario(
        name="optimum",
        speed=speed,
        seed=seed,
        road_class=road_class,
        shock=shock,
        duration=duration,
        drop_first=drop,
        road_rate=1.0 / ROAD_STEP,
        current=0.0,  # a scenario needs a control; its road does not depend on it
    )


def main(argv: Sequence[str] | None = None) -> int:
    args = parse_args(argv)
    start = time.perf_counter()
    key = "wk_rms_driver" if args.objective == "wk" else "rms_driver_acc"
    scenario = road_scenario(
        args.speed, args.seed, args.road_class, args.shock, args.duration, args.drop
    )
    road = scenario.samples()
    n = round(args.duration / ROAD_STEP)
    road_mm = MM * road.at(np.arange(n + 1) * ROAD_STEP)
    damper = bouc_wen_ref.DamperParams()
    settings = Settings(
        hold=args.hold,
        substeps=args.substeps,
        eps=args.eps,
        wk=args.objective == "wk",
        jit=not args.no_jit,
    )
    args.out.mkdir(parents=True, exist_ok=True)
    sweep, i_best, best = baselines.best_constant(
        road, args.duration, args.dist, args.drop, key
    )
    try:
        # In a scratch directory, removed with the compiler's files: CasADi also leaves a copy
        # of each compiled NLP's C source (10-15 MB) in the working directory.
        with jit.scratch() as scratch, contextlib.chdir(scratch):
            span = solve_span(
                SeatParams(),
                damper,
                road_mm,
                settings,
                args.window,
                args.keep,
                guess_current=i_best,  # the first guess: the best constant current
            )
    except OptimumError as e:
        print(f"optimum: solve failed: {e}", file=sys.stderr)
        return 1
    t_hold = np.arange(span.currents.size) * args.hold
    np.savetxt(
        args.out / "currents.csv",
        np.column_stack([t_hold, span.currents]),
        delimiter=",",
        header="time_s,current_A",
        comments="",
        fmt="%.9g",
    )
    replay = baselines.fmu_metrics(
        road, args.duration, args.dist, args.drop, span.current_ms().tolist()
    )
    claimed_signal = span.a_w_nlp if settings.wk else span.acc_nlp
    claimed = _rms_after(claimed_signal, args.drop)
    by_mode = baselines.controllers(scenario, args.dist)
    ideal = next(iter(by_mode))  # the first mode: the FMU's defaults
    controllers = by_mode[ideal]
    sky = controllers["skyhook"]
    opt, const, skyv = float(replay[key]), float(best[key]), float(sky[key])
    i_max = damper.I_max
    inside = (span.currents > INTERIOR_MARGIN * i_max) & (
        span.currents < (1.0 - INTERIOR_MARGIN) * i_max
    )
    summary = {
        "command": "python -m mrseat.optimum "
        + " ".join(sys.argv[1:] if argv is None else argv),
        "road": {
            "class": args.road_class,
            "speed": args.speed,
            "seed": args.seed,
            "shock": args.shock,
            "duration": args.duration,
            "drop_first": args.drop,
        },
        "objective": key,
        "settings": {
            "window_s": args.window,
            "keep_s": args.keep,
            "hold_s": args.hold,
            "rk4_substep_s": ROAD_STEP / args.substeps,
            "eps_continuation_mm_s": list(args.eps),
        },
        "windows": [vars(w) for w in span.windows],
        "optimum": {
            "claimed_by_nlp": claimed,
            "exact_replay": {
                "rms_driver_acc": _rms_after(span.acc_exact, args.drop),
                "wk_rms_driver": _rms_after(span.a_w_exact, args.drop),
            },
            "fmu_replay": replay,
            "fmu_vs_claim": opt / claimed - 1.0,
            "interior_share": float(inside.mean()),
            "rms_current": metrics.rms(span.currents),
        },
        "constant_sweep": sweep,
        "best_constant": {"current": i_best, "metrics": best},
        "controllers": controllers,
        "gap_share": {
            name: (const - float(m[key])) / (const - opt)
            for name, m in controllers.items()
        },
        "sensing": {
            mode: {
                "metrics": ms,
                "gap_share": {
                    name: (const - float(m[key])) / (const - opt)
                    for name, m in ms.items()
                },
            }
            for mode, ms in by_mode.items()
        },
        "smoothing_force_nrms": smoothing.force_errors(
            damper, (None, *sorted(set(args.eps)))
        ),
        "wall_s": time.perf_counter() - start,
    }
    (args.out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(
        f"{key} over [{args.drop:g}, {args.duration:g}] s: optimum {opt:.4f} (claimed "
        f"{claimed:.4f}, FMU/claim - 1 = {opt / claimed - 1.0:+.2e}), skyhook {skyv:.4f}, "
        f"best constant {const:.4f} at {i_best:.3f} A; skyhook's gap share "
        f"{summary['gap_share']['skyhook']:.3f}; current strictly inside (0, I_max) "
        f"{inside.mean():.1%} of the time; wall {summary['wall_s']:.0f} s"
    )
    for name, share in summary["gap_share"].items():
        print(f"  {name}: {controllers[name][key]:.4f}, gap share {share:.3f}")
    failures = []
    if abs(opt / claimed - 1.0) > REPLAY_TOLERANCE:
        failures.append(f"the FMU replay {opt:.6g} misses the claimed {claimed:.6g}")
    for name, value in [("best constant", const)] + [
        (f"{n} ({mode})", float(m[key]))
        for mode, ms in by_mode.items()
        for n, m in ms.items()
    ]:
        if opt > value:
            failures.append(f"the optimum {opt:.6g} is above {name}'s {value:.6g}")
    for f in failures:
        print(f"optimum: {f}", file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
