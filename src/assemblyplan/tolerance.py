"""The one tolerance object of assemblyplan.

Every numerical decision in the package (is this row zero, is this system rank deficient, does
this point satisfy its constraints, is this multiplier positive) reads its threshold from a
:class:`Tolerance`. Inputs are normalised first (every constraint row scaled to unit Euclidean
norm), so one set of values serves every model; the thresholds below are therefore relative to
unit rows and, where stated, to the size of the data.

Examples
--------
>>> from assemblyplan import Tolerance
>>> tol = Tolerance()
>>> tol.feasibility
1e-07
>>> Tolerance(feasibility=1e-9).feasibility
1e-09
>>> Tolerance(rank=-1.0)
Traceback (most recent call last):
...
ValueError: Tolerance.rank must be a positive finite number; got -1.0
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

__all__ = ["DEFAULT_TOLERANCE", "Tolerance"]


@dataclass(frozen=True, slots=True)
class Tolerance:
    """Thresholds for every numerical decision, documented field by field.

    Attributes
    ----------
    zero_row : float
        A constraint row whose Euclidean norm is at most ``zero_row`` (absolute) is the zero row
        ``0 . x >= b_i``. A row is a direction: however small, a nonzero row is a constraint
        (badly scaled rows are rescaled, not dropped), so only rows that are zero or underflow
        are removed.
    rank : float
        Relative singular-value cutoff of the rank-revealing step: a singular value ``s`` of the
        row-normalised system counts as zero when ``s <= rank * s_max``.
    feasibility : float
        Largest violation accepted when a point or a direction is checked against unit-norm rows:
        ``a_i . x >= b_i - feasibility - roundoff * |b_i|`` for points (absolute in normalised
        units plus the round-off of the row's own right-hand side, so rows elsewhere, such as
        those of a part far away, loosen nothing), ``a_i . u >= -feasibility`` for unit
        directions. A Farkas certificate must beat the same slacks summed over the rows it
        combines. A tenth of it is HiGHS' primal feasibility tolerance.
    dual : float
        Largest residual accepted in a multiplier certificate, relative to the size of the
        multipliers: ``|A^T z + A_eq^T w|_inf <= dual * (|z|_1 + |w|_1)`` on unit rows. A tenth
        of it is HiGHS' dual feasibility tolerance.
    ray : float
        The box LP ``max a*.x, A x >= 0, -1 <= x <= 1`` proves a ray only when its optimum exceeds
        ``ray`` (the optimum is 0 exactly when the cone holds no direction with ``a*.u > 0``),
        and only once the normalised candidate passes the direction check.
    positive : float
        Smallest entry accepted as strictly positive in a Stiemke certificate ``z`` scaled to
        ``max(z) = 1``; also the margin by which a Farkas certificate must prove emptiness.
    roundoff : float
        Relative round-off below which a computed quantity is exactly zero: velocity
        components snapped to 0, facets a point satisfies with equality, parallel unit normals,
        collinear segments, rows with equal coefficients.
    length : float
        Lengths in normalised units (the largest part has size 1) closer than this are equal:
        alignments of faces in the move search, snapped coordinates of floorgraph cells, unit
        norms of certificate directions, directions that satisfy a pair's cone.
    contact : float
        Relative penetration accepted as touching: an overlap area (depth) of two pieces at
        most ``contact`` times their size squared (size) is a contact, not an overlap. Shortcut
        segments keep a tenth of it as their margin.
    interior_margin : float
        D-node search (normalised units): a cell meets an obstacle's interior only when it
        reaches at least this deep into it, so cells that only touch an obstacle do not.
    angle : float
        Angles (radians) closer than this are equal (forbidden wedges of planar direction
        cones).
    integral : float
        Distance from the nearest integer below which a number read as a grid coordinate (in
        grid units) is that integer.
    group : float
        Relative difference below which two parts' escape velocities are equal (one group).
    gram_trust : float
        Relative pivot size below which the Gram-matrix solve of the rank step is not trusted
        and the SVD is used instead.
    render : float
        Pictures only: relative distance below which two facets are drawn as one face.
    label : float
        Pictures only: precision of label placement, relative to the part's size.
    relaxation : float
        Difference systems: smallest gain (absolute, in the variables' units) by which a
        Bellman-Ford step must lengthen a path to count when a positive cycle is searched, so
        that round-off on a zero-weight cycle does not keep relaxing it.
    """

    zero_row: float = 1e-200
    rank: float = 1e-9
    feasibility: float = 1e-7
    dual: float = 1e-7
    ray: float = 1e-9
    positive: float = 1e-9
    roundoff: float = 1e-12
    length: float = 1e-9
    contact: float = 1e-9
    interior_margin: float = 1e-6
    angle: float = 1e-10
    integral: float = 1e-6
    group: float = 1e-7
    gram_trust: float = 1e-6
    render: float = 1e-7
    label: float = 1e-3
    relaxation: float = 1e-15

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if not isinstance(value, int | float) or not math.isfinite(value) or value <= 0:
                raise ValueError(
                    f"Tolerance.{f.name} must be a positive finite number; got {value!r}"
                )


DEFAULT_TOLERANCE = Tolerance()
