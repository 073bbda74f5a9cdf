"""A plan tree (DESIGN.md §4) flattened into straight-line segments and frames to draw.

The motion is played as the plan describes it. A node first follows its ``path`` (one segment
per pair of consecutive waypoints), then every part moves with its ``escape`` velocity until
the bounding boxes of the groups (parts of equal velocity) are clear of each other by
:data:`ESCAPE_MARGIN` times the assembly size (:func:`escape_time`), and at least until the
two groups that part fastest have moved that far apart (so that groups already clear of each
other still visibly escape). Then each child (a group
of several parts still to be taken apart) is played in turn, depth first. A child's waypoints
are in the frame of the input file "as if the other groups were gone"; it is shown where its
group went, i.e. shifted by the escape displacement of the group (a common translation does
not change the relative motion). While a child plays, the parts outside it stay at their last
positions and are drawn faded. Should a child not start where its parent's path ended, a
``"reposition"`` segment joins the two.

Nothing here depends on the dimension D of the assembly (2 or 3): offsets, velocities and
bounding boxes are D-vectors and ``(2, D)`` boxes.

Frames are allocated to segments in proportion to the length of their motion (the largest
displacement of any part) with a minimum per segment, after a still "start" hold and before a
still "end" hold in which nothing is faded.

Examples
--------
>>> from assemblyplan.problem import make_assembly, planar_part
>>> from assemblyplan.plan import Plan, PlanNode, recursion_room
>>> from assemblyplan.viz.timeline import build_segments
>>> asm = make_assembly("two", 2, [planar_part("A", [[0, 0], [1, 0], [1, 1], [0, 1]]),
...                                planar_part("B", [[1, 0], [2, 0], [2, 1], [1, 1]])])
>>> zero = {"A": (0.0, 0.0), "B": (0.0, 0.0)}
>>> plan = Plan("disassemblable", PlanNode(("A", "B"), (zero,), {"A": (0, 0), "B": (1.0, 0)}))
>>> [(s.kind, s.label) for s in build_segments(asm, plan)]
[('escape', 'separate A | B')]
>>> build_segments(asm, plan)[0].end["B"].round(3).tolist()  # clear by 20% of the diagonal
[0.447, 0.0]
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from assemblyplan.errors import InputError
from assemblyplan.plan import Plan, PlanNode, recursion_room
from assemblyplan.problem import Assembly

__all__ = [
    "ARROW_LENGTH",
    "ESCAPE_MARGIN",
    "Frame",
    "Segment",
    "Timeline",
    "allocate_frames",
    "build_segments",
    "escape_time",
    "make_timeline",
]

FloatArray = NDArray[np.float64]
Offsets = Mapping[str, FloatArray]
Arrow = tuple[tuple[str, ...], FloatArray]

ESCAPE_MARGIN = 0.2
"""Groups escape until their bounding boxes are this fraction of the assembly size apart."""

ARROW_LENGTH = 0.22
"""The longest arrow of a segment, as a fraction of the assembly size."""


@dataclass(frozen=True, eq=False)
class Segment:
    """One straight-line simultaneous motion of the animation.

    Attributes
    ----------
    kind : str
        ``"move"`` (a path segment), ``"escape"``, ``"reposition"`` (joining a child that does
        not start where its parent ended) or ``"stuck"`` (a node without escape; no motion).
    label : str
        Short description, e.g. ``"move B+C"`` or ``"B+C: separate B | C"``.
    start, end : dict of str to (D,) float array
        Displayed offset of every part of the assembly at both ends.
    active : frozenset of str
        Parts of the plan node being taken apart; the others are drawn faded.
    arrows : tuple of (group, (D,) float array)
        Each moving group (its parts in plan order) and its direction of motion (displacement
        or escape velocity), scaled so that the longest is :data:`ARROW_LENGTH` times the
        assembly size.
    """

    kind: str
    label: str
    start: Offsets
    end: Offsets
    active: frozenset[str]
    arrows: tuple[Arrow, ...] = ()

    @property
    def length(self) -> float:
        """Largest displacement of any part over the segment."""
        if not self.start:
            return 0.0
        return max(float(np.linalg.norm(self.end[n] - self.start[n])) for n in self.start)

    def at(self, s: float) -> dict[str, FloatArray]:
        """Offsets a fraction ``s`` (0 to 1) of the way along the segment."""
        return {n: (1.0 - s) * self.start[n] + s * self.end[n] for n in self.start}


@dataclass(frozen=True, eq=False)
class Frame:
    """One picture: where every part is, which are faded, what arrows and title to show.

    Attributes
    ----------
    offsets : dict of str to (D,) float array
    faded : frozenset of str
    arrows : tuple of (group, (D,) float array)
    label : str
        The step, e.g. ``"step 2/3: separate A | B+C"``, ``"start"`` or ``"end"``.
    time : float
        Seconds since the start of the animation at which this picture is shown.
    """

    offsets: Offsets
    faded: frozenset[str]
    arrows: tuple[Arrow, ...]
    label: str
    time: float


def escape_time(
    boxes: Sequence[FloatArray], velocities: Sequence[FloatArray], margin: float
) -> float:
    """Time after which groups moving with ``velocities`` have boxes ``margin`` apart.

    For every pair of groups with different velocities, the pair is clear once, along some
    axis, the gap that their relative velocity opens reaches ``margin``; the answer is the
    latest of these pair times (0 when there is nothing to separate).

    Parameters
    ----------
    boxes : sequence of (2, D) float arrays
        Lower and upper corner of each group's bounding box at time 0.
    velocities : sequence of (D,) float arrays
    margin : float

    Returns
    -------
    float

    Examples
    --------
    >>> import numpy as np
    >>> unit = np.array([[0.0, 0.0], [1.0, 1.0]])
    >>> escape_time([unit, unit + [1, 0]], [np.zeros(2), np.array([2.0, 0.0])], 0.5)
    0.25
    >>> escape_time([unit], [np.zeros(2)], 0.5)
    0.0
    >>> cube = np.array([[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]])  # any dimension
    >>> escape_time([cube, cube], [np.zeros(3), np.array([0.0, 0.0, 1.0])], 0.5)
    1.5
    """
    worst = 0.0
    for i in range(len(boxes)):
        for j in range(i + 1, len(boxes)):
            w = np.asarray(velocities[i], dtype=np.float64) - velocities[j]
            if not np.any(w):
                continue
            (lo_i, hi_i), (lo_j, hi_j) = boxes[i], boxes[j]
            best = np.inf
            for k in np.flatnonzero(w):
                if w[k] > 0:  # i moves up along k relative to j
                    t = (margin + hi_j[k] - lo_i[k]) / w[k]
                else:
                    t = (margin + hi_i[k] - lo_j[k]) / -w[k]
                best = min(best, max(float(t), 0.0))
            worst = max(worst, best)
    return worst


def _short(names: Sequence[str], limit: int = 3) -> str:
    shown = "+".join(names[:limit])
    return shown + ("+…" if len(names) > limit else "")


def _scaled(arrows: list[tuple[tuple[str, ...], FloatArray]], size: float) -> tuple[Arrow, ...]:
    if not arrows:
        return ()
    longest = max(float(np.linalg.norm(v)) for _, v in arrows)
    return tuple((g, v * (ARROW_LENGTH * size / longest)) for g, v in arrows)


def _groups_by(names: Sequence[str], vectors: Mapping[str, FloatArray]) -> list[list[str]]:
    out: dict[tuple[float, ...], list[str]] = {}
    for n in names:
        out.setdefault(tuple(vectors[n].tolist()), []).append(n)
    return list(out.values())


def _vector(v: Sequence[float], dim: int, where: str) -> FloatArray:
    a = np.asarray(v, dtype=np.float64)
    if a.shape != (dim,) or not np.all(np.isfinite(a)):
        raise InputError(f"{where} must be {dim} finite numbers; got {list(v)}")
    return a


def build_segments(assembly: Assembly, plan: Plan) -> tuple[Segment, ...]:
    """The straight-line segments of the whole plan, in the order they are played.

    Parameters
    ----------
    assembly : Assembly
    plan : Plan
        A plan of ``assembly`` (a plan without a tree gives no segments).

    Returns
    -------
    tuple of Segment

    Raises
    ------
    InputError
        The plan names a part that the assembly does not have, or a vector of the wrong length.
    """
    if plan.tree is None:
        return ()
    dim = assembly.dimension
    size = assembly.scale
    known = set(assembly.names)
    part_bounds = {p.name: p.bounds for p in assembly.parts}
    current = {n: np.zeros(dim) for n in assembly.names}
    segments: list[Segment] = []

    def emit(
        kind: str,
        label: str,
        end: dict[str, FloatArray],
        active: frozenset[str],
        arrows: tuple[Arrow, ...],
    ) -> None:
        start = dict(current)
        full = {**start, **end}
        segments.append(Segment(kind, label, start, full, active, arrows))
        current.update(end)

    def play(node: PlanNode, shift: dict[str, FloatArray], where: str, root: bool) -> None:
        unknown = [p for p in node.parts if p not in known]
        if unknown:
            raise InputError(f"{where}.parts names parts the assembly does not have: {unknown}")
        active = frozenset(node.parts)
        prefix = "" if root else f"{_short(node.parts)}: "
        names = list(node.parts)
        path = [
            {n: _vector(w[n], dim, f"{where}.path[{i}][{n!r}]") + shift[n] for n in names}
            for i, w in enumerate(node.path)
        ]
        if any(not np.allclose(path[0][n], current[n]) for n in names):
            arrows = _motion_arrows(names, {n: path[0][n] - current[n] for n in names}, size)
            emit("reposition", f"{prefix}continue", path[0], active, arrows)
        for i in range(1, len(path)):
            step = {n: path[i][n] - path[i - 1][n] for n in names}
            moving = [n for n in names if np.any(step[n])]
            label = f"{prefix}move {_short(moving)}" if moving else f"{prefix}wait"
            emit("move", label, path[i], active, _motion_arrows(names, step, size))
        if node.escape is None:
            emit("stuck", f"{prefix}stuck", {}, active, ())
            return
        vel = {n: _vector(node.escape[n], dim, f"{where}.escape[{n!r}]") for n in names}
        groups = _groups_by(names, vel)
        boxes = [
            np.array(
                [
                    np.min([part_bounds[n][0] + current[n] for n in g], axis=0),
                    np.max([part_bounds[n][1] + current[n] for n in g], axis=0),
                ]
            )
            for g in groups
        ]
        speeds = [vel[g[0]] for g in groups]
        t = escape_time(boxes, speeds, ESCAPE_MARGIN * size)
        fastest = max(float(np.linalg.norm(a - b)) for a in speeds for b in speeds)
        if fastest > 0:  # groups already clear still move visibly apart
            t = max(t, ESCAPE_MARGIN * size / fastest)
        end = {n: current[n] + t * vel[n] for n in names}
        label = f"{prefix}separate " + " | ".join(_short(g, 2) for g in groups)
        emit("escape", label, end, active, _motion_arrows(names, vel, size))
        for i, child in enumerate(node.children):
            kid_shift = {n: shift[n] + t * vel[n] for n in names}
            kid_shift.update({n: np.zeros(dim) for n in child.parts if n not in kid_shift})
            play(child, kid_shift, f"{where}.children[{i}]", False)

    play(plan.tree, {n: np.zeros(dim) for n in assembly.names}, "plan.tree", True)
    return tuple(segments)


def _motion_arrows(
    names: Sequence[str], vectors: Mapping[str, FloatArray], size: float
) -> tuple[Arrow, ...]:
    groups = _groups_by(names, vectors)
    return _scaled([(tuple(g), vectors[g[0]]) for g in groups if np.any(vectors[g[0]])], size)


def allocate_frames(lengths: Sequence[float], total: int, minimum: int) -> list[int]:
    """Frames per segment: ``minimum`` each, the rest of ``total`` in proportion to ``lengths``.

    Largest remainders round up (ties: the earlier segment), so the counts add up to
    ``max(total, minimum * len(lengths))``.

    Examples
    --------
    >>> allocate_frames([1.0, 3.0, 0.0], 20, 2)
    [6, 12, 2]
    >>> allocate_frames([1.0, 1.0], 3, 2)
    [2, 2]
    """
    n = len(lengths)
    if n == 0:
        return []
    extra = max(total - minimum * n, 0)
    weights = np.asarray(lengths, dtype=np.float64)
    weights = weights / weights.sum() if weights.sum() > 0 else np.full(n, 1.0 / n)
    raw = extra * weights
    counts = np.floor(raw).astype(int)
    for k in np.argsort(-(raw - counts), kind="stable")[: extra - int(counts.sum())]:
        counts[k] += 1
    return [minimum + int(c) for c in counts]


@dataclass(frozen=True, eq=False)
class Timeline:
    """Segments, frames per segment and the still holds at both ends.

    Attributes
    ----------
    segments : tuple of Segment
    counts : list of int
        Frames of each segment (the last frame of a segment shows its end).
    hold : int
        Frames of the still start and end pictures.
    fps : float
    initial : dict of str to (D,) float array
        Offsets before the first segment.
    """

    segments: tuple[Segment, ...]
    counts: list[int]
    hold: int
    fps: float
    initial: Offsets

    @property
    def n_frames(self) -> int:
        """Total number of frames."""
        return 2 * self.hold + sum(self.counts)

    def _step(self, k: int) -> str:
        return f"step {k + 1}/{len(self.segments)}: {self.segments[k].label}"

    def start_frame(self) -> Frame:
        """The still start picture, with the arrows of the first motion."""
        if not self.segments:
            return Frame(self.initial, frozenset(), (), "no motion", 0.0)
        first = self.segments[0]
        faded = frozenset(self.initial) - first.active
        return Frame(self.initial, faded, first.arrows, "start", 0.0)

    def end_frame(self) -> Frame:
        """The still end picture: every part where it ended, nothing faded, no arrows."""
        offsets = self.segments[-1].end if self.segments else self.initial
        stuck = any(s.kind == "stuck" for s in self.segments)
        label = "end (some parts stuck)" if stuck else "end"
        if not self.segments:
            label = "no motion"
        return Frame(offsets, frozenset(), (), label, (self.n_frames - self.hold) / self.fps)

    def frames(self) -> list[Frame]:
        """Every frame of the animation, in order."""
        out = [self.start_frame()] * self.hold
        index = self.hold
        for k, (seg, count) in enumerate(zip(self.segments, self.counts, strict=True)):
            faded = frozenset(seg.start) - seg.active
            for j in range(count):
                s = (j + 1) / count
                out.append(Frame(seg.at(s), faded, seg.arrows, self._step(k), index / self.fps))
                index += 1
        out.extend([self.end_frame()] * self.hold)
        return out

    def key_frames(self, least: int = 4, most: int = 8) -> list[Frame]:
        """Between ``least`` and ``most`` pictures along the motion, for a storyboard.

        The key poses are the start, the end of every segment and the end. Each pose is
        labelled with the step that follows it and shows that step's arrows and faded parts
        (a picture part-way along a step shows the step under way). Poses are thinned evenly (first
        and last kept) when there are more than ``most``; pictures part-way along the motion
        are added when there are fewer than ``least``.
        """
        if not self.segments:
            return [self.end_frame()]
        first = self.start_frame()
        poses = [(0, Frame(first.offsets, first.faded, first.arrows, self._step(0), 0.0))]
        index = self.hold
        for k, (seg, count) in enumerate(zip(self.segments, self.counts, strict=True)):
            index += count
            if k + 1 < len(self.segments):
                nxt = self.segments[k + 1]
                faded = frozenset(seg.end) - nxt.active
                label = self._step(k + 1)
                frame = Frame(seg.end, faded, nxt.arrows, label, (index - 1) / self.fps)
                poses.append((index - 1, frame))
        poses.append((self.n_frames - self.hold, self.end_frame()))
        if len(poses) > most:
            keep = np.unique(np.linspace(0, len(poses) - 1, most).round().astype(int))
            poses = [poses[i] for i in keep]
        if len(poses) < least:
            taken = {i for i, _ in poses}
            motion = self.frames()
            lo, hi = self.hold, self.hold + sum(self.counts) - 1
            for i in np.linspace(lo, hi, least - len(poses) + 2)[1:-1].round().astype(int):
                if int(i) not in taken:
                    poses.append((int(i), motion[int(i)]))
                    taken.add(int(i))
            poses.sort(key=lambda p: p[0])
        return [f for _, f in poses]


def make_timeline(
    assembly: Assembly, plan: Plan, *, fps: float, seconds: float, minimum: int = 3
) -> Timeline:
    """Segments of ``plan`` and ``round(fps * seconds)`` frames spread over them.

    A tenth of the frames (at least one) is held still at each end; the rest go to the
    segments (:func:`allocate_frames`, at least ``minimum`` each, so a plan of many steps may
    take longer than ``seconds``).

    Examples
    --------
    >>> from assemblyplan.problem import make_assembly, planar_part
    >>> from assemblyplan.plan import Plan, PlanNode
    >>> asm = make_assembly("two", 2, [planar_part("A", [[0, 0], [1, 0], [1, 1], [0, 1]]),
    ...                                planar_part("B", [[1, 0], [2, 0], [2, 1], [1, 1]])])
    >>> zero = {"A": (0.0, 0.0), "B": (0.0, 0.0)}
    >>> plan = Plan("disassemblable", PlanNode(("A", "B"), (zero,), {"A": (0, 0), "B": (1, 0)}))
    >>> tl = make_timeline(asm, plan, fps=10, seconds=2)
    >>> tl.n_frames, tl.hold, tl.counts
    (20, 2, [16])
    >>> [f.label for f in tl.key_frames()]
    ['step 1/1: separate A | B', 'step 1/1: separate A | B', 'step 1/1: separate A | B', 'end']
    """
    with recursion_room(plan.tree):  # the segments are built once per level of the tree
        segments = build_segments(assembly, plan)
    total = max(round(fps * seconds), 2)
    hold = max(1, round(0.1 * total))
    counts = allocate_frames([s.length for s in segments], total - 2 * hold, minimum)
    initial = {n: np.zeros(assembly.dimension) for n in assembly.names}
    return Timeline(segments, counts, hold, float(fps), initial)
