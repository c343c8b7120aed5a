"""The master's half of FMI 3.0 Intermediate Update Mode, the FMI 3.0 form of
FMI 2.0's input derivatives: FMI 3.0 lets the importer, not the FMU, evaluate
the inputs' extrapolation. The controller calls back at each time inside its
step where it evaluates its inputs (its RK4 stages); the callback sets them
extrapolated from the plant's output derivatives at the communication point:
u + u' s (+ u'' s^2/2), and the measured attitude on SO(3),
R exp((w s + w' s^2/2)^x) with w = (R^T R')^v, w' = (R^T R'')^v (the
antisymmetric part), as the FMI 2.0 controller does with input derivatives.

`IntermediateInputs` is the fmpy master's answer, in Python; the native
master answers in heli_cosim_native (the same operations: numpy's 3x3
products are OpenBLAS's fused multiply-adds, its sin and cos the C
library's) with the callback `native.NativeIntermediate` names. Either is
made before the controller is instantiated: its `callback` and `required`
go to fmi3InstantiateCoSimulation."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

from .errors import RunnerError

if TYPE_CHECKING:
    from .coupling import DerivativeTransfer
    from .fmi import BoundCall, FmuInstance


class IntermediateCallback(Protocol):
    """What an FMI 3.0 Co-Simulation instance is instantiated with to take
    its inputs inside its steps."""

    #: the fmi3IntermediateUpdateCallback: a Python function, or the address
    #: of a native one
    callback: Any
    #: requiredIntermediateVariables: the inputs it sets
    required: list[int]


#: What each instance (controller, plant) is instantiated with to take its
#: inputs inside its steps, if anything.
Intermediates = tuple[IntermediateCallback | None, IntermediateCallback | None]


def callback_failed(e: BaseException) -> RunnerError:
    """The error a failure inside the callback raises (from `e`) once the step returns."""
    return RunnerError(f"the intermediate-update callback failed: {e}")


def vee(m: np.ndarray) -> np.ndarray:
    """(m - m^T)/2 as a vector: the w of a skew-symmetric w^x."""
    return 0.5 * np.array([m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]])


def so3_exp(w: np.ndarray) -> np.ndarray:
    """exp(w^x) by Rodrigues' formula (its series near w = 0)."""
    theta2 = float(w @ w)
    k = np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])
    if theta2 < 1e-12:
        a, b = 1.0 - theta2 / 6.0, 0.5 - theta2 / 24.0
    else:
        theta = np.sqrt(theta2)
        a, b = np.sin(theta) / theta, (1.0 - np.cos(theta)) / theta2
    return np.eye(3) + a * k + b * (k @ k)


class IntermediateInputs:
    """The target's inputs of an intermediate transfer (the controller's,
    connected to plant outputs), extrapolated for its intermediate-update
    callback. Made before the target is instantiated, bound to the pair once
    initialised (`bind`), told each communication point (`start_step`)."""

    def __init__(self, transfer: DerivativeTransfer):
        #: requiredIntermediateVariables: the inputs it sets
        self.required = list(transfer.inputs)
        self._attitude = None if transfer.attitude is None else list(transfer.attitude)
        self._values = np.zeros(len(self.required))
        self._order = 0
        self._t = 0.0
        self._base = np.zeros(len(self.required))
        self._rates = np.zeros((0, len(self.required)))
        self._r0 = np.eye(3)
        self._body_rates: list[np.ndarray] = []
        self._read_rates: BoundCall = lambda: None
        self._write: BoundCall = lambda: None
        #: the first exception raised inside the callback (ctypes cannot pass it on)
        self.error: BaseException | None = None

        #: fmi3IntermediateUpdateCallback (fmpy wraps it and keeps the C
        #: function alive with the instance)
        self.callback = self._update

    def bind(
        self, order: int, base: np.ndarray, target: FmuInstance, rates: np.ndarray, read_rates: BoundCall
    ) -> None:
        """Extrapolate to `order` (1 or 2) from `base`, the target's inputs as
        set at each communication point, and `rates` (orders 1..`order` of
        each input, one block an order), which `read_rates` reads there
        (`coupling.rates_call`)."""
        if order < 1:
            raise RunnerError(f"intermediate inputs need an extrapolation order >= 1, not {order}")
        n = len(self.required)
        self._order, self._base = order, base
        self._rates = rates.reshape(order, n)
        self._read_rates = read_rates
        _, self._write = target.bind_reals(self.required, self._values)

    def start_step(self, t: float) -> None:
        """The communication point `t`: the rates there (read after the
        source's new inputs are set), and the attitude's body rates."""
        self._t = t
        self._read_rates()
        if self._attitude is not None:
            r0 = self._base[self._attitude].reshape(3, 3)
            self._r0 = r0.copy()
            self._body_rates = [vee(r0.T @ rate[self._attitude].reshape(3, 3)) for rate in self._rates]

    def check(self) -> None:
        """Raise what the callback met during the last step, if anything."""
        if self.error is not None:
            e, self.error = self.error, None
            raise callback_failed(e) from e

    def _update(
        self,
        environment: Any,
        time: float,
        set_requested: bool,
        get_allowed: bool,
        step_finished: bool,
        can_return_early: bool,
        early_return_requested: Any,
        early_return_time: Any,
    ) -> None:
        if not set_requested or self.error is not None:
            return
        try:
            s = time - self._t
            u = self._values
            u[:] = self._base
            u += self._rates[0] * s
            if self._order > 1:
                u += self._rates[1] * (0.5 * s * s)
            if self._attitude is not None:
                w = self._body_rates[0] * s
                if self._order > 1:
                    w = w + self._body_rates[1] * (0.5 * s * s)
                u[self._attitude] = (self._r0 @ so3_exp(w)).ravel()
            self._write()
        except BaseException as e:  # noqa: BLE001 - handed to the master after the step
            self.error = e
