"""The root locus of a sweep as a PNG."""

from __future__ import annotations

import numpy as np

from .sweep import Sweep


def plot_root_locus(s: Sweep, path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, zoom) = plt.subplots(1, 2, figsize=(12, 5.5))
    for axis in (ax, zoom):
        for value, e in zip(s.values, s.eigenvalues):
            sc = axis.scatter(
                e.real, e.imag, c=np.full(e.shape, value), cmap="viridis", vmin=s.values[0], vmax=s.values[-1], s=9
            )
        axis.axvline(0.0, color="k", lw=0.8)
        axis.set_xlabel("Re λ [1/s]")
        axis.set_ylabel("Im λ [rad/s]")
        axis.grid(alpha=0.3)
    ax.set_title("all")
    zoom.set_xlim(-15, 5)
    zoom.set_ylim(-5, 40)
    zoom.set_title("near the imaginary axis")
    title = f"closed-loop eigenvalues at hover over {s.parameter}"
    if s.crossing is not None:
        title += f": a complex pair crosses at {s.parameter} = {s.crossing:.4f}"
    fig.suptitle(title)
    fig.colorbar(sc, ax=[ax, zoom], label=s.parameter)
    fig.savefig(path, dpi=110)
    plt.close(fig)
