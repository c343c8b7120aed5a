"""heli-trim: the equilibrium of a plant FMU in hover or in steady straight
flight at a given earth-frame velocity and heading (climb included).

The unknowns are the rotor commands (the plant's actuators), the roll φ and pitch θ
(ZYX Euler, the heading ψ given) and any continuous state of the plant beyond
p, v, q, ω (the hi-fi plant's flapping and thrust states). The equations are
der(v) = 0, der(ω) = 0 and the derivatives of those extra states, at
v = the flight velocity and ω = 0; der(p) = v and der(q) = 0 then hold by
themselves. Newton's method on the FMU's derivatives, with the Jacobian from
the FMU's own fmi2/fmi3GetDirectionalDerivative (φ and θ through the exact
∂q/∂φ, ∂q/∂θ of the quaternion of the Euler angles), for FMI 2.0 and 3.0
plants alike. The names of the commands and of p, v and ω are the plant's
buses' (its archive's terminals), their units its model description's.
The command is heli_cosim.cli.trim."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from .connections import Buses
from .errors import RunnerError
from .operating_point import OperatingPoint

#: The plant interface's attitude states: the quaternion q (w, x, y, z) of
#: the R its measurement bus carries.
QUATERNION = ("q_w", "q_x", "q_y", "q_z")

#: The residual a trim must reach (max |derivative| of the equations).
TOLERANCE = 1e-10
MAX_ITERATIONS = 50


@dataclass(frozen=True)
class PlantInterface:
    """The plant interface in one plant FMU, named by its buses: the rotor
    commands (its actuators, the trim's input unknowns) and the body states
    p, v, q, ω (its measured p, v, ω and the quaternion)."""

    commands: tuple[str, ...]
    position: tuple[str, ...]
    velocity: tuple[str, ...]
    rate: tuple[str, ...]
    #: the plant's continuous states beyond p, v, q, ω
    extra: tuple[str, ...]
    #: the command -> its unit
    units: dict[str, str]


class TrimError(RunnerError):
    """No trim: the equations have no solution the plant can reach."""

    exit_code = 3


def quaternion_of_euler(phi: float, theta: float, psi: float) -> np.ndarray:
    """The unit quaternion (w, x, y, z) of R = Rz(ψ) Ry(θ) Rx(φ), w ≥ 0 near level."""
    cf, sf = math.cos(phi / 2), math.sin(phi / 2)
    ct, st = math.cos(theta / 2), math.sin(theta / 2)
    cp, sp = math.cos(psi / 2), math.sin(psi / 2)
    return np.array(
        [
            cf * ct * cp + sf * st * sp,
            sf * ct * cp - cf * st * sp,
            cf * st * cp + sf * ct * sp,
            cf * ct * sp - sf * st * cp,
        ]
    )


def quaternion_euler_partials(phi: float, theta: float, psi: float) -> tuple[np.ndarray, np.ndarray]:
    """∂q/∂φ and ∂q/∂θ of [`quaternion_of_euler`], exact."""
    cf, sf = math.cos(phi / 2), math.sin(phi / 2)
    ct, st = math.cos(theta / 2), math.sin(theta / 2)
    cp, sp = math.cos(psi / 2), math.sin(psi / 2)
    d_phi = 0.5 * np.array(
        [
            -sf * ct * cp + cf * st * sp,
            cf * ct * cp + sf * st * sp,
            -sf * st * cp + cf * ct * sp,
            -sf * ct * sp - cf * st * cp,
        ]
    )
    d_theta = 0.5 * np.array(
        [
            -cf * st * cp + sf * ct * sp,
            -sf * st * cp - cf * ct * sp,
            cf * ct * cp - sf * st * sp,
            -cf * st * sp - sf * ct * cp,
        ]
    )
    return d_phi, d_theta


@dataclass
class Flight:
    """Steady straight flight: earth-frame velocity [m/s] (z up) and heading ψ [rad]."""

    velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)
    heading: float = 0.0

    def describe(self) -> str:
        vx, vy, vz = self.velocity
        if vx == vy == vz == 0.0:
            what = "hover"
        else:
            what = f"steady flight at v = ({vx:g}, {vy:g}, {vz:g}) m/s"
        return f"{what}, heading {self.heading:g} rad"


@dataclass
class Trim:
    """A trim point of a plant: its commands, attitude, extra states and residual."""

    flight: Flight
    inputs: dict[str, float]
    phi: float
    theta: float
    #: the plant's continuous states beyond p, v, q, ω, by name
    states: dict[str, float] = field(default_factory=dict)
    residual: float = math.inf
    iterations: int = 0

    @property
    def psi(self) -> float:
        return self.flight.heading

    def quaternion(self) -> np.ndarray:
        return quaternion_of_euler(self.phi, self.theta, self.psi)

    def state_vector(
        self,
        plant: OperatingPoint,
        interface: PlantInterface,
        position: Sequence[float] | np.ndarray = (0.0, 0.0, 0.0),
    ) -> np.ndarray:
        """The plant's continuous states at this trim, at `position`."""
        values = dict(zip(interface.position, position))
        values.update(zip(interface.velocity, self.flight.velocity))
        values.update(zip(QUATERNION, self.quaternion()))
        values.update(dict.fromkeys(interface.rate, 0.0))
        values.update(self.states)
        return np.array([values[n] for n in plant.state_names])

    def to_json(self, plant_path: str, interface: PlantInterface) -> dict[str, object]:
        return {
            "plant": plant_path,
            "velocity": dict(zip(interface.velocity, self.flight.velocity)),
            "inputs": dict(self.inputs),
            "attitude": {"phi": self.phi, "theta": self.theta, "psi": self.psi},
            "states": dict(self.states),
            "residual": self.residual,
            "iterations": self.iterations,
        }


def check_interface(plant: OperatingPoint) -> PlantInterface:
    """The plant interface as the plant's buses name it; an error if it lacks it."""
    buses = Buses.of_plant(plant.side)
    measured = buses.measured
    commands = buses.actuators
    body = measured.position + measured.velocity + QUATERNION + measured.rate
    missing = [n for n in body if n not in plant.state_names]
    missing += [n for n in commands if n not in plant.input_names]
    if missing:
        raise RunnerError(
            f"{plant.what} lacks the plant interface (states p, v, q, omega and inputs "
            f"{', '.join(commands)}): no {', '.join(missing)}"
        )
    if not plant.provides_directional_derivative:
        raise RunnerError(
            f"{plant.what} does not provide directional derivatives in Model Exchange: "
            "the trim needs its exact Jacobian"
        )
    extra = tuple(n for n in plant.state_names if n not in body)
    units = {n: buses.units[n] for n in commands}
    return PlantInterface(commands, measured.position, measured.velocity, measured.rate, extra, units)


def limits(plant: OperatingPoint, command: str) -> list[str]:
    """The plant's parameters that bound `command`: those its model
    description calls a limit of |command| (the hi-fi plant's T_m_max,
    flap_max): a command beyond one cannot be trimmed."""
    described = ((name, v.description or "") for name, v in plant.variables.items() if v.causality == "parameter")
    return [name for name, text in described if "limit" in text and f"|{command}|" in text]


class TrimProblem:
    """The trim equations of one plant at one flight condition."""

    def __init__(self, plant: OperatingPoint, flight: Flight):
        self.plant = plant
        self.flight = flight
        self.interface = interface = check_interface(plant)
        self.commands = interface.commands
        self.extra = interface.extra
        self.unknowns = [*self.commands, "phi", "theta", *self.extra]
        state_der = dict(zip(plant.state_names, plant.derivative_names))
        self.equations = [state_der[n] for n in (*interface.velocity, *interface.rate, *self.extra)]
        self.position = plant.reals(interface.position)

    def trim_at(self, z: np.ndarray) -> Trim:
        n = len(self.commands)
        return Trim(
            self.flight,
            inputs=dict(zip(self.commands, (float(v) for v in z[:n]))),
            phi=float(z[n]),
            theta=float(z[n + 1]),
            states=dict(zip(self.extra, (float(v) for v in z[n + 2 :]))),
        )

    def set_point(self, z: np.ndarray) -> None:
        trim = self.trim_at(z)
        self.plant.set_reals(self.commands, z[: len(self.commands)])
        self.plant.set_states(trim.state_vector(self.plant, self.interface, self.position))

    def residual(self, z: np.ndarray) -> np.ndarray:
        self.set_point(z)
        return self.plant.reals(self.equations)

    def jacobian(self, z: np.ndarray) -> np.ndarray:
        """∂residual/∂z at `z`, exact: the FMU's directional derivatives."""
        self.set_point(z)
        n = len(self.commands)
        d_phi, d_theta = quaternion_euler_partials(float(z[n]), float(z[n + 1]), self.flight.heading)
        columns = [self.plant.directional_derivative(self.equations, [c], [1.0]) for c in self.commands]
        columns += [self.plant.directional_derivative(self.equations, QUATERNION, d) for d in (d_phi, d_theta)]
        columns += [self.plant.directional_derivative(self.equations, [s], [1.0]) for s in self.extra]
        return np.column_stack(columns)

    def initial_guess(self) -> np.ndarray:
        """Level attitude, the plant's input starts, the extra states as they are."""
        current = dict(zip(self.plant.state_names, self.plant.states()))
        return np.array([*self.plant.reals(self.commands), 0.0, 0.0, *(current[s] for s in self.extra)])

    def beyond_limits(self, z: np.ndarray) -> list[str]:
        """Commands of `z` outside a limit parameter of the plant, described."""
        out = []
        for i, name in enumerate(self.commands):
            for limit in limits(self.plant, name):
                bound = float(self.plant.reals([limit])[0])
                if bound > 0 and abs(z[i]) >= bound:
                    out.append(f"{name} = {z[i]:.6g} reaches {limit} = {bound:g}")
        return out


def solve(problem: TrimProblem) -> Trim:
    """Newton's method with a backtracking line search; a TrimError if no trim."""
    z = problem.initial_guess()
    r = problem.residual(z)
    for iteration in range(1, MAX_ITERATIONS + 1):
        jac = problem.jacobian(z)
        if not np.all(np.isfinite(jac)) or np.linalg.cond(jac) > 1e14:
            raise no_trim(problem, z, r, "the trim equations are singular there")
        step = np.linalg.solve(jac, -r)
        norm = float(np.max(np.abs(r)))
        for _ in range(30):
            candidate = z + step
            r_new = problem.residual(candidate)
            if np.all(np.isfinite(r_new)) and float(np.max(np.abs(r_new))) < max(norm, 1e-300):
                break
            step = step / 2
        else:
            raise no_trim(problem, z, r, "Newton's method stalled")
        z, r = candidate, r_new
        residual = float(np.max(np.abs(r)))
        if residual <= TOLERANCE and float(np.max(np.abs(step))) <= 1e-9 * max(1.0, float(np.max(np.abs(z)))):
            trim = problem.trim_at(z)
            trim.residual, trim.iterations = residual, iteration
            problem.set_point(z)
            return trim
    raise no_trim(problem, z, r, f"Newton's method did not converge in {MAX_ITERATIONS} iterations")


def no_trim(problem: TrimProblem, z: np.ndarray, r: np.ndarray, why: str) -> TrimError:
    limits = problem.beyond_limits(z)
    detail = f"; {'; '.join(limits)}" if limits else ""
    return TrimError(f"no trim for {problem.flight.describe()}: {why} (residual {np.max(np.abs(r)):.3g}{detail})")


def trim_plant(path: str, flight: Flight, parameters: dict[str, float] | None = None) -> tuple[Trim, OperatingPoint]:
    """Trim the plant FMU at `path`; the instance is left at the trim (close it)."""
    plant = OperatingPoint(path, "plant", parameters)
    try:
        return solve(TrimProblem(plant, flight)), plant
    except BaseException:
        plant.close()
        raise


def table(trim: Trim, plant_path: str, interface: PlantInterface) -> str:
    lines = [f"trim of {plant_path}: {trim.flight.describe()}"]
    for name, value in trim.inputs.items():
        lines.append(f"  {name:<10} {value:>14.9f} {interface.units[name]}")
    for name, value in (("phi", trim.phi), ("theta", trim.theta), ("psi", trim.psi)):
        lines.append(f"  {name:<10} {value:>14.9f} rad")
    for name, value in trim.states.items():
        lines.append(f"  {name:<10} {value:>14.9f}")
    lines.append(
        f"  residual {trim.residual:.2e} (max |der(v)|, |der(omega)|, extra states), "
        f"{trim.iterations} Newton iterations"
    )
    return "\n".join(lines)
