"""heli-pil: the controller as firmware on an emulated Cortex-M7, flown
processor-in-the-loop against a plant FMU by heli-cosim's own loop."""

from __future__ import annotations

import argparse
import contextlib
import sys
import time
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ..cosim import CsExperiment, Master, cosim_instances, experiment_times
from ..errors import RunnerError
from ..fmi import Interface
from ..instances import Instance
from ..parameters import value_with_overrides
from ..pil.bound import transcendental_bound
from .common import add_out, add_quiet, add_set, configure_logging, option, run, say_unless, show_warnings
from .cosim import add_fmus, load_setup, write_run

if TYPE_CHECKING:
    from ..pil.instance import BoardInstance
    from ..pil.link import Board
    from ..setup import Setup

#: where scripts/build-firmware.sh leaves what heli-pil needs
FIRMWARE = "heli-firmware/target/thumbv7em-none-eabihf/release/heli-firmware"
INSN_COUNTER = "target/release/libpil_insn_count.so"
PARAMS_TOOL = "target/release/pil-params"


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="heli-pil",
        description="Processor-in-the-loop: the controller firmware on QEMU's MPS2 AN500 (Cortex-M7, "
        "double-precision FPU) in place of HeliController.fmu, flown against a plant FMU by heli-cosim's "
        "Co-Simulation loop with the inputs held over each step; the same CSV and summary as heli-cosim, "
        "plus the board's instructions per control step, its stack and the controller FMU fed the same "
        "inputs beside it.",
    )
    add_fmus(p, controller="the controller FMU the board stands in for (its variables, and the shadow)")
    p.add_argument("--firmware", default=FIRMWARE, help="the firmware ELF (default: %(default)s)")
    p.add_argument(
        "--insn-counter", default=INSN_COUNTER,
        help="the QEMU plugin that counts the board's instructions per step, or 'none' (default: %(default)s)",
    )
    p.add_argument("--pil-params", default=PARAMS_TOOL, help="the parameter block's tool (default: %(default)s)")
    p.add_argument("--qemu", default="qemu-system-arm", help="QEMU for Arm (default: %(default)s)")
    p.add_argument(
        "--board-timeout", type=float, default=5.0,
        help="seconds the board may take to answer a request before it counts as stopped (default: %(default)s)",
    )
    p.add_argument(
        "--no-shadow", action="store_true",
        help="fly the board alone (no controller FMU beside it, no comparison of their outputs)",
    )
    p.add_argument("--start-time", type=float, default=None, help="default: the controller's DefaultExperiment, else 0")
    p.add_argument("--stop-time", type=float, default=None, help="default: the controller's DefaultExperiment (60 s)")
    p.add_argument("--step", type=float, default=None, help="communication step [s] (default: DefaultExperiment's)")
    p.add_argument("--output-interval", type=float, default=0.01, help="recording interval [s] (default: %(default)s)")
    add_set(p, "set a parameter (repeatable); prefix plant. or controller. to target one")
    add_out(p)
    p.add_argument("--no-plots", action="store_true", help="do not write PNG figures")
    add_quiet(p)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    configure_logging(args.quiet)
    show_warnings()
    return run("heli-pil", lambda: _run(args, say_unless(args.quiet)))


def _run(args: argparse.Namespace, say: Callable[..., None]) -> int:
    from ..pil.instance import BoardInstance
    from ..pil.link import Board

    if not args.board_timeout > 0:
        raise RunnerError(f"--board-timeout {args.board_timeout}: must be > 0")
    with contextlib.ExitStack() as exit_stack:
        setup, chosen = load_setup(args, say, exit_stack)
        start, stop, step = experiment_times(setup, args.start_time, args.stop_time, args.step)
        counter = None if args.insn_counter == "none" else args.insn_counter
        with option("--firmware", " ", about="firmware"):
            board = Board(args.firmware, counter, args.qemu, timeout=args.board_timeout)
        exit_stack.callback(board.close)
        say(f"board:      {board.hello.firmware} ({args.firmware}) on QEMU {' '.join(_machine())}")
        shadow = None
        if not args.no_shadow:
            shadow_fmu = Instance(setup.controller, Interface.CO_SIMULATION)
            # terminated by the board's instance (ctrl.terminate), freed here
            exit_stack.callback(shadow_fmu.close, False)
            shadow = shadow_fmu.instance
        ctrl = BoardInstance(board, setup.controller, args.pil_params, shadow)
        plant_fmu = Instance(setup.plant, Interface.CO_SIMULATION)
        exit_stack.callback(plant_fmu.close, True)
        say(f"co-simulation {start:g}..{stop:g} s, step {step:g} s, inputs held, "
            f"output every {args.output_interval:g} s")
        experiment = CsExperiment(start, stop, step, args.output_interval, 0, Master.FMPY, 0)
        t_wall = time.perf_counter()
        names, data = cosim_instances(ctrl, plant_fmu.instance, setup, experiment)
        ctrl.terminate()
        wall = time.perf_counter() - t_wall
        meta: dict[str, Any] = {
            "interface": Interface.CO_SIMULATION.value,
            "step": step,
            "input_derivatives": 0,
            "plant_input_derivatives": 0,
            "controller": f"{board.hello.firmware} on QEMU {' '.join(_machine())} (for {args.controller})",
            "plant": args.plant if args.ssp is None else f"{args.ssp}: plant",
            "parameters": [f"{a.role}.{a.var.name}={a.value}" for a in setup.assignments],
            "pil": pil_figures(board, ctrl, setup, names, data, stop),
        }
        write_run(args, say, setup, chosen, names, data, wall, meta)
    return 0


def _machine() -> tuple[str, ...]:
    from ..pil.link import MACHINE

    return MACHINE


def pil_figures(board: Board, ctrl: BoardInstance, setup: Setup, names: list[str], data: np.ndarray,
                stop: float) -> dict[str, Any]:
    """The board's figures for the summary: its firmware's flash and RAM,
    the worst stack depth, the instructions per control step (the TICKs
    that stepped), and the largest differences from the shadow FMU with
    the bound they must keep (`bound`)."""
    stats = ctrl.stats
    if stats is None:
        raise RunnerError("the board gave no figures (it was not finished)")
    image = board.image
    figures: dict[str, Any] = {
        "firmware": board.hello.firmware,
        "flash_bytes": image.flash,
        "static_ram_bytes": image.static_ram,
        "stack_worst_bytes": stats.stack_used,
        "stack_size_bytes": stats.stack_size,
        "ticks": stats.ticks,
    }
    if stats.instructions is not None:
        stepped = stats.instructions[ctrl.stepped_ticks]
        figures["instructions_per_step"] = {
            "steps": int(len(stepped)),
            "median": float(np.median(stepped)),
            "p99": float(np.percentile(stepped, 99)),
            "max": int(stepped.max()),
        }
    if ctrl.comparison is not None:
        shadow = ctrl.comparison.as_dict()
        params = {
            n: float(value_with_overrides(setup.controller, n, setup.assignments))
            for n, v in setup.controller.parameters.items()
            if v.start is not None
        }
        t_m = data[:, names.index("T_m")]
        limit = transcendental_bound(params, int(params["reference"]), stop, (float(t_m.min()), float(t_m.max())))
        shadow["bound"] = limit
        shadow["within_bound"] = all(shadow["max_abs_difference"][n] <= b for n, b in limit.items())
        figures["shadow"] = shadow
    return figures


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
