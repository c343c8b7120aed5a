"""The buses an FMU declares (the contract of the Rust crate `heli-bus`, which
build-fmu writes into each archive): FMI 3.0's
``terminalsAndIcons/terminalsAndIcons.xml``, and for FMI 2.0, which has no
terminals, the same file as ``resources/terminalsAndIcons.xml``. Read from an
archive (.fmu), an unpacked FMU directory, or the directory of a
modelDescription.xml, as fmpy reads the model description."""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
import zipfile
from collections.abc import Container, Sequence
from dataclasses import dataclass

from .errors import RunnerError
from .fmi import FmiVersion

#: where an archive of each version carries its terminals
ENTRIES = {
    FmiVersion.FMI3: "terminalsAndIcons/terminalsAndIcons.xml",
    FmiVersion.FMI2: "resources/terminalsAndIcons.xml",
}


def _read(path: str, entry: str) -> bytes | None:
    """`entry` of the FMU at `path` (archive, directory, or a directory's
    modelDescription.xml); None if it has none."""
    if zipfile.is_zipfile(path):
        with zipfile.ZipFile(path) as z:
            try:
                return z.read(entry)
            except KeyError:
                return None
    folder = path if os.path.isdir(path) else os.path.dirname(path)
    try:
        with open(os.path.join(folder, *entry.split("/")), "rb") as f:
            return f.read()
    except FileNotFoundError:
        return None


def read_terminals(path: str, version: FmiVersion, variables: Container[str], what: str) -> dict[str, tuple[str, ...]]:
    """Terminal name -> its member variables, in file order, of the FMU at
    `path`; a RunnerError naming `what` (e.g. "plant FMU x.fmu") if it has no
    terminals file, the file is no terminalsAndIcons.xml, or a member names
    none of `variables`."""
    entry = ENTRIES[version]
    data = _read(path, entry)
    if data is None:
        raise RunnerError(
            f"{what} has no {entry}: its buses to the other FMU are not declared (build-fmu writes them)"
        )
    try:
        root = ET.fromstring(data)
    except ET.ParseError as e:
        raise RunnerError(f"{what}: {entry} is not valid XML: {e}") from None
    if root.tag != "fmiTerminalsAndIcons":
        raise RunnerError(f"{what}: {entry} is not a terminalsAndIcons file (root <{root.tag}>)")
    terminals: dict[str, tuple[str, ...]] = {}
    for t in root.iterfind("Terminals/Terminal"):
        name = t.get("name", "")
        members = tuple(m.get("variableName", "") for m in t.iterfind("TerminalMemberVariable"))
        for m in members:
            if m not in variables:
                raise RunnerError(f"{what}: {entry}: terminal {name} has member {m!r}, which names no variable")
        terminals[name] = members
    return terminals


#: The measured state's layout on its bus (heli-bus's contract): position,
#: velocity, the rotation R row by row, the body rate.
MEASURED_LAYOUT = (("position", 3), ("velocity", 3), ("rotation", 9), ("rate", 3))


@dataclass(frozen=True)
class Measured:
    """The names of the measured state on its bus, part by part."""

    position: tuple[str, ...]
    velocity: tuple[str, ...]
    #: the rotation R, row by row
    rotation: tuple[str, ...]
    rate: tuple[str, ...]

    @classmethod
    def of(cls, members: Sequence[str], what: str) -> Measured:
        """The parts of the bus `members` (of `what`, for the message); a
        RunnerError if they are not the measured state's layout."""
        sizes = [n for _, n in MEASURED_LAYOUT]
        if len(members) != sum(sizes):
            layout = ", ".join(f"{part} ({n})" for part, n in MEASURED_LAYOUT)
            raise RunnerError(
                f"{what}: the measurement bus has {len(members)} members ({', '.join(members) or 'none'}), "
                f"not the measured state's {sum(sizes)}: {layout}"
            )
        parts, k = [], 0
        for n in sizes:
            parts.append(tuple(members[k : k + n]))
            k += n
        return cls(*parts)
