import os
import sys

import pytest

sys.path.insert(0, os.path.dirname(__file__))

from heli_cosim.connections import load_side  # noqa: E402
from heli_cosim.cosim import Master  # noqa: E402
from heli_cosim.testing import skip_unless_ci  # noqa: E402

from fakes import controller_variables, plant_variables, write_md, write_md3  # noqa: E402


@pytest.fixture
def md_files(tmp_path):
    """Paths of controller/plant modelDescription.xml files with the real FMUs' variables (fakes.py)."""
    c = write_md(tmp_path / "controller" / "modelDescription.xml", "heli_controller", controller_variables())
    p = write_md(tmp_path / "plant" / "modelDescription.xml", "heli_plant", plant_variables())
    return c, p


@pytest.fixture
def sides(md_files):
    c, p = md_files
    return load_side(c, "controller"), load_side(p, "plant")


@pytest.fixture
def me_sides(tmp_path):
    c = write_md(tmp_path / "mc" / "modelDescription.xml", "heli_controller", controller_variables(), n_states=1)
    p = write_md(tmp_path / "mp" / "modelDescription.xml", "heli_plant", plant_variables(), n_states=1)
    return load_side(c, "controller"), load_side(p, "plant")


@pytest.fixture
def sides3(tmp_path):
    """The FMI 3.0 counterparts of `sides`: the same variables and value references."""
    c = write_md3(tmp_path / "c3" / "modelDescription.xml", "heli_controller", controller_variables())
    p = write_md3(tmp_path / "p3" / "modelDescription.xml", "heli_plant", plant_variables())
    return load_side(c, "controller"), load_side(p, "plant")


@pytest.fixture
def me_sides3(tmp_path):
    c = write_md3(tmp_path / "mc3" / "modelDescription.xml", "heli_controller", controller_variables(), n_states=1)
    p = write_md3(tmp_path / "mp3" / "modelDescription.xml", "heli_plant", plant_variables(), n_states=1)
    return load_side(c, "controller"), load_side(p, "plant")


def _native_built() -> None:
    try:
        import heli_cosim_native  # noqa: F401
    except ImportError:
        skip_unless_ci("heli_cosim_native is not built (scripts/setup.sh builds it)")


@pytest.fixture(params=list(Master), ids=lambda m: m.value)
def master(request):
    """Each master in turn (the native one needs heli_cosim_native built)."""
    if request.param is Master.NATIVE:
        _native_built()
    return request.param


@pytest.fixture
def native():
    """heli_cosim_native (built, else the test says so)."""
    _native_built()
    import heli_cosim_native

    return heli_cosim_native
