"""The SSPs' parameter sets: `paper` (the default) and `mass_drop` (the set
chosen from campaigns/mass_drop_gains.toml, docs/campaigns.md), bound to the
controller in the SSD, flown by heli-cosim through --ssp/--parameter-set and
--parameters.

Measured (default experiment, 60 s at 1 ms): paper: RMS ||p_e|| over 45-60 s
28.5 m (the altitude runs away, docs/model.md §5), max ||p_e|| over 15-30 s 0.826 m;
mass_drop: RMS ||p_e|| over 45-60 s 0.363 m, peak ||e_R|| after 1 s 0.035
(HeliPlant); 0.362 m and 0.260 on HeliPlantHiFi, where the paper's gains
lose the altitude as on HeliPlant.
"""

from __future__ import annotations

import json
import zipfile

import pytest
from fmpy.ssp.ssd import read_ssd

from heli_cosim.cli.cosim import main as heli_cosim
from heli_cosim.summary import flat_metrics

GAINS = (
    "l_p k_p alpha_p beta_p k_R k_omega gamma_f gamma_tau1 gamma_tau2 eps_f eps_tau "
    "kappa_f_x kappa_f_y kappa_f_z filter_omega filter_zeta"
).split()


def fly(tmp_path, name: str, *args: str) -> dict:
    """heli-cosim's metrics, the inputs held over each step as when the figures below were measured."""
    out = tmp_path / name
    assert heli_cosim([*args, "--input-derivatives", "0", "--no-plots", "--quiet", "--out", str(out)]) == 0
    return flat_metrics(json.loads((out / "summary.json").read_text()))


def bound_sets(ssp: str) -> dict[str, dict[str, str]]:
    """set name -> {gain: value} of the sets bound to the controller, in binding order."""
    ssd = read_ssd(ssp)  # checks the SSD and each .ssv against the SSP 1.0 schemas
    components = {c.name: c for c in ssd.system.elements}
    assert not components["plant"].parameterBindings
    out = {}
    for b in components["controller"].parameterBindings:
        (ps,) = b.parameterValues
        assert b.source == f"resources/{ps.name}.ssv"
        out[ps.name] = {p.name: p.value for p in ps.parameters}
    return out


@pytest.fixture(scope="module", params=["HeliClosedLoop.ssp", "HeliClosedLoopHiFi.ssp"])
def any_ssp(request, repo_root):
    path = repo_root / "dist" / request.param
    assert path.is_file(), f"{path} is missing: run cargo run --release -p build-fmu first"
    return str(path)


def test_both_ssps_bind_paper_first_then_mass_drop(any_ssp, controller):
    sets = bound_sets(any_ssp)
    assert list(sets) == ["paper", "mass_drop"]
    starts = {g: controller.vars[g].start for g in GAINS}
    assert sets["paper"] == starts  # the paper's gains are the FMU's start values
    assert set(sets["mass_drop"]) == set(GAINS)
    changed = {g: sets["mass_drop"][g] for g in GAINS if float(sets["mass_drop"][g]) != float(starts[g])}
    assert changed == {"gamma_f": "0.2", "kappa_f_z": "5.0", "alpha_p": "2.0", "eps_f": "0.1"}


@pytest.fixture(scope="module")
def paper_runs(ssp_file, controller_fmu, plant_fmu, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("paper")
    return (
        fly(tmp, "plain", "--controller", controller_fmu, "--plant", plant_fmu),
        fly(tmp, "ssp", "--ssp", ssp_file),
        fly(tmp, "named", "--ssp", ssp_file, "--parameter-set", "paper"),
    )


def test_the_paper_set_reproduces_todays_figures(paper_runs):
    plain, default, named = paper_runs
    assert default == plain and named == plain  # bit for bit: the same run
    assert plain["p_e_max_15_30"] == pytest.approx(0.826, abs=1e-3)
    assert plain["p_e_rms_45_60"] == pytest.approx(28.5, abs=0.1)  # docs/model.md §5: the drop cannot be held
    assert plain["e_R_peak_after_1s"] == pytest.approx(0.027, abs=1e-3)


#: the chosen set's figures, measured when it was chosen (docs/campaigns.md)
MASS_DROP = {"p_e_rms_45_60": 0.3634, "e_R_peak_after_1s": 0.03534}
MASS_DROP_HIFI = {"p_e_rms_45_60": 0.3622, "e_R_peak_after_1s": 0.2602}


@pytest.fixture(scope="module")
def mass_drop_runs(ssp_file, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("mass_drop")
    with zipfile.ZipFile(ssp_file) as z:
        ssv = tmp / "mass_drop.ssv"
        ssv.write_bytes(z.read("resources/mass_drop.ssv"))
    return (
        fly(tmp, "ssp", "--ssp", ssp_file, "--parameter-set", "mass_drop"),
        fly(tmp, "ssv", "--parameters", str(ssv)),
    )


def test_the_mass_drop_set_holds_the_40_percent_drop(mass_drop_runs):
    via_ssp, via_ssv = mass_drop_runs
    assert via_ssp == via_ssv  # the set bound in the SSD is the standalone .ssv
    assert via_ssp["p_e_rms_45_60"] < 0.5
    assert via_ssp["e_R_peak_after_1s"] < 0.3
    for k, v in MASS_DROP.items():
        assert via_ssp[k] == pytest.approx(v, rel=1e-3), k


def test_the_mass_drop_set_holds_it_on_the_hifi_plant_too(hifi_ssp, tmp_path):
    hifi = fly(tmp_path, "hifi", "--ssp", hifi_ssp, "--parameter-set", "mass_drop")
    assert hifi["p_e_rms_45_60"] < 0.5
    assert hifi["e_R_peak_after_1s"] < 0.3
    for k, v in MASS_DROP_HIFI.items():
        assert hifi[k] == pytest.approx(v, rel=1e-3), k
    paper = fly(tmp_path, "hifi_paper", "--ssp", hifi_ssp, "--stop-time", "60")
    assert paper["p_e_rms_45_60"] > 10  # the paper's gains lose the altitude here as well


def test_set_after_the_parameter_set_wins(ssp_file, tmp_path):
    back = ("gamma_f=0.02", "kappa_f_z=2", "alpha_p=1", "eps_f=0.02")
    sets = [arg for b in back for arg in ("--set", f"controller.{b}")]
    over = fly(tmp_path, "over", "--ssp", ssp_file, "--parameter-set", "mass_drop", *sets, "--stop-time", "12")
    paper = fly(tmp_path, "paper", "--ssp", ssp_file, "--stop-time", "12")
    assert over == paper


@pytest.mark.parametrize(
    "args, words",
    [
        (["--ssp", "dist/HeliClosedLoop.ssp", "--parameter-set", "fast"], ["--parameter-set fast", "paper, mass_drop"]),
        (["--parameter-set", "paper"], ["--parameter-set", "give --ssp"]),
        (["--ssp", "dist/HeliClosedLoop.ssp", "--plant", "dist/HeliPlant.fmu"], ["--plant and --ssp"]),
        (["--ssp", "nowhere.ssp"], ["--ssp nowhere.ssp: no such file"]),
        (["--parameters", "nowhere.ssv"], ["--parameters nowhere.ssv: no such file"]),
    ],
)
def test_bad_ssp_options_are_named(repo_root, monkeypatch, capsys, args, words):
    monkeypatch.chdir(repo_root)
    assert heli_cosim([*args, "--no-plots", "--quiet", "--stop-time", "1"]) != 0
    err = capsys.readouterr().err
    for w in words:
        assert w in err, (w, err)


def test_a_file_that_is_no_parameter_set_is_named(tmp_path, capsys):
    bad = tmp_path / "bad.ssv"
    bad.write_text("<ssv:ParameterSet xmlns:ssv='http://ssp-standard.org/SSP1/SystemStructureParameterValues'/>")
    assert heli_cosim(["--parameters", str(bad), "--no-plots", "--quiet", "--stop-time", "1"]) == 2
    assert f"--parameters {bad}: not an SSP 1.0 parameter set" in capsys.readouterr().err
