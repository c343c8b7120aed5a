"""Wall time of the fmpy closed loop (heli-cosim's Co-Simulation loop) over the
default experiment, to set beside the native C-ABI closed loop (`cargo bench
-p heli-benches --bench closed_loop`), which makes the same FMU calls with no
master overhead: their ratio is the FMUs' share of the fmpy run.

    .venv/bin/python benches/fmpy_closed_loop.py [--runs 3] [--stop-time 60]
"""

import argparse
import statistics
import time
from pathlib import Path

from heli_cosim import run_cosim

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--stop-time", type=float, default=60.0)
    ap.add_argument("--step", type=float, default=1e-3)
    args = ap.parse_args()
    walls = []
    for _ in range(args.runs):
        t0 = time.perf_counter()
        names, data = run_cosim(
            str(ROOT / "dist/HeliController.fmu"),
            str(ROOT / "dist/HeliPlant.fmu"),
            stop_time=args.stop_time,
            step=args.step,
            output_interval=0.01,
        )
        walls.append(time.perf_counter() - t0)
    steps = round(args.stop_time / args.step)
    med = statistics.median(walls)
    runs = ", ".join(f"{w:.3f}" for w in walls)
    print(
        f"fmpy closed loop: {args.stop_time:g} s at {1 / args.step:g} Hz: median wall {med:.3f} s "
        f"over {args.runs} run(s) [{runs} s], {med / steps * 1e6:.1f} us/step, "
        f"real-time factor {args.stop_time / med:.1f}x; final p_z = {data[-1, names.index('p_z')]:.4f}"
    )


if __name__ == "__main__":
    main()
