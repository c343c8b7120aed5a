"""heli-compare: fly every parameter set of an SSP (the paper's gains and the
set that holds the mass drop) through heli-cosim, each into OUT/NAME/, then
compare them: OUT/comparison.png (position and attitude errors of each),
OUT/summary.md (the README's table, and which set is which and why) and
OUT/report.html (both runs on one page)."""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable, Sequence

from .errors import RunnerError
from .parameters import value_with_overrides
from .report.run import FlownRun, write_report
from .report.table import markdown_table

DEFAULT_SSP = "dist/HeliClosedLoop.ssp"


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="heli-compare", allow_abbrev=False,
        description="Fly each parameter set of an SSP through heli-cosim (into OUT/NAME/), then write "
        "OUT/comparison.png, OUT/summary.md and OUT/report.html. Every other argument goes to heli-cosim "
        "(--interface, --stop-time, --set, ...); with --controller/--plant it is heli-cosim itself (one run "
        "into OUT).",
    )
    p.add_argument("--ssp", default=DEFAULT_SSP, metavar="FILE.ssp", help="the system (default: %(default)s)")
    p.add_argument(
        "--parameter-set", metavar="NAME", action="append", default=[],
        help="fly only this set (repeatable; default: every set of the SSP, in its order)",
    )
    p.add_argument("--out", default="results", help="output directory (default: %(default)s/)")
    p.add_argument("--quiet", action="store_true", help="print errors only")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    from .cli import cosim as cli

    args, rest = build_parser().parse_known_args(argv)
    quiet = ["--quiet"] if args.quiet else []
    if any(a.split("=", 1)[0] in ("--controller", "--plant") for a in rest):
        # the FMUs named one by one: one run, as heli-cosim flies it
        return cli.main([*rest, *quiet, "--out", args.out])
    say: Callable[..., None] = (lambda *a, **k: None) if args.quiet else print
    try:
        sets = args.parameter_set or parameter_sets(args.ssp)
    except RunnerError as e:
        print(f"heli-compare: error: {e}", file=sys.stderr)
        return e.exit_code
    flown: list[FlownRun] = []
    for name in sets:
        say(f"== parameter set {name} -> {os.path.join(args.out, name)}/")
        argv_set = [*rest, *quiet, "--ssp", args.ssp, "--parameter-set", name, "--out", os.path.join(args.out, name)]
        rc = cli.main(argv_set, flown)
        if rc != 0:
            return rc
    if len(flown) < 2:
        return 0
    written = write_comparison(flown, args.out)
    say("")
    say(open(written[1], encoding="utf-8").read())
    say("wrote " + ", ".join(written))
    return 0


def parameter_sets(ssp: str) -> list[str]:
    from .ssp import load_ssp

    with load_ssp(ssp) as system:
        if not system.sets:
            raise RunnerError(f"--ssp {ssp}: no parameter set to compare (fly it with heli-cosim --ssp)")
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
    from .plots import draw_attitude_error, draw_position_error, plt, units_of

    fig, axes = plt.subplots(2, len(runs), figsize=(6.2 * len(runs), 7), sharex=True, squeeze=False)
    for k, r in enumerate(runs):
        units = units_of(r.setup.controller, r.setup.plant)
        draw_position_error(axes[0, k], r.names, r.data, units)
        draw_attitude_error(axes[1, k], r.names, r.data, units)
        axes[0, k].set_title(f"{r.label}: position tracking error")
        axes[1, k].set_title(f"{r.label}: attitude tracking error")
        axes[0, k].set_xlabel("")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
