"""``python -m mrseat.optimum.ceiling_case --mass 55 --road-class D --speed 0.5 [--horizon 1]
--out FILE``: the causal ceiling (`ceiling.solve_causal`, no preview) on one case of the
robustness matrix — its road, duration and metric window (`scenarios.robustness_matrix`) —
beside the case's best constant current: what a causal law with the true state and model can
reach on a case the matrix judges the controllers on. The best constant current is searched on
the matrix's grid (0 … 3 A by 0.25 A) and refined between its neighbours; both, and the
ceiling's currents, run through `MRDamper.fmu` with the case's plant. Writes ``FILE`` (JSON);
exits non-zero when the ceiling's FMU replay misses its exact replay by more than 1 %.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from mrseat import scenarios

from . import baselines, jit
from .ceiling_matrix import HORIZON, REPLAY_TOLERANCE, replayed

KEY = "rms_driver_acc"


def case_scenario(
    mass: float, road_class: str, speed: float, seed: int, duration: float, drop: float
) -> scenarios.Scenario:
    """The robustness matrix's constant-current scenario of this case (its road and plant)."""
    (s,) = scenarios.robustness_matrix(
        [],
        masses=(mass,),
        classes=(road_class,),
        speeds=(speed,),
        currents=(0.0,),
        seeds=(seed,),
        duration=duration,
        drop_first=drop,
    )
    return s


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="python -m mrseat.optimum.ceiling_case", description=__doc__
    )
    p.add_argument("--mass", type=float, required=True, help="driver mass m_b, kg")
    p.add_argument("--road-class", required=True, help="ISO 8608 class (C, D, E)")
    p.add_argument("--speed", type=float, required=True, help="m/s")
    p.add_argument("--seed", type=int, default=scenarios.ROBUST["seeds"][0])
    p.add_argument("--horizon", type=float, default=HORIZON, help="s")
    p.add_argument("--duration", type=float, default=scenarios.ROBUST["duration"])
    p.add_argument("--drop", type=float, default=scenarios.ROBUST["drop_first"])
    p.add_argument("--no-jit", action="store_true", help="do not compile (small runs)")
    p.add_argument("--dist", type=Path, default=Path("dist"))
    p.add_argument("--out", type=Path, required=True, help="the JSON file written")
    a = p.parse_args(argv)
    start = time.perf_counter()
    case = case_scenario(a.mass, a.road_class, a.speed, a.seed, a.duration, a.drop)
    seat = case.seat_params
    road = case.samples()
    # The compiler's files go to a scratch directory, removed after the solve.
    with jit.scratch():
        result, exact, fmu = replayed(
            road,
            case.duration,
            case.drop_first,
            a.horizon,
            0.0,
            a.dist,
            not a.no_jit,
            seat,
            log=lambda line: print(line, flush=True),
        )
    sweep, i_best, best = baselines.best_constant(
        road, case.duration, a.dist, case.drop_first, KEY, seat_params=seat
    )
    grid_best = min(sweep, key=lambda s: s[KEY])
    summary = {
        "case": {
            "name": f"m{a.mass:g}_{a.road_class}_v{a.speed:g}_s{a.seed}",
            "mass_kg": a.mass,
            "road_class": a.road_class,
            "speed": a.speed,
            "seed": a.seed,
            "duration_s": case.duration,
            "drop_s": case.drop_first,
        },
        "horizon_s": a.horizon,
        "ceiling": {"exact_replay": exact, "fmu_replay": fmu},
        "best_constant": {"current": i_best, KEY: float(best[KEY])},
        "grid_best_constant": grid_best,
        "ratio_to_best_constant": fmu / float(best[KEY]),
        "ratio_to_grid_best": fmu / grid_best[KEY],
        "solves": result.solves,
        "unconverged": result.unconverged,
        "audit": result.audit,
        "wall_s": time.perf_counter() - start,
    }
    a.out.parent.mkdir(parents=True, exist_ok=True)
    a.out.write_text(json.dumps(summary, indent=1) + "\n")
    print(
        f"{summary['case']['name']}, H = {a.horizon:g} s: ceiling {fmu:.5f} m/s², best constant "
        f"{float(best[KEY]):.5f} at {i_best:.3f} A (grid: {grid_best[KEY]:.5f} at "
        f"{grid_best['current']:g} A): ratio {summary['ratio_to_best_constant']:.4f} "
        f"(to the grid's {summary['ratio_to_grid_best']:.4f}); {summary['wall_s']:.0f} s"
    )
    if abs(fmu / exact - 1.0) > REPLAY_TOLERANCE:
        print(
            f"ceiling_case: the FMU replay {fmu:.6g} misses the exact replay {exact:.6g}",
            file=sys.stderr,
        )
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
