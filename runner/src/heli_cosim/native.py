"""The native master: heli_cosim_native (the Rust extension in
heli-cosim-native/, which scripts/setup.sh builds with maturin) executes a
`CouplingPlan` on the instances fmpy made, through the C functions fmpy
loaded (`FmuInstance.c_functions`), with no Python per step: the
Co-Simulation steps (`NativeSteps`), FMI 3.0's intermediate update
answered natively (`NativeIntermediate`), and the Model Exchange
right-hand side (`NativeRhs`). What fails there is raised as the fmpy
master raises it: fmpy's own FMICallException for a failed call, the
runner's errors for an FMI 3.0 step that ended early and for a refused
intermediate set."""

from __future__ import annotations

from collections.abc import Sequence
from types import ModuleType
from typing import TYPE_CHECKING, Any

import numpy as np

from .coupling import CouplingPlan
from .errors import RunnerError
from .fmi import FmiVersion, FmuInstance
from .fmpy_instance import step_ended
from .intermediate import callback_failed

if TYPE_CHECKING:
    from .coupling import DerivativeTransfer
    from .recorder import Recorder


def module() -> ModuleType:
    """heli_cosim_native, or an error that says how to get it."""
    try:
        import heli_cosim_native
    except ImportError as e:
        raise RunnerError(
            f"the native master needs the extension heli_cosim_native ({e}): scripts/setup.sh builds it "
            "(pip install ./heli-cosim-native, with maturin); or fly the fmpy master",
            about="master",
        ) from None
    return heli_cosim_native


def _version(instance: FmuInstance) -> int:
    return 2 if instance.version is FmiVersion.FMI2 else 3


def functions(instance: FmuInstance) -> tuple[str, ...]:
    """The C functions the native master calls on `instance` (the
    extension's list for its FMI version)."""
    return tuple(module().functions(_version(instance)))


def _fmus(instances: Sequence[FmuInstance]) -> list[tuple[int, int, dict[str, int]]]:
    out = []
    for instance in instances:
        loaded = instance.c_functions(functions(instance))
        if loaded is None:
            raise RunnerError(
                f"the native master drives instances through the C functions fmpy loaded; the {instance.role} "
                f"instance ({type(instance.fmu).__name__}) has none: fly the fmpy master",
                about="master",
            )
        out.append((_version(instance), *loaded))
    return out


def _links(plan: CouplingPlan) -> list[tuple[int, int, list[int], list[int], list[int]]]:
    return [(k.source, k.target, list(k.outputs), list(k.connected), list(k.inputs)) for k in plan.links]


def _transfer(plan: CouplingPlan, t: DerivativeTransfer) -> tuple[Any, ...]:
    link = None
    if t.intermediate:
        link = next(i for i, k in enumerate(plan.links) if k.target == t.target)
    attitude = None if t.attitude is None else list(t.attitude)
    f = t.feedthrough
    along = None if f is None else (f.rate_source, list(f.rate_outputs), list(f.inputs))
    return (t.source, t.target, list(t.outputs), list(t.inputs), t.order, link, attitude, along)


def raised(e: Exception, instances: Sequence[FmuInstance]) -> Exception:
    """What the fmpy master raises where the native one raised `e`."""
    from fmpy.fmi1 import FMICallException

    native = module()
    if isinstance(e, native.CallError):
        function, status = e.args
        return FMICallException(function=function, status=status)
    if isinstance(e, native.StepEnded):
        side, terminate, early_return, last_time, t, h = e.args
        return step_ended(instances[side].role, t, h, terminate, early_return, last_time) or e
    if isinstance(e, native.CallbackError):
        function, status = e.args
        return callback_failed(FMICallException(function=function, status=status))
    return e


class NativeIntermediate:
    """The native answerer's callback, for an FMI 3.0 target of an
    intermediate transfer (the loop answers its calls)."""

    def __init__(self, transfer: DerivativeTransfer):
        self.required = list(transfer.inputs)
        self.callback = module().intermediate_update_address()


class NativeSteps:
    """heli-cosim's Co-Simulation steps of `plan` on two initialised
    instances, recorded into `rec` on `grid`: t_k = start + k step for
    k < n_steps, a record every `every` steps (`cosim.TimeGrid`)."""

    def __init__(
        self, instances: Sequence[FmuInstance], plan: CouplingPlan, grid: tuple[float, float, int, int], rec: Recorder
    ):
        self.instances, self.rec = instances, rec
        self._loop = module().CsLoop(
            _fmus(instances), _links(plan), [_transfer(plan, t) for t in plan.transfers], grid, rec.data
        )

    @property
    def k(self) -> int:
        return int(self._loop.k)

    @property
    def t(self) -> float:
        return float(self._loop.t)

    def run(self, k_end: int) -> None:
        try:
            self._loop.run(k_end)
        except Exception as e:
            raise raised(e, self.instances) from None
        finally:
            self.rec.n = self._loop.recorded

    def finish(self) -> None:
        try:
            self._loop.finish()
        except Exception as e:
            raise raised(e, self.instances) from None
        finally:
            self.rec.n = self._loop.recorded


class NativeRhs:
    """The Model Exchange right-hand side of `plan` on two instances with
    `states` continuous states each: one native call an evaluation."""

    def __init__(self, instances: Sequence[FmuInstance], plan: CouplingPlan, states: tuple[int, int]):
        self.instances = instances
        self.n = states[0] + states[1]
        self._rhs = module().MeRhs(_fmus(instances), _links(plan), states)

    def __call__(self, t: float, x: np.ndarray) -> np.ndarray:
        dx = np.empty(self.n)
        try:
            self._rhs.evaluate(t, np.ascontiguousarray(x, dtype=float), dx)
        except Exception as e:
            raise raised(e, self.instances) from None
        return dx
