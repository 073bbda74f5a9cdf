"""The candidate-grid construction of maximal free boxes, a reference for the package's.

Every box whose sides lie on the obstacles' coordinates (or at infinity) is a candidate; it is
free when a prefix sum over the grid of open cells says it holds no obstacle interior, and
maximal when growing any side takes one in. Exhaustive and slow (the product of the candidate
ranges per axis), which is what a reference should be; this is the construction the package
used before its obstacle-by-obstacle splitting.
"""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.planners.floorgraph import merged_coordinates, merged_near
from assemblyplan.tolerance import DEFAULT_TOLERANCE

SNAP = DEFAULT_TOLERANCE.length

FloatArray = NDArray[np.float64]


def grid_free_boxes(lo: FloatArray, hi: FloatArray) -> list[tuple[FloatArray, FloatArray]]:
    """The maximal closed axis-parallel boxes meeting no interior of the boxes ``[lo, hi]``.

    Lower-dimensional ones count: between two obstacles that touch, the free space is a face
    (a peg fitting its hole moves along a line). Unbounded sides are ``-inf`` / ``inf``.

    Along each axis the grid alternates open intervals and the obstacles' coordinates:
    element ``0`` is ``(-inf, c_0)``, ``2t + 1`` the point ``c_t``, ``2t + 2`` the interval
    ``(c_t, c_t+1)``. A closed box starts and ends on points (or the unbounded ends).
    """
    m, D = lo.shape
    coords = [merged_coordinates(np.concatenate([lo[:, a], hi[:, a]]), SNAP) for a in range(D)]
    sizes = [2 * len(c) + 1 for c in coords]
    ranges = []
    for a, n in enumerate(sizes):
        # a maximal box stops below where an obstacle ends and above where one begins (or at
        # infinity): only those coordinates can bound it
        ends_here = np.isin(coords[a], merged_near(hi[:, a], coords[a], SNAP))
        starts_here = np.isin(coords[a], merged_near(lo[:, a], coords[a], SNAP))
        firsts = [0, *(2 * int(t) + 1 for t in np.flatnonzero(ends_here))]
        lasts = [*(2 * int(t) + 1 for t in np.flatnonzero(starts_here)), n - 1]
        ranges.append(
            np.array([(f, e) for f in firsts for e in lasts if f <= e and not (f == e == 0)])
        )
    occ = np.zeros(sizes, dtype=np.int64)
    for k in range(m):
        sl = tuple(
            slice(
                2 * int(np.searchsorted(coords[a], lo[k, a] - SNAP)) + 2,
                2 * int(np.searchsorted(coords[a], hi[k, a] - SNAP)) + 1,
            )
            for a in range(D)
        )
        occ[sl] = 1  # the elements strictly inside the obstacle
    P = np.zeros([n + 1 for n in sizes], dtype=np.int64)
    P[(slice(1, None),) * D] = occ
    for a in range(D):
        P = np.cumsum(P, axis=a)

    def box_sum(starts: list[NDArray[np.intp]], ends: list[NDArray[np.intp]]) -> NDArray[Any]:
        total = np.zeros(np.broadcast_shapes(*[s.shape for s in starts]), dtype=np.int64)
        for corner in itertools.product((0, 1), repeat=D):
            idx = tuple(ends[a] + 1 if corner[a] else starts[a] for a in range(D))
            sign = (-1) ** (D - sum(corner))
            total += sign * P[idx]
        return total

    grids = np.meshgrid(*[np.arange(len(r)) for r in ranges], indexing="ij")
    starts = [ranges[a][grids[a], 0] for a in range(D)]
    ends = [ranges[a][grids[a], 1] for a in range(D)]
    maximal = box_sum(starts, ends) == 0
    for a in range(D):
        last = sizes[a] - 1
        # growing the box means taking in the open interval next to a side (then its point)
        below = np.maximum(starts[a] - 1, 0)
        above = np.minimum(ends[a] + 1, last)
        for at_edge, slab in ((starts[a] == 0, below), (ends[a] == last, above)):
            s2 = [starts[b] if b != a else slab for b in range(D)]
            e2 = [ends[b] if b != a else slab for b in range(D)]
            maximal &= at_edge | (box_sum(s2, e2) > 0)
    out = []
    for flat in np.flatnonzero(maximal):
        idx = np.unravel_index(flat, maximal.shape)
        clo = np.empty(D)
        chi = np.empty(D)
        for a in range(D):
            f, e = ranges[a][idx[a]]
            clo[a] = -np.inf if f == 0 else coords[a][(f - 1) // 2]
            chi[a] = np.inf if e == sizes[a] - 1 else coords[a][(e - 1) // 2]
        out.append((clo, chi))
    return out
