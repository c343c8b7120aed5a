"""SSP 1.0 for the runner: the controller and plant FMUs of an .ssp archive, the
parameter sets bound to its components (SystemStructureParameterValues,
`.ssv`), and standalone .ssv files, all as ``--set`` strings.

fmpy's SSP reader does the reading (and checks the SSD and each SSV against
the SSP 1.0 schemas); it does not apply the bindings itself, so this does:
a set bound to component C turns its parameter NAME into ``C.NAME=VALUE``.
The first set bound to a component is its default (as libcosim takes it).
"""

from __future__ import annotations

import os
import shutil
import tempfile
import zipfile
from dataclasses import dataclass, field
from typing import Any

from .connections import ROLES
from .errors import RunnerError


class SspError(RunnerError):
    exit_code = 2


@dataclass
class SspSystem:
    """The two FMUs of an SSP, extracted into `dir` (removed by `close`)."""

    path: str
    dir: str
    #: role -> path of the extracted FMU
    fmus: dict[str, str]
    #: set name -> its parameters as --set strings, over all components, in binding order
    sets: dict[str, list[str]] = field(default_factory=dict)

    @property
    def default_set(self) -> str | None:
        return next(iter(self.sets), None)

    def parameter_set(self, name: str | None) -> list[str]:
        """The --set strings of set `name` (None: the default set, if any)."""
        if name is None:
            name = self.default_set
            if name is None:
                return []
        if name not in self.sets:
            known = ", ".join(self.sets) or "none"
            raise SspError(f"{name}: {self.path} has no such parameter set (it has: {known})")
        return list(self.sets[name])

    def close(self) -> None:
        shutil.rmtree(self.dir, ignore_errors=True)

    def __enter__(self) -> SspSystem:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _specs(parameter_set: Any, prefix: str, where: str) -> list[str]:
    out = []
    for p in parameter_set.parameters:
        if p.value is None:
            raise SspError(f"{where}: parameter '{p.name}' has no value")
        out.append(f"{prefix}{p.name}={p.value}")
    return out


def load_ssp(path: str) -> SspSystem:
    """Read an SSP whose components are named `controller` and `plant`."""
    from fmpy.ssp.ssd import read_ssd

    if not os.path.isfile(path):
        raise SspError(f"{path}: no such file")
    try:
        ssd = read_ssd(path)
    except Exception as e:  # fmpy raises plain Exceptions (schema, zip, XML)
        raise SspError(f"{path}: cannot read the SSP: {e}") from None
    components = {c.name: c for c in ssd.system.elements}
    missing = [r for r in ROLES if r not in components]
    if missing:
        raise SspError(
            f"{path}: the system needs components named {' and '.join(ROLES)}; "
            f"it has {', '.join(components) or 'none'}"
        )
    tmp = tempfile.mkdtemp(prefix="heli-ssp-")
    system = SspSystem(path=path, dir=tmp, fmus={})
    try:
        with zipfile.ZipFile(path) as z:
            for role in ROLES:
                source = components[role].source
                if source is None or source not in z.namelist():
                    raise SspError(f"{path}: component {role} names source {source!r}, not in the archive")
                target = os.path.join(tmp, role, os.path.basename(source))
                os.makedirs(os.path.dirname(target), exist_ok=True)
                with z.open(source) as src, open(target, "wb") as dst:
                    shutil.copyfileobj(src, dst)
                system.fmus[role] = target
        for role in ROLES:
            for binding in components[role].parameterBindings:
                for ps in binding.parameterValues:
                    if ps.name is None:
                        raise SspError(f"{path}: a parameter set bound to {role} has no name")
                    where = f"{path}: parameter set {ps.name} ({binding.source or 'inline'})"
                    system.sets.setdefault(ps.name, []).extend(_specs(ps, role + ".", where))
    except BaseException:
        system.close()
        raise
    return system


def read_ssv(path: str) -> list[str]:
    """A standalone parameter set as --set strings; its names are --set names
    (``controller.NAME``, ``plant.NAME`` or bare)."""
    from fmpy.ssp.ssd import read_ssv as fmpy_read_ssv

    if not os.path.isfile(path):
        raise SspError(f"{path}: no such file")
    try:
        ps = fmpy_read_ssv(path)
    except Exception as e:
        raise SspError(f"{path}: not an SSP 1.0 parameter set: {e}") from None
    return _specs(ps, "", path)
