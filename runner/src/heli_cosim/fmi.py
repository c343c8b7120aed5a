"""What the runner knows of FMI itself: the versions it runs, the two
interfaces, the parts of fmpy's objects it reads, and the version-neutral
instance both loops drive (``fmpy_instance.Fmi2Instance`` and
``Fmi3Instance`` implement it over fmpy, which has no type annotations)."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from enum import Enum
from typing import Any, Protocol

import numpy as np

from .errors import RunnerError

#: An fmpy FMU object (``FMU2Slave``, ``FMU3Model``, ...) or a test double
#: with the same method names.
FMU = Any

# fmpy's type names of both versions (FMI 2.0's Real and Integer are FMI 3.0's
# Float64 and Int32; Enumeration, Boolean and String keep their names)
FLOAT_TYPES = frozenset({"Real", "Float32", "Float64"})
INTEGER_TYPES = frozenset({"Integer", "Enumeration"} | {f"{u}Int{b}" for u in ("", "U") for b in (8, 16, 32, 64)})
#: The 64-bit real of either version: what the coupling moves between the FMUs.
REAL_TYPES = frozenset({"Real", "Float64"})


class Variable(Protocol):
    """What the runner reads of an fmpy ``ScalarVariable`` (FMI 2.0) or model variable (FMI 3.0)."""

    name: str
    valueReference: int
    #: FMI 2.0: "Real", "Integer", "Enumeration", "Boolean", "String";
    #: FMI 3.0: "Float64", "Int32", ... (fmpy spells the element name)
    type: str
    causality: str
    variability: str
    start: Any
    description: str | None
    #: its unit, or None: then its declared type's (FMI 2.0's and 3.0's TypeDefinitions)
    unit: str | None
    declaredType: Any


def is_real(v: Variable) -> bool:
    return v.type in REAL_TYPES


class FmiVersion(Enum):
    """The FMI versions heli-cosim runs; the value is modelDescription.xml's ``fmiVersion``."""

    FMI2 = "2.0"
    FMI3 = "3.0"

    @classmethod
    def of(cls, fmi_version: str | None, what: str) -> FmiVersion:
        """The version of a model description; `what` names the FMU in the error."""
        try:
            return cls(fmi_version)
        except ValueError:
            known = " and ".join(v.value for v in cls)
            raise RunnerError(
                f"{what}: fmiVersion {fmi_version!r} is not supported (heli-cosim runs FMI {known})"
            ) from None


class Interface(Enum):
    """The FMI interface both FMUs are instantiated for; the value is the
    CLI's ``--interface`` spelling."""

    CO_SIMULATION = "co-simulation"
    MODEL_EXCHANGE = "model-exchange"

    @property
    def fmi_name(self) -> str:
        """As the FMI standard writes it, for messages."""
        return "Co-Simulation" if self is Interface.CO_SIMULATION else "Model Exchange"


@dataclass(frozen=True)
class DiscreteStates:
    """What an FMU answers to fmi2NewDiscreteStates / fmi3UpdateDiscreteStates."""

    needs_update: bool
    terminate: bool
    values_changed: bool
    #: None when the FMU defines no next time event
    next_event_time: float | None


#: A call bound to its value references and a buffer: it reads values into
#: the buffer or writes the buffer.
BoundCall = Callable[[], object]
#: Two calls bound to one list of value references and one buffer: the
#: first reads the values into the buffer, the second writes the buffer.
RealTransfer = tuple[BoundCall, BoundCall]


class FmuInstance(Protocol):
    """One instantiated FMU as the Co-Simulation and Model Exchange loops drive
    it, whatever its FMI version. States and derivatives go through ctypes
    pointers to the loop's own buffers; pointer arguments are typed Any
    (ctypes' pointer types are not generic to mypy)."""

    #: "controller" or "plant", for messages
    role: str
    #: fmpy's object underneath (the benchmark points its C functions elsewhere)
    fmu: FMU

    @property
    def version(self) -> FmiVersion: ...

    def setup_experiment(self, tolerance: float | None, start: float, stop: float | None) -> None:
        """The experiment before initialization (FMI 3.0 takes it in enter_initialization_mode)."""

    def enter_initialization_mode(self) -> None: ...

    def exit_initialization_mode(self) -> None: ...

    def set_values(self, type_name: str, vrs: Sequence[int], values: Sequence[Any]) -> None:
        """One set call for variables of the model description's type `type_name`."""

    def bind_reals(self, vrs: Sequence[int], buf: np.ndarray) -> RealTransfer: ...

    def bind_output_derivatives(self, vrs: Sequence[int], orders: Sequence[int], buf: np.ndarray) -> BoundCall:
        """A call that reads the derivative of order ``orders[i]`` of output
        ``vrs[i]`` into ``buf[i]`` (fmi2GetRealOutputDerivatives / fmi3GetOutputDerivatives)."""

    def bind_input_derivatives(self, vrs: Sequence[int], orders: Sequence[int], buf: np.ndarray) -> BoundCall:
        """A call that sets ``buf[i]`` as the derivative of order ``orders[i]``
        of input ``vrs[i]`` (fmi2SetRealInputDerivatives; FMI 3.0 has none)."""

    def do_step(self, t: float, h: float) -> None: ...

    def set_time(self, t: float) -> None: ...

    def set_continuous_states(self, px: Any, nx: int) -> None: ...

    def get_continuous_states(self, px: Any, nx: int) -> None: ...

    def get_derivatives(self, pdx: Any, nx: int) -> None: ...

    def get_directional_derivative(
        self, unknowns: Sequence[int], knowns: Sequence[int], seed: Sequence[float]
    ) -> list[float]:
        """d(unknowns) along `seed` over `knowns`, one value per unknown
        (fmi2GetDirectionalDerivative / fmi3GetDirectionalDerivative)."""

    def enter_event_mode(self) -> None: ...

    def enter_continuous_time_mode(self) -> None: ...

    def update_discrete_states(self) -> DiscreteStates: ...

    def completed_integrator_step(self) -> tuple[bool, bool]:
        """(enter event mode, terminate simulation)."""

    def terminate(self) -> None:
        """Terminate an instance that left initialization mode; one that never did is only freed."""

    def reset(self) -> None:
        """Back to the state after instantiation, for another run: terminate
        (as `terminate`), then fmi2Reset / fmi3Reset."""

    def free(self) -> None: ...

    def c_functions(self, names: Sequence[str]) -> tuple[int, dict[str, int]] | None:
        """The instance's handle and the addresses of those of its C functions
        `names` it has, by FMI name, for the native master (None: it has none,
        e.g. a test double)."""
