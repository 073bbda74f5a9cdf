"""Convex decomposition of planar polygons with holes (DESIGN.md §2: unions of convex pieces).

A constrained Delaunay triangulation of the polygon (shapely / GEOS) is merged greedily into
convex pieces (Hertel-Mehlhorn): a diagonal is removed whenever the union of the two pieces it
separates is still convex. The result has at most four times the minimum number of pieces and is
exact in the sense that the pieces tile the polygon (their union is the polygon, interiors are
disjoint), which the tests check with shapely. Rectilinear polygons (every edge parallel to an
axis) are cut into axis-aligned rectangles instead, so that their obstacles are boxes and the
orthogonal planner applies.

Examples
--------
>>> from assemblyplan.geometry.polygon import make_polygon
>>> from assemblyplan.geometry.decompose import convex_pieces
>>> L = make_polygon([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]])
>>> len(convex_pieces(L))
2
>>> square = make_polygon([[0, 0], [1, 0], [1, 1], [0, 1]])
>>> convex_pieces(square)[0].tolist()
[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
"""

from __future__ import annotations

import itertools

import numpy as np
from numpy.typing import NDArray

from assemblyplan.geometry.polygon import PolygonWithHoles, ring_area
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["convex_pieces", "is_convex", "is_rectilinear", "rectangles", "simplify_convex"]

FloatArray = NDArray[np.float64]


def _cross(o: FloatArray, a: FloatArray, b: FloatArray) -> float:
    return float((a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]))


def is_convex(ring: FloatArray, *, tol: Tolerance = DEFAULT_TOLERANCE) -> bool:
    """Whether a ccw ring is convex (collinear vertices allowed).

    A turn the wrong way by at most ``tol.roundoff`` times the ring's size squared (a cross
    product) is collinear.

    Examples
    --------
    >>> import numpy as np
    >>> is_convex(np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]))
    True
    >>> is_convex(np.array([[0.0, 0.0], [2.0, 0.0], [1.0, 0.2], [1.0, 1.0]]))
    False
    """
    m = len(ring)
    scale = float(np.abs(ring - ring.mean(axis=0)).max()) ** 2
    rtol = tol.roundoff
    return all(_cross(ring[i - 1], ring[i], ring[(i + 1) % m]) >= -rtol * scale for i in range(m))


def simplify_convex(ring: FloatArray, *, tol: Tolerance = DEFAULT_TOLERANCE) -> FloatArray:
    """Drop collinear vertices of a convex ccw ring; start at the lexicographically least vertex.

    A vertex whose turn (a cross product) is at most ``tol.roundoff`` times the ring's size
    squared is collinear.
    """
    rtol = tol.roundoff
    scale = float(np.abs(ring - ring.mean(axis=0)).max()) ** 2
    pts = list(ring)
    changed = True
    while changed and len(pts) > 3:
        changed = False
        for i in range(len(pts)):
            if abs(_cross(pts[i - 1], pts[i], pts[(i + 1) % len(pts)])) <= rtol * scale:
                del pts[i]
                changed = True
                break
    out = np.array(pts, dtype=np.float64)
    start = int(np.lexsort((out[:, 1], out[:, 0]))[0])
    out = np.roll(out, -start, axis=0)
    out.setflags(write=False)
    return out


def _triangles(poly: PolygonWithHoles) -> list[list[tuple[float, float]]]:
    import shapely

    tris = shapely.constrained_delaunay_triangles(poly.to_shapely())
    out = []
    for t in shapely.get_parts(tris):
        ring = np.asarray(t.exterior.coords)[:-1]
        if ring_area(ring) < 0:
            ring = ring[::-1]
        if ring_area(ring) > 0:
            out.append([(float(x), float(y)) for x, y in ring])
    return out


def _merge(
    a: list[tuple[float, float]], b: list[tuple[float, float]], tol: Tolerance
) -> list | None:
    """Union of two ccw convex rings sharing exactly one edge, if convex; else None."""
    na, nb = len(a), len(b)
    for i in range(na):
        p, q = a[i], a[(i + 1) % na]
        for j in range(nb):
            if b[j] == q and b[(j + 1) % nb] == p:
                # walk a from q around to p, then b from p around to q
                ring = [a[(i + 1 + k) % na] for k in range(na)]  # q ... p
                ring += [b[(j + 2 + k) % nb] for k in range(nb - 2)]  # after p ... before q
                arr = np.array(ring)
                return ring if is_convex(arr, tol=tol) else None
    return None


def is_rectilinear(poly: PolygonWithHoles) -> bool:
    """Whether every edge of the polygon (holes included) is parallel to an axis.

    Examples
    --------
    >>> from assemblyplan.geometry.polygon import make_polygon
    >>> is_rectilinear(make_polygon([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]]))
    True
    >>> is_rectilinear(make_polygon([[0, 0], [1, 0], [0, 1]]))
    False
    """
    for ring in (poly.exterior, *poly.holes):
        e = np.roll(ring, -1, axis=0) - ring
        if np.any((e[:, 0] != 0) & (e[:, 1] != 0)):
            return False
    return True


def rectangles(poly: PolygonWithHoles) -> tuple[FloatArray, ...]:
    """Axis-aligned rectangles tiling a rectilinear polygon (vertical slabs, merged along x).

    The polygon is cut at every vertex x-coordinate into slabs; each slab is a union of
    y-intervals; rectangles of neighbouring slabs with the same y-interval are merged. Exact on
    the given coordinates.

    Examples
    --------
    >>> from assemblyplan.geometry.polygon import make_polygon
    >>> L = make_polygon([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]])
    >>> for r in rectangles(L):
    ...     print(r.tolist())
    [[0.0, 0.0], [1.0, 0.0], [1.0, 2.0], [0.0, 2.0]]
    [[1.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 1.0]]
    """
    rings = (poly.exterior, *poly.holes)
    xs = np.unique(np.concatenate([r[:, 0] for r in rings]))
    open_rects: dict[tuple[float, float], float] = {}  # (y0, y1) -> x where it started
    done: list[tuple[float, float, float, float]] = []
    edges = []
    for ring in rings:
        nxt = np.roll(ring, -1, axis=0)
        for p, q in zip(ring, nxt, strict=True):
            if p[0] == q[0]:
                continue  # vertical edges do not bound slabs from above or below
            edges.append((min(p[0], q[0]), max(p[0], q[0]), p[1]))
    for x0, x1 in itertools.pairwise(xs):
        xm = 0.5 * (x0 + x1)
        ys = sorted(y for a, b, y in edges if a < xm < b)
        intervals = {(float(ys[t]), float(ys[t + 1])) for t in range(0, len(ys) - 1, 2)}
        for iv in list(open_rects):
            if iv not in intervals:
                done.append((open_rects.pop(iv), float(x0), *iv))
        for iv in intervals:
            open_rects.setdefault(iv, float(x0))
    for iv, start in open_rects.items():
        done.append((start, float(xs[-1]), *iv))
    out = []
    for x0, x1, y0, y1 in sorted(done):
        r = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=np.float64)
        r.setflags(write=False)
        out.append(r)
    return tuple(out)


def convex_pieces(
    poly: PolygonWithHoles, *, tol: Tolerance = DEFAULT_TOLERANCE
) -> tuple[FloatArray, ...]:
    """Convex pieces (ccw ``(m, 2)`` read-only arrays) that tile ``poly``.

    Parameters
    ----------
    poly : PolygonWithHoles
    tol : Tolerance
        ``tol.roundoff`` decides collinear vertices (:func:`is_convex`, :func:`simplify_convex`).

    Returns
    -------
    tuple of (m, 2) float arrays
        A single piece when ``poly`` is convex and has no holes.
    """
    if not poly.holes and is_convex(poly.exterior, tol=tol):
        return (simplify_convex(poly.exterior, tol=tol),)
    if is_rectilinear(poly):  # rectangles: fewer pieces, and axis-aligned obstacles
        return rectangles(poly)
    pieces = _triangles(poly)
    merged = True
    while merged:
        merged = False
        for i in range(len(pieces)):
            for j in range(i + 1, len(pieces)):
                u = _merge(pieces[i], pieces[j], tol)
                if u is not None:
                    pieces[i] = u
                    del pieces[j]
                    merged = True
                    break
            if merged:
                break
    return tuple(simplify_convex(np.array(p, dtype=np.float64), tol=tol) for p in pieces)
