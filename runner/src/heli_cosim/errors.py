"""The runner's errors: what the CLI prints as a message, and its exit code."""

from __future__ import annotations

from collections.abc import Sequence


class RunnerError(Exception):
    """An error the CLI reports as a message with an exit code. Its message
    names no command-line option: `about` says which input of the call it is
    about (a keyword, e.g. "resume"), and a command names the option it took
    that input from (cli.common.option)."""

    exit_code = 1
    about: str | None = None

    def __init__(self, *args: object, about: str | None = None):
        super().__init__(*args)
        if about is not None:
            self.about = about


class MissingVariablesError(RunnerError):
    """The plant/controller pair lacks variables the closed loop needs."""

    exit_code = 2

    def __init__(self, missing: Sequence[tuple[str, str, str]]):
        self.missing = list(missing)
        lines = ["cannot close the loop; missing variable(s):"]
        for role, name, why in self.missing:
            lines.append(f"  {role} needs '{name}': {why}")
        super().__init__("\n".join(lines))


class ParameterError(RunnerError):
    exit_code = 2
