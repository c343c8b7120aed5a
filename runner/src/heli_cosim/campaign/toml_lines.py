"""Where each key of a TOML file is written: the line scanner behind the
campaign file's error messages (tomllib gives values, not lines)."""

from __future__ import annotations

import re

from .spec import CampaignError

_SEGMENT = r"""(?:"(?:[^"\\]|\\.)*"|'[^']*'|[A-Za-z0-9_-]+)"""
_KEY = re.compile(rf"""\s*({_SEGMENT}(?:\s*\.\s*{_SEGMENT})*)\s*=""")
_HEADER = re.compile(r"""\s*\[\[?\s*([^\]]+?)\s*\]\]?\s*(#.*)?$""")


def _canonical(dotted: str) -> str:
    """`a."b.c" . d` -> `a.b.c.d` (quotes off; dots inside quotes kept)."""
    parts = re.findall(r'"((?:[^"\\]|\\.)*)"|\'([^\']*)\'|([A-Za-z0-9_-]+)', dotted)
    return ".".join(a or b or c for a, b, c in parts)


def key_lines(text: str) -> dict[str, int]:
    """Line numbers (1-based) of table headers and of the keys written at the
    start of a line, by their full dotted path (`parameters.controller.gamma_f`)."""
    lines: dict[str, int] = {}
    table = ""
    in_multiline: str | None = None
    for no, line in enumerate(text.splitlines(), start=1):
        if in_multiline is not None:
            if line.count(in_multiline) % 2 == 1:
                in_multiline = None
            continue
        h = _HEADER.match(line)
        if h and not line.lstrip().startswith("#"):
            table = _canonical(h.group(1))
            lines.setdefault(table, no)
            continue
        k = _KEY.match(line)
        if k:
            path = (table + "." if table else "") + _canonical(k.group(1))
            lines.setdefault(path, no)
            rest = line[k.end() :]
            for quote in ('"""', "'''"):
                if rest.count(quote) % 2 == 1:
                    in_multiline = quote
    return lines


class Where:
    """Error messages that point into the campaign file."""

    def __init__(self, path: str, text: str):
        self.path, self.lines = path, key_lines(text)

    def error(self, table: str, key: str | None, problem: str) -> CampaignError:
        full = table if key is None else f"{table}.{key}"
        no = self.lines.get(full)
        if no is None and key is not None:
            no = self.lines.get(table)
        where = f"{self.path}:{no}" if no is not None else self.path
        what = f"[{table}]" if key is None else f"[{table}] {key}"
        return CampaignError(f"{where}: {what}: {problem}")
