"""A plan tree (``docs/formats.md``, "Plan files") flattened into straight-line segments, frames and
storyboard panels.

The base never moves. Every node of the plan is played relative to its anchor, and the groups
its escape removes are put aside at places of their own beside the assembly
(:mod:`assemblyplan.viz.layout`, which says how anchors and places are chosen). A node first
follows its ``path`` (one ``"move"`` segment per pair of consecutive waypoints), then its
``"escape"``: every group leaves with its escape velocity (relative to the anchor's) until its
parts' bounding boxes are :data:`ESCAPE_MARGIN` times the assembly size clear of those of the
anchor's group
(:func:`stop_times`; the motion is the plan's until a group stops, and no group stops where a
later one will pass), then a ``"park"`` segment moves the removed groups to their places (a
move of the pictures only, not a step of the plan). A node that takes apart a group put aside
is played at the group's place; while a node plays, the parts outside it are drawn faded.
Should a node not start where its parent left its parts, a ``"reposition"`` segment joins the
two. A node without escape is ``"stuck"`` (no motion).

Nothing here depends on the dimension D of the assembly (2 or 3): offsets, velocities and
bounding boxes are D-vectors and ``(2, D)`` boxes.

Frames are allocated to segments in proportion to the length of their motion (the largest
displacement of any part; half of it for a park) with a minimum per segment, after a still
"start" hold and before a still "end" hold in which nothing is faded.

A storyboard (:meth:`Timeline.key_frames`) shows every step of the plan: one panel per step
(the pose before it, with its arrows), then the end, when that makes at most
:data:`MAX_PANELS` panels; else one panel per separation (a node's moves and escape, listed in
its title and traced by dashed lines, shown as they leave the parts), consecutive separations
sharing panels when there are still more than :data:`MAX_PANELS`. A plan in which nothing
moves is one panel saying so and naming the parts that are stuck.

Examples
--------
>>> from assemblyplan.problem import make_assembly, planar_part
>>> from assemblyplan.plans import Plan, PlanNode
>>> from assemblyplan.viz.timeline import build_segments
>>> asm = make_assembly("two", 2, [planar_part("A", [[0, 0], [1, 0], [1, 1], [0, 1]]),
...                                planar_part("B", [[1, 0], [2, 0], [2, 1], [1, 1]])])
>>> zero = {"A": (0.0, 0.0), "B": (0.0, 0.0)}
>>> plan = Plan("disassemblable", PlanNode(("A", "B"), (zero,), {"A": (-1, 0), "B": (0, 0)}))
>>> segments = build_segments(asm, plan)  # the base A stays, B leaves it to the right
>>> [(s.kind, s.label) for s in segments]
[('escape', 'separate A | B'), ('park', 'put B aside')]
>>> segments[0].end["B"].round(3).tolist(), segments[0].end["A"].tolist()
([0.335, 0.0], [0.0, 0.0])
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from assemblyplan.plans import Plan
from assemblyplan.problem import Assembly
from assemblyplan.viz.layout import Layout, layout

__all__ = [
    "ARROW_LENGTH",
    "ESCAPE_MARGIN",
    "MAX_PANELS",
    "Frame",
    "Segment",
    "Timeline",
    "allocate_frames",
    "build_segments",
    "clear_time",
    "make_timeline",
    "stop_times",
]

FloatArray = NDArray[np.float64]
Offsets = Mapping[str, FloatArray]
Arrow = tuple[tuple[str, ...], FloatArray]
Trail = tuple[str, FloatArray]

ESCAPE_MARGIN = 0.15
"""Groups escape until their bounding boxes are this fraction of the assembly size clear of the
group that stays."""

ARROW_LENGTH = 0.22
"""The longest arrow of a segment, as a fraction of the assembly size."""

MAX_PANELS = 24
"""The most panels of a storyboard (see the module docstring for how steps share them)."""

STOP_STEPS = 16
"""A group in the way of a later one moves on by steps of this fraction of the difference of
their times until it is out of the way (:func:`stop_times`)."""

STOP_ROUNDS = 8
""":func:`stop_times` moves groups out of the way at most this many times per group."""

PARK_WEIGHT = 0.5
"""A park segment's length counts this much in the allocation of frames."""

AXES = "xyz"


@dataclass(frozen=True, eq=False)
class Segment:
    """One straight-line simultaneous motion of the animation.

    Attributes
    ----------
    kind : str
        ``"move"`` (a path segment), ``"escape"``, ``"park"`` (removed groups moved to their
        places; not a step of the plan), ``"reposition"`` (joining a node that does not start
        where its parent ended) or ``"stuck"`` (a node without escape; no motion).
    node : str
        The node's parts in short (``"B+C"``) when it is played away from the assembly (it
        lacks the base), else empty.
    action : str
        What happens, e.g. ``"move B +y"`` or ``"separate B | C"``.
    start, end : dict of str to (D,) float array
        Displayed offset of every part of the assembly at both ends.
    active : frozenset of str
        Parts of the plan node being taken apart; the others are drawn faded.
    arrows : tuple of (group, (D,) float array)
        Each moving group (its parts in plan order) and its direction of motion (displacement
        or escape velocity), scaled so that the longest is :data:`ARROW_LENGTH` times the
        assembly size.
    stage : int
        Index of the node in :attr:`assemblyplan.viz.layout.Layout.stages`.
    until : dict of str to float
        Parts that stop early: the fraction of the segment after which each stays at ``end``
        (the others move all the way).
    """

    kind: str
    node: str
    action: str
    start: Offsets
    end: Offsets
    active: frozenset[str]
    arrows: tuple[Arrow, ...] = ()
    stage: int = 0
    until: Mapping[str, float] = field(default_factory=dict)

    @property
    def label(self) -> str:
        """``"<node>: <action>"``, or the action alone for a node with the base."""
        return f"{self.node}: {self.action}" if self.node else self.action

    @property
    def length(self) -> float:
        """Largest displacement of any part over the segment."""
        if not self.start:
            return 0.0
        return max(float(np.linalg.norm(self.end[n] - self.start[n])) for n in self.start)

    def at(self, s: float) -> dict[str, FloatArray]:
        """Offsets a fraction ``s`` (0 to 1) of the way along the segment."""
        out = {}
        for n in self.start:
            stop = self.until.get(n, 1.0)
            f = min(s / stop, 1.0) if stop > 0 else 1.0
            out[n] = (1.0 - f) * self.start[n] + f * self.end[n]
        return out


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
    trails : tuple of (str, (k, D) float array)
        Storyboard panels of several steps: a part of each moving group and its offsets
        through the steps (drawn as a dashed line from its label point).
    """

    offsets: Offsets
    faded: frozenset[str]
    arrows: tuple[Arrow, ...]
    label: str
    time: float
    trails: tuple[Trail, ...] = ()


def clear_time(boxes: FloatArray, others: FloatArray, velocity: FloatArray, margin: float) -> float:
    """When ``boxes`` moving with ``velocity`` are all ``margin`` clear of the ``others``.

    A pair of boxes is clear once, along some axis, the gap between them is at least
    ``margin`` and does not shrink as they move (a gap already wide enough across the motion
    counts at once). ``boxes`` and ``others`` are ``(k, 2, D)`` arrays (or one ``(2, D)`` box).

    Examples
    --------
    >>> import numpy as np
    >>> unit = np.array([[0.0, 0.0], [1.0, 1.0]])
    >>> clear_time(unit, unit + [1, 0], np.array([0.0, 2.0]), 0.5)  # up, beside it
    0.75
    >>> clear_time(unit, unit + [2, 0], np.array([0.0, 2.0]), 0.5)  # already a gap of 1
    0.0
    """
    a = np.asarray(boxes, dtype=np.float64).reshape(-1, 2, np.shape(velocity)[0])
    b = np.asarray(others, dtype=np.float64).reshape(-1, 2, a.shape[2])
    w = np.asarray(velocity, dtype=np.float64)
    up = a[:, None, 0, :] - b[None, :, 1, :]  # the gap if a is above b, per axis
    down = b[None, :, 0, :] - a[:, None, 1, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(
            w > 0,
            (margin - up) / w,
            np.where(
                w < 0, (margin - down) / -w, np.where(np.maximum(up, down) >= margin, 0, np.inf)
            ),
        )
    return float(np.max(np.min(np.maximum(t, 0.0), axis=2), initial=0.0))


def stop_times(
    boxes: Sequence[FloatArray], velocities: Sequence[FloatArray], margin: float
) -> list[float]:
    """When each escaping group stops: once clear of the groups that stay, and never in the way.

    A group's time is when its parts' boxes are all clear of those of the groups of velocity 0
    (those that stay; of every other group when none does; :func:`clear_time`), and at least
    the time it takes to move ``margin``; a group of velocity 0 has time 0. Should a group that
    stops lie in the box swept by one that moves on (within ``margin / 4``), it moves on until
    it is out of that box (by steps of :data:`STOP_STEPS`; at worst as long as the other),
    until no such group is left (at most :data:`STOP_ROUNDS` times per group). Up to its own
    time every group moves as the plan says, so a picture never shows two groups through each
    other that the plan keeps apart (groups whose boxes are entangled stop together), and a
    fast group does not fly far while a slow one gets clear.

    Parameters
    ----------
    boxes : sequence of (k, 2, D) or (2, D) float arrays
        The boxes of each group's parts at time 0.
    velocities : sequence of (D,) float arrays
    margin : float

    Returns
    -------
    list of float

    Examples
    --------
    >>> import numpy as np
    >>> unit = np.array([[0.0, 0.0], [1.0, 1.0]])
    >>> still, slow, fast = np.zeros(2), np.array([0.0, 0.5]), np.array([-4.0, 0.0])
    >>> stop_times([unit, unit + [0, 1], unit + [-1, 0]], [still, slow, fast], 0.5)
    [0.0, 1.0, 0.125]

    A group that would stop at 0.5 right of the base moves on out of the way of the one behind:

    >>> ahead, behind = np.array([2.0, 0.0]), np.array([1.0, 0.0])
    >>> stop_times([unit + [0, 1], unit + [1, 0], unit], [still, ahead, behind], 0.5)
    [0.0, 0.875, 1.5]
    """
    vel = [np.asarray(v, dtype=np.float64) for v in velocities]
    parts = [
        np.asarray(b, dtype=np.float64).reshape(-1, 2, v.shape[0])
        for b, v in zip(boxes, vel, strict=True)
    ]
    hull = [np.array([p[:, 0].min(axis=0), p[:, 1].max(axis=0)]) for p in parts]
    n = len(parts)
    still = [j for j in range(n) if not np.any(vel[j])]
    times = [0.0] * n
    for i in range(n):
        speed = float(np.linalg.norm(vel[i]))
        if speed == 0:
            continue
        pairs = [
            clear_time(parts[i], parts[j], vel[i] - vel[j], margin)
            for j in still or range(n)
            if j != i
        ]
        times[i] = max([margin / speed, *pairs])

    def in_way(i: int, t: float, j: int) -> bool:
        """Whether group ``i`` stopped at ``t`` is near the box ``j`` sweeps after ``t``."""
        here = hull[i] + t * vel[i]
        lo = np.minimum(hull[j][0] + t * vel[j], hull[j][0] + times[j] * vel[j])
        hi = np.maximum(hull[j][1] + t * vel[j], hull[j][1] + times[j] * vel[j])
        return bool(np.all(here[0] < hi + margin / 4) and np.all(lo < here[1] + margin / 4))

    for _ in range(STOP_ROUNDS * n):
        later = [
            (i, j)
            for i in range(n)
            if np.any(vel[i])
            for j in range(n)
            if times[j] > times[i] and in_way(i, times[i], j)
        ]
        if not later:
            break
        i, j = later[0]
        steps = times[i] + (times[j] - times[i]) * np.arange(1, STOP_STEPS + 1) / STOP_STEPS
        times[i] = next(float(t) for t in steps if not in_way(i, float(t), j) or t == steps[-1])
    return times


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


def _motion_arrows(
    names: Sequence[str], vectors: Mapping[str, FloatArray], size: float
) -> tuple[Arrow, ...]:
    groups = _groups_by(names, vectors)
    return _scaled([(tuple(g), vectors[g[0]]) for g in groups if np.any(vectors[g[0]])], size)


def _towards(v: FloatArray) -> str:
    """``" +x"`` for a motion along one axis, else nothing."""
    (axes,) = np.nonzero(v)
    if len(axes) != 1 or v.shape[0] > len(AXES):
        return ""
    return f" {'+' if v[axes[0]] > 0 else '-'}{AXES[axes[0]]}"


def _bounds(assembly: Assembly) -> dict[str, FloatArray]:
    return {p.name: p.bounds for p in assembly.parts}


def build_segments(
    assembly: Assembly, plan: Plan, places: Layout | None = None
) -> tuple[Segment, ...]:
    """The straight-line segments of the whole plan, in the order they are played.

    Parameters
    ----------
    assembly : Assembly
    plan : Plan
        A plan of ``assembly`` (a plan without a tree gives no segments).
    places : Layout or None
        Anchors and places (:func:`assemblyplan.viz.layout.layout`); ``None``: the default
        layout of ``plan``.

    Returns
    -------
    tuple of Segment

    Raises
    ------
    InputError
        The plan names a part that the assembly does not have, or a vector of the wrong length.
    """
    if places is None:
        places = layout(plan, _bounds(assembly), assembly.base)
    dim = assembly.dimension
    size = assembly.scale
    part_bounds = _bounds(assembly)
    current = {n: np.zeros(dim) for n in assembly.names}
    segments: list[Segment] = []

    def emit(
        k: int,
        kind: str,
        action: str,
        end: dict[str, FloatArray],
        arrows: tuple[Arrow, ...] = (),
        until: Mapping[str, float] | None = None,
    ) -> None:
        st = places.stages[k]
        node = "" if st.anchor == assembly.base else _short(st.parts)
        start = dict(current)
        full = {**start, **end}
        active = frozenset(st.parts)
        segments.append(
            Segment(kind, node, action, start, full, active, arrows, k, dict(until or {}))
        )
        current.update(end)

    for k, st in enumerate(places.stages):
        names = list(st.parts)
        origin = current[st.anchor].copy()
        path = [{n: origin + w[n] for n in names} for w in st.path]
        if any(not np.allclose(path[0][n], current[n]) for n in names):
            step = {n: path[0][n] - current[n] for n in names}
            emit(k, "reposition", "continue", path[0], _motion_arrows(names, step, size))
        for i in range(1, len(path)):
            step = {n: path[i][n] - path[i - 1][n] for n in names}
            moving = _groups_by([n for n in names if np.any(step[n])], step)
            if not moving:
                action = "wait"
            else:
                flat = [n for g in moving for n in g]
                towards = _towards(step[flat[0]]) if len(moving) == 1 else ""
                action = f"move {_short(flat)}{towards}"
            emit(k, "move", action, path[i], _motion_arrows(names, step, size))
        if st.escape is None:
            emit(k, "stuck", "stuck", {})
            continue
        vel = [st.escape[g[0]] for g in st.groups]
        boxes = [np.array([part_bounds[n] + current[n] for n in g]) for g in st.groups]
        times = stop_times(boxes, vel, ESCAPE_MARGIN * size)
        longest = max(times)
        end = {
            n: current[n] + t * v for g, t, v in zip(st.groups, times, vel, strict=True) for n in g
        }
        until = {
            n: t / longest
            for g, t in zip(st.groups, times, strict=True)
            for n in g
            if 0 < t < longest
        }
        action = "separate " + " | ".join(_short(g, 2) for g in st.groups)
        arrows = _motion_arrows(names, st.escape, size)
        emit(k, "escape", action, end, arrows, until)
        aside = {}
        for r in st.removals:
            aside.update(places.removals[r].offsets)
        if any(not np.allclose(aside[n], current[n]) for n in aside):
            gone = [places.removals[r].parts for r in st.removals]
            emit(k, "park", f"put {', '.join(_short(g, 2) for g in gone)} aside", aside)
    return tuple(segments)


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


def _still_label(plan: Plan, stuck: Sequence[Sequence[str]]) -> str:
    """What a plan in which nothing moves says: its verdict and the parts that are stuck."""
    verdict = str(plan.verdict)
    head = f"{verdict} ({plan.reason})" if plan.reason else verdict
    groups = [g for g in (plan.stuck or stuck) if g]
    if not groups:
        return f"{head}: no part moves"
    return f"{head}: no part moves; stuck: " + ", ".join("+".join(g) for g in groups)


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
    still : str
        The title of every picture when nothing moves (the verdict and the stuck parts).
    """

    segments: tuple[Segment, ...]
    counts: list[int]
    hold: int
    fps: float
    initial: Offsets
    still: str = "no motion"

    @property
    def n_frames(self) -> int:
        """Total number of frames."""
        return 2 * self.hold + sum(self.counts)

    @property
    def steps(self) -> list[int]:
        """Indices of the segments that are steps of the plan (all but the parks)."""
        return [k for k, s in enumerate(self.segments) if s.kind != "park"]

    @property
    def moves(self) -> bool:
        """Whether anything moves at all."""
        return any(s.kind != "stuck" for s in self.segments)

    def _number(self, k: int) -> int:
        """The step segment ``k`` is (a park belongs to the step before it), from 0."""
        return sum(1 for s in self.segments[: k + 1] if s.kind != "park") - 1

    def _step(self, k: int) -> str:
        seg = self.segments[k]
        step = self.segments[self.steps[self._number(k)]]
        label = step.label if seg.kind != "park" else f"{step.label} ({seg.action})"
        return f"step {self._number(k) + 1}/{len(self.steps)}: {label}"

    def _time(self, k: int) -> float:
        """When the pose at the start of segment ``k`` is shown."""
        if k == 0:
            return 0.0
        return (self.hold + sum(self.counts[:k]) - 1) / self.fps

    def start_frame(self) -> Frame:
        """The still start picture, with the arrows of the first motion."""
        if not self.moves:
            return Frame(self.initial, frozenset(), (), self.still, 0.0)
        first = self.segments[0]
        faded = frozenset(self.initial) - first.active
        return Frame(self.initial, faded, first.arrows, "start", 0.0)

    def end_frame(self) -> Frame:
        """The still end picture: every part where it ended, nothing faded, no arrows."""
        offsets = self.segments[-1].end if self.segments else self.initial
        time = (self.n_frames - self.hold) / self.fps
        if not self.moves:
            return Frame(offsets, frozenset(), (), self.still, time)
        stuck = [s.node or "+".join(sorted(s.active)) for s in self.segments if s.kind == "stuck"]
        label = "end: stuck " + ", ".join(stuck) if stuck else "end"
        return Frame(offsets, frozenset(), (), label, time)

    def frames(self) -> list[Frame]:
        """Every frame of the animation, in order."""
        if not self.moves:
            return [self.start_frame()] * self.n_frames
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

    def key_frames(self, most: int = MAX_PANELS) -> list[Frame]:
        """The panels of a storyboard: every step, or every separation, at most ``most``.

        One panel per step (the pose before it, with its arrows and faded parts, titled with
        the step) and the end, when that is at most ``most`` panels; else one panel per
        separation (the pose when its last step is done, before the removed groups are put
        aside; its steps listed in the title, the parts they moved traced from where they
        were), consecutive separations sharing a panel when there are more than ``most - 1``
        of them. When
        nothing moves, one panel titled with the verdict and the stuck parts.
        """
        if not self.moves:
            return [self.start_frame()]
        steps = self.steps
        if len(steps) + 1 <= most:
            out = []
            for k in steps:
                seg = self.segments[k]
                faded = frozenset(seg.start) - seg.active
                out.append(Frame(seg.start, faded, seg.arrows, self._step(k), self._time(k)))
            return [*out, self.end_frame()]
        runs: list[list[int]] = []
        for k in steps:
            if runs and self.segments[runs[-1][-1]].stage == self.segments[k].stage:
                runs[-1].append(k)
            else:
                runs.append([k])
        if len(runs) + 1 > most:
            shares = np.array_split(np.arange(len(runs)), max(most - 1, 1))
            runs = [[k for r in share for k in runs[int(r)]] for share in shares if len(share)]
        return [*(self._panel(run) for run in runs), self.end_frame()]

    def _panel(self, run: Sequence[int]) -> Frame:
        """One storyboard panel for the steps ``run`` (segment indices)."""
        numbers = [self._number(k) + 1 for k in run]
        n = len(self.steps)
        head = (
            f"step {numbers[0]}/{n}" if len(run) == 1 else f"steps {numbers[0]}-{numbers[-1]}/{n}"
        )
        parts: list[str] = []
        for i, k in enumerate(run):
            seg = self.segments[k]
            if i and self.segments[run[i - 1]].stage == seg.stage:
                parts[-1] += f"; {seg.action}"
            else:
                parts.append(seg.label)
        last = self.segments[run[-1]]
        poses = [self.segments[k].start for k in run] + [last.end]
        trails = []
        seen: set[tuple[float, ...]] = set()
        for name in self.initial:
            track = np.array([p[name] for p in poses])
            moved = track - track[0]
            key = tuple(np.round(moved.ravel(), 9).tolist())
            if np.any(moved) and key not in seen:
                seen.add(key)
                trails.append((name, track))
        faded = frozenset(last.end) - last.active
        label = f"{head}: " + " / ".join(parts)
        return Frame(last.end, faded, (), label, self._time(run[-1] + 1), tuple(trails))


def make_timeline(
    assembly: Assembly,
    plan: Plan,
    *,
    fps: float,
    seconds: float,
    minimum: int = 3,
    plane: tuple[int, int] | None = None,
    screen: FloatArray | None = None,
) -> Timeline:
    """Segments of ``plan`` and ``round(fps * seconds)`` frames spread over them.

    A tenth of the frames (at least one) is held still at each end; the rest go to the
    segments (:func:`allocate_frames`, at least ``minimum`` each, so a plan of many steps may
    take longer than ``seconds``). ``plane`` and ``screen``: the axes along which removed
    groups are put aside and how the picture projects them
    (:func:`assemblyplan.viz.layout.layout`).

    Examples
    --------
    >>> from assemblyplan.problem import make_assembly, planar_part
    >>> from assemblyplan.plans import Plan, PlanNode
    >>> asm = make_assembly("two", 2, [planar_part("A", [[0, 0], [1, 0], [1, 1], [0, 1]]),
    ...                                planar_part("B", [[1, 0], [2, 0], [2, 1], [1, 1]])])
    >>> zero = {"A": (0.0, 0.0), "B": (0.0, 0.0)}
    >>> plan = Plan("disassemblable", PlanNode(("A", "B"), (zero,), {"A": (0, 0), "B": (1, 0)}))
    >>> tl = make_timeline(asm, plan, fps=10, seconds=2)
    >>> tl.n_frames, tl.hold, [s.kind for s in tl.segments], tl.counts
    (20, 2, ['escape', 'park'], [7, 9])
    >>> [f.label for f in tl.key_frames()]
    ['step 1/1: separate A | B', 'end']
    >>> make_timeline(asm, Plan("interlocked", None, stuck=(("A", "B"),)), fps=10,
    ...               seconds=2).key_frames()[0].label
    'interlocked: no part moves; stuck: A+B'
    """
    places = layout(plan, _bounds(assembly), assembly.base, plane=plane, screen=screen)
    segments = build_segments(assembly, plan, places)
    total = max(round(fps * seconds), 2)
    hold = max(1, round(0.1 * total))
    lengths = [s.length * (PARK_WEIGHT if s.kind == "park" else 1.0) for s in segments]
    counts = allocate_frames(lengths, total - 2 * hold, minimum)
    initial = {n: np.zeros(assembly.dimension) for n in assembly.names}
    stuck = [s.active for s in segments if s.kind == "stuck"]
    still = _still_label(plan, [sorted(g, key=assembly.names.index) for g in stuck])
    return Timeline(segments, counts, hold, float(fps), initial, still)
