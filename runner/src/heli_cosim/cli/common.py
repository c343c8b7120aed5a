"""What every console script shares: how it ends on an error, and where the
library's messages go."""

from __future__ import annotations

import argparse
import contextlib
import logging
import os
import sys
import warnings
from collections.abc import Callable, Iterator
from typing import TextIO

from .. import fmu_log
from ..errors import RunnerError

INTERRUPTED = 130


def positive(text: str) -> float:
    """An option's number, > 0 (infinity too: no limit)."""
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not x > 0:  # NaN too
        raise argparse.ArgumentTypeError(f"{text} is not > 0")
    return x


def _directory(path: str) -> str:
    """An `--out` value: a directory, or no file yet (`make_out` makes it)."""
    if os.path.exists(path) and not os.path.isdir(path):
        raise argparse.ArgumentTypeError(f"{path} exists and is not a directory")
    return path


def add_out(p: argparse.ArgumentParser, default: str | None = "results") -> None:
    """`--out DIR`: where a command writes its files (required without a default)."""
    if default is None:
        p.add_argument("--out", required=True, type=_directory, help="output directory")
    else:
        p.add_argument("--out", default=default, type=_directory, help="output directory (default: %(default)s/)")


def make_out(path: str) -> None:
    """The `--out` directory made, before a command flies anything; a
    RunnerError naming the option if it cannot be."""
    try:
        os.makedirs(path, exist_ok=True)
    except OSError as e:
        raise RunnerError(f"--out: cannot make the directory {path}: {e.strerror or e}") from None


def add_set(p: argparse.ArgumentParser, help: str) -> None:
    """`--set NAME=VALUE`, repeatable, into `params`."""
    p.add_argument("--set", dest="params", action="append", default=[], metavar="NAME=VALUE", help=help)


def add_master(p: argparse.ArgumentParser) -> None:
    """`--master`: who steps the closed loop (the runs are the same bit for bit)."""
    p.add_argument(
        "--master", choices=["native", "fmpy"], default="native",
        help="native: the loop in Rust (heli_cosim_native) on fmpy's instances, no Python per step; fmpy: the "
        "runner's Python over fmpy's calls, the reference (default: %(default)s)",
    )


def add_quiet(p: argparse.ArgumentParser) -> None:
    p.add_argument("--quiet", action="store_true", help="print errors only")


def say_unless(quiet: bool) -> Callable[..., None]:
    """The command's own lines: `print`, or nothing with --quiet."""
    return (lambda *a, **k: None) if quiet else print


def show_warnings() -> None:
    """A library warning (warnings.warn) reads `warning: message` on stderr."""

    def show(
        message: Warning | str,
        category: type[Warning],
        filename: str,
        lineno: int,
        file: TextIO | None = None,
        line: str | None = None,
    ) -> None:
        print(f"warning: {message}", file=sys.stderr)

    warnings.showwarning = show


def configure_logging(quiet: bool) -> None:
    """The library logs through `logging` (logger `heli_cosim`); a command
    shows its INFO lines on stdout as they are (with `quiet` only the FMUs'
    own messages), warnings and errors on stderr."""
    root = logging.getLogger("heli_cosim")
    root.handlers.clear()
    root.propagate = False
    root.setLevel(logging.WARNING if quiet else logging.INFO)
    info = _Stream("stdout")
    info.addFilter(lambda r: r.levelno < logging.WARNING)
    info.setFormatter(logging.Formatter("%(message)s"))
    problems = _Stream("stderr")
    problems.setLevel(logging.WARNING)
    problems.setFormatter(_Lowercase("%(levelname)s: %(message)s"))
    root.addHandler(info)
    root.addHandler(problems)
    fmu_log.logger.setLevel(logging.INFO)  # the FMU's own reasons, --quiet or not


class _Stream(logging.StreamHandler):
    """To whatever sys.stdout / sys.stderr is when a record comes (a redirect,
    a test's capture), as `print` writes, not the stream of when the command began."""

    def __init__(self, name: str):
        self.name_of_stream = name
        super().__init__()

    @property
    def stream(self) -> TextIO:
        stream: TextIO = getattr(sys, self.name_of_stream)
        return stream

    @stream.setter
    def stream(self, value: TextIO) -> None:
        pass


class _Lowercase(logging.Formatter):
    """`warning: ...`, `error: ...`, as the commands' own messages read."""

    def format(self, record: logging.LogRecord) -> str:
        return super().format(record).replace(record.levelname, record.levelname.lower(), 1)


def run(prog: str, body: Callable[[], int], interrupted: Callable[[], str] | None = None) -> int:
    """`body()`'s exit code; a RunnerError becomes `prog: error: message` on
    stderr and its exit code, Ctrl-C `prog: interrupted` (and what
    `interrupted()` adds) and 130."""
    try:
        return body()
    except RunnerError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return e.exit_code
    except KeyboardInterrupt:
        more = interrupted() if interrupted is not None else ""
        print(f"{prog}: interrupted{'; ' + more if more else ''}", file=sys.stderr)
        return INTERRUPTED


@contextlib.contextmanager
def option(flag: str, sep: str = ": ", about: str | None = None) -> Iterator[None]:
    """A RunnerError raised inside names `flag` first (`--plant: ...`; with
    `sep` " ", `--ssp x.ssp: no such file` for the library's `x.ssp: no such
    file`): the library names the FMU or file, the command the option that
    gave it. With `about`, only an error about that input (RunnerError.about)."""
    try:
        yield
    except RunnerError as e:
        if about is None or e.about == about:
            e.args = (f"{flag}{sep}{e}", *e.args[1:])
        raise
