"""Parts and assemblies: validated, immutable values (DESIGN.md §2, §4).

A :class:`Part` is a union of convex pieces (``(m, D)`` vertex arrays; in the plane ccw convex
polygons) and, for planar parts, the polygons it was given as (used by the verifier and the
pictures). An :class:`Assembly` is the parts in their initial placement, the base held fixed,
and the groups of parts that may stay together. :func:`make_assembly` validates: unique names,
one dimension, an existing base and group members, and no two parts whose interiors overlap
(touching parts are legal; overlapping ones are reported by pair and overlap area).

Examples
--------
>>> from assemblyplan.problem import make_assembly, planar_part
>>> a = make_assembly("two", 2, [planar_part("A", [[0, 0], [1, 0], [1, 1], [0, 1]]),
...                              planar_part("B", [[1, 0], [2, 0], [2, 1], [1, 1]])])
>>> a.names, a.base, a.dimension
(('A', 'B'), 'A', 2)
>>> make_assembly("bad", 2, [planar_part("A", [[0, 0], [2, 0], [2, 2], [0, 2]]),
...                          planar_part("B", [[1, 1], [3, 1], [3, 3], [1, 3]])])
Traceback (most recent call last):
...
assemblyplan.errors.InputError: bad: parts overlap in the given placement: A and B (area 1)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from assemblyplan.errors import InputError
from assemblyplan.geometry.decompose import convex_pieces
from assemblyplan.geometry.polygon import PolygonWithHoles, make_polygon

__all__ = ["Assembly", "Part", "make_assembly", "planar_part"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class Part:
    """A rigid part: a union of convex pieces.

    Attributes
    ----------
    name : str
    dimension : int
        2 or 3.
    pieces : tuple of (m, D) float arrays
        Convex pieces (read-only). In 2D each is a ccw convex polygon without repeated vertices.
    polygons : tuple of PolygonWithHoles
        The planar outline the part was given as (empty in 3D).
    """

    name: str
    dimension: int
    pieces: tuple[FloatArray, ...]
    polygons: tuple[PolygonWithHoles, ...] = ()

    @property
    def bounds(self) -> FloatArray:
        """``(2, D)`` array: lower and upper corner of the bounding box."""
        pts = np.vstack(self.pieces)
        return np.array([pts.min(axis=0), pts.max(axis=0)])


@dataclass(frozen=True, eq=False)
class Assembly:
    """Parts in their initial placement (offsets 0), with the base held fixed.

    Attributes
    ----------
    name : str
    dimension : int
    parts : tuple of Part
    base : str
        The part held fixed (the first part unless the input names one).
    groups : tuple of tuple of str
        Sets of parts that may stay together (complete disassembly need not separate them).
    source : str
        Where the assembly came from (a file path, or "" when built in code).
    """

    name: str
    dimension: int
    parts: tuple[Part, ...]
    base: str
    groups: tuple[tuple[str, ...], ...] = ()
    source: str = ""
    _index: dict[str, int] = field(default_factory=dict, repr=False)

    @property
    def names(self) -> tuple[str, ...]:
        """Part names in input order."""
        return tuple(p.name for p in self.parts)

    def index(self, name: str) -> int:
        """Position of the part called ``name``."""
        return self._index[name]

    def part(self, name: str) -> Part:
        """The part called ``name``."""
        return self.parts[self._index[name]]

    def subassembly(self, names: Sequence[str]) -> Assembly:
        """The assembly of the parts ``names`` (input order kept), in the same placement.

        The base stays the base when it is among them; otherwise the first of them is.
        """
        wanted = set(names)
        parts = tuple(p for p in self.parts if p.name in wanted)
        base = self.base if self.base in wanted else parts[0].name
        groups = tuple(g for g in self.groups if set(g) <= wanted)
        index = {p.name: i for i, p in enumerate(parts)}
        return Assembly(self.name, self.dimension, parts, base, groups, self.source, index)

    @property
    def bounds(self) -> FloatArray:
        """``(2, D)`` bounding box of the whole assembly."""
        pts = np.vstack([np.vstack(p.pieces) for p in self.parts])
        return np.array([pts.min(axis=0), pts.max(axis=0)])

    @property
    def scale(self) -> float:
        """Length of the diagonal of the bounding box: the unit of every length tolerance."""
        lo, hi = self.bounds
        return float(np.linalg.norm(hi - lo)) or 1.0


def planar_part(name: str, polygon: Any, holes: Sequence[Any] = ()) -> Part:
    """Build a validated planar part from a polygon with holes.

    Parameters
    ----------
    name : str
    polygon : array_like of shape (m, 2)
        Exterior ring.
    holes : sequence of array_like
        Hole rings.

    Returns
    -------
    Part

    Raises
    ------
    InputError
        Naming the part and the fault of its polygon.
    """
    try:
        poly = make_polygon(polygon, holes)
    except ValueError as exc:
        raise InputError(f"part {name!r}: {exc}") from None
    return Part(name, 2, convex_pieces(poly), (poly,))


def _overlaps(parts: Sequence[Part], tol_area: float) -> list[tuple[str, str, float]]:
    import shapely

    shapes = [shapely.union_all([p.to_shapely() for p in part.polygons]) for part in parts]
    tree = shapely.STRtree(shapes)
    found = []
    left, right = tree.query(shapes, predicate="intersects")
    for i, j in zip(left.tolist(), right.tolist(), strict=True):
        if i < j:
            area = float(shapes[i].intersection(shapes[j]).area)
            if area > tol_area:
                found.append((parts[i].name, parts[j].name, area))
    return found


def make_assembly(
    name: str,
    dimension: int,
    parts: Sequence[Part],
    base: str | None = None,
    groups: Sequence[Sequence[str]] = (),
    source: str = "",
    *,
    overlap_rtol: float = 1e-9,
) -> Assembly:
    """Validate parts and build an :class:`Assembly`.

    Parameters
    ----------
    name : str
    dimension : int
        2 or 3.
    parts : sequence of Part
    base : str or None
        Part held fixed; the first part when ``None``.
    groups : sequence of sequence of str
        Parts that may stay together.
    source : str
        File the assembly came from, for messages.
    overlap_rtol : float
        Interiors may overlap by at most ``overlap_rtol * scale**2`` in area (touching parts
        are legal).

    Returns
    -------
    Assembly

    Raises
    ------
    InputError
        No parts, mixed dimensions, duplicate names, a missing base or group member,
        or overlapping parts (each overlapping pair named with its overlap area).
    """
    where = source or name
    if dimension not in (2, 3):
        raise InputError(f"{where}: dimension must be 2 or 3; got {dimension!r}")
    if len(parts) < 1:
        raise InputError(f"{where}: an assembly needs at least one part")
    seen: dict[str, int] = {}
    for i, p in enumerate(parts):
        if p.dimension != dimension:
            raise InputError(f"{where}: part {p.name!r} is {p.dimension}D in a {dimension}D file")
        if p.name in seen:
            raise InputError(f"{where}: duplicate part name {p.name!r} (parts {seen[p.name]}, {i})")
        seen[p.name] = i
    base_name = parts[0].name if base is None else base
    if base_name not in seen:
        raise InputError(f"{where}: the base {base_name!r} is not a part")
    clean_groups = []
    for g in groups:
        missing = [m for m in g if m not in seen]
        if missing:
            raise InputError(f"{where}: group {list(g)} names unknown parts {missing}")
        clean_groups.append(tuple(g))
    asm = Assembly(name, dimension, tuple(parts), base_name, tuple(clean_groups), source, seen)
    if dimension == 2:
        bad = _overlaps(parts, overlap_rtol * asm.scale**2)
        if bad:
            listed = ", ".join(f"{a} and {b} (area {area:.6g})" for a, b, area in bad)
            raise InputError(f"{where}: parts overlap in the given placement: {listed}")
    return asm
