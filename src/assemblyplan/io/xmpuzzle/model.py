"""The values a BurrTools puzzle file reads into: puzzle, shapes, problems, pieces, solutions.

Every value is frozen; integer arrays are read-only :class:`numpy.ndarray`. A :class:`Puzzle`
holds the file's :class:`Shape` s and :class:`Problem` s; a problem lists its :class:`Piece` s
(copies of shapes) and its stored :class:`Solution` s, each a :class:`Placement` (or ``None``)
per piece and optionally the disassembly, a :class:`Separation` tree or only its state counts
(``Solution.separation_info``). Indices are 0-based, in file order.

This module imports nothing else of :mod:`assemblyplan.io.xmpuzzle`; the reader
(:mod:`~assemblyplan.io.xmpuzzle.read`), the tree functions
(:mod:`~assemblyplan.io.xmpuzzle.separation`), the assemblies
(:mod:`~assemblyplan.io.xmpuzzle.assembly`) and the export
(:mod:`~assemblyplan.io.xmpuzzle.write`) build on it.

Examples
--------
>>> from assemblyplan.io.xmpuzzle.model import FREED, Placement, Separation
>>> Placement(1, 2, 3, 0).position
(1, 2, 3)
>>> sep = Separation((0, 1), [[[0, 0, 0], [1, 0, 0]], [[0, 0, 0], [FREED + 1, 0, 0]]])
>>> sep.moves, sep.states.flags.writeable
(1, False)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from assemblyplan.errors import InputError

__all__ = [
    "FREED",
    "Piece",
    "Placement",
    "Problem",
    "Puzzle",
    "Separation",
    "Shape",
    "Solution",
]

IntArray = NDArray[np.int64]

FREED = 10000
"""A coordinate of absolute value above this marks a piece removed in a separation's last state."""


# ---------------------------------------------------------------------------------------------
# helpers of the whole package


def readonly(a: Any, shape_tail: tuple[int, ...] = ()) -> IntArray:
    """A read-only int64 copy of ``a``; an empty one gets the shape ``(0, *shape_tail)``."""
    out = np.array(a, dtype=np.int64)
    if shape_tail and out.size == 0:
        out = out.reshape((0, *shape_tail))
    out.flags.writeable = False
    return out


def fail(where: str, message: str) -> InputError:
    """The fault ``"<where>: <message>"`` (``where`` starts with the file)."""
    return InputError(f"{where}: {message}")


def info_tree(values: Sequence[int], pos: int = 0) -> tuple[Any, int]:
    """Parse ``<separationInfo>`` values (prefix order node, left, removed; 0 for none) from
    ``pos``: ``(node, next position)``, node ``None`` or ``(states, left, removed)``.

    Read without recursion (a tree may have as many levels as the puzzle has pieces).

    >>> info_tree([3, 2, 0, 0, 0])
    ((3, (2, None, None), None), 5)
    """
    open_nodes: list[tuple[int, list[Any]]] = []  # (states, children read so far)
    while True:
        if pos >= len(values):
            raise ValueError("the tree is incomplete")
        states = values[pos]
        pos += 1
        if states != 0:
            open_nodes.append((states, []))
            continue
        node: Any = None
        while open_nodes:
            open_nodes[-1][1].append(node)
            if len(open_nodes[-1][1]) < 2:
                break
            done, (left, removed) = open_nodes.pop()
            node = (done, left, removed)
        else:
            return node, pos


# ---------------------------------------------------------------------------------------------
# values


@dataclass(frozen=True, eq=False)
class Shape:
    """One ``<voxel>`` of the file.

    Attributes
    ----------
    id : int
        Position among the shapes, from 0.
    name : str
        ``""`` when the file gives none.
    size : tuple of 3 int
        ``(X, Y, Z)``.
    hotspot : tuple of 3 int
        ``(hx, hy, hz)``, default ``(0, 0, 0)``.
    cells : (n, 3) int ndarray
        Filled cells (``#``), in the text's order ``i = x + X*(y + Y*z)``; read-only.
    colors : (n,) int ndarray
        The colour number of each filled cell (0 when none is written); read-only.
    optional : (m, 3) int ndarray
        Optional cells (``+``, used in target shapes); read-only.
    """

    id: int
    name: str
    size: tuple[int, int, int]
    hotspot: tuple[int, int, int]
    cells: IntArray
    colors: IntArray
    optional: IntArray

    @property
    def label(self) -> str:
        """The shape's name, or BurrTools' ``"S<id + 1>"`` when it has none."""
        return self.name or f"S{self.id + 1}"


@dataclass(frozen=True)
class Piece:
    """One piece of a problem: a copy of a shape.

    Attributes
    ----------
    index : int
        Piece number, from 0 in the problem's order.
    shape : int
        Shape id.
    copy : int
        Which copy of that shape in the problem, from 0.
    group : int
        0 for none; pieces sharing a nonzero group need not be separated from each other.
    """

    index: int
    shape: int
    copy: int
    group: int = 0


class Placement(NamedTuple):
    """Where a solution puts a piece: position ``(x, y, z)`` and orientation ``t`` (0..47)."""

    x: int
    y: int
    z: int
    t: int

    @property
    def position(self) -> tuple[int, int, int]:
        """``(x, y, z)``."""
        return (self.x, self.y, self.z)


@dataclass(frozen=True, eq=False)
class Separation:
    """One node of BurrTools' disassembly tree.

    Attributes
    ----------
    pieces : tuple of int
        The piece numbers this node takes apart (in the file's order).
    states : (s, n, 3) int ndarray
        Integer position of every listed piece in each state (read-only). Consecutive states
        differ by one set of pieces moving along one axis; in the last state the removed pieces
        have a coordinate of absolute value above :data:`FREED`. Only relative positions count.
    removed : Separation or None
        The tree for the removed pieces (``None`` for a single piece or a group).
    left : Separation or None
        The tree for the pieces left behind (``None`` likewise).

    Examples
    --------
    >>> sep = Separation((0, 1), [[[0, 0, 0], [1, 0, 0]], [[0, 0, 0], [20001, 0, 0]]])
    >>> sep.moves, sep.states.shape
    (1, (2, 2, 3))
    >>> Separation((0, 1), [[[0, 0, 0]]])
    Traceback (most recent call last):
    ...
    ValueError: Separation: states must have shape (s, 2, 3) for 2 pieces; got (1, 1, 3)
    """

    pieces: tuple[int, ...]
    states: IntArray
    removed: Separation | None = None
    left: Separation | None = None

    def __post_init__(self) -> None:
        pieces = tuple(int(p) for p in self.pieces)
        states = readonly(self.states)
        if states.ndim != 3 or states.shape[1:] != (len(pieces), 3) or len(states) == 0:
            raise ValueError(
                f"Separation: states must have shape (s, {len(pieces)}, 3) for "
                f"{len(pieces)} pieces; got {states.shape}"
            )
        object.__setattr__(self, "pieces", pieces)
        object.__setattr__(self, "states", states)

    @property
    def moves(self) -> int:
        """Moves of this node: ``states - 1`` (BurrTools counts the removing move)."""
        return int(self.states.shape[0]) - 1


@dataclass(frozen=True)
class Solution:
    """One stored ``<solution>``.

    Attributes
    ----------
    index : int
        Position among the problem's solutions, from 0.
    placements : tuple of (Placement or None)
        One per piece of the problem, ``None`` for an unplaced piece.
    separation : Separation or None
        The stored disassembly tree.
    separation_info : tuple of int or None
        ``<separationInfo>``: the tree's state counts in prefix order (node, left, removed;
        0 for none).
    has_assembly : bool
        Whether the solution stores an ``<assembly>``. A solution without one (BurrTools may
        keep only the ``<separationInfo>`` of a disassembly) has every placement ``None``: the
        pieces' positions and orientations are unknown, so it cannot be assembled.
    """

    index: int
    placements: tuple[Placement | None, ...]
    separation: Separation | None = None
    separation_info: tuple[int, ...] | None = None
    has_assembly: bool = True


@dataclass(frozen=True)
class Problem:
    """One ``<problem>``.

    Attributes
    ----------
    index : int
        Position among the problems, from 0.
    name : str
    pieces : tuple of Piece
        The listed shapes expanded to their copies, in file order.
    result : int or None
        Shape id of the target shape.
    solutions : tuple of Solution
    """

    index: int
    name: str
    pieces: tuple[Piece, ...]
    result: int | None
    solutions: tuple[Solution, ...] = ()


@dataclass(frozen=True)
class Puzzle:
    """A BurrTools puzzle file.

    Attributes
    ----------
    source : str
        The file (starts every error message).
    shapes : tuple of Shape
    problems : tuple of Problem
    comment : str
    """

    source: str
    shapes: tuple[Shape, ...]
    problems: tuple[Problem, ...]
    comment: str = ""
