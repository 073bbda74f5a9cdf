"""Pairwise configuration-space obstacles of convex pieces as half-spaces, in 2D and 3D.

Paper §4.1 and §4.3.1. For a convex piece ``A`` of part ``i`` and a convex piece
``B`` of part ``j``, the interiors of ``A + p_i`` and ``B + p_j`` meet exactly when
``p_i - p_j`` lies in the interior of the convex obstacle

    ``K = B (+) (-A) = hull{b - a : a vertex of A, b vertex of B}``,

written here as ``{x : N x <= c}`` with unit normals and coplanar facets merged. ``p_i - p_j``
outside the interior of ``K`` (the pieces do not overlap; touching is allowed) is the
disjunction over facets ``f`` of ``n_f . (p_i - p_j) >= c_f``: each disjunct is one half-space,
a row with ``2 D`` nonzeros once embedded in the assembly configuration space. Swapping the
pieces negates the obstacle: ``K(B, A) = -K(A, B)`` (the paper's ``CO_ji = -CO_ij``).

In 2D the obstacle is the ring of :func:`~assemblyplan.geometry.minkowski.minkowski_difference`
with its edge normals; in 3D it is the qhull hull of the vertex differences through
:func:`~assemblyplan.geometry.polytope.make_polytope`.

Examples
--------
Two unit cubes give the 2 x 2 x 2 cube around the origin: they overlap when ``|x|_inf < 1``.

>>> import numpy as np
>>> from assemblyplan.geometry.obstacles import obstacle_halfspaces
>>> cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float)
>>> N, c = obstacle_halfspaces(cube, cube)
>>> N.astype(int).tolist()
[[-1, 0, 0], [0, -1, 0], [0, 0, -1], [0, 0, 1], [0, 1, 0], [1, 0, 0]]
>>> c.tolist()
[1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
>>> bool(np.all(N @ [0.5, 0.0, 0.0] < c)), bool(np.all(N @ [1.0, 0.2, 0.0] < c))
(True, False)
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.geometry.minkowski import minkowski_difference
from assemblyplan.geometry.polytope import ConvexPolytope, make_polytope, polytope_halfspaces
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = [
    "as_box",
    "box_obstacle",
    "obstacle_halfspaces",
    "obstacle_polytope",
    "obstacle_vertices",
]

FloatArray = NDArray[np.float64]


def _vertices(piece: ConvexPolytope | Any, what: str) -> FloatArray:
    if isinstance(piece, ConvexPolytope):
        return np.asarray(piece.vertices)
    pts = np.asarray(piece, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] not in (2, 3) or len(pts) == 0:
        raise ValueError(f"{what} must be an (m, 2) or (m, 3) vertex array; got shape {pts.shape}")
    return pts


def obstacle_polytope(
    A: ConvexPolytope | Any, B: ConvexPolytope | Any, *, tol: Tolerance = DEFAULT_TOLERANCE
) -> ConvexPolytope:
    """The obstacle ``K = B (+) (-A)`` of two convex pieces as a :class:`ConvexPolytope`.

    Parameters
    ----------
    A : ConvexPolytope or (m, D) float array
        Piece of part ``i`` (its vertices, or any points whose hull it is).
    B : ConvexPolytope or (k, D) float array
        Piece of part ``j``, same dimension D = 2 or 3.
    tol : Tolerance
        Passed to :func:`~assemblyplan.geometry.polytope.make_polytope` (``tol.length`` merges
        coplanar facets).

    Returns
    -------
    ConvexPolytope
        ``p_i - p_j`` in its interior means the pieces' interiors overlap.

    Raises
    ------
    ValueError
        Different dimensions, or degenerate pieces (the obstacle of two full-dimensional pieces
        is full-dimensional).

    Examples
    --------
    >>> import numpy as np
    >>> sq = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    >>> obstacle_polytope(sq, sq + [2.0, 0.0]).vertices.tolist()
    [[1.0, -1.0], [3.0, -1.0], [3.0, 1.0], [1.0, 1.0]]
    """
    a, b = _vertices(A, "A"), _vertices(B, "B")
    if a.shape[1] != b.shape[1]:
        raise ValueError(f"pieces of different dimension: {a.shape[1]} and {b.shape[1]}")
    if a.shape[1] == 2:
        return make_polytope(minkowski_difference(a, b), "obstacle", tol=tol)
    diffs = (b[None, :, :] - a[:, None, :]).reshape(-1, 3)
    return make_polytope(diffs, "obstacle", tol=tol)


def obstacle_halfspaces(
    A: ConvexPolytope | Any, B: ConvexPolytope | Any, *, tol: Tolerance = DEFAULT_TOLERANCE
) -> tuple[FloatArray, FloatArray]:
    """The obstacle ``K = B (+) (-A)`` as half-spaces ``{x : N x <= c}``.

    Parameters
    ----------
    A : ConvexPolytope or (m, D) float array
        Piece of part ``i``.
    B : ConvexPolytope or (k, D) float array
        Piece of part ``j``.
    tol : Tolerance
        As in :func:`obstacle_polytope`.

    Returns
    -------
    N : (f, D) float array
        Unit outward normals, one per facet (coplanar facets merged); read-only.
    c : (f,) float array
        Offsets. ``N (p_i - p_j) < c`` in every row means the translated pieces overlap;
        the pieces are apart or touch iff ``n_f . (p_i - p_j) >= c_f`` for some facet ``f``.

    Examples
    --------
    A unit square ``A`` left of the square ``B`` (touching along ``x = 1``): the obstacle is
    ``[0, 2] x [-1, 1]``, and ``p_i - p_j = 0`` lies on its facet ``-x <= 0``.

    >>> import numpy as np
    >>> A = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    >>> N, c = obstacle_halfspaces(A, A + [1.0, 0.0])
    >>> N.tolist(), c.tolist()
    ([[0.0, -1.0], [1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]], [1.0, 2.0, 1.0, 0.0])
    """
    a, b = _vertices(A, "A"), _vertices(B, "B")
    if a.shape[1] != 3 or b.shape[1] != 3:
        K = obstacle_polytope(A, B, tol=tol)
        return K.normals, K.offsets
    diffs = (b[None, :, :] - a[:, None, :]).reshape(-1, 3)
    return polytope_halfspaces(diffs, "obstacle", tol=tol)  # the facets of obstacle_polytope


def obstacle_vertices(
    A: ConvexPolytope | Any, B: ConvexPolytope | Any, *, tol: Tolerance = DEFAULT_TOLERANCE
) -> FloatArray:
    """The vertices of ``K = B (+) (-A)`` (2D: ccw ring as in ``minkowski_difference``).

    Examples
    --------
    >>> import numpy as np
    >>> tet = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    >>> len(obstacle_vertices(tet, tet))  # the cuboctahedron
    12
    """
    return obstacle_polytope(A, B, tol=tol).vertices


def as_box(vertices: Any) -> tuple[FloatArray, FloatArray] | None:
    """``(lo, hi)`` when the points are exactly the ``2^D`` corners of an axis-aligned box.

    Examples
    --------
    >>> import numpy as np
    >>> lo, hi = as_box(np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]]))
    >>> lo.tolist(), hi.tolist()
    ([0.0, 0.0], [2.0, 1.0])
    >>> print(as_box(np.array([[0.0, 0.0], [2.0, 0.0], [0.0, 1.0]])))
    None
    """
    pts = np.asarray(vertices, dtype=np.float64)
    D = pts.shape[1]
    if len(pts) != 2**D:
        return None
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    if (hi <= lo).any():
        return None
    at_lo, at_hi = pts == lo, pts == hi
    if not (at_lo | at_hi).all():
        return None
    codes = {tuple(row) for row in at_hi.tolist()}
    if len(codes) != 2**D:
        return None
    return lo, hi


def box_obstacle(
    a: tuple[FloatArray, FloatArray], b: tuple[FloatArray, FloatArray]
) -> tuple[FloatArray, FloatArray]:
    """:func:`obstacle_halfspaces` of two axis-aligned boxes, without a hull.

    ``K = B (+) (-A) = [lo_B - hi_A, hi_B - lo_A]``; its facets are ``+e_1, -e_1, +e_2, ...``.

    Examples
    --------
    >>> import numpy as np
    >>> unit = (np.zeros(2), np.ones(2))
    >>> N, c = box_obstacle(unit, (np.array([1.0, 0.0]), np.array([2.0, 1.0])))
    >>> N.tolist(), c.tolist()
    ([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]], [2.0, 0.0, 1.0, 1.0])
    """
    (alo, ahi), (blo, bhi) = a, b
    D = len(alo)
    N = np.zeros((2 * D, D))
    idx = np.arange(D)
    N[2 * idx, idx] = 1.0
    N[2 * idx + 1, idx] = -1.0
    c = np.empty(2 * D)
    c[0::2] = bhi - alo
    c[1::2] = ahi - blo
    N.setflags(write=False)
    c.setflags(write=False)
    return N, c
