"""Linear unboundedness testing, the front door (paper §3).

:func:`unboundedness_test` validates and normalises the cell ``{A x >= b, A_eq x = b_eq}``,
optionally finds a point of it (status ``EMPTY`` with a Farkas certificate when there is none),
and decides whether its homogeneous cone ``S0 = {A u >= 0, A_eq u = 0}`` holds a direction
``u != 0`` (Lemma 1: exactly the directions of rays in the cell) with the new test (§3.3,
:mod:`assemblyplan.lp.new`) or the simple one (§3.2, :mod:`assemblyplan.lp.simple`).
Every verdict carries a certificate that has been checked before it is returned
(:func:`check_result` re-checks one against the caller's arrays).

Examples
--------
The paper's example of §3.3: step 1 decides, the combined direction alone would be wrong.

>>> import numpy as np
>>> from assemblyplan import unboundedness_test
>>> r = unboundedness_test([[-1.0, 0.0], [2.0, 0.0]], [-2.0, 2.0])
>>> r.status.value, r.stats.decided_by, np.abs(r.direction).round(9).tolist()
('unbounded', 'rank', [0.0, 1.0])
>>> r.point is not None
True

A bounded triangle and its Stiemke certificate:

>>> r = unboundedness_test([[1.0, 0.0], [0.0, 1.0], [-1.0, -1.0]], [0.0, 0.0, -1.0])
>>> r.status.value, bool(np.all(r.certificate.z > 0))
('bounded', True)

An empty cell:

>>> unboundedness_test([[1.0], [-1.0]], [1.0, 0.0]).status.value
'empty'
>>> unboundedness_test([[1.0]], method="fast")
Traceback (most recent call last):
...
assemblyplan.errors.InputError: method must be one of 'new', 'simple'; got 'fast'
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from assemblyplan.errors import InputError
from assemblyplan.lp.certificates import (
    check_bounded,
    check_direction,
    check_farkas,
    check_point,
)
from assemblyplan.lp.feasibility import solve_feasibility
from assemblyplan.lp.highs import HighsBackend, default_backend
from assemblyplan.lp.new import LP_FORMS, new_test
from assemblyplan.lp.outcome import (
    TIME_LIMIT,
    BoundedCertificate,
    EmptyCertificate,
    UnboundednessResult,
    UnboundednessStats,
    UStatus,
)
from assemblyplan.lp.rank import RANK_METHODS, RankMethod
from assemblyplan.lp.simple import simple_test
from assemblyplan.lp.status import LPStatus
from assemblyplan.lp.system import LinearSystem, normalise
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["METHODS", "check_result", "unboundedness_test"]

METHODS = ("new", "simple")


def _choice(name: str, value: str, options: tuple[str, ...]) -> None:
    if value not in options:
        listed = ", ".join(repr(o) for o in options)
        raise InputError(f"{name} must be one of {listed}; got {value!r}")


def unboundedness_test(
    A: Any,
    b: Any = None,
    *,
    A_eq: Any = None,
    b_eq: Any = None,
    method: str = "new",
    feasibility_first: bool = False,
    rank_method: RankMethod = "auto",
    lp_form: str = "stiemke",
    max_feasibility_tests: int | None = None,
    tol: Tolerance = DEFAULT_TOLERANCE,
    backend: HighsBackend | None = None,
    time_limit: float | None = None,
) -> UnboundednessResult:
    """Does the cell ``{x : A x >= b, A_eq x = b_eq}`` contain a ray? A certified answer.

    Parameters
    ----------
    A : (n, d) array_like
        Inequality rows; ``n`` may be 0 (pass shape ``(0, d)``).
    b : (n,) array_like or None
        Right-hand sides. ``None`` (with ``b_eq`` also ``None``) tests the homogeneous cone
        ``{A x >= 0, A_eq x = 0}`` and skips the point LP; otherwise a point of the cell is found
        first and an empty cell gives status ``EMPTY``.
    A_eq : (m, d) array_like or None
        Equality rows.
    b_eq : (m,) array_like or None
        Their right-hand sides.
    method : {"new", "simple"}
        §3.3 (rank step, combined direction, one LP) or §3.2 (up to ``2 d`` LPs).
    feasibility_first : bool
        New test only: run the LP before the rank step.
    rank_method : {"auto", "svd", "qr"}
        New test only: factorisation of the rank step.
    lp_form : {"stiemke", "box", "equality"}
        New test only: first formulation of step 3 (the others are its fallbacks). ``"stiemke"``
        solves the Farkas dual of the paper's LP (multipliers as variables, d rows),
        ``"box"`` is ``max a*.x, A x >= 0, -1 <= x <= 1``, ``"equality"`` the paper's
        ``{A x >= 0, a*.x = 1}``.
    max_feasibility_tests : int or None
        Simple test only: budget of feasibility tests (status ``UNKNOWN`` when exhausted).
    tol : Tolerance
    backend : HighsBackend or None
        LP back end; defaults to the calling thread's shared one.
    time_limit : float or None
        Seconds for all the LPs of the test together (:meth:`HighsBackend.limit`). When one
        stops on it and nothing is decided, the status is ``UNKNOWN`` with
        ``stats.decided_by == "time_limit"`` (:attr:`UnboundednessResult.time_limited`): never a
        decided status. ``None``: no limit of its own (an enclosing ``backend.limit`` holds).

    Returns
    -------
    UnboundednessResult
        Certificates refer to the caller's rows.

    Raises
    ------
    InputError
        Wrong shapes, non-finite entries, mismatched right-hand sides, unknown options.
    """
    _choice("method", method, METHODS)
    _choice("rank_method", rank_method, RANK_METHODS)
    _choice("lp_form", lp_form, LP_FORMS)
    t_start = time.perf_counter()
    sys = normalise(A, b, A_eq, b_eq, tol)
    be = backend if backend is not None else default_backend()
    limited0 = be.time_limited
    with be.limit(time_limit):
        result = _test(
            sys,
            A,
            b,
            b_eq,
            method,
            feasibility_first,
            rank_method,
            lp_form,
            max_feasibility_tests,
            tol,
            be,
            t_start,
        )
    undecided = result.status in (UStatus.NUMERICAL, UStatus.UNKNOWN)
    if undecided and be.time_limited > limited0:
        st = result.stats
        stats = UnboundednessStats(
            st.method,
            st.feasibility_tests,
            st.lp_calls,
            TIME_LIMIT,
            st.rank,
            st.seconds,
            st.attempts,
        )
        return UnboundednessResult(UStatus.UNKNOWN, None, result.point, None, stats)
    return result


def _test(
    sys: LinearSystem,
    A: Any,
    b: Any,
    b_eq: Any,
    method: str,
    feasibility_first: bool,
    rank_method: RankMethod,
    lp_form: str,
    max_feasibility_tests: int | None,
    tol: Tolerance,
    be: HighsBackend,
    t_start: float,
) -> UnboundednessResult:
    """:func:`unboundedness_test` on the normalised system ``sys``."""
    calls0 = be.calls
    seconds: dict[str, float] = {}
    point = None
    attempts: tuple[str, ...] = ()
    if b is not None or b_eq is not None:
        t = time.perf_counter()
        feas = solve_feasibility(sys, tol, be)
        seconds["point"] = time.perf_counter() - t
        attempts = tuple(f"point/{a}" for a in feas.attempts)
        if feas.status is not LPStatus.FEASIBLE:
            status = UStatus.EMPTY if feas.status is LPStatus.INFEASIBLE else UStatus.NUMERICAL
            cert = None
            if status is UStatus.EMPTY:
                if sys.zero_violation is not None:
                    y, w = np.zeros(sys.n_in), np.zeros(sys.m_in)
                    if sys.zero_violation_eq:
                        bz = np.asarray(b_eq, dtype=np.float64)[sys.zero_violation]
                        w[sys.zero_violation] = np.sign(bz)
                    else:
                        y[sys.zero_violation] = 1.0
                else:
                    assert feas.farkas is not None
                    y, w = sys.unscale(*feas.farkas)
                cert = EmptyCertificate(y, w)
            seconds["total"] = time.perf_counter() - t_start
            stats = UnboundednessStats(method, 0, be.calls - calls0, "point", -1, seconds, attempts)
            return UnboundednessResult(status, None, None, cert, stats)
        point = feas.point
    if method == "new":
        out = new_test(
            sys,
            tol,
            be,
            feasibility_first=feasibility_first,
            rank_method=rank_method,
            lp_form=lp_form,
        )
    else:
        out = simple_test(sys, tol, be, max_tests=max_feasibility_tests)
    seconds.update(out.seconds)
    certificate: BoundedCertificate | None = None
    if out.status is UStatus.BOUNDED:
        assert out.z is not None and out.w is not None
        z, w = sys.unscale(out.z, out.w, fill=1.0)
        certificate = BoundedCertificate(z, w, out.conditioning)
    seconds["total"] = time.perf_counter() - t_start
    stats = UnboundednessStats(
        method,
        out.feasibility_tests,
        be.calls - calls0,
        out.decided_by,
        out.rank,
        seconds,
        attempts + out.attempts,
    )
    return UnboundednessResult(out.status, out.direction, point, certificate, stats)


def check_result(
    A: Any,
    b: Any,
    A_eq: Any,
    b_eq: Any,
    result: UnboundednessResult,
    tol: Tolerance = DEFAULT_TOLERANCE,
) -> bool:
    """Re-check a result's certificates against the caller's arrays, with numpy only.

    ``UNBOUNDED`` needs a valid direction (and a valid point when one is returned), ``BOUNDED``
    a valid Stiemke certificate, ``EMPTY`` a valid Farkas certificate. ``NUMERICAL`` and
    ``UNKNOWN`` claim nothing and check trivially.

    Examples
    --------
    >>> A = [[1.0, 0.0], [0.0, 1.0]]
    >>> check_result(A, None, None, None, unboundedness_test(A))
    True
    """
    Am = np.asarray(A, dtype=np.float64)
    Am = Am.reshape(-1, Am.shape[-1]) if Am.ndim == 2 else Am
    E = None if A_eq is None else np.asarray(A_eq, dtype=np.float64).reshape(-1, Am.shape[1])
    bv = None if b is None else np.asarray(b, dtype=np.float64)
    ev = None if b_eq is None else np.asarray(b_eq, dtype=np.float64)
    ok = True
    if result.point is not None:
        ok &= check_point(Am, bv, E, ev, result.point, tol)
    if result.status is UStatus.UNBOUNDED:
        return ok and result.direction is not None and check_direction(Am, E, result.direction, tol)
    if result.status is UStatus.BOUNDED:
        c = result.certificate
        return ok and isinstance(c, BoundedCertificate) and check_bounded(Am, E, c.z, c.w, tol)
    if result.status is UStatus.EMPTY:
        c = result.certificate
        return isinstance(c, EmptyCertificate) and check_farkas(Am, bv, E, ev, c.y, c.w, tol)
    return ok
