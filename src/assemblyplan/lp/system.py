"""Validation and normalisation of a linear system ``{A x >= b, A_eq x = b_eq}``.

The boundary of the LP layer: user arrays are checked here (shapes, finiteness, matching
right-hand sides; every error names the argument) and turned into a :class:`LinearSystem` whose
rows have unit Euclidean norm and whose zero rows are removed. Code below this module assumes
clean data. Row scaling changes neither the cell nor its directions, so points and directions
need no translation back; multipliers are mapped back by :meth:`LinearSystem.unscale`.

Examples
--------
>>> import numpy as np
>>> from assemblyplan.lp.system import normalise
>>> s = normalise(np.array([[3.0, 4.0], [0.0, 0.0]]), np.array([5.0, -1.0]))
>>> s.A.tolist(), s.b.tolist(), s.keep.tolist()
([[0.6, 0.8]], [1.0], [0])
>>> normalise(np.array([1.0, 2.0]))
Traceback (most recent call last):
...
assemblyplan.errors.InputError: A must be a 2-D array of shape (n, d); got shape (2,)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.errors import InputError
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["LinearSystem", "as_matrix", "as_vector", "normalise"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]


def as_matrix(value: Any, name: str, d: int | None = None) -> FloatArray:
    """Return ``value`` as a finite ``(n, d)`` float array, or raise :class:`InputError`.

    Parameters
    ----------
    value : array_like
        The matrix. An empty list is accepted when ``d`` is known (shape ``(0, d)``).
    name : str
        The argument's name, used in error messages.
    d : int or None
        Required number of columns.

    Returns
    -------
    (n, d) float array (a read-only copy).
    """
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{name} must be a numeric 2-D array; {exc}") from None
    fine = arr.ndim == 2 and arr.size and (d is None or arr.shape[1] == d)
    if fine and np.isfinite(arr).all():  # the common case, checked with one pass
        arr.setflags(write=False)
        return arr
    if arr.size == 0 and d is not None:
        arr = arr.reshape(0, d)
    if arr.ndim != 2:
        raise InputError(f"{name} must be a 2-D array of shape (n, d); got shape {arr.shape}")
    if d is not None and arr.shape[1] != d:
        raise InputError(f"{name} must have {d} columns (one per variable); got {arr.shape[1]}")
    if not np.all(np.isfinite(arr)):
        bad = np.argwhere(~np.isfinite(arr))[0]
        raise InputError(
            f"{name} must be finite; entry {tuple(int(i) for i in bad)} is {arr[tuple(bad)]}"
        )
    arr.setflags(write=False)
    return arr


def as_vector(value: Any, name: str, n: int, matrix: str) -> FloatArray:
    """Return ``value`` as a finite ``(n,)`` float array, or raise :class:`InputError`.

    Parameters
    ----------
    value : array_like
        The vector.
    name : str
        The argument's name, used in error messages.
    n : int
        Required length (the number of rows of ``matrix``).
    matrix : str
        Name of the matrix whose rows the vector belongs to.

    Returns
    -------
    (n,) float array (a read-only copy).
    """
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{name} must be a numeric 1-D array; {exc}") from None
    if arr.ndim != 1 or arr.shape[0] != n:
        raise InputError(
            f"{name} must have shape ({n},) to match the {n} rows of {matrix}; got {arr.shape}"
        )
    if not np.all(np.isfinite(arr)):
        i = int(np.argwhere(~np.isfinite(arr))[0, 0])
        raise InputError(f"{name} must be finite; entry {i} is {arr[i]}")
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, slots=True)
class LinearSystem:
    """A validated system ``{A x >= b, A_eq x = b_eq}`` with unit rows and no zero rows.

    Attributes
    ----------
    A : (n, d) float array
        Inequality rows, each of unit Euclidean norm.
    b : (n,) float array
        Their right-hand sides, scaled with the rows.
    A_eq : (m, d) float array
        Equality rows, each of unit norm.
    b_eq : (m,) float array
        Their right-hand sides, scaled with the rows.
    keep, keep_eq : int arrays
        Indices of the kept rows in the caller's ``A`` and ``A_eq``.
    scale, scale_eq : float arrays
        Norms of the kept caller rows (``A = caller_A[keep] / scale[:, None]``).
    n_in, m_in : int
        Numbers of caller rows before zero rows were removed.
    zero_violation : int or None
        Index (in the caller's ``A`` or ``A_eq``, see ``zero_violation_eq``) of a zero row whose
        right-hand side cannot be met (``0 >= b_i > 0`` or ``0 = b_i != 0``): the system is empty.
    zero_violation_eq : bool
        Whether ``zero_violation`` indexes ``A_eq``.
    """

    A: FloatArray
    b: FloatArray
    A_eq: FloatArray
    b_eq: FloatArray
    keep: IntArray
    keep_eq: IntArray
    scale: FloatArray
    scale_eq: FloatArray
    n_in: int
    m_in: int
    zero_violation: int | None = None
    zero_violation_eq: bool = False

    @property
    def d(self) -> int:
        """Number of variables."""
        return int(self.A.shape[1])

    @property
    def homogeneous(self) -> bool:
        """Whether every right-hand side is zero."""
        return not (np.any(self.b) or np.any(self.b_eq))

    def stacked(self) -> FloatArray:
        """All rows, inequalities first: the ``(n + m, d)`` matrix of the rank step."""
        return np.vstack([self.A, self.A_eq]) if len(self.A_eq) else self.A

    def unscale(
        self, z: FloatArray, w: FloatArray, fill: float = 0.0
    ) -> tuple[FloatArray, FloatArray]:
        """Map multipliers of the normalised rows to multipliers of the caller's rows.

        Parameters
        ----------
        z : (n,) float array
            Multipliers of the kept inequality rows.
        w : (m,) float array
            Multipliers of the kept equality rows.
        fill : float
            Multiplier given to removed zero rows (they contribute nothing to ``A^T z``).

        Returns
        -------
        (n_in,) and (m_in,) float arrays
        """
        if len(self.keep) == self.n_in:  # no zero rows were removed: keep is 0..n-1
            zi = z / self.scale
        else:
            zi = np.full(self.n_in, fill)
            zi[self.keep] = z / self.scale
        if len(self.keep_eq) == self.m_in:
            wi = w / self.scale_eq
        else:
            wi = np.zeros(self.m_in)
            wi[self.keep_eq] = w / self.scale_eq
        return zi, wi


def _zeros(n: int) -> FloatArray:
    return np.zeros(n)


def _unit_rows(
    A: FloatArray, b: FloatArray, tol: Tolerance
) -> tuple[FloatArray, FloatArray, IntArray, FloatArray, IntArray]:
    if len(A) == 0:
        empty = np.zeros(0, dtype=np.intp)
        return A, b, empty, np.ones(0), empty
    norms = np.sqrt(np.einsum("ij,ij->i", A, A))
    if float(norms.min()) > tol.zero_row:  # the common case: no zero rows
        return A / norms[:, None], b / norms, np.arange(len(A)), norms, np.zeros(0, np.intp)
    keep = np.flatnonzero(norms > tol.zero_row)
    zero = np.flatnonzero(norms <= tol.zero_row)
    scale = norms[keep]
    return A[keep] / scale[:, None], b[keep] / scale, keep, scale, zero


def normalise(
    A: Any,
    b: Any = None,
    A_eq: Any = None,
    b_eq: Any = None,
    tol: Tolerance = DEFAULT_TOLERANCE,
) -> LinearSystem:
    """Validate ``{A x >= b, A_eq x = b_eq}`` and scale every row to unit norm.

    Parameters
    ----------
    A : (n, d) array_like
        Inequality rows (``n`` may be 0: pass an array of shape ``(0, d)``).
    b : (n,) array_like or None
        Right-hand sides; ``None`` means the homogeneous system ``A x >= 0``.
    A_eq : (m, d) array_like or None
        Equality rows.
    b_eq : (m,) array_like or None
        Their right-hand sides; ``None`` means zero.
    tol : Tolerance
        ``tol.zero_row`` decides which rows are zero.

    Returns
    -------
    LinearSystem

    Raises
    ------
    InputError
        Wrong shapes, non-finite entries, ``b_eq`` without ``A_eq``, or no variables.
    """
    Am = as_matrix(A, "A")
    n, d = Am.shape
    if d == 0:
        raise InputError("A must have at least one column (the number of variables d >= 1)")
    bv = _zeros(n) if b is None else as_vector(b, "b", n, "A")
    if A_eq is None:
        if b_eq is not None:
            raise InputError("b_eq was given without A_eq")
        Em = np.zeros((0, d))
    else:
        Em = as_matrix(A_eq, "A_eq", d)
    m = Em.shape[0]
    ev = _zeros(m) if b_eq is None else as_vector(b_eq, "b_eq", m, "A_eq")

    An, bn, keep, scale, zero = _unit_rows(Am, bv, tol)
    En, en, keep_eq, scale_eq, zero_eq = _unit_rows(Em, ev, tol)
    violation: int | None = None
    violation_eq = False
    if len(zero) or len(zero_eq):
        slack = tol.feasibility * max(1.0, float(np.abs(bv).max(initial=0.0)))
        bad = zero[bv[zero] > slack]
        bad_eq = zero_eq[np.abs(ev[zero_eq]) > slack]
        if len(bad):
            violation = int(bad[0])
        elif len(bad_eq):
            violation, violation_eq = int(bad_eq[0]), True
    for arr in (An, bn, En, en, scale, scale_eq):
        arr.setflags(write=False)
    return LinearSystem(
        An, bn, En, en, keep, keep_eq, scale, scale_eq, n, m, violation, violation_eq
    )
