"""Planar outlines of parts for drawing: rings with holes, a label point, centroid and bounds.

A part is drawn from the polygons it was given as (its convex pieces merged when it has none),
so internal edges of the convex decomposition never show. The label point is the centroid
when it lies well inside the part (at least half as deep as the deepest point), otherwise the
pole of inaccessibility (``shapely.ops.polylabel``, found to ``tol.label`` times the part's
size): the centroid of a U-shaped frame lies in its gap, where another part sits.
Pure numpy and shapely; no matplotlib.

Examples
--------
>>> from assemblyplan.problem import planar_part
>>> from assemblyplan.viz.shapes import outline
>>> o = outline(planar_part("A", [[0, 0], [2, 0], [2, 1], [0, 1]]))
>>> o.centroid.tolist(), o.label_point.tolist(), o.area
([1.0, 0.5], [1.0, 0.5], 2.0)
>>> u = outline(planar_part("U", [[0, 0], [3, 0], [3, 3], [2, 3], [2, 1], [1, 1], [1, 3], [0, 3]]))
>>> bool(u.label_point[1] < 1)  # in the bottom bar, not in the gap
True
>>> ring = outline(planar_part("F", [[0, 0], [3, 0], [3, 3], [0, 3]], [[[1, 1], [2, 1], [2, 2]]]))
>>> len(ring.rings[0][1])  # one hole
1
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from assemblyplan.problem import Part
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["Outline", "outline"]

FloatArray = NDArray[np.float64]
Ring = FloatArray
PolygonRings = tuple[Ring, tuple[Ring, ...]]


@dataclass(frozen=True, eq=False)
class Outline:
    """What the pictures need of one planar part (at offset 0).

    Attributes
    ----------
    name : str
    rings : tuple of (exterior, holes)
        One entry per polygon: a ccw ``(m, 2)`` exterior and cw ``(h, 2)`` holes, without the
        closing vertex.
    label_point : (2,) float array
        Where its name is written: the centroid, or the deepest point of the part when the
        centroid is outside or near its edge.
    centroid : (2,) float array
        Area centroid.
    area : float
    bounds : (2, 2) float array
        Lower and upper corner of the bounding box.
    """

    name: str
    rings: tuple[PolygonRings, ...]
    label_point: FloatArray
    centroid: FloatArray
    area: float
    bounds: FloatArray


def outline(part: Part, tol: Tolerance = DEFAULT_TOLERANCE) -> Outline:
    """The planar outline of ``part``.

    Parameters
    ----------
    part : Part
        A planar part (``part.dimension == 2``).
    tol : Tolerance
        ``tol.label``: precision of the pole of inaccessibility, relative to the part's size.

    Returns
    -------
    Outline
    """
    import shapely
    from shapely.geometry.polygon import orient
    from shapely.ops import polylabel

    if part.polygons:
        shape = shapely.union_all([p.to_shapely() for p in part.polygons])
    else:
        shape = shapely.union_all([shapely.Polygon(piece) for piece in part.pieces])
    polys = [orient(g, 1.0) for g in shapely.get_parts(shape) if g.geom_type == "Polygon"]
    rings = tuple(
        (
            np.asarray(p.exterior.coords, dtype=np.float64)[:-1],
            tuple(np.asarray(h.coords, dtype=np.float64)[:-1] for h in p.interiors),
        )
        for p in polys
    )
    biggest = max(polys, key=lambda g: g.area)
    lo, hi = np.asarray(shape.bounds[:2]), np.asarray(shape.bounds[2:])
    size = float(np.linalg.norm(hi - lo)) or 1.0
    c = shape.centroid
    pole = polylabel(biggest, tolerance=tol.label * size)
    depth = biggest.boundary.distance(pole)
    central = biggest.contains(c) and biggest.boundary.distance(c) >= 0.5 * depth
    label = c if central else pole
    return Outline(
        part.name,
        rings,
        np.array([label.x, label.y], dtype=np.float64),
        np.array([c.x, c.y], dtype=np.float64),
        float(shape.area),
        np.array([lo, hi], dtype=np.float64),
    )
