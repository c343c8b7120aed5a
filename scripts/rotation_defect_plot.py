#!/usr/bin/env python3
"""Plot max |R^T R - I| of the plants' R outputs in Model Exchange under
fmpy's CVode (start inputs, open loop, 10 s) at relative tolerances 1e-4 and
1e-6: the quaternion states of dist/*.fmu, and optionally an older build
whose nine R entries were the states (--before DIR with its .fmu files).

Usage: .venv/bin/python scripts/rotation_defect_plot.py [--before DIR] [--out docs/me_rotation_defect.png]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from fmpy import simulate_fmu  # noqa: E402

from heli_cosim.summary import rotation_defect  # noqa: E402

R_NAMES = [f"R_{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)]
PLANTS = ("HeliPlant", "HeliPlantHiFi")


def defect_history(fmu: Path, rtol: float) -> tuple[np.ndarray, np.ndarray]:
    res = simulate_fmu(
        str(fmu), fmi_type="ModelExchange", solver="CVode", relative_tolerance=rtol, stop_time=10.0,
        output_interval=0.01, output=R_NAMES,
    )
    names = list(res.dtype.names)
    defect = rotation_defect(names, np.column_stack([res[n] for n in names]), R_NAMES)
    assert defect is not None
    return res["time"], defect


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--dist", default="dist", help="folder of the FMUs (default: %(default)s)")
    p.add_argument("--before", help="folder of an older build's FMUs, drawn dashed")
    p.add_argument("--out", default="docs/me_rotation_defect.png")
    args = p.parse_args(argv)
    builds = [("quaternion states", Path(args.dist), "-")]
    if args.before:
        builds.append(("R states (before)", Path(args.before), "--"))
    for _, folder, _ in builds:
        for name in PLANTS:
            if not (folder / f"{name}.fmu").is_file():
                print(f"rotation_defect_plot: {folder / (name + '.fmu')} not found", file=sys.stderr)
                return 2
    fig, axes = plt.subplots(1, len(PLANTS), figsize=(11, 4), sharey=True)
    for ax, name in zip(axes, PLANTS):
        for label, folder, style in builds:
            for rtol in (1e-4, 1e-6):
                t, d = defect_history(folder / f"{name}.fmu", rtol)
                ax.semilogy(t, np.maximum(d, 1e-17), style, label=f"{label}, rtol {rtol:g}")
                print(f"{name} {label} rtol {rtol:g}: max defect {d.max():.2e}")
        ax.axhline(1e-6, color="k", lw=0.8, ls=":")
        ax.set_title(f"{name}.fmu, CVode, start inputs")
        ax.set_xlabel("t [s]")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("max |R^T R - I|")
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
