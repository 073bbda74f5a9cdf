"""Planar swept-area check of the verifier (DESIGN.md §6): triangles and shapely.

For a straight-line step the motion of part ``i`` relative to part ``j`` is a translation from
``r0`` to ``r1``, so the region a convex piece of ``i`` sweeps relative to ``j`` is the convex
hull of the piece at both ends. This module checks that region against the other part.

The verifier does not even use the convex pieces the planners work with: each part's polygons
are cut into triangles (:func:`part_triangles`, shapely's constrained Delaunay triangulation;
triangles are convex). The step is collision-free for the pair when the total area of the
intersections of the swept hulls with the triangles of ``j`` is at most the verifier's contact
area (:class:`~assemblyplan.verify.thresholds.VerifyTolerance`, ``tol.contact`` times the
squared size of the assembly): touching and sliding contact are legal. That sum (bounding
boxes and an STRtree skip far pairs; a separating-axis screen drops pairs that are apart; all
hulls of a step are built and intersected in a few vectorised shapely calls) may count an
overlap twice, so a pair over the threshold is measured once more exactly (the union of its
swept hulls intersected with the other part) before it is reported.

Examples
--------
>>> import numpy as np
>>> from assemblyplan.problem import planar_part
>>> from assemblyplan.verify.thresholds import VerifyTolerance
>>> parts = [planar_part("A", [[0, 0], [1, 0], [1, 1], [0, 1]]),
...          planar_part("B", [[1, 0], [2, 0], [2, 1], [1, 1]])]
>>> geo = PlanarGeometry.build(parts)
>>> one, zero = np.array([1]), np.zeros((1, 2))
>>> geo.collisions(one, one - 1, zero, np.array([[-0.5, 0.0]]), VerifyTolerance.of())
[(0, 0.5)]
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from assemblyplan.problem import Part
from assemblyplan.verify.thresholds import VerifyTolerance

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
class PlanarGeometry:
    """The planar kernel: triangles of all parts in their input placement, one STRtree per part.

    Built by :meth:`build`; :meth:`collisions` answers for one straight-line step of many pairs
    of parts, and ``lo``/``hi`` (each part's bounding box) serve the escape's clear time.
    """

    measure: ClassVar[str] = "overlap by area"  # how a collision's size is reported

    tris: FloatArray  # (n, 3, 2)
    start: IntArray  # (k + 1,) triangles of part p are start[p]:start[p + 1]
    lo: FloatArray  # (k, 2) bounding box of each part
    hi: FloatArray
    shapes: Any  # (n,) shapely polygons of the triangles
    trees: tuple[Any, ...]  # (k,) shapely.STRtree over each part's triangles
    outlines: Any  # (k,) each part's polygons as one shapely geometry

    @staticmethod
    def build(parts: Sequence[Part]) -> PlanarGeometry:
        """The triangles (:func:`part_triangles`) and outlines of ``parts``."""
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
        return PlanarGeometry(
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

    def collisions(
        self, pi: IntArray, pj: IntArray, r0: FloatArray, r1: FloatArray, vt: VerifyTolerance
    ) -> list[tuple[int, float]]:
        """The pairs ``p`` (with their overlap area) that collide when part ``pi[p]`` moves
        from ``r0[p]`` to ``r1[p]`` relative to part ``pj[p]``: overlap area above
        ``vt.area``, measured without double counting."""
        sums = self.swept_overlap(pi, pj, r0, r1)
        out = []
        for p in np.flatnonzero(sums > vt.area).tolist():
            # the sum over triangle pairs may count an overlap twice: measure the union once
            area = self.exact_overlap(int(pi[p]), int(pj[p]), r0[p], r1[p])
            if area > vt.area:
                out.append((int(p), area))
        return out
