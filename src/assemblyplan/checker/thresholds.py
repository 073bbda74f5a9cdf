"""The verifier's thresholds, derived from the one :class:`~assemblyplan.tolerance.Tolerance`.

The verifier decides a few kinds of question numerically: is an overlap of two
parts a contact or a collision, do two waypoints agree, is a number too large for float
geometry, and is a computed direction or face normal degenerate. Every answer is **relative to
the parts involved, never to the whole assembly**: adding a part far away, translating the
assembly or scaling it changes no decision. The unit is a part's **size**, the
diagonal of its own bounding box (``size_i``); a pair of parts ``i, j`` is measured by
``s_ij = max(size_i, size_j)``. :class:`VerifyTolerance` holds the relative factors, read from
two fields of the Tolerance object, and turns them into thresholds for given parts:

- ``tol.contact`` (relative penetration accepted as touching): in one straight-line motion of
  two parts, an overlap area (2D) of at most ``tol.contact * size_i * size_j`` and a
  penetration depth (3D) of at most ``tol.contact * s_ij`` are contact, not collision. (A
  contact strip is at most as long as the smaller part and its round-off thickness grows with
  the larger one: hence the product in 2D.)
- ``tol.roundoff`` (relative round-off below which a quantity is zero):

  * two waypoints that must agree (a child's first against its parent's last, for each part;
    the root's first offsets against one common offset) may differ by
    ``tol.roundoff * (size + max(|x|, |y|))`` per coordinate (the part's size, and the
    relative round-off of the numbers themselves);
  * a waypoint coordinate of part ``i`` larger in magnitude than ``size_i / tol.roundoff``
    (``1e12`` times the part's size by default) is rejected: at that offset the part is
    round-off relative to its own position, so float geometry says nothing about it;
  * two groups of a node's escape whose velocities differ by at most ``tol.roundoff`` times
    the node's largest speed do not separate (their relative motion is round-off);
  * the cutoffs of the spatial kernel: coplanar hull triangles, cross products too short to
    be an axis, and the rounding of unit directions when duplicates are merged.

- Machine precision: the verifier computes each pair in the frame of one of its parts (its
  bounding-box centre at the origin), so the round-off of a pair's geometry is about
  ``eps * M`` where ``M`` is the largest magnitude entering the pair's relative position (the
  distance between the two parts' centres and their relative offsets at both ends of the
  step). :meth:`VerifyTolerance.roundoff_bound` is ``8 eps (M + size_i + size_j)``; when it
  exceeds the pair's contact depth and the two parts come that close, the step cannot be
  decided to the contact tolerance and is reported as a failure (with the default
  ``tol.contact``, relative positions up to about ``5e5`` times the pair's size are decided).
  The planar kernel also takes two triangles that penetrate by no more than this bound for
  touching (their overlap counts with its bound, the depth times the smaller diameter).

Examples
--------
>>> from assemblyplan.tolerance import Tolerance
>>> vt = VerifyTolerance.of(Tolerance())
>>> vt.contact, vt.roundoff, vt.decimals
(1e-09, 1e-12, 12)
>>> float(vt.area(2.0, 10.0)), float(vt.depth(2.0, 10.0))
(2e-08, 1e-08)
>>> vt.agree(np.array([1.0, 2.0]), np.array([1.0, 2.0 + 1e-13]), 1.0)
True
>>> vt.agree(np.array([1.0, 2.0]), np.array([1.0, 2.001]), 1.0)
False
>>> float(vt.reach(10.0))
10000000000000.0
>>> bool(vt.roundoff_bound(1e6, 1.0, 1.0) > vt.depth(1.0, 1.0))  # too far for unit parts
True
>>> bool(vt.roundoff_bound(10.0, 1.0, 1.0) > vt.depth(1.0, 1.0))
False
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TypeVar

import numpy as np
from numpy.typing import NDArray

from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["VerifyTolerance"]

FloatArray = NDArray[np.float64]
Size = TypeVar("Size", float, FloatArray)

EPS = float(np.finfo(np.float64).eps)
"""Machine epsilon of float64 (the spacing of floats at 1)."""

ROUNDOFF_FACTOR = 8.0
"""Operations whose round-off :meth:`VerifyTolerance.roundoff_bound` allows for (the relative
offset, the shift into the pair's frame, the vertices added to it, and the kernel's own
projections or intersections)."""


@dataclass(frozen=True)
class VerifyTolerance:
    """The verifier's relative thresholds; the absolute ones come from the parts' sizes.

    Attributes
    ----------
    contact : float
        ``tol.contact``: largest overlap, relative to the pair of parts (see :meth:`area`
        and :meth:`depth`), of two parts in one straight-line motion that is still a contact.
        Touching and sliding contact have zero area and depth.
    roundoff : float
        ``tol.roundoff``: relative round-off. Waypoints that must agree (:meth:`agree`), the
        largest waypoint coordinate of a part (:meth:`reach`), and the smallest relative
        difference of two groups' escape velocities that still separates them (relative to
        the node's largest speed).
    coplanar : float
        3D: ``|n1 x n2|`` of the unit normals of two adjacent hull triangles below which they
        are one face (the diagonal between them is not an edge), ``tol.roundoff``.
    axis_min : float
        3D: a cross product of two unit vectors shorter than this is no separating axis (the
        vectors are parallel), ``tol.roundoff``.
    decimals : int
        3D: unit face normals and edge directions are rounded to this many decimals when
        duplicates are merged, ``round(-log10(tol.roundoff))`` (keeping a near-duplicate only
        adds an axis).
    """

    contact: float
    roundoff: float
    coplanar: float
    axis_min: float
    decimals: int

    @staticmethod
    def of(tol: Tolerance = DEFAULT_TOLERANCE) -> VerifyTolerance:
        """The verifier's thresholds read from ``tol``."""
        return VerifyTolerance(
            contact=tol.contact,
            roundoff=tol.roundoff,
            coplanar=tol.roundoff,
            axis_min=tol.roundoff,
            decimals=max(0, round(-math.log10(tol.roundoff))),
        )

    def area(self, size_i: Size, size_j: Size) -> Size:
        """2D: largest overlap area of parts of sizes ``size_i`` and ``size_j`` in one
        straight-line motion that is a contact, ``contact * size_i * size_j``."""
        return self.contact * size_i * size_j

    def depth(self, size_i: Size, size_j: Size) -> Size:
        """3D: largest penetration depth of parts of sizes ``size_i`` and ``size_j`` in one
        straight-line motion that is a contact, ``contact * max(size_i, size_j)``."""
        return self.contact * np.maximum(size_i, size_j)

    def roundoff_bound(self, magnitude: Size, size_i: Size, size_j: Size) -> Size:
        """Bound on the round-off of a pair's geometry, ``8 eps (magnitude + size_i +
        size_j)``, where ``magnitude`` is the largest coordinate entering the pair's relative
        position (centre distance, relative offsets). A pair can be decided to the contact
        tolerance where this is at most :meth:`depth`."""
        return ROUNDOFF_FACTOR * EPS * (magnitude + size_i + size_j)

    def reach(self, size: Size) -> Size:
        """Largest magnitude of a waypoint coordinate of a part of this size,
        ``size / roundoff``: beyond it the part is round-off relative to its position."""
        return size / self.roundoff

    def agree(self, x: FloatArray, y: FloatArray, size: float) -> bool:
        """Whether two offsets of a part of this size are one:
        ``max |x - y| <= roundoff * (size + max(|x|, |y|))``."""
        big = max(float(np.abs(x).max(initial=0.0)), float(np.abs(y).max(initial=0.0)))
        return bool(np.abs(x - y).max(initial=0.0) <= self.roundoff * (size + big))

    def agree_rows(self, x: FloatArray, y: FloatArray, size: Size) -> NDArray[np.bool_]:
        """:meth:`agree` for every row of ``x`` and ``y`` (``(k, D)``, or one row broadcast)
        with the parts' sizes ``size`` (``(k,)``).

        Examples
        --------
        >>> vt = VerifyTolerance.of()
        >>> vt.agree_rows(np.array([[0.0, 1.0], [0.0, 1.1]]), np.array([[0.0, 1.0]]),
        ...               np.array([1.0, 1.0])).tolist()
        [True, False]
        """
        big = np.maximum(np.abs(x).max(axis=1, initial=0.0), np.abs(y).max(axis=1, initial=0.0))
        return np.abs(x - y).max(axis=1, initial=0.0) <= self.roundoff * (size + big)
