"""The time a certificate re-check may take (the command's one budget bounds it too).

A negative claim (``interlocked``, ``partial``) rests on the planner's exhaustive search; its
certificate is re-checked when there is time. A checker polls :func:`check_time` in its loops
and stops with :class:`OutOfTime` once the deadline (a ``time.perf_counter`` reading) has
passed; the claim is then reported as not re-checked, never as failed. Plans with a motion are
always verified in full.

Examples
--------
>>> import time
>>> check_time(None), check_time(time.perf_counter() + 60)
(None, None)
>>> check_time(time.perf_counter() - 1)
Traceback (most recent call last):
...
assemblyplan.checker.clock.OutOfTime: the time limit ran out
"""

from __future__ import annotations

import time

__all__ = ["OutOfTime", "check_time", "deadline_after"]


class OutOfTime(Exception):
    """The deadline of a certificate re-check has passed."""


def deadline_after(seconds: float | None) -> float | None:
    """The ``time.perf_counter`` reading ``seconds`` from now (``None``: no deadline)."""
    return None if seconds is None else time.perf_counter() + max(0.0, seconds)


def check_time(deadline: float | None) -> None:
    """Raise :class:`OutOfTime` when ``deadline`` has passed."""
    if deadline is not None and time.perf_counter() > deadline:
        raise OutOfTime("the time limit ran out")
