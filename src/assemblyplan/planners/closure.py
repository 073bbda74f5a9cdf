"""Per-axis longest-path closures: the cell questions of the floorgraph search, incrementally.

The cells of the D-node search over floorgraph cells (paper §4.3.4-4.3.5,
:mod:`assemblyplan.planners.floorgraph`) are intersections of pair cells, each a box of one
pair's offset ``y = p_i - p_j``. Such a cell is a difference system that falls apart into one
small system per axis, on the parts' positions along that axis and the origin (the base's
position is folded into the bounds): a pair cell's lower bound ``y_a >= l`` is the edge
``j -> i`` of weight ``l`` (``x_i >= x_j + l``), its upper bound the edge ``i -> j`` of weight
``-h``. Kept as its *closure*, the matrix ``L[a, u, v]`` of longest paths (``x_v >= x_u + L``),
a cell answers every question of the search by lookups:

* **empty** exactly when a cycle is positive (a diagonal entry above ``tol.feasibility``), as in
  :mod:`assemblyplan.lp.difference`;
* its **projection** on every pair's offset at once, exactly: ``y_a`` ranges over
  ``[L[a, j, i], -L[a, i, j]]`` (shifted by the base's offset);
* whether it **meets the interior** of a pair's box obstacles: that box reaches into theirs;
* a **point**: the longest path from a virtual source to every variable.

A closure is built by Floyd-Warshall on all axes at once (``O(s^3)`` for ``s`` parts, with the
axes stacked) and grows by one pair cell in ``O(s^2)``: an edge ``u -> v`` of weight ``w`` closes
as ``L' = max(L, L[:, u] + w + L[v, :])``. Reduction asks of a cell without one pair cell
whether it still avoids every inactive obstacle; its projection contains the old one, so only
the pairs whose projection grew, and the dropped pair, are looked at.

Examples
--------
>>> import numpy as np
>>> from assemblyplan.problem import make_assembly, spatial_part
>>> from assemblyplan.constraints.translational import compile_translational
>>> from assemblyplan.planners.floorgraph import pair_cover
>>> row = [spatial_part(n, boxes=[[i, 0, 0, i + 1, 1, 1]]) for i, n in enumerate("AB")]
>>> system = compile_translational(make_assembly("row", 3, row))
>>> cover = pair_cover(system)
>>> k = AxisClosures(system, cover)
>>> holding = [c for c in range(len(cover[0].rows)) if k.holds(0, c, system.start)]
>>> L = k.closure([(0, holding[0])])
>>> lo, hi = k.projections(L)
>>> lo[0].tolist(), hi[0].tolist()  # y = p_A - p_B: A stays left of B, the rest is free
([-inf, -inf, -inf], [0.0, inf, inf])
>>> print(k.first_met(L, np.array([False])))  # the only pair is active: nothing to meet
None
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from assemblyplan.constraints.translational import Obstacle, TranslationalSystem

__all__ = ["AxisClosures", "PairCells"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
BoolArray = NDArray[np.bool_]


@dataclass(frozen=True, eq=False)
class PairCells:
    """One pair of parts: its obstacles and its floorgraph cells as rows ``A x >= b``
    (made by :func:`assemblyplan.planners.floorgraph.pair_cover`)."""

    index: int
    i: int
    j: int
    obstacles: tuple[Obstacle, ...]
    rows: tuple[FloatArray, ...]
    rhs: tuple[FloatArray, ...]
    lo: FloatArray
    """``(cells, D)``: the cells as boxes of ``y = p_i - p_j`` (``-inf`` / ``inf`` open)."""
    hi: FloatArray
    pv: NDArray[np.intp]
    """``(D,)``: the variable of ``p_i`` per axis (``d`` for the base), and of ``p_j``."""
    qv: NDArray[np.intp]
    shift: FloatArray
    """``(D,)``: ``y = x[pv] - x[qv] + shift`` (the base's offset folded in)."""
    diff: tuple[tuple[NDArray[np.intp], NDArray[np.intp], FloatArray], ...] = ()
    """Per cell its rows as differences ``x_p - x_q >= c`` (``d`` for the origin)."""


class AxisClosures:
    """Closures of cells made of floorgraph pair cells, and the questions asked of them.

    Parameters
    ----------
    system : TranslationalSystem
        An orthogonal system (every obstacle a box). Its ``tol`` decides: a cycle above
        ``tol.feasibility`` is positive, a cell meets an obstacle's interior when it reaches
        in by ``tol.interior_margin`` (``tol.roundoff`` for round-off), a projection grew when
        it did by more than ``tol.roundoff``.
    cover : sequence of PairCells
        Its floorgraph cells per pair (:func:`assemblyplan.planners.floorgraph.pair_cover`).
    """

    def __init__(self, system: TranslationalSystem, cover: Sequence[PairCells]) -> None:
        assert system.boxes is not None
        self.system, self.cover, self.tol = system, cover, system.tol
        D = self.D = system.dimension
        self.s = len(system.columns) + 1  # the parts that move, then the origin
        self.closure_bytes = 8 * D * self.s * self.s
        self.calls = 0
        n = len(cover)
        self.ni = np.empty((n, D), dtype=np.intp)
        self.nj = np.empty((n, D), dtype=np.intp)
        self.shift = np.zeros((n, D))
        for p in cover:
            self.ni[p.index] = self._nodes(p.pv)
            self.nj[p.index] = self._nodes(p.qv)
            self.shift[p.index] = p.shift
        # every pair cell as edges (axis, u, v, w): x_v >= x_u + w
        self.edges: list[list[tuple[IntArray, IntArray, IntArray, FloatArray]]] = []
        for p in cover:
            cells = []
            for c in range(len(p.rows)):
                lo, hi = p.lo[c], p.hi[c]
                ax, u, v, w = [], [], [], []
                for a in range(D):
                    if np.isfinite(lo[a]):
                        ax.append(a)
                        u.append(self.nj[p.index, a])
                        v.append(self.ni[p.index, a])
                        w.append(lo[a] - p.shift[a])
                    if np.isfinite(hi[a]):
                        ax.append(a)
                        u.append(self.ni[p.index, a])
                        v.append(self.nj[p.index, a])
                        w.append(p.shift[a] - hi[a])
                cells.append(
                    (
                        np.array(ax, dtype=np.intp),
                        np.array(u, dtype=np.intp),
                        np.array(v, dtype=np.intp),
                        np.array(w, dtype=np.float64),
                    )
                )
            self.edges.append(cells)
        # the obstacles, pair by pair (boxes of y), and where each pair's run starts and ends
        box_lo, box_hi = system.boxes
        ids = [ob.id for p in cover for ob in p.obstacles]
        self.ob_pair = np.array(
            [p.index for p in cover for _ in p.obstacles], dtype=np.intp
        ).reshape(-1)
        m, r = self.tol.interior_margin, self.tol.roundoff
        self.ob_lo = box_lo[ids] + m - r if ids else np.zeros((0, D))
        self.ob_hi = box_hi[ids] - m + r if ids else np.zeros((0, D))
        ok = np.all(box_lo[ids] + m <= box_hi[ids] - m, axis=1) if ids else np.zeros(0, bool)
        self.ob_ok: BoolArray = np.asarray(ok, dtype=bool)
        sizes = np.array([len(p.obstacles) for p in cover], dtype=np.intp)
        self.ob_end = np.cumsum(sizes)
        self.ob_start = self.ob_end - sizes
        # per pair the bounding box of its (margin-shrunk, proper) obstacles: a first filter
        self.bb_lo = np.full((n, D), np.inf)
        self.bb_hi = np.full((n, D), -np.inf)
        for q in range(n):
            a, e = self.ob_start[q], self.ob_end[q]
            good = self.ob_ok[a:e]
            if good.any():
                self.bb_lo[q] = self.ob_lo[a:e][good].min(axis=0)
                self.bb_hi[q] = self.ob_hi[a:e][good].max(axis=0)

    def _nodes(self, variables: IntArray) -> IntArray:
        """Per axis, the node of a pair side's variable (the origin for the base)."""
        d = self.system.d
        out = np.where(variables >= d, self.s - 1, variables // self.D)
        assert np.all((variables >= d) | (variables % self.D == np.arange(self.D)))
        return out.astype(np.intp)

    def empty_closure(self) -> FloatArray:
        """The closure of no constraint: only the zero paths."""
        L = np.full((self.D, self.s, self.s), -np.inf)
        diag = np.arange(self.s)
        L[:, diag, diag] = 0.0
        return L

    def closure(
        self,
        items: Iterable[tuple[int, int]],
        point: FloatArray | None = None,
    ) -> FloatArray | None:
        """The closure of the cell of pair cells ``items`` (and pinned at ``point``), by
        Floyd-Warshall; ``None`` when the cell is empty."""
        self.calls += 1
        L = self.empty_closure()
        parts = [self.edges[p][c] for p, c in items]
        if point is not None:
            parts.append(self._point_edges(point))
        if parts:
            ax = np.concatenate([e[0] for e in parts])
            u = np.concatenate([e[1] for e in parts])
            v = np.concatenate([e[2] for e in parts])
            w = np.concatenate([e[3] for e in parts])
            np.maximum.at(L, (ax, u, v), w)
        for k in range(self.s):
            np.maximum(L, L[:, :, k, None] + L[:, None, k, :], out=L)
        if float(np.diagonal(L, axis1=1, axis2=2).max()) > self.tol.feasibility:
            return None
        return L

    def closures_without(
        self, items: Sequence[tuple[int, int]], drop: Sequence[int]
    ) -> tuple[FloatArray, BoolArray]:
        """The closures of the cells of ``items`` without ``items[t]``, for every ``t`` in
        ``drop``, all at once (stacked Floyd-Warshall): ``(n, D, s, s)`` closures and which
        cells are nonempty."""
        self.calls += len(drop)
        n, D, s = len(drop), self.D, self.s
        L = np.full((n, D, s, s), -np.inf)
        diag = np.arange(s)
        L[:, :, diag, diag] = 0.0
        if items:
            es = [self.edges[p][c] for p, c in items]
            owner = np.repeat(np.arange(len(es)), [len(e[0]) for e in es])
            ax = np.concatenate([e[0] for e in es])
            u = np.concatenate([e[1] for e in es])
            v = np.concatenate([e[2] for e in es])
            w = np.concatenate([e[3] for e in es])
            keep = owner[None, :] != np.asarray(drop, dtype=np.intp)[:, None]
            t = np.nonzero(keep)
            np.maximum.at(L, (t[0], ax[t[1]], u[t[1]], v[t[1]]), w[t[1]])
        for k in range(s):
            np.maximum(L, L[..., k, None] + L[..., None, k, :], out=L)
        ok: BoolArray = np.diagonal(L, axis1=2, axis2=3).max(axis=(1, 2)) <= self.tol.feasibility
        return L, ok

    def _point_edges(self, point: FloatArray) -> tuple[IntArray, IntArray, IntArray, FloatArray]:
        """Edges pinning every moving part at ``point`` (origin to part and back)."""
        D, s = self.D, self.s
        x = np.asarray(point, dtype=np.float64)
        nodes = np.arange(len(x)) // D
        axes = np.arange(len(x)) % D
        o = np.full(len(x), s - 1, dtype=np.intp)
        return (
            np.concatenate([axes, axes]),
            np.concatenate([o, nodes]),
            np.concatenate([nodes, o]),
            np.concatenate([x, -x]),
        )

    def add(self, L: FloatArray, pair: int, cell: int) -> FloatArray | None:
        """The closure with pair cell ``(pair, cell)`` added, ``O(s^2)`` per bound; ``None``
        when the cell becomes empty. ``L`` is not changed."""
        self.calls += 1
        ax, u, v, w = self.edges[pair][cell]
        out = L.copy()
        for a, uu, vv, ww in zip(ax.tolist(), u.tolist(), v.tolist(), w.tolist(), strict=True):
            La = out[a]
            if La[uu, vv] >= ww:
                continue  # implied already
            np.maximum(La, La[:, uu, None] + ww + La[None, vv, :], out=La)
            if La[vv, uu] + ww > self.tol.feasibility:
                return None  # a positive cycle through the new edge
        return out

    def projections(self, L: FloatArray) -> tuple[FloatArray, FloatArray]:
        """``(lo, hi)``, each ``(pairs, D)``: the cell's range of every pair's offset."""
        axes = np.arange(self.D)[None, :]
        lo = L[axes, self.nj, self.ni] + self.shift
        hi = -L[axes, self.ni, self.nj] + self.shift
        return lo, hi

    def fits(self, L: FloatArray, pair: int) -> BoolArray:
        """Which cells of ``pair`` meet the cell (its projection on the pair's offset, exact
        for difference systems), within ``tol.feasibility``."""
        lo, hi = self.projections(L)
        p = self.cover[pair]
        slack = self.tol.feasibility
        ok: BoolArray = np.all((p.lo <= hi[pair] + slack) & (p.hi >= lo[pair] - slack), axis=1)
        return ok

    def holds(self, pair: int, cell: int, point: FloatArray) -> bool:
        """Whether the pair cell contains ``point`` (within ``tol.feasibility``)."""
        p = self.cover[pair]
        return bool(np.all(p.rows[cell] @ point >= p.rhs[cell] - self.tol.feasibility))

    def _met(self, lo: FloatArray, hi: FloatArray, pairs: IntArray) -> int | None:
        """The first of ``pairs`` (ascending) with an obstacle whose interior the projection
        box ``[lo, hi]`` reaches into by the margin on every axis."""
        for p in pairs.tolist():
            a, e = self.ob_start[p], self.ob_end[p]
            if a == e:
                continue
            plo, phi = lo[p], hi[p]
            meets = (plo <= self.ob_hi[a:e]) & (phi >= self.ob_lo[a:e])
            if np.any(meets.all(axis=1) & self.ob_ok[a:e]):
                return int(p)
        return None

    def first_met(self, L: FloatArray, inactive: BoolArray) -> int | None:
        """The first inactive pair whose obstacles the cell reaches into, or ``None``."""
        self.calls += 1
        lo, hi = self.projections(L)
        near = inactive & np.all((lo <= self.bb_hi) & (hi >= self.bb_lo), axis=1)
        return self._met(lo, hi, np.nonzero(near)[0])

    def own_clear(self, Ls: FloatArray, pairs: Sequence[int]) -> BoolArray:
        """For stacked closures ``Ls[t]``: whether cell ``t`` avoids the obstacles of pair
        ``pairs[t]`` (the pair a reduction trial drops), all at once."""
        P = np.asarray(pairs, dtype=np.intp)
        t = np.arange(len(P))[:, None]
        axes = np.arange(self.D)[None, :]
        lo = Ls[t, axes, self.nj[P], self.ni[P]] + self.shift[P]
        hi = -Ls[t, axes, self.ni[P], self.nj[P]] + self.shift[P]
        sizes = self.ob_end[P] - self.ob_start[P]
        out = np.ones(len(P), dtype=bool)
        if not sizes.sum():
            return out
        rep = np.repeat(np.arange(len(P)), sizes)
        first = np.cumsum(sizes) - sizes  # where each pair's run starts in the stacked list
        obs = np.arange(int(sizes.sum())) - first[rep] + self.ob_start[P][rep]
        meets = (lo[rep] <= self.ob_hi[obs]) & (hi[rep] >= self.ob_lo[obs])
        hit = meets.all(axis=1) & self.ob_ok[obs]
        np.logical_and.at(out, rep, ~hit)
        return out

    def still_clear(
        self,
        L: FloatArray,
        before: tuple[FloatArray, FloatArray],
        inactive: BoolArray,
        dropped: int,
    ) -> bool:
        """Whether a cell that contains one clear of every inactive obstacle (projections
        ``before``) still is, with pair ``dropped`` now inactive too: only the pairs whose
        projection grew, and ``dropped``, are looked at."""
        self.calls += 1
        lo, hi = self.projections(L)
        eps = self.tol.roundoff
        grew = np.any((lo < before[0] - eps) | (hi > before[1] + eps), axis=1)
        if self._met(lo, hi, np.array([dropped], dtype=np.intp)) is not None:
            return False  # the usual case: the dropped pair's own obstacles
        near = np.all((lo <= self.bb_hi) & (hi >= self.bb_lo), axis=1)
        look = np.nonzero(grew & inactive & near)[0]
        return self._met(lo, hi, look[look != dropped]) is None

    def point(self, L: FloatArray) -> FloatArray:
        """A point of the (nonempty) cell: per axis the longest path from a virtual source,
        the origin at 0."""
        pot = L.max(axis=1)  # (D, s): longest path into every node
        pot = pot - pot[:, -1:]
        nodes = np.arange(self.system.d) // self.D
        axes = np.arange(self.system.d) % self.D
        x: FloatArray = pot[axes, nodes]
        return x
