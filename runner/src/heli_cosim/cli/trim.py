"""heli-trim: the equilibrium of a plant FMU (FMI 2.0 or 3.0) in hover or in
steady straight flight (heli_cosim.trim)."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence

from ..errors import RunnerError
from ..operating_point import OperatingPoint
from ..trim import TrimProblem, solve, table
from .common import configure_logging, option, run
from .flight import add_flight_options, flight_of, parameters_of


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="heli-trim",
        description="Trim a plant FMU (hover or steady straight flight) by Newton's method on its "
        "Model Exchange derivatives with its exact Jacobian (fmi2/fmi3GetDirectionalDerivative).",
    )
    add_flight_options(p)
    p.add_argument("--out", default=None, metavar="FILE.json", help="write the trim as JSON")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    configure_logging(quiet=False)

    def body() -> int:
        flight = flight_of(args)
        params = parameters_of(args)
        with option("--plant"):
            plant = OperatingPoint(args.plant, "plant", params)
        with plant:
            with option("--plant"):
                problem = TrimProblem(plant, flight)
            trim = solve(problem)
        print(table(trim, args.plant, problem.interface))
        if args.out:
            try:
                with open(args.out, "w") as f:
                    json.dump(trim.to_json(args.plant, problem.interface), f, indent=2)
                    f.write("\n")
            except OSError as e:
                raise RunnerError(f"--out: cannot write {args.out}: {e.strerror or e}") from e
        return 0

    return run("heli-trim", body)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
