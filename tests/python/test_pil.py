"""Processor-in-the-loop: the controller firmware (heli-firmware) on QEMU's
Cortex-M7 flown by heli-pil against dist/HeliPlant.fmu, with both SSP
parameter sets, against the FMU pair flown by heli-cosim with the same
coupling (inputs held over each step); the board's faults.

Measured (60 s at 1 ms, both sets): positions equal to the CSV's 10
digits; |board - FMU| fed the same measurements at most 4.3e-13 N (T_m),
9.3e-13 N (T_t), 9.5e-14 rad (a_s, b_s), 7.1e-15 m (p_c), against the bound
of heli_cosim.pil.bound (docs/firmware.md): 7.7e-11, 3.9e-9, 5.5e-11,
4.4e-14; with the hover reference (no transcendental in the law) 0.
"""

from __future__ import annotations

import json
import shutil
import time
from pathlib import Path

import numpy as np
import pytest

from heli_cosim.agreement import agreement
from heli_cosim.cli.cosim import main as heli_cosim
from heli_cosim.cli.pil import FIRMWARE, INSN_COUNTER, PARAMS_TOOL
from heli_cosim.cli.pil import main as heli_pil
from heli_cosim.pil.bound import transcendental_bound

BUILD = "run scripts/build-firmware.sh first"
RELEASE = Path(FIRMWARE).parent  # the firmware and its test boards (examples/)
ACTUATORS = ("T_m", "T_t", "a_s", "b_s")


@pytest.fixture(scope="module")
def pil_tools(repo_root) -> dict[str, str]:
    """heli-pil's options for the firmware, the counter and pil-params as scripts/build-firmware.sh leaves them."""
    tools = {
        "--firmware": repo_root / FIRMWARE,
        "--insn-counter": repo_root / INSN_COUNTER,
        "--pil-params": repo_root / PARAMS_TOOL,
    }
    for path in tools.values():
        if not path.is_file():
            pytest.fail(f"{path} is missing: {BUILD}", pytrace=False)
    if shutil.which("qemu-system-arm") is None:
        pytest.fail("qemu-system-arm is missing: run scripts/setup.sh", pytrace=False)
    return {flag: str(path) for flag, path in tools.items()}


def options(tools: dict[str, str]) -> list[str]:
    return [x for flag, path in tools.items() for x in (flag, path)]


def read_csv(path: Path) -> tuple[list[str], np.ndarray]:
    with open(path) as f:
        names = f.readline().strip().split(",")
    return names, np.loadtxt(path, delimiter=",", skiprows=1)


def fly_pil(tools: dict[str, str], out: Path, *args: str) -> tuple[dict, list[str], np.ndarray]:
    assert heli_pil([*options(tools), *args, "--no-plots", "--quiet", "--out", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    return (summary, *read_csv(out / "closed_loop.csv"))


@pytest.fixture(scope="module", params=["paper", "mass_drop"])
def runs(request, pil_tools, ssp_file, tmp_path_factory):
    """The default experiment with one parameter set of the SSP: on the
    board (heli-pil) and as the FMU pair with its inputs held (heli-cosim)."""
    tmp = tmp_path_factory.mktemp(request.param)
    chosen = ["--ssp", ssp_file, "--parameter-set", request.param]
    pil = fly_pil(pil_tools, tmp / "pil", *chosen)
    held = ["--input-derivatives", "0", "--plant-input-derivatives", "0", "--no-plots", "--quiet"]
    assert heli_cosim([*chosen, *held, "--out", str(tmp / "fmus")]) == 0
    return request.param, pil, read_csv(tmp / "fmus" / "closed_loop.csv")


def test_the_board_flies_the_fmu_pairs_trajectory(runs):
    _, (summary, names, data), (fmu_names, fmu_data) = runs
    assert names == fmu_names and data.shape == fmu_data.shape
    assert summary["t_end"] == 60.0 and summary["finite"]
    # every recorded row (10 ms), 60 s: the position within 1e-6 m (the
    # CSV's 10 digits resolve 1e-8 m at 40 m)
    position = [names.index(c) for c in ("p_x", "p_y", "p_z")]
    distance = np.linalg.norm(data[:, position] - fmu_data[:, position], axis=1)
    assert distance.max() <= 1e-6
    # and the runner's oracle tolerance, 5 cm + 3 % of ||p_e||, with the FMU pair as the reference
    share, at, _ = agreement(names, data, fmu_names, fmu_data, position=("p_x", "p_y", "p_z")).worst
    assert share <= 1.0, f"{share} of the tolerance at t = {at}"


def test_the_boards_outputs_keep_the_bound_of_two_libms(runs):
    """The controller FMU fed the board's measurements: each actuator and
    the reference within heli_cosim.pil.bound, at every communication point."""
    name, (summary, names, data), _ = runs
    pil = summary["run"]["pil"]
    shadow = pil["shadow"]
    assert shadow["compared"] == pil["ticks"] >= 60_000
    params = {"paper": {}, "mass_drop": {"gamma_f": 0.2, "kappa_f_z": 5.0, "alpha_p": 2.0, "eps_f": 0.1}}[name]
    t_m = data[:, names.index("T_m")]
    expected = transcendental_bound(_gains(**params), 1, 60.0, (t_m.min(), t_m.max()))
    assert shadow["bound"] == pytest.approx(expected)
    for output, bound in expected.items():
        assert shadow["max_abs_difference"][output] <= bound, output
    assert shadow["within_bound"]
    # the transcendentals do differ: the comparison sees them
    assert max(shadow["max_abs_difference"][a] for a in ACTUATORS) > 0


def test_the_board_reports_its_figures(runs):
    _, (summary, _, _), _ = runs
    pil = summary["run"]["pil"]
    assert pil["firmware"].startswith("heli-firmware ")
    assert 0 < pil["flash_bytes"] <= 128 * 1024 and pil["static_ram_bytes"] + pil["stack_size_bytes"] <= 32 * 1024
    assert 0 < pil["stack_worst_bytes"] < pil["stack_size_bytes"]
    counted = pil["instructions_per_step"]
    assert counted["steps"] == 60_000  # every step, the two evaluations in initialization aside
    assert 0 < counted["median"] <= counted["p99"] <= counted["max"]


def test_without_a_transcendental_the_board_is_the_fmu_bit_for_bit(pil_tools, controller_fmu, plant_fmu, tmp_path):
    """Hover (reference 2): the law calls no exp, sin or cos, so the same
    IEEE arithmetic in the same order gives the same bits on the Cortex-M7."""
    summary, _, _ = fly_pil(
        pil_tools, tmp_path, "--controller", controller_fmu, "--plant", plant_fmu, "--stop-time", "10",
        "--set", "controller.reference=2", "--set", "controller.p_hover_x=5", "--insn-counter", "none",
    )
    shadow = summary["run"]["pil"]["shadow"]
    assert shadow["compared"] >= 10_000
    assert set(shadow["max_abs_difference"].values()) == {0.0}
    assert set(shadow["bound"].values()) == {0.0} and shadow["within_bound"]


def _gains(**changes: float) -> dict[str, float]:
    """The controller's start values (docs/model.md §4) with `changes`."""
    gains = dict(
        l_p=0.5, k_p=1.0, alpha_p=1.0, beta_p=4.0, k_R=8.0, k_omega=8.0, gamma_f=0.02, gamma_tau1=0.02,
        gamma_tau2=2.5, eps_f=0.02, eps_tau=0.02, kappa_f_x=2.0, kappa_f_y=2.0, kappa_f_z=2.0, filter_omega=40.0,
        filter_zeta=0.9, m=8.2, J_x=0.18, J_y=0.34, J_z=0.28, g=9.81, h_m=0.235, l_m=0.0, h_t=0.08, l_t=0.91,
        L_b=54.0, M_a=54.0, C_m=0.002785, D_m=4.289, C_t=0.003563, D_t=0.03687,
    )
    gains.update(changes)
    return gains


def fail_pil(tools, controller_fmu, plant_fmu, tmp_path, capsys, *args: str) -> tuple[int, str, float]:
    began = time.monotonic()
    code = heli_pil([
        *options(tools), "--controller", controller_fmu, "--plant", plant_fmu, "--stop-time", "1",
        "--no-plots", "--quiet", "--out", str(tmp_path), *args,
    ])
    return code, capsys.readouterr().err, time.monotonic() - began


def test_a_board_that_panics_ends_the_run_with_its_message(pil_tools, controller_fmu, plant_fmu, tmp_path, capsys,
                                                           repo_root):
    board = str(repo_root / RELEASE / "examples" / "panics")
    code, err, _ = fail_pil(pil_tools, controller_fmu, plant_fmu, tmp_path, capsys, "--firmware", board,
                            "--insn-counter", "none")
    assert code == 1
    assert "the board exited with status 1" in err
    assert "the test board's control step panics" in err and "panicked at examples/panics.rs" in err


def test_a_board_that_stops_answering_is_given_up(pil_tools, controller_fmu, plant_fmu, tmp_path, capsys,
                                                  repo_root):
    board = str(repo_root / RELEASE / "examples" / "hangs")
    code, err, took = fail_pil(pil_tools, controller_fmu, plant_fmu, tmp_path, capsys, "--firmware", board,
                               "--insn-counter", "none", "--board-timeout", "0.5")
    assert code == 1
    assert "the board stopped answering: no reply within 0.5 s (at t = 0 s)" in err
    assert took < 20


@pytest.mark.parametrize(
    "firmware, says",
    [
        ("dist/HeliPlant.fmu", "is not an ELF file"),
        ("target/release/pil-params", "is not a 32-bit little-endian ELF file"),
        ("no/such/firmware", "cannot read it"),
    ],
)
def test_a_wrong_firmware_is_refused_with_the_reason(pil_tools, controller_fmu, plant_fmu, tmp_path, capsys,
                                                     repo_root, firmware, says):
    code, err, _ = fail_pil(pil_tools, controller_fmu, plant_fmu, tmp_path, capsys, "--firmware",
                            str(repo_root / firmware))
    assert code == 1
    assert err.startswith("heli-pil: error: --firmware ") and says in err
