"""Model Exchange closed loop: both FMUs' continuous states integrated by ONE
variable-step scipy solver, piecewise between time events.

RHS(t, x): setTime + setContinuousStates on both, plant outputs -> controller
inputs -> controller outputs -> plant inputs, then the derivatives of both
(FMI 2.0 getDerivatives, FMI 3.0 getContinuousStateDerivatives).
Time events (nextEventTime of either FMU) end an integration segment exactly
there; the solver is restarted after the event. completedIntegratorStep is
called after every accepted solver step (a step event ends the segment too).
Outputs are sampled on the output grid from the solver's dense output.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from ctypes import POINTER, c_double
from typing import TYPE_CHECKING, Any

import numpy as np

from .connections import Side
from .cosim import Master, experiment_times, initialize
from .coupling import Coupling
from .errors import RunnerError
from .fmi import DiscreteStates, FmuInstance, Interface
from .instances import instance_pair
from .progress import Progress
from .recorder import Recorder
from .setup import Setup, prepare

if TYPE_CHECKING:
    from .native import NativeRhs

METHODS = ("RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA")
MAX_EVENT_ITERATIONS = 100


class States:
    """Continuous-state I/O of one ME FMU on buffers of its own (passed as ctypes pointers)."""

    def __init__(self, instance: FmuInstance, nx: int):
        self.instance, self.nx = instance, nx
        self.x = np.zeros(nx)
        self.dx = np.zeros(nx)
        self._px = self.x.ctypes.data_as(POINTER(c_double))
        self._pdx = self.dx.ctypes.data_as(POINTER(c_double))

    def set(self, x: np.ndarray) -> None:
        if self.nx:
            self.x[:] = x
            self.instance.set_continuous_states(self._px, self.nx)

    def get(self) -> np.ndarray:
        if self.nx:
            self.instance.get_continuous_states(self._px, self.nx)
        return self.x.copy()

    def derivatives(self) -> np.ndarray:
        if self.nx:
            self.instance.get_derivatives(self._pdx, self.nx)
        return self.dx


class Loop:
    """The coupled ME system of controller + plant; the right-hand side
    evaluated by `master` (natively: one call an evaluation)."""

    def __init__(
        self, ctrl: FmuInstance, plant: FmuInstance, setup: Setup, coupling: Coupling, master: Master = Master.NATIVE
    ):
        self.ctrl, self.plant = ctrl, plant
        self.instances = (ctrl, plant)
        self.coupling = coupling
        self.nc = setup.controller.n_states
        self.np_ = setup.plant.n_states
        self.sc = States(ctrl, self.nc)
        self.sp = States(plant, self.np_)
        self.n = self.nc + self.np_
        self.n_rhs = 0
        self.native: NativeRhs | None = None
        if master is Master.NATIVE:
            from .native import NativeRhs

            self.native = NativeRhs(self.instances, coupling.plan, (self.nc, self.np_))

    # state vector layout: [controller states, plant states]
    def get_states(self) -> np.ndarray:
        return np.concatenate([self.sc.get(), self.sp.get()])

    def set_time_and_states(self, t: float, x: np.ndarray) -> None:
        for f in self.instances:
            f.set_time(t)
        self.sc.set(x[: self.nc])
        self.sp.set(x[self.nc :])

    def set_point(self, t: float, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Time and states of both FMUs, then the exchange of every output."""
        self.set_time_and_states(t, x)
        return self.coupling.exchange()

    def rhs(self, t: float, x: np.ndarray) -> np.ndarray:
        """Time and states of both FMUs, the exchange of the connected outputs, the derivatives."""
        self.n_rhs += 1
        if self.native is not None:
            return self.native(t, x)
        self.set_time_and_states(t, x)
        self.coupling.propagate()
        return np.concatenate([self.sc.derivatives(), self.sp.derivatives()])

    def event_iteration(self) -> tuple[float, bool, bool]:
        """fmi2NewDiscreteStates / fmi3UpdateDiscreteStates on both until neither needs more.

        Returns (earliest next event time or inf, terminate, states changed).
        """
        infos: list[DiscreteStates] = []
        terminate = changed = False
        for _ in range(MAX_EVENT_ITERATIONS):
            infos = [f.update_discrete_states() for f in self.instances]
            needed = any(info.needs_update for info in infos)
            terminate |= any(info.terminate for info in infos)
            changed |= any(info.values_changed for info in infos)
            # discrete changes of one FMU may change the other's inputs
            self.coupling.exchange()
            if not needed or terminate:
                break
        else:
            raise RunnerError(f"event iteration did not converge in {MAX_EVENT_ITERATIONS} rounds")
        t_next = math.inf
        for info in infos:
            if info.next_event_time is not None:
                t_next = min(t_next, info.next_event_time)
        return t_next, terminate, changed

    def handle_event(self, t: float, x: np.ndarray) -> tuple[float, bool, np.ndarray]:
        self.set_point(t, x)
        for f in self.instances:
            f.enter_event_mode()
        t_next, terminate, changed = self.event_iteration()
        for f in self.instances:
            f.enter_continuous_time_mode()
        if changed:
            x = self.get_states()
        self.set_point(t, x)
        return t_next, terminate, np.asarray(x, dtype=float)

    def completed_step(self, t: float, x: np.ndarray) -> tuple[bool, bool]:
        self.set_point(t, x)
        enter = term = False
        for f in self.instances:
            e, tm = f.completed_integrator_step()
            enter |= e
            term |= tm
        return enter, term


def output_grid(start: float, stop: float, output_interval: float) -> np.ndarray:
    if not output_interval > 0:
        raise RunnerError(f"output interval must be > 0, got {output_interval}")
    m = int(math.floor((stop - start) / output_interval + 1e-9))
    grid = start + output_interval * np.arange(m + 1)
    if stop - grid[-1] > 1e-9 * max(1.0, abs(stop)):
        grid = np.append(grid, stop)
    return grid


def me_instances(
    ctrl: FmuInstance,
    plant: FmuInstance,
    setup: Setup,
    start: float,
    stop: float,
    output_interval: float = 0.01,
    rtol: float = 1e-8,
    atol: float = 1e-8,
    method: str = "RK45",
    max_step: float = math.inf,
    progress: Progress | None = None,
    stats: dict[str, Any] | None = None,
    master: Master = Master.NATIVE,
) -> tuple[list[str], np.ndarray]:
    """Run the ME loop on two instantiated models (of either FMI version);
    `master` evaluates the right-hand side."""
    import scipy.integrate as si

    if method not in METHODS:
        raise RunnerError(f"unknown solver method '{method}' (one of {', '.join(METHODS)})")
    solver_cls = getattr(si, method)
    if not stop > start:
        raise RunnerError(f"stop time {stop} must be after start time {start}")
    grid = output_grid(start, stop, output_interval)
    eps = 1e-9 * max(1.0, abs(stop), abs(start))
    if max_step is None or not max_step > 0:
        max_step = math.inf

    coupling = initialize(ctrl, plant, setup, start, stop, tolerance=rtol)
    loop = Loop(ctrl, plant, setup, coupling, master)
    if loop.n == 0:
        raise RunnerError("neither FMU has continuous states; use --interface co-simulation")
    rec = Recorder(setup.names, len(grid))

    # after exitInitializationMode both FMUs are in event mode
    t_next, terminate, _ = loop.event_iteration()
    for f in loop.instances:
        f.enter_continuous_time_mode()
    x = loop.get_states()
    t = start
    k = 0
    n_steps = n_events = 0
    events: list[float] = []

    def sample_now(t_s: float, x_s: np.ndarray) -> None:
        yc, yp = loop.set_point(t_s, x_s)
        rec.record(t_s, yc, yp)

    try:
        while True:
            if k < len(grid) and abs(grid[k] - t) <= eps:
                sample_now(grid[k], x)
                k += 1
            if terminate or t >= stop - eps:
                break
            if t_next <= t + eps:
                if events and abs(events[-1] - t) <= eps:
                    # already handled at t: a stale/past nextEventTime is ignored
                    t_ev = math.inf
                else:
                    # an FMU asks for an event now (nextEventTime == t): handle it
                    t_ev = t
            else:
                t_ev = t_next
            seg_end = min(t_ev, stop)
            step_event = False
            if seg_end > t + eps:
                solver = solver_cls(loop.rhs, t, x, seg_end, rtol=rtol, atol=atol, max_step=max_step)
                while solver.status == "running":
                    msg = solver.step()
                    if solver.status == "failed":
                        raise RunnerError(f"{method} failed at t = {solver.t:.9g} s: {msg}")
                    n_steps += 1
                    t_new = solver.t
                    if k < len(grid) and grid[k] <= t_new + eps and grid[k] < seg_end - eps:
                        dense = solver.dense_output()
                        while k < len(grid) and grid[k] <= t_new + eps and grid[k] < seg_end - eps:
                            sample_now(grid[k], dense(grid[k]))
                            k += 1
                    enter, term = loop.completed_step(t_new, solver.y)
                    if progress is not None:
                        progress.update(t_new)
                    if term:
                        terminate = True
                        break
                    if enter and t_new < seg_end - eps:
                        step_event = True
                        break
                t, x = float(solver.t), np.array(solver.y, dtype=float)
                if abs(t - seg_end) <= eps:
                    t = seg_end
            else:
                t = seg_end
            if terminate:
                loop.set_point(t, x)
                break
            at_time_event = abs(t - t_ev) <= eps and t_ev <= stop + eps
            if step_event or at_time_event:
                n_events += 1
                events.append(t)
                t_next, terminate, x = loop.handle_event(t, x)
    except RunnerError:
        raise
    except Exception as e:
        raise RunnerError(f"model exchange failed at t = {t:.6g} s: {e}") from e
    if progress is not None:
        progress.update(stop)
    if stats is not None:
        stats.update(steps=n_steps, rhs_evaluations=loop.n_rhs, events=events, n_events=n_events)
    return rec.result()


def run_model_exchange(
    controller: Side | str,
    plant: Side | str,
    stop_time: float | None = None,
    output_interval: float = 0.01,
    params: Iterable[str] | dict[str, Any] | None = None,
    rtol: float = 1e-8,
    atol: float = 1e-8,
    method: str = "RK45",
    max_step: float = math.inf,
    start_time: float | None = None,
    progress: bool = False,
    setup: Setup | None = None,
    logging_on: bool = False,
    stats: dict[str, Any] | None = None,
    master: Master = Master.NATIVE,
) -> tuple[list[str], np.ndarray]:
    """Closed loop in Model Exchange, one scipy solver over both FMUs' states.

    Returns (column names, data array) sampled on the output grid.
    """
    if setup is None:
        setup = prepare(controller, plant, params)
    start, stop, _ = experiment_times(setup, start_time, stop_time, None)
    with instance_pair(setup, Interface.MODEL_EXCHANGE, logging_on) as (ctrl, plant_fmu):
        with Progress(start, stop, enabled=progress) as bar:
            return me_instances(
                ctrl, plant_fmu, setup, start, stop, output_interval, rtol, atol, method, max_step, bar, stats, master
            )
