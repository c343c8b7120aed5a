"""The pair as system-level tools take it: fmu-manipulation-toolbox's FMU
container built from the shipped SSP, and a master that initialises the
controller before the plant.

Measured (dist/ at the time of writing; reference: conftest's Model Exchange
run at 1e-8; share = ||p - p_ME|| / (5 cm + 3 % ||p_e,ME||) at the 15 probe
times of heli_cosim.agreement):
- `fmucontainer -container HeliClosedLoop.ssp:0.001` (fmu-manipulation-toolbox
  2.0): builds in ~2 s; the container initialises the plant first (the SSD's
  element order) and steps both FMUs at 1 ms inside, both from the previous
  step's outputs (its "PARALLEL mode"); fmpy flies it 60 s in ~0.5 s; worst
  share 0.40 at 15 s (2.9 cm); heli-cosim at 1 ms, inputs held: 0.29.
- controller first, its 18 measurement inputs zero through Initialization
  Mode: one warning ("the measured R is not a rotation ... before the first
  step"), finite outputs; then the plant; the loop after that is the runner's.
  Against the runner's normal order (conftest's cs_60s: the same loop, with
  the exchange in Initialization Mode): max ||dp|| 5.3e-11 m over 0-60 s,
  every column within 7.3e-11 (T_m): round-off; what the controller saw
  before it left Initialization Mode leaves no trace in the flight.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu

from heli_cosim.agreement import agreement
from heli_cosim.coupling import Coupling, CouplingPlan
from heli_cosim.fmi import Interface
from heli_cosim.instances import Instance
from heli_cosim.recorder import Recorder
from heli_cosim.setup import prepare

CONTAINER_POSITION = ("heliplant.p_x", "heliplant.p_y", "heliplant.p_z")


@pytest.fixture(scope="module")
def container_fmu(ssp_file, tmp_path_factory) -> Path:
    """fmu-manipulation-toolbox's container of the shipped SSP at 1 ms, built by its CLI."""
    where = tmp_path_factory.mktemp("container")
    ssp = where / "HeliClosedLoop.ssp"
    ssp.write_bytes(Path(ssp_file).read_bytes())
    done = subprocess.run(
        [sys.executable, "-m", "fmu_manipulation_toolbox.cli.fmucontainer", "-container", f"{ssp.name}:0.001"],
        cwd=where, capture_output=True, text=True,
    )
    fmu = where / "HeliClosedLoop.fmu"
    assert done.returncode == 0 and fmu.is_file(), done.stdout + done.stderr
    return fmu


def test_the_fmu_container_of_the_ssp_flies_the_model_exchange_path(container_fmu, me_60s_run):
    result = simulate_fmu(
        str(container_fmu), stop_time=60.0, step_size=0.001, output_interval=0.01, output=list(CONTAINER_POSITION)
    )
    names = ["t" if n == "time" else n for n in result.dtype.names]
    data = np.column_stack([result[n] for n in result.dtype.names])
    assert data[-1, 0] == pytest.approx(60.0) and np.all(np.isfinite(data))
    ref_names, ref_data, _, _ = me_60s_run
    a = agreement(names, data, ref_names, ref_data, CONTAINER_POSITION, ref_position=("p_x", "p_y", "p_z"))
    assert a.share.max() <= 1.0, a.worst  # measured 0.40 at 15 s


def fly_controller_first(setup, stop: float, step: float, every: int) -> tuple[list[str], np.ndarray, list[str]]:
    """A master that initialises the controller alone, with its measurement
    inputs at zero (a plant not yet propagated), reads its outputs there,
    leaves Initialization Mode, and only then initialises the plant; then the
    runner's loop (exchange at t_k, doStep both). Returns the recorded table
    and the controller's messages that were not OK."""
    controller = Instance(setup.controller, Interface.CO_SIMULATION, echo_log=False)
    plant = None
    try:
        c = controller.instance
        c.setup_experiment(None, 0.0, stop)
        c.enter_initialization_mode()
        measured = [b.valueReference for _, b in setup.connections.to_controller]
        c.set_values("Real", measured, [0.0] * len(measured))
        outputs = c.fmu.getReal([v.valueReference for v in setup.controller.real_outputs])
        assert np.all(np.isfinite(outputs)), outputs
        c.exit_initialization_mode()
        said = list(controller.log.problems)

        plant = Instance(setup.plant, Interface.CO_SIMULATION, echo_log=False)
        p = plant.instance
        p.setup_experiment(None, 0.0, stop)
        p.enter_initialization_mode()
        p.exit_initialization_mode()

        coupling = Coupling(CouplingPlan.of(setup), (c, p))
        n = int(round(stop / step))
        rec = Recorder(setup.names, n // every + 1)
        for k in range(n + 1):
            t = k * step
            yc, yp = coupling.exchange()
            if k % every == 0:
                rec.record(t, yc, yp)
            if k < n:
                c.do_step(t, step)
                p.do_step(t, step)
        names, data = rec.result()
        return names, data, said
    finally:
        if plant is not None:
            plant.close(terminate=True)
        controller.close(terminate=True)


def test_a_controller_initialised_before_the_plant_flies_on(controller_fmu, plant_fmu, cs_60s):
    setup = prepare(controller_fmu, plant_fmu)
    names, data, said = fly_controller_first(setup, 60.0, 0.001, 10)
    assert len(said) == 1 and "the measured R is not a rotation" in said[0] and "before the first step" in said[0]
    got = {n: data[:, i] for i, n in enumerate(names)}
    assert got["t"][-1] == pytest.approx(60.0) and np.all(np.isfinite(data))
    assert list(got) == list(cs_60s)
    p = np.column_stack([got[f"p_{a}"] for a in "xyz"])
    p_normal = np.column_stack([cs_60s[f"p_{a}"] for a in "xyz"])
    assert np.linalg.norm(p - p_normal, axis=1).max() <= 1e-8  # measured 5.3e-11 m
    worst = {n: float(np.abs(got[n] - cs_60s[n]).max()) for n in got}
    assert max(worst.values()) <= 1e-8, worst  # measured 7.3e-11 (T_m)

