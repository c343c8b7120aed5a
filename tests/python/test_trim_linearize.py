"""heli-trim and heli-linearize on the real FMUs (fmpy, exact Jacobians).

Measured (dist/ at the time of writing):
- HeliPlant hover: T_m 80.0938 N, T_t 6.9067 N, a_s -0.00203, b_s -0.00741 rad,
  phi 0.09338, theta 0.00203 rad; residual 1.8e-15 in 4 Newton iterations.
- HeliPlantHiFi 5 / 10 m/s forward: residual 3.2e-15 / 3.1e-16.
- The trims flown 10 s in Co-Simulation (1 ms) without controller: max
  |dp| 1.4e-13 m (HeliPlant hover), 7.1e-12 / 1.4e-11 m (hi-fi 5 / 10 m/s);
  max Euler-angle change 3e-15, 1.6e-13, 7e-17 rad. Bounds 1 mm, 1e-4 rad.
- Closed loop at hover (HeliPlantHiFi defaults, sigma_hat 0): a complex pair
  crosses into the right half-plane at flap_tau_scale 1.1949 (docs/linear.md);
  the simulated bisection in docs/hifi.md: 1.141-1.156.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from fmpy import simulate_fmu
from scipy.io import loadmat

from heli_cosim import trim
from heli_cosim.cli.linearize import main as linearize_main
from heli_cosim.cli.trim import main as trim_main
from heli_cosim.linearize.closed_loop import closed_loop_at
from heli_cosim.linearize.reduction import tangent_maps
from heli_cosim.linearize.sweep import oscillatory_abscissa
from heli_cosim.operating_point import OperatingPoint

#: The simulated bisection of docs/hifi.md (× 0.120 s): last stable, first broken.
BISECTION = (1.141, 1.156)


@pytest.fixture(scope="module", params=["2.0", "3.0"], ids=["fmi2", "fmi3"])
def fmus(request, fmi2_fmus, fmi3_fmus) -> dict[str, str]:
    """The FMUs of one FMI version: each test here runs on dist/*.fmu and on dist/fmi3/*.fmu."""
    return fmi2_fmus if request.param == "2.0" else fmi3_fmus


# conftest's FMI 2.0 fixtures of these names, overridden by the version's archives
@pytest.fixture(scope="module")
def plant_fmu(fmus) -> str:
    return fmus["HeliPlant"]


@pytest.fixture(scope="module")
def hifi_fmu(fmus) -> str:
    return fmus["HeliPlantHiFi"]


@pytest.fixture(scope="module")
def controller_fmu(fmus) -> str:
    return fmus["HeliController"]


def test_hover_trim_of_heli_plant(plant_fmu, tmp_path):
    out = tmp_path / "hover.json"
    assert trim_main(["--plant", plant_fmu, "--out", str(out)]) == 0
    t = json.loads(out.read_text())
    assert t["residual"] <= 1e-10
    u, att = t["inputs"], t["attitude"]
    # The plant's starts (docs/model.md §3) are the level-attitude approximation: the tail rotor's
    # side force is balanced by a roll, and its lift reduces T_m.
    assert abs(u["T_m"] - 80.442) > 0.3 and abs(u["T_m"] - 80.0938) < 1e-3
    assert abs(u["T_t"] - 6.9067) < 1e-3
    assert abs(att["phi"] - 0.0934) < 1e-3 and abs(att["psi"]) == 0.0
    assert set(u) == {"T_m", "T_t", "a_s", "b_s"} and set(att) == {"phi", "theta", "psi"}


@pytest.mark.parametrize("speed", [5.0, 10.0])
def test_forward_flight_trims_of_the_hifi_plant(hifi_fmu, speed):
    t, plant = trim.trim_plant(hifi_fmu, trim.Flight((speed, 0.0, 0.0)))
    plant.close()
    assert t.residual <= 1e-10
    assert t.theta > 0.01, "the drag is balanced by tilting the thrust forward"
    # the rotor states sit on their commands
    assert abs(t.states["T_m_rotor"] - t.inputs["T_m"]) < 1e-9
    assert abs(t.states["a_flap"] - t.inputs["a_s"]) < 1e-12


def flown(fmu: str, t: trim.Trim, stop: float = 10.0) -> np.ndarray:
    """The trim as the CS initial condition (p0 = 0), flown `stop` s at 1 ms."""
    v = t.flight.velocity
    start = {
        "p0_x": 0.0, "p0_y": 0.0, "p0_z": 0.0, "v0_x": v[0], "v0_y": v[1], "v0_z": v[2],
        "phi0": t.phi, "theta0": t.theta, "psi0": t.psi, "mass_drop_fraction": 0.0, **t.inputs,
    }  # fmt: skip
    return simulate_fmu(
        fmu, fmi_type="CoSimulation", stop_time=stop, step_size=1e-3, output_interval=0.1,
        start_values=start, output=["p_x", "p_y", "p_z", "phi", "theta", "psi"],
    )  # fmt: skip


@pytest.mark.parametrize(("which", "speed"), [("plant", 0.0), ("hifi", 5.0), ("hifi", 10.0)])
def test_the_trim_flown_without_controller_stays_there(plant_fmu, hifi_fmu, which, speed):
    fmu = plant_fmu if which == "plant" else hifi_fmu
    t, plant = trim.trim_plant(fmu, trim.Flight((speed, 0.0, 0.0)))
    plant.close()
    r = flown(fmu, t)
    drift = np.sqrt((r["p_x"] - speed * r["time"]) ** 2 + r["p_y"] ** 2 + r["p_z"] ** 2)
    assert r["time"][-1] == pytest.approx(10.0)
    assert np.max(drift) < 1e-3, np.max(drift)
    for name, value in (("phi", t.phi), ("theta", t.theta), ("psi", t.psi)):
        assert np.max(np.abs(r[name] - value)) < 1e-4, name


def test_an_unreachable_speed_is_a_clear_error(hifi_fmu, capsys):
    assert trim_main(["--plant", hifi_fmu, "--forward", "40", "--climb", "2"]) == 3
    err = capsys.readouterr().err
    assert "no trim" in err and "T_m_max" in err


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--velocity", "1,2"], "--velocity"),
        (["--velocity", "1,2,3", "--forward", "2"], "--velocity"),
        (["--forward", "nan"], "--forward"),
        (["--set", "flap_tau_scale"], "--set"),
        (["--set", "no_such_parameter=1"], "no_such_parameter"),
        (["--plant", "no/such.fmu"], "--plant"),
    ],
)
def test_bad_options_exit_non_zero_naming_the_option(plant_fmu, argv, message, capsys):
    assert trim_main(["--plant", plant_fmu, *argv]) != 0
    assert message in capsys.readouterr().err


def test_a_plant_without_directional_derivatives_is_refused(controller_fmu, capsys):
    assert trim_main(["--plant", controller_fmu]) != 0
    err = capsys.readouterr().err
    assert err.startswith("heli-trim: error: --plant: ") and controller_fmu in err


def test_linearisation_is_minimal_and_written(hifi_fmu, tmp_path):
    npz, mat = tmp_path / "lin.npz", tmp_path / "lin.mat"
    argv = ["--plant", hifi_fmu, "--forward", "10", "--npz", str(npz), "--mat", str(mat)]
    assert linearize_main(argv) == 0
    z = np.load(npz)
    states = list(z["states"])
    assert states[6:9] == ["dtheta_x", "dtheta_y", "dtheta_z"] and len(states) == 16
    assert z["A"].shape == (16, 16) and z["B"].shape == (16, 13) and z["C"].shape[1] == 16
    # the full FMU-state matrix has the quaternion norm mode at -1/s besides
    full = np.sort_complex(np.linalg.eigvals(z["A_fmu"]))
    reduced = np.sort_complex(np.linalg.eigvals(z["A"]))
    assert np.min(np.abs(full + 1.0)) < 1e-9 and np.min(np.abs(reduced + 1.0)) > 1e-3
    # in forward flight the drag damps surge, sway and heave: -rho S_i V / m (x), / 2m (y, z)
    rho, m, v = 1.225, 8.2, 10.0
    for rate in (rho * 0.1 * v / m, rho * 0.22 * v / (2 * m), rho * 0.15 * v / (2 * m)):
        assert np.min(np.abs(reduced.real + rate)) < 0.02 * rate
    assert np.allclose(loadmat(mat)["A"], z["A"])


def test_reduction_maps_are_inverse():
    q0 = trim.quaternion_of_euler(0.3, -0.2, 1.1)
    e, p = tangent_maps(q0)
    assert np.allclose(p @ e, np.eye(3), atol=1e-15)
    assert np.allclose(p @ q0, 0.0, atol=1e-15), "the norm direction is discarded"


@pytest.fixture(scope="module")
def closed_loop_abscissa(hifi_fmu, controller_fmu):
    def abscissa(scale: float) -> float:
        loop, xp, xc, residual = closed_loop_at(
            controller_fmu, hifi_fmu, {"flap_tau_scale": scale}, [0.0, 0.0, 0.0]
        )
        with loop:
            assert residual <= 1e-10
            a, _, _, _ = loop.jacobian(xp, xc)
        return oscillatory_abscissa(np.linalg.eigvals(a))

    return abscissa


def test_closed_loop_predicts_the_flapping_limit_within_five_percent(closed_loop_abscissa):
    # Stable at the defaults, unstable beyond; the crossing by bisection.
    assert closed_loop_abscissa(1.0) < 0
    lo, hi = 1.0, 1.5
    assert closed_loop_abscissa(hi) > 0
    for _ in range(7):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if closed_loop_abscissa(mid) < 0 else (lo, mid)
    crossing = 0.5 * (lo + hi)
    simulated = 0.5 * (BISECTION[0] + BISECTION[1])
    assert abs(crossing - simulated) / simulated < 0.05, crossing
    assert math.isclose(crossing, 1.1949, abs_tol=5e-3)


def test_directional_derivatives_are_declared_as_the_model_description_says(plant_fmu, controller_fmu):
    # FMI 3.0 spells it providesDirectionalDerivatives, which fmpy does not read
    with OperatingPoint(plant_fmu, "plant") as plant:
        assert plant.provides_directional_derivative
    with OperatingPoint(controller_fmu, "controller") as ctrl:
        assert ctrl.provides_directional_derivative
        dx = ctrl.directional_derivative(["der(filter_x1_x)"], ["filter_x2_x"], [1.0])
        assert dx.tolist() == [1.0]  # der(x1) = x2
        # An FMU that does not declare them is refused by name, before any call.
        ctrl.provides_directional_derivative = False
        with pytest.raises(trim.RunnerError, match=f"controller FMU {controller_fmu} does not provide directional"):
            ctrl.directional_derivative(ctrl.derivative_names, ctrl.state_names[:1], [1.0])


def test_me_instance_reports_missing_variables(plant_fmu):
    with OperatingPoint(plant_fmu, "plant") as plant, pytest.raises(trim.RunnerError, match="no variable 'nope'"):
        plant.vrs(["nope"])


def _trim_and_linearisation(fmus: dict[str, str], out) -> tuple[list[dict], dict[str, np.ndarray]]:
    """heli-trim's JSON of HeliPlant in hover and of HeliPlantHiFi climbing at 1 m/s, 10 m/s
    forward on heading 0.3 rad, and heli-linearize's arrays of HeliPlantHiFi at 10 m/s with
    the closed loop at hover."""
    trims = []
    for name, flight in (("HeliPlant", []), ("HeliPlantHiFi", ["--forward", "10", "--heading", "0.3", "--climb", "1"])):
        json_path = out / f"{name}.json"
        assert trim_main(["--plant", fmus[name], *flight, "--out", str(json_path)]) == 0
        t = json.loads(json_path.read_text())
        assert t.pop("plant") == fmus[name]
        trims.append(t)
    npz = out / "lin.npz"
    argv = ["--plant", fmus["HeliPlantHiFi"], "--controller", fmus["HeliController"], "--forward", "10"]
    assert linearize_main([*argv, "--closed-loop", "--npz", str(npz)]) == 0
    with np.load(npz) as z:
        return trims, {k: z[k] for k in z.files}


def test_fmi3_trims_and_linearisations_are_fmi2s_bit_for_bit(fmi2_fmus, fmi3_fmus, tmp_path):
    # the same Rust model behind both ABIs: every trim value (JSON's repr of the float64), every
    # matrix entry (its bytes) and the closed loop's A are the same, not only close
    (tmp_path / "2").mkdir()
    (tmp_path / "3").mkdir()
    trims2, arrays2 = _trim_and_linearisation(fmi2_fmus, tmp_path / "2")
    trims3, arrays3 = _trim_and_linearisation(fmi3_fmus, tmp_path / "3")
    assert trims3 == trims2
    assert trims2[1]["residual"] <= 1e-10 and trims2[1]["attitude"]["psi"] == 0.3
    assert set(arrays3) == set(arrays2) and "A_closed_loop" in arrays2
    for key, a2 in arrays2.items():
        a3 = arrays3[key]
        assert a3.dtype == a2.dtype and a3.shape == a2.shape, key
        assert a3.tobytes() == a2.tobytes(), key
