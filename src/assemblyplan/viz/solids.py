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

A mesh part (``part.surface`` set: the closed triangle surface it was read from) is drawn from
that surface instead, without the pieces' hulls (:mod:`assemblyplan.viz.mesh_faces`: coplanar
neighbouring triangles merged, so a box-like mesh is quadrilaterals too), and its volume and
centroid come from the surface (divergence theorem). :func:`solids` draws several parts within
a budget of triangles (:data:`MAX_TRIANGLES`), simplifying the large meshes for the picture
only. A face of more than :data:`MAX_CORNERS` corners is simplified in its plane (mplot3d
slows down with the longest face of a drawing).

The label point is the part's volume centroid when it lies inside one of its pieces (a mesh
part: inside its surface, :func:`winding_number`), otherwise the centroid of its largest piece
(the centroid of a shell lies in its cavity, where another part sits). Pure numpy, scipy and
shapely; no matplotlib.

Examples
--------
>>> import numpy as np
>>> from assemblyplan.problem import Part, Surface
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

The same cube as a mesh part (12 triangles, ccw seen from outside): six squares again.

>>> tris = [[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
...         [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]]
>>> m = solid(Part("cube", 3, (cube,), surface=Surface.of(cube, tris)))
>>> len(m.faces), sorted({len(f[0]) for f in m.faces}), m.volume, m.label_point.tolist()
(6, [4], 1.0, [0.5, 0.5, 0.5])
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from assemblyplan.errors import InputError
from assemblyplan.problem import Part, Surface
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance
from assemblyplan.viz.mesh_faces import drawn_triangles, mesh_faces, simplified, water_level

__all__ = ["MAX_CORNERS", "MAX_TRIANGLES", "Solid", "solid", "solids", "winding_number"]

FloatArray = NDArray[np.float64]
Face = tuple[FloatArray, ...]

MAX_TRIANGLES = 20_000
"""Default budget of a drawing: the triangles its faces stand for, all parts together
(:func:`solids`)."""

MAX_CORNERS = 128
"""Most corners of one face (all its rings): a face with more is simplified in its plane
(mplot3d pads every face of a drawing to the longest one, so one long face slows them all)."""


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


def _piece_faces(
    hulls: Sequence[_Hull], tol: Tolerance, length: float
) -> tuple[tuple[Face, ...], FloatArray]:
    """The boundary of the union of the pieces, plane by plane (module docstring)."""
    rtol = tol.render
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
    return tuple(faces), np.array(normals, dtype=np.float64).reshape(-1, 3)


def _few_corners(face: Face, normal: FloatArray, most: int = MAX_CORNERS) -> Face:
    """``face`` simplified in its plane to at most ``most`` corners, its rings at most a
    small fraction of its size away from where they were (Douglas-Peucker, ``shapely.simplify``
    keeping the rings apart; the tolerance doubled until the corners are few enough)."""
    if sum(len(r) for r in face) <= most:
        return face
    import shapely
    from shapely.geometry.polygon import orient

    u, v = _plane_basis(normal)
    basis = np.array([u, v])
    offset = float(np.mean(face[0] @ normal))
    shape = shapely.Polygon(face[0] @ basis.T, [h @ basis.T for h in face[1:]])
    size = float(np.ptp(face[0] @ basis.T, axis=0).max())
    step = size / (most * most)
    for _ in range(32):
        small = shapely.simplify(shape, step, preserve_topology=True)
        if small.geom_type != "Polygon" or small.is_empty:
            return face
        rings = [small.exterior, *small.interiors]
        if sum(len(r.coords) - 1 for r in rings) <= most:
            break
        step *= 2
    small = orient(small, 1.0)
    flat = [np.asarray(r.coords, dtype=np.float64)[:-1] for r in (small.exterior, *small.interiors)]
    return tuple(r[:, :1] * u + r[:, 1:] * v + offset * normal for r in flat)


@dataclass(frozen=True)
class _Body:
    """What a part's picture needs besides its faces (see :class:`Solid`)."""

    bounds: FloatArray
    length: float  # tol.render times the part's size
    label: FloatArray
    centroid: FloatArray
    volume: float


def _hulls(part: Part) -> list[_Hull]:
    return [_hull(part.name, i, p) for i, p in enumerate(part.pieces)]


def _bounds(part: Part, tol: Tolerance) -> tuple[FloatArray, float]:
    points = np.vstack([np.asarray(p, dtype=np.float64).reshape(-1, 3) for p in part.pieces])
    lo, hi = points.min(axis=0), points.max(axis=0)
    return np.array([lo, hi]), tol.render * (float(np.linalg.norm(hi - lo)) or 1.0)


def _largest(hulls: Sequence[_Hull]) -> FloatArray:
    return hulls[int(np.argmax([h.volume for h in hulls]))].centroid


def _pieces_body(part: Part, hulls: Sequence[_Hull], tol: Tolerance) -> _Body:
    bounds, length = _bounds(part, tol)
    volumes = np.array([h.volume for h in hulls])
    centroid = (volumes[:, None] * np.array([h.centroid for h in hulls])).sum(0) / volumes.sum()
    inside = any(np.all(h.normals @ centroid - h.offsets < -length) for h in hulls)
    label = centroid if inside else _largest(hulls)
    return _Body(bounds, length, label, centroid, float(volumes.sum()))


def winding_number(triangles: FloatArray, point: FloatArray) -> float:
    """How often the closed surface of the ``(m, 3, 3)`` ``triangles`` (ccw seen from outside)
    winds around ``point``: 1 inside, 0 outside (the solid angles of the triangles seen from it
    over 4 pi; Van Oosterom and Strackee, IEEE Trans. Biomed. Eng. 30 (1983) 125).

    Examples
    --------
    >>> tet = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    >>> tris = tet[[[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]]
    >>> inside, outside = np.array([0.2, 0.2, 0.2]), tet[3] + 1
    >>> round(winding_number(tris, inside), 9), abs(round(winding_number(tris, outside), 9))
    (1.0, 0.0)
    """
    a, b, c = (triangles[:, k] - point for k in range(3))
    la, lb, lc = (np.linalg.norm(x, axis=1) for x in (a, b, c))
    det = np.einsum("ij,ij->i", a, np.cross(b, c))
    dot = np.einsum("ij,ij->i", a, b) * lc + np.einsum("ij,ij->i", a, c) * lb
    den = la * lb * lc + dot + np.einsum("ij,ij->i", b, c) * la
    return float(np.arctan2(det, den).sum() / (2 * np.pi))


def _surface_body(part: Part, surface: Surface, tol: Tolerance) -> _Body | None:
    """Volume and centroid from the surface (divergence theorem), the label at the centroid
    when the surface winds around it, else at the centroid of the largest piece; ``None`` for
    a surface that encloses no volume."""
    bounds, length = _bounds(part, tol)
    tri = surface.triangles
    if len(tri) == 0:
        return None
    ref = surface.vertices.mean(axis=0)
    a, b, c = tri[:, 0] - ref, tri[:, 1] - ref, tri[:, 2] - ref
    six = np.einsum("ij,ij->i", a, np.cross(b, c))
    if not six.sum() > 0:
        return None
    centroid = ref + (six[:, None] * (a + b + c)).sum(axis=0) / (4 * six.sum())
    inside = winding_number(tri, centroid) > 0.5
    label = centroid if inside else _largest(_hulls(part))
    return _Body(bounds, length, label, centroid, float(six.sum() / 6))


def _prepared(part: Part, tol: Tolerance) -> tuple[_Body, tuple[Face, ...], FloatArray]:
    """The part's body and its faces, drawn as they are."""
    body = None if part.surface is None else _surface_body(part, part.surface, tol)
    if body is None or part.surface is None:
        hulls = _hulls(part)
        body = _pieces_body(part, hulls, tol)
        return body, *_capped(_piece_faces(hulls, tol, body.length))
    drawn = mesh_faces(part.surface, tol)
    return body, *_capped((drawn.faces, drawn.normals))


def _capped(drawing: tuple[tuple[Face, ...], FloatArray]) -> tuple[tuple[Face, ...], FloatArray]:
    faces, normals = drawing
    return tuple(_few_corners(f, n) for f, n in zip(faces, normals, strict=True)), normals


def solid(
    part: Part, tol: Tolerance = DEFAULT_TOLERANCE, max_triangles: int | None = None
) -> Solid:
    """The boundary faces and label point of the 3D part ``part``.

    Parameters
    ----------
    part : Part
        A 3D part (``part.dimension == 3``); each piece an ``(m, 3)`` array whose convex hull
        is the piece. A mesh part (``part.surface`` set) is drawn from its surface
        (:func:`assemblyplan.viz.mesh_faces.mesh_faces`), and its volume and centroid come
        from it too (from its pieces when the surface encloses no volume).
    tol : Tolerance
        ``tol.render``: two hull triangles (or two neighbouring triangles of a surface) lie in
        one plane when their unit outward normals differ by less than it and their plane
        offsets by less than it times the part's size (its bounding-box diagonal); that length
        is also the grid the merged polygons are snapped to.
    max_triangles : int or None
        A mesh part whose faces stand for more triangles than this
        (:func:`~assemblyplan.viz.mesh_faces.drawn_triangles`) is drawn simplified; ``None``
        (default) for no limit. A part without a surface is always drawn as it is.

    Returns
    -------
    Solid

    Raises
    ------
    InputError
        A piece that is not an ``(m, 3)`` array of finite numbers, or is flat (for a mesh
        part only when its pieces' hulls are needed: for the label of a shell).
    """
    return solids([part], tol, max_triangles)[part.name]


def solids(
    parts: Sequence[Part],
    tol: Tolerance = DEFAULT_TOLERANCE,
    max_triangles: int | None = MAX_TRIANGLES,
) -> dict[str, Solid]:
    """The solids of ``parts`` (:func:`solid`), drawn with at most ``max_triangles`` in all.

    Every part is first drawn as it is. When all faces together stand for more than
    ``max_triangles`` triangles (:func:`~assemblyplan.viz.mesh_faces.drawn_triangles`), the
    mesh parts share what the other parts leave: the small ones keep all their faces and each
    large one is simplified to an equal share of the rest
    (:func:`~assemblyplan.viz.mesh_faces.water_level`,
    :func:`~assemblyplan.viz.mesh_faces.mesh_faces`), from the smallest to the largest, each
    passing on what its simplification did not use. The budget is a target: parts without a
    surface are never simplified, and a mesh keeps at least a coarse grid
    (:data:`~assemblyplan.viz.mesh_faces.MIN_RESOLUTION`), so a budget smaller than that is
    exceeded. Only the pictures change; the parts do not.

    Parameters
    ----------
    parts : sequence of Part
        3D parts with distinct names.
    tol : Tolerance
        As for :func:`solid`.
    max_triangles : int or None
        The budget of the whole drawing; ``None`` for no limit.

    Returns
    -------
    dict of str to Solid
        By part name, in the order of ``parts``.

    Examples
    --------
    >>> from assemblyplan.problem import Surface
    >>> cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float)
    >>> tris = [[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
    ...         [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]]
    >>> box = Part("box", 3, (cube,), surface=Surface.of(cube, tris))  # drawn from its surface
    >>> peg = Part("peg", 3, (cube + [1.0, 0.0, 0.0],))  # from its piece
    >>> drawn = solids([box, peg], max_triangles=10)  # over budget, but a box is no less
    >>> [(n, len(s.faces)) for n, s in drawn.items()]
    [('box', 6), ('peg', 6)]
    >>> solids([])
    {}
    """
    prepared = {p.name: _prepared(p, tol) for p in parts}
    drawn = {n: (faces, normals) for n, (_, faces, normals) in prepared.items()}
    if max_triangles is not None:
        cost = {n: drawn_triangles(f) for n, (f, _) in drawn.items()}
        if sum(cost.values()) > max_triangles:
            meshes = sorted((p for p in parts if p.surface is not None), key=lambda p: cost[p.name])
            room = max_triangles - sum(cost[p.name] for p in parts if p.surface is None)
            for i, p in enumerate(meshes):  # what a simplified one leaves goes to the larger ones
                share = water_level([cost[q.name] for q in meshes[i:]], room)
                if p.surface is not None and cost[p.name] > share:
                    small = simplified(p.surface, share, tol)
                    drawn[p.name] = _capped((small.faces, small.normals))
                room -= drawn_triangles(drawn[p.name][0])
    out = {}
    for p in parts:
        body = prepared[p.name][0]
        faces, normals = drawn[p.name]
        out[p.name] = Solid(
            p.name, faces, normals, body.label, body.centroid, body.volume, body.bounds
        )
    return out
