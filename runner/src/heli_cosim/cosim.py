"""Co-Simulation closed loop with a fixed communication step.

Per communication point t_k = start + k*step:
plant outputs(t_k) -> controller inputs -> controller outputs(t_k) -> plant inputs,
with input derivatives (order k >= 1) the plant's output derivatives of orders
1..k at t_k, read after its inputs are set (v-dot depends on them) -> the
controller's input derivatives (FMI 2.0: in force for its next step only) or,
FMI 3.0, the controller's inputs set extrapolated from them whenever it calls
back inside its step (Intermediate Update Mode, `intermediate`), then
doStep(controller), doStep(plant) from t_k to t_{k+1}.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np

from .connections import Side
from .errors import RunnerError
from .fmi import FmiVersion, FmuInstance, Interface
from .instances import Coupling, Recorder, Setup, default_experiment, derivative_transfer, instance_pair, prepare
from .intermediate import IntermediateInputs
from .parameters import apply_assignments
from .progress import Progress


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


def input_derivative_order(setup: Setup, requested: int | None = None, option: str = "order") -> int:
    """The order of the inputs' extrapolation a Co-Simulation run hands over:
    `requested`, or with None the highest both FMUs declare (the plant's
    maxOutputDerivativeOrder, at most 2, when the controller takes inputs
    inside its steps: FMI 2.0 canInterpolateInputs, FMI 3.0
    providesIntermediateUpdate; else 0). A request beyond what they declare
    is an error naming `option` (the command adds its flag)."""
    ctrl, plant = setup.controller, setup.plant
    if requested is not None and not 0 <= requested <= MAX_INPUT_DERIVATIVES:
        raise RunnerError(f"{option} {requested}: the order must be 0 to {MAX_INPUT_DERIVATIVES}")
    fmi3 = ctrl.fmi_version is FmiVersion.FMI3
    takes = ctrl.provides_intermediate_update if fmi3 else ctrl.can_interpolate_inputs
    highest = min(plant.max_output_derivative_order, MAX_INPUT_DERIVATIVES if takes else 0)
    if requested is None:
        return highest
    if requested > highest:
        flag = "providesIntermediateUpdate" if fmi3 else "canInterpolateInputs"
        raise RunnerError(
            f"{option} {requested}: the plant FMU {plant.path} declares maxOutputDerivativeOrder="
            f'"{plant.max_output_derivative_order}" and the controller FMU {ctrl.path} {flag}='
            f'"{str(takes).lower()}": at most {highest}'
        )
    return requested


def intermediate_inputs(setup: Setup, order: int) -> IntermediateInputs | None:
    """What an FMI 3.0 controller must be instantiated with to get its inputs
    extrapolated to `order` inside its steps; None for FMI 2.0 (input
    derivatives) and order 0."""
    if order < 1 or setup.controller.fmi_version is not FmiVersion.FMI3:
        return None
    return IntermediateInputs(setup.connections)


def initialize(
    ctrl: FmuInstance, plant: FmuInstance, setup: Setup, start: float, stop: float, tolerance: float | None = None
) -> Coupling:
    """The experiment, parameters, initialization mode with one exchange, exit initialization."""
    for instance in (ctrl, plant):
        instance.setup_experiment(tolerance, start, stop)
    apply_assignments(ctrl, [a for a in setup.assignments if a.role == "controller"])
    apply_assignments(plant, [a for a in setup.assignments if a.role == "plant"])
    coupling = Coupling(ctrl, plant, setup.controller, setup.plant, setup.connections)
    try:
        ctrl.enter_initialization_mode()
        plant.enter_initialization_mode()
        # the controller initialises its filter/adaptive states from its inputs:
        # give it the plant's initial outputs before leaving initialization mode
        coupling.exchange()
        ctrl.exit_initialization_mode()
        plant.exit_initialization_mode()
    except RunnerError:
        raise
    except Exception as e:  # an FMU refused (fmpy raises FMICallException; the FMU logged why)
        raise RunnerError(f"initialization failed at t = {start:g} s: {e}") from e
    return coupling


class CsLoop:
    """heli-cosim's Co-Simulation loop on two instantiated slaves, in pieces:
    `run` advances it by a number of steps, `finish` records the last point.
    (One piece of all the steps is `cosim_instances`; the benchmark
    interleaves two loops in short pieces.) `input_derivatives`: the order
    handed over each step (None: the highest both FMUs declare, as
    `input_derivative_order`)."""

    def __init__(
        self,
        ctrl: FmuInstance,
        plant: FmuInstance,
        setup: Setup,
        start: float,
        stop: float,
        step: float,
        output_interval: float | None = None,
        progress: Progress | None = None,
        input_derivatives: int | None = None,
        intermediate: IntermediateInputs | None = None,
    ):
        self.grid = TimeGrid.make(start, stop, step, output_interval)
        self.input_derivatives = order = input_derivative_order(setup, input_derivatives)
        self.coupling = initialize(ctrl, plant, setup, start, self.grid.stop)
        self.intermediate = intermediate
        self.hand_over: Callable[[float], None] | None = None
        if order and setup.controller.fmi_version is FmiVersion.FMI3:
            if intermediate is None:
                raise RunnerError(
                    f"input extrapolation of order {order}: the FMI 3.0 controller must be instantiated with "
                    "an intermediate-update callback (cosim.intermediate_inputs)"
                )
            intermediate.bind(order, self.coupling.ctrl_in.buf, ctrl, plant)
            self.hand_over = intermediate.start_step
        else:
            transfer = derivative_transfer(ctrl, plant, setup.connections, order)
            if transfer is not None:
                self.hand_over = lambda _t: transfer()
        self.rec = Recorder(setup.names, self.grid.n_records)
        self.ctrl, self.plant, self.progress = ctrl, plant, progress
        self.k = 0  # the next step
        self.t = self.grid.start

    @property
    def done(self) -> bool:
        return self.k >= self.grid.n_steps

    def run(self, steps: int) -> None:
        """Up to `steps` steps: exchange (every output on recorded steps), record, doStep both."""
        ctrl, plant, rec, progress = self.ctrl, self.plant, self.rec, self.progress
        exchange, propagate, hand_over = self.coupling.exchange, self.coupling.propagate, self.hand_over
        intermediate = self.intermediate
        every = self.grid.every
        t0, h, n = self.grid.start, self.grid.step, self.grid.n_steps
        tick = max(1, n // 200)
        k, k_end, t = self.k, min(n, self.k + steps), self.t
        try:
            for k in range(self.k, k_end):
                t = t0 + k * h
                if k % every == 0:
                    yc, yp = exchange()
                    rec.record(t, yc, yp)
                else:
                    propagate()
                if hand_over is not None:
                    hand_over(t)
                dt = (t0 + (k + 1) * h) - t
                ctrl.do_step(t, dt)
                if intermediate is not None:
                    intermediate.check()
                plant.do_step(t, dt)
                if progress is not None and k % tick == 0:
                    progress.update(t)
            k = k_end
        finally:
            # on an error: the step that failed, for the message
            self.k, self.t = k, t

    def finish(self) -> tuple[list[str], np.ndarray]:
        """The outputs at the stop time; the recorded table."""
        self.t = self.grid.stop
        yc, yp = self.coupling.exchange()
        if self.grid.n_steps % self.grid.every == 0:
            self.rec.record(self.t, yc, yp)
        return self.rec.result()


def cosim_instances(
    ctrl: FmuInstance,
    plant: FmuInstance,
    setup: Setup,
    start: float,
    stop: float,
    step: float,
    output_interval: float | None = None,
    progress: Progress | None = None,
    input_derivatives: int | None = None,
    intermediate: IntermediateInputs | None = None,
) -> tuple[list[str], np.ndarray]:
    """Run the CS loop on two instantiated slaves (of either FMI version);
    `input_derivatives` and `intermediate` as `CsLoop` takes them."""
    try:
        loop = CsLoop(
            ctrl, plant, setup, start, stop, step, output_interval, progress, input_derivatives, intermediate
        )
    except RunnerError:
        raise
    except Exception as e:
        raise RunnerError(f"co-simulation failed in initialisation at t = {start:.6g} s: {e}") from e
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
) -> tuple[list[str], np.ndarray]:
    """Closed loop in Co-Simulation.

    controller, plant: paths of the FMUs (or ``Side`` objects); params: list of
    ``NAME=VALUE`` strings (``plant.``/``controller.`` prefixes) or a dict.
    stop_time/start_time/step default to the controller's DefaultExperiment
    (else 60 s / 0 / 1 ms); input_derivatives to the highest order both FMUs
    declare (0: the zero-order hold alone). Returns (column names, data array
    [n_rows, n_cols]).
    """
    if setup is None:
        setup = prepare(controller, plant, params)
    start, stop, step = experiment_times(setup, start_time, stop_time, step)
    order = input_derivative_order(setup, input_derivatives)
    intermediate = intermediate_inputs(setup, order)
    with instance_pair(setup, Interface.CO_SIMULATION, logging_on, intermediate) as (ctrl, plant_fmu):
        with Progress(start, stop, enabled=progress) as bar:
            return cosim_instances(
                ctrl, plant_fmu, setup, start, stop, step, output_interval, bar, order, intermediate
            )


def experiment_times(
    setup: Setup, start_time: float | None = None, stop_time: float | None = None, step: float | None = None
) -> tuple[float, float, float]:
    de = default_experiment(setup.controller)
    start = start_time if start_time is not None else (de["startTime"] or 0.0)
    stop = stop_time if stop_time is not None else (de["stopTime"] if de["stopTime"] is not None else 60.0)
    if step is None:
        step = de["stepSize"] if de["stepSize"] else 0.001
    return float(start), float(stop), float(step)
