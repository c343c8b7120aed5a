"""The minimal attitude: the quaternion's tangent maps and the reduction of
the FMU's states (with q) to the minimal ones (with δθ), q = q0 ⊗ (1, δθ/2)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..trim import QUATERNION

#: The minimal attitude of the reduced state.
ANGLES = ("dtheta_x", "dtheta_y", "dtheta_z")


def quaternion_product(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    aw, av = a[0], a[1:]
    bw, bv = b[0], b[1:]
    return np.concatenate([[aw * bw - av @ bv], aw * bv + bw * av + np.cross(av, bv)])


def tangent_maps(q0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """E (4×3): dq = ½ q0 ⊗ (0, δθ); P (3×4): δθ = 2 vec(q0* ⊗ dq)/|q0|², P E = I."""
    e = np.column_stack([0.5 * quaternion_product(q0, np.concatenate([[0.0], col])) for col in np.eye(3)])
    conj = q0 * np.array([1.0, -1.0, -1.0, -1.0]) / (q0 @ q0)
    p = np.vstack([2.0 * quaternion_product(conj, col)[1:] for col in np.eye(4)]).T
    return e, p


def reduction(
    state_names: Sequence[str], q0: np.ndarray, extra_names: Sequence[str] = ()
) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """E (n×r), P (r×n) mapping the FMU's states (with q) to the minimal ones
    (with δθ) and back, for the quaternion at `q0`; `extra_names` follow the
    FMU's states unchanged (the controller's). Returns E, P, the reduced names."""
    names = [*state_names, *extra_names]
    iq = [names.index(n) for n in QUATERNION]
    reduced: list[str] = []
    for n in names:
        if n == QUATERNION[0]:
            reduced.extend(ANGLES)
        elif n not in QUATERNION:
            reduced.append(n)
    e = np.zeros((len(names), len(reduced)))
    p = np.zeros((len(reduced), len(names)))
    ia = [reduced.index(a) for a in ANGLES]
    eq, pq = tangent_maps(q0)
    for k, n in enumerate(names):
        if n not in QUATERNION:
            j = reduced.index(n)
            e[k, j] = p[j, k] = 1.0
    e[np.ix_(iq, ia)] = eq
    p[np.ix_(ia, iq)] = pq
    return e, p, reduced
