"""heli-cosim: run HeliController.fmu + a plant FMU in closed loop."""

from __future__ import annotations

import argparse
import contextlib
import math
import os
import sys
import time
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

from ..connections import contract, load_side
from ..cosim import MAX_INPUT_DERIVATIVES, Master
from ..errors import RunnerError
from ..fmi import FmiVersion, Interface
from ..modelexchange import METHODS
from ..parameters import parse_set
from ..setup import prepare
from .common import (
    add_master,
    add_out,
    add_quiet,
    add_set,
    configure_logging,
    make_out,
    option,
    positive,
    run,
    say_unless,
    show_warnings,
)

if TYPE_CHECKING:
    from ..report import FlownRun
    from ..setup import Setup

DEFAULT_FMUS = {"controller": "dist/HeliController.fmu", "plant": "dist/HeliPlant.fmu"}


def add_fmus(p: argparse.ArgumentParser, controller: str = "controller FMU") -> None:
    """--controller, --plant, --ssp, --parameter-set, --parameters (`load_setup` reads them)."""
    p.add_argument("--controller", help=f"{controller} (default: {DEFAULT_FMUS['controller']})")
    p.add_argument("--plant", help=f"plant FMU (default: {DEFAULT_FMUS['plant']})")
    p.add_argument(
        "--ssp", metavar="FILE.ssp", help="fly the controller and plant of this SSP (instead of --controller/--plant)"
    )
    p.add_argument(
        "--parameter-set", metavar="NAME",
        help="with --ssp: the parameter set bound in its SSD to apply (default: the first, e.g. paper)",
    )
    p.add_argument(
        "--parameters", metavar="FILE.ssv", action="append", default=[],
        help="apply an SSP parameter set file (names as --set takes them; repeatable, after --parameter-set, "
        "before --set)",
    )


def load_setup(
    args: argparse.Namespace, say: Callable[..., None], exit_stack: contextlib.ExitStack
) -> tuple[Setup, str | None]:
    """The closed loop `add_fmus`' options and --set describe, said as it is
    connected, and the SSP parameter set chosen (None without one); an SSP
    stays unpacked until `exit_stack` closes."""
    from ..ssp import load_ssp, read_ssv

    params: list[str] = []
    chosen = None
    if args.ssp is not None:
        for role in ("controller", "plant"):
            if getattr(args, role) is not None:
                raise RunnerError(f"--{role} and --ssp both name the {role} FMU: give one")
        with option("--ssp", " "):
            system = load_ssp(args.ssp)
        exit_stack.callback(system.close)
        args.controller, args.plant = system.fmus["controller"], system.fmus["plant"]
        chosen = args.parameter_set or system.default_set
        with option("--parameter-set", " "):
            params += system.parameter_set(args.parameter_set)
        say(f"ssp:        {args.ssp}, parameter set {chosen or '(none)'}")
    elif args.parameter_set is not None:
        raise RunnerError("--parameter-set selects a parameter set of --ssp FILE: give --ssp")
    for role, default in DEFAULT_FMUS.items():
        if getattr(args, role) is None:
            setattr(args, role, default)
    for ssv in args.parameters:
        with option("--parameters", " "):
            params += read_ssv(ssv)
    with option("--set"):
        parse_set(args.params)  # checked here to name the option; prepare() parses them with the rest
    params += args.params
    controller = load_side(args.controller, "controller")
    plant = load_side(args.plant, "plant")
    setup = prepare(controller, plant, params)
    make_out(args.out)
    say(f"controller: {args.controller} ({controller.md.modelName}, FMI {controller.fmi_version.value})")
    say(f"plant:      {args.plant} ({plant.md.modelName}, FMI {plant.fmi_version.value})")
    say(setup.connections.report())
    for note in setup.notes:
        say(f"note: {note}")
    for a in setup.assignments:
        say(f"set {a.role}.{a.var.name} = {a.value}")
    return setup, chosen


def write_run(
    args: argparse.Namespace,
    say: Callable[..., None],
    setup: Setup,
    chosen: str | None,
    names: list[str],
    data: Any,
    wall: float,
    meta: dict[str, Any],
    flown: list[FlownRun] | None = None,
) -> dict[str, Any]:
    """Into `args.out`: the CSV, the summary (with `meta`), the figures unless
    --no-plots, the report; then says the summary. Returns it."""
    from ..summary import kappa_f, summarize, to_markdown, write_csv, write_summary

    controller, plant = setup.controller, setup.plant
    kappa = kappa_f(controller, setup.assignments)
    csv_path = os.path.join(args.out, "closed_loop.csv")
    write_csv(names, data, csv_path)
    buses = contract(controller, plant)
    summary = summarize(names, data, buses, wall_time=wall, kappa_f=kappa, meta=meta)
    write_summary(summary, args.out)
    written = [csv_path, os.path.join(args.out, "summary.json"), os.path.join(args.out, "summary.md")]
    if not args.no_plots:
        from ..plots import make_plots, units_of

        units = units_of(controller, plant)
        written += make_plots(names, data, args.out, units, buses.measured.position, kappa_f=kappa)
    from ..report.run import report_run

    run, report = report_run(args.out, chosen, setup, names, data, summary)
    written.append(report)
    if flown is not None:
        flown.append(run)
    say("")
    say(to_markdown(summary))
    say("wrote " + ", ".join(written))
    return summary


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="heli-cosim",
        description="Closed-loop simulation of HeliController.fmu and a plant FMU (FMI 2.0 or 3.0, "
        "either with either) over fmpy's low-level API, connected by variable name.",
    )
    add_fmus(p)
    p.add_argument(
        "--interface",
        choices=[i.value for i in Interface],
        default=Interface.CO_SIMULATION.value,
        help="FMI interface (default: %(default)s)",
    )
    p.add_argument("--start-time", type=float, default=None, help="default: the controller's DefaultExperiment, else 0")
    p.add_argument(
        "--stop-time", type=float, default=None, help="default: the controller's DefaultExperiment (60 s)"
    )
    p.add_argument(
        "--step",
        type=float,
        default=None,
        help="co-simulation communication step [s] (default: DefaultExperiment stepSize, else 0.001)",
    )
    p.add_argument(
        "--input-derivatives",
        type=int,
        choices=range(MAX_INPUT_DERIVATIVES + 1),
        default=None,
        metavar="{0,1,2}",
        help="co-simulation: hand the plant's output derivatives of orders 1..N to the controller as input "
        "derivatives each step, FMI 3.0: the controller's inputs set extrapolated inside its steps "
        "(intermediate update) (default: the highest both FMUs declare, the plant's maxOutputDerivativeOrder "
        "and the controller's canInterpolateInputs or providesIntermediateUpdate; 0: the inputs held over each step)",
    )
    p.add_argument(
        "--plant-input-derivatives",
        type=int,
        choices=range(MAX_INPUT_DERIVATIVES + 1),
        default=None,
        metavar="{0,1,2}",
        help="co-simulation: hand the controller's output derivatives of orders 1..N (with its feedthrough along "
        "the plant's, where it was not told them) to the plant as input derivatives each step, FMI 3.0: the "
        "plant's inputs set extrapolated inside its steps (default: the highest both FMUs declare, the "
        "controller's maxOutputDerivativeOrder and the plant's canInterpolateInputs or "
        "providesIntermediateUpdate, and 0 with --input-derivatives 0, which holds both sides; 0: the plant's "
        "inputs held over each step)",
    )
    p.add_argument("--output-interval", type=float, default=0.01, help="recording interval [s] (default: %(default)s)")
    add_master(p)
    add_set(
        p,
        "set a parameter (repeatable); prefix plant. or controller. to target one FMU "
        "(an unprefixed name is set in every FMU that declares it)",
    )
    me = p.add_argument_group("model exchange")
    me.add_argument("--method", choices=METHODS, default="RK45", help="scipy solver (default: %(default)s)")
    me.add_argument("--rtol", type=positive, default=1e-8, help="relative tolerance (default: %(default)s)")
    me.add_argument("--atol", type=positive, default=1e-8, help="absolute tolerance (default: %(default)s)")
    me.add_argument("--max-step", type=positive, default=math.inf, help="maximum solver step [s] (default: none)")
    add_out(p)
    p.add_argument("--no-plots", action="store_true", help="do not write PNG figures")
    add_quiet(p)
    p.add_argument("--fmi-logging", action="store_true", help="instantiate the FMUs with loggingOn=true")
    return p


def main(argv: Sequence[str] | None = None, flown: list[FlownRun] | None = None) -> int:
    """heli-cosim; `flown` (heli-compare) gets the run for a comparison."""
    args = build_parser().parse_args(argv)
    configure_logging(args.quiet)
    show_warnings()
    return run("heli-cosim", lambda: _run(args, say_unless(args.quiet), flown))


def _run(args: argparse.Namespace, say: Callable[..., None], flown: list[FlownRun] | None = None) -> int:
    with contextlib.ExitStack() as exit_stack:
        return _fly(args, say, exit_stack, flown)


def _fly(
    args: argparse.Namespace, say: Callable[..., None], exit_stack: contextlib.ExitStack,
    flown: list[FlownRun] | None = None,
) -> int:
    from ..cosim import experiment_times, input_derivative_order, plant_input_derivative_order, run_cosim
    from ..modelexchange import run_model_exchange

    setup, chosen = load_setup(args, say, exit_stack)
    controller, plant = setup.controller, setup.plant

    interface = Interface(args.interface)
    start, stop, step = experiment_times(setup, args.start_time, args.stop_time, args.step)
    progress = not args.quiet
    stats: dict[str, Any] = {}
    t_wall = time.perf_counter()
    if interface is Interface.CO_SIMULATION:
        with option("--input-derivatives"):
            order = input_derivative_order(setup, args.input_derivatives)
        with option("--plant-input-derivatives"):
            plant_order = plant_input_derivative_order(setup, args.plant_input_derivatives, controller_order=order)
        if controller.fmi_version is FmiVersion.FMI3 and args.input_derivatives is None and order == 0:
            say(
                "note: the controller is FMI 3.0 without intermediate update (FMI 3.0 has no input derivatives): "
                "its inputs are held over each step"
            )
        say(
            f"co-simulation {start:g}..{stop:g} s, step {step:g} s, input derivatives {order}"
            f"{'' if args.input_derivatives is not None else ' (the highest both FMUs declare)'}"
            f", plant input derivatives {plant_order}"
            f"{'' if args.plant_input_derivatives is not None else ' (the highest both FMUs declare)'}"
            f", output every {args.output_interval:g} s"
        )
        with option("--master", about="master"):
            names, data = run_cosim(
                controller, plant, stop, step, args.output_interval, start_time=start, progress=progress,
                setup=setup, logging_on=args.fmi_logging, input_derivatives=order, master=Master(args.master),
                plant_input_derivatives=plant_order,
            )
        meta: dict[str, Any] = {
            "interface": interface.value,
            "step": step,
            "input_derivatives": order,
            "plant_input_derivatives": plant_order,
        }
    else:
        for flag, given in (
            ("--input-derivatives", args.input_derivatives),
            ("--plant-input-derivatives", args.plant_input_derivatives),
        ):
            if given is not None:
                raise RunnerError(f"{flag} applies to --interface co-simulation only")
        say(
            f"model exchange {start:g}..{stop:g} s, {args.method} rtol {args.rtol:g} atol {args.atol:g}"
            f"{'' if math.isinf(args.max_step) else f' max_step {args.max_step:g}'}"
            f", output every {args.output_interval:g} s"
        )
        with option("--master", about="master"):
            names, data = run_model_exchange(
                controller, plant, stop, args.output_interval, rtol=args.rtol, atol=args.atol, method=args.method,
                max_step=args.max_step, start_time=start, progress=progress, setup=setup,
                logging_on=args.fmi_logging, stats=stats, master=Master(args.master),
            )
        meta = {
            "interface": interface.value,
            "method": args.method,
            "rtol": args.rtol,
            "atol": args.atol,
            "max_step": None if math.isinf(args.max_step) else args.max_step,
            "solver_steps": stats.get("steps"),
            "rhs_evaluations": stats.get("rhs_evaluations"),
            "events_at": [round(t, 9) for t in stats.get("events", [])],
        }
    wall = time.perf_counter() - t_wall
    meta.update(
        controller=args.controller if args.ssp is None else f"{args.ssp}: controller",
        plant=args.plant if args.ssp is None else f"{args.ssp}: plant",
        parameters=[f"{a.role}.{a.var.name}={a.value}" for a in setup.assignments],
    )
    write_run(args, say, setup, chosen, names, data, wall, meta, flown)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
