"""Shared fixtures for the FMU/SSP tests in tests/python/.

A missing build is not skipped: if the FMUs/SSP or the heli-sim reference
binary are missing, the dependent tests FAIL with an instruction how to build
them. The skips are test_fmus.py's checks of the platforms a build left out
(HELI_FMU_WINDOWS=0, HELI_FMU_PLATFORMS); each says so, and under CI
(CI=true) fails instead (heli_cosim.testing.skip_unless_ci, as every skip).
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path
from typing import Any

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model, FMU2Slave

REPO = Path(__file__).resolve().parents[2]
BUILD_HINT = "run cargo run --release -p build-fmu first"


def _require(path: Path, hint: str = BUILD_HINT) -> str:
    if not path.is_file():
        pytest.fail(f"{path} is missing: {hint}", pytrace=False)
    return str(path)


@pytest.fixture(scope="session")
def repo_root() -> Path:
    assert (REPO / "Cargo.toml").is_file(), f"repository root not found at {REPO}"
    return REPO


@pytest.fixture(scope="session")
def plant_fmu(repo_root) -> str:
    return _require(repo_root / "dist" / "HeliPlant.fmu")


@pytest.fixture(scope="session")
def controller_fmu(repo_root) -> str:
    return _require(repo_root / "dist" / "HeliController.fmu")


@pytest.fixture(scope="session")
def ssp_file(repo_root) -> str:
    return _require(repo_root / "dist" / "HeliClosedLoop.ssp")


@pytest.fixture(scope="module")
def hifi_fmu(repo_root) -> str:
    return _require(repo_root / "dist" / "HeliPlantHiFi.fmu")


@pytest.fixture(scope="module")
def hifi_ssp(repo_root) -> str:
    return _require(repo_root / "dist" / "HeliClosedLoopHiFi.ssp")


#: the FMUs build-fmu writes, as dist/<name>.fmu (FMI 2.0) and dist/fmi3/<name>.fmu (FMI 3.0)
FMU_NAMES = ("HeliController", "HeliPlant", "HeliPlantHiFi")


@pytest.fixture(params=FMU_NAMES)
def fmu_name(request) -> str:
    """Each of FMU_NAMES in turn."""
    return request.param


@pytest.fixture(scope="session")
def fmi2_fmus(repo_root) -> dict[str, str]:
    return {name: _require(repo_root / "dist" / f"{name}.fmu") for name in FMU_NAMES}


@pytest.fixture(scope="session")
def fmi3_fmus(repo_root) -> dict[str, str]:
    return {name: _require(repo_root / "dist" / "fmi3" / f"{name}.fmu") for name in FMU_NAMES}


@pytest.fixture(scope="session")
def heli_sim(repo_root) -> str:
    return _require(
        repo_root / "target" / "release" / "heli-sim", "run cargo build --release -p heli-sim first"
    )


class Unpacked:
    """An FMU extracted once per session; make() instantiates FMU2Slave/FMU2Model."""

    def __init__(self, path: str):
        self.path = path
        self.md = read_model_description(path)
        self.dir = extract(path)
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.vr = {n: v.valueReference for n, v in self.vars.items()}
        self._live: list[Any] = []

    def make(self, kind: str = "cs", name: str | None = None, logging_on: bool = False):
        cls = FMU2Slave if kind == "cs" else FMU2Model
        iface = self.md.coSimulation if kind == "cs" else self.md.modelExchange
        fmu = cls(
            guid=self.md.guid,
            unzipDirectory=self.dir,
            modelIdentifier=iface.modelIdentifier,
            instanceName=name or self.md.modelName,
        )
        fmu.instantiate(loggingOn=logging_on)
        self._live.append(fmu)
        return fmu

    def release(self, fmu) -> None:
        try:
            fmu.freeInstance()
        finally:
            if fmu in self._live:
                self._live.remove(fmu)

    def close(self) -> None:
        for fmu in list(self._live):
            try:
                fmu.freeInstance()
            except Exception:
                pass
        self._live.clear()
        shutil.rmtree(self.dir, ignore_errors=True)


@pytest.fixture(scope="session")
def plant(plant_fmu):
    u = Unpacked(plant_fmu)
    yield u
    u.close()


@pytest.fixture(scope="session")
def controller(controller_fmu):
    u = Unpacked(controller_fmu)
    yield u
    u.close()


@pytest.fixture(scope="module")
def hifi(hifi_fmu):
    u = Unpacked(hifi_fmu)
    yield u
    u.close()


@pytest.fixture(scope="session")
def cs_60s(controller_fmu, plant_fmu):
    """The runner's default experiment in Co-Simulation: 60 s at 1 ms, recorded
    every 0.01 s, the inputs held over each step (no input derivatives: the
    loop heli-sim flies)."""
    import heli_cosim

    names, data = heli_cosim.run_cosim(
        controller_fmu, plant_fmu, stop_time=60.0, step=0.001, output_interval=0.01, input_derivatives=0
    )
    return {n: data[:, i] for i, n in enumerate(names)}


@pytest.fixture(scope="session")
def me_60s_run(controller_fmu, plant_fmu):
    """The default experiment in Model Exchange at RK45 rtol = atol = 1e-8, recorded
    every 0.01 s: the reference the Co-Simulation runs are measured against.
    Returns (names, data, solver stats, wall time [s])."""
    import time

    import heli_cosim

    stats: dict = {}
    t0 = time.perf_counter()
    names, data = heli_cosim.run_model_exchange(
        controller_fmu, plant_fmu, stop_time=60.0, output_interval=0.01, rtol=1e-8, atol=1e-8, stats=stats
    )
    return names, data, stats, time.perf_counter() - t0


@pytest.fixture(scope="session")
def heli_sim_csv(heli_sim, tmp_path_factory):
    import numpy as np

    out = tmp_path_factory.mktemp("heli_sim") / "ref.csv"
    subprocess.run([heli_sim, "--csv", str(out), "--output-interval", "0.01"], check=True,
                   stdout=subprocess.DEVNULL, cwd=str(REPO))
    d = np.genfromtxt(out, delimiter=",", names=True)
    assert d.dtype.names is not None, f"{out} has no header"
    return {n: d[n] for n in d.dtype.names}
