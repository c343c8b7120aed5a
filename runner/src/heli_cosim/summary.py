"""Summary metrics of a closed-loop run, written as JSON and Markdown."""

from __future__ import annotations

import json
import math
import os
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from .connections import Buses, Side
from .parameters import Assignment, value_with_overrides

#: the paper's scenario phases: lift, turn + figure-eight, settled, settled through the
#: mass drop, after the mass drop, late
PHASES = [(0.0, 10.0), (10.0, 30.0), (15.0, 30.0), (15.0, 60.0), (30.0, 60.0), (45.0, 60.0)]
#: the actuators' range after the lift and the turn at 10 s (whose jump in the
#: reference velocity commands the extremes of every run)
SETTLED = (15.0, 60.0)
AXES = ("x", "y", "z")


def column(names: Sequence[str], data: np.ndarray, name: str) -> np.ndarray | None:
    try:
        return data[:, list(names).index(name)]
    except ValueError:
        return None


def vector(names: Sequence[str], data: np.ndarray, prefix: str) -> np.ndarray | None:
    cols = [column(names, data, prefix + a) for a in AXES]
    present = [c for c in cols if c is not None]
    if len(present) < len(cols):
        return None
    return np.column_stack(present)


def e_R_norm(names: Sequence[str], data: np.ndarray) -> np.ndarray | None:
    c = column(names, data, "e_R_norm")
    if c is not None:
        return c
    v = vector(names, data, "e_R_")
    return None if v is None else np.linalg.norm(v, axis=1)


def columns(names: Sequence[str], data: np.ndarray, wanted: Sequence[str]) -> np.ndarray | None:
    """The columns `wanted`, side by side; None unless each is there."""
    cols = [column(names, data, n) for n in wanted]
    if any(c is None for c in cols):
        return None
    return np.column_stack([c for c in cols if c is not None])


def p_e_norm(names: Sequence[str], data: np.ndarray, position: Sequence[str]) -> np.ndarray | None:
    """‖p_e‖ per row: the controller's p_e, else the measured `position` less its p_c."""
    v = vector(names, data, "p_e_")
    if v is None:
        p, pc = columns(names, data, position), vector(names, data, "p_c_")
        if p is None or pc is None:
            return None
        v = p - pc
    return np.linalg.norm(v, axis=1)


def rotation_defect(names: Sequence[str], data: np.ndarray, rotation: Sequence[str]) -> np.ndarray | None:
    """max |RᵀR - I| per row of the nine columns `rotation` (R row by row)."""
    cols = [column(names, data, n) for n in rotation]
    if any(c is None for c in cols):
        return None
    r = np.stack([c for c in cols if c is not None], axis=1).reshape(-1, 3, 3)
    gram = np.einsum("kji,kjl->kil", r, r)
    return np.abs(gram - np.eye(3)).max(axis=(1, 2))


def _f(x: Any) -> float | None:
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


def _peak(t: np.ndarray, y: np.ndarray | None, mask: np.ndarray | None = None) -> dict[str, float | None] | None:
    if y is None:
        return None
    if mask is not None:
        t, y = t[mask], y[mask]
    if len(y) == 0:
        return None
    if np.all(np.isnan(y)):
        return {"value": None, "t": None}
    i = int(np.nanargmax(y))
    return {"value": _f(y[i]), "t": _f(t[i])}


def summarize(
    names: Sequence[str],
    data: np.ndarray,
    buses: Buses,
    wall_time: float | None = None,
    kappa_f: dict[str, float] | None = None,
    meta: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Metrics of a run of a plant with `buses` (its actuators and measured
    state by name); every entry is JSON-serialisable (None where not available)."""
    names = list(names)
    t = data[:, 0]
    t0, t1 = float(t[0]), float(t[-1])
    eps = 1e-9 * max(1.0, abs(t1))
    s: dict[str, Any] = {}
    if meta:
        s["run"] = dict(meta)
    s["t_start"], s["t_end"], s["samples"] = t0, t1, int(len(t))
    s["finite"] = bool(np.all(np.isfinite(data)))

    eR = e_R_norm(names, data)
    if eR is not None:
        whole = _peak(t, eR)
        after = _peak(t, eR, t >= t0 + 1.0 - eps)
        s["e_R_norm"] = {
            "peak": whole,
            "peak_after_1s": after,
            "below_1": bool(np.all(eR < 1.0)),
        }

    pe = p_e_norm(names, data, buses.measured.position)
    if pe is not None:
        phases = []
        spans = [("whole run", t0, t1)] + [
            (f"{a:g}-{b:g} s", a, b) for a, b in PHASES if a >= t0 - eps and b <= t1 + eps
        ]
        for label, a, b in spans:
            m = (t >= a - eps) & (t <= b + eps)
            seg = pe[m]
            if len(seg) == 0:
                continue
            phases.append(
                {
                    "phase": label,
                    "from": a,
                    "to": b,
                    "rms": _f(np.sqrt(np.mean(seg**2))),
                    "max": _f(np.max(seg)),
                }
            )
        s["p_e_norm"] = {"phases": phases, "final": _f(pe[-1])}
        pez = column(names, data, "p_e_z")
        if pez is not None:
            s["p_e_z_final"] = _f(pez[-1])

    for key, prefix in (("sigma_hat_max_abs", "sigma_hat_"), ("zeta_hat_max_abs", "zeta_hat_")):
        v = vector(names, data, prefix)
        if v is not None:
            s[key] = {a: _f(np.max(np.abs(v[:, i]))) for i, a in enumerate(AXES)}
    if kappa_f and "sigma_hat_max_abs" in s:
        s["kappa_f"] = {a: _f(kappa_f[a]) for a in AXES if a in kappa_f}
        s["sigma_hat_within_kappa"] = bool(
            all(
                s["sigma_hat_max_abs"][a] is not None
                and s["sigma_hat_max_abs"][a] <= kappa_f[a] * (1 + 1e-9) + 1e-12
                for a in AXES
                if a in kappa_f
            )
        )

    act: dict[str, dict[str, Any]] = {}
    a, b = SETTLED
    settled = (t >= a - eps) & (t <= b + eps) if a >= t0 - eps and b <= t1 + eps else None
    for name in buses.actuators:
        c = column(names, data, name)
        if c is not None:
            act[name] = {"min": _f(np.min(c)), "max": _f(np.max(c)), "unit": buses.units[name]}
            if settled is not None:
                w = c[settled]
                act[name]["settled"] = {"from": a, "to": b, "min": _f(np.min(w)), "max": _f(np.max(w))}
    if act:
        s["actuators"] = act
    s["wall_time_s"] = _f(wall_time)
    return s


def kappa_f(controller: Side, assignments: Iterable[Assignment]) -> dict[str, float] | None:
    """The projection bounds κ_f of a run (start values, overridden by the run's
    assignments), for `summarize`; None when the controller has none."""
    assignments = list(assignments)
    values = {a: value_with_overrides(controller, f"kappa_f_{a}", assignments) for a in AXES}
    return {a: k for a, k in values.items() if k is not None} or None


def _phase_key(a: float, b: float) -> str:
    return f"{a:g}_{b:g}".replace(".", "p")


#: The metrics that are yes or no; every other is a float.
BOOL_METRICS = frozenset({"finite", "e_R_below_1", "sigma_hat_within_kappa"})


def metric_kind(name: str) -> str:
    """"bool" or "float": the type of the metric `name`."""
    return "bool" if name in BOOL_METRICS else "float"


def metrics(actuators: Sequence[str]) -> dict[str, str]:
    """The summary as one flat row (a campaign's metric columns) of a plant
    with `actuators`: name -> type ("float" or "bool"), in a fixed order.
    `flat_metrics` fills them."""
    names = [
        "finite",
        "e_R_peak",
        "e_R_peak_t",
        "e_R_peak_after_1s",
        "e_R_peak_after_1s_t",
        "e_R_below_1",
        "p_e_rms_whole",
        "p_e_max_whole",
        *(f"p_e_{k}_{_phase_key(a, b)}" for a, b in PHASES for k in ("rms", "max")),
        "p_e_final",
        "p_e_z_final",
        *(f"sigma_hat_max_abs_{a}" for a in AXES),
        "sigma_hat_within_kappa",
        *(f"zeta_hat_max_abs_{a}" for a in AXES),
        *(f"{n}_{k}" for n in actuators for k in ("min", "max")),
        *(f"{n}_{k}_{_phase_key(*SETTLED)}" for n in actuators for k in ("min", "max")),
    ]
    return {n: metric_kind(n) for n in names}


def flat_metrics(s: dict[str, Any]) -> dict[str, Any]:
    """The `metrics` of a summary (as `summarize` returns it, or read back from
    summary.json), of the actuators it has; None where the run has no such value."""
    out: dict[str, Any] = dict.fromkeys(metrics(list(s.get("actuators") or {})))
    out["finite"] = s.get("finite")
    e = s.get("e_R_norm")
    if e:
        out["e_R_peak"], out["e_R_peak_t"] = e["peak"]["value"], e["peak"]["t"]
        if e.get("peak_after_1s"):
            out["e_R_peak_after_1s"] = e["peak_after_1s"]["value"]
            out["e_R_peak_after_1s_t"] = e["peak_after_1s"]["t"]
        out["e_R_below_1"] = e["below_1"]
    pe = s.get("p_e_norm")
    if pe:
        for ph in pe["phases"]:
            key = "whole" if ph["phase"] == "whole run" else _phase_key(ph["from"], ph["to"])
            out[f"p_e_rms_{key}"], out[f"p_e_max_{key}"] = ph["rms"], ph["max"]
        out["p_e_final"] = pe["final"]
    out["p_e_z_final"] = s.get("p_e_z_final")
    for key in ("sigma_hat_max_abs", "zeta_hat_max_abs"):
        for a, v in (s.get(key) or {}).items():
            out[f"{key}_{a}"] = v
    out["sigma_hat_within_kappa"] = s.get("sigma_hat_within_kappa")
    for name, v in (s.get("actuators") or {}).items():
        out[f"{name}_min"], out[f"{name}_max"] = v["min"], v["max"]
        if "settled" in v:
            w = v["settled"]
            key = _phase_key(w["from"], w["to"])
            out[f"{name}_min_{key}"], out[f"{name}_max_{key}"] = w["min"], w["max"]
    return out


def _fmt(x: Any, digits: int = 4) -> str:
    if x is None:
        return "n/a"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, (int, float)):
        return f"{x:.{digits}g}"
    return str(x)


def _entries(entries: dict[str, Any], indent: str = "") -> list[str]:
    """A bullet per entry; a nested table (heli-pil's board figures) as
    bullets under its key, its numbers to 4 digits."""
    lines = []
    for k, v in entries.items():
        if isinstance(v, dict):
            lines.append(f"{indent}- {k}:")
            lines += _entries(v, indent + "  ")
            continue
        if isinstance(v, (list, tuple)):
            v = ", ".join(str(x) for x in v) if v else "(none)"
        elif indent and isinstance(v, float):
            v = _fmt(v)
        lines.append(f"{indent}- {k}: {v}")
    return lines


def to_markdown(s: dict[str, Any]) -> str:
    lines = ["# Closed-loop summary", ""]
    run = s.get("run")
    if run:
        lines += _entries(run)
        lines.append("")
    lines.append(
        f"Simulated {_fmt(s['t_start'])}–{_fmt(s['t_end'])} s, {s['samples']} samples, "
        f"wall time {_fmt(s.get('wall_time_s'))} s; all values finite: {_fmt(s['finite'])}."
    )
    lines.append("")
    if "e_R_norm" in s:
        e = s["e_R_norm"]
        lines += [
            "## Attitude error ‖e_R‖",
            "",
            f"- peak: {_fmt(e['peak']['value'])} at t = {_fmt(e['peak']['t'])} s",
        ]
        if e["peak_after_1s"]:
            lines.append(
                f"- peak after 1 s: {_fmt(e['peak_after_1s']['value'])} at t = {_fmt(e['peak_after_1s']['t'])} s"
            )
        lines += [f"- below 1 all the time: {_fmt(e['below_1'])}", ""]
    if "p_e_norm" in s:
        lines += ["## Position error ‖p_e‖ [m]", "", "| phase | RMS | max |", "| --- | --- | --- |"]
        for ph in s["p_e_norm"]["phases"]:
            lines.append(f"| {ph['phase']} | {_fmt(ph['rms'])} | {_fmt(ph['max'])} |")
        lines += ["", f"final ‖p_e‖ = {_fmt(s['p_e_norm']['final'])} m"]
        if "p_e_z_final" in s:
            lines[-1] += f", final p_e_z = {_fmt(s['p_e_z_final'])} m"
        lines.append("")
    for key, title in (("sigma_hat_max_abs", "max |σ̂_i|"), ("zeta_hat_max_abs", "max |ς̂_i|")):
        if key in s:
            v = s[key]
            line = f"- {title}: x {_fmt(v['x'])}, y {_fmt(v['y'])}, z {_fmt(v['z'])}"
            if key == "sigma_hat_max_abs" and "kappa_f" in s:
                k = s["kappa_f"]
                line += (
                    f" (κ_f = {', '.join(_fmt(k.get(a)) for a in AXES)}; within: "
                    f"{_fmt(s['sigma_hat_within_kappa'])})"
                )
            lines.append(line)
    if "actuators" in s:
        a, b = SETTLED
        lines += [
            "", "## Actuators", "", f"| input | min | max | min {a:g}–{b:g} s | max {a:g}–{b:g} s | unit |",
            "| --- | --- | --- | --- | --- | --- |",
        ]
        for name, v in s["actuators"].items():
            w = v.get("settled") or {}
            lines.append(
                f"| {name} | {_fmt(v['min'])} | {_fmt(v['max'])} | {_fmt(w.get('min'))} | {_fmt(w.get('max'))} "
                f"| {v['unit']} |"
            )
    return "\n".join(lines) + "\n"


def write_summary(s: dict[str, Any], out_dir: str) -> tuple[str, str]:
    os.makedirs(out_dir, exist_ok=True)
    pj = os.path.join(out_dir, "summary.json")
    pm = os.path.join(out_dir, "summary.md")
    with open(pj, "w") as f:
        json.dump(s, f, indent=2)
        f.write("\n")
    with open(pm, "w") as f:
        f.write(to_markdown(s))
    return pj, pm


def write_csv(names: Sequence[str], data: np.ndarray, path: str) -> None:
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    np.savetxt(path, data, delimiter=",", header=",".join(names), comments="", fmt="%.10g")
