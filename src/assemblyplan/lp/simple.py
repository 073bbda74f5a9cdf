"""The simple unboundedness test (paper §3.2): up to ``2 d`` feasibility tests.

For each unit vector ``e_i`` and sign ``s``, test ``{A x >= 0, A_eq x = 0, x_i = s}``. Any
solution is a nonzero point of the homogeneous cone ``S0``, hence a direction (Lemma 1); when
all ``2 d`` tests are infeasible the cell is bounded. Each infeasible test ``(i, s)`` has Farkas
multipliers ``y >= 0, w`` with ``A^T y + A_eq^T w = -s e_i``; the ``d`` of them with
``s = sign(a*_i)`` combine into the same Stiemke certificate the new test gives:
``z = 1 + sum_i |a*_i| y_(i)``, since ``A^T z + A_eq^T w = a* - a* = 0`` (and the rows then span
every ``e_i``, so the rank is full).

Examples
--------
>>> import numpy as np
>>> from assemblyplan.lp.system import normalise
>>> from assemblyplan.lp.simple import simple_test
>>> o = simple_test(normalise(np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, -1.0]])))
>>> o.status.value, o.feasibility_tests
('bounded', 4)
>>> o = simple_test(normalise(np.array([[1.0, 0.0], [0.0, 1.0]])))
>>> o.status.value, o.feasibility_tests
('unbounded', 1)
"""

from __future__ import annotations

import time

import numpy as np
from numpy.typing import NDArray

from assemblyplan.lp.certificates import (
    check_bounded_unit,
    check_direction_unit,
    full_column_rank,
)
from assemblyplan.lp.highs import HighsBackend, default_backend
from assemblyplan.lp.outcome import TIME_LIMIT, HomogeneousOutcome, UStatus
from assemblyplan.lp.status import LPStatus
from assemblyplan.lp.system import LinearSystem
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["simple_test"]

FloatArray = NDArray[np.float64]


def _farkas_axis(
    A: FloatArray, E: FloatArray, ray: FloatArray | None, i: int, s: float, tol: Tolerance
) -> tuple[FloatArray, FloatArray] | None:
    """Normalise a dual ray to ``y >= 0, A^T y + E^T w = -s e_i``; ``None`` if it does not check."""
    if ray is None:
        return None
    n = len(A)
    for sign in (1.0, -1.0):
        y, w = sign * ray[:n], sign * ray[n:]
        size = float(np.abs(y).sum() + np.abs(w).sum())
        if size == 0 or np.any(y < -tol.positive * size):
            continue
        g = A.T @ y + E.T @ w
        mu = g[i]
        if mu * s >= 0:
            continue
        scale = abs(mu)
        y, w, g = np.maximum(y, 0.0) / scale, w / scale, g / scale
        g[i] += s
        if float(np.abs(g).max()) <= tol.dual * max(1.0, size / scale):
            return y, w
    return None


def _farkas_axis_lp(
    A: FloatArray, E: FloatArray, i: int, s: float, tol: Tolerance, be: HighsBackend
) -> tuple[FloatArray, FloatArray] | None:
    """Fallback: solve ``{y >= 0, A^T y + E^T w = -s e_i}`` for the multipliers directly."""
    n, d = A.shape
    m = len(E)
    M = np.hstack([A.T, E.T])
    rhs = np.zeros(d)
    rhs[i] = -s
    lo = np.concatenate([np.zeros(n), np.full(m, -np.inf)])
    raw = be.solve(np.zeros(n + m), M, rhs, rhs, lo, None, presolve=True, want_ray=False)
    if raw.status is not LPStatus.FEASIBLE or raw.x is None:
        return None
    y, w = np.maximum(raw.x[:n], 0.0), raw.x[n:]
    resid = A.T @ y + E.T @ w - rhs
    size = float(np.abs(y).sum() + np.abs(w).sum())
    return (y, w) if float(np.abs(resid).max()) <= tol.dual * max(1.0, size) else None


def simple_test(
    sys: LinearSystem,
    tol: Tolerance = DEFAULT_TOLERANCE,
    backend: HighsBackend | None = None,
    *,
    max_tests: int | None = None,
) -> HomogeneousOutcome:
    """The simple test on the homogeneous cone of a normalised system.

    Parameters
    ----------
    sys : LinearSystem
        Unit rows; right-hand sides are ignored.
    tol : Tolerance
    backend : HighsBackend or None
    max_tests : int or None
        Stop after this many feasibility tests (status ``UNKNOWN`` if undecided by then).

    Returns
    -------
    HomogeneousOutcome
    """
    be = backend if backend is not None else default_backend()
    A, E = sys.A, sys.A_eq
    n, d = A.shape
    M = sys.stacked()
    lo = np.zeros(len(M))
    up = np.concatenate([np.full(n, np.inf), np.zeros(len(E))])
    t0 = time.perf_counter()
    astar = A.sum(axis=0) if n else np.zeros(d)
    certs: dict[tuple[int, float], tuple[FloatArray, FloatArray]] = {}
    attempts: list[str] = []
    tests = 0
    undecided = False
    for i in range(d):
        for s in (1.0, -1.0):
            if max_tests is not None and tests >= max_tests:
                return HomogeneousOutcome(
                    UStatus.UNKNOWN,
                    decided_by="none",
                    feasibility_tests=tests,
                    seconds={"lp": time.perf_counter() - t0},
                    attempts=tuple(attempts),
                )
            if len(M) == 0:
                x = np.zeros(d)
                x[i] = s
                return HomogeneousOutcome(
                    UStatus.UNBOUNDED,
                    x,
                    decided_by="simple",
                    feasibility_tests=1,
                    seconds={"lp": time.perf_counter() - t0},
                )
            cl = np.full(d, -np.inf)
            cu = np.full(d, np.inf)
            cl[i] = cu[i] = s
            tests += 1
            cert = None
            for solver, presolve in (("simplex", False), ("ipm", True)):
                raw = be.solve(
                    np.zeros(d),
                    M,
                    lo,
                    up,
                    cl,
                    cu,
                    solver=solver,
                    presolve=presolve,
                )
                attempts.append(f"e{i}{'+' if s > 0 else '-'}/{solver}:{raw.highs_status}")
                if raw.time_limited:  # no time left for the other tests
                    return HomogeneousOutcome(
                        UStatus.UNKNOWN,
                        decided_by=TIME_LIMIT,
                        feasibility_tests=tests,
                        seconds={"lp": time.perf_counter() - t0},
                        attempts=tuple(attempts),
                    )
                if raw.status is LPStatus.FEASIBLE and raw.x is not None:
                    u = raw.x / float(np.linalg.norm(raw.x))
                    if check_direction_unit(A, E, u, tol):
                        return HomogeneousOutcome(
                            UStatus.UNBOUNDED,
                            u,
                            decided_by="simple",
                            feasibility_tests=tests,
                            seconds={"lp": time.perf_counter() - t0},
                            attempts=tuple(attempts),
                        )
                elif raw.status is LPStatus.INFEASIBLE:
                    cert = _farkas_axis(A, E, raw.dual_ray, i, s, tol)
                    if cert is None:
                        cert = _farkas_axis_lp(A, E, i, s, tol, be)
                    if cert is not None:
                        break
            if cert is None:
                undecided = True
            else:
                certs[(i, s)] = cert
    seconds = {"lp": time.perf_counter() - t0}
    if undecided:
        return HomogeneousOutcome(
            UStatus.NUMERICAL,
            decided_by="simple",
            feasibility_tests=tests,
            seconds=seconds,
            attempts=tuple(attempts),
        )
    z = np.ones(n)
    w = np.zeros(len(E))
    for i in range(d):
        if astar[i] != 0:
            y_i, w_i = certs[(i, 1.0 if astar[i] > 0 else -1.0)]
            z = z + abs(astar[i]) * y_i
            w = w + abs(astar[i]) * w_i
    s_ = np.linalg.svd(M, compute_uv=False)
    cond = float(s_[-1] / s_[0])
    if full_column_rank(M, tol) and check_bounded_unit(A, E, z, w, tol, rank_known=True):
        return HomogeneousOutcome(
            UStatus.BOUNDED, None, z, w, cond, "simple", d, tests, seconds, tuple(attempts)
        )
    return HomogeneousOutcome(
        UStatus.NUMERICAL,
        decided_by="simple",
        feasibility_tests=tests,
        seconds=seconds,
        attempts=(*attempts, "combined certificate rejected"),
    )
