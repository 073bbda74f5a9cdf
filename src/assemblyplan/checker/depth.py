"""The deepest instantaneous penetration of two convex pieces along a straight motion (§6).

With an overlap allowance ``eps`` a pair of parts may interpenetrate, so "the swept region
meets the other part" no longer decides a step: what counts is how deep a piece of one part is
inside a piece of the other at any instant of the motion. For convex pieces ``A`` (moving) and
``B`` that depth at relative offset ``y`` is the distance from ``y`` to the boundary of
``K = B (+) (-A)`` when ``y`` is inside, ``min_f (c_f - n_f . y)`` over the facets of ``K``
with unit normals (negative when ``y`` is outside). Along ``y(t) = y0 + t (y1 - y0)`` every
facet term is linear in ``t``, so the depth is the lower envelope of lines, concave in ``t``:
its maximum on ``[0, 1]`` lies at an end or where a rising line meets a falling one, and all of
those candidates are evaluated. ``K`` is built here from its vertices ``b - a`` (scipy's hull),
independently of the planners' obstacles.

Examples
--------
>>> import numpy as np
>>> from assemblyplan.checker.depth import deepest_along
>>> sq = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
>>> deepest_along((sq,), (sq,), np.array([-2.0, 0.0]), np.array([2.0, 0.0]))  # right through
1.0
>>> round(deepest_along((sq,), (sq,), np.array([0.0, 0.99]), np.array([0.0, 2.0])), 12)
0.01
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
from numpy.typing import NDArray

__all__ = ["deepest_along", "with_allowance"]

FloatArray = NDArray[np.float64]


def _facets(A: FloatArray, B: FloatArray) -> tuple[FloatArray, FloatArray]:
    """``K = B (+) (-A) = {y : N y <= c}`` with unit outward normals."""
    from scipy.spatial import ConvexHull

    pts = (B[:, None, :] - A[None, :, :]).reshape(-1, A.shape[1])
    eq = ConvexHull(pts).equations
    return eq[:, :-1], -eq[:, -1]


def _envelope_max(alpha: FloatArray, beta: FloatArray) -> float:
    """``max over t in [0, 1] of min_l (alpha_l + beta_l t)``."""
    cands = [np.zeros(1), np.ones(1)]
    up, down = beta > 0, beta < 0
    if up.any() and down.any():
        au, bu = alpha[up][:, None], beta[up][:, None]
        ad, bd = alpha[down][None, :], beta[down][None, :]
        t = ((ad - au) / (bu - bd)).ravel()
        cands.append(t[(t > 0) & (t < 1)])
    t = np.concatenate(cands)
    return float((alpha[None, :] + beta[None, :] * t[:, None]).min(axis=1).max())


def deepest_along(
    pieces_i: Sequence[FloatArray],
    pieces_j: Sequence[FloatArray],
    y0: FloatArray,
    y1: FloatArray,
) -> float:
    """The largest depth by which a piece of ``pieces_i``, moving from offset ``y0`` to
    ``y1`` relative to ``pieces_j``, is ever inside a piece of ``pieces_j`` (``-inf`` when no
    pair's boxes meet; 0 or less: never more than touching).

    Parameters
    ----------
    pieces_i, pieces_j : sequences of (m, D) float arrays
        Convex pieces (their corners), in one frame.
    y0, y1 : (D,) float arrays
        Offset of the first part at the start and at the end of the motion.
    """
    deepest = -np.inf
    lo_t, hi_t = np.minimum(y0, y1), np.maximum(y0, y1)
    v = y1 - y0
    for A in pieces_i:
        a_lo, a_hi = A.min(axis=0), A.max(axis=0)
        for B in pieces_j:
            if np.any(a_lo + lo_t >= B.max(axis=0)) or np.any(a_hi + hi_t <= B.min(axis=0)):
                continue  # the swept box misses B: apart all along
            N, c = _facets(A, B)
            deepest = max(deepest, _envelope_max(c - N @ y0, -(N @ v)))
    return float(deepest)


Collisions = list[tuple[int, float]]


def with_allowance(
    exact: Callable[[NDArray[np.intp]], Collisions],
    pi: NDArray[np.intp],
    pj: NDArray[np.intp],
    r0: FloatArray,
    r1: FloatArray,
    centre: FloatArray,
    pieces: Sequence[Sequence[FloatArray]],
    limit: FloatArray,
    allowed: FloatArray,
) -> Collisions:
    """The collisions of a step when some pairs have an overlap allowance (paper §6).

    Pairs ``p`` with ``allowed[p] > 0`` collide when a piece of part ``pi[p]`` (moving from
    offset ``r0[p]`` to ``r1[p]`` relative to part ``pj[p]``; parts placed by ``centre``,
    ``pieces`` relative to it) is ever deeper inside a piece of ``pj[p]`` than
    ``limit[p] + allowed[p]``: the deepest instant counts, not the swept region. The other
    pairs are decided by ``exact(rows)`` (the kernel's own test on those rows, returning
    their positions among ``rows``). Sorted by pair, with the depth or the kernel's measure.
    """
    out: Collisions = []
    by_depth = allowed > 0
    for p in np.flatnonzero(by_depth).tolist():
        i, j = int(pi[p]), int(pj[p])
        shift = centre[i] - centre[j]
        deepest = deepest_along(pieces[i], pieces[j], r0[p] + shift, r1[p] + shift)
        if deepest > limit[p] + allowed[p]:
            out.append((int(p), deepest))
    rest = np.flatnonzero(~by_depth)
    return sorted(out + [(int(rest[q]), a) for q, a in exact(rest)])
