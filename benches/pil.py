"""The controller as firmware, processor-in-the-loop: for each SSP parameter
set, heli-pil's 60 s default experiment on the emulated Cortex-M7 against
dist/HeliPlant.fmu, --runs times: the firmware's flash and RAM (its link
map), the worst stack depth, the instructions per control step (every step
of the run: median, p99, max; exact, so one run gives them), the board's
largest difference from the controller FMU fed the same measurements
against its bound, and the wall time of the run (median). The issue's
targets: <= 8,000 instructions a step, flash <= 128 KiB, RAM <= 32 KiB, a
60 s run <= 10 s.

    .venv/bin/python benches/pil.py [--runs 3] [--quick]   (scripts/build-firmware.sh first)
"""

import argparse
import json
import statistics
import tempfile
from pathlib import Path

from heli_cosim.cli.pil import FIRMWARE, INSN_COUNTER, PARAMS_TOOL
from heli_cosim.cli.pil import main as heli_pil

ROOT = Path(__file__).resolve().parent.parent
ACTUATORS = ("T_m", "T_t", "a_s", "b_s")


def fly(parameter_set: str, stop: float, out: Path) -> dict:
    code = heli_pil([
        "--ssp", str(ROOT / "dist/HeliClosedLoop.ssp"), "--parameter-set", parameter_set,
        "--firmware", str(ROOT / FIRMWARE), "--insn-counter", str(ROOT / INSN_COUNTER),
        "--pil-params", str(ROOT / PARAMS_TOOL),
        "--stop-time", str(stop), "--no-plots", "--quiet", "--out", str(out),
    ])
    if code != 0:
        raise SystemExit(f"heli-pil failed ({code})")
    summary: dict = json.loads((out / "summary.json").read_text())
    return summary


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--runs", type=int, default=3)
    p.add_argument("--quick", action="store_true", help="one 5 s run of the paper's set (CI)")
    args = p.parse_args()
    sets, stop, runs = (("paper",), 5.0, 1) if args.quick else (("paper", "mass_drop"), 60.0, args.runs)
    with tempfile.TemporaryDirectory() as tmp:
        for name in sets:
            summaries = [fly(name, stop, Path(tmp) / f"{name}{k}") for k in range(runs)]
            pil = summaries[0]["run"]["pil"]
            steps = pil["instructions_per_step"]
            shadow = pil["shadow"]
            wall = statistics.median(s["wall_time_s"] for s in summaries)
            print(
                f"{name}: {stop:g} s at 1 kHz on the Cortex-M7: instructions per step median {steps['median']:.0f}, "
                f"p99 {steps['p99']:.0f}, max {steps['max']} over {steps['steps']} steps (target <= 8000); "
                f"flash {pil['flash_bytes']} B (<= 131072), RAM {pil['static_ram_bytes']} B static + stack "
                f"{pil['stack_size_bytes']} B of which {pil['stack_worst_bytes']} B used at worst (<= 32768 in all); "
                f"wall {wall:.2f} s (median of {runs}; target <= 10 s for 60 s)"
            )
            diff, bound = shadow["max_abs_difference"], shadow["bound"]
            print(
                f"{name}: |board - FMU| fed the same measurements: "
                + ", ".join(f"{a} {diff[a]:.1e} (bound {bound[a]:.1e})" for a in ACTUATORS)
                + f", p_c {max(diff[c] for c in ('p_c_x', 'p_c_y', 'p_c_z')):.1e} (bound {bound['p_c_x']:.1e})"
            )


if __name__ == "__main__":
    main()
