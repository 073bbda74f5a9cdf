"""The 3D assembly of a stored solution: placed cells, voxel boxes, part names and positions.

:func:`solution_assembly` turns a stored solution into a 3D
:class:`~assemblyplan.problem.Assembly` whose parts are unit-voxel boxes (voxel ``v`` of a
piece's shape is the unit cube with min corner ``R[t] @ (v - hotspot) + (x, y, z)``,
:func:`placed_cells`, ``R`` in :mod:`assemblyplan.io.burr_orientations`; a piece's cubes are
merged by :func:`voxel_boxes`); :func:`puzzle_assemblies` does it for every stored solution of
a problem. The parts are named by :func:`piece_names`, which follows BurrTools' display: a shape
without a name is called ``S<id + 1>`` (BurrTools shows shape 0 as "S1"); a shape with one copy
in the problem gives its name to the part, otherwise copies are ``<name>-1``, ``<name>-2``, ...
:func:`part_positions` gives the placement positions a plan's offsets are relative to.

Examples
--------
>>> from assemblyplan.io.xmpuzzle import parse_xmpuzzle
>>> from assemblyplan.io.xmpuzzle.assembly import piece_names, solution_assembly
>>> p = parse_xmpuzzle('<puzzle><shapes><voxel x="2" y="1" z="1">##</voxel></shapes>'
...     '<problems><problem><shapes><shape id="0" count="2"/></shapes><solutions>'
...     '<solution><assembly>0 0 0 0 0 1 0 0</assembly></solution></solutions></problem>'
...     '</problems></puzzle>')
>>> piece_names(p)
('S1-1', 'S1-2')
>>> [part.bounds.tolist() for part in solution_assembly(p).parts]
[[[0.0, 0.0, 0.0], [2.0, 1.0, 1.0]], [[0.0, 1.0, 0.0], [2.0, 2.0, 1.0]]]
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import numpy as np

from assemblyplan.budget import Budget
from assemblyplan.errors import InputError
from assemblyplan.io.assembly_json import default_name
from assemblyplan.io.burr_orientations import orientation
from assemblyplan.io.xmpuzzle.model import (
    IntArray,
    Placement,
    Problem,
    Puzzle,
    Shape,
    Solution,
    fail,
    readonly,
)
from assemblyplan.problem import Assembly, make_assembly, spatial_part

__all__ = [
    "part_positions",
    "piece_names",
    "placed_cells",
    "puzzle_assemblies",
    "solution_assembly",
    "unplaced_pieces",
    "voxel_boxes",
]


def voxel_boxes(cells: Any, budget: Budget | None = None) -> list[list[int]]:
    """Merge unit cells into few pairwise disjoint axis-aligned boxes covering exactly them.

    Greedy maximal boxes: from the first uncovered cell (in the order z, y, x), grow along x,
    then y, then z while every cell of the grown box is filled and uncovered.

    Parameters
    ----------
    cells : (n, 3) int array_like
        Min corners of unit cubes (repeats are ignored).
    budget : Budget or None
        Checked for every row of the grid (:class:`~assemblyplan.budget.Exhausted`
        propagates).

    Returns
    -------
    list of [xmin, ymin, zmin, xmax, ymax, zmax]
        Integer boxes; their union is the union of the cells, their interiors are disjoint.

    Examples
    --------
    >>> voxel_boxes([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]])
    [[0, 0, 0, 2, 2, 1]]
    >>> voxel_boxes([[0, 0, 0], [1, 0, 0], [0, 1, 0]])
    [[0, 0, 0, 2, 1, 1], [0, 1, 0, 1, 2, 1]]
    >>> voxel_boxes(np.zeros((0, 3), int))
    []
    """
    c = np.asarray(cells)
    if c.size == 0:
        return []
    if c.ndim != 2 or c.shape[1] != 3 or not np.issubdtype(c.dtype, np.integer):
        raise ValueError(f"cells must be an (n, 3) integer array; got {c.dtype} {c.shape}")
    lo = c.min(axis=0)
    idx = c - lo
    nx, ny, nz = (int(v) for v in idx.max(axis=0) + 1)
    todo = np.zeros((nx, ny, nz), dtype=bool)
    todo[idx[:, 0], idx[:, 1], idx[:, 2]] = True
    boxes = []
    for z in range(nz):
        for y in range(ny):
            if budget is not None:
                budget.check()
            for x in np.flatnonzero(todo[:, y, z]).tolist():
                if not todo[x, y, z]:  # covered by a box grown from this row
                    continue
                x1 = x + 1
                while x1 < nx and todo[x1, y, z]:
                    x1 += 1
                y1 = y + 1
                while y1 < ny and todo[x:x1, y1, z].all():
                    y1 += 1
                z1 = z + 1
                while z1 < nz and todo[x:x1, y:y1, z1].all():
                    z1 += 1
                todo[x:x1, y:y1, z:z1] = False
                lx, ly, lz = (int(v) for v in lo)
                boxes.append([x + lx, y + ly, z + lz, x1 + lx, y1 + ly, z1 + lz])
    return boxes


def placed_cells(shape: Shape, placement: Placement) -> IntArray:
    """Cells a placed shape occupies: ``R[t] @ (v - hotspot) + (x, y, z)`` for each voxel v.

    Examples
    --------
    >>> from assemblyplan.io.xmpuzzle import parse_xmpuzzle
    >>> s = parse_xmpuzzle('<puzzle><shapes><voxel x="2" y="1" z="1" hx="1">##</voxel>'
    ...                    '</shapes></puzzle>').shapes[0]
    >>> placed_cells(s, Placement(5, 5, 5, 0)).tolist()
    [[4, 5, 5], [5, 5, 5]]
    >>> placed_cells(s, Placement(5, 5, 5, 4)).tolist()  # R[4] maps x to z
    [[5, 5, 4], [5, 5, 5]]
    """
    rel = shape.cells - np.array(shape.hotspot, dtype=np.int64)
    rot = orientation(placement.t)
    axis = np.argmax(rot != 0, axis=1)  # a rotation of the cube grid: a signed permutation
    sign = rot[np.arange(3), axis]
    out = rel[:, axis] * sign + np.array(placement.position, dtype=np.int64)
    return readonly(out, (3,))


def _get_problem(puzzle: Puzzle, problem: int) -> Problem:
    """Problem number ``problem``, or the fault naming the file."""
    if not 0 <= problem < len(puzzle.problems):
        raise InputError(
            f"{puzzle.source}: no problem {problem} (the file has {len(puzzle.problems)})"
        )
    return puzzle.problems[problem]


def problem_label(puzzle: Puzzle, prob: Problem) -> str:
    """``"<file>: problem <index> '<name>'"``, the start of a problem's faults."""
    return f"{puzzle.source}: problem {prob.index}" + (f" {prob.name!r}" if prob.name else "")


def get_solution(puzzle: Puzzle, problem: int, solution: int) -> tuple[Problem, Solution]:
    """Problem number ``problem`` and its solution number ``solution``, or the fault."""
    prob = _get_problem(puzzle, problem)
    if not 0 <= solution < len(prob.solutions):
        raise InputError(
            f"{problem_label(puzzle, prob)}: no solution {solution} "
            f"(the problem stores {len(prob.solutions)})"
        )
    return prob, prob.solutions[solution]


def piece_names(puzzle: Puzzle, problem: int = 0) -> tuple[str, ...]:
    """Unique readable part names of a problem's pieces, in piece order.

    A shape with one copy in the problem gives its name (or BurrTools' ``"S<id + 1>"``); the
    copies of a shape with several are ``"<name>-1"``, ``"<name>-2"``, ...; a name that would
    still repeat gets ``" (piece <index>)"`` appended.

    Examples
    --------
    >>> from assemblyplan.io.xmpuzzle import parse_xmpuzzle
    >>> p = parse_xmpuzzle('<puzzle><shapes><voxel x="1" y="1" z="1" name="Box">#</voxel>'
    ...     '<voxel x="1" y="1" z="1">#</voxel></shapes><problems><problem><shapes>'
    ...     '<shape id="0" count="1"/><shape id="1" count="2"/></shapes></problem></problems>'
    ...     '</puzzle>')
    >>> piece_names(p)
    ('Box', 'S2-1', 'S2-2')
    """
    prob = _get_problem(puzzle, problem)
    counts: dict[int, int] = {}
    for piece in prob.pieces:
        counts[piece.shape] = counts.get(piece.shape, 0) + 1
    names = []
    for piece in prob.pieces:
        label = puzzle.shapes[piece.shape].label
        names.append(label if counts[piece.shape] == 1 else f"{label}-{piece.copy + 1}")
    seen: dict[str, int] = {}
    for n in names:
        seen[n] = seen.get(n, 0) + 1
    return tuple(n if seen[n] == 1 else f"{n} (piece {i})" for i, n in enumerate(names))


def no_assembly_reason(sol: Solution) -> str:
    """Why a solution without ``<assembly>`` cannot be assembled (the fault's message).

    A ``<separationInfo>`` holds only state counts, and the states of a ``<separation>`` give
    positions but no orientations, so neither says where the pieces are.
    """
    if sol.separation is not None:
        kept = ", only a <separation>, whose states give positions but no orientations"
    elif sol.separation_info is not None:
        kept = ", only <separationInfo>, the disassembly's state counts"
    else:
        kept = ""
    return f"stores no <assembly>{kept}: the pieces' placements are unknown"


def unplaced_pieces(puzzle: Puzzle, problem: int = 0, solution: int = 0) -> tuple[str, ...]:
    """The :func:`piece_names` of the pieces a stored solution leaves unplaced, in piece order.

    A problem with a piece range (``min`` < ``max``) or optional pieces lists more pieces than
    a solution uses; :func:`solution_assembly` with ``skip_unplaced=True`` leaves these out.

    Examples
    --------
    >>> from assemblyplan.io.xmpuzzle import parse_xmpuzzle
    >>> p = parse_xmpuzzle('<puzzle><shapes><voxel x="1" y="1" z="1">#</voxel></shapes>'
    ...     '<problems><problem><shapes><shape id="0" min="1" max="3"/></shapes><solutions>'
    ...     '<solution><assembly>x 0 0 0 0 x</assembly></solution></solutions></problem>'
    ...     '</problems></puzzle>')
    >>> unplaced_pieces(p)
    ('S1-1', 'S1-3')
    """
    _, sol = get_solution(puzzle, problem, solution)
    names = piece_names(puzzle, problem)
    return tuple(names[i] for i, p in enumerate(sol.placements) if p is None)


def part_positions(
    puzzle: Puzzle, problem: int = 0, solution: int = 0
) -> dict[str, tuple[int, int, int]]:
    """Placement position ``(x, y, z)`` of every placed piece, by part name (piece order).

    The offsets of a plan for :func:`solution_assembly`'s assembly are relative to these.

    Examples
    --------
    >>> from assemblyplan.io.xmpuzzle import parse_xmpuzzle
    >>> p = parse_xmpuzzle('<puzzle><shapes><voxel x="1" y="1" z="1">#</voxel></shapes>'
    ...     '<problems><problem><shapes><shape id="0" count="2"/></shapes><solutions>'
    ...     '<solution><assembly>x 1 2 3 0</assembly></solution></solutions></problem>'
    ...     '</problems></puzzle>')
    >>> part_positions(p)
    {'S1-2': (1, 2, 3)}
    """
    _, sol = get_solution(puzzle, problem, solution)
    names = piece_names(puzzle, problem)
    return {names[i]: p.position for i, p in enumerate(sol.placements) if p is not None}


def solution_assembly(
    puzzle: Puzzle,
    problem: int = 0,
    solution: int = 0,
    *,
    skip_unplaced: bool = False,
    budget: Budget | None = None,
) -> Assembly:
    """The 3D assembly of a stored solution: one part per placed piece, made of voxel boxes.

    Voxel ``v`` of a piece's shape is the unit cube with min corner
    ``R[t] @ (v - hotspot) + (x, y, z)``; the cubes of a piece are merged by
    :func:`voxel_boxes`.

    Parameters
    ----------
    puzzle : Puzzle
    problem, solution : int
        Indices from 0.
    skip_unplaced : bool
        Leave unplaced pieces out instead of refusing the solution.
    budget : Budget or None
        Checked between pieces and while they are merged into boxes and compared
        (:class:`~assemblyplan.budget.Exhausted` propagates).

    Returns
    -------
    Assembly
        Named ``"<file stem> problem <problem> solution <solution>"``, parts named by
        :func:`piece_names`, the base the first placed piece (piece 0), one group per nonzero
        problem group with at least two placed pieces, ``source`` the puzzle's file.

    Raises
    ------
    InputError
        No such problem or solution, a solution without ``<assembly>``
        (:attr:`~assemblyplan.io.xmpuzzle.model.Solution.has_assembly`), an unplaced piece
        (unless ``skip_unplaced``; :func:`unplaced_pieces` names them), a piece whose shape
        is empty, or pieces that overlap.

    Examples
    --------
    >>> from assemblyplan.io.xmpuzzle import parse_xmpuzzle
    >>> p = parse_xmpuzzle('<puzzle><shapes><voxel x="1" y="1" z="1">#</voxel></shapes>'
    ...     '<problems><problem><shapes><shape id="0" count="2" group="1"/></shapes><solutions>'
    ...     '<solution><assembly>0 0 0 0 1 0 0 0</assembly></solution>'
    ...     '<solution><assembly>0 0 0 0 x</assembly></solution></solutions></problem>'
    ...     '</problems></puzzle>', "pair.xmpuzzle")
    >>> a = solution_assembly(p)
    >>> a.names, a.groups, a.part("S1-2").bounds.tolist()
    (('S1-1', 'S1-2'), (('S1-1', 'S1-2'),), [[1.0, 0.0, 0.0], [2.0, 1.0, 1.0]])
    >>> solution_assembly(p, 0, 1)
    Traceback (most recent call last):
    ...
    assemblyplan.errors.InputError: pair.xmpuzzle: problem 0: solution 1: piece 1 ('S1-2') is \
not placed (pass skip_unplaced=True to leave it out)
    >>> solution_assembly(p, 0, 1, skip_unplaced=True).names
    ('S1-1',)
    """
    prob, sol = get_solution(puzzle, problem, solution)
    where = f"{problem_label(puzzle, prob)}: solution {solution}"
    if not sol.has_assembly:
        raise fail(where, no_assembly_reason(sol))
    names = piece_names(puzzle, problem)
    parts = []
    groups: dict[int, list[str]] = {}
    for piece, placement in zip(prob.pieces, sol.placements, strict=True):
        if budget is not None:
            budget.check()
        name = names[piece.index]
        if placement is None:
            if skip_unplaced:
                continue
            raise fail(
                where,
                f"piece {piece.index} ({name!r}) is not placed (pass skip_unplaced=True to "
                f"leave it out)",
            )
        shape = puzzle.shapes[piece.shape]
        if len(shape.cells) == 0:
            raise fail(where, f"piece {piece.index} ({name!r}): shape {shape.id} has no cells")
        boxes = voxel_boxes(placed_cells(shape, placement), budget)
        parts.append(spatial_part(name, boxes=boxes, budget=budget))
        if piece.group:
            groups.setdefault(piece.group, []).append(name)
    if not parts:
        raise fail(where, "no piece is placed")
    stem = default_name(puzzle.source)
    try:
        return make_assembly(
            f"{stem} problem {problem} solution {solution}",
            3,
            parts,
            groups=[g for g in groups.values() if len(g) > 1],
            source=puzzle.source,
            budget=budget,
        )
    except InputError as exc:  # e.g. overlapping pieces: name the problem and the solution
        message = str(exc)
        if message.startswith(f"{puzzle.source}: "):
            message = message[len(puzzle.source) + 2 :]
        raise fail(where, message) from None


def puzzle_assemblies(
    puzzle: Puzzle, problem: int = 0, *, budget: Budget | None = None
) -> Iterator[tuple[int, Assembly]]:
    """``(solution index, assembly)`` for every stored solution of a problem, in file order.

    ``budget`` is passed to every :func:`solution_assembly`.

    Raises
    ------
    InputError
        No such problem, or a problem that stores no solutions (raised at the call, before any
        iteration); see :func:`solution_assembly` for the faults of one solution.

    Examples
    --------
    >>> from assemblyplan.io.xmpuzzle import parse_xmpuzzle
    >>> p = parse_xmpuzzle('<puzzle><shapes><voxel x="1" y="1" z="1">#</voxel></shapes>'
    ...     '<problems><problem name="empty"><shapes><shape id="0"/></shapes></problem>'
    ...     '</problems></puzzle>', "e.xmpuzzle")
    >>> puzzle_assemblies(p)
    Traceback (most recent call last):
    ...
    assemblyplan.errors.InputError: e.xmpuzzle: problem 0 'empty': stores no solutions (solve \
it in BurrTools first)
    """
    prob = _get_problem(puzzle, problem)
    if not prob.solutions:
        raise fail(problem_label(puzzle, prob), "stores no solutions (solve it in BurrTools first)")

    def generate() -> Iterator[tuple[int, Assembly]]:
        for sol in prob.solutions:
            yield sol.index, solution_assembly(puzzle, problem, sol.index, budget=budget)

    return generate()
