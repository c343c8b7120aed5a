"""The default experiment (60 s at 1 ms) as whole processes, by the masters
installed here, alternating run by run (wall time of the process, from its
start to its exit):

- heli-cosim (native master, the default) and heli-cosim --master fmpy,
  each with --quiet --no-plots (it still writes the CSV, the summary and
  report.html);
- libcosim (libcosimpy, in .venv) flying dist/HeliClosedLoop.ssp to 60 s.

MasterSim and OMSimulator are not installed here.

    .venv/bin/python benches/masters.py [--runs 5] [--quick]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BIN = Path(sys.executable).parent
LIBCOSIM = """
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
log_output_level(CosimLogLevel.ERROR)
ex = CosimExecution.from_ssp_file({ssp!r}, step_size=1_000_000)
assert ex.simulate_until({stop} * 10**9)
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--stop-time", type=float, default=60.0)
    ap.add_argument("--quick", action="store_true", help="one short run of each, so that the harness never rots")
    a = ap.parse_args()
    if a.quick:
        a.runs, a.stop_time = 1, 2.0
    with tempfile.TemporaryDirectory() as out:
        cosim = [str(BIN / "heli-cosim"), "--stop-time", str(a.stop_time), "--quiet", "--no-plots", "--out", out]
        commands = {
            "heli-cosim (native master)": cosim,
            "heli-cosim --master fmpy": cosim + ["--master", "fmpy"],
            "libcosim (SSP, libcosimpy)": [
                sys.executable, "-c", LIBCOSIM.format(ssp=str(ROOT / "dist/HeliClosedLoop.ssp"), stop=a.stop_time)
            ],
        }
        walls: dict[str, list[float]] = {k: [] for k in commands}
        for _ in range(a.runs):
            for name, command in commands.items():
                t0 = time.perf_counter()
                subprocess.run(command, check=True, cwd=ROOT, stdout=subprocess.DEVNULL)
                walls[name].append(time.perf_counter() - t0)
    print(f"## The default experiment, {a.stop_time:g} s at 1 ms, as a whole process (median of {a.runs}, "
          "alternating; s)\n")
    print("| master | whole process |")
    print("| --- | --- |")
    for name, w in walls.items():
        print(f"| {name} | {statistics.median(w):.2f} ({min(w):.2f}–{max(w):.2f}) |")
    print()


if __name__ == "__main__":
    main()
