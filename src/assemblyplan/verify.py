"""Independent swept-volume verification of disassembly plans in 2D and 3D (DESIGN.md §6).

A plan (DESIGN.md §4) is a tree of nodes; a node takes apart its ``parts`` along a path of
waypoints (each part's offset from its input placement, consecutive waypoints joined by
straight-line simultaneous motion) and then lets every part move on forever with its ``escape``
velocity; parts of exactly equal velocity form the groups that come apart, and every group of
more than one part is taken apart by a child (or listed in ``plan.stuck``, or lies inside one of
the assembly's ``groups``, the sets of parts that may stay together).

The verifier re-checks all of it from the input geometry alone: it never uses the constraint or
planner code. For a straight-line step, the motion of part ``i`` relative to part ``j`` is a
translation from ``r0`` to ``r1``, so the region a convex piece of ``i`` sweeps relative to
``j`` is the convex hull of the piece at both ends.

*Planar parts.* The verifier does not even use the convex pieces the planners work with: each
part's polygons are cut into triangles (shapely's constrained Delaunay triangulation; triangles
are convex). The step is collision-free for the pair when the total area of the intersections
of the swept hulls with the triangles of ``j`` is at most ``area_rtol * scale**2`` (``scale``
the assembly's bounding-box diagonal): touching and sliding contact are legal. That sum
(bounding boxes and an STRtree skip far pairs; all hulls of a step are built and intersected in
a few vectorised shapely calls) may count an overlap twice, so a pair over the threshold is
measured once more exactly (the union of its swept hulls intersected with the other part)
before it is reported.

*Spatial parts.* ``Part.pieces`` (the user's own convex pieces, each the hull of its vertices;
flat ones have no interior and are dropped) are checked pair by pair with an exact, LP-free
separating-axis test (:func:`swept_depth`): the swept hull is the Minkowski sum of the piece
and the motion segment, so its face normals are those of the piece and ``d x e`` (``d`` the
motion, ``e`` an edge of the piece), and its edges are the piece's and ``d``. Projected on
those, on the other piece's face normals and on the cross products of the two edge sets, the
least overlap of the two intervals is the penetration depth (positive exactly when the
interiors meet). A pair of parts collides when some pair of pieces penetrates by more than
``depth_rtol * scale``; touching and sliding contact have depth 0. Part and piece bounding boxes
skip far pairs; the projections of all candidate pairs of a step are computed in a few
vectorised numpy calls, with the edge-edge axes only for pairs the face normals do not
separate.

All pairs of a node are checked on every step, including parts that end up in one group, since
waypoints may move them relative to each other. The escape is checked as one more straight-line
step (for pairs in different groups), from the last waypoint to the time ``T`` after which the
bounding boxes of every two groups are disjoint on some axis on which they move apart or not at
all (so they stay disjoint for ever); see :func:`clear_time`.

Every fault is a failure message, never an exception: unknown or missing parts, vectors of the
wrong dimension or not finite, a root that does not start in the input placement (all offsets
equal), a child that does not start where its parent ended or that is not one of its parent's
groups, a node without escape that is not in ``plan.stuck``, a group with neither a child nor
a ``stuck`` entry, and every colliding step, named by node, step, pair and overlap area (2D)
or penetration depth (3D). An assembly of another dimension, or with parts of mixed dimensions,
malformed 3D pieces or a part without any solid piece, is reported and not swept.

Examples
--------
>>> from assemblyplan.problem import make_assembly, planar_part
>>> from assemblyplan.plan import Plan, PlanNode
>>> from assemblyplan.verify import verify
>>> asm = make_assembly("two", 2, [planar_part("A", [[0, 0], [1, 0], [1, 1], [0, 1]]),
...                                planar_part("B", [[1, 0], [2, 0], [2, 1], [1, 1]])])
>>> start = {"A": (0.0, 0.0), "B": (0.0, 0.0)}
>>> verify(asm, Plan("disassemblable", PlanNode(("A", "B"), (start,),
...                                             {"A": (0.0, 0.0), "B": (1.0, 0.0)}))).ok
True
>>> bad = verify(asm, Plan("disassemblable", PlanNode(("A", "B"), (start,),
...                                                   {"A": (0.0, 0.0), "B": (-1.0, 0.0)})))
>>> bad.ok, bad.failures
(False, ('node (A, B), escape (t <= 2): A and B overlap by area 1',))
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.plan import Plan
from assemblyplan.problem import Assembly, Part

__all__ = ["VerifyReport", "clear_time", "part_triangles", "swept_depth", "verify"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]


@dataclass(frozen=True)
class VerifyReport:
    """The verifier's verdict on a plan.

    Attributes
    ----------
    ok : bool
        Whether the plan passed every check (``failures`` is empty).
    failures : tuple of str
        One human-readable message per fault. Collisions name the node (by its parts), the
        step (``waypoint 0`` for a one-waypoint path, ``step k-1->k`` for the motion from
        waypoint ``k-1`` to ``k``, ``escape (t <= T)`` for the escape), the two parts and, in
        2D, the overlap area (``A and B overlap by area 1``, in the assembly's units squared),
        in 3D the penetration depth (``A and B penetrate by depth 0.5``, in its units: the
        deepest over the pairs of convex pieces of the two parts).
    steps_checked : int
        Straight-line motions swept (static checks and escapes included), over all nodes.
    clear_time : float
        The root's escape time ``T``: from the last waypoint, after moving ``T`` times its
        velocity every group of the root is clear of the others for ever (0.0 without a root
        escape or when the groups are clear at once).
    clear_times : tuple of (tuple of str, float)
        The same time for every node with an escape, keyed by the node's parts, in tree order.
    """

    ok: bool
    failures: tuple[str, ...]
    steps_checked: int = 0
    clear_time: float = 0.0
    clear_times: tuple[tuple[tuple[str, ...], float], ...] = ()


def part_triangles(part: Part) -> FloatArray:
    """The verifier's convex pieces of a planar part: triangles tiling its polygons.

    Built from ``part.polygons`` with shapely's constrained Delaunay triangulation, independently
    of ``part.pieces``; triangles of zero area are dropped.

    Parameters
    ----------
    part : Part
        A planar part.

    Returns
    -------
    (n, 3, 2) float array
        The triangles' vertices in the part's input placement (``n == 0`` for a part without
        polygons).

    Examples
    --------
    >>> from assemblyplan.problem import planar_part
    >>> ring = planar_part("R", [[0, 0], [3, 0], [3, 3], [0, 3]],
    ...                    holes=[[[1, 1], [2, 1], [2, 2], [1, 2]]])
    >>> tris = part_triangles(ring)
    >>> tris.shape
    (8, 3, 2)
    >>> from assemblyplan.geometry.polygon import ring_area
    >>> float(sum(abs(ring_area(t)) for t in tris))
    8.0
    """
    import shapely

    chunks = []
    for poly in part.polygons:
        cdt = shapely.constrained_delaunay_triangles(poly.to_shapely())
        tris = shapely.get_parts(cdt)
        if len(tris) == 0:
            continue
        rings = shapely.get_exterior_ring(tris)
        if not np.all(shapely.get_num_coordinates(rings) == 4):  # pragma: no cover - GEOS contract
            raise RuntimeError(f"part {part.name!r}: triangulation returned a non-triangle")
        chunks.append(shapely.get_coordinates(rings).reshape(-1, 4, 2)[:, :3])
    if not chunks:
        return np.zeros((0, 3, 2))
    t = np.concatenate(chunks)
    e1, e2 = t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]
    area = 0.5 * np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])
    return np.ascontiguousarray(t[area > 0.0])


def clear_time(
    lo: FloatArray, hi: FloatArray, velocity: FloatArray, group: Sequence[int]
) -> tuple[float, tuple[int, int] | None]:
    """Time after which the bounding boxes of every two groups are disjoint for ever.

    For two groups with relative velocity ``w`` and an axis with ``w_k > 0`` the intervals are
    disjoint (the first above the second) from ``t = (hi_2 - lo_1) / w_k`` on, and stay so; for
    ``w_k < 0`` symmetrically; an axis with ``w_k == 0`` on which the intervals are disjoint
    (touching allowed) already counts from ``t = 0``. The pair is clear after the earliest of its
    axes; the answer is the latest pair, never negative.

    Parameters
    ----------
    lo, hi : (k, D) float arrays
        Bounding box of each part at the start of the escape.
    velocity : (k, D) float array
        Each part's escape velocity.
    group : sequence of int, length k
        Group label of each part (parts of one group share a velocity).

    Returns
    -------
    T : float
        The clear time (``inf`` when some pair of groups never separates).
    pair : (int, int) or None
        Labels of a pair of groups that never separates, or ``None``.

    Examples
    --------
    >>> import numpy as np
    >>> lo = np.array([[0.0, 0.0], [1.0, 0.0]])
    >>> hi = np.array([[1.0, 1.0], [2.0, 1.0]])
    >>> clear_time(lo, hi, np.array([[0.0, 0.0], [1.0, 0.0]]), [0, 1])
    (0.0, None)
    >>> clear_time(lo, hi, np.array([[0.0, 0.0], [-2.0, 0.0]]), [0, 1])
    (1.0, None)
    """
    labels = sorted(set(group))
    g = np.asarray(group)
    glo = np.array([lo[g == a].min(axis=0) for a in labels])
    ghi = np.array([hi[g == a].max(axis=0) for a in labels])
    gv = np.array([velocity[int(np.flatnonzero(g == a)[0])] for a in labels])
    worst = 0.0
    for a in range(len(labels)):
        for b in range(a + 1, len(labels)):
            w = gv[a] - gv[b]
            best = math.inf
            for k in range(len(w)):
                if w[k] > 0:
                    t = (ghi[b, k] - glo[a, k]) / w[k]
                elif w[k] < 0:
                    t = (glo[b, k] - ghi[a, k]) / w[k]
                elif ghi[a, k] <= glo[b, k] or ghi[b, k] <= glo[a, k]:
                    t = 0.0  # apart on this axis already, and not moving on it
                else:
                    continue
                best = min(best, max(0.0, float(t)))
            if not math.isfinite(best):
                return math.inf, (labels[a], labels[b])
            worst = max(worst, best)
    return worst, None


_CHUNK = 1 << 15  # candidate triangle pairs screened at once (bounds the temporary arrays)


def _edge_normals(t: FloatArray) -> FloatArray:
    """``(H, 3, 2)`` normals (unnormalised) of the edges of ``(H, 3, 2)`` triangles."""
    e = np.roll(t, -1, axis=1) - t
    return np.stack([-e[..., 1], e[..., 0]], axis=-1)


def _apart(swept: FloatArray, tri: FloatArray, d: FloatArray) -> NDArray[np.bool_]:
    """Whether each swept hull and triangle have a separating axis (touching counts as apart).

    ``swept`` is ``(H, 6, 2)``: a triangle at both ends of its relative motion ``d`` (``(H, 2)``);
    the hull's edges are parallel to the triangle's edges or to ``d``, so together with the other
    triangle's edge normals these axes decide whether the two convex sets overlap in area. A
    screen only: hulls it cannot separate are intersected by shapely.
    """
    dn = np.stack([-d[:, 1], d[:, 0]], axis=-1)[:, None, :]
    axes = np.concatenate([_edge_normals(swept[:, :3]), dn, _edge_normals(tri)], axis=1)
    axes_t = np.swapaxes(axes, 1, 2)  # (H, 2, 7)
    pa = np.matmul(swept, axes_t)  # (H, 6, 7)
    pb = np.matmul(tri, axes_t)  # (H, 3, 7)
    gap = np.maximum(pb.min(axis=1) - pa.max(axis=1), pa.min(axis=1) - pb.max(axis=1))
    valid = np.any(axes != 0.0, axis=2)  # a motion d = 0 gives no axis
    return np.any((gap >= 0.0) & valid, axis=1)


@dataclass(frozen=True, eq=False)
class _Geometry:
    """Triangles of all parts in their input placement, with one STRtree per part."""

    tris: FloatArray  # (n, 3, 2)
    start: IntArray  # (k + 1,) triangles of part p are start[p]:start[p + 1]
    lo: FloatArray  # (k, 2) bounding box of each part
    hi: FloatArray
    shapes: Any  # (n,) shapely polygons of the triangles
    trees: tuple[Any, ...]  # (k,) shapely.STRtree over each part's triangles
    outlines: Any  # (k,) each part's polygons as one shapely geometry

    @staticmethod
    def build(parts: Sequence[Part]) -> _Geometry:
        import shapely

        per = [part_triangles(p) for p in parts]
        counts = np.array([len(t) for t in per], dtype=np.intp)
        start = np.concatenate([[0], np.cumsum(counts)]).astype(np.intp)
        tris = np.concatenate(per) if per else np.zeros((0, 3, 2))
        lo = np.array([t.reshape(-1, 2).min(axis=0) if len(t) else np.zeros(2) for t in per])
        hi = np.array([t.reshape(-1, 2).max(axis=0) if len(t) else np.zeros(2) for t in per])
        shapes = shapely.polygons(tris)
        outlines = np.array(
            [shapely.union_all([poly.to_shapely() for poly in p.polygons]) for p in parts],
            dtype=object,
        )
        return _Geometry(
            tris=tris,
            start=start,
            lo=lo.reshape(-1, 2),
            hi=hi.reshape(-1, 2),
            shapes=shapes,
            trees=tuple(
                shapely.STRtree(shapes[start[p] : start[p + 1]]) for p in range(len(parts))
            ),
            outlines=outlines,
        )

    def swept_overlap(
        self, pi: IntArray, pj: IntArray, r0: FloatArray, r1: FloatArray
    ) -> FloatArray:
        """Summed overlap area of each pair when part ``pi[p]`` moves from ``r0[p]`` to
        ``r1[p]`` relative to part ``pj[p]`` (``(P,)`` parts, ``(P, 2)`` relative offsets):
        the sum over triangles ``s`` of ``pi[p]`` and ``u`` of ``pj[p]`` of the area of
        ``hull(s + r0, s + r1)`` intersected with ``u``."""
        import shapely

        out = np.zeros(len(pi))
        if len(pi) == 0:
            return out
        lo_i = self.lo[pi] + np.minimum(r0, r1)
        hi_i = self.hi[pi] + np.maximum(r0, r1)
        near = np.flatnonzero(
            np.all(lo_i < self.hi[pj], axis=1) & np.all(hi_i > self.lo[pj], axis=1)
        )
        if len(near) == 0:
            return out
        counts = self.start[pi[near] + 1] - self.start[pi[near]]
        pair = np.repeat(near, counts)  # the pair each swept triangle belongs to
        first = np.repeat(self.start[pi[near]], counts)
        offset = np.arange(len(pair)) - np.repeat(np.cumsum(counts) - counts, counts)
        t = self.tris[first + offset]
        pts = np.concatenate([t + r0[pair][:, None, :], t + r1[pair][:, None, :]], axis=1)
        d = (r1 - r0)[pair]
        lo, hi = pts.min(axis=1), pts.max(axis=1)
        boxes = shapely.box(lo[:, 0], lo[:, 1], hi[:, 0], hi[:, 1])
        owner = pj[pair]
        for j in np.unique(owner).tolist():
            sel = np.flatnonzero(owner == j)
            h, k = self.trees[j].query(boxes[sel])
            h, k = sel[h], k + self.start[j]
            for c in range(0, len(h), _CHUNK):
                hc, kc = h[c : c + _CHUNK], k[c : c + _CHUNK]
                keep = ~_apart(pts[hc], self.tris[kc], d[hc])
                hc, kc = hc[keep], kc[keep]
                if len(hc):
                    hulls = shapely.convex_hull(shapely.multipoints(pts[hc]))
                    areas = shapely.area(shapely.intersection(hulls, self.shapes[kc]))
                    np.add.at(out, pair[hc], areas)
        return out

    def exact_overlap(self, i: int, j: int, r0: FloatArray, r1: FloatArray) -> float:
        """Area of the region part ``i`` sweeps from ``r0`` to ``r1`` relative to part ``j``,
        intersected with part ``j`` (the union of the hulls, without double counting)."""
        import shapely

        t = self.tris[self.start[i] : self.start[i + 1]]
        pts = np.concatenate([t + r0, t + r1], axis=1)
        swept = shapely.union_all(shapely.convex_hull(shapely.multipoints(pts)))
        return float(shapely.area(shapely.intersection(swept, self.outlines[j])))


# --------------------------------------------------------------------------- spatial kernel

_COPLANAR = 1e-12  # |n1 x n2| of unit normals below which two adjacent hull triangles are one face
_SAME_DIRECTION = 12  # decimals to which unit directions are rounded when duplicates are merged
_AXIS_MIN = 1e-12  # a cross product of unit vectors shorter than this gives no axis
_BUDGET = 1 << 18  # floats per temporary projection array (bounds the memory of one chunk)
_PIECE_PAIRS = 1 << 18  # piece pairs enumerated at once for the box screen

_Hull = tuple[IntArray, FloatArray, FloatArray]


def _hull(points: FloatArray) -> _Hull | None:
    """Extreme points, face normals and edge vectors of the convex hull of ``(m, 3)`` points.

    Returns the indices of the extreme points, the unit outward normals of the hull's triangles
    and the vectors of its edges; triangles of one planar face are merged (the diagonals between
    them are not edges). ``None`` when the points span no volume (fewer than 4, or all in one
    plane: the piece has no interior).
    """
    from scipy.spatial import ConvexHull, QhullError

    if len(points) < 4:
        return None
    try:
        hull = ConvexHull(points)
    except QhullError:
        return None
    if not hull.volume > 0.0:  # pragma: no cover - qhull raises on flat input first
        return None
    normal = hull.equations[:, :3]
    tri = hull.simplices
    # the k-th neighbour of a triangle is across the edge opposite its k-th vertex
    t = np.repeat(np.arange(len(tri)), 3)
    k = np.tile(np.arange(3), len(tri))
    other = hull.neighbors[t, k]
    crease = (np.linalg.norm(np.cross(normal[t], normal[other]), axis=1) > _COPLANAR) | (
        np.sum(normal[t] * normal[other], axis=1) < 0.0
    )
    sel = (t < other) & crease
    edge = points[tri[t[sel], (k[sel] + 2) % 3]] - points[tri[t[sel], (k[sel] + 1) % 3]]
    return hull.vertices.astype(np.intp), normal, edge


def _scatter(
    rows: FloatArray, owner: IntArray, n: int, fill: FloatArray | None = None
) -> tuple[FloatArray, IntArray]:
    """Rows grouped by ``owner`` (ascending) into ``(n, W, 3)``, padded with ``fill[i]`` or 0."""
    count = np.bincount(owner, minlength=n).astype(np.intp)
    width = max(int(count.max(initial=0)), 1)
    out = np.zeros((n, width, 3)) if fill is None else np.repeat(fill[:, None, :], width, axis=1)
    rank = np.arange(len(owner)) - (np.cumsum(count) - count)[owner]
    out[owner, rank] = rows
    return out, count


def _stack(rows: Sequence[FloatArray]) -> FloatArray:
    """``(m_i, 3)`` arrays one below the other, ``(sum m_i, 3)``."""
    return np.concatenate([np.zeros((0, 3)), *rows]).reshape(-1, 3)


def _directions(v: FloatArray, owner: IntArray, n: int) -> tuple[FloatArray, IntArray]:
    """Unit rows of ``v``, one per direction up to sign and owner, as ``(n, W, 3)`` + counts.

    ``owner`` must be ascending. Zero rows are dropped; directions that agree to
    ``_SAME_DIRECTION`` decimals are one (keeping a near-duplicate only adds an axis).
    """
    norm = np.linalg.norm(v, axis=1)
    keep = norm > 0
    v, owner = v[keep] / norm[keep, None], owner[keep]
    big = np.argmax(np.abs(v), axis=1)
    v = v * np.sign(v[np.arange(len(v)), big])[:, None]
    key = np.column_stack([owner, np.round(v, _SAME_DIRECTION)])
    _, first = np.unique(key, axis=0, return_index=True)  # sorted by owner, then direction
    return _scatter(v[first], owner[first], n)


def _cross(p: FloatArray, q: FloatArray) -> FloatArray:
    """Cross products of every row of ``p`` ``(H, P, 3)`` with every row of ``q`` ``(H, Q, 3)``,
    as axes in columns: ``(H, 3, P * Q)``."""
    h = len(p)
    px, py, pz = (p[:, :, None, k] for k in range(3))
    qx, qy, qz = (q[:, None, :, k] for k in range(3))
    return np.stack(
        [(py * qz - pz * qy).reshape(h, -1), (pz * qx - px * qz).reshape(h, -1),
         (px * qy - py * qx).reshape(h, -1)],
        axis=1,
    )  # fmt: skip


def _unit_axes(v: FloatArray) -> tuple[FloatArray, NDArray[np.bool_]]:
    """Candidate axes ``(H, 3, N)`` (in columns) normalised, and which of them are axes at all.

    Every candidate is a unit vector or a cross product of two unit vectors (zero columns are
    padding or parallel pairs; they give no axis).
    """
    n2 = v[:, 0] ** 2 + v[:, 1] ** 2 + v[:, 2] ** 2
    valid = n2 > _AXIS_MIN**2
    return v / np.sqrt(np.where(valid, n2, 1.0))[:, None, :], valid


def _overlaps(
    va: FloatArray,
    vb: FloatArray,
    r0: FloatArray,
    r1: FloatArray,
    axes: FloatArray,
    valid: NDArray[np.bool_],
) -> FloatArray:
    """Least overlap of the projections of ``hull(va + r0, va + r1)`` and ``vb`` on ``axes``.

    ``va`` ``(H, Va, 3)``, ``vb`` ``(H, Vb, 3)``, ``r0``, ``r1`` ``(H, 3)``, ``axes``
    ``(H, 3, N)`` unit vectors in columns of which ``valid`` ``(H, N)`` count; returns ``(H,)``
    (``inf`` without a valid axis). The swept hull's projection on ``u`` is the piece's,
    widened by the two offsets' projections, so the ``2 Va`` swept points are never built.
    """
    pa = np.matmul(va, axes)  # (H, Va, N)
    pb = np.matmul(vb, axes)
    s0 = np.matmul(r0[:, None, :], axes)[:, 0]  # (H, N)
    s1 = np.matmul(r1[:, None, :], axes)[:, 0]
    top = pa.max(axis=1) + np.maximum(s0, s1)
    bottom = pa.min(axis=1) + np.minimum(s0, s1)
    over = np.minimum(top - pb.min(axis=1), pb.max(axis=1) - bottom)
    return np.where(valid, over, np.inf).min(axis=1, initial=np.inf)


def _sat_depths(
    va: FloatArray,
    na: FloatArray,
    ea: FloatArray,
    vb: FloatArray,
    nb: FloatArray,
    eb: FloatArray,
    r0: FloatArray,
    r1: FloatArray,
    tol: float,
) -> FloatArray:
    """Separating-axis test of ``H`` swept pieces against ``H`` pieces, ``(H,)`` depths.

    Piece ``a`` (vertices ``va`` ``(H, Va, 3)``, unit face normals ``na`` ``(H, Fa, 3)``, unit
    edge directions ``ea`` ``(H, Ea, 3)``; zero rows are padding) moves from ``r0`` to ``r1``
    (``(H, 3)``); ``b`` likewise stands still. The swept hull ``S = hull(a + r0, a + r1)`` is
    the Minkowski sum of ``a`` and the segment ``[r0, r1]``: its faces are normal to the faces
    of ``a`` or to ``d x e`` (``d = r1 - r0``, ``e`` an edge of ``a``), its edges are those of
    ``a`` and ``d``. So the axes ``na``, ``nb``, ``d x ea``, ``ea x eb`` and ``d x eb`` contain
    every facet normal of ``S - b``: the least overlap over them is the exact penetration depth
    when positive, and non-positive exactly when the interiors are disjoint. The face normals
    are tried first; only pairs they leave overlapping by more than ``tol`` get the edge-edge
    axes (their result is then exact; the others' is an upper bound, already ``<= tol``).
    """
    d = r1 - r0
    dn = np.linalg.norm(d, axis=1)
    du = (d / np.where(dn > 0, dn, 1.0)[:, None])[:, None, :]  # zero when standing still
    faces = np.concatenate([np.swapaxes(na, 1, 2), np.swapaxes(nb, 1, 2), _cross(du, ea)], 2)
    axes, valid = _unit_axes(faces)
    depth = _overlaps(va, vb, r0, r1, axes, valid)
    m = np.flatnonzero(depth > tol)
    if len(m):
        edges = np.concatenate([_cross(ea[m], eb[m]), _cross(du[m], eb[m])], axis=2)
        axes, valid = _unit_axes(edges)
        depth[m] = np.minimum(depth[m], _overlaps(va[m], vb[m], r0[m], r1[m], axes, valid))
    return depth


def swept_depth(a: Any, b: Any, r0: Any, r1: Any) -> float:
    """Penetration depth of a convex piece swept along a segment into another convex piece.

    The region ``a`` sweeps while translated from ``r0`` to ``r1`` is ``hull(a + r0, a + r1)``;
    its penetration depth into ``b`` is the least distance either must be translated so that
    their interiors are disjoint. Decided LP-free by the separating-axis test the verifier
    uses (face normals of both bodies and cross products of their edge directions).

    Parameters
    ----------
    a, b : array_like of shape (m, 3)
        Vertices of two convex pieces (each the convex hull of its points; interior points are
        allowed). Both must span a volume.
    r0, r1 : array_like of shape (3,)
        Offsets of ``a`` at both ends of its straight-line motion (``b`` stays put).

    Returns
    -------
    float
        The penetration depth when positive; ``<= 0`` when the interiors are disjoint (touching
        and sliding contact give 0; a negative value ``-g`` means a gap of at least ``g`` along
        one of the candidate axes).

    Raises
    ------
    ValueError
        When a piece is not an ``(m, 3)`` array of finite numbers spanning a volume, or an
        offset is not three finite numbers.

    Examples
    --------
    >>> import numpy as np
    >>> cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
    >>> swept_depth(cube, cube + [1, 0, 0], [0, 0, 0], [0, 0, 5])  # sliding along a face
    0.0
    >>> swept_depth(cube, cube + [1, 0, 0], [0, 0, 0], [0.5, 0, 0])  # pushed half-way in
    0.5
    >>> swept_depth(cube, cube + [3, 0, 0], [0, 0, 0], [0, 0, 0])  # standing 2 apart
    -2.0
    >>> swept_depth(cube[:4], cube, [0, 0, 0], [0, 0, 0])
    Traceback (most recent call last):
    ...
    ValueError: piece a spans no volume
    """
    pts, hulls = [], []
    for what, v in (("a", a), ("b", b)):
        p = np.asarray(v, dtype=np.float64)
        if p.ndim != 2 or p.shape[1] != 3 or not np.all(np.isfinite(p)):
            raise ValueError(f"piece {what} must be an (m, 3) array of finite numbers")
        h = _hull(p)
        if h is None:
            raise ValueError(f"piece {what} spans no volume")
        pts.append(p)
        hulls.append(h)
    offsets = [np.asarray(r, dtype=np.float64) for r in (r0, r1)]
    if any(r.shape != (3,) or not np.all(np.isfinite(r)) for r in offsets):
        raise ValueError("r0 and r1 must be vectors of three finite numbers")
    one = np.array([0], dtype=np.intp)
    depth = _Pieces.build(pts, hulls).depths(
        one, one + 1, offsets[0][None], offsets[1][None], -math.inf
    )
    return float(depth[0])


@dataclass(frozen=True, eq=False)
class _Pieces:
    """Convex pieces prepared for the separating-axis test: padded ``(n, W, 3)`` arrays."""

    verts: FloatArray  # (n, V, 3) extreme points, padded by repeating the first
    normals: FloatArray  # (n, F, 3) unit face normals (one per direction), zero-padded
    edges: FloatArray  # (n, E, 3) unit edge directions (one per direction), zero-padded
    nv: IntArray  # (n,) counts before padding
    nf: IntArray
    ne: IntArray
    lo: FloatArray  # (n, 3) bounding box of each piece
    hi: FloatArray

    @staticmethod
    def build(points: Sequence[FloatArray], hulls: Sequence[_Hull]) -> _Pieces:
        """Pieces from their points and :func:`_hull` results (one per piece)."""
        n = len(hulls)
        verts = [pts[h[0]] for pts, h in zip(points, hulls, strict=True)]
        first = np.array([v[0] for v in verts]).reshape(n, 3)
        ids = np.arange(n, dtype=np.intp)
        vpad, nv = _scatter(_stack(verts), np.repeat(ids, [len(v) for v in verts]), n, first)
        normals, nf = _directions(
            _stack([h[1] for h in hulls]), np.repeat(ids, [len(h[1]) for h in hulls]), n
        )
        edges, ne = _directions(
            _stack([h[2] for h in hulls]), np.repeat(ids, [len(h[2]) for h in hulls]), n
        )
        lo = np.array([v.min(axis=0) for v in verts]).reshape(n, 3)
        hi = np.array([v.max(axis=0) for v in verts]).reshape(n, 3)
        return _Pieces(vpad, normals, edges, nv, nf, ne, lo, hi)

    def depths(
        self, a: IntArray, b: IntArray, r0: FloatArray, r1: FloatArray, tol: float
    ) -> FloatArray:
        """``(H,)`` penetration depths of pieces ``a`` swept from ``r0`` to ``r1`` (``(H, 3)``)
        into pieces ``b`` (exact when above ``tol``, otherwise at most ``tol``).

        Pairs are sorted by size and screened in chunks padded to the largest piece of each
        chunk, so one big piece does not inflate the arrays of all the small ones.
        """
        out = np.empty(len(a))
        cost = (self.nv[a] + self.nv[b]) * (
            self.nf[a] + self.nf[b] + self.ne[a] * (self.ne[b] + 1) + self.ne[b]
        )
        order = np.argsort(cost, kind="stable")
        cost = np.maximum(cost[order], 1)
        i = 0
        while i < len(order):
            j = min(len(order), i + max(1, _BUDGET // int(cost[i])))
            while j - i > 1 and (j - i) * int(cost[j - 1]) > _BUDGET:
                j = i + max(1, _BUDGET // int(cost[j - 1]))
            c = order[i:j]
            ac, bc = a[c], b[c]
            va = self.verts[ac, : int(self.nv[ac].max())]
            vb = self.verts[bc, : int(self.nv[bc].max())]
            na = self.normals[ac, : int(self.nf[ac].max())]
            nb = self.normals[bc, : int(self.nf[bc].max())]
            ea = self.edges[ac, : int(self.ne[ac].max())]
            eb = self.edges[bc, : int(self.ne[bc].max())]
            out[c] = _sat_depths(va, na, ea, vb, nb, eb, r0[c], r1[c], tol)
            i = j
        return out


@dataclass(frozen=True, eq=False)
class _Solids:
    """Convex pieces of all 3D parts in their input placement, with each part's box."""

    pieces: _Pieces
    start: IntArray  # (k + 1,) pieces of part p are start[p]:start[p + 1]
    lo: FloatArray  # (k, 3) bounding box of each part
    hi: FloatArray

    @staticmethod
    def build(parts: Sequence[Part]) -> tuple[_Solids, list[str]]:
        """The pieces of ``parts`` (flat ones dropped), and what is wrong with the input."""
        problems: list[str] = []
        points: list[FloatArray] = []
        hulls: list[_Hull] = []
        counts = []
        cache: dict[tuple[int, bytes], _Hull | None] = {}  # translates of a piece share a hull
        for part in parts:
            before, faults = len(hulls), len(problems)
            for k, piece in enumerate(part.pieces):
                where = f"part {part.name}, piece {k}"
                try:
                    pts = np.asarray(piece, dtype=np.float64)
                except (TypeError, ValueError):
                    problems.append(f"{where}: is not an array of numbers")
                    continue
                if pts.ndim != 2 or pts.shape[1] != 3:
                    problems.append(f"{where}: has shape {pts.shape}, expected (m, 3)")
                elif not np.all(np.isfinite(pts)):
                    problems.append(f"{where}: has a NaN or infinite vertex")
                elif len(pts) >= 4:  # fewer points span no volume
                    key = (len(pts), (pts - pts[0]).tobytes())
                    if key not in cache:
                        cache[key] = _hull(pts)
                    h = cache[key]
                    if h is not None:  # a flat piece has no interior: nothing can enter it
                        points.append(pts)
                        hulls.append(h)
            counts.append(len(hulls) - before)
            if counts[-1] == 0 and len(problems) == faults:
                problems.append(
                    f"part {part.name} has no solid piece (a convex piece spanning a volume) "
                    f"to verify against"
                )
        pieces = _Pieces.build(points, hulls)
        start = np.concatenate([[0], np.cumsum(counts)]).astype(np.intp)
        lo, hi = np.zeros((len(parts), 3)), np.zeros((len(parts), 3))
        for p in range(len(parts)):  # a part without pieces is reported; its box is unused
            if start[p + 1] > start[p]:
                lo[p] = pieces.lo[start[p] : start[p + 1]].min(axis=0)
                hi[p] = pieces.hi[start[p] : start[p + 1]].max(axis=0)
        return _Solids(pieces, start, lo, hi), problems

    def penetration(
        self, pi: IntArray, pj: IntArray, r0: FloatArray, r1: FloatArray, tol: float
    ) -> FloatArray:
        """Deepest penetration of each pair when part ``pi[p]`` moves from ``r0[p]`` to ``r1[p]``
        relative to part ``pj[p]`` (``(P,)`` parts, ``(P, 3)`` relative offsets): the maximum
        over pieces ``s`` of ``pi[p]`` and ``u`` of ``pj[p]`` of the depth of
        ``hull(s + r0, s + r1)`` in ``u``. Exact when above ``tol``; ``-inf`` for a pair whose
        boxes (swept, shrunk by ``tol``) do not meet: on a box axis the overlap is at most the
        boxes' overlap, so such pairs cannot penetrate by more than ``tol``."""
        out = np.full(len(pi), -np.inf)
        if len(pi) == 0:
            return out
        rlo, rhi = np.minimum(r0, r1), np.maximum(r0, r1)
        near = np.flatnonzero(
            np.all(self.lo[pi] + rlo < self.hi[pj] - tol, axis=1)
            & np.all(self.hi[pi] + rhi > self.lo[pj] + tol, axis=1)
        )
        if len(near) == 0:
            return out
        ci = self.start[pi[near] + 1] - self.start[pi[near]]
        sizes = ci * (self.start[pj[near] + 1] - self.start[pj[near]])
        ends = np.cumsum(sizes)
        lo = 0
        while lo < len(near):  # blocks of pairs with at most about _PIECE_PAIRS piece pairs
            hi = max(
                lo + 1, int(np.searchsorted(ends, ends[lo] - sizes[lo] + _PIECE_PAIRS, "right"))
            )
            self._block(near[lo:hi], pi, pj, r0, r1, rlo, rhi, tol, out)
            lo = hi
        return out

    def _block(
        self,
        near: IntArray,
        pi: IntArray,
        pj: IntArray,
        r0: FloatArray,
        r1: FloatArray,
        rlo: FloatArray,
        rhi: FloatArray,
        tol: float,
        out: FloatArray,
    ) -> None:
        """:meth:`penetration` for the pairs ``near`` (whose part boxes meet), into ``out``."""
        first_i, first_j = self.start[pi[near]], self.start[pj[near]]
        ci = self.start[pi[near] + 1] - first_i
        cj = self.start[pj[near] + 1] - first_j
        sizes = ci * cj  # every piece of one part against every piece of the other
        pair = np.repeat(near, sizes)
        offset = np.arange(int(sizes.sum())) - np.repeat(np.cumsum(sizes) - sizes, sizes)
        cjr = np.repeat(cj, sizes)
        a = np.repeat(first_i, sizes) + offset // cjr
        b = np.repeat(first_j, sizes) + offset % cjr
        keep = np.flatnonzero(
            np.all(self.pieces.lo[a] + rlo[pair] < self.pieces.hi[b] - tol, axis=1)
            & np.all(self.pieces.hi[a] + rhi[pair] > self.pieces.lo[b] + tol, axis=1)
        )
        if len(keep):
            a, b, pair = a[keep], b[keep], pair[keep]
            d = self.pieces.depths(a, b, r0[pair], r1[pair], tol)
            np.maximum.at(out, pair, d)


@dataclass
class _Run:
    """State of one verification: geometry, thresholds and what was found so far."""

    assembly: Assembly
    geo: _Geometry | _Solids
    stuck: set[frozenset[str]]
    area_tol: float
    depth_tol: float
    match_tol: float
    failures: list[str] = field(default_factory=list)
    steps: int = 0
    clear: list[tuple[tuple[str, ...], float]] = field(default_factory=list)


def _label(parts: Sequence[str]) -> str:
    return "node (" + ", ".join(parts) + ")"


def _fmt(x: float) -> str:
    return f"{x:.6g}"


def _vector(v: Any, dim: int) -> FloatArray | str:
    """``v`` as a finite ``(dim,)`` float array, or the reason it is not one."""
    try:
        a = np.asarray(v, dtype=np.float64)
    except (TypeError, ValueError):
        return "is not a vector of numbers"
    if a.shape != (dim,):
        return f"has shape {a.shape}, expected a vector of {dim} numbers"
    if not np.all(np.isfinite(a)):
        return "has a NaN or infinite coordinate"
    return a


def _offsets(run: _Run, w: Any, parts: Sequence[str], what: str) -> FloatArray | None:
    """A waypoint or escape as a ``(k, D)`` array (rows in ``parts`` order), or None on failure."""
    if not isinstance(w, Mapping):
        run.failures.append(f"{what} is not a mapping from part names to vectors")
        return None
    missing = [p for p in parts if p not in w]
    if missing:
        run.failures.append(f"{what} has no vector for {', '.join(missing)}")
        return None
    rows = []
    ok = True
    for p in parts:
        v = _vector(w[p], run.assembly.dimension)
        if isinstance(v, str):
            run.failures.append(f"{what}: the vector of {p} {v}")
            ok = False
        else:
            rows.append(v)
    return np.array(rows).reshape(len(parts), run.assembly.dimension) if ok else None


def _parse(
    run: _Run, node: Any, parent: Sequence[str] | None
) -> tuple[tuple[str, ...], FloatArray, FloatArray | None] | None:
    """Structural checks of one node: parts, waypoints, escape. None when they fail."""
    where = "root" if parent is None else "child"
    parts_raw = getattr(node, "parts", None)
    if not isinstance(parts_raw, Sequence) or isinstance(parts_raw, str):
        run.failures.append(f"{where} node: parts is not a sequence of part names")
        return None
    parts = tuple(parts_raw)
    if not all(isinstance(p, str) for p in parts):
        run.failures.append(f"{where} node {parts!r}: part names must be strings")
        return None
    name = _label(parts)
    before = len(run.failures)
    if not parts:
        run.failures.append(f"{where} node: takes apart no parts")
    known = set(run.assembly.names)
    unknown = [p for p in parts if p not in known]
    if unknown:
        run.failures.append(f"{name}: unknown parts {', '.join(unknown)}")
    dup = sorted({p for p in parts if parts.count(p) > 1})
    if dup:
        run.failures.append(f"{name}: parts listed twice: {', '.join(dup)}")
    if parent is None:
        missing = [p for p in run.assembly.names if p not in parts]
        if missing:
            run.failures.append(f"{name}: the root must take apart every part; missing {missing}")
    else:
        outside = [p for p in parts if p not in parent]
        if outside:
            run.failures.append(
                f"{name}: parts {', '.join(outside)} are not parts of its parent {_label(parent)}"
            )
    if len(run.failures) > before:
        return None
    path = getattr(node, "path", None)
    if not isinstance(path, Sequence) or isinstance(path, str) or len(path) == 0:
        run.failures.append(f"{name}: the path must be a non-empty sequence of waypoints")
        return None
    waypoints = [_offsets(run, w, parts, f"{name}, waypoint {s}") for s, w in enumerate(path)]
    escape_raw = getattr(node, "escape", None)
    escape = None if escape_raw is None else _offsets(run, escape_raw, parts, f"{name}, escape")
    if len(run.failures) > before:
        return None
    path_arr = np.array(waypoints).reshape(len(path), len(parts), run.assembly.dimension)
    return parts, path_arr, escape


def _sweep(
    run: _Run,
    name: str,
    step: str,
    idx: IntArray,
    parts: Sequence[str],
    a: IntArray,
    b: IntArray,
    p0: FloatArray,
    p1: FloatArray,
) -> None:
    """Check the straight-line motion from positions ``p0`` to ``p1`` for node pairs ``(a, b)``."""
    run.steps += 1
    if len(a) == 0:
        return
    r0 = p0[a] - p0[b]
    r1 = p1[a] - p1[b]
    if isinstance(run.geo, _Solids):
        depth = run.geo.penetration(idx[a], idx[b], r0, r1, run.depth_tol)
        for p in np.flatnonzero(depth > run.depth_tol).tolist():
            run.failures.append(
                f"{name}, {step}: {parts[int(a[p])]} and {parts[int(b[p])]} penetrate by depth "
                f"{_fmt(float(depth[p]))}"
            )
        return
    sums = run.geo.swept_overlap(idx[a], idx[b], r0, r1)
    for p in np.flatnonzero(sums > run.area_tol).tolist():
        # the sum over triangle pairs may count an overlap twice: measure the union once
        area = run.geo.exact_overlap(int(idx[a[p]]), int(idx[b[p]]), r0[p], r1[p])
        if area > run.area_tol:
            run.failures.append(
                f"{name}, {step}: {parts[int(a[p])]} and {parts[int(b[p])]} overlap by area "
                f"{_fmt(area)}"
            )


def _mismatch(x: FloatArray, y: FloatArray, tol: float) -> bool:
    return bool(np.max(np.abs(x - y)) > tol)


def _node(
    run: _Run, node: Any, parent: Sequence[str] | None, start: FloatArray | None
) -> float | None:
    """Verify one node and, recursively, its children; return its clear time (None: none).

    ``parent`` is the parent's parts (None at the root); ``start`` the parent's last waypoint
    for this node's parts, in this node's order.
    """
    parsed = _parse(run, node, parent)
    if parsed is None:
        return None
    parts, path, escape = parsed
    name = _label(parts)
    idx = np.array([run.assembly.index(p) for p in parts], dtype=np.intp)
    k = len(parts)

    if parent is None:
        drift = path[0] - path[0][:1]
        if _mismatch(drift, np.zeros_like(drift), run.match_tol):
            run.failures.append(
                f"{name}, waypoint 0: the root must start in the input placement (every part "
                f"at one common offset); got "
                + ", ".join(f"{p} {path[0][i].tolist()}" for i, p in enumerate(parts))
            )
    elif start is not None:
        bad = [i for i in range(k) if _mismatch(path[0][i], start[i], run.match_tol)]
        if bad:
            run.failures.append(
                f"{name}, waypoint 0: does not start where its parent ended: "
                + ", ".join(
                    f"{parts[i]} at {path[0][i].tolist()} instead of {start[i].tolist()}"
                    for i in bad
                )
            )

    a, b = (x.astype(np.intp) for x in np.triu_indices(k, 1))
    if len(path) == 1:
        _sweep(run, name, "waypoint 0", idx, parts, a, b, path[0], path[0])
    for s in range(1, len(path)):
        _sweep(run, name, f"step {s - 1}->{s}", idx, parts, a, b, path[s - 1], path[s])

    children = tuple(getattr(node, "children", ()) or ())
    if escape is None:
        if frozenset(parts) not in run.stuck:
            run.failures.append(f"{name}: has no escape and is not listed in plan.stuck")
        if children:
            run.failures.append(f"{name}: has children but no escape to form groups")
        return None

    keys: dict[tuple[float, ...], int] = {}
    group = [keys.setdefault(tuple(escape[i].tolist()), len(keys)) for i in range(k)]
    members: dict[int, list[str]] = {}
    for i, g in enumerate(group):
        members.setdefault(g, []).append(parts[i])
    last = path[-1]
    if len(members) == 1 and k > 1:
        run.failures.append(f"{name}, escape: every part has the same velocity; nothing separates")
    T = 0.0
    if len(members) > 1:
        T, never = clear_time(run.geo.lo[idx] + last, run.geo.hi[idx] + last, escape, group)
        if never is not None:
            run.failures.append(
                f"{name}, escape: groups ({', '.join(members[never[0]])}) and "
                f"({', '.join(members[never[1]])}) never get clear of each other"
            )
        else:
            apart = np.array([group[i] != group[j] for i, j in zip(a, b, strict=True)], bool)
            step = f"escape (t <= {_fmt(T)})"
            _sweep(run, name, step, idx, parts, a[apart], b[apart], last, last + T * escape)
    run.clear.append((parts, T))

    big = {frozenset(m): m for m in members.values() if len(m) > 1}
    pos = {p: i for i, p in enumerate(parts)}
    covered: set[frozenset[str]] = set()
    for child in children:
        cparts = getattr(child, "parts", None)
        names = (
            [str(p) for p in cparts]
            if isinstance(cparts, Sequence) and not isinstance(cparts, str)
            else []
        )
        cset = frozenset(names)
        if cset in big:
            if cset in covered:
                run.failures.append(
                    f"{name}: two children take apart the group ({', '.join(big[cset])})"
                )
            covered.add(cset)
        elif names and all(p in pos for p in names):
            groups = "; ".join(", ".join(m) for m in big.values()) or "none"
            run.failures.append(
                f"{name}: child {_label(names)} is not one of its groups of more than one "
                f"part ({groups})"
            )
        # a child naming parts outside this node is reported by _parse; it has no start here
        inside = bool(names) and all(p in pos for p in names)
        cstart = np.array([last[pos[p]] for p in names]) if inside else None
        _node(run, child, parts, cstart)
    for cset, m in big.items():
        kept = any(cset <= frozenset(g) for g in run.assembly.groups)  # may stay together
        if cset not in covered and cset not in run.stuck and not kept:
            run.failures.append(
                f"{name}: group ({', '.join(m)}) has no child and is not listed in plan.stuck"
            )
    return T


def verify(
    assembly: Assembly,
    plan: Plan,
    *,
    area_rtol: float = 1e-9,
    depth_rtol: float = 1e-9,
    match_rtol: float = 1e-12,
) -> VerifyReport:
    """Check a plan against an assembly, independently of the planners (DESIGN.md §6).

    Parameters
    ----------
    assembly : Assembly
        A planar (2D) or spatial (3D) assembly; other dimensions, and parts whose dimension
        is not the assembly's, are reported as failures.
    plan : Plan
        The plan; its ``tree`` is checked node by node (see the module docstring).
    area_rtol : float
        2D: largest overlap area accepted for a pair of parts in one straight-line motion, as a
        fraction of ``assembly.scale**2``. Touching and sliding contact have zero area.
    depth_rtol : float
        3D: largest penetration depth accepted for a pair of convex pieces in one straight-line
        motion, as a fraction of ``assembly.scale``. Touching and sliding contact have depth 0;
        the projections the depth is computed from are exact up to rounding (about ``1e-16``
        times the coordinates), so ``1e-9`` accepts contact in an assembly placed up to about
        ``1e6`` times its size away from the origin, and rejects any penetration of more than a
        billionth of the assembly's size.
    match_rtol : float
        Largest coordinate difference, as a fraction of ``assembly.scale``, between a child's
        first waypoint and its parent's last one (and between the root's first offsets, which
        must be one common offset: the input placement).

    Returns
    -------
    VerifyReport
        ``ok`` with no failures, or every fault found. A plan with verdict ``"interlocked"`` or
        ``"unknown"`` and no tree is trivially ok.

    Examples
    --------
    Two unit squares side by side; ``A`` stays, ``B`` leaves to the right (fine) or to the left
    (through ``A``):

    >>> from assemblyplan.problem import make_assembly, planar_part
    >>> from assemblyplan.plan import Plan, PlanNode
    >>> asm = make_assembly("two", 2, [planar_part("A", [[0, 0], [1, 0], [1, 1], [0, 1]]),
    ...                                planar_part("B", [[1, 0], [2, 0], [2, 1], [1, 1]])])
    >>> start = ({"A": (0.0, 0.0), "B": (0.0, 0.0)},)
    >>> right = verify(asm, Plan("disassemblable",
    ...                          PlanNode(("A", "B"), start, {"A": (0, 0), "B": (1, 0)})))
    >>> right.ok, right.failures, right.clear_time
    (True, (), 0.0)
    >>> left = verify(asm, Plan("disassemblable",
    ...                         PlanNode(("A", "B"), start, {"A": (0, 0), "B": (-1, 0)})))
    >>> left.ok
    False
    >>> print(left.failures[0])
    node (A, B), escape (t <= 2): A and B overlap by area 1
    >>> verify(asm, Plan("interlocked", None)).ok
    True

    The same in space, with unit cubes:

    >>> import numpy as np
    >>> from assemblyplan.problem import Part
    >>> cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
    >>> cubes = make_assembly("cubes", 3, [Part("A", 3, (cube,)),
    ...                                    Part("B", 3, (cube + [1, 0, 0],))])
    >>> start = ({"A": (0, 0, 0), "B": (0, 0, 0)},)
    >>> verify(cubes, Plan("disassemblable",
    ...                    PlanNode(("A", "B"), start, {"A": (0, 0, 0), "B": (1, 0, 0)}))).ok
    True
    >>> print(verify(cubes, Plan("disassemblable",
    ...              PlanNode(("A", "B"), start, {"A": (0, 0, 0), "B": (-1, 0, 0)}))).failures[0])
    node (A, B), escape (t <= 2): A and B penetrate by depth 1
    """
    if plan.tree is None:
        if plan.verdict == "disassemblable":
            return VerifyReport(False, ("the verdict is disassemblable but the plan has no tree",))
        return VerifyReport(True, ())
    dim = assembly.dimension
    if dim not in (2, 3):
        return VerifyReport(
            False, (f"cannot verify a {dim}D assembly: only 2D and 3D plans can be verified",)
        )
    mixed = [p for p in assembly.parts if p.dimension != dim]
    if mixed:
        return VerifyReport(
            False, tuple(f"part {p.name} is {p.dimension}D in a {dim}D assembly" for p in mixed)
        )
    problems: list[str] = []
    geo: _Geometry | _Solids
    if dim == 2:
        geo = _Geometry.build(assembly.parts)
        problems = [
            f"part {p.name} has no planar outline to verify against"
            for p in assembly.parts
            if not p.polygons
        ]
    else:
        geo, problems = _Solids.build(assembly.parts)
    scale = 1.0 if problems else assembly.scale  # bad pieces: nothing is swept, no scale needed
    run = _Run(
        assembly=assembly,
        geo=geo,
        stuck=set(),
        area_tol=area_rtol * scale**2,
        depth_tol=depth_rtol * scale,
        match_tol=match_rtol * scale,
    )
    run.failures.extend(problems)
    outline_missing = bool(run.failures)
    for entry in plan.stuck:
        names = tuple(entry) if isinstance(entry, Sequence) and not isinstance(entry, str) else ()
        unknown = [n for n in names if n not in set(assembly.names)]
        if not names or unknown:
            run.failures.append(f"plan.stuck entry {entry!r} names unknown parts {unknown}")
        run.stuck.add(frozenset(names))
    root_escape = getattr(plan.tree, "escape", None)
    if plan.verdict == "disassemblable" and root_escape is None:
        run.failures.append("the verdict is disassemblable but the root has no escape")
    if plan.verdict == "interlocked" and root_escape is not None:
        run.failures.append("the verdict is interlocked but the root has an escape")
    clear = None
    if not outline_missing:
        clear = _node(run, plan.tree, None, None)
    return VerifyReport(
        ok=not run.failures,
        failures=tuple(run.failures),
        steps_checked=run.steps,
        clear_time=0.0 if clear is None else clear,
        clear_times=tuple(run.clear),
    )
