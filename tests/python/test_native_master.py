"""The native master (heli_cosim_native, the default) against the fmpy master
(`--master fmpy`, the runner's Python over fmpy's calls, the reference), on
the built FMUs:

- every experiment the suites fly, through heli-cosim itself: FMI 2.0, 3.0
  and mixed pairs, HeliPlant and HeliPlantHiFi (its effects on), inputs held
  and input derivatives 1 (FMI 3.0: the intermediate update), 1, 5 and
  10 ms, the SSP's parameter sets, Model Exchange: closed_loop.csv equal
  byte for byte, summary.json and summary.md equal but for the wall time;
- the same FMI calls in the same order with the same arguments, every call
  of both FMUs traced through the C functions both masters call;
- an FMU's error in the loop: the same error, at the same step, with the
  FMU's own message logged and kept; a set refused inside FMI 3.0's
  intermediate update: the same error after the step.

(Input derivatives of order 2, which no plant here declares, are compared on
the test doubles in runner/tests, with the extrapolation itself.)"""

from __future__ import annotations

import ctypes
import json
import logging
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from heli_cosim.cli.cosim import main as heli_cosim
from heli_cosim.cosim import (
    CsExperiment,
    Master,
    cosim_instances,
    cs_plan,
    intermediate_inputs,
)
from heli_cosim.errors import RunnerError
from heli_cosim.fmi import Interface
from heli_cosim.instances import Instance
from heli_cosim.native import functions as native_functions
from heli_cosim.setup import prepare

HIFI_ON = ["--set", "plant.turb_sigma=1", "--set", "plant.turb_seed=7", "--set", "plant.noise_p=0.01",
           "--set", "plant.noise_seed=3", "--set", "plant.mass_drop_fraction=0"]


@pytest.fixture(scope="module", autouse=True)
def native_built():
    try:
        import heli_cosim_native  # noqa: F401
    except ImportError as e:
        pytest.fail(f"heli_cosim_native is missing ({e}): run scripts/setup.sh", pytrace=False)


def _experiments(repo: Path) -> dict[str, list[str]]:
    d2, d3 = repo / "dist", repo / "dist" / "fmi3"

    def pair(c: Path, p: Path, plant: str = "HeliPlant") -> list[str]:
        return ["--controller", str(c / "HeliController.fmu"), "--plant", str(p / f"{plant}.fmu")]

    ssp = str(repo / "dist" / "HeliClosedLoop.ssp")
    return {
        "fmi2 1 ms held": pair(d2, d2) + ["--input-derivatives", "0"],
        "fmi2 1 ms derivatives": pair(d2, d2),
        "fmi2 5 ms derivatives": pair(d2, d2) + ["--step", "0.005"],
        "fmi2 10 ms derivatives": pair(d2, d2) + ["--step", "0.01"],
        "fmi2 10 ms held": pair(d2, d2) + ["--step", "0.01", "--input-derivatives", "0"],
        "fmi2 hifi 1 ms derivatives": pair(d2, d2, "HeliPlantHiFi") + ["--stop-time", "20"] + HIFI_ON,
        "fmi3 1 ms held": pair(d3, d3) + ["--input-derivatives", "0"],
        "fmi3 1 ms intermediate": pair(d3, d3) + ["--stop-time", "10"],
        "fmi3 5 ms intermediate": pair(d3, d3) + ["--step", "0.005"],
        "fmi3 10 ms intermediate": pair(d3, d3) + ["--step", "0.01"],
        "fmi3 hifi 10 ms intermediate": pair(d3, d3, "HeliPlantHiFi") + ["--step", "0.01", "--stop-time", "20"]
        + HIFI_ON,
        "fmi3 controller fmi2 plant 10 ms intermediate": pair(d3, d2) + ["--step", "0.01"],
        "fmi2 controller fmi3 plant 5 ms derivatives": pair(d2, d3) + ["--step", "0.005"],
        "fmi2 10 ms controller inputs only": pair(d2, d2) + ["--step", "0.01", "--plant-input-derivatives", "0"],
        "fmi2 10 ms plant inputs only": pair(d2, d2)
        + ["--step", "0.01", "--input-derivatives", "0", "--plant-input-derivatives", "1"],
        "fmi3 10 ms plant inputs only": pair(d3, d3)
        + ["--step", "0.01", "--input-derivatives", "0", "--plant-input-derivatives", "1"],
        "ssp paper": ["--ssp", ssp, "--parameter-set", "paper"],
        "ssp mass_drop": ["--ssp", ssp, "--parameter-set", "mass_drop"],
        "model exchange fmi2": pair(d2, d2) + ["--interface", "model-exchange", "--stop-time", "12"],
        "model exchange fmi3 hifi": pair(d3, d3, "HeliPlantHiFi") + ["--interface", "model-exchange",
                                                                    "--stop-time", "3"] + HIFI_ON[:6],
    }


EXPERIMENTS = list(_experiments(Path(".")))


def _without_wall_time(out: Path) -> tuple[dict[str, Any], str]:
    summary = json.loads((out / "summary.json").read_text())
    assert summary.pop("wall_time_s") > 0
    md = re.sub(r"wall time [^ ]+ s", "wall time (timing) s", (out / "summary.md").read_text())
    return summary, md


@pytest.mark.parametrize("name", EXPERIMENTS)
def test_heli_cosim_writes_the_same_bytes_with_either_master(repo_root, tmp_path, name):
    argv = _experiments(repo_root)[name] + ["--quiet", "--no-plots"]
    outs = {}
    for master in Master:
        out = tmp_path / master.value
        assert heli_cosim(argv + ["--master", master.value, "--out", str(out)]) == 0
        outs[master] = out
    native, fmpy = outs[Master.NATIVE], outs[Master.FMPY]
    assert (native / "closed_loop.csv").read_bytes() == (fmpy / "closed_loop.csv").read_bytes()
    assert _without_wall_time(native) == _without_wall_time(fmpy)
    rows = (native / "closed_loop.csv").read_text().count("\n")
    assert rows > 300  # a run, not an empty table


# ---------------------------------------------------------------- the calls


def _describe(name: str, args: tuple[Any, ...]) -> tuple[Any, ...]:
    """A C call's arguments as values (the component left out)."""
    if name.endswith("DoStep"):
        return (args[1], args[2])
    if name.endswith("DirectionalDerivative"):
        # FMI 2.0 (c, unknowns, nu, knowns, nk, seed, out), FMI 3.0 with the seed's and the result's sizes
        nu, nk = args[2], args[4]
        return (tuple(args[1][:nu]), tuple(args[3][:nk]), tuple(args[5][:nk]))
    if not name.endswith(("Real", "Float64", "Derivatives")):
        return args[1:]
    n = args[2]
    vrs = tuple(args[1][:n])
    if "Derivatives" in name:
        orders = tuple(args[3][:n])
        return (vrs, orders, tuple(args[4][:n])) if "Set" in name else (vrs, orders)
    return (vrs, tuple(args[3][:n])) if "Set" in name else (vrs,)


class Traced:
    """Every C function the loops call on `instances` replaced by a ctypes
    callback that logs the call (name, arguments) and calls the FMU's: both
    masters call through fmpy's `_functions`, so both are traced. `fail`:
    (role, function, step) -> what the call does instead (None: the FMU's)."""

    def __init__(self, instances, fail=None):
        self.calls: list[tuple[Any, ...]] = []
        self._keep = []
        for instance in instances:
            functions = instance.fmu._functions
            for name in native_functions(instance):
                if name not in functions:
                    continue
                real = functions[name]
                thunk = ctypes.CFUNCTYPE(real.restype, *real.argtypes)(self._call(instance.role, name, real, fail))
                thunk.argnames = real.argnames  # type: ignore[attr-defined]  # fmpy's call logger reads them
                functions[name] = thunk
                self._keep.append(thunk)

    def _call(self, role, name, real, fail):
        def call(*args):
            self.calls.append((role, name, _describe(name, args)))
            if fail is not None:
                status = fail(role, name, args, real)
                if status is not None:
                    return status
            return real(*args)

        return call


def _fly(setup, experiment, instrument=None):
    """One heli-cosim run on a fresh pair, `instrument(instances)` called before the loop."""
    plan = cs_plan(setup, experiment)
    intermediate = intermediate_inputs(plan, experiment.master)
    pair = [Instance(setup.controller, Interface.CO_SIMULATION, intermediate=intermediate[0]),
            Instance(setup.plant, Interface.CO_SIMULATION, intermediate=intermediate[1])]
    try:
        instances = [i.instance for i in pair]
        tool = instrument(instances) if instrument is not None else None
        try:
            names, data = cosim_instances(
                instances[0], instances[1], setup, experiment, intermediate=intermediate, plan=plan
            )
            return tool, (names, data), None, [list(i.log.problems) for i in pair]
        except RunnerError as e:
            return tool, None, e, [list(i.log.problems) for i in pair]
    finally:
        for i in reversed(pair):
            i.close(terminate=True)


@pytest.mark.parametrize(
    "versions, step, order",
    [("2.0", 0.001, 1), ("2.0", 0.001, 0), ("3.0", 0.01, 1), ("3.0+2.0", 0.01, 1), ("2.0+3.0", 0.001, 1)],
    ids=["fmi2 derivatives", "fmi2 held", "fmi3 intermediate", "fmi3 controller fmi2 plant",
         "fmi2 controller fmi3 plant"],
)
def test_both_masters_make_the_same_calls(fmi2_fmus, fmi3_fmus, versions, step, order):
    c, p = (versions.split("+") * 2)[:2]
    by = {"2.0": fmi2_fmus, "3.0": fmi3_fmus}
    setup = prepare(by[c]["HeliController"], by[p]["HeliPlant"])
    traces, results = {}, {}
    for master in Master:
        experiment = CsExperiment(0.0, 30 * step, step, 10 * step, order, master)
        tool, results[master], error, _ = _fly(setup, experiment, Traced)
        assert error is None
        traces[master] = tool.calls
    assert traces[Master.NATIVE] == traces[Master.FMPY]
    names = [call[1] for call in traces[Master.FMPY]]
    assert names.count("fmi2DoStep") + names.count("fmi3DoStep") == 60
    if versions.startswith("3.0") and order:
        # the callback's sets inside the controller's steps: 2 a 1 ms substep
        assert names.count("fmi3SetFloat64") > 30 * 2 * round(step / 0.001)
    np.testing.assert_array_equal(results[Master.NATIVE][1], results[Master.FMPY][1])


# ---------------------------------------------------------------- errors


def _nan(n: int) -> Any:
    return (ctypes.c_double * n)(*([float("nan")] * n))


class NanCommand:
    """The plant's setReal of the controller's command made NaN from `t_fail`
    on: the FMU refuses it, says why through its logger and returns Error."""

    def __init__(self, t_fail: float):
        self.t_fail, self.t = t_fail, 0.0

    def __call__(self, role, name, args, real):
        if role == "plant" and name in ("fmi2SetReal", "fmi3SetFloat64") and args[2] == 4:
            if self.t >= self.t_fail - 1e-12:
                return real(args[0], args[1], args[2], _nan(args[2]), *args[4:])
        if name.endswith("DoStep"):
            self.t = args[1] + args[2]  # the next communication point
        return None


class NanInsideTheStep:
    """The controller's inputs set NaN inside its steps from `t_fail` on (not
    the exchange's at the communication point): the FMU refuses the set."""

    def __init__(self, t_fail: float):
        self.t_fail, self.t, self.stepping = t_fail, 0.0, False

    def __call__(self, role, name, args, real):
        if role == "controller" and name == "fmi3SetFloat64" and self.stepping and self.t >= self.t_fail - 1e-12:
            return real(args[0], args[1], args[2], _nan(args[2]), args[4])
        if role == "controller" and name == "fmi3DoStep":
            self.t, self.stepping = args[1], True
            try:
                return real(*args)
            finally:
                self.stepping = False
        return None


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_an_fmu_error_in_the_loop_is_the_same_error_at_the_same_step(fmi2_fmus, fmi3_fmus, version, caplog):
    fmus = fmi2_fmus if version == "2.0" else fmi3_fmus
    setup = prepare(fmus["HeliController"], fmus["HeliPlant"])
    got = {}
    for master in Master:
        caplog.clear()
        with caplog.at_level(logging.INFO, logger="heli_cosim.fmu_log"):
            # the plant's commands held: the NaN reaches it at the exchange, not in a callback
            experiment = CsExperiment(0.0, 1.0, 0.001, 0.01, 1, master, plant_input_derivatives=0)
            _, result, error, problems = _fly(setup, experiment, lambda i: Traced(i, NanCommand(0.25)))
        assert result is None and error is not None
        logged = [r.getMessage() for r in caplog.records if r.name == "heli_cosim.fmu_log"]
        got[master] = (str(error), problems, logged)
    assert got[Master.NATIVE] == got[Master.FMPY]
    message, problems, logged = got[Master.NATIVE]
    setter = "fmi2SetReal" if version == "2.0" else "fmi3SetFloat64"
    assert message == f"co-simulation failed at t = 0.25 s: {setter} failed with status 3 (error)."
    assert problems[1] and any(problems[1][-1] in line for line in logged)  # the plant's reason, logged and kept


def test_a_set_refused_inside_the_intermediate_update_is_the_same_error(fmi3_fmus, caplog):
    setup = prepare(fmi3_fmus["HeliController"], fmi3_fmus["HeliPlant"])

    got = {}
    for master in Master:
        experiment = CsExperiment(0.0, 1.0, 0.01, 0.01, 1, master)
        _, result, error, problems = _fly(setup, experiment, lambda i: Traced(i, NanInsideTheStep(0.05)))
        assert result is None and error is not None
        got[master] = (str(error), problems)
    assert got[Master.NATIVE] == got[Master.FMPY]
    assert got[Master.NATIVE][0] == (
        "the intermediate-update callback failed: fmi3SetFloat64 failed with status 3 (error)."
    )
    assert got[Master.NATIVE][1][0]  # the controller said why
