"""Exact box decomposition of an orthogonal closed mesh (``docs/design.md``, "The house as it
stands", "Meshes").

A mesh is orthogonal when every face is perpendicular to an axis (:func:`is_orthogonal`):
voxel-style solids, which may have non-manifold edges where two cubes of a part meet along an
edge. The distinct vertex coordinates along each axis make a grid (coordinates closer than
``tol.length`` times the size of the mesh are one); every grid cell is inside or outside,
decided by the winding number of its centre, computed exactly by counting the signed crossings
of a ray from the centre along ``+x`` with the faces perpendicular to ``x`` (in grid indices,
integer arithmetic, a point on a triangle's edge counted once by simulation of simplicity:
Edelsbrunner and Mücke, "Simulation of simplicity", 1990). The inside cells are merged greedily
into maximal boxes, trying every order of the three growth axes and keeping the fewest
(:func:`orthogonal_boxes`). A grid cell enclosed twice (overlapping shells) or a negative count
(an inward orientation) is refused.

Examples
--------
A 2 x 1 x 1 block of two voxels, each square of its surface two triangles, is one box:

>>> import numpy as np
>>> from assemblyplan.geometry.orthogonal_mesh import grid_shape, is_orthogonal, orthogonal_boxes
>>> V = np.array([[x, y, z] for x in (0, 1, 2) for y in (0, 1) for z in (0, 1)], float)
>>> quads = [[0, 1, 3, 2], [8, 10, 11, 9], [0, 4, 5, 1], [4, 8, 9, 5], [2, 3, 7, 6],
...          [6, 7, 11, 10], [0, 2, 6, 4], [4, 6, 10, 8], [1, 5, 7, 3], [5, 9, 11, 7]]
>>> F = [[a, b, c] for a, b, c, d in quads] + [[a, c, d] for a, b, c, d in quads]
>>> is_orthogonal(V, F), grid_shape(V)
(True, (2, 1, 1))
>>> [(lo.tolist(), hi.tolist()) for lo, hi in orthogonal_boxes(V, F)]
[([0.0, 0.0, 0.0], [2.0, 1.0, 1.0])]
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from itertools import permutations
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.budget import Budget
from assemblyplan.geometry.mesh_limits import MAX_PIECES, too_many_pieces
from assemblyplan.geometry.winding import clean_mesh, mesh_size
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = [
    "MAX_GRID_CELLS",
    "ORDERS_UP_TO",
    "grid_shape",
    "is_orthogonal",
    "orthogonal_boxes",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
BoolArray = NDArray[np.bool_]

MAX_GRID_CELLS = 4_000_000
"""Grid cells beyond which an orthogonal mesh is cut by the binary space partition instead."""
ORDERS_UP_TO = 100_000
"""Grids with at most this many inside cells try all six orders of growth axes, larger ones one."""


def _check(budget: Budget | None) -> None:
    if budget is not None:
        budget.check()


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
    V, F = clean_mesh(vertices, faces)
    return bool(np.all(_orthogonal_axis(V, F, tol) >= 0))


def _orthogonal_axis(V: FloatArray, F: IntArray, tol: Tolerance) -> IntArray:
    """Per face the axis it is perpendicular to (the first such), or -1."""
    eps = tol.length * mesh_size(V)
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


def grid_shape(vertices: Any, *, tol: Tolerance = DEFAULT_TOLERANCE) -> tuple[int, int, int]:
    """Cells of the grid of distinct vertex coordinates along each axis.

    Parameters
    ----------
    vertices : (n, 3) float array
    tol : Tolerance
        Coordinates closer than ``tol.length`` times the size of the point set (in a chain) are
        one grid coordinate.

    Returns
    -------
    tuple of 3 int
        The grid cells along ``x``, ``y`` and ``z`` (the distinct coordinates minus one); their
        product is what :func:`orthogonal_boxes` compares with ``max_cells``.

    Examples
    --------
    >>> grid_shape([[0, 0, 0], [1, 0, 0], [1, 2, 0], [3, 2, 1]])
    (2, 1, 1)
    """
    V = np.asarray(vertices, dtype=np.float64).reshape(-1, 3)
    eps = tol.length * mesh_size(V)
    nx, ny, nz = (len(_grid(V[:, k], eps)[0]) - 1 for k in range(3))
    return nx, ny, nz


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
        Closed and outward (:func:`~assemblyplan.geometry.winding.check_closed` is not repeated
        here); every face perpendicular to an axis (:func:`is_orthogonal`).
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
    >>> orthogonal_boxes([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], [[1, 2, 3]])
    Traceback (most recent call last):
    ...
    ValueError: the mesh is not orthogonal: face 0 is not perpendicular to an axis
    """
    V, F = clean_mesh(vertices, faces)
    axis = _orthogonal_axis(V, F, tol)
    if np.any(axis < 0):
        raise ValueError(
            f"the mesh is not orthogonal: face {int(np.argmax(axis < 0))} is not perpendicular "
            "to an axis"
        )
    eps = tol.length * mesh_size(V)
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
        raise too_many_pieces(max_pieces)
    out = []
    for lo, hi in best:
        a = np.array([coords[k][lo[k]] for k in range(3)])
        b = np.array([coords[k][hi[k]] for k in range(3)])
        a.setflags(write=False)
        b.setflags(write=False)
        out.append((a, b))
    return tuple(out)
