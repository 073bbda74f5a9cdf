"""Boundary faces of 3D parts for drawing: merged planar polygons, a label point and bounds.

A 3D part is a union of convex pieces, each the convex hull of its vertices
(``scipy.spatial.ConvexHull``). The faces drawn are the boundary of the union, found plane by
plane: the hull triangles of all pieces are grouped by their oriented plane (outward normal and
offset, equal within ``tol.render``, see :func:`solid`); on each plane the triangles facing
outwards are united and the triangles of the opposite orientation (the touching faces of two
pieces) are taken away (``shapely`` in the plane's coordinates). So a box is six
quadrilaterals without diagonals, the internal faces between the pieces of a part never show,
and coplanar faces of neighbouring pieces become one polygon (possibly with holes: the rim
of a box with a cavity). Pieces whose interiors overlap are drawn as given (faces inside
another piece stay).

The label point is the part's volume centroid when it lies inside one of its pieces, otherwise
the centroid of its largest piece (the centroid of a shell lies in its cavity, where another
part sits). Pure numpy, scipy and shapely; no matplotlib.

Examples
--------
>>> import numpy as np
>>> from assemblyplan.problem import Part
>>> from assemblyplan.viz.solids import solid
>>> cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float)
>>> s = solid(Part("cube", 3, (cube,)))
>>> len(s.faces), sorted({len(f[0]) for f in s.faces}), s.volume
(6, [4], 1.0)
>>> s.label_point.tolist(), s.bounds.tolist()
([0.5, 0.5, 0.5], [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]])
>>> two = solid(Part("bar", 3, (cube, cube + [1.0, 0.0, 0.0])))  # two cubes side by side
>>> len(two.faces), sorted(len(f[0]) for f in two.faces)  # no face between them
(6, [4, 4, 4, 4, 4, 4])
>>> solid(Part("flat", 3, (cube[:4],)))
Traceback (most recent call last):
...
assemblyplan.errors.InputError: part 'flat': piece 0 is flat (its vertices span less than 3D)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from assemblyplan.errors import InputError
from assemblyplan.problem import Part
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["Solid", "solid"]

FloatArray = NDArray[np.float64]
Face = tuple[FloatArray, ...]


@dataclass(frozen=True, eq=False)
class Solid:
    """What the pictures need of one 3D part (at offset 0).

    Attributes
    ----------
    name : str
    faces : tuple of tuple of (k, 3) float arrays
        One entry per planar boundary polygon: its exterior ring, then its holes, without the
        closing vertex. Exteriors are ccw seen from outside the part, holes cw.
    normals : (f, 3) float array
        Unit outward normal of each face.
    label_point : (3,) float array
        Where its name is written (see the module docstring).
    centroid : (3,) float array
        Volume centroid.
    volume : float
        Sum of the pieces' volumes.
    bounds : (2, 3) float array
        Lower and upper corner of the bounding box.
    """

    name: str
    faces: tuple[Face, ...]
    normals: FloatArray
    label_point: FloatArray
    centroid: FloatArray
    volume: float
    bounds: FloatArray


@dataclass(frozen=True)
class _Hull:
    """One convex piece: its hull triangles with their planes, volume and centroid."""

    triangles: FloatArray  # (t, 3, 3)
    normals: FloatArray  # (t, 3) unit, outward
    offsets: FloatArray  # (t,): n . x = offset on the triangle
    volume: float
    centroid: FloatArray


def _hull(name: str, index: int, piece: FloatArray) -> _Hull:
    from scipy.spatial import ConvexHull, QhullError

    pts = np.asarray(piece, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 3 or not np.all(np.isfinite(pts)):
        raise InputError(f"part {name!r}: piece {index} must be an (m, 3) array of finite numbers")
    try:
        hull = ConvexHull(pts)
    except (QhullError, ValueError):
        hull = None
    if hull is None or hull.volume <= 0:
        raise InputError(f"part {name!r}: piece {index} is flat (its vertices span less than 3D)")
    triangles = pts[hull.simplices]
    apex = pts[hull.vertices].mean(axis=0)
    a, b, c = triangles[:, 0] - apex, triangles[:, 1] - apex, triangles[:, 2] - apex
    tetra = np.abs(np.einsum("ij,ij->i", a, np.cross(b, c))) / 6.0
    centroid = apex + (tetra[:, None] * (a + b + c) / 4.0).sum(axis=0) / tetra.sum()
    normals = hull.equations[:, :3]
    return _Hull(triangles, normals, -hull.equations[:, 3], float(hull.volume), centroid)


def _plane_basis(normal: FloatArray) -> tuple[FloatArray, FloatArray]:
    """``(u, v)`` with ``(u, v, normal)`` a right-handed orthonormal frame."""
    axis = np.zeros(3)
    axis[int(np.argmin(np.abs(normal)))] = 1.0
    u = np.cross(normal, axis)
    u /= np.linalg.norm(u)
    return u, np.cross(normal, u)


def _planes(
    normals: FloatArray, offsets: FloatArray, rtol: float, length: float
) -> tuple[list[tuple[FloatArray, float]], NDArray[np.intp]]:
    """Distinct oriented planes (normals within ``rtol``, offsets within ``length``) and the
    plane of every triangle."""
    planes: list[tuple[FloatArray, float]] = []
    which = np.empty(len(normals), dtype=np.intp)
    for i, (n, d) in enumerate(zip(normals, offsets, strict=True)):
        for k, (m, e) in enumerate(planes):
            if np.linalg.norm(n - m) < rtol and abs(d - e) < length:
                which[i] = k
                break
        else:
            which[i] = len(planes)
            planes.append((n, float(d)))
    return planes, which


def _merged(
    front: Sequence[FloatArray], back: Sequence[FloatArray], basis: FloatArray, grid: float
) -> list[tuple[FloatArray, list[FloatArray]]]:
    """Union of the ``front`` triangles minus the ``back`` ones, in 2D plane coordinates.

    Returns each polygon as a ccw exterior and cw holes (``(k, 2)``, no closing vertex).
    """
    import shapely
    from shapely.geometry.polygon import orient

    def union(tris: Sequence[FloatArray]) -> object:
        shapes = [shapely.Polygon(t @ basis.T) for t in tris]
        return shapely.union_all(shapes, grid_size=grid)

    shape = union(front)
    if back:
        shape = shapely.difference(shape, union(back), grid_size=grid)
    shape = shapely.simplify(shape, grid)
    out = []
    for g in shapely.get_parts(shape):
        if g.geom_type != "Polygon" or g.area <= grid * grid:
            continue
        g = orient(g, 1.0)
        holes = [np.asarray(h.coords, dtype=np.float64)[:-1] for h in g.interiors]
        out.append((np.asarray(g.exterior.coords, dtype=np.float64)[:-1], holes))
    return out


def solid(part: Part, tol: Tolerance = DEFAULT_TOLERANCE) -> Solid:
    """The boundary faces and label point of the 3D part ``part``.

    Parameters
    ----------
    part : Part
        A 3D part (``part.dimension == 3``); each piece an ``(m, 3)`` array whose convex hull
        is the piece.
    tol : Tolerance
        ``tol.render``: two hull triangles lie in one plane when their unit outward normals
        differ by less than it and their plane offsets by less than it times the part's size
        (its bounding-box diagonal); that length is also the grid the merged polygons are
        snapped to.

    Returns
    -------
    Solid

    Raises
    ------
    InputError
        A piece that is not an ``(m, 3)`` array of finite numbers, or is flat.
    """
    hulls = [_hull(part.name, i, p) for i, p in enumerate(part.pieces)]
    lo = np.min([h.triangles.reshape(-1, 3).min(axis=0) for h in hulls], axis=0)
    hi = np.max([h.triangles.reshape(-1, 3).max(axis=0) for h in hulls], axis=0)
    rtol = tol.render
    length = rtol * (float(np.linalg.norm(hi - lo)) or 1.0)
    triangles = np.concatenate([h.triangles for h in hulls])
    planes, which = _planes(
        np.concatenate([h.normals for h in hulls]),
        np.concatenate([h.offsets for h in hulls]),
        rtol,
        length,
    )
    faces: list[Face] = []
    normals: list[FloatArray] = []
    for k, (n, d) in enumerate(planes):
        opposite = [
            j
            for j, (m, e) in enumerate(planes)
            if np.linalg.norm(n + m) < rtol and abs(d + e) < length
        ]
        front = list(triangles[which == k])
        back = [t for j in opposite for t in triangles[which == j]]
        u, v = _plane_basis(n)
        for exterior, holes in _merged(front, back, np.array([u, v]), length):
            rings = (exterior, *holes)
            faces.append(tuple(r[:, :1] * u + r[:, 1:] * v + d * n for r in rings))
            normals.append(n)
    volumes = np.array([h.volume for h in hulls])
    centroid = (volumes[:, None] * np.array([h.centroid for h in hulls])).sum(0) / volumes.sum()
    inside = any(np.all(h.normals @ centroid - h.offsets < -length) for h in hulls)
    label = centroid if inside else hulls[int(np.argmax(volumes))].centroid
    return Solid(
        part.name,
        tuple(faces),
        np.array(normals, dtype=np.float64).reshape(-1, 3),
        label,
        centroid,
        float(volumes.sum()),
        np.array([lo, hi]),
    )
