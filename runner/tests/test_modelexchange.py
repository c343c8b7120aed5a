from typing import Any

import numpy as np
import pytest

from heli_cosim.cosim import Master
from heli_cosim.errors import ParameterError, RunnerError
from heli_cosim.modelexchange import me_instances, output_grid
from heli_cosim.setup import prepare

from fakes import FakeME, MEController, MEPlant, as_instance, me_closed_form


def _run(me_sides, stop=40.0, output_interval=0.5, method="RK45", rtol=1e-10, atol=1e-12, master=Master.FMPY, **kw):
    c, p = me_sides
    setup = prepare(c, p, ["controller.k_p=0.5"])
    log: list[tuple] = []
    ctrl, plant = MEController("controller", c, log), MEPlant("plant", p, log)
    stats: dict[str, Any] = {}
    names, data = me_instances(as_instance(ctrl), as_instance(plant), setup, 0.0, stop, output_interval, rtol, atol,
                               method, stats=stats, master=master, **kw)
    return ctrl, plant, log, names, data, stats


def test_output_grid():
    g = output_grid(0.0, 60.0, 0.01)
    assert len(g) == 6001 and g[0] == 0.0 and g[-1] == 60.0
    g = output_grid(0.0, 1.05, 0.1)
    assert g[-1] == 1.05 and len(g) == 12


@pytest.mark.parametrize("method", ["RK45", "DOP853", "LSODA"])
def test_closed_form_through_both_events(me_sides, method, master):
    ctrl, plant, log, names, data, stats = _run(me_sides, method=method, master=master)
    t = data[:, 0]
    np.testing.assert_allclose(t, np.arange(81) * 0.5, atol=1e-12)
    x_ref, z_ref = me_closed_form(t)
    np.testing.assert_allclose(data[:, names.index("p_x")], x_ref, rtol=0, atol=2e-6)
    np.testing.assert_allclose(data[:, names.index("zeta_hat_x")], z_ref, rtol=1e-7, atol=1e-5)
    # events handled exactly at 10 (controller) and 30 (plant), once each
    assert stats["events"] == [10.0, 30.0]
    assert [e[2] for e in log if e[1] == "event"] == [10.0, 30.0]


def test_sample_at_event_is_post_event(me_sides):
    ctrl, plant, log, names, data, _ = _run(me_sides)
    t = data[:, 0]
    i10 = int(np.argmin(abs(t - 10.0)))
    assert data[i10, names.index("p_c_x")] == 2.0  # new reference in force at t = 10
    px = data[i10, names.index("p_x")]
    assert data[i10, names.index("T_m")] == pytest.approx(-0.5 * (px - 2.0))
    i30 = int(np.argmin(abs(t - 30.0)))
    x_ref, _ = me_closed_form(np.array([30.0]))
    assert data[i30, names.index("p_x")] == pytest.approx(x_ref[0], abs=2e-6)  # after the +1 jump


def test_no_step_across_events_with_large_max_step(me_sides):
    # the fakes assert on setTime beyond an unhandled event; a huge max_step must not matter
    _run(me_sides, rtol=1e-6, atol=1e-8, max_step=100.0)


def test_mode_sequence(me_sides):
    ctrl, plant, log, *_ = _run(me_sides, stop=12.0)
    seq = [(e[0], e[1]) for e in log if e[1] in (
        "exitInitializationMode", "enterEventMode", "enterContinuousTimeMode", "terminate")]
    assert seq == [
        ("controller", "exitInitializationMode"),
        ("plant", "exitInitializationMode"),
        ("controller", "enterContinuousTimeMode"),
        ("plant", "enterContinuousTimeMode"),
        ("controller", "enterEventMode"),
        ("plant", "enterEventMode"),
        ("controller", "enterContinuousTimeMode"),
        ("plant", "enterContinuousTimeMode"),
    ]
    assert any(e[1] == "completedIntegratorStep" for e in log)


def test_rhs_propagates_before_derivatives(me_sides):
    ctrl, plant, log, *_ = _run(me_sides, stop=1.0)
    # within every RHS evaluation: states set, plant out -> ctrl in -> ctrl out -> plant in, derivatives
    i = max(i for i, e in enumerate(log) if e[1] == "getDerivatives" and e[0] == "plant")
    window = [(e[0], e[1]) for e in log[i - 7 : i + 1]]
    assert window == [
        ("controller", "setContinuousStates"),
        ("plant", "setContinuousStates"),
        ("plant", "getReal"),
        ("controller", "setReal"),
        ("controller", "getReal"),
        ("plant", "setReal"),
        ("controller", "getDerivatives"),
        ("plant", "getDerivatives"),
    ]


def test_unknown_method(me_sides):
    with pytest.raises(RunnerError, match="method"):
        _run(me_sides, method="Euler")


def test_fake_detects_a_solver_that_ignores_events(me_sides, monkeypatch):
    # sanity check of the test double: hide the controller's nextEventTime -> the
    # solver runs past t = 10 with the event unhandled and the fake objects
    def hidden(self):
        info = FakeME.newDiscreteStates(self)
        return info[:4] + (False, 0.0)

    monkeypatch.setattr(MEController, "newDiscreteStates", hidden)
    with pytest.raises(RunnerError, match="beyond unhandled event"):
        _run(me_sides, stop=20.0)


class RefusesEveryReal(MEPlant):
    """Refuses setReal before initialisation as an FMU does with fmi2Error (fmpy raises)."""

    def setReal(self, vrs, vals):
        if self.mode == "instantiated":
            raise RuntimeError("fmi2SetReal failed with status 3 (error).")
        super().setReal(vrs, vals)


def test_a_value_the_fmu_refuses_is_the_same_parameter_error_as_in_co_simulation(me_sides):
    c, p = me_sides
    setup = prepare(c, p, ["plant.p0_x=2"])
    log: list[tuple] = []
    ctrl, plant = as_instance(MEController("controller", c, log)), as_instance(RefusesEveryReal("plant", p, log))
    with pytest.raises(ParameterError) as e:
        me_instances(ctrl, plant, setup, 0.0, 1.0, 0.5, 1e-6, 1e-8)
    # not re-wrapped as a plain RunnerError (exit 1 instead of 2), nor prefixed twice
    assert str(e.value) == "the plant FMU refused p0_x (Real): fmi2SetReal failed with status 3 (error)."


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_directional_derivatives_reach_the_fmu_in_either_version(me_sides, me_sides3, version):
    _, p = me_sides if version == "2.0" else me_sides3
    log: list[tuple] = []
    plant = MEPlant("plant", p, log)
    instance = as_instance(plant)
    vr = {v.name: v.valueReference for v in p.md.modelVariables}
    unknowns, knowns = [vr["der(x0)"], vr["p_x"]], [vr["T_m"], vr["T_t"]]
    assert instance.get_directional_derivative(unknowns, knowns, [2.0, 5.0]) == [2.0, 0.0]
    plant.g = 0.5
    assert instance.get_directional_derivative(unknowns, knowns[:1], [3.0]) == [1.5, 0.0]
    assert log[0][1:] == ("getDirectionalDerivative", tuple(unknowns), tuple(knowns), (2.0, 5.0))


def test_both_masters_make_the_same_calls_and_results(me_sides, native):
    """The native right-hand side: the calls of the fmpy master's, in order, and its doubles."""
    *_, log_fmpy, names, fmpy, stats_fmpy = _run(me_sides, master=Master.FMPY)
    *_, log_native, names_native, native, stats_native = _run(me_sides, master=Master.NATIVE)
    assert log_native == log_fmpy and names_native == names
    np.testing.assert_array_equal(native, fmpy)
    assert stats_native == stats_fmpy
