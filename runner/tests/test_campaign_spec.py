"""Campaign files: what they expand to, and every malformed file stopped before
any run with a message naming the file, the line and the key."""

import os
import textwrap

import numpy as np
import pytest

from heli_cosim.campaign.spec import CampaignError
from heli_cosim.campaign.toml_lines import key_lines
from heli_cosim.campaign.validate import load
from heli_cosim.cli import campaign as cli
from heli_cosim.parameters import parse_set
from heli_cosim.summary import metrics


@pytest.fixture
def write(tmp_path, md_files):
    """write(body) -> path of a campaign file naming the fake test FMUs of fakes.py."""
    controller, plant = md_files

    def make(body: str, fmus: bool = True) -> str:
        head = f'[fmus]\ncontroller = "{controller}"\nplant = "{plant}"\n\n' if fmus else ""
        path = tmp_path / "c.toml"
        path.write_text(head + textwrap.dedent(body))
        return str(path)

    return make


GOOD = """
    [experiment]
    stop_time = 12.0
    step = 0.002

    [parameters]
    "controller.gamma_f" = [0.02, 1.0, 2.0]
    controller.kappa_f_z = [2, 5]
    "plant.m" = { distribution = "normal", mean = 8.2, std = 0.3 }
    "controller.k_p" = { distribution = "log-uniform", low = 0.5, high = 2.0 }
    "controller.reference" = { distribution = "uniform", low = 1, high = 2 }
    "plant.mass_drop_fraction" = 0.0

    [sampling]
    samples = 4
    seed = 11

    [limits]
    e_R_peak_after_1s = 0.9
"""


def test_a_campaign_is_the_grid_times_the_samples(write):
    c = load(write(GOOD))
    assert c.n_runs == 3 * 2 * 4
    assert (c.experiment.stop, c.experiment.step) == (12.0, 0.002)
    runs = list(c.runs())
    assert [r.run_id for r in runs] == list(range(24))
    values = [dict(r.values) for r in runs]
    # grid axes in file order, the last fastest; the samples innermost
    assert [v["controller.gamma_f"] for v in values[::8]] == [0.02, 1.0, 2.0]
    assert [v["controller.kappa_f_z"] for v in values[:8:4]] == [2.0, 5.0]
    assert all(isinstance(v["controller.kappa_f_z"], float) for v in values)
    assert {v["plant.mass_drop_fraction"] for v in values} == {0.0}
    # every grid point flies the same draws (and seeds) of sample d
    for d in range(4):
        same = [(r.seed, v["plant.m"], v["controller.k_p"]) for r, v in zip(runs[d::4], values[d::4])]
        assert len(set(same)) == 1
    draws = [v["plant.m"] for v in values[:4]]
    assert len(set(draws)) == 4 and all(7.0 < m < 9.4 for m in draws)
    assert all(0.5 <= v["controller.k_p"] <= 2.0 for v in values)
    # an Integer drawn uniformly is an integer within [low, high]
    assert {type(v["controller.reference"]) for v in values} == {int}
    assert {v["controller.reference"] for v in values} <= {1, 2}


def test_draws_are_reproducible_from_the_campaign_seed(write):
    a = [r.values for r in load(write(GOOD)).runs()]
    b = [r.values for r in load(write(GOOD)).runs()]
    other = [r.values for r in load(write(GOOD.replace("seed = 11", "seed = 12"))).runs()]
    assert a == b
    assert a != other


def test_a_runs_settings_are_the_exact_values_as_set_strings(write):
    run = next(load(write(GOOD)).runs())
    specs = parse_set(run.specs())
    got = {f"{s.target}.{s.name}": s.raw for s in specs}
    for name, value in run.values:
        # repr round-trips a float exactly: the run heli-cosim flies is the same run
        assert type(value)(got[name]) == value


def test_the_metrics_and_limits_are_the_summary_metrics(write):
    c = load(write(GOOD))
    assert c.metrics == list(metrics(("T_m", "T_t", "a_s", "b_s")))
    assert c.limits == {"e_R_peak_after_1s": 0.9}
    kept = load(write(GOOD + '\n[metrics]\nkeep = ["p_e_rms_45_60", "finite"]\n'))
    assert kept.metrics == ["p_e_rms_45_60", "finite"]
    assert kept.maps == ["p_e_rms_45_60"]  # numeric metrics only


def test_key_lines_for_every_way_of_writing_a_key():
    text = textwrap.dedent(
        """\
        [parameters]
        "controller.gamma_f" = [1,
          2]
        controller . k_p = 1
        'plant.m' = 2   # comment
        [parameters.plant]
        m = 3
        [[x]]
        """
    )
    lines = key_lines(text)
    assert lines["parameters"] == 1
    assert lines["parameters.controller.gamma_f"] == 2
    assert lines["parameters.controller.k_p"] == 4
    assert lines["parameters.plant.m"] == 5  # the first place it is written
    assert lines["parameters.plant"] == 6
    assert lines["x"] == 8


BAD = [
    # (the file's body, the line the message names, words it must contain)
    ('[parameters]\n"controller.gama_f" = [1.0, 2.0]\n', 6, ["[parameters] controller.gama_f", "unknown parameter"]),
    ('[parameters]\n"plant.m" = { distribution = "gamma", low = 1, high = 2 }\n', 6, ["plant.m", "'gamma'"]),
    ('[parameters]\n"plant.m" = { distribution = "uniform", low = 2, high = 1 }\n', 6, ["plant.m", "above low"]),
    ('[parameters]\n"plant.m" = { distribution = "log-uniform", low = 0, high = 1 }\n', 6, ["must be > 0"]),
    ('[parameters]\n"plant.m" = { distribution = "normal", mean = 8 }\n', 6, ["'std' is missing"]),
    ('[parameters]\n"plant.m" = { distribution = "normal", mean = 8, std = 1, low = 2 }\n', 6, ["not low"]),
    ('[parameters]\n"controller.reference" = { distribution = "normal", mean = 1, std = 1 }\n', 6, ["Integer"]),
    ('[parameters]\n"plant.m" = { distribution = "normal", mean = 8.2, std = 0.3 }\n[sampling]\nsamples = -3\n',
     8, ["[sampling] samples", "-3", ">= 1"]),
    ('[parameters]\n"plant.m" = { distribution = "normal", mean = 8.2, std = 0.3 }\n', 6, ["'samples' is missing"]),
    ('[parameters]\n"plant.m" = [8.2]\n[sampling]\nsamples = 4\n', 8, ["no parameter is drawn at random"]),
    ('[parameters]\n"plant.m" = []\n', 6, ["empty grid"]),
    ('[parameters]\n"plant.m" = [8.2, 8.2]\n', 6, ["repeats"]),
    ('[parameters]\n"plant.m" = "heavy"\n', 6, ["expected a number"]),
    ('[parameters]\n"controller.reference" = 1.5\n', 6, ["not an integer"]),
    ('[parameters]\n"plant.p_x" = 1.0\n', 6, ["causality output"]),
    ("[parameters]\nm = 1\n[experiment]\nstop_time = -1.0\n", 8, ["[experiment] stop_time", "not after"]),
    ('[experiment]\ninterface = "cs"\n', 6, ["[experiment] interface", "'co-simulation'"]),
    ("[experiment]\nrtol = 1e-6\n", 6, ["rtol", "'model-exchange' only"]),
    ('[experiment]\ninterface = "model-exchange"\nstep = 0.01\n', 7, ["step", "co-simulation"]),
    ("[experiment]\ninput_derivatives = 1\n", 6,
     ["[experiment] input_derivatives", "order 1", 'maxOutputDerivativeOrder="0"', 'canInterpolateInputs="false"']),
    ("[experiment]\ninput_derivatives = 3\n", 6, ["[experiment] input_derivatives", "0 to 2"]),
    ("[experiment]\ninput_derivatives = 1.0\n", 6, ["[experiment] input_derivatives", "an integer"]),
    ('[experiment]\ninterface = "model-exchange"\ninput_derivatives = 0\n', 7, ["input_derivatives", "co-simulation"]),
    ("[experiment]\nstop_tim = 3.0\n", 6, ["[experiment] stop_tim", "unknown key"]),
    ("[experimnt]\nstop_time = 3.0\n", 5, ["[experimnt]", "unknown table"]),
    ('[metrics]\nkeep = ["p_e_rms_45_61"]\n', 6, ["[metrics] keep", "'p_e_rms_45_61'"]),
    ("[limits]\nfinite = 1\n", 6, ["[limits] finite", "not a numeric metric"]),
    ("[traces]\ninterval = 0.015\n", 6, ["[traces] interval", "multiple"]),
    ('[traces]\ninterval = 0.1\nvariables = ["p_e_q"]\n', 7, ["[traces] variables", "'p_e_q'"]),
    ("[parameters]\nm = = 1\n", None, ["not valid TOML", "line 6"]),
]


@pytest.mark.parametrize("body, line, words", BAD, ids=[b[0].split("\n")[1][:30] for b in BAD])
def test_a_malformed_campaign_names_file_line_and_key(write, body, line, words):
    path = write(body)
    with pytest.raises(CampaignError) as e:
        load(path)
    msg = str(e.value)
    assert msg.startswith(path), msg
    if line is not None:
        assert msg.startswith(f"{path}:{line}:"), msg
    for w in words:
        assert w in msg, (w, msg)


def test_a_missing_fmu_is_named(write, tmp_path):
    path = write('[fmus]\ncontroller = "nowhere.fmu"\nplant = "p.fmu"\n', fmus=False)
    with pytest.raises(CampaignError) as e:
        load(path)
    assert f"{path}:2: [fmus] controller: no such file: {tmp_path / 'nowhere.fmu'}" == str(e.value)


def test_the_command_stops_before_any_run(write, tmp_path, capsys):
    path = write('[parameters]\n"controller.gama_f" = [1.0, 2.0]\n')
    out = tmp_path / "out"
    assert cli.main([path, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert f"heli-campaign: error: {path}:6: [parameters] controller.gama_f: unknown parameter" in err
    assert not os.path.exists(out)  # nothing flown, nothing written


def test_the_command_checks_its_options(write, capsys):
    path = write("[parameters]\nm = 8.0\n")
    with pytest.raises(SystemExit) as e:
        cli.main([path, "--out", "x", "--scheduler", "tcp://127.0.0.1:1", "--workers", "2"])
    assert e.value.code == 2
    assert "--workers sizes the local cluster" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        cli.main([path, "--out", "x", "--chunk-size", "0"])
    assert "--chunk-size must be >= 1, got 0" in capsys.readouterr().err
    assert cli.main([path, "--out", "x", "--check"]) == 0
    assert "1 runs" in capsys.readouterr().out


def test_sample_seeds_differ_and_fit_in_a_signed_64_bit_column(write):
    c = load(write(GOOD))
    seeds = [c.draw_seed(d) for d in range(100)]
    assert len(set(seeds)) == 100
    assert all(0 <= s < 2**63 for s in seeds)
    assert np.array(seeds, dtype=np.int64).tolist() == seeds
