"""How far a part can slide along each axis before it meets another (``docs/design.md``, "Orthogonal
assemblies").

The group-move search (:mod:`assemblyplan.planners.moves`) asks, at every configuration and for
every pair of parts ``i, j`` with obstacles, how far the relative offset ``y = p_i - p_j`` can
travel along ``+e_0, -e_0, +e_1, ...`` before it enters the interior of one of the pair's
obstacle boxes: BurrTools' movement matrix, made exact for boxes of any coordinates. A box
``[lo, hi]`` is met moving along ``+e_a`` when ``y`` lies strictly inside it across ``a``
(``lo_c + eps < y_c < hi_c - eps`` for every ``c != a``) and in front of its lower face
(``y_a <= lo_a + eps``); the distance is ``max(lo_a - y_a, 0)`` for the nearest such box
(``+inf`` when there is none), and the same with the upper faces along ``-e_a``.

Which boxes a direction meets depends on ``y`` only through the side of each threshold
``lo_c + eps`` and ``hi_c - eps`` it lies on, per axis: the thresholds cut every axis into
points and open intervals (*cells*), and within a product of cells the face met first along
each direction is one and the same. So the table keeps, per pair and cell, the face
coordinate met along each of the ``2 D`` directions (``min lo_a`` ahead, ``max hi_a``
behind), filled the first time a search reaches the cell; a distance is that face minus
``y_a``. On a lattice every whole offset of a pair's range (its boxes' extent and one step
beyond, where offsets further out meet the same faces) is a cell, and a cell's index is a
linear function of ``y``; otherwise the cells are found by sorted searches. Looking up a whole
frontier of configurations is a handful of array operations and one gather.

Examples
--------
>>> import numpy as np
>>> from assemblyplan.planners.move_distances import PairDistances
>>> # parts 0 and 1: one obstacle box [-1, 1]^2 (two unit squares overlap when |y| < 1)
>>> table = PairDistances(np.array([[-1.0, -1.0]]), np.array([[1.0, 1.0]]),
...                       np.array([0]), np.array([1]), eps=0.0, integral=True)
>>> table.pairs
[(0, 1)]
>>> y = np.array([[[-3.0, 0.0]], [[1.0, 0.0]], [[2.0, 1.0]]])  # (configurations, pairs, D)
>>> table.distances(y)[:, 0].tolist()  # +x, -x, +y, -y
[[2.0, inf, inf, inf], [inf, 0.0, inf, inf], [inf, inf, inf, inf]]
>>> table.faces(0, 0)
[-1.0, 1.0]
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["TABLE_CELLS", "PairDistances"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

TABLE_CELLS = 1 << 23
"""Most cells (all pairs together) kept in a table; beyond, faces are computed per lookup."""
BATCH = 1 << 18
"""Most (query, box) couples evaluated at once when cells are filled (bounds the memory)."""


class PairDistances:
    """The free distances of every pair of parts along the ``2 D`` axis directions.

    Parameters
    ----------
    lo, hi : (n, D) float arrays
        The obstacle boxes (relative offsets ``p_i - p_j`` at which the pieces overlap),
        in the search's units.
    i, j : (n,) int arrays
        The parts of each box (``i < j``).
    eps : float
        Tolerance of "strictly inside" and "in front of" (0 on a lattice).
    integral : bool
        Whether every coordinate (boxes, and every offset looked up) is a whole number (of
        lattice steps, below ``2**52``): each whole offset of a pair's range is then a cell,
        found by a linear index, as long as they number at most :data:`TABLE_CELLS` (else the
        cells are the thresholds' points and intervals, as for floats).

    Attributes
    ----------
    pairs : list of (int, int)
        The pairs of parts with obstacles, sorted; the second axis of every lookup.
    pi, pj : (P,) int arrays
        Their first and second parts.
    """

    def __init__(
        self,
        lo: FloatArray,
        hi: FloatArray,
        i: NDArray[np.intp],
        j: NDArray[np.intp],
        *,
        eps: float,
        integral: bool,
    ) -> None:
        n, D = lo.shape
        self.D, self.eps, self.integral = D, float(eps), bool(integral)
        order = np.lexsort((j, i))
        self.lo, self.hi = lo[order], hi[order]
        i, j = np.asarray(i)[order], np.asarray(j)[order]
        new_pair = np.ones(n, dtype=bool)
        new_pair[1:] = (i[1:] != i[:-1]) | (j[1:] != j[:-1])
        self.starts = new_pair.nonzero()[0].astype(np.int64)
        self.counts = np.diff(np.append(self.starts, n)).astype(np.int64)
        self.pi = i[self.starts].astype(np.intp)
        self.pj = j[self.starts].astype(np.intp)
        self.pairs = list(zip(self.pi.tolist(), self.pj.tolist(), strict=True))
        P = len(self.pairs)
        self._faces: dict[tuple[int, int], list[float]] = {}
        self.integral = self.integral and P > 0
        self.low = self.high = np.zeros((P, D))
        width = np.ones((P, D), dtype=np.int64)
        if self.integral:  # one cell per whole offset, in each pair's range
            self.low = np.minimum.reduceat(self.lo, self.starts, axis=0) - 1.0
            self.high = np.maximum.reduceat(self.hi, self.starts, axis=0) + 1.0
            width = (self.high - self.low + 1).astype(np.int64)
            if float(np.prod(width.astype(np.float64), axis=1).sum()) > TABLE_CELLS:
                self.integral = False
        if self.integral:
            self.strides = _strides(width)
            sizes = self.strides[:, 0] * width[:, 0]
        else:  # one cell per point and open interval between thresholds, per pair and axis
            pair_of_box = np.repeat(np.arange(P), self.counts)
            group = (pair_of_box[:, None] * D + np.arange(D)).ravel()  # (n * D,)
            values = np.concatenate([(self.lo + eps).ravel(), (self.hi - eps).ravel()])
            group = np.concatenate([group, group])
            srt = np.lexsort((values, group))
            values, group = values[srt], group[srt]
            keep = np.ones(len(values), dtype=bool)
            keep[1:] = (group[1:] != group[:-1]) | (values[1:] != values[:-1])
            self.thresholds, tgroup = values[keep], group[keep]
            self.tcount = np.bincount(tgroup, minlength=P * D).astype(np.int64)
            self.tstart = self.tcount.cumsum() - self.tcount
            self.strides = _strides((2 * self.tcount + 1).reshape(P, D))
            sizes = self.strides[:, 0] * (2 * self.tcount.reshape(P, D)[:, 0] + 1)
        self.base = sizes.cumsum() - sizes
        # on a lattice the cell of y is base + sum((y - low) * strides): origin folds it in
        self.origin = (self.base - (self.low * self.strides).sum(axis=1)).astype(np.float64)
        self.fstrides = self.strides.astype(np.float64)
        total = int(sizes.sum())
        self.table: FloatArray | None = None
        self.filled: NDArray[np.bool_] | None = None
        if total <= TABLE_CELLS:
            self.table = np.empty((total, 2 * D))
            self.filled = np.zeros(total, dtype=bool)

    def distances(self, y: FloatArray) -> FloatArray:
        """Free distances ``(m, P, 2 D)`` at relative offsets ``y`` of shape ``(m, P, D)``:
        along ``+e_0, -e_0, +e_1, ...``; 0 where the pair is blocked, ``inf`` where free."""
        faces = self.faces_at(y)
        out = np.empty_like(faces)
        np.maximum(faces[..., 0::2] - y, 0.0, out=out[..., 0::2])
        np.maximum(y - faces[..., 1::2], 0.0, out=out[..., 1::2])
        return out

    def faces_at(self, y: FloatArray) -> FloatArray:
        """Per pair and direction the face coordinate met first (``(m, P, 2 D)``): the least
        ``lo_a`` ahead along ``+e_a`` (``inf``: none), the greatest ``hi_a`` along ``-e_a``."""
        m, P, D = y.shape
        if m == 0 or P == 0:
            return np.zeros((m, P, 2 * D))
        flat = self._cells(y).ravel()
        ys = y.reshape(-1, D)
        if self.table is None or self.filled is None:
            u, first, inverse = np.unique(flat, return_index=True, return_inverse=True)
            return self._compute(first % P, ys[first])[inverse.ravel()].reshape(m, P, 2 * D)
        missing = ~self.filled[flat]
        if missing.any():
            rows = missing.nonzero()[0]
            u, first = np.unique(flat[rows], return_index=True)
            rows = rows[first]
            self.table[u] = self._compute(rows % P, ys[rows])
            self.filled[u] = True
        return self.table[flat].reshape(m, P, 2 * D)

    def faces(self, p: int, a: int) -> list[float]:
        """Sorted distinct face coordinates of pair ``p``'s boxes along axis ``a``."""
        out = self._faces.get((p, a))
        if out is None:
            s, c = int(self.starts[p]), int(self.counts[p])
            values = np.concatenate([self.lo[s : s + c, a], self.hi[s : s + c, a]])
            out = self._faces[p, a] = np.unique(values).tolist()
        return out

    def _cells(self, y: FloatArray) -> IntArray:
        """The cell of every pair's offset (``(m, P)`` indices into the table)."""
        m, P, D = y.shape
        if self.integral:
            scaled = np.clip(y, self.low, self.high)
            scaled *= self.fstrides
            at = scaled[..., 0] + self.origin
            for c in range(1, D):
                at += scaled[..., c]
            return at.astype(np.int64)
        cell = np.empty((m, P, D), dtype=np.int64)
        for g in range(P * D):  # one sorted search per pair and axis
            p, c = divmod(g, D)
            s, t = int(self.tstart[g]), int(self.tcount[g])
            th = self.thresholds[s : s + t]
            r = np.searchsorted(th, y[:, p, c])
            cell[:, p, c] = 2 * r + (th[np.minimum(r, t - 1)] == y[:, p, c])
        return self.base + (cell * self.strides).sum(axis=2)

    def _compute(self, p: NDArray[np.intp], y: FloatArray) -> FloatArray:
        """The faces met from offsets ``y`` (``(q, D)``) of pairs ``p``, from the boxes."""
        q, D = y.shape
        out = np.empty((q, 2 * D))
        cnt = self.counts[p]
        ends = cnt.cumsum()
        done = 0
        while done < q:  # batches of at most BATCH (query, box) couples
            lim = ends[done] - cnt[done] + BATCH
            stop = max(int(np.searchsorted(ends, lim, side="right")), done + 1)
            out[done:stop] = self._compute_batch(p[done:stop], y[done:stop])
            done = stop
        return out

    def _compute_batch(self, p: NDArray[np.intp], y: FloatArray) -> FloatArray:
        q, D = y.shape
        eps = self.eps
        cnt = self.counts[p]
        seg = cnt.cumsum() - cnt
        rows = np.repeat(np.arange(q), cnt)
        box = np.repeat(self.starts[p] - seg, cnt) + np.arange(int(cnt.sum()))
        lo, hi, yy = self.lo[box], self.hi[box], y[rows]
        inside = (yy > lo + eps) & (yy < hi - eps)
        others = (inside.sum(axis=1)[:, None] - inside) == D - 1
        ahead = np.where(others & (yy <= lo + eps), lo, np.inf)
        behind = np.where(others & (yy >= hi - eps), hi, -np.inf)
        out = np.empty((q, 2 * D))
        out[:, 0::2] = np.minimum.reduceat(ahead, seg, axis=0)
        out[:, 1::2] = np.maximum.reduceat(behind, seg, axis=0)
        return out


def _strides(width: IntArray) -> IntArray:
    """Row-major strides of per-pair grids of ``width[p]`` cells along each axis."""
    strides = np.ones_like(width)
    for c in range(width.shape[1] - 2, -1, -1):
        strides[:, c] = strides[:, c + 1] * width[:, c + 1]
    return strides
