#!/usr/bin/env python3
"""The gain set to ship, from the tables of campaigns/mass_drop_gains.toml
(HeliPlant) and campaigns/mass_drop_gains_hifi.toml (HeliPlantHiFi): the rule
of docs/campaigns.md applied, and its tables printed as Markdown.

    .venv/bin/python scripts/choose_gains.py [--plant results/mass_drop_gains] \\
        [--hifi results/mass_drop_gains_hifi] [--figures docs]

With --figures: campaign_mass_drop_map.png (RMS ||p_e|| over 45-60 s with the
drop over gamma_f x alpha_p, both plants; x: broken or not sensible, by the
campaign's own map) and campaign_mass_drop_runs.png (the paper's and the
chosen set's runs, flown by heli_cosim.run_cosim).

A gain set is one point of the grid without the mass drop; it is flown with
the 40 % drop and without it. The rule, in order:
  1. sensible, with and without the drop: not broken, peak ||e_R|| after 1 s
     below 0.3, |a_s| and |b_s| at most FLAP_MAX and T_t above 0 over 15-60 s;
  2. holds the drop: RMS ||p_e|| over 45-60 s below 0.5 m;
  3. 1 and 2 on HeliPlantHiFi as well (HeliClosedLoopHiFi.ssp carries the set);
  4. the smallest RMS ||p_e|| over 15-60 s with the drop, the worse of the two
     plants; of sets that fly identically (a kappa_f_z that sigma_hat_z never
     reaches) the smallest kappa_f_z.
"""

from __future__ import annotations

import argparse
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow.parquet as pq

ROOT = Path(__file__).resolve().parents[1]
GAINS = ("controller.gamma_f", "controller.kappa_f_z", "controller.alpha_p", "controller.eps_f")
DROP = "plant.mass_drop_fraction"
#: the hi-fi plant's flapping limit (flap_max, docs/hifi.md) [rad]
FLAP_MAX = 0.35
E_R_MAX = 0.3
HOLD = 0.5
FLAPS = ("a_s_min_15_60", "a_s_max_15_60", "b_s_min_15_60", "b_s_max_15_60")


def pairs(out_dir: Path) -> dict[tuple[float, ...], dict[float, dict[str, Any]]]:
    by: dict[tuple[float, ...], dict[float, dict[str, Any]]] = defaultdict(dict)
    for r in pq.read_table(out_dir / "results.parquet").to_pylist():
        by[tuple(r[g] for g in GAINS)][r[DROP]] = r
    return by


def flap(r: dict[str, Any]) -> float:
    return max(abs(r[f]) for f in FLAPS)


def sensible(r: dict[str, Any]) -> bool:
    return (
        r["status"] == "ok" and r["e_R_peak_after_1s"] < E_R_MAX and flap(r) <= FLAP_MAX and r["T_t_min_15_60"] > 0
    )


def holds(pair: dict[float, dict[str, Any]]) -> bool:
    return all(sensible(r) for r in pair.values()) and pair[0.4]["p_e_rms_45_60"] < HOLD


def fmt(gains: tuple[float, ...]) -> str:
    return " | ".join(f"{g:g}" for g in gains)


def row(gains: tuple[float, ...], pair: dict[float, dict[str, Any]], label: str = "") -> str:
    d, n = pair[0.4], pair[0.0]

    def num(x: float | None, digits: int = 3) -> str:
        return "–" if x is None else f"{x:.{digits}f}"

    def worst(key: str, pick: Any = max) -> float | None:
        vals = [r[key] for r in (d, n) if r[key] is not None]
        return pick(vals) if vals else None

    flaps = [flap(r) for r in (d, n) if r["a_s_min_15_60"] is not None]
    broken = [
        f"{w}: {r['message'].split(';')[0][:48]}" for w, r in (("drop", d), ("no drop", n)) if r["status"] != "ok"
    ]
    return (
        f"| {label}{fmt(gains)} | {num(d['p_e_rms_15_60'])} | {num(n['p_e_rms_15_60'])} | {num(d['p_e_rms_45_60'])} "
        f"| {num(worst('e_R_peak_after_1s'))} | {num(max(flaps) if flaps else None)} "
        f"| {num(worst('T_t_min_15_60', min), 2)} | {'; '.join(broken) or 'ok'} |"
    )


HEAD = (
    "| γ_f | κ_f_z | α_p | ε_f | RMS ‖p_e‖ 15–60 s, drop [m] | the same, no drop [m] | RMS ‖p_e‖ 45–60 s, drop [m] "
    "| peak ‖e_R‖ after 1 s | max \\|a_s\\|, \\|b_s\\| 15–60 s [rad] | min T_t 15–60 s [N] | broken |\n"
    "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
)


def map_figure(path: Path, plant_dir: Path, hifi_dir: Path) -> None:
    """RMS ||p_e|| 45-60 s with the drop over gamma_f x alpha_p (kappa_f_z = 5),
    for eps_f = 0.02 (the paper's) and 0.1, on both plants."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from heli_cosim.campaign.figures import _columns, _map
    from heli_cosim.campaign.validate import load

    fig, panels = plt.subplots(2, 2, figsize=(10, 7.6), squeeze=False)
    for j, (name, out_dir, campaign) in enumerate(
        (("HeliPlant", plant_dir, "mass_drop_gains"), ("HeliPlantHiFi", hifi_dir, "mass_drop_gains_hifi"))
    ):
        c = load(str(ROOT / "campaigns" / f"{campaign}.toml"))
        axes = {a.name: a for a in c.axes}
        table = pq.read_table(out_dir / "results.parquet")
        cols = _columns(table)
        rows = table.to_pylist()
        bad = np.array([not sensible(r) for r in rows])
        for i, eps in enumerate((0.02, 0.1)):
            sel = (cols[DROP] == 0.4) & (cols["controller.kappa_f_z"] == 5.0) & (cols["controller.eps_f"] == eps)
            ax = panels[i][j]
            _map(ax, fig, cols, sel, bad, "p_e_rms_45_60", axes["controller.gamma_f"], axes["controller.alpha_p"])
            ax.set_title(f"{name}, ε_f = {eps:g}, κ_f_z = 5", fontsize=9)
    fig.suptitle("RMS ‖p_e‖ over 45–60 s after the 40 % mass drop [m] (x: broken, or flapping/‖e_R‖ not sensible)",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def runs_figure(path: Path) -> None:
    """The paper's and the chosen set's runs with the drop, on both plants."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    import heli_cosim

    chosen = ["controller.gamma_f=0.2", "controller.kappa_f_z=5", "controller.alpha_p=2", "controller.eps_f=0.1"]
    fig, ax = plt.subplots(3, 2, figsize=(11, 8), sharex=True)
    for j, plant in enumerate(("HeliPlant", "HeliPlantHiFi")):
        for label, params in (("paper", []), ("mass_drop", chosen)):
            names, data = heli_cosim.run_cosim(str(ROOT / "dist" / "HeliController.fmu"),
                                               str(ROOT / "dist" / f"{plant}.fmu"), params=params)
            c = {n: data[:, k] for k, n in enumerate(names)}
            pe = np.sqrt(c["p_e_x"] ** 2 + c["p_e_y"] ** 2 + c["p_e_z"] ** 2)
            ax[0][j].plot(c["t"], pe, label=label)
            ax[1][j].plot(c["t"], c["e_R_norm"], label=label)
            ax[2][j].plot(c["t"], c["b_s"], label=f"b_s, {label}")
        ax[0][j].set_title(f"{plant}, 40 % mass drop at 30 s", fontsize=10)
        ax[0][j].set_yscale("log")
        ax[0][j].set_ylabel("‖p_e‖ [m]")
        ax[1][j].set_yscale("log")
        ax[1][j].set_ylabel("‖e_R‖")
        ax[2][j].set_ylim(-0.4, 0.4)
        ax[2][j].set_ylabel("b_s [rad] (clipped to ±0.4)")
        ax[2][j].set_xlabel("t [s]")
        for a in ax[:, j]:
            a.grid(True, alpha=0.3)
            a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--plant", type=Path, default=ROOT / "results" / "mass_drop_gains")
    ap.add_argument("--hifi", type=Path, default=ROOT / "results" / "mass_drop_gains_hifi")
    ap.add_argument("--figures", type=Path, help="write the two figures into this directory")
    a = ap.parse_args()
    if a.figures is not None:
        map_figure(a.figures / "campaign_mass_drop_map.png", a.plant, a.hifi)
        runs_figure(a.figures / "campaign_mass_drop_runs.png")
    plant, hifi = pairs(a.plant), pairs(a.hifi)

    ok1 = {g for g, p in plant.items() if all(sensible(r) for r in p.values())}
    ok2 = {g for g in ok1 if plant[g][0.4]["p_e_rms_45_60"] < HOLD}
    ok3 = {g for g in ok2 if g in hifi and holds(hifi[g])}

    def score(g: tuple[float, ...]) -> tuple[float, float]:
        worst = max(plant[g][0.4]["p_e_rms_15_60"], hifi[g][0.4]["p_e_rms_15_60"] if g in hifi else 0.0)
        return (round(worst, 9), g[1])

    print(f"gain sets: {len(plant)} on HeliPlant ({len(hifi)} of them also on HeliPlantHiFi)\n")
    print(f"1. sensible with and without the drop on HeliPlant: {len(ok1)}")
    print(f"2. and hold the drop there: {len(ok2)}")
    print(f"3. and the same on HeliPlantHiFi: {len(ok3)}\n")

    print("### The ten best on HeliPlant after steps 1–2, and what HeliPlantHiFi makes of them\n")
    print("HeliPlant:\n")
    print(HEAD)
    best = sorted(ok2, key=lambda g: (round(plant[g][0.4]["p_e_rms_15_60"], 9), g[1]))[:10]
    for g in best:
        print(row(g, plant[g]))
    print("\nHeliPlantHiFi (the same sets, where flown):\n")
    print(HEAD)
    for g in best:
        if g in hifi:
            print(row(g, hifi[g]))

    print("\n### Step 3: the sets that hold the drop on both plants, by step 4\n")
    for name, table in (("HeliPlant", plant), ("HeliPlantHiFi", hifi)):
        print(f"{name}:\n")
        print(HEAD)
        for g in sorted(ok3, key=score):
            print(row(g, table[g]))
        print()
    if ok3:
        chosen = min(ok3, key=score)
        print("chosen: " + ", ".join(f"{n.split('.')[1]} = {v:g}" for n, v in zip(GAINS, chosen)))
    print("\n### The paper's gains and a first try (gamma_f = 1, kappa_f_z = 5)\n")
    print(HEAD.replace("| γ_f", "| plant | γ_f", 1).replace("| --- |", "| --- | --- |", 1))
    # the hi-fi campaign flies kappa_f_z >= 5; with gamma_f = 0.02 sigma_hat_z stays below 2 anyway
    for gains, hifi_gains in (((0.02, 2.0, 1.0, 0.02), (0.02, 5.0, 1.0, 0.02)), ((1.0, 5.0, 1.0, 0.02),) * 2):
        print(row(gains, plant[gains], "HeliPlant | "))
        print(row(hifi_gains, hifi[hifi_gains], "HeliPlantHiFi | "))


if __name__ == "__main__":
    main()
