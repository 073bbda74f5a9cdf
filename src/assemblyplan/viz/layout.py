"""Where the pictures of a plan put removed parts: the base stays, the rest is laid out around it.

A plan (``docs/formats.md``, "Plan files") takes groups of parts out of the assembly one separation
at a time. Its
pictures hold the base fixed and play every node of the plan relative to the node's *anchor*:
the base when the node has it, else its parent's anchor when the node has that part, else its
first part in the assembly's order (as :meth:`assemblyplan.problem.Assembly.subassembly` picks a
base). Only relative motion matters to a plan, so subtracting the anchor's waypoints and
velocity from every part's shows the same motion. Each group that a node's escape takes away
from the anchor's group is then *put aside*: moved to a place of its own beside the assembly,
where it stays (and where, when the plan takes it apart in turn, its own node is played).

:func:`layout` is a pure function of the plan, the parts' bounding boxes and the base, so that
every view of a plan (animations, storyboards, interactive pages) can put the parts at the same
places. Places are filled in the order of removal (the plan's nodes depth first, each node's
groups in order): each group's box (its parts as they leave, together with every waypoint of
the nodes that later take it apart in place) goes, by :func:`put_aside`, next to a box already
placed (the assembly's own, or an earlier group's), apart from all of them as the picture
shows them (``gap`` from the assembly, less between small parts), where the boxes together stay
most compact, preferably on the side the group left by. Groups are moved along a plane of two
axes; in 3D the third axis is centred on the assembly, and the pictures choose the plane the
camera looks at most directly (:func:`assemblyplan.viz.draw3d.picture_plane`) and compare the
boxes as the camera sees them.

Examples
--------
>>> import numpy as np
>>> from assemblyplan.plans import Plan, PlanNode
>>> from assemblyplan.viz.layout import layout
>>> bounds = {"A": np.array([[0.0, 0], [1, 1]]), "B": np.array([[1.0, 0], [2, 1]])}
>>> zero = {"A": (0.0, 0.0), "B": (0.0, 0.0)}
>>> plan = Plan("disassemblable", PlanNode(("A", "B"), (zero,), {"A": (-1, 0), "B": (0, 0)}))
>>> lay = layout(plan, bounds, "A")
>>> [(s.anchor, s.groups) for s in lay.stages]  # B leaves A, the base, to the right
[('A', (('A',), ('B',)))]
>>> r = lay.removals[0]
>>> r.parts, r.direction.tolist()
(('B',), [1.0, 0.0])
>>> bool(r.box[0, 0] >= bounds["A"][1, 0] + lay.gap)  # put aside right of A, a gap apart
True
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from assemblyplan.errors import InputError
from assemblyplan.plans import Plan, PlanNode

__all__ = ["PARK_GAP", "Layout", "Removal", "Stage", "layout", "put_aside"]

FloatArray = NDArray[np.float64]

PARK_GAP = 0.12
"""Room between the places of put-aside groups and the assembly, as a fraction of its size."""

LEAST_GAP = 0.35
"""The gap between two small places, as a fraction of ``gap`` (room for their labels)."""

WIDE = 0.75
"""The shape the places together keep to: height (along the second axis of the plane) over
width."""

CORNER_WEIGHT = 1.5
"""Cost of a place on the far side from where its group left (half of it at right angles)."""

DISTANCE_WEIGHT = 0.25
"""Cost of a place's distance from the assembly's centre, per assembly size."""


@dataclass(frozen=True, eq=False)
class Stage:
    """One node of the plan as the pictures play it, relative to its anchor.

    Attributes
    ----------
    where : str
        The node's place in the plan, e.g. ``"plan.tree.children[0]"``.
    parts : tuple of str
        The node's parts, in the plan's order.
    anchor : str
        The part held still while the node plays.
    path : tuple of dict of str to (D,) float array
        The node's waypoints minus the anchor's (the anchor at 0 in every one).
    escape : dict of str to (D,) float array or None
        Escape velocities minus the anchor's; ``None`` when the node is stuck.
    groups : tuple of tuple of str
        Parts of equal escape velocity, the anchor's group first (the node's parts as one
        group when it is stuck).
    removals : tuple of int
        Indices in :attr:`Layout.removals` of ``groups[1:]``, the groups put aside.
    parent : int
        Index of the parent's stage, -1 for the root.
    """

    where: str
    parts: tuple[str, ...]
    anchor: str
    path: tuple[dict[str, FloatArray], ...]
    escape: dict[str, FloatArray] | None
    groups: tuple[tuple[str, ...], ...]
    removals: tuple[int, ...]
    parent: int


@dataclass(frozen=True, eq=False)
class Removal:
    """One group taken away from its node's anchor, and the place it is put aside at.

    Attributes
    ----------
    stage : int
        Index of the stage (:attr:`Layout.stages`) whose escape removes the group.
    parts : tuple of str
    direction : (D,) float array
        Unit direction of the group's escape relative to the anchor.
    offsets : dict of str to (D,) float array
        Where each of its parts is drawn once put aside: its offset from its input placement.
    box : (2, D) float array
        The place: the group's parts at ``offsets``, and the motion of the nodes that take it
        apart there.
    """

    stage: int
    parts: tuple[str, ...]
    direction: FloatArray
    offsets: dict[str, FloatArray]
    box: FloatArray


@dataclass(frozen=True, eq=False)
class Layout:
    """The plan's nodes as played, and the places of the groups put aside.

    Attributes
    ----------
    stages : tuple of Stage
        The plan's nodes, depth first (the order they are played in).
    removals : tuple of Removal
        Every group put aside, in order of removal.
    centre : (2, D) float array
        The assembly's own place: its parts and every waypoint of the nodes played in place
        (those that keep the base).
    plane : (int, int)
        The two axes along which places are laid out.
    gap : float
        Room kept between places.
    """

    stages: tuple[Stage, ...]
    removals: tuple[Removal, ...]
    centre: FloatArray
    plane: tuple[int, int]
    gap: float


def _vector(v: Sequence[float], dim: int, where: str) -> FloatArray:
    a = np.asarray(v, dtype=np.float64)
    if a.shape != (dim,) or not np.all(np.isfinite(a)):
        raise InputError(f"{where} must be {dim} finite numbers; got {list(v)}")
    return a


def _box(points: Sequence[FloatArray]) -> FloatArray:
    """``(2, D)`` box of ``(2, D)`` boxes."""
    stacked = np.array(points)
    return np.array([stacked[:, 0].min(axis=0), stacked[:, 1].max(axis=0)])


def _read_stages(
    plan: Plan, bounds: Mapping[str, FloatArray], base: str
) -> tuple[list[Stage], list[list[int]]]:
    """The plan's nodes depth first as stages (``removals`` still empty), and their children."""
    if plan.tree is None:
        return [], []
    dim = next(iter(bounds.values())).shape[1]
    order = {n: i for i, n in enumerate(bounds)}
    stages: list[Stage] = []
    children: list[list[int]] = []
    todo: list[tuple[PlanNode, str, str, int]] = [(plan.tree, "plan.tree", base, -1)]
    while todo:
        node, where, inherited, parent = todo.pop()
        unknown = [p for p in node.parts if p not in order]
        if unknown:
            raise InputError(f"{where}.parts names parts the assembly does not have: {unknown}")
        names = list(node.parts)
        if base in names:
            anchor = base
        elif inherited in names:
            anchor = inherited
        else:
            anchor = min(names, key=order.__getitem__)
        waypoints = [
            {n: _vector(w[n], dim, f"{where}.path[{i}][{n!r}]") for n in names}
            for i, w in enumerate(node.path)
        ] or [{n: np.zeros(dim) for n in names}]
        path = tuple({n: w[n] - w[anchor] for n in names} for w in waypoints)
        escape = None
        groups: list[list[str]] = [names]
        if node.escape is not None:
            vel = {n: _vector(node.escape[n], dim, f"{where}.escape[{n!r}]") for n in names}
            escape = {n: vel[n] - vel[anchor] for n in names}
            by: dict[tuple[float, ...], list[str]] = {}
            for n in names:
                by.setdefault(tuple(vel[n].tolist()), []).append(n)
            groups = sorted(by.values(), key=lambda g: anchor not in g)
        index = len(stages)
        stages.append(
            Stage(where, tuple(names), anchor, path, escape, tuple(map(tuple, groups)), (), parent)
        )
        children.append([])
        if parent >= 0:
            children[parent].append(index)
        for i in reversed(range(len(node.children))):
            todo.append((node.children[i], f"{where}.children[{i}]", anchor, index))
    return stages, children


def _footprint(
    k: int, stages: Sequence[Stage], children: Sequence[list[int]], bounds: Mapping[str, FloatArray]
) -> FloatArray:
    """Box of stage ``k``'s parts over its waypoints and those of the stages that keep its
    anchor (played in the same place), in the frame of its anchor at its input placement."""
    boxes: list[FloatArray] = []
    chain = [k]
    while chain:
        i = chain.pop()
        s = stages[i]
        boxes.extend(bounds[p] + w[p] for w in s.path for p in s.parts)
        chain.extend(c for c in children[i] if stages[c].anchor == s.anchor)
    return _box(boxes)


def _rects(boxes: FloatArray, screen: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Middles and half sizes of the rectangles that ``(n, 2, D)`` boxes project to."""
    mid = (boxes[:, 0] + boxes[:, 1]) / 2 @ screen.T
    half = (boxes[:, 1] - boxes[:, 0]) / 2 @ np.abs(screen).T
    return mid, half


def put_aside(
    placed: Sequence[FloatArray],
    box: FloatArray,
    direction: FloatArray,
    plane: tuple[int, int],
    gap: float,
    screen: FloatArray | None = None,
) -> FloatArray:
    """The shift that puts ``box`` beside the ``placed`` boxes, apart from each.

    The boxes are compared as the picture shows them: the rectangles they project to by
    ``screen`` (rows: the picture's horizontal and vertical directions; by default the axes of
    ``plane``). The box is first centred on ``placed[0]`` along the axes outside ``plane``; then
    the candidates are its rectangle against a side of a placed one, a gap apart (``gap`` from
    ``placed[0]``; from the others ``gap`` times the larger of the two rectangles' diagonals
    per that of ``placed[0]``, at least :data:`LEAST_GAP`, so small parts lie closer),
    aligned with its low end, middle or high end, reached by a shift along the axes of
    ``plane``. Of the candidates no nearer than
    half their gap to any placed rectangle the cheapest is taken: the size of the
    rectangle around all (the larger of its width and its height over :data:`WIDE`) per that
    of ``placed[0]``, plus :data:`CORNER_WEIGHT` times ``1 - cos`` of the angle between
    ``direction`` and the way from the middle of ``placed[0]`` to the candidate's, plus
    :data:`DISTANCE_WEIGHT` times that distance per size of ``placed[0]``. Ties: the first.

    Parameters
    ----------
    placed : sequence of (2, D) float arrays
        The boxes already placed, the assembly's first.
    box : (2, D) float array
        The box to place, where it is now.
    direction : (D,) float array
        Where the box's group went (zeros: anywhere).
    plane : (int, int)
        The axes the shift moves along.
    gap : float
        Room kept from ``placed[0]``.
    screen : (2, D) float array or None
        Orthonormal rows onto which the boxes are projected; ``None``: the axes of ``plane``.
        The projection of ``plane`` must not be flat.

    Returns
    -------
    (D,) float array

    Examples
    --------
    >>> import numpy as np
    >>> unit = np.array([[0.0, 0.0], [1.0, 1.0]])
    >>> put_aside([unit], unit, np.array([0.0, 1.0]), (0, 1), 0.5).tolist()  # above it
    [0.0, 1.5]
    >>> put_aside([unit, unit + [0, 1.5]], unit, np.array([0.0, 1.0]), (0, 1), 0.5).tolist()
    [1.5, 1.5]
    >>> cube = np.array([[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]])  # in 3D along x and z
    >>> put_aside([cube], cube + [0, 2, 0], np.array([1.0, 0.0, 0.0]), (0, 2), 0.5).tolist()
    [1.5, -2.0, 0.0]
    """
    boxes = np.array(placed, dtype=np.float64)
    box = np.asarray(box, dtype=np.float64)
    dim = box.shape[1]
    axes = list(plane)
    if screen is None:
        screen = np.eye(dim)[axes]
    screen = np.asarray(screen, dtype=np.float64)
    shift = np.zeros(dim)
    outside = [k for k in range(dim) if k not in axes]
    centre = (boxes[0, 0] + boxes[0, 1]) / 2
    shift[outside] = (centre - (box[0] + box[1]) / 2)[outside]
    mids, halves = _rects(boxes, screen)
    (mid,), (half,) = _rects((box + shift)[None], screen)
    c = []
    sizes = np.linalg.norm(halves, axis=1)
    ratio = np.maximum(sizes, np.linalg.norm(half)) / (sizes[0] or 1.0)
    room = gap * np.clip(ratio, LEAST_GAP, 1.0)
    for m, h, g in zip(mids, halves, room, strict=True):
        for a, b in ((0, 1), (1, 0)):
            for side in (m[a] + h[a] + g + half[a], m[a] - h[a] - g - half[a]):
                for along in (m[b] - h[b] + half[b], m[b], m[b] + h[b] - half[b]):
                    point = np.empty(2)
                    point[a], point[b] = side, along
                    c.append(point)
    cand = np.array(c)
    near = np.abs(cand[:, None, :] - mids[None]) < halves[None] + half + (room / 2)[None, :, None]
    clash = np.all(near, axis=2).any(axis=1)
    lo = np.minimum((mids - halves).min(axis=0), cand - half)
    hi = np.maximum((mids + halves).max(axis=0), cand + half)
    wide = np.array([1.0, WIDE])
    side0 = float(np.max(2 * halves[0] / wide)) or 1.0
    cost = np.max((hi - lo) / wide, axis=1) / side0
    way = cand - mids[0]
    dist = np.linalg.norm(way, axis=1)
    u = screen @ np.asarray(direction, dtype=np.float64)
    if np.any(u):
        cos = way @ (u / np.linalg.norm(u)) / np.where(dist > 0, dist, 1.0)
        cost = cost + CORNER_WEIGHT * (1.0 - cos)
    cost = cost + DISTANCE_WEIGHT * dist / (float(np.linalg.norm(2 * halves[0])) or 1.0)
    cost[clash] = np.inf
    best = int(np.argmin(cost))  # the first of equal costs; a free candidate always exists
    move = np.linalg.solve(screen[:, axes], cand[best] - mid)
    shift[axes] += move
    return shift


def layout(
    plan: Plan,
    bounds: Mapping[str, FloatArray],
    base: str,
    *,
    plane: tuple[int, int] | None = None,
    screen: FloatArray | None = None,
    gap: float | None = None,
) -> Layout:
    """The plan's nodes as the pictures play them and the places of the groups put aside.

    Parameters
    ----------
    plan : Plan
        A plan of the assembly (one without a tree has no stages).
    bounds : mapping of str to (2, D) float array
        Every part's bounding box at its input placement, in the assembly's order.
    base : str
        The part held fixed.
    plane : (int, int) or None
        The axes to lay the places out along; ``None``: ``(0, 1)`` in 2D, ``(0, 2)`` (x and
        z) in 3D.
    screen : (2, D) float array or None
        How the picture projects the places (:func:`put_aside`), e.g. a camera's right and up
        directions; ``None``: the axes of ``plane``.
    gap : float or None
        Room between the assembly and the places (:func:`put_aside`); ``None``:
        :data:`PARK_GAP` times the diagonal of the assembly's bounding box.

    Returns
    -------
    Layout

    Raises
    ------
    InputError
        The plan names a part that ``bounds`` does not have, or a vector of the wrong length.
    """
    boxes = {n: np.asarray(b, dtype=np.float64) for n, b in bounds.items()}
    dim = next(iter(boxes.values())).shape[1]
    whole = _box(list(boxes.values()))
    size = float(np.linalg.norm(whole[1] - whole[0])) or 1.0
    axes = plane if plane is not None else ((0, 1) if dim == 2 else (0, dim - 1))
    room = PARK_GAP * size if gap is None else float(gap)
    stages, children = _read_stages(plan, boxes, base)
    if not stages:
        return Layout((), (), whole, axes, room)
    centre = _box([whole, _footprint(0, stages, children, boxes)])
    placed = [centre]
    current = {n: np.zeros(dim) for n in boxes}
    removals: list[Removal] = []
    done: list[Stage] = []
    for k, s in enumerate(stages):
        origin = current[s.anchor].copy()
        last = s.path[-1]
        for p in s.parts:
            current[p] = origin + last[p]
        mine = []
        for g in s.groups[1:]:
            assert s.escape is not None  # a stuck stage has one group
            leaving = [boxes[p] + current[p] for p in g]
            for c in children[k]:
                kid = stages[c]
                if set(kid.parts) <= set(g):
                    foot = _footprint(c, stages, children, boxes)
                    leaving.append(foot + current[kid.anchor])
            here = _box(leaving)
            velocity = s.escape[g[0]]
            direction = velocity / np.linalg.norm(velocity)
            shift = put_aside(placed, here, direction, axes, room, screen)
            placed.append(here + shift)
            offsets = {p: current[p] + shift for p in g}
            current.update(offsets)
            mine.append(len(removals))
            removals.append(Removal(k, g, direction, offsets, here + shift))
        done.append(
            Stage(s.where, s.parts, s.anchor, s.path, s.escape, s.groups, tuple(mine), s.parent)
        )
    return Layout(tuple(done), tuple(removals), centre, axes, room)
