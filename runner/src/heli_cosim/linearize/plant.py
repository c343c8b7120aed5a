"""A, B, C, D of a plant FMU at its current point from its directional
derivatives, in its own states and reduced to the minimal attitude."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..operating_point import OperatingPoint
from ..trim import QUATERNION
from .reduction import reduction


@dataclass
class Linearization:
    """ẋ = A x + B u, y = C x + D u about a point, minimal and in FMU states."""

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    d: np.ndarray
    states: list[str]
    inputs: list[str]
    outputs: list[str]
    a_fmu: np.ndarray
    b_fmu: np.ndarray
    c_fmu: np.ndarray
    d_fmu: np.ndarray
    fmu_states: list[str]

    def arrays(self) -> dict[str, np.ndarray]:
        return {
            "A": self.a, "B": self.b, "C": self.c, "D": self.d,
            "states": np.array(self.states), "inputs": np.array(self.inputs), "outputs": np.array(self.outputs),
            "A_fmu": self.a_fmu, "B_fmu": self.b_fmu, "C_fmu": self.c_fmu, "D_fmu": self.d_fmu,
            "fmu_states": np.array(self.fmu_states),
        }  # fmt: skip


def linearize_plant(plant: OperatingPoint) -> Linearization:
    """At the plant's current states and inputs, from its directional derivatives."""
    unknowns = plant.derivative_names + plant.output_names
    jac = plant.jacobian(unknowns, plant.state_names + plant.input_names)
    nx, ni = plant.nx, len(plant.input_names)
    a, b = jac[:nx, :nx], jac[:nx, nx : nx + ni]
    c, d = jac[nx:, :nx], jac[nx:, nx : nx + ni]
    x = plant.states()
    q0 = x[[plant.state_names.index(n) for n in QUATERNION]]
    e, p, reduced = reduction(plant.state_names, q0)
    return Linearization(
        p @ a @ e, p @ b, c @ e, d, reduced, list(plant.input_names), list(plant.output_names), a, b, c, d,
        list(plant.state_names),
    )  # fmt: skip
