"""Input derivatives in the Co-Simulation loop (`--input-derivatives`): the
order chosen from both FMUs' declarations, and what the loop calls, on test
doubles that log every call."""

from __future__ import annotations

import json

import numpy as np
import pytest

from heli_cosim.cli.cosim import main
from heli_cosim.connections import Side, load_side
from heli_cosim.cosim import CsExperiment, Master, cosim_instances, input_derivative_order, intermediate_inputs
from heli_cosim.coupling import CONTROLLER, CouplingPlan
from heli_cosim.errors import RunnerError
from heli_cosim.intermediate import IntermediateInputs
from heli_cosim.setup import prepare

from fakes import (
    DerivativePlant,
    InterpolatingController,
    as_instance,
    controller_variables,
    plant_variables,
    write_md,
    write_md3,
)

PLANT_ORDER_1 = 'maxOutputDerivativeOrder="1"'
INTERPOLATES = 'canInterpolateInputs="true"'


def sides_with(
    tmp_path, plant_cs="", controller_cs="", controller_version="2.0", plant_version="2.0"
) -> tuple[Side, Side]:
    writers = {"2.0": write_md, "3.0": write_md3}
    folder = tmp_path / f"fmus{len(list(tmp_path.glob('fmus*')))}"
    c = writers[controller_version](
        folder / "controller" / "modelDescription.xml", "heli_controller", controller_variables(),
        cs_attributes=controller_cs,
    )
    p = writers[plant_version](
        folder / "plant" / "modelDescription.xml", "heli_plant", plant_variables(), cs_attributes=plant_cs
    )
    return load_side(c, "controller"), load_side(p, "plant")


@pytest.mark.parametrize(
    "plant_cs, controller_cs, default",
    [
        ("", "", 0),
        (PLANT_ORDER_1, "", 0),
        ("", INTERPOLATES, 0),
        (PLANT_ORDER_1, INTERPOLATES, 1),
        ('maxOutputDerivativeOrder="3"', INTERPOLATES, 2),  # the runner hands over orders 1 and 2 at most
    ],
)
def test_the_default_order_is_the_highest_both_declare(tmp_path, plant_cs, controller_cs, default):
    setup = prepare(*sides_with(tmp_path, plant_cs, controller_cs))
    assert input_derivative_order(setup) == default
    for k in range(default + 1):
        assert input_derivative_order(setup, k) == k
    if default < 2:
        with pytest.raises(RunnerError) as e:
            input_derivative_order(setup, default + 1)
        message = str(e.value)
        assert message.startswith(f"order {default + 1}: ")
        # both FMUs' declarations, by file
        assert "maxOutputDerivativeOrder=" in message and "canInterpolateInputs=" in message
        assert f"{setup.controller.path} " in message and f"{setup.plant.path} " in message


def test_an_fmi3_controller_takes_them_only_with_intermediate_update(tmp_path):
    setup = prepare(*sides_with(tmp_path, PLANT_ORDER_1, controller_version="3.0", plant_version="3.0"))
    assert setup.plant.max_output_derivative_order == 1
    assert not setup.controller.provides_intermediate_update
    assert input_derivative_order(setup) == 0
    with pytest.raises(RunnerError, match='providesIntermediateUpdate="false": at most 0'):
        input_derivative_order(setup, 1)
    setup = prepare(
        *sides_with(
            tmp_path, PLANT_ORDER_1, 'providesIntermediateUpdate="true"', controller_version="3.0", plant_version="3.0"
        )
    )
    assert setup.controller.provides_intermediate_update
    assert input_derivative_order(setup) == 1
    for master in Master:
        controller, plant = intermediate_inputs(CouplingPlan.of(setup, 1), master)
        assert controller is not None and plant is None
        assert intermediate_inputs(CouplingPlan.of(setup, 0), master) == (None, None)


class _Bound:
    """A plant whose output derivatives are `rates`, a controller that keeps what is set."""

    def __init__(self, rates: np.ndarray):
        self.rates = rates
        self.set_values: list[np.ndarray] = []

    def bind_output_derivatives(self, vrs, orders, buf):
        assert len(vrs) == len(orders) == len(buf) == self.rates.size

        def get():
            buf[:] = self.rates.ravel()

        return get

    def bind_reals(self, vrs, buf):
        return (lambda: None), (lambda: self.set_values.append(buf.copy()))


def _so3(w):
    from scipy.spatial.transform import Rotation

    return Rotation.from_rotvec(w).as_matrix()


def _intermediate(setup, order=1):
    transfer = CouplingPlan.of(setup, order).intermediate(CONTROLLER)
    assert transfer is not None
    return transfer


def _bind(inputs, order, base, fmus):
    """Bind `inputs` to the double's rates as the fmpy master does."""
    n = len(inputs.required)
    buf = np.zeros(order * n)
    read = fmus.bind_output_derivatives(list(range(order * n)), [1] * (order * n), buf)
    inputs.bind(order, base, fmus, buf, read)


@pytest.mark.parametrize("order", [1, 2])
def test_the_intermediate_inputs_are_the_extrapolation_of_the_plants_outputs(tmp_path, order, native):
    """The fmpy master's extrapolation against the closed forms; the native
    master's (heli_cosim_native.extrapolate) equal to it bit for bit."""
    setup = prepare(*sides_with(tmp_path, PLANT_ORDER_1, controller_version="3.0", plant_version="3.0"))
    transfer = _intermediate(setup, order)
    inputs = IntermediateInputs(transfer)
    names = [b.name for _, b in setup.connections.to_controller]
    n = len(names)
    assert inputs.required == [b.valueReference for _, b in setup.connections.to_controller]
    rng = np.random.default_rng(4)
    r0 = _so3(np.array([0.3, -0.2, 0.5]))
    omega, omega_dot = np.array([0.4, -1.1, 0.7]), np.array([2.0, 0.5, -1.0])
    base = rng.normal(size=n)
    rates = rng.normal(size=(order, n))
    attitude = [names.index(f"R_{i}{j}") for i in (1, 2, 3) for j in (1, 2, 3)]
    base[attitude] = r0.ravel()
    hat, hat_dot = (np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]]) for w in (omega, omega_dot))
    rates[0][attitude] = (r0 @ hat).ravel()  # R' = R w^x
    if order > 1:
        rates[1][attitude] = (r0 @ (hat @ hat + hat_dot)).ravel()  # R'' = R ((w^x)^2 + w'^x)
    fmus = _Bound(rates)
    _bind(inputs, order, base, fmus)
    inputs.start_step(2.0)
    inputs.callback(None, 2.0 + 0.004, False, False, False, False, None, None)
    assert fmus.set_values == []  # nothing asked, nothing set
    for s in (0.0025, 0.005, 0.01):
        inputs.callback(None, 2.0 + s, True, False, False, False, None, None)
        u = fmus.set_values[-1]
        expected = base + rates[0] * s + (rates[1] * s * s / 2 if order > 1 else 0)
        others = [i for i in range(n) if i not in attitude]
        np.testing.assert_allclose(u[others], expected[others], rtol=0, atol=1e-14)
        w = omega * s + (omega_dot * s * s / 2 if order > 1 else 0)
        np.testing.assert_allclose(u[attitude].reshape(3, 3), r0 @ _so3(w), rtol=0, atol=1e-14)
        ours = native.extrapolate(order, list(transfer.attitude), 2.0, list(base), list(rates.ravel()), 2.0 + s)
        assert np.array_equal(np.array(ours).view(np.uint64), u.view(np.uint64))
    inputs.check()  # nothing went wrong


def test_an_error_inside_the_callback_reaches_the_master_after_the_step(tmp_path):
    setup = prepare(*sides_with(tmp_path, PLANT_ORDER_1, controller_version="3.0", plant_version="3.0"))
    inputs = IntermediateInputs(_intermediate(setup))
    fmus = _Bound(np.zeros((1, len(inputs.required))))

    def refused():
        raise RuntimeError("fmi3SetFloat64 failed")

    fmus.bind_reals = lambda vrs, buf: ((lambda: None), refused)  # type: ignore[method-assign]
    _bind(inputs, 1, np.zeros(len(inputs.required)), fmus)
    inputs.start_step(0.0)
    inputs.callback(None, 0.001, True, False, False, False, None, None)  # ctypes would swallow it
    with pytest.raises(RunnerError, match="intermediate-update callback failed: fmi3SetFloat64 failed"):
        inputs.check()
    inputs.check()  # told once
    with pytest.raises(RunnerError, match="order >= 1"):
        inputs.bind(0, np.zeros(len(inputs.required)), fmus, np.zeros(0), lambda: None)  # type: ignore[arg-type]


def _fly(setup, order, stop=0.3, step=0.1, master=Master.FMPY):
    log: list[tuple] = []
    ctrl = InterpolatingController("controller", setup.controller, log)
    plant = DerivativePlant("plant", setup.plant, log)
    experiment = CsExperiment(0.0, stop, step, step, order, master)
    names, data = cosim_instances(as_instance(ctrl), as_instance(plant), setup, experiment)
    return log, ctrl, plant, names, data


@pytest.mark.parametrize("order", [1, 2])
def test_each_step_hands_the_plants_output_derivatives_to_the_controller_before_it_steps(tmp_path, order, master):
    setup = prepare(*sides_with(tmp_path, 'maxOutputDerivativeOrder="2"', INTERPOLATES), params=["controller.k_p=0.5"])
    log, ctrl, plant, names, data = _fly(setup, order, master=master)
    measured = [a.name for a, _ in setup.connections.to_controller]
    got = [e for e in log if e[1] in ("getRealOutputDerivatives", "setRealInputDerivatives", "doStep")]
    assert len(got) == 3 * 4  # per step: get, set, the controller's and the plant's doStep
    for k in range(3):
        get, set_, c_step, p_step = got[4 * k : 4 * k + 4]
        assert (get[0], get[1]) == ("plant", "getRealOutputDerivatives")
        assert (set_[0], set_[1]) == ("controller", "setRealInputDerivatives")
        assert (c_step[0], c_step[1], p_step[0], p_step[1]) == ("controller", "doStep", "plant", "doStep")
        assert c_step[2] == pytest.approx(0.1 * k)
        orders = [n for n in range(1, order + 1) for _ in measured]
        assert list(get[3]) == list(set_[3]) == orders
        # the plant's outputs, the controller's same-named inputs, in connection order, per order
        assert list(get[2]) == [plant.vr[n] for n in measured] * order
        assert list(set_[2]) == [ctrl.vr[n] for n in measured] * order
        values = dict(zip(measured, set_[4][: len(measured)]))
        # d p_x/dt = T_m at t_k: the controller's output set on the plant just before
        t_m = data[k, names.index("T_m")]
        assert values["p_x"] == t_m and t_m != 0.0
        assert all(v == 0.0 for n, v in values.items() if n != "p_x")
        assert all(v == 0.0 for v in set_[4][len(measured) :])  # order 2: T_m held


def test_order_0_calls_exactly_what_the_loop_without_derivatives_calls(tmp_path, master):
    """The loop without input derivatives: the same calls, the same results bit
    for bit, whether the FMUs declare derivatives or not."""
    plain = prepare(*sides_with(tmp_path), params=["controller.k_p=0.5"])
    able = prepare(*sides_with(tmp_path, PLANT_ORDER_1, INTERPOLATES), params=["controller.k_p=0.5"])
    log_plain, *_, data_plain = _fly(plain, None, master=master)  # the default: 0, nothing declared
    log_off, *_, data_off = _fly(able, 0, master=master)
    assert log_off == log_plain
    assert not [e for e in log_off if "Derivatives" in e[1]]
    np.testing.assert_array_equal(data_off, data_plain)
    log_on, *_, data_on = _fly(able, None, master=master)  # the default: 1
    assert [e for e in log_on if "Derivatives" not in e[1]] == log_plain  # only the derivative calls added


def test_an_fmi3_plant_gives_its_output_derivatives_through_fmi3_get_output_derivatives(tmp_path, master):
    setup = prepare(*sides_with(tmp_path, PLANT_ORDER_1, INTERPOLATES, plant_version="3.0"))
    log, *_ = _fly(setup, None, master=master)
    assert [e[1] for e in log if "Derivatives" in e[1]] == ["getRealOutputDerivatives", "setRealInputDerivatives"] * 3


def test_cli_records_the_order_and_names_the_option_when_it_cannot_be_had(tmp_path, capsys):
    c, p = sides_with(tmp_path, PLANT_ORDER_1, "")
    argv = ["--controller", str(c.path), "--plant", str(p.path), "--quiet", "--no-plots"]
    argv += ["--out", str(tmp_path / "out")]
    assert main(argv + ["--input-derivatives", "1"]) != 0
    err = capsys.readouterr().err
    assert "--input-derivatives: order 1: " in err and 'maxOutputDerivativeOrder="1"' in err
    assert 'canInterpolateInputs="false"' in err
    assert main(argv + ["--input-derivatives", "1", "--interface", "model-exchange"]) != 0
    assert "--input-derivatives applies to --interface co-simulation only" in capsys.readouterr().err
    with pytest.raises(SystemExit) as e:  # argparse's choices
        main(argv + ["--input-derivatives", "3"])
    assert e.value.code == 2 and "--input-derivatives: invalid choice: 3" in capsys.readouterr().err


def test_cli_summary_records_the_order(tmp_path, monkeypatch, native):
    """heli-cosim over the doubles (fmpy's instantiation replaced): summary.json and .md say the order."""
    import heli_cosim.fmu_log as fmu_log
    import heli_cosim.instances as instances

    c, p = sides_with(tmp_path, PLANT_ORDER_1, INTERPOLATES)
    log: list[tuple] = []
    doubles = {"controller": InterpolatingController, "plant": DerivativePlant}

    class DoubleInstance:
        def __init__(self, side, interface, logging_on=False, echo_log=True, intermediate=None):
            self.instance = as_instance(doubles[side.role](side.role, side, log))
            self.log = fmu_log.FmuLog(echo=False)

        def close(self, terminate):
            self.log.close()

    monkeypatch.setattr(instances, "Instance", DoubleInstance)
    out = tmp_path / "out"
    argv = ["--controller", str(c.path), "--plant", str(p.path), "--quiet", "--no-plots", "--stop-time", "0.3",
            "--step", "0.1", "--out", str(out)]
    assert main(argv) == 0
    assert json.loads((out / "summary.json").read_text())["run"]["input_derivatives"] == 1
    assert "- input_derivatives: 1" in (out / "summary.md").read_text()
    assert [e[1] for e in log if "Derivatives" in e[1]].count("setRealInputDerivatives") == 3
    assert main(argv + ["--input-derivatives", "0"]) == 0
    assert json.loads((out / "summary.json").read_text())["run"]["input_derivatives"] == 0


def test_a_campaign_takes_the_order_as_heli_cosim_does(tmp_path):
    from heli_cosim.campaign.validate import load

    c, p = sides_with(tmp_path, PLANT_ORDER_1, INTERPOLATES)

    def campaign(experiment: str) -> str:
        path = tmp_path / "c.toml"
        path.write_text(
            f'[fmus]\ncontroller = "{c.path}"\nplant = "{p.path}"\n[experiment]\n{experiment}\n'
            '[parameters]\n"plant.m" = [8.2, 8.0]\n'
        )
        return str(path)

    assert load(campaign("")).experiment.input_derivatives == 1  # the highest both declare
    assert load(campaign("input_derivatives = 0")).experiment.input_derivatives == 0
    assert load(campaign('interface = "model-exchange"')).experiment.input_derivatives == 0


class CDerivatives:
    """fmpy's C-level derivative functions (FMI 2.0: vr, nvr, order, value; FMI 3.0: ..., nValues)."""

    component = object()

    def __init__(self):
        self.calls: list[tuple] = []

    def fmi2GetRealOutputDerivatives(self, c, vr, nvr, order, value):
        assert c is self.component
        for i in range(nvr):
            value[i] = 10.0 * vr[i] + order[i]
        self.calls.append(("get", [vr[i] for i in range(nvr)], [order[i] for i in range(nvr)]))
        return 0

    def fmi2SetRealInputDerivatives(self, c, vr, nvr, order, value):
        self.calls.append(("set", [vr[i] for i in range(nvr)], [order[i] for i in range(nvr)],
                           [value[i] for i in range(nvr)]))
        return 0

    def fmi3GetOutputDerivatives(self, c, vr, nvr, order, value, n_values):
        assert n_values == nvr
        return self.fmi2GetRealOutputDerivatives(c, vr, nvr, order, value)


def test_the_c_level_calls_take_the_buffer_itself():
    from heli_cosim.fmpy_instance import Fmi2Instance, Fmi3Instance

    for cls in (Fmi2Instance, Fmi3Instance):
        fmu = CDerivatives()
        buf = np.zeros(4)
        get = cls(fmu, "plant").bind_output_derivatives([3, 5, 3, 5], [1, 1, 2, 2], buf)
        get()
        np.testing.assert_array_equal(buf, [31.0, 51.0, 32.0, 52.0])
        assert fmu.calls == [("get", [3, 5, 3, 5], [1, 1, 2, 2])]
    fmu = CDerivatives()
    set_ = Fmi2Instance(fmu, "controller").bind_input_derivatives([7, 8], [1, 2], buf[:2])
    buf[:2] = [0.5, -1.5]  # the bound call reads the buffer at the time of the call
    set_()
    assert fmu.calls == [("set", [7, 8], [1, 2], [0.5, -1.5])]
    with pytest.raises(RunnerError, match="FMI 3.0 has no input derivatives"):
        Fmi3Instance(CDerivatives(), "controller").bind_input_derivatives([7], [1], buf[:1])


def _fma(x: float, y: float, z: float) -> float:
    """x y + z rounded once (IEEE's signs for an exact zero)."""
    from fractions import Fraction

    exact = Fraction(x) * Fraction(y) + Fraction(z)
    if exact != 0:
        return float(exact)
    return x * y + z if x * y == 0 and z == 0 else 0.0


def test_numpys_3x3_product_is_the_fused_chain_the_native_master_repeats():
    """The fmpy master's extrapolation multiplies 3x3 matrices with numpy, which
    calls OpenBLAS; its kernels accumulate each entry from a zero with fused
    multiply-adds in the inner index's order, and heli-cosim-native's
    extrapolation does the same to give the same doubles. Should a BLAS
    compute otherwise, the two masters' FMI 3.0 runs would part: this says why."""
    rng = np.random.default_rng(11)
    cases = [rng.normal(size=(2, 3, 3)) * 10.0 ** rng.uniform(-3, 3) for _ in range(40)]
    cases += [rng.choice([0.0, -0.0, 1.0, -1.0, 0.5], size=(2, 3, 3)) for _ in range(200)]
    for a, b in cases:
        for left in (a, a.T):
            fused = [[0.0] * 3 for _ in range(3)]
            for i in range(3):
                for j in range(3):
                    acc = 0.0
                    for k in range(3):
                        acc = _fma(float(left[i, k]), float(b[k, j]), acc)
                    fused[i][j] = acc
            got = left @ b
            assert np.array_equal(got.view(np.uint64), np.array(fused).view(np.uint64)), (
                "numpy's 3x3 product is not OpenBLAS's fused chain here: the native master's FMI 3.0 "
                "extrapolation (heli-cosim-native/src/extrapolation.rs) would differ from the fmpy master's"
                f"\n{left}\n{b}"
            )
