"""The logger an FMU instance of either FMI version is created with."""

from __future__ import annotations

import contextlib
import logging
import threading
from collections.abc import Callable, Iterator
from ctypes import byref
from typing import Any

#: the FMUs' own messages, `[STATUS] text` at INFO (a command shows them even with --quiet)
logger = logging.getLogger(__name__)

#: fmi2Status / fmi3Status names, by value (the same in both versions)
STATUS_NAMES = ("OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING")

#: this thread's open `problems_during` blocks, each the list it fills
_listening = threading.local()


@contextlib.contextmanager
def problems_during() -> Iterator[list[str]]:
    """The messages FMUs log with a status other than OK while the block
    runs (in this thread, any instance), in order: what an FMU said of the
    call of it that raised."""
    heard: list[str] = []
    stack: list[list[str]] = _listening.__dict__.setdefault("stack", [])
    stack.append(heard)
    try:
        yield heard
    finally:
        stack.remove(heard)


class FmuLog:
    """The logger callback an instance is created with, of either FMI version:
    logs each message as fmpy's default logger prints it (unless `echo` is off)
    and keeps the last messages whose status is not OK, so that an error can
    say why. Each FmuLog has its own environment number, by which a message
    finds it.

    FMI 2.0: fmpy's C proxy that formats the variadic messages keeps ONE
    Python logger per process, so every instance gets the same logger function
    and its own componentEnvironment (messages of instances created elsewhere,
    without one, are printed as fmpy prints them).
    FMI 3.0: the messages are plain strings, no proxy; fmpy hands the FMU a
    NULL instanceEnvironment (FMU3Slave/FMU3Model.instantiate take none), so
    the environment number is bound into the instance's own callback instead."""

    KEEP = 20
    _by_env: dict[int, FmuLog] = {}
    _next_env = 1
    _fmi2_logger: Any = None

    def __init__(self, echo: bool = True):
        self.echo = echo
        self.problems: list[str] = []
        self.env = FmuLog._next_env
        FmuLog._next_env += 1
        FmuLog._by_env[self.env] = self
        self._fmi2_callbacks: Any = None

    def fmi2_callbacks(self) -> Any:
        """The fmi2CallbackFunctions for fmi2Instantiate (kept here: the FMU holds a pointer to them)."""
        if self._fmi2_callbacks is None:
            from fmpy import calloc, free
            from fmpy.fmi2 import (
                fmi2CallbackAllocateMemoryTYPE,
                fmi2CallbackFreeMemoryTYPE,
                fmi2CallbackFunctions,
                fmi2CallbackLoggerTYPE,
            )
            from fmpy.logging import addLoggerProxy

            if FmuLog._fmi2_logger is None:
                FmuLog._fmi2_logger = fmi2CallbackLoggerTYPE(FmuLog._fmi2_message)
            cb = fmi2CallbackFunctions()
            cb.logger = FmuLog._fmi2_logger
            cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
            cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
            cb.componentEnvironment = self.env
            addLoggerProxy(byref(cb))
            self._fmi2_callbacks = cb
        return self._fmi2_callbacks

    def fmi3_log_message(self) -> Callable[[Any, int, bytes, bytes], None]:
        """The fmi3LogMessageCallback(instanceEnvironment, status, category, message)
        for FMU3Slave/FMU3Model.instantiate(logMessage=...), which keeps it alive."""
        env = self.env

        def log_message(instance_environment: Any, status: int, category: bytes, message: bytes) -> None:
            FmuLog._route(env, status, message)

        return log_message

    @staticmethod
    def _fmi2_message(env: Any, instance_name: bytes, status: int, category: bytes, message: bytes) -> None:
        FmuLog._route(int(env or 0), status, message)

    @staticmethod
    def _route(env: int, status: int, message: bytes) -> None:
        log = FmuLog._by_env.get(env)
        label = STATUS_NAMES[status] if 0 <= status < len(STATUS_NAMES) else str(status)
        text = message.decode("utf-8", errors="replace")
        if log is None:
            print(f"[{label}] {text}")  # an instance fmpy created: as fmpy's own logger prints it
        elif log.echo:
            logger.info("[%s] %s", label, text)
        if log is not None and status != 0:
            log.problems = (log.problems + [text])[-log.KEEP :]
        if status != 0:
            for heard in getattr(_listening, "stack", ()):
                heard.append(text)

    def last_problem(self) -> str | None:
        """The last message logged with a status other than OK."""
        return self.problems[-1] if self.problems else None

    def close(self) -> None:
        """After fmi2FreeInstance / fmi3FreeInstance: the instance logs no more."""
        FmuLog._by_env.pop(self.env, None)
