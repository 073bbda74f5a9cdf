"""Spatial swept-volume check of the verifier: convex polytopes, no LP.

For a straight-line step the motion of part ``i`` relative to part ``j`` is a translation from
``r0`` to ``r1``, so the region a convex piece of ``i`` sweeps relative to ``j`` is the convex
hull of the piece at both ends. This module measures how deep that region reaches into the
pieces of the other part.

``Part.pieces`` (the user's own convex pieces, each the hull of its vertices; flat ones have no
interior and are dropped) are checked pair by pair with an exact, LP-free separating-axis test
(:func:`swept_depth`): the swept hull is the Minkowski sum of the piece and the motion segment,
so its face normals are those of the piece and ``d x e`` (``d`` the motion, ``e`` an edge of
the piece), and its edges are the piece's and ``d``. Projected on those, on the other piece's
face normals and on the cross products of the two edge sets, the least overlap of the two
intervals is the penetration depth (positive exactly when the interiors meet). A pair of parts
collides when some pair of pieces penetrates by more than the pair's contact depth
(:meth:`~assemblyplan.checker.thresholds.VerifyTolerance.depth`, ``tol.contact`` times the
larger of the two parts' sizes, each the diagonal of the part's own bounding box); touching and
sliding contact have depth 0. Every pair is decided **in its own frame**: the pieces of each
part are kept relative to the centre of the part's bounding box, and part ``i`` is placed in
the frame of part ``j`` by the difference of the two centres plus the relative offset, so the
projections are of the size of the two parts and their relative motion, wherever the assembly
lies and whatever else it holds. Part and piece bounding boxes skip far pairs; the projections
of all candidate pairs of a step are computed in a few vectorised numpy calls, with the
edge-edge axes only for pairs the face normals do not separate. The round-off cutoffs of the
kernel (coplanar hull triangles, parallel edges, merged directions) are ``tol.roundoff``.

Examples
--------
>>> import numpy as np
>>> from assemblyplan.problem import spatial_part
>>> from assemblyplan.checker.thresholds import VerifyTolerance
>>> parts = [spatial_part("A", boxes=[[0, 0, 0, 1, 1, 1]]),
...          spatial_part("B", boxes=[[1, 0, 0, 2, 1, 1]])]
>>> vt = VerifyTolerance.of()
>>> solids, problems = SpatialGeometry.build(parts, vt)
>>> one, zero = np.array([1]), np.zeros((1, 3))
>>> problems, solids.collisions(one, one - 1, zero, np.array([[-0.25, 0.0, 0.0]]), vt)
([], [(0, 0.25)])
>>> solids.centre.tolist(), solids.size.round(6).tolist()
([[0.5, 0.5, 0.5], [1.5, 0.5, 0.5]], [1.732051, 1.732051])
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from assemblyplan.checker.depth import with_allowance
from assemblyplan.checker.thresholds import VerifyTolerance
from assemblyplan.problem import Part
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["SpatialGeometry", "swept_depth"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

_BUDGET = 1 << 18  # floats per temporary projection array (bounds the memory of one chunk)
_PIECE_PAIRS = 1 << 18  # piece pairs enumerated at once for the box screen

_Hull = tuple[IntArray, FloatArray, FloatArray]


def _hull(points: FloatArray, vt: VerifyTolerance) -> _Hull | None:
    """Extreme points, face normals and edge vectors of the convex hull of ``(m, 3)`` points.

    Returns the indices of the extreme points, the unit outward normals of the hull's triangles
    and the vectors of its edges; triangles of one planar face (normals parallel to
    ``vt.coplanar``) are merged (the diagonals between them are not edges). ``None`` when the
    points span no volume (fewer than 4, or all in one plane: the piece has no interior).
    """
    if len(points) < 4:
        return None
    box = _box_hull(points)
    if box is not None:
        return box
    from scipy.spatial import ConvexHull, QhullError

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
    crease = (np.linalg.norm(np.cross(normal[t], normal[other]), axis=1) > vt.coplanar) | (
        np.sum(normal[t] * normal[other], axis=1) < 0.0
    )
    sel = (t < other) & crease
    edge = points[tri[t[sel], (k[sel] + 2) % 3]] - points[tri[t[sel], (k[sel] + 1) % 3]]
    return hull.vertices.astype(np.intp), normal, edge


_AXES = np.eye(3)
_BOX_DIRECTIONS = _AXES[::-1].copy()
"""A box's face normals and edge directions, one per direction up to sign, in the order
:func:`_directions` gives them (sorted)."""
_BOX_DIRECTIONS.setflags(write=False)


def _box_hull(points: FloatArray) -> _Hull | None:
    """The hull of the 8 corners of an axis-aligned box of positive volume, without qhull:
    its 6 face normals and 12 edges (``None`` for any other point set).

    Examples
    --------
    >>> corners = np.array([[x, y, z] for x in (0, 2) for y in (0, 1) for z in (0, 3)], float)
    >>> idx, normals, edges = _box_hull(corners)
    >>> len(idx), normals.shape, sorted(np.abs(edges).sum(axis=0).tolist())
    (8, (6, 3), [4.0, 8.0, 12.0])
    >>> _box_hull(corners[:7]) is None
    True
    """
    if len(points) != 8:
        return None
    lo, hi = points.min(axis=0), points.max(axis=0)
    if not np.all(hi > lo):
        return None
    on = (points == lo) | (points == hi)
    corners = {tuple(row) for row in (points == hi).tolist()}
    if not on.all() or len(corners) != 8:
        return None
    normals = np.vstack([_AXES, -_AXES])
    edges = np.repeat(_AXES * (hi - lo), 4, axis=0)
    return np.arange(8, dtype=np.intp), normals, edges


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


def _ranges(first: IntArray, count: IntArray) -> tuple[IntArray, IntArray]:
    """``range(first[p], first[p] + count[p])`` for every ``p``, one after the other: which
    ``p`` each entry belongs to, and the entries."""
    total = int(count.sum())
    owner = np.repeat(np.arange(len(count)), count)
    within = np.arange(total) - np.repeat(np.cumsum(count) - count, count)
    return owner, (np.asarray(first)[owner] + within).astype(np.intp)


def _stack(rows: Sequence[FloatArray]) -> FloatArray:
    """``(m_i, 3)`` arrays one below the other, ``(sum m_i, 3)``."""
    return np.concatenate([np.zeros((0, 3)), *rows]).reshape(-1, 3)


def _directions(
    v: FloatArray, owner: IntArray, n: int, decimals: int
) -> tuple[FloatArray, IntArray]:
    """Unit rows of ``v``, one per direction up to sign and owner, as ``(n, W, 3)`` + counts.

    ``owner`` must be ascending. Zero rows are dropped; directions that agree to
    ``decimals`` decimals are one (keeping a near-duplicate only adds an axis).
    """
    norm = np.linalg.norm(v, axis=1)
    keep = norm > 0
    v, owner = v[keep] / norm[keep, None], owner[keep]
    big = np.argmax(np.abs(v), axis=1)
    v = v * np.sign(v[np.arange(len(v)), big])[:, None]
    key = np.column_stack([owner, np.round(v, decimals)])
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


def _unit_axes(v: FloatArray, axis_min: float) -> tuple[FloatArray, NDArray[np.bool_]]:
    """Candidate axes ``(H, 3, N)`` (in columns) normalised, and which of them are axes at all.

    Every candidate is a unit vector or a cross product of two unit vectors (zero columns are
    padding, columns shorter than ``axis_min`` parallel pairs; they give no axis).
    """
    n2 = v[:, 0] ** 2 + v[:, 1] ** 2 + v[:, 2] ** 2
    valid = n2 > axis_min**2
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
    tol: float | FloatArray,
    axis_min: float,
) -> FloatArray:
    """Separating-axis test of ``H`` swept pieces against ``H`` pieces, ``(H,)`` depths.

    Piece ``a`` (vertices ``va`` ``(H, Va, 3)``, unit face normals ``na`` ``(H, Fa, 3)``, unit
    edge directions ``ea`` ``(H, Ea, 3)``; zero rows are padding) moves from ``r0`` to ``r1``
    (``(H, 3)``); ``b`` likewise stands still. The swept hull ``S = hull(a + r0, a + r1)`` is
    the Minkowski sum of ``a`` and the segment ``[r0, r1]``: its faces are normal to the faces
    of ``a`` or to ``d x e`` (``d = r1 - r0``, ``e`` an edge of ``a``), its edges are those of
    ``a`` and ``d``. So the axes ``na``, ``nb``, ``d x ea``, ``ea x eb`` and ``d x eb`` contain
    every facet normal of ``S - b``: the least overlap over them is the exact penetration depth
    when positive, and non-positive exactly when the interiors are disjoint. The axes are tried
    in rounds, each only for the pairs the earlier ones leave overlapping by more than ``tol``
    (one number or ``(H,)``): the face normals of the piece with fewer faces, all face axes,
    the edge-edge axes (the result is exact for pairs that reach the last round; the others'
    is an upper bound, already ``<= tol``).
    Cross products shorter than ``axis_min`` are no axes.
    """
    d = r1 - r0
    dn = np.linalg.norm(d, axis=1)
    du = (d / np.where(dn > 0, dn, 1.0)[:, None])[:, None, :]  # zero when standing still
    limit = np.broadcast_to(np.asarray(tol, dtype=np.float64), (len(va),))
    # first the face normals of the piece with fewer faces: they part most pairs (a small
    # piece beside a large one), and a large piece's hundreds of axes are then not needed
    few = na if na.shape[1] <= nb.shape[1] else nb
    axes, valid = _unit_axes(np.swapaxes(few, 1, 2), axis_min)
    depth = _overlaps(va, vb, r0, r1, axes, valid)
    m = np.flatnonzero(depth > limit)
    if len(m):
        faces = np.concatenate(
            [np.swapaxes(na[m], 1, 2), np.swapaxes(nb[m], 1, 2), _cross(du[m], ea[m])], 2
        )
        axes, valid = _unit_axes(faces, axis_min)
        depth[m] = np.minimum(depth[m], _overlaps(va[m], vb[m], r0[m], r1[m], axes, valid))
        m = m[depth[m] > limit[m]]
    if len(m):
        edges = np.concatenate([_cross(ea[m], eb[m]), _cross(du[m], eb[m])], axis=2)
        axes, valid = _unit_axes(edges, axis_min)
        depth[m] = np.minimum(depth[m], _overlaps(va[m], vb[m], r0[m], r1[m], axes, valid))
    return depth


def swept_depth(a: Any, b: Any, r0: Any, r1: Any, tol: Tolerance = DEFAULT_TOLERANCE) -> float:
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
    tol : Tolerance
        Its ``roundoff`` decides which hull triangles are coplanar and which edge directions
        are parallel (see :class:`~assemblyplan.checker.thresholds.VerifyTolerance`).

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
    vt = VerifyTolerance.of(tol)
    pts, hulls = [], []
    for what, v in (("a", a), ("b", b)):
        p = np.asarray(v, dtype=np.float64)
        if p.ndim != 2 or p.shape[1] != 3 or not np.all(np.isfinite(p)):
            raise ValueError(f"piece {what} must be an (m, 3) array of finite numbers")
        h = _hull(p, vt)
        if h is None:
            raise ValueError(f"piece {what} spans no volume")
        pts.append(p)
        hulls.append(h)
    offsets = [np.asarray(r, dtype=np.float64) for r in (r0, r1)]
    if any(r.shape != (3,) or not np.all(np.isfinite(r)) for r in offsets):
        raise ValueError("r0 and r1 must be vectors of three finite numbers")
    one = np.array([0], dtype=np.intp)
    depth = _Pieces.build(pts, hulls, vt).depths(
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
    axis_min: float  # cross products shorter than this are no axes

    @staticmethod
    def build(points: Sequence[FloatArray], hulls: Sequence[_Hull], vt: VerifyTolerance) -> _Pieces:
        """Pieces from their points and :func:`_hull` results (one per piece)."""
        n = len(hulls)
        verts = [pts[h[0]] for pts, h in zip(points, hulls, strict=True)]
        first = np.array([v[0] for v in verts]).reshape(n, 3)
        ids = np.arange(n, dtype=np.intp)
        vpad, nv = _scatter(_stack(verts), np.repeat(ids, [len(v) for v in verts]), n, first)
        normals, nf = _directions(
            _stack([h[1] for h in hulls]),
            np.repeat(ids, [len(h[1]) for h in hulls]),
            n,
            vt.decimals,
        )
        edges, ne = _directions(
            _stack([h[2] for h in hulls]),
            np.repeat(ids, [len(h[2]) for h in hulls]),
            n,
            vt.decimals,
        )
        lo = np.array([v.min(axis=0) for v in verts]).reshape(n, 3)
        hi = np.array([v.max(axis=0) for v in verts]).reshape(n, 3)
        return _Pieces(vpad, normals, edges, nv, nf, ne, lo, hi, vt.axis_min)

    def depths(
        self, a: IntArray, b: IntArray, r0: FloatArray, r1: FloatArray, tol: float | FloatArray
    ) -> FloatArray:
        """``(H,)`` penetration depths of pieces ``a`` swept from ``r0`` to ``r1`` (``(H, 3)``)
        into pieces ``b`` (exact when above ``tol``, one number or one per pair, otherwise at
        most ``tol``).

        Pairs are sorted by size and screened in chunks padded to the largest piece of each
        chunk, so one big piece does not inflate the arrays of all the small ones.
        """
        out = np.empty(len(a))
        limit = np.broadcast_to(np.asarray(tol, dtype=np.float64), (len(a),))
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
            out[c] = _sat_depths(va, na, ea, vb, nb, eb, r0[c], r1[c], limit[c], self.axis_min)
            i = j
        return out


@dataclass(frozen=True, eq=False)
class SpatialGeometry:
    """The spatial kernel: convex pieces of all 3D parts, each part in its own frame, with boxes.

    Built by :meth:`build` (which also reports malformed input); :meth:`collisions` answers for
    one straight-line step of many pairs of parts. ``centre`` (each part's bounding-box centre
    in the input placement) places the parts; ``llo``/``lhi`` (each part's bounding box
    relative to its centre) and ``size`` (its diagonal) serve the thresholds and the escape's
    clear time; ``lo``/``hi`` are the boxes in the input placement.
    """

    measure: ClassVar[str] = "penetrate by depth"  # how a collision's size is reported

    pieces: _Pieces  # vertices relative to their part's centre
    start: IntArray  # (k + 1,) pieces of part p are start[p]:start[p + 1]
    centre: FloatArray  # (k, 3) centre of each part's bounding box (input placement)
    size: FloatArray  # (k,) diagonal of each part's bounding box
    llo: FloatArray  # (k, 3) bounding box of each part, relative to its centre
    lhi: FloatArray
    solids: tuple[tuple[FloatArray, ...], ...] = ()  # (k,) each part's solid pieces, local

    @property
    def lo(self) -> FloatArray:
        """``(k, 3)`` lower corners of the parts' bounding boxes in the input placement."""
        return self.centre + self.llo

    @property
    def hi(self) -> FloatArray:
        """``(k, 3)`` upper corners of the parts' bounding boxes in the input placement."""
        return self.centre + self.lhi

    @staticmethod
    def build(parts: Sequence[Part], vt: VerifyTolerance) -> tuple[SpatialGeometry, list[str]]:
        """The pieces of ``parts`` (flat ones dropped), and what is wrong with the input."""
        boxes = SpatialGeometry.of_boxes(parts, vt)
        if boxes is not None:
            return boxes, []
        return SpatialGeometry.of_pieces(parts, vt)

    @staticmethod
    def of_boxes(parts: Sequence[Part], vt: VerifyTolerance) -> SpatialGeometry | None:
        """:meth:`of_pieces` at once for parts whose every piece is the 8 corners of an
        axis-aligned box of positive volume (``None`` for any other input): a box's hull is its
        corners, its face normals and edge directions the three axes.

        Examples
        --------
        >>> from assemblyplan.problem import spatial_part
        >>> parts = [spatial_part("A", boxes=[[0, 0, 0, 1, 1, 1], [1, 0, 0, 2, 1, 3]]),
        ...          spatial_part("B", boxes=[[2, 0, 0, 3, 1, 1]])]
        >>> geo = SpatialGeometry.of_boxes(parts, VerifyTolerance.of())
        >>> geo.centre.tolist(), geo.start.tolist(), geo.pieces.nf.tolist()
        ([[1.0, 0.5, 1.5], [2.5, 0.5, 0.5]], [0, 2, 3], [3, 3, 3])
        """
        counts = [len(part.pieces) for part in parts]
        if not parts or min(counts) == 0:
            return None
        try:
            P = np.array([pc for part in parts for pc in part.pieces], dtype=np.float64)
        except (TypeError, ValueError):  # pieces of different shapes: not all boxes
            return None
        if P.shape[1:] != (8, 3) or not np.isfinite(P).all():
            return None
        plo, phi = P.min(axis=1), P.max(axis=1)
        up = np.equal(P, phi[:, None, :])
        if not (phi > plo).all() or not (up | np.equal(P, plo[:, None, :])).all():
            return None
        corner = up[..., 0] + 2 * up[..., 1] + 4 * up[..., 2]
        if not (np.sort(corner, axis=1) == np.arange(8)).all():  # every corner once
            return None
        start = np.concatenate([[0], np.cumsum(counts)]).astype(np.intp)
        owner = np.repeat(np.arange(len(parts)), counts)
        lo = np.minimum.reduceat(plo, start[:-1], axis=0)
        hi = np.maximum.reduceat(phi, start[:-1], axis=0)
        centre = (lo + hi) / 2
        local = P - centre[owner][:, None, :]
        n = len(P)
        axes = np.broadcast_to(_BOX_DIRECTIONS, (n, 3, 3))
        three = np.full(n, 3, dtype=np.intp)
        pieces = _Pieces(
            local, axes, axes, np.full(n, 8, dtype=np.intp), three, three,
            local.min(axis=1), local.max(axis=1), vt.axis_min,
        )  # fmt: skip
        size = np.linalg.norm(hi - lo, axis=1)
        solids = tuple(tuple(local[start[p] : start[p + 1]]) for p in range(len(parts)))
        return SpatialGeometry(
            pieces, start, centre, np.where(size > 0.0, size, 1.0), lo - centre, hi - centre, solids
        )

    @staticmethod
    def of_pieces(parts: Sequence[Part], vt: VerifyTolerance) -> tuple[SpatialGeometry, list[str]]:
        """The pieces of ``parts`` one by one, each's hull found (flat ones dropped), and what
        is wrong with the input."""
        problems: list[str] = []
        points: list[FloatArray] = []
        hulls: list[_Hull] = []
        owner: list[int] = []
        cache: dict[tuple[int, bytes], _Hull | None] = {}  # translates of a piece share a hull
        for p, part in enumerate(parts):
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
                        cache[key] = _hull(pts, vt)
                    h = cache[key]
                    if h is not None:  # a flat piece has no interior: nothing can enter it
                        points.append(pts)
                        hulls.append(h)
                        owner.append(p)
            if len(hulls) == before and len(problems) == faults:
                problems.append(
                    f"part {part.name} has no solid piece (a convex piece spanning a volume) "
                    f"to verify against"
                )
        k = len(parts)
        counts = np.bincount(np.array(owner, dtype=np.intp), minlength=k)
        start = np.concatenate([[0], np.cumsum(counts)]).astype(np.intp)
        plo = np.array([pts.min(axis=0) for pts in points]).reshape(-1, 3)
        phi = np.array([pts.max(axis=0) for pts in points]).reshape(-1, 3)
        lo, hi = np.zeros((k, 3)), np.zeros((k, 3))
        for p in range(k):  # a part without pieces is reported; its box is unused
            if start[p + 1] > start[p]:
                lo[p] = plo[start[p] : start[p + 1]].min(axis=0)
                hi[p] = phi[start[p] : start[p + 1]].max(axis=0)
        centre = (lo + hi) / 2
        local = [pts - centre[o] for pts, o in zip(points, owner, strict=True)]
        pieces = _Pieces.build(local, hulls, vt)
        size = np.linalg.norm(hi - lo, axis=1)
        solids = tuple(
            tuple(pts for pts, o in zip(local, owner, strict=True) if o == p) for p in range(k)
        )
        geo = SpatialGeometry(
            pieces, start, centre, np.where(size > 0.0, size, 1.0), lo - centre, hi - centre, solids
        )
        return geo, problems

    def penetration(
        self, pi: IntArray, pj: IntArray, r0: FloatArray, r1: FloatArray, tol: float | FloatArray
    ) -> FloatArray:
        """Deepest penetration of each pair when part ``pi[p]`` moves from ``r0[p]`` to ``r1[p]``
        relative to part ``pj[p]`` (``(P,)`` parts, ``(P, 3)`` relative offsets): the maximum
        over pieces ``s`` of ``pi[p]`` and ``u`` of ``pj[p]`` of the depth of
        ``hull(s + r0, s + r1)`` in ``u``, computed in the frame of ``pj[p]``. Exact when above
        ``tol`` (one number or one per pair); ``-inf`` for a pair whose boxes (swept, shrunk by
        ``tol``) do not meet: on a box axis the overlap is at most the boxes' overlap, so such
        pairs cannot penetrate by more than ``tol``."""
        out = np.full(len(pi), -np.inf)
        if len(pi) == 0:
            return out
        limit = np.broadcast_to(np.asarray(tol, dtype=np.float64), (len(pi),))
        shift = self.centre[pi] - self.centre[pj]  # part i's centre in the frame of part j
        r0, r1 = r0 + shift, r1 + shift
        rlo, rhi = np.minimum(r0, r1), np.maximum(r0, r1)
        lim = limit[:, None]
        near = np.flatnonzero(
            np.all(self.llo[pi] + rlo < self.lhi[pj] - lim, axis=1)
            & np.all(self.lhi[pi] + rhi > self.llo[pj] + lim, axis=1)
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
            self._block(near[lo:hi], pi, pj, r0, r1, rlo, rhi, limit, out)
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
        tol: FloatArray,
        out: FloatArray,
    ) -> None:
        """:meth:`penetration` for the pairs ``near`` (whose part boxes meet), into ``out``
        (offsets already in the frame of ``pj``, ``tol`` one number per pair).

        The pieces of one part whose boxes (swept) do not meet the other part's box are set
        aside first (a pair of pieces that meets meets both parts' boxes), then every piece left
        of one part against every piece left of the other is screened by their boxes.
        """
        P = len(near)
        first_i, first_j = self.start[pi[near]], self.start[pj[near]]
        ci = self.start[pi[near] + 1] - first_i
        cj = self.start[pj[near] + 1] - first_j
        lo, hi = self.pieces.lo, self.pieces.hi
        # pieces of part i (swept) near part j's box, and of part j near part i's (swept)
        at_i, a_all = _ranges(first_i, ci)
        q = near[at_i]
        lim = tol[q][:, None]
        a_ok = np.all(lo[a_all] + rlo[q] < self.lhi[pj[q]] - lim, axis=1) & np.all(
            hi[a_all] + rhi[q] > self.llo[pj[q]] + lim, axis=1
        )
        at_j, b_all = _ranges(first_j, cj)
        q = near[at_j]
        lim = tol[q][:, None]
        b_ok = np.all(lo[b_all] < self.lhi[pi[q]] + rhi[q] - lim, axis=1) & np.all(
            hi[b_all] > self.llo[pi[q]] + rlo[q] + lim, axis=1
        )
        A, B = a_all[a_ok], b_all[b_ok]
        ca = np.bincount(at_i[a_ok], minlength=P)
        cb = np.bincount(at_j[b_ok], minlength=P)
        sizes = ca * cb  # every piece left of one part against every piece left of the other
        local, offset = _ranges(np.zeros(P, dtype=np.intp), sizes)
        pair = near[local]
        cbr = cb[local]
        a = A[(np.cumsum(ca) - ca)[local] + offset // cbr]
        b = B[(np.cumsum(cb) - cb)[local] + offset % cbr]
        lim = tol[pair][:, None]
        keep = np.flatnonzero(
            np.all(self.pieces.lo[a] + rlo[pair] < self.pieces.hi[b] - lim, axis=1)
            & np.all(self.pieces.hi[a] + rhi[pair] > self.pieces.lo[b] + lim, axis=1)
        )
        if len(keep):
            a, b, pair = a[keep], b[keep], pair[keep]
            d = self.pieces.depths(a, b, r0[pair], r1[pair], tol[pair])
            np.maximum.at(out, pair, d)

    def collisions(
        self,
        pi: IntArray,
        pj: IntArray,
        r0: FloatArray,
        r1: FloatArray,
        vt: VerifyTolerance,
        allowed: FloatArray | None = None,
    ) -> list[tuple[int, float]]:
        """The pairs ``p`` (with their penetration depth) that collide when part ``pi[p]``
        moves from ``r0[p]`` to ``r1[p]`` relative to part ``pj[p]``: some pair of pieces
        penetrates by more than the pair's contact depth ``vt.depth(size_i, size_j)``. A pair
        with an overlap allowance ``allowed[p] > 0`` (paper §6) collides when a piece of one
        is ever deeper inside a piece of the other than that plus the contact depth
        (:func:`~assemblyplan.checker.depth.deepest_along`)."""
        limit = vt.depth(self.size[pi], self.size[pj])
        if allowed is not None and np.any(allowed > 0):
            return with_allowance(
                lambda rows: self.collisions(pi[rows], pj[rows], r0[rows], r1[rows], vt),
                pi, pj, r0, r1, self.centre, self.solids, limit, allowed,
            )  # fmt: skip
        depth = self.penetration(pi, pj, r0, r1, limit)
        return [(int(p), float(depth[p])) for p in np.flatnonzero(depth > limit).tolist()]
