"""heli-pil's host side without QEMU: the firmware ELF reader on a file made
here, the link against fake boards (Python scripts in QEMU's place that speak,
break or leave the protocol), the board as the controller instance, and the
bound. tests/python/test_pil.py flies the real firmware (one name a file across both test folders)."""

from __future__ import annotations

import os
import stat
import struct
import sys
import tempfile
import time
from pathlib import Path

import pytest

from heli_cosim.errors import RunnerError
from heli_cosim.pil.bound import filter_l1, transcendental_bound
from heli_cosim.pil.elf import read_firmware
from heli_cosim.pil.instance import BoardInstance
from heli_cosim.pil.link import Board, BoardError


def elf32_arm(symbols: dict[str, int], machine: int = 40, code: int = 100, bss: int = 64) -> bytes:
    """A minimal ELF32 little-endian file: .text (`code` bytes), .bss (`bss`), a symbol table."""
    names = b"\0.text\0.bss\0.symtab\0.strtab\0.shstrtab\0"
    strtab = b"\0" + b"".join(n.encode() + b"\0" for n in symbols)
    syms = [b"\0" * 16]
    at = 1
    for name, value in symbols.items():
        syms.append(struct.pack("<IIIBBH", at, value, 4, 0x12, 0, 1))
        at += len(name) + 1
    symtab = b"".join(syms)
    body = b"\0" * code + symtab + strtab + names
    offsets = [52, 52 + code, 52 + code + len(symtab), 52 + code + len(symtab) + len(strtab)]
    shoff = 52 + len(body)

    def section(name: int, kind: int, flags: int, addr: int, offset: int, size: int, link: int = 0) -> bytes:
        return struct.pack("<IIIIIIIIII", name, kind, flags, addr, offset, size, link, 0, 4, 16 if kind == 2 else 0)

    sections = [
        b"\0" * 40,
        section(1, 1, 0x6, 0, offsets[0], code),  # .text: ALLOC | EXEC
        section(7, 8, 0x3, 0x20000000, offsets[1], bss),  # .bss: ALLOC | WRITE, NOBITS
        section(12, 2, 0, 0, offsets[1], len(symtab), link=4),
        section(20, 3, 0, 0, offsets[2], len(strtab)),
        section(28, 3, 0, 0, offsets[3], len(names)),
    ]
    header = b"\x7fELF" + bytes([1, 1, 1]) + b"\0" * 9
    header += struct.pack("<HHIIIIIHHHHHH", 2, machine, 1, 0, 0, shoff, 0, 52, 0, 0, 40, len(sections), 5)
    return header + body + b"".join(sections)


MARKERS = {"pil_step_begin": 0x1001, "pil_step_end": 0x1011}


@pytest.fixture
def firmware(tmp_path) -> Path:
    path = tmp_path / "firmware.elf"
    path.write_bytes(elf32_arm(MARKERS))
    return path


def test_the_elf_reader_finds_symbols_and_the_link_map(firmware, tmp_path):
    image = read_firmware(firmware)
    assert image.address("pil_step_begin") == 0x1001 and image.address("pil_step_end") == 0x1011
    assert image.flash == 100 and image.static_ram == 64
    with pytest.raises(RunnerError, match="has no symbol main"):
        image.address("main")
    for data, says in (
        (b"MZ not an elf", "is not an ELF file"),
        (b"\x7fELF" + bytes([2, 1]) + b"\0" * 60, "is not a 32-bit little-endian ELF file"),
        (elf32_arm(MARKERS, machine=62), "for machine 62, not Arm"),
        (elf32_arm(MARKERS)[:200], "truncated"),
    ):
        bad = tmp_path / "bad"
        bad.write_bytes(data)
        with pytest.raises(RunnerError, match=says):
            read_firmware(bad)


#: A board in QEMU's place: it opens the link's FIFOs as the firmware does
#: and then behaves as MODE says.
FAKE = """#!{python}
import struct, sys, time
MODE = {mode!r}
if MODE == "exits":
    print("the fake board gives up", flush=True)
    sys.exit(3)
requests = open("to_board", "rb", buffering=0)
replies = open("from_board", "wb", buffering=0)
def send(tag, payload=b""):
    replies.write(struct.pack("<4sI", tag, len(payload)) + payload)
if MODE == "silent":
    time.sleep(60)
version = 2 if MODE == "version2" else 1
names = b"p_x\\0T_m\\0fake board\\0"
send(b"HELO", b"heli-pil" + struct.pack("<III", version, 1, 1) + names)
header = requests.read(8)
tag, n = struct.unpack("<4sI", header)
requests.read(n)
if MODE == "wrong-reply":
    send(b"OUTS", b"\\0" * 8)
elif MODE == "refuses":
    send(b"FAIL", b"parameter m = -1 is invalid: must be > 0")
else:
    send(b"OKAY")
time.sleep(60)
"""


def fake_qemu(tmp_path: Path, mode: str) -> str:
    path = tmp_path / f"qemu-{mode}"
    path.write_text(FAKE.format(python=sys.executable, mode=mode))
    path.chmod(path.stat().st_mode | stat.S_IXUSR)
    return str(path)


def test_a_board_that_speaks_the_link_is_read(firmware, tmp_path):
    board = Board(firmware, qemu=fake_qemu(tmp_path, "ok"), timeout=2, boot_timeout=10)
    try:
        assert board.hello.inputs == ("p_x",) and board.hello.outputs == ("T_m",)
        assert board.hello.firmware == "fake board"
        board.parameters(0.0, b"")
    finally:
        board.close()
    assert board.proc is not None and board.proc.poll() is not None
    assert not board.dir.exists()


@pytest.mark.parametrize(
    "mode, says",
    [
        ("version2", "the firmware speaks link version 2, this host 1"),
        ("exits", "the board exited with status 3 while booting; it said: the fake board gives up"),
        ("silent", "the board stopped answering: no reply within 1 s"),
    ],
)
def test_a_board_that_breaks_the_link_at_boot_is_an_error_and_ended(firmware, tmp_path, monkeypatch, mode, says):
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    began = time.monotonic()
    with pytest.raises(BoardError) as raised:
        Board(firmware, qemu=fake_qemu(tmp_path, mode), timeout=1, boot_timeout=1)
    assert says in str(raised.value)
    assert time.monotonic() - began < 15
    assert not list(tmp_path.glob("heli-pil-*")), "the link's directory is removed"
    assert not _running(tmp_path / f"qemu-{mode}"), "the fake board is ended"


def _running(program: Path) -> bool:
    """Whether a process runs `program` (by its command line in /proc)."""
    for cmdline in Path("/proc").glob("[0-9]*/cmdline"):
        try:
            if str(program).encode() in cmdline.read_bytes():
                return True
        except OSError:
            pass
    return False


def test_a_wrong_reply_is_a_protocol_error_and_a_refusal_the_boards_reason(firmware, tmp_path):
    board = Board(firmware, qemu=fake_qemu(tmp_path, "wrong-reply"), timeout=2, boot_timeout=10)
    with pytest.raises(BoardError, match=r"protocol error: the board answered b'OUTS' where b'OKAY' was due"):
        board.parameters(0.0, b"")
    assert board.proc is not None and board.proc.poll() is not None
    board = Board(firmware, qemu=fake_qemu(tmp_path, "refuses"), timeout=2, boot_timeout=10)
    try:
        with pytest.raises(RunnerError, match="the board refused the parameters: parameter m = -1 is invalid"):
            board.parameters(0.0, b"")
    finally:
        board.close()


def test_no_qemu_and_no_counter_are_said(firmware, tmp_path):
    with pytest.raises(RunnerError, match="no-such-qemu not found"):
        Board(firmware, qemu="no-such-qemu")
    with pytest.raises(RunnerError, match="no instruction counter"):
        Board(firmware, plugin=tmp_path / "missing.so", qemu=fake_qemu(tmp_path, "ok"))


def test_the_board_must_carry_the_controller_fmus_variables(firmware, tmp_path, sides):
    """The fake board has p_x and T_m only: not the firmware of this controller."""
    controller, _ = sides
    board = Board(firmware, qemu=fake_qemu(tmp_path, "ok"), timeout=2, boot_timeout=10)
    try:
        with pytest.raises(RunnerError, match="has no output T_t of"):
            BoardInstance(board, controller, os.devnull)
    finally:
        board.close()


def test_the_bound_is_zero_without_the_papers_reference_and_grows_with_the_gains():
    gains = dict(
        l_p=0.5, k_p=1.0, alpha_p=1.0, beta_p=4.0, k_R=8.0, k_omega=8.0, gamma_f=0.02, eps_f=0.02,
        kappa_f_x=2.0, kappa_f_y=2.0, kappa_f_z=2.0, filter_omega=40.0, filter_zeta=0.9, m=8.2, J_x=0.18,
        J_y=0.34, J_z=0.28, g=9.81, h_m=0.235, l_t=0.91, L_b=54.0, M_a=54.0, C_m=0.002785,
    )
    thrust = (47.0, 111.0)
    for reference in (0, 2):
        assert set(transcendental_bound(gains, reference, 60.0, thrust).values()) == {0.0}
    paper = transcendental_bound(gains, 1, 60.0, thrust)
    assert all(v > 0 for v in paper.values())
    steeper = transcendental_bound({**gains, "eps_f": 0.01}, 1, 60.0, thrust)
    assert all(steeper[a] > paper[a] for a in ("T_m", "T_t", "a_s", "b_s"))
    # the filter's L1 norms: x1's is its DC gain to 0.3 % (ζ = 0.9 barely overshoots)
    l1, l2, l3 = filter_l1(40.0, 0.9)
    assert 1.0 < l1 < 1.004 and 30 < l2 < 33 and 3600 < l3 < 3800
