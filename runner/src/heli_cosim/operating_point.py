"""One FMU of either FMI version instantiated for Model Exchange and held at
t = 0 in continuous-time mode: the point (states, inputs) set by name or
vector, the derivatives and outputs read, and Jacobian blocks from the FMU's
own directional derivatives (fmi2/fmi3GetDirectionalDerivative). What the
trim and the linearisation stand on; loaded, instantiated and driven through
``instances.Instance`` and ``fmi.FmuInstance``, as the closed loops are."""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from collections.abc import Iterable, Mapping, Sequence

import numpy as np

from .connections import load_side
from .coupling import RealIO
from .errors import RunnerError
from .fmi import FmiVersion, Interface, Variable
from .fmu_log import problems_during
from .instances import Instance
from .modelexchange import MAX_EVENT_ITERATIONS, States
from .parameters import Assignment, apply_assignments, convert_value


def provides_directional_derivatives(md: object, unzip_dir: str, version: FmiVersion) -> bool:
    """Model Exchange's providesDirectionalDerivative (FMI 2.0) or
    providesDirectionalDerivatives (FMI 3.0). fmpy reads only the FMI 2.0
    spelling, so FMI 3.0's is read from the extracted modelDescription.xml."""
    if version is FmiVersion.FMI2:
        return bool(getattr(getattr(md, "modelExchange", None), "providesDirectionalDerivative", False))
    root = ET.parse(os.path.join(unzip_dir, "modelDescription.xml")).getroot()
    me = root.find("ModelExchange")
    return me is not None and me.get("providesDirectionalDerivatives") in ("true", "1")


class OperatingPoint:
    """The FMU at `path` (the `role` names it in messages), initialised with
    the given parameters or inputs (name -> value) and in continuous-time
    mode; ``close()`` frees it."""

    def __init__(self, path: str, role: str, parameters: Mapping[str, float] | None = None):
        side = load_side(path, role)
        md = side.md
        #: its model description and archive, as the runner reads them
        self.side = side
        self.role, self.path = role, path
        self.what = f"{role} FMU {path}"
        self.variables: dict[str, Variable] = side.by_name
        #: the continuous states' names, in state order
        self.state_names: list[str] = [d.variable.derivative.name for d in md.derivatives]
        self.derivative_names: list[str] = [d.variable.name for d in md.derivatives]
        self.output_names: list[str] = [o.variable.name for o in md.outputs]
        self.input_names: list[str] = [v.name for v in md.modelVariables if v.causality == "input"]
        self.nx = len(self.state_names)
        self._held = Instance(side, Interface.MODEL_EXCHANGE)
        self.instance = self._held.instance
        with problems_during() as said:
            try:
                self.provides_directional_derivative = provides_directional_derivatives(
                    md, self._held.dir, side.fmi_version
                )
                self._initialize(parameters or {})
            except RunnerError:
                self.close()
                raise
            except Exception as e:  # an FMU refused (fmpy raises FMICallException): its reason
                self.close()
                raise RunnerError(f"cannot initialise {self.what}: {said[-1] if said else e}") from e
        self._states = States(self.instance, self.nx)
        #: one vectorised real get/set per list of names asked for
        self._io: dict[tuple[str, ...], RealIO] = {}

    def _initialize(self, parameters: Mapping[str, float]) -> None:
        instance = self.instance
        instance.setup_experiment(None, 0.0, None)
        assignments = [Assignment(self.role, v, convert_value(v, value)) for v, value in self._by_name(parameters)]
        apply_assignments(instance, assignments)
        instance.enter_initialization_mode()
        instance.exit_initialization_mode()
        for _ in range(MAX_EVENT_ITERATIONS):
            if not instance.update_discrete_states().needs_update:
                break
        else:
            raise RunnerError(f"{self.what}: the event iteration did not converge in {MAX_EVENT_ITERATIONS} rounds")
        instance.enter_continuous_time_mode()

    def _by_name(self, values: Mapping[str, float]) -> list[tuple[Variable, float]]:
        return [(self.variable(name), value) for name, value in values.items()]

    def close(self) -> None:
        self._held.close(terminate=True)

    def __enter__(self) -> OperatingPoint:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ---- variables -----------------------------------------------------

    def variable(self, name: str) -> Variable:
        try:
            return self.variables[name]
        except KeyError:
            raise RunnerError(f"{self.what} has no variable '{name}'") from None

    def vrs(self, names: Iterable[str]) -> list[int]:
        return [int(self.variable(n).valueReference) for n in names]

    def _real_io(self, names: Sequence[str]) -> RealIO:
        key = tuple(names)
        io = self._io.get(key)
        if io is None:
            io = self._io[key] = RealIO(self.instance, self.vrs(key))
        return io

    def set_reals(self, names: Sequence[str], values: Sequence[float] | np.ndarray) -> None:
        self._real_io(names).set(values)

    def reals(self, names: Sequence[str]) -> np.ndarray:
        return self._real_io(names).get().copy()

    # ---- continuous states ----------------------------------------------

    def states(self) -> np.ndarray:
        return self._states.get()

    def set_states(self, x: Sequence[float] | np.ndarray) -> None:
        self._states.set(np.asarray(x, dtype=float))

    def derivatives(self) -> np.ndarray:
        return self._states.derivatives().copy()

    # ---- exact Jacobians ------------------------------------------------

    def directional_derivative(
        self, unknowns: Sequence[str], knowns: Sequence[str], seed: Sequence[float] | np.ndarray
    ) -> np.ndarray:
        """d(unknowns) along `seed` over `knowns`, from the FMU's directional derivatives."""
        if not self.provides_directional_derivative:
            raise RunnerError(
                f"{self.what} does not provide directional derivatives "
                "(providesDirectionalDerivative(s)=\"true\" in Model Exchange is needed)"
            )
        return np.array(
            self.instance.get_directional_derivative(self.vrs(unknowns), self.vrs(knowns), [float(x) for x in seed])
        )

    def jacobian(self, unknowns: Sequence[str], knowns: Sequence[str]) -> np.ndarray:
        """d(unknowns)/d(knowns), one directional derivative per known."""
        if not knowns:
            return np.zeros((len(unknowns), 0))
        columns = [self.directional_derivative(unknowns, [k], [1.0]) for k in knowns]
        return np.column_stack(columns)
