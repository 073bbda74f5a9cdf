"""Orthogonal assemblies: breadth-first search over group moves along the axes (``docs/design.md``,
"Orthogonal assemblies").

When every obstacle is an axis-aligned box (the parts are unions of axis-aligned boxes), every
constraint of the configuration space is a bound on a difference of two coordinates along one
axis, and the free space is a union of faces of the arrangement of the hyperplanes
``p_i^a - p_j^a = c``. Its one-dimensional faces are the motions in which a set of parts moves
together along one axis while the others stay (the rank condition of an edge forces all moving
coordinates to move equally, along one axis), and its vertices are the configurations where
those motions stop: where some face of a moving part aligns with a face of a part that stays.
Connectivity of a union of faces is connectivity of its one-skeleton, and an unbounded pointed
face has an unbounded edge, so this search over **vertices** (node identity: the configuration
itself, not a constraint set) and **edges** (successors: every group that can move along
``+-x, +-y, +-z``, stopped at every alignment on the way) decides the first separation of the
continuous model exactly; it is BurrTools' move model, made exact for any box coordinates.

* At a configuration, part ``i`` is *blocked* by part ``j`` in direction ``s e_a`` when some
  obstacle of the pair has the relative offset on its face ``a`` with the other coordinates
  strictly inside (face contact ahead). A group that can move must be closed under blocking
  and must not contain the base.
* A group slides until its first collision; the stops are all alignments of its parts' faces
  with the other parts' faces along the way. Sliding forever (no collision ahead) is a
  separation: the group and the rest come apart.
* Breadth first, so the first separation found uses the fewest moves (one move = one group
  along one axis, as BurrTools counts them).
* When the queue runs out the configurations visited are closed under every move and none of
  them lets a group escape: the answer ``interlocked`` comes with that set as its certificate
  (``SearchResult.certificate``, kind ``closed_moves``, see :func:`search_moves`), which
  :func:`assemblyplan.checker.moves_certificate.check_closed_moves` re-expands without the
  planners.

The queue is expanded many configurations at a time, in its order, with array operations:
the free distance of every pair along every axis direction comes from a table filled as the
search reaches new relative offsets (:mod:`assemblyplan.planners.move_distances`), the groups
from the pushes of each configuration and direction (:mod:`assemblyplan.planners.move_groups`),
each group's reach is the least distance from a member to a part outside, and the successors
of all of them are deduplicated against the configurations seen in one pass. The order of the
configurations, and so every path, count and certificate, is that of expanding them one by one.

Every threshold comes from the system's :class:`~assemblyplan.tolerance.Tolerance`
(``system.tol``): ``length`` for alignments and for the identity of configurations,
``roundoff`` for the test that an obstacle's normals are the axes, ``integral`` for the test
that every coordinate lies on a lattice (then all arithmetic is on integers, exactly).

Examples
--------
>>> from assemblyplan.problem import make_assembly, spatial_part
>>> from assemblyplan.constraints.translational import compile_translational
>>> from assemblyplan.planners.moves import is_orthogonal, search_moves
>>> shell = [[0, 0, 0, 4, 4, 1], [0, 0, 3, 4, 4, 4], [0, 0, 1, 1, 4, 3], [1, 0, 1, 3, 1, 3],
...          [1, 3, 1, 3, 4, 3], [3, 0, 1, 4, 1, 3], [3, 3, 1, 4, 4, 3]]
>>> asm = make_assembly("window", 3, [spatial_part("shell", boxes=shell),
...                                  spatial_part("cube", boxes=[[1, 1, 1, 3, 3, 3]])])
>>> system = compile_translational(asm)
>>> is_orthogonal(system)
True
>>> r = search_moves(system)
>>> r.verdict, len(r.path) - 1, r.direction.round(6).tolist()
('disassemblable', 0, [1.0, 0.0, 0.0])

With the window shut (a cube of side 1 in a cavity of side 2) the cube has 8 places, and the
certificate lists them, in whole steps of 1 (the lattice of the coordinates):

>>> shut = make_assembly("shut", 3, [spatial_part("shell", boxes=[*shell, [3, 1, 1, 4, 3, 3]]),
...                                  spatial_part("cube", boxes=[[1, 1, 1, 2, 2, 2]])])
>>> r = search_moves(compile_translational(shut))
>>> r.verdict, r.certificate["kind"], r.certificate["step"], len(r.certificate["configurations"])
('interlocked', 'closed_moves', 1.0, 8)
>>> r.certificate["configurations"][:2]
[[[0, 0, 0], [0, 0, 0]], [[0, 0, 0], [1, 0, 0]]]
>>> from assemblyplan.budget import Budget
>>> r = search_moves(compile_translational(shut), budget=Budget(cells=1))
>>> r.verdict, r.reason, r.certificate
('unknown', 'cell_budget', None)
"""

from __future__ import annotations

import functools
import time
import weakref
from bisect import bisect_left, bisect_right
from collections.abc import Callable
from dataclasses import dataclass
from itertools import repeat
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.budget import Budget, Exhausted
from assemblyplan.constraints.translational import TranslationalSystem
from assemblyplan.planners.move_distances import PairDistances
from assemblyplan.planners.move_groups import Pushes, movable_groups
from assemblyplan.planners.translational import SearchResult

__all__ = ["contact_pairs", "is_orthogonal", "search_moves"]

FloatArray = NDArray[np.float64]
LATTICE_DIVISIONS = (1, 2, 4, 5, 8, 10, 16, 20, 32, 64, 100, 1000)
"""Lattices tried: steps of ``1 / m`` user units for these ``m``, coarsest first."""
LATTICE_RANGE = 2**40
"""Largest coordinate in lattice steps (beyond it a float search is kept)."""
CERTIFICATE_LIMIT = 200_000
"""Most configurations written into an ``interlocked`` certificate."""
SMALL_STEPS = 8
"""On a lattice, a move of at most this many steps stops at every step (as BurrTools moves);
a longer one stops at the alignments of faces only."""
BATCH_ENTRIES = 1 << 18
"""Configurations expanded at once: at most this many (configuration, direction, part, part)
entries (bounds the memory of one batch)."""
BATCH_SHARE = 4
"""Configurations expanded at once: also at most one in this many of those expanded so far
(and at least :data:`BATCH_LEAST`), so that the batch in which a separation turns up, whose
later configurations are expanded in vain, is a small part of the work."""
BATCH_LEAST = 64
"""Configurations a batch may always hold (small batches cost more than they save)."""
PROGRESS_EVERY = 200
"""Configurations between two progress reports."""


@dataclass(frozen=True)
class _Boxes:
    """Obstacles as boxes: ``lo, hi`` of shape ``(n, D)``, and their parts ``i, j``."""

    lo: FloatArray
    hi: FloatArray
    i: NDArray[np.intp]
    j: NDArray[np.intp]


_BOXES: weakref.WeakKeyDictionary[TranslationalSystem, _Boxes | None] = weakref.WeakKeyDictionary()
_FRAMES: weakref.WeakKeyDictionary[TranslationalSystem, _Frame] = weakref.WeakKeyDictionary()


def _as_boxes(system: TranslationalSystem) -> _Boxes | None:
    """The system's obstacles as boxes (``None`` when some is not one), made once per system."""
    if system not in _BOXES:
        _BOXES[system] = _boxes_of(system)
    return _BOXES[system]


def _boxes_of(system: TranslationalSystem) -> _Boxes | None:
    if system.local is not None:  # obstacles built as reached (paper §5.4): not all known
        return None
    D = system.dimension
    n = len(system.obstacles)
    if system.boxes is not None and n:
        ii, jj = system.obstacles.pairs()
        return _Boxes(system.boxes[0], system.boxes[1], ii, jj)
    if n == 0:
        D0 = np.zeros((0, D))
        return _Boxes(D0, D0, np.zeros(0, np.intp), np.zeros(0, np.intp))
    if any(len(ob.offsets) != 2 * D for ob in system.obstacles):
        return None
    N = np.stack([ob.normals for ob in system.obstacles])  # (n, 2D, D)
    c = np.stack([ob.offsets for ob in system.obstacles])  # (n, 2D)
    mag = np.abs(N)
    axis = mag.argmax(axis=2)  # (n, 2D)
    top = np.take_along_axis(N, axis[:, :, None], axis=2)[:, :, 0]
    rtol = system.tol.roundoff
    if (np.abs(np.abs(top) - 1.0) > rtol).any() or (mag.sum(axis=2) - 1.0 > rtol).any():
        return None
    lo = np.full((n, D), np.nan)
    hi = np.full((n, D), np.nan)
    rows = np.repeat(np.arange(n), 2 * D).reshape(n, 2 * D)
    up = top > 0
    hi[rows[up], axis[up]] = c[up]
    lo[rows[~up], axis[~up]] = -c[~up]
    if np.isnan(lo).any() or np.isnan(hi).any():
        return None
    ii = np.array([ob.i for ob in system.obstacles], dtype=np.intp)
    jj = np.array([ob.j for ob in system.obstacles], dtype=np.intp)
    return _Boxes(lo, hi, ii, jj)


def is_orthogonal(system: TranslationalSystem) -> bool:
    """Whether every obstacle is an axis-aligned box (all constraints bound one difference)
    of the parts' own lattice: not shrunk by an overlap allowance (paper §6), and all built
    (a system that builds its obstacles locally, paper §5.4, is not known to be)."""
    return not system.overlap and _as_boxes(system) is not None


def _positions(system: TranslationalSystem, x: FloatArray) -> FloatArray:
    D = system.dimension
    P = np.zeros((len(system.names), D))
    P[system.base] = system.fixed
    for part, c in system.columns.items():
        P[part] = x[c : c + D]
    return P


def _lattice(system: TranslationalSystem, boxes: _Boxes) -> int | None:
    """``m`` such that every box face (from the assembly's centre) and start offset is a whole
    multiple of ``1 / m`` user units, if one of :data:`LATTICE_DIVISIONS` fits and the step is
    no longer than the smallest obstacle (parts of 1e-9 units are not on the unit lattice)."""
    values = np.concatenate([boxes.lo.ravel(), boxes.hi.ravel(), system.start, system.fixed])
    extent = float((boxes.hi - boxes.lo).min(initial=np.inf))
    for m in LATTICE_DIVISIONS:
        unit = _unit(system, m)
        v = values / unit
        if (
            np.abs(v - np.round(v)).max(initial=0.0) <= system.tol.integral
            and np.abs(v).max(initial=0) < LATTICE_RANGE
            and extent / unit >= 1 - system.tol.integral  # the step resolves every obstacle
        ):
            return m
    return None


def _unit(system: TranslationalSystem, lattice: int | None) -> float:
    """The search's unit of length (normalised): the lattice step, or 1 without a lattice."""
    return 1.0 if lattice is None else 1.0 / system.scale / lattice


@functools.lru_cache(maxsize=64)
def hash_weights(width: int) -> NDArray[np.int64]:
    """Odd 64-bit weights of a row hash (``rows @ hash_weights(w)``, wrapping around);
    fixed, so that runs repeat.

    >>> hash_weights(3).shape, bool((hash_weights(3) % 2 == 1).all())
    ((3,), True)
    """
    rng = np.random.default_rng(20000901 + width)
    out = rng.integers(1, 2**62, size=width, dtype=np.int64) | 1
    out.setflags(write=False)
    return out


class _Seen:
    """The configurations reached, in the order found: positions, parents, identities.

    A configuration's identity is its positions in whole steps on a lattice (else rounded to
    the key step), as 64-bit integers. Configurations are looked up by a hash of the identity
    and every hit is compared in full, so two configurations are one exactly when their
    identities are equal (different ones with equal hashes are told apart by their bytes)."""

    def __init__(self, k: int, D: int, exact: bool, key_step: float) -> None:
        self.exact, self.key_step = exact, key_step
        self.weights = hash_weights(k * D)
        self.pos = np.empty((256, k, D))
        self.ident = np.empty((256, k * D), dtype=np.int64)
        self.parent = np.empty(256, dtype=np.intp)
        self.n = 0
        self.first: dict[int, int] = {}  # hash -> the first configuration with it
        self.shared: dict[bytes, int] = {}  # identities whose hash another one has too

    def add(self, pos: FloatArray, parent: NDArray[np.intp]) -> int:
        """Keep the configurations not seen before (the first of equal ones); how many."""
        m = len(pos)
        if m == 0:
            return 0
        ident = np.round(pos if self.exact else pos / self.key_step).astype(np.int64)
        ident = ident.reshape(m, -1)
        hashes = ident @ self.weights
        distinct, lead, inverse = np.unique(hashes, return_index=True, return_inverse=True)
        inverse = inverse.reshape(-1)  # lead: the first row of each hash in the batch
        at = np.fromiter(map(self.first.get, distinct.tolist(), repeat(-1)), np.intp)
        # a hash with two different configurations (in the batch, or one seen before)
        clash = np.zeros(len(distinct), dtype=bool)
        clash[inverse[(ident != ident[lead[inverse]]).any(axis=1)]] = True
        seen = (at >= 0).nonzero()[0]
        clash[seen[(self.ident[at[seen]] != ident[lead[seen]]).any(axis=1)]] = True
        new = np.sort(lead[(at < 0) & ~clash])
        if clash.any():  # decided row by row, by their bytes
            for q in at[clash & (at >= 0)].tolist():
                self.shared.setdefault(self.ident[q].tobytes(), 0)
            extra = []
            for r in clash[inverse].nonzero()[0].tolist():
                key = ident[r].tobytes()
                if key not in self.shared:
                    self.shared[key] = 0
                    extra.append(r)
            new = np.sort(np.concatenate([new, np.array(extra, dtype=np.intp)]))
        if not len(new):
            return 0
        end = self.n + len(new)
        if end > len(self.pos):
            grow = max(end, 2 * len(self.pos)) - len(self.pos)
            self.pos = np.concatenate([self.pos, np.empty((grow, *pos.shape[1:]))])
            self.ident = np.concatenate([self.ident, np.empty((grow, ident.shape[1]), np.int64)])
            self.parent = np.concatenate([self.parent, np.empty(grow, dtype=np.intp)])
        self.pos[self.n : end] = pos[new]
        self.ident[self.n : end] = ident[new]
        self.parent[self.n : end] = parent[new]
        for h, q in zip(hashes[new].tolist(), range(self.n, end), strict=True):
            self.first.setdefault(h, q)  # a clash keeps the first configuration of its hash
        self.n = end
        return len(new)

    def path(self, node: int) -> list[int]:
        """The configurations from the start to ``node``."""
        out = []
        while node >= 0:
            out.append(node)
            node = int(self.parent[node])
        return out[::-1]


@dataclass(frozen=True)
class _Frame:
    """How a system is searched: its boxes, the lattice (``None``: floats), the unit of the
    search (the lattice step), the tolerance of contacts and of the identity of
    configurations, and the pairs' distance table (filled by every search of the system)."""

    boxes: _Boxes
    lattice: int | None
    unit: float
    eps: float
    key_step: float
    table: PairDistances

    @property
    def exact(self) -> bool:
        return self.lattice is not None


def _frame(system: TranslationalSystem, what: str) -> _Frame:
    """The search frame of an orthogonal system, made once per system (a complete disassembly
    searches a system again to try other separations, after its contacts were read)."""
    frame = _FRAMES.get(system)
    if frame is None:
        boxes = _as_boxes(system)
        if boxes is None:
            raise ValueError(f"{what} needs an orthogonal assembly (axis-aligned boxes)")
        lattice = _lattice(system, boxes)
        unit = _unit(system, lattice)
        eps = 0.0 if lattice is not None else system.tol.length / unit
        lo, hi = boxes.lo / unit, boxes.hi / unit
        if lattice is not None:
            lo, hi = np.round(lo), np.round(hi)
        table = PairDistances(lo, hi, boxes.i, boxes.j, eps=eps, integral=lattice is not None)
        frame = _Frame(boxes, lattice, unit, eps, system.tol.length / unit, table)
        _FRAMES[system] = frame
    return frame


@dataclass
class _Moves:
    """The moves out of a batch of configurations, in the order of expanding them one by one:
    per move its configuration (index in the batch), direction ``e`` (axis ``e // 2``, sign
    ``+`` for even ``e``), group (bit mask and ``(k,)`` membership) and reach (``inf``: the
    group escapes)."""

    node: NDArray[np.intp]
    e: NDArray[np.intp]
    mask: NDArray[Any]
    member: NDArray[np.bool_]
    reach: FloatArray


class _Expansion:
    """What expanding configurations needs: the distance table, the base, the lattice."""

    def __init__(
        self, table: PairDistances, k: int, base: int, exact: bool, eps: float, key_step: float
    ) -> None:
        self.table, self.k, self.base = table, k, base
        self.exact, self.eps, self.key_step = exact, eps, key_step
        self.pushes = Pushes(table.pi, table.pj, k)
        # per part: its pairs, the other part, and whether it is the pair's first part
        self.incident: list[list[tuple[int, int, bool]]] = [[] for _ in range(k)]
        for p, (i, j) in enumerate(table.pairs):
            self.incident[i].append((p, j, True))
            self.incident[j].append((p, i, False))

    def moves(self, P: FloatArray) -> tuple[_Moves, FloatArray]:
        """Every group move out of configurations ``P`` (``(n, k, D)``), and the pairs'
        relative offsets ``(n, pairs, D)``."""
        table, k = self.table, self.k
        n, _, D = P.shape
        ndir = 2 * D
        pi, pj = table.pi, table.pj
        Y = P[:, pi] - P[:, pj]
        dist = table.distances(Y)  # (n, pairs, ndir): the pair's first part moving along e
        blocked = (dist <= self.eps).transpose(0, 2, 1)  # (n, ndir, pairs)
        rows, masks = movable_groups(self.pushes.masks(blocked), self.base)
        node, e = np.divmod(rows, ndir)
        member = ((masks[:, None] >> np.arange(k)) & 1).astype(bool)
        # reach: the least distance from a member to a part outside, along e
        along = np.ascontiguousarray(dist.transpose(0, 2, 1)).reshape(n * ndir, -1)
        mi, mj = member[:, pi], member[:, pj]
        ahead = np.where(mi > mj, along[rows], np.inf)  # the pair's first part moves, along e
        back = rows + (e ^ 1) - e  # its second part moves: the first along -e
        ahead = np.minimum(ahead, np.where(mj > mi, along[back], np.inf))
        reach = ahead.min(axis=1, initial=np.inf)
        return _Moves(node, e, masks, member, reach), Y

    def queue(
        self, seen: _Seen, mv: _Moves, Y: FloatArray, P: FloatArray, head: int, which: Any
    ) -> None:
        """Queue the configurations that the moves ``which`` (indices, in order) reach."""
        which = np.asarray(which, dtype=np.intp)
        if not len(which):
            return
        reach = mv.reach[which]
        small = reach <= SMALL_STEPS if self.exact else np.zeros(len(which), dtype=bool)
        count = np.where(small, reach, 0).astype(np.intp)
        longer = (~small).nonzero()[0].tolist()
        stops = {q: self._stops(mv, Y, int(which[q])) for q in longer}
        for q, found in stops.items():
            count[q] = len(found)
        start = count.cumsum() - count
        total = int(count.sum())
        steps = (np.arange(total) - np.repeat(start, count) + 1).astype(np.float64)
        for q, found in stops.items():  # every whole step on a lattice, else the alignments
            steps[start[q] : start[q] + count[q]] = found
        rep = np.repeat(which, count)
        e = mv.e[rep]
        node = mv.node[rep]
        Q = P[node]
        D = Q.shape[2]
        moved, part = np.nonzero(mv.member[rep])  # every moving part of every successor
        shift = np.where(e % 2 == 0, steps, -steps)
        Q.reshape(total, -1)[moved, part * D + e[moved] // 2] += shift[moved]
        seen.add(Q, head + node)

    def _stops(self, mv: _Moves, Y: FloatArray, w: int) -> list[float]:
        """The stops of move ``w``: every alignment of a moving face with a standing one on
        the way (within the tolerance, one per alignment), nearest first."""
        eps, exact = self.eps, self.exact
        e, g, t_max = int(mv.e[w]), int(mv.mask[w]), float(mv.reach[w])
        a, up = e // 2, e % 2 == 0
        y = Y[int(mv.node[w])]
        stops: dict[Any, float] = {}
        for i in range(self.k):
            if not g >> i & 1:
                continue
            for p, j, first in self.incident[i]:
                if g >> j & 1:
                    continue
                fa = self.table.faces(p, a)
                ya = float(y[p, a])
                if first == up:  # the relative offset grows
                    lo, hi = bisect_right(fa, ya + eps), bisect_right(fa, ya + t_max + eps)
                    found = [f - ya for f in fa[lo:hi]]
                else:
                    lo, hi = bisect_left(fa, ya - t_max - eps), bisect_left(fa, ya - eps)
                    found = [ya - f for f in fa[lo:hi]]
                for t in found:
                    stops.setdefault(t if exact else round(t / self.key_step), t)
        return sorted(stops.values())


def _escape(system: TranslationalSystem, member: NDArray[np.bool_], e: int) -> FloatArray:
    """The unit direction of the group ``member`` sliding along ``e``."""
    u = np.zeros(system.d)
    for part in member.nonzero()[0].tolist():
        u[system.columns[part] + e // 2] = 1.0 if e % 2 == 0 else -1.0
    return u / np.linalg.norm(u)


def search_moves(
    system: TranslationalSystem,
    *,
    budget: Budget | None = None,
    accept: Callable[[FloatArray], bool] | None = None,
) -> SearchResult:
    """Fewest group moves along the axes to the first separation of an orthogonal assembly.

    Parameters
    ----------
    system : TranslationalSystem
        Must be orthogonal (:func:`is_orthogonal`). Its ``tol`` gives every threshold.
    budget : Budget or None
        Spent once per configuration expanded (a cell budget stops at exactly its count) and
        checked for the time once per batch of configurations; running out gives "unknown"
        with the budget's reason. Its progress callback gets the statistics every few hundred
        configurations. ``None``: no limit.
    accept : callable or None
        Called with each separating direction found; the search ends at the first one
        accepted (default: the first one) and goes on past the others.

    Returns
    -------
    SearchResult
        ``path``: the configurations after each move (normalised); ``direction``: the escape
        (the moving group along one axis); ``stats["nodes"]`` counts configurations expanded,
        ``stats["moves"]`` the moves of the path; ``reason`` for "unknown".

        For "interlocked" (and only when ``accept`` rejected no separation: otherwise the
        set is not escape-free) ``certificate`` is the closed set of configurations::

            {"kind": "closed_moves", "parts": [names in system order], "base": name,
             "step": s or None, "start": [offset per part],
             "configurations": [[offset per part] per configuration]}

        Offsets are each part's offset from its placement in the input, in the user's units;
        on a lattice (``step`` a number) they are whole numbers of steps (offset ``step * n``,
        so a checker can be exact). ``start`` is where the search began (one of the
        configurations). Without a certificate ``stats["certificate"]`` says why:
        ``"too large"`` (more than :data:`CERTIFICATE_LIMIT` configurations) or
        ``"escapes rejected"``.
    """
    frame = _frame(system, "search_moves")
    budget = Budget() if budget is None else budget
    t0 = time.perf_counter()
    D, k, base = system.dimension, len(system.names), system.base
    stats: dict[str, Any] = {"nodes": 0, "obstacles": len(system.obstacles), "utests": 0}
    lattice, unit, exact, eps = frame.lattice, frame.unit, frame.exact, frame.eps
    key_step = frame.key_step  # configurations closer than this are one
    stats["exact"] = exact
    expand = _Expansion(frame.table, k, base, exact, eps, key_step)
    seen = _Seen(k, D, exact, key_step)
    P0 = _positions(system, system.start) / unit
    seen.add((np.round(P0) if exact else P0)[None], np.array([-1], dtype=np.intp))
    batch = max(1, BATCH_ENTRIES // (2 * D * k * k))
    head = 0
    rejected = False  # an escape that ``accept`` turned down: the set is not escape-free

    def finish(verdict: str, **kw: Any) -> SearchResult:
        stats.update(lp_calls=0, seconds=time.perf_counter() - t0)
        return SearchResult(verdict, stats=stats, **kw)

    try:
        budget.check()
        while head < seen.n:
            n = min(seen.n - head, batch, max(BATCH_LEAST, stats["nodes"] // BATCH_SHARE))
            room = None if budget.cells is None else budget.cells - budget.spent
            short = room is not None and room < n
            if room is not None and short:  # what the cell budget allows, then stop
                n = max(room, 0)
            if n:
                budget.spend(n)
                P = seen.pos[head : head + n].copy()
                mv, Y = expand.moves(P)
                go = mv.reach > eps
                for t in (mv.reach == np.inf).nonzero()[0].tolist():
                    u = _escape(system, mv.member[t], int(mv.e[t]))
                    if accept is not None and not accept(u):
                        rejected = True
                        go[t] = False
                        continue
                    # as if expanded one by one: the moves before this one were queued
                    before = (go[:t] & (mv.reach[:t] < np.inf)).nonzero()[0]
                    expand.queue(seen, mv, Y, P, head, before)
                    node = head + int(mv.node[t])
                    stats["nodes"] += int(mv.node[t]) + 1
                    stats["frontier"] = seen.n - node - 1
                    path = [_config(system, seen.pos[q] * unit) for q in seen.path(node)]
                    stats["moves"] = len(path) - 1
                    return finish("disassemblable", path=path, direction=u)
                expand.queue(seen, mv, Y, P, head, go.nonzero()[0])
                done = stats["nodes"]
                stats["nodes"] += n
                head += n
                if stats["nodes"] // PROGRESS_EVERY > done // PROGRESS_EVERY:
                    budget.report({**stats, "frontier": seen.n - head})
            if short:
                budget.spend()  # the next configuration is one too many
    except Exhausted as exc:
        stats["frontier"] = seen.n - head
        return finish("unknown", reason=exc.reason.value)
    stats["frontier"] = 0
    certificate = None
    if rejected:
        stats["certificate"] = "escapes rejected"
    elif seen.n > CERTIFICATE_LIMIT:
        stats["certificate"] = "too large"
    else:
        certificate = _certificate(system, seen.pos[: seen.n], lattice)
    return finish("interlocked", certificate=certificate)


def _certificate(
    system: TranslationalSystem, states: FloatArray, lattice: int | None
) -> dict[str, Any]:
    """The closed set of configurations in the user's units (whole steps on a lattice); the
    first one is the start."""
    if lattice is not None:  # positions are already whole numbers of steps
        configurations: list[Any] = states.astype(np.int64).tolist()
        step: float | None = 1.0 / lattice
    else:
        configurations = (states * system.scale).tolist()
        step = None
    return {
        "kind": "closed_moves",
        "parts": list(system.names),
        "base": system.names[system.base],
        "step": step,
        "start": configurations[0],
        "configurations": configurations,
    }


def contact_pairs(system: TranslationalSystem) -> list[tuple[int, int]]:
    """The pairs of parts in face contact at the start (one blocks the other along an axis).

    The move search's analogue of the reduced D-node graph: parts that touch nowhere cannot
    block each other's first moves.

    Examples
    --------
    >>> from assemblyplan.problem import make_assembly, spatial_part
    >>> from assemblyplan.constraints.translational import compile_translational
    >>> row = [spatial_part(n, boxes=[[i, 0, 0, i + 1, 1, 1]]) for i, n in enumerate("ABC")]
    >>> contact_pairs(compile_translational(make_assembly("row", 3, row)))
    [(0, 1), (1, 2)]
    """
    frame = _frame(system, "contact_pairs")
    table, eps = frame.table, frame.eps
    P = _positions(system, system.start) / frame.unit
    if frame.exact:
        P = np.round(P)
    touching = (table.distances((P[table.pi] - P[table.pj])[None])[0] <= eps).any(axis=1)
    return [pair for pair, hit in zip(table.pairs, touching.tolist(), strict=True) if hit]


def _config(system: TranslationalSystem, P: FloatArray) -> FloatArray:
    x = np.zeros(system.d)
    for part, c in system.columns.items():
        x[c : c + system.dimension] = P[part]
    return x
