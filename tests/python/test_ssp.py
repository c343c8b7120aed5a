"""dist/HeliClosedLoop.ssp run by fmpy's SSP master and by libcosim (libcosimpy).

Both masters step differently from the runner (heli_cosim.run_cosim), which per
1 ms step does plant outputs(t) -> controller -> controller outputs(t) -> plant,
then steps both (no delay in either direction).

fmpy 0.3.32 (fmpy.ssp.simulation.simulate_ssp; note fmpy.ssp.simulate is a CLI
script that parses sys.argv on import, so it is not imported here):
- it initialises every connector value to 0.0 and ignores the FMUs' start
  values, so in the first doStep the controller gets R = 0 (all R_ij = 0) and
  refuses it with fmi2Error ("the measured R is not a rotation", docs/model.md §4:
  an error, never a NaN). This cannot be fixed in the SSD: SSP 1.0 connectors carry no
  start values and fmpy does not apply SSD ParameterBindings (the controller's
  gain sets bound there are heli-cosim's --ssp --parameter-set to apply;
  test_ssp_parameter_sets.py). The test seeds the connectors with the FMUs' own values after
  instantiation (a 15-line wrapper around fmpy's instantiate_fmu) and otherwise
  uses fmpy's master as is.
- its loop: controller steps with the plant outputs of t_k, the plant with the
  controller outputs read after the previous step (one-step delay plant-side);
  no exchange in Initialization Mode (the controller initialises from its start
  inputs). Rows are stamped with the time before the step (row i = values at
  t_i + h), and time is accumulated (19.999000000001 at the end).
  Measured vs runner over 20 s: max |dp| = 0.041 m (p_x), 1.4e-3 m in the
  first second; T_m 0.21 N. Wall ~5 s. Tolerance 0.1 m / 1 N.
libcosim (libcosimpy 0.0.6, fixed step 1 ms from the OSP annotation):
- Jacobi: all FMUs step from the previous step's outputs (one-step delay in the
  loop). A Python emulation of exactly that scheme on the same FMUs reproduces
  libcosim to 1.1e-11 (measured), so the only difference to the runner is the
  delay: max |dp| = 0.042 m (p_x), T_m 0.19 N, e_R_norm 4.8e-3 over 20 s. Wall ~0.6 s.
"""

from __future__ import annotations

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

import heli_cosim
from heli_cosim.cosim import initialize
from heli_cosim.fmi import Interface
from heli_cosim.instances import Instance

STOP = 20.0
H = 1e-3
EVERY = 10  # compare on the 0.01 s grid
P = ("p_x", "p_y", "p_z")
C = ("T_m", "e_R_norm")


@pytest.fixture(scope="module")
def cs_20s(controller_fmu, plant_fmu):
    names, data = heli_cosim.run_cosim(
        controller_fmu, plant_fmu, stop_time=STOP, step=H, output_interval=0.01, input_derivatives=0
    )
    return {n: data[:, i] for i, n in enumerate(names)}


# ---------------------------------------------------------------------------
# fmpy


def test_fmpy_stock_master_feeds_zero_attitude_and_controller_refuses(ssp_file, capfd):
    import fmpy.ssp.simulation as S

    with pytest.raises(FMICallException) as e:
        S.simulate_ssp(ssp_file, stop_time=0.01, step_size=H)
    assert "fmi2DoStep" in str(e.value)
    assert "is not a rotation" in capfd.readouterr().out  # the controller logged why


@pytest.fixture(scope="module")
def fmpy_ssp(ssp_file):
    import fmpy.ssp.simulation as S

    orig = S.instantiate_fmu
    seen = []

    def seeded(component, *args, **kwargs):
        orig(component, *args, **kwargs)
        seen.append(component)
        outs = {}
        for comp in seen:
            for con in comp.connectors:
                if con.kind == "output":
                    con.value = S.get_value(comp, con.name)
                    outs[con.name] = con.value
        for comp in seen:
            for con in comp.connectors:
                if con.kind == "input":
                    con.value = outs.get(con.name, S.get_value(comp, con.name))

    mp = pytest.MonkeyPatch()
    mp.setattr(S, "instantiate_fmu", seeded)
    try:
        return S.simulate_ssp(ssp_file, stop_time=STOP, step_size=H)
    finally:
        mp.undo()


def test_fmpy_ssp_agrees_with_runner(fmpy_ssp, cs_20s):
    r, cs = fmpy_ssp, cs_20s
    assert len(r) == int(round(STOP / H))
    k = np.round((r["time"] + H) / H).astype(int)  # row i holds the values at t_i + h
    assert k[-1] == int(round(STOP / H))
    sel = k % EVERY == 0
    idx = k[sel] // EVERY
    assert np.allclose(cs["t"][idx], k[sel] * H, atol=1e-9)
    for name in P:
        d = np.abs(r["plant." + name][sel] - cs[name][idx])
        assert d.max() < 0.1, (name, d.max())  # measured 0.041 m (p_x)
        assert d[idx <= 100].max() < 0.01  # first second, measured 1.4e-3 m
    d = np.abs(r["controller.T_m"][sel] - cs["T_m"][idx])
    assert d.max() < 1.0  # measured 0.21 N
    # the SSD's connections are applied: each row holds the values after the transfer
    for name in ("p_x", "R_23", "omega_z"):
        assert np.array_equal(r["controller." + name], r["plant." + name])
    for name in ("T_m", "T_t", "a_s", "b_s"):
        assert np.array_equal(r["plant." + name], r["controller." + name])


# ---------------------------------------------------------------------------
# libcosim


@pytest.fixture(scope="module")
def libcosim_run(ssp_file):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_ssp_file(ssp_file, step_size=int(round(H * 1e9)))
    obs = CosimObserver.create_last_value()
    assert ex.add_observer(obs)
    slaves = {s.name.decode(): s.index for s in ex.slave_infos()}
    assert set(slaves) == {"controller", "plant"}

    def vrs(role):
        return {v.name.decode(): v.reference for v in ex.slave_variables(slaves[role])}

    pv, cv = vrs("plant"), vrs("controller")
    rows = []
    for k in range(1, int(round(STOP / (H * EVERY))) + 1):
        assert ex.step(EVERY)
        rows.append(
            [k * H * EVERY]
            + list(obs.last_real_values(slaves["plant"], [pv[n] for n in P]))
            + list(obs.last_real_values(slaves["controller"], [cv[n] for n in C]))
        )
    assert ex.status().current_time == int(round(STOP * 1e9))
    return np.array(rows)


def _jacobi_emulation(controller_fmu, plant_fmu):
    """libcosim's fixed-step scheme on the same FMUs: initialise with one exchange
    (as the runner), then doStep both, read both outputs, transfer both."""
    setup = heli_cosim.prepare(controller_fmu, plant_fmu)
    ci = Instance(setup.controller, Interface.CO_SIMULATION)
    pi = Instance(setup.plant, Interface.CO_SIMULATION)
    try:
        c, p = ci.instance, pi.instance
        cp = initialize(c, p, setup, 0.0, STOP)
        cols = [setup.names.index(n) for n in P + C]
        rows = []
        for k in range(int(round(STOP / H))):
            c.do_step(k * H, H)
            p.do_step(k * H, H)
            # read both, then set both (each link: its source's outputs, then the target's inputs)
            to_ctrl, to_plant = cp.links
            yp = to_ctrl.outputs.get().copy()
            yc = to_plant.outputs.get().copy()
            to_ctrl.inputs.set(yp[to_ctrl.index])
            to_plant.inputs.set(yc[to_plant.index])
            if (k + 1) % EVERY == 0:
                rows.append(np.concatenate([[0.0], yc, yp])[cols])
        return np.array(rows)
    finally:
        pi.close(terminate=True)
        ci.close(terminate=True)


def test_libcosim_is_the_one_step_delayed_loop(libcosim_run, controller_fmu, plant_fmu):
    emu = _jacobi_emulation(controller_fmu, plant_fmu)
    d = np.abs(emu - libcosim_run[:, 1:]).max(axis=0)
    assert d.max() < 1e-9, d  # measured 1.1e-11


def test_libcosim_agrees_with_runner(libcosim_run, cs_20s):
    lc, cs = libcosim_run, cs_20s
    assert np.allclose(lc[:, 0], cs["t"][1:], atol=1e-9)
    limits = {"p_x": 0.1, "p_y": 0.1, "p_z": 0.1, "T_m": 1.0, "e_R_norm": 0.02}
    for j, name in enumerate(P + C):
        d = np.abs(lc[:, 1 + j] - cs[name][1:])
        # measured: p_x 0.042, p_y 0.023, p_z 0.012 m, T_m 0.19 N, e_R_norm 4.8e-3
        assert d.max() < limits[name], (name, d.max())
        assert d.max() > 0.0  # the delay is visible: it is not the runner's scheme


def test_libcosim_takes_the_first_parameter_set_paper(ssp_file):
    """The SSD binds paper then mass_drop to the controller; libcosim reads them
    as named alternatives and applies the first by default (SSP 1.0 itself
    would apply both in order, the later winning: docs/campaigns.md)."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_ssp_file(ssp_file, step_size=int(round(H * 1e9)))
    obs = CosimObserver.create_last_value()
    assert ex.add_observer(obs)
    slaves = {s.name.decode(): s.index for s in ex.slave_infos()}
    vr = {v.name.decode(): v.reference for v in ex.slave_variables(slaves["controller"])}
    assert ex.step(1)
    gains = ("gamma_f", "kappa_f_z", "alpha_p", "eps_f")
    got = dict(zip(gains, obs.last_real_values(slaves["controller"], [vr[g] for g in gains])))
    assert got == {"gamma_f": 0.02, "kappa_f_z": 2.0, "alpha_p": 1.0, "eps_f": 0.02}
