import json
import os

import numpy as np
import pytest

from heli_cosim.connections import Buses
from heli_cosim.plots import make_plots
from heli_cosim.summary import flat_metrics, metrics, summarize, to_markdown, write_csv, write_summary

from fakes import ACTUATORS, BUSES

AX = "xyz"


def synthetic(t_end=60.0, dt=0.01):
    t = np.arange(0, round(t_end / dt) + 1) * dt
    names = ["t"]
    cols = [t]

    def add(name, v):
        names.append(name)
        cols.append(np.asarray(v, dtype=float) * np.ones_like(t))

    # position error: 1 m in x for t < 10, 0.5 m in z from 30 s on, zero otherwise
    add("p_e_x", np.where(t < 10, 1.0, 0.0))
    add("p_e_y", 0.0)
    add("p_e_z", np.where(t >= 30, 0.5, 0.0))
    eR = 0.1 + 0.5 * np.exp(-((t - 10.0) ** 2))  # peak 0.6 at t = 10
    eR[0] = 0.8  # initial transient peak at t = 0
    add("e_R_x", eR)
    add("e_R_y", 0.0)
    add("e_R_z", 0.0)
    add("e_R_norm", eR)
    for i, a in enumerate(AX):
        add(f"sigma_hat_{a}", -(i + 1) * 0.5 * np.sin(t))
        add(f"zeta_hat_{a}", (i + 1) * 0.1 * t / t_end)
        add(f"p_c_{a}", np.cos(t) if a == "x" else t * 0.1)
        add(f"p_{a}", np.cos(t) + 0.1 if a == "x" else t * 0.1)
    add("T_m", 80.0 + np.sin(t))
    add("T_t", 7.0)
    add("a_s", np.linspace(-0.1, 0.2, len(t)))
    add("b_s", -0.01)
    return names, np.column_stack(cols)


def test_metrics():
    names, data = synthetic()
    s = summarize(names, data, BUSES, wall_time=1.5, kappa_f={"x": 2.0, "y": 2.0, "z": 2.0})
    assert s["e_R_norm"]["peak"] == {"value": pytest.approx(0.8), "t": 0.0}
    assert s["e_R_norm"]["peak_after_1s"]["value"] == pytest.approx(0.6)
    assert s["e_R_norm"]["peak_after_1s"]["t"] == pytest.approx(10.0)
    assert s["e_R_norm"]["below_1"] is True
    ph = {p["phase"]: p for p in s["p_e_norm"]["phases"]}
    assert list(ph) == ["whole run", "0-10 s", "10-30 s", "15-30 s", "15-60 s", "30-60 s", "45-60 s"]
    assert ph["0-10 s"]["max"] == 1.0
    assert ph["0-10 s"]["rms"] == pytest.approx(np.sqrt(1000 / 1001))  # t = 10 itself has error 0
    assert ph["15-30 s"]["rms"] == pytest.approx(0.5 * np.sqrt(1 / 1501))  # only t = 30 nonzero
    assert ph["45-60 s"]["rms"] == pytest.approx(0.5) and ph["30-60 s"]["max"] == 0.5
    assert s["sigma_hat_max_abs"]["z"] == pytest.approx(1.5, rel=1e-4)
    assert s["sigma_hat_within_kappa"] is True
    assert s["zeta_hat_max_abs"]["y"] == pytest.approx(0.2)
    assert ph["15-60 s"]["rms"] == pytest.approx(0.5 * np.sqrt(3001 / 4501))  # 30 s on of 15-60 s
    a_s = s["actuators"]["a_s"]
    assert (a_s["min"], a_s["max"], a_s["unit"]) == (pytest.approx(-0.1), pytest.approx(0.2), "rad")
    # after the turn: the ramp from t = 15 s on
    assert a_s["settled"] == {"from": 15.0, "to": 60.0, "min": pytest.approx(-0.025), "max": pytest.approx(0.2)}
    assert s["actuators"]["T_t"]["min"] == 7.0
    assert s["wall_time_s"] == 1.5
    json.dumps(s)  # serialisable


def test_phases_limited_to_run_and_computed_norms():
    names, data = synthetic(t_end=12.0)
    drop = [names.index("e_R_norm")]
    names2 = [n for i, n in enumerate(names) if i not in drop]
    data2 = np.delete(data, drop, axis=1)
    s = summarize(names2, data2, BUSES)
    assert [p["phase"] for p in s["p_e_norm"]["phases"]] == ["whole run", "0-10 s"]
    assert s["e_R_norm"]["peak"]["value"] == pytest.approx(0.8)  # from e_R_x..z
    assert "kappa_f" not in s


def test_sigma_beyond_kappa_flagged():
    names, data = synthetic()
    s = summarize(names, data, BUSES, kappa_f={"x": 2.0, "y": 2.0, "z": 1.0})
    assert s["sigma_hat_within_kappa"] is False


def test_write_outputs(tmp_path):
    names, data = synthetic(t_end=20.0, dt=0.05)
    s = summarize(names, data, BUSES, wall_time=0.1, meta={"interface": "co-simulation", "parameters": []})
    pj, pm = write_summary(s, str(tmp_path))
    assert json.load(open(pj))["samples"] == len(data)
    md = open(pm).read()
    assert "‖e_R‖" in md and "0-10 s" in md and "10-30 s" not in md and "co-simulation" in md
    assert md == to_markdown(s)
    csv = tmp_path / "closed_loop.csv"
    write_csv(names, data, str(csv))
    back = np.genfromtxt(csv, delimiter=",", names=True)
    assert back.dtype.names is not None and back.dtype.names[0] == "t" and len(back) == len(data)
    np.testing.assert_allclose(back["e_R_norm"], data[:, names.index("e_R_norm")], rtol=1e-9)


def test_plots_written(tmp_path):
    names, data = synthetic(t_end=20.0, dt=0.05)
    position = BUSES.measured.position
    paths = make_plots(names, data, str(tmp_path), {"p_e_x": "m"}, position, kappa_f={"x": 2.0, "y": 2.0, "z": 2.0})
    expected = {"trajectory_3d.png", "position_error.png", "attitude_error.png", "eR_norm.png",
                "sigma_hat.png", "zeta_hat.png", "results.png"}
    assert {os.path.basename(p) for p in paths} == expected
    for p in paths:
        with open(p, "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n"
        assert os.path.getsize(p) > 5000


def test_flat_metrics_are_the_summary_values():
    names, data = synthetic()
    s = summarize(names, data, BUSES, kappa_f={"x": 2.0, "y": 2.0, "z": 2.0})
    flat = flat_metrics(s)
    assert list(flat) == list(metrics(ACTUATORS))
    ph = {p["phase"]: p for p in s["p_e_norm"]["phases"]}
    assert flat["p_e_rms_45_60"] == ph["45-60 s"]["rms"] and flat["p_e_max_15_60"] == ph["15-60 s"]["max"]
    assert flat["e_R_peak_after_1s"] == pytest.approx(0.6) and flat["e_R_peak_after_1s_t"] == pytest.approx(10.0)
    assert flat["a_s_min_15_60"] == pytest.approx(-0.025) and flat["a_s_min"] == pytest.approx(-0.1)
    assert flat["sigma_hat_max_abs_z"] == pytest.approx(1.5, rel=1e-4) and flat["sigma_hat_within_kappa"] is True
    # summary.json read back gives the same row, value for value
    assert flat_metrics(json.loads(json.dumps(s))) == flat
    # a short run has no late windows
    names, data = synthetic(t_end=12.0)
    short = flat_metrics(summarize(names, data, BUSES))
    assert short["p_e_rms_45_60"] is None and short["a_s_min_15_60"] is None
    assert short["p_e_rms_0_10"] is not None


def test_the_actuators_and_their_units_are_the_buses():
    """Whatever the buses call the actuators and their units, the summary and
    its flat row follow them; a column on no bus is no actuator."""
    names, data = synthetic(t_end=12.0)
    names = ["thrust" if n == "T_m" else n for n in names]
    buses = Buses(("thrust", "a_s"), BUSES.measurement, {"thrust": "kN", "a_s": "deg"}, "renamed buses")
    s = summarize(names, data, buses)
    assert list(s["actuators"]) == ["thrust", "a_s"]
    assert (s["actuators"]["thrust"]["unit"], s["actuators"]["a_s"]["unit"]) == ("kN", "deg")
    flat = flat_metrics(s)
    assert flat["thrust_max"] == pytest.approx(81.0, rel=1e-3) and "T_t_max" not in flat
    assert list(metrics(("thrust",)))[-4:] == ["thrust_min", "thrust_max", "thrust_min_15_60", "thrust_max_15_60"]
    assert "| thrust |" in to_markdown(s) and "| kN |" in to_markdown(s)
