"""Both FMUs instantiated and coupled: the vectorised real I/O, the closed-loop
exchange, the result table, the prepared setup, and the instances (of either
FMI version, through fmpy)."""

from __future__ import annotations

import shutil
from collections.abc import Callable, Iterable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

import numpy as np

from .connections import Connections, Side, build_connections, load_side, output_columns
from .errors import RunnerError
from .fmi import FmuInstance, Interface
from .fmpy_instance import instantiate
from .fmu_log import FmuLog
from .intermediate import IntermediateInputs
from .parameters import Assignment, parse_set, resolve_parameters


class RealIO:
    """One vectorised real get/set over a fixed list of value references, on a
    preallocated buffer (the instance binds its get/set call to both once)."""

    def __init__(self, instance: FmuInstance, vrs: Sequence[int]):
        self.vrs = [int(v) for v in vrs]
        self.n = len(self.vrs)
        self.buf = np.zeros(self.n)
        self._read, self._write = instance.bind_reals(self.vrs, self.buf)

    def get(self) -> np.ndarray:
        """Read the values; the returned array is an internal buffer (copy to keep)."""
        if self.n:
            self._read()
        return self.buf

    def set(self, values: Sequence[float] | np.ndarray) -> None:
        if self.n:
            self.buf[:] = values
            self._write()


class Coupling:
    """The closed-loop exchange: plant outputs -> controller inputs -> controller outputs -> plant inputs."""

    def __init__(
        self,
        ctrl_instance: FmuInstance,
        plant_instance: FmuInstance,
        controller: Side,
        plant: Side,
        connections: Connections,
    ):
        cout = controller.real_outputs
        pout = plant.real_outputs
        self.ctrl_out = RealIO(ctrl_instance, [v.valueReference for v in cout])
        self.plant_out = RealIO(plant_instance, [v.valueReference for v in pout])
        cidx = {v.name: i for i, v in enumerate(cout)}
        pidx = {v.name: i for i, v in enumerate(pout)}
        self.ctrl_in = RealIO(ctrl_instance, [b.valueReference for _, b in connections.to_controller])
        self.plant_in = RealIO(plant_instance, [b.valueReference for _, b in connections.to_plant])
        self.idx_to_ctrl = np.array([pidx[a.name] for a, _ in connections.to_controller], dtype=int)
        self.idx_to_plant = np.array([cidx[a.name] for a, _ in connections.to_plant], dtype=int)
        self.n_ctrl_out = len(cout)
        self.n_plant_out = len(pout)
        # only the connected outputs, in connection order (for `propagate`)
        self.plant_conn_out = RealIO(plant_instance, [a.valueReference for a, _ in connections.to_controller])
        self.ctrl_conn_out = RealIO(ctrl_instance, [a.valueReference for a, _ in connections.to_plant])

    def exchange(self) -> tuple[np.ndarray, np.ndarray]:
        """Propagate at the current time; returns (controller outputs, plant outputs) buffers."""
        yp = self.plant_out.get()
        self.ctrl_in.set(yp[self.idx_to_ctrl])
        yc = self.ctrl_out.get()
        self.plant_in.set(yc[self.idx_to_plant])
        return yc, yp

    def propagate(self) -> None:
        """The same propagation as `exchange`, reading only the connected outputs.

        For the steps whose outputs are not recorded: the plant then computes
        no Euler angles and the controller hands over 4 values, not 23.
        """
        self.ctrl_in.set(self.plant_conn_out.get())
        self.plant_in.set(self.ctrl_conn_out.get())


def derivative_transfer(
    ctrl_instance: FmuInstance, plant_instance: FmuInstance, connections: Connections, order: int
) -> Callable[[], None] | None:
    """The plant's output derivatives of orders 1..`order` of the outputs
    connected to the controller (the measurement), set as the controller's
    input derivatives: one get and one set call over one buffer. None for
    order 0 (nothing to hand over)."""
    if order < 1 or not connections.to_controller:
        return None
    orders = [k for k in range(1, order + 1) for _ in connections.to_controller]
    buf = np.zeros(len(orders))
    get = plant_instance.bind_output_derivatives(
        [a.valueReference for a, _ in connections.to_controller] * order, orders, buf
    )
    set_ = ctrl_instance.bind_input_derivatives(
        [b.valueReference for _, b in connections.to_controller] * order, orders, buf
    )

    def hand_over() -> None:
        get()
        set_()

    return hand_over


class Recorder:
    """Preallocated result table: t, controller outputs, plant outputs."""

    def __init__(self, names: list[str], n_rows: int):
        self.names = names
        self.data = np.full((n_rows, len(names)), np.nan)
        self.n = 0

    def record(self, t: float, yc: np.ndarray, yp: np.ndarray) -> None:
        row = self.data[self.n]
        row[0] = t
        nc = len(yc)
        row[1 : 1 + nc] = yc
        row[1 + nc : 1 + nc + len(yp)] = yp
        self.n += 1

    def result(self) -> tuple[list[str], np.ndarray]:
        return self.names, self.data[: self.n].copy()


@dataclass
class Setup:
    """Everything both loops need, derived from the two model descriptions."""

    controller: Side
    plant: Side
    connections: Connections
    assignments: list[Assignment]
    notes: list[str]
    #: the result table's columns
    names: list[str]


def prepare(
    controller: Side | str,
    plant: Side | str,
    params: Iterable[str] | dict[str, Any] | None = None,
    validate: bool = True,
) -> Setup:
    """Load/accept both sides, connect them, refuse missing variables, resolve parameters."""
    if not isinstance(controller, Side):
        controller = load_side(controller, "controller", validate=validate)
    if not isinstance(plant, Side):
        plant = load_side(plant, "plant", validate=validate)
    conns = build_connections(controller, plant)
    conns.check()
    assignments, notes = resolve_parameters(parse_set(params), controller, plant, conns)
    return Setup(controller, plant, conns, assignments, notes, output_columns(controller, plant))


def default_experiment(side: Side) -> dict[str, float | None]:
    de = getattr(side.md, "defaultExperiment", None)
    out: dict[str, float | None] = {}
    for key in ("startTime", "stopTime", "stepSize", "tolerance"):
        v = getattr(de, key, None) if de is not None else None
        out[key] = float(v) if v is not None else None
    return out




class Instance:
    """An extracted and instantiated FMU of either FMI version; close() frees and cleans up.
    `log` holds the FMU's messages (printed too unless `echo_log` is off)."""

    def __init__(
        self,
        side: Side,
        interface: Interface,
        logging_on: bool = False,
        echo_log: bool = True,
        intermediate: IntermediateInputs | None = None,
    ):
        from fmpy import extract

        if side.path is None:
            raise RunnerError(f"{side.role}: no FMU path to load")
        cs = interface is Interface.CO_SIMULATION
        iface = side.md.coSimulation if cs else side.md.modelExchange
        if iface is None:
            raise RunnerError(f"{side.role} FMU {side.path} does not support {interface.fmi_name}")
        self.log = FmuLog(echo_log)
        self.dir = extract(side.path)
        try:
            self.instance = instantiate(
                side.fmi_version, side.md, self.dir, interface, side.role, logging_on, self.log, intermediate
            )
        except Exception as e:
            self.log.close()
            shutil.rmtree(self.dir, ignore_errors=True)
            said = self.log.last_problem()  # the FMU's own reason (not echoed in a campaign)
            raise RunnerError(
                f"cannot load/instantiate {side.role} FMU {side.path} (FMI {side.fmi_version.value}): {e}"
                + (f"; the FMU said: {said}" if said else "")
            ) from e

    def close(self, terminate: bool) -> None:
        try:
            if terminate:
                try:
                    self.instance.terminate()
                except Exception:
                    pass
            try:
                self.instance.free()
            except Exception:
                pass
        finally:
            self.log.close()
            shutil.rmtree(self.dir, ignore_errors=True)


@contextmanager
def instance_pair(
    setup: Setup, interface: Interface, logging_on: bool = False, intermediate: IntermediateInputs | None = None
) -> Iterator[tuple[FmuInstance, FmuInstance]]:
    """The controller and plant instances of `setup` for `interface`, both
    terminated and freed on exit, also when the second fails to load; the
    controller with `intermediate` (FMI 3.0 Intermediate Update Mode)."""
    ci = Instance(setup.controller, interface, logging_on, intermediate=intermediate)
    pi = None
    try:
        pi = Instance(setup.plant, interface, logging_on)
        yield ci.instance, pi.instance
    finally:
        if pi is not None:
            pi.close(terminate=True)
        ci.close(terminate=True)
