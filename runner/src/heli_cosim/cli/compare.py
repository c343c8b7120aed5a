"""heli-compare: fly every parameter set of an SSP (the paper's gains and the
set that holds the mass drop) through heli-cosim, each into OUT/NAME/, then
compare them (compare.write_comparison)."""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence

from ..compare import parameter_sets, write_comparison
from ..errors import RunnerError
from ..report.run import FlownRun
from . import cosim
from .common import add_out, add_quiet, option, run, say_unless

DEFAULT_SSP = "dist/HeliClosedLoop.ssp"


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="heli-compare", allow_abbrev=False,
        description="Fly each parameter set of an SSP through heli-cosim (into OUT/NAME/), then write "
        "OUT/comparison.png, OUT/summary.md and OUT/report.html. Every other argument goes to heli-cosim "
        "(--interface, --stop-time, --set, ...); with --controller/--plant it is heli-cosim itself (one run "
        "into OUT).",
    )
    p.add_argument("--ssp", default=DEFAULT_SSP, metavar="FILE.ssp", help="the system (default: %(default)s)")
    p.add_argument(
        "--parameter-set", metavar="NAME", action="append", default=[],
        help="fly only this set (repeatable; default: every set of the SSP, in its order)",
    )
    add_out(p)
    add_quiet(p)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    args, rest = build_parser().parse_known_args(argv)
    quiet = ["--quiet"] if args.quiet else []
    if any(a.split("=", 1)[0] in ("--controller", "--plant") for a in rest):
        # the FMUs named one by one: one run, as heli-cosim flies it
        return cosim.main([*rest, *quiet, "--out", args.out])
    return run("heli-compare", lambda: _compare(args, rest, quiet))


def _compare(args: argparse.Namespace, rest: list[str], quiet: list[str]) -> int:
    say = say_unless(args.quiet)
    with option("--ssp", " "):
        sets = args.parameter_set or parameter_sets(args.ssp)
    if not sets:
        raise RunnerError(f"--ssp {args.ssp}: no parameter set to compare (fly it with heli-cosim --ssp)")
    flown: list[FlownRun] = []
    for name in sets:
        say(f"== parameter set {name} -> {os.path.join(args.out, name)}/")
        argv_set = [*rest, *quiet, "--ssp", args.ssp, "--parameter-set", name, "--out", os.path.join(args.out, name)]
        rc = cosim.main(argv_set, flown)
        if rc != 0:
            return rc
    if len(flown) < 2:
        return 0
    written = write_comparison(flown, args.out)
    say("")
    say(open(written[1], encoding="utf-8").read())
    say("wrote " + ", ".join(written))
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
