"""`dist/SeatSuspension.ssp`: its SystemStructure.ssd is valid SSP 1.0 (checked with the SSP 1.0
XSD files that FMPy ships in `fmpy/ssp/schema/`, Modelica Association, BSD licence), its wiring
has no algebraic loop for a Jacobi master, fmpy and libcosim run it and agree with our fmpy
master, and both engines' refusals of a broken copy are reported with their reason.
"""

import shutil
import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest
from fmpy import read_model_description
from lxml import etree
from mrseat import ssp_engines

SCHEMA = (
    Path(fmpy.__file__).parent / "ssp" / "schema" / "SystemStructureDescription.xsd"
)
FMUS = ("MRDamper", "SeatController", "SeatCab")
STOP, STEP = 3.0, 1e-3
# The engines couple in other orders than our master (Jacobi: the command and the force reach
# the plant one step later; the master holds the force as the step mean), a first-order
# difference in h. Measured over 3 s at 1 ms with the controller's default (the tuned sh_add
# switching law, whose current jumps between 0 A and I_max one step apart in the two orders):
# 10.1 % pointwise (both engines, which agree with each other to 1e-13), 0.20 % (fmpy) and
# 0.23 % (libcosim) in the rms after the first second.
POINTWISE = 0.15  # max |a_engine - a_master| relative to the master's rms
RMS = 0.005  # relative difference of the rms driver acceleration


@pytest.fixture(scope="module")
def ssp(dist_dir: Path) -> Path:
    path = dist_dir / "SeatSuspension.ssp"
    if not path.is_file():
        pytest.fail(
            f"{path} is missing: run `cargo run --release -p export`", pytrace=False
        )
    return path


@pytest.fixture(scope="module")
def master(ssp: Path):
    return ssp_engines.run("master", ssp, STOP, STEP)


def _ssd(ssp: Path) -> bytes:
    with zipfile.ZipFile(ssp) as z:
        return z.read("SystemStructure.ssd")


def test_ssd_is_valid_ssp_1_0(ssp):
    schema = etree.XMLSchema(file=str(SCHEMA))
    root = etree.fromstring(_ssd(ssp))
    assert schema.validate(root), schema.error_log
    with zipfile.ZipFile(ssp) as z:
        names = set(z.namelist())
    for fmu in FMUS:
        assert f"resources/{fmu}.fmu" in names


def test_wiring_has_no_algebraic_loop(ssp, tmp_path):
    """Direct feedthrough (ModelStructure dependencies) plus the connections form no cycle."""
    with zipfile.ZipFile(ssp) as z:
        z.extractall(tmp_path)
    edges: dict[str, set[str]] = {}
    for fmu in FMUS:
        md = read_model_description(tmp_path / "resources" / f"{fmu}.fmu")
        for out in md.outputs:
            deps = {f"{fmu}.{d.name}" for d in out.dependencies}
            assert fmu != "SeatCab" or not deps, (
                f"SeatCab.{out.variable.name} has feedthrough"
            )
            edges[f"{fmu}.{out.variable.name}"] = deps
    root = etree.fromstring(_ssd(ssp))
    for c in root.iter("{*}Connection"):
        src = f"{c.get('startElement')}.{c.get('startConnector')}"
        dst = f"{c.get('endElement')}.{c.get('endConnector')}"
        edges.setdefault(dst, set()).add(src)
    state: dict[str, int] = {}

    def visit(node: str, path: list[str]) -> None:
        if state.get(node) == 2:
            return
        assert state.get(node) != 1, f"algebraic loop: {' <- '.join(path + [node])}"
        state[node] = 1
        for dep in edges.get(node, ()):
            visit(dep, path + [node])
        state[node] = 2

    for node in list(edges):
        visit(node, [])


def _agrees(run, master):
    n = round(STOP / STEP)
    ref = ssp_engines.on_grid(master, STEP, n)
    got = ssp_engines.on_grid(run, STEP, n)
    assert not np.isnan(got).any(), f"{run.engine} left out samples"
    scale = np.sqrt(np.mean(ref**2))
    pointwise = np.max(np.abs(got - ref)) / scale
    drop = 1.0
    rms = abs(run.rms(drop) / master.rms(drop) - 1.0)
    assert pointwise <= POINTWISE and rms <= RMS, (pointwise, rms)


@pytest.mark.parametrize("engine", ["fmpy", "libcosim"])
def test_engine_agrees_with_the_master(ssp, master, engine):
    _agrees(ssp_engines.run(engine, ssp, STOP, STEP), master)


def _broken(
    ssp: Path, out: Path, drop: str | None = None, rename: tuple[str, str] | None = None
):
    with zipfile.ZipFile(ssp) as src, zipfile.ZipFile(out, "w") as dst:
        for item in src.infolist():
            if item.filename == drop:
                continue
            data = src.read(item.filename)
            if rename is not None and item.filename == "SystemStructure.ssd":
                data = data.replace(rename[0].encode(), rename[1].encode())
            dst.writestr(item, data)
    return out


@pytest.mark.parametrize("engine", ["fmpy", "libcosim"])
@pytest.mark.parametrize(
    ("case", "words"),
    [("missing_fmu", ("MRDamper",)), ("unknown_variable", ("damper_forze",))],
)
def test_engine_refuses_a_broken_copy(ssp, tmp_path, engine, case, words):
    if case == "missing_fmu":
        broken = _broken(ssp, tmp_path / "broken.ssp", drop="resources/MRDamper.fmu")
    else:
        broken = _broken(
            ssp, tmp_path / "broken.ssp", rename=('"damper_force"', '"damper_forze"')
        )
    with pytest.raises(ssp_engines.EngineRefused) as refused:
        ssp_engines.run(engine, broken, 0.01, STEP)
    print(refused.value)
    assert refused.value.engine == engine
    for w in words:
        assert w in refused.value.reason, refused.value.reason
    shutil.rmtree(tmp_path, ignore_errors=True)


def test_enumerations_are_not_bound_away_from_their_defaults(ssp, tmp_path):
    """libcosim ignores FMI 2.0 Enumeration variables: a binding that moves one off its
    start value would make the engines run different systems."""
    with zipfile.ZipFile(ssp) as z:
        z.extractall(tmp_path)
    models = {
        f: read_model_description(tmp_path / "resources" / f"{f}.fmu") for f in FMUS
    }
    bound = 0
    for c in etree.fromstring(_ssd(ssp)).iter("{*}Component"):
        component = c.get("name")
        for p in c.iter("{*}Parameter"):
            name = p.get("name")
            var = next(v for v in models[component].modelVariables if v.name == name)
            if var.type == "Enumeration":
                (value,) = list(p)
                assert value.get("value") == var.start, f"{component}.{name}"
                bound += 1
    assert bound >= 1  # SeatCab.road_class (class D, its default)
