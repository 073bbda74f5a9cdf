"""Long native calls made interruptible: run them in a worker thread and wait in slices.

Python honours Ctrl-C (``KeyboardInterrupt``) and the budget only between bytecodes, so a
single GEOS call that takes a minute (validating or triangulating a polygon of 10^5 spiky
vertices: GEOS' noding is quadratic there) is deaf to both. :func:`interruptible` runs such a
call in a daemon thread (shapely releases the GIL inside GEOS) and waits for it in slices of
:data:`SLICE` seconds, calling ``budget.check()`` between slices; Ctrl-C interrupts the wait.
The abandoned call runs on until GEOS returns, in the background (a daemon thread: it does
not keep the process alive), and its result is dropped. Small inputs are called directly:
the thread costs about 0.1 ms.

Examples
--------
>>> from assemblyplan.budget import Budget
>>> interruptible(sum, [1, 2, 3], budget=Budget(), size=10**6)
6
>>> interruptible(sum, [1, 2], size=1)  # small: called directly
3
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any, TypeVar

from assemblyplan.budget import Budget

__all__ = ["SLICE", "THREAD_SIZE", "interruptible"]

T = TypeVar("T")

SLICE = 0.05
"""Seconds between two looks at the budget (and at Ctrl-C) while a native call runs."""
THREAD_SIZE = 2000
"""Inputs of at least this many vertices get a worker thread (GEOS takes about 10 ms on 2000
spiky vertices, and its time grows with the square of the count)."""


def interruptible(
    fn: Callable[..., T], *args: Any, budget: Budget | None = None, size: int = THREAD_SIZE
) -> T:
    """``fn(*args)``, interruptible by Ctrl-C and ``budget`` when ``size`` is large.

    Parameters
    ----------
    fn : callable
        A call that releases the GIL while it works (shapely's vectorised functions do).
    *args
        Its arguments.
    budget : Budget or None
        Checked every :data:`SLICE` seconds while ``fn`` runs; raises
        :class:`~assemblyplan.budget.Exhausted` (the call is abandoned).
    size : int
        How large the input is (vertices); below :data:`THREAD_SIZE` ``fn`` is called directly.

    Returns
    -------
    What ``fn`` returns; what it raises is raised here.
    """
    if size < THREAD_SIZE:
        return fn(*args)
    box: dict[str, Any] = {}

    def work() -> None:
        try:
            box["value"] = fn(*args)
        except BaseException as exc:  # handed to the caller's thread
            box["error"] = exc

    worker = threading.Thread(target=work, name="assemblyplan-native", daemon=True)
    worker.start()
    while True:
        worker.join(SLICE)  # Ctrl-C interrupts the wait
        if not worker.is_alive():
            break
        if budget is not None:
            budget.check()
    if "error" in box:
        raise box["error"]
    value: T = box["value"]
    return value
