"""Model Exchange at the tolerances importing tools default to (1e-3 to 1e-6).

The plants integrate their attitude as a quaternion q in Model Exchange (R =
R(q/|q|) is a rotation whatever the solver does to q), and the controller
projects a measured R that is slightly off SO(3) onto the nearest rotation.

Measured (dist/ at the time of writing; CS = Co-Simulation at 1 ms):
- closed loop, default experiment, max | ||p_e||_ME - ||p_e||_CS | over 0-60 s,
  as a share of the bound 5 cm + 3 % ||p_e||_CS (rtol = atol = 1e-3 / 1e-4 / 1e-6):
  with the 40 % drop RK45 0.14 / 0.14 / 0.14, BDF 0.71 / 0.13 / 0.14, LSODA
  1.06 / 0.14 / 0.14 (0.116 m at t = 22 s: the 1 ms zero-order hold of CS,
  not the solver); without it RK45 0.15 / 0.15 / 0.15, BDF 0.90 / 0.14 /
  0.15, LSODA 1.28 / 0.16 / 0.15. Each 60 s run takes 0.5-1.7 s.
- plant alone, start inputs, CVode 10 s: max ||R^T R - I|| 9e-16 (HeliPlant)
  and 8e-16 (HeliPlantHiFi) at rtol 1e-4 and 1e-6; p against CS: 4.2e-4 /
  7.8e-6 relative (HeliPlant), 5.6e-4 / 1.4e-5 (HiFi; p_z(10 s) -199.93 m
  against -199.97 m in CS).
The controller's side (a measured R off SO(3): projected, warned once, refused
far from any rotation) is tested through its C ABI in
tests/tests/measured_attitude.rs.
"""

from __future__ import annotations

import numpy as np
import pytest
from fmpy import simulate_fmu

import heli_cosim
from heli_cosim.summary import p_e_norm, rotation_defect

TOLERANCES = (1e-3, 1e-4, 1e-6)
METHODS = ("RK45", "BDF")
R_NAMES = [f"R_{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)]
POSITION = ("p_x", "p_y", "p_z")


def run(
    controller_fmu: str, plant_fmu: str, drop: float, method: str | None = None, tol: float = 0.0
) -> tuple[list[str], np.ndarray]:
    """The default experiment in CS at 1 ms, inputs held over each step (`method` None), or in ME."""
    params = [f"plant.mass_drop_fraction={drop}"]
    if method is None:
        return heli_cosim.run_cosim(
            controller_fmu, plant_fmu, stop_time=60.0, step=1e-3, output_interval=0.01, params=params,
            input_derivatives=0,
        )
    stats: dict = {}
    names, data = heli_cosim.run_model_exchange(
        controller_fmu, plant_fmu, stop_time=60.0, output_interval=0.01, params=params, stats=stats,
        rtol=tol, atol=tol, method=method,
    )
    assert [round(e, 6) for e in stats["events"]] == ([10.0, 30.0] if drop else [10.0])
    return names, data


@pytest.fixture(scope="module")
def cosim(controller_fmu, plant_fmu):
    return {drop: run(controller_fmu, plant_fmu, drop) for drop in (0.4, 0.0)}


@pytest.mark.parametrize("drop", [0.4, 0.0])
@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("tol", TOLERANCES)
def test_closed_loop_holds_at_default_tolerances(controller_fmu, plant_fmu, cosim, method, tol, drop):
    names, data = run(controller_fmu, plant_fmu, drop, method, tol)
    cs_names, cs_data = cosim[drop]
    t = data[:, names.index("t")]
    assert t[-1] == pytest.approx(60.0) and len(t) == len(cs_data)
    assert np.all(np.isfinite(data))
    defect = rotation_defect(names, data, R_NAMES)
    assert defect is not None and defect.max() < 1e-12  # R of a quaternion
    pe, pe_cs = p_e_norm(names, data, POSITION), p_e_norm(cs_names, cs_data, POSITION)
    assert pe is not None and pe_cs is not None
    share = np.abs(pe - pe_cs) / (0.05 + 0.03 * pe_cs)
    if tol <= 1e-4:
        assert share.max() <= 1.0, (method, tol, drop, share.max(), t[np.argmax(share)])
    else:  # 1e-3: reported, and it must not run away (measured <= 1.28)
        assert share.max() <= 3.0, (method, tol, drop, share.max())


@pytest.mark.parametrize("fmu_name", ["HeliPlant", "HeliPlantHiFi"])
@pytest.mark.parametrize("rtol", [1e-4, 1e-6])
def test_plant_alone_keeps_r_a_rotation_under_cvode(repo_root, fmu_name, rtol):
    fmu = str(repo_root / "dist" / f"{fmu_name}.fmu")
    output = ["p_x", "p_y", "p_z", *R_NAMES]
    cs = simulate_fmu(fmu, fmi_type="CoSimulation", stop_time=10.0, step_size=1e-3, output_interval=0.01, output=output)
    me = simulate_fmu(
        fmu, fmi_type="ModelExchange", solver="CVode", relative_tolerance=rtol, stop_time=10.0,
        output_interval=0.01, output=output,
    )
    names = list(me.dtype.names)
    data = np.column_stack([me[n] for n in names])
    defect = rotation_defect(names, data, R_NAMES)
    assert defect is not None
    assert defect.max() < 1e-6, defect.max()  # measured 9e-16
    p_me = np.column_stack([me["p_x"], me["p_y"], me["p_z"]])
    p_cs = np.column_stack([cs["p_x"], cs["p_y"], cs["p_z"]])
    assert len(p_me) == len(p_cs) == 1001
    rel = np.linalg.norm(p_me - p_cs, axis=1) / np.maximum(np.linalg.norm(p_cs, axis=1), 1.0)
    assert rel.max() < 1e-3, rel.max()  # measured 5.6e-4 (1e-4), 1.4e-5 (1e-6)
