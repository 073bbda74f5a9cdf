"""The assemblies of a batch: every assembly file under the folders given, as jobs.

:func:`find_jobs` walks each folder (subfolders included, sorted, entries whose name starts
with ``.`` skipped) and makes one :class:`Job` per assembly:

- a ``.json`` file whose content is an object with ``"format"`` and ``"parts"`` (an assembly
  file); other JSON files (plan files, ``*.expected.json`` answers, anything else) are skipped,
  and ``*.expected.json`` files are not even read. A ``.json`` file that cannot be read as JSON
  is a job all the same, so that its fault is reported;
- every ``.svg`` file;
- every stored assembly of every problem of a BurrTools ``.xmpuzzle`` file, one job per
  problem and solution (the file is read here to list them; a file that cannot be read, or a
  problem that stores no solution, is a fault row instead, see below);
- a folder holding mesh files (``.stl``, ``.obj``, ``.ply``, ``.off``) is one assembly of those
  files, one part each (as ``assemblyplan plan FOLDER`` reads it), unless an assembly file of
  the batch names one of them as a part's ``"mesh"``: then they are that file's parts, not an
  assembly of their own. The folder's other files and subfolders are searched as usual.

A file given by name instead of a folder is a job whatever its content (``.json``, ``.svg``
or ``.xmpuzzle``). Faults found while listing are returned as ``(job, error)`` pairs, so that
they become rows too; the jobs come sorted by (file, problem, solution).

Examples
--------
>>> import tempfile
>>> from pathlib import Path
>>> root = Path(tempfile.mkdtemp())
>>> _ = (root / "a.json").write_text('{"format": 1, "parts": []}')
>>> _ = (root / "a.expected.json").write_text('{"format": 1, "parts": []}')
>>> _ = (root / "plan.json").write_text('{"verdict": "disassemblable", "tree": null}')
>>> (root / "sub").mkdir(); _ = (root / "sub" / "b.svg").write_text("<svg/>")
>>> (root / "parts").mkdir(); _ = (root / "parts" / "p.stl").write_text("solid p")
>>> jobs, faults = find_jobs([str(root)])
>>> [j.file[len(str(root)) + 1:] for j in jobs], faults
(['a.json', 'parts/', 'sub/b.svg'], [])
>>> jobs[1].kind
'meshes'
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from assemblyplan.errors import InputError
from assemblyplan.limits import DEFAULT_LIMITS, Limits

__all__ = ["KINDS", "Job", "find_jobs", "order_key"]

KINDS = ("file", "meshes", "puzzle")
"""What a job reads: an assembly file, a folder of mesh files, one stored puzzle assembly."""


@dataclass(frozen=True)
class Job:
    """One assembly to plan.

    Attributes
    ----------
    file : str
        The file as the summary shows it: the folder given joined with the path under it (a
        folder of mesh files ends with ``/``).
    path : str
        The absolute path read (workers may run elsewhere in the file system's tree).
    kind : {"file", "meshes", "puzzle"}
    problem, solution : int or None
        The stored assembly of a puzzle (indices from 0); None for other files.
    """

    file: str
    path: str
    kind: str = "file"
    problem: int | None = None
    solution: int | None = None

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"Job.kind must be one of {KINDS}; got {self.kind!r}")


def order_key(file: str, problem: int | None, solution: int | None) -> tuple[str, int, int]:
    """The rows' order: by file, then problem and solution (a file's own row first).

    >>> sorted([("b", 0, 1), ("a", None, None), ("b", 0, 0)], key=lambda r: order_key(*r))
    [('a', None, None), ('b', 0, 0), ('b', 0, 1)]
    """
    return (file, -1 if problem is None else problem, -1 if solution is None else solution)


def _is_mesh(name: str) -> bool:
    from assemblyplan.io.mesh import is_mesh  # here: workers import this module before numpy

    return is_mesh(name)


def _assembly_json(path: Path, limits: Limits) -> tuple[bool, list[str]]:
    """Whether a ``.json`` file is to be planned, and the mesh files its parts name (resolved).

    An object with ``"format"`` and ``"parts"`` is an assembly file; a file that cannot be
    read or decoded is planned too (its fault becomes its row); any other JSON is not."""
    try:
        if path.stat().st_size > limits.max_bytes:
            return True, []
        doc = json.loads(path.read_bytes())
    except (OSError, ValueError, RecursionError):
        return True, []
    if not (isinstance(doc, dict) and "format" in doc and "parts" in doc):
        return False, []
    meshes = []
    parts = doc["parts"] if isinstance(doc["parts"], list) else []
    for part in parts:
        mesh = part.get("mesh") if isinstance(part, dict) else None
        if isinstance(mesh, str):
            meshes.append(os.path.normpath(path.parent.resolve() / mesh))
    return True, meshes


def _puzzle_jobs(file: str, path: Path, limits: Limits) -> tuple[list[Job], list[Any]]:
    """One job per stored assembly of a puzzle; the file's or a problem's fault as a pair."""
    from assemblyplan.io.xmpuzzle import read_xmpuzzle

    whole = Job(file, str(path), "puzzle")
    try:
        puzzle = read_xmpuzzle(file, limits=limits)
    except InputError as exc:
        return [], [(whole, str(exc))]
    jobs: list[Job] = []
    faults: list[Any] = []
    for problem in puzzle.problems:
        if not problem.solutions:
            job = Job(file, str(path), "puzzle", problem.index)
            faults.append(
                (
                    job,
                    f"{file}: problem {problem.index} stores no solutions (solve it in "
                    "BurrTools first)",
                )
            )
        for solution in problem.solutions:
            jobs.append(Job(file, str(path), "puzzle", problem.index, solution.index))
    if not puzzle.problems:
        faults.append((whole, f"{file}: the file has no problems"))
    return jobs, faults


def _walk(top: str) -> Iterable[tuple[str, list[str]]]:
    """``(folder, file names)`` under ``top``, sorted, hidden entries (``.name``) skipped."""
    for folder, dirs, files in os.walk(top):
        dirs[:] = sorted(d for d in dirs if not d.startswith("."))
        yield folder, sorted(f for f in files if not f.startswith("."))


def find_jobs(
    inputs: Sequence[str], limits: Limits = DEFAULT_LIMITS
) -> tuple[list[Job], list[tuple[Job, str]]]:
    """The jobs of a batch over ``inputs`` (folders, or assembly files), and the faults found
    while listing them (each a job and its error message), both sorted by
    :func:`order_key`.

    Raises
    ------
    InputError
        An input that does not exist, or a mesh file given by name (a folder of mesh files is
        one assembly: give the folder).
    """
    jobs: list[Job] = []
    faults: list[tuple[Job, str]] = []
    mesh_folders: list[tuple[str, Path, list[str]]] = []
    named: set[str] = set()
    for given in inputs:
        top = Path(given)
        if top.is_dir():
            for folder, files in _walk(given):
                _add_folder(folder, files, limits, jobs, faults, mesh_folders, named)
        elif top.is_file():
            if _is_mesh(given):
                raise InputError(
                    f"{given}: a mesh file is one part; give the folder of an assembly's mesh "
                    "files (one assembly) or an assembly file"
                )
            _add_file(os.path.normpath(given), top, limits, jobs, faults, named, explicit=True)
        else:
            raise InputError(f"{given}: no such file or folder")
    for display, where, meshes in mesh_folders:
        if not any(os.path.normpath(where / m) in named for m in meshes):
            jobs.append(Job(display, str(where), "meshes"))
    # a file reached twice (a folder and a file in it, given both) is one job
    unique = {(j.file, j.problem, j.solution): j for j in jobs}
    once = {(j.file, j.problem, j.solution): (j, e) for j, e in faults}
    return (
        sorted(unique.values(), key=lambda j: order_key(j.file, j.problem, j.solution)),
        sorted(once.values(), key=lambda f: order_key(f[0].file, f[0].problem, f[0].solution)),
    )


def _add_folder(
    folder: str,
    files: list[str],
    limits: Limits,
    jobs: list[Job],
    faults: list[tuple[Job, str]],
    mesh_folders: list[tuple[str, Path, list[str]]],
    named: set[str],
) -> None:
    meshes = [f for f in files if _is_mesh(f)]
    if meshes:
        display = os.path.join(os.path.normpath(folder), "")  # a folder: ends with "/"
        mesh_folders.append((display, Path(folder).resolve(), meshes))
    for name in files:
        file = os.path.normpath(os.path.join(folder, name))
        _add_file(file, Path(folder) / name, limits, jobs, faults, named)


def _add_file(
    file: str,
    path: Path,
    limits: Limits,
    jobs: list[Job],
    faults: list[tuple[Job, str]],
    named: set[str],
    *,
    explicit: bool = False,
) -> None:
    lower = file.lower()
    absolute = path.resolve()
    if lower.endswith(".xmpuzzle"):
        found, bad = _puzzle_jobs(file, absolute, limits)
        jobs.extend(found)
        faults.extend(bad)
    elif lower.endswith(".svg"):
        jobs.append(Job(file, str(absolute)))
    elif lower.endswith(".json"):
        if lower.endswith(".expected.json") and not explicit:
            return
        planned, meshes = _assembly_json(absolute, limits)
        named.update(meshes)
        if planned or explicit:
            jobs.append(Job(file, str(absolute)))
    elif explicit:
        jobs.append(Job(file, str(absolute)))
