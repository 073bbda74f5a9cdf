"""Step 1 of the new unboundedness test (paper §3.3, Table 1): the homogeneous system ``M x = 0``.

A rank-revealing factorisation with a relative cutoff decides whether ``M x = 0`` has a nontrivial
solution and returns one of unit length. Two methods: SVD (the paper's choice, §5) and pivoted QR
of ``M^T`` (measured 2-4 times faster for d >= 200 on this kind of machine, same verdicts).

Examples
--------
>>> import numpy as np
>>> from assemblyplan.lp.rank import rank_step
>>> r = rank_step(np.array([[-1.0, 0.0], [2.0, 0.0]]) / np.array([[1.0], [2.0]]))
>>> r.rank, np.round(np.abs(r.null_vector), 12).tolist()
(1, [0.0, 1.0])
>>> rank_step(np.eye(2)).null_vector is None
True
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["RankMethod", "RankStep", "gram_rank_bound", "rank_step"]

FloatArray = NDArray[np.float64]
RankMethod = Literal["auto", "svd", "qr"]
RANK_METHODS = ("auto", "svd", "qr")


@dataclass(frozen=True, slots=True)
class RankStep:
    """Outcome of the rank step.

    Attributes
    ----------
    rank : int
        Numerical rank of ``M``.
    null_vector : (d,) float array or None
        A unit vector with ``M x = 0`` (within the cutoff) when ``rank < d``.
    conditioning : float
        Smallest over largest singular value (SVD), a certified lower bound on it (Gram), or
        ``|R_kk| / |R_00|`` (QR); 0 when rank deficient.
    method : str
        ``"gram"``, ``"svd"``, ``"qr"``, or ``"none"`` (no rows).
    """

    rank: int
    null_vector: FloatArray | None
    conditioning: float
    method: str


def gram_rank_bound(M: FloatArray) -> float:
    """A certified lower bound on ``s_min(M) / s_max(M)`` for unit rows, or 0.

    With ``G = M^T M = L L^T`` (Cholesky), ``s_min^2 = lambda_min(G) >= 1 / |L^-1|_F^2`` and
    ``s_max^2 <= trace(G) = k`` (unit rows), so ``s_min / s_max >= 1 / (|L^-1|_F sqrt(k))``.
    Costs a d x d factorisation instead of an SVD of the k x d matrix. Returns 0 when the
    Cholesky factorisation fails (rank deficient or too ill-conditioned to tell).

    Examples
    --------
    >>> import numpy as np
    >>> bool(0.0 < gram_rank_bound(np.eye(3)) <= 1.0)
    True
    >>> gram_rank_bound(np.array([[1.0, 0.0], [1.0, 0.0]]))
    0.0
    """
    from scipy.linalg import lapack  # direct LAPACK: numpy.linalg costs 5 us a call here

    G = M.T @ M
    L, info = lapack.dpotrf(G, lower=1, clean=1)  # clean: the upper triangle is zeroed
    if info != 0:
        return 0.0
    Linv, info = lapack.dtrtri(L, lower=1)
    if info != 0:
        return 0.0
    flat = Linv.ravel()
    f2 = float(flat @ flat)
    if not np.isfinite(f2) or f2 <= 0.0:
        return 0.0
    return float(1.0 / np.sqrt(f2 * M.shape[0]))


def rank_step(
    M: FloatArray, tol: Tolerance = DEFAULT_TOLERANCE, method: RankMethod = "auto"
) -> RankStep:
    """Rank of ``M`` (rows of unit norm) and, if deficient, a unit null vector.

    Parameters
    ----------
    M : (k, d) float array
        The stacked inequality and equality rows (unit norm, no zero rows).
    tol : Tolerance
        ``tol.rank`` is the relative cutoff. The Gram fast path decides only when its certified
        bound on ``s_min / s_max`` is at least ``tol.gram_trust``: the Gram matrix is formed in
        floating point with errors near ``k * eps``, so it cannot resolve conditioning much
        below ``sqrt(eps)``; anything smaller goes to the SVD.
    method : {"auto", "svd", "qr"}
        ``"auto"`` first tries the Gram fast path (:func:`gram_rank_bound`), which certifies
        full rank of well-conditioned systems with one d x d Cholesky factorisation; when it
        cannot, it takes SVD below d = 100 and pivoted QR from there on.

    Returns
    -------
    RankStep
    """
    k, d = M.shape
    if k == 0:
        e = np.zeros(d)
        e[0] = 1.0
        return RankStep(0, e, 0.0, "none")
    if method == "auto":
        if k >= d:
            bound = gram_rank_bound(M)
            if bound >= tol.gram_trust:
                return RankStep(d, None, bound, "gram")
        method = "svd" if d < 100 else "qr"
    if method == "svd":
        if k > 2 * d:  # R of a QR has the singular values and right vectors of M, and is small
            M = np.asarray(np.linalg.qr(M, mode="r"))
        if k >= d:  # usually full rank: singular values first, vectors only when needed
            s = np.linalg.svd(M, compute_uv=False)
            r = int(np.count_nonzero(s > tol.rank * s[0]))
            if r == d:
                return RankStep(r, None, float(s[-1] / s[0]), "svd")
        _, s, vt = np.linalg.svd(M, full_matrices=True)
        r = int(np.count_nonzero(s > tol.rank * s[0]))
        return RankStep(r, vt[-1].copy(), 0.0, "svd")
    from scipy.linalg import qr

    q, rr, _ = qr(M.T, pivoting=True, mode="full")
    diag = np.abs(np.diag(rr))
    r = int(np.count_nonzero(diag > tol.rank * diag[0])) if len(diag) else 0
    cond = float(diag[-1] / diag[0]) if r == d else 0.0
    return RankStep(r, q[:, -1].copy() if r < d else None, cond, "qr")
