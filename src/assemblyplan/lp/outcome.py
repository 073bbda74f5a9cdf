"""Results of the unboundedness test: status, certificates, statistics (paper §3).

Examples
--------
>>> from assemblyplan.lp.outcome import UStatus
>>> [s.value for s in UStatus]
['unbounded', 'bounded', 'empty', 'numerical', 'unknown']
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "TIME_LIMIT",
    "BoundedCertificate",
    "EmptyCertificate",
    "HomogeneousOutcome",
    "UStatus",
    "UnboundednessResult",
    "UnboundednessStats",
]

FloatArray = NDArray[np.float64]

TIME_LIMIT = "time_limit"
"""``UnboundednessStats.decided_by`` of a test stopped by its time limit."""


class UStatus(Enum):
    """Verdict of the unboundedness test."""

    UNBOUNDED = "unbounded"
    """The cell contains a ray; ``direction`` is a checked unit direction."""
    BOUNDED = "bounded"
    """The cell contains no ray; ``certificate`` is a checked :class:`BoundedCertificate`."""
    EMPTY = "empty"
    """``b`` was given and the cell is empty; ``certificate`` is an :class:`EmptyCertificate`."""
    NUMERICAL = "numerical"
    """Every formulation tried failed or gave an answer whose certificate did not check."""
    UNKNOWN = "unknown"
    """A budget ran out before a decision: ``max_feasibility_tests``, or the time limit
    (then ``stats.decided_by`` is ``"time_limit"``)."""


@dataclass(frozen=True, slots=True)
class BoundedCertificate:
    """Stiemke certificate of boundedness, in the caller's rows.

    ``[A; A_eq]`` has full column rank (smallest over largest singular value of the unit-row
    matrix is ``conditioning``), every ``z`` entry is positive, and ``A^T z + A_eq^T w = 0``.
    Check it with :func:`assemblyplan.lp.certificates.check_bounded`.
    """

    z: FloatArray
    w: FloatArray
    conditioning: float


@dataclass(frozen=True, slots=True)
class EmptyCertificate:
    """Farkas certificate of emptiness, in the caller's rows: ``y >= 0``,
    ``A^T y + A_eq^T w = 0`` and ``b.y + b_eq.w > 0``
    (:func:`assemblyplan.lp.certificates.check_farkas`)."""

    y: FloatArray
    w: FloatArray


@dataclass(frozen=True, slots=True)
class UnboundednessStats:
    """What the test did.

    Attributes
    ----------
    method : str
        ``"new"`` or ``"simple"``.
    feasibility_tests : int
        Feasibility LPs run for the decision (the paper's ``f``); retries not counted.
    lp_calls : int
        All LP runs, retries and the point LP included.
    decided_by : str
        ``"rank"`` (step 1), ``"combined_direction"`` (step 2, ``a* = 0``), ``"lp"`` (step 3),
        ``"simple"``, ``"point"`` (the cell is empty), ``"time_limit"`` (an LP stopped on the
        time limit and nothing was decided: status ``UNKNOWN``), or ``"none"``.
    rank : int
        Numerical rank of ``[A; A_eq]`` (-1 when not computed).
    seconds : dict of str to float
        Time per step: ``"point"``, ``"rank"``, ``"combine"``, ``"lp"``, ``"total"``.
    attempts : tuple of str
        LP formulations tried, with HiGHS' status for each.
    """

    method: str
    feasibility_tests: int
    lp_calls: int
    decided_by: str
    rank: int
    seconds: dict[str, float] = field(default_factory=dict)
    attempts: tuple[str, ...] = ()


@dataclass(frozen=True, slots=True)
class UnboundednessResult:
    """Answer of :func:`assemblyplan.unboundedness_test`.

    Attributes
    ----------
    status : UStatus
    direction : (d,) float array or None
        Unit vector with ``A u >= 0`` and ``A_eq u = 0`` (within tolerance) when unbounded.
    point : (d,) float array or None
        A point of the cell when ``b`` or ``b_eq`` was given and the cell is nonempty.
    certificate : BoundedCertificate, EmptyCertificate or None
    stats : UnboundednessStats
    """

    status: UStatus
    direction: FloatArray | None
    point: FloatArray | None
    certificate: BoundedCertificate | EmptyCertificate | None
    stats: UnboundednessStats

    @property
    def unbounded(self) -> bool:
        """Whether the status is ``UNBOUNDED``."""
        return self.status is UStatus.UNBOUNDED

    @property
    def time_limited(self) -> bool:
        """Whether the test was left undecided because its time limit ran out."""
        return self.status is UStatus.UNKNOWN and self.stats.decided_by == TIME_LIMIT


@dataclass(frozen=True, slots=True)
class HomogeneousOutcome:
    """Internal: decision on the homogeneous cone of a normalised system (unit rows)."""

    status: UStatus
    direction: FloatArray | None = None
    z: FloatArray | None = None
    w: FloatArray | None = None
    conditioning: float = 0.0
    decided_by: str = "none"
    rank: int = -1
    feasibility_tests: int = 0
    seconds: dict[str, float] = field(default_factory=dict)
    attempts: tuple[str, ...] = ()
