"""The coupling of the two instances, described once and executed by either
master. `CouplingPlan` says which outputs set which inputs and in which
order (`Link`), and which output derivatives go where each step
(`DerivativeTransfer`); the fmpy master executes it here over the
instances' bound calls (`Coupling`, `input_derivative_call`), the native
master hands the same plan to heli_cosim_native (`native`).

The instances are numbered as the plan names them: `CONTROLLER` 0, `PLANT` 1.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .fmi import BoundCall, FmiVersion, FmuInstance, Variable

if TYPE_CHECKING:
    from .setup import Setup

CONTROLLER, PLANT = 0, 1

#: the measured attitude's entries, row by row (extrapolated on SO(3))
ATTITUDE = [f"R_{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)]


@dataclass(frozen=True)
class Link:
    """One direction of the exchange: every real output of `source` (what a
    recorded step reads), the positions in `outputs` of those connected to
    `target` (in connection order), and the inputs of `target` they set."""

    source: int
    target: int
    outputs: tuple[int, ...]
    connected: tuple[int, ...]
    inputs: tuple[int, ...]

    @property
    def connected_outputs(self) -> tuple[int, ...]:
        """What a step that records nothing reads."""
        return tuple(self.outputs[i] for i in self.connected)


@dataclass(frozen=True)
class Feedthrough:
    """What a source's output derivatives leave out when it was not told its
    inputs' rates (FMI 3.0 has no input derivatives; an FMI 2.0 source whose
    inputs are held got none): its direct feedthrough along them, the
    directional derivative of its outputs over its `inputs` along the first
    output derivatives of `rate_outputs` of `rate_source` (which feeds
    those inputs)."""

    rate_source: int
    rate_outputs: tuple[int, ...]
    inputs: tuple[int, ...]


@dataclass(frozen=True)
class DerivativeTransfer:
    """The derivatives of orders 1..`order` of the source's `outputs`, read
    each step after the exchange (with its `feedthrough` added to the first,
    if any) and handed to the target's `inputs`: set as its input
    derivatives (FMI 2.0), or, `intermediate`, its inputs set extrapolated
    from them whenever it calls back inside its step (FMI 3.0 Intermediate
    Update Mode; `attitude`: the positions in `inputs` of R_11..R_33,
    extrapolated on SO(3))."""

    source: int
    target: int
    outputs: tuple[int, ...]
    inputs: tuple[int, ...]
    order: int
    intermediate: bool = False
    attitude: tuple[int, ...] | None = None
    feedthrough: Feedthrough | None = None

    @classmethod
    def across(
        cls,
        source: int,
        target: int,
        connections: Sequence[tuple[Variable, Variable]],
        order: int,
        intermediate: bool,
        attitude: tuple[int, ...] | None = None,
        feedthrough: Feedthrough | None = None,
    ) -> DerivativeTransfer:
        """The transfer over `connections` (source output, target input)."""
        outputs, inputs = _vrs(a for a, _ in connections), _vrs(b for _, b in connections)
        return cls(source, target, outputs, inputs, order, intermediate, attitude, feedthrough)

    @property
    def orders(self) -> list[int]:
        """The order of each value of a call over `outputs`, once per order."""
        return [k for k in range(1, self.order + 1) for _ in self.outputs]


@dataclass(frozen=True)
class CouplingPlan:
    """What a step exchanges, in order: plant outputs -> controller inputs,
    then controller outputs -> plant inputs (`links`); then the output
    derivatives handed over, in order (`transfers`)."""

    links: tuple[Link, ...]
    transfers: tuple[DerivativeTransfer, ...] = ()

    @classmethod
    def of(cls, setup: Setup, order: int = 0, plant_order: int = 0) -> CouplingPlan:
        """The plan of `setup` with the plant's output derivatives of orders
        1..`order` handed to the controller, then the controller's of orders
        1..`plant_order` to the plant (none for 0)."""
        to_ctrl, to_plant = setup.connections.to_controller, setup.connections.to_plant
        cout, pout = setup.controller.real_outputs, setup.plant.real_outputs
        cidx = {v.name: i for i, v in enumerate(cout)}
        pidx = {v.name: i for i, v in enumerate(pout)}
        links = (
            Link(PLANT, CONTROLLER, _vrs(pout), tuple(pidx[a.name] for a, _ in to_ctrl), _vrs(b for _, b in to_ctrl)),
            Link(CONTROLLER, PLANT, _vrs(cout), tuple(cidx[a.name] for a, _ in to_plant), _vrs(b for _, b in to_plant)),
        )
        transfers: list[DerivativeTransfer] = []
        fmi3_controller = setup.controller.fmi_version is FmiVersion.FMI3
        if order >= 1 and to_ctrl:
            names = [b.name for _, b in to_ctrl]
            attitude = None
            if fmi3_controller and all(n in names for n in ATTITUDE):
                attitude = tuple(names.index(n) for n in ATTITUDE)
            transfers.append(DerivativeTransfer.across(PLANT, CONTROLLER, to_ctrl, order, fmi3_controller, attitude))
        if plant_order >= 1 and to_plant:
            # The controller's outputs move with its inputs too: its output
            # derivatives know that only from input derivatives (FMI 2.0,
            # when they are handed over), else the feedthrough is added.
            told = order >= 1 and not fmi3_controller
            feedthrough = None
            if not told and to_ctrl:
                feedthrough = Feedthrough(PLANT, _vrs(a for a, _ in to_ctrl), _vrs(b for _, b in to_ctrl))
            fmi3_plant = setup.plant.fmi_version is FmiVersion.FMI3
            transfers.append(
                DerivativeTransfer.across(CONTROLLER, PLANT, to_plant, plant_order, fmi3_plant, None, feedthrough)
            )
        return cls(links, tuple(transfers))

    def intermediate(self, target: int) -> DerivativeTransfer | None:
        """The transfer answered in `target`'s intermediate-update callback, if any."""
        return next((t for t in self.transfers if t.intermediate and t.target == target), None)


def _vrs(variables: Iterable[Variable]) -> tuple[int, ...]:
    return tuple(int(v.valueReference) for v in variables)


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


class LinkIO:
    """A `Link` bound to its two instances."""

    def __init__(self, link: Link, instances: Sequence[FmuInstance]):
        self.link = link
        self.outputs = RealIO(instances[link.source], link.outputs)
        self.connected_outputs = RealIO(instances[link.source], link.connected_outputs)
        self.inputs = RealIO(instances[link.target], link.inputs)
        self.index = np.array(link.connected, dtype=int)

    def exchange(self) -> np.ndarray:
        """Every output of the source, the connected ones to the target; the outputs' buffer."""
        y = self.outputs.get()
        self.inputs.set(y[self.index])
        return y

    def propagate(self) -> None:
        """The connected outputs only, to the target."""
        self.inputs.set(self.connected_outputs.get())


class Coupling:
    """The closed-loop exchange of a plan on the two instances (controller, plant)."""

    def __init__(self, plan: CouplingPlan, instances: Sequence[FmuInstance]):
        self.plan = plan
        self.links = [LinkIO(link, instances) for link in plan.links]

    def exchange(self) -> tuple[np.ndarray, np.ndarray]:
        """Propagate at the current time; returns (controller outputs, plant outputs) buffers."""
        outputs = [np.zeros(0), np.zeros(0)]
        for link in self.links:
            outputs[link.link.source] = link.exchange()
        return outputs[CONTROLLER], outputs[PLANT]

    def propagate(self) -> None:
        """The same propagation as `exchange`, reading only the connected outputs.

        For the steps whose outputs are not recorded: the plant then computes
        no Euler angles and the controller hands over 4 values, not 23.
        """
        for link in self.links:
            link.propagate()

    def inputs(self, target: int) -> np.ndarray:
        """The buffer of the inputs last set to `target` (in connection order)."""
        return next(link.inputs.buf for link in self.links if link.link.target == target)


def rates_call(transfer: DerivativeTransfer, instances: Sequence[FmuInstance]) -> tuple[np.ndarray, BoundCall]:
    """The buffer of a transfer's rates (orders 1..order of its outputs, one
    block an order) and the call that reads them: the source's output
    derivatives, and its feedthrough added to the first block."""
    orders = transfer.orders
    buf = np.zeros(len(orders))
    source = instances[transfer.source]
    get = source.bind_output_derivatives(list(transfer.outputs) * transfer.order, orders, buf)
    f = transfer.feedthrough
    if f is None:
        return buf, get
    seed = np.zeros(len(f.rate_outputs))
    get_seed = instances[f.rate_source].bind_output_derivatives(list(f.rate_outputs), [1] * len(seed), seed)
    unknowns, knowns, n = list(transfer.outputs), list(f.inputs), len(transfer.outputs)

    def read() -> None:
        get()
        get_seed()
        buf[:n] += np.array(source.get_directional_derivative(unknowns, knowns, seed.tolist()))

    return buf, read


def input_derivative_call(transfer: DerivativeTransfer, instances: Sequence[FmuInstance]) -> BoundCall:
    """A transfer delivered as input derivatives: the read of its rates
    (`rates_call`) and one set of the target's input derivatives over one
    buffer."""
    buf, read = rates_call(transfer, instances)
    set_ = instances[transfer.target].bind_input_derivatives(
        list(transfer.inputs) * transfer.order, transfer.orders, buf
    )

    def hand_over() -> None:
        read()
        set_()

    return hand_over
