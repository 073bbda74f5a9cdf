"""Steps for people: every move of a plan tree, numbered per separation, in one notation.

A plan node (``docs/formats.md``, "Plan files") follows its ``path`` and then its groups come apart
along their
``escape`` velocities. A *move* is one straight-line motion in which some parts move relative
to the others:

* a path segment is a move when the parts do not all move by one vector (a segment in which
  every part moves alike changes nothing between them and is no move);
* the escape is one move, the move that takes the groups out, when the node has at least two
  groups (a node of one group takes nothing apart).

This is BurrTools' level convention (the removing move is counted: a part pulled straight out
is 1 move), and :func:`node_moves` is the one count of it: the text summary, the plan's
``moves`` and the BurrTools numbers (:mod:`assemblyplan.puzzles`) all read it.

In each move some parts are *held*: the group of the base part when it is given and in the
node, else the parts that do not move, else the group of the node's first part; the others
move relative to them. Each group that moves by its own vector is
one :class:`Motion` of the :class:`Step`. The notation is one for the whole plan:

* on a grid (every moving displacement a whole multiple of one axis direction, every escape
  along one axis), BurrTools style: ``B -x 1``, ``A,C +y 2``, and the move that takes a group
  out ``E out +x``;
* otherwise the parts, the distance and the direction (a unit vector, rounded to 3 decimals
  for display): ``B by 1.414 along (0.707, 0.707)``, ``E out along (0.6, 0.8)``.

Several groups moving in one move are joined by ``"; "``. Separations (nodes that take
something apart) are numbered from 1 in prefix order of the tree (a node, then its children in
order), moves from 1 within their separation.

Examples
--------
>>> from assemblyplan.plans import PlanNode
>>> from assemblyplan.steps import node_moves, plan_steps
>>> start = {"frame": (0, 0), "block": (0, 0)}
>>> node = PlanNode(("frame", "block"), (start, {"frame": (0, 0), "block": (2.9999999999, 0)}),
...                 {"frame": (0, 0), "block": (0, 1)})
>>> [s.text for s in plan_steps(node)], node_moves(node)
(['block +x 3', 'block out +y'], 2)
>>> slant = PlanNode(("frame", "block"), (start,), {"frame": (0, 0), "block": (3, 4)})
>>> [s.text for s in plan_steps(slant)]
['block out along (0.6, 0.8)']
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Protocol

from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = [
    "Motion",
    "Node",
    "Step",
    "count_moves",
    "node_moves",
    "plan_steps",
    "separations",
]

Vector = tuple[float, ...]
AXES = "xyz"


class Node(Protocol):
    """What this module reads of a plan node (:class:`assemblyplan.plans.PlanNode`)."""

    @property
    def parts(self) -> tuple[str, ...]: ...

    @property
    def path(self) -> tuple[Mapping[str, Vector], ...]: ...

    @property
    def escape(self) -> Mapping[str, Vector] | None: ...

    @property
    def children(self) -> tuple[Node, ...]: ...

    def groups(self) -> list[list[str]]: ...


@dataclass(frozen=True)
class Motion:
    """One group of parts moving by one vector in a step.

    Attributes
    ----------
    parts : tuple of str
        The parts of the group, in the node's order.
    vector : tuple of float
        Their displacement relative to the held parts; for the move that takes them out, their
        escape velocity relative to the held parts (only its direction matters).
    out : bool
        Whether this is the move that takes the group out.
    """

    parts: tuple[str, ...]
    vector: Vector
    out: bool = False

    @property
    def distance(self) -> float:
        """Length of the displacement (``inf`` for the move out: the group leaves for good)."""
        return math.inf if self.out else math.hypot(*self.vector)

    @property
    def direction(self) -> Vector:
        """The unit vector of the motion."""
        length = math.hypot(*self.vector)
        return tuple(x / length for x in self.vector)


@dataclass(frozen=True)
class Step:
    """One move of a plan, as :func:`plan_steps` lists them.

    Attributes
    ----------
    separation : int
        The separation it belongs to, from 1 in prefix order of the tree.
    index : int
        Its number within that separation, from 1.
    node : tuple of int
        Where the separation's node is: the child indices from the root (``()`` for the root).
    segment : int or None
        The path waypoint the move ends at (it runs from ``path[segment - 1]``); ``None`` for
        the move out, which starts at the last waypoint.
    held : tuple of str
        The parts held still; every motion is relative to them.
    motions : tuple of Motion
        Each group that moves, with its own vector (usually one).
    text : str
        The move in the plan's notation (see the module docstring).
    """

    separation: int
    index: int
    node: tuple[int, ...]
    segment: int | None
    held: tuple[str, ...]
    motions: tuple[Motion, ...]
    text: str

    @property
    def out(self) -> bool:
        """Whether this is the move that takes groups out (the node's escape)."""
        return self.segment is None

    @property
    def parts(self) -> tuple[str, ...]:
        """Every part that moves (the groups of all motions, in order)."""
        return tuple(n for m in self.motions for n in m.parts)

    @property
    def displacement(self) -> Vector | None:
        """The vector of the moving parts when they move as one group, else ``None``."""
        return self.motions[0].vector if len(self.motions) == 1 else None

    @property
    def direction(self) -> Vector | None:
        """The unit direction of the moving parts when they move as one group, else ``None``."""
        return self.motions[0].direction if len(self.motions) == 1 else None

    @property
    def distance(self) -> float | None:
        """How far the moving parts go when they move as one group (``inf`` for the move
        out), else ``None``."""
        return self.motions[0].distance if len(self.motions) == 1 else None


def count_moves(segment_moves: int, separates: bool) -> int:
    """Moves of one separation in BurrTools' level convention: the path's moves, plus the
    move that takes the groups out when there is one (``separates``).

    Every move count of the package is this one (through :func:`node_moves`).

    Examples
    --------
    >>> count_moves(3, True), count_moves(0, True), count_moves(0, False)
    (4, 1, 0)
    """
    return segment_moves + (1 if separates else 0)


def _scale(node: Node) -> float:
    """The size that makes the plan's coordinates relative: at least 1, else the largest."""
    biggest = max((abs(x) for w in node.path for v in w.values() for x in v), default=0.0)
    return max(1.0, biggest)


def _clusters(
    names: Sequence[str], vectors: Mapping[str, Sequence[float]], eps: float
) -> list[tuple[list[str], Vector]]:
    """Parts of equal vector (within ``eps`` in every coordinate), in order of appearance."""
    out: list[tuple[list[str], Vector]] = []
    for name in names:
        v = tuple(float(x) for x in vectors[name])
        for members, w in out:
            if all(abs(a - b) <= eps for a, b in zip(v, w, strict=True)):
                members.append(name)
                break
        else:
            out.append(([name], v))
    return out


def _relative(
    clusters: list[tuple[list[str], Vector]], eps: float, base: str | None
) -> tuple[tuple[str, ...], list[tuple[tuple[str, ...], Vector]]]:
    """The held group (the base's, else the one that does not move, else the first) and the
    others' vectors relative to it."""
    first = [c for c in clusters if base in c[0]]
    still = [c for c in clusters if all(abs(x) <= eps for x in c[1])]
    held, ref = (first or still or clusters)[0]
    moving = [
        (tuple(members), tuple(a - b for a, b in zip(v, ref, strict=True)))
        for members, v in clusters
        if members is not held
    ]
    return tuple(held), moving


def _segments(
    node: Node, tol: Tolerance, base: str | None = None
) -> list[tuple[int, tuple[str, ...], list[tuple[tuple[str, ...], Vector]]]]:
    """The path segments that are moves: (waypoint index, held parts, moving groups)."""
    eps = tol.roundoff * _scale(node)
    out = []
    for i in range(1, len(node.path)):
        a, b = node.path[i - 1], node.path[i]
        step = {n: tuple(y - x for x, y in zip(a[n], b[n], strict=True)) for n in node.parts}
        clusters = _clusters(node.parts, step, eps)
        if len(clusters) > 1:
            held, moving = _relative(clusters, eps, base)
            out.append((i, held, moving))
    return out


def _escape(
    node: Node, tol: Tolerance, base: str | None = None
) -> tuple[tuple[str, ...], list[tuple[tuple[str, ...], Vector]]] | None:
    """The move out: (held parts, moving groups), or ``None`` when nothing comes apart."""
    groups = node.groups()
    if len(groups) < 2 or node.escape is None:
        return None
    esc = node.escape
    clusters = [(list(g), tuple(float(x) for x in esc[g[0]])) for g in groups]
    fastest = max(abs(x) for _, v in clusters for x in v)
    return _relative(clusters, tol.roundoff * fastest, base)


def node_moves(node: Node, tol: Tolerance = DEFAULT_TOLERANCE) -> int:
    """Moves of one node's separation, in BurrTools' level convention (:func:`count_moves`).

    Parameters
    ----------
    node : PlanNode
        Its children are not counted (each is a separation of its own).
    tol : Tolerance
        ``tol.roundoff``: displacements that differ by less than it times the plan's size
        (its largest coordinate, at least 1) are equal.

    Returns
    -------
    int

    Examples
    --------
    >>> from assemblyplan.plans import PlanNode
    >>> o = (0.0, 0.0)
    >>> node_moves(PlanNode(("A", "B"), ({"A": o, "B": o},), {"A": o, "B": (1.0, 0.0)}))
    1
    >>> together = ({"A": o, "B": o}, {"A": (1.0, 0.0), "B": (1.0, 0.0)})  # no move
    >>> node_moves(PlanNode(("A", "B"), together, {"A": o, "B": (0.0, 1.0)}))
    1
    >>> alone = ({"A": o},)
    >>> node_moves(PlanNode(("A",), alone, {"A": o})), node_moves(PlanNode(("A",), alone))
    (0, 0)
    """
    return count_moves(len(_segments(node, tol)), _escape(node, tol) is not None)


def separations(tree: Node | None) -> list[tuple[int, tuple[int, ...], Node]]:
    """The nodes of a tree in prefix order with their separation number (0 for a node that
    takes nothing apart) and their place (child indices from the root); without recursion.

    Examples
    --------
    >>> from assemblyplan.plans import PlanNode
    >>> o = (0.0,)
    >>> leaf = PlanNode(("B", "C"), ({"B": o, "C": o},), {"B": o, "C": (1.0,)})
    >>> root = PlanNode(("A", "B", "C"), ({"A": o, "B": o, "C": o},),
    ...                 {"A": o, "B": (1.0,), "C": (1.0,)}, (leaf,))
    >>> [(k, where, node.parts) for k, where, node in separations(root)]
    [(1, (), ('A', 'B', 'C')), (2, (0,), ('B', 'C'))]
    """
    out: list[tuple[int, tuple[int, ...], Node]] = []
    number = 0
    stack: list[tuple[tuple[int, ...], Node]] = [] if tree is None else [((), tree)]
    while stack:
        where, node = stack.pop()
        separates = node.escape is not None and len(node.groups()) > 1
        if separates:
            number += 1
        out.append((number if separates else 0, where, node))
        stack.extend(((*where, i), c) for i, c in reversed(list(enumerate(node.children))))
    return out


def _whole(x: float, tol: Tolerance) -> bool:
    return abs(x - round(x)) <= tol.integral


def _on_axis(motion: Motion, tol: Tolerance) -> int | None:
    """The axis of a grid motion (a whole number of units along one axis, or an escape along
    one axis), else ``None``."""
    v = motion.vector
    big = max(abs(x) for x in v)
    axes = [k for k, x in enumerate(v) if abs(x) > tol.integral * (big if motion.out else 1.0)]
    if len(axes) != 1 or len(v) > len(AXES):
        return None
    if motion.out:
        return axes[0]
    return axes[0] if _whole(v[axes[0]], tol) and round(v[axes[0]]) != 0 else None


def _number(x: float, digits: int) -> str:
    text = f"{round(x, digits):.{digits}f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def _grid_text(motion: Motion, tol: Tolerance) -> str:
    axis = _on_axis(motion, tol)
    assert axis is not None
    value = motion.vector[axis]
    sign = "+" if value > 0 else "-"
    names = ",".join(motion.parts)
    if motion.out:
        return f"{names} out {sign}{AXES[axis]}"
    return f"{names} {sign}{AXES[axis]} {abs(round(value))}"


def _general_text(motion: Motion) -> str:
    names = ",".join(motion.parts)
    direction = "(" + ", ".join(_number(x, 3) for x in motion.direction) + ")"
    if motion.out:
        return f"{names} out along {direction}"
    return f"{names} by {motion.distance:.4g} along {direction}"


def plan_steps(
    tree: Node | None, base: str | None = None, tol: Tolerance = DEFAULT_TOLERANCE
) -> tuple[Step, ...]:
    """Every move of a plan tree, numbered per separation, in one notation.

    Parameters
    ----------
    tree : PlanNode or None
        The plan's tree (``None``: no steps).
    base : str or None
        The assembly's base part: held still in every move of a node that holds it.
    tol : Tolerance
        ``tol.roundoff`` as for :func:`node_moves`; ``tol.integral``: a displacement within it
        of a whole number along one axis (the other coordinates within it of 0) is a grid
        move, and an escape velocity whose other coordinates are within it (relative to its
        largest) of 0 leaves along one axis.

    Returns
    -------
    tuple of Step
        In the order of the separations, each one's moves in order; ``len`` of the steps of a
        separation is its :func:`node_moves`.

    Examples
    --------
    >>> from assemblyplan.plans import PlanNode
    >>> o = (0.0, 0.0)
    >>> leaf = PlanNode(("B", "C"), ({"B": (0.0, 1.0), "C": (0.0, 1.0)},),
    ...                 {"B": o, "C": (1.0, 0.0)})
    >>> root = PlanNode(("A", "B", "C"), ({"A": o, "B": o, "C": o},
    ...                                   {"A": o, "B": (0.0, 1.0), "C": (0.0, 1.0)}),
    ...                 {"A": o, "B": (1.0, 0.0), "C": (1.0, 0.0)}, (leaf,))
    >>> [(s.separation, s.index, s.text) for s in plan_steps(root)]
    [(1, 1, 'B,C +y 1'), (1, 2, 'B,C out +x'), (2, 1, 'C out +x')]
    >>> s = plan_steps(root)[0]
    >>> s.parts, s.held, s.displacement, s.distance, s.node, s.segment
    (('B', 'C'), ('A',), (0.0, 1.0), 1.0, (), 1)
    >>> [s.text for s in plan_steps(root, base="C")]  # C held still: the others move
    ['A -y 1', 'A out -x', 'B out -x']
    >>> plan_steps(None)
    ()
    """
    raw: list[tuple[int, int, tuple[int, ...], int | None, tuple[str, ...], list[Motion]]] = []
    for number, where, node in separations(tree):
        if number == 0:
            continue
        index = 0
        for i, held, moving in _segments(node, tol, base):
            index += 1
            raw.append((number, index, where, i, held, [Motion(g, v) for g, v in moving]))
        escape = _escape(node, tol, base)
        assert escape is not None  # the node separates
        held, moving = escape
        raw.append((number, index + 1, where, None, held, [Motion(g, v, True) for g, v in moving]))
    grid = all(_on_axis(m, tol) is not None for *_, motions in raw for m in motions)
    return tuple(
        Step(
            number,
            index,
            where,
            segment,
            held,
            tuple(motions),
            "; ".join(_grid_text(m, tol) if grid else _general_text(m) for m in motions),
        )
        for number, index, where, segment, held, motions in raw
    )
