"""Convex decomposition of planar polygons with holes (parts are unions of convex pieces).

A triangulation of the polygon is merged greedily into convex pieces (Hertel-Mehlhorn): a
diagonal is removed whenever the union of the two pieces it separates is still convex. The
result has at most four times the minimum number of pieces and is exact in the sense that the
pieces tile the polygon (their union is the polygon, interiors are disjoint), which the tests
check with shapely. Rectilinear polygons (every edge parallel to an axis) are cut into
axis-aligned rectangles instead, so that their obstacles are boxes and the orthogonal planner
applies.

**Triangulation.** Polygons of up to :data:`GEOS_VERTICES` vertices get shapely's (GEOS')
constrained Delaunay triangulation, which is fast there; its time grows with the square of the
vertex count (16 to 47 s at 10^5 vertices, in one native call deaf to Ctrl-C). Larger polygons
are cut into y-monotone pieces by a plane sweep and those are triangulated in linear time (de
Berg et al., *Computational Geometry*, ch. 3), in Python: O(n log n), interruptible, and a
budget is checked every :data:`CHECK_EVERY` steps. The sweep's triangles are verified before
they are used: each is counter-clockwise (or flat), and the triangle edges cancel in pairs
except the polygon's own edges, each once and in its direction, which makes the triangles tile
the polygon exactly (every point inside is covered once: the covering count is the winding
number of the boundary). When the check fails (degenerate input: repeated vertices, touching
rings), GEOS triangulates instead, in a worker thread that the budget and Ctrl-C can abandon
(:func:`assemblyplan.geometry.native.interruptible`).

**Merging.** The triangles become a half-edge structure; the pieces are merged in the order of
the original pairwise greedy loop (the lexicographically first pair of pieces, by their first
triangle, whose union is convex), through a heap, so that a merge costs O(log n) and only the
two corners it changes are looked at.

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
>>> arrow = make_polygon([[0, 0], [2, 1], [4, 0], [2, 3]])
>>> [p.tolist() for p in convex_pieces(arrow, method="sweep")]
[[[0.0, 0.0], [2.0, 1.0], [2.0, 3.0]], [[2.0, 1.0], [4.0, 0.0], [2.0, 3.0]]]
"""

from __future__ import annotations

import bisect
import heapq
import math

import numpy as np
from numpy.typing import NDArray

from assemblyplan.budget import Budget
from assemblyplan.geometry.native import interruptible
from assemblyplan.geometry.polygon import PolygonWithHoles
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = [
    "CHECK_EVERY",
    "GEOS_VERTICES",
    "METHODS",
    "convex_pieces",
    "is_convex",
    "is_rectilinear",
    "rectangles",
    "simplify_convex",
    "triangulate",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

GEOS_VERTICES = 4000
"""Polygons with at most this many vertices are triangulated by GEOS (about 0.02 to 0.05 s
there), larger ones by the plane sweep (``method="auto"``)."""
CHECK_EVERY = 4096
"""Steps (sweep events, merges, slabs) between two looks at the budget."""
PIECES_EVERY = 256
"""Convex pieces simplified between two looks at the budget."""
METHODS = ("auto", "geos", "sweep")
"""Triangulation methods of :func:`triangulate` and :func:`convex_pieces`."""


def _check(budget: Budget | None, step: int) -> None:
    if budget is not None and step % CHECK_EVERY == 0:
        budget.check()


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
    scale = float(np.abs(ring - ring.mean(axis=0)).max()) ** 2
    o, a = np.roll(ring, 1, axis=0), ring
    b = np.roll(ring, -1, axis=0)
    cross = (a[:, 0] - o[:, 0]) * (b[:, 1] - o[:, 1]) - (a[:, 1] - o[:, 1]) * (b[:, 0] - o[:, 0])
    return bool(np.all(cross >= -tol.roundoff * scale))


def simplify_convex(ring: FloatArray, *, tol: Tolerance = DEFAULT_TOLERANCE) -> FloatArray:
    """Drop collinear vertices of a convex ccw ring; start at the lexicographically least vertex.

    A vertex whose turn (a cross product) is at most ``tol.roundoff`` times the ring's size
    squared is collinear. Vertices are dropped one at a time, always the first collinear one in
    ring order (a heap keeps the candidates, so a ring of ``m`` vertices takes O(m log m)).
    """
    ring = np.asarray(ring, dtype=np.float64)
    return _simplify(ring[:, 0].tolist(), ring[:, 1].tolist(), tol)


def _simplify(xs: list[float], ys: list[float], tol: Tolerance) -> FloatArray:
    """:func:`simplify_convex` of the ring of vertices ``(xs[i], ys[i])``."""
    m = len(xs)
    mx, my = sum(xs) / m, sum(ys) / m
    dev = max(max(xs) - mx, mx - min(xs), max(ys) - my, my - min(ys))
    thr = tol.roundoff * dev * dev
    nxt = [*range(1, m), 0]
    prv = [m - 1, *range(m - 1)]
    alive = [True] * m

    def collinear(i: int) -> bool:
        o, b = prv[i], nxt[i]
        c = (xs[i] - xs[o]) * (ys[b] - ys[o]) - (ys[i] - ys[o]) * (xs[b] - xs[o])
        return abs(c) <= thr

    heap = [i for i in range(m) if collinear(i)]
    left = m
    while heap and left > 3:
        i = heapq.heappop(heap)
        if not alive[i] or not collinear(i):
            continue
        alive[i] = False
        left -= 1
        o, b = prv[i], nxt[i]
        nxt[o], prv[b] = b, o
        heapq.heappush(heap, o)
        heapq.heappush(heap, b)
    keep = [i for i in range(m) if alive[i]]
    start = min(range(len(keep)), key=lambda k: (xs[keep[k]], ys[keep[k]]))
    keep = keep[start:] + keep[:start]
    out = np.array([[xs[i], ys[i]] for i in keep], dtype=np.float64)
    out.setflags(write=False)
    return out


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


def rectangles(poly: PolygonWithHoles, *, budget: Budget | None = None) -> tuple[FloatArray, ...]:
    """Axis-aligned rectangles tiling a rectilinear polygon (vertical slabs, merged along x).

    The polygon is cut at every vertex x-coordinate into slabs; each slab is a union of
    y-intervals; rectangles of neighbouring slabs with the same y-interval are merged. Exact on
    the given coordinates. A sweep over the slabs keeps the horizontal edges that span the
    current one; ``budget`` is checked at every slab.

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
    xs = np.unique(np.concatenate([r[:, 0] for r in rings])).tolist()
    starts: list[tuple[float, float, float]] = []  # (x0, x1, y) of every horizontal edge
    for ring in rings:
        nxt = np.roll(ring, -1, axis=0)
        flat = ring[:, 1] == nxt[:, 1]
        flat &= ring[:, 0] != nxt[:, 0]
        lo = np.minimum(ring[flat, 0], nxt[flat, 0])
        hi = np.maximum(ring[flat, 0], nxt[flat, 0])
        starts.extend(zip(lo.tolist(), hi.tolist(), ring[flat, 1].tolist(), strict=True))
    starts.sort()
    open_rects: dict[tuple[float, float], float] = {}  # (y0, y1) -> x where it started
    done: list[tuple[float, float, float, float]] = []
    active: dict[int, tuple[float, float]] = {}  # edge -> (x1, y)
    k = 0
    for x0 in xs[:-1]:
        if budget is not None:  # a slab costs as much as the edges over it: look every time
            budget.check()
        while k < len(starts) and starts[k][0] <= x0:
            active[k] = (starts[k][1], starts[k][2])
            k += 1
        for e in [e for e, (end, _) in active.items() if end <= x0]:
            del active[e]
        ys = sorted(y for _, y in active.values())
        intervals = {(ys[t], ys[t + 1]) for t in range(0, len(ys) - 1, 2)}
        for iv in [iv for iv in open_rects if iv not in intervals]:
            done.append((open_rects.pop(iv), x0, *iv))
        for iv in intervals:
            open_rects.setdefault(iv, x0)
    for iv, start in open_rects.items():
        done.append((start, xs[-1], *iv))
    out = []
    for x0, x1, y0, y1 in sorted(done):
        r = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=np.float64)
        r.setflags(write=False)
        out.append(r)
    return tuple(out)


# ---------------------------------------------------------------------------------------------
# Triangulation


class _Degenerate(Exception):
    """The sweep met input it does not handle (repeated vertices, a vertex on an edge)."""


def _rings(poly: PolygonWithHoles) -> tuple[list[float], list[float], list[int], list[int]]:
    """Vertex coordinates and ring successors / predecessors of all rings, concatenated."""
    xs: list[float] = []
    ys: list[float] = []
    nxt: list[int] = []
    prv: list[int] = []
    for ring in (poly.exterior, *poly.holes):
        base, m = len(xs), len(ring)
        xs.extend(ring[:, 0].tolist())
        ys.extend(ring[:, 1].tolist())
        nxt.extend(base + (i + 1) % m for i in range(m))
        prv.extend(base + (i - 1) % m for i in range(m))
    return xs, ys, nxt, prv


_START, _END, _SPLIT, _MERGE, _REGULAR = range(5)


def _monotone_diagonals(
    xs: list[float], ys: list[float], nxt: list[int], prv: list[int], budget: Budget | None
) -> tuple[list[int], list[tuple[int, int]]]:
    """The plane sweep: rank of every vertex (top first) and the diagonals that cut the
    polygon into y-monotone pieces (de Berg et al., algorithm MakeMonotone)."""
    n = len(xs)
    order = sorted(range(n), key=lambda i: (-ys[i], xs[i]))
    rank = [0] * n
    for r, v in enumerate(order):
        rank[v] = r
    for r in range(1, n):
        a, b = order[r - 1], order[r]
        if xs[a] == xs[b] and ys[a] == ys[b]:
            raise _Degenerate("repeated vertex")
    kind = [_REGULAR] * n
    for v in range(n):
        p, q = prv[v], nxt[v]
        cross = (xs[v] - xs[p]) * (ys[q] - ys[v]) - (ys[v] - ys[p]) * (xs[q] - xs[v])
        if rank[p] > rank[v] and rank[q] > rank[v]:
            if cross == 0:
                raise _Degenerate("spike")
            kind[v] = _START if cross > 0 else _SPLIT
        elif rank[p] < rank[v] and rank[q] < rank[v]:
            if cross == 0:
                raise _Degenerate("spike")
            kind[v] = _END if cross > 0 else _MERGE
    # the edge e runs from vertex e to nxt[e]; x at the sweep line through (cx, cy)
    slope = [
        (xs[nxt[e]] - xs[e]) / (ys[nxt[e]] - ys[e]) if ys[nxt[e]] != ys[e] else 0.0
        for e in range(n)
    ]
    at = [0.0, 0.0]  # the current event (x, y)

    def xat(e: int) -> float:
        cx, cy = at
        y0, y1 = ys[e], ys[nxt[e]]
        if y0 == y1:  # horizontal: the sweep line (tilted by an infinitesimal) meets it at cx
            lo, hi = min(xs[e], xs[nxt[e]]), max(xs[e], xs[nxt[e]])
            return min(max(cx, lo), hi)
        if cy == y0:
            return xs[e]
        if cy == y1:
            return xs[nxt[e]]
        return xs[e] + (cy - y0) * slope[e]

    status: list[int] = []  # edges with the polygon to their right, left to right
    helper = [-1] * n
    is_merge = [k == _MERGE for k in kind]
    diagonals: list[tuple[int, int]] = []

    def remove(e: int, x: float) -> None:
        i = bisect.bisect_left(status, x, key=xat)
        for j in (i, i - 1, i + 1):
            if 0 <= j < len(status) and status[j] == e:
                del status[j]
                return
        raise _Degenerate("edge not found")

    def left_of(x: float) -> int:
        i = bisect.bisect_left(status, x, key=xat) - 1
        if i < 0:
            raise _Degenerate("no edge to the left")
        return status[i]

    def insert(e: int, x: float) -> None:
        status.insert(bisect.bisect_left(status, x, key=xat), e)

    for step, v in enumerate(order):
        _check(budget, step)
        x = xs[v]
        at[0], at[1] = x, ys[v]
        k = kind[v]
        if k == _START:
            insert(v, x)
            helper[v] = v
        elif k == _END:
            e = prv[v]
            if is_merge[helper[e]]:
                diagonals.append((v, helper[e]))
            remove(e, x)
        elif k == _SPLIT:
            e = left_of(x)
            diagonals.append((v, helper[e]))
            helper[e] = v
            insert(v, x)
            helper[v] = v
        elif k == _MERGE:
            e = prv[v]
            if is_merge[helper[e]]:
                diagonals.append((v, helper[e]))
            remove(e, x)
            e = left_of(x)
            if is_merge[helper[e]]:
                diagonals.append((v, helper[e]))
            helper[e] = v
        elif rank[prv[v]] < rank[v]:  # regular, the polygon to the right: a left chain
            e = prv[v]
            if is_merge[helper[e]]:
                diagonals.append((v, helper[e]))
            remove(e, x)
            insert(v, x)
            helper[v] = v
        else:
            e = left_of(x)
            if is_merge[helper[e]]:
                diagonals.append((v, helper[e]))
            helper[e] = v
    return rank, diagonals


def _faces(
    xs: list[float],
    ys: list[float],
    nxt: list[int],
    diagonals: list[tuple[int, int]],
    budget: Budget | None,
) -> list[list[int]]:
    """The faces (ccw vertex cycles) of the polygon cut along ``diagonals``."""
    around: dict[int, list[int]] = {}
    for a, b in diagonals:
        around.setdefault(a, []).append(b)
        around.setdefault(b, []).append(a)
    prv = [0] * len(xs)
    for v, w in enumerate(nxt):
        prv[w] = v
    turn: dict[tuple[int, int], int] = {}  # (u, v) -> w: after u -> v comes v -> w
    for v, others in around.items():
        nbrs = [*others, nxt[v], prv[v]]
        nbrs.sort(key=lambda w: math.atan2(ys[w] - ys[v], xs[w] - xs[v]))
        for i, w in enumerate(nbrs):
            turn[(w, v)] = nbrs[i - 1]  # the next neighbour clockwise
    starts = [(v, nxt[v]) for v in range(len(xs))]
    starts += diagonals + [(b, a) for a, b in diagonals]
    seen: set[tuple[int, int]] = set()
    faces = []
    for step, edge in enumerate(starts):
        _check(budget, step)
        if edge in seen:
            continue
        cycle = []
        u, v = edge
        while (u, v) not in seen:
            seen.add((u, v))
            cycle.append(u)
            w = turn[(u, v)] if v in around else nxt[v]
            u, v = v, w
        faces.append(cycle)
    return faces


def _triangulate_monotone(
    face: list[int], xs: list[float], ys: list[float], rank: list[int], out: list[tuple[int, ...]]
) -> None:
    """Triangles (ccw by construction) of a y-monotone ccw face, appended to ``out``."""
    m = len(face)
    if m == 3:
        out.append(tuple(face))
        return
    top = min(range(m), key=lambda i: rank[face[i]])
    left: set[int] = set()  # ccw from the top down to the bottom: the left chain
    i = (top + 1) % m
    bottom = max(range(m), key=lambda i: rank[face[i]])
    while i != bottom:
        left.add(face[i])
        i = (i + 1) % m
    u = sorted(face, key=rank.__getitem__)

    def cross(o: int, a: int, b: int) -> float:
        return (xs[a] - xs[o]) * (ys[b] - ys[o]) - (ys[a] - ys[o]) * (xs[b] - xs[o])

    def fan(v: int, stack: list[int]) -> None:
        """Triangles of ``v`` with consecutive stack vertices (on the other chain)."""
        on_left = stack[-1] in left
        while len(stack) > 1:
            a = stack.pop()
            b = stack[-1]
            out.append((b, a, v) if on_left else (a, b, v))

    stack = [u[0], u[1]]
    for j in range(2, m - 1):
        v = u[j]
        if (v in left) != (stack[-1] in left):
            fan(v, stack)
            stack = [u[j - 1], v]
        else:
            last = stack.pop()
            if v in left:
                while stack and cross(stack[-1], last, v) > 0:
                    out.append((stack[-1], last, v))
                    last = stack.pop()
            else:
                while stack and cross(v, last, stack[-1]) > 0:
                    out.append((v, last, stack[-1]))
                    last = stack.pop()
            stack.append(last)
            stack.append(v)
    fan(u[m - 1], stack)


def _sweep_triangles(
    xs: list[float], ys: list[float], nxt: list[int], prv: list[int], budget: Budget | None
) -> IntArray:
    """Triangles (vertex ids, ccw or flat) of the polygon by the plane sweep, verified."""
    rank, diagonals = _monotone_diagonals(xs, ys, nxt, prv, budget)
    tris: list[tuple[int, ...]] = []
    for step, face in enumerate(_faces(xs, ys, nxt, diagonals, budget)):
        _check(budget, step)
        _triangulate_monotone(face, xs, ys, rank, tris)
    T = np.array(tris, dtype=np.int64).reshape(-1, 3)
    if not _tiles(T, np.array(xs), np.array(ys), np.array(nxt, dtype=np.int64)):
        raise _Degenerate("the triangles do not tile the polygon")
    return T


def _tiles(T: IntArray, X: FloatArray, Y: FloatArray, nxt: IntArray) -> bool:
    """Whether ccw-or-flat triangles ``T`` tile the polygon whose ring successors are ``nxt``.

    Every triangle has signed area >= 0, no directed edge repeats, and the edges that do not
    cancel against their reverse are exactly the polygon's directed edges. Then every point off
    the edges is covered by as many triangles as the boundary winds around it: once inside,
    never outside.
    """
    n = len(X)
    x, y = X[T], Y[T]
    area2 = (x[:, 1] - x[:, 0]) * (y[:, 2] - y[:, 0]) - (y[:, 1] - y[:, 0]) * (x[:, 2] - x[:, 0])
    if np.any(area2 < 0):
        return False
    H = (T * n + np.roll(T, -1, axis=1)).ravel()
    if len(np.unique(H)) != len(H):
        return False
    rev = (H % n) * n + H // n
    boundary = np.sort(H[~np.isin(rev, H)])
    ring = np.sort(np.arange(n, dtype=np.int64) * n + nxt)
    return bool(np.array_equal(boundary, ring))


def _geos_triangles(
    poly: PolygonWithHoles, xs: list[float], ys: list[float], budget: Budget | None
) -> tuple[IntArray, list[float], list[float]]:
    """GEOS' constrained Delaunay triangles as vertex ids (ccw, flat ones dropped); a vertex
    GEOS adds (none was seen) gets a new id."""
    import shapely

    n = len(xs)
    shape = poly.to_shapely()
    tris = interruptible(shapely.constrained_delaunay_triangles, shape, budget=budget, size=n)
    coords = shapely.get_coordinates(tris).reshape(-1, 4, 2)[:, :3]
    x, y = coords[..., 0], coords[..., 1]
    area2 = (x[:, 1] - x[:, 0]) * (y[:, 2] - y[:, 0]) - (y[:, 1] - y[:, 0]) * (x[:, 2] - x[:, 0])
    coords = np.where((area2 < 0)[:, None, None], coords[:, ::-1], coords)[area2 != 0]
    ids: dict[tuple[float, float], int] = {}
    for i in range(n - 1, -1, -1):
        ids[(xs[i], ys[i])] = i  # repeated coordinates: the first vertex
    xs, ys = list(xs), list(ys)
    flat = coords.reshape(-1, 2).tolist()
    out = np.empty(len(flat), dtype=np.int64)
    for k, (px, py) in enumerate(flat):
        v = ids.get((px, py))
        if v is None:
            v = ids[(px, py)] = len(xs)
            xs.append(px)
            ys.append(py)
        out[k] = v
    return out.reshape(-1, 3), xs, ys


def _triangle_ids(
    poly: PolygonWithHoles, method: str, budget: Budget | None
) -> tuple[IntArray, list[float], list[float]]:
    """Triangles as vertex ids, and the vertex coordinates."""
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}; got {method!r}")
    xs, ys, nxt, prv = _rings(poly)
    if method == "sweep" or (method == "auto" and len(xs) > GEOS_VERTICES):
        try:
            T = _sweep_triangles(xs, ys, nxt, prv, budget)
        except (_Degenerate, IndexError, KeyError):  # input the sweep does not handle
            pass
        else:
            X, Y = np.array(xs), np.array(ys)
            x, y = X[T], Y[T]
            area2 = (x[:, 1] - x[:, 0]) * (y[:, 2] - y[:, 0])
            area2 -= (y[:, 1] - y[:, 0]) * (x[:, 2] - x[:, 0])
            return T[area2 > 0], xs, ys
    if budget is not None:
        budget.check()
    return _geos_triangles(poly, xs, ys, budget)


def triangulate(
    poly: PolygonWithHoles, *, method: str = "auto", budget: Budget | None = None
) -> FloatArray:
    """Triangles ``(k, 3, 2)`` (ccw, none flat) that tile ``poly``, using only its vertices.

    Parameters
    ----------
    poly : PolygonWithHoles
    method : {"auto", "geos", "sweep"}
        GEOS' constrained Delaunay triangulation, the plane sweep (falling back on GEOS for
        input it does not handle), or GEOS up to :data:`GEOS_VERTICES` vertices and the sweep
        above.
    budget : Budget or None
        Checked as the work goes (raises :class:`~assemblyplan.budget.Exhausted`).

    Examples
    --------
    >>> from assemblyplan.geometry.polygon import make_polygon
    >>> L = make_polygon([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]])
    >>> triangulate(L, method="sweep").shape
    (4, 3, 2)
    """
    T, xs, ys = _triangle_ids(poly, method, budget)
    P = np.column_stack([xs, ys]) if xs else np.zeros((0, 2))
    return P[T]


def _merge_triangles(
    T: IntArray, xs: list[float], ys: list[float], tol: Tolerance, budget: Budget | None
) -> list[list[int]]:
    """Hertel-Mehlhorn on a triangulation: convex pieces as ccw vertex-id cycles.

    Pieces are ranked by their first triangle; the lexicographically first pair of adjacent
    pieces whose union is convex (:func:`is_convex` on the union: its two changed corners, with
    the union's size) is merged, until no pair is; the pieces come out in rank order.
    """
    k = len(T)
    orig = T.ravel().tolist()
    H = len(orig)
    nxt = [h - h % 3 + (h % 3 + 1) % 3 for h in range(H)]
    prv = [h - h % 3 + (h % 3 + 2) % 3 for h in range(H)]
    _check(budget, 0)  # each stage of the set-up is a pass over all half-edges
    where = {(orig[h], orig[nxt[h]]): h for h in range(H)}
    twin = [where.get((orig[nxt[h]], orig[h]), -1) for h in range(H)]
    _check(budget, 0)
    alive = [True] * H
    parent = list(range(k))
    rep = [3 * t for t in range(k)]  # a live half-edge of each piece (valid at its root)
    count = [3] * k
    tris = T.tolist()
    sx = [xs[a] + xs[b] + xs[c] for a, b, c in tris]
    sy = [ys[a] + ys[b] + ys[c] for a, b, c in tris]
    _check(budget, 0)
    tx = [[xs[v] for v in tri] for tri in tris]
    lox, hix = [min(t) for t in tx], [max(t) for t in tx]
    _check(budget, 0)
    ty = [[ys[v] for v in tri] for tri in tris]
    loy, hiy = [min(t) for t in ty], [max(t) for t in ty]
    rtol = tol.roundoff
    _check(budget, 0)

    def find(t: int) -> int:
        root = t
        while parent[root] != root:
            root = parent[root]
        while parent[t] != root:
            parent[t], t = root, parent[t]
        return root

    def cross(o: int, a: int, b: int) -> float:
        return (xs[a] - xs[o]) * (ys[b] - ys[o]) - (ys[a] - ys[o]) * (xs[b] - xs[o])

    def key(h: int) -> tuple[int, int, int] | None:
        """The heap entry of the diagonal of ``h`` if its two pieces merge convex."""
        t = twin[h]
        if t < 0 or not alive[h]:
            return None
        fa, fb = find(h // 3), find(t // 3)
        if fa == fb:
            return None
        p, q = orig[h], orig[t]
        c1 = cross(orig[prv[h]], p, orig[nxt[nxt[t]]])
        c2 = cross(orig[prv[t]], q, orig[nxt[nxt[h]]])
        if c1 < 0 or c2 < 0:  # a turn the wrong way: collinear if within the union's size
            c = count[fa] + count[fb] - 2
            mx = (sx[fa] + sx[fb] - xs[p] - xs[q]) / c
            my = (sy[fa] + sy[fb] - ys[p] - ys[q]) / c
            dev = max(
                max(hix[fa], hix[fb]) - mx,
                mx - min(lox[fa], lox[fb]),
                max(hiy[fa], hiy[fb]) - my,
                my - min(loy[fa], loy[fb]),
            )
            thr = -rtol * dev * dev
            if c1 < thr or c2 < thr:
                return None
        lo, hi = (fa, fb) if fa < fb else (fb, fa)
        return lo, hi, min(h, t)

    heap = []
    for h in range(H):
        _check(budget, h + 1)
        if twin[h] > h and (e := key(h)) is not None:
            heap.append(e)
    heapq.heapify(heap)
    step = 0
    while heap:
        step += 1
        _check(budget, step)
        entry = heapq.heappop(heap)
        h = entry[2]
        if key(h) != entry:
            continue  # stale: merged since, or the pieces changed
        t = twin[h]
        fa, fb = find(h // 3), find(t // 3)
        ph, nh, pt, nt = prv[h], nxt[h], prv[t], nxt[t]
        nxt[ph], prv[nt] = nt, ph
        nxt[pt], prv[nh] = nh, pt
        alive[h] = alive[t] = False
        r, s = (fa, fb) if fa < fb else (fb, fa)
        parent[s] = r
        count[r] += count[s] - 2
        sx[r] += sx[s] - xs[orig[h]] - xs[orig[t]]
        sy[r] += sy[s] - ys[orig[h]] - ys[orig[t]]
        lox[r], hix[r] = min(lox[r], lox[s]), max(hix[r], hix[s])
        loy[r], hiy[r] = min(loy[r], loy[s]), max(hiy[r], hiy[s])
        rep[r] = ph
        # the absorbed piece's diagonals now belong to piece r: new keys
        g, end = (nt, pt) if s == fb else (nh, ph)
        touched = [ph, nt, pt, nh]  # the half-edges at the two changed corners
        while True:
            touched.append(g)
            if g == end:
                break
            g = nxt[g]
        for g in touched:
            if twin[g] >= 0:
                e = key(min(g, twin[g]))
                if e is not None:
                    heapq.heappush(heap, e)
    pieces = []
    for t in range(k):
        if parent[t] != t:
            continue
        cycle = []
        h = rep[t]
        while True:
            cycle.append(orig[h])
            h = nxt[h]
            if h == rep[t]:
                break
        pieces.append(cycle)
    return pieces


def convex_pieces(
    poly: PolygonWithHoles,
    *,
    tol: Tolerance = DEFAULT_TOLERANCE,
    budget: Budget | None = None,
    method: str = "auto",
) -> tuple[FloatArray, ...]:
    """Convex pieces (ccw ``(m, 2)`` read-only arrays) that tile ``poly``.

    Parameters
    ----------
    poly : PolygonWithHoles
    tol : Tolerance
        ``tol.roundoff`` decides collinear vertices (:func:`is_convex`, :func:`simplify_convex`).
    budget : Budget or None
        Checked every :data:`CHECK_EVERY` steps of the triangulation, the merge and the
        simplification (raises :class:`~assemblyplan.budget.Exhausted`); long GEOS calls are
        abandoned when it runs out.
    method : {"auto", "geos", "sweep"}
        How the polygon is triangulated (:func:`triangulate`).

    Returns
    -------
    tuple of (m, 2) float arrays
        A single piece when ``poly`` is convex and has no holes.
    """
    if budget is not None:
        budget.check()
    if not poly.holes and is_convex(poly.exterior, tol=tol):
        return (simplify_convex(poly.exterior, tol=tol),)
    if is_rectilinear(poly):  # rectangles: fewer pieces, and axis-aligned obstacles
        return rectangles(poly, budget=budget)
    T, xs, ys = _triangle_ids(poly, method, budget)
    cycles = _merge_triangles(T, xs, ys, tol, budget)
    out = []
    for step, cycle in enumerate(cycles):
        if step % PIECES_EVERY == 0:  # a piece costs more than a step of the sweep
            _check(budget, 0)
        out.append(_simplify([xs[v] for v in cycle], [ys[v] for v in cycle], tol))
    return tuple(out)
