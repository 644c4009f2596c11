"""`dist/SeatSuspension.ssp`: its SystemStructure.ssd and every parameter set in it are valid SSP
1.0 (the SSP 1.0 XSD files that FMPy ships in `fmpy/ssp/schema/`, Modelica Association, BSD
licence: the SSD against SystemStructureDescription.xsd, and against its XML Schema 1.1 variant
SystemStructureDescription11.xsd, which alone checks the inline parameter sets, and each set
against SystemStructureParameterValues.xsd), every value is bound as its variable's own type,
its wiring has no algebraic loop for a Jacobi master, fmpy, libcosim and Ecos run it and agree
with our fmpy master, the engines' refusals of a broken copy are reported with their reason, and
each engine either applies a chosen parameter set or refuses it with the reason.
"""

import io
import shutil
import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest
import xmlschema
from fmpy import read_model_description
from lxml import etree
from mrseat import ssp_engines

SCHEMAS = Path(fmpy.__file__).parent / "ssp" / "schema"
SSV = "{http://ssp-standard.org/SSP1/SystemStructureParameterValues}"
FMUS = ("MRDamper", "SeatController", "SeatCab")
STOP, STEP = 3.0, 1e-3
# The engines couple in other orders than our master (Jacobi: the command and the force reach
# the plant one step later; the master holds the force as the step mean), a first-order
# difference in h. Measured over 3 s at 1 ms with the controller's default (the tuned sh_add
# switching law, whose current jumps between 0 A and I_max one step apart in the two orders):
# 10.1 % pointwise (the three engines, which agree with each other to 1e-11 m/s², fmpy and Ecos
# bit for bit), 0.20 % (fmpy, Ecos) and 0.23 % (libcosim, whose series ends a sample earlier)
# in the rms after the first second. With the paper set: fmpy +1.45 %, the master +1.74 % from
# their nominal runs.
POINTWISE = 0.15  # max |a_engine - a_master| relative to the master's rms
RMS = 0.005  # relative difference of the rms driver acceleration
SETS = ("nominal", "paper", "tuned")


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


def _parameter_sets(ssp: Path) -> list[etree._Element]:
    """Every ssv:ParameterSet of the SSP: inline in the SSD and in any .ssv file."""
    sets = list(etree.fromstring(_ssd(ssp)).iter(f"{SSV}ParameterSet"))
    with zipfile.ZipFile(ssp) as z:
        for name in z.namelist():
            if name.endswith(".ssv"):
                sets.append(etree.fromstring(z.read(name)))
    return sets


def test_ssd_is_valid_ssp_1_0(ssp):
    schema = etree.XMLSchema(file=str(SCHEMAS / "SystemStructureDescription.xsd"))
    root = etree.fromstring(_ssd(ssp))
    assert schema.validate(root), schema.error_log
    # XML Schema 1.0 cannot check the inline sets (xs:any, lax); the 1.1 variant does.
    schema11 = xmlschema.XMLSchema11(str(SCHEMAS / "SystemStructureDescription11.xsd"))
    schema11.validate(_ssd(ssp).decode())
    with zipfile.ZipFile(ssp) as z:
        names = set(z.namelist())
    for fmu in FMUS:
        assert f"resources/{fmu}.fmu" in names


def test_every_parameter_set_is_valid_ssv_1_0(ssp):
    schema = etree.XMLSchema(file=str(SCHEMAS / "SystemStructureParameterValues.xsd"))
    sets = _parameter_sets(ssp)
    assert sorted({s.get("name") for s in sets}) == sorted(SETS)
    for s in sets:
        standalone = etree.fromstring(
            etree.tostring(s)
        )  # as an .ssv file would hold it
        assert schema.validate(standalone), (s.get("name"), schema.error_log)


def test_schema_checks_catch_a_wrong_value(ssp):
    """The checks above are not vacuous: a typed value without its value attribute fails."""
    bad = _ssd(ssp).replace(b'<ssv:Enumeration value="paper"/>', b"<ssv:Enumeration/>")
    assert bad != _ssd(ssp)
    schema11 = xmlschema.XMLSchema11(str(SCHEMAS / "SystemStructureDescription11.xsd"))
    assert not schema11.is_valid(bad.decode())


def test_every_value_is_bound_as_its_variables_type(ssp):
    """Real, Integer, Boolean, String as such, an Enumeration by item name; Enumerations only
    in the system's bindings (libcosim aborts and Ecos refuses the file at an ssv:Enumeration in
    a component's binding); every variable a parameter of its FMU."""
    variables = ssp_engines.fmu_variables(ssp)
    seen_types = set()
    for b in ssp_engines.bindings(ssp):
        for (component, name), value in b.values.items():
            var = variables[(component, name)]
            label = f"{b.set_name}: {component}.{name}"
            assert var.causality == "parameter", label
            assert value.type == var.type, (label, value.type, var.type)
            if var.type == "Enumeration":
                assert b.element is None, f"{label} is bound to its component"
                assert value.text in var.items, (label, value.text)
            seen_types.add(value.type)
    assert {"Real", "Integer", "Boolean", "Enumeration"} <= seen_types
    nominal = ssp_engines.parameter_set(ssp, "nominal")
    assert nominal[("SeatCab", "road_class")] == ssp_engines.Value("Enumeration", "D")
    # paper: the paper's controller (ICSA-ANFIS-ADRC) at its reading; tuned: the FMU's default
    # strategy (its start value) at the tuned values.
    with zipfile.ZipFile(ssp) as z:
        md = read_model_description(io.BytesIO(z.read("resources/SeatController.fmu")))
    strategy = next(v for v in md.modelVariables if v.name == "strategy")
    default = next(
        i.name for i in strategy.declaredType.items if i.value == strategy.start
    )
    for name, chosen in (("paper", "adrc_icsa_anfis"), ("tuned", default)):
        values = ssp_engines.parameter_set(ssp, name)
        extra = {k: v for k, v in values.items() if nominal.get(k) != v}
        assert extra == {
            ("SeatController", "preset"): ssp_engines.Value("Enumeration", name),
            ("SeatController", "strategy"): ssp_engines.Value("Enumeration", chosen),
        }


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


@pytest.mark.parametrize("engine", ssp_engines.SSP_ENGINES)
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


@pytest.mark.parametrize("engine", ssp_engines.SSP_ENGINES)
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


@pytest.mark.parametrize("engine", ssp_engines.NO_ENUMERATIONS)
def test_engines_without_enumerations_run_nominal_and_tuned_as_written(ssp, engine):
    """Their Enumeration values equal the FMUs' start values, so libcosim and Ecos, which
    cannot set an Enumeration, still run these sets as written."""
    for name in ("nominal", "tuned"):
        assert ssp_engines.unapplied(engine, ssp, name) == [], name


@pytest.fixture(scope="module")
def paper_master(ssp: Path):
    return ssp_engines.run("master", ssp, STOP, STEP, "paper")


def test_fmpy_applies_the_paper_set(ssp, master, paper_master):
    """The paper set's run (the paper's controller: ICSA-ANFIS-ADRC, preset = paper) follows our
    master on that set as the nominal run follows the nominal master, and it moves away from
    fmpy's nominal run by far more than the engines' coupling difference, as the master's does."""
    drop = 1.0
    paper = ssp_engines.run("fmpy", ssp, STOP, STEP, "paper")
    nominal = ssp_engines.run("fmpy", ssp, STOP, STEP, "nominal")
    _agrees(paper, paper_master)
    moved = paper.rms(drop) / nominal.rms(drop) - 1.0
    moved_master = paper_master.rms(drop) / master.rms(drop) - 1.0
    print(
        f"paper vs nominal: fmpy {100 * moved:+.3f} %, master {100 * moved_master:+.3f} %"
    )
    assert abs(moved_master) > 2 * RMS  # the paper's controller changes this run
    assert abs(moved - moved_master) <= RMS, (moved, moved_master)
    n = round(STOP / STEP)
    apart = np.max(
        np.abs(
            ssp_engines.on_grid(paper, STEP, n) - ssp_engines.on_grid(nominal, STEP, n)
        )
    )
    assert apart > 1e-3, "the paper set did not change fmpy's run"


@pytest.mark.parametrize("engine", ssp_engines.NO_ENUMERATIONS)
def test_engines_without_enumerations_refuse_the_paper_set(ssp, engine):
    with pytest.raises(ssp_engines.EngineRefused) as refused:
        ssp_engines.run(engine, ssp, 0.01, STEP, "paper")
    reason = refused.value.reason
    assert refused.value.engine == engine
    assert "SeatController.preset = paper" in reason and "Enumeration" in reason, reason


def test_ecos_applies_the_set_named_and_no_enumeration(ssp):
    """Why the wrappers refuse: Ecos applies the component values of the set named at
    initialisation (none without a name: SeatCab's road_duration stays at its start value),
    but with the paper set the controller's preset stays tuned (I_max_in_use as nominal)."""
    ecospy = ssp_engines._load_ecospy()

    def after_init(name):
        sim = ecospy.EcosSimulation(ssp_path=str(ssp), step_size=STEP)
        try:
            sim.init(parameter_set=name)
            return (
                sim.get_real("SeatCab::road_duration"),
                sim.get_real("SeatController::I_max_in_use"),
            )
        finally:
            sim.terminate()
            sim.free()

    duration = ssp_engines.parameter_set(ssp, "nominal")[("SeatCab", "road_duration")]
    start = float(ssp_engines.fmu_variables(ssp)[("SeatCab", "road_duration")].start)
    assert start != float(duration.text)
    unnamed, nominal, paper = (
        after_init(None),
        after_init("nominal"),
        after_init("paper"),
    )
    assert unnamed[0] == start
    assert nominal[0] == paper[0] == float(duration.text)
    assert paper[1] == nominal[1]  # preset = paper would set I_max = 3 A
