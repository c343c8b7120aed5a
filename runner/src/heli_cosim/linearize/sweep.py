"""The closed loop's eigenvalues over a plant parameter, and where a complex
pair first crosses into the right half-plane."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .closed_loop import closed_loop_at


@dataclass
class Sweep:
    parameter: str
    values: np.ndarray
    eigenvalues: list[np.ndarray]
    crossing: float | None


def oscillatory_abscissa(eigenvalues: np.ndarray) -> float:
    """The largest real part among the complex eigenvalues (|Im| > 1e-6)."""
    pairs = eigenvalues[np.abs(eigenvalues.imag) > 1e-6]
    return float(np.max(pairs.real)) if pairs.size else -math.inf


def sweep(
    controller_path: str,
    plant_path: str,
    params: dict[str, float],
    sigma_hat: Sequence[float],
    parameter: str,
    values: np.ndarray,
) -> Sweep:
    """Closed-loop eigenvalues over the plant parameter; the first value at
    which a complex pair crosses into the right half-plane, by bisection."""

    def eigenvalues_at(value: float) -> np.ndarray:
        # each value is linearised at its own equilibrium
        loop, xp, xc, _ = closed_loop_at(controller_path, plant_path, {**params, parameter: value}, sigma_hat)
        with loop:
            a, _, _, _ = loop.jacobian(xp, xc)
            return np.linalg.eigvals(a)

    eigs = [eigenvalues_at(float(v)) for v in values]
    abscissa = [oscillatory_abscissa(e) for e in eigs]
    crossing = None
    for k in range(1, len(values)):
        if abscissa[k - 1] < 0 <= abscissa[k]:
            lo, hi = float(values[k - 1]), float(values[k])
            for _ in range(20):
                mid = 0.5 * (lo + hi)
                if oscillatory_abscissa(eigenvalues_at(mid)) < 0:
                    lo = mid
                else:
                    hi = mid
            crossing = 0.5 * (lo + hi)
            break
    return Sweep(parameter, values, eigs, crossing)
