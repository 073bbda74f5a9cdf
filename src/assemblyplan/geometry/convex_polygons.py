"""Convex polygons in space stored end to end, and Sutherland-Hodgman clipping of many at once.

A list of convex polygons is two arrays: ``points`` ``(N, 3)``, the corners of all polygons one
polygon after the other, each in order around it, and ``start`` ``(k + 1,)``, polygon ``i`` being
``points[start[i]:start[i + 1]]``. The binary space partition (:mod:`~assemblyplan.geometry.bsp`)
keeps its cells' facets and the pieces of faces in them so, and splits thousands of polygons per
plane with a few numpy passes instead of a loop per polygon.

:func:`clip_polygons` is Sutherland and Hodgman's algorithm ("Reentrant polygon clipping", 1974)
for one plane, applied to every polygon at once: a corner within ``eps`` of the plane belongs to
both sides, an edge from one side beyond ``eps`` to the other gets a crossing point, computed from
its end on the negative side so that two polygons sharing the edge get the same point.
:func:`section` orders the points where a convex cell meets a plane into its new facet.

Examples
--------
A unit square cut by the plane ``x = 0.25``:

>>> import numpy as np
>>> from assemblyplan.geometry.convex_polygons import clip_polygons, signed_distances
>>> square = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=float)
>>> start = np.array([0, 4])
>>> d = signed_distances(square, np.array([1.0, 0.0, 0.0]), 0.25)
>>> (below, _), (above, _), crossings = clip_polygons(square, start, d, 1e-12)
>>> below[:, :2].tolist(), above[:, :2].tolist()
([[0.0, 0.0], [0.25, 0.0], [0.25, 1.0], [0.0, 1.0]], [[0.25, 0.0], [1.0, 0.0], [1.0, 1.0], [0.25, 1.0]])
"""  # noqa: E501

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "area_vectors",
    "clip_polygons",
    "corner_counts",
    "next_corner",
    "pick",
    "plane_basis",
    "row_cross",
    "rows",
    "section",
    "signed_distances",
    "starts",
    "subset",
    "unique_rows",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
BoolArray = NDArray[np.bool_]
Polygons = tuple[FloatArray, IntArray]

_ROW = np.dtype((np.void, 3 * np.dtype(np.float64).itemsize))
_FEW_ROWS = 256


def signed_distances(points: FloatArray, n: FloatArray, c: float) -> FloatArray:
    """``points @ n - c``, elementwise, so that equal points get bitwise equal distances
    wherever they are in the array (a matrix product need not).

    Examples
    --------
    >>> signed_distances(np.array([[1.0, 2.0, 3.0]]), np.array([0.0, 0.0, 1.0]), 1.0).tolist()
    [2.0]
    """
    return np.asarray(points[:, 0] * n[0] + points[:, 1] * n[1] + points[:, 2] * n[2] - c)


def row_cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """Row-wise cross products of two ``(k, 3)`` arrays (``np.cross`` without its overhead).

    Examples
    --------
    >>> row_cross(np.array([[1.0, 0.0, 0.0]]), np.array([[0.0, 1.0, 0.0]])).tolist()
    [[0.0, 0.0, 1.0]]
    """
    ax, ay, az = a[:, 0], a[:, 1], a[:, 2]
    bx, by, bz = b[:, 0], b[:, 1], b[:, 2]
    return np.column_stack([ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx])


def next_corner(start: IntArray) -> IntArray:
    """Per corner, the index of the next corner of its polygon (cyclically).

    Examples
    --------
    >>> next_corner(np.array([0, 3, 7])).tolist()
    [1, 2, 0, 4, 5, 6, 3]
    """
    nxt = np.arange(1, int(start[-1]) + 1)
    nxt[start[1:] - 1] = start[:-1]
    return nxt


def starts(lengths: IntArray) -> IntArray:
    """The ``start`` array of polygons with these numbers of corners.

    Examples
    --------
    >>> starts(np.array([3, 4])).tolist()
    [0, 3, 7]
    """
    out = np.zeros(len(lengths) + 1, dtype=np.intp)
    lengths.cumsum(out=out[1:])
    return out


def rows(points: FloatArray, which: Any) -> FloatArray:
    """``points[which]`` for an ``(N, 3)`` float array; many rows are moved as one item each
    (much faster than numpy's indexing of short rows).

    Examples
    --------
    >>> P = np.arange(3000.0).reshape(1000, 3)
    >>> rows(P, P[:, 0] > 2990).tolist(), rows(P, [1]).tolist()
    ([[2991.0, 2992.0, 2993.0], [2994.0, 2995.0, 2996.0], [2997.0, 2998.0, 2999.0]], [[3.0, 4.0, 5.0]])
    """  # noqa: E501
    if len(points) < _FEW_ROWS:
        return np.asarray(points[which])
    items = np.ascontiguousarray(points).view(_ROW).ravel()
    return np.asarray(items[which].view(np.float64).reshape(-1, 3))


def corner_counts(mask: BoolArray, start: IntArray) -> IntArray:
    """Per polygon, how many of its corners are in ``mask``.

    Examples
    --------
    >>> corner_counts(np.array([True, False, True, True, False]), np.array([0, 3, 5])).tolist()
    [2, 1]
    """
    total = np.zeros(len(mask) + 1, dtype=np.intp)
    mask.cumsum(out=total[1:])
    return np.asarray(total[start[1:]] - total[start[:-1]])


def pick(points: FloatArray, start: IntArray, sel: IntArray) -> Polygons:
    """The polygons numbered ``sel``, end to end (the work is theirs, not the list's).

    Examples
    --------
    >>> P = np.arange(21.0).reshape(7, 3)
    >>> pts, s = pick(P, np.array([0, 3, 7]), np.array([1]))
    >>> pts[:, 0].tolist(), s.tolist()
    ([9.0, 12.0, 15.0, 18.0], [0, 4])
    """
    lengths = start[sel + 1] - start[sel]
    out = starts(lengths)
    idx = np.arange(out[-1], dtype=np.intp) + (start[sel] - out[:-1]).repeat(lengths)
    return rows(points, idx), out


def subset(points: FloatArray, start: IntArray, lengths: IntArray, keep: BoolArray) -> Polygons:
    """The polygons where ``keep`` (``lengths``: their numbers of corners), end to end; a few
    are gathered by number (:func:`pick`).

    Examples
    --------
    >>> P = np.arange(21.0).reshape(7, 3)
    >>> pts, s = subset(P, np.array([0, 3, 7]), np.array([3, 4]), np.array([True, False]))
    >>> pts[:, 0].tolist(), s.tolist()
    ([0.0, 3.0, 6.0], [0, 3])
    """
    few = keep.nonzero()[0]
    if 8 * len(few) < len(keep):
        return pick(points, start, few)
    return rows(points, keep.repeat(lengths)), starts(lengths[keep])


def area_vectors(points: FloatArray, start: IntArray) -> FloatArray:
    """Per polygon, twice its area times its unit normal (by the order of its corners).

    Examples
    --------
    >>> square = np.array([[0, 0, 0], [2, 0, 0], [2, 2, 0], [0, 2, 0]], dtype=float)
    >>> area_vectors(square, np.array([0, 4])).tolist()
    [[0.0, 0.0, 8.0]]
    """
    heads = start[:-1]
    rel = points - points[heads].repeat(start[1:] - heads, axis=0)
    return np.asarray(np.add.reduceat(row_cross(rel, rel[next_corner(start)]), heads, axis=0))


def unique_rows(points: FloatArray) -> FloatArray:
    """The distinct rows (bitwise equal ones are one), sorted.

    Examples
    --------
    >>> unique_rows(np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])).tolist()
    [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0]]
    """
    if len(points) < 2:
        return points
    s = points[np.lexsort(points.T[::-1])]
    keep = np.ones(len(s), dtype=bool)
    keep[1:] = np.any(s[1:] != s[:-1], axis=1)
    return np.asarray(s[keep])


def clip_polygons(
    points: FloatArray, start: IntArray, d: FloatArray, eps: float
) -> tuple[Polygons, Polygons, FloatArray]:
    """Sutherland-Hodgman, all at once, on polygons that a plane cuts.

    Parameters
    ----------
    points, start : polygons end to end
        Each with a corner at ``d < -eps`` and one at ``d > eps``.
    d : (N,) float array
        The corners' signed distances from the plane (:func:`signed_distances`).
    eps : float
        Corners with ``|d| <= eps`` lie on the plane (they belong to both parts).

    Returns
    -------
    below, above : polygons end to end
        The part of each polygon with ``d <= eps`` and with ``d >= -eps``, in order.
    crossings : (c, 3) float array
        The points where edges cross from one side to the other (in both parts).
    """
    n = len(d)
    nxt = next_corner(start)
    neg, pos = d < -eps, d > eps
    ci = ((neg & pos[nxt]) | (pos & neg[nxt])).nonzero()[0]
    j = nxt[ci]
    a = np.where(neg[ci], ci, j)  # from the negative end: both polygons of an edge agree
    b = np.where(neg[ci], j, ci)
    t = d[a] / (d[a] - d[b])
    pa = rows(points, a)
    X = pa + t[:, None] * (rows(points, b) - pa)
    slots = np.empty((n, 2, 3))  # each corner, then the crossing after it (if any)
    slots[:, 0] = points
    slots[ci, 1] = X
    crossing = np.zeros(n, dtype=bool)
    crossing[ci] = True
    crossed = corner_counts(crossing, start)
    out = []
    for keep in (~pos, ~neg):
        mask = np.column_stack([keep, crossing]).ravel()
        out.append((rows(slots.reshape(-1, 3), mask), starts(corner_counts(keep, start) + crossed)))
    return out[0], out[1], X


def plane_basis(n: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Per unit normal (rows of ``n``), unit vectors ``u``, ``v`` with ``u x v = n``.

    Examples
    --------
    >>> u, v = plane_basis(np.array([[0.0, 0.0, 1.0]]))
    >>> (row_cross(u, v) + 0.0).tolist()
    [[0.0, 0.0, 1.0]]
    """
    axis = np.eye(3)[np.argmin(np.abs(n), axis=1)]
    u = row_cross(n, axis)
    u /= np.linalg.norm(u, axis=1)[:, None]
    return u, row_cross(n, u)


def section(points: FloatArray, u: FloatArray, v: FloatArray) -> FloatArray | None:
    """Points on one plane (spanned by ``u`` and ``v``) in convex position, as a polygon: the
    distinct ones in angular order about their mean; ``None`` for fewer than three.

    Examples
    --------
    >>> pts = np.array([[1.0, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0], [1, 0, 0]])
    >>> section(pts, np.array([1.0, 0, 0]), np.array([0.0, 1, 0]))[:, :2].tolist()
    [[0.0, -1.0], [1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]]
    >>> section(pts[:2], np.array([1.0, 0, 0]), np.array([0.0, 1, 0])) is None
    True
    """
    P = unique_rows(points)
    if len(P) < 3:
        return None
    rel = P - P.mean(axis=0)
    return np.asarray(P[np.argsort(np.arctan2(rel @ v, rel @ u), kind="stable")])
