"""Planar swept-area check of the verifier: triangles and shapely.

For a straight-line step the motion of part ``i`` relative to part ``j`` is a translation from
``r0`` to ``r1``, so the region a convex piece of ``i`` sweeps relative to ``j`` is the convex
hull of the piece at both ends. This module checks that region against the other part.

The verifier does not even use the convex pieces the planners work with: each part's polygons
are cut into triangles (:func:`part_triangles`, shapely's constrained Delaunay triangulation;
triangles are convex). Every pair is decided **in its own frame**: each part's triangles are
kept relative to the centre of its own bounding box, and part ``i`` is placed in the frame of
part ``j`` by the difference of the two centres plus the relative offset, so the coordinates
shapely sees are of the size of the two parts and their relative motion, however far the
assembly lies from the origin or from its other parts. The step is collision-free for the pair
when the total area of the intersections of the swept hulls with the triangles of ``j`` is at
most the pair's contact area (:meth:`~assemblyplan.checker.thresholds.VerifyTolerance.area`,
``tol.contact`` times the product of the two parts' sizes, each the diagonal of the part's own
bounding box): touching and sliding contact are legal. That sum (bounding boxes and an STRtree
skip far pairs; all hulls of a step are built and intersected in a few vectorised shapely
calls) may count an overlap twice, so a pair over the threshold is measured once more (the
union of those intersections) before it is reported.

shapely is not trusted where edges nearly coincide: a separating-axis test gives every swept
hull and triangle their exact penetration depth first. Pairs apart or touching (depth ``<= 0``)
are dropped; pairs that touch up to the pair's round-off
(:meth:`~assemblyplan.checker.thresholds.VerifyTolerance.roundoff_bound`) are not intersected
and count with their bound, the depth times the smaller diameter (their intersection lies in a
strip that wide); every area shapely returns is capped by that bound too. (GEOS was seen to
return a whole triangle for a hull whose edge lay two ulps from the triangle's.)

Examples
--------
>>> import numpy as np
>>> from assemblyplan.problem import planar_part
>>> from assemblyplan.checker.thresholds import VerifyTolerance
>>> parts = [planar_part("A", [[0, 0], [1, 0], [1, 1], [0, 1]]),
...          planar_part("B", [[1, 0], [2, 0], [2, 1], [1, 1]])]
>>> geo = PlanarGeometry.build(parts)
>>> one, zero = np.array([1]), np.zeros((1, 2))
>>> geo.collisions(one, one - 1, zero, np.array([[-0.5, 0.0]]), VerifyTolerance.of())
[(0, 0.5)]
>>> geo.centre.tolist(), geo.size.round(6).tolist()
([[0.5, 0.5], [1.5, 0.5]], [1.414214, 1.414214])
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from assemblyplan.checker.depth import with_allowance
from assemblyplan.checker.thresholds import VerifyTolerance
from assemblyplan.problem import Part

__all__ = ["PlanarGeometry", "part_triangles"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]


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


_CHUNK = 1 << 15  # candidate triangle pairs screened at once (bounds the temporary arrays)


def _edge_normals(t: FloatArray) -> FloatArray:
    """``(H, 3, 2)`` normals (unnormalised) of the edges of ``(H, 3, 2)`` triangles."""
    e = np.roll(t, -1, axis=1) - t
    return np.stack([-e[..., 1], e[..., 0]], axis=-1)


def _depths(swept: FloatArray, tri: FloatArray, d: FloatArray) -> FloatArray:
    """Penetration depth of each swept hull into its triangle, ``(H,)`` (``<= 0``: apart or
    touching).

    ``swept`` is ``(H, 6, 2)``: a triangle at both ends of its relative motion ``d`` (``(H, 2)``);
    the hull's edges are parallel to the triangle's edges or to ``d``, so together with the
    other triangle's edge normals these unit axes contain every edge normal of both convex sets:
    the least overlap of their projections is the exact depth (the shortest translation that
    separates them) when positive. Their intersection lies in a strip that wide, so its area is
    at most the depth times the smaller diameter: the bound that keeps a wrong area from
    GEOS out (nearly coincident edges, a few ulps apart, can make ``intersection`` return a
    whole triangle) and that stands for the area of pairs touching up to round-off.
    """
    dn = np.stack([-d[:, 1], d[:, 0]], axis=-1)[:, None, :]
    axes = np.concatenate([_edge_normals(swept[:, :3]), dn, _edge_normals(tri)], axis=1)
    norm = np.sqrt(axes[..., 0] ** 2 + axes[..., 1] ** 2)  # (H, 7)
    valid = norm > 0.0  # a motion d = 0 gives no axis
    unit = axes / np.where(valid, norm, 1.0)[..., None]
    axes_t = np.swapaxes(unit, 1, 2)  # (H, 2, 7)
    pa = np.matmul(swept, axes_t)  # (H, 6, 7)
    pb = np.matmul(tri, axes_t)  # (H, 3, 7)
    over = np.minimum(pa.max(axis=1) - pb.min(axis=1), pb.max(axis=1) - pa.min(axis=1))
    return np.where(valid, over, np.inf).min(axis=1)


def _diameters(t: FloatArray) -> FloatArray:
    """``(H,)`` diameters (longest edges) of ``(H, 3, 2)`` triangles."""
    e = np.roll(t, -1, axis=1) - t
    return np.sqrt((e**2).sum(axis=2)).max(axis=1)


@dataclass(frozen=True, eq=False)
class PlanarGeometry:
    """The planar kernel: triangles of all parts, each part in its own frame, one STRtree per part.

    Built by :meth:`build`; :meth:`collisions` answers for one straight-line step of many pairs
    of parts. ``centre`` (each part's bounding-box centre in the input placement) places the
    parts; ``llo``/``lhi`` (each part's bounding box relative to its centre) and ``size`` (its
    diagonal) serve the thresholds and the escape's clear time; ``lo``/``hi`` are the boxes in
    the input placement.
    """

    measure: ClassVar[str] = "overlap by area"  # how a collision's size is reported

    tris: FloatArray  # (n, 3, 2) triangles relative to their part's centre
    start: IntArray  # (k + 1,) triangles of part p are start[p]:start[p + 1]
    centre: FloatArray  # (k, 2) centre of each part's bounding box (input placement)
    size: FloatArray  # (k,) diagonal of each part's bounding box
    llo: FloatArray  # (k, 2) bounding box of each part, relative to its centre
    lhi: FloatArray
    shapes: Any  # (n,) shapely polygons of the triangles (in their part's frame)
    trees: tuple[Any, ...]  # (k,) shapely.STRtree over each part's triangles
    outlines: Any  # (k,) each part's polygons as one shapely geometry (in its frame)
    pieces: tuple[tuple[FloatArray, ...], ...] = ()  # (k,) convex pieces (in their frame)

    @property
    def lo(self) -> FloatArray:
        """``(k, 2)`` lower corners of the parts' bounding boxes in the input placement."""
        return self.centre + self.llo

    @property
    def hi(self) -> FloatArray:
        """``(k, 2)`` upper corners of the parts' bounding boxes in the input placement."""
        return self.centre + self.lhi

    @staticmethod
    def build(parts: Sequence[Part]) -> PlanarGeometry:
        """The triangles (:func:`part_triangles`) and outlines of ``parts``, each part in the
        frame of its bounding box's centre."""
        import shapely

        per = [part_triangles(p) for p in parts]
        counts = np.array([len(t) for t in per], dtype=np.intp)
        start = np.concatenate([[0], np.cumsum(counts)]).astype(np.intp)
        lo = np.array([t.reshape(-1, 2).min(axis=0) if len(t) else np.zeros(2) for t in per])
        hi = np.array([t.reshape(-1, 2).max(axis=0) if len(t) else np.zeros(2) for t in per])
        lo, hi = lo.reshape(-1, 2), hi.reshape(-1, 2)
        centre = (lo + hi) / 2
        local = [t - centre[p] for p, t in enumerate(per)]
        tris = np.concatenate(local) if local else np.zeros((0, 3, 2))
        tris = tris.reshape(-1, 3, 2)
        shapes = shapely.polygons(tris)
        outlines = np.array(
            [
                shapely.transform(
                    shapely.union_all([poly.to_shapely() for poly in p.polygons]),
                    lambda xy, c=centre[k]: xy - c,
                )
                for k, p in enumerate(parts)
            ],
            dtype=object,
        )
        size = np.linalg.norm(hi - lo, axis=1)
        return PlanarGeometry(
            tris=tris,
            start=start,
            centre=centre,
            size=np.where(size > 0.0, size, 1.0),
            llo=lo - centre,
            lhi=hi - centre,
            shapes=shapes,
            trees=tuple(
                shapely.STRtree(shapes[start[p] : start[p + 1]]) for p in range(len(parts))
            ),
            outlines=outlines,
            pieces=tuple(tuple(pc - centre[k] for pc in p.pieces) for k, p in enumerate(parts)),
        )

    def _candidates(
        self, pi: IntArray, pj: IntArray, r0: FloatArray, r1: FloatArray
    ) -> tuple[IntArray, FloatArray, IntArray, FloatArray]:
        """Triangle pairs whose boxes meet when part ``pi[p]`` moves from ``r0[p]`` to ``r1[p]``
        relative to ``pj[p]``, in the frame of ``pj[p]``: the pair ``p`` of each, the swept
        points ``(H, 6, 2)`` (a triangle of ``pi[p]`` at both ends), the triangle of ``pj[p]``
        (an index into ``tris``) and the motion ``(H, 2)``."""
        import shapely

        none = (
            np.zeros(0, dtype=np.intp),
            np.zeros((0, 6, 2)),
            np.zeros(0, dtype=np.intp),
            np.zeros((0, 2)),
        )
        if len(pi) == 0:
            return none
        shift = self.centre[pi] - self.centre[pj]  # part i's centre in the frame of part j
        r0, r1 = r0 + shift, r1 + shift
        lo_i = self.llo[pi] + np.minimum(r0, r1)
        hi_i = self.lhi[pi] + np.maximum(r0, r1)
        near = np.flatnonzero(
            np.all(lo_i < self.lhi[pj], axis=1) & np.all(hi_i > self.llo[pj], axis=1)
        )
        if len(near) == 0:
            return none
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
        hs, ks = [], []
        for j in np.unique(owner).tolist():
            sel = np.flatnonzero(owner == j)
            h, k = self.trees[j].query(boxes[sel])
            hs.append(sel[h])
            ks.append(k + self.start[j])
        h = np.concatenate(hs).astype(np.intp)
        k = np.concatenate(ks).astype(np.intp)
        return pair[h], pts[h], k, d[h]

    def _areas(
        self, pts: FloatArray, k: IntArray, d: FloatArray, bound: FloatArray
    ) -> tuple[FloatArray, Any]:
        """Overlap area of each swept hull ``pts`` with triangle ``k`` (``(H,)``), and the
        intersections measured by shapely (``None`` where the hull and the triangle are apart
        or touch up to ``bound``, ``(H,)``: there the area is at most the depth times the
        smaller diameter, and that bound is the answer).

        Every area is capped by that bound (see :func:`_depths`)."""
        import shapely

        out = np.zeros(len(k))
        shapes = np.full(len(k), None, dtype=object)
        for c in range(0, len(k), _CHUNK):
            sl = slice(c, c + _CHUNK)
            tri = self.tris[k[sl]]
            depth = _depths(pts[sl], tri, d[sl])
            diam = np.minimum(
                _diameters(tri), _diameters(pts[sl, :3]) + np.sqrt((d[sl] ** 2).sum(axis=1))
            )
            cap = np.maximum(depth, 0.0) * diam
            measure = np.flatnonzero(depth > bound[sl])
            area = cap.copy()
            if len(measure):
                hulls = shapely.convex_hull(shapely.multipoints(pts[sl][measure]))
                inter = shapely.intersection(hulls, self.shapes[k[sl][measure]])
                area[measure] = np.minimum(shapely.area(inter), cap[measure])
                shapes[c + measure] = inter
            out[sl] = area
        return out, shapes

    def swept_overlap(
        self,
        pi: IntArray,
        pj: IntArray,
        r0: FloatArray,
        r1: FloatArray,
        bound: FloatArray | None = None,
    ) -> FloatArray:
        """Summed overlap area of each pair when part ``pi[p]`` moves from ``r0[p]`` to
        ``r1[p]`` relative to part ``pj[p]`` (``(P,)`` parts, ``(P, 2)`` relative offsets):
        the sum over triangles ``s`` of ``pi[p]`` and ``u`` of ``pj[p]`` of the area of
        ``hull(s + r0, s + r1)`` intersected with ``u``, computed in the frame of ``pj[p]``
        (triangle pairs that touch up to ``bound[p]``, the round-off of the pair, count with
        their depth times their smaller diameter)."""
        out = np.zeros(len(pi))
        pair, pts, k, d = self._candidates(pi, pj, r0, r1)
        if len(pair):
            b = np.zeros(len(pair)) if bound is None else np.asarray(bound)[pair]
            areas, _ = self._areas(pts, k, d, b)
            np.add.at(out, pair, areas)
        return out

    def exact_overlap(
        self, i: int, j: int, r0: FloatArray, r1: FloatArray, bound: float = 0.0
    ) -> float:
        """Area of the region part ``i`` sweeps from ``r0`` to ``r1`` relative to part ``j``,
        intersected with part ``j``, without double counting (in the frame of part ``j``): the
        union of the measured intersections of swept triangles with triangles of ``j``, plus
        the bounds of pairs touching up to ``bound``, and never more than their sum."""
        import shapely

        pi, pj = np.array([i], dtype=np.intp), np.array([j], dtype=np.intp)
        pair, pts, k, d = self._candidates(pi, pj, r0[None], r1[None])
        if len(pair) == 0:
            return 0.0
        areas, shapes = self._areas(pts, k, d, np.full(len(pair), bound))
        measured = np.array([g is not None for g in shapes], dtype=bool)
        union = float(shapely.area(shapely.union_all(shapes[measured]))) if measured.any() else 0.0
        union = max(union, float(areas[measured].max(initial=0.0)))  # at least its largest piece
        return min(union + float(areas[~measured].sum()), float(areas.sum()))

    def collisions(
        self,
        pi: IntArray,
        pj: IntArray,
        r0: FloatArray,
        r1: FloatArray,
        vt: VerifyTolerance,
        allowed: FloatArray | None = None,
    ) -> list[tuple[int, float]]:
        """The pairs ``p`` (with their overlap area) that collide when part ``pi[p]`` moves
        from ``r0[p]`` to ``r1[p]`` relative to part ``pj[p]``: overlap area above the pair's
        contact area ``vt.area(size_i, size_j)``, measured without double counting. Triangle
        pairs that touch up to the pair's round-off
        (:meth:`~assemblyplan.checker.thresholds.VerifyTolerance.roundoff_bound`) count as
        touching. A pair with an overlap allowance (``allowed[p] > 0``, paper §6) is measured
        by depth instead: it collides when a convex piece of one is ever deeper inside a piece
        of the other than ``allowed[p]`` plus the contact depth
        (:func:`~assemblyplan.checker.depth.deepest_along`; reported with that depth)."""
        if allowed is not None and np.any(allowed > 0):
            return with_allowance(
                lambda rows: self.collisions(pi[rows], pj[rows], r0[rows], r1[rows], vt),
                pi, pj, r0, r1, self.centre, self.pieces,
                vt.depth(self.size[pi], self.size[pj]), allowed,
            )  # fmt: skip
        out: list[tuple[int, float]] = []
        shift = self.centre[pi] - self.centre[pj]
        magnitude = np.abs(np.concatenate([shift, r0, r1], axis=1)).max(axis=1, initial=0.0)
        si, sj = self.size[pi], self.size[pj]
        bound = vt.roundoff_bound(magnitude, si, sj)
        sums = self.swept_overlap(pi, pj, r0, r1, bound)
        limit = vt.area(si, sj)
        for p in np.flatnonzero(sums > limit).tolist():
            # the sum over triangle pairs may count an overlap twice: measure the union once
            area = self.exact_overlap(int(pi[p]), int(pj[p]), r0[p], r1[p], float(bound[p]))
            if area > limit[p]:
                out.append((int(p), area))
        return out
