"""Random homogeneous cells for the unboundedness benchmarks (paper §5.1, Table 2).

A *cell* here is the homogeneous cone ``{x : A x >= 0, A_eq x = 0}``; it is *unbounded* when it
holds a direction ``x != 0`` and *bounded* when it is ``{0}``. Every generator is a pure function
of its arguments and a ``numpy.random.Generator``, and knows the verdict its construction
guarantees, so a benchmark can check the answer of the test it times.

Table 2 of the paper
    :func:`table2_case` rebuilds the eight cells a..h of §5.1 with the paper's sizes
    ``(d, n>=, n=)`` and verdicts. Rows are i.i.d. standard Gaussian unless stated otherwise.

    * Equality-only cells (a, b, c, d, g): ``d - 1`` Gaussian equality rows leave a null space of
      dimension 1 (unbounded, found by the rank step); ``d`` of them leave ``{0}`` (bounded).
    * Fewer Gaussian inequalities than variables (e): rank deficient, unbounded.
    * Bounded cells with inequalities (f, h) need a construction. By **Wendel's theorem** (1962)
      ``n`` i.i.d. Gaussian rows in ``R^d`` leave a cone with interior (hence unbounded) with
      probability ``2^{1-n} sum_{k<d} C(n-1, k)`` (:func:`wendel_probability`): 1 for
      ``n <= d``, exactly 1/2 for ``n = 2 d``, and about ``3.5e-6`` for case f (``n = 500``,
      ``d = 200``). Plain Gaussian rows are therefore no reliable source of bounded cells (case h,
      reduced to the null space of its equalities, has ``n = 2 d``: a coin flip). The
      construction used is the **Stiemke projection** ``A = G - y (y^T G) / |y|^2`` of a Gaussian
      ``G`` with a positive ``y``: then ``y^T A = 0`` with ``y > 0``, which together with full
      column rank is exactly boundedness (Stiemke's theorem of the alternative), and ``A`` has
      full rank almost surely when ``n >= d + 1``.
    * Case h mixes both kinds: ``N`` is an orthonormal basis of the null space of the Gaussian
      equality rows ``E`` (dimension ``d - n=``), ``B`` a Stiemke-projected Gaussian with
      ``d - n=`` columns, and ``A = B N^T + R E`` with Gaussian ``R``, so that ``A N = B`` and
      ``{A x >= 0, E x = 0} = {N v : B v >= 0} = {0}``.

Planning-size cells
    :func:`planning_cell` builds the cells a translational planner meets: ``k`` planar parts
    moving against a fixed base (part 0, already eliminated, so ``d = 2 k`` velocity variables),
    one contact row ``a . (p_i - p_j) >= 0`` per contact (4 nonzeros, 2 when ``j`` is the base)
    with ``a`` a unit 2-vector. See its docstring for the two variants.

Examples
--------
>>> import numpy as np
>>> from assemblyplan.bench.cells import table2_case
>>> c = table2_case("f", np.random.default_rng(0))
>>> c.A.shape, c.A_eq.shape, c.expected
((500, 200), (0, 200), 'bounded')
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "TABLE2_CASES",
    "TABLE2_SIZES",
    "Cell",
    "planning_cell",
    "table2_case",
    "wendel_probability",
]

FloatArray = NDArray[np.float64]

TABLE2_SIZES: dict[str, tuple[int, int, int, str]] = {
    "a": (40, 0, 39, "unbounded"),
    "b": (40, 0, 40, "bounded"),
    "c": (200, 0, 199, "unbounded"),
    "d": (200, 0, 200, "bounded"),
    "e": (200, 100, 0, "unbounded"),
    "f": (200, 500, 0, "bounded"),
    "g": (500, 0, 499, "unbounded"),
    "h": (500, 200, 400, "bounded"),
}
"""Paper Table 2: case name -> ``(d, n>=, n=, verdict)``."""

TABLE2_CASES = tuple(TABLE2_SIZES)
"""The case names ``a`` .. ``h`` in the paper's order."""


@dataclass(frozen=True, eq=False)
class Cell:
    """A homogeneous cell ``{x : A x >= 0, A_eq x = 0}`` with the verdict its construction gives.

    Attributes
    ----------
    name : str
        Short name (``"a"`` .. ``"h"`` for Table 2, ``"k5-bounded"`` style for planning cells).
    A : (n, d) float array
        Inequality rows (read-only).
    A_eq : (m, d) float array
        Equality rows (read-only; shape ``(0, d)`` when there are none).
    expected : str
        ``"unbounded"`` or ``"bounded"``.
    description : str
        One line: how the cell was generated.

    Examples
    --------
    >>> import numpy as np
    >>> c = Cell("t", np.eye(2), np.zeros((0, 2)), "unbounded", "two unit rows")
    >>> c.d, c.n_in, c.n_eq
    (2, 2, 0)
    """

    name: str
    A: FloatArray
    A_eq: FloatArray
    expected: str
    description: str

    def __post_init__(self) -> None:
        if self.expected not in ("unbounded", "bounded"):
            raise ValueError(f"expected must be 'unbounded' or 'bounded'; got {self.expected!r}")
        if self.A.ndim != 2 or self.A_eq.ndim != 2 or self.A.shape[1] != self.A_eq.shape[1]:
            raise ValueError(f"A {self.A.shape} and A_eq {self.A_eq.shape} do not match")
        self.A.setflags(write=False)
        self.A_eq.setflags(write=False)

    @property
    def d(self) -> int:
        """Number of variables."""
        return int(self.A.shape[1])

    @property
    def n_in(self) -> int:
        """Number of inequality rows (the paper's ``n>=``)."""
        return int(self.A.shape[0])

    @property
    def n_eq(self) -> int:
        """Number of equality rows (the paper's ``n=``)."""
        return int(self.A_eq.shape[0])


def wendel_probability(n: int, d: int) -> float:
    """Probability that ``n`` i.i.d. Gaussian rows in ``R^d`` leave an unbounded cone (Wendel).

    ``P = 2^(1-n) sum_{k=0}^{d-1} C(n-1, k)``: the chance that ``n`` symmetric random vectors
    in general position lie in an open half-space, i.e. that ``{A x >= 0}`` has interior.

    Parameters
    ----------
    n : int
        Number of rows (``n >= 1``).
    d : int
        Dimension.

    Returns
    -------
    float

    Examples
    --------
    >>> wendel_probability(39, 40), wendel_probability(200, 100)
    (1.0, 0.5)
    >>> f"{wendel_probability(500, 200):.1e}"
    '3.5e-06'
    """
    if n < 1 or d < 1:
        raise ValueError(f"need n >= 1 and d >= 1; got n={n}, d={d}")
    if n <= d:
        return 1.0
    total = sum(math.comb(n - 1, k) for k in range(d))
    return float(total / 2 ** (n - 1))


def _stiemke_rows(n: int, d: int, rng: np.random.Generator) -> FloatArray:
    """``G - y (y^T G)/|y|^2`` for Gaussian ``G`` (n x d) and positive ``y``: ``y^T A = 0``."""
    G = rng.standard_normal((n, d))
    y = rng.uniform(0.5, 1.5, size=n)
    return G - np.outer(y, y @ G) / float(y @ y)


def _null_basis(E: FloatArray) -> FloatArray:
    """Orthonormal basis (columns) of the null space of a full-row-rank ``E`` (m x d, m < d)."""
    m, _ = E.shape
    _, _, vt = np.linalg.svd(E, full_matrices=True)
    return vt[m:].T.copy()


def _scaled_sizes(name: str, d_scale: float) -> tuple[int, int, int, str]:
    d0, n_in0, n_eq0, expected = TABLE2_SIZES[name]
    if d_scale == 1.0:
        return d0, n_in0, n_eq0, expected
    d = max(4, round(d0 * d_scale))
    # The same relations as the paper's sizes: n= = d - 1 or d, n>= = d/2 or 5d/2, h: 2d/5, 4d/5.
    if n_in0 == 0:
        return d, 0, d - (d0 - n_eq0), expected
    if n_eq0 == 0:
        return d, max(1, round(d * n_in0 / d0)), 0, expected
    n_eq = round(d * n_eq0 / d0)
    k = d - n_eq
    n_in = max(k + 1, round(d * n_in0 / d0))
    return d, n_in, n_eq, expected


def table2_case(name: str, rng: np.random.Generator, d_scale: float = 1.0) -> Cell:
    """One random cell of the paper's Table 2 (cases ``a`` .. ``h``).

    Parameters
    ----------
    name : str
        Case name, one of ``"a"`` .. ``"h"``.
    rng : numpy.random.Generator
        Source of randomness.
    d_scale : float
        Scale the dimension (``d = max(4, round(d_paper * d_scale))``) keeping the paper's
        relations between ``d``, ``n>=`` and ``n=`` (for tests: 1.0 gives the paper's sizes).

    Returns
    -------
    Cell

    Raises
    ------
    ValueError
        Unknown case name or non-positive ``d_scale``.

    Examples
    --------
    >>> import numpy as np
    >>> c = table2_case("h", np.random.default_rng(1), d_scale=0.05)
    >>> c.d, c.n_in, c.n_eq, c.expected
    (25, 10, 20, 'bounded')
    >>> [table2_case(x, np.random.default_rng(0)).d for x in "aceg"]
    [40, 200, 200, 500]
    """
    if name not in TABLE2_SIZES:
        raise ValueError(f"case must be one of {', '.join(TABLE2_CASES)}; got {name!r}")
    if not d_scale > 0:
        raise ValueError(f"d_scale must be positive; got {d_scale!r}")
    d, n_in, n_eq, expected = _scaled_sizes(name, d_scale)
    if n_in == 0:
        E = rng.standard_normal((n_eq, d))
        A = np.zeros((0, d))
        how = f"{n_eq} Gaussian equality rows in R^{d}"
        how += ", null space of dimension 1" if n_eq < d else ", full rank"
    elif n_eq == 0 and expected == "unbounded":
        A = rng.standard_normal((n_in, d))
        E = np.zeros((0, d))
        how = f"{n_in} Gaussian inequality rows in R^{d} (n < d: rank deficient)"
    elif n_eq == 0:
        A = _stiemke_rows(n_in, d, rng)
        E = np.zeros((0, d))
        how = f"{n_in} Gaussian rows in R^{d}, Stiemke projection G - y(y^T G)/|y|^2, y > 0"
    else:
        E = rng.standard_normal((n_eq, d))
        N = _null_basis(E)
        k = N.shape[1]
        B = _stiemke_rows(n_in, k, rng)
        R = rng.standard_normal((n_in, n_eq)) / math.sqrt(n_eq)
        A = B @ N.T + R @ E
        how = (
            f"{n_eq} Gaussian equalities E; A = B N^T + R E, N null basis of E (dim {k}), "
            f"B {n_in}x{k} Stiemke-projected, R Gaussian"
        )
    return Cell(name, A, E, expected, how)


def _contact_graph(
    k: int, n_pairs: int, min_degree: int, rng: np.random.Generator
) -> tuple[list[tuple[int, int]], list[int]]:
    """Random connected contact pairs ``(i, j)``, ``i > j``, on parts 0..k; returns (pairs, parent).

    A random recursive tree (part ``i`` touches a random earlier part) makes every part reach
    the base; pairs are then added, first at parts of degree below ``min_degree``, then at random,
    until there are ``n_pairs`` (more if the degree bound needs them).
    """
    parent = [-1] + [int(rng.integers(0, i)) for i in range(1, k + 1)]
    pairs = {(i, parent[i]) for i in range(1, k + 1)}
    degree = [0] * (k + 1)
    for i, j in pairs:
        degree[i] += 1
        degree[j] += 1
    for i in rng.permutation(np.arange(1, k + 1)).tolist():
        while degree[i] < min_degree:
            free = [j for j in range(k + 1) if j != i and (max(i, j), min(i, j)) not in pairs]
            if not free:
                break
            j = int(free[int(rng.integers(len(free)))])
            pairs.add((max(i, j), min(i, j)))
            degree[i] += 1
            degree[j] += 1
    rest = [(i, j) for i in range(1, k + 1) for j in range(i) if (i, j) not in pairs]
    extra = max(0, n_pairs - len(pairs))
    if extra:
        pick = rng.choice(len(rest), size=min(extra, len(rest)), replace=False)
        pairs.update(rest[int(p)] for p in pick)
    return sorted(pairs), parent


def planning_cell(
    k: int,
    rng: np.random.Generator,
    rows_per_pair: int = 2,
    *,
    bounded: bool = True,
    n_pairs: int | None = None,
    max_tries: int = 20,
) -> Cell:
    """A planning-size contact cell: ``k`` planar parts moving against a fixed base.

    Parts are numbered 0..k; part 0 is the base and is already eliminated, so the variables are
    the ``d = 2 k`` velocity components of parts 1..k (part ``i`` owns columns ``2i-2, 2i-1``).
    Each contact pair ``(i, j)`` gives ``rows_per_pair`` rows ``a . (p_i - p_j) >= 0`` with unit
    2-vectors ``a`` (4 nonzeros per row, 2 when ``j`` is the base). The pairs form a random
    connected graph that reaches the base; by default there are ``max(k, k (k-1)/2)`` of them
    (so with 2 rows per pair: k=5 -> 20 rows, k=10 -> 90, k=20 -> 380), raised when needed so
    that every part has at least 3 rows and there are at least ``2 k + 1`` rows.

    ``bounded=True`` (interlocked parts)
        Contact forces in equilibrium: every row gets a positive force ``y_r``; all rows but one
        per tree pair are random, and the last row of the pair joining part ``i`` to its tree
        parent is set, leaves first, to ``-F_i / |F_i|`` with ``y = |F_i|`` where ``F_i`` is the
        net force of the other rows on part ``i``. Then ``A^T y = 0`` with ``y > 0`` (the base
        absorbs what remains) and the cell is bounded by Stiemke's theorem once ``A`` has full
        column rank, which is checked (a rank-deficient draw is redrawn, at most ``max_tries``
        times).
    ``bounded=False`` (one free motion)
        Random rows, then a Gaussian velocity ``u`` is drawn and every row whose ``a`` points
        against ``u`` (``a . (u_i - u_j) < 0``) is flipped: ``A u > 0``, so ``u`` is a direction;
        with at least ``d`` rows ``A`` generically has full rank, so the rank step does not
        decide and the LP must.

    Parameters
    ----------
    k : int
        Number of moving parts (``k >= 2`` for bounded cells, ``k >= 1`` otherwise).
    rng : numpy.random.Generator
    rows_per_pair : int
        Contact rows per pair (at least 1).
    bounded : bool
        Which variant (see above).
    n_pairs : int or None
        Number of contact pairs (at most ``k (k+1) / 2``); ``None`` for the default above.
    max_tries : int
        Redraws allowed for a rank-deficient bounded cell.

    Returns
    -------
    Cell
        No equality rows.

    Raises
    ------
    ValueError
        Impossible sizes, or no full-rank bounded cell in ``max_tries`` draws.

    Examples
    --------
    >>> import numpy as np
    >>> c = planning_cell(5, np.random.default_rng(0))
    >>> c.d, c.n_in, c.expected, sorted(set(np.count_nonzero(c.A, axis=1).tolist()))
    (10, 20, 'bounded', [2, 4])
    >>> planning_cell(10, np.random.default_rng(0), bounded=False).A.shape
    (90, 20)
    """
    if k < 1 or rows_per_pair < 1:
        raise ValueError(f"need k >= 1 and rows_per_pair >= 1; got {k}, {rows_per_pair}")
    max_pairs = k * (k + 1) // 2
    min_degree = -(-3 // rows_per_pair)
    if n_pairs is None:
        n_pairs = min(max_pairs, max(k, k * (k - 1) // 2, -(-(2 * k + 1) // rows_per_pair)))
    if not k <= n_pairs <= max_pairs:
        raise ValueError(f"n_pairs must be in [{k}, {max_pairs}] for k={k}; got {n_pairs}")
    if bounded and (rows_per_pair * max_pairs < 2 * k + 1 or rows_per_pair * k < 3):
        raise ValueError(f"k={k} parts with {rows_per_pair} rows per pair cannot be bounded")
    d = 2 * k
    for _ in range(max_tries):
        pairs, parent = _contact_graph(k, n_pairs, min_degree, rng)
        rows = [(i, j) for i, j in pairs for _ in range(rows_per_pair)]
        angle = rng.uniform(0.0, 2.0 * math.pi, size=len(rows))
        a = np.column_stack([np.cos(angle), np.sin(angle)])
        if bounded:
            y = rng.uniform(0.5, 1.5, size=len(rows))
            last = {pair: r for r, pair in enumerate(rows)}  # the balancing row of each pair
            balancing = {last[(i, parent[i])] for i in range(1, k + 1)}
            force = np.zeros((k + 1, 2))
            for r, (i, j) in enumerate(rows):
                if r not in balancing:
                    force[i] += y[r] * a[r]
                    force[j] -= y[r] * a[r]
            for i in range(k, 0, -1):
                r = last[(i, parent[i])]
                size = float(np.linalg.norm(force[i]))
                if size < 1e-3:
                    break
                a[r] = -force[i] / size
                y[r] = size
                force[i] += y[r] * a[r]
                force[parent[i]] -= y[r] * a[r]
            else:
                A = _contact_rows(k, rows, a)
                if np.linalg.matrix_rank(A) == d:
                    desc = (
                        f"k={k} parts + base, {len(pairs)} pairs x {rows_per_pair} contact rows, "
                        "forces balanced (y > 0, A^T y = 0)"
                    )
                    return Cell(f"k{k}-bounded", A, np.zeros((0, d)), "bounded", desc)
            continue
        u = np.vstack([np.zeros(2), rng.standard_normal((k, 2))])
        rel = np.array([u[i] - u[j] for i, j in rows])
        sign = np.where(np.einsum("ij,ij->i", a, rel) < 0, -1.0, 1.0)
        A = _contact_rows(k, rows, a * sign[:, None])
        desc = (
            f"k={k} parts + base, {len(pairs)} pairs x {rows_per_pair} contact rows, "
            "random rows flipped to admit a random velocity"
        )
        return Cell(f"k{k}-unbounded", A, np.zeros((0, d)), "unbounded", desc)
    raise ValueError(f"no full-rank bounded cell for k={k} in {max_tries} draws")


def _contact_rows(k: int, rows: list[tuple[int, int]], a: FloatArray) -> FloatArray:
    """The matrix of rows ``a_r . (p_i - p_j)`` (2 columns per moving part; none for the base)."""
    A = np.zeros((len(rows), 2 * k))
    for r, (i, j) in enumerate(rows):
        A[r, 2 * i - 2 : 2 * i] = a[r]
        if j > 0:
            A[r, 2 * j - 2 : 2 * j] = -a[r]
    return A
