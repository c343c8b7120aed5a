"""report.html of one or more closed-loop runs: the 3D trajectory with the
reference, the paper's Figures 3-7 on one shared time axis, the summary
table, the parameters that differ from the FMUs' defaults, and the FMUs."""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..connections import Side, contract
from ..files import sha256_of
from ..parameters import convert_value
from ..setup import Setup
from ..summary import AXES, columns, e_R_norm, vector
from .page import TRACE_POINTS, envelope, esc, figure_div, page, stride, table, write
from .table import summary_rows

COLORS = {"x": "#1f77b4", "y": "#ff7f0e", "z": "#2ca02c"}
#: one line style per run, in order
DASHES = ("solid", "dash", "dot", "dashdot")
RUN_COLORS = ("#d62728", "#9467bd", "#8c564b", "#17becf")
#: the reference switch and the mass drop of the paper's scenario
EVENTS = (10.0, 30.0)


@dataclass(frozen=True)
class FmuUsed:
    role: str
    #: where the user named it (a path, or "X.ssp: controller")
    source: str
    file: str
    model_name: str
    fmi_version: str
    #: FMI 2.0 guid / FMI 3.0 instantiationToken
    token: str
    sha256: str

    @classmethod
    def of(cls, side: Side, source: str) -> FmuUsed:
        path = side.path or ""
        return cls(
            side.role, source, os.path.basename(path), str(side.md.modelName), side.fmi_version.value,
            str(side.md.guid), sha256_of(path) if os.path.isfile(path) else "",
        )


@dataclass(frozen=True)
class ChangedParameter:
    name: str
    default: Any
    value: Any


@dataclass
class FlownRun:
    """One run as its report shows it."""

    label: str
    names: list[str]
    data: np.ndarray
    summary: dict[str, Any]
    fmus: list[FmuUsed]
    changed: list[ChangedParameter]
    #: the FMUs' sides and the run's parameters
    setup: Setup

    @property
    def position(self) -> tuple[str, ...]:
        """The measured position's columns, as the FMUs' buses name them."""
        return contract(self.setup.controller, self.setup.plant).measured.position

    @classmethod
    def of(
        cls, label: str, setup: Setup, names: Sequence[str], data: np.ndarray, summary: dict[str, Any],
        sources: dict[str, str],
    ) -> FlownRun:
        fmus = [FmuUsed.of(side, sources[side.role]) for side in (setup.controller, setup.plant)]
        return cls(label, list(names), data, summary, fmus, changed_parameters(setup), setup)


def changed_parameters(setup: Setup) -> list[ChangedParameter]:
    """The run's assignments whose value is not the variable's start value."""
    out = []
    for a in setup.assignments:
        default = None if a.var.start is None else convert_value(a.var, a.var.start)
        if default != a.value:
            out.append(ChangedParameter(f"{a.role}.{a.var.name}", default, a.value))
    return out


def _events(fig: Any, t0: float, t1: float) -> None:
    for te in EVENTS:
        if t0 < te < t1:
            fig.add_vline(x=te, line={"color": "#bbb", "width": 1, "dash": "dot"}, row="all", col=1)


def trajectory_figure(runs: Sequence[FlownRun]) -> Any:
    """Figure 2: p of each run and the reference p_c (of the first run), rotatable."""
    import plotly.graph_objects as go

    fig = go.Figure()
    for k, r in enumerate(runs):
        p, pc = columns(r.names, r.data, r.position), vector(r.names, r.data, "p_c_")
        if k == 0 and pc is not None:
            s = stride(len(pc))
            fig.add_trace(go.Scatter3d(
                x=pc[s, 0], y=pc[s, 1], z=pc[s, 2], mode="lines", name="reference p_c",
                line={"color": "black", "width": 3, "dash": "dash"},
            ))
        if p is not None:
            s = stride(len(p))
            fig.add_trace(go.Scatter3d(
                x=p[s, 0], y=p[s, 1], z=p[s, 2], mode="lines", name=f"{r.label}: p",
                line={"color": RUN_COLORS[k % len(RUN_COLORS)], "width": 4},
            ))
    fig.update_layout(
        title="Figure 2: 3D trajectory tracking (drag to rotate, scroll to zoom)", height=620,
        scene={"xaxis_title": "x [m]", "yaxis_title": "y [m]", "zaxis_title": "z [m]", "aspectmode": "data"},
        margin={"l": 0, "r": 0, "t": 50, "b": 0}, legend={"x": 0, "y": 1},
    )
    return fig


#: the rows of the time figure: (title, y label, the signal's name prefix or norm)
TIME_ROWS = (
    ("Figure 3: position tracking error p_e", "p_e [m]", "p_e_"),
    ("Figure 4: attitude tracking error e_R", "e_R [1]", "e_R_"),
    ("Figure 5: ‖e_R‖ (bound 1)", "‖e_R‖ [1]", "norm"),
    ("Figure 6: adaptive estimate σ̂ (bounds ±κ_f)", "σ̂ [m/s²]", "sigma_hat_"),
    ("Figure 7: adaptive estimate ς̂", "ς̂ [N m]", "zeta_hat_"),
)


def time_figure(runs: Sequence[FlownRun]) -> Any:
    """Figures 3-7 as subplots of one figure over a shared time axis: zoom or
    pan one, and every other follows."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    fig = make_subplots(
        rows=len(TIME_ROWS), cols=1, shared_xaxes=True, vertical_spacing=0.035,
        subplot_titles=[title for title, _, _ in TIME_ROWS],
    )
    for k, r in enumerate(runs):
        t = r.data[:, 0]
        dash = DASHES[k % len(DASHES)]
        for row, (_, _, what) in enumerate(TIME_ROWS, start=1):
            if what == "norm":
                n = e_R_norm(r.names, r.data)
                series = [] if n is None else [("‖e_R‖", n, RUN_COLORS[k % len(RUN_COLORS)])]
            else:
                v = vector(r.names, r.data, what)
                if v is None and what == "p_e_":
                    p, pc = columns(r.names, r.data, r.position), vector(r.names, r.data, "p_c_")
                    v = p - pc if p is not None and pc is not None else None
                series = [] if v is None else [(f"{what}{a}", v[:, i], COLORS[a]) for i, a in enumerate(AXES)]
            for name, y, color in series:
                tx, ty = envelope(t, y)
                fig.add_trace(
                    go.Scatter(
                        x=tx.astype(np.float32), y=ty.astype(np.float32), mode="lines", name=f"{r.label}: {name}",
                        legend="legend" if row == 1 else f"legend{row}",
                        line={"color": color, "width": 1.3, "dash": dash},
                    ),
                    row=row, col=1,
                )
        kappa = r.summary.get("kappa_f") or {}
        for level in sorted({float(v) for v in kappa.values() if v is not None}):
            for sign in (1, -1):
                fig.add_hline(y=sign * level, line={"color": "#d62728", "width": 1, "dash": dash}, row=4, col=1)
    fig.add_hline(y=1.0, line={"color": "#d62728", "width": 1, "dash": "dash"}, row=3, col=1)
    if runs:
        t = runs[0].data[:, 0]
        _events(fig, float(t[0]), float(t[-1]))
    for row, (_, ylabel, _) in enumerate(TIME_ROWS, start=1):
        fig.update_yaxes(title_text=ylabel, row=row, col=1)
    fig.update_xaxes(title_text="t [s]", row=len(TIME_ROWS), col=1)
    # a legend beside each subplot, at its top
    legends = {}
    for row in range(1, len(TIME_ROWS) + 1):
        top = fig.layout["yaxis" if row == 1 else f"yaxis{row}"].domain[1]
        legends["legend" if row == 1 else f"legend{row}"] = {
            "y": top, "yanchor": "top", "x": 1.01, "font": {"size": 11}
        }
    fig.update_layout(height=1500, margin={"t": 40}, hovermode="x", **legends)
    return fig


def summary_table(runs: Sequence[FlownRun]) -> str:
    rows = summary_rows([r.summary for r in runs])
    return table(["figure"] + [r.label for r in runs], [[label, *cells] for label, cells in rows])


def _value(x: Any) -> str:
    return "n/a" if x is None else f"{x:g}" if isinstance(x, float) else str(x)


def details(runs: Sequence[FlownRun]) -> str:
    """The sections every run report ends with: changed parameters, the FMUs."""
    out = ["<h2 id='parameters'>Parameters that differ from the FMUs' defaults</h2>"]
    rows = [[r.label, c.name, _value(c.default), _value(c.value)] for r in runs for c in r.changed]
    out.append(table(["run", "parameter", "default (start)", "value"], rows) if rows else "<p>None: every "
               "parameter at its start value.</p>")
    out.append("<h2 id='fmus'>FMUs</h2>")
    out.append(table(
        ["run", "role", "FMU", "named as", "model", "FMI", "GUID / instantiationToken", "SHA-256"],
        [[r.label, f.role, f.file, f.source, f.model_name, f.fmi_version, (f"<code>{esc(f.token)}</code>", f.token),
          (f"<code>{esc(f.sha256)}</code>", f.sha256)] for r in runs for f in r.fmus],
    ))
    out.append("<h2 id='runs'>Runs</h2>")
    for r in runs:
        meta = r.summary.get("run") or {}
        items = "".join(
            f"<li>{esc(k)}: {esc(', '.join(map(str, v)) if isinstance(v, list) else v)}</li>"
            for k, v in meta.items() if k != "parameters"
        )
        out.append(f"<p><b>{esc(r.label)}</b>: {r.summary['t_start']:g}–{r.summary['t_end']:g} s, "
                   f"{r.summary['samples']} samples</p><ul>{items}</ul>")
    return "\n".join(out)


def report_body(runs: Sequence[FlownRun], title: str, lead: Sequence[str] = ()) -> str:
    """The page's body: heading and lead lines (text), figures, tables."""
    parts = [f"<h1>{esc(title)}</h1>"]
    parts += [f"<p class='lead'>{esc(line)}</p>" for line in lead]
    parts.append("<nav><a href='#trajectory'>3D trajectory</a><a href='#time-series'>Figures 3–7</a>"
                 "<a href='#summary'>summary</a><a href='#parameters'>parameters</a><a href='#fmus'>FMUs</a></nav>")
    parts.append(figure_div(trajectory_figure(runs), "trajectory"))
    parts.append("<p>Figures 3–7 share one time axis: drag to zoom into any of them (the 10 s turn, the 30 s "
                 "drop) and the others follow; double-click to zoom out; click a legend entry to hide a trace. "
                 f"Each trace keeps the minimum and the maximum of {TRACE_POINTS // 2} equal stretches of time "
                 "(every peak stays; the run's CSV has every sample).</p>")
    parts.append(figure_div(time_figure(runs), "time-series"))
    parts.append("<h2 id='summary'>Summary</h2>")
    parts.append(summary_table(runs))
    parts.append(details(runs))
    return "\n".join(parts)


def write_report(path: str, runs: Sequence[FlownRun], title: str, lead: Sequence[str] = ()) -> str:
    """Write report.html of `runs` to `path`; returns the path."""
    return write(path, page(title, report_body(runs, title, lead)))


def report_run(
    out_dir: str, label: str | None, setup: Setup, names: Sequence[str], data: np.ndarray, summary: dict[str, Any]
) -> tuple[FlownRun, str]:
    """heli-cosim's report of one run: OUT/report.html; the run (for a
    comparison) and the path. `label`: the parameter set, else the directory's name."""
    label = label or os.path.basename(os.path.abspath(out_dir))
    meta = summary.get("run") or {}
    sources = {side.role: str(meta.get(side.role, side.path)) for side in (setup.controller, setup.plant)}
    run = FlownRun.of(label, setup, names, data, summary, sources)
    lead = [
        f"{meta.get('interface', 'closed loop')} {summary['t_start']:g}–{summary['t_end']:g} s: "
        f"{setup.controller.md.modelName} flying {setup.plant.md.modelName}, parameters: {label}."
    ]
    path = write_report(os.path.join(out_dir, "report.html"), [run], f"heli-cosim: {label}", lead)
    return run, path
