"""The buses the runner connects by: read from each archive's terminals
(FMI 3.0 terminalsAndIcons/, FMI 2.0 resources/), and a clear error naming
the FMU when the file is missing or a member names no variable."""

import os
import zipfile

import pytest

from heli_cosim.buses import ENTRIES
from heli_cosim.connections import Buses, contract, load_side
from heli_cosim.errors import RunnerError
from heli_cosim.fmi import FmiVersion
from heli_cosim.testing import skip_unless_ci

from fakes import controller_variables, plant_variables, write_md, write_md3, write_terminals

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
ARCHIVES = {
    "2.0": (os.path.join(ROOT, "dist", "HeliController.fmu"), os.path.join(ROOT, "dist", "HeliPlant.fmu")),
    "3.0": (
        os.path.join(ROOT, "dist", "fmi3", "HeliController.fmu"),
        os.path.join(ROOT, "dist", "fmi3", "HeliPlant.fmu"),
    ),
}


@pytest.mark.fmu
@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_the_real_archives_declare_the_buses(version):
    paths = ARCHIVES[version]
    missing = [p for p in paths if not os.path.exists(p)]
    if missing:
        skip_unless_ci(f"{' and '.join(missing)} not built: run `cargo run --release -p build-fmu` first")
    controller, plant = load_side(paths[0], "controller"), load_side(paths[1], "plant")
    with zipfile.ZipFile(paths[0]) as z:
        assert ENTRIES[FmiVersion(version)] in z.namelist()
    assert list(controller.terminals) == ["measurement", "actuators", "reference"]
    assert list(plant.terminals) == ["measurement", "actuators"]
    assert controller.terminals["measurement"] == plant.terminals["measurement"]
    assert len(controller.terminals["measurement"]) == 18 and controller.terminals["measurement"][-1] == "omega_z"
    bus = contract(controller, plant)
    assert bus.actuators == ("T_m", "T_t", "a_s", "b_s")
    assert bus.external == {f"{k}_ref_{a}" for k in "pva" for a in "xyz"}
    assert bus.measurement == controller.terminals["measurement"]
    m = bus.measured
    assert (m.position, m.velocity[0], m.rotation[3], m.rate) == (
        ("p_x", "p_y", "p_z"), "v_x", "R_21", ("omega_x", "omega_y", "omega_z")
    )
    assert [bus.units[n] for n in bus.actuators] == ["N", "N", "rad", "rad"]
    assert (bus.units["v_z"], bus.units["R_11"], bus.units["omega_y"]) == ("m/s", "", "rad/s")
    alone = Buses.of_plant(plant)
    assert (alone.actuators, alone.measurement, alone.units) == (bus.actuators, bus.measurement, bus.units)


def test_a_measurement_bus_that_is_no_measured_state_is_named_with_the_fmu():
    buses = Buses(("T_m",), ("p_x", "p_y", "p_z", "v_x"), {}, "plant FMU x.fmu")
    with pytest.raises(RunnerError) as e:
        _ = buses.measured
    assert str(e.value) == (
        "plant FMU x.fmu: the measurement bus has 4 members (p_x, p_y, p_z, v_x), not the measured "
        "state's 18: position (3), velocity (3), rotation (9), rate (3)"
    )


def test_a_member_that_names_no_variable_is_named_with_the_fmu(tmp_path):
    variables = plant_variables(drop=("b_s",))
    md = write_md(tmp_path / "plant" / "modelDescription.xml", "heli_plant", variables)
    write_terminals(md, "resources/terminalsAndIcons.xml", "heli_plant", variables, keep_every_member=True)
    side = load_side(md, "plant")
    with pytest.raises(RunnerError) as e:
        _ = side.terminals
    assert str(e.value) == (
        f"plant FMU {md}: resources/terminalsAndIcons.xml: terminal actuators has member 'b_s', "
        "which names no variable"
    )


@pytest.mark.parametrize("write, entry", [(write_md, ENTRIES[FmiVersion.FMI2]), (write_md3, ENTRIES[FmiVersion.FMI3])])
def test_an_fmu_without_terminals_is_named(tmp_path, write, entry):
    md = write(tmp_path / "c" / "modelDescription.xml", "heli_controller", controller_variables())
    os.remove(tmp_path / "c" / entry)
    with pytest.raises(RunnerError) as e:
        _ = load_side(md, "controller").terminals
    assert str(e.value) == (
        f"controller FMU {md} has no {entry}: its buses to the other FMU are not declared (build-fmu writes them)"
    )


def test_an_archive_without_terminals_is_named(tmp_path):
    md = write_md(tmp_path / "p" / "modelDescription.xml", "heli_plant", plant_variables())
    archive = tmp_path / "HeliPlant.fmu"
    with zipfile.ZipFile(archive, "w") as z:
        z.write(md, "modelDescription.xml")
    with pytest.raises(RunnerError, match=f"plant FMU {archive} has no resources/terminalsAndIcons.xml"):
        _ = load_side(str(archive), "plant").terminals
