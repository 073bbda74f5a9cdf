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
        ``a_i . x >= b_i - feasibility * max(1, |b|_inf)`` for points,
        ``a_i . u >= -feasibility`` for unit directions. A tenth of it is HiGHS' primal
        feasibility tolerance.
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
    """

    zero_row: float = 1e-200
    rank: float = 1e-9
    feasibility: float = 1e-7
    dual: float = 1e-7
    ray: float = 1e-9
    positive: float = 1e-9

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if not isinstance(value, int | float) or not math.isfinite(value) or value <= 0:
                raise ValueError(
                    f"Tolerance.{f.name} must be a positive finite number; got {value!r}"
                )


DEFAULT_TOLERANCE = Tolerance()
