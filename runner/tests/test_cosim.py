import numpy as np
import pytest

from heli_cosim.cosim import CsExperiment, CsLoop, Master, TimeGrid, cosim_instances
from heli_cosim.coupling import RealIO
from heli_cosim.errors import RunnerError
from heli_cosim.fmpy_instance import Fmi2Instance
from heli_cosim.setup import prepare

from fakes import FastIO, IntegratorPlant, PController, as_instance


def _run(sides, stop=1.0, step=0.1, output_interval=0.2, params=("controller.k_p=0.5",), master=Master.FMPY):
    c, p = sides
    setup = prepare(c, p, list(params))
    log: list[tuple] = []
    ctrl, plant = PController("controller", c, log), IntegratorPlant("plant", p, log)
    experiment = CsExperiment(0.0, stop, step, output_interval, master=master)
    names, data = cosim_instances(as_instance(ctrl), as_instance(plant), setup, experiment)
    return setup, ctrl, plant, log, names, data


def test_time_grid_not_accumulated():
    g = TimeGrid.make(0.0, 60.0, 0.001, 0.01)
    assert g.n_steps == 60000 and g.every == 10 and g.n_records == 6001
    assert g.t(59999) == 59999 * 0.001 and g.stop == 60000 * 0.001
    acc = 0.0
    for _ in range(60000):
        acc += 0.001
    assert acc != 60.0 and g.stop == 60.0  # the accumulated sum drifts; the grid does not


def test_time_grid_rejects_bad_input():
    for args in [(0, 1, 0, 0.1), (0, 1, -1, 0.1), (1, 1, 0.1, 0.1), (0, 1, 0.1, 0)]:
        with pytest.raises(RunnerError):
            TimeGrid.make(*args)
    with pytest.warns(UserWarning):
        TimeGrid.make(0, 1, 0.3, 0.3)


def test_closed_loop_matches_closed_form(sides, master):
    # p_{k+1} = p_k + h T_m,k ; T_m,k = -a (p_k - 1)  =>  p_k = 1 + 4 (1 - a h)^k
    setup, ctrl, plant, log, names, data = _run(sides, stop=2.0, step=0.1, output_interval=0.2, master=master)
    t = data[:, 0]
    np.testing.assert_array_equal(t, [0.0 + k * 0.1 for k in range(0, 21, 2)])
    k = np.arange(0, 21, 2)
    px = data[:, names.index("p_x")]
    np.testing.assert_allclose(px, 1 + 4 * (1 - 0.05) ** k, rtol=1e-12)
    tm = data[:, names.index("T_m")]
    np.testing.assert_allclose(tm, -0.5 * (px - 1), rtol=1e-12)  # controller output at the same t
    assert data[0, names.index("mass")] == 8.2
    assert np.all(np.isfinite(data))


def test_doStep_times_and_steps(sides, master):
    *_, log, names, data = _run(sides, stop=1.0, step=0.1, master=master)
    for role in ("controller", "plant"):
        steps = [e[2:] for e in log if e[0] == role and e[1] == "doStep"]
        assert len(steps) == 10
        assert [s[0] for s in steps] == [k * 0.1 for k in range(10)]
        # each step lands exactly on the next grid point
        assert [s[0] + s[1] for s in steps] == [(k + 1) * 0.1 for k in range(10)]


def test_call_order_per_step(sides, master):
    setup, ctrl, plant, log, names, data = _run(sides, stop=0.3, step=0.1, master=master)
    after_init = [i for i, e in enumerate(log) if e[1] == "exitInitializationMode"][-1] + 1
    seq = [(e[0], e[1]) for e in log[after_init:] if e[1] in ("getReal", "setReal", "doStep")]
    one = [
        ("plant", "getReal"),
        ("controller", "setReal"),
        ("controller", "getReal"),
        ("plant", "setReal"),
        ("controller", "doStep"),
        ("plant", "doStep"),
    ]
    final = one[:4]
    assert seq == one * 3 + final


def test_vectorised_io_one_call_per_direction(sides, master):
    # recorded every second step: steps 0, 2 and the end read every output,
    # step 1 only the connected ones
    setup, ctrl, plant, log, names, data = _run(sides, stop=0.3, step=0.1, output_interval=0.2, master=master)
    c, p = sides
    after_init = [i for i, e in enumerate(log) if e[1] == "exitInitializationMode"][-1] + 1
    gets = [e for e in log[after_init:] if e[0] == "plant" and e[1] == "getReal"]
    connected = [a.valueReference for a, _ in setup.connections.to_controller]
    every_output = [v.valueReference for v in p.real_outputs]
    assert [list(e[2]) for e in gets] == [every_output, connected, every_output, every_output]
    ctrl_gets = [e for e in log[after_init:] if e[0] == "controller" and e[1] == "getReal"]
    assert [len(e[2]) for e in ctrl_gets] == [len(c.real_outputs), len(setup.connections.to_plant)] + [
        len(c.real_outputs)
    ] * 2
    sets = [e for e in log[after_init:] if e[0] == "controller" and e[1] == "setReal"]
    assert [len(e[2]) for e in sets] == [18] * 4


def test_reading_only_connected_outputs_between_records_changes_no_result(sides, master):
    *_, names, every_step = _run(sides, stop=2.0, step=0.1, output_interval=0.1, master=master)
    *_, names_2, every_2nd = _run(sides, stop=2.0, step=0.1, output_interval=0.2, master=master)
    assert names == names_2
    np.testing.assert_array_equal(every_2nd, every_step[::2])


def test_initialization_sequence(sides, master):
    params = ("controller.k_p=0.5", "plant.m=7", "reference=2")
    setup, ctrl, plant, log, names, data = _run(sides, stop=0.2, step=0.1, params=params, master=master)
    ev = [(e[0], e[1]) for e in log if e[1] in (
        "setupExperiment", "setReal", "setInteger", "enterInitializationMode", "exitInitializationMode", "doStep")]
    i_enter_c = ev.index(("controller", "enterInitializationMode"))
    i_setint = ev.index(("controller", "setInteger"))
    assert ev.index(("controller", "setupExperiment")) < i_setint < i_enter_c
    # parameters applied before initialization
    assert ctrl.params_at_init[ctrl.vr["k_p"]] == 0.5
    assert ctrl.params_at_init[ctrl.vr["reference"]] == 2
    assert plant.params_at_init[plant.vr["m"]] == 7.0
    # the controller saw the plant's initial position during initialization
    assert ctrl.p_x_at_init == 5.0
    assert ev.index(("controller", "exitInitializationMode")) < ev.index(("controller", "doStep"))


def test_real_io_fast_path():
    f = FastIO(6)
    instance = Fmi2Instance(f, "plant")
    io = RealIO(instance, [4, 1])
    np.testing.assert_array_equal(io.get(), [6.0, 1.5])
    io.set([10.0, 20.0])
    assert f.store[4] == 10.0 and f.store[1] == 20.0 and f.calls == 2
    empty = RealIO(instance, [])
    empty.set([])
    assert len(empty.get()) == 0 and f.calls == 2


def test_the_loop_in_pieces_equals_the_loop_in_one(sides, master):
    *_, names, whole = _run(sides, stop=2.0, step=0.1, output_interval=0.2, master=master)
    c, p = sides
    setup = prepare(c, p, ["controller.k_p=0.5"])
    log: list[tuple] = []
    ctrl, plant = as_instance(PController("controller", c, log)), as_instance(IntegratorPlant("plant", p, log))
    loop = CsLoop(ctrl, plant, setup, CsExperiment(0.0, 2.0, 0.1, 0.2, master=master))
    for steps in (3, 1, 7, 100):  # beyond the end it stops at the grid's end
        loop.run(steps)
    assert loop.done and loop.k == 20
    names_2, pieces = loop.finish()
    assert names_2 == names
    np.testing.assert_array_equal(pieces, whole)


class RefusesInitialization(IntegratorPlant):
    def exitInitializationMode(self):
        raise RuntimeError("fmi2ExitInitializationMode failed with status 3 (error).")


def test_an_fmu_that_fails_initialization_is_a_runner_error_and_is_not_terminated(sides, master):
    c, p = sides
    setup = prepare(c, p)
    log: list[tuple] = []
    ctrl, plant = PController("controller", c, log), RefusesInitialization("plant", p, log)
    ctrl_instance, plant_instance = as_instance(ctrl), as_instance(plant)
    with pytest.raises(RunnerError, match="initialization failed at t = 0 s: fmi2ExitInitializationMode failed"):
        cosim_instances(ctrl_instance, plant_instance, setup, CsExperiment(0.0, 1.0, 0.1, master=master))
    # what instance_pair does on the way out: the controller left initialization, the plant did not
    ctrl_instance.terminate()
    plant_instance.terminate()
    assert [e[0] for e in log if e[1] == "terminate"] == ["controller"]
