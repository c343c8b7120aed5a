"""report.html of a run, of a pair (heli-compare) and of a campaign, from
synthetic runs on the spec-like model descriptions, looked at in headless
Chromium as a person would: it loads from the file system with no console
error and no request beyond the file, the plots hold the expected traces and
drew them, the time axes follow each other, the table sorts, a trace link
plots its trace, and the screenshot is not blank (saved to
$HELI_REPORT_SCREENSHOTS when set, e.g. docs/)."""

from __future__ import annotations

import math
import os
import shutil
import textwrap
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from heli_cosim.campaign.figures import make_figures
from heli_cosim.campaign.report import write_report as write_campaign_report
from heli_cosim.campaign.store import schema
from heli_cosim.campaign.validate import load
from heli_cosim.compare import verdicts, write_comparison
from heli_cosim.connections import load_side
from heli_cosim.report.page import envelope
from heli_cosim.report.run import FlownRun, report_run
from heli_cosim.setup import prepare
from heli_cosim.summary import kappa_f, summarize
from heli_cosim.testing import skip_unless_ci

from browser import PLOTS, Page, chromium_path, pixel_spread
from fakes import BUSES, controller_variables, plant_variables, write_md

GAINS = [("alpha_p", "parameter", "Real", 1.0, "fixed"), ("g", "parameter", "Real", 9.81, "fixed")]


@pytest.fixture(scope="module")
def chromium() -> str:
    exe = chromium_path()
    if exe is None:
        skip_unless_ci("chromium is not installed (scripts/setup.sh installs it)")
    return exe


def shot(page: Page, tmp_path: Path, name: str, selector: str | None = None) -> Path:
    png = page.screenshot(tmp_path / name, selector)
    spread, ink = pixel_spread(png)
    assert spread > 10 and ink > 0.03, f"{name}: the screenshot is blank (grey std {spread:.3g}, ink {ink:.3g})"
    keep = os.environ.get("HELI_REPORT_SCREENSHOTS")
    if keep:
        os.makedirs(keep, exist_ok=True)
        shutil.copy(png, os.path.join(keep, name))
    return png


def look(page: Page, path: Path) -> dict[str, dict]:
    """Open the page, wait for every plot, check the console and the network; the plots by id."""
    page.open(path)
    page.wait_until(
        "Array.from(document.querySelectorAll('.js-plotly-plot')).every(function (g) { return g._fullLayout; })"
    )
    assert page.console_errors() == []
    # the page itself and its inline images: nothing from a network
    assert {u.split(":", 1)[0] for u in page.requested_urls()} <= {"file", "data"}
    return {p["id"]: p for p in page.evaluate(PLOTS)}


def synthetic_run(tmp_path: Path, label: str, params: list[str], drift: float) -> FlownRun:
    """A run with the paper's signal shapes: p_e_z drifts away by `drift` m/s after 30 s."""
    c = write_md(tmp_path / "c" / "modelDescription.xml", "heli_controller", controller_variables() + GAINS)
    p = write_md(tmp_path / "p" / "modelDescription.xml", "heli_plant", plant_variables())
    setup = prepare(load_side(str(c), "controller"), load_side(str(p), "plant"), params)
    names = setup.names
    t = np.round(np.arange(6001) * 0.01, 10)
    data = np.zeros((len(t), len(names)))
    data[:, 0] = t
    col = {n: i for i, n in enumerate(names)}
    for k, a in enumerate("xyz"):
        data[:, col[f"p_c_{a}"]] = 10 * np.sin(0.2 * t + k)
        data[:, col[f"p_e_{a}"]] = 0.5 * np.exp(-t) + (drift * np.maximum(t - 30, 0) if a == "z" else 0)
        data[:, col[f"p_{a}"]] = data[:, col[f"p_c_{a}"]] + data[:, col[f"p_e_{a}"]]
        data[:, col[f"e_R_{a}"]] = 0.05 * np.exp(-3 * t) * math.cos(k) + 0.01 * np.sin(t + k)
        data[:, col[f"sigma_hat_{a}"]] = np.tanh(t / 20) * (k + 1) * 0.5
        data[:, col[f"zeta_hat_{a}"]] = 0.01 * t * (k + 1) / 60
    data[:, col["e_R_norm"]] = np.linalg.norm(data[:, [col[f"e_R_{a}"] for a in "xyz"]], axis=1)
    out = tmp_path / label
    summary = summarize(names, data, BUSES, kappa_f=kappa_f(setup.controller, setup.assignments),
                        meta={"interface": "co-simulation", "controller": "c.ssp: controller", "plant": "c.ssp: plant"})
    run, path = report_run(str(out), label, setup, names, data, summary)
    assert path == str(out / "report.html")
    return run


def test_envelope_keeps_every_peak_in_time_order():
    t = np.linspace(0, 60, 60001)
    y = np.sin(t)
    y[12345], y[40000] = 7.0, -9.0
    tx, ty = envelope(t, y, 1200)
    assert len(tx) <= 1200 and np.all(np.diff(tx) > 0)
    assert ty.max() == 7.0 and ty.min() == -9.0
    short = np.arange(10.0)
    assert envelope(short, short, 1200)[1] is short  # nothing to cut


def test_the_paper_set_and_the_one_that_holds_the_drop_say_why(tmp_path):
    paper = synthetic_run(tmp_path / "a", "paper", [], drift=1.0)
    held = synthetic_run(tmp_path / "b", "mass_drop", ["controller.alpha_p=2", "controller.kappa_f_z=5",
                                                       "controller.gamma_f=0.2", "controller.k_p=1.0"], drift=0.0)
    # k_p = 1.0 is its start value: not a change
    assert [(c.name, c.default, c.value) for c in held.changed] == [
        ("controller.alpha_p", 1.0, 2.0), ("controller.kappa_f_z", 2.0, 5.0), ("controller.gamma_f", 0.02, 0.2),
    ]
    lines = verdicts([paper, held])
    assert lines[0].startswith("`paper` is the paper's gain set")
    assert lines[1] == "`mass_drop` changes alpha_p = 2, kappa_f_z = 5, gamma_f = 0.2."
    assert lines[2].startswith("`paper` cannot hold the 40% mass drop at 30 s: holding altitude with the "
                               "controller's nominal mass needs U_z lower by 0.4 g = 3.9 m/s², and the law supplies "
                               "at most alpha_p + kappa_f_z = 1 + 2 = 3 m/s²")
    assert lines[3].startswith("`mass_drop` holds the 40% mass drop at 30 s: alpha_p + kappa_f_z = 2 + 5 = 7 m/s²")


def test_run_and_pair_reports_in_chromium(tmp_path, chromium):
    paper = synthetic_run(tmp_path / "a", "paper", [], drift=1.0)
    held = synthetic_run(tmp_path / "b", "mass_drop", ["controller.kappa_f_z=5", "controller.alpha_p=2"], drift=0.0)
    png, md, html = write_comparison([paper, held], str(tmp_path / "pair"))
    text = Path(md).read_text()
    assert text.splitlines()[2].startswith("- `paper` is the paper's gain set")
    # p_e_z = t - 30 over 45-60 s: RMS sqrt(525) = 22.91, max 30
    assert "| RMS / max ‖p_e‖ 45–60 s [m] | 22.91 / 30 |" in text
    size = os.path.getsize(html)
    assert size < 6e6, f"report.html is {size / 1e6:.1f} MB"

    with Page(chromium) as page:
        plots = look(page, tmp_path / "a" / "paper" / "report.html")
        assert plots["trajectory"]["traces"] == ["reference p_c", "paper: p"]
        assert plots["trajectory"]["drawn"] >= 1  # the WebGL canvas
        shot(page, tmp_path, "report_run.png")

        plots = look(page, Path(html))
        assert plots["trajectory"]["traces"] == ["reference p_c", "paper: p", "mass_drop: p"]
        series = plots["time-series"]
        expected = [f"{label}: {name}" for label in ("paper", "mass_drop") for name in (
            [f"{v}_{a}" for v in ("p_e", "e_R") for a in "xyz"] + ["‖e_R‖"]
            + [f"{v}_{a}" for v in ("sigma_hat", "zeta_hat") for a in "xyz"])]
        assert series["traces"] == expected and series["drawn"] == len(expected)
        # zoom into the drop on Figure 4: Figures 3 and 7 follow
        ranges = page.evaluate(
            "(function () { var gd = document.getElementById('time-series');"
            " return Plotly.relayout(gd, {'xaxis2.range': [29, 31]}).then(function () {"
            " return [gd._fullLayout.xaxis.range, gd._fullLayout.xaxis5.range]; }); })()"
        )
        assert ranges == [[29, 31], [29, 31]]
        # the tables: the summary and the changed parameters, from the runs
        cells = page.evaluate("Array.from(document.querySelectorAll('table')).map(function (t) {"
                              " return t.innerText; })")
        assert "RMS / max ‖p_e‖ 45–60 s [m]\t22.91 / 30\t" in cells[0]
        assert "mass_drop\tcontroller.kappa_f_z\t2\t5" in cells[1]
        assert "controller\tmodelDescription.xml" in cells[2]
        shot(page, tmp_path, "report_pair.png")
        shot(page, tmp_path, "report_pair_time.png", "#time-series")


CAMPAIGN = """
    [campaign]
    name = "two_by_two"
    description = "gamma_f x kappa_f_z"

    [parameters]
    "controller.gamma_f" = [0.02, 0.2]
    "controller.kappa_f_z" = [2.0, 5.0]

    [metrics]
    keep = ["p_e_rms_45_60", "finite"]

    [traces]
    interval = 0.5
    variables = ["p_e_z"]
"""


def test_campaign_report_in_chromium(tmp_path, md_files, chromium):
    controller, plant = md_files
    path = tmp_path / "c.toml"
    path.write_text(f'[fmus]\ncontroller = "{controller}"\nplant = "{plant}"\n' + textwrap.dedent(CAMPAIGN))
    c = load(str(path))
    rows, traces = [], []
    for run in c.runs():
        v = dict(run.values)
        broken = v["controller.kappa_f_z"] == 2.0
        rows.append({
            "run_id": run.run_id, "seed": run.seed, **v, "p_e_rms_45_60": 28.5 if broken else 0.3 / run.run_id,
            "finite": True, "status": "broken" if broken else "ok",
            "message": "plant: fmi2DoStep: p_e over the limit" if broken else "", "wall_time_s": 0.5, "worker": "w",
        })
        if run.run_id != 3:  # run 3 kept no trace
            traces += [{"run_id": run.run_id, "t": 0.5 * k, "p_e_z": 0.1 * k * run.run_id} for k in range(121)]
    table = pa.Table.from_pylist(rows, schema=schema(c))
    out = tmp_path / "out"
    out.mkdir()
    pq.write_table(pa.Table.from_pylist(traces), out / "traces.parquet")
    figures = make_figures(c, table, str(out / "figures"))
    html = write_campaign_report(c, table, str(out), figures)

    with Page(chromium) as page:
        assert look(page, Path(html)) == {}  # no plot until a trace is asked for
        runs = "document.querySelectorAll('#runs-table tbody tr')"
        assert page.evaluate(f"{runs}.length") == 4
        broken = page.evaluate(f"Array.from({runs}).filter(function (r) {{ return r.className === 'broken'; }})"
                               ".map(function (r) { return r.innerText; })")
        assert len(broken) == 2 and all("plant: fmi2DoStep: p_e over the limit" in b for b in broken)
        assert page.evaluate("document.querySelectorAll('img.figure').length") == len(figures)
        # sort by p_e_rms_45_60 (column 3), twice: ascending then descending
        order = ("(function () { document.querySelectorAll('#runs-table th')[3].click();"
                 f" return Array.from({runs}).map(function (r) {{ return r.cells[0].innerText; }}); }})()")
        assert page.evaluate(order) == ["3", "1", "0", "2"]
        assert page.evaluate(order) == ["0", "2", "1", "3"]
        links = page.evaluate("Array.from(document.querySelectorAll('#runs-table a')).map(function (a) {"
                              " return a.getAttribute('href'); })")
        assert sorted(links) == ["#trace-0", "#trace-1", "#trace-2"]
        page.evaluate("document.querySelector('a[href=\"#trace-2\"]').click()")
        page.wait_until("document.getElementById('trace').data !== undefined")
        trace = page.evaluate("(function () { var d = document.getElementById('trace').data[0];"
                              " return [d.name, d.x.length, d.y[120]]; })()")
        assert trace == ["p_e_z", 121, pytest.approx(24.0)]
        assert page.console_errors() == []
        shot(page, tmp_path, "report_campaign.png")
