"""Coplanar planes: planes whose unit normals and offsets agree within the tolerance, grouped.

The faces of a mesh that lie in one plane, in either orientation, split a binary space
partition once (:mod:`~assemblyplan.geometry.bsp`), and the triangles of a hull's facet are one
facet. A plane ``n . x = c`` is the point ``(n, c / size)`` of R^4, and so is its negative
``(-n, -c / size)``; two planes are linked when some two of their points are within
``2 tol.length`` of each other (Euclidean), and the groups are the connected components of the
links (chains of near planes are one group).

Pairwise comparison is quadratic in a group's size (a mesh's flat cap may have thousands of
triangles in one plane), so the points are hashed into a uniform grid (spatial hashing: Teschner
et al., "Optimized spatial hashing for collision detection of deformable objects", 2003) whose
cells are a third of the linking distance wide: the points of one cell are linked, and only
cells at most :data:`NEAR_CELLS` apart along every coordinate are compared point by point. The
groups are the same as from all pairs.

Examples
--------
>>> import numpy as np
>>> from assemblyplan.geometry.coplanar import group_planes
>>> n = np.array([[0, 0, 1], [0, 0, 1], [0, 0, -1], [0, 0, 1], [1, 0, 0]], dtype=float)
>>> c = np.array([0.0, 1e-10, 0.0, 0.5, 0.0])
>>> label, rep = group_planes(n, c, np.array([1.0, 3.0, 1.0, 1.0, 1.0]))
>>> label.tolist(), rep.tolist()  # z = 0 three times (once reversed); z = 0.5; x = 0
([0, 0, 0, 1, 2], [1, 3, 4])
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["NEAR_CELLS", "group_planes"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

NEAR_CELLS = 3
"""Grid cells are a third of the linking distance wide: linked planes lie in cells at most this
many apart along every coordinate."""


def group_planes(
    normals: FloatArray,
    offsets: FloatArray,
    weight: FloatArray,
    size: float = 1.0,
    *,
    tol: Tolerance = DEFAULT_TOLERANCE,
) -> tuple[IntArray, IntArray]:
    """Group the planes ``normals @ x = offsets`` that agree within the tolerance.

    Parameters
    ----------
    normals : (k, 3) float array
        Unit normals.
    offsets : (k,) float array
    weight : (k,) float array
        Picks each group's representative (the heaviest plane).
    size : float
        The length offsets are relative to (a mesh's size).
    tol : Tolerance
        Planes are linked when their unit normals and relative offsets, in either orientation,
        are within ``2 tol.length`` (as one point of R^4); groups are linked in chains.

    Returns
    -------
    label : (k,) int array
        A group per plane, numbered in the order of the groups' first planes.
    rep : (g,) int array
        Per group its heaviest plane, the first of equal weight.

    Examples
    --------
    Planes ``1.5 tol.length`` apart are linked, so a chain of them is one group; ``2.5`` apart
    are not:

    >>> n = np.tile([[0.0, 0.0, 1.0]], (4, 1))
    >>> group_planes(n, np.array([0.0, 1.5e-9, 3e-9, 5.5e-9]), np.ones(4))[0].tolist()
    [0, 0, 0, 1]
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    k = len(normals)
    key = np.column_stack([normals, offsets / size])
    pts = np.vstack([key, -key])
    r = 2 * tol.length
    grid = np.floor(pts / (r / NEAR_CELLS)).astype(np.int64)
    cells, cell_of = np.unique(grid, axis=0, return_inverse=True)
    cell_of = cell_of.ravel()
    rows = [cell_of[:k]]  # a plane and its negative are one plane
    cols = [cell_of[k:]]
    near = cKDTree(cells.astype(np.float64)).query_pairs(
        NEAR_CELLS, p=np.inf, output_type="ndarray"
    )
    if len(near):
        order = np.argsort(cell_of, kind="stable")
        bounds = np.searchsorted(cell_of[order], np.arange(len(cells) + 1))
        linked = []
        for a, b in near.tolist():
            A = pts[order[bounds[a] : bounds[a + 1]]]
            B = pts[order[bounds[b] : bounds[b + 1]]]
            if np.any(cKDTree(B).query_ball_point(A, r, return_length=True) > 0):
                linked.append((a, b))
        if linked:
            pairs = np.array(linked, dtype=np.intp)
            rows.append(pairs[:, 0])
            cols.append(pairs[:, 1])
    row, col = np.concatenate(rows), np.concatenate(cols)
    graph = coo_matrix((np.ones(len(row)), (row, col)), shape=(len(cells), len(cells)))
    _, component = connected_components(graph, directed=False)
    raw = component[cell_of[:k]]
    _, first, inverse = np.unique(raw, return_index=True, return_inverse=True)
    rank = np.empty(len(first), dtype=np.intp)
    rank[np.argsort(first)] = np.arange(len(first))
    label = rank[inverse.ravel()]
    order = np.lexsort((np.arange(k), -weight))
    rep = np.full(len(first), -1, dtype=np.intp)
    rep[label[order[::-1]]] = order[::-1]  # the last write wins: the heaviest, then the first
    return label, rep
