"""The overlap parameter of paper §6: a bounded interference allowed per pair of parts.

CAD exports and scanned parts touch with small gaps or small interpenetrations at their
contacts. The paper relaxes every constraint of a pair ``(i, j)`` to ``a.x >= b - eps_ij``: in
configuration space each obstacle (the Minkowski difference of a convex piece of ``i`` and one
of ``j``) shrinks by ``eps_ij`` along every facet normal, so two convex pieces may enter each
other by a depth of at most ``eps_ij`` (their penetration depth: the shortest translation that
separates them). That is the meaning everywhere: the load-time check, the planners' obstacles
and the verifier all measure depth per pair of convex pieces. Values are lengths in the file's
units; 0 (the default) is the exact model, where only touching is allowed.

Examples
--------
>>> from assemblyplan.overlap import Overlap
>>> ov = Overlap(0.01, (("bolt", "plate", 0.05),))
>>> ov.eps("plate", "bolt"), ov.eps("bolt", "nut"), Overlap().nonzero
(0.05, 0.01, False)
>>> Overlap(-1.0)
Traceback (most recent call last):
...
ValueError: an overlap must be a finite number >= 0; got -1.0
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

__all__ = ["NO_OVERLAP", "Overlap"]


def _length(value: float) -> float:
    v = float(value)
    if not math.isfinite(v) or v < 0:
        raise ValueError(f"an overlap must be a finite number >= 0; got {value!r}")
    return v


@dataclass(frozen=True)
class Overlap:
    """Allowed interpenetration depth per pair of parts (file units).

    Attributes
    ----------
    default : float
        ``eps`` of every pair not listed.
    pairs : tuple of (str, str, float)
        ``(a, b, eps)``: the pair's own value, whichever way round it is named.
    """

    default: float = 0.0
    pairs: tuple[tuple[str, str, float], ...] = ()
    _table: dict[frozenset[str], float] = field(
        default_factory=dict, init=False, repr=False, compare=False
    )

    def __post_init__(self) -> None:
        object.__setattr__(self, "default", _length(self.default))
        clean = []
        for a, b, eps in self.pairs:
            if a == b:
                raise ValueError(f"an overlap pair names {a!r} twice")
            value = _length(eps)
            clean.append((str(a), str(b), value))
            self._table[frozenset((str(a), str(b)))] = value
        object.__setattr__(self, "pairs", tuple(clean))

    def eps(self, a: str, b: str) -> float:
        """The depth parts ``a`` and ``b`` may enter each other by."""
        return self._table.get(frozenset((a, b)), self.default)

    @property
    def nonzero(self) -> bool:
        """Whether some pair may interpenetrate at all."""
        return self.default > 0 or any(eps > 0 for _, _, eps in self.pairs)

    def names(self) -> set[str]:
        """The part names the pairs mention (each must be a part of the assembly)."""
        return {n for a, b, _ in self.pairs for n in (a, b)}


NO_OVERLAP = Overlap()
"""The exact model: parts may touch, never enter each other."""
