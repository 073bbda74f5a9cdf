"""The new unboundedness test (paper §3.3, Table 1): one homogeneous solve, one feasibility LP.

On a normalised system ``{A x >= 0, A_eq x = 0}`` (unit rows, the cone ``S0`` of Lemma 1):

1. **Rank step.** If ``M = [A; A_eq]`` is rank deficient, a null vector ``u`` of ``M`` is a
   direction (``A u = 0``): unbounded. This step is essential: with rows ``(-1, 0), (2, 0)``
   the combined direction below is ``(1, 0)`` and step 3 alone would answer "bounded".
2. **Combined direction** ``a* = sum of the rows of A``. If ``a* = 0``, ``z = 1`` is a Stiemke
   certificate: bounded. (Equality rows are orthogonal to every direction and add nothing.)
3. **One LP.** With full rank, ``S0 != {0}`` iff some ``u`` in ``S0`` has ``a*.u > 0``
   (Lemma 2). The paper's formulation is ``C = {A x >= 0, A_eq x = 0, a*.x = 1}``; HiGHS answers
   ``Unknown`` on it for large bounded cells (measured: 11 of 12 at d = 200, n = 500). The
   default here is its Farkas alternative, the **Stiemke LP**
   ``{y >= 0, w : A^T y + A_eq^T w = -a*}``: feasible iff ``C`` is infeasible. Its solution is
   the bounded certificate ``z = 1 + y > 0`` (``A^T z + A_eq^T w = 0``) and, when it is
   infeasible, HiGHS' dual ray is the direction. It has ``d`` rows instead of ``n + m``, and was
   measured faster than ``C`` on every cell tried. Fallbacks, in order: the **box LP**
   ``max a*.x, A x >= 0, A_eq x = 0, -1 <= x <= 1`` (always feasible; at optimum 0 the row
   duals give ``z = 1 - y``), the paper's ``C`` (its Farkas ray gives ``z = y + lambda``), and
   the box LP with the interior-point solver; when no certificate checks, "numerical".

Option ``feasibility_first`` runs step 3 before step 1 (§5.1 notes that the LP can be the
cheaper step); a positive optimum then decides without the factorisation.

Examples
--------
>>> import numpy as np
>>> from assemblyplan.lp.system import normalise
>>> from assemblyplan.lp.new import new_test
>>> new_test(normalise(np.array([[-1.0, 0.0], [2.0, 0.0]]))).decided_by
'rank'
>>> new_test(normalise(np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, -1.0]]))).status.value
'bounded'
>>> o = new_test(normalise(np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 2.0]])))
>>> o.status.value, o.decided_by
('unbounded', 'lp')
"""

from __future__ import annotations

import time

import numpy as np
from numpy.typing import NDArray

from assemblyplan.lp.certificates import check_bounded_unit, check_direction_unit
from assemblyplan.lp.highs import HighsBackend, RawSolution, default_backend
from assemblyplan.lp.outcome import TIME_LIMIT, HomogeneousOutcome, UStatus
from assemblyplan.lp.rank import RankMethod, rank_step
from assemblyplan.lp.status import LPStatus
from assemblyplan.lp.system import LinearSystem
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["LP_FORMS", "combined_direction", "new_test", "step3"]

FloatArray = NDArray[np.float64]
LP_FORMS = ("stiemke", "box", "equality")


def combined_direction(A: FloatArray) -> FloatArray:
    """Step 2: the combined direction ``a* = sum_i a_i`` of the (unit) inequality rows."""
    return A.sum(axis=0) if len(A) else np.zeros(A.shape[1])


def _solve_form(
    sys: LinearSystem, astar: FloatArray, form: str, solver: str, be: HighsBackend
) -> RawSolution:
    n, d = sys.A.shape
    m = len(sys.A_eq)
    if form == "stiemke":
        # Variables (y >= 0, w free), d rows: A^T y + A_eq^T w = -a*. Basis size d, not n + m.
        T = np.hstack([sys.A.T, sys.A_eq.T]) if m else np.ascontiguousarray(sys.A.T)
        lo = np.concatenate([np.zeros(n), np.full(m, -np.inf)])
        return be.solve(
            np.zeros(n + m),
            T,
            -astar,
            -astar,
            lo,
            None,
            solver=solver,
            presolve=solver == "ipm",
        )
    if form == "box":
        M = sys.stacked()
        lo = np.zeros(n + m)
        up = np.concatenate([np.full(n, np.inf), np.zeros(m)])
        ones = np.ones(d)
        return be.solve(
            astar,
            M,
            lo,
            up,
            -ones,
            ones,
            maximize=True,
            solver=solver,
            presolve=solver == "ipm",
            want_ray=False,
        )
    M = np.vstack([sys.A, sys.A_eq, astar[None, :]])
    lo = np.concatenate([np.zeros(n + m), [1.0]])
    up = np.concatenate([np.full(n, np.inf), np.zeros(m), [1.0]])
    return be.solve(
        np.zeros(d),
        M,
        lo,
        up,
        solver=solver,
        presolve=solver == "ipm",
    )


def _read(
    sys: LinearSystem, astar: FloatArray, form: str, raw: RawSolution, tol: Tolerance
) -> tuple[str, FloatArray | None, FloatArray | None, FloatArray | None]:
    """Turn a raw answer into ("unbounded", u) or ("bounded", z, w), checked; else ("", ...)."""
    n = len(sys.A)
    if form == "stiemke":
        if raw.status is LPStatus.FEASIBLE and raw.x is not None:
            z, w = 1.0 + np.maximum(raw.x[:n], 0.0), raw.x[n:]
            if check_bounded_unit(sys.A, sys.A_eq, z, w, tol, rank_known=True):
                return "bounded", None, z, w
        elif raw.status is LPStatus.INFEASIBLE and raw.dual_ray is not None:
            r = raw.dual_ray
            norm = float(np.linalg.norm(r))
            for sign in (1.0, -1.0):
                u = sign * r / norm if norm > 0 else r
                if float(astar @ u) > 0 and check_direction_unit(sys.A, sys.A_eq, u, tol):
                    return "unbounded", u, None, None
        return "", None, None, None
    if raw.status is LPStatus.FEASIBLE and raw.x is not None:
        x = raw.x
        if form == "box" and raw.objective <= tol.ray:
            if raw.row_dual is not None:
                y = raw.row_dual
                for sign in (-1.0, 1.0):
                    z, w = 1.0 + sign * y[:n], sign * y[n:]
                    if check_bounded_unit(sys.A, sys.A_eq, z, w, tol, rank_known=True):
                        return "bounded", None, z, w
            return "", None, None, None
        norm = float(np.linalg.norm(x))
        if norm > 0:
            u = x / norm
            if check_direction_unit(sys.A, sys.A_eq, u, tol):
                return "unbounded", u, None, None
        return "", None, None, None
    if form == "equality" and raw.status is LPStatus.INFEASIBLE and raw.dual_ray is not None:
        r = raw.dual_ray
        for sign in (1.0, -1.0):
            y, w, lam = sign * r[:n], sign * r[n:-1], sign * r[-1]
            if lam > 0:
                z = y + lam
                if check_bounded_unit(sys.A, sys.A_eq, z, w, tol, rank_known=True):
                    return "bounded", None, z, w
    return "", None, None, None


def step3(
    sys: LinearSystem,
    astar: FloatArray,
    tol: Tolerance,
    be: HighsBackend,
    lp_form: str = "stiemke",
) -> tuple[str, FloatArray | None, FloatArray | None, FloatArray | None, list[str]]:
    """Step 3 with its fallbacks; assumes full rank. Returns (verdict, u, z, w, attempts).

    The form asked for runs first (dual simplex, presolve off), then the others in the order
    stiemke, box, equality, and last the box LP with the interior-point solver; a solve stopped
    by its time limit ends the chain (undecided).
    """
    plan = [(lp_form, "simplex")]
    plan += [(f, "simplex") for f in LP_FORMS if f != lp_form]
    plan.append(("box", "ipm"))
    attempts: list[str] = []
    for form, solver in plan:
        raw = _solve_form(sys, astar, form, solver, be)
        verdict, u, z, w = _read(sys, astar, form, raw, tol)
        attempts.append(f"{form}/{solver}:{raw.highs_status}" + ("" if verdict else "(rejected)"))
        if verdict:
            return verdict, u, z, w, attempts
        if raw.time_limited:  # no time for the fallbacks
            break
    return "", None, None, None, attempts


def new_test(
    sys: LinearSystem,
    tol: Tolerance = DEFAULT_TOLERANCE,
    backend: HighsBackend | None = None,
    *,
    feasibility_first: bool = False,
    rank_method: RankMethod = "auto",
    lp_form: str = "stiemke",
) -> HomogeneousOutcome:
    """The new test on the homogeneous cone of a normalised system.

    Parameters
    ----------
    sys : LinearSystem
        Unit rows; right-hand sides are ignored (the cone ``S0``).
    tol : Tolerance
    backend : HighsBackend or None
    feasibility_first : bool
        Run the LP (step 3) before the rank step.
    rank_method : {"auto", "svd", "qr"}
    lp_form : {"stiemke", "box", "equality"}
        Formulation of step 3 tried first.

    Returns
    -------
    HomogeneousOutcome
    """
    be = backend if backend is not None else default_backend()
    A, E = sys.A, sys.A_eq
    seconds: dict[str, float] = {}
    tests = 0
    lp_verdict: tuple[str, FloatArray | None, FloatArray | None, FloatArray | None] | None = None
    attempts: list[str] = []

    def run_lp() -> tuple[str, FloatArray | None, FloatArray | None, FloatArray | None]:
        nonlocal tests
        t = time.perf_counter()
        astar = combined_direction(A)
        verdict, u, z, w, att = step3(sys, astar, tol, be, lp_form)
        attempts.extend(att)
        tests += 1
        seconds["lp"] = time.perf_counter() - t
        return verdict, u, z, w

    if feasibility_first and len(A):
        lp_verdict = run_lp()
        if lp_verdict[0] == "unbounded":
            return HomogeneousOutcome(
                UStatus.UNBOUNDED,
                lp_verdict[1],
                decided_by="lp",
                feasibility_tests=tests,
                seconds=seconds,
                attempts=tuple(attempts),
            )
    if be.out_of_time():  # no time for the factorisation (nor for the LP)
        return HomogeneousOutcome(
            UStatus.UNKNOWN,
            decided_by=TIME_LIMIT,
            feasibility_tests=tests,
            seconds=seconds,
            attempts=tuple(attempts),
        )
    t = time.perf_counter()
    rs = rank_step(sys.stacked(), tol, rank_method)
    seconds["rank"] = time.perf_counter() - t
    if rs.null_vector is not None:
        u = rs.null_vector
        if check_direction_unit(A, E, u, tol):
            return HomogeneousOutcome(
                UStatus.UNBOUNDED,
                u,
                decided_by="rank",
                rank=rs.rank,
                feasibility_tests=tests,
                seconds=seconds,
                attempts=tuple(attempts),
            )
        return HomogeneousOutcome(
            UStatus.NUMERICAL,
            decided_by="rank",
            rank=rs.rank,
            seconds=seconds,
            attempts=(*attempts, "rank:null vector rejected"),
        )
    t = time.perf_counter()
    astar = combined_direction(A)
    n = len(A)
    small = float(np.abs(astar).max(initial=0.0)) <= tol.dual * max(n, 1)
    seconds["combine"] = time.perf_counter() - t
    if small:
        z, w = np.ones(n), np.zeros(len(E))
        if check_bounded_unit(A, E, z, w, tol, rank_known=True):
            return HomogeneousOutcome(
                UStatus.BOUNDED,
                None,
                z,
                w,
                rs.conditioning,
                "combined_direction",
                rs.rank,
                tests,
                seconds,
                tuple(attempts),
            )
    if lp_verdict is None:
        lp_verdict = run_lp()
    verdict, ul, zl, wl = lp_verdict
    if verdict == "unbounded":
        return HomogeneousOutcome(
            UStatus.UNBOUNDED,
            ul,
            decided_by="lp",
            rank=rs.rank,
            feasibility_tests=tests,
            seconds=seconds,
            attempts=tuple(attempts),
        )
    if verdict == "bounded":
        return HomogeneousOutcome(
            UStatus.BOUNDED,
            None,
            zl,
            wl,
            rs.conditioning,
            "lp",
            rs.rank,
            tests,
            seconds,
            tuple(attempts),
        )
    return HomogeneousOutcome(
        UStatus.NUMERICAL,
        decided_by="lp",
        rank=rs.rank,
        feasibility_tests=tests,
        seconds=seconds,
        attempts=tuple(attempts),
    )
