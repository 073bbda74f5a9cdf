"""Convex polytopes in the plane and in space: hull, facets, volume, intersection.

A convex piece of a part (paper §4.1, "the formulation extends directly to
polyhedra") and a pairwise obstacle (paper §4.3.1: "the configuration space obstacle of two
translating polyhedral parts in space is also a polyhedron") are both a :class:`ConvexPolytope`:
its vertices, its facets as half-spaces ``normals @ x <= offsets`` with unit normals, the vertex
indices of every facet and its volume (area in 2D).

:func:`make_polytope` builds one from a point set with qhull (``scipy.spatial.ConvexHull``; in
2D the exact monotone chain of :func:`~assemblyplan.geometry.minkowski.convex_hull_2d`). Qhull
reports a triangulated boundary, so facets whose unit normals and offsets agree within
``tol.length`` (:class:`~assemblyplan.tolerance.Tolerance`) relative to the polytope's size are
merged into one: a cube has 6 facets, not 12.
Only corners are kept as vertices (points inside a facet or on an edge are dropped). Degenerate
point sets (NaN or inf, fewer than ``D + 1`` distinct points, all points on one plane or line,
zero volume) are refused with a :class:`ValueError` naming the fault; the caller adds the file
and part. :func:`box_polytope` builds an axis-aligned box exactly.

:func:`intersection_volume` measures the overlap of two convex polytopes without an LP solver,
by clipping one with the other's half-spaces (Sutherland-Hodgman on the boundary polygon in 2D,
on every face polygon plus the cut cap in 3D). Vertices within ``tol.roundoff`` (relative to the
size of the data) of a clipping plane count as on it, so touching polytopes give exactly ``0.0``.

Examples
--------
>>> import numpy as np
>>> from assemblyplan.geometry.polytope import box_polytope, intersection_volume, make_polytope
>>> corners = [[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)]
>>> cube = make_polytope(corners + [[0.5, 0.5, 1.0]])  # a point inside the top face
>>> len(cube.vertices), len(cube.normals), cube.volume
(8, 6, 1.0)
>>> intersection_volume(cube, box_polytope([0.5, 0.5, 0.5], [2, 2, 2]))
0.125
>>> intersection_volume(cube, box_polytope([1, 0, 0], [2, 1, 1]))  # face contact
0.0
>>> make_polytope([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]])
Traceback (most recent call last):
...
ValueError: piece: its points lie on one plane (zero volume)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from itertools import product
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.geometry.minkowski import convex_hull_2d
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = [
    "ConvexPolytope",
    "box_polytope",
    "intersection_volume",
    "make_polytope",
    "polygon_halfspaces",
    "polytope_halfspaces",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

_AXES = "xyz"


def _ro(a: Any, dtype: Any = np.float64) -> Any:
    out = np.array(a, dtype=dtype)
    out.setflags(write=False)
    return out


@dataclass(frozen=True, eq=False)
class ConvexPolytope:
    """A bounded, full-dimensional convex polygon (D = 2) or polyhedron (D = 3).

    Attributes
    ----------
    vertices : (m, D) float array
        Corners only, read-only. In 2D counter-clockwise starting at the lexicographically least
        vertex; in 3D sorted lexicographically.
    normals : (f, D) float array
        Unit outward facet normals, read-only; one row per facet (coplanar facets merged).
    offsets : (f,) float array
        ``x`` is in the polytope iff ``normals @ x <= offsets``.
    faces : tuple of int arrays
        For facet ``k``, the indices of the vertices on it: in 2D the edge's two ends in ccw
        order, in 3D the face polygon counter-clockwise seen from outside.
    volume : float
        Area in 2D, volume in 3D (positive).
    """

    vertices: FloatArray
    normals: FloatArray
    offsets: FloatArray
    faces: tuple[IntArray, ...]
    volume: float

    @property
    def dimension(self) -> int:
        """2 or 3."""
        return int(self.vertices.shape[1])

    @property
    def bounds(self) -> FloatArray:
        """``(2, D)`` array: lower and upper corner of the bounding box."""
        return np.array([self.vertices.min(axis=0), self.vertices.max(axis=0)])

    @property
    def size(self) -> float:
        """Length of the bounding box's diagonal (the unit of the length tolerances)."""
        lo, hi = self.bounds
        return math.hypot(*(hi - lo).tolist())

    def contains(self, x: Any, tol: float = 0.0) -> bool:
        """Whether ``normals @ x <= offsets + tol`` (the closed polytope, grown by ``tol``).

        Examples
        --------
        >>> sq = box_polytope([0, 0], [1, 1])
        >>> sq.contains([1, 0.5]), sq.contains([1.1, 0.5]), sq.contains([1.1, 0.5], tol=0.2)
        (True, False, True)
        """
        p = np.asarray(x, dtype=np.float64)
        return bool(np.all(self.normals @ p <= self.offsets + tol))

    def translated(self, offset: Any) -> ConvexPolytope:
        """The polytope moved by ``offset`` (same facets, offsets shifted).

        Examples
        --------
        >>> box_polytope([0, 0], [1, 1]).translated([2, 0]).bounds.tolist()
        [[2.0, 0.0], [3.0, 1.0]]
        """
        o = np.asarray(offset, dtype=np.float64)
        return ConvexPolytope(
            _ro(self.vertices + o),
            self.normals,
            _ro(self.offsets + self.normals @ o),
            self.faces,
            self.volume,
        )


# ---------------------------------------------------------------------------------------------
# construction


def polygon_halfspaces(ring: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Edge half-planes ``N x <= c`` of a ccw convex ring (row ``k``: edge ``k -> k + 1``).

    Parameters
    ----------
    ring : (m, 2) float array
        Counter-clockwise convex polygon without the closing vertex.

    Returns
    -------
    N : (m, 2) float array
        Unit outward normals.
    c : (m,) float array
        Offsets: ``c[k] = N[k] . ring[k]``.

    Examples
    --------
    >>> import numpy as np
    >>> N, c = polygon_halfspaces(np.array([[0.0, 0.0], [2.0, 0.0], [0.0, 2.0]]))
    >>> np.round(N, 6).tolist(), np.round(c, 6).tolist()
    ([[0.0, -1.0], [0.707107, 0.707107], [-1.0, 0.0]], [0.0, 1.414214, 0.0])
    """
    edges = np.roll(ring, -1, axis=0) - ring
    normals = np.column_stack([edges[:, 1], -edges[:, 0]])
    normals = normals / np.hypot(edges[:, 0], edges[:, 1])[:, None]  # hypot: no underflow
    offsets = np.einsum("ij,ij->i", normals, ring)
    return normals + 0.0, offsets + 0.0


def _clean_points(points: Any, what: str) -> FloatArray:
    try:
        pts = np.array(points, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{what}: expected a list of points with 2 or 3 coordinates") from None
    if pts.ndim != 2 or pts.shape[1] not in (2, 3):
        raise ValueError(
            f"{what}: expected a list of points with 2 or 3 coordinates; got shape {pts.shape}"
        )
    if not np.all(np.isfinite(pts)):
        raise ValueError(f"{what}: a coordinate is NaN or infinite")
    return np.asarray(np.unique(pts, axis=0) + 0.0)  # + 0.0 turns -0.0 into 0.0


def _drop_near_duplicates(pts: FloatArray, radius: float) -> NDArray[np.bool_]:
    """Mask keeping the first of every cluster of points closer than ``radius`` (greedily)."""
    from scipy.spatial import cKDTree

    keep = np.ones(len(pts), dtype=bool)
    pairs = cKDTree(pts).query_pairs(radius, output_type="ndarray")
    for i, j in sorted(map(tuple, pairs.tolist())):
        if keep[i]:
            keep[j] = False
    return keep


def _check_full_dimensional(pts: FloatArray, what: str, rtol: float) -> tuple[FloatArray, float]:
    """Drop near-duplicates; raise unless ``D + 1`` points are affinely independent.

    Returns the remaining points and their diameter.
    """
    d = pts.shape[1]
    measure = "area" if d == 2 else "volume"
    diameter = math.hypot(*np.ptp(pts, axis=0).tolist())
    if len(pts) >= 2 and math.isfinite(diameter) and diameter > 0:
        unit = (pts - pts.min(axis=0)) / diameter  # distances relative to the diameter
        pts = pts[_drop_near_duplicates(unit, rtol)]
    if len(pts) < d + 1:
        raise ValueError(
            f"{what}: only {len(pts)} distinct point{'s' if len(pts) != 1 else ''}; "
            f"a {d}D piece needs {d + 1} not on one {'line' if d == 2 else 'plane'}"
        )
    diameter = math.hypot(*np.ptp(pts, axis=0).tolist())
    sv = np.linalg.svd((pts - pts.mean(axis=0)) / diameter, compute_uv=False)
    if sv[1] <= rtol * sv[0]:
        raise ValueError(f"{what}: its points lie on one line (zero {measure})")
    if d == 3 and sv[2] <= rtol * sv[0]:
        raise ValueError(f"{what}: its points lie on one plane (zero volume)")
    return pts, diameter


def _polygon(ring: FloatArray, what: str, rtol: float) -> ConvexPolytope:
    """A 2D polytope from a ccw convex ring: near-collinear vertices dropped."""
    pts = [np.asarray(p) for p in ring]
    changed = True
    while changed and len(pts) > 3:
        changed = False
        arr = np.array(pts)
        normals, _ = polygon_halfspaces(arr)
        # vertex k sits between edge k-1 and edge k
        turn = np.linalg.norm(normals - np.roll(normals, 1, axis=0), axis=1)
        k = int(np.argmin(turn))
        if turn[k] <= rtol:
            del pts[k]
            changed = True
    arr = np.array(pts)
    start = int(np.lexsort((arr[:, 1], arr[:, 0]))[0])
    arr = np.roll(arr, -start, axis=0)
    area = _polygon_area(arr)
    lo, hi = arr.min(axis=0), arr.max(axis=0)
    if not area > rtol * float(np.sum((hi - lo) ** 2)):
        raise ValueError(f"{what}: zero area")
    normals, offsets = polygon_halfspaces(arr)
    m = len(arr)
    faces = tuple(_ro([k, (k + 1) % m], np.intp) for k in range(m))
    return ConvexPolytope(_ro(arr), _ro(normals), _ro(offsets), faces, area)


def _plane_basis(n: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Unit vectors ``u, w`` with ``u x w = n`` (``n`` a unit vector)."""
    helper = np.eye(3)[int(np.argmin(np.abs(n)))]
    u = np.cross(helper, n)
    u /= np.linalg.norm(u)
    return u, np.cross(n, u)


def _ccw_order(pts: FloatArray, n: FloatArray) -> IntArray:
    """Order of points of one convex face, counter-clockwise seen from the side ``n`` points to."""
    u, w = _plane_basis(n)
    rel = pts - pts.mean(axis=0)
    return np.argsort(np.arctan2(rel @ w, rel @ u), kind="stable")


def _finish_3d(
    vertices: FloatArray,
    normals: FloatArray,
    offsets: FloatArray,
    members: Sequence[IntArray],
    volume: float,
) -> ConvexPolytope:
    """Canonical form: vertices lexicographic, facets by normal, faces ccw from outside."""
    vorder = np.lexsort(vertices.T[::-1])
    rank = np.empty(len(vertices), dtype=np.intp)
    rank[vorder] = np.arange(len(vertices))
    forder = np.lexsort(normals.T[::-1])
    faces = []
    for f in forder:
        idx = rank[np.asarray(members[f], dtype=np.intp)]
        pts = vertices[vorder][idx]
        faces.append(_ro(idx[_ccw_order(pts, normals[f])], np.intp))
    return ConvexPolytope(
        _ro(vertices[vorder]), _ro(normals[forder]), _ro(offsets[forder]), tuple(faces), volume
    )


def _polyhedron(pts: FloatArray, what: str, rtol: float, diameter: float) -> ConvexPolytope:
    return _finish_3d(*_polyhedron_facets(pts, what, rtol, diameter))


def _polyhedron_facets(
    pts: FloatArray, what: str, rtol: float, diameter: float
) -> tuple[FloatArray, FloatArray, FloatArray, list[IntArray], float]:
    """Corners, merged facets (normals, offsets, corner indices) and volume of a hull."""
    from scipy.spatial import ConvexHull, QhullError

    try:
        hull = ConvexHull(pts - (pts.min(axis=0) + pts.max(axis=0)) / 2)  # offsets about 0
    except QhullError as exc:
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else "no details"
        raise ValueError(f"{what}: qhull cannot build its convex hull ({first})") from None
    eq_n = hull.equations[:, :3]
    eq_c = -hull.equations[:, 3]
    label, nfacets = _coplanar_facets(hull.neighbors, eq_n, eq_c, rtol, rtol * diameter)
    normals = np.zeros((nfacets, 3))
    np.add.at(normals, label, eq_n)
    normals /= np.linalg.norm(normals, axis=1)[:, None]
    # facet membership of points (combinatorial, from qhull's simplices)
    incidence = np.zeros((nfacets, len(pts)), dtype=bool)
    incidence[np.repeat(label, 3), hull.simplices.ravel()] = True
    # a corner lies on facets whose normals span space (the smallest singular value of their
    # stacked normals, the root of the least eigenvalue of the sum of n n^T, above rtol);
    # points on an edge or inside a face do not
    f_idx, v_idx = np.nonzero(incidence)
    gram = np.zeros((len(pts), 3, 3))
    np.add.at(gram, v_idx, normals[f_idx][:, :, None] * normals[f_idx][:, None, :])
    least = np.linalg.eigvalsh(gram)[:, 0]
    keep = (np.bincount(v_idx, minlength=len(pts)) >= 3) & (least > rtol * rtol)
    # a facet needs at least three corners (slivers between merged facets vanish)
    incidence &= keep[None, :]
    facets = np.flatnonzero(incidence.sum(axis=1) >= 3)
    old = np.flatnonzero(keep)
    new_index = np.full(len(pts), -1, dtype=np.intp)
    new_index[old] = np.arange(len(old))
    vertices = pts[old]
    normals = normals[facets]
    offsets = np.max(normals @ vertices.T, axis=1)
    members = [new_index[np.flatnonzero(incidence[f])] for f in facets]
    volume = float(hull.volume)
    if not volume > rtol * diameter**3:
        raise ValueError(f"{what}: zero volume")
    return vertices, normals, offsets, members, volume


def _coplanar_facets(
    neighbors: IntArray, eq_n: FloatArray, eq_c: FloatArray, ntol: float, ctol: float
) -> tuple[IntArray, int]:
    """Facet labels of the hull's triangles: neighbouring triangles whose planes agree (unit
    normals within ``ntol``, offsets within ``ctol``) are one facet, and so are chains of them
    (connected components); labels numbered by first triangle."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    t = len(eq_n)
    a = np.repeat(np.arange(t), neighbors.shape[1])
    b = neighbors.ravel()
    dn = np.sqrt(((eq_n[a] - eq_n[b]) ** 2).sum(axis=1))
    same = (dn <= ntol) & (np.abs(eq_c[a] - eq_c[b]) <= ctol)
    graph = coo_matrix((np.ones(int(same.sum())), (a[same], b[same])), shape=(t, t))
    _, comp = connected_components(graph, directed=False)
    # renumber by first appearance
    first = np.full(comp.max() + 1, t, dtype=np.intp)
    np.minimum.at(first, comp, np.arange(t))
    rank = np.empty_like(first)
    rank[np.argsort(first, kind="stable")] = np.arange(len(first))
    return rank[comp].astype(np.intp), len(first)


def make_polytope(
    points: Any, what: str = "piece", *, tol: Tolerance = DEFAULT_TOLERANCE
) -> ConvexPolytope:
    """The convex hull of a point set as a :class:`ConvexPolytope` (D = 2 or 3).

    Parameters
    ----------
    points : array_like of shape (n, D)
        Any points (duplicates, points inside, points on faces or edges allowed; points closer
        than ``tol.length`` times the diameter to an earlier one count as duplicates).
    what : str
        Names the point set in error messages (``"piece 3"``).
    tol : Tolerance
        ``tol.length`` is the merge and flatness tolerance relative to the diameter: facets
        whose unit normals differ by at most it (Euclidean norm) and whose offsets differ by at
        most it times the diameter are one facet; a point set whose extent across its thinnest
        direction is at most it times its diameter is flat (zero volume).

    Returns
    -------
    ConvexPolytope
        The corners of an axis-aligned box give exactly :func:`box_polytope`.

    Raises
    ------
    ValueError
        ``"{what}: <fault>"``: not an ``(n, 2)`` or ``(n, 3)`` array of numbers, a NaN or inf
        coordinate, fewer than ``D + 1`` distinct points, all points on one line or plane, or
        zero volume.

    Examples
    --------
    A triangular prism: 5 facets (the two triangles and three rectangles, merged from qhull's
    eight triangles); the duplicate and the edge midpoint are not vertices:

    >>> prism = make_polytope([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 2], [1, 0, 2],
    ...                        [0, 1, 2], [0, 1, 2], [0.5, 0, 0]])
    >>> len(prism.vertices), len(prism.normals), sorted(len(f) for f in prism.faces)
    (6, 5, [3, 3, 4, 4, 4])
    >>> round(prism.volume, 12)
    1.0

    In the plane the vertices are a ccw ring:

    >>> make_polytope([[1, 1], [0, 0], [1, 0], [0.5, 0], [0, 1]]).vertices.tolist()
    [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]

    Degenerate input:

    >>> make_polytope([[0, 0, 0], [1, 1, 1]], "piece 2")
    Traceback (most recent call last):
    ...
    ValueError: piece 2: only 2 distinct points; a 3D piece needs 4 not on one plane
    >>> make_polytope([[0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0]])
    Traceback (most recent call last):
    ...
    ValueError: piece: its points lie on one line (zero volume)
    >>> make_polytope([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, float("nan")]])
    Traceback (most recent call last):
    ...
    ValueError: piece: a coordinate is NaN or infinite
    """
    rtol = tol.length
    pts = _clean_points(points, what)
    d = pts.shape[1]
    if len(pts) == 2**d and all(len(np.unique(pts[:, k])) == 2 for k in range(d)):
        # the 2^D distinct corners of an axis-aligned box: exact, and without qhull
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        if np.min(hi - lo) > rtol * math.hypot(*(hi - lo).tolist()):
            return box_polytope(lo, hi, what)
    pts, diameter = _check_full_dimensional(pts, what, rtol)
    if pts.shape[1] == 2:
        return _polygon(convex_hull_2d(pts), what, rtol)
    return _polyhedron(pts, what, rtol, diameter)


def _made_or_checked(
    points: Any, what: str, tol: Tolerance
) -> ConvexPolytope | tuple[FloatArray, float]:
    """The polytope itself in 2D and for a box's corners (cheap there); else the cleaned,
    checked 3D points and their diameter, for a hull without faces."""
    pts = _clean_points(points, what)
    d = pts.shape[1]
    boxy = len(pts) == 2**d and all(len(np.unique(pts[:, k])) == 2 for k in range(d))
    if d == 2 or boxy:
        return make_polytope(pts, what, tol=tol)
    return _check_full_dimensional(pts, what, tol.length)


def polytope_corners(
    points: Any, what: str = "piece", *, tol: Tolerance = DEFAULT_TOLERANCE
) -> FloatArray:
    """The corners of the hull of ``points``: exactly the ``vertices`` of
    :func:`make_polytope` (the same checks and errors), without ordering the corners of every
    face (what a part's pieces keep; most of the time of a hull of a few points).

    Examples
    --------
    >>> pts = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [0.1, 0.1, 0.1]]
    >>> bool((polytope_corners(pts) == make_polytope(pts).vertices).all())
    True
    """
    made = _made_or_checked(points, what, tol)
    if isinstance(made, ConvexPolytope):
        return made.vertices
    vertices = _polyhedron_facets(made[0], what, tol.length, made[1])[0]
    return _ro(vertices[np.lexsort(vertices.T[::-1])])


def polytope_edges(
    points: Any, what: str = "piece", *, tol: Tolerance = DEFAULT_TOLERANCE
) -> tuple[FloatArray, FloatArray, FloatArray, IntArray, IntArray]:
    """A 3D hull's facets and edges, for Minkowski sums (:mod:`~assemblyplan.geometry.gauss_map`).

    Returns
    -------
    vertices : (v, 3) float array
        The hull's points (corners, and points qhull keeps on edges).
    normals, offsets : (f, 3), (f,) float arrays
        Its facets, merged as in :func:`polytope_halfspaces`.
    edges : (e, 2) int array
        Vertex pairs of the segments between two facets (an edge with a point inside it is
        two segments).
    sides : (e, 2) int array
        The two facets of each.

    Examples
    --------
    >>> cube = [[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)]
    >>> V, N, c, E, S = polytope_edges(cube)
    >>> len(V), len(N), len(E)
    (8, 6, 12)
    """
    from scipy.spatial import ConvexHull, QhullError

    rtol = tol.length
    pts = _clean_points(points, what)
    if pts.shape[1] != 3:
        raise ValueError(f"{what}: expected [x, y, z] points; got 2 coordinates")
    pts, diameter = _check_full_dimensional(pts, what, rtol)
    try:
        hull = ConvexHull(pts - (pts.min(axis=0) + pts.max(axis=0)) / 2)
    except QhullError as exc:
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else "no details"
        raise ValueError(f"{what}: qhull cannot build its convex hull ({first})") from None
    eq_n = hull.equations[:, :3]
    label, nfacets = _coplanar_facets(
        hull.neighbors, eq_n, -hull.equations[:, 3], rtol, rtol * diameter
    )
    normals = np.zeros((nfacets, 3))
    np.add.at(normals, label, eq_n)
    normals /= np.linalg.norm(normals, axis=1)[:, None]
    offsets = (normals @ pts.T).max(axis=1)
    t = np.repeat(np.arange(len(eq_n)), 3)
    k = np.tile(np.arange(3), len(eq_n))
    other = hull.neighbors.ravel()  # the triangle across from vertex k of triangle t
    cut = (label[t] != label[other]) & (t < other)
    t, k, other = t[cut], k[cut], other[cut]
    simp = hull.simplices
    edges = np.stack([simp[t, (k + 1) % 3], simp[t, (k + 2) % 3]], axis=1).astype(np.intp)
    sides = np.stack([label[t], label[other]], axis=1).astype(np.intp)
    return pts, normals, offsets, edges, sides


def polytope_halfspaces(
    points: Any, what: str = "piece", *, tol: Tolerance = DEFAULT_TOLERANCE
) -> tuple[FloatArray, FloatArray]:
    """The facets ``{x : N x <= c}`` of the hull of ``points``: exactly the ``normals`` and
    ``offsets`` of :func:`make_polytope`, without ordering the corners of every face (what a
    constraint needs; a hull of thousands of points spends most of its time there).

    Examples
    --------
    >>> N, c = polytope_halfspaces([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    >>> P = make_polytope([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    >>> bool((N == P.normals).all() and (c == P.offsets).all())
    True
    """
    made = _made_or_checked(points, what, tol)
    if isinstance(made, ConvexPolytope):
        return made.normals, made.offsets
    _, normals, offsets, _, _ = _polyhedron_facets(made[0], what, tol.length, made[1])
    order = np.lexsort(normals.T[::-1])
    return _ro(normals[order]), _ro(offsets[order])


def box_polytope(lo: Any, hi: Any, what: str = "box") -> ConvexPolytope:
    """The axis-aligned box ``[lo, hi]`` (exact: ``2 D`` facets with axis normals).

    Parameters
    ----------
    lo, hi : array_like of shape (D,)
        Lower and upper corner, D = 2 or 3, ``lo < hi`` along every axis.
    what : str
        Names the box in error messages.

    Returns
    -------
    ConvexPolytope
        The same canonical form as :func:`make_polytope` of the corners.

    Raises
    ------
    ValueError
        Corners of different or unsupported length, NaN or inf, or an empty extent.

    Examples
    --------
    >>> b = box_polytope([0, 0, 0], [2, 1, 1])
    >>> len(b.vertices), b.normals.tolist()[:2], b.offsets.tolist(), b.volume
    (8, [[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]], [0.0, 0.0, 0.0, 1.0, 1.0, 2.0], 2.0)
    >>> box_polytope([0, 0, 1], [1, 1, 1], "box 4")
    Traceback (most recent call last):
    ...
    ValueError: box 4: zmin 1 is not less than zmax 1 (the box is empty or flat)
    """
    try:
        a = np.array(lo, dtype=np.float64) + 0.0
        b = np.array(hi, dtype=np.float64) + 0.0
    except (TypeError, ValueError):
        raise ValueError(f"{what}: the corners must be numbers") from None
    if a.ndim != 1 or a.shape != b.shape or len(a) not in (2, 3):
        raise ValueError(
            f"{what}: the corners must both have 2 or 3 coordinates; got {a.shape} and {b.shape}"
        )
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        raise ValueError(f"{what}: a coordinate is NaN or infinite")
    for k in range(len(a)):
        if not a[k] < b[k]:
            raise ValueError(
                f"{what}: {_AXES[k]}min {a[k]:g} is not less than {_AXES[k]}max {b[k]:g} "
                "(the box is empty or flat)"
            )
    d = len(a)
    volume = float(np.prod(b - a))
    if d == 2:
        ring = np.array([[a[0], a[1]], [b[0], a[1]], [b[0], b[1]], [a[0], b[1]]])
        normals = np.array([[0.0, -1.0], [1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]])
        offsets = np.array([-a[1], b[0], b[1], -a[0]]) + 0.0
        faces = tuple(_ro([k, (k + 1) % 4], np.intp) for k in range(4))
        return ConvexPolytope(_ro(ring), _ro(normals), _ro(offsets), faces, volume)
    vertices = np.array(list(product(*zip(a, b, strict=True))))
    normals = np.vstack([-np.eye(3), np.eye(3)]) + 0.0
    offsets = np.concatenate([-a, b]) + 0.0
    members = [np.flatnonzero(vertices[:, k % 3] == (a if k < 3 else b)[k % 3]) for k in range(6)]
    return _finish_3d(vertices, normals, offsets, members, volume)


# ---------------------------------------------------------------------------------------------
# intersection


def as_polytope(
    P: ConvexPolytope | Any, what: str = "piece", *, tol: Tolerance = DEFAULT_TOLERANCE
) -> ConvexPolytope:
    """``P`` itself if it is a :class:`ConvexPolytope`, else :func:`make_polytope` of it."""
    return P if isinstance(P, ConvexPolytope) else make_polytope(P, what, tol=tol)


def _cut(a: FloatArray, b: FloatArray, da: float, db: float) -> FloatArray:
    """The point where segment ``ab`` crosses the plane; symmetric in its ends (same floats)."""
    if da > db:
        a, b, da, db = b, a, db, da
    return np.asarray(a + (da / (da - db)) * (b - a))


def _clip_polygon(
    poly: FloatArray, d: FloatArray, eps: float
) -> tuple[list[FloatArray], list[bool]]:
    """Sutherland-Hodgman: the part of ``poly`` with ``d <= eps``; flags: points on the plane."""
    out: list[FloatArray] = []
    on: list[bool] = []
    m = len(poly)
    for k in range(m):
        da, db = float(d[k]), float(d[(k + 1) % m])
        if da <= eps:
            out.append(poly[k])
            on.append(da >= -eps)
        if (da < -eps and db > eps) or (da > eps and db < -eps):
            out.append(_cut(poly[k], poly[(k + 1) % m], da, db))
            on.append(True)
    return out, on


def _polygon_area(ring: FloatArray) -> float:
    """Signed area (shoelace, relative to the first vertex so far-off rings keep their digits)."""
    rel = ring - ring[0]
    x, y = rel[:, 0], rel[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def _area_2d(P: ConvexPolytope, Q: ConvexPolytope, eps: float) -> float:
    ring = np.asarray(P.vertices)
    for n, c in zip(Q.normals, Q.offsets, strict=True):
        d = ring @ n - c
        if np.all(d <= eps):
            continue
        if np.all(d >= -eps):
            return 0.0
        pts, _ = _clip_polygon(ring, d, eps)
        if len(pts) < 3:
            return 0.0
        ring = np.array(pts)
    return max(0.0, _polygon_area(ring))


def _volume_3d(P: ConvexPolytope, Q: ConvexPolytope, eps: float) -> float:
    faces = [np.asarray(P.vertices[f]) for f in P.faces]
    for n, c in zip(Q.normals, Q.offsets, strict=True):
        ds = [f @ n - c for f in faces]
        allpts = np.concatenate(ds)
        if np.all(allpts <= eps):
            continue
        if np.all(allpts >= -eps):
            return 0.0
        new_faces: list[FloatArray] = []
        cap: list[FloatArray] = []
        for f, d in zip(faces, ds, strict=True):
            pts, on = _clip_polygon(f, d, eps)
            cap.extend(p for p, flag in zip(pts, on, strict=True) if flag)
            if len(pts) >= 3:
                new_faces.append(np.array(pts))
        if cap:
            ring = np.unique(np.array(cap), axis=0)
            if len(ring) >= 3:
                new_faces.append(ring[_ccw_order(ring, n)])
        if not new_faces:
            return 0.0
        faces = new_faces
    # tetrahedra from a point of the (closed, convex) body over every face's fan
    o = np.unique(np.concatenate(faces), axis=0).mean(axis=0)
    total = 0.0
    for f in faces:
        a, b, cc = f[0] - o, f[1:-1] - o, f[2:] - o
        total += float(np.abs(np.cross(b, cc) @ a).sum()) / 6.0
    return total


def intersection_volume(
    P: ConvexPolytope | Any, Q: ConvexPolytope | Any, *, tol: Tolerance = DEFAULT_TOLERANCE
) -> float:
    """Area (2D) or volume (3D) of the intersection of two convex polytopes.

    Parameters
    ----------
    P, Q : ConvexPolytope or array_like of shape (n, D)
        The polytopes (point sets are turned into polytopes with :func:`make_polytope`).
    tol : Tolerance
        Points within ``tol.roundoff`` times the size of the data (the larger of the diameters
        and the largest coordinate) of a facet plane count as on it, so polytopes that touch
        give ``0.0``; point sets are turned into polytopes with ``tol.length``.

    Returns
    -------
    float
        ``>= 0``; ``0.0`` when the interiors are disjoint (apart, touching at a vertex, an edge
        or a face).

    Raises
    ------
    ValueError
        The dimensions differ (or a point set is degenerate).

    Examples
    --------
    >>> import numpy as np
    >>> tet = make_polytope([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    >>> round(intersection_volume(tet, tet), 12), round(tet.volume, 12)
    (0.166666666667, 0.166666666667)
    >>> intersection_volume(tet, tet.translated([1, 0, 0]))  # touching at a vertex
    0.0
    >>> mirrored = make_polytope([[1, 1, 1], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    >>> intersection_volume(tet, mirrored)  # face to face, across the plane x + y + z = 1
    0.0
    >>> intersection_volume(box_polytope([1, 1], [3, 3]), [[0, 0], [4, 0], [0, 4]])
    2.0
    """
    P, Q = as_polytope(P, tol=tol), as_polytope(Q, tol=tol)
    if P.dimension != Q.dimension:
        raise ValueError(f"polytopes of different dimension: {P.dimension} and {Q.dimension}")
    (plo, phi), (qlo, qhi) = P.bounds, Q.bounds
    lo, hi = np.maximum(plo, qlo), np.minimum(phi, qhi)
    coords = max(float(np.abs(P.vertices).max()), float(np.abs(Q.vertices).max()))
    eps = tol.roundoff * max(P.size, Q.size, coords)
    if np.any(hi - lo <= eps):
        return 0.0
    if _is_box(P) and _is_box(Q):
        return float(math.prod((hi - lo).tolist()))
    # clip by the polytope with fewer facets
    if len(P.normals) < len(Q.normals):
        P, Q = Q, P
    if P.dimension == 2:
        return _area_2d(P, Q, eps)
    return _volume_3d(P, Q, eps)


def _is_box(P: ConvexPolytope) -> bool:
    d = P.dimension
    return (
        len(P.normals) == 2 * d
        and len(P.vertices) == 2**d
        and bool(np.all(np.sum(P.normals != 0.0, axis=1) == 1))
    )
