"""Closed loop on the real dist/*.fmu. Until `cargo run --release -p build-fmu`
has built them each test is skipped with that reason (shown by `pytest -rs`);
under CI (`CI=true`) it fails instead."""

import os

import numpy as np
import pytest

from heli_cosim import run_cosim, run_model_exchange
from heli_cosim.cli.cosim import main
from heli_cosim.connections import contract, load_side
from heli_cosim.summary import e_R_norm, summarize
from heli_cosim.testing import skip_unless_ci

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CTRL = os.environ.get("HELI_CONTROLLER_FMU", os.path.join(ROOT, "dist", "HeliController.fmu"))
PLANT = os.environ.get("HELI_PLANT_FMU", os.path.join(ROOT, "dist", "HeliPlant.fmu"))

pytestmark = pytest.mark.fmu


@pytest.fixture(autouse=True)
def _built_fmus() -> None:
    missing = [p for p in (CTRL, PLANT) if not os.path.exists(p)]
    if missing:
        skip_unless_ci(f"{' and '.join(missing)} not built: run `cargo run --release -p build-fmu` first")


def _check(names, data, t_end):
    assert data[0, 0] == 0.0 and data[-1, 0] == pytest.approx(t_end)
    assert np.all(np.isfinite(data))
    eR = e_R_norm(names, data)
    assert eR is not None and np.max(eR) < 1.0
    p = data[0, [names.index(f"p_{a}") for a in "xyz"]]
    np.testing.assert_allclose(p, [5.0, 5.0, 0.0], atol=1e-9)  # the paper's initial position


def test_cosim_few_seconds():
    names, data = run_cosim(CTRL, PLANT, stop_time=3.0, step=0.001, output_interval=0.01)
    assert len(data) == 301
    _check(names, data, 3.0)


def test_model_exchange_few_seconds_agrees_with_cosim():
    names, me = run_model_exchange(CTRL, PLANT, stop_time=3.0, output_interval=0.01, rtol=1e-8, atol=1e-8)
    _check(names, me, 3.0)
    names_cs, cs = run_cosim(CTRL, PLANT, stop_time=3.0, step=0.001, output_interval=0.01)
    assert names == names_cs
    ip = [names.index(f"p_{a}") for a in "xyz"]
    # 1 ms co-simulation is close to the continuous-time truth
    assert np.max(np.abs(me[:, ip] - cs[:, ip])) < 0.05


def test_through_the_turn_at_10s():
    names, data = run_cosim(CTRL, PLANT, stop_time=12.0, step=0.001, output_interval=0.01)
    _check(names, data, 12.0)
    s = summarize(names, data, contract(load_side(CTRL, "controller"), load_side(PLANT, "plant")))
    assert s["e_R_norm"]["below_1"]
    assert 9.5 <= s["e_R_norm"]["peak_after_1s"]["t"] <= 12.0


def test_parameters_reach_the_fmus():
    names, data = run_cosim(CTRL, PLANT, stop_time=0.1, step=0.001, params=["plant.m=7", "mass_drop_fraction=0"])
    assert data[0, names.index("mass")] == pytest.approx(7.0)


def test_cli_end_to_end(tmp_path):
    out = tmp_path / "res"
    rc = main(["--controller", CTRL, "--plant", PLANT, "--stop-time", "2", "--out", str(out), "--quiet"])
    assert rc == 0
    for f in ("closed_loop.csv", "summary.json", "summary.md", "results.png", "eR_norm.png"):
        assert (out / f).exists()
