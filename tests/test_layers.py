"""The import directions of ``docs/design.md``, "The house as it stands", checked on the source
tree.

``lp`` knows nothing about parts; ``verify`` never imports the planners or the constraints;
``io`` and ``viz`` are leaves; only ``cli`` sees everything. Top-level helper modules
(``errors``, ``tolerance``, ``budget``, ``limits``, ``overlap``) may be imported by every
layer. No two
modules import each other (at module level), and none imports another's private names.
"""

from __future__ import annotations

import ast
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src" / "assemblyplan"
SHARED = {"errors", "tolerance", "budget", "limits", "overlap", "__init__"}
# io, viz, verify and geometry are leaves or near-leaves; api and cli orchestrate everything.
ALLOWED: dict[str, set[str]] = {
    "cli": {"*"},
    "api": {"*"},
    "puzzles": {"api", "io", "plans", "planners", "constraints", "problem", "steps"},
    "batch": {"api", "puzzles", "io", "plans", "problem"},
    "bench": {
        "api",
        "puzzles",
        "lp",
        "planners",
        "constraints",
        "geometry",
        "problem",
        "plans",
        "io",
        "checker",
    },
    "planners": {"constraints", "lp", "plans", "problem"},
    "constraints": {"geometry", "lp", "problem"},
    "checker": {"geometry", "problem", "plans"},
    "io": {"geometry", "problem", "plans"},
    "viz": {"geometry", "problem", "plans", "steps"},
    "geometry": set(),
    "lp": set(),
    "plans": {"problem", "steps"},
    "steps": {"plans", "problem"},
    "problem": {"geometry"},
    "schemas": {"plans"},
}


def _layer(path: Path) -> str:
    rel = path.relative_to(SRC)
    return rel.parts[0].removesuffix(".py")


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    found: set[str] = set()
    for node in ast.walk(tree):
        names: list[str] = []
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names = [node.module]
        for name in names:
            parts = name.split(".")
            if parts[0] == "assemblyplan" and len(parts) > 1:
                found.add(parts[1])
    return found


def test_every_layer_imports_only_what_it_may():
    bad = []
    for path in sorted(SRC.rglob("*.py")):
        layer = _layer(path)
        if layer in SHARED:
            continue
        allowed = ALLOWED.get(layer)
        assert allowed is not None, f"{path}: layer {layer!r} is not declared in this test"
        if "*" in allowed:
            continue
        for target in _imports(path) - SHARED - {layer}:
            if target not in allowed:
                bad.append(f"{path.relative_to(SRC)} imports assemblyplan.{target}")
    assert not bad, "\n".join(bad)


def test_the_checker_sees_imports():
    """The scan is not vacuous: the LP front door is found importing its own layer."""
    assert "lp" in _imports(SRC / "lp" / "unboundedness.py")
    assert "errors" in _imports(SRC / "lp" / "unboundedness.py")


def _module_name(path: Path) -> str:
    rel = path.relative_to(SRC.parent).with_suffix("")
    parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
    return ".".join(parts)


MODULES = {_module_name(p): p for p in sorted(SRC.rglob("*.py"))}


def _absolute(node: ast.ImportFrom, module: str, path: Path) -> str | None:
    """The absolute name of the module ``node`` imports from (relative imports resolved)."""
    if node.level == 0:
        return node.module
    package = module.split(".") if path.name == "__init__.py" else module.split(".")[:-1]
    base = package[: len(package) - (node.level - 1)]
    return ".".join([*base, node.module] if node.module else base)


def _module_level(tree: ast.Module) -> list[ast.Import | ast.ImportFrom]:
    """The imports run when the module is imported (or type-checked): everything outside
    function bodies, so ``if TYPE_CHECKING:`` blocks and class bodies count."""
    found: list[ast.Import | ast.ImportFrom] = []
    todo: list[ast.AST] = [tree]
    while todo:
        node = todo.pop()
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.Lambda):
            continue
        if isinstance(node, ast.Import | ast.ImportFrom):
            found.append(node)
        todo.extend(ast.iter_child_nodes(node))
    return found


def _edges(module: str, path: Path, nodes: list[ast.Import | ast.ImportFrom]) -> set[str]:
    """The package's modules that ``nodes`` import (``from pkg import sub`` imports ``sub``)."""
    out: set[str] = set()
    for node in nodes:
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        else:
            source = _absolute(node, module, path)
            if source is None:
                continue
            targets = [source, *(f"{source}.{a.name}" for a in node.names)]
        out.update(t for t in targets if t in MODULES and t != module)
    return out


def _import_graph() -> dict[str, set[str]]:
    graph = {}
    for module, path in MODULES.items():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        graph[module] = _edges(module, path, _module_level(tree))
    return graph


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out: list[list[str]] = []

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
                out.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return sorted(out)


def test_no_import_cycles_among_the_packages_modules():
    """Module-level imports (``if TYPE_CHECKING:`` included) form no circle; an import inside
    a function is allowed to close one (it runs after both modules are loaded)."""
    cycles = _cycles(_import_graph())
    assert not cycles, "import cycles: " + "; ".join(" <-> ".join(c) for c in cycles)


def test_the_cycle_finder_finds_cycles():
    """The check is not vacuous: a two-module circle, a longer one and a self-contained tree."""
    assert _cycles({"a": {"b"}, "b": {"a"}, "c": {"a"}}) == [["a", "b"]]
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": set()}) == [["a", "b", "c"]]
    assert _cycles({"a": {"b", "c"}, "b": {"c"}, "c": set()}) == []
    code = ast.parse(
        "from typing import TYPE_CHECKING\n"
        "from . import frame\n"
        "if TYPE_CHECKING:\n    from assemblyplan.viz.solids import Solid\n"
        "def f():\n    from assemblyplan.viz.draw3d import VIEW\n"
    )
    draw = SRC / "viz" / "draw.py"
    edges = _edges("assemblyplan.viz.draw", draw, _module_level(code))
    assert edges == {"assemblyplan.viz", "assemblyplan.viz.frame", "assemblyplan.viz.solids"}


def _private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def test_no_module_imports_a_private_name_of_another():
    """``from assemblyplan.x import _name`` (or ``module._name`` on an imported module of the
    package) reaches into another module's internals: shared pieces are made public."""
    bad = []
    for module, path in MODULES.items():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        modules_bound: set[str] = set()  # local names bound to the package's modules
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                source = _absolute(node, module, path)
                if source is None or not source.startswith("assemblyplan"):
                    continue
                for a in node.names:
                    if f"{source}.{a.name}" in MODULES:
                        modules_bound.add(a.asname or a.name)
                    elif _private(a.name) and source != module:
                        bad.append(f"{module} imports {a.name} from {source}")
            elif isinstance(node, ast.Import):
                for a in node.names:
                    if a.name.startswith("assemblyplan.") and a.asname:
                        modules_bound.add(a.asname)
        for node in ast.walk(tree):
            if (
                isinstance(node, ast.Attribute)
                and isinstance(node.value, ast.Name)
                and node.value.id in modules_bound
                and _private(node.attr)
            ):
                bad.append(f"{module} uses {node.value.id}.{node.attr}")
    assert not bad, "\n".join(bad)
