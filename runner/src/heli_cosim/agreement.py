"""How closely a closed-loop run follows a reference run (Model Exchange at a
tight tolerance): the distance between their positions as a share of the
tolerance 5 cm + 3 % of the reference's tracking error ‖p_e‖, at the probe
times. A share of at most 1 at every probe time is agreement."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .errors import RunnerError

#: 15 probe times over the default experiment, every 4 s from 3 s to 59 s:
#: none on the reference's turn at 10 s or the mass drop at 30 s, where a
#: step's worth of delay alone is a jump in the error
PROBE_TIMES = tuple(3.0 + 4.0 * k for k in range(15))
#: the tolerance: ABSOLUTE + RELATIVE ‖p_e‖ of the reference [m]
ABSOLUTE, RELATIVE = 0.05, 0.03
TRACKING_ERROR = ("p_e_x", "p_e_y", "p_e_z")


@dataclass(frozen=True)
class Agreement:
    """A run against a reference at the probe times."""

    times: np.ndarray
    #: ‖p - p_ref‖ at each probe time [m]
    distance: np.ndarray
    #: distance / (ABSOLUTE + RELATIVE ‖p_e,ref‖)
    share: np.ndarray

    @property
    def worst(self) -> tuple[float, float, float]:
        """(the largest share, its probe time, the distance there)."""
        i = int(np.argmax(self.share))
        return float(self.share[i]), float(self.times[i]), float(self.distance[i])


def rows_at(names: Sequence[str], data: np.ndarray, times: Sequence[float], columns: Sequence[str]) -> np.ndarray:
    """The values of `columns` in the rows recorded at `times` (within 1e-9 s)."""
    names = list(names)
    missing = [c for c in ("t", *columns) if c not in names]
    if missing:
        raise RunnerError(f"the run has no column {', '.join(missing)}")
    t = data[:, names.index("t")]
    rows = []
    for probe in times:
        i = int(np.argmin(np.abs(t - probe)))
        if abs(t[i] - probe) > 1e-9:
            raise RunnerError(f"the run recorded no row at t = {probe:g} s (nearest {t[i]:.9g} s)")
        rows.append(i)
    return data[np.ix_(rows, [names.index(c) for c in columns])]


def agreement(
    names: Sequence[str],
    data: np.ndarray,
    ref_names: Sequence[str],
    ref_data: np.ndarray,
    position: Sequence[str],
    times: Sequence[float] = PROBE_TIMES,
    ref_position: Sequence[str] | None = None,
) -> Agreement:
    """The run (`names`, `data`; its position in the columns `position`) against
    the reference (which also records the controller's p_e; its position in
    `ref_position`, else `position`) at `times`."""
    p = rows_at(names, data, times, position)
    p_ref = rows_at(ref_names, ref_data, times, position if ref_position is None else ref_position)
    p_e_ref = rows_at(ref_names, ref_data, times, TRACKING_ERROR)
    distance = np.linalg.norm(p - p_ref, axis=1)
    share = distance / (ABSOLUTE + RELATIVE * np.linalg.norm(p_e_ref, axis=1))
    return Agreement(np.asarray(times, dtype=float), distance, share)


def cosim_agreement(
    controller: str,
    plant: str,
    reference: tuple[Sequence[str], np.ndarray],
    step: float,
    input_derivatives: int | None = None,
    params: Sequence[str] = (),
    plant_input_derivatives: int | None = None,
) -> Agreement:
    """The default experiment in Co-Simulation at `step` (and `input_derivatives`,
    `plant_input_derivatives`, as heli-cosim takes them) against `reference`
    (names, data) at the probe times."""
    from .connections import Buses, load_side
    from .cosim import run_cosim

    # every probe time is a whole second, and so a communication point of every step that divides 1 s
    names, data = run_cosim(
        controller,
        plant,
        step=step,
        output_interval=1.0,
        params=list(params),
        input_derivatives=input_derivatives,
        plant_input_derivatives=plant_input_derivatives,
    )
    position = Buses.of_plant(load_side(plant, "plant")).measured.position
    return agreement(names, data, *reference, position)
