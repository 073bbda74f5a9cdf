"""Exact rational-arithmetic oracle for cone / polyhedron unboundedness questions.

Test-only helper, used to cross-check the floating-point unboundedness test of
``assemblyplan``. Every decision is made with :class:`fractions.Fraction`; there is no
floating point, no LP solver and no numpy linear algebra involved. Inputs (numpy arrays or
nested lists) are converted entry by entry *exactly* (``Fraction(int)`` for integers,
``Fraction(float(v))`` otherwise), so the answers are exact for the values actually given.

The algorithms are exponential enumerations of row subsets and are meant for small sizes
only (d <= 5, about 10 rows).

Conventions
-----------
* cone:       ``{x : A x >= 0, A_eq x = 0}``
* polyhedron: ``{x : A x >= b, A_eq x = b_eq}``
* ``A`` / ``A_eq`` may have zero rows (e.g. numpy shape ``(0, d)``); when no argument
  carries the dimension, pass ``d`` explicitly.
"""

from __future__ import annotations

import math
import numbers
from fractions import Fraction
from itertools import combinations
from typing import Any

import numpy as np

__all__ = [
    "cone_nontrivial",
    "is_unbounded",
    "nullspace",
    "polyhedron_nonempty",
    "rank",
    "satisfies",
]

Matrix = list[list[Fraction]]
Vector = list[Fraction]


# --------------------------------------------------------------------------- conversion
def _frac(v: Any) -> Fraction:
    """Convert one scalar exactly to a Fraction (rejects NaN / inf)."""
    if isinstance(v, Fraction):
        return v
    if isinstance(v, numbers.Integral):  # int, bool, numpy integers
        return Fraction(int(v))
    if isinstance(v, numbers.Rational):
        return Fraction(int(v.numerator), int(v.denominator))
    f = float(v)
    if not math.isfinite(f):
        raise ValueError(f"non-finite entry {v!r}")
    return Fraction(f)


def _as_matrix(A: Any, name: str) -> tuple[Matrix, int | None]:
    """Convert a 2-D array / nested list to exact rows; also return the column count if known."""
    if A is None:
        return [], None
    if isinstance(A, np.ndarray):
        if A.ndim == 2:
            return [[_frac(v) for v in row] for row in A.tolist()], int(A.shape[1])
        if A.ndim == 1 and A.size == 0:
            return [], None
        raise ValueError(f"{name} must be 2-dimensional, got shape {A.shape}")
    rows: Matrix = []
    for row in A:
        if isinstance(row, (numbers.Number, str, bytes)):
            raise ValueError(f"{name} must be a 2-D nested list / array, got a row {row!r}")
        rows.append([_frac(v) for v in row])
    if not rows:
        return [], None
    d = len(rows[0])
    if any(len(r) != d for r in rows):
        raise ValueError(f"{name} has rows of different lengths")
    return rows, d


def _as_vector(b: Any, n: int, name: str) -> Vector:
    """Convert a 1-D right-hand side of expected length ``n`` (``None`` means zeros)."""
    if b is None:
        return [Fraction(0)] * n
    if isinstance(b, np.ndarray):
        b = b.ravel().tolist()
    out = [_frac(v) for v in b]
    if len(out) != n:
        raise ValueError(f"{name} has length {len(out)}, expected {n}")
    return out


def _resolve_d(d: int | None, *candidates: int | None) -> int:
    known = {int(c) for c in candidates if c is not None}
    if d is not None:
        known.add(int(d))
    if len(known) > 1:
        raise ValueError(f"inconsistent dimensions {sorted(known)}")
    if not known:
        raise ValueError("dimension d cannot be inferred (no rows given); pass d explicitly")
    (dim,) = known
    if dim < 0:
        raise ValueError("d must be >= 0")
    return dim


def _rows_exact(rows: Any) -> Matrix:
    return [[_frac(v) for v in r] for r in rows]


def _dot(a: Vector, x: Vector) -> Fraction:
    return sum((ai * xi for ai, xi in zip(a, x, strict=True)), Fraction(0))


# ------------------------------------------------------------------ linear algebra (exact)
def _rref(rows: Matrix, ncols: int) -> tuple[Matrix, list[int]]:
    """Reduced row echelon form; returns (nonzero rows, pivot columns)."""
    m = [list(r) for r in rows]
    pivots: list[int] = []
    r = 0
    for c in range(ncols):
        if r == len(m):
            break
        piv = next((i for i in range(r, len(m)) if m[i][c] != 0), None)
        if piv is None:
            continue
        m[r], m[piv] = m[piv], m[r]
        pv = m[r][c]
        m[r] = [v / pv for v in m[r]]
        for i in range(len(m)):
            if i != r and m[i][c] != 0:
                f = m[i][c]
                m[i] = [a - f * p for a, p in zip(m[i], m[r], strict=True)]
        pivots.append(c)
        r += 1
    return m[:r], pivots


def rank(rows: list[list[Fraction]]) -> int:
    """Exact rank of a list of rows (entries converted exactly); ``[]`` has rank 0."""
    exact = _rows_exact(rows)
    if not exact:
        return 0
    return len(_rref(exact, len(exact[0]))[1])


def nullspace(rows: list[list[Fraction]], d: int) -> list[list[Fraction]]:
    """Basis of ``{x in Q^d : R x = 0}`` (``d - rank`` vectors; identity basis if no rows)."""
    exact = _rows_exact(rows)
    if any(len(r) != d for r in exact):
        raise ValueError(f"all rows must have length d={d}")
    reduced, pivots = _rref(exact, d)
    pivot_set = set(pivots)
    basis: list[list[Fraction]] = []
    for f in range(d):
        if f in pivot_set:
            continue
        v = [Fraction(0)] * d
        v[f] = Fraction(1)
        for i, pc in enumerate(pivots):
            v[pc] = -reduced[i][f]
        basis.append(v)
    return basis


def _solve(rows: Matrix, rhs: Vector, d: int) -> Vector | None:
    """A particular solution of ``rows x = rhs`` (free variables 0), or None if inconsistent."""
    aug = [[*r, bi] for r, bi in zip(rows, rhs, strict=True)]
    reduced, pivots = _rref(aug, d + 1)
    if pivots and pivots[-1] == d:
        return None
    x = [Fraction(0)] * d
    for i, pc in enumerate(pivots):
        x[pc] = reduced[i][d]
    return x


# ------------------------------------------------------------------------------ oracle
def satisfies(
    A: Any,
    x: Any,
    b: Any = None,
    A_eq: Any = None,
    b_eq: Any = None,
) -> bool:
    """Exactly check ``A x >= b`` and ``A_eq x = b_eq`` (missing right-hand sides are 0)."""
    xv = [_frac(v) for v in (x.ravel().tolist() if isinstance(x, np.ndarray) else x)]
    A_rows, dA = _as_matrix(A, "A")
    E_rows, dE = _as_matrix(A_eq, "A_eq")
    _resolve_d(len(xv), dA, dE)
    bv = _as_vector(b, len(A_rows), "b")
    be = _as_vector(b_eq, len(E_rows), "b_eq")
    return all(_dot(a, xv) >= bi for a, bi in zip(A_rows, bv, strict=True)) and all(
        _dot(e, xv) == bi for e, bi in zip(E_rows, be, strict=True)
    )


def cone_nontrivial(
    A: Any, A_eq: Any = None, d: int | None = None
) -> tuple[bool, list[Fraction] | None]:
    """Does ``{x : A x >= 0, A_eq x = 0}`` contain some ``x != 0``?

    Returns ``(True, witness)`` or ``(False, None)``. If the stacked rows have rank < d the
    cone contains a line and a nullspace vector is returned. Otherwise the cone is pointed,
    hence nontrivial iff it has an extreme ray; each extreme ray is the 1-D nullspace of the
    ``A_eq`` rows plus ``d - 1 - rank(A_eq)`` linearly independent ``A`` rows (a basis
    extension inside its tight set), so those subsets are enumerated and both signs tested.
    """
    A_rows, dA = _as_matrix(A, "A")
    E_rows, dE = _as_matrix(A_eq, "A_eq")
    dim = _resolve_d(d, dA, dE)
    stacked = A_rows + E_rows
    if rank(stacked) < dim:
        return True, nullspace(stacked, dim)[0]
    k = dim - 1 - rank(E_rows)
    if k < 0:
        return False, None
    for subset in combinations(range(len(A_rows)), k):
        system = E_rows + [A_rows[i] for i in subset]
        ns = nullspace(system, dim)
        if len(ns) != 1:
            continue
        r = ns[0]
        for cand in (r, [-v for v in r]):
            if all(_dot(a, cand) >= 0 for a in A_rows):
                return True, cand
    return False, None


def polyhedron_nonempty(
    A: Any,
    b: Any,
    A_eq: Any = None,
    b_eq: Any = None,
    d: int | None = None,
) -> tuple[bool, list[Fraction] | None]:
    """Is ``{x : A x >= b, A_eq x = b_eq}`` nonempty? Returns ``(True, x)`` or ``(False, None)``.

    A nonempty polyhedron has a minimal face ``{A_S x = b_S, A_eq x = b_eq}`` contained in it,
    with ``S`` independent of (a basis of) the equality rows, ``|S| <= d - rank(A_eq)``. All
    such ``S`` are enumerated; a particular solution (free variables 0) of each system is
    tested against every inequality. ``b=None`` / ``b_eq=None`` mean zero right-hand sides.
    """
    A_rows, dA = _as_matrix(A, "A")
    E_rows, dE = _as_matrix(A_eq, "A_eq")
    dim = _resolve_d(d, dA, dE)
    n = len(A_rows)
    bv = _as_vector(b, n, "b")
    be = _as_vector(b_eq, len(E_rows), "b_eq")

    aug_reduced, aug_pivots = _rref([[*e, bi] for e, bi in zip(E_rows, be, strict=True)], dim + 1)
    if aug_pivots and aug_pivots[-1] == dim:
        return False, None  # inconsistent equalities (includes 0 = nonzero rows)
    # RREF rows of the augmented system describe the same affine subspace, with independent rows.
    E_basis = [r[:dim] for r in aug_reduced]
    be_basis = [r[dim] for r in aug_reduced]
    r_eq = len(E_basis)

    for k in range(dim - r_eq + 1):
        for subset in combinations(range(n), k):
            system = E_basis + [A_rows[i] for i in subset]
            if rank(system) != r_eq + k:
                continue
            x = _solve(system, be_basis + [bv[i] for i in subset], dim)
            if x is None:  # pragma: no cover - full row rank systems are always consistent
                continue
            if all(_dot(a, x) >= bi for a, bi in zip(A_rows, bv, strict=True)):
                return True, x
    return False, None


def is_unbounded(
    A: Any,
    b: Any = None,
    A_eq: Any = None,
    b_eq: Any = None,
    d: int | None = None,
) -> str:
    """Classify ``{x : A x >= b, A_eq x = b_eq}`` as ``"empty"``, ``"unbounded"`` or ``"bounded"``.

    Emptiness is only checked when ``b`` or ``b_eq`` is given (a missing one is taken as 0);
    with both omitted the set is the cone itself, which always contains 0. A nonempty
    polyhedron is unbounded iff its recession cone ``{A x >= 0, A_eq x = 0}`` is nontrivial.
    """
    if b is not None or b_eq is not None:
        nonempty, _ = polyhedron_nonempty(A, b, A_eq, b_eq, d=d)
        if not nonempty:
            return "empty"
    nontrivial, _ = cone_nontrivial(A, A_eq, d=d)
    return "unbounded" if nontrivial else "bounded"
