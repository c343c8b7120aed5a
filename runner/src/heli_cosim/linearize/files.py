"""A linearisation written as .npz and .mat."""

from __future__ import annotations

import numpy as np

from .plant import Linearization


def write_matrices(lin: Linearization, npz: str | None, mat: str | None, extra: dict[str, np.ndarray]) -> None:
    arrays = {**lin.arrays(), **extra}
    if npz:
        np.savez(npz, **arrays)  # type: ignore[arg-type]
    if mat:
        from scipy.io import savemat

        savemat(mat, {k: (v.astype(object) if v.dtype.kind == "U" else v) for k, v in arrays.items()})
