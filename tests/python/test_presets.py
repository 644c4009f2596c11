"""`python -m mrseat.presets`: the tuned preset regenerated from the repository alone (at the
tuner's CI budget): one value set per sensing mode, the same parameters in each, every tuned
strategy's parameters, the shared I_max fixed for the strategies after the first, no machine
path in the provenance."""

import json

import pytest
from mrseat import presets


@pytest.fixture(scope="module")
def quick_preset(tmp_path_factory, dist_dir):
    work = tmp_path_factory.mktemp("presets")
    out = work / "tuned.json"
    assert presets.main(["--quick", "--out", str(out), "--work", str(work)]) == 0
    return json.loads(out.read_text()), work


def test_every_mode_holds_the_same_tuned_parameters(quick_preset):
    preset, _ = quick_preset
    assert list(preset["values"]) == list(presets.MODES)
    names = {p.split("=")[0] for s in presets.TUNED for p in (*s.params, *s.fixed)}
    for mode, values in preset["values"].items():
        assert set(values) == names, mode
    assert preset["default_strategy"] in {s.name for s in presets.TUNED}


def test_the_shared_current_is_fixed_for_the_later_strategies(quick_preset):
    preset, _ = quick_preset
    for mode, values in preset["values"].items():
        for s in presets.TUNED[1:]:
            run = preset["provenance"][f"{mode}/{s.name}"]
            assert float(run["fixed"]["I_max"]) == values["I_max"], (mode, s.name)


def test_realistic_modes_tune_with_noise_and_the_provenance_names_no_machine_path(
    quick_preset,
):
    preset, work = quick_preset
    for key, run in preset["provenance"].items():
        if key == "note":
            continue
        noisy = not key.startswith("ideal/")
        assert (run["scenario"]["noise"] is not None) == noisy, key
        text = json.dumps(run).replace(str(work), "WORK")  # the test's own --out
        assert "dist/SeatController.fmu" in text
        assert "/tmp" not in text and str(presets.ROOT) not in text, key


def test_the_settings_a_strategy_was_tuned_under_are_in_the_preset(quick_preset):
    preset, _ = quick_preset
    for values in preset["values"].values():
        assert values["reference"] == 1.0  # washout (the ADRC is tuned with it)
        assert values["saturation_aware"] == 1.0


def test_a_parameter_tuned_by_two_strategies_is_an_error(dist_dir):
    from mrseat import catalogue, interface

    cat = catalogue.read_catalogue(dist_dir / interface.CONTROLLER_FILE)
    run = {"tuned": {"I_max": 2.9}, "held_out": {"mean": 0.5}}
    with pytest.raises(ValueError, match="I_max is tuned by two strategies"):
        presets.compose({"ideal": {"a": run, "b": run}}, cat)
