"""Test doubles: modelDescription.xml writers with the FMUs' variable tables (docs/model.md), and
duck-typed CS slaves / ME models that log every call."""

from __future__ import annotations

import ctypes
import math
import os
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any
from xml.sax.saxutils import quoteattr

import numpy as np

from heli_cosim.connections import Buses

AX = ("x", "y", "z")
#: (name, causality, type, start, variability)
VariableRow = tuple[str, str, str, Any, str]
R_NAMES = [f"R_{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)]
FEEDBACK = [f"p_{a}" for a in AX] + [f"v_{a}" for a in AX] + R_NAMES + [f"omega_{a}" for a in AX]
REFS = [f"{k}_ref_{a}" for k in ("p", "v", "a") for a in AX]
ACTUATORS = ["T_m", "T_t", "a_s", "b_s"]
#: the plant interface's buses as heli-bus declares them, for runs made by hand
BUSES = Buses(
    tuple(ACTUATORS), tuple(FEEDBACK), {"T_m": "N", "T_t": "N", "a_s": "rad", "b_s": "rad"}, "the test's buses"
)


def controller_variables() -> list[VariableRow]:
    """(name, causality, type, start, variability) as in docs/model.md §4 (a subset of the parameters)."""
    v: list[VariableRow] = []
    for n in FEEDBACK:
        v.append((n, "input", "Real", 1.0 if n in ("R_11", "R_22", "R_33") else 0.0, "continuous"))
    for n in REFS:
        v.append((n, "input", "Real", 0.0, "continuous"))
    for n in ACTUATORS + [f"p_c_{a}" for a in AX] + [f"p_e_{a}" for a in AX] + [f"e_R_{a}" for a in AX] + [
        "e_R_norm"
    ] + [f"sigma_hat_{a}" for a in AX] + [f"zeta_hat_{a}" for a in AX] + [f"U_{a}" for a in AX]:
        v.append((n, "output", "Real", None, "continuous"))
    v += [
        ("m", "parameter", "Real", 8.2, "fixed"),
        ("k_p", "parameter", "Real", 1.0, "fixed"),
        ("gamma_f", "parameter", "Real", 0.02, "fixed"),
        ("kappa_f_x", "parameter", "Real", 2.0, "fixed"),
        ("kappa_f_y", "parameter", "Real", 2.0, "fixed"),
        ("kappa_f_z", "parameter", "Real", 2.0, "fixed"),
        ("solver_step", "parameter", "Real", 0.001, "fixed"),
        ("reference", "parameter", "Integer", 1, "fixed"),
    ]
    return v


def plant_variables(drop: tuple[str, ...] = ()) -> list[VariableRow]:
    v: list[VariableRow] = []
    starts = {"T_m": 80.442, "T_t": 6.921}
    for n in ACTUATORS + [f"F_ext_{a}" for a in AX] + [f"tau_ext_{a}" for a in AX]:
        v.append((n, "input", "Real", starts.get(n, 0.0), "continuous"))
    for n in FEEDBACK + ["phi", "theta", "psi", "mass"]:
        v.append((n, "output", "Real", None, "continuous"))
    v += [
        ("m", "parameter", "Real", 8.2, "fixed"),
        ("p0_x", "parameter", "Real", 5.0, "fixed"),
        ("mass_drop_time", "parameter", "Real", 30.0, "fixed"),
        ("mass_drop_fraction", "parameter", "Real", 0.4, "fixed"),
        ("solver_step", "parameter", "Real", 0.001, "fixed"),
    ]
    return [x for x in v if x[0] not in drop]


def write_md(path, model_identifier, variables, n_states=0, stop_time=60.0, step=0.001, cs_attributes=""):
    """Write a valid FMI 2.0 modelDescription.xml (CS + ME) and return its path;
    `cs_attributes` go into <CoSimulation> (e.g. maxOutputDerivativeOrder="1")."""
    lines = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<fmiModelDescription fmiVersion="2.0" modelName="{model_identifier}" '
        f'guid="{{{model_identifier}-guid}}" numberOfEventIndicators="0">',
        f'  <ModelExchange modelIdentifier="{model_identifier}"/>',
        f'  <CoSimulation modelIdentifier="{model_identifier}" canHandleVariableCommunicationStepSize="true"'
        f" {cs_attributes}/>",
        f'  <DefaultExperiment startTime="0" stopTime="{stop_time}" stepSize="{step}"/>',
        "  <ModelVariables>",
    ]
    outputs, ders = [], []
    idx = 0
    allvars = list(variables)
    for i in range(n_states):
        allvars.append((f"x{i}", "local", "Real", 0.0, "continuous"))
    for i in range(n_states):
        allvars.append((f"der(x{i})", "local", "Real", None, "continuous", len(variables) + i + 1))
    for vr, item in enumerate(allvars):
        name, caus, typ, start, var = item[:5]
        idx += 1
        attrs = f'name={quoteattr(name)} valueReference="{vr}" causality="{caus}" variability="{var}"'
        if caus == "parameter":
            attrs += ' initial="exact"'
        if caus == "local" and start is not None:
            attrs += ' initial="exact"'
        inner = f"<{typ}"
        if len(item) > 5:
            inner += f' derivative="{item[5]}"'
        if start is not None:
            inner += f' start="{start}"'
        inner += "/>"
        lines.append(f"    <ScalarVariable {attrs}>{inner}</ScalarVariable>")
        if caus == "output":
            outputs.append(idx)
        if len(item) > 5:
            ders.append(idx)
    lines.append("  </ModelVariables>")
    lines.append("  <ModelStructure>")
    if outputs:
        lines.append("    <Outputs>")
        lines += [f'      <Unknown index="{i}"/>' for i in outputs]
        lines.append("    </Outputs>")
    if ders:
        lines.append("    <Derivatives>")
        lines += [f'      <Unknown index="{i}"/>' for i in ders]
        lines.append("    </Derivatives>")
    lines.append("  </ModelStructure>")
    lines.append("</fmiModelDescription>")
    os.makedirs(os.path.dirname(str(path)), exist_ok=True)
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    write_terminals(path, "resources/terminalsAndIcons.xml", model_identifier, variables)
    return str(path)


#: the checked-in terminals build-fmu packages (heli-bus's contract), by model identifier
TERMINALS = {
    "heli_controller": "HeliController.terminalsAndIcons.xml",
    "heli_plant": "HeliPlant.terminalsAndIcons.xml",
}
GOLDENS = Path(__file__).resolve().parents[2] / "modelDescription" / "fmi3"


def write_terminals(md_path, entry, model_identifier, variables, keep_every_member=False):
    """Beside the modelDescription.xml, as the archive would hold it at `entry`:
    the real FMU's terminals (modelDescription/fmi3/*.terminalsAndIcons.xml),
    without the members the fake lacks unless `keep_every_member`; none for
    other models."""
    if model_identifier not in TERMINALS:
        return
    root = ET.parse(GOLDENS / TERMINALS[model_identifier]).getroot()
    names = {v[0] for v in variables}
    for terminals in root.iterfind("Terminals"):
        for t in list(terminals):
            for m in list(t):
                if m.get("variableName") not in names and not keep_every_member:
                    t.remove(m)
            if not len(t):
                terminals.remove(t)
    target = Path(md_path).parent.joinpath(*entry.split("/"))
    target.parent.mkdir(parents=True, exist_ok=True)
    ET.ElementTree(root).write(target, encoding="UTF-8", xml_declaration=True)


#: FMI 2.0's type -> FMI 3.0's
FMI3_TYPES = {"Real": "Float64", "Integer": "Int32"}


def write_md3(path, model_identifier, variables, n_states=0, stop_time=60.0, step=0.001, cs_attributes=""):
    """The FMI 3.0 counterpart of `write_md`: the same variables (Float64 for Real,
    Int32 for Integer) and value references, plus `time` as the independent variable."""
    lines = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<fmiModelDescription fmiVersion="3.0" modelName="{model_identifier}" '
        f'instantiationToken="{{{model_identifier}-token}}">',
        f'  <ModelExchange modelIdentifier="{model_identifier}"/>',
        f'  <CoSimulation modelIdentifier="{model_identifier}" canHandleVariableCommunicationStepSize="true"'
        f" {cs_attributes}/>",
        f'  <DefaultExperiment startTime="0" stopTime="{stop_time}" stepSize="{step}"/>',
        "  <ModelVariables>",
        '    <Float64 name="time" valueReference="999999" causality="independent" variability="continuous"/>',
    ]
    allvars = list(variables)
    allvars += [(f"x{i}", "local", "Real", 0.0, "continuous") for i in range(n_states)]
    outputs, ders = [], []
    for vr, (name, caus, typ, start, var) in enumerate(allvars):
        attrs = f'name={quoteattr(name)} valueReference="{vr}" causality="{caus}" variability="{var}"'
        if caus == "local" and start is not None:
            attrs += ' initial="exact"'
        if start is not None:
            attrs += f' start="{start}"'
        lines.append(f"    <{FMI3_TYPES[typ]} {attrs}/>")
        if caus == "output":
            outputs.append(vr)
    for i in range(n_states):
        vr = len(allvars) + i
        state_vr = len(variables) + i
        lines.append(
            f'    <Float64 name="der(x{i})" valueReference="{vr}" causality="local" '
            f'variability="continuous" derivative="{state_vr}"/>'
        )
        ders.append(vr)
    lines.append("  </ModelVariables>")
    lines.append("  <ModelStructure>")
    lines += [f'    <Output valueReference="{vr}"/>' for vr in outputs]
    lines += [f'    <ContinuousStateDerivative valueReference="{vr}"/>' for vr in ders]
    lines.append("  </ModelStructure>")
    lines.append("</fmiModelDescription>")
    os.makedirs(os.path.dirname(str(path)), exist_ok=True)
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    write_terminals(path, "terminalsAndIcons/terminalsAndIcons.xml", model_identifier, variables)
    return str(path)


class FakeFMU:
    """Values by value reference, a shared call log, FMI-ish state checks."""

    def __init__(self, role, side, log):
        self.role, self.side, self.log = role, side, log
        self.values = self._start_values()
        self.vr = {v.name: v.valueReference for v in side.md.modelVariables}
        self.mode = "instantiated"
        self.time = None
        self.params_at_init = None

    def _start_values(self):
        from heli_cosim.parameters import convert_value

        return {
            v.valueReference: convert_value(v, v.start) if v.start is not None else 0.0
            for v in self.side.md.modelVariables
        }

    # helpers
    def __getitem__(self, name):
        return self.values[self.vr[name]]

    def __setitem__(self, name, value):
        self.values[self.vr[name]] = value

    def _log(self, *entry):
        self.log.append((self.role,) + entry)

    def compute(self):
        """Update outputs from inputs/states (override)."""

    # FMI API (fmpy's high-level method names)
    def setupExperiment(self, tolerance=None, startTime=0.0, stopTime=None):
        self._log("setupExperiment", startTime, stopTime)
        self.time = startTime

    def enterInitializationMode(self):
        assert self.mode == "instantiated"
        self._log("enterInitializationMode")
        self.mode = "init"
        self.params_at_init = dict(self.values)

    def exitInitializationMode(self):
        assert self.mode == "init"
        self._log("exitInitializationMode")
        self.on_exit_init()
        self.mode = self.after_init_mode

    after_init_mode = "step"

    def on_exit_init(self):
        pass

    def getReal(self, vrs):
        self._log("getReal", tuple(vrs))
        self.compute()
        return [float(self.values[v]) for v in vrs]

    def setReal(self, vrs, vals):
        self._log("setReal", tuple(vrs), tuple(vals))
        for v, x in zip(vrs, vals):
            assert isinstance(x, float)
            self.values[v] = x

    def setInteger(self, vrs, vals):
        self._log("setInteger", tuple(vrs), tuple(vals))
        for v, x in zip(vrs, vals):
            assert isinstance(x, int)
            self.values[v] = x

    def setBoolean(self, vrs, vals):
        self._log("setBoolean", tuple(vrs), tuple(vals))
        for v, x in zip(vrs, vals):
            self.values[v] = bool(x)

    def terminate(self):
        self._log("terminate")

    def reset(self):
        """As fmi2Reset: the start values, the state after instantiation."""
        self._log("reset")
        self.values = self._start_values()
        self.mode = "instantiated"
        self.time = None


class IntegratorPlant(FakeFMU):
    """CS plant: p_x' = T_m with T_m held over the step (exact explicit Euler); p_x(0) = p0_x."""

    def on_exit_init(self):
        self["p_x"] = self["p0_x"]

    def compute(self):
        if self.mode == "init":
            self["p_x"] = self["p0_x"]
        self["mass"] = self["m"]

    def doStep(self, t, h, noSetFMUStatePriorToCurrentPoint=True):
        self._log("doStep", t, h)
        assert self.mode == "step"
        assert t == self.time, f"doStep at {t!r}, FMU time {self.time!r}"
        self["p_x"] = self["p_x"] + h * self["T_m"]
        self.time = t + h


class PController(FakeFMU):
    """CS controller: T_m = -k_p (p_x - 1); remembers p_x seen at initialization."""

    def on_exit_init(self):
        self.p_x_at_init = self["p_x"]

    def compute(self):
        self["T_m"] = -self["k_p"] * (self["p_x"] - 1.0)
        self["p_e_x"] = self["p_x"] - 1.0

    def doStep(self, t, h, noSetFMUStatePriorToCurrentPoint=True):
        self._log("doStep", t, h)
        assert self.mode == "step"
        assert t == self.time, f"doStep at {t!r}, FMU time {self.time!r}"
        self.time = t + h


class DerivativePlant(IntegratorPlant):
    """IntegratorPlant with its output derivatives: d p_x/dt = T_m (held over
    the step, so order 2 is 0); every other output's derivatives are 0."""

    def getRealOutputDerivatives(self, vrs, orders):
        self._log("getRealOutputDerivatives", tuple(vrs), tuple(orders))
        assert self.mode == "step"
        return [self["T_m"] if (v, k) == (self.vr["p_x"], 1) else 0.0 for v, k in zip(vrs, orders)]


class InterpolatingController(PController):
    """PController that takes input derivatives (logged; FMI 2.0 drops them after each doStep)."""

    def setRealInputDerivatives(self, vrs, orders, values):
        self._log("setRealInputDerivatives", tuple(vrs), tuple(orders), tuple(values))
        assert self.mode == "step" and all(isinstance(x, float) for x in values)


class FastIO:
    """Has fmi2GetReal/fmi2SetReal + component like an fmpy FMU."""

    component = object()

    def __init__(self, n):
        self.store = np.arange(n, dtype=float) * 1.5
        self.calls = 0

    def fmi2GetReal(self, c, vr, nvr, value):
        self.calls += 1
        for i in range(nvr):
            value[i] = self.store[vr[i]]
        return 0

    def fmi2SetReal(self, c, vr, nvr, value):
        self.calls += 1
        for i in range(nvr):
            self.store[vr[i]] = value[i]
        return 0


# ---------------------------------------------------------------- Model Exchange


class FakeME(FakeFMU):
    """ME double over fmpy's FMU2Model API (pointer-based state calls)."""

    after_init_mode = "event"
    #: (event time, name) of the time events this FMU reports
    event_time = math.inf

    def __init__(self, role, side, log, nx):
        super().__init__(role, side, log)
        self.nx = nx
        self.x = np.zeros(nx)
        self.event_done = False
        self.n_set_time = 0

    def setTime(self, t):
        self.n_set_time += 1
        if self.mode == "ct" and not self.event_done:
            assert t <= self.event_time + 1e-12, (
                f"{self.role}: setTime({t}) beyond unhandled event at {self.event_time}"
            )
        self.time = t

    def setContinuousStates(self, px, nx):
        assert nx == self.nx
        self._log("setContinuousStates")
        self.x[:] = np.ctypeslib.as_array(px, shape=(nx,))

    def getContinuousStates(self, px, nx):
        assert nx == self.nx
        np.ctypeslib.as_array(px, shape=(nx,))[:] = self.x

    def getDerivatives(self, pdx, nx):
        assert nx == self.nx
        self._log("getDerivatives")
        np.ctypeslib.as_array(pdx, shape=(nx,))[:] = self.derivatives()

    def enterEventMode(self):
        assert self.mode == "ct"
        self._log("enterEventMode", self.time)
        self.mode = "event"

    def enterContinuousTimeMode(self):
        assert self.mode == "event"
        self._log("enterContinuousTimeMode", self.time)
        self.mode = "ct"

    def newDiscreteStates(self):
        assert self.mode == "event" and self.time is not None
        changed = False
        if not self.event_done and self.time >= self.event_time - 1e-12:
            self.event_done = True
            changed = self.on_event()
            self._log("event", self.time)
        nxt = not self.event_done and math.isfinite(self.event_time)
        return (False, False, False, changed, nxt, self.event_time if nxt else 0.0)

    def completedIntegratorStep(self, noSetFMUStatePriorToCurrentPoint=True):
        self._log("completedIntegratorStep", self.time)
        return False, False

    def derivatives(self):
        """The state derivatives at the current inputs (override)."""
        raise NotImplementedError

    def on_event(self):
        return False


class MEPlant(FakeME):
    """x' = g T_m, p_x = x; at t=30: g 1 -> 0.5 and x jumps by +1 (states changed)."""

    event_time = 30.0

    def __init__(self, role, side, log):
        super().__init__(role, side, log, nx=1)
        self.g = 1.0

    def on_exit_init(self):
        self.x[0] = self["p0_x"]

    def compute(self):
        self["p_x"] = self["p0_x"] if self.mode == "init" else float(self.x[0])

    def derivatives(self):
        return [self.g * self["T_m"]]

    def getDirectionalDerivative(self, unknowns, knowns, seed):
        """d(der(x0)) = g dT_m, the one partial that is not zero."""
        self._log("getDirectionalDerivative", tuple(unknowns), tuple(knowns), tuple(seed))
        vr = {v.name: v.valueReference for v in self.side.md.modelVariables}
        d = sum(self.g * s for k, s in zip(knowns, seed) if k == vr["T_m"])
        return [d if u == vr["der(x0)"] else 0.0 for u in unknowns]

    def on_event(self):
        self.g = 0.5
        self.x[0] += 1.0
        return True


class MEController(FakeME):
    """z' = p_x (zeta_hat_x = z); T_m = -k_p (p_x - r); r 1 -> 2 at t = 10."""

    event_time = 10.0

    def __init__(self, role, side, log):
        super().__init__(role, side, log, nx=1)
        self.r = 1.0

    def compute(self):
        self["T_m"] = -self["k_p"] * (self["p_x"] - self.r)
        self["p_c_x"] = self.r
        self["zeta_hat_x"] = float(self.x[0])

    def derivatives(self):
        return [self["p_x"]]

    def on_event(self):
        self.r = 2.0
        return False


def me_closed_form(t, a=0.5, x0=5.0):
    """x(t), z(t) of the MEPlant/MEController loop with k_p = a."""
    segs = [(0.0, 1.0, 1.0), (10.0, 2.0, 1.0), (30.0, 2.0, 0.5)]
    xs, zs = x0, 0.0
    out_x, out_z = [], []
    # state at each segment start
    starts = []
    for i, (ts, r, g) in enumerate(segs):
        if i == 2:
            xs += 1.0  # jump at 30
        starts.append((ts, r, g, xs, zs))
        te = segs[i + 1][0] if i + 1 < len(segs) else math.inf
        if math.isfinite(te):
            k = a * g
            d = te - ts
            zs = zs + r * d + (xs - r) * (1 - math.exp(-k * d)) / k
            xs = r + (xs - r) * math.exp(-k * d)
    for tt in np.atleast_1d(t):
        for ts, r, g, xs0, zs0 in reversed(starts):
            if tt >= ts:
                k = a * g
                d = tt - ts
                out_x.append(r + (xs0 - r) * math.exp(-k * d))
                out_z.append(zs0 + r * d + (xs0 - r) * (1 - math.exp(-k * d)) / k)
                break
    return np.array(out_x), np.array(out_z)


# ---------------------------------------------------------------- FMI 3.0


class Fmi3Facade:
    """fmpy's FMU3Slave / FMU3Model method names over one of the FMI 2.0 doubles
    above (the same values, the same log of FMI 2.0 calls). `calls` lists the
    FMI 3.0 calls received; FMI 2.0-only names (setupExperiment, getReal, ...)
    do not exist here, so an instance that used them would fail."""

    #: the same name and arguments in both versions
    SHARED = (
        "exitInitializationMode",
        "setTime",
        "setContinuousStates",
        "getContinuousStates",
        "enterEventMode",
        "enterContinuousTimeMode",
        "completedIntegratorStep",
        "getDirectionalDerivative",
        "terminate",
        "reset",
    )

    def __init__(self, fmu2):
        self.fmu2 = fmu2
        self.calls = []
        #: what doStep returns besides lastSuccessfulTime: (eventHandlingNeeded, terminate, earlyReturn)
        self.step_flags = (False, False, False)

    def __getattr__(self, name):
        if name not in Fmi3Facade.SHARED:
            raise AttributeError(name)
        inner = getattr(self.fmu2, name)

        def call(*args):
            self.calls.append((name,) + args)
            return inner(*args)

        return call

    def enterInitializationMode(self, tolerance=None, startTime=0.0, stopTime=None):
        self.calls.append(("enterInitializationMode", tolerance, startTime, stopTime))
        self.fmu2.setupExperiment(tolerance, startTime, stopTime)
        self.fmu2.enterInitializationMode()

    def getFloat64(self, vrs):
        self.calls.append(("getFloat64", tuple(vrs)))
        return self.fmu2.getReal(vrs)

    def setFloat64(self, vrs, values):
        self.calls.append(("setFloat64", tuple(vrs)))
        self.fmu2.setReal(vrs, values)

    def setInt32(self, vrs, values):
        self.calls.append(("setInt32", tuple(vrs), tuple(values)))
        self.fmu2.setInteger(vrs, values)

    def doStep(self, t, h, noSetFMUStatePriorToCurrentPoint=True):
        self.calls.append(("doStep", t, h))
        self.fmu2.doStep(t, h)
        return (*self.step_flags, t + h)

    def getOutputDerivatives(self, vrs, orders):
        self.calls.append(("getOutputDerivatives", tuple(vrs), tuple(orders)))
        return self.fmu2.getRealOutputDerivatives(vrs, orders)

    def getContinuousStateDerivatives(self, pdx, nx):
        self.calls.append(("getContinuousStateDerivatives",))
        self.fmu2.getDerivatives(pdx, nx)

    def updateDiscreteStates(self):
        self.calls.append(("updateDiscreteStates",))
        return self.fmu2.newDiscreteStates()


# ---------------------------------------------------------------- C functions

_C = ctypes.c_void_p
_VRS, _REALS, _ORDERS = ctypes.POINTER(ctypes.c_uint), ctypes.POINTER(ctypes.c_double), ctypes.POINTER(ctypes.c_int)
_FLAGS = ctypes.POINTER(ctypes.c_bool)


def _status(call):
    """A C function's body: 0, or 3 (Error) for an exception (kept on the table)."""

    def body(table, *args):
        try:
            call(*args)
            return 0
        except Exception as e:  # noqa: BLE001 - an FMU's Error, as a C function returns it
            table.errors.append(e)
            return 3

    return body


class CFunctions:
    """A double's C functions, as fmpy's FMU objects hold them (`_functions`,
    and an integer `component`), so that the native master can drive it:
    ctypes callbacks into the double's fmpy-named methods, which log the calls
    as the fmpy master's do. An exception there is the function's Error
    status (kept in `errors`)."""

    def __init__(self, fmu, version):
        self.errors: list[Exception] = []
        t = ctypes.CFUNCTYPE
        vrs = lambda vr, n: [vr[i] for i in range(n)]  # noqa: E731

        def get(read):
            def call(c, vr, n, value, *_):
                for i, x in enumerate(read(vrs(vr, n))):
                    value[i] = x

            return call

        def get_derivatives(read):
            def call(c, vr, n, order, value, *_):
                for i, x in enumerate(read(vrs(vr, n), [order[i] for i in range(n)])):
                    value[i] = x

            return call

        def states(method):
            return lambda c, x, n: method(x, n)

        if version == 2:
            specs = {
                "fmi2GetReal": (t(ctypes.c_int, _C, _VRS, ctypes.c_size_t, _REALS), get(fmu.getReal)),
                "fmi2SetReal": (
                    t(ctypes.c_int, _C, _VRS, ctypes.c_size_t, _REALS),
                    lambda c, vr, n, value: fmu.setReal(vrs(vr, n), [value[i] for i in range(n)]),
                ),
                "fmi2DoStep": (t(ctypes.c_int, _C, ctypes.c_double, ctypes.c_double, ctypes.c_int),
                               lambda c, t_, h, _: fmu.doStep(t_, h)),
                "fmi2GetRealOutputDerivatives": (
                    t(ctypes.c_int, _C, _VRS, ctypes.c_size_t, _ORDERS, _REALS),
                    get_derivatives(lambda v, o: fmu.getRealOutputDerivatives(v, o)),
                ),
                "fmi2SetRealInputDerivatives": (
                    t(ctypes.c_int, _C, _VRS, ctypes.c_size_t, _ORDERS, _REALS),
                    lambda c, vr, n, order, value: fmu.setRealInputDerivatives(
                        vrs(vr, n), [order[i] for i in range(n)], [value[i] for i in range(n)]
                    ),
                ),
                "fmi2SetTime": (t(ctypes.c_int, _C, ctypes.c_double), lambda c, t_: fmu.setTime(t_)),
                "fmi2SetContinuousStates": (
                    t(ctypes.c_int, _C, _REALS, ctypes.c_size_t), states(lambda x, n: fmu.setContinuousStates(x, n))
                ),
                "fmi2GetDerivatives": (
                    t(ctypes.c_int, _C, _REALS, ctypes.c_size_t), states(lambda x, n: fmu.getDerivatives(x, n))
                ),
            }
        else:

            def do_step(c, t_, h, _, event, terminate, early, last):
                event[0], terminate[0], early[0], last[0] = fmu.doStep(t_, h)

            specs = {
                "fmi3GetFloat64": (t(ctypes.c_int, _C, _VRS, ctypes.c_size_t, _REALS, ctypes.c_size_t),
                                   get(fmu.getFloat64)),
                "fmi3SetFloat64": (
                    t(ctypes.c_int, _C, _VRS, ctypes.c_size_t, _REALS, ctypes.c_size_t),
                    lambda c, vr, n, value, _: fmu.setFloat64(vrs(vr, n), [value[i] for i in range(n)]),
                ),
                "fmi3DoStep": (
                    t(ctypes.c_int, _C, ctypes.c_double, ctypes.c_double, ctypes.c_bool, _FLAGS, _FLAGS, _FLAGS,
                      _REALS),
                    do_step,
                ),
                "fmi3GetOutputDerivatives": (
                    t(ctypes.c_int, _C, _VRS, ctypes.c_size_t, _ORDERS, _REALS, ctypes.c_size_t),
                    get_derivatives(lambda v, o: fmu.getOutputDerivatives(v, o)),
                ),
                "fmi3SetTime": (t(ctypes.c_int, _C, ctypes.c_double), lambda c, t_: fmu.setTime(t_)),
                "fmi3SetContinuousStates": (
                    t(ctypes.c_int, _C, _REALS, ctypes.c_size_t), states(lambda x, n: fmu.setContinuousStates(x, n))
                ),
                "fmi3GetContinuousStateDerivatives": (
                    t(ctypes.c_int, _C, _REALS, ctypes.c_size_t),
                    states(lambda x, n: fmu.getContinuousStateDerivatives(x, n)),
                ),
            }
        body = {name: _status(call) for name, (_, call) in specs.items()}
        self.functions = {
            name: proto(lambda *args, _body=body[name]: _body(self, *args)) for name, (proto, _) in specs.items()
        }


def as_instance(fake):
    """The runner's instance over a double, of the version of the double's
    model description; with C functions (`CFunctions`) for the native master."""
    from heli_cosim.fmi import FmiVersion
    from heli_cosim.fmpy_instance import Fmi2Instance, Fmi3Instance

    if fake.side.fmi_version is FmiVersion.FMI2:
        return Fmi2Instance(with_c_functions(fake, 2), fake.role)
    return Fmi3Instance(with_c_functions(Fmi3Facade(fake), 3), fake.role)


def with_c_functions(fmu, version):
    """`fmu` (a double of fmpy's FMU objects of FMI `version`) with `CFunctions`."""
    fmu.c = CFunctions(fmu, version)
    fmu._functions = fmu.c.functions
    fmu.component = 1  # a handle the double ignores
    return fmu
