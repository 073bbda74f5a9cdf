"""Local computation of constraints: obstacles built for the cells that reach them (paper §5.4).

The D-node search never needs a whole configuration space: only the obstacles whose interiors the
current cell, its doors and its successors can meet. For parts with many convex pieces (meshes)
building every obstacle of every pair of pieces up front is the product of their
counts; :class:`LocalObstacles` instead keeps one :class:`~assemblyplan.geometry.bvh.BoxTree` of
piece boxes per part and builds the obstacle of a pair of pieces the first time a query box
reaches it. A query is a box of the compound configuration space (a cell's bounding box, a
segment's, a point's); for each pair of parts ``i < j`` it bounds ``y = p_i - p_j`` by interval
arithmetic, and the obstacle ``B (+) (-A)`` of pieces ``A`` of ``i`` and ``B`` of ``j`` can meet
the query only if its box ``[lo_B - hi_A, hi_B - lo_A]`` meets that bound, that is if box ``B``
meets box ``A`` moved by some offset of the bound: one dual-tree query
(:func:`~assemblyplan.geometry.bvh.overlapping_pairs`) per pair of parts. The test is closed, so a
cell that only touches an obstacle's box still gets the obstacle: a query never misses an
obstacle that the box reaches.

:meth:`LocalObstacles.separated` and :meth:`LocalObstacles.height` answer, from the pieces'
vertices and without building anything, whether a pair lies apart from a box or behind a
plane: the search (:func:`assemblyplan.planners.translational.search`) skips such pairs. The
paper's figures are counted (:attr:`LocalObstacles.counts`): bounding-volume pair tests, piece
pairs reported, obstacles built.

Examples
--------
A bar between two walls, one piece each; only the obstacles the query box reaches are built:

>>> import numpy as np
>>> from assemblyplan.problem import make_assembly, spatial_part
>>> from assemblyplan.constraints.translational import compile_translational
>>> walls = spatial_part("W", boxes=[[0, 0, 0, 1, 1, 1], [3, 0, 0, 4, 1, 1]])
>>> bar = spatial_part("B", convex_pieces=[[[1, 0, 0], [3, 0, 0], [1, 1, 0], [3, 1, 0],
...                                          [1, 0, 1], [3, 0, 1], [1, 1, 1], [3, 1, 1.5]]])
>>> s = compile_translational(make_assembly("bar", 3, [walls, bar]), local=True)
>>> len(s.obstacles)  # none built yet
0
>>> ids = s.local.near(s.start - 0.01, s.start + 0.01)  # around the start: both walls touch
>>> sorted((s.obstacles[o].piece_i, s.obstacles[o].piece_j) for o in ids)
[(0, 0), (1, 0)]
>>> s.local.counts["built"], s.local.counts["piece_pairs"]
(2, 2)
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.geometry.bvh import BoxTree, overlapping_pairs

__all__ = ["SEPARATING_AXES", "LocalObstacles", "PairTrees"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

SEPARATING_AXES = 64
"""Most facet normals of one piece tried as separating axes by :meth:`LocalObstacles.separated`."""


@dataclass(frozen=True, eq=False)
class PairTrees:
    """The box trees of one pair of parts ``i < j`` and where their offsets sit in ``x``.

    Attributes
    ----------
    i, j : int
        The parts.
    tree_i, tree_j : BoxTree
        Their pieces' boxes (normalised units, offset 0).
    col_i, col_j : int or None
        First column of ``p_i`` / ``p_j`` in the compound space; ``None`` for the base.
    """

    i: int
    j: int
    tree_i: BoxTree
    tree_j: BoxTree
    col_i: int | None
    col_j: int | None


@dataclass(eq=False)
class LocalObstacles:
    """Obstacles of pairs of pieces, built when a query first reaches them (module docstring).

    Parameters
    ----------
    pairs : sequence of PairTrees
        One per pair of parts.
    fixed : (D,) float array
        The base's offset.
    build : callable
        ``build(i, j, a, b)`` makes the obstacle of piece ``a`` of part ``i`` and piece ``b`` of
        part ``j``, appends it to the system's obstacles and returns its id.
    pieces : sequence of sequences of (m, D) float arrays
        Every part's pieces (normalised units, offset 0).
    eps : callable
        ``eps(i, a, j, b)``: the allowance of that pair of pieces (normalised units).
    normals : callable
        ``normals(i, a)``: the unit facet normals of piece ``a`` of part ``i`` (for
        :meth:`separated`; an empty array: none tried).

    Attributes
    ----------
    counts : dict
        ``bv_tests`` (node pairs compared), ``piece_pairs`` (pairs reported, with repeats
        over queries), ``built`` (obstacles built), ``queries``.
    """

    pairs: Sequence[PairTrees]
    fixed: FloatArray
    build: Callable[[int, int, int, int], int]
    pieces: Sequence[Sequence[FloatArray]]
    eps: Callable[[int, int, int, int], float]
    normals: Callable[[int, int], FloatArray]
    counts: dict[str, int] = field(
        default_factory=lambda: {"queries": 0, "bv_tests": 0, "piece_pairs": 0, "built": 0}
    )
    _ids: dict[tuple[int, int, int, int], int] = field(default_factory=dict)

    def _part_box(self, col: int | None, lo: FloatArray, hi: FloatArray) -> tuple[Any, Any]:
        D = len(self.fixed)
        if col is None:
            return self.fixed, self.fixed
        return lo[col : col + D], hi[col : col + D]

    def candidates(
        self, lo: FloatArray, hi: FloatArray, margin: float = 0.0
    ) -> list[tuple[int, int, int, int]]:
        """The pairs of pieces ``(i, j, a, b)`` whose obstacles' boxes meet some configuration
        of the box ``[lo, hi]`` of the compound space (bounds may be infinite), in order of
        pairs of parts, then pieces; nothing is built.

        With a ``margin``, only obstacles whose boxes shrunk by it still meet the box: a point
        ``margin`` deep inside an obstacle lies in that shrunk box, so these are all the
        obstacles whose interiors a cell in ``[lo, hi]`` can reach by ``margin``."""
        lo = np.asarray(lo, dtype=np.float64) + margin
        hi = np.asarray(hi, dtype=np.float64) - margin
        self.counts["queries"] += 1
        out: list[tuple[int, int, int, int]] = []
        boxes = self.pair_boxes(lo, hi)
        for pt in self.pairs:
            found, tests = overlapping_pairs(pt.tree_i, pt.tree_j, *boxes[pt.i, pt.j])
            self.counts["bv_tests"] += tests
            self.counts["piece_pairs"] += len(found)
            out += [(pt.i, pt.j, a, b) for a, b in found.tolist()]
        return out

    def pair_boxes(
        self, lo: FloatArray, hi: FloatArray
    ) -> dict[tuple[int, int], tuple[FloatArray, FloatArray]]:
        """Per pair of parts, the box of ``y = p_i - p_j`` over the compound box ``[lo, hi]``."""
        out = {}
        for pt in self.pairs:
            ilo, ihi = self._part_box(pt.col_i, lo, hi)
            jlo, jhi = self._part_box(pt.col_j, lo, hi)
            with np.errstate(invalid="ignore"):  # inf - inf: an unbounded side stays unbounded
                out[(pt.i, pt.j)] = (
                    np.nan_to_num(ilo - jhi, nan=-np.inf, neginf=-np.inf),
                    np.nan_to_num(ihi - jlo, nan=np.inf, posinf=np.inf),
                )
        return out

    def separated(
        self, key: tuple[int, int, int, int], ylo: FloatArray, yhi: FloatArray, margin: float
    ) -> bool:
        """Whether every ``y`` of the box ``[ylo, yhi]`` lies outside the obstacle of ``key``
        by ``margin`` along one facet normal of either piece (a separating axis of the box
        and the obstacle, which is never built here): ``n . y >= h(n) - margin`` with
        ``h(n)`` the obstacle's support. Tried: the facet normals of pieces with few facets
        (:data:`SEPARATING_AXES`), and the direction between the pieces' vertex centroids
        within the box's bounded coordinates (two round pieces side by side)."""
        i, j, a, b = key
        A, B = self.pieces[i][a], self.pieces[j][b]
        gap = A.mean(axis=0) - B.mean(axis=0)  # from the obstacle towards y = 0
        gap[~(np.isfinite(ylo) & np.isfinite(yhi))] = 0.0  # along the box's bounded sides
        length = float(np.linalg.norm(gap))
        towards = gap[None, :] / length if length > 0 else np.zeros((0, len(gap)))
        for normals in (self.normals(j, b), -self.normals(i, a), towards):
            if not 0 < len(normals) <= SEPARATING_AXES:
                continue
            with np.errstate(invalid="ignore"):  # 0 * inf: that axis does not count
                low = np.minimum(normals * ylo, normals * yhi)
            least = np.nan_to_num(low, nan=0.0, neginf=-np.inf).sum(axis=1)
            h = (normals @ B.T).max(axis=1) - (normals @ A.T).min(axis=1) - self.eps(i, a, j, b)
            if np.any(least >= h - margin):
                return True
        return False

    def obstacle(self, key: tuple[int, int, int, int]) -> int:
        """The id of the obstacle of pieces ``key = (i, j, a, b)``, built if need be."""
        o = self._ids.get(key)
        if o is None:
            o = self._ids[key] = self.build(*key)
            self.counts["built"] += 1
        return o

    def built(self, key: tuple[int, int, int, int]) -> int | None:
        """The id of that obstacle if it is built, else ``None``."""
        return self._ids.get(key)

    def near(self, lo: FloatArray, hi: FloatArray, margin: float = 0.0) -> list[int]:
        """The ids of the :meth:`candidates`' obstacles, building those not built yet."""
        return [self.obstacle(key) for key in self.candidates(lo, hi, margin)]

    def height(self, key: tuple[int, int, int, int], normal: FloatArray) -> float:
        """The support ``max n . y`` of the obstacle of ``key`` (shrunk by its pair's
        allowance), from the pieces' vertices: nothing is built."""
        i, j, a, b = key
        return float(
            np.max(self.pieces[j][b] @ normal)
            - np.min(self.pieces[i][a] @ normal)
            - self.eps(i, a, j, b)
        )
