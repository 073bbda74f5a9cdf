"""LP outcomes: one status enum, and the one table that maps HiGHS' model statuses onto it.

Following scipy's ``_linprog_highs`` (one translation table, unknown codes never swallowed) and
pycddlib 3 (every LP status an enum member). Nothing that is not a proof is ever mapped to
``INFEASIBLE``: HiGHS' ``kUnboundedOrInfeasible``, limits, and errors all become ``UNKNOWN``.

Examples
--------
>>> from assemblyplan.lp.status import LPStatus, status_from_highs
>>> status_from_highs("kOptimal")
<LPStatus.FEASIBLE: 'feasible'>
>>> status_from_highs("kUnboundedOrInfeasible")
<LPStatus.UNKNOWN: 'unknown'>
>>> status_from_highs("kSomethingNew")
<LPStatus.UNKNOWN: 'unknown'>
"""

from __future__ import annotations

from enum import Enum

__all__ = ["HIGHS_MODEL_STATUS", "LPStatus", "status_from_highs"]


class LPStatus(Enum):
    """Outcome of one LP solve (or of a feasibility question answered by several)."""

    FEASIBLE = "feasible"
    """A point was found (for an optimisation LP: an optimal one)."""
    INFEASIBLE = "infeasible"
    """The constraints have no common point (a Farkas certificate exists)."""
    UNBOUNDED = "unbounded"
    """The constraints are feasible and the objective is unbounded."""
    UNKNOWN = "unknown"
    """Numerical trouble, a limit, or an ambiguous answer: no claim either way."""


HIGHS_MODEL_STATUS: dict[str, LPStatus] = {
    "kOptimal": LPStatus.FEASIBLE,
    "kInfeasible": LPStatus.INFEASIBLE,
    "kUnbounded": LPStatus.UNBOUNDED,
    # Everything below is not a proof of anything.
    "kUnboundedOrInfeasible": LPStatus.UNKNOWN,
    "kNotset": LPStatus.UNKNOWN,
    "kLoadError": LPStatus.UNKNOWN,
    "kModelError": LPStatus.UNKNOWN,
    "kPresolveError": LPStatus.UNKNOWN,
    "kSolveError": LPStatus.UNKNOWN,
    "kPostsolveError": LPStatus.UNKNOWN,
    "kModelEmpty": LPStatus.UNKNOWN,
    "kObjectiveBound": LPStatus.UNKNOWN,
    "kObjectiveTarget": LPStatus.UNKNOWN,
    "kTimeLimit": LPStatus.UNKNOWN,
    "kIterationLimit": LPStatus.UNKNOWN,
    "kSolutionLimit": LPStatus.UNKNOWN,
    "kInterrupt": LPStatus.UNKNOWN,
    "kHighsInterrupt": LPStatus.UNKNOWN,
    "kMemoryLimit": LPStatus.UNKNOWN,
    "kUnknown": LPStatus.UNKNOWN,
}
"""HiGHS ``HighsModelStatus`` member name -> :class:`LPStatus`."""


def status_from_highs(name: str) -> LPStatus:
    """Translate a HiGHS model status name; names not in the table are ``UNKNOWN``.

    Parameters
    ----------
    name : str
        The ``name`` of a ``highspy.HighsModelStatus`` member, e.g. ``"kOptimal"``.

    Returns
    -------
    LPStatus
    """
    return HIGHS_MODEL_STATUS.get(name, LPStatus.UNKNOWN)
