"""The winding numbers of a binary space partition's leaves, found along its tree.

A leaf of the partition of a closed mesh (:mod:`~assemblyplan.geometry.bsp`) is a convex cell that
the surface does not cross, so the mesh's generalised winding number (Jacobson, Kavan and
Sorkine-Hornung, "Robust inside-outside segmentation using generalized winding numbers", 2013;
:func:`~assemblyplan.geometry.winding.winding_numbers`) is one whole number on it, the number of
times it is enclosed. Computing it directly costs the leaf's centre against every face, so for
the ``k`` wedges of a ``k``-sided tube the work grows with ``k`` squared. Instead:

A leaf was made by splitting its parent by the plane of some faces, and it touches them. Across a
point ``y`` of that plane (recorded with the split: a point of its largest fragment) the winding
number jumps by the signed count of the faces that cover ``y``, ``+1`` for each whose outward
normal points from the leaf's side to the other; the leaf on the other side at ``y`` is found by
descending the sibling subtree (point location in a BSP tree: Thibault and Naylor, "Set
operations on polyhedra using binary space partitioning trees", 1987), all points at once, a
level per step. So each leaf's winding number is a neighbour's plus a whole number. The links
make groups; one leaf of each group is computed directly (at the mean of its corners) and the
rest follow. A group is computed directly as a whole where a link's two ends disagree or a value
other than 0 and 1 comes out (a jump misjudged among nearly coplanar faces), and a leaf is its
own group where ``y`` lies within the tolerance of another plane on the way down. A regular
tube's wedges and its hole are one group: one winding number computed, not ``k + 1``.

Examples
--------
Two leaves of the cube ``[0, 2] x [0, 1] x [0, 1]`` split at ``x = 1`` by a face pointing to
``+x`` at ``y = (1, 0.5, 0.5)``: the left one is the right one's plus one.

>>> import numpy as np
>>> from assemblyplan.geometry.bsp_tree import PartitionTree, locate
>>> tree = PartitionTree()
>>> root = tree.add(-1, 0)
>>> left, right = tree.add(root, 0), tree.add(root, 1)
>>> tree.split(root, np.array([1.0, 0, 0]), 1.0, (left, right), (np.array([1.0, 0.5, 0.5]), 1))
>>> tree.leaf[left], tree.leaf[right] = 0, 1
>>> tree.step(left), tree.step(right)
(1, -1)
>>> locate(tree, np.array([[1.5, 0.5, 0.5], [1.0, 0.2, 0.2]]), np.array([root, root]), 1e-9).tolist()
[1, -1]
"""  # noqa: E501

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from assemblyplan.budget import Budget
from assemblyplan.geometry.winding import winding_numbers

__all__ = ["PartitionTree", "leaf_windings", "locate"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]


@dataclass
class PartitionTree:
    """A binary space partition as it is built (the partition's own scratch, never shared).

    Per node: its parent (-1 for the root) and side (0 below its parent's plane, 1 above); for a
    node that was split, its plane ``normal . x = offset``, its children (-1 for an empty half)
    and, when known, a point of the plane with the jump of the winding number across it there
    (below minus above); for a leaf, its number.
    """

    parent: list[int] = field(default_factory=list)
    side: list[int] = field(default_factory=list)
    normal: list[FloatArray] = field(default_factory=list)
    offset: list[float] = field(default_factory=list)
    children: list[tuple[int, int]] = field(default_factory=list)
    leaf: list[int] = field(default_factory=list)
    point: list[FloatArray] = field(default_factory=list)
    jump: list[int | None] = field(default_factory=list)

    def add(self, parent: int, side: int) -> int:
        """A new node below ``parent`` on ``side``; its number."""
        self.parent.append(parent)
        self.side.append(side)
        self.normal.append(np.zeros(3))
        self.offset.append(0.0)
        self.children.append((-1, -1))
        self.leaf.append(-1)
        self.point.append(np.zeros(3))
        self.jump.append(None)
        return len(self.parent) - 1

    def split(
        self,
        node: int,
        normal: FloatArray,
        offset: float,
        children: tuple[int, int],
        jump: tuple[FloatArray, int | None] | None,
    ) -> None:
        """Record that ``node`` was split by a plane into ``children``, and ``jump`` (a point of
        the plane and the jump there) when known."""
        self.normal[node], self.offset[node], self.children[node] = normal, offset, children
        if jump is not None:
            self.point[node], self.jump[node] = jump

    def step(self, node: int) -> int | None:
        """The winding number of the leaf ``node`` minus its neighbour's across the plane that
        made it (``None`` when unknown)."""
        s = self.parent[node]
        j = self.jump[s] if s >= 0 else None
        return None if j is None else (j if self.side[node] == 0 else -j)


def locate(tree: PartitionTree, points: FloatArray, nodes: IntArray, eps: float) -> IntArray:
    """The leaf below each node that holds each point (all at once, a level per step).

    Parameters
    ----------
    tree : PartitionTree
    points : (q, 3) float array
    nodes : (q,) int array
        Where each descent starts (-1: none).
    eps : float
        A point within ``eps`` of a plane on the way is on neither side.

    Returns
    -------
    (q,) int array
        Leaf numbers; -1 where a point lies within ``eps`` of a plane or in an empty half.
    """
    normal = np.array(tree.normal)
    offset = np.array(tree.offset)
    children = np.array(tree.children, dtype=np.intp).reshape(-1, 2)
    leaf = np.array(tree.leaf, dtype=np.intp)
    out = np.full(len(points), -1, dtype=np.intp)
    cur = np.array(nodes, dtype=np.intp)
    act = np.flatnonzero(cur >= 0)
    while len(act):
        node = cur[act]
        found = leaf[node] >= 0
        out[act[found]] = leaf[node[found]]
        act, node = act[~found], node[~found]
        d = np.einsum("ij,ij->i", points[act], normal[node]) - offset[node]
        clear = np.abs(d) > eps
        act, node, d = act[clear], node[clear], d[clear]
        nxt = children[node, (d > eps).astype(np.intp)]
        act, nxt = act[nxt >= 0], nxt[nxt >= 0]
        cur[act] = nxt
    return out


def _not_a_solid(centre: FloatArray, w: float) -> ValueError:
    x, y, z = centre.tolist()
    return ValueError(
        f"the mesh does not bound a solid: its winding number at ({x:g}, {y:g}, {z:g}) is "
        f"{w:.3g} (an inward orientation, overlapping shells or a gap)"
    )


def leaf_windings(
    mesh: tuple[FloatArray, IntArray],
    tree: PartitionTree,
    leaf_node: list[int],
    centres: FloatArray,
    eps: float,
    *,
    shift: FloatArray | None = None,
    along_tree: bool = True,
    budget: Budget | None = None,
) -> FloatArray:
    """The winding number of every leaf, each 0 or 1.

    Parameters
    ----------
    mesh : (vertices, faces)
        The mesh partitioned.
    tree : PartitionTree
    leaf_node : list of int
        Per leaf, its node.
    centres : (n, 3) float array
        Per leaf, the mean of its corners (where a winding number is computed directly).
    eps : float
        The partition's length tolerance.
    shift : (3,) float array or None
        Added to a centre named in an error (the caller's coordinates).
    along_tree : bool
        Follow the links (the module's description); ``False`` computes every leaf directly.
    budget : Budget or None
        Checked while winding numbers are computed.

    Returns
    -------
    (n,) float array
        Whole numbers, 0 or 1.

    Raises
    ------
    ValueError
        A leaf whose winding number is not 0 or 1, naming its centre.
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    V, F = mesh
    shift = np.zeros(3) if shift is None else shift
    n = len(leaf_node)
    ask, step, start = [], [], []
    for i, node in enumerate(leaf_node):
        jump = tree.step(node) if along_tree else None
        if jump is not None:
            ask.append(i)
            step.append(jump)
            start.append(tree.children[tree.parent[node]][1 - tree.side[node]])
    ask_a, step_a = np.array(ask, dtype=np.intp), np.array(step, dtype=np.intp)
    points = np.array([tree.point[tree.parent[leaf_node[i]]] for i in ask]).reshape(-1, 3)
    other = locate(tree, points, np.array(start, dtype=np.intp), eps)
    ok = other >= 0
    a, b, s = ask_a[ok], other[ok], step_a[ok]  # w[a] = w[b] + s
    graph = coo_matrix((np.ones(len(a)), (a, b)), shape=(n, n))
    _, group = connected_components(graph, directed=False)
    w = np.full(n, np.nan)
    _, anchors = np.unique(group, return_index=True)
    direct = winding_numbers(V, F, centres[anchors], budget=budget)
    for i, wi in zip(anchors.tolist(), direct.tolist(), strict=True):
        k = round(wi)
        if abs(wi - k) > 0.25 or k < 0 or k > 1:
            raise _not_a_solid(centres[i] + shift, wi)
        w[i] = k
    neighbours: list[list[tuple[int, int]]] = [[] for _ in range(n)]
    for ai, bi, si in zip(a.tolist(), b.tolist(), s.tolist(), strict=True):
        neighbours[ai].append((bi, -si))
        neighbours[bi].append((ai, si))
    todo = anchors.tolist()
    while todo:
        i = todo.pop()
        for j, sj in neighbours[i]:
            if np.isnan(w[j]):
                w[j] = w[i] + sj
                todo.append(j)
    # a link whose ends disagree, or a whole number other than 0 and 1 (a jump misjudged among
    # nearly coplanar faces): those groups directly
    doubtful = np.concatenate([group[a[w[a] != w[b] + s]], group[(w < 0) | (w > 1)]])
    if len(doubtful):
        redo = np.flatnonzero(np.isin(group, doubtful))
        w[redo] = winding_numbers(V, F, centres[redo], budget=budget)
    k = np.rint(w)
    bad = (np.abs(w - k) > 0.25) | (k < 0) | (k > 1)
    if bad.any():
        i = int(np.argmax(bad))
        raise _not_a_solid(centres[i] + shift, float(w[i]))
    return k
