"""The HiGHS back end: one persistent ``highspy.Highs`` object, models passed as plain arrays.

Small LPs dominate planning, so the per-call overhead is the cost that matters (measured on this
machine: ``scipy.optimize.linprog`` about 1 ms per trivial call, a persistent ``Highs`` object with
``passModel`` + ``run`` about 0.1 ms). :class:`HighsBackend` keeps one ``Highs`` instance, passes
each model with the array form of ``passModel`` (rowwise, only the nonzeros), sets options only
when they change, and returns a :class:`RawSolution` whose status went through the one table of
:mod:`assemblyplan.lp.status`. All variables are free unless bounds are given (never the
``(0, None)`` default of ``linprog``). Nothing here is trusted: callers check every answer against
its certificate (:mod:`assemblyplan.lp.certificates`).

**Time limits.** A solve can be bounded by ``time_limit`` seconds, and a group of solves (the
fallback chain of one test) by :meth:`HighsBackend.limit`, which sets a deadline for every solve
inside it. HiGHS compares its ``time_limit`` option with its run clock, which adds up over all
runs of one ``Highs`` object (ERGO-Code/HiGHS#1477), so the option is set to that clock plus the
seconds left; without a limit it stays infinite and is not touched (the option is set only when
it changes: no cost per call). A solve stopped by its limit has HiGHS status ``kTimeLimit``,
status ``UNKNOWN`` and :attr:`RawSolution.time_limited`; a solve asked for after the deadline is
not run and answers the same. The backend counts them (:attr:`HighsBackend.time_limited`).

Examples
--------
>>> import numpy as np
>>> from assemblyplan.lp.highs import HighsBackend
>>> be = HighsBackend()
>>> sol = be.solve(np.zeros(1), np.array([[1.0], [-1.0]]), np.array([1.0, -3.0]))
>>> sol.status.value, bool(1.0 - 1e-9 <= sol.x[0] <= 3.0 + 1e-9)
('feasible', True)
>>> be.solve(np.zeros(1), np.array([[1.0], [-1.0]]), np.array([1.0, 0.0])).status.value
'infeasible'
>>> with be.limit(0.0):  # past the deadline: not run
...     late = be.solve(np.zeros(1), np.array([[1.0]]), np.array([1.0]))
>>> late.status.value, late.highs_status, late.time_limited, be.time_limited
('unknown', 'kTimeLimit', True, 1)
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.errors import SolverError
from assemblyplan.lp.status import LPStatus, status_from_highs
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["TIME_LIMIT_STATUS", "HighsBackend", "RawSolution", "default_backend"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, slots=True)
class RawSolution:
    """What one HiGHS run returned, before any certificate check.

    Attributes
    ----------
    status : LPStatus
        Translated model status.
    highs_status : str
        HiGHS' own model status name, kept for diagnostics.
    x : (d,) float array or None
        Primal values (``None`` unless ``status`` is ``FEASIBLE``).
    row_dual : (n,) float array or None
        Row duals in HiGHS' sign convention (``None`` unless ``status`` is ``FEASIBLE``).
    dual_ray : (n,) float array or None
        HiGHS' dual ray (a Farkas candidate) when it reported infeasibility and had one.
    objective : float
        Objective value (``nan`` unless ``status`` is ``FEASIBLE``).
    """

    status: LPStatus
    highs_status: str
    x: FloatArray | None
    row_dual: FloatArray | None
    dual_ray: FloatArray | None
    objective: float

    @property
    def time_limited(self) -> bool:
        """Whether the solve stopped on its time limit (or was not run: no time was left)."""
        return self.highs_status == TIME_LIMIT_STATUS


TIME_LIMIT_STATUS = "kTimeLimit"
"""HiGHS' model status of a solve stopped by its time limit."""


class HighsBackend:
    """A persistent, silent HiGHS instance that solves LPs given as dense numpy arrays.

    The LP is ``opt c.x  s.t.  row_lower <= A x <= row_upper,  col_lower <= x <= col_upper``;
    missing bounds are infinite (free variables, one-sided rows).

    Parameters
    ----------
    tol : Tolerance
        HiGHS' primal and dual feasibility tolerances are set to a tenth of
        ``tol.feasibility`` and ``tol.dual``, so that its answers pass our checks.

    Notes
    -----
    Not thread safe: use one backend per thread (:func:`default_backend` does).
    """

    def __init__(self, tol: Tolerance = DEFAULT_TOLERANCE) -> None:
        try:
            import highspy
        except ImportError as exc:  # pragma: no cover - highspy is a hard dependency
            raise ImportError("assemblyplan needs highspy: pip install highspy") from exc
        self._highspy = highspy
        # The core class: the Python subclass enables callbacks at construction, which costs
        # per-run overhead and prints HiGHS' banner before output can be switched off.
        core = getattr(getattr(highspy, "_core", None), "_Highs", None) or highspy.Highs
        self._h: Any = core()
        self._h.setOptionValue("output_flag", False)
        self._error = highspy.HighsStatus.kError
        self._statuses: dict[Any, tuple[str, LPStatus]] = {}
        self._bounds: dict[int, tuple[FloatArray, FloatArray, NDArray[np.int32]]] = {}
        self._options: dict[str, Any] = {}
        self._set("threads", 1)
        self._set("time_limit", math.inf)
        # Callers pass unit rows: HiGHS' own scaling only costs time (measured 5-25% faster).
        self._set("simplex_scale_strategy", 0)
        self._set("primal_feasibility_tolerance", tol.feasibility / 10)
        self._set("dual_feasibility_tolerance", tol.dual / 10)
        self.calls = 0
        """Number of LP runs made by this backend."""
        self.time_limited = 0
        """Number of solves stopped by their time limit (or not run: no time was left)."""
        self.deadline: float | None = None
        """``time.perf_counter()`` time by which every solve must stop (:meth:`limit`)."""

    def _free(self, k: int) -> tuple[FloatArray, FloatArray, NDArray[np.int32]]:
        """Cached (-inf, +inf, zero integrality) arrays of length ``k`` (never written to)."""
        got = self._bounds.get(k)
        if got is None:
            got = (np.full(k, -np.inf), np.full(k, np.inf), np.zeros(k, dtype=np.int32))
            for arr in got:
                arr.setflags(write=False)
            self._bounds[k] = got
        return got

    def _set(self, name: str, value: Any) -> None:
        if self._options.get(name) != value:
            self._h.setOptionValue(name, value)
            self._options[name] = value

    @contextmanager
    def limit(self, seconds: float | None) -> Iterator[HighsBackend]:
        """Bound every solve inside the ``with`` block: they stop ``seconds`` from now.

        ``None`` adds no limit; an enclosing limit that is tighter stays. The deadline of
        before is restored on leaving the block.
        """
        before = self.deadline
        if seconds is not None:
            mine = time.perf_counter() + max(float(seconds), 0.0)
            self.deadline = mine if before is None else min(before, mine)
        try:
            yield self
        finally:
            self.deadline = before

    def out_of_time(self) -> bool:
        """Whether the deadline of :meth:`limit` has passed; counted in :attr:`time_limited`
        (a caller that stops work on it has been stopped by the time limit)."""
        if self.deadline is None or time.perf_counter() < self.deadline:
            return False
        self.time_limited += 1
        return True

    def solve(
        self,
        c: FloatArray,
        A: FloatArray,
        row_lower: FloatArray,
        row_upper: FloatArray | None = None,
        col_lower: FloatArray | None = None,
        col_upper: FloatArray | None = None,
        *,
        maximize: bool = False,
        solver: str = "simplex",
        presolve: bool = False,
        want_ray: bool = True,
        time_limit: float | None = None,
    ) -> RawSolution:
        """Solve one LP.

        Parameters
        ----------
        c : (d,) float array
            Objective.
        A : (n, d) float array
            Constraint rows (dense; zeros are not passed to HiGHS).
        row_lower, row_upper : (n,) float arrays
            Row bounds; ``row_upper=None`` means ``+inf``. Use ``-inf``/``inf`` for open sides.
        col_lower, col_upper : (d,) float arrays or None
            Variable bounds; ``None`` means free.
        maximize : bool
            Maximise instead of minimise.
        solver : {"simplex", "ipm"}
            HiGHS solver.
        presolve : bool
            HiGHS presolve (off by default: faster on small LPs, and dual rays need it off).
        want_ray : bool
            Ask for a dual ray when the LP is infeasible.
        time_limit : float or None
            Seconds this solve may take (also bounded by the deadline of :meth:`limit`).
            Stopped by it, the status is ``UNKNOWN`` and ``time_limited`` is true.

        Returns
        -------
        RawSolution
        """
        n, d = A.shape
        mask = A != 0
        start = np.zeros(n + 1, dtype=np.int32)
        np.cumsum(mask.sum(axis=1), out=start[1:])
        cols = np.nonzero(mask)[1].astype(np.int32)
        left = time_limit
        if self.deadline is not None:
            until = self.deadline - time.perf_counter()
            left = until if left is None else min(left, until)
        if left is None:
            self._set("time_limit", math.inf)
        elif left <= 0:
            self.time_limited += 1
            return RawSolution(LPStatus.UNKNOWN, TIME_LIMIT_STATUS, None, None, None, math.nan)
        else:  # HiGHS' run clock adds up over the runs of this object
            self._set("time_limit", self._h.getRunTime() + left)
        free = self._free(d)
        self._set("solver", solver)
        self._set("presolve", "on" if presolve else "off")
        h = self._h
        st = h.passModel(
            d,
            n,
            len(cols),
            2,  # MatrixFormat.kRowwise
            -1 if maximize else 1,
            0.0,
            _f64(c),
            free[0] if col_lower is None else _f64(col_lower),
            free[1] if col_upper is None else _f64(col_upper),
            _f64(row_lower),
            self._free(n)[1] if row_upper is None else _f64(row_upper),
            start,
            cols,
            A[mask],
            free[2],
        )
        if st == self._error:
            raise SolverError(f"HiGHS refused a {n} x {d} model")
        self.calls += 1
        h.run()
        code = h.getModelStatus()
        known = self._statuses.get(code)
        if known is None:
            known = self._statuses[code] = (code.name, status_from_highs(code.name))
        name, status = known
        if name == TIME_LIMIT_STATUS:
            self.time_limited += 1
        if status is LPStatus.FEASIBLE:
            sol = h.getSolution()
            return RawSolution(
                status,
                name,
                np.asarray(sol.col_value, dtype=np.float64),
                np.asarray(sol.row_dual, dtype=np.float64),
                None,
                float(h.getObjectiveValue()),
            )
        ray = None
        if status is LPStatus.INFEASIBLE and want_ray:
            _, has_ray, values = h.getDualRay()
            if has_ray:
                ray = np.asarray(values, dtype=np.float64)
        return RawSolution(status, name, None, None, ray, float("nan"))


def _f64(a: FloatArray) -> FloatArray:
    return np.ascontiguousarray(a, dtype=np.float64)


_local = threading.local()


def default_backend() -> HighsBackend:
    """The calling thread's shared backend (created on first use).

    Returns
    -------
    HighsBackend
    """
    be = getattr(_local, "backend", None)
    if be is None:
        be = HighsBackend()
        _local.backend = be
    return be
