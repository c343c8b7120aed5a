"""How closely Co-Simulation follows the continuous path, by communication
step, with the controller's inputs held over each step (input derivatives 0)
and extrapolated from the plant's output derivatives (1, 2: as far as both
FMUs declare): the largest share of the tolerance 5 cm + 3 % of ||p_e|| that
||p_CS - p_ME|| takes at the 15 probe times of heli_cosim.agreement, against
Model Exchange at RK45 rtol = atol = 1e-8. Prints the Markdown table of
docs/step_size.md.

    .venv/bin/python scripts/step_size.py [--controller dist/HeliController.fmu] [--plant dist/HeliPlant.fmu]
        [--steps 0.001 0.002 0.005 0.01 0.02]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import heli_cosim
from heli_cosim.agreement import cosim_agreement
from heli_cosim.cosim import input_derivative_order
from heli_cosim.setup import prepare

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--controller", default=str(ROOT / "dist/HeliController.fmu"))
    ap.add_argument("--plant", default=str(ROOT / "dist/HeliPlant.fmu"))
    ap.add_argument("--steps", type=float, nargs="+", default=[0.001, 0.002, 0.005, 0.01, 0.02])
    args = ap.parse_args()
    highest = input_derivative_order(prepare(args.controller, args.plant))
    t0 = time.perf_counter()
    reference = heli_cosim.run_model_exchange(
        args.controller, args.plant, stop_time=60.0, output_interval=0.01, rtol=1e-8, atol=1e-8
    )
    print(f"reference: Model Exchange, RK45 rtol = atol = 1e-8 ({time.perf_counter() - t0:.1f} s)\n")
    orders = range(highest + 1)
    head = ["input derivatives 0 (held)"] + [f"input derivatives {k}" for k in orders if k]
    print("| step | " + " | ".join(head) + " |")
    print("| --- |" + " --- |" * len(head))
    for step in args.steps:
        cells = []
        for k in orders:
            share, t, distance = cosim_agreement(args.controller, args.plant, reference, step, k).worst
            cells.append(f"{share:.2f} ({distance * 100:.3g} cm at {t:g} s)")
        print(f"| {step * 1000:g} ms | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
