"""The emulated board and the host's end of its link: QEMU's MPS2 AN500
(Cortex-M7) started on the firmware, two FIFOs the firmware opens through
semihosting (`to_board`, `from_board`), and the frames of
heli-firmware/src/link.rs over them (docs/firmware.md has the table).

Nothing here waits without a deadline: a board that dies, stops answering
or answers out of protocol is a `BoardError` naming what it said last (its
stderr, where it reports panics and faults), and the emulator is ended.
"""

from __future__ import annotations

import errno
import os
import select
import shutil
import struct
import subprocess
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import RunnerError
from .elf import Firmware, read_firmware

MAGIC = b"heli-pil"
VERSION = 1
MAX_PAYLOAD = 1024
HEADER = struct.Struct("<4sI")

HELLO, PARAMETERS, READY = b"HELO", b"PARM", b"OKAY"
TICK, OUTPUTS, DONE, STATS, FAIL = b"TICK", b"OUTS", b"DONE", b"STAT", b"FAIL"
#: TICK's flag: step the internal states first
STEP_FIRST = 1
#: the markers the instruction counter counts between
STEP_BEGIN, STEP_END = "pil_step_begin", "pil_step_end"

#: QEMU's machine and core: the MPS2 FPGA board with the AN500 image, a Cortex-M7 with its double-precision FPU
MACHINE = ("-M", "mps2-an500", "-cpu", "cortex-m7")


class BoardError(RunnerError):
    """The board died, stopped answering, or broke the protocol."""


@dataclass(frozen=True)
class Hello:
    """What the board says it is: its input and output names (the order of
    its frames) and the firmware's name."""

    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    firmware: str


@dataclass(frozen=True)
class BoardStats:
    """What the board reports at the end, and what the counter counted."""

    stack_used: int
    stack_size: int
    ticks: int
    #: instructions of each TICK between the markers (None without the counter)
    instructions: np.ndarray | None


class Board:
    """QEMU on `firmware` with the link open and HELO read; with `plugin`
    (libpil_insn_count.so) counting each TICK's instructions. `timeout`
    bounds every wait for a reply, `boot_timeout` the first."""

    def __init__(
        self,
        firmware: str | Path,
        plugin: str | Path | None = None,
        qemu: str = "qemu-system-arm",
        timeout: float = 5.0,
        boot_timeout: float = 30.0,
    ):
        self.image: Firmware = read_firmware(firmware)
        if shutil.which(qemu) is None:
            raise RunnerError(f"{qemu} not found (scripts/setup.sh installs Debian's qemu-system-arm)")
        if plugin is not None and not Path(plugin).is_file():
            raise RunnerError(
                f"no instruction counter {plugin} (scripts/build-firmware.sh builds it)"
            )
        self.timeout = timeout
        self.dir = Path(tempfile.mkdtemp(prefix="heli-pil-"))
        self.proc: subprocess.Popen[bytes] | None = None
        self.reader = self.writer = -1
        self.counts = self.dir / "steps.u32" if plugin is not None else None
        self._buffer = bytearray()
        try:
            for fifo in ("to_board", "from_board"):
                os.mkfifo(self.dir / fifo)
            cmd = [qemu, *MACHINE, "-nographic", "-monitor", "none", "-serial", "none",
                   "-semihosting-config", "enable=on,target=native", "-kernel", str(Path(firmware).resolve())]
            if plugin is not None:
                begin, end = self.image.address(STEP_BEGIN), self.image.address(STEP_END)
                cmd += ["-plugin", f"{Path(plugin).resolve()},begin={begin:#x},end={end:#x},out={self.counts}"]
            self.log = open(self.dir / "board.log", "wb")
            self.proc = subprocess.Popen(cmd, cwd=self.dir, stdin=subprocess.DEVNULL, stdout=self.log,
                                         stderr=subprocess.STDOUT)
            self.reader = os.open(self.dir / "from_board", os.O_RDONLY | os.O_NONBLOCK)
            self._open_writer(time.monotonic() + boot_timeout)
            self.hello = self._hello(boot_timeout)
        except BaseException:
            self.close()
            raise

    # -- the frames ---------------------------------------------------------

    def request(self, tag: bytes, payload: bytes = b"") -> tuple[bytes, bytes]:
        """Send a request, return the reply's (tag, payload), each within `timeout`."""
        self._write(HEADER.pack(tag, len(payload)) + payload)
        return self._receive(self.timeout)

    def parameters(self, t0: float, block: bytes) -> None:
        """PARM: the controller at `t0` with the parameter block; FAIL is the controller's refusal."""
        tag, payload = self.request(PARAMETERS, struct.pack("<d", t0) + block)
        if tag == FAIL:
            raise RunnerError(f"the board refused the parameters: {payload.decode('utf-8', 'replace')}")
        self._expect(tag, READY, payload)

    def finish(self) -> BoardStats:
        """DONE: the board's report, then the emulator's exit and the counter's file."""
        tag, payload = self.request(DONE)
        self._expect(tag, STATS, payload)
        used, size, ticks = struct.unpack("<III", payload[:12])
        assert self.proc is not None
        try:
            status = self.proc.wait(self.timeout)
        except subprocess.TimeoutExpired:
            raise self.error("the board did not exit after DONE") from None
        if status != 0:
            raise self.error(f"the board exited with status {status} after DONE")
        instructions = None
        if self.counts is not None:
            if not self.counts.exists():
                raise self.error("the instruction counter wrote no counts")
            instructions = np.fromfile(self.counts, dtype="<u4")
            if len(instructions) != ticks:
                raise self.error(f"the instruction counter saw {len(instructions)} steps, the board {ticks}")
        return BoardStats(used, size, ticks, instructions)

    def _hello(self, timeout: float) -> Hello:
        tag, payload = self._receive(timeout)
        self._expect(tag, HELLO, payload)
        if payload[:8] != MAGIC:
            raise self.error("the firmware's HELO is not a heli PIL board's")
        version, n_in, n_out = struct.unpack_from("<III", payload, 8)
        if version != VERSION:
            raise self.error(f"the firmware speaks link version {version}, this host {VERSION}")
        names = payload[20:].split(b"\0")
        if len(names) < n_in + n_out + 1:
            raise self.error("the firmware's HELO is cut short")
        text = [n.decode("utf-8", "replace") for n in names]
        return Hello(tuple(text[:n_in]), tuple(text[n_in : n_in + n_out]), text[n_in + n_out])

    def _expect(self, tag: bytes, wanted: bytes, payload: bytes) -> None:
        if tag == wanted:
            return
        if tag == FAIL:
            raise self.error(f"the board failed: {payload.decode('utf-8', 'replace')}")
        raise self.error(f"protocol error: the board answered {tag!r} where {wanted!r} was due")

    # -- the FIFOs, with deadlines --------------------------------------------

    def _open_writer(self, deadline: float) -> None:
        """`to_board` for writing, once the firmware has opened it for reading."""
        while True:
            try:
                self.writer = os.open(self.dir / "to_board", os.O_WRONLY | os.O_NONBLOCK)
                return
            except OSError as e:
                if e.errno != errno.ENXIO:
                    raise
            self._check_alive("booting")
            if time.monotonic() > deadline:
                raise self.error("the board did not open its link")
            time.sleep(0.005)

    def _write(self, data: bytes) -> None:
        seconds = self.timeout
        deadline = time.monotonic() + seconds
        view = memoryview(data)
        while view:
            try:
                n = os.write(self.writer, view)
                view = view[n:]
                continue
            except BlockingIOError:
                pass
            except BrokenPipeError:
                raise self.error("the board closed its link") from None
            self._wait(self.writer, select.POLLOUT, deadline, seconds)

    def _receive(self, seconds: float) -> tuple[bytes, bytes]:
        deadline = time.monotonic() + seconds
        header = self._read(HEADER.size, deadline, seconds)
        tag, length = HEADER.unpack(header)
        if length > MAX_PAYLOAD:
            raise self.error(f"protocol error: a reply {tag!r} of {length} bytes")
        return tag, self._read(length, deadline, seconds)

    def _read(self, n: int, deadline: float, seconds: float) -> bytes:
        buf = self._buffer
        while len(buf) < n:
            try:
                chunk = os.read(self.reader, 65536)
            except BlockingIOError:
                self._wait(self.reader, select.POLLIN, deadline, seconds)
                continue
            if not chunk:
                # end of file: the board's end is closed (it exited), or
                # not yet opened (booting)
                self._check_alive("answering")
                self._wait(self.reader, select.POLLIN, deadline, seconds)
                continue
            buf += chunk
        out = bytes(buf[:n])
        del buf[:n]
        return out

    def _wait(self, fd: int, event: int, deadline: float, seconds: float) -> None:
        """Until `fd` is ready for `event` (by `deadline`, `seconds` after the
        wait began), in slices that check the board is alive."""
        poller = select.poll()
        poller.register(fd, event)
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                raise self.error(f"the board stopped answering: no reply within {seconds:g} s")
            ready = poller.poll(min(left, 0.05) * 1000)
            if any(ev & (event | select.POLLERR) for _, ev in ready):
                return
            self._check_alive("answering")
            if ready:
                # POLLHUP only: no writer (yet); do not spin
                time.sleep(0.001)

    def _check_alive(self, doing: str) -> None:
        if self.proc is not None and self.proc.poll() is not None:
            raise self.error(f"the board exited with status {self.proc.returncode} while {doing}")

    # -- the end ------------------------------------------------------------------

    def said(self) -> str:
        """The board's (and QEMU's) last lines."""
        try:
            self.log.flush()
            lines = (self.dir / "board.log").read_text("utf-8", "replace").strip().splitlines()
        except (OSError, AttributeError):
            return ""
        return "; ".join(lines[-5:])

    def error(self, what: str) -> BoardError:
        """`what` with the board's last lines; the emulator is ended."""
        said = self.said()
        self.close()
        return BoardError(f"{what}" + (f"; it said: {said}" if said else ""))

    def close(self) -> None:
        """End the emulator if it runs, close the link, remove the FIFOs."""
        if self.proc is not None and self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()
        for fd in (self.reader, self.writer):
            if fd >= 0:
                os.close(fd)
        self.reader = self.writer = -1
        log = getattr(self, "log", None)
        if log is not None and not log.closed:
            log.close()
        shutil.rmtree(self.dir, ignore_errors=True)
