"""Exact (rational) feasibility of ``{A x >= b, A_eq x = b_eq}`` for systems HiGHS leaves undecided.

Configurations on obstacle boundaries are the normal case off the grid (faces touching, a vertex
on an edge, parts touching several others at once), and the cells the D-node search asks about
there can be empty or nonempty by less than any floating-point tolerance (paper §5: the cells
of the configuration-space arrangement meet along their boundaries). The float chain of
:mod:`assemblyplan.lp.feasibility` then has no certificate it can check, and this module decides
the system exactly for the numbers actually given: every float is a dyadic rational, so each row
``[a_i, b_i]`` is scaled by a power of two to integers, and one Phase-I simplex in integer
arithmetic (rows kept fraction-free and divided by their gcd, Bland's rule, so it terminates)
solves the Farkas system

    ``y >= 0, w free:  A^T y + A_eq^T w = 0,  b.y + b_eq.w = 1``   (``d + 1`` rows).

Its optimum is 0 exactly when ``(y, w)`` is a Farkas certificate (the cell is empty); otherwise
the dual of Phase I, ``(pi_x, pi_0)`` with ``pi_0 > 0``, gives the point ``x = -pi_x / pi_0`` of
the cell (``A pi_x + b pi_0 <= 0``). Either answer is verified exactly before it is returned.
The tableau has only ``d + 1`` rows, one per variable, so the cost is a few pivots over the
columns (the rows of the system); a pivot count and a deadline bound it.

Examples
--------
>>> import numpy as np
>>> from assemblyplan.lp.exact import exact_feasibility
>>> r = exact_feasibility(np.array([[1.0], [-1.0]]), np.array([0.0, 1e-30]), None, None)
>>> y, _ = r.farkas  # scaled so that b.y = 1: x >= 0 plus -x >= 1e-30 gives 0 >= 1e-30
>>> r.status.value, y[0] == y[1] > 0
('infeasible', True)
>>> r = exact_feasibility(np.array([[1.0], [-1.0]]), np.array([0.0, -1e-30]), None, None)
>>> r.status.value, float(r.point[0])
('feasible', 0.0)
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.lp.status import LPStatus

__all__ = [
    "ExactCone",
    "ExactResult",
    "check_exact_farkas",
    "check_exact_point",
    "exact_cone",
    "exact_feasibility",
    "exact_nullvector",
]

FloatArray = NDArray[np.float64]

MAX_PIVOTS = 20_000
"""Pivots after which the exact solve gives up (``UNKNOWN``); Bland's rule needs far fewer on
the systems of the planners (tens)."""


@dataclass(frozen=True, slots=True)
class ExactResult:
    """An exactly decided feasibility question.

    Attributes
    ----------
    status : LPStatus
        ``FEASIBLE``, ``INFEASIBLE``, or ``UNKNOWN`` (out of pivots or time).
    point : tuple of Fraction or None
        A point of the cell, exactly (``FEASIBLE``).
    farkas : tuple of (tuple of Fraction, tuple of Fraction) or None
        Multipliers ``(y, w)`` of the caller's rows, exactly (``INFEASIBLE``).
    pivots : int
        Simplex pivots made.
    time_limited : bool
        ``UNKNOWN`` because the deadline passed.
    """

    status: LPStatus
    point: tuple[Fraction, ...] | None
    farkas: tuple[tuple[Fraction, ...], tuple[Fraction, ...]] | None
    pivots: int
    time_limited: bool = False


Rows = list[list[Fraction]]


def _fractions(M: FloatArray) -> Rows:
    return [[Fraction(v) for v in row] for row in M.tolist()]


def _integer_rows(rows: Rows) -> tuple[list[list[int]], list[int]]:
    """Each rational row times the positive integer (the lcm of its denominators) that makes
    it integral, and that integer per row."""
    out: list[list[int]] = []
    scales: list[int] = []
    for fr in rows:
        den = math.lcm(*(f.denominator for f in fr)) if fr else 1
        out.append([int(f * den) for f in fr])
        scales.append(den)
    return out, scales


def _reduce(row: list[int]) -> list[int]:
    g = math.gcd(*row)
    return row if g <= 1 else [v // g for v in row]


def _as_system(
    A: Any, b: Any, A_eq: Any, b_eq: Any
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    A = np.asarray(A, dtype=np.float64)
    d = A.shape[1]
    b = np.zeros(len(A)) if b is None else np.asarray(b, dtype=np.float64).reshape(len(A))
    E = np.zeros((0, d)) if A_eq is None else np.asarray(A_eq, dtype=np.float64).reshape(-1, d)
    e = np.zeros(len(E)) if b_eq is None else np.asarray(b_eq, dtype=np.float64).reshape(len(E))
    return A, b, E, e


@dataclass(frozen=True, slots=True)
class _PhaseOne:
    status: LPStatus  # INFEASIBLE: multipliers found; FEASIBLE: a point; UNKNOWN: stopped
    multipliers: tuple[list[Fraction], list[Fraction]] | None  # (y, w) of the given rows
    point: tuple[Fraction, ...] | None
    pivots: int
    time_limited: bool = False


def _phase_one(
    ineq: Rows,
    eq: Rows,
    d: int,
    deadline: float | None,
    max_pivots: int,
    clock: Callable[[], float],
) -> _PhaseOne:
    """Phase I on the Farkas system of ``{a_i . x >= b_i, e_k . x = f_k}`` (rows
    ``[a_i, b_i]`` of length ``d + 1``), fraction free."""
    rows, scales = _integer_rows(ineq)
    eq_rows, eq_scales = _integer_rows(eq)
    n, m = len(rows), len(eq_rows)
    # Columns: y (n), w+ (m), w- (m), artificials (d + 1); then the right-hand side.
    art = n + 2 * m
    ncol = art + d + 1
    tab: list[list[int]] = []
    for k in range(d + 1):  # row k < d: sum_i a_ik y_i = 0; row d: sum_i b_i y_i = 1
        row = [r[k] for r in rows] + [r[k] for r in eq_rows] + [-r[k] for r in eq_rows]
        row += [0] * (d + 1) + [1 if k == d else 0]
        row[art + k] = 1
        tab.append(row)
    basis = [art + k for k in range(d + 1)]
    # Phase-I objective (minimise the artificials' sum): reduced costs obj[:-1] / obj_den,
    # and obj[-1] / obj_den is minus the objective's value.
    obj = [-sum(tab[k][j] for k in range(d + 1)) for j in range(ncol + 1)]
    for k in range(d + 1):
        obj[art + k] = 0
    obj_den = 1
    pivots = 0
    while True:
        q = next((j for j in range(ncol) if obj[j] < 0), -1)  # Bland: the first improving column
        if q < 0:
            break
        if pivots >= max_pivots or (deadline is not None and clock() > deadline):
            return _PhaseOne(LPStatus.UNKNOWN, None, None, pivots, pivots < max_pivots)
        p = -1
        for k in range(d + 1):  # ratio test, ties to the smallest basic index (Bland)
            a = tab[k][q]
            if a <= 0:
                continue
            if p < 0:
                p = k
                continue
            lhs, rhs = tab[k][-1] * tab[p][q], tab[p][-1] * a
            if lhs < rhs or (lhs == rhs and basis[k] < basis[p]):
                p = k
        if p < 0:  # pragma: no cover - Phase I is bounded below by 0
            return _PhaseOne(LPStatus.UNKNOWN, None, None, pivots)
        prow = tab[p]
        a = prow[q]
        for k in range(d + 1):
            if k != p and tab[k][q] != 0:
                f = tab[k][q]
                tab[k] = _reduce([a * x - f * y for x, y in zip(tab[k], prow, strict=True)])
        f = obj[q]
        obj = [a * x - f * y for x, y in zip(obj, prow, strict=True)]
        obj_den *= a
        g = math.gcd(obj_den, *obj)
        if g > 1:
            obj, obj_den = [v // g for v in obj], obj_den // g
        basis[p] = q
        pivots += 1
    if obj[-1] == 0:  # the artificials are zero: (y, w) solves the Farkas system
        z = [Fraction(0)] * art
        for k, j in enumerate(basis):
            if j < art:
                z[j] = Fraction(tab[k][-1], tab[k][j])
        y = [z[i] * scales[i] for i in range(n)]
        w = [(z[n + i] - z[n + m + i]) * eq_scales[i] for i in range(m)]
        return _PhaseOne(LPStatus.INFEASIBLE, (y, w), None, pivots)
    # Optimum > 0: the duals pi_k = 1 - reduced cost of artificial k, and x = -pi_x / pi_0
    # (the dual constraints say a_i . pi_x + b_i pi_0 <= 0, and pi_0 is the optimum).
    pi = [1 - Fraction(obj[art + k], obj_den) for k in range(d + 1)]
    if pi[d] <= 0:  # pragma: no cover - the dual objective equals the positive optimum
        return _PhaseOne(LPStatus.UNKNOWN, None, None, pivots)
    return _PhaseOne(LPStatus.FEASIBLE, None, tuple(-pi[k] / pi[d] for k in range(d)), pivots)


def exact_feasibility(
    A: Any,
    b: Any,
    A_eq: Any,
    b_eq: Any,
    *,
    deadline: float | None = None,
    max_pivots: int = MAX_PIVOTS,
    clock: Callable[[], float] = time.perf_counter,
) -> ExactResult:
    """Decide ``{A x >= b, A_eq x = b_eq}`` exactly for the float values given.

    Parameters
    ----------
    A : (n, d) array_like
    b : (n,) array_like or None
    A_eq : (m, d) array_like or None
    b_eq : (m,) array_like or None
        Finite values (the caller validates them, :func:`assemblyplan.lp.system.normalise`).
    deadline : float or None
        ``clock()`` time after which the solve stops with ``UNKNOWN`` (checked every pivot).
    max_pivots : int
    clock : callable

    Returns
    -------
    ExactResult
        Certificates refer to the caller's rows and are checked exactly
        (:func:`check_exact_point`, :func:`check_exact_farkas`) before they are returned.
    """
    A, b, E, e = _as_system(A, b, A_eq, b_eq)
    d = A.shape[1]
    ineq = _fractions(np.column_stack([A, b]))
    eq = _fractions(np.column_stack([E, e]))
    r = _phase_one(ineq, eq, d, deadline, max_pivots, clock)
    if r.multipliers is not None:
        y, w = tuple(r.multipliers[0]), tuple(r.multipliers[1])
        if check_exact_farkas(A, b, E, e, y, w):
            return ExactResult(LPStatus.INFEASIBLE, None, (y, w), r.pivots)
    elif r.point is not None and check_exact_point(A, b, E, e, r.point):
        return ExactResult(LPStatus.FEASIBLE, r.point, None, r.pivots)
    return ExactResult(LPStatus.UNKNOWN, None, None, r.pivots, r.time_limited)


@dataclass(frozen=True, slots=True)
class ExactCone:
    """An exactly decided cone ``{u : A u >= 0, A_eq u = 0}`` (the recession cone of a cell).

    Attributes
    ----------
    status : LPStatus
        ``FEASIBLE``: the cone holds a direction other than 0 (the cell is unbounded);
        ``INFEASIBLE``: it is ``{0}`` (bounded); ``UNKNOWN``: out of pivots or time.
    direction : tuple of Fraction or None
        A nonzero direction of the cone, exactly.
    z, w : tuple of Fraction or None
        The Stiemke certificate of ``{0}``, exactly: ``z > 0`` entrywise and
        ``A^T z + A_eq^T w = 0``, with ``[A; A_eq]`` of full column rank.
    time_limited : bool
    """

    status: LPStatus
    direction: tuple[Fraction, ...] | None
    z: tuple[Fraction, ...] | None
    w: tuple[Fraction, ...] | None
    time_limited: bool = False


def exact_nullvector(M: Any) -> tuple[Fraction, ...] | None:
    """A nonzero ``u`` with ``M u = 0`` exactly, or ``None`` when ``M`` has full column rank.

    Fraction-free elimination on the rows scaled to integers.

    Examples
    --------
    >>> exact_nullvector([[1.0, 2.0], [2.0, 4.0]])
    (Fraction(-2, 1), Fraction(1, 1))
    >>> exact_nullvector([[1.0, 0.0], [0.0, 1.0]]) is None
    True
    """
    M = np.asarray(M, dtype=np.float64)
    d = M.shape[1]
    rows, _ = _integer_rows(_fractions(M))
    pivots: list[int] = []
    reduced: list[list[int]] = []
    for r in rows:
        for k, c in zip(pivots, reduced, strict=True):
            if r[k]:
                r = _reduce([c[k] * x - r[k] * y for x, y in zip(r, c, strict=True)])
        lead = next((j for j, v in enumerate(r) if v), -1)
        if lead < 0:
            continue
        for i, c in enumerate(reduced):  # keep the new pivot column clear in earlier rows
            if c[lead]:
                reduced[i] = _reduce([r[lead] * x - c[lead] * y for x, y in zip(c, r, strict=True)])
        pivots.append(lead)
        reduced.append(r)
    free = next((j for j in range(d) if j not in pivots), -1)
    if free < 0:
        return None
    u = [Fraction(0)] * d
    u[free] = Fraction(1)
    for k, c in zip(pivots, reduced, strict=True):
        u[k] = Fraction(-c[free], c[k])
    return tuple(u)


def exact_cone(
    A: Any,
    A_eq: Any = None,
    *,
    deadline: float | None = None,
    max_pivots: int = MAX_PIVOTS,
    clock: Callable[[], float] = time.perf_counter,
) -> ExactCone:
    """Decide exactly whether ``{u : A u >= 0, A_eq u = 0}`` holds a direction other than 0.

    With ``[A; A_eq]`` rank deficient, a null vector is one (:func:`exact_nullvector`).
    Otherwise a nonzero ``u`` of the cone has some ``a_i . u > 0``, so the cone is nontrivial
    exactly when ``{A u >= 0, A_eq u = 0, s . u >= 1}`` is nonempty, ``s`` the sum of the rows
    (each scaled to integers); when it is empty, its Farkas multipliers ``(y, t, w)`` give the
    Stiemke certificate ``z_i = y_i + t`` (times row ``i``'s scale): every entry positive.

    Examples
    --------
    >>> exact_cone([[1.0, 0.0], [0.0, 1.0], [-1.0, -1.0]]).status.value
    'infeasible'
    >>> r = exact_cone([[1.0, 0.0], [-1.0, 1e-300]])
    >>> r.status.value, r.direction[1] > 0
    ('feasible', True)
    """
    A = np.asarray(A, dtype=np.float64)
    d = A.shape[1]
    E = np.zeros((0, d)) if A_eq is None else np.asarray(A_eq, dtype=np.float64).reshape(-1, d)
    u = exact_nullvector(np.vstack([A, E]))
    if u is not None:
        return ExactCone(LPStatus.FEASIBLE, u, None, None)
    ints, scales = _integer_rows(_fractions(A))
    s = [Fraction(sum(r[k] for r in ints)) for k in range(d)]
    ineq = [[Fraction(v) for v in r] + [Fraction(0)] for r in ints] + [[*s, Fraction(1)]]
    eq = [[*r, Fraction(0)] for r in _fractions(E)]
    r = _phase_one(ineq, eq, d, deadline, max_pivots, clock)
    if r.point is not None:
        u = r.point
        if any(u) and min(_products(A, u), default=0) >= 0 and not any(_products(E, u)):
            return ExactCone(LPStatus.FEASIBLE, u, None, None)
    elif r.multipliers is not None:
        y, w = r.multipliers
        t = y[-1]
        z = tuple((y[i] + t) * scales[i] for i in range(len(ints)))
        if t > 0 and _stiemke(A, E, z, tuple(w)):
            return ExactCone(LPStatus.INFEASIBLE, None, z, tuple(w))
    return ExactCone(LPStatus.UNKNOWN, None, None, None, r.time_limited)


def _products(M: FloatArray, u: tuple[Fraction, ...]) -> list[Fraction]:
    return [_dot(row, u) for row in M.tolist()]


def _stiemke(
    A: FloatArray, E: FloatArray, z: tuple[Fraction, ...], w: tuple[Fraction, ...]
) -> bool:
    """``z > 0`` and ``A^T z + E^T w = 0`` exactly (the rank is known full)."""
    if any(v <= 0 for v in z):
        return False
    cols = [Fraction(0)] * A.shape[1]
    for rows, mult in ((A.tolist(), z), (E.tolist(), w)):
        for row, v in zip(rows, mult, strict=True):
            if v:
                for k, a in enumerate(row):
                    cols[k] += Fraction(a) * v
    return all(c == 0 for c in cols)


def _dot(row: list[float], x: tuple[Fraction, ...]) -> Fraction:
    return sum((Fraction(a) * v for a, v in zip(row, x, strict=True) if a), Fraction(0))


def check_exact_point(A: Any, b: Any, A_eq: Any, b_eq: Any, x: tuple[Fraction, ...]) -> bool:
    """Whether ``A x >= b`` and ``A_eq x = b_eq`` hold exactly (rationals, no tolerance).

    Examples
    --------
    >>> from fractions import Fraction
    >>> check_exact_point([[1.0, 1.0]], [0.5], None, None, (Fraction(1, 4), Fraction(1, 4)))
    True
    """
    A, b, E, e = _as_system(A, b, A_eq, b_eq)
    ok = all(_dot(r, x) >= Fraction(v) for r, v in zip(A.tolist(), b.tolist(), strict=True))
    return ok and all(
        _dot(r, x) == Fraction(v) for r, v in zip(E.tolist(), e.tolist(), strict=True)
    )


def check_exact_farkas(
    A: Any, b: Any, A_eq: Any, b_eq: Any, y: tuple[Fraction, ...], w: tuple[Fraction, ...]
) -> bool:
    """Whether ``y >= 0``, ``A^T y + A_eq^T w = 0`` and ``b.y + b_eq.w > 0`` hold exactly.

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> check_exact_farkas([[1.0], [-1.0]], [0.0, 1e-30], None, None, (F(1), F(1)), ())
    True
    """
    A, b, E, e = _as_system(A, b, A_eq, b_eq)
    if len(y) != len(A) or len(w) != len(E) or any(v < 0 for v in y):
        return False
    cols = [Fraction(0)] * A.shape[1]
    for rows, mult in ((A.tolist(), y), (E.tolist(), w)):
        for r, v in zip(rows, mult, strict=True):
            if v:
                for k, a in enumerate(r):
                    cols[k] += Fraction(a) * v
    gap = sum((Fraction(v) * c for v, c in zip(b.tolist(), y, strict=True) if c), Fraction(0))
    gap += sum((Fraction(v) * c for v, c in zip(e.tolist(), w, strict=True) if c), Fraction(0))
    return all(c == 0 for c in cols) and gap > 0
