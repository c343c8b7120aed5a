"""A campaign file (TOML): what to fly and what to keep, read and checked whole
before any run. Every error names the file, the line and the key.

    [campaign]    name, description
    [fmus]        controller, plant (paths relative to the campaign file)
    [experiment]  interface, start_time, stop_time, step, output_interval;
                  co-simulation: input_derivatives, plant_input_derivatives;
                  model exchange: method, rtol, atol, max_step
    [parameters]  NAME = value (fixed) | [v1, v2, ...] (a grid axis) |
                  { distribution = "uniform" | "log-uniform", low, high } |
                  { distribution = "normal", mean, std }   (drawn per sample)
    [sampling]    samples (draws of the random parameters), seed
    [metrics]     keep = [names of heli_cosim.summary.metrics(the pair's actuators)]
    [limits]      METRIC = limit: a finished run whose metric reaches it is broken
    [traces]      interval, variables
    [figures]     maps = [metrics mapped over a two-parameter grid]

NAME is a ``--set`` name: ``controller.NAME``, ``plant.NAME``, or a bare name
set in every FMU that declares it. What the file expands to: `spec.Campaign`.
"""

from __future__ import annotations

import math
import os
import sys
from collections.abc import Callable, Iterator
from typing import Any

from ..connections import Side, contract, load_side
from ..errors import RunnerError
from ..fmi import FLOAT_TYPES, INTEGER_TYPES, Interface, Variable
from ..modelexchange import METHODS
from ..parameters import Assignment, convert_value
from ..setup import prepare
from ..summary import metrics as metrics_of
from .spec import Axis, Campaign, CampaignError, Draw, Experiment, Traces, spec_value
from .toml_lines import Where

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib


DISTRIBUTIONS = {"uniform": ("low", "high"), "log-uniform": ("low", "high"), "normal": ("mean", "std")}

#: table -> its keys (None: any key, checked by the table's own rules)
TABLES: dict[str, set[str] | None] = {
    "campaign": {"name", "description"},
    "fmus": {"controller", "plant"},
    "experiment": {
        "interface", "start_time", "stop_time", "step", "output_interval", "input_derivatives",
        "plant_input_derivatives",
        "method", "rtol", "atol", "max_step",
    },
    "parameters": None,
    "sampling": {"samples", "seed"},
    "metrics": {"keep"},
    "limits": None,
    "traces": {"interval", "variables"},
    "figures": {"maps"},
}
ME_ONLY = ("method", "rtol", "atol", "max_step")


def load(path: str) -> Campaign:
    """Read and check a campaign file; a CampaignError names what is wrong."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError as e:
        raise CampaignError(f"{path}: cannot read the campaign file: {e.strerror}") from None
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise CampaignError(f"{path}: not valid TOML: {e}") from None
    return _check(path, text, doc, Where(path, text))


def _number(where: Where, table: str, key: str, v: Any, integer: bool = False) -> float:
    ok = isinstance(v, int) if integer else isinstance(v, (int, float))
    if isinstance(v, bool) or not ok or (isinstance(v, float) and not math.isfinite(v)):
        raise where.error(table, key, f"expected {'an integer' if integer else 'a finite number'}, got {v!r}")
    return v


def _string(where: Where, table: str, key: str, v: Any) -> str:
    if not isinstance(v, str) or not v:
        raise where.error(table, key, f"expected a non-empty string, got {v!r}")
    return v


def _names(where: Where, table: str, key: str, v: Any, allowed: dict[str, Any] | list[str], what: str) -> list[str]:
    if not isinstance(v, list) or not v or not all(isinstance(x, str) for x in v):
        raise where.error(table, key, f"expected a non-empty list of {what} names, got {v!r}")
    unknown = [x for x in v if x not in allowed]
    if unknown:
        raise where.error(
            table, key, f"unknown {what} {', '.join(repr(x) for x in unknown)} (one of: {', '.join(allowed)})"
        )
    return list(dict.fromkeys(v))


def _flatten_parameters(table: dict[str, Any], prefix: str = "") -> Iterator[tuple[str, Any]]:
    """`controller.gamma_f = ...` written bare is a nested table in TOML: flatten
    it back to the --set name; a table with `distribution` is a draw."""
    for k, v in table.items():
        name = prefix + k
        if isinstance(v, dict) and "distribution" not in v and not (set(v) & {"low", "high", "mean", "std"}):
            yield from _flatten_parameters(v, name + ".")
        else:
            yield name, v


def _check(path: str, text: str, doc: dict[str, Any], where: Where) -> Campaign:
    for k, v in doc.items():
        if k not in TABLES:
            raise where.error(k, None, f"unknown table (known: {', '.join(TABLES)})")
        if not isinstance(v, dict):
            raise where.error(k, None, "expected a table [" + k + "]")
        keys = TABLES[k]
        if keys is not None:
            for key in v:
                if key not in keys:
                    raise where.error(k, key, f"unknown key (known: {', '.join(sorted(keys))})")

    base = os.path.dirname(os.path.abspath(path))
    meta = doc.get("campaign", {})
    name = _string(where, "campaign", "name", meta["name"]) if "name" in meta else os.path.splitext(
        os.path.basename(path)
    )[0]
    description = str(meta.get("description", ""))

    fmus = doc.get("fmus", {})
    paths = {}
    for role in ("controller", "plant"):
        if role not in fmus:
            raise where.error("fmus", None, f"'{role}' is missing: the path of the {role} FMU")
        p = _string(where, "fmus", role, fmus[role])
        p = p if os.path.isabs(p) else os.path.normpath(os.path.join(base, p))
        if not os.path.isfile(p):
            raise where.error("fmus", role, f"no such file: {p}")
        paths[role] = p
    try:
        controller = load_side(paths["controller"], "controller")
        plant = load_side(paths["plant"], "plant")
    except RunnerError as e:
        raise where.error("fmus", None, str(e)) from None

    experiment = _check_experiment(where, doc.get("experiment", {}), controller, plant)
    axes = _check_parameters(where, doc.get("parameters", {}), controller, plant)

    sampling = doc.get("sampling", {})
    random_axes = [a for a in axes if a.draw is not None]
    if "samples" in sampling:
        samples = int(_number(where, "sampling", "samples", sampling["samples"], integer=True))
        if samples < 1:
            raise where.error("sampling", "samples", f"must be an integer >= 1, got {samples}")
        if samples > 1 and not random_axes:
            raise where.error(
                "sampling", "samples", f"{samples} samples but no parameter is drawn at random: the runs would repeat"
            )
    else:
        if random_axes:
            raise where.error(
                "parameters", random_axes[0].name,
                "drawn at random, but 'samples' is missing in [sampling]: how many draws to fly",
            )
        samples = 1
    seed = int(_number(where, "sampling", "seed", sampling.get("seed", 0), integer=True))
    if seed < 0:
        raise where.error("sampling", "seed", f"must be >= 0, got {seed}")

    known = metrics_of(contract(controller, plant).actuators)
    metrics_t = doc.get("metrics", {})
    metrics = _names(where, "metrics", "keep", metrics_t["keep"], known, "metric") if "keep" in metrics_t else list(
        known
    )

    limits: dict[str, float] = {}
    for key, v in doc.get("limits", {}).items():
        if known.get(key) != "float":
            numeric = ", ".join(k for k, t in known.items() if t == "float")
            raise where.error("limits", key, f"not a numeric metric (one of: {numeric})")
        limits[key] = float(_number(where, "limits", key, v))

    traces = None
    if "traces" in doc:
        t = doc["traces"]
        if "interval" not in t:
            raise where.error("traces", None, "'interval' is missing: the trace sampling interval [s]")
        interval = float(_number(where, "traces", "interval", t["interval"]))
        ratio = interval / experiment.output_interval
        if interval <= 0 or abs(ratio - round(ratio)) > 1e-9 * max(1.0, ratio) or round(ratio) < 1:
            raise where.error(
                "traces", "interval",
                f"{interval:g} s is not a positive multiple of the output interval {experiment.output_interval:g} s",
            )
        columns = prepare(controller, plant, None).names
        variables = (
            _names(where, "traces", "variables", t["variables"], columns[1:], "output")
            if "variables" in t
            else columns[1:]
        )
        traces = Traces(interval, variables)

    figures = doc.get("figures", {})
    maps = _names(where, "figures", "maps", figures["maps"], metrics, "kept metric") if "maps" in figures else [
        m for m in metrics if known[m] == "float"
    ]

    campaign = Campaign(
        path=os.path.abspath(path), text=text, name=name, description=description,
        controller=paths["controller"], plant=paths["plant"], experiment=experiment, axes=axes,
        samples=samples, seed=seed, metrics=metrics, limits=limits, traces=traces, maps=maps,
        sides=(controller, plant),
    )
    if campaign.n_runs < 1:
        raise where.error("parameters", None, "the campaign has no run")
    return campaign


def _check_experiment(where: Where, e: dict[str, Any], controller: Side, plant: Side) -> Experiment:
    from ..cosim import TimeGrid, experiment_times, input_derivative_order, plant_input_derivative_order

    iface_name = e.get("interface", Interface.CO_SIMULATION.value)
    try:
        interface = Interface(iface_name)
    except ValueError:
        raise where.error(
            "experiment", "interface", f"{iface_name!r} is not one of {', '.join(repr(i.value) for i in Interface)}"
        ) from None
    nums = {}
    for key in ("start_time", "stop_time", "step", "output_interval", "rtol", "atol", "max_step"):
        if key in e:
            nums[key] = float(_number(where, "experiment", key, e[key]))
    if interface is Interface.CO_SIMULATION:
        for key in ME_ONLY:
            if key in e:
                raise where.error("experiment", key, "applies to interface = 'model-exchange' only")
    else:
        for key in ("step", "input_derivatives", "plant_input_derivatives"):
            if key in e:
                raise where.error(
                    "experiment", key, "applies to interface = 'co-simulation' only (ME: rtol, atol, max_step)"
                )
    method = e.get("method", "RK45")
    if method not in METHODS:
        raise where.error("experiment", "method", f"{method!r} is not one of {', '.join(METHODS)}")
    setup = prepare(controller, plant, None)
    start, stop, step = experiment_times(setup, nums.get("start_time"), nums.get("stop_time"), nums.get("step"))
    output_interval = nums.get("output_interval", 0.01)
    for key in ("output_interval", "rtol", "atol", "max_step"):
        if key in nums and not nums[key] > 0:
            raise where.error("experiment", key, f"must be > 0, got {nums[key]:g}")
    if not stop > start:
        raise where.error("experiment", "stop_time", f"{stop:g} s is not after the start time {start:g} s")
    orders = {"input_derivatives": 0, "plant_input_derivatives": 0}
    if interface is Interface.CO_SIMULATION:
        try:
            TimeGrid.make(start, stop, step, output_interval)
        except RunnerError as err:
            raise where.error("experiment", "step" if "step" in str(err) else "output_interval", str(err)) from None
        requested: dict[str, int | None] = {key: None for key in orders}
        for key in orders:
            if key in e:
                requested[key] = int(_number(where, "experiment", key, e[key], integer=True))
        try:
            orders["input_derivatives"] = input_derivative_order(setup, requested["input_derivatives"], "order")
        except RunnerError as err:
            raise where.error("experiment", "input_derivatives", str(err)) from None
        try:
            orders["plant_input_derivatives"] = plant_input_derivative_order(
                setup, requested["plant_input_derivatives"], "order", orders["input_derivatives"]
            )
        except RunnerError as err:
            raise where.error("experiment", "plant_input_derivatives", str(err)) from None
    return Experiment(
        interface, start, stop, step, output_interval, method,
        nums.get("rtol", 1e-8), nums.get("atol", 1e-8), nums.get("max_step", math.inf),
        orders["input_derivatives"], orders["plant_input_derivatives"],
    )


def _check_parameters(where: Where, table: dict[str, Any], controller: Side, plant: Side) -> list[Axis]:
    axes: list[Axis] = []
    for name, v in _flatten_parameters(table):

        def err(problem: str, name: str = name) -> CampaignError:
            return where.error("parameters", name, problem)

        # the variable, as --set resolves it ("0" converts to every type)
        try:
            assignments: list[Assignment] = prepare(controller, plant, [f"{name}=0"]).assignments
        except RunnerError as e:
            raise err(str(e)) from None
        var = assignments[0].var
        vtype = kind(var)
        if vtype is None:
            raise err(f"a {var.type} variable cannot be a campaign parameter (Real, Integer, Boolean or String)")
        if isinstance(v, list):
            if not v:
                raise err("an empty grid: give at least one value")
            grid = tuple(_convert(err, var, vtype, x) for x in v)
            if len(set(grid)) != len(grid):
                raise err(f"the grid repeats a value: {list(v)}")
            axes.append(Axis(name, vtype, grid=grid))
        elif isinstance(v, dict):
            axes.append(Axis(name, vtype, draw=_check_draw(err, v, vtype)))
        else:
            axes.append(Axis(name, vtype, fixed=_convert(err, var, vtype, v)))
    return axes


def kind(var: Variable) -> str | None:
    """A variable's campaign type, the same for both FMI versions (FMI 3.0's
    Float64 is FMI 2.0's Real, Int32 its Integer), so that the table of a
    campaign has the same columns whichever version its FMUs are."""
    if var.type in FLOAT_TYPES:
        return "Real"
    if var.type in INTEGER_TYPES:  # Enumeration too: set as an integer
        return "Integer"
    return var.type if var.type in ("Boolean", "String") else None


def _convert(err: Callable[[str], CampaignError], var: Variable, vtype: str, x: Any) -> Any:
    """A value written in the file, as the variable's type (the runner's conversion)."""
    if isinstance(x, (dict, list)):
        raise err(f"expected a {vtype} value, got {x!r}")
    if vtype == "Real" and (isinstance(x, bool) or not isinstance(x, (int, float))):
        raise err(f"expected a number for the Real variable, got {x!r}")
    try:
        value = convert_value(var, spec_value(x) if not isinstance(x, str) else x)
    except RunnerError as e:
        raise err(str(e)) from None
    if isinstance(value, float) and not math.isfinite(value):
        raise err(f"expected a finite number, got {x!r}")
    return value


def _check_draw(err: Callable[[str], CampaignError], v: dict[str, Any], vtype: str) -> Draw:
    dist = v.get("distribution")
    if dist not in DISTRIBUTIONS:
        raise err(f"distribution {dist!r} is not one of {', '.join(repr(d) for d in DISTRIBUTIONS)}")
    a_key, b_key = DISTRIBUTIONS[dist]
    extra = set(v) - {"distribution", a_key, b_key}
    if extra:
        raise err(f"a {dist} distribution takes {a_key} and {b_key}, not {', '.join(sorted(extra))}")
    for k in (a_key, b_key):
        if k not in v:
            raise err(f"a {dist} distribution needs {a_key} and {b_key}: '{k}' is missing")
        x = v[k]
        if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
            raise err(f"{k} = {x!r} is not a finite number")
    a, b = float(v[a_key]), float(v[b_key])
    if vtype not in ("Real", "Integer"):
        raise err(f"a {vtype} variable cannot be drawn at random")
    integer = vtype == "Integer"
    if integer and (dist != "uniform" or a != int(a) or b != int(b)):
        raise err("an Integer variable is drawn only from a uniform distribution with integer low and high")
    if dist == "normal":
        if not b > 0:
            raise err(f"std = {b:g} must be > 0")
    else:
        if not b > a:
            raise err(f"high = {b:g} must be above low = {a:g}")
        if dist == "log-uniform" and not a > 0:
            raise err(f"low = {a:g} must be > 0 for a log-uniform distribution")
    return Draw(dist, a, b, integer)
