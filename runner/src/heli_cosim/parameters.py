"""``--set NAME=VALUE``: parsing, conversion to a variable's type, resolution
to (FMU, variable, value) assignments, and setting them on an instance."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

from .connections import ROLES, Connections, Side
from .errors import ParameterError, RunnerError
from .fmi import FLOAT_TYPES, INTEGER_TYPES, FmuInstance, Variable
from .fmu_log import problems_during


@dataclass
class ParamSpec:
    target: str | None  # 'controller', 'plant' or None (every FMU that has it)
    name: str
    raw: str

    def __str__(self) -> str:
        return f"{self.target + '.' if self.target else ''}{self.name}={self.raw}"


def parse_set(items: Iterable[str] | dict[str, Any] | None) -> list[ParamSpec]:
    """Parse ``NAME=VALUE`` / ``plant.NAME=VALUE`` / ``controller.NAME=VALUE``.

    A dict ``{name: value}`` (name may carry the prefix) is accepted too.
    """
    if items is None:
        return []
    if isinstance(items, dict):
        items = [f"{k}={v}" for k, v in items.items()]
    specs: list[ParamSpec] = []
    for item in items:
        if "=" not in item:
            raise ParameterError(f"expects NAME=VALUE, got '{item}'")
        key, raw = item.split("=", 1)
        key, raw = key.strip(), raw.strip()
        target = None
        for role in ROLES:
            if key.startswith(role + "."):
                target, key = role, key[len(role) + 1 :]
                break
        if not key:
            raise ParameterError(f"empty variable name in '{item}'")
        if raw == "":
            raise ParameterError(f"empty value for '{key}'")
        specs.append(ParamSpec(target, key, raw))
    return specs


INT32_MIN = -(2**31)
INT32_MAX = 2**31 - 1


def _integer(raw: Any) -> int:
    """An integer from an integer, an integral float, or their text ("2",
    "2.0", "2e0"); anything else is a ValueError."""
    if isinstance(raw, bool):
        raise ValueError("not an integer")
    if isinstance(raw, int):
        return raw
    if isinstance(raw, str):
        try:
            return int(raw.strip())
        except ValueError:
            pass
    f = float(raw)
    if f != int(f):
        raise ValueError("not an integer")
    return int(f)


def convert_value(var: Variable, raw: Any) -> Any:
    """Convert a textual value to the Python type of the variable (FMI 2.0 or 3.0 type names)."""
    t = var.type
    try:
        if t in FLOAT_TYPES:
            return float(raw)
        if t in INTEGER_TYPES:
            value = _integer(raw)
            # FMI 2.0 Integer and FMI 3.0 Int32 are 32-bit: a larger value
            # would wrap on its way through ctypes.
            if not INT32_MIN <= value <= INT32_MAX:
                raise ValueError(f"outside the 32-bit range [{INT32_MIN}, {INT32_MAX}]")
            return value
        if t == "Boolean":
            if isinstance(raw, bool):
                return raw
            s = str(raw).strip().lower()
            if s in ("1", "true", "yes", "on"):
                return True
            if s in ("0", "false", "no", "off"):
                return False
            raise ValueError("not a boolean")
        return str(raw)
    except (TypeError, ValueError, OverflowError) as e:
        raise ParameterError(f"invalid value '{raw}' for {t} variable '{var.name}': {e}") from None


@dataclass
class Assignment:
    role: str
    var: Variable
    value: Any


def resolve_parameters(
    specs: Sequence[ParamSpec], controller: Side, plant: Side, connections: Connections | None = None
) -> tuple[list[Assignment], list[str]]:
    """Map parameter specs to (FMU, variable, value) assignments.

    Settable: parameters (causality=parameter, not constant) and inputs that are
    not connected (they are held at the set value for the whole run).
    Returns the assignments and informational notes (e.g. a name set in both FMUs).
    """
    sides = {"controller": controller, "plant": plant}
    connected_inputs: set[tuple[str, str]] = set()
    if connections is not None:
        connected_inputs |= {("controller", b.name) for _, b in connections.to_controller}
        connected_inputs |= {("plant", b.name) for _, b in connections.to_plant}

    def settable(role: str, name: str) -> tuple[Variable | None, str | None]:
        v = sides[role].by_name.get(name)
        if v is None:
            return None, None
        if v.causality == "parameter" and v.variability != "constant":
            return v, None
        if v.causality == "input":
            if (role, name) in connected_inputs:
                return None, f"{role} input '{name}' is connected to the other FMU and cannot be set"
            return v, None
        return None, f"{role} variable '{name}' has causality {v.causality} and cannot be set"

    out: list[Assignment] = []
    notes: list[str] = []
    errors: list[str] = []
    for spec in specs:
        roles = [spec.target] if spec.target else list(ROLES)
        hits: list[tuple[str, Variable]] = []
        reasons: list[str] = []
        for role in roles:
            v, why = settable(role, spec.name)
            if v is not None:
                hits.append((role, v))
            elif why:
                reasons.append(why)
        if not hits:
            where = spec.target or "either FMU"
            msg = f"unknown parameter '{spec.name}': not a settable variable of {where}"
            if reasons:
                msg += " (" + "; ".join(reasons) + ")"
            errors.append(msg)
            continue
        if len(hits) > 1:
            notes.append(
                f"'{spec.name}={spec.raw}' set in both FMUs ("
                + " and ".join(r for r, _ in hits)
                + f"); use plant.{spec.name}= or controller.{spec.name}= to target one"
            )
        for role, v in hits:
            out.append(Assignment(role, v, convert_value(v, spec.raw)))
    if errors:
        raise ParameterError("\n".join(errors))
    # a variable set twice (an SSP parameter set, then --set) takes the last value
    last = {(a.role, a.var.name): i for i, a in enumerate(out)}
    return [a for i, a in enumerate(out) if last[(a.role, a.var.name)] == i], notes


def apply_assignments(instance: FmuInstance, assignments: Sequence[Assignment]) -> None:
    """Set values by type: one set call per type of the model description."""
    groups: dict[str, tuple[list[int], list[Any]]] = {}
    for a in assignments:
        vrs, vals = groups.setdefault(a.var.type, ([], []))
        vrs.append(a.var.valueReference)
        vals.append(a.value)
    for type_name, (vrs, vals) in groups.items():
        with problems_during() as said:
            try:
                instance.set_values(type_name, vrs, vals)
            except RunnerError:
                raise
            except Exception as e:  # the FMU refused a value (fmpy raises FMICallException)
                names = ", ".join(a.var.name for a in assignments if a.var.type == type_name)
                why = said[-1] if said else str(e)  # the FMU's own reason, else the failed call
                raise ParameterError(f"the {instance.role} FMU refused {names} ({type_name}): {why}") from e


def value_with_overrides(side: Side, name: str, assignments: Iterable[Assignment], default: Any = None) -> Any:
    """Start value of ``name`` in ``side``, overridden by a matching assignment."""
    v = side.by_name.get(name)
    val = default if v is None or v.start is None else convert_value(v, v.start)
    for a in assignments:
        if a.role == side.role and a.var.name == name:
            val = a.value
    return val
