"""heli-campaign on a real Dask cluster and on the real FMUs.

- 16 short runs (10 s) through `--scheduler` against `dask scheduler` and two
  `dask worker` processes started here on 127.0.0.1; one worker is SIGKILLed
  while it flies a chunk, and the table still has every run once, equal field
  for field (bit for bit: Co-Simulation) to the same runs flown serially by
  heli-cosim.
- SIGINT, then --resume: only the missing runs are flown, the table equals the
  uninterrupted campaign's.
- A run that breaks is a row with status `broken` and why; traces are kept
  for the runs that flew.
- Model Exchange rows equal heli-cosim's Model Exchange runs (the same loop,
  deterministic).
- A campaign on the FMI 3.0 archives has the FMI 2.0 campaign's rows (and
  schema); the FMU's messages reach their instance in both versions.

Measured on the 2-core development machine: the module takes about 25 s.
"""

from __future__ import annotations

import json
import math
import os
import re
import signal
import socket
import subprocess
import sys
import tempfile
import textwrap
import time
import zipfile
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from heli_cosim.campaign.spec import spec_value
from heli_cosim.campaign.validate import load
from heli_cosim.cli.cosim import main as heli_cosim
from heli_cosim.summary import flat_metrics

BIN = Path(sys.executable).parent
#: what a rerun may change: when and where a run was flown
CIRCUMSTANCES = ("wall_time_s", "worker")


def campaign_file(path: Path, controller: str, plant: str, body: str) -> str:
    path.write_text(f'[fmus]\ncontroller = "{controller}"\nplant = "{plant}"\n' + textwrap.dedent(body))
    return str(path)


SIXTEEN = """
    [campaign]
    name = "sixteen"

    [experiment]
    stop_time = 10.0
    step = 0.001

    [parameters]
    "controller.gamma_f" = [0.02, 1.0]
    "plant.m" = { distribution = "normal", mean = 8.2, std = 0.3 }
    "controller.k_p" = { distribution = "uniform", low = 0.8, high = 1.2 }
    "plant.mass_drop_fraction" = 0.0

    [sampling]
    samples = 8
    seed = 7
"""


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def stop(p: subprocess.Popen) -> None:
    if p.poll() is None:
        p.kill()
    p.wait(timeout=30)


class Cluster:
    """`dask scheduler` and two `dask worker` processes (no nanny: the process
    is the worker, so SIGKILL kills it and nothing restarts it)."""

    def __init__(self, log_dir: Path):
        self.port = free_port()
        self.address = f"tcp://127.0.0.1:{self.port}"
        self.procs: list[subprocess.Popen] = []
        self.workers: dict[str, subprocess.Popen] = {}
        self.log_dir = log_dir

    def _start(self, name: str, args: list[str]) -> subprocess.Popen:
        log = open(self.log_dir / f"{name}.log", "w")
        p = subprocess.Popen([str(BIN / "dask"), *args], stdout=log, stderr=subprocess.STDOUT)
        self.procs.append(p)
        return p

    def start(self) -> None:
        from distributed import Client

        self._start("scheduler", ["scheduler", "--host", "127.0.0.1", "--port", str(self.port), "--no-dashboard"])
        for i in range(2):
            self._start(
                f"worker{i}",
                ["worker", self.address, "--nthreads", "1", "--no-nanny", "--no-dashboard", "--name", f"w{i}",
                 "--host", "127.0.0.1"],
            )
        with Client(self.address, timeout="30s") as client:
            client.wait_for_workers(2, timeout=60)
            by_name = {w["name"]: a for a, w in client.scheduler_info(n_workers=-1)["workers"].items()}
        self.workers = {by_name[f"w{i}"]: self.procs[1 + i] for i in range(2)}

    def close(self) -> None:
        for p in reversed(self.procs):
            stop(p)


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    c = Cluster(tmp_path_factory.mktemp("dask"))
    try:
        c.start()
        yield c
    finally:
        c.close()  # no dask process outlives the tests


@pytest.fixture(scope="module")
def sixteen(tmp_path_factory, controller_fmu, plant_fmu) -> str:
    return campaign_file(tmp_path_factory.mktemp("c") / "sixteen.toml", controller_fmu, plant_fmu, SIXTEEN)


def campaign(args: list[str], **kw) -> subprocess.Popen:
    """heli-campaign in its own session (so that its local cluster can be
    killed whole); figures are tested apart, faster (runner/tests)."""
    return subprocess.Popen(
        [str(BIN / "heli-campaign"), *args, "--no-plots"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        start_new_session=True, **kw,
    )


def campaign_taking_sigint(args: list[str]) -> subprocess.Popen:
    """heli-campaign as a terminal starts it, with Ctrl-C delivered: a child
    inherits an ignored SIGINT (a background job of a script, nohup), so the
    test's own disposition is a handler while it starts, which exec resets."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        return campaign(args)
    finally:
        signal.signal(signal.SIGINT, previous)


def finish(p: subprocess.Popen, timeout: float = 180) -> tuple[int, str, str]:
    try:
        out, err = p.communicate(timeout=timeout)
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
    return p.returncode, out, err


def rows(out_dir: Path) -> list[dict]:
    return pq.read_table(out_dir / "results.parquet").to_pylist()


def without_circumstances(table: list[dict]) -> list[dict]:
    return [{k: v for k, v in r.items() if k not in CIRCUMSTANCES} for r in table]


@pytest.fixture(scope="module")
def killed_worker_campaign(cluster, sixteen, tmp_path_factory):
    """The 16 runs through --scheduler, one worker SIGKILLed while it flies a
    chunk; by the fmpy master, whose runs last long enough to be caught in
    flight (the native one's take some 10 ms)."""
    from distributed import Client

    out = tmp_path_factory.mktemp("killed") / "out"
    args = [sixteen, "--out", str(out), "--scheduler", cluster.address, "--chunk-size", "1", "--master", "fmpy"]
    p = campaign(args)
    victim, proc = next(iter(cluster.workers.items()))
    killed_while_busy = False
    with Client(cluster.address, timeout="30s") as client:
        deadline = time.monotonic() + 120
        while p.poll() is None and time.monotonic() < deadline:
            if client.processing(workers=[victim]).get(victim):
                proc.send_signal(signal.SIGKILL)
                killed_while_busy = True
                break
            time.sleep(0.01)
    rc, stdout, stderr = finish(p)
    return rc, stdout, stderr, out, killed_while_busy, proc


def test_killed_worker_loses_no_run(killed_worker_campaign, cluster):
    rc, stdout, stderr, out, killed_while_busy, proc = killed_worker_campaign
    assert killed_while_busy, "the worker was never seen flying a chunk"
    assert proc.wait(timeout=10) == -signal.SIGKILL
    assert rc == 0, stderr
    table = rows(out)
    assert [r["run_id"] for r in table] == list(range(16))  # every run, each once
    assert {r["status"] for r in table} == {"ok"}
    survivor = next(a for a in cluster.workers if a != next(iter(cluster.workers)))
    assert {r["worker"] for r in table} <= set(cluster.workers)
    assert survivor in {r["worker"] for r in table}
    manifest = json.loads((out / "campaign.json").read_text())
    assert manifest["runs"] == 16 and manifest["sessions"][0]["scheduler"] == cluster.address
    assert set(manifest["fmus"]) == {"controller", "plant"}
    assert {"heli_cosim", "fmpy", "dask"} <= set(manifest["versions"])
    assert len(manifest["fmus"]["plant"]["sha256"]) == 64 and manifest["fmus"]["plant"]["guid"]


def test_rows_equal_heli_cosim_runs_bit_for_bit(killed_worker_campaign, sixteen, tmp_path):
    _, _, _, out, _, _ = killed_worker_campaign
    c = load(sixteen)
    names = [a.name for a in c.axes]
    for row in rows(out):
        sets = [arg for n in names for arg in ("--set", f"{n}={spec_value(row[n])}")]
        res = tmp_path / f"run{row['run_id']}"
        args = ["--controller", c.controller, "--plant", c.plant, "--stop-time", "10", "--step", "0.001"]
        assert heli_cosim([*args, *sets, "--no-plots", "--quiet", "--out", str(res)]) == 0
        expected = flat_metrics(json.loads((res / "summary.json").read_text()))
        got = {k: row[k] for k in expected}
        assert got == expected, row["run_id"]  # ==, not approx: the same floats


def test_the_native_master_flies_the_fmpy_masters_table(killed_worker_campaign, cluster, sixteen, tmp_path):
    """heli-campaign by default (the native master) against --master fmpy (the
    runner's Python loop, the reference): the same table, field for field,
    but for when and where each run was flown."""
    out = tmp_path / "out"
    rc, _, stderr = finish(campaign([sixteen, "--out", str(out), "--scheduler", cluster.address]))
    assert rc == 0, stderr
    assert without_circumstances(rows(out)) == without_circumstances(rows(killed_worker_campaign[3]))
    assert [s["master"] for s in json.loads((out / "campaign.json").read_text())["sessions"]] == ["native"]
    fmpy = json.loads((killed_worker_campaign[3] / "campaign.json").read_text())["sessions"]
    assert [s["master"] for s in fmpy] == ["fmpy"]


def test_resume_after_sigint_flies_only_the_missing_runs(killed_worker_campaign, sixteen, tmp_path):
    out = tmp_path / "out"
    parts = out / "parts"
    # the fmpy master, whose runs are long enough to be interrupted mid-campaign; the native one resumes
    p = campaign_taking_sigint([sixteen, "--out", str(out), "--workers", "1", "--chunk-size", "1", "--master", "fmpy"])
    deadline = time.monotonic() + 120
    while p.poll() is None and time.monotonic() < deadline:
        if parts.is_dir() and len(list(parts.glob("part-*.parquet"))) >= 2:
            p.send_signal(signal.SIGINT)
            break
        time.sleep(0.01)
    rc, _, stderr = finish(p)
    assert rc == 130, stderr
    assert "--resume" in stderr
    before = {f.name: pq.read_table(f).column("run_id").to_pylist() for f in parts.glob("part-*.parquet")}
    done = sorted(i for ids in before.values() for i in ids)
    assert 2 <= len(done) < 16
    assert not (out / "results.parquet").exists()

    rc, stdout, stderr = finish(campaign([sixteen, "--out", str(out), "--resume", "--workers", "1"]))
    assert rc == 0, stderr
    assert f"16 runs, {len(done)} already in {out}, {16 - len(done)} to run" in stdout
    after = {f.name: pq.read_table(f).column("run_id").to_pylist() for f in parts.glob("part-*.parquet")}
    assert {k: after[k] for k in before} == before  # the old parts untouched
    new = sorted(i for k, ids in after.items() if k not in before for i in ids)
    assert sorted(done + new) == list(range(16))  # the missing runs only, none twice
    uninterrupted = rows(killed_worker_campaign[3])
    assert without_circumstances(rows(out)) == without_circumstances(uninterrupted)
    # and a finished campaign is not flown again over itself
    rc, _, stderr = finish(campaign([sixteen, "--out", str(out), "--workers", "1"]))
    assert rc == 2 and "already holds a campaign" in stderr


BREAKS = """
    [experiment]
    stop_time = 10.0
    step = 0.001

    [parameters]
    "plant.turb_sigma" = [0.0, 40.0]
    "plant.turb_tau" = [1.0, 0.0]

    [metrics]
    keep = ["e_R_peak_after_1s", "p_e_rms_0_10"]

    [limits]
    e_R_peak_after_1s = 0.9

    [traces]
    interval = 0.5
    variables = ["e_R_norm", "gust_x"]
"""


@pytest.mark.parametrize("master", ["native", "fmpy"])
def test_a_broken_run_is_a_row_with_its_reason(cluster, controller_fmu, hifi_fmu, tmp_path, master):
    path = campaign_file(tmp_path / "breaks.toml", controller_fmu, hifi_fmu, BREAKS)
    args = [path, "--out", str(tmp_path / "out"), "--scheduler", cluster.address, "--master", master]
    rc, stdout, stderr = finish(campaign(args))
    assert rc == 3, stderr  # every run flown, some broken
    assert "heli-campaign: 3 of 4 runs broken" in stderr
    assert "4 of 4 runs in" in stdout and ": 1 ok, 3 broken" in stdout
    assert "why 3 runs broke:\n  2 x plant: fmi2SetReal: parameter turb_tau = 0 is invalid" in stdout
    by = {(r["plant.turb_sigma"], r["plant.turb_tau"]): r for r in rows(tmp_path / "out")}
    assert len(by) == 4
    calm = by[(0.0, 1.0)]
    assert calm["status"] == "ok" and calm["message"] == "" and calm["e_R_peak_after_1s"] < 0.1
    # gusts of 40 m/s: the attitude loop is driven to ||e_R|| -> 1
    gusty = by[(40.0, 1.0)]
    assert gusty["status"] == "broken"
    assert gusty["e_R_peak_after_1s"] >= 0.99  # its metrics are kept, and its reason names them
    assert gusty["message"] == f"e_R_peak_after_1s = {gusty['e_R_peak_after_1s']:.6g} >= 0.9 (limit)"
    # a gust correlation time of 0: the FMU refuses it, and its message is the row's
    for sigma in (0.0, 40.0):
        r = by[(sigma, 0.0)]
        assert r["status"] == "broken"
        assert "plant: fmi2SetReal: parameter turb_tau = 0 is invalid: must be finite and > 0" in r["message"]
        assert r["e_R_peak_after_1s"] is None
    # the traces of the runs that flew, every 0.5 s
    traces = pq.read_table(tmp_path / "out" / "traces.parquet").to_pylist()
    assert {t["run_id"] for t in traces} == {calm["run_id"], gusty["run_id"]}
    calm_trace = [t for t in traces if t["run_id"] == calm["run_id"]]
    assert [t["t"] for t in calm_trace] == [0.5 * k for k in range(21)]
    assert {t["gust_x"] for t in calm_trace} == {0.0}
    gusty_trace = [t for t in traces if t["run_id"] == gusty["run_id"]]
    assert max(t["e_R_norm"] for t in gusty_trace) > 0.5 and any(t["gust_x"] != 0.0 for t in gusty_trace)


MODEL_EXCHANGE = """
    [experiment]
    interface = "model-exchange"
    stop_time = 3.0
    rtol = 1e-6
    atol = 1e-6

    [parameters]
    "controller.gamma_f" = [0.02, 1.0]
"""


def test_model_exchange_rows_equal_heli_cosim(cluster, controller_fmu, plant_fmu, tmp_path):
    path = campaign_file(tmp_path / "me.toml", controller_fmu, plant_fmu, MODEL_EXCHANGE)
    rc, _, stderr = finish(campaign([path, "--out", str(tmp_path / "out"), "--scheduler", cluster.address]))
    assert rc == 0, stderr
    for row in rows(tmp_path / "out"):
        res = tmp_path / f"run{row['run_id']}"
        args = ["--controller", controller_fmu, "--plant", plant_fmu, "--interface", "model-exchange",
                "--stop-time", "3", "--rtol", "1e-6", "--atol", "1e-6"]
        sets = ["--set", f"controller.gamma_f={row['controller.gamma_f']!r}"]
        assert heli_cosim([*args, *sets, "--no-plots", "--quiet", "--out", str(res)]) == 0
        expected = flat_metrics(json.loads((res / "summary.json").read_text()))
        assert {k: row[k] for k in expected} == expected


@pytest.mark.parametrize("version, setter", [("2.0", "fmi2SetReal"), ("3.0", "fmi3SetFloat64")])
def test_each_instance_keeps_its_own_fmu_messages(fmi2_fmus, fmi3_fmus, version, setter):
    """fmpy's C log proxy has one logger per process (FMI 2.0), and fmpy gives
    every FMI 3.0 FMU the same NULL instanceEnvironment: the messages must still
    reach the instance that logged them (a row names the FMU that refused)."""
    from fmpy.fmi1 import FMICallException

    from heli_cosim.fmi import Interface
    from heli_cosim.instances import Instance
    from heli_cosim.setup import prepare

    fmus = fmi2_fmus if version == "2.0" else fmi3_fmus
    setup = prepare(fmus["HeliController"], fmus["HeliPlantHiFi"])
    c = Instance(setup.controller, Interface.CO_SIMULATION, echo_log=False)
    p = Instance(setup.plant, Interface.CO_SIMULATION, echo_log=False)
    try:
        for instance, side, name, value in ((p, setup.plant, "turb_tau", 0.0), (c, setup.controller, "k_R", math.nan)):
            var = side.by_name[name]
            with pytest.raises(FMICallException):
                instance.instance.set_values(var.type, [var.valueReference], [value])
        assert p.log.problems == [f"{setter}: parameter turb_tau = 0 is invalid: must be finite and > 0"]
        assert c.log.problems == [f"{setter}: value NaN for 'k_R' (vr 4) is not finite"]
    finally:
        p.close(terminate=False)
        c.close(terminate=False)

FMI3 = """
    [experiment]
    stop_time = 2.0
    step = 0.001
    input_derivatives = 0  # FMI 3.0 has none: both versions hold the inputs

    [parameters]
    "plant.turb_tau" = [1.0, 0.0]
    "plant.turb_seed" = [7, 8]
    "plant.turb_sigma" = 1.0
"""


def test_a_campaign_on_the_fmi3_fmus_has_the_fmi2_campaigns_rows(cluster, fmi2_fmus, fmi3_fmus, tmp_path):
    """The same model through FMI 3.0: Co-Simulation is bit-identical, so the
    rows are equal field for field; only the FMU's own message names the FMI
    3.0 function. One chunk in run order: the second run flies on the pair
    reset after the first, the third fails on a reset pair."""
    tables = {}
    for version, fmus in (("2.0", fmi2_fmus), ("3.0", fmi3_fmus)):
        path = campaign_file(tmp_path / f"fmi{version}.toml", fmus["HeliController"], fmus["HeliPlantHiFi"], FMI3)
        out = tmp_path / f"out{version}"
        rc, _, stderr = finish(campaign([path, "--out", str(out), "--scheduler", cluster.address, "--chunk-size", "4"]))
        assert rc == 3, stderr  # two runs broken
        tables[version] = pq.read_table(out / "results.parquet")
    assert tables["3.0"].schema == tables["2.0"].schema  # Float64/Int32 axes are the Real/Integer columns
    # other archives, so other SHA-256 columns; the rest equal
    fmi2, fmi3 = (
        [{k: v for k, v in r.items() if not k.endswith("_sha256")} for r in without_circumstances(t.to_pylist())]
        for t in (tables["2.0"], tables["3.0"])
    )
    assert [r["status"] for r in fmi3] == ["ok", "ok", "broken", "broken"]
    assert fmi3[0]["e_R_peak_after_1s"] != fmi3[1]["e_R_peak_after_1s"]  # the seeds fly different gusts
    refusal = "plant: fmi{}: parameter turb_tau = 0 is invalid: must be finite and > 0"
    for r2, r3 in zip(fmi2, fmi3):
        if r3["status"] == "broken":
            assert refusal.format("2SetReal") in r2["message"]
            assert refusal.format("3SetFloat64") in r3["message"]
            r2, r3 = ({k: v for k, v in r.items() if k != "message"} for r in (r2, r3))
        assert r3 == r2  # ==, not approx: the same floats

    # and the run flown on a reset pair is heli-cosim's run of the FMI 3.0 FMUs
    for row in fmi3[:2]:
        res = tmp_path / f"run{row['run_id']}"
        args = ["--controller", fmi3_fmus["HeliController"], "--plant", fmi3_fmus["HeliPlantHiFi"],
                "--stop-time", "2", "--step", "0.001", "--input-derivatives", "0",
                "--set", "plant.turb_tau=1.0", "--set", "plant.turb_sigma=1.0",
                "--set", f"plant.turb_seed={row['plant.turb_seed']}"]
        assert heli_cosim([*args, "--no-plots", "--quiet", "--out", str(res)]) == 0
        expected = flat_metrics(json.loads((res / "summary.json").read_text()))
        assert {k: row[k] for k in expected} == expected, row["run_id"]


FMI3_INTERMEDIATE = """
    [experiment]
    stop_time = 3.0
    step = 0.01
    input_derivatives = 1

    [parameters]
    "controller.gamma_f" = [0.02, 1.0]
"""


def test_an_fmi3_campaign_extrapolates_the_inputs_as_heli_cosim_does(cluster, fmi3_fmus, tmp_path):
    """Input derivatives 1 on the FMI 3.0 pair: each run's controller gets
    its inputs inside its steps (intermediate update), on a pair reset
    between runs; every row is heli-cosim's run of the same FMUs, bit for bit."""
    ctrl, plant = fmi3_fmus["HeliController"], fmi3_fmus["HeliPlant"]
    path = campaign_file(tmp_path / "fmi3.toml", ctrl, plant, FMI3_INTERMEDIATE)
    out = tmp_path / "out"
    rc, _, stderr = finish(campaign([path, "--out", str(out), "--scheduler", cluster.address, "--chunk-size", "2"]))
    assert rc == 0, stderr
    rows = pq.read_table(out / "results.parquet").to_pylist()
    assert [r["status"] for r in rows] == ["ok", "ok"]
    assert json.loads((out / "campaign.json").read_text())["input_derivatives"] == 1
    for row in rows:
        res = tmp_path / f"run{row['run_id']}"
        args = ["--controller", ctrl, "--plant", plant, "--stop-time", "3", "--step", "0.01",
                "--input-derivatives", "1", "--set", f"controller.gamma_f={row['controller.gamma_f']}"]
        assert heli_cosim([*args, "--no-plots", "--quiet", "--out", str(res)]) == 0
        expected = flat_metrics(json.loads((res / "summary.json").read_text()))
        assert {k: row[k] for k in expected} == expected, row["run_id"]


SHORT = """
    [experiment]
    stop_time = 1.0
    step = 0.001

    [parameters]
    "controller.gamma_f" = [0.02, 1.0]
"""


def test_a_file_planted_where_workers_kept_their_copies_is_not_flown(cluster, controller_fmu, plant_fmu, tmp_path):
    """Workers used to load `<tmp>/heli-campaign-<uid>/<sha256>/<name>` from
    whoever made it first; another FMU planted there must not be flown, and
    each row names the bytes flown, campaign.json's."""
    from heli_cosim.files import sha256_of

    sha = sha256_of(controller_fmu)
    planted = Path(tempfile.gettempdir()) / f"heli-campaign-{os.getuid()}" / sha / "HeliController.fmu"
    planted.parent.mkdir(parents=True, exist_ok=True)
    planted.write_bytes(Path(plant_fmu).read_bytes())
    try:
        path = campaign_file(tmp_path / "short.toml", controller_fmu, plant_fmu, SHORT)
        rc, _, stderr = finish(campaign([path, "--out", str(tmp_path / "out"), "--scheduler", cluster.address]))
        assert rc == 0, stderr
        table = rows(tmp_path / "out")
        assert [r["status"] for r in table] == ["ok", "ok"]
        manifest = json.loads((tmp_path / "out" / "campaign.json").read_text())
        assert manifest["fmus"]["controller"]["sha256"] == sha
        for role, fmu in (("controller", controller_fmu), ("plant", plant_fmu)):
            assert {r[f"{role}_sha256"] for r in table} == {manifest["fmus"][role]["sha256"]} == {sha256_of(fmu)}
        assert planted.read_bytes() == Path(plant_fmu).read_bytes()  # left alone, not flown
    finally:
        planted.unlink()


def test_a_campaign_whose_every_run_fails_to_instantiate_is_an_answer(cluster, controller_fmu, plant_fmu, tmp_path):
    """A plant whose modelDescription names another GUID than its binary: the
    FMU refuses every instantiation. The table and campaign.json are written,
    the summary says why, no figure is drawn, and the exit code is 3."""
    wrong = tmp_path / "WrongGuid.fmu"
    with zipfile.ZipFile(plant_fmu) as src, zipfile.ZipFile(wrong, "w", zipfile.ZIP_DEFLATED) as dst:
        for item in src.infolist():
            data = src.read(item)
            if item.filename == "modelDescription.xml":
                data = re.sub(rb'guid="[^"]*"', b'guid="{00000000-0000-0000-0000-000000000000}"', data, count=1)
            dst.writestr(item, data)
    path = campaign_file(tmp_path / "wrong.toml", controller_fmu, str(wrong), SHORT)
    out = tmp_path / "out"
    p = subprocess.Popen(
        [str(BIN / "heli-campaign"), path, "--out", str(out), "--scheduler", cluster.address],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
    )
    rc, stdout, stderr = finish(p)
    assert rc == 3, stderr
    assert "Traceback" not in stderr
    table = rows(out)
    assert [r["status"] for r in table] == ["broken", "broken"]
    assert all(r["message"].startswith("cannot load/instantiate plant FMU WrongGuid.fmu (FMI 2.0)") for r in table)
    assert all("the FMU said: " in r["message"] and "GUID" in r["message"] for r in table)
    assert (out / "campaign.json").is_file()
    assert ": 0 ok, 2 broken" in stdout
    assert f"why 2 runs broke:\n  2 x {table[0]['message']}" in stdout
    assert "no figures: no run has a value of the campaign's metrics (0 of 2 runs ok)" in stdout
    assert "heli-campaign: 2 of 2 runs broken" in stderr
