"""Drawing faces of a mesh part from its own triangle surface, simplified for large meshes.

A mesh part (:attr:`assemblyplan.problem.Part.surface`) is drawn from its closed, outward
triangle surface rather than from its convex pieces:

* :func:`merge_coplanar`: triangles that share an edge and lie in one oriented plane (unit
  normals within ``tol.render``, plane offsets within ``tol.render`` times the surface's size)
  are one face, whose rings are the group's boundary edges (which run ccw around the face seen
  from outside, and cw around its holes, because the triangles do); vertices on a straight run
  of a ring are dropped. So a box whose sides are split into many triangles is six
  quadrilaterals, and a finely curved surface stays triangles.
* :func:`cluster_vertices`: vertex clustering on a grid (Rossignac and Borrel, "Multi-resolution
  3D approximations for rendering complex scenes", 1993), each cell's vertex placed where it
  best fits the planes of the triangles around it (the quadric of Lindstrom, "Out-of-core
  simplification of large polygonal models", SIGGRAPH 2000, §3), so flat sides, sharp edges
  and corners stay where they are; triangles with two corners in one cell are dropped.
* :func:`mesh_faces`: the merged faces, and when they stand for more than ``max_triangles``
  triangles (:func:`drawn_triangles`) the merged faces of the finest clustering that does not
  (:func:`simplified`).

The simplification is for pictures only: the part, its pieces and its surface are never changed,
and planning and verification never see it. What it loses: details smaller than a grid cell
(small bumps and grooves, fillets, text), holes and gaps narrower than a cell may close, walls
thinner than a cell collapse into double-sided sheets, and the simplified surface need not be
closed or free of self-intersections. What it keeps: the silhouette at the scale of the grid,
flat sides and sharp edges larger than a cell (the quadrics put the cells' vertices on them),
and the bounds (a cell holding a vertex on a side of the bounding box keeps that coordinate,
unless every triangle at it collapses or the cell spans the whole box in that direction).
:func:`simplified` picks the finest grid within a budget, :data:`MIN_RESOLUTION` cells along
the longest side at the least. Pure numpy and scipy; no matplotlib.

Examples
--------
>>> import numpy as np
>>> from assemblyplan.viz.mesh_faces import merge_coplanar, mesh_faces
>>> cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float)
>>> tris = [[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
...         [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]]
>>> faces, normals = merge_coplanar(cube, tris)
>>> len(faces), sorted({len(f[0]) for f in faces})  # six squares, no diagonals
(6, [4])
>>> normals[0].tolist()  # outward: the side x = 0
[-1.0, 0.0, 0.0]
>>> merge_coplanar(np.zeros((0, 3)), np.zeros((0, 3), dtype=int))  # nothing to draw
((), array([], shape=(0, 3), dtype=float64))
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.problem import Surface
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = [
    "MIN_RESOLUTION",
    "MeshFaces",
    "cluster_vertices",
    "drawn_triangles",
    "merge_coplanar",
    "mesh_faces",
    "simplified",
    "water_level",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
Face = tuple[FloatArray, ...]

MIN_RESOLUTION = 4
"""Fewest grid cells along a simplified mesh's longest side: below it a part would no longer be
recognisable, so a budget too small for it is exceeded."""

MAX_RESOLUTION = 1 << 16
"""Most grid cells along a simplified mesh's longest side (the search stops there)."""

FLAT = 0.01
"""A cell's quadric ignores directions whose curvature (singular value) is below this fraction of
its largest: the vertex then moves only across the flat side (or along the edge) it lies on."""


@dataclass(frozen=True, eq=False)
class MeshFaces:
    """The drawing faces of one triangle surface.

    Attributes
    ----------
    faces : tuple of tuple of (k, 3) float arrays
        Per face its exterior ring (ccw seen from outside), then its holes (cw).
    normals : (f, 3) float array
        Unit outward normal of each face.
    triangles : int
        The triangles the faces stand for (:func:`drawn_triangles`).
    resolution : int or None
        Grid cells along the longest side of the clustering drawn; ``None`` when the surface is
        drawn as it is.
    """

    faces: tuple[Face, ...]
    normals: FloatArray
    triangles: int
    resolution: int | None = None


def drawn_triangles(faces: tuple[Face, ...]) -> int:
    """The triangles that ``faces`` stand for: a face of ``n`` corners and ``h`` holes is
    ``n + 2h - 2`` (as many as a triangulation of it has).

    Examples
    --------
    >>> square = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=float)
    >>> drawn_triangles(((square,), (square * 3, square + 1)))  # a square, one with a hole
    10
    >>> drawn_triangles(())
    0
    """
    return sum(sum(len(r) for r in f) + 2 * len(f) - 4 for f in faces)


def _arrays(vertices: Any, faces: Any) -> tuple[FloatArray, IntArray]:
    v = np.asarray(vertices, dtype=np.float64).reshape(-1, 3)
    f = np.asarray(faces, dtype=np.intp).reshape(-1, 3)
    return v, f


def _size(vertices: FloatArray, faces: IntArray) -> tuple[FloatArray, FloatArray]:
    """Lower and upper corner of the vertices the triangles use."""
    used = vertices[np.unique(faces)]
    return used.min(axis=0), used.max(axis=0)


def _neighbours(faces: IntArray, count: int) -> tuple[IntArray, IntArray]:
    """Pairs ``(t, s)``, ``t < s``, of triangles that run along one edge in opposite directions
    (every such pair where more than two triangles meet at an edge)."""
    src = faces.ravel().astype(np.int64)
    dst = np.roll(faces, -1, axis=1).ravel().astype(np.int64)
    owner = np.repeat(np.arange(len(faces)), 3)
    key = src * count + dst
    order = np.argsort(key, kind="stable")
    ordered = key[order]
    reverse = dst * count + src
    first = np.searchsorted(ordered, reverse, side="left")
    matches = np.searchsorted(ordered, reverse, side="right") - first
    which = np.repeat(np.arange(len(key)), matches)
    step = np.arange(len(which)) - np.repeat(np.cumsum(matches) - matches, matches)
    t, s = owner[which], owner[order[first[which] + step]]
    keep = t < s
    return t[keep], s[keep]


def _boundary(
    faces: IntArray, label: IntArray, multi: NDArray[np.bool_]
) -> tuple[IntArray, IntArray, IntArray]:
    """Boundary edges ``(group, from, to)`` of the groups of several triangles, sorted by group.

    An edge is on a group's boundary as often as the group runs along it in one direction more
    than in the other.
    """
    f = faces[multi]
    group = np.repeat(label[multi], 3).astype(np.int64)
    src = f.ravel().astype(np.int64)
    dst = np.roll(f, -1, axis=1).ravel().astype(np.int64)
    low, high = np.minimum(src, dst), np.maximum(src, dst)
    sign = np.where(src < dst, 1, -1)
    order = np.lexsort((high, low, group))
    g, lo, hi, sg = group[order], low[order], high[order], sign[order]
    new = np.ones(len(g), dtype=bool)
    new[1:] = (g[1:] != g[:-1]) | (lo[1:] != lo[:-1]) | (hi[1:] != hi[:-1])
    starts = np.flatnonzero(new)
    net = np.add.reduceat(sg, starts) if len(starts) else np.zeros(0, dtype=np.int64)
    copies = np.abs(net)
    pick = np.repeat(starts, copies)
    forward = np.repeat(net > 0, copies)
    a = np.where(forward, lo[pick], hi[pick])
    b = np.where(forward, hi[pick], lo[pick])
    return g[pick].astype(np.intp), a.astype(np.intp), b.astype(np.intp)


def _walk(src: list[int], dst: list[int]) -> list[list[int]]:
    """The closed rings (lists of edge numbers) that the directed edges ``src[i] -> dst[i]``
    make, where a vertex may start several edges (the boundary touches itself there)."""
    out: dict[int, list[int]] = {}
    for i, a in enumerate(src):
        out.setdefault(a, []).append(i)
    rings = []
    while out:
        start = next(iter(out))
        ring, here = [], start
        while here in out:
            edges = out[here]
            edge = edges.pop()
            if not edges:
                del out[here]
            ring.append(edge)
            here = dst[edge]
            if here == start:
                break
        rings.append(ring)
    return rings


def _cycles(following: IntArray) -> tuple[IntArray, IntArray]:
    """Cycle number and position in it of every element of the permutation ``following``."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    n = len(following)
    graph = coo_matrix((np.ones(n), (np.arange(n), following)), shape=(n, n))
    _, cycle = connected_components(graph, directed=False)
    where = np.full(n, -1, dtype=np.intp)
    here = np.unique(cycle, return_index=True)[1]  # the first element of every cycle
    step = 0
    while len(here):
        where[here] = step
        here = following[here]
        here = here[where[here] < 0]
        step += 1
    return cycle.astype(np.intp), where


def _group_rings(
    vertices: FloatArray,
    group: IntArray,
    src: IntArray,
    dst: IntArray,
    normals: FloatArray,
    length: float,
) -> dict[int, Face]:
    """Every group's rings from its boundary edges, the ring of largest area first, straight
    corners dropped (within ``length`` of the line through their neighbours)."""
    if len(group) == 0:
        return {}
    count = np.int64(len(vertices))
    start_key = group.astype(np.int64) * count + src
    order = np.argsort(start_key, kind="stable")
    ordered = start_key[order]
    twice = np.zeros(len(ordered), dtype=bool)
    twice[1:] = ordered[1:] == ordered[:-1]
    pinched = np.zeros(int(group.max()) + 1, dtype=bool)
    pinched[group[order[twice]]] = True  # a vertex starts two of the group's edges
    at = np.minimum(np.searchsorted(ordered, group.astype(np.int64) * count + dst), len(order) - 1)
    pinched[group[ordered[at] != group.astype(np.int64) * count + dst]] = True  # not closed
    easy = ~pinched[group]
    edges = np.flatnonzero(easy)
    renumber = np.full(len(group), -1, dtype=np.intp)
    renumber[edges] = np.arange(len(edges))
    ring_of = np.full(len(group), -1, dtype=np.intp)
    step = np.zeros(len(group), dtype=np.intp)
    if len(edges):
        ring_of[edges], step[edges] = _cycles(renumber[order[at[edges]]])
    rings = int(ring_of.max()) + 1
    for g in np.flatnonzero(pinched):  # rare: walk those by hand
        mine = np.flatnonzero(group == g)
        for ring in _walk(src[mine].tolist(), dst[mine].tolist()):
            ring_of[mine[ring]] = rings
            step[mine[ring]] = np.arange(len(ring))
            rings += 1
    # every ring in order, its corners, and without its straight corners
    seq = np.lexsort((step, ring_of))
    ring_of = ring_of[seq]
    points = vertices[src[seq]]
    first = np.flatnonzero(np.r_[True, ring_of[1:] != ring_of[:-1]])
    size = np.diff(np.r_[first, len(seq)])
    start = np.repeat(first, size)
    offset = np.arange(len(seq)) - start
    ring_size = np.repeat(size, size)
    before = points[start + (offset - 1) % ring_size]
    after = points[start + (offset + 1) % ring_size]
    chord = after - before
    span = np.linalg.norm(chord, axis=1)
    off = np.linalg.norm(np.cross(points - before, chord), axis=1)
    ahead = np.einsum("ij,ij->i", points - before, after - points) > 0
    keep = ~(ahead & (off < length * np.where(span > 0, span, np.inf)))
    points, ring_of, seq = points[keep], ring_of[keep], seq[keep]
    first = np.flatnonzero(np.r_[True, ring_of[1:] != ring_of[:-1]])
    size = np.diff(np.r_[first, len(points)])
    start = np.repeat(first, size)
    after = points[start + (np.arange(len(points)) - start + 1) % np.repeat(size, size)]
    owner = group[seq][first]
    area = np.einsum(
        "ij,ij->i", np.add.reduceat(np.cross(points, after), first, axis=0), normals[owner]
    )
    out: dict[int, list[FloatArray]] = {}
    pieces = np.split(points, first[1:])
    for r in np.lexsort((-area, owner)):
        if size[r] >= 3:
            out.setdefault(int(owner[r]), []).append(pieces[r])
    return {g: tuple(r) for g, r in out.items()}


def merge_coplanar(
    vertices: Any, faces: Any, tol: Tolerance = DEFAULT_TOLERANCE
) -> tuple[tuple[Face, ...], FloatArray]:
    """Faces and unit outward normals of a triangle surface, coplanar neighbours merged.

    Parameters
    ----------
    vertices : (n, 3) array_like of float
    faces : (m, 3) array_like of int
        Vertex indices of each triangle, ccw seen from outside.
    tol : Tolerance
        ``tol.render``: two triangles sharing an edge are one face when their unit normals
        differ by less than it and their planes' offsets by less than it times the size of the
        surface (its bounding-box diagonal); corners closer than that to the line through their
        neighbours are dropped from the rings.

    Returns
    -------
    faces : tuple of tuple of (k, 3) float arrays
        Per face its exterior ring (ccw seen from outside, the ring of largest area), then its
        other rings (holes, cw); in the order of each face's first triangle.
    normals : (f, 3) float array

    Examples
    --------
    A square split into four triangles about its centre, closed by a pyramid below it: the
    square is one face, the pyramid's sides four.

    >>> v = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 0.5, 0], [0.5, 0.5, -1]]
    >>> t = [[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4],
    ...      [1, 0, 5], [2, 1, 5], [3, 2, 5], [0, 3, 5]]
    >>> faces, normals = merge_coplanar(v, t)
    >>> [len(f[0]) for f in faces], normals[0].tolist()
    ([4, 3, 3, 3, 3], [0.0, 0.0, 1.0])
    >>> faces[0][0].tolist()  # ccw seen from above, no centre vertex
    [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]]
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    v, f = _arrays(vertices, faces)
    if len(f) == 0:
        return (), np.zeros((0, 3))
    lo, hi = _size(v, f)
    length = tol.render * (float(np.linalg.norm(hi - lo)) or 1.0)
    corners = v[f]
    cross = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    twice_area = np.linalg.norm(cross, axis=1)
    keep = twice_area > length * length
    f, corners, cross, twice_area = f[keep], corners[keep], cross[keep], twice_area[keep]
    if len(f) == 0:
        return (), np.zeros((0, 3))
    unit = cross / twice_area[:, None]
    offset = np.einsum("ij,ij->i", unit, corners[:, 0])
    t, s = _neighbours(f, len(v))
    same = (np.linalg.norm(unit[t] - unit[s], axis=1) < tol.render) & (
        np.abs(offset[t] - offset[s]) < length
    )
    graph = coo_matrix((np.ones(int(same.sum())), (t[same], s[same])), shape=(len(f), len(f)))
    count, label = connected_components(graph, directed=False)
    sums = np.column_stack([np.bincount(label, cross[:, k], count) for k in range(3)])
    normals = sums / np.linalg.norm(sums, axis=1)[:, None]
    sizes = np.bincount(label, minlength=count)
    multi = sizes[label] > 1
    rings = _group_rings(v, *_boundary(f, label, multi), normals, length)
    alone = np.full(count, -1, dtype=np.intp)  # the triangle of each group of one
    alone[label[~multi]] = np.flatnonzero(~multi)
    out: list[Face] = []
    kept: list[int] = []
    for k in range(count):
        if alone[k] >= 0:
            out.append((corners[alone[k]],))
        elif k in rings:
            out.append(rings[k])
        else:
            continue
        kept.append(k)
    return tuple(out), normals[kept].reshape(-1, 3)


def _cells(vertices: FloatArray, lo: FloatArray, cell: float, resolution: int) -> IntArray:
    """The grid cell of every vertex, one integer each."""
    index = np.clip(np.floor((vertices - lo) / cell), 0, resolution - 1).astype(np.int64)
    return np.asarray(index[:, 0] + resolution * (index[:, 1] + resolution * index[:, 2]))


def _clustered(
    faces: IntArray, cells: IntArray, used: IntArray
) -> tuple[IntArray, IntArray, IntArray]:
    """Per used vertex its cluster (cell) number, and the triangles between three clusters,
    each once."""
    _, inverse = np.unique(cells[used], return_inverse=True)
    cluster = np.full(int(used.max()) + 1, -1, dtype=np.intp)
    cluster[used] = inverse.ravel()
    tri = cluster[faces]
    tri = tri[(tri[:, 0] != tri[:, 1]) & (tri[:, 1] != tri[:, 2]) & (tri[:, 2] != tri[:, 0])]
    first = np.argmin(tri, axis=1)[:, None]
    tri = np.take_along_axis(tri, (first + np.arange(3)) % 3, axis=1)  # same cycle, least first
    n = np.int64(int(inverse.max(initial=0)) + 1)
    key = (tri[:, 0] * n + tri[:, 1]) * n + tri[:, 2]
    _, once = np.unique(key, return_index=True)
    return cluster, inverse.ravel(), tri[np.sort(once)]


def cluster_vertices(
    vertices: Any, faces: Any, resolution: int, tol: Tolerance = DEFAULT_TOLERANCE
) -> tuple[FloatArray, IntArray]:
    """A triangle surface simplified by clustering its vertices on a grid (module docstring).

    Parameters
    ----------
    vertices : (n, 3) array_like of float
    faces : (m, 3) array_like of int
        Vertex indices of each triangle, ccw seen from outside.
    resolution : int
        Cubic cells along the surface's longest side (at least 1).
    tol : Tolerance
        ``tol.render``: triangles of less area than its square times the size's are ignored in
        the cells' quadrics.

    Returns
    -------
    vertices : (c, 3) float array
        One vertex per cell that holds a vertex of the surface, inside the bounding box of the
        vertices it stands for (a coordinate on the surface's bounding box is kept).
    faces : (k, 3) int array
        The triangles whose corners are in three different cells, each once, in their order and
        orientation.

    Examples
    --------
    A sphere of 2,000 triangles on a grid of 4 x 4 x 4 cells: far fewer triangles, the same
    bounds.

    >>> from scipy.spatial import ConvexHull
    >>> p = np.random.default_rng(0).normal(size=(1000, 3))
    >>> p = np.vstack([p / np.linalg.norm(p, axis=1)[:, None], np.eye(3), -np.eye(3)])
    >>> hull = ConvexHull(p)  # (its triangles' winding does not matter here)
    >>> v, f = cluster_vertices(p, hull.simplices, 4)
    >>> len(hull.simplices), len(f), v.min(axis=0).tolist(), v.max(axis=0).tolist()
    (2008, 108, [-1.0, -1.0, -1.0], [1.0, 1.0, 1.0])
    >>> cluster_vertices(p, hull.simplices, 0)
    Traceback (most recent call last):
    ...
    ValueError: resolution must be at least 1; got 0
    """
    v, f = _arrays(vertices, faces)
    if resolution < 1:
        raise ValueError(f"resolution must be at least 1; got {resolution}")
    if len(f) == 0:
        return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.intp)
    lo, hi = _size(v, f)
    size = float(np.max(hi - lo)) or 1.0
    used = np.unique(f)
    cluster, member, tri = _clustered(f, _cells(v, lo, size / resolution, resolution), used)
    count = int(member.max()) + 1
    # the quadric of every cell: sum over the triangles at its vertices of area * n n^T
    corners = v[f]
    cross = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    twice_area = np.linalg.norm(cross, axis=1)
    good = twice_area > (tol.render * size) ** 2
    unit = cross[good] / twice_area[good, None]
    weight = twice_area[good] / 2
    offset = np.einsum("ij,ij->i", unit, corners[good, 0])
    at = cluster[f[good]].T.ravel()  # the cells of each triangle's three corners
    quad = np.einsum("i,ij,ik->ijk", weight, unit, unit).reshape(-1, 9)
    lin = (weight * offset)[:, None] * unit
    q = np.column_stack([np.bincount(at, np.tile(quad[:, k], 3), count) for k in range(9)])
    b = np.column_stack([np.bincount(at, np.tile(lin[:, k], 3), count) for k in range(3)])
    q = q.reshape(-1, 3, 3)
    # each cell's vertices: their mean, bounding box, and the box sides they lie on
    order = np.argsort(member, kind="stable")
    pts = v[used][order]
    starts = np.flatnonzero(np.r_[True, np.diff(member[order]) != 0])
    mean = np.add.reduceat(pts, starts, axis=0) / np.diff(np.r_[starts, len(pts)])[:, None]
    low = np.minimum.reduceat(pts, starts, axis=0)
    high = np.maximum.reduceat(pts, starts, axis=0)
    residual = b - np.einsum("ijk,ik->ij", q, mean)
    place = mean + np.einsum("ijk,ik->ij", np.linalg.pinv(q, rcond=FLAT), residual)
    place = np.clip(place, low, high)
    on_low, on_high = low == lo, high == hi
    place = np.where(on_low & ~on_high, lo, np.where(on_high & ~on_low, hi, place))
    return place, tri


def _triangle_count(
    faces: IntArray, used: IntArray, vertices: FloatArray, lo: FloatArray, size: float, res: int
) -> int:
    return len(_clustered(faces, _cells(vertices, lo, size / res, res), used)[2])


def _resolution(vertices: FloatArray, faces: IntArray, budget: int) -> int:
    """The finest grid (cells along the longest side, from :data:`MIN_RESOLUTION`) whose
    clustering has at most ``budget`` triangles; :data:`MIN_RESOLUTION` when none has."""
    lo, hi = _size(vertices, faces)
    size = float(np.max(hi - lo)) or 1.0
    used = np.unique(faces)

    def fits(res: int) -> bool:
        return _triangle_count(faces, used, vertices, lo, size, res) <= budget

    good = MIN_RESOLUTION
    if not fits(good):
        return good
    bad = good * 2
    while bad < MAX_RESOLUTION and fits(bad):
        good, bad = bad, bad * 2
    if bad >= MAX_RESOLUTION and fits(MAX_RESOLUTION):
        return MAX_RESOLUTION
    while bad - good > 1:
        mid = (good + bad) // 2
        good, bad = (mid, bad) if fits(mid) else (good, mid)
    return good


def mesh_faces(
    surface: Surface, tol: Tolerance = DEFAULT_TOLERANCE, max_triangles: int | None = None
) -> MeshFaces:
    """The drawing faces of ``surface``: coplanar triangles merged, simplified when they stand
    for more than ``max_triangles`` triangles (module docstring).

    Parameters
    ----------
    surface : Surface
        A closed triangle surface, ccw seen from outside.
    tol : Tolerance
        ``tol.render`` (see :func:`merge_coplanar`).
    max_triangles : int or None
        Most triangles the faces may stand for (:func:`drawn_triangles`); ``None`` for no limit.
        The surface is then clustered on the finest grid that brings it within the limit (at
        least :data:`MIN_RESOLUTION` cells along its longest side, even when that exceeds it).

    Returns
    -------
    MeshFaces

    Examples
    --------
    A sphere of 2,000 triangles drawn with at most 300: its bounds stay.

    >>> from assemblyplan.problem import Surface
    >>> from scipy.spatial import ConvexHull
    >>> rng = np.random.default_rng(0)
    >>> p = rng.normal(size=(1002, 3))
    >>> p /= np.linalg.norm(p, axis=1)[:, None]
    >>> p = np.vstack([p, np.eye(3), -np.eye(3)])  # the poles, so that the bounds are +-1
    >>> hull = ConvexHull(p)
    >>> ccw = [s if np.dot(e[:3], np.cross(*(p[s[1:]] - p[s[0]]))) > 0 else s[::-1]
    ...        for s, e in zip(hull.simplices, hull.equations)]
    >>> ball = Surface.of(p, ccw)
    >>> full, small = mesh_faces(ball), mesh_faces(ball, max_triangles=300)
    >>> full.triangles, full.resolution, small.triangles <= 300, small.resolution
    (2012, None, True, 6)
    >>> np.vstack([np.vstack(f) for f in small.faces]).min(axis=0).round(6).tolist()
    [-1.0, -1.0, -1.0]
    """
    faces, normals = merge_coplanar(surface.vertices, surface.faces, tol)
    count = drawn_triangles(faces)
    if max_triangles is None or count <= max_triangles:
        return MeshFaces(faces, normals, count)
    return simplified(surface, max_triangles, tol)


def simplified(
    surface: Surface, max_triangles: int, tol: Tolerance = DEFAULT_TOLERANCE
) -> MeshFaces:
    """The merged faces of ``surface`` clustered on the finest grid whose triangles are at most
    ``max_triangles`` (at least :data:`MIN_RESOLUTION` cells along its longest side).

    Examples
    --------
    >>> from assemblyplan.problem import Surface
    >>> cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float)
    >>> tris = [[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
    ...         [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]]
    >>> small = simplified(Surface.of(cube, tris), 1)  # a box is no less than its six sides
    >>> len(small.faces), small.triangles, small.resolution
    (6, 12, 4)
    """
    res = _resolution(surface.vertices, surface.faces, max_triangles)
    v, f = cluster_vertices(surface.vertices, surface.faces, res, tol)
    faces, normals = merge_coplanar(v, f, tol)
    return MeshFaces(faces, normals, drawn_triangles(faces), res)


def water_level(costs: list[int], room: int) -> int:
    """The largest ``cap`` with ``sum(min(c, cap) for c in costs) <= room`` (at least 0), or
    ``max(costs)`` when everything fits: the share of a budget each large item gets when the
    small ones keep all they need.

    Examples
    --------
    >>> water_level([100, 5_000, 30_000], 10_000)
    4950
    >>> water_level([100, 200], 10_000), water_level([100, 200], -5), water_level([], 7)
    (200, 0, 0)
    """
    left = room
    ordered = sorted(costs)
    for i, c in enumerate(ordered):
        rest = len(ordered) - i
        if c * rest > left:
            return max(0, math.floor(left / rest))
        left -= c
    return ordered[-1] if ordered else 0
