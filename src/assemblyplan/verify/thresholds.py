"""The verifier's thresholds, derived from the one :class:`~assemblyplan.tolerance.Tolerance`.

The verifier (DESIGN.md §6) decides three kinds of question numerically: is an overlap of two
parts a contact or a collision, do two waypoints agree, and is a computed direction or face
normal degenerate. :class:`VerifyTolerance` holds one threshold per question, in the
assembly's units, read from two fields of the Tolerance object:

- ``tol.contact`` (relative penetration accepted as touching) gives the largest overlap area
  (2D) or penetration depth (3D) of a pair of parts in one straight-line motion;
- ``tol.roundoff`` (relative round-off below which a quantity is zero) gives the largest
  difference between waypoints that must agree, and the cutoffs of the spatial kernel:
  coplanar hull triangles, cross products too short to be an axis, and the rounding of unit
  directions when duplicates are merged.

Examples
--------
>>> from assemblyplan.tolerance import Tolerance
>>> vt = VerifyTolerance.of(Tolerance(), scale=2.0)
>>> vt.area, vt.depth, vt.match, vt.decimals
(4e-09, 2e-09, 2e-12, 12)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["VerifyTolerance"]


@dataclass(frozen=True)
class VerifyTolerance:
    """The verifier's thresholds for one assembly (of size ``scale``).

    Attributes
    ----------
    area : float
        2D: largest overlap area of two parts in one straight-line motion that is still a
        contact, ``tol.contact * scale**2`` (in the assembly's units squared). Touching and
        sliding contact have zero area.
    depth : float
        3D: largest penetration depth of two convex pieces in one straight-line motion that is
        still a contact, ``tol.contact * scale``. Touching and sliding contact have depth 0;
        the projections the depth is computed from are exact up to rounding (about a
        ten-thousandth of a trillionth of the coordinates), so the default accepts contact in
        an assembly placed up to about a million times its size away from the origin, and
        rejects any penetration of more than a billionth of the assembly's size.
    match : float
        Largest coordinate difference between a child's first waypoint and its parent's last
        one (and between the root's first offsets, which must be one common offset: the input
        placement), ``tol.roundoff * scale``.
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

    area: float
    depth: float
    match: float
    coplanar: float
    axis_min: float
    decimals: int

    @staticmethod
    def of(tol: Tolerance = DEFAULT_TOLERANCE, scale: float = 1.0) -> VerifyTolerance:
        """The thresholds for an assembly whose bounding-box diagonal is ``scale``."""
        return VerifyTolerance(
            area=tol.contact * scale**2,
            depth=tol.contact * scale,
            match=tol.roundoff * scale,
            coplanar=tol.roundoff,
            axis_min=tol.roundoff,
            decimals=max(0, round(-math.log10(tol.roundoff))),
        )
