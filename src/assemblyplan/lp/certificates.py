"""Certificates that plain numpy can check (paper §3; Farkas and Stiemke alternatives).

Every answer of the LP layer carries one, and every answer is checked before it is returned:

* a **point** ``x`` of ``{A x >= b, A_eq x = b_eq}``: the cell is nonempty;
* a **direction** ``u``, ``|u| = 1``, with ``A u >= 0`` and ``A_eq u = 0``: the cell is unbounded
  (Lemma 1 of the paper: ``u`` is a point of the homogeneous cell ``S0`` other than 0);
* **Farkas multipliers** ``y >= 0, w`` with ``A^T y + A_eq^T w = 0`` and ``b.y + b_eq.w > 0``: the
  cell is empty;
* a **Stiemke certificate**: full column rank of ``[A; A_eq]`` plus ``z > 0`` (strictly, every
  entry) and ``w`` with ``A^T z + A_eq^T w = 0``. Then ``A u >= 0, A_eq u = 0`` gives
  ``z.(A u) = 0``, so ``A u = 0``, so ``u = 0`` by the rank: the cell is bounded.

All checks scale every row to unit norm first, so the thresholds of :class:`Tolerance` are
relative to unit rows. The ``*_unit`` variants take rows that are already unit and skip that.

Examples
--------
>>> import numpy as np
>>> from assemblyplan.lp.certificates import check_bounded, check_direction
>>> A = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, -1.0]])
>>> check_bounded(A, None, np.array([1.0, 1.0, 1.0]), np.zeros(0))
True
>>> check_direction(A[:2], None, np.array([0.6, 0.8]))
True
>>> check_direction(A, None, np.array([0.6, 0.8]))
False
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = [
    "check_bounded",
    "check_bounded_unit",
    "check_direction",
    "check_direction_unit",
    "check_farkas",
    "check_farkas_unit",
    "check_point",
    "check_point_unit",
    "full_column_rank",
]

FloatArray = NDArray[np.float64]


def _unit(A: FloatArray | None, d: int) -> tuple[FloatArray, FloatArray]:
    if A is None:
        return np.zeros((0, d)), np.ones(0)
    A = np.asarray(A, dtype=np.float64).reshape(-1, d)
    norms = np.sqrt(np.einsum("ij,ij->i", A, A))
    safe = np.where(norms > 0, norms, 1.0)
    return A / safe[:, None], safe


def _vec(v: FloatArray | None, n: int) -> FloatArray:
    return np.zeros(n) if v is None else np.asarray(v, dtype=np.float64).reshape(n)


def _nonzero_rows(A: FloatArray, tol: Tolerance) -> NDArray[np.bool_]:
    """The rows that are not zero under the rule of :func:`assemblyplan.lp.system.normalise`."""
    return np.sqrt(np.einsum("ij,ij->i", A, A)) > tol.zero_row


def _slack(b: FloatArray, tol: Tolerance) -> FloatArray:
    """The violation a point may show on rows with right-hand sides ``b`` (unit rows)."""
    return tol.feasibility + tol.roundoff * np.abs(b)


def check_point_unit(
    A: FloatArray,
    b: FloatArray,
    A_eq: FloatArray,
    b_eq: FloatArray,
    x: FloatArray,
    tol: Tolerance = DEFAULT_TOLERANCE,
) -> bool:
    """Check a point against unit rows: row ``i`` violated by at most ``slack(b_i)``.

    ``slack(b_i) = tol.feasibility + tol.roundoff * |b_i|``: absolute in the system's units (the
    planners' systems are normalised so that the largest part has size 1) plus the round-off
    of that row's own right-hand side. Never relative to the largest right-hand side, so the
    rows of a part far away loosen nothing.
    """
    if not np.all(np.isfinite(x)):
        return False
    slack = _slack(b, tol)
    slack_eq = _slack(b_eq, tol)
    return bool(np.all(A @ x >= b - slack) and np.all(np.abs(A_eq @ x - b_eq) <= slack_eq))


def check_direction_unit(
    A: FloatArray, A_eq: FloatArray, u: FloatArray, tol: Tolerance = DEFAULT_TOLERANCE
) -> bool:
    """Check a direction against unit rows: ``|u| = 1``, ``A u >= -feas``, ``|A_eq u| <= feas``.

    ``|u| = 1`` within ``tol.length``; ``feas`` is ``tol.feasibility``.
    """
    if not np.all(np.isfinite(u)) or abs(float(np.linalg.norm(u)) - 1.0) > tol.length:
        return False
    f = tol.feasibility
    return bool(np.all(A @ u >= -f) and np.all(np.abs(A_eq @ u) <= f))


def check_farkas_unit(
    A: FloatArray,
    b: FloatArray,
    A_eq: FloatArray,
    b_eq: FloatArray,
    y: FloatArray,
    w: FloatArray,
    tol: Tolerance = DEFAULT_TOLERANCE,
) -> bool:
    """Check Farkas multipliers against unit rows.

    ``y >= 0``; ``|A^T y + A_eq^T w|_inf <= dual * S`` with ``S = |y|_1 + |w|_1``; and
    ``b.y + b_eq.w > sum_i |y_i| slack(b_i)`` (the same over ``w``, ``slack`` as in
    :func:`check_point_unit`): the
    aggregated inequality ``0 >= b.y + b_eq.w`` is violated by more than the slacks that
    :func:`check_point_unit` allows the rows it combines. Rows with no multiplier do not count,
    so a large right-hand side elsewhere (a part far away) changes nothing.
    """
    if not (np.all(np.isfinite(y)) and np.all(np.isfinite(w))):
        return False
    s = float(np.abs(y).sum() + np.abs(w).sum())
    if s == 0.0 or np.any(y < -tol.positive * s):
        return False
    resid = A.T @ y + A_eq.T @ w
    slack = float(np.abs(y) @ _slack(b, tol) + np.abs(w) @ _slack(b_eq, tol))
    gap = float(b @ y + b_eq @ w)
    return bool(np.abs(resid).max(initial=0.0) <= tol.dual * s and gap > slack)


def full_column_rank(M: FloatArray, tol: Tolerance = DEFAULT_TOLERANCE) -> bool:
    """Whether the unit-row matrix ``M`` has full column rank (SVD, cutoff ``tol.rank``)."""
    d = M.shape[1]
    if M.shape[0] < d:
        return False
    s = np.linalg.svd(M, compute_uv=False)
    return bool(s[-1] > tol.rank * s[0])


def check_bounded_unit(
    A: FloatArray,
    A_eq: FloatArray,
    z: FloatArray,
    w: FloatArray,
    tol: Tolerance = DEFAULT_TOLERANCE,
    *,
    rank_known: bool | None = None,
) -> bool:
    """Check a Stiemke certificate against unit rows.

    Full column rank of ``[A; A_eq]`` (recomputed unless ``rank_known`` is given), every ``z``
    entry at least ``tol.positive * max(z)``, and ``|A^T z + A_eq^T w|_inf <= dual * S``.
    """
    full = rank_known
    if full is None:
        full = full_column_rank(np.vstack([A, A_eq]), tol)
    if not full:
        return False
    resid = z @ A
    size = float(np.abs(z).sum())
    if len(w):
        resid += w @ A_eq
        size += float(np.abs(w).sum())
    if not np.isfinite(size):  # catches nan and inf in z and w
        return False
    if len(z):
        top = float(z.max())
        if top <= 0 or float(z.min()) < tol.positive * top:
            return False
    return bool(float(np.abs(resid).max(initial=0.0)) <= tol.dual * max(size, 1.0))


def check_point(
    A: FloatArray,
    b: FloatArray | None,
    A_eq: FloatArray | None,
    b_eq: FloatArray | None,
    x: FloatArray,
    tol: Tolerance = DEFAULT_TOLERANCE,
) -> bool:
    """Whether ``x`` lies in ``{A x >= b, A_eq x = b_eq}`` within tolerance (caller's rows).

    Examples
    --------
    >>> import numpy as np
    >>> check_point(np.array([[2.0]]), np.array([2.0]), None, None, np.array([1.0]))
    True
    """
    x = np.asarray(x, dtype=np.float64)
    d = x.shape[0]
    An, s = _unit(A, d)
    En, se = _unit(A_eq, d)
    bn = _vec(b, len(s)) / s
    en = _vec(b_eq, len(se)) / se
    return check_point_unit(An, bn, En, en, x, tol)


def check_direction(
    A: FloatArray,
    A_eq: FloatArray | None,
    u: FloatArray,
    tol: Tolerance = DEFAULT_TOLERANCE,
) -> bool:
    """Whether the unit vector ``u`` satisfies ``A u >= 0`` and ``A_eq u = 0`` within tolerance."""
    u = np.asarray(u, dtype=np.float64)
    An, _ = _unit(A, u.shape[0])
    En, _ = _unit(A_eq, u.shape[0])
    return check_direction_unit(An, En, u, tol)


def check_farkas(
    A: FloatArray,
    b: FloatArray | None,
    A_eq: FloatArray | None,
    b_eq: FloatArray | None,
    y: FloatArray,
    w: FloatArray | None,
    tol: Tolerance = DEFAULT_TOLERANCE,
) -> bool:
    """Whether ``(y, w)`` proves ``{A x >= b, A_eq x = b_eq}`` empty (caller's rows).

    Examples
    --------
    >>> import numpy as np
    >>> A = np.array([[1.0], [-1.0]]); b = np.array([1.0, 0.0])
    >>> check_farkas(A, b, None, None, np.array([1.0, 1.0]), None)
    True
    """
    A = np.asarray(A, dtype=np.float64)
    d = A.shape[1]
    An, s = _unit(A, d)
    En, se = _unit(A_eq, d)
    yv = np.asarray(y, dtype=np.float64) * s
    wv = _vec(w, len(se)) * se
    return check_farkas_unit(An, _vec(b, len(s)) / s, En, _vec(b_eq, len(se)) / se, yv, wv, tol)


def check_bounded(
    A: FloatArray,
    A_eq: FloatArray | None,
    z: FloatArray,
    w: FloatArray | None,
    tol: Tolerance = DEFAULT_TOLERANCE,
) -> bool:
    """Whether ``(z, w)`` with the rank of ``[A; A_eq]`` proves the cone ``{A u >= 0}`` is ``{0}``.

    Zero rows of ``A`` are ignored (they constrain nothing), whatever their multiplier.
    """
    A = np.asarray(A, dtype=np.float64)
    d = A.shape[1]
    An, s = _unit(A, d)
    En, se = _unit(A_eq, d)
    nonzero = _nonzero_rows(A, tol)
    zv = np.asarray(z, dtype=np.float64) * s
    wv = _vec(w, len(se)) * se
    live = _nonzero_rows(En * se[:, None], tol)
    return check_bounded_unit(An[nonzero], En[live], zv[nonzero], wv[live], tol)
