"""The emulated board as the controller instance of heli-cosim's
Co-Simulation loop (`fmi.FmuInstance`): the loop sets its inputs, reads its
outputs and steps it as it does the controller FMU, by the FMU's value
references, and the board answers by name (its HELO).

One round trip a communication step: a step is sent with the next TICK
(which steps the internal states over [t, t + h] with the inputs held, then
evaluates the law at t + h for the new inputs), as the firmware's own loop
runs, tick by tick. Beside it the controller FMU itself (`shadow`), fed the
same inputs and stepped alike: every output read from the board is compared
with the FMU's, the host law fed the same measurements (`Shadow`).
"""

from __future__ import annotations

import struct
import subprocess
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NoReturn

import numpy as np

from ..connections import Side
from ..errors import RunnerError
from ..fmi import DiscreteStates, FmiVersion, FmuInstance, RealTransfer
from .link import FAIL, OUTPUTS, STEP_FIRST, TICK, Board, BoardError, BoardStats


@dataclass
class Shadow:
    """The largest |board - FMU| of each output over the run, and when."""

    names: tuple[str, ...]
    worst: np.ndarray = field(init=False)
    at: np.ndarray = field(init=False)
    #: output reads compared (each a communication point, some of them twice)
    compared: int = 0

    def __post_init__(self) -> None:
        self.worst = np.zeros(len(self.names))
        self.at = np.full(len(self.names), np.nan)

    def compare(self, index: np.ndarray, board: np.ndarray, fmu: np.ndarray, t: float) -> None:
        diff = np.abs(board - fmu)
        worse = diff > self.worst[index]
        if worse.any():
            self.worst[index[worse]] = diff[worse]
            self.at[index[worse]] = t
        self.compared += 1

    def as_dict(self) -> dict[str, Any]:
        return {
            "compared": self.compared,
            "max_abs_difference": {n: float(w) for n, w in zip(self.names, self.worst)},
            "at": {n: (None if np.isnan(a) else float(a)) for n, a in zip(self.names, self.at)},
        }


class BoardInstance:
    """`board` standing in for the controller FMU `side` (Co-Simulation
    only, inputs held: no input or output derivatives); `shadow` the
    controller FMU's own instance, driven alike. `params_tool` is
    pil-params (the parameter block from the FMU's table)."""

    role = "controller"
    fmu = None

    def __init__(self, board: Board, side: Side, params_tool: str | Path, shadow: FmuInstance | None = None):
        self.board, self.side, self.shadow = board, side, shadow
        self.params_tool = Path(params_tool)
        hello = board.hello
        index: dict[int, tuple[str, int]] = {}
        for kind, names in (("input", hello.inputs), ("output", hello.outputs)):
            for i, name in enumerate(names):
                v = side.by_name.get(name)
                if v is None or v.causality != kind:
                    raise RunnerError(
                        f"the firmware ({hello.firmware}) has the {kind} {name}, which the controller FMU "
                        f"{side.path} has not: not the firmware of this controller"
                    )
                index[int(v.valueReference)] = (kind, i)
        for v in side.real_outputs:
            if int(v.valueReference) not in index:
                raise RunnerError(f"the firmware ({hello.firmware}) has no output {v.name} of {side.path}")
        self.index = index
        self.inputs = np.zeros(len(hello.inputs))
        self.outputs = np.zeros(len(hello.outputs))
        self.comparison = Shadow(hello.outputs) if shadow is not None else None
        self.parameters: dict[int, Any] = {}
        self.start = 0.0
        #: the step to send with the next TICK
        self.pending: tuple[float, float] | None = None
        self.current = False
        self.time = 0.0
        self.stats: BoardStats | None = None
        self.shadow_terminated = False
        #: whether each TICK sent stepped first (the control steps proper)
        self.stepped: list[bool] = []
        self._tick = struct.Struct(f"<IIdd{len(self.inputs)}d")
        self._request = bytearray(self._tick.size)

    @property
    def version(self) -> FmiVersion:
        return self.side.fmi_version

    # -- the experiment -------------------------------------------------------

    def setup_experiment(self, tolerance: float | None, start: float, stop: float | None) -> None:
        self.start = self.time = start
        if self.shadow is not None:
            self.shadow.setup_experiment(tolerance, start, stop)

    def set_values(self, type_name: str, vrs: Sequence[int], values: Sequence[Any]) -> None:
        """Parameters (for the parameter block) and unconnected inputs (held)."""
        for vr, value in zip(vrs, values):
            where = self.index.get(int(vr))
            if where is not None and where[0] == "input":
                self.inputs[where[1]] = float(value)
                self.current = False
                continue
            variable = next((v for v in self.side.md.modelVariables if int(v.valueReference) == int(vr)), None)
            if variable is None or variable.causality != "parameter":
                raise RunnerError(f"controller: the board takes parameters and inputs, not value reference {vr}")
            self.parameters[int(vr)] = value
        if self.shadow is not None:
            self.shadow.set_values(type_name, vrs, values)

    def enter_initialization_mode(self) -> None:
        if self.shadow is not None:
            self.shadow.enter_initialization_mode()
        self.board.parameters(self.start, self._parameter_block())

    def exit_initialization_mode(self) -> None:
        if self.shadow is not None:
            self.shadow.exit_initialization_mode()

    def _parameter_block(self) -> bytes:
        if not self.params_tool.is_file():
            raise RunnerError(f"no {self.params_tool} (scripts/build-firmware.sh builds it)")
        args = [f"{vr}={value}" for vr, value in self.parameters.items()]
        done = subprocess.run([str(self.params_tool), *args], capture_output=True, text=True)
        if done.returncode != 0:
            raise RunnerError(f"controller parameters: {done.stderr.strip() or done.returncode}")
        return bytes.fromhex(done.stdout.strip())

    # -- the exchange -------------------------------------------------------------

    def bind_reals(self, vrs: Sequence[int], buf: np.ndarray) -> RealTransfer:
        where = [self.index.get(int(vr)) for vr in vrs]
        if any(w is None for w in where):
            missing = [vr for vr, w in zip(vrs, where) if w is None]
            raise RunnerError(f"controller: the board has no variable with value reference {missing[0]}")
        kinds = {w[0] for w in where if w is not None}
        positions = np.array([w[1] for w in where if w is not None], dtype=int)
        shadow = self.shadow
        shadow_buf = np.zeros(len(vrs))
        shadow_read, shadow_write = shadow.bind_reals(vrs, shadow_buf) if shadow is not None else (None, None)
        if kinds == {"input"}:

            def write() -> None:
                self.inputs[positions] = buf
                self.current = False
                if shadow_write is not None:
                    shadow_buf[:] = buf
                    shadow_write()

            def read() -> None:
                buf[:] = self.inputs[positions]

            return read, write
        if kinds == {"output"}:
            comparison = self.comparison

            def read_outputs() -> None:
                if not self.current:
                    self._exchange()
                buf[:] = self.outputs[positions]
                if shadow_read is not None and comparison is not None:
                    shadow_read()
                    comparison.compare(positions, buf, shadow_buf, self.time)

            return read_outputs, _refuse("set the board's outputs")
        raise RunnerError("controller: one call over the board's inputs and outputs at once")

    def _exchange(self) -> None:
        """One TICK: the pending step, then the outputs for the inputs set."""
        step = self.pending
        flags, (t, h) = (STEP_FIRST, step) if step is not None else (0, (self.time, 0.0))
        self._tick.pack_into(self._request, 0, flags, 0, t, h, *self.inputs)
        try:
            tag, payload = self.board.request(TICK, bytes(self._request))
        except BoardError as e:
            raise BoardError(f"{e} (at {'the ' if step is not None else ''}{_tick_at(step is not None, t)})") from None
        if tag == FAIL:
            at = _tick_at(step is not None, t)
            raise RunnerError(f"the board's controller refused ({at}): {payload.decode('utf-8', 'replace')}")
        if tag != OUTPUTS or len(payload) != 8 * len(self.outputs):
            raise self.board.error(f"protocol error: the board answered a TICK with {tag!r}")
        self.stepped.append(step is not None)
        if step is not None:
            self.time = t + h
            self.pending = None
        self.outputs[:] = np.frombuffer(payload, dtype="<f8")
        self.current = True

    def do_step(self, t: float, h: float) -> None:
        if self.pending is not None:
            # two steps with no read between: the first goes now
            self._exchange()
        self.pending = (t, h)
        self.current = False
        if self.shadow is not None:
            self.shadow.do_step(t, h)

    @property
    def stepped_ticks(self) -> np.ndarray:
        """A mask over the TICKs sent: those that stepped."""
        return np.array(self.stepped, dtype=bool)

    # -- the end ----------------------------------------------------------------

    def terminate(self) -> None:
        """DONE to the board (its figures in `stats`) and the shadow terminated, once."""
        if self.stats is None and self.board.proc is not None and self.board.proc.poll() is None:
            self.stats = self.board.finish()
        if self.shadow is not None and not self.shadow_terminated:
            self.shadow_terminated = True
            self.shadow.terminate()

    def free(self) -> None:
        self.board.close()
        if self.shadow is not None:
            self.shadow.free()

    def c_functions(self, names: Sequence[str]) -> tuple[int, dict[str, int]] | None:
        return None

    # -- what the board does not do -----------------------------------------------

    def bind_output_derivatives(self, vrs: Sequence[int], orders: Sequence[int], buf: np.ndarray) -> Any:
        raise RunnerError("controller: the board gives no output derivatives (the PIL loop holds its inputs)")

    def bind_input_derivatives(self, vrs: Sequence[int], orders: Sequence[int], buf: np.ndarray) -> Any:
        raise RunnerError("controller: the board takes no input derivatives (the PIL loop holds its inputs)")

    def reset(self) -> None:
        raise RunnerError("controller: the board cannot be reset; start it again")

    def set_time(self, t: float) -> None:
        _model_exchange()

    def set_continuous_states(self, px: Any, nx: int) -> None:
        _model_exchange()

    def get_continuous_states(self, px: Any, nx: int) -> None:
        _model_exchange()

    def get_derivatives(self, pdx: Any, nx: int) -> None:
        _model_exchange()

    def get_directional_derivative(
        self, unknowns: Sequence[int], knowns: Sequence[int], seed: Sequence[float]
    ) -> list[float]:
        raise RunnerError("controller: the board gives no directional derivatives")

    def enter_event_mode(self) -> None:
        _model_exchange()

    def enter_continuous_time_mode(self) -> None:
        _model_exchange()

    def update_discrete_states(self) -> DiscreteStates:
        _model_exchange()

    def completed_integrator_step(self) -> tuple[bool, bool]:
        _model_exchange()


def _model_exchange() -> NoReturn:
    raise RunnerError("controller: the board runs Co-Simulation only (its own 1 ms RK4 steps)")


def _refuse(what: str) -> Callable[[], None]:
    def refuse() -> None:
        raise RunnerError(f"controller: cannot {what}")

    return refuse


def _tick_at(stepping: bool, t: float) -> str:
    """Where a TICK failed: the step from `t`, or `t` itself (no step pending)."""
    return f"step from t = {t:.6g} s" if stepping else f"t = {t:.6g} s"
