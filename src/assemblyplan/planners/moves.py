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
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.constraints.translational import TranslationalSystem
from assemblyplan.planners.translational import SearchResult

__all__ = ["is_orthogonal", "search_moves"]

FloatArray = NDArray[np.float64]
EPS = 1e-9
"""Length tolerance in normalised units (the assembly has size 1)."""


@dataclass(frozen=True)
class _Boxes:
    """Obstacles as boxes: ``lo, hi`` of shape ``(n, D)``, and their parts ``i, j``."""

    lo: FloatArray
    hi: FloatArray
    i: NDArray[np.intp]
    j: NDArray[np.intp]


def _as_boxes(system: TranslationalSystem) -> _Boxes | None:
    D = system.dimension
    los, his, iis, jjs = [], [], [], []
    for ob in system.obstacles:
        N, c = ob.normals, ob.offsets
        if len(N) != 2 * D:
            return None
        lo = np.full(D, np.nan)
        hi = np.full(D, np.nan)
        for n, off in zip(N, c, strict=True):
            axis = int(np.argmax(np.abs(n)))
            if abs(abs(n[axis]) - 1.0) > 1e-12 or np.abs(np.delete(n, axis)).max() > 1e-12:
                return None
            if n[axis] > 0:
                hi[axis] = off
            else:
                lo[axis] = -off
        if np.isnan(lo).any() or np.isnan(hi).any():
            return None
        los.append(lo)
        his.append(hi)
        iis.append(ob.i)
        jjs.append(ob.j)
    if not los:
        D0 = np.zeros((0, D))
        return _Boxes(D0, D0, np.zeros(0, np.intp), np.zeros(0, np.intp))
    return _Boxes(np.array(los), np.array(his), np.array(iis), np.array(jjs))


def is_orthogonal(system: TranslationalSystem) -> bool:
    """Whether every obstacle is an axis-aligned box (all constraints bound one difference)."""
    return _as_boxes(system) is not None


def _positions(system: TranslationalSystem, x: FloatArray) -> FloatArray:
    D = system.dimension
    P = np.zeros((len(system.names), D))
    P[system.base] = system.fixed
    for part, c in system.columns.items():
        P[part] = x[c : c + D]
    return P


def _closed_groups(blocked: NDArray[np.bool_], base: int) -> list[frozenset[int]]:
    """All sets closed under ``blocked[i, j]`` (i in the set => j in it) without the base.

    Closures of single parts, then all their unions, as bitmasks.

    Examples
    --------
    >>> import numpy as np
    >>> b = np.zeros((3, 3), dtype=bool); b[1, 2] = True  # part 1 pushes part 2
    >>> [sorted(g) for g in _closed_groups(b, base=0)]
    [[2], [1, 2]]
    """
    k = len(blocked)
    rows, cols = np.nonzero(blocked)
    adj = [0] * k
    for i, j in zip(rows.tolist(), cols.tolist(), strict=True):
        adj[i] |= 1 << j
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
    out = [frozenset(i for i in range(k) if m >> i & 1) for m in groups]
    return sorted(out, key=lambda g: (len(g), sorted(g)))


def search_moves(
    system: TranslationalSystem,
    *,
    time_limit: float | None = None,
    budget_states: int | None = None,
    progress: Callable[[dict[str, Any]], None] | None = None,
    accept: Callable[[FloatArray], bool] | None = None,
) -> SearchResult:
    """Fewest group moves along the axes to the first separation of an orthogonal assembly.

    Parameters
    ----------
    system : TranslationalSystem
        Must be orthogonal (:func:`is_orthogonal`).
    time_limit : float or None
        Seconds; running out gives "unknown".
    budget_states : int or None
        Most configurations expanded; running out gives "unknown".
    progress : callable or None
        Called now and then with the statistics so far.
    accept : callable or None
        Called with each separating direction found; the search ends at the first one
        accepted (default: the first one) and goes on past the others.

    Returns
    -------
    SearchResult
        ``path``: the configurations after each move (normalised); ``direction``: the escape
        (the moving group along one axis); ``stats["nodes"]`` counts configurations expanded,
        ``stats["moves"]`` the moves of the path.
    """
    boxes = _as_boxes(system)
    if boxes is None:
        raise ValueError("search_moves needs an orthogonal assembly (axis-aligned boxes)")
    t0 = time.perf_counter()
    deadline = None if time_limit is None else t0 + time_limit
    D, k, base = system.dimension, len(system.names), system.base
    stats: dict[str, Any] = {"nodes": 0, "obstacles": len(system.obstacles), "utests": 0}

    def finish(verdict: str, **kw: Any) -> SearchResult:
        stats.update(lp_calls=0, seconds=time.perf_counter() - t0)
        return SearchResult(verdict, stats=stats, **kw)

    def key(P: FloatArray) -> tuple[int, ...]:
        return tuple(np.round((P - P[base]) / EPS * 1e-3).astype(np.int64).ravel().tolist())

    start = _positions(system, system.start)
    parent: dict[tuple[int, ...], tuple[tuple[int, ...] | None, FloatArray]] = {
        key(start): (None, start)
    }
    queue: deque[tuple[int, ...]] = deque([key(start)])
    lo, hi, oi, oj = boxes.lo, boxes.hi, boxes.i, boxes.j
    while queue:
        if deadline is not None and time.perf_counter() > deadline:
            stats["frontier"] = len(queue)
            return finish("unknown")
        if budget_states is not None and stats["nodes"] >= budget_states:
            stats["frontier"] = len(queue)
            return finish("unknown")
        node = queue.popleft()
        P = parent[node][1]
        stats["nodes"] += 1
        if progress is not None and stats["nodes"] % 200 == 0:
            progress({**stats, "frontier": len(queue)})
        y = P[oi] - P[oj]  # relative offsets of every obstacle, (n, D)
        inside = (y > lo + EPS) & (y < hi - EPS)  # strictly inside per axis
        for a in range(D):
            others = np.asarray(
                np.delete(inside, a, axis=1).all(axis=1) if D > 1 else np.ones(len(y)), dtype=bool
            )
            at_lo = np.abs(y[:, a] - lo[:, a]) <= EPS
            at_hi = np.abs(y[:, a] - hi[:, a]) <= EPS
            for s in (1.0, -1.0):
                # y moves by +s when i moves (relative to j), by -s when j moves
                blocked = np.zeros((k, k), dtype=bool)
                hit_i = others & (at_lo if s > 0 else at_hi)  # i moving +s runs into K
                hit_j = others & (at_hi if s > 0 else at_lo)  # j moving +s: y moves -s
                blocked[oi[hit_i], oj[hit_i]] = True
                blocked[oj[hit_j], oi[hit_j]] = True
                for group in _closed_groups(blocked, base):
                    gmask = np.zeros(k, dtype=bool)
                    gmask[list(group)] = True
                    crossing = gmask[oi] != gmask[oj]
                    if not crossing.any():
                        continue
                    sigma = np.where(gmask[oi], s, -s)[crossing]
                    ya = y[crossing, a]
                    la, ha = lo[crossing, a], hi[crossing, a]
                    oth = others[crossing]
                    # collision: the ray enters the open box (others strictly inside)
                    enter = np.where(sigma > 0, la - ya, ya - ha)
                    ahead = oth & (enter >= -EPS)
                    t_max = float(enter[ahead].min()) if ahead.any() else np.inf
                    if not np.isfinite(t_max):
                        u = np.zeros(system.d)
                        for part, c in system.columns.items():
                            if gmask[part]:
                                u[c + a] = s
                        u /= np.linalg.norm(u)
                        if accept is not None and not accept(u):
                            continue
                        path = []
                        cur: tuple[int, ...] | None = node
                        while cur is not None:
                            prev, Q = parent[cur]
                            path.append(_config(system, Q))
                            cur = prev
                        path.reverse()
                        stats["frontier"] = len(queue)
                        stats["moves"] = len(path) - 1
                        return finish("disassemblable", path=path, direction=u)
                    if t_max <= EPS:
                        continue
                    # stops: every alignment of faces along the way, up to the collision
                    cand = np.concatenate([sigma * (la - ya), sigma * (ha - ya)])
                    stops = np.unique(np.round(cand[(cand > EPS) & (cand <= t_max + EPS)], 12))
                    for t in stops:
                        Q = P.copy()
                        Q[gmask, a] += s * t
                        kq = key(Q)
                        if kq not in parent:
                            parent[kq] = (node, Q)
                            queue.append(kq)
    stats["frontier"] = 0
    return finish("interlocked")


def _config(system: TranslationalSystem, P: FloatArray) -> FloatArray:
    x = np.zeros(system.d)
    for part, c in system.columns.items():
        x[c : c + system.dimension] = P[part]
    return x
