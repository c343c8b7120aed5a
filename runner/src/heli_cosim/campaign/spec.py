"""A campaign: what to fly (the experiment, the parameter axes, the runs they
expand to) and what to keep. `validate.load` reads one from its file (the
format is described there).

The runs are the grid's product (axes in file order, the last fastest) times
the samples; sample d draws its values from the generator seeded with the
run's `seed`, the same for every grid point, so the grid points are compared
under the same draws.
"""

from __future__ import annotations

import hashlib
import itertools
import math
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..connections import Side
from ..errors import RunnerError
from ..fmi import Interface


class CampaignError(RunnerError):
    """A campaign file that cannot be flown; the message names file, line and key."""

    exit_code = 2



@dataclass(frozen=True)
class Draw:
    """A random parameter: `distribution` with its two numbers (low/high or mean/std)."""

    distribution: str
    a: float
    b: float
    integer: bool

    def sample(self, rng: np.random.Generator) -> float | int:
        if self.distribution == "uniform":
            if self.integer:
                return int(rng.integers(int(self.a), int(self.b), endpoint=True))
            return float(rng.uniform(self.a, self.b))
        if self.distribution == "log-uniform":
            return float(math.exp(rng.uniform(math.log(self.a), math.log(self.b))))
        return float(rng.normal(self.a, self.b))


@dataclass(frozen=True)
class Axis:
    """One parameter of the campaign, by its ``--set`` name."""

    name: str
    #: "Real", "Integer", "Boolean" or "String": the kind of the variable it
    #: sets, of either FMI version (`kind`)
    type: str
    fixed: Any = None
    grid: tuple[Any, ...] | None = None
    draw: Draw | None = None

    @property
    def varied(self) -> bool:
        return self.draw is not None or (self.grid is not None and len(self.grid) > 1)


@dataclass
class Experiment:
    """How each run is flown: the runner's loop and its settings."""

    interface: Interface
    start: float
    stop: float
    step: float
    output_interval: float
    method: str = "RK45"
    rtol: float = 1e-8
    atol: float = 1e-8
    max_step: float = math.inf
    #: co-simulation: the order of input derivatives handed over (heli-cosim's --input-derivatives)
    input_derivatives: int = 0
    #: co-simulation: the order of the plant's (heli-cosim's --plant-input-derivatives)
    plant_input_derivatives: int = 0


@dataclass
class Traces:
    interval: float
    variables: list[str]

    def every(self, output_interval: float) -> int:
        return int(round(self.interval / output_interval))


@dataclass(frozen=True)
class Run:
    run_id: int
    seed: int
    #: axis name -> value, in the campaign's axis order
    values: tuple[tuple[str, Any], ...]

    def specs(self) -> list[str]:
        """The run's parameters as ``--set NAME=VALUE`` strings (values exactly, via repr)."""
        return [f"{name}={spec_value(v)}" for name, v in self.values]


def spec_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    return str(v)


@dataclass
class Campaign:
    path: str
    text: str
    name: str
    description: str
    controller: str
    plant: str
    experiment: Experiment
    axes: list[Axis]
    samples: int
    seed: int
    metrics: list[str]
    limits: dict[str, float]
    traces: Traces | None
    maps: list[str]
    #: the two model descriptions, read while checking
    sides: tuple[Side, Side] | None = field(default=None, repr=False, compare=False)

    @property
    def sha256(self) -> str:
        return hashlib.sha256(self.text.encode()).hexdigest()

    @property
    def grid_axes(self) -> list[Axis]:
        return [a for a in self.axes if a.grid is not None]

    @property
    def random_axes(self) -> list[Axis]:
        return [a for a in self.axes if a.draw is not None]

    @property
    def n_runs(self) -> int:
        return math.prod(len(a.grid or ()) for a in self.grid_axes) * self.samples

    def draw_seed(self, d: int) -> int:
        """The seed of sample d (one 63-bit integer, so a row can be redrawn alone)."""
        state = np.random.SeedSequence([self.seed, d]).generate_state(2, dtype=np.uint32)
        return int((int(state[0]) << 31) ^ int(state[1]))

    def draws(self, d: int) -> dict[str, Any]:
        rng = np.random.default_rng(self.draw_seed(d))
        return {a.name: a.draw.sample(rng) for a in self.random_axes if a.draw is not None}

    def runs(self) -> Iterator[Run]:
        grids = [a.grid or () for a in self.grid_axes]
        draws = [self.draws(d) for d in range(self.samples)]
        run_id = 0
        for point in itertools.product(*grids):
            at = dict(zip((a.name for a in self.grid_axes), point))
            for d in range(self.samples):
                values = []
                for a in self.axes:
                    if a.grid is not None:
                        values.append((a.name, at[a.name]))
                    elif a.draw is not None:
                        values.append((a.name, draws[d][a.name]))
                    else:
                        values.append((a.name, a.fixed))
                yield Run(run_id, self.draw_seed(d), tuple(values))
                run_id += 1
