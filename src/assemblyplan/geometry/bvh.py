"""Bounding-volume hierarchies of axis-aligned boxes and their pair queries (paper §5.4).

§5.4 of the paper extracts "the triangle pairs that matter" for a configuration-space cell with a
bounding-volume hierarchy (Larsen et al. 1999): only pairs of features whose bounding volumes can
meet, for the relative offsets the cell allows, contribute constraints. Here the features are a
part's convex pieces (constraints must know which side is solid) and the volumes
axis-aligned boxes. A :class:`BoxTree` is a binary tree built top-down by median splits along the
longest axis of the box centres (one box per leaf); :func:`overlapping_pairs` walks two trees
together, breadth first and vectorised over the whole front of node pairs, and returns every pair
``(a, b)`` with box ``b`` meeting box ``a`` moved by some offset of a given box of offsets (closed
test: touching counts). It also counts the node pairs tested, the paper's "bounding volume pair
tests".

Examples
--------
Three unit boxes in a row against one box, with offsets in ``[0, 0.5]`` along x:

>>> import numpy as np
>>> from assemblyplan.geometry.bvh import BoxTree, overlapping_pairs
>>> row = BoxTree.of(np.array([[0, 0, 0], [2, 0, 0], [4, 0, 0]]), np.array([[1, 1, 1], [3, 1, 1],
...                  [5, 1, 1]]))
>>> one = BoxTree.of(np.array([[1.5, 0, 0]]), np.array([[1.8, 1, 1]]))
>>> pairs, tests = overlapping_pairs(row, one, np.zeros(3), np.array([0.5, 0, 0]))
>>> pairs.tolist()  # box 0 moved by 0.5 reaches 1.5; box 1 starts at 2 > 1.8
[[0, 0]]
>>> int(tests) <= 5
True
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["BoxTree", "overlapping_pairs"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]


@dataclass(frozen=True, eq=False)
class BoxTree:
    """A binary tree of boxes, node 0 the root.

    Attributes
    ----------
    lo, hi : (nodes, D) float arrays
        Each node's box (a leaf's is its item's box, an inner node's the union of its children).
    left, right : (nodes,) int arrays
        Children of inner nodes; ``-1`` at leaves.
    item : (nodes,) int array
        A leaf's item (the index of its box in the input); ``-1`` at inner nodes.
    size : (nodes,) float array
        The largest extent of each node's box (which node of a pair is split first).
    """

    lo: FloatArray
    hi: FloatArray
    left: IntArray
    right: IntArray
    item: IntArray
    size: FloatArray

    @staticmethod
    def of(lo: FloatArray, hi: FloatArray) -> BoxTree:
        """The tree of the boxes ``[lo[k], hi[k]]`` (``(n, D)`` arrays, ``n >= 1``).

        Built top-down: a node's items are split at the median of their box centres along the
        axis where those centres spread most, so the depth is ``ceil(log2 n)``. Every level is
        split at once (a sort within segments of one ordering of the items).
        """
        lo = np.asarray(lo, dtype=np.float64)
        hi = np.asarray(hi, dtype=np.float64)
        n = len(lo)
        if n == 0 or lo.shape != hi.shape or lo.ndim != 2:
            raise ValueError(f"a box tree needs (n, D) corner arrays with n >= 1; got {lo.shape}")
        centre = (lo + hi) / 2
        nodes = 2 * n - 1
        nlo, nhi = np.empty((nodes, lo.shape[1])), np.empty((nodes, lo.shape[1]))
        left = np.full(nodes, -1, dtype=np.intp)
        right = np.full(nodes, -1, dtype=np.intp)
        item = np.full(nodes, -1, dtype=np.intp)
        order = np.arange(n, dtype=np.intp)
        # the nodes of one level: their ids and the ranges of ``order`` they hold
        ids = np.zeros(1, dtype=np.intp)
        first, count = np.zeros(1, dtype=np.intp), np.full(1, n, dtype=np.intp)
        free = 1
        while len(ids):
            # the items of every node of the level, one node after the other
            pos = np.concatenate([np.arange(f, f + c) for f, c in zip(first, count, strict=True)])
            starts = np.concatenate([[0], np.cumsum(count)[:-1]])
            members = order[pos]
            nlo[ids] = np.minimum.reduceat(lo[members], starts, axis=0)
            nhi[ids] = np.maximum.reduceat(hi[members], starts, axis=0)
            leaf = count == 1
            item[ids[leaf]] = order[first[leaf]]
            inner = ~leaf
            if not inner.any():
                break
            # sort every inner node's items along its widest axis of centres
            c = centre[members]
            spread = np.maximum.reduceat(c, starts, axis=0) - np.minimum.reduceat(c, starts, axis=0)
            seg = np.repeat(np.arange(len(ids)), count)
            key = c[np.arange(len(pos)), np.argmax(spread, axis=1)[seg]]
            order[pos] = members[np.lexsort((key, seg))]
            ids, first, count = ids[inner], first[inner], count[inner]
            half = count // 2
            kids = free + 2 * np.arange(len(ids), dtype=np.intp)
            left[ids], right[ids] = kids, kids + 1
            free += 2 * len(ids)
            ids = np.stack([kids, kids + 1], axis=1).ravel()
            first = np.stack([first, first + half], axis=1).ravel()
            count = np.stack([half, count - half], axis=1).ravel()
        size = (nhi - nlo).max(axis=1)
        for a in (nlo, nhi, left, right, item, size):
            a.setflags(write=False)
        return BoxTree(nlo, nhi, left, right, item, size)

    def __len__(self) -> int:
        """The number of items (leaves)."""
        return (len(self.item) + 1) // 2


def overlapping_pairs(
    a: BoxTree, b: BoxTree, qlo: FloatArray, qhi: FloatArray
) -> tuple[IntArray, int]:
    """Every item pair ``(p, q)`` of ``a`` and ``b`` whose boxes meet for some offset of ``a``
    in ``[qlo, qhi]``: ``a.lo[p] + qlo <= b.hi[q]`` and ``b.lo[q] <= a.hi[p] + qhi`` on every
    axis (``qlo``, ``qhi`` may be infinite).

    Returns
    -------
    pairs : (m, 2) int array
        Item indices, sorted.
    tests : int
        Node pairs whose boxes were compared.
    """
    qlo = np.asarray(qlo, dtype=np.float64)
    qhi = np.asarray(qhi, dtype=np.float64)
    fa = np.zeros(1, dtype=np.intp)
    fb = np.zeros(1, dtype=np.intp)
    tests = 0
    found: list[IntArray] = []
    while len(fa):
        tests += len(fa)
        ok = np.all(a.lo[fa] + qlo <= b.hi[fb], axis=1) & np.all(b.lo[fb] <= a.hi[fa] + qhi, axis=1)
        fa, fb = fa[ok], fb[ok]
        leaf_a, leaf_b = a.item[fa] >= 0, b.item[fb] >= 0
        both = leaf_a & leaf_b
        if both.any():
            found.append(np.stack([a.item[fa[both]], b.item[fb[both]]], axis=1))
        split_a = ~leaf_a & (leaf_b | (a.size[fa] >= b.size[fb]))
        split_b = ~leaf_b & ~split_a
        sa, sb = fa[split_a], fb[split_b]
        fa = np.concatenate([a.left[sa], a.right[sa], fa[split_b], fa[split_b]])
        fb = np.concatenate([fb[split_a], fb[split_a], b.left[sb], b.right[sb]])
    if not found:
        return np.zeros((0, 2), dtype=np.intp), tests
    pairs = np.concatenate(found)
    pairs = pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]
    return pairs, tests
