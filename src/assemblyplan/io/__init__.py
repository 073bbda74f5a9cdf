"""Reading and writing assemblies (layers: ``docs/design.md``, "The house as it stands"; assembly
files: ``docs/formats.md``).

:func:`load` picks the reader by the file's suffix: ``.json`` (format-1 assembly files,
:mod:`assemblyplan.io.assembly_json`), ``.svg`` (drawings, :mod:`assemblyplan.io.svg`; y is
flipped to point up), ``.xmpuzzle`` (BurrTools puzzles, :mod:`assemblyplan.io.xmpuzzle`: the
first stored solution of the first problem; :func:`load_xmpuzzle` picks another) or a mesh file
(``.stl``, ``.obj``, ``.ply``, ``.off``: an assembly of one part, :mod:`assemblyplan.io.mesh`);
a folder is read as its mesh files, one part each (:func:`~assemblyplan.io.mesh.load_mesh_folder`).
:func:`save_json` writes an assembly back as a format-1 file. Every fault of the input is an
:class:`~assemblyplan.errors.InputError` whose message starts with the file and names the part
and the fault.

Examples
--------
>>> from assemblyplan.io import load
>>> load("parts.step")
Traceback (most recent call last):
...
assemblyplan.errors.InputError: parts.step: unsupported file type '.step' (supported: .json, .svg, \
.xmpuzzle, .stl, .obj, .ply, .off, or a folder of mesh files)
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
from assemblyplan.io.mesh import MESH_SUFFIXES, load_mesh_files, load_mesh_folder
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
    "load_mesh_files",
    "load_mesh_folder",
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
    """The assembly of one stored solution of a BurrTools puzzle file (indices from 0): the
    pieces it places (optional pieces or a piece range may leave some out, as the planner
    plans it)."""
    puzzle = read_xmpuzzle(path, limits=limits, budget=budget)
    return solution_assembly(puzzle, problem, solution, budget=budget, skip_unplaced=True)


def _load_mesh(path: PathLike, **options: Any) -> Assembly:
    """A mesh file as an assembly of one part (named by the file's stem)."""
    return load_mesh_files([path], **options)


LOADERS: dict[str, Callable[..., Assembly]] = {
    ".json": load_json,
    ".svg": load_svg,
    ".xmpuzzle": load_xmpuzzle,
    **dict.fromkeys(MESH_SUFFIXES, _load_mesh),
}
"""The reader for each suffix (compared in lower case); each takes ``limits`` and ``budget``
keywords."""


def load(
    path: PathLike,
    *,
    limits: Limits = DEFAULT_LIMITS,
    budget: Budget | None = None,
    overlap: float | None = None,
) -> Assembly:
    """Read an assembly file, choosing the reader by its suffix.

    Parameters
    ----------
    path : str or os.PathLike
        A ``.json`` assembly file, an ``.svg`` drawing, a ``.xmpuzzle`` puzzle, a mesh file
        (``.stl``, ``.obj``, ``.ply``, ``.off``; suffix case is ignored) or a folder of mesh
        files.
    limits : Limits
        What the reader accepts (:mod:`assemblyplan.io.limits`, ``docs/formats.md``).
    budget : Budget or None
        Checked while reading, between parts and while they are compared;
        :class:`~assemblyplan.budget.Exhausted` propagates (the caller reports the verdict
        ``unknown``).
    overlap : float or None
        JSON and mesh files: the interpenetration depth allowed for every pair (paper §6,
        file units; a JSON file's own pairs keep theirs). Refused for the other formats.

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
    if p.is_dir():
        return load_mesh_folder(p, limits=limits, budget=budget, overlap=overlap)
    suffix = p.suffix.lower()
    reader = LOADERS.get(suffix)
    if reader is None:
        supported = ", ".join(LOADERS) + ", or a folder of mesh files"
        shown = repr(suffix) if suffix else "(no suffix)"
        raise InputError(f"{p}: unsupported file type {shown} (supported: {supported})")
    if not p.exists():
        raise InputError(f"{p}: no such file")
    options: dict[str, Any] = {"limits": limits, "budget": budget}
    if overlap is not None:
        if reader is load_svg or reader is load_xmpuzzle:
            raise InputError(f"{p}: an overlap applies to JSON and mesh files, not {suffix}")
        options["overlap"] = overlap
    return reader(path, **options)
