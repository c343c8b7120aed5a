"""The main job's comparison on the real SSP (heli-compare, as scripts/run.sh
calls it), 0-35 s so that the mass drop at 30 s is in: each parameter set's
run is heli-cosim's own (the CSV byte for byte), the summary says which set
is which and why, and the pair's report.html opens in headless Chromium with
both runs drawn and no console error."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

from heli_cosim.cli.compare import main as heli_compare
from heli_cosim.cli.cosim import main as heli_cosim

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "runner" / "tests"))
from browser import PLOTS, Page, chromium_path, pixel_spread  # noqa: E402

RUN_FILES = {
    "closed_loop.csv", "summary.json", "summary.md", "report.html", "trajectory_3d.png", "position_error.png",
    "attitude_error.png", "eR_norm.png", "sigma_hat.png", "zeta_hat.png", "results.png",
}


@pytest.fixture(scope="module")
def pair(tmp_path_factory, ssp_file):
    out = tmp_path_factory.mktemp("pair")
    assert heli_compare(["--ssp", ssp_file, "--out", str(out), "--stop-time", "35", "--quiet"]) == 0
    return out


def test_both_sets_flown_as_heli_cosim_flies_each(pair, ssp_file, tmp_path):
    assert sorted(os.listdir(pair)) == ["comparison.png", "mass_drop", "paper", "report.html", "summary.md"]
    for name in ("paper", "mass_drop"):
        assert set(os.listdir(pair / name)) == RUN_FILES
        alone = tmp_path / name
        rc = heli_cosim(["--ssp", ssp_file, "--parameter-set", name, "--stop-time", "35", "--out", str(alone),
                         "--no-plots", "--quiet"])
        assert rc == 0
        assert (alone / "closed_loop.csv").read_bytes() == (pair / name / "closed_loop.csv").read_bytes()
    lines = (pair / "summary.md").read_text().splitlines()
    assert lines[2] == "- `paper` is the paper's gain set (every controller gain at the FMU's start value, Zou 2015)."
    assert lines[3] == "- `mass_drop` changes alpha_p = 2, gamma_f = 0.2, eps_f = 0.1, kappa_f_z = 5."
    assert lines[4] == (
        "- `paper` cannot hold the 40% mass drop at 30 s: holding altitude with the controller's nominal mass needs "
        "U_z lower by 0.4 g = 3.9 m/s², and the law supplies at most alpha_p + kappa_f_z = 1 + 2 = 3 m/s²."
    )
    assert lines[5].startswith("- `mass_drop` holds the 40% mass drop at 30 s: alpha_p + kappa_f_z = 2 + 5 = 7")


def test_one_set_alone(ssp_file, tmp_path):
    assert heli_compare(["--ssp", ssp_file, "--parameter-set", "mass_drop", "--out", str(tmp_path),
                         "--stop-time", "1", "--no-plots", "--quiet"]) == 0
    assert os.listdir(tmp_path) == ["mass_drop"]
    assert set(os.listdir(tmp_path / "mass_drop")) == {"closed_loop.csv", "summary.json", "summary.md", "report.html"}


def test_the_pair_report_in_chromium(pair, tmp_path):
    exe = chromium_path()
    if exe is None:
        pytest.fail("chromium is not installed: run scripts/setup.sh", pytrace=False)
    with Page(exe) as page:
        page.open(pair / "report.html")
        page.wait_until("document.querySelectorAll('.js-plotly-plot').length == 2 && Array.from("
                        "document.querySelectorAll('.js-plotly-plot')).every(function (g) { return g._fullLayout; })")
        assert page.console_errors() == []
        plots = {p["id"]: p for p in page.evaluate(PLOTS)}
        assert plots["trajectory"]["traces"] == ["reference p_c", "paper: p", "mass_drop: p"]
        assert plots["time-series"]["drawn"] == 26
        # the FMUs: both, with their SHA-256
        fmus = page.evaluate("document.querySelectorAll('table')[2].innerText")
        assert "HeliController.fmu" in fmus and "HeliPlant.fmu" in fmus
        spread, ink = pixel_spread(page.screenshot(tmp_path / "pair.png"))
        assert spread > 10 and ink > 0.03
