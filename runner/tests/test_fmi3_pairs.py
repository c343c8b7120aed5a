"""FMI 3.0 and mixed pairs on the test doubles: the same loops through the
version-neutral instance, the FMI 3.0 calls they make, and the errors."""

from typing import Any

import numpy as np
import pytest

from heli_cosim.cli.cosim import main
from heli_cosim.connections import build_connections, load_side
from heli_cosim.cosim import CsExperiment, Master, cosim_instances
from heli_cosim.errors import ParameterError, RunnerError
from heli_cosim.fmi import FmiVersion
from heli_cosim.fmpy_instance import Fmi2Instance, Fmi3Instance
from heli_cosim.modelexchange import me_instances
from heli_cosim.setup import prepare

from fakes import (
    Fmi3Facade,
    IntegratorPlant,
    MEController,
    MEPlant,
    PController,
    as_instance,
    controller_variables,
    me_closed_form,
    with_c_functions,
    write_md3,
)

PAIRS = [("2.0", "2.0"), ("3.0", "3.0"), ("3.0", "2.0"), ("2.0", "3.0")]
IDS = [f"controller {c}, plant {p}" for c, p in PAIRS]


def _pick(pair, sides, sides3):
    """(controller side, plant side) of the FMI versions in `pair`."""
    by_version = {"2.0": sides, "3.0": sides3}
    return by_version[pair[0]][0], by_version[pair[1]][1]


def _cs(c, p, params=("controller.k_p=0.5",), master=Master.FMPY):
    setup = prepare(c, p, list(params))
    log: list[tuple] = []
    ctrl, plant = as_instance(PController("controller", c, log)), as_instance(IntegratorPlant("plant", p, log))
    names, data = cosim_instances(ctrl, plant, setup, CsExperiment(0.0, 2.0, 0.1, 0.2, master=master))
    return ctrl, plant, names, data


def _me(c, p, master=Master.FMPY):
    setup = prepare(c, p, ["controller.k_p=0.5"])
    log: list[tuple] = []
    ctrl, plant = as_instance(MEController("controller", c, log)), as_instance(MEPlant("plant", p, log))
    stats: dict[str, Any] = {}
    names, data = me_instances(ctrl, plant, setup, 0.0, 40.0, 0.5, 1e-10, 1e-12, stats=stats, master=master)
    return ctrl, plant, names, data, stats


def test_the_fmi3_doubles_are_fmi3(sides3, me_sides3):
    for c, p in (sides3, me_sides3):
        assert c.fmi_version is p.fmi_version is FmiVersion.FMI3
        assert {v.type for v in c.real_inputs} == {"Float64"}
        assert c.by_name["reference"].type == "Int32"
    assert me_sides3[0].n_states == 1


def test_reals_of_both_versions_connect(sides, sides3):
    for pair in PAIRS[2:]:
        conns = build_connections(*_pick(pair, sides, sides3))
        assert conns.missing == []
        assert len(conns.to_controller) == 18 and len(conns.to_plant) == 4
        # an output of one version feeds an input of the other, both ways
        assert {(a.type, b.type) for a, b in conns.to_controller + conns.to_plant} == {
            ("Real", "Float64"),
            ("Float64", "Real"),
        }


@pytest.mark.parametrize("pair", PAIRS, ids=IDS)
def test_cosim_of_every_pair_is_the_fmi2_loop(sides, sides3, pair, master):
    *_, names2, fmi2 = _cs(*sides)
    c, p = _pick(pair, sides, sides3)
    ctrl, plant, names, data = _cs(c, p, master=master)
    assert names == names2
    np.testing.assert_array_equal(data, fmi2)
    k = np.arange(0, 21, 2)
    np.testing.assert_allclose(data[:, names.index("p_x")], 1 + 4 * (1 - 0.05) ** k, rtol=1e-12)
    for instance, version in ((ctrl, pair[0]), (plant, pair[1])):
        assert instance.version is FmiVersion(version)
        if instance.version is FmiVersion.FMI3:
            calls = instance.fmu.calls
            # the experiment goes to enterInitializationMode (FMI 3.0 has no setupExperiment)
            assert ("enterInitializationMode", None, 0.0, 2.0) in calls
            assert sum(call[0] == "doStep" for call in calls) == 20


def test_fmi3_parameters_are_set_by_fmi3_type_before_initialization(sides3):
    c, p = sides3
    ctrl, *_ = _cs(c, p, params=("controller.k_p=0.5", "reference=2"))
    names = [call[0] for call in ctrl.fmu.calls]
    set_int = names.index("setInt32")
    assert names.index("setFloat64") < set_int < names.index("enterInitializationMode")
    assert ctrl.fmu.calls[set_int][1:] == ((sides3[0].by_name["reference"].valueReference,), (2,))
    assert ctrl.fmu.fmu2.params_at_init[ctrl.fmu.fmu2.vr["reference"]] == 2


@pytest.mark.parametrize("pair", PAIRS, ids=IDS)
def test_model_exchange_of_every_pair_is_the_fmi2_loop(me_sides, me_sides3, pair, master):
    *_, names2, fmi2, stats2 = _me(*me_sides)
    c, p = _pick(pair, me_sides, me_sides3)
    ctrl, plant, names, data, stats = _me(c, p, master=master)
    assert names == names2 and stats["events"] == stats2["events"] == [10.0, 30.0]
    np.testing.assert_array_equal(data, fmi2)
    x_ref, _ = me_closed_form(data[:, 0])
    np.testing.assert_allclose(data[:, names.index("p_x")], x_ref, rtol=0, atol=2e-6)
    for instance in (ctrl, plant):
        if instance.version is FmiVersion.FMI3:
            calls = [call[0] for call in instance.fmu.calls]
            # FMI 3.0's event mode after initialization: update the discrete states, then continuous time
            i_exit = calls.index("exitInitializationMode")
            assert calls[i_exit + 1 : calls.index("enterContinuousTimeMode")].count("updateDiscreteStates") >= 1
            assert "getContinuousStateDerivatives" in calls
            assert calls.count("enterEventMode") == 2  # at 10 s and 30 s


@pytest.mark.parametrize(
    "flags, message",
    [((False, True, False), "asked to terminate"), ((False, False, True), "returned early")],
    ids=["terminateSimulation", "earlyReturn"],
)
def test_fmi3_do_step_results_that_the_loop_cannot_follow_are_errors(sides3, flags, message, master):
    c, p = sides3
    setup = prepare(c, p)
    log: list[tuple] = []
    plant_double = Fmi3Facade(IntegratorPlant("plant", p, log))
    plant_double.step_flags = flags
    ctrl = as_instance(PController("controller", c, log))
    with pytest.raises(RunnerError, match=f"plant FMU {message}"):
        cosim_instances(ctrl, Fmi3Instance(with_c_functions(plant_double, 3), "plant"), setup,
                        CsExperiment(0.0, 1.0, 0.1, master=master))


def test_event_handling_needed_alone_changes_nothing(sides3, master):
    """eventHandlingNeeded is meaningless with eventModeUsed = false: the loop goes on."""
    c, p = sides3
    setup = prepare(c, p, ["controller.k_p=0.5"])
    log: list[tuple] = []
    plant_double = Fmi3Facade(IntegratorPlant("plant", p, log))
    plant_double.step_flags = (True, False, False)
    ctrl = as_instance(PController("controller", c, log))
    *_, reference = _cs(*sides3)
    plant = Fmi3Instance(with_c_functions(plant_double, 3), "plant")
    _, data = cosim_instances(ctrl, plant, setup, CsExperiment(0.0, 2.0, 0.1, 0.2, master=master))
    np.testing.assert_array_equal(data, reference)


def test_an_instance_never_initialized_is_not_terminated(sides, sides3):
    for c, _ in (sides, sides3):
        log: list[tuple] = []
        instance = as_instance(PController("controller", c, log))
        instance.terminate()
        assert log == []


@pytest.mark.parametrize("pair", PAIRS, ids=IDS)
def test_a_reset_pair_flies_the_next_run_as_a_fresh_pair(sides, sides3, pair, master):
    """heli-campaign's reuse of a pair between runs: terminate and reset each
    instance, then the next run's own parameters and initialisation."""
    c, p = _pick(pair, sides, sides3)
    log: list[tuple] = []
    ctrl, plant = as_instance(PController("controller", c, log)), as_instance(IntegratorPlant("plant", p, log))
    e = CsExperiment(0.0, 2.0, 0.1, 0.2, master=master)
    _, first = cosim_instances(ctrl, plant, prepare(c, p, ["controller.k_p=0.9"]), e)
    for instance in (ctrl, plant):
        instance.reset()
    _, again = cosim_instances(ctrl, plant, prepare(c, p, ["controller.k_p=0.5"]), e)
    *_, fresh = _cs(c, p)
    np.testing.assert_array_equal(again, fresh)
    assert not np.array_equal(first, again)  # the first run's k_p did not stay
    for role in ("controller", "plant"):
        calls = [e[1] for e in log if e[0] == role]
        assert calls.count("reset") == 1
        i = calls.index("reset")
        # terminated after the first run, initialised again after the reset (the double checks the modes)
        assert calls[i - 1] == "terminate" and "enterInitializationMode" in calls[i + 1 :]


def test_reset_of_an_instance_never_initialized_does_not_terminate_it(sides, sides3):
    for c, _ in (sides, sides3):
        log: list[tuple] = []
        instance = as_instance(PController("controller", c, log))
        instance.reset()
        assert [e[1] for e in log] == ["reset"]
    # the FMI 3.0 instance forgets the last run's experiment: the next one brings its own
    with pytest.raises(RunnerError, match="setup_experiment must come before enter_initialization_mode"):
        instance.enter_initialization_mode()


def test_a_type_the_version_cannot_set_is_a_parameter_error(sides3):
    c, _ = sides3
    instance = as_instance(PController("controller", c, []))
    with pytest.raises(ParameterError, match="FMI 3.0 type Binary"):
        instance.set_values("Binary", [1], [b"\x00"])
    with pytest.raises(ParameterError, match="FMI 2.0 type Float64"):
        Fmi2Instance(instance.fmu.fmu2, "controller").set_values("Float64", [1], [1.0])


FMI1_MD = """<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="1.0" modelName="m" modelIdentifier="m" guid="{m}"
  numberOfContinuousStates="0" numberOfEventIndicators="0">
  <ModelVariables>
    <ScalarVariable name="T_m" valueReference="0" causality="output"><Real/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>
"""


def _fmi31(tmp_path):
    path = write_md3(tmp_path / "c31" / "modelDescription.xml", "heli_controller", controller_variables())
    with open(path) as f:
        text = f.read().replace('fmiVersion="3.0"', 'fmiVersion="3.1"')
    with open(path, "w") as f:
        f.write(text)
    return path


@pytest.mark.parametrize("version", ["1.0", "3.1"])
def test_an_fmi_version_the_runner_does_not_run_is_refused_naming_the_file(tmp_path, version):
    if version == "1.0":
        path = tmp_path / "v1" / "modelDescription.xml"
        path.parent.mkdir()
        path.write_text(FMI1_MD)
        path = str(path)
    else:
        path = _fmi31(tmp_path)
    with pytest.raises(RunnerError, match=f"controller FMU {path}: fmiVersion '{version}' is not supported"):
        load_side(path, "controller")


def test_cli_names_the_file_of_an_unknown_fmi_version(tmp_path, md_files, capsys):
    _, p = md_files
    path = _fmi31(tmp_path)
    rc = main(["--controller", path, "--plant", p, "--out", str(tmp_path / "out"), "--quiet"])
    err = capsys.readouterr().err
    assert rc == 1
    assert path in err and "'3.1'" in err and "FMI 2.0 and 3.0" in err
    # a version fmpy cannot read at all: fmpy's message, with the file named
    with open(path) as f:
        text = f.read().replace('fmiVersion="3.1"', 'fmiVersion="4.0"')
    with open(path, "w") as f:
        f.write(text)
    rc = main(["--controller", path, "--plant", p, "--out", str(tmp_path / "out"), "--quiet"])
    err = capsys.readouterr().err
    assert rc == 1 and path in err and "4.0" in err
