"""What the PIL host reads of the firmware's ELF file: that it is one for a
32-bit Arm core, the addresses of its symbols (the instruction counter's
markers) and its link map's flash and RAM (the sections it loads)."""

from __future__ import annotations

import struct
from dataclasses import dataclass
from pathlib import Path

from ..errors import RunnerError

#: e_machine of Arm
EM_ARM = 40
#: section flags: occupies memory at run time, writable
SHF_WRITE, SHF_ALLOC = 0x1, 0x2
#: section types: symbol table, no bits in the file (.bss)
SHT_SYMTAB, SHT_NOBITS = 2, 8


@dataclass(frozen=True)
class Section:
    name: str
    kind: int
    flags: int
    address: int
    size: int


@dataclass(frozen=True)
class Firmware:
    """The firmware file: its sections and its symbols' values by name."""

    path: Path
    sections: tuple[Section, ...]
    symbols: dict[str, int]

    @property
    def flash(self) -> int:
        """Bytes in flash: every loaded section with contents (code, constants, .data's image)."""
        return sum(s.size for s in self.sections if s.flags & SHF_ALLOC and s.kind != SHT_NOBITS)

    @property
    def static_ram(self) -> int:
        """Bytes of RAM the image takes before the stack: .data, .bss, .uninit."""
        return sum(s.size for s in self.sections if s.flags & SHF_ALLOC and s.flags & SHF_WRITE)

    def address(self, name: str) -> int:
        """The value of symbol `name` (a Thumb function's has bit 0 set)."""
        try:
            return self.symbols[name]
        except KeyError:
            raise RunnerError(f"{self.path} has no symbol {name} (not the heli firmware?)", about="firmware") from None


def read_firmware(path: str | Path) -> Firmware:
    """The ELF file `path` of a 32-bit little-endian Arm firmware; an error
    that names the file for anything else."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as e:
        raise RunnerError(f"{path}: cannot read it: {e.strerror}", about="firmware") from None
    if data[:4] != b"\x7fELF":
        raise RunnerError(f"{path} is not an ELF file (no firmware)", about="firmware")
    if data[4] != 1 or data[5] != 1:
        raise RunnerError(f"{path} is not a 32-bit little-endian ELF file (not a Cortex-M firmware)", about="firmware")
    try:
        return _parse(path, data)
    except struct.error:
        raise RunnerError(f"{path} is a truncated ELF file", about="firmware") from None


def _parse(path: Path, data: bytes) -> Firmware:
    (machine,) = struct.unpack_from("<H", data, 18)
    if machine != EM_ARM:
        raise RunnerError(
            f"{path} is an ELF file for machine {machine}, not Arm (not a Cortex-M firmware)", about="firmware"
        )
    shoff, = struct.unpack_from("<I", data, 32)
    shentsize, shnum, shstrndx = struct.unpack_from("<HHH", data, 46)
    headers = [struct.unpack_from("<IIIIIIIIII", data, shoff + i * shentsize) for i in range(shnum)]
    names_at = headers[shstrndx][4]

    def string(table_offset: int, at: int) -> str:
        end = data.index(b"\0", table_offset + at)
        return data[table_offset + at : end].decode("utf-8", "replace")

    sections = tuple(
        Section(string(names_at, h[0]), h[1], h[2], h[3], h[5]) for h in headers
    )
    symbols: dict[str, int] = {}
    for h in headers:
        if h[1] != SHT_SYMTAB:
            continue
        strings_at = headers[h[6]][4]
        for k in range(h[5] // 16):
            name, value = struct.unpack_from("<II", data, h[4] + 16 * k)
            if name:
                symbols.setdefault(string(strings_at, name), value)
    return Firmware(path, sections, symbols)
