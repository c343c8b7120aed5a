"""heli-linearize: A, B, C, D of a plant FMU (FMI 2.0 or 3.0) at a trim
point, its modes, and the closed loop with the controller (heli_cosim.linearize)."""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence

import numpy as np

from ..connections import Buses
from ..errors import RunnerError
from ..linearize.closed_loop import open_closed_loop
from ..linearize.files import write_matrices
from ..linearize.modes import groups, mode_table, modes
from ..linearize.plant import linearize_plant
from ..linearize.plot import plot_root_locus
from ..linearize.sweep import sweep
from ..operating_point import OperatingPoint
from ..trim import TrimProblem, solve
from .common import configure_logging, option, run
from .flight import add_flight_options, flight_of, parameters_of


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="heli-linearize",
        description="Linearise a plant FMU at a trim point from its exact directional derivatives "
        "(A, B, C, D, modes), and optionally the closed loop with the controller at hover.",
    )
    add_flight_options(p)
    p.add_argument("--npz", default=None, metavar="FILE.npz", help="write A, B, C, D (and the FMU-state ones)")
    p.add_argument("--mat", default=None, metavar="FILE.mat", help="the same as a MATLAB file (scipy.io)")
    p.add_argument("--closed-loop", action="store_true", help="also the controller + plant at hover")
    p.add_argument(
        "--controller",
        default="dist/HeliController.fmu",
        help="controller FMU, FMI 2.0 or 3.0 (default: %(default)s)",
    )
    p.add_argument(
        "--sigma-hat",
        default="0,0,0",
        metavar="X,Y,Z",
        help="sigma_hat held in the closed-loop linearisation (default: %(default)s)",
    )
    p.add_argument("--root-locus", default=None, metavar="FILE.png", help="closed-loop root locus over --sweep")
    p.add_argument(
        "--sweep",
        default="flap_tau_scale=0.5:1.5:41",
        metavar="NAME=LO:HI[:N]",
        help="the plant parameter of the root locus (default: %(default)s, the hi-fi plant's)",
    )
    return p


def parse_sweep(text: str) -> tuple[str, float, float, int]:
    try:
        name, rest = text.split("=", 1)
        parts = rest.split(":")
        lo, hi = float(parts[0]), float(parts[1])
        n = int(parts[2]) if len(parts) > 2 else 41
    except (ValueError, IndexError):
        raise RunnerError(f"--sweep: expected NAME=LO:HI[:N], got '{text}'") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi and n >= 2):
        raise RunnerError(f"--sweep: expected LO < HI and N >= 2, got '{text}'")
    return name.strip(), lo, hi, n


def parse_sigma_hat(text: str) -> list[float]:
    try:
        sigma_hat = [float(x) for x in text.split(",")]
    except ValueError:
        sigma_hat = []
    if len(sigma_hat) != 3 or not all(math.isfinite(x) for x in sigma_hat):
        raise RunnerError(f"--sigma-hat: expected three finite numbers X,Y,Z, got '{text}'")
    return sigma_hat


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    configure_logging(quiet=False)
    return run("heli-linearize", lambda: _linearize(args))


def _linearize(args: argparse.Namespace) -> int:
    flight = flight_of(args)
    params = parameters_of(args)
    sigma_hat = parse_sigma_hat(args.sigma_hat)
    if args.root_locus and not args.closed_loop:
        raise RunnerError("--root-locus: needs --closed-loop")
    sweep_spec = parse_sweep(args.sweep) if args.root_locus else None
    with option("--plant"):
        plant = OperatingPoint(args.plant, "plant", params)
    with plant:
        if sweep_spec and sweep_spec[0] not in plant.variables:
            raise RunnerError(
                f"--sweep: {args.plant} has no parameter '{sweep_spec[0]}' (the default sweep is "
                "HeliPlantHiFi's flap_tau_scale: pass --plant dist/HeliPlantHiFi.fmu or another --sweep)"
            )
        with option("--plant"):
            problem = TrimProblem(plant, flight)
        trim = solve(problem)
        lin = linearize_plant(plant)
        print(f"plant {args.plant} at {flight.describe()} (trim residual {trim.residual:.2e})")
        names = groups(Buses.of_plant(plant.side).measured)
        print(mode_table(modes(lin.a, lin.states, names)))
    extra: dict[str, np.ndarray] = {}
    if args.closed_loop:
        with option("--controller"):
            loop = open_closed_loop(args.controller, args.plant, params, sigma_hat)
        with loop:
            xp, xc, residual = loop.hover_equilibrium()
            a_cl, closed_loop_states, _, _ = loop.jacobian(xp, xc)
        print(f"closed loop with {args.controller} at hover (sigma_hat {args.sigma_hat}, residual {residual:.2e})")
        print(mode_table(modes(a_cl, closed_loop_states, names)))
        extra = {"A_closed_loop": a_cl, "closed_loop_states": np.array(closed_loop_states)}
        if sweep_spec:
            name, lo, hi, n = sweep_spec
            s = sweep(args.controller, args.plant, params, sigma_hat, name, np.linspace(lo, hi, n))
            try:
                plot_root_locus(s, args.root_locus)
            except OSError as e:
                raise RunnerError(f"--root-locus: {e}") from e
            where = f"{name} = {s.crossing:.4f}" if s.crossing is not None else f"nowhere in [{lo:g}, {hi:g}]"
            print(f"a complex pair crosses into the right half-plane at {where}; root locus: {args.root_locus}")
            extra.update({"sweep_values": s.values, "sweep_eigenvalues": np.array(s.eigenvalues)})
    try:
        write_matrices(lin, args.npz, args.mat, extra)
    except OSError as e:
        raise RunnerError(str(e)) from e
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
