"""No epsilon literal outside :mod:`assemblyplan.tolerance`.

Every decision threshold is a field of :class:`~assemblyplan.tolerance.Tolerance`; this test
parses the package's sources with :mod:`ast` and lists every small numeric literal
(``0 < |x| < 1e-3``) found anywhere but in ``tolerance.py``. Docstrings and doctests are strings,
not numbers, so the numbers written in them are not literals here.
"""

from __future__ import annotations

import ast
import math
from collections import Counter
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"
PACKAGE = SRC / "assemblyplan"
TOLERANCE = PACKAGE / "tolerance.py"
SMALL = 1e-3  # literals with 0 < |x| < SMALL are epsilons


def _sources() -> list[Path]:
    return sorted(p for p in PACKAGE.rglob("*.py") if p != TOLERANCE)


def _number(node: ast.expr) -> float | None:
    """The value of a numeric literal, ``-literal`` or ``+literal``; else None."""
    if isinstance(node, ast.Constant):
        value = node.value
        if isinstance(value, int | float) and not isinstance(value, bool):
            return float(value)
        return None
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub | ast.UAdd):
        inner = _number(node.operand)
        if inner is None:
            return None
        return -inner if isinstance(node.op, ast.USub) else inner
    return None


def _is_small(value: float) -> bool:
    return 0.0 < abs(value) < SMALL


def small_literals(tree: ast.AST) -> list[tuple[int, str]]:
    """``(line, text)`` of every epsilon literal in a parsed module.

    Float constants with ``0 < |x| < 1e-3``; powers with a negative exponent whose value is that
    small (``10.0 ** -9``, ``2 ** -40``); ``float("1e-9")``.
    """
    found: list[tuple[int, str]] = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, float):
            if _is_small(node.value):
                found.append((node.lineno, repr(node.value)))
        elif isinstance(node, ast.BinOp) and isinstance(node.op, ast.Pow):
            base, exponent = _number(node.left), _number(node.right)
            if base is None or exponent is None or exponent >= 0:
                continue
            try:
                value = base**exponent
            except (ZeroDivisionError, OverflowError):
                continue
            if isinstance(value, float) and math.isfinite(value) and _is_small(value):
                found.append((node.lineno, ast.unparse(node)))
        elif (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Name)
            and node.func.id == "float"
            and len(node.args) == 1
            and isinstance(node.args[0], ast.Constant)
            and isinstance(node.args[0].value, str)
        ):
            try:
                value = float(node.args[0].value)
            except ValueError:
                continue
            if _is_small(value):
                found.append((node.lineno, ast.unparse(node)))
    return sorted(found)


def _module_names(tree: ast.Module) -> list[tuple[str, int]]:
    """Names bound by module-level assignments, with their lines."""
    out: list[tuple[str, int]] = []

    def targets(t: ast.expr) -> list[str]:
        if isinstance(t, ast.Name):
            return [t.id]
        if isinstance(t, ast.Tuple | ast.List):
            return [n for e in t.elts for n in targets(e)]
        if isinstance(t, ast.Starred):
            return targets(t.value)
        return []

    for stmt in tree.body:
        if isinstance(stmt, ast.Assign):
            for t in stmt.targets:
                out.extend((n, stmt.lineno) for n in targets(t))
        elif isinstance(stmt, ast.AnnAssign | ast.AugAssign):
            out.extend((n, stmt.lineno) for n in targets(stmt.target))
    return out


def _parse(path: Path) -> ast.Module:
    return ast.parse(path.read_text(encoding="utf-8"), filename=str(path))


def test_the_scanner_sees_every_form() -> None:
    code = (
        '"""Docstring: 1e-9 is text."""\n'
        "a = 1e-9\n"
        "b = -1e-12\n"
        "c = 10.0 ** -9\n"
        "d = 2 ** -40\n"
        'e = float("1e-300")\n'
        "f = 1e-3\n"  # not below the bound
        "g = 0.5 + 2 ** -1 + 10 ** 3\n"  # not small
        "def h(x):\n"
        '    """>>> h(1e-9)"""\n'
        "    return x ** -2\n"  # a reciprocal, not a literal
    )
    found = small_literals(ast.parse(code))
    assert [line for line, _ in found] == [2, 3, 4, 5, 6]


def test_no_epsilon_literal_outside_the_tolerance_module() -> None:
    offenders = []
    for path in _sources():
        for line, text in small_literals(_parse(path)):
            offenders.append(f"{path.relative_to(SRC)}:{line} {text}")
    for o in offenders:
        print(o)
    assert not offenders, (
        f"{len(offenders)} epsilon literal(s) outside tolerance.py; make each a field of "
        "Tolerance:\n" + "\n".join(offenders)
    )


def test_tolerance_module_defines_each_constant_once() -> None:
    tree = _parse(TOLERANCE)
    counts = Counter(name for name, _ in _module_names(tree))
    twice = sorted(name for name, n in counts.items() if n > 1)
    assert not twice, f"tolerance.py defines these module-level names more than once: {twice}"
    # the fields of Tolerance too: a repeated field silently replaces the first one
    (cls,) = [s for s in tree.body if isinstance(s, ast.ClassDef) and s.name == "Tolerance"]
    fields = Counter(
        s.target.id
        for s in cls.body
        if isinstance(s, ast.AnnAssign) and isinstance(s.target, ast.Name)
    )
    repeated = sorted(name for name, n in fields.items() if n > 1)
    assert not repeated, f"Tolerance declares these fields more than once: {repeated}"


def test_every_tolerance_field_is_documented() -> None:
    from dataclasses import fields

    from assemblyplan.tolerance import Tolerance

    doc = Tolerance.__doc__ or ""
    missing = [f.name for f in fields(Tolerance) if f"    {f.name} : float" not in doc]
    assert not missing, f"Tolerance fields without an Attributes entry: {missing}"


@pytest.mark.parametrize("name", ["INTERIOR_MARGIN"])
def test_only_the_tolerance_module_defines(name: str) -> None:
    where = [
        f"{path.relative_to(SRC)}:{line}"
        for path in _sources()
        for bound, line in _module_names(_parse(path))
        if bound == name
    ]
    assert not where, f"{name} is defined outside tolerance.py: {where}"
