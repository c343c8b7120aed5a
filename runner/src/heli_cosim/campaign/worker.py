"""What a Dask worker runs: a chunk of runs on one pair of FMU instances (of
either FMI version), loaded once per worker thread and reset between runs
(terminate, then fmi2Reset / fmi3Reset: `FmuInstance.reset`; `pair_for`
keeps it for the next chunk of the same FMUs), each run flown by the
runner's own loop (`cosim_instances` / `me_instances`) and summarised by the
runner's `summarize`. A run that fails, also to instantiate its FMUs, is a
row with status `broken` and the FMU's message; only a failure to read the
FMUs (their copies, their model descriptions) fails the chunk."""

from __future__ import annotations

import atexit
import math
import os
import shutil
import stat
import tempfile
import threading
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..connections import Side, contract, load_side
from ..cosim import CsExperiment, Master, cosim_instances, intermediate_inputs
from ..coupling import CouplingPlan
from ..errors import RunnerError
from ..files import sha256_of
from ..fmi import FmuInstance, Interface
from ..instances import Instance
from ..intermediate import Intermediates
from ..modelexchange import me_instances
from ..setup import Setup, prepare
from ..summary import flat_metrics, kappa_f, summarize
from .spec import Experiment, Run, Traces

OK, BROKEN = "ok", "broken"


@dataclass(frozen=True)
class FmuFile:
    """An FMU as the workers get it: its bytes travel once per worker (scattered),
    and each worker process writes them to a private directory of its own
    and checks their SHA-256 before it loads them (`fmu_path`)."""

    role: str
    name: str
    sha256: str


@dataclass
class Chunk:
    """Everything a worker needs for some runs; picklable, small."""

    runs: list[Run]
    fmus: tuple[FmuFile, FmuFile]
    experiment: Experiment
    metrics: list[str]
    limits: dict[str, float]
    traces: Traces | None = None
    #: who flies each run (heli-campaign --master)
    master: Master = Master.NATIVE


@dataclass
class ChunkResult:
    rows: list[dict[str, Any]]
    #: run_id -> (columns, values [samples, columns]) when the campaign keeps traces
    traces: dict[int, tuple[list[str], np.ndarray]] = field(default_factory=dict)


#: this process's private directory of FMU copies (pid, path): made on first use
_PRIVATE: tuple[int, str] | None = None
#: the campaign's SHA-256 -> the copy whose bytes this process has checked
_VERIFIED: dict[str, str] = {}
#: a checked copy's path -> the SHA-256 of its bytes, as computed here (a row's record)
LOADED: dict[str, str] = {}


def owned_dir(path: str, what: str, closed: int = 0o077) -> str:
    """`path` if it is a directory of this user's (not a symbolic link) whose
    mode has none of the bits `closed` (default: no one else may enter it);
    else a RunnerError naming `what`: whatever another user put there would
    be loaded, or merged, as this user's."""
    try:
        st = os.lstat(path)
    except OSError as e:
        raise RunnerError(f"{what}: {path}: {e}") from None
    if not stat.S_ISDIR(st.st_mode):
        raise RunnerError(f"{what}: {path} is not a directory (a symbolic link?); refusing to use it")
    if st.st_uid != os.geteuid():
        raise RunnerError(
            f"{what}: {path} belongs to uid {st.st_uid}, not to this user (uid {os.geteuid()}); refusing to use it"
        )
    if st.st_mode & closed:
        raise RunnerError(
            f"{what}: {path} is open to other users (mode {stat.S_IMODE(st.st_mode):o}); refusing to use it"
        )
    return path


def private_dir(path: str) -> str:
    """`path` if only this user can enter it (the FMU binaries loaded from it
    would be whatever its owner put there)."""
    return owned_dir(path, "FMU copies")


def _private_root() -> str:
    """A directory only this process writes to (mkdtemp: a fresh name, mode
    0700), removed when the process exits."""
    global _PRIVATE
    if _PRIVATE is None or _PRIVATE[0] != os.getpid():  # a forked child makes its own
        d = tempfile.mkdtemp(prefix="heli-campaign-")
        atexit.register(shutil.rmtree, d, ignore_errors=True)
        _PRIVATE = (os.getpid(), d)
        _VERIFIED.clear()
    return private_dir(_PRIVATE[1])


def fmu_path(f: FmuFile, blob: bytes) -> str:
    """This process's copy of an FMU, its SHA-256 checked against the
    campaign's before the first use in this process: a copy that does not
    match is written anew from the campaign's bytes (`blob`)."""
    root = _private_root()
    if f.sha256 in _VERIFIED:
        return _VERIFIED[f.sha256]
    d = os.path.join(root, f.sha256)
    os.makedirs(d, mode=0o700, exist_ok=True)
    path = os.path.join(private_dir(d), f.name)
    loaded = sha256_of(path) if os.path.isfile(path) else None
    if loaded != f.sha256:
        tmp = f"{path}.tmp"
        with open(tmp, "wb") as out:
            out.write(blob)
        os.replace(tmp, path)
        loaded = sha256_of(path)
        if loaded != f.sha256:
            raise RunnerError(
                f"the {f.role} FMU {f.name} the worker received has SHA-256 {loaded}, "
                f"not the campaign's {f.sha256}"
            )
    _VERIFIED[f.sha256] = path
    LOADED[path] = loaded
    return path


_SIDES: dict[tuple[str, str], Side] = {}


def side_of(f: FmuFile, blob: bytes) -> Side:
    """The model description of an FMU, read once per worker process (from
    its own checked copy)."""
    key = (f.role, fmu_path(f, blob))
    if key not in _SIDES:
        _SIDES[key] = load_side(key[1], f.role, validate=False)
    return _SIDES[key]


def worker_name() -> str:
    try:
        from distributed import get_worker

        return str(get_worker().address)
    except (ImportError, ValueError):
        return f"pid {os.getpid()}"


class Pair:
    """The two instances a chunk flies, re-instantiated after a failed run."""

    def __init__(
        self,
        controller: Side,
        plant: Side,
        interface: Interface,
        intermediate: Intermediates = (None, None),
        plan: CouplingPlan | None = None,
    ):
        self.sides, self.interface = (controller, plant), interface
        #: the FMI 3.0 instances' inputs inside their steps, for every run
        self.intermediate = intermediate
        #: the Co-Simulation runs' coupling, which the callbacks answer
        self.plan = plan
        self.instances: tuple[Instance, Instance] | None = None
        self.used = False

    def fresh(self) -> tuple[Instance, Instance]:
        """Instances in the Instantiated state: new ones, or the last ones reset."""
        if self.instances is not None and self.used:
            try:
                for i in self.instances:
                    i.instance.reset()
                    i.log.problems.clear()
            except Exception:  # an FMU that cannot be reset is replaced
                self.discard()
        if self.instances is None:
            c = Instance(self.sides[0], self.interface, echo_log=False, intermediate=self.intermediate[0])
            try:
                p = Instance(self.sides[1], self.interface, echo_log=False, intermediate=self.intermediate[1])
            except BaseException:
                c.close(terminate=False)
                raise
            self.instances = (c, p)
        self.used = True
        return self.instances

    def discard(self) -> None:
        if self.instances is not None:
            for i in self.instances:
                i.close(terminate=False)
        self.instances = None


#: this process's pair of each thread (a worker may fly chunks on several
#: threads at once) and what it was made for, kept from one chunk to the next
#: of the same FMUs and loop (instantiated once, reset between runs);
#: freed when the process exits
_PAIRS: dict[int, tuple[tuple[Any, ...], Pair]] = {}


def _free_pairs() -> None:
    for _, pair in _PAIRS.values():
        pair.discard()
    _PAIRS.clear()


def pair_for(controller: Side, plant: Side, e: Experiment, master: Master) -> Pair:
    """This thread's pair for flying `e` by `master`: the last chunk's, if it
    flew the same FMUs the same way, else a new one (the old one freed)."""
    cs = e.interface is Interface.CO_SIMULATION
    order, plant_order = (e.input_derivatives, e.plant_input_derivatives) if cs else (0, 0)
    key = (str(controller.path), str(plant.path), e.interface, order, plant_order, master)
    thread = threading.get_ident()
    kept = _PAIRS.get(thread)
    if kept is not None and kept[0] == key:
        return kept[1]
    if kept is not None:
        kept[1].discard()
    elif not _PAIRS:
        atexit.register(_free_pairs)
    # the plan depends on the FMUs alone (their connections), not on a run's parameters
    plan = CouplingPlan.of(prepare(controller, plant), order, plant_order)
    pair = Pair(controller, plant, e.interface, intermediate_inputs(plan, master), plan)
    _PAIRS[thread] = (key, pair)
    return pair


def fly(
    ctrl: FmuInstance,
    plant: FmuInstance,
    setup: Setup,
    e: Experiment,
    intermediate: Intermediates = (None, None),
    master: Master = Master.NATIVE,
    plan: CouplingPlan | None = None,
) -> tuple[list[str], np.ndarray]:
    """One run in the runner's loop of the experiment's interface, by
    `master`; Co-Simulation on `plan` (as `cosim.CsLoop` takes it)."""
    if e.interface is Interface.CO_SIMULATION:
        cs = CsExperiment(
            e.start, e.stop, e.step, e.output_interval, e.input_derivatives, master, e.plant_input_derivatives
        )
        return cosim_instances(ctrl, plant, setup, cs, intermediate=intermediate, plan=plan)
    return me_instances(
        ctrl, plant, setup, e.start, e.stop, e.output_interval, e.rtol, e.atol, e.method, e.max_step, master=master
    )


def over_limits(metrics: dict[str, Any], limits: dict[str, float]) -> str | None:
    """Why a finished run counts as broken by the campaign's limits, if it does."""
    reasons = []
    for name, limit in limits.items():
        v = metrics.get(name)
        if v is None or not math.isfinite(v):
            reasons.append(f"{name} is not available (limit {limit:g})")
        elif v >= limit:
            reasons.append(f"{name} = {v:.6g} >= {limit:g} (limit)")
    return "; ".join(reasons) or None


def run_chunk(chunk: Chunk, blobs: dict[str, bytes]) -> ChunkResult:
    """Fly the chunk's runs in order; one row per run whatever happens to it."""
    controller, plant = (side_of(f, blobs[f.sha256]) for f in chunk.fmus)
    pair = pair_for(controller, plant, chunk.experiment, chunk.master)
    result = ChunkResult([])
    worker = worker_name()
    loaded = {f"{s.role}_sha256": LOADED[str(s.path)] for s in (controller, plant)}
    try:
        for run in chunk.runs:
            row, trace = fly_one(pair, controller, plant, run, chunk)
            row["worker"] = worker
            row.update(loaded)
            result.rows.append(row)
            if trace is not None:
                result.traces[run.run_id] = trace
    except BaseException:  # a pair in an unknown state is not kept
        pair.discard()
        raise
    return result


def fly_one(
    pair: Pair, controller: Side, plant: Side, run: Run, chunk: Chunk
) -> tuple[dict[str, Any], tuple[list[str], np.ndarray] | None]:
    row: dict[str, Any] = {"run_id": run.run_id, "seed": run.seed, **dict(run.values)}
    metrics: dict[str, Any] = dict.fromkeys(chunk.metrics)
    status, message, trace = OK, "", None
    t0 = time.perf_counter()
    pair_flown: tuple[Instance, ...] = ()
    try:
        pair_flown = ci, pi = pair.fresh()  # an FMU that cannot be instantiated breaks each run
        setup = prepare(controller, plant, run.specs())
        names, data = fly(
            ci.instance, pi.instance, setup, chunk.experiment, pair.intermediate, chunk.master, pair.plan
        )
    except RunnerError as e:
        status = BROKEN
        said = [f"{i.instance.role}: {i.log.last_problem()}" for i in pair_flown if i.log.last_problem()]
        # the FMUs by their file names: a copy's path is private to its worker process
        message = "; ".join(said + [str(e)])
        for side in (controller, plant):
            message = message.replace(str(side.path), os.path.basename(str(side.path)))
        pair.discard()  # an FMU that returned an error is not reused
    else:
        s = summarize(names, data, contract(controller, plant), kappa_f=kappa_f(setup.controller, setup.assignments))
        flat = flat_metrics(s)
        metrics = {k: flat.get(k) for k in chunk.metrics}
        if not s["finite"]:
            status, message = BROKEN, "non-finite values in the results"
        else:
            why = over_limits(flat, chunk.limits)
            if why:
                status, message = BROKEN, why
        if chunk.traces is not None:
            every = chunk.traces.every(chunk.experiment.output_interval)
            cols = [names.index(v) for v in ["t"] + chunk.traces.variables]
            trace = (["t"] + chunk.traces.variables, data[::every, cols].copy())
    row.update(metrics)
    row.update(status=status, message=message, wall_time_s=time.perf_counter() - t0)
    return row, trace
