"""heli_cosim.agreement on tables made by hand."""

import numpy as np
import pytest

from heli_cosim.agreement import PROBE_TIMES, agreement
from heli_cosim.errors import RunnerError

NAMES = ["t", "p_x", "p_y", "p_z", "p_e_x", "p_e_y", "p_e_z"]
POSITION = ("p_x", "p_y", "p_z")


def table(t, p, p_e):
    return np.column_stack([t, p, p_e])


def test_the_share_is_the_distance_over_5_cm_and_3_percent_of_the_references_error():
    t = np.arange(0.0, 60.001, 0.5)
    n = len(t)
    ref = table(t, np.zeros((n, 3)), np.tile([3.0, 4.0, 0.0], (n, 1)))  # ||p_e|| = 5 m: tolerance 0.2 m
    run = table(t, np.tile([0.0, 0.1, 0.0], (n, 1)), np.zeros((n, 3)))
    run[t == 39.0, 3] = 0.3  # p_z off by 0.3 m at one probe time: distance sqrt(0.1^2 + 0.3^2)
    a = agreement(NAMES, run, NAMES, ref, POSITION)
    assert len(PROBE_TIMES) == 15 and PROBE_TIMES[0] == 3.0 and PROBE_TIMES[-1] == 59.0
    np.testing.assert_array_equal(a.times, PROBE_TIMES)
    expected = np.full(15, 0.1 / 0.2)
    expected[PROBE_TIMES.index(39.0)] = np.hypot(0.1, 0.3) / 0.2
    np.testing.assert_allclose(a.share, expected, rtol=1e-12)
    share, at, distance = a.worst
    assert at == 39.0 and distance == pytest.approx(np.hypot(0.1, 0.3)) and share == pytest.approx(expected.max())


def test_a_run_without_a_probe_time_or_a_column_is_named():
    t = np.arange(0.0, 60.001, 0.7)
    ref = table(t, np.zeros((len(t), 3)), np.zeros((len(t), 3)))
    with pytest.raises(RunnerError, match="no row at t = 3 s"):
        agreement(NAMES, ref, NAMES, ref, POSITION)
    with pytest.raises(RunnerError, match="no column heliplant.p_x"):
        agreement(NAMES, ref, NAMES, ref, ("heliplant.p_x", "p_y", "p_z"), ref_position=POSITION)
