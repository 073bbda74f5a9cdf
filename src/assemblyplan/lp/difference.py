"""Difference-constraint systems: feasibility and unboundedness by graph algorithms, no LP.

A system ``A x >= b`` is a *difference system* when every row is ``alpha (x_p - x_q) >= b_r``
or a bound ``alpha x_p >= b_r`` / ``-alpha x_p >= b_r`` (``alpha > 0``). Every cell of an
orthogonal assembly (parts that are unions of axis-aligned boxes: every obstacle is a box, every
facet bounds a difference of two coordinates along one axis) is one, and so are its door cells
and the "meets the interior" questions of D-node reduction (paper §4.3.4-4.3.5). With the
*origin* ``o`` as an extra variable fixed at 0 (bounds are differences with it):

* **Feasibility** (paper §4.3.3 asks it of every door cell): the rows are edges ``q -> p`` of
  weight ``c = b_r / alpha`` (``x_p >= x_q + c``); the system is empty exactly when a cycle has
  positive weight (summing its rows gives ``0 >= sum c > 0``), and otherwise the longest-path
  potentials from a virtual source are a point (Bellman, Ford; here Floyd-Warshall on the few
  variables that occur). The cycle is a Farkas certificate: multipliers ``1 / alpha`` on its rows.
* **Unboundedness** (paper §3): the recession cone is ``{d : d_p >= d_q for every row}``. Raising
  a variable ``v`` forces up everything reachable from ``v``; lowering it forces down everything
  that reaches it. The cone is nonzero exactly when some variable is not in the strongly connected
  component of the origin, and then the up- or down-closure of that variable avoids the origin:
  its indicator is an unbounded direction (one group of coordinates moving together). When every
  variable is strongly connected with the origin, every direction is blocked: the cell is bounded.

The tolerance is the LP layer's (:class:`~assemblyplan.tolerance.Tolerance`): a cycle of weight
up to ``tol.feasibility`` counts as feasible, as a point violating by that much is accepted by the
LP path; the graph and LP paths agree on every cell whose cycles are not within that band.

Examples
--------
>>> import numpy as np
>>> from assemblyplan.lp.difference import as_difference, difference_point, recession_direction
>>> A = np.array([[1.0, -1.0], [0.0, 1.0], [-2.0, 0.0]])  # x0 - x1 >= 1, x1 >= 0, -2 x0 >= -6
>>> system = as_difference(A, np.array([1.0, 0.0, -6.0]))
>>> r = difference_point(system)
>>> r.status.value, bool(np.all(A @ r.point >= [1.0, 0.0, -6.0]))
('feasible', True)
>>> print(recession_direction(system))  # x1 <= x0 - 1 <= 2 and x1 >= 0: bounded
None
>>> down = as_difference(A[:2], np.array([1.0, 0.0]))  # x0 may grow with x1 fixed
>>> recession_direction(down).tolist()
[1.0, 0.0]
>>> empty = as_difference(np.array([[1.0, -1.0], [-1.0, 1.0]]), np.array([1.0, 0.0]))
>>> r = difference_point(empty, certify=True)
>>> r.status.value, r.farkas[0].tolist()  # the two rows add up to 0 >= 1
('infeasible', [1.0, 1.0])
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.lp.feasibility import FeasibilityResult
from assemblyplan.lp.status import LPStatus
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = [
    "DifferenceSystem",
    "as_difference",
    "difference_bounds",
    "difference_point",
    "recession_direction",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]


@dataclass(frozen=True, eq=False)
class DifferenceSystem:
    """``x_p[r] - x_q[r] >= c[r]`` over ``n`` variables; index ``n`` is the origin (fixed 0).

    Attributes
    ----------
    n : int
        Variables.
    p, q : (m,) int arrays
        The variable raised and the one subtracted by each row (``n`` for the origin).
    c : (m,) float array
        Right-hand sides in units of the variables.
    scale : (m,) float array
        ``alpha`` of each row (the original row is ``scale * (e_p - e_q)``).
    A, b : arrays
        The original rows, for checking points.
    blocks : (n,) int array or None
        A label per variable such that every row joins two variables of one label (or one
        and the origin): the coordinates of one axis in an assembly. Longest paths are then
        computed block by block, each with its own copy of the origin (a path through the
        origin into another block and back is a cycle there, of weight <= 0 when the system is
        feasible, so no longest path uses one).
    """

    n: int
    p: IntArray
    q: IntArray
    c: FloatArray
    scale: FloatArray
    A: FloatArray
    b: FloatArray
    blocks: IntArray | None = None


def as_difference(
    A: Any, b: Any, blocks: Any = None, *, tol: Tolerance = DEFAULT_TOLERANCE
) -> DifferenceSystem | None:
    """Read ``A x >= b`` as a difference system, or ``None`` when some row is not one.

    ``blocks`` (optional): a label per variable; kept when no row joins two labels. A
    coefficient at most ``tol.roundoff`` times its row's largest is zero; the two coefficients
    of a difference are equal when they differ by at most ``tol.length`` times it.

    Examples
    --------
    >>> import numpy as np
    >>> s = as_difference(np.array([[0.0, 2.0, -2.0]]), np.array([4.0]))
    >>> int(s.p[0]), int(s.q[0]), float(s.c[0])
    (1, 2, 2.0)
    >>> print(as_difference(np.array([[1.0, 1.0]]), np.array([0.0])))  # a sum, not a difference
    None
    """
    A = np.asarray(A, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    m, n = A.shape
    if m == 0:
        empty = np.zeros(0, dtype=np.intp)
        return DifferenceSystem(n, empty, empty, np.zeros(0), np.zeros(0), A, b)
    mag = np.abs(A)
    top = mag.max(axis=1)
    if (top == 0).any():
        return None
    nz = mag > tol.roundoff * top[:, None]
    pos = nz & (A > 0)
    neg = nz & (A < 0)
    npos, nneg = pos.sum(axis=1), neg.sum(axis=1)
    if (npos > 1).any() or (nneg > 1).any():
        return None
    p = np.where(npos == 1, pos.argmax(axis=1), n).astype(np.intp)
    q = np.where(nneg == 1, neg.argmax(axis=1), n).astype(np.intp)
    two = (npos == 1) & (nneg == 1)
    if two.any():
        rows = np.nonzero(two)[0]
        ap, aq = A[rows, p[rows]], -A[rows, q[rows]]
        if (np.abs(ap - aq) > tol.length * top[rows]).any():
            return None
    labels = None
    if blocks is not None:
        labels = np.asarray(blocks, dtype=np.intp)
        both = (p < n) & (q < n)
        if (labels[p[both]] != labels[q[both]]).any():
            labels = None
    return DifferenceSystem(n, p, q, b / top, top, A, b, labels)


def _longest(system: DifferenceSystem) -> tuple[IntArray, FloatArray]:
    """Longest-path lengths between the variables that occur (Floyd-Warshall), and those."""
    nodes, inv = np.unique(np.concatenate([system.p, system.q, [system.n]]), return_inverse=True)
    k = len(nodes)
    m = len(system.p)
    src, dst = inv[m : 2 * m], inv[:m]
    if system.blocks is not None and k > 8:
        return nodes, _longest_blocks(system, nodes, src, dst)
    L = np.full((k, k), -np.inf)
    np.maximum.at(L, (src, dst), system.c)
    idx = np.arange(k)
    L[idx, idx] = np.maximum(L[idx, idx], 0.0)
    for v in range(k):
        np.maximum(L, L[:, v, None] + L[None, v, :], out=L)
    return nodes, L


def _longest_blocks(
    system: DifferenceSystem, nodes: IntArray, src: IntArray, dst: IntArray
) -> FloatArray:
    """:func:`_longest` block by block, all blocks at once (stacked, padded)."""
    assert system.blocks is not None
    k = len(nodes)
    o = k - 1  # the origin
    labels, lab = np.unique(system.blocks[nodes[:-1]], return_inverse=True)
    B = len(labels)
    local = np.zeros(k, dtype=np.intp)
    counts = np.zeros(B, dtype=np.intp)
    for u in range(k - 1):  # rank of each variable in its block
        local[u] = counts[lab[u]]
        counts[lab[u]] += 1
    s = int(counts.max()) + 1  # the origin's copy is the last index of every block
    T = np.full((B, s, s), -np.inf)
    diag = np.arange(s)
    T[:, diag, diag] = 0.0
    from_origin, to_origin = src == o, dst == o
    blk = np.where(from_origin, lab[np.minimum(dst, k - 2)], lab[np.minimum(src, k - 2)])
    lu = np.where(from_origin, s - 1, local[src])
    lv = np.where(to_origin, s - 1, local[dst])
    np.maximum.at(T, (blk, lu, lv), system.c)
    T[:, diag, diag] = np.maximum(T[:, diag, diag], 0.0)
    for v in range(s):
        np.maximum(T, T[:, :, v, None] + T[:, None, v, :], out=T)
    L = np.full((k, k), -np.inf)
    lv, loc = lab[:, None], local[: k - 1]
    same = lab[:, None] == lab[None, :]
    L[: k - 1, : k - 1] = np.where(same, T[lv, loc[:, None], loc[None, :]], -np.inf)
    L[o, : k - 1] = T[lab, s - 1, loc]
    L[: k - 1, o] = T[lab, loc, s - 1]
    L[o, o] = float(T[:, s - 1, s - 1].max())
    # between blocks the longest path goes through the origin
    np.maximum(L, L[:, o, None] + L[None, o, :], out=L)
    return L


def difference_point(
    system: DifferenceSystem, *, tol: Tolerance = DEFAULT_TOLERANCE, certify: bool = False
) -> FeasibilityResult:
    """Is the difference system nonempty? A point, or a positive cycle.

    Parameters
    ----------
    system : DifferenceSystem
    tol : Tolerance
        A cycle of weight above ``tol.feasibility`` makes the system empty; the point found is
        checked to satisfy every row within ``tol.feasibility`` (relative to the row's size).
    certify : bool
        Also extract a positive cycle as Farkas multipliers ``y >= 0`` of the original rows
        (``A^T y = 0``, ``b . y > 0``) when the system is empty; costs one Bellman-Ford pass.

    Returns
    -------
    FeasibilityResult
        ``FEASIBLE`` with a point, or ``INFEASIBLE`` (``farkas`` set when ``certify``), or
        ``UNKNOWN`` when the point or the cycle failed its check (the caller then asks an LP).
    """
    n = system.n
    if len(system.p) == 0:
        return FeasibilityResult(LPStatus.FEASIBLE, np.zeros(n), None, ("graph",), 0)
    nodes, L = _longest(system)
    if float(np.diagonal(L).max()) > tol.feasibility:
        farkas = None
        if certify:
            y = _positive_cycle(system, tol)
            if y is None:
                return FeasibilityResult(LPStatus.UNKNOWN, None, None, ("graph:cycle?",), 0)
            farkas = (y, np.zeros(0))
        return FeasibilityResult(LPStatus.INFEASIBLE, None, farkas, ("graph",), 0)
    pot = L.max(axis=0)  # longest path from a virtual source joined to every variable
    pot = pot - pot[-1]  # the origin (the largest index) at 0
    x = np.zeros(n)
    x[nodes[:-1]] = pot[:-1]
    slack = system.A @ x - system.b
    if (slack < -tol.feasibility * np.maximum(system.scale, 1.0)).any():
        return FeasibilityResult(LPStatus.UNKNOWN, None, None, ("graph:point?",), 0)
    return FeasibilityResult(LPStatus.FEASIBLE, x, None, ("graph",), 0)


def difference_bounds(
    system: DifferenceSystem,
    p: IntArray,
    q: IntArray,
    *,
    tol: Tolerance = DEFAULT_TOLERANCE,
) -> tuple[FloatArray, FloatArray] | None:
    """The range ``[lo, hi]`` of ``x_p - x_q`` over the (nonempty) system, for index arrays.

    Index ``n`` is the origin (0). The bounds are longest paths, ``x_p - x_q >= L[q, p]`` and
    ``x_q - x_p >= L[p, q]``, and they are attained: a difference system's projection on a
    difference is exactly this interval. Unreached pairs are unbounded (``-inf`` / ``inf``);
    ``None`` when the system is empty.

    Examples
    --------
    >>> import numpy as np
    >>> s = as_difference(np.array([[1.0, -1.0], [-1.0, 1.0], [1.0, 0.0]]),
    ...                   np.array([1.0, -3.0, 0.0]))  # 1 <= x0 - x1 <= 3, x0 >= 0
    >>> lo, hi = difference_bounds(s, np.array([0, 0]), np.array([1, 2]))
    >>> lo.tolist(), hi.tolist()
    ([1.0, 0.0], [3.0, inf])
    """
    p = np.asarray(p, dtype=np.intp)
    q = np.asarray(q, dtype=np.intp)
    if len(system.p) == 0:
        same = p == q
        return np.where(same, 0.0, -np.inf), np.where(same, 0.0, np.inf)
    nodes, L = _longest(system)
    if float(np.diagonal(L).max()) > tol.feasibility:
        return None
    where = np.full(system.n + 1, -1, dtype=np.intp)
    where[nodes] = np.arange(len(nodes))
    ip, iq = where[p], where[q]
    known = (ip >= 0) & (iq >= 0)
    lo = np.full(len(p), -np.inf)
    hi = np.full(len(p), np.inf)
    lo[known] = L[iq[known], ip[known]]
    hi[known] = -L[ip[known], iq[known]]
    same = p == q
    lo[same], hi[same] = 0.0, 0.0
    return lo, hi


def _positive_cycle(system: DifferenceSystem, tol: Tolerance) -> FloatArray | None:
    """Multipliers of a positive-weight cycle (Bellman-Ford with parents), checked.

    A relaxation counts when it gains more than ``tol.relaxation``. The multipliers must cancel
    within ``tol.length`` (relative to ``max(1, max y)``): the mismatch of the two coefficients
    of a row that :func:`as_difference` accepts.
    """
    n, m = system.n, len(system.p)
    dist = np.zeros(n + 1)
    parent = np.full(n + 1, -1, dtype=np.intp)
    p, q, c = system.p.tolist(), system.q.tolist(), system.c.tolist()
    last = -1
    for _ in range(n + 2):
        last = -1
        for r in range(m):
            cand = dist[q[r]] + c[r]
            if cand > dist[p[r]] + tol.relaxation:
                dist[p[r]] = cand
                parent[p[r]] = r
                last = p[r]
        if last < 0:
            return None
    v = last
    for _ in range(n + 1):  # walk back onto the cycle
        v = q[parent[v]]
    y = np.zeros(m)
    u = v
    for _ in range(n + 1):
        r = parent[u]
        y[r] += 1.0 / system.scale[r]
        u = q[r]
        if u == v:
            break
    else:
        return None
    resid = float(np.abs(system.A.T @ y).max(initial=0.0))
    if resid > tol.length * max(1.0, y.max()) or system.b @ y <= 0:
        return None
    return y


def recession_direction(system: DifferenceSystem) -> FloatArray | None:
    """A nonzero ``d`` with ``A d >= 0`` (unit length), or ``None`` when the cone is zero.

    The direction raises (or lowers) the smallest closed set of variables: one variable and
    everything the rows force to move with it.

    Examples
    --------
    >>> import numpy as np
    >>> s = as_difference(np.array([[1.0, -1.0, 0.0], [0.0, 1.0, 0.0]]), np.zeros(2))
    >>> recession_direction(s).tolist()  # x2 is free
    [0.0, 0.0, 1.0]
    """
    n = system.n
    used = np.zeros(n + 1, dtype=bool)
    used[system.p] = True
    used[system.q] = True
    free = np.nonzero(~used[:n])[0]
    if len(free):
        d = np.zeros(n)
        d[free[0]] = 1.0
        return d
    nodes, inv = np.unique(np.concatenate([system.p, system.q, [n]]), return_inverse=True)
    k, m = len(nodes), len(system.p)
    R = np.zeros((k, k), dtype=bool)
    R[inv[m : 2 * m], inv[:m]] = True  # q -> p: raising q raises p
    R[np.arange(k), np.arange(k)] = True
    for v in range(k):
        R |= R[:, v, None] & R[None, v, :]
    o = k - 1
    best: tuple[int, int, float] | None = None
    for v in range(k - 1):
        if not R[v, o]:
            size = int(R[v].sum())
            if best is None or size < best[0]:
                best = (size, v, 1.0)
        if not R[o, v]:
            size = int(R[:, v].sum())
            if best is None or size < best[0]:
                best = (size, v, -1.0)
    if best is None:
        return None
    _, v, sign = best
    members = R[v] if sign > 0 else R[:, v]
    d = np.zeros(n)
    d[nodes[members]] = sign
    return d / np.sqrt(members.sum())
