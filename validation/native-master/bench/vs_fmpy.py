"""Benchmark: one 60 s scenario (SeatController + MRDamper + plant, 1 ms step) through the
native master and through the fmpy master (`mrseat.cosim.simulate`), in the same run, with
the deviation of their driver acceleration series.

    .venv/bin/python validation/native-master/bench/vs_fmpy.py [--strategy 5] [--duration 60]

Both figures cover the coupled loop to the last step (the native one also the FMU
instantiation), as wall time and as the thread's CPU time (the fair figure on a machine shared with other jobs); the target is
<= 0.1 s for 60 s."""

import argparse
import json
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[3]

from mrseat import cosim, fmu_slaves, interface, roads


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--strategy", type=int, default=5)
    p.add_argument("--duration", type=float, default=60.0)
    p.add_argument("--repeat", type=int, default=3, help="native runs (best kept)")
    a = p.parse_args()
    dist = REPO / "dist"
    subprocess.run(
        ["cargo", "build", "--release", "-q", "-p", "native-master"],
        cwd=REPO,
        check=True,
    )
    with tempfile.TemporaryDirectory() as tmp:
        road_file = roads.write_road_file(
            Path(tmp) / "road.csv", "D", 1.0, a.duration, 1000.0, 0
        )
        data = np.loadtxt(road_file, delimiter=",", skiprows=1)
        road = interface.RoadSamples(data[:, 0], data[:, 1])
        damper = fmu_slaves.FmuDamper(fmu_slaves.load_fmu(dist / "MRDamper.fmu"))
        controller = fmu_slaves.FmuController(
            fmu_slaves.load_fmu(dist / "SeatController.fmu"), {"strategy": a.strategy}
        )
        start, cpu_start = time.perf_counter(), time.thread_time()
        reference = cosim.simulate(road, a.duration, damper, controller)
        fmpy_s = time.perf_counter() - start
        fmpy_cpu = time.thread_time() - cpu_start
        native_s, native_cpu = [], []
        for _ in range(a.repeat):
            out = Path(tmp) / "native.csv"
            cmd = [str(REPO / "target/release/native-master")]
            cmd += ["--damper", str(dist / "MRDamper.fmu")]
            cmd += ["--controller", str(dist / "SeatController.fmu")]
            cmd += ["--road", str(road_file), "--duration", str(a.duration)]
            cmd += ["--set", f"strategy={a.strategy}", "--out", str(out)]
            run = subprocess.run(cmd, check=True, capture_output=True, text=True)
            summary = json.loads(run.stdout)
            native_s.append(summary["wall_s"])
            native_cpu.append(summary["cpu_s"])
        table = np.genfromtxt(out, delimiter=",", names=True)
    ref = reference.table["driver_acceleration"]
    deviation = np.max(np.abs(table["driver_acceleration"] - ref)) / np.max(np.abs(ref))
    best, best_cpu = min(native_s), min(native_cpu)
    print(f"{a.duration:g} s scenario, strategy {a.strategy}, 1 ms step (wall / CPU):")
    print(f"  fmpy master   {fmpy_s:8.3f} s / {fmpy_cpu:.3f} s")
    print(f"  native master {best:8.3f} s / {best_cpu:.3f} s (best of {a.repeat})")
    print(
        f"  speed-up      {fmpy_s / best:8.1f} x wall, {fmpy_cpu / best_cpu:.1f} x CPU"
    )
    print("  target: native <= 0.1 s")
    print(f"  driver acceleration deviation: {deviation:.3g} of its peak")


if __name__ == "__main__":
    main()
