"""Shortcuts: straight segments through free space in place of stretches of a cell path.

A D-node search (paper §4.3) returns a path through door points, one per cell change; depth
first it wanders (on the bookcase, hundreds of doors before one shelf is out) and breadth first
it still turns at every door. A straight segment between two waypoints of the path that meets
no obstacle's interior is a motion as good as the stretch between them, so the path is walked
greedily: from the current waypoint, the furthest next one that a free segment reaches.

A segment ``x(t) = a + t (b - a)``, ``t`` in ``[0, 1]``, meets the interior of an obstacle
``K = {y : N y <= c}`` of the pair ``(i, j)`` (unit normals ``N``; ``y = p_i - p_j``) exactly
when some ``t`` has ``N_f y(t) < c_f`` on every facet ``f``: an interval of ``t`` per facet,
intersected. With a margin ``eps`` (every facet by more than ``eps``), a segment passed as
free penetrates no obstacle by more than ``eps``: the verifier's measure of overlap. The
margin is a tenth of the contact tolerance, ``system.tol.contact / 10``, unless given. Box
obstacles are tested all at once per axis (slabs), others facet by facet.

Examples
--------
>>> import numpy as np
>>> from assemblyplan.problem import make_assembly, spatial_part
>>> from assemblyplan.constraints.translational import compile_translational
>>> wall = [[0, 0, 0, 1, 3, 1], [2, 0, 0, 3, 3, 1], [1, 2, 0, 2, 3, 1]]  # a U open at y = 0
>>> parts = [spatial_part("U", boxes=wall), spatial_part("peg", boxes=[[1, 1, 0, 2, 2, 1]])]
>>> system = compile_translational(make_assembly("u", 3, parts))
>>> s = system.scale
>>> a, b = system.start, system.start + np.array([0.0, -3.0, 0.0]) / s
>>> segment_free(system, a, b), segment_free(system, a, a + np.array([0.0, 3.0, 0.0]) / s)
(True, False)
>>> out = shortcut_path(system, [a, a + np.array([0.0, -1.0, 0.0]) / s, b])
>>> len(out)  # the middle waypoint is not needed
2
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from assemblyplan.constraints.translational import Obstacle, TranslationalSystem

__all__ = ["segment_free", "shortcut_margin", "shortcut_path"]

FloatArray = NDArray[np.float64]


_Table = tuple[
    NDArray[np.intp], NDArray[np.intp], FloatArray, FloatArray, FloatArray, NDArray[np.intp]
]


def shortcut_margin(system: TranslationalSystem) -> float:
    """Penetration a shortcut may have (normalised units): a tenth of the contact tolerance
    the verifier accepts, ``system.tol.contact / 10``."""
    return system.tol.contact / 10


def _box_table(system: TranslationalSystem) -> _Table:
    """Per box obstacle and axis: the variables of ``p_i`` and ``p_j`` (``d``: the base), the
    base's offset, and the box; per obstacle, which column block moves it (``-1``: none)."""
    assert system.boxes is not None
    D, n = system.dimension, len(system.obstacles)
    ii, jj = system.obstacles.pairs()
    col = np.full(len(system.names), system.d, dtype=np.intp)
    for part, c in system.columns.items():
        col[part] = c
    pv = np.where(col[ii][:, None] < system.d, col[ii][:, None] + np.arange(D), system.d)
    qv = np.where(col[jj][:, None] < system.d, col[jj][:, None] + np.arange(D), system.d)
    shift = np.zeros((n, D))
    shift[col[ii] == system.d] += system.fixed
    shift[col[jj] == system.d] -= system.fixed
    return pv, qv, shift, system.boxes[0], system.boxes[1], np.stack([col[ii], col[jj]], axis=1)


def segment_free(
    system: TranslationalSystem,
    a: FloatArray,
    b: FloatArray,
    eps: float | None = None,
    _table: _Table | None = None,
) -> bool:
    """Whether the straight motion from ``a`` to ``b`` meets no obstacle's interior by more
    than ``eps`` (normalised units; ``None``: :func:`shortcut_margin`)."""
    if eps is None:
        eps = shortcut_margin(system)
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    if system.boxes is not None:
        pv, qv, shift, lo, hi, cols = _table if _table is not None else _box_table(system)
        # only the obstacles of pairs with a part that moves
        D = system.dimension
        moves = np.append(np.any((a != b).reshape(-1, D), axis=1), False)
        near = np.nonzero(moves[np.minimum(cols, system.d) // D].any(axis=1))[0]
        if not len(near):
            return True
        pv, qv, shift, lo, hi = pv[near], qv[near], shift[near], lo[near], hi[near]
        xa, xb = np.append(a, 0.0), np.append(b, 0.0)
        ya = xa[pv] - xa[qv] + shift
        dy = (xb[pv] - xb[qv] + shift) - ya
        with np.errstate(divide="ignore", invalid="ignore"):
            t1 = (lo + eps - ya) / dy
            t2 = (hi - eps - ya) / dy
        moving = dy != 0
        inside = (ya > lo + eps) & (ya < hi - eps)  # a still axis: inside for all t, or never
        t_in = np.where(moving, np.minimum(t1, t2), np.where(inside, -np.inf, np.inf))
        t_out = np.where(moving, np.maximum(t1, t2), np.where(inside, np.inf, -np.inf))
        enter = np.maximum(t_in.max(axis=1), 0.0)
        leave = np.minimum(t_out.min(axis=1), 1.0)
        return not bool(np.any(enter < leave))
    obstacles: Sequence[Obstacle] = system.obstacles
    if system.local is not None:  # the obstacles the segment's box reaches (paper §5.4)
        ids = system.local.near(np.minimum(a, b), np.maximum(a, b))
        obstacles = [system.obstacles[o] for o in ids]
    for ob in obstacles:
        alpha = ob.rows @ a - ob.rhs  # free where some facet has rows x >= rhs
        beta = ob.rows @ b - ob.rhs - alpha
        lo_t, hi_t = 0.0, 1.0
        for al, be in zip(alpha.tolist(), beta.tolist(), strict=True):
            # inside the facet by eps: al + t be < -eps
            if be > 0:
                hi_t = min(hi_t, (-eps - al) / be)
            elif be < 0:
                lo_t = max(lo_t, (-eps - al) / be)
            elif al >= -eps:
                lo_t, hi_t = 1.0, 0.0
            if lo_t >= hi_t:
                break
        if lo_t < hi_t:
            return False
    return True


def shortcut_path(
    system: TranslationalSystem, points: Sequence[FloatArray], eps: float | None = None
) -> list[FloatArray]:
    """The path with every stretch that one free straight segment can replace replaced: from
    each kept waypoint, on to the last of the following ones that a free segment reaches
    without a blocked one before it (by more than ``eps``; ``None``: :func:`shortcut_margin`).
    The ends stay."""
    if eps is None:
        eps = shortcut_margin(system)
    pts = [np.asarray(p, dtype=np.float64) for p in points]
    if len(pts) <= 2:
        return pts
    table = _box_table(system) if system.boxes is not None else None
    out = [pts[0]]
    i = 0
    while i < len(pts) - 1:
        j = i + 1
        while j + 1 < len(pts) and segment_free(system, pts[i], pts[j + 1], eps, table):
            j += 1
        out.append(pts[j])
        i = j
    return out
