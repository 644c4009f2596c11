"""Wall time of `dist/SeatSuspension.ssp` under fmpy, libcosim and Ecos beside our fmpy master on the
nominal scenario (60 s at 1 ms by default), with each engine's rms driver acceleration against
the master's (the Table 4 pipeline).

    .venv/bin/python validation/bench_ssp.py [--dist dist] [--stop-time 60] [--step 1e-3]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from mrseat import ssp_engines


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dist", type=Path, default=Path("dist"))
    parser.add_argument("--stop-time", type=float, default=60.0)
    parser.add_argument("--step", type=float, default=1e-3)
    args = parser.parse_args(argv)
    a = ssp_engines.agreement(args.dist, args.stop_time, args.step)
    print(
        f"{a['ssp']}: {args.stop_time:g} s at {args.step:g} s, rms after {a['drop_first_s']:g} s"
    )
    print("engine    wall [s]  rms driver acc [m/s2]  vs master  max |diff| / rms")
    for name, e in a["engines"].items():
        print(
            f"{name:9s} {e['wall_s']:8.2f}  {e['rms_driver_acc']:21.6f}"
            f"  {100 * e['vs_master']:+8.3f} %  {e['max_diff_over_rms']:16.2e}"
        )
    print(
        f"Table 4 pipeline (mrseat.cosim.run_metrics) rms driver acceleration: "
        f"{a['pipeline_rms_driver_acc']:.6f} m/s2"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
