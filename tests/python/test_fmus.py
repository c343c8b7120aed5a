"""fmpy validation, the FMI 2.0 and 3.0 XSDs, FMI 3.0's terminals, and each FMU
simulated alone by fmpy.simulate_fmu, in both versions.

Measured (dist/ as built at the time of writing; fmpy 0.3.32):
- validate_fmu: [] for every FMU of both versions; every modelDescription.xml
  and terminalsAndIcons.xml passes its version's schema.
- each FMU alone, 0..2 s, every output: FMI 3.0 equals FMI 2.0 bit for bit in
  Co-Simulation (1 ms) and also in Model Exchange (CVode rtol 1e-10), 0.1 s
  per run at most.
- plant alone with its default (hover-ish) inputs, 0..0.5 s:
  |p - p0| = (0.0077, 0.0353, 0.0012) m, phi = 0.385 rad (already rolling:
  the starts are not a trim, docs/model.md §3); over 2 s it has fallen 9.4 m, so the
  hover checks stop at 0.5 s.
- plant CS (1 ms) vs ME (CVode rtol 1e-10) at 0.5 s: max |diff| 4.7e-9 over
  p, v, Euler angles.
- controller, reference=2 with a still plant at p_hover=(0,0,10):
  T_m = 80.442 = 8.2*9.81 exactly (relative error 0.0) in CS and ME.
"""

from __future__ import annotations

import io
import os
import zipfile
from typing import Any

import fmpy
import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.model_description import ValidationError
from fmpy.validation import validate_fmu

from heli_cosim.testing import skip_unless_ci

SCHEMAS = os.path.join(os.path.dirname(fmpy.__file__), "schema")
XSD = {
    "2.0": os.path.join(SCHEMAS, "fmi2", "fmi2ModelDescription.xsd"),
    "3.0": os.path.join(SCHEMAS, "fmi3", "fmi3ModelDescription.xsd"),
}
TERMINALS_XSD = os.path.join(SCHEMAS, "fmi3", "fmi3TerminalsAndIcons.xsd")
TERMINALS_XML = "terminalsAndIcons/terminalsAndIcons.xml"
VERSIONS = ("2.0", "3.0")
#: the binaries folder and library extension of Linux and Windows x86-64, by version
PLATFORMS = {
    "2.0": (("linux64", "so"), ("win64", "dll")),
    "3.0": (("x86_64-linux", "so"), ("x86_64-windows", "dll")),
}
HOVER_T_M = 8.2 * 9.81
PLANT_OUT = ["p_x", "p_y", "p_z", "v_x", "v_y", "v_z", "phi", "theta", "psi"]
HORIZON = 0.5  # the plant's hover checks
ALONE = 2.0  # each FMU alone
KINDS = ("CoSimulation", "ModelExchange")
#: the controller alone flies reference=2 from a still plant at the hover point
CONTROLLER_HOVER = {"reference": 2, "p_x": 0.0, "p_y": 0.0, "p_z": 10.0}

R_NAMES = [f"R_{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)]
MEASUREMENT = [f"{k}_{a}" for k in ("p", "v") for a in "xyz"] + R_NAMES + [f"omega_{a}" for a in "xyz"]
ACTUATORS = ["T_m", "T_t", "a_s", "b_s"]
REFERENCE = [f"{k}_ref_{a}" for k in ("p", "v", "a") for a in "xyz"]


def _read(fmu_path: str, member: str) -> bytes:
    with zipfile.ZipFile(fmu_path) as z:
        return z.read(member)


def _paths(fmi2_fmus, fmi3_fmus) -> dict[str, dict[str, str]]:
    return {"2.0": fmi2_fmus, "3.0": fmi3_fmus}


@pytest.fixture(params=VERSIONS)
def version(request) -> str:
    return request.param


@pytest.fixture
def any_fmu(version, fmu_name, fmi2_fmus, fmi3_fmus):
    return version, _paths(fmi2_fmus, fmi3_fmus)[version][fmu_name]


@pytest.fixture
def fmi3_fmu(fmu_name, fmi3_fmus):
    return fmu_name, fmi3_fmus[fmu_name]


def test_validate_fmu_reports_nothing(any_fmu):
    _, path = any_fmu
    assert validate_fmu(path) == []


def test_every_archive_carries_linux_and_windows_binaries_and_validates(any_fmu, ssp_file, hifi_ssp):
    """Each archive of either version holds both platforms' binaries
    (build-fmu cross-builds Windows), and so do the FMI 2.0 archives' copies
    in the SSP archives; validate_fmu is clean on the two-platform archive."""
    if os.environ.get("HELI_FMU_WINDOWS") == "0":
        skip_unless_ci("HELI_FMU_WINDOWS=0: the FMUs carry Linux binaries only")
    version, path = any_fmu
    md = read_model_description(path)
    ids = {md.coSimulation.modelIdentifier, md.modelExchange.modelIdentifier}
    wanted = {f"binaries/{folder}/{i}.{x}" for i in ids for folder, x in PLATFORMS[version]}
    with zipfile.ZipFile(path) as z:
        contents = {path: set(z.namelist())}
    if version == "2.0":
        inner = f"resources/{os.path.basename(path)}"
        for ssp in (ssp_file, hifi_ssp):
            with zipfile.ZipFile(ssp) as z:
                if inner in z.namelist():
                    with zipfile.ZipFile(io.BytesIO(z.read(inner))) as copy:
                        contents[f"{ssp}:{inner}"] = set(copy.namelist())
        assert len(contents) > 1, f"no SSP archive embeds {inner}"
    for where, names in contents.items():
        assert wanted <= names, f"{where} lacks {sorted(wanted - names)}"
    # fmpy names the platforms of either version by the FMI 2.0 folders.
    assert {"linux64", "win64"} <= set(fmpy.supported_platforms(path))
    assert validate_fmu(path) == []


def test_model_description_passes_its_versions_xsd(any_fmu):
    from lxml import etree

    version, path = any_fmu
    schema = etree.XMLSchema(file=XSD[version])
    root = etree.fromstring(_read(path, "modelDescription.xml"))
    assert root.get("fmiVersion") == version
    ok = schema.validate(root)
    assert ok, "\n".join(f"line {e.line}: {e.message}" for e in schema.error_log)


def test_fmpy_validation_includes_the_schema(any_fmu, tmp_path):
    """Confirm validate_fmu/read_model_description(validate=True) do XSD validation:
    an XSD-only violation (an attribute the schema does not declare) is reported."""
    from lxml import etree

    _, path = any_fmu
    root = etree.fromstring(_read(path, "modelDescription.xml"))
    root.find("ModelVariables/*").set("bogusAttribute", "1")
    broken = tmp_path / "modelDescription.xml"
    broken.write_bytes(etree.tostring(root, xml_declaration=True, encoding="UTF-8"))
    with pytest.raises(ValidationError) as e:
        read_model_description(str(broken), validate=True)
    assert any("bogusAttribute" in p for p in e.value.problems)


def _unit(v: Any) -> Any:
    """A variable's unit, its own or its declared type's (the FMI 3.0
    archives declare one Float64 type per unit)."""
    return v.unit or (v.declaredType.unit if v.declaredType else None)


def test_fmi3_has_the_fmi2_variables(fmi2_fmus, fmi3_fmu):
    """Names, value references, causality, variability, units and starts as in
    FMI 2.0, so a master connects either version to the other by name."""
    name, path = fmi3_fmu
    two = {v.name: v for v in read_model_description(fmi2_fmus[name]).modelVariables}
    three = {v.name: v for v in read_model_description(path).modelVariables}
    assert set(three) - set(two) == {"time"} and set(two) <= set(three)
    assert (three["time"].causality, three["time"].valueReference) == ("independent", 999999)
    types = {"Real": "Float64", "Integer": "Int32"}
    for n, v in two.items():
        w = three[n]
        assert w.type == types[v.type], n
        for attr in ("valueReference", "causality", "variability", "initial"):
            assert getattr(w, attr) == getattr(v, attr), (n, attr)
        assert _unit(w) == _unit(v), n
        assert (w.start is None) == (v.start is None), n
        if v.start is not None:
            assert float(w.start) == float(v.start), n


def test_terminals_pass_the_fmi3_terminals_xsd(fmi3_fmu):
    from lxml import etree

    _, path = fmi3_fmu
    schema = etree.XMLSchema(file=TERMINALS_XSD)
    root = etree.fromstring(_read(path, TERMINALS_XML))
    ok = schema.validate(root)
    assert ok, "\n".join(f"line {e.line}: {e.message}" for e in schema.error_log)


def test_terminals_group_the_buses_of_variables_that_exist(fmi3_fmu):
    from lxml import etree

    name, path = fmi3_fmu
    variables = {v.name: v for v in read_model_description(path).modelVariables}
    root = etree.fromstring(_read(path, TERMINALS_XML))
    terminals = {
        t.get("name"): [m.get("variableName") for m in t.findall("TerminalMemberVariable")]
        for t in root.findall("Terminals/Terminal")
    }
    is_controller = name == "HeliController"
    # causality of each bus seen from this FMU
    expected = {
        "measurement": (MEASUREMENT, "input" if is_controller else "output"),
        "actuators": (ACTUATORS, "output" if is_controller else "input"),
    }
    if is_controller:
        expected["reference"] = (REFERENCE, "input")
    assert set(terminals) == set(expected)
    for terminal, (members, causality) in expected.items():
        assert terminals[terminal] == members, terminal
        for m in members:
            assert m in variables, (terminal, m)
            assert variables[m].causality == causality, (terminal, m)


def _alone(path: str, name: str, kind: str, stop: float):
    kw = dict(step_size=1e-3) if kind == "CoSimulation" else dict(relative_tolerance=1e-10)
    start_values = CONTROLLER_HOVER if name == "HeliController" else {}
    return simulate_fmu(path, fmi_type=kind, stop_time=stop, output_interval=0.01, start_values=start_values, **kw)


@pytest.fixture(scope="module")
def alone_runs(fmi2_fmus, fmi3_fmus):
    """Every FMU of both versions alone, CS and ME, 0..2 s, every output."""
    paths = _paths(fmi2_fmus, fmi3_fmus)
    return {(v, n, k): _alone(paths[v][n], n, k, ALONE) for v in VERSIONS for n in fmi2_fmus for k in KINDS}


@pytest.mark.parametrize("kind", KINDS)
def test_alone_runs_to_the_end_with_finite_outputs(alone_runs, version, fmu_name, kind):
    r = alone_runs[(version, fmu_name, kind)]
    assert r["time"][-1] == pytest.approx(ALONE) and len(r) == 201
    assert len(r.dtype.names) > 20  # every output, not a chosen few
    for n in r.dtype.names:
        assert np.all(np.isfinite(r[n])), n


def test_fmi3_alone_equals_fmi2(alone_runs, fmu_name):
    for kind in KINDS:
        two, three = alone_runs[("2.0", fmu_name, kind)], alone_runs[("3.0", fmu_name, kind)]
        assert two.dtype.names == three.dtype.names
        if kind == "CoSimulation":
            # the same Rust model underneath: bit for bit (measured)
            for n in two.dtype.names:
                assert np.array_equal(two[n], three[n]), n
        else:
            # fmpy's CVode (rtol 1e-10) on the same right-hand side (measured: bit for bit too)
            for n in two.dtype.names:
                np.testing.assert_allclose(three[n], two[n], rtol=1e-8, atol=1e-10, err_msg=n)


@pytest.mark.parametrize("kind", KINDS)
def test_plant_alone_stays_near_hover(alone_runs, version, kind):
    r = alone_runs[(version, "HeliPlant", kind)]
    r = r[r["time"] <= HORIZON + 1e-9]
    assert r["time"][-1] == pytest.approx(HORIZON)
    p0 = np.array([5.0, 5.0, 0.0])
    p = np.stack([r["p_x"], r["p_y"], r["p_z"]], axis=1)
    assert np.allclose(p[0], p0, atol=0, rtol=0)
    dev = np.abs(p - p0).max()
    assert dev < 0.1, f"max |p - p0| over {HORIZON} s = {dev:.4g} m (measured 0.035 m)"
    # velocities stay small; the roll builds up (no trim) but is far from overturning
    v = np.stack([r["v_x"], r["v_y"], r["v_z"]], axis=1)
    assert np.abs(v).max() < 0.5
    assert np.abs(r["phi"]).max() < 0.6 and np.abs(r["theta"]).max() < 0.2


def test_plant_cs_and_me_agree(alone_runs, version):
    cs, me = (alone_runs[(version, "HeliPlant", k)] for k in KINDS)
    i = int(np.argmin(np.abs(cs["time"] - HORIZON)))
    assert cs["time"][i] == pytest.approx(HORIZON) and me["time"][i] == pytest.approx(HORIZON)
    diffs = {n: abs(cs[n][i] - me[n][i]) for n in PLANT_OUT}
    worst = max(diffs, key=lambda n: diffs[n])
    # measured: 4.7e-9
    assert diffs[worst] < 1e-4, f"CS vs ME at {HORIZON} s: {worst} differs by {diffs[worst]:.3g}"


@pytest.mark.parametrize("kind", KINDS)
def test_controller_alone_hover_thrust(alone_runs, version, kind):
    r = alone_runs[(version, "HeliController", kind)]
    rel = np.abs(r["T_m"] / HOVER_T_M - 1.0).max()
    assert rel <= 1e-6, f"T_m relative error {rel:.3g} (measured 0)"
    for a in "xyz":
        assert np.abs(r[f"p_e_{a}"]).max() < 1e-12
        assert np.all(r[f"p_c_{a}"] == CONTROLLER_HOVER.get(f"p_{a}"))  # reference = 2 reached the FMU
    assert np.abs(r["e_R_norm"]).max() < 1e-9


#: every platform build-fmu builds (scripts/setup.sh installs them all), by version
ALL_PLATFORMS = {
    "2.0": PLATFORMS["2.0"] + (("darwin64", "dylib"),),
    "3.0": PLATFORMS["3.0"] + (("aarch64-linux", "so"), ("x86_64-darwin", "dylib"), ("aarch64-darwin", "dylib")),
}


def test_every_archive_carries_every_platform_and_fmpy_sees_darwin64(any_fmu):
    """With every platform built (no HELI_FMU_PLATFORMS), FMI 2.0 archives
    hold linux64, win64 and the universal darwin64, FMI 3.0 archives the
    five platform tuples; fmpy names a Mac's platform darwin64 on Intel and
    Apple silicon alike and finds it in both versions (README, Platforms)."""
    if os.environ.get("HELI_FMU_PLATFORMS") or os.environ.get("HELI_FMU_WINDOWS") == "0":
        skip_unless_ci("HELI_FMU_PLATFORMS / HELI_FMU_WINDOWS=0: not every platform is built")
    version, path = any_fmu
    md = read_model_description(path)
    ids = {md.coSimulation.modelIdentifier, md.modelExchange.modelIdentifier}
    wanted = {f"binaries/{folder}/{i}.{x}" for i in ids for folder, x in ALL_PLATFORMS[version]}
    with zipfile.ZipFile(path) as z:
        names = set(z.namelist())
    assert wanted <= names, f"{path} lacks {sorted(wanted - names)}"
    assert {"darwin64", "linux64", "win64"} <= set(fmpy.supported_platforms(path))
