"""A family of mesh assemblies of growing size for the scaling benchmark (paper §5.4).

:func:`bolted_plate` makes a square plate with four round holes and four bolts through them,
every round face an ``n``-sided polygon: a shaft of radius 0.9 through a hole of radius 1 (so
the bolts touch the plate only under their heads) and a head of radius 1.6 resting on the plate.
Five parts whose triangles grow as ``n`` while their contacts stay annuli of the same area:
what ``bench meshes --scale`` measures is how the cost of planning grows with the triangles
(``8 n`` per bolt, about ``16 n`` for the plate) when the contact area does not. Every bolt
leaves upwards; the plate is the base.

The meshes are built here from numpy and shapely (the plate's faces by
``shapely.constrained_delaunay_triangles``), exactly closed and outward, with no T-junction.

Examples
--------
>>> from assemblyplan.bench.mesh_family import bolted_plate
>>> parts = bolted_plate(16)
>>> [(name, len(F)) for name, V, F in parts][:2]
[('plate', 284), ('bolt1', 124)]
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

__all__ = ["HOLES", "bolted_plate"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

HOLES = ((2.5, 2.5), (7.5, 2.5), (2.5, 7.5), (7.5, 7.5))
"""Centres of the plate's holes (the plate is ``[0, 10] x [0, 10] x [0, 1]``)."""


class _Mesh:
    """Triangles over vertices merged by their exact coordinates."""

    def __init__(self) -> None:
        self.index: dict[tuple[float, float, float], int] = {}
        self.faces: list[tuple[int, int, int]] = []

    def vertex(self, p: tuple[float, float, float]) -> int:
        return self.index.setdefault(p, len(self.index))

    def triangle(self, *pts: tuple[float, float, float]) -> None:
        self.faces.append((self.vertex(pts[0]), self.vertex(pts[1]), self.vertex(pts[2])))

    def quad(self, *pts: tuple[float, float, float]) -> None:
        """Counter-clockwise seen from outside."""
        self.triangle(pts[0], pts[1], pts[2])
        self.triangle(pts[0], pts[2], pts[3])

    def arrays(self) -> tuple[FloatArray, IntArray]:
        return np.array(list(self.index), dtype=np.float64), np.array(self.faces, dtype=np.intp)


def _ring(n: int, r: float, cx: float, cy: float) -> list[tuple[float, float]]:
    """A regular ``n``-gon, counter-clockwise."""
    return [
        (cx + r * math.cos(2 * math.pi * k / n), cy + r * math.sin(2 * math.pi * k / n))
        for k in range(n)
    ]


def _walls(mesh: _Mesh, ring: list[tuple[float, float]], z0: float, z1: float) -> None:
    """The side of the prism over a ring (counter-clockwise: outward; clockwise: a hole)."""
    for k, (x0, y0) in enumerate(ring):
        x1, y1 = ring[(k + 1) % len(ring)]
        mesh.quad((x0, y0, z0), (x1, y1, z0), (x1, y1, z1), (x0, y0, z1))


def _bolt(n: int, cx: float, cy: float) -> tuple[FloatArray, IntArray]:
    shaft, head = _ring(n, 0.9, cx, cy), _ring(n, 1.6, cx, cy)
    mesh = _Mesh()
    _walls(mesh, shaft, -0.5, 1.0)
    _walls(mesh, head, 1.0, 1.5)
    for k in range(n):  # the underside of the head, between the two rings, facing down
        a, b = shaft[k], shaft[(k + 1) % n]
        c, d = head[(k + 1) % n], head[k]
        mesh.quad((a[0], a[1], 1.0), (b[0], b[1], 1.0), (c[0], c[1], 1.0), (d[0], d[1], 1.0))
    for k in range(1, n - 1):  # the ends: fans
        mesh.triangle((*shaft[0], -0.5), (*shaft[k + 1], -0.5), (*shaft[k], -0.5))
        mesh.triangle((*head[0], 1.5), (*head[k], 1.5), (*head[k + 1], 1.5))
    return mesh.arrays()


def _plate(n: int) -> tuple[FloatArray, IntArray]:
    import shapely
    from shapely.geometry import Polygon

    outer = [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)]
    holes = [_ring(n, 1.0, cx, cy) for cx, cy in HOLES]
    mesh = _Mesh()
    _walls(mesh, outer, 0.0, 1.0)
    for hole in holes:
        _walls(mesh, hole[::-1], 0.0, 1.0)
    face = Polygon(outer, holes)
    for tri in shapely.constrained_delaunay_triangles(face).geoms:
        a, b, c = (tuple(float(v) for v in p) for p in list(tri.exterior.coords)[:3])
        if (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) < 0:
            b, c = c, b  # counter-clockwise seen from above
        mesh.triangle((a[0], a[1], 1.0), (b[0], b[1], 1.0), (c[0], c[1], 1.0))
        mesh.triangle((a[0], a[1], 0.0), (c[0], c[1], 0.0), (b[0], b[1], 0.0))
    return mesh.arrays()


def bolted_plate(n: int) -> list[tuple[str, FloatArray, IntArray]]:
    """The plate and its four bolts with ``n``-sided round faces (module docstring): a list of
    ``(name, vertices, faces)``, the plate first.

    Parameters
    ----------
    n : int
        Sides of every round face, at least 8.
    """
    if isinstance(n, bool) or not isinstance(n, int) or n < 8:
        raise ValueError(f"the bolted plate needs at least 8 sides; got {n!r}")
    parts = [("plate", *_plate(n))]
    parts += [(f"bolt{k}", *_bolt(n, cx, cy)) for k, (cx, cy) in enumerate(HOLES, start=1)]
    return parts
