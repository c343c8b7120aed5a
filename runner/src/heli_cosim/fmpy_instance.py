"""The version-neutral instance (``fmi.FmuInstance``) over fmpy: ``Fmi2Instance``
over ``FMU2Slave`` / ``FMU2Model``, ``Fmi3Instance`` over ``FMU3Slave`` /
``FMU3Model`` (or test doubles with their method names). What the two
versions share lives in ``FmpyInstance``; each subclass holds only what
FMI 3.0 changed: the experiment passed to enterInitializationMode, doStep's
results, the names of derivatives and discrete-state updates, and the types."""

from __future__ import annotations

from collections.abc import Sequence
from ctypes import POINTER, c_double, c_int32, c_uint, c_void_p, cast
from functools import partial
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from .errors import ParameterError, RunnerError
from .fmi import FMU, BoundCall, DiscreteStates, FmiVersion, FmuInstance, Interface, RealTransfer

if TYPE_CHECKING:
    from .fmu_log import FmuLog
    from .intermediate import IntermediateCallback


class FmpyInstance:
    """An instantiated fmpy FMU of either version."""

    version: ClassVar[FmiVersion]
    #: the model description's type -> fmpy's setter
    setters: ClassVar[dict[str, str]]
    #: fmpy's ctypes-level real accessors and its list-based ones (test doubles)
    c_real: ClassVar[tuple[str, str]]
    list_real: ClassVar[tuple[str, str]]
    #: the same for the output-derivative getter and the input-derivative
    #: setter (None: the version has no input derivatives)
    c_derivatives: ClassVar[tuple[str, str | None]]
    list_derivatives: ClassVar[tuple[str, str | None]]

    def __init__(self, fmu: FMU, role: str):
        self.fmu = fmu
        self.role = role
        self.initialized = False

    def _c_args(self, cvr: Any, n: int, *arrays: Any) -> tuple[Any, ...]:
        """The C function's arguments over `n` value references and the arrays that follow them."""
        return (self.fmu.component, cvr, n, *arrays)

    def exit_initialization_mode(self) -> None:
        self.fmu.exitInitializationMode()
        self.initialized = True

    def c_functions(self, names: Sequence[str]) -> tuple[int, dict[str, int]] | None:
        """The instance's handle and the addresses of those of the C functions
        `names` fmpy calls it through (`_functions`, where the benchmark's
        stand-ins go too), for the native master; None without them (a test
        double)."""
        functions = getattr(self.fmu, "_functions", None)
        component = getattr(self.fmu, "component", None)
        if not isinstance(functions, dict) or not isinstance(component, int):
            return None
        addresses = {name: cast(functions[name], c_void_p).value for name in names if name in functions}
        return component, {name: a for name, a in addresses.items() if a}

    def set_values(self, type_name: str, vrs: Sequence[int], values: Sequence[Any]) -> None:
        setter = self.setters.get(type_name)
        if setter is None:
            raise ParameterError(f"{self.role}: cannot set a variable of FMI {self.version.value} type {type_name}")
        getattr(self.fmu, setter)(list(vrs), list(values))

    def bind_reals(self, vrs: Sequence[int], buf: np.ndarray) -> RealTransfer:
        fmu, n = self.fmu, len(vrs)
        c_get, c_set = self.c_real
        if getattr(fmu, "component", None) is not None and hasattr(fmu, c_get):
            # fmpy: the C functions on the buffer itself, no per-call lists
            args = self._c_args((c_uint * n)(*vrs), n, buf.ctypes.data_as(POINTER(c_double)))
            return partial(getattr(fmu, c_get), *args), partial(getattr(fmu, c_set), *args)
        get, set_ = (getattr(fmu, name) for name in self.list_real)
        vr_list = list(vrs)

        def read() -> None:
            buf[:] = get(vr_list)

        def write() -> None:
            set_(vr_list, [float(x) for x in buf])

        return read, write

    def bind_output_derivatives(self, vrs: Sequence[int], orders: Sequence[int], buf: np.ndarray) -> BoundCall:
        get, _ = self._derivative_functions()
        return self._bind_derivatives(get, vrs, orders, buf, read=True)

    def bind_input_derivatives(self, vrs: Sequence[int], orders: Sequence[int], buf: np.ndarray) -> BoundCall:
        _, set_ = self._derivative_functions()
        if set_ is None:
            raise RunnerError(f"{self.role}: FMI {self.version.value} has no input derivatives")
        return self._bind_derivatives(set_, vrs, orders, buf, read=False)

    def _derivative_functions(self) -> tuple[str, str | None]:
        """fmpy's C functions where it has them (the buffer itself, no per-call
        lists), else the list-based methods (test doubles)."""
        if getattr(self.fmu, "component", None) is not None and hasattr(self.fmu, self.c_derivatives[0]):
            return self.c_derivatives
        return self.list_derivatives

    def _bind_derivatives(
        self, name: str, vrs: Sequence[int], orders: Sequence[int], buf: np.ndarray, read: bool
    ) -> BoundCall:
        fmu, n = self.fmu, len(vrs)
        if len(orders) != n or len(buf) != n:
            raise ValueError(f"{n} value references, {len(orders)} orders and {len(buf)} values")
        if name in self.c_derivatives:
            args = self._c_args((c_uint * n)(*vrs), n, (c_int32 * n)(*orders), buf.ctypes.data_as(POINTER(c_double)))
            return partial(getattr(fmu, name), *args)
        call, vr_list, order_list = getattr(fmu, name), list(vrs), list(orders)
        if read:

            def get() -> None:
                buf[:] = call(vr_list, order_list)

            return get

        def set_() -> None:
            call(vr_list, order_list, [float(x) for x in buf])

        return set_

    def set_time(self, t: float) -> None:
        self.fmu.setTime(t)

    def set_continuous_states(self, px: Any, nx: int) -> None:
        self.fmu.setContinuousStates(px, nx)

    def get_continuous_states(self, px: Any, nx: int) -> None:
        self.fmu.getContinuousStates(px, nx)

    def get_directional_derivative(
        self, unknowns: Sequence[int], knowns: Sequence[int], seed: Sequence[float]
    ) -> list[float]:
        # fmpy's FMU2Model and FMU3Model take the same arguments
        return list(self.fmu.getDirectionalDerivative(list(unknowns), list(knowns), list(seed)))

    def enter_event_mode(self) -> None:
        self.fmu.enterEventMode()

    def enter_continuous_time_mode(self) -> None:
        self.fmu.enterContinuousTimeMode()

    def completed_integrator_step(self) -> tuple[bool, bool]:
        enter, terminate = self.fmu.completedIntegratorStep()
        return bool(enter), bool(terminate)

    def terminate(self) -> None:
        # neither version allows fmi2/3Terminate before initialization is done
        if self.initialized:
            self.fmu.terminate()

    def reset(self) -> None:
        self.terminate()
        self.fmu.reset()
        self.initialized = False

    def free(self) -> None:
        self.fmu.freeInstance()


def _discrete_states(info: tuple[Any, ...]) -> DiscreteStates:
    """fmpy's (needed, terminate, nominals changed, values changed, next time defined, next time)."""
    needed, terminate, _, changed, defined, t_next = info
    return DiscreteStates(bool(needed), bool(terminate), bool(changed), float(t_next) if defined else None)


class Fmi2Instance(FmpyInstance):
    version = FmiVersion.FMI2
    setters = {
        "Real": "setReal",
        "Integer": "setInteger",
        "Enumeration": "setInteger",
        "Boolean": "setBoolean",
        "String": "setString",
    }
    c_real = ("fmi2GetReal", "fmi2SetReal")
    list_real = ("getReal", "setReal")
    c_derivatives = ("fmi2GetRealOutputDerivatives", "fmi2SetRealInputDerivatives")
    list_derivatives = ("getRealOutputDerivatives", "setRealInputDerivatives")

    @classmethod
    def instantiate(
        cls, md: Any, unzip_dir: str, interface: Interface, role: str, logging_on: bool, log: FmuLog | None = None
    ) -> Fmi2Instance:
        from fmpy.fmi2 import FMU2Model, FMU2Slave

        cs = interface is Interface.CO_SIMULATION
        fmu = (FMU2Slave if cs else FMU2Model)(
            guid=md.guid,
            unzipDirectory=unzip_dir,
            modelIdentifier=(md.coSimulation if cs else md.modelExchange).modelIdentifier,
            instanceName=role,
        )
        fmu.instantiate(loggingOn=logging_on, callbacks=None if log is None else log.fmi2_callbacks())
        return cls(fmu, role)

    def setup_experiment(self, tolerance: float | None, start: float, stop: float | None) -> None:
        self.fmu.setupExperiment(tolerance=tolerance, startTime=start, stopTime=stop)

    def enter_initialization_mode(self) -> None:
        self.fmu.enterInitializationMode()

    def do_step(self, t: float, h: float) -> None:
        self.fmu.doStep(t, h)

    def get_derivatives(self, pdx: Any, nx: int) -> None:
        self.fmu.getDerivatives(pdx, nx)

    def update_discrete_states(self) -> DiscreteStates:
        return _discrete_states(self.fmu.newDiscreteStates())


class Fmi3Instance(FmpyInstance):
    """Co-Simulation is instantiated with eventModeUsed = false and
    earlyReturnAllowed = false: after exitInitializationMode the FMU is in Step
    Mode and every doStep reaches the end of its step, as in FMI 2.0."""

    version = FmiVersion.FMI3
    setters = {
        "Float32": "setFloat32",
        "Float64": "setFloat64",
        "Int8": "setInt8",
        "UInt8": "setUInt8",
        "Int16": "setInt16",
        "UInt16": "setUInt16",
        "Int32": "setInt32",
        "UInt32": "setUInt32",
        "Int64": "setInt64",
        "UInt64": "setUInt64",
        "Enumeration": "setInt64",  # FMI 3.0 enumerations are Int64
        "Boolean": "setBoolean",
        "String": "setString",
    }
    c_real = ("fmi3GetFloat64", "fmi3SetFloat64")
    list_real = ("getFloat64", "setFloat64")
    # FMI 3.0 has output derivatives but no input derivatives (no fmi3SetInputDerivatives)
    c_derivatives = ("fmi3GetOutputDerivatives", None)
    list_derivatives = ("getOutputDerivatives", None)

    def __init__(self, fmu: FMU, role: str):
        super().__init__(fmu, role)
        # FMI 3.0 takes the experiment in fmi3EnterInitializationMode
        self._experiment: dict[str, float | None] | None = None

    @classmethod
    def instantiate(
        cls,
        md: Any,
        unzip_dir: str,
        interface: Interface,
        role: str,
        logging_on: bool,
        log: FmuLog | None = None,
        intermediate: IntermediateCallback | None = None,
    ) -> Fmi3Instance:
        from fmpy.fmi3 import FMU3Model, FMU3Slave

        cs = interface is Interface.CO_SIMULATION
        fmu = (FMU3Slave if cs else FMU3Model)(
            guid=md.guid,  # fmpy's name for the instantiationToken
            unzipDirectory=unzip_dir,
            modelIdentifier=(md.coSimulation if cs else md.modelExchange).modelIdentifier,
            instanceName=role,
        )
        log_message = None if log is None else log.fmi3_log_message()
        if cs:
            more: dict[str, Any] = {}
            if intermediate is not None:
                more = dict(
                    intermediateUpdate=intermediate.callback, requiredIntermediateVariables=intermediate.required
                )
            fmu.instantiate(
                loggingOn=logging_on, eventModeUsed=False, earlyReturnAllowed=False, logMessage=log_message, **more
            )

        else:
            fmu.instantiate(loggingOn=logging_on, logMessage=log_message)
        return cls(fmu, role)

    def _c_args(self, cvr: Any, n: int, *arrays: Any) -> tuple[Any, ...]:
        return (self.fmu.component, cvr, n, *arrays, n)  # nValues = nValueReferences: scalars only

    def setup_experiment(self, tolerance: float | None, start: float, stop: float | None) -> None:
        self._experiment = dict(tolerance=tolerance, startTime=start, stopTime=stop)

    def reset(self) -> None:
        super().reset()
        self._experiment = None  # the next run brings its own

    def enter_initialization_mode(self) -> None:
        if self._experiment is None:
            raise RunnerError(f"{self.role}: setup_experiment must come before enter_initialization_mode")
        self.fmu.enterInitializationMode(**self._experiment)

    def do_step(self, t: float, h: float) -> None:
        # eventHandlingNeeded means nothing without Event Mode (eventModeUsed = false)
        _, terminate, early_return, last_time = self.fmu.doStep(t, h)
        ended = step_ended(self.role, t, h, terminate, early_return, last_time)
        if ended is not None:
            raise ended

    def get_derivatives(self, pdx: Any, nx: int) -> None:
        self.fmu.getContinuousStateDerivatives(pdx, nx)

    def update_discrete_states(self) -> DiscreteStates:
        return _discrete_states(self.fmu.updateDiscreteStates())


def step_ended(
    role: str, t: float, h: float, terminate: bool, early_return: bool, last_time: float
) -> RunnerError | None:
    """The error of an FMI 3.0 doStep from `t` by `h` that asked to terminate
    or returned early (neither: None)."""
    if terminate:
        return RunnerError(f"{role} FMU asked to terminate the simulation in doStep at t = {t:.9g} s")
    if early_return:
        return RunnerError(
            f"{role} FMU returned early from doStep at t = {last_time:.9g} s "
            f"(step {t:.9g} + {h:.9g} s) although earlyReturnAllowed = false"
        )
    return None


def instantiate(
    version: FmiVersion,
    md: Any,
    unzip_dir: str,
    interface: Interface,
    role: str,
    logging_on: bool,
    log: FmuLog | None = None,
    intermediate: IntermediateCallback | None = None,
) -> FmuInstance:
    """An instance of the extracted FMU in `unzip_dir` for `interface`, of the
    class for its version; its messages go to `log` (fmpy's printing logger
    without one); `intermediate`: the inputs an FMI 3.0 Co-Simulation instance
    gets inside its steps (Intermediate Update Mode)."""
    if version is FmiVersion.FMI2:
        if intermediate is not None:
            raise RunnerError(f"{role}: FMI 2.0 has no Intermediate Update Mode (it takes input derivatives)")
        return Fmi2Instance.instantiate(md, unzip_dir, interface, role, logging_on, log)
    return Fmi3Instance.instantiate(md, unzip_dir, interface, role, logging_on, log, intermediate)
