"""The options heli-trim and heli-linearize share: the plant, the flight
condition and the plant's parameters."""

from __future__ import annotations

import argparse
import math

from ..errors import RunnerError
from ..parameters import parse_set
from ..trim import Flight
from .common import add_set, option


def add_flight_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--plant", default="dist/HeliPlant.fmu", help="plant FMU, FMI 2.0 or 3.0 (default: %(default)s)")
    p.add_argument(
        "--velocity",
        default=None,
        help="earth-frame velocity VX,VY,VZ [m/s], z up (default: hover, or --forward/--climb)",
    )
    p.add_argument("--forward", type=float, default=None, help="ground speed along the heading [m/s]")
    p.add_argument("--climb", type=float, default=None, help="climb rate [m/s] (z up)")
    p.add_argument("--heading", type=float, default=0.0, help="heading psi [rad] (default: %(default)s)")
    add_set(p, "a plant parameter or input (e.g. flap_tau_scale=1.1, wind_x=3); repeatable")


def flight_of(args: argparse.Namespace) -> Flight:
    if not math.isfinite(args.heading):
        raise RunnerError(f"--heading: {args.heading} is not finite")
    if args.velocity is not None:
        if args.forward is not None or args.climb is not None:
            raise RunnerError("--velocity: give either --velocity or --forward/--climb, not both")
        try:
            parts = [float(x) for x in args.velocity.split(",")]
        except ValueError:
            raise RunnerError(f"--velocity: expected VX,VY,VZ in m/s, got '{args.velocity}'") from None
        if len(parts) != 3 or not all(math.isfinite(x) for x in parts):
            raise RunnerError(f"--velocity: expected three finite numbers VX,VY,VZ, got '{args.velocity}'")
        return Flight((parts[0], parts[1], parts[2]), args.heading)
    u = args.forward or 0.0
    w = args.climb or 0.0
    for name, value in (("--forward", u), ("--climb", w)):
        if not math.isfinite(value):
            raise RunnerError(f"{name}: {value} is not finite")
    return Flight((u * math.cos(args.heading), u * math.sin(args.heading), w), args.heading)


def parameters_of(args: argparse.Namespace) -> dict[str, float]:
    out: dict[str, float] = {}
    with option("--set"):
        specs = parse_set(args.params)
    for spec in specs:
        if spec.target not in (None, "plant"):
            raise RunnerError(f"--set: {spec} is not for the plant")
        try:
            out[spec.name] = float(spec.raw)
        except ValueError:
            raise RunnerError(f"--set: {spec.name}={spec.raw} is not a number") from None
    return out
