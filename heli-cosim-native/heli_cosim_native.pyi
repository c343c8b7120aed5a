"""The runner's native master (heli-cosim-native/src/lib.rs); the runner's
side is heli_cosim.native."""

from typing import Any

class CallError(Exception):
    """args: (FMI function, status)."""

class StepEnded(Exception):
    """args: (side, terminate, early_return, last_time, t, h)."""

class CallbackError(Exception):
    """args: (FMI function, status)."""

FmuArg = tuple[int, int, dict[str, int]]
LinkArg = tuple[int, int, list[int], list[int], list[int]]
TransferArg = tuple[
    int, int, list[int], list[int], int, int | None, list[int] | None, tuple[int, list[int], list[int]] | None
]

class CsLoop:
    def __init__(
        self,
        fmus: list[FmuArg],
        links: list[LinkArg],
        transfers: list[TransferArg],
        grid: tuple[float, float, int, int],
        table: Any,
    ) -> None: ...
    def run(self, k_end: int) -> None: ...
    def finish(self) -> None: ...
    @property
    def k(self) -> int: ...
    @property
    def t(self) -> float: ...
    @property
    def recorded(self) -> int: ...

class MeRhs:
    def __init__(self, fmus: list[FmuArg], links: list[LinkArg], states: tuple[int, int]) -> None: ...
    def evaluate(self, t: float, x: Any, dx: Any) -> None: ...

def functions(version: int) -> tuple[str, ...]: ...
def intermediate_update_address() -> int: ...
def extrapolate(
    order: int, attitude: list[int] | None, t: float, base: list[float], rates: list[float], time: float
) -> list[float]: ...
