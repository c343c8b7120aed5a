"""A campaign's pictures from its table: a histogram of each metric, each metric
against each varied parameter, and for a grid of two or more parameters a map
of each mapped metric over the first two (one per value of the others), broken
cells marked."""

from __future__ import annotations

import itertools
import math
import os
from typing import Any

import numpy as np
import pyarrow as pa

from ..summary import metric_kind
from .spec import Campaign
from .worker import BROKEN


def _columns(table: pa.Table) -> dict[str, np.ndarray]:
    out = {}
    for name in table.column_names:
        col = table.column(name)
        if pa.types.is_floating(col.type) or pa.types.is_integer(col.type):
            out[name] = np.array([np.nan if v is None else v for v in col.to_pylist()], dtype=float)
        elif pa.types.is_boolean(col.type):
            out[name] = np.array([np.nan if v is None else float(v) for v in col.to_pylist()])
        else:
            out[name] = np.array(["" if v is None else v for v in col.to_pylist()], dtype=object)
    return out


def _grid_of_subplots(n: int, plt: Any, width: float = 3.2, height: float = 2.4) -> tuple[Any, list[Any]]:
    cols = min(n, 5)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(width * cols, height * rows), squeeze=False)
    flat = [ax for row in axes for ax in row]
    for ax in flat[n:]:
        ax.set_visible(False)
    return fig, flat[:n]


def make_figures(c: Campaign, table: pa.Table, out_dir: str) -> list[str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    os.makedirs(out_dir, exist_ok=True)
    cols = _columns(table)
    broken = cols["status"] == BROKEN
    # the numeric metrics this campaign has values of (a 10 s run has no 45-60 s window)
    metrics = [m for m in c.metrics if metric_kind(m) == "float" and np.isfinite(cols[m]).any()]
    written: list[str] = []
    if not metrics:  # every run broken before it had any (nothing to draw)
        return written

    # histograms of the metrics, ok and broken runs stacked
    if metrics and len(table):
        fig, axes = _grid_of_subplots(len(metrics), plt)
        for ax, m in zip(axes, metrics):
            v = cols[m]
            finite = np.isfinite(v)
            ax.hist([v[finite & ~broken], v[finite & broken]], bins=20, stacked=True, label=["ok", "broken"],
                    color=["tab:blue", "tab:red"])
            ax.set_title(m, fontsize=9)
            ax.tick_params(labelsize=7)
        axes[0].legend(fontsize=7)
        fig.suptitle(f"{c.name}: {len(table)} runs, {int(broken.sum())} broken", fontsize=10)
        fig.tight_layout()
        path = os.path.join(out_dir, "histograms.png")
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)

    # each metric against each varied parameter
    for a in (a for a in c.axes if a.varied and a.type in ("Real", "Integer")):
        x = cols[a.name]
        fig, axes = _grid_of_subplots(len(metrics), plt)
        for ax, m in zip(axes, metrics):
            ax.scatter(x[~broken], cols[m][~broken], s=8, label="ok", color="tab:blue")
            ax.scatter(x[broken], cols[m][broken], s=14, marker="x", label="broken", color="tab:red")
            ax.set_title(m, fontsize=9)
            ax.tick_params(labelsize=7)
            if _spans_decades(x):
                ax.set_xscale("log")
        axes[0].legend(fontsize=7)
        fig.supxlabel(a.name, fontsize=9)
        fig.tight_layout()
        path = os.path.join(out_dir, f"vs_{_safe(a.name)}.png")
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)

    # maps over the first two grid axes, one panel per value of the other grid
    # axes (columns: the last of them, rows: the others)
    grid = [a for a in c.grid_axes if a.grid is not None and len(a.grid) > 1]
    if len(grid) >= 2:
        ax_x, ax_y, rest = grid[0], grid[1], grid[2:]
        facets = list(itertools.product(*(a.grid or () for a in rest))) or [()]
        n_cols = len(rest[-1].grid or ()) if rest else 1
        n_rows = len(facets) // n_cols
        for m in c.maps:
            if m not in metrics:
                continue
            fig, panels = plt.subplots(n_rows, n_cols, figsize=(4.6 * n_cols, 3.9 * n_rows), squeeze=False)
            for ax, facet in zip(panels.flat, facets):
                sel = np.ones(len(table), dtype=bool)
                for a, v in zip(rest, facet):
                    sel &= cols[a.name] == v
                _map(ax, fig, cols, sel, broken, m, ax_x, ax_y)
                ax.set_title(", ".join(f"{a.name} = {v:g}" for a, v in zip(rest, facet)) or m, fontsize=9)
            fig.suptitle(f"{m} (median over samples; x: broken run(s))", fontsize=10)
            fig.tight_layout()
            path = os.path.join(out_dir, f"map_{_safe(m)}.png")
            fig.savefig(path, dpi=110)
            plt.close(fig)
            written.append(path)
    return written


def _map(ax: Any, fig: Any, cols: dict[str, np.ndarray], sel: np.ndarray, broken: np.ndarray, m: str,
         ax_x: Any, ax_y: Any) -> None:
    from matplotlib.colors import LogNorm

    xs, ys = list(ax_x.grid), list(ax_y.grid)
    z = np.full((len(ys), len(xs)), np.nan)
    bad = np.zeros_like(z, dtype=bool)
    for i, y in enumerate(ys):
        for j, x in enumerate(xs):
            cell = sel & (cols[ax_x.name] == x) & (cols[ax_y.name] == y)
            v = cols[m][cell]
            v = v[np.isfinite(v)]
            if len(v):
                z[i, j] = np.median(v)
            bad[i, j] = bool(np.any(broken[cell]))
    finite = z[np.isfinite(z)]
    norm = None
    if len(finite) and finite.min() > 0 and finite.max() / finite.min() > 100:
        norm = LogNorm(finite.min(), finite.max())
    im = ax.imshow(z, origin="lower", aspect="auto", cmap="viridis", norm=norm)
    fig.colorbar(im, ax=ax, shrink=0.85)
    for i, j in zip(*np.nonzero(bad)):
        ax.text(j, i, "x", ha="center", va="center", color="red", fontsize=12, fontweight="bold")
    for i, j in zip(*np.nonzero(np.isfinite(z))):
        ax.text(j, i + 0.28, f"{z[i, j]:.3g}", ha="center", va="center", color="white", fontsize=6)
    ax.set_xticks(range(len(xs)), [f"{x:g}" for x in xs], fontsize=7)
    ax.set_yticks(range(len(ys)), [f"{y:g}" for y in ys], fontsize=7)
    ax.set_xlabel(ax_x.name, fontsize=8)
    ax.set_ylabel(ax_y.name, fontsize=8)


def _spans_decades(x: np.ndarray) -> bool:
    x = x[np.isfinite(x)]
    return bool(len(x) and x.min() > 0 and x.max() / x.min() >= 50)


def _safe(name: str) -> str:
    return "".join(ch if ch.isalnum() or ch in "_-" else "_" for ch in name)
