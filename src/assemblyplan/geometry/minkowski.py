"""Pairwise configuration-space obstacles of convex pieces (paper §4.1).

For convex pieces ``A`` (of part ``i``) and ``B`` (of part ``j``), the interiors of ``A + p_i``
and ``B + p_j`` meet exactly when ``p_i - p_j`` lies in the interior of the convex obstacle
``K = B (+) (-A)``, the convex hull of the vertex differences ``b - a``. ``CO_ij`` is the union
of these, and ``CO_ji = -CO_ij``.

Examples
--------
>>> import numpy as np
>>> from assemblyplan.geometry.minkowski import minkowski_difference
>>> A = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
>>> minkowski_difference(A, A + [2.0, 0.0]).tolist()
[[1.0, -1.0], [3.0, -1.0], [3.0, 1.0], [1.0, 1.0]]
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["convex_hull_2d", "minkowski_difference"]

FloatArray = NDArray[np.float64]


def convex_hull_2d(points: FloatArray) -> FloatArray:
    """Convex hull of planar points, ccw, no collinear vertices, starting at the least point.

    Andrew's monotone chain; exact on the given floats up to the sign of cross products.

    Examples
    --------
    >>> import numpy as np
    >>> convex_hull_2d(np.array([[0, 0], [2, 0], [1, 0], [1, 1], [0.5, 0.2]])).tolist()
    [[0.0, 0.0], [2.0, 0.0], [1.0, 1.0]]
    """
    pts = np.unique(np.asarray(points, dtype=np.float64), axis=0)  # sorted lexicographically
    if len(pts) < 3:
        return pts

    def half(seq: FloatArray) -> list[FloatArray]:
        chain: list[FloatArray] = []
        for p in seq:
            while len(chain) >= 2:
                o, a = chain[-2], chain[-1]
                if (a[0] - o[0]) * (p[1] - o[1]) - (a[1] - o[1]) * (p[0] - o[0]) > 0:
                    break
                chain.pop()
            chain.append(p)
        return chain

    lower, upper = half(pts), half(pts[::-1])
    hull = np.array(lower[:-1] + upper[:-1])
    hull.setflags(write=False)
    return hull


def minkowski_difference(A: FloatArray, B: FloatArray) -> FloatArray:
    """The obstacle ``B (+) (-A)`` of two convex pieces: ccw vertices of ``hull{b - a}``.

    Parameters
    ----------
    A : (m, 2) float array
        Piece of the moving part ``i``.
    B : (k, 2) float array
        Piece of part ``j``.

    Returns
    -------
    (h, 2) float array
        ``p_i - p_j`` in its interior means the pieces' interiors overlap.
    """
    diffs = (B[None, :, :] - A[:, None, :]).reshape(-1, 2)
    return convex_hull_2d(diffs)
