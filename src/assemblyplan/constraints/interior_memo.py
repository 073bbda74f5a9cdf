"""Answers of "does the cell reach into this obstacle's interior?" kept and reused (paper §4.3.5).

Building and reducing D-nodes asks that question of one obstacle for many cells that differ in
a row or two: reduction drops one constraint at a time and re-checks every inactive obstacle,
and the door cells of one node share all rows but one. Both answers are monotone in the rows, so
their certificates carry over without an LP:

* **empty** (the cell misses the interior): the Farkas multipliers ``y`` of the LP are positive
  on a few of the cell's rows only (its *support*). Any cell that has all of those rows (and
  maybe more) is empty with the very same multipliers; the LP layer's check measures each row's
  slack against that row alone (:func:`assemblyplan.lp.certificates.check_farkas_unit`), so the
  certificate passes the same check in the larger system. Exact certificates carry over too.
* **meets** (a point ``x`` of the cell lies in the interior by the margin): a cell with fewer
  rows, or with rows ``x`` also satisfies (:func:`~assemblyplan.lp.certificates.check_point`,
  the LP's own acceptance test), meets it at ``x`` as well.

Rows are recognised by their exact bytes (they are the obstacles' rows, copied, never
recomputed). A few supports and points are kept per obstacle, most recent first.

Examples
--------
>>> import numpy as np
>>> from assemblyplan.constraints.interior_memo import InteriorMemo, row_keys
>>> from assemblyplan.tolerance import Tolerance
>>> memo = InteriorMemo(Tolerance())
>>> A, b = np.array([[1.0, 0.0], [0.0, 1.0]]), np.array([2.0, 0.0])
>>> memo.record_empty(7, A, b, np.array([1.0, 0.0]))  # only the first row was needed
>>> A2, b2 = np.array([[1.0, 0.0], [1.0, 1.0]]), np.array([2.0, 5.0])
>>> memo.lookup(7, A2, b2, row_keys(A2, b2))  # it still has that row: still empty
False
>>> memo.lookup(7, A[1:], b[1:], row_keys(A[1:], b[1:])) is None  # it lost it: ask the LP
True
"""

from __future__ import annotations

from collections import deque

import numpy as np
from numpy.typing import NDArray

from assemblyplan.lp.certificates import check_point
from assemblyplan.tolerance import Tolerance

__all__ = ["InteriorMemo", "row_keys"]

FloatArray = NDArray[np.float64]

KEEP_SUPPORTS = 12
"""Supports of emptiness kept per obstacle."""

KEEP_POINTS = 4
"""Points in the interior kept per obstacle."""


def row_keys(A: FloatArray, b: FloatArray) -> frozenset[bytes]:
    """The rows ``[a_i, b_i]`` of a cell as exact byte strings."""
    rows = np.ascontiguousarray(np.column_stack([A, b]), dtype=np.float64)
    return frozenset(r.tobytes() for r in rows)


class InteriorMemo:
    """Supports of "empty" and points of "meets", per obstacle id.

    Parameters
    ----------
    tol : Tolerance
        The point check's thresholds (those the LP answers were accepted with).
    """

    def __init__(self, tol: Tolerance) -> None:
        self.tol = tol
        self._supports: dict[int, deque[frozenset[bytes]]] = {}
        self._points: dict[int, deque[FloatArray]] = {}

    def lookup(self, ob: int, A: FloatArray, b: FloatArray, keys: frozenset[bytes]) -> bool | None:
        """``False`` (empty), ``True`` (meets) or ``None`` (not known) for the cell ``(A, b)``
        with :func:`row_keys` ``keys`` and obstacle ``ob``."""
        for support in self._supports.get(ob, ()):
            if support <= keys:
                return False
        for x in self._points.get(ob, ()):
            if len(A) == 0 or check_point(A, b, None, None, x, self.tol):
                return True
        return None

    def record_empty(self, ob: int, A: FloatArray, b: FloatArray, y: FloatArray) -> None:
        """Keep the support of multipliers ``y`` (one per row of ``A``) proving that the cell
        misses obstacle ``ob``."""
        live = np.nonzero(np.asarray(y) > 0)[0]
        support = row_keys(A[live], b[live])
        kept = self._supports.setdefault(ob, deque(maxlen=KEEP_SUPPORTS))
        if support not in kept:
            kept.appendleft(support)

    def record_point(self, ob: int, x: FloatArray) -> None:
        """Keep ``x``, a point of a cell in the interior of obstacle ``ob`` by the margin."""
        self._points.setdefault(ob, deque(maxlen=KEEP_POINTS)).appendleft(np.array(x))
