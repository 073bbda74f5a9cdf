"""Reading and writing assemblies (DESIGN.md §3 ``io/``, §4 assembly files).

:func:`load` picks the reader by the file's suffix: ``.json`` (format-1 assembly files,
:mod:`assemblyplan.io.assembly_json`), ``.svg`` (drawings, :mod:`assemblyplan.io.svg`; y is
flipped to point up) or ``.xmpuzzle`` (BurrTools puzzles, :mod:`assemblyplan.io.xmpuzzle`: the
first stored solution of the first problem; :func:`load_xmpuzzle` picks another).
:func:`save_json` writes an assembly back as a format-1 file. Every fault of the input is an
:class:`~assemblyplan.errors.InputError` whose message starts with the file and names the part
and the fault.

Examples
--------
>>> from assemblyplan.io import load
>>> load("parts.stl")
Traceback (most recent call last):
...
assemblyplan.errors.InputError: parts.stl: unsupported file type '.stl' (supported: .json, .svg, \
.xmpuzzle)
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from assemblyplan.budget import Budget
from assemblyplan.errors import InputError
from assemblyplan.io.assembly_json import (
    PathLike,
    dump_json,
    load_json,
    loads_json,
    save_json,
)
from assemblyplan.io.limits import DEFAULT_LIMITS, Limits
from assemblyplan.io.svg import load_svg, loads_svg
from assemblyplan.io.xmpuzzle import read_xmpuzzle, solution_assembly
from assemblyplan.problem import Assembly

__all__ = [
    "DEFAULT_LIMITS",
    "LOADERS",
    "Limits",
    "dump_json",
    "load",
    "load_json",
    "load_svg",
    "load_xmpuzzle",
    "loads_json",
    "loads_svg",
    "save_json",
]


def load_xmpuzzle(
    path: PathLike,
    problem: int = 0,
    solution: int = 0,
    *,
    limits: Limits = DEFAULT_LIMITS,
    budget: Budget | None = None,
) -> Assembly:
    """The assembly of one stored solution of a BurrTools puzzle file (indices from 0)."""
    puzzle = read_xmpuzzle(path, limits=limits, budget=budget)
    return solution_assembly(puzzle, problem, solution, budget=budget)


LOADERS: dict[str, Callable[..., Assembly]] = {
    ".json": load_json,
    ".svg": load_svg,
    ".xmpuzzle": load_xmpuzzle,
}
"""The reader for each suffix (compared in lower case); each takes ``limits`` and ``budget``
keywords."""


def load(
    path: PathLike, *, limits: Limits = DEFAULT_LIMITS, budget: Budget | None = None
) -> Assembly:
    """Read an assembly file, choosing the reader by its suffix.

    Parameters
    ----------
    path : str or os.PathLike
        A ``.json`` assembly file, an ``.svg`` drawing or a ``.xmpuzzle`` puzzle (suffix case
        is ignored).
    limits : Limits
        What the reader accepts (:mod:`assemblyplan.io.limits`, ``docs/formats.md``).
    budget : Budget or None
        Checked while reading, between parts and while they are compared;
        :class:`~assemblyplan.budget.Exhausted` propagates (the caller reports the verdict
        ``unknown``).

    Returns
    -------
    Assembly
        Validated; ``source`` is ``str(path)``.

    Raises
    ------
    InputError
        An unsupported suffix (listing the supported ones), a missing file, any fault of the
        file's content, or a limit exceeded.
    """
    p = Path(path)
    suffix = p.suffix.lower()
    reader = LOADERS.get(suffix)
    if reader is None:
        supported = ", ".join(LOADERS)
        shown = repr(suffix) if suffix else "(no suffix)"
        raise InputError(f"{p}: unsupported file type {shown} (supported: {supported})")
    if not p.exists():
        raise InputError(f"{p}: no such file")
    options: dict[str, Any] = {"limits": limits, "budget": budget}
    return reader(path, **options)
