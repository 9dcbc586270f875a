"""The package's modules import each other without circles (lazy imports inside functions included), and
only the binding imports ctypes: binding -> match -> ... -> league -> cli, as docs/core.md describes."""

import ast
import pkgutil
from pathlib import Path

import tpot

ROOT = Path(tpot.__file__).resolve().parent


def modules() -> dict[str, Path]:
    out = {"tpot": ROOT / "__init__.py"}
    for info in pkgutil.walk_packages([str(ROOT)], prefix="tpot."):
        rel = info.name.split(".")[1:]
        path = ROOT.joinpath(*rel)
        source = path / "__init__.py" if info.ispkg else path.with_suffix(".py")
        if source.is_file():                  # not the core library (libtpot_core.so)
            out[info.name] = source
    return out


def imports_of(name: str, path: Path, known) -> set[str]:
    """The tpot modules that module `name` imports anywhere in its source."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(parts + ([base] if base else []))
            # `from . import x` imports the module x when there is one, else a name of the package
            targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in known else base for a in node.names]
        else:
            continue
        for t in targets:
            while t and t not in known:
                t = t.rpartition(".")[0]
            if t and t != name:
                found.add(t)
    return found


def test_no_import_circles_in_tpot():
    mods = modules()
    graph = {name: imports_of(name, path, mods) for name, path in mods.items()}
    # a package's __init__ re-exporting its modules is not a circle through them
    for name in graph:
        graph[name] = {t for t in graph[name] if not (name.startswith(t + ".") and mods[t].name == "__init__.py")}
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(n):
        state[n] = 1
        stack.append(n)
        for m in sorted(graph[n]):
            if state.get(m) == 1:
                raise AssertionError("import circle: " + " -> ".join(stack[stack.index(m):] + [m]))
            if m not in state:
                visit(m)
        stack.pop()
        state[n] = 2

    for n in sorted(graph):
        if n not in state:
            visit(n)
    assert "tpot.league.schedule" not in graph["tpot.league.schedule"]
    assert len(graph) > 25


def test_only_the_binding_imports_ctypes():
    users = sorted(name for name, path in modules().items()
                   if any(isinstance(n, (ast.Import, ast.ImportFrom)) and
                          ("ctypes" in [a.name.split(".")[0] for a in n.names] if isinstance(n, ast.Import)
                           else (n.module or "").split(".")[0] == "ctypes")
                          for n in ast.walk(ast.parse(path.read_text()))))
    assert users == ["tpot._core"]
