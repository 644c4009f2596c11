"""``python -m mrseat.presets [--quick] [--out PATH] [--work DIR] [--tune PATH]``: regenerates
``fmu-src/seat-controller/presets/tuned.json`` from the repository alone.

Every tuned strategy (`TUNED`) is tuned in every sensing mode (`MODES`) by the ICSA tuner through
the native master (``target/release/tune``, on the packed FMUs in ``dist/``): the roads are the
tuner's own generated ISO 8608 class D roads at 1 and 2 m/s (training seeds 0-2, held-out seeds
100-101, 30 s each, metric after 5 s), the realistic modes with the sensor noise of
`mrseat.sensors` on every road and its variances told to the filters. The preset holds, per sensing
mode, the union of the strategies' tuned parameters (no parameter is tuned by two strategies;
``I_max``, tuned with ``sh_add``, is fixed at that value for the others);
``default_strategy`` is the strategy with the lowest held-out mean rms driver acceleration under
ideal sensing. Each tuner's output goes into the provenance whole (without its objective history).

After it: ``cargo run --release -p export`` packs FMUs with the new preset. ``--quick`` is a tiny
budget (tests; not a preset to keep). Paths are relative to the repository's root, where the tuner
runs (the provenance names no machine's paths).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

from . import catalogue, interface, sensors

ROOT = Path(__file__).resolve().parents[3]
STEP = 1e-3  # s, the tuner's communication step


@dataclass(frozen=True)
class Strategy:
    name: str
    params: tuple[str, ...]  # the tuner's --param (name=lo..hi, name=log:lo..hi)
    fixed: tuple[str, ...] = ()  # the tuner's --set besides strategy and sensing
    budget: tuple[int, int] = (12, 15)  # crows, generations (full size)


TUNED = (
    # First: its I_max (the on current of the on-off laws) serves every strategy, the others are
    # tuned with it.
    Strategy("sh_add", ("sh_add_crossover=1..300", "I_max=1.5..3"), budget=(12, 10)),
    Strategy(
        "adrc_icsa_anfis",
        (
            "k_p=0..15000",
            "k_d=20..3000",
            "washout_cutoff=0.1..60",
            "disturbance_gain=0..2",
            "omega_o=30..3000",
        ),
        ("reference=washout", "saturation_aware=true"),
        budget=(20, 30),  # five parameters and a cheap evaluation
    ),
    Strategy(
        "lqr_clipped", ("lqr_q_stroke=log:1e-2..1e7", "lqr_r_force=log:1e-12..1e-4")
    ),
    Strategy(
        "mpc",
        (
            "mpc_q_stroke=log:1..1e7",
            "mpc_r_force=log:1e-10..1e-4",
            "mpc_r_rate=log:1e-10..1e-4",
            "mpc_road_intensity=log:1e-5..1e-2",
            "mpc_force_intensity=log:1e-2..1e3",
        ),
    ),
)

# Sensing mode (the preset's key) → the controller settings and whether the roads carry noise.
MODES = {
    "ideal": (("sensors=ideal",), False),
    "realistic": (("sensors=realistic", "cab_accelerometer=false"), True),
    "realistic_cab_accelerometer": (
        ("sensors=realistic", "cab_accelerometer=true"),
        True,
    ),
}

FULL = {"train_seeds": "0,1,2"}
QUICK = {"population": 2, "iterations": 1, "train_seeds": "0", "duration": 8.0}


def tune_command(
    tune: Path,
    strategy: Strategy,
    mode: str,
    out: Path,
    quick: bool,
    shared: tuple[str, ...] = (),
) -> list[str]:
    """The tuner's command line; ``shared`` are settings tuned by an earlier strategy."""
    settings, noisy = MODES[mode]
    budget = QUICK if quick else FULL
    cmd = [str(tune), "--set", f"strategy={strategy.name}"]
    for s in settings + strategy.fixed + shared:
        cmd += ["--set", s]
    if noisy:
        levels = sensors.noise_levels(STEP)
        keys = ("acceleration_sigma", "acceleration_bias", "stroke_sigma")
        cmd += ["--noise", ",".join(repr(levels[k]) for k in keys)]
        for name, value in sensors.filter_variances(STEP).items():
            cmd += ["--set", f"{name}={value!r}"]
    for p in strategy.params:
        cmd += ["--param", p]
    cmd += ["--generate", "D:1", "--generate", "D:2"]
    cmd += ["--train-seeds", budget["train_seeds"], "--held-out-seeds", "100,101"]
    crows, generations = strategy.budget
    cmd += ["--population", str(budget.get("population", crows))]
    cmd += ["--iterations", str(budget.get("iterations", generations))]
    if "duration" in budget:
        cmd += ["--duration", str(budget["duration"]), "--drop-first", "2"]
    cmd += [
        "--step",
        f"{STEP!r}",
        "--damper",
        "dist/MRDamper.fmu",
        "--controller",
        "dist/SeatController.fmu",
        "--out",
        str(out),
    ]
    return cmd


def setting_value(cat: catalogue.Catalogue, setting: str) -> tuple[str, float]:
    """``name=value`` as the preset's number: an enumeration item's code, a Boolean 0/1."""
    name, text = setting.split("=", 1)
    p = cat.parameter(name)
    if p.type == "Enumeration":
        return name, float(p.item(text).value)
    if p.type == "Boolean":
        return name, {"true": 1.0, "false": 0.0}[text]
    return name, float(text)


def compose(runs: dict[str, dict[str, dict]], cat: catalogue.Catalogue) -> dict:
    """The preset from the tuner outputs ``runs[mode][strategy]``: the tuned values and the
    settings each strategy was tuned under (`Strategy.fixed`), which the preset must set too."""
    fixed = {s.name: s.fixed for s in TUNED}
    values = {}
    for mode, by_strategy in runs.items():
        values[mode] = {}
        for name, run in by_strategy.items():
            tuned = [(k, float(v)) for k, v in run["tuned"].items()]
            tuned += [setting_value(cat, f) for f in fixed.get(name, ())]
            for k, v in tuned:
                if k in values[mode]:
                    raise ValueError(f"{k} is tuned by two strategies")
                values[mode][k] = v
    held = {n: r["held_out"]["mean"] for n, r in runs["ideal"].items()}
    best = min(held, key=held.get)
    ranking = ", ".join(
        f"{n} {v:.5f}" for n, v in sorted(held.items(), key=lambda kv: kv[1])
    )
    note = (
        "Written by `python -m mrseat.presets`: every strategy tuned per sensing mode by the ICSA "
        "tuner through the native master on generated ISO 8608 class D roads (1 and 2 m/s). "
        f"default_strategy = {best}, the lowest held-out mean rms driver acceleration under ideal "
        f"sensing ({ranking} m/s2)."
    )
    provenance = {"note": note}
    for mode, by_strategy in runs.items():
        for name, run in by_strategy.items():
            run = dict(run)
            run.pop("history", None)
            run.pop("history_note", None)
            provenance[f"{mode}/{name}"] = run
    return {"provenance": provenance, "default_strategy": best, "values": values}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="python -m mrseat.presets",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument(
        "--out", type=Path, default=Path("fmu-src/seat-controller/presets/tuned.json")
    )
    p.add_argument("--work", type=Path, default=Path("validation/out/presets"))
    p.add_argument("--tune", type=Path, default=Path("target/release/tune"))
    p.add_argument("--quick", action="store_true")
    p.add_argument(
        "--compose-only",
        action="store_true",
        help="compose the preset from the tuner outputs already in --work",
    )
    a = p.parse_args(argv)
    cat = catalogue.read_catalogue(ROOT / "dist" / interface.CONTROLLER_FILE)
    (ROOT / a.work).mkdir(parents=True, exist_ok=True)
    runs: dict[str, dict[str, dict]] = {}
    for mode in MODES:
        runs[mode] = {}
        shared: tuple[str, ...] = ()
        for strategy in TUNED:
            out = a.work / f"{mode}_{strategy.name}.json"  # relative to ROOT
            if not a.compose_only:
                print(f"== tune {strategy.name} ({mode} sensing)", flush=True)
            cmd = tune_command(a.tune, strategy, mode, out, a.quick, shared)
            if not a.compose_only:
                subprocess.run(cmd, check=True, cwd=ROOT)
            runs[mode][strategy.name] = json.loads((ROOT / out).read_text())
            if strategy is TUNED[0]:
                shared = (f"I_max={runs[mode][strategy.name]['tuned']['I_max']!r}",)
    preset = compose(runs, cat)
    (ROOT / a.out).write_text(json.dumps(preset, indent=1) + "\n")
    print(f"wrote {a.out}: default strategy {preset['default_strategy']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
