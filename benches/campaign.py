"""Figures of heli-campaign on this machine (printed; BENCHMARKS.md reports them):

- reset:      what it costs to ready an instance pair for the next run:
              fmi2Terminate + fmi2Reset, or fmi2SetFMUstate to the state saved
              after instantiation, each followed by the same initialisation
              (setupExperiment, parameters, initialization mode with one
              exchange); and, for scale, fmi2SetFMUstate to the state saved
              after initialisation (which skips it, but holds only for a run
              with the very same parameters) and a fresh pair (extract +
              instantiate). Microseconds per run, median of --repeat.
- throughput: runs per second of a campaign on a LocalCluster of 1 and of 2
              worker processes, from the first chunk submitted to the last part
              written (cluster start-up apart), and the ratio.
- overhead:   the campaign's cost per run on 1 worker against the plain
              heli-cosim loop (run_cosim + summarize, serially, in this process).

    .venv/bin/python benches/campaign.py [reset|throughput|overhead|all] [--runs 24] [--stop-time 60]
        [--repeat 3] [--master native|fmpy] [--quick]

--master: who flies the runs (heli-campaign --master; the plain loop too).
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import textwrap
import time
from pathlib import Path
from typing import Any

from heli_cosim.campaign import engine, spec, validate
from heli_cosim.connections import contract
from heli_cosim.cosim import Master, initialize, run_cosim
from heli_cosim.fmi import Interface
from heli_cosim.instances import Instance
from heli_cosim.setup import prepare
from heli_cosim.summary import kappa_f, summarize

ROOT = Path(__file__).resolve().parent.parent
CONTROLLER = str(ROOT / "dist" / "HeliController.fmu")
PLANT = str(ROOT / "dist" / "HeliPlant.fmu")


def bench_reset(repeat: int, n: int) -> None:
    setup = prepare(CONTROLLER, PLANT, ["controller.gamma_f=1.0", "controller.kappa_f_z=5"])
    cs = Interface.CO_SIMULATION
    pair = [Instance(setup.controller, cs, echo_log=False), Instance(setup.plant, cs, echo_log=False)]
    insts = [i.instance for i in pair]

    def init() -> None:
        coupling = initialize(insts[0], insts[1], setup, 0.0, 60.0)
        coupling.exchange()

    def step_once() -> None:  # a run leaves the instances in step mode
        for i in insts:
            i.do_step(0.0, 0.001)

    # FMU states are FMI 2.0 fmpy calls: not in the version-neutral instance
    after_instantiation = [i.fmu.getFMUstate() for i in insts]
    init()
    after_init = [i.fmu.getFMUstate() for i in insts]

    def via_reset() -> None:  # as the campaign worker
        for i in insts:
            i.reset()
        init()

    def via_state_after_instantiation() -> None:
        for i, s in zip(insts, after_instantiation):
            i.fmu.setFMUstate(s)
        init()

    def via_state_after_init() -> None:
        for i, s in zip(insts, after_init):
            i.fmu.setFMUstate(s)

    def fresh_pair() -> None:
        for i in pair:
            i.close(terminate=True)
        pair[:] = [Instance(setup.controller, cs, echo_log=False), Instance(setup.plant, cs, echo_log=False)]
        insts[:] = [i.instance for i in pair]
        init()

    print(f"## Readying an instance pair for the next run (median of {repeat} x {n}, µs per run)\n")
    print("| way | µs per run | note |")
    print("| --- | --- | --- |")
    ways = [
        ("fmi2Terminate + fmi2Reset, then initialisation", via_reset, "what heli-campaign does"),
        ("fmi2SetFMUstate(after instantiation), then initialisation", via_state_after_instantiation, ""),
        ("fmi2SetFMUstate(after initialisation)", via_state_after_init, "same parameters only"),
        ("fresh pair: free, extract, instantiate, initialisation", fresh_pair, ""),
    ]
    for label, ready, note in ways:
        times = []
        for _ in range(repeat):
            t = 0.0
            for _ in range(n):
                step_once()
                t0 = time.perf_counter()
                ready()
                t += time.perf_counter() - t0
            times.append(t / n * 1e6)
        print(f"| {label} | {statistics.median(times):.1f} ({min(times):.1f}–{max(times):.1f}) | {note} |")
    for i in pair:
        i.close(terminate=True)
    print()


CAMPAIGN = """
    [fmus]
    controller = "{controller}"
    plant = "{plant}"

    [experiment]
    stop_time = {stop}
    step = 0.001

    [parameters]
    "controller.gamma_f" = {{ distribution = "log-uniform", low = 0.02, high = 2.0 }}
    "controller.kappa_f_z" = 5.0

    [sampling]
    samples = {runs}
    seed = 1
"""


def campaign_file(d: str, runs: int, stop: float) -> spec.Campaign:
    path = os.path.join(d, "bench.toml")
    with open(path, "w") as f:
        f.write(textwrap.dedent(CAMPAIGN.format(controller=CONTROLLER, plant=PLANT, stop=stop, runs=runs)))
    return validate.load(path)


def worker_cpu(client: Any) -> float:
    """CPU seconds the cluster's worker processes have used so far."""
    return sum(client.run(time.process_time).values())


def fly_campaign(c: spec.Campaign, workers: int, master: Master) -> tuple[engine.Outcome, float]:
    """The campaign on a LocalCluster of `workers` made here (heli-campaign's
    own settings), passed to it as --scheduler would be; (outcome, CPU seconds
    of the workers)."""
    from distributed import Client

    with engine.local_cluster(workers) as cluster, Client(cluster) as client:
        cpu0 = worker_cpu(client)
        sec = cluster.security
        tls = engine.Tls(sec.tls_ca_file, sec.tls_client_cert, sec.tls_client_key)
        with tempfile.TemporaryDirectory() as out:
            o = engine.run(
                c, os.path.join(out, "c"), scheduler=cluster.scheduler_address, progress=False, tls=tls, master=master
            )
        return o, worker_cpu(client) - cpu0


def bench_throughput(runs: int, stop: float, repeat: int, master: Master) -> None:
    rates: dict[int, list[float]] = {1: [], 2: []}
    with tempfile.TemporaryDirectory() as d:
        c = campaign_file(d, runs, stop)
        for _ in range(repeat):
            for w in (1, 2):
                o, _ = fly_campaign(c, w, master)
                rates[w].append(o.ran / o.fly_s)
    print(f"## Campaign throughput, {master.value} master: {runs} runs of {stop:g} s at 1 ms on a LocalCluster "
          f"(median of {repeat})\n")
    print("| workers | runs/s |")
    print("| --- | --- |")
    for w, r in rates.items():
        print(f"| {w} | {statistics.median(r):.3g} ({min(r):.3g}–{max(r):.3g}) |")
    ratio = [b / a for a, b in zip(rates[1], rates[2])]
    print(f"\n2 workers / 1 worker: {statistics.median(ratio):.2f} ({min(ratio):.2f}–{max(ratio):.2f}); "
          f"os.cpu_count() = {os.cpu_count()}\n")


def bench_overhead(runs: int, stop: float, repeat: int, master: Master) -> None:
    """Wall and CPU time per run; the two alternate, ABBA, so that a machine
    whose load drifts (other builds) weighs on both alike."""
    with tempfile.TemporaryDirectory() as d:
        c = campaign_file(d, runs, stop)
        wall: dict[str, list[float]] = {"plain": [], "campaign": []}
        cpu: dict[str, list[float]] = {"plain": [], "campaign": []}

        def fly_plain() -> None:
            t0, c0 = time.perf_counter(), time.process_time()
            for run in c.runs():
                setup = prepare(CONTROLLER, PLANT, run.specs())
                names, data = run_cosim(CONTROLLER, PLANT, stop, 0.001, 0.01, setup=setup, master=master)
                buses = contract(setup.controller, setup.plant)
                summarize(names, data, buses, kappa_f=kappa_f(setup.controller, setup.assignments))
            wall["plain"].append((time.perf_counter() - t0) / runs)
            cpu["plain"].append((time.process_time() - c0) / runs)

        def fly_one_worker() -> None:
            o, worker_s = fly_campaign(c, 1, master)
            wall["campaign"].append(o.fly_s / o.ran)
            cpu["campaign"].append(worker_s / o.ran)

        for k in range(repeat):
            for fly in (fly_plain, fly_one_worker) if k % 2 == 0 else (fly_one_worker, fly_plain):
                fly()
    print(f"## Campaign cost per run against the plain heli-cosim loop, {master.value} master ({runs} runs of "
          f"{stop:g} s, median of {repeat}, alternating)\n")
    print("| | wall s per run | CPU s per run |")
    print("| --- | --- | --- |")
    for key, label in (("plain", "plain: run_cosim + summarize, serially"), ("campaign", "heli-campaign, 1 worker")):
        w, u = wall[key], cpu[key]
        print(f"| {label} | {statistics.median(w):.4f} ({min(w):.4f}–{max(w):.4f}) "
              f"| {statistics.median(u):.4f} ({min(u):.4f}–{max(u):.4f}) |")
    for name, t in (("wall", wall), ("CPU", cpu)):
        over = statistics.median(t["campaign"]) / statistics.median(t["plain"]) - 1
        print(f"\noverhead ({name}): {100 * over:+.1f} %", end="")
    print(" (the campaign's CPU: its worker process, all threads)\n")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("what", nargs="?", default="all", choices=["reset", "throughput", "overhead", "all"])
    ap.add_argument("--runs", type=int, default=24)
    ap.add_argument("--stop-time", type=float, default=60.0)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--master", choices=[m.value for m in Master], default=Master.NATIVE.value)
    ap.add_argument("--quick", action="store_true", help="a few short runs, so that the harness never rots")
    a = ap.parse_args()
    if a.quick:
        a.runs, a.stop_time, a.repeat = 4, 2.0, 1
    if a.what in ("reset", "all"):
        bench_reset(a.repeat, 20 if a.quick else 200)
    if a.what in ("throughput", "all"):
        bench_throughput(a.runs, a.stop_time, a.repeat, Master(a.master))
    if a.what in ("overhead", "all"):
        bench_overhead(a.runs, a.stop_time, a.repeat, Master(a.master))


if __name__ == "__main__":
    main()
