"""Wall time of the fmpy closed loop (heli-cosim's Co-Simulation loop) over the
default experiment, and the share of it spent inside the FMUs.

The share is measured as the issue asks, against the same loop with FMUs that
return at once: after instantiation, fmi2GetReal, fmi2SetReal and fmi2DoStep
of a second pair of instances are pointed at a native function that returns
fmi2OK and does nothing (x86-64 `xor eax, eax; ret`). fmpy's Python
wrappers, ctypes and libffi still run exactly as before, so the difference of
the two loops is the time the FMUs themselves take, caches and all (for FMI 3.0
FMUs: fmi3GetFloat64, fmi3SetFloat64 and fmi3DoStep; with input derivatives
also fmi2GetRealOutputDerivatives and fmi2SetRealInputDerivatives, or
fmi3GetOutputDerivatives). The two
loops fly side by side in one process, alternating every 250 steps, so both
see the same machine.

    .venv/bin/python benches/fmpy_closed_loop.py [--runs 3] [--stop-time 60] [--no-null]
        [--input-derivatives N] [--controller dist/HeliController.fmu] [--plant dist/HeliPlant.fmu]
"""

import argparse
import ctypes
import mmap
import platform
import statistics
import time
from pathlib import Path

from heli_cosim.cosim import (
    MAX_INPUT_DERIVATIVES,
    CsExperiment,
    CsLoop,
    Master,
    cosim_instances,
    experiment_times,
    input_derivative_order,
)
from heli_cosim.fmi import FmiVersion, Interface
from heli_cosim.instances import instance_pair
from heli_cosim.setup import prepare

ROOT = Path(__file__).resolve().parent.parent
#: the functions the loop calls every step, by FMI version
HOT = {
    FmiVersion.FMI2: (
        "fmi2GetReal", "fmi2SetReal", "fmi2DoStep", "fmi2GetRealOutputDerivatives", "fmi2SetRealInputDerivatives"
    ),
    FmiVersion.FMI3: ("fmi3GetFloat64", "fmi3SetFloat64", "fmi3DoStep", "fmi3GetOutputDerivatives"),
}


class ReturnsAtOnce:
    """A native function that returns 0 without touching its arguments."""

    def __init__(self):
        self.page = mmap.mmap(-1, mmap.PAGESIZE, prot=mmap.PROT_READ | mmap.PROT_WRITE | mmap.PROT_EXEC)
        self.page.write(bytes([0x31, 0xC0, 0xC3]))  # xor eax, eax; ret
        self.address = ctypes.addressof(ctypes.c_char.from_buffer(self.page))

    def stand_in_for(self, instance) -> None:
        """Point the hot FMI functions of an instance's fmpy FMU2Slave / FMU3Slave at
        this function, with the same prototypes (fmpy calls them through `_functions`)."""
        fmu = instance.fmu
        for name in HOT[instance.version]:
            real = fmu._functions[name]
            null = ctypes.CFUNCTYPE(real.restype, *real.argtypes)(self.address)
            null.argnames = real.argnames  # type: ignore[attr-defined]  # fmpy logs calls with it
            fmu._functions[name] = null


def run(setup, start, stop, step, order):
    """One CS run of heli-cosim's loop; returns (wall time of the loop, final p_z)."""
    with instance_pair(setup, Interface.CO_SIMULATION) as (ctrl, plant):
        t0 = time.perf_counter()
        experiment = CsExperiment(start, stop, step, 0.01, order, Master.FMPY)
        names, data = cosim_instances(ctrl, plant, setup, experiment)
        wall = time.perf_counter() - t0
    return wall, data[-1, names.index("p_z")]


SLICE = 250  # steps


def interleaved(setup, start, stop, step, order, null: ReturnsAtOnce):
    """The loop with the real FMUs and with FMUs that return at once, flown side
    by side in one process, alternating every SLICE steps (so both see the
    same drift of the machine). Returns the two loops' total times and the
    share of each slice pair's real time that the FMUs took."""
    cs = Interface.CO_SIMULATION
    with instance_pair(setup, cs) as real, instance_pair(setup, cs) as stand_in:
        null.stand_in_for(stand_in[0])
        null.stand_in_for(stand_in[1])
        loops = [
            CsLoop(*pair, setup, CsExperiment(start, stop, step, 0.01, order, Master.FMPY)) for pair in (real, stand_in)
        ]
        totals, shares, i = [0.0, 0.0], [], 0
        while not loops[0].done:
            took = [0.0, 0.0]
            for j in (i % 2, 1 - i % 2):  # alternate which goes first
                t0 = time.perf_counter()
                loops[j].run(SLICE)
                took[j] = time.perf_counter() - t0
            totals = [totals[0] + took[0], totals[1] + took[1]]
            shares.append((took[0] - took[1]) / took[0])
            i += 1
        return totals, shares


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--stop-time", type=float, default=60.0)
    ap.add_argument("--step", type=float, default=1e-3)
    ap.add_argument("--no-null", action="store_true", help="skip the loop against FMUs that return at once")
    ap.add_argument(
        "--input-derivatives", type=int, choices=range(MAX_INPUT_DERIVATIVES + 1), default=None,
        help="as heli-cosim's (default: the highest both FMUs declare)",
    )
    ap.add_argument("--controller", default=str(ROOT / "dist/HeliController.fmu"))
    ap.add_argument("--plant", default=str(ROOT / "dist/HeliPlant.fmu"))
    args = ap.parse_args()
    setup = prepare(args.controller, args.plant)
    start, stop, step = experiment_times(setup, 0.0, args.stop_time, args.step)
    order = input_derivative_order(setup, args.input_derivatives)
    null = None
    if not args.no_null:
        if platform.machine() not in ("x86_64", "AMD64"):
            print(f"no stand-in function for {platform.machine()}: measuring the real loop only")
        else:
            try:
                null = ReturnsAtOnce()
            except (OSError, ValueError) as e:  # e.g. a system that forbids executable mappings
                print(f"no executable page for the stand-in function ({e}): measuring the real loop only")
    walls = []
    p_z = float("nan")
    for _ in range(args.runs):
        wall, p_z = run(setup, start, stop, step, order)
        walls.append(wall)
    steps = round((stop - start) / step)
    med = statistics.median(walls)
    runs = f" [{', '.join(f'{w:.3f}' for w in walls)} s]" if len(walls) <= 7 else ""
    print(
        f"fmpy closed loop: {args.stop_time:g} s at {1 / args.step:g} Hz, input derivatives {order}: "
        f"median wall {med:.3f} s "
        f"over {args.runs} run(s){runs}, {med / steps * 1e6:.1f} us/step, "
        f"real-time factor {args.stop_time / med:.1f}x; final p_z = {p_z:.4f}"
    )
    if null is None:
        return
    real_total = null_total = 0.0
    shares = []
    for _ in range(args.runs):
        totals, pair_shares = interleaved(setup, start, stop, step, order, null)
        real_total, null_total = real_total + totals[0], null_total + totals[1]
        shares += pair_shares
    shares.sort()
    q = statistics.quantiles(shares, n=4) if len(shares) > 1 else [shares[0]] * 3
    n_steps = steps * args.runs
    print(
        f"interleaved with the same loop on FMUs that return at once ({len(shares)} slice pairs of {SLICE} steps): "
        f"{real_total / n_steps * 1e6:.2f} vs {null_total / n_steps * 1e6:.2f} us/step; "
        f"inside the FMUs {(real_total - null_total) / n_steps * 1e6:.2f} us/step, "
        f"{(real_total - null_total) / real_total * 100:.1f} % of the loop "
        f"(slice pairs: median {statistics.median(shares) * 100:.1f} %, quartiles {q[0] * 100:.1f}, {q[2] * 100:.1f})"
    )

if __name__ == "__main__":
    main()
