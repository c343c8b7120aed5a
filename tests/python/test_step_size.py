"""Co-Simulation at the communication steps system tools couple at (5-20 ms),
with the plant's output derivatives handed to the controller as input
derivatives (heli-cosim's --input-derivatives) and the controller's to the
plant (--plant-input-derivatives; both by default), against Model Exchange
at 1e-8 (conftest's me_60s_run) at the 15 probe times of heli_cosim.agreement.

FMI 3.0 has no input derivatives; its controller takes its inputs inside
each step from the master instead (Intermediate Update Mode), which heli-cosim
extrapolates from the same output derivatives.

The share of the tolerance 5 cm + 3 % ||p_e|| per step is
scripts/step_size.py's table in docs/step_size.md (measured there: 20 ms is
reported, not asserted). What is asserted of "derivatives off", the loop as
it was before input derivatives, is in conftest's cs_60s (input derivatives
0, every column bit for bit with heli-sim, test_closed_loop.py) and, call by
call, in runner/tests/test_input_derivatives.py.
"""

from __future__ import annotations

import numpy as np
import pytest

import heli_cosim
from heli_cosim.agreement import cosim_agreement


@pytest.mark.parametrize("step", [0.005, 0.01])
def test_input_derivatives_hold_the_continuous_path_at_5_and_10_ms(controller_fmu, plant_fmu, me_60s_run, step):
    names, data, _, _ = me_60s_run
    a = cosim_agreement(controller_fmu, plant_fmu, (names, data), step, input_derivatives=1)
    assert np.all(np.isfinite(a.distance))
    assert a.share.max() <= 1.0, a.worst


@pytest.mark.parametrize("step", [0.005, 0.01])
def test_fmi3_intermediate_update_holds_the_continuous_path_at_5_and_10_ms(fmi3_fmus, me_60s_run, step):
    """The FMI 3.0 pair: the controller's inputs set inside its steps by the
    master (Intermediate Update Mode), extrapolated from the plant's output
    derivatives."""
    names, data, _, _ = me_60s_run
    ctrl, plant = fmi3_fmus["HeliController"], fmi3_fmus["HeliPlant"]
    a = cosim_agreement(ctrl, plant, (names, data), step, input_derivatives=1)
    assert np.all(np.isfinite(a.distance))
    assert a.share.max() <= 1.0, a.worst
    held = cosim_agreement(ctrl, plant, (names, data), step, input_derivatives=0)
    assert held.share.max() > 2 * a.share.max()  # the extrapolation acts


def test_fmi3_intermediate_update_flies_as_fmi2_input_derivatives(fmi2_fmus, fmi3_fmus):
    """The same extrapolation of the controller's inputs, evaluated by the
    master (FMI 3.0) or by the controller (FMI 2.0): the same path to
    rounding over 60 s at 10 ms."""
    runs = [
        heli_cosim.run_cosim(
            fmus["HeliController"], fmus["HeliPlant"], stop_time=60.0, step=0.01, input_derivatives=1,
            plant_input_derivatives=0,
        )
        for fmus in (fmi2_fmus, fmi3_fmus)
    ]  # fmt: skip
    (names, two), (names3, three) = runs
    assert names == names3
    position = [names.index(f"p_{axis}") for axis in "xyz"]
    np.testing.assert_allclose(three[:, position], two[:, position], rtol=0, atol=1e-6)


def test_both_directions_fly_alike_in_fmi2_and_fmi3(fmi2_fmus, fmi3_fmus):
    """Both sides extrapolated (the default) at 10 ms: the FMI 3.0 master's
    own feedthrough along the measurement's rate gives the FMI 2.0
    controller's output derivatives, so the two pairs fly one path to the
    rounding of the 15th digit up to the mass drop (measured: equal to 10 s,
    8e-15 m to 30 s; after the drop the loop at 10 ms is sensitive, a
    1e-14 m difference grows to centimetres by 40 s). Against held plant
    inputs the derivatives act."""
    runs = [
        heli_cosim.run_cosim(fmus["HeliController"], fmus["HeliPlant"], stop_time=30.0, step=0.01)
        for fmus in (fmi2_fmus, fmi3_fmus)
    ]
    (names, two), (_, three) = runs
    position = [names.index(f"p_{axis}") for axis in "xyz"]
    t = two[:, names.index("t")]
    before = t <= 10.0
    np.testing.assert_array_equal(three[before][:, position], two[before][:, position])
    np.testing.assert_allclose(three[:, position], two[:, position], rtol=0, atol=1e-12)
    _, held = heli_cosim.run_cosim(
        fmi2_fmus["HeliController"], fmi2_fmus["HeliPlant"], stop_time=30.0, step=0.01, plant_input_derivatives=0
    )
    assert np.abs(held[:, position] - two[:, position]).max() > 1e-3


def test_an_fmi3_plant_hands_over_the_same_derivatives(fmi2_fmus, fmi3_fmus):
    """fmi3GetOutputDerivatives into fmi2SetRealInputDerivatives: the FMI 2.0 pair's run bit for bit."""
    runs = [
        heli_cosim.run_cosim(fmi2_fmus["HeliController"], plant, stop_time=12.0, step=0.01, input_derivatives=1)
        for plant in (fmi2_fmus["HeliPlant"], fmi3_fmus["HeliPlant"])
    ]
    (names, with_fmi2), (names3, with_fmi3) = runs
    assert names == names3
    held = heli_cosim.run_cosim(fmi2_fmus["HeliController"], fmi2_fmus["HeliPlant"], 12.0, 0.01, input_derivatives=0)
    assert not np.array_equal(held[1], with_fmi2)  # the derivatives act
    np.testing.assert_array_equal(with_fmi3, with_fmi2)


def test_only_both_directions_hold_the_hifi_plant_at_10_ms(controller_fmu, hifi_fmu):
    """HeliPlantHiFi (flapping dynamics, thrust lags) at 10 ms: each side's
    extrapolation alone loses the helicopter (||e_R|| -> 1), both together
    follow Model Exchange (measured 0.04 of the tolerance; docs/step_size.md)."""
    reference = heli_cosim.run_model_exchange(
        controller_fmu, hifi_fmu, stop_time=60.0, output_interval=0.01, rtol=1e-8, atol=1e-8
    )
    both = cosim_agreement(controller_fmu, hifi_fmu, reference, 0.01, input_derivatives=1)
    assert both.share.max() <= 0.1, both.worst
    for order, plant_order in ((1, 0), (0, 1)):
        one_sided = cosim_agreement(
            controller_fmu, hifi_fmu, reference, 0.01, input_derivatives=order, plant_input_derivatives=plant_order
        )
        assert one_sided.share.max() > 10, (order, plant_order, one_sided.worst)
