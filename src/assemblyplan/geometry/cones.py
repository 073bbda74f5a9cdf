"""Planar sets of separating directions as unions of convex cones (paper §4.2.1, Fig. 2).

For a pair of parts ``(i, j)`` and a relative velocity ``v = v_i - v_j``, part ``i`` translating
along the ray ``{t v : t >= 0}`` relative to ``j`` never overlaps ``j`` iff the ray avoids every
open convex obstacle ``int K`` (:mod:`assemblyplan.geometry.minkowski`). The ray meets ``int K``
exactly when ``v`` lies in the interior of the cone over ``K`` seen from the origin: an open
wedge narrower than a half-plane when ``K`` is away from the origin (the parts do not touch),
an open half-plane when the origin is on an edge of ``K`` (face contact), and an open wedge when
it is a vertex of ``K``. The allowed directions are the complement of the union of these open
wedges on the circle: a union of closed arcs, each of which is one convex cone (an arc of at
most 180 degrees: two half-planes, one half-plane, or a single ray) or the union of two
half-planes (an arc wider than 180 degrees, the paper's ``C1 OR C2`` of a separated pair).

Angles are compared with the tolerance ``tol.angle`` (:class:`~assemblyplan.tolerance.Tolerance`):
two wedges whose ends coincide within it leave their common boundary ray allowed (sliding
contact), never a false "blocked".

Examples
--------
A block resting on a floor: it may move in the closed upper half-plane.

>>> import numpy as np
>>> from assemblyplan.geometry.cones import pair_directions
>>> floor = [np.array([[0.0, -1.0], [4.0, -1.0], [4.0, 0.0], [0.0, 0.0]])]
>>> block = [np.array([[1.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 1.0]])]
>>> d = pair_directions(block, floor)
>>> len(d.arcs), round(d.arcs[0][1] - d.arcs[0][0], 9) == round(np.pi, 9)
(1, True)
>>> [(np.round(r, 9) + 0.0).tolist() for r in d.cones]
[[[0.0, 1.0]]]
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from assemblyplan.geometry.minkowski import minkowski_difference
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["PairDirections", "allowed_arcs", "arc_cones", "forbidden_wedge", "pair_directions"]

FloatArray = NDArray[np.float64]
TWO_PI = 2.0 * math.pi


class OverlapError(ValueError):
    """The origin lies inside an obstacle: the two parts overlap in the initial placement."""


def forbidden_wedge(K: FloatArray, tol: Tolerance = DEFAULT_TOLERANCE) -> tuple[float, float]:
    """The open wedge ``(start, start + width)`` of directions whose ray enters ``int K``.

    Parameters
    ----------
    K : (m, 2) float array
        Convex obstacle, ccw.
    tol : Tolerance
        Vertices closer than ``tol.roundoff * size(K)`` to the origin count as the origin (and
        the origin is inside ``K`` only when it is that far inside every edge); a wedge wider
        than a half-plane by at most ``tol.contact`` (radians) is a contact, not an overlap.

    Returns
    -------
    (start, width)
        ``start`` in ``[0, 2 pi)``, ``width`` in ``(0, pi]``.

    Raises
    ------
    OverlapError
        When the origin is inside ``K`` (the pieces overlap).

    Examples
    --------
    >>> import numpy as np
    >>> s, w = forbidden_wedge(np.array([[1.0, -1.0], [3.0, -1.0], [3.0, 1.0], [1.0, 1.0]]))
    >>> round(s, 6), round(w, 6)  # from -45 to +45 degrees
    (5.497787, 1.570796)
    """
    size = float(np.abs(K).max()) or 1.0
    centre = K.mean(axis=0)
    # origin inside? (strictly on the inner side of every edge by more than tol)
    edges = np.roll(K, -1, axis=0) - K
    cross = edges[:, 0] * (0.0 - K[:, 1]) - edges[:, 1] * (0.0 - K[:, 0])
    lengths = np.linalg.norm(edges, axis=1)
    if np.all(cross > tol.roundoff * size * lengths):
        raise OverlapError("the origin is inside the obstacle")
    ref = math.atan2(centre[1], centre[0])
    far = np.linalg.norm(K, axis=1) > tol.roundoff * size
    pts = K[far]
    rel = np.arctan2(pts[:, 1], pts[:, 0]) - ref
    rel = (rel + math.pi) % TWO_PI - math.pi
    lo, hi = float(rel.min()), float(rel.max())
    width = hi - lo
    if width > math.pi + tol.contact:
        raise OverlapError("the origin is inside the obstacle")
    return (ref + lo) % TWO_PI, min(width, math.pi)


@dataclass(frozen=True, eq=False)
class PairDirections:
    """Allowed relative velocities ``v = v_i - v_j`` of one pair of parts.

    Attributes
    ----------
    arcs : tuple of (start, end)
        Closed allowed arcs of directions, ccw from ``start`` to ``end`` (``end >= start``,
        angles in radians, ``end - start < 2 pi``); empty when only ``v = 0`` is allowed.
    free : bool
        No direction is forbidden (no obstacle at all).
    cones : tuple of (r, 2) float arrays
        The allowed set as a disjunction of convex cones ``{v : R v >= 0}`` (together with
        ``v = 0``); empty when ``free`` or when only ``v = 0`` is allowed.
    separated : bool
        The parts' convex hulls are disjoint: the paper's "separated pair" (Fig. 2b).
    """

    arcs: tuple[tuple[float, float], ...]
    free: bool
    cones: tuple[FloatArray, ...]
    separated: bool

    @property
    def blocked(self) -> bool:
        """Only ``v = 0`` is allowed: the parts cannot move relative to each other at all."""
        return not self.free and not self.arcs

    @property
    def convex(self) -> bool:
        """The allowed set is one convex cone (or everything, or ``{0}``)."""
        return self.free or len(self.cones) <= 1


def _unit(theta: float) -> FloatArray:
    return np.array([math.cos(theta), math.sin(theta)])


def _left(theta: float) -> FloatArray:
    """Row ``n`` with ``n.v >= 0`` iff ``v`` is counter-clockwise of direction ``theta``."""
    return np.array([-math.sin(theta), math.cos(theta)])


def arc_cones(start: float, end: float, tol: Tolerance = DEFAULT_TOLERANCE) -> list[FloatArray]:
    """Convex cones ``{v : R v >= 0}`` whose union is the closed arc from ``start`` to ``end``.

    Arcs within ``tol.angle`` of 0 or 180 degrees are a ray or a half-plane.
    """
    width = end - start
    if width <= tol.angle:  # a single ray
        n = _left(start)
        return [np.array([n, -n, _unit(start)])]
    if abs(width - math.pi) <= tol.angle:  # a half-plane
        return [np.array([_left(start)])]
    if width < math.pi:
        return [np.array([_left(start), -_left(end)])]
    return [np.array([_left(start)]), np.array([-_left(end)])]


def allowed_arcs(
    wedges: list[tuple[float, float]], tol: Tolerance = DEFAULT_TOLERANCE
) -> list[tuple[float, float]]:
    """Complement on the circle of a union of open wedges ``(start, width)``.

    Wedge ends within ``tol.angle`` of each other coincide.
    """
    eps = tol.angle
    if not wedges:
        return []
    ws = sorted(wedges)
    # merge into blocks of covered angle, on the unrolled line
    blocks: list[list[float]] = []
    for s, w in ws:
        e = s + w
        if blocks and s < blocks[-1][1] - eps:
            blocks[-1][1] = max(blocks[-1][1], e)
        else:
            blocks.append([s, e])
    # wrap-around: the first blocks may be covered by the last block's end past 2 pi
    while len(blocks) > 1 and blocks[0][0] + TWO_PI < blocks[-1][1] - eps:
        first = blocks.pop(0)
        blocks[-1][1] = max(blocks[-1][1], first[1] + TWO_PI)
    if len(blocks) == 1 and blocks[0][1] - blocks[0][0] >= TWO_PI - eps:
        s, e = blocks[0]
        if e - s > TWO_PI + eps:
            return []  # everything covered with overlap: no direction left
        return [(e % TWO_PI, e % TWO_PI)]  # ends meet: one ray survives
    arcs = []
    for k, (_, e) in enumerate(blocks):
        nxt = blocks[(k + 1) % len(blocks)][0] + (TWO_PI if k + 1 == len(blocks) else 0.0)
        gap_start, gap_end = e, max(nxt, e)
        base = gap_start % TWO_PI
        arcs.append((base, base + (gap_end - gap_start)))
    return arcs


def pair_directions(
    pieces_i: Sequence[FloatArray],
    pieces_j: Sequence[FloatArray],
    *,
    separated: bool = False,
    tol: Tolerance = DEFAULT_TOLERANCE,
) -> PairDirections:
    """Allowed relative velocities of part ``i`` (pieces ``pieces_i``) against part ``j``.

    Parameters
    ----------
    pieces_i, pieces_j : sequences of (m, 2) float arrays
        Convex pieces of the two parts in their current placement.
    separated : bool
        Recorded in the result (computed by the caller from the convex hulls).
    tol : Tolerance
        ``tol.roundoff`` and ``tol.contact`` for :func:`forbidden_wedge`, ``tol.angle`` for
        coinciding wedge ends.

    Returns
    -------
    PairDirections

    Raises
    ------
    OverlapError
        When two pieces overlap.
    """
    wedges = []
    for A in pieces_i:
        for B in pieces_j:
            wedges.append(forbidden_wedge(minkowski_difference(A, B), tol))
    if not wedges:
        return PairDirections((), True, (), separated)
    arcs = allowed_arcs(wedges, tol)
    cones: list[FloatArray] = []
    for s, e in arcs:
        for c in arc_cones(s, e, tol):
            c.setflags(write=False)
            cones.append(c)
    return PairDirections(tuple(arcs), False, tuple(cones), separated)
