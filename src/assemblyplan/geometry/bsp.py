"""Convex pieces of a closed mesh by a binary space partition along its face planes.

An auto-partition (Paterson and Yao, "Efficient binary space partitions for hidden-surface
removal and solid modeling", 1990; Thibault and Naylor, "Set operations on polyhedra using
binary space partitioning trees", 1987; :func:`bsp_pieces`): every splitting plane is the plane
of faces of the mesh. Coplanar faces form one plane (unit normals and offsets that agree within
the tolerance, in either orientation, in chains: :mod:`~assemblyplan.geometry.coplanar`).

Starting from the convex hull of the mesh (the faces on its boundary are done with), a convex
cell carries the fragments of the faces that cross its interior and is split by the plane of one
of them, chosen among the few with the largest fragment area in the cell as the one that cuts
the fewest other fragments; fragments in the splitting plane lie on the boundary of both halves
and are dropped, the others are clipped. A cell is kept as its facet polygons (a boundary
representation). A split sorts the cell's polygons, facets and fragments, by the signed distances
of their corners; a polygon on one side goes to that half whole, and only those the plane cuts
are clipped, all in one vectorised Sutherland-Hodgman pass
(:mod:`~assemblyplan.geometry.convex_polygons`); the new facet is the section of the cell, the
clipped edges' crossings and the corners in the plane in angular order. A crossing is computed
from its edge's end on the negative side, so the two facets that share an edge get the same
point, and no half-space intersection is solved. A solid leaf's volume comes from its facets
(the divergence theorem).

A cell without fragments is not crossed by the surface, so it is inside or outside as a whole.
Which one is its winding number (:func:`~assemblyplan.geometry.winding.winding_numbers`; Jacobson,
Kavan and Sorkine-Hornung, "Robust inside-outside segmentation using generalized winding
numbers", 2013), found along the tree (:mod:`~assemblyplan.geometry.bsp_tree`): a half that
became such a leaf touches the fragments in its splitting plane, and across a point ``y`` of the
largest one the winding number jumps by the signed count of the faces there that cover ``y``,
so each leaf's winding number is its neighbour's plus a whole number, and few are computed
directly (one per group of linked leaves, and every leaf whose ``y`` lies within the tolerance
of an edge of those faces or of a plane on the way to its neighbour). Every leaf must
have winding number 0 or 1, and the solid leaves' volumes must add up to the mesh's (up to the
slivers dropped); else every leaf's winding number is computed directly.

Last, neighbouring pieces that share a whole facet and whose union is convex (hull volume equal
to the sum) are merged. A regular ``k``-sided tube (a prism with a prismatic hole) gives ``k``
pieces.

Tolerances: points within ``tol.length`` times the size of the mesh (the diagonal of its bounding
box) of a plane lie on it; faces whose unit normals and relative offsets agree within
``2 tol.length`` are coplanar; cells thinner than the tolerance are dropped, and so are slivers
(between nearly coplanar faces, as float32 coordinates give) that
:func:`~assemblyplan.geometry.polytope.make_polytope` would refuse as a convex piece. The work is
bounded by ``max_pieces`` and an optional :class:`~assemblyplan.budget.Budget`, checked at every
cell.

Limits: the partition is not optimal (the minimum is NP-hard; Chazelle 1984 shows that some
polyhedra need quadratically many pieces). A split costs a fixed amount plus time in proportion
to the polygons of the cell split (a few passes over their corners), so a shape whose every split
peels one piece off one large cell (a tube: each plane of its hole cuts off one wedge, and the
rest keeps every other wall) costs that cell's size times the pieces, a small term that grows
with the square of the tube's sides: a 1250-sided tube (10,000 triangles) takes under a second,
a 2500-sided one two to three. Qhull's hull of the mesh also grows faster than linearly when many
of its points lie on one facet (the tube's caps).

Examples
--------
>>> import numpy as np
>>> from assemblyplan.geometry.bsp import bsp_pieces
>>> ring = [[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]]  # an L, extruded one high
>>> V = [[x, y, z] for z in (0, 1) for x, y in ring]
>>> caps = [[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 5]]
>>> F = [f[::-1] for f in caps] + [[a + 6, b + 6, c + 6] for a, b, c in caps]
>>> F += [[i, (i + 1) % 6, (i + 1) % 6 + 6] for i in range(6)]
>>> F += [[i, (i + 1) % 6 + 6, i + 6] for i in range(6)]
>>> [float(np.prod(np.ptp(p, axis=0))) for p in bsp_pieces(V, F)]
[2.0, 1.0]
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.budget import Budget
from assemblyplan.geometry.bsp_tree import PartitionTree, leaf_windings
from assemblyplan.geometry.convex_polygons import (
    area_vectors,
    clip_polygons,
    corner_counts,
    next_corner,
    pick,
    plane_basis,
    row_cross,
    rows,
    section,
    signed_distances,
    starts,
    subset,
    unique_rows,
)
from assemblyplan.geometry.coplanar import group_planes
from assemblyplan.geometry.mesh_limits import MAX_PIECES, too_many_pieces
from assemblyplan.geometry.winding import clean_mesh, mesh_size, signed_volumes
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["CANDIDATES", "bsp_pieces", "mesh_hull"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
BoolArray = NDArray[np.bool_]

CANDIDATES = 4
"""Planes (those of largest fragment area in a cell) among which a split is chosen."""


def _check(budget: Budget | None) -> None:
    if budget is not None:
        budget.check()


def _read_only(a: FloatArray) -> FloatArray:
    out = np.array(a, dtype=np.float64)
    out.setflags(write=False)
    return out


# ---------------------------------------------------------------------------------------------
# cells and fragments

_Distances = tuple[FloatArray, BoolArray, BoolArray]


@dataclass(frozen=True)
class _Fragments:
    """Convex polygons (pieces of faces) inside a cell, stored end to end."""

    points: FloatArray  # (N, 3)
    start: IntArray  # (f + 1,)
    plane: IntArray  # (f,): plane index
    area: FloatArray  # (f,)
    face: IntArray  # (f,): the face it is a piece of

    def __len__(self) -> int:
        return len(self.plane)

    def distances(self, n: FloatArray, c: float, eps: float) -> _Distances:
        """Signed distances of the points, and per polygon whether it has a corner below
        ``-eps`` and one above ``eps``."""
        d = signed_distances(self.points, n, c)
        return d, corner_counts(d < -eps, self.start) > 0, corner_counts(d > eps, self.start) > 0

    def part(
        self,
        lengths: IntArray,
        whole: BoolArray,
        cut: BoolArray,
        parts: tuple[FloatArray, IntArray],
        eps: float,
    ) -> _Fragments:
        """The fragments ``whole`` and the ``parts`` of the fragments ``cut`` (one each, in
        order); a part is dropped when its area is at most ``eps`` times its extent.
        ``lengths`` are the fragments' numbers of corners."""
        pts, start = subset(self.points, self.start, lengths, whole)
        plane, area, face = self.plane[whole], self.area[whole], self.face[whole]
        if cut.any():
            c_pts, c_start = parts
            heads = c_start[:-1]
            c_area = np.linalg.norm(area_vectors(c_pts, c_start), axis=1) / 2
            extent = np.max(
                np.maximum.reduceat(c_pts, heads, axis=0)
                - np.minimum.reduceat(c_pts, heads, axis=0),
                axis=1,
            )
            keep = c_area > eps * extent
            c_pts, c_start = subset(c_pts, c_start, c_start[1:] - c_start[:-1], keep)
            pts = np.concatenate([pts, c_pts])
            start = np.concatenate([start, start[-1] + c_start[1:]])
            plane = np.concatenate([plane, self.plane[cut][keep]])
            area = np.concatenate([area, c_area[keep]])
            face = np.concatenate([face, self.face[cut][keep]])
        return _Fragments(pts, start, plane, area, face)


@dataclass(frozen=True)
class _Cell:
    """A convex cell: its facet polygons end to end, with outward planes
    ``normals @ x <= offsets``, and the fragments crossing it."""

    points: FloatArray  # (N, 3)
    start: IntArray  # (h + 1,)
    normals: FloatArray  # (h, 3)
    offsets: FloatArray  # (h,)
    fragments: _Fragments

    def vertices(self) -> FloatArray:
        return unique_rows(self.points)


def _face_planes(
    V: FloatArray, F: IntArray, eps: float, tol: Tolerance
) -> tuple[FloatArray, FloatArray, IntArray, FloatArray, FloatArray]:
    """Unit normals and offsets of the planes, a plane index per face (coplanar faces, either
    orientation, share one; -1 for a face whose height is at most ``eps``), the faces' areas and
    their unit normals (0 for those of plane -1)."""
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    cross = np.cross(b - a, c - a)
    norm = np.linalg.norm(cross, axis=1)
    area = norm / 2
    longest = np.max(np.linalg.norm(np.stack([b - a, c - b, a - c], axis=1), axis=2), axis=1)
    idx = np.flatnonzero(norm > 2 * eps * np.maximum(longest, eps))
    n = cross[idx] / norm[idx, None]
    off = np.einsum("ij,ij->i", n, (a[idx] + b[idx] + c[idx]) / 3)
    label, rep = group_planes(n, off, area[idx], max(mesh_size(V), eps), tol=tol)
    plane = np.full(len(F), -1, dtype=np.intp)
    plane[idx] = label
    unit = np.zeros((len(F), 3))
    unit[idx] = n
    return n[rep], off[rep], plane, area, unit


def mesh_hull(vertices: Any, faces: Any) -> Any:
    """The convex hull of the vertices the faces use, about the centre of their bounding box.

    What :func:`bsp_pieces` starts from; a caller that needs the hull too (for its volume)
    computes it once and hands it over.

    Parameters
    ----------
    vertices : (n, 3) float array
    faces : (m, 3) int array

    Returns
    -------
    scipy.spatial.ConvexHull
        Of the points ``vertices[np.unique(faces)] - c``, where ``c`` is the centre of the
        bounding box of all ``vertices``.

    Raises
    ------
    scipy.spatial.QhullError
        The points span no volume.

    Examples
    --------
    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [0.1, 0.1, 0.1]]
    >>> hull = mesh_hull(V, [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    >>> round(hull.volume, 12), sorted(hull.vertices.tolist())
    (0.166666666667, [0, 1, 2, 3])
    """
    from scipy.spatial import ConvexHull

    V, F = clean_mesh(vertices, faces)
    centre = (V.min(axis=0) + V.max(axis=0)) / 2
    return ConvexHull(V[np.unique(F)] - centre)


def _root(
    V: FloatArray,
    F: IntArray,
    hull: Any,
    plane: IntArray,
    area: FloatArray,
    planes: tuple[FloatArray, FloatArray],
    eps: float,
    tol: Tolerance,
) -> _Cell:
    """The convex hull of the mesh (:func:`mesh_hull`, ``V`` about the same centre) as a cell,
    with the faces that cross its interior (those on its boundary do not)."""
    from scipy.spatial import cKDTree

    used = V[np.unique(F)]
    eq_n = hull.equations[:, :3]
    eq_n = eq_n / np.linalg.norm(eq_n, axis=1)[:, None]
    size = max(mesh_size(V), eps)
    label, rep = group_planes(eq_n, -hull.equations[:, 3], np.ones(len(eq_n)), size, tol=tol)
    normals = eq_n[rep]
    # each facet: the corners of its triangles, in angular order
    pairs = np.unique(np.column_stack([np.repeat(label, 3), hull.simplices.ravel()]), axis=0)
    group, corner = pairs[:, 0], used[pairs[:, 1]]
    counts = np.bincount(group, minlength=len(rep))
    heads = np.concatenate([[0], np.cumsum(counts)[:-1]])
    offsets = np.maximum.reduceat(np.einsum("ij,ij->i", corner, normals[group]), heads)
    u, v = plane_basis(normals)
    rel = corner - (np.add.reduceat(corner, heads, axis=0) / counts[:, None])[group]
    angle = np.arctan2(np.einsum("ij,ij->i", rel, v[group]), np.einsum("ij,ij->i", rel, u[group]))
    points = corner[np.lexsort((angle, group))]
    start = np.concatenate([[0], np.cumsum(counts)]).astype(np.intp)
    # the faces in a facet's plane: their plane's nearest facet planes (either orientation)
    face_n, face_c = planes
    hull_key = np.column_stack([normals, offsets / size])
    h = len(normals)
    near = min(2, 2 * h)
    _, cand = cKDTree(np.vstack([hull_key, -hull_key])).query(
        np.column_stack([face_n, face_c / size]), k=near
    )
    cand = np.asarray(cand).reshape(len(face_n), near) % h
    faces = np.flatnonzero(plane >= 0)
    T = V[F[faces]]  # (f, 3, 3)
    on_hull = np.zeros(len(F), dtype=bool)
    for j in range(near):
        g = cand[plane[faces], j]
        dist = np.abs(np.einsum("fkj,fj->fk", T, normals[g]) - offsets[g][:, None])
        on_hull[faces] |= np.all(dist <= eps, axis=1)
    keep = np.flatnonzero((plane >= 0) & ~on_hull)
    frags = _Fragments(
        V[F[keep]].reshape(-1, 3),
        (3 * np.arange(len(keep) + 1)).astype(np.intp),
        plane[keep],
        area[keep],
        keep.astype(np.intp),
    )
    return _Cell(points, start, normals, offsets, frags)


def _choose_plane(
    frags: _Fragments, normals: FloatArray, offsets: FloatArray, eps: float
) -> tuple[int, _Distances]:
    """Among the :data:`CANDIDATES` planes of largest fragment area, the first that cuts the
    fewest other fragments (the first one that cuts none at once), with the fragments'
    distances from it."""
    low, high = int(frags.plane.min()), int(frags.plane.max())
    if high - low < 4 * len(frags):  # plane numbers dense enough to count directly
        present = np.flatnonzero(np.bincount(frags.plane - low))
        planes = present + low
        total = np.bincount(frags.plane - low, weights=frags.area)[present]
    else:
        planes, inverse = np.unique(frags.plane, return_inverse=True)
        total = np.bincount(inverse.ravel(), weights=frags.area)
    best: tuple[int, _Distances] | None = None
    best_cuts = -1
    for i in np.lexsort((planes, -total))[:CANDIDATES]:
        p = int(planes[i])
        dist = frags.distances(normals[p], float(offsets[p]), eps)
        _, neg, pos = dist
        cuts = int(np.sum(neg & pos & (frags.plane != p)))
        if best is None or cuts < best_cuts:
            best, best_cuts = (p, dist), cuts
        if cuts == 0:
            break
    assert best is not None
    return best


def _jump(
    frags: _Fragments,
    at: BoolArray,
    mine: BoolArray,
    n: FloatArray,
    face_normals: FloatArray,
    eps: float,
) -> tuple[FloatArray, int | None]:
    """A point ``y`` of the splitting plane (the corners' mean of its largest fragment in the
    cell) and the signed count of the fragments ``at`` (those in the plane) that cover it
    (``None`` when ``y`` lies within ``eps`` of one of their edges): the winding number just
    below the plane at ``y`` minus the winding number just above."""
    which = at.nonzero()[0]
    pts, start = pick(frags.points, frags.start, which)
    heads, lengths = start[:-1], start[1:] - start[:-1]
    own = mine[which].nonzero()[0]
    f = int(own[np.argmax(frags.area[which[own]])])
    y = pts[start[f] : start[f + 1]].sum(axis=0) / lengths[f]
    edge = pts[next_corner(start)] - pts
    twice = row_cross(edge, y - pts) @ n  # per edge: twice the area of (edge, y) about n
    orient = np.sign(np.add.reduceat(twice, heads))  # their sums: each polygon's, about n
    length = np.sqrt(np.einsum("ij,ij->i", edge, edge))
    side = twice * orient.repeat(lengths)
    side = np.where(length > eps, side / np.where(length > eps, length, 1.0), np.inf)
    inner = np.minimum.reduceat(side, heads)
    if np.any((np.abs(inner) <= eps) & (orient != 0)):
        return y, None
    covers = (inner > eps) & (orient != 0)
    sign = np.sign(face_normals[frags.face[which]] @ n)
    return y, int(sign[covers].sum())


_NO_PARTS: tuple[FloatArray, IntArray] = (np.zeros((0, 3)), np.zeros(1, dtype=np.intp))


def _split_cell(
    cell: _Cell,
    p: int,
    plane: tuple[FloatArray, float, FloatArray, FloatArray],
    dist: _Distances,
    face_normals: FloatArray,
    eps: float,
) -> tuple[_Cell | None, _Cell | None, tuple[FloatArray, int | None] | None]:
    """The halves ``n . x <= c`` and ``n . x >= c`` of a cell that the plane ``p`` cuts (``None``
    for a half beyond ``eps``) and, when a half has no fragments, the plane's :func:`_jump`;
    ``plane`` is ``(n, c, u, v)`` with ``u``, ``v`` spanning it, ``dist`` are the fragments'
    distances from it (:meth:`_Fragments.distances`). Only the polygons the plane cuts are
    clipped; the others go to their side whole."""
    n, c, u, v = plane
    d = signed_distances(cell.points, n, c)
    lengths = cell.start[1:] - cell.start[:-1]
    below_pt, above_pt = d < -eps, d > eps
    neg, pos = corner_counts(below_pt, cell.start) > 0, corner_counts(above_pt, cell.start) > 0
    cut = neg & pos
    crossings = np.zeros((0, 3))
    below, above = _NO_PARTS, _NO_PARTS
    if cut.any():
        c_pts, c_start = subset(cell.points, cell.start, lengths, cut)
        below, above, crossings = clip_polygons(c_pts, c_start, d[cut.repeat(lengths)], eps)
    cap = section(np.vstack([rows(cell.points, ~below_pt & ~above_pt), crossings]), u, v)
    frags = cell.fragments
    fd, f_below_any, f_above_any = dist
    mine = frags.plane == p
    f_neg, f_pos = f_below_any & ~mine, f_above_any & ~mine
    f_cut = f_neg & f_pos
    f_below, f_above = _NO_PARTS, _NO_PARTS
    f_lengths = frags.start[1:] - frags.start[:-1]
    if f_cut.any():
        c_pts, c_start = subset(frags.points, frags.start, f_lengths, f_cut)
        f_below, f_above, _ = clip_polygons(c_pts, c_start, fd[f_cut.repeat(f_lengths)], eps)
    halves: list[_Cell | None] = []
    for sign, whole, parts, f_whole, f_parts in (
        (1.0, neg & ~pos, below, f_neg & ~f_pos, f_below),
        (-1.0, pos & ~neg, above, f_pos & ~f_neg, f_above),
    ):
        if not (whole.any() or cut.any()):
            halves.append(None)
            continue
        kept = subset(cell.points, cell.start, lengths, whole)
        pts = [kept[0], parts[0]]
        counts = [kept[1][1:] - kept[1][:-1], parts[1][1:] - parts[1][:-1]]
        normals = [cell.normals[whole], cell.normals[cut]]
        offsets = [cell.offsets[whole], cell.offsets[cut]]
        if cap is not None:
            pts.append(cap)
            counts.append(np.array([len(cap)], dtype=np.intp))
            normals.append(sign * n[None, :])
            offsets.append(np.array([sign * c]))
        halves.append(
            _Cell(
                np.concatenate(pts),
                starts(np.concatenate(counts)),
                np.concatenate(normals),
                np.concatenate(offsets),
                frags.part(f_lengths, f_whole, f_cut, f_parts, eps),
            )
        )
    jump = None
    if any(h is not None and len(h.fragments) == 0 for h in halves):
        at = mine | (~f_below_any & ~f_above_any)  # the fragments in the plane
        jump = _jump(frags, at, mine, n, face_normals, eps)
    return halves[0], halves[1], jump


# ---------------------------------------------------------------------------------------------
# pieces and merging


@dataclass(frozen=True)
class _Piece:
    """A solid cell: its corners, its facet planes ``normals @ x <= offsets`` and its volume."""

    vertices: FloatArray
    normals: FloatArray
    offsets: FloatArray
    volume: float

    def facet(self, k: int, eps: float) -> FloatArray:
        return self.vertices[np.abs(self.vertices @ self.normals[k] - self.offsets[k]) <= eps]


def _thin(corners: FloatArray, volume: float, tol: Tolerance) -> bool:
    """Whether a cell is thinner than the tolerance: its volume is at most ``tol.length`` times
    its diameter cubed, or its extent across its thinnest direction at most ``tol.length`` times
    its extent along its longest (where :func:`~assemblyplan.geometry.polytope.make_polytope`
    calls a point set flat)."""
    size = mesh_size(corners)
    if not volume > tol.length * size**3:
        return True
    if volume > 8 * len(corners) * tol.length * size**3:
        return False  # thicker than any point set that the flatness test below can refuse
    sv = np.linalg.svd((corners - corners.mean(axis=0)) / size, compute_uv=False)
    return bool(sv[2] <= tol.length * sv[0])


def _piece(
    points: FloatArray, normals: FloatArray, offsets: FloatArray, eps: float, tol: Tolerance
) -> _Piece | None:
    """The piece with these points, among whose facet planes are the given planes; ``None`` for
    a cell thinner than the tolerance (:func:`_thin`)."""
    from scipy.spatial import ConvexHull, QhullError

    try:
        hull = ConvexHull(points)
    except QhullError:
        return None
    verts = points[hull.vertices]
    if _thin(verts, float(hull.volume), tol):
        return None
    dist = verts @ normals.T - offsets
    facets = np.sum(np.abs(dist) <= eps, axis=0) >= 3
    return _Piece(verts, normals[facets], offsets[facets], float(hull.volume))


def _cell_piece(cell: _Cell, corners: FloatArray, eps: float, tol: Tolerance) -> _Piece | None:
    """The piece of a solid leaf: its volume from its facets (the divergence theorem), unless
    they do not close up (their outward area vectors do not sum to about 0: then qhull's);
    ``None`` for a cell thinner than the tolerance."""
    vectors = area_vectors(cell.points, cell.start)
    area = np.linalg.norm(vectors, axis=1) / 2
    outward = area[:, None] * cell.normals
    if np.linalg.norm(outward.sum(axis=0)) > math.sqrt(tol.length) * area.sum():
        return _piece(corners, cell.normals, cell.offsets, eps, tol)
    volume = float(area @ cell.offsets) / 3
    if _thin(corners, volume, tol):
        return None
    dist = corners @ cell.normals.T - cell.offsets
    facets = np.sum(np.abs(dist) <= eps, axis=0) >= 3
    return _Piece(corners, cell.normals[facets], cell.offsets[facets], volume)


SLIVER = 64
"""A piece at most this many times ``eps`` wide across one of its facets (a sliver between
nearly coplanar faces) is kept only if :func:`~assemblyplan.geometry.polytope.make_polytope`
takes it."""


def _sound(piece: _Piece, eps: float, tol: Tolerance) -> bool:
    """Whether a piece is not a sliver that a convex part would refuse (:data:`SLIVER`)."""
    from assemblyplan.geometry.polytope import make_polytope

    if len(piece.normals):
        along = piece.vertices @ piece.normals.T
        if np.min(along.max(axis=0) - along.min(axis=0)) > SLIVER * eps:
            return True
    try:
        make_polytope(piece.vertices, "a piece", tol=tol)
    except ValueError:
        return False
    return True


def _same_polygon(a: FloatArray, b: FloatArray, eps: float) -> bool:
    if len(a) < 3 or len(b) < 3:
        return False
    d = np.linalg.norm(a[:, None, :] - b[None, :, :], axis=2)
    return bool(d.min(axis=1).max() <= eps and d.min(axis=0).max() <= eps)


def _union_is_convex(A: _Piece, B: _Piece, tol: Tolerance) -> bool:
    from scipy.spatial import ConvexHull

    hull = ConvexHull(np.vstack([A.vertices, B.vertices]))
    return bool(hull.volume - (A.volume + B.volume) <= tol.length * hull.volume)


def _merge(
    pieces: list[_Piece], tol: Tolerance, eps: float, size: float, budget: Budget | None
) -> list[_Piece]:
    """Merge pairs of pieces that share a whole facet and whose union is convex (its hull's
    volume is the sum of theirs), pass after pass until none is left."""
    from scipy.spatial import cKDTree

    while len(pieces) > 1:
        _check(budget)
        owner = np.concatenate([np.full(len(P.normals), i) for i, P in enumerate(pieces)])
        facet = np.concatenate([np.arange(len(P.normals)) for P in pieces])
        key = np.column_stack(
            [
                np.vstack([P.normals for P in pieces]),
                np.concatenate([P.offsets for P in pieces]) / size,
            ]
        )
        matches = cKDTree(key).query_ball_point(-key, 2 * tol.length)
        used = np.zeros(len(pieces), dtype=bool)
        merged: list[_Piece] = []
        for a, hits in enumerate(matches):
            i = int(owner[a])
            for b in sorted(hits):
                j = int(owner[b])
                if j <= i or used[i] or used[j]:
                    continue
                A, B = pieces[i], pieces[j]
                if not _same_polygon(A.facet(facet[a], eps), B.facet(facet[b], eps), eps):
                    continue
                _check(budget)
                keep_a = np.arange(len(A.normals)) != facet[a]
                keep_b = np.arange(len(B.normals)) != facet[b]
                union = (
                    _piece(
                        np.vstack([A.vertices, B.vertices]),
                        np.vstack([A.normals[keep_a], B.normals[keep_b]]),
                        np.concatenate([A.offsets[keep_a], B.offsets[keep_b]]),
                        eps,
                        tol,
                    )
                    if _union_is_convex(A, B, tol)
                    else None
                )
                if union is not None:
                    used[i] = used[j] = True
                    merged.append(union)
        if not merged:
            break
        pieces = [P for i, P in enumerate(pieces) if not used[i]] + merged
    return pieces


def bsp_pieces(
    vertices: Any,
    faces: Any,
    *,
    tol: Tolerance = DEFAULT_TOLERANCE,
    budget: Budget | None = None,
    max_pieces: int = MAX_PIECES,
    merge: bool = True,
    hull: Any = None,
) -> tuple[FloatArray, ...]:
    """Convex pieces of a closed mesh by a binary space partition along its face planes.

    Parameters
    ----------
    vertices : (n, 3) float array
    faces : (m, 3) int array
        Closed and outward (:func:`~assemblyplan.geometry.winding.check_closed` is not repeated
        here).
    tol : Tolerance
        Points within ``tol.length`` times the mesh's size of a plane lie on it; faces whose
        unit normals and relative offsets agree within it are coplanar.
    budget : Budget or None
        Checked at every cell, and while cells are classified and pieces merged.
    max_pieces : int
        Most pieces the partition may produce (before merging).
    merge : bool
        Merge neighbours whose union is convex.
    hull : scipy.spatial.ConvexHull or None
        :func:`mesh_hull` of these vertices and faces, when the caller has it; else it is
        computed.

    Returns
    -------
    tuple of (p, 3) float arrays
        The corners of pieces that tile the solid (read-only). Cells thinner than the tolerance
        (volume at most ``tol.length`` times their diameter cubed) are dropped.

    Raises
    ------
    ValueError
        More than ``max_pieces`` pieces, or a cell whose winding number is not 0 or 1.

    Examples
    --------
    A tetrahedron is its own piece, as its face planes never cross its interior; an L-shaped
    prism (the square ``[0, 2]^2`` without ``[1, 2]^2``, one high) is cut in two:

    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
    >>> F = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]
    >>> [len(p) for p in bsp_pieces(V, F, merge=False)]
    [4]
    >>> ring = [[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]]
    >>> V = [[x, y, z] for z in (0, 1) for x, y in ring]
    >>> caps = [[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 5]]
    >>> F = [f[::-1] for f in caps] + [[a + 6, b + 6, c + 6] for a, b, c in caps]
    >>> F += [[i, (i + 1) % 6, (i + 1) % 6 + 6] for i in range(6)]
    >>> F += [[i, (i + 1) % 6 + 6, i + 6] for i in range(6)]
    >>> sorted((p.min(axis=0).tolist(), p.max(axis=0).tolist()) for p in bsp_pieces(V, F))
    [([0.0, 0.0, 0.0], [2.0, 1.0, 1.0]), ([0.0, 1.0, 0.0], [1.0, 2.0, 1.0])]
    >>> [len(p) for p in bsp_pieces(V, F)]  # boxes, by their corners
    [8, 8]
    >>> bsp_pieces(V, F, max_pieces=1)
    Traceback (most recent call last):
    ...
    ValueError: the convex decomposition needs more than 1 pieces (max_pieces=1)
    >>> W = np.vstack([V, np.array(V) + 0.5])  # two overlapping copies
    >>> bsp_pieces(W, F + [[a + 12, b + 12, c + 12] for a, b, c in F])
    Traceback (most recent call last):
    ...
    ValueError: the mesh does not bound a solid: its winding number at (1.25, 0.75, 0.75) is 2 (an inward orientation, overlapping shells or a gap)
    """  # noqa: E501
    V, F = clean_mesh(vertices, faces)
    centre = (V.min(axis=0) + V.max(axis=0)) / 2
    V = V - centre  # coordinates about 0 keep their digits
    size = mesh_size(V)
    eps = tol.length * size
    normals, offsets, plane, area, face_normals = _face_planes(V, F, eps, tol)
    bu, bv = plane_basis(normals)
    tree = PartitionTree()
    if hull is None:
        hull = mesh_hull(V, F)
    root = _root(V, F, hull, plane, area, (normals, offsets), eps, tol)
    stack = [(root, tree.add(-1, 0))]
    leaves: list[_Cell] = []
    leaf_node: list[int] = []
    sure = 0  # leaves one step above a neighbour: solid, if the mesh bounds a solid
    while stack:
        _check(budget)
        cell, node = stack.pop()
        if len(cell.fragments) == 0:
            tree.leaf[node] = len(leaves)
            leaves.append(cell)
            leaf_node.append(node)
            sure += tree.step(node) == 1
            if sure > max_pieces:
                raise too_many_pieces(max_pieces)
            continue
        p, dist = _choose_plane(cell.fragments, normals, offsets, eps)
        n, c = normals[p], float(offsets[p])
        below, above, jump = _split_cell(cell, p, (n, c, bu[p], bv[p]), dist, face_normals, eps)
        ids = (
            tree.add(node, 0) if below is not None else -1,
            tree.add(node, 1) if above is not None else -1,
        )
        tree.split(node, n, c, ids, jump)
        stack.extend((h, i) for h, i in ((above, ids[1]), (below, ids[0])) if h is not None)
    corners = [cell.vertices() for cell in leaves]
    centres = np.array([c.mean(axis=0) for c in corners]).reshape(-1, 3)
    # the winding numbers along the tree, checked by the volume (the mesh's, up to the slivers
    # dropped); else every leaf's directly
    volume = float(signed_volumes(V, F).sum() / 6)
    slack = eps * float(area.sum())
    pieces: list[_Piece] = []
    for along_tree in (True, False):
        winding = leaf_windings(
            (V, F),
            tree,
            leaf_node,
            centres,
            eps,
            shift=centre,
            along_tree=along_tree,
            budget=budget,
        )
        if int((winding == 1).sum()) > max_pieces:
            raise too_many_pieces(max_pieces)
        pieces = []
        for cell, pts, w in zip(leaves, corners, winding.tolist(), strict=True):
            if w != 1:
                continue
            _check(budget)
            piece = _cell_piece(cell, pts, eps, tol)
            if piece is not None:
                pieces.append(piece)
        if abs(math.fsum(P.volume for P in pieces) - volume) <= slack:
            break
    if merge:
        pieces = _merge(pieces, tol, eps, size, budget)
    return tuple(_read_only(P.vertices + centre) for P in pieces if _sound(P, eps, tol))
