"""The result table both loops fill: a row per recorded time, t then every
real output of the controller, then of the plant (`Setup.names`)."""

from __future__ import annotations

import numpy as np


class Recorder:
    """Preallocated result table: t, controller outputs, plant outputs; the
    rows recorded are the table (`result`), the others never read."""

    def __init__(self, names: list[str], n_rows: int):
        self.names = names
        self.data = np.empty((n_rows, len(names)))
        self.n = 0

    def record(self, t: float, yc: np.ndarray, yp: np.ndarray) -> None:
        row = self.data[self.n]
        row[0] = t
        nc = len(yc)
        row[1 : 1 + nc] = yc
        row[1 + nc : 1 + nc + len(yp)] = yp
        self.n += 1

    def result(self) -> tuple[list[str], np.ndarray]:
        """The names and the rows recorded (the table itself once every row is: a run's recorder is its own)."""
        return self.names, self.data if self.n == len(self.data) else self.data[: self.n].copy()
