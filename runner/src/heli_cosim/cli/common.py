"""What every console script shares: how it ends on an error, and where the
library's messages go."""

from __future__ import annotations

import logging
import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager

from ..errors import RunnerError

INTERRUPTED = 130


def configure_logging(quiet: bool) -> None:
    """The library logs through `logging` (logger `heli_cosim`); a command
    shows its INFO lines on stdout as they are, warnings and errors on stderr."""
    root = logging.getLogger("heli_cosim")
    root.handlers.clear()
    root.propagate = False
    root.setLevel(logging.WARNING if quiet else logging.INFO)
    info = logging.StreamHandler(sys.stdout)
    info.addFilter(lambda r: r.levelno < logging.WARNING)
    info.setFormatter(logging.Formatter("%(message)s"))
    problems = logging.StreamHandler(sys.stderr)
    problems.setLevel(logging.WARNING)
    problems.setFormatter(_Lowercase("%(levelname)s: %(message)s"))
    root.addHandler(info)
    root.addHandler(problems)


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


@contextmanager
def option(flag: str) -> Iterator[None]:
    """A RunnerError raised inside names `flag` first (`--plant: ...`): the
    library names the FMU or file, the command the option that gave it."""
    try:
        yield
    except RunnerError as e:
        e.args = (f"{flag}: {e}", *e.args[1:])
        raise
