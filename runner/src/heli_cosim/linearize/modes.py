"""The modes of a linearisation: eigenvalues named by the states that carry
them (participation factors), and their table."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..buses import Measured

#: Mode names of the states on no bus: the minimal attitude, the hi-fi
#: plant's rotor states, the controller's estimates.
OWN_GROUPS = {
    "dtheta_x": "roll/pitch", "dtheta_y": "roll/pitch", "dtheta_z": "yaw",
    "a_flap": "flapping", "b_flap": "flapping",
    "T_m_rotor": "main-rotor thrust lag", "T_t_rotor": "tail-rotor thrust lag",
    "sigma_hat_x": "adaptive sigma_hat", "sigma_hat_y": "adaptive sigma_hat", "sigma_hat_z": "adaptive sigma_hat",
    "zeta_hat_x": "adaptive zeta_hat", "zeta_hat_y": "adaptive zeta_hat", "zeta_hat_z": "adaptive zeta_hat",
}  # fmt: skip


def groups(measured: Measured) -> dict[str, str]:
    """Mode names by the state groups that dominate an eigenvector: the
    measured position (z: the height), velocity (z: heave) and body rate
    (x, y: roll/pitch, z: yaw) by the plant's names, and `OWN_GROUPS`."""
    (px, py, pz), (vx, vy, vz), (wx, wy, wz) = measured.position, measured.velocity, measured.rate
    return {
        px: "position", py: "position", pz: "height",
        vx: "surge/sway", vy: "surge/sway", vz: "heave",
        wx: "roll/pitch", wy: "roll/pitch", wz: "yaw",
        **OWN_GROUPS,
    }  # fmt: skip


@dataclass
class Mode:
    eigenvalue: complex
    name: str

    @property
    def frequency(self) -> float:
        """Natural frequency |λ| [rad/s]."""
        return abs(self.eigenvalue)

    @property
    def damping(self) -> float:
        return -self.eigenvalue.real / abs(self.eigenvalue) if self.eigenvalue != 0 else float("nan")


def modes(a: np.ndarray, states: Sequence[str], names: dict[str, str], neutral: float = 1e-7) -> list[Mode]:
    """Eigenvalues of `a` (one of each conjugate pair), named by the state
    groups (`names`: state -> group, see `groups`) that carry most of the
    eigenvector; |λ| below `neutral` is an
    integrator (the eigenvectors of the defective zero eigenvalue name
    nothing)."""
    values, vectors = np.linalg.eig(a)
    # Participation factors |w_i v_i| (left and right eigenvector): which
    # states a mode is, independent of their units. The left eigenvectors
    # from Aᵀ, matched by eigenvalue (the zero block is defective, so V⁻¹
    # does not exist).
    left_values, left_vectors = np.linalg.eig(a.T)
    out = []
    for k in np.argsort(-values.real):
        lam = complex(values[k])
        if lam.imag < -1e-12:
            continue
        if abs(lam) < neutral:
            out.append(Mode(0j, "integrator (neutral)"))
            continue
        weights: dict[str, float] = {}
        # of a repeated eigenvalue, the left vector that pairs with this one
        near = np.flatnonzero(np.abs(left_values - lam) <= 1e-6 * max(1.0, abs(lam)))
        w = left_vectors[:, max(near, key=lambda i: abs(left_vectors[:, i] @ vectors[:, k]))]
        v = np.abs(w * vectors[:, k])
        v = v / v.sum()
        for name, w in zip(states, v):
            group = names.get(name, name)
            weights[group] = weights.get(group, 0.0) + w
        ranked = sorted(weights.items(), key=lambda kv: -kv[1])
        name = ranked[0][0] if ranked[0][1] >= 0.6 else f"{ranked[0][0]} + {ranked[1][0]}"
        out.append(Mode(lam, name))
    return out


def mode_table(ms: Sequence[Mode]) -> str:
    lines = [f"  {'eigenvalue [1/s]':>28}  {'damping':>8}  {'freq [rad/s]':>12}  {'[Hz]':>7}  mode"]
    for m in ms:
        lam = m.eigenvalue
        value = f"{lam.real:.5g}" + (f" ± {abs(lam.imag):.5g}j" if abs(lam.imag) > 1e-12 else "")
        damping = f"{m.damping:8.4f}" if m.eigenvalue != 0 else f"{'':>8}"
        lines.append(f"  {value:>28}  {damping}  {m.frequency:12.5g}  {m.frequency / (2 * math.pi):7.3g}  {m.name}")
    return "\n".join(lines)
