"""One budget for a whole command: a deadline and a count of cells or configurations.

The front door (:func:`assemblyplan.api.plan`, the command line) makes one :class:`Budget`
and hands it down; loading, compiling, every split, every search and every subtree of a
complete disassembly draw on it, so ``--time-limit T`` bounds the whole command (compare
OMPL's ``PlannerTerminationCondition``). A sub-problem gets :meth:`Budget.child`: the same
clock and the same cell count, optionally with a tighter limit of its own.

A search calls :meth:`Budget.check` in its inner loops and :meth:`Budget.spend` for every
cell (D-node, m-handed cell, move configuration) it tests; both raise :class:`Exhausted` with
the :class:`Reason` once the budget is gone, which the search turns into the verdict
``unknown`` with that reason.

Examples
--------
>>> from assemblyplan.budget import Budget, Exhausted
>>> b = Budget(cells=2)
>>> b.spend(); b.spend()
>>> try:
...     b.spend()
... except Exhausted as exc:
...     print(exc.reason.value, b.spent)
cell_budget 3
>>> ticks = iter([0.0, 0.5, 2.0])
>>> late = Budget(time_limit=1.0, clock=lambda: next(ticks))
>>> late.expired(), late.expired()
(None, <Reason.TIME_LIMIT: 'time_limit'>)
>>> big = Budget(cells=10)
>>> big.spend(4)
>>> big.child(cells=3).cells, big.child(cells=50).cells  # a child may only be tighter
(7, 10)
>>> Budget(time_limit=float("nan"))
Traceback (most recent call last):
...
ValueError: time limit must be a positive number of seconds; got nan
"""

from __future__ import annotations

import time
from collections.abc import Callable
from enum import StrEnum
from typing import Any

__all__ = ["Budget", "Exhausted", "Reason"]

MAX_SECONDS = 10.0**7
"""Largest time limit accepted (about four months): beyond it, say no limit."""
MAX_CELLS = 10**12
"""Largest cell budget accepted."""


class Reason(StrEnum):
    """Why an answer is ``unknown``."""

    TIME_LIMIT = "time_limit"
    """The deadline passed."""
    CELL_BUDGET = "cell_budget"
    """The count of cells or configurations ran out."""
    UNDECIDED_LP = "undecided_lp"
    """A linear program the answer depends on was left undecided by the solver."""
    SEPARATIONS = "separations"
    """Every separation tried left a group whose search ran out (no proof either way)."""


class Exhausted(Exception):
    """The budget is gone (raised by :meth:`Budget.check` and :meth:`Budget.spend`)."""

    def __init__(self, reason: Reason) -> None:
        super().__init__(reason.value)
        self.reason = reason


class _Counter:
    """The cell count shared by a budget and all its children."""

    __slots__ = ("spent",)

    def __init__(self) -> None:
        self.spent = 0


def _seconds(value: float | None) -> float | None:
    if value is None:
        return None
    value = float(value)
    if not value > 0:  # also nan
        raise ValueError(f"time limit must be a positive number of seconds; got {value!r}")
    return None if value > MAX_SECONDS else value


def _count(value: int | None) -> int | None:
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise ValueError(f"cell budget must be a non-negative whole number; got {value!r}")
    return None if value > MAX_CELLS else value


class Budget:
    """A deadline and a count of cells, shared by everything a command runs.

    Parameters
    ----------
    time_limit : float or None
        Seconds from now; ``None`` (or more than :data:`MAX_SECONDS`) is no limit.
    cells : int or None
        Most cells or configurations tested in all; ``None`` is no limit.
    progress : callable or None
        Called with a search's statistics now and then (:meth:`report`).
    clock : callable
        The clock (seconds), ``time.perf_counter`` by default.
    """

    __slots__ = ("_counter", "cells", "clock", "deadline", "progress", "start")

    def __init__(
        self,
        time_limit: float | None = None,
        cells: int | None = None,
        *,
        progress: Callable[[dict[str, Any]], None] | None = None,
        clock: Callable[[], float] = time.perf_counter,
    ) -> None:
        seconds = _seconds(time_limit)
        self.clock = clock
        self.start = clock()
        self.deadline: float | None = None if seconds is None else self.start + seconds
        self.cells = _count(cells)
        self.progress = progress
        self._counter = _Counter()

    def child(self, time_limit: float | None = None, cells: int | None = None) -> Budget:
        """A budget for a sub-problem: this one's clock and count, with optional tighter
        limits (``time_limit`` seconds from now, ``cells`` more cells)."""
        out = Budget.__new__(Budget)
        out.clock = self.clock
        out.start = self.clock()
        out.progress = self.progress
        out._counter = self._counter
        seconds = _seconds(time_limit)
        own = None if seconds is None else out.start + seconds
        deadlines = [t for t in (self.deadline, own) if t is not None]
        out.deadline = min(deadlines) if deadlines else None
        more = _count(cells)
        mine = None if more is None else self._counter.spent + more
        counts = [n for n in (self.cells, mine) if n is not None]
        out.cells = min(counts) if counts else None
        return out

    @property
    def spent(self) -> int:
        """Cells spent so far by this budget and every budget it shares its count with."""
        return self._counter.spent

    def elapsed(self) -> float:
        """Seconds since this budget was made."""
        return self.clock() - self.start

    def time_left(self) -> float | None:
        """Seconds until the deadline (never negative), or ``None`` without one."""
        if self.deadline is None:
            return None
        return max(self.deadline - self.clock(), 0.0)

    def expired(self) -> Reason | None:
        """Why the budget is gone, or ``None`` while it lasts."""
        if self.deadline is not None and self.clock() >= self.deadline:
            return Reason.TIME_LIMIT
        if self.cells is not None and self._counter.spent > self.cells:
            return Reason.CELL_BUDGET
        return None

    def check(self) -> None:
        """Raise :class:`Exhausted` once the budget is gone."""
        reason = self.expired()
        if reason is not None:
            raise Exhausted(reason)

    def spend(self, n: int = 1) -> None:
        """Count ``n`` cells tested, then :meth:`check`."""
        self._counter.spent += n
        self.check()

    def report(self, stats: dict[str, Any]) -> None:
        """Pass a search's statistics to the progress callback, if any."""
        if self.progress is not None:
            self.progress(stats)

    def __repr__(self) -> str:
        left = self.time_left()
        when = "no deadline" if left is None else f"{left:.3g} s left"
        count = "no cell limit" if self.cells is None else f"{self.spent}/{self.cells} cells"
        return f"Budget({when}, {count})"
