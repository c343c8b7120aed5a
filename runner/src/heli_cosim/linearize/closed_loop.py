"""The controller (reference = 2, hover at p_hover) and the plant, both
Model Exchange and connected by name, at their joint equilibrium with σ̂
held, and the closed loop's A there from both FMUs' exact directional
derivatives (the controller's along the plant's exact tangents)."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ..connections import contract
from ..errors import RunnerError
from ..operating_point import OperatingPoint
from ..trim import QUATERNION, Flight, TrimError, TrimProblem, check_interface, solve
from .plant import linearize_plant
from .reduction import quaternion_product, reduction

SIGMA_HAT = ("sigma_hat_x", "sigma_hat_y", "sigma_hat_z")


class ClosedLoop:
    """Controller (reference = 2) and plant, both Model Exchange, connected by
    name: the measured state (the plant outputs on the buses both declare)
    to the controller, its commands (the actuators) to the plant."""

    def __init__(self, controller: OperatingPoint, plant: OperatingPoint, sigma_hat: Sequence[float]):
        self.ctrl, self.plant = controller, plant
        self.interface = check_interface(plant)
        buses = contract(controller.side, plant.side)
        self.measurement, self.commands = buses.measurement, buses.actuators
        missing = [n for n in self.measurement if n not in controller.input_names or n not in plant.output_names]
        missing += [n for n in self.commands if n not in controller.output_names]
        if missing:
            raise RunnerError(
                f"cannot close the loop of {controller.what} and {plant.what}: no {', '.join(missing)}"
            )
        self.sigma_hat = np.array(sigma_hat, dtype=float)
        self.ic_sigma = [controller.state_names.index(n) for n in SIGMA_HAT]

    def close(self) -> None:
        try:
            self.plant.close()
        finally:
            self.ctrl.close()

    def __enter__(self) -> ClosedLoop:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def set_point(self, xp: np.ndarray, xc: np.ndarray) -> np.ndarray:
        """States of both; the measurement to the controller, its commands to the plant."""
        self.plant.set_states(xp)
        y = self.plant.reals(self.measurement)
        self.ctrl.set_reals(self.measurement, y)
        self.ctrl.set_states(xc)
        u = self.ctrl.reals(self.commands)
        self.plant.set_reals(self.commands, u)
        return y

    def jacobian(self, xp: np.ndarray, xc: np.ndarray) -> tuple[np.ndarray, list[str], np.ndarray, np.ndarray]:
        """Reduced closed-loop A at (xp, xc), its state names, and E, P."""
        self.set_point(xp, xc)
        lin = linearize_plant(self.plant)
        ny = [lin.outputs.index(n) for n in self.measurement]
        nu = [lin.inputs.index(n) for n in self.commands]
        q0 = xp[[self.plant.state_names.index(n) for n in QUATERNION]]
        e, p, names = reduction(self.plant.state_names, q0, self.ctrl.state_names)
        nxp = self.plant.nx
        # Directions of the closed-loop state: their effect on the measurement
        # (exact, C of the plant) and on the controller's states, and the
        # controller's response along each, its exact directional derivative.
        directions = e
        seeds = np.vstack([lin.c_fmu[ny, :] @ directions[:nxp, :], directions[nxp:, :]])
        unknowns = list(self.commands) + self.ctrl.derivative_names
        knowns = list(self.measurement) + self.ctrl.state_names
        response = np.column_stack(
            [self.ctrl.directional_derivative(unknowns, knowns, seeds[:, j]) for j in range(seeds.shape[1])]
        )  # [du; dxc_dot] per reduced direction
        du, dxc_dot = response[: len(self.commands)], response[len(self.commands) :]
        dxp_dot = lin.a_fmu @ directions[:nxp, :] + lin.b_fmu[:, nu] @ du
        a_full = np.vstack([dxp_dot, dxc_dot])
        return p @ a_full, names, e, p

    def residual(self, xp: np.ndarray, xc: np.ndarray) -> np.ndarray:
        self.set_point(xp, xc)
        return np.concatenate([self.plant.derivatives(), self.ctrl.derivatives()])

    def equilibrium(self, xp: np.ndarray, xc: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
        """Newton on every derivative but σ̂'s (σ̂ held), in the minimal
        coordinates (full steps: the residual rises on the way, through the
        command filter, before it converges)."""
        xc = xc.copy()
        xc[self.ic_sigma] = self.sigma_hat
        iq = [self.plant.state_names.index(n) for n in QUATERNION]
        norm = math.inf
        for _ in range(40):
            a_red, names, e, p = self.jacobian(xp, xc)
            keep = [i for i, n in enumerate(names) if n not in SIGMA_HAT]
            r = (p @ self.residual(xp, xc))[keep]
            norm = float(np.max(np.abs(r)))
            if not math.isfinite(norm):
                break
            if norm <= 1e-10:
                return xp, xc, norm
            dz = np.zeros(len(names))
            dz[keep] = np.linalg.solve(a_red[np.ix_(keep, keep)], -r)
            xp, xc = self.moved(xp, xc, dz, e, iq, self.plant.nx)
        raise TrimError(f"the closed loop has no equilibrium at hover near the trim (residual {norm:.3g})")

    def hover_equilibrium(self) -> tuple[np.ndarray, np.ndarray, float]:
        """The plant's hover trim, then the joint equilibrium from there
        (`equilibrium`): the states of both and the residual."""
        trim = solve(TrimProblem(self.plant, Flight()))
        xp, xc = hover_start(self, trim.state_vector(self.plant, self.interface))
        return self.equilibrium(xp, xc)

    @staticmethod
    def moved(
        xp: np.ndarray, xc: np.ndarray, dz: np.ndarray, e: np.ndarray, iq: list[int], nxp: int
    ) -> tuple[np.ndarray, np.ndarray]:
        """The state moved by `dz` in minimal coordinates (the attitude by a rotation)."""
        dx = e @ dz
        xp_new = xp + dx[:nxp]
        q0 = xp[iq]
        dq = e[:nxp] @ dz
        dtheta = 2.0 * quaternion_product(q0 * np.array([1.0, -1.0, -1.0, -1.0]), dq[iq])[1:]
        angle = float(np.linalg.norm(dtheta))
        half = np.concatenate([[math.cos(angle / 2)], (math.sin(angle / 2) / angle if angle else 0.5) * dtheta])
        xp_new[iq] = quaternion_product(q0, half)
        return xp_new, xc + dx[nxp:]


def hover_start(loop: ClosedLoop, xp: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The plant's hover trim `xp` moved to p_hover and the controller's filter at rest on its U."""
    p_hover = loop.ctrl.reals(["p_hover_x", "p_hover_y", "p_hover_z"])
    xp = xp.copy()
    for k, n in enumerate(loop.interface.position):
        xp[loop.plant.state_names.index(n)] = p_hover[k]
    xc = np.zeros(loop.ctrl.nx)
    x1 = [loop.ctrl.state_names.index(n) for n in ("filter_x1_x", "filter_x1_y", "filter_x1_z")]
    # The command attitude is formed from x1: start it at g e3, then at U.
    xc[x1[2]] = float(loop.ctrl.reals(["g"])[0])
    loop.set_point(xp, xc)
    xc[x1] = loop.ctrl.reals(["U_x", "U_y", "U_z"])
    return xp, xc


def open_closed_loop(
    controller_path: str, plant_path: str, params: dict[str, float], sigma_hat: Sequence[float]
) -> ClosedLoop:
    """Both FMUs loaded (the plant with `params`, the controller hovering) and connected; close() frees both."""
    plant = OperatingPoint(plant_path, "plant", params)
    try:
        ctrl = OperatingPoint(controller_path, "controller", {"reference": 2})
    except BaseException:
        plant.close()
        raise
    try:
        return ClosedLoop(ctrl, plant, sigma_hat)
    except BaseException:
        plant.close()
        ctrl.close()
        raise


def closed_loop_at(
    controller_path: str, plant_path: str, params: dict[str, float], sigma_hat: Sequence[float]
) -> tuple[ClosedLoop, np.ndarray, np.ndarray, float]:
    """Both FMUs loaded and at the closed loop's hover equilibrium (`ClosedLoop.hover_equilibrium`)."""
    loop = open_closed_loop(controller_path, plant_path, params, sigma_hat)
    try:
        xp, xc, residual = loop.hover_equilibrium()
    except BaseException:
        loop.close()
        raise
    return loop, xp, xc, residual
