"""Orthogonal assemblies: breadth-first search over group moves along the axes (DESIGN.md §2a).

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
  :func:`assemblyplan.verify.moves_certificate.check_closed_moves` re-expands without the
  planners.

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
from bisect import bisect_left, bisect_right
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.budget import Budget, Exhausted
from assemblyplan.constraints.translational import TranslationalSystem
from assemblyplan.planners.translational import SearchResult
from assemblyplan.tolerance import Tolerance

__all__ = ["contact_pairs", "is_orthogonal", "search_moves"]

FloatArray = NDArray[np.float64]
VECTOR_GROUPS = 400
"""Groups times parts from which a node's reaches are computed with arrays, not loops."""
LATTICE_DIVISIONS = (1, 2, 4, 5, 8, 10, 16, 20, 32, 64, 100, 1000)
"""Lattices tried: steps of ``1 / m`` user units for these ``m``, coarsest first."""
LATTICE_RANGE = 2**40
"""Largest coordinate in lattice steps (beyond it a float search is kept)."""
CERTIFICATE_LIMIT = 200_000
"""Most configurations written into an ``interlocked`` certificate."""


@dataclass(frozen=True)
class _Boxes:
    """Obstacles as boxes: ``lo, hi`` of shape ``(n, D)``, and their parts ``i, j``."""

    lo: FloatArray
    hi: FloatArray
    i: NDArray[np.intp]
    j: NDArray[np.intp]


def _as_boxes(system: TranslationalSystem) -> _Boxes | None:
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


def _closed_masks(adj: list[int], base: int) -> list[int]:
    """All sets closed under ``adj`` (``i`` in the set => ``adj[i]`` in it) without the base.

    Closures of single parts, then all their unions, as bitmasks, smallest first.
    """
    k = len(adj)
    base_bit = 1 << base
    closures = []
    for start in range(k):
        if start == base:
            continue
        mask, frontier = 1 << start, 1 << start
        while frontier:
            nxt = 0
            f = frontier
            while f:
                low = f & -f
                nxt |= adj[low.bit_length() - 1]
                f ^= low
            frontier = nxt & ~mask
            mask |= nxt
        if not mask & base_bit:
            closures.append(mask)
    groups = set(closures)
    todo = list(groups)
    while todo:  # unions of closures are closed too
        g = todo.pop()
        for c in closures:
            u = g | c
            if u not in groups:
                groups.add(u)
                todo.append(u)
    return sorted(groups, key=lambda m: (m.bit_count(), m))


@functools.lru_cache(maxsize=65536)
def _groups_of(adj: tuple[int, ...], base: int) -> list[int]:
    """:func:`_closed_masks`, remembered (the searches of one complete disassembly meet the
    same blocking relations again)."""
    return _closed_masks(list(adj), base)


@functools.lru_cache(maxsize=4096)
def _group_matrix(adj: tuple[int, ...], base: int) -> NDArray[np.bool_]:
    """The sets of :func:`_groups_of` as rows of a boolean matrix (for many groups at once)."""
    masks = _groups_of(adj, base)
    k = len(adj)
    if k < 63:
        bits = np.array(masks, dtype=np.int64).reshape(-1, 1) >> np.arange(k, dtype=np.int64)
        G = (bits & 1).astype(bool)
    else:
        G = np.array([[m >> i & 1 for i in range(k)] for m in masks], dtype=bool)
    return G.reshape(len(masks), k)


def _closed_groups(blocked: NDArray[np.bool_], base: int) -> list[frozenset[int]]:
    """All sets closed under ``blocked[i, j]`` (i in the set => j in it) without the base.

    Examples
    --------
    >>> import numpy as np
    >>> b = np.zeros((3, 3), dtype=bool); b[1, 2] = True  # part 1 pushes part 2
    >>> [sorted(g) for g in _closed_groups(b, base=0)]
    [[2], [1, 2]]
    """
    k = len(blocked)
    adj = [0] * k
    for i, j in zip(*np.nonzero(blocked), strict=True):
        adj[int(i)] |= 1 << int(j)
    masks = _closed_masks(adj, base)
    return [frozenset(i for i in range(k) if m >> i & 1) for m in masks]


class _Pairs:
    """Per pair of parts: its obstacle boxes, their face coordinates per axis, and a cache of
    the free distances along the ``2 D`` axis directions by relative offset.

    Coordinates are in units of ``unit`` (normalised length); when every face and start offset
    is an integer multiple of it the values are ``int`` and everything is exact (``eps = 0``).
    """

    def __init__(
        self, boxes: _Boxes, k: int, D: int, unit: float, exact: bool, tol: Tolerance
    ) -> None:
        self.D, self.eps = D, 0.0 if exact else tol.length / unit
        conv = (lambda v: np.round(v / unit)) if exact else (lambda v: v / unit)
        self.lo: dict[tuple[int, int], FloatArray] = {}
        self.hi: dict[tuple[int, int], FloatArray] = {}
        self.faces: dict[tuple[int, int, int], list[float]] = {}
        for i in range(k):
            for j in range(i + 1, k):
                sel = (boxes.i == i) & (boxes.j == j)
                if not sel.any():
                    continue
                lo, hi = conv(boxes.lo[sel]), conv(boxes.hi[sel])
                self.lo[i, j], self.hi[i, j] = lo, hi
        self.cast = int if exact else float
        self.cache: dict[tuple[Any, ...], tuple[list[float], tuple[int, ...]]] = {}

    def face_list(self, i: int, j: int, a: int) -> list[float]:
        """Sorted face coordinates of the pair's boxes along axis ``a``."""
        out = self.faces.get((i, j, a))
        if out is None:
            lo, hi = self.lo[i, j], self.hi[i, j]
            values = np.concatenate([lo[:, a], hi[:, a]]).tolist()
            out = self.faces[i, j, a] = sorted({self.cast(v) for v in values})
        return out

    def dist(
        self, i: int, j: int, pi: tuple[float, ...], pj: tuple[float, ...]
    ) -> tuple[list[float], tuple[int, ...]]:
        """Free distances of ``y = p_i - p_j`` along ``+e_0, -e_0, +e_1, ...`` and the
        directions in which it is blocked (distance 0)."""
        ck = (i, j, pi, pj)
        out = self.cache.get(ck)
        if out is not None:
            return out
        lo, hi = self.lo[i, j], self.hi[i, j]
        eps = self.eps
        yy = np.asarray(pi, dtype=np.float64) - np.asarray(pj, dtype=np.float64)
        inside = (yy > lo + eps) & (yy < hi - eps)
        others = (inside.sum(axis=1)[:, None] - inside) == self.D - 1
        ahead_p = lo - yy  # entering through the lower face, moving +
        ahead_m = yy - hi  # entering through the upper face, moving -
        dp = np.where(others & (ahead_p >= -eps), np.maximum(ahead_p, 0.0), np.inf).min(axis=0)
        dm = np.where(others & (ahead_m >= -eps), np.maximum(ahead_m, 0.0), np.inf).min(axis=0)
        dd = np.stack([dp, dm], axis=1).ravel().tolist()
        blocked = tuple(e for e, v in enumerate(dd) if v <= eps)
        out = (dd, blocked)
        self.cache[ck] = out
        return out


def _crossing(g: int, incident: list[list[tuple[int, int, int]]], k: int) -> list[tuple[int, int]]:
    """The pairs with one part in group ``g`` (a bitmask) and one outside: ``(pair, flip)``,
    ``flip`` 1 when the member is the pair's second part (its distances are the opposite
    direction's)."""
    out = []
    for i in range(k):
        if g >> i & 1:
            for idx, j, sign in incident[i]:
                if not g >> j & 1:
                    out.append((idx, 0 if sign > 0 else 1))
    return out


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
        Spent once per configuration expanded and checked for the time; running out gives
        "unknown" with the budget's reason. Its progress callback gets the statistics every
        few hundred configurations. ``None``: no limit.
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
    boxes = _as_boxes(system)
    if boxes is None:
        raise ValueError("search_moves needs an orthogonal assembly (axis-aligned boxes)")
    budget = Budget() if budget is None else budget
    t0 = time.perf_counter()
    tol = system.tol
    D, k, base = system.dimension, len(system.names), system.base
    stats: dict[str, Any] = {"nodes": 0, "obstacles": len(system.obstacles), "utests": 0}
    lattice = _lattice(system, boxes)
    exact = lattice is not None
    unit = _unit(system, lattice)
    stats["exact"] = exact
    pairs = _Pairs(boxes, k, D, unit, exact, tol)
    eps = pairs.eps
    key_step = tol.length / unit  # configurations closer than this are one
    plist = sorted(pairs.lo)
    ndir = 2 * D

    def finish(verdict: str, **kw: Any) -> SearchResult:
        stats.update(lp_calls=0, seconds=time.perf_counter() - t0)
        return SearchResult(verdict, stats=stats, **kw)

    State = tuple[tuple[float, ...], ...]  # one position per part, in lattice units

    def key(state: State) -> State:
        if exact:
            return state
        return tuple(tuple(round(v / key_step) for v in p) for p in state)

    P0 = _positions(system, system.start) / unit
    start: State = tuple(
        tuple(row) for row in (np.round(P0).astype(np.int64) if exact else P0).tolist()
    )
    parent: dict[State, tuple[State | None, State]] = {key(start): (None, start)}
    queue: deque[State] = deque([key(start)])
    # the pairs of each part, with the sign of its offset in the pair's relative offset
    incident: list[list[tuple[int, int, int]]] = [[] for _ in range(k)]
    for idx, (i, j) in enumerate(plist):
        incident[i].append((idx, j, 1))
        incident[j].append((idx, i, -1))
    small_steps = 8 if exact else 0
    pair_i = np.array([i for i, _ in plist], dtype=np.intp)
    pair_j = np.array([j for _, j in plist], dtype=np.intp)
    flip = np.arange(ndir) ^ 1  # the opposite direction
    cache_get = pairs.cache.get
    members_of: dict[int, list[int]] = {}
    crossing_of: dict[int, list[tuple[int, int]]] = {}
    rejected = False  # an escape that ``accept`` turned down: the set is not escape-free
    try:
        budget.check()
        while queue:
            budget.spend()
            node = queue.popleft()
            pos = parent[node][1]
            stats["nodes"] += 1
            if stats["nodes"] % 200 == 0:
                budget.report({**stats, "frontier": len(queue)})
            # per pair: free distances; per direction: who blocks whom (adj[e][i] bits j)
            pair_dist = []
            adj = [[0] * k for _ in range(ndir)]
            for i, j in plist:
                hit = cache_get((i, j, pos[i], pos[j]))
                dd, blocked = hit if hit is not None else pairs.dist(i, j, pos[i], pos[j])
                pair_dist.append(dd)
                for e in blocked:
                    adj[e][i] |= 1 << j  # i moving along e pushes j
                    adj[e ^ 1][j] |= 1 << i  # j moving against e pushes i
            dist: FloatArray | None = None
            for e in range(ndir):
                a, s = e // 2, (1 if e % 2 == 0 else -1)
                ak = tuple(adj[e])
                masks = _groups_of(ak, base)
                if not masks:
                    continue
                # per group the least distance of a member to a part outside
                if len(masks) * k < VECTOR_GROUPS:
                    reach = []
                    for g in masks:
                        cross = crossing_of.get(g)
                        if cross is None:
                            cross = crossing_of[g] = _crossing(g, incident, k)
                        reach.append(
                            min([pair_dist[idx][e ^ f] for idx, f in cross], default=np.inf)
                        )
                else:  # all groups at once; dist[e, i, j]: how far i may move along e before j
                    budget.check()
                    if dist is None:
                        dist = np.full((ndir, k, k), np.inf)
                        PD = np.array(pair_dist)
                        dist[:, pair_i, pair_j] = PD.T
                        dist[:, pair_j, pair_i] = PD[:, flip].T
                    G = _group_matrix(ak, base)
                    across = G[:, :, None] & ~G[:, None, :]
                    reach = np.where(across, dist[e][None], np.inf).min(axis=(1, 2)).tolist()
                for g, t_max in zip(masks, reach, strict=True):
                    if t_max <= eps:
                        continue
                    members = members_of.get(g)
                    if members is None:
                        members = members_of[g] = [i for i in range(k) if g >> i & 1]
                    if t_max == np.inf:
                        u = np.zeros(system.d)
                        for part in members:
                            u[system.columns[part] + a] = s
                        u /= np.linalg.norm(u)
                        if accept is not None and not accept(u):
                            rejected = True
                            continue
                        path = []
                        cur: State | None = node
                        while cur is not None:
                            prev, Q = parent[cur]
                            path.append(_config(system, np.array(Q, dtype=np.float64) * unit))
                            cur = prev
                        path.reverse()
                        stats["frontier"] = len(queue)
                        stats["moves"] = len(path) - 1
                        return finish("disassemblable", path=path, direction=u)
                    steps: Any
                    if t_max <= small_steps:
                        # lattice: every whole step is a configuration of the edge (BurrTools)
                        steps = range(1, int(t_max) + 1)
                    else:
                        # stops: every alignment of a moving face with a standing one
                        stops: dict[Any, float] = {}
                        crossing = [
                            (idx, i) for i in members for idx, j, _ in incident[i] if not g >> j & 1
                        ]
                        for idx, i in crossing:
                            pi, pj = plist[idx]
                            fa = pairs.face_list(pi, pj, a)
                            ya = pos[pi][a] - pos[pj][a]
                            if (pi == i) == (s > 0):
                                lo_i = bisect_right(fa, ya + eps)
                                hi_i = bisect_right(fa, ya + t_max + eps)
                                found = [f - ya for f in fa[lo_i:hi_i]]
                            else:
                                lo_i = bisect_left(fa, ya - t_max - eps)
                                hi_i = bisect_left(fa, ya - eps)
                                found = [ya - f for f in fa[lo_i:hi_i]]
                            for t in found:  # one stop per alignment (within the tolerance)
                                stops.setdefault(t if exact else round(t / key_step), t)
                        steps = sorted(stops.values())
                    for t in steps:
                        q = list(pos)
                        st = s * t
                        for i in members:
                            p = q[i]
                            q[i] = (*p[:a], p[a] + st, *p[a + 1 :])
                        nq = tuple(q)
                        kq = nq if exact else key(nq)
                        if kq not in parent:
                            parent[kq] = (node, nq)
                            queue.append(kq)
    except Exhausted as exc:
        stats["frontier"] = len(queue)
        return finish("unknown", reason=exc.reason.value)
    stats["frontier"] = 0
    certificate = None
    if rejected:
        stats["certificate"] = "escapes rejected"
    elif len(parent) > CERTIFICATE_LIMIT:
        stats["certificate"] = "too large"
    else:
        certificate = _certificate(system, [p for _, p in parent.values()], start, lattice)
    return finish("interlocked", certificate=certificate)


def _certificate(
    system: TranslationalSystem,
    states: list[tuple[tuple[float, ...], ...]],
    start: tuple[tuple[float, ...], ...],
    lattice: int | None,
) -> dict[str, Any]:
    """The closed set of configurations in the user's units (whole steps on a lattice)."""
    if lattice is not None:  # positions are already whole numbers of steps
        configurations: list[Any] = [[list(map(int, p)) for p in q] for q in states]
        first: Any = [list(map(int, p)) for p in start]
        step: float | None = 1.0 / lattice
    else:
        scale = system.scale
        configurations = (np.array(states, dtype=np.float64) * scale).tolist()
        first = (np.array(start, dtype=np.float64) * scale).tolist()
        step = None
    return {
        "kind": "closed_moves",
        "parts": list(system.names),
        "base": system.names[system.base],
        "step": step,
        "start": first,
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
    boxes = _as_boxes(system)
    if boxes is None:
        raise ValueError("contact_pairs needs an orthogonal assembly (axis-aligned boxes)")
    D, k = system.dimension, len(system.names)
    lattice = _lattice(system, boxes)
    unit = _unit(system, lattice)
    pairs = _Pairs(boxes, k, D, unit, lattice is not None, system.tol)
    P = _positions(system, system.start) / unit
    if lattice is not None:
        P = np.round(P)
    out = []
    for i, j in sorted(pairs.lo):
        pi, pj = tuple(P[i].tolist()), tuple(P[j].tolist())
        if pairs.dist(i, j, pi, pj)[1]:
            out.append((i, j))
    return out


def _config(system: TranslationalSystem, P: FloatArray) -> FloatArray:
    x = np.zeros(system.d)
    for part, c in system.columns.items():
        x[c : c + system.dimension] = P[part]
    return x
