"""The closed loop as the two model descriptions describe it, before any
instance exists: both sides, their connections, the parameters resolved,
the result table's columns (`Setup`, made by `prepare`)."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

from .connections import Connections, Side, build_connections, load_side, output_columns
from .parameters import Assignment, parse_set, resolve_parameters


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
