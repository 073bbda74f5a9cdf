"""The HiGHS back end: one persistent ``highspy.Highs`` object, models passed as plain arrays.

Small LPs dominate planning, so the per-call overhead is the cost that matters (measured on this
machine: ``scipy.optimize.linprog`` about 1 ms per trivial call, a persistent ``Highs`` object with
``passModel`` + ``run`` about 0.1 ms). :class:`HighsBackend` keeps one ``Highs`` instance, passes
each model with the array form of ``passModel`` (rowwise, only the nonzeros), sets options only
when they change, and returns a :class:`RawSolution` whose status went through the one table of
:mod:`assemblyplan.lp.status`. All variables are free unless bounds are given (never the
``(0, None)`` default of ``linprog``). Nothing here is trusted: callers check every answer against
its certificate (:mod:`assemblyplan.lp.certificates`).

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
"""

from __future__ import annotations

import threading
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.errors import SolverError
from assemblyplan.lp.status import LPStatus, status_from_highs
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["HighsBackend", "RawSolution", "default_backend"]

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
        # Callers pass unit rows: HiGHS' own scaling only costs time (measured 5-25% faster).
        self._set("simplex_scale_strategy", 0)
        self._set("primal_feasibility_tolerance", tol.feasibility / 10)
        self._set("dual_feasibility_tolerance", tol.dual / 10)
        self.calls = 0
        """Number of LP runs made by this backend."""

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

        Returns
        -------
        RawSolution
        """
        n, d = A.shape
        mask = A != 0
        start = np.zeros(n + 1, dtype=np.int32)
        np.cumsum(mask.sum(axis=1), out=start[1:])
        cols = np.nonzero(mask)[1].astype(np.int32)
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
