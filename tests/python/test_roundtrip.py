"""fmpy low-level FMU2Slave: get/set round trips, start values, FMU state, instances, bad input.

Measured (dist/ at the time of writing): every round trip is exact; every XML
start equals the value read right after instantiation; rollback and
(de)serialisation into fresh instances reproduce the 1 s -> 2 s closed-loop
continuation bit for bit; two plant instances do not interact; NaN on T_m is
refused with fmi2Error and the instance keeps stepping.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

import heli_cosim
from heli_cosim.connections import Side
from heli_cosim.cosim import initialize
from heli_cosim.fmpy_instance import Fmi2Instance

H = 1e-3
N_SAVE = 1000  # t = 1 s
N_END = 2000  # t = 2 s


def _side(u, role):
    return Side(role=role, md=u.md, path=u.path)


@pytest.fixture(params=["plant", "controller"])
def unpacked(request, plant, controller):
    return {"plant": plant, "controller": controller}[request.param]


def _settable(u):
    return [v for v in u.md.modelVariables if v.causality in ("parameter", "input") and v.variability != "constant"]


def _new_value(v, i):
    """A distinct valid, not exactly representable-in-decimal value near the start
    (positive: m, J, solver_step must stay > 0; mass_drop_fraction in [0, 1))."""
    start = float(v.start) if v.start is not None else 0.0
    return abs(start) * 1.0625 + (i + 1) / 4096 + 1e-3 / 3


def test_get_is_refused_in_instantiated_state(unpacked):
    """FMI 2.0 (table in 4.2.4 / 3.2.3): fmi2GetReal is not allowed in Instantiated;
    the FMU enforces that, so "read back" below happens in Initialization Mode."""
    fmu = unpacked.make("cs", "getreal_too_early")
    try:
        with pytest.raises(FMICallException):
            fmu.getReal([unpacked.md.modelVariables[0].valueReference])
    finally:
        unpacked.release(fmu)


def _enter_init(fmu):
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()


def test_set_get_roundtrip_before_initialization(unpacked):
    """Set every parameter/input in Instantiated (setReal/setInteger), read it back in
    Initialization Mode (before exitInitializationMode): exact."""
    fmu = unpacked.make("cs", "roundtrip")
    try:
        variables = _settable(unpacked)
        assert variables
        expected = {}
        for i, v in enumerate(variables):
            if v.type == "Real":
                x = _new_value(v, i)
                fmu.setReal([v.valueReference], [x])
                expected[v.name] = x
            elif v.type == "Integer":
                x = 2 if v.start != "2" else 1
                fmu.setInteger([v.valueReference], [x])
                expected[v.name] = x
            else:  # pragma: no cover - no such variables today
                pytest.fail(f"untested type {v.type} of {v.name}")
        _enter_init(fmu)
        for v in variables:
            got = (fmu.getReal if v.type == "Real" else fmu.getInteger)([v.valueReference])[0]
            assert got == expected[v.name], v.name
        # setting again in Initialization Mode round-trips too (also the Integer `reference`)
        for i, v in enumerate(variables):
            if v.type == "Real":
                x = _new_value(v, i) + 1e-4 / 7
                fmu.setReal([v.valueReference], [x])
                assert fmu.getReal([v.valueReference])[0] == x, v.name
                expected[v.name] = x
            else:
                for k in (0, 1, 2):
                    fmu.setInteger([v.valueReference], [k])
                    assert fmu.getInteger([v.valueReference])[0] == k, v.name
                expected[v.name] = 2
        # nothing set later overwrote anything set earlier
        reals = [v for v in variables if v.type == "Real"]
        got = fmu.getReal([v.valueReference for v in reals])
        assert list(got) == [expected[v.name] for v in reals]
    finally:
        unpacked.release(fmu)


def test_xml_starts_equal_initial_values(unpacked):
    """Nothing set: right after instantiation (+ setupExperiment, enterInitializationMode,
    the earliest state in which get is allowed) every variable with a start reads it."""
    fmu = unpacked.make("cs", "starts")
    try:
        _enter_init(fmu)
        with_start = [v for v in unpacked.md.modelVariables if v.start is not None]
        assert len(with_start) >= len(_settable(unpacked))
        bad = []
        for v in with_start:
            if v.type == "Real":
                got, want = fmu.getReal([v.valueReference])[0], float(v.start)
            elif v.type in ("Integer", "Enumeration"):
                got, want = fmu.getInteger([v.valueReference])[0], int(v.start)
            elif v.type == "Boolean":
                got, want = bool(fmu.getBoolean([v.valueReference])[0]), v.start in ("true", "1")
            else:
                continue
            if got != want:
                bad.append(f"{v.name}: XML {v.start!r}, FMU {got!r}")
        assert not bad, "\n".join(bad)
    finally:
        unpacked.release(fmu)


# ---------------------------------------------------------------------------
# closed loop, same ordering as the runner (heli_cosim.cosim.cosim_instances)


@pytest.fixture(scope="module")
def setup(controller, plant):
    return heli_cosim.prepare(_side(controller, "controller"), _side(plant, "plant"))


def _run(coupling, ctrl, plant, k0, k1, record=True):
    rows = []
    for k in range(k0, k1):
        t = k * H
        yc, yp = coupling.exchange()
        if record:
            rows.append(np.concatenate([yc, yp]))
        dt = (k + 1) * H - t
        ctrl.doStep(t, dt)
        plant.doStep(t, dt)
    yc, yp = coupling.exchange()
    rows.append(np.concatenate([yc, yp]))
    return np.array(rows)


def _pair(controller, plant, setup, name):
    c = controller.make("cs", f"controller_{name}")
    p = plant.make("cs", f"plant_{name}")
    return c, p


def _coupling(c, p, setup):
    from heli_cosim.coupling import Coupling, CouplingPlan

    instances = Fmi2Instance(c, "controller"), Fmi2Instance(p, "plant")
    return Coupling(CouplingPlan.of(setup), instances)


def _bits(a):
    return np.ascontiguousarray(a).view(np.uint64)


@pytest.fixture(scope="module")
def saved_loop(controller, plant, setup):
    c, p = _pair(controller, plant, setup, "saved")
    coupling = initialize(Fmi2Instance(c, "controller"), Fmi2Instance(p, "plant"), setup, 0.0, 60.0)
    _run(coupling, c, p, 0, N_SAVE, record=False)
    sc, sp = c.getFMUstate(), p.getFMUstate()
    ser_c, ser_p = c.serializeFMUstate(sc), p.serializeFMUstate(sp)
    first = _run(coupling, c, p, N_SAVE, N_END)
    yield dict(c=c, p=p, coupling=coupling, sc=sc, sp=sp, ser_c=ser_c, ser_p=ser_p, first=first)
    c.freeFMUstate(sc)
    p.freeFMUstate(sp)
    for u, f in ((controller, c), (plant, p)):
        f.terminate()
        u.release(f)


def test_rollback_is_bit_identical(saved_loop):
    s = saved_loop
    assert np.all(np.isfinite(s["first"]))
    s["c"].setFMUstate(s["sc"])
    s["p"].setFMUstate(s["sp"])
    again = _run(s["coupling"], s["c"], s["p"], N_SAVE, N_END)
    assert again.shape == s["first"].shape == (N_END - N_SAVE + 1, s["first"].shape[1])
    assert np.array_equal(_bits(again), _bits(s["first"]))
    # the trajectory really moves between 1 s and 2 s (a non-trivial comparison)
    assert np.abs(again[-1] - again[0]).max() > 0.1


def test_serialized_state_into_fresh_instances(saved_loop, controller, plant, setup):
    s = saved_loop
    assert isinstance(s["ser_c"], (bytes, bytearray)) and len(s["ser_c"]) > 0
    c, p = _pair(controller, plant, setup, "fresh")
    try:
        # fresh instances: instantiated, nothing else; the state carries everything
        sc = c.deSerializeFMUstate(s["ser_c"])
        sp = p.deSerializeFMUstate(s["ser_p"])
        c.setFMUstate(sc)
        p.setFMUstate(sp)
        c.freeFMUstate(sc)
        p.freeFMUstate(sp)
        again = _run(_coupling(c, p, setup), c, p, N_SAVE, N_END)
        assert np.array_equal(_bits(again), _bits(s["first"]))
    finally:
        for u, f in ((controller, c), (plant, p)):
            u.release(f)


# ---------------------------------------------------------------------------


def _plant_open_loop(fmus, n=200):
    """Step every plant in `fmus` in lock-step with default inputs; p of each at every step."""
    out: list[list[Any]] = [[] for _ in fmus]
    for k in range(n):
        for i, f in enumerate(fmus):
            f.doStep(k * H, H)
            out[i].append(f.getReal(f._p_vr))
    return [np.array(o) for o in out]


def _plant_instance(plant, name, p0_x):
    f = plant.make("cs", name)
    f._p_vr = [plant.vr["p_x"], plant.vr["p_y"], plant.vr["p_z"]]
    f.setupExperiment(startTime=0.0)
    f.setReal([plant.vr["p0_x"]], [p0_x])
    f.enterInitializationMode()
    f.exitInitializationMode()
    return f


def test_two_plant_instances_are_independent(plant):
    a_solo = _plant_instance(plant, "solo_a", 5.0)
    (ra_solo,) = _plant_open_loop([a_solo])
    plant.release(a_solo)
    b_solo = _plant_instance(plant, "solo_b", -3.0)
    (rb_solo,) = _plant_open_loop([b_solo])
    plant.release(b_solo)

    a = _plant_instance(plant, "a", 5.0)
    b = _plant_instance(plant, "b", -3.0)
    try:
        ra, rb = _plant_open_loop([a, b])
        assert ra[0, 0] == pytest.approx(5.0, abs=0.01) and rb[0, 0] == pytest.approx(-3.0, abs=0.01)
        assert np.array_equal(_bits(ra), _bits(ra_solo))
        assert np.array_equal(_bits(rb), _bits(rb_solo))
        assert np.array_equal(_bits(rb[:, 1:]), _bits(ra[:, 1:]))  # same dynamics, shifted in x only
        assert np.array_equal(ra[:, 0] - rb[:, 0] > 7.9, np.ones(len(ra), bool))
    finally:
        plant.release(a)
        plant.release(b)


def test_nan_input_is_refused_and_instance_continues(plant):
    f = _plant_instance(plant, "nan", 5.0)
    vr = plant.vr["T_m"]
    try:
        f.doStep(0.0, H)
        before = f.getReal([vr])[0]
        with pytest.raises(FMICallException) as e:
            f.setReal([vr], [math.nan])
        assert e.value.status == 3  # fmi2Error
        with pytest.raises(FMICallException):
            f.setReal([vr], [math.inf])
        assert f.getReal([vr])[0] == before  # the bad value was not taken
        for k in range(1, 50):
            f.doStep(k * H, H)
        p = f.getReal(f._p_vr)
        assert all(math.isfinite(x) for x in p)
        assert abs(p[0] - 5.0) < 0.1
    finally:
        plant.release(f)
