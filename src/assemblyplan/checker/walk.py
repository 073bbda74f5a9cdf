"""The verifier's tree walk: the structure of a plan and the motions of its nodes.

A plan (``docs/formats.md``, "Plan files") is a tree of nodes; a node takes apart its ``parts``
along a path of
waypoints (each part's offset from its input placement, consecutive waypoints joined by
straight-line simultaneous motion) and then lets every part move on forever with its ``escape``
velocity; parts of exactly equal velocity form the groups that come apart, and every group of
more than one part is taken apart by a child (or listed in ``plan.stuck``, or lies inside one of
the assembly's ``groups``, the sets of parts that may stay together).

:func:`verify` re-checks all of it from the input geometry alone. It first checks that the plan
belongs to the assembly (``plan.assembly``'s fingerprint, the root's parts, the names in
``plan.stuck``), then walks the tree: every straight-line step of every node is swept by the
planar (:mod:`assemblyplan.checker.planar`) or spatial (:mod:`assemblyplan.checker.spatial`)
kernel, for all pairs of the node's parts (waypoints may move parts of one group relative to
each other); a pair of 3D parts that both keep their triangle surface (mesh parts) and that the
pieces pass is swept against the two surfaces as well (:mod:`assemblyplan.checker.surface`, a
cross-check that does not trust the convex decomposition; its collisions say that "their
surfaces cross"). The escape is checked as one more straight-line step for every pair of parts
in different groups, from the last waypoint to the time after which the bounding boxes of
**those two parts** (of their pieces and, when they have one, their surface) are disjoint on
some axis on which they move apart or not at all (so they stay disjoint for ever); the node's
clear time ``T`` (:func:`clear_time`, over the groups' boxes) is reported and bounds every
pair's. Last, the verdict's negative claims are listed and re-checked by the plan's
certificate (:mod:`assemblyplan.checker.claims`).

Every decision is made per pair of parts in that pair's own frame, with thresholds relative to
the two parts (:mod:`assemblyplan.checker.thresholds`): overlap area at most ``tol.contact``
times the product of the parts' sizes (2D), penetration depth at most ``tol.contact`` times
the larger size (3D), waypoints that must agree within ``tol.roundoff`` times the part's size
and the numbers' magnitude. Nothing depends on the assembly's extent, its placement or its
other parts. Escape velocities only give directions: each node's are divided by its largest
speed first (the motion's path does not change; the reported clear time is in the plan's own
velocities).

Numbers float geometry cannot carry are failures, not answers: a waypoint coordinate of a part
beyond ``1 / tol.roundoff`` times the part's size, escape velocities that are all zero, two
groups whose velocities differ by round-off only (at most ``tol.roundoff`` times the node's
largest speed), and a step whose relative positions are so large that their round-off exceeds
the pair's contact depth where the two parts come close
(:meth:`~assemblyplan.checker.thresholds.VerifyTolerance.roundoff_bound`).

Every fault is a failure message, never an exception: a plan made for another assembly,
unknown or missing parts, vectors of the wrong dimension, not finite or too large, a root that
does not start in the input placement (all offsets equal), a child that does not start where
its parent ended or that is not one of its parent's groups, a node without escape that is not in
``plan.stuck``, a group with neither a child nor a ``stuck`` entry, a verdict the tree
contradicts, a certificate that does not hold, and every colliding step, named by node, step,
pair and overlap area (2D) or penetration depth (3D). An assembly of another dimension, or with
parts of mixed dimensions, malformed 3D pieces or a part without any solid piece, is reported
and not swept.

Examples
--------
>>> from assemblyplan.problem import make_assembly, planar_part
>>> from assemblyplan.plans import Plan, PlanNode
>>> asm = make_assembly("two", 2, [planar_part("A", [[0, 0], [1, 0], [1, 1], [0, 1]]),
...                                planar_part("B", [[1, 0], [2, 0], [2, 1], [1, 1]])])
>>> start = {"A": (0.0, 0.0), "B": (0.0, 0.0)}
>>> report = verify(asm, Plan("disassemblable", PlanNode(("A", "B"), (start,),
...                                                      {"A": (0.0, 0.0), "B": (1.0, 0.0)})))
>>> report.summary()
'the plan holds (2 steps checked)'
>>> bad = verify(asm, Plan("disassemblable", PlanNode(("A", "B"), (start,),
...                                                   {"A": (0.0, 0.0), "B": (-1.0, 0.0)})))
>>> bad.ok, bad.failures
(False, ('node (A, B), escape (t <= 2): A and B overlap by area 1',))
"""

from __future__ import annotations

import contextlib
import functools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.checker.claims import check_claims, verdict_failures
from assemblyplan.checker.clock import deadline_after
from assemblyplan.checker.fingerprint import fingerprint
from assemblyplan.checker.planar import PlanarGeometry
from assemblyplan.checker.spatial import SpatialGeometry
from assemblyplan.checker.surface import SurfaceGeometry
from assemblyplan.checker.thresholds import VerifyTolerance
from assemblyplan.plans import Plan, recursion_room
from assemblyplan.problem import Assembly
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["VerifyReport", "clear_time", "verify"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
SWEEP_BATCH = 1 << 15
"""Pairs of queued straight-line motions swept at once (bounds the memory of a large plan)."""
PAIRS_CACHED = 128
"""Nodes of at most this many parts share their arrays of pairs of parts."""


@dataclass(frozen=True)
class VerifyReport:
    """The verifier's verdict on a plan.

    Attributes
    ----------
    ok : bool
        Whether the plan passed every check (``failures`` is empty): its motions, its
        membership in the assembly, its verdict's rules and its certificate if it has one. A
        negative claim without certificate does not make a plan fail (see ``certified``).
    failures : tuple of str
        One human-readable message per fault. Collisions name the node (by its parts), the
        step (``waypoint 0`` for a one-waypoint path, ``step k-1->k`` for the motion from
        waypoint ``k-1`` to ``k``, ``escape (t <= T)`` for the escape), the two parts and, in
        2D, the overlap area (``A and B overlap by area 1``, in the assembly's units squared),
        in 3D the penetration depth (``A and B penetrate by depth 0.5``, in its units: the
        deepest over the pairs of convex pieces of the two parts), or, for mesh parts whose
        pieces pass, the deepest crossing of their surfaces (``A and B collide: their
        surfaces cross by depth 0.5 (their convex pieces do not)``).
    steps_checked : int
        Straight-line motions swept (static checks and escapes included), over all nodes.
    clear_time : float
        The root's escape time ``T``: from the last waypoint, after moving ``T`` times its
        velocity every group of the root is clear of the others for ever (0.0 without a root
        escape or when the groups are clear at once).
    clear_times : tuple of (tuple of str, float)
        The same time for every node with an escape, keyed by the node's parts, in tree order.
    claims : tuple of str
        One line per negative claim (a set of parts claimed interlocked by the verdict
        ``interlocked`` or ``partial``), saying how it was treated: re-checked by the plan's
        certificate or not (and why not).
    certified : bool or None
        ``True`` when every negative claim was re-checked by a certificate, ``False`` when
        the plan makes such claims and some are not re-checked, ``None`` when it makes none
        (verdicts ``disassemblable`` and ``unknown``).
    """

    ok: bool
    failures: tuple[str, ...]
    steps_checked: int = 0
    clear_time: float = 0.0
    clear_times: tuple[tuple[tuple[str, ...], float], ...] = ()
    claims: tuple[str, ...] = ()
    certified: bool | None = None

    def summary(self) -> str:
        """One line for people: whether the plan holds, and how each claim was treated.

        Examples
        --------
        >>> VerifyReport(True, (), 12, claims=("claim for (B, C) re-checked",)).summary()
        'the plan holds (12 steps checked); claim for (B, C) re-checked'
        >>> VerifyReport(False, ("root: bad", "child: worse"), 1).summary()
        'the plan fails (2 faults; the first: root: bad)'
        """
        steps = f"{self.steps_checked} step{'' if self.steps_checked == 1 else 's'} checked"
        if self.ok:
            head = f"the plan holds ({steps})"
        else:
            n = len(self.failures)
            head = f"the plan fails ({n} fault{'' if n == 1 else 's'}; the first: "
            head += f"{self.failures[0] if self.failures else 'unknown'})"
        return "; ".join([head, *self.claims])

    def __str__(self) -> str:
        return self.summary()


def clear_time(
    lo: FloatArray, hi: FloatArray, velocity: FloatArray, group: Sequence[int]
) -> tuple[float, tuple[int, int] | None]:
    """Time after which the bounding boxes of every two groups are disjoint for ever.

    For two groups with relative velocity ``w`` and an axis with ``w_k > 0`` the intervals are
    disjoint (the first above the second) from ``t = (hi_2 - lo_1) / w_k`` on, and stay so; for
    ``w_k < 0`` symmetrically; an axis with ``w_k == 0`` on which the intervals are disjoint
    (touching allowed) already counts from ``t = 0``. The pair is clear after the earliest of its
    axes; the answer is the latest pair, never negative.

    Parameters
    ----------
    lo, hi : (k, D) float arrays
        Bounding box of each part at the start of the escape.
    velocity : (k, D) float array
        Each part's escape velocity.
    group : sequence of int, length k
        Group label of each part (parts of one group share a velocity).

    Returns
    -------
    T : float
        The clear time (``inf`` when some pair of groups never separates).
    pair : (int, int) or None
        Labels of a pair of groups that never separates, or ``None``.

    Examples
    --------
    >>> import numpy as np
    >>> lo = np.array([[0.0, 0.0], [1.0, 0.0]])
    >>> hi = np.array([[1.0, 1.0], [2.0, 1.0]])
    >>> clear_time(lo, hi, np.array([[0.0, 0.0], [1.0, 0.0]]), [0, 1])
    (0.0, None)
    >>> clear_time(lo, hi, np.array([[0.0, 0.0], [-2.0, 0.0]]), [0, 1])
    (1.0, None)
    """
    labels = sorted(set(group))
    g = np.asarray(group)
    glo = np.array([lo[g == a].min(axis=0) for a in labels])
    ghi = np.array([hi[g == a].max(axis=0) for a in labels])
    gv = np.array([velocity[int(np.flatnonzero(g == a)[0])] for a in labels])
    worst = 0.0
    for a in range(len(labels)):
        for b in range(a + 1, len(labels)):
            w = gv[a] - gv[b]
            best = math.inf
            for k in range(len(w)):
                if w[k] > 0:
                    t = (ghi[b, k] - glo[a, k]) / w[k]
                elif w[k] < 0:
                    t = (glo[b, k] - ghi[a, k]) / w[k]
                elif ghi[a, k] <= glo[b, k] or ghi[b, k] <= glo[a, k]:
                    t = 0.0  # apart on this axis already, and not moving on it
                else:
                    continue
                best = min(best, max(0.0, float(t)))
            if not math.isfinite(best):
                return math.inf, (labels[a], labels[b])
            worst = max(worst, best)
    return worst, None


@functools.lru_cache(maxsize=64)
def _small_pairs(k: int) -> tuple[IntArray, IntArray]:
    a, b = (x.astype(np.intp) for x in np.triu_indices(k, 1))
    a.setflags(write=False)
    b.setflags(write=False)
    return a, b


def _pairs(k: int) -> tuple[IntArray, IntArray]:
    """Every pair ``a < b`` of ``k`` items, as two arrays (read-only; made once for small
    ``k``)."""
    if k <= PAIRS_CACHED:
        return _small_pairs(k)
    a, b = np.triu_indices(k, 1)
    return a.astype(np.intp), b.astype(np.intp)


@dataclass
class _Run:
    """State of one verification: geometry, thresholds and what was found so far."""

    assembly: Assembly
    geo: PlanarGeometry | SpatialGeometry
    stuck: set[frozenset[str]]
    vt: VerifyTolerance
    failures: list[str] = field(default_factory=list)
    steps: int = 0
    clear: list[tuple[tuple[str, ...], float]] = field(default_factory=list)
    surfaces: SurfaceGeometry | None = None  # 3D parts with a surface: the cross-check
    pending: list[_Sweep] = field(default_factory=list)  # motions queued, not yet swept
    queued: int = 0  # their pairs
    inserts: list[tuple[int, list[str]]] = field(default_factory=list)
    """The faults of the motions swept, and where they go in ``failures``."""

    def all_failures(self) -> list[str]:
        """Every fault, those of the motions in their places in the walk (after sweeping
        what is still queued)."""
        _flush(self)
        out: list[str] = []
        done = 0
        for at, said in sorted(self.inserts, key=lambda t: t[0]):
            out.extend(self.failures[done:at])
            out.extend(said)
            done = at
        out.extend(self.failures[done:])
        return out


def _label(parts: Sequence[str]) -> str:
    return "node (" + ", ".join(parts) + ")"


def _fmt(x: float) -> str:
    return f"{x:.6g}"


def _vector(v: Any, dim: int) -> FloatArray | str:
    """``v`` as a finite ``(dim,)`` float array, or the reason it is not one."""
    try:
        a = np.asarray(v, dtype=np.float64)
    except (TypeError, ValueError):
        return "is not a vector of numbers"
    if a.shape != (dim,):
        return f"has shape {a.shape}, expected a vector of {dim} numbers"
    if not np.all(np.isfinite(a)):
        return "has a NaN or infinite coordinate"
    return a


def _offsets(
    run: _Run,
    w: Any,
    parts: Sequence[str],
    what: str,
    waypoint: bool = True,
    sizes: FloatArray | None = None,
) -> FloatArray | None:
    """A waypoint or escape as a ``(k, D)`` array (rows in ``parts`` order), or None on failure.

    A waypoint's coordinates must lie within :meth:`VerifyTolerance.reach` of the part's size
    (``sizes``: the parts' sizes in ``parts`` order, when known).
    """
    if not isinstance(w, Mapping):
        run.failures.append(f"{what} is not a mapping from part names to vectors")
        return None
    missing = [p for p in parts if p not in w]
    if missing:
        run.failures.append(f"{what} has no vector for {', '.join(missing)}")
        return None
    with contextlib.suppress(TypeError, ValueError):  # all well formed: checked at once
        whole = np.array([w[p] for p in parts], dtype=np.float64)
        if whole.shape == (len(parts), run.assembly.dimension) and np.isfinite(whole).all():
            if not waypoint:
                return whole
            if sizes is not None and (np.abs(whole).max(axis=1) <= run.vt.reach(sizes)).all():
                return whole
    rows = []
    ok = True
    for p in parts:
        v = _vector(w[p], run.assembly.dimension)
        if isinstance(v, str):
            run.failures.append(f"{what}: the vector of {p} {v}")
            ok = False
            continue
        if waypoint:
            size = float(run.geo.size[run.assembly.index(p)])
            reach = float(run.vt.reach(size))
            big = float(np.abs(v).max(initial=0.0))
            if big > reach:
                run.failures.append(
                    f"{what}: the offset of {p} has a coordinate of magnitude {_fmt(big)}, "
                    f"beyond {_fmt(reach)} (1 / tol.roundoff times the part's size "
                    f"{_fmt(size)}): too far for float geometry"
                )
                ok = False
                continue
        rows.append(v)
    return np.array(rows).reshape(len(parts), run.assembly.dimension) if ok else None


def _parse(
    run: _Run, node: Any, parent: Sequence[str] | None
) -> tuple[tuple[str, ...], FloatArray, FloatArray | None] | None:
    """Structural checks of one node: parts, waypoints, escape. None when they fail."""
    where = "root" if parent is None else "child"
    parts_raw = getattr(node, "parts", None)
    if not isinstance(parts_raw, Sequence) or isinstance(parts_raw, str):
        run.failures.append(f"{where} node: parts is not a sequence of part names")
        return None
    parts = tuple(parts_raw)
    if not all(isinstance(p, str) for p in parts):
        run.failures.append(f"{where} node {parts!r}: part names must be strings")
        return None
    name = _label(parts)
    before = len(run.failures)
    if not parts:
        run.failures.append(f"{where} node: takes apart no parts")
    known = set(run.assembly.names)
    unknown = [p for p in parts if p not in known]
    if unknown:
        run.failures.append(
            f"{name}: unknown parts {', '.join(unknown)} (not parts of assembly "
            f"{run.assembly.name!r})"
        )
    mine = set(parts)
    if len(mine) != len(parts):
        dup = sorted({p for p in parts if parts.count(p) > 1})
        run.failures.append(f"{name}: parts listed twice: {', '.join(dup)}")
    if parent is None:
        missing = [p for p in run.assembly.names if p not in mine]
        if missing:
            run.failures.append(f"{name}: the root must take apart every part; missing {missing}")
    else:
        theirs = set(parent)
        outside = [p for p in parts if p not in theirs]
        if outside:
            run.failures.append(
                f"{name}: parts {', '.join(outside)} are not parts of its parent {_label(parent)}"
            )
    if len(run.failures) > before:
        return None
    path = getattr(node, "path", None)
    if not isinstance(path, Sequence) or isinstance(path, str) or len(path) == 0:
        run.failures.append(f"{name}: the path must be a non-empty sequence of waypoints")
        return None
    sizes = run.geo.size[[run.assembly.index(p) for p in parts]]
    waypoints = [
        _offsets(run, w, parts, f"{name}, waypoint {s}", sizes=sizes) for s, w in enumerate(path)
    ]
    escape_raw = getattr(node, "escape", None)
    escape = (
        None
        if escape_raw is None
        else _offsets(run, escape_raw, parts, f"{name}, escape", waypoint=False)
    )
    if len(run.failures) > before:
        return None
    path_arr = np.array(waypoints).reshape(len(path), len(parts), run.assembly.dimension)
    return parts, path_arr, escape


@dataclass(frozen=True)
class _Sweep:
    """One straight-line motion to check: pairs ``(a, b)`` of a node's parts (``idx`` their
    parts in the assembly, ``parts`` their names) moving from relative offsets ``r0`` to ``r1``,
    named by ``name`` and ``step`` in the messages; ``at`` is where in the failures they go."""

    name: str
    step: str
    idx: IntArray
    parts: Sequence[str]
    a: IntArray
    b: IntArray
    r0: FloatArray
    r1: FloatArray
    at: int


def _sweep(
    run: _Run,
    name: str,
    step: str,
    idx: IntArray,
    parts: Sequence[str],
    a: IntArray,
    b: IntArray,
    r0: FloatArray,
    r1: FloatArray,
) -> None:
    """Check the straight-line motion of node pairs ``(a, b)`` from relative offsets ``r0`` to
    ``r1`` (``p_a - p_b``, ``(P, D)``): queued, and swept with the others queued (at most
    :data:`SWEEP_BATCH` pairs at a time, see :func:`_flush`); its faults take their place in
    the failures when the walk ends."""
    run.steps += 1
    if len(a) == 0:
        return
    run.pending.append(_Sweep(name, step, idx, parts, a, b, r0, r1, len(run.failures)))
    run.queued += len(a)
    if run.queued >= SWEEP_BATCH:
        _flush(run)


def _flush(run: _Run) -> None:
    """Sweep the queued motions, all pairs at once.

    A pair whose round-off bound exceeds its contact depth and whose boxes come within that
    bound of each other cannot be decided: it is swept all the same (a collision found is
    reported as one), and reported as undecidable when no collision is found.
    """
    jobs, run.pending, run.queued = run.pending, [], 0
    if not jobs:
        return
    geo, vt = run.geo, run.vt
    job = np.repeat(np.arange(len(jobs)), [len(j.a) for j in jobs])
    local = np.concatenate([np.arange(len(j.a)) for j in jobs])
    ia = np.concatenate([j.idx[j.a] for j in jobs])
    ib = np.concatenate([j.idx[j.b] for j in jobs])
    r0 = np.concatenate([j.r0 for j in jobs])
    r1 = np.concatenate([j.r1 for j in jobs])
    shift = geo.centre[ia] - geo.centre[ib]
    magnitude = np.abs(np.concatenate([shift, r0, r1], axis=1)).max(axis=1)
    si, sj = geo.size[ia], geo.size[ib]
    bound = vt.roundoff_bound(magnitude, si, sj)
    undecided: set[int] = set()
    risky = np.flatnonzero(bound > vt.depth(si, sj))
    if len(risky):
        s0, s1 = r0[risky] + shift[risky], r1[risky] + shift[risky]
        pad = bound[risky][:, None]
        near = np.all(
            geo.llo[ia[risky]] + np.minimum(s0, s1) - pad < geo.lhi[ib[risky]], axis=1
        ) & np.all(geo.lhi[ia[risky]] + np.maximum(s0, s1) + pad > geo.llo[ib[risky]], axis=1)
        undecided = set(risky[near].tolist())
    allowed = None
    overlap = run.assembly.overlap
    if overlap.nonzero:  # paper §6: the pair's own allowance, in the file's units
        names = run.assembly.names
        allowed = np.array([overlap.eps(names[i], names[j]) for i, j in zip(ia, ib, strict=True)])
    said: dict[int, list[str]] = {}

    def pair(p: int) -> tuple[_Sweep, str, str]:
        j = jobs[int(job[p])]
        q = int(local[p])
        return j, j.parts[int(j.a[q])], j.parts[int(j.b[q])]

    found = geo.collisions(ia, ib, r0, r1, vt, allowed)
    for p, amount in found:
        undecided.discard(p)
        j, x, y = pair(p)
        said.setdefault(int(job[p]), []).append(
            f"{j.name}, {j.step}: {x} and {y} {geo.measure} {_fmt(amount)}"
        )
    if run.surfaces is not None:  # pairs the pieces pass, against their surfaces as well
        done = {p for p, _ in found}
        for p, amount in run.surfaces.collisions(ia, ib, r0, r1, vt, overlap, done):
            undecided.discard(p)
            j, x, y = pair(p)
            said.setdefault(int(job[p]), []).append(
                f"{j.name}, {j.step}: {x} and {y} collide: their surfaces cross by depth "
                f"{_fmt(amount)} (their convex pieces do not)"
            )
    for p in sorted(undecided):
        j, x, y = pair(p)
        said.setdefault(int(job[p]), []).append(
            f"{j.name}, {j.step}: {x} and {y} cannot be checked "
            f"to the contact tolerance: their relative position (magnitude "
            f"{_fmt(float(magnitude[p]))}) is too large for parts of size "
            f"{_fmt(float(max(si[p], sj[p])))} (round-off {_fmt(float(bound[p]))})"
        )
    for n in sorted(said):  # each motion's faults in the order found, motions in walk order
        run.inserts.append((jobs[n].at, said[n]))


def _pair_clear_times(
    lo_a: FloatArray, hi_a: FloatArray, lo_b: FloatArray, hi_b: FloatArray, w: FloatArray
) -> FloatArray:
    """``(P,)`` times after which box ``a`` moving with velocity ``w`` relative to box ``b``
    (``(P, D)`` each) is disjoint from it for ever: :func:`clear_time` for two boxes, vectorised
    (finite for every ``w`` with a component that is not tiny: axes of tiny components
    overflow to infinity, and the earliest axis counts)."""
    with np.errstate(all="ignore"):
        up = (hi_b - lo_a) / w
        down = (lo_b - hi_a) / w
    apart = (hi_a <= lo_b) | (hi_b <= lo_a)
    t = np.where(w > 0, up, np.where(w < 0, down, np.where(apart, 0.0, np.inf)))
    return np.maximum(t.min(axis=1), 0.0)


def _node(
    run: _Run, node: Any, parent: Sequence[str] | None, start: FloatArray | None
) -> float | None:
    """Verify one node and, recursively, its children; return its clear time (None: none).

    ``parent`` is the parent's parts (None at the root); ``start`` the parent's last waypoint
    for this node's parts, in this node's order.
    """
    parsed = _parse(run, node, parent)
    if parsed is None:
        return None
    parts, path, escape = parsed
    name = _label(parts)
    idx = np.array([run.assembly.index(p) for p in parts], dtype=np.intp)
    k = len(parts)

    size = run.geo.size[idx]
    if parent is None:
        common = path[0][0]
        if not run.vt.agree_rows(path[0], common[None, :], np.maximum(size, size[0])).all():
            run.failures.append(
                f"{name}, waypoint 0: the root must start in the input placement (every part "
                f"at one common offset); got "
                + ", ".join(f"{p} {path[0][i].tolist()}" for i, p in enumerate(parts))
            )
    elif start is not None:
        bad = np.flatnonzero(~run.vt.agree_rows(path[0], start, size)).tolist()
        if bad:
            run.failures.append(
                f"{name}, waypoint 0: does not start where its parent ended: "
                + ", ".join(
                    f"{parts[i]} at {path[0][i].tolist()} instead of {start[i].tolist()}"
                    for i in bad
                )
            )

    a, b = _pairs(k)
    rel = path[:, a] - path[:, b]  # every pair's relative offset at every waypoint
    if len(path) == 1:
        _sweep(run, name, "waypoint 0", idx, parts, a, b, rel[0], rel[0])
    for s in range(1, len(path)):
        _sweep(run, name, f"step {s - 1}->{s}", idx, parts, a, b, rel[s - 1], rel[s])

    children = tuple(getattr(node, "children", ()) or ())
    if escape is None:
        if frozenset(parts) not in run.stuck:
            run.failures.append(f"{name}: has no escape and is not listed in plan.stuck")
        if children:
            run.failures.append(f"{name}: has children but no escape to form groups")
        return None

    keys: dict[tuple[float, ...], int] = {}
    group = [keys.setdefault(tuple(escape[i].tolist()), len(keys)) for i in range(k)]
    members: dict[int, list[str]] = {}
    for i, g in enumerate(group):
        members.setdefault(g, []).append(parts[i])
    last = path[-1]
    speed = float(np.abs(escape).max(initial=0.0))
    if len(members) == 1 and k > 1:
        what = "every velocity is zero" if speed == 0.0 else "every part has the same velocity"
        run.failures.append(f"{name}, escape: {what}; nothing separates")
    T = 0.0
    if len(members) > 1:  # two different velocities: the largest speed is positive
        T = _escape(run, name, idx, parts, a, b, last, escape, group, members)
    run.clear.append((parts, T))

    big = {frozenset(m): m for m in members.values() if len(m) > 1}
    pos = {p: i for i, p in enumerate(parts)}
    covered: set[frozenset[str]] = set()
    for child in children:
        cparts = getattr(child, "parts", None)
        names = (
            [str(p) for p in cparts]
            if isinstance(cparts, Sequence) and not isinstance(cparts, str)
            else []
        )
        cset = frozenset(names)
        if cset in big:
            if cset in covered:
                run.failures.append(
                    f"{name}: two children take apart the group ({', '.join(big[cset])})"
                )
            covered.add(cset)
        elif names and all(p in pos for p in names):
            groups = "; ".join(", ".join(m) for m in big.values()) or "none"
            run.failures.append(
                f"{name}: child {_label(names)} is not one of its groups of more than one "
                f"part ({groups})"
            )
        # a child naming parts outside this node is reported by _parse; it has no start here
        inside = bool(names) and all(p in pos for p in names)
        cstart = np.array([last[pos[p]] for p in names]) if inside else None
        _node(run, child, parts, cstart)
    for cset, m in big.items():
        kept = any(cset <= frozenset(g) for g in run.assembly.groups)  # may stay together
        if cset not in covered and cset not in run.stuck and not kept:
            run.failures.append(
                f"{name}: group ({', '.join(m)}) has no child and is not listed in plan.stuck"
            )
    return T


def _escape(
    run: _Run,
    name: str,
    idx: IntArray,
    parts: Sequence[str],
    a: IntArray,
    b: IntArray,
    last: FloatArray,
    velocity: FloatArray,
    group: Sequence[int],
    members: Mapping[int, Sequence[str]],
) -> float:
    """Check a node's escape ``velocity`` (of at least two groups) from the last waypoint
    ``last``; return the node's clear time.

    The velocities are scaled to largest speed 1 first; every pair of parts in different groups
    is swept until its own boxes are clear for ever (never later than the node's clear time).
    """
    geo, vt = run.geo, run.vt
    speed = float(np.abs(velocity).max())
    u = velocity / speed
    first = {g: i for i, g in reversed(list(enumerate(group)))}
    labels = sorted(first)
    before = len(run.failures)
    for x, gx in enumerate(labels):
        for gy in labels[x + 1 :]:
            gap = float(np.abs(u[first[gx]] - u[first[gy]]).max())
            if gap <= vt.roundoff:
                run.failures.append(
                    f"{name}, escape: groups ({', '.join(members[gx])}) and "
                    f"({', '.join(members[gy])}) move at velocities equal up to round-off "
                    f"(relative difference {_fmt(gap)}); they do not separate"
                )
    box = geo if run.surfaces is None else run.surfaces  # boxes of pieces and surfaces
    ref = geo.centre[idx[0]]  # the node's boxes in the frame of its first part
    lo = box.llo[idx] + (geo.centre[idx] - ref) + last
    hi = box.lhi[idx] + (geo.centre[idx] - ref) + last
    with np.errstate(all="ignore"):  # groups equal up to round-off: their time overflows
        T, never = clear_time(lo, hi, u, group)
    if never is not None and len(run.failures) == before:
        run.failures.append(
            f"{name}, escape: groups ({', '.join(members[never[0]])}) and "
            f"({', '.join(members[never[1]])}) never get clear of each other"
        )
    w_all = u[a] - u[b]
    # pairs of one group do not move apart; pairs of groups equal up to round-off are reported
    # above and not swept (their clear time may overflow)
    apart = np.abs(w_all).max(axis=1, initial=0.0) > vt.roundoff
    aa, bb, w = a[apart], b[apart], w_all[apart]
    ia, ib = idx[aa], idx[bb]
    r0 = last[aa] - last[bb]
    shift = geo.centre[ia] - geo.centre[ib] + r0  # part a's centre in the frame of part b
    t = _pair_clear_times(box.llo[ia] + shift, box.lhi[ia] + shift, box.llo[ib], box.lhi[ib], w)
    step = f"escape (t <= {_fmt(T / speed)})"
    _sweep(run, name, step, idx, parts, aa, bb, r0, r0 + t[:, None] * w)
    return T / speed


def _walk(
    assembly: Assembly, tree: Any, stuck: set[frozenset[str]], tol: Tolerance
) -> tuple[list[str], int, list[tuple[tuple[str, ...], float]], float | None]:
    """Sweep every node of ``tree``: the failures, the steps checked, every node's clear time
    and the root's (``None`` without a root escape)."""
    dim = assembly.dimension
    if dim not in (2, 3):
        return (
            [f"cannot verify a {dim}D assembly: only 2D and 3D plans can be verified"],
            0,
            [],
            None,
        )
    mixed = [p for p in assembly.parts if p.dimension != dim]
    if mixed:
        return [f"part {p.name} is {p.dimension}D in a {dim}D assembly" for p in mixed], 0, [], None
    problems: list[str] = []
    geo: PlanarGeometry | SpatialGeometry
    surfaces = None
    if dim == 2:
        geo = PlanarGeometry.build(assembly.parts)
        problems = [
            f"part {p.name} has no planar outline to verify against"
            for p in assembly.parts
            if not p.polygons
        ]
    else:
        geo, problems = SpatialGeometry.build(assembly.parts, VerifyTolerance.of(tol))
        if not problems:
            surfaces, problems = SurfaceGeometry.build(assembly.parts, geo, VerifyTolerance.of(tol))
    if problems:  # bad pieces or surfaces: nothing is swept
        return problems, 0, [], None
    run = _Run(assembly, geo, stuck, VerifyTolerance.of(tol), surfaces=surfaces)
    with recursion_room(tree):  # the walk recurses once per level of the tree
        clear = _node(run, tree, None, None)
    return run.all_failures(), run.steps, run.clear, clear


def _membership(assembly: Assembly, plan: Plan) -> tuple[list[str], set[frozenset[str]]]:
    """Whether the plan belongs to the assembly (``plan.assembly``, ``plan.stuck``); the faults
    and the stuck sets."""
    failures = []
    record = plan.assembly
    if record is not None:
        try:
            mine = fingerprint(assembly)
        except (TypeError, ValueError) as exc:  # an assembly built without validation
            mine = f"(none: {exc})"
        theirs = record.get("fingerprint") if isinstance(record, Mapping) else None
        name = record.get("name") if isinstance(record, Mapping) else None
        if not isinstance(theirs, str):
            failures.append("plan.assembly has no fingerprint (a string) to check it against")
        elif theirs != mine:
            if isinstance(name, str) and name != assembly.name:
                what = f"{_short(theirs)} of {name!r} differs from {_short(mine)} of "
                what += f"{assembly.name!r}"
            else:
                what = f"{_short(theirs)} differs from this assembly's {_short(mine)}"
            failures.append(f"the plan was made for another assembly (fingerprint {what})")
    known = set(assembly.names)
    stuck = set()
    for entry in plan.stuck:
        names = tuple(entry) if isinstance(entry, Sequence) and not isinstance(entry, str) else ()
        unknown = [n for n in names if n not in known]
        if not names or unknown:
            failures.append(
                f"plan.stuck entry {entry!r} names unknown parts {unknown} (not parts of "
                f"assembly {assembly.name!r})"
            )
        stuck.add(frozenset(names))
    return failures, stuck


def _short(digest: str) -> str:
    """A fingerprint shortened for messages (enough digits to tell two apart)."""
    return digest if len(digest) <= 23 else digest[:23] + "..."


def verify(
    assembly: Assembly,
    plan: Plan,
    tol: Tolerance = DEFAULT_TOLERANCE,
    *,
    time_left: float | None = None,
) -> VerifyReport:
    """Check a plan against an assembly, independently of the planners.

    Parameters
    ----------
    assembly : Assembly
        A planar (2D) or spatial (3D) assembly; other dimensions, and parts whose dimension
        is not the assembly's, are reported as failures.
    plan : Plan
        The plan; its ``tree`` is checked node by node (see the module docstring), its
        ``assembly`` record against the assembly's :func:`fingerprint`, its verdict against
        the tree and its ``certificate`` (if any) by the certificate's checker.
    tol : Tolerance
        Thresholds (:class:`~assemblyplan.checker.thresholds.VerifyTolerance`), all relative to
        the parts involved (a part's size is its own bounding-box diagonal): ``tol.contact``
        times the larger size of a pair of parts is the largest penetration depth (3D), times
        the product of their sizes the largest overlap area (2D), accepted as contact in one
        straight-line motion; ``tol.roundoff`` times a part's size (plus the values'
        magnitude) the largest difference between waypoints that must agree, its inverse
        times the part's size the largest waypoint coordinate, times the node's largest speed
        the smallest difference of two groups' velocities (and ``tol.roundoff`` the cutoff of
        the spatial kernel's degenerate normals and axes).
    time_left : float or None
        Seconds the certificate re-check may take (the command's budget): a claim whose
        certificate is not re-checked by then is reported as not re-checked (its verdict
        rests on the planner's exhaustive search). The motion is always checked in full.

    Returns
    -------
    VerifyReport
        ``ok`` with no failures, or every fault found, with one line per negative claim and
        whether all were re-checked. A plan with verdict ``"interlocked"`` or ``"unknown"``
        and no tree has no motion to check.

    Examples
    --------
    Two unit squares side by side; ``A`` stays, ``B`` leaves to the right (fine) or to the left
    (through ``A``):

    >>> from assemblyplan.problem import make_assembly, planar_part
    >>> from assemblyplan.plans import Plan, PlanNode
    >>> asm = make_assembly("two", 2, [planar_part("A", [[0, 0], [1, 0], [1, 1], [0, 1]]),
    ...                                planar_part("B", [[1, 0], [2, 0], [2, 1], [1, 1]])])
    >>> start = ({"A": (0.0, 0.0), "B": (0.0, 0.0)},)
    >>> right = verify(asm, Plan("disassemblable",
    ...                          PlanNode(("A", "B"), start, {"A": (0, 0), "B": (1, 0)})))
    >>> right.ok, right.failures, right.clear_time, right.certified
    (True, (), 0.0, None)
    >>> left = verify(asm, Plan("disassemblable",
    ...                         PlanNode(("A", "B"), start, {"A": (0, 0), "B": (-1, 0)})))
    >>> left.ok
    False
    >>> print(left.failures[0])
    node (A, B), escape (t <= 2): A and B overlap by area 1
    >>> claim = verify(asm, Plan("interlocked", None))
    >>> claim.ok, claim.certified
    (True, False)
    >>> for line in claim.summary().split("; "):
    ...     print(line)
    the plan holds (0 steps checked)
    interlocked claim for (A, B) not re-checked: the planner gives no certificate

    The same in space, with unit cubes:

    >>> import numpy as np
    >>> from assemblyplan.problem import Part
    >>> cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
    >>> cubes = make_assembly("cubes", 3, [Part("A", 3, (cube,)),
    ...                                    Part("B", 3, (cube + [1, 0, 0],))])
    >>> start = ({"A": (0, 0, 0), "B": (0, 0, 0)},)
    >>> verify(cubes, Plan("disassemblable",
    ...                    PlanNode(("A", "B"), start, {"A": (0, 0, 0), "B": (1, 0, 0)}))).ok
    True
    >>> print(verify(cubes, Plan("disassemblable",
    ...              PlanNode(("A", "B"), start, {"A": (0, 0, 0), "B": (-1, 0, 0)}))).failures[0])
    node (A, B), escape (t <= 2): A and B penetrate by depth 1
    """
    failures, stuck = _membership(assembly, plan)
    failures.extend(verdict_failures(plan))
    steps = 0
    clear: float | None = None
    clear_times: tuple[tuple[tuple[str, ...], float], ...] = ()
    if plan.tree is not None:
        walked, steps, times, clear = _walk(assembly, plan.tree, stuck, tol)
        failures.extend(walked)
        clear_times = tuple(times)
    checked = check_claims(assembly, plan, tol, deadline_after(time_left))
    failures.extend(checked.failures)
    return VerifyReport(
        ok=not failures,
        failures=tuple(failures),
        steps_checked=steps,
        clear_time=0.0 if clear is None else clear,
        clear_times=clear_times,
        claims=checked.claims,
        certified=checked.certified,
    )
