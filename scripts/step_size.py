"""How closely Co-Simulation follows the continuous path, by communication
step and by which direction of the coupling carries derivatives: the inputs
held over each step; the controller's inputs extrapolated from the plant's
output derivatives (`--input-derivatives 1`); the plant's inputs from the
controller's (`--plant-input-derivatives 1`); both. For each, the largest
share of the tolerance 5 cm + 3 % of ||p_e|| that ||p_CS - p_ME|| takes at
the 15 probe times of heli_cosim.agreement, against Model Exchange at RK45
rtol = atol = 1e-8, and the peak ||e_R|| after 1 s (Model Exchange's in the
table's head); then the same before the mass drop at 30 s (the probes up to
27 s, ||e_R|| from 1 s to 30 s), where rounding has not yet been amplified.
Prints the Markdown tables of docs/step_size.md.

    .venv/bin/python scripts/step_size.py [--controller dist/HeliController.fmu] [--plant dist/HeliPlant.fmu]
        [--steps 0.001 0.002 0.005 0.01 0.02]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

import heli_cosim
from heli_cosim.agreement import PROBE_TIMES, agreement
from heli_cosim.connections import Buses, load_side
from heli_cosim.cosim import run_cosim

ROOT = Path(__file__).resolve().parent.parent

#: (column head, controller input derivatives, plant input derivatives)
MODES = (
    ("held", 0, 0),
    ("controller inputs", 1, 0),
    ("plant inputs", 0, 1),
    ("both", 1, 1),
)


#: the default experiment's mass drop [s]: after it the altitude error grows
#: without bound, and with it any difference of rounding
MASS_DROP = 30.0


def peak_attitude_error(names: list[str], data: np.ndarray, after: float = 1.0, before: float = np.inf) -> float:
    """The largest ||e_R|| recorded from `after` on, before `before`."""
    t, e = data[:, names.index("t")], data[:, names.index("e_R_norm")]
    return float(np.max(e[(t >= after) & (t < before)]))


def print_table(rows: list[tuple[float, list[str]]]) -> None:
    head = [m[0] for m in MODES]
    print("| step | " + " | ".join(head) + " |")
    print("| --- |" + " --- |" * len(head))
    for step, cells in rows:
        print(f"| {step * 1000:g} ms | " + " | ".join(cells) + " |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--controller", default=str(ROOT / "dist/HeliController.fmu"))
    ap.add_argument("--plant", default=str(ROOT / "dist/HeliPlant.fmu"))
    ap.add_argument("--steps", type=float, nargs="+", default=[0.001, 0.002, 0.005, 0.01, 0.02])
    args = ap.parse_args()
    t0 = time.perf_counter()
    position = Buses.of_plant(load_side(args.plant, "plant")).measured.position
    reference = heli_cosim.run_model_exchange(
        args.controller, args.plant, stop_time=60.0, output_interval=0.01, rtol=1e-8, atol=1e-8
    )
    print(
        f"reference: Model Exchange, RK45 rtol = atol = 1e-8 ({time.perf_counter() - t0:.1f} s), "
        f"peak ||e_R|| after 1 s {peak_attitude_error(*reference):.4f}\n"
    )
    before_drop = tuple(t for t in PROBE_TIMES if t < MASS_DROP)
    whole: list[tuple[float, list[str]]] = []
    early: list[tuple[float, list[str]]] = []
    for step in args.steps:
        cells, early_cells = [], []
        for _, order, plant_order in MODES:
            # every probe time is a whole second, so a recorded point of every step that divides 0.01 s or 1 s
            interval = step if step > 0.01 else 0.01
            names, data = run_cosim(
                args.controller, args.plant, step=step, output_interval=interval,
                input_derivatives=order, plant_input_derivatives=plant_order,
            )  # fmt: skip
            share, t, distance = agreement(names, data, *reference, position).worst
            e_r = peak_attitude_error(names, data)
            cells.append(f"{share:.2f} ({distance * 100:.3g} cm at {t:g} s); e_R {e_r:.4f}")
            share, t, distance = agreement(names, data, *reference, position, times=before_drop).worst
            e_r = peak_attitude_error(names, data, before=MASS_DROP)
            early_cells.append(f"{share:.2f} ({distance * 100:.3g} cm at {t:g} s); e_R {e_r:.4f}")
        whole.append((step, cells))
        early.append((step, early_cells))
    print_table(whole)
    print(f"\nbefore the mass drop (probes up to {before_drop[-1]:g} s, ||e_R|| from 1 s to {MASS_DROP:g} s):\n")
    print_table(early)


if __name__ == "__main__":
    main()
