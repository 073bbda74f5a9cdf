"""Where every part is before and after each step of a plan, removed parts laid out apart.

The viewer (:mod:`assemblyplan.viz.html`) shows one pose per step of
:meth:`~assemblyplan.plans.Plan.steps`: pose 0 is the assembly as placed, pose ``k`` is where
every part is after step ``k``. A path move ends at its waypoint (a segment that is no move is
taken with the next step). A child's waypoints are in the frame of the input file "as if the
other groups were gone" (the plan files of ``docs/formats.md``); it is shown where its group went,
shifted by the
group's displacement in the moves out of its ancestors.

The move out runs each group along its escape velocity for one time ``t``, long enough that
the bounding box of every moving group is :data:`LAYOUT_MARGIN` times the assembly's size
clear of every other group of the node and of every part outside the node (the parts taken
out before, where they were laid): so parts taken out one after the other along one direction
line up instead of piling on one spot. It is the least such ``t`` from which the groups that
part slowest are that margin apart (:func:`clear_time`): bounding boxes moving at constant
velocities overlap during one interval of time per pair, so the answer is the first time
after ``t`` outside all those intervals.

Examples
--------
>>> from assemblyplan.problem import make_assembly, planar_part
>>> from assemblyplan.plans import Plan, PlanNode
>>> sq = lambda x: [[x, 0], [x + 1, 0], [x + 1, 1], [x, 1]]
>>> asm = make_assembly("row", 2, [planar_part("A", sq(0)), planar_part("B", sq(1)),
...                                planar_part("C", sq(2))])
>>> o = (0.0, 0.0)
>>> leaf = PlanNode(("B", "C"), ({"B": o, "C": o},), {"B": o, "C": (1.0, 0.0)})
>>> root = PlanNode(("A", "B", "C"), ({"A": o, "B": o, "C": o},),
...                 {"A": o, "B": (1.0, 0.0), "C": (1.0, 0.0)}, (leaf,))
>>> poses = plan_poses(asm, Plan("disassemblable", root))
>>> [s.text for s in poses.steps], len(poses.offsets)
(['B,C out +x', 'C out +x'], 3)
>>> [round(float(poses.offsets[k]["C"][0]), 3) for k in range(3)]  # C clear of B, laid apart
[0.0, 0.632, 1.265]
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from assemblyplan.errors import InputError
from assemblyplan.plans import Plan
from assemblyplan.problem import Assembly
from assemblyplan.steps import Node, Step, plan_steps, separations

__all__ = ["LAYOUT_MARGIN", "Poses", "clear_time", "plan_poses"]

FloatArray = NDArray[np.float64]

LAYOUT_MARGIN = 0.2
"""Gap between the bounding boxes of a group taken out and everything else, as a fraction of
the assembly's size (the diagonal of its bounding box)."""


@dataclass(frozen=True, eq=False)
class Poses:
    """The poses of a plan's steps.

    Attributes
    ----------
    steps : tuple of Step
        :meth:`~assemblyplan.plans.Plan.steps` of the plan, with the assembly's base held.
    offsets : tuple of dict of str to (D,) float array
        ``len(steps) + 1`` poses: every part's offset from its placement, at the start and
        after each step.
    active : tuple of frozenset of str
        Per pose, the parts of the separation of the step that leads to it (pose 0: of the
        first step); every part when there is no step.
    """

    steps: tuple[Step, ...]
    offsets: tuple[dict[str, FloatArray], ...]
    active: tuple[frozenset[str], ...]


def clear_time(
    boxes: Sequence[FloatArray],
    velocities: Sequence[FloatArray],
    margin: float,
    start: float = 0.0,
) -> float:
    """The first time from ``start`` at which no two boxes moving at different velocities are
    within ``margin`` of each other along every axis.

    Parameters
    ----------
    boxes : sequence of (2, D) float arrays
        Lower and upper corners at time 0.
    velocities : sequence of (D,) float arrays
    margin : float
    start : float

    Returns
    -------
    float
        Pairs of equal velocity are never apart if they start together, and are left out.

    Examples
    --------
    >>> import numpy as np
    >>> unit = np.array([[0.0, 0.0], [1.0, 1.0]])
    >>> still, right = np.zeros(2), np.array([1.0, 0.0])
    >>> clear_time([unit, unit + [1, 0]], [still, right], 0.5)  # a gap of 0.5 opens
    0.5
    >>> left = unit + [-3, 0]  # clear at first; from 1.5 to 4.5 it passes through
    >>> clear_time([unit, left], [still, right], 0.5), clear_time([unit, left], [still, right],
    ...                                                           0.5, start=2.0)
    (0.0, 4.5)
    >>> clear_time([unit, unit + [0, 3]], [still, right], 0.5, start=0.25)  # clear already
    0.25
    """
    blocked: list[tuple[float, float]] = []
    for i in range(len(boxes)):
        for j in range(i + 1, len(boxes)):
            w = np.asarray(velocities[i], dtype=np.float64) - velocities[j]
            if not np.any(w):
                continue
            lo, hi = -math.inf, math.inf  # times at which the pair is within the margin
            for k in range(len(w)):
                # box i relative to box j: [lo_i + t w, hi_i + t w] against [lo_j, hi_j]
                below = boxes[j][1][k] + margin - boxes[i][0][k]  # lo_i + t w < hi_j + m
                above = boxes[j][0][k] - margin - boxes[i][1][k]  # hi_i + t w > lo_j - m
                if w[k] == 0:
                    if not (below > 0 and above < 0):
                        lo, hi = math.inf, -math.inf
                    continue
                a, b = sorted((above / w[k], below / w[k]))
                lo, hi = max(lo, a), min(hi, b)
            if lo < hi:
                blocked.append((lo, hi))
    t = start
    moved = True
    while moved:
        moved = False
        for lo, hi in blocked:
            if lo < t < hi:
                t, moved = hi, True
    return float(t)


def _vector(v: Sequence[float], dim: int, where: str) -> FloatArray:
    a = np.asarray(v, dtype=np.float64)
    if a.shape != (dim,) or not np.all(np.isfinite(a)):
        raise InputError(f"{where} must be {dim} finite numbers; got {list(v)}")
    return a


def _address(where: tuple[int, ...]) -> str:
    return "plan.tree" + "".join(f".children[{i}]" for i in where)


def _check(assembly: Assembly, node: Node, where: str) -> None:
    unknown = [p for p in node.parts if p not in assembly.names]
    if unknown:
        raise InputError(f"{where}.parts names parts the assembly does not have: {unknown}")
    dim = assembly.dimension
    for i, w in enumerate(node.path):
        for n in node.parts:
            _vector(w[n], dim, f"{where}.path[{i}][{n!r}]")
    if node.escape is not None:
        for n in node.parts:
            _vector(node.escape[n], dim, f"{where}.escape[{n!r}]")


def _box(
    bounds: Mapping[str, FloatArray], offsets: Mapping[str, FloatArray], group: Sequence[str]
) -> FloatArray:
    """The bounding box of a group of parts at their offsets."""
    return np.array(
        [
            np.min([bounds[n][0] + offsets[n] for n in group], axis=0),
            np.max([bounds[n][1] + offsets[n] for n in group], axis=0),
        ]
    )


def plan_poses(assembly: Assembly, plan: Plan) -> Poses:
    """Every part's offset at the start and after each step of ``plan``.

    Parameters
    ----------
    assembly : Assembly
    plan : Plan
        A plan of ``assembly`` (without a tree: one pose, no step).

    Returns
    -------
    Poses

    Raises
    ------
    InputError
        The plan names a part the assembly does not have, or has a vector of the wrong length.
    """
    dim = assembly.dimension
    names = assembly.names
    bounds = {p.name: p.bounds for p in assembly.parts}
    margin = LAYOUT_MARGIN * assembly.scale
    steps = plan_steps(plan.tree, assembly.base)
    current = {n: np.zeros(dim) for n in names}
    offsets: list[dict[str, FloatArray]] = [dict(current)]
    active: list[frozenset[str]] = []
    shifts: dict[tuple[int, ...], dict[str, FloatArray]] = {(): dict(current)}
    by_separation: dict[int, list[Step]] = {}
    for s in steps:
        by_separation.setdefault(s.separation, []).append(s)
    for number, where, node in separations(plan.tree):
        _check(assembly, node, _address(where))
        shift = shifts.pop(where)
        path = [
            {n: np.asarray(w[n], dtype=np.float64) + shift[n] for n in node.parts}
            for w in node.path
        ]
        after = dict(shift)
        for step in by_separation.get(number, []) if number else []:
            if step.segment is not None:
                current.update(path[step.segment])
            else:
                current.update(path[-1])
                after = _out(node, current, bounds, margin)
            offsets.append(dict(current))
            active.append(frozenset(node.parts))
        if number:
            after = {n: shift[n] + after[n] for n in node.parts}
        for i, child in enumerate(node.children):
            kid = {n: np.zeros(dim) for n in child.parts}
            kid.update({n: after[n] for n in child.parts if n in after})
            shifts[(*where, i)] = kid
    if not active:
        active = [frozenset(names)]
    return Poses(steps, tuple(offsets), (active[0], *active))


def _out(
    node: Node,
    current: dict[str, FloatArray],
    bounds: Mapping[str, FloatArray],
    margin: float,
) -> dict[str, FloatArray]:
    """Move the node's groups out along their escape velocities (``current`` updated); the
    displacement of each of the node's parts."""
    assert node.escape is not None
    groups = node.groups()
    vel = {n: np.asarray(node.escape[n], dtype=np.float64) for n in node.parts}
    inside = set(node.parts)
    others = [[n] for n in current if n not in inside]
    boxes = [_box(bounds, current, g) for g in (*groups, *others)]
    speeds = [vel[g[0]] for g in groups] + [np.zeros_like(vel[groups[0][0]]) for _ in others]
    relative = [
        float(np.linalg.norm(vel[a[0]] - vel[b[0]])) for a in groups for b in groups if a is not b
    ]
    slowest = min((r for r in relative if r > 0), default=0.0)
    start = margin / slowest if slowest > 0 else 0.0
    t = clear_time(boxes, speeds, margin, start)
    moved = {n: t * vel[n] for n in node.parts}
    for n in node.parts:
        current[n] = current[n] + moved[n]
    return moved
