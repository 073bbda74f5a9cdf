"""What a translational search answers (paper §4.3): :class:`SearchResult`, the outcome the
D-node searches (:mod:`assemblyplan.planners.translational`,
:mod:`assemblyplan.planners.floorgraph`) and the group-move search
(:mod:`assemblyplan.planners.moves`) share.

Examples
--------
>>> from assemblyplan.planners.search_result import SearchResult
>>> r = SearchResult("unknown", reason="time_limit")
>>> r.verdict, r.path, r.reason
('unknown', [], 'time_limit')
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["SearchResult"]

FloatArray = NDArray[np.float64]


@dataclass
class SearchResult:
    """Outcome of a search (:func:`assemblyplan.planners.translational.search` and the others).

    Attributes
    ----------
    verdict : str
        ``"disassemblable"``, ``"interlocked"`` (exhaustive) or ``"unknown"``.
    path : list of (d,) float arrays
        Waypoints (normalised configurations) from the start to a point of the unbounded cell.
    direction : (d,) float array or None
        The unbounded direction of the last cell.
    stats : dict
        ``nodes`` (D-nodes visited), ``utests``, ``lp_calls``, ``frontier``, ``seconds``,
        ``start_active`` (obstacles active in the reduced start node) and ``obstacles``;
        ``undecided`` when an LP was left undecided.
    reason : str or None
        Why the verdict is ``"unknown"`` (a :class:`assemblyplan.budget.Reason` value).
    certificate : dict or None
        Evidence for ``"interlocked"`` that the verifier re-checks without the planners,
        where the search can give one (the group-move search: its closed set).
    """

    verdict: str
    path: list[FloatArray] = field(default_factory=list)
    direction: FloatArray | None = None
    stats: dict[str, Any] = field(default_factory=dict)
    reason: str | None = None
    certificate: dict[str, Any] | None = None
