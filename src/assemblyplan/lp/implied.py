"""Is an inequality implied by a cone? ``c.x >= 0`` for every ``x`` with ``A x >= 0, A_eq x = 0``.

By Farkas' lemma it is exactly when ``c`` is a nonnegative combination of the rows of ``A``
plus any combination of the rows of ``A_eq``: one feasibility LP in the multipliers
``{y >= 0, w : A^T y + A_eq^T w = c}``. Its solution is the certificate of "implied"; when it is
infeasible, HiGHS' dual ray is a counterexample ``x`` of the cone with ``c.x < 0``. Both are
checked; when neither checks, the answer is ``UNKNOWN`` (the caller must then keep the
constraint: an implied inequality is only ever used to drop work, never to conclude).

Used by the m-handed heuristic of §4.2.1 (projecting the cell of the nonseparated pairs into a
separated pair's plane and dropping the disjunctions it settles).

Examples
--------
>>> import numpy as np
>>> from assemblyplan.lp.implied import implied_inequality
>>> A = np.array([[1.0, 0.0], [0.0, 1.0]])
>>> implied_inequality(A, None, np.array([1.0, 2.0])).value
'feasible'
>>> implied_inequality(A, None, np.array([1.0, -2.0])).value
'infeasible'
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from assemblyplan.lp.highs import HighsBackend, default_backend
from assemblyplan.lp.status import LPStatus
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["implied_inequality"]

FloatArray = NDArray[np.float64]


def implied_inequality(
    A: FloatArray,
    A_eq: FloatArray | None,
    c: FloatArray,
    tol: Tolerance = DEFAULT_TOLERANCE,
    backend: HighsBackend | None = None,
) -> LPStatus:
    """Whether ``c.x >= 0`` holds on the cone ``{A x >= 0, A_eq x = 0}``.

    Parameters
    ----------
    A : (n, d) float array
    A_eq : (m, d) float array or None
    c : (d,) float array
    tol : Tolerance
    backend : HighsBackend or None

    Returns
    -------
    LPStatus
        ``FEASIBLE``: implied (checked multipliers); ``INFEASIBLE``: not implied (a checked
        counterexample direction exists); ``UNKNOWN``: undecided.
    """
    be = backend if backend is not None else default_backend()
    d = A.shape[1]
    E = np.zeros((0, d)) if A_eq is None else A_eq
    n, m = len(A), len(E)
    cn = float(np.linalg.norm(c))
    if cn == 0.0:
        return LPStatus.FEASIBLE
    # unit rows, so that the tolerances mean the same everywhere
    an = np.linalg.norm(A, axis=1) if n else np.ones(0)
    en = np.linalg.norm(E, axis=1) if m else np.ones(0)
    keep_a, keep_e = an > 0, en > 0
    Au, Eu, cu = A[keep_a] / an[keep_a, None], E[keep_e] / en[keep_e, None], c / cn
    n, m = len(Au), len(Eu)
    T = np.hstack([Au.T, Eu.T])
    lo = np.concatenate([np.zeros(n), np.full(m, -np.inf)])
    for solver, presolve in (("simplex", False), ("ipm", True)):
        raw = be.solve(np.zeros(n + m), T, cu, cu, lo, None, solver=solver, presolve=presolve)
        if raw.status is LPStatus.FEASIBLE and raw.x is not None:
            y, w = np.maximum(raw.x[:n], 0.0), raw.x[n:]
            size = float(np.abs(y).sum() + np.abs(w).sum())
            if float(np.abs(y @ Au + w @ Eu - cu).max()) <= tol.dual * max(size, 1.0):
                return LPStatus.FEASIBLE
        elif raw.status is LPStatus.INFEASIBLE and raw.dual_ray is not None:
            r = raw.dual_ray
            norm = float(np.linalg.norm(r))
            for sign in (1.0, -1.0):
                x = sign * r / norm if norm > 0 else r
                ok_cone = np.all(Au @ x >= -tol.feasibility) and np.all(
                    np.abs(Eu @ x) <= tol.feasibility
                )
                if ok_cone and float(cu @ x) < -tol.feasibility:
                    return LPStatus.INFEASIBLE
    return LPStatus.UNKNOWN
