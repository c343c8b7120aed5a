"""Co-Simulation closed loop with a fixed communication step.

Per communication point t_k = start + k*step (the `CouplingPlan`):
plant outputs(t_k) -> controller inputs -> controller outputs(t_k) -> plant inputs,
with input derivatives (order k >= 1) the plant's output derivatives of orders
1..k at t_k, read after its inputs are set (v-dot depends on them) -> the
controller's input derivatives (FMI 2.0: in force for its next step only) or,
FMI 3.0, the controller's inputs set extrapolated from them whenever it calls
back inside its step (Intermediate Update Mode, `intermediate`); with plant
input derivatives, then the controller's first output derivatives (with
its feedthrough along the plant's where it was not told them) -> the
plant's input derivatives, or its inputs set in its callback; then
doStep(controller), doStep(plant) from t_k to t_{k+1}.

Two masters step it, on the same instances and the same plan: the native
one (heli_cosim_native, `native.NativeSteps`; the default) and the runner's
Python over fmpy's calls (`FmpySteps`, the reference: both give the same
results bit for bit).
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from enum import Enum
from typing import TYPE_CHECKING, Any

import numpy as np

from .connections import Side
from .coupling import CONTROLLER, PLANT, Coupling, CouplingPlan, input_derivative_call, rates_call
from .errors import RunnerError
from .fmi import FmiVersion, FmuInstance, Interface
from .fmu_log import problems_during
from .instances import instance_pair
from .intermediate import IntermediateCallback, IntermediateInputs, Intermediates
from .parameters import apply_assignments
from .progress import Progress
from .recorder import Recorder
from .setup import Setup, default_experiment, prepare

if TYPE_CHECKING:
    from .native import NativeSteps


@dataclass
class TimeGrid:
    """t_k = start + k*step for k = 0..n_steps (not accumulated); record every `every` steps."""

    start: float
    step: float
    n_steps: int
    every: int

    @classmethod
    def make(cls, start: float, stop: float, step: float, output_interval: float | None) -> TimeGrid:
        if not (step > 0 and np.isfinite(step)):
            raise RunnerError(f"step must be > 0, got {step}")
        if not stop > start:
            raise RunnerError(f"stop time {stop} must be after start time {start}")
        span = stop - start
        n = int(round(span / step))
        if n < 1:
            raise RunnerError(f"step {step} is longer than the run ({span} s)")
        if abs(n * step - span) > 1e-9 * max(1.0, abs(span)):
            warnings.warn(
                f"(stop-start)/step = {span / step:.6g} is not an integer: "
                f"running {n} steps, ending at t = {start + n * step:.9g}",
                stacklevel=1,
            )
        if output_interval is None:
            every = 1
        else:
            if not output_interval > 0:
                raise RunnerError(f"output interval must be > 0, got {output_interval}")
            every = max(1, int(round(output_interval / step)))
            if abs(every * step - output_interval) > 1e-9 * max(1.0, output_interval):
                warnings.warn(
                    f"output interval {output_interval} is not a multiple of the step {step}: "
                    f"recording every {every} steps ({every * step:.9g} s)",
                    stacklevel=1,
                )
        return cls(start, step, n, every)

    def t(self, k: int) -> float:
        return self.start + k * self.step

    @property
    def stop(self) -> float:
        return self.t(self.n_steps)

    @property
    def n_records(self) -> int:
        return self.n_steps // self.every + 1


#: the highest input-derivative order the runner hands over (FMI 2.0 declares
#: no limit for a controller that can interpolate its inputs)
MAX_INPUT_DERIVATIVES = 2


def _extrapolation_order(
    giver: Side, giver_role: str, taker: Side, taker_role: str, requested: int | None, option: str
) -> int:
    """The order of the extrapolation of `taker`'s inputs from `giver`'s
    output derivatives: `requested`, or with None the highest both declare
    (the giver's maxOutputDerivativeOrder, at most 2, when the taker takes
    inputs inside its steps: FMI 2.0 canInterpolateInputs, FMI 3.0
    providesIntermediateUpdate; else 0). A request out of range or beyond
    what they declare is an error naming `option`."""
    if requested is not None and not 0 <= requested <= MAX_INPUT_DERIVATIVES:
        raise RunnerError(f"{option} {requested}: the order must be 0 to {MAX_INPUT_DERIVATIVES}")
    fmi3 = taker.fmi_version is FmiVersion.FMI3
    takes = taker.provides_intermediate_update if fmi3 else taker.can_interpolate_inputs
    highest = min(giver.max_output_derivative_order, MAX_INPUT_DERIVATIVES if takes else 0)
    if requested is None or requested <= highest:
        return highest if requested is None else requested
    flag = "providesIntermediateUpdate" if fmi3 else "canInterpolateInputs"
    raise RunnerError(
        f"{option} {requested}: the {giver_role} FMU {giver.path} declares maxOutputDerivativeOrder="
        f'"{giver.max_output_derivative_order}" and the {taker_role} FMU {taker.path} {flag}='
        f'"{str(takes).lower()}": at most {highest}'
    )


def input_derivative_order(setup: Setup, requested: int | None = None, option: str = "order") -> int:
    """The order of the controller inputs' extrapolation a Co-Simulation run
    hands over (the plant's output derivatives): `requested`, or with None
    the highest both FMUs declare; beyond it an error naming `option` (the
    command adds its flag)."""
    return _extrapolation_order(setup.plant, "plant", setup.controller, "controller", requested, option)


def plant_input_derivative_order(
    setup: Setup, requested: int | None = None, option: str = "order", controller_order: int | None = None
) -> int:
    """The order of the plant inputs' extrapolation a Co-Simulation run
    hands over (the controller's output derivatives): `requested`, or with
    None the highest both declare, and 0 when `controller_order` is 0: a
    run that holds the controller's inputs holds both sides unless asked
    (the loop heli-sim flies). Beyond what both declare an error naming
    `option`."""
    order = _extrapolation_order(setup.controller, "controller", setup.plant, "plant", requested, option)
    return 0 if requested is None and controller_order == 0 else order


class Master(Enum):
    """Who executes the coupling: heli_cosim_native (no Python per step), or
    the runner's own Python over fmpy's calls (the reference)."""

    NATIVE = "native"
    FMPY = "fmpy"


@dataclass(frozen=True)
class CsExperiment:
    """How a Co-Simulation run is flown: its times, the recording interval
    (None: every step), the order of the inputs' extrapolation handed over
    (None: the highest both FMUs declare, as `input_derivative_order`) and
    the master."""

    start: float
    stop: float
    step: float
    output_interval: float | None = None
    input_derivatives: int | None = None
    master: Master = Master.NATIVE
    #: the plant inputs' extrapolation order (None: as
    #: `plant_input_derivative_order` chooses)
    plant_input_derivatives: int | None = None


def cs_plan(setup: Setup, experiment: CsExperiment) -> CouplingPlan:
    """The coupling a Co-Simulation run of `experiment` flies: the inputs'
    extrapolation orders worked out (`input_derivative_order`,
    `plant_input_derivative_order`), planned once for the instances'
    callbacks (`intermediate_inputs`) and the loop (`CsLoop`)."""
    order = input_derivative_order(setup, experiment.input_derivatives)
    plant_order = plant_input_derivative_order(setup, experiment.plant_input_derivatives, controller_order=order)
    return CouplingPlan.of(setup, order, plant_order)


def intermediate_inputs(plan: CouplingPlan, master: Master = Master.NATIVE) -> Intermediates:
    """What each FMI 3.0 instance must be instantiated with to get its inputs
    extrapolated inside its steps by `master`, as `plan` transfers them;
    None for FMI 2.0 (input derivatives) and order 0."""
    callbacks: list[IntermediateCallback | None] = []
    for target in (CONTROLLER, PLANT):
        transfer = plan.intermediate(target)
        if transfer is None:
            callbacks.append(None)
        elif master is Master.NATIVE:
            from .native import NativeIntermediate

            callbacks.append(NativeIntermediate(transfer))
        else:
            callbacks.append(IntermediateInputs(transfer))
    return callbacks[0], callbacks[1]


def initialize(
    ctrl: FmuInstance,
    plant: FmuInstance,
    setup: Setup,
    start: float,
    stop: float,
    tolerance: float | None = None,
    plan: CouplingPlan | None = None,
) -> Coupling:
    """The experiment, parameters, initialization mode with one exchange, exit
    initialization; the coupling of `plan` (by default `setup`'s without
    derivatives). An FMU that refuses is a RunnerError with the FMU's own
    reason (else the call that failed)."""
    with problems_during() as said:
        try:
            for instance in (ctrl, plant):
                instance.setup_experiment(tolerance, start, stop)
            apply_assignments(ctrl, [a for a in setup.assignments if a.role == "controller"])
            apply_assignments(plant, [a for a in setup.assignments if a.role == "plant"])
            coupling = Coupling(plan or CouplingPlan.of(setup), (ctrl, plant))
            ctrl.enter_initialization_mode()
            plant.enter_initialization_mode()
            # the controller initialises its filter/adaptive states from its inputs:
            # give it the plant's initial outputs before leaving initialization mode
            coupling.exchange()
            ctrl.exit_initialization_mode()
            plant.exit_initialization_mode()
        except RunnerError:  # says what failed already; a refused value keeps its exit code
            raise
        except Exception as e:  # an FMU refused (fmpy raises FMICallException; the FMU logged why)
            raise RunnerError(f"initialization failed at t = {start:g} s: {said[-1] if said else e}") from e
    return coupling


def _at_any_time(call: Callable[[], object]) -> Callable[[float], None]:
    def hand_over(_t: float) -> None:
        call()

    return hand_over


class FmpySteps:
    """The fmpy master's steps: the plan executed in Python over fmpy's calls."""

    def __init__(
        self,
        instances: tuple[FmuInstance, FmuInstance],
        coupling: Coupling,
        grid: TimeGrid,
        rec: Recorder,
        intermediate: Intermediates,
    ):
        self.instances, self.coupling, self.grid, self.rec = instances, coupling, grid, rec
        self.hand_over: list[Callable[[float], None]] = []
        #: each instance's answerer of its intermediate-update callback, if it has one
        self.answerers: list[IntermediateInputs | None] = [None, None]
        for transfer in coupling.plan.transfers:
            if transfer.intermediate:
                target = instances[transfer.target]
                answerer = intermediate[transfer.target]
                assert isinstance(answerer, IntermediateInputs), "CsLoop checks the callbacks"
                rates, read = rates_call(transfer, instances)
                answerer.bind(transfer.order, coupling.inputs(transfer.target), target, rates, read)
                self.answerers[transfer.target] = answerer
                self.hand_over.append(answerer.start_step)
            else:
                self.hand_over.append(_at_any_time(input_derivative_call(transfer, instances)))
        self.k = 0
        self.t = grid.start

    def run(self, k_end: int) -> None:
        """Steps up to `k_end`: exchange (every output on recorded steps), record,
        hand over, doStep the controller, then the plant (each answerer's errors
        raised after its instance's step)."""
        stepping = list(zip(self.instances, self.answerers))
        rec, exchange, propagate = self.rec, self.coupling.exchange, self.coupling.propagate
        hand_over = self.hand_over
        every, t0, h = self.grid.every, self.grid.start, self.grid.step
        k, t = self.k, self.t
        try:
            for k in range(self.k, k_end):
                t = t0 + k * h
                if k % every == 0:
                    yc, yp = exchange()
                    rec.record(t, yc, yp)
                else:
                    propagate()
                for call in hand_over:
                    call(t)
                dt = (t0 + (k + 1) * h) - t
                for instance, answerer in stepping:
                    instance.do_step(t, dt)
                    if answerer is not None:
                        answerer.check()
            k = k_end
        finally:
            # on an error: the step that failed, for the message
            self.k, self.t = k, t

    def finish(self) -> None:
        self.t = self.grid.stop
        yc, yp = self.coupling.exchange()
        if self.grid.n_steps % self.grid.every == 0:
            self.rec.record(self.t, yc, yp)


class CsLoop:
    """heli-cosim's Co-Simulation loop on two instantiated slaves, in pieces:
    `run` advances it by a number of steps, `finish` records the last point.
    (One piece of all the steps is `cosim_instances`; the benchmark
    interleaves two loops in short pieces.) The steps are the master's
    (`experiment.master`): `NativeSteps` or `FmpySteps`, on the same plan:
    `plan`, `cs_plan(setup, experiment)` when not given; `intermediate` is
    what the FMI 3.0 instances were instantiated with for it
    (`intermediate_inputs` of that plan for the same master)."""

    def __init__(
        self,
        ctrl: FmuInstance,
        plant: FmuInstance,
        setup: Setup,
        experiment: CsExperiment,
        progress: Progress | None = None,
        intermediate: Intermediates = (None, None),
        plan: CouplingPlan | None = None,
    ):
        e = experiment
        self.grid = TimeGrid.make(e.start, e.stop, e.step, e.output_interval)
        if plan is None:
            plan = cs_plan(setup, e)
        if e.master is Master.NATIVE:
            from .native import NativeIntermediate, NativeSteps, module

            module()  # before initialising: a missing extension says so first
        # the caller instantiated the pair: each target of an intermediate
        # transfer must have this master's callback (a caller may forget it)
        for target, instance in ((CONTROLLER, ctrl), (PLANT, plant)):
            transfer = plan.intermediate(target)
            if transfer is None:
                continue
            native = e.master is Master.NATIVE
            expected = NativeIntermediate if native else IntermediateInputs
            if not isinstance(intermediate[target], expected):
                raise RunnerError(
                    f"input extrapolation of order {transfer.order}: for the {e.master.value} master the FMI 3.0 "
                    f"{instance.role} must be instantiated with the {'native ' if native else ''}"
                    "intermediate-update callback (cosim.intermediate_inputs)"
                )
        coupling = initialize(ctrl, plant, setup, e.start, self.grid.stop, plan=plan)
        self.rec = Recorder(setup.names, self.grid.n_records)
        self.steps: FmpySteps | NativeSteps
        if e.master is Master.NATIVE:
            g = self.grid
            self.steps = NativeSteps((ctrl, plant), plan, (g.start, g.step, g.n_steps, g.every), self.rec)
        else:
            self.steps = FmpySteps((ctrl, plant), coupling, self.grid, self.rec, intermediate)
        self.progress = progress

    @property
    def k(self) -> int:
        """The next step (the failing one after an error)."""
        return self.steps.k

    @property
    def t(self) -> float:
        """The time of the step in progress (the stop time in `finish`)."""
        return self.steps.t

    @property
    def done(self) -> bool:
        return self.k >= self.grid.n_steps

    def run(self, steps: int) -> None:
        """Up to `steps` steps; the progress told the time of every n/200-th."""
        n = self.grid.n_steps
        k_end = min(n, self.k + steps)
        if self.progress is None:
            self.steps.run(k_end)
            return
        tick = max(1, n // 200)
        while self.k < k_end:
            k = self.k
            self.steps.run(min(k_end, (k // tick + 1) * tick))
            if k % tick == 0:
                self.progress.update(self.grid.t(k))

    def finish(self) -> tuple[list[str], np.ndarray]:
        """The outputs at the stop time; the recorded table."""
        self.steps.finish()
        return self.rec.result()


def cosim_instances(
    ctrl: FmuInstance,
    plant: FmuInstance,
    setup: Setup,
    experiment: CsExperiment,
    progress: Progress | None = None,
    intermediate: Intermediates = (None, None),
    plan: CouplingPlan | None = None,
) -> tuple[list[str], np.ndarray]:
    """Run the CS loop on two instantiated slaves (of either FMI version);
    `experiment`, `intermediate` and `plan` as `CsLoop` takes them."""
    try:
        loop = CsLoop(ctrl, plant, setup, experiment, progress, intermediate, plan)
    except RunnerError:
        raise
    except Exception as e:
        raise RunnerError(f"co-simulation failed in initialisation at t = {experiment.start:.6g} s: {e}") from e
    try:
        loop.run(loop.grid.n_steps)
        result = loop.finish()
    except RunnerError:
        raise
    except Exception as e:
        raise RunnerError(f"co-simulation failed at t = {loop.t:.6g} s: {e}") from e
    if progress is not None:
        progress.update(loop.grid.stop)
    return result


def run_cosim(
    controller: Side | str,
    plant: Side | str,
    stop_time: float | None = None,
    step: float | None = None,
    output_interval: float | None = 0.01,
    params: Iterable[str] | dict[str, Any] | None = None,
    start_time: float | None = None,
    progress: bool = False,
    setup: Setup | None = None,
    logging_on: bool = False,
    input_derivatives: int | None = None,
    master: Master = Master.NATIVE,
    plant_input_derivatives: int | None = None,
) -> tuple[list[str], np.ndarray]:
    """Closed loop in Co-Simulation.

    controller, plant: paths of the FMUs (or ``Side`` objects); params: list of
    ``NAME=VALUE`` strings (``plant.``/``controller.`` prefixes) or a dict.
    stop_time/start_time/step default to the controller's DefaultExperiment
    (else 60 s / 0 / 1 ms); input_derivatives (the controller's inputs) to
    the highest order both FMUs declare (0: the zero-order hold alone),
    plant_input_derivatives (the plant's) as `plant_input_derivative_order`
    (with input_derivatives 0 both sides are held unless it is given);
    master: who steps the loop. Returns (column names, data array [n_rows, n_cols]).
    """
    if setup is None:
        setup = prepare(controller, plant, params)
    start, stop, step = experiment_times(setup, start_time, stop_time, step)
    experiment = CsExperiment(start, stop, step, output_interval, input_derivatives, master, plant_input_derivatives)
    plan = cs_plan(setup, experiment)
    intermediate = intermediate_inputs(plan, master)
    with instance_pair(setup, Interface.CO_SIMULATION, logging_on, intermediate) as (ctrl, plant_fmu):
        with Progress(start, stop, enabled=progress) as bar:
            return cosim_instances(ctrl, plant_fmu, setup, experiment, bar, intermediate, plan)


def experiment_times(
    setup: Setup, start_time: float | None = None, stop_time: float | None = None, step: float | None = None
) -> tuple[float, float, float]:
    de = default_experiment(setup.controller)
    start = start_time if start_time is not None else (de["startTime"] or 0.0)
    stop = stop_time if stop_time is not None else (de["stopTime"] if de["stopTime"] is not None else 60.0)
    if step is None:
        step = de["stepSize"] if de["stepSize"] else 0.001
    return float(start), float(stop), float(step)
