"""Find import cycles between the modules of each Rust crate (`use crate::`,
`crate::x::` paths, `super::`) and of the runner package (relative imports).

    python3 scripts/import_cycles.py          # prints the graph's cycles, exit 1 if any
    python3 scripts/import_cycles.py --graph fmi-master --graph runner   # and those graphs, module by module

A module is a file: `src/a/b.rs` or `src/a/b/mod.rs` is `a::b`, and an import
of `crate::a::b::Item` counts as one of `a::b` (or of `a` if `a::b` is no
module). The runner's `from .x import y` and `from ..x import y` count the
same way.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
RUST_PATH = re.compile(r"\bcrate((?:::[a-z_][a-z0-9_]*)+)")
PY_IMPORT = re.compile(r"^\s*from\s+(\.+)([\w.]*)\s+import\s+(.+)$", re.M)


def rust_modules(src: Path) -> dict[str, Path]:
    modules: dict[str, Path] = {}
    for f in src.rglob("*.rs"):
        rel = f.relative_to(src).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "mod":
            parts.pop()
        if parts in (["lib"], ["main"]) or parts[:1] == ["bin"]:
            continue
        modules["::".join(parts)] = f
    return modules


def rust_graph(src: Path) -> dict[str, set[str]]:
    modules = rust_modules(src)
    graph: dict[str, set[str]] = {m: set() for m in modules}
    for name, f in modules.items():
        text = re.sub(r"//[^\n]*", "", f.read_text(encoding="utf-8"))
        # `mod tests` and other inline test modules are the module's own
        text = text.split("#[cfg(test)]")[0]
        for m in RUST_PATH.finditer(text):
            parts = m.group(1).strip(":").split("::")
            for k in range(len(parts), 0, -1):
                target = "::".join(parts[:k])
                if target in modules:
                    if target != name and not name.startswith(target + "::"):
                        graph[name].add(target)
                    break
    return graph


def python_graph(package: Path) -> dict[str, set[str]]:
    modules = {".".join(f.relative_to(package).with_suffix("").parts): f for f in package.rglob("*.py")}
    graph: dict[str, set[str]] = {m: set() for m in modules}
    for name, f in modules.items():
        package_path = name.split(".")[:-1]
        for m in PY_IMPORT.finditer(f.read_text(encoding="utf-8")):
            dots, path, names = m.group(1), m.group(2), m.group(3)
            base = package_path[: len(package_path) - (len(dots) - 1)]
            stem = base + (path.split(".") if path else [])
            for imported in names.split(","):
                item = imported.strip(" ()\\").split(" as ")[0].strip()
                # `from .pkg import module` imports that module; else the item
                # is a name of the module `stem` (or of its package's __init__)
                for target in (".".join(stem + [item]), ".".join(stem), ".".join(stem + ["__init__"])):
                    if target in modules:
                        if target != name:
                            graph[name].add(target)
                        break
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def main() -> int:
    import argparse

    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--graph", action="append", default=[], metavar="CRATE",
                    help="also print this crate's graph (a directory name, or runner)")
    args = ap.parse_args()
    sys.setrecursionlimit(10000)
    graphs: dict[str, dict[str, set[str]]] = {}
    for manifest in sorted(ROOT.glob("*/Cargo.toml")):
        src = manifest.parent / "src"
        if src.is_dir():
            graphs[manifest.parent.name] = rust_graph(src)
    graphs["runner (heli_cosim)"] = python_graph(ROOT / "runner" / "src" / "heli_cosim")
    for wanted in args.graph:
        owner = next((o for o in graphs if o == wanted or o.startswith(wanted + " ")), None)
        if owner is None:
            print(f"import_cycles: --graph {wanted}: no such crate or package (have: {', '.join(graphs)})")
            return 2
        print(f"{owner}:")
        for module in sorted(graphs[owner]):
            print(f"  {module} -> {', '.join(sorted(graphs[owner][module])) or '(nothing)'}")
    bad = 0
    for owner, graph in graphs.items():
        for component in cycles(graph):
            bad += 1
            print(f"{owner}: import cycle among {', '.join(component)}")
    edges = sum(len(v) for g in graphs.values() for v in g.values())
    print(f"import_cycles: {len(graphs)} crates and packages, {edges} imports between modules, {bad} cycles")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
