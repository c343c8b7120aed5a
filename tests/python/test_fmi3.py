"""The FMI 3.0 archives (dist/fmi3) in heli-cosim's closed loop, alone and
mixed with the FMI 2.0 ones, against the FMI 2.0 closed loop.

Choices, and what was measured (dist/ at the time of writing):
- Co-Simulation: the whole default experiment (0-60 s at 1 ms, recorded every
  0.01 s: the turn at 10 s and the mass drop at 30 s included; about 2 s a
  run), every output column compared bit for bit with the FMI 2.0 loop of
  conftest's cs_60s: all-3.0, 3.0 controller + 2.0 plant and the reverse are
  all bit-identical (max |diff| 0.0).
- Model Exchange: RK45, rtol = atol = 1e-8 (the runner's defaults), 0-12 s
  with the mass drop moved to 11 s, so that one run crosses a time event of
  each FMU (the controller's turn at 10 s, the plant's mass drop at 11 s) in
  a sixth of the default experiment's time. FMI 3.0 vs FMI 2.0 (and the
  mixed pair): max |diff| 0.0 over every column, the same solver steps and
  the same events; the test allows 100 x the tolerance (rtol 1e-6, atol 1e-6).
- the hi-fi plant: with turbulence and sensor noise on (seeded through Int32
  parameters), 10 s CS and 2 s ME (200 gust time events): FMI 3.0 = FMI 2.0 bit
  for bit in both.
- the CLI: the CSV of an FMI 3.0 or a mixed pair is byte-identical to the
  FMI 2.0 pair's.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import heli_cosim
from heli_cosim.cli.cosim import main

ME_PARAMS = ["plant.mass_drop_time=11"]
ME_STOP = 12.0
HIFI_PARAMS = [
    "plant.mass_drop_fraction=0",
    "plant.turb_sigma=1",
    "plant.turb_seed=7",
    "plant.noise_p=0.01",
    "plant.noise_seed=3",
]


def columns(names, data):
    return {n: data[:, i] for i, n in enumerate(names)}


def _bits(a):
    return np.ascontiguousarray(a).view(np.uint64)


def _pair(fmi2_fmus, fmi3_fmus, versions: str, plant: str = "HeliPlant") -> tuple[str, str]:
    """The controller and plant paths of `versions`, e.g. "3.0+2.0" (controller first)."""
    by_version = {"2.0": fmi2_fmus, "3.0": fmi3_fmus}
    c, p = versions.split("+")
    return by_version[c]["HeliController"], by_version[p][plant]


def assert_bit_identical(got: dict[str, np.ndarray], want: dict[str, np.ndarray]) -> None:
    assert list(got) == list(want)
    different = [n for n in want if not np.array_equal(_bits(got[n]), _bits(want[n]))]
    assert not different, {n: float(np.abs(got[n] - want[n]).max()) for n in different}


@pytest.mark.parametrize("versions", ["3.0+3.0", "3.0+2.0", "2.0+3.0"])
def test_cosim_over_the_default_experiment_is_the_fmi2_loop_bit_for_bit(fmi2_fmus, fmi3_fmus, cs_60s, versions):
    ctrl, plant = _pair(fmi2_fmus, fmi3_fmus, versions)
    # input derivatives 0, as an FMI 3.0 controller gets (FMI 3.0 has none)
    got = columns(
        *heli_cosim.run_cosim(ctrl, plant, stop_time=60.0, step=0.001, output_interval=0.01, input_derivatives=0)
    )
    assert len(got["t"]) == 6001 and len(got) == 46
    assert got["mass"][-1] == pytest.approx(8.2 * 0.6)  # the mass drop happened
    assert_bit_identical(got, cs_60s)


def _me(ctrl: str, plant: str, params=ME_PARAMS, stop=ME_STOP) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    stats: dict[str, Any] = {}
    names, data = heli_cosim.run_model_exchange(
        ctrl, plant, stop_time=stop, output_interval=0.01, params=params, rtol=1e-8, atol=1e-8, stats=stats
    )
    return columns(names, data), stats


@pytest.fixture(scope="module")
def me_fmi2(fmi2_fmus):
    return _me(fmi2_fmus["HeliController"], fmi2_fmus["HeliPlant"])


@pytest.mark.parametrize("versions", ["3.0+3.0", "3.0+2.0"])
def test_model_exchange_agrees_with_fmi2_within_the_solver_tolerance(fmi2_fmus, fmi3_fmus, me_fmi2, versions):
    want, want_stats = me_fmi2
    got, stats = _me(*_pair(fmi2_fmus, fmi3_fmus, versions))
    assert stats["events"] == want_stats["events"] == [10.0, 11.0]  # one time event of each FMU
    assert stats["steps"] == want_stats["steps"]
    assert list(got) == list(want) and len(got["t"]) == 1201
    assert got["mass"][-1] == pytest.approx(8.2 * 0.6)
    for n in want:
        # 100 x rtol = atol = 1e-8; measured: 0.0 in every column
        np.testing.assert_allclose(got[n], want[n], rtol=1e-6, atol=1e-6, err_msg=n)


def test_hifi_plant_in_cosim_is_the_fmi2_loop_bit_for_bit(fmi2_fmus, fmi3_fmus):
    runs = {
        v: columns(
            *heli_cosim.run_cosim(
                *_pair(fmi2_fmus, fmi3_fmus, v, "HeliPlantHiFi"), 10.0, params=HIFI_PARAMS, input_derivatives=0
            )
        )
        for v in ("2.0+2.0", "3.0+3.0")
    }
    assert np.abs(runs["3.0+3.0"]["gust_x"]).max() > 0.1  # the seeded gusts act
    assert_bit_identical(runs["3.0+3.0"], runs["2.0+2.0"])


def test_hifi_plant_in_model_exchange_with_gust_events(fmi2_fmus, fmi3_fmus):
    params = HIFI_PARAMS[:3]  # noise is Co-Simulation only
    (want, want_stats), (got, stats) = (
        _me(*_pair(fmi2_fmus, fmi3_fmus, v, "HeliPlantHiFi"), params=params, stop=2.0) for v in ("2.0+2.0", "3.0+3.0")
    )
    assert stats["n_events"] == want_stats["n_events"] >= 199  # every turb_dt = 0.01 s
    assert np.abs(got["gust_x"]).max() > 0.1
    for n in want:
        np.testing.assert_allclose(got[n], want[n], rtol=1e-6, atol=1e-6, err_msg=n)  # measured: 0.0


def test_the_integer_reference_reaches_the_fmi3_controller(fmi2_fmus, fmi3_fmus):
    runs = {
        v: columns(
            *heli_cosim.run_cosim(*_pair(fmi2_fmus, fmi3_fmus, v), 2.0, params=["reference=2"], input_derivatives=0)
        )
        for v in ("2.0+2.0", "3.0+3.0")
    }
    got = runs["3.0+3.0"]
    # reference = 2 hovers at p_hover = (0, 0, 10); the default (1) starts from the paper's (5, 5, 0)
    assert np.all(got["p_c_x"] == 0.0) and np.all(got["p_c_y"] == 0.0) and np.all(got["p_c_z"] == 10.0)
    assert_bit_identical(got, runs["2.0+2.0"])


def test_cli_takes_fmi3_and_mixed_pairs_with_the_fmi2_csv(fmi2_fmus, fmi3_fmus, tmp_path, capsys):
    csv = {}
    for versions in ("2.0+2.0", "3.0+3.0", "3.0+2.0"):
        ctrl, plant = _pair(fmi2_fmus, fmi3_fmus, versions)
        out = tmp_path / versions
        argv = ["--controller", ctrl, "--plant", plant, "--stop-time", "1", "--input-derivatives", "0"]
        assert main(argv + ["--no-plots", "--out", str(out)]) == 0
        said = capsys.readouterr().out
        c, p = versions.split("+")
        assert f"(HeliController, FMI {c})" in said and f"(HeliPlant, FMI {p})" in said
        csv[versions] = (out / "closed_loop.csv").read_bytes()
    assert csv["3.0+3.0"] == csv["2.0+2.0"] and csv["3.0+2.0"] == csv["2.0+2.0"]
    assert len(csv["2.0+2.0"].splitlines()) == 102  # header, 0..1 s every 0.01 s


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_cli_names_a_value_the_fmu_refuses(fmi2_fmus, fmi3_fmus, tmp_path, capsys, version):
    ctrl, plant = _pair(fmi2_fmus, fmi3_fmus, f"{version}+{version}")
    argv = ["--controller", ctrl, "--plant", plant, "--stop-time", "0.1", "--no-plots", "--quiet"]
    assert main(argv + ["--set", "reference=3", "--out", str(tmp_path)]) == 2
    captured = capsys.readouterr()
    assert "the controller FMU refused reference" in captured.err
    # the FMU says why through the logger; nothing was terminated before initialization
    assert "outside [0, 2]" in captured.out and "Terminate" not in captured.out
