"""heli-compare's comparison of runs flown from the parameter sets of one SSP:
OUT/comparison.png (position and attitude errors of each), OUT/summary.md (the
README's table, and which set is which and why) and OUT/report.html (both runs
on one page)."""

from __future__ import annotations

import os
from collections.abc import Sequence

from .parameters import value_with_overrides
from .report.run import FlownRun, write_report
from .report.table import markdown_table


def parameter_sets(ssp: str) -> list[str]:
    """The names of the SSP's parameter sets, in its order."""
    from .ssp import load_ssp

    with load_ssp(ssp) as system:
        return list(system.sets)


def _value(run: FlownRun, role: str, name: str) -> float | None:
    side = run.setup.controller if role == "controller" else run.setup.plant
    v = value_with_overrides(side, name, run.setup.assignments)
    return None if v is None else float(v)


def _max_p_e(run: FlownRun, a: float, b: float) -> float | None:
    for ph in (run.summary.get("p_e_norm") or {}).get("phases", []):
        if (ph["from"], ph["to"]) == (a, b):
            return ph["max"]
    return None


def verdicts(runs: Sequence[FlownRun]) -> list[str]:
    """Which set is the paper's (no gain away from the FMU's start values), and for
    each whether the position loop (14)-(15) can hold the mass drop: with the
    controller's nominal mass, holding altitude after losing the fraction f
    needs U_z lower by f g, and the law supplies at most alpha_p + kappa_f_z."""
    lines = []
    for r in runs:
        gains = [c for c in r.changed if c.name.startswith("controller.")]
        if not gains:
            lines.append(f"`{r.label}` is the paper's gain set (every controller gain at the FMU's start value, "
                         "Zou 2015).")
        else:
            lines.append(f"`{r.label}` changes " + ", ".join(f"{c.name.split('.', 1)[1]} = {c.value:g}"
                                                          for c in gains) + ".")
    for r in runs:
        f, t_drop = _value(r, "plant", "mass_drop_fraction"), _value(r, "plant", "mass_drop_time")
        g = _value(r, "controller", "g")
        alpha, kappa = _value(r, "controller", "alpha_p"), _value(r, "controller", "kappa_f_z")
        if f is None or g is None or alpha is None or kappa is None or f == 0:
            lines.append(f"`{r.label}`: no mass drop in this experiment.")
            continue
        need, supply = f * g, alpha + kappa
        seen = _max_p_e(r, 45.0, 60.0)
        evidence = "" if seen is None else f" (max ‖p_e‖ over 45–60 s: {seen:.3g} m)"
        drop = f"the {f:.0%} mass drop" + ("" if t_drop is None else f" at {t_drop:g} s")
        if supply >= need:
            lines.append(f"`{r.label}` holds {drop}: alpha_p + kappa_f_z = {alpha:g} + {kappa:g} = {supply:g} m/s² "
                         f"is at least the {f:g} g = {need:.2g} m/s² it needs{evidence}.")
        else:
            lines.append(f"`{r.label}` cannot hold {drop}: holding altitude with the controller's nominal mass needs "
                         f"U_z lower by {f:g} g = {need:.2g} m/s², and the law supplies at most alpha_p + kappa_f_z "
                         f"= {alpha:g} + {kappa:g} = {supply:g} m/s²{evidence}.")
    return lines


def write_comparison(runs: Sequence[FlownRun], out: str) -> list[str]:
    """OUT/comparison.png, OUT/summary.md and OUT/report.html of the runs."""
    os.makedirs(out, exist_ok=True)
    labels = [r.label for r in runs]
    lead = verdicts(runs)
    png = comparison_figure(runs, os.path.join(out, "comparison.png"))
    md = os.path.join(out, "summary.md")
    t0, t1 = runs[0].summary["t_start"], runs[0].summary["t_end"]
    with open(md, "w", encoding="utf-8") as fh:
        fh.write(f"# {' and '.join(labels)}: the same experiment, {t0:g}–{t1:g} s\n\n")
        fh.write("".join(f"- {line}\n" for line in lead) + "\n")
        fh.write(markdown_table(labels, [r.summary for r in runs], "figure"))
        fh.write("\nEach run's files: " + ", ".join(f"`{label}/`" for label in labels)
                 + "; both on one page: `report.html`.\n")
    title = f"heli-compare: {' and '.join(labels)}"
    html = write_report(os.path.join(out, "report.html"), runs, title, [line.replace("`", "") for line in lead])
    return [png, md, html]


def comparison_figure(runs: Sequence[FlownRun], path: str) -> str:
    """Position errors (top) and attitude errors (bottom), a column per run (the
    paper's Figures 3 and 4 side by side), on one time axis."""
    from .connections import contract
    from .plots import draw_attitude_error, draw_position_error, plt, units_of

    fig, axes = plt.subplots(2, len(runs), figsize=(6.2 * len(runs), 7), sharex=True, squeeze=False)
    for k, r in enumerate(runs):
        units = units_of(r.setup.controller, r.setup.plant)
        position = contract(r.setup.controller, r.setup.plant).measured.position
        draw_position_error(axes[0, k], r.names, r.data, units, position)
        draw_attitude_error(axes[1, k], r.names, r.data, units)
        axes[0, k].set_title(f"{r.label}: position tracking error")
        axes[1, k].set_title(f"{r.label}: attitude tracking error")
        axes[0, k].set_xlabel("")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
