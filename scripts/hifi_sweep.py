#!/usr/bin/env python3
"""HeliPlant vs HeliPlantHiFi under the unchanged controller, and how far each
hi-fi effect can go before the closed loop breaks (docs/hifi.md).

The default experiment (60 s at 1 ms, reference 1) WITHOUT the mass drop
(plant.mass_drop_fraction=0), through heli_cosim.run_cosim.

    .venv/bin/python scripts/hifi_sweep.py            # table, figure, sweeps
    .venv/bin/python scripts/hifi_sweep.py --compare  # table and figure only
    .venv/bin/python scripts/hifi_sweep.py --limits   # bisection of the limits only

"Broken" means any of: the run aborts (the controller refuses its inputs, e.g.
"attitude error singular" at ||e_R|| -> 1, or a non-finite state), peak
||e_R|| after 1 s >= BREAK_E_R, or max ||p_e|| over 15-60 s >= BREAK_P_E.
"""

from __future__ import annotations

import argparse
import sys
from multiprocessing import Pool
from pathlib import Path

import numpy as np

import heli_cosim
from heli_cosim.connections import Buses, load_side
from heli_cosim.summary import flat_metrics, summarize

ROOT = Path(__file__).resolve().parents[1]
CONTROLLER = str(ROOT / "dist" / "HeliController.fmu")
PLANT = str(ROOT / "dist" / "HeliPlant.fmu")
HIFI = str(ROOT / "dist" / "HeliPlantHiFi.fmu")
NO_DROP = ["plant.mass_drop_fraction=0"]
#: every hi-fi effect switched off: HeliPlant to round-off
ALL_OFF = [
    f"plant.{k}=0"
    for k in ("flap_tau_scale", "flap_max", "tau_T_m", "tau_T_t", "T_m_max", "T_t_max", "S_x", "S_y", "S_z")
]
BREAK_E_R = 0.9
BREAK_P_E = 5.0


def fly(plant: str, params: list[str], stop: float = 60.0):
    """(the runner's flat summary metrics, None) or (None, error message)."""
    try:
        names, data = heli_cosim.run_cosim(CONTROLLER, plant, stop_time=stop, params=NO_DROP + params)
    except Exception as e:  # the controller's fmi2Error, a non-finite state
        return None, str(e).splitlines()[0][:160]
    return (names, data, Buses.of_plant(load_side(plant, "plant"))), None


def metrics(run) -> dict:
    """The runner's summary metrics this study reports (heli_cosim.summary.metrics)."""
    m = flat_metrics(summarize(*run))
    return {
        "peak_e_R": m["e_R_peak_after_1s"],
        "rms_pe_15_30": m["p_e_rms_15_30"],
        "max_pe_15_30": m["p_e_max_15_30"],
        "rms_pe_45_60": m["p_e_rms_45_60"],
        "max_pe_45_60": m["p_e_max_45_60"],
        "max_pe_15_60": m["p_e_max_15_60"],
    }


def verdict(m: dict | None, err: str | None) -> str:
    if err is not None:
        return "aborts: " + err
    if m is None:
        return "aborts"
    if m["peak_e_R"] >= BREAK_E_R or m["max_pe_15_60"] >= BREAK_P_E:
        return "broken"
    return "stable"


def job(args):
    params = args
    c, err = fly(HIFI, params)
    m = metrics(c) if c is not None else None
    return params, m, verdict(m, err)


def compare(figure: Path) -> None:
    """Side-by-side table and figure: HeliPlant vs HeliPlantHiFi at its defaults."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    flown = {"HeliPlant": fly(PLANT, [])[0], "HeliPlantHiFi (defaults)": fly(HIFI, [])[0]}
    rows = {k: metrics(v) for k, v in flown.items()}
    runs = {k: {n: data[:, i] for i, n in enumerate(names)} for k, (names, data) in flown.items()}
    print("| plant | peak ‖e_R‖ after 1 s | RMS ‖p_e‖ 15–30 s [m] | max ‖p_e‖ 15–30 s [m] "
          "| RMS ‖p_e‖ 45–60 s [m] | max ‖p_e‖ 45–60 s [m] |")
    print("| --- | --- | --- | --- | --- | --- |")
    for k, m in rows.items():
        print(f"| {k} | {m['peak_e_R']:.4f} | {m['rms_pe_15_30']:.3f} | {m['max_pe_15_30']:.3f} "
              f"| {m['rms_pe_45_60']:.3f} | {m['max_pe_45_60']:.3f} |")
    fig, ax = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
    for k, c in runs.items():
        pe = np.sqrt(c["p_e_x"] ** 2 + c["p_e_y"] ** 2 + c["p_e_z"] ** 2)
        ax[0].plot(c["t"], pe, label=k)
        ax[1].plot(c["t"], c["e_R_norm"], label=k)
    ax[0].set_ylabel("‖p_e‖ [m]")
    ax[1].set_ylabel("‖e_R‖")
    ax[1].set_yscale("log")
    ax[1].set_xlabel("t [s]")
    for a in ax:
        a.grid(True, alpha=0.3)
        a.legend()
    ax[0].set_title("Unchanged controller, default experiment without mass drop")
    fig.tight_layout()
    fig.savefig(figure, dpi=120)
    print(f"\n(figure: {figure})")


#: (knob, values) swept one at a time from the hi-fi defaults (effects on)
SWEEPS: list[tuple[str, list[float]]] = [
    ("flap_tau_scale", [1, 2, 3, 4, 5, 6, 8, 10, 12, 16]),
    ("tau_T_m", [0.04, 0.1, 0.2, 0.3, 0.5, 0.75, 1.0, 1.5]),
    ("tau_T_t", [0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 1.0]),
    ("flap_max", [0.35, 0.2, 0.1, 0.05, 0.03, 0.02, 0.01]),
    ("T_m_max", [160, 120, 100, 95, 90, 85, 82]),
    ("T_t_max", [25, 15, 10, 8, 7.5, 7]),
    ("wind_x", [0, 2, 5, 8, 10, 12, 15, 20, 25, 30]),
    ("wind_y", [0, 2, 5, 8, 10, 12, 15, 20, 25, 30]),
    ("turb_sigma", [0.5, 1, 2, 3, 4, 6, 8]),
    ("latency", [0.001, 0.002, 0.005, 0.01, 0.02, 0.03, 0.05, 0.1]),
    ("noise_att", [0.001, 0.003, 0.01, 0.03, 0.1]),
    ("noise_omega", [0.01, 0.03, 0.1, 0.3, 1.0]),
    ("noise_p", [0.01, 0.03, 0.1, 0.3]),
    ("noise_v", [0.01, 0.03, 0.1, 0.3]),
]

#: each effect alone (everything else off)
ALONE = [
    ("flapping τ_e = 0.12 s, ±0.35 rad", ["plant.flap_tau_scale=1", "plant.flap_max=0.35"]),
    ("thrust lags 0.04 / 0.02 s", ["plant.tau_T_m=0.04", "plant.tau_T_t=0.02"]),
    ("thrust limits 160 / 25 N", ["plant.T_m_max=160", "plant.T_t_max=25"]),
    ("fuselage drag, no wind", ["plant.S_x=0.1", "plant.S_y=0.22", "plant.S_z=0.15"]),
]


def override(base: list[str], extra: list[str]) -> list[str]:
    keys = {e.split("=")[0] for e in extra}
    return [b for b in base if b.split("=")[0] not in keys] + extra


def sweeps(pool) -> None:
    print("\n### Each effect alone (all others off)\n")
    print("| effect | peak ‖e_R‖ | RMS ‖p_e‖ 15–30 | max ‖p_e‖ 15–30 | RMS ‖p_e‖ 45–60 | verdict |")
    print("| --- | --- | --- | --- | --- | --- |")
    res = pool.map(job, [override(ALL_OFF, p) for _, p in ALONE])
    for (label, _), (_, m, v) in zip(ALONE, res):
        if m is None:
            print(f"| {label} | – | – | – | – | {v} |")
        else:
            print(f"| {label} | {m['peak_e_R']:.4f} | {m['rms_pe_15_30']:.3f} | {m['max_pe_15_30']:.3f} "
                  f"| {m['rms_pe_45_60']:.3f} | {v} |")
    print("\n### One knob at a time from the hi-fi defaults\n")
    print("| knob | value | peak ‖e_R‖ | RMS ‖p_e‖ 15–30 | max ‖p_e‖ 15–60 | verdict |")
    print("| --- | --- | --- | --- | --- | --- |")
    jobs = [(k, v) for k, vals in SWEEPS for v in vals]
    res = pool.map(job, [[f"plant.{k}={v}"] for k, v in jobs])
    last = None
    for (k, v), (_, m, verdict_) in zip(jobs, res):
        if k != last:
            last = k
        if m is None:
            print(f"| {k} | {v} | – | – | – | {verdict_} |")
        else:
            print(f"| {k} | {v} | {m['peak_e_R']:.4f} | {m['rms_pe_15_30']:.3f} | {m['max_pe_15_60']:.3f} "
                  f"| {verdict_} |")
        sys.stdout.flush()


#: (knob, last stable, first broken) from the sweep above, refined by bisection
BRACKETS = [
    ("flap_tau_scale", 1.0, 2.0),
    ("tau_T_t", 0.1, 0.2),
    ("flap_max", 0.2, 0.1),
    ("T_m_max", 85.0, 82.0),
    ("T_t_max", 7.5, 7.0),
    ("wind_x", 10.0, 12.0),
    ("wind_y", 2.0, 5.0),
    ("turb_sigma", 2.0, 3.0),
    ("latency", 0.002, 0.005),
    ("noise_v", 0.1, 0.3),
]


#: the same, from the paper's plant with only that effect (or drag, for wind) on
ALONE_BRACKETS = [
    ("flap_tau_scale", 1.0, 16.0, ["plant.flap_max=0.35"]),
    ("latency", 0.002, 0.1, []),
    ("tau_T_t", 0.1, 1.0, []),
    ("wind_x", 10.0, 30.0, ["plant.S_x=0.1", "plant.S_y=0.22", "plant.S_z=0.15"]),
    ("wind_y", 2.0, 30.0, ["plant.S_x=0.1", "plant.S_y=0.22", "plant.S_z=0.15"]),
    ("turb_sigma", 2.0, 8.0, ["plant.S_x=0.1", "plant.S_y=0.22", "plant.S_z=0.15"]),
]


def bisect(bracket, iterations: int = 6):
    knob, ok, bad, *base = bracket
    base = override(ALL_OFF, base[0]) if base else []
    for _ in range(iterations):
        mid = 0.5 * (ok + bad)
        _, _, v = job(override(base, [f"plant.{knob}={mid}"]))
        if v == "stable":
            ok = mid
        else:
            bad = mid
    return knob, ok, bad


def limits(pool) -> None:
    print("\n### Limits (bisection, 6 steps, from the hi-fi defaults)\n")
    print("| knob | last stable | first broken |")
    print("| --- | --- | --- |")
    for knob, ok, bad in pool.map(bisect, BRACKETS):
        print(f"| {knob} | {ok:.4g} | {bad:.4g} |")
    print("\n### Limits with only that effect on (wind and gusts: with drag only)\n")
    print("| knob | last stable | first broken |")
    print("| --- | --- | --- |")
    for knob, ok, bad in pool.map(lambda_free_bisect, ALONE_BRACKETS):
        print(f"| {knob} | {ok:.4g} | {bad:.4g} |")


def lambda_free_bisect(bracket):
    return bisect(bracket, iterations=7)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--compare", action="store_true", help="table and figure only")
    ap.add_argument("--figure", default=str(ROOT / "docs" / "hifi_comparison.png"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--limits", action="store_true", help="only the bisection of the limits")
    a = ap.parse_args()
    if a.limits:
        with Pool(a.jobs) as pool:
            limits(pool)
        return
    compare(Path(a.figure))
    if not a.compare:
        with Pool(a.jobs) as pool:
            sweeps(pool)
            limits(pool)


if __name__ == "__main__":
    main()
