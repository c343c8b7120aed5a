"""PNG figures reproducing the paper's Figures 2-7, plus a 2x3 overview."""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from .connections import Side  # noqa: E402
from .summary import AXES, column, columns, e_R_norm, vector  # noqa: E402

COLORS = {"x": "tab:blue", "y": "tab:orange", "z": "tab:green"}


def _unit(units: dict[str, str], prefix: str) -> str:
    """The unit of the signal `prefix`x as the model descriptions give it
    (`units_of`), written for a label."""
    u = units.get(prefix + "x", "")
    return {"m/s2": "m/s²", "N.m": "N m", "": "1"}.get(u, u)


def _events(ax: Axes, t: np.ndarray) -> None:
    """Mark the reference switch (10 s) and the mass drop (30 s) when in range."""
    for te in (10.0, 30.0):
        if t[0] < te < t[-1]:
            ax.axvline(te, color="0.75", lw=0.8, ls=":", zorder=0)


def _components(ax: Axes, t: np.ndarray, v: np.ndarray, symbol: str, unit: str, title: str) -> None:
    for i, a in enumerate(AXES):
        ax.plot(t, v[:, i], color=COLORS[a], lw=1.0, label=f"{symbol}$_{a}$")
    _events(ax, t)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(f"{symbol} [{unit}]")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)


def draw_trajectory(ax: Any, names: Sequence[str], data: np.ndarray, position: Sequence[str]) -> None:
    """The measured `position` and the reference p_c, on a 3D axes
    (mpl_toolkits' Axes3D, which add_subplot types as Axes)."""
    p, pc = columns(names, data, position), vector(names, data, "p_c_")
    if pc is not None:
        ax.plot(pc[:, 0], pc[:, 1], pc[:, 2], "k--", lw=1.0, label="reference $p_c$")
    if p is not None:
        ax.plot(p[:, 0], p[:, 1], p[:, 2], color="tab:red", lw=1.2, label="helicopter $p$")
        ax.scatter([p[0, 0]], [p[0, 1]], [p[0, 2]], color="tab:red", s=12)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title("3D trajectory tracking")
    ax.legend(loc="upper left", fontsize=8)


def draw_position_error(
    ax: Axes, names: Sequence[str], data: np.ndarray, units: dict[str, str], position: Sequence[str]
) -> None:
    """p_e, or the measured `position` less p_c."""
    v = vector(names, data, "p_e_")
    if v is None:
        p, pc = columns(names, data, position), vector(names, data, "p_c_")
        v = p - pc if p is not None and pc is not None else None
    if v is not None:
        _components(ax, data[:, 0], v, "$p_e$", _unit(units, "p_e_"), "Position tracking error")


def draw_attitude_error(ax: Axes, names: Sequence[str], data: np.ndarray, units: dict[str, str]) -> None:
    v = vector(names, data, "e_R_")
    if v is not None:
        _components(ax, data[:, 0], v, "$e_R$", _unit(units, "e_R_"), "Attitude tracking error")


def draw_eR_norm(ax: Axes, names: Sequence[str], data: np.ndarray) -> None:
    t = data[:, 0]
    n = e_R_norm(names, data)
    if n is not None:
        ax.plot(t, n, color="tab:purple", lw=1.0, label=r"$\|e_R\|$")
    ax.axhline(1.0, color="tab:red", ls="--", lw=1.0, label="bound 1")
    _events(ax, t)
    top = float(np.nanmax(n)) if n is not None and np.any(np.isfinite(n)) else 1.0
    ax.set_ylim(0, max(1.1, 1.05 * top))
    ax.set_xlabel("t [s]")
    ax.set_ylabel(r"$\|e_R\|$ [1]")
    ax.set_title(r"$\|e_R\|$")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)


def draw_sigma(
    ax: Axes,
    names: Sequence[str],
    data: np.ndarray,
    units: dict[str, str],
    kappa_f: dict[str, float] | None = None,
) -> None:
    v = vector(names, data, "sigma_hat_")
    if v is None:
        return
    t = data[:, 0]
    _components(ax, t, v, r"$\hat\sigma$", _unit(units, "sigma_hat_"), r"Adaptive estimate $\hat\sigma$")
    if kappa_f:
        levels = sorted({float(k) for k in kappa_f.values() if k is not None})
        for i, k in enumerate(levels):
            lab = r"$\pm\kappa_f$" if i == 0 else None
            ax.axhline(k, color="tab:red", ls="--", lw=0.8, label=lab)
            ax.axhline(-k, color="tab:red", ls="--", lw=0.8)
        ax.legend(loc="best", fontsize=8)


def draw_zeta(ax: Axes, names: Sequence[str], data: np.ndarray, units: dict[str, str]) -> None:
    v = vector(names, data, "zeta_hat_")
    if v is not None:
        _components(ax, data[:, 0], v, r"$\hat\varsigma$", _unit(units, "zeta_hat_"),
                    r"Adaptive estimate $\hat\varsigma$")


def make_plots(
    names: Sequence[str],
    data: np.ndarray,
    out_dir: str,
    units: dict[str, str],
    position: Sequence[str],
    kappa_f: dict[str, float] | None = None,
) -> list[str]:
    """Write the six figures and results.png into out_dir; returns the paths.
    `units`: name -> unit (`units_of`); `position`: the measured position's names."""
    names = list(names)
    os.makedirs(out_dir, exist_ok=True)
    written: list[str] = []

    def save(fig: Figure, fname: str) -> None:
        path = os.path.join(out_dir, fname)
        fig.tight_layout()
        fig.savefig(path, dpi=120)
        plt.close(fig)
        written.append(path)

    fig = plt.figure(figsize=(7, 6))
    draw_trajectory(fig.add_subplot(projection="3d"), names, data, position)
    save(fig, "trajectory_3d.png")

    singles: list[tuple[str, Callable[[Axes], None]]] = [
        ("position_error.png", lambda ax: draw_position_error(ax, names, data, units, position)),
        ("attitude_error.png", lambda ax: draw_attitude_error(ax, names, data, units)),
        ("eR_norm.png", lambda ax: draw_eR_norm(ax, names, data)),
        ("sigma_hat.png", lambda ax: draw_sigma(ax, names, data, units, kappa_f)),
        ("zeta_hat.png", lambda ax: draw_zeta(ax, names, data, units)),
    ]
    for fname, draw in singles:
        fig, ax = plt.subplots(figsize=(7, 4))
        draw(ax)
        save(fig, fname)

    fig = plt.figure(figsize=(16, 9))
    draw_trajectory(fig.add_subplot(2, 3, 1, projection="3d"), names, data, position)
    for i, (_, draw) in enumerate(singles):
        draw(fig.add_subplot(2, 3, i + 2))
    save(fig, "results.png")
    return written


def units_of(*sides: Side) -> dict[str, str]:
    """name -> unit from the model descriptions (for axis labels)."""
    return {v.name: side.unit(v.name) for side in sides for v in side.md.modelVariables if side.unit(v.name)}


__all__ = ["make_plots", "units_of", "column"]
