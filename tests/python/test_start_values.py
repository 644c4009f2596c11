"""A parameter's start value is its value when nobody writes it, and writing it changes nothing
(FMI 2.0; masters such as Simulink's FMU block and SSP engines write every start value).

For every packed FMU (`dist/*.fmu`, so a new FMU joins by itself) and, for the controller, every
preset × sensor configuration and strategies with different code paths: a run that writes only the
configuration, one that also writes every other parameter's start value, and one that writes them
in a shuffled order give bit-identical outputs over the whole run; and after initialisation every
parameter reads back its start value through fmi2GetReal/GetInteger/GetBoolean/GetString."""

import math
import random
import shutil
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

STEPS = 400
H = 1e-3
# Amplitude of the deterministic input signals, by unit.
AMPLITUDE = {"m": 0.01, "m/s": 0.05, "m/s2": 1.0, "A": 1.0, "N": 50.0}


def packed(dist: Path) -> list[Path]:
    fmus = sorted(dist.glob("*.fmu"))
    assert len(fmus) >= 3, f"{dist} holds {fmus}"
    return fmus


def variables(md):
    params = [v for v in md.modelVariables if v.causality == "parameter"]
    inputs = [v for v in md.modelVariables if v.causality == "input"]
    outputs = [
        v for v in md.modelVariables if v.causality in ("output", "calculatedParameter")
    ]
    return params, inputs, outputs


def typed_start(v):
    if v.type == "Real":
        return float(v.start)
    if v.type in ("Integer", "Enumeration"):
        return int(v.start)
    if v.type == "Boolean":
        return v.start in ("true", "1", True)
    return v.start or ""


def write(fmu: FMU2Slave, v, value) -> None:
    vr = [v.valueReference]
    {
        "Real": lambda: fmu.setReal(vr, [value]),
        "Integer": lambda: fmu.setInteger(vr, [value]),
        "Enumeration": lambda: fmu.setInteger(vr, [value]),
        "Boolean": lambda: fmu.setBoolean(vr, [value]),
        "String": lambda: fmu.setString(vr, [value]),
    }[v.type]()


def read(fmu: FMU2Slave, v):
    vr = [v.valueReference]
    return {
        "Real": lambda: fmu.getReal(vr)[0],
        "Integer": lambda: fmu.getInteger(vr)[0],
        "Enumeration": lambda: fmu.getInteger(vr)[0],
        "Boolean": lambda: fmu.getBoolean(vr)[0],
        "String": lambda: fmu.getString(vr)[0].decode(),
    }[v.type]()


def signal(v, k: int, i: int) -> float:
    """A deterministic input: a sine per input (non-negative where the input's min is 0)."""
    a = AMPLITUDE.get(v.unit or "", 0.01)
    s = math.sin(2 * math.pi * (1.3 + 0.7 * i) * k * H + 0.4 * i)
    return a * (0.5 + 0.5 * s) if v.min is not None and float(v.min) >= 0 else a * s


def run(path: Path, unzipped: str, md, config: dict, extra: list) -> tuple:
    """Outputs over the run, and every parameter read back after initialisation."""
    params, inputs, outputs = variables(md)
    by_name = {v.name: v for v in params}
    fmu = FMU2Slave(
        guid=md.guid,
        unzipDirectory=unzipped,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="start-values",
    )
    fmu.instantiate()
    try:
        fmu.setupExperiment(startTime=0.0, stopTime=STEPS * H + 1.0)
        for name, value in [*extra, *config.items()]:
            write(fmu, by_name[name], value)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        readback = {v.name: read(fmu, v) for v in params}
        rows = []
        for k in range(STEPS):
            for i, v in enumerate(inputs):
                fmu.setReal([v.valueReference], [signal(v, k, i)])
            rows.append([read(fmu, v) for v in outputs])
            fmu.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
        fmu.terminate()
    finally:
        fmu.freeInstance()
    return np.asarray(rows, dtype=float), readback


def configurations(md) -> list[dict]:
    """Every preset × sensor configuration × a strategy of each family for the controller; the
    start values alone for the other FMUs."""
    params = {v.name: v for v in variables(md)[0]}
    if "preset" not in params:
        return [{}]

    def items(name):
        return [int(i.value) for i in params[name].declaredType.items]

    code = {i.name: int(i.value) for i in params["strategy"].declaredType.items}
    strategies = [
        code[s] for s in ("sh_add", "adrc_icsa_anfis", "adrc_exact", "lqr_clipped")
    ]
    out = []
    for preset in items("preset"):
        for sensors, cab in ((0, False), (1, False), (1, True)):
            for strategy in strategies:
                c = {"preset": preset, "sensors": sensors, "strategy": strategy}
                if cab:
                    c["cab_accelerometer"] = True
                out.append(c)
    return out


@pytest.fixture(scope="module")
def unzipped(dist_dir, tmp_path_factory):
    out = {}
    for path in packed(dist_dir):
        out[path] = extract(str(path), str(tmp_path_factory.mktemp(path.stem)))
    yield out
    for d in out.values():
        shutil.rmtree(d, ignore_errors=True)


def test_writing_start_values_changes_nothing_and_they_read_back(dist_dir, unzipped):
    checked = 0
    for path in packed(dist_dir):
        md = read_model_description(str(path))
        params = variables(md)[0]
        starts = [(v.name, typed_start(v)) for v in params]
        for config in configurations(md):
            quiet, readback = run(path, unzipped[path], md, config, [])
            others = [(n, s) for n, s in starts if n not in config]
            loud, _ = run(path, unzipped[path], md, config, others)
            shuffled = list(others)
            random.Random(len(config) + checked).shuffle(shuffled)
            mixed, _ = run(path, unzipped[path], md, config, shuffled)
            for name, other in (("every start value", loud), ("shuffled", mixed)):
                assert np.array_equal(quiet, other, equal_nan=True), (
                    f"{path.name} {config}: writing {name} changed the outputs"
                )
            for name, start in starts:
                expected = config.get(name, start)
                assert readback[name] == expected, (
                    f"{path.name} {config}: {name} reads back {readback[name]!r}, "
                    f"its start value is {expected!r}"
                )
            checked += 1
    assert checked >= 2 + 3 * 3 * 4, checked


def test_the_in_use_values_are_the_start_values_by_default(dist_dir, unzipped):
    """With nothing written, the controller's `<name>_in_use` calculated parameters are the
    start values (preset = tuned, ideal sensors: the start values are its tuned values)."""
    path = dist_dir / "SeatController.fmu"
    md = read_model_description(str(path))
    params = {v.name: v for v in variables(md)[0]}
    _, _, outputs = variables(md)
    in_use = [v for v in outputs if v.causality == "calculatedParameter"]
    assert in_use, "the controller declares its values in use"
    fmu = FMU2Slave(
        guid=md.guid,
        unzipDirectory=unzipped[path],
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="in-use",
    )
    fmu.instantiate()
    try:
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        for v in in_use:
            name = v.name.removesuffix("_in_use")
            assert read(fmu, v) == typed_start(params[name]), name
    finally:
        fmu.freeInstance()
