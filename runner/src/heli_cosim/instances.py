"""The FMUs of a setup instantiated (of either FMI version, through fmpy): an
`Instance` extracts, instantiates and cleans up one; `instance_pair` holds
both for a run."""

from __future__ import annotations

import shutil
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING

from .connections import Side
from .errors import RunnerError
from .fmi import FmuInstance, Interface
from .fmpy_instance import instantiate
from .fmu_log import FmuLog

if TYPE_CHECKING:
    from .intermediate import IntermediateCallback, Intermediates
    from .setup import Setup


def for_this_platform(member: str) -> bool:
    """Whether an archive member is one fmpy may load here: all but the
    binaries of other platforms (a fifth of the archive to unpack)."""
    import fmpy

    folders = member.split("/")
    return folders[0] != "binaries" or (len(folders) > 2 and folders[1] in (fmpy.platform, fmpy.platform_tuple))


class Instance:
    """An extracted and instantiated FMU of either FMI version; close() frees and cleans up.
    `log` holds the FMU's messages (printed too unless `echo_log` is off)."""

    def __init__(
        self,
        side: Side,
        interface: Interface,
        logging_on: bool = False,
        echo_log: bool = True,
        intermediate: IntermediateCallback | None = None,
    ):
        from fmpy import extract

        if side.path is None:
            raise RunnerError(f"{side.role}: no FMU path to load")
        cs = interface is Interface.CO_SIMULATION
        iface = side.md.coSimulation if cs else side.md.modelExchange
        if iface is None:
            raise RunnerError(f"{side.role} FMU {side.path} does not support {interface.fmi_name}")
        self.log = FmuLog(echo_log)
        self.dir = extract(side.path, include=for_this_platform)
        try:
            self.instance = instantiate(
                side.fmi_version, side.md, self.dir, interface, side.role, logging_on, self.log, intermediate
            )
        except Exception as e:
            self.log.close()
            shutil.rmtree(self.dir, ignore_errors=True)
            said = self.log.last_problem()  # the FMU's own reason (not echoed in a campaign)
            raise RunnerError(
                f"cannot load/instantiate {side.role} FMU {side.path} (FMI {side.fmi_version.value}): {e}"
                + (f"; the FMU said: {said}" if said else "")
            ) from e

    def close(self, terminate: bool) -> None:
        try:
            if terminate:
                try:
                    self.instance.terminate()
                except Exception:
                    pass
            try:
                self.instance.free()
            except Exception:
                pass
        finally:
            self.log.close()
            shutil.rmtree(self.dir, ignore_errors=True)


@contextmanager
def instance_pair(
    setup: Setup, interface: Interface, logging_on: bool = False, intermediate: Intermediates = (None, None)
) -> Iterator[tuple[FmuInstance, FmuInstance]]:
    """The controller and plant instances of `setup` for `interface`, both
    terminated and freed on exit, also when the second fails to load; each
    with its `intermediate` callback (FMI 3.0 Intermediate Update Mode)."""
    ci = Instance(setup.controller, interface, logging_on, intermediate=intermediate[0])
    pi = None
    try:
        pi = Instance(setup.plant, interface, logging_on, intermediate=intermediate[1])
        yield ci.instance, pi.instance
    finally:
        if pi is not None:
            pi.close(terminate=True)
        ci.close(terminate=True)
