"""The LP layer: certified feasibility and unboundedness tests (paper §3). Knows nothing of parts.

Examples
--------
>>> from assemblyplan.lp import unboundedness_test
>>> unboundedness_test([[1.0, 1.0]]).status.value
'unbounded'
"""

from assemblyplan.lp.feasibility import FeasibilityResult, feasible_point
from assemblyplan.lp.highs import HighsBackend
from assemblyplan.lp.outcome import (
    BoundedCertificate,
    EmptyCertificate,
    UnboundednessResult,
    UnboundednessStats,
    UStatus,
)
from assemblyplan.lp.status import LPStatus
from assemblyplan.lp.unboundedness import check_result, unboundedness_test

__all__ = [
    "BoundedCertificate",
    "EmptyCertificate",
    "FeasibilityResult",
    "HighsBackend",
    "LPStatus",
    "UStatus",
    "UnboundednessResult",
    "UnboundednessStats",
    "check_result",
    "feasible_point",
    "unboundedness_test",
]
