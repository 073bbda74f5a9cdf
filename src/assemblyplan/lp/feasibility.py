"""Linear feasibility of ``{A x >= b, A_eq x = b_eq}`` with free variables, certified.

Every answer is re-checked against its certificate (a point, or Farkas multipliers) and an
answer whose certificate fails is not returned: the next formulation is tried, and when all
fail the status is ``UNKNOWN``, never ``INFEASIBLE``. The chain:

1. dual simplex, presolve off (fastest on small LPs; HiGHS returns dual rays only then);
2. interior point with presolve (answered in every case measured here where simplex did not);
3. the Farkas LP ``{y >= 0, A^T y + A_eq^T w = 0, b.y + b_eq.w = 1}``, whose solution is itself
   the certificate of emptiness;
4. (:func:`feasible_point`, when all of these leave the cell undecided) the exact rational solve
   of :mod:`assemblyplan.lp.exact` on the caller's rows: cells empty or nonempty by less than
   any tolerance, as at degenerate contacts, are decided for the numbers given.

Examples
--------
>>> import numpy as np
>>> from assemblyplan.lp.feasibility import feasible_point
>>> r = feasible_point(np.array([[1.0, 0.0], [0.0, 1.0]]), np.array([1.0, 2.0]))
>>> r.status.value, bool(r.point[0] >= 1 - 1e-9 and r.point[1] >= 2 - 1e-9)
('feasible', True)
>>> r = feasible_point(np.array([[1.0], [-1.0]]), np.array([1.0, 0.0]))
>>> r.status.value, r.farkas[0].round(6).tolist()
('infeasible', [1.0, 1.0])
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.lp.certificates import check_farkas_unit, check_point_unit
from assemblyplan.lp.exact import ExactResult, exact_feasibility
from assemblyplan.lp.highs import HighsBackend, default_backend
from assemblyplan.lp.status import LPStatus
from assemblyplan.lp.system import LinearSystem, normalise
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["FeasibilityResult", "feasible_point", "solve_feasibility"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, slots=True)
class FeasibilityResult:
    """A certified answer to "is the cell nonempty?".

    Attributes
    ----------
    status : LPStatus
        ``FEASIBLE``, ``INFEASIBLE`` or ``UNKNOWN``.
    point : (d,) float array or None
        A checked point of the cell when ``FEASIBLE``.
    farkas : tuple of (n,) and (m,) float arrays, or None
        Checked multipliers ``(y, w)`` of the rows when ``INFEASIBLE``.
    attempts : tuple of str
        What was tried, in order (``"simplex:kOptimal"``, ``"ipm:kUnknown"``, ...).
    lp_calls : int
        LP runs made.
    time_limited : bool
        ``UNKNOWN`` because an LP stopped on its time limit (the rest of the chain was not
        tried).
    exact : ExactResult or None
        The exact decision when the float chain left the cell undecided: its rational point or
        multipliers are the certificate (``point`` and ``farkas`` are their roundings, which
        need not pass the float checks when the cell is empty by less than a tolerance).
    """

    status: LPStatus
    point: FloatArray | None
    farkas: tuple[FloatArray, FloatArray] | None
    attempts: tuple[str, ...]
    lp_calls: int
    time_limited: bool = False
    exact: ExactResult | None = None


def _farkas_from_ray(
    sys: LinearSystem, ray: FloatArray, tol: Tolerance
) -> tuple[FloatArray, FloatArray] | None:
    n = len(sys.b)
    for sign in (1.0, -1.0):
        y, w = sign * ray[:n], sign * ray[n:]
        if check_farkas_unit(sys.A, sys.b, sys.A_eq, sys.b_eq, y, w, tol):
            return np.maximum(y, 0.0), w
    return None


def _farkas_lp(
    sys: LinearSystem, tol: Tolerance, be: HighsBackend
) -> tuple[str, tuple[FloatArray, FloatArray] | None]:
    n, d = sys.A.shape
    m = len(sys.b_eq)
    # Variables (y, w); rows: A^T y + A_eq^T w = 0 (d rows), b.y + b_eq.w = 1.
    M = np.zeros((d + 1, n + m))
    M[:d, :n] = sys.A.T
    M[:d, n:] = sys.A_eq.T
    M[d, :n] = sys.b
    M[d, n:] = sys.b_eq
    rhs = np.zeros(d + 1)
    rhs[d] = 1.0
    lo = np.concatenate([np.zeros(n), np.full(m, -np.inf)])
    raw = be.solve(np.zeros(n + m), M, rhs, rhs, lo, None, presolve=True, want_ray=False)
    if raw.status is LPStatus.FEASIBLE and raw.x is not None:
        y, w = np.maximum(raw.x[:n], 0.0), raw.x[n:]
        if check_farkas_unit(sys.A, sys.b, sys.A_eq, sys.b_eq, y, w, tol):
            return f"farkas-lp:{raw.highs_status}", (y, w)
    return f"farkas-lp:{raw.highs_status}", None


def solve_feasibility(
    sys: LinearSystem, tol: Tolerance = DEFAULT_TOLERANCE, backend: HighsBackend | None = None
) -> FeasibilityResult:
    """Certified feasibility of a normalised system (multipliers refer to its unit rows).

    Parameters
    ----------
    sys : LinearSystem
        From :func:`assemblyplan.lp.system.normalise`.
    tol : Tolerance
    backend : HighsBackend or None
        Defaults to the calling thread's shared backend.

    Returns
    -------
    FeasibilityResult
    """
    be = backend if backend is not None else default_backend()
    n, d = sys.A.shape
    m = len(sys.b_eq)
    if sys.zero_violation is not None:
        y, w = np.zeros(n), np.zeros(m)
        return FeasibilityResult(LPStatus.INFEASIBLE, None, (y, w), ("zero-row",), 0)
    if n + m == 0:
        return FeasibilityResult(LPStatus.FEASIBLE, np.zeros(d), None, ("no-rows",), 0)
    M = sys.stacked()
    lo = np.concatenate([sys.b, sys.b_eq])
    up = np.concatenate([np.full(n, np.inf), sys.b_eq])
    attempts: list[str] = []
    calls0 = be.calls
    for solver, presolve in (("simplex", False), ("ipm", True)):
        raw = be.solve(np.zeros(d), M, lo, up, solver=solver, presolve=presolve)
        attempts.append(f"{solver}:{raw.highs_status}")
        if raw.time_limited:  # no time for the rest of the chain
            calls = be.calls - calls0
            return FeasibilityResult(LPStatus.UNKNOWN, None, None, tuple(attempts), calls, True)
        if raw.status is LPStatus.FEASIBLE and raw.x is not None:
            if check_point_unit(sys.A, sys.b, sys.A_eq, sys.b_eq, raw.x, tol):
                return FeasibilityResult(
                    LPStatus.FEASIBLE, raw.x, None, tuple(attempts), be.calls - calls0
                )
            attempts[-1] += "(point rejected)"
        elif raw.status is LPStatus.INFEASIBLE:
            cert = None if raw.dual_ray is None else _farkas_from_ray(sys, raw.dual_ray, tol)
            if cert is not None:
                return FeasibilityResult(
                    LPStatus.INFEASIBLE, None, cert, tuple(attempts), be.calls - calls0
                )
            attempts[-1] += "(no checked ray)"
            label, cert = _farkas_lp(sys, tol, be)
            attempts.append(label)
            if cert is not None:
                return FeasibilityResult(
                    LPStatus.INFEASIBLE, None, cert, tuple(attempts), be.calls - calls0
                )
    return FeasibilityResult(LPStatus.UNKNOWN, None, None, tuple(attempts), be.calls - calls0)


MAX_EXACT_ENTRIES = 2_000_000
"""Largest tableau (``(d + 1) x (n + 2 m)`` entries) the exact solve is tried on."""


def _exactly(
    res: FeasibilityResult,
    A: Any,
    b: Any,
    A_eq: Any,
    b_eq: Any,
    sys: LinearSystem,
    be: HighsBackend,
) -> FeasibilityResult:
    """``res`` (undecided by the float chain) decided by :func:`exact_feasibility`."""
    if (sys.d + 1) * (sys.n_in + 2 * sys.m_in) > MAX_EXACT_ENTRIES:
        return FeasibilityResult(
            res.status, None, None, (*res.attempts, "exact:too-large"), res.lp_calls
        )
    ex = exact_feasibility(A, b, A_eq, b_eq, deadline=be.deadline)
    attempts = (*res.attempts, f"exact:{ex.status.value}")
    if ex.time_limited:
        be.time_limited += 1
    if ex.point is not None:
        x = np.array([float(v) for v in ex.point])
        return FeasibilityResult(ex.status, x, None, attempts, res.lp_calls, exact=ex)
    if ex.farkas is not None:
        y = np.array([float(v) for v in ex.farkas[0]])
        w = np.array([float(v) for v in ex.farkas[1]])
        return FeasibilityResult(ex.status, None, (y, w), attempts, res.lp_calls, exact=ex)
    return FeasibilityResult(ex.status, None, None, attempts, res.lp_calls, ex.time_limited, ex)


def feasible_point(
    A: Any,
    b: Any = None,
    A_eq: Any = None,
    b_eq: Any = None,
    *,
    tol: Tolerance = DEFAULT_TOLERANCE,
    backend: HighsBackend | None = None,
    time_limit: float | None = None,
) -> FeasibilityResult:
    """Is ``{x : A x >= b, A_eq x = b_eq}`` nonempty? A certified answer.

    Parameters
    ----------
    A : (n, d) array_like
        Inequality rows (shape ``(0, d)`` for none).
    b : (n,) array_like or None
        Right-hand sides (``None``: zero).
    A_eq : (m, d) array_like or None
        Equality rows.
    b_eq : (m,) array_like or None
        Their right-hand sides (``None``: zero).
    tol : Tolerance
    backend : HighsBackend or None
    time_limit : float or None
        Seconds for the LPs together (:meth:`HighsBackend.limit`); stopped by it, the status is
        ``UNKNOWN`` with ``time_limited`` set.

    Returns
    -------
    FeasibilityResult
        Multipliers refer to the caller's rows (zero rows get 0, or 1 for the violated one).

    Raises
    ------
    InputError
        On wrong shapes or non-finite input.
    """
    sys = normalise(A, b, A_eq, b_eq, tol)
    be = backend if backend is not None else default_backend()
    with be.limit(time_limit):
        res = solve_feasibility(sys, tol, be)
        if res.status is LPStatus.UNKNOWN and not res.time_limited:
            res = _exactly(res, A, b, A_eq, b_eq, sys, be)
    if res.farkas is None or res.exact is not None:
        return res
    if sys.zero_violation is not None:
        y, w = np.zeros(sys.n_in), np.zeros(sys.m_in)
        b_in = np.zeros(sys.n_in) if b is None else np.asarray(b, dtype=np.float64)
        be_in = np.zeros(sys.m_in) if b_eq is None else np.asarray(b_eq, dtype=np.float64)
        if sys.zero_violation_eq:
            w[sys.zero_violation] = np.sign(be_in[sys.zero_violation])
        else:
            y[sys.zero_violation] = 1.0 if b_in[sys.zero_violation] > 0 else 0.0
        return FeasibilityResult(res.status, None, (y, w), res.attempts, res.lp_calls)
    y, w = sys.unscale(*res.farkas)
    return FeasibilityResult(res.status, None, (y, w), res.attempts, res.lp_calls)
