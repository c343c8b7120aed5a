"""The two FMUs as the runner sees them (role, model description, variable
maps, buses) and their connections by variable name; which connections the
loop needs, the buses both archives declare say (`contract`).

Everything here works on fmpy ``ModelDescription`` objects of FMI 2.0 or 3.0
(or anything with ``fmiVersion``, ``modelVariables``, ``guid``,
``coSimulation``, ``modelExchange``, ``defaultExperiment`` and
``numberOfContinuousStates``), so it is testable without a built FMU. Only
reals are coupled: FMI 2.0's Real and FMI 3.0's Float64 connect to each other,
so an FMI 3.0 controller flies an FMI 2.0 plant and the reverse.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from typing import Any

from .buses import Measured, read_terminals
from .errors import MissingVariablesError, RunnerError
from .fmi import FmiVersion, Variable, is_real

ROLES = ("controller", "plant")


@dataclass
class Side:
    """One FMU as the runner sees it: role, model description, variable maps."""

    role: str
    #: fmpy's ModelDescription
    md: Any
    path: str | None = None

    def __post_init__(self) -> None:
        where = f"{self.role} FMU {self.path}" if self.path is not None else f"{self.role} model description"
        self.fmi_version = FmiVersion.of(getattr(self.md, "fmiVersion", None), where)
        self.by_name: dict[str, Variable] = {v.name: v for v in self.md.modelVariables}

    def variables(self, causality: str, real_only: bool = True) -> list[Variable]:
        return [
            v
            for v in self.md.modelVariables
            if v.causality == causality and (is_real(v) or not real_only)
        ]

    @property
    def real_inputs(self) -> list[Variable]:
        return self.variables("input")

    @property
    def real_outputs(self) -> list[Variable]:
        return self.variables("output")

    @functools.cached_property
    def terminals(self) -> dict[str, tuple[str, ...]]:
        """Its buses, terminal name -> member variables, as its archive declares them (`buses`)."""
        if self.path is None:
            raise RunnerError(f"the {self.role} model description has no FMU to read its buses from")
        return read_terminals(self.path, self.fmi_version, self.by_name, f"{self.role} FMU {self.path}")

    def unit(self, name: str) -> str:
        """The unit of the variable `name` as its model description gives it
        (its own, or its declared type's); "" for none."""
        v = self.by_name[name]
        u = v.unit
        if u is None and v.declaredType is not None:
            u = getattr(v.declaredType, "unit", None)
        return u or ""

    def members(self, causality: str) -> tuple[str, ...]:
        """The members of its terminals that are its variables of `causality`,
        in terminal order (a plant's measured state: its outputs; its
        actuators: its inputs)."""
        return tuple(
            m for members in self.terminals.values() for m in members if self.by_name[m].causality == causality
        )

    @property
    def parameters(self) -> dict[str, Variable]:
        return {v.name: v for v in self.md.modelVariables if v.causality == "parameter"}

    @property
    def n_states(self) -> int:
        return int(getattr(self.md, "numberOfContinuousStates", 0) or 0)

    @property
    def max_output_derivative_order(self) -> int:
        """Co-Simulation's ``maxOutputDerivativeOrder`` (0 without Co-Simulation)."""
        return int(getattr(getattr(self.md, "coSimulation", None), "maxOutputDerivativeOrder", 0) or 0)

    @property
    def can_interpolate_inputs(self) -> bool:
        """FMI 2.0 Co-Simulation's ``canInterpolateInputs`` (FMI 3.0 has no input derivatives: False)."""
        if self.fmi_version is not FmiVersion.FMI2:
            return False
        return bool(getattr(getattr(self.md, "coSimulation", None), "canInterpolateInputs", False))


    @property
    def provides_intermediate_update(self) -> bool:
        """FMI 3.0 Co-Simulation's ``providesIntermediateUpdate``: the FMU takes
        its inputs inside a step (the FMI 3.0 form of input derivatives)."""
        if self.fmi_version is not FmiVersion.FMI3:
            return False
        return bool(getattr(getattr(self.md, "coSimulation", None), "providesIntermediateUpdate", False))


def load_side(path: str, role: str, validate: bool = True) -> Side:
    """Read the modelDescription of an FMU (or .xml / extracted dir)."""
    import os

    from fmpy import read_model_description

    if not os.path.exists(path):
        raise RunnerError(f"{role} FMU not found: {path}")
    try:
        md = read_model_description(str(path), validate=validate)
    except Exception as e:  # fmpy raises plain Exceptions for invalid XML
        raise RunnerError(f"cannot read the model description of {role} FMU {path}: {e}") from e
    return Side(role=role, md=md, path=str(path))


@dataclass
class Connections:
    """Name-based couplings between the two FMUs."""

    #: (plant output, controller input) pairs
    to_controller: list[tuple[Variable, Variable]] = field(default_factory=list)
    #: (controller output, plant input) pairs
    to_plant: list[tuple[Variable, Variable]] = field(default_factory=list)
    unconnected_controller_inputs: list[Variable] = field(default_factory=list)
    unconnected_plant_inputs: list[Variable] = field(default_factory=list)
    unconnected_controller_outputs: list[Variable] = field(default_factory=list)
    unconnected_plant_outputs: list[Variable] = field(default_factory=list)
    #: (role, name, reason) of required variables that could not be connected
    missing: list[tuple[str, str, str]] = field(default_factory=list)

    def report(self) -> str:
        def names(vs: list[Variable]) -> str:
            return ", ".join(v.name for v in vs) if vs else "(none)"

        return "\n".join(
            [
                f"connected plant -> controller: {len(self.to_controller)} "
                f"({', '.join(a.name for a, _ in self.to_controller)})",
                f"connected controller -> plant: {len(self.to_plant)} "
                f"({', '.join(a.name for a, _ in self.to_plant)})",
                f"unconnected controller inputs (held at start/--set): "
                f"{names(self.unconnected_controller_inputs)}",
                f"unconnected plant inputs (held at start/--set): "
                f"{names(self.unconnected_plant_inputs)}",
                f"controller outputs not fed to the plant (recorded only): "
                f"{names(self.unconnected_controller_outputs)}",
                f"plant outputs not fed to the controller (recorded only): "
                f"{names(self.unconnected_plant_outputs)}",
            ]
        )

    def check(self) -> None:
        if self.missing:
            raise MissingVariablesError(self.missing)


@dataclass(frozen=True)
class Buses:
    """What a plant's buses carry, as its archive declares them: the
    actuators it takes, the state it gives to be measured, their units."""

    #: the plant inputs the controller drives, in bus order
    actuators: tuple[str, ...]
    #: the plant outputs the controller measures, in bus order
    measurement: tuple[str, ...]
    #: name -> unit ("" for none) of each actuator and measured variable
    units: dict[str, str]
    #: for messages: the FMUs the buses were read from
    what: str

    @classmethod
    def of_plant(cls, plant: Side) -> Buses:
        """The plant's own terminals: its inputs on them are the actuators,
        its outputs the measured state."""
        actuators, measurement = plant.members("input"), plant.members("output")
        units = {n: plant.unit(n) for n in actuators + measurement}
        return cls(actuators, measurement, units, f"{plant.role} FMU {plant.path}")

    @functools.cached_property
    def measured(self) -> Measured:
        """The measured state part by part; a RunnerError if the bus is not its layout."""
        return Measured.of(self.measurement, self.what)


@dataclass(frozen=True)
class Contract(Buses):
    """What the two FMUs' buses ask of the loop."""

    #: controller inputs on a bus the plant is no end of (the external reference): not required
    external: frozenset[str] = frozenset()


def contract(controller: Side, plant: Side) -> Contract:
    """The pair's contract from both FMUs' terminals: a bus both declare
    connects them (the controller's outputs on it are the plant's required
    inputs, and the plant's inputs on it too; the plant's outputs on it are
    the measured state); a bus of the controller's alone comes from outside."""
    ours, theirs = controller.terminals, plant.terminals
    external = frozenset(m for name, members in ours.items() if name not in theirs for m in members)
    actuators: list[str] = []
    measurement: list[str] = []
    for name in (n for n in ours if n in theirs):
        for side, members, causality in ((controller, ours[name], "output"), (plant, theirs[name], "input")):
            actuators += [m for m in members if side.by_name[m].causality == causality and m not in actuators]
        measurement += [m for m in theirs[name] if plant.by_name[m].causality == "output" and m not in measurement]
    units = {n: plant.unit(n) if n in plant.by_name else controller.unit(n) for n in actuators + measurement}
    what = f"controller FMU {controller.path} and plant FMU {plant.path}"
    return Contract(tuple(actuators), tuple(measurement), units, what, external)


def build_connections(controller: Side, plant: Side) -> Connections:
    """Connect controller inputs to same-named plant outputs and vice versa;
    `contract` says which of them must be connected."""
    bus = contract(controller, plant)
    c = Connections()
    plant_out = {v.name: v for v in plant.variables("output", real_only=False)}
    ctrl_out = {v.name: v for v in controller.variables("output", real_only=False)}
    used_plant_out: set[str] = set()
    used_ctrl_out: set[str] = set()

    for vin in controller.variables("input", real_only=False):
        src = plant_out.get(vin.name)
        required = vin.name not in bus.external  # plant-state feedback
        if src is not None and is_real(src) and is_real(vin):
            c.to_controller.append((src, vin))
            used_plant_out.add(vin.name)
            continue
        c.unconnected_controller_inputs.append(vin)
        if required:
            why = (
                "plant has no output of that name"
                if src is None
                else f"type mismatch (plant output {src.type}, controller input {vin.type}; "
                "only reals, Real or Float64, are coupled)"
            )
            c.missing.append(("controller", vin.name, why))

    plant_inputs = {v.name: v for v in plant.variables("input", real_only=False)}
    for vin in plant_inputs.values():
        src = ctrl_out.get(vin.name)
        if src is not None and is_real(src) and is_real(vin):
            c.to_plant.append((src, vin))
            used_ctrl_out.add(vin.name)
        else:
            c.unconnected_plant_inputs.append(vin)
            if vin.name in bus.actuators:
                why = (
                    "controller has no output of that name"
                    if src is None
                    else f"type mismatch (controller output {src.type}, plant input {vin.type})"
                )
                c.missing.append(("plant", vin.name, why))
    # the actuators must exist on the plant at all
    for name in bus.actuators:
        if name not in plant_inputs:
            c.missing.append(("plant", name, "plant has no input of that name (the controller drives it)"))

    c.unconnected_controller_outputs = [
        v for v in controller.real_outputs if v.name not in used_ctrl_out
    ]
    c.unconnected_plant_outputs = [v for v in plant.real_outputs if v.name not in used_plant_out]
    return c


def output_columns(controller: Side, plant: Side) -> list[str]:
    """CSV column names: t, controller outputs, plant outputs (``plant.`` prefix on a clash)."""
    cnames = [v.name for v in controller.real_outputs]
    taken = set(cnames) | {"t"}
    pnames = [("plant." + v.name) if v.name in taken else v.name for v in plant.real_outputs]
    return ["t"] + cnames + pnames
