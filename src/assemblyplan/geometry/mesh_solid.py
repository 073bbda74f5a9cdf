"""Exact convex pieces of a closed triangle mesh (``docs/design.md``, "The house as it stands", "Meshes").

A closed, consistently oriented triangle mesh is the boundary of a solid. Obstacles built from
pairs of its triangles only know the surface, and a counterexample shows (a cube
pushed straight down into a flush cube) that such constraints are unsound wherever features
coincide: constraints must know which side is solid. The sound route taken here is the one the
package already has for spatial parts (paper §4.1 and §4.3.1: a part is a union of
convex pieces and an obstacle is a Minkowski difference of two of them): cut the solid into convex
pieces whose union is the solid and whose interiors are disjoint, and hand them to
:func:`~assemblyplan.problem.spatial_part` as ``convex_pieces``.

:func:`mesh_pieces` checks that the mesh is closed and encloses a positive volume
(:mod:`~assemblyplan.geometry.winding`) and picks one of three exact decompositions:

**Orthogonal meshes** (every face perpendicular to an axis: voxel-style solids): the exact grid
occupancy merged greedily into boxes (:mod:`~assemblyplan.geometry.orthogonal_mesh`), when the
grid has at most :data:`~assemblyplan.geometry.orthogonal_mesh.MAX_GRID_CELLS` cells.

**Convex meshes.** When the solid's volume equals its convex hull's (within the tolerance), the
hull is the one piece.

**Everything else: a binary space partition** by the mesh's own face planes, classified by
winding numbers (:mod:`~assemblyplan.geometry.bsp`).

Last, a self-check of every decomposition: the pieces' volumes (each its hull's, by qhull) must
add up to the solid's, up to slivers ``tol.length`` times the mesh's size thick over its surface
(the cells the partition drops).

Tolerances: lengths are compared within ``tol.length`` times the size of the mesh (the diagonal
of its bounding box), the convexity test compares volumes within ``tol.length`` relative to the
hull's volume. The work is bounded by ``max_pieces`` and an optional
:class:`~assemblyplan.budget.Budget`, checked in every loop.

Limits: the mesh must bound a solid (winding number 0 or 1 everywhere); overlapping shells are
refused where they are seen (a grid cell or a partition cell enclosed twice, a volume beyond the
hull's), but not in the rare case where a doubly covered volume exactly makes up for a dent of the
hull. Faces count as coplanar only within ``tol.length``: nearly coplanar faces (float32 STL
coordinates on tilted planes) are separate planes and give more, thinner pieces; cells thinner than
the tolerance are dropped. The partition is not optimal, and its work grows with the pieces times
the polygons of the cells split: a 1250-sided tube (10,000 triangles) takes about a second, the
volume self-check included.

Examples
--------
A unit cube (12 triangles, outward) is one box; without one of its triangles it is no solid:

>>> import numpy as np
>>> from assemblyplan.geometry.mesh_solid import mesh_pieces
>>> V = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float)
>>> F = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
...               [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]])
>>> [p.tolist() for p in mesh_pieces(V, F)]  # a box: its 8 corners
[[[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [0.0, 1.0, 1.0], [1.0, 0.0, 0.0], [1.0, 0.0, 1.0], [1.0, 1.0, 0.0], [1.0, 1.0, 1.0]]]
>>> mesh_pieces(V, F[1:])
Traceback (most recent call last):
...
ValueError: the mesh is not closed: edge 0-3 of face 0 is used once from 0 to 3 but 0 times from 3 to 0
"""  # noqa: E501

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.budget import Budget
from assemblyplan.geometry.bsp import bsp_pieces, mesh_hull
from assemblyplan.geometry.mesh_limits import MAX_PIECES, too_many_pieces
from assemblyplan.geometry.orthogonal_mesh import (
    MAX_GRID_CELLS,
    grid_shape,
    is_orthogonal,
    orthogonal_boxes,
)
from assemblyplan.geometry.polytope import box_polytope, make_polytope
from assemblyplan.geometry.winding import check_closed, clean_mesh, mesh_size, signed_volumes
from assemblyplan.tolerance import DEFAULT_TOLERANCE, Tolerance

__all__ = ["mesh_pieces"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]


def _read_only(a: FloatArray) -> FloatArray:
    out = np.array(a, dtype=np.float64)
    out.setflags(write=False)
    return out


def _is_convex(hull: Any, volume: float, tol: Tolerance) -> bool:
    """Whether a solid of this volume is its convex hull (the volumes agree; ``None``: the
    hull has no volume).

    A volume beyond the hull's is an error: some points are enclosed more than once."""
    if hull is None:
        return False
    if volume - hull.volume > tol.length * hull.volume:
        raise ValueError(
            f"the mesh does not bound a solid: its volume {volume:.6g} exceeds its convex hull's "
            f"{hull.volume:.6g} (overlapping shells)"
        )
    return bool(hull.volume - volume <= tol.length * hull.volume)


def mesh_pieces(
    vertices: Any,
    faces: Any,
    *,
    tol: Tolerance = DEFAULT_TOLERANCE,
    budget: Budget | None = None,
    max_pieces: int = MAX_PIECES,
) -> tuple[FloatArray, ...]:
    """Convex pieces whose union is the solid a closed mesh bounds, interiors disjoint.

    Parameters
    ----------
    vertices : (n, 3) float array
    faces : (m, 3) int array
        Triangles, counter-clockwise seen from outside; the mesh must be closed
        (:func:`~assemblyplan.geometry.winding.check_closed`) and enclose a positive volume.
    tol : Tolerance
        ``tol.length`` (relative to the mesh's size) for coordinates, planes and the convexity
        test; see the module's description.
    budget : Budget or None
        Checked in every loop; :class:`~assemblyplan.budget.Exhausted` propagates.
    max_pieces : int
        Most pieces.

    Returns
    -------
    tuple of (p, 3) float arrays
        The corners of each piece (read-only): for an orthogonal mesh its boxes' 8 corners, for a
        convex mesh its hull's corners, else the pieces of a binary space partition. Each is a
        valid ``convex_pieces`` entry of :func:`~assemblyplan.problem.spatial_part`.

    Raises
    ------
    ValueError
        One line: malformed arrays, a mesh that is not closed or encloses no volume (or is
        inward), a winding number other than 0 and 1, "the convex decomposition needs more
        than N pieces", or pieces whose volumes do not add up to the solid's (a self-check of
        every decomposition).

    Examples
    --------
    A square tube (a 3 x 3 x 1 block with a 1 x 1 hole) is orthogonal: four boxes.

    >>> outer = [[x, y] for x, y in [(0, 0), (3, 0), (3, 3), (0, 3)]]
    >>> inner = [[x, y] for x, y in [(1, 1), (2, 1), (2, 2), (1, 2)]]
    >>> ring = np.array(outer + inner, dtype=float)
    >>> V = np.vstack([np.column_stack([ring, np.zeros(8)]), np.column_stack([ring, np.ones(8)])])
    >>> F = []
    >>> for i in range(4):
    ...     o0, o1, i0, i1 = i, (i + 1) % 4, 4 + i, 4 + (i + 1) % 4
    ...     F += [[o0, i1, o1], [o0, i0, i1], [8 + o0, 8 + o1, 8 + i1], [8 + o0, 8 + i1, 8 + i0]]
    ...     F += [[o0, o1, 8 + o1], [o0, 8 + o1, 8 + o0], [i0, 8 + i1, i1], [i0, 8 + i0, 8 + i1]]
    >>> pieces = mesh_pieces(V, F)
    >>> len(pieces), sum(float(np.prod(np.ptp(p, axis=0))) for p in pieces)
    (4, 8.0)
    >>> mesh_pieces(V, F, max_pieces=3)
    Traceback (most recent call last):
    ...
    ValueError: the convex decomposition needs more than 3 pieces (max_pieces=3)
    >>> mesh_pieces(V, [f[::-1] for f in F])
    Traceback (most recent call last):
    ...
    ValueError: the mesh encloses no volume: its volume is -8 (are its faces oriented inward?)
    """
    V, F = clean_mesh(vertices, faces)
    check_closed(F)
    if isinstance(max_pieces, bool) or not isinstance(max_pieces, int) or max_pieces < 1:
        raise ValueError(f"max_pieces must be a positive whole number; got {max_pieces!r}")
    six = signed_volumes(V, F)
    volume = float(six.sum() / 6.0)
    size = mesh_size(V)
    if not volume > tol.roundoff * float(np.abs(six).sum()) / 6.0 or size == 0:
        raise ValueError(
            f"the mesh encloses no volume: its volume is {volume:.6g} (are its faces oriented "
            "inward?)"
        )
    pieces: tuple[FloatArray, ...] | None = None
    if is_orthogonal(V, F, tol=tol) and math.prod(grid_shape(V, tol=tol)) <= MAX_GRID_CELLS:
        boxes = orthogonal_boxes(V, F, tol=tol, budget=budget, max_pieces=max_pieces)
        pieces = tuple(_read_only(box_polytope(lo, hi).vertices) for lo, hi in boxes)
    if pieces is None:
        from scipy.spatial import QhullError

        try:
            hull = mesh_hull(V, F)
        except QhullError:
            hull = None
        if _is_convex(hull, volume, tol):
            pieces = (_read_only(make_polytope(V[np.unique(F)], "the mesh", tol=tol).vertices),)
        else:
            pieces = bsp_pieces(V, F, tol=tol, budget=budget, max_pieces=max_pieces, hull=hull)
    if len(pieces) > max_pieces:
        raise too_many_pieces(max_pieces)
    _check_volume(V, F, pieces, volume, size, tol)
    return pieces


def _hull_volume(points: FloatArray) -> float:
    """The volume of the points' convex hull (0 for points on a plane)."""
    from scipy.spatial import ConvexHull, QhullError

    try:
        return float(ConvexHull(points - points.mean(axis=0)).volume)
    except QhullError:
        return 0.0


def _check_volume(
    V: FloatArray,
    F: IntArray,
    pieces: Sequence[FloatArray],
    volume: float,
    size: float,
    tol: Tolerance,
) -> None:
    """The pieces' volumes must add up to the solid's, up to slivers ``tol.length * size``
    thick over its surface (the cells the partition drops); else the decomposition failed."""
    total = math.fsum(_hull_volume(p) for p in pieces)
    e1, e2 = V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]
    area = float(np.linalg.norm(np.cross(e1, e2), axis=1).sum() / 2)
    if abs(total - volume) > tol.length * size * area:
        raise ValueError(
            f"the convex pieces found have volume {total:.9g}, the solid {volume:.9g}: the "
            "decomposition failed (report this mesh)"
        )
