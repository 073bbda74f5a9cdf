"""Closed triangle meshes as solids: validation, enclosed volume, generalised winding numbers.

A closed, consistently oriented triangle mesh is the boundary of a solid (``docs/design.md``,
"The house as it stands", "Meshes"). This module holds what every decomposition of such a solid
shares:

- :func:`clean_mesh` turns the caller's arrays into clean ``(n, 3)`` floats and ``(m, 3)``
  indices, with errors that name the array and the fault;
- :func:`check_closed`: every directed edge is matched by its reverse, as often as it is used
  (non-manifold edges included, as where two cubes of a voxel solid meet along an edge);
- :func:`mesh_volume` (and :func:`signed_volumes`, the per-face terms): the enclosed volume by
  the divergence theorem;
- :func:`winding_numbers`: the generalised winding number (Jacobson, Kavan and Sorkine-Hornung,
  "Robust inside-outside segmentation using generalized winding numbers", 2013), the sum of the
  triangles' signed solid angles (van Oosterom and Strackee, "The solid angle of a plane
  triangle", 1983) over ``4 pi``: 1 inside, 0 outside, 1/2 on a face.

Examples
--------
>>> from assemblyplan.geometry.winding import check_closed, mesh_volume, winding_numbers
>>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
>>> F = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]
>>> check_closed(F)
>>> round(mesh_volume(V, F), 12)
0.166666666667
>>> [round(float(w), 12) for w in winding_numbers(V, F, [[0.1, 0.1, 0.1], [1, 1, 1]])]
[1.0, 0.0]
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.budget import Budget

__all__ = [
    "BLOCK",
    "check_closed",
    "clean_mesh",
    "mesh_size",
    "mesh_volume",
    "signed_volumes",
    "winding_numbers",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

BLOCK = 2**18
"""Point-triangle pairs handled at once by :func:`winding_numbers` (about 40 floats each)."""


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


def clean_mesh(vertices: Any, faces: Any) -> tuple[FloatArray, IntArray]:
    """The mesh as a fresh ``(n, 3)`` float array and an ``(m, 3)`` index array.

    Parameters
    ----------
    vertices : (n, 3) array of numbers
    faces : (m, 3) array of whole numbers, ``0 <= index < n``

    Returns
    -------
    V : (n, 3) float array
        A copy (``-0.0`` made ``0.0``): the caller's array is never modified.
    F : (m, 3) intp array

    Raises
    ------
    ValueError
        Naming the array and what was wrong with it.

    Examples
    --------
    >>> V, F = clean_mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    >>> V.dtype, F.dtype == np.intp, F.shape
    (dtype('float64'), True, (1, 3))
    >>> clean_mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 3]])
    Traceback (most recent call last):
    ...
    ValueError: faces: vertex index 3 is out of range for 3 vertices
    >>> clean_mesh([[0, 0], [1, 0], [0, 1]], [[0, 1, 2]])
    Traceback (most recent call last):
    ...
    ValueError: vertices: expected an (n, 3) array of numbers; got shape (3, 2)
    """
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


def mesh_size(vertices: FloatArray) -> float:
    """The diagonal of the bounding box: the length that ``tol.length`` is relative to.

    Examples
    --------
    >>> mesh_size(np.array([[0.0, 0.0, 0.0], [3.0, 4.0, 0.0]]))
    5.0
    """
    return math.hypot(*np.ptp(vertices, axis=0).tolist())


def signed_volumes(V: FloatArray, F: IntArray) -> FloatArray:
    """Six times the signed volume of the tetrahedron from the bounding box centre to each face.

    Parameters
    ----------
    V : (n, 3) float array
    F : (m, 3) int array

    Returns
    -------
    (m,) float array
        Their sum is six times the enclosed volume (:func:`mesh_volume`); the centre keeps the
        terms small for a mesh far from the origin.

    Examples
    --------
    >>> V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    >>> six = signed_volumes(V, np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]))
    >>> six.tolist(), float(six.sum() / 6)
    ([0.5, 0.5, 0.5, -0.5], 0.16666666666666666)
    """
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
    V, F = clean_mesh(vertices, faces)
    return float(signed_volumes(V, F).sum() / 6.0)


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
    V, F = clean_mesh(vertices, faces)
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
            if budget is not None:
                budget.check()
    return np.asarray(out / (2 * math.pi))
