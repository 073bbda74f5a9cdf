"""Exact convex pieces of a closed triangle mesh (issue 14, "meshes in"; DESIGN.md §2b).

A closed, consistently oriented triangle mesh is the boundary of a solid. Obstacles built from
pairs of its triangles only know the surface, and DESIGN.md §2b shows with a counterexample (a cube
pushed straight down into a flush cube) that such constraints are unsound wherever features
coincide: constraints must know which side is solid. The sound route taken here is the one the
package already has for spatial parts (DESIGN.md §2, paper §4.1 and §4.3.1: a part is a union of
convex pieces and an obstacle is a Minkowski difference of two of them): cut the solid into convex
pieces whose union is the solid and whose interiors are disjoint, and hand them to
:func:`~assemblyplan.problem.spatial_part` as ``convex_pieces``.

:func:`mesh_pieces` picks one of three exact decompositions:

**Orthogonal meshes** (every face perpendicular to an axis: voxel-style solids, which may have
non-manifold edges where two cubes of a part meet along an edge; :func:`is_orthogonal`). The
distinct vertex coordinates along each axis make a grid; every grid cell is inside or outside,
decided by the winding number of its centre, computed exactly by counting the signed crossings of
a ray from the centre along ``+x`` with the faces perpendicular to ``x`` (in grid indices, integer
arithmetic, a point on a triangle's edge counted once by simulation of simplicity); the inside
cells are merged greedily into maximal boxes, trying every order of the three growth axes and
keeping the fewest (:func:`orthogonal_boxes`).

**Convex meshes.** When the solid's volume equals its convex hull's (within the tolerance), the
hull is the one piece.

**Everything else: a binary space partition** by the mesh's own face planes (an auto-partition;
Paterson and Yao, "Efficient binary space partitions for hidden-surface removal and solid
modeling", 1990; Thibault and Naylor, "Set operations on polyhedra using binary space partitioning
trees", 1987; :func:`bsp_pieces`). Coplanar faces form one plane. Starting from the convex hull of
the mesh (the faces on its boundary are done with), a convex cell carries the fragments of the
faces that cross its interior and is split by the plane of one of them, chosen among the few with
the largest fragment area in the cell as the one that cuts the fewest other fragments; fragments
in the splitting plane lie on the boundary of both halves and are dropped, the others are clipped.
A cell without fragments is not crossed by the surface, so it is inside or outside as a whole: the
generalised winding number (:func:`winding_numbers`; Jacobson, Kavan and Sorkine-Hornung, "Robust
inside-outside segmentation using generalized winding numbers", 2013) of its vertex centroid says
which. The vertices of every cell are kept while splitting (a new vertex where an edge, two
vertices sharing two facet planes, crosses the plane), so no half-space intersection is solved.
Last, neighbouring pieces that share a whole facet and whose union is convex (hull volume equal to
the sum) are merged. A regular ``k``-sided tube (a prism with a prismatic hole) gives ``k``
pieces.

Tolerances: lengths (points on a plane, coplanar faces, the grid's coordinates) are compared within
``tol.length`` times the size of the mesh (the diagonal of its bounding box), the convexity test
compares volumes within ``tol.length`` relative to the hull's volume. The work is bounded by
``max_pieces`` and an optional :class:`~assemblyplan.budget.Budget`, checked in every loop.

Limits: the mesh must bound a solid (winding number 0 or 1 everywhere); overlapping shells are
refused where they are seen (a grid cell or a partition cell enclosed twice, a volume beyond the
hull's), but not in the rare case where a doubly covered volume exactly makes up for a dent of the
hull. Faces count as coplanar only within ``tol.length``: nearly coplanar faces (float32 STL
coordinates on tilted planes) are separate planes and give more, thinner pieces; cells thinner than
the tolerance are dropped. The partition is not optimal (the minimum is NP-hard; Chazelle 1984
shows that some polyhedra need quadratically many pieces), and its work grows with the pieces
times the fragments of a cell: a 256-sided tube takes about half a second.

Examples
--------
A unit cube (12 triangles, outward) and the same cube with a notch cut out of one edge:

>>> import numpy as np
>>> from assemblyplan.geometry.mesh_solid import mesh_pieces, mesh_volume
>>> V = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float)
>>> F = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
...               [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]])
>>> mesh_volume(V, F)
1.0
>>> [p.tolist() for p in mesh_pieces(V, F)]  # a box: its 8 corners
[[[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [0.0, 1.0, 1.0], [1.0, 0.0, 0.0], [1.0, 0.0, 1.0], [1.0, 1.0, 0.0], [1.0, 1.0, 1.0]]]
>>> mesh_pieces(V, F[1:])
Traceback (most recent call last):
...
ValueError: the mesh is not closed: edge 0-3 of face 0 is used once from 0 to 3 but 0 times from 3 to 0
"""  # noqa: E501

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from itertools import permutations
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.budget import Budget
from assemblyplan.geometry.polytope import box_polytope, make_polytope
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = [
    "BLOCK",
    "MAX_GRID_CELLS",
    "MAX_PIECES",
    "bsp_pieces",
    "check_closed",
    "is_orthogonal",
    "mesh_pieces",
    "mesh_volume",
    "orthogonal_boxes",
    "winding_numbers",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
BoolArray = NDArray[np.bool_]

MAX_PIECES = 10_000
"""Default limit on the number of convex pieces of one mesh."""
MAX_GRID_CELLS = 4_000_000
"""Grid cells beyond which an orthogonal mesh is cut by the binary space partition instead."""
BLOCK = 2**18
"""Point-triangle pairs handled at once by :func:`winding_numbers` (about 40 floats each)."""
CANDIDATES = 4
"""Planes (those of largest fragment area in a cell) among which a split is chosen."""
ORDERS_UP_TO = 100_000
"""Grids with at most this many inside cells try all six orders of growth axes, larger ones one."""
LEAF_BATCH = 512
"""Cells classified by one call of :func:`winding_numbers` during the partition."""


def _read_only(a: FloatArray) -> FloatArray:
    out = np.array(a, dtype=np.float64)
    out.setflags(write=False)
    return out


def _check(budget: Budget | None) -> None:
    if budget is not None:
        budget.check()


# ---------------------------------------------------------------------------------------------
# input and validation


def _clean_faces(faces: Any) -> IntArray:
    try:
        F = np.asarray(faces)
    except (TypeError, ValueError):
        raise ValueError("faces: expected an (m, 3) array of vertex indices") from None
    if F.ndim != 2 or F.shape[1] != 3 or F.shape[0] == 0:
        raise ValueError(f"faces: expected an (m, 3) array of vertex indices; got shape {F.shape}")
    if F.dtype.kind not in "iu" and (
        F.dtype.kind != "f" or not np.all(np.isfinite(F)) or np.any(np.round(F) != F)
    ):
        raise ValueError("faces: vertex indices must be whole numbers")
    F = F.astype(np.intp)
    if F.min() < 0:
        raise ValueError(f"faces: vertex index {int(F.min())} is negative")
    return F


def _clean_mesh(vertices: Any, faces: Any) -> tuple[FloatArray, IntArray]:
    try:
        V = np.array(vertices, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError("vertices: expected an (n, 3) array of numbers") from None
    if V.ndim != 2 or V.shape[1] != 3:
        raise ValueError(f"vertices: expected an (n, 3) array of numbers; got shape {V.shape}")
    if not np.all(np.isfinite(V)):
        raise ValueError("vertices: a coordinate is NaN or infinite")
    F = _clean_faces(faces)
    if F.max() >= len(V):
        raise ValueError(
            f"faces: vertex index {int(F.max())} is out of range for {len(V)} vertices"
        )
    return V + 0.0, F


def check_closed(faces: Any) -> None:
    """Raise unless every directed edge is matched by its reverse, as often as it is used.

    This is what "closed and consistently oriented" means for a triangle mesh, non-manifold edges
    included: where two cubes of a voxel solid meet along an edge, four triangles share it, two in
    each direction.

    Parameters
    ----------
    faces : (m, 3) int array
        Vertex indices of the triangles, counter-clockwise seen from outside.

    Raises
    ------
    ValueError
        Naming the first edge (in the order of the faces) whose count in one direction differs
        from its count in the other, or a malformed ``faces`` array.

    Examples
    --------
    >>> check_closed([[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]])  # a tetrahedron
    >>> check_closed([[0, 1, 2], [0, 2, 3], [0, 3, 1]])  # its bottom is missing
    Traceback (most recent call last):
    ...
    ValueError: the mesh is not closed: edge 1-2 of face 0 is used once from 1 to 2 but 0 times from 2 to 1
    >>> check_closed([[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 2, 3]])  # one face flipped
    Traceback (most recent call last):
    ...
    ValueError: the mesh is not closed: edge 1-2 of face 0 is used twice from 1 to 2 but 0 times from 2 to 1
    """  # noqa: E501
    F = _clean_faces(faces)
    edges = np.stack([F, np.roll(F, -1, axis=1)], axis=-1).reshape(-1, 2).astype(np.int64)
    n = int(F.max()) + 1
    key = edges[:, 0] * n + edges[:, 1]
    rkey = edges[:, 1] * n + edges[:, 0]
    uniq, inverse, counts = np.unique(key, return_inverse=True, return_counts=True)
    pos = np.minimum(np.searchsorted(uniq, rkey), len(uniq) - 1)
    rcounts = np.where(uniq[pos] == rkey, counts[pos], 0)
    bad = np.flatnonzero(counts[inverse.ravel()] != rcounts)
    if len(bad):
        i = int(bad[0])
        a, b = int(edges[i, 0]), int(edges[i, 1])

        def times(k: int) -> str:
            return {1: "once", 2: "twice"}.get(k, f"{k} times")

        raise ValueError(
            f"the mesh is not closed: edge {a}-{b} of face {i // 3} is used "
            f"{times(int(counts[inverse.ravel()[i]]))} from {a} to {b} but "
            f"{times(int(rcounts[i]))} from {b} to {a}"
        )


def _size(V: FloatArray) -> float:
    return math.hypot(*np.ptp(V, axis=0).tolist())


def _signed_volumes(V: FloatArray, F: IntArray) -> FloatArray:
    """Six times the signed volume of the tetrahedron from the bounding box centre to each face."""
    o = (V.min(axis=0) + V.max(axis=0)) / 2
    a, b, c = V[F[:, 0]] - o, V[F[:, 1]] - o, V[F[:, 2]] - o
    return np.asarray(np.einsum("ij,ij->i", a, np.cross(b, c)))


def mesh_volume(vertices: Any, faces: Any) -> float:
    """Volume enclosed by a closed triangle mesh (positive when its faces point outward).

    Parameters
    ----------
    vertices : (n, 3) float array
    faces : (m, 3) int array
        Counter-clockwise seen from outside.

    Returns
    -------
    float
        The signed volume (divergence theorem), negative for an inward orientation; meaningless
        for a mesh that is not closed (:func:`check_closed`).

    Examples
    --------
    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
    >>> round(mesh_volume(V, [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]), 12)
    0.166666666667
    >>> round(mesh_volume(V, [[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]]), 12)  # inward
    -0.166666666667
    """
    V, F = _clean_mesh(vertices, faces)
    return float(_signed_volumes(V, F).sum() / 6.0)


# ---------------------------------------------------------------------------------------------
# winding numbers


def winding_numbers(
    vertices: Any, faces: Any, points: Any, *, budget: Budget | None = None
) -> FloatArray:
    """Generalised winding number of a triangle mesh at each point.

    The sum over the triangles of their signed solid angles seen from the point, over ``4 pi``
    (van Oosterom and Strackee's formula, ``tan(omega / 2) = a . (b x c) / (|a||b||c| + (a . b)|c|
    + (b . c)|a| + (c . a)|b|)``). For a closed, outward mesh it is 1 inside, 0 outside and 1/2 on
    a face (for nested or overlapping shells, the number of times the point is enclosed).

    Parameters
    ----------
    vertices : (n, 3) float array
    faces : (m, 3) int array
    points : (k, 3) float array
    budget : Budget or None
        Checked after every block of :data:`BLOCK` point-triangle pairs.

    Returns
    -------
    (k,) float array

    Examples
    --------
    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
    >>> F = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]
    >>> np.round(winding_numbers(V, F, [[0.1, 0.1, 0.1], [1, 1, 1], [0.2, 0.2, 0]]), 12).tolist()
    [1.0, 0.0, 0.5]
    >>> winding_numbers(V, F, np.zeros((0, 3))).shape
    (0,)
    """
    V, F = _clean_mesh(vertices, faces)
    P = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    T = V[F]
    m = len(F)
    out = np.zeros(len(P))
    per_face = max(1, min(m, BLOCK))
    per_point = max(1, BLOCK // per_face)
    for j0 in range(0, m, per_face):
        a0, b0, c0 = (T[j0 : j0 + per_face, k].T[:, None, :] for k in range(3))  # (3, 1, f)
        for i0 in range(0, len(P), per_point):
            p = P[i0 : i0 + per_point].T[:, :, None]  # (3, p, 1)
            (ax, ay, az), (bx, by, bz), (cx, cy, cz) = a0 - p, b0 - p, c0 - p
            la = np.sqrt(ax * ax + ay * ay + az * az)
            lb = np.sqrt(bx * bx + by * by + bz * bz)
            lc = np.sqrt(cx * cx + cy * cy + cz * cz)
            num = ax * (by * cz - bz * cy) + ay * (bz * cx - bx * cz) + az * (bx * cy - by * cx)
            den = (
                la * lb * lc
                + (ax * bx + ay * by + az * bz) * lc
                + (bx * cx + by * cy + bz * cz) * la
                + (cx * ax + cy * ay + cz * az) * lb
            )
            half_angle = np.arctan2(num, den)
            half_angle[num == 0] = 0.0  # on a face: the mean of its two sides' +-1/2
            out[i0 : i0 + per_point] += half_angle.sum(axis=1)
            _check(budget)
    return np.asarray(out / (2 * math.pi))


# ---------------------------------------------------------------------------------------------
# orthogonal meshes: grid cells merged into boxes


def is_orthogonal(vertices: Any, faces: Any, *, tol: Tolerance = DEFAULT_TOLERANCE) -> bool:
    """Whether every face lies in a plane perpendicular to an axis.

    Parameters
    ----------
    vertices : (n, 3) float array
    faces : (m, 3) int array
    tol : Tolerance
        A face's three vertices share a coordinate when they differ in it by at most
        ``tol.length`` times the size of the mesh.

    Examples
    --------
    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
    >>> is_orthogonal(V, [[0, 2, 1], [0, 1, 3], [0, 3, 2]]), is_orthogonal(V, [[1, 2, 3]])
    (True, False)
    """
    V, F = _clean_mesh(vertices, faces)
    return bool(np.all(_orthogonal_axis(V, F, tol) >= 0))


def _orthogonal_axis(V: FloatArray, F: IntArray, tol: Tolerance) -> IntArray:
    """Per face the axis it is perpendicular to (the first such), or -1."""
    eps = tol.length * _size(V)
    spans = np.ptp(V[F], axis=1)  # (m, 3)
    flat = spans <= eps
    return np.where(flat.any(axis=1), np.argmax(flat, axis=1), -1).astype(np.intp)


def _grid(values: FloatArray, eps: float) -> tuple[FloatArray, IntArray]:
    """Coordinates closer than ``eps`` (in a chain) are one: their mean, and each value's index."""
    order = np.argsort(values, kind="stable")
    s = values[order]
    cluster = np.concatenate([[0], np.cumsum(np.diff(s) > eps)])
    coords = np.bincount(cluster, weights=s) / np.bincount(cluster)
    index = np.empty(len(values), dtype=np.intp)
    index[order] = cluster
    return coords, index


def _perturbed_sign(e: NDArray[np.int64], dy: int, dz: int) -> Any:
    """Sign of the edge function ``e`` of an edge ``(dy, dz)`` at points moved by
    ``(eps, eps**2)`` (simulation of simplicity): never 0 unless the edge is a point."""
    tie = -int(np.sign(dz)) if dz != 0 else int(np.sign(dy))
    return np.where(e != 0, np.sign(e), tie)


def _occupancy(
    idx: IntArray, F: IntArray, shape: tuple[int, int, int], budget: Budget | None
) -> Any:
    """Winding number of every grid cell's centre, exactly, in grid indices.

    ``idx`` holds the vertices' grid indices; the winding number at a cell centre is the signed
    count of the faces perpendicular to ``x`` that a ray from it along ``+x`` crosses (a face
    whose normal points along ``+x`` counts +1). In doubled indices vertices are even and centres
    odd, so every test is exact integer arithmetic.
    """
    nx, ny, nz = shape
    G = 2 * idx.astype(np.int64)
    xs = G[F, 0]
    on_x = (xs[:, 0] == xs[:, 1]) & (xs[:, 1] == xs[:, 2])
    counts = np.zeros((nx + 1, ny, nz), dtype=np.int64)
    for step, f in enumerate(np.flatnonzero(on_x)):
        if step % 256 == 0:
            _check(budget)
        Y, Z = G[F[f], 1], G[F[f], 2]
        area = (Y[1] - Y[0]) * (Z[2] - Z[0]) - (Z[1] - Z[0]) * (Y[2] - Y[0])
        if area == 0:
            continue
        j0, j1 = int(Y.min()) // 2, int(Y.max()) // 2
        k0, k1 = int(Z.min()) // 2, int(Z.max()) // 2
        yc = (2 * np.arange(j0, j1) + 1)[:, None]
        zc = (2 * np.arange(k0, k1) + 1)[None, :]
        s = int(np.sign(area))
        inside = np.ones((j1 - j0, k1 - k0), dtype=bool)
        for k in range(3):
            py, pz = Y[k], Z[k]
            dy, dz = Y[(k + 1) % 3] - py, Z[(k + 1) % 3] - pz
            e = dy * (zc - pz) - dz * (yc - py)
            inside &= _perturbed_sign(e, int(dy), int(dz)) == s
        counts[int(xs[f, 0]) // 2, j0:j1, k0:k1] += s * inside
    # cell i lies between coordinates i and i + 1: it sees the faces at coordinates > i
    above = np.cumsum(counts[::-1], axis=0)[::-1]
    return above[1:]


def _greedy_boxes(
    inside: BoolArray, order: Sequence[int], budget: Budget | None, limit: int
) -> list[tuple[IntArray, IntArray]]:
    """Maximal boxes from the lexicographically first free cell, grown along ``order``."""
    covered = np.zeros_like(inside)
    free = inside.copy()
    shape = inside.shape
    boxes: list[tuple[IntArray, IntArray]] = []
    for seed in np.argwhere(inside):
        if covered[tuple(seed)]:
            continue
        _check(budget)
        lo, hi = seed.copy(), seed + 1
        for ax in order:
            while hi[ax] < shape[ax]:
                sl = [slice(int(a), int(b)) for a, b in zip(lo, hi, strict=True)]
                sl[ax] = slice(int(hi[ax]), int(hi[ax]) + 1)
                if not free[tuple(sl)].all():
                    break
                hi[ax] += 1
        box = tuple(slice(int(a), int(b)) for a, b in zip(lo, hi, strict=True))
        covered[box] = True
        free[box] = False
        boxes.append((lo, hi))
        if len(boxes) > limit:
            break
    return boxes


def _too_many(limit: int) -> ValueError:
    return ValueError(
        f"the convex decomposition needs more than {limit} pieces (max_pieces={limit})"
    )


def orthogonal_boxes(
    vertices: Any,
    faces: Any,
    *,
    tol: Tolerance = DEFAULT_TOLERANCE,
    budget: Budget | None = None,
    max_pieces: int = MAX_PIECES,
    max_cells: int = MAX_GRID_CELLS,
) -> tuple[tuple[FloatArray, FloatArray], ...]:
    """Exact box decomposition of an orthogonal closed mesh.

    Parameters
    ----------
    vertices : (n, 3) float array
    faces : (m, 3) int array
        Closed and outward (:func:`check_closed` is not repeated here); every face perpendicular
        to an axis (:func:`is_orthogonal`).
    tol : Tolerance
        Coordinates closer than ``tol.length`` times the mesh's size are one grid coordinate.
    budget : Budget or None
        Checked while faces are counted and boxes grown.
    max_pieces : int
        Most boxes.
    max_cells : int
        Most grid cells.

    Returns
    -------
    tuple of (lo, hi)
        Each a pair of ``(3,)`` float arrays, the box's lower and upper corner; the boxes tile the
        solid.

    Raises
    ------
    ValueError
        A face not perpendicular to an axis, a grid of more than ``max_cells`` cells, more than
        ``max_pieces`` boxes, or a winding number other than 0 or 1 (the mesh is inward,
        self-overlapping or not closed).

    Examples
    --------
    Two unit cubes side by side, as one mesh of 24 triangles (the shared square twice, in
    opposite directions, as voxel exporters write it) give one box:

    >>> V = np.array([[x, y, z] for x in (0, 1, 2) for y in (0, 1) for z in (0, 1)], float)
    >>> quads = []
    >>> for x0 in (0, 1):
    ...     i = 4 * x0  # the cube [x0, x0 + 1] x [0, 1] x [0, 1]: vertices i .. i + 7
    ...     quads += [[i, i + 1, i + 3, i + 2], [i + 4, i + 6, i + 7, i + 5],
    ...               [i, i + 4, i + 5, i + 1], [i + 2, i + 3, i + 7, i + 6],
    ...               [i, i + 2, i + 6, i + 4], [i + 1, i + 5, i + 7, i + 3]]
    >>> F = [[a, b, c] for a, b, c, d in quads] + [[a, c, d] for a, b, c, d in quads]
    >>> [(lo.tolist(), hi.tolist()) for lo, hi in orthogonal_boxes(V, F)]
    [([0.0, 0.0, 0.0], [2.0, 1.0, 1.0])]
    """
    V, F = _clean_mesh(vertices, faces)
    axis = _orthogonal_axis(V, F, tol)
    if np.any(axis < 0):
        raise ValueError(
            f"the mesh is not orthogonal: face {int(np.argmax(axis < 0))} is not perpendicular "
            "to an axis"
        )
    eps = tol.length * _size(V)
    coords, index = [], []
    for k in range(3):
        c, i = _grid(V[:, k], eps)
        coords.append(c)
        index.append(i)
    shape = (len(coords[0]) - 1, len(coords[1]) - 1, len(coords[2]) - 1)
    ncells = math.prod(shape)
    if ncells > max_cells:
        raise ValueError(
            f"the orthogonal mesh's grid has {ncells} cells, more than {max_cells} (max_cells)"
        )
    if min(shape) < 1:
        raise ValueError("the mesh encloses no volume (all its vertices lie on one plane)")
    occupancy = _occupancy(np.column_stack(index), F, shape, budget)
    bad = (occupancy != 0) & (occupancy != 1)
    if bad.any():
        cell = np.argwhere(bad)[0]
        centre = [(coords[k][cell[k]] + coords[k][cell[k] + 1]) / 2 for k in range(3)]
        raise ValueError(
            f"the mesh does not bound a solid: the point ({centre[0]:g}, {centre[1]:g}, "
            f"{centre[2]:g}) is enclosed {int(occupancy[tuple(cell)])} times (an inward "
            "orientation or overlapping shells)"
        )
    inside = occupancy == 1
    if not inside.any():
        raise ValueError("the mesh encloses no volume")
    orders = list(permutations(range(3))) if inside.sum() <= ORDERS_UP_TO else [(0, 1, 2)]
    best: list[tuple[IntArray, IntArray]] | None = None
    for order in orders:
        boxes = _greedy_boxes(inside, order, budget, max_pieces)
        if best is None or len(boxes) < len(best):
            best = boxes
    assert best is not None
    if len(best) > max_pieces:
        raise _too_many(max_pieces)
    out = []
    for lo, hi in best:
        a = np.array([coords[k][lo[k]] for k in range(3)])
        b = np.array([coords[k][hi[k]] for k in range(3)])
        a.setflags(write=False)
        b.setflags(write=False)
        out.append((a, b))
    return tuple(out)


# ---------------------------------------------------------------------------------------------
# binary space partition


@dataclass(frozen=True)
class _Fragments:
    """Convex polygons (pieces of faces) inside a cell, stored end to end."""

    points: FloatArray  # (N, 3)
    start: IntArray  # (f + 1,): polygon k is points[start[k]:start[k + 1]]
    plane: IntArray  # (f,): plane index
    area: FloatArray  # (f,)

    def __len__(self) -> int:
        return len(self.plane)

    def distances(self, n: FloatArray, c: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Signed distances of the points and their minimum and maximum per polygon."""
        d = self.points @ n - c
        heads = self.start[:-1]
        return d, np.minimum.reduceat(d, heads), np.maximum.reduceat(d, heads)

    def polygon(self, k: int) -> FloatArray:
        return self.points[self.start[k] : self.start[k + 1]]

    def subset(self, keep: BoolArray, extra: list[tuple[FloatArray, int, float]]) -> _Fragments:
        lengths = np.diff(self.start)
        point_keep = np.repeat(keep, lengths)
        pts = [self.points[point_keep], *(p for p, _, _ in extra)]
        lens = np.concatenate([lengths[keep], [len(p) for p, _, _ in extra]]).astype(np.intp)
        return _Fragments(
            np.concatenate(pts) if len(pts) > 1 else pts[0],
            np.concatenate([[0], np.cumsum(lens)]).astype(np.intp),
            np.concatenate([self.plane[keep], [q for _, q, _ in extra]]).astype(np.intp),
            np.concatenate([self.area[keep], [a for _, _, a in extra]]),
        )


@dataclass(frozen=True)
class _Cell:
    """A convex cell ``normals @ x <= offsets`` with its vertices and their facet incidence."""

    normals: FloatArray  # (h, 3)
    offsets: FloatArray  # (h,)
    vertices: FloatArray  # (v, 3)
    incidence: BoolArray  # (v, h): vertex on facet plane
    fragments: _Fragments


def _polygon_area(poly: FloatArray) -> float:
    rel = poly[1:] - poly[0]
    return 0.5 * float(np.linalg.norm(np.cross(rel[:-1], rel[1:]).sum(axis=0)))


def _split_polygon(
    poly: FloatArray, d: FloatArray, eps: float
) -> tuple[FloatArray | None, FloatArray | None]:
    """The parts of a convex polygon on the negative and positive side of a plane."""
    below: list[FloatArray] = []
    above: list[FloatArray] = []
    m = len(poly)
    for k in range(m):
        p, dp, dq = poly[k], float(d[k]), float(d[(k + 1) % m])
        if dp <= eps:
            below.append(p)
        if dp >= -eps:
            above.append(p)
        if (dp < -eps and dq > eps) or (dp > eps and dq < -eps):
            x = p + (dp / (dp - dq)) * (poly[(k + 1) % m] - p)
            below.append(x)
            above.append(x)
    return (
        np.array(below) if len(below) >= 3 else None,
        np.array(above) if len(above) >= 3 else None,
    )


def _group_planes(
    n: FloatArray, off: FloatArray, weight: FloatArray, size: float, tol: Tolerance
) -> tuple[IntArray, IntArray]:
    """Planes ``n . x = off`` whose unit normals and offsets (relative to ``size``) agree within
    ``tol.length``, in either orientation, in chains: a group index per plane, and per group the
    index of its heaviest plane (the first one of equal weight)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    k = len(n)
    key = np.column_stack([n, off / size])
    pairs = cKDTree(np.vstack([key, -key])).query_pairs(2 * tol.length, output_type="ndarray")
    rows, cols = pairs[:, 0] % k, pairs[:, 1] % k
    graph = coo_matrix((np.ones(len(pairs)), (rows, cols)), shape=(k, k))
    ngroups, label = connected_components(graph, directed=False)
    order = np.lexsort((np.arange(k), -weight))
    rep = np.full(ngroups, -1, dtype=np.intp)
    rep[label[order[::-1]]] = order[::-1]  # the last write wins: the heaviest, then the first
    return label.astype(np.intp), rep


def _face_planes(
    V: FloatArray, F: IntArray, eps: float, tol: Tolerance
) -> tuple[FloatArray, FloatArray, IntArray, FloatArray]:
    """Unit normals and offsets of the planes, a plane index per face (coplanar faces, either
    orientation, share one; -1 for a face whose height is at most ``eps``) and the faces' areas."""
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    cross = np.cross(b - a, c - a)
    norm = np.linalg.norm(cross, axis=1)
    area = norm / 2
    longest = np.max(np.linalg.norm(np.stack([b - a, c - b, a - c], axis=1), axis=2), axis=1)
    idx = np.flatnonzero(norm > 2 * eps * np.maximum(longest, eps))
    n = cross[idx] / norm[idx, None]
    off = np.einsum("ij,ij->i", n, (a[idx] + b[idx] + c[idx]) / 3)
    label, rep = _group_planes(n, off, area[idx], max(_size(V), eps), tol)
    plane = np.full(len(F), -1, dtype=np.intp)
    plane[idx] = label
    return n[rep], off[rep], plane, area


def _root(
    V: FloatArray, F: IntArray, plane: IntArray, area: FloatArray, eps: float, tol: Tolerance
) -> _Cell:
    """The convex hull of the mesh as a cell, with the faces that cross its interior (those on
    its boundary do not)."""
    from scipy.spatial import ConvexHull

    used = V[np.unique(F)]
    hull = ConvexHull(used)
    eq_n, eq_c = hull.equations[:, :3], -hull.equations[:, 3]
    eq_n = eq_n / np.linalg.norm(eq_n, axis=1)[:, None]
    _, rep = _group_planes(eq_n, eq_c, np.ones(len(eq_c)), max(_size(V), eps), tol)
    normals = eq_n[rep]
    verts = used[hull.vertices]
    offsets = np.max(verts @ normals.T, axis=0)
    incidence = np.abs(verts @ normals.T - offsets) <= eps
    T = V[F]
    on_hull = np.zeros(len(F), dtype=bool)
    step = max(1, BLOCK // (3 * len(normals)))
    for i in range(0, len(F), step):
        dist = np.abs(T[i : i + step] @ normals.T - offsets)  # (faces, 3, hull planes)
        on_hull[i : i + step] = np.any(np.all(dist <= eps, axis=1), axis=1)
    keep = np.flatnonzero((plane >= 0) & ~on_hull)
    frags = _Fragments(
        T[keep].reshape(-1, 3),
        (3 * np.arange(len(keep) + 1)).astype(np.intp),
        plane[keep],
        area[keep],
    )
    return _Cell(normals, offsets, verts, incidence, frags)


_Distances = tuple[FloatArray, FloatArray, FloatArray]


def _choose_plane(
    frags: _Fragments, normals: FloatArray, offsets: FloatArray, eps: float
) -> tuple[int, _Distances]:
    """Among the :data:`CANDIDATES` planes of largest fragment area, the first that cuts the
    fewest other fragments (the first one that cuts none at once), with the fragments'
    distances from it."""
    planes, inverse = np.unique(frags.plane, return_inverse=True)
    total = np.bincount(inverse.ravel(), weights=frags.area)
    best: tuple[int, _Distances] | None = None
    best_cuts = -1
    for i in np.lexsort((planes, -total))[:CANDIDATES]:
        p = int(planes[i])
        dist = frags.distances(normals[p], float(offsets[p]))
        _, lo, hi = dist
        cuts = int(np.sum((lo < -eps) & (hi > eps) & (frags.plane != p)))
        if best is None or cuts < best_cuts:
            best, best_cuts = (p, dist), cuts
        if cuts == 0:
            break
    assert best is not None
    return best


def _split_cell(
    cell: _Cell, n: FloatArray, c: float, p: int, dist: _Distances, eps: float
) -> tuple[_Cell, _Cell]:
    """The halves ``n . x <= c`` and ``n . x >= c`` of a cell that the plane ``p`` cuts;
    ``dist`` are the fragments' distances from it (:meth:`_Fragments.distances`)."""
    V, inc = cell.vertices, cell.incidence
    d = V @ n - c
    neg, pos = d < -eps, d > eps
    on = ~neg & ~pos
    iu, iw = np.flatnonzero(neg), np.flatnonzero(pos)
    shared = inc[iu].astype(np.float32) @ inc[iw].T.astype(np.float32)  # small counts: exact
    uu, ww = np.nonzero(shared >= 2)
    u, w = iu[uu], iw[ww]
    t = (d[u] / (d[u] - d[w]))[:, None]
    new_v = V[u] + t * (V[w] - V[u])
    new_inc = inc[u] & inc[w]

    def half(side: BoolArray, sign: float) -> tuple[FloatArray, FloatArray, FloatArray, BoolArray]:
        verts = np.vstack([V[side], V[on], new_v])
        flags = np.vstack([inc[side], inc[on], new_inc])
        facets = flags.sum(axis=0) >= 3  # planes touching the half in fewer points are no facets
        col = np.zeros(len(verts), dtype=bool)
        col[int(side.sum()) :] = True
        return (
            np.vstack([cell.normals[facets], sign * n]),
            np.append(cell.offsets[facets], sign * c),
            verts,
            np.column_stack([flags[:, facets], col]),
        )

    frags = cell.fragments
    d_frag, lo, hi = dist
    mine = frags.plane == p
    flat = (lo >= -eps) & (hi <= eps)
    cut = (lo < -eps) & (hi > eps) & ~mine
    to_below = (hi <= eps) & ~flat & ~mine
    to_above = (lo >= -eps) & ~flat & ~mine
    extra_below: list[tuple[FloatArray, int, float]] = []
    extra_above: list[tuple[FloatArray, int, float]] = []
    for k in np.flatnonzero(cut):
        poly = frags.polygon(int(k))
        parts = _split_polygon(poly, d_frag[frags.start[k] : frags.start[k + 1]], eps)
        for part, bucket in zip(parts, (extra_below, extra_above), strict=True):
            if part is None:
                continue
            area = _polygon_area(part)
            if area > eps * float(np.ptp(part, axis=0).max()):
                bucket.append((part, int(frags.plane[k]), area))
    below = _Cell(*half(neg, 1.0), frags.subset(to_below, extra_below))
    above = _Cell(*half(pos, -1.0), frags.subset(to_above, extra_above))
    return below, above


def _classify(
    V: FloatArray, F: IntArray, cells: list[FloatArray], budget: Budget | None
) -> BoolArray:
    """Whether each fragment-free cell (given by its vertices) is inside the solid."""
    centres = np.array([c.mean(axis=0) for c in cells])
    w = winding_numbers(V, F, centres, budget=budget)
    k = np.rint(w)
    bad = (np.abs(w - k) > 0.25) | (k < 0) | (k > 1)
    if bad.any():
        i = int(np.argmax(bad))
        x, y, z = centres[i].tolist()
        raise ValueError(
            f"the mesh does not bound a solid: its winding number at ({x:g}, {y:g}, {z:g}) is "
            f"{w[i]:.3g} (an inward orientation, overlapping shells or a gap)"
        )
    return np.asarray(k == 1)


@dataclass(frozen=True)
class _Piece:
    """A solid cell: its corners, its facet planes ``normals @ x <= offsets`` and its volume."""

    vertices: FloatArray
    normals: FloatArray
    offsets: FloatArray
    volume: float

    def facet(self, k: int, eps: float) -> FloatArray:
        return self.vertices[np.abs(self.vertices @ self.normals[k] - self.offsets[k]) <= eps]


def _piece(
    points: FloatArray, normals: FloatArray, offsets: FloatArray, eps: float, tol: Tolerance
) -> _Piece | None:
    """The piece with these points, among whose facet planes are the given planes; ``None`` for
    a cell thinner than the tolerance."""
    from scipy.spatial import ConvexHull, QhullError

    try:
        hull = ConvexHull(points)
    except QhullError:
        return None
    verts = points[hull.vertices]
    if not hull.volume > tol.length * _size(verts) ** 3:
        return None
    dist = verts @ normals.T - offsets
    facets = np.sum(np.abs(dist) <= eps, axis=0) >= 3
    return _Piece(verts, normals[facets], offsets[facets], float(hull.volume))


def _same_polygon(a: FloatArray, b: FloatArray, eps: float) -> bool:
    if len(a) < 3 or len(b) < 3:
        return False
    d = np.linalg.norm(a[:, None, :] - b[None, :, :], axis=2)
    return bool(d.min(axis=1).max() <= eps and d.min(axis=0).max() <= eps)


def _merge(
    pieces: list[_Piece], tol: Tolerance, eps: float, size: float, budget: Budget | None
) -> list[_Piece]:
    """Merge pairs of pieces that share a whole facet and whose union is convex (its hull's
    volume is the sum of theirs), pass after pass until none is left."""
    from scipy.spatial import cKDTree

    while len(pieces) > 1:
        _check(budget)
        owner = np.concatenate([np.full(len(P.normals), i) for i, P in enumerate(pieces)])
        facet = np.concatenate([np.arange(len(P.normals)) for P in pieces])
        key = np.column_stack(
            [
                np.vstack([P.normals for P in pieces]),
                np.concatenate([P.offsets for P in pieces]) / size,
            ]
        )
        matches = cKDTree(key).query_ball_point(-key, 2 * tol.length)
        used = np.zeros(len(pieces), dtype=bool)
        merged: list[_Piece] = []
        for a, hits in enumerate(matches):
            i = int(owner[a])
            for b in sorted(hits):
                j = int(owner[b])
                if j <= i or used[i] or used[j]:
                    continue
                A, B = pieces[i], pieces[j]
                if not _same_polygon(A.facet(facet[a], eps), B.facet(facet[b], eps), eps):
                    continue
                _check(budget)
                keep_a = np.arange(len(A.normals)) != facet[a]
                keep_b = np.arange(len(B.normals)) != facet[b]
                union = (
                    _piece(
                        np.vstack([A.vertices, B.vertices]),
                        np.vstack([A.normals[keep_a], B.normals[keep_b]]),
                        np.concatenate([A.offsets[keep_a], B.offsets[keep_b]]),
                        eps,
                        tol,
                    )
                    if _union_is_convex(A, B, tol)
                    else None
                )
                if union is not None:
                    used[i] = used[j] = True
                    merged.append(union)
        if not merged:
            break
        pieces = [P for i, P in enumerate(pieces) if not used[i]] + merged
    return pieces


def _union_is_convex(A: _Piece, B: _Piece, tol: Tolerance) -> bool:
    from scipy.spatial import ConvexHull

    hull = ConvexHull(np.vstack([A.vertices, B.vertices]))
    return bool(hull.volume - (A.volume + B.volume) <= tol.length * hull.volume)


def bsp_pieces(
    vertices: Any,
    faces: Any,
    *,
    tol: Tolerance = DEFAULT_TOLERANCE,
    budget: Budget | None = None,
    max_pieces: int = MAX_PIECES,
    merge: bool = True,
) -> tuple[FloatArray, ...]:
    """Convex pieces of a closed mesh by a binary space partition along its face planes.

    Parameters
    ----------
    vertices : (n, 3) float array
    faces : (m, 3) int array
        Closed and outward (:func:`check_closed` is not repeated here).
    tol : Tolerance
        Points within ``tol.length`` times the mesh's size of a plane lie on it; faces whose
        unit normals and relative offsets agree within it are coplanar.
    budget : Budget or None
        Checked at every cell, and while cells are classified and pieces merged.
    max_pieces : int
        Most pieces the partition may produce (before merging).
    merge : bool
        Merge neighbours whose union is convex.

    Returns
    -------
    tuple of (p, 3) float arrays
        The corners of pieces that tile the solid (read-only). Cells thinner than the tolerance
        (volume at most ``tol.length`` times their diameter cubed) are dropped.

    Raises
    ------
    ValueError
        More than ``max_pieces`` pieces, or a cell whose winding number is not 0 or 1.

    Examples
    --------
    A tetrahedron is its own piece, as its face planes never cross its interior; an L-shaped
    prism (the square ``[0, 2]^2`` without ``[1, 2]^2``, one high) is cut in two:

    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
    >>> F = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]
    >>> [len(p) for p in bsp_pieces(V, F, merge=False)]
    [4]
    >>> ring = [[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]]
    >>> V = [[x, y, z] for z in (0, 1) for x, y in ring]
    >>> caps = [[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 5]]
    >>> F = [f[::-1] for f in caps] + [[a + 6, b + 6, c + 6] for a, b, c in caps]
    >>> F += [[i, (i + 1) % 6, (i + 1) % 6 + 6] for i in range(6)]
    >>> F += [[i, (i + 1) % 6 + 6, i + 6] for i in range(6)]
    >>> sorted((p.min(axis=0).tolist(), p.max(axis=0).tolist()) for p in bsp_pieces(V, F))
    [([0.0, 0.0, 0.0], [2.0, 1.0, 1.0]), ([0.0, 1.0, 0.0], [1.0, 2.0, 1.0])]
    >>> [len(p) for p in bsp_pieces(V, F)]  # boxes, by their corners
    [8, 8]
    """
    V, F = _clean_mesh(vertices, faces)
    centre = (V.min(axis=0) + V.max(axis=0)) / 2
    V = V - centre  # coordinates about 0 keep their digits
    size = _size(V)
    eps = tol.length * size
    normals, offsets, plane, area = _face_planes(V, F, eps, tol)
    stack = [_root(V, F, plane, area, eps, tol)]
    pending: list[_Cell] = []
    solid: list[_Cell] = []

    def flush() -> None:
        if pending:
            inside = _classify(V, F, [c.vertices for c in pending], budget)
            solid.extend(c for c, s in zip(pending, inside, strict=True) if s)
            pending.clear()
            if len(solid) > max_pieces:
                raise _too_many(max_pieces)

    while stack:
        _check(budget)
        cell = stack.pop()
        if len(cell.fragments) == 0:
            pending.append(cell)
            if len(pending) >= LEAF_BATCH:
                flush()
            continue
        p, dist = _choose_plane(cell.fragments, normals, offsets, eps)
        below, above = _split_cell(cell, normals[p], float(offsets[p]), p, dist, eps)
        stack.extend((above, below))
    flush()
    pieces = []
    for cell in solid:
        _check(budget)
        piece = _piece(cell.vertices, cell.normals, cell.offsets, eps, tol)
        if piece is not None:
            pieces.append(piece)
    if merge:
        pieces = _merge(pieces, tol, eps, size, budget)
    return tuple(_read_only(P.vertices + centre) for P in pieces)


# ---------------------------------------------------------------------------------------------
# front door


def _is_convex(points: FloatArray, volume: float, tol: Tolerance) -> bool:
    """Whether a solid of this volume with these vertices is their hull (the volumes agree).

    A volume beyond the hull's is an error: some points are enclosed more than once."""
    from scipy.spatial import ConvexHull, QhullError

    try:
        hull = ConvexHull(points - points.mean(axis=0))
    except QhullError:
        return False
    if volume - hull.volume > tol.length * hull.volume:
        raise ValueError(
            f"the mesh does not bound a solid: its volume {volume:.6g} exceeds its convex hull's "
            f"{hull.volume:.6g} (overlapping shells)"
        )
    return bool(hull.volume - volume <= tol.length * hull.volume)


def mesh_pieces(
    vertices: Any,
    faces: Any,
    *,
    tol: Tolerance = DEFAULT_TOLERANCE,
    budget: Budget | None = None,
    max_pieces: int = MAX_PIECES,
) -> tuple[FloatArray, ...]:
    """Convex pieces whose union is the solid a closed mesh bounds, interiors disjoint.

    Parameters
    ----------
    vertices : (n, 3) float array
    faces : (m, 3) int array
        Triangles, counter-clockwise seen from outside; the mesh must be closed
        (:func:`check_closed`) and enclose a positive volume.
    tol : Tolerance
        ``tol.length`` (relative to the mesh's size) for coordinates, planes and the convexity
        test; see the module's description.
    budget : Budget or None
        Checked in every loop; :class:`~assemblyplan.budget.Exhausted` propagates.
    max_pieces : int
        Most pieces.

    Returns
    -------
    tuple of (p, 3) float arrays
        The corners of each piece (read-only): for an orthogonal mesh its boxes' 8 corners, for a
        convex mesh its hull's corners, else the pieces of a binary space partition. Each is a
        valid ``convex_pieces`` entry of :func:`~assemblyplan.problem.spatial_part`.

    Raises
    ------
    ValueError
        One line: malformed arrays, a mesh that is not closed or encloses no volume (or is
        inward), a winding number other than 0 and 1, "the convex decomposition needs more
        than N pieces", or pieces whose volumes do not add up to the solid's (a self-check of
        every decomposition).

    Examples
    --------
    A square tube (a 3 x 3 x 1 block with a 1 x 1 hole) is orthogonal: four boxes.

    >>> outer = [[x, y] for x, y in [(0, 0), (3, 0), (3, 3), (0, 3)]]
    >>> inner = [[x, y] for x, y in [(1, 1), (2, 1), (2, 2), (1, 2)]]
    >>> ring = np.array(outer + inner, dtype=float)
    >>> V = np.vstack([np.column_stack([ring, np.zeros(8)]), np.column_stack([ring, np.ones(8)])])
    >>> F = []
    >>> for i in range(4):
    ...     o0, o1, i0, i1 = i, (i + 1) % 4, 4 + i, 4 + (i + 1) % 4
    ...     F += [[o0, i1, o1], [o0, i0, i1], [8 + o0, 8 + o1, 8 + i1], [8 + o0, 8 + i1, 8 + i0]]
    ...     F += [[o0, o1, 8 + o1], [o0, 8 + o1, 8 + o0], [i0, 8 + i1, i1], [i0, 8 + i0, 8 + i1]]
    >>> pieces = mesh_pieces(V, F)
    >>> len(pieces), sum(float(np.prod(np.ptp(p, axis=0))) for p in pieces)
    (4, 8.0)
    >>> mesh_pieces(V, F, max_pieces=3)
    Traceback (most recent call last):
    ...
    ValueError: the convex decomposition needs more than 3 pieces (max_pieces=3)
    >>> mesh_pieces(V, [f[::-1] for f in F])
    Traceback (most recent call last):
    ...
    ValueError: the mesh encloses no volume: its volume is -8 (are its faces oriented inward?)
    """
    V, F = _clean_mesh(vertices, faces)
    check_closed(F)
    if isinstance(max_pieces, bool) or not isinstance(max_pieces, int) or max_pieces < 1:
        raise ValueError(f"max_pieces must be a positive whole number; got {max_pieces!r}")
    six = _signed_volumes(V, F)
    volume = float(six.sum() / 6.0)
    size = _size(V)
    if not volume > tol.roundoff * float(np.abs(six).sum()) / 6.0 or size == 0:
        raise ValueError(
            f"the mesh encloses no volume: its volume is {volume:.6g} (are its faces oriented "
            "inward?)"
        )
    pieces: tuple[FloatArray, ...] | None = None
    if is_orthogonal(V, F, tol=tol):
        eps = tol.length * size
        cells = math.prod(len(_grid(V[:, k], eps)[0]) - 1 for k in range(3))
        if cells <= MAX_GRID_CELLS:
            boxes = orthogonal_boxes(V, F, tol=tol, budget=budget, max_pieces=max_pieces)
            pieces = tuple(_read_only(box_polytope(lo, hi).vertices) for lo, hi in boxes)
    if pieces is None and _is_convex(V[np.unique(F)], volume, tol):
        pieces = (_read_only(make_polytope(V[np.unique(F)], "the mesh", tol=tol).vertices),)
    if pieces is None:
        pieces = bsp_pieces(V, F, tol=tol, budget=budget, max_pieces=max_pieces)
    if len(pieces) > max_pieces:
        raise _too_many(max_pieces)
    _check_volume(V, F, pieces, volume, size, tol)
    return pieces


def _check_volume(
    V: FloatArray,
    F: IntArray,
    pieces: Sequence[FloatArray],
    volume: float,
    size: float,
    tol: Tolerance,
) -> None:
    """The pieces' volumes must add up to the solid's, up to slivers ``tol.length * size``
    thick over its surface (the cells the partition drops); else the decomposition failed."""
    total = sum(make_polytope(p, "a piece", tol=tol).volume for p in pieces)
    e1, e2 = V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]
    area = float(np.linalg.norm(np.cross(e1, e2), axis=1).sum() / 2)
    if abs(total - volume) > tol.length * size * area:
        raise ValueError(
            f"the convex pieces found have volume {total:.9g}, the solid {volume:.9g}: the "
            "decomposition failed (report this mesh)"
        )
