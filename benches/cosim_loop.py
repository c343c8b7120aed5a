"""heli-cosim's Co-Simulation loop (60 s at 1 ms, recorded every 10 ms) by
either master, against the FMUs alone, in one sitting:

- floor:        the native loop, the fmpy loop and the floor (benches/examples/
                cosim_floor.rs: a native master that records nothing and makes
                the same FMI calls, the FMUs alone) for the FMI 2.0 pair, inputs
                held, the controller's extrapolated, and both ways (the
                default); the three alternate run by run.
                Medians, and the native loop over the floor.
- intermediate: the FMI 3.0 pair at 10 ms with its inputs extrapolated inside
                both FMUs' steps (the intermediate update) against the
                same pair held, both loops flown side by side in one process in
                alternating slices of 250 steps (so both see the same drift of
                the machine): the ratio of their totals, by master.
- me:           Model Exchange (scipy's RK45 at rtol = atol = 1e-8, the same 60 s):
                the right-hand side by either master (one native call an
                evaluation against the fmpy master's ten ctypes calls), its time
                per evaluation and the whole run, alternating.
- process:      the default experiment as whole processes, alternating run by run
                (from start to exit): heli-cosim by either master (--quiet
                --no-plots: it still writes the CSV, the summary and
                report.html), and libcosim (libcosimpy, in .venv) flying
                dist/HeliClosedLoop.ssp. MasterSim and OMSimulator are not
                installed here.
- share:        the time inside the FMUs: the loop beside the same loop on FMUs
                whose hot functions return at once (x86-64 `xor eax, eax; ret`:
                the master's own work is all that is left), interleaved the same
                way; the FMUs' share of the loop, by master.

    .venv/bin/python benches/cosim_loop.py [floor|intermediate|me|process|share|all] [--runs 5] [--stop-time 60]
        [--quick]
"""

from __future__ import annotations

import argparse
import ctypes
import mmap
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from heli_cosim.cosim import (
    CsExperiment,
    CsLoop,
    Master,
    cs_plan,
    input_derivative_order,
    intermediate_inputs,
    plant_input_derivative_order,
)
from heli_cosim.fmi import FmuInstance, Interface
from heli_cosim.instances import instance_pair
from heli_cosim.native import functions as native_functions
from heli_cosim.setup import Setup, prepare

ROOT = Path(__file__).resolve().parent.parent
FMI2 = (str(ROOT / "dist/HeliController.fmu"), str(ROOT / "dist/HeliPlant.fmu"))
FMI3 = (str(ROOT / "dist/fmi3/HeliController.fmu"), str(ROOT / "dist/fmi3/HeliPlant.fmu"))
FLOOR = ROOT / "target/release/examples/cosim_floor"
SLICE = 250  # steps
#: (label, controller input derivatives, plant input derivatives)
COUPLINGS = (("held", 0, 0), ("controller's inputs", 1, 0), ("both ways (the default)", 1, 1))
LIBCOSIM = """
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
log_output_level(CosimLogLevel.ERROR)
ex = CosimExecution.from_ssp_file({ssp!r}, step_size=1_000_000)
assert ex.simulate_until({stop} * 10**9)
"""


class ReturnsAtOnce:
    """A native function that returns 0 without touching its arguments."""

    def __init__(self) -> None:
        self.page = mmap.mmap(-1, mmap.PAGESIZE, prot=mmap.PROT_READ | mmap.PROT_WRITE | mmap.PROT_EXEC)
        self.page.write(bytes([0x31, 0xC0, 0xC3]))  # xor eax, eax; ret
        self.address = ctypes.addressof(ctypes.c_char.from_buffer(self.page))

    def stand_in_for(self, instance: FmuInstance) -> None:
        """Point the FMI functions the loop calls of an instance's fmpy FMU2Slave /
        FMU3Slave (those the native master takes, `c_functions`) at this
        function, with the same prototypes (both masters call through `_functions`)."""
        fmu = instance.fmu
        taken = instance.c_functions(native_functions(instance))
        assert taken is not None, "an fmpy instance"
        for name in taken[1]:
            real = fmu._functions[name]
            null = ctypes.CFUNCTYPE(real.restype, *real.argtypes)(self.address)
            null.argnames = real.argnames  # type: ignore[attr-defined]  # fmpy logs calls with it
            fmu._functions[name] = null


def median(xs: list[float]) -> float:
    return statistics.median(xs)


def spread(xs: list[float], scale: float = 1e3, digits: int = 1) -> str:
    return f"{median(xs) * scale:.{digits}f} ({min(xs) * scale:.{digits}f}–{max(xs) * scale:.{digits}f})"


class Flight:
    """A pair instantiated for `master` and its loop, ready to run in pieces;
    with `stand_in`, on FMUs whose hot functions return at once."""

    def __init__(
        self,
        setup: Setup,
        step: float,
        stop: float,
        orders: tuple[int, int],
        master: Master,
        stand_in: ReturnsAtOnce | None = None,
    ):
        order, plant_order = orders
        experiment = CsExperiment(0.0, stop, step, 0.01, order, master, plant_order)
        plan = cs_plan(setup, experiment)
        self.intermediate = intermediate_inputs(plan, master)  # (controller's, plant's)
        self._pair = instance_pair(setup, Interface.CO_SIMULATION, False, self.intermediate)
        self.ctrl, self.plant = self._pair.__enter__()
        if stand_in is not None:
            stand_in.stand_in_for(self.ctrl)
            stand_in.stand_in_for(self.plant)
        self.loop = CsLoop(self.ctrl, self.plant, setup, experiment, intermediate=self.intermediate, plan=plan)

    def close(self) -> None:
        self._pair.__exit__(None, None, None)


def loop_time(setup: Setup, step: float, stop: float, orders: tuple[int, int], master: Master) -> tuple[float, float]:
    """One run of the loop on a fresh pair: (wall time of the stepping, final p_z)."""
    f = Flight(setup, step, stop, orders, master)
    try:
        t0 = time.perf_counter()
        f.loop.run(f.loop.grid.n_steps)
        names, data = f.loop.finish()
        return time.perf_counter() - t0, float(data[-1, names.index("p_z")])
    finally:
        f.close()


def floor(*args: object) -> list[str]:
    """One run of benches/examples/cosim_floor.rs with `args`; its line, split."""
    return subprocess.run([str(FLOOR), *map(str, args)], check=True, capture_output=True, text=True).stdout.split()


def floor_time(step: float, stop: float, orders: tuple[int, int]) -> tuple[float, float]:
    out = floor("--version", 2, "--step", step, "--stop", stop, "--order", orders[0], "--plant-order", orders[1])
    return float(out[1]) / 1e3, float(out[3])


def build_floor() -> None:
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "benches", "--example", "cosim_floor"], check=True,
                   cwd=ROOT)


def bench_floor(runs: int, stop: float) -> None:
    build_floor()
    setup = prepare(*FMI2)
    print(f"## heli-cosim's loop against the FMUs alone: FMI 2.0 pair, {stop:g} s at 1 ms, recorded every 10 ms "
          f"(median of {runs}, alternating; ms)\n")
    print("| inputs | native loop | fmpy loop | floor: the FMUs alone, same calls | native / floor | fmpy / floor |")
    print("| --- | --- | --- | --- | --- | --- |")
    for label, *orders in COUPLINGS:
        both = (orders[0], orders[1])
        times: dict[str, list[float]] = {"native": [], "fmpy": [], "floor": []}
        finals: set[float] = set()
        for _ in range(runs):
            for key in times:
                if key == "floor":
                    wall, p_z = floor_time(0.001, stop, both)
                else:
                    wall, p_z = loop_time(setup, 0.001, stop, both, Master(key))
                times[key].append(wall)
                finals.add(round(p_z, 6))
        n, f, fl = (median(times[k]) for k in ("native", "fmpy", "floor"))
        print(f"| {label} | {spread(times['native'])} | {spread(times['fmpy'])} | {spread(times['floor'])} "
              f"| **{n / fl:.2f}** | {f / fl:.2f} |")
        assert len(finals) == 1, f"{label}: the three loops end apart: p_z {sorted(finals)}"
    print()


def interleaved(flights: list[Flight]) -> tuple[list[float], list[float]]:
    """Both loops in alternating slices of SLICE steps; (totals, per slice pair: time[0] / time[1])."""
    totals, ratios, i = [0.0, 0.0], [], 0
    while not flights[0].loop.done:
        took = [0.0, 0.0]
        for j in (i % 2, 1 - i % 2):  # alternate which goes first
            t0 = time.perf_counter()
            flights[j].loop.run(SLICE)
            took[j] = time.perf_counter() - t0
        totals = [totals[0] + took[0], totals[1] + took[1]]
        ratios.append(took[0] / took[1])
        i += 1
    return totals, ratios


def bench_intermediate(runs: int, stop: float) -> None:
    build_floor()
    setup = prepare(*FMI3)
    order = input_derivative_order(setup)
    plant_order = plant_input_derivative_order(setup, controller_order=order)
    print(f"## FMI 3.0 pair at 10 ms, {stop:g} s: the intermediate update (input extrapolation {order} to the "
          f"controller, {plant_order} to the plant) against the inputs held, interleaved in slices of {SLICE} steps "
          f"({runs} runs; ms per run)\n")
    print("| master | intermediate update of | intermediate update | held | ratio of totals "
          "| slice pairs: median (quartiles) |")
    print("| --- | --- | --- | --- | --- | --- |")
    # both FMUs' inputs (heli-cosim's default), and the controller's alone
    sides = ((plant_order, "both"), (0, "the controller"))
    for master in Master:
        for plants, which in sides:
            totals: list[list[float]] = [[], []]
            ratios: list[float] = []
            for _ in range(runs):
                flights = [Flight(setup, 0.01, stop, o, master) for o in ((order, plants), (0, 0))]
                try:
                    t, r = interleaved(flights)
                finally:
                    for f in flights:
                        f.close()
                totals[0].append(t[0])
                totals[1].append(t[1])
                ratios += r
            q = statistics.quantiles(ratios, n=4) if len(ratios) > 1 else [ratios[0]] * 3
            print(f"| {master.value} | {which} | {spread(totals[0])} | {spread(totals[1])} "
                  f"| **{sum(totals[0]) / sum(totals[1]):.2f}** | {median(ratios):.2f} ({q[0]:.2f}–{q[2]:.2f}) |")
    # the FMUs alone: every callback answered with the inputs of the communication point (the same sets)
    for plants, which in sides:
        pairs = [floor("--version", 3, "--step", 0.01, "--stop", stop, "--every", 1, "--order", order,
                       "--plant-order", plants, "--against-order", 0) for _ in range(runs)]
        alone = [[float(p[1]) / 1e3 for p in pairs], [float(p[5]) / 1e3 for p in pairs]]
        print(f"| floor: the FMUs alone, the same calls (the callbacks set the inputs held) | {which} "
              f"| {spread(alone[0])} | {spread(alone[1])} | **{sum(alone[0]) / sum(alone[1]):.2f}** | |")
    print()


def bench_me(runs: int, stop: float) -> None:
    from heli_cosim import modelexchange

    setup = prepare(*FMI2)
    rhs = modelexchange.Loop.rhs
    spent = [0.0]

    def timed(self: modelexchange.Loop, t: float, x: Any) -> Any:
        t0 = time.perf_counter()
        try:
            return rhs(self, t, x)
        finally:
            spent[0] += time.perf_counter() - t0

    modelexchange.run_model_exchange(FMI2[0], FMI2[1], 0.1, 0.01, setup=setup)  # scipy imported, caches warm
    modelexchange.Loop.rhs = timed  # type: ignore[method-assign]
    walls: dict[Master, list[float]] = {m: [] for m in Master}
    in_rhs: dict[Master, list[float]] = {m: [] for m in Master}
    n_rhs = 0
    try:
        for _ in range(runs):
            for master in Master:
                spent[0] = 0.0
                stats: dict[str, Any] = {}
                t0 = time.perf_counter()
                modelexchange.run_model_exchange(
                    FMI2[0], FMI2[1], stop, 0.01, rtol=1e-8, atol=1e-8, setup=setup, stats=stats, master=master
                )
                walls[master].append(time.perf_counter() - t0)
                in_rhs[master].append(spent[0])
                n_rhs = stats["rhs_evaluations"]
    finally:
        modelexchange.Loop.rhs = rhs  # type: ignore[method-assign]
    print(f"## Model Exchange, FMI 2.0 pair, {stop:g} s, RK45 rtol = atol = 1e-8: {n_rhs} right-hand sides "
          f"(median of {runs}, alternating)\n")
    print("| master | whole run, s | in the right-hand side, s | µs an evaluation |")
    print("| --- | --- | --- | --- |")
    for master in Master:
        print(f"| {master.value} | {spread(walls[master], 1, 3)} | {spread(in_rhs[master], 1, 3)} "
              f"| {median(in_rhs[master]) / n_rhs * 1e6:.2f} |")
    fmpy, native = (median(in_rhs[m]) for m in (Master.FMPY, Master.NATIVE))
    print(f"\nright-hand side fmpy / native: {fmpy / native:.1f}; whole run: "
          f"{median(walls[Master.FMPY]) / median(walls[Master.NATIVE]):.2f}\n")


def bench_process(runs: int, stop: float) -> None:
    bin_dir = Path(sys.executable).parent
    with tempfile.TemporaryDirectory() as out:
        cosim = [str(bin_dir / "heli-cosim"), "--stop-time", str(stop), "--quiet", "--no-plots", "--out", out]
        commands = {
            "heli-cosim (native master)": cosim,
            "heli-cosim --master fmpy": cosim + ["--master", "fmpy"],
            "libcosim (SSP, libcosimpy)": [
                sys.executable, "-c", LIBCOSIM.format(ssp=str(ROOT / "dist/HeliClosedLoop.ssp"), stop=stop)
            ],
        }
        walls: dict[str, list[float]] = {k: [] for k in commands}
        for _ in range(runs):
            for name, command in commands.items():
                t0 = time.perf_counter()
                subprocess.run(command, check=True, cwd=ROOT, stdout=subprocess.DEVNULL)
                walls[name].append(time.perf_counter() - t0)
    print(f"## The default experiment, {stop:g} s at 1 ms, as a whole process (median of {runs}, alternating; s)\n")
    print("| master | whole process |")
    print("| --- | --- |")
    for name, w in walls.items():
        print(f"| {name} | {spread(w, 1, 2)} |")
    print()


def bench_share(runs: int, stop: float) -> None:
    if platform.machine() not in ("x86_64", "AMD64"):
        print(f"share: no stand-in function for {platform.machine()}\n")
        return
    try:
        null = ReturnsAtOnce()
    except (OSError, ValueError) as e:  # e.g. a system that forbids executable mappings
        print(f"share: no executable page for the stand-in function ({e})\n")
        return
    setup = prepare(*FMI2)
    print(f"## The FMUs' share of the loop: FMI 2.0 pair, {stop:g} s at 1 ms, against the same loop on FMUs that "
          f"return at once, interleaved ({runs} runs; µs per step)\n")
    print("| master | inputs | loop | master alone | inside the FMUs | the FMUs' share | loop / FMUs |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    steps = round(stop / 0.001)
    for master in Master:
        for label, *orders in COUPLINGS:
            real_total = null_total = 0.0
            for _ in range(runs):
                both = (orders[0], orders[1])
                flights = [Flight(setup, 0.001, stop, both, master, stand_in) for stand_in in (None, null)]
                try:
                    (real, stand_in), _ = interleaved(flights)
                finally:
                    for f in flights:
                        f.close()
                real_total, null_total = real_total + real, null_total + stand_in
            per = 1e6 / (steps * runs)
            inside = real_total - null_total
            print(f"| {master.value} | {label} | {real_total * per:.2f} | {null_total * per:.2f} | {inside * per:.2f} "
                  f"| {100 * inside / real_total:.1f} % | {real_total / inside:.2f} |")
    print()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    benches: dict[str, Any] = {
        "floor": bench_floor, "intermediate": bench_intermediate, "me": bench_me, "process": bench_process,
        "share": bench_share,
    }
    ap.add_argument("what", nargs="?", default="all", choices=[*benches, "all"])
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--stop-time", type=float, default=60.0)
    ap.add_argument("--quick", action="store_true", help="one short run of each, so that the harness never rots")
    a = ap.parse_args()
    if a.quick:
        a.runs, a.stop_time = 1, 2.0
    for name, bench in benches.items():
        if a.what in (name, "all"):
            bench(a.runs, a.stop_time)


if __name__ == "__main__":
    main()
